"""Seeded randomness for simulation: independent, reproducible streams per consumer.

Each consumer (robot motion, estimator, perturbations) gets its own stream spawned from the
run's seed, so adding an estimator does not change the robot's noise, and the same seed
always gives the same run. Normals are drawn in blocks because a scalar draw per step
would dominate the simulation loop.
"""

from __future__ import annotations

import numpy as np

_BLOCK = 4096


class Noise:
    """A seeded stream of random numbers with fast scalar standard-normal draws."""

    def __init__(self, generator: np.random.Generator) -> None:
        self.generator = generator
        self._buffer: list[float] = []
        self._next = 0

    def normal(self, std: float = 1.0) -> float:
        """One draw from N(0, std^2); 0.0 without consuming the stream when std is 0."""
        if std == 0.0:
            return 0.0
        if self._next >= len(self._buffer):
            self._buffer = self.generator.standard_normal(_BLOCK).tolist()
            self._next = 0
        value = self._buffer[self._next]
        self._next += 1
        return std * value


def streams(seed: int, names: tuple[str, ...]) -> dict[str, Noise]:
    """Independent Noise streams, one per name, all derived from `seed`."""
    children = np.random.SeedSequence(int(seed)).spawn(len(names))
    return {name: Noise(np.random.default_rng(child)) for name, child in zip(names, children)}
