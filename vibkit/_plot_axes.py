"""Axes handling shared by the plot modules (:mod:`vibkit.plotting`,
:mod:`vibkit.plotting_mstmm`) and the explorers: the axes to draw into (a fresh figure in the
figure context, :mod:`vibkit._plot_context`), the symlog y axis, integer tick locators and
the legible size of heat-map numbers.  matplotlib is imported inside the functions, so
importing this module imports no matplotlib."""

from __future__ import annotations

from ._plot_context import LEGIBLE_PX, get_context, style_axes, subplots
from ._plot_support import symlog_ticks
from .errors import ParameterError

__all__ = ["axes_or_new", "set_symlog", "integer_ticks", "cell_pixels", "annotation_size",
           "styled_twin"]

#: Free pixels a heat-map number keeps on each side inside its cell.
CELL_MARGIN_PX = 2.0


def axes_or_new(ax):
    """``ax`` itself, or the axes of a fresh pyplot figure in the figure context when ``ax``
    is None (:func:`vibkit.plotting.subplots`: size, dpi, fonts, constrained layout)."""
    if ax is None:   # a layout engine keeps labels, colour bars and outside legends in view
        return subplots()[1]
    from matplotlib.axes import Axes

    if not isinstance(ax, Axes):
        raise ParameterError(f"ax must be a matplotlib Axes or None; got {type(ax).__name__}")
    return ax


def styled_twin(ax, twin):
    """``twin`` (of ``ax``) styled as ``ax`` if vibkit made ``ax`` in a figure context."""
    ctx = getattr(ax, "_vibkit_context", None)
    if ctx is not None:
        style_axes(twin, ctx)
    return twin


def set_symlog(ax, linthresh: float, top: float) -> None:
    """Put the y axis of ``ax`` on a symlog scale (linear within ±linthresh) with the few
    readable ticks of :func:`symlog_ticks` up to ``top`` and no minor ticks."""
    from matplotlib.ticker import FixedLocator, NullLocator

    ax.set_yscale("symlog", linthresh=linthresh)
    ax.yaxis.set_major_locator(FixedLocator(symlog_ticks(linthresh, top)))
    ax.yaxis.set_minor_locator(NullLocator())


def integer_ticks(axis) -> None:
    """Ticks only at whole numbers on ``axis`` (an ``ax.xaxis`` or ``ax.yaxis`` that counts
    things: modes, elements, masses)."""
    from matplotlib.ticker import MaxNLocator

    axis.set_major_locator(MaxNLocator(integer=True))


def cell_pixels(im) -> tuple[float, float]:
    """Width and height [px] of one cell of the image ``im`` where its axes are now (after
    the axes' aspect is applied)."""
    import numpy as np

    ax = im.axes
    ax.apply_aspect()
    rows, cols = np.shape(im.get_array())[:2]
    left, right, bottom, top = im.get_extent()
    (x0, y0), (x1, y1) = ax.transData.transform([[left, bottom], [right, top]])
    return abs(x1 - x0) / cols, abs(y1 - y0) / rows


def annotation_size(im, widest: str, ctx=None) -> float | None:
    """Font size [pt] for the numbers of the heat map ``im`` whose widest text is ``widest``:
    the context's annotation size, smaller where a cell needs it but never below
    :data:`LEGIBLE_PX`; None when even that does not fit in a cell (leave the numbers out)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    c = get_context() if ctx is None else ctx
    w_cell, h_cell = cell_pixels(im)
    room_w, room_h = w_cell - 2 * CELL_MARGIN_PX, h_cell - 2 * CELL_MARGIN_PX
    w, h, _ = TextToPath().get_text_width_height_descent(widest, FontProperties(size=c.annotation),
                                                         ismath=False)
    w_px, h_px = c.px(w), c.px(max(h, c.annotation))      # a line is at least one em high
    size = c.annotation * min(1.0, room_w / w_px, room_h / h_px)
    return size if c.px(size) >= LEGIBLE_PX else None
