"""The safety audit (:mod:`sumo_pcbf.audit`) on hand-built geometry, without SUMO.

Named cases use ``R_safe = 10 m`` and two 5 m cars, so ``r = 10 m`` and ``h = d^2 - 100``; lanes are
3.2 m apart and cars 1.8 m wide, so two cars on neighbouring lanes are 3.2 m apart laterally, more
than the 1.8 + 0.5 = 2.3 m that makes a pair. Lane keys are ``edge << 8 | lane``. Property tests
compare the vectorised code with brute-force references written from the module docstring.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_pcbf.audit import (
    H_TOL,
    LATERAL_MARGIN_M,
    SAME_WAY_COS,
    AuditInput,
    SafetyAudit,
    conflict_mask,
    near_pairs,
    pair_radius,
)

R_SAFE = 10.0
DT = 0.1
LANE_W = 3.2
EDGE = 1  # lane keys of edge 1: 256 (lane 0), 257 (lane 1)


def key(edge: int, lane: int) -> int:
    return edge << 8 | lane


@dataclass
class Car:
    uid: int
    x: float
    y: float = 0.0
    v: float = 10.0
    ctrl: bool = True
    lane: int = key(EDGE, 0)
    angle_deg: float = 0.0  # heading, counter-clockwise from +x
    length: float = 5.0
    width: float = 1.8
    emergency_decel: float = 9.0


def frame(t: float, cars: list[Car], red_crossings: int = 0) -> AuditInput:
    a = np.radians([c.angle_deg for c in cars])
    return AuditInput(
        time_s=t,
        uid=np.array([c.uid for c in cars], dtype=np.intp),
        centre=np.array([[c.x, c.y] for c in cars], dtype=float).reshape(-1, 2),
        heading=np.stack([np.cos(a), np.sin(a)], axis=1).reshape(-1, 2),
        length=np.array([c.length for c in cars], dtype=float),
        width=np.array([c.width for c in cars], dtype=float),
        speed=np.array([c.v for c in cars], dtype=float),
        controlled=np.array([c.ctrl for c in cars], dtype=bool),
        lane_key=np.array([c.lane for c in cars], dtype=np.intp),
        emergency_decel=np.array([c.emergency_decel for c in cars], dtype=float),
        red_crossings=red_crossings,
    )


def run(frames: list[AuditInput]) -> tuple[SafetyAudit, list[tuple]]:
    audit = SafetyAudit(r_safe=R_SAFE, dt=DT)
    return audit, [audit.step(f) for f in frames]


# --- near_pairs ------------------------------------------------------------------------------------
def brute_pairs(centre: np.ndarray, reach: float) -> set[tuple[int, int]]:
    out = set()
    for i, j in itertools.combinations(range(centre.shape[0]), 2):
        if math.hypot(*(centre[j] - centre[i])) < reach:
            out.add((i, j))
    return out


def check_near_pairs(centre: np.ndarray, reach: float) -> None:
    i, j = near_pairs(centre, reach)
    n = centre.shape[0]
    assert i.shape == j.shape
    assert np.all((i >= 0) & (i < j) & (j < n))
    found = list(zip(i.tolist(), j.tolist(), strict=True))
    assert len(found) == len(set(found)), "a pair listed twice"
    missing = brute_pairs(centre, reach) - set(found)
    assert not missing, f"pairs closer than reach not found: {sorted(missing)[:5]}"
    # Same or neighbouring grid cell: never further than two cells apart in either coordinate.
    if found:
        assert np.all(np.abs(centre[i] - centre[j]) < 2.0 * reach * (1 + 1e-12))


GRID = st.integers(-12, 12).map(lambda k: 0.5 * k)  # duplicates and collinear points come often
POINT = st.one_of(
    st.tuples(GRID, GRID),
    st.tuples(st.floats(-50.0, 50.0), st.floats(-50.0, 50.0)),
    st.tuples(st.floats(-1e7, 1e7), st.floats(-1e7, 1e7)),
)


@settings(max_examples=200, deadline=None)
@given(
    points=st.lists(POINT, min_size=0, max_size=40), reach=st.sampled_from([0.1, 0.5, 1.0, 2.5, 7.3, 30.0])
)
def test_near_pairs_superset_of_close_pairs(points, reach):
    centre = np.array(points, dtype=float).reshape(-1, 2)
    check_near_pairs(centre, reach)


@settings(max_examples=100, deadline=None)
@given(
    n=st.integers(0, 30),
    x0=st.floats(-1e6, 1e6),
    step=st.sampled_from([0.0, 0.25, 1.0, 3.0]),
    angle=st.sampled_from([0.0, 45.0, 90.0, 137.0]),
    reach=st.sampled_from([1.0, 2.5, 10.0]),
)
def test_near_pairs_collinear_rows(n, x0, step, angle, reach):
    """Evenly spaced points on a line (a queue), at any angle and offset; step 0: all coincide."""
    a = math.radians(angle)
    k = np.arange(n, dtype=float)
    centre = np.stack([x0 + step * k * math.cos(a), -x0 + step * k * math.sin(a)], axis=1)
    check_near_pairs(centre, reach)


def test_near_pairs_small_and_degenerate():
    empty = near_pairs(np.zeros((0, 2)), 10.0)
    assert empty[0].size == 0 and empty[1].size == 0
    assert near_pairs(np.array([[3.0, 4.0]]), 10.0)[0].size == 0
    i, j = near_pairs(np.array([[0.0, 0.0], [1.0, 0.0]]), 10.0)
    assert (i.tolist(), j.tolist()) == ([0], [1])
    i, j = near_pairs(np.array([[0.0, 0.0], [0.0, 0.0]]), 10.0)  # duplicates
    assert (i.tolist(), j.tolist()) == ([0], [1])
    # A cluster and a far outlier: the outlier pairs with nobody, the cluster with each other.
    centre = np.array([[1e7, -1e7], [0.0, 0.0], [0.5, 0.5], [-0.5, 0.2]])
    i, j = near_pairs(centre, 2.0)
    assert set(zip(i.tolist(), j.tolist(), strict=True)) == {(1, 2), (1, 3), (2, 3)}
    # No reach: no pairs.
    assert near_pairs(centre, 0.0)[0].size == 0


# --- conflict_mask ---------------------------------------------------------------------------------
def mask_of(c_i, c_j, angle_i=0.0, angle_j=0.0, v_i=None, v_j=None, lookahead_s=0.0, w=1.8) -> bool:
    a = np.radians([angle_i, angle_j])
    centre = np.array([c_i, c_j], dtype=float)
    heading = np.stack([np.cos(a), np.sin(a)], axis=1)
    velocity = None if v_i is None else np.array([v_i, v_j], dtype=float)
    out = conflict_mask(centre, heading, np.full(2, w), np.array([0]), np.array([1]), velocity, lookahead_s)
    return bool(out[0])


def test_conflict_same_lane_follower():
    """A leader 8 m ahead on the same lane: same way, lateral offset 0."""
    assert mask_of((0, 0), (8, 0))
    assert mask_of((8, 0), (0, 0))


def test_conflict_parallel_lanes_are_not():
    """Lanes 3.2 m apart: 3.2 > (1.8 + 1.8)/2 + 0.5 = 2.3; halfway across a lane change (2.2 m) is."""
    assert not mask_of((0, 0), (1, LANE_W))
    assert not mask_of((0, 0), (0, -LANE_W))  # exactly side by side
    assert mask_of((0, 0), (5, 2.2))
    assert not mask_of((0, 0), (5, 2.4))


def test_conflict_opposite_directions_are_not():
    """Head-on on one line, or passing on a two-way road: headings 180 degrees apart."""
    assert not mask_of((0, 0), (20, 0), 0.0, 180.0)
    assert not mask_of((0, 0), (20, 0.5), 0.0, 180.0)


def test_conflict_same_way_threshold():
    """Headings 50 degrees apart (cos 0.64 > 0.5) drive the same way; 70 degrees (cos 0.34) do not."""
    assert mask_of((0, 0), (5, 0), 0.0, 50.0)
    assert not mask_of((0, 0), (5, 0), 0.0, 70.0)


def test_conflict_converging_parallel_roads_with_lookahead():
    """A ramp 5 m to the right, its vehicle closing in at 1 m/s laterally: the offset 5 m reaches
    2.3 m after 2.7 s. Without velocity, or with a 2 s lookahead (offset 3 m), not a pair; with 3 s
    (offset 2 m) it is."""
    v_i, v_j = (20.0, 0.0), (20.0, 1.0)
    assert not mask_of((0, 0), (0, -5))
    assert not mask_of((0, 0), (0, -5), v_i=v_i, v_j=v_j, lookahead_s=0.0)
    assert not mask_of((0, 0), (0, -5), v_i=v_i, v_j=v_j, lookahead_s=2.0)
    assert mask_of((0, 0), (0, -5), v_i=v_i, v_j=v_j, lookahead_s=3.0)
    assert mask_of((0, -5), (0, 0), v_i=v_j, v_j=v_i, lookahead_s=3.0)  # either order


def test_conflict_converging_at_an_angle_with_lookahead():
    """Ego heading +x at 20 m/s; the other 6 m to the right heading 10 degrees left at 20 m/s.
    Across the mean heading (5 degrees) the offset is 6 cos 5 = 5.98 m and closes at
    20 sin 10 cos 5 + 20 (1 - cos 10) sin 5 = 3.49 m/s: it reaches 2.3 m after 1.05 s."""
    a = math.radians(10.0)
    v_j = (20.0 * math.cos(a), 20.0 * math.sin(a))
    kwargs = {"angle_j": 10.0, "v_i": (20.0, 0.0), "v_j": v_j}
    assert not mask_of((0, 0), (0, -6), **kwargs)
    assert not mask_of((0, 0), (0, -6), lookahead_s=1.0, **kwargs)  # 5.98 - 3.49 = 2.49 m
    assert mask_of((0, 0), (0, -6), lookahead_s=1.1, **kwargs)  # 2.14 m


def test_conflict_diverging_lanes_not_made_a_pair_by_lookahead():
    """Moving apart laterally (on either side), a 10 s lookahead changes nothing; an overlapping pair
    that diverges stays a pair until it no longer overlaps."""
    for side in (-1.0, 1.0):
        away = (20.0, side * 1.0)
        assert not mask_of((0, 0), (0, side * LANE_W), v_i=(20.0, 0.0), v_j=away, lookahead_s=10.0)
        assert mask_of((0, 0), (4, side * 2.0), v_i=(20.0, 0.0), v_j=away, lookahead_s=10.0)


def reference_conflict(centre, heading, width, i, j) -> bool:
    """The module docstring's definition, one pair at a time."""
    e_i, e_j = heading[i], heading[j]
    if float(e_i @ e_j) <= SAME_WAY_COS:
        return False
    m = e_i + e_j
    m = m / np.linalg.norm(m)
    dx = centre[j] - centre[i]
    return abs(m[0] * dx[1] - m[1] * dx[0]) < 0.5 * (width[i] + width[j]) + LATERAL_MARGIN_M


SCENE = st.lists(
    st.tuples(
        st.floats(-40, 40),
        st.floats(-8, 8),
        st.floats(-180, 180),
        st.floats(-5, 5),
        st.floats(-5, 5),
        st.sampled_from([1.8, 2.5]),
    ),
    min_size=2,
    max_size=12,
)


@settings(max_examples=150, deadline=None)
@given(scene=SCENE, lookahead=st.floats(0.0, 5.0), turn=st.floats(-180, 180), shift=st.floats(-1e3, 1e3))
def test_conflict_mask_properties(scene, lookahead, turn, shift):
    """Against the definition (no lookahead); symmetric in (i, j); the lookahead only adds pairs and
    more lookahead adds more; a rigid motion of the whole scene changes nothing (away from ties)."""
    arr = np.array(scene, dtype=float)
    n = arr.shape[0]
    centre, a = arr[:, :2], np.radians(arr[:, 2])
    heading = np.stack([np.cos(a), np.sin(a)], axis=1)
    velocity, width = arr[:, 3:5] + 15.0 * heading, arr[:, 5]
    i, j = (np.array(x, dtype=np.intp) for x in zip(*itertools.combinations(range(n), 2), strict=True))
    plain = conflict_mask(centre, heading, width, i, j)
    ahead = conflict_mask(centre, heading, width, i, j, velocity, lookahead)
    further = conflict_mask(centre, heading, width, i, j, velocity, lookahead + 1.0)
    assert np.array_equal(plain, conflict_mask(centre, heading, width, j, i))
    assert np.array_equal(ahead, conflict_mask(centre, heading, width, j, i, velocity, lookahead))
    assert np.all(ahead >= plain) and np.all(further >= ahead)
    # Rotation by `turn` about the origin and a shift: compare where the offset is not at the threshold.
    t = math.radians(turn)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    moved = conflict_mask(centre @ rot.T + shift, heading @ rot.T, width, i, j, velocity @ rot.T, lookahead)
    for p in range(i.size):
        m = heading[i[p]] + heading[j[p]]
        norm = np.linalg.norm(m)
        dx = centre[j[p]] - centre[i[p]]
        off = abs(m[0] * dx[1] - m[1] * dx[0]) / max(norm, 1e-12)
        limit = 0.5 * (width[i[p]] + width[j[p]]) + LATERAL_MARGIN_M
        cos = float(heading[i[p]] @ heading[j[p]])
        if abs(off - limit) > 1e-6 and abs(cos - SAME_WAY_COS) > 1e-9:
            assert plain[p] == reference_conflict(centre, heading, width, i[p], j[p])
        if lookahead == 0.0 and abs(off - limit) > 1e-6 and abs(cos - SAME_WAY_COS) > 1e-9:
            assert moved[p] == ahead[p]


# --- SafetyAudit: named sequences ------------------------------------------------------------------
def test_controlled_pair_closing_counts_violations_until_recovered():
    """Follower (uid 1) behind a standing leader (uid 0) at 12, 11, 10 (h = 0: still safe), 9, 8, 9.5
    (h < 0: three violation steps), 10.5 (recovered), 9 (safe one step earlier: a new violation)."""
    gaps = [12.0, 11.0, 10.0, 9.0, 8.0, 9.5, 10.5, 9.0]
    frames = [frame(k * DT, [Car(0, 100.0, v=0.0), Car(1, 100.0 - g)]) for k, g in enumerate(gaps)]
    audit, out = run(frames)
    f = audit.finish(len(gaps) * DT)
    assert f.safe_set_violations == 4
    assert f.safe_set_violations_mixed == 0 and f.unsafe_entry_pair_steps == 0
    assert f.max_unsafe_entry_recovery_s == 0.0
    assert f.min_pair_distance_m == pytest.approx(8.0)
    assert f.min_pair_h_m2 == pytest.approx(64.0 - 100.0)
    sizes = [o[0].size for o in out]
    assert sizes == [0, 0, 0, 1, 1, 1, 0, 1]
    i, j, h, violation = out[3]
    assert (int(i[0]), int(j[0])) == (0, 1)  # indices into the step's vehicles, i < j
    assert h[0] == pytest.approx(81.0 - 100.0)
    assert violation.tolist() == [True]


def test_pair_that_appears_inside_the_radius_is_an_unsafe_entry():
    """uid 1 (SUMO-driven) appears 8 m ahead of controlled uid 0 at t = 0.1 and is at 8.5, 9.5 m
    before it is at 10.5 m at t = 0.4: three unsafe-entry steps, recovered after 0.3 s."""
    frames = [frame(0.0, [Car(0, 0.0)])]
    for k, gap in enumerate([8.0, 8.5, 9.5, 10.5], start=1):
        frames.append(frame(k * DT, [Car(0, 0.0), Car(1, gap, ctrl=False)]))
    audit, out = run(frames)
    f = audit.figures
    assert f.unsafe_entry_pair_steps == 3
    assert f.safe_set_violations == 0 and f.safe_set_violations_mixed == 0
    assert f.max_unsafe_entry_recovery_s == pytest.approx(0.3)
    assert [o[3].tolist() for o in out] == [[], [False], [False], [False], []]
    assert f.controlled_pair_steps == 0  # one of the two is SUMO-driven
    assert f.min_pair_distance_m == math.inf


def test_inserted_controlled_pair_is_an_entry_too_and_finish_closes_it():
    """Two controlled cars, the second inserted 6 m ahead at t = 1.0 and still inside at t = 1.2:
    the run ends (finish at 1.5 s) before it recovers, so the recovery time is 1.5 - 1.0 s."""
    frames = [frame(0.9, [Car(0, 0.0)])]
    frames += [frame(1.0 + k * DT, [Car(0, 0.0), Car(7, 6.0 + k)]) for k in range(3)]
    audit, _ = run(frames)
    assert audit.figures.max_unsafe_entry_recovery_s == 0.0  # still open
    f = audit.finish(1.5)
    assert f.unsafe_entry_pair_steps == 3
    assert f.safe_set_violations == 0
    assert f.max_unsafe_entry_recovery_s == pytest.approx(0.5)


def test_sumo_driver_changing_into_the_gap_is_an_unsafe_entry():
    """Controlled uid 0 on lane 0; SUMO-driven uid 1 on lane 1, 8 m ahead (not a pair), changes to
    lane 0 in front of it (same edge, other lane): the pair is new, not the controller's doing. It
    keeps that class while it stays unsafe, even though it was a pair one step earlier."""
    lane0, lane1 = key(EDGE, 0), key(EDGE, 1)
    frames = [
        frame(0.0, [Car(0, 0.0), Car(1, 8.0, LANE_W, ctrl=False, lane=lane1)]),
        frame(0.1, [Car(0, 0.0), Car(1, 8.5, 0.0, ctrl=False, lane=lane0)]),
        frame(0.2, [Car(0, 0.0), Car(1, 9.0, 0.0, ctrl=False, lane=lane0)]),
        frame(0.3, [Car(0, 0.0), Car(1, 11.0, 0.0, ctrl=False, lane=lane0)]),
    ]
    audit, out = run(frames)
    f = audit.figures
    assert f.unsafe_entry_pair_steps == 2
    assert f.safe_set_violations == 0 and f.safe_set_violations_mixed == 0
    assert f.max_unsafe_entry_recovery_s == pytest.approx(0.2)
    assert [o[3].tolist() for o in out] == [[], [False], [False], []]


@pytest.mark.parametrize("other_controlled", [False, True])
def test_controlled_vehicle_changing_into_an_unsafe_gap_is_a_violation(other_controlled):
    """Controlled uid 0 changes from lane 1 to lane 0, 7 m behind uid 1: a violation (the pair was
    not a pair one step earlier, but the controlled vehicle moved into it); mixed when uid 1 is
    SUMO-driven."""
    lane0, lane1 = key(EDGE, 0), key(EDGE, 1)
    frames = [
        frame(0.0, [Car(0, 0.0, LANE_W, lane=lane1), Car(1, 7.0, ctrl=other_controlled)]),
        frame(0.1, [Car(0, 0.5, 0.0, lane=lane0), Car(1, 7.5, ctrl=other_controlled)]),
        frame(0.2, [Car(0, 1.0, 0.0, lane=lane0), Car(1, 8.5, ctrl=other_controlled)]),
    ]
    audit, out = run(frames)
    f = audit.figures
    both, mixed = (2, 0) if other_controlled else (0, 2)
    assert (f.safe_set_violations, f.safe_set_violations_mixed) == (both, mixed)
    assert f.unsafe_entry_pair_steps == 0
    assert [o[3].tolist() for o in out] == [[], [True], [True]]


def test_moving_on_to_another_edge_is_not_a_lane_change():
    """Same jump, but the lane key's edge changes too (e.g. onto the next edge at a merge): not the
    controlled vehicle's lane change, so an unsafe entry."""
    frames = [
        frame(0.0, [Car(0, 0.0, LANE_W, lane=key(3, 1)), Car(1, 7.0, ctrl=False)]),
        frame(0.1, [Car(0, 0.5, 0.0, lane=key(EDGE, 0)), Car(1, 7.5, ctrl=False)]),
    ]
    audit, out = run(frames)
    assert audit.figures.unsafe_entry_pair_steps == 1
    assert audit.figures.safe_set_violations_mixed == 0
    assert out[1][3].tolist() == [False]


def test_side_by_side_and_oncoming_never_count():
    """Two controlled cars on parallel lanes 3.35 m apart (d < r) and an oncoming car passing 3 m to
    the side: no pair, no violation, no distance figure."""
    lane1 = key(EDGE, 1)
    frames = []
    for k in range(5):
        cars = [
            Car(0, 10.0 * k * DT),
            Car(1, 1.0 + 10.0 * k * DT, LANE_W, lane=lane1),
            Car(2, 20.0 - 10.0 * k * DT, -3.0, angle_deg=180.0, lane=key(2, 0)),
        ]
        frames.append(frame(k * DT, cars))
    audit, out = run(frames)
    f = audit.finish(0.5)
    assert (f.safe_set_violations, f.safe_set_violations_mixed, f.unsafe_entry_pair_steps) == (0, 0, 0)
    assert f.controlled_pair_steps == 0
    assert f.min_pair_distance_m == math.inf
    assert all(o[0].size == 0 for o in out)


def test_emergency_stops_count_controlled_decelerations_beyond_the_emergency_decel():
    """emergency_decel 9 m/s^2, dt 0.1 s: a drop of 0.85 m/s in a step is not, 0.95 m/s is; a
    SUMO-driven car dropping 2 m/s is not counted; nor a vehicle seen for the first time, nor one
    that was absent the step before."""
    speeds = [20.0, 19.15, 18.2, 18.2, 17.25]  # drops 0.85, 0.95, 0, 0.95
    frames = []
    for k, v in enumerate(speeds):
        cars = [Car(0, 0.0, v=v), Car(1, 0.0, 2 * LANE_W, v=20.0 - 2.0 * k, ctrl=False, lane=key(2, 0))]
        if k in (0, 2, 4):  # uid 2 absent at steps 1 and 3: its drops are never seen
            cars.append(Car(2, 0.0, 4 * LANE_W, v=30.0 - 5.0 * k, lane=key(3, 0)))
        frames.append(frame(k * DT, cars))
    audit, _ = run(frames)
    assert audit.figures.emergency_stops == 2


def test_emergency_decel_is_the_vehicles_own():
    """The same drop of 0.5 m/s is an emergency stop for a vType with 4 m/s^2, not for 9 m/s^2."""
    frames = [
        frame(k * DT, [Car(0, 0.0, v=v, emergency_decel=4.0), Car(1, 0.0, LANE_W, v=v, lane=key(2, 0))])
        for k, v in enumerate([10.0, 9.5])
    ]
    audit, _ = run(frames)
    assert audit.figures.emergency_stops == 1


def test_standing_times():
    """Controlled uid 0 stands (< 0.1 m/s) on lane 0 from t = 0.0 to 1.0, changes to lane 1 while
    standing and stands there until 1.5: the longest stand on one lane is 1.0 s. SUMO-driven uid 1
    stands at 0.05 m/s from 0.2 to 0.7 (0.5 s), then drives at 0.1 m/s (not standing)."""
    frames = []
    for k in range(16):
        t = round(k * DT, 10)
        lane = key(EDGE, 0) if t <= 1.0 else key(EDGE, 1)
        v1 = 5.0 if t < 0.2 else 0.05 if t <= 0.7 else 0.1
        cars = [
            Car(0, 0.0, 0.0 if t <= 1.0 else LANE_W, v=0.0, lane=lane),
            Car(1, 50.0, 2 * LANE_W, v=v1, ctrl=False),
        ]
        frames.append(frame(t, cars))
    audit, _ = run(frames)
    f = audit.figures
    assert f.max_standing_s == pytest.approx(1.0)
    assert f.max_standing_s_sumo == pytest.approx(0.5)


def test_standing_restarts_after_moving():
    """Stand 0.0-0.3, move at 0.4, stand 0.5-0.7: the longest stand is 0.3 s."""
    speeds = [0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0]
    audit, _ = run([frame(k * DT, [Car(0, 0.0, v=v)]) for k, v in enumerate(speeds)])
    assert audit.figures.max_standing_s == pytest.approx(0.3)
    assert audit.figures.max_standing_s_sumo == 0.0


def test_min_pair_distance_over_controlled_conflict_pairs_only():
    """Controlled pair 9 m apart on lane 0; a SUMO-driven car 8 m ahead of the leader; a controlled
    car side by side 3.2 m away: only the first counts (9 m, h = 81 - 100)."""
    cars = [
        Car(0, 0.0),
        Car(1, 9.0),
        Car(2, 17.0, ctrl=False),
        Car(3, 0.0, LANE_W, lane=key(EDGE, 1)),
    ]
    audit, _ = run([frame(0.0, cars)])
    f = audit.figures
    assert f.min_pair_distance_m == pytest.approx(9.0)
    assert f.min_pair_h_m2 == pytest.approx(-19.0)
    assert f.controlled_pair_steps == 1


def test_controlled_pair_steps_count_controlled_conflict_pairs():
    """Three controlled cars 6 m apart in one lane (pairs 0-1, 1-2 at 6 m and 0-2 at 12 m), a
    SUMO-driven one 6 m ahead of them and a controlled one side by side, over three steps: the two
    6 m controlled pairs count each step (the 12 m pair lies beyond r and is not asserted on)."""
    frames = []
    for k in range(3):
        x = 10.0 * k * DT
        cars = [
            Car(0, x),
            Car(1, x + 6.0),
            Car(2, x + 12.0),
            Car(3, x + 18.0, ctrl=False),
            Car(4, x + 6.0, LANE_W, lane=key(EDGE, 1)),
        ]
        frames.append(frame(k * DT, cars))
    audit, _ = run(frames)
    assert audit.figures.controlled_pair_steps in (6, 9)


def test_figures_do_not_depend_on_the_reach_of_the_candidates():
    """Two controlled cars 15 m apart (r = 10 m, so reach() = 10 m): candidates found with reach 10 m
    or with 30 m (both allowed by step's docstring) must give the same figures."""
    s = frame(0.0, [Car(0, 0.0), Car(1, 15.0)])
    tight, wide = SafetyAudit(r_safe=R_SAFE, dt=DT), SafetyAudit(r_safe=R_SAFE, dt=DT)
    tight.step(s, near_pairs(s.centre, tight.reach(s.length)))
    wide.step(s, near_pairs(s.centre, 3.0 * wide.reach(s.length)))
    assert tight.figures == wide.figures


def test_red_crossings_are_summed():
    frames = [frame(k * DT, [Car(0, 0.0)], red_crossings=n) for k, n in enumerate([0, 2, 0, 1])]
    audit, _ = run(frames)
    assert audit.figures.red_light_violations == 3


def test_long_vehicles_widen_the_radius():
    """A 14 m truck behind a 5 m car: r = 10 + (14 + 5)/2 - 5 = 14.5 m, so 13 m is a violation step
    (it was at 15 m, safe, a step earlier)."""
    assert float(pair_radius(R_SAFE, np.array(14.0), np.array(5.0))) == pytest.approx(14.5)
    frames = [
        frame(0.0, [Car(0, 15.0), Car(1, 0.0, length=14.0)]),
        frame(0.1, [Car(0, 15.0), Car(1, 2.0, length=14.0)]),
    ]
    audit, out = run(frames)
    assert audit.figures.safe_set_violations == 1
    assert out[1][2][0] == pytest.approx(13.0**2 - 14.5**2)


# --- SafetyAudit: against a brute-force reference --------------------------------------------------
class ReferenceAudit:
    """The module docstring's classification, one pair at a time (no grid, no arrays)."""

    def __init__(self) -> None:
        self.prev: dict[int, dict] = {}
        self.unsafe: dict[tuple[int, int], bool] = {}  # uid pair -> is violation
        self.violations = self.mixed = self.entries = 0

    def step(self, s: AuditInput) -> set[tuple[int, int, bool]]:
        n = s.uid.size
        cur = {
            int(s.uid[k]): {
                "c": s.centre[k],
                "e": s.heading[k],
                "lane": int(s.lane_key[k]),
            }
            for k in range(n)
        }
        out, now = set(), {}
        for i, j in itertools.combinations(range(n), 2):
            if not (s.controlled[i] or s.controlled[j]):
                continue
            if not reference_conflict(s.centre, s.heading, s.width, i, j):
                continue
            r = R_SAFE + max(0.0, 0.5 * (s.length[i] + s.length[j]) - 5.0)
            h = float(np.sum((s.centre[i] - s.centre[j]) ** 2)) - r * r
            if h >= -H_TOL:
                continue
            a, b = int(s.uid[i]), int(s.uid[j])
            pair = (min(a, b), max(a, b))
            if pair in self.unsafe:
                violation = self.unsafe[pair]
            else:
                was_pair = False
                if a in self.prev and b in self.prev:
                    c = np.array([self.prev[a]["c"], self.prev[b]["c"]])
                    e = np.array([self.prev[a]["e"], self.prev[b]["e"]])
                    hp = float(np.sum((c[0] - c[1]) ** 2)) - r * r
                    w = np.array([s.width[i], s.width[j]])
                    was_pair = reference_conflict(c, e, w, 0, 1) and hp >= -H_TOL
                moved = False
                for k, u in ((i, a), (j, b)):
                    before = self.prev.get(u, {}).get("lane", -1)
                    now_lane = int(s.lane_key[k])
                    if s.controlled[k] and before >= 0 and now_lane >= 0:
                        moved |= before >> 8 == now_lane >> 8 and before != now_lane
                violation = was_pair or moved
            now[pair] = violation
            if violation and s.controlled[i] and s.controlled[j]:
                self.violations += 1
            elif violation:
                self.mixed += 1
            else:
                self.entries += 1
            out.add((i, j, violation))
        self.unsafe = now
        self.prev = cur
        return out


def traffic(seed: int, steps: int = 60, n: int = 24) -> list[AuditInput]:
    """Vehicles on two lanes of edge 1 with noisy speeds, random lane changes (a few of them onto
    another edge), vehicles leaving and entering: many violations and entries of every kind."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, 150.0, n)
    lane = rng.integers(0, 2, n)
    v = rng.uniform(5.0, 15.0, n)
    ctrl = rng.random(n) < 0.6
    length = np.where(rng.random(n) < 0.2, 14.0, 5.0)
    edge = np.full(n, EDGE)
    present = np.ones(n, dtype=bool)
    frames = []
    for k in range(steps):
        v = np.clip(v + rng.normal(0.0, 1.5, n), 0.0, 20.0)
        x = x + v * DT
        change = rng.random(n) < 0.05
        lane = np.where(change, 1 - lane, lane)
        edge = np.where(change & (rng.random(n) < 0.2), edge + 1, edge)
        present = present ^ (rng.random(n) < 0.03)
        idx = np.flatnonzero(present)
        perm = rng.permutation(idx)  # the step's order is not the uid order
        cars = [
            Car(
                int(u),
                float(x[u]),
                float(lane[u] * LANE_W),
                v=float(v[u]),
                ctrl=bool(ctrl[u]),
                lane=key(int(edge[u]), int(lane[u])),
                length=float(length[u]),
            )
            for u in perm
        ]
        frames.append(frame(k * DT, cars, red_crossings=int(rng.integers(0, 2))))
    return frames


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_audit_matches_the_reference_classification(seed):
    frames = traffic(seed)
    audit, ref = SafetyAudit(r_safe=R_SAFE, dt=DT), ReferenceAudit()
    for s in frames:
        i, j, h, violation = audit.step(s)
        got = set(zip(i.tolist(), j.tolist(), violation.tolist(), strict=True))
        assert got == ref.step(s), f"t = {s.time_s}"
        assert np.all(h < -H_TOL)
    f = audit.figures
    assert (f.safe_set_violations, f.safe_set_violations_mixed, f.unsafe_entry_pair_steps) == (
        ref.violations,
        ref.mixed,
        ref.entries,
    )
    assert ref.violations > 0 and ref.mixed > 0 and ref.entries > 0  # the sequence exercises all three


@pytest.mark.parametrize("seed", [3, 4])
def test_candidates_from_near_pairs_give_identical_results(seed):
    """Passing near_pairs(centre, reach) gives the same unsafe arrays and figures as letting the audit
    find them; a larger reach (a superset of candidates) the same pairs, in another order."""
    frames = traffic(seed)
    own, given_, wider = (SafetyAudit(r_safe=R_SAFE, dt=DT) for _ in range(3))
    for s in frames:
        a = own.step(s)
        b = given_.step(s, near_pairs(s.centre, given_.reach(s.length)))
        c = wider.step(s, near_pairs(s.centre, 3.0 * wider.reach(s.length)))
        for x, y in zip(a, b, strict=True):
            assert np.array_equal(x, y)
        as_set = {(int(p), int(q), float(r), bool(t)) for p, q, r, t in zip(*a, strict=True)}
        assert as_set == {(int(p), int(q), float(r), bool(t)) for p, q, r, t in zip(*c, strict=True)}
    end = frames[-1].time_s + DT
    assert own.finish(end) == given_.finish(end)
    # With the wider candidates the classification figures are the same (and so are the pair
    # counts and distances: test_figures_do_not_depend_on_the_reach_of_the_candidates).
    fa, fc = own.finish(end), wider.finish(end)
    for name in (
        "safe_set_violations",
        "safe_set_violations_mixed",
        "unsafe_entry_pair_steps",
        "max_unsafe_entry_recovery_s",
        "red_light_violations",
        "emergency_stops",
        "max_standing_s",
        "max_standing_s_sumo",
    ):
        assert getattr(fa, name) == getattr(fc, name), name
    assert fa.safe_set_violations + fa.unsafe_entry_pair_steps > 0
