"""P-CBF on the shipped real motorway networks, against SUMO alone.

Run: ``python benchmarks/real_networks.py [--out docs/real] [--seeds 1 2 3]
[--networks i210_pasadena i24_nashville] [--workers 2] [--from-csv]``.

For every network of ``networks/real/`` and seed this runs three ``sumo-pcbf run`` processes (libsumo
allows one simulation per process) on the network's own ``.sumocfg``, with a 60 s warm-up: SUMO alone
(``control.controller=sumo``, nobody taken over; penetration 0.5 only names the vehicles whose figures
are reported), and ``pcbf-adaptive`` at penetration 0.5 and 1.0. At most ``--workers`` run at once.

Each run writes into a temporary folder; kept are its ``summary.json`` (machine paths made relative)
and ``lane_standing.csv``, computed from the trajectories: per lane, the longest continuous standing
(speed < 0.1 m/s, on the same lane, in consecutive steps) of a controlled vehicle and of any vehicle,
measured as last minus first standing time, as the run's own ``max_standing_s`` is. Both go to
``OUT/runs/<network>/<controller>-<penetration>-seed<N>/``. Then ``OUT/results.csv`` (one row per
run) and ``OUT/table.md`` are written. ``--from-csv`` rebuilds ``table.md`` from those files without
running anything; the table is the same either way.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
NETWORKS = ("i210_pasadena", "i24_nashville")
RUNS = (("sumo", 0.5), ("pcbf-adaptive", 0.5), ("pcbf-adaptive", 1.0))
FIGURES = (
    "collisions",
    "safe_set_violations",
    "safe_set_violations_mixed",
    "unsafe_entry_pair_steps",
    "max_unsafe_entry_recovery_s",
    "red_light_violations",
    "emergency_stops",
    "infeasible_steps",
    "max_standing_s",
    "max_standing_s_sumo",
    "throughput_veh_per_h",
    "vehicles_inserted",
    "vehicles_arrived",
    "cavs_inserted",
    "teleports",
    "wall_time_s",
    "step_length_s",
    "duration_s",
    "warmup_s",
)
INFO = ("sumo_version", "throughput_counted_at")
STANDING_MPS = 0.1
STANDING_LIMIT_S = 60.0
SHARE_TARGET = {0.5: 85.0, 1.0: 75.0}  # [%] throughput and arrivals of SUMO alone, per penetration
ZERO_TARGETS = ("collisions", "safe_set_violations", "red_light_violations", "emergency_stops")
RUN_TIMEOUT_S = 1800


def run_name(controller: str, penetration: float, seed: int) -> str:
    """The run's folder name, e.g. ``pcbf-adaptive-0.5-seed1``."""
    return f"{controller}-{penetration}-seed{seed}"


def run_command(network: str, controller: str, penetration: float, seed: int, out: str) -> list[str]:
    """The ``sumo-pcbf run`` command line of one run (paths relative to the repository)."""
    return [
        "sumo-pcbf",
        "run",
        "--sumocfg",
        f"networks/real/{network}/{network}.sumocfg",
        "--seed",
        str(seed),
        "--set",
        "simulation.warmup_s=60",
        "--set",
        f"control.controller={controller}",
        "--set",
        f"control.penetration={penetration}",
        "--out",
        out,
    ]


def lane_standing(trajectories: pd.DataFrame, step_s: float) -> pd.DataFrame:
    """Per lane, the longest continuous standing of a controlled vehicle and of any vehicle [s].

    A standing spell is a run of one vehicle's consecutive steps below ``STANDING_MPS`` on one lane;
    its length is the last minus the first time of the spell. Lanes where nobody stood are left out.
    """
    t = trajectories[["time_s", "id", "controlled", "lane", "speed_mps"]].sort_values(["id", "time_s"])
    standing = t["speed_mps"] < STANDING_MPS
    prev = t.shift()
    goes_on = (
        standing
        & (standing.shift(fill_value=False))
        & (t["id"] == prev["id"])
        & (t["lane"] == prev["lane"])
        & ((t["time_s"] - prev["time_s"]) < 1.5 * step_s)
    )
    t = t.assign(spell=(~goes_on).cumsum())[standing]
    spells = t.groupby("spell").agg(
        lane=("lane", "first"), controlled=("controlled", "first"), t0=("time_s", "min"), t1=("time_s", "max")
    )
    spells["standing_s"] = spells["t1"] - spells["t0"]
    spells = spells[spells["standing_s"] > 0]
    out = pd.DataFrame(
        {
            "controlled_s": spells[spells["controlled"]].groupby("lane")["standing_s"].max(),
            "any_s": spells.groupby("lane")["standing_s"].max(),
        }
    )
    return out.fillna(0.0).rename_axis("lane").reset_index().sort_values("lane")


def execute(job: tuple[str, str, float, int], runs_dir: Path) -> dict:
    """Run one simulation in a temporary folder; keep its summary and lane standing; return its row."""
    network, controller, penetration, seed = job
    keep = runs_dir / network / run_name(controller, penetration, seed)
    row = {"network": network, "controller": controller, "penetration": penetration, "seed": seed}
    with tempfile.TemporaryDirectory() as tmp:
        cmd = run_command(network, controller, penetration, seed, tmp)
        cmd[0] = str(Path(sys.executable).parent / "sumo-pcbf")
        try:
            proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return {**row, "status": "failed", "error": f"no result within {RUN_TIMEOUT_S} s"}
        summary_path = Path(tmp) / "summary.json"
        if not summary_path.exists():
            return {**row, "status": "failed", "error": (proc.stderr or proc.stdout)[-2000:].strip()}
        text = summary_path.read_text().replace(f"{REPO.as_posix()}/", "").replace(tmp, "<out>")
        summary = json.loads(text)
        keep.mkdir(parents=True, exist_ok=True)
        (keep / "summary.json").write_text(text)
        traj = Path(tmp) / "trajectories.parquet"
        if traj.exists():
            lane_standing(pd.read_parquet(traj), summary["step_length_s"]).to_csv(
                keep / "lane_standing.csv", index=False, float_format="%.3f"
            )
    error = summary.get("error") or ("" if proc.returncode == 0 else proc.stderr[-2000:].strip())
    return {
        **row,
        "status": summary.get("status"),
        "error": error,
        **{k: summary.get(k) for k in FIGURES + INFO},
    }


def run_all(out: Path, networks: list[str], seeds: list[int], workers: int) -> pd.DataFrame:
    """Run every (network, run, seed) with at most ``workers`` at once; write and return results.csv."""
    jobs = [(n, c, p, s) for n in networks for s in seeds for c, p in RUNS]
    runs_dir = out / "runs"
    t0 = time.perf_counter()
    with ThreadPoolExecutor(max_workers=workers) as pool:
        rows = []
        for row in pool.map(lambda job: execute(job, runs_dir), jobs):
            print(
                f"{row['network']} {run_name(row['controller'], row['penetration'], row['seed'])}: "
                f"{row['status']} {row.get('wall_time_s') or ''} {row['error'] or ''}".rstrip(),
                flush=True,
            )
            rows.append(row)
    print(f"{len(jobs)} runs in {time.perf_counter() - t0:.0f} s", flush=True)
    results = pd.DataFrame(rows)
    results.to_csv(out / "results.csv", index=False)
    return results


def standing_excess(out: Path, network: str, penetration: float, seed: int) -> dict:
    """The longest controlled standing on a lane where SUMO alone (same network and seed) stood less.

    Over the lanes where the P-CBF run's longest controlled standing exceeds the SUMO-alone run's
    longest standing of any vehicle, the largest such controlled standing, its lane and the SUMO-alone
    figure there (0 s and no lane where there is no such lane).
    """
    folder = out / "runs" / network
    pcbf = pd.read_csv(folder / run_name("pcbf-adaptive", penetration, seed) / "lane_standing.csv")
    sumo = pd.read_csv(folder / run_name(*RUNS[0], seed) / "lane_standing.csv")
    lanes = pcbf[["lane", "controlled_s"]].merge(sumo[["lane", "any_s"]], on="lane", how="left").fillna(0.0)
    worse = lanes[lanes["controlled_s"] > lanes["any_s"]]
    if worse.empty:
        return {"excess_standing_s": 0.0, "excess_lane": "", "sumo_standing_s": 0.0}
    top = worse.loc[worse["controlled_s"].idxmax()]
    return {
        "excess_standing_s": top["controlled_s"],
        "excess_lane": top["lane"],
        "sumo_standing_s": top["any_s"],
    }


def compare(out: Path, results: pd.DataFrame) -> pd.DataFrame:
    """The P-CBF runs whose run and SUMO-alone run succeeded, with their shares of SUMO alone [%]."""
    ok = results[results["status"] == "ok"]
    is_sumo = ok["controller"] == RUNS[0][0]
    base = ok[is_sumo][["network", "seed", "throughput_veh_per_h", "vehicles_arrived"]]
    runs = ok[~is_sumo].merge(base, on=["network", "seed"], suffixes=("", "_sumo"))
    runs["throughput_pct"] = 100 * runs["throughput_veh_per_h"] / runs["throughput_veh_per_h_sumo"]
    runs["arrivals_pct"] = 100 * runs["vehicles_arrived"] / runs["vehicles_arrived_sumo"]
    excess = [standing_excess(out, r.network, r.penetration, r.seed) for r in runs.itertuples()]
    return pd.concat([runs, pd.DataFrame(excess, index=runs.index)], axis=1)


def missed_targets(run: pd.Series) -> list[str]:
    """The targets one compared P-CBF run misses."""
    missed = [k for k in ZERO_TARGETS if run[k] > 0]
    if run["excess_standing_s"] > STANDING_LIMIT_S:
        missed.append("standing")
    share = SHARE_TARGET[run["penetration"]]
    return missed + [k for k in ("throughput", "arrivals") if run[f"{k}_pct"] < share]


def span(values: pd.Series, fmt: str = "{:g}") -> str:
    """``min-max`` of the values (one number where they are equal)."""
    lo, hi = fmt.format(values.min()), fmt.format(values.max())
    return lo if lo == hi else f"{lo}-{hi}"


def markdown(frame: pd.DataFrame) -> str:
    """A markdown table of a data frame."""
    lines = ["| " + " | ".join(frame.columns) + " |", "|" + " --- |" * len(frame.columns)]
    return "\n".join(lines + ["| " + " | ".join(map(str, r)) + " |" for r in frame.itertuples(index=False)])


def verdict(group: pd.DataFrame, expected: int) -> str:
    """PASS when all ``expected`` seeds were compared and none misses a target, else what was missed."""
    missed = list(dict.fromkeys(m for _, r in group.iterrows() for m in missed_targets(r)))
    if len(group) < expected:
        missed.append(f"{expected - len(group)} of {expected} seeds not compared (failed run)")
    return "PASS" if not missed else "FAIL: " + ", ".join(missed)


def main_table(runs: pd.DataFrame, results: pd.DataFrame) -> pd.DataFrame:
    """One row per network and penetration, over the seeds."""
    rows = []
    for (network, pen), g in runs.groupby(["network", "penetration"]):
        seeds = results[
            (results["network"] == network)
            & (results["controller"] != RUNS[0][0])
            & (results["penetration"] == pen)
        ]["seed"].nunique()
        rows.append(
            {
                "network": network,
                "penetration": f"{pen:.1f}",
                "seeds": " ".join(map(str, sorted(g["seed"]))),
                **{k: span(g[k]) for k in (*ZERO_TARGETS, "unsafe_entry_pair_steps")},
                "standing beyond SUMO [s]": span(g["excess_standing_s"], "{:.1f}"),
                "throughput [% of SUMO]": span(g["throughput_pct"], "{:.1f}"),
                "arrivals [% of SUMO]": span(g["arrivals_pct"], "{:.1f}"),
                "targets": verdict(g, seeds),
            }
        )
    return pd.DataFrame(rows)


def per_run_table(runs: pd.DataFrame, results: pd.DataFrame) -> pd.DataFrame:
    """Per run (SUMO alone included): the figures behind the main table."""
    keys = ["network", "controller", "penetration", "seed"]
    extra = ["throughput_pct", "arrivals_pct", "excess_standing_s", "excess_lane", "sumo_standing_s"]
    m = results.merge(runs[keys + extra], on=keys, how="left")
    m = m.sort_values(["network", "seed", "controller", "penetration"], ascending=[True, True, False, True])

    def text(v: object, fmt: str = "{:g}") -> str:
        return "" if pd.isna(v) else fmt.format(v)

    def pair(a: str, b: str, fmt: str = "{:g}") -> list[str]:
        return [f"{text(x, fmt)} / {text(y, fmt)}" for x, y in zip(m[a], m[b], strict=True)]

    def with_pct(col: str, pct: str, fmt: str) -> list[str]:
        return [
            text(v, fmt) + ("" if pd.isna(p) else f" ({p:.1f} %)")
            for v, p in zip(m[col], m[pct], strict=True)
        ]

    excess = [
        "" if pd.isna(e) else f"{e:.1f}" + (f" ({lane}: {s:.1f})" if isinstance(lane, str) and lane else "")
        for e, lane, s in zip(m["excess_standing_s"], m["excess_lane"], m["sumo_standing_s"], strict=True)
    ]
    return pd.DataFrame(
        {
            "network": m["network"],
            "run": [
                run_name(c, p, s)
                for c, p, s in zip(m["controller"], m["penetration"], m["seed"], strict=True)
            ],
            "status": m["status"],
            "collisions": m["collisions"].map(text),
            "safe_set / mixed violations": pair("safe_set_violations", "safe_set_violations_mixed"),
            "red_light": m["red_light_violations"].map(text),
            "emergency_stops": m["emergency_stops"].map(text),
            "unsafe_entry_pair_steps": m["unsafe_entry_pair_steps"].map(text),
            "infeasible_steps": m["infeasible_steps"].map(text),
            "max standing controlled / SUMO-driven [s]": pair(
                "max_standing_s", "max_standing_s_sumo", "{:.1f}"
            ),
            "standing beyond SUMO [s] (lane: SUMO alone there)": excess,
            "throughput [veh/h]": with_pct("throughput_veh_per_h", "throughput_pct", "{:.0f}"),
            "arrived": with_pct("vehicles_arrived", "arrivals_pct", "{:g}"),
            "inserted": m["vehicles_inserted"].map(text),
            "teleports": m["teleports"].map(text),
        }
    )


def settings(results: pd.DataFrame, key: str) -> str:
    """The values of one simulation setting over the successful runs, e.g. ``0.4``."""
    values = sorted(results.loc[results["status"] == "ok", key].dropna().unique())
    return ", ".join(f"{v:g}" for v in values) if values else "unknown"


MAIN_CAPTION = """\
Each cell is the minimum-maximum over the seeds. *standing beyond SUMO*: for each lane L, c(L) is the
longest continuous standing (speed < 0.1 m/s, on lane L, in consecutive steps; last minus first standing
time) of a controlled vehicle in the P-CBF run, and s(L) the longest of any vehicle in the SUMO-alone run
of the same network and seed (0 where nobody stood); the figure is the largest c(L) over the lanes with
c(L) - s(L) > 0, and 0 where there is no such lane. *throughput* is `throughput_veh_per_h` (counted at:
{counted}, after the warm-up), *arrivals* is `vehicles_arrived` over the whole run, both as 100 x P-CBF
run / SUMO-alone run of the same seed. *targets*: PASS where every seed has 0 collisions, 0
safe_set_violations, 0 red_light_violations, 0 emergency_stops, standing beyond SUMO <= {limit:g} s, and
throughput and arrivals {shares}; otherwise the missed targets are listed."""

PER_RUN_CAPTION = """\
*safe_set / mixed*: pair-steps with h < 0 between two controlled vehicles / between a controlled and a
SUMO-driven one (in a SUMO-alone run: the vehicles designated at penetration {pen:g}, driven by SUMO).
*max standing*: the run's own `max_standing_s` / `max_standing_s_sumo`. *standing beyond SUMO*: as above,
with the lane and s(L) there. Percentages are of the SUMO-alone run of the same network and seed."""


def header(out: Path, results: pd.DataFrame) -> list[str]:
    """The settings of the runs and the commands that regenerate them and the table."""
    networks = sorted(results["network"].unique())
    seeds = " ".join(map(str, sorted(results["seed"].unique())))
    versions = ", ".join(sorted(results["sumo_version"].dropna().unique()))
    where = out.resolve().relative_to(REPO).as_posix() if out.resolve().is_relative_to(REPO) else out.name
    script = f"python benchmarks/real_networks.py --out {where}"
    one = " ".join(run_command("NETWORK", "CONTROLLER", "P", "N", "DIR"))
    return [
        "# P-CBF on the real motorway networks, against SUMO alone",
        "",
        f"Networks {', '.join(f'`{n}`' for n in networks)} (`networks/real/`), each run with its own "
        f"`.sumocfg`: {settings(results, 'step_length_s')} s steps, {settings(results, 'duration_s')} s "
        f"simulated, {settings(results, 'warmup_s')} s warm-up; seeds {seeds}; SUMO {versions}. Per network "
        "and seed: SUMO alone (`control.controller=sumo`, nobody taken over) and `pcbf-adaptive` at "
        "penetration 0.5 and 1.0.",
        "",
        f"Runs and this file: `{script} --seeds {seeds} --networks {' '.join(networks)} --workers 2`. "
        "This file alone, from the committed `results.csv` and `runs/*/*/lane_standing.csv`: "
        f"`{script} --from-csv`. One run: `{one}` (SUMO alone: CONTROLLER `sumo`, P {RUNS[0][1]}).",
        "",
    ]


def write_table(out: Path, results: pd.DataFrame) -> str:
    """Write ``OUT/table.md`` from results.csv's rows and the runs' lane standing files; return it."""
    runs = compare(out, results)
    table = main_table(runs, results)
    failed = results[results["status"] != "ok"]
    counted = ", ".join(sorted(results["throughput_counted_at"].dropna().unique())) or "unknown"
    shares = " / ".join(f">= {v:g} % at penetration {k:.1f}" for k, v in SHARE_TARGET.items())
    lines = [
        *header(out, results),
        markdown(table),
        "",
        MAIN_CAPTION.format(counted=counted, limit=STANDING_LIMIT_S, shares=shares),
        "",
        f"{int((table['targets'] == 'PASS').sum())} of {len(table)} network-penetration rows pass all "
        f"targets. {len(results) - len(failed)} of {len(results)} runs finished with status ok.",
        *(
            f"- failed: {r.network} {run_name(r.controller, r.penetration, r.seed)}: "
            + " ".join(str(r.error).split())
            for r in failed.itertuples()
        ),
        "",
        "## Per run",
        "",
        markdown(per_run_table(runs, results)),
        "",
        PER_RUN_CAPTION.format(pen=RUNS[0][1]),
        "",
    ]
    text = "\n".join(lines)
    (out / "table.md").write_text(text)
    return text


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "real", help="output folder (docs/real)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--networks", nargs="+", default=list(NETWORKS), choices=NETWORKS)
    parser.add_argument("--workers", type=int, default=2, help="runs at once (default 2)")
    parser.add_argument("--from-csv", action="store_true", help="rebuild table.md from OUT/results.csv only")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    if args.from_csv:
        results = pd.read_csv(args.out / "results.csv", keep_default_na=False, na_values=[""])
    else:
        results = run_all(args.out, args.networks, args.seeds, args.workers)
    print(write_table(args.out, results))


if __name__ == "__main__":
    main()
