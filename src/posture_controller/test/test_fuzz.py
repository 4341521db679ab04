"""Property tests: any inputs give finite torques within the limits."""

import math
import sys
from pathlib import Path

import numpy as np
from hypothesis import given, settings, strategies as st

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import (  # noqa: E402
    PARAMETER_SPECS, PostureController, PostureControllerParams,
)

finite = st.floats(allow_nan=False, allow_infinity=False)
anything = st.floats(allow_nan=True, allow_infinity=True)


@st.composite
def parameters(draw):
    values = {spec.name: draw(st.floats(spec.min, spec.max)) for spec in PARAMETER_SPECS}
    low, high = sorted((values['stance_threshold_off'], values['stance_threshold_on']))
    values['stance_threshold_off'], values['stance_threshold_on'] = low, high
    return PostureControllerParams.from_dict(values)


def step_strategy(values):
    return st.tuples(st.lists(values, min_size=10, max_size=10),
                     st.lists(values, min_size=10, max_size=10),
                     st.lists(values, min_size=4, max_size=4),
                     values, values, values, values)


@settings(max_examples=300, deadline=None, database=None)
@given(params=parameters(), steps=st.lists(step_strategy(finite), min_size=1, max_size=5))
def test_finite_inputs_give_finite_bounded_torques(params, steps):
    controller = PostureController(params)
    for step in steps:
        torques = controller.compute(*step)
        assert np.all(np.isfinite(torques)), (step, torques)
        assert np.all(np.abs(torques) <= controller.torque_limits), (step, torques)


@settings(max_examples=300, deadline=None, database=None)
@given(steps=st.lists(step_strategy(anything), min_size=1, max_size=5))
def test_any_inputs_give_finite_bounded_torques(steps):
    controller = PostureController()
    for step in steps:
        torques = controller.compute(*step)
        assert np.all(np.isfinite(torques)), (step, torques)
        assert np.all(np.abs(torques) <= controller.torque_limits), (step, torques)
        state = [*step[0], *step[1], *step[2], step[3], step[4]]
        if not all(math.isfinite(value) for value in state):
            assert controller.last_output_safe and controller.last_fault


@settings(max_examples=200, deadline=None, database=None)
@given(velocities=st.lists(anything, min_size=10, max_size=10))
def test_safe_output_is_finite_and_bounded(velocities):
    controller = PostureController()
    torques = controller.safe_output(velocities)
    assert np.all(np.isfinite(torques))
    assert np.all(np.abs(torques) <= controller.torque_limits)
