"""The controller as a ``traci.StepListener``, for users who drive SUMO from their own TraCI script.

    import sumolib
    import traci
    from sumo_pcbf.scenario import load_scenario
    from sumo_pcbf.sumo.listener import PcbfStepListener

    config = "networks/real/i24_nashville/i24_nashville.sumocfg"
    traci.start([sumolib.checkBinary("sumo"), "-c", config, "--end", "120"])
    listener = PcbfStepListener(load_scenario(None, sumocfg=config))
    traci.addStepListener(listener)
    while traci.simulation.getMinExpectedNumber() > 0:
        traci.simulationStep()          # the listener controls the P-CBF vehicles after every step
    traci.close()

The scenario supplies the controller settings (control, nominal, estimator, adaptive) and the network
(its lane table must be that of the network SUMO runs); the user's script supplies everything else.
SUMO's step length must equal the scenario's ``simulation.step_length_s``: the listener checks.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

import traci

from ..cosim import PcbfController, StepRecord
from ..errors import SimulationError
from .geometry import LaneGeometry
from .lanegraph import build_lane_table

__all__ = ["PcbfStepListener"]


class PcbfStepListener(traci.StepListener):
    """Runs :class:`~sumo_pcbf.cosim.PcbfController` after every ``traci.simulationStep``."""

    def __init__(
        self, scenario: Any, seed: int | None = None, on_step=None, sim: ModuleType | None = None
    ) -> None:
        super().__init__()
        self.sim = sim if sim is not None else traci
        table = build_lane_table(scenario.network.net_file)
        geometry = LaneGeometry.from_net(scenario.network.net_file, table.lane_ids)
        seed = scenario.simulation.seed if seed is None else seed
        self.controller = PcbfController(
            scenario, table, geometry, seed, on_step=on_step, ballistic=self._ballistic()
        )
        self.records = 0
        self._checked = False

    def _ballistic(self) -> bool:
        """Whether the running SUMO uses the ballistic position update (the stop rows follow it)."""
        try:
            return str(self.sim.simulation.getOption("step-method.ballistic")).lower() == "true"
        except Exception:  # not started yet, or a SUMO without getOption: SUMO's default (Euler)
            return False

    def step(self, t: float = 0) -> bool:
        """Control every P-CBF vehicle for the next step; returning True keeps the listener."""
        if not self._checked:
            dt = self.sim.simulation.getDeltaT()
            if abs(dt - self.controller.dt) > 1e-9:
                raise SimulationError(
                    f"SUMO runs at {dt} s steps but the scenario's simulation.step_length_s "
                    f"is {self.controller.dt}"
                )
            self._checked = True
        rec: StepRecord = self.controller.step(self.sim)
        self.records += 1
        del rec
        return True
