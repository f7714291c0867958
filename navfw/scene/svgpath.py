"""SVG geometry text: path data (every command, absolute and relative), transforms, lengths.

Curves are flattened to polylines whose vertices lie on the curve and whose chords stay
within a given tolerance of it (in the units the caller passes; the SVG reader converts the
world tolerance through the element's transform). Sub-paths come back as lists of points in
the element's user space; filled sub-paths are closed implicitly, as SVG fills them.
"""

from __future__ import annotations

import math
import re

import numpy as np

#: Points one curve may flatten to at most (a huge curve at a fine tolerance is refused).
MAX_CURVE_POINTS = 20_000
#: CSS pixels (SVG user units) per unit.
UNITS = {"": 1.0, "px": 1.0, "mm": 96.0 / 25.4, "cm": 96.0 / 2.54, "in": 96.0, "pt": 96.0 / 72.0,
         "pc": 16.0, "q": 96.0 / 101.6}

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_LENGTH = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z%]*)\s*$")
_SEPARATORS = " \t\r\n,"
_ARGS = {"m": 2, "l": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "t": 2, "a": 7, "z": 0}
_TRANSFORM = re.compile(r"\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^)]*)\)\s*,?")


class SvgValueError(ValueError):
    """An attribute's text cannot be read (the message names what is wrong)."""


def length(text: str | None, what: str, default: float | None = None) -> float:
    """A length attribute in user units ('12', '12px', '3mm', '1in', ...); % and em refused."""
    if text is None or not text.strip():
        if default is None:
            raise SvgValueError(f"missing attribute {what!r}")
        return default
    m = _LENGTH.match(text)
    if not m:
        raise SvgValueError(f"attribute {what!r} is not a length: {text!r}")
    unit = m.group(2).lower()
    if unit not in UNITS:
        raise SvgValueError(f"attribute {what!r}: unit {m.group(2)!r} is not supported (use px, "
                            f"mm, cm, in, pt, pc or none; percentages and em are not)")
    value = float(m.group(1)) * UNITS[unit]
    if not math.isfinite(value):
        raise SvgValueError(f"attribute {what!r} is not finite: {text!r}")
    return value


def numbers(text: str, what: str) -> list[float]:
    """The numbers of a list attribute (points, viewBox), separated by spaces and/or commas."""
    rest = _NUMBER.sub(" ", text).strip(_SEPARATORS)
    if rest.strip(_SEPARATORS):
        raise SvgValueError(f"attribute {what!r} holds something other than numbers: {text[:60]!r}")
    values = [float(v) for v in _NUMBER.findall(text)]
    if not all(math.isfinite(v) for v in values):
        raise SvgValueError(f"attribute {what!r} holds a number too large to be finite")
    return values


# ------------------------------------------------------------------------ transforms

def parse_transform(text: str | None) -> np.ndarray:
    """The 3x3 affine matrix of a transform list (applied right to left, as SVG does)."""
    m = np.eye(3)
    if text is None or not text.strip():
        return m
    pos = 0
    while pos < len(text):
        found = _TRANSFORM.match(text, pos)
        if not found:
            if text[pos:].strip(_SEPARATORS):
                raise SvgValueError(f"transform {text!r}: cannot read {text[pos:pos + 30]!r}")
            break
        pos = found.end()
        name, args = found.group(1), numbers(found.group(2), "transform")
        m = m @ _one_transform(name, args, text)
    return m


def _one_transform(name: str, v: list[float], text: str) -> np.ndarray:
    counts = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3),
              "skewX": (1,), "skewY": (1,)}
    if len(v) not in counts[name]:
        raise SvgValueError(f"transform {text!r}: {name} takes {' or '.join(map(str, counts[name]))} "
                            f"numbers, got {len(v)}")
    if name == "matrix":
        a, b, c, d, e, f = v
        return np.array([[a, c, e], [b, d, f], [0, 0, 1.0]])
    if name == "translate":
        tx, ty = v[0], (v[1] if len(v) > 1 else 0.0)
        return np.array([[1, 0, tx], [0, 1, ty], [0, 0, 1.0]])
    if name == "scale":
        sx, sy = v[0], (v[1] if len(v) > 1 else v[0])
        return np.diag([sx, sy, 1.0])
    if name == "rotate":
        a = math.radians(v[0])
        c, s = math.cos(a), math.sin(a)
        r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        if len(v) == 3:
            cx, cy = v[1], v[2]
            return (np.array([[1, 0, cx], [0, 1, cy], [0, 0, 1.0]]) @ r
                    @ np.array([[1, 0, -cx], [0, 1, -cy], [0, 0, 1.0]]))
        return r
    t = math.tan(math.radians(v[0]))
    return np.array([[1, t, 0], [0, 1, 0], [0, 0, 1.0]]) if name == "skewX" else \
        np.array([[1, 0, 0], [t, 1, 0], [0, 0, 1.0]])


def apply(m: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, 2) points mapped by the 3x3 affine matrix m."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return p @ m[:2, :2].T + m[:2, 2]


def stretch(m: np.ndarray) -> float:
    """The largest factor by which m's linear part stretches a length (its top singular value)."""
    return float(np.linalg.svd(m[:2, :2], compute_uv=False)[0])


# ------------------------------------------------------------------------ path data

class _Scanner:
    """Reads path data one number or flag at a time (SVG's compact forms included)."""

    def __init__(self, text: str) -> None:
        self.text, self.pos = text, 0

    def skip(self) -> None:
        while self.pos < len(self.text) and self.text[self.pos] in _SEPARATORS:
            self.pos += 1

    def command(self) -> str | None:
        self.skip()
        if self.pos < len(self.text) and self.text[self.pos].lower() in _ARGS:
            self.pos += 1
            return self.text[self.pos - 1]
        return None

    def more(self) -> bool:
        self.skip()
        return self.pos < len(self.text) and self.text[self.pos] not in "MmZzLlHhVvCcSsQqTtAa"

    def number(self) -> float:
        self.skip()
        m = _NUMBER.match(self.text, self.pos)
        if not m:
            raise SvgValueError(f"path data: expected a number at character {self.pos}: "
                                f"{self.text[self.pos:self.pos + 20]!r}")
        self.pos = m.end()
        value = float(m.group())
        if not math.isfinite(value):
            raise SvgValueError("path data: a number too large to be finite")
        return value

    def flag(self) -> bool:
        self.skip()
        if self.pos < len(self.text) and self.text[self.pos] in "01":
            self.pos += 1
            return self.text[self.pos - 1] == "1"
        raise SvgValueError(f"path data: an arc flag must be 0 or 1 at character {self.pos}")


def parse_path(d: str, tol: float) -> list[np.ndarray]:
    """The sub-paths of path data `d`, curves flattened to within `tol` (user units)."""
    scan = _Scanner(d)
    paths: list[list[tuple[float, float]]] = []
    current: list[tuple[float, float]] = []
    x = y = sx = sy = 0.0
    last_ctrl: tuple[float, float] | None = None     # reflected by S/T
    last_cmd = ""
    cmd = scan.command()
    if cmd is None and scan.text.strip(_SEPARATORS):
        raise SvgValueError("path data must start with a command (M or m)")
    while cmd is not None:
        low, rel = cmd.lower(), cmd.islower()
        if not current and low not in "mz" and not paths:
            raise SvgValueError("path data must start with a move (M or m)")
        first = True
        while True:
            if low == "z":
                if current:
                    paths.append(current)
                current = []
                x, y = sx, sy
                last_ctrl, last_cmd = None, "z"
                break
            if not first and not scan.more():
                break
            ox, oy = (x, y) if rel else (0.0, 0.0)
            if low == "m" and first:
                if current:
                    paths.append(current)
                x, y = ox + scan.number(), oy + scan.number()
                sx, sy = x, y
                current = [(x, y)]
                last_ctrl = None
            elif low in "ml":
                x, y = ox + scan.number(), oy + scan.number()
                current.append((x, y))
                last_ctrl = None
            elif low == "h":
                x = ox + scan.number()
                current.append((x, y))
                last_ctrl = None
            elif low == "v":
                y = (y if rel else 0.0) + scan.number()
                current.append((x, y))
                last_ctrl = None
            elif low in "cs":
                if low == "c":
                    c1 = (ox + scan.number(), oy + scan.number())
                else:
                    c1 = (2 * x - last_ctrl[0], 2 * y - last_ctrl[1]) \
                        if last_ctrl is not None and last_cmd in "cs" else (x, y)
                c2 = (ox + scan.number(), oy + scan.number())
                end = (ox + scan.number(), oy + scan.number())
                current.extend(_cubic((x, y), c1, c2, end, tol))
                last_ctrl, (x, y) = c2, end
            elif low in "qt":
                if low == "q":
                    c1 = (ox + scan.number(), oy + scan.number())
                else:
                    c1 = (2 * x - last_ctrl[0], 2 * y - last_ctrl[1]) \
                        if last_ctrl is not None and last_cmd in "qt" else (x, y)
                end = (ox + scan.number(), oy + scan.number())
                current.extend(_quadratic((x, y), c1, end, tol))
                last_ctrl, (x, y) = c1, end
            else:   # arc
                rx, ry, phi = abs(scan.number()), abs(scan.number()), scan.number()
                large, sweep = scan.flag(), scan.flag()
                end = (ox + scan.number(), oy + scan.number())
                current.extend(_arc((x, y), rx, ry, phi, large, sweep, end, tol))
                last_ctrl, (x, y) = None, end
            last_cmd = low if low != "m" else "l"
            first = False
        nxt = scan.command()
        if nxt is None and scan.pos < len(scan.text) and scan.text[scan.pos:].strip(_SEPARATORS):
            raise SvgValueError(f"path data: unexpected {scan.text[scan.pos:scan.pos + 20]!r} at "
                                f"character {scan.pos}")
        cmd = nxt
    if current:
        paths.append(current)
    return [np.array(p, dtype=float) for p in paths]


def _count(bound: float, tol: float) -> int:
    n = max(1, int(math.ceil(math.sqrt(max(bound, 0.0) / tol)))) if tol > 0 else MAX_CURVE_POINTS
    if n > MAX_CURVE_POINTS:
        raise SvgValueError(f"a curve would need more than {MAX_CURVE_POINTS} points at the "
                            "flattening tolerance (coordinates too large, or tolerance too fine)")
    return n


def _cubic(p0, p1, p2, p3, tol: float) -> list[tuple[float, float]]:
    """Points of a cubic Bezier after p0 (chord error <= tol: |B''| <= 6 max second difference)."""
    p = np.array([p0, p1, p2, p3], dtype=float)
    dd = max(float(np.hypot(*(p[0] - 2 * p[1] + p[2]))), float(np.hypot(*(p[1] - 2 * p[2] + p[3]))))
    n = _count(0.75 * dd, tol)
    t = np.linspace(0.0, 1.0, n + 1)[1:, None]
    pts = ((1 - t) ** 3) * p[0] + 3 * ((1 - t) ** 2) * t * p[1] + 3 * (1 - t) * t * t * p[2] + t ** 3 * p[3]
    return [tuple(q) for q in pts]


def _quadratic(p0, p1, p2, tol: float) -> list[tuple[float, float]]:
    """Points of a quadratic Bezier after p0 (chord error <= |p0 - 2 p1 + p2| / (4 n^2))."""
    p = np.array([p0, p1, p2], dtype=float)
    n = _count(float(np.hypot(*(p[0] - 2 * p[1] + p[2]))) / 4.0, tol)
    t = np.linspace(0.0, 1.0, n + 1)[1:, None]
    pts = ((1 - t) ** 2) * p[0] + 2 * (1 - t) * t * p[1] + t * t * p[2]
    return [tuple(q) for q in pts]


def _arc(p0, rx, ry, phi_deg, large, sweep, p1, tol: float) -> list[tuple[float, float]]:
    """Points of an SVG elliptical arc after p0 (endpoint to centre form, SVG 1.1 F.6.5)."""
    if p0 == p1:
        return []
    if rx == 0 or ry == 0:
        return [p1]
    phi = math.radians(phi_deg % 360.0)
    c, s = math.cos(phi), math.sin(phi)
    dx, dy = (p0[0] - p1[0]) / 2, (p0[1] - p1[1]) / 2
    x1, y1 = c * dx + s * dy, -s * dx + c * dy
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam > 1:                                # radii too small: scaled up (F.6.6)
        rx, ry = rx * math.sqrt(lam), ry * math.sqrt(lam)
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    k = math.sqrt(max(0.0, num / den)) if den > 0 else 0.0
    if large == sweep:
        k = -k
    cx1, cy1 = k * rx * y1 / ry, -k * ry * x1 / rx
    cx = c * cx1 - s * cy1 + (p0[0] + p1[0]) / 2
    cy = s * cx1 + c * cy1 + (p0[1] + p1[1]) / 2

    def angle(ux, uy, vx, vy):
        return math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)

    t0 = angle(1, 0, (x1 - cx1) / rx, (y1 - cy1) / ry)
    dt = angle((x1 - cx1) / rx, (y1 - cy1) / ry, (-x1 - cx1) / rx, (-y1 - cy1) / ry)
    if not sweep and dt > 0:
        dt -= 2 * math.pi
    elif sweep and dt < 0:
        dt += 2 * math.pi
    return ellipse_points(cx, cy, rx, ry, phi, t0, dt, tol, include_start=False)[:-1] + [p1]


def ellipse_points(cx: float, cy: float, rx: float, ry: float, phi: float, t0: float, dt: float,
                   tol: float, include_start: bool = True) -> list[tuple[float, float]]:
    """Points on an ellipse from parameter t0 through t0 + dt, chords within `tol` of it."""
    r = max(rx, ry)
    step = 2 * math.acos(max(-1.0, 1 - tol / r)) if tol < r else math.pi / 2
    n = max(1, int(math.ceil(abs(dt) / min(step, math.pi / 2))))
    if n > MAX_CURVE_POINTS:
        raise SvgValueError(f"a curve would need more than {MAX_CURVE_POINTS} points at the "
                            "flattening tolerance (coordinates too large, or tolerance too fine)")
    t = t0 + dt * np.linspace(0.0, 1.0, n + 1)
    if not include_start:
        t = t[1:]
    c, s = math.cos(phi), math.sin(phi)
    ex, ey = rx * np.cos(t), ry * np.sin(t)
    return list(zip((cx + c * ex - s * ey).tolist(), (cy + s * ex + c * ey).tolist()))
