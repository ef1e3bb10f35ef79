"""Plots of MSTMM results (re-exported by :mod:`vibkit.plotting`, import them from there).

:func:`plot_characteristic` (a characteristic function with its roots and the mode-count
staircase) and :func:`plot_deflection` (a continuous deflection line of a 1-D chain) take
plain arrays; :func:`plot_static_fields` draws the deflection, rotation, bending moment and
shear of a static transverse response in four panels; :func:`plot_planar_shape` draws the
deformed shape of a planar chain over its undeformed structure.  Conventions as in :mod:`vibkit.plotting`: ``ax=None`` makes a fresh
figure in the figure context (:func:`vibkit.plotting.set_context`), nothing global is
touched, the artists are returned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array, option, positive_int
from ._plot_axes import axes_or_new as _axes
from ._plot_axes import integer_ticks, set_symlog, styled_twin
from ._plot_context import drawn_in_context, scaled
from ._plot_support import symlog_linthresh
from .errors import ParameterError, ShapeError
from .mstmm.sampling import PlanarDeflection, deflection_line

__all__ = ["CharacteristicPlot", "plot_characteristic", "DeflectionPlot", "plot_deflection",
           "PLANAR_SCALE_FRACTION", "PlanarShapePlot", "plot_planar_shape", "planar_scale",
           "StaticFieldsPlot", "plot_static_fields", "MIL_PER_RAD", "FIELD_UNITS"]


@dataclass(frozen=True)
class CharacteristicPlot:
    """Artists of :func:`plot_characteristic`: ``line`` (the function against omega),
    ``roots`` (markers on the zero line, or None) and ``counts`` (the staircase J(omega) on
    the right-hand axes ``count_axes``, or None)."""

    line: object
    roots: object
    counts: object
    count_axes: object


@drawn_in_context
def plot_characteristic(omega, values, ax=None, *, roots=None, counts=None,
                        yscale: str = "linear"):
    """A characteristic function f(omega) with its roots and the mode-count staircase.

    Parameters
    ----------
    omega : array_like, shape (nw,)
        Trial frequencies [rad/s], increasing.
    values : array_like, shape (nw,)
        Characteristic function at omega (e.g. a determinant; real).
    ax : matplotlib Axes, optional
    roots : array_like or ChainModes, optional
        Natural frequencies [rad/s] to mark on the zero line (a result of
        :func:`vibkit.mstmm.modes` gives its ``omega``).
    counts : array_like of int, shape (nw,), optional
        Number of natural frequencies below each omega (Wittrick-Williams count); drawn as a
        staircase on a second y axis.
    yscale : {"linear", "symlog"}
        "symlog" shows a function of huge dynamic range (a plain determinant) with its sign:
        linear within ±:func:`symlog_linthresh` (values), logarithmic beyond, labelled at 0
        and a few decades either side (:func:`symlog_ticks`).

    Returns
    -------
    CharacteristicPlot

    Raises
    ------
    ShapeError
        If values or counts do not match omega.

    Notes
    -----
    The natural frequencies are the roots of det U_all[B, A](omega) = 0; the count J(omega)
    steps by the multiplicity at each of them.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit.plotting import plot_characteristic
    >>> w = np.linspace(0.0, 4.0, 9)
    >>> from matplotlib.figure import Figure
    >>> p = plot_characteristic(w, np.cos(w), Figure().add_subplot(), roots=[np.pi / 2],
    ...                         counts=(w > np.pi / 2).astype(int))
    >>> print(p.roots.get_xdata().round(4), int(p.counts.get_ydata()[-1]))
    [1.5708] 1
    """
    option("yscale", yscale, ("linear", "symlog"))
    w = finite_array("omega", omega)
    v = finite_array("values", values)
    if w.ndim != 1 or v.shape != w.shape:
        raise ShapeError(f"values must have the shape of omega {w.shape}; got shape {v.shape}")
    ax = _axes(ax)
    (line,) = ax.plot(w, v, color="C0", label="characteristic function")
    ax.axhline(0.0, color="0.5", lw=scaled(0.8), zorder=0)
    root_line = None
    if roots is not None:
        r = np.atleast_1d(finite_array("roots", getattr(roots, "omega", roots)))
        (root_line,) = ax.plot(r, np.zeros_like(r), "o", color="C3", ms=scaled(6), label="roots", zorder=3)
    if yscale == "symlog":
        set_symlog(ax, symlog_linthresh(v), float(np.max(np.abs(v))))
    count_line = count_ax = None
    if counts is not None:
        c = finite_array("counts", counts)
        if c.shape != w.shape:
            raise ShapeError(f"counts must have the shape of omega {w.shape}; got shape {c.shape}")
        count_ax = styled_twin(ax, ax.twinx())
        (count_line,) = count_ax.step(w, c, where="post", color="C2", label="mode count J(ω)")
        count_ax.set_ylabel("modes below ω", color="C2")
        count_ax.set_ylim(-0.5, max(float(c.max()), 1.0) + 0.5)
        integer_ticks(count_ax.yaxis)         # a count of modes: whole numbers only
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("characteristic function")
    return CharacteristicPlot(line, root_line, count_line, count_ax)


@dataclass(frozen=True)
class DeflectionPlot:
    """Artists of :func:`plot_deflection`: the continuous ``line`` and the ``points`` markers."""

    line: object
    points: object


@drawn_in_context
def plot_deflection(x, y=None, ax=None, *, points=None, label: str | None = None,
                    ylabel: str | None = None):
    """A deflection line Y(x) of a chain, evaluated inside its elements.

    Parameters
    ----------
    x : array_like, shape (nx,), or an MSTMM result
        Position along the chain [m], non-decreasing (a repeated x, as at a spring of zero
        length, draws the jump in Y).  An AugmentedEigenvector or StateResponse (with
        ``y=None``) is sampled by :func:`deflection_line`, its points marked.
    y : array_like, shape (nx,)
        Deflection at x [m].
    ax : matplotlib Axes, optional
    points : (array_like, array_like), optional
        Positions and deflections of the connection points, drawn as squares in the line's
        colour; only the first call on an axes labels them "connection points" in a legend.
    label : str, optional
        Legend label of the line (its colour comes from the axes' colour cycle).
    ylabel : str, optional
        Default "deflection Y [m]", or "mode shape Y" for an AugmentedEigenvector.

    Returns
    -------
    DeflectionPlot

    Raises
    ------
    ShapeError
        If x and y differ in shape, or x decreases.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit.plotting import plot_deflection
    >>> x = np.linspace(0.0, 1.0, 5)
    >>> from matplotlib.figure import Figure
    >>> p = plot_deflection(x, x**2, ax=Figure().add_subplot(), points=([0.0, 1.0], [0.0, 1.0]))
    >>> print(p.line.get_ydata(), p.points.get_xdata())
    [0.     0.0625 0.25   0.5625 1.    ] [0. 1.]
    """
    if ylabel is None:
        ylabel = "mode shape Y" if type(x).__name__ == "AugmentedEigenvector" else "deflection Y [m]"
    if y is None and hasattr(x, "chain"):
        d = deflection_line(x)
        x, y, points = d.x, d.y, (d.x_points, d.y_points) if points is None else points
    elif y is None:
        raise ParameterError("y must be given unless x is an MSTMM result (AugmentedEigenvector, StateResponse)")
    xs = finite_array("x", x)
    ys = finite_array("y", y)
    if xs.ndim != 1 or ys.shape != xs.shape:
        raise ShapeError(f"y must have the shape of x {xs.shape}; got shape {ys.shape}")
    if np.any(np.diff(xs) < 0):
        i = int(np.flatnonzero(np.diff(xs) < 0)[0])
        raise ShapeError(f"x must be non-decreasing; x[{i}]={float(xs[i])!r} > x[{i + 1}]={float(xs[i + 1])!r}")
    ax = _axes(ax)
    (line,) = ax.plot(xs, ys, label=label)
    pts = None
    if points is not None:
        px = np.atleast_1d(finite_array("points[0]", points[0]))
        py = np.atleast_1d(finite_array("points[1]", points[1]))
        if px.shape != py.shape:
            raise ShapeError(f"points must be two arrays of equal shape; got {px.shape} and {py.shape}")
        seen = any(a.get_label() == "connection points" for a in ax.get_lines())
        (pts,) = ax.plot(px, py, "s", color=line.get_color(), ms=scaled(5),
                         label="_nolegend_" if seen else "connection points")
    ax.axhline(0.0, color="0.6", lw=scaled(0.8), zorder=0)
    ax.set_xlabel("position along the chain x [m]")
    ax.set_ylabel(ylabel)
    return DeflectionPlot(line, pts)



#: NATO mil per radian: 6400 mil in a full turn (not the 6000 or 6283 of other mils).
MIL_PER_RAD = 6400.0 / (2.0 * np.pi)

#: Units of :func:`plot_static_fields`: per field (Y, Theta, M, Q) the factor from SI and the label.
FIELD_UNITS = {
    "engineering": ((1e3, "deflection\nY [mm]"), (MIL_PER_RAD, "rotation\nΘ [mil]"),
                    (1e-3, "moment\nM [kN m]"), (1e-3, "shear\nQ [kN]")),
    "SI": ((1.0, "deflection\nY [m]"), (1.0, "rotation\nΘ [rad]"), (1.0, "moment\nM [N m]"),
           (1.0, "shear\nQ [N]")),
}


@dataclass(frozen=True)
class StaticFieldsPlot:
    """Artists of :func:`plot_static_fields`: the four ``axes`` (Y, Theta, M, Q), the field
    ``lines`` (one per axes), the sampled positions ``x`` [m] and ``values`` (4, nx) in the
    plotted units (NaN where a field is not drawn: M and Q inside rigid bodies)."""

    axes: tuple
    lines: tuple
    x: np.ndarray
    values: np.ndarray


def _static_samples(response, n_per_element: int):
    """Positions (nx,) and states (4, nx) along a transverse chain, with a mask (nx,) of the
    samples inside rigid bodies: members by ``response.at``, other elements by their end states
    (a rigid body's Y is linear and Theta constant between them; a support or a spring of zero
    length draws the jump at its position)."""
    xs, parts, body = [], [], []
    x0 = response.x
    for i, e in enumerate(response.chain.elements):
        if e.is_member:
            loc = np.linspace(0.0, e.L, n_per_element + 1)
            xs.append(x0[i] + loc)
            parts.append(response.at(i, loc))
            body.append(np.zeros(loc.size, bool))
        else:
            xs.append(x0[i:i + 2])
            parts.append(np.moveaxis(response.states[i:i + 2], 0, 1))
            body.append(np.full(2, type(e).__name__ == "RigidBody" and x0[i + 1] > x0[i]))
    return np.concatenate(xs), np.concatenate(parts, axis=1), np.concatenate(body)


@drawn_in_context
def plot_static_fields(response, axes=None, *, units: str = "engineering", n_per_element: int = 40,
                       label: str | None = None) -> StaticFieldsPlot:
    """Deflection, rotation, bending moment and shear force of a static transverse response
    along x, one panel each (top to bottom).

    Parameters
    ----------
    response : StateResponse
        Of :func:`vibkit.mstmm.static_response` on a transverse chain.
    axes : sequence of 4 matplotlib Axes, optional
        Default: a new figure of four panels sharing x.
    units : {"engineering", "SI"}
        ``"engineering"``: mm, mil (NATO: 6400 per turn, :data:`MIL_PER_RAD`), kN m and kN;
        ``"SI"``: m, rad, N m, N.
    n_per_element : int
        Samples inside each member.
    label : str, optional
        Legend label of the lines (for comparing responses on the same axes).

    Rigid bodies are shaded (labelled once, "rigid body"); inside them Y (linear) and Theta
    (constant) are drawn, M and Q are not: a body's internal forces are not states of the
    chain (with :func:`vibkit.mstmm.self_weight` the body's weight sits at its input point).
    Supports (Support elements and ends that hold Y: clamped, pinned) are dotted vertical lines.

    Returns
    -------
    StaticFieldsPlot

    Raises
    ------
    ParameterError
        Not a static StateResponse of a transverse chain; ``axes`` not four Axes.
    OptionError
        Unknown ``units``.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Beam(EI=2.0e6, rhoA=1.0, L=1.5)])                   # cantilever
    >>> s = tm.static_response(c, loads=[tm.PointLoad(at=1, F=-1000.0)])   # 1 kN down at the tip
    >>> p = plot_static_fields(s)               # tip: F L^3 / 3EI [mm]; root: F L [kN m], -F [kN]
    >>> print(round(p.values[0, -1], 4), round(p.values[2, 0], 3), round(p.values[3, 0], 3))
    -0.5625 -1.5 1.0
    >>> import matplotlib.pyplot as plt; plt.close(p.axes[0].figure)
    """
    from .mstmm.harmonic import StateResponse

    if not isinstance(response, StateResponse) or response.kind != "static":
        what = getattr(response, "kind", type(response).__name__)
        raise ParameterError(f"response must be a static StateResponse (tm.static_response); got {what!r}")
    if response.chain.kind != "transverse":
        raise ParameterError(f"plot_static_fields draws Y, Theta, M, Q of a transverse chain; got a "
                             f"{response.chain.kind} chain")
    units = option("units", units, tuple(FIELD_UNITS))
    n_per_element = positive_int("n_per_element", n_per_element)
    if axes is None:
        from ._plot_context import subplots

        axes = subplots(4, 1, size=(7.5, 7.2), sharex=True)[1]
    axes = tuple(np.ravel(np.asarray(axes, dtype=object)))
    if len(axes) != 4:
        raise ParameterError(f"axes must be 4 matplotlib Axes (Y, Theta, M, Q); got {len(axes)}")
    axes = tuple(_axes(a) for a in axes)
    x, z, body = _static_samples(response, n_per_element)
    values = np.array([f * z[k] for k, (f, _) in enumerate(FIELD_UNITS[units])])
    values[2:, body] = np.nan
    chain = response.chain
    bodies = [(response.x[i], response.x[i + 1]) for i, e in enumerate(chain.elements)
              if type(e).__name__ == "RigidBody" and response.x[i + 1] > response.x[i]]
    held = [response.x[i] for i, e in enumerate(chain.elements) if e.grounding == "rigid"]
    kd = chain.kind_info
    held += [response.x[0]] if 0 in kd.fixed(chain.left) else []       # ends holding Y
    held += [response.x[-1]] if 0 in kd.fixed(chain.right) else []
    lines = []
    for k, ax in enumerate(axes):
        (line,) = ax.plot(x, values[k], label=label)
        lines.append(line)
        ax.axhline(0.0, color="0.6", lw=scaled(0.8), zorder=0)
        for j, (a, b) in enumerate(bodies):
            ax.axvspan(a, b, color="0.88", zorder=-1, label="rigid body" if (j == 0 and k == 0) else "_nolegend_")
        for j, xh in enumerate(held):
            ax.axvline(xh, color="0.4", ls=":", lw=scaled(1.0), zorder=0,
                       label="support" if (j == 0 and k == 0) else "_nolegend_")
        ax.set_ylabel(FIELD_UNITS[units][k][1])
    axes[-1].set_xlabel("position along the chain x [m]")
    return StaticFieldsPlot(axes, tuple(lines), x, values)


#: Auto scale of :func:`plot_planar_shape`: the largest displacement drawn is this fraction of
#: the structure's size (the diagonal of its bounding box).
PLANAR_SCALE_FRACTION = 0.15


@dataclass(frozen=True)
class PlanarShapePlot:
    """Artists of :func:`plot_planar_shape`: the ``deformed`` line, the ``undeformed`` one (or
    None), the deformed connection ``points``; the ``scale`` on the displacements and the
    :class:`PlanarDeflection` drawn (at one time)."""

    deformed: object
    undeformed: object
    points: object
    scale: float
    deflection: PlanarDeflection


@drawn_in_context
def plot_planar_shape(deflection, ax=None, *, scale=None, undeformed: bool = True,
                      label: str | None = None, time_index: int | None = None):
    """The deformed shape of a planar chain over its undeformed structure (equal aspect, m).

    ``deflection`` is a :class:`PlanarDeflection` or a result of a planar chain
    (AugmentedEigenvector, StateResponse, TransientResponse; sampled by
    :func:`deflection_line`); ``time_index`` picks the time of a result over time (required
    then, refused otherwise).  ``scale`` multiplies the displacements; by default the
    largest one is drawn as :data:`PLANAR_SCALE_FRACTION` of the structure's size (the
    diagonal of its bounding box), or 1.0 when nothing moves or the structure has no extent.
    ``undeformed`` draws the structure thin and grey; ``label`` names the deformed line.

    Returns a :class:`PlanarShapePlot`: ``deformed.get_data()`` is
    ``deflection.deformed(scale)``, ``points`` the deformed connection points, ``undeformed``
    draws ``deflection.xy``.  Raises ParameterError for a 1-D chain's result (use
    :func:`plot_deflection`), a bad ``scale`` or ``time_index``.

    >>> from vibkit import mstmm as tm
    >>> from matplotlib.figure import Figure
    >>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=2.0, EA=100.0, angle=0.5)], kind="planar")
    >>> p = plot_planar_shape(tm.modes(c, n=1)[0], Figure().add_subplot())
    >>> print(round(p.scale * float(np.hypot(p.deflection.X, p.deflection.Y).max()), 6))
    0.3
    """
    from ._checks import scalar

    d = _planar_snapshot(deflection, time_index)
    c = planar_scale(d) if scale is None else scalar("scale", scale)
    ax = _axes(ax)
    under = ax.plot(*d.xy.T, color="0.6", lw=scaled(1.0), label="_nolegend_")[0] if undeformed else None
    (line,) = ax.plot(*d.deformed(c), lw=scaled(2.0), label=label)
    (pts,) = ax.plot(*d.deformed(c, points=True), "s", color=line.get_color(), ms=scaled(5),
                     label="_nolegend_")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return PlanarShapePlot(line, under, pts, float(c), d)


def planar_scale(deflection: PlanarDeflection) -> float:
    """The auto scale of :func:`plot_planar_shape` (and the planar explorers): the factor that
    draws the largest displacement ``|(X, Y)|`` of ``deflection`` (over every time, if it has a
    time axis) as :data:`PLANAR_SCALE_FRACTION` of the structure's size, the diagonal of its
    bounding box; 1.0 when nothing moves or the structure has no extent.

    >>> from vibkit.mstmm.sampling import PlanarDeflection
    >>> xy = np.array([[0.0, 0.0], [3.0, 4.0]])
    >>> planar_scale(PlanarDeflection(xy, np.array([0.0, 0.1]), np.zeros(2), xy, np.zeros(2), np.zeros(2)))
    7.5
    """
    amp = float(np.max(np.hypot(deflection.X, deflection.Y)))
    size = float(np.hypot(*np.ptp(deflection.xy, axis=0)))
    return PLANAR_SCALE_FRACTION * size / amp if amp > 0 and size > 0 else 1.0


def _planar_snapshot(obj, time_index) -> PlanarDeflection:
    """``obj`` as a PlanarDeflection at one time (``time_index`` of a response over time)."""
    if not isinstance(obj, PlanarDeflection):
        chain = getattr(obj, "chain", None)
        if chain is None or not chain.kind_info.planar:
            got = type(obj).__name__ if chain is None else f"a result of a {chain.kind} chain (use plot_deflection)"
            raise ParameterError(f"deflection must be a PlanarDeflection or a result of a planar chain; got {got}")
        obj = deflection_line(obj)
    nt = np.shape(obj.X)[1] if np.ndim(obj.X) == 2 else None
    if time_index is None and nt is None:
        return obj
    if nt is None or isinstance(time_index, bool) or not isinstance(time_index, (int, np.integer)) \
            or not -nt <= time_index < nt:
        want = "no time_index (it has no time axis)" if nt is None else f"an integer time_index in [{-nt}, {nt})"
        raise ParameterError(f"this deflection takes {want}; got time_index={time_index!r}")
    i = int(time_index)
    return PlanarDeflection(obj.xy, obj.X[:, i], obj.Y[:, i], obj.xy_points, obj.X_points[:, i], obj.Y_points[:, i])
