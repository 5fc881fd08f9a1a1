"""When may the synchronous simulator run on? (no ROS inside; the sync_gate node wraps it)

The simulator holds its clock after every half turn of the scanner until a message arrives on
its sync topic. Holding right there for the map of the scan just completed deadlocks: the scan
assembler needs the TF a few milliseconds past the scan's last beam, which only comes once the
clock moves. The gate therefore releases the simulator whenever the stack has caught up with
every 3D scan it has assembled so far - every levelled cloud has its first traversability map.
The simulator then never runs more than one scan ahead of the maps (the paper's own pipelining:
scan k+1 is acquired while scan k is classified and mapped), whatever the machine's load.

A cloud that never gets a map (dropped downstream) is given up after `give_up` wall seconds so
one lost scan cannot stall the simulation for good.
"""


class SyncGate:

    def __init__(self, give_up=5.0, tolerance=1e-4):
        self.give_up = give_up       # [s] wall
        self.tolerance = tolerance   # [s] stamps equal within this
        self.pending = {}            # scan stamp -> wall time its cloud arrived
        self.mapped = []             # stamps of scans with a first map, newest last
        self.given_up = 0

    def _known(self, stamp, stamps):
        return any(abs(stamp - s) <= self.tolerance for s in stamps)

    def on_cloud(self, stamp, wall):
        """A levelled 3D scan with this stamp (start of acquisition) arrived."""
        if not self._known(stamp, self.mapped[-50:]):
            self.pending[stamp] = wall

    def on_map(self, scan_stamp):
        """The first map of the scan that started at scan_stamp arrived."""
        for s in [s for s in self.pending if abs(s - scan_stamp) <= self.tolerance]:
            del self.pending[s]
        self.mapped.append(scan_stamp)
        del self.mapped[:-100]

    def caught_up(self, wall):
        """True when the simulator may run on (giving up on clouds older than give_up)."""
        for s, arrived in list(self.pending.items()):
            if wall - arrived > self.give_up:
                del self.pending[s]
                self.given_up += 1
        return not self.pending


class PauseGate:
    """Deterministic variant: pause the simulator `delay` sim seconds after each half turn
    until that scan is classified (bullet_sim's ~pause service).

    Half turns are seen in joint_states (the laser_rotation angle passes a multiple of pi). The
    scan that ran from one half-turn end to the next must be classified (points/classified
    stamped with the earlier end, within `tolerance`) before the clock passes the later end +
    delay. The classified cloud then always reaches navigation at the same sim time, whatever
    the machine's load, and its first map follows on navigation's next (sim-time) timer tick -
    which is why the gate waits for the classified cloud and not for the map. `delay` only has
    to exceed the last beam's time plus one TF update so the scan can be assembled. Armed by the
    first classified cloud (start-up: the half turn the assembler woke up in is never
    published); a scan not classified within `give_up` wall seconds is let go.
    """

    def __init__(self, delay=0.1, tolerance=0.06, give_up=5.0):
        self.delay = delay            # [s] sim
        self.tolerance = tolerance    # [s] sim
        self.give_up = give_up        # [s] wall
        self.ends = []                # sim times of half-turn ends, oldest first
        self._turn = None
        self.mapped = []              # stamps of classified scans
        self.armed = False
        self.clock = None
        self._waiting = None          # (scan start, wall time the pause began)
        self.released = set()         # scan starts given up on or mapped
        self.given_up = 0

    def on_joint(self, t, angle):
        import math
        turn = math.floor(angle / math.pi)
        if self._turn is not None and turn != self._turn:
            self.ends.append(t)
            del self.ends[:-20]
        self._turn = turn

    def on_clock(self, t):
        self.clock = t

    def on_classified(self, scan_stamp):
        self.armed = True
        self.mapped.append(scan_stamp)
        del self.mapped[:-50]

    def _has_map(self, start):
        return any(abs(start - s) <= self.tolerance for s in self.mapped)

    def should_pause(self, wall):
        """True while the simulator must stand still."""
        if not self.armed or self.clock is None:
            return False
        for start, end in zip(self.ends[:-1], self.ends[1:]):
            if start in self.released or self.clock < end + self.delay:
                continue
            if self._has_map(start) or start < self.mapped[0] - self.tolerance:
                self.released.add(start)  # mapped, or older than the first map (start-up)
                continue
            if self._waiting is None or self._waiting[0] != start:
                self._waiting = (start, wall)
            if wall - self._waiting[1] > self.give_up:
                self.released.add(start)
                self.given_up += 1
                continue
            return True
        return False
