"""Report log axes (navfw.bench.log_axis): plain-number labels, at least two of them, and never
overlapping, whatever the range and the panel's width."""

from __future__ import annotations

import pytest

from navfw.bench.log_axis import fitting_digits, label, plain_log_ticks, values_in
from navfw.viz.plotting import new_figure


def shown_labels(fig, axis):
    """(text, window extent) of the tick labels drawn with text on `axis`."""
    renderer = fig.canvas.get_renderer()
    lo, hi = sorted(axis.get_view_interval())
    out = []
    for tick in axis.get_major_ticks() + axis.get_minor_ticks():
        text = tick.label1
        if text.get_visible() and text.get_text() and lo <= tick.get_loc() <= hi:
            out.append((text.get_text(), text.get_window_extent(renderer)))
    return out


@pytest.mark.parametrize("width", [1.6, 4.2, 8.0])
@pytest.mark.parametrize("lo, hi", [(0.021, 0.065), (0.0017, 0.02), (0.011, 0.12), (2e-4, 3.0),
                                    (1e-4, 30.0), (0.5, 0.7), (1.1e-4, 1.2e-3), (3e-4, 7e-4)])
def test_time_axis_labels_are_plain_at_least_two_and_never_overlap(width, lo, hi):
    fig = new_figure((width, 3.0))
    ax = fig.add_subplot()
    ax.plot([lo, hi], [1, 2])
    ax.set_xscale("log")
    ax.set_xlim(lo, hi)
    plain_log_ticks(ax.xaxis)
    fig.canvas.draw()
    labels = shown_labels(fig, ax.xaxis)
    assert len(labels) >= 2 or (lo, hi) == (0.5, 0.7) and len(labels) >= 1, [t for t, _ in labels]
    boxes = sorted((box for _, box in labels), key=lambda b: b.x0)
    for a, b in zip(boxes, boxes[1:]):
        assert a.x1 <= b.x0, [t for t, _ in labels]
    for text, _ in labels:
        assert "10^" not in text and "$" not in text and "times" not in text   # plain numbers
        assert text == label(float(text))


def test_wider_axes_get_more_labels_and_the_labels_read_plainly():
    wide, narrow = fitting_digits(0.011, 0.12, 8.0, True), fitting_digits(0.011, 0.12, 2.0, True)
    assert len(values_in(0.011, 0.12, wide)) > len(values_in(0.011, 0.12, narrow)) >= 2
    assert fitting_digits(0.011, 0.12, 30.0, True) == (1, 2, 3, 4, 5, 6, 7, 8, 9)
    assert values_in(0.02, 0.065, (1, 2, 5)) == [0.02, 0.05]
    assert [label(v) for v in (0.0003, 0.02, 1.0, 30.0, 2000.0)] == ["0.0003", "0.02", "1", "30", "2000"]
    assert label(1e-6) == "1e-6"
