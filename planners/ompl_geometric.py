"""OMPL's geometric planners as navfw planners: RRT*, PRM and every other one the wheel exposes.

Each named planner (rrtstar, prm, ...) declares its important OMPL parameters; every other
scalar setter the installed OMPL class has (found by introspection, see navfw.ompl.discovery.tunables)
is accepted too, so `--set planner.<name>=...` reaches all of OMPL's knobs. The generic `ompl`
planner reaches any geometric planner class of the installed OMPL by `--set planner.algorithm=...`.
The engine they share (OmplPlanner, OmplParams) is navfw.ompl.planner; OMPL itself is imported
only when a planner is built or run.
"""

from __future__ import annotations

from dataclasses import dataclass

from navfw import errors
from navfw.ompl import discovery
from navfw.ompl.planner import _GOAL_BIAS, _RANGE, _REWIRE, OmplParams, OmplPlanner, _opt, iterations
from navfw.params import param
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.ompl.planner import named_planners  # noqa: F401


# ------------------------------------------------------------------------- the named planners

@dataclass(frozen=True)
class RRTParams(OmplParams):
    iterations: int | None = iterations(25_000)
    range: float | None = _opt(_RANGE, float)
    goal_bias: float | None = _opt(_GOAL_BIAS, float, 0.0, 1.0)
    intermediate_states: bool | None = param(None, "keep the intermediate states of each "
                                             "extension in the tree (none = OMPL: false)", type=bool)


@dataclass(frozen=True)
class RRTConnectParams(OmplParams):
    iterations: int | None = iterations(40_000)
    range: float | None = _opt(_RANGE, float)
    intermediate_states: bool | None = param(None, "keep intermediate states (none = OMPL: false)",
                                             type=bool)


@dataclass(frozen=True)
class RRTstarParams(OmplParams):
    iterations: int | None = iterations(1_000)
    range: float | None = _opt(_RANGE, float)
    goal_bias: float | None = _opt(_GOAL_BIAS, float, 0.0, 1.0)
    rewire_factor: float | None = _opt(_REWIRE, float)
    k_nearest: bool | None = param(None, "rewire the k nearest instead of a radius (none = OMPL: "
                                   "true)", type=bool)
    delay_cc: bool | None = param(None, "delay collision checks of rewiring candidates (none = "
                                  "OMPL: true)", type=bool)
    tree_pruning: bool | None = param(None, "prune the tree by the best cost (none = OMPL: false)",
                                      type=bool)


@dataclass(frozen=True)
class PRMstarParams(OmplParams):
    iterations: int | None = iterations(2_500)
    milestones: int | None = param(None, "stop once the roadmap has this many vertices "
                                   "(deterministic with --seed, like iterations; none = no "
                                   "milestone budget)", type=int, low=1)


@dataclass(frozen=True)
class PRMParams(PRMstarParams):
    iterations: int | None = iterations(4_000)
    max_nearest_neighbors: int | None = _opt("neighbours each new milestone tries to connect "
                                             "to (none = OMPL: 10)", int, 1)


@dataclass(frozen=True)
class FMTParams(OmplParams):
    iterations: int | None = iterations(25_000)
    num_samples: int | None = _opt("samples drawn up front (none = OMPL: 1000)", int, 1)
    radius_multiplier: float | None = _opt("scale of the connection radius (none = OMPL: 1.1)", float)
    nearest_k: bool | None = param(None, "connect k nearest instead of a radius (none = OMPL: "
                                   "true)", type=bool)
    heuristics: bool | None = param(None, "use a cost-to-go heuristic (none = OMPL: false)", type=bool)
    extended_fmt: bool | None = param(None, "add samples when the first batch fails (none = "
                                      "OMPL: true)", type=bool)


@dataclass(frozen=True)
class BITstarParams(OmplParams):
    iterations: int | None = iterations(8_000)
    rewire_factor: float | None = _opt(_REWIRE, float)
    samples_per_batch: int | None = _opt("samples per batch (none = OMPL: 100)", int, 1)
    use_k_nearest: bool | None = param(None, "k-nearest instead of radius (none = OMPL: true)",
                                       type=bool)
    pruning: bool | None = param(None, "prune by the best cost (none = OMPL: true)", type=bool)


@dataclass(frozen=True)
class KPIECEParams(OmplParams):
    iterations: int | None = iterations(60_000)
    range: float | None = _opt(_RANGE, float)
    goal_bias: float | None = _opt(_GOAL_BIAS, float, 0.0, 1.0)
    border_fraction: float | None = _opt("fraction of expansions from border cells (none = "
                                         "OMPL: 0.9)", float, 0.0, 1.0)


@dataclass(frozen=True)
class BKPIECEParams(OmplParams):
    iterations: int | None = iterations(50_000)
    range: float | None = _opt(_RANGE, float)
    border_fraction: float | None = _opt("fraction of expansions from border cells (none = "
                                         "OMPL: 0.9)", float, 0.0, 1.0)


@dataclass(frozen=True)
class AORRTCParams(OmplParams):
    iterations: int | None = iterations(25_000)
    range: float | None = _opt(_RANGE, float)


class RRT(OmplPlanner):
    """OMPL RRT: rapidly-exploring random tree; stops at the first path (not optimal)."""

    Params = RRTParams
    ompl_class = "RRT"


class RRTConnect(OmplPlanner):
    """OMPL RRT-Connect: two trees grown towards each other; fast first path (not optimal)."""

    Params = RRTConnectParams
    ompl_class = "RRTConnect"


class RRTstar(OmplPlanner):
    """OMPL RRT*: asymptotically optimal RRT that rewires its tree for the whole budget."""

    Params = RRTstarParams
    ompl_class = "RRTstar"


class InformedRRTstar(OmplPlanner):
    """OMPL Informed RRT*: RRT* that samples only where a better path can lie once one is found."""

    Params = RRTstarParams
    ompl_class = "InformedRRTstar"


class SORRTstar(OmplPlanner):
    """OMPL SORRT*: sorted informed RRT*, a batch-ordered informed RRT*."""

    Params = RRTstarParams
    ompl_class = "SORRTstar"


class PRM(OmplPlanner):
    """OMPL PRM: probabilistic roadmap grown for the whole budget, searched after every round.

    Driven from the calling thread (navfw.ompl.roadmap), so any goal is safe and an
    iterations or milestones budget reproduces the run."""

    Params = PRMParams
    ompl_class = "PRM"


class PRMstar(OmplPlanner):
    """OMPL PRM*: asymptotically optimal PRM (connection count grows with the roadmap)."""

    Params = PRMstarParams
    ompl_class = "PRMstar"


class FMT(OmplPlanner):
    """OMPL FMT*: fast marching tree over a batch of samples (asymptotically optimal)."""

    Params = FMTParams
    ompl_class = "FMT"


class BFMT(OmplPlanner):
    """OMPL BFMT*: bidirectional fast marching tree."""

    Params = FMTParams
    ompl_class = "BFMT"


class BITstar(OmplPlanner):
    """OMPL BIT*: batch informed trees, an asymptotically optimal heuristic search of samples."""

    Params = BITstarParams
    ompl_class = "BITstar"


class KPIECE1(OmplPlanner):
    """OMPL KPIECE1: projection-grid exploration, good in high dimensions (not optimal)."""

    Params = KPIECEParams
    ompl_class = "KPIECE1"


class BKPIECE1(OmplPlanner):
    """OMPL BKPIECE1: bidirectional KPIECE (not optimal)."""

    Params = BKPIECEParams
    ompl_class = "BKPIECE1"


class LBKPIECE1(OmplPlanner):
    """OMPL LBKPIECE1: lazy bidirectional KPIECE, checks motions only on the found path."""

    Params = BKPIECEParams
    ompl_class = "LBKPIECE1"


class AORRTC(OmplPlanner):
    """OMPL AORRTC: asymptotically optimal RRT-Connect."""

    Params = AORRTCParams
    ompl_class = "AORRTC"


# ------------------------------------------------------------------------- any OMPL planner

@dataclass(frozen=True)
class GenericParams(OmplParams):
    # One iteration costs 1 us to 1 ms depending on the algorithm: no count fits them all, so
    # `ompl` keeps a 1 s time budget (set iterations for a reproducible run).
    time_limit: float = param(1.0, "wall-clock budget in seconds (not reproducible on its own: "
                              "add iterations for bit-identical runs)", low=1e-6)
    algorithm: str = param("RRTstar", "class name in ompl.geometric (e.g. PRM, BITstar); any "
                      "geometric planner of the installed OMPL; its setX() parameters are "
                      "accepted as --set planner.x=...")


class AnyOmpl(OmplPlanner):
    """Any geometric planner of the installed OMPL by class name (--set planner.algorithm=BITstar)."""

    Params = GenericParams

    def resolve_class_name(self) -> str:
        classes = discovery.geometric_planners()
        if self.params.algorithm not in classes:  # the user's value, not a broken plugin: exit 2
            from navfw.params import suggest

            raise errors.ParameterError(
                f"{self.label()}.algorithm: the installed OMPL has no geometric planner "
                f"{self.params.algorithm!r}{suggest(self.params.algorithm, list(classes))} "
                f"(it offers: {', '.join(classes)})")
        return self.params.algorithm


