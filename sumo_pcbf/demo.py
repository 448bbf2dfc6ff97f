"""A SUMO-free demonstration of the filter and the estimator on a car-following scenario.

A P-CBF follower catches up with a leader that brakes hard once (see
:func:`sumo_pcbf.synthetic.following_scenario`); an observer estimates the follower's style online.
The figures printed are the ones every run of this project reports: minimum barrier and distance,
safe-set violations, infeasible filter steps, interventions, and the style estimate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .estimator import EstimatorConfig, StyleEstimator, style_samples
from .synthetic import following_scenario

__all__ = ["DemoResult", "run_demo"]


@dataclass(frozen=True)
class DemoResult:
    """Figures of one demo run."""

    steps: int
    dt_s: float
    r_safe_m: float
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
            f"P-CBF follower behind a braking leader: {self.steps} steps of {self.dt_s} s,"
            f" R_safe = {self.r_safe_m} m",
            f"  min distance         {self.min_distance_m:9.3f} m  (min h = {self.min_h_m2:.3f} m^2)",
            f"  safe-set violations  {self.safe_set_violations:9d}  (steps with h < 0)",
            f"  infeasible steps     {self.infeasible_steps:9d}  (relaxed or fallback)",
            f"  interventions        {self.interventions:9d}",
            f"  follower's alpha     true [{', '.join(f'{a:.6g}' for a in self.alpha_true)}]",
            f"  estimated online     [{est}] from {self.estimate_samples} samples,"
            f" converged: {self.estimate_converged}",
        ]


def run_demo(alpha: tuple[float, ...] = (0.3, 1e-7, 1e-15), dt: float = 0.1) -> DemoResult:
    """Run the scenario and estimate the follower's style (see the module docstring)."""
    r_safe, a_min, a_max = 5.0, -5.0, 2.5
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
