"""Scenario files: one TOML file describes a whole experiment, validated on load.

The schema (every key optional unless marked; scenarios/README.md is the full reference with types,
defaults, units and meaning)::

    name, description
    [network]          net_file (required unless sumocfg names one), sumocfg, throughput_edge,
                       count_edges, throughput_pos_m
    [simulation]       step_length_s, begin_s, duration_s, warmup_s, seed, time_to_teleport_s,
                       sumo_args
    [demand]           route_file, route_files, additional_files
    [[demand.flows]]   id, route, vehs_per_hour (all three required), vtype, depart_lane,
                       depart_speed, arrivals
    [demand.vtypes.<name>]  length_m, min_gap_m, accel_mps2, decel_mps2, emergency_decel_mps2,
                       max_speed_mps, sigma, tau_s, speed_factor, speed_dev, car_follow_model,
                       color, extra
    [control]          controller, penetration, r_safe_m, a_min_mps2, a_max_mps2, horizon_m,
                       backend, cbf_gamma, vehicle_styles, vtypes, barrier, braking_ego,
                       lane_changes
    [[control.styles]] name, alpha, probability (all required)
    [nominal]          desired_speed, gain_per_s, accel_mps2, decel_mps2, time_gap_s,
                       standstill_gap_m, gap_gain_per_s2, speed_gain_per_s
    [estimator]        enabled, q, ridge, envelope_tol, window, converge_tol, converge_updates,
                       targets, noise_sigmas, converge_rel_se
    [observation]      position_noise_m, speed_noise_mps, latency_s, dropout, margin_sigmas,
                       smoothing_s (what controlled vehicles perceive of others; default exact)
    [disturbance]      rate_per_vehicle_hour, decel_mps2, duration_s (a brake test; default none)
    [adaptive]         reference_gap_m, default, response, pairwise_row, vehicles
    [output]           trajectories, trajectory_every, sumo_outputs

:func:`load_scenario` reads a file, applies ``--set dotted.key=VALUE`` overrides
(:func:`parse_override`, :func:`apply_overrides`) and validates the result into frozen dataclasses
(:class:`Scenario` and its parts). Relative paths resolve against the scenario file's folder and are
stored absolute.

A SUMO configuration (``network.sumocfg``, or ``load_scenario(..., sumocfg=FILE)``, the command
line's ``--sumocfg``) supplies the network, the route and additional files and the simulation
values it sets (step length, begin/end, teleporting, seed); precedence: ``--set`` > the
configuration > the scenario file > the defaults (see :func:`load_scenario`). It is read by
:func:`sumo_pcbf.sumo.sumocfg.read_sumocfg` (plain XML, no SUMO needed).

Every problem with user input is a :class:`~sumo_pcbf.errors.ScenarioError` whose
one-line message names the file and the dotted key, e.g.
``scenarios/x.toml: control.penetraton: unknown key (did you mean 'penetration'?)``.

This module imports no SUMO code: a scenario can be checked where SUMO is not installed.
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import gzip
import json
import math
import os
import re
import tomllib
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._data import working_default_scenario
from .errors import ScenarioError
from .observation import ObservationModel
from .pcbf import validate_alpha
from .sumo.sumocfg import OPTION_SYNONYMS, SumoConfig, read_sumocfg

__all__ = [
    "ADAPTIVE_CONTROLLERS",
    "ARRIVALS",
    "BACKENDS",
    "BASELINE_MODELS",
    "CONTROLLERS",
    "SCENARIO_SUMO_OPTIONS",
    "STYLE_CONTROLLERS",
    "SUMO_CONTROLLERS",
    "SUMO_DEFAULT_VTYPES",
    "AdaptiveConfig",
    "ControlConfig",
    "DemandConfig",
    "DisturbanceConfig",
    "EstimatorSettings",
    "FlowConfig",
    "NetworkConfig",
    "NominalConfig",
    "OutputConfig",
    "Scenario",
    "SimulationConfig",
    "StyleConfig",
    "VTypeConfig",
    "apply_overrides",
    "baseline_type_id",
    "describe_scenario",
    "load_scenario",
    "parse_override",
    "scenario_from_dict",
    "scenario_to_dict",
]

CONTROLLERS: tuple[str, ...] = ("sumo", "sumo-acc", "sumo-cacc", "cbf", "pcbf", "pcbf-adaptive")
# Controllers that leave the vehicles to SUMO (no takeover): SUMO's own driver, ACC and CACC.
SUMO_CONTROLLERS: tuple[str, ...] = ("sumo", "sumo-acc", "sumo-cacc")
# Controller -> the SUMO car-following model that drives its automated share (no takeover).
BASELINE_MODELS: dict[str, str] = {"sumo-acc": "ACC", "sumo-cacc": "CACC"}
BARRIERS: tuple[str, ...] = ("distance", "braking")
BRAKING_EGO: tuple[str, ...] = ("emergency", "comfortable")
# Controllers that drive with P-CBF styles and therefore need [[control.styles]].
STYLE_CONTROLLERS: tuple[str, ...] = ("pcbf", "pcbf-adaptive")
ADAPTIVE_CONTROLLERS: tuple[str, ...] = ("pcbf-adaptive",)
BACKENDS: tuple[str, ...] = ("exact", "osqp")
ARRIVALS: tuple[str, ...] = ("random", "regular")
# Style probabilities are user-typed decimals (0.3 + 0.7 is not exactly 1 in binary).
PROBABILITY_SUM_TOL = 1e-9
# SUMO options that scenario keys set: simulation.sumo_args may not pass them a second time
# (SUMO refuses an option given twice, and the plugin must know these values).
SCENARIO_SUMO_OPTIONS: dict[str, str] = {
    "configuration-file": "network.sumocfg",
    "net-file": "network.net_file",
    "route-files": "demand.route_files",
    "additional-files": "demand.additional_files",
    "step-length": "simulation.step_length_s",
    "begin": "simulation.begin_s",
    "end": "simulation.duration_s",
    "seed": "simulation.seed",
    "time-to-teleport": "simulation.time_to_teleport_s",
}
# Vehicle types every SUMO run knows without a <vType>.
SUMO_DEFAULT_VTYPES: frozenset[str] = frozenset(
    {
        "DEFAULT_VEHTYPE",
        "DEFAULT_PEDTYPE",
        "DEFAULT_BIKETYPE",
        "DEFAULT_CONTAINERTYPE",
        "DEFAULT_TAXITYPE",
        "DEFAULT_RAILTYPE",
    }
)
_NUMBER = re.compile(r"-[0-9.][0-9.eE+-]*")  # "-1" after an option is a value, not an option


# --- The validated scenario -------------------------------------------------------------------
@dataclass(frozen=True)
class NetworkConfig:
    """``[network]``: the SUMO road network and where throughput is counted.

    Attributes:
        net_file: The ``.net.xml`` file (absolute).
        throughput_edge: An edge whose vehicles passing ``throughput_pos_m`` count as throughput,
            or ``None`` (then ``count_edges`` alone decides).
        throughput_pos_m: Position of the counting line on every counting edge [m from its start].
        count_edges: Every edge with a counting line (E1 loops on each of its lanes), in order:
            ``throughput_edge`` first when given, then ``[network] count_edges``, without repeats.
            Empty: no counting lines; throughput is then arrivals per hour after the warm-up.
        sumocfg: The SUMO configuration the run is based on (absolute), or ``None``. The run
            passes it to SUMO (``-c``) for its further options; what the scenario holds
            (net, route and additional files, step, begin/end, teleport, seed) is already merged.
    """

    net_file: Path
    throughput_edge: str | None
    throughput_pos_m: float
    count_edges: tuple[str, ...] = ()
    sumocfg: Path | None = None


@dataclass(frozen=True)
class SimulationConfig:
    """``[simulation]``: the SUMO run.

    Attributes:
        step_length_s: Simulation (and control) step [s].
        duration_s: Simulated time [s], from ``begin_s`` (SUMO's ``--end`` is
            ``begin_s + duration_s``).
        warmup_s: Time after ``begin_s`` excluded from the statistics [s].
        seed: Random seed of SUMO and of every random choice of the plugin.
        time_to_teleport_s: SUMO's ``--time-to-teleport`` [s]; -1 disables teleporting.
        begin_s: SUMO's ``--begin`` [s]: the simulation clock at the first step.
        sumo_args: Further SUMO command-line arguments, passed through verbatim (after the
            run's own ones).
    """

    step_length_s: float
    duration_s: float
    warmup_s: float
    seed: int
    time_to_teleport_s: float
    begin_s: float = 0.0
    sumo_args: tuple[str, ...] = ()


@dataclass(frozen=True)
class VTypeConfig:
    """``[demand.vtypes.<name>]``: a SUMO vehicle type (becomes a ``<vType>``).

    Attributes are SUMO's vType attributes in SI units: ``length``, ``minGap``, ``accel``,
    ``decel``, ``emergencyDecel``, ``maxSpeed``, ``sigma``, ``tau``, ``speedFactor``, ``speedDev``,
    ``carFollowModel``, ``color`` (``""``: SUMO's default); ``extra`` holds further raw attributes.
    """

    length_m: float
    min_gap_m: float
    accel_mps2: float
    decel_mps2: float
    emergency_decel_mps2: float
    max_speed_mps: float
    sigma: float
    tau_s: float
    speed_factor: float
    speed_dev: float
    car_follow_model: str
    color: str
    extra: dict[str, str | int | float]


@dataclass(frozen=True)
class FlowConfig:
    """``[[demand.flows]]``: one stream of vehicles (becomes a SUMO ``<flow>``).

    Attributes:
        id: Flow id (unique); vehicle ids start with it.
        route: Edge ids from the first to the last edge.
        vehs_per_hour: Mean rate [veh/h]; 0 disables the flow.
        vtype: Name of a ``[demand.vtypes.<name>]`` table.
        depart_lane: SUMO ``departLane`` (``"best"``, ``"free"``, ``"random"``, a lane index, ...).
        depart_speed: SUMO ``departSpeed`` (``"max"``, ``"desired"``, a speed in m/s, ...).
        arrivals: ``"random"`` (exponential headways, SUMO ``period="exp(rate)"``) or
            ``"regular"`` (equal headways).
    """

    id: str
    route: tuple[str, ...]
    vehs_per_hour: float
    vtype: str
    depart_lane: str
    depart_speed: str
    arrivals: str


@dataclass(frozen=True)
class DemandConfig:
    """``[demand]``: the traffic, either ``flows`` or SUMO route files (not both).

    Attributes:
        route_files: SUMO route files (absolute) that define the whole demand, in the order SUMO
            loads them; empty when the demand is ``flows``.
        flows: The flows (empty when there are route files or a SUMO configuration).
        vtypes: Vehicle types by name (written for ``flows``; with route files they are the
            limits the estimator assumes for the route files' vTypes of the same name).
        additional_files: SUMO additional files (absolute), loaded after the route files.
    """

    route_files: tuple[Path, ...]
    flows: tuple[FlowConfig, ...]
    vtypes: dict[str, VTypeConfig]
    additional_files: tuple[Path, ...] = ()

    @property
    def route_file(self) -> Path | None:
        """The first route file, or ``None`` (kept from when there could be only one)."""
        return self.route_files[0] if self.route_files else None


@dataclass(frozen=True)
class StyleConfig:
    """``[[control.styles]]``: a named P-CBF driving style.

    Attributes:
        name: Style name (unique).
        alpha: The P-CBF weights ``[alpha_1, ..., alpha_q]`` in the paper's units (class-K).
        probability: Share of controlled vehicles that get this style.
    """

    name: str
    alpha: tuple[float, ...]
    probability: float


@dataclass(frozen=True)
class ControlConfig:
    """``[control]``: who is controlled and how.

    Attributes:
        controller: ``"sumo"`` (SUMO's own driver model only), ``"sumo-acc"`` / ``"sumo-cacc"``
            (the automated share driven by SUMO's ``ACC`` / ``CACC`` car-following models, no
            takeover), ``"cbf"`` (classic CBF filter ``gamma * h``), ``"pcbf"`` (fixed P-CBF styles)
            or ``"pcbf-adaptive"`` (styles chosen from online estimates of the neighbours' styles).
        penetration: Share of vehicles that are automated (controlled).
        r_safe_m: Safety radius ``R_safe`` of the barrier ``h = |dx|^2 - R_safe^2`` [m].
        a_min_mps2: Hardest braking the filter may command [m/s^2] (< 0).
        a_max_mps2: Strongest acceleration the filter may command [m/s^2] (> 0).
        horizon_m: Look-ahead distance within which two vehicles form a conflict pair [m].
        backend: Safety filter backend, ``"exact"`` (closed form) or ``"osqp"``.
        cbf_gamma: ``gamma`` of the classic CBF filter [1/s] (controller ``"cbf"``).
        styles: The P-CBF styles (probabilities sum to 1).
        vehicle_styles: Vehicle id -> style name: these vehicles are controlled with that style,
            whatever the penetration draw (scripted experiments such as the paper's).
        vtypes: The vType ids whose vehicles may be controlled; the penetration is the share
            drawn among those vehicles. Empty: every vType.
        barrier: ``"distance"`` (the paper's ``h = d^2 - R_safe^2`` [m^2]) or ``"braking"`` (the
            speed-aware barrier of :mod:`sumo_pcbf.braking` [m]).
        braking_ego: With the braking barrier, how hard the ego may brake when the barrier needs
            it: ``"emergency"`` (its vType's emergencyDecel) or ``"comfortable"`` (never more
            than its usual limit, the stricter assumption).
        lane_changes: Which lane changes SUMO's lane-change model may make for a controlled
            vehicle: ``"all"`` (the changes its route needs, through the plugin's gate, and the
            cooperative, speed-gain and keep-right changes SUMO's drivers make, with SUMO's own
            gap checks, shut while a change would land inside a neighbour's radius) or
            ``"route"`` (only the changes its route needs).
    """

    controller: str
    penetration: float
    r_safe_m: float
    a_min_mps2: float
    a_max_mps2: float
    horizon_m: float
    backend: str
    cbf_gamma: float
    styles: tuple[StyleConfig, ...]
    vehicle_styles: dict[str, str] = field(default_factory=dict)
    vtypes: tuple[str, ...] = ()
    barrier: str = "distance"
    braking_ego: str = "emergency"
    lane_changes: str = "all"


@dataclass(frozen=True)
class NominalConfig:
    """``[nominal]``: the nominal (pre-filter) controller: cruise, and keep a time gap (ACC-style).

    ``a = min(clip(gain (v_d - v), -decel, accel),``
    ``clip(k_s (s - s0 - T v) + k_v (v_lead - v), a_min, accel))``
    (see :meth:`sumo_pcbf.cosim.PcbfController._nominal`).

    Attributes:
        desired_speed: ``"lane"`` (lane speed limit times the vehicle's speedFactor) or a speed [m/s].
        gain_per_s: Speed-tracking gain [1/s].
        accel_mps2: Comfortable acceleration cap [m/s^2].
        decel_mps2: Comfortable deceleration cap of the cruise term [m/s^2], a positive number.
        time_gap_s: Desired time gap T to the vehicle ahead [s].
        standstill_gap_m: Desired bumper gap s0 at standstill [m].
        gap_gain_per_s2: Gap-error gain k_s [1/s^2].
        speed_gain_per_s: Speed-difference gain k_v [1/s].
        keep_headway: Whether the following term is used (false: pure cruise, as in the paper).
    """

    desired_speed: str | float
    gain_per_s: float
    accel_mps2: float
    decel_mps2: float
    time_gap_s: float = 1.5
    standstill_gap_m: float = 2.5
    gap_gain_per_s2: float = 0.25
    speed_gain_per_s: float = 0.8
    keep_headway: bool = True


@dataclass(frozen=True)
class EstimatorSettings:
    """``[estimator]``: the online style estimator (see :class:`sumo_pcbf.estimator.EstimatorConfig`).

    Attributes:
        enabled: Whether neighbours' styles are estimated.
        q: Number of basis terms fitted.
        ridge: Ridge penalty (normalised units).
        envelope_tol: Relative residual under which a sample counts as binding.
        window: Ring-buffer length used to establish a pair.
        converge_tol: Relative change under which an estimate counts as unchanged.
        converge_updates: Unchanged updates in a row after which an estimate has converged.
        targets: Whose style each controlled vehicle estimates: ``"partners"`` (the vehicles it
            negotiates a merge or lane change with, the paper's prediction objects) or ``"all"``
            (also its leader).
        noise_sigmas: With noisy observations, the residual (in its noise-propagated standard
            deviations) up to which a sample counts as binding.
        converge_rel_se: With noisy observations, the relative standard error of the estimated
            ``kappa`` at which an estimate may count as converged.
    """

    enabled: bool
    q: int
    ridge: float
    envelope_tol: float
    window: int
    converge_tol: float
    converge_updates: int
    targets: str = "partners"
    noise_sigmas: float = 3.0
    converge_rel_se: float = 0.02


@dataclass(frozen=True)
class AdaptiveConfig:
    """``[adaptive]``: the adaptive style rule (see :class:`sumo_pcbf.adaptive.StyleTable`).

    Attributes:
        reference_gap_m: Gap at which styles' aggressiveness is compared [m].
        default: The ego's style before an estimate converges (``""``: the most conservative).
        response: Neighbour's style -> ego's answer (missing ones: the mirror rule).
        pairwise_row: Whether the paper's pairwise safety row is added to the filter.
        vehicles: Ids of the vehicles that adapt (empty: every controlled vehicle); the others
            keep their style (``control.vehicle_styles`` or drawn), as the paper's prediction
            object keeps its P-CBF while the ego adapts to it.
    """

    reference_gap_m: float
    default: str
    response: dict[str, str]
    pairwise_row: bool
    vehicles: tuple[str, ...] = ()


@dataclass(frozen=True)
class DisturbanceConfig:
    """``[disturbance]``: a brake test, random hard-braking events of any vehicle.

    Every vehicle not braking already starts an event in a step with probability
    ``rate_per_vehicle_hour * dt / 3600`` (seeded from the run's seed). While it lasts the vehicle
    brakes at ``decel_mps2`` (at most its vType's emergencyDecel) whatever its driver or controller
    would do, down to a stop.

    Attributes:
        rate_per_vehicle_hour: Events per vehicle and hour of driving (0: none).
        decel_mps2: Deceleration of an event [m/s^2], a positive number.
        duration_s: How long an event lasts [s].
    """

    rate_per_vehicle_hour: float = 0.0
    decel_mps2: float = 6.0
    duration_s: float = 2.0

    @property
    def active(self) -> bool:
        """Whether any event can happen."""
        return self.rate_per_vehicle_hour > 0


@dataclass(frozen=True)
class OutputConfig:
    """``[output]``: what a run writes.

    Attributes:
        trajectories: Whether per-vehicle trajectories are written.
        trajectory_every: Keep every k-th step of the trajectories.
        sumo_outputs: Whether SUMO's own outputs (tripinfo, ...) are written.
    """

    trajectories: bool
    trajectory_every: int
    sumo_outputs: bool


@dataclass(frozen=True)
class Scenario:
    """A validated scenario (see the module docstring and scenarios/README.md).

    Attributes:
        name: Scenario name (default: the file's stem).
        description: Free text.
        source: The scenario file (absolute), ``None`` for a scenario built from a dict.
    """

    name: str
    description: str
    source: Path | None
    network: NetworkConfig
    simulation: SimulationConfig
    demand: DemandConfig
    control: ControlConfig
    nominal: NominalConfig
    estimator: EstimatorSettings
    adaptive: AdaptiveConfig
    output: OutputConfig
    observation: ObservationModel = field(default_factory=ObservationModel)
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)


# --- Schema -------------------------------------------------------------------------------------
class _Invalid(Exception):
    """A bad value; the schema walker adds the file and the key (``at`` extends the key)."""

    def __init__(self, problem: str, at: str = "") -> None:
        super().__init__(problem)
        self.problem = problem
        self.at = at


@dataclass(frozen=True)
class _Context:
    file: Path | None  # the scenario file as the user named it (error messages)
    base_dir: Path  # relative paths resolve against this folder
    source: Path | None  # the scenario file, absolute


_Check = Callable[[Any, _Context], Any]
_REQUIRED: Any = type("_Required", (), {"__repr__": lambda self: "<required>"})()


@dataclass(frozen=True)
class _Key:
    check: _Check
    default: Any = _REQUIRED  # already in validated form


@dataclass(frozen=True)
class _Table:
    keys: Mapping[str, _Node]


@dataclass(frozen=True)
class _ArrayOf:
    item: _Table


@dataclass(frozen=True)
class _MapOf:
    value: _Table | _Key
    what: str  # what an entry is, for messages ("vtype", "attribute", "style")
    default: Callable[[], dict[str, Any]] = dict  # raw (unvalidated) content when the table is absent


_Node = _Key | _Table | _ArrayOf | _MapOf


def _show(value: object) -> str:
    """A value as the user wrote it in TOML, for messages (short, one line)."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, dict):
        text = "a table"
    elif isinstance(value, list | tuple):
        text = "[" + ", ".join(_show(item) for item in value) + "]"
    else:
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _fmt(x: float) -> str:
    """A bound or threshold in a message: 0 and 1 rather than 0.0 and 1.0."""
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def _suggest(word: str, options: Iterable[str]) -> str:
    matches = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean {matches[0]!r}?)" if matches else ""


def _names(options: Iterable[str]) -> str:
    listed = ", ".join(repr(option) for option in options)
    return listed or "(none)"


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _join(key: str, name: str) -> str:
    # Names that are not bare TOML keys (spaces, dots) are quoted, as TOML would need them.
    part = name if _BARE_KEY.fullmatch(name) else json.dumps(name)
    return f"{key}.{part}" if key else part


def _as_number(value: object) -> float:
    # bool is an int subclass in Python but never a number in a scenario.
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _Invalid(f"expected a number, got {_show(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise _Invalid(f"expected a finite number, got {_show(value)}") from None
    if not math.isfinite(x):
        raise _Invalid(f"expected a finite number, got {_show(value)}")
    return x


def _range_problem(
    x: float, gt: float | None, ge: float | None, lt: float | None, le: float | None
) -> str | None:
    if (
        (gt is None or x > gt)
        and (ge is None or x >= ge)
        and (lt is None or x < lt)
        and (le is None or x <= le)
    ):
        return None
    lower = ("(", gt) if gt is not None else ("[", ge) if ge is not None else None
    upper = (")", lt) if lt is not None else ("]", le) if le is not None else None
    if lower is not None and upper is not None:
        return f"must be in {lower[0]}{_fmt(lower[1])}, {_fmt(upper[1])}{upper[0]}"
    if lower is not None:
        return f"must be {'>' if lower[0] == '(' else '>='} {_fmt(lower[1])}"
    assert upper is not None  # internal: every caller passes at least one bound
    return f"must be {'<' if upper[0] == ')' else '<='} {_fmt(upper[1])}"


def _number(
    *, gt: float | None = None, ge: float | None = None, lt: float | None = None, le: float | None = None
) -> _Check:
    def check(value: object, ctx: _Context) -> float:
        x = _as_number(value)
        problem = _range_problem(x, gt, ge, lt, le)
        if problem is not None:
            raise _Invalid(f"{problem}, got {_show(value)}")
        return x

    return check


def _integer(*, ge: int | None = None, le: int | None = None) -> _Check:
    def check(value: object, ctx: _Context) -> int:
        # 3.0 is refused: an integer setting written as a float is most likely a mix-up of keys.
        if isinstance(value, bool) or not isinstance(value, int):
            raise _Invalid(f"expected an integer, got {_show(value)}")
        problem = _range_problem(value, None, ge, None, le)
        if problem is not None:
            raise _Invalid(f"{problem}, got {_show(value)}")
        return value

    return check


def _string(*, choices: Sequence[str] = (), nonempty: bool = False) -> _Check:
    def check(value: object, ctx: _Context) -> str:
        if not isinstance(value, str):
            raise _Invalid(f"expected a string, got {_show(value)}")
        if nonempty and not value.strip():
            raise _Invalid("must not be empty")
        if choices and value not in choices:
            raise _Invalid(f"must be one of {_names(choices)}, got {value!r}{_suggest(value, choices)}")
        return value

    return check


def _boolean(value: object, ctx: _Context) -> bool:
    if not isinstance(value, bool):
        raise _Invalid(f"expected true or false, got {_show(value)}")
    return value


def _display_path(path: Path) -> str:
    """``path`` relative to the working directory when it lies below it, else absolute."""
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _existing_file(value: object, ctx: _Context) -> Path:
    text = _string(nonempty=True)(value, ctx)
    try:
        given = Path(text).expanduser()
        resolved = (given if given.is_absolute() else ctx.base_dir / given).resolve()
        is_file, is_dir = resolved.is_file(), resolved.is_dir()
    except (OSError, ValueError, RuntimeError) as error:  # e.g. an embedded NUL, a symlink loop
        raise _Invalid(f"not a usable path: {text!r} ({error})") from None
    if not is_file:
        what = "is a folder, not a file" if is_dir else "file not found"
        raise _Invalid(f"{what}: {_display_path(resolved)}")
    return resolved


def _optional_file(value: object, ctx: _Context) -> Path | None:
    # An empty string is the TOML way to say "none" (TOML has no null).
    if isinstance(value, str) and value == "":
        return None
    return _existing_file(value, ctx)


def _edge_list(value: object, ctx: _Context) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise _Invalid(f"expected a list of edge ids, got {_show(value)}")
    if not value:
        raise _Invalid("must name at least one edge")
    for index, edge in enumerate(value):
        if not isinstance(edge, str) or not edge.strip():
            raise _Invalid(f"expected an edge id (a non-empty string), got {_show(edge)}", at=f"[{index}]")
    return tuple(value)


def _optional_name(value: object, ctx: _Context) -> str | None:
    # An empty string is the TOML way to say "none" (TOML has no null).
    text = _string()(value, ctx)
    if not text:
        return None
    if not text.strip():
        raise _Invalid('must not be blank ("" means none)')
    return text


def _name_list(what: str, article: str = "a") -> _Check:
    """A list of distinct non-empty strings (edge ids, vType ids); ``[]`` is allowed."""

    def check(value: object, ctx: _Context) -> tuple[str, ...]:
        if not isinstance(value, list):
            raise _Invalid(f"expected a list of {what}s, got {_show(value)}")
        first: dict[str, int] = {}
        for index, name in enumerate(value):
            if not isinstance(name, str) or not name.strip():
                raise _Invalid(
                    f"expected {article} {what} (a non-empty string), got {_show(name)}", at=f"[{index}]"
                )
            if name in first:
                raise _Invalid(f"{name!r} is listed twice (also [{first[name]}])", at=f"[{index}]")
            first[name] = index
        return tuple(value)

    return check


def _file_list(value: object, ctx: _Context) -> tuple[Path, ...]:
    """Files as a list, or as SUMO writes them: one string, comma-separated (``"a.rou.xml,b.rou.xml"``)."""
    if isinstance(value, str):
        if not value.strip():
            return ()
        names = [part.strip() for part in value.split(",")]
        if any(not name for name in names):
            raise _Invalid(f"empty file name in {value!r} (files are separated by commas)")
        entries: list[tuple[str, str]] = [(name, "") for name in names]
    elif isinstance(value, list):
        entries = []
        for index, name in enumerate(value):
            if not isinstance(name, str) or not name.strip():
                raise _Invalid(
                    f"expected a file name (a non-empty string), got {_show(name)}", at=f"[{index}]"
                )
            entries.append((name, f"[{index}]"))
    else:
        raise _Invalid(f"expected a list of files or a comma-separated string, got {_show(value)}")
    files: list[Path] = []
    for name, at in entries:
        try:
            path = _existing_file(name, ctx)
        except _Invalid as bad:
            raise _Invalid(bad.problem, at=at) from None
        if path in files:
            raise _Invalid(f"{_display_path(path)} is listed twice", at=at)
        files.append(path)
    return tuple(files)


def _sumo_args(value: object, ctx: _Context) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise _Invalid(f"expected a list of strings (SUMO command-line arguments), got {_show(value)}")
    for index, argument in enumerate(value):
        if not isinstance(argument, str):
            raise _Invalid(f"expected a string, got {_show(argument)}", at=f"[{index}]")
        if not argument.strip():
            raise _Invalid("must not be empty", at=f"[{index}]")
        if argument.startswith("-") and not _NUMBER.fullmatch(argument):
            option = argument.lstrip("-").split("=", 1)[0]
            option = OPTION_SYNONYMS.get(option, option)
            if option in SCENARIO_SUMO_OPTIONS:
                raise _Invalid(
                    f"{argument!r} is set by {SCENARIO_SUMO_OPTIONS[option]}; set it there", at=f"[{index}]"
                )
    return tuple(value)


def _alpha(value: object, ctx: _Context) -> tuple[float, ...]:
    if not isinstance(value, list):
        raise _Invalid(f"expected a list of numbers (the P-CBF weights), got {_show(value)}")
    weights: list[float] = []
    for index, weight in enumerate(value):
        if isinstance(weight, bool) or not isinstance(weight, int | float):
            raise _Invalid(f"alpha[{index}] must be a number, got {_show(weight)}")
        try:
            weights.append(float(weight))
        except OverflowError:
            weights.append(math.inf)  # validate_alpha reports it as not finite
    try:
        checked = validate_alpha(weights, "alpha")
    except ValueError as error:
        raise _Invalid(str(error)) from None
    return tuple(float(w) for w in checked)


def _sumo_choice(*, number_ge: float) -> _Check:
    """A SUMO attribute that is a keyword or a non-negative number (departLane, departSpeed)."""

    def check(value: object, ctx: _Context) -> str:
        # Numbers are accepted because TOML users naturally write depart_lane = 0.
        if isinstance(value, int | float) and not isinstance(value, bool):
            x = _as_number(value)
            if x < number_ge:
                raise _Invalid(f"must be >= {_fmt(number_ge)}, got {_show(value)}")
            return str(value)
        if not isinstance(value, str):
            raise _Invalid(f"expected a string (a SUMO keyword) or a number, got {_show(value)}")
        if not value.strip():
            raise _Invalid("must not be empty")
        return value

    return check


def _scalar(value: object, ctx: _Context) -> str | int | float:
    if isinstance(value, str):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _Invalid(f"expected a string or a number, got {_show(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise _Invalid(f"expected a finite number, got {_show(value)}")
    return value


def _teleport(value: object, ctx: _Context) -> float:
    x = _as_number(value)
    if x != -1 and not x > 0:
        raise _Invalid(f"must be -1 (never teleport) or > 0, got {_show(value)}")
    return x


def _desired_speed(value: object, ctx: _Context) -> str | float:
    if isinstance(value, str):
        if value != "lane":
            raise _Invalid(f"must be 'lane' or a speed in m/s, got {value!r}")
        return value
    x = _as_number(value)
    if not x > 0:
        raise _Invalid(f"must be > 0, got {_show(value)}")
    return x


def _positive(default: float) -> _Key:
    return _Key(_number(gt=0.0), default)


_VTYPE = _Table(
    {
        "length_m": _positive(5.0),
        "min_gap_m": _Key(_number(ge=0.0), 2.5),
        "accel_mps2": _positive(2.6),
        "decel_mps2": _positive(4.5),
        "emergency_decel_mps2": _positive(9.0),
        "max_speed_mps": _positive(44.0),
        "sigma": _Key(_number(ge=0.0, le=1.0), 0.5),
        "tau_s": _positive(1.0),
        "speed_factor": _positive(1.0),
        "speed_dev": _Key(_number(ge=0.0), 0.1),
        "car_follow_model": _Key(_string(nonempty=True), "Krauss"),
        "color": _Key(_string(), ""),
        "extra": _MapOf(_Key(_scalar), what="attribute"),
    }
)

_FLOW = _Table(
    {
        "id": _Key(_string(nonempty=True)),
        "route": _Key(_edge_list),
        "vehs_per_hour": _Key(_number(ge=0.0)),
        "vtype": _Key(_string(nonempty=True), "car"),
        "depart_lane": _Key(_sumo_choice(number_ge=0), "best"),
        "depart_speed": _Key(_sumo_choice(number_ge=0.0), "max"),
        "arrivals": _Key(_string(choices=ARRIVALS), "random"),
    }
)

_STYLE = _Table(
    {
        "name": _Key(_string(nonempty=True)),
        "alpha": _Key(_alpha),
        "probability": _Key(_number(ge=0.0)),
    }
)

_SCHEMA = _Table(
    {
        "name": _Key(_string(nonempty=True), None),  # None: the file's stem
        "description": _Key(_string(), ""),
        "network": _Table(
            {
                "net_file": _Key(_existing_file),  # required; a SUMO configuration may supply it
                "sumocfg": _Key(_optional_file, None),
                "throughput_edge": _Key(_optional_name, None),
                "count_edges": _Key(_name_list("edge id", "an"), None),  # None: [throughput_edge] or []
                "throughput_pos_m": _positive(100.0),
            }
        ),
        "simulation": _Table(
            {
                "step_length_s": _Key(_number(gt=0.0, le=1.0), 0.1),
                "begin_s": _Key(_number(ge=0.0), 0.0),
                "duration_s": _positive(600.0),
                "warmup_s": _Key(_number(ge=0.0), 120.0),
                # SUMO reads --seed as a 32-bit signed integer.
                "seed": _Key(_integer(ge=0, le=2**31 - 1), 42),
                "time_to_teleport_s": _Key(_teleport, 300.0),
                "sumo_args": _Key(_sumo_args, ()),
            }
        ),
        "demand": _Table(
            {
                "route_file": _Key(_optional_file, None),
                "route_files": _Key(_file_list, None),  # None: absent (route_file may be given)
                "additional_files": _Key(_file_list, ()),
                "flows": _ArrayOf(_FLOW),
                "vtypes": _MapOf(_VTYPE, what="vtype", default=lambda: {"car": {}}),
            }
        ),
        "control": _Table(
            {
                "controller": _Key(_string(choices=CONTROLLERS), "pcbf-adaptive"),
                "penetration": _Key(_number(ge=0.0, le=1.0), 0.5),
                "r_safe_m": _positive(7.5),
                "a_min_mps2": _Key(_number(lt=0.0), -4.5),
                "a_max_mps2": _positive(2.5),
                "horizon_m": _positive(250.0),
                "backend": _Key(_string(choices=BACKENDS), "exact"),
                "cbf_gamma": _positive(0.5),
                "styles": _ArrayOf(_STYLE),
                "vehicle_styles": _MapOf(_Key(_string(nonempty=True)), what="vehicle"),
                "vtypes": _Key(_name_list("vType id"), ()),
                "barrier": _Key(_string(choices=BARRIERS), "distance"),
                "braking_ego": _Key(_string(choices=BRAKING_EGO), "emergency"),
                "lane_changes": _Key(_string(choices=("route", "all")), "all"),
            }
        ),
        "nominal": _Table(
            {
                "desired_speed": _Key(_desired_speed, "lane"),
                "gain_per_s": _positive(0.5),
                "accel_mps2": _positive(1.5),
                "decel_mps2": _positive(2.0),
                "time_gap_s": _Key(_number(ge=0.0), 1.5),
                "standstill_gap_m": _Key(_number(ge=0.0), 2.5),
                "gap_gain_per_s2": _positive(0.25),
                "speed_gain_per_s": _Key(_number(ge=0.0), 0.8),
                "keep_headway": _Key(_boolean, True),
            }
        ),
        "estimator": _Table(
            {
                "enabled": _Key(_boolean, True),
                "q": _Key(_integer(ge=1, le=6), 3),
                "ridge": _positive(1e-18),
                "envelope_tol": _Key(_number(gt=0.0, lt=1.0), 1e-9),
                "window": _Key(_integer(ge=2), 24),  # >= q + 1, checked below
                "converge_tol": _positive(1e-6),
                "converge_updates": _Key(_integer(ge=1), 3),
                "targets": _Key(_string(choices=("partners", "all")), "partners"),
                "noise_sigmas": _positive(3.0),
                "converge_rel_se": _Key(_number(gt=0.0, lt=1.0), 0.02),
            }
        ),
        "disturbance": _Table(
            {
                "rate_per_vehicle_hour": _Key(_number(ge=0.0), 0.0),
                "decel_mps2": _positive(6.0),
                "duration_s": _positive(2.0),
            }
        ),
        "observation": _Table(
            {
                "position_noise_m": _Key(_number(ge=0.0), 0.0),
                "speed_noise_mps": _Key(_number(ge=0.0), 0.0),
                "latency_s": _Key(_number(ge=0.0, le=10.0), 0.0),  # a multiple of the step, checked below
                "dropout": _Key(_number(ge=0.0, lt=1.0), 0.0),
                "margin_sigmas": _positive(3.0),
                "smoothing_s": _positive(0.3),
            }
        ),
        "adaptive": _Table(
            {
                "reference_gap_m": _positive(15.0),  # > control.r_safe_m, checked below
                "default": _Key(_string(), ""),
                "response": _MapOf(_Key(_string(nonempty=True)), what="style"),
                "pairwise_row": _Key(_boolean, False),
                "vehicles": _Key(_name_list("vehicle id"), ()),
            }
        ),
        "output": _Table(
            {
                "trajectories": _Key(_boolean, True),
                "trajectory_every": _Key(_integer(ge=1), 1),
                "sumo_outputs": _Key(_boolean, True),
            }
        ),
    }
)

# vType attributes that a named key already sets: ``extra`` may not set them a second time.
_VTYPE_ATTRIBUTES: dict[str, str] = {
    "id": "the table name",
    "length": "length_m",
    "minGap": "min_gap_m",
    "accel": "accel_mps2",
    "decel": "decel_mps2",
    "emergencyDecel": "emergency_decel_mps2",
    "maxSpeed": "max_speed_mps",
    "sigma": "sigma",
    "tau": "tau_s",
    "speedFactor": "speed_factor",
    "speedDev": "speed_dev",
    "carFollowModel": "car_follow_model",
    "color": "color",
}
_XML_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.:-]*")


def _iter_schema_keys(node: _Node = _SCHEMA, prefix: str = "") -> Iterator[str]:
    """Every key of the schema as a dotted path (``demand.flows[].id``, ``demand.vtypes.<name>``)."""
    if isinstance(node, _Table):
        for name, child in node.keys.items():
            path = _join(prefix, name)
            if isinstance(child, _Key):
                yield path
            else:
                yield from _iter_schema_keys(child, path)
    elif isinstance(node, _ArrayOf):
        yield from _iter_schema_keys(node.item, prefix + "[]")
    elif isinstance(node, _MapOf):
        entry = f"{prefix}.<{node.what}>"
        if isinstance(node.value, _Key):
            yield entry
        else:
            yield from _iter_schema_keys(node.value, entry)


# --- Walking the schema -------------------------------------------------------------------------
def _check_node(node: _Node, value: object, key: str, ctx: _Context) -> Any:
    if isinstance(node, _Key):
        try:
            return node.check(value, ctx)
        except _Invalid as bad:
            raise ScenarioError(ctx.file, key + bad.at, bad.problem) from None
    if isinstance(node, _Table):
        return _check_table(node, value, key, ctx)
    if isinstance(node, _ArrayOf):
        if not isinstance(value, list):
            raise ScenarioError(ctx.file, key, f"expected a list of tables ([[{key}]]), got {_show(value)}")
        return [_check_table(node.item, item, f"{key}[{index}]", ctx) for index, item in enumerate(value)]
    if not isinstance(value, dict):
        raise ScenarioError(ctx.file, key, f"expected a table, got {_show(value)}")
    checked: dict[str, Any] = {}
    for name, item in value.items():
        if not isinstance(name, str) or not name.strip():
            raise ScenarioError(
                ctx.file, _join(key, str(name)), f"{node.what} name must be a non-empty string"
            )
        checked[name] = _check_node(node.value, item, _join(key, name), ctx)
    return checked


def _check_table(table: _Table, value: object, key: str, ctx: _Context) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ScenarioError(ctx.file, key or None, f"expected a table, got {_show(value)}")
    # Unknown keys first: a typo would otherwise surface as a confusing "required key missing".
    for name in value:
        if name not in table.keys:
            name = str(name)  # only a dict built in Python can have a non-string key
            raise ScenarioError(ctx.file, _join(key, name), f"unknown key{_unknown_hint(name, table)}")
    checked: dict[str, Any] = {}
    for name, child in table.keys.items():
        raw = value.get(name)
        path = _join(key, name)
        if raw is None:  # absent (None only comes from dicts, TOML has no null: the same thing)
            if isinstance(child, _Key):
                if child.default is _REQUIRED:
                    raise ScenarioError(ctx.file, path, "required key missing")
                checked[name] = child.default
                continue
            raw = _empty(child)
        checked[name] = _check_node(child, raw, path, ctx)
    return checked


def _unknown_hint(name: str, table: _Table) -> str:
    return _suggest(name, table.keys) or f" (allowed: {', '.join(table.keys)})"


def _empty(node: _Node) -> dict[str, Any] | list[Any]:
    """The raw content of an absent table or array (before validation)."""
    if isinstance(node, _ArrayOf):
        return []
    if isinstance(node, _MapOf):
        return node.default()
    return {}


# --- Overrides ----------------------------------------------------------------------------------
_INDEX = re.compile(r"[0-9]+")


def parse_override(text: str) -> tuple[str, object]:
    """Split ``"dotted.key=VALUE"`` into the key and the value.

    VALUE is read as a TOML value (``0.3``, ``true``, ``[0.2, 1e-6]``, ``"text"``,
    ``{name = "a", alpha = [0.1], probability = 1.0}``); when it is not valid TOML it is taken as a
    bare string, so ``control.controller=pcbf`` needs no quotes. Raises :class:`ScenarioError`
    (key ``--set``) when there is no ``=`` or no key.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep:
        raise ScenarioError(None, "--set", f"expected KEY=VALUE, got {text!r} (no '=')")
    if not key:
        raise ScenarioError(None, "--set", f"expected KEY=VALUE, got {text!r} (no key before '=')")
    try:
        document = tomllib.loads("v = " + raw)
    except tomllib.TOMLDecodeError:
        return key, raw.strip()
    # "1\nx = 2" is valid TOML with a second key: that is not one value, so it stays a string.
    if set(document) != {"v"}:
        return key, raw.strip()
    return key, document["v"]


def _override_pairs(overrides: Iterable[str | tuple[str, object]]) -> list[tuple[str, object, str]]:
    """``(key, value, text)`` for each override; ``text`` is how it is quoted in messages."""
    pairs: list[tuple[str, object, str]] = []
    for item in overrides:
        if isinstance(item, str):
            key, value = parse_override(item)
            pairs.append((key, value, item.strip()))
        else:
            key, value = item
            pairs.append((key, value, f"{key}={_show(value)}"))
    return pairs


def apply_overrides(data: Mapping[str, Any], overrides: Iterable[str | tuple[str, object]]) -> dict[str, Any]:
    """A copy of the raw scenario ``data`` with ``overrides`` set (``data`` is not changed).

    Each override is a ``"dotted.key=VALUE"`` string (see :func:`parse_override`) or a
    ``(dotted_key, value)`` pair. Missing tables are created; entries of an array of tables are
    addressed by index (``control.styles.0.alpha``), and the index one past the last entry appends
    a new entry. Keys the schema does not know are refused with a did-you-mean, as in a file; the
    values are checked later, when the scenario is validated.
    """
    return _apply_pairs(data, _override_pairs(overrides))


def _apply_pairs(data: Mapping[str, Any], pairs: Iterable[tuple[str, object, str]]) -> dict[str, Any]:
    # A deep copy: the caller's data (maybe reused for several runs of a sweep) stays as it was.
    result = copy.deepcopy(dict(data))
    for key, value, text in pairs:
        _set_override(result, key, value, text)
    return result


def _display_key(segments: Sequence[str]) -> str:
    """The dotted key of an override path as error messages write it (``control.styles[0].alpha``)."""
    node: _Node | None = _SCHEMA
    shown = ""
    for segment in segments:
        if isinstance(node, _ArrayOf) and _INDEX.fullmatch(segment):
            shown, node = f"{shown}[{int(segment)}]", node.item
        elif isinstance(node, _Table):
            shown, node = _join(shown, segment), node.keys.get(segment)
        elif isinstance(node, _MapOf):
            shown, node = _join(shown, segment), node.value
        else:
            shown, node = _join(shown, segment), None
    return shown


def _set_override(data: dict[str, Any], dotted: str, value: object, text: str) -> None:
    where = f"(in --set {text})"
    segments = dotted.split(".")
    if any(not segment.strip() for segment in segments):
        raise ScenarioError(None, "--set", f"empty part in key {dotted!r}")
    node: _Node = _SCHEMA
    container: Any = data
    shown = ""
    for position, segment in enumerate(segments):
        last = position == len(segments) - 1
        if isinstance(node, _ArrayOf):
            if not _INDEX.fullmatch(segment):
                raise ScenarioError(
                    None, shown, f"expected an entry index (0, 1, ...) after {shown}, got {segment!r} {where}"
                )
            index = int(segment)
            shown = f"{shown}[{index}]"
            if index > len(container):
                raise ScenarioError(
                    None,
                    shown,
                    f"no such entry: there are {len(container)}; index {len(container)} appends one {where}",
                )
            if last:
                if index == len(container):
                    container.append(value)
                else:
                    container[index] = value
                return
            if index == len(container):
                container.append({})
            child: _Node = node.item
            slot: Any = index
        elif isinstance(node, _Table):
            if segment not in node.keys:
                raise ScenarioError(
                    None, _join(shown, segment), f"unknown key{_unknown_hint(segment, node)} {where}"
                )
            child = node.keys[segment]
            shown = _join(shown, segment)
            slot = segment
        elif isinstance(node, _MapOf):
            child = node.value
            shown = _join(shown, segment)
            slot = segment
        else:  # internal: a _Key never becomes the current node (checked below before descending)
            raise AssertionError(node)
        if last:
            container[slot] = value
            return
        if isinstance(child, _Key):
            raise ScenarioError(None, shown, f"is a value, not a table: cannot set {dotted!r} {where}")
        current = container[slot] if isinstance(slot, int) else container.get(slot)
        if current is None:
            current = _empty(child)
            container[slot] = current
        wanted = list if isinstance(child, _ArrayOf) else dict
        if not isinstance(current, wanted):
            kind = "a list of tables" if wanted is list else "a table"
            raise ScenarioError(None, shown, f"expected {kind}, got {_show(current)} {where}")
        container = current
        node = child


# --- Building and cross-checks ------------------------------------------------------------------
def _read_network_edges(path: Path) -> dict[str, float]:
    """Edge id -> length of its shortest lane [m], for every normal (non-internal) edge of a net."""
    opener = gzip.open if path.suffix == ".gz" else open
    try:
        with opener(path, "rb") as stream:
            root = ET.parse(stream).getroot()
    except (ET.ParseError, OSError, EOFError) as error:
        raise _Invalid(f"not a SUMO network: {_display_path(path)} ({error})") from None
    if root.tag != "net":
        raise _Invalid(f"not a SUMO network: {_display_path(path)} (root element <{root.tag}>, not <net>)")
    edges: dict[str, float] = {}
    for edge in root.findall("edge"):
        edge_id = edge.get("id")
        if edge_id is None or edge.get("function", "normal") != "normal":
            continue
        lengths = []
        for lane in edge.findall("lane"):
            try:
                lengths.append(float(lane.get("length", "inf")))
            except ValueError:
                continue  # a malformed length is SUMO's to report; it does not hide the edge
        edges[edge_id] = min(lengths, default=math.inf)
    return edges


def _close(word: str, options: Iterable[str]) -> str:
    """`` (did you mean 'a', 'b' or 'c'?)`` with up to three close matches, else ``""``."""
    matches = difflib.get_close_matches(word, list(options), n=3, cutoff=0.6)
    if not matches:
        return ""
    quoted = [repr(match) for match in matches]
    listed = quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]
    return f" (did you mean {listed}?)"


def _declared_vtypes(files: Iterable[Path]) -> set[str] | None:
    """The ids of every ``<vType>`` and ``<vTypeDistribution>`` in SUMO route/additional files.

    ``None`` when a file cannot be read as XML: SUMO reports that itself when it loads the file.
    """
    found: set[str] = set()
    for path in files:
        opener = gzip.open if path.suffix == ".gz" else open
        try:
            with opener(path, "rb") as stream:
                for _event, element in ET.iterparse(stream, events=("end",)):
                    if element.tag in ("vType", "vTypeDistribution") and element.get("id"):
                        found.add(element.get("id", ""))
                    if element.tag not in ("vType", "vTypeDistribution"):
                        element.clear()  # big route files: keep memory flat
        except (ET.ParseError, OSError, EOFError):
            return None
    return found


def _demand_vtypes(demand: DemandConfig) -> set[str] | None:
    """The vType ids vehicles of this demand can have (``None``: unknown, no check)."""
    declared = _declared_vtypes(demand.route_files + demand.additional_files)
    if declared is None:
        return None
    own = set(demand.vtypes) if demand.flows else set()
    return own | declared | SUMO_DEFAULT_VTYPES


def _style_names(styles: Sequence[StyleConfig]) -> list[str]:
    return [style.name for style in styles]


def baseline_type_id(vtype: str, controller: str) -> str:
    """The id of the copy of ``vtype`` that SUMO's ACC / CACC drives (``car`` -> ``car@cacc``)."""
    return f"{vtype}@{controller.removeprefix('sumo-')}"


def _build(raw: Mapping[str, Any], ctx: _Context) -> Scenario:
    v = _check_table(_SCHEMA, dict(raw), "", ctx)

    def fail(key: str, problem: str) -> ScenarioError:
        return ScenarioError(ctx.file, key, problem)

    # Network and simulation.
    net_raw = v["network"]
    listed: tuple[str, ...] = net_raw["count_edges"] or ()
    first = (net_raw["throughput_edge"],) if net_raw["throughput_edge"] is not None else ()
    network = NetworkConfig(
        net_file=net_raw["net_file"],
        throughput_edge=net_raw["throughput_edge"],
        throughput_pos_m=net_raw["throughput_pos_m"],
        count_edges=tuple(dict.fromkeys(first + listed)),
        sumocfg=net_raw["sumocfg"],
    )
    try:
        edges = _read_network_edges(network.net_file)
    except _Invalid as bad:
        raise fail("network.net_file", bad.problem) from None
    net_shown = _display_path(network.net_file)
    if network.throughput_edge is not None and network.throughput_edge not in edges:
        raise fail(
            "network.throughput_edge",
            f"edge {network.throughput_edge!r} is not in {net_shown}"
            f"{_suggest(network.throughput_edge, edges)}",
        )
    for index, edge in enumerate(listed):
        if edge not in edges:
            raise fail(
                f"network.count_edges[{index}]", f"edge {edge!r} is not in {net_shown}{_close(edge, edges)}"
            )
    if network.count_edges:
        shortest = min(network.count_edges, key=lambda edge: edges[edge])
        if network.throughput_pos_m > edges[shortest]:
            raise fail(
                "network.throughput_pos_m",
                f"must be <= {_fmt(edges[shortest])} (the length of edge {shortest!r}), "
                f"got {_show(network.throughput_pos_m)}",
            )
    simulation = SimulationConfig(**v["simulation"])
    if not simulation.warmup_s < simulation.duration_s:
        raise fail(
            "simulation.warmup_s",
            f"must be < simulation.duration_s = {_fmt(simulation.duration_s)}, "
            f"got {_show(simulation.warmup_s)}",
        )

    # Demand.
    demand_raw = v["demand"]
    vtypes: dict[str, VTypeConfig] = {}
    for name, fields in demand_raw["vtypes"].items():
        vtype = VTypeConfig(**fields)
        key = _join("demand.vtypes", name)
        if vtype.emergency_decel_mps2 < vtype.decel_mps2:
            raise fail(
                f"{key}.emergency_decel_mps2",
                f"must be >= {key}.decel_mps2 = {_fmt(vtype.decel_mps2)}, "
                f"got {_show(vtype.emergency_decel_mps2)}",
            )
        for attribute in vtype.extra:
            if attribute in _VTYPE_ATTRIBUTES:
                raise fail(
                    _join(f"{key}.extra", attribute),
                    f"is already set by {key}.{_VTYPE_ATTRIBUTES[attribute]}; set it there",
                )
            if not _XML_NAME.fullmatch(attribute):
                raise fail(_join(f"{key}.extra", attribute), "is not a valid SUMO (XML) attribute name")
        vtypes[name] = vtype
    if not vtypes:
        raise fail("demand.vtypes", "at least one vtype is needed (add a [demand.vtypes.<name>] table)")
    flows = tuple(FlowConfig(**fields) for fields in demand_raw["flows"])
    first_index: dict[str, int] = {}
    for index, flow in enumerate(flows):
        key = f"demand.flows[{index}]"
        if flow.id in first_index:
            raise fail(
                f"{key}.id", f"duplicate flow id {flow.id!r} (also demand.flows[{first_index[flow.id]}])"
            )
        first_index[flow.id] = index
        if flow.vtype not in vtypes:
            raise fail(
                f"{key}.vtype",
                f"unknown vtype {flow.vtype!r}{_suggest(flow.vtype, vtypes)}; vtypes are: {_names(vtypes)}",
            )
        for position, edge in enumerate(flow.route):
            if edge not in edges:
                raise fail(
                    f"{key}.route[{position}]", f"edge {edge!r} is not in {net_shown}{_suggest(edge, edges)}"
                )
    route_file: Path | None = demand_raw["route_file"]
    listed_routes: tuple[Path, ...] | None = demand_raw["route_files"]
    if route_file is not None and listed_routes:
        raise fail(
            "demand.route_files",
            "set demand.route_file or demand.route_files, not both (route_files takes a list)",
        )
    route_files = (route_file,) if route_file is not None else (listed_routes or ())
    additional_files: tuple[Path, ...] = demand_raw["additional_files"]
    if network.sumocfg is not None and flows:
        raise fail(
            "demand.flows",
            f"must be empty with a SUMO configuration ({_display_path(network.sumocfg)}): "
            "its route and additional files are the demand",
        )
    if route_files and flows:
        which = "route_file" if route_file is not None else "route_files"
        raise fail(
            "demand.flows",
            f"must be empty when demand.{which} is given (the route files define the whole demand)",
        )
    if not route_files and not flows and not additional_files:
        if network.sumocfg is not None:
            raise fail(
                "demand",
                f"no traffic: the SUMO configuration {_display_path(network.sumocfg)} has no "
                "route-files or additional-files",
            )
        raise fail("demand", "no traffic: add [[demand.flows]] tables or set demand.route_file")
    demand = DemandConfig(
        route_files=route_files, flows=flows, vtypes=vtypes, additional_files=additional_files
    )

    # Control.
    control_raw = v["control"]
    styles = tuple(StyleConfig(**fields) for fields in control_raw["styles"])
    control = ControlConfig(**{**control_raw, "styles": styles})
    seen: dict[str, int] = {}
    for index, style in enumerate(styles):
        if style.name in seen:
            raise fail(
                f"control.styles[{index}].name",
                f"duplicate style name {style.name!r} (also control.styles[{seen[style.name]}])",
            )
        seen[style.name] = index
    if control.controller in STYLE_CONTROLLERS and not styles:
        raise fail(
            "control.styles",
            f"at least one style is needed for controller {control.controller!r} (add [[control.styles]])",
        )
    if styles:
        total = math.fsum(style.probability for style in styles)
        if abs(total - 1.0) > PROBABILITY_SUM_TOL:
            shares = " + ".join(f"{style.name} {_fmt(style.probability)}" for style in styles)
            raise fail("control.styles", f"probabilities must sum to 1, got {total!r} ({shares})")

    nominal = NominalConfig(**v["nominal"])

    estimator = EstimatorSettings(**v["estimator"])
    if estimator.window < estimator.q + 1:
        raise fail(
            "estimator.window",
            f"must be >= estimator.q + 1 = {estimator.q + 1}, got {estimator.window}",
        )
    if control.controller in ADAPTIVE_CONTROLLERS and estimator.enabled:
        for index, style in enumerate(styles):
            # Trailing zero weights do not count: [0.1, 0, 0, 0] is the linear style.
            terms = max((p + 1 for p, weight in enumerate(style.alpha) if weight > 0), default=0)
            if terms > estimator.q:
                raise fail(
                    f"control.styles[{index}].alpha",
                    f"has {terms} terms but estimator.q = {estimator.q} fits only {estimator.q}: the "
                    f"estimator could not identify this style; raise estimator.q or shorten alpha",
                )

    adaptive = AdaptiveConfig(**v["adaptive"])
    if not adaptive.reference_gap_m > control.r_safe_m:
        raise fail(
            "adaptive.reference_gap_m",
            f"must be > control.r_safe_m = {_fmt(control.r_safe_m)}, got {_show(adaptive.reference_gap_m)}",
        )
    names = _style_names(styles)
    if adaptive.default and adaptive.default not in names:
        raise fail(
            "adaptive.default",
            f"{adaptive.default!r} is not a style name{_suggest(adaptive.default, names)}; "
            f"styles are: {_names(names)}",
        )
    for neighbour, answer in adaptive.response.items():
        for what, name in (("neighbour style", neighbour), ("answer", answer)):
            if name not in names:
                raise fail(
                    _join("adaptive.response", neighbour),
                    f"{what} {name!r} is not a style name{_suggest(name, names)}; "
                    f"styles are: {_names(names)}",
                )

    for vehicle, style in control.vehicle_styles.items():
        if style not in names:
            raise fail(
                _join("control.vehicle_styles", vehicle),
                f"{style!r} is not a style name{_suggest(style, names)}; styles are: {_names(names)}",
            )
    if control.vtypes:
        known = _demand_vtypes(demand)
        if known is not None:
            for index, vtype_id in enumerate(control.vtypes):
                if vtype_id not in known:
                    shown = sorted(known - SUMO_DEFAULT_VTYPES)
                    listing = _names(shown[:12]) + (", ..." if len(shown) > 12 else "")
                    raise fail(
                        f"control.vtypes[{index}]",
                        f"vType {vtype_id!r} is not defined by the demand{_close(vtype_id, known)}; "
                        f"its vTypes are: {listing}",
                    )

    output = OutputConfig(**v["output"])

    observation = ObservationModel(**v["observation"])
    steps = observation.latency_s / simulation.step_length_s
    if abs(steps - round(steps)) > 1e-6:
        raise fail(
            "observation.latency_s",
            f"must be a whole number of steps of simulation.step_length_s = "
            f"{_fmt(simulation.step_length_s)}, got {_show(observation.latency_s)}",
        )

    disturbance = DisturbanceConfig(**v["disturbance"])

    if v["name"] is not None:
        scenario_name = v["name"]
    else:
        scenario_name = ctx.source.stem if ctx.source is not None else "scenario"
    return Scenario(
        name=scenario_name,
        description=v["description"],
        source=ctx.source,
        network=network,
        simulation=simulation,
        demand=demand,
        control=control,
        nominal=nominal,
        estimator=estimator,
        adaptive=adaptive,
        output=output,
        observation=observation,
        disturbance=disturbance,
    )


def _attribute_to_override(
    error: ScenarioError,
    file: Path | None,
    pairs: Sequence[tuple[str, object, str]],
    from_config: Mapping[str, str] | None = None,
) -> ScenarioError:
    """The error with ``file`` and, when an override (or the SUMO configuration) set the bad key,
    which ``--set`` it was (or which option of the configuration)."""
    problem = error.problem
    if error.key is not None:
        for key, _value, text in reversed(pairs):  # the last override of a key is the one in effect
            shown = _display_key(key.split("."))
            if error.key == shown or error.key.startswith((shown + ".", shown + "[")):
                problem = f"{problem} (in --set {text})"
                break
        else:
            for key, origin in (from_config or {}).items():
                if error.key == key or error.key.startswith((key + ".", key + "[")):
                    problem = f"{problem} (from {origin})"
                    break
            else:
                if error.key == "simulation.warmup_s" and "simulation.duration_s" in (from_config or {}):
                    problem = (
                        f"{problem} (simulation.duration_s is from {from_config['simulation.duration_s']})"
                    )
    return ScenarioError(file, error.key, problem)


def _touched(pairs: Sequence[tuple[str, object, str]], dotted: str) -> bool:
    """Whether an override sets ``dotted``, a table above it or an entry below it."""
    return any(
        key == dotted or dotted.startswith(key + ".") or key.startswith(dotted + ".") for key, _v, _t in pairs
    )


def _resolve_raw_path(value: object, ctx: _Context) -> Path | None:
    """A raw path value resolved like the schema would, or ``None`` when it is not a usable path."""
    if not isinstance(value, str) or not value.strip():
        return None
    try:
        given = Path(value).expanduser()
        return (given if given.is_absolute() else ctx.base_dir / given).resolve()
    except (OSError, ValueError, RuntimeError):
        return None


def _merge_sumocfg(
    merged: dict[str, Any],
    pairs: Sequence[tuple[str, object, str]],
    cfg: SumoConfig,
    shown: str,
    config_wins: bool,
    ctx: _Context,
) -> dict[str, str]:
    """Put the SUMO configuration's values into the raw scenario ``merged`` (in place).

    A key that an override sets keeps the override's value. Otherwise the configuration's value
    replaces the data's (``config_wins``: a scenario file) or fills it in only where the data has
    none (``scenario_from_dict``: data as run). Returns dotted key -> where its value came from.
    """
    origin: dict[str, str] = {}

    def table(name: str) -> dict[str, Any] | None:
        section = merged.setdefault(name, {})
        return section if isinstance(section, dict) else None  # not a table: validation says so

    def put(section_name: str, key: str, value: object, option: str) -> bool:
        dotted = f"{section_name}.{key}"
        section = table(section_name)
        if section is None or _touched(pairs, dotted):
            return False
        if config_wins or section.get(key) is None:
            section[key] = value
            origin[dotted] = f"{shown}: {option} {cfg.options.get(option, value)!r}"
            return True
        return False

    network = table("network")
    if cfg.net_file is not None and network is not None:
        before = _resolve_raw_path(network.get("net_file"), ctx)
        if put("network", "net_file", str(cfg.net_file), "net-file") and before not in (None, cfg.net_file):
            # The file's counting edges belong to the file's network, not to the configuration's.
            for key in ("throughput_edge", "count_edges"):
                if not _touched(pairs, f"network.{key}"):
                    network.pop(key, None)

    demand = table("demand")
    if demand is not None:
        routes_set = _touched(pairs, "demand.route_file") or _touched(pairs, "demand.route_files")
        has_routes = demand.get("route_file") not in (None, "") or demand.get("route_files") is not None
        if cfg.route_files and not routes_set and (config_wins or not has_routes):
            demand.pop("route_file", None)
            demand["route_files"] = [str(path) for path in cfg.route_files]
            origin["demand.route_files"] = f"{shown}: route-files {cfg.options['route-files']!r}"
        if cfg.additional_files:
            put(
                "demand", "additional_files", [str(path) for path in cfg.additional_files], "additional-files"
            )
        if config_wins and not _touched(pairs, "demand.flows"):
            demand["flows"] = []  # the configuration's route files are the demand

    if cfg.step_length_s is not None:
        put("simulation", "step_length_s", cfg.step_length_s, "step-length")
    if cfg.begin_s is not None:
        put("simulation", "begin_s", cfg.begin_s, "begin")
    if cfg.time_to_teleport_s is not None:
        # SUMO: a non-positive time-to-teleport never teleports; the scenario writes that as -1.
        teleport = cfg.time_to_teleport_s if cfg.time_to_teleport_s > 0 else -1.0
        put("simulation", "time_to_teleport_s", teleport, "time-to-teleport")
    if cfg.seed is not None:
        put("simulation", "seed", cfg.seed, "seed")
    if cfg.end_s is not None:
        simulation = table("simulation")
        begin = simulation.get("begin_s", 0.0) if simulation is not None else 0.0
        if isinstance(begin, int | float) and not isinstance(begin, bool):
            duration = cfg.end_s - begin
            if put("simulation", "duration_s", duration, "end"):
                origin["simulation.duration_s"] = (
                    f"{shown}: end {cfg.options['end']!r} - begin {_fmt(begin)} = {_fmt(duration)}"
                )
    return origin


def _scenario(
    data: Mapping[str, Any],
    file: Path | None,
    overrides: Sequence[str | tuple[str, object]],
    sumocfg: str | os.PathLike[str] | None,
    config_wins: bool,
) -> Scenario:
    resolved = None if file is None else file.expanduser().resolve()
    ctx = _Context(
        file=file, base_dir=resolved.parent if resolved is not None else Path.cwd(), source=resolved
    )
    try:
        pairs = _override_pairs(overrides)
        merged = _apply_pairs(data, pairs)
    except ScenarioError as error:
        raise ScenarioError(file, error.key, error.problem) from None

    # Which SUMO configuration: --sumocfg (relative to the working directory) beats network.sumocfg.
    cfg_path: Path | None = None
    shown = ""
    if sumocfg is not None:
        given = Path(sumocfg)
        try:
            cfg_path = given.expanduser().resolve()
            is_file = cfg_path.is_file()
        except (OSError, ValueError, RuntimeError) as error:
            raise ScenarioError(None, "--sumocfg", f"not a usable path: {str(given)!r} ({error})") from None
        if not is_file:
            what = "is a folder, not a file" if cfg_path.is_dir() else "file not found"
            raise ScenarioError(None, "--sumocfg", f"{what}: {given}")
        shown = str(given)
        network = merged.setdefault("network", {})
        if isinstance(network, dict):
            network["sumocfg"] = str(cfg_path)
    else:
        network = merged.get("network")
        raw = network.get("sumocfg") if isinstance(network, dict) else None
        if raw is not None:
            try:
                cfg_path = _check_node(_SCHEMA.keys["network"].keys["sumocfg"], raw, "network.sumocfg", ctx)  # type: ignore[union-attr]
            except ScenarioError as error:
                raise _attribute_to_override(error, file, pairs) from None
            if cfg_path is not None:
                shown = _display_path(cfg_path)
    from_config: dict[str, str] = {}
    if cfg_path is not None:
        network = merged.get("network")
        net_given = _touched(pairs, "network.net_file") or (
            not config_wins and isinstance(network, dict) and network.get("net_file") is not None
        )
        cfg = read_sumocfg(cfg_path, shown=shown, require_net_file=not net_given)
        from_config = _merge_sumocfg(merged, pairs, cfg, shown, config_wins, ctx)
    try:
        return _build(merged, ctx)
    except ScenarioError as error:
        raise _attribute_to_override(error, file, pairs, from_config) from None


def scenario_from_dict(
    data: Mapping[str, Any],
    source: str | os.PathLike[str] | None = None,
    overrides: Sequence[str | tuple[str, object]] = (),
    sumocfg: str | os.PathLike[str] | None = None,
) -> Scenario:
    """Validate raw scenario ``data`` (as read from TOML) into a :class:`Scenario`.

    ``source`` is the file the data came from: relative paths resolve against its folder (else
    against the working directory), the name defaults to its stem, and messages start with it.

    ``data`` counts as the scenario as it stands (e.g. the ``scenario`` of a run's summary.json,
    see :func:`scenario_to_dict`): with a SUMO configuration (``network.sumocfg`` or ``sumocfg``,
    relative to the working directory), the configuration only fills in what ``data`` and the
    overrides leave unset. :func:`load_scenario` is where a configuration beats a scenario file.
    """
    file = None if source is None else Path(source)
    return _scenario(data, file, overrides, sumocfg, config_wins=False)


def load_scenario(
    path: str | os.PathLike[str] | None = None,
    overrides: Sequence[str | tuple[str, object]] = (),
    sumocfg: str | os.PathLike[str] | None = None,
) -> Scenario:
    """Read, override and validate a scenario file (``None``: the default, ``scenarios/onramp.toml`` of
    the working directory if there is one, else the shipped copy).

    ``overrides`` are ``"dotted.key=VALUE"`` strings (the command line's ``--set``), applied before
    validation. ``sumocfg`` is a SUMO configuration file relative to the working directory (the
    command line's ``--sumocfg``); it has the meaning of the key ``network.sumocfg`` (whose path is
    relative to the scenario file) and takes its place when both are given.

    With a SUMO configuration, every value it sets beats the scenario file, and an override beats
    the configuration (``--set`` > configuration > scenario file > defaults): ``net-file`` ->
    ``network.net_file``; ``route-files`` -> ``demand.route_files`` (and ``demand.route_file`` is
    dropped); ``additional-files`` -> ``demand.additional_files``; ``step-length`` ->
    ``simulation.step_length_s``; ``begin`` -> ``simulation.begin_s``; ``end`` ->
    ``simulation.duration_s = end - begin_s``; ``time-to-teleport`` ->
    ``simulation.time_to_teleport_s`` (<= 0 becomes -1); ``seed`` -> ``simulation.seed``. The
    file's ``[[demand.flows]]`` are not used, and when the configuration's network is another one
    than the file's ``net_file``, neither are the file's ``throughput_edge`` and ``count_edges``.

    Raises :class:`ScenarioError` for every problem with the file, the overrides or the
    configuration (then it names the ``.sumocfg`` file and the SUMO option).
    """
    # A user's own configuration with the default control settings is named after the
    # configuration (outputs go to runs/<its name> by default), unless the name is set.
    named_by_config = path is None and sumocfg is not None
    if path is None:
        try:
            path = working_default_scenario()
        except FileNotFoundError as error:
            raise ScenarioError(None, None, str(error)) from None
    file = Path(path)
    try:
        with file.expanduser().open("rb") as stream:
            data = tomllib.load(stream)
    except FileNotFoundError:
        raise ScenarioError(file, None, "scenario file not found") from None
    except IsADirectoryError:
        raise ScenarioError(file, None, "is a folder, not a scenario file") from None
    except tomllib.TOMLDecodeError as error:
        raise ScenarioError(file, None, f"invalid TOML: {error}") from None
    except UnicodeDecodeError as error:
        raise ScenarioError(file, None, f"not UTF-8 text: {error}") from None
    except OSError as error:
        raise ScenarioError(file, None, f"cannot read: {error.strerror or error}") from None
    if named_by_config and not any(_names_key(o, "name") for o in overrides):
        data = {**data, "name": Path(sumocfg).name.removesuffix(".sumocfg")}
    return _scenario(data, file, overrides, sumocfg, config_wins=True)


def _names_key(override: str | tuple[str, object], key: str) -> bool:
    """Whether an override (``"key=VALUE"`` or ``(key, value)``) sets ``key``."""
    name = override[0] if isinstance(override, tuple) else override.split("=", 1)[0]
    return name.strip() == key


def _plain(value: object) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {field.name: _plain(getattr(value, field.name)) for field in dataclasses.fields(value)}
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, tuple | list):
        return [_plain(item) for item in value]
    if isinstance(value, dict):
        return {str(key): _plain(item) for key, item in value.items()}
    return value


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """The scenario as a plain JSON-able dict (paths as absolute strings), for provenance.

    Its keys are the TOML schema's plus ``source``; without ``source`` it is valid input to
    :func:`scenario_from_dict` and gives back an equal scenario. Absent values are ``None``
    (``network.throughput_edge``, ``network.sumocfg``); the route files are always listed under
    ``demand.route_files`` (``demand.route_file`` is not written). With a SUMO configuration the
    dict holds the values that were merged from it, so it records the scenario as it ran.
    """
    return _plain(scenario)


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


def describe_scenario(scenario: Scenario) -> list[str]:
    """What a validated scenario runs, one aspect a line (``sumo-pcbf check`` prints these).

    With a SUMO configuration, the first line says which values were taken from it.
    """
    net, sim, demand, control = scenario.network, scenario.simulation, scenario.demand, scenario.control
    lines: list[str] = []
    if net.sumocfg is not None:
        cfg = read_sumocfg(net.sumocfg, shown=_display_path(net.sumocfg), require_net_file=False)
        taken: list[str] = []
        if cfg.net_file is not None and cfg.net_file == net.net_file:
            taken.append(f"net {_display_path(net.net_file)}")
        if cfg.route_files and cfg.route_files == demand.route_files:
            taken.append(_count(len(cfg.route_files), "route file"))
        if cfg.additional_files and cfg.additional_files == demand.additional_files:
            taken.append(_count(len(cfg.additional_files), "additional file"))
        if cfg.step_length_s is not None and cfg.step_length_s == sim.step_length_s:
            taken.append(f"step length {_fmt(sim.step_length_s)} s")
        if cfg.begin_s is not None and cfg.begin_s == sim.begin_s:
            taken.append(f"begin {_fmt(sim.begin_s)} s")
        if cfg.end_s is not None and math.isclose(cfg.end_s, sim.begin_s + sim.duration_s):
            taken.append(f"end {_fmt(cfg.end_s)} s")
        if cfg.time_to_teleport_s is not None and (
            cfg.time_to_teleport_s == sim.time_to_teleport_s
            or (cfg.time_to_teleport_s <= 0 and sim.time_to_teleport_s == -1)
        ):
            taken.append(f"time-to-teleport {_fmt(cfg.time_to_teleport_s)} s")
        if cfg.seed is not None and cfg.seed == sim.seed:
            taken.append(f"seed {sim.seed}")
        what = ", ".join(taken) + " taken from it" if taken else "every value it sets is overridden"
        lines.append(f"sumocfg     {_display_path(net.sumocfg)}: {what}")
    lines.append(f"network     {_display_path(net.net_file)}")
    if net.count_edges:
        lines.append(
            f"counting    {', '.join(net.count_edges)} at {_fmt(net.throughput_pos_m)} m from the edge start"
        )
    else:
        lines.append("counting    no counting edge: throughput is arrivals per hour after the warm-up")
    if demand.flows:
        flows = ", ".join(flow.id for flow in demand.flows)
        traffic = f"{_count(len(demand.flows), 'flow')} ({flows}), vtypes {', '.join(demand.vtypes)}"
    else:
        traffic = _count(len(demand.route_files), "route file")
    if demand.additional_files:
        traffic += f", {_count(len(demand.additional_files), 'additional file')}"
    lines.append(f"demand      {traffic}")
    teleport = "never" if sim.time_to_teleport_s == -1 else f"after {_fmt(sim.time_to_teleport_s)} s"
    lines.append(
        f"simulation  {_fmt(sim.duration_s)} s from {_fmt(sim.begin_s)} s at {_fmt(sim.step_length_s)} s "
        f"steps, warm-up {_fmt(sim.warmup_s)} s, seed {sim.seed}, teleport {teleport}"
        + (f", SUMO arguments {' '.join(sim.sumo_args)}" if sim.sumo_args else "")
    )
    among = f"vTypes {', '.join(control.vtypes)}" if control.vtypes else "all vTypes"
    lines.append(
        f"control     {control.controller}, penetration {_fmt(control.penetration)} of {among}, "
        f"{_count(len(control.styles), 'style')}"
    )
    return lines


def init_folder(target: Path, force: bool = False) -> list[str]:
    """``sumo-pcbf init``: copy the shipped default scenario, the network it references and the key
    reference into ``target/scenarios/`` and ``target/networks/`` (the layout of a checkout, so the
    scenario's relative ``net_file`` stays right), and return what to tell the user.

    In ``target``, ``sumo-pcbf run`` and ``check`` then use ``scenarios/onramp.toml``. Existing files
    are refused (:class:`ScenarioError`) unless ``force``; a folder that cannot be written is a
    :class:`~sumo_pcbf.errors.SimulationError`.
    """
    import shutil

    from ._data import default_scenario_path
    from .errors import SimulationError

    source = default_scenario_path()
    net = load_scenario(source).network.net_file
    copies = [
        (source, target / "scenarios" / source.name),
        (source.parent / "README.md", target / "scenarios" / "README.md"),
        (net, target / "networks" / net.name),
    ]
    if not force:
        for _, dst in copies:
            if dst.exists():
                raise ScenarioError(dst, None, "exists already: edit it, or use --force to overwrite")
    try:
        for src, dst in copies:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)
    except OSError as error:
        raise SimulationError(f"cannot write to {target}: {error.strerror or error}") from None
    here = "" if target.resolve() == Path.cwd().resolve() else f"cd {target} && "
    return [
        f"wrote {copies[0][1]} (the scenario: edit it; {copies[1][1]} lists every key)",
        f"wrote {copies[2][1]} (its network)",
        f"next: {here}sumo-pcbf check && sumo-pcbf run   (both use scenarios/{source.name} there)",
    ]
