"""The controller on small networks of every road situation a user's network has (tests/netcases.py).

Each case runs from its own ``.sumocfg`` (as a user's network would), with every vehicle or half of
them controlled, and asserts inside the loop (tests/invariants.py): the realised acceleration is
the commanded one (or, in a yield zone, at most it), and no pair of controlled vehicles leaves the
safe set, checked by brute force over all pairs from SUMO's own positions. At the end: no collision,
no red-light crossing, no emergency stop, no vehicle standing on a lane for more than a minute, and
every vehicle arrived at the end of its own route.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from invariants import Checks
from netcases import CASES, build_case

from sumo_pcbf import cosim
from sumo_pcbf.runner import run
from sumo_pcbf.scenario import load_scenario

pytestmark = [pytest.mark.sumo, pytest.mark.slow]

MAX_STANDING_S = 60.0


def _run_case(
    name: str, penetration: float, tmp_path, controller: str = "pcbf-adaptive", more: tuple[str, ...] = ()
):
    case = build_case(name, tmp_path / "net")
    # A minute more than the demand needs with SUMO's drivers, so every vehicle can arrive.
    overrides = ["simulation.warmup_s=0", f"simulation.duration_s={case.duration_s + 60}"]
    overrides += [f'control.controller="{controller}"', f"control.penetration={penetration}", *more]
    scenario = load_scenario(None, overrides, sumocfg=case.sumocfg)
    checks = Checks()
    result = run(scenario, out_dir=tmp_path / "out", progress=False, **checks.kwargs())
    trips = [t.attrib for t in ET.parse(tmp_path / "out" / "sumo" / "tripinfo.xml").getroot()]
    return case, result.summary, checks, trips


@pytest.mark.parametrize("penetration", [1.0, 0.5])
@pytest.mark.parametrize("name", CASES)
def test_case_is_safe_lawful_and_flowing(name, penetration, tmp_path):
    case, s, checks, trips = _run_case(name, penetration, tmp_path)
    assert s["status"] == "ok"
    assert s["cavs_inserted"] > 0
    assert s["collisions"] == 0
    assert s["safe_set_violations"] == 0 and checks.sumo.violations == 0
    assert s["red_light_violations"] == 0
    assert s["emergency_stops"] == 0
    assert s["teleports"] == 0
    assert s["max_standing_s"] <= MAX_STANDING_S, s["max_standing_s"]
    # Every vehicle reached the end of its own route (off-ramps and branches included).
    assert len(trips) == s["vehicles_inserted"] > 0
    wrong = [
        t["id"] for t in trips if t["arrivalLane"].rsplit("_", 1)[0] != case.exits[t["id"].rpartition(".")[0]]
    ]
    assert not wrong
    # The audit saw exactly the unsafe pairs a brute-force check from SUMO's positions saw.
    assert checks.audit_unsafe == checks.sumo.unsafe_steps
    assert checks.loop.checked_accel > 100


def test_red_light_stops_every_controlled_vehicle(tmp_path):
    """On the ramp meter, controlled ramp vehicles stop at red (counted by the audit: 0 crossings)
    and the stop rows were used."""
    case, s, _checks, trips = _run_case("ramp_metering", 1.0, tmp_path)
    assert case.tls_ids and s["stop_row_steps"] > 0
    assert s["red_light_violations"] == 0
    ramp = [t for t in trips if t["id"].startswith("ramp.")]
    assert ramp and max(float(t["waitingTime"]) for t in ramp) > 1.0  # someone waited at red


def test_a_car_that_would_reach_a_yellow_signal_after_red_stops_for_it(tmp_path):
    """The yellow comes on where the car can neither stop at a_min nor reach the line before red
    (tests/netcases.py, yellow_dilemma): it stops, braking harder than a_min but within its
    emergencyDecel (going on, the rule before, crossed the line on red)."""
    case, s, _checks, trips = _run_case("yellow_dilemma", 1.0, tmp_path)
    assert case.tls_ids and s["stop_row_steps"] > 0
    assert s["red_light_violations"] == 0
    assert s["emergency_stops"] == 0 and s["collisions"] == 0
    assert float(trips[0]["waitingTime"]) > 20.0  # it waited through the red


@pytest.mark.parametrize("handover", [True, False])
def test_standing_at_an_acceleration_lanes_end_hands_the_change_to_sumo(handover, tmp_path, monkeypatch):
    """Controlled ramp cars among SUMO's drivers on a 90 m acceleration lane beside a dense lane:
    a car stopped at the lane's end, held back only by SUMO-driven followers, leaves the change to
    SUMO, whose drivers then open a gap. Without the hand-over (threshold below any speed) a car
    stands there for tens of seconds, which shows the test can fail."""
    if not handover:
        monkeypatch.setattr(cosim, "HANDOVER_MPS", -1.0)
    _case, s, checks, trips = _run_case(
        "short_accel_lane", 1.0, tmp_path, more=('control.vtypes=["ramp_car"]',)
    )
    assert s["cavs_inserted"] > 5 and s["cavs_inserted"] < s["vehicles_inserted"]
    assert s["collisions"] == 0 and s["emergency_stops"] == 0 and s["teleports"] == 0
    assert s["safe_set_violations"] == 0 and checks.sumo.violations == 0
    assert len(trips) == s["vehicles_inserted"]
    if handover:
        assert s["max_standing_s"] <= 10.0, s["max_standing_s"]
    else:
        assert s["max_standing_s"] > 20.0, s["max_standing_s"]


def test_audit_matches_brute_force_where_pairs_are_unsafe():
    """SUMO's own drivers follow closer than a 20 m radius: the audit's unsafe pairs equal a
    brute-force all-pairs check from SUMO's positions at every step, and there are some."""
    overrides = ['control.controller="sumo"', "control.penetration=1.0", "control.r_safe_m=20.0"]
    overrides += ["simulation.duration_s=120", "simulation.warmup_s=0", "adaptive.reference_gap_m=30.0"]
    checks = Checks(strict=False, r_safe=20.0)
    run(None, overrides=overrides, progress=False, **checks.kwargs())
    assert sum(checks.sumo.unsafe_steps) > 10
    assert checks.audit_unsafe == checks.sumo.unsafe_steps


@pytest.mark.parametrize(("name", "step"), [("ramp_metering", 0.05), ("ramp_metering", 0.5), ("trucks", 0.5)])
def test_step_lengths_from_0_05_to_0_5(name, step, tmp_path):
    """The same guarantees at SUMO's other common step lengths (stop rows and margins follow dt)."""
    case = build_case(name, tmp_path / "net")
    overrides = ["simulation.warmup_s=0", f"simulation.duration_s={case.duration_s + 60}"]
    overrides += [f"simulation.step_length_s={step}", "control.penetration=1.0"]
    checks = Checks(dt=step)
    result = run(load_scenario(None, overrides, sumocfg=case.sumocfg), progress=False, **checks.kwargs())
    s = result.summary
    assert s["step_length_s"] == step
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0 and checks.sumo.violations == 0
    assert s["red_light_violations"] == 0 and s["emergency_stops"] == 0
    assert s["vehicles_arrived"] == s["vehicles_inserted"] > 0
    assert s["max_standing_s"] <= MAX_STANDING_S


def test_control_vtypes_and_each_vehicle_its_own_limits(tmp_path):
    """Only the named vTypes are controlled; a controlled truck brakes within its vType's decel."""
    case = build_case("trucks", tmp_path / "net")
    seen = {"truck_bounds": set(), "controlled": set()}

    def on_step(rec):
        for k in np.flatnonzero(rec.controlled):
            seen["controlled"].add(rec.ids[k])
            if "truck" in rec.ids[k]:
                seen["truck_bounds"].add(float(rec.a_min[k]))

    base = ["simulation.warmup_s=0", "control.penetration=1.0", "simulation.duration_s=120"]
    run(load_scenario(None, base, sumocfg=case.sumocfg), progress=False, on_step=on_step)
    assert seen["truck_bounds"] == {-3.5}  # the truck vType's decel, inside the scenario's -4.5
    seen["controlled"].clear()
    cars_only = load_scenario(None, [*base, 'control.vtypes=["car"]'], sumocfg=case.sumocfg)
    summary = run(cars_only, progress=False, on_step=on_step).summary
    assert seen["controlled"] and not any("truck" in vid for vid in seen["controlled"])
    assert summary["cavs_inserted"] == len(seen["controlled"])


def test_throughput_without_a_counting_edge_is_arrivals_per_hour(tmp_path):
    case = build_case("lane_drop", tmp_path / "net")
    scenario = load_scenario(None, ["simulation.warmup_s=30"], sumocfg=case.sumocfg)
    assert not scenario.network.count_edges
    s = run(scenario, out_dir=tmp_path / "out", progress=False).summary
    assert s["throughput_counted_at"] == "arrivals"
    trips = ET.parse(tmp_path / "out" / "sumo" / "tripinfo.xml").getroot()
    late = sum(float(t.get("arrival")) >= 30.0 for t in trips)
    assert late > 0
    assert s["throughput_veh_per_h"] == pytest.approx(late * 3600.0 / (s["duration_s"] - 30.0))
