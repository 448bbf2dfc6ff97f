"""The pure stages of a co-simulation step (:mod:`sumo_pcbf.cosim`) and the road rules of a network
(:class:`sumo_pcbf.sumo.roadrules.RoadRules`), without running SUMO.

The pair stages get hand-built :class:`~sumo_pcbf.pairs.ConflictPairs` and minimal stand-ins for the
snapshot (``centre``, ``heading``, ``width``, ``velocity``, ``front``, ``controlled``, ``ids``) and the
route view (``asked_leader``, ``leader``, ``leader_gap``). The road rules are read with sumolib from
the networks of ``tests/netcases.py`` (built with netconvert).
"""

from __future__ import annotations

import itertools
import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_pcbf.audit import conflict_mask, pair_frame, pair_radius
from sumo_pcbf.cosim import (
    ROW_MARGIN_M,
    PcbfController,
    beside_too_close,
    braking_gap,
    courtesy_passed_on,
    landing_conflicts,
    pair_geometry,
    row_margin,
    with_near_leaders,
    with_route_leaders,
)
from sumo_pcbf.pairs import ConflictPairs, PairKind

LEADER, FOLLOWER, MERGE, LANE_CHANGE = (int(k) for k in PairKind)


def table(rows: list[tuple[int, int, int, float]]) -> ConflictPairs:
    rows = sorted(rows, key=lambda r: (r[0], r[2], r[1]))
    return ConflictPairs(
        ego=np.array([r[0] for r in rows], dtype=np.intp),
        other=np.array([r[1] for r in rows], dtype=np.intp),
        kind=np.array([r[2] for r in rows], dtype=np.int8),
        gap_m=np.array([r[3] for r in rows], dtype=float),
    )


def rows_of(pairs: ConflictPairs) -> list[tuple[int, int, int, float]]:
    return [
        (int(e), int(o), int(k), float(g))
        for e, o, k, g in zip(pairs.ego, pairs.other, pairs.kind, pairs.gap_m, strict=True)
    ]


def assert_ordered(pairs: ConflictPairs) -> None:
    keys = [(e, k, o) for e, o, k, _ in rows_of(pairs)]
    assert keys == sorted(keys), "pairs not ordered by (ego, kind, other)"
    assert len(set(keys)) == len(keys), "a pair listed twice"


def snapshot(fronts, controlled, angles_deg=None, lengths=None, speed=20.0) -> SimpleNamespace:
    front = np.array(fronts, dtype=float)
    n = front.shape[0]
    a = np.radians(np.zeros(n) if angles_deg is None else np.asarray(angles_deg, dtype=float))
    heading = np.stack([np.cos(a), np.sin(a)], axis=1)
    length = np.full(n, 5.0) if lengths is None else np.asarray(lengths, dtype=float)
    return SimpleNamespace(
        ids=[f"v{k}" for k in range(n)],
        front=front,
        heading=heading,
        centre=front - 0.5 * length[:, None] * heading,
        length=length,
        width=np.full(n, 1.8),
        velocity=speed * heading,
        controlled=np.asarray(controlled, dtype=bool),
    )


# --- with_route_leaders ----------------------------------------------------------------------------
def route(n: int, asked: dict[int, tuple[int, float]]) -> SimpleNamespace:
    """Route view: ``asked`` maps an ego to (its route leader or -1, gap)."""
    leader = np.full(n, -1, dtype=np.intp)
    gap = np.full(n, np.inf)
    asked_leader = np.zeros(n, dtype=bool)
    for k, (j, g) in asked.items():
        asked_leader[k] = True
        leader[k] = j
        if j >= 0:
            gap[k] = g
    return SimpleNamespace(asked_leader=asked_leader, leader=leader, leader_gap=gap)


def test_route_leader_replaces_the_tables_leader():
    """Ego 0 was asked and has route leader 5 (30 m): its table LEADER (1) goes, its FOLLOWER and
    MERGE pairs stay. Ego 1 was asked and has none: its LEADER goes. Ego 2 was not asked: kept."""
    pairs = table(
        [
            (0, 1, LEADER, 10.0),
            (0, 2, FOLLOWER, -5.0),
            (0, 3, MERGE, 4.0),
            (1, 4, LEADER, 8.0),
            (2, 0, LEADER, 5.0),
            (2, 5, LANE_CHANGE, 7.0),
        ]
    )
    out = with_route_leaders(pairs, route(6, {0: (5, 30.0), 1: (-1, 0.0)}))
    assert rows_of(out) == [
        (0, 5, LEADER, 30.0),
        (0, 2, FOLLOWER, -5.0),
        (0, 3, MERGE, 4.0),
        (2, 0, LEADER, 5.0),
        (2, 5, LANE_CHANGE, 7.0),
    ]


def test_route_leaders_nothing_asked_changes_nothing():
    pairs = table([(0, 1, LEADER, 10.0), (1, 0, FOLLOWER, -10.0)])
    assert rows_of(with_route_leaders(pairs, None)) == rows_of(pairs)
    assert rows_of(with_route_leaders(pairs, route(2, {}))) == rows_of(pairs)


def test_route_leader_of_an_ego_without_table_pairs():
    """Ego 3 had no pairs at all; its route leader 0 (12.5 m) is added in order."""
    pairs = table([(0, 1, LEADER, 10.0), (4, 3, FOLLOWER, -6.0)])
    out = with_route_leaders(pairs, route(5, {3: (0, 12.5)}))
    assert rows_of(out) == [(0, 1, LEADER, 10.0), (3, 0, LEADER, 12.5), (4, 3, FOLLOWER, -6.0)]


@st.composite
def route_cases(draw):
    n = draw(st.integers(1, 8))
    cells = list(itertools.product(range(n), range(n), range(4)))
    rows = draw(
        st.lists(
            st.tuples(st.sampled_from(cells), st.floats(-100, 100)),
            max_size=25,
            unique_by=lambda r: r[0],
        )
    )
    pairs = [(e, o, k, g) for (e, o, k), g in rows if e != o]
    asked = draw(
        st.dictionaries(
            st.integers(0, n - 1), st.tuples(st.integers(-1, n - 1), st.floats(0.0, 200.0)), max_size=n
        )
    )
    asked = {k: (j if j != k else -1, g) for k, (j, g) in asked.items()}
    return n, pairs, asked


@settings(max_examples=150, deadline=None)
@given(case=route_cases())
def test_route_leaders_property(case):
    """Against the docstring: drop the LEADER rows of asked egos, add each found route leader;
    the rest untouched; ordered by (ego, kind, other)."""
    n, rows, asked = case
    pairs = table(rows)
    view = route(n, asked)
    out = with_route_leaders(pairs, view)
    expected = [r for r in rows if not (r[2] == LEADER and r[0] in asked)]
    expected += [(k, j, LEADER, g) for k, (j, g) in asked.items() if j >= 0]
    assert_ordered(out)
    assert rows_of(out) == sorted(expected, key=lambda r: (r[0], r[2], r[1]))


# --- with_near_leaders -----------------------------------------------------------------------------
def near_scene():
    """Fronts (heading +x): 0 controlled at 0; 1 SUMO at 20 (the table's LEADER of 0); 2 SUMO, a
    14 m truck, at 40 (0.5 m to the left); 3 controlled at -15 (the table pairs it with 0 as MERGE);
    4 SUMO at 30 on a lane 3.6 m to the right that overlaps ego 0's lane further on (the caller
    passes the pair (0, 4) for that reason)."""
    snap = snapshot(
        [(0.0, 0.0), (20.0, 0.0), (40.0, 0.5), (-15.0, 0.0), (30.0, -3.6)],
        [True, False, False, True, False],
        lengths=[5.0, 5.0, 14.0, 5.0, 5.0],
    )
    pairs = table([(0, 1, LEADER, 20.0), (0, 3, FOLLOWER, -15.0), (3, 0, MERGE, 15.0)])
    i = np.array([0, 0, 0, 1, 0, 1, 2], dtype=np.intp)
    j = np.array([1, 2, 3, 2, 4, 3, 3], dtype=np.intp)
    return snap, pairs, i, j


def test_near_leaders_added_for_controlled_egos_only():
    """Ego 0 gains 2 (40 m, front to front: the truck's length does not enter) and 4 (30 m); ego 3
    gains 1 (35 m), 2 (55 m) and 0 (15 m) as LEADER beside its MERGE pair with 0 (only a LEADER
    pair makes a near leader redundant: a MERGE pair's row is off in a yield zone); the pair of 0
    with 1 is a LEADER already; SUMO-driven vehicles get no pairs; nobody gets a leader behind it."""
    snap, pairs, i, j = near_scene()
    out = with_near_leaders(pairs, snap, i, j)
    assert_ordered(out)
    expected = [
        (0, 1, LEADER, 20.0),
        (0, 2, LEADER, 40.0),
        (0, 4, LEADER, 30.0),
        (0, 3, FOLLOWER, -15.0),
        (3, 0, LEADER, 15.0),
        (3, 1, LEADER, 35.0),
        (3, 2, LEADER, 55.0),
        (3, 0, MERGE, 15.0),
    ]
    got = rows_of(out)
    assert [r[:3] for r in got] == [r[:3] for r in expected]
    assert [r[3] for r in got] == pytest.approx([r[3] for r in expected], abs=1e-9)


def test_near_leaders_gap_along_the_egos_heading():
    """Ego heading 30 degrees; the other 10 m straight ahead in x: gap = 10 cos 30 = 8.66 m."""
    snap = snapshot([(0.0, 0.0), (10.0, 0.0)], [True, False], angles_deg=[30.0, 30.0])
    out = with_near_leaders(table([]), snap, np.array([0]), np.array([1]))
    assert rows_of(out)[0][:3] == (0, 1, LEADER)
    assert rows_of(out)[0][3] == pytest.approx(10.0 * math.cos(math.radians(30.0)), abs=1e-12)


def test_near_leaders_nothing_new():
    """No candidates; a vehicle exactly beside (along = 0, not ahead); every candidate already known:
    the pairs come back unchanged."""
    pairs = table([(0, 1, LEADER, 12.0), (1, 0, FOLLOWER, -12.0)])
    snap = snapshot([(0.0, 0.0), (12.0, 0.0)], [True, True])
    empty = np.zeros(0, np.intp)
    assert rows_of(with_near_leaders(pairs, snap, empty, empty)) == rows_of(pairs)
    assert rows_of(with_near_leaders(pairs, snap, np.array([0]), np.array([1]))) == rows_of(pairs)
    beside = snapshot([(0.0, 0.0), (0.0, 2.0)], [True, True])
    assert rows_of(with_near_leaders(table([]), beside, np.array([0]), np.array([1]))) == []


@st.composite
def near_cases(draw):
    n = draw(st.integers(2, 9))
    x = draw(st.lists(st.integers(-40, 40).map(lambda k: 0.5 * k), min_size=n, max_size=n))
    controlled = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    all_pairs = list(itertools.combinations(range(n), 2))
    cand = draw(st.lists(st.sampled_from(all_pairs), unique=True, max_size=len(all_pairs)))
    ordered = [(a, b) for a in range(n) for b in range(n) if a != b]
    rows = draw(
        st.lists(
            st.tuples(st.sampled_from(ordered), st.sampled_from([LEADER, FOLLOWER, MERGE, LANE_CHANGE])),
            unique_by=lambda r: (r[0], r[1]),
            max_size=12,
        )
    )
    return x, controlled, cand, [(e, o, k, float(10 * e + o)) for (e, o), k in rows]


@settings(max_examples=150, deadline=None)
@given(case=near_cases())
def test_near_leaders_property(case):
    """One lane (every candidate pair shares the path): each candidate pair in either order whose
    ego is controlled, whose other is ahead (front to front along the ego's heading > 0) and which is
    no LEADER of that ego yet is added as LEADER with that gap; all else is kept."""
    x, controlled, cand, rows = case
    snap = snapshot([(v, 0.0) for v in x], controlled)
    i = np.array([a for a, _ in cand], dtype=np.intp)
    j = np.array([b for _, b in cand], dtype=np.intp)
    out = with_near_leaders(table(rows), snap, i, j)
    known = {(e, o) for e, o, kind, _ in rows if kind == LEADER}
    expected = list(rows)
    for a, b in cand:
        for e, o in ((a, b), (b, a)):
            if controlled[e] and x[o] - x[e] > 0 and (e, o) not in known:
                expected.append((e, o, LEADER, x[o] - x[e]))
    assert_ordered(out)
    assert rows_of(out) == sorted(expected, key=lambda r: (r[0], r[2], r[1]))


# --- pair_geometry ---------------------------------------------------------------------------------
def test_pair_geometry_projected_named():
    """Ego at the origin heading 30 degrees, neighbour at (10, 0): projected onto the ego's heading
    line at the longitudinal distance 10 cos 30 = 8.66 m, i.e. at (7.5, 4.33); r for two 5 m cars
    is R_safe; h = 75 - 49 for R_safe 7 m. Unprojected: distance 10, h = 51."""
    a = math.radians(30.0)
    centre = np.array([[0.0, 0.0], [10.0, 0.0]])
    heading = np.array([[math.cos(a), math.sin(a)], [1.0, 0.0]])
    length = np.array([5.0, 5.0])
    ego, other = np.array([0, 0]), np.array([1, 1])
    g = pair_geometry(centre, heading, length, 7.0, ego, other, np.array([True, False]))
    assert g.x_j[0] == pytest.approx([7.5, 5.0 * math.sqrt(3.0) / 2.0], abs=1e-12)
    assert g.x_j[1] == pytest.approx([10.0, 0.0])
    assert g.distance == pytest.approx([10.0 * math.cos(a), 10.0], abs=1e-12)
    assert g.r == pytest.approx([7.0, 7.0])
    assert g.h == pytest.approx([75.0 - 49.0, 100.0 - 49.0], abs=1e-9)
    assert centre[1].tolist() == [10.0, 0.0]  # the snapshot's centres are not moved


@settings(max_examples=150, deadline=None)
@given(
    data=st.lists(
        st.tuples(
            st.floats(-100, 100),
            st.floats(-100, 100),
            st.floats(-180, 180),
            st.sampled_from([4.0, 5.0, 7.5, 14.0]),
        ),
        min_size=2,
        max_size=8,
    ),
    pick=st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7), st.booleans()), min_size=1, max_size=12),
    r_safe=st.floats(2.0, 15.0),
)
def test_pair_geometry_property(data, pick, r_safe):
    arr = np.array(data, dtype=float)
    n = arr.shape[0]
    centre = arr[:, :2].copy()
    a = np.radians(arr[:, 2])
    heading = np.stack([np.cos(a), np.sin(a)], axis=1)
    length = arr[:, 3]
    ego = np.array([p[0] % n for p in pick], dtype=np.intp)
    other = np.array([p[1] % n for p in pick], dtype=np.intp)
    projected = np.array([p[2] for p in pick], dtype=bool)
    before = centre.copy()
    g = pair_geometry(centre, heading, length, r_safe, ego, other, projected)
    assert np.array_equal(centre, before)
    for p in range(ego.size):
        e = heading[ego[p]]
        dx = centre[other[p]] - centre[ego[p]]
        assert g.x_i[p] == pytest.approx(centre[ego[p]])
        if projected[p]:
            rel = g.x_j[p] - g.x_i[p]
            assert abs(e[0] * rel[1] - e[1] * rel[0]) < 1e-9  # on the ego's heading line
            assert float(rel @ e) == pytest.approx(float(dx @ e), abs=1e-9)  # at the longitudinal distance
            assert g.distance[p] == pytest.approx(abs(float(dx @ e)), abs=1e-9)
        else:
            assert g.x_j[p] == pytest.approx(centre[other[p]])
            assert g.distance[p] == pytest.approx(math.hypot(*dx), abs=1e-9)
        r = r_safe + max(0.0, 0.5 * (length[ego[p]] + length[other[p]]) - 5.0)
        assert g.r[p] == pytest.approx(r)
        assert g.r[p] == pytest.approx(float(pair_radius(r_safe, length[ego[p]], length[other[p]])))
        assert g.h[p] == pytest.approx(g.distance[p] ** 2 - r * r, abs=1e-7)


# --- row_margin ------------------------------------------------------------------------------------
def test_row_margin():
    """|a_min| dt^2 under Euler (4.5 * 0.01 = 4.5 cm), half under ballistic; at least 1 mm; the sign
    of a_min does not matter."""
    assert row_margin(-4.5, 0.1, False) == pytest.approx(0.045)
    assert row_margin(-4.5, 0.1, True) == pytest.approx(0.0225)
    assert row_margin(4.5, 0.1, False) == pytest.approx(0.045)
    assert row_margin(-9.0, 0.5, False) == pytest.approx(2.25)
    assert row_margin(-0.05, 0.1, False) == pytest.approx(1e-3)  # 5e-4 < 1 mm
    assert row_margin(-0.15, 0.1, True) == pytest.approx(1e-3)  # 7.5e-4 < 1 mm
    assert row_margin(0.0, 0.1, False) == ROW_MARGIN_M == pytest.approx(1e-3)


# --- RoadRules.from_net ----------------------------------------------------------------------------
# --- braking_gap ---------------------------------------------------------------------------------
def test_braking_gap_values():
    """The I-24 case a shorter time gap rear-ended: 33.6 m/s behind a leader at 17.1 m/s braking at
    4.5 m/s^2 needs 92.9 m more than the leader to stop, more than 1.2 s x 33.6 m/s (40 m)."""
    assert braking_gap(33.6, 17.1, 4.5, 4.5) == pytest.approx((33.6**2 - 17.1**2) / 9.0)
    assert braking_gap(33.6, 17.1, 4.5, 4.5) > 1.2 * 33.6
    assert braking_gap(20.0, 20.0, 4.5, 4.5) == 0.0  # same speed, same braking: nothing on top
    assert braking_gap(10.0, 30.0, 4.5, 4.5) == 0.0  # never negative
    assert braking_gap(20.0, 20.0, 3.0, 4.5) == pytest.approx(400 / 6 - 400 / 9)  # a truck behind a car
    assert braking_gap(np.array([0.0, 10.0]), 0.0, 5.0, 1.0).tolist() == [0.0, 10.0]


# --- courtesy_passed_on ---------------------------------------------------------------------------
def test_courtesy_passes_to_the_followers_follower():
    """Merger 0 (a 15 m truck) on a lane it must leave; 1 is the target lane's follower, 18.8 m behind
    front to front (courtesy), and 2 follows 1 by 22 m: 2 lets the truck in too, 40.8 m behind it.
    3 follows 1 on another feeding line but is SUMO-driven: it is not asked."""
    pairs = table(
        [
            (0, 1, LANE_CHANGE, -18.8),
            (1, 2, FOLLOWER, -22.0),
            (1, 3, FOLLOWER, -30.0),
            (2, 1, LEADER, 22.0),
        ]
    )
    courtesy = np.array([k == 0 for k in range(pairs.ego.size)])
    length = np.array([15.0, 5.0, 5.0, 5.0])
    controlled = np.array([True, True, True, False])
    back, merger, gap = courtesy_passed_on(pairs, courtesy, controlled, length, 7.5)
    assert back.tolist() == [2] and merger.tolist() == [0] and gap.tolist() == pytest.approx([40.8])


def test_courtesy_is_not_passed_on_where_it_cannot_help():
    """No courtesy pair, a follower without followers, and a follower's follower already within r
    of the merger's centre: nothing is passed on."""
    length = np.array([15.0, 5.0, 5.0])
    controlled = np.ones(3, dtype=bool)
    pairs = table([(0, 1, LANE_CHANGE, -2.0), (1, 2, FOLLOWER, -6.0)])
    none = np.zeros(pairs.ego.size, dtype=bool)
    assert courtesy_passed_on(pairs, none, controlled, length, 7.5)[0].size == 0
    # centre gap of 2 to 0: 8 - (15 - 5) / 2 = 3 m < r = 12.5 m
    courtesy = pairs.kind == LANE_CHANGE
    assert courtesy_passed_on(pairs, courtesy, controlled, length, 7.5)[0].size == 0
    lonely = table([(0, 1, LANE_CHANGE, -18.0)])
    assert courtesy_passed_on(lonely, lonely.kind == LANE_CHANGE, controlled, length, 7.5)[0].size == 0


# --- landing_conflicts ----------------------------------------------------------------------------
def _landing(truck_angle_deg: float, car_lane: int = 1):
    """A 15 m truck on lane 0 (y = 0), its front at x = 10 and heading turned by ``truck_angle_deg``
    (still coming off a curve: at -12 degrees its rear swings 3.1 m towards lane 1), and a car
    changing from lane 2 to ``car_lane`` with its front at x = 13; lanes 3.2 m apart."""
    a = math.radians(truck_angle_deg)
    heading = np.array([[math.cos(a), math.sin(a)], [1.0, 0.0]])
    front = np.array([[10.0, 0.0], [13.0, 6.4]])
    length = np.array([15.0, 5.0])
    width = np.array([2.55, 1.8])
    centre = front - 0.5 * length[:, None] * heading
    landed = centre.copy()
    landed[1] = [13.0 - 2.5, 3.2 * car_lane]
    pending = np.array([False, True])
    i, j = np.array([0]), np.array([1])
    return landing_conflicts(
        pending, i, j, np.array([False]), centre, landed, heading, width, length, 7.5
    )  # fmt: skip


def test_landing_beside_a_truck_still_angled_off_a_curve_is_refused():
    assert _landing(-12.0).tolist() == [False, True]
    assert _landing(-12.0, car_lane=2).tolist() == [False, False]  # staying a lane away is fine


def test_landing_beside_a_straight_truck_is_allowed():
    """Bodies 3.2 m apart across the lane are not in conflict by the audit's measure."""
    assert _landing(0.0).tolist() == [False, False]


def test_landing_does_not_block_a_pair_already_unsafe():
    """The truck angled into lane 2, the car beside it already in conflict: the change that moves
    the car away does not make the pair unsafe, so it is not refused for it."""
    a = math.radians(-12.0)
    heading = np.array([[math.cos(a), math.sin(a)], [1.0, 0.0]])
    front = np.array([[10.0, 4.0], [13.0, 6.4]])
    length, width = np.array([15.0, 5.0]), np.array([2.55, 1.8])
    centre = front - 0.5 * length[:, None] * heading
    landed = centre.copy()
    landed[1] = [10.5, 3.2]
    out = landing_conflicts(
        np.array([False, True]), np.array([0]), np.array([1]), np.array([True]), centre, landed, heading,
        width, length, 7.5,
    )  # fmt: skip
    assert out.tolist() == [False, False]


@pytest.fixture(scope="module")
def nets(tmp_path_factory: pytest.TempPathFactory):
    """Lane tables of three netcases and two variants with an edge upstream of the junction:
    ``ramp_metering_pre`` (a 400 m edge before the main road's 498 m edge) and ``priority_far``
    (a 400 m edge before the minor road's 293 m edge)."""
    pytest.importorskip("sumolib")
    netcases = pytest.importorskip("netcases")
    from sumo_pcbf.sumo.lanegraph import build_lane_table
    from sumo_pcbf.sumo.networks import find_netconvert

    try:
        find_netconvert()
    except Exception as exc:  # pragma: no cover - depends on the installation
        pytest.skip(f"netconvert not found: {exc}")
    root = tmp_path_factory.mktemp("stages_nets")
    cases = {}
    for name in ("ramp_metering", "priority_junction", "two_merges"):
        cases[name] = netcases.build_case(name, root / name).net_file
    plan = netcases._ramp_metering()
    plan.name = "ramp_metering_pre"
    plan.node("pre_start", -400.0, 0.0)
    plan.edge("pre", "pre_start", "start", 2, netcases.MOTORWAY_MPS)
    plan.straight("pre", "m0", 2)
    cases[plan.name] = netcases._build(plan, root / plan.name).net_file
    plan = netcases._priority_junction()
    plan.name = "priority_far"
    plan.node("far", 400.0, -700.0)
    plan.edge("s_far", "far", "south", 1, netcases.URBAN_MPS, priority=1)
    plan.connect("s_far", "s_in", 0, 0)
    cases[plan.name] = netcases._build(plan, root / plan.name).net_file
    return {name: (net, build_lane_table(net)) for name, net in cases.items()}


def rules_of(nets, name: str, horizon_m: float = 200.0):
    from sumo_pcbf.sumo.roadrules import RoadRules

    net, lanes = nets[name]
    return RoadRules.from_net(net, lanes, horizon_m), lanes


def lanes_where(mask, lanes) -> set[str]:
    return {lanes.lane_ids[k] for k in np.flatnonzero(mask)}


def test_ramp_metering_signal_and_approaches(nets):
    """The signal ``meter``: its approach lanes are the lanes ending at it (main road m0, ramp); the
    ramp's link is link 0 from ramp_0 to m1_0 through an internal lane of the junction; the main
    road's links 1 and 2 go from m0_0, m0_1 to m1_1, m1_2. A signal makes no yield zone."""
    rules, lanes = rules_of(nets, "ramp_metering")
    lane = lanes.lane_index
    assert rules.tls_ids == ("meter",)
    assert lanes_where(rules.approach, lanes) == {"m0_0", "m0_1", "ramp_0"}
    assert lanes_where(rules.has_tls_lane, lanes) == {"m0_0", "m0_1", "ramp_0"}
    assert not rules.yield_zone.any()
    links = {
        (lanes.lane_ids[f], lanes.lane_ids[t], int(k), int(s))
        for f, t, k, s in zip(rules.tls_from, rules.tls_to, rules.tls_link, rules.tls_index, strict=True)
    }
    assert links == {("ramp_0", "m1_0", 0, 0), ("m0_0", "m1_1", 1, 0), ("m0_1", "m1_2", 2, 0)}
    ramp = int(np.flatnonzero(rules.tls_from == lane("ramp_0"))[0])
    assert lanes.lane_ids[rules.tls_via[ramp]].startswith(":merge_")


def test_approach_reaches_upstream_only_within_the_horizon(nets):
    """The edge ``pre`` ends where m0 (498 m) starts: its end is 498 m before the signal, so it
    approaches the signal with a 600 m horizon, not with 200 m or 400 m; downstream lanes never."""
    for horizon, with_pre in ((200.0, False), (400.0, False), (600.0, True)):
        rules, lanes = rules_of(nets, "ramp_metering_pre", horizon)
        approach = lanes_where(rules.approach, lanes)
        assert {"m0_0", "m0_1", "ramp_0"} <= approach
        assert ({"pre_0", "pre_1"} <= approach) == with_pre, (horizon, approach)
        assert not approach & {"m1_0", "m1_1", "m1_2", "m2_0", "m2_1"}


def test_priority_junction_yield_zone_on_every_approach(nets):
    """Minor links (``m``) at the priority T junction: every approach (the minor s_in and the major
    w_in, e_in) and the junction's internal lanes are a yield zone; the exits are not; no signal."""
    rules, lanes = rules_of(nets, "priority_junction")
    zone = lanes_where(rules.yield_zone, lanes)
    assert {"s_in_0", "w_in_0", "e_in_0"} <= zone
    internal = {lane for lane in lanes.lane_ids if lane.startswith(":junction_")}
    assert internal and internal <= zone
    assert not zone & {"e_out_0", "w_out_0"}
    assert rules.tls_ids == () and rules.tls_from.size == 0
    assert not rules.approach.any()


def test_yield_zone_reaches_upstream_only_within_the_horizon(nets):
    """s_far ends 293 m before the junction (s_in is 292.8 m long): in the yield zone with a 300 m
    horizon, not with 100 m or 250 m."""
    for horizon, with_far in ((100.0, False), (250.0, False), (300.0, True)):
        rules, lanes = rules_of(nets, "priority_far", horizon)
        zone = lanes_where(rules.yield_zone, lanes)
        assert {"s_in_0", "w_in_0", "e_in_0"} <= zone
        assert ("s_far_0" in zone) == with_far, (horizon, zone)
        assert not zone & {"e_out_0", "w_out_0"}


def test_two_merges_has_no_yield_zone_and_no_signal(nets):
    """A zipper node and an acceleration lane: no yield links (Z and M), no signal."""
    rules, _ = rules_of(nets, "two_merges")
    assert not rules.yield_zone.any()
    assert not rules.approach.any()
    assert rules.tls_ids == () and rules.tls_from.size == 0


def test_lane_keys_and_neighbours(nets):
    """lane_key = edge << 8 | lane: two lanes of one edge differ only in the low byte (the lane
    index), lanes of different edges in the high bits; left/right are the lanes of the same edge
    one index up/down (-1 at the edge's border)."""
    rules, lanes = rules_of(nets, "two_merges")
    lane = lanes.lane_index
    edges: dict[str, list[int]] = {}
    for k, lane_id in enumerate(lanes.lane_ids):
        edge, _, index = lane_id.rpartition("_")
        assert rules.lane_key[k] >= 0
        assert int(rules.lane_key[k]) & 0xFF == int(index)
        edges.setdefault(edge, []).append(k)
    high = {edge: {int(rules.lane_key[k]) >> 8 for k in ks} for edge, ks in edges.items()}
    assert all(len(h) == 1 for h in high.values())  # one edge, one high part
    assert len({next(iter(h)) for h in high.values()}) == len(high)  # different edges, different
    m2 = [lane(f"m2_{k}") for k in range(3)]
    assert [int(rules.left[k]) for k in m2] == [m2[1], m2[2], -1]
    assert [int(rules.right[k]) for k in m2] == [-1, m2[0], m2[1]]
    assert int(rules.left[lane("r1_0")]) == -1 and int(rules.right[lane("r1_0")]) == -1
    assert int(rules.lane_key[m2[0]]) ^ int(rules.lane_key[m2[2]]) == 0b10


# --- beside_too_close ------------------------------------------------------------------------------
def _beside(along_m: float, lateral_m: float = 3.2, rear_faster_mps: float = 0.0, angle_deg: float = 0.0):
    """A car at x = 0 on lane 0 and one ``along_m`` ahead, ``lateral_m`` to the side (heading turned
    by ``angle_deg``), the rear one ``rear_faster_mps`` faster; 0.4 s steps, R_safe 7.5 m."""
    a = math.radians(angle_deg)
    heading = np.array([[1.0, 0.0], [math.cos(a), math.sin(a)]])
    centre = np.array([[0.0, 0.0], [along_m, lateral_m]])
    velocity = np.array([[20.0 + rear_faster_mps, 0.0], [20.0 * math.cos(a), 20.0 * math.sin(a)]])
    i, j = np.array([0]), np.array([1])
    conflict = conflict_mask(centre, heading, np.full(2, 1.8), i, j)
    frame = pair_frame(centre, heading, i, j)
    return beside_too_close(
        i, j, conflict, frame, velocity, np.full(2, 1.8), np.full(2, 5.0), 7.5, 0.4
    ).tolist()  # fmt: skip


def test_a_car_beside_within_the_radius_and_margin_shuts_changes_for_both():
    assert _beside(7.0) == [True, True]  # a change either way would land 7.0 m from the other
    assert _beside(8.4) == [True, True]  # 8.4 < 7.5 + 1.0 m of margin
    assert _beside(-3.0) == [True, True]


def test_a_car_beside_far_enough_or_two_lanes_over_leaves_changes_open():
    assert _beside(9.0) == [False, False]
    assert _beside(0.0, lateral_m=6.4) == [False, False]  # the change would land one lane away
    assert _beside(0.0, lateral_m=0.0) == [False, False]  # one lane: the pair is in conflict already
    assert _beside(0.0, angle_deg=180.0) == [False, False]  # the other way


def test_the_gap_one_step_ahead_counts():
    """9 m ahead now, the rear car 10 m/s faster: 5 m after the 0.4 s step."""
    assert _beside(9.0, rear_faster_mps=10.0) == [True, True]
    assert _beside(9.0, rear_faster_mps=-10.0) == [False, False]  # the gap opens


# --- the yellow rule ---------------------------------------------------------------------------------
def test_going_at_yellow_only_when_the_line_comes_before_red_or_no_stop_is_left():
    """33 m/s, 0.4 s steps, a_min -4.5, emergencyDecel 9 (Euler: stopping takes v dt + v^2 / 2b,
    134 m at 4.5 and 74 m at 9). 150 m: it stops at a_min. 100 m with 2 s of yellow left: it would
    reach the line 1 s into red and can still stop at 9, so it stops. 60 m with 2 s left: it is
    through before red, it goes. 40 m with 0.5 s left: too late for either, it goes."""
    n = 4
    self = SimpleNamespace(
        registry=SimpleNamespace(a_min=np.full(n, -4.5), emergency_decel=np.full(n, 9.0)),
        dt=0.4,
        ballistic=False,
    )
    snap = SimpleNamespace(uid=np.arange(n), speed=np.full(n, 33.0))
    stop = np.array([150.0, 100.0, 60.0, 40.0]) - 0.5  # the stop point lies 0.5 m before the line
    left = np.array([2.0, 2.0, 2.0, 0.5])
    go = PcbfController._goes_at_yellow(self, snap, np.arange(n), stop, left)
    assert go.tolist() == [False, False, True, True]
