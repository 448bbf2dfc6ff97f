"""The braking-aware barrier (:mod:`sumo_pcbf.braking`) against step-by-step simulations of SUMO's
two update rules, written here from the rules, not from the module's formulas:

- Euler (SUMO's default): ``v' = max(0, v + a dt)``, ``x += v' dt``;
- ballistic: ``v' = v + a dt``, ``x += (v + v') dt / 2``; a vehicle whose ``v'`` would be negative
  stops within the step, after ``v^2 / (2 |a|)``.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from sumo_pcbf.braking import (
    braking_barrier,
    braking_rows,
    next_barrier,
    pair_inputs,
    path_cosine,
    stopping_distance,
)

SPEED = st.floats(0.0, 45.0, allow_nan=False)
DECEL = st.floats(2.0, 10.0, allow_nan=False)
DT = st.sampled_from([0.05, 0.1, 0.2, 0.5])
ALPHA = st.lists(st.floats(0.0, 3.0, allow_nan=False), min_size=1, max_size=3).filter(lambda a: a[0] > 0)


def sumo_step(x: float, v: float, a: float, dt: float, ballistic: bool) -> tuple[float, float]:
    """One step of SUMO's update from position ``x`` and speed ``v`` with acceleration ``a``."""
    after = v + a * dt
    if not ballistic:
        after = max(0.0, after)
        return x + after * dt, after
    if after < 0:
        return x + v * v / (2.0 * -a), 0.0
    return x + 0.5 * (v + after) * dt, after


def braking_distance(v: float, b: float, dt: float, ballistic: bool) -> float:
    """Distance to a stop braking at ``b`` every step, by stepping the update rule."""
    x = 0.0
    for _ in range(100_000):
        if v <= 0:
            return x
        x, v = sumo_step(x, v, -b, dt, ballistic)
    raise AssertionError("did not stop")


def bounds(rows) -> float:
    """Largest acceleration both rows of one pair admit."""
    out = np.inf
    for c, d in ((rows.c, rows.d), (rows.c_safe, rows.d_safe)):
        c, d = float(c), float(d)
        out = min(out, d / c if c > 1e-12 else (np.inf if d >= 0 else -np.inf))
    return out


@settings(max_examples=300, deadline=None)
@given(v=SPEED, b=DECEL, dt=DT, ballistic=st.booleans())
def test_stopping_distance_is_the_update_rules_own(v, b, dt, ballistic):
    """``D(v; b)`` is the distance the update rule covers braking at ``b``, to rounding."""
    expected = braking_distance(v, b, dt, ballistic)
    assert float(stopping_distance(v, b, dt, ballistic)) == pytest.approx(expected, rel=1e-9, abs=1e-9)


@settings(max_examples=400, deadline=None)
@given(
    v_e=SPEED,
    v_o=SPEED,
    b_e=DECEL,
    b_o=DECEL,
    extra=st.floats(0.0, 30.0),
    alpha=ALPHA,
    dt=DT,
    ballistic=st.booleans(),
    choice=st.floats(0.0, 1.0),
    a_o_share=st.floats(0.0, 1.0),
)
def test_one_step_condition_holds_exactly_on_sumos_update(
    v_e, v_o, b_e, b_o, extra, alpha, dt, ballistic, choice, a_o_share
):
    """From any state in the safe set, both rows are feasible at the ego's full braking, and any
    acceleration they admit keeps the pair in the set after one step of SUMO's update, whatever the
    neighbour does between its emergency braking and +3 m/s^2 (the emergency braking included)."""
    b = min(b_e, b_o)
    gap = max(
        0.0, float(stopping_distance(v_e, b, dt, ballistic) - stopping_distance(v_o, b_o, dt, ballistic))
    )
    gap += extra
    h = float(braking_barrier(gap, v_e, v_o, b, b_o, 1.0, 1.0, dt, ballistic))
    assert h >= -1e-12
    a_max = 2.5
    rows = braking_rows(gap, v_e, v_o, b_e, b_o, 1.0, 1.0, np.array(alpha), -b, a_max, dt, ballistic)
    hi = bounds(rows)
    assert hi >= -b - 1e-9, "the rows must admit the ego's full braking"
    a_e = -b + choice * (min(hi, a_max) + b)
    for a_o in (-b_o, -b_o + a_o_share * (b_o + 3.0)):
        x_e, v_e2 = sumo_step(0.0, v_e, a_e, dt, ballistic)
        x_o, v_o2 = sumo_step(gap, v_o, a_o, dt, ballistic)
        h_next = float(braking_barrier(x_o - x_e, v_e2, v_o2, b, b_o, 1.0, 1.0, dt, ballistic))
        assert h_next >= -1e-9 * max(1.0, gap)
        assert x_o - x_e >= -1e-9 * max(1.0, gap), "the gap beyond the radius stays non-negative"


@settings(max_examples=200, deadline=None)
@given(
    v_e=SPEED,
    v_o=SPEED,
    b_e=DECEL,
    b_o=DECEL,
    gap=st.floats(-5.0, 80.0),
    dt=DT,
    ballistic=st.booleans(),
    t=st.floats(0.0, 1.0),
)
def test_rows_are_below_the_barrier_they_linearise(v_e, v_o, b_e, b_o, gap, dt, ballistic, t):
    """The chord is below the next-step barrier from ``max(-b, -v/dt)`` to ``a_max`` and equal to it
    at both ends (concave); braking harder than ``-v/dt`` never lowers the next-step barrier."""
    b = min(b_e, b_o)
    a_hi = 2.5
    rows = braking_rows(gap, v_e, v_o, b_e, b_o, 1.0, 1.0, np.array([0.0]), -b, a_hi, dt, ballistic)
    a_lo = max(-b, -v_e / dt)  # the chord starts where the ego would stop within the step
    a = a_lo + t * (a_hi - a_lo)
    # The safety row reads chord(a) >= min(h, 0) with chord(a) = d + min(h, 0) - c a.
    floor = min(float(rows.h), 0.0)
    # (Where even stopping within the step leaves the pair below its floor, the row is the chord
    # of the part below -v/dt instead: test_long_brake_test_never_leaves_the_set covers it.)
    assume(float(next_barrier(a_lo, gap, v_e, v_o, b, b_o, 1.0, 1.0, dt, ballistic)) >= floor)
    chord = float(rows.d_safe) + floor - float(rows.c_safe) * a
    exact = float(next_barrier(a, gap, v_e, v_o, b, b_o, 1.0, 1.0, dt, ballistic))
    assert chord <= exact + 1e-9 * max(1.0, abs(exact))
    harder = -b + t * (a_lo + b)
    assert float(next_barrier(harder, gap, v_e, v_o, b, b_o, 1.0, 1.0, dt, ballistic)) >= float(
        next_barrier(a_lo, gap, v_e, v_o, b, b_o, 1.0, 1.0, dt, ballistic)
    ) - 1e-9 * max(1.0, abs(exact))
    for end in (a_lo, a_hi):
        at_end = float(rows.d_safe) + floor - float(rows.c_safe) * end
        assert at_end == pytest.approx(
            float(next_barrier(end, gap, v_e, v_o, b, b_o, 1.0, 1.0, dt, ballistic)), abs=1e-7
        )


@pytest.mark.parametrize("ballistic", [False, True])
def test_long_brake_test_never_leaves_the_set(ballistic):
    """A follower that always takes the largest admitted acceleration behind a leader that brakes
    to a stop, accelerates and brakes again at random (emergency braking half the time): the pair
    stays in the safe set for 20 000 steps, and the follower never needs more than its braking."""
    rng = np.random.default_rng(7)
    dt, b_e, b_o = 0.1, 9.0, 7.5
    b = min(b_e, b_o)
    x_e, v_e, x_o, v_o = 0.0, 30.0, 60.0, 30.0
    worst, infeasible = np.inf, 0
    for _ in range(20_000):
        rows = braking_rows(x_o - x_e, v_e, v_o, b_e, b_o, 1.0, 1.0, np.array([0.5]), -b, 2.5, dt, ballistic)
        hi = bounds(rows)
        infeasible += hi < -b - 1e-9
        a_e = max(-b, min(2.5, hi))
        a_o = -b_o if rng.random() < 0.5 else rng.uniform(-b_o, 2.5)
        x_e, v_e = sumo_step(x_e, v_e, a_e, dt, ballistic)
        x_o, v_o = sumo_step(x_o, v_o, a_o, dt, ballistic)
        v_o = min(v_o, 40.0)
        worst = min(worst, float(braking_barrier(x_o - x_e, v_e, v_o, b, b_o, 1, 1, dt, ballistic)))
    assert infeasible == 0
    assert worst >= -1e-9


def test_the_barrier_counts_the_difference_of_braking_distances():
    """A fast follower behind a slow leader needs the difference of their braking distances on top
    of the radius; a faster leader gives nothing back below the radius itself."""
    dt = 0.1
    slow = float(braking_barrier(10.0, 30.0, 10.0, 9.0, 9.0, 1, 1, dt, True))
    assert slow == pytest.approx(10.0 - (30.0**2 - 10.0**2) / 18.0)
    assert float(braking_barrier(10.0, 10.0, 30.0, 9.0, 9.0, 1, 1, dt, True)) == 10.0


@pytest.mark.parametrize("ballistic", [False, True])
def test_a_standing_vehicle_may_start_behind_a_standing_leader(ballistic):
    """From a standstill 2.4 m beyond the radius behind a standing leader (a queue at 0.4 s steps),
    both rows admit a positive acceleration: the queue can start moving."""
    rows = braking_rows(2.44, 0.0, 0.0, 9.0, 9.0, 1.0, 1.0, np.array([0.2]), -9.0, 2.5, 0.4, ballistic)
    assert bounds(rows) > 0.5


def test_pair_inputs_project_on_the_line_of_centres():
    """Gap beyond the radius along the centres; a neighbour moving towards the ego counts as standing."""
    p = pair_inputs(
        np.array([[0.0, 0.0], [0.0, 0.0]]),
        np.array([[20.0, 0.0], [20.0, 0.0]]),
        np.array([[30.0, 0.0], [30.0, 40.0]]),
        np.array([[15.0, 0.0], [-15.0, 0.0]]),
        np.array([7.5, 7.5]),
    )
    np.testing.assert_allclose(p.gap, [22.5, 42.5])
    np.testing.assert_allclose(p.cos_e, [1.0, 0.6])
    np.testing.assert_allclose(p.cos_o, [1.0, 0.0])
    np.testing.assert_allclose(p.speed_o, [15.0, 15.0])


@settings(max_examples=100, deadline=None)
@given(v=SPEED, b=DECEL, dt=DT, ballistic=st.booleans())
def test_joint_braking_leaves_the_barrier_unchanged(v, b, dt, ballistic):
    """Both vehicles braking at the barrier's deceleration: ``h`` after the step equals ``h`` now."""
    assume(v > 0)
    gap = 12.0
    h0 = float(braking_barrier(gap, v, 0.8 * v, b, b, 1, 1, dt, ballistic))
    x_e, v_e = sumo_step(0.0, v, -b, dt, ballistic)
    x_o, v_o = sumo_step(gap, 0.8 * v, -b, dt, ballistic)
    h1 = float(braking_barrier(x_o - x_e, v_e, v_o, b, b, 1, 1, dt, ballistic))
    assert h1 == pytest.approx(h0, abs=1e-9)


def braking_follow_trace(alpha, ballistic=False, steps=900, dt=0.1):
    """Target j runs the braking barrier behind a leader k that slows down and speeds up in turns;
    j cruises at +1.5 m/s^2 unless its rows say otherwise. Returns per-step 1-D states and j's
    accelerations (exact, as SUMO realises them)."""
    b_j, b_k, a_max = 9.0, 9.0, 2.5
    x_j, v_j, x_k, v_k = 0.0, 30.0, 60.0, 25.0
    out = []
    for t in range(steps):
        a_k = -3.0 if (t // 150) % 2 == 0 else 1.0
        r = 7.5
        rows = braking_rows(
            x_k - x_j - r, v_j, v_k, b_j, b_k, 1.0, 1.0, np.asarray(alpha), -b_j, a_max, dt, ballistic
        )
        a_j = max(-b_j, min(1.5, bounds(rows)))
        out.append((x_j, v_j, a_j, x_k, v_k))
        x_j, v_j = sumo_step(x_j, v_j, a_j, dt, ballistic)
        x_k, v_k = sumo_step(x_k, v_k, a_k, dt, ballistic)
        v_k = min(max(v_k, 5.0), 30.0)
    return np.array(out)


@pytest.mark.parametrize("alpha", [[0.3], [0.8, 1e-3], [0.1, 0.0, 1e-5]])
def test_estimator_recovers_alpha_on_the_braking_barrier(alpha):
    """The style estimator fits ``kappa`` from braking-barrier samples as it does on the paper's
    barrier: exact samples of a target whose style row binds give its alpha to 1e-6."""
    from sumo_pcbf.estimator import EstimatorConfig, StyleEstimator, braking_style_samples

    dt = 0.1
    trace = braking_follow_trace(alpha, dt=dt)
    est = StyleEstimator(EstimatorConfig(q=3))
    slot = est.slots([1], [0])
    for x_j, v_j, a_j, x_k, v_k in trace:
        s = braking_style_samples(
            np.array([[x_j, 0.0]]),
            np.array([[v_j, 0.0]]),
            np.array([[1.0, 0.0]]),
            np.array([a_j]),
            np.array([[x_k, 0.0]]),
            np.array([[v_k, 0.0]]),
            np.array([7.5]),
            np.array([9.0]),
            np.array([9.0]),
            np.array([2.5]),
            dt,
            False,
        )
        sat = est.saturated(np.array([a_j]), -9.0, 1.5)
        est.update(slot, s.h, s.y, sat, s.scale)
    assert est.converged(slot)[0]
    want = np.zeros(3)
    want[: len(alpha)] = alpha
    np.testing.assert_allclose(est.alpha(slot)[0], want, rtol=1e-6, atol=1e-12)


def _arc(s: float, radius: float, sign: float) -> tuple[np.ndarray, np.ndarray]:
    """Point and heading ``s`` metres along a circular arc from the origin (heading +x)."""
    th = sign * s / radius
    point = np.array([radius * np.sin(s / radius), sign * radius * (1.0 - np.cos(s / radius))])
    return point, np.array([np.cos(th), np.sin(th)])


def _joint_braking_on_a_bend(radius, sign, v_e, v_o, gap, b, dt, ballistic, from_path) -> list[float]:
    """``h`` over a stop of both vehicles at ``b``: the leader on an arc turning away, the ego
    straight on behind it, each stepped by SUMO's update; the leader's share of its stopping
    distance from its path (:func:`path_cosine`) or from its heading."""
    r = 10.0
    x_e, s_o = -(r + gap), 0.0
    hs = []
    for _ in range(400):
        x_o, head_o = _arc(s_o, radius, sign)
        centre_e = np.array([[x_e, 0.0]])
        p = pair_inputs(centre_e, np.array([[v_e, 0.0]]), x_o[None], (v_o * head_o)[None], np.array([r]))
        cos_o = p.cos_o
        if from_path:
            stop = stopping_distance(p.speed_o, b, dt, ballistic)
            there, _ = _arc(s_o + float(stop[0]), radius, sign)
            cos_o = path_cosine(cos_o, (there - x_o)[None], x_o[None] - centre_e, stop)
        hs.append(float(braking_barrier(p.gap, p.speed_e, p.speed_o, b, b, p.cos_e, cos_o, dt, ballistic)[0]))
        if v_e <= 0 and v_o <= 0:
            break
        x_e, v_e = sumo_step(x_e, v_e, -b, dt, ballistic)
        s_o, v_o = sumo_step(s_o, v_o, -b, dt, ballistic)
    return hs


@settings(max_examples=300, deadline=None)
@given(
    radius=st.floats(15.0, 400.0),
    sign=st.sampled_from([-1.0, 1.0]),
    v_e=st.floats(0.5, 35.0),
    share=st.floats(0.0, 1.0),
    gap=st.floats(0.0, 40.0),
    b=DECEL,
    dt=DT,
    ballistic=st.booleans(),
)
@example(radius=236.0, sign=-1.0, v_e=23.0, share=1.0, gap=2.0, b=3.0, dt=0.05, ballistic=False)
def test_joint_braking_into_a_bend_keeps_the_barrier(radius, sign, v_e, share, gap, b, dt, ballistic):
    """A leader that brakes into a bend turns away from the line of centres while it stops: with
    its share of the stopping distance taken from its path, ``h`` never falls more than 5 mm below
    where it started while both vehicles brake at ``b``. Single steps may lose up to about a
    centimetre as the line of centres turns while they close (found: 5.7 mm at 0.05 s), which
    later steps win back; the rows' 5 cm margin covers it. With the heading's cosine ``h`` falls
    by metres (:func:`test_the_heading_alone_loses_barrier_in_a_bend`)."""
    hs = _joint_braking_on_a_bend(radius, sign, v_e, share * v_e, gap, b, dt, ballistic, from_path=True)
    assume(hs[0] >= 0.0)
    assert min(hs) >= hs[0] - 5e-3


def test_the_heading_alone_loses_barrier_in_a_bend():
    """The premise of :func:`path_cosine`: with the heading's cosine the same stop loses barrier."""
    args = (20.0, 1.0, 20.0, 18.0, 8.0, 9.0, 0.1, False)  # a 20 m bend, from 20 and 18 m/s
    heading = _joint_braking_on_a_bend(*args, from_path=False)
    path = _joint_braking_on_a_bend(*args, from_path=True)
    assert heading[0] >= 0 and path[0] >= 0
    assert max(a - b for a, b in itertools.pairwise(heading) if a >= 0) > 0.1
    assert max(a - b for a, b in itertools.pairwise(path) if a >= 0) <= 1e-9


@settings(max_examples=200, deadline=None)
@given(v_e=SPEED, v_o=SPEED, b=DECEL, dt=DT, ballistic=st.booleans(), depth=st.floats(0.0, 1.0))
def test_a_pair_inside_the_margin_is_asked_to_win_it_back(v_e, v_o, b, dt, ballistic, depth):
    """Inside the caller's margin (``-margin <= h < 0``) the safety row asks ``h' >= min(h + recovery,
    0)``, deeper inside only "no worse" (its row is the one without recovery), and in the set
    ``h' >= 0``; wherever the row's bound is an admitted acceleration, it meets that on SUMO's
    update."""
    margin, recovery = 0.05, 0.02
    h0 = float(braking_barrier(0.0, v_e, v_o, b, b, 1.0, 1.0, dt, ballistic))
    for h_goal, expected in (
        (-depth * margin, lambda h: min(h + recovery, 0.0)),
        (-margin - 0.01 - depth, lambda h: h),
        (depth, lambda h: 0.0),
    ):
        gap = h_goal - h0  # the gap that gives this h now
        args = (gap, v_e, v_o, b, b, 1.0, 1.0, np.array([0.2]), -b, 2.5, dt, ballistic)
        rows = braking_rows(*args, margin=margin, recovery=recovery)
        plain = braking_rows(*args)
        h = float(rows.h)
        target = expected(h)
        # The same chord, shifted by how much more the target asks than "no worse" / "stay in".
        assert float(rows.c_safe) == pytest.approx(float(plain.c_safe), abs=1e-12)
        assert float(plain.d_safe) - float(rows.d_safe) == pytest.approx(target - min(h, 0.0), abs=1e-9)
        c, d = float(rows.c_safe), float(rows.d_safe)
        if c <= 1e-12:
            continue
        bound = d / c
        if not max(-b, -v_e / dt) - 1e-9 <= bound <= 2.5:
            continue
        assert float(next_barrier(bound, gap, v_e, v_o, b, b, 1.0, 1.0, dt, ballistic)) >= target - 1e-7
