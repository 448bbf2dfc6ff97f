"""Scenario files: one TOML file describes a whole experiment, validated on load.

The schema (every key optional unless marked; scenarios/README.md is the full reference with types,
defaults, units and meaning)::

    name, description
    [network]          net_file (required), throughput_edge, throughput_pos_m
    [simulation]       step_length_s, duration_s, warmup_s, seed, time_to_teleport_s
    [demand]           route_file
    [[demand.flows]]   id, route, vehs_per_hour (all three required), vtype, depart_lane,
                       depart_speed, arrivals
    [demand.vtypes.<name>]  length_m, min_gap_m, accel_mps2, decel_mps2, emergency_decel_mps2,
                       max_speed_mps, sigma, tau_s, speed_factor, speed_dev, car_follow_model,
                       color, extra
    [control]          controller, penetration, r_safe_m, a_min_mps2, a_max_mps2, horizon_m,
                       backend, cbf_gamma
    [[control.styles]] name, alpha, probability (all required)
    [nominal]          desired_speed, gain_per_s, accel_mps2, decel_mps2, time_gap_s,
                       standstill_gap_m, gap_gain_per_s2, speed_gain_per_s
    [estimator]        enabled, q, ridge, envelope_tol, window, converge_tol, converge_updates
    [adaptive]         reference_gap_m, default, response, pairwise_row
    [output]           trajectories, trajectory_every, sumo_outputs

:func:`load_scenario` reads a file, applies ``--set dotted.key=VALUE`` overrides
(:func:`parse_override`, :func:`apply_overrides`) and validates the result into frozen dataclasses
(:class:`Scenario` and its parts). Relative paths resolve against the scenario file's folder and are
stored absolute. Every problem with user input is a :class:`~sumo_pcbf.errors.ScenarioError` whose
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

from ._data import default_scenario_path
from .errors import ScenarioError
from .pcbf import validate_alpha

__all__ = [
    "ADAPTIVE_CONTROLLERS",
    "ARRIVALS",
    "BACKENDS",
    "CONTROLLERS",
    "STYLE_CONTROLLERS",
    "AdaptiveConfig",
    "ControlConfig",
    "DemandConfig",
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
    "load_scenario",
    "parse_override",
    "scenario_from_dict",
    "scenario_to_dict",
]

CONTROLLERS: tuple[str, ...] = ("sumo", "cbf", "pcbf", "pcbf-adaptive")
# Controllers that drive with P-CBF styles and therefore need [[control.styles]].
STYLE_CONTROLLERS: tuple[str, ...] = ("pcbf", "pcbf-adaptive")
ADAPTIVE_CONTROLLERS: tuple[str, ...] = ("pcbf-adaptive",)
BACKENDS: tuple[str, ...] = ("exact", "osqp")
ARRIVALS: tuple[str, ...] = ("random", "regular")
# Style probabilities are user-typed decimals (0.3 + 0.7 is not exactly 1 in binary).
PROBABILITY_SUM_TOL = 1e-9


# --- The validated scenario -------------------------------------------------------------------
@dataclass(frozen=True)
class NetworkConfig:
    """``[network]``: the SUMO road network and where throughput is counted.

    Attributes:
        net_file: The ``.net.xml`` file (absolute).
        throughput_edge: Edge whose vehicles passing ``throughput_pos_m`` count as throughput.
        throughput_pos_m: Position of the counting line on that edge [m from its start].
    """

    net_file: Path
    throughput_edge: str
    throughput_pos_m: float


@dataclass(frozen=True)
class SimulationConfig:
    """``[simulation]``: the SUMO run.

    Attributes:
        step_length_s: Simulation (and control) step [s].
        duration_s: Simulated time [s].
        warmup_s: Time at the start excluded from the statistics [s].
        seed: Random seed of SUMO and of every random choice of the plugin.
        time_to_teleport_s: SUMO's ``--time-to-teleport`` [s]; -1 disables teleporting.
    """

    step_length_s: float
    duration_s: float
    warmup_s: float
    seed: int
    time_to_teleport_s: float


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
    """``[demand]``: the traffic, either ``flows`` or a SUMO ``route_file`` (not both).

    Attributes:
        route_file: A SUMO route file (absolute) that defines the whole demand, or ``None``.
        flows: The flows (empty when ``route_file`` is given).
        vtypes: Vehicle types by name.
    """

    route_file: Path | None
    flows: tuple[FlowConfig, ...]
    vtypes: dict[str, VTypeConfig]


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
        controller: ``"sumo"`` (SUMO's own driver model only), ``"cbf"`` (classic CBF filter
            ``gamma * h``), ``"pcbf"`` (fixed P-CBF styles) or ``"pcbf-adaptive"`` (styles chosen
            from online estimates of the neighbours' styles).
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
    """

    enabled: bool
    q: int
    ridge: float
    envelope_tol: float
    window: int
    converge_tol: float
    converge_updates: int
    targets: str = "partners"


@dataclass(frozen=True)
class AdaptiveConfig:
    """``[adaptive]``: the adaptive style rule (see :class:`sumo_pcbf.adaptive.StyleTable`).

    Attributes:
        reference_gap_m: Gap at which styles' aggressiveness is compared [m].
        default: The ego's style before an estimate converges (``""``: the most conservative).
        response: Neighbour's style -> ego's answer (missing ones: the mirror rule).
        pairwise_row: Whether the paper's pairwise safety row is added to the filter.
    """

    reference_gap_m: float
    default: str
    response: dict[str, str]
    pairwise_row: bool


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
                "net_file": _Key(_existing_file),
                "throughput_edge": _Key(_string(nonempty=True), "main_out"),
                "throughput_pos_m": _positive(100.0),
            }
        ),
        "simulation": _Table(
            {
                "step_length_s": _Key(_number(gt=0.0, le=1.0), 0.1),
                "duration_s": _positive(600.0),
                "warmup_s": _Key(_number(ge=0.0), 120.0),
                # SUMO reads --seed as a 32-bit signed integer.
                "seed": _Key(_integer(ge=0, le=2**31 - 1), 42),
                "time_to_teleport_s": _Key(_teleport, 300.0),
            }
        ),
        "demand": _Table(
            {
                "route_file": _Key(_optional_file, None),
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
            }
        ),
        "adaptive": _Table(
            {
                "reference_gap_m": _positive(15.0),  # > control.r_safe_m, checked below
                "default": _Key(_string(), ""),
                "response": _MapOf(_Key(_string(nonempty=True)), what="style"),
                "pairwise_row": _Key(_boolean, False),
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


def _style_names(styles: Sequence[StyleConfig]) -> list[str]:
    return [style.name for style in styles]


def _build(raw: Mapping[str, Any], ctx: _Context) -> Scenario:
    v = _check_table(_SCHEMA, dict(raw), "", ctx)

    def fail(key: str, problem: str) -> ScenarioError:
        return ScenarioError(ctx.file, key, problem)

    # Network and simulation.
    network = NetworkConfig(**v["network"])
    try:
        edges = _read_network_edges(network.net_file)
    except _Invalid as bad:
        raise fail("network.net_file", bad.problem) from None
    net_shown = _display_path(network.net_file)
    if network.throughput_edge not in edges:
        raise fail(
            "network.throughput_edge",
            f"edge {network.throughput_edge!r} is not in {net_shown}"
            f"{_suggest(network.throughput_edge, edges)}",
        )
    edge_length = edges[network.throughput_edge]
    if network.throughput_pos_m > edge_length:
        raise fail(
            "network.throughput_pos_m",
            f"must be <= {_fmt(edge_length)} (the length of edge {network.throughput_edge!r}), "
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
    route_file = demand_raw["route_file"]
    if route_file is not None and flows:
        raise fail(
            "demand.flows",
            "must be empty when demand.route_file is given (the route file defines the whole demand)",
        )
    if route_file is None and not flows:
        raise fail("demand", "no traffic: add [[demand.flows]] tables or set demand.route_file")
    demand = DemandConfig(route_file=route_file, flows=flows, vtypes=vtypes)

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

    output = OutputConfig(**v["output"])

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
    )


def _attribute_to_override(
    error: ScenarioError, file: Path | None, pairs: Sequence[tuple[str, object, str]]
) -> ScenarioError:
    """The error with ``file`` and, when an override set the bad key, which ``--set`` it was."""
    problem = error.problem
    if error.key is not None:
        for key, _value, text in reversed(pairs):  # the last override of a key is the one in effect
            shown = _display_key(key.split("."))
            if error.key == shown or error.key.startswith((shown + ".", shown + "[")):
                problem = f"{problem} (in --set {text})"
                break
    return ScenarioError(file, error.key, problem)


def scenario_from_dict(
    data: Mapping[str, Any],
    source: str | os.PathLike[str] | None = None,
    overrides: Sequence[str | tuple[str, object]] = (),
) -> Scenario:
    """Validate raw scenario ``data`` (as read from TOML) into a :class:`Scenario`.

    ``source`` is the file the data came from: relative paths resolve against its folder (else
    against the working directory), the name defaults to its stem, and messages start with it.
    """
    file = None if source is None else Path(source)
    resolved = None if file is None else file.expanduser().resolve()
    ctx = _Context(
        file=file, base_dir=resolved.parent if resolved is not None else Path.cwd(), source=resolved
    )
    try:
        pairs = _override_pairs(overrides)
        merged = _apply_pairs(data, pairs)
    except ScenarioError as error:
        raise ScenarioError(file, error.key, error.problem) from None
    try:
        return _build(merged, ctx)
    except ScenarioError as error:
        raise _attribute_to_override(error, file, pairs) from None


def load_scenario(path: str | os.PathLike[str] | None = None, overrides: Sequence[str] = ()) -> Scenario:
    """Read, override and validate a scenario file (``None``: the default, ``scenarios/onramp.toml``).

    ``overrides`` are ``"dotted.key=VALUE"`` strings (the command line's ``--set``), applied before
    validation. Raises :class:`ScenarioError` for every problem with the file or the overrides.
    """
    if path is None:
        try:
            path = default_scenario_path()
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
    return scenario_from_dict(data, file, overrides)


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
    :func:`scenario_from_dict` and gives back an equal scenario (``route_file`` may be ``None``).
    """
    return _plain(scenario)
