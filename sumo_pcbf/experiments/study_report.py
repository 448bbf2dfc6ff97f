"""The report of a sweep: ``sumo-pcbf report DIR`` writes ``DIR/report.md``, ``points.csv`` and PNG plots.

:func:`write_report` reads the sweep's results (rebuilt from ``DIR/sweep.json`` and ``DIR/runs/`` when
they are there, else ``DIR/results.parquet``), aggregates the runs of every point over its seeds
(:func:`summarize_points`) and writes

- ``report.md``: what was run; per demand level (or other facet), tables of throughput and mean time
  loss against penetration for every controller (mean ± standard deviation over the seeds), with the
  change against the ``sumo`` baseline; safety per point (collisions, minimum distance between
  controlled vehicles, infeasible steps); the best and worst points; failed runs; every point;
- ``points.csv``: one row per point with every aggregate;
- ``throughput.png``, ``delay.png``, ``safety.png``: the same against penetration, one panel per facet.

The layout follows the sweep: the x axis is ``control.penetration`` when it varies (else the first
varying numeric key), one line per ``control.controller`` when it varies, and one panel per
combination of the other varying keys (labelled by the total demand when they are all
``demand.*`` keys). matplotlib is imported only here, and only to draw.
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import ScenarioError
from .capacity_report import is_capacity_sweep, write_capacity_report
from .plotting import pyplot as _pyplot
from .sweep import PLAN_FILE, RESULTS_FILE, RUNS_DIR, collect_results

__all__ = [
    "Layout",
    "add_report_arguments",
    "load_results",
    "report_command",
    "summarize_points",
    "write_report",
]

BASELINE = "sumo"
CONTROLLER_KEY = "control.controller"
PENETRATION_KEY = "control.penetration"
CONTROLLER_COLORS = {
    "sumo": "#6e6e6e",
    "sumo-acc": "#8c510a",
    "sumo-cacc": "#c51b7d",
    "cbf": "#e08214",
    "pcbf": "#2166ac",
    "pcbf-adaptive": "#1b9e3e",
}
N_BEST = 3
MAX_PANELS = 12  # a capacity sweep with more facet panels than this leaves its plots to capacity.md
CAPTIONS = {
    "throughput.png": "Throughput against penetration (mean, error bar ± 1 sd, band min–max over the "
    "seeds; dashed: demand)",
    "delay.png": "Mean time loss and mean travel time against penetration (mean ± 1 sd over the seeds)",
    "safety.png": "Safety: collisions (total over the seeds), smallest distance between controlled "
    "vehicles (dashed: R_safe), infeasible steps (share of the controlled vehicle-steps)",
}
_ANY = object()  # Layout.select: every line of the panel


# --- Reading and aggregating -------------------------------------------------------------------------
def load_results(out_dir: str | os.PathLike[str]):
    """The results table of a sweep folder (see :func:`sumo_pcbf.experiments.sweep.collect_results`)."""
    import pandas as pd

    out = Path(out_dir)
    if (out / PLAN_FILE).exists() and (out / RUNS_DIR).is_dir():
        frame = collect_results(out, write=True)
    elif (out / RESULTS_FILE).exists():
        frame = pd.read_parquet(out / RESULTS_FILE)
    else:
        raise ScenarioError(out, None, f"no sweep results here (neither {PLAN_FILE} nor {RESULTS_FILE})")
    if "param_keys" not in frame.attrs:
        frame.attrs["param_keys"] = [c for c in frame.columns if "." in c]
    return frame


def _hashable(value: Any) -> Any:
    if isinstance(value, list | tuple):
        return tuple(_hashable(v) for v in value)
    if hasattr(value, "tolist"):  # numpy arrays from parquet list columns
        return _hashable(value.tolist())
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def _nan(x: Any) -> float:
    try:
        value = float(x)
    except (TypeError, ValueError):
        return math.nan
    return value


def summarize_points(frame):
    """One row per point: its parameters and the aggregates of its runs over the seeds.

    ``n_runs, n_ok, n_failed``; ``throughput_mean/sd/min/max`` [veh/h]; ``time_loss_mean/sd`` and
    ``travel_time_mean/sd`` [s]; ``collisions`` (total over the runs), ``collision_runs``,
    ``junction_collisions``, ``teleports``; ``min_distance_m`` (the smallest over the runs), ``r_safe_m``;
    ``safe_set_violations``, ``safe_set_violations_mixed`` (totals); ``infeasible_steps_mean``,
    ``infeasible_share`` (infeasible / controlled vehicle-steps, all runs together);
    ``cavs_inserted_mean``. Failed runs count in ``n_failed`` only.
    """
    import numpy as np
    import pandas as pd

    keys = [k for k in frame.attrs.get("param_keys", []) if k in frame.columns]
    rows = []
    for point, group in frame.groupby("point", sort=True):
        first = group.iloc[0]
        ok = group[group["status"] == "ok"]

        def col(name: str, runs=ok) -> np.ndarray:
            if name not in runs:
                return np.array([], dtype=float)
            return np.array([_nan(v) for v in runs[name]], dtype=float)

        def stat(name: str, fn) -> float:
            values = col(name)
            values = values[np.isfinite(values)]
            return float(fn(values)) if len(values) else math.nan

        def sd(values: np.ndarray) -> float:
            return float(np.std(values, ddof=1)) if len(values) > 1 else 0.0

        cav_steps, infeasible = col("cav_steps"), col("infeasible_steps")
        share = float(np.nansum(infeasible) / np.nansum(cav_steps)) if np.nansum(cav_steps) > 0 else math.nan
        row = {"point": int(point), "label": first["label"]}
        row.update({key: first[key] for key in keys})
        row.update(
            demand_veh_per_h=_nan(first.get("demand_veh_per_h")),
            n_runs=len(group),
            n_ok=len(ok),
            n_failed=len(group) - len(ok),
            throughput_mean=stat("throughput_veh_per_h", np.mean),
            throughput_sd=stat("throughput_veh_per_h", sd),
            throughput_min=stat("throughput_veh_per_h", np.min),
            throughput_max=stat("throughput_veh_per_h", np.max),
            time_loss_mean=stat("mean_time_loss_s", np.mean),
            time_loss_sd=stat("mean_time_loss_s", sd),
            travel_time_mean=stat("mean_travel_time_s", np.mean),
            travel_time_sd=stat("mean_travel_time_s", sd),
            collisions=stat("collisions", np.sum),
            collision_runs=stat("collisions", lambda v: np.count_nonzero(v > 0)),
            junction_collisions=stat("junction_collisions", np.sum),
            teleports=stat("teleports", np.sum),
            min_distance_m=stat("min_pair_distance_m", np.min),
            r_safe_m=stat("r_safe_m", np.max),
            safe_set_violations=stat("safe_set_violations", np.sum),
            safe_set_violations_mixed=stat("safe_set_violations_mixed", np.sum),
            infeasible_steps_mean=stat("infeasible_steps", np.mean),
            infeasible_share=share,
            cavs_inserted_mean=stat("cavs_inserted", np.mean),
            seeds=" ".join(str(int(s)) for s in sorted(group["seed"])),
        )
        rows.append(row)
    points = pd.DataFrame(rows)
    points.attrs["param_keys"] = keys
    return points


class Layout:
    """How points are laid out: the x axis, one line per ``hue`` value, one panel per facet."""

    def __init__(self, points) -> None:
        keys = list(points.attrs.get("param_keys", []))
        values = {k: list(dict.fromkeys(_hashable(v) for v in points[k])) for k in keys}
        varied = [k for k in keys if len(values[k]) > 1]

        def numeric(k: str) -> bool:
            return all(isinstance(v, int | float) and not isinstance(v, bool) for v in values[k])

        self.x = (
            PENETRATION_KEY if PENETRATION_KEY in varied else next((k for k in varied if numeric(k)), None)
        )
        self.hue = CONTROLLER_KEY if CONTROLLER_KEY in varied and self.x != CONTROLLER_KEY else None
        self.varied = varied
        self.facets = [k for k in varied if k not in (self.x, self.hue)]
        self.x_numeric = self.x is not None and numeric(self.x)
        self.x_values = sorted(values[self.x], key=_order) if self.x else [None]
        self.hue_values = values[self.hue] if self.hue else [None]
        facet_of = [tuple(_hashable(points.iloc[i][k]) for k in self.facets) for i in range(len(points))]
        self.facet_values = list(dict.fromkeys(facet_of))
        points["_facet"] = facet_of  # the panel of every point
        by_demand = {}
        if self.facets and all(k.startswith("demand.") for k in self.facets):
            for f, d in zip(facet_of, points["demand_veh_per_h"], strict=True):
                by_demand.setdefault(f, set()).add(d)
        self.demand = (
            {f: next(iter(d)) for f, d in by_demand.items()}
            if by_demand
            and all(len(d) == 1 and math.isfinite(next(iter(d))) for d in by_demand.values())
            and len({next(iter(d)) for d in by_demand.values()}) == len(by_demand)
            else {}
        )
        if self.demand:  # panels in order of demand
            self.facet_values.sort(key=lambda f: self.demand[f])

    def facet_label(self, facet: tuple) -> str:
        if not self.facets:
            return "all points"
        if self.demand:
            return f"demand {self.demand[facet]:.0f} veh/h"
        return ", ".join(f"{k}={_show(v)}" for k, v in zip(self.facets, facet, strict=True))

    def is_baseline(self, point) -> bool:
        """Whether a point is the ``sumo`` baseline: controller ``sumo``, or penetration 0."""
        if self.hue != CONTROLLER_KEY:
            return False
        if _hashable(point[CONTROLLER_KEY]) == BASELINE:
            return True
        return PENETRATION_KEY in point.index and _nan(point[PENETRATION_KEY]) == 0.0

    def short_label(self, point) -> str:
        """The point within its panel: ``controller=cbf, penetration=0.5`` (the keys' last parts)."""
        keys = [k for k in (self.hue, self.x) if k is not None]
        keys += [k for k in point.index if k in self.varied and k not in keys and k not in self.facets]
        if not keys:
            return str(point["label"])
        return ", ".join(f"{k.rsplit('.', 1)[-1]}={_show(_hashable(point[k]))}" for k in keys)

    def x_label(self) -> str:
        return "penetration (share of automated vehicles)" if self.x == PENETRATION_KEY else (self.x or "")

    def hue_label(self, value: Any) -> str:
        return "all" if value is None else _show(value)

    def select(self, points, facet: tuple, hue: Any = _ANY):
        """The points (rows of :func:`summarize_points`) of one panel, and of one line if ``hue``."""
        sub = points[[f == facet for f in points["_facet"]]]
        if self.hue is not None and hue is not _ANY:
            sub = sub[[_hashable(v) == hue for v in sub[self.hue]]]
        return sub


def _order(value: Any) -> tuple:
    if isinstance(value, int | float) and not isinstance(value, bool):
        return (0, float(value), "")
    return (1, 0.0, str(value))


def _show(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return f"{value:g}"
    if isinstance(value, tuple):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    return str(value)


def _add_baseline(points, layout: Layout) -> None:
    """``throughput_vs_sumo_pct`` and ``time_loss_vs_sumo_s``: against the ``sumo`` point of the same
    facet (and x, where there is one; else the mean of the facet's ``sumo`` points)."""
    import numpy as np

    points["throughput_vs_sumo_pct"] = np.nan
    points["time_loss_vs_sumo_s"] = np.nan
    if layout.hue != CONTROLLER_KEY or BASELINE not in layout.hue_values:
        return
    for facet in layout.facet_values:
        base = layout.select(points, facet, BASELINE)
        if not len(base):
            continue
        for idx in layout.select(points, facet).index:
            same_x = (
                base
                if layout.x is None
                else base[[_hashable(v) == _hashable(points.at[idx, layout.x]) for v in base[layout.x]]]
            )
            ref = same_x if len(same_x) else base
            tp, tl = ref["throughput_mean"].mean(), ref["time_loss_mean"].mean()
            if np.isfinite(tp) and tp > 0:
                points.at[idx, "throughput_vs_sumo_pct"] = 100.0 * (
                    points.at[idx, "throughput_mean"] / tp - 1.0
                )
            points.at[idx, "time_loss_vs_sumo_s"] = points.at[idx, "time_loss_mean"] - tl


# --- Markdown --------------------------------------------------------------------------------------------
def _f(x: float, digits: int = 0) -> str:
    return "–" if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def _pm(mean: float, sd: float, digits: int = 0) -> str:
    if not math.isfinite(mean):
        return "–"
    return f"{mean:.{digits}f} ± {sd:.{digits}f}" if math.isfinite(sd) else f"{mean:.{digits}f}"


def _pct(share: float) -> str:
    return "–" if not math.isfinite(share) else f"{100 * share:.2f} %"


def _signed(x: float, digits: int = 0, unit: str = "") -> str:
    return "–" if not math.isfinite(x) else f"{x:+.{digits}f}{unit}"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]], align: str | None = None) -> list[str]:
    align = align or "l" + "r" * (len(header) - 1)
    marks = {"l": "---", "r": "--:", "c": ":-:"}
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(marks[a] for a in align) + "|"]
    lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in rows]
    return lines


def _pivot(points, layout: Layout, facet: tuple, cell) -> list[str]:
    header = [layout.hue or "point"] + [_show(x) if x is not None else "value" for x in layout.x_values]
    rows = []
    for hue in layout.hue_values:
        sub = layout.select(points, facet, hue)
        row = [layout.hue_label(hue)]
        for x in layout.x_values:
            at = sub if layout.x is None else sub[[_hashable(v) == x for v in sub[layout.x]]]
            row.append(cell(at.iloc[0]) if len(at) else "")
        rows.append(row)
    return _table(header, rows)


def _safety_sentence(frame, points, layout: Layout) -> list[str]:
    ok = frame[frame["status"] == "ok"]
    lines = []
    total = int(ok["collisions"].fillna(0).sum()) if "collisions" in ok else 0
    takeover = ok
    if "controller" in ok and "cavs_inserted" in ok:
        takeover = ok[(ok["controller"] != BASELINE) & (ok["cavs_inserted"].fillna(0) > 0)]
    ctrl_coll = int(takeover["collisions"].fillna(0).sum()) if "collisions" in takeover else 0
    if total == 0:
        lines.append(f"**No collision in any of the {len(ok)} finished runs.**")
    else:
        hit = ok[ok["collisions"].fillna(0) > 0]
        lines.append(
            f"**{total} collisions in {len(hit)} of {len(ok)} finished runs**; "
            f"{ctrl_coll} of them in runs with controlled vehicles:"
        )
        lines.append("")
        lines += _table(
            ["point", "seed", "collisions", "junction"],
            [
                [
                    r["label"],
                    str(int(r["seed"])),
                    str(int(r["collisions"])),
                    _f(_nan(r.get("junction_collisions"))),
                ]
                for _, r in hit.iterrows()
            ],
        )
    if len(takeover):
        viol = (
            int(takeover["safe_set_violations"].fillna(0).sum()) if "safe_set_violations" in takeover else 0
        )
        mixed = (
            int(takeover["safe_set_violations_mixed"].fillna(0).sum())
            if "safe_set_violations_mixed" in takeover
            else 0
        )
        dmin = _nan(takeover["min_pair_distance_m"].min()) if "min_pair_distance_m" in takeover else math.nan
        r_safe = _nan(takeover["r_safe_m"].max()) if "r_safe_m" in takeover else math.nan
        h_min = _nan(takeover["min_pair_h_m2"].min()) if "min_pair_h_m2" in takeover else math.nan
        depth = ""
        if viol and math.isfinite(h_min) and h_min < 0 and math.isfinite(r_safe):
            short = r_safe - math.sqrt(max(0.0, r_safe**2 + h_min))
            runs = int((takeover["safe_set_violations"].fillna(0) > 0).sum())
            depth = (
                f" (pair-steps with h < 0, in {runs} runs; the deepest h = {h_min:.3g} m², a distance "
                f"{short:.2g} m short of R_safe)"
            )
        lines.append("")
        lines.append(
            f"Runs with controlled vehicles ({len(takeover)}): {ctrl_coll} collisions, {viol} safe-set "
            f"violations between controlled vehicles{depth}, {mixed} between a controlled and a "
            f"SUMO-driven vehicle; smallest distance between controlled vehicles {_f(dmin, 2)} m "
            f"(R_safe {_f(r_safe, 1)} m)."
        )
    return lines


def _markdown(frame, points, layout: Layout, plots: Sequence[str]) -> str:
    import numpy as np

    name = frame.attrs.get("sweep") or "sweep"
    ok = frame[frame["status"] == "ok"]
    failed = frame[frame["status"] != "ok"]
    lines = [f"# Sweep report: {name}", ""]
    desc = frame.attrs.get("description")
    if desc:
        lines += [desc, ""]
    sweep_file = frame.attrs.get("sweep_file")
    if sweep_file:
        fixed = frame.attrs.get("set") or []
        lines += [
            f"Sweep file `{Path(sweep_file).as_posix()}` (base scenario `{frame.attrs.get('base')}`"
            + (f"; every run with {', '.join(f'`{s}`' for s in fixed)}" if fixed else "")
            + f"). Rerun with `sumo-pcbf sweep {Path(sweep_file).as_posix()} --out DIR` and "
            "`sumo-pcbf report DIR`.",
            "",
        ]
    seeds = sorted({int(s) for s in frame["seed"]})
    durations = sorted({_nan(v) for v in ok.get("duration_s", [])} - {math.nan})
    warmups = sorted({_nan(v) for v in ok.get("warmup_s", [])} - {math.nan})
    lines.append(
        f"{len(points)} points x {len(seeds)} seeds ({', '.join(map(str, seeds))}) = {len(frame)} runs: "
        f"{len(ok)} ok, {len(failed)} failed."
        + (
            f" Each run simulates {', '.join(_show(d) for d in durations)} s; the first "
            f"{', '.join(_show(w) for w in warmups)} s are left out of the statistics."
            if durations
            else ""
        )
    )
    simulations = frame.drop_duplicates("run_id")
    shared = len(frame) - len(simulations)
    if shared:
        lines.append(
            f"{shared} of the {len(frame)} runs are the same simulation as another run (no vehicle taken "
            "over: controller `sumo`, or penetration 0, whatever the controller's settings): the "
            f"{len(simulations)} distinct simulations ran once each, and a shared run's figures are its "
            "simulation's."
        )
    if "run_wall_s" in frame:
        lines.append(
            f"Compute: {np.nansum(simulations['run_wall_s'].astype(float)) / 60:.1f} min of run processes "
            "in total."
        )
    lines += [
        "",
        "Figures per point are the mean ± standard deviation over the seeds. Throughput: vehicles "
        "crossing the counting line downstream of the merge, per hour, after the warm-up. Time loss: "
        "SUMO's mean time loss of the trips that departed after the warm-up (the delay against free flow).",
    ]
    if layout.hue == CONTROLLER_KEY and BASELINE in layout.hue_values:
        lines.append(
            "Controller `sumo` takes over no vehicle (SUMO's own car following and merging for everyone): "
            "it is the baseline, the same simulation at every penetration; ± columns against it compare "
            "with the `sumo` point of the same demand and penetration."
        )
    for facet in layout.facet_values:
        lines += ["", f"## {layout.facet_label(facet)}", ""]
        lines += [f"Throughput [veh/h] against {layout.x or 'point'}:", ""]
        lines += _pivot(points, layout, facet, lambda r: _pm(r["throughput_mean"], r["throughput_sd"]))
        if points["throughput_vs_sumo_pct"].notna().any():
            lines += ["", "Throughput against the `sumo` baseline [%]:", ""]
            lines += _pivot(points, layout, facet, lambda r: _signed(r["throughput_vs_sumo_pct"], 1, " %"))
        lines += ["", "Mean time loss [s per vehicle]:", ""]
        lines += _pivot(points, layout, facet, lambda r: _pm(r["time_loss_mean"], r["time_loss_sd"], 1))
        lines += [
            "",
            "Safety: collisions (all seeds) / smallest distance between controlled vehicles [m] / "
            "infeasible share of controlled steps:",
            "",
        ]
        lines += _pivot(
            points,
            layout,
            facet,
            lambda r: f"{_f(r['collisions'])} / {_f(r['min_distance_m'], 1)} / {_pct(r['infeasible_share'])}",
        )
    lines += ["", "## Plots", ""]
    if not plots:
        lines += [
            "None here: a capacity study's plots are in `capacity.md`; other sweeps without `--no-plots`.",
            "",
        ]
    for plot in plots:
        caption = CAPTIONS.get(plot, plot)
        lines += [f"![{caption}]({plot})", "", f"*{caption}.*", ""]
    lines += ["## Safety", ""]
    lines += _safety_sentence(frame, points, layout)

    ranked = points[points["n_ok"] > 0]
    if len(ranked):
        header = ["panel", "", "point", "throughput [veh/h]", "vs sumo", "time loss [s]", "collisions"]
        header += ["min dist [m]", "infeasible"]

        def row(rank: str, r) -> list[str]:
            share = r["infeasible_share"]
            return [
                layout.facet_label(r["_facet"]),
                rank,
                layout.short_label(r),
                _pm(r["throughput_mean"], r["throughput_sd"]),
                _signed(r["throughput_vs_sumo_pct"], 1, " %"),
                _pm(r["time_loss_mean"], r["time_loss_sd"], 1),
                _f(r["collisions"]),
                _f(r["min_distance_m"], 1),
                _pct(share),
            ]

        rows = []
        for facet in layout.facet_values:
            sub = layout.select(ranked, facet)
            base = sub[[layout.is_baseline(r) for _, r in sub.iterrows()]]
            if len(base) and len(base) < len(sub):  # rank the takeovers; the baseline for reference
                sumo = base[[_hashable(v) == BASELINE for v in base[CONTROLLER_KEY]]]
                rows.append(row("baseline", (sumo if len(sumo) else base).iloc[0]))
                sub = sub.drop(index=base.index)
            sub = sub.sort_values(["throughput_mean", "time_loss_mean"], ascending=[False, True])
            n = min(N_BEST, max(1, len(sub) // 2))
            rows += [row(f"best {k + 1}", r) for k, (_, r) in enumerate(sub.head(n).iterrows())]
            rows += [row(f"worst {k + 1}", r) for k, (_, r) in enumerate(sub.tail(n).iloc[::-1].iterrows())]
        lines += ["", "## Best and worst points", ""]
        lines += [
            "Per panel, by mean throughput (ties: the lower time loss)"
            + (
                "; ranked are the points with controlled vehicles (a controller other than `sumo`, "
                "penetration > 0), the others are the baseline."
                if layout.hue == CONTROLLER_KEY
                else "."
            ),
            "",
        ]
        lines += _table(header, rows, "llllrrrrr")

    if len(failed):
        lines += ["", "## Failed runs", ""]
        lines += _table(
            ["run", "point", "seed", "error"],
            [
                [r["run_id"], r["label"], str(int(r["seed"])), str(r.get("error") or "")]
                for _, r in failed.iterrows()
            ],
            "llrl",
        )
    lines += ["", "## Every point", "", "Also in `points.csv`.", ""]
    header = [
        "panel",
        "point",
        "runs ok",
        "throughput [veh/h]",
        "time loss [s]",
        "travel time [s]",
        "collisions",
        "min dist [m]",
        "infeasible steps",
        "teleports",
    ]
    lines += _table(
        header,
        [
            [
                layout.facet_label(r["_facet"]),
                layout.short_label(r),
                f"{int(r['n_ok'])}/{int(r['n_runs'])}",
                _pm(r["throughput_mean"], r["throughput_sd"]),
                _pm(r["time_loss_mean"], r["time_loss_sd"], 1),
                _pm(r["travel_time_mean"], r["travel_time_sd"], 1),
                _f(r["collisions"]),
                _f(r["min_distance_m"], 2),
                _f(r["infeasible_steps_mean"], 1),
                _f(r["teleports"]),
            ]
            for _, r in points.iterrows()
        ],
        "ll" + "r" * 8,
    )
    return "\n".join(lines) + "\n"


# --- Plots ------------------------------------------------------------------------------------------------
def _color(layout: Layout, hue: Any, k: int) -> str:
    palette = ["#2166ac", "#e08214", "#1b9e3e", "#b2182b", "#762a83", "#6e6e6e", "#8c510a", "#01665e"]
    if layout.hue == CONTROLLER_KEY and hue in CONTROLLER_COLORS:
        return CONTROLLER_COLORS[hue]
    return palette[k % len(palette)]


def _xs(layout: Layout, sub, k: int) -> list[float]:
    """x positions; lines of different hues are spread a little so that equal points stay visible."""
    n = len(layout.hue_values)
    if layout.x_numeric:
        span = max(layout.x_values) - min(layout.x_values) or 1.0
        shift = (k - (n - 1) / 2) * 0.012 * span
        return [float(v) + shift for v in sub[layout.x]]
    shift = (k - (n - 1) / 2) * 0.06
    if layout.x is None:
        return [shift] * len(sub)
    return [layout.x_values.index(_hashable(v)) + shift for v in sub[layout.x]]


def _panel_grid(plt, layout: Layout, n_rows: int, height: float = 3.2):
    n_cols = len(layout.facet_values)
    fig, axes = plt.subplots(
        n_rows, n_cols, figsize=(max(4.6, 4.2 * n_cols), height * n_rows), squeeze=False, sharex=True
    )
    return fig, axes


def _finish_axes(layout: Layout, axes, titles: bool = True) -> None:
    for c, facet in enumerate(layout.facet_values):
        if titles:
            axes[0][c].set_title(layout.facet_label(facet), fontsize=10)
        for row in axes:
            ax = row[c]
            ax.grid(True, alpha=0.3)
            if not layout.x_numeric:
                ax.set_xticks(range(len(layout.x_values)), [_show(v) for v in layout.x_values])
            elif layout.x is not None:
                ax.set_xticks(layout.x_values)
        axes[-1][c].set_xlabel(layout.x_label())


def _lines(
    ax, layout: Layout, points, facet: tuple, mean: str, sd: str | None = None, band=None, **kw
) -> None:
    for k, hue in enumerate(layout.hue_values):
        sub = layout.select(points, facet, hue)
        if layout.x is not None and layout.x_numeric:
            sub = sub.sort_values(layout.x)
        if not len(sub):
            continue
        xs = _xs(layout, sub, k)
        color = _color(layout, hue, k)
        ax.errorbar(
            xs,
            sub[mean],
            yerr=None if sd is None else sub[sd],
            color=color,
            marker="o",
            ms=4,
            capsize=3,
            lw=1.4,
            label=layout.hue_label(hue),
            **kw,
        )
        if band is not None:
            ax.fill_between(xs, sub[band[0]], sub[band[1]], color=color, alpha=0.12, lw=0)


def _plot_throughput(plt, layout: Layout, points, path: Path) -> None:
    fig, axes = _panel_grid(plt, layout, 1, 3.6)
    for c, facet in enumerate(layout.facet_values):
        ax = axes[0][c]
        _lines(
            ax,
            layout,
            points,
            facet,
            "throughput_mean",
            "throughput_sd",
            ("throughput_min", "throughput_max"),
        )
        if facet in layout.demand:
            ax.axhline(layout.demand[facet], color="k", ls="--", lw=0.8, alpha=0.6, label="demand")
    axes[0][0].set_ylabel("throughput [veh/h]")
    _finish_axes(layout, axes)
    axes[0][-1].legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _plot_delay(plt, layout: Layout, points, path: Path) -> None:
    fig, axes = _panel_grid(plt, layout, 2)
    for c, facet in enumerate(layout.facet_values):
        _lines(axes[0][c], layout, points, facet, "time_loss_mean", "time_loss_sd")
        _lines(axes[1][c], layout, points, facet, "travel_time_mean", "travel_time_sd")
    axes[0][0].set_ylabel("mean time loss [s]")
    axes[1][0].set_ylabel("mean travel time [s]")
    _finish_axes(layout, axes)
    axes[0][-1].legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _plot_safety(plt, layout: Layout, points, path: Path) -> None:
    import numpy as np

    fig, axes = _panel_grid(plt, layout, 3, 2.8)
    points = points.copy()
    points["infeasible_pct"] = 100.0 * points["infeasible_share"]
    for c, facet in enumerate(layout.facet_values):
        _lines(axes[0][c], layout, points, facet, "collisions")
        _lines(axes[1][c], layout, points, facet, "min_distance_m")
        _lines(axes[2][c], layout, points, facet, "infeasible_pct")
        r_safe = points["r_safe_m"].max()
        if np.isfinite(r_safe):
            axes[1][c].axhline(r_safe, color="#b2182b", ls="--", lw=0.8, label="R_safe")
        axes[0][c].set_ylim(bottom=-0.5, top=max(2.0, float(np.nanmax(points["collisions"])) * 1.15 + 0.5))
        top = np.nanmax([r_safe if np.isfinite(r_safe) else 0.0, *points["min_distance_m"].dropna()])
        axes[1][c].set_ylim(bottom=0, top=max(1.0, 1.3 * top))
        axes[2][c].set_ylim(bottom=0)
    axes[0][0].set_ylabel("collisions\n(all seeds)")
    axes[1][0].set_ylabel("min distance between\ncontrolled vehicles [m]")
    axes[2][0].set_ylabel("infeasible steps\n[% of controlled steps]")
    _finish_axes(layout, axes)
    axes[1][-1].legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# --- The report ---------------------------------------------------------------------------------------------
def write_report(out_dir: str | os.PathLike[str], *, plots: bool = True) -> Path:
    """Write ``report.md``, ``points.csv`` and (with ``plots``) the PNG plots into ``out_dir``.

    Returns the path of ``report.md``. Raises :class:`~sumo_pcbf.errors.ScenarioError` when the folder
    holds no sweep results, :class:`~sumo_pcbf.experiments.sweep.SweepError` when matplotlib is missing.
    """
    out = Path(out_dir)
    frame = load_results(out)
    if not len(frame):
        raise ScenarioError(out, None, "the sweep has no finished run yet")
    points = summarize_points(frame)
    layout = Layout(points)
    _add_baseline(points, layout)
    written: list[str] = []
    capacity = is_capacity_sweep(frame)
    # A capacity study has one panel per controller setting and demand level, too many to read:
    # its plots are then the capacity report's (capacity.md).
    crowded = capacity and len(layout.facet_values) > MAX_PANELS
    if plots and not crowded:
        plt = _pyplot()
        for name, draw in (
            ("throughput.png", _plot_throughput),
            ("delay.png", _plot_delay),
            ("safety.png", _plot_safety),
        ):
            draw(plt, layout, points, out / name)
            written.append(name)
    csv = points.drop(columns="_facet")
    for key in csv.attrs.get("param_keys", []):
        csv[key] = [_show(_hashable(v)) for v in csv[key]]
    csv.to_csv(out / "points.csv", index=False, float_format="%.6g")
    report = out / "report.md"
    report.write_text(_markdown(frame, points, layout, written))
    if capacity:
        write_capacity_report(frame, out, plots=plots)
    return report


# --- Command line ------------------------------------------------------------------------------------------
def add_report_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments of ``sumo-pcbf report``."""
    parser.add_argument("dir", metavar="DIR", help="a sweep's output folder (sumo-pcbf sweep --out DIR)")
    parser.add_argument("--no-plots", action="store_true", help="write report.md and points.csv only")


def report_command(args: argparse.Namespace) -> int:
    """``sumo-pcbf report``: returns 0; raises ScenarioError (exit 2) or SweepError (exit 1)."""
    path = write_report(args.dir, plots=not args.no_plots)
    print(f"report: {path}")
    return 0
