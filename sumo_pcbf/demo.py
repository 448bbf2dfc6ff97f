"""A SUMO-free demonstration of the filter and the estimator on a car-following scenario.

A P-CBF follower catches up with a leader that brakes at -5.5 m/s^2 once (see
:func:`sumo_pcbf.synthetic.following_scenario`); an observer estimates the follower's style online.
It runs twice: with a follower that can brake at -9 m/s^2 (it stays in the safe set) and with one
limited to -5 m/s^2, less than the leader's braking: the barrier ``h = d^2 - R_safe^2`` does not know
braking limits, so the follower's rows become infeasible and it leaves the safe set. The figures
printed are the ones every run of this project reports: minimum barrier and distance, safe-set
violations, infeasible filter steps, interventions, and the style estimate.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass

import numpy as np

from .estimator import EstimatorConfig, StyleEstimator, style_samples
from .synthetic import following_scenario

__all__ = ["DemoResult", "demo_lines", "run_demo"]


@dataclass(frozen=True)
class DemoResult:
    """Figures of one demo run."""

    steps: int
    dt_s: float
    r_safe_m: float
    a_min_mps2: float
    min_h_m2: float
    min_distance_m: float
    safe_set_violations: int
    infeasible_steps: int
    interventions: int
    alpha_true: list[float]
    alpha_estimated: list[float]
    estimate_samples: int
    estimate_converged: bool

    def lines(self) -> list[str]:
        """A short human summary."""
        est = ", ".join(f"{a:.6g}" for a in self.alpha_estimated)
        return [
            f"P-CBF follower (braking down to {self.a_min_mps2:g} m/s^2) behind a leader braking at "
            f"{LEADER_BRAKING_MPS2:g} m/s^2: {self.steps} steps of {self.dt_s} s, R_safe = {self.r_safe_m} m",
            f"  min distance         {self.min_distance_m:9.3f} m  (min h = {self.min_h_m2:.3f} m^2)",
            f"  safe-set violations  {self.safe_set_violations:9d}  (steps with h < 0)",
            f"  infeasible steps     {self.infeasible_steps:9d}  (relaxed or fallback)",
            f"  interventions        {self.interventions:9d}",
            f"  follower's alpha     true [{', '.join(f'{a:.6g}' for a in self.alpha_true)}]",
            f"  estimated online     [{est}] from {self.estimate_samples} samples,"
            f" converged: {self.estimate_converged}",
        ]


LEADER_BRAKING_MPS2 = -5.5  # the scripted leader's hard braking (synthetic.following_scenario)


def run_demo(
    alpha: tuple[float, ...] = (0.3, 1e-7, 1e-15), dt: float = 0.1, a_min: float = -5.0
) -> DemoResult:
    """Run the scenario with a follower that brakes down to ``a_min`` [m/s^2] and estimate its style."""
    r_safe, a_max = 5.0, 2.5
    trace = following_scenario(alpha, dt=dt, r_safe=r_safe, a_min=a_min, a_max=a_max)
    steps = trace.accel.shape[0]
    vel = trace.velocity()
    est = StyleEstimator(EstimatorConfig(q=len(alpha)))
    slot = est.slots([1], [0])
    for t in range(steps):
        s = style_samples(
            trace.x[t, [0]], vel[t, [0]], trace.heading[[0]], trace.accel[t, [0]],
            trace.x[t, [1]], vel[t, [1]], r_safe, dt,
        )  # fmt: skip
        est.update(slot, s.h, s.y, est.saturated(trace.accel[t, [0]], a_min, a_max), s.scale)
    h = trace.h[:, 0]
    return DemoResult(
        steps=steps,
        dt_s=dt,
        r_safe_m=r_safe,
        a_min_mps2=a_min,
        min_h_m2=float(h.min()),
        min_distance_m=float(np.sqrt(max(h.min() + r_safe**2, 0.0))),
        safe_set_violations=int(np.count_nonzero(h < 0)),
        infeasible_steps=int(np.count_nonzero(trace.status != 0)),
        interventions=int(np.count_nonzero(trace.active)),
        alpha_true=[float(a) for a in alpha],
        alpha_estimated=[float(a) for a in est.alpha(slot)[0]],
        estimate_samples=int(est.samples_used(slot)[0]),
        estimate_converged=bool(est.converged(slot)[0]),
    )


def demo_lines(dt: float = 0.1) -> list[str]:
    """``sumo-pcbf demo``: the safe case, the unsafe one, and why they differ (from their figures)."""
    able, limited = run_demo(dt=dt, a_min=-9.0), run_demo(dt=dt, a_min=-5.0)
    lines = [*able.lines(), "", *limited.lines(), ""]
    if able.safe_set_violations == 0 and limited.safe_set_violations > 0:
        lines.append(
            f"The first follower can brake harder than the leader and never leaves the safe set. The "
            f"second cannot: the barrier h = d^2 - R_safe^2 ignores braking limits, so when the leader "
            f"brakes at {LEADER_BRAKING_MPS2:g} m/s^2 the second follower's row asks for more braking "
            f"than its {limited.a_min_mps2:g} m/s^2 ({limited.infeasible_steps} infeasible steps), and "
            f"h falls to {limited.min_h_m2:.3f} m^2 ({limited.safe_set_violations} steps with h < 0). "
            "In SUMO the nominal controller keeps a braking-distance gap for this reason."
        )
    else:
        lines.append(
            f"Safe-set violations: {able.safe_set_violations} with braking down to {able.a_min_mps2:g} "
            f"m/s^2, {limited.safe_set_violations} with braking down to {limited.a_min_mps2:g} m/s^2."
        )
    return [*lines[:-1], *textwrap.wrap(lines[-1], 100)]
