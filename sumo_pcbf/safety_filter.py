"""The batched P-CBF safety filter: one call per step for all controlled vehicles.

For every vehicle ``i`` the filter solves

    minimise   ||a_i - a_nom,i||^2
    subject to a_min,i <= a_i <= a_max,i                    (element-wise)
               c_k . a_i <= d_k     for every row k of vehicle i

where ``a_i`` is a scalar longitudinal acceleration [m/s^2] (``dim == 1``, the SUMO case) or a 2-D
acceleration (``dim == 2``, the paper's double integrator). The vehicles are independent, so the batch is
one block-diagonal problem.

Backends
--------
``exact`` (default, ``dim == 1`` only)
    The closed-form solution of the one-variable QP, vectorised in numpy. Rows with ``c_k > 0`` (the
    neighbour lies ahead along the ego's heading) are upper bounds ``a <= d_k / c_k``, rows with
    ``c_k < 0`` lower bounds; ``lo = max(a_min, lower bounds)``, ``hi = min(a_max, upper bounds)`` and
    ``a* = clip(a_nom, lo, hi)`` whenever ``lo <= hi``.
``osqp``
    OSQP on one block-diagonal problem for all vehicles, set up once and updated in place each step
    (it is set up again only when the batch outgrows its capacity). Every row is normalised to
    acceleration units and carries a slack ``s_k >= 0`` with an exact (L1) penalty ``rho * s_k``; when
    the rows are feasible and ``rho`` exceeds the multipliers the slack is zero and the answer is that
    of the hard QP (tolerances 1e-10 with polishing: it matches ``exact`` to 1e-6 and better). For
    ``dim == 1`` it is given only the rows the policy below keeps, so it solves the same problem.

What happens when the rows cannot all be met
--------------------------------------------
No backend ever returns a non-finite or out-of-bounds acceleration, and every vehicle gets a status.
For ``dim == 1`` both backends apply ONE policy and ONE classification (same status at every vehicle,
same acceleration to solver accuracy). With ``eps = C_EPS`` the rows of vehicle ``i`` split into

    A_i = {k : c_k >  eps}    rows *ahead*:  met by braking,       c_k a <= d_k  <=>  a <= d_k / c_k
    B_i = {k : c_k < -eps}    rows *behind*: met by accelerating,  c_k a <= d_k  <=>  a >= d_k / c_k
    Z_i = {k : |c_k| <= eps}  rows the ego cannot influence: taken as c_k = 0, so they hold for
                              every a when d_k >= 0 and for none when d_k < 0

The sign of ``c`` is the "ahead" test: a P-CBF row has ``c_k = 2 dt (x_j - x_i) . e_i`` (see
``pcbf.pair_rows``), positive exactly when neighbour ``j`` (or a standing obstacle) lies ahead along
the ego's heading, so no separate flag is needed (and a flag that disagreed with the sign of ``c`` would
ask to keep a row that braking cannot meet). With

    hi_i = min(a_max,i, min_{k in A_i} d_k / c_k),    lo_i = max(a_min,i, max_{k in B_i} d_k / c_k)

the policy is, in this order of precedence:

``FALLBACK``  ``hi_i < a_min,i`` (the rows ahead cannot be met even at maximum braking), or the
              vehicle's input is broken (non-finite ``a_nom``, non-finite ``c_k`` or NaN ``d_k``):
              ``a_i = fallback_i``, by default ``a_min,i`` -- maximum braking, the acceleration closest
              to meeting the rows ahead. No row is kept.
``OPTIMAL``   ``lo_i <= hi_i`` and every row of ``Z_i`` has ``d_k >= 0``: ``a_i = clip(a_nom,i, lo_i,
              hi_i)``, the exact solution of the QP. Every row is kept.
``RELAXED``   otherwise:
              (a) ``lo_i > hi_i >= a_min,i``: the rows *behind* are dropped and the rows ahead kept,
              ``a_i = clip(a_nom,i, a_min,i, hi_i)`` -- the QP with the rows of ``A_i`` and ``Z_i``
              only (not "as close to the followers as possible": a dropped row has no say). In a
              cooperative batch the follower holds the same pair as a row ahead, which it keeps.
              (b) ``lo_i <= hi_i`` but some row of ``Z_i`` has ``d_k < 0`` (no acceleration changes
              it): that row is ignored, every other row kept, ``a_i = clip(a_nom,i, lo_i, hi_i)``.

A kept row holds at the answer (to rounding; the OSQP backend post-checks it to ``row_tol``); a dropped
row shows in ``residual`` and ``slack``. ``exact`` evaluates this in closed form; ``osqp`` computes the
same classification from the same closed-form bounds, gives OSQP only the kept rows (feasible by
construction, so the slacks stay at zero), takes the statuses from the classification and the
fallbacks from the policy; should OSQP fail or break a kept row by more than ``row_tol``, that
vehicle gets the closed-form answer instead, counted in ``info["osqp_replaced"]``.

For ``dim == 2`` (``osqp`` only) there is no ahead/behind split: OSQP takes the least total
normalised violation (L1 slack) and the vehicle is ``RELAXED`` where slack was used, ``FALLBACK`` (the
box-clipped ``fallback``) where a row is broken without slack, the input is broken or the solver fails.

``slack`` is the largest row residual ``max(c . a - d, 0)`` of each vehicle, in the rows' own units
(for P-CBF rows, m^2/s: how much the condition ``hdot + kappa(h) >= 0`` is violated by).
"""

from __future__ import annotations

import contextlib
import os
import sys
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._numpy import clip, count_nonzero, full

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = [
    "ACTIVE_TOL",
    "C_EPS",
    "ExactFilter",
    "FilterProblem",
    "FilterResult",
    "FilterStatus",
    "OsqpFilter",
    "SafetyFilter",
    "make_filter",
]

C_EPS = 1e-12
"""[row units per m/s^2] a row coefficient at or below this is treated as zero (no control authority)."""

ACTIVE_TOL = 1e-9
"""[m/s^2] a row is *active* when the answer lies within this distance of its bound."""

INTERVENTION_TOL = 1e-9
"""[m/s^2] the filter *intervened* when it moved the (box-clipped) nominal by more than this."""


class FilterStatus(IntEnum):
    """Per-vehicle outcome of a filter step."""

    OPTIMAL = 0
    RELAXED = 1
    FALLBACK = 2


# Plain ints for the hot path (an IntEnum member lookup is slow in Python 3.11).
_OPTIMAL, _RELAXED, _FALLBACK = (int(k) for k in FilterStatus)


@dataclass(frozen=True)
class FilterProblem:
    """One step's batch: ``n`` vehicles, ``m`` rows, acceleration dimension ``dim``.

    Attributes
    ----------
    a_nom, a_min, a_max : (n,) or (n, dim) nominal acceleration and bounds [m/s^2].
    row_vehicle : (m,) index of the vehicle each row belongs to.
    row_c : (m,) or (m, dim) row coefficients ``c_k``.
    row_d : (m,) right-hand sides ``d_k``.
    fallback : optional (n,) or (n, dim) acceleration used on ``FALLBACK``; default ``a_min`` for
        ``dim == 1`` (maximum braking) and the box-clipped zero vector for ``dim == 2``.
    """

    a_nom: FloatArray
    a_min: FloatArray
    a_max: FloatArray
    row_vehicle: IntArray
    row_c: FloatArray
    row_d: FloatArray
    fallback: FloatArray | None = None

    @classmethod
    def build(
        cls,
        a_nom: ArrayLike,
        a_min: ArrayLike,
        a_max: ArrayLike,
        row_vehicle: ArrayLike = (),
        row_c: ArrayLike = (),
        row_d: ArrayLike = (),
        fallback: ArrayLike | None = None,
    ) -> FilterProblem:
        """Convert and check shapes (scalars broadcast over vehicles); raise ``ValueError`` if wrong."""
        a_nom = np.asarray(a_nom, dtype=np.float64)
        if a_nom.ndim not in (1, 2):
            raise ValueError(f"a_nom must have shape (n,) or (n, dim), got {a_nom.shape}")
        a_min = np.broadcast_to(np.asarray(a_min, dtype=np.float64), a_nom.shape).copy()
        a_max = np.broadcast_to(np.asarray(a_max, dtype=np.float64), a_nom.shape).copy()
        if np.any(a_min > a_max):
            k = int(np.flatnonzero((a_min > a_max).reshape(len(a_nom), -1).any(axis=1))[0])
            raise ValueError(f"a_min > a_max for vehicle {k}")
        if not (np.all(np.isfinite(a_min)) and np.all(np.isfinite(a_max))):
            raise ValueError("acceleration bounds must be finite")
        row_vehicle = np.asarray(row_vehicle, dtype=np.intp).reshape(-1)
        m = row_vehicle.size
        row_c = np.asarray(row_c, dtype=np.float64).reshape((m, *a_nom.shape[1:]))
        row_d = np.asarray(row_d, dtype=np.float64).reshape(m)
        if m and (row_vehicle.min() < 0 or row_vehicle.max() >= len(a_nom)):
            raise ValueError("row_vehicle holds an index outside [0, n)")
        fb = None
        if fallback is not None:
            fb = np.broadcast_to(np.asarray(fallback, dtype=np.float64), a_nom.shape).copy()
        return cls(a_nom, a_min, a_max, row_vehicle, row_c, row_d, fb)

    @property
    def n(self) -> int:
        """Number of vehicles."""
        return int(self.a_nom.shape[0])

    @property
    def m(self) -> int:
        """Number of rows."""
        return int(self.row_vehicle.size)

    @property
    def dim(self) -> int:
        """Dimension of each vehicle's acceleration (1: longitudinal, 2: planar)."""
        return 1 if self.a_nom.ndim == 1 else int(self.a_nom.shape[1])

    def fallback_accel(self) -> FloatArray:
        """The acceleration each vehicle gets on ``FALLBACK`` (always inside the bounds)."""
        if self.fallback is not None:
            return np.clip(self.fallback, self.a_min, self.a_max)
        if self.dim == 1:
            return self.a_min.copy()
        return np.clip(np.zeros_like(self.a_nom), self.a_min, self.a_max)


@dataclass(frozen=True)
class FilterResult:
    """The safe accelerations of one step, with per-vehicle and per-row diagnostics."""

    accel: FloatArray  # (n,) or (n, dim) [m/s^2], always finite and inside the bounds
    status: NDArray[np.int8]  # (n,) FilterStatus values
    intervened: BoolArray  # (n,) the filter moved the box-clipped nominal
    active: BoolArray  # (m,) row is binding (or violated) at the answer
    slack: FloatArray  # (n,) largest row residual max(c.a - d, 0) [row units]
    residual: FloatArray  # (m,) c.a - d [row units]; <= 0 means the row holds
    backend: str
    info: dict[str, float] = field(default_factory=dict)

    @property
    def n_relaxed(self) -> int:
        """Vehicles whose rows were relaxed this step."""
        return int(count_nonzero(self.status == _RELAXED))

    @property
    def n_fallback(self) -> int:
        """Vehicles that fell back this step."""
        return int(count_nonzero(self.status == _FALLBACK))

    @property
    def infeasible(self) -> BoolArray:
        """Vehicles whose constraints could not all be met (RELAXED or FALLBACK)."""
        return self.status != _OPTIMAL


class SafetyFilter(Protocol):
    """Anything that turns a :class:`FilterProblem` into a :class:`FilterResult`."""

    name: str

    def solve(self, problem: FilterProblem) -> FilterResult: ...


def _row_dot(row_c: FloatArray, a_rows: FloatArray) -> FloatArray:
    return row_c * a_rows if row_c.ndim == 1 else np.einsum("md,md->m", row_c, a_rows)


def _diagnose(
    problem: FilterProblem,
    accel: FloatArray,
    status: NDArray[np.int8],
    backend: str,
    info: dict[str, float] | None = None,
) -> FilterResult:
    """Residuals, active rows, slack and intervention flags of an answer (shared by all backends)."""
    veh = problem.row_vehicle
    residual = _row_dot(problem.row_c, accel[veh]) - problem.row_d
    cnorm = np.abs(problem.row_c) if problem.dim == 1 else np.linalg.norm(problem.row_c, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        active = np.where(cnorm > C_EPS, residual / cnorm >= -ACTIVE_TOL, residual > 0)
    slack = np.zeros(problem.n)
    if problem.m:
        # A NaN row (broken input) has unknown slack: report it as infinite.
        np.maximum.at(slack, veh, np.where(np.isnan(residual), np.inf, np.maximum(residual, 0.0)))
    box_nominal = clip(problem.a_nom, problem.a_min, problem.a_max)
    moved = np.abs(accel - box_nominal)
    if problem.dim > 1:
        moved = moved.max(axis=1)
    intervened = ~(moved <= INTERVENTION_TOL)  # NaN nominal counts as an intervention
    return FilterResult(accel, status, intervened, active, slack, residual, backend, info or {})


@dataclass(frozen=True)
class _Policy1D:
    """The infeasibility policy of the module docstring, evaluated in closed form (``dim == 1``)."""

    accel: FloatArray  # (n,) the policy's answer, inside the bounds
    status: NDArray[np.int8]  # (n,) FilterStatus values
    kept: BoolArray  # (m,) rows the answer must meet
    fallback: BoolArray  # (n,) vehicles on FALLBACK


def _policy_1d(problem: FilterProblem) -> _Policy1D:
    """Classify every vehicle and compute its answer: O(n + m) numpy work, no Python loop."""
    n, m = problem.n, problem.m
    a_nom = problem.a_nom.reshape(n)
    a_min = problem.a_min.reshape(n)
    a_max = problem.a_max.reshape(n)
    veh, c, d = problem.row_vehicle, problem.row_c.reshape(m), problem.row_d
    ahead = c > C_EPS  # upper bounds a <= d/c: met by braking
    behind = c < -C_EPS  # lower bounds a >= d/c: met by accelerating
    flat = ~(ahead | behind)  # no control authority (also NaN c: broken below)
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = d / c
    hi_rows = full(n, np.inf)
    lo_rows = full(n, -np.inf)
    np.minimum.at(hi_rows, veh[ahead], bound[ahead])
    np.maximum.at(lo_rows, veh[behind], bound[behind])
    flat_ok = flat & (d >= 0)
    flat_unmet = np.zeros(n, dtype=bool)
    flat_unmet[veh[flat & ~flat_ok]] = True
    broken = np.zeros(n, dtype=bool)
    broken[veh[~(np.isfinite(c) & ~np.isnan(d))]] = True
    broken |= ~np.isfinite(a_nom)

    lo = np.maximum(a_min, lo_rows)
    hi = np.minimum(a_max, hi_rows)
    fallback = ~(hi >= a_min) | broken  # the rows ahead cannot be met within the bounds
    feasible = (lo <= hi) & ~fallback  # every row ahead and behind can be met
    status = full(n, _RELAXED, dtype=np.int8)
    status[feasible & ~flat_unmet] = _OPTIMAL
    status[fallback] = _FALLBACK
    # OPTIMAL and RELAXED (b): clip to [lo, hi]; RELAXED (a): drop the rows behind, clip to [a_min, hi].
    floor = np.where(feasible, lo, a_min)
    with np.errstate(invalid="ignore"):
        accel = clip(a_nom, floor, np.maximum(floor, hi))
    if count_nonzero(fallback):
        accel = np.where(fallback, problem.fallback_accel().reshape(n), accel)
    # Keep the box exactly even where the fallback or a bound came from rounding.
    accel = clip(accel, a_min, a_max)
    kept = ~fallback[veh] & (ahead | (behind & feasible[veh]) | flat_ok)
    return _Policy1D(accel, status, kept, fallback)


class ExactFilter:
    """Closed-form batched solver of the one-variable QP and its policy (see the module docstring)."""

    name = "exact"

    def solve(self, problem: FilterProblem) -> FilterResult:
        """Solve every vehicle's QP at once: O(n + m) numpy work, no Python loop over vehicles."""
        if problem.dim != 1:
            raise ValueError("the exact backend solves 1-D accelerations only; use backend='osqp'")
        policy = _policy_1d(problem)
        accel = policy.accel.reshape(problem.a_nom.shape)
        return _diagnose(problem, accel, policy.status, self.name)


@contextlib.contextmanager
def _quiet_stdout():
    """Silence C-level stdout: OSQP's polishing can print even with ``verbose=False``."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    sys.stdout.flush()
    saved = os.dup(fd)
    with open(os.devnull, "wb") as devnull:
        os.dup2(devnull.fileno(), fd)
    try:
        yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


class OsqpFilter:
    """OSQP backend: one block-diagonal QP with slacks, set up once and updated each step.

    Layout (``N`` vehicle slots, ``R`` row slots per vehicle, ``D = dim``)::

        x = [a (N*D), s (N*R)]
        min  sum (a - a_nom)^2 + rho * sum s
        s.t. cn_k . a_i - s_k <= dn_k        (row k of vehicle i, normalised by ||c_k||)
             a_min <= a <= a_max
             s >= 0

    The sparsity pattern depends only on ``(N, R, D)``; a step writes new values with
    ``update(q, l, u, Ax)``. Unused slots get zero coefficients and an infinite upper bound.

    Parameters
    ----------
    eps : OSQP ``eps_abs`` and ``eps_rel``. The default 1e-3 would leave rows violated by up to
        0.03 m/s^2; 1e-10 with polishing does not.
    max_iter : OSQP iteration limit.
    rho_factor : the L1 penalty is ``rho = rho_factor * (1 + 2 max|a|)``, above the largest possible
        multiplier of a normalised 1-D row (``2 |a - a_nom|``).
    row_tol : [m/s^2] post-check tolerance; an answer violating a kept row by more is replaced (1-D:
        by the policy's closed-form answer, status unchanged; 2-D: by ``fallback_accel``, FALLBACK).
    """

    name = "osqp"

    def __init__(
        self,
        eps: float = 1e-10,
        max_iter: int = 20000,
        rho_factor: float = 10.0,
        row_tol: float = 1e-9,
        min_vehicles: int = 8,
        min_rows_per_vehicle: int = 2,
    ) -> None:
        self.eps = eps
        self.max_iter = max_iter
        self.rho_factor = rho_factor
        self.row_tol = row_tol
        self._cap = (min_vehicles, min_rows_per_vehicle, 0)
        self._solver = None
        self._shape: tuple[int, int, int] | None = None
        self.setups = 0  # how many times the problem was (re)built: a diagnostic for users

    # -- structure ---------------------------------------------------------------------------
    def _setup(self, n_cap: int, r_cap: int, dim: int) -> None:
        import osqp
        import scipy.sparse as sp

        n_a, n_s = n_cap * dim, n_cap * r_cap
        n_rows = n_s
        # Columns of a_{i,d}: the R CBF rows of vehicle i, then its box row.
        # Columns of s_{i,k}: its CBF row (-1), then its slack row (+1).
        rows_a = np.arange(n_cap)[:, None, None] * r_cap + np.arange(r_cap)[None, None, :]
        rows_a = np.broadcast_to(rows_a, (n_cap, dim, r_cap))
        box_rows = n_rows + np.arange(n_a).reshape(n_cap, dim, 1)
        a_idx = np.concatenate([rows_a, box_rows], axis=2).reshape(n_a, r_cap + 1)
        s_idx = np.stack([np.arange(n_s), n_rows + n_a + np.arange(n_s)], axis=1)
        indices = np.concatenate([a_idx.ravel(), s_idx.ravel()])
        indptr = np.concatenate(
            [np.arange(n_a + 1) * (r_cap + 1), n_a * (r_cap + 1) + np.arange(1, n_s + 1) * 2]
        )
        data = np.zeros(indices.size)
        data.reshape(-1)[n_a * (r_cap + 1) :: 2] = -1.0  # -s in the CBF row
        data.reshape(-1)[n_a * (r_cap + 1) + 1 :: 2] = 1.0  # s >= 0 row
        # Box-row coefficients are 1.
        a_block = data[: n_a * (r_cap + 1)].reshape(n_a, r_cap + 1)
        a_block[:, r_cap] = 1.0
        # OSQP equilibrates the matrix it is set up with, once: set it up with unit-norm rows like
        # the normalised ones every step writes (zeros here would leave the scaling wrong for good).
        a_block[:, :r_cap] = 1.0 / np.sqrt(dim)
        n_con = n_rows + n_a + n_s
        A = sp.csc_matrix((data, indices, indptr), shape=(n_con, n_a + n_s))
        P = sp.csc_matrix(
            (
                full(n_a, 2.0),
                np.arange(n_a),
                np.concatenate([np.arange(n_a + 1), full(n_s, n_a)]),
            ),
            shape=(n_a + n_s, n_a + n_s),
        )
        self._data = data.copy()
        self._a_block_len = n_a * (r_cap + 1)
        self._q = np.zeros(n_a + n_s)
        self._l = np.zeros(n_con)
        self._u = np.zeros(n_con)
        self._l[:n_rows] = -np.inf
        self._u[:n_rows] = np.inf
        self._l[n_rows + n_a :] = 0.0
        self._u[n_rows + n_a :] = np.inf
        self._l[n_rows : n_rows + n_a] = -1.0
        self._u[n_rows : n_rows + n_a] = 1.0
        solver = osqp.OSQP()
        with _quiet_stdout():
            # OSQP's update writes into the matrix object given to setup: hand it a copy.
            solver.setup(
                P,
                self._q.copy(),
                A.copy(),
                self._l.copy(),
                self._u.copy(),
                verbose=False,
                eps_abs=self.eps,
                eps_rel=self.eps,
                eps_prim_inf=1e-12,
                eps_dual_inf=1e-12,
                max_iter=self.max_iter,
                polishing=True,
                polish_refine_iter=10,
                warm_starting=True,
            )
        self._solver = solver
        self._shape = (n_cap, r_cap, dim)
        self.setups += 1

    def _ensure_capacity(self, n: int, r_max: int, dim: int) -> None:
        n_cap, r_cap, _ = self._shape or (*self._cap[:2], dim)
        if self._shape is not None and self._shape[2] == dim and n <= n_cap and r_max <= r_cap:
            return
        while n_cap < n:
            n_cap *= 2
        while r_cap < r_max:
            r_cap *= 2
        self._setup(max(n_cap, 1), max(r_cap, 1), dim)

    # -- solve -------------------------------------------------------------------------------
    def solve(self, problem: FilterProblem) -> FilterResult:
        """Solve the batch with OSQP; status checked on every solve and rows post-checked.

        ``dim == 1``: the module's policy classifies the vehicles first; OSQP gets the kept rows only.
        """
        n, m, dim = problem.n, problem.m, problem.dim
        veh = problem.row_vehicle
        counts = np.bincount(veh, minlength=n) if m else np.zeros(n, dtype=np.intp)
        self._ensure_capacity(n, int(counts.max()) if n else 0, dim)
        n_cap, r_cap, _ = self._shape
        n_a, n_rows = n_cap * dim, n_cap * r_cap

        a_nom = problem.a_nom.reshape(n, dim)
        a_min = problem.a_min.reshape(n, dim)
        a_max = problem.a_max.reshape(n, dim)
        finite_nom = np.where(np.isfinite(a_nom), a_nom, np.clip(0.0, a_min, a_max))
        c = problem.row_c.reshape(m, dim)
        d = problem.row_d
        good_row = np.all(np.isfinite(c), axis=1) & ~np.isnan(d)
        cnorm = np.linalg.norm(c, axis=1)
        live = good_row & (cnorm > C_EPS)
        # 1-D: the shared policy decides statuses and which rows hold; OSQP solves with those only.
        # 2-D: every row, a c = 0 row with d < 0 included (its slack makes the vehicle RELAXED).
        policy = _policy_1d(problem) if dim == 1 else None
        given = live if policy is None else live & policy.kept
        scale = np.where(live, cnorm, 1.0)
        cn = np.where(given[:, None], c / scale[:, None], 0.0)
        dn = np.where(given if policy is not None else good_row, d / scale, np.inf)

        # Slot of each row: k-th row of its vehicle (rows need not be sorted).
        order = np.argsort(veh, kind="stable")
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]]) if n else np.zeros(0, np.intp)
        slot_k = np.empty(m, dtype=np.intp)
        slot_k[order] = np.arange(m) - np.repeat(starts, counts)
        slot = veh * r_cap + slot_k

        scale_a = float(
            np.max(np.abs(np.concatenate([finite_nom.ravel(), a_min.ravel(), a_max.ravel(), [0.0]])))
        )
        rho = self.rho_factor * (1.0 + 2.0 * scale_a)
        q = self._q
        q[:] = 0.0
        q[: n * dim] = -2.0 * finite_nom.ravel()
        q[n_a:] = rho
        u = self._u
        lo = self._l
        u[:n_rows] = np.inf
        u[slot] = dn
        lo[n_rows : n_rows + n * dim] = a_min.ravel()
        u[n_rows : n_rows + n * dim] = a_max.ravel()
        lo[n_rows + n * dim : n_rows + n_a] = -1.0  # unused vehicle slots: any small box
        u[n_rows + n * dim : n_rows + n_a] = 1.0
        a_block = self._data[: self._a_block_len].reshape(n_cap, dim, r_cap + 1)
        a_block[:, :, :r_cap] = 0.0
        a_block[veh, :, slot_k] = cn

        import osqp

        with _quiet_stdout():
            self._solver.update(q=q, l=lo, u=u, Ax=self._data)
            res = self._solver.solve(raise_error=False)
            if res.info.status_val != osqp.SolverStatus.OSQP_SOLVED:
                # The solver's state (warm start, adapted step size) from a very different
                # earlier step can stall ADMM: set the problem up afresh and solve once more.
                data = self._data.copy()
                self._setup(n_cap, r_cap, dim)
                self._data[:] = data
                self._solver.update(q=q, l=lo, u=u, Ax=self._data)
                self._solver.update_settings(max_iter=10 * self.max_iter)
                res = self._solver.solve(raise_error=False)
                self._solver.update_settings(max_iter=self.max_iter)
            x = np.array(res.x, dtype=np.float64)  # a copy: a later solve may reuse the buffer
            # Escalate when a solve used slack: the L1 penalty may have been below a multiplier
            # (near-parallel planar rows can have large ones). A 10x penalty, warm started, up to
            # three times; a solve that then fails to converge is dropped for the last good one.
            # In 1-D the rows given are feasible by construction, so any slack there escalates;
            # slack on a c = 0 row (2-D) does not: no penalty can lower it.
            for _ in range(3):
                if res.info.status_val != osqp.SolverStatus.OSQP_SOLVED:
                    break
                if not np.any(given & (x[n_a:][slot] > self.row_tol)):
                    break
                q[n_a:] = rho * 10.0
                self._solver.update(q=q)
                again = self._solver.solve(raise_error=False)
                if again.info.status_val != osqp.SolverStatus.OSQP_SOLVED:
                    break
                res, rho, x = again, rho * 10.0, np.array(again.x, dtype=np.float64)

        solved = res.info.status_val == osqp.SolverStatus.OSQP_SOLVED
        raw = x[: n * dim].reshape(n, dim) if solved else full((n, dim), np.nan)
        finite = np.all(np.isfinite(raw), axis=1)
        accel = np.clip(np.where(np.isfinite(raw), raw, 0.0), a_min, a_max)
        info = {
            "osqp_status": float(res.info.status_val),
            "osqp_iter": float(res.info.iter),
            "osqp_polish": float(res.info.status_polish),
            "rho": rho,
        }
        if policy is not None:
            accel = accel.reshape(n)
            status = policy.status
            # Post-check the kept rows in acceleration units; a vehicle whose OSQP answer breaks one
            # (or that OSQP did not solve) gets the closed form. FALLBACK vehicles get the fallback.
            with np.errstate(invalid="ignore"):
                viol = (c[:, 0] * accel[veh] - d) / scale
            bad = ~finite
            bad[veh[given & ~(viol <= self.row_tol)]] = True
            bad &= ~policy.fallback
            accel = np.where(bad | policy.fallback, policy.accel, accel)
            info["osqp_replaced"] = float(count_nonzero(bad))
            return _diagnose(problem, accel.reshape(problem.a_nom.shape), status, self.name, info)

        status = full(n, _OPTIMAL, dtype=np.int8)
        result = _diagnose(problem, accel, status, self.name)
        # Post-check in acceleration units: which rows are violated, and was that the slack's doing?
        with np.errstate(divide="ignore", invalid="ignore"):
            viol = np.where(live, result.residual / scale, np.where(good_row, result.residual, np.inf))
        violated = np.zeros(n, dtype=bool)
        violated[veh[viol > self.row_tol]] = True
        slack_used = np.zeros(n, dtype=bool)
        if solved:
            s = x[n_a:][slot]
            slack_used[veh[s > self.row_tol]] = True
        broken = np.zeros(n, dtype=bool)
        broken[veh[~good_row]] = True
        broken |= ~np.all(np.isfinite(a_nom), axis=1)
        relaxed = violated & slack_used & ~broken
        fail = (violated & ~slack_used) | broken | (not solved) | ~finite
        status[relaxed] = _RELAXED
        if np.any(fail):
            accel = np.where(fail[:, None], problem.fallback_accel(), accel)
            status[fail] = _FALLBACK
        return _diagnose(problem, accel, status, self.name, info)


def make_filter(backend: Literal["exact", "osqp"] = "exact", **options: float) -> SafetyFilter:
    """Create a filter backend by name (``"exact"`` or ``"osqp"``)."""
    if backend == "exact":
        if options:
            raise ValueError(f"the exact backend takes no options, got {sorted(options)}")
        return ExactFilter()
    if backend == "osqp":
        return OsqpFilter(**options)
    raise ValueError(f"unknown filter backend {backend!r}; expected 'exact' or 'osqp'")
