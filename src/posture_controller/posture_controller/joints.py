"""Joint-name contract and the name -> index lookup used to read JointState messages.

The names come from node_support.joints, the graph's one joint-name contract (pure Python, no
rclpy). Every core array of length 10 is in ``JOINT_NAMES`` order; the CPG targets (length 4)
are in ``CPG_JOINT_NAMES`` order.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from node_support.joints import CPG_JOINT_NAMES, JOINT_NAMES  # noqa: F401 (re-exported)

# Indices into JOINT_NAMES, so that the controller never searches names on the hot path.
L_HIP_ROLL, L_HIP_PITCH, L_KNEE, L_ANKLE_PITCH, L_ANKLE_ROLL = range(5)
R_HIP_ROLL, R_HIP_PITCH, R_KNEE, R_ANKLE_PITCH, R_ANKLE_ROLL = range(5, 10)

# Indices into CPG_JOINT_NAMES.
CPG_L_HIP, CPG_L_KNEE, CPG_R_HIP, CPG_R_KNEE = range(4)


def joint_index_map(names: Sequence[str],
                    required: Sequence[str] = JOINT_NAMES) -> np.ndarray:
    """Return, for each name in ``required``, its index in ``names``.

    ``names`` is the name list of a message (e.g. ``sensor_msgs/JointState.name``) in any
    order; names not in ``required`` are ignored. The result is a read-only ``numpy.intp``
    array of ``len(required)``, so ``values[index_map]`` (or ``numpy.take(values, index_map,
    out=buffer)``) reorders a message's values into ``required`` order.

    Raises ValueError naming every missing required joint, or a required joint that
    appears more than once (the message would be ambiguous).
    """
    position_of: dict[str, int] = {}
    duplicated: list[str] = []
    for index, name in enumerate(names):
        if name in position_of:
            duplicated.append(name)
        else:
            position_of[name] = index
    missing = [name for name in required if name not in position_of]
    if missing:
        raise ValueError(
            f'joint names missing from the message: {", ".join(missing)} '
            f'(message has {len(names)} names: {", ".join(map(str, names))})')
    ambiguous = sorted(set(duplicated).intersection(required))
    if ambiguous:
        raise ValueError(f'joint names listed more than once: {", ".join(ambiguous)}')
    index_map = np.fromiter((position_of[name] for name in required), dtype=np.intp,
                            count=len(required))
    index_map.setflags(write=False)
    return index_map


class JointIndexCache:
    """Cache of :func:`joint_index_map` that recomputes only when the name list changes.

    Publishers normally send the same name list in every message; comparing it with the
    previous list (a few hundred nanoseconds for ten names) is much cheaper than
    rebuilding the map.
    """

    def __init__(self, required: Sequence[str] = JOINT_NAMES) -> None:
        """Create an empty cache for the joints in ``required`` (kept in that order)."""
        self._required = tuple(required)
        self._names: list[str] | None = None
        self._index_map: np.ndarray | None = None

    @property
    def required(self) -> tuple[str, ...]:
        """The joint names the cached map resolves, in output order."""
        return self._required

    def lookup(self, names: Sequence[str]) -> np.ndarray:
        """Return the index map for ``names``; same errors as :func:`joint_index_map`."""
        if not isinstance(names, list):
            names = list(names)
        if self._index_map is None or names != self._names:
            index_map = joint_index_map(names, self._required)
            # Store only after success, so a bad message does not poison the cache.
            self._names = list(names)
            self._index_map = index_map
        return self._index_map
