"""The ``sumo-pcbf`` command line: parse, call, print. No logic lives here."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from . import __version__


def _demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    result = run_demo(dt=args.dt)
    print("\n".join(result.lines()))
    return 0


def _network(args: argparse.Namespace) -> int:
    from .sumo.networks import network_command

    return network_command(args)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(
        prog="sumo-pcbf",
        description="Parametric control barrier functions for safe, style-aware merging in SUMO.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    demo = commands.add_parser("demo", help="SUMO-free demo of the filter and the estimator (car following)")
    demo.add_argument("--dt", type=float, default=0.1, help="control step [s] (default 0.1)")
    demo.set_defaults(handler=_demo)

    from .sumo.networks import add_network_arguments

    network = commands.add_parser("network", help="build the on-ramp networks with netconvert")
    add_network_arguments(network)
    network.set_defaults(handler=_network)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sumo-pcbf`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    return int(args.handler(args))


if __name__ == "__main__":
    sys.exit(main())
