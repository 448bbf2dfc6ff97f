"""sumo-pcbf: Parametric Control Barrier Functions for safe, style-aware merging in SUMO.

The math (``pcbf``, ``safety_filter``, ``estimator``, ``adaptive``) imports numpy and OSQP only;
everything that talks to SUMO lives in :mod:`sumo_pcbf.sumo`.
"""

from importlib.metadata import PackageNotFoundError, version


def _checkout_version() -> str:
    """The version in ``pyproject.toml`` of the source checkout this package runs from."""
    import tomllib
    from pathlib import Path

    try:
        with (Path(__file__).resolve().parent.parent / "pyproject.toml").open("rb") as stream:
            project = tomllib.load(stream)["project"]
        return str(project["version"]) if project.get("name") == "sumo-pcbf" else "0.0.0+unknown"
    except (OSError, KeyError, tomllib.TOMLDecodeError):
        return "0.0.0+unknown"


try:
    __version__ = version("sumo-pcbf")
except PackageNotFoundError:  # a source checkout on the path, not installed: its pyproject.toml
    __version__ = _checkout_version()

__all__ = ["__version__"]
