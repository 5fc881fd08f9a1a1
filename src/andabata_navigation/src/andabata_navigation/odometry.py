"""Dead reckoning of Andabata from the tread encoders (eqs. 1-2) and the IMU attitude.

Speed comes from the encoders, attitude from the IMU: roll and pitch from the inclinometers,
yaw from the compass (counter-clockwise from east, so odom is x east, y north), fused with the
gyro rates by a complementary filter (AttitudeFilter): each inclinometer and compass reading is
noisy on its own (0.5 and 1 deg), and the scan assembler levels every 2D scan with the attitude
of its 25 ms, so unfiltered noise tilts neighbouring scan lines against each other. The body
velocity (v, 0, 0) is rotated by the attitude, which makes the dead reckoning 3D: driving up a
slope raises z. The yaw comes from imu/data's orientation or from a magnetometer (imu/mag,
tilt-compensated with the IMU's roll and pitch: Compass); either heading is magnetic and is
turned to true north by the magnetic declination.
"""
import math
from collections import deque, namedtuple
from dataclasses import dataclass

from scipy.spatial.transform import Rotation


def body_twist(v_left, v_right, y_icr):
    """v = (v_l + v_r) / 2, omega = (v_r - v_l) / (2 y_icr)  (eqs. 1-2)."""
    if not y_icr > 0.0:
        raise ValueError('y_icr must be > 0, got %r' % (y_icr,))
    return 0.5 * (v_left + v_right), (v_right - v_left) / (2.0 * y_icr)


def treads_from_joints(names, velocities, left_joints, right_joints, wheel_radius):
    """Mean tread speeds [m/s] from wheel joint velocities [rad/s] of a JointState.

    Raises ValueError naming the missing joint or a non-finite velocity."""
    if len(velocities) != len(names):
        raise ValueError('joint_states has %d names but %d velocities'
                         % (len(names), len(velocities)))
    index = {n: i for i, n in enumerate(names)}
    speeds = []
    for side in (left_joints, right_joints):
        total = 0.0
        for joint in side:
            if joint not in index:
                raise ValueError('wheel joint %r not in joint_states (has %s)'
                                 % (joint, ', '.join(names)))
            w = velocities[index[joint]]
            if not math.isfinite(w):
                raise ValueError('wheel joint %r velocity is %r' % (joint, w))
            total += w
        speeds.append(wheel_radius * total / len(side))
    return speeds[0], speeds[1]


def check_unit_quaternion(x, y, z, w):
    """Raises ValueError unless (x, y, z, w) is a finite unit quaternion: a sensor's orientation
    that is not one would give a wrong attitude (atan2 does not mind the norm)."""
    norm2 = x * x + y * y + z * z + w * w
    if not (math.isfinite(norm2) and abs(norm2 - 1.0) <= 0.01):
        raise ValueError('orientation is not a unit quaternion (|q|^2 = %r)' % norm2)


# The stack's one pair of quaternion <-> Euler conversions, on SciPy's Rotation: REP 103's
# roll, pitch, yaw are intrinsic z-y'-x'' angles ('ZYX', yaw first).
def euler_from_quaternion(x, y, z, w):
    """(roll, pitch, yaw) [rad] of a quaternion (normalised first; the zero one is an error)."""
    yaw, pitch, roll = Rotation.from_quat((x, y, z, w)).as_euler('ZYX')
    return float(roll), float(pitch), float(yaw)


def quaternion_from_euler(roll, pitch, yaw):
    """Unit quaternion (x, y, z, w) of ZYX Euler angles [rad]."""
    return tuple(float(c) for c in Rotation.from_euler('ZYX', (yaw, pitch, roll)).as_quat())


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def euler_rates(roll, pitch, wx, wy, wz):
    """ZYX Euler angle rates (roll, pitch, yaw) [rad/s] of the body rates (wx, wy, wz) [rad/s]."""
    sr, cr = math.sin(roll), math.cos(roll)
    cp = math.cos(pitch)
    if abs(cp) < 1e-6:
        raise ValueError('pitch %.3f rad: Euler rates undefined' % pitch)
    tp = math.sin(pitch) / cp
    return (wx + (sr * wy + cr * wz) * tp, cr * wy - sr * wz, (sr * wy + cr * wz) / cp)


# Readings ignored by the attitude filter's gate: since when [s], how far off the gyro's
# prediction the newest was [rad].
Outlier = namedtuple('Outlier', 'since off')


class AttitudeFilter:
    """Complementary filter: the gyro rates carry the attitude from one IMU update to the next,
    the inclinometers (roll, pitch) and the compass (yaw) pull it back with time constants
    tau_roll_pitch and tau_yaw [s]. White reading noise sigma is cut to about
    sigma * sqrt(dt / (2 tau)) while the gyro noise adds sigma_g * sqrt(dt tau / 2); the two
    balance at tau = sigma / sigma_g. tau = 0 passes the readings through (no gyro needed).
    A gap longer than max_step [s] or no gyro rates restart from the reading. A reading more
    than gate [rad] away from the gyro's prediction (far beyond the readings' noise: a jump the
    rates do not explain) is ignored, the gyro alone carrying the attitude, until such readings
    have lasted gate_hold [s]: a compass that flips near a steel fence for a few seconds does
    not turn the robot, one re-initialised (a lasting jump) is followed after gate_hold."""

    def __init__(self, tau_roll_pitch, tau_yaw, max_step=0.5, gate=math.inf, gate_hold=0.0):
        for name, tau in (('tau_roll_pitch', tau_roll_pitch), ('tau_yaw', tau_yaw),
                          ('gate_hold', gate_hold)):
            if not (math.isfinite(tau) and tau >= 0.0):
                raise ValueError('%s must be >= 0 s, got %r' % (name, tau))
        if not gate > 0.0:
            raise ValueError('gate must be > 0 rad, got %r' % (gate,))
        self.gate, self.gate_hold = float(gate), float(gate_hold)
        self.tau_rp, self.tau_yaw = float(tau_roll_pitch), float(tau_yaw)
        self.max_step = float(max_step)
        self.state = None   # (stamp, roll, pitch, yaw, gyro)
        self.outlier = None  # an Outlier while the readings are ignored

    def update(self, stamp, roll, pitch, yaw, gyro=None):
        """Reading at stamp [s] (angles [rad], gyro (wx, wy, wz) [rad/s] body or None);
        returns the filtered (roll, pitch, yaw)."""
        if gyro is not None and not all(math.isfinite(w) for w in gyro):
            raise ValueError('gyro rates %r are not finite' % (tuple(gyro),))
        prev, self.state = self.state, None
        outlier, self.outlier = self.outlier, None
        if (prev is None or gyro is None or prev[4] is None
                or not 0.0 <= stamp - prev[0] <= self.max_step):
            self.state = (stamp, roll, pitch, yaw, gyro)
            return roll, pitch, yaw
        dt = stamp - prev[0]
        # Trapezoid of the body rates over the step, rates taken at the previous attitude.
        w = [0.5 * (a + b) for a, b in zip(prev[4], gyro)]
        dr, dp, dy = euler_rates(prev[1], prev[2], *w)
        r, p, y = prev[1] + dr * dt, prev[2] + dp * dt, _wrap(prev[3] + dy * dt)
        off = max(abs(_wrap(roll - r)), abs(pitch - p), abs(_wrap(yaw - y)))
        if off > self.gate:
            since = stamp if outlier is None else outlier[0]
            if stamp - since >= self.gate_hold:
                self.state = (stamp, roll, pitch, yaw, gyro)
                return roll, pitch, yaw
            self.outlier = Outlier(since, off)
            self.state = (stamp, r, p, y, gyro)
            return r, p, y
        a_rp = dt / (self.tau_rp + dt) if dt > 0.0 or self.tau_rp > 0.0 else 1.0
        a_y = dt / (self.tau_yaw + dt) if dt > 0.0 or self.tau_yaw > 0.0 else 1.0
        r += a_rp * _wrap(roll - r)
        p += a_rp * (pitch - p)
        y = _wrap(y + a_y * _wrap(yaw - y))
        self.state = (stamp, r, p, y, gyro)
        return r, p, y

    @property
    def attitude(self):
        """(roll, pitch, yaw) [rad] of the newest update, None before the first."""
        return None if self.state is None else self.state[1:4]


def tilt_compensated_yaw(field, roll, pitch, declination=0.0):
    """Yaw [rad, ccw from east, REP 103] of the body from a magnetometer reading field =
    (bx, by, bz) in the body frame (any unit; REP 145: tesla) and the body's roll and pitch
    [rad] (ZYX): the field is levelled (rotated by roll, then pitch, into the frame that only
    yaw separates from the world), whose horizontal part points to magnetic north; declination
    [rad, magnetic north east of true north positive] turns that to true north.
    Raises ValueError for a non-finite reading or one with no horizontal part."""
    bx, by, bz = field
    if not all(math.isfinite(v) for v in (bx, by, bz, roll, pitch, declination)):
        raise ValueError('compass: field %r, roll %r, pitch %r, declination %r not finite'
                         % (tuple(field), roll, pitch, declination))
    sr, cr = math.sin(roll), math.cos(roll)
    sp, cp = math.sin(pitch), math.cos(pitch)
    hy = cr * by - sr * bz                      # Rx(roll) b ...
    hx = cp * bx + sp * (sr * by + cr * bz)     # ... then Ry(pitch): levelled x, y
    if math.hypot(hx, hy) <= 1e-3 * math.sqrt(bx * bx + by * by + bz * bz):
        raise ValueError('compass: field %r has no horizontal part (vertical or zero)'
                         % (tuple(field),))
    # Facing magnetic north the levelled field lies along +x: yaw = pi/2 - declination.
    return _wrap(math.pi / 2.0 - declination - math.atan2(hy, hx))


YAW_SOURCES = ('imu', 'mag')


class Compass:
    """The heading of the odometry: imu/data's yaw, or the newest magnetometer reading
    tilt-compensated (source 'imu' or 'mag'); both magnetic, turned to true north by the
    declination [rad]. A reading further than timeout [s] from the IMU update is stale."""

    def __init__(self, source, declination, timeout):
        if source not in YAW_SOURCES:
            raise ValueError('yaw_source must be one of %s, got %r' % (YAW_SOURCES, source))
        if not math.isfinite(declination) or abs(declination) > math.pi:
            raise ValueError('magnetic_declination must be in [-pi, pi] rad, got %r'
                             % (declination,))
        if not (math.isfinite(timeout) and timeout > 0.0):
            raise ValueError('mag_timeout must be > 0 s, got %r' % (timeout,))
        self.source = source
        self.declination, self.timeout = float(declination), float(timeout)
        self.reading = None  # (stamp [s], (bx, by, bz))

    def on_field(self, stamp, bx, by, bz):
        if not all(math.isfinite(v) for v in (stamp, bx, by, bz)):
            raise ValueError('field (%r, %r, %r) at %r is not finite' % (bx, by, bz, stamp))
        self.reading = (float(stamp), (float(bx), float(by), float(bz)))

    def yaw(self, stamp, roll, pitch, imu_yaw):
        """True yaw [rad] at stamp [s] for the IMU's attitude (roll, pitch, imu_yaw) [rad];
        ValueError (mag) when the newest field reading is stale or there is none."""
        if self.source == 'imu':
            return _wrap(imu_yaw - self.declination)
        if self.reading is None:
            raise ValueError('no imu/mag reading yet')
        age = stamp - self.reading[0]
        if abs(age) > self.timeout:
            raise ValueError('newest imu/mag is %.2f s from imu/data (more than %.2f s)'
                             % (age, self.timeout))
        return tilt_compensated_yaw(self.reading[1], roll, pitch, self.declination)


@dataclass
class Pose:
    stamp: float = 0.0   # [s]
    x: float = 0.0       # [m] east
    y: float = 0.0       # [m] north
    z: float = 0.0       # [m] up
    roll: float = 0.0    # [rad]
    pitch: float = 0.0   # [rad]
    yaw: float = 0.0     # [rad] ccw from east
    v: float = 0.0       # [m/s] forward speed, eq. (1)
    omega: float = 0.0   # [rad/s] yaw rate, eq. (2)


class DeadReckoning:
    """Integrates the encoder speed along the IMU attitude at each attitude update."""

    def __init__(self, y_icr, max_step=0.5):
        body_twist(0.0, 0.0, y_icr)  # validates y_icr
        self.y_icr = float(y_icr)
        self.max_step = float(max_step)  # [s] a longer gap is not integrated (sensor outage)
        self.pose = None
        self._v = 0.0
        self._omega = 0.0

    def set_treads(self, v_left, v_right):
        self._v, self._omega = body_twist(v_left, v_right, self.y_icr)

    def update(self, stamp, roll, pitch, yaw):
        """New attitude at time stamp [s]; returns the integrated Pose (a copy)."""
        for name, value in (('roll', roll), ('pitch', pitch), ('yaw', yaw), ('stamp', stamp)):
            if not math.isfinite(value):
                raise ValueError('IMU %s is %r' % (name, value))
        if self.pose is None:
            self.pose = Pose(stamp, 0.0, 0.0, 0.0, roll, pitch, yaw, self._v, self._omega)
            return Pose(**vars(self.pose))
        p = self.pose
        dt = stamp - p.stamp
        if dt < 0.0:
            raise ValueError('IMU stamp went back by %.3f s' % -dt)
        if dt <= self.max_step:
            # Midpoint attitude over the step: second-order accurate while turning.
            yaw_m = p.yaw + 0.5 * _wrap(yaw - p.yaw)
            pitch_m = 0.5 * (p.pitch + pitch)
            ds = self._v * dt
            p.x += ds * math.cos(pitch_m) * math.cos(yaw_m)
            p.y += ds * math.cos(pitch_m) * math.sin(yaw_m)
            p.z -= ds * math.sin(pitch_m)   # REP 103: positive pitch points the nose down
        p.stamp, p.roll, p.pitch, p.yaw = stamp, roll, pitch, yaw
        p.v, p.omega = self._v, self._omega
        return Pose(**vars(p))


class WheelImuOdometry:
    """What odometry_node does, without ROS: joint_states and imu/data in, Poses out.

    Each IMU update waits for the encoders of its time: it is integrated once joint_states as
    new have come, or once imu/data encoder_timeout newer has (encoders late or missing).
    Encoders older than encoder_timeout at an update count as standstill (stale is set). A node
    whose joint_states thread stalls thus publishes late instead of losing the robot's motion.
    """

    def __init__(self, y_icr, wheel_radius, left_joints, right_joints, encoder_timeout=0.5,
                 max_step=0.5, tau_roll_pitch=0.0, tau_yaw=0.0, attitude_gate=math.inf,
                 attitude_gate_hold=0.0):
        if not left_joints or not right_joints:
            raise ValueError('left and right wheel joint lists must not be empty')
        if not wheel_radius > 0.0:
            raise ValueError('wheel_radius must be > 0, got %r' % (wheel_radius,))
        self.wheel_radius = float(wheel_radius)
        self.left, self.right = list(left_joints), list(right_joints)
        self.encoder_timeout = float(encoder_timeout)
        self.dr = DeadReckoning(y_icr, max_step)
        self.attitude_filter = AttitudeFilter(tau_roll_pitch, tau_yaw, max_step, attitude_gate,
                                              attitude_gate_hold)
        self.joint_stamp = None
        self.treads = (0.0, 0.0)    # [m/s] left, right at joint_stamp
        self.pending = deque()      # (stamp, roll, pitch, yaw) waiting for their encoders
        self.imu_stamp = None       # [s] newest IMU update taken
        self.stale = True

    def on_joints(self, stamp, names, velocities):
        """The Poses of the IMU updates this message completes ([] when it has none of the
        wheel joints: another publisher's); ValueError when it has some but not all, or bad
        velocities."""
        if not any(n in names for n in self.left + self.right):
            return []
        self.treads = treads_from_joints(names, velocities, self.left, self.right,
                                         self.wheel_radius)
        self.joint_stamp = float(stamp)
        return self._integrate(self.joint_stamp)

    def on_imu(self, stamp, qx, qy, qz, qw, gyro=None, yaw=None):
        """Takes an attitude update (orientation, and the body rates (wx, wy, wz) [rad/s] for
        the attitude filter; yaw [rad], when given, replaces the orientation's: the compass's);
        returns the Poses of the updates now complete."""
        check_unit_quaternion(qx, qy, qz, qw)
        attitude = euler_from_quaternion(qx, qy, qz, qw)
        if yaw is not None:
            attitude = attitude[:2] + (yaw,)
        for name, value in zip(('stamp', 'roll', 'pitch', 'yaw'), (stamp,) + attitude):
            if not math.isfinite(value):
                raise ValueError('IMU %s is %r' % (name, value))
        if self.imu_stamp is not None and stamp < self.imu_stamp:
            raise ValueError('IMU stamp went back by %.3f s' % (self.imu_stamp - stamp))
        attitude = self.attitude_filter.update(float(stamp), *attitude, gyro=gyro)
        self.imu_stamp = float(stamp)
        self.pending.append((self.imu_stamp,) + attitude)
        ready = self.imu_stamp - self.encoder_timeout
        return self._integrate(ready if self.joint_stamp is None else max(ready, self.joint_stamp))

    def _integrate(self, ready):
        """Integrates the pending updates stamped up to ready [s]."""
        poses = []
        while self.pending and self.pending[0][0] <= ready:
            stamp, roll, pitch, yaw = self.pending.popleft()
            self.stale = self.joint_stamp is None or stamp - self.joint_stamp > self.encoder_timeout
            self.dr.set_treads(*((0.0, 0.0) if self.stale else self.treads))
            poses.append(self.dr.update(stamp, roll, pitch, yaw))
        return poses
