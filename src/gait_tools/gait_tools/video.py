"""A video of a walk: MuJoCo's offscreen renderer replays a run's trunk pose and joint angles.

    from gait_tools.video import Trajectory, write_video
    result = write_video(Trajectory(t, trunk_position, trunk_orientation, position), terrain,
                         Path('walk.mp4'))
    result.path      # the MP4 (H.264, yuv420p: plays in browsers), or None
    result.message   # one line: what was written, or why no video could be made

The replay is kinematic (positions only, no physics): each frame sets the free joint and the
ten joint angles of the sample nearest the frame's time and renders the model on the run's
terrain (biped_sim.terrain), seen from the side by a camera that follows the trunk. So a bag
of the graph (gait_report) and an in-process run (gait_eval --video) give the same kind of
video.

Rendering needs an OpenGL backend without a display: EGL or OSMesa (Debian's libegl1 /
libosmesa6). MuJoCo chooses the backend from MUJOCO_GL when it is first imported, so the
frames are rendered in a child process (``python -m gait_tools.video``) started with each
backend in turn (RENDER_BACKENDS, or only the MUJOCO_GL the user set); the first that works
writes the file. When none does, no file is written and the message names each backend's
error: a report then says so in one line and writes everything else.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from biped_sim.terrain import TerrainSpec

#: Frames per second of the video; the replay picks the sample nearest each frame's time.
VIDEO_FPS = 25
#: Frame size [px]; multiples of 16, as H.264's macroblocks want (no rescaling by ffmpeg).
VIDEO_WIDTH, VIDEO_HEIGHT = 640, 352
#: The camera: distance from the trunk [m], azimuth [deg] (90: the robot's left side, the walk
#: going left to right), elevation [deg].
CAMERA_DISTANCE_M, CAMERA_AZIMUTH_DEG, CAMERA_ELEVATION_DEG = 0.6, 90.0, -10.0
#: Height of the camera's look-at point above the ground under the trunk [m]: about mid-leg,
#: so the feet and the trunk stay in view on slopes too.
CAMERA_LOOKAT_HEIGHT_M = 0.15
#: OpenGL backends tried in turn without a display.
RENDER_BACKENDS = ('egl', 'osmesa')
#: A child process that renders longer than this per second of walk is stopped [s].
RENDER_TIMEOUT_PER_S = 20.0


@dataclasses.dataclass
class Trajectory:
    """What the replay needs, one row per sample: time [s], trunk position [m, world], trunk
    orientation (quaternion x y z w, world) and the ten joint angles [rad, JOINT_NAMES
    order]."""

    t: np.ndarray
    trunk_position: np.ndarray
    trunk_orientation: np.ndarray
    position: np.ndarray

    def __post_init__(self):
        self.t = np.asarray(self.t, dtype=float).reshape(-1)
        n = len(self.t)
        self.trunk_position = np.asarray(self.trunk_position, dtype=float).reshape(n, 3)
        self.trunk_orientation = np.asarray(self.trunk_orientation, dtype=float).reshape(n, 4)
        self.position = np.asarray(self.position, dtype=float).reshape(n, -1)
        if n < 1:
            raise ValueError('a trajectory needs at least one sample')
        if np.any(np.diff(self.t) < 0):
            raise ValueError('trajectory times must not decrease')

    def save(self, path: Path) -> None:
        np.savez(path, **dataclasses.asdict(self))

    @classmethod
    def load(cls, path: Path) -> Trajectory:
        with np.load(path) as data:
            return cls(**{f.name: data[f.name] for f in dataclasses.fields(cls)})


@dataclasses.dataclass(frozen=True)
class VideoResult:
    """The video written (None if none could be) and one line saying what happened."""

    path: Path | None
    message: str


def frame_rows(t: np.ndarray, fps: float = VIDEO_FPS) -> np.ndarray:
    """For each frame time t0, t0 + 1/fps, ... up to the last sample, the row of the sample
    nearest it."""
    t = np.asarray(t, dtype=float)
    frames = t[0] + np.arange(int(np.floor((t[-1] - t[0]) * fps + 1e-9)) + 1) / fps
    right = np.clip(np.searchsorted(t, frames), 1, max(1, len(t) - 1))
    left = right - 1
    if len(t) == 1:
        return np.zeros(len(frames), dtype=int)
    nearer_left = (frames - t[left]) <= (t[right] - frames)
    return np.where(nearer_left, left, right)


def render(trajectory: Trajectory, terrain: TerrainSpec, out: Path,
           fps: float = VIDEO_FPS) -> int:
    """Render the frames and write the MP4 in this process (MUJOCO_GL must be set before
    mujoco is imported: see the module docstring). Returns the number of frames."""
    import imageio.v2 as imageio
    import mujoco

    from biped_sim.simulator import BipedSim
    sim = BipedSim(terrain=terrain)
    model = sim.model
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, VIDEO_HEIGHT, VIDEO_WIDTH)
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.distance = CAMERA_DISTANCE_M
    camera.azimuth = CAMERA_AZIMUTH_DEG
    camera.elevation = CAMERA_ELEVATION_DEG
    joints = trajectory.position.shape[1]
    rows = frame_rows(trajectory.t, fps)
    writer = imageio.get_writer(out, format='FFMPEG', fps=fps, codec='libx264',
                                pixelformat='yuv420p', quality=6, macro_block_size=16)
    try:
        for k in rows:
            data.qpos[0:3] = trajectory.trunk_position[k]
            x, y, z, w = trajectory.trunk_orientation[k]
            data.qpos[3:7] = (w, x, y, z)
            data.qpos[7:7 + joints] = trajectory.position[k]
            mujoco.mj_kinematics(model, data)
            tx, ty, _ = trajectory.trunk_position[k]
            camera.lookat[:] = (tx, ty, sim.terrain.height(tx, ty) + CAMERA_LOOKAT_HEIGHT_M)
            renderer.update_scene(data, camera=camera)
            # shadows and reflections triple the software renderer's time per frame
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
            writer.append_data(renderer.render())
    finally:
        writer.close()
        renderer.close()
    return len(rows)


def write_video(trajectory: Trajectory, terrain: TerrainSpec, out: Path,
                fps: float = VIDEO_FPS) -> VideoResult:
    """Write `trajectory` replayed on `terrain` as the MP4 `out`, in a child process per
    backend tried (module docstring). Never raises for a missing backend or a failed
    render: the result says what happened."""
    out = Path(out)
    user_backend = os.environ.get('MUJOCO_GL', '').strip().lower()
    backends = (user_backend,) if user_backend else RENDER_BACKENDS
    duration = float(trajectory.t[-1] - trajectory.t[0])
    errors = []
    with tempfile.TemporaryDirectory(prefix='gait_video_') as tmp:
        samples = Path(tmp) / 'trajectory.npz'
        trajectory.save(samples)
        partial = out.with_name(out.name + '.part.mp4')
        for backend in backends:
            command = [sys.executable, '-m', 'gait_tools.video', str(samples), str(partial),
                       '--terrain', json.dumps(dataclasses.asdict(terrain)), '--fps', f'{fps:g}']
            env = dict(os.environ, MUJOCO_GL=backend)
            start = time.perf_counter()
            try:
                done = subprocess.run(command, env=env, capture_output=True, text=True,
                                      timeout=60.0 + RENDER_TIMEOUT_PER_S * duration)
            except subprocess.TimeoutExpired:
                errors.append(f'{backend}: timed out')
                partial.unlink(missing_ok=True)
                continue
            if done.returncode == 0 and partial.exists():
                partial.replace(out)
                frames = done.stdout.strip().split()[-1] if done.stdout.strip() else '?'
                return VideoResult(out, f'video: {out} ({frames} frames, {duration:.1f} s of '
                                        f'walk, rendered with {backend} in '
                                        f'{time.perf_counter() - start:.1f} s)')
            partial.unlink(missing_ok=True)
            lines = (done.stderr or done.stdout).strip().splitlines()
            errors.append(f'{backend}: {lines[-1] if lines else f"exit {done.returncode}"}')
    return VideoResult(None, 'no video: no OpenGL backend could render offscreen ('
                             + '; '.join(errors) + '); install EGL or OSMesa (Debian: libegl1, '
                             'libosmesa6) or set MUJOCO_GL')


def main(argv=None) -> int:
    """The child process of write_video: render a saved Trajectory to an MP4."""
    parser = argparse.ArgumentParser(prog='python -m gait_tools.video',
                                     description='render a saved trajectory (.npz) as MP4; '
                                     'MUJOCO_GL chooses the OpenGL backend')
    parser.add_argument('trajectory', type=Path)
    parser.add_argument('out', type=Path)
    parser.add_argument('--terrain', default='{}', help='TerrainSpec fields as JSON')
    parser.add_argument('--fps', type=float, default=VIDEO_FPS)
    args = parser.parse_args(argv)
    frames = render(Trajectory.load(args.trajectory), TerrainSpec(**json.loads(args.terrain)),
                    args.out, args.fps)
    print(frames)
    return 0


if __name__ == '__main__':
    sys.exit(main())
