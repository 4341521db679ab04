"""StampPairing: a tick is ready only when every input carries the primary's stamp."""
import pytest

from node_support.sync import StampPairing


def test_ready_only_when_all_inputs_share_the_primary_stamp_in_any_order():
    pairing = StampPairing(['joints', 'imu', 'targets'], primary='joints')
    assert not pairing.put('imu', 1000, 'imu@1')
    assert not pairing.put('joints', 1000, 'joints@1')
    assert pairing.missing() == ['targets']
    assert pairing.put('targets', 1000, 'targets@1')
    assert pairing.take() == {'joints': 'joints@1', 'imu': 'imu@1', 'targets': 'targets@1'}
    assert not pairing.ready()  # a tick is taken once
    # the next tick, primary last this time
    pairing.put('targets', 2000, 'targets@2')
    pairing.put('imu', 2000, 'imu@2')
    assert pairing.put('joints', 2000, 'joints@2')
    assert pairing.take()['targets'] == 'targets@2'


def test_a_stale_input_blocks_the_tick():
    pairing = StampPairing(['joints', 'targets'], primary='joints')
    pairing.put('targets', 1000, 't1')
    assert not pairing.put('joints', 2000, 'j2')
    assert pairing.missing() == ['targets']
    with pytest.raises(RuntimeError):
        pairing.take()


def test_unknown_primary_is_rejected():
    with pytest.raises(ValueError, match='primary'):
        StampPairing(['a'], primary='b')


def test_a_skipped_tick_is_not_answered_later():
    pairing = StampPairing(['joints', 'targets'], primary='joints')
    pairing.put('joints', 1000, 'j1')
    pairing.skip()
    assert not pairing.put('targets', 1000, 't1')


def test_a_lagged_input_pairs_with_the_state_lag_before_the_first_ones_with_the_first():
    """lag 1: state t with the targets of the state before (the first state with its own),
    whether those come before or after newer targets; re-sent copies of a state do not move
    the lag on."""
    pairing = StampPairing(['joints', 'imu', 'targets'], primary='joints', lagged=['targets'],
                           lag=1)
    pairing.put('imu', 0, 'imu@0')
    assert not pairing.put('joints', 0, 'joints@0')
    assert pairing.missing() == ['targets'] and pairing.wanted('targets') == 0
    assert pairing.put('targets', 0, 'targets@0')
    assert pairing.take() == {'joints': 'joints@0', 'imu': 'imu@0', 'targets': 'targets@0'}
    # state 1: the targets of state 0, held since; those of 1 may come first or not at all
    pairing.put('imu', 1, 'imu@1')
    assert pairing.put('joints', 1, 'joints@1')
    assert pairing.wanted('targets') == 0
    assert pairing.take()['targets'] == 'targets@0'
    pairing.put('joints', 1, 'joints@1 again')   # a re-sent copy: taken already
    assert not pairing.ready()
    # state 2 before the targets of 1: it waits for them, not for those of 2
    pairing.put('imu', 2, 'imu@2')
    assert not pairing.put('joints', 2, 'joints@2')
    assert pairing.missing() == ['targets']
    assert not pairing.put('targets', 2, 'targets@2')   # not before those of 1 ...
    assert pairing.put('targets', 1, 'targets@1')       # ... which complete it
    assert pairing.take()['targets'] == 'targets@1'
    assert pairing.latest('targets') == 'targets@1' and pairing.stamp('targets') == 1


def test_lag_two_waits_two_states_and_lag_zero_is_the_plain_pairing():
    pairing = StampPairing(['joints', 'targets'], primary='joints', lagged=['targets'], lag=2)
    answers = []
    for t in range(5):
        pairing.put('targets', t, f'targets@{t}')   # the CPG ahead: its targets already here
        assert pairing.put('joints', t, f'joints@{t}')
        answers.append(pairing.take()['targets'])
    assert answers == ['targets@0', 'targets@0', 'targets@0', 'targets@1', 'targets@2']
    plain = StampPairing(['joints', 'targets'], primary='joints', lagged=['targets'], lag=0)
    plain.put('targets', 0, 'targets@0')
    assert not plain.put('joints', 1, 'joints@1')


def test_a_lagged_primary_or_a_negative_lag_is_rejected():
    with pytest.raises(ValueError, match='lagged'):
        StampPairing(['a', 'b'], primary='a', lagged=['a'], lag=1)
    with pytest.raises(ValueError, match='lag=-1'):
        StampPairing(['a', 'b'], primary='a', lagged=['b'], lag=-1)
