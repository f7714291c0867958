"""Repeat a recorded run from its result.json and say whether the outcome is the same."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Check:
    """One compared aspect of a replay: what, whether it matched, and how it differs."""

    what: str
    ok: bool
    detail: str = ""


def compare(recorded: dict[str, Any], result: Any) -> list[Check]:
    """Compare a recorded result.json (as a dict) with a fresh RunResult, exactly (bit for bit)."""
    new = result.to_dict()
    checks = [_same("status", recorded.get("status"), new["status"]),
              _same("plan status", (recorded.get("plan") or {}).get("status"), new["plan"]["status"]),
              _arrays("plan path", (recorded.get("plan") or {}).get("path"), new["plan"]["path"], _width(new["plan"]["path"])),
              _same("replans", recorded.get("replans"), new["replans"]),
              _arrays("trajectory", recorded.get("trajectory") or [], new["trajectory"], 4)]
    if recorded.get("estimates") is not None or new["estimates"] is not None:
        checks.append(_arrays("estimates", recorded.get("estimates") or [], new["estimates"] or [], 4))
    for k, (a, b) in enumerate(zip(recorded.get("replan_plans") or [], new["replan_plans"])):
        checks.append(_arrays(f"replan {k + 1} path", a.get("path") if isinstance(a, dict) else a,
                              b["path"], _width(b["path"])))
    checks.append(_same("collision", recorded.get("collision"), new["collision"]))
    return checks


def _width(rows: Any) -> int:
    """Columns of a recorded path: 3 for an SE(2) plan's rows [x, y, theta], else 2."""
    return 3 if rows and len(rows[0]) == 3 else 2


def _same(what: str, a: Any, b: Any) -> Check:
    return Check(what, a == b, "" if a == b else f"recorded {a!r}, replayed {b!r}")


def _arrays(what: str, a: Any, b: Any, width: int) -> Check:
    try:
        a = np.asarray(a, dtype=float).reshape(-1, width)
    except (TypeError, ValueError):
        return Check(what, False, f"the recorded value is not rows of {width} numbers")
    b = np.asarray(b, dtype=float).reshape(-1, width)
    if a.shape != b.shape:
        return Check(what, False, f"recorded {len(a)} rows, replayed {len(b)}")
    if np.array_equal(a, b):
        return Check(what, True, f"{len(a)} rows identical")
    differ = np.nonzero(np.any(a != b, axis=1))[0]
    return Check(what, False, f"{len(differ)} of {len(a)} rows differ, first at row {differ[0]} "
                 f"(max difference {np.max(np.abs(a - b)):.3g})")
