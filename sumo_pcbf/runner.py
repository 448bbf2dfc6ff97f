"""The batteries-included run: scenario -> SUMO files -> libsumo loop with the controller -> outputs.

:func:`run` is the Python API behind ``sumo-pcbf run``. It writes (under ``out_dir``, if given)

- ``summary.json``: the run's safety, merge and throughput figures (:data:`SUMMARY_KEYS`),
- ``trajectories.parquet``: one row per vehicle and (kept) step,
- ``estimates.parquet``: every update of a style estimate, with the true style of controlled targets,
- ``sumo/``: the generated SUMO inputs and SUMO's own tripinfo, summary, collision and detector outputs.

Trajectories and estimates go to disk in part files while the run goes (at least every
:data:`FLUSH_EVERY_S` of wall time), so a run that fails or is killed leaves what it had done on
disk; ``summary.json`` says ``"running"`` from the start, and ``"failed"`` (and why) or
``"interrupted"`` when the run ended so. The joined files have row groups of :data:`ROW_GROUP_ROWS`
rows whenever the flushes fell: the same run writes the same bytes.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import __version__
from ._numpy import full
from .cosim import PcbfController, StepRecord
from .errors import SimulationError
from .scenario import BASELINE_MODELS, Scenario, load_scenario, scenario_to_dict
from .sumo.sumocfg import read_sumocfg

__all__ = ["SUMMARY_KEYS", "SUMMARY_NUMBERS", "RunResult", "run"]

SUMMARY_KEYS = (
    "scenario",
    "seed",
    "step_length_s",
    "duration_s",
    "sumo_version",
    "package_version",
    "vehicles_inserted",
    "vehicles_arrived",
    "cavs_inserted",
    "collisions",
    "min_pair_distance_m",
    "r_safe_m",
    "safe_set_violations",
    "safe_set_violations_mixed",
    "unsafe_entry_pair_steps",
    "red_light_violations",
    "emergency_stops",
    "infeasible_steps",
    "interventions",
    "throughput_veh_per_h",
    "mean_travel_time_s",
    "mean_time_loss_s",
    "vehicle_steps",
    "wall_time_s",
    "trajectory_sha256",
)

SUMMARY_NUMBERS = (
    *(
        k
        for k in SUMMARY_KEYS
        if k not in ("scenario", "sumo_version", "package_version", "trajectory_sha256")
    ),
    "warmup_s",
    "penetration",
    "designated_inserted",
    "junction_collisions",
    "teleports",
    "min_pair_h_m2",
    "max_unsafe_entry_recovery_s",
    "max_standing_s",
    "max_standing_s_sumo",
    "stop_row_steps",
    "controlled_pair_steps",
    "relaxed_steps",
    "fallback_steps",
    "cav_steps",
    "lane_change_blocked_steps",
    "lane_change_handover_steps",
    "estimator_samples",
    "estimator_accepted",
    "estimates_converged",
    "pairwise_row_steps",
    "emergency_brakings",
    "forward_invariance_rate",
    "disturbance_events",
    "trips_after_warmup",
)
"""Numeric figures of ``summary.json`` (what ``--require`` may name)."""

FLUSH_ROWS = 200_000  # trajectory rows per part file at most
ROW_GROUP_ROWS = 65_536  # rows per row group of the joined files (the join holds about two)
KEEP_PART_ROWS = FLUSH_ROWS  # parts of up to this many rows in all are joined from memory (the
# default run's 110,000 rows are; a long run's parts are read back, so memory stays bounded)
FLUSH_EVERY_S = 2.0  # [s] of wall time between flushes at most: a killed run loses at most this
STOP_SIGNALS = ("SIGINT", "SIGTERM")


@dataclass
class RunResult:
    """A finished run: the summary and the tables.

    With an ``out_dir`` the tables are read from its Parquet files when first asked for, so that a
    long run's trajectories never have to fit in memory; without one they are kept in memory.
    """

    summary: dict[str, Any]
    out_dir: Path | None
    _trajectories: pd.DataFrame | None
    _estimates: pd.DataFrame | None
    _kept_trajectories: bool = True

    @property
    def trajectories(self) -> pd.DataFrame | None:
        """One row per vehicle and kept step (None with ``output.trajectories = false``)."""
        if self._trajectories is None and self._kept_trajectories and self.out_dir is not None:
            path = self.out_dir / "trajectories.parquet"
            self._trajectories = pd.read_parquet(path) if path.exists() else pd.DataFrame()
        return self._trajectories if self._kept_trajectories else None

    @property
    def estimates(self) -> pd.DataFrame:
        """Every update of a style estimate (see the module docstring)."""
        if self._estimates is None:
            assert self.out_dir is not None
            self._estimates = pd.read_parquet(self.out_dir / "estimates.parquet")
        return self._estimates


class _PartWriter:
    """A table written while the run goes, as complete Parquet files ``NAME.parts/part-NNNNN.parquet``.

    What was flushed stays readable whatever happens to the process
    (``pandas.read_parquet(".../NAME.parts")``). :meth:`close` (a run that ends: finished, failed or
    interrupted) joins the parts into ``NAME.parquet`` one part at a time. Without a path the frames
    are kept in memory instead.
    """

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self.parts = None if path is None else path.with_name(path.stem + ".parts")
        self.frames: list[pd.DataFrame] = []
        self.written: list[Path] = []
        # The parts as Arrow tables while they are few (:data:`KEEP_PART_ROWS`): the join then
        # writes them from memory instead of reading every part back.
        self.tables: list[Any] | None = []
        self.table_rows = 0

    def write(self, frame: pd.DataFrame) -> None:
        if frame.empty:  # nothing to keep (and an empty text column has no Parquet type)
            return
        if self.parts is None:
            self.frames.append(frame)
            return
        import pyarrow as pa
        import pyarrow.parquet as pq

        self.parts.mkdir(exist_ok=True)
        part = self.parts / f"part-{len(self.written):05d}.parquet"
        table = pa.Table.from_pandas(frame, preserve_index=False)  # what to_parquet writes
        pq.write_table(table, part)
        self.written.append(part)
        if self.tables is not None:
            self.table_rows += len(frame)
            if self.table_rows <= KEEP_PART_ROWS:
                self.tables.append(table)
            else:
                self.tables = None  # too many rows to hold: the join reads the parts back

    def close(self, empty: dict[str, Any]) -> pd.DataFrame | None:
        """Join the parts into the file (``empty``: the columns of a table without rows); returns
        the table when it was kept in memory."""
        if self.path is None:
            return pd.concat(self.frames, ignore_index=True) if self.frames else pd.DataFrame(empty)
        if not self.written:
            pd.DataFrame(empty).to_parquet(self.path, index=False)
            return None
        import pyarrow as pa
        import pyarrow.parquet as pq

        tables = self.tables if self.tables is not None else map(pq.read_table, self.written)
        with pq.ParquetWriter(self.path, pq.read_schema(self.written[0])) as writer:
            for block in _row_groups(tables, ROW_GROUP_ROWS):
                writer.write_table(block)
                del block
                pa.default_memory_pool().release_unused()  # keep the join's peak memory low
        for part in self.written:
            part.unlink()
        self.parts.rmdir()
        return None


def _row_groups(tables, rows: int):
    """The rows of ``tables`` (Arrow, one schema) in contiguous blocks of ``rows`` (the last one
    shorter): the joined file's row groups do not depend on when the run flushed its parts (a
    wall-time matter), so the same run writes the same bytes."""
    import pyarrow as pa

    pending, n = [], 0
    for table in tables:
        pending.append(table)
        n += table.num_rows
        while n >= rows:
            block = pa.concat_tables(pending)
            yield block.slice(0, rows).combine_chunks()
            rest = block.slice(rows)
            pending, n = [rest], rest.num_rows
    if n:
        yield pa.concat_tables(pending).combine_chunks()


class _TrajectoryWriter:
    """Collects trajectory rows and hands them to a :class:`_PartWriter` in chunks (each
    :data:`FLUSH_ROWS` rows, or :data:`FLUSH_EVERY_S` of wall time, whichever comes first)."""

    COLUMNS = (
        "time_s", "id", "controlled", "edge", "lane", "lane_pos_m", "x_m", "y_m", "speed_mps",
        "a_nominal_mps2", "a_applied_mps2", "status",
    )  # fmt: skip

    def __init__(self, path: Path | None, keep: bool) -> None:
        self.out = _PartWriter(path)
        self.keep = keep
        self.chunks: list[dict[str, Any]] = []
        self.rows = 0
        self.last_flush = time.perf_counter()

    def due(self) -> bool:
        return self.rows >= FLUSH_ROWS or time.perf_counter() - self.last_flush > FLUSH_EVERY_S

    def add(self, rec: StepRecord, lane_ids: np.ndarray, lane_edge: np.ndarray) -> None:
        if not self.keep:
            return
        n = len(rec.ids)
        lane_ok = rec.lane >= 0
        lane_idx = np.where(lane_ok, rec.lane, 0)
        self.chunks.append(
            dict(
                zip(
                    self.COLUMNS,
                    (
                        full(n, rec.time_s),
                        np.asarray(rec.ids, dtype=object),
                        rec.controlled,
                        np.where(lane_ok, lane_edge[lane_idx], ""),
                        np.where(lane_ok, lane_ids[lane_idx], ""),
                        rec.lanepos,
                        rec.front[:, 0],
                        rec.front[:, 1],
                        rec.speed,
                        rec.a_nominal,
                        rec.a_command,
                        rec.status,
                    ),
                    strict=True,
                )
            )
        )
        self.rows += n

    def flush(self) -> None:
        self.last_flush = time.perf_counter()
        if not self.chunks:
            return
        frame = pd.DataFrame({k: np.concatenate([c[k] for c in self.chunks]) for k in self.COLUMNS})
        frame["status"] = frame["status"].astype(np.int8)
        self.chunks, self.rows = [], 0
        self.out.write(frame)

    def close(self) -> pd.DataFrame | None:
        self.flush()
        if not self.keep:
            return None
        return self.out.close({k: [] for k in self.COLUMNS})


def _converged_pairs(estimates: pd.DataFrame | Path) -> int:
    """(observer, target) pairs whose last estimate update was converged (from the table or its
    file: only three columns are read)."""
    columns = ["observer", "target", "converged"]
    table = estimates if isinstance(estimates, pd.DataFrame) else pd.read_parquet(estimates, columns=columns)
    if not len(table):
        return 0
    return int(table.groupby(["observer", "target"])["converged"].last().sum())


def _iter_xml(path: Path, tag: str):
    if not path.exists() or path.stat().st_size == 0:
        return
    try:
        for _, elem in ET.iterparse(path, events=("end",)):
            if elem.tag == tag:
                yield elem.attrib
                elem.clear()
    except ET.ParseError:  # a run that died mid-write leaves a truncated file: use what parsed
        return


def _throughput(path: Path, warmup_s: float, end_s: float) -> float:
    """Vehicles per hour over the E1 loops of the throughput edge, counted after the warm-up."""
    total = 0
    for attrs in _iter_xml(path, "interval"):
        if float(attrs["begin"]) >= warmup_s - 1e-9:
            total += int(float(attrs.get("nVehContrib", 0)))
    span = end_s - warmup_s
    return float(total * 3600.0 / span) if span > 0 else float("nan")


FD_INTERVAL_S = 30.0  # [s] aggregation interval of the flow-density points


def _flow_density(path: Path, warmup_s: float, end_s: float) -> list[list[float]]:
    """Flow-density points of the counting loops after the warm-up, one per :data:`FD_INTERVAL_S`:
    ``[flow [veh/h], density [veh/km], space-mean speed [m/s]]`` over all counted lanes.

    Per lane, the space-mean speed is the harmonic mean of the passing vehicles' spot speeds
    (SUMO's 1 s loop intervals: ``nVehContrib`` vehicles at mean ``speed``) and the lane's density
    ``q / v_s`` (Edie's identity for a stationary interval); the edge's density is their sum.
    """
    bins: dict[tuple[int, str], list[float]] = {}
    for attrs in _iter_xml(path, "interval"):
        begin = float(attrs["begin"])
        if begin < warmup_s - 1e-9 or begin >= end_s:
            continue
        n = float(attrs.get("nVehContrib", 0))
        v = float(attrs.get("speed", -1))
        acc = bins.setdefault((int((begin - warmup_s) // FD_INTERVAL_S), attrs.get("id", "")), [0.0, 0.0])
        if n > 0 and v > 0:
            acc[0] += n
            acc[1] += n / v
    points: dict[int, list[float]] = {}
    for (k, _lane), (n, inv_speed) in sorted(bins.items()):
        flow = n * 3600.0 / FD_INTERVAL_S
        density = flow / (3.6 * n / inv_speed) if n > 0 else 0.0  # (veh/h) / (km/h)
        point = points.setdefault(k, [0.0, 0.0, 0.0])
        point[0] += flow
        point[1] += density
    out = []
    for _k, (flow, density, _) in sorted(points.items()):
        out.append([flow, density, flow / (3.6 * density) if density > 0 else float("nan")])
    return [p for p in out if np.isfinite(p[2])]


def _time_loss_by_flow(path: Path, warmup_s: float) -> dict[str, float]:
    """Mean time loss [s] of the trips of each flow (SUMO names a flow's vehicles ``<flow>.<k>``)
    that departed after the warm-up; the ramp's is the merge delay of the default on-ramp."""
    losses: dict[str, list[float]] = {}
    for attrs in _iter_xml(path, "tripinfo"):
        vid = attrs.get("id", "")
        if "." in vid and float(attrs["depart"]) >= warmup_s:
            losses.setdefault(vid.rsplit(".", 1)[0], []).append(float(attrs["timeLoss"]))
    return {flow: float(np.mean(v)) for flow, v in sorted(losses.items())}


def _trip_means(path: Path, warmup_s: float) -> tuple[float, float, int, int]:
    """Mean travel time and time loss [s] of the trips that departed after the warm-up, their
    number, and the number of trips that arrived after the warm-up."""
    durations, losses, arrivals = [], [], 0
    for attrs in _iter_xml(path, "tripinfo"):
        arrivals += float(attrs.get("arrival", -1)) >= warmup_s
        if float(attrs["depart"]) >= warmup_s:
            durations.append(float(attrs["duration"]))
            losses.append(float(attrs["timeLoss"]))
    if not durations:
        return float("nan"), float("nan"), 0, arrivals
    return float(np.mean(durations)), float(np.mean(losses)), len(durations), arrivals


def _per_hour(count: int, begin_s: float, end_s: float) -> float:
    span = end_s - begin_s
    return float(count * 3600.0 / span) if span > 0 else float("nan")


@dataclass
class _Inputs:
    """What SUMO is given besides the scenario's own files, and where its outputs go."""

    route_files: list[Path]
    additional_files: list[Path]
    outputs: dict[str, Path]
    detector_output: Path | None
    ballistic: bool
    baseline_types: frozenset[str] = frozenset()  # vType copies driven by SUMO's ACC / CACC


def _sumo_inputs(scenario: Scenario, table, sumo_dir: Path) -> _Inputs:
    """Route files (the scenario's, or generated from its flows), counting loops on every
    ``network.count_edges`` edge, and the output files; whether SUMO runs the ballistic update."""
    from .sumo.demand import write_baseline_types, write_detectors, write_routes

    network, demand = scenario.network, scenario.demand
    if demand.route_files or network.sumocfg is not None:
        route_files = list(demand.route_files)
    else:
        route_files = [write_routes(scenario, sumo_dir / "demand.rou.xml")]
    additional = list(demand.additional_files)
    detector_output = None
    if network.count_edges:
        lanes = [lid for lid in table.lane_ids if not lid.startswith(":")]
        by_edge = {
            edge: [lid for lid in lanes if lid.rsplit("_", 1)[0] == edge] for edge in network.count_edges
        }
        missing = [edge for edge, found in by_edge.items() if not found]
        if missing:
            raise SimulationError(f"network.count_edges: {missing[0]!r} is not an edge of {network.net_file}")
        detector_output = sumo_dir / "throughput.xml"
        counting = [lid for found in by_edge.values() for lid in found]
        additional.append(
            write_detectors(
                counting, network.throughput_pos_m, detector_output, sumo_dir / "detectors.add.xml"
            )
        )
    outputs = {
        "tripinfo": sumo_dir / "tripinfo.xml",
        "summary": sumo_dir / "summary.xml",
        "collisions": sumo_dir / "collisions.xml",
    }
    if not scenario.output.sumo_outputs:
        outputs = {"tripinfo": outputs["tripinfo"]}  # still needed for travel times
    options = dict(read_sumocfg(network.sumocfg).options) if network.sumocfg is not None else {}
    args = list(scenario.simulation.sumo_args)
    for k, arg in enumerate(args):
        if arg.startswith("-"):
            options[arg.lstrip("-")] = (
                args[k + 1] if k + 1 < len(args) and not args[k + 1].startswith("-") else "true"
            )
    ballistic = str(options.get("step-method.ballistic", "false")).lower() in ("true", "1", "yes", "on", "x")
    baseline: frozenset[str] = frozenset()
    if scenario.control.controller in BASELINE_MODELS:
        types_file = sumo_dir / "baseline_types.add.xml"
        baseline = frozenset(write_baseline_types(scenario, route_files + additional, types_file))
        additional.append(types_file)
    return _Inputs(route_files, additional, outputs, detector_output, ballistic, baseline)


def _write_json(path: Path, data: dict[str, Any]) -> None:
    """Write ``data`` to ``path`` atomically (a reader never sees half a file)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=str) + "\n")
    os.replace(tmp, path)


def _catch_stop_signals(stop: list[str]) -> dict[int, Any]:
    """SIGINT / SIGTERM append their name to ``stop`` instead of killing the run (main thread
    only: Python delivers signals there); returns the previous handlers."""
    if threading.current_thread() is not threading.main_thread():
        return {}

    def handler(signum, _frame):
        stop.append(signal.Signals(signum).name)

    return {getattr(signal, name): signal.signal(getattr(signal, name), handler) for name in STOP_SIGNALS}


def _restore_signals(previous: dict[int, Any]) -> None:
    for signum, handler in previous.items():
        signal.signal(signum, handler)


def _json_number(x: float) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def run(
    scenario: Scenario | str | Path | None = None,
    out_dir: str | Path | None = None,
    seed: int | None = None,
    overrides: Sequence[str] = (),
    gui: bool = False,
    progress: bool | None = None,
    on_step: Callable[[StepRecord], None] | None = None,
    on_sim_step: Callable[[Any, int], None] | None = None,
    handle_signals: bool = False,
    stop_when: Callable[[StepRecord], bool] | None = None,
) -> RunResult:
    """Run a scenario and return its summary and tables (see the module docstring).

    With ``handle_signals`` (the command line sets it), SIGINT and SIGTERM stop the run at the end
    of the current step: the outputs are completed and ``summary.json`` says
    ``"status": "interrupted"`` and which ``"signal"``. ``summary.json`` says ``"running"`` from the
    start, so a killed run is told from a finished one.

    ``on_step`` receives every :class:`~sumo_pcbf.cosim.StepRecord`; ``on_sim_step(sim, k)`` is called
    with the SUMO API module after the controller wrote step ``k`` and before SUMO advances (tests use
    it to remove or teleport vehicles mid-run). ``stop_when(record)`` ends the run after a step for
    which it returns true (the summary's ``duration_s`` and rates then cover the steps run, and
    ``status`` is ``"ok"``; experiments use it to stop once what they measure is over). Raises
    :class:`~sumo_pcbf.errors.ScenarioError` for a bad scenario and
    :class:`~sumo_pcbf.errors.SimulationError` when SUMO fails (outputs written so far are kept).
    """
    from .sumo.geometry import LaneGeometry
    from .sumo.lanegraph import build_lane_table
    from .sumo.session import SUMO_VERSION, SumoSession, find_binary, sumo_command

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario, overrides)
    elif overrides:
        raise ValueError("overrides apply to a scenario file; pass the path instead of a Scenario")
    sim_cfg = scenario.simulation
    seed = int(sim_cfg.seed if seed is None else seed)
    wall0 = time.perf_counter()

    tmp = None
    if out_dir is None:
        tmp = tempfile.TemporaryDirectory(prefix="sumo-pcbf-")
        base = Path(tmp.name)
    else:
        base = Path(out_dir)
        try:
            base.mkdir(parents=True, exist_ok=True)
            _write_json(base / "summary.json", {"status": "running", "scenario": scenario.name, "seed": seed})
        except OSError as exc:
            raise SimulationError(f"cannot write to {out_dir}: {exc.strerror or exc}") from exc
    sumo_dir = base / "sumo"
    sumo_dir.mkdir(exist_ok=True)

    net_file = scenario.network.net_file
    table = build_lane_table(net_file)
    geometry = LaneGeometry.from_net(net_file, table.lane_ids)
    inputs = _sumo_inputs(scenario, table, sumo_dir)
    command = sumo_command(
        find_binary("sumo-gui" if gui else "sumo"),
        net_file,
        inputs.route_files,
        inputs.additional_files,
        sim_cfg.step_length_s,
        seed,
        sim_cfg.time_to_teleport_s,
        sim_cfg.begin_s + sim_cfg.duration_s,
        inputs.outputs,
        sumocfg=scenario.network.sumocfg,
        begin_s=sim_cfg.begin_s,
        extra=sim_cfg.sumo_args,
    )
    if gui:
        command += ["--start", "--quit-on-end"]
    (sumo_dir / "command.txt").write_text(
        " ".join(Path(command[0]).name if i == 0 else a for i, a in enumerate(command)) + "\n"
    )

    session = SumoSession(command, use_traci=gui)
    controller = PcbfController(
        scenario,
        table,
        geometry,
        seed,
        on_step=on_step,
        ballistic=inputs.ballistic,
        baseline_types=inputs.baseline_types,
    )
    keep_traj = scenario.output.trajectories
    traj = _TrajectoryWriter(base / "trajectories.parquet" if out_dir is not None else None, keep_traj)
    estimates_out = _PartWriter(base / "estimates.parquet" if out_dir is not None else None)
    lane_ids = np.asarray(table.lane_ids, dtype=object)
    digest = hashlib.sha256()
    n_steps = round(sim_cfg.duration_s / sim_cfg.step_length_s)
    every = scenario.output.trajectory_every
    collisions: set[tuple[str, str]] = set()
    junction_collisions = 0
    inserted = arrived = teleports = 0
    status, error = "ok", None
    show = sys.stderr.isatty() if progress is None else progress
    stop: list[str] = []  # the signal that asked the run to stop, once one did
    write_error: OSError | None = None  # the first write that failed (a full disk), and where
    write_where: Path = base
    restore = _catch_stop_signals(stop) if handle_signals else {}
    steps_run = 0
    try:
        sim = session.start()
        from tqdm import tqdm

        bar = tqdm(total=n_steps, disable=not show, unit="step", desc=scenario.name, leave=False)
        for k in range(n_steps):
            if stop:
                status = "interrupted"
                break
            rec = controller.step(sim)
            digest.update(np.float64(rec.time_s).tobytes())
            digest.update("\x1f".join(rec.ids).encode())
            digest.update(np.ascontiguousarray(rec.front).tobytes())
            digest.update(rec.speed.tobytes())
            if k % every == 0:
                traj.add(rec, lane_ids, controller.lane_edge)
            if traj.due():
                try:
                    traj.flush()
                    estimates_out.write(pd.DataFrame(controller.take_estimates()))
                except OSError as exc:  # a full disk: stop here, keep what is on disk, say so
                    write_error, write_where = exc, base
                    status, error = "failed", f"cannot write to {base}: {exc.strerror or exc}"
                    break
            if on_sim_step is not None:
                on_sim_step(sim, k)
            sim.simulationStep()
            inserted += sim.simulation.getDepartedNumber()
            arrived += sim.simulation.getArrivedNumber()
            teleports += sim.simulation.getStartingTeleportNumber()
            if sim.simulation.getCollidingVehiclesNumber():
                for c in sim.simulation.getCollisions():
                    key = (c.collider, c.victim)
                    if key not in collisions:
                        collisions.add(key)
                        junction_collisions += int(str(c.lane).startswith(":"))
            bar.update(1)
            steps_run = k + 1
            if stop_when is not None and stop_when(rec):
                break
        bar.close()
    except SimulationError as exc:
        status, error = "failed", str(exc)
        raise
    except Exception as exc:  # SUMO raised (libsumo's TraCIException, a closed TraCI socket, ...)
        status, error = "failed", f"{type(exc).__name__}: {exc}"
        raise SimulationError(
            f"simulation failed at t = {controller.step_index * sim_cfg.step_length_s:.1f} s: {exc}"
        ) from exc
    finally:
        _restore_signals(restore)
        session.close()
        trajectories, estimates, converged = None, None, 0
        try:
            trajectories = traj.close()
            estimates_out.write(pd.DataFrame(controller.take_estimates()))
            estimates = estimates_out.close(controller.estimates_table())
            converged = _converged_pairs(estimates if estimates is not None else base / "estimates.parquet")
        except OSError as exc:
            if write_error is None:
                write_error, write_where = exc, base
                status, error = "failed", f"cannot write to {base}: {exc.strerror or exc}"
            estimates = pd.DataFrame(controller.estimates_table())
        c = controller.counters
        audit = controller.audit.finish(sim_cfg.begin_s + controller.step_index * sim_cfg.step_length_s)
        count_from = sim_cfg.begin_s + sim_cfg.warmup_s
        ran_s = sim_cfg.duration_s if steps_run == n_steps else steps_run * sim_cfg.step_length_s
        count_to = sim_cfg.begin_s + ran_s
        travel, loss, trips, arrivals = _trip_means(inputs.outputs["tripinfo"], count_from)
        by_flow = _time_loss_by_flow(inputs.outputs["tripinfo"], count_from)
        summary: dict[str, Any] = {
            "status": status,
            "scenario": scenario.name,
            "controller": scenario.control.controller,
            "seed": seed,
            "step_length_s": sim_cfg.step_length_s,
            "duration_s": ran_s,
            "warmup_s": sim_cfg.warmup_s,
            "penetration": scenario.control.penetration,
            "sumo_version": SUMO_VERSION,
            "package_version": __version__,
            "vehicles_inserted": inserted,
            "vehicles_arrived": arrived,
            "cavs_inserted": controller.cavs_inserted,
            "designated_inserted": controller.designated_inserted,
            "collisions": len(collisions),
            "junction_collisions": junction_collisions,
            "teleports": teleports,
            "min_pair_distance_m": _json_number(audit.min_pair_distance_m),
            "min_pair_h_m2": _json_number(audit.min_pair_h_m2),
            "r_safe_m": scenario.control.r_safe_m,
            "safe_set_violations": audit.safe_set_violations,
            "safe_set_violations_mixed": audit.safe_set_violations_mixed,
            "unsafe_entry_pair_steps": audit.unsafe_entry_pair_steps,
            "max_unsafe_entry_recovery_s": audit.max_unsafe_entry_recovery_s,
            "red_light_violations": audit.red_light_violations,
            "emergency_stops": audit.emergency_stops,
            "max_standing_s": audit.max_standing_s,
            "max_standing_s_sumo": audit.max_standing_s_sumo,
            "controlled_pair_steps": audit.controlled_pair_steps,
            "stop_row_steps": c["stop_row_steps"],
            "infeasible_steps": c["relaxed_steps"] + c["fallback_steps"],
            "relaxed_steps": c["relaxed_steps"],
            "fallback_steps": c["fallback_steps"],
            "interventions": c["interventions"],
            "cav_steps": c["cav_steps"],
            "lane_change_blocked_steps": c["lane_changes_blocked_steps"],
            "lane_change_handover_steps": c["lane_change_handover_steps"],
            "estimator_samples": c["estimator_samples"],
            "estimator_accepted": c["estimator_accepted"],
            "estimates_converged": converged,
            "pairwise_row_steps": c["pairwise_row_steps"],
            "barrier": scenario.control.barrier,
            "emergency_brakings": c["emergency_brakings"],
            "forward_invariance_rate": _json_number(
                c["invariance_kept"] / c["invariance_pair_steps"] if c["invariance_pair_steps"] else None
            ),
            "invariance_pair_steps": c["invariance_pair_steps"],
            "disturbance_events": c["disturbance_events"],
            "estimator_pairs_released": c["estimator_pairs_released"],
            "throughput_veh_per_h": _json_number(
                _throughput(inputs.detector_output, count_from, count_to)
                if inputs.detector_output is not None
                else _per_hour(arrivals, count_from, count_to)
            ),
            "throughput_counted_at": list(scenario.network.count_edges) or "arrivals",
            "flow_density": (
                _flow_density(inputs.detector_output, count_from, count_to)
                if inputs.detector_output is not None
                else []
            ),
            "time_loss_by_flow_s": by_flow,
            "mean_travel_time_s": _json_number(travel),
            "mean_time_loss_s": _json_number(loss),
            "trips_after_warmup": trips,
            "vehicle_steps": c["vehicle_steps"],
            "wall_time_s": time.perf_counter() - wall0,
            "trajectory_sha256": digest.hexdigest(),
            "error": error,
            "signal": stop[0] if stop else None,
            "scenario_config": scenario_to_dict(scenario),
        }
        if out_dir is not None:
            try:
                _write_json(base / "summary.json", summary)
            except OSError as exc:  # a full disk: say so below, unless the run failed already
                if write_error is None:
                    write_error, write_where = exc, base / "summary.json"
        if tmp is not None:
            tmp.cleanup()
    if write_error is not None:
        raise SimulationError(f"cannot write to {write_where}: {write_error.strerror or write_error}")
    return RunResult(
        summary=summary,
        out_dir=None if out_dir is None else base,
        _trajectories=trajectories,
        _estimates=estimates,
        _kept_trajectories=keep_traj,
    )
