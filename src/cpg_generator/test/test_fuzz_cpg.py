"""Property tests of the CPG cores: any finite input gives finite output or a clear exception.

MatsuokaCpg.step and VanDerPolCpg.step with random finite angles, rates, dt and stance under
random in-range parameter sets (create_cpg), run-time parameter changes in between; and
create_cpg with out-of-range or wrong-type values.
"""

import math
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import assume, event, given, settings, strategies as st

from cpg_generator import MAX_STEP_DT, CpgDivergedError, create_cpg
from cpg_generator.conditions import OscillationConditionWarning
from cpg_generator.params import PARAMETER_SPECS, parameter_names

MODELS = ('matsuoka', 'van_der_pol')
#: Magnitudes up to 1e300 keep the sum of the nine step inputs finite (step checks them with
#: one sum); beyond that see test_overflowing_inputs_are_named_in_the_error.
#: Each step draws its angles and rates within one of these magnitudes [rad, rad/s], so that
#: plausible steps are common and absurd ones still come up.
MAGNITUDES = (3.0, 3.0, 1e3, 1e300)
#: One step in LONG_STEP_ODDS draws its dt up to MAX_STEP_DT (up to 500 substeps), the others
#: up to 5 ms: long steps are covered (about 200 in a run) without making most of the run's time.
LONG_STEP_ODDS = 10
STATE_FIELDS = ('u_extensor', 'u_flexor', 'v_extensor', 'v_flexor', 'y_extensor', 'y_flexor',
                'feedback_extensor', 'feedback_flexor', 'targets')


def in_range(spec):
    if spec.type is str:
        return st.sampled_from(spec.choices)
    return st.floats(spec.min, spec.max)


@st.composite
def parameter_sets(draw):
    """A model and a random value, within its range, for every parameter it reads."""
    model = draw(st.sampled_from(MODELS))
    values = {name: draw(in_range(PARAMETER_SPECS[name])) for name in parameter_names(model)
              if name != 'model'}
    values['model'] = model
    if model == 'van_der_pol':
        for joint in ('hip', 'knee'):   # the mapping needs min < max; keep most sets valid
            low, high = f'vdp_{joint}_angle_min', f'vdp_{joint}_angle_max'
            values[low], values[high] = sorted((values[low], values[high]))
    return values


@st.composite
def steps(draw):
    """One step's inputs and, sometimes, a run-time parameter change before it."""
    change = None
    if draw(st.integers(0, 4)) == 0:
        name = draw(st.sampled_from(sorted(n for n, s in PARAMETER_SPECS.items() if s.runtime)))
        change = (name, draw(in_range(PARAMETER_SPECS[name])))
    bound = draw(st.sampled_from(MAGNITUDES))
    joint_value = st.floats(-bound, bound)
    dt = draw(st.floats(0.0, MAX_STEP_DT) if draw(st.integers(1, LONG_STEP_ODDS)) == 1
              else st.floats(0.0, 0.005))
    return (change, dt, draw(st.lists(joint_value, min_size=4, max_size=4)),
            draw(st.lists(joint_value, min_size=4, max_size=4)), draw(st.booleans()),
            draw(st.booleans()))


def build(values):
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        return create_cpg(values)


def assert_state_finite(cpg):
    for field in STATE_FIELDS:
        values = np.asarray(getattr(cpg, field))
        assert values.shape == (4,) and np.all(np.isfinite(values)), (field, values)
    assert math.isfinite(cpg.frequency_hz) and cpg.frequency_hz >= 0.0
    assert math.isfinite(cpg.tonic_input)


@settings(max_examples=250, deadline=None, database=None)
@given(values=parameter_sets(), sequence=st.lists(steps(), min_size=1, max_size=15))
def test_finite_inputs_give_finite_targets_or_a_divergence_error(values, sequence):
    try:
        cpg = build(values)
    except ValueError as exc:   # only the unordered Van der Pol angle range may be refused
        assert values['model'] == 'van_der_pol' and 'must be below' in str(exc), exc
        return
    assert_state_finite(cpg)
    for change, dt, angles, rates, stance_left, stance_right in sequence:
        if change is not None and change[0] in parameter_names(cpg.model):
            cpg.set_parameter(*change)
        try:
            targets = cpg.step(dt, angles, rates, stance_left, stance_right)
        except CpgDivergedError:
            event(f'{cpg.model}: diverged')
            # a clear error, and it stays: no silent inf/NaN until reset()
            assert cpg.diverged
            with pytest.raises(CpgDivergedError):
                cpg.step(0.001, [0.0] * 4, [0.0] * 4, False, False)
            cpg.reset()
            assert not cpg.diverged
            assert_state_finite(cpg)
            return
        assert np.all(np.isfinite(targets)), (dt, angles, rates, targets)
        assert_state_finite(cpg)
    event(f'{cpg.model}: every step finite')


def out_of_range(spec):
    """Values a float spec must refuse: outside its range, non-finite, or not a number."""
    below = st.floats(max_value=spec.min, exclude_max=True, allow_nan=False,
                      allow_infinity=False)
    above = st.floats(min_value=spec.max, exclude_min=True, allow_nan=False,
                      allow_infinity=False)
    return st.one_of(below, above, st.sampled_from([math.nan, math.inf, -math.inf]),
                     st.text(max_size=5), st.none(), st.booleans(), st.just([1.0]))


@st.composite
def bad_values(draw):
    name = draw(st.sampled_from(sorted(n for n in PARAMETER_SPECS if n != 'model')))
    spec = PARAMETER_SPECS[name]
    if spec.type is str:
        value = draw(st.one_of(st.text(max_size=8), st.integers(), st.none()))
        assume(value not in spec.choices)
    else:
        value = draw(out_of_range(spec))
    return spec.models[0], name, value


@settings(max_examples=300, deadline=None, database=None)
@given(case=bad_values())
def test_out_of_range_or_wrong_type_parameters_raise_value_error_naming_them(case):
    model, name, value = case
    with pytest.raises(ValueError) as error:
        build({'model': model, name: value})
    assert name in str(error.value)


@pytest.mark.parametrize('model', MODELS)
def test_overflowing_inputs_are_named_in_the_error(model):
    cpg = build({'model': model})
    with pytest.raises(ValueError, match=r'joint_angles\[l_hip_pitch\]=1e\+308 is too large'):
        cpg.step(0.001, [1e308, 1e308, 0.0, 0.0], [0.0] * 4, True, True)
    with pytest.raises(ValueError, match=r'joint_velocities\[r_knee\]=-1.7e\+308 is too'):
        cpg.step(0.001, [0.0] * 4, [-1e308, 0.0, 0.0, -1.7e308], True, True)


HUGE_DT = """
import sys, time, warnings
warnings.simplefilter('ignore')
from cpg_generator import create_cpg
cpg = create_cpg({'model': sys.argv[1]})
start = time.monotonic()
try:
    cpg.step(1e7, [0.0] * 4, [0.0] * 4, True, True)
    print('returned', time.monotonic() - start)
except ValueError as exc:
    print('refused', exc)
"""


@pytest.mark.parametrize('model', MODELS)
def test_a_huge_dt_is_refused(model):
    # in a subprocess: integrated, dt = 1e7 s would be 5e9 RK4 substeps (hours)
    try:
        run = subprocess.run([sys.executable, '-c', HUGE_DT, model], capture_output=True,
                             text=True, timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail('step(dt=1e7) still running after 30 s')
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith('refused dt=10000000.0 out of range [0, 1.0] (s)'), run.stdout


@pytest.mark.parametrize('model', MODELS)
def test_dt_up_to_the_maximum_is_integrated(model):
    cpg = build({'model': model})
    before = cpg.targets.copy()
    cpg.step(MAX_STEP_DT, [0.0] * 4, [0.0] * 4, False, False)
    assert cpg.time == MAX_STEP_DT and not np.array_equal(cpg.targets, before)
    with pytest.raises(ValueError, match='out of range'):
        cpg.step(np.nextafter(MAX_STEP_DT, 2.0), [0.0] * 4, [0.0] * 4, False, False)
