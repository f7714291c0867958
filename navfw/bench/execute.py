"""Run tasks isolated and bounded: one forked child per run, killed at its wall-clock limit.

The warm parent (the CLI process, or a Dask worker) has imported navfw and built the worlds
but never created an OMPL planner, so each forked child starts cheaply and OMPL's seed, which
only takes effect before the first planner of a process, applies to every run. A crash or a
hang kills only the child: it becomes a record with status "crash" or "timeout".
"""

from __future__ import annotations

import json
import os
import resource
import select
import signal
import tempfile
import time
import traceback
from collections import deque
from typing import Any, Iterable, Iterator

from navfw import registry
from navfw.footprint import Disc
from navfw.kinds import DEFAULT_PLUGINS
from navfw.pose import Pose

#: Record fields that measure the machine rather than the run (excluded when comparing).
VOLATILE = ("time_s", "wall_s", "memory_mb")

_WORLDS: dict[str, Any] = {}


def cached_world(name: str, params: dict[str, Any]) -> Any:
    """The world `name` with `params`, built once per process (children inherit it)."""
    key = name + json.dumps(params, sort_keys=True, default=str)
    world = _WORLDS.get(key)
    if world is None:
        world = registry.create("world", name, **params)
        _WORLDS[key] = world
    return world


def prepare(task: dict[str, Any]) -> None:
    """Warm the process for a task: load its plugin classes and build its world and grids."""
    world = cached_world(task["world"]["name"], task["world"]["params"])
    world.occupancy(None, Disc(0.0))
    world.occupancy(None, Disc(float(task.get("radius") or 0.0)))
    planner = task["planner"]
    # The planner's warm-up (compiled kernels) once in the parent, so forked children share it.
    registry.create("planner", planner["name"], **planner["params"]).warm_up(world)
    if task.get("robot"):
        registry.load("robot", task["robot"]["name"])
        registry.load("controller", task["controller"]["name"])
        registry.load("estimator", DEFAULT_PLUGINS["estimator"])
    import navfw.bench.metrics  # noqa: F401  (imported once here, not in every child)
    import navfw.runner  # noqa: F401


# ------------------------------------------------------------------------------ one run (child)

def run_task(task: dict[str, Any]) -> dict[str, Any]:
    """Run one task in this process and return its record (no isolation: call it in a child)."""
    from navfw.bench import metrics
    from navfw.runner import Pipeline, PluginChoice, RunConfig, run_pipeline
    from navfw.types import Problem

    world = cached_world(task["world"]["name"], task["world"]["params"])
    p = task["planner"]
    planner = registry.create("planner", p["name"], **p["params"])
    planner.warm_up(world)      # outside the timed run (a no-op after the parent's warm-up)
    q = task["query"]
    start, goal = Pose.of(q["start"]), Pose.of(q["goal"])   # [x, y] or [x, y, theta]
    started = time.perf_counter()
    drive: dict[str, Any] = {}
    if task["mode"] == "plan":
        problem = Problem(world, start, goal, float(task.get("radius") or 0.0), int(task["seed"]))
        plan = planner.plan_problem(problem)
        status = plan.status.value
        message = plan.message
        plans = [plan]
    else:
        r, c = task["robot"], task["controller"]
        robot = registry.create("robot", r["name"], **r["params"])
        controller = registry.create("controller", c["name"], **c["params"])
        estimator = registry.create("estimator", DEFAULT_PLUGINS["estimator"])
        config = RunConfig(world=PluginChoice(task["world"]["name"], task["world"]["params"]),
                           planner=PluginChoice(p["name"], p["params"]),
                           robot=PluginChoice(r["name"], r["params"]),
                           controller=PluginChoice(c["name"], c["params"]),
                           case=q.get("case"), start=start, goal=goal, mode=task["mode"],
                           seed=int(task["seed"]))
        pipeline = Pipeline(config, world, planner, robot, controller, estimator, start, goal,
                            task["mode"])
        result = run_pipeline(pipeline)
        plan = result.plan
        status = plan.status.value if not plan.solved else result.status
        message = result.message or plan.message
        plans = [plan] + list(result.replan_plans)
        track = metrics.tracking_error(result.trajectory, [pl.path for pl in plans if pl.solved])
        drive = {
            "run_status": result.status,
            "reached": result.status == "reached",
            "distance_driven": result.distance_driven,
            "sim_time": float(result.sim_time),
            "tracking_error_mean": None if track is None else track[0],
            "tracking_error_max": None if track is None else track[1],
            "collisions": 1 if result.collision else 0,
            "collision": result.collision,
            "replans": result.replans,
            "goal_error": result.goal_error,
            "final_heading": result.final_heading,
            "final_heading_error": result.heading_error,
        }
    wall = time.perf_counter() - started
    path = plan.path
    solved = plan.solved
    stats = plan.stats
    record = {
        "status": status,
        "solved": bool(solved),
        "message": message,
        "time_s": float(stats.time_s),
        "wall_s": wall,
        "path_length": metrics.path_length(path) if solved else None,
        "path_cost": metrics.terrain_path_cost(world, path) if solved else None,
        "planner_cost": float(plan.cost) if solved and plan.cost != float("inf") else None,
        "smoothness": metrics.smoothness(path) if solved else None,
        "clearance": metrics.clearance(world, path) if solved else None,
        "clearance_min": metrics.clearance_min(world, path) if solved else None,
        "waypoints": int(len(path)),
        "expanded": int(sum(pl.stats.expanded for pl in plans)),
        "graph_states": int(stats.graph_states),
        "iterations": int(stats.iterations),
        "collision_checks": int(stats.collision_checks),
        "motion_checks": int(stats.motion_checks),
        "path": [[float(v) for v in row] for row in path] if len(path) else [],
    }
    record.update(drive)
    kinematic_robot = task.get("robot") or task.get("plan_robot")
    if kinematic_robot or start.theta is not None or goal.theta is not None:
        record.update(kinematic_fields(kinematic_robot, path if solved else [], goal))
    return record


def kinematic_fields(robot: dict[str, Any] | None, path: Any, goal: Any) -> dict[str, Any]:
    """A record's kinematic fields: the robot's turning radius, the path's maximum curvature,
    whether it respects the radius, its direction changes and the plan's final heading error."""
    from navfw.bench import kinematics

    turning_radius = 0.0
    if robot:
        turning_radius = float(registry.create("robot", robot["name"], **robot["params"]).turning_radius)
    fields = {"turning_radius": turning_radius, **kinematics.path_metrics(path, turning_radius)}
    end = kinematics.as_path(path)
    fields["plan_heading_error"] = (kinematics.heading_error(end[-1, 2], getattr(goal, "theta", None))
                                    if len(end) and end.shape[1] == 3 else None)
    return fields


def base_record(task: dict[str, Any]) -> dict[str, Any]:
    """The identifying fields every record starts with."""
    q = task["query"]
    return {"id": task["id"], "world": task["world"]["label"], "query": q["name"],
            "planner": task["planner"]["label"], "seed": task["seed"],
            "world_plugin": task["world"]["name"], "world_params": task["world"]["params"],
            "planner_plugin": task["planner"]["name"], "planner_params": task["planner"]["params"],
            "start": q["start"], "goal": q["goal"], "case": q.get("case"), "optimal": q.get("optimal"),
            "mode": task["mode"]}


def failure_record(task: dict[str, Any], status: str, message: str, wall: float) -> dict[str, Any]:
    """The record of a run that crashed or was killed."""
    return {"status": status, "solved": False, "message": message, "time_s": wall, "wall_s": wall,
            "path_length": None, "path_cost": None, "planner_cost": None, "smoothness": None,
            "clearance": None, "clearance_min": None, "waypoints": 0, "expanded": 0, "graph_states": 0, "iterations": 0,
            "collision_checks": 0, "motion_checks": 0, "path": []}


# --------------------------------------------------------------------------- a supervised child

class Child:
    """One forked run: its pid, its result pipe, its deadline."""

    def __init__(self, task: dict[str, Any]) -> None:
        self.task = task
        self.timeout = float(task["budget"]["run_timeout"])
        self.stderr = tempfile.TemporaryFile()
        rfd, wfd = os.pipe()
        self.started = time.monotonic()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            os.close(rfd)
            _child_main(task, wfd, self.stderr.fileno())
        os.close(wfd)
        self.pid, self.fd = pid, rfd
        self.deadline = self.started + self.timeout
        self.chunks: list[bytes] = []
        self.eof = False

    def read(self) -> None:
        """Read what the child has written (call when the fd is readable)."""
        data = os.read(self.fd, 1 << 16)
        if data:
            self.chunks.append(data)
        else:
            self.eof = True

    def kill(self) -> None:
        """SIGKILL the child (it is reaped by finish())."""
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass

    def finish(self, timed_out: bool = False) -> dict[str, Any]:
        """Reap the child and build its record."""
        if timed_out:
            self.kill()
        _, wstatus, usage = os.wait4(self.pid, 0)
        wall = time.monotonic() - self.started
        os.close(self.fd)
        record = base_record(self.task)
        body = None
        if not timed_out and self.chunks:
            try:
                body = json.loads(b"".join(self.chunks))
            except ValueError:
                body = None
        if timed_out:
            body = failure_record(self.task, "timeout",
                                  f"killed after the run timeout of {self.timeout:g} s", wall)
        elif body is None:
            if os.WIFSIGNALED(wstatus):
                sig = os.WTERMSIG(wstatus)
                why = f"the run died of signal {signal.Signals(sig).name}"
            else:
                why = f"the run exited with code {os.WEXITSTATUS(wstatus)} without a result"
            body = failure_record(self.task, "crash", why + _stderr_tail(self.stderr), wall)
        self.stderr.close()
        record.update(body)
        record["wall_s"] = wall
        record["memory_mb"] = usage.ru_maxrss / 1024.0
        return record


def _child_main(task: dict[str, Any], wfd: int, errfd: int) -> None:
    code = 0
    try:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(errfd, 2)
        import faulthandler
        faulthandler.enable(file=2)       # a native crash leaves its Python stack in the record
        limit = float(task["budget"].get("memory_mb") or 0)
        if limit > 0:   # the run may map `limit` MB more than the warm process it forked from
            nbytes = _mapped_bytes() + int(limit * 1024 * 1024)
            resource.setrlimit(resource.RLIMIT_AS, (nbytes, nbytes))
        try:
            body = run_task(task)
        except BaseException as exc:  # anything a plugin raises is a recorded crash
            tb = traceback.extract_tb(exc.__traceback__)
            where = f" at {tb[-1].filename}:{tb[-1].lineno}" if tb else ""
            body = failure_record(task, "crash", f"{type(exc).__name__}: {exc}{where}", 0.0)
        data = json.dumps(body, default=_json_default).encode()
        view = memoryview(data)
        while view:
            n = os.write(wfd, view)
            view = view[n:]
    except BaseException:
        code = 70
    finally:
        os._exit(code)


def _mapped_bytes() -> int:
    """This process's virtual address-space size (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


def _json_default(value: Any) -> Any:
    try:
        import numpy as np
        if isinstance(value, np.generic):
            return value.item()
        if isinstance(value, np.ndarray):
            return value.tolist()
    except ImportError:
        pass
    return str(value)


def _stderr_tail(f: Any, n: int = 400) -> str:
    try:
        f.seek(0, os.SEEK_END)
        size = f.tell()
        f.seek(max(0, size - n))
        text = f.read().decode(errors="replace").strip()
    except OSError:
        return ""
    last = [line.strip() for line in text.splitlines() if line.strip()][-3:]
    return (": " + " | ".join(last)) if last else ""


def run_isolated(task: dict[str, Any]) -> dict[str, Any]:
    """Run one task in a forked child, bounded by its run timeout (what Dask workers call)."""
    prepare(task)
    child = Child(task)
    while not child.eof:
        left = child.deadline - time.monotonic()
        if left <= 0:
            return child.finish(timed_out=True)
        ready, _, _ = select.select([child.fd], [], [], left)
        if ready:
            child.read()
    return child.finish()


# -------------------------------------------------------------------------------- executors

class LocalExecutor:
    """Up to `jobs` forked children at a time, supervised from this process."""

    name = "local"

    def __init__(self, jobs: int = 1) -> None:
        self.jobs = max(1, int(jobs))
        self.running: dict[int, Child] = {}

    def run(self, tasks: Iterable[dict[str, Any]]) -> Iterator[dict[str, Any]]:
        pending = deque(tasks)
        for task in pending:
            prepare(task)
        try:
            while pending or self.running:
                while pending and len(self.running) < self.jobs:
                    child = Child(pending.popleft())
                    self.running[child.fd] = child
                now = time.monotonic()
                for fd, child in list(self.running.items()):
                    if child.deadline <= now:
                        del self.running[fd]
                        yield child.finish(timed_out=True)
                if not self.running:
                    continue
                wait = max(0.0, min(c.deadline for c in self.running.values()) - time.monotonic())
                ready, _, _ = select.select(list(self.running), [], [], wait)
                for fd in ready:
                    child = self.running[fd]
                    child.read()
                    if child.eof:
                        del self.running[fd]
                        yield child.finish()
        finally:
            self.close()

    def close(self) -> None:
        """Kill and reap every child still running (on an interrupt)."""
        for child in self.running.values():
            child.kill()
            try:
                os.waitpid(child.pid, 0)
            except ChildProcessError:
                pass
            os.close(child.fd)
        self.running.clear()


class DaskExecutor:
    """Runs tasks on a Dask distributed cluster (each worker forks one child per run).

    With an address it connects to a running scheduler; without one it starts a LocalCluster
    of `jobs` single-threaded worker processes and shuts it down at the end.
    """

    name = "dask"

    def __init__(self, address: str | None = None, jobs: int = 2) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            from navfw.errors import BadInput
            raise BadInput('the Dask executor needs dask.distributed: pip install "navfw[dask]"') from None
        self.cluster = None
        _quiet_dask_logs()
        if address:
            self.client = Client(address)
        else:
            self.cluster = LocalCluster(n_workers=max(1, int(jobs)), threads_per_worker=1,
                                        processes=True, dashboard_address=None)
            self.client = Client(self.cluster)

    def run(self, tasks: Iterable[dict[str, Any]]) -> Iterator[dict[str, Any]]:
        from distributed import as_completed

        tasks = list(tasks)
        futures = [self.client.submit(run_isolated, t, key=f"navfw-run-{t['id']}", pure=False)
                   for t in tasks]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            left = [f for f in futures if not f.done()]
            if left and self.client is not None:    # one request, not one per finished run
                self.client.cancel(left)
            self.close()

    def close(self) -> None:
        client, cluster = getattr(self, "client", None), getattr(self, "cluster", None)
        self.client = self.cluster = None
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _quiet_dask_logs() -> None:
    """Dask logs every scheduler/worker event at INFO on its own handler: show them only at
    navfw's log level (-v or --debug), so that they do not drown the progress lines."""
    import logging

    level = logging.getLogger().getEffectiveLevel()
    logging.getLogger("distributed").setLevel(level)
    try:
        import dask

        dask.config.set({"logging.distributed": logging.getLevelName(level).lower()})
    except Exception:  # an old dask without this config key: the parent's loggers are quiet anyway
        pass


def make_executor(kind: str, jobs: int, scheduler: str | None) -> Any:
    """The executor the CLI options ask for."""
    if scheduler or kind == "dask":
        return DaskExecutor(scheduler, jobs)
    return LocalExecutor(jobs)


def comparable(record: dict[str, Any]) -> dict[str, Any]:
    """A record without its machine-dependent fields (what must match across executors)."""
    return {k: v for k, v in record.items() if k not in VOLATILE}
