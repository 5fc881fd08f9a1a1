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
