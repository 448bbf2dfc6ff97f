"""The test networks of tests/netcases.py, checked with plain SUMO (SUMO's own drivers, no plugin).

Each case runs once in its own process (libsumo allows one simulation per process and a crash inside
it would take pytest down): ``sumo -c CASE.sumocfg`` with collision checks on junctions and a
tripinfo output. The worker counts collisions and teleports, records where vehicles stood still and
what the traffic lights showed; the tests then check that every inserted vehicle reached the exit of
its flow and that the case's own property holds.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from itertools import pairwise
from pathlib import Path

import pytest
from netcases import CASES, NetCase, build_case

pytestmark = pytest.mark.sumo

# argv: a JSON list of [name, sumocfg, tripinfo output, end s]. Prints one JSON object: name -> result.
# One process runs every case in turn (close() then start() again), so libsumo is loaded only once.
_WORKER = """
import json, sys
import libsumo as S

V = S.vehicle
results = {}
for name, cfg, tripinfo, end in json.loads(sys.argv[1]):
    S.start(["sumo", "-c", cfg, "--collision.action", "warn", "--collision.check-junctions",
             "--collision.mingap-factor", "0", "--tripinfo-output", tripinfo,
             "--no-step-log", "--no-warnings"])
    out = dict(collisions=0, teleports=0, loaded=0, departed=0, arrived=0,
               tls={tls: [] for tls in S.trafficlight.getIDList()})
    halted, at_red = {}, {}
    while S.simulation.getTime() < end - 1e-6:
        S.simulationStep()
        t = round(S.simulation.getTime(), 1)
        out["collisions"] += S.simulation.getCollidingVehiclesNumber()
        out["teleports"] += S.simulation.getStartingTeleportNumber()
        out["loaded"] += S.simulation.getLoadedNumber()
        out["departed"] += S.simulation.getDepartedNumber()
        out["arrived"] += S.simulation.getArrivedNumber()
        for tls, changes in out["tls"].items():
            state = S.trafficlight.getRedYellowGreenState(tls)
            if not changes or changes[-1][1] != state:
                changes.append([t, state])
        for v in V.getIDList():
            if V.getSpeed(v) >= 0.1:
                continue
            halted.setdefault(V.getRoadID(v), set()).add(v)
            for tls, _index, distance, state in V.getNextTLS(v)[:1]:
                if state in "rR" and distance < 50.0:
                    at_red.setdefault(tls, set()).add(v)
    out["expected_left"] = S.simulation.getMinExpectedNumber()
    S.close()
    out["halted"] = {edge: sorted(ids) for edge, ids in sorted(halted.items())}
    out["halted_at_red"] = {tls: sorted(ids) for tls, ids in sorted(at_red.items())}
    results[name] = out
print(json.dumps(results))
"""


def _flow_of(vehicle_id: str, case: NetCase) -> str:
    """The flow a vehicle ``<flow>.<n>`` belongs to."""
    flow = vehicle_id.rpartition(".")[0]
    assert flow in case.exits, f"vehicle {vehicle_id} belongs to no flow of {sorted(case.exits)}"
    return flow


def _edge_of_lane(lane_id: str) -> str:
    return lane_id.rpartition("_")[0]


def _flow_edges(case: NetCase) -> dict[str, list[str]]:
    """Flow id -> the edges of its route, read from the route files."""
    edges = {}
    for path in case.route_files:
        for flow in ET.parse(path).getroot().iter("flow"):
            edges[flow.get("id")] = flow.find("route").get("edges").split()
    return edges


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory):
    """``built(name)``: the case, built once per module, each in its own folder (all at the first call,
    netconvert runs in parallel)."""
    root = tmp_path_factory.mktemp("netcases")
    cases: dict[str, NetCase] = {}

    def build(name: str) -> NetCase:
        if not cases:
            with ThreadPoolExecutor(max_workers=min(len(CASES), os.cpu_count() or 1)) as pool:
                cases.update(zip(CASES, pool.map(lambda n: build_case(n, root / n), CASES), strict=True))
        return cases[name]

    return build


@pytest.fixture(scope="module")
def run_case(built, tmp_path_factory: pytest.TempPathFactory):
    """``run_case(name)`` -> (case, worker result, tripinfos). The first call runs every case with plain
    SUMO in one worker process."""
    pytest.importorskip("libsumo")
    runs: dict[str, tuple[NetCase, dict, list[dict[str, str]]]] = {}

    def run_all() -> None:
        root = tmp_path_factory.mktemp("netcase_runs")
        worker = root / "worker.py"
        worker.write_text(_WORKER, encoding="utf-8")
        cases = {name: built(name) for name in CASES}
        jobs = [
            [name, str(case.sumocfg), str(root / f"{name}.tripinfo.xml"), case.duration_s]
            for name, case in cases.items()
        ]
        completed = subprocess.run(
            [sys.executable, str(worker), json.dumps(jobs)],
            capture_output=True,
            text=True,
            timeout=300,
            check=False,
            env={**os.environ, "PYTHONPATH": os.pathsep.join(path for path in sys.path if path)},
        )
        assert completed.returncode == 0, completed.stderr
        results = json.loads(completed.stdout.strip().splitlines()[-1])
        for name, case in cases.items():
            tripinfo = ET.parse(root / f"{name}.tripinfo.xml").getroot().iter("tripinfo")
            runs[name] = (case, results[name], [dict(trip.attrib) for trip in tripinfo])

    def run(name: str) -> tuple[NetCase, dict, list[dict[str, str]]]:
        if not runs:
            run_all()
        return runs[name]

    return run


# --- Every case ------------------------------------------------------------------------------------
def test_cases_are_the_documented_ones() -> None:
    assert CASES == (
        "diverge_queue",
        "two_merges",
        "lane_drop",
        "offramp_two_changes",
        "ramp_metering",
        "priority_junction",
        "trucks",
        "weave_short_exit",
    )
    with pytest.raises(ValueError, match="unknown case"):
        build_case("no_such_case", Path("unused"))


@pytest.mark.parametrize("name", CASES)
def test_build_is_deterministic(name: str, built, tmp_path: Path) -> None:
    first = built(name)
    second = build_case(name, tmp_path)
    first_dir = first.sumocfg.parent
    files = sorted(path.name for path in first_dir.iterdir() if path.name.startswith(name + "."))
    assert files == sorted(path.name for path in tmp_path.iterdir())
    for file_name in files:
        assert (first_dir / file_name).read_bytes() == (tmp_path / file_name).read_bytes(), file_name
    # No absolute path ends up in the files.
    assert str(first_dir).encode() not in first.net_file.read_bytes() + first.sumocfg.read_bytes()
    assert (second.name, second.exits, second.tls_ids) == (name, first.exits, first.tls_ids)
    assert second.duration_s == first.duration_s


@pytest.mark.parametrize("name", CASES)
def test_case_files(name: str, built) -> None:
    import sumolib

    case = built(name)
    assert case.name == name and case.net_file.is_file()
    assert all(path.parent == case.sumocfg.parent for path in (case.net_file, *case.route_files))
    options = {child.tag: child.get("value") for group in ET.parse(case.sumocfg).getroot() for child in group}
    assert options["net-file"] == case.net_file.name
    assert options["route-files"].split(",") == [path.name for path in case.route_files]
    assert float(options["step-length"]) == 0.1
    assert float(options["begin"]) == 0.0
    assert float(options["end"]) == case.duration_s
    net = sumolib.net.readNet(str(case.net_file))
    assert sorted(tls.getID() for tls in net.getTrafficLights()) == sorted(case.tls_ids)
    flows = _flow_edges(case)
    assert set(flows) == set(case.exits)
    for flow_id, edges in flows.items():
        # A vehicle "<flow>.<n>" maps to exactly one flow.
        assert "." not in flow_id
        assert edges[-1] == case.exits[flow_id]
        for up, down in pairwise(edges):  # the route is connected in the net
            assert net.getEdge(down) in net.getEdge(up).getOutgoing(), (flow_id, up, down)
    for path in case.route_files:
        for flow in ET.parse(path).getroot().iter("flow"):
            assert flow.get("departLane").isdigit() and float(flow.get("departSpeed")) > 0
            assert flow.get("type") in {"car", "truck"}
            for stop in flow.iter("stop"):  # stops lie on a lane of the route
                lane = net.getLane(stop.get("lane"))
                assert lane.getEdge().getID() in flows[flow.get("id")]
                assert 0.0 < float(stop.get("endPos")) <= lane.getLength()


@pytest.mark.parametrize("name", CASES)
def test_plain_sumo_is_safe_and_everyone_arrives(name: str, run_case) -> None:
    case, result, trips = run_case(name)
    assert result["collisions"] == 0
    assert result["teleports"] == 0
    assert result["loaded"] >= 55
    # Everything loaded was inserted and has arrived before the end.
    assert result["departed"] == result["loaded"]
    assert result["arrived"] == result["departed"]
    assert result["expected_left"] == 0
    assert len(trips) == result["arrived"]
    seen = set()
    for trip in trips:
        flow = _flow_of(trip["id"], case)
        seen.add(flow)
        assert _edge_of_lane(trip["arrivalLane"]) == case.exits[flow], trip["id"]
    assert seen == set(case.exits)  # every flow put vehicles on the road


# --- Each case's own property ------------------------------------------------------------------------
def test_diverge_queue_forms_right_behind_the_diverge(run_case) -> None:
    import sumolib

    case, result, _ = run_case("diverge_queue")
    net = sumolib.net.readNet(str(case.net_file))
    flows = _flow_edges(case)
    to_a, to_b = flows["to_a_l1"], flows["to_b"]
    split = next(k for k, (a, b) in enumerate(zip(to_a, to_b, strict=False)) if a != b)
    # Edges of branch B whose start lies within 100 m of the diverge (lane lengths, junctions ignored).
    near, offset = [], 0.0
    for edge_id in to_b[split:]:
        if offset >= 100.0:
            break
        near.append(edge_id)
        offset += net.getEdge(edge_id).getLength()
    queued = {v for edge_id in near for v in result["halted"].get(edge_id, []) if _flow_of(v, case) == "to_b"}
    assert len(queued) >= 3, result["halted"]
    # The approach and the first 150 m of both branches are cut into short edges.
    short = [net.getEdge(edge_id).getLength() for edge_id in to_a[1:-1] + to_b[split:-1]]
    assert max(short) <= 15.0


def test_diverge_queue_lines_are_short(built) -> None:
    from sumo_pcbf.sumo.lanegraph import build_lane_table

    case = built("diverge_queue")
    table = build_lane_table(case.net_file)
    flows = _flow_edges(case)
    routes = (flows["to_a_l1"], flows["to_b"])
    long_edges = {route[0] for route in routes} | {route[-1] for route in routes}
    line_of = {lane: int(table.line[table.lane_index(lane)]) for lane in table.lane_ids}
    # Lines that touch the long first and last edges run on along them; all others are short.
    long_lines = {line for lane, line in line_of.items() if _edge_of_lane(lane) in long_edges}
    short_edges = {edge for route in routes for edge in route} - long_edges
    lines = {line_of[lane] for lane in table.lane_ids if _edge_of_lane(lane) in short_edges} - long_lines
    lengths = sorted(float(table.line_length[k]) for k in lines)
    assert len(lengths) >= 15
    assert max(lengths) < 100.0, lengths
    assert sorted(lengths)[len(lengths) // 2] < 30.0, lengths  # median


def test_two_merges_both_ramps_deliver(run_case) -> None:
    case, _, trips = run_case("two_merges")
    for ramp in ("ramp1", "ramp2"):
        theirs = [trip for trip in trips if _flow_of(trip["id"], case) == ramp]
        assert len(theirs) >= 15
        assert {_edge_of_lane(trip["departLane"]) for trip in theirs} == {"r" + ramp[-1]}


def test_lane_drop_vehicles_from_the_dropped_lane_arrive(run_case) -> None:
    case, _, trips = run_case("lane_drop")
    dropped = [trip for trip in trips if trip["departLane"] == "a_0"]
    assert len(dropped) >= 15
    assert {_flow_of(trip["id"], case) for trip in dropped} == {"lane0"}
    assert all(trip["arrivalLane"].startswith("b_") for trip in dropped)


def test_offramp_left_lane_starters_reach_the_offramp(run_case) -> None:
    case, _, trips = run_case("offramp_two_changes")
    left = [trip for trip in trips if _flow_of(trip["id"], case) == "off_l2"]
    assert len(left) >= 10
    assert all(trip["departLane"] == "m1_2" for trip in left)
    assert all(_edge_of_lane(trip["arrivalLane"]) == "off" for trip in left)


def test_ramp_metering_signal_cycles_and_ramp_vehicles_stop_at_red(run_case) -> None:
    case, result, _ = run_case("ramp_metering")
    assert case.tls_ids == ("meter",)
    changes = result["tls"]["meter"]
    # Ramp link 0 runs G 4 s, y 2 s, r 10 s; the main-road links stay G.
    assert all(state[1:] == "GG" for _, state in changes)
    ramp = [state[0] for _, state in changes]
    assert ramp[:6] == ["G", "y", "r", "G", "y", "r"]
    durations = {state[0]: round(t1 - t0, 1) for (t0, state), (t1, _) in pairwise(changes[1:])}
    assert durations == {"G": 4.0, "y": 2.0, "r": 10.0}
    stopped = [v for v in result["halted_at_red"].get("meter", []) if _flow_of(v, case) == "ramp"]
    assert len(stopped) >= 5
    assert set(result["halted"]) & {"m0", "m2"} == set()  # the main road flows


def test_priority_junction_minor_road_yields(run_case) -> None:
    case, result, trips = run_case("priority_junction")
    waits = {
        flow: max(float(t["waitingTime"]) for t in trips if _flow_of(t["id"], case) == flow)
        for flow in case.exits
    }
    assert waits["minor_left"] > 0 and waits["minor_right"] > 0, waits
    assert len({v for v in result["halted"].get("s_in", [])}) >= 3


def test_trucks_are_inserted_and_arrive(run_case) -> None:
    case, _, trips = run_case("trucks")
    trucks = [trip for trip in trips if trip["vType"] == "truck"]
    assert {_flow_of(trip["id"], case) for trip in trucks} == {"main_truck", "ramp_truck"}
    for origin in ("m0", "ramp"):  # about a quarter trucks on the main road and on the ramp
        theirs = [trip for trip in trips if _edge_of_lane(trip["departLane"]) == origin]
        share = sum(trip["vType"] == "truck" for trip in theirs) / len(theirs)
        assert 0.2 <= share <= 0.3, (origin, share)
