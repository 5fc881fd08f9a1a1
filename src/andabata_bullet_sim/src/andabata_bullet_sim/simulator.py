"""The pybullet simulator of Andabata in a world (no ROS): physics, drive and sensors.

Simulator.step() advances one fixed physics step and returns the sensor readings that fall
due at that step, as plain Python/numpy data; the ROS node only converts them to messages.
"""
import math

import numpy as np
import pybullet as pb
from andabata_msgs.msg import ObjectClass

from andabata_bullet_sim import drive, gps
from andabata_bullet_sim.robot import Robot
from andabata_bullet_sim.scanner import Scanner
from andabata_bullet_sim.scene import Scene


class Simulator:
    def __init__(self, world, urdf_path, robot_cfg, sim_cfg, seed=0, labels=True, noise=True,
                 start=None):
        """start: (x, y, yaw) overriding the world's start pose."""
        if start is None:
            start = (world.start['x'], world.start['y'], world.start['yaw'])
        self.world = world
        self.cfg = sim_cfg
        self.robot_cfg = robot_cfg
        self.noise = noise
        self.rng = np.random.default_rng(seed)
        # The magnetometer's noise has a stream of its own: every other sensor's noise stays
        # what it was for a seed before imu/mag existed.
        self.mag_rng = np.random.default_rng([seed, 145])
        ph = sim_cfg['physics']
        self.rate = ph['rate']
        self.dt = 1.0 / self.rate
        self.k = 0
        self.cid = pb.connect(pb.DIRECT)
        c = self.cid
        pb.setGravity(0, 0, -ph['gravity'], physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSolverIterations=ph['solver_iterations'],
                                     numSubSteps=0, deterministicOverlappingPairs=1,
                                     physicsClientId=c)
        self.scene = Scene(c, world, sim_cfg)
        self.robot = Robot(c, urdf_path, robot_cfg, sim_cfg, self.scene.terrain_uids)
        self.scanner = Scanner(c, self.scene, self.robot, sim_cfg, self.rng, noise, labels)
        self.scan_period = self.scanner.period
        self._setup_sensors()
        ok, msg = self.reset_pose(start[0], start[1], start[2], settle=True)
        if not ok:
            raise ValueError('start %s' % msg)

    def reset_pose(self, x, y, yaw, settle=False):
        """Put the robot at rest on the terrain at (x, y, yaw). Returns (ok, message).

        settle=True (at start-up) runs the physics until the robot rests on its wheels and
        restarts the clock at 0; otherwise the clock and the scanner keep running.
        """
        hx, hy = self.world.extent[0] / 2, self.world.extent[1] / 2
        if not all(map(math.isfinite, (x, y, yaw))):
            return False, 'pose (%r, %r, %r) is not finite' % (x, y, yaw)
        if not (abs(x) <= hx and abs(y) <= hy):
            return False, 'pose (%g, %g) is outside the world extent %r' % (x, y, self.world.extent)
        a = np.linspace(0, 2 * math.pi, 13)
        g = float(np.max(self.scene.terrain.height_at(
            np.concatenate([[x], x + 0.45 * np.cos(a)]), np.concatenate([[y], y + 0.45 * np.sin(a)]))))
        self.robot.place(x, y, g + 0.02, yaw)
        self.cmd = (0.0, 0.0)
        self.cmd_time = -math.inf
        self._prev_vel = None
        self.scanner.restart()
        if settle:
            for _ in range(int(round(self.cfg['physics']['settle_time'] * self.rate))):
                self._physics_step(spin=False)
            self.robot.stop_spin()
            self.k = 0
            self.scanner.restart()
            self.cmd_time = -math.inf
        return True, 'robot at (%.2f, %.2f), yaw %.2f rad' % (x, y, yaw)

    # --- driving ----------------------------------------------------------------------
    @property
    def time(self):
        return self.k * self.dt

    def command(self, v, w):
        """A cmd_vel. Non-finite input stops the robot and returns False."""
        if not (math.isfinite(v) and math.isfinite(w)):
            self.cmd = (0.0, 0.0)
            self.cmd_time = -math.inf
            return False
        self.cmd = (float(v), float(w))
        self.cmd_time = self.time
        return True

    def tread_setpoints(self):
        if self.time - self.cmd_time > self.cfg['physics']['cmd_timeout']:
            return 0.0, 0.0  # the motor driver's watchdog
        rc = self.robot_cfg
        return drive.tread_setpoints(self.cmd[0], self.cmd[1], rc['y_icr'], rc['v_max'])

    def _physics_step(self, spin=True):
        self.robot.actuate(*self.tread_setpoints(), spin=spin)
        if self.scene.walkers:  # where they are at the end of this step
            self.scene.move_walkers(self.time + self.dt)
        pb.stepSimulation(physicsClientId=self.cid)

    # --- sensors ----------------------------------------------------------------------
    def _setup_sensors(self):
        self.every = {s: int(round(self.rate / self.cfg[s]['rate']))
                      for s in ('joint_states', 'imu', 'gps', 'ground_truth')}
        self.every['collisions'] = int(round(self.rate / self.cfg['ground_truth']['collision_rate']))
        d = self.world.datum
        gc = self.cfg['gps']
        self.gps = gps.GpsModel(d['latitude'], d['longitude'], d['altitude'],
                                    gc['noise_std'] if self.noise else 0.0, gc['resolution'],
                                    gc['altitude_noise_std'] if self.noise else 0.0, self.rng)

    def step(self):
        """Advance one physics step; return {name: reading} of what falls due now."""
        if not self.scanner.recording:
            self.scanner.record(self.time)
        self._physics_step()
        self.k += 1
        self.scanner.record(self.time)
        out = {}
        e = self.every
        scan = self.scanner.scan_if_due(self.time)
        if scan is not None:
            out['scan'] = scan
        if self.k % e['joint_states'] == 0:
            out['joint_states'] = self.robot.joint_states()
        if self.k % e['imu'] == 0:
            out['imu'] = self._imu()
        if self.k % e['gps'] == 0:
            p, _, _ = self.robot.base_pose()
            out['gps'] = self.gps.measure(*p)
        if self.k % e['ground_truth'] == 0:
            out['ground_truth'] = self.ground_truth()
        if self.k % e['collisions'] == 0:
            out['collisions'] = self.collisions()
        return out

    def _imu(self):
        p, rm, q = self.robot.base_pose()
        lin, ang = self.robot.velocity()
        lin = np.array(lin)
        roll, pitch, yaw = pb.getEulerFromQuaternion(q)
        n = self.noise
        ic, mc = self.cfg['imu'], self.cfg['magnetometer']
        # The phone's magnetometer: the Earth's field (ENU) in the body (imu_link = base_link).
        d, h = mc['declination'], mc['field_horizontal']
        field = rm.T @ np.array([h * math.sin(d), h * math.cos(d), mc['field_up']])
        if n:
            field = field + self.mag_rng.normal(0, mc['noise_std'], 3)
        yaw += d  # a phone's orientation is referred to magnetic north as well
        rp = ic['roll_pitch_noise_std'] if n else 0.0
        roll += self.rng.normal(0, rp) if n else 0.0
        pitch += self.rng.normal(0, rp) if n else 0.0
        yaw += self.rng.normal(0, ic['yaw_noise_std']) if n else 0.0
        yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        gyro = rm.T @ np.array(ang)
        if n:
            gyro = gyro + self.rng.normal(0, ic['gyro_noise_std'], 3)
        dt = self.every['imu'] * self.dt
        acc_w = np.zeros(3) if self._prev_vel is None else (lin - self._prev_vel) / dt
        self._prev_vel = lin
        acc = rm.T @ (acc_w + np.array([0, 0, self.cfg['physics']['gravity']]))
        if n:
            acc = acc + self.rng.normal(0, ic['accel_noise_std'], 3)
        return {'orientation': pb.getQuaternionFromEuler((roll, pitch, yaw)),
                'angular_velocity': gyro, 'linear_acceleration': acc, 'magnetic_field': field}

    def ground_truth(self):
        """Base pose (position, quaternion xyzw) and twist in the base frame."""
        p, rm, q = self.robot.base_pose()
        lin, ang = self.robot.velocity()
        ang = np.array(ang)
        wx, wy, wz = ang
        bx, by, bz = rm @ self.robot.base_inertial  # from the centre of mass to base_link
        v_base = np.array(lin) - (wy * bz - wz * by, wz * bx - wx * bz, wx * by - wy * bx)
        return {'position': p, 'orientation': q, 'linear': rm.T @ v_base, 'angular': rm.T @ ang}

    def collisions(self):
        """[(name, ObjectClass, contact point (3,), normal force [N])] for non-ground contacts."""
        out = {}
        for cp in pb.getContactPoints(bodyA=self.robot.uid, physicsClientId=self.cid):
            other = cp[2]
            if other in self.scene.terrain_uids or other == self.robot.uid:
                continue
            cls, name = self.scene.body_info.get(other, (ObjectClass.NONE, 'unknown'))
            prev = out.get(name)
            if prev is None or cp[9] > prev[3]:
                out[name] = (name, cls, np.array(cp[6]), cp[9])
        return list(out.values())

    def close(self):
        if self.cid is not None and pb.isConnected(self.cid):
            pb.disconnect(self.cid)
        self.cid = None
