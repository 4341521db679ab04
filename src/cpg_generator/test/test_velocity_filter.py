"""The low-pass on the fed-back joint velocities (cpg_generator.velocity_filter)."""
import math

import pytest

from cpg_generator.matsuoka import MatsuokaCpg
from cpg_generator.params import MatsuokaCpgParams, VanDerPolCpgParams
from cpg_generator.van_der_pol import VanDerPolCpg
from cpg_generator.velocity_filter import VelocityFilter


def test_zero_time_constant_passes_the_input_through():
    f = VelocityFilter(0.0)
    assert f.update(0.001, 1.0, -2.0, 3.0, 0.5) == (1.0, -2.0, 3.0, 0.5)
    assert f.update(0.001, 7.0, 0.0, 0.0, 0.0) == (7.0, 0.0, 0.0, 0.0)


def test_a_step_is_followed_with_the_exact_first_order_response():
    tau, dt = 0.02, 0.001
    f = VelocityFilter(tau)
    assert f.update(dt, 0.0, 0.0, 0.0, 0.0) == (0.0, 0.0, 0.0, 0.0)  # the first sample sets it
    for n in range(1, 51):
        y = f.update(dt, 1.0, 2.0, -1.0, 0.0)
        expected = 1.0 - math.exp(-n * dt / tau)
        assert y[0] == pytest.approx(expected, rel=1e-12)
        assert y[1] == pytest.approx(2.0 * expected, rel=1e-12)
        assert y[2] == pytest.approx(-expected, rel=1e-12)


def test_reset_forgets_the_state():
    f = VelocityFilter(0.05)
    f.update(0.001, 0.0, 0.0, 0.0, 0.0)
    f.update(0.001, 5.0, 5.0, 5.0, 5.0)
    f.reset()
    assert f.update(0.001, 3.0, 3.0, 3.0, 3.0) == (3.0, 3.0, 3.0, 3.0)


def _feedback_ripple(cpg, steps=400, dt=0.001):
    """Peak-to-peak of the hip feedback term over the last half of `steps` with the joints
    still and a 40 Hz, 3 rad/s velocity ripple on every joint."""
    feed = []
    for n in range(steps):
        rate = 3.0 * math.sin(2 * math.pi * 40 * n * dt)
        cpg.step(dt, [0.0] * 4, [rate] * 4, True, True)
        feed.append(float(cpg.feedback_extensor[0]))
    tail = feed[steps // 2:]
    return max(tail) - min(tail)


@pytest.mark.parametrize('cpg_type, params_type', [(MatsuokaCpg, MatsuokaCpgParams),
                                                    (VanDerPolCpg, VanDerPolCpgParams)])
@pytest.mark.filterwarnings('ignore::cpg_generator.conditions.OscillationConditionWarning')
def test_both_models_feed_back_the_filtered_velocity(cpg_type, params_type):
    """T = 0 feeds K_hd times the ripple back (the thesis); T = 20 ms passes a 40 Hz ripple
    with the first-order gain 1 / sqrt(1 + (2 pi f T)^2) = 0.195."""
    k_hd = params_type().feedback_hip_velocity_gain
    raw = _feedback_ripple(cpg_type(params_type()))
    filtered = _feedback_ripple(cpg_type(params_type(feedback_velocity_time_constant=0.02)))
    assert raw == pytest.approx(2 * 3.0 * k_hd, rel=0.01)
    gain = 1.0 / math.sqrt(1.0 + (2 * math.pi * 40 * 0.02) ** 2)
    assert filtered == pytest.approx(gain * raw, rel=0.05)


def test_the_time_constant_changes_at_run_time_without_a_reset():
    cpg = MatsuokaCpg(MatsuokaCpgParams(), warn=False)
    cpg.step(0.001, [0.0] * 4, [1.0] * 4, True, True)
    t = cpg.time
    cpg.set_parameter('feedback_velocity_time_constant', 0.01)
    assert cpg.params.feedback_velocity_time_constant == 0.01
    assert cpg.time == t
    with pytest.raises(ValueError, match='feedback_velocity_time_constant'):
        cpg.set_parameter('feedback_velocity_time_constant', 0.5)
