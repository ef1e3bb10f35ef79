"""Incremental frames of an explorer's figure (internal): draw again only what changed.

An explorer's artists that change often are *animated* (:meth:`Explorer.animate`): left out
of complete draws, drawn clipped to their axes over the saved background.  matplotlib marks
an artist *stale* when its properties change (and, unless it is animated, its axes too); a
draw clears the flag.  :class:`Frames` uses these flags to compose the next frame from the
last one:

* the figure's axes form *groups*: axes whose regions overlap, such as an axes and its
  twins.  An axes' region is the box of the pixels its last draw changed (its *footprint*:
  spines, ticks, labels, title; measured on the canvas as it draws) and of the axes area,
  padded by :data:`PAD` pixels; each group keeps the background of its region;
* a group whose axes are stale (limits, ticks, titles, non-animated artists) is drawn again
  whole: its region is cleared to the figure's colour, its axes drawn (their new footprints
  measured), the result kept as its background, its animated artists drawn on top; if a new
  footprint reaches another group's region, or the axes moved (a new layout), the figure
  takes a complete draw instead;
* a group with only stale animated artists gets its background back and its animated
  artists drawn again; every other group keeps its pixels;
* the texts of a heat map (an ``AxesImage`` whose ``texts`` label its cells row by row, see
  :func:`vibkit.plotting.cell_texts`) are drawn again only where the text or the colour of
  its cell changed; elsewhere the cell's pixels are copied from the last frame (the interior
  of a nearest-neighbour sampled cell is its colour alone, and the text lies inside it).

Anything else (the figure's own artists, new axes, a figure colour that is not a plain
opaque one) takes a complete draw.  The frame composed is the one a complete draw paints,
pixel for pixel (tests/test_widgets_frames.py, every explorer).
"""

from __future__ import annotations

import numpy as np

__all__ = ["Frames", "PAD"]

#: Pixels added around each axes' region.
PAD = 2

_UNKNOWN = object()   # a cell's pixel box not computed yet


def _intersects(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _union(a, b):
    return (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))


def _bbox(box):
    from matplotlib.transforms import Bbox

    return Bbox([[box[0], box[1]], [box[2], box[3]]])


class _Group:
    __slots__ = ("axes", "animated", "box", "background", "dirty")

    def __init__(self, axes, box):
        self.axes, self.box = list(axes), box
        self.animated, self.background, self.dirty = [], None, False


def _merge(groups):
    """Merge groups whose boxes intersect until all boxes are disjoint."""
    done = False
    while not done:
        done = True
        for i, a in enumerate(groups):
            b = next((b for b in groups[i + 1:] if _intersects(a.box, b.box)), None)
            if b is not None:
                groups.remove(b)
                a.axes += b.axes
                a.animated += b.animated
                a.box = _union(a.box, b.box)
                a.dirty = a.dirty or b.dirty
                done = False
                break
    return groups


class Frames:
    """The layers of one figure: its animated artists, the static background, the groups."""

    def __init__(self, figure):
        self.figure = figure
        self.animated = []          # in the order they are drawn
        self.groups = None          # None until a complete draw formed them (or if it could not)
        self._axes = ()
        self.complete_draws = 0     # complete draws so far (each forms the groups again)
        self.static_draws = 0       # groups of axes drawn again on their own
        self._footprints = {}       # id(axes) -> pixel box its last draw changed (or None)
        self._blank = None          # the figure's colour as Agg paints it (None: not plain)
        self._cells = {}            # id(text) -> (text, string, position, pixel box, colour)
        self._maps = {}             # id(text) -> (heat map, row, column)
        self._colours = {}          # id(heat map) -> uint8 colours of its cells when drawn

    # -- registration -----------------------------------------------------------------------
    def add(self, artists) -> None:
        for a in artists:
            a.set_animated(True)
            if a.axes is not None:
                a.set_clip_on(True)      # inside its axes, so inside its group's box
            self.animated.append(a)
            g = self._group_of(a)
            if g is None:
                self.groups = None       # regrouped at the next complete draw
            else:
                g.animated.append(a)
        self._maps = {}                  # heat maps may get their texts after themselves
        for im in self.animated:
            texts = getattr(im, "texts", None)
            if texts:
                cols = np.shape(im.get_array())[-1]
                self._maps.update((id(t), (im, *divmod(k, cols))) for k, t in enumerate(texts))

    def remove(self, artists) -> None:
        gone = {id(a) for a in artists}
        self.animated = [a for a in self.animated if id(a) not in gone]
        for g in self.groups or []:
            if any(id(a) in gone for a in g.animated):
                g.animated = [a for a in g.animated if id(a) not in gone]
                g.dirty = True           # their pixels must go
        for i in gone:
            self._cells.pop(i, None)
            self._maps.pop(i, None)

    def reset(self) -> None:
        self.animated, self.groups = [], None
        self._cells, self._maps, self._colours, self._footprints = {}, {}, {}, {}

    def watch(self) -> None:
        """Measure the footprint of every draw of each axes of the figure on the canvas
        (called before draws; an axes added later is watched from its first call)."""
        for ax in self.figure.axes:
            if not getattr(ax, "_vibkit_watched", False):
                ax.draw = self._watched(ax, ax.draw)
                ax._vibkit_watched = True

    def _watched(self, ax, draw):
        def watched(renderer):
            if renderer is not getattr(self.figure.canvas, "renderer", None):
                return draw(renderer)              # another renderer (savefig): not our canvas
            buf = np.asarray(renderer.buffer_rgba()).view(np.uint32)[..., 0]    # one word per pixel
            before = buf.copy()
            try:
                return draw(renderer)
            finally:
                changed = buf != before
                rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
                h = buf.shape[0]
                self._footprints[id(ax)] = ((int(cols[0]), h - int(rows[-1]) - 1, int(cols[-1]) + 1, h - int(rows[0]))
                                            if rows.size else None)
        return watched

    def _region(self, ax):
        """Pixel box of ``ax``: its area and its last footprint, padded."""
        box = self._pixel_box(ax.bbox)
        foot = self._footprints.get(id(ax), _UNKNOWN)
        if foot is _UNKNOWN:
            return None
        if foot is not None:
            r = self._renderer()
            box = _union(box, (max(0, foot[0] - PAD), max(0, foot[1] - PAD), min(int(r.width), foot[2] + PAD),
                               min(int(r.height), foot[3] + PAD)))
        return box

    def _group_of(self, artist):
        if self.groups is None or artist.axes is None:
            return None
        return next((g for g in self.groups if any(ax is artist.axes for ax in g.axes)), None)

    # -- complete draws ---------------------------------------------------------------------
    def after_complete_draw(self) -> None:
        """The figure has just been drawn without its animated artists: form the groups, keep
        their backgrounds, then draw the animated artists."""
        canvas = self.figure.canvas
        self.complete_draws += 1
        self.groups = self._form_groups()
        for g in self.groups or []:
            g.background = canvas.copy_from_bbox(_bbox(g.box))
        self._colours = {}
        self._draw(self.animated)

    def _renderer(self):
        return self.figure.canvas.get_renderer()

    def _pixel_box(self, bbox):
        """Integer pixel box (x0, y0, x1, y1) around a display ``bbox``, padded, in the figure."""
        r = self._renderer()
        return (max(0, int(np.floor(bbox.x0)) - PAD), max(0, int(np.floor(bbox.y0)) - PAD),
                min(int(r.width), int(np.ceil(bbox.x1)) + PAD), min(int(r.height), int(np.ceil(bbox.y1)) + PAD))

    def _figure_artists(self):
        """The figure's own artists besides its patch and axes (texts, legends, ...)."""
        fig = self.figure
        return [a for a in fig.get_children() if a is not fig.patch and all(a is not ax for ax in fig.axes)]

    def _form_groups(self):
        """Groups of the axes by their regions; one group of everything (the whole figure's
        background, and no axes drawn on their own) if the figure has artists of its own, an
        animated artist outside every axes or an axes whose footprint is unknown."""
        fig = self.figure
        self._axes = tuple(fig.axes)
        axes = [ax for ax in fig.axes if ax.get_visible()]
        regions = [self._region(ax) for ax in axes]
        groups = _merge([_Group([ax], box) for ax, box in zip(axes, regions) if box is not None])
        where = [next((g for g in groups if any(ax is a.axes for ax in g.axes)), None) for a in self.animated]
        self._plain_background()
        if self._figure_artists() or any(g is None for g in where) or any(b is None for b in regions):
            r = self._renderer()
            whole = _Group(fig.axes, (0, 0, int(r.width), int(r.height)))
            whole.animated = list(self.animated)
            self._blank = None
            return [whole]
        for a, g in zip(self.animated, where):
            g.animated.append(a)
        return groups

    def _plain_background(self) -> None:
        """The figure's colour as Agg paints it, for clearing a group's region (None unless
        the figure patch is visible, opaque and without edge)."""
        from matplotlib.colors import to_rgba

        patch = self.figure.patch
        rgba = to_rgba(patch.get_facecolor())
        edge = patch.get_linewidth() > 0 and to_rgba(patch.get_edgecolor())[3] > 0
        plain = patch.get_visible() and rgba[3] == 1.0 and not edge
        self._blank = np.floor(np.array(rgba) * 255 + 0.5).astype(np.uint8) if plain else None  # Agg's rounding

    # -- incremental frames -----------------------------------------------------------------
    def update(self, layout):
        """Compose the next frame from the last one: "axes" if some axes were drawn again,
        "animated" if only animated artists, None if that takes a complete draw instead (the
        canvas is then to be drawn whole).  ``layout()`` places the axes before any is drawn
        again and says whether one moved."""
        fig = self.figure
        if self.groups is None or tuple(fig.axes) != self._axes:
            return None
        if any(a.stale for a in self._figure_artists()):
            return None
        static = [g for g in self.groups if any(ax.stale for ax in g.axes)]
        if static and (self._blank is None or layout() or not self._draw_static(static)):
            return None
        canvas = fig.canvas
        for g in self.groups:
            if any(g is s for s in static) or not (g.dirty or any(a.stale for a in g.animated)):
                continue
            saved = {} if g.dirty else self._reusable_cells(g)
            canvas.restore_region(g.background)
            self._draw(g.animated, saved)
            g.dirty = False
        return "axes" if static else "animated"

    def _draw_static(self, static) -> bool:
        """Draw the axes of the ``static`` groups again, on their cleared regions; False
        (the canvas half drawn) if their new footprints reach another group."""
        fig, canvas = self.figure, self.figure.canvas
        self.watch()
        buf = np.asarray(canvas.buffer_rgba())
        h = buf.shape[0]
        for g in static:
            x0, y0, x1, y1 = g.box
            buf[h - y1:h - y0, x0:x1] = self._blank
        order = sorted(fig.axes, key=lambda a: a.zorder)            # a complete draw's order
        for ax in [ax for ax in order if any(ax is b for g in static for b in g.axes)]:
            fig.draw_artist(ax)
        others = [g for g in self.groups if all(g is not s for s in static)]
        for g in static:
            regions = [self._region(ax) for ax in g.axes]
            if any(r is None for r in regions):
                return False
            for r in regions:
                g.box = _union(g.box, r)
            if any(_intersects(g.box, o.box) for o in others):
                return False
        self.groups = others + _merge(list(static))
        self.static_draws += 1
        for g in self.groups:
            if any(ax is b for s in static for ax in s.axes for b in g.axes):
                g.background = canvas.copy_from_bbox(_bbox(g.box))
                g.dirty = False
                self._draw(g.animated)
        return True

    def _draw(self, artists, saved=None) -> None:
        fig, canvas = self.figure, self.figure.canvas
        for a in artists:
            region = saved.get(id(a)) if saved else None
            if region is not None:
                canvas.restore_region(region)
                continue
            fig.draw_artist(a)
            if getattr(a, "texts", None):
                self._colours[id(a)] = self._cell_colours(a)
            elif id(a) in self._maps:
                self._note_cell(a)

    # -- heat-map cells -----------------------------------------------------------------------
    @staticmethod
    def _cell_colours(im):
        return np.asarray(im.to_rgba(np.asarray(im.get_array(), float), bytes=True))

    def _cell_box(self, im, text):
        """Interior pixel box of the cell under ``text`` (at its centre), or None unless the
        cells are nearest-neighbour samples and the text lies inside the box."""
        shape = np.shape(im.get_array())
        left, right, bottom, top = im.get_extent()
        dx, dy = abs(right - left) / shape[1], abs(top - bottom) / shape[0]
        x, y = text.get_position()
        corners = im.axes.transData.transform([[x - dx / 2, y - dy / 2], [x + dx / 2, y + dy / 2]])
        (px0, py0), (px1, py1) = np.sort(corners, axis=0)
        box = (int(np.ceil(px0)) + 1, int(np.ceil(py0)) + 1, int(np.floor(px1)) - 1, int(np.floor(py1)) - 1)
        interp = im.get_interpolation()
        # "auto"/"antialiased" sample nearest when upsampling at least 3x
        if not (interp in ("nearest", "none") or (interp in ("auto", "antialiased")
                                                  and min(box[2] - box[0], box[3] - box[1]) >= 6)):
            return None
        ext = text.get_window_extent(self._renderer())
        inside = (box[0] <= ext.x0 - 1 and ext.x1 + 1 <= box[2] and box[1] <= ext.y0 - 1
                  and ext.y1 + 1 <= box[3])
        return box if inside else None

    def _note_cell(self, text) -> None:
        """After ``text`` was drawn on its heat map: the colour of its cell (its pixel box is
        found when first needed)."""
        im, row, col = self._maps[id(text)]
        colours = self._colours.get(id(im))
        if colours is None or colours.shape[:2] != np.shape(im.get_array()) or row >= colours.shape[0]:
            self._cells.pop(id(text), None)
            return
        string, pos = text.get_text(), tuple(text.get_position())
        known = self._cells.get(id(text))
        box = known[3] if known is not None and known[1] == string and known[2] == pos else _UNKNOWN
        self._cells[id(text)] = (text, string, pos, box, colours[row, col].copy())

    def _reusable_cells(self, group) -> dict:
        """Copies of the last frame's pixels of the cells whose text and cell colour are
        unchanged (keyed by the text's id)."""
        saved = {}
        canvas = self.figure.canvas
        maps = [a for a in group.animated if getattr(a, "texts", None) and id(a) in self._colours]
        for im in maps:
            colours = self._cell_colours(im)
            if colours.shape != self._colours[id(im)].shape:
                continue
            for t in im.texts:
                known = self._cells.get(id(t))
                if known is None or t.stale or known[0] is not t:
                    continue
                _, row, col = self._maps[id(t)]
                if not np.array_equal(colours[row, col], known[4]):
                    continue
                box = known[3]
                if box is _UNKNOWN:       # unchanged since drawn, so is its place
                    box = self._cell_box(im, t)
                    self._cells[id(t)] = known[:3] + (box,) + known[4:]
                if box is not None:
                    saved[id(t)] = canvas.copy_from_bbox(_bbox(box))
        return saved
