"""The shared best-first frontier: ordering, tie-breaking and lazy deletion."""

from __future__ import annotations

from navfw.grid.frontier import Frontier


def test_lowest_f_then_lowest_h_then_insertion_order():
    fr = Frontier("s", 5.0)
    assert fr.pop() == ("s", 0.0)
    fr.improve("a", 2.0, 3.0, "s")    # f 5, h 3
    fr.improve("b", 3.0, 2.0, "s")    # f 5, h 2: wins the f tie
    fr.improve("c", 1.0, 2.0, "s")    # f 3: first
    fr.improve("d", 4.0, 1.0, "s")    # f 5, h 1 ... but see below
    fr.improve("e", 4.0, 1.0, "s")    # same f and h as d: d first (inserted first)
    order = [fr.pop()[0] for _ in range(5)]
    assert order == ["c", "d", "e", "b", "a"]
    assert fr.pop() is None and fr.expanded == 6


def test_improving_a_node_reorders_it_and_skips_the_stale_entry():
    fr = Frontier("s", 0.0)
    fr.pop()
    fr.improve("x", 10.0, 0.0, "s")
    fr.improve("y", 5.0, 0.0, "s")
    assert fr.improve("x", 1.0, 0.0, "y") and not fr.improve("x", 2.0, 0.0, "s")
    assert fr.pop() == ("x", 1.0) and fr.parent["x"] == "y"
    assert fr.pop() == ("y", 5.0)
    assert fr.pop() is None      # x's stale entry (g 10) was dropped, not expanded twice
    assert fr.expanded == 3


def test_weight_inflates_the_heuristic_only():
    fr = Frontier("s", 1.0, weight=3.0)
    fr.pop()
    fr.improve("near", 1.0, 1.0, "s")   # f = 1 + 3
    fr.improve("far", 3.5, 0.0, "s")    # f = 3.5
    assert fr.pop()[0] == "far"
