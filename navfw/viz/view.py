"""What a picture of a run shows, read from its result (live or saved): one path for both.

`view_of(data)` takes a result's JSON form (`RunResult.to_dict()`, or a loaded result.json)
and gives the RunView that `navfw.viz.plotting.plot_view` and `navfw.viz.animation.animate`
draw. A result carries its world drawing and its plans' search drawings (schema 2), so no
plugin is needed; for a schema-1 file the world is rebuilt from the recorded inputs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from navfw import errors
from navfw.types import Plan, WorldDrawing


@dataclass
class RunView:
    """What an animation (or a redraw) shows of a run; built from a live result or a result.json."""

    world: Any                     # a WorldDrawing
    start: tuple[float, float]
    goal: tuple[float, float]
    plan_path: np.ndarray
    trajectory: np.ndarray         # (N, 4): t, x, y, theta
    tree_edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2, 2)))
    replan_paths: list[np.ndarray] = field(default_factory=list)
    replan_trees: list[np.ndarray] = field(default_factory=list)   # each replan's tree (E, 2, 2)
    replan_log: list[dict[str, Any]] = field(default_factory=list)
    waypoint_log: list[list[float]] = field(default_factory=list)
    footprint: float = 0.0          # the footprint's bounding radius (grown outlines)
    title: str = ""
    bounds: tuple[float, float, float, float] | None = None   # xmin, xmax, ymin, ymax
    expanded: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))  # the plan's expanded
    plan: Plan | None = None        # the initial plan (status, cost, drawing)
    replans: list[Plan] = field(default_factory=list)
    estimates: np.ndarray | None = None
    snapshots: list[tuple[float, np.ndarray]] = field(default_factory=list)
    jumps: tuple[float, ...] = ()   # times of perturbations (the drawn trajectory breaks there)
    robot_footprint: Any = None     # the driven robot's Footprint (drawn along plan and drive)
    collision: dict[str, float] | None = None   # {"x", "y", "t"} where a collision run ended
    status: str = ""                # how the run ended (an animation shows it on its last frame)
    #: The planner's own path when a smoother replaced it (drawn thin and dashed), else None.
    raw_path: np.ndarray | None = None
    smoother: str = ""



def view_of(data: dict[str, Any], where: str = "result") -> RunView:
    """The RunView of a result's JSON form; BadInput naming `where` when it is malformed."""
    field = "inputs"
    try:  # `field` names what was being read when a malformed file fails
        inputs = data["inputs"]
        field = "plan"
        plan = Plan.from_dict(data["plan"])
        field = "replan_plans"
        replans = [Plan.from_dict(p) for p in data.get("replan_plans") or []]
        from navfw.parsing import recorded_pose
        field = "inputs"
        start, goal = recorded_pose(inputs["start"]), recorded_pose(inputs["goal"])
        field = "trajectory"
        trajectory = np.asarray(data.get("trajectory") or [], dtype=float)
        if trajectory.size and (trajectory.ndim != 2 or trajectory.shape[1] != 4):
            raise ValueError("expected rows of [t, x, y, theta]")
        trajectory = trajectory.reshape(-1, 4)
        field = "estimates"
        estimates = data.get("estimates")
        estimates = None if estimates is None else np.asarray(estimates, dtype=float).reshape(-1, 4)
        field = "snapshots"
        snapshots = [(float(s["t"]), np.asarray(s["points"], dtype=float).reshape(-1, 2))
                     for s in data.get("snapshots") or []]
        field = "events"
        jumps = tuple(float(e["t"]) for e in data.get("events") or [] if e.get("kind") == "perturb")
        field = "footprint"
        recorded = recorded_footprint(data)          # parsed once for the whole view
        footprint = (recorded.bounding_radius if recorded is not None
                     else _schema1_radius(data))
        robot_footprint = None
        if inputs.get("robot"):
            robot_footprint = recorded if recorded is not None else _schema1_footprint(data)
        field = "smoothing"
        smoothing = data.get("smoothing")
        raw_path = (np.asarray(smoothing["raw_path"], dtype=float)[:, :2].reshape(-1, 2)
                    if smoothing and smoothing.get("applied") else None)
        field = "collision"
        collision = data.get("collision")
        if collision is not None:
            collision = {"x": float(collision["x"]), "y": float(collision["y"]),
                         "t": float(collision["t"])}
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
        raise errors.BadInput(f"{where}: malformed result.json: field {field!r}: "
                              f"{type(exc).__name__}: {exc}") from None
    world = world_drawing_of(data, where)
    grid = world.grid
    bounds = grid.bounds.as_tuple() if grid is not None else None
    return RunView(
        world=world, start=start, goal=goal, plan_path=plan.path[:, :2].reshape(-1, 2),
        trajectory=trajectory, tree_edges=plan.drawing.edges,
        replan_paths=[r.path[:, :2].reshape(-1, 2) for r in replans],
        replan_trees=[r.drawing.edges for r in replans],
        replan_log=list(data.get("replan_log") or []),
        waypoint_log=list(data.get("waypoint_log") or []),
        footprint=footprint, title=title_of(inputs, data.get("status", "")), bounds=bounds,
        status=str(data.get("status", "")),
        expanded=plan.drawing.expanded, plan=plan, replans=replans, estimates=estimates,
        snapshots=snapshots, jumps=jumps, robot_footprint=robot_footprint, collision=collision,
        raw_path=raw_path, smoother=(smoothing or {}).get("smoother", ""))


def recorded_footprint(data: dict[str, Any]) -> Any:
    """The result's recorded `footprint` text, parsed (None when it records none: schema 1)."""
    text = data.get("footprint")
    if not text:
        return None
    from navfw.footprint import parse_footprint
    return parse_footprint(text)


def footprint_radius(data: dict[str, Any]) -> float:
    """The recorded footprint's bounding radius (schema 1: the robot's radius parameter)."""
    recorded = recorded_footprint(data)
    return recorded.bounding_radius if recorded is not None else _schema1_radius(data)


def robot_footprint_of(data: dict[str, Any]) -> Any:
    """The recorded robot's Footprint (schema 1: from its parameters)."""
    recorded = recorded_footprint(data)
    return recorded if recorded is not None else _schema1_footprint(data)


def _schema1_radius(data: dict[str, Any]) -> float:
    """A schema-1 result's footprint radius: its robot's `radius` parameter (0 without one)."""
    robot = (data.get("inputs") or {}).get("robot") or {}
    return float((robot.get("params") or {}).get("radius", 0.0) or 0.0)


def _schema1_footprint(data: dict[str, Any]) -> Any:
    """A schema-1 result's robot footprint, from its recorded parameters."""
    from navfw.viz.poses import footprint_of_inputs
    return footprint_of_inputs(data.get("inputs") or {})


def world_drawing_of(data: dict[str, Any], where: str = "result") -> WorldDrawing:
    """The recorded world drawing; for a schema-1 result, the world rebuilt from its inputs."""
    recorded = data.get("world_drawing")
    if recorded is not None:
        try:
            return WorldDrawing.from_dict(recorded)
        except (KeyError, TypeError, ValueError) as exc:
            raise errors.BadInput(f"{where}: malformed world_drawing ({exc})") from None
    return world_of(data.get("inputs") or {}, where).drawing()


def world_of(inputs: dict[str, Any], where: str):
    """The recorded world, rebuilt with every recorded parameter (schema-1 results)."""
    from navfw import registry

    try:
        world = inputs["world"]
        return registry.create("world", world["name"], **dict(world.get("params") or {}))
    except (KeyError, TypeError) as exc:
        raise errors.BadInput(f"{where}: its inputs do not name a world ({exc})") from None


def title_of(inputs: dict[str, Any], status: str) -> str:
    """A run picture's title: the planner (as planner_name_of names it), the world and its case,
    and how the run ended."""
    return (f"{planner_name_of(inputs['planner'])} on {world_name_of(inputs['world'])}"
            + (f" ({inputs['case']})" if inputs.get("case") else "") + f" - {status}")


def world_name_of(world: dict[str, Any]) -> str:
    """A recorded world by name, with the file it was read from ("scene door.toml"): every
    scene, map or drawing is otherwise just "scene", "rosmap", "svg"."""
    name = str(world["name"])
    params = world.get("params") or {}
    file = params.get("file") or params.get("yaml")      # rosmap's map is its YAML file
    if isinstance(file, str) and file:
        name += f" {Path(file).name}"
    return name


def planner_name_of(planner: dict[str, Any]) -> str:
    """What a recorded planner ran, by name: the generic `ompl` plugin's algorithm ("BITstar
    (ompl)", not "ompl"), and a state space other than the plane ("rrtstar, reeds-shepp")."""
    name = str(planner["name"])
    params = planner.get("params") or {}
    algorithm = params.get("algorithm")
    if isinstance(algorithm, str) and algorithm:
        name = f"{algorithm} ({name})"
    space = params.get("space")
    if isinstance(space, str) and space not in ("", "r2", "auto"):   # "auto": the robot's
        name += f", {space}"
    return name
