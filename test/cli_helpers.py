"""What the command-line tools' error tests share (importable from every test: pytest.ini puts
test/ on the path)."""
import contextlib
import importlib
import io
import os
import subprocess


def assert_one_line(proc, status, *fragments):
    """Exit `status`, no traceback, stderr exactly one line holding every fragment; returns it."""
    assert 'Traceback' not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    assert proc.returncode == status, proc.stderr
    return lines[0]


def run_in_process(module, *args, cwd=None):
    """`module.main(args)` as `python -m module args` would run it, in this process (a tool's
    start costs a second or two per subprocess): a CompletedProcess with the exit status and
    what it printed. An exception main() lets out is raised, not printed: the test fails."""
    main = importlib.import_module(module).main
    out, err = io.StringIO(), io.StringIO()
    before = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main([str(a) for a in args])
            except SystemExit as exc:
                status = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
    finally:
        os.chdir(before)
    return subprocess.CompletedProcess([module, *args], status, out.getvalue(), err.getvalue())
