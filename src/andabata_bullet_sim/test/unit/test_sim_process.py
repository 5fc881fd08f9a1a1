import numpy as np
import pytest

from andabata_bullet_sim import config, world
from andabata_bullet_sim.sim_process import SimulatorProcess
from andabata_bullet_sim.simulator import Simulator

FLAT = world.parse_world({'extent': [50, 50]}, 'flat.yaml')
ARGS = (FLAT, config.DEFAULT_URDF, config.load_robot_config(), config.load_sim_config())


@pytest.fixture
def remote():
    sim = SimulatorProcess(*ARGS, seed=3, ahead=4)
    yield sim
    sim.close()


def test_the_process_gives_the_readings_of_the_simulator(remote):
    local = Simulator(*ARGS, seed=3)
    try:
        scans = 0
        for _ in range(60):
            a, b = remote.step(), local.step()
            assert remote.k == local.k and sorted(a) == sorted(b)
            assert a['joint_states'] == b['joint_states']
            if 'scan' in a:
                scans += 1
                assert np.array_equal(a['scan'].ranges, b['scan'].ranges)
                assert np.array_equal(a['scan'].labels, b['scan'].labels)
        assert scans == 24 and remote.time == pytest.approx(0.6)
    finally:
        local.close()


def test_commands_apply_within_the_steps_asked_ahead(remote):
    remote.step()
    assert remote.command(0.3, 0.0) is True
    assert remote.command(float('nan'), 0.0) is False  # the core's check, answered in order
    truth = []
    for _ in range(100):
        remote.command(0.3, 0.0)  # a 50 Hz cmd_vel, or the watchdog stops the robot
        truth.append(remote.step().get('ground_truth'))
    assert [g for g in truth if g][-1]['linear'][0] > 0.2
    assert remote.reset_pose(1e9, 0.0, 0.0)[0] is False


def test_until_stops_the_read_ahead_but_not_the_next_step(remote):
    remote.step(until=0.05)
    assert remote.asked == 3  # 0.02 .. 0.04 s asked, 0.05 s would be a fifth step
    for _ in range(4):
        remote.step(until=0.05)
    assert remote.time == pytest.approx(0.05) and remote.asked == 0
    remote.step(until=0.05)  # past the limit: one step at a time
    assert remote.time == pytest.approx(0.06) and remote.asked == 0


def test_a_bad_world_or_a_dead_process_is_an_error():
    with pytest.raises(ValueError, match='nonexistent'):
        SimulatorProcess(FLAT, '/nonexistent/andabata.urdf', *ARGS[2:])
    sim = SimulatorProcess(*ARGS)
    sim.step()
    sim._proc.kill()
    with pytest.raises(RuntimeError, match='simulator process ended'):
        for _ in range(10):
            sim.step()
    with pytest.raises(RuntimeError, match='simulator process ended'):
        sim.command(0.0, 0.0)
    sim.close()
