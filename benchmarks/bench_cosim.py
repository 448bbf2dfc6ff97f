"""Benchmark of the co-simulation: wall time per SUMO step with the P-CBF controller vs plain SUMO.

Run: ``python benchmarks/bench_cosim.py [--sizes 100 500 1000] [--steps 300] [--no-profile] [--json FILE]``
(the README's table: ``--no-profile --json docs/bench/cosim.json``, then ``python docs/readme_figures.py``)
(from a source checkout; ``PYTHONPATH=.`` is not needed, the script finds the package itself).
``--variants pcbf pcbf-noest bookkeeping`` adds a run with controller ``sumo``; ``--help`` lists all.

What runs. For each size N the script builds a 4-lane version of the shipped ``onramp_2lane`` network
(1 km upstream of the 250 m acceleration lane, a long downstream section) in a temporary folder and
drives the default scenario (``scenarios/onramp.toml``) on it with 6000 veh/h on the main road and
400 veh/h on the ramp, seed 42, 0.1 s steps. Each measurement runs in its own subprocess (libsumo
allows one simulation per process), one after the other:

- ``plain``: the SUMO command of :func:`sumo_pcbf.runner.run` (same net, routes, detectors, outputs,
  seed, end) through libsumo, with nothing but ``simulationStep()`` and ``vehicle.getIDCount()`` in
  the loop;
- ``pcbf``: :func:`sumo_pcbf.runner.run` with 100 % controlled vehicles (``control.penetration=1.0``),
  controller ``pcbf-adaptive``, estimator on, no trajectories;
- ``pcbf-noest``: the same with ``estimator.enabled=false``;
- ``bookkeeping`` (only on request): controller ``sumo``, i.e. the runner and the controller's
  per-step reading and bookkeeping without a takeover. This is not plain SUMO.
- ``reads``: plain SUMO plus the controller's per-vehicle reads (lane, speed,
  lane position, position and angle of every vehicle, through :func:`sumo_pcbf.sumo.observe.read_motion`),
  no controller: the floor of a Python loop that reads what the controller needs.

What is timed. Every step of a window of ``--steps`` steps after an untimed warm-up: wall time
(``perf_counter``) from one ``on_sim_step`` callback to the next (for the controlled runs that is
the controller step, the runner's bookkeeping and ``simulationStep``), the process's CPU time over
the window (``process_time``: a busy neighbour process does not inflate it; when wall and CPU differ,
the machine was contended) and the wall time inside ``simulationStep`` (a thin wrapper around
libsumo's). The window's vehicle counts are printed for every run: a ratio compares like with like
only if they agree.

- ``--window fill`` (default): a calibration run of plain SUMO finds the step at which the count
  reaches N minus half the window's inflow, so that the window is centred on N vehicles; the
  downstream section is long enough (at 48 m/s) that no vehicle reaches its end by then. The count
  is then the number of vehicles inserted, the same with and without the controller (controlled
  vehicles drive slower than SUMO's drivers, so a plateau would hold more of them), while the merge
  area upstream is in steady operation. The count rises by ~1.55 veh/s through the window (about
  N +- 25 for 300 steps).
- ``--window plateau``: the network is sized so that plain SUMO plateaus at about N vehicles
  (assuming 30.5 m/s, what SUMO's drivers average here) and the window starts after 1.3 travel
  times. The controlled runs hold more vehicles then: compare the per-vehicle figures (``us/veh``
  in the per-run lines).

Output: per run one line (mean, median and p95 ms per step, CPU, time inside simulationStep, vehicle
count, us per vehicle-step, warm-up time, the run's collisions / teleports / infeasible steps), then
one table row per size with the mean vehicle count, wall / CPU / simulationStep ms per step of each run
and the ratios of the controlled runs to plain (wall and CPU), and the verdict on the target (``pcbf``
at most 2.5x plain at the largest size). Unless ``--no-profile``, the ``pcbf`` run of the largest size
goes on after its timed window (which is not affected) for ``--profile-steps`` steps with cheap part
timers (exclusive ms per step of SUMO's step, the rest of the runner loop and each part of the
controller, plus a replay of the controller's libsumo reads), then as many steps under cProfile
(inclusive ms per step of the controller's callees, libsumo calls by caller, the top 15 functions by
own time); that report goes to stderr. cProfile's overhead inflates many small calls, so read its
figures as shares.

The machine this was written on has 2 noisy cores: the runs of one size go back to back, and only
ratios from one invocation are meaningful; check wall against CPU, and compare figures across
invocations with care. At the default sizes a run takes about 2 minutes (the warm-up of the
1000-vehicle controlled runs, ~5500 controlled steps each, dominates).
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import platform
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]

STEP_S = 0.1
SEED = 42
TARGET_RATIO = 2.2  # pcbf (estimator on) against plain SUMO at the largest size, wall and CPU
MAIN_LANES = 4
UPSTREAM_M = 1000.0
MAIN_VPH = 6000.0
RAMP_VPH = 400.0
# Upper bound of any vehicle's speed (the vtype's maxSpeed is 44 m/s), for sizing the fill network.
V_BOUND_MPS = 48.0
# Vehicles SUMO actually inserts per second at this demand (fewer than the nominal 1.78: some
# departures wait for a gap), and a lower bound of it for sizing the network.
INFLOW_EST = 1.55
INFLOW_MIN = 1.3
# Mean speed of SUMO's drivers on this road at this demand, for sizing the plateau network.
V_PLAIN_MPS = 30.5
PLATEAU_WARMUP_TRAVEL_TIMES = 1.3

VARIANTS = {
    "pcbf": ["control.penetration=1.0", 'control.controller="pcbf-adaptive"', "estimator.enabled=true"],
    "pcbf-noest": [
        "control.penetration=1.0",
        'control.controller="pcbf-adaptive"',
        "estimator.enabled=false",
    ],
    "bookkeeping": ["control.penetration=1.0", 'control.controller="sumo"'],
    # Plain SUMO plus the controller's per-vehicle reads (lane, speed, lane position, position,
    # angle of every vehicle), nothing else: the floor a Python loop over libsumo cannot go below.
    "reads": [],
}


def _import_package() -> None:
    """Make ``sumo_pcbf`` importable when the script runs from a checkout without PYTHONPATH."""
    try:
        import sumo_pcbf  # noqa: F401
    except ImportError:
        sys.path.insert(0, str(REPO))


# --- the layout of one size -----------------------------------------------------------------------
def plan(n_target: int, steps: int, extra_steps: int, window: str) -> dict:
    """The network for about ``n_target`` vehicles in the window, and the window (see the docstring).

    ``fill``: the window start is found by a calibration run of plain SUMO (the step at which the
    count reaches ``n_target`` minus half the window's inflow); ``n_steps`` here is an upper bound,
    and the main road is long enough that no vehicle reaches its end within it. ``plateau``: the
    window starts at a fixed step.
    """
    from sumo_pcbf.sumo.networks import SHIPPED

    base = SHIPPED["onramp_2lane"]
    if window == "fill":
        k0 = None
        n_start = max(1, n_target - round(0.5 * steps * STEP_S * INFLOW_EST))
        n_steps = round(n_target / INFLOW_MIN / STEP_S) + steps + extra_steps + 1
        total_m = V_BOUND_MPS * n_steps * STEP_S + 200.0
    else:
        total_m = n_target / INFLOW_EST * V_PLAIN_MPS
        k0 = round(PLATEAU_WARMUP_TRAVEL_TIMES * total_m / V_PLAIN_MPS / STEP_S)
        n_start = None
        n_steps = k0 + steps + extra_steps + 1
    downstream = max(base.main_downstream_length_m, total_m - UPSTREAM_M - base.accel_lane_length_m)
    spec = base.replace(
        name=f"bench_{n_target}",
        main_lanes=MAIN_LANES,
        main_upstream_length_m=UPSTREAM_M,
        main_downstream_length_m=math.ceil(downstream),
    )
    return {"spec": spec, "k0": k0, "n_start": n_start, "n_steps": n_steps}


def base_overrides(net_file: Path, n_steps: int, k0: int) -> list[str]:
    return [
        f"network.net_file={json.dumps(str(net_file))}",
        f"simulation.step_length_s={STEP_S!r}",
        f"simulation.seed={SEED}",
        f"simulation.duration_s={n_steps * STEP_S!r}",
        f"simulation.warmup_s={k0 * STEP_S!r}",
        f"demand.flows.0.vehs_per_hour={MAIN_VPH!r}",
        f"demand.flows.1.vehs_per_hour={RAMP_VPH!r}",
        "output.trajectories=false",
    ]


# --- workers (one simulation per process) -------------------------------------------------------
class _SumoClock:
    """Wraps ``simulationStep`` of the API module to add up the wall time spent inside SUMO's step."""

    def __init__(self, module) -> None:
        self.total = 0.0
        self.module = module
        self.original = module.simulationStep

        def timed_step(*args):
            t = time.perf_counter()
            try:
                return self.original(*args)
            finally:
                self.total += time.perf_counter() - t

        module.simulationStep = timed_step

    def restore(self) -> None:
        self.module.simulationStep = self.original


class _Turn:
    """Takes turns with the other run of a pair (``--pair``): at every ``chunk``-th step of the window
    the worker says so on one pipe and waits for its go on the other, so that the coordinator runs
    the two simulations in alternation, each alone on the machine for ``chunk`` steps."""

    def __init__(self, read_fd: int, write_fd: int, chunk: int, cpu: int | None = None) -> None:
        self.read_fd, self.write_fd, self.chunk, self.cpu = read_fd, write_fd, chunk, cpu

    def pin(self) -> None:
        """Move this process onto the runs' common CPU for the timed window (see ``run_pair``)."""
        if self.cpu is not None and hasattr(os, "sched_setaffinity"):
            os.sched_setaffinity(0, {self.cpu})

    def wait(self) -> None:
        os.write(self.write_fd, b"r")
        if os.read(self.read_fd, 1) != b"g":
            raise SystemExit("bench_cosim: the coordinator went away")


class _Window:
    """Per-step clocks and vehicle counts at steps k0 .. k0 + steps (inclusive).

    Wall time (``perf_counter``), this process's CPU time (``process_time``: what other processes on a
    busy machine do not inflate) and the wall time spent in SUMO's ``simulationStep``.
    """

    def __init__(self, k0: int, steps: int, clock: _SumoClock, turn: _Turn | None = None) -> None:
        self.k0, self.steps, self.clock, self.turn = k0, steps, clock, turn
        self.wall = np.full(steps + 1, np.nan)
        self.cpu = np.full(steps + 1, np.nan)
        self.sumo = np.full(steps + 1, np.nan)
        self.n = np.zeros(steps + 1, dtype=np.int64)
        self.t_start = time.perf_counter()
        self.paused_wall = self.paused_cpu = 0.0  # time spent waiting for the other run's turn

    def record(self, k: int, count_fn) -> None:
        i = k - self.k0
        if 0 <= i <= self.steps:
            self.wall[i] = time.perf_counter() - self.paused_wall
            self.cpu[i] = time.process_time() - self.paused_cpu
            self.sumo[i] = self.clock.total
            self.n[i] = count_fn()
            if self.turn is not None and i % self.turn.chunk == 0:
                if i == 0:
                    self.turn.pin()
                wall, cpu = time.perf_counter(), time.process_time()
                self.turn.wait()
                self.paused_wall += time.perf_counter() - wall
                self.paused_cpu += time.process_time() - cpu

    def result(self) -> dict:
        wall_ms = np.diff(self.wall) * 1e3
        n = self.n[:-1]
        return {
            "ms_mean": float(np.mean(wall_ms)),
            "ms_median": float(np.median(wall_ms)),
            "ms_p95": float(np.percentile(wall_ms, 95)),
            "cpu_ms": float((self.cpu[-1] - self.cpu[0]) * 1e3 / self.steps),
            "sumo_ms": float((self.sumo[-1] - self.sumo[0]) * 1e3 / self.steps),
            "n_mean": float(np.mean(n)),
            "n_min": int(n.min()),
            "n_max": int(n.max()),
            "us_per_veh_step": float(np.sum(wall_ms) * 1e3 / max(1, int(np.sum(n)))),
            "warmup_wall_s": float(self.wall[0] - self.t_start),
        }


class _PartTimers:
    """Exclusive wall time of selected functions (an inner timed call is not counted in its caller).

    Installed by replacing the functions on their classes and modules for a stretch of steps; each
    call costs about a microsecond, so over ~20 calls per step the overhead is small, unlike
    cProfile's. Functions that do not exist (the code changed) are skipped.
    """

    def __init__(self) -> None:
        self.excl: dict[str, float] = {}
        self.calls: dict[str, int] = {}
        self.stack: list[float] = []
        self.undo: list[tuple[object, str, object]] = []

    def _wrap(self, label: str, fn):
        timers = self

        def timed(*args, **kwargs):
            timers.stack.append(0.0)
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - t
                inner = timers.stack.pop()
                timers.excl[label] = timers.excl.get(label, 0.0) + elapsed - inner
                timers.calls[label] = timers.calls.get(label, 0) + 1
                if timers.stack:
                    timers.stack[-1] += elapsed

        return timed

    def patch(self, owner, name: str, label: str) -> None:
        raw = vars(owner).get(name) if isinstance(owner, type) else getattr(owner, name, None)
        if raw is None:
            return
        if isinstance(raw, classmethod | staticmethod):
            new = type(raw)(self._wrap(label, raw.__func__))
        else:
            new = self._wrap(label, raw)
        self.undo.append((owner, name, raw))
        setattr(owner, name, new)

    def install(self) -> None:
        from sumo_pcbf import cosim, estimator, safety_filter
        from sumo_pcbf.adaptive import StyleTable
        from sumo_pcbf.sumo.geometry import LaneGeometry

        ctl = cosim.PcbfController
        for owner, name, label in (
            (ctl, "step", STEP_SELF),
            (ctl, "_register", "_register (new vehicles: getters, modes)"),
            (LaneGeometry, "locate", "geometry.locate"),
            (cosim, "conflict_pairs", "conflict_pairs"),
            (ctl, "_update_estimator", "_update_estimator (own work)"),
            (cosim, "style_samples", "estimator: style_samples"),
            (estimator.StyleEstimator, "update", "estimator: StyleEstimator.update"),
            (estimator.StyleEstimator, "slots", "estimator: slots/alpha/converged lookups"),
            (estimator.StyleEstimator, "alpha", "estimator: slots/alpha/converged lookups"),
            (estimator.StyleEstimator, "converged", "estimator: slots/alpha/converged lookups"),
            (estimator.StyleEstimator, "samples_used", "estimator: slots/alpha/converged lookups"),
            (StyleTable, "respond", "adaptive: StyleTable.respond"),
            (ctl, "_primary_partner", "_primary_partner"),
            (cosim, "pair_rows", "pair_rows (P-CBF rows)"),
            (ctl, "_lane_change_gate", "_lane_change_gate"),
            (ctl, "_nominal", "_nominal"),
            (safety_filter.FilterProblem, "build", "filter: FilterProblem.build"),
            (safety_filter.ExactFilter, "solve", "filter: solve"),
            (safety_filter.OsqpFilter, "solve", "filter: solve"),
        ):
            self.patch(owner, name, label)

    def uninstall(self) -> None:
        for owner, name, raw in reversed(self.undo):
            setattr(owner, name, raw)
        self.undo.clear()


STEP_SELF = "PcbfController.step itself"


def _replay_reads(sim) -> float:
    """Wall time [ms] of the controller's per-vehicle libsumo reads, replayed once (best of 3)."""
    V = sim.vehicle
    best = math.inf
    for _ in range(3):
        t = time.perf_counter()
        ids = list(V.getIDList())
        n = len(ids)
        np.fromiter((V.getSpeed(v) for v in ids), dtype=np.float64, count=n)
        [V.getLaneID(v) for v in ids]
        np.fromiter((V.getLanePosition(v) for v in ids), dtype=np.float64, count=n)
        best = min(best, time.perf_counter() - t)
    return best * 1e3


def _turn(job: dict) -> _Turn | None:
    pipes = job.get("turn")
    return None if pipes is None else _Turn(pipes[0], pipes[1], job["chunk"], job.get("cpu"))


def worker_plain(job: dict) -> dict:
    """Plain SUMO: the runner's command, only simulationStep and a vehicle count per step."""
    from sumo_pcbf.scenario import load_scenario
    from sumo_pcbf.sumo.demand import write_detectors, write_routes
    from sumo_pcbf.sumo.lanegraph import build_lane_table
    from sumo_pcbf.sumo.session import SumoSession, find_binary, sumo_command

    scenario = load_scenario(None, job["overrides"])
    sim_cfg = scenario.simulation
    with tempfile.TemporaryDirectory(prefix="bench-plain-") as tmp:
        sumo_dir = Path(tmp)
        table = build_lane_table(scenario.network.net_file)
        routes = write_routes(scenario, sumo_dir / "demand.rou.xml")
        tp_lanes = [
            lid
            for lid in table.lane_ids
            if not lid.startswith(":") and lid.rsplit("_", 1)[0] == scenario.network.throughput_edge
        ]
        detectors = write_detectors(
            tp_lanes,
            scenario.network.throughput_pos_m,
            sumo_dir / "throughput.xml",
            sumo_dir / "detectors.add.xml",
        )
        outputs = {
            "tripinfo": sumo_dir / "tripinfo.xml",
            "summary": sumo_dir / "summary.xml",
            "collisions": sumo_dir / "collisions.xml",
        }
        command = sumo_command(
            find_binary("sumo"),
            scenario.network.net_file,
            [routes],
            [detectors],
            sim_cfg.step_length_s,
            SEED,
            sim_cfg.time_to_teleport_s,
            sim_cfg.duration_s,
            outputs,
        )
        session = SumoSession(command)
        sim = session.start()
        clock = _SumoClock(sim)
        count = sim.vehicle.getIDCount
        try:
            if job["kind"] == "calibrate":  # the first step that sees n_start vehicles
                for k in range(job["n_steps"]):
                    if count() >= job["n_start"]:
                        return {"k_start": k}
                    sim.simulationStep()
                return {"k_start": None}
            window = _Window(job["k0"], job["steps"], clock, _turn(job))
            reads = job["kind"] == "reads"
            if reads:
                from sumo_pcbf.sumo.observe import fast, read_motion
            for k in range(job["n_steps"]):
                window.record(k, count)
                if reads:
                    ids = list(sim.vehicle.getIDList())
                    list(map(fast(sim, "vehicle", "getLaneID"), ids))
                    read_motion(sim, ids)
                sim.simulationStep()
                count()
        finally:
            clock.restore()
            session.close()
    return window.result()


def worker_controlled(job: dict) -> dict:
    """``sumo_pcbf.runner.run`` with the variant's overrides; optionally profile after the window."""
    import cProfile

    import libsumo

    from sumo_pcbf.runner import run

    clock = _SumoClock(libsumo)  # the runner calls sim.simulationStep() on this module
    window = _Window(job["k0"], job["steps"], clock, _turn(job))
    profile_steps = job.get("profile_steps", 0)
    # After the timed window: profile_steps steps with the part timers, then as many under cProfile.
    t_start = job["k0"] + job["steps"]
    p_start, p_stop = t_start + profile_steps, t_start + 2 * profile_steps
    timers = _PartTimers() if profile_steps else None
    profiler = cProfile.Profile() if profile_steps else None
    marks: dict = {"variant": job["kind"]}

    def on_sim_step(sim, k: int) -> None:
        window.record(k, sim.vehicle.getIDCount)
        if timers is None:
            return
        if k == t_start:
            marks.update(t0=time.perf_counter(), sumo0=clock.total, n0=sim.vehicle.getIDCount())
            timers.install()
        elif k == p_start:
            timers.uninstall()
            marks.update(t1=time.perf_counter(), sumo1=clock.total, n1=sim.vehicle.getIDCount())
            marks["reads_ms"] = _replay_reads(sim)
            marks["p0"] = time.perf_counter()
            profiler.enable()
        elif k == p_stop:
            profiler.disable()
            marks["p1"] = time.perf_counter()

    try:
        result = run(None, seed=SEED, overrides=job["overrides"], on_sim_step=on_sim_step, progress=False)
    finally:
        clock.restore()
    out = window.result()
    s = result.summary
    out["summary"] = {
        key: s.get(key)
        for key in ("vehicles_inserted", "collisions", "teleports", "infeasible_steps", "safe_set_violations")
    }
    if timers is not None and "p1" in marks:
        profiled_ms = (marks["p1"] - marks["p0"]) * 1e3 / profile_steps
        parts = timers_report(timers, marks, profile_steps)
        out["profile"] = parts + "\n\n" + profile_report(profiler, profile_steps, profiled_ms)
    return out


# --- profile report --------------------------------------------------------------------------------
def _label(key: tuple) -> str:
    file, _line, name = key
    if file == "~":
        return name
    return f"{Path(file).name}:{name}"


def timers_report(timers: _PartTimers, marks: dict, steps: int) -> str:
    """Exclusive ms per step of the controller's parts, SUMO's step and the rest of the runner loop."""
    per = 1e3 / steps
    wall = (marks["t1"] - marks["t0"]) * per
    sumo = (marks["sumo1"] - marks["sumo0"]) * per
    parts = {label: t * per for label, t in timers.excl.items()}
    controller = sum(parts.values())
    lines = [
        f"where the time goes: {marks['variant']}, {steps} steps after the timed window, "
        f"{marks['n0']}..{marks['n1']} vehicles; exclusive wall ms per step (part timers, ~1 us per call)",
        f"  {wall:8.3f}  total per step",
        f"  {sumo:8.3f}  SUMO simulationStep",
        f"  {wall - sumo - controller:8.3f}  runner loop besides the controller (digest, stats, callback)",
        f"  {controller:8.3f}  controller (PcbfController.step and everything it calls):",
    ]
    for label, ms in sorted(parts.items(), key=lambda kv: -kv[1]):
        calls = timers.calls[label] / steps
        note = ""
        if label == STEP_SELF:
            note = (
                f"  <- libsumo reads of all vehicles (replayed: {marks['reads_ms']:.3f} ms), "
                "setAcceleration per vehicle, array glue"
            )
        lines.append(f"      {ms:8.3f}  {label}  [{calls:.1f} calls/step]{note}")
    return "\n".join(lines)


def profile_report(profiler, steps: int, wall_ms: float) -> str:
    """Inclusive ms per step of the controller's parts, libsumo by caller, top 15 by own time."""
    stats = pstats.Stats(profiler)
    raw = stats.stats  # {key: (cc, nc, tottime, cumtime, callers)}
    per = 1e3 / steps

    def find(file_end: str, name: str) -> tuple | None:
        hits = [k for k in raw if k[0].replace("\\", "/").endswith(file_end) and k[2] == name]
        return max(hits, key=lambda k: raw[k][3]) if hits else None

    def children(parent: tuple) -> list[tuple[float, tuple]]:
        out = []
        for key, (_cc, _nc, _tt, _ct, callers) in raw.items():
            if parent in callers:
                out.append((callers[parent][3] * per, key))
        return sorted(out, reverse=True)

    lines = [
        f"cProfile over the next {steps} steps",
        f"  wall time per step under the profiler: {wall_ms:.2f} ms (cProfile overhead included)",
        "",
        "inclusive ms per step (children of a function are called from it):",
    ]
    own_pkg = f"{os.sep}sumo_pcbf{os.sep}"

    def tree(key: tuple | None, depth: int, min_ms: float) -> None:
        if key is None:
            return
        for ms, child in children(key):
            if ms < min_ms:
                break
            lines.append(f"  {'    ' * depth}{ms:8.3f}  {_label(child)}")
            if depth < 2 and own_pkg in child[0] and "libsumo" not in child[0]:
                tree(child, depth + 1, max(min_ms, 0.02 * wall_ms))

    step = find("sumo_pcbf/cosim.py", "step")
    sim_step = find("libsumo/__init__.py", "simulationStep")
    if sim_step is not None:
        lines.append(f"  {raw[sim_step][3] * per:8.3f}  libsumo simulationStep (SUMO itself)")
    if step is not None:
        lines.append(f"  {raw[step][3] * per:8.3f}  PcbfController.step (own time {raw[step][2] * per:.3f})")
        tree(step, 1, 0.01 * wall_ms)

    # libsumo calls other than simulationStep, by the file that called them.
    by_caller: dict[str, float] = {}
    calls: dict[str, int] = {}
    for key, (_cc, _nc, _tt, _ct, callers) in raw.items():
        if "libsumo" not in key[0] or key == sim_step:
            continue
        for caller, (_c, nc, _t, ct) in callers.items():
            if "libsumo" in caller[0]:
                continue
            name = Path(caller[0]).name
            by_caller[name] = by_caller.get(name, 0.0) + ct * per
            calls[name] = calls.get(name, 0) + nc
    lines.append("")
    lines.append("libsumo getters/setters (without simulationStep), by calling file:")
    for name, ms in sorted(by_caller.items(), key=lambda kv: -kv[1]):
        lines.append(f"  {ms:8.3f} ms/step  {calls[name] / steps:8.0f} calls/step  {name}")
    lines.append("")
    lines.append("top 15 by own time (tottime):")
    buf = io.StringIO()
    pstats.Stats(profiler, stream=buf).sort_stats("tottime").print_stats(15)
    text = buf.getvalue()
    start = text.find("   ncalls")
    lines.append(text[start:].rstrip() if start >= 0 else text.rstrip())
    return "\n".join(lines)


# --- driver ------------------------------------------------------------------------------------
def run_job(job: dict, tmp: Path) -> dict:
    result_path = tmp / f"result_{job['size']}_{job['kind']}.json"
    job = {**job, "result": str(result_path)}
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), env.get("PYTHONPATH", "")) if p)
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), "--worker", json.dumps(job)],
        env=env,
        stdout=subprocess.DEVNULL,
        check=False,
    )
    wall = time.perf_counter() - t0
    if proc.returncode != 0 or not result_path.exists():
        return {"error": f"worker exited with status {proc.returncode} (traceback above)", "wall_s": wall}
    out = json.loads(result_path.read_text())
    out["wall_s"] = wall
    return out


def run_pair(jobs: list[dict], tmp: Path, chunk: int) -> list[dict]:
    """Run the jobs' simulations at once, then time their windows in alternation (see ``--pair``).

    Both warm up side by side; from the window's first step on, the coordinator lets one run
    ``chunk`` steps while the other waits, then the other, so that a slow patch of the machine
    falls on both alike and their ratio holds even when single runs are not repeatable. For the
    window every run moves onto one CPU (the highest this process may use): on a virtual machine
    the CPUs differ in speed, and two runs taking turns on two CPUs gave ratios from 0.96x to
    4.1x for the same code, where on one CPU repeated invocations agree to within about 10 %.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), env.get("PYTHONPATH", "")) if p)
    cpu = max(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    procs, pipes = [], []
    for job in jobs:
        to_child, from_parent = os.pipe()
        from_child, to_parent = os.pipe()
        path = tmp / f"result_{job['size']}_{job['kind']}.json"
        spec = {**job, "result": str(path), "turn": [to_child, to_parent], "chunk": chunk, "cpu": cpu}
        proc = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve()), "--worker", json.dumps(spec)],
            env=env,
            stdout=subprocess.DEVNULL,
            pass_fds=(to_child, to_parent),
        )
        os.close(to_child)
        os.close(to_parent)
        procs.append((proc, path, time.perf_counter()))
        pipes.append((from_child, from_parent))

    def ready(k: int) -> bool:
        return os.read(pipes[k][0], 1) == b"r"

    alive = [ready(k) for k in range(len(jobs))]  # every run at the window's first step
    boundaries = jobs[0]["steps"] // chunk
    for _ in range(boundaries):
        for k in range(len(jobs)):
            if alive[k]:
                os.write(pipes[k][1], b"g")
                alive[k] = ready(k)
    for k in range(len(jobs)):
        if alive[k]:
            os.write(pipes[k][1], b"g")  # past the window: run on (profile) and finish
    out = []
    for (proc, path, t0), (rfd, wfd) in zip(procs, pipes, strict=True):
        code = proc.wait()
        os.close(rfd)
        os.close(wfd)
        if code != 0 or not path.exists():
            out.append({"error": f"worker exited with status {code}", "wall_s": time.perf_counter() - t0})
            continue
        res = json.loads(path.read_text())
        res["wall_s"] = time.perf_counter() - t0
        out.append(res)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 500, 1000], help="vehicles in the net")
    parser.add_argument("--steps", type=int, default=300, help="timed steps per run")
    parser.add_argument("--window", choices=("fill", "plateau"), default="fill", help="see the docstring")
    parser.add_argument(
        "--variants",
        nargs="+",
        choices=list(VARIANTS),
        default=["pcbf", "pcbf-noest", "reads"],
        help="controlled runs per size (the first one is profiled)",
    )
    parser.add_argument("--no-profile", action="store_true", help="skip the cProfile of the largest size")
    parser.add_argument("--profile-steps", type=int, default=200, help="profiled steps after the window")
    parser.add_argument(
        "--pair",
        type=int,
        default=10,
        metavar="CHUNK",
        help="time plain SUMO and each controlled run in alternation, CHUNK steps at a time, after "
        "warming them up side by side (default 10; 0: one run after the other)",
    )
    parser.add_argument("--json", metavar="FILE", help="also write every run's figures to FILE (JSON)")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    _import_package()

    if args.worker:
        job = json.loads(args.worker)
        plain_kinds = ("plain", "calibrate", "reads")
        out = worker_plain(job) if job["kind"] in plain_kinds else worker_controlled(job)
        Path(job["result"]).write_text(json.dumps(out))
        return 0

    from sumo_pcbf.sumo.networks import build_network
    from sumo_pcbf.sumo.session import SUMO_VERSION

    sizes = sorted(set(args.sizes))
    profile_size = None if args.no_profile else sizes[-1]
    print(
        f"bench_cosim: {platform.python_implementation()} {platform.python_version()}, SUMO {SUMO_VERSION}, "
        f"{os.cpu_count()} CPUs, {platform.machine()}; seed {SEED}, step {STEP_S} s, window {args.window}, "
        f"{args.steps} timed steps"
    )
    print(
        f"demand: main {MAIN_VPH:g} veh/h on {MAIN_LANES} lanes, ramp {RAMP_VPH:g} veh/h; controlled runs: "
        "100 % penetration, trajectories off"
    )
    rows = []
    profile_text = None
    t_all = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench-cosim-") as tmp_name:
        tmp = Path(tmp_name)
        for size in sizes:
            extra = 2 * args.profile_steps if size == profile_size else 0
            layout = plan(size, args.steps, extra, args.window)
            net = build_network(layout["spec"], tmp / f"net_{size}")
            k0, n_steps = layout["k0"], layout["n_steps"]
            if k0 is None:
                calib = run_job(
                    {
                        "size": size,
                        "kind": "calibrate",
                        "n_start": layout["n_start"],
                        "n_steps": n_steps,
                        "overrides": base_overrides(net, n_steps, 0),
                    },
                    tmp,
                )
                k0 = calib.get("k_start")
                if k0 is None:
                    print(f"\n[{size}] calibration failed: {calib}", flush=True)
                    continue
                n_steps = k0 + args.steps + extra + 1
            common = base_overrides(net, n_steps, k0)
            job = {"size": size, "k0": k0, "steps": args.steps, "n_steps": n_steps}
            print(
                f"\n[{size}] main road {layout['spec'].main_end_x_m / 1e3:.1f} km, timed steps {k0}.."
                f"{k0 + args.steps} (t = {k0 * STEP_S:.1f}..{(k0 + args.steps) * STEP_S:.1f} s)",
                flush=True,
            )
            plain_job = {**job, "kind": "plain", "overrides": common}
            results = {} if args.pair else {"plain": run_job(plain_job, tmp)}
            for i, variant in enumerate(args.variants):
                vjob = {**job, "kind": variant, "overrides": common + VARIANTS[variant]}
                if i == 0 and size == profile_size:
                    vjob["profile_steps"] = args.profile_steps
                if args.pair:  # plain SUMO again beside each controlled run, in alternation
                    plain, results[variant] = run_pair([plain_job, vjob], tmp, args.pair)
                    results.setdefault("plain", plain)
                    results[f"plain@{variant}"] = plain
                else:
                    results[variant] = run_job(vjob, tmp)
            for name, res in results.items():
                if "error" in res:
                    print(f"  {name:<12} ERROR: {res['error']}", flush=True)
                    continue
                extra_info = ""
                if "summary" in res:
                    s = res["summary"]
                    extra_info = (
                        f", collisions {s['collisions']}, teleports {s['teleports']}, "
                        f"infeasible steps {s['infeasible_steps']}"
                    )
                print(
                    f"  {name:<12} wall {res['ms_mean']:6.2f} ms/step (median {res['ms_median']:.2f}, "
                    f"p95 {res['ms_p95']:.2f}), cpu {res['cpu_ms']:.2f}, in simulationStep "
                    f"{res['sumo_ms']:.2f}; vehicles {res['n_mean']:.0f} [{res['n_min']}..{res['n_max']}], "
                    f"{res['us_per_veh_step']:.2f} us/veh-step; "
                    f"warm-up {res['warmup_wall_s']:.0f} s, process {res['wall_s']:.0f} s{extra_info}",
                    flush=True,
                )
                if "profile" in res:
                    profile_text = res["profile"]
            rows.append((size, results))

    # The table: per run the mean vehicle count and ms per step (wall, CPU, inside simulationStep),
    # and for the controlled runs the ratios to plain (wall, CPU).
    names = ["plain", *args.variants]
    group = {n: f"{'veh':>5} {'wall':>6} {'cpu':>6} {'sumo':>6}" for n in names}
    for n in args.variants:
        group[n] += f" {'x wall':>7} {'x cpu':>6}"
    print("\n" + f"{'':>5} | " + " | ".join(f"{n:^{len(group[n])}}" for n in names))
    sub = f"{'size':>5} | " + " | ".join(group[n] for n in names)
    print(sub)
    print("-" * len(sub))
    verdict = None
    for size, results in rows:
        plain = results["plain"]
        cells = []
        for n in names:
            r, width = results[n], len(group[n])
            plain = results.get(f"plain@{n}", results["plain"])  # its own pair's plain run
            if "error" in r or "error" in plain:
                cells.append(f"{'error' if 'error' in r else '(no plain)':^{width}}")
                continue
            text = f"{r['n_mean']:>5.0f} {r['ms_mean']:>6.2f} {r['cpu_ms']:>6.2f} {r['sumo_ms']:>6.2f}"
            if n != "plain":
                ratio, ratio_cpu = r["ms_mean"] / plain["ms_mean"], r["cpu_ms"] / plain["cpu_ms"]
                text += f" {ratio:>6.2f}x {ratio_cpu:>5.2f}x"
                if n == "pcbf" and size == sizes[-1]:
                    verdict = (size, ratio, ratio_cpu, r["n_mean"], plain["n_mean"])
            cells.append(text)
        print(f"{size:>5} | " + " | ".join(cells))
    print(
        "(veh: mean vehicles in the network over the timed window; wall / cpu: mean wall / process CPU "
        "ms per step; sumo: wall ms per step inside simulationStep; x: ratio to plain, with --pair to the "
        "plain run timed in alternation with it)"
    )
    if verdict is not None:
        size, ratio, ratio_cpu, n_c, n_p = verdict
        state = "met" if max(ratio, ratio_cpu) <= TARGET_RATIO else "NOT met"
        print(
            f"target pcbf <= {TARGET_RATIO}x plain SUMO at {size} vehicles (100 % controlled): "
            f"{ratio:.2f}x wall "
            f"({ratio_cpu:.2f}x cpu) -> {state} (vehicles: pcbf {n_c:.0f}, plain {n_p:.0f})"
        )
    print(f"total {time.perf_counter() - t_all:.0f} s")
    if args.json:
        doc = {
            "machine": f"{platform.python_implementation()} {platform.python_version()}, "
            f"{os.cpu_count()} CPUs, {platform.machine()}",
            "step_s": STEP_S,
            "steps": args.steps,
            "pair_chunk": args.pair,
            "one_cpu": bool(args.pair) and hasattr(os, "sched_setaffinity"),  # the pairs' window on one CPU
            "variants": list(args.variants),
            "target_ratio": TARGET_RATIO,
            "sizes": [
                {
                    "size": size,
                    "runs": {k: {f: v for f, v in r.items() if f != "profile"} for k, r in res.items()},
                }
                for size, res in rows
            ],
        }
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(doc, indent=1) + "\n")
    if profile_text:
        print(f"\n[{profile_size}] {profile_text}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
