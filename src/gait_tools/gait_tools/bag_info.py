"""bag_info: topics, types, message counts and duration of a rosbag2, for machines without
ros2cli (where it exists, `ros2 bag info BAG` says the same).

    bag_info BAG [--json]
"""
from __future__ import annotations

import argparse
import json
import sys

from gait_tools.bag import bag_summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog='bag_info', description=__doc__.split('\n')[0])
    parser.add_argument('bag', help='the bag folder (holding metadata.yaml)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        summary = bag_summary(args.bag)
    except Exception as exc:  # noqa: BLE001 - any unreadable bag: say why and exit 1
        print(f'bag_info: cannot read {args.bag}: {exc}', file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"Bag:       {summary['path']}")
    print(f"Duration:  {summary['duration_s']:.3f} s")
    print(f"Messages:  {summary['messages']}")
    print('Topics:')
    width = max((len(t) for t in summary['topics']), default=0)
    for topic, info in summary['topics'].items():
        print(f"  {topic:<{width}}  {info['count']:>8}  {info['type']}")
    return 0


if __name__ == '__main__':
    sys.exit(main())
