"""Nagle's algorithm off on a rospy publisher's connections, from the publisher's side.

rospy has no public way to do this: only a subscriber can ask for TCP_NODELAY, and rospy's own
/clock subscriber (in every node) does not. Nagle's algorithm holds each small message back
until the one before is acknowledged, and delayed ACKs made a node's /clock and joint_states
70-120 ms of wall time (0.5 s of sim time at 4x) later than its imu/data. So this one function
reaches into rospy's internals; test_tcp_nodelay.py fails when they change.
"""
import socket
import warnings

import rospy


def set_tcp_nodelay(publisher):
    """TCP_NODELAY on every subscriber socket of publisher (a rospy.Publisher): its
    `impl.connections` are TCPROS transports (`.socket`), wrapped in a QueuedConnection
    (`._connection`) when the publisher has a queue."""
    for c in publisher.impl.connections:
        c = getattr(c, '_connection', c)
        sock = getattr(c, 'socket', None)
        if sock is not None:
            try:
                sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            except OSError:  # closing already
                pass


class NoDelayListener(rospy.SubscribeListener):
    """The subscriber_listener of publishers (registered in `publishers`, by resolved name) that
    want Nagle's algorithm off on each new subscriber's socket."""

    def __init__(self):
        self.publishers = {}  # resolved topic name -> rospy.Publisher

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        pub = self.publishers.get(topic_name)
        if pub is not None:  # the new connection is among its connections
            set_tcp_nodelay(pub)


def advertise(topics, publish_queue):
    """{topic: rospy.Publisher} of (topic, type, queue size) with Nagle's algorithm off.

    publish_queue 0: no queues, publish() writes to the subscribers' sockets itself: no message
    is lost, and a subscriber that stops reading slows the publisher down. < 0: rospy's queue
    per connection of the topic's queue size (N > 0: N for all): a slow subscriber loses the
    oldest messages instead, but every message then costs a thread hand-off per connection,
    ~50 us of CPU (half the simulator's time in a mission)."""
    nodelay = NoDelayListener()
    pubs = {}
    for topic, msg_type, queue_size in topics:
        with warnings.catch_warnings():  # rospy warns of queue_size None, wanted with 0
            warnings.simplefilter('ignore', SyntaxWarning)
            pub = rospy.Publisher(topic, msg_type, subscriber_listener=nodelay,
                                  queue_size=queue_size if publish_queue < 0
                                  else (publish_queue or None))
        nodelay.publishers[pub.resolved_name] = pub
        pubs[topic] = pub
    return pubs
