"""The recovery chain: detection of troubles, steps with budgets, unreachable (no ROS)."""
import math

import pytest

from andabata_navigation.recovery import (DRIVE, REVERSE, STEPS, TURN, RecoveryChain,
                                          RecoveryParams)


@pytest.fixture
def params(nav_config):
    return RecoveryParams.from_dict(nav_config['reactive_navigator']['recovery'])


def run(chain, t0, t1, pose, valid=True, direction=0.0, goal=0.0, distance=10.0, dt=1.0,
        waypoint=0):
    """Feed maps from t0 to t1 (sim s); pose(t) -> (x, y, heading). Returns the commands."""
    out = []
    t = t0
    while t <= t1 + 1e-9:
        x, y, h = pose(t)
        d = distance(t) if callable(distance) else distance
        v = valid(t) if callable(valid) else valid
        dr = direction(t) if callable(direction) else direction
        out.append((t, chain.update(t, x, y, h, goal, d, waypoint, v, dr)))
        t += dt
    return out


def test_params_come_from_yaml_and_a_missing_one_is_an_error(nav_config):
    rec = dict(nav_config['reactive_navigator']['recovery'])
    p = RecoveryParams.from_dict(rec)
    assert set(p.budgets) == set(STEPS)
    del rec['loop_time']
    with pytest.raises(ValueError, match='missing .*loop_time'):
        RecoveryParams.from_dict(rec)
    bad = dict(nav_config['reactive_navigator']['recovery'], budgets={'rescan': 1.0})
    with pytest.raises(ValueError, match='budgets'):
        RecoveryParams.from_dict(bad)


def test_driving_with_progress_never_recovers(params):
    chain = RecoveryChain(params)
    cmds = run(chain, 0.0, 200.0, lambda t: (0.3 * t, 0.0, 0.0), distance=lambda t: 70 - 0.3 * t)
    assert all(c.mode == DRIVE and not c.step for _, c in cmds)


def test_blocked_robot_turns_within_the_first_step_and_never_stands_still(params):
    chain = RecoveryChain(params)
    cmds = run(chain, 0.0, 400.0, lambda t: (0.0, 0.0, 0.0), valid=False, dt=0.5)
    # the first step starts within blocked_time of the first blocked map
    first = next(t for t, c in cmds if c.step)
    assert first <= params.blocked_time + 0.5
    steps = [c.step for _, c in cmds if c.step]
    order = [s for k, s in enumerate(steps) if k == 0 or steps[k - 1] != s]
    assert order[0] == 'rescan'
    chain_steps = iter(list(STEPS) * params.rounds)   # in chain order, some may be skipped
    assert all(any(s == c for c in chain_steps) for s in order)
    assert order.count('rescan') == params.rounds
    # ... and a robot without progress ends with a clear reason once the chain is spent
    last = cmds[-1][1]
    assert last.unreachable.startswith('unreachable: ') and 'recovery chain' in last.unreachable
    # from the first step until unreachable, no map is more than blocked_time from a step
    end = next(t for t, c in cmds if c.unreachable)
    stepping = [t for t, c in cmds if c.step or c.unreachable]
    for t, c in cmds:
        if first <= t <= end:
            assert min(abs(t - s) for s in stepping) <= params.blocked_time + 1e-9


def test_rescan_turns_toward_the_goal_side_and_ends_when_a_way_opens(params):
    chain = RecoveryChain(params)
    heading = {'h': 0.0}

    def pose(t):
        return (0.0, 0.0, heading['h'])
    cmds = run(chain, 0.0, 1.0, pose, valid=False, goal=1.0)
    c = cmds[-1][1]
    assert c.step == 'rescan' and c.mode == TURN
    assert c.direction == pytest.approx(params.rescan_angle)    # toward the goal side (left)
    heading['h'] = c.direction                                  # the turn is done
    c = chain.update(2.0, 0.0, 0.0, heading['h'], 1.0, 10.0, 0, False, 0.0)
    assert c.mode == TURN                                       # still nothing admissible
    c = chain.update(3.0, 0.0, 0.0, heading['h'], 1.0, 10.0, 0, True, 1.0)
    assert c.mode == DRIVE and not c.step                       # a way on: drive


def test_back_up_reverses_along_the_way_it_came(params):
    chain = RecoveryChain(params)
    # drove east 5 m, then blocked; the rescan's budget runs out without a way on
    cmds = run(chain, 0.0, 20.0, lambda t: (0.25 * t, 0.0, 0.0), distance=5.0 - 0.0)
    x = 5.0
    cmds = run(chain, 21.0, 40.0, lambda t: (x, 0.0, 0.0), valid=False)
    backs = [c for _, c in cmds if c.step == 'back_up']
    assert backs and backs[0].mode == REVERSE
    assert abs(math.cos(backs[0].direction) + 1.0) < 1e-6      # toward the west: behind it


def test_stuck_oscillation_and_loop_are_detected(params):
    # stuck: valid directions but no motion
    chain = RecoveryChain(params)
    cmds = run(chain, 0.0, params.stuck_window + 2.0, lambda t: (0.0, 0.0, 0.0))
    assert any(c.step == 'rescan' for _, c in cmds)
    assert 'moved' in chain.history[0][1]
    # oscillation: direction swaps sides of the goal every map while moving
    chain = RecoveryChain(params)
    run(chain, 0.0, 15.0, lambda t: (0.3 * t, 0.0, 0.0),
        direction=lambda t: 0.5 if int(t) % 2 else -0.5)
    # small swaps around the goal line (driving straight at it) are no oscillation
    calm = RecoveryChain(params)
    run(calm, 0.0, 15.0, lambda t: (0.3 * t, 0.0, 0.0),
        direction=lambda t: 0.1 if int(t) % 2 else -0.1)
    assert not calm.history
    assert any('oscillating' in h[1] for h in chain.history)
    # loop: a circle of 10 m circumference driven at 0.3 m/s, no progress
    chain = RecoveryChain(params)
    r = 10.0 / (2 * math.pi)
    run(chain, 0.0, 90.0, lambda t: (r * math.cos(0.3 * t / r), r * math.sin(0.3 * t / r), 0.0),
        direction=0.2)
    assert any('looped' in h[1] for h in chain.history)


def test_progress_resets_the_chain(params):
    chain = RecoveryChain(params)
    run(chain, 0.0, 2.0, lambda t: (0.0, 0.0, 0.0), valid=False)
    assert chain.step == 'rescan'
    c = chain.update(3.0, 2.0, 0.0, 0.0, 0.0, 10.0 - params.progress_distance - 0.1, 0, True, 0.0)
    assert not c.step and chain.step_index == -1
    # a new waypoint resets it too
    run(chain, 4.0, 6.0, lambda t: (2.0, 0.0, 0.0), valid=False, distance=8.0)
    assert chain.step == 'rescan'
    c = chain.update(7.0, 2.0, 0.0, 0.0, 0.0, 30.0, 1, True, 0.0)
    assert not c.step


def test_other_side_and_wide_goal_commands(params):
    chain = RecoveryChain(params)
    # it kept choosing directions left of the goal (+), then got stuck for good
    run(chain, 0.0, 5.0, lambda t: (0.3 * t, 0.0, 0.0), direction=0.4)
    cmds = run(chain, 6.0, 200.0, lambda t: (1.5, 0.0, 0.0), valid=False)
    others = [c for _, c in cmds if c.step == 'other_side']
    wides = [c for _, c in cmds if c.step == 'wide_goal']
    assert others and others[0].exclude_side == 1 and others[0].mode == DRIVE
    assert wides and wides[0].goal_weight == pytest.approx(params.wide_goal_weight)


def test_rescan_is_skipped_when_turning_in_place_would_hit_something(params):
    chain = RecoveryChain(params)
    run(chain, 0.0, 10.0, lambda t: (0.3 * t, 0.0, 0.0), distance=20.0)
    c = chain.update(11.0, 3.0, 0.0, 0.0, 0.0, 20.0, 0, False, 0.0, can_turn=False)
    c = chain.update(12.5, 3.0, 0.0, 0.0, 0.0, 20.0, 0, False, 0.0, can_turn=False)
    assert c.step == 'back_up' and c.mode == REVERSE
    assert any('skipped' in h[1] for h in chain.history)
