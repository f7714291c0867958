"""DIR/runs.jsonl: one JSON line per finished run, written and fsynced as each run finishes.

A benchmark killed at any moment loses only the runs in flight: every line on disk is a whole
record (a torn last line, if the kill landed mid-write, is dropped on resume), and --resume
skips every run id already present.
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
        records.append(record)
    return records


#: Keys every run record has (the report and --resume rely on them).
RECORD_KEYS = ("id", "world", "query", "planner", "seed", "status", "solved", "time_s")


class RunStore:
    """Append-only writer of DIR/runs.jsonl (one writer: the process driving the benchmark)."""

    def __init__(self, out: str | Path, resume: bool = False) -> None:
        self.dir = Path(out)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.path = self.dir / RUNS
        self.done: dict[str, dict[str, Any]] = {}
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
        while view:
            n = os.write(self.fd, view)
            view = view[n:]
        os.fsync(self.fd)
        self.done[record["id"]] = record

    def records(self) -> list[dict[str, Any]]:
        """Every record in the store (resumed and new)."""
        return list(self.done.values())

    def close(self) -> None:
        """Close the file (every record is already durable)."""
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1

    def __enter__(self) -> "RunStore":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _clean(value: Any) -> Any:
    """JSON-safe: non-finite floats become null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def write_json(path: Path, data: Any) -> None:
    """Write a JSON file atomically."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(_clean(data), indent=1, allow_nan=False))
    tmp.replace(path)


def pending(tasks: Iterable[dict[str, Any]], store: RunStore) -> list[dict[str, Any]]:
    """The tasks whose id is not in the store yet."""
    return [t for t in tasks if t["id"] not in store.done]
