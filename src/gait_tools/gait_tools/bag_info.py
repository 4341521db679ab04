"""bag_info: topics, types, message counts and duration of a rosbag2, for machines without
ros2cli (where it exists, `ros2 bag info BAG` says the same).

    bag_info BAG [--json] [--salvage]

--salvage reads the bag's MCAP files front to back (no metadata.yaml, index or footer
needed), up to the first truncated or corrupt record: what a crashed recorder left.

Exit status: 0; 2 for a bad option and for a bag that cannot be read (one line
`bag_info: cannot read BAG: ...`: missing, not a rosbag2, truncated or corrupt; a truncated
MCAP names --salvage).
"""
from __future__ import annotations

import json
import sys

from node_support.cli import ArgumentParser

from gait_tools.bag import BagReadError, bag_summary


def main(argv=None) -> int:
    parser = ArgumentParser(prog='bag_info', description=__doc__.split('\n')[0])
    parser.add_argument('bag', help='the bag folder (holding metadata.yaml) or an .mcap file')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--salvage', action='store_true',
                        help='read what can be read of a truncated MCAP (a crashed recording)')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        summary = bag_summary(args.bag, salvage=args.salvage)
    except BagReadError as exc:
        print(f'bag_info: {exc}', file=sys.stderr)
        return 2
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
    for note in summary.get('salvage', ()):
        print(f'Salvaged:  {note}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
