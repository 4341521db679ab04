"""Stance gating of the CPG feedback (thesis section 5.5.2).

The eq. 5.8-5.9 feedback of a leg is active only while that leg supports the body. cpg_node
and the in-process harness both decide stance with `leg_in_stance`, so they agree.
"""

STANCE_FORCE_THRESHOLD_N = 5.0
"""Default foot normal force above which a leg counts as in stance [N] (the robot weighs
27.5 N, so a foot carrying a fifth of it is on the ground)."""

STANCE_FORCE_THRESHOLD_RANGE_N = (0.0, 1000.0)
"""Allowed values of the threshold [N] (cpg_node's stance_force_threshold, the harness)."""


def leg_in_stance(normal_force: float, threshold: float = STANCE_FORCE_THRESHOLD_N) -> bool:
    """True when the foot's normal force [N] exceeds `threshold` [N]."""
    return normal_force > threshold
