"""Joint-name contract and the name -> index mapping."""

import random
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import (  # noqa: E402
    CPG_JOINT_NAMES, JOINT_NAMES, JointIndexCache, joint_index_map,
)


def test_shuffled_names_with_extras_reorder_to_contract_order():
    names = list(JOINT_NAMES) + ['head_pan', 'l_toe', 'gripper']
    random.Random(3).shuffle(names)
    values = np.array([float(JOINT_NAMES.index(n)) if n in JOINT_NAMES else -99.0
                       for n in names])
    index_map = joint_index_map(names)
    assert index_map.dtype == np.intp
    np.testing.assert_array_equal(values[index_map], np.arange(10.0))
    out = np.empty(10)
    np.take(values, index_map, out=out)
    np.testing.assert_array_equal(out, np.arange(10.0))


def test_required_subset_and_order():
    names = ['r_knee', 'x', 'l_knee', 'l_hip_pitch', 'r_hip_pitch']
    np.testing.assert_array_equal(joint_index_map(names, CPG_JOINT_NAMES), [3, 2, 4, 0])


def test_missing_joints_are_named():
    names = [n for n in JOINT_NAMES if n not in ('l_knee', 'r_ankle_roll')]
    with pytest.raises(ValueError, match='l_knee, r_ankle_roll'):
        joint_index_map(names)


def test_duplicated_required_joint_is_rejected_but_duplicated_extra_is_not():
    with pytest.raises(ValueError, match='r_knee'):
        joint_index_map(list(JOINT_NAMES) + ['r_knee'])
    joint_index_map(list(JOINT_NAMES) + ['extra', 'extra'])


def test_map_is_read_only():
    index_map = joint_index_map(JOINT_NAMES)
    with pytest.raises(ValueError):
        index_map[0] = 3


def test_cache_reuses_until_names_change():
    cache = JointIndexCache()
    names = list(reversed(JOINT_NAMES))
    first = cache.lookup(names)
    assert cache.lookup(list(names)) is first  # equal list, new object: cached
    changed = ['extra'] + names
    second = cache.lookup(changed)
    assert second is not first
    np.testing.assert_array_equal(second, first + 1)


def test_cache_is_not_poisoned_by_a_bad_message():
    cache = JointIndexCache(CPG_JOINT_NAMES)
    good = list(CPG_JOINT_NAMES)
    first = cache.lookup(good)
    with pytest.raises(ValueError, match='r_knee'):
        cache.lookup(good[:3])
    assert cache.lookup(good) is first
    assert cache.required == CPG_JOINT_NAMES
