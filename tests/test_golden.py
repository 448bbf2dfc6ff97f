"""Golden runs: the shipped scenarios at fixed seeds give the summaries and trajectory hashes of
``tests/golden/summaries.json``, and the TraCI step listener drives the same trajectory as libsumo.

A change that alters any trajectory fails here. When the change is meant, regenerate the table and
commit it with the change (say why in the commit):

    .venv/bin/python tests/test_golden.py --write
"""

from __future__ import annotations

import hashlib
import json
import math
import shlex
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
GOLDEN = REPO / "tests" / "golden" / "summaries.json"

# name -> (scenario file, seed, overrides); short where the full run adds nothing.
CASES = {
    "onramp": ("scenarios/onramp.toml", 42, []),
    "onramp_full_penetration_osqp": (
        "scenarios/onramp.toml",
        7,
        ["simulation.duration_s=120", "control.penetration=1.0", 'control.backend="osqp"'],
    ),
    "merge_1lane": ("scenarios/merge_1lane.toml", 42, []),
    "paper_two_car": ("scenarios/paper/two_car.toml", 1, []),
    "paper_prediction": ("scenarios/paper/prediction.toml", 1, []),
    "paper_in_the_loop": ("scenarios/paper/in_the_loop.toml", 1, []),
}
# Figures of a run that depend on the machine, not on the simulation.
NOT_GOLDEN = ("wall_time_s",)


def golden_summary(name: str) -> dict:
    """The figures of one case that must not change: every number of the summary and the hash."""
    from sumo_pcbf.runner import SUMMARY_NUMBERS, run

    path, seed, overrides = CASES[name]
    s = run(REPO / path, seed=seed, overrides=[*overrides, "output.trajectories=false"]).summary
    keep = {k: s[k] for k in SUMMARY_NUMBERS if k not in NOT_GOLDEN}
    keep["trajectory_sha256"] = s["trajectory_sha256"]
    return keep


def write() -> None:
    """Regenerate the table (run from the repository root)."""
    table = {
        name: {"scenario": path, "seed": seed, "set": sets, "summary": golden_summary(name)}
        for name, (path, seed, sets) in CASES.items()
    }
    GOLDEN.parent.mkdir(exist_ok=True)
    GOLDEN.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    print(f"wrote {GOLDEN.relative_to(REPO)}: {len(table)} runs")


def _same(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        if a is None or b is None:
            return a is b
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return a == b


@pytest.mark.sumo
@pytest.mark.parametrize("name", list(CASES))
def test_a_shipped_scenario_reproduces_its_golden_run(name):
    golden = json.loads(GOLDEN.read_text())
    entry = golden[name]
    assert (entry["scenario"], entry["seed"], entry["set"]) == CASES[name]
    got, want = golden_summary(name), entry["summary"]
    keys = want.keys() | got.keys()
    differ = {k: (want.get(k), got.get(k)) for k in keys if not _same(want.get(k), got.get(k))}
    assert not differ, f"{name} differs from tests/golden/summaries.json (want, got): {differ}"


def record_digest(records) -> str:
    """The runner's trajectory hash (``trajectory_sha256``) over a sequence of StepRecords."""
    digest = hashlib.sha256()
    for rec in records:
        digest.update(np.float64(rec.time_s).tobytes())
        digest.update("\x1f".join(rec.ids).encode())
        digest.update(np.ascontiguousarray(rec.front).tobytes())
        digest.update(rec.speed.tobytes())
    return digest.hexdigest()


@pytest.mark.sumo
def test_the_traci_step_listener_drives_the_same_trajectory_as_libsumo(tmp_path):
    """The default scenario (120 s) through libsumo (``run``) and through TraCI with the step listener
    on the very SUMO command the run used: the same trajectory hash, bit for bit."""
    import sumolib
    import traci

    from sumo_pcbf.runner import run
    from sumo_pcbf.scenario import load_scenario
    from sumo_pcbf.sumo.listener import PcbfStepListener

    overrides = ["simulation.duration_s=120", "output.trajectories=false"]
    kept: list = []
    result = run(None, out_dir=tmp_path / "libsumo", overrides=overrides, on_step=kept.append)
    assert result.summary["trajectory_sha256"] == record_digest(kept)
    command = shlex.split((tmp_path / "libsumo" / "sumo" / "command.txt").read_text())
    command[0] = sumolib.checkBinary("sumo")
    traci.start(command)
    records: list = []
    try:
        listener = PcbfStepListener(load_scenario(None, overrides), on_step=records.append)
        listener.step()  # run() controls before SUMO's first step, a listener after every step
        traci.addStepListener(listener)
        for _ in range(len(kept) - 1):
            traci.simulationStep()
    finally:
        traci.close()
    assert len(records) == len(kept) == 1200
    assert sum(len(r.ids) for r in records) > 10_000  # a real run, not an empty road
    assert record_digest(records) == result.summary["trajectory_sha256"]


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/test_golden.py --write   (regenerates tests/golden/summaries.json)")
    sys.path.insert(0, str(REPO))
    write()
