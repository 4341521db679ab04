"""gait_report: figures, summary.json and index.html of a recorded walk.

    gait_report BAG [BAG_B] [--out DIR] [--terrain KIND] [--slope-deg D] [--transition-m X]
                [--roughness M] [--seed N] [--preset NAME] [--salvage] [--no-video]

BAG is a rosbag2 of the walking graph (scripts/walk records one; so does `ros2 bag record`
of the same topics on a robot running these nodes). summary.json has the keys and
definitions of gait_eval's JSON (gait_tools.metrics): the series are truncated at the first
fallen status, as gait_eval stops at a fall, and touchdowns are counted with the same
biped_sim GaitMonitor from the recorded foot forces. The bag does not carry the terrain:
the terrain options (those of scripts/walk) name the segments of slope_down_up and set the
ground drawn under the stick diagram and in the video. The figures follow the thesis: neural
activity (Fig. 5.8), torques (5.10-5.12), joint angles (5.13-5.15), hip phase portraits (5.16),
body velocity (5.17), CPG frequency (5.18), a stick diagram (5.7).

walk.mp4 replays the run (ground-truth trunk pose and joint angles) with MuJoCo's offscreen
renderer (gait_tools.video) and is shown at the top of the page; --no-video skips it. Where
no OpenGL backend works, the page and stderr say so in one line and the rest is written.

With two bags (e.g. a sync and a realtime run, or two presets on one terrain) the report of each
goes to OUT/a and OUT/b, and OUT/index.html sets them side by side: the summary table with a
column of differences (B - A), the two videos and each figure of the two next to each other;
stdout gets {"a": summary, "b": summary}.

--salvage reads a bag whose recording did not finish (an MCAP file without metadata.yaml, or
with a truncated tail: a crashed recorder) as far as it can be read (gait_tools.bag).

Exit status: 0 with the report written; 2 for a bad option or value, and for a bag that cannot
be read (one line `gait_report: cannot read BAG: ...`: missing, not a rosbag2, truncated or
corrupt; a truncated MCAP names --salvage) or that lacks a walking topic or any joint state
(`gait_report: error: ...`); 1 when the report cannot be written (`gait_report: cannot write
...`).
"""
from __future__ import annotations

import html
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped_sim.gait_monitor import GaitMonitor  # noqa: E402
from biped_sim.model import JOINT_NAMES  # noqa: E402
from biped_sim.terrain import (MAX_ROUGHNESS_M, MAX_SEED, MAX_SLOPE_DEG,  # noqa: E402
                               MAX_TRANSITION_M, MIN_TRANSITION_M, TERRAIN_KINDS, TerrainSpec)
from cpg_generator.params import CPG_JOINT_NAMES  # noqa: E402
from node_support.cli import ArgumentParser, integer, number  # noqa: E402

from gait_tools import metrics  # noqa: E402
from gait_tools.bag import BagReadError  # noqa: E402
from gait_tools.harness import segment_boundaries  # noqa: E402
from gait_tools.series import WalkSeries, read_walk  # noqa: E402
from gait_tools.video import Trajectory, VideoResult, write_video  # noqa: E402


def _unique_ticks(t: np.ndarray) -> np.ndarray:
    """Indices of the first message of each stamp (a re-published state counts once)."""
    _, first = np.unique(t, return_index=True)
    return np.sort(first)


def _at(t_source: np.ndarray, values: np.ndarray, t_wanted: np.ndarray) -> np.ndarray:
    """Rows of `values` at each wanted stamp: the message of that stamp, or for a stamp the
    bag lacks (a message the recorder missed) the newest one before it (the first, if none)."""
    keys = np.round(t_source * 1e9).astype(np.int64)
    order = np.argsort(keys, kind='stable')
    wanted = np.round(t_wanted * 1e9).astype(np.int64)
    position = np.searchsorted(keys[order], wanted, side='right') - 1
    return values[order[np.clip(position, 0, len(order) - 1)]]


def _interpolated(t_source: np.ndarray, values: np.ndarray, t_wanted: np.ndarray) -> np.ndarray:
    """Rows of `values` (1-D or 2-D) at each wanted time, linear between the samples and held
    beyond them. The trunk pose comes with every metrics_period-th state and always with the
    first and the last (biped_sim_node), the joints with every state: the pose is exact at its
    samples and interpolated between them."""
    first = _unique_ticks(t_source)
    order = first[np.argsort(t_source[first], kind='stable')]
    ts, rows = t_source[order], np.asarray(values)[order]
    if rows.ndim == 1:
        return np.interp(t_wanted, ts, rows)
    return np.column_stack([np.interp(t_wanted, ts, column) for column in rows.T])


def summarize(s: WalkSeries, terrain: TerrainSpec) -> tuple[dict, dict]:
    """(summary with gait_eval's keys, the truncated arrays used for the figures)."""
    ticks = _unique_ticks(s.joints_t)
    t = s.joints_t[ticks]
    fell = bool(s.fallen.any())
    fall_time = float(s.status_t[np.argmax(s.fallen)]) if fell else None
    keep = t <= fall_time + 1e-12 if fell else np.ones_like(t, dtype=bool)
    t = t[keep]
    if t.size == 0:
        raise ValueError('the bag holds no joint state')
    for what, stamps in (('/ground_truth/odom message', s.odom_t),
                         ('/cpg/joint_targets message', s.targets_t),
                         ('pair of foot wrenches (left and right of one stamp)', s.wrench_t)):
        if stamps.size == 0:
            raise ValueError(f'the bag holds no {what}')
    trunk_position = _interpolated(s.odom_t, s.trunk_position, t)
    trunk_orientation = _interpolated(s.odom_t, s.trunk_orientation, t)
    trunk_orientation /= np.linalg.norm(trunk_orientation, axis=1, keepdims=True)
    trunk_x = trunk_position[:, 0]
    hip_target = _at(s.targets_t, s.targets[:, 0], t)
    lf, rf = _at(s.wrench_t, s.left_force_z, t), _at(s.wrench_t, s.right_force_z, t)
    commanded = _at(s.cpg_t, s.commanded_speed, t) if s.cpg_t.size else np.full(t.size, np.nan)
    monitor = GaitMonitor()
    t_ns = np.round(t * 1e9).astype(np.int64)
    monitor.reset(trunk_x[0], int(t_ns[0]))
    for k in range(1, t.size):
        monitor.update(int(t_ns[k]), lf[k], rf[k], trunk_x[k])
    touchdowns = [(tn / 1e9, foot) for tn, foot in monitor.touchdowns]
    wall = s.joints_wall[ticks][keep]
    boundaries = segment_boundaries(terrain)
    summary = metrics.summary(
        fell=fell, fall_time_s=fall_time, sim_time_s=float(t[-1]),
        distance_m=float(trunk_x[-1] - trunk_x[0]), touchdowns=touchdowns, times=t,
        hip_target=hip_target,
        segments=None if boundaries is None else metrics.segment_metrics(
            t, trunk_x, hip_target, boundaries),
        wall_time_s=float(wall[-1] - wall[0]) if wall.size > 1 else None,
        command_segments=metrics.command_segments(t, trunk_x, commanded, fall_time))
    rows = ticks[keep]
    arrays = {'t': t, 'trunk_x': trunk_x, 'hip_target': hip_target, 'commanded': commanded,
              'position': s.position[rows], 'velocity': s.velocity[rows],
              'effort': s.effort[rows], 'touchdowns': touchdowns,
              'trunk_position': trunk_position, 'trunk_orientation': trunk_orientation}
    return summary, arrays


# ------------------------------------------------------------------------------ figures
def _legs(ax, t, data, joint, unit):
    for side, style in (('l', '-'), ('r', '--')):
        ax.plot(t, data[:, JOINT_NAMES.index(f'{side}_{joint}')], style,
                label='left' if side == 'l' else 'right', lw=1)
    ax.set_ylabel(unit)
    ax.legend(loc='upper right', fontsize=8)
    ax.grid(alpha=0.3)


#: The time series are drawn in windows a reader can see a 2 Hz rhythm in: the first
#: START_WINDOW_S of the run (entrainment) and, for a run longer than START_WINDOW_S +
#: LATE_WINDOW_S, its last LATE_WINDOW_S (the steady gait, or the fall).
START_WINDOW_S, LATE_WINDOW_S = 3.0, 2.0


def time_windows(t0: float, t_end: float) -> list[tuple[str, float, float]]:
    """(title, start, end) of the windows the time series of a run from t0 to t_end show."""
    windows = [(f'first {START_WINDOW_S:g} s', t0, min(t_end, t0 + START_WINDOW_S))]
    if t_end - t0 > START_WINDOW_S + LATE_WINDOW_S:
        windows.append((f'last {LATE_WINDOW_S:g} s', t_end - LATE_WINDOW_S, t_end))
    return windows


def _windowed_axes(rows: int, windows, height: float):
    """A figure of `rows` panels per window (one column each), x limited to the window."""
    fig, axes = plt.subplots(rows, len(windows), figsize=(5 * len(windows) + 1, height),
                             sharey='row', squeeze=False)
    for column, (title, lo, hi) in enumerate(windows):
        for ax in axes[:, column]:
            ax.set_xlim(lo, hi if hi > lo else lo + 1e-3)
        axes[-1, column].set_xlabel(f'time [s] ({title})')
    return fig, axes


def _in(t, lo, hi):
    return (t >= lo - 1e-12) & (t <= hi + 1e-12)


JOINT_PANELS = (('hip_pitch', 'hip'), ('knee', 'knee'), ('ankle_pitch', 'ankle'))
"""The sagittal joints drawn (joint name suffix, label), one row each."""


def fig_joint_panels(a, field, unit, title, path, joints=JOINT_PANELS):
    """`field` ('effort' or 'position') of both legs, one row per joint of `joints`, in the
    time windows (the thesis' Fig. 5.10-5.15 are one joint each)."""
    windows = time_windows(float(a['t'][0]), float(a['t'][-1]))
    fig, axes = _windowed_axes(len(joints), windows, 1.0 + 2.0 * len(joints))
    for column, (_, lo, hi) in enumerate(windows):
        keep = _in(a['t'], lo, hi)
        for ax, (joint, name) in zip(axes[:, column], joints):
            _legs(ax, a['t'][keep], a[field][keep], joint, unit)
            ax.set_title(f'{name} {title}', fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig_neural(s: WalkSeries, t_end, path):
    t0 = float(s.targets_t.min()) if s.targets_t.size else 0.0
    windows = time_windows(t0, t_end)
    fig, axes = _windowed_axes(4, windows, 8)
    for column, (_, lo, hi) in enumerate(windows):
        keep = _in(s.cpg_t, lo, hi)
        tk = _in(s.targets_t, lo, hi)
        for i, ax in enumerate(axes[:, column]):
            if s.cpg_y_extensor.size:
                ax.plot(s.cpg_t[keep], s.cpg_y_extensor[keep, i], label='extensor y_e', lw=1)
                ax.plot(s.cpg_t[keep], s.cpg_y_flexor[keep, i], label='flexor y_f', lw=1)
            ax.plot(s.targets_t[tk], s.targets[tk, i], 'k', lw=1,
                    label='joint target, gain (y_e - y_f) + offset [rad]')
            ax.set_title(f'oscillator {CPG_JOINT_NAMES[i]}', fontsize=10)
            ax.grid(alpha=0.3)
    # one legend above the panels: one per panel covered the data
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc='upper center', ncol=len(labels), fontsize=8,
               frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig_phase(a, path):
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, side in zip(axes, ('l', 'r')):
        j = JOINT_NAMES.index(f'{side}_hip_pitch')
        ax.plot(a['position'][:, j], a['velocity'][:, j], lw=0.6)
        ax.plot(a['position'][0, j], a['velocity'][0, j], 'go', label='start')
        ax.set_xlabel('hip angle [rad]')
        ax.set_ylabel('hip angular velocity [rad/s]')
        ax.set_title(f"{'left' if side == 'l' else 'right'} hip", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def segment_times(a, terrain: TerrainSpec) -> list[tuple[str, float]]:
    """(name, time) at which the trunk entered each segment of a slope_down_up run it reached
    after the start (the downhill's start, the V's bottom); empty for other terrains."""
    times = []
    for name, x0, _ in segment_boundaries(terrain) or []:
        reached = np.flatnonzero(a['trunk_x'] >= x0)
        if reached.size and reached[0] > 0:
            times.append((name, float(a['t'][reached[0]])))
    return times


def _mark_segments(ax, marks):
    for name, t in marks:
        ax.axvline(t, color='grey', ls='--', lw=1)
        ax.annotate(f' {name}hill from here', (t, 1.0), xycoords=('data', 'axes fraction'),
                    va='top', fontsize=8, color='grey')


def fig_velocity(a, summary, path, window_s=0.5, marks=(), along_slope=False):
    """The trunk's forward velocity over a `window_s` window (Fig. 5.17); `along_slope`: along
    the ground's incline (the x-z path of the trunk), as Fig. 5.17 shows it on the slopes."""
    t, x = a['t'], a['trunk_x']
    fig, ax = plt.subplots(figsize=(9, 3.5))
    _mark_segments(ax, marks)
    if t.size > 2:
        dt = float(np.median(np.diff(t)))
        k = max(1, int(round(window_s / dt)))
        dx = x[k:] - x[:-k]
        if along_slope:
            z = a['trunk_position'][:, 2]
            dx = np.sign(dx) * np.hypot(dx, z[k:] - z[:-k])
        v = dx / (t[k:] - t[:-k])
        what = 'along the slope' if along_slope else 'x'
        ax.plot(t[k:] - window_s / 2, v, lw=1,
                label=f'trunk velocity {what} ({window_s} s window)')
    ax.axhline(summary['mean_speed_mps'], color='k', ls=':', label='mean')
    commanded = a.get('commanded')
    if commanded is not None and not np.isnan(commanded).all():
        ax.step(t, commanded, where='post', color='tab:red', lw=1.2,
                label='commanded speed (cpg_node)')
    ax.set_xlabel('time [s]')
    ax.set_ylabel('forward velocity [m/s]')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig_frequency(a, path, marks=()):
    t, h = a['t'], a['hip_target']
    fig, ax = plt.subplots(figsize=(9, 3.5))
    _mark_segments(ax, marks)
    if h.size > 3 and np.ptp(h) > 0.02:
        mid = 0.5 * (np.percentile(h, 98) + np.percentile(h, 2))
        up = np.flatnonzero((h[:-1] < mid) & (h[1:] >= mid))
        times = t[up]
        if times.size > 1:
            ax.plot(times[1:], 1.0 / np.diff(times), 'o-', ms=3, lw=1,
                    label='1 / period between up-crossings')
    ax.set_xlabel('time [s]')
    ax.set_ylabel('CPG frequency [Hz]')
    ax.set_title('left hip oscillator', fontsize=10)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:  # nothing to label in a run without two periods
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def stick_frames(t: np.ndarray, span_s: float, every_s: float,
                 start_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the stick figures (the first sample of each `every_s` within `span_s` from
    `start_s`, default the first sample) and their alpha, from 0.2 (first) to 1.0 (last),
    clipped: 0.2 + 0.8 n / (N - 1) rounds above 1 for N = 4, 7, 13, 25, which matplotlib
    refuses as a colour."""
    start = t[0] if start_s is None else max(float(start_s), float(t[0]))
    picks = np.flatnonzero(np.diff(np.floor(t / every_s), prepend=-1) > 0)
    picks = picks[(t[picks] >= start - 1e-12) & (t[picks] <= start + span_s)]
    if picks.size == 0:   # a start after the run's end: its last sample
        picks = np.array([len(t) - 1])
    shades = np.clip(0.2 + 0.8 * np.arange(len(picks)) / max(1, len(picks) - 1), 0.0, 1.0)
    return picks, shades


def fig_sticks(a, terrain: TerrainSpec, path, span_s=2.5, every_s=0.08, start_s=None):
    """Sagittal stick figures from forward kinematics of the MuJoCo model, over the ground
    walked (the terrain's height along x), for `span_s` from `start_s` (default: the start)."""
    import mujoco

    from biped_sim.simulator import BipedSim
    sim = BipedSim(terrain=terrain)
    model, data = sim.model, mujoco.MjData(sim.model)
    chain = ['trunk', '{s}_thigh', '{s}_shank', '{s}_foot']
    fig, ax = plt.subplots(figsize=(11, 3.5))
    picks, shades = stick_frames(a['t'], span_s, every_s, start_s)
    for k, shade in zip(picks, shades):
        data.qpos[0:3] = a['trunk_position'][k]
        x, y, z, w = a['trunk_orientation'][k]
        data.qpos[3:7] = (w, x, y, z)
        data.qpos[7:7 + len(JOINT_NAMES)] = a['position'][k]
        mujoco.mj_kinematics(model, data)
        top = data.xpos[model.body('trunk').id] + data.xmat[model.body('trunk').id].reshape(
            3, 3) @ np.array([0, 0, 0.06])
        ax.plot([data.xpos[model.body('trunk').id][0], top[0]],
                [data.xpos[model.body('trunk').id][2], top[2]], color=(0, 0, 0, shade))
        for side, colour in (('l', (0.1, 0.3, 0.9)), ('r', (0.9, 0.3, 0.1))):
            pts = [data.xpos[model.body(b.format(s=side)).id] for b in chain]
            foot = model.body(f'{side}_foot').id
            rot = data.xmat[foot].reshape(3, 3)
            toe, heel = (data.xpos[foot] + rot @ np.array([0.0375, 0, 0]),
                         data.xpos[foot] + rot @ np.array([-0.0375, 0, 0]))
            xs = [p[0] for p in pts] + [toe[0], heel[0], pts[-1][0]]
            zs = [p[2] for p in pts] + [toe[2], heel[2], pts[-1][2]]
            ax.plot(xs, zs, color=(*colour, shade), lw=1)
    gx = np.linspace(ax.get_xlim()[0], ax.get_xlim()[1], 200)
    ax.plot(gx, [sim.terrain.height(v, 0.0) for v in gx], 'k', lw=1.5)
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('z [m]')
    when = (f'first {span_s} s' if start_s is None else
            f'{span_s} s from t = {float(a["t"][picks[0]]):.1f} s')
    ax.set_title(f'{when}, every {every_s} s (left blue, right red; later darker)',
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


FIGURES = [
    ('neural_activity.png', 'Neural activity of the four oscillators (thesis Fig. 5.8)'),
    ('torques.png', 'Torques at hip, knee and ankle (Fig. 5.10-5.12)'),
    ('joint_angles.png', 'Joint angles (Fig. 5.13-5.15)'),
    ('hip_phase_portraits.png', 'Hip phase portraits: the limit cycle (Fig. 5.16)'),
    ('body_velocity.png', 'Body velocity (Fig. 5.17) and the commanded speed'),
    ('cpg_frequency.png', 'CPG frequency over time (Fig. 5.18)'),
    ('stick_diagram.png', 'Stick diagram of the first steps (Fig. 5.7)'),
]


def write_report(bag: Path, out: Path, terrain: TerrainSpec, preset: str | None,
                 salvage: bool = False, video: bool = True) -> dict:
    """Write the figures, summary.json, index.html and (with `video`) walk.mp4 into `out`;
    returns the summary.

    Raises gait_tools.bag.BagReadError (a ValueError) for a bag that cannot be read,
    ValueError for one without the walking topics or joint states, OSError when `out` cannot
    be written.
    """
    return write_series_report(read_walk(bag, salvage=salvage), bag, out, terrain, preset,
                               video)[0]


def write_series_report(s: WalkSeries, bag: Path, out: Path, terrain: TerrainSpec,
                        preset: str | None, video: bool = True) -> tuple[dict, VideoResult | None]:
    """write_report for a WalkSeries read already (`bag` is only named on the page); returns
    the summary and what became of the video (None without `video`)."""
    summary, a = summarize(s, terrain)
    out.mkdir(parents=True, exist_ok=True)
    t_end = float(a['t'][-1])
    fig_neural(s, t_end, out / 'neural_activity.png')
    fig_joint_panels(a, 'effort', 'torque [N m]', 'torque', out / 'torques.png')
    fig_joint_panels(a, 'position', 'angle [rad]', 'angle', out / 'joint_angles.png')
    fig_phase(a, out / 'hip_phase_portraits.png')
    marks = segment_times(a, terrain)
    fig_velocity(a, summary, out / 'body_velocity.png', marks=marks,
                 along_slope=terrain.kind in ('slope', 'slope_down_up'))
    fig_frequency(a, out / 'cpg_frequency.png', marks=marks)
    fig_sticks(a, terrain, out / 'stick_diagram.png')
    extra = []
    bottom = [t for name, t in marks if name == 'up']
    if bottom:   # a V run that reached the upslope: the steps across the V's bottom too
        fig_sticks(a, terrain, out / 'stick_diagram_v.png', start_s=bottom[0] - 1.25)
        extra.append(('stick_diagram_v.png', "Stick diagram across the V's bottom "
                      '(section 5.8)'))
    clip = None
    if video:
        clip = write_video(Trajectory(a['t'], a['trunk_position'], a['trunk_orientation'],
                                      a['position']), terrain, out / 'walk.mp4')
    (out / 'summary.json').write_text(json.dumps(summary, indent=2) + '\n')
    rows = ''.join(f'<tr><th>{html.escape(label)}</th><td>{html.escape(value)}</td></tr>'
                   for label, value in metrics.summary_rows(summary))
    figures = ''.join(f'<h2>{html.escape(title)}</h2><img src="{name}" alt="{title}">'
                      for name, title in FIGURES + extra)
    verdict = (f"fell at {summary['fall_time_s']:.2f} s" if summary['fell']
               else f"walked {summary['distance_m']:.2f} m in {summary['sim_time_s']:.1f} s "
               'without falling')
    salvaged = ''.join(f'<p>Salvaged: {html.escape(note)}</p>' for note in s.salvage_notes)
    if clip is None:
        movie = ''
    elif clip.path is None:
        movie = f'<p>{html.escape(clip.message)}</p>'
    else:
        movie = ('<video src="walk.mp4" controls loop muted playsinline width="640"></video>'
                 '<p class="note">Replayed from the recorded trunk pose and joint angles '
                 '(gait_tools.video).</p>')
    (out / 'index.html').write_text(f"""<!doctype html>
<html><head><meta charset="utf-8"><title>Gait report</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:auto}}
img{{max-width:100%}}th{{text-align:left;padding-right:1em}}.note{{color:#555}}</style></head>
<body><h1>Gait report</h1>
<p>Bag <code>{html.escape(str(bag))}</code>; preset {html.escape(preset or 'unknown')};
{html.escape(terrain.describe())}. The robot {verdict}.</p>{salvaged}
{movie}<table>{rows}</table>{figures}</body></html>
""")
    return summary, clip


def run_label(bag: Path) -> str:
    """A short name of the run of `bag`: its run folder for scripts/walk's <run>/bag, else the
    bag's own name."""
    bag = Path(bag)
    return bag.parent.name or str(bag) if bag.name == 'bag' else bag.stem


def write_comparison(series: tuple[WalkSeries, WalkSeries], bags: tuple[Path, Path], out: Path,
                     terrain: TerrainSpec, preset: str | None, video: bool = True) -> dict:
    """Two runs side by side: each run's whole report in out/a and out/b, and out/index.html
    with the summary table (A, B and B - A) and each figure and video of the two next to each
    other. Returns {'a': summary, 'b': summary, 'clips': [VideoResult | None, ...]}."""
    summaries, clips = [], []
    for part, run, bag in zip(('a', 'b'), series, bags):
        summary, clip = write_series_report(run, bag, out / part, terrain, preset, video)
        summaries.append(summary)
        clips.append(clip)
    labels = [html.escape(run_label(bag)) for bag in bags]
    rows = ''.join('<tr>' + f'<th>{html.escape(label)}</th>' + ''.join(
        f'<td>{html.escape(cell)}</td>' for cell in cells) + '</tr>'
        for label, *cells in metrics.comparison_rows(*summaries))

    def pair(cells):
        return '<div class="pair">' + ''.join(f'<div>{cell}</div>' for cell in cells) + '</div>'
    movies = pair(f'<video src="{part}/walk.mp4" controls loop muted playsinline></video>'
                  if clip is not None and clip.path is not None else
                  f'<p>{html.escape(clip.message) if clip is not None else "no video"}</p>'
                  for part, clip in zip(('a', 'b'), clips)) if video else ''
    figures = ''.join(f'<h2>{html.escape(title)}</h2>' + pair(
        f'<img src="{part}/{name}" alt="{html.escape(title)}, {label}">'
        for part, label in zip(('a', 'b'), labels)) for name, title in FIGURES)
    (out / 'index.html').write_text(f"""<!doctype html>
<html><head><meta charset="utf-8"><title>Gait report: {labels[0]} and {labels[1]}</title>
<style>body{{font-family:sans-serif;max-width:1400px;margin:auto}}
.pair{{display:flex;gap:1em}}.pair>div{{flex:1}}img,video{{max-width:100%}}
th,td{{text-align:left;padding-right:1.5em}}</style></head>
<body><h1>Gait report: two runs</h1>
<p>A: <a href="a/index.html">{labels[0]}</a> (<code>{html.escape(str(bags[0]))}</code>);
B: <a href="b/index.html">{labels[1]}</a> (<code>{html.escape(str(bags[1]))}</code>);
{html.escape(terrain.describe())}.</p>
{movies}<table><tr><th></th><th>A: {labels[0]}</th><th>B: {labels[1]}</th><th>B - A</th></tr>
{rows}</table>{figures}</body></html>
""")
    return {'a': summaries[0], 'b': summaries[1], 'clips': clips}


def main(argv=None) -> int:
    parser = ArgumentParser(prog='gait_report', description=__doc__.split('\n')[0])
    parser.add_argument('bags', type=Path, nargs='+', metavar='BAG',
                        help='the bag: a rosbag2 folder or an .mcap file; two bags: the two '
                        'runs side by side')
    parser.add_argument('--out', type=Path, default=None,
                        help='output folder (default: report/ next to the bag; for two bags '
                        'comparison/ next to the first)')
    parser.add_argument('--terrain', choices=TERRAIN_KINDS, default='level')
    parser.add_argument('--slope-deg', type=number(-MAX_SLOPE_DEG, MAX_SLOPE_DEG, 'deg'),
                        default=0.0)
    parser.add_argument('--transition-m', type=number(MIN_TRANSITION_M, MAX_TRANSITION_M, 'm'),
                        default=1.0)
    parser.add_argument('--roughness', type=number(0.0, MAX_ROUGHNESS_M, 'm'), default=0.003,
                        help="'uneven': height amplitude [m] (default 0.003)")
    parser.add_argument('--seed', type=integer(0, MAX_SEED), default=0,
                        help="'uneven': height-field seed (default 0)")
    parser.add_argument('--preset', default=None, help='the preset the run used (for the page)')
    parser.add_argument('--no-video', dest='video', action='store_false',
                        help='write no walk.mp4')
    parser.add_argument('--salvage', action='store_true',
                        help='read what can be read of a truncated MCAP (a crashed recording)')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if len(args.bags) > 2:
        parser.error(f'one bag, or two to compare; got {len(args.bags)}')
    out = args.out or args.bags[0].parent / ('report' if len(args.bags) == 1 else 'comparison')
    terrain = TerrainSpec(kind=args.terrain, slope_deg=args.slope_deg,
                          transition_m=args.transition_m,
                          roughness_m=args.roughness if args.terrain == 'uneven' else 0.0,
                          seed=args.seed)
    series = []
    for bag in args.bags:
        try:
            run = read_walk(bag, salvage=args.salvage)
        except BagReadError as exc:
            print(f'gait_report: {exc}', file=sys.stderr)
            return 2
        except ValueError as exc:
            print(f'gait_report: error: {exc}', file=sys.stderr)
            return 2
        except OSError as exc:  # the cpg_msgs definitions are missing: not a bad input
            print(f'gait_report: error: {exc}', file=sys.stderr)
            return 1
        for note in run.salvage_notes:
            print(f'gait_report: salvaged: {note}', file=sys.stderr)
        series.append(run)
    try:
        if len(series) == 1:
            summary, clip = write_series_report(series[0], args.bags[0], out, terrain,
                                                args.preset, args.video)
            clips = [clip]
        else:
            summary = write_comparison(tuple(series), tuple(args.bags), out, terrain,
                                       args.preset, args.video)
            clips = summary.pop('clips')
    except ValueError as exc:
        print(f'gait_report: error: {" and ".join(map(str, args.bags))}: {exc}',
              file=sys.stderr)
        return 2
    except OSError as exc:
        print(f'gait_report: cannot write {out}: {exc.strerror or exc}', file=sys.stderr)
        return 1
    print(json.dumps(summary))
    for clip in clips:
        if clip is not None:
            print(f'gait_report: {clip.message}', file=sys.stderr)
    print(f'gait_report: wrote {out}/index.html', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
