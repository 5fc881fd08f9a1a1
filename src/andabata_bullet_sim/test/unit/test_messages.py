"""The message builders from plain values: fields, frames, covariances, and a wire round trip."""
import io
import math

import numpy as np
import pytest
from andabata_msgs.msg import ObjectClass

from andabata_bullet_sim import config, messages

CFG = config.load_sim_config()


def round_trip(msg):
    """Serialised and read back: fails on a field of the wrong type or size."""
    buf = io.BytesIO()
    msg.serialize(buf)
    out = type(msg)()
    out.deserialize(buf.getvalue())
    return out


def test_stamp_splits_seconds():
    s = messages.stamp(12.25)
    assert (s.secs, s.nsecs) == (12, 250000000)
    assert messages.to_clock(3.02).clock.to_sec() == pytest.approx(3.02)


def test_laser_scan_geometry_from_the_config():
    lc = CFG['laser']
    ranges = np.full(lc['beams'], np.inf)
    ranges[7] = 2.5
    msg = round_trip(messages.to_laser_scan(1.5, ranges, lc))
    assert msg.header.frame_id == 'laser_link'
    assert msg.header.stamp.to_sec() == pytest.approx(1.5)
    assert len(msg.ranges) == lc['beams'] and msg.ranges[7] == pytest.approx(2.5)
    assert math.isinf(msg.ranges[0])
    assert msg.angle_min + (lc['beams'] - 1) * msg.angle_increment == pytest.approx(msg.angle_max)
    assert msg.scan_time == pytest.approx(1.0 / lc['rate'])
    assert (msg.range_min, msg.range_max) == pytest.approx((lc['range_min'], lc['range_max']))


def test_scan_labels_share_the_scan_header():
    scan = messages.to_laser_scan(2.0, np.zeros(3), CFG['laser'])
    msg = round_trip(messages.to_scan_labels(scan.header, np.array([1, 2, 0], np.uint8),
                                             np.array([1, ObjectClass.ROCK, 0], np.uint8)))
    assert msg.header.stamp == scan.header.stamp and msg.header.frame_id == 'laser_link'
    assert list(bytearray(msg.object_classes)) == [1, ObjectClass.ROCK, 0]
    assert list(bytearray(msg.labels)) == [1, 2, 0]


def test_joint_states():
    msg = round_trip(messages.to_joint_states(0.01, ['a', 'b'], [1.0, 2.0], [0.5, 0.0],
                                              [0.0, 9.0]))
    assert msg.name == ['a', 'b'] and list(msg.position) == [1.0, 2.0]
    assert list(msg.velocity) == [0.5, 0.0] and list(msg.effort) == [0.0, 9.0]
    assert msg.header.stamp.to_sec() == pytest.approx(0.01)


def test_imu_and_mag_covariances_are_the_configured_noise():
    ic = CFG['imu']
    imu = messages.to_imu(4.0, (0.0, 0.0, 0.6, 0.8), (0.1, 0.2, 0.3), (0.0, 0.0, 9.81), ic)
    msg = round_trip(imu)
    assert msg.header.frame_id == 'imu_link'
    assert (msg.orientation.z, msg.orientation.w) == pytest.approx((0.6, 0.8))
    assert msg.angular_velocity.z == pytest.approx(0.3)
    assert msg.linear_acceleration.z == pytest.approx(9.81)
    rp, yaw = ic['roll_pitch_noise_std'] ** 2, ic['yaw_noise_std'] ** 2
    assert list(msg.orientation_covariance) == pytest.approx([rp, 0, 0, 0, rp, 0, 0, 0, yaw])
    assert np.diag(np.reshape(msg.angular_velocity_covariance, (3, 3))) == \
        pytest.approx([ic['gyro_noise_std'] ** 2] * 3)
    assert np.diag(np.reshape(msg.linear_acceleration_covariance, (3, 3))) == \
        pytest.approx([ic['accel_noise_std'] ** 2] * 3)
    mag = round_trip(messages.to_mag(imu.header, (2.8e-5, 0.0, -3.0e-5), 5e-7))
    assert mag.header.stamp == imu.header.stamp and mag.header.frame_id == 'imu_link'
    assert mag.magnetic_field.x == pytest.approx(2.8e-5)
    assert list(mag.magnetic_field_covariance) == pytest.approx([2.5e-13, 0, 0, 0, 2.5e-13, 0,
                                                                 0, 0, 2.5e-13])


def test_navsat_fix_altitude_variance_adds_its_own_noise():
    msg = round_trip(messages.to_navsat_fix(1.0, 36.7, -4.4, 12.0, 0.25, 1.0))
    assert (msg.latitude, msg.longitude, msg.altitude) == (36.7, -4.4, 12.0)
    assert msg.header.frame_id == 'gps_link'
    assert msg.status.status == msg.status.STATUS_FIX
    assert msg.status.service == msg.status.SERVICE_GPS
    assert list(msg.position_covariance) == [0.25, 0, 0, 0, 0.25, 0, 0, 0, 1.25]
    assert msg.position_covariance_type == msg.COVARIANCE_TYPE_DIAGONAL_KNOWN


def test_ground_truth_odom_frames():
    msg = round_trip(messages.to_ground_truth_odom(2.0, (1, 2, 3), (0, 0, 0, 1), (0.3, 0, 0),
                                                   (0, 0, 0.1)))
    assert (msg.header.frame_id, msg.child_frame_id) == ('world', 'base_link')
    p = msg.pose.pose.position
    assert (p.x, p.y, p.z) == (1, 2, 3)
    assert msg.twist.twist.linear.x == pytest.approx(0.3)
    assert msg.twist.twist.angular.z == pytest.approx(0.1)


def test_collision_marker_named_after_the_object_class():
    msg = round_trip(messages.to_collision_marker(5.0, 'rock_3', ObjectClass.ROCK,
                                                  (1.0, 2.0, 0.3), 100.0))
    assert (msg.ns, msg.text, msg.id) == ('rock', 'rock_3', ObjectClass.ROCK)
    assert msg.header.frame_id == 'world' and msg.type == msg.SPHERE
    assert msg.scale.x == pytest.approx(0.2)
    assert msg.lifetime.to_sec() == pytest.approx(0.5)
    assert messages.CLASS_NAMES[ObjectClass.WALKER] == 'walker'
    assert messages.to_collision_marker(0.0, 'x', 250, (0, 0, 0), 0.0).ns == 'unknown'


def test_one_step_of_readings_becomes_the_messages_of_each_topic(flat_sim):
    sim = flat_sim(seed=1)
    topics = []
    for _ in range(int(sim.rate)):  # one second: every sensor falls due
        out = sim.step()
        msgs = messages.to_messages(sim.time, out, CFG, labels=True)
        topics.extend(t for t, _ in msgs)
        for topic, msg in msgs:
            round_trip(msg)
            if topic == 'ground_truth/scan_labels':
                assert msg.header == dict(msgs)['scan'].header
            elif topic != 'scan':
                assert msg.header.stamp.to_sec() == pytest.approx(sim.time)
        assert ('ground_truth/scan_labels' in dict(msgs)) == ('scan' in out)
        assert not any(t == 'ground_truth/scan_labels'
                       for t, _ in messages.to_messages(sim.time, out, CFG))
    assert set(topics) == {'joint_states', 'imu/data', 'imu/mag', 'gps/fix', 'ground_truth/odom',
                           'scan', 'ground_truth/scan_labels'}
    assert topics.count('gps/fix') == 1 and topics.count('imu/data') == topics.count('imu/mag')


def test_the_topics_of_the_node_have_scan_labels_only_when_asked():
    names = [t for t, _, _ in messages.topics(labels=True)]
    assert names[0] == '/clock' and 'ground_truth/scan_labels' in names
    assert [t for t, _, _ in messages.topics(labels=False)] == \
        [n for n in names if n != 'ground_truth/scan_labels']
