"""Tests of scenario files: the shipped scenarios, validation messages, overrides, paths (no SUMO)."""

from __future__ import annotations

import gzip
import json
import math
import pickle
import re
import shutil
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_pcbf import _data
from sumo_pcbf.errors import ScenarioError, SimulationError, SumoPcbfError
from sumo_pcbf.scenario import (
    CONTROLLERS,
    Scenario,
    apply_overrides,
    load_scenario,
    parse_override,
    scenario_from_dict,
    scenario_to_dict,
)
from sumo_pcbf.sumo.networks import shipped_networks_dir

REPO_ROOT = Path(__file__).resolve().parents[1]
SCENARIOS_DIR = REPO_ROOT / "scenarios"
NETWORKS_DIR = REPO_ROOT / "networks"
DEFAULT_PATH = SCENARIOS_DIR / "onramp.toml"
DEFAULT_TEXT = DEFAULT_PATH.read_text(encoding="utf-8")
DEFAULT_RAW: dict[str, Any] = tomllib.loads(DEFAULT_TEXT)
NET_LINE = 'net_file = "../networks/onramp_2lane.net.xml"'
# What load_scenario() without a path uses: this checkout's files, or an installed wheel's copies.
INSTALLED_DEFAULT = _data.default_scenario_path().resolve()
INSTALLED_ONRAMP_NET = (_data.shipped_dir("networks") / "onramp_2lane.net.xml").resolve()


def _toml_string(path: Path) -> str:
    # JSON string escapes are valid in TOML basic strings (backslashes in Windows paths).
    return json.dumps(path.as_posix())


def _adapted_text(old: str = "", new: str = "") -> str:
    """The default scenario's text with its net_file made absolute and ``old`` replaced by ``new``."""
    text = DEFAULT_TEXT.replace(NET_LINE, f"net_file = {_toml_string(NETWORKS_DIR / 'onramp_2lane.net.xml')}")
    if old:
        assert text.count(old) == 1, f"{old!r} must occur exactly once in onramp.toml"
        text = text.replace(old, new)
    return text


def _write(tmp_path: Path, text: str, name: str = "bad.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _error(path: Path, overrides: tuple[str, ...] = ()) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    return info.value


def _assert_message(error: ScenarioError, file: Path | str, key: str | None, fragment: str) -> str:
    message = str(error)
    assert "\n" not in message and "\r" not in message
    prefix = f"{file}: {key}: " if key is not None else f"{file}: "
    assert message.startswith(prefix), message
    assert fragment in message, message
    assert error.key == key
    assert error.file == Path(file)
    return message


# --- The shipped scenarios --------------------------------------------------------------------
def test_default_scenario_loads_without_a_path() -> None:
    scenario = load_scenario()
    assert isinstance(scenario, Scenario)
    assert scenario.name == "onramp"
    assert scenario.source == INSTALLED_DEFAULT
    assert scenario.network.net_file == INSTALLED_ONRAMP_NET
    assert scenario.network.net_file.is_absolute() and scenario.network.net_file.is_file()
    sim = scenario.simulation
    assert (sim.step_length_s, sim.duration_s, sim.warmup_s, sim.seed) == (0.1, 300.0, 60.0, 42)
    flows = {flow.id: flow for flow in scenario.demand.flows}
    assert flows["main"].route == ("main_in", "merge", "main_out")
    assert flows["ramp"].route == ("ramp", "merge", "main_out")
    assert (flows["main"].vehs_per_hour, flows["ramp"].vehs_per_hour) == (2400.0, 500.0)
    assert {flow.arrivals for flow in flows.values()} == {"random"}
    assert list(scenario.demand.vtypes) == ["car"]
    assert scenario.demand.vtypes["car"].car_follow_model == "Krauss"
    assert scenario.demand.route_file is None
    control = scenario.control
    assert (control.controller, control.penetration) == ("pcbf-adaptive", 0.5)
    assert [(s.name, s.alpha, s.probability) for s in control.styles] == [
        ("conservative", (0.2,), 0.5),
        ("aggressive", (0.6, 1e-8), 0.5),
    ]
    assert scenario.estimator.enabled


@pytest.mark.parametrize("name", ["onramp", "merge_1lane"])
def test_shipped_scenarios_validate(name: str) -> None:
    scenario = load_scenario(SCENARIOS_DIR / f"{name}.toml")
    assert scenario.name == name
    assert scenario.network.net_file.is_file()


def test_merge_1lane_is_the_default_with_the_paper_network_and_lighter_flows() -> None:
    default = scenario_to_dict(load_scenario())
    paper = scenario_to_dict(load_scenario(SCENARIOS_DIR / "merge_1lane.toml"))
    assert Path(paper["network"]["net_file"]) == (NETWORKS_DIR / "merge_1lane.net.xml").resolve()
    assert [flow["vehs_per_hour"] for flow in paper["demand"]["flows"]] == [900.0, 400.0]
    for key in ("name", "description", "source"):
        del default[key], paper[key]
    del default["network"]["net_file"], paper["network"]["net_file"]
    for flow in default["demand"]["flows"] + paper["demand"]["flows"]:
        del flow["vehs_per_hour"]
    assert paper == default


def _schema_keys() -> list[str]:
    from sumo_pcbf.scenario import _iter_schema_keys

    return list(_iter_schema_keys())


def _lookup(raw: Any, dotted: str) -> bool:
    """Whether every entry of ``raw`` has the schema key ``dotted`` (``a.b[].c``, ``a.<name>.c``)."""
    head, _, rest = dotted.partition(".")
    if head.endswith("[]"):
        return all(_lookup(entry, rest) for entry in raw[head[:-2]])
    if head.startswith("<"):
        return all(_lookup(entry, rest) for entry in raw.values())
    if head not in raw:
        return False
    return True if not rest else _lookup(raw[head], rest)


def test_default_scenario_file_writes_out_every_key() -> None:
    # The default file is the template users copy: it must show the whole schema.
    optional = {
        "demand.route_file",
        "demand.vtypes.<vtype>.extra.<attribute>",
        "adaptive.response.<style>",
        # Keys for users' own SUMO networks; scenarios/README.md documents them.
        "network.sumocfg",
        "network.count_edges",
        "simulation.begin_s",
        "simulation.sumo_args",
        "demand.route_files",
        "demand.additional_files",
        "control.vtypes",
    }
    missing = [key for key in _schema_keys() if key not in optional and not _lookup(DEFAULT_RAW, key)]
    assert missing == []


def test_readme_documents_every_key() -> None:
    readme = (SCENARIOS_DIR / "README.md").read_text(encoding="utf-8")
    for key in _schema_keys():
        leaf = re.sub(r"\[\]|\.<\w+>", "", key).rsplit(".", 1)[-1]
        assert f"`{leaf}`" in readme, key


def test_shipped_dirs_hold_the_shipped_files() -> None:
    scenarios = _data.shipped_dir("scenarios")
    for name in ("onramp.toml", "merge_1lane.toml"):
        assert (scenarios / name).read_bytes() == (SCENARIOS_DIR / name).read_bytes()
    assert _data.shipped_dir("networks") == shipped_networks_dir()
    assert (shipped_networks_dir() / "merge_1lane.net.xml").is_file()
    assert _data.default_scenario_path() == scenarios / "onramp.toml"
    with pytest.raises(ValueError, match="kind must be one of"):
        _data.shipped_dir("nets")  # type: ignore[arg-type]


def test_shipped_dir_prefers_package_data_then_checkout(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "data" / "scenarios").mkdir(parents=True)
    monkeypatch.setattr(_data.importlib.resources, "files", lambda package: tmp_path)
    assert _data.shipped_dir("scenarios") == tmp_path / "data" / "scenarios"
    # No package data for networks: the checkout's folder next to the package.
    assert _data.shipped_dir("networks") == NETWORKS_DIR.resolve()
    monkeypatch.setattr(_data, "__file__", str(tmp_path / "site" / "sumo_pcbf" / "_data.py"))
    with pytest.raises(FileNotFoundError) as info:
        _data.shipped_dir("networks")
    assert str(info.value) == (
        "shipped networks not found: neither the package data 'sumo_pcbf/data/networks' nor a "
        "source checkout's 'networks/' folder exists; reinstall sumo-pcbf"
    )
    with pytest.raises(FileNotFoundError, match="shipped networks not found"):
        shipped_networks_dir()


# --- Defaults and types ---------------------------------------------------------------------------
def test_minimal_scenario_takes_the_defaults(tmp_path: Path) -> None:
    text = f"""
[network]
net_file = {_toml_string(NETWORKS_DIR / "merge_1lane.net.xml")}
[control]
controller = "sumo"
[[demand.flows]]
id = "main"
route = ["main_in", "merge", "main_out"]
vehs_per_hour = 900
"""
    scenario = load_scenario(_write(tmp_path, text, "tiny.toml"))
    assert scenario.name == "tiny" and scenario.description == ""
    assert (scenario.simulation.duration_s, scenario.simulation.warmup_s) == (600.0, 120.0)
    assert scenario.simulation.time_to_teleport_s == 300.0
    # No counting edge unless one is named (every shipped scenario names "main_out").
    assert scenario.network.throughput_edge is None and scenario.network.count_edges == ()
    assert scenario.network.sumocfg is None
    assert (scenario.simulation.begin_s, scenario.simulation.sumo_args) == (0.0, ())
    assert scenario.demand.route_files == () and scenario.demand.additional_files == ()
    assert scenario.control.vtypes == ()
    flow = scenario.demand.flows[0]
    assert (flow.vtype, flow.depart_lane, flow.depart_speed, flow.arrivals) == (
        "car",
        "best",
        "max",
        "random",
    )
    # An int is accepted where a float is expected, and stored as a float.
    assert flow.vehs_per_hour == 900.0 and isinstance(flow.vehs_per_hour, float)
    car = scenario.demand.vtypes["car"]
    assert (car.length_m, car.decel_mps2, car.emergency_decel_mps2, car.sigma) == (5.0, 4.5, 9.0, 0.5)
    assert car.extra == {}
    assert scenario.control.styles == ()
    assert scenario.nominal.desired_speed == "lane"
    assert (scenario.estimator.q, scenario.estimator.window) == (3, 24)
    assert (scenario.adaptive.reference_gap_m, scenario.adaptive.default) == (15.0, "")
    assert scenario.output.trajectory_every == 1


def test_values_of_other_types_where_allowed(tmp_path: Path) -> None:
    scenario = load_scenario(
        _write(tmp_path, _adapted_text()),
        [
            "demand.flows.0.depart_lane=0",
            "demand.flows.0.depart_speed=20.5",
            "nominal.desired_speed=30",
            "simulation.time_to_teleport_s=-1",
            "demand.vtypes.car.extra={ lcCooperative = 0.5, jmDriveAfterRedTime = 2, lcStrategic = '1.0' }",
            'demand.vtypes.car.color="1,0,0"',
        ],
    )
    flow = scenario.demand.flows[0]
    assert (flow.depart_lane, flow.depart_speed) == ("0", "20.5")
    assert scenario.nominal.desired_speed == 30.0
    assert scenario.simulation.time_to_teleport_s == -1.0
    assert scenario.demand.vtypes["car"].extra == {
        "lcCooperative": 0.5,
        "jmDriveAfterRedTime": 2,
        "lcStrategic": "1.0",
    }
    assert scenario.demand.vtypes["car"].color == "1,0,0"


# --- Bad files ------------------------------------------------------------------------------------
BAD_CASES = [
    # (old text, new text, dotted key, expected fragment)
    (
        "penetration = 0.5",
        "penetraton = 0.5",
        "control.penetraton",
        "unknown key (did you mean 'penetration'?)",
    ),
    ("[output]", "[outputs]", "outputs", "unknown key (did you mean 'output'?)"),
    ("seed = 42 ", "sed = 42 ", "simulation.sed", "(did you mean 'seed'?)"),
    (
        "step_length_s = 0.1",
        'step_length_s = "fast"',
        "simulation.step_length_s",
        "expected a number, got 'fast'",
    ),
    (
        "step_length_s = 0.1",
        "step_length_s = true",
        "simulation.step_length_s",
        "expected a number, got true",
    ),
    ("step_length_s = 0.1", "step_length_s = 1.5", "simulation.step_length_s", "must be in (0, 1], got 1.5"),
    ("step_length_s = 0.1", "step_length_s = nan", "simulation.step_length_s", "expected a finite number"),
    ("duration_s = 300.0", "duration_s = 0", "simulation.duration_s", "must be > 0, got 0"),
    ("warmup_s = 60.0", "warmup_s = 300.0", "simulation.warmup_s", "must be < simulation.duration_s = 300"),
    ("warmup_s = 60.0", "warmup_s = -1.0", "simulation.warmup_s", "must be >= 0, got -1.0"),
    ("seed = 42 ", "seed = 4.5 ", "simulation.seed", "expected an integer, got 4.5"),
    ("seed = 42 ", "seed = -3 ", "simulation.seed", "must be in [0, 2147483647], got -3"),
    ("time_to_teleport_s = 300.0", "time_to_teleport_s = 0", "simulation.time_to_teleport_s", "-1"),
    ("throughput_pos_m = 100.0", "throughput_pos_m = -5", "network.throughput_pos_m", "must be > 0, got -5"),
    ("throughput_pos_m = 100.0", "throughput_pos_m = 5000", "network.throughput_pos_m", "edge 'main_out'"),
    ('throughput_edge = "main_out"', 'throughput_edge = "mainout"', "network.throughput_edge", "'main_out'?"),
    ("penetration = 0.5", "penetration = 1.5", "control.penetration", "must be in [0, 1], got 1.5"),
    ("penetration = 0.5", "penetration = -0.1", "control.penetration", "must be in [0, 1], got -0.1"),
    ('controller = "pcbf-adaptive"', 'controller = "pcbff"', "control.controller", "(did you mean 'pcbf'?)"),
    ('backend = "exact"', 'backend = "qp"', "control.backend", "must be one of 'exact', 'osqp', got 'qp'"),
    ("a_min_mps2 = -4.5", "a_min_mps2 = 4.5", "control.a_min_mps2", "must be < 0, got 4.5"),
    ("a_max_mps2 = 2.5", "a_max_mps2 = 0", "control.a_max_mps2", "must be > 0, got 0"),
    ("r_safe_m = 7.5", "r_safe_m = 20.0", "adaptive.reference_gap_m", "must be > control.r_safe_m = 20"),
    ("cbf_gamma = 0.5", "cbf_gamma = -1", "control.cbf_gamma", "must be > 0"),
    ("alpha = [0.6, 1e-8]", "alpha = [-0.1]", "control.styles[1].alpha", "alpha[0] = -0.1 is negative"),
    ("alpha = [0.6, 1e-8]", "alpha = [0.0, 0.0]", "control.styles[1].alpha", "is all zero"),
    ("alpha = [0.6, 1e-8]", "alpha = 0.5", "control.styles[1].alpha", "expected a list of numbers"),
    ("alpha = [0.6, 1e-8]", 'alpha = [0.5, "x"]', "control.styles[1].alpha", "alpha[1] must be a number"),
    ("alpha = [0.6, 1e-8]", "alpha = [0.5, 0, 0, 1e-9]", "control.styles[1].alpha", "estimator.q = 3"),
    ('name = "aggressive"', 'name = "conservative"', "control.styles[1].name", "duplicate style name"),
    (
        "probability = 0.5\n\n# The nominal",
        "probability = 0.4\n\n# The nominal",
        "control.styles",
        "must sum to 1",
    ),
    (
        "probability = 0.5\n\n# The nominal",
        "probability = -0.5\n\n# The nominal",
        "control.styles[1].probability",
        ">= 0",
    ),
    ('name = "aggressive"', 'nam = "aggressive"', "control.styles[1].nam", "(did you mean 'name'?)"),
    ('name = "aggressive"\n', "", "control.styles[1].name", "required key missing"),
    ('route = ["main_in", "merge", "main_out"]\n', "", "demand.flows[0].route", "required key missing"),
    ('route = ["main_in", "merge", "main_out"]', "route = []", "demand.flows[0].route", "at least one edge"),
    (
        'route = ["main_in", "merge", "main_out"]',
        'route = "main_in"',
        "demand.flows[0].route",
        "list of edge ids",
    ),
    (
        'route = ["main_in", "merge", "main_out"]',
        'route = ["main_in", 3]',
        "demand.flows[0].route[1]",
        "edge id",
    ),
    (
        '["main_in", "merge", "main_out"]',
        '["main_in", "merg", "main_out"]',
        "demand.flows[0].route[1]",
        "'merge'?",
    ),
    ("vehs_per_hour = 500.0", "vehs_per_hour = -1", "demand.flows[1].vehs_per_hour", "must be >= 0"),
    ('id = "ramp"', 'id = "main"', "demand.flows[1].id", "duplicate flow id 'main' (also demand.flows[0])"),
    ('arrivals = "random"            #', 'arrivals = "poisson" #', "demand.flows[0].arrivals", "'random'"),
    (
        'vehs_per_hour = 500.0\nvtype = "car"',
        'vehs_per_hour = 500.0\nvtype = "cart"',
        "demand.flows[1].vtype",
        "unknown vtype 'cart' (did you mean 'car'?)",
    ),
    (
        'depart_lane = "best"\ndepart_speed = "max"\narrivals = "random"            #',
        'depart_lane = ""\ndepart_speed = "max"\narrivals = "random"            #',
        "demand.flows[0].depart_lane",
        "must not be empty",
    ),
    (
        "emergency_decel_mps2 = 9.0",
        "emergency_decel_mps2 = 4.0",
        "demand.vtypes.car.emergency_decel_mps2",
        "must be >= demand.vtypes.car.decel_mps2 = 4.5",
    ),
    ("sigma = 0.5", "sigma = 1.5", "demand.vtypes.car.sigma", "must be in [0, 1], got 1.5"),
    ("length_m = 5.0", "length_m = 0", "demand.vtypes.car.length_m", "must be > 0"),
    (
        "extra = {}  ",
        "extra = { length = 3 }  ",
        "demand.vtypes.car.extra.length",
        "demand.vtypes.car.length_m",
    ),
    (
        "extra = {}  ",
        "extra = { lcKeepRight = true }  ",
        "demand.vtypes.car.extra.lcKeepRight",
        "string or a number",
    ),
    ('desired_speed = "lane"', 'desired_speed = "fast"', "nominal.desired_speed", "'lane' or a speed"),
    ('desired_speed = "lane"', "desired_speed = 0", "nominal.desired_speed", "must be > 0"),
    ("decel_mps2 = 2.0", "decel_mps2 = -2.0", "nominal.decel_mps2", "must be > 0, got -2.0"),
    ("enabled = true", "enabled = 1", "estimator.enabled", "expected true or false, got 1"),
    ("q = 3 ", "q = 7 ", "estimator.q", "must be in [1, 6], got 7"),
    ("window = 24", "window = 3", "estimator.window", "must be >= estimator.q + 1 = 4, got 3"),
    ("envelope_tol = 1e-9", "envelope_tol = 1", "estimator.envelope_tol", "must be in (0, 1), got 1"),
    ("ridge = 1e-18", "ridge = 0", "estimator.ridge", "must be > 0"),
    ("converge_updates = 3", "converge_updates = 0", "estimator.converge_updates", "must be >= 1"),
    ('default = ""  ', 'default = "agressive"  ', "adaptive.default", "(did you mean 'aggressive'?)"),
    (
        "response = {}  ",
        'response = { wild = "conservative" }  ',
        "adaptive.response.wild",
        "'wild' is not a style",
    ),
    ("response = {}  ", 'response = { aggressive = "calm" }  ', "adaptive.response.aggressive", "'calm'"),
    ("pairwise_row = false", 'pairwise_row = "yes"', "adaptive.pairwise_row", "expected true or false"),
    ("vehicles = []  ", 'vehicles = "ego"  ', "adaptive.vehicles", "expected a list of vehicle ids"),
    ("vehicles = []  ", 'vehicles = ["ego", "ego"]  ', "adaptive.vehicles[1]", "listed twice"),
    ("trajectory_every = 1", "trajectory_every = 0", "output.trajectory_every", "must be >= 1, got 0"),
    ("trajectory_every = 1", "trajectory_every = 2.0", "output.trajectory_every", "expected an integer"),
    ('name = "onramp"', "name = 3", "name", "expected a string, got 3"),
    ('barrier = "distance"', 'barrier = "speed"', "control.barrier", "'speed'"),
    ('braking_ego = "emergency"', 'braking_ego = "hard"', "control.braking_ego", "'hard'"),
    (
        "rate_per_vehicle_hour = 0.0",
        "rate_per_vehicle_hour = -1",
        "disturbance.rate_per_vehicle_hour",
        ">= 0",
    ),
    ("decel_mps2 = 6.0", "decel_mps2 = 0", "disturbance.decel_mps2", "> 0"),
]


@pytest.mark.parametrize(("old", "new", "key", "fragment"), BAD_CASES, ids=[case[2] for case in BAD_CASES])
def test_bad_value_is_refused_naming_file_and_key(
    tmp_path: Path, old: str, new: str, key: str, fragment: str
) -> None:
    path = _write(tmp_path, _adapted_text(old, new))
    _assert_message(_error(path), path, key, fragment)


def test_message_starts_with_the_file_as_given(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _write(tmp_path, _adapted_text("penetration = 0.5", "penetration = 2"), "x.toml")
    monkeypatch.chdir(tmp_path)
    error = _error(Path("x.toml"))
    assert str(error) == "x.toml: control.penetration: must be in [0, 1], got 2"
    error = _error("x.toml")  # a plain string works too
    assert str(error).startswith("x.toml: control.penetration: ")


def test_unknown_key_without_a_close_match_lists_the_allowed_keys(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text("[output]\n", "[output]\nzzz = 1\n"))
    message = _assert_message(_error(path), path, "output.zzz", "unknown key (allowed: ")
    assert "trajectory_every" in message


def test_value_where_a_table_belongs(tmp_path: Path) -> None:
    path = _write(tmp_path, 'network = "onramp_2lane"\n')
    _assert_message(_error(path), path, "network", "expected a table, got 'onramp_2lane'")
    path = _write(tmp_path, _adapted_text())
    error = _error(path, ('demand.flows={ id = "main" }',))
    _assert_message(error, path, "demand.flows", "expected a list of tables ([[demand.flows]]), got a table")


def test_missing_net_file_names_the_resolved_path(tmp_path: Path) -> None:
    path = _write(tmp_path, DEFAULT_TEXT.replace(NET_LINE, 'net_file = "nets/none.net.xml"'))
    message = _assert_message(_error(path), path, "network.net_file", "file not found: ")
    missing = (tmp_path / "nets" / "none.net.xml").resolve()
    try:  # shown relative to the working directory when below it, else absolute
        shown = missing.relative_to(Path.cwd().resolve())
    except ValueError:
        shown = missing
    assert message.endswith(f"file not found: {shown}")


def test_missing_net_file_key(tmp_path: Path) -> None:
    path = _write(tmp_path, DEFAULT_TEXT.replace(NET_LINE, ""))
    _assert_message(_error(path), path, "network.net_file", "required key missing")


def test_net_file_that_is_not_a_network(tmp_path: Path) -> None:
    (tmp_path / "fake.net.xml").write_text("<routes/>", encoding="utf-8")
    path = _write(tmp_path, DEFAULT_TEXT.replace(NET_LINE, 'net_file = "fake.net.xml"'))
    _assert_message(_error(path), path, "network.net_file", "not a SUMO network")
    (tmp_path / "fake.net.xml").write_text("<net", encoding="utf-8")
    _assert_message(_error(path), path, "network.net_file", "not a SUMO network")


def test_gzipped_network_is_read(tmp_path: Path) -> None:
    net = (NETWORKS_DIR / "onramp_2lane.net.xml").read_bytes()
    (tmp_path / "onramp.net.xml.gz").write_bytes(gzip.compress(net))
    path = _write(tmp_path, DEFAULT_TEXT.replace(NET_LINE, 'net_file = "onramp.net.xml.gz"'))
    assert load_scenario(path).network.net_file == (tmp_path / "onramp.net.xml.gz").resolve()


def test_toml_syntax_error_is_one_line_naming_the_file(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text("penetration = 0.5", "penetration = = 0.5"))
    message = _assert_message(_error(path), path, None, "invalid TOML: ")
    assert "line" in message


def test_unreadable_scenario_files(tmp_path: Path) -> None:
    _assert_message(_error(tmp_path / "none.toml"), tmp_path / "none.toml", None, "scenario file not found")
    _assert_message(_error(tmp_path), tmp_path, None, "folder")
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes('description = "caf\xe9"\n'.encode("latin-1"))
    _assert_message(_error(latin1), latin1, None, "not UTF-8")


def test_styles_are_required_for_the_pcbf_controllers_only(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    for controller in ("pcbf", "pcbf-adaptive"):
        error = _error(path, (f"control.controller={controller}", "control.styles=[]"))
        _assert_message(error, path, "control.styles", "at least one style")
    for controller in ("sumo", "sumo-acc", "sumo-cacc", "cbf"):
        scenario = load_scenario(path, [f"control.controller={controller}", "control.styles=[]"])
        assert scenario.control.controller == controller and scenario.control.styles == ()
    assert set(CONTROLLERS) == {"sumo", "sumo-acc", "sumo-cacc", "cbf", "pcbf", "pcbf-adaptive"}


def test_probabilities_not_summing_to_one_are_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    error = _error(path, ("control.styles.0.probability=0.3",))
    message = _assert_message(error, path, "control.styles", "probabilities must sum to 1, got 0.8")
    assert "conservative 0.3 + aggressive 0.5" in message
    # Decimal fractions that do not add up exactly in binary are fine.
    scenario = load_scenario(path, ["control.styles.0.probability=0.3", "control.styles.1.probability=0.7"])
    assert math.fsum(style.probability for style in scenario.control.styles) == pytest.approx(1.0)


def test_route_file_and_flows_together_are_refused(tmp_path: Path) -> None:
    (tmp_path / "demand.rou.xml").write_text("<routes/>", encoding="utf-8")
    path = _write(tmp_path, _adapted_text("[demand]\n", '[demand]\nroute_file = "demand.rou.xml"\n'))
    _assert_message(_error(path), path, "demand.flows", "must be empty when demand.route_file is given")
    scenario = load_scenario(path, ["demand.flows=[]"])
    assert scenario.demand.route_file == (tmp_path / "demand.rou.xml").resolve()
    assert scenario.demand.flows == ()


def test_missing_route_file_and_no_traffic(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    error = _error(path, ("demand.route_file=none.rou.xml", "demand.flows=[]"))
    _assert_message(error, path, "demand.route_file", "file not found: ")
    _assert_message(_error(path, ("demand.flows=[]",)), path, "demand", "no traffic")


def test_vtypes_need_at_least_one_entry(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    _assert_message(_error(path, ("demand.vtypes={}",)), path, "demand.vtypes", "at least one vtype")


# --- Paths --------------------------------------------------------------------------------------
def test_paths_resolve_relative_to_the_scenario_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "nets").mkdir()
    shutil.copy(NETWORKS_DIR / "onramp_2lane.net.xml", tmp_path / "nets" / "onramp_2lane.net.xml")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "demand.rou.xml").write_text("<routes/>", encoding="utf-8")
    text = DEFAULT_TEXT.replace(NET_LINE, 'net_file = "../nets/onramp_2lane.net.xml"')
    scenario_path = _write(tmp_path / "sub", text, "s.toml")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    expected = (tmp_path / "nets" / "onramp_2lane.net.xml").resolve()
    assert load_scenario(scenario_path).network.net_file == expected
    scenario = load_scenario(
        Path("..") / "sub" / "s.toml", ["demand.route_file=demand.rou.xml", "demand.flows=[]"]
    )
    assert scenario.network.net_file == expected
    assert scenario.demand.route_file == (tmp_path / "sub" / "demand.rou.xml").resolve()
    assert scenario.source == scenario_path.resolve()
    # The shipped default works from any working directory.
    assert load_scenario().network.net_file == INSTALLED_ONRAMP_NET


def test_missing_file_is_shown_relative_to_cwd_when_below_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = _write(tmp_path, DEFAULT_TEXT.replace(NET_LINE, 'net_file = "nets/none.net.xml"'), "s.toml")
    monkeypatch.chdir(tmp_path)
    assert (
        str(_error(Path("s.toml")))
        == f"s.toml: network.net_file: file not found: {Path('nets/none.net.xml')}"
    )
    assert path.is_file()


# --- Overrides --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("control.controller=pcbf", ("control.controller", "pcbf")),
        ("control.controller=pcbf-adaptive", ("control.controller", "pcbf-adaptive")),
        ("control.penetration=0.3", ("control.penetration", 0.3)),
        ("simulation.seed=7", ("simulation.seed", 7)),
        ("output.trajectories=false", ("output.trajectories", False)),
        ("control.styles.0.alpha=[0.2, 1e-6]", ("control.styles.0.alpha", [0.2, 1e-6])),
        ('name="1"', ("name", "1")),
        ("description=", ("description", "")),
        (" control.penetration = 0.3 ", ("control.penetration", 0.3)),
        ("description=a=b", ("description", "a=b")),
        ("description=1\nx = 2", ("description", "1\nx = 2")),
        (
            "adaptive.response={ aggressive = 'conservative' }",
            ("adaptive.response", {"aggressive": "conservative"}),
        ),
    ],
)
def test_parse_override(text: str, expected: tuple[str, object]) -> None:
    assert parse_override(text) == expected


@pytest.mark.parametrize("text", ["control.penetration", "=0.3", "  =x"])
def test_parse_override_refuses_missing_key_or_equals(text: str) -> None:
    with pytest.raises(ScenarioError) as info:
        parse_override(text)
    assert str(info.value).startswith("--set: expected KEY=VALUE")
    assert "\n" not in str(info.value)


def test_overrides_set_nested_keys_and_array_entries(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    scenario = load_scenario(
        path,
        [
            "control.penetration=0.8",
            "control.controller=pcbf",
            "control.styles.0.alpha=[0.2]",
            "demand.flows.1.vehs_per_hour=600",
            "demand.vtypes.car.sigma=0",
            "adaptive.response.aggressive=conservative",
            "simulation.seed=7",
            "control.penetration=0.9",  # later overrides win
        ],
    )
    assert scenario.control.penetration == 0.9
    assert scenario.control.controller == "pcbf"
    assert scenario.control.styles[0].alpha == (0.2,)
    assert scenario.control.styles[1].alpha == (0.6, 1e-8)
    assert [flow.vehs_per_hour for flow in scenario.demand.flows] == [2400.0, 600.0]
    assert scenario.demand.vtypes["car"].sigma == 0.0
    assert scenario.adaptive.response == {"aggressive": "conservative"}
    assert scenario.simulation.seed == 7


def test_overrides_apply_to_the_default_scenario() -> None:
    scenario = load_scenario(None, ["control.controller=cbf", "control.cbf_gamma=1"])
    assert (scenario.control.controller, scenario.control.cbf_gamma) == ("cbf", 1.0)
    error = _error(None, ("control.penetration=7",))  # type: ignore[arg-type]
    # The message names the default as the user knows it: scenarios/onramp.toml when run from here.
    shown = _data.working_default_scenario()
    _assert_message(error, shown, "control.penetration", "in --set control.penetration=7")


def test_the_default_is_the_working_directorys_scenario_if_it_has_one(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert _data.working_default_scenario() == _data.default_scenario_path()  # none here: shipped
    assert load_scenario(None).source == INSTALLED_DEFAULT
    local = tmp_path / "scenarios" / "onramp.toml"
    local.parent.mkdir()
    local.write_text(_adapted_text('name = "onramp"', 'name = "edited"'))
    assert _data.working_default_scenario() == Path("scenarios/onramp.toml")
    assert load_scenario(None).name == "edited"


def test_overrides_append_entries_and_create_tables() -> None:
    data = {"network": {"net_file": "x"}}
    result = apply_overrides(
        data,
        [
            "control.styles.0.name=calm",
            "control.styles.0.alpha=[0.1]",
            "control.styles.0.probability=1",
            "demand.vtypes.truck.length_m=12",
            "demand.vtypes.truck.extra.lcStrategic=0.5",
        ],
    )
    assert result["control"]["styles"] == [{"name": "calm", "alpha": [0.1], "probability": 1}]
    # A new vtype joins the default "car" instead of replacing it.
    assert result["demand"]["vtypes"] == {"car": {}, "truck": {"length_m": 12, "extra": {"lcStrategic": 0.5}}}
    assert data == {"network": {"net_file": "x"}}  # the input is not changed
    assert apply_overrides(data, [("simulation.seed", 3)])["simulation"] == {"seed": 3}


def test_appended_style_is_validated(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    overrides = [
        "control.styles.2.name=bold",
        "control.styles.2.alpha=[2.0]",
        "control.styles.2.probability=0.2",
        "control.styles.1.probability=0.3",
    ]
    scenario = load_scenario(path, overrides)
    assert [style.name for style in scenario.control.styles] == ["conservative", "aggressive", "bold"]
    error = _error(path, tuple(overrides[:2]))
    _assert_message(error, path, "control.styles[2].probability", "required key missing")


OVERRIDE_ERRORS = [
    # (override, dotted key, expected fragment)
    ("control.penetraton=0.3", "control.penetraton", "unknown key (did you mean 'penetration'?)"),
    ("contrl.penetration=0.3", "contrl", "unknown key (did you mean 'control'?)"),
    ("control.styles.0.alph=[0.2]", "control.styles[0].alph", "(did you mean 'alpha'?)"),
    ("demand.vtypes.car.lenght_m=4", "demand.vtypes.car.lenght_m", "(did you mean 'length_m'?)"),
    ("control.styles.5.alpha=[0.2]", "control.styles[5]", "no such entry: there are 2; index 2 appends one"),
    ("control.styles.first.alpha=[0.2]", "control.styles", "expected an entry index"),
    ("control.penetration.x=1", "control.penetration", "is a value, not a table"),
    ("simulation.step_length_s=fast", "simulation.step_length_s", "expected a number, got 'fast'"),
    ("control.penetration=1.5", "control.penetration", "must be in [0, 1], got 1.5"),
    ("control.styles.1.alpha=[-0.1]", "control.styles[1].alpha", "alpha[0] = -0.1 is negative"),
    ("control.controller=pcbff", "control.controller", "(did you mean 'pcbf'?)"),
    (
        "demand.flows.0.route=[main_in]",
        "demand.flows[0].route",
        "expected a list of edge ids, got '[main_in]'",
    ),
    ("simulation.seed=true", "simulation.seed", "expected an integer, got true"),
    ("control=3", "control", "expected a table, got 3"),
    ("control..penetration=3", "--set", "empty part in key"),
]


@pytest.mark.parametrize(
    ("override", "key", "fragment"), OVERRIDE_ERRORS, ids=[c[0] for c in OVERRIDE_ERRORS]
)
def test_bad_override_is_refused_naming_file_key_and_override(
    tmp_path: Path, override: str, key: str, fragment: str
) -> None:
    path = _write(tmp_path, _adapted_text())
    message = _assert_message(_error(path, (override,)), path, key, fragment)
    if key != "--set":
        assert message.endswith(f"(in --set {override})")


def test_override_without_equals_names_the_file(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    _assert_message(_error(path, ("control.penetration",)), path, "--set", "expected KEY=VALUE")


def test_apply_overrides_refuses_unknown_keys_without_a_file() -> None:
    with pytest.raises(ScenarioError) as info:
        apply_overrides({}, ["output.trajectorys=false"])
    assert str(info.value).startswith("output.trajectorys: unknown key (did you mean 'trajectories'?)")
    assert info.value.file is None


# --- Dicts, provenance ------------------------------------------------------------------------------
def test_scenario_to_dict_is_json_and_round_trips() -> None:
    scenario = load_scenario()
    plain = scenario_to_dict(scenario)
    assert json.loads(json.dumps(plain)) == plain
    assert plain["source"] == str(INSTALLED_DEFAULT)
    assert plain["network"]["net_file"] == str(INSTALLED_ONRAMP_NET)
    assert plain["control"]["styles"][1]["alpha"] == [0.6, 1e-8]
    assert plain["demand"]["route_files"] == [] and "route_file" not in plain["demand"]
    assert plain["network"]["count_edges"] == ["main_out"] and plain["network"]["sumocfg"] is None
    del plain["source"]
    again = scenario_from_dict(plain)
    assert again == Scenario(**{**scenario.__dict__, "source": None})


def test_scenario_from_dict_without_a_source() -> None:
    raw = json.loads(json.dumps(DEFAULT_RAW))
    raw["network"]["net_file"] = str(NETWORKS_DIR / "onramp_2lane.net.xml")
    del raw["name"]
    scenario = scenario_from_dict(raw)
    assert scenario.name == "scenario" and scenario.source is None
    raw["control"]["penetration"] = 3
    with pytest.raises(ScenarioError) as info:
        scenario_from_dict(raw)
    assert str(info.value) == "control.penetration: must be in [0, 1], got 3"


# --- Errors ---------------------------------------------------------------------------------------
def test_scenario_error_format_and_classes() -> None:
    error = ScenarioError(Path("scenarios/x.toml"), "control.penetration", "must be in [0, 1], got 1.5")
    assert str(error) == "scenarios/x.toml: control.penetration: must be in [0, 1], got 1.5"
    assert str(ScenarioError("x.toml", None, "invalid TOML: oops")) == "x.toml: invalid TOML: oops"
    assert str(ScenarioError(None, "a.b", "bad")) == "a.b: bad"
    assert str(ScenarioError(None, None, "two\nlines")) == "two lines"
    assert isinstance(error, ValueError) and isinstance(error, SumoPcbfError)
    again = pickle.loads(pickle.dumps(error))
    assert (again.file, again.key, again.problem, str(again)) == (
        error.file,
        error.key,
        error.problem,
        str(error),
    )
    assert issubclass(SimulationError, RuntimeError) and issubclass(SimulationError, SumoPcbfError)


# --- Properties -----------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(st.floats(min_value=0.0, max_value=1.0))
def test_any_penetration_in_the_unit_interval_is_accepted(penetration: float) -> None:
    scenario = scenario_from_dict(DEFAULT_RAW, DEFAULT_PATH, [("control.penetration", penetration)])
    assert scenario.control.penetration == penetration


@settings(max_examples=40, deadline=None)
@given(
    st.one_of(
        st.floats(max_value=-1e-300),
        st.floats(min_value=1.0, exclude_min=True),
        st.integers(min_value=2),
        st.integers(max_value=-1),
    )
)
def test_any_penetration_outside_the_unit_interval_is_refused(penetration: float) -> None:
    with pytest.raises(ScenarioError) as info:
        scenario_from_dict(DEFAULT_RAW, DEFAULT_PATH, [("control.penetration", penetration)])
    assert info.value.key == "control.penetration"
    assert "\n" not in str(info.value)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(min_value=1, max_value=1000), min_size=1, max_size=6))
def test_probabilities_that_sum_to_one_are_accepted(weights: list[int]) -> None:
    total = sum(weights)
    styles = [
        {"name": f"s{index}", "alpha": [0.1 * (index + 1)], "probability": weight / total}
        for index, weight in enumerate(weights)
    ]
    scenario = scenario_from_dict(DEFAULT_RAW, DEFAULT_PATH, [("control.styles", styles)])
    assert len(scenario.control.styles) == len(weights)


# --- Users' own SUMO networks: .sumocfg, route and additional files, counting edges, vTypes --------
from sumo_pcbf.scenario import describe_scenario  # noqa: E402
from sumo_pcbf.sumo.sumocfg import SumoConfig, parse_time, read_sumocfg  # noqa: E402

ONRAMP_NET = NETWORKS_DIR / "onramp_2lane.net.xml"
MERGE_NET = NETWORKS_DIR / "merge_1lane.net.xml"


def _routes(vtype: str, vehicles: int = 1, prefix: str = "v") -> str:
    route = '<route edges="main_in merge main_out"/>'
    rows = "".join(
        f'  <vehicle id="{prefix}{i}" type="{vtype}" depart="{i}">{route}</vehicle>\n'
        for i in range(vehicles)
    )
    return f'<routes>\n  <vType id="{vtype}" accel="2.6" decel="4.5"/>\n{rows}</routes>\n'


def _sumocfg(folder: Path, body: str, name: str = "my.sumocfg", root: str = "configuration") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(f'<?xml version="1.0"?>\n<{root}>\n{body}\n</{root}>\n', encoding="utf-8")
    return path


def _user_setup(tmp_path: Path) -> Path:
    """cfg/my.sumocfg with the shipped on-ramp net, two route files and an additional file."""
    cfg_dir = tmp_path / "cfg"
    (cfg_dir / "routes").mkdir(parents=True)
    (cfg_dir / "routes" / "cars.rou.xml").write_text(_routes("passenger", 2, "c"), encoding="utf-8")
    (cfg_dir / "routes" / "trucks.rou.xml").write_text(_routes("truck", 1, "t"), encoding="utf-8")
    (cfg_dir / "tls.add.xml").write_text("<additional/>\n", encoding="utf-8")
    return _sumocfg(
        cfg_dir,
        f"""  <input>
    <net-file value={json.dumps(str(ONRAMP_NET))}/>
    <route-files value="routes/cars.rou.xml, routes/trucks.rou.xml"/>
    <additional-files value="tls.add.xml"/>
  </input>
  <time>
    <begin value="10"/>
    <end value="0:10:00"/>
    <step-length value="0.2"/>
  </time>
  <processing>
    <time-to-teleport value="-1"/>
    <lateral-resolution value="0.8"/>
  </processing>
  <random_number><seed value="7"/></random_number>""",
    )


def test_read_sumocfg_reads_net_every_route_file_and_the_times(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    cfg = read_sumocfg(cfg_path)
    assert isinstance(cfg, SumoConfig) and cfg.path == cfg_path.resolve()
    assert cfg.net_file == ONRAMP_NET.resolve()
    routes = tmp_path / "cfg" / "routes"
    assert cfg.route_files == ((routes / "cars.rou.xml").resolve(), (routes / "trucks.rou.xml").resolve())
    assert cfg.additional_files == ((tmp_path / "cfg" / "tls.add.xml").resolve(),)
    assert (cfg.step_length_s, cfg.begin_s, cfg.end_s) == (0.2, 10.0, 600.0)
    assert (cfg.time_to_teleport_s, cfg.seed) == (-1.0, 7)
    assert cfg.options["lateral-resolution"] == "0.8"
    assert list(cfg.options) == [
        "net-file",
        "route-files",
        "additional-files",
        "begin",
        "end",
        "step-length",
        "time-to-teleport",
        "lateral-resolution",
        "seed",
    ]


def test_read_sumocfg_accepts_synonyms_v_and_sumo_configuration_root(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copy(ONRAMP_NET, tmp_path / "net.xml")
    (tmp_path / "a b.rou.xml").write_text("<routes/>", encoding="utf-8")
    monkeypatch.setenv("MY_END", "90")
    body = '<n v="net.xml"/><r value="a%20b.rou.xml"/><e value="${MY_END}"/><b value=""/>'
    cfg = read_sumocfg(_sumocfg(tmp_path, body, root="sumoConfiguration"))
    assert cfg.net_file == (tmp_path / "net.xml").resolve()
    assert cfg.route_files == ((tmp_path / "a b.rou.xml").resolve(),)
    assert (cfg.end_s, cfg.begin_s, cfg.step_length_s, cfg.seed) == (90.0, None, None, None)
    assert cfg.options == {"net-file": "net.xml", "route-files": "a%20b.rou.xml", "end": "90"}
    # end < 0 is SUMO's "no end".
    assert read_sumocfg(_sumocfg(tmp_path, '<n v="net.xml"/><end value="-1"/>')).end_s is None


@pytest.mark.parametrize(
    ("text", "seconds"),
    [("12.5", 12.5), ("1e3", 1000.0), ("1:00:00", 3600.0), ("1:0:0:10", 86410.0), ("00:00:07", 7.0)],
)
def test_parse_time_like_sumo(text: str, seconds: float) -> None:
    assert parse_time(text) == seconds


@pytest.mark.parametrize("text", ["1:00", " 12 ", "", "fast", "1:2:3:4:5", "inf", "nan"])
def test_parse_time_refuses_what_sumo_refuses(text: str) -> None:
    with pytest.raises(ValueError):
        parse_time(text)


def test_sumocfg_paths_are_relative_to_the_sumocfg_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copy(ONRAMP_NET, tmp_path / "onramp.net.xml")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "r.rou.xml").write_text(_routes("passenger"), encoding="utf-8")
    cfg_path = _sumocfg(tmp_path / "sub", '<n value="../onramp.net.xml"/><r value="r.rou.xml"/>')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    cfg = read_sumocfg(Path("..") / "sub" / "my.sumocfg")
    assert cfg.net_file == (tmp_path / "onramp.net.xml").resolve()
    assert cfg.route_files == ((tmp_path / "sub" / "r.rou.xml").resolve(),)
    # --sumocfg is relative to the working directory; the paths inside stay relative to the .sumocfg.
    scenario = load_scenario(
        DEFAULT_PATH, ["simulation.warmup_s=0"], sumocfg=Path("..") / "sub" / "my.sumocfg"
    )
    assert scenario.network.sumocfg == cfg_path.resolve()
    assert scenario.network.net_file == (tmp_path / "onramp.net.xml").resolve()
    assert scenario.demand.route_files == cfg.route_files


def test_load_scenario_with_sumocfg_takes_the_configuration(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    scenario = load_scenario(DEFAULT_PATH, sumocfg=cfg_path)
    cfg = read_sumocfg(cfg_path)
    assert scenario.network.sumocfg == cfg_path.resolve()
    assert scenario.network.net_file == cfg.net_file
    assert scenario.demand.route_files == cfg.route_files and len(scenario.demand.route_files) == 2
    assert scenario.demand.route_file == cfg.route_files[0]  # the compatibility attribute
    assert scenario.demand.additional_files == cfg.additional_files
    assert scenario.demand.flows == ()  # the scenario's flows are not used
    sim = scenario.simulation
    assert (sim.step_length_s, sim.begin_s, sim.duration_s) == (0.2, 10.0, 590.0)
    assert (sim.time_to_teleport_s, sim.seed) == (-1.0, 7)
    assert sim.warmup_s == 60.0  # not in the configuration: the scenario file's
    # The control settings are the scenario's.
    assert scenario.control == load_scenario(DEFAULT_PATH).control
    # Same network as the scenario file: its counting edge stays.
    assert scenario.network.count_edges == ("main_out",)


def test_sumocfg_precedence_set_beats_config_beats_file_beats_defaults(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    # The configuration beats the scenario file (step 0.1, seed 42 there).
    assert load_scenario(DEFAULT_PATH, sumocfg=cfg_path).simulation.step_length_s == 0.2
    # An explicit --set beats the configuration.
    scenario = load_scenario(
        DEFAULT_PATH,
        ["simulation.step_length_s=0.05", "simulation.seed=3", "simulation.begin_s=100"],
        sumocfg=cfg_path,
    )
    sim = scenario.simulation
    assert (sim.step_length_s, sim.seed, sim.begin_s) == (0.05, 3, 100.0)
    assert sim.duration_s == 500.0  # the configuration's end stays the end: 600 - 100
    assert (
        load_scenario(
            DEFAULT_PATH, ["simulation.duration_s=30", "simulation.warmup_s=5"], sumocfg=cfg_path
        ).simulation.duration_s
        == 30
    )
    # What the configuration does not set comes from the file, and what the file lacks from the defaults.
    bare = _sumocfg(
        tmp_path / "bare", f"<n value={json.dumps(str(ONRAMP_NET))}/><r value='../cfg/routes/cars.rou.xml'/>"
    )
    assert load_scenario(DEFAULT_PATH, sumocfg=bare).simulation.step_length_s == 0.1  # onramp.toml's
    minimal = _write(tmp_path, '[control]\ncontroller = "sumo"\n[simulation]\nseed = 5\n', "minimal.toml")
    scenario = load_scenario(minimal, sumocfg=bare)
    sim = scenario.simulation
    assert (sim.seed, sim.step_length_s, sim.duration_s, sim.begin_s) == (5, 0.1, 600.0, 0.0)
    assert scenario.network.net_file == ONRAMP_NET.resolve()  # net_file only from the configuration


def test_network_sumocfg_key_is_relative_to_the_scenario_file(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    text = _adapted_text("[network]\n", '[network]\nsumocfg = "cfg/my.sumocfg"\n')
    scenario = load_scenario(_write(tmp_path, text, "s.toml"))
    assert scenario.network.sumocfg == cfg_path.resolve()
    assert scenario.simulation.step_length_s == 0.2 and len(scenario.demand.route_files) == 2
    # --set network.sumocfg works the same, and --sumocfg takes the key's place.
    other = _sumocfg(
        tmp_path / "other", f"<n value={json.dumps(str(ONRAMP_NET))}/><r value='../cfg/routes/cars.rou.xml'/>"
    )
    scenario = load_scenario(_write(tmp_path, _adapted_text()), ["network.sumocfg=cfg/my.sumocfg"])
    assert scenario.network.sumocfg == cfg_path.resolve()
    assert load_scenario(tmp_path / "s.toml", sumocfg=other).network.sumocfg == other.resolve()


def test_explicit_net_file_beats_the_configuration(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    scenario = load_scenario(
        DEFAULT_PATH, [f"network.net_file={json.dumps(str(MERGE_NET))}"], sumocfg=cfg_path
    )
    assert scenario.network.net_file == MERGE_NET.resolve()
    # A configuration without net-file is fine when --set names the network.
    no_net = _sumocfg(tmp_path / "nonet", "<r value='../cfg/routes/cars.rou.xml'/>")
    scenario = load_scenario(DEFAULT_PATH, [f"network.net_file={json.dumps(str(MERGE_NET))}"], sumocfg=no_net)
    assert scenario.network.net_file == MERGE_NET.resolve() and len(scenario.demand.route_files) == 1


def test_another_network_in_the_configuration_drops_the_files_counting_edges(tmp_path: Path) -> None:
    (tmp_path / "r.rou.xml").write_text(_routes("passenger"), encoding="utf-8")
    cfg_path = _sumocfg(tmp_path, f"<n value={json.dumps(str(MERGE_NET))}/><r value='r.rou.xml'/>")
    scenario = load_scenario(DEFAULT_PATH, sumocfg=cfg_path)
    assert scenario.network.net_file == MERGE_NET.resolve()
    assert scenario.network.throughput_edge is None and scenario.network.count_edges == ()
    # Named on the command line, they count.
    scenario = load_scenario(DEFAULT_PATH, ['network.count_edges=["main_out", "ramp"]'], sumocfg=cfg_path)
    assert scenario.network.count_edges == ("main_out", "ramp")


def test_sumocfg_round_trips_through_scenario_to_dict(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    scenario = load_scenario(
        DEFAULT_PATH,
        ["simulation.step_length_s=0.05", 'simulation.sumo_args=["--fcd-output", "fcd.xml"]'],
        sumocfg=cfg_path,
    )
    plain = scenario_to_dict(scenario)
    assert json.loads(json.dumps(plain)) == plain
    assert plain["network"]["sumocfg"] == str(cfg_path.resolve())
    assert plain["simulation"]["step_length_s"] == 0.05  # the --set, as run
    assert len(plain["demand"]["route_files"]) == 2
    del plain["source"]
    assert scenario_from_dict(plain) == Scenario(**{**scenario.__dict__, "source": None})


BAD_SUMOCFGS = [
    # (body, option, fragment); "NET" is replaced by the shipped network's path
    ('<input><net-file value="NET"/>', None, "not well-formed XML"),
    ('<r value="r.rou.xml"/>', "net-file", "required option missing"),
    ('<n value="NET"/><r value="r.rou.xml,missing.rou.xml"/>', "route-files", "file not found: "),
    ('<n value="NET"/><r value="r.rou.xml r.rou.xml"/>', "route-files", "commas, not spaces"),
    ('<n value="NET"/><r value="r.rou.xml,"/>', "route-files", "empty file name"),
    ('<n value="none.net.xml"/>', "net-file", "file not found: "),
    ('<n value="NET"/><a value="none.add.xml"/>', "additional-files", "file not found: "),
    ('<n value="NET"/><step-length value="fast"/>', "step-length", "expected a time in seconds"),
    ('<n value="NET"/><end value="1:00"/>', "end", "expected a time"),
    ('<n value="NET"/><end value="${SUMO_PCBF_TEST_UNSET}"/>', "end", "SUMO_PCBF_TEST_UNSET is not set"),
    ('<n value="NET"/><seed value="1.5"/>', "seed", "expected an integer"),
    ('<n value="NET"/><e value="5"/><end value="6"/>', "end", "set twice"),
]


@pytest.mark.parametrize(("body", "option", "fragment"), BAD_SUMOCFGS, ids=[c[2] for c in BAD_SUMOCFGS])
def test_bad_sumocfg_is_one_line_naming_the_file_and_option(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, body: str, option: str | None, fragment: str
) -> None:
    monkeypatch.delenv("SUMO_PCBF_TEST_UNSET", raising=False)
    (tmp_path / "r.rou.xml").write_text("<routes/>", encoding="utf-8")
    cfg_path = _sumocfg(tmp_path, body.replace("NET", str(ONRAMP_NET)))
    with pytest.raises(ScenarioError) as info:
        read_sumocfg(cfg_path)
    _assert_message(info.value, cfg_path, option, fragment)
    # The loader reports the same, naming the .sumocfg (as typed with --sumocfg), not the scenario.
    _assert_message(_sumocfg_error(DEFAULT_PATH, cfg_path), cfg_path, option, fragment)


def _sumocfg_error(path: Path, sumocfg: Path, overrides: tuple[str, ...] = ()) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides, sumocfg=sumocfg)
    return info.value


def test_sumocfg_that_is_missing_or_not_a_configuration(tmp_path: Path) -> None:
    error = _sumocfg_error(DEFAULT_PATH, tmp_path / "none.sumocfg")
    assert str(error) == f"--sumocfg: file not found: {tmp_path / 'none.sumocfg'}"
    assert str(_sumocfg_error(DEFAULT_PATH, tmp_path)).startswith("--sumocfg: is a folder")
    with pytest.raises(ScenarioError) as info:
        read_sumocfg(tmp_path / "none.sumocfg")
    _assert_message(info.value, tmp_path / "none.sumocfg", None, "SUMO configuration file not found")
    error = _sumocfg_error(DEFAULT_PATH, ONRAMP_NET)
    _assert_message(error, ONRAMP_NET, None, "root element <net> (a SUMO network), expected <configuration>")
    # network.sumocfg in a scenario: a missing file is the scenario's key.
    path = _write(tmp_path, _adapted_text("[network]\n", '[network]\nsumocfg = "none.sumocfg"\n'))
    _assert_message(_error(path), path, "network.sumocfg", "file not found: ")


def test_values_from_the_sumocfg_that_the_scenario_refuses_say_so(tmp_path: Path) -> None:
    (tmp_path / "r.rou.xml").write_text(_routes("passenger"), encoding="utf-8")
    cfg_path = _sumocfg(
        tmp_path, f'<n value="{ONRAMP_NET}"/><r value="r.rou.xml"/><step-length value="2"/><end value="30"/>'
    )
    message = _assert_message(
        _sumocfg_error(DEFAULT_PATH, cfg_path),
        DEFAULT_PATH,
        "simulation.step_length_s",
        "must be in (0, 1], got 2.0",
    )
    assert message.endswith(f"(from {cfg_path}: step-length '2')")
    error = _sumocfg_error(DEFAULT_PATH, cfg_path, ("simulation.step_length_s=0.1",))
    message = _assert_message(
        error, DEFAULT_PATH, "simulation.warmup_s", "must be < simulation.duration_s = 30"
    )
    assert "(simulation.duration_s is from " in message and "end '30' - begin 0 = 30" in message
    scenario = load_scenario(
        DEFAULT_PATH, ["simulation.step_length_s=0.1", "simulation.warmup_s=5"], sumocfg=cfg_path
    )
    assert scenario.simulation.duration_s == 30.0
    # --set flows with a configuration: refused.
    error = _sumocfg_error(
        DEFAULT_PATH,
        cfg_path,
        ("simulation.step_length_s=0.1", "simulation.warmup_s=5", "demand.flows.0.id=x"),
    )
    _assert_message(error, DEFAULT_PATH, "demand.flows", "must be empty with a SUMO configuration")


def test_sumocfg_teleport_off_becomes_minus_one(tmp_path: Path) -> None:
    (tmp_path / "r.rou.xml").write_text(_routes("passenger"), encoding="utf-8")
    cfg_path = _sumocfg(
        tmp_path, f'<n value="{ONRAMP_NET}"/><r value="r.rou.xml"/><time-to-teleport value="0"/>'
    )
    assert load_scenario(DEFAULT_PATH, sumocfg=cfg_path).simulation.time_to_teleport_s == -1.0


def test_describe_scenario_says_what_came_from_the_sumocfg(tmp_path: Path) -> None:
    cfg_path = _user_setup(tmp_path)
    lines = describe_scenario(load_scenario(DEFAULT_PATH, ["simulation.seed=1"], sumocfg=cfg_path))
    assert lines[0].startswith("sumocfg ")
    for fragment in ("net ", "2 route files", "1 additional file", "step length 0.2 s", "end 600 s"):
        assert fragment in lines[0], lines[0]
    assert "seed" not in lines[0]  # the --set beat it
    assert any(line.startswith("simulation  590 s from 10 s at 0.2 s steps") for line in lines)
    default = describe_scenario(load_scenario())
    assert not default[0].startswith("sumocfg") and "main_out at 100 m" in default[1]


@settings(max_examples=40, deadline=None)
@given(
    step=st.sampled_from([0.05, 0.1, 0.125, 0.2, 0.25, 0.5]),
    begin=st.integers(min_value=0, max_value=3600),
    length=st.integers(min_value=121, max_value=7200),
    teleport=st.one_of(st.none(), st.sampled_from([-1, 0, 1, 300.5])),
    seed=st.one_of(st.none(), st.integers(min_value=0, max_value=2**31 - 1)),
    n_routes=st.integers(min_value=1, max_value=4),
    short_names=st.booleans(),
    v_attribute=st.booleans(),
    sectioned=st.booleans(),
    root=st.sampled_from(["configuration", "sumoConfiguration"]),
    extra=st.dictionaries(
        st.sampled_from(
            ["lateral-resolution", "collision.action", "max-depart-delay", "device.rerouting.probability"]
        ),
        st.sampled_from(["0.8", "warn", "-1", "0.25"]),
        max_size=3,
    ),
)
def test_generated_sumocfgs_read_back_and_load(
    tmp_path_factory: pytest.TempPathFactory,
    step: float,
    begin: int,
    length: int,
    teleport: float | None,
    seed: int | None,
    n_routes: int,
    short_names: bool,
    v_attribute: bool,
    sectioned: bool,
    root: str,
    extra: dict[str, str],
) -> None:
    folder = tmp_path_factory.mktemp("gen")
    names = [f"r{i}.rou.xml" for i in range(n_routes)]
    for index, name in enumerate(names):
        (folder / name).write_text(_routes("passenger", 1, f"v{index}_"), encoding="utf-8")
    attr = "v" if v_attribute else "value"

    def option(name: str, short: str, value: object) -> str:
        return f'<{short if short_names else name} {attr}="{value}"/>'

    inputs = [option("net-file", "n", ONRAMP_NET), option("route-files", "r", ",".join(names))]
    times = [
        option("begin", "b", begin),
        option("end", "e", begin + length),
        option("step-length", "step-length", step),
    ]
    processing = [] if teleport is None else [option("time-to-teleport", "time-to-teleport", teleport)]
    processing += [option(name, name, value) for name, value in extra.items()]
    randoms = [] if seed is None else [option("seed", "seed", seed)]
    if sectioned:
        body = "".join(
            f"<{section}>{''.join(items)}</{section}>"
            for section, items in (
                ("input", inputs),
                ("time", times),
                ("processing", processing),
                ("random_number", randoms),
            )
        )
    else:
        body = "".join(inputs + times + processing + randoms)
    cfg_path = _sumocfg(folder, body, root=root)
    cfg = read_sumocfg(cfg_path)
    assert cfg.net_file == ONRAMP_NET.resolve()
    assert cfg.route_files == tuple((folder / name).resolve() for name in names)
    assert (cfg.step_length_s, cfg.begin_s, cfg.end_s) == (step, begin, begin + length)
    assert (cfg.time_to_teleport_s, cfg.seed) == (teleport, seed)
    assert {key: cfg.options[key] for key in extra} == extra
    scenario = load_scenario(DEFAULT_PATH, sumocfg=cfg_path)
    sim = scenario.simulation
    assert (sim.step_length_s, sim.begin_s, sim.duration_s) == (step, begin, length)
    expected_teleport = 300.0 if teleport is None else (float(teleport) if teleport > 0 else -1.0)
    assert sim.time_to_teleport_s == expected_teleport
    assert sim.seed == (42 if seed is None else seed)
    assert len(scenario.demand.route_files) == n_routes
    plain = scenario_to_dict(scenario)
    del plain["source"]
    assert scenario_from_dict(plain) == Scenario(**{**scenario.__dict__, "source": None})


# --- demand.route_files, demand.additional_files ------------------------------------------------
def _no_flows(tmp_path: Path, lines: str) -> Path:
    text = _adapted_text("[demand]\n", f"[demand]\n{lines}\n")
    return _write(tmp_path, text, "routes.toml")


def test_route_files_as_a_list_or_a_comma_string(tmp_path: Path) -> None:
    for name in ("a.rou.xml", "b.rou.xml", "c.add.xml"):
        (tmp_path / name).write_text(_routes("passenger", 1, name[0]) if "rou" in name else "<additional/>")
    expected = ((tmp_path / "a.rou.xml").resolve(), (tmp_path / "b.rou.xml").resolve())
    for lines in (
        'route_files = ["a.rou.xml", "b.rou.xml"]\nadditional_files = ["c.add.xml"]',
        'route_files = "a.rou.xml, b.rou.xml"\nadditional_files = "c.add.xml"',
    ):
        scenario = load_scenario(_no_flows(tmp_path, lines), ["demand.flows=[]"])
        assert scenario.demand.route_files == expected
        assert scenario.demand.route_file == expected[0]
        assert scenario.demand.additional_files == ((tmp_path / "c.add.xml").resolve(),)
    # The old single route_file still works and is the one-entry list.
    scenario = load_scenario(_no_flows(tmp_path, 'route_file = "a.rou.xml"'), ["demand.flows=[]"])
    assert scenario.demand.route_files == expected[:1]
    # Additional files alone count as traffic (they can hold vehicles); flows may come with them.
    scenario = load_scenario(_no_flows(tmp_path, 'additional_files = ["c.add.xml"]'), ["demand.flows=[]"])
    assert scenario.demand.route_files == () and scenario.demand.flows == ()
    assert len(load_scenario(_no_flows(tmp_path, 'additional_files = ["c.add.xml"]')).demand.flows) == 2


ROUTE_FILE_ERRORS = [
    ('route_files = ["a.rou.xml", "none.rou.xml"]', "demand.route_files[1]", "file not found: "),
    ('route_files = "a.rou.xml,none.rou.xml"', "demand.route_files", "file not found: "),
    ('route_files = "a.rou.xml,,b.rou.xml"', "demand.route_files", "empty file name"),
    ('route_files = ["a.rou.xml", 3]', "demand.route_files[1]", "expected a file name"),
    ("route_files = 3", "demand.route_files", "expected a list of files or a comma-separated string"),
    ('route_files = ["a.rou.xml", "./a.rou.xml"]', "demand.route_files[1]", "is listed twice"),
    (
        'route_file = "a.rou.xml"\nroute_files = ["b.rou.xml"]',
        "demand.route_files",
        "set demand.route_file or demand.route_files, not both",
    ),
    ('additional_files = ["none.add.xml"]', "demand.additional_files[0]", "file not found: "),
]


@pytest.mark.parametrize(
    ("lines", "key", "fragment"), ROUTE_FILE_ERRORS, ids=[c[0] for c in ROUTE_FILE_ERRORS]
)
def test_bad_route_files_are_refused(tmp_path: Path, lines: str, key: str, fragment: str) -> None:
    for name in ("a.rou.xml", "b.rou.xml"):
        (tmp_path / name).write_text(_routes("passenger", 1, name[0]), encoding="utf-8")
    path = _no_flows(tmp_path, lines)
    _assert_message(_error(path, ("demand.flows=[]",)), path, key, fragment)


def test_route_files_with_flows_are_refused(tmp_path: Path) -> None:
    (tmp_path / "a.rou.xml").write_text(_routes("passenger"), encoding="utf-8")
    path = _no_flows(tmp_path, 'route_files = ["a.rou.xml"]')
    _assert_message(_error(path), path, "demand.flows", "must be empty when demand.route_files is given")


# --- simulation.sumo_args -----------------------------------------------------------------------
def test_sumo_args_pass_through(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    args = ["--fcd-output", "fcd.xml", "--max-depart-delay", "-1", "--lateral-resolution=0.8"]
    scenario = load_scenario(path, [("simulation.sumo_args", args)])
    assert scenario.simulation.sumo_args == tuple(args)
    assert scenario_to_dict(scenario)["simulation"]["sumo_args"] == args


SUMO_ARGS_ERRORS = [
    ('"--fcd-output fcd.xml"', "simulation.sumo_args", "expected a list of strings"),
    ('["--fcd-output", 3]', "simulation.sumo_args[1]", "expected a string, got 3"),
    ('["--fcd-output", ""]', "simulation.sumo_args[1]", "must not be empty"),
    ('["--step-length", "0.2"]', "simulation.sumo_args[0]", "is set by simulation.step_length_s"),
    ('["--end=100"]', "simulation.sumo_args[0]", "is set by simulation.duration_s"),
    ('["-n", "x.net.xml"]', "simulation.sumo_args[0]", "is set by network.net_file"),
    ('["-c", "x.sumocfg"]', "simulation.sumo_args[0]", "is set by network.sumocfg"),
    ('["--additional-files", "x.add.xml"]', "simulation.sumo_args[0]", "is set by demand.additional_files"),
    ('["--seed", "1"]', "simulation.sumo_args[0]", "is set by simulation.seed"),
]


@pytest.mark.parametrize(("value", "key", "fragment"), SUMO_ARGS_ERRORS, ids=[c[0] for c in SUMO_ARGS_ERRORS])
def test_bad_sumo_args_are_refused(tmp_path: Path, value: str, key: str, fragment: str) -> None:
    path = _write(tmp_path, _adapted_text())
    _assert_message(_error(path, (f"simulation.sumo_args={value}",)), path, key, fragment)


# --- network.throughput_edge, network.count_edges ---------------------------------------------
@pytest.mark.parametrize(
    "path",
    sorted(SCENARIOS_DIR.glob("*.toml")) + sorted((SCENARIOS_DIR / "paper").glob("*.toml")),
    ids=lambda p: p.name,
)
def test_every_shipped_scenario_names_its_counting_edge(path: Path) -> None:
    # throughput_edge has no default any more: the shipped scenarios keep counting on main_out.
    assert tomllib.loads(path.read_text(encoding="utf-8"))["network"]["throughput_edge"] == "main_out"
    scenario = load_scenario(path)
    assert scenario.network.throughput_edge == "main_out"
    assert scenario.network.count_edges == ("main_out",)


def test_count_edges_default_extend_and_none(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    assert load_scenario(path).network.count_edges == ("main_out",)
    network = load_scenario(path, ['network.count_edges=["merge", "main_out"]']).network
    assert network.count_edges == ("main_out", "merge")  # throughput_edge first, no repeats
    network = load_scenario(
        path, ['network.throughput_edge=""', 'network.count_edges=["merge", "main_in"]']
    ).network
    assert (network.throughput_edge, network.count_edges) == (None, ("merge", "main_in"))
    network = load_scenario(path, ['network.throughput_edge=""']).network
    assert (network.throughput_edge, network.count_edges) == (None, ())
    plain = scenario_to_dict(load_scenario(path, ['network.throughput_edge=""']))
    assert plain["network"]["throughput_edge"] is None and plain["network"]["count_edges"] == []
    del plain["source"]
    assert scenario_from_dict(plain).network == network


COUNT_EDGE_ERRORS = [
    (
        'network.count_edges=["merge", "main_ou"]',
        "network.count_edges[1]",
        "(did you mean 'main_out' or 'main_in'?)",
    ),
    ('network.count_edges=["nowhere_at_all"]', "network.count_edges[0]", "edge 'nowhere_at_all' is not in "),
    ("network.count_edges=main_out", "network.count_edges", "expected a list of edge ids"),
    ('network.count_edges=["merge", "merge"]', "network.count_edges[1]", "listed twice"),
    ('network.count_edges=[""]', "network.count_edges[0]", "expected an edge id (a non-empty string)"),
    ('network.throughput_edge=" "', "network.throughput_edge", "must not be blank"),
]


@pytest.mark.parametrize(
    ("override", "key", "fragment"), COUNT_EDGE_ERRORS, ids=[c[0] for c in COUNT_EDGE_ERRORS]
)
def test_bad_count_edges_are_refused(tmp_path: Path, override: str, key: str, fragment: str) -> None:
    path = _write(tmp_path, _adapted_text())
    _assert_message(_error(path, (override,)), path, key, fragment)


def test_counting_position_must_lie_on_every_counting_edge(tmp_path: Path) -> None:
    from sumo_pcbf.scenario import _read_network_edges

    edges = _read_network_edges(ONRAMP_NET)
    shortest = min(edges, key=lambda edge: edges[edge])
    path = _write(tmp_path, _adapted_text())
    error = _error(
        path, (f'network.count_edges=["{shortest}"]', f"network.throughput_pos_m={edges[shortest] + 1}")
    )
    _assert_message(error, path, "network.throughput_pos_m", f"(the length of edge {shortest!r})")


# --- control.vtypes -------------------------------------------------------------------------------
def test_control_vtypes_of_flows_and_route_files(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    assert load_scenario(path).control.vtypes == ()
    assert load_scenario(path, ['control.vtypes=["car"]']).control.vtypes == ("car",)
    _assert_message(
        _error(path, ('control.vtypes=["cars"]',)),
        path,
        "control.vtypes[0]",
        "vType 'cars' is not defined by the demand (did you mean 'car'?)",
    )
    cfg_path = _user_setup(tmp_path)
    scenario = load_scenario(DEFAULT_PATH, ['control.vtypes=["truck", "DEFAULT_VEHTYPE"]'], sumocfg=cfg_path)
    assert scenario.control.vtypes == ("truck", "DEFAULT_VEHTYPE")
    message = _assert_message(
        _sumocfg_error(DEFAULT_PATH, cfg_path, ('control.vtypes=["car"]',)),
        DEFAULT_PATH,
        "control.vtypes[0]",
        "its vTypes are: 'passenger', 'truck'",
    )
    assert message.endswith('(in --set control.vtypes=["car"])')


@pytest.mark.parametrize(
    ("override", "key", "fragment"),
    [
        ('control.vtypes="car"', "control.vtypes", "expected a list of vType ids"),
        ("control.vtypes=[1]", "control.vtypes[0]", "expected a vType id (a non-empty string), got 1"),
        ('control.vtypes=["car", "car"]', "control.vtypes[1]", "listed twice"),
    ],
)
def test_bad_control_vtypes_are_refused(tmp_path: Path, override: str, key: str, fragment: str) -> None:
    path = _write(tmp_path, _adapted_text())
    _assert_message(_error(path, (override,)), path, key, fragment)


def test_control_vtypes_check_is_skipped_for_unreadable_route_files(tmp_path: Path) -> None:
    (tmp_path / "broken.rou.xml").write_text("<routes><vType id='a'", encoding="utf-8")
    path = _no_flows(tmp_path, 'route_files = ["broken.rou.xml"]')
    scenario = load_scenario(path, ["demand.flows=[]", 'control.vtypes=["anything"]'])
    assert scenario.control.vtypes == ("anything",)  # SUMO reports the broken file when it loads it


def test_step_lengths_from_0_05_to_0_5_are_accepted(tmp_path: Path) -> None:
    path = _write(tmp_path, _adapted_text())
    for step in (0.05, 0.1, 0.2, 0.25, 0.5):
        assert load_scenario(path, [f"simulation.step_length_s={step}"]).simulation.step_length_s == step


def test_a_users_configuration_with_the_default_settings_is_named_after_it():
    """Outputs of `sumo-pcbf run --sumocfg X.sumocfg` go to runs/X, not runs/onramp."""
    cfg = NETWORKS_DIR / "real" / "i24_nashville" / "i24_nashville.sumocfg"
    assert load_scenario(None, sumocfg=cfg).name == "i24_nashville"
    assert load_scenario(None, ['name="mine"'], sumocfg=cfg).name == "mine"
    assert load_scenario(SCENARIOS_DIR / "onramp.toml", sumocfg=cfg).name == "onramp"
