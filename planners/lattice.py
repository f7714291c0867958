"""State-lattice planning on the world's grid: 16 headings along integer cell directions and
motion primitives joining lattice poses, generated with the Dubins solver for the robot's
turning radius (or loaded from a JSON file), searched by the same compiled core as Hybrid-A*."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import ClassVar

from navfw import errors
from navfw.params import param
from navfw.se2.planning import Primitives, SE2GridParams, SE2GridPlanner
from navfw.types import Plan
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.se2.lattice import (FINE_BINS, HEADINGS, LONG_STRAIGHT,  # noqa: F401
                               PrimitiveSet, generate, lattice_roots, load, save, straight_reach,
                               to_tables)


@dataclass(frozen=True)
class LatticeParams(SE2GridParams):
    primitives_file: str | None = param(None, "JSON primitive set to load (none = generate for "
                                        "the turning radius; see navfw.se2.lattice.save)",
                                        type=str)
    turns: int = param(2, "generated primitives turn by 1..turns lattice headings each way",
                       low=1, high=4)
    heuristic_weight: float = param(1.5, "f = g + weight * h: above 1 the search is greedier "
                                    "(faster, paths up to weight x longer in the worst case)",
                                    low=1.0)
    onto_lattice: bool = param(True, "start the search from full-lock arcs that bring an "
                               "off-lattice start heading onto the two nearest lattice headings "
                               "(false = apply the primitives from the start's own heading)")


class StateLattice(SE2GridPlanner):
    """State lattice: 16 headings, Dubins primitives between lattice poses, Hybrid-A*'s core."""

    Params: ClassVar[type] = LatticeParams

    def primitive_set(self, radius: float, resolution: float, reverse: bool) -> PrimitiveSet:
        key = ("set", radius, resolution, reverse)
        if key not in self._cache:
            if self.params.primitives_file:
                self._cache[key] = load(self.params.primitives_file, radius, resolution)
            else:
                self._cache[key] = generate(radius, resolution, reverse, self.params.turns)
        return self._cache[key]

    def _file_header(self) -> tuple[float, float]:
        """(turning radius, cell size) a primitives file was made for."""
        if "header" not in self._cache:
            try:
                with open(self.params.primitives_file) as handle:
                    data = json.load(handle)
                self._cache["header"] = (float(data["turning_radius"]), float(data["resolution"]))
            except (OSError, ValueError, KeyError, TypeError) as exc:
                raise errors.BadInput(f"lattice primitives file {self.params.primitives_file!r}:"
                                      f" {exc}") from None
        return self._cache["header"]

    def turning_radius(self, problem) -> float:
        """With a primitives file, the file's radius (its arcs are what the path drives; load()
        refuses one tighter than the robot's)."""
        radius = super().turning_radius(problem)
        if self.params.primitives_file:
            file_radius = self._file_header()[0]
            if file_radius < radius - 1e-9:
                raise errors.BadInput(f"lattice primitives file {self.params.primitives_file!r}"
                                      f" turns at {file_radius:g} m, tighter than the robot's "
                                      f"{radius:g} m")
            return file_radius
        return radius

    def resolution(self, problem, radius: float) -> float:
        """With a primitives file, the file's cell size (the lattice is made of its cells)."""
        if self.params.primitives_file:
            return self._file_header()[1]
        return super().resolution(problem, radius)

    def default_state_cell(self, prims: Primitives, resolution: float) -> float:
        """Blocks of LONG_STRAIGHT x LONG_STRAIGHT grid cells (per heading), or less when a
        loaded set's straights are shorter: keyed on single cells, the search told apart poses
        one straight step apart. On the trust suite's 11 car queries (4.2 x 2.4 m polygon,
        r_min 4 m, 0.1 m grid) 2,715 expansions instead of 21,747 (`across` 1,825 instead of
        17,053), paths 0.5 % longer in all; docs/se2.md."""
        return max(resolution, min(LONG_STRAIGHT * resolution, straight_reach(prims)))

    def endpoints(self, problem, model, start, goal, goal_headings, free_heading, radius, res,
                  reverse):
        """The base planner's search ends, the roots then brought onto the lattice's headings
        (navfw.se2.lattice.lattice_roots) so that the primitives' swept masks apply."""
        ends = super().endpoints(problem, model, start, goal, goal_headings, free_heading, radius,
                                 res, reverse)
        if isinstance(ends, Plan) or not self.params.onto_lattice:
            return ends
        p = self.params
        return lattice_roots(ends, model, radius, reverse, (p.reverse_penalty, p.turn_penalty),
                             p.change_penalty)

    def primitives(self, radius: float, resolution: float, reverse: bool) -> Primitives:
        key = ("tables", radius, resolution, reverse)
        if key not in self._cache:
            self._cache[key] = to_tables(self.primitive_set(radius, resolution, reverse))
        return self._cache[key]
