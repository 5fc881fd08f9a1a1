"""Recovery instead of standing still (ours; the paper stops when nothing is admissible).

A `RecoveryChain` watches the navigator once per map (sim time, odom position, the choice, the
goal) and detects four troubles:
  * blocked: no admissible line for `blocked_time` (the robot would stand still);
  * stuck: it moved less than `stuck_distance` within `stuck_window` while driving;
  * oscillation: the chosen direction, more than `oscillation_angle` off the goal direction,
    swapped sides of it `oscillation_flips` times within `oscillation_window`;
  * loop: it came back within `loop_radius` of where it was at least `loop_time` before
    without progress toward the goal since then.
Each trouble starts (or advances) the chain of steps, each with its own sim-time budget:
  * rescan: turn in place by `rescan_angle` (toward the goal side), then hold still for a fresh
    3D scan; ends early when a map after the turn has an admissible line;
  * back_up: reverse along the way it came, to the pose `back_up_distance` behind on its path;
  * other_side: drive with the lines on the side of the goal it has been trying excluded;
  * wide_goal: drive with the goal term of G weighted by `wide_goal_weight` (< 1: detours
    away from the goal direction become acceptable).
After a step the robot drives normally again; progress (the goal distance `progress_distance`
below its best since the chain started, or a new waypoint) resets the chain. A trouble after
the last step of the last of `rounds` passes exhausts it: `unreachable: <what happened>`, and
the mission is aborted.
"""
import math
from collections import deque
from dataclasses import dataclass, field

DRIVE, TURN, REVERSE = 'drive', 'turn', 'reverse'
STEPS = ('rescan', 'back_up', 'other_side', 'wide_goal')


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass
class RecoveryParams:
    blocked_time: float = 1.0          # [s]
    stuck_window: float = 20.0         # [s]
    stuck_distance: float = 0.5        # [m]
    oscillation_window: float = 20.0   # [s]
    oscillation_flips: int = 6         # [-]
    oscillation_angle: float = 0.35    # [rad] only directions this far off the goal count
    rounds: int = 2                    # [-] passes through the steps before unreachable
    loop_radius: float = 1.0           # [m]
    loop_time: float = 40.0            # [s]
    progress_distance: float = 1.5     # [m]
    rescan_angle: float = math.pi / 2  # [rad]
    back_up_distance: float = 1.5      # [m]
    wide_goal_weight: float = 0.3      # [-]
    budgets: dict = field(default_factory=lambda: {'rescan': 8.0, 'back_up': 10.0,
                                                   'other_side': 30.0, 'wide_goal': 40.0})

    @classmethod
    def from_dict(cls, d):
        """From a parameter mapping that names every field (a missing one is an error)."""
        names = set(cls.__dataclass_fields__)
        if not isinstance(d, dict) or set(d) != names:
            have = set(d) if isinstance(d, dict) else set()
            raise ValueError('recovery parameters: missing %s, unknown %s'
                             % (sorted(names - have) or 'none', sorted(have - names) or 'none'))
        return cls(**d).check()

    def check(self):
        for name in ('blocked_time', 'stuck_window', 'stuck_distance', 'oscillation_window',
                     'loop_radius', 'loop_time', 'progress_distance', 'back_up_distance'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError('recovery %s must be > 0, got %r' % (name, v))
        if not (isinstance(self.rounds, int) and self.rounds >= 1):
            raise ValueError('recovery rounds must be an integer >= 1, got %r' % (self.rounds,))
        if not (math.isfinite(self.oscillation_angle) and 0.0 <= self.oscillation_angle < math.pi):
            raise ValueError('recovery oscillation_angle must lie in [0, pi) rad, got %r'
                             % (self.oscillation_angle,))
        if not (isinstance(self.oscillation_flips, int) and self.oscillation_flips >= 2):
            raise ValueError('recovery oscillation_flips must be an integer >= 2, got %r'
                             % (self.oscillation_flips,))
        if not 0.0 < self.wide_goal_weight <= 1.0:
            raise ValueError('recovery wide_goal_weight must lie in (0, 1], got %r'
                             % (self.wide_goal_weight,))
        if not (math.isfinite(self.rescan_angle) and 0.0 < abs(self.rescan_angle) <= math.pi):
            raise ValueError('recovery rescan_angle must lie in (0, pi] rad, got %r'
                             % (self.rescan_angle,))
        if set(self.budgets) != set(STEPS):
            raise ValueError('recovery budgets must name exactly %s, got %s'
                             % (', '.join(STEPS), ', '.join(sorted(self.budgets))))
        for name, v in self.budgets.items():
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError('recovery budget %s must be > 0 s, got %r' % (name, v))
        return self


@dataclass
class Command:
    """What the navigator does on this map. mode DRIVE: the chooser's direction with
    `exclude_side` (+1 left of the goal, -1 right, 0 none) and `goal_weight`; TURN: turn in
    place to face `direction`; REVERSE: back up toward `direction` (the rear leads)."""
    mode: str = DRIVE
    direction: float = float('nan')
    exclude_side: int = 0
    goal_weight: float = 1.0
    step: str = ''                     # recovery step running, '' when none
    unreachable: str = ''              # set once the chain is exhausted


class RecoveryChain:

    def __init__(self, params=None):
        self.p = (params or RecoveryParams()).check()
        self.reset_mission()

    def reset_mission(self):
        self.step_index = -1            # last step started; -1: chain idle
        self.step = None                # running step name, None when driving normally
        self.step_start = None
        self.step_data = {}
        self.unreachable = ''
        self.best = None                # best goal distance since the chain started
        self.waypoint = None
        self.blocked_since = None
        self.path = deque()             # (t, x, y) every 0.2 m: evidence of troubles
        self.trail = deque(maxlen=500)  # (t, x, y) every 0.2 m: the way it came, for back_up
        self.sides = deque()            # (t, side) of the chosen direction vs the goal
        self.flips = deque()            # times of side swaps
        self.progress_at = None         # (t, distance) of the last progress
        self.history = []               # (t, trouble, step) for the log and the reason
        self._since_start = None        # [s] start of the window the stuck test may look at
        self.can_turn = True            # nothing within the footprint's turning circle

    # --- detection --------------------------------------------------------------------
    def _record(self, t, x, y):
        if not self.path or math.hypot(x - self.path[-1][1], y - self.path[-1][2]) > 0.2:
            self.path.append((t, x, y))
        if not self.trail or math.hypot(x - self.trail[-1][1], y - self.trail[-1][2]) > 0.2:
            self.trail.append((t, x, y))
        while len(self.path) > 2000:
            self.path.popleft()

    def _moved_within(self, t, x, y, window):
        """Farthest distance from (x, y) of the positions of the last `window` seconds, or
        None when the path does not cover that long yet."""
        if not self.path or t - self._since_start < window:
            return None
        far = 0.0
        for pt, px, py in reversed(self.path):
            far = max(far, math.hypot(px - x, py - y))
            if pt < t - window:
                break
        return far

    def _loop(self, t, x, y):
        for pt, px, py in self.path:
            if pt > t - self.p.loop_time:
                return False
            if math.hypot(px - x, py - y) < self.p.loop_radius and (
                    self.progress_at is None or self.progress_at[0] < pt):
                return True
        return False

    def _progress(self, t, waypoint, distance):
        if waypoint != self.waypoint:
            self.waypoint, self.best = waypoint, distance
            self.progress_at = (t, distance)
            return True
        if not math.isfinite(distance):
            return False
        if self.best is None or distance < self.best - self.p.progress_distance:
            self.best = distance
            self.progress_at = (t, distance)
            return True
        return False

    # --- the chain ----------------------------------------------------------------------
    def update(self, t, x, y, heading, goal, distance, waypoint, valid, direction,
               can_turn=True):
        """One map at sim time t [s]: position (x, y) [m] and heading [rad] from odom, goal
        direction [rad] and distance [m] (NaN if unknown), waypoint index, and the chooser's
        result (valid, direction [rad]) under the last command; can_turn: nothing within the
        footprint's turning circle (else rescan is skipped). Returns the Command."""
        self.can_turn = can_turn
        if self.unreachable:
            return Command(unreachable=self.unreachable)
        if self._since_start is None:
            self._since_start = t
        if self._progress(t, waypoint, distance):
            if self.step_index >= 0:
                self.history.append((t, 'progress', ''))
            self.step_index, self.step, self.step_data = -1, None, {}
            self.flips.clear()
            self.path.clear()
            self._since_start = t
        self._record(t, x, y)
        off = _wrap(direction - goal)
        if valid and self.step is None and abs(off) > self.p.oscillation_angle:
            side = 1 if off > 0 else -1
            if self.sides and self.sides[-1][1] != side:
                self.flips.append(t)
            self.sides.append((t, side))
        while self.flips and self.flips[0] < t - self.p.oscillation_window:
            self.flips.popleft()
        while self.sides and self.sides[0][0] < t - self.p.oscillation_window:
            self.sides.popleft()
        if self.step is not None:
            cmd = self._run_step(t, x, y, heading, goal, valid)
            if cmd is not None and cmd.mode != DRIVE:
                self.blocked_since = None   # turning or backing up on purpose
                return cmd
            if cmd is None:                 # the step ended: watch afresh from here
                self._since_start = t
                self.flips.clear()
                self._forget_path()
        else:
            cmd = None
        trouble = self._trouble(t, x, y, valid)
        if trouble is None:
            return cmd or Command()
        self.history.append((t, trouble, self.step or ''))
        self.blocked_since = None
        self.flips.clear()
        self._since_start = t
        cmd = self._next_step(t, x, y, heading, goal, trouble)
        self._forget_path()   # the next trouble needs new evidence (back_up took its target)
        return cmd

    def _forget_path(self):
        if self.path:
            last = self.path[-1]
            self.path.clear()
            self.path.append(last)

    def _trouble(self, t, x, y, valid):
        if not valid:
            if self.blocked_since is None:
                self.blocked_since = t
            if t - self.blocked_since >= self.p.blocked_time:
                return 'no admissible direction for %.0f s' % (t - self.blocked_since)
            return None
        self.blocked_since = None
        far = self._moved_within(t, x, y, self.p.stuck_window)
        if far is not None and far < self.p.stuck_distance:
            return 'moved %.2f m in %.0f s' % (far, self.p.stuck_window)
        if len(self.flips) >= self.p.oscillation_flips:
            return 'oscillating (%d side swaps in %.0f s)' % (len(self.flips),
                                                              self.p.oscillation_window)
        if self._loop(t, x, y):
            return 'looped back to where it was %.0f s before' % self.p.loop_time
        return None

    def _next_step(self, t, x, y, heading, goal, trouble):
        self.step_index += 1
        if self.step_index >= len(STEPS) * self.p.rounds:
            steps = ', '.join(STEPS)
            self.unreachable = ('unreachable: %s after the recovery chain (%s, %d x) without '
                                'progress' % (trouble, steps, self.p.rounds))
            return Command(unreachable=self.unreachable)
        self.step = STEPS[self.step_index % len(STEPS)]
        if self.step == 'rescan' and not self.can_turn:
            self.history.append((t, 'skipped: an obstacle within the turning circle', 'rescan'))
            return self._next_step(t, x, y, heading, goal, trouble)
        self.step_start = t
        self.path_at_start = len(self.path)
        side = self._tried_side()
        self.step_data = {'side': side}
        if self.step == 'rescan':
            # Turn toward the side the goal lies on (the robot looks where it wants to go).
            turn = math.copysign(abs(self.p.rescan_angle), _wrap(goal - heading) or 1.0)
            self.step_data.update(target=_wrap(heading + turn), turned=False)
        elif self.step == 'back_up':
            self.step_data.update(target=self._point_behind(x, y))
        self.history.append((t, 'step', self.step))
        cmd = self._run_step(t, x, y, heading, goal, True, fresh=True)
        if cmd is None:   # nothing to do (e.g. no path to back up along): the next one now
            return self._next_step(t, x, y, heading, goal, trouble)
        return cmd

    def _tried_side(self):
        total = sum(s for _, s in self.sides)
        return 1 if total >= 0 else -1

    def _point_behind(self, x, y):
        """The position on its path back_up_distance behind (the oldest if shorter)."""
        far = None
        for _, px, py in reversed(self.trail):
            far = (px, py)
            if math.hypot(px - x, py - y) >= self.p.back_up_distance:
                break
        return far

    def _run_step(self, t, x, y, heading, goal, valid, fresh=False):
        """Command of the running step, or None when it ended (drive normally again)."""
        d = self.step_data
        if t - self.step_start > self.p.budgets[self.step]:
            self.history.append((t, 'budget spent', self.step))
            self.step = None
            return None
        if self.step == 'rescan':
            if not d['turned'] and abs(_wrap(d['target'] - heading)) < 0.15:
                d['turned'], d['turned_at'] = True, t
            if d['turned'] and valid and not fresh and t > d['turned_at']:
                self.step = None        # a map after the turn shows a way on
                return None
            return Command(TURN, d['target'], step=self.step)
        if self.step == 'back_up':
            target = d['target']
            if target is None or math.hypot(target[0] - x, target[1] - y) < 0.3:
                self.step = None
                return None
            return Command(REVERSE, math.atan2(target[1] - y, target[0] - x), step=self.step)
        if self.step == 'other_side':
            return Command(DRIVE, exclude_side=d['side'], step=self.step)
        return Command(DRIVE, goal_weight=self.p.wide_goal_weight, step=self.step)
