"""Benchmark of the SUMO-free core: P-CBF rows, the batched filter (exact, OSQP), the estimator.

Run: ``python benchmarks/bench_core.py [--sizes 10 100 1000 10000] [--repeat 20] [--json FILE]``
(the README's table: ``--json docs/bench/core.json``, then ``python docs/readme_figures.py``)

For N vehicles with 1-8 conflict rows each (uniformly drawn), it prints the median wall time per
vehicle-step [us] of: building the rows, the exact filter, the OSQP filter (set up once, updated in
place), and an estimator update with one established (observer, target) pair per vehicle fed an
exact binding sample: ``est.lrn`` while the pairs are still learning (the sample is rotated into the
fit), ``est.cnv`` once they converged (frozen estimates that the sample only monitors).
``|osqp-ex|`` is the largest difference between the two backends over all vehicles and
``stat!=`` the number of vehicles whose status differs (both apply one infeasibility policy, so it
should be 0; random rows make some vehicles infeasible, ``infeas.``). Timings are medians over
``--repeat`` steps after a warm-up; the machine is noisy, so compare figures from one run.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

from sumo_pcbf.estimator import EstimatorConfig, StyleEstimator
from sumo_pcbf.pcbf import kappa, pad_alphas, pair_rows
from sumo_pcbf.safety_filter import ExactFilter, FilterProblem, OsqpFilter


def make_step(n: int, rng: np.random.Generator, dt: float = 0.1):
    counts = rng.integers(1, 9, n)
    ego = np.repeat(np.arange(n), counts)
    m = ego.size
    x = np.stack([rng.uniform(0, 50 * n, n), rng.choice([-1.6, -4.8], n)], axis=1)
    speed = rng.uniform(10, 30, n)
    heading = np.tile([1.0, 0.0], (n, 1))
    # Neighbours 8-80 m ahead or behind, on the ego's lane or the next one, at similar speeds.
    gap = rng.uniform(8, 80, m) * rng.choice([-1.0, 1.0], m)
    nbr_x = x[ego] + np.stack([gap, rng.choice([0.0, 3.2], m)], axis=1)
    nbr_v = np.stack([speed[ego] + rng.normal(0, 2, m), np.zeros(m)], axis=1)
    alpha = pad_alphas([[0.3, 1e-7, 1e-15]] * n)
    return dict(
        x_i=x[ego], v_i=speed[ego, None] * heading[ego], heading_i=heading[ego],
        x_j=nbr_x, v_j=nbr_v, alpha_i=alpha[ego], r_safe=5.0, dt=dt,
    ), ego, counts  # fmt: skip


def median_us(fn, repeat: int) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times) * 1e6)


def bench(n: int, repeat: int, osqp_repeat: int, seed: int = 0) -> dict[str, float]:
    rng = np.random.default_rng(seed)
    row_args, ego, counts = make_step(n, rng)
    rows = pair_rows(**row_args)
    a_nom = rng.uniform(-1, 2, n)
    problem = FilterProblem.build(a_nom, -6.0, 2.5, ego, rows.c, rows.d)
    exact = ExactFilter()
    osqp_filter = OsqpFilter()

    # Estimator: one established pair per vehicle, fed one exact binding sample per step; once
    # with pairs still learning (the sample is rotated into the fit), once with converged pairs
    # (frozen estimates, the sample only monitors them).
    alpha = np.array([0.3, 1e-7, 1e-15])
    h_seed = rng.uniform(100, 2000, (8, n))
    h_step = rng.uniform(100, 2000, n)
    y_step = kappa(alpha, h_step)
    estimators = {}
    for name, updates in (("learning", 10**9), ("converged", 3)):
        est = StyleEstimator(EstimatorConfig(q=3, converge_updates=updates), capacity=n)
        slots = est.slots(np.arange(n), np.arange(n) + n)
        for h in h_seed:
            est.update(slots, h, kappa(alpha, h))
        assert est.established(slots).all()
        assert est.converged(slots).all() == (name == "converged")
        estimators[name] = (est, slots)

    out = {
        "rows_per_vehicle": float(counts.mean()),
        "rows": median_us(lambda: pair_rows(**row_args), repeat) / n,
        "exact": median_us(lambda: exact.solve(problem), repeat) / n,
        "est_learning": median_us(
            lambda: estimators["learning"][0].update(estimators["learning"][1], h_step, y_step),
            repeat,
        )
        / n,
        "est_converged": median_us(
            lambda: estimators["converged"][0].update(estimators["converged"][1], h_step, y_step),
            repeat,
        )
        / n,
        "osqp": median_us(lambda: osqp_filter.solve(problem), osqp_repeat) / n,
    }
    ex, qp = exact.solve(problem), osqp_filter.solve(problem)
    out["osqp_max_diff"] = float(np.max(np.abs(ex.accel - qp.accel), initial=0.0))
    out["status_mismatch"] = float(np.count_nonzero(ex.status != qp.status))
    out["infeasible_share"] = float(np.mean(ex.status != 0))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    parser.add_argument("--repeat", type=int, default=30)
    parser.add_argument("--osqp-repeat", type=int, default=5)
    parser.add_argument("--json", metavar="FILE", help="also write the figures to FILE (JSON)")
    args = parser.parse_args()
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    print("us per vehicle-step (median); rows: 1-8 per vehicle")
    header = (
        f"{'N':>6} {'rows/veh':>8} {'rows':>7} {'exact':>7} {'est.lrn':>8} {'est.cnv':>8} "
        f"{'ex+lrn':>7} {'ex+cnv':>7} {'osqp':>8} {'osqp/ex':>8} {'|osqp-ex|':>10} "
        f"{'stat!=':>6} {'infeas.':>8}"
    )
    print(header)
    results = []
    for n in args.sizes:
        r = bench(n, args.repeat, args.osqp_repeat)
        results.append({"n": n, **r})
        print(
            f"{n:>6} {r['rows_per_vehicle']:>8.2f} {r['rows']:>7.3f} {r['exact']:>7.3f} "
            f"{r['est_learning']:>8.3f} {r['est_converged']:>8.3f} "
            f"{r['exact'] + r['est_learning']:>7.3f} {r['exact'] + r['est_converged']:>7.3f} "
            f"{r['osqp']:>8.2f} {r['osqp'] / r['exact']:>8.0f} "
            f"{r['osqp_max_diff']:>10.1e} {r['status_mismatch']:>6.0f} {r['infeasible_share']:>8.1%}"
        )
    if args.json:
        machine = f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}"
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps({"machine": machine, "sizes": results}, indent=1) + "\n")


if __name__ == "__main__":
    main()
