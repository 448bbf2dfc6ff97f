"""The ``sumo-pcbf`` command line: parse, call, print. No logic lives here.

Exit codes: 0 success; 1 the simulation (or the sweep machinery) failed (outputs written so far stay
on disk); 2 a bad scenario, sweep file or arguments (one line on stderr, no traceback); 3 a finished run
missed a ``--require``; 130 / 143 a run stopped by SIGINT / SIGTERM (its outputs completed, ``"status":
"interrupted"``) or an interrupted sweep.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence
from pathlib import Path

from . import __version__
from .errors import ScenarioError, SimulationError, SumoPcbfError, Terminated

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_REQUIREMENT = 0, 1, 2, 3


def _error(message: str) -> None:
    # One line, always: SUMO's own messages can carry line breaks.
    print("sumo-pcbf: error: " + " ".join(message.split()), file=sys.stderr)


def _demo(args: argparse.Namespace) -> int:
    from .demo import demo_lines

    print("\n".join(demo_lines(dt=args.dt)))
    return EXIT_OK


def _paper(args: argparse.Namespace) -> int:
    from .experiments.paper import paper_command

    return paper_command(args)


def _sweep(args: argparse.Namespace) -> int:
    from .experiments.sweep import sweep_command

    return sweep_command(args)


def _report(args: argparse.Namespace) -> int:
    from .experiments.study_report import report_command

    return report_command(args)


def _init(args: argparse.Namespace) -> int:
    from .scenario import init_folder

    for line in init_folder(Path(args.dir), force=args.force):
        print(line)
    return EXIT_OK


def _network(args: argparse.Namespace) -> int:
    from .sumo.networks import network_command

    return network_command(args)


def _shown(path: Path | None) -> str:
    """A scenario file as the user would name it: relative to the working directory when inside it."""
    if path is None:
        return "(no file)"
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _scenario_line(args: argparse.Namespace, scenario) -> str:
    if args.scenario:
        return f"scenario: {args.scenario}"
    shown = _shown(scenario.source)
    note = (
        ""
        if not Path(shown).is_absolute()
        else " (the shipped default; `sumo-pcbf init` writes an editable copy)"
    )
    return f"scenario: {shown}{note}"


def _check(args: argparse.Namespace) -> int:
    from .scenario import describe_scenario, load_scenario

    scenario = load_scenario(args.scenario, args.set, sumocfg=args.sumocfg)
    print(_scenario_line(args, scenario))
    print(f"ok ({scenario.name}, controller {scenario.control.controller})")
    print("\n".join("  " + line for line in describe_scenario(scenario)))
    return EXIT_OK


WARN_FIGURES = (
    "collisions",
    "safe_set_violations",
    "safe_set_violations_mixed",
    "red_light_violations",
    "emergency_stops",
)
"""Figures that make the terminal summary print a WARNING line when they are not zero."""


def _summary_lines(summary: dict) -> list[str]:
    def fmt(key: str, unit: str = "") -> str:
        value = summary.get(key)
        if isinstance(value, float):
            value = f"{value:.3f}"
        return f"  {key:<28} {value}{(' ' + unit) if unit else ''}"

    unsafe = [key for key in WARN_FIGURES if summary.get(key)]
    status = summary["status"]
    lines = [
        f"{summary['scenario']}: {summary['controller']}, seed {summary['seed']}, "
        f"{summary['duration_s']:g} s at {summary['step_length_s']:g} s steps ({status})",
    ]
    if unsafe:
        lines.append(
            "  WARNING: " + ", ".join(f"{summary[key]} {key}" for key in unsafe) + " (see summary.json)"
        )
    return [
        *lines,
        fmt("vehicles_inserted"),
        fmt("cavs_inserted"),
        fmt("collisions"),
        fmt("safe_set_violations"),
        fmt("safe_set_violations_mixed"),
        fmt("unsafe_entry_pair_steps"),
        fmt("red_light_violations"),
        fmt("emergency_stops"),
        fmt("infeasible_steps"),
        fmt("interventions"),
        fmt("min_pair_distance_m", "m") + f"  (R_safe {summary['r_safe_m']} m)",
        fmt("throughput_veh_per_h", "veh/h"),
        fmt("mean_travel_time_s", "s"),
        fmt("mean_time_loss_s", "s"),
        fmt("wall_time_s", "s"),
    ]


def _run(args: argparse.Namespace) -> int:
    from .requirements import check_requirements, junit_xml, parse_requirement, validate_names
    from .runner import SUMMARY_NUMBERS, run
    from .scenario import load_scenario

    requirements = [parse_requirement(text) for text in args.require]
    # Refuse a requirement on a figure the summary never has before spending a run on it.
    validate_names(requirements, set(SUMMARY_NUMBERS))
    scenario = load_scenario(args.scenario, args.set, sumocfg=args.sumocfg)
    print(_scenario_line(args, scenario), flush=True)
    out = Path(args.out) if args.out else Path("runs") / scenario.name
    try:
        result = run(scenario, out_dir=out, seed=args.seed, gui=args.gui, handle_signals=True)
    except SimulationError as exc:
        _error(f"{exc} (outputs so far in {out})")
        return EXIT_FAILED
    summary = result.summary
    print("\n".join(_summary_lines(summary)))
    print(f"  outputs in {out}")
    if summary["status"] == "interrupted":
        _error(f"interrupted by {summary['signal']}: the figures so far are in {out / 'summary.json'}")
        return 128 + int(getattr(signal, summary["signal"]))
    if not requirements:
        return EXIT_OK
    outcomes = check_requirements(requirements, summary)
    if args.junit:
        Path(args.junit).write_text(
            junit_xml(outcomes, f"sumo-pcbf.{summary['scenario']}", summary["wall_time_s"])
        )
    failed = [o for o in outcomes if not o.passed]
    for o in outcomes:
        print("  " + o.line(), file=sys.stdout if o.passed else sys.stderr)
    return EXIT_REQUIREMENT if failed else EXIT_OK


_SUMOCFG_HELP = (
    "a SUMO configuration (.sumocfg) to run as it is: its net, route and additional files, step "
    "length, begin/end, teleporting and further options, with the scenario's control settings "
    "(network.sumocfg, relative to the working directory; --set still beats it)"
)


class _OneLineParser(argparse.ArgumentParser):
    """argparse with its usage errors on one line (like every other error of the command line)."""

    def error(self, message: str):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = _OneLineParser(
        prog="sumo-pcbf",
        description="Parametric control barrier functions for safe, style-aware merging in SUMO.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(
        dest="command", metavar="COMMAND", required=True, parser_class=_OneLineParser
    )

    run = commands.add_parser("run", help="run a scenario (default: the shipped on-ramp scenario)")
    run.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help="scenario TOML file (default: scenarios/onramp.toml of the working directory if it has "
        "one, else the shipped copy; `sumo-pcbf init` writes an editable one)",
    )
    run.add_argument("--out", metavar="DIR", help="output folder (default: runs/<scenario name>)")
    run.add_argument("--sumocfg", metavar="FILE", help=_SUMOCFG_HELP)
    run.add_argument("--seed", type=int, default=None, help="override simulation.seed")
    run.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario key (TOML literal)",
    )
    run.add_argument(
        "--require",
        action="append",
        default=[],
        metavar="EXPR",
        help="e.g. collisions==0; exit 3 if it fails",
    )
    run.add_argument("--junit", metavar="FILE", help="write a JUnit XML report of the requirements")
    run.add_argument("--gui", action="store_true", help="run in sumo-gui (through TraCI)")
    run.set_defaults(handler=_run)

    check = commands.add_parser("check", help="validate a scenario without running it")
    check.add_argument("scenario", nargs="?", default=None, help="scenario TOML file (default: as for run)")
    check.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario key (TOML literal)",
    )
    check.add_argument("--sumocfg", metavar="FILE", help=_SUMOCFG_HELP)
    check.set_defaults(handler=_check)

    init = commands.add_parser(
        "init", help="write an editable copy of the default scenario and its network into DIR"
    )
    init.add_argument("dir", metavar="DIR", nargs="?", default=".", help="target folder (default: here)")
    init.add_argument("--force", action="store_true", help="overwrite files that exist")
    init.set_defaults(handler=_init)

    demo = commands.add_parser("demo", help="SUMO-free demo of the filter and the estimator (car following)")
    demo.add_argument("--dt", type=float, default=0.1, help="control step [s] (default 0.1)")
    demo.set_defaults(handler=_demo)

    from .experiments.paper import add_paper_arguments
    from .experiments.study_report import add_report_arguments
    from .experiments.sweep import add_sweep_arguments

    paper = commands.add_parser("paper", help="reproduce the paper's four experiments, with a report")
    add_paper_arguments(paper)
    paper.set_defaults(handler=_paper)

    sweep = commands.add_parser(
        "sweep", help="run a sweep of scenarios, locally or on a Dask cluster (resumable)"
    )
    add_sweep_arguments(sweep)
    sweep.set_defaults(handler=_sweep)

    report = commands.add_parser("report", help="write report.md and plots of a sweep folder")
    add_report_arguments(report)
    report.set_defaults(handler=_report)

    from .sumo.networks import add_network_arguments

    network = commands.add_parser("network", help="build the on-ramp networks with netconvert")
    add_network_arguments(network)
    network.set_defaults(handler=_network)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sumo-pcbf`` console script; returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse already printed its message
        return EXIT_USAGE if exc.code not in (0, None) else EXIT_OK
    try:
        return int(args.handler(args))
    except ScenarioError as exc:
        _error(str(exc))
        return EXIT_USAGE
    except SimulationError as exc:
        _error(str(exc))
        return EXIT_FAILED
    except SumoPcbfError as exc:
        _error(str(exc))
        return EXIT_USAGE
    except BrokenPipeError:
        # The reader went away (``sumo-pcbf check | head``): not an error; say nothing more.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + int(signal.SIGPIPE)
    except Terminated:
        _error("terminated by SIGTERM; run the same command again to resume a sweep")
        return 128 + int(signal.SIGTERM)
    except KeyboardInterrupt:
        _error("interrupted; run the same command again to resume a sweep")
        return 128 + int(signal.SIGINT)


if __name__ == "__main__":
    sys.exit(main())
