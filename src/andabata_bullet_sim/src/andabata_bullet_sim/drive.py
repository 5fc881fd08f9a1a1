"""Skid-steer drive of Andabata: cmd_vel -> tread setpoints (paper eqs. 3-6) -> first-order treads.

Equations (1)-(2) give the equivalent differential drive, v = (v_l + v_r) / 2 and
w = (v_r - v_l) / (2 y_icr); (3)-(4) invert them; (5)-(6) scale both setpoints by the same
factor when a tread would exceed v_max, which keeps the turning radius v / w.
"""
import math
import threading
import time


def tread_setpoints(v_sp, w_sp, y_icr, v_max):
    """Return (v_left, v_right) [m/s] for a body setpoint (v_sp [m/s], w_sp [rad/s])."""
    e = (abs(v_sp) + y_icr * abs(w_sp)) / v_max
    if e > 1.0:
        v_sp /= e
        w_sp /= e
    return v_sp - y_icr * w_sp, v_sp + y_icr * w_sp


def body_velocity(v_left, v_right, y_icr):
    """Equations (1)-(2): (v [m/s], w [rad/s]) of the equivalent differential drive."""
    return 0.5 * (v_left + v_right), (v_right - v_left) / (2.0 * y_icr)


class FirstOrderTreads:
    """Tread speeds following their setpoints with one time constant (exact discretisation)."""

    def __init__(self, time_constant, dt):
        if time_constant < 0 or dt <= 0:
            raise ValueError('time constant must be >= 0 and dt > 0')
        self.alpha = 1.0 if time_constant == 0 else 1.0 - math.exp(-dt / time_constant)
        self.left = 0.0
        self.right = 0.0

    def step(self, sp_left, sp_right):
        self.left += self.alpha * (sp_left - self.left)
        self.right += self.alpha * (sp_right - self.right)
        return self.left, self.right

    def reset(self):
        self.left = self.right = 0.0


class CommandArbiter:
    """The motor driver's rule for cmd_vel from more than one node (a teleop left running beside
    the steering, a second stack): it cannot tell which is meant, so commands from two sources
    within `window` [s] of each other stop the robot until one source alone has commanded for
    `window`."""

    def __init__(self, window):
        if not window > 0.0:
            raise ValueError('cmd_conflict_window must be > 0 s, got %r' % (window,))
        self.window = float(window)
        self.newest = {}   # source -> time [s] of its newest command

    def on_command(self, t, source):
        """A command from `source` at time t [s]; the sorted sources in conflict, or [] when
        this one is to be obeyed. A clock that went back forgets what came after it."""
        self.newest = {s: ts for s, ts in self.newest.items() if 0.0 <= t - ts <= self.window}
        self.newest[source] = t
        return sorted(self.newest) if len(self.newest) > 1 else []


class MotorDriver:
    """cmd_vel as the motor driver takes it: commands from two sources stop the robot
    (CommandArbiter, `window` [s]), the core's command(v, w) stops it on a non-finite one
    (False); the warning of those comes at most every WARN_EVERY of wall time (clock).

    Each publisher's commands arrive on a thread of its own: the sim time (sim_time()) is read,
    the rule applied and the core commanded under one lock, else a command decided on an older
    time than another's would forget that one (CommandArbiter forgets what is newer than t),
    and a stop could reach the core before the command it overrules."""

    WARN_EVERY = 5.0  # [s] wall

    def __init__(self, window, command, sim_time, clock=time.monotonic):
        self.arbiter = CommandArbiter(window)
        self.command, self.sim_time, self.clock = command, sim_time, clock
        self.lock = threading.Lock()
        self.last_warn = 0.0  # wall time [s] of the last warning
        self.first = None     # the source that commanded first (the stack's steering)

    def answers_for_stack(self, source):
        """Whether `source` is the one that commanded first. Only its commands answer the
        synchronous clock gate: were a second publisher's counted too, the clock would run on
        while the steering lags, until the steering looked silent to the two-source rule and
        the other's commands were obeyed (fault_cmd_vel_flood at a load of 30)."""
        with self.lock:
            if self.first is None:
                self.first = source
            return source == self.first

    def on_command(self, source, v, w):
        """A cmd_vel (v [m/s], w [rad/s]) from `source`: (error, warning), the texts to log,
        each None when there is none."""
        with self.lock:
            conflict = self.arbiter.on_command(self.sim_time(), source)
            if conflict:
                self.command(0.0, 0.0)
                return ('cmd_vel from %d nodes within %g s (%s): the robot stops until one '
                        'alone commands it' % (len(conflict), self.arbiter.window,
                                               ', '.join(conflict)), None)
            if not self.command(v, w):
                now = self.clock()
                if now - self.last_warn > self.WARN_EVERY:
                    self.last_warn = now
                    return None, 'ignoring non-finite cmd_vel (%r, %r); robot stops' % (v, w)
            return None, None
