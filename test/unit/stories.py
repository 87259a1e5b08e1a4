"""Recorded simulation stories: what `bite_sim` prints for fixed seeds, kept line for line.

The engine's redesign must change no behaviour; these runs are how that is shown. Each
case is one `bite_sim` command line: the sample on 2 to 8 robots, lossy and duplicating
networks, kills, the healing tests' faults, TCP loss between two hosts, generated missions
on each test network, and inconsistent methods. What it prints
is the whole story (every robot's events with their virtual times, the team's message
count, the verdict); only the wall-clock figure of the last line is blanked.

    python3 test/unit/stories.py --record      # write test/unit/stories/*.txt anew
    python3 test/unit/stories.py --diff NAME   # a case's story now, against the record

A story that changes is a behaviour change: record again only with the commit that
explains it.
"""
from __future__ import annotations

import contextlib
import difflib
import io
import os
import re
import sys
from typing import Dict, List

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
STORIES = os.path.join(HERE, "stories")
WALL = re.compile(r" in \d+\.\d+ s real")


def _cases() -> Dict[str, List[str]]:
    cases: Dict[str, List[str]] = {}
    for robots in range(2, 9):
        for seed in (0, 1, 2):
            cases[f"sample-{robots}r-s{seed}"] = ["--robots", str(robots), "--seed", str(seed)]
    for robots in (3, 5):
        for seed in (0, 1):
            cases[f"lossy-{robots}r-s{seed}"] = ["--robots", str(robots), "--seed", str(seed),
                                                 "--drop", "0.1", "--duplicate", "0.1"]
    cases["lossy30-4r-s3"] = ["--robots", "4", "--seed", "3", "--drop", "0.3"]
    cases["kill-4r"] = ["--robots", "4", "--kill", "robot2@20"]
    cases["kill-first-5r"] = ["--robots", "5", "--seed", "1", "--kill", "robot1@15"]
    cases["kill-two-6r"] = ["--robots", "6", "--seed", "2", "--kill", "robot3@10",
                            "--kill", "robot4@40"]
    for seed in range(6):
        cases[f"faults-4r-f{seed}"] = ["--robots", "4", "--faults-seed", str(seed)]
    for seed in range(3):
        cases[f"faults-6r-f{seed}"] = ["--robots", "6", "--seed", "1", "--faults-seed",
                                       str(seed)]
    cases["tcp20-4r-s1"] = ["--robots", "4", "--seed", "1", "--tcp-loss", "0.2"]
    cases["tcp20-4r-s2"] = ["--robots", "4", "--seed", "2", "--tcp-loss", "0.2"]
    cases["tcp30-6r-s1"] = ["--robots", "6", "--seed", "1", "--tcp-loss", "0.3"]
    for mission in range(20):
        cases[f"mission-{mission}"] = ["--mission-seed", str(mission)]
    for mission in range(6):
        cases[f"mission-{mission}-lossy"] = ["--mission-seed", str(mission), "--net", "1",
                                             "--seed", "1"]
        cases[f"mission-{mission}-slow"] = ["--mission-seed", str(mission), "--net", "2",
                                            "--seed", "2"]
    for mission in range(4):
        cases[f"inconsistent-{mission}"] = ["--mission-seed", str(mission), "--inconsistent"]
    return cases


CASES = _cases()


def story(name: str) -> str:
    """What `bite_sim` prints for case `name` now (wall-clock figure blanked)."""
    from bite.tools.sim import main
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(CASES[name])
    return WALL.sub(" in - s real", out.getvalue()) + f"exit {code}\n"


def recorded(name: str) -> str:
    with open(os.path.join(STORIES, f"{name}.txt"), encoding="utf-8") as handle:
        return handle.read()


def record() -> None:
    os.makedirs(STORIES, exist_ok=True)
    for name in CASES:
        with open(os.path.join(STORIES, f"{name}.txt"), "w", encoding="utf-8") as handle:
            handle.write(story(name))
        print("recorded", name)


def diff(name: str) -> str:
    return "".join(difflib.unified_diff(recorded(name).splitlines(True),
                                        story(name).splitlines(True),
                                        f"{name} (recorded)", f"{name} (now)"))


if __name__ == "__main__":
    sys.path.insert(0, os.path.join(ROOT, "src"))
    if sys.argv[1:2] == ["--record"]:
        record()
    elif sys.argv[1:2] == ["--diff"]:
        for case in sys.argv[2:] or list(CASES):
            print(diff(case), end="")
    else:
        print(__doc__)
