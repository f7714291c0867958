"""DIR/runs.jsonl: one JSON line per finished run, written and fsynced as each run finishes.

A benchmark killed at any moment loses only the runs in flight: every line on disk is a whole
record (a torn last line, if the kill landed mid-write, is dropped on resume), and --resume
skips every run id already present. One process writes a folder at a time: RunStore holds an
flock on DIR/.navfw-lock (the kernel drops it when the holder dies, so a stale lock is never a
problem), and a second writer is refused with one line.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable

from navfw.errors import BadInput

RUNS = "runs.jsonl"


def read_runs(path: str | Path) -> list[dict[str, Any]]:
    """Every complete record of a runs.jsonl (a torn last line is ignored)."""
    path = Path(path)
    if path.is_dir():
        path = path / RUNS
    if not path.exists():
        raise BadInput(f"{path}: no such file")
    records = []
    seen: set[str] = set()
    lines = path.read_bytes().split(b"\n")
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except ValueError:
            if n == len(lines):      # the last line, cut by a kill: not a record
                break
            raise BadInput(f"{path}: line {n} is not a JSON record") from None
        missing = [k for k in RECORD_KEYS if k not in record] if isinstance(record, dict) else None
        if missing is None or missing:
            raise BadInput(f"{path}: line {n} is not a navfw run record"
                           + (f" (no {', '.join(missing)})" if missing else " (not a JSON object)"))
        if record["id"] in seen:       # a duplicate (e.g. written by an old navfw): counted once
            continue
        seen.add(record["id"])
        records.append(record)
    return records


#: Keys every run record has (the report and --resume rely on them).
RECORD_KEYS = ("id", "world", "query", "planner", "seed", "status", "solved", "time_s")


LOCK = ".navfw-lock"


class FolderLock:
    """An exclusive flock on DIR/.navfw-lock, held while a process writes the bench folder.

    The kernel releases an flock when its holder exits or is killed, so a lock left by a dead
    process never blocks anyone; the file itself (holding the holder's pid) may stay.
    """

    def __init__(self, folder: str | Path) -> None:
        import fcntl

        self.path = Path(folder) / LOCK
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.pread(self.fd, 32, 0).decode(errors="replace").strip()
            os.close(self.fd)
            self.fd = -1
            raise BadInput(f"{folder}: another navfw process is writing this benchmark folder"
                           + (f" (pid {holder})" if holder else "")
                           + "; wait for it to finish, or choose another --out") from None
        os.ftruncate(self.fd, 0)
        os.pwrite(self.fd, f"{os.getpid()}\n".encode(), 0)

    def release(self) -> None:
        """Drop the lock (closing the file releases the flock)."""
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


class RunStore:
    """Append-only writer of DIR/runs.jsonl (one writer, holding the folder's lock)."""

    def __init__(self, out: str | Path, resume: bool = False) -> None:
        self.dir = Path(out)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.path = self.dir / RUNS
        self.done: dict[str, dict[str, Any]] = {}
        self.fd = -1
        self.lock = FolderLock(self.dir)
        try:
            self._open(resume)
        except BaseException:
            self.lock.release()
            raise

    def _open(self, resume: bool) -> None:
        if self.path.exists() and self.path.stat().st_size > 0:
            if not resume:
                raise BadInput(f"{self.path} already holds runs: pass --resume to continue "
                               "that benchmark, or choose another --out")
            self._truncate_torn_tail()
            for record in read_runs(self.path):
                self.done.setdefault(record["id"], record)
        self.fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)

    def _truncate_torn_tail(self) -> None:
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            cut = data.rfind(b"\n") + 1
            with open(self.path, "r+b") as f:
                f.truncate(cut)

    def append(self, record: dict[str, Any]) -> None:
        """Write one record as one line and make it durable before returning."""
        if record["id"] in self.done:
            return
        line = (json.dumps(_clean(record), allow_nan=False, separators=(",", ":")) + "\n").encode()
        view = memoryview(line)
        try:
            while view:
                n = os.write(self.fd, view)
                view = view[n:]
            os.fsync(self.fd)
        except OSError as exc:            # disk full, file-size limit: one line, runs so far kept
            from navfw.errors import OutputFailed
            from navfw.files import write_cause

            self._truncate_torn_tail()
            raise OutputFailed(f"cannot append to {self.path}: {write_cause(exc)}; the runs "
                               "recorded so far are kept (continue with --resume)") from None
        self.done[record["id"]] = record

    def records(self) -> list[dict[str, Any]]:
        """Every record in the store (resumed and new)."""
        return list(self.done.values())

    def close(self) -> None:
        """Close the file (every record is already durable) and release the folder."""
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1
        self.lock.release()
        self.lock.release()

    def __enter__(self) -> "RunStore":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _clean(value: Any) -> Any:
    """JSON-safe: non-finite floats become null (navfw.files.json_safe)."""
    from navfw.files import json_safe

    return json_safe(value)


def write_json(path: Path, data: Any) -> None:
    """Write a JSON file atomically."""
    from navfw.files import write_text_atomic

    write_text_atomic(path, json.dumps(_clean(data), indent=1, allow_nan=False), "JSON file")


def check_same_experiment(folder: Path, name: str, raw: dict[str, Any]) -> None:
    """BadInput unless DIR/experiment.json (if any) records this experiment: --resume must not
    mix the records of two experiments in one folder."""
    path = Path(folder) / "experiment.json"
    if not path.exists():
        return
    try:
        recorded = json.loads(path.read_text())
    except (OSError, ValueError):
        raise BadInput(f"{path}: unreadable; cannot check that --resume continues the same "
                       "experiment (remove the folder or choose another --out)") from None
    same = (recorded.get("name") == name
            and recorded.get("config") == json.loads(json.dumps(_clean(raw), default=str)))
    if not same:
        raise BadInput(f"{folder}: holds the runs of another experiment "
                       f"({recorded.get('name')!r}); --resume continues only the same experiment "
                       "file: choose another --out for this one")


def pending(tasks: Iterable[dict[str, Any]], store: RunStore) -> list[dict[str, Any]]:
    """The tasks whose id is not in the store yet."""
    return [t for t in tasks if t["id"] not in store.done]
