"""Parameters declared from a spec table: descriptors, start-up validation, live changes."""
import pytest
import rclpy
from rclpy.parameter import Parameter

from node_support.parameters import ParameterError, declare, describe, on_set_callback
from node_support.spec import ParameterSpec, check

SPECS = [ParameterSpec('gain', float, 2.0, 'N m/rad', 'a gain', 0.0, 10.0, runtime=True),
         ParameterSpec('model', str, 'a', '', 'a model', runtime=False)]


def validate(name, value):
    if name == 'gain':
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not 0.0 <= value <= 10.0:
            raise ValueError(f'gain={value!r} out of range [0.0, 10.0] (N m/rad)')
        return float(value)
    return value


def make_node(context, overrides=()):
    return rclpy.create_node('spec_test', context=context,
                             parameter_overrides=[Parameter(n, value=v) for n, v in overrides])


def test_descriptor_carries_unit_range_and_read_only():
    gain = describe(SPECS[0])
    assert gain.description == 'a gain [N m/rad]'
    assert (gain.floating_point_range[0].from_value, gain.floating_point_range[0].to_value) \
        == (0.0, 10.0)
    assert describe(SPECS[1]).read_only


def test_declare_returns_validated_values_and_accepts_an_int_for_a_float(context):
    node = make_node(context, [('gain', 3)])
    assert declare(node, SPECS, validate) == {'gain': 3.0, 'model': 'a'}
    node.destroy_node()


def test_bad_start_up_value_names_parameter_value_and_range(context):
    node = make_node(context, [('gain', 'x')])
    with pytest.raises(ParameterError, match=r"gain='x' out of range \[0.0, 10.0\]"):
        declare(node, SPECS, validate)
    node.destroy_node()


def test_live_change_is_validated_and_a_rejected_change_keeps_the_old_value(context):
    node = make_node(context)
    declare(node, SPECS, validate)
    applied = []
    node.add_on_set_parameters_callback(
        on_set_callback(SPECS, validate, lambda n, v: applied.append((n, v))))
    ok = node.set_parameters([Parameter('gain', value=4)])[0]
    assert ok.successful and applied == [('gain', 4.0)]
    bad = node.set_parameters([Parameter('gain', value=-1.0)])[0]
    assert not bad.successful and 'gain' in bad.reason
    assert node.get_parameter('gain').value == 4
    assert applied == [('gain', 4.0)]
    read_only = node.set_parameters([Parameter('model', value='b')])[0]
    assert not read_only.successful and node.get_parameter('model').value == 'a'
    node.destroy_node()


def test_check_names_parameter_value_and_what_is_allowed():
    limit = ParameterSpec('limit', float, 1.0, 'm', 'a length', 0.0, 0.3)
    assert check(limit, 0) == 0.0 and isinstance(check(limit, 0), float)
    for bad, text in ((0.5, "limit=0.5 out of range; allowed: [0.0, 0.3] (m)"),
                      ('abc', "limit='abc' is not a number; allowed: [0.0, 0.3] (m)"),
                      (True, 'limit=True is not a number'),
                      (float('nan'), 'limit=nan out of range')):
        with pytest.raises(ValueError, match=text.replace('[', r'\[').replace('(', r'\(')
                           .replace(')', r'\)').replace(']', r'\]')):
            check(limit, bad)
    mode = ParameterSpec('mode', str, 'sync', '', 'a mode', choices=('sync', 'realtime'))
    assert check(mode, 'realtime') == 'realtime'
    with pytest.raises(ValueError, match=r"mode=5: allowed: one of \['sync', 'realtime'\]"):
        check(mode, 5)
    limits = ParameterSpec('limits', list, [1.0] * 3, 'N m', 'limits', item=float, length=3)
    assert check(limits, [1, 2, 3]) == [1.0, 2.0, 3.0]
    for bad, text in ((5.0, 'limits=5.0 is not a list; allowed: a list of 3 numbers'),
                      ([1.0], 'limits=[1.0] has 1 items'),
                      ([1.0, 'x', 2.0], "limits[1]='x' is not a number")):
        with pytest.raises(ValueError, match=text.replace('[', r'\[').replace(']', r'\]')):
            check(limits, bad)
    pose = ParameterSpec('pose', list, [], 'rad', 'pose', item=float, length=2, allow_empty=True)
    assert check(pose, []) == [] and check(pose, [0.1, 0.2]) == [0.1, 0.2]
    topics = ParameterSpec('topics', list, ['/a'], '', 'topics', item=str)
    with pytest.raises(ValueError, match="topics=\\[5, 6\\]: 5 is not a string"):
        check(topics, [5, 6])


def test_a_bad_start_up_value_of_the_wrong_type_gets_the_range_appended(context):
    # a core validator whose message omits the range: declare appends it
    def terse(name, value):
        if not isinstance(value, float):
            raise ValueError(f'{name}={value!r} is not a number')
        return value
    node = make_node(context, [('gain', 'x')])
    with pytest.raises(ParameterError, match=r"gain='x' is not a number; allowed: \[0.0, 10.0\]"):
        declare(node, SPECS[:1], terse)
    node.destroy_node()
