import os

import pytest
import yaml

from andabata_evaluate import tuning

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(os.path.dirname(HERE))
NAVIGATION_YAML = os.path.join(PACKAGE, '..', 'andabata_navigation', 'config',
                               'navigation.yaml')
CONFIG = {'reactive_navigator': {'k1': 0.15, 'footprint': 'robot_description',
                                 'fill_from_previous_scan': True,
                                 'recovery': {'rounds': 2}},
          'steering_node': {'g': 1.0}}


def test_default_space_matches_navigation_yaml():
    with open(NAVIGATION_YAML) as f:
        nav = yaml.safe_load(f)
    space = tuning.check_space(tuning.load_space(os.path.join(PACKAGE, 'config',
                                                              'search_space.yaml')), nav)
    assert {'reactive_navigator/k1', 'reactive_navigator/k4', 'steering_node/g',
            'reactive_navigator/clearance_reach'} <= set(space)
    base = tuning.defaults(space, nav)
    assert base['reactive_navigator/k1'] == nav['reactive_navigator']['k1']
    for name, (low, high) in space.items():
        assert low <= base[name] <= high, name   # the baseline is a point of the space


@pytest.mark.parametrize('space, message', [
    ({'reactive_navigator/k9': [0, 1]}, 'unknown parameter'),
    ({'k1': [0, 1]}, 'unknown parameter'),
    ({'planner/k1': [0, 1]}, 'unknown parameter'),
    ({'reactive_navigator/footprint': [0, 1]}, 'not a number'),
    ({'reactive_navigator/fill_from_previous_scan': [0, 1]}, 'not a number'),
    ({'reactive_navigator/k1': [1, 0]}, 'low < high'),
    ({'reactive_navigator/k1': [0]}, 'low < high'),
    ({'reactive_navigator/k1': [0, float('inf')]}, 'low < high'),
])
def test_bad_space_is_refused(space, message):
    with pytest.raises(tuning.SpaceError, match=message):
        tuning.check_space(space, CONFIG)


def test_nested_names_and_selection():
    space = tuning.check_space({'reactive_navigator/recovery/rounds': [1, 3],
                                'steering_node/g': [0.5, 2]}, CONFIG)
    assert tuning.select(space, 'steering_node/g') == {'steering_node/g': (0.5, 2.0)}
    with pytest.raises(tuning.SpaceError, match='not in the search space'):
        tuning.select(space, 'steering_node/h')


def test_overlay_has_navigation_yaml_layout():
    params = {'reactive_navigator/k1': 0.2, 'steering_node/g': 1.5,
              'reactive_navigator/recovery/rounds': 3}
    assert tuning.overlay(params) == {'reactive_navigator': {'k1': 0.2,
                                                             'recovery': {'rounds': 3.0}},
                                      'steering_node': {'g': 1.5}}
    text = tuning.overlay_yaml(params, 'best of 8\nline two')
    assert text.startswith('# best of 8\n# line two\n')
    assert yaml.safe_load(text) == tuning.overlay(params)
    assert tuning.params_key(params) == tuning.params_key(dict(reversed(list(params.items()))))
    assert tuning.params_key(params) != tuning.params_key({'steering_node/g': 1.5})


def test_seeds_outside_their_range_are_refused():
    tuning.check_seeds([1, 99], (1, 99), 'tuning')
    with pytest.raises(tuning.SpaceError, match='tuning seeds must be in 1-99'):
        tuning.check_seeds([5, 301], (1, 99), 'tuning')


def test_score_rewards_clean_runs_and_short_paths():
    ok = {'success': True, 'collisions': 0, 'path_length_ratio': 1.2}
    bumped = {'success': True, 'collisions': 1, 'path_length_ratio': 1.0}
    failed = {'success': False, 'collisions': 0, 'path_length_ratio': None}
    value, details = tuning.score([ok, bumped, failed, dict(ok, path_length_ratio=0.9)], 0.5)
    assert details['clean_rate'] == 0.5
    assert details['mean_detour'] == pytest.approx(0.1)
    assert value == pytest.approx(0.5 - 0.05)
    assert tuning.score([], 0.5)[0] == 0.0
    assert tuning.score([ok], 0.5)[0] > tuning.score([dict(ok, path_length_ratio=2.0)], 0.5)[0]
