"""The paper's four experiments in SUMO: ``sumo-pcbf paper [--out DIR] [--only NAME]``.

Lyu, Luo, Dolan, "Adaptive Safe Merging Control for Heterogeneous Autonomous Vehicles using
Parametric Control Barrier Functions". Every run is a real SUMO co-simulation
(:func:`sumo_pcbf.runner.run`) of a scenario in ``scenarios/paper/`` on the paper's single-lane zipper
merge (``networks/merge_1lane.net.xml``) at the paper's 0.01 s step:

``prediction`` (experiment 1, ``prediction.toml``)
    A main-road P-CBF car (the *target*) yields to two very aggressive ramp cars; an observer behind
    it estimates its ``alpha`` online. 30 trials with random styles (:func:`prediction_styles`),
    including ``gamma h`` alone and ``h^3`` alone, up to ``q = 3``. Per trial: the RMSE of the final
    estimate (paper units) and the steps to convergence: the steps at which the target's row binds
    with its acceleration inside its bounds (the samples the regression can use) up to the first
    converged estimate, and every step since the first such one.
``classic`` (experiment 2, ``two_car.toml``)
    Ego on the main road, merger on the ramp with ``kappa = 0.2 h``; the ego uses the classic CBF
    ``gamma h`` for a range of ``gamma``, and ``gamma h^3`` (the order) both normalised to the same
    strength at the reference gap and literally in SI units.
``weighting`` (experiment 3, ``two_car.toml``)
    The ego uses ``H = [h, h^3]`` with weights ``(1 - w, w)`` summing to 1, swept from all on ``h``
    to all on ``h^3``; the basis is normalised at the reference gap (:func:`weighted_alpha`), and the
    literal SI-unit weighting is run for comparison.
``loop`` (experiment 4, ``in_the_loop.toml``)
    The ego watches the merger catch up with a slow SUMO-driven car, estimates its style and answers
    it by the adaptive rule, then merges with it; against the same run with the estimator off (the
    ego stays conservative). The ego's start is also varied to show how robust the result is.

Normalised weights. ``h = d^2 - R^2`` is in m^2, so ``h^3`` is ``h^2`` times larger than ``h``
(6.4e5 at a 30 m gap): weights ``(1 - w, w)`` in SI units put every ``w > 1e-6`` on the cubic term.
The experiments therefore weight the basis normalised at the scenario's reference gap
(``adaptive.reference_gap_m`` = 30 m, ``h_ref = 800 m^2``):
``kappa(h) = gamma0 h_ref [(1 - w) (h/h_ref) + w (h/h_ref)^3]``, i.e.
``alpha = [gamma0 (1 - w), gamma0 w / h_ref^2]``. Every such style has the same
``kappa(h_ref) = gamma0 h_ref``, the yardstick of :class:`sumo_pcbf.adaptive.StyleTable`.

Every run records its safety (SUMO collisions, ``h`` of every conflict pair with a controlled ego,
infeasible filter steps); :func:`run_paper` writes ``paper.json`` (every figure), ``report.md`` and the
PNG figures (:mod:`sumo_pcbf.experiments.paper_report`). Runs are independent SUMO processes, two at a
time by default (libsumo allows one simulation per process).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = [  # the suite's public names (re-exported from the modules that define them)
    "BAND_PP",
    "EXPERIMENTS",
    "LOOP_EGO_POS_M",
    "LOOP_RANDOM_STARTS",
    "LOOP_SPEED_MPS",
    "PAPER",
    "QUICK_TRIALS",
    "add_paper_arguments",
    "loop_starts",
    "paper_command",
    "prediction_styles",
    "reduction_verdict",
    "run_paper",
    "scenario_path",
    "weighted_alpha",
]

from .paper_claims import (
    evaluate_claims,
    reduction_verdict,
)
from .paper_experiments import (
    BAND_PP,
    CLASSIC_GAMMAS,
    CLASSIC_RAW_GAMMAS,
    EXPERIMENTS,
    LOOP_EGO_POS_M,
    LOOP_RANDOM_STARTS,
    LOOP_SPEED_MPS,
    PAPER,
    QUICK_TRIALS,
    RAW_WEIGHTS,
    WEIGHTS,
    experiment_classic,
    experiment_loop,
    experiment_prediction,
    experiment_weighting,
    loop_starts,
    prediction_styles,
    weighted_alpha,
)
from .paper_runner import (
    scenario_path,
    shared_workers,
)


def _noise(results: dict[str, Any], quick: bool, workers: int, progress: bool) -> dict[str, Any]:
    from .paper_noise import HEADLINE_LEVEL, experiment_noise

    zero = results.get("prediction", {}).get("trials")
    if quick:
        return experiment_noise(
            zero, workers, progress, [(0.0, 0.0), HEADLINE_LEVEL], QUICK_TRIALS, QUICK_TRIALS
        )
    return experiment_noise(zero, workers, progress)


def _workers(workers: int | None) -> int:
    if workers is not None:
        return max(1, int(workers))
    return max(1, min(2, os.cpu_count() or 1))


def run_paper(
    out_dir: Path,
    only: str | None = None,
    progress: bool = False,
    *,
    workers: int | None = None,
    quick: bool = False,
    figures: bool = True,
) -> dict[str, Any]:
    """Run the paper's experiments and write ``paper.json``, ``report.md`` and the figures.

    ``only``: one of :data:`EXPERIMENTS` (default: all). ``workers``: SUMO processes at a time
    (default: up to 2). ``quick``: the fast subset the tests use (3 prediction trials, the ends of
    each sweep, the main in-the-loop pair). ``figures``: write the PNGs (needs matplotlib). Returns
    what ``paper.json`` holds.
    """
    if only is not None and only not in EXPERIMENTS:
        raise ValueError(f"only must be one of {', '.join(EXPERIMENTS)}, got {only!r}")
    if figures:
        try:  # fail before the runs, not after them
            import matplotlib  # noqa: F401
        except ImportError:
            from ..errors import SumoPcbfError

            raise SumoPcbfError(
                'the figures need matplotlib: pip install "sumo-pcbf[plot]" (or pass --no-figures)'
            ) from None
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n = _workers(workers)
    wall0 = time.perf_counter()
    chosen = [only] if only else list(EXPERIMENTS)
    results: dict[str, Any] = {}
    runners: dict[str, Callable[[], dict[str, Any]]] = {
        "prediction": lambda: experiment_prediction(
            QUICK_TRIALS if quick else None, workers=n, progress=progress
        ),
        "classic": lambda: experiment_classic(
            (0.15, 0.5) if quick else CLASSIC_GAMMAS, () if quick else CLASSIC_RAW_GAMMAS, n, progress
        ),
        "weighting": lambda: experiment_weighting(
            (0.0, 0.3, 1.0) if quick else WEIGHTS, () if quick else RAW_WEIGHTS, n, progress
        ),
        "loop": lambda: (
            experiment_loop(2, (), n, progress, pairwise=1)
            if quick
            else experiment_loop(workers=n, progress=progress)
        ),
        "noise": lambda: _noise(results, quick, n, progress),
    }
    with shared_workers(n):
        for name in chosen:
            if progress:
                print(f"sumo-pcbf paper: {name}", file=sys.stderr, flush=True)
            results[name] = runners[name]()
    from .. import __version__
    from ..sumo.session import SUMO_VERSION

    doc = {
        "paper": PAPER,
        "package_version": __version__,
        "sumo_version": SUMO_VERSION,
        "quick": quick,
        "workers": n,
        "experiments": chosen,
        **results,
        "claims": evaluate_claims(results),
        "wall_time_s": time.perf_counter() - wall0,
    }
    (out / "paper.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    from .paper_report import write_figures, write_report

    doc["figures"] = write_figures(doc, out) if figures else []
    write_report(doc, out)
    (out / "paper.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    return doc


# ---------------------------------------------------------------------------------------------
# Command line (wired into ``sumo-pcbf paper`` by sumo_pcbf.cli)
# ---------------------------------------------------------------------------------------------
def add_paper_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments of ``sumo-pcbf paper``."""
    parser.add_argument(
        "--out", metavar="DIR", default="runs/paper", help="output folder (default: runs/paper)"
    )
    parser.add_argument("--only", choices=EXPERIMENTS, default=None, help="run one experiment only")
    parser.add_argument("--workers", type=int, default=None, help="SUMO processes at a time (default: 2)")
    parser.add_argument("--no-figures", action="store_true", help="skip the PNG figures (no matplotlib)")


def paper_command(args: argparse.Namespace) -> int:
    """``sumo-pcbf paper``: run, write DIR/paper.json, report.md and figures, print the claims."""
    out = Path(args.out)
    doc = run_paper(
        out,
        only=args.only,
        progress=sys.stderr.isatty(),
        workers=getattr(args, "workers", None),
        figures=not getattr(args, "no_figures", False),
    )
    for c in doc["claims"]:
        mark = {True: "holds", False: "DIFFERS", None: "-"}[c["holds"]]
        print(f"  [{mark}] {c['claim']}: paper {c['paper']}; ours {c['ours']}")
    print(f"  {doc['wall_time_s']:.0f} s; report in {out / 'report.md'}")
    return 0


if __name__ == "__main__":  # python -m sumo_pcbf.experiments.paper [--out DIR] [--only NAME]
    _parser = argparse.ArgumentParser(prog="python -m sumo_pcbf.experiments.paper")
    add_paper_arguments(_parser)
    sys.exit(paper_command(_parser.parse_args()))
