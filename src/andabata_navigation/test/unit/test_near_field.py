"""Near-field safety layer: obstacle points of the 2D scans in the footprint's corridor."""
import math
import os

import numpy as np
import pytest

from andabata_navigation import steering as st
from andabata_navigation.footprint import footprint_from_urdf
from andabata_navigation.near_field import NearField, NearFieldParams, ScanError, scan_points
from andabata_navigation.steering import Steering, SteeringParams

URDF = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'andabata_description', 'urdf',
                    'andabata.urdf')


@pytest.fixture(scope='module')
def footprint():
    with open(URDF) as f:
        return footprint_from_urdf(f.read())


def config_params(nav_config, **change):
    c = dict(nav_config['steering_node']['near_field'], **change)
    return NearFieldParams(*(c[k] for k in ('min_height', 'max_height', 'padding', 'stop_distance',
                                            'slow_distance', 'memory', 'moving_margin',
                                            'match_radius', 'revisit', 'reference_memory',
                                            'sweep_memory')))


@pytest.fixture
def params(nav_config):
    """The corridor alone: every point of a single scan is new, i.e. moving."""
    return config_params(nav_config, moving_margin=0.0)


def person(x, y, r=0.25, heights=(0.0, 1.75)):
    """Points on a vertical capsule-like column at (x, y) in base_link, and ground at z = 0."""
    a = np.linspace(0, 2 * math.pi, 24)
    z = np.linspace(*heights, 30)
    pts = [[x + r * math.cos(t), y + r * math.sin(t), h] for t in a for h in z]
    return np.array(pts)


def ground(n=200, reach=6.0, noise=0.03):
    rng = np.random.default_rng(0)
    return np.column_stack([rng.uniform(-reach, reach, (n, 2)), rng.normal(0, noise, n)])


def test_person_ahead_stops_and_slows_by_distance(footprint, params):
    nf = NearField(footprint, params)
    front = nf.front
    gap = {}
    for d in (0.3, 1.0, 1.4, 3.0):
        nf = NearField(footprint, params)
        nf.add_scan(1.0, np.vstack([person(front + d + 0.25, 0.1), ground()]), (0.0, 0.0, 0.0))
        gap[d] = nf.limits((0.0, 0.0, 0.0))
    assert gap[0.3] == (0.0, 1.0)
    assert 0.0 < gap[1.0][0] < gap[1.4][0] < 1.0
    assert gap[1.0][0] == pytest.approx((1.0 - params.stop_distance)
                                        / (params.slow_distance - params.stop_distance), abs=0.02)
    assert gap[3.0] == (1.0, 1.0)


def test_only_the_corridor_counts_and_behind_limits_reversing(footprint, params):
    nf = NearField(footprint, params)
    beside = nf.half_width + 0.25 + 0.05  # the person's edge just outside the corridor
    nf.add_scan(1.0, np.vstack([person(1.0, beside), person(1.0, -beside),
                                person(-nf.rear - 0.5, 0.0)]), (0.0, 0.0, 0.0))
    forward, backward = nf.limits((0.0, 0.0, 0.0))
    assert forward == 1.0
    assert backward < 0.1


def test_a_post_in_the_padding_beside_the_robot_does_not_stop_it(footprint, params):
    nf = NearField(footprint, params)
    bare = nf.half_width - params.padding
    nf.add_scan(1.0, person(nf.front - 0.1, bare + 0.03, r=0.01), (0.0, 0.0, 0.0))
    assert nf.limits((0.0, 0.0, 0.0)) == (1.0, 1.0)      # beside: driving on does not meet it
    nf.add_scan(1.1, person(nf.front + 0.1, bare + 0.03, r=0.01), (0.0, 0.0, 0.0))
    assert nf.limits((0.0, 0.0, 0.0))[0] == 0.0          # ahead in the padded corridor: stop
    nf = NearField(footprint, params)
    nf.add_scan(1.0, person(nf.front - 0.02, 0.1, r=0.01), (0.0, 0.0, 0.0))
    assert nf.limits((0.0, 0.0, 0.0))[0] == 0.0          # on the footprint's front: stop


def test_ground_grass_tops_and_canopies_do_not_count(footprint, params):
    nf = NearField(footprint, params)
    grass = np.column_stack([np.random.default_rng(1).uniform(0.4, 1.5, (300, 2)) * [1, 0.3],
                             np.random.default_rng(2).uniform(0.0, params.min_height - 0.02, 300)])
    canopy = person(1.0, 0.0, r=1.0, heights=(params.max_height + 0.1, 3.0))
    nf.add_scan(1.0, np.vstack([ground(), grass, canopy]), (0.0, 0.0, 0.0))
    assert nf.limits((0.0, 0.0, 0.0)) == (1.0, 1.0)


def test_points_live_in_the_fixed_frame_and_are_forgotten_after_memory(footprint, params):
    nf = NearField(footprint, params)
    # seen 2 m ahead of a robot at (5, 5) facing north: (5, 7) in the fixed frame
    nf.add_scan(10.0, person(2.0, 0.0), (5.0, 5.0, math.pi / 2))
    assert nf.limits((5.0, 5.0, math.pi / 2))[0] < 1.0
    assert nf.limits((5.0, 5.0, 0.0)) == (1.0, 1.0)      # turned east: not ahead any more
    assert nf.limits((5.0, 6.0, math.pi / 2))[0] == 0.0  # drove 1 m toward it
    nf.add_scan(10.0 + params.memory - 0.01, np.zeros((0, 3)), (5.0, 5.0, math.pi / 2))
    assert nf.limits((5.0, 5.0, math.pi / 2))[0] < 1.0
    nf.add_scan(10.0 + params.memory + 0.01, np.zeros((0, 3)), (5.0, 5.0, math.pi / 2))
    assert nf.limits((5.0, 5.0, math.pi / 2)) == (1.0, 1.0)  # gone: the robot carries on


def test_time_going_back_forgets_and_bad_points_are_ignored(footprint, params):
    nf = NearField(footprint, params)
    nf.add_scan(10.0, person(1.0, 0.0), (0.0, 0.0, 0.0))
    nf.add_scan(2.0, np.array([[np.nan, 0.0, 0.5], [np.inf, 0.0, 0.5]]), (0.0, 0.0, 0.0))
    assert nf.limits((0.0, 0.0, 0.0)) == (1.0, 1.0)


def test_new_points_count_in_a_wider_corridor_static_ones_and_grass_do_not(footprint,
                                                                            nav_config):
    p = config_params(nav_config)
    nf = NearField(footprint, p)
    rng = np.random.default_rng(3)
    post = person(1.0, 1.0, r=0.1)                      # static, 1 m to the left
    pose = (0.0, 0.0, 0.0)
    t = 0.0
    while t < p.revisit + p.memory + 0.5:  # until the first scans (all new) are forgotten
        grass = np.column_stack([rng.uniform(1.0, 2.5, 60), rng.uniform(-2.5, -1.5, 60),
                                 rng.uniform(0.0, 1.0, 60)])  # porous: new points every scan
        nf.add_scan(t, np.vstack([post, grass]), pose)
        t += 0.5
    assert nf.limits(pose) == (1.0, 1.0)
    walker = person(1.2, -3.0)                          # new: 3 m to the right, 1.2 m ahead
    nf.add_scan(t, walker, pose)
    forward, backward = nf.limits(pose)
    assert forward == pytest.approx(nf.scale(1.2 - 0.25 - nf.front), abs=0.02) and forward < 1
    assert backward == 1.0
    nf.add_scan(t + p.memory + 0.1, np.zeros((0, 3)), pose)   # gone a half turn later
    assert nf.limits(pose) == (1.0, 1.0)


@pytest.mark.parametrize('change, words', [
    ({'min_height': 1.6}, 'min_height'), ({'stop_distance': 2.0}, 'stop_distance'),
    ({'memory': 0.0}, 'memory'), ({'padding': -0.1}, 'padding'),
    ({'revisit': 5.0}, 'revisit'), ({'match_radius': 0.0}, 'match_radius'),
    ({'reference_memory': 2.0}, 'reference_memory'), ({'sweep_memory': 0.5}, 'sweep_memory'),
    ({'sweep_memory': 20.0}, 'sweep_memory')])
def test_bad_params_are_refused(footprint, change, words):
    with pytest.raises(ValueError, match=words):
        NearField(footprint, NearFieldParams(**change))


def test_scan_points_and_malformed_scans():
    p, index = scan_points(0.0, math.pi / 2, [1.0, 2.0, math.inf, math.nan, 0.05, 3.0,
                                              -math.inf], 0.1, 15.0)
    np.testing.assert_allclose(p, [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 3.0, 0.0]],
                               atol=1e-12)
    assert index.tolist() == [0, 1, 5]
    for args, words in [((0.0, 0.0, [1.0], 0.1, 15.0), 'angle_increment'),
                        ((math.nan, 0.01, [1.0], 0.1, 15.0), 'angle_min'),
                        ((0.0, 0.01, [], 0.1, 15.0), 'no ranges'),
                        ((0.0, 0.01, [1.0], 0.1, math.nan), 'range_max'),
                        ((0.0, 0.01, [1.0, -1.0, -0.5], 0.1, 15.0),
                         r'2 of 3 ranges are negative \(beam 1: -1.0 m\)')]:
        with pytest.raises(ScanError, match=words):
            scan_points(*args)


@pytest.fixture
def steering(robot, nav_config):
    c = nav_config['steering_node']
    s = Steering(robot['y_icr'], robot['v_max'],
                 SteeringParams(c['v_sp'], c['g'], c['map_timeout'], c['imu_timeout'],
                                c['goal_timeout'], near_field=True,
                                scan_timeout=c['near_field']['scan_timeout']))
    s.set_goal(True, 0.0, 10.0)
    s.set_direction(True, 0.0, 10.0)
    return s


def test_steering_scales_v_and_stops_on_a_stale_or_missing_scan(steering):
    v, w, why = steering.on_imu(10.02, 0.0)
    assert (v, why) == (0.0, st.STOP_STALE_SCAN)  # no scan yet
    steering.set_near_field(10.0, 0.5, 1.0)
    v, w, why = steering.on_imu(10.02, 0.0)
    assert why == st.DRIVING and v == pytest.approx(0.5 * steering.params.v_sp)
    steering.set_near_field(10.0, 0.0, 1.0)
    v, w, why = steering.on_imu(10.02, 0.2)
    assert why == st.DRIVING and v == 0.0 and w < 0.0  # turns, does not drive into it
    steering.set_near_field(10.0, float('nan'), 1.0)
    assert steering.on_imu(10.02, 0.0)[0] == 0.0
    steering.set_near_field(10.0, 1.0, 1.0)
    v, w, why = steering.on_imu(10.0 + steering.params.scan_timeout + 0.01, 0.0)
    assert (v, w, why) == (0.0, 0.0, st.STOP_STALE_SCAN)


def test_reversing_uses_the_rear_factor(steering):
    steering.set_direction(True, math.pi, 10.0, st.MODE_REVERSE)
    steering.set_near_field(10.0, 1.0, 0.0)
    assert steering.on_imu(10.02, 0.0)[0] == 0.0
    steering.set_near_field(10.0, 0.0, 1.0)
    assert steering.on_imu(10.02, 0.0)[0] < 0.0


# The test's own scanner, a head like Andabata's (not read from the simulator's sim.yaml:
# andabata_bullet_sim depends on this package): each azimuth once per half turn.
HALF_TURN = 3.3     # [s]
SCAN_PERIOD = 0.025  # [s]


def plane_scan(t, pose, posts, reach=15.0, heights=np.arange(0.3, 1.25, 0.1)):
    """The 2D scan at time t [s] of the spinning head on a robot at pose (x, y, yaw): the
    vertical plane at azimuth pi t / HALF_TURN in base_link, both halves, cast against round
    posts (N, 3) = (x, y, radius) in the fixed frame; the nearest post each way, as columns of
    points in base_link."""
    x, y, yaw = pose
    phi = math.pi * t / HALF_TURN
    pts = []
    for sign in (1.0, -1.0):
        u = sign * np.array([math.cos(yaw + phi), math.sin(yaw + phi)])
        rel = posts[:, :2] - [x, y]
        along = rel @ u
        off2 = (rel ** 2).sum(axis=1) - along ** 2
        hit = (along > 0) & (off2 < posts[:, 2] ** 2)
        if not hit.any():
            continue
        d = (along - np.sqrt(np.maximum(posts[:, 2] ** 2 - off2, 0.0)))[hit].min()
        if d < reach:
            pts += [[sign * d * math.cos(phi), sign * d * math.sin(phi), h] for h in heights]
    return np.array(pts).reshape(-1, 3)


def drive(nf, posts, t0, t1, pose, v=0.0, omega=0.0):
    """Scans from t0 to t1 [s] while the robot drives at v [m/s] and turns at omega [rad/s]
    (each with its plane's azimuth in the fixed frame); returns the forward factors of every
    scan and the last pose."""
    x, y, yaw = pose
    factors = []
    for t in np.arange(t0, t1, SCAN_PERIOD):
        nf.add_scan(t, plane_scan(t, (x, y, yaw), posts), (x, y, yaw),
                    yaw + math.pi * t / HALF_TURN)
        factors.append(nf.limits((x, y, yaw))[0])
        x, y = x + v * SCAN_PERIOD * math.cos(yaw), y + v * SCAN_PERIOD * math.sin(yaw)
        yaw += omega * SCAN_PERIOD
    return np.array(factors), (x, y, yaw)


def test_posts_beside_a_robot_driving_down_a_corridor_are_not_moving(footprint, nav_config):
    """Clutter tuning worlds: a corridor 4 m wide between walls of posts. Posts coming into the
    layer's reach as the robot drives on must not count as new (moving) and stop it."""
    nf = NearField(footprint, config_params(nav_config))
    wall = np.arange(-10.0, 40.0, 0.5)
    posts = np.vstack([np.column_stack([wall, np.full_like(wall, s), np.full_like(wall, 0.075)])
                       for s in (2.0, -2.0)])
    pose = (0.0, 0.0, 0.0)
    _, pose = drive(nf, posts, 0.0, 8.0, pose)           # standing: every post seen twice
    factors, _ = drive(nf, posts, 8.0, 20.0, pose, v=0.5)
    assert factors.min() == 1.0


@pytest.mark.parametrize('omega', [-0.8, -0.4, 0.5, 1.2])
def test_posts_stay_static_while_the_robot_turns_in_place(footprint, nav_config, omega):
    """Turning in place against the head's spin a point is seen again only after more than a
    half turn, with it after less: after a turn (a rescan) static posts beside the way ahead
    must not count as moving."""
    nf = NearField(footprint, config_params(nav_config))
    ring = np.linspace(0.0, 2 * math.pi, 12, endpoint=False)
    posts = np.column_stack([2.5 * np.cos(ring), 2.5 * np.sin(ring), np.full(12, 0.1)])
    # standing: every post seen twice
    _, pose = drive(nf, posts, 0.0, 8.0, (0.0, 0.0, math.pi / 12))
    t = 8.0 + 2 * math.pi / abs(omega)                     # one full turn, back to the same yaw
    _, pose = drive(nf, posts, 8.0, t, pose, omega=omega)
    # facing between two posts (0.65 m to either side), the way ahead is clear
    factors, _ = drive(nf, posts, t, t + 0.5, pose)
    assert factors.min() == 1.0


@pytest.mark.parametrize('sweep_memory, remembered', [(10.0, True), (0.0, False)])
def test_a_post_is_kept_until_the_plane_has_swept_past_it_again(footprint, nav_config,
                                                               sweep_memory, remembered):
    """Clutter 431: turning in place against the head's spin the plane sweeps the fixed frame
    at 0.95 - 0.8 rad/s, so after a full turn the post ahead has not been seen again; a memory
    of 3.4 s had forgotten it and the robot drove onto it."""
    nf = NearField(footprint, config_params(nav_config, sweep_memory=sweep_memory))
    posts = np.array([[1.5, 0.0, 0.1]])                  # 1.5 m ahead, seen at t = 0, 3.3, 6.6 s
    _, pose = drive(nf, posts, 0.0, 6.7, (0.0, 0.0, 0.0))
    t = 6.7 + 2 * math.pi / 0.8
    _, pose = drive(nf, posts, 6.7, t, pose, omega=-0.8)  # facing it again, 7.9 s after
    assert (nf.limits(pose)[0] < 0.7) == remembered      # (1.07 m - stop 0.5) / 1 m: 0.57
    # Standing, the head sweeps pi in 3.3 s: the post is seen again (or gone) by then.
    drive(nf, posts, t, t + 4.0, pose)
    assert nf.limits(pose)[0] < 0.7
    gone = NearField(footprint, config_params(nav_config, sweep_memory=sweep_memory))
    drive(gone, posts, 0.0, 0.1, (0.0, 0.0, 0.0))        # seen once, then it is gone
    factors, _ = drive(gone, np.zeros((0, 3)), 0.1, 4.0, (0.0, 0.0, 0.0))
    assert factors[0] < 0.7 and factors[-1] == 1.0
