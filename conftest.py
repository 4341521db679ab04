"""Each pytest-xdist worker runs its ROS graphs in a ROS_DOMAIN_ID of its own.

scripts/test claims one domain per worker (scripts/domain.sh) and exports them in
CPG_TEST_DOMAIN_IDS; worker gwK takes the K-th before any test starts a node, so two graphs
of one run never see each other.
"""
import os

import pytest


def pytest_configure(config):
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
