"""The shared frame of every explorer: controls, a readout and a figure view (internal).

An explorer is an :class:`ipywidgets.VBox` holding its controls, an HTML readout and the
figure.  The figure is made once and updated in place (``line.set_data``, ``im.set_data``);
:meth:`Explorer.redraw` then pushes it to the view:

* under ``%matplotlib widget`` (ipympl) the figure canvas *is* a widget and is placed in the
  box directly; ``redraw`` draws into it and sends the frame (ipympl sends the pixels that
  changed);
* under any other backend (inline, Agg in pytest) the figure is a plain Agg figure outside
  pyplot, and the view is an :class:`ipywidgets.Image` that receives a PNG after each update.

The choice is made from the backend and the canvas type, not from guessing whether a
notebook is running.  Updates that change only artists' data draw again only what changed
(:mod:`._frames`): those artists are "animated" (left out of complete draws and drawn over
the saved background of their axes), and the groups of axes where nothing changed keep their
pixels; limits follow the data with hysteresis (:meth:`Explorer.fit_limits`) so that
dragging a slider rarely needs a complete draw.

Every figure is laid out by matplotlib's constrained layout, so that labels, titles, twin
axes and colour bars fit its fixed size.  That layout costs as much as a draw, so it is not
left to run on every draw: :meth:`Explorer.layout` runs it before a complete draw only when
the texts that set the margins (tick labels, titles, axis labels) changed, and reuses the
axes positions it found for the same texts before.

Figure context: an explorer takes the figure context current when it is made
(:func:`vibkit.plotting.set_context`: size, dpi, fonts, lines) and keeps it; its
construction and every callback of its controls run in it (:meth:`Explorer._observe`), and
the tick-label sizes of its axes are pinned (:func:`vibkit.plotting.style_axes`).

Pictures for handouts: with the environment variable ``VIBKIT_EXPLORER_PNG=1`` in the kernel
(``tools/handouts.py`` sets it), an explorer's display bundle also holds an ``image/png`` of
its figure as it is when displayed, which HTML exports show where no widget state is stored.
"""

from __future__ import annotations

import base64
import io
import os

import ipywidgets as widgets
import numpy as np

from .._plot_context import get_context, hide_ipympl_chrome, ipympl_backend, style_axes, using_context
from ._frames import Frames

__all__ = ["Explorer", "new_figure", "stems", "index_ticks", "NAMED_TICKS_MAX"]

#: Largest number of DOFs (or modes) labelled one tick each; more get a few integer ticks.
NAMED_TICKS_MAX = 12


def new_figure(figsize=(8.0, 4.0), ctx=None):
    """A figure and the widget that shows it: ``(figure, view)``.

    ``figsize`` [in] is the size in the "notebook" figure context; the figure has the size,
    dpi and fonts of ``ctx`` (default the current context, :func:`vibkit.plotting.get_context`).
    With the ipympl backend the view is the figure's own canvas widget (created under
    ``plt.ioff()`` so it is not displayed twice; no "Figure N" header, footer or resize
    handle); otherwise the figure lives outside pyplot on an Agg canvas and the view is an
    :class:`ipywidgets.Image` showing the PNG at its own pixel size (at most the output's
    width).  Either way the figure has the constrained layout engine, so that axis labels,
    titles, colour bars and twin axes stay inside its fixed size (it runs before complete
    draws only).
    """
    from .._plot_context import figure_size

    ctx = get_context() if ctx is None else ctx
    size = figure_size(figsize, ctx)
    with using_context(ctx):
        if ipympl_backend():
            import matplotlib.pyplot as plt

            with plt.ioff():
                fig = plt.figure(figsize=size, dpi=ctx.dpi, layout="constrained")
            if isinstance(fig.canvas, widgets.DOMWidget):
                hide_ipympl_chrome(fig)
                _fast_frames(fig.canvas)
                return fig, fig.canvas
            plt.close(fig)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=size, dpi=ctx.dpi, layout="constrained")
    FigureCanvasAgg(fig)
    view = widgets.Image(format="png", layout=widgets.Layout(width=f"{size[0] * ctx.dpi:.0f}px",
                                                             max_width="100%", height="auto"))
    return fig, view


def _fast_frames(canvas) -> None:
    """Let the ipympl ``canvas`` encode the frames it sends with fast PNG compression.

    The canvas sends each frame as a PNG of the pixels that changed (the others
    transparent), encoded at zlib's default level 6 by matplotlib's
    ``FigureCanvasWebAggCore.get_diff_image``; level 1 takes 40 % less time (about 6 ms
    less per frame of an explorer: 7-9 instead of 12-16 ms) for a PNG up to twice as large
    (10-40 kB, on a local connection).  The same frame, pixel for pixel; left as it is if
    this matplotlib's canvas does not keep the state this relies on.
    """
    if not all(hasattr(canvas, a) for a in ("_png_is_old", "_force_full", "_last_buff", "set_image_mode")):
        return

    def get_diff_image():
        if not canvas._png_is_old:
            return None
        pixels = np.asarray(canvas.get_renderer().buffer_rgba())
        buff = pixels.view(np.uint32).squeeze(2)          # one word per pixel
        if canvas._force_full or buff.shape != canvas._last_buff.shape or (pixels[:, :, 3] != 255).any():
            canvas.set_image_mode("full")                 # transparency cannot be overlaid
            output = buff
        else:
            canvas.set_image_mode("diff")
            output = np.where(buff != canvas._last_buff, buff, 0)
        canvas._last_buff = buff.copy()
        canvas._force_full = canvas._png_is_old = False
        return _png(output.view(np.uint8).reshape((*output.shape, 4)))

    canvas.get_diff_image = get_diff_image


def _png(rgba) -> bytes:
    """PNG of an RGBA array (fast compression)."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rgba).save(buf, "png", compress_level=1)
    return buf.getvalue()


def _canvas_png(canvas) -> bytes:
    """The canvas' current pixels as PNG (fast compression)."""
    return _png(np.asarray(canvas.buffer_rgba()))


def index_ticks(axis, n: int, names=None) -> None:
    """Ticks of ``axis`` (``ax.xaxis`` / ``ax.yaxis``) at the indices 1..n: one per index
    (labelled with ``names`` if given) up to :data:`NAMED_TICKS_MAX`, else a few integer
    ticks chosen by matplotlib (labels that would overlap are left out)."""
    from matplotlib.ticker import FixedFormatter, FixedLocator, MaxNLocator, ScalarFormatter

    idx = np.arange(1, n + 1)
    if n <= NAMED_TICKS_MAX:
        axis.set_major_locator(FixedLocator(idx))
        axis.set_major_formatter(FixedFormatter([str(v) for v in (idx if names is None else names)]))
    else:
        axis.set_major_locator(MaxNLocator(nbins=8, integer=True, min_n_ticks=2))
        axis.set_major_formatter(ScalarFormatter())


def stems(x, y, base: float = 0.0):
    """Coordinates of vertical stems from ``base`` to ``y`` at ``x`` as one NaN-separated line.

    One ``Line2D`` then shows any number of stems and updates with ``set_data``.

    >>> xs, ys = stems([1.0, 2.0], [3.0, 4.0])
    >>> print(xs, ys)
    [ 1.  1. nan  2.  2. nan] [ 0.  3. nan  0.  4. nan]
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    xs = np.column_stack([x, x, np.full_like(x, np.nan)]).ravel()
    ys = np.column_stack([np.full_like(y, base), y, np.full_like(y, np.nan)]).ravel()
    return xs, ys


class Explorer(widgets.VBox):
    """Base of the explorers: ``controls`` above, ``readout`` (HTML), then the figure ``view``.

    Subclasses build their artists on ``self.figure`` once, update them in ``update()`` and
    call :meth:`redraw`.  ``self.updates`` counts completed updates (useful in tests).

    Fast updates: artists registered with :meth:`animate` are left out of complete draws and
    drawn over the saved background of their axes (clipped to them); ``redraw(full=False)``
    composes the next frame from the last one, drawing again only the animated artists that
    changed and the axes whose limits, ticks or titles changed (:class:`._frames.Frames`:
    matplotlib's stale flags say what changed), which is several times cheaper than a
    complete draw.  A ``draw_event`` fires after every draw of static content, of the whole
    figure or of some axes.

    Layout: ``layout_engine`` is the figure's constrained layout engine, detached from the
    figure (which then keeps its axes where they are) and run by :meth:`layout` before axes
    are drawn; ``layouts_computed`` counts its runs.

    Figure context: ``figure_context`` (the :class:`vibkit.plotting.FigureContext` current
    when the explorer was made) sets the figure's size (``figsize`` is given in inches of
    the "notebook" context), dpi, fonts and lines; a subclass' ``__init__`` and every
    callback registered with :meth:`_observe` run in it.
    """

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        init = cls.__dict__.get("__init__")
        if init is None:
            return

        def __init__(self, *args, **kw):
            ctx = getattr(self, "figure_context", None) or get_context()
            self.figure_context = ctx
            with using_context(ctx):
                init(self, *args, **kw)
            self._style_axes()

        __init__.__doc__, __init__.__wrapped__ = init.__doc__, init
        cls.__init__ = __init__

    #: Axes positions kept for at most this many distinct sets of margin texts.
    LAYOUT_CACHE = 64

    def __init__(self, controls, *, figsize=(8.0, 4.0)):
        self.figure_context = getattr(self, "figure_context", None) or get_context()
        self.figure, self.view = new_figure(figsize, self.figure_context)
        self.layout_engine = self.figure.get_layout_engine()
        self.figure.set_layout_engine("none")      # positions are set by layout() only
        self.layouts_computed = 0
        self._layouts = {}
        self.readout = widgets.HTML(layout=widgets.Layout(min_height="2.5em"))
        self.controls = list(controls)
        self.updates = 0
        self.frames = Frames(self.figure)
        self._own_event = False
        self.figure.canvas.mpl_connect("draw_event", self._on_draw)
        rows = [widgets.HBox(self.controls[i:i + 3]) for i in range(0, len(self.controls), 3)]
        super().__init__(rows + [self.readout, self.view])
        self.add_class("vibkit-explorer")

    @property
    def uses_ipympl(self) -> bool:
        """True when the figure view is the ipympl canvas widget itself."""
        return self.view is self.figure.canvas

    def animate(self, *artists) -> None:
        """Register artists that change often (drawn over the background of their axes,
        clipped to them)."""
        self.frames.add(artists)

    def unanimate(self, *artists) -> None:
        """Forget animated artists (removed from the figure, or no longer changing)."""
        self.frames.remove(artists)

    def _on_draw(self, event) -> None:
        # a complete draw (ours or ipympl's) has just rendered everything but the animated
        # artists: keep that as the background, then complete the frame
        if not self._own_event:
            self.frames.after_complete_draw()

    def redraw(self, full: bool = True) -> None:
        """Push the updated figure to the view.

        ``full=True``: a complete draw.  ``full=False``: the next frame composed from the last
        one, drawing again only the groups of axes where something changed (see
        :class:`._frames.Frames`), or a complete draw when that is not possible.  Under
        ipympl the canvas then sends the pixels that changed (at once: no round trip to the
        browser for a draw request) and the figure is no longer stale, so that pyplot's
        redraw of stale figures after each message does not draw it again; otherwise the
        view gets a fresh PNG.
        """
        self.updates += 1
        self._style_axes()
        canvas = self.figure.canvas
        laid = []                         # the layout is found once per redraw

        def layout():
            laid.append(self.layout())
            return laid[-1]

        drawn = None if full else self.frames.update(layout)
        if drawn == "axes":              # static content drawn (some axes): say so, as a draw does
            from matplotlib.backend_bases import DrawEvent

            self._own_event = True
            try:
                canvas.callbacks.process("draw_event", DrawEvent("draw_event", canvas, canvas.get_renderer()))
            finally:
                self._own_event = False
        if not drawn:
            self.frames.watch()
            if not laid:
                self.layout()
            if self.uses_ipympl and getattr(canvas, "syncing_data_url", False):
                canvas.draw_idle()        # no front end yet: it asks for the frame when shown
                return
            canvas.draw()                 # ipympl: also sends the frame
            if self.uses_ipympl:
                return
        elif self.uses_ipympl:
            canvas.blit(self.figure.bbox)
            # the composed frame is the figure as it is now (a complete draw would paint the
            # same pixels): say so, or pyplot, which redraws its stale figures after every
            # message of the browser (interactive mode), asks the browser for a draw request
            # and draws the figure again, complete, one round trip later
            self.figure.stale = False
            return
        self.view.value = _canvas_png(canvas)

    def _repr_mimebundle_(self, **kwargs):
        bundle = super()._repr_mimebundle_(**kwargs)
        if bundle is not None and os.environ.get("VIBKIT_EXPLORER_PNG") == "1":
            if self.uses_ipympl:
                self.figure.canvas.draw()   # its last frame may wait for a front end: draw it now
                png = _canvas_png(self.figure.canvas)
            else:
                png = self.view.value       # the frame the view shows
            bundle["image/png"] = base64.b64encode(png).decode("ascii")
        return bundle

    def _margin_texts(self) -> tuple:
        """What decides the margins: the axes, their titles and labels, and the length of
        their widest (y) or outermost (x) tick labels at the current limits, on the axes'
        box as a draw makes it (an equal aspect applied)."""
        key = []
        for ax in self.figure.axes:
            if ax.get_aspect() != "auto":
                # the ticks a draw shows depend on the box it draws; applying the aspect marks
                # the axes stale even where the box stays: then they are not (nothing to draw)
                was, box = ax.stale, ax.get_position().frozen()
                ax.apply_aspect()
                if not was and ax.get_position().bounds == box.bounds:
                    ax.stale = False
            # the axes by what they are and where their grid puts them, not by identity: a
            # figure cleared and built again alike (another system of the same size, and back)
            # finds the positions found before
            spec = ax.get_subplotspec()
            grid = spec.get_gridspec() if spec is not None else None
            where = ((spec.get_geometry(), tuple(grid.get_width_ratios() or ()),
                      tuple(grid.get_height_ratios() or ())) if spec is not None else ax.get_label())
            key += [type(ax).__name__, where, ax.get_visible(), ax.get_title(), ax.get_xlabel(),
                    ax.get_ylabel()]
            for axis, outer in ((ax.xaxis, True), (ax.yaxis, False)):
                locs = np.asarray(axis.get_majorticklocs(), float)
                lo, hi = sorted(axis.get_view_interval())
                labels = axis.get_major_formatter().format_ticks(locs[(locs >= lo) & (locs <= hi)])
                sizes = [len(t) for t in labels] or [0]
                key += [sizes[0], sizes[-1]] if outer else [max(sizes)]
        return tuple(key)

    def layout(self) -> bool:
        """Place the axes by constrained layout (:attr:`layout_engine`), or where it placed
        them before for the same margin texts; True if any axes moved."""
        fig = self.figure
        before = [ax.get_position(original=True).frozen() for ax in fig.axes]
        key = self._margin_texts()
        if key in self._layouts:
            moved = False
            for ax, old, pos in zip(fig.axes, before, self._layouts[key]):
                if old.bounds != pos.bounds:
                    ax._set_position(pos)
                    moved = True
            if moved:         # the texts at these positions lead here too (not to a new layout)
                self._layouts.setdefault(self._margin_texts(), self._layouts[key])
            return moved
        stale = [ax.stale for ax in fig.axes]
        self.layout_engine.execute(fig)
        self.layouts_computed += 1
        if len(self._layouts) >= self.LAYOUT_CACHE:
            self._layouts.clear()
        after = [ax.get_position(original=True).frozen() for ax in fig.axes]
        size = np.array([fig.bbox.width, fig.bbox.height] * 2)
        moved = any(np.max(np.abs(np.subtract(a.bounds, b.bounds)) * size) >= 0.5
                    for a, b in zip(before, after))
        if not moved:
            # within half a pixel the layout's answer depends on where it started (it
            # iterates): keep the axes where they are, untouched
            for ax, pos, was in zip(fig.axes, before, stale):
                ax._set_position(pos)
                if not was:
                    ax.stale = False
            after = before
        # the margin texts depend on the positions (the number of ticks on the axes' length):
        # keyed also by the texts at the new positions, the next call in this state finds them
        self._layouts[key] = self._layouts[self._margin_texts()] = after
        return moved

    def fit_limits(self, ax, axis: str, lo: float, hi: float, *, shrink: float = 0.5,
                   log: bool = False, grow: float = 1.0) -> None:
        """Set the x or y limits of ``ax`` to (lo, hi) only if the data left the current ones or
        fill less than ``shrink`` of them (in log10 for ``log``).

        Keeping limits (hysteresis) lets most slider moves redraw no axes.  ``grow`` (linear
        axes): limits that the data left are set to ``grow`` times the data's span, the room
        added on the side(s) the data left, so that a slider dragged on while the data still
        grow keeps them for the next moves (new limits are new ticks: a complete draw).
        """
        get, put = (ax.get_xlim, ax.set_xlim) if axis == "x" else (ax.get_ylim, ax.set_ylim)
        c0, c1 = get()
        f = np.log10 if log else (lambda v: v)
        inside = c0 <= lo and hi <= c1
        if inside and (f(hi) - f(lo)) >= shrink * (f(c1) - f(c0)):
            return
        if not inside and grow > 1.0 and not log:
            # the room goes to the side(s) the data left: data from 0 that outgrow the top
            # keep their lower limit
            out_lo, out_hi = int(lo < c0), int(hi > c1)
            pad = (grow - 1.0) * (hi - lo) / (out_lo + out_hi)
            lo, hi = lo - pad * out_lo, hi + pad * out_hi
        put(lo, hi)

    def _style_axes(self) -> None:
        """Pin the context's tick sizes on axes that do not have them yet (new axes)."""
        for ax in self.figure.axes:
            if getattr(ax, "_vibkit_context", None) is not self.figure_context:
                style_axes(ax, self.figure_context)

    def _observe(self, callback, *controls) -> None:
        """Call ``callback(change)`` when the value of any of ``controls`` changes, in the
        explorer's figure context."""
        ctx = self.figure_context

        def in_context(change):
            with using_context(ctx):
                return callback(change)

        for c in controls:
            c.observe(in_context, names="value")
