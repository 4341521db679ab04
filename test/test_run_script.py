"""scripts/run's refusals: an unknown package or executable is named, with what exists."""
import subprocess
from pathlib import Path

from cli_helpers import assert_one_line

RUN = str(Path(__file__).resolve().parents[1] / 'scripts' / 'run')


def run(*args):
    return subprocess.run([RUN, *args], capture_output=True, text=True, timeout=60)


def test_an_unknown_package_is_named_with_the_packages_that_have_executables():
    line = assert_one_line(run('nope', 'x'), 2, "run: no package 'nope'", 'packages:',
                           'cpg_generator', 'gait_tools', 'posture_controller', 'biped_sim')
    listed = line.split('packages:')[1].split()
    assert 'cpg_msgs' not in listed and 'COLCON_IGNORE' not in listed, line


def test_an_unknown_executable_is_named_with_the_packages_executables():
    assert_one_line(run('gait_tools', 'nope'), 2, "package 'gait_tools' has no executable "
                    "'nope'", 'gait_eval', 'gait_report')


def test_biped_sim_urdf_prints_the_robot_for_robot_state_publisher():
    proc = run('biped_sim', 'urdf')
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith('<?xml') and '<robot name="biped">' in proc.stdout
    assert proc.stdout.count('type="revolute"') == 10
