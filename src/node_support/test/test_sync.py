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
