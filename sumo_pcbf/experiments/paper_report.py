"""``report.md`` and the PNG figures of ``sumo-pcbf paper`` (from what ``paper.json`` holds).

Figures, in the paper's style:

- ``prediction_alpha.png``: the learned ``alpha`` over time against the truth (experiment 1), with
  every trial's steps to convergence and RMSE;
- ``classic_distance.png``: inter-vehicle distance over time with the ``R_safe`` line, for the classic
  CBF ``gamma h`` over ``gamma`` (top) and ``h`` against ``h^3`` (bottom) (experiment 2);
- ``weighting_distance.png``: the same for the weightings of ``[h, h^3]``, with the ego's pass time
  against the weight and where the merge order flips (experiment 3);
- ``loop_timeline.png``: without and with prediction, the negotiation interval and the merge-pass
  markers, and both cars' speeds (experiment 4).

matplotlib is imported only in :func:`write_figures` (the ``plot`` extra).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

__all__ = ["write_figures", "write_report"]

PLOT_HINT = 'pip install "sumo-pcbf[plot]"'
EGO_COLOR = "#1f5fbf"
MERGER_COLOR = "#c8102e"
SLOW_COLOR = "#7f7f7f"
TRUTH_COLOR = "#ff7f0e"
NEGOTIATION_COLOR = "#2ca02c"


# ---------------------------------------------------------------------------------------------
# Formatting
# ---------------------------------------------------------------------------------------------
def _f(x: Any, spec: str = ".2f", unit: str = "") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:{spec}}{unit}"


def _alpha(a: list[float] | None) -> str:
    if a is None:
        return "–"
    while len(a) > 1 and a[-1] == 0.0:
        a = a[:-1]
    return "[" + ", ".join(f"{x:.4g}" for x in a) + "]"


def _table(header: list[str], rows: list[list[str]], align: str | None = None) -> list[str]:
    align = align or "l" * len(header)
    sep = ["---:" if c == "r" else "---" for c in align]
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join(sep) + " |"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def _holds(h: bool | None) -> str:
    return {True: "holds", False: "**differs**", None: "–"}[h]


def _verdict(c: dict[str, Any]) -> str:
    """The claim's verdict (``matches``, ``same sign, different size``, ...), bold unless it holds."""
    v = c.get("verdict") or _holds(c["holds"])
    return v if c["holds"] else f"**{v.strip('*')}**" if c["holds"] is False else v


def _safety_rows(doc: dict[str, Any]) -> list[list[str]]:
    names = {
        "prediction": "1 prediction",
        "classic": "2 classic CBF",
        "weighting": "3 weighting",
        "loop": "4 in the loop",
    }
    rows = []
    for key in ("prediction", "classic", "weighting", "loop"):
        if key not in doc:
            continue
        s = doc[key]["safety"]
        rows.append(
            [
                names[key],
                str(s["runs"]),
                str(s["collisions"]),
                str(s["violating_steps"]),
                _f(s["min_h_controlled_m2"], ".1f"),
                _f(s["min_h_mixed_m2"], ".1f"),
                _f(s["min_pair_distance_m"], ".2f"),
                f"{s['infeasible_steps']} ({s['relaxed_steps']} / {s['fallback_steps']})",
                str(s["runs_with_infeasible_steps"]),
                str(s["infeasible_at_start"]),
            ]
        )
    return rows


# ---------------------------------------------------------------------------------------------
# report.md
# ---------------------------------------------------------------------------------------------
def write_report(doc: dict[str, Any], out: Path) -> Path:
    """Write ``out/report.md`` from the suite's results (``paper.json``'s content)."""
    lines = _header_section(doc) + _claims_section(doc) + _setup_section(doc)
    sections = (
        ("prediction", _prediction_section),
        ("classic", _classic_section),
        ("weighting", _weighting_section),
        ("loop", _loop_section),
        ("noise", _noise_part),
    )
    for key, section in sections:
        if doc.get(key):
            lines += section(doc, doc[key])
    lines += _safety_section(doc)
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _header_section(doc: dict[str, Any]) -> list[str]:
    """Title, what the report is and how to regenerate it."""
    lines: list[str] = []
    add = lines.append
    add("# The paper's experiments in SUMO")
    add("")
    add(
        "Lyu, Luo, Dolan: *Adaptive Safe Merging Control for Heterogeneous Autonomous Vehicles using "
        "Parametric Control Barrier Functions*, reproduced with this repository's `sumo-pcbf` on "
        f"SUMO {doc['sumo_version']}: every number below comes from real "
        "SUMO co-simulations of the scenarios in `scenarios/paper/` (the paper's single-lane zipper "
        "merge `networks/merge_1lane.net.xml`, 0.01 s steps). Regenerate with"
    )
    add("")
    only = "" if len(doc["experiments"]) > 1 else f" --only {doc['experiments'][0]}"
    add(f"    sumo-pcbf paper --out DIR{only}")
    add("")
    add(
        f"({doc['wall_time_s']:.0f} s with {doc['workers']} SUMO processes at a time"
        + ("; the fast test subset" if doc.get("quick") else "")
        + "). `paper.json` holds every figure of this report; the PNGs are next to it."
    )
    add("")
    return lines


def _claims_section(doc: dict[str, Any]) -> list[str]:
    """The paper's claims against ours."""
    lines: list[str] = []
    add = lines.append
    add("## The paper's claims against ours")
    add("")
    rows = [[c["claim"], c["paper"], c["ours"], _verdict(c), c["note"]] for c in doc["claims"]]
    lines += _table(["claim", "paper", "ours", "", "why / note"], rows)
    add("")
    return lines


def _setup_section(doc: dict[str, Any]) -> list[str]:
    """The setup the paper leaves open."""
    lines: list[str] = []
    add = lines.append
    add("## Setup (the paper gives none of these numbers; chosen and documented here)")
    add("")
    add(
        "- **Geometry and dynamics.** Single-lane main road and 15° ramp meeting at the zipper merge "
        "point (300, 0); every car is 5 m long and cruises at 15 m/s (nominal: pure cruise, "
        "`keep_headway = false`, as in the paper). `R_safe = 10 m` between centres (5 m bumper gap), "
        f"accelerations in [{_f(doc.get('prediction', {}).get('a_min_mps2'), 'g')}, 2.5] m/s² in "
        "experiment 1 (the target may brake as hard as its row asks, up to its emergencyDecel, so "
        "that it follows its P-CBF from the step its row first binds) and [-4.5, 2.5] m/s² in the "
        "others, conflict horizon 400 m (the whole approach, so every pair exists from t = 0 and "
        "every start state satisfies its rows)."
    )
    add(
        "- **Styles.** `kappa(h) = alpha . [h, h^3, h^5]` with `h = d² - R²` in m². Weights are given on "
        "the basis normalised at the 30 m reference gap (`h_ref = 800 m²`, the adaptive rule's "
        "yardstick): `alpha_p = gamma0 w_p / h_ref^(2p-2)`, so every weighting has the same "
        "`kappa(h_ref)`. In SI units `h^3` is `h²` = 6.4e5 times `h` at 30 m, and weights summing to "
        "1 put every `w > 1e-6` on the cubic term; the SI reading is run as well and shown."
    )
    est = (doc.get("prediction") or {}).get("estimator") or {}
    add(
        f"- **Estimator** (`prediction.toml`, `in_the_loop.toml`): `q = {est.get('q', 3)}`, "
        f"`envelope_tol = {est.get('envelope_tol', 1e-11):g}`, `converge_updates = "
        f"{est.get('converge_updates', 4)}` instead of the package defaults 1e-9 and 3: at 0.01 s steps "
        "a few consecutive samples of a car that is *not* bound by its row lie on a smooth curve, and "
        "the tighter settings ask more of a fit before it counts. Experiment 4's ablation rows run the "
        "package defaults and state what they do there."
    )
    add("")

    return lines


def _prediction_section(doc: dict[str, Any], p: dict[str, Any]) -> list[str]:
    """Experiment 1."""
    lines: list[str] = []
    add = lines.append
    add("## 1. Style prediction (`prediction.toml`)")
    add("")
    add(
        "The target (main road) yields to two ramp cars whose style `kappa = 1e-3 h^3` lets them "
        "keep their speed; an observer 50 m behind it estimates the target's `alpha` from what it "
        "sees (positions, speeds). 30 trials with random styles, `gamma0 ~ U(0.15, 0.3)` 1/s on "
        "the normalised basis: 5 × `gamma h` alone, 5 × `h^3` alone, 10 random two-term, 10 random "
        "three-term (seeded). *RMSE*: of the final estimate against the truth, over `alpha_1..3` in "
        "the paper's units. *Binding steps*: steps at which the target's row binds with its "
        "acceleration inside its bounds (the samples the regression can use), from the first one to "
        "the one that made the estimate converge. *Control steps*: every step in that span, "
        "including steps at which the target brakes at `a_min` (its row cannot bind; no information)."
    )
    add("")
    rm, bs, cs = p["rmse"], p["binding_steps"], p["control_steps"]
    es = p.get("elapsed_steps") or cs
    add(
        f"**{p['n_converged']}/{p['n_trials']} converged** (converged at the end of the "
        f"run: {p['n_final_converged']}/{p['n_trials']}). RMSE mean {_f(rm['mean'], '.2e')}, median "
        f"{_f(rm['median'], '.2e')}, worst {_f(rm['max'], '.2e')} (trial {rm['max_trial']}); the "
        f"paper: mean {doc['paper']['rmse_mean']:.2e}. Largest relative error of the normalised weights "
        f"{_f(p['relative_error']['max'], '.1e')}. Binding steps to convergence: mean "
        f"{_f(bs['mean'], '.1f')}, median {_f(bs['median'], '.0f')}, worst {_f(bs['max'], '.0f')} "
        f"(trial {bs['max_trial']}); elapsed steps from the target's first binding step to the "
        f"first converged estimate the observer holds, the paper's count: median "
        f"{_f(es['median'], '.0f')}, worst {_f(es['max'], '.0f')} (trial {es['max_trial']}); the "
        f"paper: {doc['paper']['converge_steps']} steps."
    )
    add("")
    header = [
        "trial",
        "kind",
        "gamma0",
        "true alpha",
        "final estimate",
        "RMSE",
        "rel. error",
        "binding steps",
        "elapsed steps",
        "a_min steps",
    ]
    rows = [
        [
            str(t["trial"]),
            t["kind"],
            _f(t["gamma0"], ".3f"),
            _alpha(t["true_alpha"]),
            _alpha(t["final_alpha"]),
            _f(t["rmse"], ".1e"),
            _f(t["relative_error"], ".1e"),
            _f(t["binding_steps_to_convergence"], "d"),
            _f(t.get("elapsed_steps_to_convergence", t["steps_to_convergence"]), "d"),
            str(t["target_fallback_steps"]),
        ]
        for t in p["trials"]
    ]
    lines += _table(header, rows, "rlrllrrrrr")
    add("")
    sat = [t for t in p["trials"] if (t["target_fallback_steps"] or 0) > 0]
    if sat:
        kinds = sorted({t["kind"] for t in sat})
        add(
            f"{len(sat)} of {p['n_trials']} targets ({', '.join(kinds)}) brake at `a_min` for up to "
            f"{max(t['target_fallback_steps'] for t in sat)} steps as their row first binds (their "
            "`kappa` falls steeply as `h` shrinks, faster than bounded braking can follow): those "
            "steps carry no information about the style, which is why their elapsed steps exceed "
            "their binding steps."
        )
    add("")
    add("![learned alpha](prediction_alpha.png)")
    add("")

    return lines


def _classic_section(doc: dict[str, Any], c: dict[str, Any]) -> list[str]:
    """Experiment 2."""
    lines: list[str] = []
    add = lines.append
    add("## 2. Classic CBF sweep (`two_car.toml`)")
    add("")
    add(
        "Ego on the main road, merger on the ramp with `kappa = 0.2 h`; both start 291.7 m from the "
        "merge point at 15 m/s. The ego's style is varied: `gamma h` over `gamma`, `gamma h^3` on "
        "the normalised basis (same `kappa` at the 30 m reference gap as `gamma h`) and literally "
        "in SI units. *front*: the ego passes the merge point first; *deadlock*: neither passes "
        "within the 25 s run."
    )
    add("")
    lines += _sweep_table(c["linear"] + c["cubic_normalised"] + c["cubic_si"], "gamma")
    add("")
    flips = ", ".join(
        f"between {f['from']:g} and {f['to']:g} ({f['orders'][0]} → {f['orders'][1]})"
        for f in c["flips_gamma_h"]
    )
    fronts = [r for r in c["linear"] if r["order"] == "front"]
    same = fronts and len({r["ego_pass_s"] for r in fronts}) == 1
    deadlocks = [f"{r['gamma']:g}" for r in c["linear"] if r["order"] == "deadlock"]
    add(
        f"With `gamma h` the merge order flips {flips or 'nowhere'}: the larger `gamma`, the more "
        "aggressive (the ego keeps its speed and the merger yields)."
        + (
            f" At `gamma` = {', '.join(deadlocks)} neither passes within the run: a deadlock, what the "
            "paper's adaptive rule is meant to avoid."
            if deadlocks
            else ""
        )
        + (
            f" Every `gamma` at which the ego merges in front gives the same pass time "
            f"({_f(fronts[0]['ego_pass_s'])} s): once the ego is the more aggressive one its row "
            "never binds."
            if same
            else ""
        )
    )
    add("")
    changed = [e for e in c["order_effect"] if not e["same_order"]]
    gaps = [
        abs(e["ego_pass_h_s"] - e["ego_pass_h3_s"])
        for e in c["order_effect"]
        if e["same_order"] and e["ego_pass_h_s"] is not None and e["ego_pass_h3_s"] is not None
    ]
    same_gap = max(gaps) if gaps else None
    add(
        "The order alone (`h` vs `h^3` at the same `gamma`) changes the merge order at "
        + (", ".join(f"`gamma` = {e['gamma']:g}" for e in changed) or "no `gamma`")
        + ": `h^3` is stronger than `h` beyond the reference gap, where the negotiation starts, "
        "and weaker inside it. Where `gamma h` already merges in front the two orders change the "
        f"ego's pass time by at most {_f(same_gap)} s (the paper's 'too minor to tell'). "
        + _si_sentence(c["cubic_si"])
    )
    add("")
    add("![classic CBF: distance over time](classic_distance.png)")
    add("")

    return lines


def _weighting_section(doc: dict[str, Any], w: dict[str, Any]) -> list[str]:
    """Experiment 3."""
    lines: list[str] = []
    add = lines.append
    add("## 3. P-CBF weighting (`two_car.toml`)")
    add("")
    add(
        f"`H = [h, h^3]`, weights `(1 - w, w)` summing to 1 on the normalised basis with "
        f"`gamma0 = {w['gamma0']:g}` 1/s (`alpha = [gamma0 (1 - w), gamma0 w / h_ref²]`), from all "
        "on `h` to all on `h^3`; the same merger and start as experiment 2."
    )
    add("")
    lines += _sweep_table(w["normalised"], "w")
    add("")
    flips = ", ".join(f"between w = {f['from']:g} and {f['to']:g}" for f in w["flips"]) or "nowhere"
    sw, so = w["spread_weighting"], w["spread_order_alone"]
    first, last = w["normalised"][0], w["normalised"][-1]
    add(
        f"The merge order flips {flips}: with all weight on `h` the ego merges {first['order']}, with "
        f"all on `h^3` {last['order']} (the paper: behind, then in front). Spread of behaviour: "
        "over the weightings the ego's "
        f"pass time takes {sw['distinct_ego_pass_times']} distinct values over "
        f"{_f(sw['ego_pass_spread_s'])} s and its minimum distance spans "
        f"{_f(sw['min_distance_spread_m'])} m; the order alone (w = 0 against w = 1) gives "
        f"{so['distinct_ego_pass_times']} values over {_f(so['ego_pass_spread_s'])} s and "
        f"{_f(so['min_distance_spread_m'])} m."
        + (
            " Intermediate weights produce behaviour neither pure form has (at some the ego passes "
            "later than with either)."
            if max(r["ego_pass_s"] or 0 for r in w["normalised"])
            > max(first["ego_pass_s"] or 0, last["ego_pass_s"] or 0)
            else ""
        )
    )
    add("")
    add("Literal SI weights (`alpha = [1 - w, w]`):")
    add("")
    lines += _sweep_table(w["si"], "w")
    add("")
    add(
        "With weights summing to 1 in SI units even `w = 0` is `gamma = 1` (five times the "
        "merger's), so the ego never yields and every weighting behaves the same: the spread the "
        "paper shows needs the terms on comparable scales."
    )
    add("")
    add("![weighting: distance over time](weighting_distance.png)")
    add("")

    return lines


def _loop_section(doc: dict[str, Any], lp: dict[str, Any]) -> list[str]:
    """Experiment 4."""
    lines: list[str] = []
    add = lines.append
    add("## 4. Prediction in the loop (`in_the_loop.toml`)")
    add("")
    st = lp["styles"]
    add(
        "The merger (ramp, P-CBF, conservative `kappa = "
        f"{_alpha(st.get('conservative'))} . H`) catches up with a slow SUMO-driven car (3 m/s, "
        "accelerating at 1 m/s² up the ramp) in the first seconds, and the ego (main road, "
        f"{lp['ego_start_m']:g} m into its lane, 2 m behind the merger in distance to the merge "
        "point) watches. *With prediction* (`pcbf-adaptive`): the ego estimates the merger's style, "
        "classifies it as conservative and answers with the aggressive style "
        f"{_alpha(st.get('aggressive'))} (the mirror rule); before that it uses the conservative "
        f"default. {_adapting_sentence(lp.get('adapting'))}*Without prediction* "
        "(`--set estimator.enabled=false`): both keep the conservative style. Times are from "
        "t = 0 (all depart at 0) to the front bumper passing x = 300 m; the task ends when the "
        "last of the two has passed."
    )
    add("")
    r, wo, wi = lp["result"], lp["without"], lp["with"]
    rows = [
        [
            "ego passes the merge point",
            _f(r["ego_pass_without_s"], ".2f", " s"),
            _f(r["ego_pass_with_s"], ".2f", " s"),
            _f(r["ego_reduction_pct"], ".1f", " %"),
            f"{doc['paper']['ego_reduction_pct']:.1f} %",
        ],
        [
            "merger passes the merge point",
            _f(r["merger_pass_without_s"], ".2f", " s"),
            _f(r["merger_pass_with_s"], ".2f", " s"),
            _f(r["merger_reduction_pct"], ".1f", " %"),
            f"{doc['paper']['merger_reduction_pct']:.1f} %",
        ],
        [
            "task completed (last of the two)",
            _f(r["task_without_s"], ".2f", " s"),
            _f(r["task_with_s"], ".2f", " s"),
            _f(r["task_reduction_pct"], ".1f", " %"),
            f"{doc['paper']['task_reduction_pct']:.1f} %",
        ],
        ["ego merges", r["order_without"], r["order_with"], "", "behind → front"],
    ]
    lines += _table(["", "without prediction", "with prediction", "reduction", "paper"], rows, "lrrrr")
    add("")
    neg_wo, neg_wi = wo["negotiation"]["interval_s"], wi["negotiation"]["interval_s"]
    add(
        f"The ego's estimate of the merger converged at {_f(wi['ego_estimate_converged_s'], '.2f')} s "
        f"(estimate {_alpha(wi['ego_estimate_of_merger'])}, truth {_alpha(wi['merger_true_alpha'])}), "
        "from the merger's binding samples against the slow car "
        f"(binding {_spans(wi['negotiation']['merger_slow_binding'])}). "
        "Negotiation (the ego's row for the merger or the merger's row for the ego binds): "
        f"{_f(neg_wo and neg_wo[0])}–{_f(neg_wo and neg_wo[1])} s without prediction, "
        f"{_f(neg_wi and neg_wi[0])}–{_f(neg_wi and neg_wi[1])} s with it "
        f"(the ego's row binds on {wi['negotiation']['ego_binding_steps']} steps with prediction, "
        f"{wo['negotiation']['ego_binding_steps']} without)."
        + (
            " Both pass sooner with prediction at this start."
            if (r["ego_reduction_pct"] or 0) > 0 and (r["merger_reduction_pct"] or 0) > 0
            else ""
        )
    )
    add("")
    add("![prediction in the loop: timeline](loop_timeline.png)")
    add("")
    lines += _loop_distribution(lp)
    if lp.get("pairwise", {}).get("runs"):
        lines += _pairwise_section(lp["pairwise"])
    if lp.get("ablations"):
        add("**The package's default estimator settings** (with prediction), for comparison:")
        add("")
        lines += _ablation_table(lp["ablations"])
        add("")
        lines += _ablation_sentences(lp["ablations"])
        add("")

    return lines


def _noise_part(doc: dict[str, Any], nz: dict[str, Any]) -> list[str]:
    """Experiment 5."""
    lines: list[str] = []
    lines += _noise_section(nz)

    return lines


def _safety_section(doc: dict[str, Any]) -> list[str]:
    """Safety over every run."""
    lines: list[str] = []
    add = lines.append
    add("## Safety in every run")
    add("")
    add(
        "SUMO's collision check (junctions included, real overlaps), `h` of every conflict pair with a "
        "P-CBF ego at every step, and the filter's infeasible steps (relaxed: a car ahead could not pull "
        "away as fast as its row for the car behind asks, while the car behind keeps its row; fallback: "
        "braking at `a_min`)."
    )
    add("")
    header = [
        "experiment",
        "runs",
        "collisions",
        "steps with h < 0",
        "min h, P-CBF pairs [m²]",
        "min h, with SUMO car [m²]",
        "min distance [m]",
        "infeasible steps (relaxed / a_min)",
        "runs with infeasible steps",
        "infeasible at t = 0",
    ]
    lines += _table(header, _safety_rows(doc), "lrrrrrrrrr")
    add("")
    totals = [doc[k]["safety"] for k in ("prediction", "classic", "weighting", "loop", "noise") if k in doc]
    infeasible = sum(t["infeasible_steps"] for t in totals)
    negative = sum(t["violating_steps"] for t in totals)
    add(
        "Infeasible steps happen where the paper's continuous-time condition meets bounded "
        "accelerations at a 0.01 s step: the `h^3`-heavy styles brake at `a_min` as their row starts "
        "to bind, and a car ahead in a merge is asked to pull away faster than `a_max`. "
        + (
            f"`h` stayed non-negative through all {infeasible} of them."
            if negative == 0
            else f"{negative} steps had `h < 0` (see the table)."
        )
    )
    add("")
    if "classic" in doc or "weighting" in doc:
        add(f"`R_safe` = {_r_safe(doc):g} m is the dashed line in the distance figures.")
        add("")
    return lines


def _loop_distribution(lp: dict[str, Any]) -> list[str]:
    """The random starts: their table and what the distribution says (every number from the data)."""
    dist, rng = lp["distribution"], lp["start_ranges"]
    out = [
        f"**How robust is it?** {dist['starts']} seeded random starts (seed {rng['seed']}): the ego at "
        f"{rng['ego_pos_m'][0]:g}–{rng['ego_pos_m'][1]:g} m into its lane, the ego and the merger "
        f"departing at {rng['speed_mps'][0]:g}–{rng['speed_mps'][1]:g} m/s (the slow car unchanged), "
        "each without and with prediction"
        + (
            f", and with prediction again at {rng['noise']:g} m / {rng['noise']:g} m/s noise"
            if rng["noise"]
            else ""
        )
        + ":",
        "",
    ]
    out += _loop_table(lp["starts"])
    out.append("")
    parts = []
    for key, who in (
        ("ego_reduction_pct", "ego"),
        ("merger_reduction_pct", "merger"),
        ("task_reduction_pct", "task"),
    ):
        q = dist[key]
        parts.append(
            f"{who} median {_f(q['median'], '.1f')} % "
            f"(quartiles {_f(q['q1'], '.1f')} to {_f(q['q3'], '.1f')} %)"
        )
    out.append(
        f"Reductions over the starts: {'; '.join(parts)}. Prediction changes the merge order in "
        f"{_pct(dist['order_changed_share'])} of the starts (behind → front in "
        f"{_pct(dist['behind_to_front_share'])}) and makes the ego or the merger slower in "
        f"{_pct(dist['slower_share'])}"
        + (
            f"; with noise the merge order with prediction is the one without noise in "
            f"{_pct(dist['noise_same_order_share'])} of {dist['noise_runs']} starts."
            if dist.get("noise_runs")
            else "."
        )
        + " The headline figures in the claims table are these medians, not a chosen start."
    )
    out.append("")
    return out


def _answers_clause(answers: list[str] | None) -> str:
    """Why the split is there, when every trial calls for one answer of the rule."""
    if not answers or len(answers) > 1:
        return ""
    return (
        f": every trial's true style calls for the same answer of the rule (`{answers[0]}`), so "
        "*answered right* alone cannot tell a bolder target from a more timid one"
    )


def _adapting_sentence(adapting: list[str] | None) -> str:
    """Who adapts in the in-the-loop runs, from the scenario's ``adaptive.vehicles``."""
    if adapting is None:
        return ""
    listed = ", ".join(f'"{v}"' for v in adapting)
    key = f"`adaptive.vehicles = [{listed}]`"
    ego = not adapting or "ego" in adapting
    merger = not adapting or "merger" in adapting
    if ego and not merger:
        return (
            f"The merger keeps its style throughout ({key}: the paper's prediction object runs a "
            "fixed P-CBF). "
        )
    if ego and merger:
        return (
            f"The merger adapts too ({key}): it answers its own converged estimate of the ego by "
            "the same rule. "
        )
    who = "the merger adapts, the ego keeps its style" if merger else "neither car adapts"
    return f"Here {who} ({key}). "


def _si_sentence(si: list[dict[str, Any]]) -> str:
    """What ``gamma h^3`` in SI units does at the swept ``gamma`` (``h^3`` in m^6 dwarfs ``h``)."""
    orders = sorted({r["order"] for r in si})
    if orders == ["front"]:
        return "In SI units `gamma h^3` with any of these `gamma` never yields."
    shown = ", ".join(f"{r['gamma']:g} {r['order']}" for r in si)
    return f"In SI units `gamma h^3` gives: {shown}."


def _pairwise_section(pw: dict[str, Any]) -> list[str]:
    out = [
        "**The pairwise condition** (`adaptive.pairwise_row = true`: the paper's theorem, "
        "`2 dx . u_i dt + (alpha_i - alpha_j) . H(h) >= 0` as an extra row once the partner's "
        "estimate has converged), with prediction and both cars adapting "
        f"(`adaptive.vehicles = []`), at the first {len(pw['runs'])} random starts (the order "
        "without the row is of the same runs without it):",
        "",
    ]
    rows = [
        [
            str(r["start"]),
            f"{r['order_without_row']} → {r['order']}",
            _f(r["ego_pass_s"]),
            _f(r["merger_pass_s"]),
            str(r["pairwise_row_steps"]),
            _f(r["min_distance_m"]),
            str(r["safety"]["collisions"]),
            str(r["safety"]["violating_steps"]),
        ]
        for r in pw["runs"]
    ]
    out += _table(
        ["start", "ego merges (without → with the row)", "ego [s]", "merger [s]", "row steps",
         "min distance [m]", "collisions", "steps with h < 0"],
        rows,
        "rlrrrrrr",
    )  # fmt: skip
    out.append("")
    out.append(
        f"The row was applied on {pw['row_steps']} vehicle-steps; {pw['collisions']} collisions and "
        f"{pw['violating_steps']} steps with `h < 0` (min `h` {_f(pw['min_h_controlled_m2'], '.1f')} m²)."
    )
    out.append("")
    return out


def _ablation_sentences(rows: list[dict[str, Any]]) -> list[str]:
    """What each ablation run shows, read from its row."""
    out = []
    for c in rows:
        conv = c["ego_estimate_converged_s"]
        mine = (
            f"the ego's estimate of the merger converges at {conv:.2f} s"
            if conv is not None
            else "the ego's estimate of the merger never converges"
        )
        theirs = (
            f"the merger's estimate of the ego converges to {_alpha(c['merger_estimate_of_ego'])} "
            f"(the ego's style then: {_alpha(c['ego_true_alpha_then'])})"
            if c["merger_estimate_of_ego"]
            else "the merger's estimate of the ego does not converge"
        )
        out.append(
            f"- {c['ablation']}, ego start {c['ego_start_m']:g} m: {mine}; {theirs}; the ego merges "
            f"{c['order_with']} (without prediction: {c['order_without']})."
        )
    return out


def _noise_section(nz: dict[str, Any]) -> list[str]:
    out = [
        "## 5. Style prediction through noisy, late messages (`prediction.toml` + `[observation]`)",
        "",
        "Every car perceives the others through V2V-like messages with Gaussian errors on positions "
        "(per axis) and speeds and a latency (`sumo_pcbf.observation`); the P-CBF rows add the "
        "perception margin, the estimator weighs each sample by its noise-propagated variance. "
        "*Answered right*: the in-the-loop experiment's adaptive rule, given the observer's final "
        "estimate, picks the answer the target's true `alpha` calls for. *Right side*: the "
        "converged final estimate and the true `alpha` lie on the same side of a boundary through "
        "the middle of the trials' true `kappa` at that reference gap "
        f"({_f(nz.get('split_kappa'), '.1f')} m²/s){_answers_clause(nz.get('true_answers'))}. "
        "*Elapsed steps*: from the start of the target's interaction to the first converged "
        "estimate the observer holds.",
        "",
    ]
    rows = [
        [
            f"{e['position_noise_m']:g}",
            f"{e['latency_s']:g}",
            str(e["trials"]),
            _pct(e["converged_fraction"]),
            _pct(e["classification_accuracy"]),
            _pct(e.get("split_accuracy")),
            _f(e["rmse_mean"], ".2e"),
            _f(e["rmse_max"], ".2e"),
            _f(e["kappa_error_median"], ".3f"),
            _f(e["kappa_error_max"], ".3f"),
            _f(e["median_convergence_steps"], ".0f"),
            str(e["safety"]["collisions"]),
            _f(e["safety"]["min_h_controlled_m2"], ".1f"),
        ]
        for e in nz["levels"]
    ]
    out += _table(
        ["noise [m, m/s]", "latency [s]", "trials", "converged", "answered right", "right side",
         "RMSE mean", "RMSE max", "median |kappa err|", "max |kappa err|", "median elapsed steps",
         "collisions", "min h [m²]"],
        rows,
        "rrrrrrrrrrrrr",
    )  # fmt: skip
    out += ["", "![noise: RMSE and accuracy](noise.png)", ""]
    return out


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100.0 * x:.0f} %"


def _spans(segments: list[list[float]]) -> str:
    return ", ".join(f"{a:.2f}–{b:.2f} s" for a, b in segments) or "none"


def _r_safe(doc: dict[str, Any]) -> float:
    for key in ("classic", "weighting", "prediction"):
        if key in doc:
            return float(doc[key]["yardstick"]["r_safe_m"])
    return float("nan")


def _sweep_table(rows: list[dict[str, Any]], key: str) -> list[str]:
    header = [
        "ego style",
        key,
        "ego alpha",
        "ego merges",
        "ego passes [s]",
        "merger passes [s]",
        "min distance [m]",
        "ego min speed [m/s]",
        "infeasible (ego / merger)",
    ]
    out = []
    for r in rows:
        style = r.get("form") or f"{r.get('basis')} weights"
        out.append(
            [
                style,
                f"{r[key]:g}",
                _alpha(r["alpha"]),
                r["order"],
                _f(r["ego_pass_s"]),
                _f(r["other_pass_s"]),
                _f(r["min_distance_m"]),
                _f(r["ego_min_speed_mps"]),
                f"{r['ego_infeasible_steps']} / {r['other_infeasible_steps']}",
            ]
        )
    return _table(header, out, "lrllrrrrr")


def _mirrored(c: dict[str, Any]) -> str:
    est, truth = c.get("merger_estimate_of_ego"), c.get("ego_true_alpha_then")
    if not est or not truth:
        return "no"
    return f"yes ({est[0]:.4f} vs {truth[0]:g})" if abs(est[0] - truth[0]) > 1e-3 else "no"


def _loop_table(rows: list[dict[str, Any]]) -> list[str]:
    header = [
        "start",
        "ego merges (without → with)",
        "ego [s]",
        "merger [s]",
        "task [s]",
        "ego",
        "merger",
        "task",
        "mirrored",
    ]
    out = []
    for c in rows:
        start = f"{c['ego_start_m']:g} m"
        if c.get("ego_speed_mps") is not None:
            start += f", {c['ego_speed_mps']:g} / {c['merger_speed_mps']:g} m/s"
        order = f"{c['order_without']} → {c['order_with']}"
        if c.get("order_with_noise") is not None:
            order += f" (noise: {c['order_with_noise']})"
        out.append(
            [
                start,
                order,
                f"{_f(c['ego_pass_without_s'])} → {_f(c['ego_pass_with_s'])}",
                f"{_f(c['merger_pass_without_s'])} → {_f(c['merger_pass_with_s'])}",
                f"{_f(c['task_without_s'])} → {_f(c['task_with_s'])}",
                _f(c["ego_reduction_pct"], ".1f", " %"),
                _f(c["merger_reduction_pct"], ".1f", " %"),
                _f(c["task_reduction_pct"], ".1f", " %"),
                _mirrored(c),
            ]
        )
    return _table(header, out, "rlrrrrrrl")


def _ablation_table(rows: list[dict[str, Any]]) -> list[str]:
    header = [
        "estimator",
        "ego start [m]",
        "ego's estimate of the merger",
        "ego merges",
        "ego [s]",
        "merger [s]",
        "merger's estimate of the ego (truth)",
    ]
    out = []
    for c in rows:
        conv = c["ego_estimate_converged_s"]
        mine = (
            f"converged at {conv:.2f} s: {_alpha(c['ego_estimate_of_merger'])}"
            if conv is not None
            else f"never converged (last {_alpha(c['ego_estimate_of_merger'])})"
        )
        theirs = (
            f"{_alpha(c['merger_estimate_of_ego'])} at {_f(c['merger_estimate_converged_s'])} s "
            f"({_alpha(c['ego_true_alpha_then'])})"
            if c["merger_estimate_of_ego"]
            else "not converged"
        )
        out.append(
            [
                c["ablation"],
                f"{c['ego_start_m']:g}",
                mine,
                f"{c['order_without']} → {c['order_with']}",
                f"{_f(c['ego_pass_without_s'])} → {_f(c['ego_pass_with_s'])}",
                f"{_f(c['merger_pass_without_s'])} → {_f(c['merger_pass_with_s'])}",
                theirs,
            ]
        )
    return _table(header, out, "lrllrrl")


# ---------------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------------
def write_figures(doc: dict[str, Any], out: Path) -> list[str]:
    """Write the PNGs of the experiments in ``doc``; returns their file names."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # the plot extra is optional
        raise RuntimeError(f"the figures need matplotlib: {PLOT_HINT}") from exc
    written = []
    plt.rcParams.update({"font.size": 9, "axes.grid": True, "grid.alpha": 0.3})
    if "prediction" in doc:
        written.append(_fig_prediction(plt, doc["prediction"], out, doc["paper"]))
    if "classic" in doc:
        written.append(_fig_classic(plt, doc["classic"], out))
    if "weighting" in doc:
        written.append(_fig_weighting(plt, doc["weighting"], out))
    if "loop" in doc:
        written.append(_fig_loop(plt, doc["loop"], out))
    if "noise" in doc:
        written.append(_fig_noise(plt, doc["noise"], out))
    return written


def _fig_noise(plt, nz: dict[str, Any], out: Path) -> str:
    """RMSE and the adaptive rule's accuracy against the noise level, one line per latency."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.4))
    for lat in sorted({e["latency_s"] for e in nz["levels"]}):
        rows = [e for e in nz["levels"] if e["latency_s"] == lat]
        # The exact level sits at the left edge of the log axis.
        x = [max(e["position_noise_m"], 1e-4) for e in rows]
        ax1.plot(x, [e["rmse_mean"] for e in rows], "o-", label=f"latency {lat:g} s")
        ax2.plot(
            x,
            [100 * (e["classification_accuracy"] or 0) for e in rows],
            "o-",
            label=f"answered right, latency {lat:g} s",
        )
        ax2.plot(x, [100 * (e["converged_fraction"] or 0) for e in rows], "x--", alpha=0.6,
                 label=f"converged, latency {lat:g} s")  # fmt: skip
        ax2.plot(x, [100 * (e.get("split_accuracy") or 0) for e in rows], "s:", alpha=0.8,
                 label=f"right side, latency {lat:g} s")  # fmt: skip
    for ax in (ax1, ax2):
        ax.set_xscale("log")
        ax.set_xlabel("position / speed noise [m, m/s] (0 drawn at 1e-4)")
    ax1.set_yscale("log")
    ax1.set_ylabel("mean RMSE of alpha")
    ax2.set_ylabel("trials [%]")
    ax2.set_ylim(0, 105)
    ax2.legend(fontsize=7)
    ax1.legend(fontsize=7)
    fig.suptitle("Style prediction through noisy messages")
    return _save(plt, fig, out / "noise.png")


def _save(plt, fig, path: Path) -> str:
    fig.savefig(path, dpi=130, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return path.name


def _representative(p: dict[str, Any]) -> dict[str, Any]:
    """The q = 3 trial with the median number of binding steps to convergence."""
    cands = [t for t in p["trials"] if t["kind"] == "q=3" and t["binding_steps_to_convergence"]]
    if not cands:
        cands = [t for t in p["trials"] if t["binding_steps_to_convergence"]] or p["trials"]
    cands.sort(key=lambda t: (t["binding_steps_to_convergence"] or 0, t["trial"]))
    return cands[(len(cands) - 1) // 2]


def _fig_prediction(plt, p: dict[str, Any], out: Path, paper: dict[str, Any]) -> str:
    h_ref = p["yardstick"]["h_ref_m2"]
    t = _representative(p)
    q = len(t["true_alpha"])
    fig = plt.figure(figsize=(10, 6.4))
    grid = fig.add_gridspec(2, q, hspace=0.5, wspace=0.35)
    hist = [h for h in t["history"] if h.get("binding_step") is not None]
    steps = t["binding_steps_to_convergence"] or 0
    last = max(steps, max((h["binding_step"] for h in hist), default=0)) + 5
    for k in range(q):
        ax = fig.add_subplot(grid[0, k])
        scale = h_ref ** (2 * k)
        truth = t["true_alpha"][k] * scale
        xs = [0] + [h["binding_step"] for h in hist] + [last]
        ys = [float("nan")] + [h["alpha"][k] * scale for h in hist]
        ys.append(ys[-1])
        ax.step(xs, ys, where="post", color=EGO_COLOR, lw=1.8, label="learned")
        ax.axhline(truth, color=TRUTH_COLOR, ls="--", lw=1.4, label="ground truth")
        if hist:
            ax.axvspan(0, hist[0]["binding_step"], color=SLOW_COLOR, alpha=0.15, lw=0)
        if steps:
            ax.axvline(steps, color="k", ls=":", lw=0.9)
        span = max(abs(truth), 1e-3)
        ax.set_ylim(truth - 0.6 * span, truth + 0.6 * span)
        ax.ticklabel_format(useOffset=False, axis="y")
        ax.set_xlim(0, last)
        ax.set_xlabel("binding steps of the target (0.01 s each)")
        ax.set_title(f"alpha_{k + 1} h_ref^{2 * k}  [1/s]" if k else "alpha_1  [1/s]", fontsize=9)
        if k == 0:
            ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(
        f"Experiment 1: learned style of the target, trial {t['trial']} ({t['kind']}), normalised "
        f"weights (h_ref = {h_ref:g} m²); grey: no estimate yet (q + 1 samples needed), dotted: "
        f"converged after {steps} steps",
        fontsize=9,
    )
    trials = p["trials"]
    idx = [tr["trial"] for tr in trials]
    ax = fig.add_subplot(grid[1, : max(1, q // 2 + 1)])
    ax.bar(
        idx,
        [tr["binding_steps_to_convergence"] or 0 for tr in trials],
        color=EGO_COLOR,
        label="binding steps",
    )
    ax.plot(
        idx,
        [tr["steps_to_convergence"] or 0 for tr in trials],
        "o",
        ms=3,
        color="k",
        label="all steps since the first binding one",
    )
    steps = paper["converge_steps"]
    ax.axhline(steps, color=TRUTH_COLOR, ls="--", lw=1.2, label=f"paper: {steps} steps")
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("steps to convergence")
    ax.legend(fontsize=7)
    ax2 = fig.add_subplot(grid[1, max(1, q // 2 + 1) :])
    ax2.semilogy(idx, [tr["rmse"] for tr in trials], "s", ms=4, color=EGO_COLOR, label="RMSE, final estimate")
    rmse = paper["rmse_mean"]
    ax2.axhline(rmse, color=TRUTH_COLOR, ls="--", lw=1.2, label=f"paper: mean {rmse:.3g}")
    ax2.set_xlabel("trial")
    ax2.set_ylabel("RMSE (paper units)")
    ax2.legend(fontsize=7)
    return _save(plt, fig, out / "prediction_alpha.png")


def _distance_axes(ax, rows, key, r_safe, cmap, label_fmt, style=None):
    import matplotlib

    vals = [r[key] for r in rows]
    lo, hi = min(vals), max(vals)
    norm = matplotlib.colors.Normalize(vmin=lo, vmax=hi if hi > lo else lo + 1)
    for r in rows:
        ser = r["distance_series"]
        ls = style(r) if style else "-"
        ax.plot(ser["t"], ser["distance_m"], ls, color=cmap(norm(r[key])), lw=1.4, label=label_fmt(r))
    ax.axhline(r_safe, color="k", ls="--", lw=1.2, label="R_safe")
    ax.set_ylim(0, None)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("distance ego – merger [m]")


def _fig_classic(plt, c: dict[str, Any], out: Path) -> str:
    r_safe = c["yardstick"]["r_safe_m"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 7.5))
    cmap = plt.get_cmap("viridis")
    _distance_axes(
        axes[0], c["linear"], "gamma", r_safe, cmap, lambda r: f"gamma = {r['gamma']:g}: {r['order']}"
    )
    axes[0].set_title("Classic CBF kappa = gamma h, merger kappa = 0.2 h: different parameters")
    axes[0].legend(fontsize=7, ncol=2)
    pick = [g for g in (0.12, 0.15, 0.25, 1.0) if any(r["gamma"] == g for r in c["linear"])]
    rows = [r for r in c["linear"] + c["cubic_normalised"] if r["gamma"] in pick]
    cmap2 = plt.get_cmap("plasma")
    _distance_axes(
        axes[1],
        rows,
        "gamma",
        r_safe,
        cmap2,
        lambda r: f"{'h^3' if 'h^3' in r['form'] else 'h'}, gamma = {r['gamma']:g}: {r['order']}",
        style=lambda r: "--" if "h^3" in r["form"] else "-",
    )
    axes[1].set_title("Different orders: gamma h (solid) vs gamma h^3 normalised at 30 m (dashed)")
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return _save(plt, fig, out / "classic_distance.png")


def _fig_weighting(plt, w: dict[str, Any], out: Path) -> str:
    r_safe = w["yardstick"]["r_safe_m"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), gridspec_kw={"width_ratios": [1.6, 1.0]})
    cmap = plt.get_cmap("coolwarm")
    _distance_axes(axes[0], w["normalised"], "w", r_safe, cmap, lambda r: f"w = {r['w']:g}: {r['order']}")
    axes[0].set_title("P-CBF H = [h, h^3], weights (1 - w, w) on the normalised basis")
    axes[0].legend(fontsize=6.5, ncol=2)
    ax = axes[1]
    rows = w["normalised"]
    for order, marker, color in (
        ("front", "o", EGO_COLOR),
        ("behind", "s", MERGER_COLOR),
        ("deadlock", "x", "k"),
    ):
        sel = [r for r in rows if r["order"] == order and r["ego_pass_s"] is not None]
        if sel:
            ax.plot(
                [r["w"] for r in sel],
                [r["ego_pass_s"] for r in sel],
                marker,
                color=color,
                label=f"ego merges {order}",
            )
    ax.plot(
        [r["w"] for r in rows],
        [r["other_pass_s"] for r in rows],
        "--",
        color=SLOW_COLOR,
        lw=1,
        label="merger passes",
    )
    for f in w["flips"]:
        ax.axvspan(f["from"], f["to"], color=NEGOTIATION_COLOR, alpha=0.15)
        ax.text(
            0.5 * (f["from"] + f["to"]), ax.get_ylim()[1], "order\nflips", ha="center", va="top", fontsize=7
        )
    ax.set_xlabel("weight w on h^3")
    ax.set_ylabel("time to pass the merge point [s]")
    ax.set_title("Ego pass time against the weighting")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(plt, fig, out / "weighting_distance.png")


def _fig_loop(plt, lp: dict[str, Any], out: Path) -> str:
    fig, axes = plt.subplots(3, 1, figsize=(9, 6.5), gridspec_kw={"height_ratios": [1, 1, 1.6]}, sharex=True)
    runs = (("without prediction", lp["without"]), ("with prediction", lp["with"]))
    for ax, (label, r) in zip(axes[:2], runs, strict=True):
        neg = r["negotiation"]
        for a, b in neg["segments"]:
            ax.axvspan(a, b, color=NEGOTIATION_COLOR, alpha=0.3, lw=0)
        for a, b in neg["merger_slow_binding"]:
            ax.axvspan(a, b, color=SLOW_COLOR, alpha=0.25, lw=0)
        for name, color, y in (("ego", EGO_COLOR, 0.65), ("merger", MERGER_COLOR, 0.35)):
            t = r[name]["pass_time_s"]
            if t is not None:
                ax.plot([t], [y], "v", color=color, ms=10)
                ax.text(t, y + 0.12, f"{name} {t:.2f} s", color=color, ha="center", fontsize=8)
        conv = r.get("ego_estimate_converged_s")
        if conv is not None:
            ax.axvline(conv, color=EGO_COLOR, ls=":", lw=1)
            ax.text(conv, 0.05, " ego's estimate converged", color=EGO_COLOR, fontsize=7)
        ax.set_ylim(0, 1)
        ax.set_yticks([])
        ax.set_ylabel(label, fontsize=8)
        ax.grid(False)
    axes[0].set_title(
        "Experiment 4: negotiation (green: the ego's or the merger's row for the other binds; grey: "
        "the merger's row for the slow car) and merge-pass markers",
        fontsize=9,
    )
    ax = axes[2]
    for (label, r), ls in zip(runs, ("--", "-"), strict=True):
        for name, color in (("ego", EGO_COLOR), ("merger", MERGER_COLOR)):
            s = r["series"].get(name)
            if s:
                ax.plot(s["t"], s["v"], ls, color=color, lw=1.3, label=f"{name}, {label}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return _save(plt, fig, out / "loop_timeline.png")
