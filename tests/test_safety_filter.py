"""The batched safety filter: named analytic cases, properties, both backends."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_pcbf.pcbf import pair_rows
from sumo_pcbf.safety_filter import (
    C_EPS,
    ExactFilter,
    FilterProblem,
    FilterStatus,
    OsqpFilter,
    make_filter,
)

BACKENDS = [ExactFilter, OsqpFilter]
ROW_TOL = 1e-9  # [m/s^2] rows and bounds must hold to this, in acceleration units


def follower_problem(gap_m: float, closing_mps: float, gamma: float = 1.0, dt: float = 0.1):
    """Ego at the origin heading +x behind a neighbour ``gap_m`` ahead, closing at ``closing_mps``."""
    rows = pair_rows(
        x_i=[[0.0, 0.0]],
        v_i=[[20.0, 0.0]],
        heading_i=[[1.0, 0.0]],
        x_j=[[gap_m, 0.0]],
        v_j=[[20.0 - closing_mps, 0.0]],
        alpha_i=[[gamma]],
        r_safe=5.0,
        dt=dt,
    )
    return FilterProblem.build([1.5], [-6.0], [2.0], [0], rows.c, rows.d), rows


@pytest.mark.parametrize("backend", BACKENDS)
def test_far_neighbour_filter_does_not_intervene(backend):
    """Neighbour 200 m ahead: d is huge, the row is slack, a = a_nom."""
    problem, _ = follower_problem(200.0, 5.0)
    res = backend().solve(problem)
    assert res.accel[0] == pytest.approx(1.5, abs=1e-9)
    assert res.status[0] == FilterStatus.OPTIMAL
    assert not res.intervened[0] and not res.active[0]
    assert res.slack[0] == 0.0


@pytest.mark.parametrize("backend", BACKENDS)
def test_close_neighbour_row_is_active_a_equals_d_over_c(backend):
    """Neighbour 12 m ahead closing at 5 m/s: the row binds, a = d / c (braking, inside bounds)."""
    problem, rows = follower_problem(12.0, 5.0)
    expected = rows.d[0] / rows.c[0]
    assert -6.0 < expected < 1.5  # the analytic answer brakes within the bounds
    res = backend().solve(problem)
    assert res.accel[0] == pytest.approx(expected, abs=1e-7)
    assert res.status[0] == FilterStatus.OPTIMAL
    assert res.intervened[0] and res.active[0]


def solve_checked(backend, problem):
    """Solve; for OSQP also check the answer is OSQP's own (not the closed-form replacement)."""
    res = backend().solve(problem)
    if backend is OsqpFilter:
        assert res.info["osqp_replaced"] == 0, res.info
    return res


@pytest.mark.parametrize("backend", BACKENDS)
def test_leader_row_kept_row_behind_relaxed(backend):
    """Issue case: leader row a <= -3, row behind a >= 0, nominal 1: keep the leader's row, a = -3."""
    problem = FilterProblem.build([1.0], [-4.5], [2.5], [0, 0], [1.0, -1.0], [-3.0, 0.0])
    res = solve_checked(backend, problem)
    assert res.accel[0] == pytest.approx(-3.0, abs=1e-9)
    assert res.status[0] == FilterStatus.RELAXED
    assert res.residual[0] <= 1e-9 < 3.0 - 1e-9 <= res.residual[1]  # ahead kept, behind broken by 3
    assert res.slack[0] == pytest.approx(3.0) and res.intervened[0]


@pytest.mark.parametrize("backend", BACKENDS)
def test_row_ahead_beyond_max_braking_falls_back_to_max_braking(backend):
    """Issue case: a single row a <= -6 with a_min = -4.5 cannot be met: FALLBACK, a = a_min."""
    problem = FilterProblem.build([1.0], [-4.5], [2.5], [0], [1.0], [-6.0])
    res = solve_checked(backend, problem)
    assert res.accel[0] == -4.5
    assert res.status[0] == FilterStatus.FALLBACK
    assert res.slack[0] == pytest.approx(1.5)


@pytest.mark.parametrize("backend", BACKENDS)
def test_optimal_clips_nominal_to_rows_ahead_and_behind(backend):
    """Feasible rows a <= 1 (ahead, c = 2) and a >= -2 (behind, c = -0.5): a = clip(a_nom, -2, 1)."""
    veh, c, d = [0, 0, 1, 1, 2, 2], [2.0, -0.5] * 3, [2.0, 1.0] * 3
    problem = FilterProblem.build([3.0, -3.0, 0.5], -6.0, 2.0, veh, c, d)
    res = solve_checked(backend, problem)
    np.testing.assert_allclose(res.accel, [1.0, -2.0, 0.5], atol=1e-9)
    assert (res.status == FilterStatus.OPTIMAL).all()
    assert list(res.intervened) == [True, True, False]
    assert np.all(res.residual <= 1e-9) and np.all(res.slack == 0.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_relaxed_drops_rows_behind_and_clips_nominal_to_rows_ahead(backend):
    """Rows a <= -1 (ahead) and a >= 0.5 (behind) conflict: a = clip(a_nom, a_min, -1), not just -1."""
    veh, c, d = [0, 0, 1, 1, 2, 2], [1.0, -1.0] * 3, [-1.0, -0.5] * 3
    problem = FilterProblem.build([-3.0, -8.0, 1.0], -6.0, 2.0, veh, c, d)
    res = solve_checked(backend, problem)
    np.testing.assert_allclose(res.accel, [-3.0, -6.0, -1.0], atol=1e-9)
    assert (res.status == FilterStatus.RELAXED).all()
    assert np.all(res.residual[0::2] <= 1e-9) and np.all(res.residual[1::2] > 1.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_row_behind_beyond_max_acceleration_is_dropped(backend):
    """A row behind that needs a >= 5 with a_max = 2.5 cannot be met: ignored, a = a_nom, RELAXED."""
    problem = FilterProblem.build([1.0], [-4.5], [2.5], [0], [-2.0], [-10.0])
    res = solve_checked(backend, problem)
    assert res.accel[0] == pytest.approx(1.0, abs=1e-9)
    assert res.status[0] == FilterStatus.RELAXED and not res.intervened[0]


@pytest.mark.parametrize("backend", BACKENDS)
def test_row_ahead_at_exactly_max_braking_is_met_not_fallback(backend):
    """hi == a_min is feasible: a <= -4.5 alone is OPTIMAL; with a row behind a >= 0, RELAXED."""
    problem = FilterProblem.build([1.0, 1.0], -4.5, 2.5, [0, 1, 1], [1.0, 1.0, -1.0], [-4.5, -4.5, 0.0])
    res = solve_checked(backend, problem)
    np.testing.assert_allclose(res.accel, [-4.5, -4.5], atol=1e-9)
    assert list(res.status) == [FilterStatus.OPTIMAL, FilterStatus.RELAXED]


@pytest.mark.parametrize("backend", BACKENDS)
def test_fallback_takes_precedence_over_rows_behind_and_flat_rows(backend):
    """Rows ahead unmet (a <= -6 < a_min) plus a row behind and a failing c = 0 row: FALLBACK."""
    problem = FilterProblem.build([1.0], [-4.5], [2.5], [0, 0, 0], [1.0, -1.0, 0.0], [-6.0, 0.0, -1.0])
    res = solve_checked(backend, problem)
    assert res.accel[0] == -4.5 and res.status[0] == FilterStatus.FALLBACK


@pytest.mark.parametrize("backend", BACKENDS)
def test_fallback_uses_the_given_fallback_acceleration_inside_the_box(backend):
    problem = FilterProblem.build(
        [1.0, 1.0], -4.5, 2.5, [0, 1], [1.0, 1.0], [-6.0, -9.0], fallback=[-2.0, -7.0]
    )
    res = solve_checked(backend, problem)
    np.testing.assert_allclose(res.accel, [-2.0, -4.5])
    assert (res.status == FilterStatus.FALLBACK).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_rows_without_control_authority(backend):
    """c = 0 (or |c| <= C_EPS): d >= 0 always holds (no effect); d < 0 is ignored, vehicle RELAXED.

    Vehicle 0: c = 0, d = 0 and a <= 1: OPTIMAL, a = 1. Vehicle 1: c = 0, d = -1 and a <= 1: RELAXED,
    the other row still kept, a = 1. Vehicle 2: c = 1e-13, d = -1 (d / c = -1e13, but no authority):
    RELAXED, not FALLBACK, a = a_nom.
    """
    veh, c, d = [0, 0, 1, 1, 2], [0.0, 1.0, 0.0, 1.0, 1e-13], [0.0, 1.0, -1.0, 1.0, -1.0]
    problem = FilterProblem.build([2.0, 2.0, 0.5], -4.5, 2.5, veh, c, d)
    res = solve_checked(backend, problem)
    np.testing.assert_allclose(res.accel, [1.0, 1.0, 0.5], atol=1e-9)
    assert list(res.status) == [FilterStatus.OPTIMAL, FilterStatus.RELAXED, FilterStatus.RELAXED]
    assert res.slack[0] == 0.0 and res.slack[1] == 1.0


def test_backends_count_the_same_relaxed_and_fallback_vehicles():
    """One batch with every branch: both backends give the same statuses, so the same counters."""
    veh = [0, 1, 1, 2, 3, 3, 4, 5]
    c = [1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 0.0, -3.0]
    d = [-1.0, -3.0, 0.0, -6.0, -4.5, 0.0, -2.0, -30.0]
    problem = FilterProblem.build([1.0] * 6, -4.5, 2.5, veh, c, d)
    ex, qp = ExactFilter().solve(problem), OsqpFilter().solve(problem)
    expected = [0, 1, 2, 1, 1, 1]
    assert list(ex.status) == expected and list(qp.status) == expected
    assert (ex.n_relaxed, ex.n_fallback) == (qp.n_relaxed, qp.n_fallback) == (4, 1)
    np.testing.assert_allclose(qp.accel, ex.accel, atol=1e-6)
    np.testing.assert_allclose(ex.accel, [-1.0, -3.0, -4.5, -4.5, 1.0, 1.0], atol=1e-12)


def test_osqp_that_does_not_converge_keeps_the_policy_statuses():
    """max_iter = 1: OSQP's answer is not trusted; the closed form replaces it, statuses unchanged."""
    veh, c, d = [0, 1, 1, 2], [1.0, 1.0, -1.0, 1.0], [-1.0, -3.0, 0.0, -6.0]
    problem = FilterProblem.build([1.0] * 3 + [0.0], -4.5, 2.5, veh, c, d)
    res = OsqpFilter(max_iter=1).solve(problem)
    ex = ExactFilter().solve(problem)
    np.testing.assert_array_equal(res.status, ex.status)
    np.testing.assert_array_equal(res.accel, ex.accel)
    assert res.info["osqp_replaced"] == 3  # every vehicle but the one on FALLBACK


@pytest.mark.parametrize("backend", BACKENDS)
def test_nan_input_gives_fallback_not_nan(backend):
    problem = FilterProblem.build([np.nan, 0.5], [-6.0, -6.0], [2.0, 2.0], [1], [np.nan], [1.0])
    res = backend().solve(problem)
    assert np.all(np.isfinite(res.accel))
    assert res.status[0] == FilterStatus.FALLBACK and res.status[1] == FilterStatus.FALLBACK
    assert res.accel[0] == -6.0


def test_vehicle_without_rows_gets_box_clipped_nominal():
    problem = FilterProblem.build([5.0, -9.0, 0.3], -6.0, 2.0)
    for backend in BACKENDS:
        res = backend().solve(problem)
        np.testing.assert_allclose(res.accel, [2.0, -6.0, 0.3], atol=1e-9)
        assert not res.intervened.any() and (res.status == 0).all()


def test_bad_problems_are_refused():
    with pytest.raises(ValueError, match="a_min > a_max"):
        FilterProblem.build([0.0], [1.0], [0.0])
    with pytest.raises(ValueError, match="outside"):
        FilterProblem.build([0.0], [-1.0], [1.0], [3], [1.0], [0.0])
    with pytest.raises(ValueError, match="unknown filter backend"):
        make_filter("cvxpy")
    with pytest.raises(ValueError, match="1-D"):
        ExactFilter().solve(FilterProblem.build(np.zeros((1, 2)), -1.0, 1.0))


@st.composite
def batches(draw, feasible: bool, dim: int = 1):
    """Random batches; feasible ones are built around a point a0 inside the box."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    n = draw(st.integers(1, 25))
    shape = (n,) if dim == 1 else (n, dim)
    a_min = rng.uniform(-9, -0.5, shape)
    a_max = rng.uniform(0.2, 4, shape)
    a_nom = rng.uniform(-12, 8, shape)
    counts = rng.integers(0 if feasible else 1, 9, n)
    veh = np.repeat(np.arange(n), counts)
    rng.shuffle(veh)
    m = veh.size
    c = rng.normal(0, 1, (m,) if dim == 1 else (m, dim)) * 10.0 ** rng.uniform(
        -2, 2, (m,) + ((dim,) if dim > 1 else ())
    )
    a0 = rng.uniform(a_min, a_max)
    base = c * a0[veh] if dim == 1 else np.einsum("md,md->m", c, a0[veh])
    if feasible:
        d = base + rng.exponential(1.0, m) * np.abs(base).clip(0.1)
    else:
        d = base - rng.exponential(1.0, m) * 10.0  # pushes some rows apart
        # Force one surely infeasible vehicle: two opposite rows that cannot both hold.
        veh = np.concatenate([veh, [0, 0]])
        c = np.concatenate([c, [1.0, -1.0]]) if dim == 1 else np.concatenate([c, [[1.0, 0.0], [-1.0, 0.0]]])
        d = np.concatenate([d, [-1.0, -1.0]])
    return FilterProblem.build(a_nom, a_min, a_max, veh, c, d)


def assert_in_bounds_and_rows(problem, res, tol=ROW_TOL):
    assert np.all(np.isfinite(res.accel))
    assert np.all(res.accel >= problem.a_min) and np.all(res.accel <= problem.a_max)
    cnorm = np.abs(problem.row_c) if problem.dim == 1 else np.linalg.norm(problem.row_c, axis=1)
    ok = res.status[problem.row_vehicle] == FilterStatus.OPTIMAL
    viol = res.residual[ok] / np.maximum(cnorm[ok], 1.0)
    assert np.all(viol <= tol), viol.max()


OSQP = OsqpFilter()  # one instance: the test also exercises in-place updates and regrowth
PLANAR_INFEASIBLE_OSQP = OsqpFilter()


@settings(max_examples=120, deadline=None)
@given(batches(feasible=True))
def test_random_feasible_exact_and_osqp_agree_and_hold(problem):
    ex = ExactFilter().solve(problem)
    qp = OSQP.solve(problem)
    assert (ex.status == FilterStatus.OPTIMAL).all()
    assert (qp.status == FilterStatus.OPTIMAL).all(), qp.info
    np.testing.assert_allclose(qp.accel, ex.accel, atol=1e-6, rtol=0)
    assert_in_bounds_and_rows(problem, ex)
    assert_in_bounds_and_rows(problem, qp)
    # KKT of the closed form: a stays at a_nom unless a bound or a row holds it back.
    moved = np.abs(ex.accel - np.clip(problem.a_nom, problem.a_min, problem.a_max)) > 1e-9
    held = np.zeros(problem.n, bool)
    held[problem.row_vehicle[ex.active]] = True
    assert not np.any(moved & ~held)


def reference_policy(problem):
    """The module docstring's policy, one vehicle at a time in plain Python: (status, accel, kept)."""
    n, veh = problem.n, problem.row_vehicle.tolist()
    c, d = problem.row_c.tolist(), problem.row_d.tolist()
    status, accel, kept = [], [], [False] * problem.m
    for i in range(n):
        a_nom, a_min, a_max = (float(x[i]) for x in (problem.a_nom, problem.a_min, problem.a_max))
        rows = [k for k in range(problem.m) if veh[k] == i]
        ahead = [k for k in rows if c[k] > C_EPS]
        behind = [k for k in rows if c[k] < -C_EPS]
        flat = [k for k in rows if abs(c[k]) <= C_EPS]
        hi = min([a_max] + [d[k] / c[k] for k in ahead])
        lo = max([a_min] + [d[k] / c[k] for k in behind])
        if hi < a_min:
            status.append(FilterStatus.FALLBACK)
            accel.append(a_min)
            continue
        for k in ahead + [k for k in flat if d[k] >= 0]:
            kept[k] = True
        if lo <= hi:
            for k in behind:
                kept[k] = True
            accel.append(min(max(a_nom, lo), hi))
            ok = all(d[k] >= 0 for k in flat)
            status.append(FilterStatus.OPTIMAL if ok else FilterStatus.RELAXED)
        else:
            accel.append(min(max(a_nom, a_min), hi))
            status.append(FilterStatus.RELAXED)
    return np.array(status), np.array(accel), np.array(kept, dtype=bool)


@st.composite
def mixed_batches(draw):
    """Feasible and infeasible vehicles mixed: rows of both signs, c = 0 and |c| <= C_EPS rows, row
    magnitudes from 1e-6 to 1e6, binding points inside and outside the box, far-away rows (1e8)."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(1, 60))
    a_min = rng.uniform(-9, -0.5, n)
    a_max = rng.uniform(0.2, 4, n)
    a_nom = rng.uniform(-12, 8, n)
    counts = rng.integers(0, draw(st.integers(1, 10)) + 1, n)
    veh = np.repeat(np.arange(n), counts)
    rng.shuffle(veh)
    m = veh.size
    kind = rng.choice(6, m, p=[0.35, 0.35, 0.1, 0.08, 0.06, 0.06])
    sign = rng.choice([-1.0, 1.0], m)
    c = sign * 10.0 ** rng.uniform(-6, 6, m)
    c[kind == 3] = 0.0
    c[kind == 4] = sign[kind == 4] * 10.0 ** rng.uniform(-16, -12, np.count_nonzero(kind == 4))
    # Where each row binds (a = d / c): near a point inside the box of its vehicle (kind 0, feasible
    # as far as those rows go), anywhere in and well outside the box (kind 1), far away (kind 2).
    a0 = rng.uniform(a_min, a_max)[veh]
    feasible_vehicle = rng.random(n) < 0.3
    slack = rng.exponential(1.0, m)
    b = np.where(c > 0, a0 + slack, a0 - slack)
    b = np.where((kind == 1) & ~feasible_vehicle[veh], rng.uniform(-15, 10, m), b)
    b = np.where(kind == 2, sign * 1e8, b)
    d = c * b
    d[kind >= 3] = rng.choice([-1.0, 0.0, 1.0], np.count_nonzero(kind >= 3)) * 10.0 ** rng.uniform(-3, 3)
    d[(kind >= 3) & feasible_vehicle[veh]] = np.abs(d[(kind >= 3) & feasible_vehicle[veh]])
    return FilterProblem.build(a_nom, a_min, a_max, veh, c, d)


def accel_units_residual(problem, res):
    """Row residuals in m/s^2 (row units where the row has no control authority)."""
    cnorm = np.abs(problem.row_c)
    return np.where(cnorm > C_EPS, res.residual / np.where(cnorm > C_EPS, cnorm, 1.0), res.residual)


@settings(max_examples=200, deadline=None)
@given(mixed_batches())
def test_random_problems_both_backends_apply_one_policy(problem):
    """Feasible and infeasible batches: same status at every vehicle, accelerations within 1e-6, the
    kept rows hold to 1e-9, and both agree with a plain-Python reference of the policy."""
    ex = ExactFilter().solve(problem)
    qp = OSQP.solve(problem)
    ref_status, ref_accel, kept = reference_policy(problem)
    np.testing.assert_array_equal(ex.status, ref_status)
    np.testing.assert_array_equal(qp.status, ex.status)
    np.testing.assert_allclose(ex.accel, ref_accel, atol=1e-12, rtol=0)
    np.testing.assert_allclose(qp.accel, ex.accel, atol=1e-6, rtol=0)
    assert qp.info["osqp_replaced"] == 0, qp.info  # OSQP's own answer, not the closed form's
    assert (ex.n_relaxed, ex.n_fallback) == (qp.n_relaxed, qp.n_fallback)
    for res in (ex, qp):
        assert np.all(np.isfinite(res.accel))
        assert np.all(res.accel >= problem.a_min) and np.all(res.accel <= problem.a_max)
        viol = accel_units_residual(problem, res)
        assert np.all(viol[kept] <= ROW_TOL), viol[kept].max()
        # Every row of an OPTIMAL vehicle is kept; a vehicle with a broken row is flagged.
        assert kept[res.status[problem.row_vehicle] == FilterStatus.OPTIMAL].all()
        violated = np.zeros(problem.n, bool)
        violated[problem.row_vehicle[viol > ROW_TOL]] = True
        assert np.all(res.infeasible[violated])
        # FALLBACK is maximum braking, and only where the rows ahead cannot be met.
        fb = res.status == FilterStatus.FALLBACK
        assert np.all(res.accel[fb] == problem.a_min[fb])


@settings(max_examples=40, deadline=None)
@given(batches(feasible=False, dim=2))
def test_osqp_planar_infeasible_is_finite_in_bounds_and_flagged(problem):
    """2-D keeps the L1-slack policy: finite, in the box, every vehicle with a broken row flagged.

    Its own instance: warm started from infeasible planar batches, the penalty escalation of a later
    feasible planar batch can fail to converge and leave a vehicle RELAXED (a limit of the 2-D path).
    """
    res = PLANAR_INFEASIBLE_OSQP.solve(problem)
    assert np.all(np.isfinite(res.accel))
    assert np.all(res.accel >= problem.a_min) and np.all(res.accel <= problem.a_max)
    assert res.infeasible[0]
    cnorm = np.maximum(np.linalg.norm(problem.row_c, axis=1), 1.0)
    violated = np.zeros(problem.n, bool)
    violated[problem.row_vehicle[res.residual / cnorm > ROW_TOL]] = True
    assert np.all(res.infeasible[violated])


@settings(max_examples=40, deadline=None)
@given(batches(feasible=True, dim=2))
def test_osqp_planar_accelerations_hold_rows(problem):
    """The paper's 2-D double integrator: OSQP only; rows and box hold on feasible batches."""
    res = OSQP.solve(problem)
    assert res.accel.shape == problem.a_nom.shape
    assert (res.status == FilterStatus.OPTIMAL).all(), res.info
    assert_in_bounds_and_rows(problem, res)


def test_osqp_is_set_up_once_and_updated_in_place():
    flt = OsqpFilter(min_vehicles=64, min_rows_per_vehicle=8)
    rng = np.random.default_rng(0)
    for _ in range(20):
        n = int(rng.integers(1, 60))
        problem = FilterProblem.build(rng.uniform(-3, 3, n), -6.0, 2.0)
        flt.solve(problem)
    assert flt.setups == 1
    flt.solve(FilterProblem.build(np.zeros(200), -6.0, 2.0))
    assert flt.setups == 2  # grew once, by doubling
