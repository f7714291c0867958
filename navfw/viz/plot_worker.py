"""Draw a run's picture in a forked process that loads matplotlib while the run goes on.

Importing matplotlib (about a third of a second quiet, most of it building its artists'
docstrings) and laying out the first text need nothing the run computes, yet they added to
every `navfw run`'s wall time. So `navfw run` starts a `PlotWorker` before it builds the run:
the child process imports the plotting modules and warms the font cache while the parent plans
and drives; then the parent hands it the run's result.json form (the same `data` the picture is
always drawn from) and the child draws it with the same `plot_view(view_of(data), ...)`, so the
picture is the one the parent would have drawn (tests compare the files byte for byte). On two
cores the import no longer adds to the wall time.

A worker is forked only where that is safe and pays: POSIX fork, a parent running a single
Python thread, matplotlib not imported yet, and NAVFW_PLOT_WORKER not "0". Otherwise, and when
the worker fails or dies, the picture is drawn in the calling process as before, so an error's
message (and --debug's traceback) is the in-process one.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import sys
import threading
from pathlib import Path
from typing import Any

_HEADER = struct.Struct("!Q")
_OK = "ok"


class PlotWorker:
    """A forked process that draws one run's picture (see the module docstring)."""

    def __init__(self) -> None:
        self.pid: int | None = None
        self._sent = False              # whether the child has its job (else it may be killed)
        self._jobs = -1                 # the parent's write end of the job pipe
        self._replies = -1              # the parent's read end of the reply pipe

    @classmethod
    def start(cls) -> "PlotWorker":
        """Fork the worker where `usable()`; else a worker that draws in this process."""
        worker = cls()
        if not usable():
            return worker
        jobs_in, jobs_out = os.pipe()
        replies_in, replies_out = os.pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:                                       # the child: draw, never return
            code = 1
            try:
                os.close(jobs_out)
                os.close(replies_in)
                code = _serve(jobs_in, replies_out)
            finally:
                os._exit(code)
        os.close(jobs_in)
        os.close(replies_out)
        worker.pid, worker._jobs, worker._replies = pid, jobs_out, replies_in
        return worker

    @property
    def forked(self) -> bool:
        """Whether a child process is standing by."""
        return self.pid is not None

    def draw(self, data: dict[str, Any], path: Path, pictures: Any = None) -> None:
        """Draw the run whose result.json form is `data` to `path` (in the child when one
        stands by and succeeds, else here)."""
        if self.pid is not None:
            try:
                self._sent = True
                _send(self._jobs, (data, str(path), pictures))
                reply = _receive(self._replies)
            except (OSError, EOFError, pickle.PicklingError, TypeError, AttributeError):
                reply = None
            self.close()
            if reply == _OK:
                return
        draw_here(data, path, pictures)

    def close(self) -> None:
        """End the child and reap it: one without a job is killed (it has only been
        importing, and a run that ends early, e.g. on bad input, should not wait for that);
        one that had its job has answered, or died, by now."""
        if self.pid is None:
            return
        if not self._sent:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        for fd in (self._jobs, self._replies):
            try:
                os.close(fd)
            except OSError:
                pass
        try:
            os.waitpid(self.pid, 0)
        except ChildProcessError:
            pass
        self.pid = None

    def __enter__(self) -> "PlotWorker":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def usable() -> bool:
    """Whether forking a worker is safe and worth it in this process now."""
    return (hasattr(os, "fork") and os.name == "posix"
            and os.environ.get("NAVFW_PLOT_WORKER", "1") != "0"
            and "matplotlib" not in sys.modules            # already paid: nothing to overlap
            and threading.active_count() == 1)             # a fork copies only this thread


def draw_here(data: dict[str, Any], path: Path, pictures: Any = None) -> None:
    """The picture drawn in this process: what `navfw run` always did."""
    from navfw.viz.plotting import plot_view
    from navfw.viz.view import view_of

    plot_view(view_of(data), path, pictures)


def _serve(jobs: int, replies: int) -> int:
    """The child: warm up, wait for one job, draw it, answer "ok" or "failed"."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)                  # the parent's stdout is its own (`| head` sees its end)
    os.close(devnull)
    try:
        _warm_up()
    except Exception:
        pass                             # drawing below says what is wrong, or the parent does
    try:
        data, path, pictures = _receive(jobs)
    except (EOFError, OSError):
        return 0                         # the parent needed no picture after all
    try:
        draw_here(data, Path(path), pictures)
    except Exception:
        _send(replies, "failed")         # the parent draws it again and reports the error
        return 1
    _send(replies, _OK)
    return 0


def _warm_up() -> None:
    """Import what plot_view uses and load the default font (the first text's cost)."""
    import navfw.viz.plotting  # noqa: F401
    import navfw.viz.view  # noqa: F401
    from matplotlib import font_manager
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
    from matplotlib.figure import Figure  # noqa: F401

    font_manager.get_font(font_manager.findfont(font_manager.FontProperties()))


def _send(fd: int, value: Any) -> None:
    body = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    _write_all(fd, _HEADER.pack(len(body)) + body)


def _receive(fd: int) -> Any:
    (size,) = _HEADER.unpack(_read_exactly(fd, _HEADER.size))
    return pickle.loads(_read_exactly(fd, size))


def _write_all(fd: int, payload: bytes) -> None:
    view = memoryview(payload)
    while view:
        view = view[os.write(fd, view):]


def _read_exactly(fd: int, size: int) -> bytes:
    chunks, left = [], size
    while left:
        chunk = os.read(fd, min(left, 1 << 20))
        if not chunk:
            raise EOFError("the other end closed the pipe")
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)
