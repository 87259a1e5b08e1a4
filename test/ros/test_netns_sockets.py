"""A connection of a bite process rides out an outage of the link (bite.ros.link.sockets).

Retransmitting within a second means many more tries in the same time, and Linux gives
a connection up after 15 of them: with the 1 s cap alone a 15 s outage ended it (the
sender's write failed with "Connection timed out", and the receiving side never heard).
bite keeps the kernel's patience with TCP_USER_TIMEOUT. Here a sender made in a tuned
process (as BITE.py's are) writes across test_netns's veth link, every packet crossing
it is dropped for 20 s (a radio out of range: the devices stay up), and then none: all
that was written arrives, in order, on the same connection. (With the sender's own device
down instead, `ip link set down`, the kernel ended the tuned connection after about 15 s
all the same: docs/failures.md says so.)
"""
import shutil
import subprocess
import sys
import time

import pytest

from rosprocs import wait_until
from test_netns import HOSTS, two_hosts, why_not

pytestmark = [pytest.mark.skipif(bool(why_not()), reason=why_not() or "namespaces work"),
              pytest.mark.skipif(shutil.which("nft") is None,
                                 reason="the outage needs nftables (nft), not installed")]

PORT = 7311
OUTAGE = 20.0        # seconds: longer than the 15 tries of a second the cap alone allows

RECEIVE = f"""
import socket
server = socket.socket()
server.bind(("{HOSTS['b']}", {PORT}))
server.listen(1)
conn, _ = server.accept()
got = b""
while True:
    data = conn.recv(65536)
    if not data:
        break
    got += data
print("received", len(got), got == bytes(i % 251 for i in range(len(got))), flush=True)
"""

SEND = f"""
import socket, sys, time
from bite.ros.link.sockets import tune_this_process
tune_this_process()
for attempt in range(100):
    sock = socket.socket()
    try:
        sock.connect(("{HOSTS['b']}", {PORT}))
        break
    except OSError:
        sock.close()
        time.sleep(0.1)
print("connected", flush=True)
data = bytes(i % 251 for i in range(100 * 350))
try:
    for i in range(350):               # 100 bytes every 0.1 s for 35 s
        sock.sendall(data[100 * i:100 * (i + 1)])
        time.sleep(0.1)
    sock.shutdown(socket.SHUT_WR)
    print("sent", len(data), flush=True)
    sock.recv(1)                        # until the receiver closed: all acknowledged
except OSError as error:
    print("failed", error, flush=True)
"""


def test_a_tuned_connection_rides_out_a_20_second_outage(tmp_path):
    with two_hosts() as hosts:
        logs = {name: open(tmp_path / f"{name}.log", "w+") for name in ("receive", "send")}
        receiver = hosts.run("b", [sys.executable, "-c", RECEIVE], tmp_path, logs["receive"])

        def text(name):
            logs[name].flush()
            return (tmp_path / f"{name}.log").read_text()
        sender = hosts.run("a", [sys.executable, "-c", SEND], tmp_path, logs["send"])
        assert wait_until(lambda: "connected" in text("send"), 30), text("send")
        hosts.lossy(100)
        time.sleep(OUTAGE)          # the outage itself
        hosts.clear_loss()
        for proc in (sender, receiver):
            try:
                proc.wait(timeout=120)
            except subprocess.TimeoutExpired:
                pass
        assert "sent 35000" in text("send"), text("send")
        assert "received 35000 True" in text("receive"), text("receive")
