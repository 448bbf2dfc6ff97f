"""The default run's wall time against an earlier commit, timed in alternation on one CPU.

    .venv/bin/python benchmarks/bench_default.py --baseline 4cd030e --pairs 16 --json docs/bench/default.json

Each pair runs the Quickstart's default run (``python -m sumo_pcbf.cli run --out DIR``: the shipped
default scenario, trajectories written) once from a ``git worktree`` of ``--baseline`` and once from
this checkout, one after the other, both pinned to the same CPU, so that whatever else the machine
does falls on both alike. Reported: each run's wall and CPU time, and the ratio (this checkout over
the baseline) as the median of the per-pair ratios with its quartiles, and as the ratio of the two
medians. The machine's noise is the spread of the per-pair ratios; a verdict holds only where the
quartiles do.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _timed_run(tree: Path, out: Path, cpu: int) -> tuple[float, float, int]:
    """Wall and CPU time [s] of one default run from ``tree``, and its vehicle-steps."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "sumo_pcbf.cli", "run", "--out", str(out)],
        cwd=tree,
        env=env,
        check=True,
        stdout=subprocess.DEVNULL,
        preexec_fn=lambda: os.sched_setaffinity(0, {cpu}),
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    steps = json.loads((out / "summary.json").read_text())["vehicle_steps"]
    return wall, cpu_s, int(steps)


def _checkout() -> str:
    """This checkout's commit, with ``+changes`` where the package differs from it."""
    git = ["git", "-C", str(REPO)]
    head = [*git, "rev-parse", "--short", "HEAD"]
    commit = subprocess.run(head, capture_output=True, text=True, check=True)
    changed = subprocess.run([*git, "status", "--porcelain", "sumo_pcbf"], capture_output=True, text=True)
    return commit.stdout.strip() + ("+changes" if changed.stdout.strip() else "")


def _ratios(base: list[float], now: list[float]) -> dict[str, float]:
    per_pair = [n / b for b, n in zip(base, now, strict=True)]
    q1, _, q3 = statistics.quantiles(per_pair, n=4) if len(per_pair) > 1 else per_pair * 3
    return {
        "median_of_pair_ratios": round(statistics.median(per_pair), 4),
        "pair_ratio_q1": round(q1, 4),
        "pair_ratio_q3": round(q3, 4),
        "ratio_of_medians": round(statistics.median(now) / statistics.median(base), 4),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", required=True, help="the commit to compare with (any git revision)")
    parser.add_argument("--pairs", type=int, default=8, help="alternating pairs of runs (default 8)")
    parser.add_argument("--cpu", type=int, default=max(os.sched_getaffinity(0)), help="the CPU to pin to")
    parser.add_argument("--json", type=Path, help="write the figures here")
    args = parser.parse_args(argv)
    if args.pairs < 1:
        parser.error("--pairs must be at least 1")
    checkout = _checkout()
    work = Path(tempfile.mkdtemp(prefix="bench_default_"))
    base_tree = work / "baseline"
    try:
        subprocess.run(
            ["git", "-C", str(REPO), "worktree", "add", "--detach", "-q", str(base_tree), args.baseline],
            check=True,
        )
        rev_parse = ["git", "-C", str(base_tree), "rev-parse", "--short", "HEAD"]
        commit = subprocess.run(rev_parse, check=True, capture_output=True, text=True).stdout.strip()
        runs: dict[str, list[tuple[float, float, int]]] = {"baseline": [], "now": []}
        for k in range(args.pairs):
            for name, tree in (("baseline", base_tree), ("now", REPO)):
                runs[name].append(_timed_run(tree, work / f"{name}_{k}", args.cpu))
                wall, cpu_s, _ = runs[name][-1]
                print(f"pair {k + 1}/{args.pairs} {name:8s} wall {wall:6.2f} s, cpu {cpu_s:6.2f} s")
    finally:
        subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(base_tree)], check=False)
        shutil.rmtree(work, ignore_errors=True)
    figures = {
        "baseline": commit,
        "checkout": checkout,
        "pairs": args.pairs,
        "machine": f"{platform.python_implementation()} {platform.python_version()}, "
        f"{os.cpu_count()} CPUs, {platform.machine()}; pinned to CPU {args.cpu}",
        "wall_s": {name: [round(r[0], 3) for r in rs] for name, rs in runs.items()},
        "cpu_s": {name: [round(r[1], 3) for r in rs] for name, rs in runs.items()},
        "vehicle_steps": {name: rs[0][2] for name, rs in runs.items()},
        "wall": _ratios([r[0] for r in runs["baseline"]], [r[0] for r in runs["now"]]),
        "cpu": _ratios([r[1] for r in runs["baseline"]], [r[1] for r in runs["now"]]),
    }
    w = figures["wall"]
    print(
        f"wall time, {checkout} / {commit}: median of {args.pairs} pair ratios "
        f"{w['median_of_pair_ratios']:.3f} (quartiles {w['pair_ratio_q1']:.3f}-{w['pair_ratio_q3']:.3f}), "
        f"ratio of medians {w['ratio_of_medians']:.3f}"
    )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(figures, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
