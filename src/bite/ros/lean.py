"""rospy without numpy: about 11 MiB less per process and 85 ms less to start.

rospy imports genpy, whose message module imports numpy at once, only to accept numpy
scalars when it diagnoses a message that failed to serialize (genpy.message.check_type),
and goes on without it when numpy cannot be imported. A robot runs six or more rospy
processes (BITE.py, KnowledgeBase.py, the method services, one per behaviour), each of
which paid for numpy. This module makes numpy unimportable while genpy is imported, then
importable again, so a behaviour that uses numpy imports it as usual (and only it pays).
Imported by `bite.ros` before anything imports rospy; without effect once genpy is in.
"""
import sys


def _import_genpy_without_numpy() -> None:
    if "genpy" in sys.modules or "numpy" in sys.modules:
        return
    sys.modules["numpy"] = None   # type: ignore[assignment]  # `import numpy` fails now
    try:
        import genpy  # noqa: F401
    finally:
        if sys.modules.get("numpy", 0) is None:
            del sys.modules["numpy"]


_import_genpy_without_numpy()
