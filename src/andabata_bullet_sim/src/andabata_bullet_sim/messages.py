"""The simulator's readings as ROS messages: pure functions of plain values.

No rospy and no master: genpy messages and times build without one, so each converter is
unit-tested on its own. Times are sim time in seconds; covariances come from the noise of
sim.yaml that made the reading.
"""
import genpy
from andabata_msgs.msg import ObjectClass, ScanLabels
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, LaserScan, MagneticField, NavSatFix, NavSatStatus
from visualization_msgs.msg import Marker

# Marker namespace per ObjectClass constant: the constant's name in lower case.
CLASS_NAMES = {getattr(ObjectClass, n): n.lower() for n in dir(ObjectClass)
               if n.isupper() and isinstance(getattr(ObjectClass, n), int)}

# What the simulator node publishes: topic, type, queue size when rospy's queues are asked for
# (~publish_queue < 0, tcp_nodelay.py); scan labels only with ~publish_labels.
TOPICS = [('/clock', Clock, 10), ('scan', LaserScan, 50), ('joint_states', JointState, 50),
          ('imu/data', Imu, 50), ('imu/mag', MagneticField, 50), ('gps/fix', NavSatFix, 10),
          ('ground_truth/odom', Odometry, 50), ('ground_truth/collisions', Marker, 50),
          ('ground_truth/scan_labels', ScanLabels, 50)]


def topics(labels):
    """TOPICS, without ground_truth/scan_labels unless labels."""
    return [t for t in TOPICS if labels or t[0] != 'ground_truth/scan_labels']


def stamp(t):
    return genpy.Time.from_sec(t)


def diagonal(variance):
    """Row-major 3x3 covariance with variance on the diagonal (a number or three)."""
    vx, vy, vz = variance if isinstance(variance, (list, tuple)) else (variance,) * 3
    return [vx, 0, 0, 0, vy, 0, 0, 0, vz]


def to_clock(t):
    return Clock(clock=stamp(t))


def to_laser_scan(t, ranges, laser):
    """ranges: numpy array; laser: sim.yaml `laser` (beams, angles, time_increment, rate)."""
    lo, hi = laser['angle_min'], laser['angle_max']
    msg = LaserScan(ranges=ranges.tolist(), angle_min=lo, angle_max=hi,
                    angle_increment=(hi - lo) / (laser['beams'] - 1),
                    time_increment=laser['time_increment'], scan_time=1.0 / laser['rate'],
                    range_min=laser['range_min'], range_max=laser['range_max'])
    msg.header.stamp = stamp(t)
    msg.header.frame_id = 'laser_link'
    return msg


def to_scan_labels(header, labels, classes):
    """labels, classes: uint8 numpy arrays per beam; header: that of the scan they label."""
    msg = ScanLabels(labels=labels.tobytes(), object_classes=classes.tobytes())
    msg.header = header
    return msg


def to_joint_states(t, names, position, velocity, effort):
    msg = JointState(name=names, position=position, velocity=velocity, effort=effort)
    msg.header.stamp = stamp(t)
    return msg


def to_imu(t, orientation, angular_velocity, linear_acceleration, imu):
    """orientation (x, y, z, w); imu: sim.yaml `imu` (noise standard deviations)."""
    msg = Imu()
    msg.header.stamp = stamp(t)
    msg.header.frame_id = 'imu_link'
    o = msg.orientation
    o.x, o.y, o.z, o.w = orientation
    msg.orientation_covariance = diagonal([imu['roll_pitch_noise_std'] ** 2] * 2 +
                                          [imu['yaw_noise_std'] ** 2])
    a = msg.angular_velocity
    a.x, a.y, a.z = angular_velocity
    msg.angular_velocity_covariance = diagonal(imu['gyro_noise_std'] ** 2)
    la = msg.linear_acceleration
    la.x, la.y, la.z = linear_acceleration
    msg.linear_acceleration_covariance = diagonal(imu['accel_noise_std'] ** 2)
    return msg


def to_mag(header, field, noise_std):
    """field [T] in imu_link; header: that of the IMU message read with it."""
    msg = MagneticField()
    msg.header = header
    f = msg.magnetic_field
    f.x, f.y, f.z = field
    msg.magnetic_field_covariance = diagonal(noise_std ** 2)
    return msg


def to_navsat_fix(t, latitude, longitude, altitude, variance, altitude_noise_std):
    """variance [m^2]: horizontal, per axis; the altitude's adds altitude_noise_std^2."""
    msg = NavSatFix(latitude=latitude, longitude=longitude, altitude=altitude)
    msg.header.stamp = stamp(t)
    msg.header.frame_id = 'gps_link'
    msg.status.status = NavSatStatus.STATUS_FIX
    msg.status.service = NavSatStatus.SERVICE_GPS
    msg.position_covariance = diagonal([variance, variance, altitude_noise_std ** 2 + variance])
    msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    return msg


def to_ground_truth_odom(t, position, orientation, linear, angular):
    """Pose in `world`, twist in base_link."""
    msg = Odometry()
    msg.header.stamp = stamp(t)
    msg.header.frame_id = 'world'
    msg.child_frame_id = 'base_link'
    p = msg.pose.pose.position
    p.x, p.y, p.z = position
    q = msg.pose.pose.orientation
    q.x, q.y, q.z, q.w = orientation
    tw = msg.twist.twist
    tw.linear.x, tw.linear.y, tw.linear.z = linear
    tw.angular.x, tw.angular.y, tw.angular.z = angular
    return msg


def to_collision_marker(t, name, object_class, point, force):
    """A red sphere at the contact point in `world`, growing with the normal force [N]."""
    m = Marker(ns=CLASS_NAMES.get(object_class, 'unknown'), text=name, type=Marker.SPHERE,
               action=Marker.ADD)
    m.header.stamp = stamp(t)
    m.header.frame_id = 'world'
    m.id = object_class
    m.pose.position.x, m.pose.position.y, m.pose.position.z = point
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = m.scale.z = 0.1 + 0.001 * force
    m.color.r, m.color.a = 1.0, 1.0
    m.lifetime = genpy.Duration.from_sec(0.5)
    return m


def to_messages(t, readings, cfg, labels=False):
    """[(topic, message)] of one step's readings (Simulator.step()) at sim time t, in the order
    they are published; cfg: sim.yaml; labels: with ground_truth/scan_labels."""
    out = []
    if 'joint_states' in readings:
        out.append(('joint_states', to_joint_states(t, *readings['joint_states'])))
    if 'imu' in readings:
        d = readings['imu']
        imu = to_imu(t, d['orientation'], d['angular_velocity'], d['linear_acceleration'],
                     cfg['imu'])
        out.append(('imu/data', imu))
        out.append(('imu/mag', to_mag(imu.header, d['magnetic_field'],
                                      cfg['magnetometer']['noise_std'])))
    if 'gps' in readings:
        out.append(('gps/fix', to_navsat_fix(t, *readings['gps'],
                                             cfg['gps']['altitude_noise_std'])))
    if 'ground_truth' in readings:
        g = readings['ground_truth']
        out.append(('ground_truth/odom', to_ground_truth_odom(
            t, g['position'], g['orientation'], g['linear'], g['angular'])))
    for collision in readings.get('collisions', ()):
        out.append(('ground_truth/collisions', to_collision_marker(t, *collision)))
    if 'scan' in readings:
        s = readings['scan']
        scan = to_laser_scan(s.stamp, s.ranges, cfg['laser'])
        out.append(('scan', scan))
        if labels:
            out.append(('ground_truth/scan_labels', to_scan_labels(scan.header, s.labels,
                                                                   s.classes)))
    return out
