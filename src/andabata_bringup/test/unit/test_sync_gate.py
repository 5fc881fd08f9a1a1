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
