from andabata_bringup.sync_gate import SyncGate


def test_releases_only_when_every_cloud_has_its_map():
    gate = SyncGate(give_up=5.0)
    assert gate.caught_up(0.0)            # nothing assembled yet: run on
    gate.on_cloud(3.325, 1.0)
    assert not gate.caught_up(1.1)
    gate.on_map(3.3250000001)
    assert gate.caught_up(1.2)
    gate.on_cloud(6.625, 2.0)
    gate.on_cloud(9.925, 2.5)
    gate.on_map(6.625)
    assert not gate.caught_up(2.6)
    gate.on_map(9.925)
    assert gate.caught_up(2.7)


def test_map_before_cloud_and_lost_clouds():
    gate = SyncGate(give_up=5.0)
    gate.on_map(3.3)                      # map arrived first (different subscriber threads)
    gate.on_cloud(3.3, 1.0)
    assert gate.caught_up(1.0)
    gate.on_cloud(6.6, 2.0)               # this one never gets a map
    assert not gate.caught_up(6.9)
    assert gate.caught_up(7.1) and gate.given_up == 1


def spin(gate, t0, t1, period=3.3, step=0.01):
    """joint_states of a scanner turning pi every `period` s, with the clock."""
    import math
    t = t0
    while t < t1 - 1e-9:
        gate.on_clock(t)
        gate.on_joint(t, math.pi * t / period)
        t = round(t + step, 6)


def test_pause_gate_holds_each_scan_until_its_map():
    from andabata_bringup.sync_gate import PauseGate
    gate = PauseGate(delay=0.1, give_up=5.0)
    spin(gate, 0.0, 7.0)
    assert not gate.should_pause(0.0)          # not armed before the first classified cloud
    gate.on_classified(3.3)                           # scan [3.3, 6.6] classified
    assert not gate.should_pause(1.0)
    spin(gate, 7.0, 10.0)                      # scan [6.6, 9.9] ends at 9.9
    assert not gate.should_pause(2.0)          # clock 9.99 < 9.9 + 0.1
    spin(gate, 10.0, 10.1)
    assert gate.should_pause(3.0)              # past 9.9 + 0.1 without its classified cloud
    gate.on_classified(6.6)
    assert not gate.should_pause(3.5)


def test_pause_gate_gives_up_on_a_lost_scan():
    from andabata_bringup.sync_gate import PauseGate
    gate = PauseGate(delay=0.1, give_up=5.0)
    spin(gate, 0.0, 7.0)
    gate.on_classified(3.3)
    spin(gate, 7.0, 10.1)
    assert gate.should_pause(100.0)
    assert gate.should_pause(104.0)
    assert not gate.should_pause(105.5) and gate.given_up == 1
    spin(gate, 10.1, 13.3)                     # next scan [9.9, 13.2] is classified in time
    gate.on_classified(9.9)
    assert not gate.should_pause(106.0)
