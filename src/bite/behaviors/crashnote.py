"""What a behaviour process that crashed leaves for its robot: the exception, where, the log.

A behaviour's traceback goes to its own log file (one per process and try, under
ROS_HOME), where nobody looks while a mission hangs. So a process that ends with an
uncaught exception also writes a small note, named after its process id, into the folder
its BITE.py names in BITE_CRASH_DIR; BITE.py takes the note when it sees the exit and puts
the exception into the FAILURE event, rosout, the status and the mission's verdict. A
file, not a topic: an import that fails happens before the process has any ROS, and the
note must be there by the time the exit is seen. No rospy here: bite.sim.simulation writes notes
the same way for its in-process behaviours.
"""
from __future__ import annotations

import glob
import json
import os
import re
import shutil
import tempfile
import traceback
from dataclasses import dataclass
from typing import Optional

ENV = "BITE_CRASH_DIR"   # the folder a behaviour process writes its note into
LONGEST = 200            # characters of the exception kept (the whole is in the log)
PREFIX = "bite-crash-"   # the folders' names: PREFIX<robot>-<pid of its BITE.py>-<random>


@dataclass(frozen=True)
class CrashNote:
    """One crash: `error` is the traceback's last line ("Type: message", cut to LONGEST),
    `where` the method it came from (import, __init__, run, onReceive), `log` the file
    holding the whole traceback ("" when the output went to the screen)."""

    error: str
    where: str = ""
    log: str = ""

    def place(self) -> str:
        """Where it happened, as prose: " at import", " in run()", or ""."""
        return " at import" if self.where == "import" else \
            f" in {self.where}" if self.where else ""


def summary(error: BaseException) -> str:
    """The last line of `error`'s traceback, as Python prints it, cut to LONGEST."""
    line = traceback.format_exception_only(type(error), error)[-1].strip()
    return line if len(line) <= LONGEST else line[:LONGEST - 1] + "…"


def own_log() -> str:
    """The file this process's standard output goes to ("" for a terminal or a pipe):
    roslaunch's `<node>-stdout.log` when the node's output is `log`."""
    try:
        path = os.readlink("/proc/self/fd/1")
    except OSError:
        return ""
    return path if path.startswith("/") and os.path.isfile(path) else ""


def new_folder(robot: str, where: Optional[str] = None) -> str:
    """A new folder for `robot`'s notes, named after this process, in `where` (the
    system's temporary folder). A BITE.py removes its folder when it ends; one that was
    killed cannot, so the folders of processes that are gone are removed first (without
    this, every killed robot left one behind: 209 in /tmp after a day of tests)."""
    where = where or tempfile.gettempdir()
    for old in glob.glob(os.path.join(where, f"{PREFIX}*")):
        found = re.search(r"-(\d+)-[^-]*$", os.path.basename(old))
        if found and not _alive(int(found.group(1))):
            shutil.rmtree(old, ignore_errors=True)
    safe = re.sub(r"[^A-Za-z0-9_]", "_", robot)
    return tempfile.mkdtemp(prefix=f"{PREFIX}{safe}-{os.getpid()}-", dir=where)


def _alive(pid: int) -> bool:
    """Whether process `pid` exists (one of another user's counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def path_for(folder: str, pid: int) -> str:
    return os.path.join(folder, f"{pid}.crash")


def write(folder: str, note: CrashNote, pid: Optional[int] = None) -> None:
    """Leave `note` for the robot; nothing when no folder was named (a launcher run by
    hand) or it cannot be written (the exit code still tells the crash)."""
    if not folder:
        return
    path = path_for(folder, os.getpid() if pid is None else pid)
    try:
        with open(path + ".tmp", "w", encoding="utf-8") as handle:
            json.dump({"error": note.error, "where": note.where, "log": note.log}, handle)
        os.replace(path + ".tmp", path)         # whole or not at all
    except OSError:
        pass


def take(folder: str, pid: int) -> Optional[CrashNote]:
    """The note the process `pid` left, removed; None when it left none (it was killed,
    or ended with a non-zero code of its own)."""
    path = path_for(folder, pid)
    try:
        with open(path, encoding="utf-8") as handle:
            fields = json.load(handle)
        os.remove(path)
    except (OSError, ValueError):
        return None
    if not isinstance(fields, dict) or not isinstance(fields.get("error"), str):
        return None
    return CrashNote(fields["error"][:LONGEST], str(fields.get("where", "")),
                     str(fields.get("log", "")))
