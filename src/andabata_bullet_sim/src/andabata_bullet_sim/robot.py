"""Andabata's body in a pybullet client (no ROS): the URDF, its drive, suspension and tyres.

Robot.actuate() sets the forces of one physics step from the tread setpoints; the caller
steps the simulation. Geometry and masses come from the URDF, drive constants from robot.yaml.
"""
import math
import os

import numpy as np
import pybullet as pb

from andabata_bullet_sim import drive
from andabata_bullet_sim.raycaster import GRASS, ROBOT, SOLID

WHEELS = ('front_left', 'front_right', 'rear_left', 'rear_right')


def quat_to_matrix(q):
    return np.array(pb.getMatrixFromQuaternion(q)).reshape(3, 3)


class Robot:
    """The URDF loaded into client cid; terrain_uids: the bodies its tyres roll on."""

    def __init__(self, cid, urdf_path, robot_cfg, sim_cfg, terrain_uids):
        if not os.path.isfile(urdf_path):
            raise FileNotFoundError('URDF not found: %s' % urdf_path)
        self.cid = c = cid
        self.physics = ph = sim_cfg['physics']
        self.terrain_uids = terrain_uids
        self.uid = r = pb.loadURDF(urdf_path, [0, 0, 1], flags=pb.URDF_USE_INERTIA_FROM_FILE,
                                   physicsClientId=c)
        self.joint = {}
        self.link = {}
        for j in range(pb.getNumJoints(r, physicsClientId=c)):
            info = pb.getJointInfo(r, j, physicsClientId=c)
            self.joint[info[1].decode()] = j
            self.link[info[12].decode()] = j
        self.link['base_link'] = -1
        for j in range(-1, pb.getNumJoints(r, physicsClientId=c)):
            pb.setCollisionFilterGroupMask(r, j, ROBOT, SOLID | GRASS, physicsClientId=c)
        self.wheel_j = [self.joint[w + '_wheel'] for w in WHEELS]
        self.susp_j = [self.joint[w + '_suspension'] for w in WHEELS]
        self.spin_j = self.joint['laser_rotation']
        self.left_j = [self.joint['front_left_wheel'], self.joint['rear_left_wheel']]
        self.right_j = [self.joint['front_right_wheel'], self.joint['rear_right_wheel']]
        self.wheel_index = {j: k for k, j in enumerate(self.wheel_j)}
        for j in self.wheel_j:  # their friction on the terrain is _tyre_forces()
            pb.changeDynamics(r, j, lateralFriction=0.0, rollingFriction=0.0,
                              spinningFriction=0.0, physicsClientId=c)
        # joint forces replace the default motors of the suspension
        pb.setJointMotorControlArray(r, self.susp_j, pb.VELOCITY_CONTROL, forces=[0.0] * 4,
                                     physicsClientId=c)
        for j in range(pb.getNumJoints(r, physicsClientId=c)):
            pb.changeDynamics(r, j, jointDamping=0.0, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=c)
        masses = {name: pb.getDynamicsInfo(r, j, physicsClientId=c)[0]
                  for name, j in self.link.items()}
        self.total_mass = sum(masses.values())
        unsprung = sum(masses[w + '_wheel_link'] + masses[w + '_suspension_link'] for w in WHEELS)
        self.preload = (self.total_mass - unsprung) * ph['gravity'] / 4.0
        self.base_inertial = np.array(pb.getDynamicsInfo(r, -1, physicsClientId=c)[3])
        # the scanner's pose on the base, read from the URDF at phi = 0
        pb.resetBasePositionAndOrientation(r, [0, 0, 0], [0, 0, 0, 1], physicsClientId=c)
        pb.resetJointState(r, self.spin_j, 0.0, physicsClientId=c)
        ls = pb.getLinkState(r, self.link['laser_link'], computeForwardKinematics=1,
                             physicsClientId=c)
        com = np.array(pb.getBasePositionAndOrientation(r, physicsClientId=c)[0])
        self.p_base_laser = np.array(ls[4]) - (com - self.base_inertial)
        self.r_mount_laser = quat_to_matrix(ls[5])
        jinfo = pb.getJointInfo(r, self.spin_j, physicsClientId=c)
        if np.linalg.norm(np.array(jinfo[13]) - [0, 0, 1]) > 1e-6 or \
                np.linalg.norm(self.p_base_laser[:2]) > 1e-6:
            raise ValueError('laser_rotation must spin about base z through the optical centre')
        gi = pb.getLinkState(r, self.link['imu_link'], computeForwardKinematics=1,
                             physicsClientId=c)
        if np.linalg.norm(np.array(gi[5]) - [0, 0, 0, 1]) > 1e-6:
            raise ValueError('imu_link must be aligned with base_link')
        self.wheel_radius = robot_cfg['wheel_radius']
        self.treads = drive.FirstOrderTreads(robot_cfg['tread_time_constant'], 1.0 / ph['rate'])
        self.spin_rate = math.pi / sim_cfg['laser']['half_turn_period']
        self.susp_force = [0.0] * 4
        self._susp_qd_prev = [0.0] * 4
        self._motors = None  # the wheel and spin motor targets last sent to Bullet
        self._pose = None  # base_pose() of the current step
        self._parked = False
        # per wheel: slip integrated over time [m], the stiction of _tyre_forces()
        self._slip_integral = [(0.0, 0.0, 0.0)] * 4

    def base_pose(self):
        """Position (3,), rotation matrix and quaternion of the base_link frame in the world."""
        if self._pose is None:  # kept until the next physics step or teleport
            p, q = pb.getBasePositionAndOrientation(self.uid, physicsClientId=self.cid)
            r = quat_to_matrix(q)
            self._pose = (np.array(p) - r @ self.base_inertial, r, q)
        return self._pose

    def velocity(self):
        """Linear velocity of the centre of mass and angular velocity, in the world."""
        return pb.getBaseVelocity(self.uid, physicsClientId=self.cid)

    def place(self, x, y, z, yaw):
        """base_link at (x, y, z) with heading yaw, at rest, joints and treads at zero."""
        c, r = self.cid, self.uid
        q = pb.getQuaternionFromEuler((0, 0, yaw))
        rm = quat_to_matrix(q)
        pb.resetBasePositionAndOrientation(
            r, (np.array([x, y, z]) + rm @ self.base_inertial).tolist(), q, physicsClientId=c)
        pb.resetBaseVelocity(r, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        self._pose = None
        for j in self.wheel_j + self.susp_j:
            pb.resetJointState(r, j, 0.0, 0.0, physicsClientId=c)
        self.treads.reset()
        self._motors = None
        self._slip_integral = [(0.0, 0.0, 0.0)] * 4

    def stop_spin(self):
        pb.resetJointState(self.uid, self.spin_j, 0.0, 0.0, physicsClientId=self.cid)

    def spin_angle(self):
        return pb.getJointState(self.uid, self.spin_j, physicsClientId=self.cid)[0]

    def joint_states(self):
        """Names, positions, velocities and efforts of the scanner, wheels and suspension."""
        names = (['laser_rotation'] + [w + '_wheel' for w in WHEELS] +
                 [w + '_suspension' for w in WHEELS])
        js = pb.getJointStates(self.uid, [self.spin_j] + self.wheel_j + self.susp_j,
                               physicsClientId=self.cid)
        pos = [s[0] for s in js]
        vel = [s[1] for s in js]
        eff = [0.0] + [s[3] for s in js[1:5]] + list(self.susp_force)
        return names, pos, vel, eff

    def actuate(self, sl, sr, spin=True):
        """The forces of the next physics step: treads towards setpoints sl, sr [m/s], the
        scanner spinning (or not), suspension and tyre forces."""
        c, r = self.cid, self.uid
        ph = self.physics
        vl, vr = self.treads.step(sl, sr)
        wl, wr = vl / self.wheel_radius, vr / self.wheel_radius
        if (wl, wr, spin) != self._motors:  # Bullet keeps motor targets from step to step
            self._motors = (wl, wr, spin)
            pb.setJointMotorControlArray(r, self.left_j + self.right_j, pb.VELOCITY_CONTROL,
                                         targetVelocities=[wl, wl, wr, wr],
                                         forces=[ph['wheel_max_torque']] * 4, physicsClientId=c)
            pb.setJointMotorControl2(r, self.spin_j, pb.VELOCITY_CONTROL,
                                     targetVelocity=self.spin_rate if spin else 0.0, force=50.0,
                                     physicsClientId=c)
        k, d, pre = ph['suspension_stiffness'], ph['suspension_damping'], self.preload
        js = pb.getJointStates(r, self.susp_j, physicsClientId=c)
        qd = [st[1] for st in js]
        # explicit damping on the raw joint speed chatters at the step rate against the
        # wheel contact; the mean of the last two speeds has no gain at that frequency
        self.susp_force = [-(pre + k * st[0]) - d * (0.5 * (v + v_prev))
                           for st, v, v_prev in zip(js, qd, self._susp_qd_prev)]
        self._susp_qd_prev = qd
        pb.setJointMotorControlArray(r, self.susp_j, pb.TORQUE_CONTROL, forces=self.susp_force,
                                     physicsClientId=c)
        parked = sl == 0.0 and sr == 0.0 and abs(vl) < 1e-3 and abs(vr) < 1e-3
        if parked != self._parked:
            # stopped treads hold the robot with Bullet's static friction: the regularised
            # law alone would let a parked robot creep down a slope
            self._parked = parked
            for j in self.wheel_j:
                pb.changeDynamics(r, j, lateralFriction=ph['friction'] if parked else 0.0,
                                  physicsClientId=c)
        if parked:
            self._slip_integral = [(0.0, 0.0, 0.0)] * 4
        else:
            self._tyre_forces()
        self._pose = None  # the caller steps the simulation next

    def _tyre_forces(self):
        """Isotropic, regularised Coulomb friction of the wheels on the terrain, with stiction.

        Bullet's multibody friction clamps two directions separately (a pyramid), which makes
        skid steering turn erratically; an isotropic law F = -mu N u / sqrt(|u|^2 + eps^2)
        gives the ICR of a square skid-steer base at (a^2 + b^2) / b. With u the slip velocity
        s alone, a slow slip is viscous: any tread motion let the robot creep down a slope at
        ~eps sin(slope) (1.7 cm/s on 4 deg), turning in place or driving across it. So u = s
        + z / tau, z the slip integrated over the last steps (a tyre's bristle deflection),
        |z| at most stiction_cap eps tau: standing slip dies out, a sliding tyre keeps mu N
        along its slip. The normal forces are those of the previous step.
        """
        c, r = self.cid, self.uid
        cps = [cp for cp in pb.getContactPoints(bodyA=r, physicsClientId=c)
               if cp[2] in self.terrain_uids]
        ph = self.physics
        mu = ph['friction']
        eps2 = ph['slip_regularisation'] ** 2
        tau = ph['stiction_time']
        z_max = ph['stiction_cap'] * ph['slip_regularisation'] * tau
        dt = 1.0 / ph['rate']
        states = pb.getLinkStates(r, self.wheel_j, computeLinkVelocity=1, physicsClientId=c)
        slips = []   # (wheel, contact, slip velocity); scalar arithmetic: numpy is slower
        strongest = {}   # wheel -> (normal force, slip, normal) of its strongest contact
        for cp in cps:
            k = self.wheel_index.get(cp[3])
            if k is None or cp[9] <= 0.0:
                continue
            st = states[k]
            px, py, pz = cp[5]
            nx, ny, nz = cp[7]
            cx, cy, cz = st[0]
            vx, vy, vz = st[6]
            wx, wy, wz = st[7]
            rx, ry, rz = px - cx, py - cy, pz - cz
            vx += wy * rz - wz * ry
            vy += wz * rx - wx * rz
            vz += wx * ry - wy * rx
            vn = vx * nx + vy * ny + vz * nz
            s = (vx - vn * nx, vy - vn * ny, vz - vn * nz)
            slips.append((k, cp, s))
            if cp[9] > strongest.get(k, (0.0,))[0]:
                strongest[k] = (cp[9], s, (nx, ny, nz))
        for k in range(4):   # a wheel off the ground forgets its stiction
            if k not in strongest:
                self._slip_integral[k] = (0.0, 0.0, 0.0)
                continue
            _, (sx, sy, sz), (nx, ny, nz) = strongest[k]
            zx, zy, zz = self._slip_integral[k]
            zx, zy, zz = zx + sx * dt, zy + sy * dt, zz + sz * dt
            zn = zx * nx + zy * ny + zz * nz   # in the contact plane
            zx, zy, zz = zx - zn * nx, zy - zn * ny, zz - zn * nz
            norm = math.sqrt(zx * zx + zy * zy + zz * zz)
            if norm > z_max:
                zx, zy, zz = zx * z_max / norm, zy * z_max / norm, zz * z_max / norm
            self._slip_integral[k] = (zx, zy, zz)
        for k, cp, (sx, sy, sz) in slips:
            zx, zy, zz = self._slip_integral[k]
            ux, uy, uz = sx + zx / tau, sy + zy / tau, sz + zz / tau
            g = -mu * cp[9] / math.sqrt(ux * ux + uy * uy + uz * uz + eps2)
            pb.applyExternalForce(r, cp[3], (g * ux, g * uy, g * uz), cp[5], pb.WORLD_FRAME,
                                  physicsClientId=c)
