"""The /diagnostics updater of every Python node: diagnostic_updater.Updater on its own timer.

The stock updater publishes once the clock has passed its last update plus the period, so after
the clock jumps back (a bag played with --loop) it stays silent until the clock is past the old
time again: never, in a loop shorter than the bag. This one starts over at such a jump, and its
timer ends quietly when the node shuts down while it is publishing (rospy closes the topics
before is_shutdown() turns true, so a publish in between raises).
"""
import diagnostic_updater
import rospy

UPDATE_PERIOD = 0.25  # [s] how often the period (~diagnostic_period, 1 s) is checked


class NodeDiagnostics(diagnostic_updater.Updater):

    def __init__(self, hardware_id='andabata'):
        super().__init__()
        self.setHardwareID(hardware_id)
        self.timer = rospy.Timer(rospy.Duration(UPDATE_PERIOD), self._on_timer, reset=True)

    def update(self):
        now = rospy.Time.now()
        if now < self.last_time:  # the clock went back: published now, the period from here
            self.last_time_period_checked = now
            self.force_update()
        else:
            super().update()

    def _on_timer(self, _event):
        try:
            self.update()
        except rospy.ROSException:
            if not rospy.core.is_shutdown_requested():
                raise
