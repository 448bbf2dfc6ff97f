"""sumo-pcbf: Parametric Control Barrier Functions for safe, style-aware merging in SUMO.

The math (``pcbf``, ``safety_filter``, ``estimator``, ``adaptive``) imports numpy and OSQP only;
everything that talks to SUMO lives in :mod:`sumo_pcbf.sumo`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sumo-pcbf")
except PackageNotFoundError:  # running from a source checkout that is not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
