"""OMPL's control-based planners (ompl.control RRT, KPIECE1, EST) driving navfw's robot models.

The engine they share is navfw.ompl.control_planner.ControlPlanner: a plan is a control sequence
found by propagating the run's robot through its own noise-free `step`.
"""

from __future__ import annotations

from navfw.ompl.control_planner import ControlPlanner


class ControlRRT(ControlPlanner):
    """OMPL control RRT: a tree of robot-model propagations (kinodynamic, not optimal)."""

    ompl_class = "RRT"


class ControlKPIECE1(ControlPlanner):
    """OMPL control KPIECE1: projection-grid exploration with robot-model propagations."""

    ompl_class = "KPIECE1"


class ControlEST(ControlPlanner):
    """OMPL control EST: expansive space trees with robot-model propagations."""

    ompl_class = "EST"
