"""gait_eval: run the closed loop in process and report how the biped walks.

    gait_eval [--terrain level|slope|slope_down_up|uneven] [--slope-deg D] [--transition-m X]
              [--roughness M] [--seed S] [--duration S] [--preset NAME | --params FILE.yaml]
              [--push-time T --push-impulse NS --push-direction forward|backward|left|right]
              [--json]

The same cores as biped_sim_node, cpg_node and posture_controller_node, composed in one
process (gait_tools.harness), at the nodes' control period. With --json, one JSON object on
stdout (keys documented in the README); otherwise a progress line on stderr and a readable
summary on stdout. A fall (trunk centre below biped_sim's fall_height above the ground, or
tilted past fall_tilt_deg) ends the run, and the metrics say so.
"""
from __future__ import annotations

import argparse
import json
import sys

from biped_sim.terrain import TERRAIN_KINDS, TerrainSpec

from gait_tools.harness import PUSH_DIRECTIONS, ClosedLoop, Push, load_preset

DEFAULT_PRESET = 'default'


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='gait_eval', description=__doc__.split('\n')[0])
    parser.add_argument('--terrain', choices=TERRAIN_KINDS, default='level')
    parser.add_argument('--slope-deg', type=float, default=10.0,
                        help="incline [deg]: 'slope' positive uphill; 'slope_down_up' uses "
                        'the magnitude (default 10)')
    parser.add_argument('--transition-m', type=float, default=1.0,
                        help="'slope_down_up': length of the downhill part [m] (default 1)")
    parser.add_argument('--roughness', type=float, default=0.003,
                        help="'uneven': height amplitude [m] (default 0.003)")
    parser.add_argument('--seed', type=int, default=0, help="'uneven': height-field seed")
    parser.add_argument('--duration', type=float, default=30.0, help='sim time [s] (30)')
    group = parser.add_mutually_exclusive_group()
    group.add_argument('--preset', default=None,
                       help=f'preset name in share/cpg_generator/config ({DEFAULT_PRESET})')
    group.add_argument('--params', default=None, help='a preset file (ROS 2 params YAML)')
    parser.add_argument('--push-time', type=float, default=None, help='push at [s]')
    parser.add_argument('--push-impulse', type=float, default=None, help='impulse [N s]')
    parser.add_argument('--push-direction', choices=list(PUSH_DIRECTIONS), default='forward')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    return parser


def terrain_from_args(args) -> TerrainSpec:
    """The TerrainSpec the command line asks for (ValueError names a bad value)."""
    slope = args.slope_deg if args.terrain in ('slope', 'slope_down_up') else 0.0
    return TerrainSpec(kind=args.terrain, slope_deg=slope, transition_m=args.transition_m,
                       roughness_m=args.roughness if args.terrain == 'uneven' else 0.0,
                       seed=args.seed)


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if (args.push_time is None) != (args.push_impulse is None):
        parser.error('--push-time and --push-impulse go together')
    try:
        terrain = terrain_from_args(args)
        preset = load_preset(args.params or args.preset or DEFAULT_PRESET)
        loop = ClosedLoop(preset, terrain)
        push = None if args.push_time is None else Push(args.push_time, args.push_impulse,
                                                        args.push_direction)
    except (ValueError, FileNotFoundError) as exc:
        print(f'gait_eval: error: {exc}', file=sys.stderr)
        return 2

    def progress(p):
        if not args.json:
            print(f"\r  t = {p['sim_time_s']:6.1f} s  distance {p['distance_m']:+7.3f} m  "
                  f"speed {p['speed_mps']:+6.3f} m/s  steps {p['steps']:4d}", end='',
                  file=sys.stderr, flush=True)

    try:
        result = loop.run(args.duration, push=push, progress=progress)
    except ValueError as exc:
        print(f'gait_eval: error: {exc}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('\ngait_eval: interrupted', file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps(result))
        return 0
    print('', file=sys.stderr)
    print(format_summary(result))
    return 0


def format_summary(r: dict) -> str:
    """A readable multi-line summary of a gait_eval result."""
    def fmt(value, unit='', digits=3):
        return 'n/a' if value is None else f'{value:.{digits}f}{unit}'
    lines = [
        f"fell:              {'yes, at ' + fmt(r['fall_time_s'], ' s') if r['fell'] else 'no'}",
        f"sim time:          {fmt(r['sim_time_s'], ' s', 2)}",
        f"distance:          {fmt(r['distance_m'], ' m')}",
        f"mean speed:        {fmt(r['mean_speed_mps'], ' m/s')}",
        f"steps:             {r['steps']} ({fmt(r['step_frequency_hz'], ' Hz', 2)})",
        f"CPG frequency:     {fmt(r['cpg_frequency_hz'], ' Hz', 2)}",
        f"stride CV:         {fmt(r['stride_cv'])}",
    ]
    for seg in r['segments'] or []:
        lines.append(f"  {seg['name']:<5} CPG {fmt(seg['cpg_frequency_hz'], ' Hz', 2)}, "
                     f"speed {fmt(seg['mean_speed_mps'], ' m/s')}")
    lines.append(f"wall time:         {fmt(r['wall_time_s'], ' s', 2)} "
                 f"(real-time factor {fmt(r['real_time_factor'], '', 1)})")
    return '\n'.join(lines)


if __name__ == '__main__':
    sys.exit(main())
