"""Run tasks isolated and bounded: one forked child per run, killed at its wall-clock limit.

The warm parent (the CLI process, or a Dask worker) has imported navfw, built the worlds and
warmed the planners (navfw.bench.execute.prepare) but never created an OMPL planner, so each
forked child starts cheaply and OMPL's seed, which only takes effect before the first planner
of a process, applies to every run. A crash or a hang kills only the child: it becomes a record
with status "crash" or "timeout". A child never outlives its supervisor: on Linux it gets
SIGKILL when the parent dies (prctl PR_SET_PDEATHSIG), and everywhere it polls a watchdog pipe
whose write end only the parent holds.
"""

from __future__ import annotations

import json
import os
import resource
import select
import signal
import sys
import tempfile
import threading
import time
import traceback
from typing import Any

from navfw.bench.execute import prepare, run_task
from navfw.bench.record import RunRecord, identity

_PR_SET_PDEATHSIG = 1


class Child:
    """One forked run: its pid, its result pipe, its deadline."""

    def __init__(self, task: dict[str, Any]) -> None:
        self.task = task
        self.timeout = float(task["budget"]["run_timeout"])
        self.stderr = tempfile.TemporaryFile()
        rfd, wfd = os.pipe()
        watch_r, watch_w = os.pipe()        # the child sees EOF on watch_r when we die
        parent = os.getpid()
        # PR_SET_PDEATHSIG fires when the forking *thread* ends: only from the main thread
        # (a Dask worker forks from a pool thread; its children rely on the watchdog pipe).
        main_thread = threading.current_thread() is threading.main_thread()
        _prctl()
        self.started = time.monotonic()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            os.close(rfd)
            os.close(watch_w)
            _child_main(task, wfd, self.stderr.fileno(), watch_r, parent, main_thread)
        os.close(wfd)
        os.close(watch_r)
        self.pid, self.fd, self.watch = pid, rfd, watch_w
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
        """SIGKILL the child (it is reaped by finish() or reap())."""
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass

    def reap(self) -> None:
        """Kill, wait for and forget the child (an interrupted benchmark)."""
        self.kill()
        try:
            os.waitpid(self.pid, 0)
        except ChildProcessError:
            pass
        self._close_fds()

    def _close_fds(self) -> None:
        for fd in (self.fd, self.watch):
            try:
                os.close(fd)
            except OSError:
                pass
        self.stderr.close()

    def finish(self, timed_out: bool = False) -> dict[str, Any]:
        """Build the child's record (the runs.jsonl dict) and reap it.

        A child that delivered its result closed its pipe first and reports its own peak
        memory, so its exit (tearing down a large address space takes milliseconds) need not
        be waited for: it is reaped without blocking if it is gone, else later by `reap_exited`.
        """
        body: dict[str, Any] | None = None
        if not timed_out and self.chunks:
            try:
                body = json.loads(b"".join(self.chunks))
            except ValueError:
                body = None
        wall = time.monotonic() - self.started
        memory_mb = body.pop("_memory_mb", None) if isinstance(body, dict) else None
        if body is not None and memory_mb is not None:
            self._close_fds()
            if not _try_reap(self.pid):
                _UNREAPED.append(self.pid)
        else:
            if timed_out:
                self.kill()
            _, wstatus, usage = os.wait4(self.pid, 0)
            wall = time.monotonic() - self.started
            memory_mb = usage.ru_maxrss / 1024.0
            if timed_out:
                body = RunRecord.failure("timeout", f"killed after the run timeout of {self.timeout:g} s",
                                         wall, stopped_by="run_timeout").as_dict()
            elif body is None:
                if os.WIFSIGNALED(wstatus):
                    why = f"the run died of signal {signal.Signals(os.WTERMSIG(wstatus)).name}"
                else:
                    why = f"the run exited with code {os.WEXITSTATUS(wstatus)} without a result"
                body = RunRecord.failure("crash", why + _stderr_tail(self.stderr), wall).as_dict()
            self._close_fds()
        record = identity(self.task)
        record.update(body)
        record["wall_s"] = wall
        record["memory_mb"] = memory_mb
        return record


#: Children that delivered their result but had not exited yet when it was read.
_UNREAPED: list[int] = []


def _try_reap(pid: int) -> bool:
    """Reap `pid` if it has exited (never blocks); whether it is gone."""
    try:
        done, _ = os.waitpid(pid, os.WNOHANG)
    except ChildProcessError:
        return True
    return done != 0


def reap_exited(block: bool = False) -> None:
    """Reap the children left by `finish` (all of them, waiting, when `block`)."""
    for pid in list(_UNREAPED):
        if block:
            try:
                os.waitpid(pid, 0)
            except ChildProcessError:
                pass
            _UNREAPED.remove(pid)
        elif _try_reap(pid):
            _UNREAPED.remove(pid)


def _child_main(task: dict[str, Any], wfd: int, errfd: int, watch_fd: int, parent: int,
                death_signal: bool) -> None:
    code = 0
    try:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        _die_with_parent(watch_fd, parent, death_signal)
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
            body = run_task(task).as_dict()
        except BaseException as exc:  # anything a plugin raises is a recorded crash, blamed
            body = crash_record(exc).as_dict()
        body["_memory_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        data = json.dumps(body, default=_json_default).encode()
        view = memoryview(data)
        while view:
            n = os.write(wfd, view)
            view = view[n:]
        os.close(wfd)                     # the parent has the whole result now: EOF
    except BaseException:
        code = 70
    finally:
        os._exit(code)


def crash_record(exc: BaseException) -> RunRecord:
    """The record of a run that raised: the plugin to blame (kind and name), the exception and
    where it was raised."""
    from navfw.blame import crash_message
    from navfw.errors import PluginCrashed

    if isinstance(exc, PluginCrashed) and exc.__cause__ is not None:
        exc = exc.__cause__     # the runner's wrapper: blame (and locate) what it wraps
    text, culprit = crash_message(exc)
    tb = traceback.extract_tb(exc.__traceback__)
    where = f" at {tb[-1].filename}:{tb[-1].lineno}" if tb else ""
    stopped = "memory_mb" if isinstance(exc, MemoryError) else None
    return RunRecord.failure("crash", text + where, 0.0, stopped_by=stopped, culprit=culprit)


def _die_with_parent(watch_fd: int, parent: int, death_signal: bool) -> None:
    """Make this child die when its supervisor does: PR_SET_PDEATHSIG (Linux), and a watchdog
    thread that exits on EOF of the pipe only the parent can write (any POSIX system)."""
    prctl = _prctl() if death_signal else None
    if prctl is not None:
        prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:             # the parent died before prctl took effect
        os._exit(71)

    def watch() -> None:
        try:
            select.select([watch_fd], [], [])
        finally:
            os._exit(71)

    threading.Thread(target=watch, name="navfw-parent-watchdog", daemon=True).start()


_PRCTL: list[Any] = []


def _prctl() -> Any:
    """libc's prctl on Linux, else None; looked up once in the parent (children inherit it
    instead of importing ctypes and loading libc in every run)."""
    if not _PRCTL:
        found = None
        if sys.platform.startswith("linux"):
            try:
                import ctypes

                found = ctypes.CDLL(None, use_errno=True).prctl
            except (OSError, AttributeError):
                found = None
        _PRCTL.append(found)
    return _PRCTL[0]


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


def freeze_heap() -> None:
    """Move everything allocated so far out of the garbage collector's reach (gc.freeze), so
    forked children do not touch, and so copy, the inherited heap when they collect.

    The parent gives it back (thaw_heap) once its children are done: objects left frozen are
    never collected, not even when the interpreter exits, and nanobind then reports OMPL's
    objects still alive ("nanobind: leaked 2 instances", the default Cost and PlannerDataEdge
    arguments of PlannerData.addEdge, when only the module is imported). An exit hook thaws
    whatever an interrupted bench left frozen."""
    import atexit
    import gc

    if not _EXIT_HOOK:
        atexit.register(thaw_heap)
        _EXIT_HOOK.append(True)
    gc.freeze()


def thaw_heap() -> None:
    """Put the objects freeze_heap moved aside back under the garbage collector (gc.unfreeze)."""
    import gc

    gc.unfreeze()


_EXIT_HOOK: list[bool] = []


def run_isolated(task: dict[str, Any], registered: dict[str, dict[str, type]] | None = None
                 ) -> dict[str, Any]:
    """Run one task in a forked child, bounded by its run timeout (what Dask workers call);
    `registered` are the classes navfw.register added in the submitting process."""
    if registered:
        from navfw import registry

        registry.restore(registered)
    prepare(task)
    freeze_heap()
    reap_exited()
    child = Child(task)
    try:
        while not child.eof:
            left = child.deadline - time.monotonic()
            if left <= 0:
                return child.finish(timed_out=True)
            ready, _, _ = select.select([child.fd], [], [], left)
            if ready:
                child.read()
        return child.finish()
    except BaseException:
        child.reap()
        raise
    finally:
        thaw_heap()
