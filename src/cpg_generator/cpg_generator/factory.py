"""Build the CPG a flat parameter dict asks for (``model`` selects Matsuoka or Van der Pol)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .matsuoka import MatsuokaCpg
from .params import (
    MODEL_MATSUOKA,
    MODEL_VAN_DER_POL,
    PARAMETER_SPECS,
    load_preset,
    parameter_names,
    validate_parameter,
)
from .speed import SPEED_SPEC_NAMES, nominal_cpg_values
from .van_der_pol import VanDerPolCpg


def split_model_params(values: Mapping[str, Any]) -> tuple[str, dict[str, Any]]:
    """Return (model, the values that model reads).

    Keys known to PARAMETER_SPECS but read only by the other model are dropped (a node
    declares all parameters); unknown keys raise ValueError naming them.
    """
    unknown = sorted(set(values) - set(PARAMETER_SPECS))
    if unknown:
        raise ValueError(f'unknown CPG parameters: {", ".join(unknown)}')
    model = values.get('model', PARAMETER_SPECS['model'].default)
    validate_parameter('model', model)
    names = set(parameter_names(model))
    return model, {k: v for k, v in values.items() if k in names}


def create_cpg(values: Mapping[str, Any] | None = None, **overrides) -> MatsuokaCpg | VanDerPolCpg:
    """MatsuokaCpg or VanDerPolCpg from a flat dict (``model`` key, default matsuoka) plus
    keyword overrides. Values are validated; missing ones take their defaults. A preset's
    section with a gait table gives the CPG of its nominal gait (speed.nominal_values: the
    table's row at its `speed`); cpg_node and the harness read the table themselves."""
    merged = dict(values or {})
    if any(key in SPEED_SPEC_NAMES for key in merged):
        merged = nominal_cpg_values(merged)
    merged.update(overrides)
    model, own = split_model_params(merged)
    if model == MODEL_MATSUOKA:
        return MatsuokaCpg(own)
    if model == MODEL_VAN_DER_POL:
        return VanDerPolCpg(own)
    raise AssertionError(model)  # validate_parameter rejected anything else


def cpg_from_preset(name: str, **overrides) -> MatsuokaCpg | VanDerPolCpg:
    """The CPG of preset ``name`` (its ``cpg_node`` section), with keyword overrides."""
    return create_cpg(load_preset(name), **overrides)
