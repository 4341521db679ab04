"""thesis_report: the page of the thesis' figures, written once with --fast (short
simulations), and the in-process run's series that its walking figures are drawn from."""
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from biped_sim.terrain import TerrainSpec
from gait_tools import gait_report, thesis_report
from gait_tools.harness import ClosedLoop, load_preset
from gait_tools.series import WalkSeries


@pytest.fixture(scope='module')
def page(tmp_path_factory):
    out = tmp_path_factory.mktemp('thesis')
    sections = thesis_report.build(out, fast=True)
    return out, sections


def test_every_figure_of_the_list_has_one_section_with_a_verdict(page):
    out, sections = page
    assert [s.figure for s in sections] == list(thesis_report.CAPTIONS)
    assert all(s.verdict in thesis_report.VERDICTS for s in sections)
    summary = json.loads((out / 'summary.json').read_text())
    assert sum(summary['counts'].values()) == len(sections)
    assert summary['fast'] is True


def test_the_page_shows_each_caption_and_only_existing_images(page):
    out, sections = page
    text = (out / 'index.html').read_text()
    for figure in thesis_report.CAPTIONS:
        assert f'id="fig-{figure}"' in text
    images = re.findall(r'<img src="([^"]+)"', text)
    assert images and all((out / name).stat().st_size > 1000 for name in images)
    assert '--fast' in text   # the page says its walking verdicts mean little


def test_chapter_4_verdicts_are_measured(page):
    """At the page's own resolution the chapter 4 claims are checked, not assumed: eq. 4.6
    predicts an undershoot for tau' = 8, which the thesis' text calls over-damped."""
    _, sections = page
    by_figure = {s.figure: s for s in sections}
    assert by_figure['4.1'].verdict == thesis_report.DIFFERS
    assert "tau' = 8" in by_figure['4.1'].finding
    for figure in ('4.2', '4.5', '4.8', '4.9'):
        assert by_figure[figure].verdict == thesis_report.REPRODUCED, by_figure[figure].finding


def test_a_verdict_outside_the_three_is_refused():
    with pytest.raises(ValueError, match='verdict'):
        thesis_report.Section('4.1', None, '', '', '', 'probably')


def test_the_series_of_an_in_process_run_gives_the_harness_metrics():
    """gait_report's summary of WalkSeries.from_trace equals the harness' own: the page's
    figures are those of the run it measured."""
    result = ClosedLoop(load_preset('default'), TerrainSpec()).run(2.0, record=True)
    summary, arrays = gait_report.summarize(WalkSeries.from_trace(result), TerrainSpec())
    for key in ('fell', 'distance_m', 'steps', 'stride_cv', 'cpg_frequency_hz'):
        assert summary[key] == result[key], key
    assert np.array_equal(arrays['position'], result['trace']['positions'])


def test_an_unknown_preset_exits_2(tmp_path):
    out = subprocess.run([sys.executable, '-m', 'gait_tools.thesis_report', '--out',
                          str(tmp_path / 'page'), '--preset', 'no_such_preset'],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert 'no_such_preset' in out.stderr
    assert not (tmp_path / 'page').exists()


def test_a_page_that_cannot_be_written_is_one_line_exit_1():
    out = subprocess.run([sys.executable, '-m', 'gait_tools.thesis_report', '--out',
                          '/proc/page', '--fast'], capture_output=True, text=True, timeout=120)
    assert out.returncode == 1
    assert 'Traceback' not in out.stderr
    assert out.stderr.strip().splitlines()[-1] == \
        'thesis_report: cannot write /proc/page: No such file or directory'
