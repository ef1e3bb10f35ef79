"""MSTMM explorer: characteristic function, mode count, augmented mode shapes, orthogonality.

Any chain, 1-D or planar: a fixed :class:`vibkit.mstmm.Chain`, or a callable
``chain(**params)`` rebuilt from one slider per parameter.  The default model is a clamped
Euler-Bernoulli beam (EI = rhoA = L = 1) carrying a tip mass and a tip spring to ground
(:func:`tip_chain`)::

    |=========== beam EI, rhoA, L ===========[m]
    |                                         |
                                              k (to ground)

Computation: :func:`characteristic_view` (the characteristic function, the exact
Wittrick-Williams count and the guaranteed roots of :func:`vibkit.mstmm.modes`) and the
augmented eigenvectors' deflection lines (:func:`vibkit.mstmm.sampling.deflection_line`; a
planar chain's as its deformed structure) and orthogonality; the widget maps its controls to
those arguments and updates its artists in place.
"""

from __future__ import annotations

from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from .._checks import option, positive_int, scalar
from .._plot_context import scaled, style_axes
from ..errors import ModelError, ParameterError, VibkitError
from ..mstmm.sampling import deflection_line
from ..plotting import (
    NORMALIZED_TITLE,
    NUMBERS_LEFT_OUT,
    integer_ticks,
    PLANAR_SCALE_FRACTION,
    planar_scale,
    cell_texts,
    max_off_diagonal,
    normalized_matrix,
    set_symlog,
    symlog_linthresh,
    update_cell_texts,
)
from ._base import Explorer
from ._chain_source import (ChainSource, Param, ShapeAxes, error_html, error_text, html_escape,
                            initial_modes, mode_budget, planar_size)

__all__ = ["MstmmExplorer", "mstmm_explorer", "tip_chain", "characteristic_view",
           "CharacteristicView", "FUNCTIONS", "explorer_source"]

#: Characteristic functions offered: the scaled multiple-shooting one and the plain determinant.
FUNCTIONS = ("scaled", "naive")


def tip_chain(mass_ratio: float = 0.0, spring: float = 0.0, *, EI: float = 1.0, rhoA: float = 1.0,
              L: float = 1.0):
    """A clamped beam with a tip mass ``mass_ratio * rhoA * L`` and a tip spring ``spring * EI / L³``.

    Either may be 0 (the element is then left out); both 0 is the plain cantilever.

    Examples
    --------
    >>> c = tip_chain(0.5, 10.0)
    >>> [type(e).__name__ for e in c.elements], c.left, c.right
    (['Beam', 'LumpedMass', 'GroundSpring'], 'clamped', 'free')
    """
    from .. import mstmm as tm

    mu = scalar("mass_ratio", mass_ratio, nonnegative=True)
    kappa = scalar("spring", spring, nonnegative=True)
    EI, rhoA, L = (scalar(n, v, positive=True) for n, v in (("EI", EI), ("rhoA", rhoA), ("L", L)))
    els = [tm.Beam(EI=EI, rhoA=rhoA, L=L)]
    if mu > 0:
        els.append(tm.LumpedMass(m=mu * rhoA * L))
    if kappa > 0:
        els.append(tm.GroundSpring(k=kappa * EI / L**3))
    return tm.Chain(els, left="clamped", right="free")


@dataclass(frozen=True)
class CharacteristicView:
    """What the characteristic-function plot shows.

    Attributes
    ----------
    omega : ndarray
        Trial frequencies [rad/s].
    values : ndarray
        The characteristic function there (``function``).
    counts : ndarray of int
        Wittrick-Williams count J(omega): natural frequencies strictly below omega.
    modes : ChainModes
        The guaranteed roots below ``omega[-1]`` with their augmented eigenvectors.
    function : {"scaled", "naive"}
    """

    omega: np.ndarray
    values: np.ndarray
    counts: np.ndarray
    modes: object
    function: str


def _ceil_digits(x: float, digits: int = 6) -> float:
    """``x`` > 0 rounded up to ``digits`` significant digits (0 stays 0)."""
    if x <= 0:
        return np.ceil(x)
    unit = 10.0 ** (np.floor(np.log10(x)) - (digits - 1))
    return unit * np.ceil(x / unit)


def characteristic_view(chain, n_modes: int, *, function: str = "scaled", n_grid: int = 400,
                        margin: float = 1.15, modes=None) -> CharacteristicView:
    """Characteristic function, mode count and the lowest ``n_modes`` modes of an MSTMM chain.

    Parameters
    ----------
    chain : vibkit.mstmm.Chain
    n_modes : int
        Number of lowest modes to find (:func:`vibkit.mstmm.modes`).
    function : {"scaled", "naive"}
        ``"scaled"``: :func:`vibkit.mstmm.characteristic` (wavelength-scaled multiple
        shooting, no poles, accurate at every omega); ``"naive"``:
        :func:`vibkit.mstmm.naive_determinant`, det U_all[B, A], whose rounding error grows
        like e^{2 lambda} (a chain with a Support has no plain transfer matrix, and one with
        dampers a complex determinant: ModelError saying so).
    n_grid : int
        Number of trial frequencies on [0, margin * omega_{n_modes}] (on [0, omega_top]
        of the count when every mode found is a rigid-body mode).
    margin : float
        How far past the highest mode the grid reaches (> 1).
    modes : ChainModes, optional
        Modes of ``chain`` already computed with ``n = n_modes`` (reused, not recomputed).

    Returns
    -------
    CharacteristicView

    Raises
    ------
    ModelError
        ``function="naive"`` where ``det U_all[B, A]`` does not exist or is complex.

    Examples
    --------
    >>> v = characteristic_view(tip_chain(), 3, n_grid=50)
    >>> print(np.sqrt(v.modes.omega).round(4), int(v.counts[-1]))   # cantilever beta L
    [1.8751 4.6941 7.8548] 3
    """
    from ..mstmm.count import count_below
    from ..mstmm.eigen import modes as find_modes
    from ..mstmm.frequency_equation import characteristic, naive_determinant

    option("function", function, FUNCTIONS)
    n = positive_int("n_modes", n_modes)
    ng = positive_int("n_grid", n_grid)
    if scalar("margin", margin) <= 1.0:
        raise ParameterError(f"margin must be > 1 (the grid must reach past the last mode); got {margin}")
    m = find_modes(chain, n=n) if modes is None else modes
    if m.chain is not chain or len(m) != n:
        raise ParameterError(f"modes must be the {n} lowest modes of this chain; got {len(m)} modes "
                             f"of {'another' if m.chain is not chain else 'this'} chain")
    top = float(m.omega[-1])
    w = np.linspace(0.0, margin * top if top > 0 else float(m.omega_top), ng)
    if function == "scaled":
        f = characteristic(chain, w)
    else:
        try:
            f = naive_determinant(chain, w)
        except ModelError as exc:
            raise ModelError(f"function='naive' is not available for this chain: {exc}") from exc
        if np.iscomplexobj(f) and np.any(f.imag != 0):
            raise ModelError("function='naive' is not available for this chain: its dampers make "
                             "det U_all[B, A] complex, while the count and the roots shown are those "
                             "of the undamped chain; use function='scaled'")
        f = np.real(f)
    return CharacteristicView(w, f, np.asarray(count_below(chain, w)), m, function)


def explorer_source(chain, params, mass_ratio, spring, *, default_mass_ratio: float = 0.0) -> ChainSource:
    """The chain of an MSTMM explorer (:class:`~vibkit.widgets._chain_source.ChainSource`).

    ``chain=None``: the default :func:`tip_chain` with sliders ``mass_ratio`` in [0, 2]
    (initial ``mass_ratio``, else ``default_mass_ratio``) and ``spring`` in [0, 100]
    (initial ``spring``, else 0); otherwise ``chain`` (a Chain, or a callable with
    ``params``), and ``mass_ratio`` / ``spring`` must be left out.
    """
    from ..mstmm.chain import Chain

    for name, v in (("mass_ratio", mass_ratio), ("spring", spring)):
        if isinstance(v, Chain) or callable(v):
            raise ParameterError(f"{name} must be a number (of the default tip chain); got a "
                                 f"{type(v).__name__}: pass a chain as chain=...")
    if chain is None:
        mu = default_mass_ratio if mass_ratio is None else mass_ratio
        kappa = 0.0 if spring is None else spring
        tip_chain(mu, kappa)                       # validates both numbers
        return ChainSource(tip_chain, {
            "mass_ratio": Param(0.0, 2.0, mu, 0.05, "tip mass / beam mass"),
            "spring": Param(0.0, 100.0, kappa, 1.0, "tip spring kL³/EI")})
    if mass_ratio is not None or spring is not None:
        raise ParameterError("mass_ratio and spring set the default tip chain; with chain=... "
                             f"leave them out; got mass_ratio={mass_ratio!r}, spring={spring!r}")
    return ChainSource(chain, params)


class MstmmExplorer(Explorer):
    """MSTMM chain explorer: characteristic function with roots and count, mode shapes, orthogonality.

    Controls: one slider per chain parameter in ``parameters`` (the default tip chain:
    ``mass_ratio``, tip mass / beam mass, and ``spring``, k L³ / EI of the tip spring, also
    as attributes; a fixed chain: none), ``n_modes``, ``mode`` (1-based) and ``function``
    ("scaled" or "naive").
    Artists: ``char_line``, ``root_markers``, ``count_line`` (on ``count_ax``), ``shape_line``
    and ``shape_points`` (the selected augmented eigenvector inside the members and at the
    connection points: 1-D chains its displacement against x, scaled to max 1; planar chains
    the deformed structure ``d.deformed(shape_scale)`` over ``structure_line``, the undeformed
    one, equal aspect), ``orth_image`` (normalised <M V^k, V^p>, its cell texts in
    ``orth_image.texts``).
    State: ``chain``, ``characteristic`` (the :class:`CharacteristicView`), ``orthogonality``,
    ``deflection`` (of the selected mode), ``shape_scale``, ``function_note`` (why the naive
    determinant is not drawn, or None) and ``error`` (why the last slider values give no
    chain or no modes, or None: the figure then keeps the last valid chain).

    Notes
    -----
    Natural frequencies: roots of det U_all[B, A](omega) = 0, bracketed by the exact count
    J(omega) and polished on the scaled function.  Augmented eigenvectors V^k are
    orthogonal: <M V^k, V^p> = int rhoA Y_k Y_p dx + m Y_k(L) Y_p(L) = delta_kp M_k (planar:
    both displacement components and the rotations of bodies).  The map and the readout show
    A_kp / sqrt(A_kk A_pp) of A = <M V, V> (and, in the readout, of A = <K V, V>).  The
    characteristic function is drawn on a symlog axis, linear within
    ±:func:`vibkit.plotting.symlog_linthresh` of its values.
    """

    def __init__(self, mass_ratio: float | None = None, spring: float | None = None, *, chain=None,
                 params=None, n_modes: int | None = None, max_modes: int = 8):
        self.source = explorer_source(chain, params, mass_ratio, spring)
        self.chain = self.source.chain
        max_modes = positive_int("max_modes", max_modes)
        budget = mode_budget(self.chain) if self.source.fixed else None
        n = initial_modes("n_modes", n_modes, 4, budget, max_modes)
        top = max_modes if budget is None else min(max_modes, budget)
        self.parameters = self.source.sliders
        if chain is None:
            self.mass_ratio, self.spring = self.parameters["mass_ratio"], self.parameters["spring"]
        style = {"description_width": "initial"}
        self.n_modes = widgets.IntSlider(value=n, min=min(2, top), max=top, description="modes",
                                         style=style)
        self.mode = widgets.IntSlider(value=1, min=1, max=n, description="shape of mode", style=style)
        self.function = widgets.ToggleButtons(options=[("scaled (robust)", "scaled"),
                                                       ("naive det U[B, A]", "naive")],
                                              value="scaled", description="function")
        super().__init__(list(self.parameters.values()) + [self.n_modes, self.mode, self.function],
                         figsize=(10.0, 4.3))
        planar = self.chain.kind_info.planar
        gs = self.figure.add_gridspec(1, 3, width_ratios=[1.45, 1.15, 1.1])   # constrained layout
        ax_c = self.char_ax = self.figure.add_subplot(gs[0])
        ax_s = self.shape_ax = self.figure.add_subplot(gs[1])
        ax_o = self.orth_ax = self.figure.add_subplot(gs[2])
        ax_c.axhline(0.0, color="0.5", lw=scaled(0.8))
        (self.char_line,) = ax_c.plot([], [], color="C0")
        (self.root_markers,) = ax_c.plot([], [], "o", color="C3", ms=scaled(5), zorder=3)
        self.count_ax = ax_c.twinx()
        (self.count_line,) = self.count_ax.step([], [], where="post", color="C2")
        self.count_ax.set_ylabel("J(ω): modes below ω", color="C2")
        integer_ticks(self.count_ax.yaxis)       # a count: whole numbers only
        ax_c.set_xlabel("ω [rad/s]")
        ax_c.set_ylabel("f(ω) (symlog)")
        self._linthresh = self._top = None
        self._label_room = 0.0           # points between the y spine and the y label
        name = self.chain.state_names[0]
        self.shape = ShapeAxes(self, ax_s, planar, {"shape": dict(color="C0", lw=scaled(2)),
                                                    "points": dict(ls="", marker="s", color="C1", ms=scaled(6))},
                               ylabel=f"{name} / max |{name}|")
        self.shape_line, self.shape_points = self.shape.lines["shape"], self.shape.lines["points"]
        self.structure_line = self.shape.structure_line
        if planar:
            ax_s.set_title("augmented eigenvector:\ndeformed structure")
        else:
            ax_s.set_ylim(-1.15, 1.15)
            ax_s.set_title(f"augmented eigenvector\n(max |{name}| = 1)")
        # an odd number of colours: 0 lies inside the middle one, so that the rounding noise
        # off the diagonal (+-1e-16, of either sign from one chain to the next) keeps its
        # colour; with 256 colours 0 is the edge between two, and the cells of every move
        # were drawn again
        from matplotlib import colormaps

        self.orth_image = ax_o.imshow(np.eye(n), cmap=colormaps["RdBu_r"].resampled(255), vmin=-1.0, vmax=1.0)
        self.orth_image.texts = []
        # titles at y = 1, where matplotlib puts them when nothing is above the axes (fixed
        # ticks, no offset text): it then does not measure the tick labels on every draw
        self._orth_title = "<M Vᵏ, Vᵖ>\n" + NORMALIZED_TITLE.strip()
        ax_o.set_title(self._orth_title, y=1.0)
        self.animate(self.char_line, self.root_markers, self.count_line, self.orth_image,
                     self.shape_line, self.shape_points)
        self._key = None
        self._n_drawn = None
        self._new_chain = True
        self._chain_shown = None         # (chain key, reach) the shape axes were set for
        self.error = self.function_note = None
        self._observe(self._on_model, *self.parameters.values(), self.n_modes, self.function)
        self._observe(self._on_mode, self.mode)
        self._rebuild(strict=True)       # a first chain without modes is refused, by its error
        self._on_model()

    #: The widest symlog tick label the y label leaves room for at least (two-digit exponents).
    WIDEST_TICK = r"$\mathdefault{-10^{-10}}$"

    def _reserve_label_room(self) -> None:
        """Put the y label of the characteristic function at a fixed distance from the spine,
        room for the widest of ``WIDEST_TICK`` and the tick labels shown (growing only): tick
        labels of another width (10^4 or 10^-1: the scaled and the naive function) then leave
        the margins, the layout and the other axes as they are."""
        from matplotlib.text import Text
        from matplotlib.transforms import ScaledTranslation

        ax, fig = self.char_ax, self.figure
        style_axes(ax, self.figure_context)   # the tick size of the context, as drawn
        tick = ax.yaxis.get_major_ticks()[0]
        props = tick.label1.get_fontproperties()
        renderer = fig.canvas.get_renderer()
        locs = [t for t in ax.yaxis.get_majorticklocs()]
        texts = [self.WIDEST_TICK] + list(ax.yaxis.get_major_formatter().format_ticks(locs))
        width = max(Text(0, 0, t, fontproperties=props, figure=fig).get_window_extent(renderer).width
                    for t in texts) * 72.0 / fig.dpi
        room = tick.get_tick_padding() + tick.get_pad() + width + ax.yaxis.labelpad
        if room > self._label_room:
            self._label_room = room
            ax.yaxis.set_label_coords(0.0, 0.5, transform=ax.transAxes + ScaledTranslation(
                -room / 72.0, 0.0, fig.dpi_scale_trans))

    def _rebuild(self, strict: bool = False) -> bool:
        """New chain, modes and orthogonality when the parameters or the number of modes
        changed; on failure keep the last ones, set ``error`` and return False (``strict``:
        raise instead)."""
        from ..mstmm.eigen import modes as find_modes

        key = (self.source.key(), self.n_modes.value)
        if key == self._key:            # back to the chain shown: nothing to rebuild, no error
            self.error = None
            return True
        try:
            chain, n = self.source.build_for(self.n_modes.value)
            modes = find_modes(chain, n=n)
            orth = modes.orthogonality()
        except VibkitError as exc:
            if strict:
                raise
            self.error = error_text(exc)
            return False
        self.chain, self._modes, self.orthogonality, self._key = chain, modes, orth, key
        self._new_chain = True
        self.error = None
        return True

    def _on_model(self, change=None):
        if not self._rebuild():
            self.readout.value = error_html("chain", self.error)
            return
        n = len(self._modes)
        o = self.orthogonality
        self.function_note = None
        # the frequency axis: from 0 to 1.15 omega_n (rounded up to 6 digits, so that a chain
        # with the same frequencies to rounding, a rotated planar chain, keeps the limits), with
        # hysteresis and room to grow (new limits are a complete draw); the curve is computed
        # to the axis' end
        w_top = float(self._modes.omega[-1])
        margin = 1.15
        if w_top > 0:
            self.fit_limits(self.char_ax, "x", 0.0, _ceil_digits(margin * w_top), shrink=0.75, grow=1.2)
            margin = max(margin, self.char_ax.get_xlim()[1] / w_top)
        try:
            v = characteristic_view(self.chain, n, function=self.function.value, n_grid=300,
                                    modes=self._modes, margin=margin)
        except ModelError as exc:           # the naive determinant does not exist here: say why
            self.function_note = str(exc)
            v = characteristic_view(self.chain, n, function="scaled", n_grid=300, modes=self._modes,
                                    margin=margin)
        self.characteristic = v
        # drawn up to the next mode's root: past it the curve would cross zero without a
        # marker and the count would leave its axis (the grid reaches the axis' end, up to
        # 1.15 / 0.75 omega_n with the hysteresis)
        shown = v.counts <= n
        if self.function_note is None:
            self.char_line.set_data(v.omega[shown], v.values[shown])
        else:
            self.char_line.set_data(np.empty(0), np.empty(0))
        self.root_markers.set_data(v.modes.omega, np.zeros(n))
        self.count_line.set_data(v.omega[shown], v.counts[shown])
        self.orth_image.set_data(normalized_matrix(o.mass))
        # scale, ticks and limits change only when needed (hysteresis: linthresh within a
        # decade, the peak within 3 decades), so most moves redraw only the animated artists
        if self.function_note is None:
            lt = symlog_linthresh(v.values)
            big = 1.5 * (float(np.max(np.abs(v.values))) or 1.0)
            if (self._linthresh is None or not self._linthresh / 10 <= lt <= self._linthresh * 10
                    or not self._top / 1e3 <= big <= self._top):
                self._linthresh, self._top = lt, big
                set_symlog(self.char_ax, lt, big)
                self.char_ax.set_ylim(-big, big)
                self._reserve_label_room()
        if w_top <= 0:                     # only rigid-body modes: the grid ends at omega_top
            self.fit_limits(self.char_ax, "x", 0.0, _ceil_digits(float(v.omega[-1])), shrink=0.75)
        if self.function_note is not None:
            title = "naive determinant: not defined here (see below)"
        elif v.function == "scaled":
            title = "scaled characteristic function"
        else:
            title = "naive determinant det U_all[B, A]"
        if title != self.char_ax.get_title():
            self.char_ax.set_title(title, y=1.0)
        if n != self._n_drawn:
            self._n_drawn = n
            self.count_ax.set_ylim(-0.5, n + 0.5)
            self.orth_image.set_extent((-0.5, n - 0.5, n - 0.5, -0.5))
            self.orth_ax.set_xticks(range(n), [str(i + 1) for i in range(n)])
            self.orth_ax.set_yticks(range(n), [str(i + 1) for i in range(n)])
            old = self.orth_image.texts
            for t in old:
                t.remove()
            self.unanimate(*old)
            self.layout()                 # the numbers' size is chosen for the cells as laid out
            self.animate(*cell_texts(self.orth_image, widest="0.00"))
            title = self._orth_title + (f"\n({NUMBERS_LEFT_OUT})" if self.orth_image.numbers_left_out else "")
            if title != self.orth_ax.get_title():
                self.orth_ax.set_title(title, y=1.0)
        update_cell_texts(self.orth_image)
        self.mode.max = n
        self._on_mode()

    def _reach(self, m, d) -> float:
        """Largest displacement drawn [m] of any mode: 0.15 of the size of a planar structure
        (the magnification rule); without extent (point elements at one place, drawn at
        scale 1) the largest point displacement of the modes."""
        if not self.shape.planar:
            return 0.0
        size = planar_size(d.xy)
        if size > 0:
            return PLANAR_SCALE_FRACTION * size
        return max(float(np.max(np.hypot(v.points[:, 0], v.points[:, 1]))) for v in m)

    def _on_mode(self, change=None):
        k = self.mode.value - 1
        m = self.characteristic.modes
        d = self.deflection = deflection_line(m[k])
        if self._new_chain:
            # the same chain with more or fewer modes keeps its structure and, unless the
            # reach of its modes changed, its limits: nothing static to draw again
            shown = (self._key[0], self._reach(m, d))
            if shown != self._chain_shown:
                self.shape.set_chain(d, shown[1])
                self._chain_shown = shown
            self._new_chain = False
        if self.shape.planar:
            scale = self.shape_scale = planar_scale(d)
            drawn = f" (displacements drawn × {scale:.3g})"
        else:
            scale = self.shape_scale = 1.0 / (float(np.max(np.abs(d.y))) or 1.0)
            drawn = ""
        self.shape.show("shape", d, scale)
        self.shape.show("points", d, scale, points=True)
        w = ", ".join(f"{x:.4f}" for x in m.omega)
        note = ("" if self.function_note is None
                else f"<br><b>naive determinant not drawn</b>: {html_escape(self.function_note)}")
        self.readout.value = (
            f"<b>mode {k + 1} of {len(m)}</b>: ω = {m.omega[k]:.6f} rad/s{drawn} &nbsp;|&nbsp; "
            f"ω = [{w}] rad/s<br>{m.verification}; largest off-diagonal |A<sub>kp</sub>| / "
            f"√(A<sub>kk</sub> A<sub>pp</sub>) (as in the map): &lt;M V, V&gt; "
            f"{max_off_diagonal(self.orthogonality.mass):.1e}, &lt;K V, V&gt; "
            f"{max_off_diagonal(self.orthogonality.stiffness):.1e}{note}")
        self.redraw(full=False)     # another mode only changes the shape artists


def mstmm_explorer(mass_ratio: float | None = None, spring: float | None = None, *, chain=None,
                   params=None, n_modes: int | None = None, max_modes: int = 8) -> MstmmExplorer:
    """Explore an MSTMM chain: characteristic function, count, augmented mode shapes.

    Parameters
    ----------
    mass_ratio : float, optional
        Default chain (:func:`tip_chain`) only: tip mass / beam mass, in [0, 2] (default 0).
    spring : float, optional
        Default chain only: tip spring to ground k L³ / EI, in [0, 100] (default 0).
    chain : Chain or callable, optional
        The chain to explore (any kind, planar included): a :class:`vibkit.mstmm.Chain`,
        shown with the controls number of modes, mode and function; or a callable
        ``chain(**params)`` returning one, rebuilt whenever one of its sliders moves.
        Default: the cantilever with tip mass and tip spring, sliders ``mass_ratio`` and
        ``spring``.
    params : dict, optional
        With a callable ``chain`` (required then): one slider per argument,
        ``{"k": (lo, hi)}`` or ``(lo, hi, initial)``; initial values default to the
        callable's defaults, else the midpoints.
    n_modes : int, optional
        Initial number of modes found and shown (default 4, or all modes of a lumped chain
        with fewer; the lumped chains of a callable show at most their own number).
    max_modes : int
        Largest number of modes on the slider.

    Returns
    -------
    MstmmExplorer

    Raises
    ------
    ParameterError
        Bad numbers, ``chain`` neither a Chain nor a callable, bad ``params``, the callable
        failing on its initial values, ``n_modes`` beyond ``max_modes`` or the chain's modes.
    ModelError
        A chain whose modes cannot be computed (the message of :func:`vibkit.mstmm.modes`).

    Examples
    --------
    >>> from vibkit.widgets import mstmm_explorer
    >>> ex = mstmm_explorer(n_modes=3)
    >>> print(np.sqrt(ex.characteristic.modes.omega).round(4))            # cantilever beta L
    [1.8751 4.6941 7.8548]
    >>> ex.mass_ratio.value = 1.0
    >>> print(round(float(np.sqrt(ex.characteristic.modes.omega[0])), 4))
    1.2479

    A planar L-frame (clamped base, free tip), then a callable with a slider:

    >>> from vibkit import mstmm as tm
    >>> def frame(h=1.0):
    ...     return tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=h, EA=100.0, angle=np.pi / 2),
    ...                      tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=100.0)], kind="planar")
    >>> ex = mstmm_explorer(chain=frame(), n_modes=2)
    >>> print(ex.characteristic.modes.omega.round(4), ex.shape_ax.get_aspect())
    [1.1677 3.1188] 1.0
    >>> ex = mstmm_explorer(chain=frame, params={"h": (0.5, 2.0)}, n_modes=2)
    >>> ex.parameters["h"].value = 0.5
    >>> print(ex.chain.elements[0].L)
    0.5
    """
    return MstmmExplorer(mass_ratio, spring, chain=chain, params=params, n_modes=n_modes,
                         max_modes=max_modes)
