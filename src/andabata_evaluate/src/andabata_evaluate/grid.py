"""The grid of an evaluation: which missions to run, each one a `Run` with a stable id.

A run is a world (a generated kind and seed, or a world file), a mission (a file, or `auto`: the
world's own goal where it has one, else a goal ahead of its start), a sensor-noise seed and
extra launch arguments. Its id names its report folder, so that an evaluation started again
skips what it already has.
"""
import hashlib
import json
import os
import re
from dataclasses import asdict, dataclass, field

KINDS = ('natural', 'clutter', 'forest')   # andabata_bullet_sim generate_world --kind
ARG = re.compile(r'^([A-Za-z_][A-Za-z0-9_]*):=(.*)$')


class GridError(ValueError):
    """Bad input to the grid; the message names what is wrong."""


@dataclass(frozen=True)
class Run:
    kind: str = ''          # generated world kind, '' for a world file
    world_seed: int = -1    # generate_world --seed, -1 for a world file
    world_file: str = ''    # world file, '' for a generated world
    mission: str = 'auto'   # mission file or 'auto'
    noise_seed: int = 0     # run_mission --seed
    launch_args: tuple = field(default_factory=tuple)   # ('name:=value', ...)
    launch: str = ''        # launch file for run_mission --launch, '' = mission.launch

    @property
    def run_id(self):
        world = ('%s_%03d' % (self.kind, self.world_seed) if self.kind
                 else os.path.splitext(os.path.basename(self.world_file))[0])
        rid = '%s_n%d' % (world, self.noise_seed)
        rest = {k: v for k, v in asdict(self).items()
                if k in ('mission', 'launch_args', 'launch') and v
                and v != 'auto'}
        if rest:
            # Same world and noise under other settings: a different folder.
            rid += '_' + hashlib.sha1(json.dumps(rest, sort_keys=True).encode()).hexdigest()[:8]
        return rid

    def inputs(self):
        """The run's inputs as table columns."""
        d = asdict(self)
        d['launch_args'] = ' '.join(self.launch_args)
        d['run_id'] = self.run_id
        return d


def parse_seeds(text):
    """'301-305,310' -> [301, 302, 303, 304, 305, 310]."""
    seeds = []
    for part in str(text).split(','):
        part = part.strip()
        m = re.match(r'^(\d+)(?:-(\d+))?$', part)
        if not m:
            raise GridError('seeds must be N, N-M or a comma-separated list of them, got %r'
                            % text)
        first, last = int(m.group(1)), int(m.group(2) or m.group(1))
        if last < first:
            raise GridError('seed range %s is empty' % part)
        seeds.extend(range(first, last + 1))
    if len(set(seeds)) != len(seeds):
        raise GridError('seeds %r repeat a seed' % text)
    return seeds


def check_launch_args(args):
    for a in args:
        if not ARG.match(a):
            raise GridError('launch argument %r is not name:=value' % a)
    return tuple(args)


def with_overlay_checked(args):
    """The launch arguments a user gave, a nav_overlay file checked and made absolute (the
    runs start elsewhere): a missing one would fail every run in roslaunch, one by one."""
    out = []
    for a in check_launch_args(args):
        name, value = ARG.match(a).groups()
        if name == 'nav_overlay' and value:
            if not os.path.isfile(value):
                raise GridError('nav_overlay file not found: %s' % value)
            a = 'nav_overlay:=' + os.path.abspath(value)
        out.append(a)
    return tuple(out)


def make_grid(kinds=(), seeds=(), world_files=(), mission='auto', noise_seeds=(0,),
              launch_args=(), launch=''):
    """Every combination of world x noise seed, in a stable order."""
    for k in kinds:
        if k not in KINDS:
            raise GridError('unknown world kind %r (one of %s)' % (k, ', '.join(KINDS)))
    if kinds and not seeds:
        raise GridError('a world kind needs seeds')
    for w in world_files:
        if not os.path.isfile(w):
            raise GridError('world file not found: %s' % w)
    if mission != 'auto' and not os.path.isfile(mission):
        raise GridError('mission file not found: %s' % mission)
    if launch and not os.path.isfile(launch):
        raise GridError('launch file not found: %s' % launch)
    if not kinds and not world_files:
        raise GridError('nothing to run: give world kinds and seeds, or world files')
    launch_args = check_launch_args(launch_args)
    mission = mission if mission == 'auto' else os.path.abspath(mission)
    launch = os.path.abspath(launch) if launch else ''
    worlds = [dict(kind=k, world_seed=s) for k in kinds for s in seeds]
    worlds += [dict(world_file=os.path.abspath(w)) for w in world_files]
    runs = [Run(mission=mission, noise_seed=n, launch_args=launch_args, launch=launch, **w)
            for w in worlds for n in noise_seeds]
    ids = [r.run_id for r in runs]
    if len(set(ids)) != len(ids):
        raise GridError('two world files share a name: %s' % sorted(
            i for i in set(ids) if ids.count(i) > 1))
    return runs
