"""Sweeps: the sweep file and its plan, shards, failures, resuming after a kill, Dask, the report."""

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

from sumo_pcbf import cli
from sumo_pcbf.errors import ScenarioError
from sumo_pcbf.experiments.study_report import summarize_points, write_report
from sumo_pcbf.experiments.sweep import (
    RESULTS_FILE,
    RUNS_DIR,
    load_sweep,
    parse_shard,
    run_sweep,
    select_shard,
)

REPO = Path(__file__).resolve().parents[1]
BASE = (REPO / "scenarios" / "onramp.toml").as_posix()
# Very short runs: 20 s of traffic, no trajectories, no SUMO outputs but the tripinfo.
SHORT = """
[set]
"simulation.duration_s" = 20.0
"simulation.warmup_s" = 5.0
"output.trajectories" = false
"output.sumo_outputs" = false
"""


def sweep_file(
    tmp_path: Path, top: str = "", body: str = "", name: str = "s.toml", short: bool = True
) -> Path:
    path = tmp_path / name
    path.write_text(f"base = {json.dumps(BASE)}\n{top}\n{SHORT if short else ''}\n{body}\n")
    return path


def records(out: Path) -> dict[str, tuple[int, bytes]]:
    """run file name -> (mtime in ns, content)."""
    return {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in sorted((out / RUNS_DIR).glob("*.json"))}


def sweep_main(argv: list[str]) -> int:
    """``sumo-pcbf sweep ARGS``."""
    return cli.main(["sweep", *argv])


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    return lines[0]


# --- The sweep file and its plan (no SUMO) ----------------------------------------------------------
GRID = """
[grid]
"control.penetration" = [0.5, 1.0]
control.controller = ["cbf", "pcbf-adaptive"]

[[points]]
"demand.flows.0.vehs_per_hour" = 2000.0
"demand.flows.1.vehs_per_hour" = 300.0

[[points]]
demand.flows.0.vehs_per_hour = 3000.0
demand.flows.1.vehs_per_hour = 500.0
"""


def test_plan_is_points_x_grid_x_seeds_with_stable_ids(tmp_path):
    sweep = load_sweep(sweep_file(tmp_path, "seeds = 3", GRID))
    assert len(sweep.runs) == 2 * 2 * 2 * 3 and sweep.n_points == 8
    assert sweep.param_keys == (
        "control.penetration",
        "control.controller",
        "demand.flows.0.vehs_per_hour",
        "demand.flows.1.vehs_per_hour",
    )
    first = sweep.runs[0]
    assert first.params == {
        "control.penetration": 0.5,
        "control.controller": "cbf",
        "demand.flows.0.vehs_per_hour": 2000.0,
        "demand.flows.1.vehs_per_hour": 300.0,
    }
    assert [r.seed for r in sweep.runs[:3]] == [1, 2, 3] and {r.point for r in sweep.runs[:3]} == {0}
    assert sweep.runs[-1].params["demand.flows.0.vehs_per_hour"] == 3000.0
    assert {r.demand_veh_per_h for r in sweep.runs} == {2300.0, 3500.0}
    assert len({r.run_id for r in sweep.runs}) == len(sweep.runs)
    assert [r.index for r in sweep.runs] == list(range(len(sweep.runs)))
    # The id is the run's scenario: the same from another folder, changed by any value.
    other = tmp_path / "elsewhere"
    other.mkdir()
    assert [r.run_id for r in load_sweep(sweep_file(other, "seeds = 3", GRID)).runs] == [
        r.run_id for r in sweep.runs
    ]
    changed = load_sweep(sweep_file(other, "seeds = 3", GRID.replace("3000.0", "3100.0")))
    assert [r.run_id for r in changed.runs][:12] == [r.run_id for r in sweep.runs][:12]
    assert not {r.run_id for r in changed.runs[12:]} & {r.run_id for r in sweep.runs}


def test_without_seeds_each_point_runs_once_with_the_base_seed(tmp_path):
    sweep = load_sweep(sweep_file(tmp_path, "", '[grid]\n"control.penetration" = [0.0, 1.0]'))
    assert [r.seed for r in sweep.runs] == [42, 42]
    explicit = load_sweep(sweep_file(tmp_path, "seeds = [7, 9]", '[grid]\n"control.penetration" = [0.0]'))
    assert [r.seed for r in explicit.runs] == [7, 9]


@pytest.mark.parametrize(
    ("top", "body", "key", "words"),
    [
        ("seed = 3", "", "seed", "did you mean 'seeds'"),
        ("seeds = 0", "", "seeds", "[1, 100000]"),
        ("seeds = [1, 1]", "", "seeds", "duplicate"),
        ("timeout_s = -1", "", "timeout_s", "> 0"),
        ("", '[grid]\n"control.penetration" = 0.5', "grid.control.penetration", "list of values"),
        ("", '[grid]\n"control.penetration" = []', "grid.control.penetration", "empty"),
        ("", '[grid]\n"control.penetration" = [0.5, 0.5]', "grid.control.penetration", "duplicate"),
        ("", '[grid]\n"control.penetration" = [0.5, 1.5]', "grid.control.penetration", "[0, 1]"),
        ("", '[grid]\n"control.penetraton" = [0.5]', "grid.control.penetraton", "did you mean 'penetration'"),
        ("", '[grid]\n"control.controller" = ["cbf", "pcbf2"]', "grid.control.controller", "must be one of"),
        ("", '[grid]\n"simulation.seed" = [1, 2]', "grid.simulation.seed", "seeds"),
        ("", '[grid]\n"simulation.duration_s" = [30.0]', "grid.simulation.duration_s", "also in [set]"),
        ("", '[grid]\n"control.styles.0.alpha" = [[0.2], [-1.0]]', "grid.control.styles.0.alpha", "negative"),
        (
            "",
            '[[points]]\n"demand.route_file" = "missing.rou.xml"',
            "points[0].demand.route_file",
            "not found",
        ),
        ("", '[[points]]\n"control.penetration" = 2.0', "points[0].control.penetration", "[0, 1]"),
    ],
)
def test_a_bad_sweep_file_is_one_line_naming_file_and_key_and_runs_nothing(
    tmp_path, capsys, top, body, key, words
):
    path = sweep_file(tmp_path, top, body)
    out = tmp_path / "out"
    assert sweep_main([str(path), "--out", str(out)]) == 2
    line = one_line_error(capsys)
    assert f"{path}: {key}: " in line, line
    assert words in line, line
    assert not out.exists()
    with pytest.raises(ScenarioError) as info:
        run_sweep(path, out)
    assert info.value.key == key and info.value.file == path


def test_bad_files_and_arguments_exit_2(tmp_path, capsys):
    assert sweep_main([str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")]) == 2
    assert "sweep file not found" in one_line_error(capsys)
    (tmp_path / "broken.toml").write_text("[grid\n")
    assert sweep_main([str(tmp_path / "broken.toml"), "--dry-run"]) == 2
    assert "invalid TOML" in one_line_error(capsys)
    (tmp_path / "nobase.toml").write_text('base = "nowhere.toml"\n')
    assert sweep_main([str(tmp_path / "nobase.toml"), "--dry-run"]) == 2
    assert "base: base scenario not found" in one_line_error(capsys)
    path = sweep_file(tmp_path)
    for args, words in (
        (["--shard", "3/2"], "--shard"),
        (["--shard", "x"], "--shard"),
        (["--workers", "0"], "--workers"),
        (["--workers", "2", "--scheduler", "tcp://localhost:1"], "--workers"),
    ):
        assert sweep_main([str(path), "--out", str(tmp_path / "o"), *args]) == 2
        assert words in one_line_error(capsys)
    assert sweep_main([str(path), "--dry-run"]) == 0
    assert "1 points x 1 seeds = 1 runs" in capsys.readouterr().out


def test_shards_cover_the_sweep_exactly_once(tmp_path):
    sweep = load_sweep(sweep_file(tmp_path, "seeds = 3", GRID))
    everything = [r.run_id for r in sweep.runs]
    for n in range(1, 8):
        shards = [select_shard(sweep.runs, f"{i}/{n}") for i in range(1, n + 1)]
        ids = [r.run_id for shard in shards for r in shard]
        assert sorted(ids) == sorted(everything), n  # each run once, none missing
        assert max(map(len, shards)) - min(map(len, shards)) <= 1
    assert select_shard(sweep.runs, None) == list(sweep.runs)
    assert parse_shard("2/5") == (2, 5) and parse_shard((1, 1)) == (1, 1)
    for bad in ("0/3", "4/3", "1/0", "1-3", "a/b"):
        with pytest.raises(ScenarioError, match="--shard"):
            parse_shard(bad)


def test_runs_without_takeover_are_one_simulation(tmp_path):
    """controller sumo at any penetration and any controller at penetration 0 share one run id per
    seed (whatever the controller's settings); controlled runs stay apart."""
    grid = '[grid]\n"control.penetration" = [0.0, 0.5]\ncontrol.controller = ["sumo", "cbf", "pcbf"]'
    sweep = load_sweep(sweep_file(tmp_path, "seeds = 2", grid + '\n"control.cbf_gamma" = [0.2, 0.7]'))
    assert len(sweep.entries) == 2 * 3 * 2 * 2 and sweep.n_points == 12
    by_key = {}
    for e in sweep.entries:
        takes_over = e.params["control.controller"] != "sumo" and e.params["control.penetration"] > 0
        key = (e.seed, "none") if not takes_over else (e.seed, *sorted(e.params.items()))
        by_key.setdefault(key, set()).add(e.run_id)
    assert all(len(ids) == 1 for ids in by_key.values())
    assert len(sweep.runs) == len(by_key) == 2 * (1 + 2 * 2)  # per seed: the shared one, cbf x2, pcbf x2
    assert sweep.n_shared == len(sweep.entries) - len(sweep.runs)
    assert [r.run_id for r in sweep.runs] == list(dict.fromkeys(e.run_id for e in sweep.entries))


# --- Running (real SUMO, very short runs) ---------------------------------------------------------------
@pytest.mark.sumo
def test_a_shared_simulation_runs_once_and_stands_for_all_its_runs(tmp_path, capsys):
    path = sweep_file(
        tmp_path,
        "seeds = 1",
        '[grid]\n"control.penetration" = [0.0, 0.5]\ncontrol.controller = ["sumo", "cbf"]',
    )
    out = tmp_path / "out"
    frame = run_sweep(path, out, workers=2, progress=False)
    assert len(frame) == 4 and frame.attrs["executed"] == 2 and (frame["status"] == "ok").all()
    assert frame["run_id"].nunique() == 2 and len(records(out)) == 2
    shared = frame[~((frame["control.controller"] == "cbf") & (frame["control.penetration"] == 0.5))]
    assert len(shared) == 3 and shared["trajectory_sha256"].nunique() == 1
    # The premise: SUMO's own run at penetration 0.5 is the very simulation of cbf at penetration 0.
    from sumo_pcbf.runner import run

    short = ["simulation.duration_s=20", "simulation.warmup_s=5", "output.trajectories=false"]
    a = run(BASE, seed=1, overrides=[*short, 'control.controller="sumo"', "control.penetration=0.5"])
    b = run(BASE, seed=1, overrides=[*short, 'control.controller="cbf"', "control.penetration=0.0"])
    assert a.summary["trajectory_sha256"] == b.summary["trajectory_sha256"]
    assert a.summary["trajectory_sha256"] == shared["trajectory_sha256"].iloc[0]
    write_report(out, plots=False)
    report = " ".join((out / "report.md").read_text().split())
    assert "2 of the 4 runs are the same simulation as another run" in report
    assert cli.main(["sweep", str(path), "--dry-run"]) == 0
    assert "4 runs, 2 simulations" in capsys.readouterr().out


@pytest.mark.sumo
def test_shards_run_into_one_folder_and_together_make_the_sweep(tmp_path):
    path = sweep_file(
        tmp_path, "seeds = 2", '[grid]\n"control.penetration" = [0.5, 1.0]\n"control.controller" = ["cbf"]'
    )
    out = tmp_path / "out"
    one = run_sweep(path, out, workers=2, shard="1/2", progress=False)
    two = run_sweep(path, out, workers=2, shard="2/2", progress=False)
    assert len(one) == len(two) == 2 and one.attrs["executed"] == two.attrs["executed"] == 2
    assert not set(one["run_id"]) & set(two["run_id"])
    results = pd.read_parquet(out / RESULTS_FILE)
    assert sorted(results["run_id"]) == sorted([*one["run_id"], *two["run_id"]])
    assert sorted(results["run_id"]) == sorted(r.run_id for r in load_sweep(path).runs)
    assert (results["status"] == "ok").all()
    assert len(records(out)) == 4


@pytest.mark.sumo
def test_a_failing_run_is_recorded_and_the_sweep_completes(tmp_path):
    # The second point's route file names an edge the network does not have: SUMO fails at start.
    (tmp_path / "bad.rou.xml").write_text(
        '<routes>\n  <route id="r" edges="main_in nowhere main_out"/>\n'
        '  <flow id="f" route="r" begin="0" end="20" vehsPerHour="900"/>\n</routes>\n'
    )
    body = (
        '[grid]\n"control.controller" = ["sumo"]\n'
        "[[points]]\n"
        '[[points]]\n"demand.route_file" = "bad.rou.xml"\n"demand.flows" = []\n'
    )
    path = sweep_file(tmp_path, "", body)
    out = tmp_path / "out"
    frame = run_sweep(path, out, workers=2, progress=False)
    assert list(frame["status"]) == ["ok", "failed"]
    assert frame.attrs["failed"] == 1 and frame.attrs["executed"] == 2
    failed = frame.iloc[1]
    assert "nowhere" in failed["error"] and "SUMO did not start" in failed["error"]
    assert failed["demand.route_file"] == "bad.rou.xml"
    record = json.loads((out / RUNS_DIR / f"{failed['run_id']}.json").read_text())
    assert record["status"] == "failed" and "nowhere" in record["error"]
    assert any(s.startswith("demand.route_file=") for s in record["set"])
    assert frame.iloc[0]["vehicles_inserted"] > 0
    # A recorded failure is a result: a rerun does nothing, unless asked to retry.
    before = records(out)
    again = run_sweep(path, out, progress=False)
    assert again.attrs["executed"] == 0 and records(out) == before
    retried = run_sweep(path, out, progress=False, retry_failed=True)
    assert retried.attrs["executed"] == 1 and list(retried["status"]) == ["ok", "failed"]


@pytest.mark.sumo
def test_a_run_past_its_time_limit_is_killed_and_recorded_and_only_workers_load_sumo(tmp_path):
    path = sweep_file(tmp_path, "timeout_s = 0.2", '[[points]]\n"control.controller" = "sumo"\n[[points]]')
    frame = run_sweep(path, tmp_path / "out", progress=False)
    assert list(frame["status"]) == ["failed", "failed"]
    assert "timed out after 0.2 s" in frame.iloc[0]["error"]
    # The sweep's own process never imports SUMO (libsumo allows one simulation per process).
    script = (
        "import sys\n"
        "from sumo_pcbf.experiments.sweep import run_sweep\n"
        f"frame = run_sweep({str(path)!r}, {str(tmp_path / 'fresh')!r}, workers=2, progress=False,"
        " retry_failed=True)\n"
        "print(sorted(m for m in ('libsumo', 'traci', 'sumolib') if m in sys.modules), len(frame))\n"
    )
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    )
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["[]", "2"], done.stdout + done.stderr


@pytest.mark.sumo
def test_a_killed_sweep_resumes_without_redoing_finished_runs(tmp_path):
    path = sweep_file(tmp_path, "seeds = 6", '[grid]\n"control.controller" = ["sumo"]')
    out = tmp_path / "out"
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    )
    # Its own session: killing the group takes the sweep and its running worker (a job killed hard).
    proc = subprocess.Popen(
        [sys.executable, "-m", "sumo_pcbf", "sweep", str(path), "--out", str(out), "--workers", "1"],
        env=env,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        deadline = time.monotonic() + 120
        while len(list((out / RUNS_DIR).glob("*.json"))) < 2:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "no run finished in time"
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
        proc.stderr.close()
    done = records(out)
    assert 2 <= len(done) < 6
    assert not (out / RESULTS_FILE).exists()  # it died before writing the table

    frame = run_sweep(path, out, workers=2, progress=False)
    assert frame.attrs["skipped"] == len(done) and frame.attrs["executed"] == 6 - len(done)
    assert len(frame) == 6 and (frame["status"] == "ok").all()
    after = records(out)
    assert len(after) == 6
    assert {name: after[name] for name in done} == done  # finished runs untouched
    # Rerunning a finished sweep runs nothing and changes nothing.
    again = run_sweep(path, out, progress=False)
    assert again.attrs["executed"] == 0 and records(out) == after
    pd.testing.assert_frame_equal(again, frame)


@pytest.mark.sumo
def test_a_sweep_on_a_dask_local_cluster_matches_the_local_run(tmp_path):
    pytest.importorskip(
        "distributed", reason="the cluster extra is not installed: pip install 'sumo-pcbf[cluster]'"
    )
    from distributed import LocalCluster

    path = sweep_file(
        tmp_path,
        "seeds = 2",
        '[grid]\n"control.controller" = ["pcbf-adaptive"]\n"control.penetration" = [1.0]',
    )
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = run_sweep(path, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert on_dask.attrs["executed"] == 2 and (on_dask["status"] == "ok").all()
    local = run_sweep(path, tmp_path / "local", workers=2, progress=False)
    assert list(on_dask["run_id"]) == list(local["run_id"])
    # The same runs: the same trajectories, bit for bit.
    assert list(on_dask["trajectory_sha256"]) == list(local["trajectory_sha256"])
    assert (on_dask["cavs_inserted"] > 0).all()
    assert (on_dask["collisions"] == 0).all()


@pytest.mark.sumo
def test_a_run_whose_process_crashes_is_recorded_as_failed(tmp_path):
    import threading

    from sumo_pcbf.experiments import sweep as sweep_module

    run = load_sweep(sweep_file(tmp_path, "", "", short=False)).runs[0]  # a 300 s run: long enough
    processes = sweep_module._Processes()
    outcome = {}
    thread = threading.Thread(
        target=lambda: outcome.update(sweep_module.execute_task(run.task(BASE, None), processes))
    )
    thread.start()
    deadline = time.monotonic() + 60
    while not (processes.running and Path(next(iter(processes.running)).args[-1] + ".started").exists()):
        assert time.monotonic() < deadline and thread.is_alive()
        time.sleep(0.02)
    # Inside the simulation loop (not still importing): the runner writes sumo/command.txt just
    # before SUMO starts. A crash while importing leaves a deeper traceback than the log keeps.
    proc = next(iter(processes.running))
    out_dir = Path(json.loads(Path(proc.args[-2]).read_text())["out_dir"])
    while not (out_dir / "sumo" / "command.txt").exists():
        assert time.monotonic() < deadline and thread.is_alive()
        time.sleep(0.02)
    time.sleep(0.5)
    proc.send_signal(signal.SIGSEGV)  # what a crash in libsumo does
    thread.join(60)
    assert outcome["status"] == "failed" and outcome["run_id"] == run.run_id
    assert "killed by signal SIGSEGV" in outcome["error"]
    assert "Segmentation fault" in outcome["worker"]["log_tail"]  # faulthandler's traceback


def test_a_worker_that_cannot_start_or_load_the_scenario_is_a_machinery_error(tmp_path, monkeypatch, capsys):
    from sumo_pcbf.experiments import sweep as sweep_module

    task = {"run_id": "r1", "base": str(tmp_path / "gone.toml"), "overrides": [], "timeout_s": None}
    with pytest.raises(sweep_module.SweepError, match="cannot load run r1's scenario"):
        sweep_module.execute_task(task)
    monkeypatch.setattr(sweep_module, "WORKER_MODULE", "sumo_pcbf.experiments.no_such_worker")
    with pytest.raises(sweep_module.SweepError, match="did not start"):
        sweep_module.execute_task(task)
    # Through the command line: exit 1, one line, nothing recorded.
    path = sweep_file(tmp_path)
    assert sweep_main([str(path), "--out", str(tmp_path / "o")]) == 1
    assert "the worker process did not start" in one_line_error(capsys)
    assert not list((tmp_path / "o" / RUNS_DIR).glob("*.json"))


def test_scheduler_without_dask_names_the_extra(tmp_path, monkeypatch, capsys):
    import builtins

    real_import = builtins.__import__

    def no_dask(name, *args, **kwargs):
        if name == "distributed" or name.startswith(("distributed.", "dask")):
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_dask)
    path = sweep_file(tmp_path)
    assert sweep_main([str(path), "--out", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:1"]) == 1
    assert 'pip install "sumo-pcbf[cluster]"' in one_line_error(capsys)


# --- The report ------------------------------------------------------------------------------------------
@pytest.mark.sumo
def test_report_of_a_real_sweep(tmp_path):
    path = sweep_file(
        tmp_path,
        "seeds = 2",
        '[grid]\n"control.penetration" = [0.5, 1.0]\n"control.controller" = ["sumo", "pcbf"]',
    )
    out = tmp_path / "out"
    run_sweep(path, out, workers=2, progress=False)
    report = write_report(out)
    text = report.read_text()
    for name in ("throughput.png", "delay.png", "safety.png", "points.csv"):
        assert (out / name).stat().st_size > 1000 or name == "points.csv"
        assert name in text or name == "points.csv"
    assert "## Best and worst points" in text and "No collision" in text
    assert len(pd.read_csv(out / "points.csv")) == 4


def fake_results(tmp_path: Path) -> Path:
    """A results.parquet as a sweep writes it: 2 demands x 2 penetrations x 2 controllers x 2 seeds,
    one collision (a SUMO-driven run) and one failed run."""
    rows = []
    for demand in (2000.0, 4000.0):
        for pen in (0.0, 1.0):
            for controller in ("sumo", "pcbf-adaptive"):
                for seed in (1, 2):
                    takeover = controller != "sumo" and pen > 0
                    rows.append(
                        {
                            "label": f"control.penetration={pen}, control.controller={controller}",
                            "control.penetration": pen,
                            "control.controller": controller,
                            "demand.flows.0.vehs_per_hour": demand,
                            "seed": seed,
                            "demand_veh_per_h": demand,
                            "status": "ok",
                            "error": None,
                            "controller": controller,
                            "duration_s": 300.0,
                            "warmup_s": 60.0,
                            "throughput_veh_per_h": demand * (0.9 if takeover else 1.0) + 10 * seed,
                            "mean_time_loss_s": 5.0 + pen + seed,
                            "mean_travel_time_s": 50.0 + pen,
                            "collisions": int((controller, pen, seed, demand) == ("sumo", 1.0, 1, 4000.0)),
                            "junction_collisions": 0,
                            "teleports": 0,
                            "min_pair_distance_m": 8.0 + seed,
                            "r_safe_m": 7.5,
                            "safe_set_violations": 0,
                            "safe_set_violations_mixed": 0,
                            "infeasible_steps": 3 if takeover else 0,
                            "cav_steps": 1000 if takeover else 0,
                            "cavs_inserted": 50 if takeover else 0,
                        }
                    )
    frame = pd.DataFrame(rows)
    frame["point"] = frame.groupby(
        ["demand_veh_per_h", "control.penetration", "control.controller"], sort=False
    ).ngroup()
    frame["run_id"] = [f"{p:02d}-{s}" for p, s in zip(frame["point"], frame["seed"], strict=True)]
    last = (frame["point"] == 7) & (frame["seed"] == 2)  # demand 4000, penetration 1, pcbf-adaptive
    frame.loc[last, "status"] = "failed"
    frame["error"] = frame["error"].astype(object)
    frame.loc[last, "error"] = "boom"
    out = tmp_path / "fake"
    out.mkdir()
    frame.to_parquet(out / RESULTS_FILE, index=False)
    return out


def test_report_layout_baseline_and_tables_from_a_results_table(tmp_path):
    out = fake_results(tmp_path)
    frame = pd.read_parquet(out / RESULTS_FILE)
    frame.attrs["param_keys"] = ["control.penetration", "control.controller", "demand.flows.0.vehs_per_hour"]
    points = summarize_points(frame)
    assert len(points) == 8 and points["n_runs"].sum() == 16 and points["n_failed"].sum() == 1
    p = points[(points["control.controller"] == "pcbf-adaptive") & (points["control.penetration"] == 1.0)]
    assert list(p["throughput_mean"]) == [2000 * 0.9 + 15, 4000 * 0.9 + 10]  # the failed seed left out
    text = write_report(out).read_text()
    assert "## demand 2000 veh/h" in text and "## demand 4000 veh/h" in text
    assert text.index("## demand 2000 veh/h") < text.index("## demand 4000 veh/h")
    assert "| -9.9 % |" in text and "| -10.1 % |" in text  # pcbf-adaptive at penetration 1 vs sumo
    assert "**1 collisions in 1 of 15 finished runs**" in text
    assert "## Failed runs" in text and "boom" in text
    for name in ("throughput.png", "delay.png", "safety.png"):
        assert (out / name).stat().st_size > 1000
    assert len(pd.read_csv(out / "points.csv")) == 8


def test_report_of_a_folder_without_results_is_a_usage_error(tmp_path, capsys):

    assert cli.main(["report", str(tmp_path)]) == 2
    assert "no sweep results" in one_line_error(capsys)
