"""A module that is imported at the first use of one of its names, not when imported.

bite.ros.process.lean puts these in `sys.modules` for modules that rospy's imports bring in at
their top and use only in calls no BITE process makes (ssl for HTTPS in http.client, the
XML parser of package manifests, ...). Each such module is code objects and tables in
every one of a robot's rospy processes, paid again per process: a stand-in holds none of
that until something uses it. The first use of any of its names imports the real module,
which takes the stand-in's place in `sys.modules`; from then on the stand-in forwards to
it, so a module that bound the stand-in at its own import (`import ssl`) sees the real one.

The standard library's `importlib.util.LazyLoader` does not fit here: on Python 3.11 the
import system's own checks on a module already in `sys.modules` (`import x` a second
time) touch its attributes, which loads it at once.

The import system asks a module for a few names of its own: `__path__` (to import a
submodule, and at every `from x import y`) is answered from the module's spec, so a
submodule imports without the package (it becomes an attribute of the stand-in, and of
the real package once that is imported); others that the stand-in lacks raise
AttributeError without importing anything, as they would for a module that lacks them.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys
import threading
import types
from typing import Any, Optional

_REAL = "_bite_stand_in_real"
_LOCK = "_bite_stand_in_lock"


class StandIn(types.ModuleType):
    """Stands for the module of the same name until one of its names is used."""

    def __init__(self, name: str, spec: Any) -> None:
        super().__init__(name, f"bite.ros.process.standin: {name} is imported at its first use")
        self.__dict__["__spec__"] = spec
        self.__dict__[_REAL] = None
        self.__dict__[_LOCK] = threading.RLock()

    def real(self) -> types.ModuleType:
        """The real module, imported now if it was not yet."""
        with self.__dict__[_LOCK]:
            module = self.__dict__[_REAL]
            if module is None:
                if sys.modules.get(self.__name__) is self:
                    del sys.modules[self.__name__]
                module = importlib.import_module(self.__name__)
                for name, value in self.__dict__.items():
                    # submodules the import system set on the stand-in before
                    if isinstance(value, types.ModuleType) and not hasattr(module, name):
                        setattr(module, name, value)
                self.__dict__[_REAL] = module
            return module

    def __getattr__(self, name: str) -> Any:
        if name == "__path__":
            # asked by every `from x import y` too: answered from the spec (a package's
            # submodules import from it), and missing for a module that is no package
            path = self.__spec__.submodule_search_locations
            if path is None:
                raise AttributeError(name)
            return list(path)
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.real(), name)

    def __setattr__(self, name: str, value: Any) -> None:
        super().__setattr__(name, value)
        module = self.__dict__[_REAL]
        if module is not None:
            setattr(module, name, value)


def stand_in(name: str) -> Optional[StandIn]:
    """Put a stand-in for module `name` in `sys.modules` (and on its parent package, as
    an import would) unless it is imported already or cannot be found."""
    if name in sys.modules:
        return None
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None:
        return None
    module = StandIn(name, spec)
    sys.modules[name] = module
    parent, _, child = name.rpartition(".")
    if parent:
        setattr(sys.modules[parent], child, module)
    return module
