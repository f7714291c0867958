"""The built-in `truth` estimator: the controller sees the true pose (the homework's assumption)."""

from __future__ import annotations

from navfw.interfaces import Estimator, Robot, World
from navfw.noise import Noise
from navfw.types import Command, RobotState


class TruthEstimator(Estimator):
    """Perfect localisation: the estimate is the true state."""

    def reset(self, world: World, robot: Robot, state: RobotState, noise: Noise) -> RobotState:
        return state

    def update(self, true_state: RobotState, command: Command, noise: Noise) -> RobotState:
        return true_state
