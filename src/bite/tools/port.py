"""`bite_port <package dir>`: port a package written for the original BITE, in place.

It writes the two files a package copies from bite (`src/BehaviorBase.py`, a few lines
that import `bite.behavior`, and `src/BehaviorLauncher.py`, whose `BEHAVIORS` table it
fills from plan.xml's behaviour names and the classes the old launcher imported), keeping
a backup of each file it rewrites (`*.orig`). It changes no other file: it lists, with
file:line and the fix, what the user must still do or may want to know (Python 2 syntax,
`/` between integers in allocation code, the original's InformMsg and /bite/broadcast,
rospy.sleep in behaviours). `--check` only reports, and exits 1 when the package needs
porting (a file to rewrite, or something it cannot run with).
"""
from __future__ import annotations

import argparse
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tokenize
import xml.etree.ElementTree as ET
from typing import Dict, List, Optional, Sequence, Tuple

from bite.behaviors.load import registered
from bite.plan.model import ERROR, WARNING, Problem
from bite.tools.ownfiles import NotInstalled, program   # where bite's files to copy are
from bite.tools.scaffold import launcher_with   # bite's launcher with a package's BEHAVIORS
WRITTEN = ("BehaviorBase.py", "BehaviorLauncher.py")


def finding(path: str, line: int, what: str, fix: str, must: bool = False) -> Problem:
    """Something at file:line with its fix: an error when the package cannot run until
    it is fixed, a warning when it should be looked at."""
    return Problem(ERROR if must else WARNING, path, line, f"{what}; {fix}")


def plan_behaviors(plan_path: str) -> List[Tuple[str, int]]:
    """plan.xml's behaviour names, in order, with the line of each."""
    names: List[Tuple[str, int]] = []
    with open(plan_path, "rb") as handle:
        parser = ET.XMLPullParser(events=("end",))
        for number, line in enumerate(handle, start=1):
            parser.feed(line)
            for _event, element in parser.read_events():
                if element.tag == "behaviorName" and (element.text or "").strip():
                    name = element.text.strip()
                    if name not in [n for n, _l in names]:
                        names.append((name, number))
    return names


def _text(path: str) -> Optional[str]:
    """A file's text (undecodable bytes replaced), or None when it cannot be read."""
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            return handle.read()
    except OSError:
        return None


def _classes(path: str) -> List[str]:
    text = _text(path) or ""
    return re.findall(r"^class\s+(\w+)\s*[(:]", text, flags=re.MULTILINE)


def _imported_modules(launcher: str) -> List[str]:
    """The modules an old launcher imports (`from m import ...`, `import m`)."""
    text = _text(launcher) or ""
    found = re.findall(r"^\s*from\s+([\w.]+)\s+import", text, flags=re.MULTILINE)
    found += re.findall(r"^\s*import\s+([\w.]+)", text, flags=re.MULTILINE)
    return [m for m in dict.fromkeys(found) if m != "BehaviorBase"]


def registry(package: str, behaviors: Sequence[Tuple[str, int]]
             ) -> Tuple[Dict[str, str], List[Problem]]:
    """BEHAVIORS for the package: each behaviour's class, looked up first in the modules
    the old launcher imported, then in every module of src/."""
    src = os.path.join(package, "src")
    modules = [m for m in _imported_modules(os.path.join(src, "BehaviorLauncher.py"))
               if os.path.exists(os.path.join(src, *m.split(".")) + ".py")]
    others = sorted(f[:-3] for f in os.listdir(src) if f.endswith(".py") and
                    f not in WRITTEN and f[:-3] not in modules) if os.path.isdir(src) else []
    defined: Dict[str, str] = {}
    for module in modules + others:
        for cls in _classes(os.path.join(src, *module.split(".")) + ".py"):
            defined.setdefault(cls, module)
    table, findings = {}, []
    for name, line in behaviors:
        if name in defined:
            table[name] = f"{defined[name]}:{name}"
        else:
            findings.append(finding("plan.xml", line, f"behaviour '{name}' has no class "
                                    f"'{name}' in src/", "add it to BEHAVIORS in "
                                    "src/BehaviorLauncher.py by hand (\"name\": "
                                    "\"module:Class\")", must=True))
    return table, findings


def _python2(path: str, text: str) -> Optional[Problem]:
    try:
        compile(text, path, "exec")
    except SyntaxError as error:
        return finding(path, error.lineno or 1, f"not Python 3 ({error.msg})",
                       "convert the file to Python 3 (print(...), except E as e, ...)",
                       must=True)
    return None


def _divisions(path: str, text: str) -> List[Problem]:
    """`/` in code that serves Allocate/Vote: the original's Python 2 integer division."""
    found = []
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, SyntaxError):
        return found
    for token in tokens:
        if token.type == tokenize.OP and token.string == "/":
            found.append(finding(path, token.start[0], "'/' is true division in Python 3 "
                                 "(it was integer division between integers in Python 2)",
                                 "use '//' where a team is split by count"))
    return found


NOTES = (
    (re.compile(r"\bInformMsg\b"), "the original's InformMsg: bite's team channel is "
     "internal", "use self.update(key, value), or self.broadcast(to, key, value) for an "
     "INFORM to listed robots"),
    (re.compile(r"/bite/broadcast"), "the original's team topic /bite/broadcast is not "
     "used by bite (its team channel is /bite/team)", "use self.update or self.broadcast"),
)
SLEEP = re.compile(r"\brospy\.sleep\(")


def findings_in(package: str) -> List[Problem]:
    """What the user must still change (or may want to), file by file."""
    found: List[Problem] = []
    for folder, dirs, files in os.walk(package):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        for name in sorted(files):
            if not name.endswith(".py") or name in WRITTEN and \
                    os.path.basename(folder) == "src":
                continue
            path = os.path.join(folder, name)
            text = _text(path) or ""
            rel = os.path.relpath(path, package)
            old = _python2(rel, text)
            if old is not None:
                found.append(old)
            if re.search(r"\b(Allocate|Vote)(Response)?\b", text) and old is None:
                found += _divisions(rel, text)
            behaviours = "BehaviorBase" in text
            for number, line in enumerate(text.splitlines(), start=1):
                for pattern, what, fix in NOTES:
                    if pattern.search(line):
                        found.append(finding(rel, number, what, fix, must=True))
                if behaviours and SLEEP.search(line):
                    found.append(finding(rel, number, "rospy.sleep in a behaviour works "
                                         "(a stop still ends the process within a "
                                         "second)", "self.sleep(seconds) follows "
                                         "/bite/time_scale and returns False at once "
                                         "when stopped"))
    return found


def import_findings(package: str, table: Dict[str, str]) -> List[Problem]:
    """Each behaviour of `table` whose class the launcher could not load, with the file
    and line the error came from: its modules are imported as BehaviorLauncher.py
    imports them (bite.behaviors.load), without ROS, in a process of their own."""
    src = os.path.join(package, "src")
    if not table or not os.path.isdir(src):
        return []
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in sys.path if p and os.path.isdir(p)))
    try:
        done = subprocess.run([sys.executable, "-m", "bite.behaviors.load", src,
                               json.dumps(table)], capture_output=True, text=True,
                              timeout=120, env=env, cwd=src)
    except subprocess.TimeoutExpired:
        return [finding("src/BehaviorLauncher.py", 1, "importing the behaviours' modules "
                        "took over 120 s", "make their top level quick (no waiting at "
                        "import)", must=True)]
    found = []
    for line in done.stdout.splitlines():
        try:
            failure = json.loads(line)
        except ValueError:
            continue
        path = os.path.relpath(failure["file"], package) if failure["file"] else \
            "src/BehaviorLauncher.py"
        found.append(finding(path, failure["line"] or 1, f"behaviour '{failure['behavior']}' "
                             f"({failure['target']}) cannot be imported: {failure['error']}",
                             "fix this import; the launcher loads the module as this "
                             "check did", must=True))
    if done.returncode != 0 and not found:
        found.append(finding("src/BehaviorLauncher.py", 1, "the behaviours' modules could "
                             "not be imported: " + (done.stderr.strip().splitlines() or
                                                    ["no message"])[-1],
                             "fix what it names", must=True))
    return found


def port(package: str, check: bool) -> int:
    plan = os.path.join(package, "plan.xml")
    if not os.path.isfile(plan):
        print(f"bite_port: {package}: no plan.xml at the package root; give the folder "
              "of a BITE package", file=sys.stderr)
        return 2
    try:
        behaviors = plan_behaviors(plan)
    except ET.ParseError as error:
        print(f"bite_port: {plan}:{error.position[0]}: not well-formed XML ({error}); "
              "fix it, then run bite_port again", file=sys.stderr)
        return 2
    table, findings = registry(package, behaviors)
    wanted = {"BehaviorBase.py": _text(program("BehaviorBase.py")) or "",
              "BehaviorLauncher.py": launcher_with(table)}
    changes = []
    for name, text in wanted.items():
        path = os.path.join(package, "src", name)
        current = _text(path)
        if current == text:
            continue
        changes.append(f"src/{name}")
        if check:
            continue
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if current is not None:
            shutil.copy2(path, path + ".orig")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        if name == "BehaviorLauncher.py":
            os.chmod(path, 0o755)
    findings += findings_in(package)
    # the table the launcher has once ported: the one on disk unless --check would rewrite it
    launcher = os.path.join(package, "src", "BehaviorLauncher.py")
    written = None if check and "src/BehaviorLauncher.py" in changes or \
        not os.path.isfile(launcher) else registered(launcher)
    unreadable = {f.file for f in findings if f.severity == ERROR}   # e.g. Python 2
    findings += [f for f in import_findings(package, table if written is None else written)
                 if f.file not in unreadable]
    verb = "would rewrite" if check else "rewrote"
    for change in changes:
        backup = "" if check or not os.path.exists(os.path.join(package, change + ".orig")) \
            else f" (the old one is {change}.orig)"
        print(f"{verb} {change}{backup}")
    if changes:
        print(f"BEHAVIORS: {table}")
    for finding in findings:
        print(finding)
    print(f"bite_port: {len(changes)} file(s) {'to rewrite' if check else 'rewritten'}, "
          f"{len(findings)} thing(s) to look at" +
          ("" if findings else "; nothing else to change"))
    return 1 if check and (changes or any(f.severity == ERROR for f in findings)) else 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_port", description=__doc__.split("\n")[0])
    parser.add_argument("package", help="the package's folder (with plan.xml and src/)")
    parser.add_argument("--check", action="store_true",
                        help="only report; exit 1 when the package needs porting")
    args = parser.parse_args(argv)
    try:
        return port(os.path.abspath(args.package), args.check)
    except NotInstalled as error:
        print(f"bite_port: {error}", file=sys.stderr)
        return 2
