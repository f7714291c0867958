"""Executors: schedule supervised runs on local processes or on a Dask cluster.

Both yield one record dict per task as runs finish; closing an executor (also on Ctrl-C or
SIGTERM, which navfw turns into KeyboardInterrupt) kills every run still in flight.
"""

from __future__ import annotations

import os
import select
import time
from collections import deque
from typing import Any, Iterable, Iterator

from navfw.bench.execute import prepare
from navfw.bench.supervise import Child, freeze_heap, reap_exited, run_isolated, thaw_heap

#: What to run from a checkout when dask.distributed is missing (navfw is not on an index).
DASK_INSTALL = 'pip install -e ".[dask]" (from the navfw checkout) or pip install "dask[distributed]"'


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
        freeze_heap()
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
                reap_exited()
        finally:
            self.close()

    def close(self) -> None:
        """Kill and reap every child still running (on an interrupt)."""
        for child in self.running.values():
            child.reap()
        self.running.clear()
        reap_exited(block=True)
        thaw_heap()


class DaskExecutor:
    """Runs tasks on a Dask distributed cluster (each worker forks one child per run).

    With an address it connects to a running scheduler; without one it starts a LocalCluster
    of `jobs` single-threaded worker processes and shuts it down at the end. On Ctrl-C the
    workers' own interrupt tracebacks and shutdown noise are silenced (they are not errors).
    """

    name = "dask"

    def __init__(self, address: str | None = None, jobs: int = 2) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            from navfw.errors import BadInput
            raise BadInput(f"the Dask executor needs dask.distributed: {DASK_INSTALL}") from None
        self.cluster = None
        _quiet_dask_logs()
        if address:
            self.client = Client(address)
        else:
            self.cluster = _ignoring_interrupts(lambda: LocalCluster(
                n_workers=max(1, int(jobs)), threads_per_worker=1, processes=True,
                dashboard_address=None))
            self.client = Client(self.cluster)

    def run(self, tasks: Iterable[dict[str, Any]]) -> Iterator[dict[str, Any]]:
        from distributed import as_completed

        from navfw import registry

        tasks = list(tasks)
        # Dask's workers are separate processes, not forks of this one: the classes registered
        # here (navfw.register) travel with each task (cloudpickled; a class defined in the
        # running script goes by value, an importable one by reference).
        own = registry.registered() or None
        futures = [self.client.submit(run_isolated, t, own, key=f"navfw-run-{t['id']}", pure=False)
                   for t in tasks]
        try:
            for future in as_completed(futures):
                yield future.result()
        except KeyboardInterrupt:
            _silence_dask()                  # the shutdown below must not print tracebacks
            raise
        finally:
            left = [f for f in futures if not f.done()]
            if left and self.client is not None:    # one request, not one per finished run
                try:
                    self.client.cancel(left)
                except Exception:            # the cluster is going away anyway
                    pass
            self.close()

    def close(self) -> None:
        client, cluster = getattr(self, "client", None), getattr(self, "cluster", None)
        self.client = self.cluster = None
        if client is not None:
            try:
                client.close()
            except Exception:
                pass
        if cluster is not None:
            try:
                cluster.close()
            except Exception:
                pass


def _ignoring_interrupts(start):
    """Call `start` with SIGINT ignored, so the worker processes it spawns inherit "ignore
    Ctrl-C" (a terminal's Ctrl-C reaches the whole process group): only navfw handles the
    interrupt and shuts the cluster down, and the workers print no KeyboardInterrupt
    tracebacks. Their forked runs still die with them (watchdog pipe)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return start()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        return start()
    finally:
        signal.signal(signal.SIGINT, previous)


def _quiet_dask_logs() -> None:
    """Dask logs every scheduler/worker event at INFO on its own handler: show them only at
    navfw's log level (-v or --debug), so that they do not drown the progress lines."""
    import logging

    level = logging.getLogger().getEffectiveLevel()
    parent = level
    if level > logging.INFO:       # without -v/--debug: Dask's warnings and errors about
        # cancelled tasks, lost workers and closed comms (an interrupt, a shutdown) are noise:
        # a run that fails is recorded as a crash in runs.jsonl and counted in the summary.
        # (At ERROR, the scheduler's shutdown traces still reached Ctrl-C's output 1 time in 5;
        # at CRITICAL, "CRITICAL distributed.scheduler: Closed comm ..." 1 time in ~10.)
        level = logging.CRITICAL
        parent = logging.CRITICAL + 1
        logging.getLogger("tornado.application").setLevel(parent)
    for name in ["distributed", *(n for n in logging.root.manager.loggerDict
                                  if n.startswith("distributed."))]:
        logging.getLogger(name).setLevel(parent)   # children with a level of their own too
    # Worker processes read their logging level from the environment when they import Dask.
    os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", logging.getLevelName(level).lower())
    try:
        import dask

        dask.config.set({"logging.distributed": logging.getLevelName(level).lower()})
    except Exception:  # an old dask without this config key: the parent's loggers are quiet anyway
        pass


def _silence_dask() -> None:
    """After Ctrl-C: Dask's loggers and the worker processes' inherited stderr say nothing more
    (their KeyboardInterrupt tracebacks are noise; navfw prints one `interrupted` line)."""
    import logging

    silent = logging.CRITICAL + 1
    prefixes = ("distributed", "tornado", "asyncio")
    # every logger of theirs, not only the top ones: a child with a level of its own (Dask's
    # config sets some) still reaches its parents' handlers, whatever the parents' levels
    # (seen: "CRITICAL distributed.scheduler: Closed comm ..." after Ctrl-C, 1 run in ~10)
    names = [n for n in logging.root.manager.loggerDict if n.split(".")[0] in prefixes]
    for name in (*prefixes, *names):
        logger = logging.getLogger(name)
        logger.setLevel(silent)
        logger.propagate = False
        for handler in logger.handlers:
            handler.setLevel(silent)


def make_executor(kind: str, jobs: int, scheduler: str | None) -> Any:
    """The executor the CLI options ask for."""
    if scheduler or kind == "dask":
        return DaskExecutor(scheduler, jobs)
    return LocalExecutor(jobs)
