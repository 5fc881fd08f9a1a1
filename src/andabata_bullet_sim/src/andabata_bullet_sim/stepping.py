"""The simulator node's stepping loop (no rospy): steps the core, hands out each step's messages
and /clock, pauses, paces to the real-time factor and holds at the synchronous clock gate."""
import time

from andabata_bullet_sim import messages


class SteppingLoop:
    """sim: a SimulatorProcess; pacer: a wall_time.Pacer; gate: the ClockGate of synchronous
    mode, None otherwise; publish(topic, msg) sends a message; labels: publish scan labels."""

    def __init__(self, sim, pacer, gate, publish, labels):
        self.sim, self.pacer, self.gate, self.publish = sim, pacer, gate, publish
        self.labels = labels
        self.paused = False
        # /clock every few physics steps: each message wakes the timers of every node.
        self.clock_every = int(round(sim.rate / sim.cfg['clock']['rate']))
        self.clock_sent = None  # sim time [s] last published on /clock

    def publish_clock(self):
        """/clock at the simulator's time, unless it was published at that time already."""
        if self.sim.time != self.clock_sent:
            self.clock_sent = self.sim.time
            self.publish('/clock', messages.to_clock(self.sim.time))

    def run(self, stopped, warn):
        """Steps until stopped(); warn(text) when a hold of the gate timed out."""
        self.pacer.restart(self.sim.time)
        while not stopped():
            if self.paused:
                self.publish_clock()  # the stack sees the time it stopped at
                time.sleep(0.01)
                self.pacer.restart(self.sim.time)
                continue
            out = self.sim.step(until=self.gate.until() if self.gate else None)
            if self.sim.k % self.clock_every == 0:
                self.publish_clock()
            for topic, msg in messages.to_messages(self.sim.time, out, self.sim.cfg, self.labels):
                self.publish(topic, msg)
            if self.gate and self.gate.hold_after_step(out.get('scan'), self.sim.time,
                                                       self.publish_clock, stopped, warn):
                self.pacer.restart(self.sim.time)
            delay = self.pacer.delay(self.sim.time)
            if delay > 0:
                time.sleep(delay)
