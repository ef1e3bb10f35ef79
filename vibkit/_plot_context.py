"""The figure context of vibkit: one setting for the size, resolution, fonts and lines of every
figure vibkit makes (its plots, the explorers, figures made with :func:`subplots`).

Contexts (:data:`CONTEXTS`):

* ``"notebook"`` (default): 100 dpi, tick labels 9 pt = 12.5 px, lines 1.6 pt;
* ``"lecture"``: for projection, figures 1.3 times larger (in inches, at 100 dpi), tick labels
  12 pt = 16.7 px, axis labels 13 pt, lines 2.4 pt;
* ``"print"``: for paper, figures 0.75 times the notebook size at 200 dpi, tick labels 7 pt.

The ratio of font size to figure size is the same in the three contexts, so a figure has the
same layout in each, only larger or smaller.  A figure takes the context current when it is
made (an explorer keeps it for its whole life).  vibkit's plots draw inside
``matplotlib.rc_context(rc_params())`` and pin the tick-label size of the axes they make
(:func:`style_axes`), so that ticks created later keep it; they change no rcParams.  Only
:func:`set_context` (for good) and :func:`context` (for its block) also set matplotlib's
rcParams to the context's, as ``seaborn.set_context`` does, so that the texts and lines a
notebook adds to a figure itself (``ax.set_title``, ``ax.plot``) follow the context too.

matplotlib is imported inside the functions, so importing this module imports no matplotlib.
"""

from __future__ import annotations

import contextlib
import functools
from dataclasses import dataclass

from .errors import OptionError

__all__ = ["FigureContext", "CONTEXTS", "LEGIBLE_PX", "set_context", "get_context", "context",
           "rc_params", "subplots", "style_axes", "figure_size", "using_context", "drawn_in_context",
           "scaled"]

#: Smallest text height legible at 100 % zoom [px]: a font of ``s`` pt at ``dpi`` is
#: s * dpi / 72 px; every tick label, legend and heat-map number of the "notebook" and
#: "lecture" contexts is at least this large.
LEGIBLE_PX = 11.0


@dataclass(frozen=True)
class FigureContext:
    """What a figure context sets.

    Attributes
    ----------
    name : str
    dpi : float
        Resolution of the figures (pixels per inch) and of their PNG frames.
    scale : float
        Factor on every figure size, given in inches of the "notebook" context.
    font, tick, title, legend, annotation : float
        Font sizes [pt]: base and axis labels, tick labels, titles, legends, heat-map numbers
        (the largest; smaller down to :data:`LEGIBLE_PX` where a cell needs it).
    line, marker : float
        Default line width [pt] and marker size [pt]; explicit widths in vibkit's figures
        are multiplied by ``line / 1.5`` (:func:`scaled`).
    """

    name: str
    dpi: float
    scale: float
    font: float
    tick: float
    title: float
    legend: float
    annotation: float
    line: float
    marker: float

    def px(self, points: float) -> float:
        """Height in pixels of a font of ``points`` pt at this context's dpi."""
        return points * self.dpi / 72.0

    def points(self, px: float) -> float:
        """Font size [pt] that is ``px`` pixels high at this context's dpi."""
        return px * 72.0 / self.dpi


CONTEXTS = {
    "notebook": FigureContext("notebook", dpi=100.0, scale=1.0, font=10.0, tick=9.0, title=10.5,
                              legend=9.0, annotation=9.0, line=1.6, marker=6.0),
    "lecture": FigureContext("lecture", dpi=100.0, scale=1.3, font=13.0, tick=12.0, title=13.5,
                             legend=12.0, annotation=12.0, line=2.4, marker=8.0),
    "print": FigureContext("print", dpi=200.0, scale=0.75, font=7.5, tick=7.0, title=8.0,
                           legend=7.0, annotation=7.0, line=1.2, marker=4.5),
}

#: Size [in] of a figure of one plot made by vibkit, in the "notebook" context.
DEFAULT_SIZE = (6.4, 4.0)

_current = [CONTEXTS["notebook"]]


def _lookup(name) -> FigureContext:
    from ._checks import option

    return CONTEXTS[option("name", name, tuple(CONTEXTS))]


def set_context(name: str) -> None:
    """Make ``name`` ("notebook", "lecture" or "print") the figure context of the figures
    made from now on (explorers and figures already made keep theirs), and set matplotlib's
    rcParams to the context's (:func:`rc_params`: fonts, lines, dpi).

    >>> import vibkit.plotting as vp
    >>> vp.set_context("lecture"); print(vp.get_context().name, vp.get_context().tick)
    lecture 12.0
    >>> vp.set_context("notebook")
    """
    ctx = _lookup(name)
    import matplotlib

    matplotlib.rcParams.update(rc_params(ctx))
    _current[0] = ctx


def get_context() -> FigureContext:
    """The current figure context (a :class:`FigureContext`)."""
    return _current[0]


@contextlib.contextmanager
def context(name: str):
    """``with context("print"):`` makes the figures of the block in context ``name`` (and
    sets matplotlib's rcParams to the context's for the block); the previous context and
    rcParams come back after the block, also when it raises.

    >>> import vibkit.plotting as vp
    >>> with vp.context("print"):
    ...     print(vp.get_context().dpi)
    200.0
    >>> print(vp.get_context().name)
    notebook
    """
    ctx = _lookup(name)           # an unknown name fails before anything changes
    with using_context(ctx):
        yield ctx


def rc_params(ctx: FigureContext | None = None) -> dict:
    """The matplotlib rcParams of a context (default: the current one), for
    ``matplotlib.rc_context(rc_params())``."""
    c = get_context() if ctx is None else ctx
    return {"figure.dpi": c.dpi, "font.size": c.font, "axes.labelsize": c.font,
            "axes.titlesize": c.title, "figure.titlesize": c.title, "xtick.labelsize": c.tick,
            "ytick.labelsize": c.tick, "legend.fontsize": c.legend,
            "legend.title_fontsize": c.legend, "lines.linewidth": c.line,
            "lines.markersize": c.marker, "axes.linewidth": 0.5 * c.line,
            "xtick.major.width": 0.5 * c.line, "ytick.major.width": 0.5 * c.line,
            "xtick.major.size": 2.2 * c.line, "ytick.major.size": 2.2 * c.line,
            "patch.linewidth": 0.5 * c.line}


def scaled(width: float, ctx: FigureContext | None = None) -> float:
    """A line width or marker size designed at matplotlib's default line (1.5 pt), in the
    context ``ctx`` (default the current one)."""
    c = get_context() if ctx is None else ctx
    return width * c.line / 1.5


def figure_size(size=None, ctx: FigureContext | None = None) -> tuple[float, float]:
    """A figure size [in] of the "notebook" context (default :data:`DEFAULT_SIZE`) in ``ctx``."""
    c = get_context() if ctx is None else ctx
    w, h = DEFAULT_SIZE if size is None else size
    return (float(w) * c.scale, float(h) * c.scale)


@contextlib.contextmanager
def using_context(ctx: FigureContext | None = None):
    """Draw in the context ``ctx`` (default the current one): for the block, ``ctx`` is the
    current context and its rcParams are matplotlib's (both restored after)."""
    import matplotlib

    c = get_context() if ctx is None else ctx
    before = _current[0]
    _current[0] = c
    try:
        with matplotlib.rc_context(rc_params(c)):
            yield c
    finally:
        _current[0] = before


def drawn_in_context(function):
    """Decorator: ``function`` runs inside :func:`using_context` (the current context)."""
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with using_context():
            return function(*args, **kwargs)
    return wrapper


def style_axes(ax, ctx: FigureContext | None = None) -> None:
    """Pin the context's tick-label size and tick widths on ``ax`` (ticks made later, at
    draw time, keep them; matplotlib otherwise reads its global rcParams then)."""
    c = get_context() if ctx is None else ctx
    ax.tick_params(which="major", labelsize=c.tick, width=0.5 * c.line, length=2.2 * c.line)
    ax.tick_params(which="minor", labelsize=c.tick, width=0.35 * c.line, length=1.3 * c.line)
    ax._vibkit_context = c


def hide_ipympl_chrome(fig) -> None:
    """Under the ipympl backend: no "Figure N" header, no footer, no resize handle."""
    canvas = fig.canvas
    if type(canvas).__module__.startswith("ipympl"):
        for name, value in (("header_visible", False), ("footer_visible", False),
                            ("resizable", False), ("toolbar_position", "right")):
            if hasattr(canvas, name):
                setattr(canvas, name, value)


def ipympl_backend() -> bool:
    """True when matplotlib's backend is ipympl's (``%matplotlib widget``)."""
    import matplotlib

    backend = matplotlib.get_backend().lower()
    return "ipympl" in backend or backend in ("widget", "nbagg_widget")


def subplots(nrows: int = 1, ncols: int = 1, *, size=None, **kwargs):
    """``plt.subplots`` in the current figure context: ``(figure, axes)``.

    ``size`` is (width, height) in inches of the "notebook" context (default
    :data:`DEFAULT_SIZE`), multiplied by the context's ``scale``; the dpi, fonts and lines are
    the context's, the layout is constrained; under ipympl the canvas has no "Figure N"
    header.  Other keyword arguments go to ``plt.subplots`` (``sharey=True``, ...).

    >>> import vibkit.plotting as vp
    >>> with vp.context("lecture"):
    ...     fig, ax = vp.subplots(size=(8, 3))
    >>> print(fig.get_size_inches().round(2), fig.dpi, ax.xaxis.get_ticklabels()[0].get_fontsize())
    [10.4  3.9] 100.0 12.0
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    import matplotlib.pyplot as plt

    for bad in ("figsize", "dpi"):
        if bad in kwargs:
            raise OptionError(f"{bad} is set by the figure context (vibkit.plotting.set_context); "
                              f"pass size=(width, height) in inches of the 'notebook' context; got {bad}={kwargs[bad]!r}")
    ctx = get_context()
    kwargs.setdefault("layout", "constrained")
    with using_context(ctx):
        fig, axes = plt.subplots(nrows, ncols, figsize=figure_size(size, ctx), dpi=ctx.dpi, **kwargs)
        for ax in fig.axes:
            style_axes(ax, ctx)
    hide_ipympl_chrome(fig)
    return fig, axes
