"""matplotlib for the reports, imported only when a plot is drawn (an optional extra)."""

from __future__ import annotations

from .sweep import SweepError

__all__ = ["PLOT_HINT", "pyplot"]

PLOT_HINT = 'pip install "sumo-pcbf[plot]"'


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend, or :class:`SweepError` saying how to install it."""
    try:
        import matplotlib
    except ImportError:
        raise SweepError(f"the report's plots need matplotlib, which is not installed: {PLOT_HINT}") from None
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt
