"""ThrottledLog: one line per kind per period, kinds independent, both severities."""
from node_support import throttle
from node_support.throttle import ThrottledLog


class Recorder:
    def __init__(self):
        self.lines = []

    def error(self, text):
        self.lines.append(('error', text))

    def warning(self, text):
        self.lines.append(('warning', text))


def test_one_line_per_kind_per_period(monkeypatch):
    now = [100.0]
    monkeypatch.setattr(throttle.time, 'monotonic', lambda: now[0])
    logger = Recorder()
    log = ThrottledLog(logger, period_s=2.0)
    log.error('nan', 'a')
    log.error('nan', 'b')            # same kind, too soon
    log.warning('timeout', 'c')      # another kind: its own clock
    now[0] += 2.0
    log.error('nan', 'd')
    assert logger.lines == [('error', 'a'), ('warning', 'c'), ('error', 'd')]
