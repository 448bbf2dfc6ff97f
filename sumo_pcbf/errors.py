"""Exceptions of sumo-pcbf that carry a message meant for the user (one line, no traceback needed).

- :class:`SumoPcbfError` is the base of every such error; a command line catches it and prints it.
- :class:`ScenarioError` is a problem with a scenario file or a ``--set`` override: it names the
  file and the dotted key, e.g. ``scenarios/x.toml: control.penetration: must be in [0, 1], got 1.5``.
- :class:`SimulationError` is a problem found while a simulation runs.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

__all__ = ["ScenarioError", "SimulationError", "SumoPcbfError", "Terminated"]


class SumoPcbfError(Exception):
    """Base class of the errors whose message is meant for the user."""


class ScenarioError(SumoPcbfError, ValueError):
    """A problem with a scenario: ``str(err)`` is ``"{file}: {key}: {problem}"`` on one line.

    Attributes:
        file: The scenario file as the user named it (``None`` when there is none, e.g. for a
            scenario built from a dict or a bad ``--set`` on its own).
        key: The dotted key of the bad value, e.g. ``control.styles[1].alpha`` (``None`` when the
            problem is with the file as a whole).
        problem: What is wrong, in words.
    """

    file: Path | None
    key: str | None
    problem: str

    def __init__(self, file: str | os.PathLike[str] | None, key: str | None, problem: str) -> None:
        # Passing all three to Exception keeps the error picklable (worker processes re-raise it).
        super().__init__(file, key, problem)
        self.file = None if file is None else Path(file)
        self.key = key
        self.problem = problem

    def __str__(self) -> str:
        parts = [str(part) for part in (self.file, self.key) if part is not None]
        parts.append(self.problem)
        # One line, always: callers print it as-is, and a wrapped message loses its file prefix.
        return re.sub(r"\s*[\r\n]+\s*", " ", ": ".join(parts))


class SimulationError(SumoPcbfError, RuntimeError):
    """A simulation could not run or went wrong (SUMO failed, an output could not be written, ...)."""


class Terminated(KeyboardInterrupt):
    """SIGTERM asked a long command (a sweep) to stop: handled like Ctrl-C, but exits 143."""
