"""BehaviorBase for your package's behaviours: copy this file into your package's src/.

`from BehaviorBase import BehaviorBase`, subclass it, override run(), onReceive() and/or
onTerminate(). The class and the machinery behind it live in the bite package
(`bite.behavior`, where its lifecycle is documented), so this copy never needs copying
again when bite is upgraded.
"""
from bite.behavior import BehaviorBase, launch  # noqa: F401  (launch: older launchers)
