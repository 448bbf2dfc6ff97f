"""The capacity report of a sweep with a demand ladder: ``capacity.md`` and its plots.

Written by ``sumo-pcbf report DIR`` beside the sweep's ``report.md`` when the sweep varies the
demand and the controller (``scenarios/studies/capacity.toml``). A *variant* is one combination of
the controller settings that vary (``control.controller``, ``control.barrier``,
``nominal.time_gap_s``, ``control.braking_ego``, ``nominal.accel_mps2``). For every variant and
penetration

- the *capacity* is the largest mean downstream flow over the demand ladder (mean over the seeds
  of ``throughput_veh_per_h`` at each demand level; the level where it is reached is reported);
- the safety figures are totals over all its runs (collisions, safe-set violations, infeasible
  steps, emergency brakings) and the smallest ``forward_invariance_rate`` of any run;
- the merge delay is the mean time loss of the ramp's trips (``time_loss_by_flow_s`` of the flow
  named ``ramp``) at each demand level.

SUMO's own drivers (controller ``sumo``, which takes over nothing) are the baseline at every
penetration: the sweep runs them once per demand level and seed. The flow-density plot shows the
30 s points of the counting loops (:func:`sumo_pcbf.runner._flow_density`) at the highest
penetration. Every sentence of ``capacity.md`` that states a result is computed from the table.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .plotting import pyplot

__all__ = ["VARIANT_KEYS", "capacity_table", "is_capacity_sweep", "write_capacity_report"]

VARIANT_KEYS = (
    "control.controller",
    "control.barrier",
    "nominal.time_gap_s",
    "control.braking_ego",
    "nominal.accel_mps2",
)
DEMAND_KEY = "demand_veh_per_h"
PENETRATION_KEY = "control.penetration"
BASELINE = "sumo"
RAMP_FLOW = "time_loss_by_flow_s:ramp"
TOLERANCE = 0.02
"""Relative band within which two capacities count as equal (run-to-run spread of the mean over
three seeds of a 180 s count is about this)."""


def is_capacity_sweep(frame) -> bool:
    """Whether the sweep varies the demand and the controller (a capacity study)."""
    keys = frame.attrs.get("param_keys", [])
    demand_varies = frame[DEMAND_KEY].nunique(dropna=True) > 1 if DEMAND_KEY in frame else False
    return demand_varies and "control.controller" in keys and PENETRATION_KEY in keys


def _value(row, key: str) -> Any:
    value = row.get(key)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    return value


def variant_label(variant: tuple) -> str:
    """``pcbf-adaptive, braking, 0.6 s`` from a variant tuple in the order of :data:`VARIANT_KEYS`
    (unset parts, and parts left off the end, left out)."""
    controller, barrier, gap, ego, accel = (*variant, *[None] * (len(VARIANT_KEYS) - len(variant)))
    parts = [str(controller)]
    if barrier is not None:
        parts.append(str(barrier))
    if gap is not None:
        parts.append(f"{float(gap):g} s")
    if ego is not None and ego != "emergency":
        parts.append(f"ego {ego}")
    if accel is not None:
        parts.append(f"accel {float(accel):g} m/s²")
    return ", ".join(parts)


def _baseline_variant() -> tuple:
    return (BASELINE, *[None] * (len(VARIANT_KEYS) - 1))


def capacity_table(frame):
    """One row per (variant, penetration): capacity, its demand, safety totals, merge delays.

    The ``sumo`` baseline appears once, at penetration 0. Returns a pandas DataFrame.
    """
    import pandas as pd

    ok = frame[frame["status"] == "ok"].copy()
    keys = [k for k in VARIANT_KEYS if k in ok.columns]
    ok["variant"] = [
        tuple(_value(row, k) if k in keys else None for k in VARIANT_KEYS) for _, row in ok.iterrows()
    ]
    is_base = ok["control.controller"] == BASELINE
    ok.loc[is_base, "variant"] = pd.Series(
        [_baseline_variant()] * int(is_base.sum()), index=ok.index[is_base]
    )
    ok.loc[is_base, PENETRATION_KEY] = 0.0
    # The baseline's runs are one simulation per demand and seed: count each once.
    ok = ok.drop_duplicates(subset=["variant", PENETRATION_KEY, DEMAND_KEY, "seed"])
    rows = []
    for (variant, pen), group in ok.groupby(["variant", PENETRATION_KEY], sort=False):
        by_demand = group.groupby(DEMAND_KEY)["throughput_veh_per_h"].agg(["mean", "std", "count"])
        best = by_demand["mean"].idxmax()
        fir = (
            group["forward_invariance_rate"] if "forward_invariance_rate" in group else pd.Series(dtype=float)
        )
        ramp = group.groupby(DEMAND_KEY)[RAMP_FLOW].mean() if RAMP_FLOW in group else pd.Series(dtype=float)
        rows.append(
            {
                "variant": variant,
                "label": variant_label(variant),
                "penetration": float(pen),
                "capacity_veh_per_h": float(by_demand.loc[best, "mean"]),
                "capacity_sd": float(by_demand.loc[best, "std"]) if by_demand.loc[best, "count"] > 1 else 0.0,
                "at_demand_veh_per_h": float(best),
                "runs": len(group),
                "collisions": int(group["collisions"].sum()),
                "safe_set_violations": int(group["safe_set_violations"].sum()),
                "infeasible_steps": int(group["infeasible_steps"].sum()),
                "emergency_brakings": int(group.get("emergency_brakings", pd.Series([0])).fillna(0).sum()),
                "min_forward_invariance": float(fir.min()) if fir.notna().any() else math.nan,
                "ramp_delay_s": {float(d): float(v) for d, v in ramp.items()},
            }
        )
    table = pd.DataFrame(rows)
    return table.sort_values(["label", "penetration"]).reset_index(drop=True)


def _cap(table, label: str, pen: float) -> tuple[float, Any]:
    sel = table[(table["label"] == label) & (np.isclose(table["penetration"], pen))]
    if sel.empty:
        return math.nan, None
    return float(sel["capacity_veh_per_h"].iloc[0]), sel.iloc[0]


def _compare(a: float, b: float) -> str:
    """``above``, ``equal`` (within :data:`TOLERANCE`) or ``below``."""
    if not (np.isfinite(a) and np.isfinite(b)):
        return "not measured"
    if abs(a - b) <= TOLERANCE * b:
        return "equal within 2 %"
    return "above" if a > b else "below"


def _figure(cap: float, row, top_demand: float) -> str:
    """A capacity as text; one reached at the ladder's top demand is marked a lower bound (the
    flow may still rise with demand)."""
    bound = (
        " (at the top of the demand ladder: a lower bound)"
        if row["at_demand_veh_per_h"] >= top_demand
        else ""
    )
    return f"{cap:.0f} veh/h{bound}"


def _compare_bound(a: float, a_row, b: float, top_demand: float) -> str:
    """:func:`_compare` of capacity ``a`` against ``b``; only "above" is final for a lower bound."""
    verdict = _compare(a, b)
    if verdict != "above" and a_row["at_demand_veh_per_h"] >= top_demand:
        return f"{verdict}, at the ladder's top"
    return verdict


def _subject_accels(table, short) -> list:
    """The nominal acceleration caps the study ran the braking subject with (sorted; may be empty)."""
    key = ("pcbf-adaptive", "braking", short, None)
    return sorted({v[4] for v in table["variant"] if v[:4] == key and v[4] is not None})


def _verdicts(table, top_demand: float) -> list[str]:
    """The issue's claims, each a sentence computed from the table (``top_demand``: the highest
    demand of the ladder [veh/h])."""
    base, _ = _cap(table, BASELINE, 0.0)
    pens = sorted(p for p in table["penetration"].unique() if p > 0)
    if not pens or not np.isfinite(base):
        return ["The study has no baseline or no automated penetration: no verdict."]
    top = pens[-1]
    gaps = sorted({v[2] for v in table["variant"] if v[2] is not None})
    short = gaps[0] if gaps else None
    # The subject runs at the largest acceleration cap of the study (None: the cap is not varied).
    accels = _subject_accels(table, short)
    accel = accels[-1] if accels else None
    subject = variant_label(("pcbf-adaptive", "braking", short, None, accel))
    cacc = variant_label(("sumo-cacc", None, short, None))
    cap, row = _cap(table, subject, top)
    cacc_cap, _ = _cap(table, cacc, top)
    if row is None:
        return [f"No runs of {subject}: no verdict."]
    safe = row["collisions"] == 0 and row["safe_set_violations"] == 0
    lines = [
        f"- **{subject}** at penetration {top:g}: capacity {_figure(cap, row, top_demand)} against "
        f"{base:.0f} veh/h of SUMO's drivers ({_compare_bound(cap, row, base, top_demand)}: "
        f"{100 * (cap / base - 1):+.1f} %) and {cacc_cap:.0f} veh/h of {cacc} "
        f"({_compare_bound(cap, row, cacc_cap, top_demand)}); {row['collisions']} collisions and "
        f"{row['safe_set_violations']} safe-set violations over its {row['runs']} runs"
        f"{' (safe)' if safe else ' (NOT safe)'}."
    ]
    return lines + _side_verdicts(table, top, top_demand, short, accels, (cap, row, base))


def _side_verdicts(table, top: float, top_demand: float, short, accels: list, subject: tuple) -> list[str]:
    """The variants set beside the subject: the distance barrier, the stricter braking assumption
    and the subject at lower acceleration caps (``subject``: its capacity, row and the baseline's)."""
    cap, row, base = subject
    accel = accels[-1] if accels else None
    lines = []
    d_cap, d_row = _cap(table, variant_label(("pcbf-adaptive", "distance", short, None, accel)), top)
    if d_row is not None:
        lines.append(
            f"- **{d_row['label']}** beside it: capacity {_figure(d_cap, d_row, top_demand)}, "
            f"{d_row['collisions']} collisions, {d_row['safe_set_violations']} safe-set violations, "
            f"{d_row['infeasible_steps']} infeasible steps."
        )
    s_cap, s_row = _cap(table, variant_label(("pcbf-adaptive", "braking", short, "comfortable", accel)), top)
    if s_row is not None:
        lines.append(
            f"- The stricter assumption (**{s_row['label']}**: the ego never brakes harder than its "
            f"comfortable limit) carries {_figure(s_cap, s_row, top_demand)} against "
            f"{_figure(cap, row, top_demand)} with emergency braking allowed "
            f"({100 * (s_cap / cap - 1):+.1f} %)."
        )
    for lower in accels[:-1]:
        a_cap, a_row = _cap(table, variant_label(("pcbf-adaptive", "braking", short, None, lower)), top)
        if a_row is not None:
            lines.append(
                f"- With the nominal controller's acceleration capped at {float(lower):g} m/s² "
                f"(**{a_row['label']}**) it carries {_figure(a_cap, a_row, top_demand)} "
                f"({100 * (a_cap / cap - 1):+.1f} % against {cap:.0f} veh/h; against SUMO's drivers' "
                f"{base:.0f} veh/h: {_compare_bound(a_cap, a_row, base, top_demand)}), "
                f"{a_row['collisions']} collisions, {a_row['safe_set_violations']} safe-set violations."
            )
    return lines


def _markdown(frame, table, plots: list[str]) -> str:
    pens = sorted(table["penetration"].unique())
    demands = sorted(frame[DEMAND_KEY].dropna().unique())
    seeds = sorted(frame["seed"].unique())
    base_runs = int((frame["control.controller"] == BASELINE).sum())
    base_sims = int(frame.loc[frame["control.controller"] == BASELINE, "run_id"].nunique())
    lines = [
        f"# Capacity: {frame.attrs.get('sweep', 'sweep')}",
        "",
        f"{len(frame)} runs ({frame['run_id'].nunique()} simulations: the {base_runs} runs of `sumo` are "
        f"{base_sims} simulations, the same at every penetration), seeds {', '.join(str(s) for s in seeds)}; "
        f"demand ladder {', '.join(f'{d:.0f}' for d in demands)} veh/h. Capacity: the largest mean "
        "downstream flow over the ladder (mean over the seeds at one demand level; ± its standard "
        "deviation). Penetration 0 is SUMO's own drivers.",
        "",
        "## Verdicts",
        "",
        *_verdicts(table, max(demands)),
        "",
        "## Capacity against penetration [veh/h]",
        "",
    ]
    header = ["variant", *[f"p = {p:g}" for p in pens]]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for label in sorted(table["label"].unique()):
        cells = [label]
        for p in pens:
            cap, row = _cap(table, label, p)
            if row is None:
                base, _ = _cap(table, BASELINE, 0.0)
                cells.append("" if p > 0 else f"{base:.0f}")
                continue
            cells.append(f"{cap:.0f} ± {row['capacity_sd']:.0f} (at {row['at_demand_veh_per_h']:.0f})")
        lines.append("| " + " | ".join(cells) + " |")
    lines += [
        "",
        "## Safety (totals over every run of the variant and penetration)",
        "",
        "| variant | p | runs | collisions | safe-set violations | infeasible steps | emergency brakings "
        "| min forward invariance |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for _, r in table.iterrows():
        fir = "" if not np.isfinite(r["min_forward_invariance"]) else f"{r['min_forward_invariance']:.6f}"
        lines.append(
            f"| {r['label']} | {r['penetration']:g} | {r['runs']} | {r['collisions']} | "
            f"{r['safe_set_violations']} | {r['infeasible_steps']} | {r['emergency_brakings']} | {fir} |"
        )
    lines += ["", "## Merge delay: mean time loss of the ramp's trips [s]", ""]
    header = ["variant", "p", *[f"{d:.0f} veh/h" for d in demands]]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for _, r in table.iterrows():
        cells = [r["label"], f"{r['penetration']:g}"]
        cells += [f"{r['ramp_delay_s'].get(float(d), math.nan):.1f}" for d in demands]
        lines.append("| " + " | ".join(cells) + " |")
    for name, caption in plots:
        lines += ["", f"![{caption}]({name})", "", f"*{caption}*"]
    return "\n".join(lines) + "\n"


def _plots(frame, table, out: Path) -> list[tuple[str, str]]:
    plt = pyplot()
    made = []
    fig, ax = plt.subplots(figsize=(8, 4.5))
    base, _ = _cap(table, BASELINE, 0.0)
    labels = [label for label in sorted(table["label"].unique()) if label != BASELINE]
    for k, label in enumerate(labels):
        sel = table[table["label"] == label].sort_values("penetration")
        xs = [0.0, *sel["penetration"].tolist()]
        ys = [base, *sel["capacity_veh_per_h"].tolist()]
        style = "-" if "braking" in label else ("--" if "distance" in label else ":")
        ax.plot(xs, ys, style, marker="o", color=_colour(plt, k), label=label)
    ax.axhline(base, color="#6e6e6e", lw=1, label="sumo (SUMO's drivers)")
    ax.set_xlabel("penetration")
    ax.set_ylabel("capacity [veh/h]")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "capacity.png", dpi=110)
    plt.close(fig)
    made.append(
        ("capacity.png", "Capacity (largest mean downstream flow over the demand ladder) against penetration")
    )

    if "flow_density" in frame:
        top = table["penetration"].max()
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ok = frame[frame["status"] == "ok"]
        labels_of = np.array([variant_label(_row_variant(r)) for _, r in ok.iterrows()], dtype=object)
        for k, label in enumerate([BASELINE, *labels]):
            runs = ok[labels_of == label]
            if label != BASELINE:
                runs = runs[np.isclose(runs[PENETRATION_KEY].astype(float), top)]
            pts = [p for text in runs["flow_density"].dropna() for p in json.loads(text or "[]")]
            if pts:
                arr = np.asarray(pts)
                colour = "#6e6e6e" if label == BASELINE else _colour(plt, k - 1)
                ax.scatter(arr[:, 1], arr[:, 0], s=6, alpha=0.5, color=colour, label=label)
        ax.set_xlabel("density [veh/km, both lanes]")
        ax.set_ylabel("flow [veh/h]")
        ax.legend(fontsize=7, ncol=2, markerscale=2)
        fig.tight_layout()
        fig.savefig(out / "flow_density.png", dpi=110)
        plt.close(fig)
        made.append(
            (
                "flow_density.png",
                f"Flow against density at the counting loops downstream of the merge, 30 s points, "
                f"penetration {top:g} (SUMO's drivers: all)",
            )
        )
    return made


def _colour(plt, k: int):
    """The k-th of 20 distinct colours (matplotlib's default cycle repeats after 10)."""
    return plt.get_cmap("tab20")(k % 20)


def _row_variant(row) -> tuple:
    if row.get("control.controller") == BASELINE:
        return _baseline_variant()
    return tuple(_value(row, k) for k in VARIANT_KEYS)


def write_capacity_report(frame, out_dir, *, plots: bool = True) -> Path:
    """Write ``capacity.md`` (and ``capacity.png``, ``flow_density.png``) into ``out_dir``."""
    out = Path(out_dir)
    table = capacity_table(frame)
    made = _plots(frame, table, out) if plots else []
    path = out / "capacity.md"
    path.write_text(_markdown(frame, table, made), encoding="utf-8")
    table.assign(ramp_delay_s=table["ramp_delay_s"].map(json.dumps)).drop(columns=["variant"]).to_csv(
        out / "capacity.csv", index=False
    )
    return path
