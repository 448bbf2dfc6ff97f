"""Starting and closing SUMO: the command line, libsumo or TraCI, and the version check.

libsumo runs SUMO inside this process (10-30x faster getters than TraCI) but allows one simulation per
process and has no GUI; TraCI talks to a ``sumo`` / ``sumo-gui`` process over a socket. Both expose the
same API, so the controller takes whichever module is given. SUMO is imported lazily, so that the
math modules of this package work without it.
"""

from __future__ import annotations

import contextlib
import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

from ..errors import SimulationError

SUMO_VERSION = "1.28.0"

__all__ = ["SUMO_VERSION", "SumoSession", "find_binary", "sumo_command"]


def find_binary(name: str) -> str:
    """Path of a SUMO binary (``sumo``, ``sumo-gui``): next to this Python first, then on PATH."""
    here = Path(sys.executable).parent / name
    if here.exists():
        return str(here)
    found = shutil.which(name)
    if found:
        return found
    try:  # the eclipse-sumo wheel knows where it put SUMO_HOME
        import sumo  # type: ignore[import-not-found]

        candidate = Path(sumo.SUMO_HOME) / "bin" / name
        if candidate.exists():
            return str(candidate)
    except (ImportError, AttributeError):
        pass
    raise SimulationError(f"SUMO binary {name!r} not found: pip install eclipse-sumo=={SUMO_VERSION}")


def sumo_command(
    binary: str,
    net_file: Path,
    route_files: list[Path],
    additional_files: list[Path],
    step_length_s: float,
    seed: int,
    time_to_teleport_s: float,
    end_s: float,
    outputs: dict[str, Path] | None = None,
    sumocfg: Path | None = None,
    begin_s: float = 0.0,
    extra: Sequence[str] = (),
) -> list[str]:
    """The SUMO command line: explicit seed and step, collisions counted including junctions.

    ``--collision.action warn`` keeps colliding vehicles in the run (the default teleports them),
    ``--collision.check-junctions`` counts crashes inside junctions, and ``--collision.mingap-factor 0``
    counts only real overlaps (the default counts any gap under minGap). With a ``sumocfg`` SUMO
    reads the user's configuration first (``-c``) and every option here overrides its value (SUMO:
    later options win); ``extra`` (``simulation.sumo_args``) comes last, verbatim, and an option it
    names replaces this function's own (SUMO refuses an option given twice on the command line).
    """
    cmd = [binary, *(("-c", str(sumocfg)) if sumocfg is not None else ())]
    cmd += [
        "--net-file", str(net_file),
        "--begin", repr(float(begin_s)),
        "--step-length", repr(float(step_length_s)),
        "--seed", str(int(seed)),
        "--end", repr(float(end_s)),
        "--time-to-teleport", repr(float(time_to_teleport_s)),
        "--collision.action", "warn",
        "--collision.check-junctions", "true",
        "--collision.mingap-factor", "0",
        "--no-step-log", "true",
        "--no-warnings", "true",
        "--duration-log.disable", "true",
        "--xml-validation", "never",
    ]  # fmt: skip
    if route_files:
        cmd += ["--route-files", ",".join(str(p) for p in route_files)]
    if additional_files:
        cmd += ["--additional-files", ",".join(str(p) for p in additional_files)]
    flags = {
        "tripinfo": "--tripinfo-output",
        "summary": "--summary-output",
        "collisions": "--collision-output",
    }
    for key, path in (outputs or {}).items():
        cmd += [flags[key], str(path)]
    named = {arg for arg in extra if _is_option(arg)}
    if named:
        kept, k = [cmd[0]], 1
        while k < len(cmd):
            takes_value = k + 1 < len(cmd) and not _is_option(cmd[k + 1])
            if cmd[k] not in named:
                kept += cmd[k : k + 1 + takes_value]
            k += 1 + takes_value
        cmd = kept
    return cmd + list(extra)


def _is_option(arg: str) -> bool:
    """``--name`` or ``-n``, not a negative number such as ``-1``."""
    return arg.startswith("-") and not arg[1:2].isdigit()


@dataclass
class SumoSession:
    """One running simulation through ``libsumo`` (default) or ``traci`` (``gui`` or ``use_traci``)."""

    command: list[str]
    use_traci: bool = False
    module: ModuleType | None = field(default=None, init=False)

    def start(self) -> ModuleType:
        """Start SUMO and return the API module (``libsumo`` or ``traci``)."""
        if self.use_traci:
            import traci

            traci.start(self.command)
            self.module = traci
        else:
            try:
                import libsumo
            except ImportError as exc:  # pragma: no cover - the dependency is pinned
                raise SimulationError(
                    f"libsumo is not installed: pip install libsumo=={SUMO_VERSION}"
                ) from exc
            try:
                libsumo.start(self.command)
            except Exception as exc:  # libsumo raises its own TraCIException
                raise SimulationError(f"SUMO did not start: {exc}") from exc
            self.module = libsumo
        version = self.module.getVersion()[1]
        if SUMO_VERSION not in version:
            self.close()
            raise SimulationError(f"SUMO {SUMO_VERSION} required, found {version!r}")
        return self.module

    def close(self) -> None:
        """Close the simulation; safe to call twice."""
        if self.module is not None:
            # Already closed or crashed: nothing left to release.
            with contextlib.suppress(Exception):
                self.module.close()
            self.module = None
