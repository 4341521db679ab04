"""Realtime mode's wall-clock schedule (biped_sim.pacing), with synthetic times."""
import pytest

from biped_sim.pacing import MAX_CATCH_UP, RealtimePacer


def test_periods_come_due_on_the_wall_clock_and_a_late_timer_catches_up():
    pacer = RealtimePacer(0.002)
    pacer.start(10.0)
    assert pacer.due(10.0005) == 0
    assert pacer.due(10.0021) == 1
    pacer.stepped(stale=False, late=False)
    assert pacer.due(10.0021) == 0
    assert pacer.due(10.0065) == 2      # the timer fired late: two periods back to back
    pacer.stepped(stale=False, late=False)
    pacer.stepped(stale=True, late=True)
    assert (pacer.counts.periods, pacer.counts.stale, pacer.counts.late) == (3, 1, 1)


def test_far_behind_it_skips_to_the_newest_period():
    pacer = RealtimePacer(0.001)
    pacer.start(0.0)
    assert pacer.due(0.0015) == 1
    pacer.stepped(False, False)
    assert pacer.due((MAX_CATCH_UP + 10) * 0.001 + 0.0005) == 1
    pacer.stepped(False, False)
    assert pacer.steps_done == MAX_CATCH_UP + 10


def test_resuming_after_a_pause_keeps_the_count():
    pacer = RealtimePacer(0.005)
    pacer.start(0.0)
    for _ in range(pacer.due(0.0251)):
        pacer.stepped(False, False)
    assert pacer.steps_done == 5
    pacer.start(100.0)                  # resumed after 100 s paused: no catch-up
    assert pacer.due(100.001) == 0
    assert pacer.due(100.0051) == 1


def test_reports_share_since_the_last_report_and_the_total_with_latency():
    pacer = RealtimePacer(0.001)
    for stale in (True, False, False, False):
        pacer.stepped(stale, False)
    assert pacer.report().startswith('1 of 4 control periods (25.00 %)')
    pacer.stepped(False, True)
    assert pacer.report().startswith('0 of 1 control periods (0.00 %)')
    for latency in (0.001, 0.002, 0.003):
        pacer.command_latency(latency)
    total = pacer.report(total=True)
    assert total.startswith('1 of 5 control periods (20.00 %) stepped without a fresh command '
                            '(1 stepped late, catching up)')
    assert 'p50 2.00 ms' in total and 'over 3 commands' in total


@pytest.mark.parametrize('now', [9.0, 10.0])
def test_nothing_is_due_before_the_first_period(now):
    pacer = RealtimePacer(0.001)
    pacer.start(10.0)
    assert pacer.due(now) == 0
