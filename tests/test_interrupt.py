"""A run stopped from outside keeps what it did: SIGINT / SIGTERM finish the step and the outputs,
kill -9 leaves ``summary.json`` at ``"running"`` and the trajectory and estimate parts flushed so far
readable, a full disk ends the run with one line and keeps what was written."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

pytestmark = pytest.mark.sumo

CLI = Path(sys.executable).with_name("sumo-pcbf")


def _start(out: Path, *extra: str) -> subprocess.Popen:
    """A long run (1 h simulated) of the default scenario through the command line."""
    args = [str(CLI), "run", "--out", str(out), "--set", "simulation.duration_s=3600", *extra]
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_until_running(
    proc: subprocess.Popen, out: Path, timeout_s: float = 60.0, tables: tuple[str, ...] = ("trajectories",)
) -> None:
    """Until the run is inside its loop (it flushed a first part of each of ``tables``), then 3 s more."""
    deadline = time.monotonic() + timeout_s
    while not all(list((out / f"{name}.parts").glob("part-*.parquet")) for name in tables):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.1)
    time.sleep(3.0)


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_sigint_and_sigterm_stop_the_run_and_keep_its_outputs(tmp_path, sig, code):
    out = tmp_path / "run"
    proc = _start(out)
    _wait_until_running(proc, out)
    proc.send_signal(sig)
    _stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == code, stderr
    assert "Traceback" not in stderr and len(stderr.strip().splitlines()) == 1
    assert "interrupted by " + signal.Signals(sig).name in stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["signal"] == signal.Signals(sig).name
    assert summary["vehicle_steps"] > 0 and summary["collisions"] == 0
    traj = pd.read_parquet(out / "trajectories.parquet")
    assert len(traj) > 0 and traj.time_s.max() < 3600
    assert not (out / "trajectories.parts").exists()  # joined into one file
    assert (out / "estimates.parquet").exists()


def test_sigkill_leaves_running_status_and_readable_parts(tmp_path):
    out = tmp_path / "run"
    # Every leader is an estimation target too: estimates are updated often enough to be flushed.
    proc = _start(out, "--set", 'estimator.targets="all"')
    # The first estimate comes a few minutes into the run (194 s of simulated time on the default
    # scenario): wait for its part as well as the trajectories'.
    _wait_until_running(proc, out, tables=("trajectories", "estimates"))
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=60)
    assert json.loads((out / "summary.json").read_text())["status"] == "running"
    parts = pd.read_parquet(out / "trajectories.parts")
    assert len(parts) > 0 and {"time_s", "id", "speed_mps"} <= set(parts.columns)
    estimates = pd.read_parquet(out / "estimates.parts")
    assert len(estimates) > 0 and {"observer", "target", "converged", "alpha_1"} <= set(estimates.columns)
    assert estimates.time_s.max() <= parts.time_s.max() + 2.0


def test_a_full_disk_stops_the_run_with_one_line_and_keeps_what_was_written(tmp_path, monkeypatch, capsys):
    """The third Parquet write fails with ENOSPC: exit 1, one line, the parts written before it and
    ``summary.json`` (status failed, the reason) stay on disk."""
    import errno

    import pyarrow.parquet as pq

    from sumo_pcbf import cli, runner

    writes = []
    original = pq.write_table  # how a part goes to disk

    def write_table(table, path, *args, **kwargs):
        writes.append(path)
        if len(writes) >= 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return original(table, path, *args, **kwargs)

    monkeypatch.setattr(pq, "write_table", write_table)
    monkeypatch.setattr(runner, "FLUSH_EVERY_S", 0.0)  # flush every step
    out = tmp_path / "run"
    short = ["--set", "simulation.duration_s=20", "--set", "simulation.warmup_s=5"]
    code = cli.main(["run", "--out", str(out), *short])
    err = capsys.readouterr().err
    assert code == 1, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "No space left on device" in err and str(out) in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and "No space left on device" in summary["error"]
    # The two parts written before the failure, joined into the one file as at any end of a run.
    kept = pd.read_parquet(out / "trajectories.parquet")
    assert kept.time_s.nunique() == 2 and not (out / "trajectories.parts").exists()


def test_the_joined_files_do_not_depend_on_when_parts_were_flushed(tmp_path, monkeypatch):
    """Parts flushed as the wall clock says or at every step, joined from memory or read back from
    disk: the same run writes byte-identical trajectory and estimate files (their row groups are
    cut at fixed row counts, not where the flushes fell)."""
    from sumo_pcbf import runner

    short = ["simulation.duration_s=40", "simulation.warmup_s=5"]
    names = ("trajectories.parquet", "estimates.parquet")

    def files(folder: str) -> list[bytes]:
        runner.run(None, out_dir=tmp_path / folder, overrides=short, progress=False)
        return [(tmp_path / folder / name).read_bytes() for name in names]

    clock = files("clock")
    monkeypatch.setattr(runner, "FLUSH_EVERY_S", 0.0)  # a part per step
    assert files("steps_memory") == clock
    monkeypatch.setattr(runner, "KEEP_PART_ROWS", 0)  # the join reads every part back
    assert files("steps_disk") == clock
    monkeypatch.setattr(runner, "ROW_GROUP_ROWS", 1000)  # row groups cut inside and across parts
    monkeypatch.setattr(runner, "FLUSH_ROWS", 700)
    disk = files("groups_disk")
    monkeypatch.setattr(runner, "KEEP_PART_ROWS", 10**9)
    assert files("groups_memory") == disk != clock
    kept = pd.read_parquet(tmp_path / "groups_disk" / "trajectories.parquet")
    assert kept.equals(pd.read_parquet(tmp_path / "clock" / "trajectories.parquet")) and len(kept) > 1000


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write into a read-only folder")
def test_unwritable_out_exits_1_with_one_line(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    proc = subprocess.run([str(CLI), "run", "--out", str(locked / "run")], capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_out_that_is_a_file_exits_1_with_one_line(tmp_path):
    blocker = tmp_path / "blocker"
    blocker.write_text("not a folder")
    proc = subprocess.run([str(CLI), "run", "--out", str(blocker / "run")], capture_output=True, text=True)
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert "cannot write" in proc.stderr
