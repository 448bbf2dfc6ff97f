"""Tests of the conflict-pair selection on hand-built lane tables (no SUMO).

Named cases check closed-form answers; property tests compare the vectorised selection with a
brute-force reference written straight from the definitions in ``sumo_pcbf.pairs``' docstring.
Positions are drawn on a 0.25 m grid so that every sum is exact in floating point and ties in
position (broken by vehicle index) occur often.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_pcbf.pairs import ConflictPairs, LaneTable, PairKind, conflict_pairs

LEADER, FOLLOWER, MERGE, LANE_CHANGE = (int(kind) for kind in PairKind)
GRID_M = 0.25  # [m] position grid of the generated cases


def _table(
    lanes: list[tuple[str, int, float]],
    feeds: list[tuple[int, int]] = (),
    change_target: dict[str, str] | None = None,
) -> LaneTable:
    """A table from (lane id, line, length) in driving order per line; feeds (up, down) get
    offset = upstream line length, merges = pairs of lines feeding the same line."""
    n_lines = max(line for _, line, _ in lanes) + 1
    s0, line_length = [], [0.0] * n_lines
    for _, line, length in lanes:
        s0.append(line_length[line])
        line_length[line] += length
    merges = [
        pair
        for down in range(n_lines)
        for pair in itertools.combinations(sorted(u for u, d in feeds if d == down), 2)
    ]
    ids = [lane_id for lane_id, _, _ in lanes]
    targets = [-1] * len(ids)
    for lane_id, target in (change_target or {}).items():
        targets[ids.index(lane_id)] = ids.index(target)
    return LaneTable(
        lane_ids=tuple(ids),
        line=[line for _, line, _ in lanes],
        s0=s0,
        length=[length for _, _, length in lanes],
        line_length=line_length,
        feeds=np.array([(u, d, line_length[u]) for u, d in feeds], dtype=float).reshape(-1, 3),
        merges=np.array(merges, dtype=np.intp).reshape(-1, 2),
        change_target=targets,
    )


def _rows(pairs: ConflictPairs) -> list[tuple[int, int, int, float]]:
    return [
        (int(e), int(o), int(k), float(g))
        for e, o, k, g in zip(pairs.ego, pairs.other, pairs.kind, pairs.gap_m, strict=True)
    ]


def _of_kind(pairs: ConflictPairs, kind: int) -> dict[int, list[tuple[int, float]]]:
    out: dict[int, list[tuple[int, float]]] = {}
    for e, o, k, g in _rows(pairs):
        if k == kind:
            out.setdefault(e, []).append((o, g))
    return out


# --- Brute-force reference ----------------------------------------------------------------------
def _reference(table: LaneTable, lane, lanepos, egos=None, horizon_m: float = 100.0):
    """The pair definitions of the module docstring, one vehicle at a time."""
    lane = np.asarray(lane)
    lanepos = np.asarray(lanepos, dtype=float)
    n = lane.size
    on = [i for i in range(n) if lane[i] >= 0]
    wanted = [i for i in on if egos is None or egos[i]]
    line = {i: int(table.line[lane[i]]) for i in on}
    s = {i: float(table.s0[lane[i]] + lanepos[i]) for i in on}
    feeds = [(int(u), int(d), float(o)) for u, d, o in table.feeds]
    merges = {tuple(sorted((int(a), int(b)))) for a, b in table.merges}

    def on_line(k: int) -> list[int]:
        return sorted((j for j in on if line[j] == k), key=lambda j: (s[j], j))

    rows = set()

    def add(ego: int, other: int, kind: int, gap: float) -> None:
        if abs(gap) <= horizon_m:
            rows.add((ego, other, kind, gap))

    for i in wanted:
        same = on_line(line[i])
        ahead = [j for j in same if (s[j], j) > (s[i], i)]
        behind = [j for j in same if (s[j], j) < (s[i], i)]
        if ahead:
            add(i, ahead[0], LEADER, s[ahead[0]] - s[i])
        else:
            downs = [(d, o) for u, d, o in feeds if u == line[i]]
            if len(downs) == 1 and on_line(downs[0][0]):
                j = on_line(downs[0][0])[0]
                add(i, j, LEADER, s[j] + downs[0][1] - s[i])
        if behind:
            add(i, behind[-1], FOLLOWER, s[behind[-1]] - s[i])
        else:
            for u, d, o in feeds:
                if d == line[i] and on_line(u):
                    j = on_line(u)[-1]
                    add(i, j, FOLLOWER, s[j] - o - s[i])
        for a, b in merges:
            if line[i] not in (a, b):
                continue
            partner = b if line[i] == a else a
            delta_i = table.line_length[line[i]] - s[i]
            if delta_i > horizon_m:
                continue
            candidates = [j for j in on_line(partner) if table.line_length[partner] - s[j] <= horizon_m]
            key = {j: -(table.line_length[partner] - s[j]) for j in candidates}
            ahead = sorted((j for j in candidates if (key[j], j) > (-delta_i, i)), key=lambda j: (key[j], j))
            behind = sorted((j for j in candidates if (key[j], j) < (-delta_i, i)), key=lambda j: (key[j], j))
            for j in ahead[:1] + behind[-1:]:
                add(i, j, MERGE, delta_i + key[j])
        target = int(table.change_target[lane[i]])
        if target >= 0:
            s_proj = float(table.s0[target] + lanepos[i])
            targets = on_line(int(table.line[target]))
            ahead = [j for j in targets if (s[j], j) > (s_proj, i)]
            behind = [j for j in targets if (s[j], j) < (s_proj, i)]
            for j in ahead[:1] + behind[-1:]:
                add(i, j, LANE_CHANGE, s[j] - s_proj)
    return sorted(rows, key=lambda row: (row[0], row[2], row[1]))


def _assert_matches_reference(table, lane, lanepos, egos=None, horizon_m=100.0) -> ConflictPairs:
    pairs = conflict_pairs(table, lane, lanepos, egos=egos, horizon_m=horizon_m)
    got = _rows(pairs)
    expected = _reference(table, lane, lanepos, egos=egos, horizon_m=horizon_m)
    assert [row[:3] for row in got] == [row[:3] for row in expected]
    np.testing.assert_allclose([row[3] for row in got], [row[3] for row in expected], atol=1e-9)
    return pairs


def _assert_invariants(pairs: ConflictPairs, n: int, horizon_m: float) -> None:
    assert pairs.ego.dtype == np.intp and pairs.other.dtype == np.intp and pairs.kind.dtype == np.int8
    assert np.all(pairs.ego != pairs.other), "a vehicle paired with itself"
    assert np.all(np.abs(pairs.gap_m) <= horizon_m)
    assert np.all((pairs.ego >= 0) & (pairs.ego < n) & (pairs.other >= 0) & (pairs.other < n))
    code = list(zip(pairs.ego.tolist(), pairs.kind.tolist(), pairs.other.tolist(), strict=True))
    assert code == sorted(set(code)), "not sorted by (ego, kind, other) or duplicated"
    assert np.all(pairs.gap_m[pairs.kind == LEADER] >= 0)
    assert np.all(pairs.gap_m[pairs.kind == FOLLOWER] <= 0)


# --- Named cases ----------------------------------------------------------------------------------
def test_single_line_leader_and_follower_are_the_sorted_neighbours() -> None:
    """Five cars on one 300 m line (two lanes) in scrambled order: each pairs with its neighbours."""
    table = _table([("a_0", 0, 150.0), ("b_0", 0, 150.0)])
    lane = [1, 0, 0, 1, 0]
    lanepos = [10.0, 30.0, 130.0, 60.0, 80.0]  # s = 160, 30, 130, 210, 80
    pairs = _assert_matches_reference(table, lane, lanepos)
    # Sorted by s: vehicle 1 (30) < 4 (80) < 2 (130) < 0 (160) < 3 (210).
    assert _of_kind(pairs, LEADER) == {1: [(4, 50.0)], 4: [(2, 50.0)], 2: [(0, 30.0)], 0: [(3, 50.0)]}
    assert _of_kind(pairs, FOLLOWER) == {4: [(1, -50.0)], 2: [(4, -50.0)], 0: [(2, -30.0)], 3: [(0, -50.0)]}


def test_horizon_cuts_far_neighbours() -> None:
    table = _table([("a_0", 0, 500.0)])
    pairs = conflict_pairs(table, [0, 0, 0], [0.0, 100.0, 250.0], horizon_m=100.0)
    assert _rows(pairs) == [(0, 1, LEADER, 100.0), (1, 0, FOLLOWER, -100.0)]  # |gap| = 100 is kept


def test_equal_positions_are_ordered_by_vehicle_index() -> None:
    table = _table([("a_0", 0, 100.0)])
    pairs = _assert_matches_reference(table, [0, 0, 0], [20.0, 20.0, 20.0])
    assert _of_kind(pairs, LEADER) == {0: [(1, 0.0)], 1: [(2, 0.0)]}
    assert _of_kind(pairs, FOLLOWER) == {1: [(0, 0.0)], 2: [(1, 0.0)]}


def test_leader_across_a_feed_has_the_distance_through_the_boundary() -> None:
    """Line 0 (200 m) feeds line 1: a car 10 m before the end and one 15 m into line 1 are 25 m apart."""
    table = _table([("up_0", 0, 120.0), (":j_0", 0, 80.0), ("down_0", 1, 300.0)], feeds=[(0, 1)])
    pairs = _assert_matches_reference(table, [1, 2, 0], [70.0, 15.0, 100.0])  # s = 190, 15 (line 1), 100
    assert _of_kind(pairs, LEADER) == {0: [(1, 25.0)], 2: [(0, 90.0)]}
    assert _of_kind(pairs, FOLLOWER) == {1: [(0, -25.0)], 0: [(2, -90.0)]}


def test_leader_on_the_same_line_is_preferred_over_the_next_line() -> None:
    table = _table([("up_0", 0, 100.0), ("down_0", 1, 100.0)], feeds=[(0, 1)])
    pairs = _assert_matches_reference(table, [0, 0, 1], [50.0, 90.0, 5.0])
    assert _of_kind(pairs, LEADER) == {0: [(1, 40.0)], 1: [(2, 15.0)]}


def test_zipper_merge_pairs_by_distance_to_merge() -> None:
    """Two 300 m lines (main: 0, ramp: 1) feed line 2. A main car 30 m and a ramp car 20 m before
    the merge: MERGE gap = delta_ego - delta_other, +10 m for the main car (the ramp car is ahead)."""
    table = _table(
        [
            ("main_in_0", 0, 285.0),
            (":m_1", 0, 15.0),
            ("ramp_0", 1, 285.0),
            (":m_0", 1, 15.0),
            ("merge_0", 2, 50.0),
        ],
        feeds=[(0, 2), (1, 2)],
    )
    assert table.merges.tolist() == [[0, 1]]
    lane = [0, 2, 4, 0, 3]
    lanepos = [270.0, 280.0, 10.0, 150.0, 10.0]  # delta: main 30, ramp 20, (merged), main 150, ramp 5
    pairs = _assert_matches_reference(table, lane, lanepos)
    # Main car 0 (delta 30): nearest ramp car ahead is car 1 (delta 20), not car 4 (delta 5).
    # Ramp cars 1 and 4 both have main car 0 behind them; car 3 (delta 150) is beyond the horizon.
    assert _of_kind(pairs, MERGE) == {0: [(1, 10.0)], 1: [(0, -10.0)], 4: [(0, -25.0)]}
    # Car 2 on the merged line: one FOLLOWER on each feeding line (the last car of each), and
    # the last car of each feeding line has car 2 as its LEADER across the merge point.
    assert _of_kind(pairs, FOLLOWER)[2] == [(0, -40.0), (4, -15.0)]
    leaders = _of_kind(pairs, LEADER)
    assert leaders[0] == [(2, 40.0)] and leaders[4] == [(2, 15.0)] and leaders[1] == [(4, 15.0)]
    assert 3 not in leaders  # its leader, car 0, is 120 m ahead


def test_acceleration_lane_pairs_with_the_left_lane_by_lanepos() -> None:
    """merge_0 (acceleration lane, line 1 after the ramp) must be left for merge_1 (line 0)."""
    table = _table(
        [("main_in_0", 0, 400.0), ("merge_1", 0, 250.0), ("ramp_0", 1, 200.0), ("merge_0", 1, 250.0)],
        change_target={"merge_0": "merge_1"},
    )
    lane = [3, 1, 1, 0, 1]
    lanepos = [100.0, 130.0, 40.0, 390.0, 100.0]
    pairs = _assert_matches_reference(table, lane, lanepos)
    # Car 0 at lanepos 100 on merge_0. On merge_1: car 2 at 40 (behind, -60), car 4 at exactly 100
    # (a tie, broken by index: 4 > 0, so it counts as ahead, gap 0), car 1 at 130 (not nearest).
    assert _of_kind(pairs, LANE_CHANGE) == {0: [(2, -60.0), (4, 0.0)]}


def test_acceleration_lane_finds_a_follower_upstream_of_the_target_lane() -> None:
    table = _table(
        [("main_in_0", 0, 400.0), ("merge_1", 0, 250.0), ("ramp_0", 1, 200.0), ("merge_0", 1, 250.0)],
        change_target={"merge_0": "merge_1"},
    )
    pairs = _assert_matches_reference(table, [3, 0, 1], [5.0, 380.0, 60.0])
    assert _of_kind(pairs, LANE_CHANGE) == {0: [(1, -25.0), (2, 55.0)]}


def test_unknown_lanes_are_ignored() -> None:
    table = _table([("a_0", 0, 200.0)])
    pairs = _assert_matches_reference(table, [0, -1, 0], [10.0, 20.0, 50.0])
    assert 1 not in pairs.ego and 1 not in pairs.other
    assert _rows(pairs) == [(0, 2, LEADER, 40.0), (2, 0, FOLLOWER, -40.0)]


def test_egos_mask_selects_whose_pairs_are_returned() -> None:
    table = _table([("a_0", 0, 200.0)])
    egos = np.array([False, True, False])
    pairs = _assert_matches_reference(table, [0, 0, 0], [10.0, 20.0, 50.0], egos=egos)
    assert set(pairs.ego.tolist()) == {1}
    assert _rows(pairs) == [(1, 2, LEADER, 30.0), (1, 0, FOLLOWER, -10.0)]


def test_empty_inputs_give_no_pairs() -> None:
    table = _table([("a_0", 0, 200.0)], change_target=None)
    for lane, lanepos in (([], []), ([-1, -1], [0.0, 1.0]), ([0], [5.0])):
        pairs = conflict_pairs(table, lane, lanepos)
        assert len(pairs) == 0 and pairs.ego.dtype == np.intp and pairs.gap_m.dtype == np.float64


def test_lane_lookup() -> None:
    table = _table([("a_0", 0, 100.0), (":j_0", 0, 10.0)])
    assert table.lane_index(":j_0") == 1 and table.lane_index("nope") == -1
    np.testing.assert_array_equal(table.index_of(["a_0", "x", ":j_0"]), [0, -1, 1])
    assert table.index_of([]).shape == (0,)
    assert table.lanes_of_line(0) == ["a_0", ":j_0"]


def test_bad_inputs_are_refused() -> None:
    table = _table([("a_0", 0, 100.0)])
    with pytest.raises(ValueError, match="equal length"):
        conflict_pairs(table, [0, 0], [1.0])
    with pytest.raises(ValueError, match="lane indices"):
        conflict_pairs(table, [3], [1.0])
    with pytest.raises(ValueError, match="finite"):
        conflict_pairs(table, [0], [np.nan])
    with pytest.raises(ValueError, match="horizon_m"):
        conflict_pairs(table, [0], [1.0], horizon_m=-1.0)
    with pytest.raises(ValueError, match="egos"):
        conflict_pairs(table, [0], [1.0], egos=[True, False])
    with pytest.raises(ValueError, match="one entry per lane"):
        LaneTable(("a",), [0, 0], [0.0], [1.0], [1.0], np.zeros((0, 3)), np.zeros((0, 2)), [-1])
    with pytest.raises(ValueError, match="another line"):
        LaneTable(
            ("a", "b"), [0, 0], [0.0, 1.0], [1.0, 1.0], [2.0], np.zeros((0, 3)), np.zeros((0, 2)), [1, -1]
        )


# --- Properties -------------------------------------------------------------------------------
@st.composite
def _single_line_cases(draw):
    n_lanes = draw(st.integers(1, 3))
    lengths = [GRID_M * draw(st.integers(4, 800)) for _ in range(n_lanes)]
    table = _table([(f"l_{k}", 0, length) for k, length in enumerate(lengths)])
    n = draw(st.integers(0, 25))
    lane = draw(st.lists(st.integers(-1, n_lanes - 1), min_size=n, max_size=n))
    lanepos = [GRID_M * draw(st.integers(0, int(lengths[max(k, 0)] / GRID_M))) for k in lane]
    horizon = GRID_M * draw(st.integers(0, 600))
    return table, lane, lanepos, horizon


@settings(max_examples=150, deadline=None)
@given(_single_line_cases())
def test_single_line_property(case) -> None:
    table, lane, lanepos, horizon = case
    pairs = _assert_matches_reference(table, lane, lanepos, horizon_m=horizon)
    _assert_invariants(pairs, len(lane), horizon)
    leaders = {(e, o) for e, o, k, _ in _rows(pairs) if k == LEADER}
    followers = {(o, e) for e, o, k, _ in _rows(pairs) if k == FOLLOWER}
    assert leaders == followers  # j is i's LEADER iff i is j's FOLLOWER
    assert not any(k in (MERGE, LANE_CHANGE) for _, _, k, _ in _rows(pairs))


@st.composite
def _network_cases(draw):
    """Random tables: 1-5 lines, random feeds (diverges and 3-way merges included), lane changes."""
    n_lines = draw(st.integers(1, 5))
    lanes = []
    for line in range(n_lines):
        for k in range(draw(st.integers(1, 3))):
            lanes.append((f"e{line}_{k}", line, GRID_M * draw(st.integers(4, 600))))
    candidate_feeds = [(u, d) for u in range(n_lines) for d in range(n_lines) if u < d]
    feeds = draw(st.lists(st.sampled_from(candidate_feeds), unique=True)) if candidate_feeds else []
    change_target = {}
    for lane_id, line, _ in lanes:
        others = [other for other, other_line, _ in lanes if other_line != line]
        if others and draw(st.integers(0, 4)) == 0:
            change_target[lane_id] = draw(st.sampled_from(others))
    table = _table(lanes, feeds=feeds, change_target=change_target)
    n = draw(st.integers(0, 30))
    lane = draw(st.lists(st.integers(-1, len(lanes) - 1), min_size=n, max_size=n))
    lanepos = [GRID_M * draw(st.integers(0, int(table.length[max(k, 0)] / GRID_M))) for k in lane]
    egos = draw(st.none() | st.lists(st.booleans(), min_size=n, max_size=n))
    horizon = GRID_M * draw(st.integers(0, 800))
    return table, lane, lanepos, egos, horizon


@settings(max_examples=300, deadline=None)
@given(_network_cases())
def test_random_networks_match_the_reference(case) -> None:
    table, lane, lanepos, egos, horizon = case
    pairs = _assert_matches_reference(table, lane, lanepos, egos=egos, horizon_m=horizon)
    _assert_invariants(pairs, len(lane), horizon)
    if egos is not None:
        assert all(egos[e] for e in pairs.ego)


def test_many_vehicles_match_the_reference() -> None:
    """A merge network with an acceleration lane and 400 vehicles, against the reference."""
    table = _table(
        [
            ("main_in_0", 0, 285.0),
            (":m_1", 0, 15.0),
            ("ramp_0", 1, 285.0),
            (":m_0", 1, 15.0),
            ("merge_1", 2, 250.0),
            ("main_out_0", 2, 300.0),
            ("ramp2_0", 3, 300.0),
            ("merge_0", 3, 250.0),
        ],
        feeds=[(0, 2), (1, 2)],
        change_target={"merge_0": "merge_1"},
    )
    rng = np.random.default_rng(7)
    lane = rng.integers(-1, table.n_lanes, 400)
    lanepos = np.round(rng.uniform(0.0, 1.0, 400) * table.length[np.maximum(lane, 0)] / GRID_M) * GRID_M
    pairs = _assert_matches_reference(table, lane, lanepos, horizon_m=60.0)
    _assert_invariants(pairs, 400, 60.0)
    assert {LEADER, FOLLOWER, MERGE, LANE_CHANGE} <= set(pairs.kind.tolist())


@settings(max_examples=100, deadline=None)
@given(
    kinds=st.lists(st.sampled_from([int(k) for k in PairKind]), max_size=30),
    gaps=st.lists(st.floats(-200, 200, allow_nan=False), min_size=30, max_size=30),
)
def test_kind_masks_are_the_comparisons_and_computed_once(kinds, gaps):
    m = len(kinds)
    pairs = ConflictPairs(
        ego=np.arange(m),
        other=np.arange(m)[::-1].copy(),
        kind=np.array(kinds, dtype=np.int8),
        gap_m=np.array(gaps[:m]),
    )
    kind = pairs.kind
    assert np.array_equal(pairs.is_leader, kind == PairKind.LEADER)
    assert np.array_equal(pairs.is_follower, kind == PairKind.FOLLOWER)
    assert np.array_equal(pairs.is_merge, kind == PairKind.MERGE)
    assert np.array_equal(pairs.is_lane_change, kind == PairKind.LANE_CHANGE)
    assert np.array_equal(pairs.is_ahead, pairs.gap_m > 0)
    assert pairs.is_merge is pairs.is_merge and pairs.is_ahead is pairs.is_ahead  # kept, not redone
