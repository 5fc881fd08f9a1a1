"""The pybullet core on flat ground: lidar geometry, drive accuracy, watchdog, labels, hazards."""
import math

import numpy as np
import pybullet as pb
import pytest
from andabata_msgs.msg import ObjectClass, PointLabel

from andabata_bullet_sim import config, raycaster, world
from andabata_bullet_sim.simulator import Simulator

H = 0.73


def next_scan(sim):
    while True:
        out = sim.step()
        if 'scan' in out:
            return out['scan']


def test_sim_config_is_checked_where_it_is_loaded():
    assert config.load_sim_config()['clock']['rate'] == 50
    with pytest.raises(ValueError, match=r'clock\.rate = 30 Hz must divide physics\.rate'):
        config.load_sim_config(overrides={'clock': {'rate': 30}})
    with pytest.raises(ValueError, match=r'imu\.rate'):
        config.load_sim_config(overrides={'imu': {'rate': 0}})
    with pytest.raises(ValueError, match=r'process\.steps_ahead = 10 .* below sync\.run_on'):
        config.load_sim_config(overrides={'process': {'steps_ahead': 10}})
    with pytest.raises(ValueError, match=r'sync\.max_lag = 0\.03 s must be at least two IMU'):
        config.load_sim_config(overrides={'sync': {'max_lag': 0.03}})


def test_vertical_scan_hits_flat_ground_at_h_over_tan_depression(flat_sim):
    sim = flat_sim(noise=False)
    for _ in range(200):
        sim.step()
    scan = next_scan(sim)
    dep = np.abs(sim.scanner.angles) - math.pi / 2  # beams below the horizon
    ret = np.isfinite(scan.ranges)
    assert not ret[np.abs(sim.scanner.angles) < math.pi / 2].any()  # nothing above the horizon
    expect_hit = dep > math.atan(H / 15.0) + 0.005
    assert ret[expect_hit].all()
    horiz = scan.ranges[expect_hit] * np.cos(dep[expect_hit])
    assert np.max(np.abs(horiz - H / np.tan(dep[expect_hit]))) < 0.03
    assert (scan.labels[expect_hit] == PointLabel.TRAVERSABLE).all()
    assert (scan.classes[expect_hit] == ObjectClass.GROUND).all()
    assert (scan.labels[~ret] == PointLabel.NONE).all()


def test_range_noise_is_a_few_centimetres(flat_sim):
    sim = flat_sim(noise=True)
    scan = next_scan(sim)
    dep = np.abs(sim.scanner.angles) - math.pi / 2
    m = (dep > 0.3) & np.isfinite(scan.ranges)
    err = scan.ranges[m] - H / np.sin(dep[m])
    assert 0.005 < np.std(err) < 0.03


@pytest.mark.parametrize('v, w', [(0.3, 0.0), (0.3, 0.3), (0.0, 0.5), (0.2, -0.6), (0.6, 0.8)])
def test_achieved_velocity_matches_equations_1_2(flat_sim, v, w):
    sim = flat_sim(noise=False)
    from andabata_bullet_sim import drive
    vs, ws = [], []
    for k in range(sim.rate * 5):
        sim.command(v, w)
        sim.step()
        if k > sim.rate * 2:
            g = sim.ground_truth()
            vs.append(g['linear'][0])
            ws.append(g['angular'][2])
    vl, vr = sim.tread_setpoints()
    ve, we = drive.body_velocity(vl, vr, 0.45)
    assert np.mean(vs) == pytest.approx(ve, abs=0.1 * abs(ve) + 0.01)
    assert np.mean(ws) == pytest.approx(we, abs=0.1 * abs(we) + 0.01)


def test_watchdog_and_bad_commands_stop_the_robot(flat_sim):
    sim = flat_sim(noise=False)
    for _ in range(sim.rate):
        sim.command(0.3, 0.0)
        sim.step()
    assert sim.ground_truth()['linear'][0] > 0.25
    for _ in range(sim.rate):  # no cmd_vel for 1 s
        sim.step()
    assert abs(sim.ground_truth()['linear'][0]) < 0.02
    for _ in range(sim.rate):
        sim.command(0.3, 0.0)
        sim.step()
    assert sim.command(float('nan'), 0.0) is False
    for _ in range(sim.rate // 2):
        sim.step()
    assert abs(sim.ground_truth()['linear'][0]) < 0.02


def test_robot_rests_with_laser_at_0_73_m(flat_sim):
    sim = flat_sim(noise=False)
    p, r, _ = sim.robot.base_pose()
    assert (p + r @ sim.robot.p_base_laser)[2] == pytest.approx(H, abs=0.005)
    assert sim.robot.total_mass == pytest.approx(41.0)


def test_magnetometer_reads_the_earth_field_in_the_body_and_imu_yaw_is_magnetic():
    d = 0.2
    cfg = config.load_sim_config(overrides={'magnetometer': {'declination': d}})
    w = world.parse_world({'extent': [30, 30]}, 'flat.yaml')
    sim = Simulator(w, config.DEFAULT_URDF, config.load_robot_config(), cfg, noise=False,
                    start=(0.0, 0.0, 1.0))
    try:
        out = {}
        while 'imu' not in out:
            out = sim.step()
        mc = cfg['magnetometer']
        _, rm, q = sim.robot.base_pose()
        world_field = np.array([mc['field_horizontal'] * math.sin(d),
                                mc['field_horizontal'] * math.cos(d), mc['field_up']])
        assert np.allclose(out['imu']['magnetic_field'], rm.T @ world_field, atol=1e-9)
        yaw_true = pb.getEulerFromQuaternion(q)[2]
        yaw_imu = pb.getEulerFromQuaternion(out['imu']['orientation'])[2]
        assert yaw_true == pytest.approx(1.0, abs=0.01)
        assert yaw_imu == pytest.approx(yaw_true + d, abs=1e-6)
    finally:
        sim.close()


def make_sim(objects, start=(0.0, 0.0, 0.0), extent=(30, 30), terrain=None):
    data = {'extent': list(extent), 'objects': objects}
    if terrain:
        data['terrain'] = terrain
    w = world.parse_world(data, 'test.yaml')
    return Simulator(w, config.DEFAULT_URDF, config.load_robot_config(), config.load_sim_config(),
                     noise=False, start=start)


def drive_for(sim, seconds, v=0.4, w=0.0):
    for _ in range(int(seconds * sim.rate)):
        sim.command(v, w)
        sim.step()
    return sim.ground_truth()


def test_rock_stops_the_robot_and_is_reported():
    sim = make_sim([{'class': 'rock', 'x': 3.0, 'y': 0.0, 'size': [1.5, 1.5, 1.0]}])
    names = set()
    for _ in range(12 * sim.rate):
        sim.command(0.4, 0.0)
        out = sim.step()
        names |= {c[0] for c in out.get('collisions', ())}
    assert sim.ground_truth()['position'][0] < 2.5
    assert 'rock_0' in names
    sim.close()


def test_robot_falls_into_a_ditch():
    sim = make_sim([{'class': 'ditch', 'x': 3.0, 'y': 0.0, 'length': 1.2, 'width': 4.0,
                     'depth': 0.7, 'yaw': 0.0}])
    g = drive_for(sim, 12)
    assert g['position'][2] < -0.15  # in the ditch (nose down), not across it
    assert g['position'][0] < 4.5
    sim.close()


def test_terrain_goes_on_beyond_the_world_extent():
    sim = make_sim([], start=(2.0, 0.0, 0.0), extent=(10, 10),
                   terrain={'type': 'procedural', 'seed': 3, 'relief': 0.5, 'resolution': 0.2})
    edge = sim.scene.terrain.height_at(5.0, 0.0)
    g = drive_for(sim, 12)  # 4.8 m: 1.8 m past the edge
    assert g['position'][0] > 6.0
    assert abs(g['position'][2] - H / 2 - edge) < 0.5  # on the ground, not falling
    sim.close()


def ramp_sim(tmp_path, heights, start):
    """Terrain heights (101,) [m] along x at 0.2 m, the same across y; start: the world's start
    mapping."""
    np.save(str(tmp_path / 'ramp.npy'), np.tile(heights, (51, 1)))
    p = tmp_path / 'ramp.yaml'
    p.write_text('extent: [20, 10]\nterrain: {type: heightmap, file: ramp.npy, resolution: 0.2}\n'
                 'start: %s\n' % start)
    return Simulator(world.load_world(str(p)), config.DEFAULT_URDF, config.load_robot_config(),
                     config.load_sim_config(), noise=False)


def test_robot_climbs_a_moderate_slope(tmp_path):
    x = np.arange(101) * 0.2
    sim = ramp_sim(tmp_path, np.clip(x - 6.0, 0, None) * math.tan(math.radians(12)),
                   '{x: -7, y: 0, yaw: 0}')
    g = drive_for(sim, 30)  # 12 m at 0.4 m/s, 8 of them up the 12 deg ramp starting at x = -4
    assert g['position'][0] > 3.5
    assert g['position'][2] > 1.4
    for _ in range(2 * sim.rate):  # no cmd_vel: the watchdog stops it...
        sim.step()
    p0 = sim.ground_truth()['position']
    for _ in range(5 * sim.rate):  # ... and it stays parked on the slope
        sim.step()
    assert np.linalg.norm(sim.ground_truth()['position'] - p0) < 0.05
    sim.close()


@pytest.mark.parametrize('v, w', [(0.0, 0.02), (0.0, 0.05), (0.3, 0.0)])
def test_no_creep_down_a_cross_slope_while_the_treads_move(tmp_path, v, w):
    # Facing across an 8 deg slope: a slow turn in place or driving straight on must not slide
    # the robot downhill (viscous tyre friction alone crept ~3.5 cm/s here: 0.35 m in 10 s).
    sim = ramp_sim(tmp_path, np.arange(101) * 0.2 * math.tan(math.radians(8)),
                   '{x: 0, y: -3, yaw: 1.5708}')
    for _ in range(sim.rate):
        sim.step()
    x0 = sim.ground_truth()['position'][0]
    for _ in range(10 * sim.rate):
        sim.command(v, w)
        sim.step()
    g = sim.ground_truth()
    assert abs(g['position'][0] - x0) < 0.06   # downhill is -x
    if v:
        assert g['position'][1] > -0.5   # it drove on: 3 m at 0.3 m/s
    sim.close()


def test_labels_of_objects_and_puddles():
    sim = make_sim([{'class': 'box', 'x': 0.0, 'y': 2.0, 'size': [6, 0.5, 2.0]},
                    {'class': 'puddle', 'x': 0.0, 'y': -2.0, 'radius': 1.5}])
    classes = set()
    puddle_ranges = []
    for _ in range(140):
        s = next_scan(sim)
        classes |= set(np.unique(s.classes).tolist())
        box = s.classes == ObjectClass.BOX
        assert (s.labels[box] == PointLabel.NONTRAVERSABLE).all()
        puddle_ranges += s.ranges[s.classes == ObjectClass.PUDDLE].tolist()
        assert len(s.labels) == len(s.ranges) == len(s.classes)
    assert {ObjectClass.BOX, ObjectClass.GROUND, ObjectClass.PUDDLE} <= classes
    assert puddle_ranges and all(math.isinf(r) for r in puddle_ranges)
    sim.close()


def test_grass_returns_a_scatter_and_blocks_the_robot():
    sim = make_sim([{'class': 'grass', 'x': 3.0, 'y': 0.0, 'radius': 1.5, 'height': 1.0}])
    depths = []
    for _ in range(140):
        s = next_scan(sim)
        g = s.classes == ObjectClass.GRASS
        depths += s.ranges[g].tolist()
    assert len(depths) > 50
    assert np.std(depths) > 0.2  # a scatter through the patch, not a wall
    g = drive_for(sim, 12)
    assert g['position'][0] < 2.0
    sim.close()


@pytest.mark.parametrize('terrain', [None, {'type': 'procedural', 'seed': 2, 'relief': 1.5,
                                              'resolution': 0.2}])
def test_shortcut_ray_casting_finds_the_hits_of_plain_casting(monkeypatch, terrain):
    """Beams the sky test drops and beams cast first to just past the previous scan's hit must
    give the hits one plain rayTestBatch to range_max gives: same body, same distance."""
    objects = [{'class': 'box', 'x': 3.0, 'y': 1.0, 'size': [1, 1, 1.5]},
               {'class': 'rock', 'x': -3.0, 'y': -2.0, 'size': [1.2, 1.0, 0.8]},
               {'class': 'cylinder', 'x': -2.0, 'y': 3.0, 'radius': 0.3, 'height': 4.0},
               {'class': 'tree', 'x': 1.0, 'y': -4.0, 'trunk_radius': 0.2, 'trunk_height': 3.0,
                'canopy_radius': 1.5, 'canopy_height': 3.0},
               # moving: the guesses of the previous scan and the sky test must allow for it
               {'class': 'walker', 'points': [[4.0, -4.0], [-1.0, 4.0]], 'speed': 1.3}]
    data = {'extent': [20, 20], 'objects': objects}
    if terrain:
        data['terrain'] = terrain
    sim = Simulator(world.parse_world(data, 'w.yaml'), config.DEFAULT_URDF,
                    config.load_robot_config(), config.load_sim_config(), noise=False)
    seen = {'beams': 0, 'cast': 0, 'extra': 0, 'passes': 0, 'calls': 0, 'bodies': set()}
    shortcut = sim.scanner._cast_rays
    ray_test, raw = raycaster.ray_test, raycaster.raw_ray_test

    def counting_ray_test(cid, origins, dirs, rmax, guess=None):
        seen['cast'] += len(origins)
        seen['calls'] += 1
        return ray_test(cid, origins, dirs, rmax, guess)

    def counting_raw(cid, origins, ends):
        seen['passes'] += 1
        return raw(cid, origins, ends)

    def checked(origins, dirs):
        uid, t, nrm = shortcut(origins, dirs)
        rmax = sim.cfg['laser']['range_max']
        res = pb.rayTestBatch(origins, origins + dirs * rmax,
                              collisionFilterMask=raycaster.SOLID, physicsClientId=sim.cid)
        uid0 = np.array([r[0] for r in res])
        t0 = np.array([r[2] for r in res]) * rmax
        hit0 = uid0 >= 0
        assert (uid[hit0] == uid0[hit0]).all()
        ground = hit0 & np.isin(uid0, list(sim.scene.terrain_uids))
        np.testing.assert_allclose(t[ground], t0[ground], atol=1e-4)
        np.testing.assert_allclose(nrm[ground], np.array([r[4] for r in res])[ground], atol=0.01)
        # against convex shapes (trunk, rock) Bullet's ray cast is iterative: it stops within
        # about 2 cm of the surface, for the long ray as for the short one
        np.testing.assert_allclose(t[hit0], t0[hit0], atol=0.025)
        # Bullet's height field now and then lets a long ray through: the shorter ray finds
        # the ground there
        extra = (uid >= 0) & ~hit0
        p = origins[extra] + dirs[extra] * t[extra, None]
        assert np.all(np.abs(p[:, 2] - sim.scene.terrain.height_at(p[:, 0], p[:, 1])) < 0.02)
        seen['beams'] += len(uid)
        seen['extra'] += int(extra.sum())
        seen['bodies'] |= set(uid0[hit0].tolist())
        return uid, t, nrm

    monkeypatch.setattr(sim.scanner, '_cast_rays', checked)
    monkeypatch.setattr(raycaster, 'ray_test', counting_ray_test)
    monkeypatch.setattr(raycaster, 'raw_ray_test', counting_raw)
    for _ in range(4 * sim.rate):
        sim.command(0.3, 0.4)
        sim.step()
    sim.close()
    assert seen['beams'] >= 150 * 1081
    assert seen['extra'] < 0.005 * seen['beams']
    assert seen['cast'] < 0.7 * seen['beams']  # the sky test dropped beams
    assert seen['passes'] > seen['calls']  # some beams went past their guess: both passes ran
    assert len(seen['bodies']) >= 4  # terrain and objects
    assert sim.scene.walkers[0][0] in seen['bodies']
