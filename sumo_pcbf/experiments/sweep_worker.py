"""One run of a sweep, in a process of its own: ``python -m sumo_pcbf.experiments.sweep_worker SPEC RESULT``.

libsumo allows one simulation per process, and a crash inside SUMO takes its process with it, so
:mod:`sumo_pcbf.experiments.sweep` starts this module once per run and reads back what it wrote.

``SPEC`` is a JSON file ``{"run_id", "base", "overrides": [[dotted_key, value], ...], "out_dir"}``.
The worker loads ``base`` with the overrides, runs it with :func:`sumo_pcbf.runner.run` into
``out_dir`` and writes ``RESULT``, a JSON file ``{"run_id", "status", "error", "summary"}`` (the
summary without its nested ``scenario_config``; for a failed run, what the runner had recorded by
then). Before anything else it creates ``RESULT + ".started"``, so the parent can tell a worker that
never started (a broken environment: the sweep machinery fails) from a run that crashed (the run
fails, the sweep goes on). A scenario that does not load here (it did where the sweep was planned)
gives ``"status": "setup-error"``: the worker's machine differs, and the sweep stops. Exit status:
0 the run finished, 1 it did not (the result says why).

Only this module imports SUMO (through the runner); the parent process never does.
"""

from __future__ import annotations

import faulthandler
import json
import os
import sys
from pathlib import Path
from typing import Any


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _write_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=1, default=str) + "\n")
    os.replace(tmp, path)


def execute(spec: dict[str, Any]) -> dict[str, Any]:
    """Run the spec's scenario and return the result record (never raises for a failed run)."""
    out_dir = Path(spec["out_dir"])
    status, error, summary = "ok", None, None
    try:
        from sumo_pcbf.errors import ScenarioError
        from sumo_pcbf.runner import run
        from sumo_pcbf.scenario import load_scenario

        try:
            scenario = load_scenario(spec["base"], [(key, value) for key, value in spec["overrides"]])
        except ScenarioError as exc:
            # The sweep validated this scenario before it started: here it is the worker's machine
            # (another file system, another version) that differs, not the run.
            return {"run_id": spec["run_id"], "status": "setup-error", "error": _one_line(str(exc))}
        summary = run(scenario, out_dir=out_dir, progress=False).summary
    except Exception as exc:  # the run failed: record why, whatever it was
        status = "failed"
        # The package's own errors (SimulationError, ScenarioError) carry a message for the user.
        ours = type(exc).__module__.startswith("sumo_pcbf.")
        error = _one_line(str(exc) if ours else f"{type(exc).__name__}: {exc}")
        # The runner writes summary.json even for a failed run: keep the figures it had.
        partial = out_dir / "summary.json"
        if partial.exists():
            try:
                summary = json.loads(partial.read_text())
            except (OSError, ValueError):
                summary = None
    if summary is not None:
        summary = {key: value for key, value in summary.items() if key != "scenario_config"}
    return {"run_id": spec["run_id"], "status": status, "error": error, "summary": summary}


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: python -m sumo_pcbf.experiments.sweep_worker SPEC RESULT", file=sys.stderr)
        return 2
    spec_path, result_path = Path(args[0]), Path(args[1])
    result_path.with_name(result_path.name + ".started").write_text(f"{os.getpid()}\n")
    faulthandler.enable()  # a crash inside SUMO leaves a Python traceback in the run's log
    result = execute(json.loads(spec_path.read_text()))
    _write_json(result_path, result)
    return 0 if result["status"] == "ok" else 1


if __name__ == "__main__":
    sys.exit(main())
