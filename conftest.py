"""Each pytest-xdist worker runs its ROS graphs in a ROS_DOMAIN_ID of its own.

scripts/test claims one domain per worker (scripts/domain.sh) and exports them in
CPG_TEST_DOMAIN_IDS; worker gwK takes the K-th before any test starts a node, so two graphs
of one run never see each other.

SIGINT gets its default action back if the suite was started with it ignored (as a shell
without job control starts a background job, `scripts/test &` in a script): an ignored signal
is inherited across exec, so the tools the tests interrupt (oscillator_lab, scripts/walk,
whose bash cannot trap a signal ignored on entry) would never see their Ctrl-C.
"""
import os
import signal

import pytest


def pytest_configure(config):
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    worker = os.environ.get('PYTEST_XDIST_WORKER')
    if not worker:
        return
    domains = os.environ.get('CPG_TEST_DOMAIN_IDS', '').split()
    index = int(worker.removeprefix('gw'))
    if index >= len(domains):
        raise pytest.UsageError(
            f'worker {worker} has no ROS_DOMAIN_ID of its own (CPG_TEST_DOMAIN_IDS='
            f'{" ".join(domains) or "unset"}); run the tests through scripts/test, which '
            'claims one per worker, or with -n 0')
    os.environ['ROS_DOMAIN_ID'] = domains[index]
