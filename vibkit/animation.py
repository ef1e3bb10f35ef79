"""Animations of mode shapes and responses, on the drawing of the model where there is one.

:func:`animate_mode` moves mode ``r`` of a classic :class:`~vibkit.Modes` result or of an
MSTMM :class:`~vibkit.mstmm.ChainModes` result through one period, ``x(t) = shape cos(omega
t)``; :func:`animate_response` plays a time response ``x(t)``.  Both draw on the sketch of
:mod:`vibkit.drawing` (a System made by the builders, any MSTMM chain); a System without a
schematic is animated as its DOF values against the DOF index.

Each returns a :class:`matplotlib.animation.FuncAnimation` of ``frames`` frames (cheap by
default) on a figure of its own, which is *closed* at once: it is never shown twice by the
inline backend nor kept open by pyplot, and it saves as a GIF or HTML for handouts::

    anim = vk.plotting.animate_mode(vk.modes(system), 0)
    anim.save("mode.gif", writer="pillow")          # GIF, `frames` frames
    from IPython.display import HTML; HTML(anim.to_jshtml())   # player in a notebook

As the last expression of a notebook cell the animation shows as that player (its
``_repr_html_`` is ``to_jshtml()``; matplotlib's rcParams are not touched), so an HTML
export of the notebook carries it.

A phase readout (``ωt``, or the time of a response) in the corner of every frame keeps
consecutive frames distinct.
"""

from __future__ import annotations

import functools

import numpy as np

from ._checks import finite_array, positive_int, scalar, time_grid
from .errors import ModelError, ParameterError, ShapeError

__all__ = ["animate_mode", "animate_response", "DEFAULT_FRAMES"]

#: Frames of one period of a mode (and the most frames of a response) by default.
DEFAULT_FRAMES = 24


def _mode_index(r, n: int) -> int:
    if isinstance(r, bool) or not isinstance(r, (int, np.integer)):
        raise ParameterError(f"r must be an integer mode index (a Python index, like shapes[:, r]); "
                             f"got {r!r}")
    if not -n <= int(r) < n:
        raise ParameterError(f"r must be a mode index in [{-n}, {n}) for {n} modes; got {int(r)}")
    return int(r) % n


def _canvas(model, ax, n_per_member: int = 24):
    """``(scene, axes, own)``: the drawing scene of ``model`` (None for a System without a
    schematic) in ``ax``, or in a fresh figure of the figure context (sized to the drawing)
    that is closed in pyplot at once (``own``): saving and jshtml need no open window."""
    from ._plot_axes import axes_or_new
    from .drawing import scene
    from .schematic import schematic_of
    from .system import System

    own = ax is None
    if isinstance(model, System) and schematic_of(model) is None:
        sc, ax = None, axes_or_new(ax)
    else:
        sc = scene(model, ax, n_per_member=n_per_member)
        ax = sc.ax
    if own:
        import matplotlib.pyplot as plt

        plt.close(ax.figure)
    return sc, ax, own


def _dof_plot(ax, system, values, ylabel=None):
    """Fallback without a drawing: DOF values against the DOF index, one moving line."""
    from .drawing import scaled

    n = system.n
    top = float(np.max(np.abs(values))) or 1.0
    ax.axhline(0.0, color="0.6", lw=scaled(0.8))
    (line,) = ax.plot(np.arange(n), np.zeros(n), "o-", gid="dofs")
    ax.set_xticks(np.arange(n), system.dofs)
    ax.set_ylim(-1.15 * top, 1.15 * top)
    ax.set_xlabel("DOF")
    from ._plot_support import dof_quantity

    ax.set_ylabel(dof_quantity(system.dofs) if ylabel is None else ylabel)
    return line


@functools.cache
def _film():
    """The FuncAnimation subclass a notebook shows as its JavaScript player (made on first
    use: matplotlib is imported only then)."""
    from matplotlib.animation import FuncAnimation

    class Film(FuncAnimation):
        """A FuncAnimation that a notebook shows as its JavaScript player (``to_jshtml``)."""

        def _repr_html_(self):
            return self.to_jshtml()

    return Film


def _animation(fig, update, frames: int, fps: float, own: bool):
    Film = _film()
    if own:     # lay the figure out once: the frames move artists inside fixed axes
        fig.draw_without_rendering()
        fig.set_layout_engine("none")
    return Film(fig, update, frames=frames, interval=1000.0 / fps, blit=False, repeat=True)


def animate_mode(modes, r, *, ax=None, frames: int = DEFAULT_FRAMES, fps: float = 12.0, scale=None,
                 n_per_member: int = 24):
    """Animate mode ``r`` through one period: ``shape * cos(2 pi k / frames)``, k = 0 .. frames-1.

    Parameters
    ----------
    modes : Modes or ChainModes
        ``vk.modes(system)`` (drawn on the sketch when the System has one, otherwise as DOF
        values against the DOF index) or ``tm.modes(chain)`` (on the drawing of the chain).
    r : int
        Mode index as in ``modes.shapes[:, r]`` / ``chain_modes[r]`` (negative from the end).
    ax : matplotlib Axes, optional
        Draw there (the caller's figure, left open); default a figure of its own, closed in
        pyplot at once (module docstring).
    frames : int
        Frames per period (default :data:`DEFAULT_FRAMES`); more for a smoother film.
    fps : float
        Frames per second when played or saved.
    scale : float, optional
        Drawing units per unit of the shape (:func:`vibkit.drawing.draw`); default automatic.
    n_per_member : int
        Samples inside each member of an MSTMM chain.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``.save("mode.gif", writer="pillow")``, ``.to_jshtml()``.

    Raises
    ------
    ParameterError
        ``r`` is not an index of a mode, ``frames`` or ``fps`` not positive, modes without
        shapes (``vk.modes(system, shapes=False)``).
    ModelError
        ``modes`` is neither result.
    """
    from .modal import Modes
    from .mstmm.eigen import ChainModes
    from .plotting import mode_label

    if not isinstance(modes, (Modes, ChainModes)):
        raise ModelError(f"modes must be the result of vk.modes(system) or vibkit.mstmm.modes(chain); "
                         f"got {type(modes).__name__}")
    frames = positive_int("frames", frames)
    fps = scalar("fps", fps, positive=True)
    r = _mode_index(r, len(modes))
    if scale is not None:
        scale = scalar("scale", scale)
    n_per_member = positive_int("n_per_member", n_per_member)
    shape_of = modes.shapes[:, r] if isinstance(modes, Modes) else None   # ParameterError without shapes
    model = modes.system if isinstance(modes, Modes) else modes.chain
    phase = 2 * np.pi * np.arange(frames) / frames
    sc, ax, own = _canvas(model, ax, n_per_member)
    fig = ax.figure
    from .drawing import figure_context

    with figure_context(ax):
        if sc is None:
            line = _dof_plot(ax, model, shape_of, f"mode shape ({modes.normalization}-normalised)")
            base = shape_of

            def place(c):
                line.set_ydata(c * base)
                return [line]
        else:
            u = shape_of if shape_of is not None else sc.field(modes[r])
            s = sc.auto_scale(u) if scale is None else scale
            drawn = sc.drawn(u, s)
            place = (lambda c: sc.update(drawn.scaled(c))) if shape_of is None else (
                lambda c: sc.update(c * drawn))
        ax.set_title(mode_label(float(modes.omega[r]), r, bool(modes.rigid[r])))
        clock = _clock(ax)

    rigid = bool(modes.rigid[r])

    def update(k):
        degrees = 360.0 * k / frames
        clock.set_text(f"φ = {degrees:.0f}°" if rigid else f"ωt = {degrees:.0f}°")
        return place(np.cos(phase[k])) + [clock]

    update(0)
    return _animation(fig, update, frames, fps, own)


def animate_response(model, t=None, x=None, *, ax=None, frames: int = 2 * DEFAULT_FRAMES,
                     fps: float = 12.0, scale=None, n_per_member: int = 24):
    """Animate a response on the drawing of its model.

    Parameters
    ----------
    model : System, Response, StateResponse or TransientResponse
        A classic System with ``t`` and ``x`` (drawn when the builders made it, otherwise DOF
        values against the DOF index), or a response that carries its own times and states
        (then pass neither ``t`` nor ``x``): a :class:`~vibkit.Response`; an MSTMM
        :class:`~vibkit.mstmm.TransientResponse` or periodic
        :class:`~vibkit.mstmm.StateResponse` (over its ``t``); a steady-state StateResponse
        (complex amplitudes ``z``: one period of ``Re(z e^{i Omega t})``, ``frames`` phases).
    t : array_like, shape (nt,)
        Times [s], increasing (with a System).
    x : array_like, shape (n, nt)
        Displacements, one row per DOF (``Response.x``; with a System).
    frames : int
        Frames of the animation: at most ``nt``, taken evenly from the samples (one period of
        a steady state: exactly ``frames`` phases).
    fps, scale, ax, n_per_member
        As in :func:`animate_mode`; the automatic scale draws the largest displacement of the
        whole response as :data:`vibkit.drawing.DEFORM_FRACTION` of the mass spacing (half of
        it of an MSTMM chain's extent).

    Returns
    -------
    matplotlib.animation.FuncAnimation

    Raises
    ------
    ModelError, ParameterError, ShapeError, TimeGridError
        Naming the argument: a model that is none of these, ``t`` or ``x`` missing, given
        twice or not matching, a static or swept MSTMM response (nothing moves in time).
    """
    from .response import Response
    from .system import System

    frames = positive_int("frames", frames)
    fps = scalar("fps", fps, positive=True)
    if scale is not None:
        scale = scalar("scale", scale)
    if isinstance(model, Response):
        if x is not None or t is not None:
            raise ParameterError("animate_response(response) takes the response's own t and x; pass "
                                 "neither (or the System with t and x)")
        model, t, x = model.system, model.t, model.x
    if isinstance(model, System):
        return _system_response(model, t, x, ax, frames, fps, scale)
    if hasattr(model, "chain") and hasattr(model, "states"):
        if x is not None or t is not None:
            raise ParameterError("animate_response(response) of an MSTMM chain takes the response's own "
                                 "times and states; pass neither t nor x")
        return _chain_response(model, ax, frames, fps, scale, positive_int("n_per_member", n_per_member))
    raise ModelError(f"model must be a vibkit System, Response or an MSTMM response; got {type(model).__name__}")


def _system_response(model, t, x, ax, frames, fps, scale):
    if t is None or x is None:
        raise ParameterError(f"{'t' if t is None else 'x'} is required with a System: times t of shape "
                             "(nt,) and displacements x of shape (n, nt), one row per DOF")
    t = time_grid("t", t)
    x = finite_array("x", x)
    if x.shape != (model.n, t.size):
        raise ShapeError(f"x must have shape ({model.n}, {t.size}) (one row per DOF {model.dofs}, one "
                         f"column per time in t); got shape {x.shape}")
    pick = np.unique(np.linspace(0, t.size - 1, min(frames, t.size)).round().astype(int))
    sc, ax, own = _canvas(model, ax)
    from .drawing import figure_context

    with figure_context(ax):
        if sc is None:
            line = _dof_plot(ax, model, x)

            def place(k):
                line.set_ydata(x[:, k])
                return [line]
        else:
            s = sc.auto_scale(np.max(np.abs(x), axis=1)) if scale is None else scale

            def place(k):
                return sc.update(s * x[:, k])
        clock = _clock(ax)

    def update(i):
        clock.set_text(f"t = {t[pick[i]]:.4g} s")
        return place(pick[i]) + [clock]

    update(0)
    return _animation(ax.figure, update, int(pick.size), fps, own)


def _clock(ax):
    return ax.text(0.99, 0.02, "", transform=ax.transAxes, ha="right", va="bottom", color="0.35", gid="clock")


def _chain_response(resp, ax, frames, fps, scale, n_per_member):
    from .mstmm.chain import check_chain

    chain = check_chain(resp.chain)
    states = np.asarray(resp.states)
    kind = getattr(resp, "kind", "transient")
    if kind in ("static", "sweep") or states.ndim not in (2, 3) or (states.ndim == 2 and not np.iscomplexobj(states)):
        raise ParameterError(f"model must be a response over time or a steady state; got a {kind} response "
                             "(draw it with vibkit.drawing.draw)")
    sc, ax, own = _canvas(chain, ax, n_per_member)
    samples = {j: xi for j, (xi, _) in sc._samples.items()}
    inner = {j: np.asarray(resp.at(j, xi)) for j, xi in samples.items()}
    if states.ndim == 3:                       # over time: frames taken from the samples
        t = np.asarray(resp.t, float)
        pick = np.unique(np.linspace(0, t.size - 1, min(frames, t.size)).round().astype(int))
        fields = [sc._field(states[:, :, k], {j: z[..., k] for j, z in inner.items()}) for k in pick]
        texts = [f"t = {t[k]:.4g} s" for k in pick]
    else:                                      # steady state: Re(z e^{i phi}), one period
        phase = 2 * np.pi * np.arange(frames) / frames
        re = sc._field(np.real(states), {j: np.real(z) for j, z in inner.items()})
        im = sc._field(np.imag(states), {j: np.imag(z) for j, z in inner.items()})
        fields = [_combine(re, im, np.cos(p), -np.sin(p)) for p in phase]
        texts = [f"Ωt = {360.0 * k / frames:.0f}°" for k in range(frames)]
    s = min(sc.auto_scale(f) for f in fields) if scale is None else scale
    from .drawing import figure_context

    with figure_context(ax):
        clock = _clock(ax)

    def update(i):
        clock.set_text(texts[i])
        return sc.update(sc.drawn(fields[i], s)) + [clock]

    update(0)
    return _animation(ax.figure, update, len(fields), fps, own)


def _combine(a, b, ca: float, cb: float):
    """The field ``ca a + cb b`` (two fields of one chain)."""
    from .drawing_chain import ChainField

    return ChainField(ca * a.off + cb * b.off, {j: ca * v + cb * b.inner[j] for j, v in a.inner.items()},
                      ca * a.ang + cb * b.ang, {j: ca * v + cb * b.inner_ang[j] for j, v in a.inner_ang.items()})
