"""Shortest Dubins (forward only) and Reeds-Shepp (forward and reverse) paths, compiled.

Why here: the grid SE(2) planners need these distances millions of times (heuristic) and the
paths themselves for the analytic expansion to the goal, inside numba code.

A path is up to five segments, each a steering sign (+1 left, -1 right, 0 straight) and a signed
length in units of the turning radius (negative = driven in reverse); unused segments have
length 0. Formulas: Dubins words after Shkel & Lumelsky (2001); Reeds-Shepp words after Reeds &
Shepp (1990), formulas 8.1-8.11 with the known typo fixes, over the timeflip / reflect / backwards
symmetries. Every candidate word is kept only if it is geometrically valid by the formula's sign
conditions; `walk` integrates a path so tests can check that it ends at the goal pose.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, error_model="numpy")

PI = math.pi
TWO_PI = 2.0 * math.pi
_ZERO = 1e-10
MAX_SEGMENTS = 5
_NONE = (False, 0.0, 0.0, 0.0, 0.0, 0.0)


@numba.njit(**_JIT)
def mod2pi(x):
    """x wrapped into [0, 2pi)."""
    v = np.fmod(x, TWO_PI)
    if v < 0.0:
        v += TWO_PI
    if v >= TWO_PI:
        v -= TWO_PI
    return v


@numba.njit(**_JIT)
def wrap_pi(x):
    """x wrapped into (-pi, pi]."""
    v = np.fmod(x, TWO_PI)
    if v < -PI:
        v += TWO_PI
    elif v > PI:
        v -= TWO_PI
    return v


@numba.njit(**_JIT)
def relative(x0, y0, t0, x1, y1, t1, radius):
    """The goal pose in the start's frame, in units of the turning radius: (x, y, phi)."""
    dx, dy = x1 - x0, y1 - y0
    c, s = math.cos(t0), math.sin(t0)
    return (c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, t1 - t0


# ------------------------------------------------------------------------------------ Dubins

@numba.njit(**_JIT)
def _dubins_word(word, d, a, b):
    """Segment lengths (t, p, q) of Dubins word `word` (0 LSL, 1 RSR, 2 LSR, 3 RSL, 4 RLR,
    5 LRL) for normalised distance d and angles a, b; ok False when the word does not exist."""
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    if word == 0:
        p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)
        if p2 < 0.0:
            return False, 0.0, 0.0, 0.0
        tmp = math.atan2(cb - ca, d + sa - sb)
        return True, mod2pi(tmp - a), math.sqrt(p2), mod2pi(b - tmp)
    if word == 1:
        p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)
        if p2 < 0.0:
            return False, 0.0, 0.0, 0.0
        tmp = math.atan2(ca - cb, d - sa + sb)
        return True, mod2pi(a - tmp), math.sqrt(p2), mod2pi(tmp - b)
    if word == 2:
        p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)
        if p2 < 0.0:
            return False, 0.0, 0.0, 0.0
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        return True, mod2pi(tmp - a), p, mod2pi(tmp - b)
    if word == 3:
        p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb)
        if p2 < 0.0:
            return False, 0.0, 0.0, 0.0
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        return True, mod2pi(a - tmp), p, mod2pi(b - tmp)
    if word == 4:
        c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0
        if abs(c) > 1.0:
            return False, 0.0, 0.0, 0.0
        p = mod2pi(TWO_PI - math.acos(c))
        t = mod2pi(a - math.atan2(ca - cb, d - sa + sb) + p / 2.0)
        return True, t, p, mod2pi(a - b - t + p)
    c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0
    if abs(c) > 1.0:
        return False, 0.0, 0.0, 0.0
    p = mod2pi(TWO_PI - math.acos(c))
    t = mod2pi(-a - math.atan2(ca - cb, d + sa - sb) + p / 2.0)
    return True, t, p, mod2pi(b - a - t + p)


# Steering of each Dubins word's three segments.
_DUBINS_STEER = np.array([[1, 0, 1], [-1, 0, -1], [1, 0, -1], [-1, 0, 1], [-1, 1, -1], [1, -1, 1]],
                         dtype=np.int64)


@numba.njit(**_JIT)
def dubins(x, y, phi, steer, lengths):
    """Shortest Dubins path to relative pose (x, y, phi) (radius units); fills `steer` and
    `lengths` (5 each) and returns the total length in radius units."""
    d = math.hypot(x, y)
    th = mod2pi(math.atan2(y, x)) if d > 0.0 else 0.0
    a, b = mod2pi(-th), mod2pi(phi - th)
    best = math.inf
    for word in range(6):
        ok, t, p, q = _dubins_word(word, d, a, b)
        if ok and t + p + q < best:
            best = t + p + q
            for k in range(3):
                steer[k] = _DUBINS_STEER[word, k]
            lengths[0], lengths[1], lengths[2] = t, p, q
    for k in range(3, MAX_SEGMENTS):
        steer[k], lengths[k] = 0, 0.0
    return best


def dubins_words(x: float, y: float, phi: float) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Every Dubins word (LSL, RSR, LSR, RSL, RLR, LRL) that reaches relative pose (x, y, phi)
    (radius units), shortest first, as (length, steer, lengths) arrays `walk` takes: the
    alternatives a manoeuvre tries when the shortest path does not fit (navfw.tracking.loop)."""
    d = math.hypot(x, y)
    th = float(mod2pi(math.atan2(y, x))) if d > 0.0 else 0.0
    a, b = float(mod2pi(-th)), float(mod2pi(phi - th))
    found = []
    for word in range(6):
        ok, t, p, q = _dubins_word(word, d, a, b)
        if ok:
            found.append((t + p + q, _DUBINS_STEER[word].copy(), np.array([t, p, q])))
    return sorted(found, key=lambda item: item[0])


@numba.njit(**_JIT)
def dubins_distance(x, y, phi):
    """Length (radius units) of the shortest Dubins path to relative pose (x, y, phi)."""
    d = math.hypot(x, y)
    th = mod2pi(math.atan2(y, x)) if d > 0.0 else 0.0
    a, b = mod2pi(-th), mod2pi(phi - th)
    best = math.inf
    for word in range(6):
        ok, t, p, q = _dubins_word(word, d, a, b)
        if ok and t + p + q < best:
            best = t + p + q
    return best


# ------------------------------------------------------------------------------- Reeds-Shepp

@numba.njit(**_JIT)
def _polar(x, y):
    return math.hypot(x, y), math.atan2(y, x)


@numba.njit(**_JIT)
def _tau_omega(u, v, xi, eta, phi):
    delta = wrap_pi(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = wrap_pi(t1 + PI) if t2 < 0 else wrap_pi(t1)
    return tau, wrap_pi(tau - u + v - phi)


# Base words: index -> (number of segments, steering). Lengths come from _rs_base.
#  0 LSL (8.1)  1 LSR (8.2)  2 LRL (8.3/8.4)  3 LRLR (8.7)  4 LRLR (8.8)
#  5 LRSL (8.9) 6 LRSR (8.10) 7 LRSLR (8.11)
_RS_STEER = np.array([[1, 0, 1, 0, 0], [1, 0, -1, 0, 0], [1, -1, 1, 0, 0], [1, -1, 1, -1, 0],
                      [1, -1, 1, -1, 0], [1, -1, 0, 1, 0], [1, -1, 0, -1, 0], [1, -1, 0, 1, -1]],
                     dtype=np.int64)
_RS_COUNT = np.array([3, 3, 3, 4, 4, 4, 4, 5], dtype=np.int64)
#: Which base words also have a "backwards" variant (the word driven from the goal).
_RS_BACKWARDS = np.array([False, False, True, False, False, True, True, False])


@numba.njit(**_JIT)
def _rs_base(word, x, y, phi):
    """(valid, five segment lengths) of base word `word` for (x, y, phi)."""
    if word == 0:   # 8.1 L+ S+ L+
        u, t = _polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
        if t >= -_ZERO:
            v = wrap_pi(phi - t)
            if v >= -_ZERO:
                return True, t, u, v, 0.0, 0.0
        return _NONE
    if word == 1:   # 8.2 L+ S+ R+
        u1, t1 = _polar(x + math.sin(phi), y - 1.0 - math.cos(phi))
        u1 = u1 * u1
        if u1 >= 4.0:
            u = math.sqrt(u1 - 4.0)
            t = wrap_pi(t1 + math.atan2(2.0, u))
            v = wrap_pi(t - phi)
            if t >= -_ZERO and v >= -_ZERO:
                return True, t, u, v, 0.0, 0.0
        return _NONE
    if word == 2:   # 8.3 L+ R- L
        xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
        u1, theta = _polar(xi, eta)
        if u1 <= 4.0:
            u = -2.0 * math.asin(0.25 * u1)
            t = wrap_pi(theta + 0.5 * u + PI)
            v = wrap_pi(phi - t + u)
            if t >= -_ZERO and u <= _ZERO:
                return True, t, u, v, 0.0, 0.0
        return _NONE
    if word == 3:   # 8.7 L+ R+ L- R-
        xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
        rho = 0.25 * (2.0 + math.hypot(xi, eta))
        if rho <= 1.0:
            u = math.acos(rho)
            t, v = _tau_omega(u, -u, xi, eta, phi)
            if t >= -_ZERO and v <= _ZERO:
                return True, t, u, -u, v, 0.0
        return _NONE
    if word == 4:   # 8.8 L+ R- L- R+
        xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
        rho = (20.0 - xi * xi - eta * eta) / 16.0
        if 0.0 <= rho <= 1.0:
            u = -math.acos(rho)
            if u >= -0.5 * PI:
                t, v = _tau_omega(u, u, xi, eta, phi)
                if t >= -_ZERO and v >= -_ZERO:
                    return True, t, u, u, v, 0.0
        return _NONE
    if word == 5:   # 8.9 L+ R-(pi/2) S- L-
        xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
        rho, theta = _polar(xi, eta)
        if rho >= 2.0:
            r = math.sqrt(rho * rho - 4.0)
            u = 2.0 - r
            t = wrap_pi(theta + math.atan2(r, -2.0))
            v = wrap_pi(phi - 0.5 * PI - t)
            if t >= -_ZERO and u <= _ZERO and v <= _ZERO:
                return True, t, -0.5 * PI, u, v, 0.0
        return _NONE
    if word == 6:   # 8.10 L+ R-(pi/2) S- R-
        xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
        rho, theta = _polar(-eta, xi)
        if rho >= 2.0:
            t = theta
            u = 2.0 - rho
            v = wrap_pi(t + 0.5 * PI - phi)
            if t >= -_ZERO and u <= _ZERO and v <= _ZERO:
                return True, t, -0.5 * PI, u, v, 0.0
        return _NONE
    # 8.11 L+ R-(pi/2) S- L-(pi/2) R+
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, theta = _polar(xi, eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= _ZERO:
            t = wrap_pi(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = wrap_pi(t - phi)
            if t >= -_ZERO and v >= -_ZERO:
                return True, t, -0.5 * PI, u, -0.5 * PI, v
    return _NONE


@numba.njit(**_JIT)
def rs_symmetry(sym, x, y, phi):
    """Reeds-Shepp symmetry `sym` (0 none, 1 timeflip, 2 reflect, 3 both) applied to the goal
    (x, y, phi) in the start's frame: (flip, reflect, x', y', phi'), the base word solved there
    and mapped back gives the word for the original goal."""
    flip = sym == 1 or sym == 3
    reflect = sym == 2 or sym == 3
    qx = -x if flip else x
    qy = -y if reflect else y
    qphi = -phi if flip != reflect else phi
    return flip, reflect, qx, qy, qphi


@numba.njit(**_JIT)
def _rs_best(x, y, phi):
    """The shortest Reeds-Shepp word over every base word and its symmetries (timeflip: drive
    it in reverse; reflect: swap left and right; backwards: the word read from the goal):
    (length, word, backwards, flip, reflect, the base word's five segment lengths)."""
    best = math.inf
    found = (0, False, False, False, 0.0, 0.0, 0.0, 0.0, 0.0)
    c, s = math.cos(phi), math.sin(phi)
    xb, yb = x * c + y * s, x * s - y * c
    for word in range(8):
        for back in range(2):
            if back == 1 and not _RS_BACKWARDS[word]:
                continue
            bx, by = (xb, yb) if back == 1 else (x, y)
            for sym in range(4):
                flip, reflect, qx, qy, qphi = rs_symmetry(sym, bx, by, phi)
                ok, l0, l1, l2, l3, l4 = _rs_base(word, qx, qy, qphi)
                if not ok:
                    continue
                total = abs(l0) + abs(l1) + abs(l2) + abs(l3) + abs(l4)
                if total < best:
                    best = total
                    found = (word, back == 1, flip, reflect, l0, l1, l2, l3, l4)
    return best, found


@numba.njit(**_JIT)
def reeds_shepp(x, y, phi, steer, lengths):
    """Shortest Reeds-Shepp path to relative pose (x, y, phi) (radius units) into `steer` and
    `lengths`; returns its length in radius units."""
    best, found = _rs_best(x, y, phi)
    word, back, flip, reflect = found[0], found[1], found[2], found[3]
    seg = (found[4], found[5], found[6], found[7], found[8])
    n = _RS_COUNT[word]
    sign = -1.0 if flip else 1.0
    side = -1 if reflect else 1
    for k in range(MAX_SEGMENTS):
        steer[k], lengths[k] = 0, 0.0
    for k in range(n):
        src = n - 1 - k if back else k
        steer[k] = side * _RS_STEER[word, src]
        lengths[k] = sign * seg[src]
    return best


@numba.njit(**_JIT)
def reeds_shepp_distance(x, y, phi):
    """Length (radius units) of the shortest Reeds-Shepp path to relative pose (x, y, phi)."""
    return _rs_best(x, y, phi)[0]


@numba.njit(**_JIT)
def advance(x, y, th, steer, length, radius):
    """The pose after driving `length` metres (negative = reverse) on a segment of `steer`."""
    if steer == 0:
        return x + length * math.cos(th), y + length * math.sin(th), th
    dth = steer * length / radius
    th1 = th + dth
    return (x + steer * radius * (math.sin(th1) - math.sin(th)),
            y + steer * radius * (math.cos(th) - math.cos(th1)), th1)


@numba.njit(**_JIT)
def walk(x, y, th, steer, lengths, radius, step):
    """Poses (N, 3) along a path from (x, y, th), at most `step` metres apart, every segment's
    ends included; lengths in radius units. Headings are continuous (not wrapped)."""
    count = 1
    for k in range(lengths.shape[0]):
        if lengths[k] != 0.0:
            count += max(1, int(math.ceil(abs(lengths[k]) * radius / step)))
    poses = np.empty((count, 3))
    poses[0, 0], poses[0, 1], poses[0, 2] = x, y, th
    i = 1
    for k in range(lengths.shape[0]):
        seg = lengths[k] * radius
        if seg == 0.0:
            continue
        n = max(1, int(math.ceil(abs(seg) / step)))
        for j in range(1, n + 1):
            px, py, pt = advance(x, y, th, steer[k], seg * j / n, radius)
            poses[i, 0], poses[i, 1], poses[i, 2] = px, py, pt
            i += 1
        x, y, th = poses[i - 1, 0], poses[i - 1, 1], poses[i - 1, 2]
    return poses
