"""How a behaviour's class is found from BehaviorLauncher.py's BEHAVIORS, and what stops it.

BEHAVIORS maps a behaviorName to "module:Class", the module next to the launcher. A
package's modules import the base class as they were written: `from BehaviorBase import
BehaviorBase` (the original's style), or `from .BehaviorBase import BehaviorBase`, which is
what 2to3's import fixer makes of it because BehaviorBase.py sits next to the file. A
module loaded as a top-level module cannot import relatively, so a module of the
launcher's folder that does is loaded as a submodule of a package made for that folder
(FOLDER_PACKAGE), and is known under its plain name too: both forms find the same
classes. The launcher (bite.ros.behavior) and `bite_port --check` load through here, so
what the check says is what the launcher will do. No rospy here.
"""
from __future__ import annotations

import ast
import importlib
import importlib.machinery
import importlib.util
import os
import sys
import traceback
from typing import Dict, List, Mapping, Optional, Tuple

FOLDER_PACKAGE = "bite_launcher_folder"   # the package a launcher's folder is loaded as


def _relative(path: str) -> bool:
    """Whether the module file at `path` has a relative import anywhere."""
    try:
        with open(path, "rb") as handle:
            tree = ast.parse(handle.read(), path)
    except (OSError, SyntaxError, ValueError):
        return False                     # importing it says what is wrong, with its line
    return any(isinstance(node, ast.ImportFrom) and node.level > 0
               for node in ast.walk(tree))


def _folder_package(folder: str) -> None:
    """FOLDER_PACKAGE in sys.modules, its submodules searched for in `folder`."""
    if FOLDER_PACKAGE in sys.modules:
        return
    spec = importlib.machinery.ModuleSpec(FOLDER_PACKAGE, None, is_package=True)
    spec.submodule_search_locations = [folder]
    sys.modules[FOLDER_PACKAGE] = importlib.util.module_from_spec(spec)


def import_module(module: str, folder: str) -> object:
    """The module `module` of the launcher's `folder` (see the module docstring)."""
    path = os.path.join(folder, module + ".py")
    if "." in module or module in sys.modules or not _relative(path):
        return importlib.import_module(module)
    _folder_package(folder)
    loaded = importlib.import_module(f"{FOLDER_PACKAGE}.{module}")
    sys.modules[module] = loaded         # `import module` elsewhere finds this one
    return loaded


def load(registry: Mapping[str, str], name: str, folder: str) -> type:
    """The class registered for behaviour `name`; raises what its import raises, and
    AttributeError when the module has no such class."""
    module_name, _, class_name = registry[name].partition(":")
    module = import_module(module_name, folder)
    try:
        return getattr(module, class_name)
    except AttributeError:
        raise AttributeError(f"module '{module_name}' has no class '{class_name}' (the "
                             f"BEHAVIORS entry of '{name}')") from None


def registered(launcher: str) -> Optional[Dict[str, str]]:
    """BEHAVIORS as written in the launcher file (read, not run), or None when the file
    has no literal table of that name; OSError when it cannot be read."""
    with open(launcher, "rb") as handle:
        source = handle.read()
    try:
        tree = ast.parse(source, launcher)
    except (SyntaxError, ValueError):
        return None
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "BEHAVIORS" for t in node.targets):
            try:
                table = ast.literal_eval(node.value)
            except ValueError:
                return None
            if isinstance(table, dict) and all(
                    isinstance(k, str) and isinstance(v, str) for k, v in table.items()):
                return dict(table)
    return None


def where(error: BaseException, folder: str) -> Tuple[str, int]:
    """The file and line in `folder` that `error` came from: a syntax error's own, else
    the deepest frame of its traceback inside the folder ("", 0 when none is)."""
    if isinstance(error, SyntaxError) and error.filename:
        return error.filename, error.lineno or 1
    found: Tuple[str, int] = ("", 0)
    root = os.path.realpath(folder) + os.sep
    for frame in traceback.extract_tb(error.__traceback__):
        if os.path.realpath(frame.filename).startswith(root):
            found = (frame.filename, frame.lineno or 0)
    return found


def import_failures(registry: Mapping[str, str], folder: str
                    ) -> List[Tuple[str, BaseException]]:
    """Each behaviour of `registry` whose class cannot be loaded, with the error."""
    failures: List[Tuple[str, BaseException]] = []
    if folder not in sys.path:
        sys.path.append(folder)          # as the launcher does
    for name in registry:
        try:
            load(registry, name, folder)
        except Exception as error:       # noqa: BLE001 - each is reported
            failures.append((name, error))
    return failures


def main(argv: List[str]) -> int:
    """`python3 -m bite.behaviors.load FOLDER BEHAVIORS_JSON`: each failure as one JSON line
    (behaviour, error, file, line). bite_port runs it in a process of its own, so a
    package's modules run their top level there and nowhere else."""
    import contextlib
    import json
    folder, table = argv[0], json.loads(argv[1])
    with contextlib.redirect_stdout(sys.stderr):    # what the modules print at import
        failures = import_failures(table, folder)
    for name, error in failures:
        path, line = where(error, folder)
        print(json.dumps({"behavior": name, "target": table[name],
                          "error": traceback.format_exception_only(type(error), error)[-1]
                          .strip(), "file": path, "line": line}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
