"""composed_graph: the loop's three nodes in one process, on one executor.

    composed_graph --ros-args --params-file PRESET.yaml [-p NAME:=VALUE ...]

cpg_node, posture_controller_node and biped_sim_node, the same classes as their own
executables, built in that order in one process and spun by one executor (rclpy's way to
compose Python nodes: several nodes added to one executor). Every `-p` applies to each node
that declares that parameter (`mode` to all three, `duration` to the simulator alone); a
params file gives each node its own section. Topics, parameters, services and the bag contract
are those of the separate nodes; messages between them still go through DDS (Fast DDS delivers
within a process without the network stack). The process ends when the simulator's
`duration` is reached, or on SIGINT/SIGTERM; exit codes as every node's (0, 1, 2).

`scripts/walk --composed` runs it in place of the three processes (the recorder stays its own
process). Separate processes stay the default: a controller restarted alone, or pointed at a
robot, is the design's point.
"""
from __future__ import annotations

import sys
import time

from biped_sim.biped_sim_node import BipedSimNode
from cpg_generator.cpg_node import CpgNode
from node_support.executor import run_nodes
from posture_controller.posture_controller_node import PostureControllerNode


#: After the simulator's last state, the other two nodes go on for this long [s] so that they
#: answer it (targets and command) as separate processes do before walk stops them.
ANSWER_LAST_STATE_S = 0.3


class SimulatorDone:
    """`done(nodes)` for run_nodes: true ANSWER_LAST_STATE_S after the simulator is done."""

    def __init__(self) -> None:
        self.since: float | None = None

    def __call__(self, nodes) -> bool:
        if self.since is None:
            if not nodes[-1].done:
                return False
            self.since = time.monotonic()
        return time.monotonic() - self.since >= ANSWER_LAST_STATE_S


def main(args=None) -> int:
    return run_nodes([CpgNode, PostureControllerNode, BipedSimNode], 'composed_graph', args,
                     done=SimulatorDone())


if __name__ == '__main__':
    sys.exit(main())
