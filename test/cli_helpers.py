"""What the command-line tools' error tests share (importable from every test: pytest.ini puts
test/ on the path)."""


def assert_one_line(proc, status, *fragments):
    """Exit `status`, no traceback, stderr exactly one line holding every fragment; returns it."""
    assert 'Traceback' not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    assert proc.returncode == status, proc.stderr
    return lines[0]
