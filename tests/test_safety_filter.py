"""The batched safety filter: named analytic cases, properties, both backends."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_pcbf.pcbf import pair_rows
from sumo_pcbf.safety_filter import (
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


@pytest.mark.parametrize("backend", BACKENDS)
def test_conflicting_rows_report_relaxed_or_fallback(backend):
    """A neighbour ahead demands a <= -1, one behind demands a >= +1: no a meets both."""
    problem = FilterProblem.build([0.0], [-6.0], [2.0], [0, 0], [1.0, -1.0], [-1.0, -1.0])
    res = backend().solve(problem)
    assert res.status[0] in (FilterStatus.RELAXED, FilterStatus.FALLBACK)
    assert res.infeasible[0] and res.slack[0] > 0
    assert np.isfinite(res.accel[0]) and -6.0 <= res.accel[0] <= 2.0


def test_exact_relaxes_rows_behind_keeps_rows_ahead():
    """Exact fallback order: the row ahead (a <= -1) is kept; the row behind is relaxed."""
    problem = FilterProblem.build([0.0], [-6.0], [2.0], [0, 0], [1.0, -1.0], [-1.0, -1.0])
    res = ExactFilter().solve(problem)
    assert res.status[0] == FilterStatus.RELAXED
    assert res.accel[0] == pytest.approx(-1.0)
    assert res.residual[0] <= 0 < res.residual[1]


@pytest.mark.parametrize("backend", BACKENDS)
def test_row_ahead_beyond_max_braking_falls_back_to_max_braking(backend):
    """A row ahead that needs a <= -10 with a_min = -6 cannot be met: maximum braking."""
    problem = FilterProblem.build([1.0], [-6.0], [2.0], [0], [1.0], [-10.0])
    res = backend().solve(problem)
    assert res.infeasible[0]
    assert res.accel[0] == pytest.approx(-6.0, abs=1e-7)
    if backend is ExactFilter:
        assert res.status[0] == FilterStatus.FALLBACK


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


@settings(max_examples=80, deadline=None)
@given(batches(feasible=False))
def test_random_infeasible_is_finite_in_bounds_and_flagged(problem):
    for res in (ExactFilter().solve(problem), OSQP.solve(problem)):
        assert np.all(np.isfinite(res.accel))
        assert np.all(res.accel >= problem.a_min) and np.all(res.accel <= problem.a_max)
        assert res.infeasible[0]
        # Every vehicle left with a violated row is flagged, never reported optimal.
        cnorm = np.maximum(np.abs(problem.row_c), 1.0)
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
