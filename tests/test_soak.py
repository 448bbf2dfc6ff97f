"""Long and large: a 2-hour simulated run keeps its safety and bounded memory, and the shipped study's
sweep, with worker processes killed at random, ends with every run recorded exactly once.

Marked ``soak`` (about 4 minutes together on a 2-core machine); they run with the rest of the suite
(``-m "not soak"`` leaves them out).
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import pytest

from sumo_pcbf.experiments.sweep import RUNS_DIR, load_sweep, run_sweep

pytestmark = [pytest.mark.sumo, pytest.mark.soak, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[1]
CLI = Path(sys.executable).with_name("sumo-pcbf")
# Runs a command as its only child and prints that child's peak resident memory [KiB].
PEAK_RSS = (
    "import resource, subprocess, sys; code = subprocess.call(sys.argv[1:]); "
    "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(code)"
)


def _run_with_peak_rss(out: Path, *sets: str) -> tuple[dict, int]:
    args = [str(CLI), "run", "--out", str(out), "--require", "collisions==0"]
    args += ["--require", "safe_set_violations==0", "--require", "red_light_violations==0"]
    for text in sets:
        args += ["--set", text]
    proc = subprocess.run([sys.executable, "-c", PEAK_RSS, *args], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads((out / "summary.json").read_text()), int(proc.stdout.strip().splitlines()[-1])


def test_a_two_hour_run_keeps_its_safety_and_its_memory(tmp_path):
    """7200 s of the default scenario (trajectories on): 0 collisions and violations, the estimator's
    pairs of departed vehicles released, peak RSS within 1.5x of the 300 s run's."""
    long, long_rss = _run_with_peak_rss(tmp_path / "long", "simulation.duration_s=7200")
    short, short_rss = _run_with_peak_rss(tmp_path / "short")
    assert long["status"] == "ok" and long["vehicles_inserted"] > 20 * short["vehicles_inserted"]
    assert long["collisions"] == long["safe_set_violations"] == long["emergency_stops"] == 0
    assert long["estimator_pairs_released"] > 0
    assert long_rss <= 1.5 * short_rss, (long_rss, short_rss)


def _study_copy(tmp_path: Path) -> Path:
    """The shipped study (its grid, points and seeds) with 10 s runs after 2 s of warm-up."""
    study = REPO / "scenarios" / "studies" / "onramp_throughput.toml"
    data = tomllib.loads(study.read_text())
    lines = [f"base = {json.dumps(str((study.parent / data['base']).resolve()))}", f"seeds = {data['seeds']}"]
    lines += ['name = "study_soak"', "[set]"]
    fixed = {**data["set"], "simulation.duration_s": 10.0, "simulation.warmup_s": 2.0}
    lines += [f"{json.dumps(k)} = {json.dumps(v)}" for k, v in fixed.items()]
    lines += ["[grid]"] + [f"{json.dumps(k)} = {json.dumps(v)}" for k, v in data["grid"].items()]
    for point in data["points"]:
        lines += ["[[points]]"] + [f"{json.dumps(k)} = {json.dumps(v)}" for k, v in point.items()]
    path = tmp_path / "study_soak.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _kill_workers_at_random(stop: threading.Event, killed: list[int], seed: int = 7) -> None:
    """SIGKILL a running sweep worker (a child process running one run) now and then."""
    rng = random.Random(seed)
    me = os.getpid()
    while not stop.wait(rng.uniform(0.5, 2.0)):
        children = subprocess.run(["pgrep", "-P", str(me)], capture_output=True, text=True).stdout.split()
        workers = [int(pid) for pid in children if "sweep_worker" in _cmdline(int(pid))]
        if workers:
            pid = rng.choice(workers)
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                pass


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def test_the_shipped_study_with_workers_killed_at_random_ends_with_every_run_once(tmp_path):
    path = _study_copy(tmp_path)
    sweep = load_sweep(path)
    planned = [run.run_id for run in sweep.runs]
    # 180 runs; the 63 without takeover (sumo at any penetration, any controller at 0) are 9 simulations.
    assert len(sweep.entries) == 180 and len(planned) == len(set(planned)) == 117
    out = tmp_path / "out"
    stop, killed = threading.Event(), []
    killer = threading.Thread(target=_kill_workers_at_random, args=(stop, killed))
    killer.start()
    try:
        first = run_sweep(path, out, workers=2, progress=False)
    finally:
        stop.set()
        killer.join()
    assert killed, "no worker was killed: the test did not test anything"
    failed = first[first["status"] != "ok"]
    assert 0 < failed["run_id"].nunique() <= len(killed)
    assert failed["error"].str.contains("killed by signal SIGKILL").all()
    # Run again with the failures retried: only they run, and the sweep is complete.
    second = run_sweep(path, out, workers=2, progress=False, retry_failed=True)
    simulations_failed = failed["run_id"].nunique()
    assert second.attrs["executed"] == simulations_failed
    assert second.attrs["skipped"] == 117 - simulations_failed
    assert len(second) == 180 and sorted(second["run_id"].unique()) == sorted(planned)
    assert (second["status"] == "ok").all()
    records = sorted(p.stem for p in (out / RUNS_DIR).glob("*.json"))
    assert records == sorted(planned)  # one record per run, none twice
    assert (second["collisions"] == 0).all()


def test_a_sweep_stopped_by_sigterm_resumes_without_redoing_finished_runs(tmp_path):
    """A job scheduler's SIGTERM to the sweep: exit 143, the finished runs kept, the rest done on
    the next call and nothing twice."""
    path = _study_copy(tmp_path)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [str(CLI), "sweep", str(path), "--out", str(out), "--workers", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while len(list((out / RUNS_DIR).glob("*.json"))) < 4:
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "Traceback" not in err
    done = {p.name: p.read_bytes() for p in (out / RUNS_DIR).glob("*.json")}
    assert 4 <= len(done) < 117
    # Resume only a shard of it here, to keep the test short: finished runs are not run again.
    frame = run_sweep(path, out, workers=2, progress=False, shard="1/9")
    assert frame.attrs["executed"] + frame.attrs["skipped"] == frame["run_id"].nunique() == 13
    for name, content in done.items():
        assert (out / RUNS_DIR / name).read_bytes() == content
