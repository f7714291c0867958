"""navfw's bridge to OMPL, one concern a module.

discovery (import, planner classes, their setters), seeding (navfw seed -> OMPL seed),
logbridge (OMPL's log into Python logging), callbacks (validity, motion validator, terrain
objective), query (a Problem as SpaceInformation + ProblemDefinition, the stop condition),
readout (paths and planner graphs back into navfw values). OMPL itself is imported only inside
functions, so importing any of these (as `navfw list` does) costs nothing.
"""

from navfw.lazy import exports as _exports

#: The public base classes (the geometric and control OMPL planner base classes),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.ompl import OmplPlanner`.
_BASES = {
    "OmplPlanner": "navfw.ompl.planner",
    "OmplParams": "navfw.ompl.planner",
    "ControlPlanner": "navfw.ompl.control_planner",
    "ControlParams": "navfw.ompl.control_planner",
}


__getattr__ = _exports(__name__, _BASES)
