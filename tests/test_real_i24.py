"""The controller on the shipped I-24 network (networks/real/i24_nashville, cut from Flow's I-24
template, not built here), every vehicle controlled, at the starts where an earlier controller failed.

Each test names what the earlier controller did at that start and the switch that brings it back
(checked when the test was written: the same run with the feature taken out fails its assertion);
the assertions are the issue's targets, counted by the audit from SUMO's own positions inside the loop.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from invariants import Checks

from sumo_pcbf.runner import run
from sumo_pcbf.scenario import load_scenario
from sumo_pcbf.sumo.lanegraph import build_lane_table
from sumo_pcbf.sumo.observe import _sequence_end

CONFIG = "networks/real/i24_nashville/i24_nashville.sumocfg"
NET = "networks/real/i24_nashville/i24_nashville.net.xml"


def _run(seed: int, duration_s: float, *more: str, checks: bool = True):
    """The run's summary and, with ``checks``, the in-loop checks (a brute-force all-pairs check
    from SUMO's positions at every step: several times the run's own time, so only on short runs;
    the summary's figures are the audit's, over all pairs from SUMO's positions too)."""
    overrides = [
        "simulation.warmup_s=60",
        "control.penetration=1.0",
        f"simulation.seed={seed}",
        f"simulation.duration_s={duration_s}",
        *more,
    ]
    inspect = Checks(dt=0.4) if checks else None
    kwargs = inspect.kwargs() if inspect is not None else {}
    result = run(load_scenario(None, overrides, sumocfg=CONFIG), progress=False, **kwargs)
    return result.summary, inspect


@pytest.mark.sumo
@pytest.mark.parametrize("time_gap", ["1.2", "1.0"])
def test_shorter_time_gaps_brake_in_time_for_a_slow_queue(time_gap):
    """Seed 1, nominal time gap 1.2 s: a car at 33.6 m/s closed on a leader braking from 17 m/s
    115 m ahead, the ACC law weighed the large gap against the closing speed and braked 0.8 s too
    late (collision at 88.4 s). The nominal's time gap now covers the braking-distance difference
    behind a route leader (cosim.braking_gap; without it: 5 safe-set violations in 100 s)."""
    s, checks = _run(1, 100, f"nominal.time_gap_s={time_gap}")
    assert s["collisions"] == 0
    assert s["safe_set_violations"] == 0 and checks.sumo.violations == 0
    assert s["emergency_stops"] == 0


@pytest.fixture(scope="module")
def i24_table():
    return build_lane_table(NET)


def _vehicle(route_last: str, distance: float):
    return SimpleNamespace(
        getRoute=lambda vid: ("180933392#1", "173720363#1-AddedOnRampEdge", route_last),
        getDrivingDistance=lambda vid, edge, pos: distance,
    )


def test_sequence_end_of_a_ramp_lane_is_the_acceleration_lanes_end(i24_table):
    """On the ramp, getBestLanes continues the lane to the acceleration lane (its last lane): the
    end is lanepos + SUMO's driving distance to that lane's end; where the continuation reaches the
    route's last edge (the vehicle arrives there) or SUMO finds no way, there is none."""
    accel = "173720363#1-AddedOnRampEdge_0"
    length = float(i24_table.length[i24_table.index_of([accel])[0]])
    assert length == pytest.approx(94.5, abs=0.1)
    asked = []
    V = _vehicle("173720363#2", 130.0)
    V.getDrivingDistance = lambda vid, edge, pos: asked.append((edge, pos)) or 130.0
    assert _sequence_end(V, "car", i24_table, ("180933392#1_0", accel), 400.0) == 530.0
    assert asked == [("173720363#1-AddedOnRampEdge", length)]
    route_end = _vehicle("173720363#1-AddedOnRampEdge", 130.0)
    assert _sequence_end(route_end, "car", i24_table, ("180933392#1_0", accel), 400.0) == np.inf
    assert _sequence_end(_vehicle("x", -1073741824.0), "car", i24_table, (accel,), 0.0) == np.inf
    assert _sequence_end(_vehicle("x", 5.0), "car", i24_table, (), 0.0) == np.inf
    assert _sequence_end(_vehicle("x", 5.0), "car", i24_table, ("no_such_lane_0",), 0.0) == np.inf


@pytest.mark.sumo
@pytest.mark.slow
def test_no_lane_change_inside_a_junction_the_gate_has_not_opened():
    """Seed 3: SUMO's strategic changer moved a car on the internal lanes of the deceleration-lane
    junction into the lane a car had just passed on, 7.4 m behind it (a violation at 408.0 s):
    the route view asks for changes on normal lanes only, so no gate had seen it. Inside a
    junction only a change the gate opened is allowed now (without it: 1 violation)."""
    s, _ = _run(3, 410, checks=False)
    assert s["safe_set_violations"] == 0
    assert s["collisions"] == 0 and s["emergency_stops"] == 0


@pytest.mark.sumo
def test_a_ramp_truck_keeps_its_stop_row_through_the_junction():
    """Seed 6: a truck (decel 3 m/s^2) at 23.5 m/s kept able to stop before the end of the
    acceleration lane while on the ramp, but on the junction's internal lane getBestLanes has no
    entry, the stop row went, and it reached the acceleration lane 4.4 m/s^2 of braking from its
    end (an emergency stop at 40 s). The sequence now goes on through the junction to the lane it
    was heading for (without that: 1 emergency stop)."""
    s, _ = _run(6, 45, "simulation.warmup_s=0", checks=False)
    assert s["emergency_stops"] == 0
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0
