"""Every figure the README quotes, regenerated from the committed outputs under ``docs/``.

    .venv/bin/python docs/readme_figures.py            # rewrite the README's generated blocks
    .venv/bin/python docs/readme_figures.py --check    # exit 1 and name the blocks that differ

The README marks each generated block with ``<!-- figures: NAME -->`` ... ``<!-- /figures: NAME -->``;
``tests/test_readme_figures.py`` fails when a block and its source disagree. The sources, and the
commands that write them:

Each block, its source, and the command that writes the source:

- ``default-run``: ``docs/default/summary.json``, by ``docs/readme_figures.py --rerun-default``;
- ``real-networks``: ``docs/real/table.md``, by ``benchmarks/real_networks.py --out docs/real ...``;
- ``paper-claims``: ``docs/paper/paper.json``, by ``sumo-pcbf paper --out docs/paper``;
- ``study``: ``docs/study/points.csv``, by ``sumo-pcbf sweep scenarios/studies/onramp_throughput.toml
  --out DIR`` and ``sumo-pcbf report DIR`` (then copied into ``docs/study``);
- ``capacity``: ``docs/capacity/capacity.csv``, by ``sumo-pcbf sweep scenarios/studies/capacity.toml
  --out DIR`` and ``sumo-pcbf report DIR`` (then copied into ``docs/capacity``);
- ``brake-test``: ``docs/brake_test/results.parquet``, by ``sumo-pcbf sweep
  scenarios/studies/brake_test.toml --out DIR`` (then copied into ``docs/brake_test``);
- ``bench-core``: ``docs/bench/core.json``, by ``benchmarks/bench_core.py --json docs/bench/core.json``;
- ``bench-cosim``: ``docs/bench/cosim.json``, by ``benchmarks/bench_cosim.py --no-profile --json
  docs/bench/cosim.json``;
- ``bench-default``: ``docs/bench/default.json``, by ``benchmarks/bench_default.py --baseline 4cd030e
  --pairs 16 --json docs/bench/default.json``.
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"
DOCS = REPO / "docs"
BLOCK = re.compile(r"(<!-- figures: ([\w-]+) -->\n)(.*?)(<!-- /figures: \2 -->)", re.S)
# The default run's figures kept in docs/default/summary.json: what the terminal prints.
DEFAULT_KEYS = (
    "status", "scenario", "controller", "seed", "duration_s", "step_length_s", "r_safe_m",
    "vehicles_inserted", "cavs_inserted", "collisions", "safe_set_violations",
    "safe_set_violations_mixed", "unsafe_entry_pair_steps", "red_light_violations", "emergency_stops",
    "infeasible_steps", "interventions", "min_pair_distance_m", "throughput_veh_per_h",
    "mean_travel_time_s", "mean_time_loss_s", "trajectory_sha256",
)  # fmt: skip


def _load_json(path: Path) -> dict:
    return json.loads(path.read_text())


def default_run() -> list[str]:
    """The Quickstart's terminal output of the default run (without its wall time)."""
    sys.path.insert(0, str(REPO))
    from sumo_pcbf.cli import _summary_lines

    summary = {**_load_json(DOCS / "default" / "summary.json"), "wall_time_s": None}
    lines = ["scenario: scenarios/onramp.toml"]
    lines += [line for line in _summary_lines(summary) if "wall_time_s" not in line]
    return ["    " + line for line in lines]


def real_networks() -> list[str]:
    """The first table of ``docs/real/table.md`` (per network and penetration; the file goes on with
    every run)."""
    lines: list[str] = []
    for line in (DOCS / "real" / "table.md").read_text().splitlines():
        if line.startswith("|"):
            lines.append(line)
        elif lines:
            break
    return lines


def paper_claims() -> list[str]:
    """The paper's claims against ours, from ``docs/paper/paper.json``."""
    doc = _load_json(DOCS / "paper" / "paper.json")
    mark = {True: "holds", False: "differs", None: "-"}
    lines = ["| claim | paper | ours | |", "|---|---|---|---|"]
    for c in doc["claims"]:
        verdict = c.get("verdict") or mark[c["holds"]]
        shown = verdict if c["holds"] is not False else f"**{verdict}**"
        lines.append(f"| {c['claim']} | {c['paper']} | {c['ours']} | {shown} |")
    return lines


def _pct(x: float) -> str:
    return f"{x:+.1f} %".replace("+", "+" if x > 0 else "")


def study() -> list[str]:
    """Throughput and time loss of the shipped study at penetration 0.5 and 1.0, per demand."""
    import pandas as pd

    points = pd.read_csv(DOCS / "study" / "points.csv")
    pen, ctl = "control.penetration", "control.controller"
    total = len(points)
    runs = int(points["n_runs"].sum())
    collisions = int(points["collisions"].sum())
    violations = int(points["safe_set_violations"].sum() + points["safe_set_violations_mixed"].sum())
    teleports = int(points["teleports"].sum())
    lines = []
    if collisions == violations == teleports == 0:
        lines.append(
            "**No collision, no safe-set violation (between controlled vehicles or mixed) and no "
            f"teleport in any of the {runs} runs ({total} points).**"
        )
    else:
        lines.append(
            f"Over {runs} runs ({total} points): {collisions} collisions, {violations} safe-set violation "
            f"pair-steps, {teleports} teleports (see docs/study/report.md)."
        )
    lines += [
        "Throughput (veh/h, mean of the seeds, change against `sumo`) and mean time loss:",
        "",
        "| demand | controller | penetration 0.5 | penetration 1.0 |",
        "|---|---|---|---|",
    ]
    for demand, group in points.groupby("demand_veh_per_h", sort=True):
        base = group[group[ctl] == "sumo"].iloc[0]
        first = True
        for controller in [c for c in ("cbf", "pcbf", "pcbf-adaptive") if c in set(group[ctl])]:
            cells = []
            for p in (0.5, 1.0):
                row = group[(group[ctl] == controller) & (group[pen] == p)]
                if not len(row):
                    cells.append("-")
                    continue
                r = row.iloc[0]
                change = _pct(r["throughput_vs_sumo_pct"])
                cells.append(f"{r['throughput_mean']:.0f} ({change}), {r['time_loss_mean']:.1f} s")
            head = (
                f"{demand:.0f} veh/h (sumo: {base['throughput_mean']:.0f}, {base['time_loss_mean']:.1f} s)"
                if first
                else ""
            )
            lines.append(f"| {head} | {controller} | {cells[0]} | {cells[1]} |")
            first = False
    full = points[(points[pen] == 1.0) & (points[ctl] != "sumo")]
    if len(full):
        best = full.loc[full.groupby("demand_veh_per_h")["time_loss_mean"].idxmin()]
        lines += [
            "",
            "At penetration 1.0 the controller with the lowest mean time loss: "
            + ", ".join(f"{r[ctl]} at {r['demand_veh_per_h']:.0f} veh/h" for _, r in best.iterrows())
            + ".",
        ]
    return lines


def bench_core() -> list[str]:
    doc = _load_json(DOCS / "bench" / "core.json")
    lines = [
        f"({doc['machine']}; us per vehicle-step, median)",
        "",
        "| N | rows | exact | estimator, learning | estimator, converged "
        "| exact + est. (learning / converged) | OSQP | OSQP / exact |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in doc["sizes"]:
        lines.append(
            f"| {r['n']} | {r['rows']:.2f} | {r['exact']:.2f} | {r['est_learning']:.2f} | "
            f"{r['est_converged']:.2f} | {r['exact'] + r['est_learning']:.2f} / "
            f"{r['exact'] + r['est_converged']:.2f} | {r['osqp']:.1f} | {r['osqp'] / r['exact']:.0f} |"
        )
    at = next((r for r in doc["sizes"] if r["n"] == 1000), None)
    if at is not None:
        learning, converged = at["exact"] + at["est_learning"], at["exact"] + at["est_converged"]
        verdict = {True: "met", False: "**not met**"}
        lines += [
            "",
            f"Target: the exact filter plus the estimator at most 0.5 us per vehicle-step at N = 1000: "
            f"{verdict[learning <= 0.5]} while the pairs learn ({learning:.2f} us), "
            f"{verdict[converged <= 0.5]} once they converged ({converged:.2f} us).",
        ]
    return lines


def bench_default() -> list[str]:
    doc = _load_json(DOCS / "bench" / "default.json")
    base, now, wall = doc["baseline"], doc["checkout"], doc["wall"]

    def median(name: str, key: str) -> str:
        return f"{statistics.median(doc[key][name]):.2f}"

    if wall["pair_ratio_q3"] <= 1.10:
        verdict = "met"
    elif wall["pair_ratio_q1"] > 1.10:
        verdict = "**not met**"
    else:
        verdict = "**not shown**: the quartiles of the pair ratios straddle 1.10"
    return [
        f"({doc['machine']}; {doc['pairs']} pairs of default runs, {base}'s and {now}'s one after the other)",
        "",
        f"| | {base} | {now} |",
        "|---|---:|---:|",
        f"| wall [s], median | {median('baseline', 'wall_s')} | {median('now', 'wall_s')} |",
        f"| CPU [s], median | {median('baseline', 'cpu_s')} | {median('now', 'cpu_s')} |",
        f"| vehicle-steps | {doc['vehicle_steps']['baseline']} | {doc['vehicle_steps']['now']} |",
        "",
        f"Target: the default run within 10 % of the wall time of {base}: {verdict} (per pair, "
        f"{now} / {base}: median {wall['median_of_pair_ratios']:.3f}, quartiles "
        f"{wall['pair_ratio_q1']:.3f}-{wall['pair_ratio_q3']:.3f}; ratio of the medians "
        f"{wall['ratio_of_medians']:.3f}).",
    ]


def bench_cosim() -> list[str]:
    doc = _load_json(DOCS / "bench" / "cosim.json")
    paired = doc.get("pair_chunk") or 0
    how = (
        f"each run timed in alternation with a plain SUMO run, {paired} steps at a time"
        + (", both on one CPU" if doc.get("one_cpu") else "")
        + ", and its ratio taken to that run (the plain column: the one beside the estimator-on run)"
        if paired
        else "one run after the other"
    )
    lines = [
        f"({doc['machine']}; {doc['steps']} timed steps of {doc['step_s']} s, {how}; ms per step, wall "
        "(CPU); vehicles: mean count over the window)",
        "",
        "| vehicles | plain SUMO | plain SUMO + the controller's reads | ratio "
        "| P-CBF, estimator on | ratio | P-CBF, estimator off | ratio |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for size in doc["sizes"]:
        runs = size["runs"]
        cells = []
        plain0 = runs.get("plain@pcbf", runs["plain"])
        cells.append(f"{plain0['n_mean']:.0f}")
        cells.append(f"{plain0['ms_mean']:.2f} ({plain0['cpu_ms']:.2f})")
        for variant in ("reads", "pcbf", "pcbf-noest"):
            r, plain = runs.get(variant), runs.get(f"plain@{variant}", runs["plain"])
            if r is None or "error" in r:
                cells += ["-", "-"]
                continue
            cells.append(f"{r['ms_mean']:.2f} ({r['cpu_ms']:.2f})")
            cells.append(f"{r['ms_mean'] / plain['ms_mean']:.2f}x ({r['cpu_ms'] / plain['cpu_ms']:.2f}x)")
        lines.append("| " + " | ".join(cells) + " |")
    last = doc["sizes"][-1]["runs"]
    r, plain = last.get("pcbf"), last.get("plain@pcbf", last.get("plain"))
    if r is not None and "error" not in r and plain is not None:
        wall, cpu = r["ms_mean"] / plain["ms_mean"], r["cpu_ms"] / plain["cpu_ms"]
        target = doc["target_ratio"]
        state = "met" if max(wall, cpu) <= target else "**not met**"
        lines += [
            "",
            f"Target: P-CBF with the estimator at most {target}x plain SUMO at {doc['sizes'][-1]['size']} "
            f"vehicles, wall and CPU: {state} ({wall:.2f}x wall, {cpu:.2f}x CPU; inside SUMO's step "
            f"{r['sumo_ms']:.2f} ms against {plain['sumo_ms']:.2f} ms plain).",
        ]
    return lines


def capacity() -> list[str]:
    """Capacity per controller variant against penetration, from the capacity study."""
    import pandas as pd

    table = pd.read_csv(DOCS / "capacity" / "capacity.csv")
    pens = sorted(table["penetration"].unique())
    base = table[table["label"] == "sumo"]["capacity_veh_per_h"].iloc[0]
    lines = [
        f"Capacity (veh/h: the largest mean downstream flow over the demand ladder; SUMO's drivers "
        f"{base:.0f}), and collisions / safe-set violations over all runs at the highest penetration:",
        "",
        "| variant | "
        + " | ".join(f"penetration {p:g}" for p in pens if p > 0)
        + " | collisions, violations |",
        "|---|" + "---|" * (len([p for p in pens if p > 0]) + 1),
    ]
    for label, group in table[table["label"] != "sumo"].groupby("label", sort=True):
        cells = []
        for p in pens:
            if p == 0:
                continue
            row = group[group["penetration"] == p]
            if not len(row):
                cells.append("-")
                continue
            cap = row["capacity_veh_per_h"].iloc[0]
            cells.append(f"{cap:.0f} ({_pct(100.0 * (cap / base - 1.0))})")
        top = group[group["penetration"] == group["penetration"].max()].iloc[0]
        lines.append(
            f"| {label} | "
            + " | ".join(cells)
            + f" | {int(top['collisions'])}, {int(top['safe_set_violations'])} |"
        )
    return lines


def brake_test() -> list[str]:
    """Per barrier and time gap: collisions, violations and forward invariance in the brake test."""
    import pandas as pd

    runs = pd.read_parquet(DOCS / "brake_test" / "results.parquet")
    runs = runs[runs["status"] == "ok"]
    lines = [
        "| barrier | time gap | runs | hard-braking events | collisions | safe-set violations | "
        "forward invariance (worst run) | emergency brakings | infeasible steps |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for (barrier, gap), g in runs.groupby(["control.barrier", "nominal.time_gap_s"], sort=True):
        lines.append(
            f"| {barrier} | {gap:g} s | {len(g)} | {int(g['disturbance_events'].sum())} | "
            f"{int(g['collisions'].sum())} | {int(g['safe_set_violations'].sum())} | "
            f"{g['forward_invariance_rate'].min():.6f} | {int(g['emergency_brakings'].sum())} | "
            f"{int(g['infeasible_steps'].sum())} |"
        )
    return lines


GENERATORS = {
    "default-run": default_run,
    "real-networks": real_networks,
    "paper-claims": paper_claims,
    "study": study,
    "capacity": capacity,
    "brake-test": brake_test,
    "bench-core": bench_core,
    "bench-cosim": bench_cosim,
    "bench-default": bench_default,
}


def render(text: str) -> tuple[str, list[str]]:
    """The README with every generated block rewritten, and the names of the blocks that changed."""
    changed: list[str] = []

    def replace(m: re.Match) -> str:
        name = m.group(2)
        if name not in GENERATORS:
            raise SystemExit(f"README.md: unknown generated block {name!r}")
        body = "\n".join(GENERATORS[name]()) + "\n"
        if body != m.group(3):
            changed.append(name)
        return m.group(1) + body + m.group(4)

    return BLOCK.sub(replace, text), changed


def rerun_default() -> None:
    """Run the default scenario and keep its printed figures in docs/default/summary.json."""
    import tempfile

    sys.path.insert(0, str(REPO))
    from sumo_pcbf.runner import run

    with tempfile.TemporaryDirectory() as tmp:
        summary = run(None, out_dir=tmp, progress=False).summary
    kept = {k: summary[k] for k in DEFAULT_KEYS}
    path = DOCS / "default" / "summary.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(kept, indent=1) + "\n")
    print(f"wrote {path.relative_to(REPO)}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 if a block is stale")
    parser.add_argument("--rerun-default", action="store_true", help="rerun the default scenario first")
    args = parser.parse_args(argv)
    if args.rerun_default:
        rerun_default()
    text = README.read_text()
    new, changed = render(text)
    found = {m.group(2) for m in BLOCK.finditer(text)}
    missing = sorted(set(GENERATORS) - found)
    if missing:
        print(f"README.md: no generated block for {', '.join(missing)}", file=sys.stderr)
        return 1
    if args.check:
        if changed:
            stale = ", ".join(changed)
            print(f"README.md: stale blocks {stale}: run docs/readme_figures.py", file=sys.stderr)
            return 1
        print(f"README.md: {len(found)} generated blocks agree with docs/")
        return 0
    README.write_text(new)
    names = ", ".join(changed) or "none"
    print(f"README.md: {len(changed)} of {len(found)} generated blocks rewritten ({names})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
