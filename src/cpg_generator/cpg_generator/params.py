"""Parameter specs, validated parameter sets and presets of the four-oscillator CPGs.

One flat table, :data:`PARAMETER_SPECS`, describes every parameter of both CPG models
(:class:`~cpg_generator.matsuoka.MatsuokaCpg`, thesis eq. 5.1-5.3 and 5.8-5.9, and
:class:`~cpg_generator.van_der_pol.VanDerPolCpg`, thesis appendix A): name, type, default,
unit, range, description, whether it may change at run time and which model uses it.
The ROS node turns each spec into a ``ParameterDescriptor`` and validates with the same
:func:`validate_parameter` as the core, so the node and the in-process harness accept exactly
the same values.

Units. The thesis reads neuron outputs directly as joint angles (eq. 5.6-5.7: theta_hat =
y_e - y_f, "neural activities of the CPG in radian", section 5.7.1). Membrane potentials,
the tonic input u0 and the feedback terms are therefore in rad as well, and the feedback
gains K_p are rad/rad (unit ``1``) and K_d rad/(rad/s) (unit ``s``).

Presets are ROS 2 params files (``config/<name>.yaml``), so the same file works with
``--ros-args --params-file`` and with :func:`load_preset` in plain Python.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from node_support.joints import CPG_JOINT_NAMES  # noqa: F401 (re-exported)
from node_support.messages import METRICS_PERIOD
from node_support.spec import ParameterSpec
from node_support.stance import STANCE_SPECS


# CPG_JOINT_NAMES (re-exported): order of the four oscillators, their outputs and every
# length-4 CPG array (the graph's joint-name contract, node_support.joints).

#: Values of the ``model`` parameter.
MODEL_MATSUOKA = 'matsuoka'
MODEL_VAN_DER_POL = 'van_der_pol'

#: Values of ``adaptation_source``: what drives the self-adaptation v (eq. 4.4 vs eq. 5.2).
ADAPTATION_FROM_OUTPUT = 'output'
ADAPTATION_FROM_MEMBRANE = 'membrane'

#: Name of the node section in preset files that holds the CPG parameters.
CPG_NODE_NAME = 'cpg_node'

_BOTH = (MODEL_MATSUOKA, MODEL_VAN_DER_POL)
_MATSUOKA = (MODEL_MATSUOKA,)
_VDP = (MODEL_VAN_DER_POL,)
_DEG = math.pi / 180.0


def _f(name, default, unit, lo, hi, description, runtime=False, models=_BOTH):
    """A float parameter of the CPG (node_support.spec.ParameterSpec)."""
    return ParameterSpec(name, float, float(default), unit, description, min=float(lo),
                         max=float(hi), runtime=runtime, models=models)


_SPEC_LIST = (
    ParameterSpec('model', str, MODEL_MATSUOKA, '', 'CPG model: Matsuoka neurons (eq. 5.1-5.3) '
                  'or coupled Van der Pol oscillators (appendix A).',
                  choices=(MODEL_MATSUOKA, MODEL_VAN_DER_POL), models=_BOTH),
    # --- Matsuoka CPG, eq. 5.1-5.3 and Table 5.2 ---------------------------------------------
    _f('tonic_input', 5.0, 'rad', 0.0, 50.0,
       'u0: constant excitatory input to every neuron (eq. 5.1, Table 5.2).', True, _MATSUOKA),
    _f('tau_membrane', 0.15, 's', 0.005, 5.0,
       'tau_i: time constant of the membrane potential (eq. 5.1, Table 5.2).',
       models=_MATSUOKA),
    _f('tau_adaptation', 0.10, 's', 0.005, 10.0,
       "tau'_i: time constant of the self-adaptation (eq. 5.2, Table 5.2).", models=_MATSUOKA),
    _f('adaptation_gain', 3.0, '1', 0.0, 20.0,
       'beta: self-adaptation rate (eq. 5.1, Table 5.2).', models=_MATSUOKA),
    _f('w_extensor_flexor', 2.0, '1', 0.0, 20.0,
       'w_ef: mutual inhibition of the extensor and flexor neuron of one oscillator '
       '(eq. 5.1, Table 5.2).', models=_MATSUOKA),
    _f('w_hip_knee', 1.0, '1', 0.0, 20.0,
       'w_hk = w_kh: inhibition between the hip and the knee oscillator of one leg, '
       'same neuron type (eq. 5.1, Table 5.2).', models=_MATSUOKA),
    _f('w_left_right', 2.0, '1', 0.0, 20.0,
       'w_rl = w_lr: inhibition between the left and the right hip oscillator, same neuron '
       'type (eq. 5.1, Table 5.2).', models=_MATSUOKA),
    _f('w_knee_left_right', 0.0, '1', 0.0, 20.0,
       'Inhibition between the left and the right knee oscillator. Beyond the thesis '
       '(Table 5.2 has none); 0 is the thesis network.', models=_MATSUOKA),
    ParameterSpec('adaptation_source', str, ADAPTATION_FROM_OUTPUT, '',
                  "What drives the adaptation v: 'output' (y, standard Matsuoka eq. 4.4) or "
                  "'membrane' (u, eq. 5.2 taken literally; can grow without bound for strong "
                  'weights).', choices=(ADAPTATION_FROM_OUTPUT, ADAPTATION_FROM_MEMBRANE),
                  models=_MATSUOKA),
    # --- Sensory feedback, eq. 5.8-5.9 (both models) ------------------------------------------
    _f('feedback_hip_position_gain', 0.2, '1', -20.0, 20.0,
       'K_hp: hip angle feedback gain, active in stance (eq. 5.8, Table 5.2).', True),
    _f('feedback_hip_velocity_gain', 0.2, 's', -20.0, 20.0,
       'K_hd: hip angular velocity feedback gain, active in stance (eq. 5.8, Table 5.2).',
       True),
    _f('feedback_knee_position_gain', 0.5, '1', -20.0, 20.0,
       'K_kp: knee angle feedback gain, active in stance (eq. 5.9, Table 5.2).', True),
    _f('feedback_knee_velocity_gain', 0.5, 's', -20.0, 20.0,
       'K_kd: knee angular velocity feedback gain, active in stance (eq. 5.9, Table 5.2).',
       True),
    _f('feedback_velocity_time_constant', 0.0, 's', 0.0, 0.1,
       'T: time constant of a first-order low-pass on the joint velocities of eq. 5.8-5.9 '
       'before they enter the CPG; 0 feeds them unfiltered, as the thesis does. Beyond the '
       'thesis: caps the high-frequency stiffness the velocity feedback adds to the joint PD, '
       'which a command latency destabilises (cpg_generator.velocity_filter).', True),
    _f('standing_hip_angle', 0.0, 'rad', -math.pi / 2, math.pi / 2,
       'theta_h0: hip pitch of the upright standing posture, reference of eq. 5.8.', True),
    _f('standing_knee_angle', 0.0, 'rad', -math.pi / 2, math.pi / 2,
       'theta_k0: knee angle of the upright standing posture, reference of eq. 5.9.', True),
    # --- Output mapping, beyond the thesis (defaults = eq. 5.6-5.7) --------------------------
    _f('output_gain_hip', 1.0, '1', -10.0, 10.0,
       'Hip target = gain * (y_e - y_f) + offset. Beyond the thesis; 1 is eq. 5.6.', True),
    _f('output_gain_knee', 1.0, '1', -10.0, 10.0,
       'Knee target = gain * (y_e - y_f) + offset. Beyond the thesis; 1 is eq. 5.7.', True),
    _f('output_offset_hip', 0.0, 'rad', -math.pi / 2, math.pi / 2,
       'Hip target offset. Beyond the thesis; 0 is eq. 5.6.', True),
    _f('output_offset_knee', 0.0, 'rad', -math.pi / 2, math.pi / 2,
       'Knee target offset (a knee needs a flexion bias: its range is 0..50 deg). Beyond the '
       'thesis; 0 is eq. 5.7.', True),
    _f('integration_max_step', 0.002, 's', 1e-5, 0.01,
       'Longest RK4 step: a longer dt between inputs is split into equal substeps.'),
    # --- Van der Pol CPG, appendix A, Table A.1 ----------------------------------------------
    _f('vdp_damping_hip', 1.0, '1/s', 0.0, 50.0,
       'mu_1 = mu_3: nonlinear damping of the hip oscillators (eq. A.1, A.3).', models=_VDP),
    _f('vdp_damping_knee', 2.0, '1/s', 0.0, 50.0,
       'mu_2 = mu_4: nonlinear damping of the knee oscillators (eq. A.2, A.4).', models=_VDP),
    _f('vdp_amplitude_scale_hip', 2.0, '1', 0.01, 10.0,
       'rho_1 = rho_3: amplitude parameter of the hip oscillators; a lone oscillator settles '
       'at an amplitude of about 2 rho (eq. A.1, A.3).', models=_VDP),
    _f('vdp_amplitude_scale_knee', 1.0, '1', 0.01, 10.0,
       'rho_2 = rho_4: amplitude parameter of the knee oscillators (eq. A.2, A.4).',
       models=_VDP),
    _f('vdp_angular_frequency_hip', 17.0, 'rad/s', 0.01, 200.0,
       'g_1 = g_3: stiffness g of the hip oscillators, the angular frequency of a lone '
       'oscillator at small damping (eq. A.1, A.3).', models=_VDP),
    _f('vdp_angular_frequency_knee', 20.0, 'rad/s', 0.01, 200.0,
       'g_2 = g_4: stiffness g of the knee oscillators (eq. A.2, A.4).', models=_VDP),
    _f('vdp_drive_hip', 12.0, '1/s^2', -1000.0, 1000.0,
       'q_1 = q_3: constant drive of the hip oscillators (eq. A.1, A.3).', models=_VDP),
    _f('vdp_drive_knee', -20.0, '1/s^2', -1000.0, 1000.0,
       'q_2 = q_4: constant drive of the knee oscillators (eq. A.2, A.4).', models=_VDP),
    _f('vdp_coupling_left_right_hip', 0.2, '1', -5.0, 5.0,
       'lambda_13 = lambda_31: coupling between the two hip oscillators (eq. A.5, A.7).',
       models=_VDP),
    _f('vdp_coupling_hip_knee', -0.2, '1', -5.0, 5.0,
       'lambda_12 = lambda_21 = lambda_34 = lambda_43: hip-knee coupling within a leg '
       '(eq. A.5-A.8).', models=_VDP),
    _f('vdp_coupling_left_right_knee', 0.2, '1', -5.0, 5.0,
       'lambda_24 = lambda_42: coupling between the two knee oscillators (eq. A.6, A.8).',
       models=_VDP),
    _f('vdp_hip_angle_min', -50.0 * _DEG, 'rad', -math.pi, math.pi,
       'Hip target at oscillator state x = -2 rho (appendix A: hip range -50..50 deg).',
       models=_VDP),
    _f('vdp_hip_angle_max', 50.0 * _DEG, 'rad', -math.pi, math.pi,
       'Hip target at oscillator state x = +2 rho.', models=_VDP),
    _f('vdp_knee_angle_min', 25.0 * _DEG, 'rad', -math.pi, math.pi,
       'Knee target at oscillator state x = -2 rho (appendix A: knee range 25..45 deg).',
       models=_VDP),
    _f('vdp_knee_angle_max', 45.0 * _DEG, 'rad', -math.pi, math.pi,
       'Knee target at oscillator state x = +2 rho.', models=_VDP),
)

#: Every CPG parameter by name, in declaration order (a plain dict: insertion ordered).
PARAMETER_SPECS: dict[str, ParameterSpec] = {spec.name: spec for spec in _SPEC_LIST}


#: cpg_node's own parameters (the CPG's are PARAMETER_SPECS above): pure, so the in-process
#: harness (gait_tools.harness) leaves out exactly these without importing the node.
NODE_SPECS = (
    ParameterSpec('joint_names', list, list(CPG_JOINT_NAMES), '',
                  'the joints the four oscillators drive, in the order l_hip, l_knee, '
                  'r_hip, r_knee: read from /joint_states, named in the targets',
                  item=str, length=4),
    ParameterSpec('mode', str, 'sync', '', "'sync' (pair inputs by stamp) or 'realtime' "
                  '(newest wrenches)', choices=('sync', 'realtime')),
    *STANCE_SPECS,   # a leg's feedback is active while its foot is in stance
    ParameterSpec('metrics_period', int, METRICS_PERIOD, '',
                  'publish /cpg/state (nothing in the loop reads it) with every this many '
                  'answered joint states: the first, then every metrics_period, and whenever '
                  'the commanded speed changes', 1, 1000),
    ParameterSpec('ready_when_matched', list, [], '',
                  'entries /cpg/joint_targets:N, /cpg/state:N (N >= 0 readers, default 1): '
                  'create ~/ready once each writer has matched N readers; empty: at once',
                  item=str),
)


def parameter_names(model: str) -> tuple[str, ...]:
    """Names of the parameters read by ``model`` ('matsuoka' or 'van_der_pol')."""
    if model not in _BOTH:
        raise ValueError(f'model={model!r} not one of {_BOTH}')
    return tuple(name for name, spec in PARAMETER_SPECS.items() if model in spec.models)


def validate_parameter(name: str, value: Any) -> Any:
    """The value to use for one parameter (a float for a float parameter), or ValueError.

    The message names the parameter, the value and the allowed range with its unit, e.g.
    ``tonic_input=-1.0 out of range [0.0, 50.0] (rad)``. Float parameters accept ints (not
    bools) and must be finite. The same signature as posture_controller's validator.
    """
    spec = PARAMETER_SPECS.get(name)
    if spec is None:
        raise ValueError(f'unknown CPG parameter {name!r}; known: {", ".join(PARAMETER_SPECS)}')
    if spec.type is str:
        if not isinstance(value, str) or value not in spec.choices:
            raise ValueError(f'{name}={value!r} not one of {spec.choices}')
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f'{name}={value!r} must be a number in [{spec.min}, '
                         f'{spec.max}] ({spec.unit})')
    if not (math.isfinite(value) and spec.min <= value <= spec.max):
        raise ValueError(f'{name}={value!r} out of range [{spec.min}, {spec.max}] '
                         f'({spec.unit})')
    return float(value)


def _default(name):
    return PARAMETER_SPECS[name].default


class _ParamsBase:
    """Shared behaviour of the validated parameter dataclasses."""

    MODEL = ''

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if field.name == 'model':
                if value != self.MODEL:
                    raise ValueError(f'model={value!r} but this parameter set is for '
                                     f'model={self.MODEL!r}')
                continue
            # validated floats are plain floats: ints from YAML would otherwise leak into
            # the hot path
            object.__setattr__(self, field.name, validate_parameter(field.name, value))

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]):
        """Build a validated parameter set from a flat dict; missing keys take defaults.

        Unknown keys raise ValueError naming them (keys of the other model count as unknown
        here; :func:`cpg_generator.factory.create_cpg` drops those for you).
        """
        known = {field.name for field in dataclasses.fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f'unknown {cls.__name__} keys: {", ".join(unknown)}; known: '
                             f'{", ".join(sorted(known))}')
        return cls(**dict(values))

    def to_dict(self) -> dict[str, Any]:
        """Flat dict of every parameter (including ``model``), ready for a params file."""
        return dataclasses.asdict(self)

    def replace(self, **changes):
        """A copy with some values changed, validated."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class MatsuokaCpgParams(_ParamsBase):
    """Parameters of the four-oscillator Matsuoka CPG (eq. 5.1-5.3, 5.8-5.9; Table 5.2).

    Field names, units and ranges are those of :data:`PARAMETER_SPECS`; defaults are
    Table 5.2 verbatim, and the beyond-the-thesis extras (output gain/offset, knee
    left/right coupling) default to the thesis behaviour.
    """

    MODEL = MODEL_MATSUOKA

    model: str = MODEL_MATSUOKA
    tonic_input: float = _default('tonic_input')
    tau_membrane: float = _default('tau_membrane')
    tau_adaptation: float = _default('tau_adaptation')
    adaptation_gain: float = _default('adaptation_gain')
    w_extensor_flexor: float = _default('w_extensor_flexor')
    w_hip_knee: float = _default('w_hip_knee')
    w_left_right: float = _default('w_left_right')
    w_knee_left_right: float = _default('w_knee_left_right')
    adaptation_source: str = _default('adaptation_source')
    feedback_hip_position_gain: float = _default('feedback_hip_position_gain')
    feedback_hip_velocity_gain: float = _default('feedback_hip_velocity_gain')
    feedback_knee_position_gain: float = _default('feedback_knee_position_gain')
    feedback_knee_velocity_gain: float = _default('feedback_knee_velocity_gain')
    feedback_velocity_time_constant: float = _default('feedback_velocity_time_constant')
    standing_hip_angle: float = _default('standing_hip_angle')
    standing_knee_angle: float = _default('standing_knee_angle')
    output_gain_hip: float = _default('output_gain_hip')
    output_gain_knee: float = _default('output_gain_knee')
    output_offset_hip: float = _default('output_offset_hip')
    output_offset_knee: float = _default('output_offset_knee')
    integration_max_step: float = _default('integration_max_step')


@dataclass(frozen=True)
class VanDerPolCpgParams(_ParamsBase):
    """Parameters of the four coupled Van der Pol oscillators (appendix A, Table A.1).

    Defaults are Table A.1 and the appendix A output ranges; the feedback gains are shared
    with the Matsuoka model (beyond the thesis for this model: appendix A has no feedback,
    the ``vdp_appendix_a`` preset sets them to 0).
    """

    MODEL = MODEL_VAN_DER_POL

    model: str = MODEL_VAN_DER_POL
    vdp_damping_hip: float = _default('vdp_damping_hip')
    vdp_damping_knee: float = _default('vdp_damping_knee')
    vdp_amplitude_scale_hip: float = _default('vdp_amplitude_scale_hip')
    vdp_amplitude_scale_knee: float = _default('vdp_amplitude_scale_knee')
    vdp_angular_frequency_hip: float = _default('vdp_angular_frequency_hip')
    vdp_angular_frequency_knee: float = _default('vdp_angular_frequency_knee')
    vdp_drive_hip: float = _default('vdp_drive_hip')
    vdp_drive_knee: float = _default('vdp_drive_knee')
    vdp_coupling_left_right_hip: float = _default('vdp_coupling_left_right_hip')
    vdp_coupling_hip_knee: float = _default('vdp_coupling_hip_knee')
    vdp_coupling_left_right_knee: float = _default('vdp_coupling_left_right_knee')
    vdp_hip_angle_min: float = _default('vdp_hip_angle_min')
    vdp_hip_angle_max: float = _default('vdp_hip_angle_max')
    vdp_knee_angle_min: float = _default('vdp_knee_angle_min')
    vdp_knee_angle_max: float = _default('vdp_knee_angle_max')
    feedback_hip_position_gain: float = _default('feedback_hip_position_gain')
    feedback_hip_velocity_gain: float = _default('feedback_hip_velocity_gain')
    feedback_knee_position_gain: float = _default('feedback_knee_position_gain')
    feedback_knee_velocity_gain: float = _default('feedback_knee_velocity_gain')
    feedback_velocity_time_constant: float = _default('feedback_velocity_time_constant')
    standing_hip_angle: float = _default('standing_hip_angle')
    standing_knee_angle: float = _default('standing_knee_angle')
    output_gain_hip: float = _default('output_gain_hip')
    output_gain_knee: float = _default('output_gain_knee')
    output_offset_hip: float = _default('output_offset_hip')
    output_offset_knee: float = _default('output_offset_knee')
    integration_max_step: float = _default('integration_max_step')

    def __post_init__(self):
        super().__post_init__()
        for joint in ('hip', 'knee'):
            low = getattr(self, f'vdp_{joint}_angle_min')
            high = getattr(self, f'vdp_{joint}_angle_max')
            if not low < high:
                raise ValueError(f'vdp_{joint}_angle_min={low} must be below '
                                 f'vdp_{joint}_angle_max={high} (rad)')


# ----------------------------------------------------------------------------------- presets

def _source_config_dir() -> Path:
    return Path(__file__).resolve().parent.parent / 'config'


def _installed_config_dir() -> Path | None:
    try:
        from ament_index_python.packages import get_package_share_directory
    except ImportError:
        return None
    try:
        return Path(get_package_share_directory('cpg_generator')) / 'config'
    except Exception:  # PackageNotFoundError and friends: package not installed
        return None


def _config_dirs() -> list[Path]:
    dirs = [_source_config_dir()]
    installed = _installed_config_dir()
    if installed is not None:
        dirs.append(installed)
    return [d for d in dirs if d.is_dir()]


def list_presets() -> list[str]:
    """Names of the presets found (source tree ``config/`` and installed share dir)."""
    names = set()
    for directory in _config_dirs():
        names.update(p.stem for p in directory.glob('*.yaml'))
    return sorted(names)


def preset_path(name: str) -> Path:
    """Path of preset ``name``: the source tree's ``config/`` first, then the installed
    ``share/cpg_generator/config`` (via ament_index_python, if importable).

    Raises ValueError listing the available presets when there is none of that name.
    """
    for directory in _config_dirs():
        candidate = directory / f'{name}.yaml'
        if candidate.is_file():
            return candidate
    raise ValueError(f'no CPG preset named {name!r}; available: {", ".join(list_presets())}')


def _flatten(prefix: str, values: Mapping[str, Any], out: dict[str, Any]) -> None:
    # ROS params files may nest namespaces; rclpy joins them with dots.
    for key, value in values.items():
        full = f'{prefix}.{key}' if prefix else str(key)
        if isinstance(value, Mapping):
            _flatten(full, value, out)
        else:
            out[full] = value


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """A YAML error as one line: the problem and where (PyYAML's text spans several)."""
    problem, mark = getattr(exc, 'problem', None), getattr(exc, 'problem_mark', None)
    if problem and mark is not None:
        return f'{problem} (line {mark.line + 1}, column {mark.column + 1})'
    return ' '.join(str(exc).split()).replace('in "<unicode string>", ', 'at ')


def load_params_file(path: str | Path) -> dict[str, dict[str, Any]]:
    """Read a ROS 2 params file into ``{node_name: {param: value}}``.

    Nested parameter namespaces are flattened with dots, as rclpy does. Raises ValueError
    naming the file and the problem (one line) when it is missing, a folder, unreadable, not
    text, not valid YAML or not a mapping of ``node: {ros__parameters: {...}}``.
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f'{path}: is a folder, not a params file')
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ValueError(f'{path}: no such file') from None
    except OSError as exc:
        raise ValueError(f'{path}: cannot read: {exc.strerror or exc}') from None
    try:
        if b'\0' in raw:
            raise UnicodeError
        text = raw.decode('utf-8')
    except UnicodeError:
        raise ValueError(f'{path}: not a text file (binary data); expected a ROS 2 params '
                         'YAML file') from None
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f'{path}: not valid YAML: {_yaml_problem(exc)}') from None
    if not isinstance(document, Mapping):
        found = 'an empty file' if document is None else f'a {type(document).__name__}'
        raise ValueError(f'{path}: not a ROS 2 params file: expected a mapping of node names '
                         f'to {{ros__parameters: ...}}, got {found}')
    result: dict[str, dict[str, Any]] = {}
    for node_name, section in document.items():
        if not isinstance(section, Mapping) or 'ros__parameters' not in section:
            raise ValueError(f'{path}: node {node_name!r} has no ros__parameters mapping')
        params = section['ros__parameters'] or {}
        if not isinstance(params, Mapping):
            raise ValueError(f'{path}: {node_name}.ros__parameters is not a mapping')
        flat: dict[str, Any] = {}
        _flatten('', params, flat)
        result[str(node_name)] = flat
    return result


def load_preset(name: str, node_name: str = CPG_NODE_NAME) -> dict[str, Any]:
    """Parameters of ``node_name`` (default ``cpg_node``) in preset ``name``, as a flat dict."""
    path = preset_path(name)
    nodes = load_params_file(path)
    if node_name not in nodes:
        raise ValueError(f'{path}: no section for node {node_name!r} (has: {", ".join(nodes)})')
    return nodes[node_name]
