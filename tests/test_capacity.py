"""The capacity study's plan and its report (sentences and tables computed from the data)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from sumo_pcbf.experiments.capacity_report import (
    capacity_table,
    is_capacity_sweep,
    variant_label,
    write_capacity_report,
)
from sumo_pcbf.experiments.sweep import load_sweep

REPO = Path(__file__).resolve().parents[1]
STUDIES = REPO / "scenarios" / "studies"


def test_the_shipped_capacity_study_plans_what_its_header_says():
    sweep = load_sweep(STUDIES / "capacity.toml")
    assert len(sweep.entries) == 360 and len(sweep.runs) == 348
    controllers = {e.params["control.controller"] for e in sweep.entries}
    assert controllers == {"sumo", "sumo-acc", "sumo-cacc", "pcbf", "pcbf-adaptive"}


def test_the_shipped_brake_test_plans_both_barriers():
    sweep = load_sweep(STUDIES / "brake_test.toml")
    assert len(sweep.runs) == 12
    assert {e.params["control.barrier"] for e in sweep.entries} == {"distance", "braking"}


def _frame(subject_flow: float, collisions: int = 0) -> pd.DataFrame:
    """Results of a small capacity sweep: the baseline, CACC and two P-CBF variants, two demand
    levels, two seeds; the braking variant carries ``subject_flow`` at the higher demand."""
    rows = []
    variants = [
        ("sumo", None, None, 5000.0),
        ("sumo-cacc", None, 0.6, 4500.0),
        ("pcbf-adaptive", "braking", 0.6, subject_flow),
        ("pcbf-adaptive", "distance", 0.6, 4200.0),
    ]
    k = 0
    for controller, barrier, gap, flow in variants:
        for demand in (4000.0, 6000.0):
            for seed in (1, 2):
                k += 1
                rows.append(
                    {
                        "run_id": f"r{k}" if controller != "sumo" else f"s{demand}{seed}",
                        "status": "ok",
                        "seed": seed,
                        "demand_veh_per_h": demand,
                        "control.controller": controller,
                        "control.barrier": barrier,
                        "nominal.time_gap_s": gap,
                        "control.penetration": 1.0,
                        "throughput_veh_per_h": (flow if demand == 6000.0 else 3900.0) + seed,
                        "collisions": collisions
                        if controller == "pcbf-adaptive" and barrier == "braking"
                        else 0,
                        "safe_set_violations": 0,
                        "infeasible_steps": 0,
                        "emergency_brakings": 3,
                        "forward_invariance_rate": 1.0,
                        "time_loss_by_flow_s:ramp": 12.0,
                        "flow_density": "[[3000.0, 30.0, 27.7]]",
                    }
                )
    frame = pd.DataFrame(rows)
    frame.attrs["param_keys"] = [
        "control.controller",
        "control.barrier",
        "nominal.time_gap_s",
        "control.penetration",
    ]
    frame.attrs["sweep"] = "test"
    return frame


def test_capacity_is_the_largest_mean_flow_over_the_ladder():
    table = capacity_table(_frame(5200.0))
    row = table[table["label"] == variant_label(("pcbf-adaptive", "braking", 0.6, None))].iloc[0]
    assert row["capacity_veh_per_h"] == pytest.approx(5201.5)
    assert row["at_demand_veh_per_h"] == 6000.0
    base = table[table["label"] == "sumo"].iloc[0]
    assert base["penetration"] == 0.0 and base["capacity_veh_per_h"] == pytest.approx(5001.5)


@pytest.mark.parametrize(
    ("flow", "collisions", "fragments"),
    [
        (5200.0, 0, ["(above: +4.0 %)", "(safe)"]),
        (4800.0, 0, ["(below, at the ladder's top: -4.0 %)", "(above)", "a lower bound"]),
        (3800.0, 0, ["capacity 3902 veh/h against", "(below: -22.0 %)", "(below)"]),
        (5050.0, 2, ["(equal within 2 %", "8 collisions", "(NOT safe)"]),
    ],
)
def test_the_verdict_follows_the_data(tmp_path, flow, collisions, fragments):
    frame = _frame(flow, collisions)
    assert is_capacity_sweep(frame)
    text = write_capacity_report(frame, tmp_path, plots=False).read_text()
    verdict = next(line for line in text.splitlines() if line.startswith("- **pcbf-adaptive, braking"))
    for fragment in fragments:
        assert fragment in verdict
    assert (tmp_path / "capacity.csv").is_file()


def test_a_second_nominal_acceleration_is_reported_against_the_subject(tmp_path):
    """The subject is the braking variant at the largest acceleration cap the study ran; a lower
    cap gets its own sentence, with its figures."""
    frame = _frame(5200.0)
    frame["nominal.accel_mps2"] = [2.5 if c.startswith("pcbf") else None for c in frame["control.controller"]]
    slow = frame[(frame["control.barrier"] == "braking")].copy()
    slow["nominal.accel_mps2"] = 1.5
    slow["throughput_veh_per_h"] -= 400.0
    slow["run_id"] = slow["run_id"] + "-slow"
    text = write_capacity_report(pd.concat([frame, slow]), tmp_path, plots=False).read_text()
    lines = text.splitlines()
    subject = next(line for line in lines if line.startswith("- **pcbf-adaptive, braking, 0.6 s, accel 2.5"))
    assert "capacity 5202 veh/h (at the top of the demand ladder: a lower bound)" in subject
    assert "(above: +4.0 %)" in subject
    lower = next(line for line in lines if line.startswith("- With the nominal controller's acceleration"))
    assert "capped at 1.5 m/s²" in lower and "carries 4802 veh/h" in lower and "(-7.7 % against 5202" in lower
    # 4802 against the baseline's 5002: -4 %, but reached at the ladder's top (a lower bound)
    assert "carries 4802 veh/h (at the top of the demand ladder: a lower bound)" in lower
    assert "5002 veh/h: below, at the ladder's top)" in lower
