"""The video of a walk (gait_tools.video): frames picked by time, an MP4 that decodes to them,
and an in-process run's video through gait_eval --video."""
import json
import subprocess
import sys

import numpy as np
import pytest

from biped_sim.terrain import TerrainSpec
from gait_tools.harness import ClosedLoop, load_preset
from gait_tools.video import (CAMERA_AZIMUTH_DEG, CAMERA_DISTANCE_M, CAMERA_LOOKAT_HEIGHT_M,
                              VIDEO_FPS, VIDEO_HEIGHT, VIDEO_WIDTH, Trajectory, frame_rows,
                              write_video)


def test_each_frame_shows_the_sample_nearest_its_time():
    t = np.array([0.0, 0.01, 0.03, 0.05, 0.11])
    rows = frame_rows(t, fps=25)            # frames at 0, 0.04, 0.08
    assert rows.tolist() == [0, 2, 3]       # 0.04 is nearer 0.03 than 0.05; 0.08 nearer 0.05
    assert frame_rows(np.array([2.0]), fps=25).tolist() == [0]
    assert len(frame_rows(np.arange(0.0, 10.0 + 1e-9, 0.001))) == 10 * 25 + 1


def test_the_camera_sees_the_robot_from_the_side_at_a_third_of_the_frame_or_more():
    """Side view (the camera's azimuth perpendicular to the walk along x), and the standing
    robot, sole to trunk top, at least a third of the frame's height and all of it in view."""
    import mujoco

    from biped_sim.model import scene_path
    model = mujoco.MjModel.from_xml_path(str(scene_path()))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key('home').id)
    mujoco.mj_forward(model, data)
    trunk = model.geom(next(g for g in range(model.ngeom) if model.geom_bodyid[g] ==
                            model.body('trunk').id))
    top = data.body('trunk').xpos[2] + trunk.size[2]
    visible = 2.0 * CAMERA_DISTANCE_M * np.tan(np.radians(model.vis.global_.fovy) / 2.0)
    assert CAMERA_AZIMUTH_DEG % 180.0 == 90.0
    assert top / visible >= 1.0 / 3.0
    # the look-at point is within the robot, and its feet and top stay inside the frame
    assert 0.0 < CAMERA_LOOKAT_HEIGHT_M < top
    assert CAMERA_LOOKAT_HEIGHT_M + visible / 2.0 > top and CAMERA_LOOKAT_HEIGHT_M < visible / 2.0


def test_a_trajectory_refuses_times_that_go_back():
    with pytest.raises(ValueError, match='must not decrease'):
        Trajectory([0.0, 0.2, 0.1], np.zeros((3, 3)), np.tile([0, 0, 0, 1.0], (3, 1)),
                   np.zeros((3, 10)))


def _decoded(path):
    import imageio.v3 as iio
    return iio.imread(path, plugin='FFMPEG')


def test_a_walk_is_written_as_an_mp4_of_its_frames(tmp_path):
    result = ClosedLoop(load_preset('default'), TerrainSpec('slope', slope_deg=5.0)).run(
        1.0, record=True)
    trace = result['trace']
    trajectory = Trajectory(trace['time_ns'] / 1e9, trace['trunk'], trace['trunk_orientation'],
                            trace['positions'])
    clip = write_video(trajectory, TerrainSpec('slope', slope_deg=5.0), tmp_path / 'walk.mp4')
    if clip.path is None:
        pytest.skip(clip.message)   # no OpenGL backend on this machine: the message says why
    frames = _decoded(clip.path)
    assert frames.shape == (VIDEO_FPS + 1, VIDEO_HEIGHT, VIDEO_WIDTH, 3)
    assert f'{VIDEO_FPS + 1} frames' in clip.message
    # the robot moves: consecutive frames differ (a stuck replay would repeat one image)
    assert np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean() > 1.0
    assert not (tmp_path / 'walk.mp4.part.mp4').exists()


def test_gait_eval_writes_the_video_of_its_run(tmp_path):
    out = tmp_path / 'run.mp4'
    proc = subprocess.run([sys.executable, '-m', 'gait_tools.gait_eval', '--duration', '0.5',
                           '--video', str(out), '--json'], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    assert 'trace' not in result and result['sim_time_s'] == pytest.approx(0.5)
    if 'gait_eval: no video:' in proc.stderr:
        pytest.skip(proc.stderr.strip().splitlines()[-1])
    assert f'gait_eval: video: {out}' in proc.stderr
    assert len(_decoded(out)) == int(0.5 * VIDEO_FPS) + 1
