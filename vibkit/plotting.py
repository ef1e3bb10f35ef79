"""Plots of vibkit results.  matplotlib is imported only here, in :mod:`vibkit.plotting_mstmm`
(the MSTMM plots, re-exported here), :mod:`vibkit._plot_axes` and the explorers.

Every function takes ``ax=None`` (a fresh pyplot figure when None), draws into that axes
only, never calls ``plt.show()`` or changes rcParams, and returns the artists it drew (one
artist, a list, or a frozen dataclass naming them) for a notebook, widget or test to use.

Figure context: :func:`set_context` ("notebook", "lecture", "print"; or for a block,
``with context("lecture"):``) sets the size, dpi, fonts and lines of every figure vibkit
makes: these plots, the explorers and :func:`subplots` (``plt.subplots`` in the context);
what the plots draw into an axes of yours takes the context's fonts and lines too.

Classic MDOF: :func:`plot_modes`, :func:`plot_response`, :func:`plot_orthogonality`,
:func:`plot_frf`, :func:`plot_expansion`.  MSTMM (defined in :mod:`vibkit.plotting_mstmm`,
imported from here): :func:`plot_characteristic` (a characteristic function with its roots and
the mode-count staircase), :func:`plot_deflection` (a continuous deflection line of a chain)
and :func:`plot_planar_shape` (the deformed shape of a planar chain over the undeformed one).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array, option
from ._plot_axes import annotation_size
from ._plot_axes import axes_or_new as _axes
from ._plot_axes import integer_ticks, set_symlog  # noqa: F401  (re-exported)
from ._plot_context import (  # noqa: F401  (re-exported)
    CONTEXTS,
    LEGIBLE_PX,
    FigureContext,
    context,
    drawn_in_context,
    get_context,
    rc_params,
    scaled,
    set_context,
    style_axes,
    subplots,
)
from ._plot_support import (  # noqa: F401
    NORMALIZED_TITLE,
    SYMLOG_DECADES,
    contrast_color,
    dof_quantity,
    max_off_diagonal,
    normalized_matrix,
    symlog_linthresh,
    symlog_ticks,
)
from .errors import ParameterError, ShapeError
from .modal import Expansion, truncated_expansion  # noqa: F401  (re-exported)
from .mstmm.sampling import DeflectionLine, PlanarDeflection, deflection_line  # noqa: F401  (re-exported)
from .animation import animate_mode, animate_response  # noqa: F401  (re-exported)
from .plotting_frf import (  # noqa: F401  (re-exported)
    BodePlot,
    MagnificationPlot,
    NyquistPlot,
    plot_bode,
    plot_convergence,
    plot_mac,
    plot_magnification,
    plot_nyquist,
)
from .plotting_mstmm import (  # noqa: F401  (re-exported)
    PLANAR_SCALE_FRACTION,
    CharacteristicPlot,
    DeflectionPlot,
    PlanarShapePlot,
    StaticFieldsPlot,
    planar_scale,
    plot_characteristic,
    plot_deflection,
    plot_planar_shape,
    plot_static_fields,
)

__all__ = ["plot_modes", "plot_response", "plot_orthogonality", "plot_frf", "plot_expansion",
           "plot_magnification", "plot_bode", "plot_nyquist", "plot_mac", "plot_convergence",
           "MagnificationPlot", "BodePlot", "NyquistPlot", "StaticFieldsPlot",
           "plot_characteristic", "plot_deflection", "plot_static_fields", "plot_planar_shape", "planar_scale",
           "deflection_line", "truncated_expansion", "normalized_matrix", "Expansion", "ExpansionPlot",
           "CharacteristicPlot", "DeflectionPlot", "PlanarShapePlot", "DeflectionLine", "PlanarDeflection",
           "contrast_color", "cell_texts", "update_cell_texts", "symlog_linthresh", "symlog_ticks",
           "set_symlog", "dof_quantity", "max_off_diagonal", "NORMALIZED_TITLE", "SYMLOG_DECADES",
           "PLANAR_SCALE_FRACTION", "set_context", "get_context", "context", "subplots", "rc_params",
           "style_axes", "scaled", "FigureContext", "CONTEXTS", "LEGIBLE_PX", "integer_ticks",
           "NUMBERS_LEFT_OUT"]

_FRF_UNITS = {"receptance": "m/N", "mobility": "m/(N s)", "accelerance": "m/(N s²)"}


def _mode_indices(n: int, modes_to_plot) -> list[int]:
    if modes_to_plot is None:
        return list(range(n))
    if isinstance(modes_to_plot, (int, np.integer)) and not isinstance(modes_to_plot, bool):
        modes_to_plot = [modes_to_plot]
    out = []
    for r in modes_to_plot:
        if isinstance(r, bool) or not isinstance(r, (int, np.integer)) or not 0 <= r < n:
            raise ParameterError(f"modes_to_plot must hold mode indices in [0, {n}); got {r!r}")
        out.append(int(r))
    if not out:
        raise ParameterError("modes_to_plot must select at least one mode; got an empty sequence")
    return out


def mode_label(omega: float, r: int, rigid: bool = False) -> str:
    """Legend text of mode ``r`` (0-based) with its frequency in rad/s and Hz."""
    if rigid:
        return f"mode {r + 1}: rigid body (ω = 0)"
    return f"mode {r + 1}: ω = {omega:.4g} rad/s ({omega / (2 * np.pi):.4g} Hz)"


#: Title note of a heat map whose numbers would not be legible in its cells.
NUMBERS_LEFT_OUT = "numbers left out: cells too small to read them"


def _cell_text(v) -> str:
    return f"{np.round(v, 2) + 0.0:.2f}"


def update_cell_texts(im) -> None:
    """Set the cell texts ``im.texts`` (from :func:`cell_texts`) to the entries of
    ``im.get_array()`` (2 decimals), each white on a dark cell and black on a light one."""
    a = np.asarray(im.get_array(), float)
    colors = contrast_color(im.cmap(im.norm(a)))
    for t, v, c in zip(im.texts, a.ravel(), np.ravel(colors)):
        t.set_text(_cell_text(v))    # marks the text stale only if it changed
        if t.get_color() != c:
            t.set_color(c)


def cell_texts(im, *, fontsize=None, widest: str | None = None, force: bool = False) -> list:
    """Write every entry of the image ``im`` in its cell; the texts are stored in ``im.texts``
    (row by row) and kept up to date by :func:`update_cell_texts`.

    ``fontsize`` None: the figure context's annotation size, smaller where the cells need it
    down to :data:`LEGIBLE_PX` (:func:`vibkit._plot_axes.annotation_size`, for the text
    ``widest``, default the widest entry now); if even that does not fit, no texts
    (``im.texts == []``) unless ``force`` (then at the legible size).  ``im.numbers_left_out``
    says whether they were left out.
    """
    a = np.asarray(im.get_array())
    k = a.shape[0]
    fs = fontsize
    if fs is None:
        widest = widest or max((_cell_text(v) for v in np.ravel(a)), key=len, default="0.00")
        fs = annotation_size(im, widest)
        if fs is None and not force:
            im.texts, im.numbers_left_out = [], True
            return im.texts
        fs = fs or get_context().points(LEGIBLE_PX)
    im.numbers_left_out = False
    im.texts = [im.axes.text(j, i, "", ha="center", va="center", fontsize=fs)
                for i in range(k) for j in range(a.shape[1])]
    update_cell_texts(im)
    return im.texts


def finish_heatmap(im, title: str, *, colorbar: bool, annotate, widest: str | None) -> None:
    """The common end of a heat-map plot: its colour bar, and the cell numbers
    (:func:`cell_texts`; ``annotate`` True forces them, False leaves them out, None decides by
    legibility) measured where the figure's layout puts the cells, with the title saying so
    where they are left out."""
    if colorbar:
        im.axes.figure.colorbar(im, ax=im.axes, shrink=0.8)
    im.texts, im.numbers_left_out = [], False
    if annotate is False:
        return
    fig = im.axes.figure
    engine = fig.get_layout_engine()
    if engine is not None and getattr(engine, "adjust_compatible", True) is False:
        engine.execute(fig)                  # the cells' size where the layout puts them
    cell_texts(im, widest=widest, force=annotate is True)
    if im.numbers_left_out:
        im.axes.set_title(f"{title}\n({NUMBERS_LEFT_OUT})")


@drawn_in_context
def plot_modes(modes, ax=None, *, modes_to_plot=None, marker: str = "o", legend: bool = True):
    """Plot mode shapes against the DOF number, frequencies in the legend.

    Parameters
    ----------
    modes : vibkit.Modes
        Result of :func:`vibkit.modes`.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when None.
    modes_to_plot : int or sequence of int, optional
        0-based indices of the modes to draw (default: all).
    marker : str
        Marker at each DOF (the masses).
    legend : bool
        Add a legend with each mode's frequency: to the right of the axes when the figure has a
        layout engine to make room for it (``layout="constrained"``, as with ``ax=None``),
        otherwise inside at the place that covers the least data.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per plotted mode; ``lines[i].get_ydata()`` is ``modes.shapes[:, r]``, the
        x data is the DOF number 1 .. n (tick labels are the DOF names).

    Raises
    ------
    ParameterError
        If ``modes`` is not a :class:`vibkit.Modes`, or an index is out of range.

    Notes
    -----
    Mode ``r`` satisfies ``K X_r = omega_r^2 M X_r``; the scaling is ``modes.normalization``.

    Examples
    --------
    >>> import vibkit as vk
    >>> from vibkit.plotting import plot_modes
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]), normalize="first")
    >>> from matplotlib.figure import Figure
    >>> lines = plot_modes(m, Figure().add_subplot(), modes_to_plot=[0])   # or ax=None
    >>> print(lines[0].get_ydata().round(4), lines[0].get_label())
    [1.     1.8019 2.247 ] mode 1: ω = 0.445 rad/s (0.07083 Hz)
    """
    from .modal import Modes

    if not isinstance(modes, Modes):
        raise ParameterError(f"modes must be a vibkit Modes object (from vk.modes); got {type(modes).__name__}")
    idx = _mode_indices(modes.n, modes_to_plot)
    ax = _axes(ax)
    x = np.arange(1, modes.system.n + 1)
    lines = []
    for r in idx:
        (line,) = ax.plot(x, modes.shapes[:, r], marker=marker,
                          label=mode_label(float(modes.omega[r]), r, bool(modes.rigid[r])))
        lines.append(line)
    ax.axhline(0.0, color="0.6", lw=scaled(0.8), zorder=0)
    ax.set_xticks(x, modes.system.dofs)
    ax.set_xlabel("degree of freedom")
    ax.set_ylabel(f"mode shape ({modes.normalization!r} normalisation)")
    from matplotlib.layout_engine import ConstrainedLayoutEngine, TightLayoutEngine

    if legend and isinstance(ax.figure.get_layout_engine(), (ConstrainedLayoutEngine, TightLayoutEngine)):
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    elif legend:
        ax.legend(loc="best")
    return lines


@drawn_in_context
def plot_response(resp, ax=None, dofs=None):
    """Plot a time response x_i(t), one line per DOF.

    Parameters
    ----------
    resp : vibkit.Response
        Anything with ``t`` (nt,), ``x`` (ndof, nt) and ``system.dofs``.
    ax : matplotlib Axes, optional
    dofs : sequence of (int or str), optional
        DOFs to draw, by index or name (default: all).

    Returns
    -------
    list of matplotlib.lines.Line2D
        ``lines[i].get_ydata()`` is ``resp.x[dofs[i]]``, x data is ``resp.t`` [s]; the y label
        names the unit from the DOF names (:func:`dof_quantity`).

    Raises
    ------
    ShapeError
        If ``resp.x`` does not have shape (ndof, len(t)).
    ParameterError
        If a DOF is unknown.

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> from types import SimpleNamespace
    >>> from vibkit.plotting import plot_response
    >>> t = np.linspace(0.0, 1.0, 5)
    >>> r = SimpleNamespace(t=t, x=np.vstack([t, 2 * t]), system=vk.chain([1.0, 1.0], [1.0, 1.0]))
    >>> from matplotlib.figure import Figure
    >>> [line.get_label() for line in plot_response(r, Figure().add_subplot(), dofs=["x2"])]
    ['x2']
    """
    t = finite_array("resp.t", resp.t)
    x = finite_array("resp.x", resp.x)
    system = resp.system
    if t.ndim != 1 or x.ndim != 2 or x.shape != (system.n, t.size):
        raise ShapeError(f"resp.x must have shape ({system.n}, {t.size}) (DOFs x times); got shape {x.shape}")
    rows = range(system.n) if dofs is None else [system.index(d) for d in dofs]
    ax = _axes(ax)
    lines = [ax.plot(t, x[i], label=system.dofs[i])[0] for i in rows]
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(dof_quantity([system.dofs[i] for i in rows]))
    ax.legend()
    return lines


@drawn_in_context
def plot_orthogonality(orth, ax=None, *, which: str = "mass", normalized: bool = True,
                       annotate: bool | None = None, colorbar: bool = True):
    """Heat map of the generalised mass XᵀMX (or stiffness XᵀKX) of a set of vectors.

    Parameters
    ----------
    orth : vibkit.Orthogonality
        Result of :func:`vibkit.orthogonality`.
    ax : matplotlib Axes, optional
    which : {"mass", "stiffness"}
        Which matrix to show.
    normalized : bool
        Show A_ij / sqrt(A_ii A_jj) on a fixed colour scale [-1, 1] (default), so that any
        off-diagonal colour is a loss of orthogonality; False shows the raw matrix.
    annotate : bool, optional
        Print each entry in its cell, white on dark cells and black on light ones.  Default:
        where the numbers are legible in the cells (at least :data:`LEGIBLE_PX` high in the
        figure context, :func:`cell_texts`), for either ``which``; otherwise they are left
        out and the title says so.  True prints them at a legible size even if they do not
        fit.
    colorbar : bool
        Add a colour bar.

    Returns
    -------
    matplotlib.image.AxesImage
        ``im.get_array()`` is the (normalised) matrix; the cell texts are in ``im.texts``.

    Notes
    -----
    True modes satisfy X_iᵀ M X_j = 0 and X_iᵀ K X_j = 0 for i != j.  Normalised, both maps
    show A_ij / sqrt(A_ii A_jj) of their own matrix (:func:`normalized_matrix`; the title says
    so): the cosine of the angle between X_i and X_j in the M (or K) inner product.

    Examples
    --------
    >>> import vibkit as vk
    >>> from vibkit.plotting import plot_orthogonality
    >>> o = vk.orthogonality(vk.modes(vk.chain([1.0, 2.0], [3.0, 1.0])))
    >>> from matplotlib.figure import Figure
    >>> im = plot_orthogonality(o, Figure().add_subplot())
    >>> print(abs(im.get_array()).round(12))
    [[1. 0.]
     [0. 1.]]
    """
    option("which", which, ("mass", "stiffness"))
    A = np.asarray(orth.mass if which == "mass" else orth.stiffness, float)
    shown = normalized_matrix(A) if normalized else A
    ax = _axes(ax)
    if normalized:
        im = ax.imshow(shown, cmap="RdBu_r", vmin=-1.0, vmax=1.0)
    else:
        lim = float(np.max(np.abs(shown))) or 1.0
        im = ax.imshow(shown, cmap="RdBu_r", vmin=-lim, vmax=lim)
    k = A.shape[0]
    ticks = np.arange(k)
    ax.set_xticks(ticks, [str(i + 1) for i in ticks])
    ax.set_yticks(ticks, [str(i + 1) for i in ticks])
    sym = "XᵀMX" if which == "mass" else "XᵀKX"
    title = f"{sym}{NORMALIZED_TITLE if normalized else ''}"
    ax.set_title(title)
    finish_heatmap(im, title, colorbar=colorbar, annotate=annotate,
                   widest="-0.00" if normalized else None)
    return im


@drawn_in_context
def plot_frf(omega, H, ax=None, *, labels=None, omega_n=None, kind: str = "receptance"):
    """Magnitude of a frequency response function |H(omega)| on a log scale.

    Parameters
    ----------
    omega : array_like, shape (nw,)
        Excitation frequencies [rad/s], finite and >= 0.
    H : array_like, shape (nw,) or (k, nw)
        Complex (or real) receptances, one curve per row [m/N].
    ax : matplotlib Axes, optional
    labels : sequence of str, optional
        One legend label per curve.
    omega_n : array_like, optional
        Natural frequencies [rad/s] to mark with dotted vertical lines.
    kind : {"receptance", "mobility", "accelerance"}
        What H is (as in :func:`vibkit.frf`); sets the unit of the y label: m/N, m/(N s) or
        m/(N s²) (translational DOFs and forces; relabel for rotations).

    Returns
    -------
    list of matplotlib.lines.Line2D
        ``lines[i].get_ydata()`` is ``abs(H[i])``.

    Raises
    ------
    ShapeError
        If the last axis of H does not match omega, or labels has the wrong length.
    OptionError
        For an unknown ``kind``.

    Notes
    -----
    For one DOF, H(omega) = 1 / (k - m omega^2 + i c omega).

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit.plotting import plot_frf
    >>> w = np.array([0.0, 0.5, 2.0])
    >>> from matplotlib.figure import Figure
    >>> lines = plot_frf(w, 1.0 / (1.0 - w**2 + 0.1j * w), Figure().add_subplot())
    >>> print(lines[0].get_ydata().round(4))
    [1.     1.3304 0.3326]
    """
    option("kind", kind, tuple(_FRF_UNITS))
    w = finite_array("omega", omega)
    if w.ndim != 1:
        raise ShapeError(f"omega must be 1-D; got shape {w.shape}")
    if np.any(w < 0):
        raise ParameterError(f"omega must be >= 0 rad/s; omega[{int(np.argmax(w < 0))}]={float(w[w < 0][0])!r}")
    Hc = finite_array("H", H, dtype=complex)
    Hc = Hc[None, :] if Hc.ndim == 1 else Hc
    if Hc.ndim != 2 or Hc.shape[-1] != w.size:
        raise ShapeError(f"H must have shape ({w.size},) or (k, {w.size}) to match omega; got shape {np.shape(H)}")
    if labels is not None and len(labels) != Hc.shape[0]:
        raise ShapeError(f"labels must have {Hc.shape[0]} entries (one per row of H); got {len(labels)}")
    ax = _axes(ax)
    lines = []
    for i, row in enumerate(Hc):
        (line,) = ax.plot(w, np.abs(row), label=None if labels is None else labels[i])
        lines.append(line)
    if omega_n is not None:
        for wn in np.atleast_1d(finite_array("omega_n", omega_n)):
            ax.axvline(wn, color="0.5", ls=":", lw=scaled(0.8))
    ax.set_yscale("log")
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel(f"|H(ω)| [{_FRF_UNITS[kind]}]")
    if labels is not None:
        ax.legend()
    return lines


@dataclass(frozen=True)
class ExpansionPlot:
    """Artists of :func:`plot_expansion`: the lines ``vector`` (x) and ``reconstruction`` (x_k)
    against the DOF number, and the :class:`Expansion` they show."""

    vector: object
    reconstruction: object
    expansion: Expansion


@drawn_in_context
def plot_expansion(modes, x, ax=None, *, n_modes: int | None = None):
    """A vector and its reconstruction from the lowest ``n_modes`` modes (expansion theorem).

    Parameters
    ----------
    modes : vibkit.Modes
    x : array_like, shape (n,)
        The vector to expand (e.g. an initial displacement) [m].
    ax : matplotlib Axes, optional
    n_modes : int, optional
        Number of modes retained, 1 .. n (default: all, exact reconstruction).

    Returns
    -------
    ExpansionPlot

    Raises
    ------
    ShapeError, ParameterError
        For a vector of the wrong length or n_modes out of range.

    Notes
    -----
    Expansion theorem: x = sum_r c_r X_r with c_r = X_rᵀ M x / (X_rᵀ M X_r).

    Examples
    --------
    >>> import vibkit as vk
    >>> from vibkit.plotting import plot_expansion
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]))
    >>> from matplotlib.figure import Figure
    >>> p = plot_expansion(m, [1.0, 0.0, 0.0], Figure().add_subplot(), n_modes=3)
    >>> print(round(p.expansion.error, 12), p.reconstruction.get_ydata().round(12))
    0.0 [1. 0. 0.]
    """
    k = modes.n if n_modes is None else n_modes
    e = truncated_expansion(modes, x, k)
    xk = e.reconstruction
    ax = _axes(ax)
    dof = np.arange(1, modes.system.n + 1)
    (vec,) = ax.plot(dof, np.asarray(x, float), "o-", color="k", label="x")
    (rec,) = ax.plot(dof, xk, "s--", color="C3", label=f"{k} of {modes.n} modes")
    ax.axhline(0.0, color="0.6", lw=scaled(0.8), zorder=0)
    ax.set_xticks(dof, modes.system.dofs)
    ax.set_xlabel("degree of freedom")
    ax.set_ylabel(dof_quantity(modes.system.dofs))
    ax.legend()
    return ExpansionPlot(vec, rec, e)
