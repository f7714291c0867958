"""navfw seeds to OMPL's global RNG seed (recorded in the plan's stats)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from navfw import errors
from navfw.ompl.discovery import modules


@dataclass
class _SeedHistory:
    seeds: list[int]


_SEEDS = _SeedHistory([])


#: The seeds OMPL planners accept: OMPL seeds a 32-bit Mersenne twister and rejects 0, so it
#: has 2^32 - 1 distinct seeds; navfw maps seed s to OMPL seed s + 1 one to one and refuses the
#: rest (reducing them modulo 2^32 made --seed 1 and --seed 4294967296 the same run).
MAX_SEED = 2**32 - 2


def ompl_seed_of(seed: int) -> int:
    """OMPL's seed for navfw seed `seed` (seed + 1); BadInput outside 0..MAX_SEED."""
    seed = int(seed)
    if not 0 <= seed <= MAX_SEED:
        raise errors.BadInput(f"--seed {seed}: OMPL planners take seeds 0 to {MAX_SEED} "
                              "(OMPL has 2^32 - 1 distinct seeds; navfw passes seed + 1)")
    return seed + 1


def seed_rng(seed: int) -> dict[str, Any]:
    """Seed OMPL's RNG for the next planner; returns what to record in the plan's stats.

    OMPL seeds every RNG it creates from one seed generator. `ou.RNG.setSeed` reseeds that
    generator; after the first RNG of the process exists OMPL logs "Changing seed now will not
    lead to deterministic sampling", but every planner navfw runs creates all its OMPL
    objects afresh right after this call, so the sequence of seeds it draws is the same as in a
    fresh process. tests/test_ompl_planners.py checks that claim (seed 1, 2, 1 in one process
    against a fresh process). The history is recorded so a result says when this happened.
    """
    ompl_seed = ompl_seed_of(seed)
    _, _, ou = modules()
    reseeded = bool(_SEEDS.seeds)
    ou.RNG.setSeed(ompl_seed)
    _SEEDS.seeds.append(ompl_seed)
    return {"ompl_seed": ompl_seed, "ompl_rng_reseeded_in_process": reseeded,
            "ompl_plans_in_process": len(_SEEDS.seeds)}
