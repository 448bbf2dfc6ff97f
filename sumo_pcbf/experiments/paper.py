"""The paper's four experiments in SUMO: ``sumo-pcbf paper [--out DIR] [--only NAME]``.

Lyu, Luo, Dolan, "Adaptive Safe Merging Control for Heterogeneous Autonomous Vehicles using
Parametric Control Barrier Functions". Every run is a real SUMO co-simulation
(:func:`sumo_pcbf.runner.run`) of a scenario in ``scenarios/paper/`` on the paper's single-lane zipper
merge (``networks/merge_1lane.net.xml``) at the paper's 0.01 s step:

``prediction`` (experiment 1, ``prediction.toml``)
    A main-road P-CBF car (the *target*) yields to two very aggressive ramp cars; an observer behind
    it estimates its ``alpha`` online. 30 trials with random styles (:func:`prediction_styles`),
    including ``gamma h`` alone and ``h^3`` alone, up to ``q = 3``. Per trial: the RMSE of the final
    estimate (paper units) and the steps to convergence: the steps at which the target's row binds
    with its acceleration inside its bounds (the samples the regression can use) up to the first
    converged estimate, and every step since the first such one.
``classic`` (experiment 2, ``two_car.toml``)
    Ego on the main road, merger on the ramp with ``kappa = 0.2 h``; the ego uses the classic CBF
    ``gamma h`` for a range of ``gamma``, and ``gamma h^3`` (the order) both normalised to the same
    strength at the reference gap and literally in SI units.
``weighting`` (experiment 3, ``two_car.toml``)
    The ego uses ``H = [h, h^3]`` with weights ``(1 - w, w)`` summing to 1, swept from all on ``h``
    to all on ``h^3``; the basis is normalised at the reference gap (:func:`weighted_alpha`), and the
    literal SI-unit weighting is run for comparison.
``loop`` (experiment 4, ``in_the_loop.toml``)
    The ego watches the merger catch up with a slow SUMO-driven car, estimates its style and answers
    it by the adaptive rule, then merges with it; against the same run with the estimator off (the
    ego stays conservative). The ego's start is also varied to show how robust the result is.

Normalised weights. ``h = d^2 - R^2`` is in m^2, so ``h^3`` is ``h^2`` times larger than ``h``
(6.4e5 at a 30 m gap): weights ``(1 - w, w)`` in SI units put every ``w > 1e-6`` on the cubic term.
The experiments therefore weight the basis normalised at the scenario's reference gap
(``adaptive.reference_gap_m`` = 30 m, ``h_ref = 800 m^2``):
``kappa(h) = gamma0 h_ref [(1 - w) (h/h_ref) + w (h/h_ref)^3]``, i.e.
``alpha = [gamma0 (1 - w), gamma0 w / h_ref^2]``. Every such style has the same
``kappa(h_ref) = gamma0 h_ref``, the yardstick of :class:`sumo_pcbf.adaptive.StyleTable`.

Every run records its safety (SUMO collisions, ``h`` of every conflict pair with a controlled ego,
infeasible filter steps); :func:`run_paper` writes ``paper.json`` (every figure), ``report.md`` and the
PNG figures (:mod:`sumo_pcbf.experiments.paper_report`). Runs are independent SUMO processes, two at a
time by default (libsumo allows one simulation per process).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import multiprocessing
import os
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "EXPERIMENTS",
    "PAPER",
    "add_paper_arguments",
    "paper_command",
    "prediction_styles",
    "run_paper",
    "weighted_alpha",
]

EXPERIMENTS = ("prediction", "classic", "weighting", "loop")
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

MERGE_X_M = 300.0  # x of the merge point node (300, 0): a car has passed it once its front is beyond
CAR_LENGTH_M = 5.0  # every car of the paper's route files
H_TOL_M2 = 1e-9  # [m^2] h below -H_TOL counts as a violation (the rounding of d^2 - r^2 is ~1e-12)
SERIES_EVERY = 10  # keep every 10th step (0.1 s) of the time series in paper.json
PREDICTION_SEED = 20240601
PREDICTION_GAMMA = (0.15, 0.3)  # [1/s] range of the random trials' strength at the reference gap
PREDICTION_KINDS = (("gamma*h", 5), ("h^3", 5), ("q=2", 10), ("q=3", 10))
CLASSIC_GAMMAS = (0.12, 0.15, 0.2, 0.25, 0.3, 0.5, 1.0)
CLASSIC_RAW_GAMMAS = (0.12, 1.0)
WEIGHT_GAMMA = 0.15  # [1/s] gamma0 of the weighting sweep (below the merger's 0.2: all on h yields)
WEIGHTS = tuple(round(0.1 * k, 1) for k in range(11))
RAW_WEIGHTS = (0.0, 0.5, 1.0)
LOOP_EGO_START_M = 18.0  # the ego's departPos in in_the_loop.rou.xml
LOOP_SENSITIVITY_STARTS = (14.0, 16.0, 20.0, 22.0, 24.0)
LOOP_ABLATIONS = (  # (label, ego start, estimator overrides): why the paper scenarios' settings
    (
        "package defaults: envelope_tol 1e-9, converge_updates 3",
        LOOP_EGO_START_M,
        ("estimator.envelope_tol=1e-9", "estimator.converge_updates=3"),
    ),
    ("converge_updates 3", 20.0, ("estimator.converge_updates=3",)),
    ("converge_updates 3", 24.0, ("estimator.converge_updates=3",)),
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
# One run (in a worker process)
# ---------------------------------------------------------------------------------------------
class _Recorder:
    """Collects what the experiments need from every step (``on_step`` of the runner).

    ``watch``: ``(i, j, alphas)`` triples: at every step, whether ``i``'s P-CBF row for ``j`` binds
    (the filter's answer satisfies it with equality), for ``i``'s style being any of ``alphas``.
    The row is rebuilt from the step's record exactly as the controller builds it
    (:func:`sumo_pcbf.pcbf.pair_rows`), so this names the partner a vehicle is yielding to.
    """

    def __init__(self, watch: Sequence[tuple[str, str, Sequence[Sequence[float]]]] = ()) -> None:
        self.rows: dict[str, list[tuple]] = {}
        self.watch = [(i, j, [np.asarray(a, dtype=np.float64) for a in alphas]) for i, j, alphas in watch]
        self.binding: dict[str, list[tuple[float, bool]]] = {f"{i}-{j}": [] for i, j, _ in self.watch}
        self.min_h_controlled = math.inf
        self.min_h_mixed = math.inf
        self.violating_steps = 0
        self.a_min = self.a_max = math.nan
        self.dt = math.nan

    def __call__(self, rec) -> None:
        if np.any(rec.controlled):  # the filter's bounds (every car of the paper has the same)
            self.a_min = float(np.min(rec.a_min[rec.controlled]))
            self.a_max = float(np.max(rec.a_max[rec.controlled]))
        intervened = np.zeros(len(rec.ids), dtype=bool)
        if rec.filter_result is not None:
            intervened[np.flatnonzero(rec.controlled)] = rec.filter_result.intervened
        centre = rec.front - 0.5 * CAR_LENGTH_M * rec.heading
        for k, vid in enumerate(rec.ids):
            self.rows.setdefault(vid, []).append(
                (
                    rec.time_s,
                    rec.front[k, 0],
                    centre[k, 0],
                    centre[k, 1],
                    rec.speed[k],
                    rec.a_nominal[k],
                    rec.a_command[k],
                    int(rec.status[k]),
                    bool(intervened[k]),
                )
            )
        h = rec.pair_h
        if h.size:
            both = rec.pair_both_controlled
            if np.any(both):
                self.min_h_controlled = min(self.min_h_controlled, float(h[both].min()))
            if np.any(~both):
                self.min_h_mixed = min(self.min_h_mixed, float(h[~both].min()))
            self.violating_steps += int(np.any(h < -H_TOL_M2))
        if self.watch:
            self._binding(rec, centre)

    def _binding(self, rec, centre: np.ndarray) -> None:
        from .. import cosim
        from ..pcbf import kappa

        # The controller's rows use a slightly larger radius than the safety figures (the paper's
        # scenarios run SUMO's default Euler update).
        a_min = self.a_min if math.isfinite(self.a_min) else -4.5
        margin = cosim.row_margin(a_min, self.dt, ballistic=False)
        index = {vid: k for k, vid in enumerate(rec.ids)}
        for i, j, alphas in self.watch:
            key, bound = f"{i}-{j}", False
            ki, kj = index.get(i), index.get(j)
            if ki is not None and kj is not None and rec.controlled[ki] and np.isfinite(rec.a_command[ki]):
                sel = np.flatnonzero((rec.pair_ego == ki) & (rec.pair_other == kj))
                if sel.size:
                    p = sel[0]
                    dx = centre[ki] - centre[kj]
                    e = rec.heading[ki]
                    dv = rec.speed[ki] * e - rec.speed[kj] * rec.heading[kj]
                    dt = self.dt
                    c = -2.0 * dt * float(dx @ e)
                    hdot_free = 2.0 * float(dx @ dv)
                    a = float(rec.a_command[ki])
                    h_row = float(dx @ dx) - (float(rec.pair_r[p]) + margin) ** 2
                    for alpha in alphas:
                        d = hdot_free + float(kappa(alpha, h_row))
                        scale = abs(d) + abs(c * a) + 1e-12
                        if abs(c * a - d) <= 1e-9 * scale:
                            bound = True
                            break
            self.binding[key].append((rec.time_s, bound))

    def arrays(self) -> dict[str, dict[str, np.ndarray]]:
        names = ("t", "front_x", "cx", "cy", "v", "a_nom", "a_cmd", "status", "intervened")
        out = {}
        for vid, rows in self.rows.items():
            cols = list(zip(*rows, strict=True))
            out[vid] = {n: np.asarray(c) for n, c in zip(names, cols, strict=True)}
        return out


def _segments(t: np.ndarray, mask: np.ndarray, gap_s: float = 0.1) -> list[list[float]]:
    """Stretches of ``mask`` as ``[start, end]`` times (end inclusive), joining gaps up to ``gap_s``
    (a filter at its boundary switches between binding and slack from one step to the next)."""
    if not np.any(mask):
        return []
    idx = np.flatnonzero(mask)
    breaks = np.flatnonzero(np.diff(t[idx]) > gap_s + 1e-9)
    starts = np.r_[idx[0], idx[breaks + 1]]
    ends = np.r_[idx[breaks], idx[-1]]
    return [[round(float(t[s]), 6), round(float(t[e]), 6)] for s, e in zip(starts, ends, strict=True)]


def _finite(x: float) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def _write_route_variant(route_file: Path, depart_pos: dict[str, float], folder: Path) -> Path:
    """A copy of ``route_file`` with some vehicles' ``departPos`` changed (sensitivity runs)."""
    tree = ET.parse(route_file)
    for veh in tree.getroot().iter("vehicle"):
        if veh.get("id") in depart_pos:
            veh.set("departPos", repr(float(depart_pos[veh.get("id")])))
    out = folder / route_file.name
    tree.write(out, encoding="UTF-8", xml_declaration=True)
    return out


def _run_case(spec: dict[str, Any]) -> dict[str, Any]:
    """Run one case and reduce it to what the experiments report (picklable, JSON-ready)."""
    from ..runner import run
    from ..scenario import load_scenario

    wall0 = time.perf_counter()
    overrides = list(spec["overrides"])
    with tempfile.TemporaryDirectory(prefix="sumo-pcbf-paper-") as tmp:
        if spec.get("depart_pos"):
            base = load_scenario(spec["scenario"])
            variant = _write_route_variant(base.demand.route_file, spec["depart_pos"], Path(tmp))
            overrides.append(f"demand.route_file={json.dumps(str(variant))}")
        scenario = load_scenario(spec["scenario"], overrides)
        rec = _Recorder(spec.get("watch", ()))
        rec.dt = float(scenario.simulation.step_length_s)
        result = run(scenario, on_step=rec, progress=False)
    summary = result.summary
    dt = rec.dt
    data = rec.arrays()
    binding = {}
    usable_times: dict[str, np.ndarray] = {}
    for key, rows in rec.binding.items():
        i = key.split("-", 1)[0]
        t = np.asarray([r[0] for r in rows])
        mask = np.asarray([r[1] for r in rows], dtype=bool)
        d = data.get(i)
        usable = np.zeros_like(mask)
        if d is not None and mask.size:
            # A usable sample: the row binds with the acceleration strictly inside the bounds.
            a = np.interp(t, d["t"], d["a_cmd"])
            usable = mask & (a > rec.a_min + 1e-6) & (a < rec.a_max - 1e-6)
        usable_times[key] = t[usable]
        binding[key] = {
            "steps": int(np.count_nonzero(mask)),
            "segments": _segments(t, mask) if mask.size else [],
            "first_s": float(t[np.flatnonzero(mask)[0]]) if np.any(mask) else None,
            "first_usable_s": float(t[np.flatnonzero(usable)[0]]) if np.any(usable) else None,
        }
    vehicles = {}
    for vid, d in data.items():
        passed = np.flatnonzero(d["front_x"] >= MERGE_X_M)
        firsts = [
            b["first_usable_s"]
            for k, b in binding.items()
            if k.split("-", 1)[0] == vid and b["first_usable_s"] is not None
        ]
        vehicles[vid] = {
            "controlled": bool(np.any(d["status"] >= 0)),
            "pass_time_s": float(d["t"][passed[0]]) if passed.size else None,
            "relaxed_steps": int(np.count_nonzero(d["status"] == 1)),
            "fallback_steps": int(np.count_nonzero(d["status"] == 2)),
            "intervened_steps": int(np.count_nonzero(d["intervened"])),
            "intervened": _segments(d["t"], d["intervened"]),
            "first_binding_s": min(firsts) if firsts else None,
            "min_speed_mps": float(d["v"].min()),
        }
    series = {}
    keep = slice(None, None, SERIES_EVERY)
    for vid, d in data.items():
        series[vid] = {
            "t": np.round(d["t"][keep], 4).tolist(),
            "v": np.round(d["v"][keep], 4).tolist(),
            "intervened": d["intervened"][keep].astype(int).tolist(),
        }
    pairs = {}
    for a_id, b_id in spec.get("distance_pairs", ()):
        if a_id not in data or b_id not in data:
            continue
        A, B = data[a_id], data[b_id]
        common, ia, ib = np.intersect1d(np.round(A["t"], 6), np.round(B["t"], 6), return_indices=True)
        dist = np.hypot(A["cx"][ia] - B["cx"][ib], A["cy"][ia] - B["cy"][ib])
        pairs[f"{a_id}-{b_id}"] = {
            "min_distance_m": float(dist.min()) if dist.size else None,
            "t": np.round(common[keep], 4).tolist(),
            "distance_m": np.round(dist[keep], 4).tolist(),
        }
    out: dict[str, Any] = {
        "name": spec["name"],
        "experiment": spec["experiment"],
        "scenario": Path(spec["scenario"]).name,
        "overrides": spec["overrides"],
        "depart_pos": spec.get("depart_pos") or {},
        "meta": spec.get("meta", {}),
        "step_length_s": dt,
        "duration_s": float(summary["duration_s"]),
        "safety": {
            "collisions": int(summary["collisions"]),
            "safe_set_violations": int(summary["safe_set_violations"]),
            "safe_set_violations_mixed": int(summary["safe_set_violations_mixed"]),
            "min_h_controlled_m2": _finite(rec.min_h_controlled),
            "min_h_mixed_m2": _finite(rec.min_h_mixed),
            "violating_steps": rec.violating_steps,
            "min_pair_distance_m": _finite(summary["min_pair_distance_m"]),
            "r_safe_m": float(summary["r_safe_m"]),
            "infeasible_steps": int(summary["infeasible_steps"]),
            "relaxed_steps": int(summary["relaxed_steps"]),
            "fallback_steps": int(summary["fallback_steps"]),
            # Controlled cars whose rows could not all be met at the first step: a bad start state.
            "infeasible_at_start": int(sum(int(d["status"][0] > 0) for d in data.values())),
        },
        "vehicles": vehicles,
        "binding": binding,
        "series": series,
        "pairs": pairs,
        "wall_time_s": time.perf_counter() - wall0,
    }
    if spec.get("estimates"):
        est = result.estimates
        out["estimates"] = {}
        for observer, target in spec["estimates"]:
            rows = []
            if len(est):
                sel = est[(est["observer"] == observer) & (est["target"] == target)]
                q_cols = sorted(c for c in sel.columns if c.startswith("alpha_"))
                t_cols = sorted(c for c in sel.columns if c.startswith("true_alpha_"))
                for _, r in sel.iterrows():
                    rows.append(
                        {
                            "time_s": round(float(r["time_s"]), 6),
                            "samples_used": int(r["samples_used"]),
                            "converged": bool(r["converged"]),
                            "alpha": [float(r[c]) for c in q_cols],
                            "true_alpha": [float(r[c]) for c in t_cols],
                        }
                    )
            out["estimates"][f"{observer}->{target}"] = rows
        # Usable samples of the first pair's target (its row binds, acceleration inside the bounds)
        # up to and including the sample that made the estimate converge: the paper's "time steps".
        observer, target = spec["estimates"][0]
        first_rows = out["estimates"][f"{observer}->{target}"]
        conv = [r["time_s"] for r in first_rows if r["converged"]]
        mine = [v for k, v in usable_times.items() if k.split("-", 1)[0] == target]
        if mine:
            times = np.unique(np.round(np.concatenate(mine), 6))
            for r in first_rows:
                r["binding_step"] = int(np.count_nonzero(times <= r["time_s"] + 1e-9))
            if conv:
                out["usable_steps_to_convergence"] = int(np.count_nonzero(times <= conv[0] + 1e-9))
    return out


def _execute(specs: list[dict[str, Any]], workers: int, progress: bool, label: str) -> list[dict[str, Any]]:
    """Run the cases (in order of ``specs``), ``workers`` SUMO processes at a time."""
    results: list[dict[str, Any] | None] = [None] * len(specs)

    def report(k: int, res: dict[str, Any]) -> None:
        results[k] = res
        if progress:
            done = sum(r is not None for r in results)
            print(
                f"  {label} {done}/{len(specs)}: {res['name']} ({res['wall_time_s']:.1f} s)",
                file=sys.stderr,
                flush=True,
            )

    if workers <= 1 or len(specs) <= 1:
        for k, spec in enumerate(specs):
            report(k, _run_case(spec))
    else:
        # spawn, not fork: every worker starts clean (libsumo keeps process-wide state). Like any
        # spawn-based code this needs the caller's script to guard its entry point; a pool that
        # cannot start (or dies) falls back to running the remaining cases here, one by one.
        ctx = multiprocessing.get_context("spawn")
        try:
            with ProcessPoolExecutor(max_workers=min(workers, len(specs)), mp_context=ctx) as pool:
                futures = {pool.submit(_run_case, spec): k for k, spec in enumerate(specs)}
                for fut in as_completed(futures):
                    report(futures[fut], fut.result())
        except BrokenProcessPool:
            print("sumo-pcbf paper: worker processes failed; running the cases here", file=sys.stderr)
            for k, spec in enumerate(specs):
                if results[k] is None:
                    report(k, _run_case(spec))
    return [r for r in results if r is not None]


# ---------------------------------------------------------------------------------------------
# Scenarios
# ---------------------------------------------------------------------------------------------
def scenario_path(name: str) -> Path:
    """A scenario of ``scenarios/paper/`` (installed or in a checkout)."""
    from .._data import shipped_dir

    return shipped_dir("scenarios") / "paper" / name


def _styles(scenario_file: Path) -> dict[str, list[float]]:
    from ..scenario import load_scenario

    return {st.name: [float(a) for a in st.alpha] for st in load_scenario(scenario_file).control.styles}


def _yardstick(scenario_file: Path) -> dict[str, float]:
    from ..scenario import load_scenario

    sc = load_scenario(scenario_file)
    r, d_ref = sc.control.r_safe_m, sc.adaptive.reference_gap_m
    return {"r_safe_m": r, "reference_gap_m": d_ref, "h_ref_m2": d_ref**2 - r**2}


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
    conv = [e for e in est if e["converged"]]
    final = np.asarray(est[-1]["alpha"], dtype=np.float64) if est else np.full(truth.size, np.nan)
    q = min(final.size, truth.size)
    err = final[:q] - truth[:q]
    scale = h_ref ** (2.0 * np.arange(q))
    theta_true = truth[:q] * scale
    rmse = float(np.sqrt(np.mean(err**2))) if est else None
    rel = float(np.linalg.norm(err * scale) / np.linalg.norm(theta_true)) if est else None
    steps = None
    if conv and first_bind is not None:
        steps = round((conv[0]["time_s"] - first_bind) / dt) + 1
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

    est_cfg = load_scenario(scenario_path("prediction.toml")).estimator
    return {
        "scenario": "prediction.toml",
        "yardstick": y,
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
def _loop_spec(start: float, pred: bool, extra: Sequence[str] = (), label: str = "") -> dict[str, Any]:
    path = scenario_path("in_the_loop.toml")
    alphas = list(_styles(path).values())
    name = f"ego start {start:g} m, {'with' if pred else 'without'} prediction"
    return {
        "name": name + (f" ({label})" if label else ""),
        "experiment": "loop",
        "scenario": str(path),
        "overrides": ([] if pred else ["estimator.enabled=false"]) + list(extra),
        "depart_pos": {} if start == LOOP_EGO_START_M else {"ego": start},
        "meta": {"ego_start_m": start, "prediction": pred, "ablation": label},
        "estimates": [("ego", "merger"), ("merger", "ego")],
        "distance_pairs": [("ego", "merger"), ("merger", "slow")],
        "watch": [("ego", "merger", alphas), ("merger", "ego", alphas), ("merger", "slow", alphas)],
    }


def loop_specs(
    starts: Sequence[float] = (LOOP_EGO_START_M,), ablations: Sequence[tuple] = ()
) -> list[dict[str, Any]]:
    """Without and with prediction for every ego start, then the ablation runs (with prediction)."""
    specs = [_loop_spec(start, pred) for start in starts for pred in (False, True)]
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
        "merger_pass_s": tm,
        "task_time_s": task,
        "negotiation": _negotiation(res),
        "ego_estimate_converged_s": conv[0]["time_s"] if conv else None,
        "ego_estimate_of_merger": conv[0]["alpha"] if conv else (est[-1]["alpha"] if est else None),
        "merger_true_alpha": conv[0]["true_alpha"] if conv else None,
        "estimate_updates": len(est),
        # The merger's own estimate of the ego (it adapts too): a converged one changes its style.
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


def experiment_loop(
    sensitivity: Sequence[float] = LOOP_SENSITIVITY_STARTS,
    ablations: Sequence[tuple] = LOOP_ABLATIONS,
    workers: int = 1,
    progress: bool = False,
) -> dict[str, Any]:
    """Experiment 4: pass times, task time, merge orders and reductions with and without prediction,
    at the scenario's ego start and (``sensitivity``) other starts; ``ablations``: the same with other
    estimator settings (with prediction, compared with the run without prediction at that start)."""
    wall0 = time.perf_counter()
    starts = [LOOP_EGO_START_M, *[s for s in sensitivity if s != LOOP_EGO_START_M]]
    ab_starts = [a[1] for a in ablations if a[1] not in starts]
    starts += sorted(set(ab_starts))
    results = _execute(loop_specs(starts, ablations), workers, progress, "loop")
    runs = [_loop_run(r) for r in results]
    plain = [r for r in runs if not r["ablation"]]

    def at(start: float, pred: bool) -> dict[str, Any]:
        return next(r for r in plain if r["ego_start_m"] == start and r["prediction"] == pred)

    comparisons = []
    for start in starts:
        c = _compare(at(start, False), at(start, True))
        comparisons.append(c)
    ablation_rows = []
    for r in (r for r in runs if r["ablation"]):
        c = _compare(at(r["ego_start_m"], False), r)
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
    for c, start in zip(comparisons, starts, strict=True):
        w = at(start, True)
        c["merger_estimate_converged_s"] = w["merger_estimate_converged_s"]
        c["merger_estimate_of_ego"] = w["merger_estimate_of_ego"]
        c["ego_true_alpha_then"] = w["ego_true_alpha_then"]
    return {
        "scenario": "in_the_loop.toml",
        "ego_start_m": LOOP_EGO_START_M,
        "styles": _styles(scenario_path("in_the_loop.toml")),
        "without": at(LOOP_EGO_START_M, False),
        "with": at(LOOP_EGO_START_M, True),
        "result": comparisons[0],
        "sensitivity": sorted(
            comparisons[: 1 + len([s for s in sensitivity if s != LOOP_EGO_START_M])],
            key=lambda c: c["ego_start_m"],
        ),
        "ablations": ablation_rows,
        "safety": _safety_total(results),
        "wall_time_s": time.perf_counter() - wall0,
    }


# ---------------------------------------------------------------------------------------------
# Safety over runs, claims, the suite
# ---------------------------------------------------------------------------------------------
def _safety_total(results: list[dict[str, Any]]) -> dict[str, Any]:
    s = [r["safety"] for r in results]

    def lo(key: str) -> float | None:
        vals = [x[key] for x in s if x[key] is not None]
        return min(vals) if vals else None

    return {
        "runs": len(s),
        "collisions": sum(x["collisions"] for x in s),
        "safe_set_violations": sum(x["safe_set_violations"] for x in s),
        "safe_set_violations_mixed": sum(x["safe_set_violations_mixed"] for x in s),
        "violating_steps": sum(x["violating_steps"] for x in s),
        "min_h_controlled_m2": lo("min_h_controlled_m2"),
        "min_h_mixed_m2": lo("min_h_mixed_m2"),
        "min_pair_distance_m": lo("min_pair_distance_m"),
        "infeasible_steps": sum(x["infeasible_steps"] for x in s),
        "relaxed_steps": sum(x["relaxed_steps"] for x in s),
        "fallback_steps": sum(x["fallback_steps"] for x in s),
        "runs_with_infeasible_steps": sum(x["infeasible_steps"] > 0 for x in s),
        "infeasible_at_start": sum(x["infeasible_at_start"] for x in s),
    }


def _claim(claim: str, paper: str, ours: str, holds: bool | None, note: str = "") -> dict[str, Any]:
    return {"claim": claim, "paper": paper, "ours": ours, "holds": holds, "note": note}


def _fmt(x: float | None, spec: str = ".2f", unit: str = "") -> str:
    return "n/a" if x is None else f"{x:{spec}}{unit}"


def evaluate_claims(results: dict[str, Any]) -> list[dict[str, Any]]:
    """The paper's claims against our figures (what ``report.md`` tabulates)."""
    claims = []
    p = results.get("prediction")
    if p:
        claims.append(
            _claim(
                "Style prediction: every trial converges",
                f"{PAPER['trials']}/{PAPER['trials']}",
                f"{p['n_converged']}/{p['n_trials']}",
                p["n_converged"] == p["n_trials"],
            )
        )
        rm, bs, cs = p["rmse"], p["binding_steps"], p["control_steps"]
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
        claims.append(
            _claim(
                "Converges in 10 time steps (0.1 s)",
                f"{PAPER['converge_steps']} steps",
                f"median {_fmt(bs['median'], '.0f')}, worst {_fmt(bs['max'], '.0f')} (trial "
                f"{bs['max_trial']}) steps with the target's row binding; counting every step from the "
                f"first binding one: median {_fmt(cs['median'], '.0f')}, worst {_fmt(cs['max'], '.0f')} "
                f"(trial {cs['max_trial']})",
                bs["median"] is not None and bs["median"] <= PAPER["converge_steps"],
                f"q + 1 = {p['estimator']['q'] + 1} binding samples establish the fit, "
                f"{p['estimator']['converge_updates']} unchanged updates converge it; steps at which the "
                "target brakes at a_min (its row cannot bind) carry no information and delay the "
                "h^3-heavy styles",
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
    c = results.get("classic")
    if c:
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
                "at gamma equal to the merger's (0.2) from a symmetric start both yield: deadlock"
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
                f"{len(eff) - len(changed)}/{len(eff)} gammas keep it; in SI units gamma*h^3 never yields",
                not changed,
                "h^3 is far stronger than h beyond the reference gap and weaker inside it, so near the "
                "flip point the order alone changes who merges first",
            )
        )
    w = results.get("weighting")
    if w:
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
    lp = results.get("loop")
    if lp:
        r = lp["result"]
        claims.append(
            _claim(
                "Without prediction the ego merges behind; with prediction in front",
                "behind -> front",
                f"{r['order_without']} -> {r['order_with']}",
                r["order_without"] == "behind" and r["order_with"] == "front",
            )
        )
        for key, label in (
            ("ego_reduction_pct", "Ego: less time to pass the merge point"),
            ("merger_reduction_pct", "Merger: less time to pass the merge point"),
            ("task_reduction_pct", "Task completion (last of the two passes) sooner"),
        ):
            claims.append(
                _claim(
                    label,
                    f"{PAPER[key]:.1f} %",
                    f"{_fmt(r[key], '.1f', ' %')}",
                    r[key] is not None and r[key] > 0,
                    "the size depends on how long the two conservative cars hesitate without "
                    "prediction (see the sensitivity table)",
                )
            )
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


def _workers(workers: int | None) -> int:
    if workers is not None:
        return max(1, int(workers))
    return max(1, min(2, os.cpu_count() or 1))


def run_paper(
    out_dir: Path,
    only: str | None = None,
    progress: bool = False,
    *,
    workers: int | None = None,
    quick: bool = False,
    figures: bool = True,
) -> dict[str, Any]:
    """Run the paper's experiments and write ``paper.json``, ``report.md`` and the figures.

    ``only``: one of :data:`EXPERIMENTS` (default: all). ``workers``: SUMO processes at a time
    (default: up to 2). ``quick``: the fast subset the tests use (3 prediction trials, the ends of
    each sweep, the main in-the-loop pair). ``figures``: write the PNGs (needs matplotlib). Returns
    what ``paper.json`` holds.
    """
    if only is not None and only not in EXPERIMENTS:
        raise ValueError(f"only must be one of {', '.join(EXPERIMENTS)}, got {only!r}")
    if figures:
        try:  # fail before the runs, not after them
            import matplotlib  # noqa: F401
        except ImportError:
            from ..errors import SumoPcbfError

            raise SumoPcbfError(
                'the figures need matplotlib: pip install "sumo-pcbf[plot]" (or pass --no-figures)'
            ) from None
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n = _workers(workers)
    wall0 = time.perf_counter()
    chosen = [only] if only else list(EXPERIMENTS)
    results: dict[str, Any] = {}
    runners: dict[str, Callable[[], dict[str, Any]]] = {
        "prediction": lambda: experiment_prediction(
            QUICK_TRIALS if quick else None, workers=n, progress=progress
        ),
        "classic": lambda: experiment_classic(
            (0.15, 0.5) if quick else CLASSIC_GAMMAS, () if quick else CLASSIC_RAW_GAMMAS, n, progress
        ),
        "weighting": lambda: experiment_weighting(
            (0.0, 0.3, 1.0) if quick else WEIGHTS, () if quick else RAW_WEIGHTS, n, progress
        ),
        "loop": lambda: (
            experiment_loop((), (), n, progress) if quick else experiment_loop(workers=n, progress=progress)
        ),
    }
    for name in chosen:
        if progress:
            print(f"sumo-pcbf paper: {name}", file=sys.stderr, flush=True)
        results[name] = runners[name]()
    from .. import __version__
    from ..sumo.session import SUMO_VERSION

    doc = {
        "paper": PAPER,
        "package_version": __version__,
        "sumo_version": SUMO_VERSION,
        "quick": quick,
        "workers": n,
        "experiments": chosen,
        **results,
        "claims": evaluate_claims(results),
        "wall_time_s": time.perf_counter() - wall0,
    }
    (out / "paper.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    from .paper_report import write_figures, write_report

    doc["figures"] = write_figures(doc, out) if figures else []
    write_report(doc, out)
    (out / "paper.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    return doc


# ---------------------------------------------------------------------------------------------
# Command line (wired into ``sumo-pcbf paper`` by sumo_pcbf.cli)
# ---------------------------------------------------------------------------------------------
def add_paper_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments of ``sumo-pcbf paper``."""
    parser.add_argument(
        "--out", metavar="DIR", default="runs/paper", help="output folder (default: runs/paper)"
    )
    parser.add_argument("--only", choices=EXPERIMENTS, default=None, help="run one experiment only")
    parser.add_argument("--workers", type=int, default=None, help="SUMO processes at a time (default: 2)")
    parser.add_argument("--no-figures", action="store_true", help="skip the PNG figures (no matplotlib)")


def paper_command(args: argparse.Namespace) -> int:
    """``sumo-pcbf paper``: run, write DIR/paper.json, report.md and figures, print the claims."""
    out = Path(args.out)
    doc = run_paper(
        out,
        only=args.only,
        progress=sys.stderr.isatty(),
        workers=getattr(args, "workers", None),
        figures=not getattr(args, "no_figures", False),
    )
    for c in doc["claims"]:
        mark = {True: "holds", False: "DIFFERS", None: "-"}[c["holds"]]
        print(f"  [{mark}] {c['claim']}: paper {c['paper']}; ours {c['ours']}")
    print(f"  {doc['wall_time_s']:.0f} s; report in {out / 'report.md'}")
    return 0


if __name__ == "__main__":  # python -m sumo_pcbf.experiments.paper [--out DIR] [--only NAME]
    _parser = argparse.ArgumentParser(prog="python -m sumo_pcbf.experiments.paper")
    add_paper_arguments(_parser)
    sys.exit(paper_command(_parser.parse_args()))
