"""set_tcp_nodelay on rospy's own connection classes around real TCP sockets (no master): fails
when rospy renames what it reaches into."""
import socket
import types

import pytest
from rosgraph_msgs.msg import Clock
from rospy.impl.tcpros_base import TCPROSTransport
from rospy.impl.tcpros_pubsub import QueuedConnection, TCPROSTransportProtocol
from rospy.topics import _PublisherImpl

from andabata_bullet_sim.tcp_nodelay import set_tcp_nodelay


@pytest.fixture
def tcp_pairs():
    server = socket.socket()
    server.bind(('127.0.0.1', 0))
    server.listen(4)
    socks = []

    def pair():
        client = socket.create_connection(server.getsockname())
        accepted, _ = server.accept()
        socks.extend((client, accepted))
        return accepted
    yield pair
    for s in socks + [server]:
        s.close()


def nodelay(sock):
    return sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY)


def test_nodelay_on_plain_and_queued_connections(tcp_pairs):
    impl = _PublisherImpl('/clock', Clock)
    socks = []
    for queued in (False, True):
        transport = TCPROSTransport(TCPROSTransportProtocol('/clock', Clock), 'to_subscriber')
        transport.socket = tcp_pairs()
        socks.append(transport.socket)
        assert nodelay(transport.socket) == 0
        impl.connections.append(QueuedConnection(transport, 10) if queued else transport)
    set_tcp_nodelay(types.SimpleNamespace(impl=impl))
    assert [nodelay(s) for s in socks] == [1, 1]
