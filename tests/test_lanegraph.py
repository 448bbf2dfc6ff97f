"""Tests of the lane graph (lines, feeds, merges, lane-change targets) on the shipped networks, and
of ``conflict_pairs``' LEADER against SUMO's own ``vehicle.getLeader`` in real simulations."""

from __future__ import annotations

import itertools
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sumo_pcbf.pairs import LaneTable, conflict_pairs
from sumo_pcbf.sumo.lanegraph import _chains, _topological, build_lane_table, describe
from sumo_pcbf.sumo.networks import SHIPPED, find_netconvert, shipped_networks_dir


def _net(name: str) -> Path:
    return shipped_networks_dir() / f"{name}.net.xml"


@pytest.fixture(scope="module")
def onramp() -> LaneTable:
    return build_lane_table(_net("onramp_2lane"))


@pytest.fixture(scope="module")
def zipper() -> LaneTable:
    return build_lane_table(str(_net("merge_1lane")))  # a str works as well as a Path


def _line_of(table: LaneTable, lane_id: str) -> int:
    index = table.lane_index(lane_id)
    assert index >= 0, f"{lane_id} missing from the table"
    return int(table.line[index])


def _s0(table: LaneTable, lane_id: str) -> float:
    return float(table.s0[table.lane_index(lane_id)])


def _assert_chained(table: LaneTable, lane_ids: list[str]) -> None:
    """The lanes form one line, in this order, each starting where the previous one ends."""
    line = _line_of(table, lane_ids[0])
    assert table.lanes_of_line(line) == lane_ids
    assert _s0(table, lane_ids[0]) == 0.0
    for prev, nxt in itertools.pairwise(lane_ids):
        prev_index = table.lane_index(prev)
        assert _s0(table, nxt) == pytest.approx(table.s0[prev_index] + table.length[prev_index], abs=1e-9)
    last = table.lane_index(lane_ids[-1])
    assert table.line_length[line] == pytest.approx(table.s0[last] + table.length[last], abs=1e-9)


@pytest.mark.parametrize("name", list(SHIPPED))
def test_shipped_networks_build_with_every_lane(name: str) -> None:
    sumolib = pytest.importorskip("sumolib")
    net = sumolib.net.readNet(str(_net(name)), withInternal=True)
    table = build_lane_table(_net(name))
    expected = {lane.getID() for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()}
    assert set(table.lane_ids) == expected
    assert any(lane_id.startswith(":") for lane_id in table.lane_ids)  # internal lanes included
    assert np.all(table.s0 + table.length <= table.line_length[table.line] + 1e-9)
    text = describe(table)
    assert text.count("\n") + 1 >= table.n_lines and "line 0" in text


def test_onramp_main_lanes_chain_through_both_junctions(onramp: LaneTable) -> None:
    _assert_chained(onramp, ["main_in_0", ":merge_point_1_0", "merge_1", ":merge_end_0_0", "main_out_0"])
    _assert_chained(onramp, ["main_in_1", ":merge_point_1_1", "merge_2", ":merge_end_0_1", "main_out_1"])
    assert _s0(onramp, ":merge_point_1_0") == pytest.approx(798.28)
    assert _s0(onramp, "main_out_0") == pytest.approx(1054.0)


def test_onramp_ramp_continues_into_the_acceleration_lane(onramp: LaneTable) -> None:
    _assert_chained(onramp, ["ramp_0", ":merge_point_0_0", "merge_0"])
    assert onramp.n_lines == 3
    assert onramp.feeds.shape == (0, 3) and onramp.merges.shape == (0, 2)  # no lines join: no merge


def test_onramp_acceleration_lane_must_be_left_to_its_left(onramp: LaneTable) -> None:
    assert onramp.change_target[onramp.lane_index("merge_0")] == onramp.lane_index("merge_1")
    must_leave = [onramp.lane_ids[k] for k in np.flatnonzero(onramp.change_target >= 0)]
    assert must_leave == ["merge_0"]  # main_out lanes end too, but their edge ends with them


def test_zipper_lines_merge_into_the_merged_line(zipper: LaneTable) -> None:
    _assert_chained(zipper, ["main_in_0", ":merge_point_1_0"])
    _assert_chained(zipper, ["ramp_0", ":merge_point_0_0"])
    _assert_chained(zipper, ["merge_0", ":merge_end_0_0", "main_out_0"])
    main, ramp, merged = (_line_of(zipper, lane) for lane in ("main_in_0", "ramp_0", "merge_0"))
    assert zipper.merges.tolist() == [sorted([main, ramp])]
    feeds = {(int(u), int(d)): offset for u, d, offset in zipper.feeds}
    assert set(feeds) == {(main, merged), (ramp, merged)}
    for up in (main, ramp):
        assert feeds[up, merged] == zipper.line_length[up]  # s_up = s_down + length of the up line
    assert (zipper.change_target == -1).all()
    assert zipper.length[zipper.lane_index(":merge_point_0_0")] == pytest.approx(15.36)


def test_same_point_has_the_same_s_across_a_feed(zipper: LaneTable) -> None:
    """The end of each feeding line and the start of the merged line are one physical point."""
    sumolib = pytest.importorskip("sumolib")
    net = sumolib.net.readNet(str(_net("merge_1lane")), withInternal=True)
    start_xy = net.getLane("merge_0").getShape()[0]
    for up, down, offset in zipper.feeds:
        last_lane = zipper.lanes_of_line(int(up))[-1]
        end_xy = net.getLane(last_lane).getShape()[-1]
        assert math.dist(end_xy, start_xy) < 0.05
        s_up_at_end = zipper.s0[zipper.lane_index(last_lane)] + zipper.length[zipper.lane_index(last_lane)]
        s_down_at_start = zipper.s0[zipper.lane_index(zipper.lanes_of_line(int(down))[0])]
        assert s_up_at_end == pytest.approx(s_down_at_start + offset, abs=1e-9)


def test_leader_is_found_through_the_zipper_junction(zipper: LaneTable) -> None:
    """A car 5 m before the end of main_in and one 10 m into merge_0: 5 + 15.36 + 10 m apart."""
    lane = zipper.index_of(["main_in_0", "merge_0"])
    length_main_in = zipper.length[lane[0]]
    pairs = conflict_pairs(zipper, lane, [length_main_in - 5.0, 10.0])
    leader_gap = pairs.gap_m[(pairs.ego == 0) & (pairs.kind == 0)]
    assert leader_gap == pytest.approx([5.0 + 15.36 + 10.0])


_RING_NODES = """<nodes>
    <node id="a" x="0" y="0" type="priority"/>
    <node id="b" x="200" y="0" type="priority"/>
    <node id="c" x="200" y="200" type="priority"/>
    <node id="d" x="0" y="200" type="priority"/>
    <node id="r" x="-200" y="-100" type="dead_end"/>
    <node id="x" x="400" y="-100" type="dead_end"/>
</nodes>
"""
_RING_EDGES = """<edges>
    <edge id="ab" from="a" to="b" numLanes="1" speed="13.9"/>
    <edge id="bc" from="b" to="c" numLanes="1" speed="13.9"/>
    <edge id="cd" from="c" to="d" numLanes="1" speed="13.9"/>
    <edge id="da" from="d" to="a" numLanes="1" speed="13.9"/>
    <edge id="ra" from="r" to="a" numLanes="1" speed="13.9"/>
    <edge id="bx" from="b" to="x" numLanes="1" speed="13.9"/>
</edges>
"""


def test_ring_with_an_on_ramp_and_an_exit(tmp_path: Path) -> None:
    """A ring (a-b-c-d) joined by ramp r->a at a and left by b->x at b: a merge and a diverge."""
    try:
        netconvert = find_netconvert()
    except RuntimeError:
        pytest.skip("netconvert missing")
    (tmp_path / "ring.nod.xml").write_text(_RING_NODES, encoding="utf-8")
    (tmp_path / "ring.edg.xml").write_text(_RING_EDGES, encoding="utf-8")
    subprocess.run(
        [netconvert, "-n", "ring.nod.xml", "-e", "ring.edg.xml", "--no-turnarounds", "-o", "ring.net.xml"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
        timeout=60,
    )
    table = build_lane_table(tmp_path / "ring.net.xml")
    ramp, joined, exit_, ring = (_line_of(table, lane) for lane in ("ra_0", "ab_0", "bx_0", "bc_0"))
    assert _line_of(table, "da_0") == ring and len({ramp, joined, exit_, ring}) == 4
    assert table.merges.tolist() == [sorted([ramp, ring])]  # the ramp and the ring join into ab
    feeds = {(int(u), int(d)) for u, d, _ in table.feeds}
    assert feeds == {(ramp, joined), (ring, joined), (joined, exit_), (joined, ring)}
    # At the diverge the leader search stops; the first car behind it still has its follower.
    lane = table.index_of(["ab_0", "bx_0"])
    pairs = conflict_pairs(table, lane, [table.length[lane[0]] - 5.0, 3.0])
    assert [(int(e), int(o), int(k)) for e, o, k in zip(pairs.ego, pairs.other, pairs.kind, strict=True)] == [
        (1, 0, 1)
    ]


def test_chains_cut_a_ring_deterministically() -> None:
    successors = {"a": ["b"], "b": ["c"], "c": ["a"]}

    def continues(lane_id: str) -> bool:
        return True  # every lane of a ring has exactly one predecessor with one successor

    assert _chains(sorted(successors), successors, continues) == [["a", "b", "c"]]


def test_topological_order_puts_upstream_first() -> None:
    assert _topological({"z": set(), "m": {"z"}, "a": {"m", "z"}}) == ["z", "m", "a"]
    assert _topological({"x": {"y"}, "y": {"x"}}) == ["x", "y"]  # a cycle of lines: by id


# --- Against SUMO -----------------------------------------------------------------------------
_ROUTES = """<routes>
    <vType id="car" vClass="passenger"/>
    <route id="main" edges="main_in merge main_out"/>
    <route id="ramp" edges="ramp merge main_out"/>
    <flow id="main" type="car" route="main" begin="0" end="60" vehsPerHour="1200"
          departLane="best" departSpeed="max"/>
    <flow id="ramp" type="car" route="ramp" begin="0" end="60" vehsPerHour="400"
          departLane="best" departSpeed="max"/>
</routes>
"""

# Runs in its own process (libsumo allows one simulation per process). argv: net, routes, steps.
_LEADER_CHECK = """
import json, sys
import libsumo
import numpy as np
from sumo_pcbf.pairs import PairKind, conflict_pairs
from sumo_pcbf.sumo.lanegraph import build_lane_table

net, routes, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
SAMPLE_EVERY = 5  # steps
HORIZON_M = 100.0  # front-to-front [m]
table = build_lane_table(net)
merge_partners = {(int(a), int(b)) for a, b in table.merges} | {(int(b), int(a)) for a, b in table.merges}
libsumo.start(["sumo", "-n", net, "-r", routes, "--step-length", "0.1", "--seed", "1",
               "--collision.action", "warn", "--collision.check-junctions",
               "--collision.mingap-factor", "0", "--no-step-log", "--no-warnings"])
V = libsumo.vehicle
out = dict(cases=0, agree=0, zipper_foe=0, other=0, unknown_lanes=0, max_gap_err_m=0.0,
           max_s_err_m=0.0)
previous = {}
for step in range(steps):
    libsumo.simulationStep()
    ids = V.getIDList()
    lane = table.index_of([V.getLaneID(v) for v in ids])
    pos = np.array([V.getLanePosition(v) for v in ids])
    out["unknown_lanes"] += int(np.sum(lane < 0))
    line = table.line[lane]
    s = table.s0[lane] + pos
    for k, v in enumerate(ids):  # s runs on continuously along a line: s_new - s_old = v * dt
        if v in previous and previous[v][0] == line[k]:
            out["max_s_err_m"] = max(out["max_s_err_m"], abs(s[k] - previous[v][1] - 0.1 * V.getSpeed(v)))
        previous[v] = (line[k], s[k])
    if step % SAMPLE_EVERY:
        continue
    pairs = conflict_pairs(table, lane, pos, horizon_m=HORIZON_M)
    leader = {int(e): (ids[o], g) for e, o, kd, g in zip(pairs.ego, pairs.other, pairs.kind, pairs.gap_m)
              if kd == PairKind.LEADER}
    for k, v in enumerate(ids):
        found = V.getLeader(v, HORIZON_M)
        sumo = None
        if found is not None and found[0]:
            # getLeader's gap is bumper to bumper minus the follower's minGap; ours is front to front.
            front_gap = found[1] + V.getMinGap(v) + V.getLength(found[0])
            if front_gap <= HORIZON_M:
                sumo = (found[0], front_gap)
        ours = leader.get(k)
        out["cases"] += 1
        if (sumo is None and ours is None) or (sumo and ours and sumo[0] == ours[0]):
            out["agree"] += 1
            if sumo:
                out["max_gap_err_m"] = max(out["max_gap_err_m"], abs(sumo[1] - ours[1]))
        elif sumo and (int(line[k]), int(line[ids.index(sumo[0])])) in merge_partners:
            out["zipper_foe"] += 1  # SUMO names the car converging on the other approach
        else:
            out["other"] += 1
libsumo.close()
print(json.dumps(out))
"""


@pytest.mark.sumo
@pytest.mark.parametrize("name", list(SHIPPED))
def test_leader_agrees_with_sumo_get_leader(name: str, tmp_path: Path) -> None:
    pytest.importorskip("libsumo")
    routes = tmp_path / "flows.rou.xml"
    routes.write_text(_ROUTES, encoding="utf-8")
    script = tmp_path / "leader_check.py"
    script.write_text(_LEADER_CHECK, encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(path for path in sys.path if path)}
    completed = subprocess.run(
        [sys.executable, str(script), str(_net(name)), str(routes), "900"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
        env=env,
        cwd=Path.cwd(),
    )
    assert completed.returncode == 0, completed.stderr
    result = json.loads(completed.stdout.strip().splitlines()[-1])
    assert result["cases"] >= 1000
    assert result["unknown_lanes"] == 0  # every lane a car stands on, internal ones included
    assert result["max_s_err_m"] < 1e-6  # internal-lane positions continue the line coordinate
    assert result["agree"] >= 0.95 * result["cases"]
    # What disagrees is SUMO's zipper logic (a foe on the other approach as leader), not an error.
    assert result["other"] <= 0.005 * result["cases"]
    # Gaps agree to mm: the ramp's internal lane is 15.363 m long by its shape, 15.36 m in the file.
    assert result["max_gap_err_m"] < 0.01
    if name == "onramp_2lane":
        assert result["agree"] == result["cases"]
