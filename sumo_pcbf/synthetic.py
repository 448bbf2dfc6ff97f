"""A SUMO-free point-mass world of P-CBF vehicles, for tests, benchmarks and estimator studies.

Each vehicle moves along a fixed unit heading ``e`` with a scalar speed ``v >= 0`` [m/s]; a controlled
vehicle runs the batched P-CBF filter against its conflict partners, the others follow a scripted
acceleration. The update is SUMO's default (Euler) rule, so the filter's one-step prediction is exact:

    v(t+1) = max(v(t) + a(t) dt, 0),      x(t+1) = x(t) + v(t+1) e dt.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .pcbf import pair_rows
from .safety_filter import ExactFilter, FilterProblem

FloatArray = NDArray[np.float64]

__all__ = ["Trace", "cruise_nominal", "following_scenario", "simulate"]


def cruise_nominal(
    speed: FloatArray, desired: FloatArray, gain: float, a_min: FloatArray, a_max: FloatArray
) -> FloatArray:
    """The nominal controller: ``a = clip(gain (v_des - v), a_min, a_max)`` [m/s^2]."""
    return np.clip(gain * (desired - speed), a_min, a_max)


@dataclass(frozen=True)
class Trace:
    """A finished rollout; index ``t`` is the step, ``n`` the vehicle, ``p`` the pair."""

    dt: float
    x: FloatArray  # (T+1, N, 2) [m]
    speed: FloatArray  # (T+1, N) [m/s]
    heading: FloatArray  # (N, 2)
    accel: FloatArray  # (T, N) realised acceleration (v(t+1) - v(t)) / dt [m/s^2]
    status: NDArray[np.int8]  # (T, N) filter status (0 for scripted vehicles)
    active: NDArray[np.bool_]  # (T, P) pair row binding at step t
    h: FloatArray  # (T+1, P) barrier of each pair [m^2]

    def velocity(self) -> FloatArray:
        """(T+1, N, 2) velocity vectors [m/s]."""
        return self.speed[..., None] * self.heading[None]


def simulate(
    x0: ArrayLike,
    heading: ArrayLike,
    speed0: ArrayLike,
    alpha: ArrayLike,
    controlled: ArrayLike,
    pairs: ArrayLike,
    steps: int,
    dt: float,
    r_safe: float,
    a_min: ArrayLike,
    a_max: ArrayLike,
    desired_speed: ArrayLike,
    gain: float = 0.5,
    scripted: Callable[[int, FloatArray], FloatArray] | None = None,
) -> Trace:
    """Roll out ``steps`` steps.

    ``pairs`` (P, 2) lists (ego, neighbour) conflict pairs; a pair constrains its ego only if the
    ego is ``controlled``. ``alpha`` (N, q) are the vehicles' styles. ``scripted(t, speed)`` returns
    the accelerations of all vehicles at step ``t``; only the uncontrolled entries are used (default:
    the nominal cruise controller).
    """
    x = np.array(x0, dtype=np.float64)
    e = np.asarray(heading, dtype=np.float64)
    e = e / np.linalg.norm(e, axis=1, keepdims=True)
    v = np.array(speed0, dtype=np.float64)
    alpha = np.atleast_2d(np.asarray(alpha, dtype=np.float64))
    ctrl = np.asarray(controlled, dtype=bool)
    pairs = np.asarray(pairs, dtype=np.intp).reshape(-1, 2)
    a_min = np.broadcast_to(np.asarray(a_min, dtype=np.float64), v.shape)
    a_max = np.broadcast_to(np.asarray(a_max, dtype=np.float64), v.shape)
    desired = np.broadcast_to(np.asarray(desired_speed, dtype=np.float64), v.shape)
    n = v.size
    ego, nbr = pairs[:, 0], pairs[:, 1]
    row_pairs = ctrl[ego]
    filt = ExactFilter()

    xs, vs = [x.copy()], [v.copy()]
    accels, statuses, actives = [], [], []
    for t in range(steps):
        nominal = cruise_nominal(v, desired, gain, a_min, a_max)
        a = nominal if scripted is None else np.asarray(scripted(t, v), dtype=np.float64)
        a = np.where(ctrl, nominal, a)
        status = np.zeros(n, dtype=np.int8)
        active = np.zeros(len(pairs), dtype=bool)
        if np.any(ctrl):
            ci = np.flatnonzero(ctrl)
            local = np.full(n, -1)
            local[ci] = np.arange(ci.size)
            rp = np.flatnonzero(row_pairs)
            ei, ej = ego[rp], nbr[rp]
            rows = pair_rows(
                x[ei],
                (v[ei, None] * e[ei]),
                e[ei],
                x[ej],
                (v[ej, None] * e[ej]),
                alpha[ei],
                r_safe,
                dt,
            )
            prob = FilterProblem.build(nominal[ci], a_min[ci], a_max[ci], local[ei], rows.c, rows.d)
            res = filt.solve(prob)
            a = a.copy()
            a[ci] = res.accel
            status[ci] = res.status
            active[rp] = res.active
        v_next = np.maximum(v + a * dt, 0.0)
        accels.append((v_next - v) / dt)
        x = x + v_next[:, None] * e * dt
        v = v_next
        xs.append(x.copy())
        vs.append(v.copy())
        statuses.append(status)
        actives.append(active)
    X = np.stack(xs)
    dxp = X[:, ego] - X[:, nbr]
    h = np.einsum("tpk,tpk->tp", dxp, dxp) - r_safe**2
    return Trace(
        dt=dt,
        x=X,
        speed=np.stack(vs),
        heading=e,
        accel=np.stack(accels),
        status=np.stack(statuses),
        active=np.stack(actives) if actives else np.zeros((0, len(pairs)), bool),
        h=h,
    )


def following_scenario(
    alpha_follower: ArrayLike,
    dt: float = 0.1,
    steps: int = 600,
    r_safe: float = 5.0,
    a_min: float = -5.0,
    a_max: float = 2.5,
) -> Trace:
    """A P-CBF follower (vehicle 0, style ``alpha_follower``) catching up with a scripted leader.

    The follower starts 150 m behind at 30 m/s and wants 33 m/s; the leader drives at 15 m/s,
    brakes at -5.5 m/s^2 for 0.4 s at t = 25 s (harder than the follower can: it saturates), and
    speeds up at +1 m/s^2 for t in [35, 40) s (the follower's row goes slack again). So the trace
    has free driving, binding phases and saturation: every kind of sample an estimator meets.
    """
    alpha_f = np.atleast_1d(np.asarray(alpha_follower, dtype=np.float64))
    alpha = np.zeros((2, alpha_f.size))
    alpha[0] = alpha_f
    alpha[1, 0] = 1.0

    def leader(t: int, speed: FloatArray) -> FloatArray:
        a = np.zeros(2)
        if 25.0 <= t * dt < 25.4:
            a[1] = -5.5
        if 35.0 <= t * dt < 40.0:
            a[1] = 1.0
        return a

    return simulate(
        x0=[[-150.0, 0.0], [0.0, 0.0]],
        heading=[[1.0, 0.0], [1.0, 0.0]],
        speed0=[30.0, 15.0],
        alpha=alpha,
        controlled=[True, False],
        pairs=[[0, 1]],
        steps=steps,
        dt=dt,
        r_safe=r_safe,
        a_min=[a_min, -9.0],
        a_max=[a_max, 3.0],
        desired_speed=[33.0, 15.0],
        scripted=leader,
    )


def observed_samples(
    trace: Trace,
    target: int,
    partner: int,
    r_safe: float,
    a_limits: tuple[float, float],
    position_noise_m: float = 0.0,
    speed_noise_mps: float = 0.0,
    dropout: float = 0.0,
    smoothing_steps: int = 0,
    seed: int = 0,
    noise_sigmas: float = 3.0,
    saturation_tol: float = 1e-3,
):
    """Yield ``(step, StyleSamples, unusable)`` for an observer watching ``target`` against ``partner``.

    The observer sees the target through noisy messages (as :mod:`sumo_pcbf.observation`: position
    errors per axis, speed errors, lost messages) and the partner as the target saw it (exactly,
    in this world), and gates samples as the co-simulation does
    (:func:`~sumo_pcbf.estimator.unusable_samples`; with speed noise the gate's acceleration is the
    slope of its message speeds around the step, :func:`~sumo_pcbf.observation.gate_offsets`).
    """
    from .estimator import style_samples, unusable_samples
    from .observation import gate_offsets, gate_slope_se, gate_slopes

    rng = np.random.default_rng(seed)
    steps = trace.accel.shape[0]
    x = trace.x[:, target] + rng.normal(0.0, 1.0, (steps + 1, 2)) * position_noise_m
    v = trace.speed[:, target] + rng.normal(0.0, 1.0, steps + 1) * speed_noise_mps
    lost = rng.random(steps + 1) < dropout
    v = np.where(lost, np.nan, v)
    e = trace.heading[[target]]
    vel = trace.velocity()
    d = smoothing_steps if speed_noise_mps > 0 else 0
    offsets = gate_offsets(d)
    se = gate_slope_se(speed_noise_mps, offsets, trace.dt)
    lo, hi = a_limits
    for t in range(d, steps - d - 1):
        a_step = np.array([(v[t + 1] - v[t]) / trace.dt])
        if not np.isfinite(a_step[0]) or lost[t]:
            continue
        s = style_samples(
            x[[t]],
            v[[t], None] * e,
            e,
            a_step,
            trace.x[t, [partner]],
            vel[t, [partner]],
            r_safe,
            trace.dt,
            position_noise_m,
            speed_noise_mps,
        )
        a_smooth = gate_slopes(v[t + offsets], offsets, trace.dt)[None] if d else None
        unusable = unusable_samples(
            a_step, v[[t + 1]], s.h, 0.0, lo, hi, saturation_tol, noise_sigmas, a_smooth, se, speed_noise_mps
        )
        yield t, s, unusable | ~np.isfinite(s.y)
