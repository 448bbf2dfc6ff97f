"""Running the paper's cases: one SUMO co-simulation per case in a worker process, reduced to what
the experiments report (:func:`_run_case`), several at a time (:func:`_execute`)."""

from __future__ import annotations

import json
import math
import multiprocessing
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import Any

import numpy as np

MERGE_X_M = 300.0  # x of the merge point node (300, 0): a car has passed it once its front is beyond
CAR_LENGTH_M = 5.0  # every car of the paper's route files
H_TOL_M2 = 1e-9  # [m^2] h below -H_TOL counts as a violation (the rounding of d^2 - r^2 is ~1e-12)
SERIES_EVERY = 10  # keep every 10th step (0.1 s) of the time series in paper.json
STOP_TAIL_S = 1.0  # [s] two-car runs end this long after both cars passed the merge point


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
        self.watch_floats = [(i, j, [a.tolist() for a in alphas]) for i, j, alphas in self.watch]
        self.binding: dict[str, list[tuple[float, bool]]] = {f"{i}-{j}": [] for i, j, _ in self.watch}
        self.min_h_controlled = math.inf
        self.min_h_mixed = math.inf
        self.violating_steps = 0
        self.a_min = self.a_max = math.nan
        self.dt = math.nan
        self.stop_after: tuple[str, ...] = ()  # stop once these have passed the merge point...
        self.stop_tail_s = STOP_TAIL_S  # ... and this long after
        self._passed: dict[str, float] = {}

    def done(self, rec) -> bool:
        """Whether every vehicle of ``stop_after`` passed the merge point ``stop_tail_s`` ago."""
        if not self.stop_after:
            return False
        for vid in self.stop_after:
            if vid not in self._passed:
                if vid in rec.ids:
                    k = rec.ids.index(vid)
                    if rec.front[k, 0] >= MERGE_X_M:
                        self._passed[vid] = rec.time_s
                if vid not in self._passed:
                    return False
        return rec.time_s >= max(self._passed.values()) + self.stop_tail_s

    def __call__(self, rec) -> None:
        if np.any(rec.controlled):  # the filter's bounds (every car of the paper has the same)
            self.a_min = float(np.min(rec.a_min[rec.controlled]))
            self.a_max = float(np.max(rec.a_max[rec.controlled]))
        intervened = np.zeros(len(rec.ids), dtype=bool)
        if rec.filter_result is not None:
            intervened[np.flatnonzero(rec.controlled)] = rec.filter_result.intervened
        centre = rec.front - 0.5 * CAR_LENGTH_M * rec.heading
        # One block of columns per step (vehicles in the step's order); split per vehicle at the end.
        self.rows.setdefault("_steps", []).append(
            (
                list(rec.ids),
                np.column_stack(
                    [
                        np.full(len(rec.ids), rec.time_s),
                        rec.front[:, 0],
                        centre[:, 0],
                        centre[:, 1],
                        rec.speed,
                        rec.a_nominal,
                        rec.a_command,
                        rec.status.astype(np.float64),
                        intervened.astype(np.float64),
                    ]
                ),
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
        """Whether each watched pair's row binds this step, for any of its styles (plain floats:
        a few pairs per step, where numpy's per-call cost would dominate the paper's runs)."""
        from .. import cosim

        # The controller's rows use a slightly larger radius than the safety figures (the paper's
        # scenarios run SUMO's default Euler update).
        a_min = self.a_min if math.isfinite(self.a_min) else -4.5
        margin = cosim.row_margin(a_min, self.dt, ballistic=False)
        index = {vid: k for k, vid in enumerate(rec.ids)}
        pair_of: dict[tuple[int, int], int] = {}
        for p, key in enumerate(zip(rec.pair_ego.tolist(), rec.pair_other.tolist(), strict=True)):
            pair_of.setdefault(key, p)  # the first row of the pair, as the filter's
        centres, headings = centre.tolist(), rec.heading.tolist()
        speeds, commands = rec.speed.tolist(), rec.a_command.tolist()
        for i, j, alphas in self.watch_floats:
            key, bound = f"{i}-{j}", False
            ki, kj = index.get(i), index.get(j)
            p = pair_of.get((ki, kj))
            if p is not None and rec.controlled[ki] and math.isfinite(commands[ki]):
                (xi, yi), (xj, yj) = centres[ki], centres[kj]
                (ex, ey), (fx, fy) = headings[ki], headings[kj]
                dx, dy = xi - xj, yi - yj
                dvx = speeds[ki] * ex - speeds[kj] * fx
                dvy = speeds[ki] * ey - speeds[kj] * fy
                c = -2.0 * self.dt * (dx * ex + dy * ey)
                hdot_free = 2.0 * (dx * dvx + dy * dvy)
                a = commands[ki]
                h_row = dx * dx + dy * dy - (float(rec.pair_r[p]) + margin) ** 2
                h2 = h_row * h_row
                for alpha in alphas:
                    acc = 0.0
                    for w in reversed(alpha):  # Horner's rule in h^2, as pcbf.kappa
                        acc = acc * h2 + w
                    d = hdot_free + acc * h_row
                    scale = abs(d) + abs(c * a) + 1e-12
                    if abs(c * a - d) <= 1e-9 * scale:
                        bound = True
                        break
            self.binding[key].append((rec.time_s, bound))

    def arrays(self) -> dict[str, dict[str, np.ndarray]]:
        names = ("t", "front_x", "cx", "cy", "v", "a_nom", "a_cmd", "status", "intervened")
        steps = self.rows.get("_steps", [])
        if not steps:
            return {}
        ids = np.asarray([vid for block_ids, _ in steps for vid in block_ids], dtype=object)
        table = np.concatenate([block for _, block in steps])
        out = {}
        for vid in dict.fromkeys(ids.tolist()):  # first-seen order
            rows = table[ids == vid]
            cols = dict(zip(names, rows.T, strict=True))
            cols["status"] = cols["status"].astype(np.int64)
            cols["intervened"] = cols["intervened"].astype(bool)
            out[vid] = cols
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


def _write_route_variant(
    route_file: Path, depart_pos: dict[str, float], folder: Path, depart_speed: dict[str, float] | None = None
) -> Path:
    """A copy of ``route_file`` with some vehicles' ``departPos`` (and ``departSpeed``) changed."""
    tree = ET.parse(route_file)
    for veh in tree.getroot().iter("vehicle"):
        if veh.get("id") in depart_pos:
            veh.set("departPos", repr(float(depart_pos[veh.get("id")])))
        if depart_speed and veh.get("id") in depart_speed:
            veh.set("departSpeed", repr(float(depart_speed[veh.get("id")])))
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
        if spec.get("depart_pos") or spec.get("depart_speed"):
            base = load_scenario(spec["scenario"])
            variant = _write_route_variant(
                base.demand.route_file, spec.get("depart_pos") or {}, Path(tmp), spec.get("depart_speed")
            )
            overrides.append(f"demand.route_file={json.dumps(str(variant))}")
        scenario = load_scenario(spec["scenario"], overrides)
        rec = _Recorder(spec.get("watch", ()))
        rec.dt = float(scenario.simulation.step_length_s)
        rec.stop_after = tuple(spec.get("stop_after", ()))
        result = run(scenario, on_step=rec, progress=False, stop_when=rec.done)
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
            # The start of its interaction: the first step its filter changed its command.
            "first_intervened_s": float(d["t"][np.flatnonzero(d["intervened"])[0]])
            if np.any(d["intervened"])
            else None,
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
        "pairwise_row_steps": int(summary.get("pairwise_row_steps", 0)),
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


_SHARED_POOL: ProcessPoolExecutor | None = None


@contextmanager
def shared_workers(workers: int) -> Iterator[None]:
    """Inside, :func:`_execute` sends every experiment's cases to one pool of ``workers`` SUMO
    processes, spawned once: a pool per experiment paid the workers' start (imports, libsumo) five
    times and left a worker idle at the end of each experiment."""
    global _SHARED_POOL
    if workers <= 1:
        yield
        return
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        _SHARED_POOL = pool
        try:
            yield
        finally:
            _SHARED_POOL = None


def _execute(specs: list[dict[str, Any]], workers: int, progress: bool, label: str) -> list[dict[str, Any]]:
    """Run the cases (in order of ``specs``), ``workers`` SUMO processes at a time (those of
    :func:`shared_workers` when inside it)."""
    global _SHARED_POOL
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
        shared = _SHARED_POOL
        try:
            with (
                nullcontext(shared)
                if shared is not None
                else ProcessPoolExecutor(max_workers=min(workers, len(specs)), mp_context=ctx) as pool
            ):
                futures = {pool.submit(_run_case, spec): k for k, spec in enumerate(specs)}
                for fut in as_completed(futures):
                    report(futures[fut], fut.result())
        except BrokenProcessPool:
            if shared is not None:
                _SHARED_POOL = None  # later experiments start their own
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


def _adapting(scenario_file: Path) -> list[str]:
    """``adaptive.vehicles`` of a scenario: the ids that adapt (``[]``: every controlled vehicle)."""
    from ..scenario import load_scenario

    return list(load_scenario(scenario_file).adaptive.vehicles)


def _yardstick(scenario_file: Path) -> dict[str, float]:
    from ..scenario import load_scenario

    sc = load_scenario(scenario_file)
    r, d_ref = sc.control.r_safe_m, sc.adaptive.reference_gap_m
    return {"r_safe_m": r, "reference_gap_m": d_ref, "h_ref_m2": d_ref**2 - r**2}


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
