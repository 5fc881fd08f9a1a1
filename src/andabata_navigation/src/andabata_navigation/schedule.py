"""Task schedule of the paper (Fig. 6, eq. 12): three maps per classified 3D scan.

Map 0 is due when the classified scan arrives, map 1 a delay t_d after map 0 was built, map 2
t_d after map 1; each is built at the robot's position at that moment. A newer scan replaces
whatever maps of an older scan are still pending. Times are plain seconds (ROS time in the node).
"""


class MapSchedule:

    def __init__(self, t_d=0.95, maps_per_scan=3):
        if not t_d >= 0.0:
            raise ValueError('t_d must be >= 0 s, got %r' % (t_d,))
        if maps_per_scan < 1:
            raise ValueError('maps_per_scan must be >= 1, got %r' % (maps_per_scan,))
        self.t_d = float(t_d)
        self.maps_per_scan = int(maps_per_scan)
        self.scan = None          # the scan whose maps are pending (any object)
        self.next_index = None    # index of the next map of that scan, None when none pending
        self.next_time = None     # [s] when it is due

    def new_scan(self, scan, now):
        """A classified scan arrived at now: its map 0 is due at once."""
        self.scan = scan
        self.next_index = 0
        self.next_time = float(now)

    def due(self, now):
        """(scan, map_index) when a map is due at time now, else None."""
        if self.next_index is None or now < self.next_time - 1e-9:  # float sums of t_d
            return None
        return self.scan, self.next_index

    def done(self, now):
        """The due map was built at now: schedule the next one t_d later, or none."""
        if self.next_index is None:
            return
        self.next_index += 1
        if self.next_index >= self.maps_per_scan:
            self.next_index = self.next_time = None
        else:
            self.next_time = float(now) + self.t_d
