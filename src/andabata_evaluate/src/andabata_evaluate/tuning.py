"""andabata_tune's ROS-free parts: the search space checked against navigation.yaml, the YAML
overlay a trial's parameters become, and the score of a trial's runs."""
import hashlib
import json
import math

import yaml


class SpaceError(ValueError):
    """A bad search space; the message names the parameter."""


def load_space(path):
    with open(path) as f:
        space = yaml.safe_load(f) or {}
    if not isinstance(space, dict) or not space:
        raise SpaceError('%s: expected NODE/NAME: [low, high] entries' % path)
    return space


def lookup(config, name):
    """navigation.yaml's value of NODE/NAME[/SUB...], or KeyError."""
    value = config
    for part in name.split('/'):
        if not isinstance(value, dict) or part not in value:
            raise KeyError(name)
        value = value[part]
    return value


def check_space(space, config, source='navigation.yaml'):
    """{name: (low, high)} of floats; SpaceError for an unknown or non-numeric name or a bad
    range, before anything runs."""
    checked = {}
    for name, bounds in space.items():
        try:
            value = lookup(config, name)
        except KeyError:
            raise SpaceError('unknown parameter %r: %s has no such entry (NODE/NAME, e.g. '
                             'reactive_navigator/k1)' % (name, source)) from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SpaceError('parameter %r is %r in %s, not a number' % (name, value, source))
        if (not isinstance(bounds, (list, tuple)) or len(bounds) != 2
                or not all(isinstance(b, (int, float)) and math.isfinite(b) for b in bounds)
                or not bounds[0] < bounds[1]):
            raise SpaceError('parameter %r: bounds must be [low, high] with low < high, got %r'
                             % (name, bounds))
        checked[name] = (float(bounds[0]), float(bounds[1]))
    return checked


def select(space, names):
    """The part of the space named in `names` (comma-separated); unknown names refused."""
    if not names:
        return space
    wanted = [n.strip() for n in names.split(',') if n.strip()]
    unknown = [n for n in wanted if n not in space]
    if unknown:
        raise SpaceError('not in the search space: %s (it has %s)'
                         % (', '.join(unknown), ', '.join(space)))
    return {n: space[n] for n in wanted}


def defaults(space, config):
    """navigation.yaml's own values of the space's parameters (the baseline trial)."""
    return {name: float(lookup(config, name)) for name in space}


def overlay(params):
    """{'reactive_navigator/k1': 0.2} -> {'reactive_navigator': {'k1': 0.2}}."""
    nested = {}
    for name, value in sorted(params.items()):
        node = nested
        *path, leaf = name.split('/')
        for part in path:
            node = node.setdefault(part, {})
        node[leaf] = float(value)
    return nested


def overlay_yaml(params, comment=''):
    header = ''.join('# %s\n' % line for line in comment.splitlines())
    return header + yaml.safe_dump(overlay(params), sort_keys=True)


def params_key(params):
    """A short stable name of a parameter set (its overlay's file name)."""
    text = json.dumps({k: round(float(v), 9) for k, v in params.items()}, sort_keys=True)
    return hashlib.sha1(text.encode()).hexdigest()[:10]


def check_seeds(seeds, allowed, what):
    low, high = allowed
    outside = [s for s in seeds if not low <= s <= high]
    if outside:
        raise SpaceError('%s seeds must be in %d-%d, got %s' % (what, low, high, outside))


def score(rows, ratio_weight):
    """(score, details) of a trial's rows (higher is better; see config/tune.yaml)."""
    if not rows:
        return 0.0, {'runs': 0}
    clean = [r for r in rows if r.get('success') and not r.get('collisions')]
    detour = [max(0.0, r['path_length_ratio'] - 1.0) for r in clean
              if r.get('path_length_ratio') is not None]
    clean_rate = len(clean) / len(rows)
    mean_detour = sum(detour) / len(detour) if detour else 0.0
    details = {'runs': len(rows), 'clean_rate': clean_rate, 'mean_detour': mean_detour,
               'collisions': int(sum(r.get('collisions') or 0 for r in rows)),
               'evaluation_failures': sum(bool(r.get('evaluation_failure')) for r in rows)}
    return clean_rate - ratio_weight * mean_detour, details
