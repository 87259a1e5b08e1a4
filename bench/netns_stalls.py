"""How late a team connection's messages arrive across a lossy link: `bench/netns_stalls.py`.

Root, not CI. test/ros/test_netns.py's two hosts (network namespaces joined by a veth
pair, nftables dropping the given share of the packets on the way into each host). For
each loss, one TCP connection per socket set-up below carries 100-byte messages from host a
to host b at 5 a second (a robot's team traffic: heartbeats, READYs, COMMITs) for
`--seconds`; the receiver notes how late each arrived (both ends read one clock). All
set-ups share the link at once, so they see the same loss:

- "Linux's defaults": what rospy leaves a connection with (a retransmission timeout
  that doubles at each loss in a row, up to 120 s);
- "linear timeouts": what bite.ros.link.sockets gets from a kernel older than 6.15 (the first
  6 retransmissions of a thin stream wait the least timeout, 0.2 s, each);
- "as bite sets them": bite.ros.link.sockets.team_link(), linear timeouts and retransmission
  timeouts capped at 1 s (Linux 6.15 and later).

Figures per set-up: the share that arrived by 20 s after the last was sent, and the
median, p90, p99 and worst lateness of those. `python3 bench/netns_stalls.py` writes
them into bench/results.json ("netns_stalls") and bench/RESULTS.md.
"""
from __future__ import annotations

import argparse
import json
import os
import select
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "test", "ros"))
sys.path.insert(0, os.path.join(ROOT, "src"))

from bite.ros.link import sockets  # noqa: E402
import test_netns as netns  # noqa: E402

SIZE, RATE, GRACE = 100, 5.0, 20.0
SETUPS = {"Linux's defaults": [],
          "linear timeouts": sockets.team_link()[:1],
          "as bite sets them": sockets.team_link()}
PORT = 7400


def tune(sock: socket.socket, setup: str) -> None:
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)   # as the team topic's
    for level, name, value in SETUPS[setup]:
        sock.setsockopt(level, name, value)


def receive(setup: str, host: str, port: int, seconds: float) -> None:
    """Host b's end: take one connection, print the lateness figures as JSON."""
    server = socket.socket()
    server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    server.bind((host, port))
    server.listen(1)
    conn, _ = server.accept()
    late: List[float] = []
    pending = b""
    stop = time.time() + seconds + GRACE
    while time.time() < stop:
        if not select.select([conn], [], [], 0.5)[0]:
            continue
        data = conn.recv(65536)
        if not data:
            break
        pending += data
        while len(pending) >= SIZE:
            (sent,) = struct.unpack("d", pending[:8])
            pending = pending[SIZE:]
            late.append(time.time() - sent)
    late.sort()
    count = len(late)

    def q(share: float) -> Optional[float]:
        return round(late[min(count - 1, int(count * share))], 3) if count else None
    print(json.dumps({"setup": setup, "arrived": count / (seconds * RATE), "p50": q(0.5),
                      "p90": q(0.9), "p99": q(0.99), "max": q(1.0)}), flush=True)


def send(setup: str, host: str, port: int, seconds: float) -> None:
    """Host a's end: connect (tuned before, as a publisher's accepted socket is tuned
    before its first message), then write a message every 1/RATE s."""
    sock = socket.socket()
    tune(sock, setup)
    deadline = time.time() + 60.0
    while True:
        try:
            sock.connect((host, port))
            break
        except OSError:
            if time.time() > deadline:
                raise
            sock.close()
            time.sleep(0.2)
            sock = socket.socket()
            tune(sock, setup)
    began = time.time()
    for index in range(int(seconds * RATE)):
        time.sleep(max(0.0, began + index / RATE - time.time()))
        sock.sendall(struct.pack("d", time.time()) + b"x" * (SIZE - 8))
    time.sleep(GRACE)       # the receiver stops reading first
    sock.close()


def measure(percent: int, seconds: float) -> List[Dict[str, object]]:
    scratch = Path(tempfile.mkdtemp(prefix="bite_stalls_"))
    receivers = []
    with netns.two_hosts() as hosts:
        if percent:
            hosts.lossy(percent)
        b = netns.HOSTS["b"]
        for index, setup in enumerate(SETUPS):
            port = PORT + index
            out = open(scratch / f"{index}.json", "w")
            receivers.append((hosts.run("b", [sys.executable, __file__, "--probe",
                                              "receive", setup, b, str(port),
                                              str(seconds)], scratch, out), out))
        for index, setup in enumerate(SETUPS):
            hosts.run("a", [sys.executable, __file__, "--probe", "send", setup, b,
                            str(PORT + index), str(seconds)], scratch, subprocess.DEVNULL)
        rows = []
        for index, (proc, out) in enumerate(receivers):
            proc.wait(timeout=seconds + GRACE + 90)
            out.close()
            text = (scratch / f"{index}.json").read_text().strip().splitlines()
            rows.append(json.loads(text[-1]) if text else {"setup": list(SETUPS)[index]})
        hosts.stop_all()
    shutil.rmtree(scratch, ignore_errors=True)
    for row in rows:
        row.update(loss=percent, seconds=seconds,
                   date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()))
    return rows


def main(argv: Optional[List[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--probe"]:
        role, setup, host, port, seconds = argv[1:6]
        (receive if role == "receive" else send)(setup, host, int(port), float(seconds))
        return 0
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loss", type=int, action="append", help="percent (repeatable; "
                        "default 20 and 30)")
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--no-save", action="store_true")
    args = parser.parse_args(argv)
    why = netns.why_not()
    if why or not shutil.which("nft"):
        print(f"netns_stalls: cannot run here: {why or 'no nft (nftables)'}", file=sys.stderr)
        return 2
    rows = [row for percent in (args.loss or [20, 30]) for row in measure(percent, args.seconds)]
    for row in rows:
        print(row, flush=True)
    if not args.no_save:
        sys.path.insert(0, HERE)
        from results import save_rows
        save_rows("netns_stalls", rows, ("loss", "setup"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
