"""The node's sending thread (bite.ros.link.writer) on a real master: a subscriber that stops
reading costs its own connection, never the other subscribers' messages."""
import os
import queue
import signal
import subprocess
import sys
import threading
import time

PEER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "writer_peer.py")


class Lines:
    """What a peer prints, read by a thread so that waiting for a line has a deadline."""

    def __init__(self, process: subprocess.Popen) -> None:
        self.lines: "queue.Queue[str]" = queue.Queue()
        threading.Thread(target=self._read, args=(process,), daemon=True).start()

    def _read(self, process: subprocess.Popen) -> None:
        for line in process.stdout:
            self.lines.put(line.strip())

    def first(self, prefix: str, deadline: float) -> str:
        """The first line starting with `prefix`, or "" at the deadline."""
        while True:
            try:
                line = self.lines.get(timeout=max(0.0, deadline - time.time()))
            except queue.Empty:
                return ""
            if line.startswith(prefix):
                return line


def test_a_stalled_subscriber_is_dropped_and_the_others_get_everything(free_port):
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port}")
    procs = []

    def start(*args: str) -> subprocess.Popen:
        proc = subprocess.Popen([sys.executable, *args], env=env, text=True,
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL)
        procs.append(proc)
        return proc

    master = subprocess.Popen(["rosmaster", "--core", "-p", str(free_port)], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        live = start(PEER, "sub")
        stalled = start(PEER, "sub")
        # 3000 messages of 10 kB: far more than the stalled one's socket buffers hold
        pub = start(PEER, "pub", "3000", "10000")
        deadline = time.time() + 60
        pub_lines, live_lines = Lines(pub), Lines(live)
        assert pub_lines.first("ready", deadline) == "ready 2"
        stalled.send_signal(signal.SIGSTOP)      # alive, connected, never reads again
        pub.stdin.write("go\n")
        pub.stdin.flush()
        assert live_lines.first("got last", deadline) == "got last after 3000", \
            "the reading subscriber got every message despite the stalled one"
        assert pub_lines.first("flushed", deadline) == "flushed True connections 1", \
            "the stalled subscriber's connection was dropped, the writer drained"
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.send_signal(signal.SIGCONT)
                proc.kill()
            proc.wait(timeout=30)
        master.terminate()
        master.wait(timeout=30)
