"""Plots of the single-DOF magnification factor, of FRF phase (Bode) and Nyquist curves, of
the MAC and of lumped-to-continuous convergence.  matplotlib is imported inside the functions.

As in :mod:`vibkit.plotting`: every function takes ``ax=None`` (or ``axes=None``; a fresh
figure in the figure context, :func:`vibkit.plotting.set_context`, when None), draws into the
given axes only, never calls ``plt.show()`` and returns the artists it drew.

* :func:`plot_magnification`: |X| / X_st and the phase lag against r for several zeta, each
  peak ``r = sqrt(1 - 2 zeta²)`` marked (:mod:`vibkit.sdof`);
* :func:`plot_bode`: |H| (log or dB) over the phase in degrees (:func:`vibkit.frf_phase`);
* :func:`plot_nyquist`: Re H against Im H, frequencies marked along the curve (labels kept
  clear of each other and inside the axes), modal circles (:func:`vibkit.modal_circles`)
  dashed, and with ``zoom=True`` a panel for each circle too small to read in the overview;
* :func:`plot_mac`: a MAC matrix (:func:`vibkit.mac`) as an annotated heat map;
* :func:`plot_convergence`: relative frequency error against n, log-log, with the closed-form
  rate (:mod:`vibkit.convergence`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array
from ._plot_axes import axes_or_new as _axes
from ._plot_context import drawn_in_context, scaled, subplots
from ._plot_labels import label_marks, mark_indices, owner, place_labels
from .errors import ParameterError, ShapeError

__all__ = ["MAC_SLACK", "plot_magnification", "MagnificationPlot", "plot_bode", "BodePlot", "plot_nyquist",
           "NyquistPlot", "plot_mac", "plot_convergence", "ConvergencePlot"]

#: How far outside [0, 1] a value given to :func:`plot_mac` may lie (rounding of a MAC).
MAC_SLACK = 1e-9
_UNITS = {"receptance": "m/N", "mobility": "m/(N s)", "accelerance": "m/(N s²)"}


def _two_axes(axes, size):
    if axes is None:
        return tuple(subplots(2, 1, sharex=True, size=size)[1])
    from matplotlib.axes import Axes

    if (not isinstance(axes, (tuple, list)) or len(axes) != 2
            or not all(isinstance(a, Axes) for a in axes)):
        raise ParameterError(f"axes must be a pair of matplotlib Axes (magnitude, phase) or None; got {axes!r}")
    return tuple(axes)


def _phase_ticks(ax, lo: float, hi: float) -> None:
    """Ticks every 90° (every 180° or more for a wide range) on the phase axis."""
    span = max(hi - lo, 90.0)
    step = 90.0 * max(1, int(np.ceil(span / 90.0 / 6)))
    ax.set_yticks(np.arange(np.floor(lo / step) * step, hi + step, step))


@dataclass(frozen=True)
class MagnificationPlot:
    """Artists of :func:`plot_magnification`: one magnitude and one phase line per zeta, the
    peak markers (one Line2D holding every r_peak, height) and the two axes."""

    magnitude: list
    phase: list
    peaks: object
    axes: tuple


@drawn_in_context
def plot_magnification(zetas=(0.0, 0.1, 0.2, 0.3, 0.5, 1.0), r=None, axes=None, *, ymax: float = 6.0):
    """Magnification factor |X| / X_st (top) and phase lag in degrees (bottom) against r.

    Parameters
    ----------
    zetas : sequence of float
        Damping ratios >= 0, one curve each.
    r : array_like, optional
        Frequency ratios >= 0 (default 0 .. 3, 601 points).  For zeta = 0 the point r = 1
        exactly is left out of the curve (no steady state there).
    axes : pair of matplotlib Axes, optional
        (magnitude, phase); a new two-panel figure when None.
    ymax : float
        Top of the magnitude axis (the undamped curve is unbounded).

    Returns
    -------
    MagnificationPlot
        ``peaks.get_xdata()`` are r_peak = sqrt(1 - 2 zeta²) of every 0 < zeta < 1/sqrt(2),
        ``peaks.get_ydata()`` the heights 1 / (2 zeta sqrt(1 - zeta²)).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from vibkit.plotting_frf import plot_magnification
    >>> p = plot_magnification([0.1, 0.3, 1.0])
    >>> print(p.peaks.get_xdata().round(4), p.peaks.get_ydata().round(4))
    [0.9899 0.9055] [5.0252 1.7471]
    >>> plt.close("all")
    """
    from .sdof import magnification, phase_lag, resonance_peak

    from ._checks import entry, scalar

    given = [("zetas", finite_array("zetas", zetas))]
    if r is not None:
        given.append(("r", finite_array("r", r)))
    for name, arr in given:                             # a scalar reads as itself (name=value)
        if np.any(arr < 0):
            raise ParameterError(f"{name} must be >= 0; {entry(name, arr, arr < 0)}")
    z = np.atleast_1d(given[0][1])
    if z.ndim != 1 or z.size == 0:
        raise ShapeError(f"zetas must be a non-empty 1-D sequence; got shape {np.shape(zetas)}")
    rr = np.linspace(0.0, 3.0, 601) if r is None else np.atleast_1d(given[1][1])
    if rr.ndim != 1:
        raise ShapeError(f"r must be 1-D; got shape {rr.shape}")
    ymax = scalar("ymax", ymax, positive=True)
    ax_m, ax_p = _two_axes(axes, (6.4, 5.2))
    mags, phases = [], []
    for zeta in z:
        keep = rr != 1.0 if zeta == 0 else np.ones(rr.size, bool)
        ym = np.full(rr.size, np.nan)
        yp = np.full(rr.size, np.nan)      # a gap in the drawn line at the undamped resonance
        ym[keep] = magnification(rr[keep], zeta)
        yp[keep] = phase_lag(rr[keep], zeta, deg=True)
        label = f"$\\zeta$ = {zeta:g}"
        (lm,) = ax_m.plot(rr, ym, label=label)
        (lp,) = ax_p.plot(rr, yp, color=lm.get_color(), label=label)
        mags.append(lm)
        phases.append(lp)
    has_peak = (z > 0) & (z < np.sqrt(0.5))
    if np.any(has_peak):
        rp, hp = resonance_peak(z[has_peak])
    else:
        rp = hp = np.array([])
    (peaks,) = ax_m.plot(rp, hp, ls="none", marker="o", ms=scaled(5.0), color="k", zorder=3,
                         label=r"peak $r = \sqrt{1 - 2\zeta^2}$")
    ax_m.set_ylim(0.0, ymax)
    ax_m.set_xlim(float(rr.min()), float(rr.max()))
    ax_m.set_ylabel(r"$|X|\,/\,X_{st}$")
    ax_m.legend(ncols=2)
    ax_p.set_ylim(-5.0, 185.0)          # the undamped 0° and 180° stay in view
    ax_p.set_yticks([0, 45, 90, 135, 180])
    ax_p.set_ylabel(r"phase lag $\varphi$ [°]")
    ax_p.set_xlabel(r"frequency ratio $r = \Omega\,/\,\omega_n$")
    for ax in (ax_m, ax_p):
        ax.axvline(1.0, color="0.6", ls=":", lw=scaled(0.8))
    return MagnificationPlot(magnitude=mags, phase=phases, peaks=peaks, axes=(ax_m, ax_p))


def _frf_data(omega, H):
    w = finite_array("omega", omega)
    if w.ndim != 1 or w.size < 2:
        raise ShapeError(f"omega must be a 1-D array of at least 2 frequencies; got shape {w.shape}")
    if np.any(w < 0):
        raise ParameterError(f"omega must be >= 0 rad/s; omega[{int(np.argmax(w < 0))}]={float(w[w < 0][0])!r}")
    if np.any(np.diff(w) <= 0):
        raise ParameterError("omega must be strictly increasing (the phase is unwrapped along it)")
    Hc = finite_array("H", H, dtype=complex)
    Hc = Hc[None, :] if Hc.ndim == 1 else Hc
    if Hc.ndim != 2 or Hc.shape[-1] != w.size:
        raise ShapeError(f"H must have shape ({w.size},) or (k, {w.size}) to match omega; got shape {np.shape(H)}")
    return w, Hc


@dataclass(frozen=True)
class BodePlot:
    """Artists of :func:`plot_bode`: magnitude and phase lines (one per row of H), the axes."""

    magnitude: list
    phase: list
    axes: tuple


@drawn_in_context
def plot_bode(omega, H, axes=None, *, db: bool = False, labels=None, omega_n=None, kind: str = "receptance"):
    """Bode plot: |H| (log scale, or 20 log10 |H| in dB) above its phase in degrees.

    Parameters
    ----------
    omega : array_like, shape (nw,)
        Increasing frequencies >= 0 [rad/s].
    H : array_like, complex, shape (nw,) or (k, nw)
        One FRF per row (e.g. ``vk.frf(s, w)[i, j]``).
    axes : pair of matplotlib Axes, optional
    db : bool
        Magnitude in dB re 1 (unit of ``kind``) instead of a log axis.
    labels : sequence of str, optional
    omega_n : array_like, optional
        Natural frequencies to mark with dotted lines.
    kind : {"receptance", "mobility", "accelerance"}
        The unit of the magnitude label.

    Returns
    -------
    BodePlot
        ``phase[i].get_ydata()`` is :func:`vibkit.frf_phase` of row i (degrees, unwrapped).

    Examples
    --------
    >>> import numpy as np, matplotlib.pyplot as plt, vibkit as vk
    >>> from vibkit.plotting_frf import plot_bode
    >>> w = np.linspace(0.0, 3.0, 301)
    >>> b = plot_bode(w, vk.frf(vk.chain([1.0], [1.0], dampers=[0.1]), w)[0, 0], db=True)
    >>> print(b.phase[0].get_ydata()[[0, 100, 300]].round(2))
    [   0.    -90.   -177.85]
    >>> plt.close("all")
    """
    from ._checks import option
    from .frf_geometry import frf_phase

    option("kind", kind, tuple(_UNITS))
    if not isinstance(db, (bool, np.bool_)):
        raise ParameterError(f"db must be True or False; got {db!r}")
    w, Hc = _frf_data(omega, H)
    if labels is not None and len(labels) != Hc.shape[0]:
        raise ShapeError(f"labels must have {Hc.shape[0]} entries (one per row of H); got {len(labels)}")
    ph = frf_phase(Hc)
    ax_m, ax_p = _two_axes(axes, (6.4, 5.2))
    mags, phases = [], []
    for k, row in enumerate(Hc):
        label = None if labels is None else labels[k]
        a = np.abs(row)
        y = 20 * np.log10(a) if db else a
        (lm,) = ax_m.plot(w, y, label=label)
        (lp,) = ax_p.plot(w, ph[k], color=lm.get_color(), label=label)
        mags.append(lm)
        phases.append(lp)
    if db:
        ax_m.set_ylabel(f"|H| [dB re 1 {_UNITS[kind]}]")
    else:
        ax_m.set_yscale("log")
        ax_m.set_ylabel(f"|H| [{_UNITS[kind]}]")
    ax_p.set_ylabel("phase [°]")
    ax_p.set_xlabel("ω [rad/s]")
    _phase_ticks(ax_p, float(ph.min()), float(ph.max()))
    if omega_n is not None:
        for wn in np.atleast_1d(finite_array("omega_n", omega_n)):
            for ax in (ax_m, ax_p):
                ax.axvline(wn, color="0.5", ls=":", lw=scaled(0.8))
    if labels is not None:
        ax_m.legend()
    return BodePlot(magnitude=mags, phase=phases, axes=(ax_m, ax_p))


@dataclass(frozen=True)
class NyquistPlot:
    """Artists of :func:`plot_nyquist`: the curve, the frequency marks (one Line2D) and their
    texts, the modal circles (matplotlib patches) and the ModalCircle data they draw, all of
    the first (overview) axes; ``axes`` are every panel, the overview first and, with
    ``zoom=True``, one panel per small circle, whose labels are ``zoom_texts[q]`` (q: the
    panel, in the order of the circles).  A mark whose
    label would overlap another label, or leave its axes, keeps its dot and its label is
    hidden (``get_visible()`` False)."""

    line: object
    marks: object
    mark_texts: list
    circles: list
    modal_circles: list
    axes: tuple = ()
    zoom_texts: list = ()


#: With ``zoom=True`` a circle gets its own panel when its diameter is below this fraction of
#: the largest one (in the overview it is then a few label heights across or less).
ZOOM_BELOW = 1.0 / 3.0


def _nyquist_axes(ax, n_zoom):
    """The overview axes and ``n_zoom`` zoom panels: the overview on the left over the full
    height, the panels stacked on the right (two columns of them beyond three)."""
    if n_zoom == 0:
        return [_axes(ax) if not isinstance(ax, (tuple, list)) else _axes(ax[0] if len(ax) == 1 else ax)]
    if ax is None:
        from ._plot_context import style_axes

        zcols = 1 if n_zoom <= 3 else 2
        zrows = -(-n_zoom // zcols)
        fig, first = subplots(size=(6.4 * (2 + zcols) / 3, max(4.4, 2.2 * zrows)))
        first.remove()
        gs = fig.add_gridspec(zrows, 1 + zcols, width_ratios=[2.0] + [1.0] * zcols)
        axes = [fig.add_subplot(gs[:, 0])]
        axes += [fig.add_subplot(gs[q % zrows, 1 + q // zrows]) for q in range(n_zoom)]
        for a in axes:
            style_axes(a)
        return axes
    from matplotlib.axes import Axes

    if not isinstance(ax, (tuple, list)) or len(ax) != n_zoom + 1 or not all(isinstance(a, Axes) for a in ax):
        raise ParameterError(f"ax must be None or a sequence of {n_zoom + 1} matplotlib Axes here (the "
                             f"overview and one per circle below {ZOOM_BELOW:.2g} of the largest); got {ax!r}")
    return list(ax)


def _draw_circle(ax, c):
    from matplotlib.patches import Circle

    p = Circle((c.center.real, c.center.imag), c.radius, fill=False, ls="--", lw=scaled(1.0), color="0.4",
               gid="nyquist-circle")
    ax.add_patch(p)
    ax.plot([c.center.real], [c.center.imag], marker="+", color="0.4", ms=scaled(6.0))
    return p


def _nyquist_frame(ax, unit):
    ax.set_xlabel(f"Re H [{unit}]")
    ax.set_ylabel(f"Im H [{unit}]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.axhline(0.0, color="0.7", lw=scaled(0.6))
    ax.axvline(0.0, color="0.7", lw=scaled(0.6))


@drawn_in_context
def plot_nyquist(omega, H, ax=None, *, marks=None, circles=None, kind: str = "receptance", zoom: bool = False):
    """Nyquist plot of one FRF: Im H against Re H, equal scales, frequencies marked.

    Parameters
    ----------
    omega : array_like, shape (nw,)
        Increasing frequencies >= 0 [rad/s].
    H : array_like, complex, shape (nw,)
    ax : matplotlib Axes, optional
        With ``zoom=True``: a sequence of Axes (see ``zoom``).
    marks : int or array_like, optional
        Frequencies [rad/s] to mark (each at the nearest sample), or how many samples to mark
        evenly; default: the natural frequency and half-power points of each circle, or 6
        evenly spaced samples without circles.  Labels sit outside the circle of their mode;
        a label that would overlap another is left out (its dot stays).
    circles : list of vibkit.ModalCircle, optional
        Drawn dashed with their centres (from :func:`vibkit.modal_circles` of the same H_ij).
    kind : {"receptance", "mobility", "accelerance"}
        The unit of the axis labels.
    zoom : bool
        Also a panel for each circle smaller than :data:`ZOOM_BELOW` (a third) of the
        largest, centred on it and at least 1.9 diameters wide, with its marks labelled
        there by the frequency alone, the unit in the panel's title (their dots stay in the overview): the circles of weakly responding modes are often a few
        per cent of the largest and unreadable in the overview.  Needs ``circles``; ``ax``
        is then a sequence of the overview and one Axes per such circle (when there is none,
        one Axes as without zoom).

    Returns
    -------
    NyquistPlot

    Examples
    --------
    >>> import numpy as np, matplotlib.pyplot as plt, vibkit as vk
    >>> from vibkit.plotting_frf import plot_nyquist
    >>> s = vk.chain([1.0], [4.0], dampers=[0.04])
    >>> w = np.linspace(1.5, 2.5, 801)
    >>> p = plot_nyquist(w, vk.frf(s, w)[0, 0], circles=vk.modal_circles(s, 0, 0))
    >>> print(p.circles[0].get_radius(), [t.get_text() for t in p.mark_texts])
    6.25 ['ω = 1.98 rad/s', 'ω = 2 rad/s', 'ω = 2.02 rad/s']
    >>> plt.close("all")
    """
    from ._checks import option
    from .frf_geometry import ModalCircle

    option("kind", kind, tuple(_UNITS))
    if not isinstance(zoom, (bool, np.bool_)):
        raise ParameterError(f"zoom must be True or False; got {zoom!r}")
    w, Hc = _frf_data(omega, H)
    if Hc.shape[0] != 1:
        raise ShapeError(f"H must be one FRF of shape ({w.size},); got shape {np.shape(H)}")
    h = Hc[0]
    circles = [] if circles is None else list(circles)
    for c in circles:
        if not isinstance(c, ModalCircle):
            raise ParameterError(f"circles must be ModalCircle objects (vk.modal_circles); got {type(c).__name__}")
    if zoom and not circles:
        raise ParameterError("zoom=True needs circles (vk.modal_circles): it draws one panel per circle")
    idx = mark_indices(w, marks, circles)
    big = max((c.diameter for c in circles), default=0.0)
    zoomed = [r for r, c in enumerate(circles) if zoom and c.diameter < ZOOM_BELOW * big]
    axes = _nyquist_axes(ax, len(zoomed))
    unit = _UNITS[kind]
    ax0 = axes[0]
    owners = np.array([-1 if (o := owner(w[k], circles)) is None else o for k in idx], dtype=int)
    (line,) = ax0.plot(h.real, h.imag, gid="nyquist-curve")
    dots, texts, rank = label_marks(ax0, w, h, idx, circles, line.get_color())
    for t, o in zip(texts, owners):
        if o in zoomed:                    # labelled in its own panel
            t.set_visible(False)
    groups = [(ax0, texts, rank)]
    patches = [_draw_circle(ax0, c) for c in circles]
    _nyquist_frame(ax0, unit)
    zoom_texts = []
    if zoomed:
        from matplotlib.ticker import MaxNLocator

        ax0.set_title("overview")
        for r, a in zip(zoomed, axes[1:]):
            c = circles[r]
            a.plot(h.real, h.imag, color=line.get_color(), gid="nyquist-curve")
            _draw_circle(a, c)
            _, zt, zr = label_marks(a, w, h, idx[owners == r], circles, line.get_color(), fmt="{:.3g}")
            zoom_texts.append(zt)
            groups.append((a, zt, zr))
            half = 0.95 * c.diameter
            a.set_xlim(c.center.real - half, c.center.real + half)
            a.set_ylim(c.center.imag - half, c.center.imag + half)
            _nyquist_frame(a, unit)
            a.set_aspect("equal", adjustable="box")
            for axis in (a.xaxis, a.yaxis):
                axis.set_major_locator(MaxNLocator(3))
            a.set_title(f"mode {c.mode + 1} (D = {c.diameter:.2g} {unit})\nmarks: ω [rad/s]")
    place_labels(ax0.figure, groups)
    return NyquistPlot(line=line, marks=dots, mark_texts=texts, circles=patches, modal_circles=circles,
                       axes=tuple(axes), zoom_texts=zoom_texts)


@drawn_in_context
def plot_mac(values, ax=None, *, annotate: bool | None = None, colorbar: bool = True,
             xlabel: str = "mode of B", ylabel: str = "mode of A"):
    """Heat map of a MAC matrix (:func:`vibkit.mac`) on the fixed scale [0, 1].

    Parameters
    ----------
    values : array_like, shape (p, q)
        MAC values.
    ax : matplotlib Axes, optional
    annotate : bool, optional
        Print each value in its cell (2 decimals, white on dark cells, black on light ones);
        default: where legible in the figure context (as
        :func:`vibkit.plotting.plot_orthogonality`), else left out and the title says so.
    colorbar : bool
    xlabel, ylabel : str

    Returns
    -------
    matplotlib.image.AxesImage
        ``im.get_array()`` is the matrix; the cell texts are in ``im.texts``.

    Raises
    ------
    ShapeError
        ``values`` not a non-empty 2-D matrix.
    ParameterError
        A value outside [0, 1] by more than :data:`MAC_SLACK` (not a MAC), named with its place.

    Examples
    --------
    >>> import numpy as np, matplotlib.pyplot as plt, vibkit as vk
    >>> from vibkit.plotting_frf import plot_mac
    >>> im = plot_mac(vk.mac(np.eye(3), [[1.0, 1.0, 0], [0, 1.0, 0], [0, 0, 1.0]]))
    >>> print([t.get_text() for t in im.texts[:3]])
    ['1.00', '0.50', '0.00']
    >>> plt.close("all")
    """
    from .plotting import finish_heatmap

    A = finite_array("values", values)
    if A.ndim != 2 or A.size == 0:
        raise ShapeError(f"values must be a non-empty (p, q) matrix; got shape {A.shape}")
    # a MAC lies in [0, 1] (Cauchy-Schwarz); vk.mac's rounding stays within a few eps of it
    out = (A < -MAC_SLACK) | (A > 1.0 + MAC_SLACK)
    if out.any():
        from ._checks import entry

        raise ParameterError("values must be MAC values, which lie in [0, 1] (as vk.mac computes "
                             f"them); {entry('values', A, out)}")
    ax = _axes(ax)
    im = ax.imshow(A, cmap="viridis", vmin=0.0, vmax=1.0)
    ax.set_xticks(np.arange(A.shape[1]), [str(i + 1) for i in range(A.shape[1])])
    ax.set_yticks(np.arange(A.shape[0]), [str(i + 1) for i in range(A.shape[0])])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title("MAC")
    finish_heatmap(im, "MAC", colorbar=colorbar, annotate=annotate, widest="0.00")
    return im


@dataclass(frozen=True)
class ConvergencePlot:
    """Artists of :func:`plot_convergence`: per mode the |relative error| line (markers at
    the computed n) and the dashed leading-order line |C_j| / (n + 1)**rate."""

    errors: list
    predicted: list


@drawn_in_context
def plot_convergence(conv, ax=None):
    """Relative frequency error of the n-mass model against n, log-log, one line per mode,
    with the closed-form leading term dashed (slope -2 for the string, -4 for the beam).

    Parameters
    ----------
    conv : vibkit.Convergence
        From :func:`vibkit.string_convergence` or :func:`vibkit.beam_convergence`.
    ax : matplotlib Axes, optional

    Returns
    -------
    ConvergencePlot
        ``errors[j].get_ydata()`` is ``abs(conv.error[:, j])``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt, vibkit as vk
    >>> from vibkit.plotting_frf import plot_convergence
    >>> p = plot_convergence(vk.string_convergence([4, 8, 16, 32], k=2))
    >>> print(p.errors[0].axes.get_title())
    string: $|\\omega_j(n)\\,/\\,\\omega_j - 1| \\sim (n + 1)^{-2}$
    >>> plt.close("all")
    """
    from .convergence import Convergence

    if not isinstance(conv, Convergence):
        raise ParameterError(f"conv must be a vibkit Convergence (vk.string_convergence, "
                             f"vk.beam_convergence); got {type(conv).__name__}")
    ax = _axes(ax)
    n = conv.ns
    errors, predicted = [], []
    for j in range(conv.k):
        (le,) = ax.plot(n, np.abs(conv.error[:, j]), marker="o", ms=scaled(4.0), label=f"mode {j + 1}")
        (lp,) = ax.plot(n, np.abs(conv.predicted[:, j]), ls="--", lw=scaled(1.0), color="0.15", zorder=3,
                        label=f"leading term, slope −{conv.rate}" if j == 0 else None)
        errors.append(le)
        predicted.append(lp)
    from matplotlib.ticker import FixedLocator, NullLocator

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_major_locator(FixedLocator(n))          # the computed n, as plain numbers
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticks(n, [str(v) for v in n])
    ax.set_xlabel("number of masses n")
    ax.set_ylabel("relative frequency error")
    ax.set_title(rf"{conv.model}: $|\omega_j(n)\,/\,\omega_j - 1| \sim (n + 1)^{{-{conv.rate}}}$")
    ax.legend()
    return ConvergencePlot(errors=errors, predicted=predicted)
