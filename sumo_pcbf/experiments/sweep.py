"""Declarative parameter sweeps over scenarios, run locally or on a Dask cluster, resumable.

A *sweep file* (TOML) names a base scenario and the scenario keys to vary; every key is a dotted
scenario key exactly as ``sumo-pcbf run --set`` takes it::

    name = "demand_vs_penetration"     # default: the file's stem
    description = "..."
    base = "../onramp.toml"            # the base scenario, relative to this file (default: the shipped one)
    seeds = 3                          # seeds 1, 2, 3 for every point; or a list: seeds = [7, 11]
    timeout_s = 900                    # optional: a run that takes longer is killed and recorded as failed

    [set]                              # applied to every run
    "simulation.duration_s" = 300.0
    "output.trajectories" = false

    [grid]                             # every combination of these values (a cartesian product)
    "control.penetration" = [0.0, 0.5, 1.0]
    "control.controller" = ["sumo", "cbf", "pcbf", "pcbf-adaptive"]

    [[points]]                         # an explicit list of points, each crossed with the grid
    "demand.flows.0.vehs_per_hour" = 2400.0
    "demand.flows.1.vehs_per_hour" = 400.0

    [[points]]
    "demand.flows.0.vehs_per_hour" = 3600.0
    "demand.flows.1.vehs_per_hour" = 600.0

Keys may be quoted (``"control.penetration" = ...``) or bare (``control.penetration = ...``, which
TOML reads as nested tables and the sweep flattens back); a table value sets its entries one by
one. A key may appear in only one of ``[set]``, ``[grid]`` and ``[[points]]``; the seed is set with
``seeds`` only. Paths (``network.net_file``, ``demand.route_file``) are relative to the sweep file.
Runs are ordered points x grid (in file order) x seeds; a *point* is one combination without the
seed. Every run's scenario is validated with :func:`sumo_pcbf.scenario.load_scenario` before
anything runs; every problem is a :class:`~sumo_pcbf.errors.ScenarioError` naming the sweep file
and the key, e.g. ``s.toml: grid.control.penetration: must be in [0, 1], got 1.5 (point 2: ...)``.

:func:`run_sweep` (``sumo-pcbf sweep SWEEP --out DIR``) writes under ``DIR``:

- ``sweep.json``: the plan (every run's id, point, seed and parameters);
- ``runs/<run_id>.json``: one file per finished run: parameters, ``status`` (``ok``/``failed``),
  ``error``, the run's summary (:func:`sumo_pcbf.runner.run`, without ``scenario_config``), the
  ``--set`` list that reproduces it, and where and how long it ran;
- ``results.parquet``: one row per run of the plan whose simulation finished (:func:`collect_results`).

The run id is a hash of the run's full scenario (base, overrides and seed, with the network and
route files by content), so a sweep that was interrupted or edited resumes by skipping the runs
that are done, and rerunning a finished sweep runs nothing. A run that takes over no vehicle
(controller ``sumo``, or penetration 0) is SUMO's own simulation whatever the controller's
settings: its id leaves those out, so all such runs of a seed share one id, run once, and stand for
each other in ``results.parquet`` (one row per run of the plan; ``Sweep.runs`` holds the
simulations, ``Sweep.entries`` every run). Each run is its own process
(``python -m sumo_pcbf.experiments.sweep_worker``): a run that fails, crashes SUMO or passes
``timeout_s`` is recorded as failed and the sweep goes on. Locally, ``workers`` such processes run
at once (default: every core); with ``scheduler`` the runs are tasks on an existing Dask
distributed cluster, each task again running its simulation in a subprocess of the Dask worker.
``shard="I/N"`` runs every N-th simulation of the plan starting at the I-th (I = 1..N), for job
arrays.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import itertools
import json
import math
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
import uuid
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import ScenarioError, SimulationError, Terminated

__all__ = [
    "CLUSTER_HINT",
    "Sweep",
    "SweepError",
    "SweepRun",
    "add_sweep_arguments",
    "collect_results",
    "execute_task",
    "load_sweep",
    "parse_shard",
    "run_sweep",
    "select_shard",
    "sweep_command",
]

CLUSTER_HINT = 'pip install "sumo-pcbf[cluster]"'
SWEEP_KEYS = ("name", "description", "base", "seeds", "timeout_s", "set", "grid", "points")
PATH_KEYS = ("network.net_file", "demand.route_file")
PLAN_FILE = "sweep.json"
RUNS_DIR = "runs"
RESULTS_FILE = "results.parquet"
WORKER_MODULE = "sumo_pcbf.experiments.sweep_worker"
MAX_SEED = 2_147_483_647
RESULTS_EVERY_S = 60.0  # rewrite results.parquet at most this often while a sweep runs
LOG_TAIL_CHARS = 4000
FORMAT = 1


class SweepError(SimulationError):
    """The sweep machinery itself failed (not a run): a worker that cannot start, an unreachable
    scheduler, a missing optional dependency. The command line exits 1."""


# --- The sweep file --------------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepRun:
    """One run of a sweep.

    Attributes:
        run_id: Hash of the run's full scenario; its record is ``runs/<run_id>.json``.
        index: Position in the plan (0-based); shards take every N-th.
        point: Index of the run's point (the runs of one point differ only by the seed).
        seed: The run's ``simulation.seed``.
        params: The point's varied keys (from ``[grid]`` and ``[[points]]``) and values, as written.
        label: ``key=value, ...`` of ``params``.
        overrides: Everything applied to the base scenario (``[set]``, point, grid, seed), in
            order, with paths made absolute.
        demand_veh_per_h: Sum of the run's flow rates (NaN with a route file).
    """

    run_id: str
    index: int
    point: int
    seed: int
    params: dict[str, Any]
    label: str
    overrides: tuple[tuple[str, Any], ...]
    demand_veh_per_h: float

    def task(self, base: Path, timeout_s: float | None) -> dict[str, Any]:
        """What a worker needs to run it (JSON-able)."""
        return {
            "run_id": self.run_id,
            "base": str(base),
            "overrides": [[key, value] for key, value in self.overrides],
            "timeout_s": timeout_s,
        }


@dataclass(frozen=True)
class Sweep:
    """A validated sweep file and its plan (see the module docstring).

    Attributes:
        file: The sweep file as named.
        name, description: From the file (name defaults to the file's stem).
        base: The base scenario (absolute).
        seeds: The seeds of every point.
        timeout_s: Per-run wall-clock limit, or ``None``.
        fixed: ``[set]``: dotted key -> value.
        grid: ``[grid]``: dotted key -> values.
        points: ``[[points]]``: dotted key -> value, one dict per point.
        param_keys: The varied keys (grid and points), in order: the parameter columns.
        entries: Every (point, seed) of the plan, in order; entries that are the same simulation
            (no vehicle taken over: controller ``sumo`` or penetration 0, whatever the other
            settings) share one run id.
        runs: The simulations to run: the first entry of each run id, in plan order.
    """

    file: Path
    name: str
    description: str
    base: Path
    seeds: tuple[int, ...]
    timeout_s: float | None
    fixed: dict[str, Any]
    grid: dict[str, list[Any]]
    points: tuple[dict[str, Any], ...]
    param_keys: tuple[str, ...]
    entries: tuple[SweepRun, ...]
    runs: tuple[SweepRun, ...]

    @property
    def n_points(self) -> int:
        return len({run.point for run in self.entries})

    @property
    def n_shared(self) -> int:
        """Entries that are the same simulation as an earlier one (they run once)."""
        return len(self.entries) - len(self.runs)


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


def _toml_string(text: str) -> str:
    """A TOML basic string: JSON's escapes with non-ASCII kept as it is (JSON's surrogate-pair
    escapes of characters beyond U+FFFF are not TOML) and DEL escaped (TOML forbids it raw)."""
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def toml_literal(value: Any) -> str:
    """``value`` as a TOML literal, as ``--set`` reads it back."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_literal(item) for item in value) + "]"
    if isinstance(value, Mapping):
        items = (f"{_toml_string(str(key))} = {toml_literal(item)}" for key, item in value.items())
        return "{ " + ", ".join(items) + " }"
    raise TypeError(f"no TOML literal for {value!r}")


def _short(value: Any) -> str:
    return value if isinstance(value, str) else toml_literal(value)


def _flatten(table: Mapping[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """``{"a": {"b": 1}}`` -> ``[("a.b", 1)]``; lists and empty tables are values."""
    flat: list[tuple[str, Any]] = []
    for key, value in table.items():
        dotted = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping) and value:
            flat.extend(_flatten(value, dotted))
        else:
            flat.append((dotted, value))
    return flat


def _display_key(dotted: str) -> str:
    """``control.styles.0.alpha`` as scenario errors write it: ``control.styles[0].alpha``."""
    shown = ""
    for segment in dotted.split("."):
        if segment.isdigit() and shown:
            shown += f"[{int(segment)}]"
        else:
            shown = f"{shown}.{segment}" if shown else segment
    return shown


def _suggest(word: str, options: Iterable[str]) -> str:
    import difflib

    close = difflib.get_close_matches(word, list(options), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _type_name(value: Any) -> str:
    return {dict: "a table", list: "a list", str: "a string", bool: "a boolean"}.get(
        type(value), type(value).__name__
    )


class _SweepFile:
    """Reading and checking the sweep file's own structure (not yet the scenarios)."""

    def __init__(self, file: Path) -> None:
        self.file = file

    def error(self, key: str | None, problem: str) -> ScenarioError:
        return ScenarioError(self.file, key, problem)

    def read(self) -> dict[str, Any]:
        try:
            with self.file.expanduser().open("rb") as stream:
                return tomllib.load(stream)
        except FileNotFoundError:
            raise self.error(None, "sweep file not found") from None
        except IsADirectoryError:
            raise self.error(None, "is a folder, not a sweep file") from None
        except tomllib.TOMLDecodeError as error:
            raise self.error(None, f"invalid TOML: {error}") from None
        except UnicodeDecodeError as error:
            raise self.error(None, f"not UTF-8 text: {error}") from None
        except OSError as error:
            raise self.error(None, f"cannot read: {error.strerror or error}") from None

    def table(self, data: Mapping[str, Any], key: str) -> list[tuple[str, Any]]:
        value = data.get(key, {})
        if not isinstance(value, Mapping):
            raise self.error(key, f"expected a table of dotted scenario keys, got {_type_name(value)}")
        return self.unique(_flatten(value), key)

    def unique(self, pairs: list[tuple[str, Any]], where: str) -> list[tuple[str, Any]]:
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise self.error(f"{where}.{key}", "set twice (once quoted, once as a bare dotted key?)")
            seen.add(key)
            if key == "simulation.seed":
                raise self.error(f"{where}.{key}", "the seed is set by the top-level 'seeds' key")
            if any(not part.strip() for part in key.split(".")):
                raise self.error(f"{where}.{key}", "empty part in the dotted key")
        return pairs

    def seeds(self, value: Any) -> tuple[int, ...] | None:
        if value is None:
            return None
        if isinstance(value, int) and not isinstance(value, bool):
            if not 1 <= value <= 100_000:
                raise self.error("seeds", f"a number of seeds must be in [1, 100000], got {value}")
            return tuple(range(1, value + 1))
        if isinstance(value, list) and value:
            for seed in value:
                if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed <= MAX_SEED:
                    raise self.error("seeds", f"seeds must be integers in [0, {MAX_SEED}], got {seed!r}")
            if len(set(value)) != len(value):
                raise self.error("seeds", f"duplicate seed in {value}")
            return tuple(value)
        raise self.error(
            "seeds", f"expected a number of seeds (1, 2, ...) or a non-empty list of seeds, got {value!r}"
        )


def _resolve_paths(pairs: Iterable[tuple[str, Any]], folder: Path) -> list[tuple[str, Any]]:
    resolved = []
    for key, value in pairs:
        if (
            key in PATH_KEYS
            and isinstance(value, str)
            and value
            and not Path(value).expanduser().is_absolute()
        ):
            value = str((folder / Path(value).expanduser()).resolve())
        resolved.append((key, value))
    return resolved


def _fingerprint(value: Any, hashes: dict[Path, str]) -> Any:
    """The scenario as plain data, files by content (so the run id does not depend on where it is)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        # Where the scenario came from and its free-text description do not change the run.
        return {
            f.name: _fingerprint(getattr(value, f.name), hashes)
            for f in dataclasses.fields(value)
            if f.name not in ("source", "description")
        }
    if isinstance(value, Path):
        if value not in hashes:
            digest = hashlib.sha256()
            with value.open("rb") as stream:
                for chunk in iter(lambda: stream.read(1 << 20), b""):
                    digest.update(chunk)
            hashes[value] = digest.hexdigest()
        return {"file": value.name, "sha256": hashes[value]}
    if isinstance(value, list | tuple):
        return [_fingerprint(item, hashes) for item in value]
    if isinstance(value, Mapping):
        return {str(key): _fingerprint(item, hashes) for key, item in value.items()}
    return value


def _takes_over(scenario) -> bool:
    """Whether the run hands any vehicle to the controller (else it is SUMO's own simulation)."""
    control = scenario.control
    return control.controller != "sumo" and (control.penetration > 0 or bool(control.vehicle_styles))


# Sections that only matter for the vehicles a controller takes over.
_CONTROL_SECTIONS = ("control", "nominal", "estimator", "adaptive")


def _run_id(scenario, hashes: dict[Path, str]) -> str:
    """The hash of what the run simulates: the whole scenario, or, for a run without takeover,
    everything but the controller's settings (any such runs are the same simulation)."""
    fingerprint = _fingerprint(scenario, hashes)
    if not _takes_over(scenario):
        fingerprint = {k: v for k, v in fingerprint.items() if k not in _CONTROL_SECTIONS}
        fingerprint["control"] = "none: SUMO drives every vehicle"
    return hashlib.sha256(_canonical(fingerprint).encode()).hexdigest()[:16]


_SET_NOTE = " (in --set "


def _problem_without_set_note(problem: str) -> str:
    cut = problem.rfind(_SET_NOTE)
    return problem[:cut] if cut >= 0 and problem.endswith(")") else problem


def load_sweep(path: str | os.PathLike[str]) -> Sweep:
    """Read and validate a sweep file and plan its runs; every run's scenario is validated.

    Raises :class:`~sumo_pcbf.errors.ScenarioError` (one line: the sweep file, the key, the problem).
    """
    from ..scenario import load_scenario

    file = Path(path)
    reader = _SweepFile(file)
    data = reader.read()
    folder = file.expanduser().resolve().parent
    if not data:
        raise reader.error(None, "empty sweep file: give at least one of base, set, grid, points")
    for key in data:
        if key not in SWEEP_KEYS:
            raise reader.error(key, f"unknown key{_suggest(key, SWEEP_KEYS)}")
    for key in ("name", "description", "base"):
        if key in data and not isinstance(data[key], str):
            raise reader.error(key, f"expected a string, got {_type_name(data[key])}")
    name = data.get("name", file.stem).strip()
    if not name:
        raise reader.error("name", "must not be empty")
    timeout = data.get("timeout_s")
    if timeout is not None and (
        isinstance(timeout, bool)
        or not isinstance(timeout, int | float)
        or not math.isfinite(timeout)
        or timeout <= 0
    ):
        raise reader.error("timeout_s", f"expected a number of seconds > 0, got {timeout!r}")
    seeds = reader.seeds(data.get("seeds"))

    fixed = reader.table(data, "set")
    grid_pairs = reader.table(data, "grid")
    grid: dict[str, list[Any]] = {}
    for key, values in grid_pairs:
        where = f"grid.{key}"
        if not isinstance(values, list):
            raise reader.error(where, f"expected a list of values, got {_type_name(values)} {values!r}")
        if not values:
            raise reader.error(where, "empty list: give at least one value")
        shown = [_canonical(v) for v in values]
        dup = next((v for v, s in zip(values, shown, strict=True) if shown.count(s) > 1), None)
        if dup is not None:
            raise reader.error(where, f"duplicate value {_short(dup)}")
        grid[key] = values
    raw_points = data.get("points", [])
    if not isinstance(raw_points, list) or not all(isinstance(p, Mapping) for p in raw_points):
        raise reader.error("points", "expected an array of tables ([[points]] sections)")
    points = [dict(reader.unique(_flatten(p), f"points[{i}]")) for i, p in enumerate(raw_points)]

    # One place per key: a key both fixed and varied (or varied twice) is ambiguous.
    owner: dict[str, str] = {key: "set" for key, _ in fixed}
    for key in grid:
        if key in owner:
            raise reader.error(f"grid.{key}", f"also in [{owner[key]}]: set each key in one place only")
        owner[key] = "grid"
    for i, point in enumerate(points):
        for key in point:
            if owner.get(key, "points") != "points":
                raise reader.error(
                    f"points[{i}].{key}", f"also in [{owner[key]}]: set each key in one place only"
                )
    param_keys = tuple(dict.fromkeys([*grid, *(k for p in points for k in p)]))

    base_text = data.get("base")
    base_path: Path | None = None
    if base_text is not None:
        if not base_text.strip():
            raise reader.error("base", "must not be empty (leave it out for the shipped default scenario)")
        base_path = (folder / Path(base_text).expanduser()).resolve()
        if not base_path.is_file():
            raise reader.error("base", f"base scenario not found: {base_text}")
    else:
        from .._data import working_default_scenario

        base_path = working_default_scenario().resolve()  # workers run in other folders

    fixed_resolved = _resolve_paths(fixed, folder)
    if seeds is None:
        try:
            seeds = (load_scenario(base_path, fixed_resolved).simulation.seed,)
        except ScenarioError as error:
            raise _blame(reader, error, {key: "set" for key, _ in fixed}, "base scenario") from None

    runs: list[SweepRun] = []
    entries: list[SweepRun] = []
    hashes: dict[Path, str] = {}
    seen: dict[str, SweepRun] = {}
    combos = list(itertools.product(*grid.values())) if grid else [()]
    point_dicts = points or [{}]
    point_index = 0
    for p, point in enumerate(point_dicts):
        for combo in combos:
            params: dict[str, Any] = dict(point)
            params.update(zip(grid, combo, strict=True))
            ordered = {key: params[key] for key in param_keys if key in params}
            label = ", ".join(f"{key}={_short(value)}" for key, value in ordered.items()) or "base"
            sources = {key: "set" for key, _ in fixed}
            sources.update({key: "grid" for key in grid})
            sources.update({key: f"points[{p}]" for key in point})
            varied = _resolve_paths(list(point.items()) + list(zip(grid, combo, strict=True)), folder)
            for seed in seeds:
                overrides = (*fixed_resolved, *varied, ("simulation.seed", seed))
                try:
                    scenario = load_scenario(base_path, overrides)
                except ScenarioError as error:
                    raise _blame(reader, error, sources, f"point {point_index}: {label}") from None
                run_id = _run_id(scenario, hashes)
                flows = scenario.demand.flows
                demand = float(sum(f.vehs_per_hour for f in flows)) if flows else math.nan
                run = SweepRun(
                    run_id=run_id,
                    index=len(entries),
                    point=point_index,
                    seed=int(seed),
                    params=ordered,
                    label=label,
                    overrides=tuple(overrides),
                    demand_veh_per_h=demand,
                )
                entries.append(run)
                if run_id not in seen:
                    seen[run_id] = run
                    runs.append(run)
                elif _takes_over(scenario):  # the file names one controlled run twice
                    other = seen[run_id]
                    raise reader.error(
                        "points" if points else "grid",
                        f"point {point_index} ({label}) is the same run as point {other.point} "
                        f"({other.label}), seed {seed}",
                    )
            point_index += 1
    return Sweep(
        file=file,
        name=name,
        description=data.get("description", ""),
        base=base_path,
        seeds=tuple(seeds),
        timeout_s=None if timeout is None else float(timeout),
        fixed=dict(fixed),
        grid=grid,
        points=tuple(points),
        param_keys=param_keys,
        entries=tuple(entries),
        runs=tuple(runs),
    )


def _blame(reader: _SweepFile, error: ScenarioError, sources: Mapping[str, str], where: str) -> ScenarioError:
    """A scenario's error as one on the sweep file: the section and key that set the bad value."""
    problem = _problem_without_set_note(error.problem)
    if error.key is not None:
        for key in reversed(list(sources)):
            shown = _display_key(key)
            inside = error.key.startswith((shown + ".", shown + "["))  # a value within the key's
            around = shown.startswith((error.key + ".", error.key + "["))  # the table holding it
            if error.key == shown or inside or around:
                detail = "" if error.key == shown else f" (at {error.key})"
                return reader.error(f"{sources[key]}.{key}", f"{problem}{detail} ({where})")
    # Not a value the sweep set: the base scenario itself is at fault.
    return reader.error("base", f"{error} ({where})")


# --- Shards ------------------------------------------------------------------------------------------
def parse_shard(shard: str | tuple[int, int] | None) -> tuple[int, int] | None:
    """``"I/N"`` (or ``(I, N)``) -> ``(I, N)`` with 1 <= I <= N; ``None`` stays ``None``."""
    if shard is None:
        return None
    if isinstance(shard, str):
        left, sep, right = shard.partition("/")
        try:
            if not sep:
                raise ValueError
            i, n = int(left), int(right)
        except ValueError:
            raise ScenarioError(None, "--shard", f"expected I/N (e.g. 2/8), got {shard!r}") from None
    else:
        i, n = (int(x) for x in shard)
    if n < 1 or not 1 <= i <= n:
        raise ScenarioError(None, "--shard", f"expected I/N with 1 <= I <= N, got {i}/{n}")
    return i, n


def select_shard(runs: Sequence[SweepRun], shard: str | tuple[int, int] | None) -> list[SweepRun]:
    """The runs of shard ``I/N``: every N-th run of the plan, starting with the I-th (1-based).

    Round robin over the plan order spreads every kind of point over the shards; the N shards
    together hold every run (simulation) exactly once.
    """
    parsed = parse_shard(shard)
    if parsed is None:
        return list(runs)
    i, n = parsed
    return [run for k, run in enumerate(runs) if k % n == i - 1]


# --- Running one run ---------------------------------------------------------------------------------
class _Processes:
    """The worker processes running now, so that an interrupted sweep can stop them all."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.running: set[subprocess.Popen] = set()
        self.stopping = False

    def start(self, *args: Any, **kwargs: Any) -> subprocess.Popen | None:
        with self.lock:
            if self.stopping:
                return None
            proc = subprocess.Popen(*args, **kwargs)
            self.running.add(proc)
            return proc

    def done(self, proc: subprocess.Popen) -> None:
        with self.lock:
            self.running.discard(proc)

    def stop(self) -> None:
        with self.lock:
            self.stopping = True
            procs = list(self.running)
        for proc in procs:
            if proc.poll() is None:
                proc.kill()


def _worker_env() -> dict[str, str]:
    env = dict(os.environ)
    # A source checkout that is not installed: let the worker import the same package.
    root = str(Path(__file__).resolve().parents[2])
    import site

    site_dirs = {str(Path(d).resolve()) for d in [*site.getsitepackages(), site.getusersitepackages()]}
    if root not in site_dirs:
        env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    # One run per core: keep numerical libraries from starting threads of their own.
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(var, "1")
    return env


def _describe_exit(code: int) -> str:
    if code < 0:
        import signal

        try:
            return f"killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exited with status {code}"


def _tail(path: Path) -> str:
    try:
        with path.open("rb") as stream:
            stream.seek(0, os.SEEK_END)
            size = stream.tell()
            stream.seek(max(0, size - LOG_TAIL_CHARS))
            return stream.read().decode("utf-8", "replace")
    except OSError:
        return ""


def execute_task(task: Mapping[str, Any], processes: _Processes | None = None) -> dict[str, Any]:
    """Run one task (:meth:`SweepRun.task`) in a fresh worker process and return its record.

    The record has ``run_id``, ``status``, ``error``, ``summary`` and ``worker`` (host, start and end
    times, wall time, exit status, the tail of the worker's output). A run that fails, crashes its
    process or passes ``timeout_s`` gives a ``"failed"`` record; only a worker that cannot start at
    all (the machinery) raises :class:`SweepError`. This is the function Dask workers execute.
    """
    run_id = task["run_id"]
    timeout = task.get("timeout_s")
    started = time.time()
    wall0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=f"sumo-pcbf-run-{run_id}-") as tmp_name:
        tmp = Path(tmp_name)
        spec_path, result_path, log_path = tmp / "spec.json", tmp / "result.json", tmp / "worker.log"
        spec = dict(task)
        spec["out_dir"] = str(tmp / "run")
        spec_path.write_text(json.dumps(spec, default=str))
        command = [sys.executable, "-m", WORKER_MODULE, str(spec_path), str(result_path)]
        timed_out = False
        with log_path.open("wb") as log:
            popen_args = {"stdout": log, "stderr": subprocess.STDOUT, "stdin": subprocess.DEVNULL}
            popen_args.update(env=_worker_env(), cwd=tmp)
            try:
                if processes is None:
                    proc = subprocess.Popen(command, **popen_args)
                else:
                    proc = processes.start(command, **popen_args)
                    if proc is None:
                        return {"run_id": run_id, "status": "cancelled"}
            except OSError as exc:
                raise SweepError(f"cannot start a worker process ({sys.executable}): {exc}") from exc
            try:
                code = proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                code = proc.wait()
                timed_out = True
            finally:
                if processes is not None:
                    processes.done(proc)
        tail = _tail(log_path)
        worker = {
            "host": socket.gethostname(),
            "started_at": started,
            "finished_at": time.time(),
            "elapsed_s": time.perf_counter() - wall0,
            "exit_status": code,
            "log_tail": tail,
        }
        if processes is not None and processes.stopping:
            return {"run_id": run_id, "status": "cancelled"}
        result = None
        if result_path.exists():
            try:
                result = json.loads(result_path.read_text())
            except (OSError, ValueError):
                result = None
        if result is not None and result.get("status") == "setup-error":
            raise SweepError(
                f"the worker on {worker['host']} cannot load run {run_id}'s scenario (is the sweep's "
                f"folder there, with the same files?): {result.get('error')}"
            )
        if result is not None and not timed_out:
            result["worker"] = worker
            return result
        started_run = (result_path.parent / (result_path.name + ".started")).exists()
        # A worker that exited on its own before starting the run is the machinery (it cannot
        # import the package, say); one killed by a signal (the OOM killer, a user) failed the run.
        if not started_run and not timed_out and code >= 0:
            last = " ".join(tail.split())[-500:]
            raise SweepError(f"the worker process did not start ({_describe_exit(code)}): {last}")
        partial = None
        summary_file = tmp / "run" / "summary.json"
        if summary_file.exists():
            try:
                partial = json.loads(summary_file.read_text())
                partial.pop("scenario_config", None)
            except (OSError, ValueError):
                partial = None
        if timed_out:
            error = f"timed out after {timeout:g} s (the run's process was killed)"
        else:
            lines = [line for line in tail.splitlines() if line.strip()]
            last = " ".join(lines[-1].split())[:300] if lines else ""
            error = f"the run's process died ({_describe_exit(code)})" + (f": {last}" if last else "")
        return {"run_id": run_id, "status": "failed", "error": error, "summary": partial, "worker": worker}


# --- Records and results -----------------------------------------------------------------------------
def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{threading.get_ident()}")
    tmp.write_text(json.dumps(data, indent=1, default=str, allow_nan=False) + "\n")
    os.replace(tmp, path)


def _json_safe(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Mapping):
        return {key: _json_safe(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(item) for item in value]
    return value


def _plan_data(sweep: Sweep) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "name": sweep.name,
        "description": sweep.description,
        "sweep_file": str(sweep.file),
        "base": sweep.base.name,
        "seeds": list(sweep.seeds),
        "set": [f"{key}={toml_literal(value)}" for key, value in sweep.fixed.items()],
        "param_keys": list(sweep.param_keys),
        "runs": [
            {
                "run_id": run.run_id,
                "index": run.index,
                "point": run.point,
                "seed": run.seed,
                "label": run.label,
                "demand_veh_per_h": run.demand_veh_per_h,
                "params": run.params,
            }
            for run in sweep.entries
        ],
        "simulations": len(sweep.runs),
    }


def _record(run: SweepRun, sweep_name: str, outcome: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "run_id": run.run_id,
        "sweep": sweep_name,
        "point": run.point,
        "seed": run.seed,
        "label": run.label,
        "params": run.params,
        "demand_veh_per_h": run.demand_veh_per_h,
        "status": outcome.get("status", "failed"),
        "error": outcome.get("error"),
        "set": [f"{key}={toml_literal(value)}" for key, value in run.overrides],
        "summary": outcome.get("summary"),
        "worker": outcome.get("worker"),
    }


def _read_record(path: Path, run_id: str) -> dict[str, Any] | None:
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("run_id") != run_id:
        return None
    if record.get("status") not in ("ok", "failed"):
        return None
    return record


def _column(values: list[Any]) -> list[Any] | None:
    """A parameter column of mixed kinds (or of lists, tables) as TOML text; ``None``: keep it."""
    kinds = set()
    for value in values:
        if value is None:
            continue
        if isinstance(value, bool):
            kinds.add("bool")
        elif isinstance(value, int | float):
            kinds.add("number")
        elif isinstance(value, str):
            kinds.add("str")
        else:
            kinds.add("other")
    if len(kinds) <= 1 and "other" not in kinds:
        return None
    return [None if value is None else toml_literal(value) for value in values]


_SUMMARY_SKIP = ("scenario_config", "status", "error", "seed")


def _rows(plan: Mapping[str, Any], records: Mapping[str, Mapping[str, Any]]):
    import pandas as pd

    keys = list(plan["param_keys"])
    rows = []
    for entry in plan["runs"]:
        record = records.get(entry["run_id"])
        if record is None:
            continue
        row: dict[str, Any] = {"run_id": entry["run_id"], "point": entry["point"], "label": entry["label"]}
        for key in keys:
            row[key] = entry["params"].get(key)
        row["seed"] = entry["seed"]
        demand = entry.get("demand_veh_per_h")
        row["demand_veh_per_h"] = math.nan if demand is None else demand
        row["status"] = record["status"]
        row["error"] = record.get("error")
        for key, value in (record.get("summary") or {}).items():
            if key in _SUMMARY_SKIP or key in row:
                continue
            if isinstance(value, Mapping):  # per-flow figures: one column per flow
                for name, figure in value.items():
                    row[f"{key}:{name}"] = figure
            elif isinstance(value, list) and value and isinstance(value[0], list):
                row[key] = json.dumps(value)  # a table of points (flow-density), as JSON text
            else:
                row[key] = value
        worker = record.get("worker") or {}
        row["run_wall_s"] = worker.get("elapsed_s")
        row["host"] = worker.get("host")
        rows.append(row)
    frame = pd.DataFrame(rows)
    for key in keys:
        text = _column([row.get(key) for row in rows])
        if text is not None:
            frame[key] = pd.Series(text, index=frame.index, dtype=object)
    for key in frame.columns:
        # A figure that is None in every run (no trip after the warm-up, ...) is still a number.
        if key not in keys and frame[key].dtype == object:
            values = frame[key].dropna()
            if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
                frame[key] = pd.to_numeric(frame[key], errors="coerce").astype(float)
    for key in ("error", "host"):
        if key in frame:
            frame[key] = frame[key].astype(object)
    # What the table is of (kept in results.parquet: pandas stores attrs in its metadata).
    frame.attrs.update(
        sweep=plan.get("name"),
        description=plan.get("description", ""),
        sweep_file=plan.get("sweep_file"),
        base=plan.get("base"),
        set=list(plan.get("set", [])),
        param_keys=keys,
    )
    return frame


def _read_plan(out_dir: Path) -> dict[str, Any]:
    try:
        plan = json.loads((out_dir / PLAN_FILE).read_text())
    except FileNotFoundError:
        raise ScenarioError(out_dir, None, f"no sweep here ({PLAN_FILE} not found)") from None
    except (OSError, ValueError) as error:
        raise ScenarioError(out_dir / PLAN_FILE, None, f"unreadable sweep plan: {error}") from None
    return plan


def _load_records(out_dir: Path, plan: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    records = {}
    for entry in plan["runs"]:
        record = _read_record(out_dir / RUNS_DIR / f"{entry['run_id']}.json", entry["run_id"])
        if record is not None:
            records[entry["run_id"]] = record
    return records


def _write_results(out_dir: Path, frame) -> Path:
    path = out_dir / RESULTS_FILE
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    frame.to_parquet(tmp, index=False)
    os.replace(tmp, path)
    return path


def collect_results(out_dir: str | os.PathLike[str], write: bool = True):
    """The results table of a sweep folder: one row per finished run of its plan (``sweep.json``).

    Columns: ``run_id, point, label``, the parameter keys (dotted), ``seed, demand_veh_per_h,
    status, error``, every summary figure of the run, ``run_wall_s`` (the run's process, start to
    end) and ``host``. Rebuilt from ``runs/*.json``, so it is complete even when several shards
    wrote to the folder; with ``write`` it is also saved as ``results.parquet``.
    """
    out = Path(out_dir)
    plan = _read_plan(out)
    frame = _rows(plan, _load_records(out, plan))
    if write:
        _write_results(out, frame)
    return frame


# --- Running a sweep ---------------------------------------------------------------------------------
class _Progress:
    def __init__(self, total: int, done_before: int, name: str, enabled: bool) -> None:
        from tqdm import tqdm

        desc = name + (f" ({done_before} done before)" if done_before else "")
        self.failed = 0
        self.bar = tqdm(
            total=total,
            desc=desc,
            unit="run",
            disable=not enabled,
            dynamic_ncols=True,
            bar_format="{desc}: {n_fmt}/{total_fmt} runs |{bar}| {elapsed}<{remaining}{postfix}",
        )
        self.bar.set_postfix_str("0 failed", refresh=False)

    def update(self, failed: bool) -> None:
        self.failed += int(failed)
        self.bar.set_postfix_str(f"{self.failed} failed", refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _run_local(
    tasks: Sequence[dict[str, Any]], workers: int, on_outcome: Callable[[dict[str, Any]], None]
) -> None:
    processes = _Processes()
    pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="sumo-pcbf-sweep")
    try:
        futures = [pool.submit(execute_task, task, processes) for task in tasks]
        for future in as_completed(futures):
            on_outcome(future.result())  # SweepError (the machinery) propagates
    except BaseException:
        processes.stop()
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _run_dask(
    tasks: Sequence[dict[str, Any]], scheduler: str, on_outcome: Callable[[dict[str, Any]], None]
) -> None:
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
        from distributed.client import FutureCancelledError
    except ImportError:
        raise SweepError(
            f"--scheduler needs Dask distributed, which is not installed: {CLUSTER_HINT}"
        ) from None
    try:
        from distributed.scheduler import KilledWorker
    except ImportError:  # pragma: no cover - a distributed without it: nothing to catch

        class KilledWorker(Exception):
            pass

    try:
        client = Client(scheduler, timeout="30s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SweepError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}") from None
    token = uuid.uuid4().hex[:8]
    with client:
        futures = {
            client.submit(execute_task, task, key=f"sumo-pcbf-{task['run_id']}-{token}", pure=False): task
            for task in tasks
        }
        try:
            for future in dask_completed(list(futures), loop=client.loop):
                task = futures[future]
                try:
                    outcome = future.result()
                except KilledWorker as exc:  # the Dask worker died while running it: the run failed
                    outcome = {"run_id": task["run_id"], "status": "failed", "error": f"Dask: {exc}"}
                except (SweepError, FutureCancelledError):
                    raise
                except Exception as exc:
                    raise SweepError(f"a Dask task failed: {type(exc).__name__}: {exc}") from exc
                on_outcome(outcome)
        except BaseException:
            client.cancel(list(futures))
            raise


def run_sweep(
    sweep_path: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    workers: int | None = None,
    scheduler: str | None = None,
    shard: str | tuple[int, int] | None = None,
    progress: bool | None = None,
    *,
    retry_failed: bool = False,
):
    """Run a sweep (see the module docstring) and return the results of its (shard's) runs.

    Args:
        sweep_path: The sweep TOML file.
        out_dir: Output folder (created); a folder of an earlier or interrupted run of the same
            sweep is resumed: finished runs are not run again.
        workers: Local worker processes at once (default: every core). Not with ``scheduler``.
        scheduler: Address of a Dask distributed scheduler (``tcp://host:8786``) to run on instead.
        shard: ``"I/N"``: run only shard I of N (1-based, see :func:`select_shard`).
        progress: Show a progress bar (``None``: only when stderr is a terminal).
        retry_failed: Run the runs recorded as failed again (default: a recorded failure is a result).

    Returns:
        A DataFrame with one row per run of the selection (see :func:`collect_results`); its
        ``attrs`` hold ``executed``, ``skipped``, ``failed`` (failed rows) and ``results`` (the path
        of ``results.parquet``, which holds every finished run of the whole sweep).

    Raises:
        ScenarioError: a bad sweep file or argument (before anything runs).
        SweepError: the machinery failed (a worker that cannot start, no scheduler, no Dask).
    """
    if workers is not None and scheduler is not None:
        raise ScenarioError(
            None, "--workers", "cannot be combined with --scheduler (the cluster's workers run)"
        )
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ScenarioError(None, "--workers", f"expected a number of workers >= 1, got {workers!r}")
    if scheduler is not None and not str(scheduler).strip():
        raise ScenarioError(None, "--scheduler", "expected a scheduler address, e.g. tcp://host:8786")
    parse_shard(shard)
    sweep = load_sweep(sweep_path)
    selected = select_shard(sweep.runs, shard)

    out = Path(out_dir)
    runs_dir = out / RUNS_DIR
    try:
        runs_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ScenarioError(out, None, f"cannot create the output folder: {exc.strerror or exc}") from None
    plan = _json_safe(_plan_data(sweep))
    _write_json(out / PLAN_FILE, plan)
    records = _load_records(out, plan)

    def done(run: SweepRun) -> bool:
        record = records.get(run.run_id)
        return record is not None and (record["status"] == "ok" or not retry_failed)

    todo = [run for run in selected if not done(run)]
    by_id = {run.run_id: run for run in todo}
    show = sys.stderr.isatty() if progress is None else bool(progress)
    bar = _Progress(len(todo), len(selected) - len(todo), sweep.name, show)
    last_write = [time.monotonic()]
    executed = [0]

    def on_outcome(outcome: dict[str, Any]) -> None:
        if outcome.get("status") == "cancelled":
            return
        run = by_id[outcome["run_id"]]
        record = _json_safe(_record(run, sweep.name, outcome))
        _write_json(runs_dir / f"{run.run_id}.json", record)
        records[run.run_id] = record
        executed[0] += 1
        bar.update(record["status"] != "ok")
        if time.monotonic() - last_write[0] > RESULTS_EVERY_S:
            _write_results(out, _rows(plan, records))
            last_write[0] = time.monotonic()

    tasks = [run.task(sweep.base, sweep.timeout_s) for run in todo]
    try:
        with _TerminateAsInterrupt():
            if not tasks:
                pass
            elif scheduler is not None:
                _run_dask(tasks, str(scheduler), on_outcome)
            else:
                n = min(workers or _default_workers(), len(tasks))
                _run_local(tasks, n, on_outcome)
    finally:
        bar.close()
        frame = _rows(plan, records)
        _write_results(out, frame)
    selected_ids = {run.run_id for run in selected}
    mine = frame[frame["run_id"].isin(selected_ids)].reset_index(drop=True) if len(frame) else frame
    mine.attrs.update(
        frame.attrs,
        executed=executed[0],
        skipped=len(selected) - len(todo),
        failed=int((mine["status"] != "ok").sum()) if len(mine) else 0,
        results=str(out / RESULTS_FILE),
    )
    return mine


class _TerminateAsInterrupt:
    """SIGTERM (a job scheduler cancelling the job) stops the sweep like Ctrl-C: workers are killed."""

    def __enter__(self) -> None:
        import signal

        self.previous = None
        if threading.current_thread() is threading.main_thread():

            def handler(signum, frame):
                raise Terminated(f"signal {signum}")

            self.previous = signal.signal(signal.SIGTERM, handler)

    def __exit__(self, *exc: object) -> None:
        import signal

        if self.previous is not None:
            signal.signal(signal.SIGTERM, self.previous)


# --- Command line ------------------------------------------------------------------------------------
def add_sweep_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments of ``sumo-pcbf sweep``."""
    parser.add_argument("sweep", metavar="SWEEP", help="sweep TOML file")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: runs/<sweep name>)")
    parser.add_argument(
        "--workers", type=int, metavar="N", help="local worker processes (default: all cores)"
    )
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help=f"run on a Dask distributed cluster ({CLUSTER_HINT})"
    )
    parser.add_argument("--shard", metavar="I/N", help="run only shard I of N (1-based), for job arrays")
    parser.add_argument("--retry-failed", action="store_true", help="run the runs recorded as failed again")
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar (default: when stderr is a terminal)",
    )
    parser.add_argument(
        "--dry-run", action="store_true", help="validate the sweep and print its plan; run nothing"
    )


def _shared_note(sweep: Sweep) -> str:
    if not sweep.n_shared:
        return ""
    return (
        f", {len(sweep.runs)} simulations: {sweep.n_shared} runs without takeover (controller sumo "
        "or penetration 0) are the same simulation as another and run once"
    )


def sweep_command(args: argparse.Namespace) -> int:
    """``sumo-pcbf sweep``: returns 0; raises ScenarioError (exit 2) or SweepError (exit 1)."""
    if args.dry_run:
        parse_shard(args.shard)
        sweep = load_sweep(args.sweep)
        selected = select_shard(sweep.runs, args.shard)
        print(
            f"{args.sweep}: ok ({sweep.name}: {sweep.n_points} points x {len(sweep.seeds)} seeds = "
            f"{len(sweep.entries)} runs{_shared_note(sweep)}"
            f"{f'; shard {args.shard}: {len(selected)} simulations' if args.shard else ''})"
        )
        return 0
    out = args.out
    if out is None:
        out = Path("runs") / load_sweep(args.sweep).name
    frame = run_sweep(
        args.sweep,
        out,
        workers=args.workers,
        scheduler=args.scheduler,
        shard=args.shard,
        progress=args.progress,
        retry_failed=args.retry_failed,
    )
    a = frame.attrs
    print(
        f"{a['sweep']}: {len(frame)} runs, {frame['run_id'].nunique() if len(frame) else 0} simulations "
        f"({a['executed']} run now, {a['skipped']} done before), "
        f"{a['failed']} failed; results in {a['results']}"
    )
    if a["failed"]:
        failed = frame[frame["status"] != "ok"]
        for _, row in failed.head(10).iterrows():
            print(
                f"  failed: {row['run_id']} ({row['label']}, seed {row['seed']}): {row['error']}",
                file=sys.stderr,
            )
        if len(failed) > 10:
            print(f"  ... and {len(failed) - 10} more (see the error column)", file=sys.stderr)
    return 0
