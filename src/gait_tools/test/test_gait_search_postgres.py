"""gait_search workers as separate processes on one study in a real PostgreSQL server.

The test makes a private cluster in a temporary folder (initdb, then pg_ctl with no TCP at all:
listen_addresses is empty, clients come through a Unix socket in that folder), runs two
gait_search processes on one study at the same time, as two machines would, and stops and
removes the cluster afterwards. Skipped, with the reason, only where there is no PostgreSQL
server to run (scripts/setup installs one where it can: root with apt).
"""
import glob
import os
import pwd
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from gait_tools.gait_search.study import study_runs
from gait_tools.harness import load_preset

CODE = 'import sys; from gait_tools.gait_search import main; sys.exit(main())'
TRIALS_PER_WORKER = 3


def _server_binary(name: str) -> str | None:
    found = shutil.which(name)
    if found:
        return found
    candidates = sorted(glob.glob(f'/usr/lib/postgresql/*/bin/{name}'))
    return candidates[-1] if candidates else None


@pytest.fixture
def postgres(tmp_path):
    """A PostgreSQL URL (psycopg2 through a Unix socket) of a private, throw-away cluster."""
    initdb, pg_ctl = _server_binary('initdb'), _server_binary('pg_ctl')
    if not (initdb and pg_ctl):
        pytest.skip('no PostgreSQL server here (initdb, pg_ctl): scripts/setup installs it '
                    'where it can (root with apt)')
    prefix = []
    # its own folder under the system's temporary directory: pytest's (mode 700, root's) is
    # closed to the postgres user the server runs as under root
    folder = Path(tempfile.mkdtemp(prefix='gait-search-pg-'))
    if os.geteuid() == 0:   # the server refuses to run as root
        try:
            owner = pwd.getpwnam('postgres')
        except KeyError:
            shutil.rmtree(folder)
            pytest.skip('running as root and there is no postgres user to run the server as')
        os.chown(folder, owner.pw_uid, owner.pw_gid)
        prefix = ['runuser', '-u', 'postgres', '--']
    data = folder / 'data'
    subprocess.run(prefix + [initdb, '-D', str(data), '-A', 'trust', '-U', 'gait'],
                   check=True, capture_output=True, timeout=120)
    options = f"-c listen_addresses='' -c unix_socket_directories={folder} -c port=5432"
    subprocess.run(prefix + [pg_ctl, '-D', str(data), '-o', options, '-l',
                             str(folder / 'server.log'), '-w', 'start'],
                   check=True, capture_output=True, timeout=120)
    try:
        yield f'postgresql+psycopg2://gait@/postgres?host={folder}'
    finally:
        subprocess.run(prefix + [pg_ctl, '-D', str(data), '-m', 'fast', '-w', 'stop'],
                       capture_output=True, timeout=120)
        shutil.rmtree(folder, ignore_errors=True)


def test_two_worker_processes_share_one_study_in_postgresql(postgres, tmp_path):
    import optuna
    args = ['--trials', str(TRIALS_PER_WORKER), '--jobs', '1', '--duration', '1.0',
            '--scenarios', 'level', '--startup-trials', '2', '--storage', postgres,
            '--study', 'shared', '--quiet']
    workers = [subprocess.Popen([sys.executable, '-c', CODE, *args, '--seed', str(seed)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
               for seed in (1, 2)]
    outputs = [worker.communicate(timeout=300) for worker in workers]
    for worker, (_, err) in zip(workers, outputs):
        assert worker.returncode == 0, err[-2000:]
    study = optuna.load_study(study_name='shared', storage=postgres)
    numbers = [trial.number for trial in study.trials]
    assert len(numbers) == 2 * TRIALS_PER_WORKER
    assert sorted(numbers) == list(range(2 * TRIALS_PER_WORKER))   # each trial once
    assert all(trial.value is not None for trial in study.trials)
    runs = study_runs(study)
    assert sorted(run['seed'] for run in runs) == [1, 2]
    assert sum(run['trials'] for run in runs) == 2 * TRIALS_PER_WORKER
    # the preset is written from the shared study
    out = tmp_path / 'found.yaml'
    written = subprocess.run([sys.executable, '-c', CODE, '--trials', '0', '--storage',
                              postgres, '--study', 'shared', '--out', str(out)],
                             capture_output=True, text=True, timeout=300)
    assert written.returncode == 0, written.stderr[-2000:]
    assert load_preset(str(out))['cpg_node']['model'] == 'matsuoka'
