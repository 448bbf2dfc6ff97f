"""Stop rows (:mod:`sumo_pcbf.stops`) against step-by-step simulations of SUMO's two update rules.

The simulations are written from SUMO's update rules, not from the module's formulas:

- Euler (SUMO's default): ``v' = max(0, v + a dt)``, ``x += v' dt``.
- ballistic (``--step-method.ballistic``): ``v' = v + a dt``, ``x += (v + v') dt / 2``; when ``v'``
  would be negative the vehicle stops within the step, after ``v^2 / (2 |a|)``.

In both, the vehicle commands ``a`` for this step and brakes at ``b`` every step afterwards.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from sumo_pcbf.stops import can_stop, stop_accel_bound, stop_speed, uniform_stop_decel

SPEED = st.floats(0.0, 70.0, allow_nan=False)
DIST = st.floats(0.0, 300.0, allow_nan=False)
DECEL = st.floats(1.0, 9.0, allow_nan=False)
DT = st.floats(0.05, 0.5, allow_nan=False)
TOL_M = 1e-9  # [m] "before the point" holds to this


def euler_distance(v: float, a: float, b: float, dt: float) -> float:
    """Distance [m] under SUMO's Euler update: command ``a`` now, then brake at ``b`` until standing."""
    u = max(0.0, v + a * dt)
    x = u * dt
    while u > 0.0:
        u = max(0.0, u - b * dt)
        x += u * dt
    return x


def ballistic_distance(v: float, a: float, b: float, dt: float) -> float:
    """Distance [m] under SUMO's ballistic update: command ``a`` now, then brake at ``b``; a speed that
    would turn negative within a step stops the vehicle mid-step (``v^2 / (2 |a|)``)."""
    u = v + a * dt
    if u < 0.0:
        return v * v / (2.0 * -a)
    x = 0.5 * (v + u) * dt
    while u > 0.0:
        nxt = u - b * dt
        if nxt < 0.0:
            return x + u * u / (2.0 * b)
        x += 0.5 * (u + nxt) * dt
        u = nxt
    return x


# --- Named analytic cases --------------------------------------------------------------------------
def test_euler_stop_speed_closed_form():
    """b = 4, dt = 0.5: from u = 4 m/s (= 2 b dt) the Euler row needs u dt + u^2/(2b) = 2 + 2 = 4 m;
    so at d = 4 m the largest speed is 4 m/s; at d = 0 it is 0 (the vehicle must stand now)."""
    assert stop_speed(4.0, 4.0, 0.5) == pytest.approx(4.0, abs=1e-12)
    assert stop_speed(0.0, 4.0, 0.5) == pytest.approx(0.0, abs=1e-12)
    # Beyond the point (d < 0) counts as at it.
    assert stop_speed(-3.0, 4.0, 0.5) == pytest.approx(0.0, abs=1e-12)
    # The simulated stop from 4 m/s: 4*0.5 + 2*0.5 + 0 = 3 m, slack b dt^2 (M + f^2)/2 = 1 m (M = 2, f = 0).
    assert euler_distance(4.0, 0.0, 4.0, 0.5) == pytest.approx(3.0, abs=1e-12)


def test_ballistic_stop_speed_closed_form():
    """v = 4, b = 4, dt = 0.5, d = 2: (4 + u)/2 * 0.5 + u^2/8 = 2 is solved by u = 2 (1.5 + 0.5)."""
    assert stop_speed(2.0, 4.0, 0.5, ballistic=True, speed=4.0) == pytest.approx(2.0, abs=1e-12)
    a = stop_accel_bound(4.0, 2.0, 4.0, 0.5, ballistic=True)
    assert a == pytest.approx(-4.0, abs=1e-12)  # exactly braking at b: can stop, with nothing to spare
    assert bool(can_stop(4.0, 2.0, 4.0, 0.5, ballistic=True))
    assert not bool(can_stop(4.0, 1.9, 4.0, 0.5, ballistic=True))
    assert ballistic_distance(4.0, float(a), 4.0, 0.5) == pytest.approx(2.0, abs=1e-12)


def test_rows_broadcast_over_vehicles():
    """Arrays in, arrays out, element by element."""
    v = np.array([0.0, 10.0, 20.0])
    d = np.array([5.0, 50.0, 10.0])
    out = stop_accel_bound(v, d, 4.5, 0.1)
    assert out.shape == (3,)
    for k in range(3):
        assert out[k] == pytest.approx(float(stop_accel_bound(v[k], d[k], 4.5, 0.1)), abs=1e-12)
    assert can_stop(v, d, 4.5, 0.1).tolist() == [True, True, False]


# --- Euler -----------------------------------------------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT)
def test_euler_bound_stops_before_the_point(v, d, b, dt):
    """Commanding the row's bound (v + a dt clipped at 0) and braking at b afterwards never passes d."""
    a = float(stop_accel_bound(v, d, b, dt))
    assert euler_distance(v, a, b, dt) <= d + TOL_M


@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT)
def test_euler_slack_is_the_docstring_formula(v, d, b, dt):
    """The Euler row is conservative by exactly b dt^2 (M + f^2)/2 with u = (M + f) b dt: the bound is
    not needlessly tight or loose (a wrong root or a factor 2 would show here)."""
    a = float(stop_accel_bound(v, d, b, dt))
    u = max(0.0, v + a * dt)
    ratio = u / (b * dt)
    m = math.floor(ratio)
    f = ratio - m
    slack = b * dt * dt * (m + f * f) / 2.0
    assert euler_distance(v, a, b, dt) == pytest.approx(d - slack, abs=1e-7)


@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT)
def test_euler_can_stop_implies_braking_now_stops(v, d, b, dt):
    """When the row is feasible, braking at b from now on stops before d (Euler)."""
    if bool(can_stop(v, d, b, dt)):
        assert euler_distance(v, -b, b, dt) <= d + 1e-6


# --- Ballistic -------------------------------------------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT)
def test_ballistic_bound_is_exact_beyond_this_step(v, d, b, dt):
    """Where the vehicle cannot reach the point within this step even without braking (v dt <= 2 d,
    the quadratic has a root u >= 0), commanding the bound stops exactly at d: never beyond, and
    0.1 m/s^2 more already overshoots (the ballistic row is exact, as the module says)."""
    assume(v * dt <= 2.0 * d)
    a = float(stop_accel_bound(v, d, b, dt, ballistic=True))
    x = ballistic_distance(v, a, b, dt)
    assert x <= d + 1e-7
    assert x == pytest.approx(d, abs=1e-7)
    assert ballistic_distance(v, a + 0.1, b, dt) > d + 1e-6


@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT)
def test_ballistic_can_stop_iff_braking_now_stops_beyond_this_step(v, d, b, dt):
    """For v dt <= 2 d: the row is feasible exactly when braking at b from now on (v^2 / (2b)) stops
    before d."""
    assume(v * dt <= 2.0 * d)
    stop_m = v * v / (2.0 * b)
    assume(abs(stop_m - d) > 1e-6)
    assert bool(can_stop(v, d, b, dt, ballistic=True)) == (stop_m <= d)


@pytest.mark.parametrize(
    ("v", "d", "b", "dt"),
    [
        (0.4, 0.01, 4.5, 0.1),  # 1 cm before the line at 0.4 m/s: needs 1.8 cm at 4.5 m/s^2
        (0.4, 0.0, 4.5, 0.1),  # at the line, still moving
        (1.0, 0.05, 9.0, 0.2),
    ],
)
def test_ballistic_point_within_this_step(v, d, b, dt):
    """v dt > 2 d with v <= b dt: the point lies within the distance the step covers even when it ends
    standing (v dt / 2), and braking at b from now on needs v^2/(2b) > d: the vehicle cannot stop.
    Expected: can_stop is False, and the bound (which under the ballistic update may stop the vehicle
    mid-step: a = -v^2/(2d)) does not drive past d."""
    assert v * dt > 2.0 * d and v <= b * dt and v * v / (2.0 * b) > d
    a = float(stop_accel_bound(v, d, b, dt, ballistic=True))
    assert ballistic_distance(v, a, b, dt) <= d + TOL_M
    assert not bool(can_stop(v, d, b, dt, ballistic=True))


@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT)
@example(v=0.4, d=0.01, b=4.5, dt=0.1)  # a point within this step (see test_ballistic_point_within_this_step)
def test_ballistic_bound_with_the_command_clipped_at_standing(v, d, b, dt):
    """The brief's form: the command clipped so that v + a dt >= 0 (the step ends standing at worst).
    Then the distance of this step is at least v dt / 2, so the bound can keep d only if v dt <= 2 d;
    there it does."""
    a = max(float(stop_accel_bound(v, d, b, dt, ballistic=True)), -v / dt)
    x = ballistic_distance(v, a, b, dt)
    if v * dt <= 2.0 * d:
        assert x <= d + 1e-7
    else:
        assert x == pytest.approx(v * dt / 2.0, rel=1e-12)  # standing at the end of the step


# --- can_stop --------------------------------------------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT, ballistic=st.booleans())
def test_can_stop_agrees_with_the_bound(v, d, b, dt, ballistic):
    """can_stop is the feasibility of the row: bound >= -decel (away from ties)."""
    bound = float(stop_accel_bound(v, d, b, dt, ballistic))
    assume(abs(bound + b) > 1e-6)
    assert bool(can_stop(v, d, b, dt, ballistic)) == (bound >= -b)


@settings(max_examples=200, deadline=None)
@given(v=SPEED, d=DIST, b=DECEL, dt=DT, ballistic=st.booleans())
def test_bound_grows_with_distance(v, d, b, dt, ballistic):
    """A point further away never tightens the row."""
    near = float(stop_accel_bound(v, d, b, dt, ballistic))
    far = float(stop_accel_bound(v, d + 1.0, b, dt, ballistic))
    assert far >= near - 1e-12


# --- uniform_stop_decel ----------------------------------------------------------------------------
@settings(max_examples=200, deadline=None)
@given(v=st.floats(0.5, 70.0), d=st.floats(0.5, 300.0), dt=DT, ballistic=st.booleans())
def test_uniform_stop_decel_is_the_braking_whose_row_is_tight(v, d, dt, ballistic):
    """Braking at b = uniform_stop_decel from now on is exactly what the row allows at that b (the
    bound is -b), so it can stop, and 1 % less braking cannot; the simulated stop keeps the point
    (exactly so under the ballistic update, where the vehicle does not reach it within this step)."""
    b = float(uniform_stop_decel(v, d, dt, ballistic))
    assume(b > 1e-3)
    assert float(stop_accel_bound(v, d, b, dt, ballistic)) == pytest.approx(-b, rel=1e-9, abs=1e-9)
    assert bool(can_stop(v, d, b * (1.0 + 1e-9) + 1e-12, dt, ballistic))
    assert not bool(can_stop(v, d, 0.99 * b, dt, ballistic))
    if ballistic:
        assume(v * dt <= 2.0 * d)
        assert ballistic_distance(v, -b, b, dt) == pytest.approx(d, abs=1e-6)
    else:
        assert euler_distance(v, -b, b, dt) <= d + 1e-7


def test_uniform_stop_decel_named_case():
    """33.6 m/s, 108 m before the line, 0.4 s steps (Euler): b^2 dt^2 + 2 d b - v^2 = 0 gives
    b = (sqrt(108^2 + 13.44^2) - 108) / 0.16 = 5.2066 m/s^2 (v^2 / 2d = 5.2267 without the step)."""
    assert float(uniform_stop_decel(33.6, 108.0, 0.4)) == pytest.approx(5.20659, abs=1e-5)
    assert float(uniform_stop_decel(33.6, 108.0, 0.4, ballistic=True)) == pytest.approx(33.6**2 / 216.0)
