"""The controller on the shipped I-210 network (networks/real/i210_pasadena, cut from Flow's I-210
template, not built here), every vehicle controlled, at the starts where an earlier controller failed.

As in tests/test_real_i24.py: each test names what the earlier controller did at that start and the
change that brings it back (checked when the test was written: the same run with the change taken
out fails its assertion); the figures are the audit's, from SUMO's own positions over all pairs.
"""

from __future__ import annotations

import pytest
from invariants import Checks

from sumo_pcbf.runner import run
from sumo_pcbf.scenario import load_scenario

CONFIG = "networks/real/i210_pasadena/i210_pasadena.sumocfg"


def _run(seed: int, duration_s: float, checks: bool):
    overrides = [
        "simulation.warmup_s=60",
        "control.penetration=1.0",
        f"simulation.seed={seed}",
        f"simulation.duration_s={duration_s}",
        "output.trajectories=false",
    ]
    inspect = Checks(dt=0.4) if checks else None
    kwargs = inspect.kwargs() if inspect is not None else {}
    return run(load_scenario(None, overrides, sumocfg=CONFIG), progress=False, **kwargs).summary, inspect


@pytest.mark.sumo
def test_sumos_own_lane_changes_keep_out_of_a_neighbours_radius():
    """Seed 8: with SUMO's discretionary changes on (control.lane_changes = "all"), SUMO's lane
    changer, which asks for the follower's minGap, put a controlled car 7.49 m from another one
    (R_safe 7.5 m) at 168.4 s. Those changes are now shut while a change would land within the
    radius plus a metre (cosim.beside_too_close; without it: 1 safe-set violation in 170 s)."""
    s, checks = _run(8, 170, checks=True)
    assert s["collisions"] == 0
    assert s["safe_set_violations"] == 0 and checks.sumo.violations == 0


@pytest.mark.sumo
def test_a_leader_that_keeps_braking_does_not_push_its_follower_inside_r_safe():
    """Seed 3: a ramp car changed lanes 8.3 m behind a leader braking at about 1.9 m/s^2 in a
    queue; the rows, taking the leader's velocity as constant over each step, let it slip 18 cm
    inside R_safe from 425.6 s. A pair inside the rows' radius now gets the braking leader's
    velocity after one more such step (cosim.PcbfController._pair_rows; without it: 3 safe-set
    violations in 427 s)."""
    s, _ = _run(3, 427, checks=False)
    assert s["collisions"] == 0
    assert s["safe_set_violations"] == 0
