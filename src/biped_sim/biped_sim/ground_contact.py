"""Explicit spring-damper ground under the soles (thesis section 5.6).

The thesis (Yobotics! simulator) models the ground as a spring-damper, 40000 N/m and
100 N s/m. MuJoCo's native contact is a soft *constraint* whose parameters act on a reference
acceleration: with impedance d the contact sinks (1 - d) g / (d k) and bounces at sqrt(d k), so
it cannot match both the static sinkage m g / k and the bounce frequency sqrt(k / m) of a real
spring unless d -> 0, which also makes its friction slide freely. This module therefore computes
the ground force itself, at the four sole corners of each foot, and hands it to MuJoCo as an
external wrench on the foot body (``data.xfrc_applied``); the native contact of the soles is
switched off.

Per contact point i, with penetration depth delta_i >= 0 along the surface normal n:
    normal:      f_n = max(0, k_p delta_i - b_p (v_i . n))
    tangential:  f_t = k_t,p (a_i - p_i)_t - b_t,p (v_i)_t,  limited to |f_t| <= mu f_n
where a_i is the anchor (the ground point where the corner touched down). Past the friction
limit the point slips: the anchor is moved so that its spring gives exactly the limited force.
This is the common linear stick-slip model of point-contact simulators; the thesis gives one
stiffness and one damping for the ground, used here for the normal and tangential directions.

Distribution of the thesis' numbers (section 5.6 does not say where they act), the
parameter ``model``:

- ``total`` (the default): k and b are the total stiffness and damping under the standing
  robot, i.e. under both flat soles (eight corner points), so each point carries
  k / 8 = 5000 N/m and b / 8 = 12.5 N s/m. Then the robot standing on both feet sinks
  m g / k = 0.69 mm and bounces at sqrt(k / m) = 119.5 rad/s (19.0 Hz), damping ratio
  b / (2 sqrt(k m)) = 0.15, as one spring-damper of the thesis' constants under a 2.8 kg body.
  In single support the stance sole carries half of it (20000 N/m).
- ``per_point``: k and b act at each contact point, as a ground model of the thesis' simulator
  (Yobotics!, whose successor is IHMC's Simulation Construction Set) applies its constants
  at every ground contact point: eight times stiffer and more damped under the standing robot
  (320000 N/m, 800 N s/m: 0.09 mm of sinkage, 338 rad/s, damping ratio 0.42).
"""

from __future__ import annotations

import dataclasses
import math

import mujoco

#: Corner sites of each sole, in the order used for the contact points.
CORNER_SUFFIXES = ('fl', 'fr', 'bl', 'br')
FOOT_BODIES = ('l_foot', 'r_foot')
POINTS_PER_FOOT = len(CORNER_SUFFIXES)
GROUND_MODELS = ('total', 'per_point')
"""Readings of the thesis' ground constants (GroundContactParams.model; module doc)."""


def contact_site_names(foot_body):
    """Names of the four sole-corner sites of a foot body."""
    return tuple(f'{foot_body}_contact_{suffix}' for suffix in CORNER_SUFFIXES)


def contact_velocity_sensor_name(site_name):
    """Name of the world-frame linear velocity sensor of a contact site."""
    return f'{site_name}_linvel'


@dataclasses.dataclass(frozen=True)
class GroundContactParams:
    """Constants of the ground model; totals are spread evenly over the eight sole corners.

    Attributes:
        stiffness: normal stiffness, N/m (thesis: 40000): the total under both flat soles
            (``model`` 'total') or that of each contact point ('per_point').
        model: where the constants act, GROUND_MODELS: 'total' (spread over the eight
            corners) or 'per_point' (at each corner).
        damping: total normal damping, N s/m (thesis: 100).
        tangential_stiffness: total tangential (stick) stiffness, N/m; the thesis gives one
            value for the ground, used here for both directions.
        tangential_damping: total tangential damping, N s/m.
        friction: Coulomb friction coefficient mu (the thesis gives none; 0.8, rubber sole
            on a hard floor; it holds the stance foot on the thesis' 10 deg slope with margin,
            tan 10 deg = 0.18).
    """

    stiffness: float = 40000.0
    damping: float = 100.0
    tangential_stiffness: float = 40000.0
    tangential_damping: float = 100.0
    friction: float = 0.8
    model: str = 'total'

    @property
    def points_sharing(self) -> int:
        """Over how many contact points each constant is spread (8 or 1)."""
        return POINTS_PER_FOOT * len(FOOT_BODIES) if self.model == 'total' else 1

    @property
    def total_stiffness(self) -> float:
        """The normal stiffness under both flat soles, N/m."""
        return self.stiffness * POINTS_PER_FOOT * len(FOOT_BODIES) / self.points_sharing

    def __post_init__(self):
        if self.model not in GROUND_MODELS:
            raise ValueError(f'ground model {self.model!r} is not one of {GROUND_MODELS}')
        # The forces are explicit in the 0.5 ms step: these ranges stay well inside its
        # stability limit for the 0.1 kg feet.
        for name, low, high in (('stiffness', 1.0, 1e6), ('damping', 0.0, 1000.0),
                                ('tangential_stiffness', 1.0, 1e6),
                                ('tangential_damping', 0.0, 1000.0), ('friction', 0.0, 10.0)):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)
                    and low <= value <= high):
                raise ValueError(f'{name}={value!r} is outside [{low}, {high}]')


class SpringDamperGround:
    """Computes the thesis' ground force at the sole corners and applies it to the feet.

    Call ``apply()`` once per physics step after ``mujoco.mj_step1`` (positions and velocities
    of the current state known) and before ``mujoco.mj_step2``. The model needs the eight
    corner sites as consecutive site ids (left foot first) and, for each, a ``framelinvel``
    sensor in the world frame named by ``contact_velocity_sensor_name``, all consecutive
    (``biped_sim.model.build_spec`` adds them). Level ground takes a fast path with the
    normal fixed to +z; other terrains query ``terrain.height_normal`` per touching corner.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, terrain,
                 params: GroundContactParams = GroundContactParams()):
        self.params = params
        self._terrain = terrain
        self._level = terrain.spec.kind == 'level'
        point_count = POINTS_PER_FOOT * len(FOOT_BODIES)
        #: Per-corner constants (N/m, N s/m): the totals spread over the eight corners, or
        #: the constants themselves at each corner (params.model).
        share = params.points_sharing
        self.point_stiffness = params.stiffness / share
        self.point_damping = params.damping / share
        self.point_tangential_stiffness = params.tangential_stiffness / share
        self.point_tangential_damping = params.tangential_damping / share
        site_names = [name for foot in FOOT_BODIES for name in contact_site_names(foot)]
        sites = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name) for name in site_names]
        if sites != list(range(sites[0], sites[0] + point_count)):
            raise ValueError(f'sole corner sites must have consecutive ids, got {sites}')
        addresses = [int(model.sensor(contact_velocity_sensor_name(name)).adr[0])
                     for name in site_names]
        if addresses != list(range(addresses[0], addresses[0] + 3 * point_count, 3)):
            raise ValueError('sole corner velocity sensors must be consecutive')
        self._positions = data.site_xpos[sites[0]:sites[0] + point_count].reshape(-1)
        self._velocities = data.sensordata[addresses[0]:addresses[0] + 3 * point_count]
        self._foot_ids = tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, foot)
                               for foot in FOOT_BODIES)
        self._xpos = data.xpos
        self._xipos = data.xipos
        self._xmat = data.xmat
        self._xfrc_rows = tuple(data.xfrc_applied[body] for body in self._foot_ids)
        # Contact state per corner: touching flag and anchor (world point of touch-down).
        self._touching = [False] * point_count
        self._anchors = [0.0] * (3 * point_count)
        self._depths = [0.0] * point_count
        # Ground wrench of the last apply(), per foot: world force and world torque about the
        # foot's centre of mass (what xfrc_applied takes).
        self._wrenches = ([0.0] * 6, [0.0] * 6)

    def reset(self):
        """Forget touch-downs (anchors) and forces, as after a reset of the robot."""
        point_count = len(self._touching)
        self._touching[:] = [False] * point_count
        self._depths[:] = [0.0] * point_count
        for foot, row in enumerate(self._xfrc_rows):
            self._wrenches[foot][:] = [0.0] * 6
            row[:] = 0.0

    def apply(self):
        """Compute the ground force at the current state and write it to xfrc_applied."""
        positions = self._positions.tolist()
        velocities = self._velocities.tolist()
        xipos = self._xipos
        feet = self._foot_ids
        if self._level:
            left = self._level_foot(positions, velocities, 0, xipos[feet[0]].tolist())
            right = self._level_foot(positions, velocities, 4, xipos[feet[1]].tolist())
        else:
            left = self._terrain_foot(positions, velocities, 0, xipos[feet[0]].tolist())
            right = self._terrain_foot(positions, velocities, 4, xipos[feet[1]].tolist())
        self._wrenches[0][:] = left
        self._wrenches[1][:] = right
        self._xfrc_rows[0][:] = left
        self._xfrc_rows[1][:] = right

    def reapply(self):
        """Write the last computed wrenches to xfrc_applied again (it may have been cleared)."""
        self._xfrc_rows[0][:] = self._wrenches[0]
        self._xfrc_rows[1][:] = self._wrenches[1]

    def _level_foot(self, positions, velocities, first, com):
        """Ground wrench on one foot on level ground (z = 0, normal +z); see module doc."""
        touching = self._touching
        anchors = self._anchors
        depths = self._depths
        k = self.point_stiffness
        b = self.point_damping
        kt = self.point_tangential_stiffness
        bt = self.point_tangential_damping
        mu = self.params.friction
        com_x, com_y, com_z = com
        force_x = force_y = force_z = torque_x = torque_y = torque_z = 0.0
        for point in range(first, first + POINTS_PER_FOOT):
            j = 3 * point
            z = positions[j + 2]
            if z >= 0.0:
                touching[point] = False
                depths[point] = 0.0
                continue
            x = positions[j]
            y = positions[j + 1]
            depths[point] = -z
            vx = velocities[j]
            vy = velocities[j + 1]
            fz = -k * z - b * velocities[j + 2]
            if fz < 0.0:
                fz = 0.0  # the ground pushes, it never pulls
            if touching[point]:
                ax = anchors[j]
                ay = anchors[j + 1]
            else:
                ax = x
                ay = y
                touching[point] = True
            fx = kt * (ax - x) - bt * vx
            fy = kt * (ay - y) - bt * vy
            limit = mu * fz
            squared = fx * fx + fy * fy
            if squared > limit * limit:
                scale = limit / math.sqrt(squared)
                fx *= scale
                fy *= scale
                # Slip: move the anchor so that its spring alone gives the limited force.
                ax = x + fx / kt
                ay = y + fy / kt
            anchors[j] = ax
            anchors[j + 1] = ay
            rx = x - com_x
            ry = y - com_y
            rz = z - com_z
            force_x += fx
            force_y += fy
            force_z += fz
            torque_x += ry * fz - rz * fy
            torque_y += rz * fx - rx * fz
            torque_z += rx * fy - ry * fx
        return force_x, force_y, force_z, torque_x, torque_y, torque_z

    def _terrain_foot(self, positions, velocities, first, com):
        """Ground wrench on one foot on any terrain (height and normal from the terrain)."""
        touching = self._touching
        anchors = self._anchors
        depths = self._depths
        max_height = self._terrain.max_height
        height_normal = self._terrain.height_normal
        k = self.point_stiffness
        b = self.point_damping
        kt = self.point_tangential_stiffness
        bt = self.point_tangential_damping
        mu = self.params.friction
        com_x, com_y, com_z = com
        force_x = force_y = force_z = torque_x = torque_y = torque_z = 0.0
        for point in range(first, first + POINTS_PER_FOOT):
            j = 3 * point
            x = positions[j]
            y = positions[j + 1]
            z = positions[j + 2]
            if z >= max_height:
                touching[point] = False
                depths[point] = 0.0
                continue
            height, nx, ny, nz = height_normal(x, y)
            depth = (height - z) * nz  # distance below the local tangent plane
            if depth <= 0.0:
                touching[point] = False
                depths[point] = 0.0
                continue
            depths[point] = depth
            vx = velocities[j]
            vy = velocities[j + 1]
            vz = velocities[j + 2]
            normal_speed = vx * nx + vy * ny + vz * nz
            normal_force = k * depth - b * normal_speed
            if normal_force < 0.0:
                normal_force = 0.0
            if touching[point]:
                ax = anchors[j]
                ay = anchors[j + 1]
                az = anchors[j + 2]
            else:
                # Touch-down: anchor at the surface point along the normal.
                ax = x + depth * nx
                ay = y + depth * ny
                az = z + depth * nz
                touching[point] = True
            ex = ax - x
            ey = ay - y
            ez = az - z
            along = ex * nx + ey * ny + ez * nz
            fx = kt * (ex - along * nx) - bt * (vx - normal_speed * nx)
            fy = kt * (ey - along * ny) - bt * (vy - normal_speed * ny)
            fz = kt * (ez - along * nz) - bt * (vz - normal_speed * nz)
            limit = mu * normal_force
            squared = fx * fx + fy * fy + fz * fz
            if squared > limit * limit:
                scale = limit / math.sqrt(squared)
                fx *= scale
                fy *= scale
                fz *= scale
                ax = x + fx / kt
                ay = y + fy / kt
                az = z + fz / kt
            anchors[j] = ax
            anchors[j + 1] = ay
            anchors[j + 2] = az
            fx += normal_force * nx
            fy += normal_force * ny
            fz += normal_force * nz
            rx = x - com_x
            ry = y - com_y
            rz = z - com_z
            force_x += fx
            force_y += fy
            force_z += fz
            torque_x += ry * fz - rz * fy
            torque_y += rz * fx - rx * fz
            torque_z += rx * fy - ry * fx
        return force_x, force_y, force_z, torque_x, torque_y, torque_z

    def foot_wrench(self, foot, out):
        """Write the ground's wrench on a foot (0 left, 1 right) into ``out`` (6,).

        Force xyz (N) then torque xyz (N m) about the foot origin (the sole centre), both in
        the foot frame, as a force-torque sensor at the sole would report. Zero in flight.
        Uses the kinematics of the last ``mj_step1``, i.e. of the state the force belongs to.
        """
        fx, fy, fz, tx, ty, tz = self._wrenches[foot]
        body = self._foot_ids[foot]
        ox, oy, oz = self._xpos[body].tolist()
        cx, cy, cz = self._xipos[body].tolist()
        # Torque about the origin: tau_o = tau_com + (com - origin) x F.
        dx = cx - ox
        dy = cy - oy
        dz = cz - oz
        tx += dy * fz - dz * fy
        ty += dz * fx - dx * fz
        tz += dx * fy - dy * fx
        r = self._xmat[body].tolist()  # row-major foot-to-world rotation; out = R^T v
        out[:] = (r[0] * fx + r[3] * fy + r[6] * fz,
                  r[1] * fx + r[4] * fy + r[7] * fz,
                  r[2] * fx + r[5] * fy + r[8] * fz,
                  r[0] * tx + r[3] * ty + r[6] * tz,
                  r[1] * tx + r[4] * ty + r[7] * tz,
                  r[2] * tx + r[5] * ty + r[8] * tz)

    def world_wrench(self, foot):
        """Last ground wrench on a foot in the world frame: force, torque about its CoM."""
        return tuple(self._wrenches[foot])

    def depths(self, foot):
        """Penetration depths (m) of a foot's four corners at the last ``apply()``."""
        first = POINTS_PER_FOOT * foot
        return tuple(self._depths[first:first + POINTS_PER_FOOT])

    def touching(self, foot):
        """Whether each of a foot's four corners touched the ground at the last ``apply()``."""
        first = POINTS_PER_FOOT * foot
        return tuple(self._touching[first:first + POINTS_PER_FOOT])
