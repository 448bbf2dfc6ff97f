"""Checks that run inside the simulation loop, independent of the controller's own arrays.

- :class:`LoopInvariants` (an ``on_step`` callback): bounds, statuses, and the acceleration SUMO
  realised equals the one commanded.
- :class:`SumoSafetyCheck` (an ``on_sim_step`` callback): reads every vehicle from SUMO itself
  (``getPosition``, ``getAngle``, ``getLength``, ``getWidth``), checks every pair by brute force
  (O(n^2), no grid, nothing of :mod:`sumo_pcbf.audit`), and asserts forward invariance between
  controlled vehicles: a pair of two controlled vehicles in conflict with ``h >= 0`` never has
  ``h < 0`` one step later. It also counts what it saw, so a test can compare with the audit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sumo_pcbf.safety_filter import FilterStatus

H_TOL = 1e-9


class LoopInvariants:
    """Checks, at every step, what must hold inside the loop (an ``on_step`` callback)."""

    def __init__(self, dt: float = 0.1) -> None:
        self.dt = dt
        self.prev: dict[str, tuple[float, float]] = {}
        self.steps = 0
        self.cav_steps = 0
        self.checked_accel = 0
        self.controlled_ids: set[str] = set()
        self.records: list = []

    def __call__(self, rec) -> None:
        self.steps += 1
        ctrl = rec.controlled
        a = rec.a_command[ctrl]
        assert np.all(np.isfinite(a))
        # Bounds (the command may only be raised above a_min to keep the speed >= 0).
        assert np.all(a >= rec.a_min[ctrl] - 1e-12) and np.all(a <= rec.a_max[ctrl] + 1e-12)
        assert np.all(np.isin(rec.status[ctrl], [s.value for s in FilterStatus]))
        # The acceleration SUMO realised over the last step equals what the controller commanded
        # (in a yield zone SUMO's right of way may only slow it down).
        for vid, v, is_ctrl in zip(rec.ids, rec.speed, ctrl, strict=True):
            if vid in self.prev and is_ctrl:
                v0, a0, yielding = self.prev[vid]
                if np.isfinite(a0):
                    if yielding:
                        assert (v - v0) / self.dt <= a0 + 1e-6, vid
                    else:
                        assert (v - v0) / self.dt == pytest.approx(a0, abs=1e-6), vid
                    self.checked_accel += 1
        self.prev = {
            vid: (v, a, y)
            for vid, v, a, y in zip(rec.ids, rec.speed, rec.a_command, rec.yielding, strict=True)
        }
        self.cav_steps += int(ctrl.sum())
        self.controlled_ids.update(np.asarray(rec.ids, dtype=object)[ctrl].tolist())
        self.last = rec


class SumoSafetyCheck:
    """Brute-force all-pairs safety from SUMO's own state (an ``on_sim_step(sim, k)`` callback).

    ``controlled`` is a callable giving the set of controlled ids (e.g. from a LoopInvariants).
    Pairs are in conflict when their headings are within 60 degrees and their bodies overlap
    laterally (lateral centre offset < half the summed widths + 0.5 m), as the README defines.
    """

    def __init__(self, controlled, r_safe: float = 7.5, strict: bool = True) -> None:
        self.controlled = controlled
        self.r_safe = r_safe
        self.strict = strict
        self.prev_safe: set[tuple[str, str]] = set()
        self.unsafe_steps: list[int] = []  # per step: unsafe pairs with a controlled vehicle
        self.violations = 0
        self.min_h_controlled = math.inf
        self.pair_checks = 0

    def __call__(self, sim, k: int) -> None:
        V = sim.vehicle
        ids = list(V.getIDList())
        n = len(ids)
        ctrl_ids = self.controlled()
        ctrl = np.array([vid in ctrl_ids for vid in ids], dtype=bool)
        if n < 2:
            self.unsafe_steps.append(0)
            self.prev_safe = set()
            return
        front = np.array([V.getPosition(v) for v in ids], dtype=float)
        ang = np.radians(90.0 - np.array([V.getAngle(v) for v in ids], dtype=float))
        e = np.stack([np.cos(ang), np.sin(ang)], axis=1)
        length = np.array([V.getLength(v) for v in ids], dtype=float)
        width = np.array([V.getWidth(v) for v in ids], dtype=float)
        centre = front - 0.5 * length[:, None] * e
        i, j = np.triu_indices(n, 1)
        keep = ctrl[i] | ctrl[j]
        i, j = i[keep], j[keep]
        same_way = np.einsum("pk,pk->p", e[i], e[j]) > 0.5
        mean = e[i] + e[j]
        mean /= np.maximum(np.linalg.norm(mean, axis=1), 1e-12)[:, None]
        dx = centre[j] - centre[i]
        lateral = np.abs(mean[:, 0] * dx[:, 1] - mean[:, 1] * dx[:, 0])
        conflict = same_way & (lateral < 0.5 * (width[i] + width[j]) + 0.5)
        r = self.r_safe + np.maximum(0.0, 0.5 * (length[i] + length[j]) - 5.0)
        h = np.einsum("pk,pk->p", dx, dx) - r * r
        self.pair_checks += int(i.size)
        both = conflict & ctrl[i] & ctrl[j]
        if np.any(both):
            self.min_h_controlled = min(self.min_h_controlled, float(h[both].min()))
        unsafe = conflict & (h < -H_TOL)
        self.unsafe_steps.append(int(np.count_nonzero(unsafe)))
        now_safe = set()
        for p in np.flatnonzero(both).tolist():
            key = (ids[i[p]], ids[j[p]]) if ids[i[p]] < ids[j[p]] else (ids[j[p]], ids[i[p]])
            if h[p] >= -H_TOL:
                now_safe.add(key)
            elif key in self.prev_safe:
                self.violations += 1
                if self.strict:
                    raise AssertionError(
                        f"step {k}: controlled pair {key} left the safe set: h = {h[p]:.6g} m^2 "
                        f"(distance {math.sqrt(h[p] + r[p] ** 2):.4f} m < r {r[p]:.3f} m)"
                    )
        self.prev_safe = now_safe


class Checks:
    """Both checks at once: ``run(..., on_step=checks.on_step, on_sim_step=checks.on_sim_step)``."""

    def __init__(self, dt: float = 0.1, r_safe: float = 7.5, strict: bool = True) -> None:
        self.loop = LoopInvariants(dt)
        self.sumo = SumoSafetyCheck(lambda: self._current, r_safe, strict)
        self._current: set[str] = set()
        self.audit_unsafe: list[int] = []

    def on_step(self, rec) -> None:
        self.loop(rec)
        # The audit counts designated vehicles (the same ones a "sumo" run reports on).
        self._current = set(np.asarray(rec.ids, dtype=object)[rec.designated].tolist())
        self.audit_unsafe.append(int(rec.audit_i.size))

    def on_sim_step(self, sim, k: int) -> None:
        self.sumo(sim, k)

    def kwargs(self) -> dict:
        return {"on_step": self.on_step, "on_sim_step": self.on_sim_step}
