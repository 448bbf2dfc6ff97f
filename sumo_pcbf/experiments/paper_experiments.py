"""The definitions of the paper's experiments: the cases each runs and how its results are reduced
(see :mod:`sumo_pcbf.experiments.paper` for what each experiment is)."""

from __future__ import annotations

import itertools
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from .paper_runner import (
    _adapting,
    _execute,
    _safety_total,
    _styles,
    _yardstick,
    scenario_path,
)

EXPERIMENTS = ("prediction", "classic", "weighting", "loop", "noise")
"""Names accepted by ``--only``, in the order the suite runs them."""

PAPER = {
    "trials": 30,
    "rmse_mean": 6.32e-6,
    "converge_steps": 10,
    "ego_reduction_pct": 39.6,
    "merger_reduction_pct": 10.1,
    "task_reduction_pct": 16.1,
}
"""The paper's numbers."""
PREDICTION_SEED = 20240601
PREDICTION_GAMMA = (0.15, 0.3)  # [1/s] range of the random trials' strength at the reference gap
PREDICTION_KINDS = (("gamma*h", 5), ("h^3", 5), ("q=2", 10), ("q=3", 10))
CLASSIC_GAMMAS = (0.12, 0.15, 0.2, 0.25, 0.3, 0.5, 1.0)
CLASSIC_RAW_GAMMAS = (0.12, 1.0)
WEIGHT_GAMMA = 0.15  # [1/s] gamma0 of the weighting sweep (below the merger's 0.2: all on h yields)
WEIGHTS = tuple(round(0.1 * k, 1) for k in range(11))
RAW_WEIGHTS = (0.0, 0.5, 1.0)
LOOP_EGO_START_M = 18.0  # the ego's departPos in in_the_loop.rou.xml
LOOP_RANDOM_STARTS = 20  # seeded random starts of the in-the-loop experiment
LOOP_START_SEED = 20240602
LOOP_EGO_POS_M = (14.0, 24.0)  # the ego's departPos range [m]
LOOP_SPEED_MPS = (14.0, 16.0)  # the ego's and the merger's departSpeed range [m/s]
LOOP_NOISE = 0.05  # [m, m/s] the in-the-loop runs with prediction are repeated at this noise
LOOP_PAIRWISE_STARTS = 2  # first random starts repeated with both cars adapting, without and with the row
BAND_PP = 5.0
"""[percentage points] a reduction matches the paper's within this band."""
LOOP_ABLATIONS = (  # (label, ego start, estimator overrides): why the paper scenarios' settings
    (
        "package defaults: envelope_tol 1e-9, converge_updates 3",
        LOOP_EGO_START_M,
        ("estimator.envelope_tol=1e-9", "estimator.converge_updates=3"),
    ),
)
QUICK_TRIALS = (0, 5, 20)  # one gamma*h, one h^3 and one q = 3 trial for the fast test subset


# ---------------------------------------------------------------------------------------------
# Styles
# ---------------------------------------------------------------------------------------------
def weighted_alpha(gamma0: float, weights: Sequence[float], h_ref: float) -> list[float]:
    """``alpha`` (paper units) of ``kappa(h) = gamma0 h_ref sum_p w_p (h / h_ref)^(2p-1)``.

    ``alpha_p = gamma0 w_p / h_ref^(2p-2)``: the weights act on the basis normalised at ``h_ref``,
    so every weighting has ``kappa(h_ref) = gamma0 h_ref * sum(w)``.
    """
    return [float(gamma0 * w / h_ref ** (2 * p)) for p, w in enumerate(weights)]


def prediction_styles(h_ref: float, n: int = 30, seed: int = PREDICTION_SEED) -> list[dict[str, Any]]:
    """The random styles of experiment 1 (reproducible): kind, gamma0, weights and ``alpha`` (q = 3).

    In order: ``gamma*h`` alone, ``h^3`` alone, random two-term and random three-term styles
    (``PREDICTION_KINDS``, scaled to ``n`` trials), each with ``gamma0 ~ U(PREDICTION_GAMMA)`` and the
    weights on the basis normalised at ``h_ref`` (:func:`weighted_alpha`).
    """
    rng = np.random.default_rng(seed)
    total = sum(k for _, k in PREDICTION_KINDS)
    counts = [max(1, round(k * n / total)) for _, k in PREDICTION_KINDS]
    counts[-1] += n - sum(counts)
    styles = []
    for (kind, _), count in zip(PREDICTION_KINDS, counts, strict=True):
        for _ in range(count):
            gamma0 = float(rng.uniform(*PREDICTION_GAMMA))
            if kind == "gamma*h":
                w = [1.0, 0.0, 0.0]
            elif kind == "h^3":
                w = [0.0, 1.0, 0.0]
            elif kind == "q=2":
                w1 = float(rng.uniform(0.05, 0.95))
                w = [w1, 1.0 - w1, 0.0]
            else:
                w = [float(x) for x in rng.dirichlet([1.0, 1.0, 1.0])]
            styles.append(
                {
                    "trial": len(styles),
                    "kind": kind,
                    "gamma0": gamma0,
                    "weights": w,
                    "alpha": weighted_alpha(gamma0, w, h_ref),
                }
            )
    return styles


def _toml_list(values: Sequence[float]) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


# ---------------------------------------------------------------------------------------------
# Experiment 1: style prediction
# ---------------------------------------------------------------------------------------------
def prediction_specs(trials: Sequence[int] | None = None) -> list[dict[str, Any]]:
    path = scenario_path("prediction.toml")
    y = _yardstick(path)
    styles = prediction_styles(y["h_ref_m2"], n=PAPER["trials"])
    chosen = styles if trials is None else [styles[k] for k in trials]
    return [
        {
            "name": f"trial{s['trial']:02d} {s['kind']}",
            "experiment": "prediction",
            "scenario": str(path),
            "overrides": [f"control.styles.0.alpha={_toml_list(s['alpha'])}"],
            "meta": s,
            "estimates": [("observer", "target")],
            "distance_pairs": [],
            "watch": [("target", "ramp1", [s["alpha"]]), ("target", "ramp2", [s["alpha"]])],
        }
        for s in chosen
    ]


def _prediction_trial(res: dict[str, Any], h_ref: float) -> dict[str, Any]:
    meta = res["meta"]
    truth = np.asarray(meta["alpha"], dtype=np.float64)
    est = res.get("estimates", {}).get("observer->target", [])
    target = res["vehicles"].get("target", {})
    dt = res["step_length_s"]
    first_bind = target.get("first_binding_s")
    # The start of the interaction: the first step the target's row for a ramp car binds.
    firsts = [b["first_s"] for k, b in res["binding"].items() if k.startswith("target-") and b["first_s"]]
    start = min(firsts) if firsts else None
    conv = [e for e in est if e["converged"]]
    final = np.asarray(est[-1]["alpha"], dtype=np.float64) if est else np.full(truth.size, np.nan)
    q = min(final.size, truth.size)
    err = final[:q] - truth[:q]
    scale = h_ref ** (2.0 * np.arange(q))
    theta_true = truth[:q] * scale
    rmse = float(np.sqrt(np.mean(err**2))) if est else None
    rel = float(np.linalg.norm(err * scale) / np.linalg.norm(theta_true)) if est else None
    steps = elapsed = None
    if conv and first_bind is not None:
        steps = round((conv[0]["time_s"] - first_bind) / dt) + 1
    if conv and start is not None:
        # The paper's count: steps from the start of the interaction to the first step the
        # observer holds a converged estimate.
        elapsed = round((conv[0]["time_s"] - start) / dt) + 1
    # The estimate over time, in steps since the first binding step (for the figure).
    history = []
    for e in est:
        k = None if first_bind is None else round((e["time_s"] - first_bind) / dt) + 1
        history.append(
            {
                "step": k,
                "binding_step": e.get("binding_step"),
                "time_s": e["time_s"],
                "alpha": e["alpha"],
                "converged": e["converged"],
            }
        )
    return {
        "trial": meta["trial"],
        "kind": meta["kind"],
        "gamma0": meta["gamma0"],
        "weights": meta["weights"],
        "true_alpha": truth.tolist(),
        "final_alpha": final.tolist() if est else None,
        "final_converged": bool(est[-1]["converged"]) if est else False,
        "converged": bool(conv),
        "rmse": rmse,
        "relative_error": rel,
        "first_binding_s": first_bind,
        "first_estimate_s": est[0]["time_s"] if est else None,
        "converged_s": conv[0]["time_s"] if conv else None,
        "steps_to_convergence": steps,
        "elapsed_steps_to_convergence": elapsed,
        "interaction_start_s": start,
        "binding_steps_to_convergence": res.get("usable_steps_to_convergence"),
        "updates": len(est),
        "target_fallback_steps": target.get("fallback_steps"),
        "target_relaxed_steps": target.get("relaxed_steps"),
        "history": history,
        "safety": res["safety"],
        "wall_time_s": res["wall_time_s"],
    }


def experiment_prediction(
    trials: Sequence[int] | None = None, workers: int = 1, progress: bool = False
) -> dict[str, Any]:
    """Experiment 1: per trial RMSE of the final estimate and steps to convergence; mean/median/max."""
    wall0 = time.perf_counter()
    y = _yardstick(scenario_path("prediction.toml"))
    results = _execute(prediction_specs(trials), workers, progress, "prediction")
    rows = [_prediction_trial(r, y["h_ref_m2"]) for r in results]
    by_kind = {}
    for kind, _ in PREDICTION_KINDS:
        k_rows = [r for r in rows if r["kind"] == kind]
        if k_rows:
            by_kind[kind] = {
                "trials": len(k_rows),
                "converged": sum(r["converged"] for r in k_rows),
                "rmse": _stats(k_rows, "rmse"),
                "binding_steps": _stats(k_rows, "binding_steps_to_convergence"),
                "control_steps": _stats(k_rows, "steps_to_convergence"),
            }
    from ..scenario import load_scenario

    scenario = load_scenario(scenario_path("prediction.toml"))
    est_cfg = scenario.estimator
    return {
        "scenario": "prediction.toml",
        "yardstick": y,
        "a_min_mps2": scenario.control.a_min_mps2,
        "estimator": {
            "q": est_cfg.q,
            "envelope_tol": est_cfg.envelope_tol,
            "converge_tol": est_cfg.converge_tol,
            "converge_updates": est_cfg.converge_updates,
            "ridge": est_cfg.ridge,
            "window": est_cfg.window,
            "targets": est_cfg.targets,
        },
        "trials": rows,
        "n_trials": len(rows),
        "n_converged": int(sum(r["converged"] for r in rows)),
        "n_final_converged": int(sum(r["final_converged"] for r in rows)),
        "rmse": _stats(rows, "rmse"),
        "relative_error": _stats(rows, "relative_error"),
        "binding_steps": _stats(rows, "binding_steps_to_convergence"),
        "control_steps": _stats(rows, "steps_to_convergence"),
        "elapsed_steps": _stats(rows, "elapsed_steps_to_convergence"),
        "by_kind": by_kind,
        "safety": _safety_total(results),
        "wall_time_s": time.perf_counter() - wall0,
    }


def _stats(rows: list[dict[str, Any]], key: str) -> dict[str, Any]:
    """Mean, median and max of ``key`` over the rows that have it, and which trial is the max."""
    vals = [(r[key], r["trial"]) for r in rows if r.get(key) is not None]
    if not vals:
        return {"n": 0, "mean": None, "median": None, "max": None, "max_trial": None}
    x = np.asarray([v for v, _ in vals], dtype=np.float64)
    k = int(np.argmax(x))
    return {
        "n": len(vals),
        "mean": float(x.mean()),
        "median": float(np.median(x)),
        "max": float(x[k]),
        "max_trial": vals[k][1],
    }


# ---------------------------------------------------------------------------------------------
# Experiments 2 and 3: two cars, the ego's style varied
# ---------------------------------------------------------------------------------------------
def _two_car_spec(name: str, experiment: str, alpha: Sequence[float], meta: dict) -> dict[str, Any]:
    path = scenario_path("two_car.toml")
    merger = _styles(path)["merger"]
    return {
        "name": name,
        "experiment": experiment,
        "scenario": str(path),
        "overrides": [f"control.styles.0.alpha={_toml_list(alpha)}"],
        "meta": {**meta, "alpha": [float(a) for a in alpha]},
        "distance_pairs": [("ego", "merger")],
        "watch": [("ego", "merger", [alpha]), ("merger", "ego", [merger])],
        "stop_after": ("ego", "merger"),
    }


def _merge_outcome(res: dict[str, Any], ego: str = "ego", other: str = "merger") -> dict[str, Any]:
    te = res["vehicles"].get(ego, {}).get("pass_time_s")
    to = res["vehicles"].get(other, {}).get("pass_time_s")
    if te is None and to is None:
        order = "deadlock"
    elif to is None or (te is not None and te < to):
        order = "front"
    else:
        order = "behind"
    pair = res["pairs"].get(f"{ego}-{other}", {})
    return {
        "order": order,
        "ego_pass_s": te,
        "other_pass_s": to,
        "min_distance_m": pair.get("min_distance_m"),
        "ego_min_speed_mps": res["vehicles"].get(ego, {}).get("min_speed_mps"),
        "ego_infeasible_steps": res["vehicles"].get(ego, {}).get("relaxed_steps", 0)
        + res["vehicles"].get(ego, {}).get("fallback_steps", 0),
        "other_infeasible_steps": res["vehicles"].get(other, {}).get("relaxed_steps", 0)
        + res["vehicles"].get(other, {}).get("fallback_steps", 0),
    }


def _sweep_row(res: dict[str, Any]) -> dict[str, Any]:
    pair = res["pairs"].get("ego-merger", {})
    return {
        **res["meta"],
        **_merge_outcome(res),
        "ego": res["vehicles"].get("ego"),
        "merger": res["vehicles"].get("merger"),
        "safety": res["safety"],
        "distance_series": {"t": pair.get("t", []), "distance_m": pair.get("distance_m", [])},
        "wall_time_s": res["wall_time_s"],
    }


def _flips(rows: list[dict[str, Any]], key: str) -> list[dict[str, Any]]:
    """Where the merge order changes between consecutive rows of a sweep (sorted by ``key``)."""
    out = []
    for a, b in itertools.pairwise(rows):
        if a["order"] != b["order"]:
            out.append({"from": a[key], "to": b[key], "orders": [a["order"], b["order"]]})
    return out


def _spread(rows: list[dict[str, Any]]) -> dict[str, Any]:
    te = [r["ego_pass_s"] for r in rows if r["ego_pass_s"] is not None]
    md = [r["min_distance_m"] for r in rows if r["min_distance_m"] is not None]
    return {
        "runs": len(rows),
        "orders": sorted({r["order"] for r in rows}),
        "distinct_ego_pass_times": len({round(t, 2) for t in te}),
        "ego_pass_range_s": [min(te), max(te)] if te else None,
        "ego_pass_spread_s": (max(te) - min(te)) if te else None,
        "min_distance_range_m": [min(md), max(md)] if md else None,
        "min_distance_spread_m": (max(md) - min(md)) if md else None,
    }


def classic_specs(
    gammas: Sequence[float] = CLASSIC_GAMMAS, raw_gammas: Sequence[float] = CLASSIC_RAW_GAMMAS
) -> list[dict[str, Any]]:
    h_ref = _yardstick(scenario_path("two_car.toml"))["h_ref_m2"]
    specs = []
    for g in gammas:
        specs.append(_two_car_spec(f"gamma*h g={g:g}", "classic", [g], {"form": "gamma*h", "gamma": g}))
    for g in gammas:
        alpha = weighted_alpha(g, [0.0, 1.0], h_ref)
        specs.append(
            _two_car_spec(
                f"gamma*h^3 (normalised) g={g:g}",
                "classic",
                alpha,
                {"form": "gamma*h^3 normalised", "gamma": g},
            )
        )
    for g in raw_gammas:
        specs.append(
            _two_car_spec(
                f"gamma*h^3 (SI) g={g:g}", "classic", [0.0, g], {"form": "gamma*h^3 SI", "gamma": g}
            )
        )
    return specs


def experiment_classic(
    gammas: Sequence[float] = CLASSIC_GAMMAS,
    raw_gammas: Sequence[float] = CLASSIC_RAW_GAMMAS,
    workers: int = 1,
    progress: bool = False,
) -> dict[str, Any]:
    """Experiment 2: merge order, minimum distance and ego pass time for every classic CBF."""
    wall0 = time.perf_counter()
    results = _execute(classic_specs(gammas, raw_gammas), workers, progress, "classic")
    rows = [_sweep_row(r) for r in results]
    linear = sorted((r for r in rows if r["form"] == "gamma*h"), key=lambda r: r["gamma"])
    cubic = sorted((r for r in rows if r["form"] == "gamma*h^3 normalised"), key=lambda r: r["gamma"])
    raw = sorted((r for r in rows if r["form"] == "gamma*h^3 SI"), key=lambda r: r["gamma"])
    order_effect = []
    for a in linear:
        b = next((c for c in cubic if c["gamma"] == a["gamma"]), None)
        if b is not None:
            order_effect.append(
                {
                    "gamma": a["gamma"],
                    "order_h": a["order"],
                    "order_h3": b["order"],
                    "ego_pass_h_s": a["ego_pass_s"],
                    "ego_pass_h3_s": b["ego_pass_s"],
                    "same_order": a["order"] == b["order"],
                }
            )
    return {
        "scenario": "two_car.toml",
        "yardstick": _yardstick(scenario_path("two_car.toml")),
        "merger_alpha": [0.2],
        "linear": linear,
        "cubic_normalised": cubic,
        "cubic_si": raw,
        "flips_gamma_h": _flips(linear, "gamma"),
        "flips_gamma_h3": _flips(cubic, "gamma"),
        "order_effect": order_effect,
        "spread_gamma_h": _spread(linear),
        "safety": _safety_total(results),
        "wall_time_s": time.perf_counter() - wall0,
    }


def weighting_specs(
    weights: Sequence[float] = WEIGHTS, raw_weights: Sequence[float] = RAW_WEIGHTS
) -> list[dict[str, Any]]:
    h_ref = _yardstick(scenario_path("two_car.toml"))["h_ref_m2"]
    specs = []
    for w in weights:
        alpha = weighted_alpha(WEIGHT_GAMMA, [1.0 - w, w], h_ref)
        specs.append(
            _two_car_spec(
                f"w={w:g} (normalised)",
                "weighting",
                alpha,
                {"basis": "normalised", "w": w, "gamma0": WEIGHT_GAMMA},
            )
        )
    for w in raw_weights:
        specs.append(
            _two_car_spec(f"w={w:g} (SI)", "weighting", [1.0 - w, w], {"basis": "SI", "w": w, "gamma0": 1.0})
        )
    return specs


def experiment_weighting(
    weights: Sequence[float] = WEIGHTS,
    raw_weights: Sequence[float] = RAW_WEIGHTS,
    workers: int = 1,
    progress: bool = False,
) -> dict[str, Any]:
    """Experiment 3: merge order and pass times per weighting of ``[h, h^3]``; where the order flips."""
    wall0 = time.perf_counter()
    results = _execute(weighting_specs(weights, raw_weights), workers, progress, "weighting")
    rows = [_sweep_row(r) for r in results]
    norm = sorted((r for r in rows if r["basis"] == "normalised"), key=lambda r: r["w"])
    raw = sorted((r for r in rows if r["basis"] == "SI"), key=lambda r: r["w"])
    ends = [r for r in norm if r["w"] in (0.0, 1.0)]
    return {
        "scenario": "two_car.toml",
        "yardstick": _yardstick(scenario_path("two_car.toml")),
        "gamma0": WEIGHT_GAMMA,
        "merger_alpha": [0.2],
        "normalised": norm,
        "si": raw,
        "flips": _flips(norm, "w"),
        "flips_si": _flips(raw, "w"),
        "spread_weighting": _spread(norm),
        "spread_order_alone": _spread(ends),
        "spread_si": _spread(raw),
        "safety": _safety_total(results),
        "wall_time_s": time.perf_counter() - wall0,
    }


# ---------------------------------------------------------------------------------------------
# Experiment 4: prediction in the loop
# ---------------------------------------------------------------------------------------------
def loop_starts(n: int = LOOP_RANDOM_STARTS, seed: int = LOOP_START_SEED) -> list[dict[str, float]]:
    """``n`` reproducible random starts: the ego's position ``U(LOOP_EGO_POS_M)`` and the ego's and
    the merger's speeds ``U(LOOP_SPEED_MPS)`` (the merger and the slow car keep the route file's
    positions)."""
    rng = np.random.default_rng(seed)
    return [
        {
            "start": k,
            "ego_pos_m": round(float(rng.uniform(*LOOP_EGO_POS_M)), 3),
            "ego_speed_mps": round(float(rng.uniform(*LOOP_SPEED_MPS)), 3),
            "merger_speed_mps": round(float(rng.uniform(*LOOP_SPEED_MPS)), 3),
        }
        for k in range(n)
    ]


def _loop_spec(
    start: float | dict[str, float],
    pred: bool,
    extra: Sequence[str] = (),
    label: str = "",
    variant: str = "",
) -> dict[str, Any]:
    """One in-the-loop case: ``start`` is the ego's departPos [m] or a :func:`loop_starts` entry;
    ``variant`` tags the repeated runs (``"noise"``, ``"both"``, ``"pairwise"``)."""
    path = scenario_path("in_the_loop.toml")
    alphas = list(_styles(path).values())
    if isinstance(start, dict):
        pos = start["ego_pos_m"]
        speeds = {"ego": start["ego_speed_mps"], "merger": start["merger_speed_mps"]}
        name = (
            f"start {start['start']} (ego {pos:g} m at {speeds['ego']:g} m/s, "
            f"merger {speeds['merger']:g} m/s)"
        )
        meta = {**start, "ego_start_m": pos}
    else:
        pos, speeds, name = start, {}, f"ego start {start:g} m"
        meta = {"ego_start_m": start}
    name += f", {'with' if pred else 'without'} prediction"
    return {
        "name": name + (f" ({label or variant})" if label or variant else ""),
        "experiment": "loop",
        "scenario": str(path),
        "overrides": ([] if pred else ["estimator.enabled=false"]) + list(extra),
        "depart_pos": {} if pos == LOOP_EGO_START_M else {"ego": pos},
        "depart_speed": speeds,
        "meta": {**meta, "prediction": pred, "ablation": label, "variant": variant},
        "estimates": [("ego", "merger"), ("merger", "ego")],
        "distance_pairs": [("ego", "merger"), ("merger", "slow")],
        "watch": [("ego", "merger", alphas), ("merger", "ego", alphas), ("merger", "slow", alphas)],
        "stop_after": ("ego", "merger"),
    }


def loop_specs(
    starts: Sequence[dict[str, float]] = (),
    ablations: Sequence[tuple] = (),
    noise: float | None = LOOP_NOISE,
    pairwise: int = LOOP_PAIRWISE_STARTS,
) -> list[dict[str, Any]]:
    """The scenario's own start without and with prediction; every random start without and with
    prediction, and with prediction at ``noise``; the first ``pairwise`` random starts with
    prediction and both cars adapting, without and with the pairwise row; then the ablation runs
    (with prediction)."""
    specs = [_loop_spec(LOOP_EGO_START_M, pred) for pred in (False, True)]
    specs += [_loop_spec(st, pred) for st in starts for pred in (False, True)]
    if noise:
        noisy = [
            f"observation.position_noise_m={noise!r}",
            f"observation.speed_noise_mps={noise!r}",
        ]
        specs += [_loop_spec(st, True, noisy, variant="noise") for st in starts]
    # The theorem's setting with both cars adapting (each answers its estimate of the other):
    # without the row, then with it.
    both = ["adaptive.vehicles=[]"]
    specs += [_loop_spec(st, True, both, variant="both") for st in starts[:pairwise]]
    specs += [
        _loop_spec(st, True, [*both, "adaptive.pairwise_row=true"], variant="pairwise")
        for st in starts[:pairwise]
    ]
    specs += [_loop_spec(start, True, extra, label) for label, start, extra in ablations]
    return specs


def _negotiation(res: dict[str, Any]) -> dict[str, Any]:
    """The negotiation: the steps at which the ego's row for the merger or the merger's row for the
    ego binds (the paper's green interval: their constraints are active, the nominals modified)."""
    segs = []
    for key in ("ego-merger", "merger-ego"):
        segs += res["binding"].get(key, {}).get("segments", [])
    segs.sort()
    merged: list[list[float]] = []
    for s0, s1 in segs:
        if merged and s0 <= merged[-1][1] + 0.1 + 1e-9:
            merged[-1][1] = max(merged[-1][1], s1)
        else:
            merged.append([s0, s1])
    return {
        "interval_s": [merged[0][0], merged[-1][1]] if merged else None,
        "segments": merged,
        "ego_binding_steps": res["binding"].get("ego-merger", {}).get("steps", 0),
        "merger_binding_steps": res["binding"].get("merger-ego", {}).get("steps", 0),
        "merger_slow_binding": res["binding"].get("merger-slow", {}).get("segments", []),
    }


def _loop_run(res: dict[str, Any]) -> dict[str, Any]:
    est = res.get("estimates", {}).get("ego->merger", [])
    conv = [e for e in est if e["converged"]]
    back = res.get("estimates", {}).get("merger->ego", [])
    back_conv = [e for e in back if e["converged"]]
    ego, merger = res["vehicles"].get("ego", {}), res["vehicles"].get("merger", {})
    te, tm = ego.get("pass_time_s"), merger.get("pass_time_s")
    task = None if te is None or tm is None else max(te, tm)
    return {
        **res["meta"],
        **_merge_outcome(res),
        "pairwise_row_steps": res.get("pairwise_row_steps", 0),
        "merger_pass_s": tm,
        "task_time_s": task,
        "negotiation": _negotiation(res),
        "ego_estimate_converged_s": conv[0]["time_s"] if conv else None,
        "ego_estimate_of_merger": conv[0]["alpha"] if conv else (est[-1]["alpha"] if est else None),
        "merger_true_alpha": conv[0]["true_alpha"] if conv else None,
        "estimate_updates": len(est),
        # The merger's own estimate of the ego: it acts on it only if adaptive.vehicles lists it.
        "merger_estimate_converged_s": back_conv[0]["time_s"] if back_conv else None,
        "merger_estimate_of_ego": back_conv[0]["alpha"] if back_conv else None,
        "ego_true_alpha_then": back_conv[0]["true_alpha"] if back_conv else None,
        "ego": ego,
        "merger": merger,
        "slow": res["vehicles"].get("slow"),
        "series": {k: res["series"][k] for k in ("ego", "merger", "slow") if k in res["series"]},
        "pairs": res["pairs"],
        "safety": res["safety"],
        "wall_time_s": res["wall_time_s"],
    }


def _reduction(before: float | None, after: float | None) -> float | None:
    if before is None or after is None or before <= 0:
        return None
    return 100.0 * (before - after) / before


def _compare(without: dict[str, Any], with_: dict[str, Any]) -> dict[str, Any]:
    return {
        "ego_start_m": with_["ego_start_m"],
        "order_without": without["order"],
        "order_with": with_["order"],
        "ego_pass_without_s": without["ego_pass_s"],
        "ego_pass_with_s": with_["ego_pass_s"],
        "merger_pass_without_s": without["merger_pass_s"],
        "merger_pass_with_s": with_["merger_pass_s"],
        "task_without_s": without["task_time_s"],
        "task_with_s": with_["task_time_s"],
        "ego_reduction_pct": _reduction(without["ego_pass_s"], with_["ego_pass_s"]),
        "merger_reduction_pct": _reduction(without["merger_pass_s"], with_["merger_pass_s"]),
        "task_reduction_pct": _reduction(without["task_time_s"], with_["task_time_s"]),
        "ego_estimate_converged_s": with_["ego_estimate_converged_s"],
    }


def _quartiles(values: list[float | None]) -> dict[str, Any]:
    x = np.asarray([v for v in values if v is not None], dtype=np.float64)
    if not x.size:
        return {"n": 0, "median": None, "q1": None, "q3": None, "min": None, "max": None}
    q1, med, q3 = np.percentile(x, [25, 50, 75])
    return {"n": int(x.size), "median": float(med), "q1": float(q1), "q3": float(q3), "min": float(x.min()),
            "max": float(x.max())}  # fmt: skip


def _slower(c: dict[str, Any]) -> bool:
    """Whether prediction made the ego or the merger pass later (or not at all)."""
    for who in ("ego", "merger"):
        before, after = c[f"{who}_pass_without_s"], c[f"{who}_pass_with_s"]
        if after is None and before is not None:
            return True
        if after is not None and before is not None and after > before + 1e-9:
            return True
    return False


def _distribution(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The reductions over the random starts, and the shares the report states."""
    n = len(rows)
    noisy = [r for r in rows if r.get("order_with_noise") is not None]
    return {
        "starts": n,
        "ego_reduction_pct": _quartiles([r["ego_reduction_pct"] for r in rows]),
        "merger_reduction_pct": _quartiles([r["merger_reduction_pct"] for r in rows]),
        "task_reduction_pct": _quartiles([r["task_reduction_pct"] for r in rows]),
        "order_changed_share": sum(r["order_without"] != r["order_with"] for r in rows) / n if n else None,
        "behind_to_front_share": sum(
            r["order_without"] != "front" and r["order_with"] == "front" for r in rows
        )
        / n
        if n
        else None,
        "slower_share": sum(_slower(r) for r in rows) / n if n else None,
        "noise_runs": len(noisy),
        "noise_same_order_share": sum(r["order_with_noise"] == r["order_with"] for r in noisy) / len(noisy)
        if noisy
        else None,
    }


def experiment_loop(
    n_starts: int = LOOP_RANDOM_STARTS,
    ablations: Sequence[tuple] = LOOP_ABLATIONS,
    workers: int = 1,
    progress: bool = False,
    noise: float | None = LOOP_NOISE,
    pairwise: int = LOOP_PAIRWISE_STARTS,
) -> dict[str, Any]:
    """Experiment 4: pass times, task time, merge orders and reductions with and without prediction,
    at the scenario's ego start and over ``n_starts`` seeded random starts (:func:`loop_starts`),
    whose distribution is the headline; the runs with prediction again at ``noise`` (does the merge
    order survive it?); ``pairwise`` starts with the paper's pairwise row; ``ablations``: other
    estimator settings at given starts (with prediction, against the run without at that start)."""
    wall0 = time.perf_counter()
    starts = loop_starts(n_starts)
    extra_starts = sorted({a[1] for a in ablations} - {LOOP_EGO_START_M})
    specs = loop_specs(starts, ablations, noise, pairwise)
    specs += [_loop_spec(st, False) for st in extra_starts]
    results = _execute(specs, workers, progress, "loop")
    runs = [_loop_run(r) for r in results]

    def pick(pred: bool, variant: str = "", start: int | None = None, pos: float | None = None):
        for r in runs:
            if r["prediction"] != pred or r["variant"] != variant or r["ablation"]:
                continue
            if start is not None and r.get("start") == start:
                return r
            if start is None and pos is not None and r.get("start") is None and r["ego_start_m"] == pos:
                return r
        return None

    rows = []
    for st in starts:
        k = st["start"]
        c = _compare(pick(False, start=k), pick(True, start=k))
        c.update({key: st[key] for key in ("start", "ego_speed_mps", "merger_speed_mps")})
        noisy = pick(True, "noise", start=k)
        c["order_with_noise"] = noisy["order"] if noisy else None
        c["ego_pass_with_noise_s"] = noisy["ego_pass_s"] if noisy else None
        rows.append(c)
    pairwise_rows = []
    for st in starts[:pairwise]:
        r = pick(True, "pairwise", start=st["start"])
        if r is not None:
            base = pick(True, "both", start=st["start"])
            pairwise_rows.append(
                {
                    "start": st["start"],
                    "order": r["order"],
                    "order_without_row": base["order"],
                    "ego_pass_s": r["ego_pass_s"],
                    "merger_pass_s": r["merger_pass_s"],
                    "pairwise_row_steps": r["pairwise_row_steps"],
                    "min_distance_m": (r["pairs"].get("ego-merger") or {}).get("min_distance_m"),
                    "safety": r["safety"],
                }
            )
    without, with_ = pick(False, pos=LOOP_EGO_START_M), pick(True, pos=LOOP_EGO_START_M)
    result = _compare(without, with_)
    for key in ("merger_estimate_converged_s", "merger_estimate_of_ego", "ego_true_alpha_then"):
        result[key] = with_[key]
    ablation_rows = []
    for r in (r for r in runs if r["ablation"]):
        base = pick(False, pos=r["ego_start_m"])
        c = _compare(base, r)
        c.update(
            {
                "ablation": r["ablation"],
                "ego_estimate_of_merger": r["ego_estimate_of_merger"],
                "merger_estimate_converged_s": r["merger_estimate_converged_s"],
                "merger_estimate_of_ego": r["merger_estimate_of_ego"],
                "ego_true_alpha_then": r["ego_true_alpha_then"],
                "infeasible_steps": r["safety"]["infeasible_steps"],
            }
        )
        ablation_rows.append(c)
    return {
        "scenario": "in_the_loop.toml",
        "ego_start_m": LOOP_EGO_START_M,
        "styles": _styles(scenario_path("in_the_loop.toml")),
        "adapting": _adapting(scenario_path("in_the_loop.toml")),
        "start_ranges": {
            "ego_pos_m": list(LOOP_EGO_POS_M),
            "speed_mps": list(LOOP_SPEED_MPS),
            "seed": LOOP_START_SEED,
            "noise": noise,
        },
        "without": without,
        "with": with_,
        "result": result,
        "starts": rows,
        "distribution": _distribution(rows),
        "pairwise": {
            "runs": pairwise_rows,
            "collisions": sum(r["safety"]["collisions"] for r in pairwise_rows),
            "violating_steps": sum(r["safety"]["violating_steps"] for r in pairwise_rows),
            "min_h_controlled_m2": min(
                (
                    r["safety"]["min_h_controlled_m2"]
                    for r in pairwise_rows
                    if r["safety"]["min_h_controlled_m2"] is not None
                ),
                default=None,
            ),
            "row_steps": sum(r["pairwise_row_steps"] for r in pairwise_rows),
        },
        "ablations": ablation_rows,
        "safety": _safety_total(results),
        "wall_time_s": time.perf_counter() - wall0,
    }
