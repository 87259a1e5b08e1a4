"""Finding the processes a run started by a marker in their arguments, as the tests and
benchmarks do for the nodes roslaunch puts in process groups of their own."""
import subprocess
import sys
import time

from bite.tools.procs import command_line, processes_naming


def test_a_process_is_found_by_a_marker_in_its_arguments_and_not_by_a_longer_one():
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)",
                              "--port", "11311"])
    try:
        # between fork and exec the child still shows this process's arguments
        deadline = time.monotonic() + 10.0
        while command_line(child.pid) != [sys.executable, "-c", "import time; time.sleep(60)",
                                          "--port", "11311"] and time.monotonic() < deadline:
            time.sleep(0.01)
        found = dict(processes_naming("--port 11311 "))
        assert child.pid in found and found[child.pid].endswith("--port 11311 ")
        assert child.pid not in dict(processes_naming("--port 1131 "))
        assert command_line(child.pid)[-2:] == ["--port", "11311"]
    finally:
        child.kill()
        child.wait()
    assert command_line(child.pid) is None, "an ended process has no command line"
    assert child.pid not in dict(processes_naming("--port 11311 "))
