"""rospy and roslaunch without what they import and never use: less memory and start time.

A robot runs five or more rospy processes (BITE.py, KnowledgeBase.py, the method services,
one per behaviour), so whatever each imports for nothing is paid five times per robot.
Imported by `bite.ros` before anything imports rospy or roslaunch; each step is without
effect once the module it guards is in.

- numpy (about 11 MiB and 85 ms per process): rospy imports genpy, whose message module
  imports numpy at once, only to accept numpy scalars when it diagnoses a message that
  failed to serialize (genpy.message.check_type), and goes on without it when numpy cannot
  be imported. numpy is made unimportable while genpy is imported, then importable again,
  so a behaviour that uses numpy imports it as usual (and only it pays).
- setuptools (about 10 MiB and 225 ms in BITE.py, the process that imports roslaunch):
  roslaunch imports rosclean, which only wants `distutils.spawn.find_executable`. Where
  setuptools is installed, its `distutils-precedence.pth` hook makes `import distutils`
  load setuptools' own copy, which imports setuptools and pkg_resources whole. The
  standard library's distutils (Python 3.11 and older) is imported instead, with the hook
  out of the way for that one import. Where the standard library has no distutils, the
  hook is left to do as before. A later `import setuptools` still works: setuptools
  replaces a distutils imported before it (with its own warning).
- pyparsing (about 3 MiB per process): rospy imports roslib, which imports catkin_pkg's
  package parser, which imports `catkin_pkg.condition` for one function,
  `evaluate_condition`, and that module imports pyparsing whole. Only a process that
  reads a package.xml with conditions calls it (BITE.py, once, finding BehaviorLauncher.py).
  A stand-in module takes its place until any of its names is used, then imports the real
  one and hands over to it.
"""
import importlib
import importlib.util
import sys
import types
import warnings


def _import_genpy_without_numpy() -> None:
    if "genpy" in sys.modules or "numpy" in sys.modules:
        return
    sys.modules["numpy"] = None   # type: ignore[assignment]  # `import numpy` fails now
    try:
        import genpy  # noqa: F401
    finally:
        if sys.modules.get("numpy", 0) is None:
            del sys.modules["numpy"]


def _import_distutils_without_setuptools() -> None:
    if "distutils" in sys.modules or "setuptools" in sys.modules:
        return
    hooks = [f for f in sys.meta_path if type(f).__name__ == "DistutilsMetaFinder"]
    if not hooks:
        return
    where = sys.meta_path.index(hooks[0])
    sys.meta_path.remove(hooks[0])
    try:
        with warnings.catch_warnings():
            # The standard library's distutils says it is deprecated when imported.
            warnings.simplefilter("ignore", DeprecationWarning)
            import distutils.spawn  # noqa: F401
    except ImportError:
        for name in [n for n in sys.modules if n == "distutils" or n.startswith("distutils.")]:
            del sys.modules[name]
    finally:
        sys.meta_path.insert(where, hooks[0])


def _import_catkin_pkg_without_pyparsing() -> None:
    if "catkin_pkg.condition" in sys.modules or "pyparsing" in sys.modules:
        return
    try:
        spec = importlib.util.find_spec("catkin_pkg.condition")
    except ImportError:
        return
    if spec is None:
        return
    stand_in = types.ModuleType("catkin_pkg.condition", "bite.ros.lean's stand-in: the real "
                                "module is imported at the first use of any of its names")

    def real() -> types.ModuleType:
        if sys.modules.get("catkin_pkg.condition") is stand_in:
            del sys.modules["catkin_pkg.condition"]
        module = importlib.import_module("catkin_pkg.condition")
        return module

    def evaluate_condition(condition: object, context: object) -> object:
        return real().evaluate_condition(condition, context)

    def __getattr__(name: str) -> object:  # noqa: N807 - a module's __getattr__ (PEP 562)
        if name.startswith("__"):
            # what the import system asks of any module (__path__, __file__, ...)
            raise AttributeError(name)
        return getattr(real(), name)

    stand_in.evaluate_condition = evaluate_condition  # type: ignore[attr-defined]
    stand_in.__getattr__ = __getattr__  # type: ignore[attr-defined]
    stand_in.__spec__ = spec
    sys.modules["catkin_pkg.condition"] = stand_in


_import_genpy_without_numpy()
_import_distutils_without_setuptools()
_import_catkin_pkg_without_pyparsing()
