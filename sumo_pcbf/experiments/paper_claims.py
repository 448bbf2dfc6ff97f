"""The paper's claims against our figures (what ``report.md`` tabulates), with their verdicts."""

from __future__ import annotations

from typing import Any

from .paper_experiments import (
    BAND_PP,
    EXPERIMENTS,
    PAPER,
)


def _claim(
    claim: str, paper: str, ours: str, holds: bool | None, note: str = "", verdict: str | None = None
) -> dict[str, Any]:
    if verdict is None:
        verdict = {True: "holds", False: "differs", None: "n/a"}[holds]
    return {"claim": claim, "paper": paper, "ours": ours, "holds": holds, "verdict": verdict, "note": note}


def reduction_verdict(ours: float | None, paper: float, band: float = BAND_PP) -> tuple[bool | None, str]:
    """A reduction [%] against the paper's: ``matches`` within ``band`` percentage points, ``same
    sign, different size`` outside it, ``differs`` with the other sign (or none measured)."""
    if ours is None:
        return None, "n/a"
    if abs(ours - paper) <= band:
        return True, "matches"
    if (ours > 0) == (paper > 0):
        return False, "same sign, different size"
    return False, "differs"


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100.0 * x:.0f} %"


def _fmt(x: float | None, spec: str = ".2f", unit: str = "") -> str:
    return "n/a" if x is None else f"{x:{spec}}{unit}"


def evaluate_claims(results: dict[str, Any]) -> list[dict[str, Any]]:
    """The paper's claims against our figures (what ``report.md`` tabulates)."""
    claims = []
    for name, claims_of in (
        ("prediction", _prediction_claims),
        ("classic", _classic_claims),
        ("weighting", _weighting_claims),
        ("loop", _loop_claims),
        ("noise", _noise_claims),
    ):
        if results.get(name):
            claims += claims_of(results[name])
    return claims + _safety_claims(results)


def _prediction_claims(p: dict[str, Any]) -> list[dict[str, Any]]:
    """The prediction experiment's claims (experiment 1)."""
    claims = []
    claims.append(
        _claim(
            "Style prediction: every trial converges",
            f"{PAPER['trials']}/{PAPER['trials']}",
            f"{p['n_converged']}/{p['n_trials']}",
            p["n_converged"] == p["n_trials"],
        )
    )
    rm, bs = p["rmse"], p["binding_steps"]
    claims.append(
        _claim(
            "Mean RMSE of the final estimate (paper units)",
            f"{PAPER['rmse_mean']:.2e}",
            f"mean {_fmt(rm['mean'], '.2e')}, worst {_fmt(rm['max'], '.2e')} (trial {rm['max_trial']})",
            rm["mean"] is not None and rm["mean"] <= PAPER["rmse_mean"],
            "SUMO realises the commanded accelerations exactly, so binding samples are exact and the "
            "ridge regression recovers alpha to rounding",
        )
    )
    es = p["elapsed_steps"]
    claims.append(
        _claim(
            "Converges in 10 time steps (0.1 s)",
            f"{PAPER['converge_steps']} steps",
            f"median {_fmt(es['median'], '.0f')}, worst {_fmt(es['max'], '.0f')} (trial "
            f"{es['max_trial']}) elapsed steps from the target's first binding step to the "
            f"observer's converged estimate; binding samples used: median {_fmt(bs['median'], '.0f')}",
            es["median"] is not None and es["median"] <= PAPER["converge_steps"],
            f"q + 1 = {p['estimator']['q'] + 1} binding samples establish the fit, "
            f"{p['estimator']['converge_updates']} unchanged updates converge it; "
            f"{sum(1 for t in p['trials'] if (t['target_fallback_steps'] or 0) > 0)} of "
            f"{p['n_trials']} targets start their interaction braking at a_min (their rows cannot "
            "hold), and such steps carry no information about the style",
        )
    )
    kinds = p["by_kind"]
    special = [kinds.get("gamma*h"), kinds.get("h^3")]
    ok = all(
        k
        and k["converged"] == k["trials"]
        and k["rmse"]["max"] is not None
        and k["rmse"]["max"] <= PAPER["rmse_mean"]
        for k in special
    )
    claims.append(
        _claim(
            "Special cases gamma*h and h^3 predicted as well as the rest",
            "consistent",
            "; ".join(
                f"{name}: worst RMSE {_fmt(k['rmse']['max'], '.1e')}, median "
                f"{_fmt(k['binding_steps']['median'], '.0f')} binding steps"
                for name, k in kinds.items()
            ),
            ok,
        )
    )
    return claims


def _classic_claims(c: dict[str, Any]) -> list[dict[str, Any]]:
    """The classic CBF sweep's claims (experiment 2)."""
    claims = []
    flips = c["flips_gamma_h"]
    orders = [r["order"] for r in c["linear"]]
    claims.append(
        _claim(
            "Classic CBF: larger gamma = more aggressive; two outcomes (front / behind)",
            "order flips with gamma",
            "gamma*h: "
            + ", ".join(f"{r['gamma']:g} {r['order']}" for r in c["linear"])
            + "; flips "
            + ", ".join(f"{f['from']:g}->{f['to']:g}" for f in flips),
            "front" in orders and "behind" in orders,
            "deadlock (both yield) at gamma = "
            + ", ".join(f"{r['gamma']:g}" for r in c["linear"] if r["order"] == "deadlock")
            + f", from a symmetric start (the merger's gamma: {c['merger_alpha'][0]:g})"
            if "deadlock" in orders
            else "",
        )
    )
    eff = c["order_effect"]
    changed = [e for e in eff if not e["same_order"]]
    changed_g = ", ".join(f"{e['gamma']:g}" for e in changed) or "none"
    claims.append(
        _claim(
            "Order alone (h vs h^3) changes little",
            "too minor to tell",
            f"h^3 (same kappa at the reference gap) changes the merge order at gamma = {changed_g}; "
            f"{len(eff) - len(changed)}/{len(eff)} gammas keep it; in SI units gamma*h^3 "
            + (
                "never yields"
                if {r["order"] for r in c["cubic_si"]} == {"front"}
                else ", ".join(f"{r['gamma']:g} {r['order']}" for r in c["cubic_si"])
            ),
            not changed,
            "h^3 is far stronger than h beyond the reference gap and weaker inside it, so near the "
            "flip point the order alone changes who merges first",
        )
    )
    return claims


def _weighting_claims(w: dict[str, Any]) -> list[dict[str, Any]]:
    """The P-CBF weighting's claims (experiment 3)."""
    claims = []
    flips = w["flips"]
    first, last = w["normalised"][0], w["normalised"][-1]
    claims.append(
        _claim(
            "Weighting: all on h -> ego behind; more on h^3 -> ego in front",
            "order flips with the weights",
            f"w=0 {first['order']}, w=1 {last['order']}; flips "
            + (", ".join(f"{f['from']:g}->{f['to']:g}" for f in flips) or "none"),
            first["order"] == "behind" and last["order"] == "front" and bool(flips),
            "weights on the basis normalised at the 30 m reference gap; with SI weights every "
            "w puts the cubic term in charge: " + ", ".join(f"{r['w']:g} {r['order']}" for r in w["si"]),
        )
    )
    sw, so = w["spread_weighting"], w["spread_order_alone"]
    wider = (sw["ego_pass_spread_s"] or 0) > (so["ego_pass_spread_s"] or 0) and (
        sw["distinct_ego_pass_times"] > so["distinct_ego_pass_times"]
    )
    claims.append(
        _claim(
            "Weighting gives more diverse behaviour than the order alone",
            "clearly more diverse",
            f"ego pass time over {sw['runs']} weightings: {sw['distinct_ego_pass_times']} distinct, "
            f"{_fmt(sw['ego_pass_spread_s'])} s spread; order alone (w = 0 vs 1): "
            f"{so['distinct_ego_pass_times']} distinct, {_fmt(so['ego_pass_spread_s'])} s",
            wider,
            "intermediate weights yield more than either pure form (the ego passes latest at an "
            "intermediate w)"
            if wider
            else "",
        )
    )
    return claims


def _loop_claims(lp: dict[str, Any]) -> list[dict[str, Any]]:
    """The in-the-loop experiment's claims (experiment 4)."""
    claims = []
    r, dist = lp["result"], lp["distribution"]
    n = dist["starts"]
    claims.append(
        _claim(
            "Without prediction the ego merges behind; with prediction in front",
            "behind -> front",
            f"at the scenario's start {r['order_without']} -> {r['order_with']}; over {n} random starts "
            f"prediction changes the order in {_pct(dist['order_changed_share'])} "
            f"(behind -> front in {_pct(dist['behind_to_front_share'])})",
            r["order_without"] == "behind" and r["order_with"] == "front",
        )
    )
    for key, label in (
        ("ego_reduction_pct", "Ego: less time to pass the merge point"),
        ("merger_reduction_pct", "Merger: less time to pass the merge point"),
        ("task_reduction_pct", "Task completion (last of the two passes) sooner"),
    ):
        q = dist[key]
        holds, verdict = reduction_verdict(q["median"], PAPER[key])
        claims.append(
            _claim(
                label,
                f"{PAPER[key]:.1f} %",
                f"median {_fmt(q['median'], '.1f', ' %')} (quartiles {_fmt(q['q1'], '.1f')} to "
                f"{_fmt(q['q3'], '.1f')} %) over the {q['n']} of {n} random starts it is "
                "defined at (a deadlock without prediction has no pass time)",
                holds,
                f'"matches" means within {BAND_PP:g} percentage points; prediction makes the ego or the '
                f"merger slower in {_pct(dist['slower_share'])} of the starts; the size depends on how "
                "long the two conservative cars hesitate without prediction",
                verdict,
            )
        )
    pw = lp.get("pairwise") or {}
    if pw.get("runs"):
        ok = pw["collisions"] == 0 and pw["violating_steps"] == 0 and pw["row_steps"] > 0
        claims.append(
            _claim(
                "Pairwise condition keeps both adapting vehicles safe",
                "theorem",
                f"{len(pw['runs'])} runs with the pairwise row: {pw['collisions']} collisions, "
                f"{pw['violating_steps']} steps with h < 0, min h "
                f"{_fmt(pw['min_h_controlled_m2'], '.1f')} m^2; the row was applied on "
                f"{pw['row_steps']} vehicle-steps",
                ok,
            )
        )
    if dist.get("noise_runs"):
        share = dist["noise_same_order_share"]
        claims.append(
            _claim(
                "Prediction in the loop survives 0.05 m / 0.05 m/s noise",
                "(not in the paper)",
                f"merge order with prediction as without noise in {_pct(share)} of "
                f"{dist['noise_runs']} random starts",
                share is not None and share >= 0.9,
                "target: at least 90 %",
            )
        )
    return claims


def _noise_claims(nz: dict[str, Any]) -> list[dict[str, Any]]:
    """The noise ladder's claim (experiment 5)."""
    claims = []
    if not nz.get("headline"):
        return claims
    h = nz["headline"]
    claims.append(
        _claim(
            "Style prediction at 0.05 m / 0.05 m/s noise",
            "(not in the paper)",
            f"{h['trials']} trials: {_pct(h['converged_fraction'])} converge, the adaptive rule "
            f"answers right in {_pct(h['classification_accuracy'])}, "
            f"{_pct(h.get('split_accuracy'))} on the right side of the trials' middle kappa; "
            f"RMSE mean {_fmt(h['rmse_mean'], '.2e')}, median |kappa error| "
            f"{_fmt(h['kappa_error_median'], '.3f')}",
            (h["converged_fraction"] or 0) >= 0.9
            and (h["classification_accuracy"] or 0) >= 0.95
            and (h.get("split_accuracy") or 0) >= 0.95,
            "targets: at least 90 % converge, 95 % answered right and 95 % on the right side (the "
            "rule's answer is the same for every trial; the middle kappa splits them in halves)",
        )
    )
    return claims


def _safety_claims(results: dict[str, Any]) -> list[dict[str, Any]]:
    """The safety claim over every experiment run."""
    claims = []
    safety = [results[k]["safety"] for k in EXPERIMENTS if k in results]
    if safety:
        coll = sum(s["collisions"] for s in safety)
        viol = sum(s["violating_steps"] for s in safety)
        runs = sum(s["runs"] for s in safety)
        min_h = min(
            (s["min_h_controlled_m2"] for s in safety if s["min_h_controlled_m2"] is not None), default=None
        )
        min_hm = min((s["min_h_mixed_m2"] for s in safety if s["min_h_mixed_m2"] is not None), default=None)
        inf = sum(s["infeasible_steps"] for s in safety)
        at_start = sum(s["infeasible_at_start"] for s in safety)
        claims.append(
            _claim(
                "Safety: no collision, h >= 0 throughout every run",
                "forward invariance",
                f"{runs} runs: {coll} collisions, {viol} steps with h < 0; min h {_fmt(min_h, '.1f')} m^2 "
                f"(with the SUMO car {_fmt(min_hm, '.1f')} m^2); {inf} infeasible filter steps, "
                f"{at_start} of them at t = 0",
                coll == 0 and viol == 0,
                "infeasible steps are vehicles that could not meet every row within the acceleration "
                "bounds (relaxed or braking at a_min); h stayed >= 0 regardless",
            )
        )
    return claims
