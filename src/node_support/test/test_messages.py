"""The shared message checks name the first non-finite field as a user would look it up."""
import math
from types import SimpleNamespace as Msg

from node_support.messages import WRENCH_TOPICS, non_finite, wrench_problem


def vector(x=0.0, y=0.0, z=0.0):
    return Msg(x=x, y=y, z=z)


def test_non_finite_names_the_first_bad_value():
    assert non_finite('/joint_states', 'position', ['a', 'b'], [0.0, 1.0]) is None
    assert non_finite('/joint_states', 'velocity', ['a', 'b', 'c'], [0.0, math.inf, math.nan]) \
        == '/joint_states velocity[b]=inf is not finite'


def test_wrench_problem_names_the_field():
    fine = Msg(force=vector(z=13.0), torque=vector())
    assert wrench_problem('/left_foot/wrench', fine) is None
    bad = Msg(force=vector(z=13.0), torque=vector(y=math.nan))
    assert wrench_problem(WRENCH_TOPICS['right_wrench'], bad) == \
        '/right_foot/wrench wrench.torque.y=nan is not finite'
