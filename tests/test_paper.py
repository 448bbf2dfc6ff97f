"""The paper's experiments (``sumo-pcbf paper``): the scenarios, the style definitions, and a fast SUMO
subset that asserts the paper's qualitative claims and thresholds (the full suite is the command)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sumo_pcbf.experiments import paper as P
from sumo_pcbf.experiments import paper_experiments, paper_runner
from sumo_pcbf.pcbf import kappa, validate_alpha
from sumo_pcbf.scenario import load_scenario

SCENARIOS = ("prediction.toml", "two_car.toml", "in_the_loop.toml")


# -- SUMO-free --------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SCENARIOS)
def test_paper_scenarios_load_at_the_papers_step(name):
    sc = load_scenario(P.scenario_path(name))
    assert sc.simulation.step_length_s == 0.01  # "10 steps = 0.1 s"
    assert sc.network.net_file.name == "merge_1lane.net.xml"
    assert sc.demand.route_file is not None and sc.demand.route_file.exists()
    assert sc.nominal.keep_headway is False  # pure cruise, as in the paper
    assert sc.control.penetration == 0.0 and sc.control.vehicle_styles  # scripted cars only
    assert sc.adaptive.reference_gap_m == 30.0


def test_weighted_alpha_has_the_same_strength_at_the_reference_gap():
    h_ref = 800.0
    for w in np.linspace(0.0, 1.0, 11):
        alpha = P.weighted_alpha(0.15, [1.0 - w, w], h_ref)
        validate_alpha(alpha)
        assert float(kappa(alpha, h_ref)) == pytest.approx(0.15 * h_ref, rel=1e-12)
    # All on h^3: kappa = gamma0 h_ref (h / h_ref)^3.
    alpha = P.weighted_alpha(0.2, [0.0, 1.0], h_ref)
    assert float(kappa(alpha, 2 * h_ref)) == pytest.approx(0.2 * h_ref * 8, rel=1e-12)


def test_prediction_styles_are_reproducible_and_include_the_special_cases():
    a = P.prediction_styles(800.0)
    b = P.prediction_styles(800.0)
    assert a == b and len(a) == P.PAPER["trials"]
    kinds = [s["kind"] for s in a]
    assert kinds.count("gamma*h") >= 1 and kinds.count("h^3") >= 1 and kinds.count("q=3") >= 1
    for s in a:
        validate_alpha(s["alpha"])
        assert len(s["alpha"]) == 3 and sum(s["weights"]) == pytest.approx(1.0)
        if s["kind"] == "gamma*h":
            assert s["alpha"][1:] == [0.0, 0.0]
        if s["kind"] == "h^3":
            assert s["alpha"][0] == 0.0 and s["alpha"][2] == 0.0
        if s["kind"] == "q=3":
            assert all(x > 0 for x in s["alpha"])
    assert {P.prediction_styles(800.0)[k]["kind"] for k in P.QUICK_TRIALS} == {"gamma*h", "h^3", "q=3"}


def test_segments_join_short_gaps_and_flips_name_the_change():
    t = np.round(np.arange(0, 1.0, 0.01), 2)
    mask = np.zeros(t.size, bool)
    mask[10:20] = True
    mask[21:30:2] = True  # chatter: every other step, joined
    mask[60:62] = True
    assert paper_runner._segments(t, mask) == [[0.1, 0.29], [0.6, 0.61]]
    rows = [{"w": 0.0, "order": "behind"}, {"w": 0.5, "order": "behind"}, {"w": 1.0, "order": "front"}]
    assert paper_experiments._flips(rows, "w") == [{"from": 0.5, "to": 1.0, "orders": ["behind", "front"]}]


def test_cli_parses_the_paper_command():
    from sumo_pcbf.cli import build_parser

    args = build_parser().parse_args(["paper"])
    assert args.out == "runs/paper" and args.only is None
    args = build_parser().parse_args(["paper", "--out", "x", "--only", "loop"])
    assert args.out == "x" and args.only == "loop"
    with pytest.raises(SystemExit):
        build_parser().parse_args(["paper", "--only", "nope"])


def test_run_paper_refuses_an_unknown_experiment(tmp_path):
    with pytest.raises(ValueError, match="only must be one of"):
        P.run_paper(tmp_path, only="nope")


# -- the fast SUMO subset ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    doc = P.run_paper(out, quick=True, figures=False)
    return out, doc


@pytest.mark.sumo
def test_quick_suite_writes_json_and_report(quick):
    out, doc = quick
    saved = json.loads((out / "paper.json").read_text())
    assert saved["experiments"] == list(P.EXPERIMENTS)
    assert {c["claim"] for c in saved["claims"]} == {c["claim"] for c in doc["claims"]}
    report = (out / "report.md").read_text()
    assert "| claim | paper | ours |" in report
    for claim in doc["claims"]:  # every row says what this run measured, next to the paper's value
        assert f"| {claim['claim']} | {claim['paper']} | {claim['ours']} |" in report


@pytest.mark.sumo
def test_the_claims_table_follows_the_data(quick, tmp_path):
    """Altered results give an altered table: the rows are generated, not printed whatever the data."""
    import copy

    from sumo_pcbf.experiments.paper_report import write_report

    out, doc = quick
    altered = copy.deepcopy(doc)
    altered["claims"][0]["ours"] = "999 (altered)"
    altered["claims"][0]["holds"] = not doc["claims"][0]["holds"]
    report = write_report(altered, tmp_path).read_text()
    assert "999 (altered)" in report and "999 (altered)" not in (out / "report.md").read_text()
    assert report != (out / "report.md").read_text()


@pytest.mark.sumo
def test_prediction_meets_the_papers_thresholds(quick):
    p = quick[1]["prediction"]
    assert p["n_converged"] == p["n_trials"] == len(P.QUICK_TRIALS)
    assert p["rmse"]["mean"] <= P.PAPER["rmse_mean"]
    assert p["rmse"]["max"] <= P.PAPER["rmse_mean"]  # the worst trial too
    assert p["binding_steps"]["median"] <= P.PAPER["converge_steps"]
    # The paper's own count: elapsed steps from the start of the interaction. The targets may
    # brake as hard as their rows ask (prediction.toml), so no step of it is lost to saturation.
    assert p["elapsed_steps"]["median"] <= P.PAPER["converge_steps"]
    assert p["a_min_mps2"] == -9.0
    assert {t["kind"] for t in p["trials"]} == {"gamma*h", "h^3", "q=3"}
    for t in p["trials"]:
        assert t["target_fallback_steps"] == 0
        assert t["final_converged"]
        assert t["steps_to_convergence"] >= t["binding_steps_to_convergence"] >= 5  # q + 1 first


@pytest.mark.sumo
def test_merge_order_flips_with_gamma(quick):
    c = quick[1]["classic"]
    orders = {r["gamma"]: r["order"] for r in c["linear"]}
    assert orders == {0.15: "behind", 0.5: "front"}
    front = next(r for r in c["linear"] if r["order"] == "front")
    behind = next(r for r in c["linear"] if r["order"] == "behind")
    assert front["ego_pass_s"] < front["other_pass_s"] and behind["ego_pass_s"] > behind["other_pass_s"]
    for r in c["linear"]:
        assert r["min_distance_m"] >= r["safety"]["r_safe_m"]


@pytest.mark.sumo
def test_merge_order_flips_with_the_weighting_and_spreads_wider_than_the_order(quick):
    w = quick[1]["weighting"]
    rows = {r["w"]: r for r in w["normalised"]}
    assert rows[0.0]["order"] == "behind" and rows[1.0]["order"] == "front"
    assert w["flips"]
    # An intermediate weighting behaves like neither pure form: the ego yields longest.
    assert rows[0.3]["ego_pass_s"] > max(rows[0.0]["ego_pass_s"], rows[1.0]["ego_pass_s"])
    assert w["spread_weighting"]["ego_pass_spread_s"] > w["spread_order_alone"]["ego_pass_spread_s"]


@pytest.mark.sumo
def test_prediction_in_the_loop_lets_both_pass_sooner(quick):
    lp = quick[1]["loop"]
    r = lp["result"]
    assert r["order_without"] == "behind" and r["order_with"] == "front"
    assert r["ego_reduction_pct"] > 0 and r["merger_reduction_pct"] > 0 and r["task_reduction_pct"] > 0
    # The ego predicted before it negotiated, from the merger's interaction with the slow car.
    w = lp["with"]
    assert w["ego_estimate_converged_s"] < w["negotiation"]["interval_s"][0]
    assert w["negotiation"]["merger_slow_binding"]
    assert w["ego_estimate_of_merger"][0] == pytest.approx(lp["styles"]["conservative"][0], rel=1e-9)
    assert lp["without"]["ego_estimate_converged_s"] is None


@pytest.mark.sumo
def test_every_run_is_collision_free_with_h_nonnegative(quick):
    doc = quick[1]
    for name in P.EXPERIMENTS:
        s = doc[name]["safety"]
        assert s["runs"] > 0
        assert s["collisions"] == 0, name
        assert s["violating_steps"] == 0 and s["safe_set_violations"] == 0, name
        assert s["min_h_controlled_m2"] >= 0, name
        assert s["min_h_mixed_m2"] is None or s["min_h_mixed_m2"] >= 0, name
    assert next(c for c in doc["claims"] if c["claim"].startswith("Safety"))["holds"]


@pytest.mark.sumo
def test_figures_are_written(quick, tmp_path):
    pytest.importorskip("matplotlib")
    from sumo_pcbf.experiments.paper_report import write_figures

    names = write_figures(quick[1], tmp_path)
    assert names == [
        "prediction_alpha.png",
        "classic_distance.png",
        "weighting_distance.png",
        "loop_timeline.png",
        "noise.png",
    ]
    for name in names:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_reduction_verdicts_have_a_stated_band():
    assert P.reduction_verdict(37.1, 39.6) == (True, "matches")
    assert P.reduction_verdict(30.3, 10.1) == (False, "same sign, different size")
    assert P.reduction_verdict(-3.0, 10.1) == (False, "differs")
    assert P.reduction_verdict(None, 10.1) == (None, "n/a")
    assert P.reduction_verdict(10.1 + P.BAND_PP, 10.1)[1] == "matches"


def test_loop_starts_are_seeded_and_in_their_stated_ranges():
    starts = P.loop_starts()
    assert starts == P.loop_starts() and len(starts) == P.LOOP_RANDOM_STARTS
    for st in starts:
        assert P.LOOP_EGO_POS_M[0] <= st["ego_pos_m"] <= P.LOOP_EGO_POS_M[1]
        for key in ("ego_speed_mps", "merger_speed_mps"):
            assert P.LOOP_SPEED_MPS[0] <= st[key] <= P.LOOP_SPEED_MPS[1]


@pytest.mark.sumo
def test_noise_experiment_reports_every_level_on_true_states(quick):
    from sumo_pcbf.experiments.paper_noise import HEADLINE_LEVEL

    nz = quick[1]["noise"]
    keys = {"position_noise_m", "speed_noise_mps", "latency_s", "rmse_mean", "rmse_max",
            "converged_fraction", "median_convergence_steps", "classification_accuracy"}  # fmt: skip
    assert [(e["position_noise_m"], e["latency_s"]) for e in nz["levels"]] == [(0.0, 0.0), HEADLINE_LEVEL]
    for e in nz["levels"]:
        assert keys <= set(e)
        assert e["safety"]["collisions"] == 0 and e["safety"]["violating_steps"] == 0
        assert e["safety"]["min_h_controlled_m2"] >= 0
    exact, noisy = nz["levels"]
    assert exact["converged_fraction"] == 1.0 and exact["classification_accuracy"] == 1.0
    assert exact["split_accuracy"] == 1.0  # exact estimates fall on their true side of the split
    assert exact["rmse_mean"] <= P.PAPER["rmse_mean"]
    # Noise costs accuracy but the adaptive rule still answers right.
    assert noisy["rmse_mean"] > exact["rmse_mean"] and noisy["classification_accuracy"] >= 2 / 3
    assert nz["true_answers"] and set(nz["true_answers"]) <= {"conservative", "aggressive"}


@pytest.mark.sumo
def test_the_pairwise_row_keeps_both_vehicles_safe_while_they_adapt(quick):
    """The paper's theorem: with the pairwise condition as a row, the two adapting cars stay in the
    safe set on true states, and the row is really applied."""
    pw = quick[1]["loop"]["pairwise"]
    assert pw["runs"] and pw["row_steps"] > 0
    assert pw["collisions"] == 0 and pw["violating_steps"] == 0 and pw["min_h_controlled_m2"] >= 0
    claim = next(c for c in quick[1]["claims"] if c["claim"].startswith("Pairwise condition"))
    assert claim["holds"]


@pytest.mark.sumo
def test_report_sentences_follow_the_data(quick, tmp_path):
    """Altered figures give altered sentences: the loop distribution, the noise table, the safety
    line, who adapts in the loop."""
    import copy

    from sumo_pcbf.experiments.paper_report import write_report

    doc = quick[1]
    (tmp_path / "a").mkdir()
    base = write_report(doc, tmp_path / "a").read_text()
    altered = copy.deepcopy(doc)
    altered["loop"]["distribution"]["slower_share"] = 0.777
    altered["noise"]["levels"][1]["classification_accuracy"] = 0.123
    altered["prediction"]["safety"]["violating_steps"] = 7
    altered["loop"]["adapting"] = []
    (tmp_path / "b").mkdir()
    report = write_report(altered, tmp_path / "b").read_text()
    assert "slower in 78 %" in report and "slower in 78 %" not in base
    assert "| 12 % |" in report and "| 12 % |" not in base
    assert "7 steps had `h < 0`" in report and "stayed non-negative" in base
    assert "The merger keeps its style throughout" in base and "The merger adapts too" in report


@pytest.mark.sumo
@pytest.mark.parametrize("adapting", ["ego", "merger"])
def test_only_the_listed_vehicles_adapt(adapting):
    """``adaptive.vehicles``: the listed vehicle may change style, the other keeps its own all run
    (the paper's prediction object runs a fixed P-CBF while the ego adapts to it)."""
    from sumo_pcbf import runner

    path = paper_runner.scenario_path("in_the_loop.toml")
    seen: dict[str, set[float]] = {"ego": set(), "merger": set()}

    def record(rec):
        for vid in seen:
            if vid in rec.ids:
                seen[vid].add(float(rec.alpha[rec.ids.index(vid), 0]))

    runner.run(
        path,
        overrides=[f'adaptive.vehicles=["{adapting}"]', "output.trajectories=false"],
        on_step=record,
        stop_when=lambda rec: rec.time_s >= 14.0,
    )
    fixed = "merger" if adapting == "ego" else "ego"
    assert seen[fixed] == {0.2}  # conservative throughout
    if adapting == "ego":  # the ego answers the conservative merger with the aggressive style
        assert seen["ego"] == {0.2, 0.5}


def test_the_committed_suite_meets_the_noise_and_exactness_targets():
    """``docs/paper/paper.json`` (what the README and the report quote) meets the targets: at zero
    noise the paper's RMSE and 10 elapsed steps (median), at 0.05 m / 0.05 m/s at least 90 % of the
    30 trials converged, 95 % answered right and on the right side of the split, the in-the-loop
    merge order kept in at least 90 % of the starts; no collision and h >= 0 on true states."""
    from pathlib import Path

    doc = json.loads((Path(__file__).resolve().parents[1] / "docs" / "paper" / "paper.json").read_text())
    paper, pred = doc["paper"], doc["prediction"]
    assert pred["rmse"]["mean"] <= paper["rmse_mean"]
    assert pred["elapsed_steps"]["median"] <= paper["converge_steps"]
    head = doc["noise"]["headline"]
    assert (head["position_noise_m"], head["speed_noise_mps"], head["trials"]) == (0.05, 0.05, 30)
    assert head["converged_fraction"] >= 0.9
    assert head["classification_accuracy"] >= 0.95 and head["split_accuracy"] >= 0.95
    dist = doc["loop"]["distribution"]
    assert dist["noise_runs"] >= 20 and dist["noise_same_order_share"] >= 0.9
    for name in doc["experiments"]:
        safety = doc[name]["safety"]
        assert safety["collisions"] == 0 and safety["violating_steps"] == 0, name
    assert all(c["holds"] for c in doc["claims"] if c["paper"] == "(not in the paper)")
