"""Fault schedule of the fault injector (ROS-free): what to do to which topic or node, when.

A schedule file holds a list of faults, whose times count from the first nonzero clock the
injector sees, or a mapping `{start_on: TOPIC, faults: [...]}`, whose times count from the first
nonzero command (geometry_msgs/Twist) on TOPIC, e.g. cmd_vel: from when the robot first drives,
however late the stack came up in sim time on a loaded machine. Each fault is a mapping with
`action` and a window in sim time [s] since that origin (`start`, `duration`):
- drop:    the topic's messages are not relayed (a silent driver);
- delay:   relayed `delay` seconds late (a slow driver or link);
- corrupt: relayed with `field` (a dotted path, e.g. `latitude`, `orientation.w`, `ranges`)
           set to `value` (a number, `nan`, `inf` or `-inf`; an array field is filled with it);
- offset:  relayed with `value` added to `field` (a GPS jump: latitude + 1.8e-4 deg = 20 m);
- rotate:  relayed with the quaternion `field` (e.g. `orientation`) turned by `value` degrees
           about the vertical (a compass that flips);
- flood:   a second publisher of geometry_msgs/Twist on `topic` (e.g. cmd_vel: a teleop left
           running), `rate` [Hz] of sim time, with `field` (e.g. `linear.x`) set to `value`;
- kill:    the node named `node` is killed once at `start` (no duration).
The faults of one topic apply in the order listed; a drop wins over everything else.
"""
import math
from dataclasses import dataclass

from scipy.spatial.transform import Rotation

MESSAGE_ACTIONS = ('drop', 'delay', 'corrupt', 'offset', 'rotate')
ACTIONS = MESSAGE_ACTIONS + ('flood', 'kill')


class ScheduleError(ValueError):
    """A schedule that must be refused; the message names the fault (1-based) and field."""


@dataclass(frozen=True)
class Fault:
    action: str
    start: float          # [s] sim time since the schedule's origin
    duration: float = 0.0  # [s]
    topic: str = ''
    node: str = ''
    delay: float = 0.0    # [s] delay only
    field: str = ''       # corrupt, offset and rotate
    value: float = 0.0    # corrupt, offset, rotate ([deg]) and flood
    rate: float = 0.0     # [Hz] flood only

    def active(self, t):
        return self.start <= t < self.start + self.duration


def _number(entry, key, what, minimum=None, special=False):
    value = entry.get(key)
    if special and isinstance(value, str) and value.lower() in ('nan', 'inf', '-inf'):
        return float(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScheduleError('%s: %s must be a finite number, got %r' % (what, key, value))
    if minimum is not None and value < minimum:
        raise ScheduleError('%s: %s must be >= %g, got %r' % (what, key, minimum, value))
    return float(value)


def load_schedule(data):
    """A loaded schedule file (a list of faults, or {start_on, faults}) -> FaultSchedule."""
    if not isinstance(data, dict):
        return FaultSchedule(parse_schedule(data))
    if set(data) != {'start_on', 'faults'}:
        raise ScheduleError('a fault schedule is a list of faults or a mapping of exactly '
                            '[faults, start_on], got keys %s' % sorted(data))
    if not isinstance(data['start_on'], str) or not data['start_on']:
        raise ScheduleError('start_on must be a topic name, got %r' % (data['start_on'],))
    return FaultSchedule(parse_schedule(data['faults']), start_on=data['start_on'])


def parse_schedule(data):
    """A loaded list of faults (mappings) -> list of Fault; raises ScheduleError."""
    if not isinstance(data, list):
        raise ScheduleError('a fault schedule is a list of faults, got %r' % (data,))
    keys = {'drop': {'topic', 'duration'}, 'delay': {'topic', 'duration', 'delay'},
            'corrupt': {'topic', 'duration', 'field', 'value'},
            'offset': {'topic', 'duration', 'field', 'value'},
            'rotate': {'topic', 'duration', 'field', 'value'},
            'flood': {'topic', 'duration', 'rate', 'field', 'value'}, 'kill': {'node'}}
    faults = []
    for k, entry in enumerate(data, start=1):
        what = 'fault %d' % k
        if not isinstance(entry, dict):
            raise ScheduleError('%s: expected a mapping, got %r' % (what, entry))
        action = entry.get('action')
        if action not in ACTIONS:
            raise ScheduleError('%s: action %r is not one of %s' % (what, action, ', '.join(ACTIONS)))
        needed = keys[action] | {'action', 'start'}
        if set(entry) != needed:
            raise ScheduleError('%s (%s): needs exactly %s, got %s'
                                % (what, action, sorted(needed), sorted(entry)))
        for name in ('topic', 'node', 'field'):
            if name in entry and (not isinstance(entry[name], str) or not entry[name]):
                raise ScheduleError('%s: %s must be a non-empty string, got %r'
                                    % (what, name, entry[name]))
        fields = {n: entry[n] for n in ('topic', 'node', 'field') if n in entry}
        fields['start'] = _number(entry, 'start', what, 0.0)
        if 'duration' in entry:
            fields['duration'] = _number(entry, 'duration', what, 0.0)
        if 'delay' in entry:
            fields['delay'] = _number(entry, 'delay', what, 0.0)
        if 'rate' in entry:
            fields['rate'] = _number(entry, 'rate', what, 0.0)
            if fields['rate'] == 0.0:
                raise ScheduleError('%s: rate must be > 0 Hz' % what)
        if 'value' in entry:
            fields['value'] = _number(entry, 'value', what, special=(action == 'corrupt'))
        faults.append(Fault(action=action, **fields))
    return faults


def is_motion(twist):
    """Whether a geometry_msgs/Twist (or any object like it) commands any motion (NaN: no)."""
    return any(abs(getattr(part, axis)) > 0.0 for part in (twist.linear, twist.angular)
               for axis in 'xyz')


class FaultSchedule:
    """The schedule's origin, which faults apply to a message now, and which kills are due."""

    def __init__(self, faults, start_on=''):
        self.faults = list(faults)
        self.start_on = start_on   # '': times count from the first nonzero clock
        self.origin = None         # [s] sim time the schedule's times count from
        self._killed = set()
        self._next_flood = {}   # fault index -> schedule time [s] of its next message

    def on_clock(self, now):
        """Sim time now [s]; the origin when the schedule counts from the clock."""
        if self.origin is None and not self.start_on and now > 0.0:
            self.origin = now

    def on_command(self, now, twist):
        """A command on start_on at sim time now [s]: the origin if it is the first motion."""
        if self.origin is None and self.start_on and now > 0.0 and is_motion(twist):
            self.origin = now

    def elapsed(self, now):
        """Schedule time [s] at sim time now; None before the origin."""
        return None if self.origin is None else now - self.origin

    def topics(self):
        return sorted({f.topic for f in self.faults if f.action in MESSAGE_ACTIONS})

    def for_message(self, topic, t):
        """The message faults active on `topic` at t [s]; [drop] alone when one drops."""
        active = [f for f in self.faults
                  if f.action in MESSAGE_ACTIONS and f.topic == topic and f.active(t)]
        drops = [f for f in active if f.action == 'drop']
        return drops[:1] or active

    def flood_topics(self):
        return sorted({f.topic for f in self.faults if f.action == 'flood'})

    def due_floods(self, t):
        """The floods that publish a message at t [s] (each at most once per 1 / rate)."""
        due = []
        for k, f in enumerate(self.faults):
            if f.action == 'flood' and f.active(t) and t >= self._next_flood.get(k, f.start):
                self._next_flood[k] = t + 1.0 / f.rate
                due.append(f)
        return due

    def due_kills(self, t):
        """Kills whose time has come and that were not done yet (each is returned once)."""
        due = [f for k, f in enumerate(self.faults)
               if f.action == 'kill' and f.start <= t and k not in self._killed]
        self._killed.update(k for k, f in enumerate(self.faults) if f in due)
        return due


def _resolve(msg, path):
    """The object holding the last attribute of a dotted path, and that attribute's name."""
    *parents, name = path.split('.')
    obj = msg
    for p in parents:
        obj = getattr(obj, p)
    if not hasattr(obj, name):
        raise AttributeError('%s has no field %r' % (type(msg).__name__, path))
    return obj, name


def rotate_about_vertical(q, degrees):
    """Turns a quaternion (an object with x, y, z, w) in place by `degrees` about the z axis of
    the frame it is expressed in: Rz * q."""
    turned = (Rotation.from_euler('z', degrees, degrees=True)
              * Rotation.from_quat((q.x, q.y, q.z, q.w)))
    q.x, q.y, q.z, q.w = (float(c) for c in turned.as_quat())


def apply_fault(msg, fault):
    """Corrupt (or flood: set), offset or rotate one field of msg in place (a genpy message or
    any object). Arrays (list, tuple) are filled with `value`, or `value` is added to every
    element."""
    obj, name = _resolve(msg, fault.field)
    old = getattr(obj, name)
    if fault.action == 'rotate':
        if not all(isinstance(getattr(old, a, None), float) for a in 'xyzw'):
            raise AttributeError('%s.%s is not a quaternion' % (type(msg).__name__, fault.field))
        rotate_about_vertical(old, fault.value)
        return
    if isinstance(old, (list, tuple)):
        new = [v + fault.value if fault.action == 'offset' else fault.value for v in old]
        setattr(obj, name, type(old)(new))
    elif isinstance(old, bool) or not isinstance(old, (int, float)):
        raise AttributeError('%s.%s is not a number or an array of numbers'
                             % (type(msg).__name__, fault.field))
    else:
        setattr(obj, name, old + fault.value if fault.action == 'offset' else fault.value)
