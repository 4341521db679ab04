"""Watch the robot on the explicit ground in MuJoCo's viewer (needs a display).

    python -m biped_sim.view [--terrain slope --slope-deg 10] [--hold]

Unlike ``python -m mujoco.viewer --mjcf=scene.xml`` (MuJoCo's native sole contact), this runs
``BipedSim`` with the thesis' spring-damper ground. With ``--hold`` a joint PD holds the home
pose; otherwise the motors are off and the robot collapses. Perturbations from the viewer
(double-click a link, Ctrl + right drag) act on every link but the feet.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from biped_sim.simulator import BipedSim
from biped_sim.terrain import TERRAIN_KINDS, TerrainSpec

HOLD_KP = np.array([50.0, 50.0, 50.0, 20.0, 20.0] * 2)
HOLD_KD = np.array([1.0, 1.0, 1.0, 0.5, 0.5] * 2)


def main(argv=None):
    """Command-line entry: open a passive viewer and step BipedSim at wall-clock pace."""
    parser = argparse.ArgumentParser(description='BipedSim in the MuJoCo viewer.')
    parser.add_argument('--terrain', choices=TERRAIN_KINDS, default='level')
    parser.add_argument('--slope-deg', type=float, default=10.0)
    parser.add_argument('--transition-m', type=float, default=1.0)
    parser.add_argument('--roughness-m', type=float, default=0.01)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--hold', action='store_true', help='hold the home pose with a PD')
    args = parser.parse_args(argv)
    try:
        terrain = TerrainSpec(args.terrain, slope_deg=args.slope_deg,
                              transition_m=args.transition_m, roughness_m=args.roughness_m,
                              seed=args.seed)
    except ValueError as error:
        parser.error(str(error))
    import mujoco.viewer  # imported here: it needs a display

    sim = BipedSim(terrain=terrain)
    target = sim.joint_positions.copy()
    torques = np.zeros(10)
    with mujoco.viewer.launch_passive(sim.model, sim.data) as viewer:
        wall_start = time.perf_counter()
        while viewer.is_running():
            if args.hold:
                np.subtract(target, sim.joint_positions, out=torques)
                torques *= HOLD_KP
                torques -= HOLD_KD * sim.joint_velocities
            sim.step(torques)
            # sync() zeroes xfrc_applied and writes the mouse perturbation there; BipedSim
            # rewrites only the feet's rows (ground force), so dragging works on other links.
            viewer.sync()
            lead = sim.time_ns * 1e-9 - (time.perf_counter() - wall_start)
            if lead > 0.0:
                time.sleep(lead)
    return 0


if __name__ == '__main__':
    sys.exit(main())
