"""Terrains for the biped simulator, each reproducible from a few parameters.

A terrain has two faces that must agree: the geometry that MuJoCo renders (and that the
fall-cushion geoms of a fallen robot collide with), added to an ``mujoco.MjSpec``, and the
height / normal function that the explicit ground-contact model of the soles evaluates at every
physics step. Both are built here from the same numbers: analytic planes for the slopes, and
for the uneven ground the very elevation array of the compiled model's height field.

Every terrain is level (z = 0) around the start so that the ``home`` keyframe stands on flat
ground whatever the terrain: for the slopes the incline begins at ``SLOPE_START_M`` ahead of
the origin (the toes are at +0.0375 m); the uneven ground ramps its roughness in between
``|x| = 0.2 m`` and ``|x| = 0.5 m``. The walking direction is +x.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

TERRAIN_KINDS = ('level', 'slope', 'slope_down_up', 'uneven')

#: x (m) at which the slopes begin; level ground before it.
SLOPE_START_M = 0.2
#: Largest slope magnitude accepted (deg); the thesis walks 10 deg (section 5.8).
MAX_SLOPE_DEG = 30.0
#: Accepted range of the down-up transition distance (m).
MIN_TRANSITION_M = 0.05
MAX_TRANSITION_M = 100.0
#: Largest roughness amplitude accepted (m); the leg is 0.16 m long.
MAX_ROUGHNESS_M = 0.05
MAX_SEED = 2**32 - 1

#: Height field extent and resolution (m). Beyond the grid the edge heights continue.
HFIELD_X_RANGE_M = (-1.0, 9.0)
HFIELD_Y_RANGE_M = (-1.0, 1.0)
HFIELD_SPACING_M = 0.02
#: Correlation length of the roughness: standard deviation of the Gaussian smoothing (m),
#: about half a foot length, so that bumps are felt by the four sole corners.
HFIELD_SMOOTHING_M = 0.04
#: Level patch around the start of the uneven ground: roughness is zero for |x| below the
#: first value and full above the second (smoothstep in between).
HFIELD_FLAT_START_M = (0.2, 0.5)

#: Extent of the rendered slope sections (m); the analytic height continues beyond it.
_RENDER_BACK_M = 5.0
_RENDER_AHEAD_M = 20.0
_RENDER_HALF_WIDTH_M = 2.0
_BOX_HALF_THICKNESS_M = 0.05


@dataclasses.dataclass(frozen=True)
class TerrainSpec:
    """Parameters of a terrain; fields that a kind does not use are ignored (still checked).

    Attributes:
        kind: 'level', 'slope' (one incline), 'slope_down_up' (thesis section 5.8: downhill
            at |slope_deg| for transition_m, then uphill at |slope_deg|, a V), or 'uneven'
            (random height field).
        slope_deg: incline angle in degrees, positive uphill in +x ('slope'); its magnitude is
            used by 'slope_down_up'. Range [-30, 30].
        transition_m: horizontal length of the downhill part of 'slope_down_up' (m),
            range [0.05, 100].
        roughness_m: peak height amplitude of 'uneven' (m): the largest |height| of the field
            equals roughness_m. Range [0, 0.05].
        seed: random seed of 'uneven' (integer in [0, 2**32 - 1]); the same seed gives the
            same height field.
    """

    kind: str = 'level'
    slope_deg: float = 0.0
    transition_m: float = 1.0
    roughness_m: float = 0.0
    seed: int = 0

    def __post_init__(self):
        if self.kind not in TERRAIN_KINDS:
            raise ValueError(f'kind={self.kind!r} is not one of {TERRAIN_KINDS}')
        _check_range('slope_deg', self.slope_deg, -MAX_SLOPE_DEG, MAX_SLOPE_DEG)
        _check_range('transition_m', self.transition_m, MIN_TRANSITION_M, MAX_TRANSITION_M)
        _check_range('roughness_m', self.roughness_m, 0.0, MAX_ROUGHNESS_M)
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)):
            raise ValueError(f'seed={self.seed!r} must be an integer in [0, {MAX_SEED}]')
        if not 0 <= self.seed <= MAX_SEED:
            raise ValueError(f'seed={self.seed} is outside [0, {MAX_SEED}]')

    def describe(self) -> str:
        """The terrain in words, with the fields its kind reads (e.g. '10 deg down for 1 m,
        then 10 deg up')."""
        if self.kind == 'slope':
            return f'a slope of {self.slope_deg:+g} deg (positive uphill)'
        if self.kind == 'slope_down_up':
            return (f'{abs(self.slope_deg):g} deg down for {self.transition_m:g} m, then '
                    f'{abs(self.slope_deg):g} deg up')
        if self.kind == 'uneven':
            return f'uneven ground of {self.roughness_m * 1000:g} mm roughness, seed {self.seed}'
        return 'level ground'


def _check_range(name, value, low, high):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f'{name}={value!r} must be a number in [{low}, {high}]')
    if not (math.isfinite(value) and low <= value <= high):
        raise ValueError(f'{name}={value} is outside [{low}, {high}]')


class Terrain:
    """Height and normal of the ground, and its MJCF geometry, for one ``TerrainSpec``.

    ``height_normal(x, y)`` returns ``(h, nx, ny, nz)``: the ground height (m) below the world
    point (x, y) and the unit upward surface normal there. It works on plain floats because
    the ground-contact model calls it for each sole corner at every physics step.
    """

    def __init__(self, spec: TerrainSpec):
        self.spec = spec
        # Piecewise-planar profile h(x): list of (x_begin, height at x_begin, slope angle rad).
        self._sections = []
        self._hfield = None
        if spec.kind == 'level':
            self._sections = [(-math.inf, 0.0, 0.0)]
        elif spec.kind == 'slope':
            self._sections = [(-math.inf, 0.0, 0.0),
                              (SLOPE_START_M, 0.0, math.radians(spec.slope_deg))]
        elif spec.kind == 'slope_down_up':
            angle = math.radians(abs(spec.slope_deg))
            bottom_x = SLOPE_START_M + spec.transition_m
            bottom_z = -spec.transition_m * math.tan(angle)
            self._sections = [(-math.inf, 0.0, 0.0),
                              (SLOPE_START_M, 0.0, -angle),
                              (bottom_x, bottom_z, angle)]
        else:
            self._hfield = _HeightField(spec.roughness_m, spec.seed)
        # Precomputed per section: (x_begin, h_begin, tan, nx, nz) for the hot path.
        self._fast_sections = tuple(
            (x0, h0, math.tan(a), -math.sin(a), math.cos(a)) for x0, h0, a in self._sections)
        if self._hfield is not None:
            self.height_normal = self._hfield.height_normal
        elif len(self._sections) == 1:
            self.height_normal = _level_height_normal
        else:
            self.height_normal = self._piecewise_height_normal
        self.max_height = self._max_height()

    def _max_height(self):
        """Upper bound of the ground height (m), used to skip contact checks quickly."""
        if self._hfield is not None:
            return self._hfield.max_height
        if len(self._sections) == 1:
            return 0.0
        return math.inf  # an uphill incline rises without bound

    def _piecewise_height_normal(self, x, y):
        """Height and normal of the piecewise-planar profile (eq.: h = h0 + tan(a) (x - x0))."""
        sections = self._fast_sections
        index = len(sections) - 1
        while x < sections[index][0]:
            index -= 1
        x0, h0, slope, nx, nz = sections[index]
        if x0 == -math.inf:
            return h0, nx, 0.0, nz
        return h0 + slope * (x - x0), nx, 0.0, nz

    def height(self, x, y):
        """Ground height (m) below the world point (x, y)."""
        return self.height_normal(float(x), float(y))[0]

    def add_to_spec(self, spec: mujoco.MjSpec, floor_name='floor'):
        """Replace the level floor geom of a scene spec by this terrain's geometry.

        Level ground keeps the scene's plane. Slopes become thin boxes whose top faces are the
        planar sections (boxes, not planes, because a MuJoCo plane is infinite for collision).
        Uneven ground becomes a height field named 'terrain' whose elevation data is the
        array that ``height_normal`` interpolates after ``bind_model``.
        """
        if self.spec.kind == 'level':
            return
        floor = spec.geom(floor_name)
        material = floor.material
        spec.delete(floor)
        world = spec.worldbody
        if self._hfield is not None:
            self._hfield.add_to_spec(spec, material)
            return
        ends = [s[0] for s in self._sections[1:]] + [self._sections[-1][0] + _RENDER_AHEAD_M]
        begins = [-_RENDER_BACK_M] + [s[0] for s in self._sections[1:]]
        for index, ((_, _, angle), x_begin, x_end) in enumerate(
                zip(self._sections, begins, ends)):
            if x_end <= x_begin:
                continue
            z_begin = self.height(x_begin + 1e-9, 0.0)
            z_end = z_begin + math.tan(angle) * (x_end - x_begin)
            normal = np.array([-math.sin(angle), 0.0, math.cos(angle)])
            centre = (np.array([0.5 * (x_begin + x_end), 0.0, 0.5 * (z_begin + z_end)])
                      - _BOX_HALF_THICKNESS_M * normal)
            geom = world.add_geom()
            geom.name = f'terrain_{index}'
            geom.type = mujoco.mjtGeom.mjGEOM_BOX
            half_length = 0.5 * (x_end - x_begin) / math.cos(angle)
            geom.size = [half_length, _RENDER_HALF_WIDTH_M, _BOX_HALF_THICKNESS_M]
            geom.pos = centre
            # Rotation about +y by -angle makes the box top rise with x for angle > 0.
            geom.quat = [math.cos(-0.5 * angle), 0.0, math.sin(-0.5 * angle), 0.0]
            geom.material = material

    def bind_model(self, model: mujoco.MjModel):
        """Read the compiled height field back so the lookup uses MuJoCo's own array."""
        if self._hfield is not None:
            self._hfield.bind_model(model)


def _level_height_normal(x, y):
    """Level ground: height 0, normal +z."""
    return 0.0, 0.0, 0.0, 1.0


class _HeightField:
    """Random height field: smoothed uniform noise with a given peak amplitude and seed."""

    def __init__(self, roughness_m, seed):
        x_min, x_max = HFIELD_X_RANGE_M
        y_min, y_max = HFIELD_Y_RANGE_M
        self.ncol = int(round((x_max - x_min) / HFIELD_SPACING_M)) + 1
        self.nrow = int(round((y_max - y_min) / HFIELD_SPACING_M)) + 1
        self.x_min, self.y_min = x_min, y_min
        self.spacing = HFIELD_SPACING_M
        self.heights = self._generate(roughness_m, seed)  # (nrow, ncol), row = y index
        self._set_lookup(self.heights)

    def _generate(self, roughness_m, seed):
        if roughness_m == 0.0:
            return np.zeros((self.nrow, self.ncol))
        rng = np.random.default_rng(seed)
        noise = rng.uniform(-1.0, 1.0, size=(self.nrow, self.ncol))
        sigma_cells = HFIELD_SMOOTHING_M / self.spacing
        half = int(math.ceil(3.0 * sigma_cells))
        offsets = np.arange(-half, half + 1)
        kernel = np.exp(-0.5 * (offsets / sigma_cells) ** 2)
        kernel /= kernel.sum()
        # Separable Gaussian smoothing, edges padded by reflection.
        padded = np.pad(noise, half, mode='reflect')
        rows = np.apply_along_axis(np.convolve, 1, padded, kernel, mode='valid')
        smooth = np.apply_along_axis(np.convolve, 0, rows, kernel, mode='valid')
        smooth -= smooth.mean()
        smooth *= roughness_m / np.abs(smooth).max()
        x = self.x_min + self.spacing * np.arange(self.ncol)
        flat_end, full_start = HFIELD_FLAT_START_M
        ramp = np.clip((np.abs(x) - flat_end) / (full_start - flat_end), 0.0, 1.0)
        ramp = ramp * ramp * (3.0 - 2.0 * ramp)
        return smooth * ramp[np.newaxis, :]

    def _set_lookup(self, heights):
        self.heights = heights
        self._flat = heights.ravel().tolist()
        self.max_height = float(heights.max())

    def add_to_spec(self, spec, material):
        """Add the height field asset and geom; MuJoCo stores elevation normalised to [0, 1]."""
        low = float(self.heights.min())
        span = float(self.heights.max()) - low
        if span <= 0.0:
            span = 1e-6  # MuJoCo needs a positive elevation scale; data are all zero
        normalised = (self.heights - low) / span
        hfield = spec.add_hfield()
        hfield.name = 'terrain'
        half_x = 0.5 * (self.ncol - 1) * self.spacing
        half_y = 0.5 * (self.nrow - 1) * self.spacing
        hfield.size = [half_x, half_y, span, 0.05]
        hfield.nrow = self.nrow
        hfield.ncol = self.ncol
        hfield.userdata = normalised.ravel().tolist()
        geom = spec.worldbody.add_geom()
        geom.name = 'terrain'
        geom.type = mujoco.mjtGeom.mjGEOM_HFIELD
        geom.hfieldname = 'terrain'
        geom.pos = [self.x_min + half_x, self.y_min + half_y, low]
        geom.material = material

    def bind_model(self, model):
        """Rebuild the lookup grid from the compiled model's hfield_data (float32)."""
        hfield_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_HFIELD, 'terrain')
        geom_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, 'terrain')
        start = model.hfield_adr[hfield_id]
        count = model.hfield_nrow[hfield_id] * model.hfield_ncol[hfield_id]
        data = model.hfield_data[start:start + count].astype(np.float64)
        heights = (model.geom_pos[geom_id, 2]
                   + model.hfield_size[hfield_id, 2] * data.reshape(self.nrow, self.ncol))
        self._set_lookup(heights)

    def height_normal(self, x, y):
        """Bilinear height and its gradient normal, n = (-dh/dx, -dh/dy, 1) / norm."""
        spacing = self.spacing
        u = (x - self.x_min) / spacing
        v = (y - self.y_min) / spacing
        ncol = self.ncol
        last_col = ncol - 1
        last_row = self.nrow - 1
        # Clamp to the grid: beyond it the edge heights continue.
        if u < 0.0:
            u = 0.0
        elif u > last_col:
            u = float(last_col)
        if v < 0.0:
            v = 0.0
        elif v > last_row:
            v = float(last_row)
        col = int(u)
        row = int(v)
        if col == last_col:
            col -= 1
        if row == last_row:
            row -= 1
        fu = u - col
        fv = v - row
        flat = self._flat
        i00 = row * ncol + col
        h00 = flat[i00]
        h01 = flat[i00 + 1]
        h10 = flat[i00 + ncol]
        h11 = flat[i00 + ncol + 1]
        h0 = h00 + (h01 - h00) * fu
        h1 = h10 + (h11 - h10) * fu
        height = h0 + (h1 - h0) * fv
        dh_dx = ((h01 - h00) * (1.0 - fv) + (h11 - h10) * fv) / spacing
        dh_dy = (h1 - h0) / spacing
        norm = math.sqrt(dh_dx * dh_dx + dh_dy * dh_dy + 1.0)
        return height, -dh_dx / norm, -dh_dy / norm, 1.0 / norm
