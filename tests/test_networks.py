"""Tests of the road networks: specs, reproducible builds, shipped files, CLI, plain SUMO runs."""

from __future__ import annotations

import argparse
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sumo_pcbf.sumo import networks
from sumo_pcbf.sumo.networks import (
    ACCEL_LANE_INDEX,
    EDGE_MAIN_IN,
    EDGE_MAIN_OUT,
    EDGE_MERGE,
    EDGE_RAMP,
    MAIN_ROUTE_EDGES,
    NODE_MAIN_END,
    NODE_MAIN_START,
    NODE_MERGE_END,
    NODE_MERGE_POINT,
    NODE_RAMP_START,
    RAMP_ROUTE_EDGES,
    SHIPPED,
    NetworkSpec,
    add_network_arguments,
    build_network,
    network_command,
    shipped_networks_dir,
    write_plain_xml,
)

REPO_ROOT = Path(__file__).resolve().parents[1]
PLAIN_SUFFIXES = (".nod.xml", ".edg.xml", ".con.xml", ".net.xml")


def _netconvert_available() -> bool:
    try:
        networks.find_netconvert()
    except RuntimeError:
        return False
    return True


needs_netconvert = pytest.mark.skipif(not _netconvert_available(), reason="netconvert missing")


def _sumo_binary() -> str | None:
    beside_interpreter = Path(sys.executable).parent / "sumo"
    if beside_interpreter.is_file():
        return str(beside_interpreter)
    return shutil.which("sumo")


def _read_net(path: Path):  # -> sumolib.net.Net
    sumolib = pytest.importorskip("sumolib")
    return sumolib.net.readNet(str(path))


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sumo-pcbf network")
    add_network_arguments(parser)
    return parser


# --- Specs ------------------------------------------------------------------------------------
def test_shipped_specs_are_the_two_documented_networks() -> None:
    assert set(SHIPPED) == {"merge_1lane", "onramp_2lane"}
    for name, spec in SHIPPED.items():
        assert spec.name == name
    paper = SHIPPED["merge_1lane"]
    assert (paper.main_lanes, paper.accel_lane_length_m, paper.has_accel_lane) == (1, 0.0, False)
    onramp = SHIPPED["onramp_2lane"]
    assert (onramp.main_lanes, onramp.accel_lane_length_m, onramp.merge_lanes) == (2, 250.0, 3)
    assert onramp.main_speed_mps == pytest.approx(120 / 3.6)


@pytest.mark.parametrize("spec", list(SHIPPED.values()), ids=list(SHIPPED))
def test_ramp_geometry_has_the_spec_length_and_angle(spec: NetworkSpec) -> None:
    start_x, start_y = spec.ramp_start_xy_m
    end_x, end_y = spec.ramp_end_xy_m
    assert math.hypot(end_x - start_x, end_y - start_y) == pytest.approx(spec.ramp_length_m)
    angle_deg = math.degrees(math.atan2(end_y - start_y, end_x - start_x))
    assert angle_deg == pytest.approx(spec.ramp_angle_deg)
    assert start_y < 0.0  # the ramp comes from the lower side
    assert spec.merge_point_xy_m == (spec.main_upstream_length_m, 0.0)


@pytest.mark.parametrize(
    ("field", "bad_value"),
    [
        ("name", ""),
        ("name", "../escape"),
        ("name", "a--b"),
        ("main_lanes", 0),
        ("main_lanes", 1.5),
        ("main_lanes", True),
        ("main_upstream_length_m", 10.0),
        ("main_downstream_length_m", -1.0),
        ("ramp_length_m", math.nan),
        ("ramp_angle_deg", 0.0),
        ("ramp_angle_deg", 80.0),
        ("accel_lane_length_m", 10.0),
        ("accel_lane_length_m", -5.0),
        ("main_speed_mps", 0.0),
        ("ramp_speed_mps", math.inf),
        ("ramp_speed_mps", "fast"),
    ],
)
def test_invalid_spec_raises_value_error_naming_the_field(field: str, bad_value: object) -> None:
    with pytest.raises(ValueError, match=field) as raised:
        SHIPPED["merge_1lane"].replace(**{field: bad_value})
    assert repr(bad_value) in str(raised.value) or str(bad_value) in str(raised.value)


def test_plain_xml_is_deterministic_and_path_free(tmp_path: Path) -> None:
    first = write_plain_xml(SHIPPED["onramp_2lane"], tmp_path / "a")
    second = write_plain_xml(SHIPPED["onramp_2lane"], tmp_path / "b")
    assert set(first) == {"nodes", "edges", "connections"}
    for kind, path in first.items():
        assert path.read_bytes() == second[kind].read_bytes()
        assert str(tmp_path) not in path.read_text(encoding="utf-8")


# --- Shipped files ------------------------------------------------------------------------------
def test_shipped_networks_dir_holds_every_shipped_file() -> None:
    directory = shipped_networks_dir()
    for name in SHIPPED:
        for suffix in PLAIN_SUFFIXES:
            assert (directory / f"{name}{suffix}").is_file()


@pytest.mark.sumo
@needs_netconvert
@pytest.mark.parametrize("name", list(SHIPPED))
def test_rebuild_is_byte_identical_to_shipped(name: str, tmp_path: Path) -> None:
    net_path = build_network(SHIPPED[name], tmp_path)
    assert net_path == tmp_path / f"{name}.net.xml"
    for suffix in PLAIN_SUFFIXES:
        rebuilt = (tmp_path / f"{name}{suffix}").read_bytes()
        shipped = (shipped_networks_dir() / f"{name}{suffix}").read_bytes()
        assert rebuilt == shipped, f"{name}{suffix} differs from the shipped file"
    text = net_path.read_text(encoding="utf-8")
    assert str(tmp_path) not in text
    assert "generated on" not in text  # the build timestamp is stripped


def test_merge_1lane_topology() -> None:
    net = _read_net(shipped_networks_dir() / "merge_1lane.net.xml")
    assert {edge.getID() for edge in net.getEdges()} == {
        EDGE_MAIN_IN,
        EDGE_RAMP,
        EDGE_MERGE,
        EDGE_MAIN_OUT,
    }
    for edge_id in (EDGE_MAIN_IN, EDGE_RAMP, EDGE_MERGE, EDGE_MAIN_OUT):
        assert net.getEdge(edge_id).getLaneNumber() == 1
    merge_point = net.getNode(NODE_MERGE_POINT)
    assert merge_point.getType() == "zipper"
    assert merge_point.getCoord() == pytest.approx((300.0, 0.0))
    # Both the ramp lane and the main lane feed the single merge lane.
    for edge_id in (EDGE_MAIN_IN, EDGE_RAMP):
        targets = [conn.getToLane().getID() for conn in net.getEdge(edge_id).getLane(0).getOutgoing()]
        assert targets == [f"{EDGE_MERGE}_0"]
    assert {node.getID() for node in net.getNodes()} == {
        NODE_MAIN_START,
        NODE_RAMP_START,
        NODE_MERGE_POINT,
        NODE_MERGE_END,
        NODE_MAIN_END,
    }


def _assert_accel_lane_topology(net, main_lanes: int) -> None:  # net: sumolib.net.Net
    assert net.getEdge(EDGE_MAIN_IN).getLaneNumber() == main_lanes
    assert net.getEdge(EDGE_RAMP).getLaneNumber() == 1
    assert net.getEdge(EDGE_MAIN_OUT).getLaneNumber() == main_lanes
    merge = net.getEdge(EDGE_MERGE)
    assert merge.getLaneNumber() == main_lanes + 1
    accel_lane = merge.getLane(ACCEL_LANE_INDEX)
    assert accel_lane.isAccelerationLane()
    assert accel_lane.getOutgoing() == []  # the acceleration lane ends
    ramp_targets = [conn.getToLane() for conn in net.getEdge(EDGE_RAMP).getLane(0).getOutgoing()]
    assert [lane.getID() for lane in ramp_targets] == [f"{EDGE_MERGE}_{ACCEL_LANE_INDEX}"]
    for main_lane in range(main_lanes):
        upstream = net.getEdge(EDGE_MAIN_IN).getLane(main_lane).getOutgoing()
        assert [c.getToLane().getIndex() for c in upstream] == [main_lane + 1]
        downstream = merge.getLane(main_lane + 1).getOutgoing()
        assert [c.getToLane().getID() for c in downstream] == [f"{EDGE_MAIN_OUT}_{main_lane}"]
    assert net.getNode(NODE_MERGE_POINT).getType() == "priority"


def test_onramp_2lane_topology() -> None:
    net = _read_net(shipped_networks_dir() / "onramp_2lane.net.xml")
    _assert_accel_lane_topology(net, main_lanes=2)
    assert net.getNode(NODE_MERGE_POINT).getCoord() == pytest.approx((800.0, 0.0))
    assert net.getNode(NODE_MERGE_END).getCoord() == pytest.approx((1050.0, 0.0))
    # SUMO trims the acceleration lane by the junction areas at both ends, by a few metres only.
    accel_length_m = net.getEdge(EDGE_MERGE).getLane(ACCEL_LANE_INDEX).getLength()
    assert 240.0 < accel_length_m <= 250.0


@pytest.mark.sumo
@needs_netconvert
def test_non_default_spec_builds_with_extra_lane_on_merge(tmp_path: Path) -> None:
    spec = SHIPPED["onramp_2lane"].replace(name="onramp_3lane", main_lanes=3, accel_lane_length_m=150.0)
    net = _read_net(build_network(spec, tmp_path))
    _assert_accel_lane_topology(net, main_lanes=3)
    assert net.getNode(NODE_MERGE_END).getCoord() == pytest.approx((950.0, 0.0))


# --- Command line --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["build", "merge_1lane", "--main-lanes", "0"], "main_lanes"),
        (["build", "merge_1lane", "--main-lanes", "two"], "--main-lanes"),
        (["build", "merge_1lane", "--ramp-angle-deg", "90", "--name", "x"], "ramp_angle_deg"),
        (["build", "no_such_network"], "no_such_network"),
        (["build", "--ramp-length-m", "200"], "exactly one"),
        (["build", "merge_1lane", "onramp_2lane", "--name", "x"], "exactly one"),
        # Changing a shipped network in place would break "rebuild == shipped".
        (["build", "merge_1lane", "--ramp-angle-deg", "20"], "refusing"),
    ],
)
def test_network_command_bad_arguments_exit_2_with_one_line(
    argv: list[str], expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status = network_command(_parser().parse_args(argv))
    captured = capsys.readouterr()
    assert status == 2
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert expected in lines[0]
    assert "Traceback" not in captured.err


@pytest.mark.sumo
@needs_netconvert
def test_network_command_builds_a_new_network(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["build", "merge_1lane", "--name", "steep", "--ramp-angle-deg", "30"]
    status = network_command(_parser().parse_args([*argv, "--out", str(tmp_path)]))
    assert status == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / "steep.net.xml")
    assert (tmp_path / "steep.net.xml").is_file()


@pytest.mark.sumo
@needs_netconvert
def test_module_entry_point_rebuilds_all_shipped(tmp_path: Path) -> None:
    completed = subprocess.run(
        [sys.executable, "-m", "sumo_pcbf.sumo.networks", "build", "--out", str(tmp_path)],
        cwd=REPO_ROOT,
        env={**os.environ, "PYTHONPATH": str(REPO_ROOT)},
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert completed.returncode == 0, completed.stderr
    for name in SHIPPED:
        assert (tmp_path / f"{name}.net.xml").read_bytes() == (
            shipped_networks_dir() / f"{name}.net.xml"
        ).read_bytes()


# --- Plain SUMO on the shipped networks ---------------------------------------------------------
def _write_routes(path: Path, main_veh_per_hour: float, ramp_veh_per_hour: float) -> None:
    # Flows for 60 s; the simulation then runs until every car has left the network.
    path.write_text(
        f"""<routes>
    <vType id="car" vClass="passenger"/>
    <route id="main" edges="{" ".join(MAIN_ROUTE_EDGES)}"/>
    <route id="ramp" edges="{" ".join(RAMP_ROUTE_EDGES)}"/>
    <flow id="main" type="car" route="main" begin="0" end="60" vehsPerHour="{main_veh_per_hour}"
          departLane="best" departSpeed="max"/>
    <flow id="ramp" type="car" route="ramp" begin="0" end="60" vehsPerHour="{ramp_veh_per_hour}"
          departLane="best" departSpeed="max"/>
</routes>
""",
        encoding="utf-8",
    )


@pytest.mark.sumo
@pytest.mark.parametrize("name", list(SHIPPED))
def test_plain_sumo_run_has_no_collisions_or_teleports(name: str, tmp_path: Path) -> None:
    sumo = _sumo_binary()
    if sumo is None:
        pytest.skip("sumo binary missing")
    routes = tmp_path / "flows.rou.xml"
    _write_routes(routes, main_veh_per_hour=1200, ramp_veh_per_hour=400)
    statistics = tmp_path / "statistics.xml"
    tripinfo = tmp_path / "tripinfo.xml"
    completed = subprocess.run(
        [
            sumo,
            "--net-file",
            str(shipped_networks_dir() / f"{name}.net.xml"),
            "--route-files",
            str(routes),
            "--step-length",
            "0.1",
            "--seed",
            "42",
            "--collision.action",
            "warn",
            "--collision.check-junctions",
            "--collision.mingap-factor",
            "0",
            "--statistic-output",
            str(statistics),
            "--tripinfo-output",
            str(tripinfo),
            "--no-step-log",
            "--duration-log.disable",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert completed.returncode == 0, completed.stderr
    root = ET.parse(statistics).getroot()
    vehicles = root.find("vehicles").attrib
    assert int(vehicles["loaded"]) >= 25
    assert vehicles["inserted"] == vehicles["loaded"]
    assert int(vehicles["waiting"]) == 0
    assert int(root.find("teleports").attrib["total"]) == 0
    assert int(root.find("safety").attrib["collisions"]) == 0
    trips = ET.parse(tripinfo).getroot().findall("tripinfo")
    assert len(trips) == int(vehicles["loaded"])  # everyone arrived
    ramp_trips = [trip for trip in trips if trip.get("id", "").startswith("ramp")]
    assert ramp_trips, "no ramp vehicle arrived"
    # No starvation: ramp cars enter at once and never stand still while merging.
    assert max(float(trip.get("departDelay")) for trip in ramp_trips) < 1.0
    assert max(float(trip.get("waitingTime")) for trip in ramp_trips) == 0.0
