"""One control tick of the CPG: what cpg_node does per joint state, and the harness per period.

Both call :func:`cpg_tick`, so the ROS graph and the in-process harness (gait_tools.harness)
compute the same thing by construction.
"""
from __future__ import annotations

from node_support.stance import FeetStance

from cpg_generator.matsuoka import CpgDivergedError
from cpg_generator.speed import SpeedCommand


def cpg_tick(cpg, dt: float, angles, rates, left_force: float, right_force: float,
             feet: FeetStance, speed: SpeedCommand | None = None,
             t_ns: int = 0) -> tuple[tuple[bool, bool], bool]:
    """Advance `cpg` by `dt` [s] to the tick stamped `t_ns` [ns of sim time] with the hip/knee
    `angles` [rad] and `rates` [rad/s] as feedback (CPG_JOINT_NAMES order), each leg's feedback
    active while its foot is in stance (thesis section 5.5.2, eq. 5.8-5.9): `feet` is fed the
    feet's normal forces [N] and decides (node_support.stance, the rule every node uses). With
    a `speed` command (a preset with a gait table, cpg_generator.speed), its ramp moves first
    and the table's row at the ramped speed is what the CPG steps with.

    A CPG that diverges is reset to its initial state. Returns ((left_stance, right_stance),
    diverged); the targets are ``cpg.targets``. ValueError from the core's own input checks
    propagates (nothing is advanced).
    """
    stance = feet.update(left_force, right_force)
    if speed is not None:
        speed.update(t_ns, dt, cpg)
    try:
        cpg.step(dt, angles, rates, *stance)
    except CpgDivergedError:
        cpg.reset()
        return stance, True
    return stance, False
