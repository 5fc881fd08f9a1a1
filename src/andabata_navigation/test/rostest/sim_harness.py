"""Shared by the rostest nodes: a /clock owned by the test and fake robot sensors.

The test drives sim time itself (use_sim_time is true in every .test file), so the nodes under
test see exactly the time the test publishes; assertions are on outcomes, never on timing.
"""
import math
import threading
import time

import rospy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState


def quaternion_yaw(yaw):
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


class SimRobot(threading.Thread):
    """Publishes /clock in steps of `step` sim seconds, `speed` times faster than wall time,
    and at 50 Hz sim an imu/data (heading `yaw`, no rates) and joint_states (wheel speeds
    `wheel`)."""

    def __init__(self, step=0.01, speed=2.0):
        super().__init__(daemon=True)
        self.step, self.speed = step, speed
        self.t = 1.0
        self.yaw = 0.0
        self.wheel = 0.0          # [rad/s] all wheels
        self.imu_on = True
        self.imu_frame = 'imu_link'
        self.imu_delay = 0.0      # [s] imu/data stamped this much before the clock
        self.imu_stamps = []      # stamps of every imu/data published
        self.joints = None        # (left names, right names) once known
        self.hooks = []           # callables(t) run every tick
        self.lock = threading.Lock()
        self.clock = rospy.Publisher('/clock', Clock, queue_size=10)
        self.imu = rospy.Publisher('imu/data', Imu, queue_size=10)
        self.js = rospy.Publisher('joint_states', JointState, queue_size=10)
        self.running = True

    def run(self):
        k = 0
        while self.running and not rospy.is_shutdown():
            with self.lock:
                self.t += self.step
                now = rospy.Time.from_sec(round(self.t, 6))
                try:
                    self.clock.publish(Clock(clock=now))
                    if k % 2 == 0:
                        self.publish_sensors(now)
                    for hook in list(self.hooks):
                        hook(now)
                except rospy.ROSException:   # topics closed: the test node is shutting down
                    return
            k += 1
            time.sleep(self.step / self.speed)

    def publish_sensors(self, now):
        if self.imu_on:
            m = Imu()
            m.header.stamp = now - rospy.Duration(self.imu_delay)
            m.header.frame_id = self.imu_frame
            (m.orientation.x, m.orientation.y, m.orientation.z,
             m.orientation.w) = quaternion_yaw(self.yaw)
            # no rate estimate (sensor_msgs/Imu): the heading is set, it jumps
            m.angular_velocity_covariance[0] = -1.0
            self.imu.publish(m)
            self.imu_stamps.append(m.header.stamp)
        if self.joints:
            names = list(self.joints[0]) + list(self.joints[1])
            self.js.publish(JointState(header=rospy.Header(stamp=now), name=names,
                                       position=[0.0] * len(names),
                                       velocity=[self.wheel] * len(names)))

    def now(self):
        with self.lock:
            return self.t


def wait_for(predicate, wall_timeout=30.0):
    """Polls predicate() in wall time (sim time is ours); returns its last value."""
    deadline = time.time() + wall_timeout
    while time.time() < deadline and not rospy.is_shutdown():
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    return predicate()


def wait_sim(robot, seconds, wall_timeout=60.0):
    """Waits until the test's clock advanced by `seconds` of sim time."""
    target = robot.now() + seconds
    return wait_for(lambda: robot.now() >= target, wall_timeout)
