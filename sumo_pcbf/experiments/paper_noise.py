"""Experiment ``noise`` of ``sumo-pcbf paper``: the prediction trials through noisy, late messages.

The observer and every P-CBF car perceive the others through the scenario's ``[observation]``
model (:mod:`sumo_pcbf.observation`): Gaussian errors on positions (per axis) and speeds, and a
latency. For each level the prediction trials run as in experiment 1 and report

* ``rmse_mean``, ``rmse_max``: the RMSE of the final estimate (paper units, as the paper);
* ``converged_fraction``: the share of trials whose estimate has converged at the end;
* ``median_convergence_steps``: elapsed steps from the start of the target's interaction (the
  first step its row binds, in the same trial without noise) to the first converged estimate the
  observer holds;
* ``classification_accuracy``: the share of trials in which the adaptive rule of the in-the-loop
  experiment (its styles, reference gap and mirror rule) picks, from the observer's final estimate,
  the answer the target's true ``alpha`` calls for (an unconverged estimate gets the rule's
  default answer);
* ``split_accuracy``: the share of trials whose final estimate is converged and on the same side
  as the true ``alpha`` of ``split_kappa`` (a boundary through the middle of the trials' true
  ``kappa`` at that reference gap, :func:`split_kappa`; ``None`` without one). The rule answers
  with the style nearest in ``log kappa``; when every trial's true style calls for the same answer
  (``true_answers`` in the experiment's result), ``classification_accuracy`` alone cannot tell a
  bolder target from a more timid one, and the split can;
* ``kappa_error_median``, ``kappa_error_max``: ``|kappa_hat / kappa - 1|`` at that reference gap;
* the safety figures on true states (SUMO's positions).

The zero level is experiment 1 itself when the suite ran it; otherwise it runs here.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np

NOISE_LEVELS = (0.0, 1e-3, 1e-2, 0.05, 0.1)
"""Position [m] and speed [m/s] noise of the ladder (the same number for both)."""
NOISE_LATENCIES = (0.0, 0.1)
"""[s] message latencies of the ladder."""
HEADLINE_LEVEL = (0.05, 0.0)
"""(noise, latency) at which the issue's targets are judged: every trial runs there."""
LADDER_TRIALS = (0, 5, 10, 20)
"""The trials run at the other noisy levels (4 of 30, one of each kind: gamma*h, h^3, q=2, q=3), so
that the whole suite stays within its time budget."""


def _level_overrides(noise: float, latency: float) -> list[str]:
    return [
        f"observation.position_noise_m={noise!r}",
        f"observation.speed_noise_mps={noise!r}",
        f"observation.latency_s={latency!r}",
    ]


def noise_specs(levels: Sequence[tuple[float, float]], trials_at: dict) -> list[dict[str, Any]]:
    """Prediction cases for every (noise, latency) level; ``trials_at[level]`` picks the trials."""
    from .paper_experiments import prediction_specs

    specs = []
    for noise, latency in levels:
        for spec in prediction_specs(trials_at[(noise, latency)]):
            spec = dict(spec)
            spec["name"] = f"{spec['name']} noise {noise:g} latency {latency:g}"
            spec["experiment"] = "noise"
            spec["overrides"] = [*spec["overrides"], *_level_overrides(noise, latency)]
            spec["meta"] = {**spec["meta"], "noise": noise, "latency_s": latency}
            specs.append(spec)
    return specs


def adaptive_rule():
    """The in-the-loop experiment's adaptive rule (:class:`~sumo_pcbf.adaptive.StyleTable`)."""
    from ..adaptive import StyleTable
    from ..scenario import load_scenario
    from .paper_runner import scenario_path

    sc = load_scenario(scenario_path("in_the_loop.toml"))
    return StyleTable(
        styles={s.name: list(s.alpha) for s in sc.control.styles},
        r_safe_m=sc.control.r_safe_m,
        reference_gap_m=sc.adaptive.reference_gap_m,
        response=dict(sc.adaptive.response),
        default=sc.adaptive.default or None,
    )


def split_kappa(rows: list[dict[str, Any]], rule) -> float | None:
    """A boundary [m^2/s] through the middle of the trials' true ``kappa`` at the rule's reference
    gap: the geometric mean of the two middle values in order (``n // 2`` of the trials lie
    below it), so that no trial sits on it."""
    if len(rows) < 2:
        return None
    truth = np.asarray([r["true_alpha"] for r in rows], dtype=np.float64)
    k = np.sort(rule.aggressiveness(truth))
    m = k.size // 2
    return float(np.sqrt(k[m - 1] * k[m]))


def classify_trials(rows: list[dict[str, Any]], rule, split: float | None = None) -> None:
    """Add ``right_answer``, ``right_side`` (of ``split``, see :func:`split_kappa`) and
    ``kappa_error`` (at the rule's reference gap) to every trial row."""
    for r in rows:
        truth = np.asarray(r["true_alpha"], dtype=np.float64)[None]
        want = int(rule.respond(truth, [True])[0])
        est = r["final_alpha"]
        if est is None:
            got, err = rule.default_index, None
        else:
            got = int(rule.respond(np.asarray(est, dtype=np.float64)[None], [r["final_converged"]])[0])
            k_hat = float(rule.aggressiveness(np.asarray(est, dtype=np.float64))[0])
            k_true = float(rule.aggressiveness(truth)[0])
            err = abs(k_hat / k_true - 1.0)
        r["right_answer"] = got == want
        r["true_answer"] = rule.names[want]
        r["right_side"] = (
            None
            if split is None
            else est is not None
            and bool(r["final_converged"])
            and (k_hat > split) == (float(rule.aggressiveness(truth)[0]) > split)
        )
        r["kappa_error"] = err


def _level(rows: list[dict[str, Any]], noise: float, latency: float) -> dict[str, Any]:
    from .paper_runner import _safety_total

    rmse = [r["rmse"] for r in rows if r["rmse"] is not None]
    steps = [r["elapsed_steps_to_convergence"] for r in rows if r["elapsed_steps_to_convergence"] is not None]
    kerr = [r["kappa_error"] for r in rows if r["kappa_error"] is not None]
    n = len(rows)
    return {
        "position_noise_m": noise,
        "speed_noise_mps": noise,
        "latency_s": latency,
        "trials": n,
        "trial_ids": [r["trial"] for r in rows],
        "rmse_mean": float(np.mean(rmse)) if rmse else None,
        "rmse_max": float(np.max(rmse)) if rmse else None,
        "converged_fraction": sum(r["final_converged"] for r in rows) / n if n else None,
        "median_convergence_steps": float(np.median(steps)) if steps else None,
        "max_convergence_steps": int(np.max(steps)) if steps else None,
        "classification_accuracy": sum(r["right_answer"] for r in rows) / n if n else None,
        "split_accuracy": (
            sum(r["right_side"] for r in rows) / n if n and rows[0]["right_side"] is not None else None
        ),
        "kappa_error_median": float(np.median(kerr)) if kerr else None,
        "kappa_error_max": float(np.max(kerr)) if kerr else None,
        "safety": _safety_total([{"safety": r["safety"]} for r in rows]),
    }


def experiment_noise(
    zero_level: list[dict[str, Any]] | None = None,
    workers: int = 1,
    progress: bool = False,
    levels: Sequence[tuple[float, float]] | None = None,
    ladder_trials: Sequence[int] = LADDER_TRIALS,
    headline_trials: Sequence[int] | None = None,
) -> dict[str, Any]:
    """The noise ladder: one entry per (noise, latency) level (``zero_level``: experiment 1's trial
    rows, reused for the exact level; ``headline_trials``: the trials at :data:`HEADLINE_LEVEL`,
    all 30 by default)."""
    from .paper_experiments import PAPER, _prediction_trial
    from .paper_runner import _execute, _yardstick, scenario_path

    wall0 = time.perf_counter()
    if levels is None:
        levels = [(n, lat) for lat in NOISE_LATENCIES for n in NOISE_LEVELS]
    head_trials = list(range(PAPER["trials"])) if headline_trials is None else list(headline_trials)
    trials_at = {lv: head_trials if lv == HEADLINE_LEVEL else list(ladder_trials) for lv in levels}
    if zero_level is None:
        zero_level = []
    run_levels = [lv for lv in levels if not (lv == (0.0, 0.0) and zero_level)]
    results = _execute(noise_specs(run_levels, trials_at), workers, progress, "noise")
    h_ref = _yardstick(scenario_path("prediction.toml"))["h_ref_m2"]
    rule = adaptive_rule()
    by_level: dict[tuple[float, float], list[dict[str, Any]]] = {lv: [] for lv in levels}
    for res in results:
        row = _prediction_trial(res, h_ref)
        by_level[(res["meta"]["noise"], res["meta"]["latency_s"])].append(row)
    if (0.0, 0.0) in by_level and zero_level:
        by_level[(0.0, 0.0)] = [dict(r) for r in zero_level]
    from .paper_runner import _safety_total

    # The interaction starts where it starts without noise: the binding of a row is told from the
    # true geometry, which noisy rows do not use.
    starts = {r["trial"]: r["interaction_start_s"] for r in by_level.get((0.0, 0.0), [])}
    dt = float(results[0]["step_length_s"]) if results else 0.01
    for rows in by_level.values():
        for r in rows:
            if starts.get(r["trial"]) is not None:
                r["interaction_start_s"] = starts[r["trial"]]
                conv = r.get("converged_s")
                r["elapsed_steps_to_convergence"] = (
                    None if conv is None else round((conv - r["interaction_start_s"]) / dt) + 1
                )
    entries = []
    every = []
    # The boundary from every trial's true style (the level with the most trials; all levels
    # draw their trials from the same list).
    split = split_kappa(max(by_level.values(), key=len), rule)
    for lv in levels:
        rows = sorted(by_level[lv], key=lambda r: r["trial"])
        classify_trials(rows, rule, split)
        entries.append(_level(rows, *lv))
        every += [{"safety": r["safety"]} for r in rows]
    head = next((e for e in entries if (e["position_noise_m"], e["latency_s"]) == HEADLINE_LEVEL), None)
    return {
        "scenario": "prediction.toml",
        "rule": {"styles": dict(zip(rule.names, rule.alphas.tolist(), strict=True))},
        "split_kappa": split,
        # The answers the trials' true styles call for (one answer: "answered right" cannot fail
        # on the class, see split_accuracy).
        "true_answers": sorted({r["true_answer"] for rows in by_level.values() for r in rows}),
        "levels": entries,
        "headline": head,
        "ladder_trials": list(ladder_trials),
        "safety": _safety_total(every),
        "wall_time_s": time.perf_counter() - wall0,
    }
