"""Terrains: tilted by the asked angle, reproducible by seed, MJCF and lookup agree."""

import math

import mujoco
import numpy as np
import pytest

from biped_sim import Terrain, TerrainSpec
from biped_sim.model import build_spec
from biped_sim.terrain import HFIELD_FLAT_START_M, SLOPE_START_M


def compiled(spec):
    terrain = Terrain(spec)
    model = build_spec(terrain).compile()
    terrain.bind_model(model)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return terrain, model, data


def ray_height(model, data, x, y):
    """Height of the rendered terrain below (x, y), robot geoms excluded (geom group 0)."""
    groups = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
    geom = np.zeros(1, dtype=np.int32)
    distance = mujoco.mj_ray(model, data, np.array([x, y, 5.0]), np.array([0.0, 0.0, -1.0]),
                             groups, 1, -1, geom)
    assert distance >= 0.0, (x, y)
    return 5.0 - distance


@pytest.mark.parametrize('slope_deg', [10.0, -7.5, 25.0])
def test_slope_is_tilted_by_the_asked_angle(slope_deg):
    terrain, model, data = compiled(TerrainSpec('slope', slope_deg=slope_deg))
    x1, x2 = 1.0, 3.0
    for y in (0.0, 0.3):
        rise = ray_height(model, data, x2, y) - ray_height(model, data, x1, y)
        assert math.degrees(math.atan2(rise, x2 - x1)) == pytest.approx(slope_deg, abs=1e-6)
        for x in (x1, x2):
            assert terrain.height(x, y) == pytest.approx(ray_height(model, data, x, y), abs=1e-9)
    _, nx, ny, nz = terrain.height_normal(2.0, 0.0)
    assert math.degrees(math.atan2(-nx, nz)) == pytest.approx(slope_deg, abs=1e-9)
    assert ny == 0.0
    # Level start under the home pose.
    assert ray_height(model, data, 0.0, 0.2) == pytest.approx(0.0, abs=1e-9)
    assert terrain.height(SLOPE_START_M - 1e-6, 0.0) == 0.0


def test_slope_down_up_is_a_v_with_the_bottom_at_the_transition():
    angle = 10.0
    transition = 2.0
    terrain, model, data = compiled(TerrainSpec('slope_down_up', slope_deg=-angle,
                                                transition_m=transition))
    bottom = SLOPE_START_M + transition

    def measured_angle(x1, x2):
        rise = ray_height(model, data, x2, 0.0) - ray_height(model, data, x1, 0.0)
        return math.degrees(math.atan2(rise, x2 - x1))

    assert measured_angle(SLOPE_START_M + 0.2, bottom - 0.2) == pytest.approx(-angle, abs=1e-6)
    assert measured_angle(bottom + 0.2, bottom + 3.0) == pytest.approx(angle, abs=1e-6)
    depth = -transition * math.tan(math.radians(angle))
    assert ray_height(model, data, bottom, 0.0) == pytest.approx(depth, abs=1e-6)
    for x in (0.0, 1.0, bottom - 0.01, bottom + 0.01, 4.0, 10.0):
        assert terrain.height(x, 0.1) == pytest.approx(ray_height(model, data, x, 0.1),
                                                       abs=1e-9)


def test_heightfield_is_reproducible_by_seed_and_differs_between_seeds():
    first = Terrain(TerrainSpec('uneven', roughness_m=0.02, seed=7))
    again = Terrain(TerrainSpec('uneven', roughness_m=0.02, seed=7))
    other = Terrain(TerrainSpec('uneven', roughness_m=0.02, seed=8))
    heights = first._hfield.heights
    np.testing.assert_array_equal(heights, again._hfield.heights)
    assert np.abs(heights - other._hfield.heights).max() > 0.005
    assert np.abs(heights).max() == pytest.approx(0.02)
    # Level around the start, rough further on.
    x = first._hfield.x_min + first._hfield.spacing * np.arange(first._hfield.ncol)
    assert np.abs(heights[:, np.abs(x) <= HFIELD_FLAT_START_M[0]]).max() == 0.0
    assert np.abs(heights[:, x > 1.0]).std() > 0.002


def test_heightfield_lookup_matches_mujoco_geometry():
    terrain, model, data = compiled(TerrainSpec('uneven', roughness_m=0.02, seed=11))
    field = terrain._hfield
    rng = np.random.default_rng(0)
    # On grid nodes bilinear and MuJoCo's triangles coincide.
    for _ in range(20):
        col = int(rng.integers(5, field.ncol - 5))
        row = int(rng.integers(5, field.nrow - 5))
        x = field.x_min + col * field.spacing
        y = field.y_min + row * field.spacing
        assert terrain.height(x, y) == pytest.approx(ray_height(model, data, x, y), abs=1e-6)
    # Between nodes they differ by much less than the roughness.
    for x, y in rng.uniform([0.5, -0.8], [8.0, 0.8], size=(50, 2)):
        assert terrain.height(x, y) == pytest.approx(ray_height(model, data, x, y), abs=1e-3)


def test_heightfield_normal_is_the_gradient_normal():
    terrain = Terrain(TerrainSpec('uneven', roughness_m=0.03, seed=4))
    step = 1e-6
    for x, y in ((1.013, 0.207), (3.507, -0.413), (6.031, 0.005)):  # off grid lines
        height, nx, ny, nz = terrain.height_normal(x, y)
        slope_x = (terrain.height(x + step, y) - terrain.height(x - step, y)) / (2 * step)
        slope_y = (terrain.height(x, y + step) - terrain.height(x, y - step)) / (2 * step)
        expected = np.array([-slope_x, -slope_y, 1.0])
        np.testing.assert_allclose([nx, ny, nz], expected / np.linalg.norm(expected), atol=1e-5)


def test_level_terrain_is_flat():
    terrain, model, data = compiled(TerrainSpec())
    for x, y in ((0.0, 0.3), (5.0, -2.0)):
        assert terrain.height_normal(x, y) == (0.0, 0.0, 0.0, 1.0)
        assert ray_height(model, data, x, y) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize('kwargs, field', [
    ({'kind': 'stairs'}, 'kind'),
    ({'kind': 'slope', 'slope_deg': 45.0}, 'slope_deg'),
    ({'kind': 'slope', 'slope_deg': math.nan}, 'slope_deg'),
    ({'kind': 'slope_down_up', 'transition_m': 0.0}, 'transition_m'),
    ({'kind': 'uneven', 'roughness_m': -0.01}, 'roughness_m'),
    ({'kind': 'uneven', 'roughness_m': 0.5}, 'roughness_m'),
    ({'kind': 'uneven', 'seed': -1}, 'seed'),
    ({'kind': 'uneven', 'seed': 1.5}, 'seed'),
])
def test_terrain_spec_validation_names_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        TerrainSpec(**kwargs)


def test_zero_roughness_uneven_is_flat_and_compiles():
    terrain, model, data = compiled(TerrainSpec('uneven', roughness_m=0.0))
    assert terrain.height(3.0, 0.2) == pytest.approx(0.0, abs=1e-9)
    assert model.nhfield == 1


def test_a_terrain_describes_itself_with_the_fields_its_kind_reads():
    assert TerrainSpec().describe() == 'level ground'
    assert TerrainSpec('slope', slope_deg=-5.0).describe() == 'a slope of -5 deg (positive uphill)'
    assert (TerrainSpec('slope_down_up', slope_deg=10.0, transition_m=1.5).describe()
            == '10 deg down for 1.5 m, then 10 deg up')
    assert (TerrainSpec('uneven', roughness_m=0.003, seed=4).describe()
            == 'uneven ground of 3 mm roughness, seed 4')
