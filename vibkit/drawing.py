"""Drawings of vibkit models: lumped chains and MSTMM chains as mechanical sketches.

:func:`draw` draws a :class:`~vibkit.System` made by the builders (:func:`vibkit.chain`,
:func:`vibkit.torsional_chain`, :func:`vibkit.freight_cars` and the models built on them;
they attach a :class:`~vibkit.schematic.Schematic`) or a :class:`vibkit.mstmm.Chain` of any
kind: hatched walls, zig-zag springs, dashpots, blocks for masses, disks, beams and rods as
thick lines, rigid bodies, supports (pins, rollers, clamps) and loads as arrows.  With
``displacement`` it draws a deformed configuration; :mod:`vibkit.animation` moves the same
artists frame by frame.  The lecture's chain::

    |--k1--[m1]--k2--[m2]--k3--[m3]

Every artist has a ``gid`` naming what it is (``"mass 0"``, ``"spring 1"``, ``"damper 1"``,
``"wall left"``, ``"beam 0"``, ``"support 2"``, ``"load 0"``, ...; lumped chains number
masses and springs from 0 in the builders' layout, MSTMM chains by element index), so a
notebook can restyle one and a test can find it.

Drawing units: a lumped chain puts mass ``i`` at ``x = i + 1`` (walls at 0 and ``n + 1``); an
MSTMM chain draws members and rigid bodies at their length [m] and gives every spring in the
chain a short gap of its own.  ``scale`` turns a displacement into drawing units
(translations, drawing units per m) or into the drawn angle of a twist (torsional chains,
rad per rad, shown by the rim markers of the disks); by default the largest displacement is
drawn as :data:`DEFORM_FRACTION` of the spacing of the masses (of the chain's extent for an
MSTMM chain), or the largest twist as :data:`TWIST_ANGLE`.

Examples
--------
>>> import vibkit as vk
>>> from matplotlib.figure import Figure
>>> ax = Figure().add_subplot()
>>> s = vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])
>>> X = vk.modes(s).shapes
>>> ax = vk.drawing.draw(s, ax, displacement=X[:, 0], scale=0.2)
>>> sorted(p.get_gid() for p in ax.patches)
['mass 0', 'mass 1', 'mass 2']
>>> x3 = vk.drawing.centre(ax, "mass 2")[0]           # mass 3 drawn at x = 3, moved by 0.2 X[2, 0]
>>> print(round(x3 - 3.0, 6), round(0.2 * X[2, 0], 6))
0.147395 0.147395
"""

from __future__ import annotations

import numpy as np

from . import drawing_symbols as sym
from ._checks import finite_array, scalar
from ._plot_axes import axes_or_new
from .errors import ModelError, ShapeError

__all__ = ["draw", "Scene", "scene", "centre", "check_displacement", "DEFORM_FRACTION", "TWIST_ANGLE"]

#: Largest translation drawn, as a fraction of the mass spacing (lumped) or extent (MSTMM).
DEFORM_FRACTION = 0.3
#: Largest twist drawn [rad] (torsional chains: the rim markers of the disks).
TWIST_ANGLE = np.pi / 3

#: Gap [pt] between a name and the edge of its symbol (beyond half the symbol's line width).
LABEL_GAP = 2.5
#: Line width [pt, notebook context] of a torsional chain's shaft segment.
SHAFT_LW = 3.5
#: Height of a row of names, in font sizes (text box plus a gap between rows).
LABEL_LINE = 1.35

INK = "0.15"
MASS_COLOR = "#9ecae1"
BODY_COLOR = "#fdd0a2"


def figure_context(ax):
    """Make artists of ``ax`` inside the figure context it was made in (fonts, line widths;
    :func:`vibkit.plotting.set_context`), or the current one for an axes vibkit did not make."""
    from ._plot_context import using_context

    return using_context(getattr(ax, "_vibkit_context", None))


def scaled(width: float) -> float:
    """A line width or marker size [pt] designed for the "notebook" context, in the current one."""
    from ._plot_context import scaled as in_context

    return in_context(width)


def _sub(i: int) -> str:
    """``i`` in Unicode subscript digits (plain text: no mathtext parsing in every frame)."""
    return str(i).translate(str.maketrans("0123456789", "\u2080\u2081\u2082\u2083\u2084\u2085\u2086\u2087\u2088\u2089"))


class Scene:
    """The artists of a drawing and how each moves with the drawn displacement.

    ``update(d)`` moves every artist to the drawn (already scaled) displacement ``d``;
    ``auto_scale(u)`` is the default ``scale`` for the displacement ``u``; ``drawn(u, scale)``
    is the drawn displacement (``scale * u`` in the scene's own layout).
    """

    def __init__(self, ax, own_figure: bool = False):
        self.ax = ax
        self.own_figure = own_figure     # made here: sized to the drawing in finish()
        self._items = []

    def line(self, gid: str, geometry, *, static: bool = False, **style):
        """A polyline artist whose vertices ``geometry(d)`` gives (NaN rows split it)."""
        from matplotlib.lines import Line2D

        style = {"color": INK, "lw": 1.4, "solid_capstyle": "round", **style}
        style["lw"] = scaled(style["lw"])
        if "ms" in style:
            style["ms"] = scaled(style["ms"])
        xy = geometry(None)
        art = Line2D(xy[:, 0], xy[:, 1], gid=gid, **style)
        self.ax.add_line(art)
        if not static:
            self._items.append((art, geometry, False))
        return art

    def patch(self, gid: str, geometry, *, static: bool = False, **style):
        """A closed polygon artist whose corners ``geometry(d)`` gives."""
        from matplotlib.patches import Polygon

        style = {"facecolor": MASS_COLOR, "edgecolor": INK, "lw": 1.4, "zorder": 3, **style}
        style["lw"] = scaled(style["lw"])
        art = Polygon(geometry(None), closed=True, gid=gid, **style)
        self.ax.add_patch(art)
        if not static:
            self._items.append((art, geometry, True))
        return art

    def label(self, text: str, xy, *, below: bool = False, lw: float = 1.4, row: int = 0, **style):
        """A name just above (``below``: just below) the point ``xy`` on a symbol's edge.

        The gap is set in points, not drawing units: half the symbol's line width ``lw``
        (notebook-context points, :func:`scaled`) plus :data:`LABEL_GAP`, plus ``row`` lines
        of text, so that the text clears the symbol (and a row of names nearer to it) however
        large the font is against the drawing (many masses, the lecture context, a small axes
        of the user's)."""
        from matplotlib.font_manager import FontProperties

        style = {"ha": "center", "va": "top" if below else "bottom", "fontsize": "medium", "color": INK,
                 **style}
        line = LABEL_LINE * FontProperties(size=style["fontsize"]).get_size_in_points()
        gap = 0.5 * scaled(lw) + scaled(LABEL_GAP) + row * line
        return self.ax.annotate(text, xy, xytext=(0.0, -gap if below else gap), textcoords="offset points",
                                **style)

    def update(self, d) -> list:
        """Move the artists to the drawn displacement ``d``; return the artists moved."""
        moved = []
        for art, geometry, is_patch in self._items:
            xy = geometry(d)
            if is_patch:
                art.set_xy(xy)
            else:
                art.set_data(xy[:, 0], xy[:, 1])
            moved.append(art)
        return moved

    def finish(self, limits) -> None:
        (x0, x1), (y0, y1) = limits
        self.ax.set_xlim(x0, x1)
        self.ax.set_ylim(y0, y1)
        self.ax.set_aspect("equal")
        self.ax.set_axis_off()
        if self.own_figure:         # the drawing's aspect at the width the figure was made
            height = float(np.clip(6.4 * (y1 - y0) / (x1 - x0), 1.6, 4.8))
            width = float(self.ax.figure.get_size_inches()[0])
            self.ax.figure.set_size_inches(width, height * width / 6.4)


class _LumpedScene(Scene):
    """A chain of the builders: masses at x = 1 .. n, walls at 0 and n + 1."""

    HALF = 0.2          # half size of a block
    ZIGZAG = 0.16       # width of a spring's teeth
    DASHPOT = 0.12      # width of a dashpot's cylinder
    DISK = (0.06, 0.35)  # half width and half height of a disk seen edge-on

    def __init__(self, ax, sch, dofs, labels: bool, own_figure: bool = False):
        super().__init__(ax, own_figure)
        self.sch, self.n, self.twist = sch, sch.n, sch.kind == "torsional"
        self.dofs = dofs
        n, X = self.n, np.arange(1, self.n + 1, dtype=float)
        damped = sch.dampers is not None and any(c > 0 for c in sch.dampers)
        hw = self.DISK[0] if self.twist else self.HALF
        off = (lambda d, i: 0.0 if d is None or self.twist else float(d[i]))  # noqa: E731
        for i in range(n):
            if self.twist:
                hh = self.DISK[1]
                self.patch(f"mass {i}", lambda d, i=i: sym.rectangle((X[i], 0.0), hw, hh), static=True)
                self.line(f"marker {i}", lambda d, i=i: np.array(
                    [[X[i], hh * np.sin(0.0 if d is None else d[i])]]),
                    ls="none", marker="o", ms=6, color="C3", zorder=4)
            else:
                self.patch(f"mass {i}", lambda d, i=i: sym.rectangle((X[i] + off(d, i), 0.0), hw, hw))
            if labels:       # above the block's top edge (the disk's rim); over the springs' names
                self.label(("J" if self.twist else "m") + _sub(i + 1), (X[i], self.DISK[1] if self.twist else hw),
                           row=1 if damped and not self.twist else 0)

        def end(d, i, side):        # where a link meets mass i (None: the wall) on its `side`
            if i is None:
                return 0.0 if side < 0 else n + 1.0
            return X[i] + off(d, i) - side * hw

        y_spring, y_damper = (0.1, -0.1) if damped and not self.twist else (0.0, -0.2)
        for k, (i, j) in enumerate(sch.links()):
            mid = 0.5 * (end(None, i, -1) + end(None, j, 1))
            if sch.springs[k] > 0:
                if self.twist:
                    self.line(f"spring {k}", lambda d, i=i, j=j: np.array(
                        [[end(d, i, -1), 0.0], [end(d, j, 1), 0.0]]), lw=SHAFT_LW)
                else:
                    self.line(f"spring {k}", lambda d, i=i, j=j: sym.zigzag(
                        (end(d, i, -1), y_spring), (end(d, j, 1), y_spring), self.ZIGZAG))
                if labels:   # beside the teeth (the shaft): above if a dashpot is below, else below
                    name = "k" + ("\u209c" if self.twist else "") + _sub(k + 1)
                    edge = 0.0 if self.twist else 0.5 * self.ZIGZAG
                    self.label(name, (mid, y_spring + (edge if damped else -edge)), below=not damped,
                               lw=SHAFT_LW if self.twist else 1.4)
            if damped and sch.dampers[k] > 0:
                self.line(f"damper {k}", lambda d, i=i, j=j: sym.dashpot(
                    (end(d, i, -1), y_damper), (end(d, j, 1), y_damper), self.DASHPOT))
                if labels:   # below the cylinder
                    self.label("c" + _sub(k + 1), (mid, y_damper - 0.5 * self.DASHPOT), below=True)
        size = 2.2 * self.DISK[1] if self.twist else 0.8
        if sch.left == "fixed":
            self.line("wall left", lambda d: sym.wall((0.0, 0.0), (1.0, 0.0), size), static=True)
        if sch.right == "fixed":
            self.line("wall right", lambda d: sym.wall((n + 1.0, 0.0), (-1.0, 0.0), size), static=True)
        self.finish(((-0.45, n + 1.45), (-0.75, 0.75)))

    def _values(self, u):
        u = finite_array("displacement", u)
        if u.shape != (self.n,):
            raise ShapeError(f"displacement must have shape ({self.n},), one entry per DOF "
                             f"{self.dofs}; got shape {u.shape}")
        return u

    def drawn(self, u, scale):
        return scale * self._values(u)

    def auto_scale(self, u) -> float:
        top = float(np.max(np.abs(self._values(u))))
        target = TWIST_ANGLE if self.twist else DEFORM_FRACTION
        return target / top if top > 0 else 1.0


def scene(model, ax=None, *, loads=(), labels=True, n_per_member: int = 24) -> Scene:
    """The :class:`Scene` of ``model`` (undeformed), drawn into ``ax`` (a new figure in the
    figure context of :mod:`vibkit.plotting` if None, sized to the drawing)."""
    from .mstmm.chain import Chain
    from .system import System

    if isinstance(model, System):
        from .schematic import schematic_of

        sch = schematic_of(model)
        if sch is None:
            raise ModelError(
                "model is a System without a schematic: only the systems the builders make "
                "(vk.chain, vk.torsional_chain, vk.freight_cars and the models built on them) "
                "record what they are made of; this one was built from matrices")
        if loads:
            raise ModelError("loads= applies to MSTMM chains; a lumped System takes none")
        if not isinstance(labels, (bool, np.bool_)):
            from .errors import OptionError

            raise OptionError("labels must be a bool for a lumped System (names of the masses, springs "
                              f"and dampers on or off); got {type(labels).__name__}")
    elif not isinstance(model, Chain):
        raise ModelError(f"model must be a vibkit System made by the builders or a vibkit.mstmm.Chain; "
                         f"got {type(model).__name__}")
    else:                           # every check before a figure or an artist is made
        from ._checks import positive_int
        from .mstmm.loads import check_loads

        from .drawing_chain import check_labels

        loads = check_loads(model, loads)
        check_labels(model, labels)
        positive_int("n_per_member", n_per_member)
        if model.kind_info.planar and not np.any(np.ptp(model.point_positions(), axis=0)):
            raise ModelError("model has no extent to draw: the points of the planar chain all coincide")
    own = ax is None
    ax = axes_or_new(ax)
    with figure_context(ax):
        if isinstance(model, System):
            return _LumpedScene(ax, sch, model.dofs, labels, own)
        from .drawing_chain import ChainScene

        return ChainScene(ax, model, loads=loads, labels=labels, n_per_member=n_per_member, own_figure=own)


def draw(model, ax=None, *, displacement=None, scale=None, loads=(), labels=True):
    """Draw a lumped chain or an MSTMM chain as a mechanical sketch; return the Axes.

    Parameters
    ----------
    model : System or vibkit.mstmm.Chain
        A System made by the builders (it carries a schematic), or any MSTMM chain.
    ax : matplotlib Axes, optional
        Drawn into; a fresh figure when None.
    displacement : optional
        Draw the deformed configuration.  A System: the DOF values, shape ``(n,)`` (e.g.
        ``modes.shapes[:, r]``).  A chain: anything with states along the chain (a mode
        ``tm.modes(chain)[r]``, a :class:`~vibkit.mstmm.StateResponse`; complex amplitudes
        give their real part).
    scale : float, optional
        Drawing units per unit of displacement (module docstring); default automatic.
    loads : sequence of PointLoad / UniformLoad, optional
        MSTMM chains: drawn as arrows (a moment as a curved arrow).
    labels : bool or dict
        A lumped chain: True names the masses, springs and dampers (m₁, k₁, c₁, ...).  An MSTMM
        chain: a mapping {element index: name} writes each name just above its element's symbol
        (e.g. ``{0: "K", 1: "m", 2: "EI"}``; mathtext is fine), a value ``(name, "below")``
        just below it; a bool names nothing.

    Raises
    ------
    ModelError
        ``model`` is neither (or a System without a schematic), or ``loads`` do not fit it.
    OptionError
        ``labels`` is not a bool (a lumped chain), or not a bool or a mapping of element indices
        to str (an MSTMM chain).
    ShapeError, NotFiniteError
        ``displacement`` does not match the model.
    ParameterError
        ``scale`` is not a finite number.
    """
    if scale is not None:
        scale = scalar("scale", scale)
    if displacement is not None:
        check_displacement(model, displacement)
    sc = scene(model, ax, loads=loads, labels=labels)
    if displacement is not None:
        u = sc.field(displacement) if hasattr(sc, "field") else displacement
        sc.update(sc.drawn(u, sc.auto_scale(u) if scale is None else scale))
    return sc.ax


def check_displacement(model, displacement) -> None:
    """Raise unless ``displacement`` fits ``model`` (as :func:`draw` takes it)."""
    from .system import System

    if isinstance(model, System):
        u = finite_array("displacement", displacement)
        if u.shape != (model.n,):
            raise ShapeError(f"displacement must have shape ({model.n},), one entry per DOF "
                             f"{model.dofs}; got shape {u.shape}")
        return
    from .drawing_chain import ChainField, check_source

    if not isinstance(displacement, ChainField):
        check_source(model, displacement)


def centre(ax, gid: str) -> np.ndarray:
    """Centre ``(x, y)`` of the patch (mean of its corners) or line (mean of its finite
    vertices) named ``gid`` in ``ax``; for notebooks and tests."""
    for art in list(ax.patches) + list(ax.lines):
        if art.get_gid() == gid:
            xy = art.get_xy() if hasattr(art, "get_xy") else art.get_xydata()
            xy = np.asarray(xy, float)
            if hasattr(art, "get_xy"):
                xy = xy[:-1] if len(xy) > 1 and np.all(xy[0] == xy[-1]) else xy
            return np.nanmean(xy, axis=0)
    raise ModelError(f"gid {gid!r} names no artist of this drawing")
