"""Property tests of BipedSim: any finite torques give a finite state or SimulationDiverged.

Random finite torques (up to 1e300 N m, clamped to random torque limits in (0, 1000] N m) and
random trunk pushes: after every step that returns, every state array is finite, the applied
torques are within the limits and time advanced by one control period; a blow-up raises
SimulationDiverged (never NaN in the state arrays of a step that returned), and reset()
brings back the home state.
"""

import numpy as np
from hypothesis import event, given, settings, strategies as st

from biped_sim import JOINT_NAMES, BipedSim, SimulationDiverged

STATE_ARRAYS = ('joint_positions', 'joint_velocities', 'joint_efforts', 'imu_orientation',
                'imu_angular_velocity', 'imu_linear_acceleration', 'left_foot_wrench',
                'right_foot_wrench', 'trunk_position', 'trunk_orientation',
                'trunk_linear_velocity', 'trunk_angular_velocity')
#: Each step draws its torques within one of these magnitudes [N m].
MAGNITUDES = (5.0, 50.0, 1000.0, 1e300)


def snapshot(sim):
    return {name: np.array(getattr(sim, name)) for name in STATE_ARRAYS}


def assert_finite(sim, where):
    for name in STATE_ARRAYS:
        values = getattr(sim, name)
        assert np.all(np.isfinite(values)), (where, name, values)


@st.composite
def torque_sequences(draw):
    steps = []
    for _ in range(draw(st.integers(1, 40))):
        bound = draw(st.sampled_from(MAGNITUDES))
        torques = draw(st.lists(st.floats(-bound, bound), min_size=10, max_size=10))
        push = None
        if draw(st.integers(0, 9)) == 0:   # now and then a push on the trunk
            push = draw(st.lists(st.floats(-1e4, 1e4), min_size=6, max_size=6))
        steps.append((torques, push))
    return steps


limits_strategy = st.one_of(st.none(),
                            st.lists(st.floats(1e-3, 1000.0), min_size=10, max_size=10))


@settings(max_examples=120, deadline=None, database=None)
@given(limits=limits_strategy, sequence=torque_sequences())
def test_finite_torques_give_a_finite_state_or_simulation_diverged(limits, sequence):
    sim = BipedSim(torque_limits=limits)
    home = snapshot(sim)
    bound = sim.torque_limits * (1.0 + 1e-12)
    for index, (torques, push) in enumerate(sequence):
        if push is not None:
            sim.set_trunk_wrench(push[:3], push[3:], sim.time_ns + 5_000_000)
        before = sim.time_ns
        try:
            sim.step(torques)
        except SimulationDiverged:
            event('diverged')
            break
        assert sim.time_ns == before + 1_000_000
        assert_finite(sim, f'step {index}')
        assert np.all(np.abs(sim.joint_efforts) <= bound), (sim.joint_efforts, bound)
        fallen, reason = sim.fall_status()
        assert isinstance(fallen, bool) and isinstance(reason, str)
    else:
        event('every step finite')
    sim.reset()
    again = snapshot(sim)
    for name in STATE_ARRAYS:
        assert np.array_equal(again[name], home[name]), name


def test_bang_bang_torques_at_the_largest_limits_diverge_cleanly_and_reset_recovers():
    """The blow-up the node must survive: 1000 N m bang-bang on the 2.8 kg robot."""
    sim = BipedSim(torque_limits=[1000.0] * len(JOINT_NAMES))
    home = snapshot(sim)
    rng = np.random.default_rng(0)
    diverged = False
    for _ in range(500):
        try:
            sim.step(rng.choice([-1000.0, 1000.0], size=len(JOINT_NAMES)))
        except SimulationDiverged as exc:
            assert 'reset()' in str(exc)
            diverged = True
            break
        assert_finite(sim, 'before the divergence')
    assert diverged, 'the physics did not blow up'
    sim.reset()
    assert sim.time_ns == 0
    for name in STATE_ARRAYS:
        assert np.array_equal(getattr(sim, name), home[name]), name
    for _ in range(200):
        sim.step(np.zeros(len(JOINT_NAMES)))
    assert_finite(sim, 'after the reset')
