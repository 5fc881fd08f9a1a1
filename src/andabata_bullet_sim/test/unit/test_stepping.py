"""The node's stepping loop on the real simulator process, without ROS: what it publishes and
when, the pause, and a hold of the synchronous clock gate."""
import pytest

from andabata_bullet_sim import config, world
from andabata_bullet_sim.clock_gate import ClockGate
from andabata_bullet_sim.sim_process import SimulatorProcess
from andabata_bullet_sim.stepping import SteppingLoop
from andabata_bullet_sim.wall_time import Pacer

FLAT = world.parse_world({'extent': [50, 50]}, 'flat.yaml')


@pytest.fixture
def sim():
    s = SimulatorProcess(FLAT, config.DEFAULT_URDF, config.load_robot_config(),
                         config.load_sim_config(), seed=3, ahead=4)
    yield s
    s.close()


def run(loop, steps, warn=pytest.fail):
    """Runs the loop until the simulator has taken `steps` steps; returns the (topic, msg)
    published."""
    published = []
    loop.publish = lambda topic, msg: published.append((topic, msg))
    loop.run(lambda: loop.sim.k >= steps, warn)
    return published


def test_clock_every_other_step_before_that_steps_messages(sim):
    loop = SteppingLoop(sim, Pacer(0.0), None, None, labels=False)
    published = run(loop, 20)
    clocks = [i for i, (topic, _) in enumerate(published) if topic == '/clock']
    stamps = [published[i][1].clock.to_sec() for i in clocks]
    assert stamps == pytest.approx([0.02 * k for k in range(1, 11)])  # clock.rate 50 Hz
    for i, t in zip(clocks, stamps):  # the messages after a /clock are of its time
        assert published[i + 1][1].header.stamp.to_sec() == pytest.approx(t)
    topics = {topic for topic, _ in published}
    assert {'joint_states', 'imu/data', 'scan'} <= topics
    assert 'ground_truth/scan_labels' not in topics


def test_paused_the_clock_stands_and_is_published_once(sim):
    loop = SteppingLoop(sim, Pacer(0.0), None, None, labels=False)
    loop.paused = True
    checks = []
    published = []
    loop.publish = lambda topic, msg: published.append((topic, msg.clock.to_sec()))
    loop.run(lambda: checks.append(1) or len(checks) > 5, pytest.fail)
    assert sim.k == 0 and published == [('/clock', 0.0)]


def test_a_late_node_holds_the_clock_and_a_timeout_is_warned_of(sim):
    gate = ClockGate(run_on=0.1, max_lag=0.1, timeout=0.05, scan_period=sim.scan_period)
    gate.answer('odom', 0.01, now=0.01)  # odometry heard once, then silent
    loop = SteppingLoop(sim, Pacer(0.0), gate, None, labels=False)
    warned = []
    published = run(loop, 30, warned.append)
    assert len(warned) == 1 and warned[0].startswith('no odom after sim time')
    assert gate.lag_holds.timeouts == 1
    # The hold began at 0.11 s, an odd step: its /clock was published for it.
    assert 0.11 in [round(m.clock.to_sec(), 6) for topic, m in published if topic == '/clock']
