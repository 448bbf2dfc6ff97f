"""Stop points: the kinematic row that keeps a vehicle able to stop before a point, free of SUMO.

A stop point is a place a controlled vehicle must not pass for now: a stop line on red (or on
yellow when it can still stop), a link that is closed because the vehicle has to yield, or the end
of a lane its route must leave. With ``d`` the distance from the front bumper to the point [m],
``v`` the speed now and ``u = v + a dt`` the speed after the step, the vehicle can still stop in
time, braking at ``b`` [m/s^2] from the next step on, if

    Euler update (SUMO's default, x += u dt):          u dt + u^2 / (2 b) <= d
    ballistic update (x += (v + u) dt / 2):   (v + u) dt / 2 + u^2 / (2 b) <= d

The Euler form is conservative for SUMO's discrete braking: braking at ``b`` per step from ``u``
covers ``dt * sum_m max(0, u - m b dt) <= u dt + u^2 / (2 b)`` (the difference is
``b dt^2 (M + f^2) / 2 >= 0`` with ``u = (M + f) b dt``); the ballistic form is exact. Solving for
the largest ``u`` gives one upper-bound row per stop point, ``a <= (u_max - v) / dt``. Under the
ballistic update a vehicle closer than ``v dt / 2`` can only stop within the step (SUMO then stops
it mid-step, covering ``v^2 / (2 |a|)``): the row is ``a <= -v^2 / (2 d)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

__all__ = ["can_stop", "stop_accel_bound", "stop_speed", "uniform_stop_decel"]


def stop_speed(
    dist: ArrayLike, decel: ArrayLike, dt: float, ballistic: bool = False, speed=0.0
) -> FloatArray:
    """Largest speed after the step [m/s] from which braking at ``decel`` stops within ``dist`` [m]."""
    d = np.maximum(np.asarray(dist, dtype=np.float64), 0.0)
    b = np.asarray(decel, dtype=np.float64)
    if ballistic:
        disc = 0.25 * (b * dt) ** 2 + 2.0 * b * d - b * np.asarray(speed, dtype=np.float64) * dt
        return np.maximum(-0.5 * b * dt + np.sqrt(np.maximum(disc, 0.0)), 0.0)
    return -b * dt + np.sqrt((b * dt) ** 2 + 2.0 * b * d)


def stop_accel_bound(
    speed: ArrayLike, dist: ArrayLike, decel: ArrayLike, dt: float, ballistic: bool = False
) -> FloatArray:
    """The row ``a <= (u_max - v) / dt`` [m/s^2] that keeps the stop point reachable (module docstring)."""
    v = np.asarray(speed, dtype=np.float64)
    bound = (stop_speed(dist, decel, dt, ballistic, v) - v) / dt
    if ballistic:
        # Closer than v dt / 2: only stopping within this step (covering v^2 / (2 |a|)) is left.
        d = np.maximum(np.asarray(dist, dtype=np.float64), 0.0)
        within = v * dt > 2.0 * d
        # Both branches are evaluated: at d = 0 (or a tiny d) the unused one divides by zero.
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            mid_step = np.where(d > 0, -(v * v) / (2.0 * d), np.where(v > 0, -np.inf, 0.0))
        bound = np.where(within, mid_step, bound)
    return bound


def can_stop(speed: ArrayLike, dist: ArrayLike, decel: ArrayLike, dt: float, ballistic: bool = False):
    """Whether braking at ``decel`` from now on still stops before the point (the row is feasible)."""
    return stop_accel_bound(speed, dist, decel, dt, ballistic) >= -np.asarray(decel, dtype=np.float64) - 1e-9


def uniform_stop_decel(speed: ArrayLike, dist: ArrayLike, dt: float, ballistic: bool = False) -> FloatArray:
    """The constant deceleration ``b`` [m/s^2], from this step on, that stops exactly at the point.

    With ``u = v - b dt`` the module's condition holds with equality: Euler
    ``b^2 dt^2 + 2 d b - v^2 = 0``, so ``b = (sqrt(d^2 + v^2 dt^2) - d) / dt^2``; ballistic
    ``b = v^2 / (2 d)``. Any larger ``b`` stops before the point (:func:`can_stop` holds for it).
    """
    v = np.asarray(speed, dtype=np.float64)
    d = np.maximum(np.asarray(dist, dtype=np.float64), 1e-9)
    if ballistic:
        return v * v / (2.0 * d)
    # d (sqrt(1 + x) - 1) / dt^2 with x = (v dt / d)^2, in the form that keeps its digits for small x.
    x = (v * dt / d) ** 2
    return d * x / (np.sqrt(1.0 + x) + 1.0) / (dt * dt)
