"""Where the shipped data folders (``scenarios/``, ``networks/``) are, installed or in a checkout.

A wheel installs the repository's top-level ``networks/`` and ``scenarios/`` folders as package data
``sumo_pcbf/data/<kind>`` (``[tool.hatch.build.targets.wheel.force-include]`` in pyproject.toml); a
source checkout (or an editable install) has them next to the ``sumo_pcbf`` package.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path
from typing import Literal

__all__ = ["DataKind", "default_scenario_path", "shipped_dir", "working_default_scenario"]

DataKind = Literal["scenarios", "networks"]
_KINDS: tuple[str, ...] = ("scenarios", "networks")
DEFAULT_SCENARIO_FILE = "onramp.toml"


def shipped_dir(kind: DataKind) -> Path:
    """The folder holding the shipped ``kind`` files (``"scenarios"`` or ``"networks"``).

    The package data ``sumo_pcbf/data/<kind>`` when it exists (an installed wheel), else the source
    checkout's top-level ``<kind>/`` folder; ``FileNotFoundError`` if neither exists.
    """
    if kind not in _KINDS:
        raise ValueError(f"kind must be one of {', '.join(map(repr, _KINDS))}, got {kind!r}")
    packaged = importlib.resources.files("sumo_pcbf") / "data" / kind
    if packaged.is_dir():
        return Path(str(packaged))
    # sumo_pcbf/_data.py -> parent.parent is the repository root in a source checkout.
    checkout = Path(__file__).resolve().parent.parent / kind
    if checkout.is_dir():
        return checkout
    raise FileNotFoundError(
        f"shipped {kind} not found: neither the package data 'sumo_pcbf/data/{kind}' nor a "
        f"source checkout's '{kind}/' folder exists; reinstall sumo-pcbf"
    )


def default_scenario_path() -> Path:
    """The default scenario, ``onramp.toml`` in the shipped scenarios folder."""
    return shipped_dir("scenarios") / DEFAULT_SCENARIO_FILE


def working_default_scenario() -> Path:
    """The scenario ``run`` and ``check`` use when given none: ``scenarios/onramp.toml`` of the working
    directory when it has one (a source checkout, or a folder written by ``sumo-pcbf init``), so that
    editing that file has an effect; else the shipped copy (:func:`default_scenario_path`)."""
    local = Path("scenarios") / DEFAULT_SCENARIO_FILE
    return local if local.is_file() else default_scenario_path()
