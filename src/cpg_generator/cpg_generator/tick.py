"""One control tick of the CPG: what cpg_node does per joint state, and the harness per period.

Both call :func:`cpg_tick`, so the ROS graph and the in-process harness (gait_tools.harness)
compute the same thing by construction.
"""
from __future__ import annotations

from cpg_generator.matsuoka import CpgDivergedError
from cpg_generator.stance import leg_in_stance


def cpg_tick(cpg, dt: float, angles, rates, left_force: float, right_force: float,
             stance_threshold: float) -> tuple[tuple[bool, bool], bool]:
    """Advance `cpg` by `dt` [s] with the hip/knee `angles` [rad] and `rates` [rad/s] as
    feedback (CPG_JOINT_NAMES order), each leg's feedback active while its foot's normal force
    [N] exceeds `stance_threshold` (thesis section 5.5.2, eq. 5.8-5.9).

    A CPG that diverges is reset to its initial state. Returns ((left_stance, right_stance),
    diverged); the targets are ``cpg.targets``. ValueError from the core's own input checks
    propagates (nothing is advanced).
    """
    stance = (leg_in_stance(left_force, stance_threshold),
              leg_in_stance(right_force, stance_threshold))
    try:
        cpg.step(dt, angles, rates, *stance)
    except CpgDivergedError:
        cpg.reset()
        return stance, True
    return stance, False
