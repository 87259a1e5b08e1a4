"""rospy and roslaunch without what they import and never use: less memory and start time.

A robot runs four or more rospy processes (BITE.py, one per behaviour and per pre-started
launcher, KnowledgeBase.py and the method services where a launch file starts them), so
whatever each imports for nothing is paid that many times per robot.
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
  A stand-in module (bite.ros.process.standin) takes its place until any of its names is used,
  then imports the real one and hands over to it.
- ssl, xml.dom.minidom, html, multiprocessing (about 1.6 MiB per process together):
  see DEFERRED. Each has a stand-in until its first use.
"""
import sys
import warnings

from bite.ros.process.standin import stand_in

# Imported at the top of modules that rospy imports, and used only in calls that no BITE
# process makes: http.client's HTTPS (ssl), package manifests' XML parser
# (xml.dom.minidom, for roslib's and rospkg's manifests: BITE.py, which reads them
# through roslaunch, imports it anyway), the HTML escaping of http.server's and
# xmlrpc.server's error pages and documentation (html), catkin_pkg's parallel search
# for packages (multiprocessing). Measured (Pss_Anon after importing bite.ros, rospy and
# bite.behavior, each imported before or not; 15.3 MiB with all four, 13.7 without):
# about 0.75, 0.35, 0.35 and 0.2 MiB per process.
DEFERRED = ("ssl", "xml.dom.minidom", "html", "multiprocessing")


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
        module = stand_in("catkin_pkg.condition")
    except ImportError:
        return
    if module is None:
        return

    def evaluate_condition(condition: object, context: object) -> object:
        return module.real().evaluate_condition(condition, context)

    # catkin_pkg.package takes this name at its import (`from .condition import ...`)
    module.evaluate_condition = evaluate_condition


def _defer_unused_imports() -> None:
    for name in DEFERRED:
        stand_in(name)


_import_genpy_without_numpy()
_import_distutils_without_setuptools()
_import_catkin_pkg_without_pyparsing()
_defer_unused_imports()
