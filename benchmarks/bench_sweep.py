"""Benchmark of the sweep machinery: the same sweep on 1 and 2 local workers (and optionally on Dask).

Run: ``python benchmarks/bench_sweep.py [--workers 1 2] [--runs 8] [--duration 300] [--dask]``
(from a source checkout; the script finds the package itself).

What runs. A sweep of ``--runs`` runs of the shipped default scenario (``scenarios/onramp.toml``:
pcbf-adaptive, 50 % penetration, 2400 + 500 veh/h, 0.1 s steps, ``--duration`` s with a 60 s
warm-up, no trajectories), one point with seeds 1..runs, so that every run costs about the same and
the work divides evenly. Each worker count runs the whole sweep into a fresh folder (nothing is
resumed), one after the other, with :func:`sumo_pcbf.experiments.sweep.run_sweep`; every run is its
own process, as in any sweep. ``--dask`` adds the same sweep on a Dask ``LocalCluster`` with 2
single-threaded worker processes (needs ``pip install "sumo-pcbf[cluster]"``).

What is timed. The wall time of ``run_sweep`` (planning, every run's process start, the simulations,
the records and the results table). Printed per worker count: wall time, runs per minute, the
speed-up against the first worker count, the parallel efficiency (speed-up / workers), and the mean
wall time of one run's process (``run_wall_s``: interpreter start, imports, SUMO, the run), which
shows how much a run slows down when the cores are shared. The script also checks that every worker
count gives the same results (the runs' trajectory hashes).

The machine this was written on has 2 cores: 2 workers is the most that can pay, and the sweep's own
process (idle while it waits) and the OS share those cores with the runs.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from sumo_pcbf.experiments.sweep import run_sweep  # noqa: E402


def write_sweep(folder: Path, runs: int, duration: float) -> Path:
    path = folder / "bench.toml"
    base = (REPO / "scenarios" / "onramp.toml").as_posix()
    path.write_text(
        f"name = 'bench_sweep'\nbase = {json.dumps(base)}\nseeds = {runs}\n\n[set]\n"
        f'"simulation.duration_s" = {float(duration)}\n'
        '"simulation.warmup_s" = 60.0\n"output.trajectories" = false\n"output.sumo_outputs" = false\n'
    )
    return path


def measure(sweep: Path, out: Path, **kwargs) -> tuple[float, object]:
    t0 = time.perf_counter()
    frame = run_sweep(sweep, out, progress=False, **kwargs)
    wall = time.perf_counter() - t0
    if frame.attrs["executed"] != len(frame) or frame.attrs["failed"]:
        raise SystemExit(f"benchmark sweep did not run cleanly: {frame.attrs}")
    return wall, frame


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="worker counts (default 1 2)")
    parser.add_argument("--runs", type=int, default=8, help="runs in the sweep (default 8)")
    parser.add_argument(
        "--duration", type=float, default=300.0, help="simulated seconds per run (default 300)"
    )
    parser.add_argument("--dask", action="store_true", help="also run on a Dask LocalCluster with 2 workers")
    args = parser.parse_args()

    import os

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(
        f"bench_sweep: {args.runs} runs of the default scenario, {args.duration:g} s each; "
        f"{platform.processor() or platform.machine()}, {cores} cores, Python {platform.python_version()}"
    )
    results = []
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as tmp_name:
        tmp = Path(tmp_name)
        sweep = write_sweep(tmp, args.runs, args.duration)
        for workers in args.workers:
            wall, frame = measure(sweep, tmp / f"w{workers}", workers=workers)
            results.append((f"{workers} worker{'s' if workers > 1 else ''}", workers, wall, frame))
        if args.dask:
            from distributed import LocalCluster

            with LocalCluster(
                n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cluster:
                wall, frame = measure(sweep, tmp / "dask", scheduler=cluster.scheduler_address)
            results.append(("Dask LocalCluster, 2 workers", 2, wall, frame))

    first_wall = results[0][2]
    print(
        f"\n{'':30} {'wall [s]':>9} {'runs/min':>9} {'speed-up':>9} {'efficiency':>10} {'s/run process':>14}"
    )
    for name, workers, wall, frame in results:
        speedup = first_wall / wall
        per_run = float(frame["run_wall_s"].mean())
        print(
            f"{name:30} {wall:9.1f} {60 * len(frame) / wall:9.1f} {speedup:8.2f}x "
            f"{speedup / workers * results[0][1]:10.2f} {per_run:14.2f}"
        )
    hashes = [tuple(sorted(zip(f["run_id"], f["trajectory_sha256"], strict=True))) for *_, f in results]
    print(f"\nsame results on every worker count: {'yes' if len(set(hashes)) == 1 else 'NO'}")
    return 0 if len(set(hashes)) == 1 else 1


if __name__ == "__main__":
    sys.exit(main())
