"""Axes handling shared by the plot modules (:mod:`vibkit.plotting`,
:mod:`vibkit.plotting_mstmm`): the axes to draw into and the symlog y axis.  matplotlib is
imported inside the functions, so importing this module imports no matplotlib."""

from __future__ import annotations

from ._plot_support import symlog_ticks
from .errors import ParameterError

__all__ = ["axes_or_new", "set_symlog"]


def axes_or_new(ax):
    """``ax`` itself, or the axes of a fresh pyplot figure when ``ax`` is None."""
    if ax is None:   # a layout engine keeps labels, colour bars and outside legends in view
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(layout="constrained")
        return ax
    from matplotlib.axes import Axes

    if not isinstance(ax, Axes):
        raise ParameterError(f"ax must be a matplotlib Axes or None; got {type(ax).__name__}")
    return ax


def set_symlog(ax, linthresh: float, top: float) -> None:
    """Put the y axis of ``ax`` on a symlog scale (linear within ±linthresh) with the few
    readable ticks of :func:`symlog_ticks` up to ``top`` and no minor ticks."""
    from matplotlib.ticker import FixedLocator, NullLocator

    ax.set_yscale("symlog", linthresh=linthresh)
    ax.yaxis.set_major_locator(FixedLocator(symlog_ticks(linthresh, top)))
    ax.yaxis.set_minor_locator(NullLocator())
