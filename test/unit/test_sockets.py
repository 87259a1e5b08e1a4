"""The socket options bite sets on rospy's connections (bite.ros.link.sockets), on real
sockets of this kernel, and how the simulation models what they do (bite.sim.links)."""
import random
import socket
import struct

from bite.ros.link.sockets import (_REFUSED, RTO_MAX_MS, SYN_COUNT, TCP_RTO_MAX_MS,
                              TCP_THIN_LINEAR_TIMEOUTS, USER_TIMEOUT_MS, ConnectionTuner,
                              send_timeout, set_options, team_link, tune_this_process)
from bite.sim.links import LINUX_RTO_MAX, Links, NetConfig


class Connection:
    def __init__(self, sock):
        self.socket = sock


class Impl:
    def __init__(self):
        self.connections = []


class Publisher:
    def __init__(self):
        self.impl = Impl()


def option(sock, name):
    return struct.unpack("i", sock.getsockopt(socket.IPPROTO_TCP, name, 4))[0]


def test_every_tcp_socket_of_a_tuned_process_retransmits_within_a_second(monkeypatch):
    """Made, connected through socket.create_connection (as xmlrpc and rospy do), and
    accepted: each gets the options; a UDP socket is left alone."""
    monkeypatch.setattr(socket, "socket", socket.socket)   # put back after the test
    tune_this_process()
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    client = socket.create_connection(server.getsockname(), timeout=5)
    accepted, _ = server.accept()
    for sock in (server, client, accepted):
        assert option(sock, TCP_THIN_LINEAR_TIMEOUTS) == 1
        assert option(sock, socket.TCP_USER_TIMEOUT) == USER_TIMEOUT_MS
        if TCP_RTO_MAX_MS not in _REFUSED:          # Linux 6.15 and later
            assert option(sock, TCP_RTO_MAX_MS) == RTO_MAX_MS
    assert option(client, socket.TCP_SYNCNT) == SYN_COUNT
    udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for sock in (server, client, accepted, udp):
        sock.close()


def test_an_option_the_kernel_refuses_is_not_asked_again_and_the_rest_are_set():
    unknown = 250          # no such TCP option
    refused = set()
    sock = socket.socket()
    set_options(sock, [(socket.IPPROTO_TCP, unknown, struct.pack("i", 1))] +
                team_link()[:1], refused)
    assert refused == {unknown}
    assert option(sock, TCP_THIN_LINEAR_TIMEOUTS) == 1
    sock.close()


def test_each_new_connection_of_a_local_topic_gets_the_send_timeout_once():
    publisher, tuner = Publisher(), ConnectionTuner(send_timeout(1.5))
    sock = socket.socket()
    publisher.impl.connections.append(Connection(sock))
    publisher.impl.connections.append(Connection(None))   # not connected yet: skipped
    tuner.tune(publisher)

    def timeout(s):
        return struct.unpack("ll", s.getsockopt(socket.SOL_SOCKET, socket.SO_SNDTIMEO, 16))
    assert timeout(sock) == (1, 500000)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDTIMEO, struct.pack("ll", 0, 0))
    later = socket.socket()
    publisher.impl.connections.append(Connection(later))
    tuner.tune(publisher)
    assert timeout(sock) == (0, 0) and timeout(later) == (1, 500000)
    sock.close()
    later.close()


def worst_stall(net, loss=0.5, messages=20000):
    """The longest a message waited on a lossy simulated link, sent every 0.2 s."""
    links = Links(net, random.Random(7))
    links.lossy("a", "b", loss, 0.0, 1e9)
    return max(links.delays("a", "b", i * 0.2)[0] for i in range(messages))


def test_the_simulated_link_stalls_as_the_team_topic_is_tuned():
    """With linear timeouts and a 1 s most, ten losses in a row cost 0.2 * 7 + 0.4 +
    0.8 + 1 = 3.6 s; with Linux's defaults 0.2 * (2 ** 10 - 1) = 205 s."""
    tuned = worst_stall(NetConfig())
    older = worst_stall(NetConfig(rto_max=LINUX_RTO_MAX))
    default = worst_stall(NetConfig(linear_retries=0, rto_max=LINUX_RTO_MAX))
    assert tuned < 15.0 < older < default, (tuned, older, default)
