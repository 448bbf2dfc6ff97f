"""The brake test: random hard-braking events of any vehicle, seeded, free of SUMO.

``[disturbance]`` (:class:`sumo_pcbf.scenario.DisturbanceConfig`): every vehicle that is not
braking already starts an event in a step with probability ``p = rate_per_vehicle_hour * dt / 3600``;
for ``duration_s`` it then brakes at ``min(decel_mps2, emergencyDecel)`` [m/s^2] down to a stop,
whatever its driver or controller would do. The draws come from a generator seeded by the run's
seed and the step number and are taken in the order of the vehicles' registry ids, so the same seed
gives the same events.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["BrakeEvents"]

_STREAM = 0xB4A4E  # separates these draws from the run's other seeded streams


class BrakeEvents:
    """Which vehicles brake in a hard-braking event this step, and how hard."""

    def __init__(self, config, dt: float, seed: int) -> None:
        self.p = float(config.rate_per_vehicle_hour) * dt / 3600.0
        self.decel = float(config.decel_mps2)
        self.steps = max(1, round(float(config.duration_s) / dt))
        self.seed = int(seed)
        self.until = np.zeros(64, dtype=np.int64)  # per registry id: first step after its event
        self.started = 0

    def step(self, step_index: int, uid: NDArray[np.intp]) -> NDArray[np.bool_]:
        """Vehicles ``uid`` (registry ids present this step) braking in an event now."""
        if uid.size and int(uid.max()) >= self.until.size:
            self.until = np.pad(
                self.until, (0, max(2 * self.until.size, int(uid.max()) + 1) - self.until.size)
            )
        free = self.until[uid] <= step_index
        order = np.argsort(uid, kind="stable")
        draws = np.empty(uid.size)
        draws[order] = np.random.default_rng([self.seed, _STREAM, step_index]).random(uid.size)
        start = free & (draws < self.p)
        self.until[uid[start]] = step_index + self.steps
        self.started += int(np.count_nonzero(start))
        return self.until[uid] > step_index

    def decel_of(self, emergency_decel: NDArray[np.float64]) -> NDArray[np.float64]:
        """The event's deceleration [m/s^2] for vehicles with these emergency decelerations."""
        return np.minimum(self.decel, emergency_decel)
