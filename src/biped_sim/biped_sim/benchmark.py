"""Speed of the simulator core: ``python -m biped_sim.benchmark [--seconds S] [--terrain K]``.

Prints, for the standing robot: MuJoCo ``mj_step`` steps/s of the model (native sole contact
off, as in BipedSim), physics steps/s including the explicit ground model (both with the cost
of the holding PD that keeps the robot up subtracted), and the wall time of one
``BipedSim.step()`` at the default 1 ms control period (two 0.5 ms physics steps) with the
holding PD computed in the loop, as the closed loop would.
"""

from __future__ import annotations

import argparse
import sys
import time

import mujoco
import numpy as np

from biped_sim.simulator import BipedSim
from biped_sim.terrain import TERRAIN_KINDS, TerrainSpec

HOLD_KP = np.array([50.0, 50.0, 50.0, 20.0, 20.0] * 2)
HOLD_KD = np.array([1.0, 1.0, 1.0, 0.5, 0.5] * 2)


def _terrain(kind):
    if kind == 'slope':
        return TerrainSpec('slope', slope_deg=10.0)
    if kind == 'slope_down_up':
        return TerrainSpec('slope_down_up', slope_deg=10.0)
    if kind == 'uneven':
        return TerrainSpec('uneven', roughness_m=0.01, seed=0)
    return TerrainSpec()


def measure(seconds=5.0, kind='level'):
    """Return a dict of speeds for ``seconds`` of simulated standing on terrain ``kind``."""
    sim = BipedSim(terrain=_terrain(kind))
    model, data = sim.model, sim.data
    steps = int(round(seconds / sim.physics_timestep))

    # A holding PD written to data.ctrl every physics step keeps the robot standing (a fallen
    # robot on rough ground costs MuJoCo native cushion contacts); its cost is timed alone too.
    target = sim.joint_positions.copy()
    torques = np.zeros(10)
    positions, velocities, ctrl = data.qpos[7:17], data.qvel[6:16], data.ctrl

    def hold():
        np.subtract(target, positions, out=torques)
        np.multiply(torques, HOLD_KP, out=torques)
        np.subtract(torques, HOLD_KD * velocities, out=ctrl)

    start = time.perf_counter()
    for _ in range(steps):
        hold()
    pd_cost = (time.perf_counter() - start) / steps

    sim.reset()
    start = time.perf_counter()
    for _ in range(steps):
        hold()
        mujoco.mj_step(model, data)
    raw = steps / (time.perf_counter() - start - steps * pd_cost)

    # Physics with the explicit ground model, as BipedSim steps it.
    sim.reset()
    apply_ground = sim.ground.apply
    start = time.perf_counter()
    for _ in range(steps):
        hold()
        mujoco.mj_step2(model, data)
        mujoco.mj_step1(model, data)
        apply_ground()
    with_ground = steps / (time.perf_counter() - start - steps * pd_cost)

    # Full control tick with a holding PD in the loop (PD cost included here).
    sim.reset()
    ticks = int(round(seconds / sim.control_period))
    start = time.perf_counter()
    for _ in range(ticks):
        np.subtract(target, sim.joint_positions, out=torques)
        torques *= HOLD_KP
        torques -= HOLD_KD * sim.joint_velocities
        sim.step(torques)
    per_tick = (time.perf_counter() - start) / ticks
    return {
        'terrain': kind,
        'raw_mj_step_per_s': raw,
        'physics_steps_with_ground_per_s': with_ground,
        'step_call_us': per_tick * 1e6,
        'real_time_factor': sim.control_period / per_tick,
        'standing': not sim.fall_status()[0],
    }


def main(argv=None):
    """Command-line entry: print the measured speeds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=5.0, help='simulated time per test')
    parser.add_argument('--terrain', choices=TERRAIN_KINDS, default='level')
    args = parser.parse_args(argv)
    if not 0.01 <= args.seconds <= 1000.0:
        parser.error(f'--seconds={args.seconds} is outside [0.01, 1000]')
    result = measure(args.seconds, args.terrain)
    print(f"terrain {result['terrain']}")
    print(f"raw mj_step:                 {result['raw_mj_step_per_s']:10.0f} steps/s")
    print(f"physics + explicit ground:   {result['physics_steps_with_ground_per_s']:10.0f} "
          'steps/s')
    print(f"BipedSim.step (1 ms, PD):    {result['step_call_us']:10.1f} us/tick "
          f"= {result['real_time_factor']:.1f}x real time")
    if not result['standing']:
        print('warning: the robot fell during the timing run', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
