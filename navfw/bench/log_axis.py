"""Readable log axes for report pictures: plain-number tick labels (0.03, 0.1, 2), as many as
the axis has room for, never overlapping, never mixed-size powers of ten.

matplotlib's log axes label powers of ten as 10^k and, over less than a decade or two, label
minor ticks too (2x10^-2, 3x10^-2, ...), which on a narrow panel run into each other. Here
each decade's 1, 2, 3, 5 or every digit is labelled, the densest choice whose labels fit the
axis's length at draw time (so the same rule serves a wide report panel and a narrow one).
"""

from __future__ import annotations

import math
from typing import Any

#: Leading digits labelled in each decade, densest first (1 is the decade's major tick).
DIGIT_CHOICES = ((1, 2, 3, 4, 5, 6, 7, 8, 9), (1, 2, 3, 5), (1, 2, 5), (1, 3), (1,))
#: Room each label needs along the axis, in inches per character (x) and per label (y),
#: at the 7 pt tick labels used here, with a gap between neighbours.
INCH_PER_CHAR = 0.075
INCH_GAP = 0.12
INCH_PER_ROW = 0.22


def label(value: float) -> str:
    """A tick value as a plain number: 0.0003, 0.02, 1, 30, 2000 (1e+05 beyond that)."""
    if not 1e-4 <= abs(value) < 1e5:
        return f"{value:.0e}".replace("e-0", "e-").replace("e+0", "e")
    decimals = max(0, -math.floor(math.log10(abs(value)) + 1e-9))
    return f"{value:.{decimals}f}"


def values_in(lo: float, hi: float, digits: tuple[int, ...]) -> list[float]:
    """The tick values d x 10^k (d in `digits`) inside [lo, hi], smallest first."""
    if not (lo > 0 and hi >= lo):
        return []
    out = []
    for k in range(math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1):
        for d in digits:
            v = d * 10.0 ** k
            if lo * (1 - 1e-9) <= v <= hi * (1 + 1e-9):
                out.append(float(f"{v:.3g}"))
    return out


def fitting_digits(lo: float, hi: float, length_in: float, horizontal: bool) -> tuple[int, ...]:
    """The densest DIGIT_CHOICES whose labels fit, each clear of its neighbours where the log
    scale puts them on an axis `length_in` inches long; but at least two labels where a choice
    gives two (a short range inside one decade)."""
    fits = [d for d in DIGIT_CHOICES if _clear(values_in(lo, hi, d), lo, hi, length_in, horizontal)]
    if fits and len(values_in(lo, hi, fits[0])) >= 2:
        return fits[0]
    two = [d for d in DIGIT_CHOICES if len(values_in(lo, hi, d)) >= 2]
    return two[-1] if two else DIGIT_CHOICES[0]


def _clear(values: list[float], lo: float, hi: float, length_in: float, horizontal: bool) -> bool:
    """Whether labels at `values` (sorted) sit apart from one another on the axis."""
    if len(values) < 2:
        return True
    scale = length_in / math.log10(hi / lo) if hi > lo else 0.0
    where = [scale * math.log10(v / lo) for v in values]
    for (a, wa), (b, wb) in zip(zip(values, where), zip(values[1:], where[1:])):
        need = ((len(label(a)) + len(label(b))) / 2 * INCH_PER_CHAR + INCH_GAP if horizontal
                else INCH_PER_ROW)
        if wb - wa < need:
            return False
    return True


def plain_log_ticks(axis: Any, labelsize: float = 7) -> None:
    """Label the log `axis` (an XAxis or YAxis) with plain numbers that fit its length: the
    decades' 1 as major ticks, the chosen other digits as labelled minor ticks."""
    from matplotlib.axis import XAxis
    from matplotlib.ticker import FuncFormatter

    horizontal = isinstance(axis, XAxis)

    def digits_now() -> tuple[int, ...]:
        lo, hi = sorted(axis.get_view_interval())
        box = axis.axes.get_position()        # figure fraction: no renderer needed
        fig = axis.axes.figure
        length = box.width * fig.get_figwidth() if horizontal else box.height * fig.get_figheight()
        return fitting_digits(lo, hi, length, horizontal)

    def major(value: float, _: Any) -> str:
        return label(value) if value > 0 else ""

    def minor(value: float, _: Any) -> str:
        if value <= 0:
            return ""
        digit = round(value / 10 ** math.floor(math.log10(value) + 1e-9))
        return label(value) if digit in digits_now() and digit != 1 else ""

    axis.set_major_formatter(FuncFormatter(major))
    axis.set_minor_formatter(FuncFormatter(minor))
    axis.set_tick_params(which="both", labelsize=labelsize)
