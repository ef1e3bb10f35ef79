"""MSTMM response explorer: a chain released from its static deflection, by modal superposition.

Any chain, 1-D or planar: a fixed :class:`vibkit.mstmm.Chain`, or a callable
``chain(**params)`` rebuilt from one slider per parameter; by default the cantilever of
:func:`vibkit.widgets.mstmm.tip_chain` (clamped beam EI = rhoA = L = 1, tip mass, tip spring).
A load (by default a unit force F = 1 N at the tip, along y) bends it statically
(:func:`vibkit.mstmm.static_response`, exact); released at t = 0 it vibrates, computed by
modal superposition of the ``n`` lowest augmented eigenvectors
(:func:`vibkit.mstmm.transient_response`).  The initial shape itself is an expansion in
augmented eigenvectors, so a few modes rebuild it only approximately: the explorer shows that
error next to the motion.  The widget maps its controls to those functions' arguments and
updates its artists in place.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .._checks import positive_int, scalar
from .._plot_context import scaled
from ..errors import ModelError, ParameterError, VibkitError
from ..mstmm.sampling import deflection_line
from ..plotting import planar_scale
from ._base import Explorer
from ._chain_source import UNITS, ShapeAxes, error_html, error_text, initial_modes, mode_budget
from .mstmm import explorer_source, tip_chain  # noqa: F401  (tip_chain: used in the doctests)

__all__ = ["MstmmResponseExplorer", "mstmm_response_explorer", "released_response", "default_load"]


def default_load(chain, F: float = 1.0):
    """A force ``F`` [N] at the highest-numbered point that the boundaries leave free to move
    along it: the right end, else the point before it.  It acts along the chain's first
    displacement (``Y`` transverse, ``X`` longitudinal, a torque on ``Theta_x`` torsional)
    and along +y in a planar chain (``F = (0, F)``).

    >>> from vibkit import mstmm as tm
    >>> default_load(tip_chain())
    PointLoad(at=1, F=1.0, M=0.0)
    >>> default_load(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)] * 2, right="clamped"))
    PointLoad(at=1, F=1.0, M=0.0)
    """
    from .. import mstmm as tm

    f = scalar("F", F)
    planar = chain.kind_info.planar
    comp = 1 if planar else 0
    n = len(chain.elements)
    at = n if comp not in chain.kind_info.fixed(chain.right) else max(n - 1, 0)
    return tm.PointLoad(at=at, F=(0.0, f) if planar else f)


def _loads(chain, loads, F):
    if loads is None:
        return [default_load(chain, F)]
    return list(loads) if isinstance(loads, (list, tuple)) else [loads]


def released_response(chain, t, *, n_modes: int, zeta: float = 0.0, F: float = 1.0, loads=None):
    """Static deflection under a load and the free vibration after its release.

    Parameters
    ----------
    chain : vibkit.mstmm.Chain
    t : array_like
        Times [s] from the release.
    n_modes : int
        Augmented eigenvectors superposed.
    zeta : float
        Modal damping ratio of every mode (0: undamped).
    F : float
        Force [N] of the default load (:func:`default_load`: at the tip, along y).
    loads : PointLoad, UniformLoad or list of them, optional
        The static load instead of the default one.

    Returns
    -------
    (StateResponse, TransientResponse)
        The exact static state and the modal transient.

    Raises
    ------
    ModelError
        The load gives no static deflection (it acts on fixed points only): pass ``loads``;
        or the static problem has no solution (an unrestrained chain), chained to the error
        of :func:`vibkit.mstmm.static_response`.

    Notes
    -----
    q_k'' + 2 zeta omega_k q_k' + omega_k² q_k = 0 with q_k(0) = <M Y_static, V^k>,
    q_k'(0) = 0 (unit modal mass); Y(x, t) = sum_k q_k(t) V^k(x).

    Examples
    --------
    >>> import numpy as np
    >>> s, r = released_response(tip_chain(), np.array([0.0]), n_modes=4)
    >>> print(round(float(s.Y[-1]), 6), round(float(r.Y[-1, 0]), 6))   # exact 1/3 vs 4 modes (tail sum 4/beta_k^4, k > 4)
    0.333333 0.333126
    """
    from .. import mstmm as tm
    from ..errors import SingularStiffnessError

    z = scalar("zeta", zeta, nonnegative=True)
    n = positive_int("n_modes", n_modes)
    load = _loads(chain, loads, F)
    try:
        s = tm.static_response(chain, loads=load)
    except SingularStiffnessError as exc:
        raise ModelError(f"chain: no static deflection to release from: {exc}") from exc
    nc = chain.kind_info.nc
    if not np.any(s.states[:, :nc]):
        raise ModelError(f"loads={load!r} give no static deflection of this chain (they act on fixed "
                         "points only, e.g. a force at a clamped end); pass loads=... acting where "
                         "the chain can move")
    return s, _release(chain, t, s, n, z)


def _release(chain, t, static, n_modes: int, zeta: float):
    """The modal transient from the static state ``static`` released at rest (checked
    arguments; see :func:`released_response`)."""
    from .. import mstmm as tm

    damping = {"kind": "modal", "zeta": zeta} if zeta > 0 else None
    return tm.transient_response(chain, t, initial=static, n_modes=n_modes, damping=damping)


def damping_text(kind: str, zeta: float) -> str:
    """The readout's words for the damping of a transient (``TransientResponse.damping``).

    >>> print(damping_text("modal", 0.02), "|", damping_text("none", 0.0))
    modal damping, ζ = 0.02 on every mode | undamped
    """
    if kind == "modal":
        return f"modal damping, ζ = {zeta:.2f} on every mode"
    return "undamped" if kind == "none" else f"{kind} damping"


def _point_options(chain):
    n = len(chain.elements)
    return [(f"{j}" + (" (left end)" if j == 0 else " (right end)" if j == n else ""), j)
            for j in range(n + 1)]


class MstmmResponseExplorer(Explorer):
    """Release of a statically deflected chain: modal transient.

    Controls: one slider per chain parameter in ``parameters`` (the default tip chain:
    ``mass_ratio`` and ``spring``, as in :class:`~vibkit.widgets.MstmmExplorer`, also as
    attributes), ``n_modes`` (augmented eigenvectors superposed), ``zeta`` (modal damping
    ratio), ``time`` (index of the snapshot; ``play`` animates it), ``point`` and
    ``component`` (which state, of ``chain.state_names``, at which connection point the time
    plot shows; default the right end and ``Y``, else the first displacement).
    Artists: ``tip_line`` (that state over time), ``time_marker``, ``shape_line`` (the
    deflection at the snapshot time), ``point_marker`` (the selected point on it),
    ``static_line`` (the exact static deflection released
    at t = 0, dashed); 1-D chains: displacement against x; planar chains: deformed
    structures ``d.deformed(shape_scale)`` over ``structure_line`` (undeformed), equal
    aspect, one magnification ``shape_scale`` for the static shape and every snapshot.
    State: ``chain``, ``static``, ``response``, ``deflection`` (of the response over all
    times), ``error`` (why the last slider values give no response, or None).

    Notes
    -----
    Initial modal coordinates q_k(0) = <M Y_static, V^k> = int rhoA Y_static V^k dx + m Y(L) V^k(L);
    with n modes the released shape is the truncated expansion sum_{k<n} q_k(0) V^k.
    """

    def __init__(self, mass_ratio: float | None = None, spring: float | None = None, *, chain=None,
                 params=None, loads=None, n_modes: int | None = None, t_end: float | None = None,
                 nt: int = 241):
        self.source = explorer_source(chain, params, mass_ratio, spring, default_mass_ratio=0.5)
        self.chain = self.source.chain
        self.loads = loads
        budget = mode_budget(self.chain) if self.source.fixed else None
        n = initial_modes("n_modes", n_modes, 2, budget, 8)
        nt = positive_int("nt", nt)
        if nt < 2:
            raise ParameterError(f"nt must be >= 2; got {nt}")
        if t_end is None:
            T = 10.0 if chain is None else self._five_periods(self.chain)
        else:
            T = scalar("t_end", t_end, positive=True)
        self.t = np.linspace(0.0, T, nt)
        self.parameters = self.source.sliders
        if chain is None:
            self.mass_ratio, self.spring = self.parameters["mass_ratio"], self.parameters["spring"]
        names = self.chain.state_names
        style = {"description_width": "initial"}
        self.n_modes = widgets.IntSlider(value=n, min=1, max=8 if budget is None else min(8, budget),
                                         description="modes superposed", style=style)
        self.zeta = widgets.FloatSlider(value=0.02, min=0.0, max=0.2, step=0.01,
                                        description="damping ratio ζ", style=style)
        self.time = widgets.IntSlider(value=0, min=0, max=nt - 1, description="snapshot",
                                      readout=False, style=style)
        self.play = widgets.Play(value=0, min=0, max=nt - 1, interval=50, description="play")
        widgets.link((self.play, "value"), (self.time, "value"))
        self.point = widgets.Dropdown(options=_point_options(self.chain), value=len(self.chain.elements),
                                      description="point", style=style)
        self.component = widgets.Dropdown(options=list(names), value="Y" if "Y" in names else names[0],
                                          description="state", style=style)
        super().__init__(list(self.parameters.values()) + [
            self.n_modes, self.zeta, widgets.HBox([self.play, self.time]), self.point,
            self.component], figsize=(9.5, 3.6))
        planar = self.chain.kind_info.planar
        ax_t, ax_x = self.figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.4, 1]})
        self.tip_ax, self.shape_ax = ax_t, ax_x
        ax_t.axhline(0.0, color="0.6", lw=scaled(0.8))
        (self.tip_line,) = ax_t.plot(self.t, np.zeros(nt), color="C0")
        (self.time_marker,) = ax_t.plot([0.0, 0.0], [-1.0, 1.0], color="C3", lw=scaled(1))
        ax_t.set_xlim(self.t[0], self.t[-1])
        ax_t.set_xlabel("t [s]")
        d0 = names[0]
        self.shape = ShapeAxes(self, ax_x, planar, {
            "static": dict(ls="--", color="0.4", label="static (t = 0, exact)"),
            "shape": dict(color="C0", lw=scaled(2), label="modal sum at t")},
            ylabel=f"deflection {d0}(x, t) [{UNITS[d0]}]")
        self.static_line, self.shape_line = self.shape.lines["static"], self.shape.lines["shape"]
        self.structure_line = self.shape.structure_line
        (self.point_marker,) = ax_x.plot([], [], "o", color="C3", ms=scaled(6), zorder=4)
        ax_x.legend(loc="upper left")
        self.animate(self.tip_line, self.time_marker, self.static_line, self.shape_line,
                     self.point_marker)
        self.error = None
        self._key = None
        self._syncing = False
        self._observe(self._on_model, *self.parameters.values(), self.n_modes, self.zeta)
        self._observe(self._on_component, self.point, self.component)
        self._observe(self._on_time, self.time)
        self._rebuild(strict=True)
        self._on_model()

    @staticmethod
    def _five_periods(chain) -> float:
        """Time window of a chain other than the default: five periods of its lowest
        elastic mode."""
        from ..mstmm.eigen import modes as find_modes

        m = find_modes(chain, n=min(4, mode_budget(chain) or 4))
        w = m.omega[m.omega > 0]
        if w.size == 0:
            raise ModelError("chain has only rigid-body modes among its lowest ones: no vibration "
                             "to release; pass t_end to choose the time window")
        return 5 * 2 * np.pi / float(w[0])

    def _rebuild(self, strict: bool = False) -> bool:
        key = (self.source.key(), self.n_modes.value, self.zeta.value)
        if key == self._key:            # back to the chain shown: nothing to rebuild, no error
            self.error = None
            return True
        # only the damping changed: the chain, its static state and its line are the same
        same = self._key is not None and key[:2] == self._key[:2]
        try:
            if same:
                chain, n, s = self.chain, self._n_used, self.static
                r = _release(chain, self.t, s, n, scalar("zeta", self.zeta.value, nonnegative=True))
            else:
                chain, n = self.source.build_for(self.n_modes.value)
                s, r = released_response(chain, self.t, n_modes=n, zeta=self.zeta.value,
                                         loads=self.loads)
        except VibkitError as exc:
            if strict:
                raise
            self.error = error_text(exc)
            return False
        self.chain, self.static, self.response, self._key, self._n_used = chain, s, r, key, n
        self.error = None
        self._sync_points()
        self.deflection = d = deflection_line(r, n_per_member=30)
        if not same:
            self._exact = deflection_line(s, n_per_member=30)
        exact = self._exact
        if self.shape.planar:      # one magnification for the static shape and every snapshot
            self.shape_scale = planar_scale(exact)
            reach = self.shape_scale * max(float(np.max(np.hypot(exact.X, exact.Y))),
                                           float(np.max(np.hypot(d.X, d.Y))))
        else:
            self.shape_scale, reach = 1.0, 0.0
        self.shape.set_chain(exact, reach)
        return True

    def _sync_points(self) -> None:
        """Point menu of the current chain (a callable may add or drop elements): the right
        end stays the right end, another point keeps its number if it still exists."""
        options = _point_options(self.chain)
        if options == list(self.point.options):
            return
        n_old, n_new = len(self.point.options) - 1, len(options) - 1
        j = self.point.value
        self._syncing = True
        try:
            self.point.options = options
            self.point.value = n_new if j == n_old else min(j, n_new)
        finally:
            self._syncing = False

    def _on_model(self, change=None):
        if not self._rebuild():
            self.readout.value = error_html("response", self.error)
            return
        r, exact = self.response, self._exact
        self.shape.show("static", exact, self.shape_scale)
        if not self.shape.planar:
            lim = 1.15 * max(float(np.max(np.abs(self.deflection.y))), float(np.max(np.abs(exact.y))))
            self.fit_limits(self.shape_ax, "y", -lim, lim, shrink=0.5)
        w = ", ".join(f"{x:.3f}" for x in r.modes.omega)
        drawn = f"; displacements drawn × {self.shape_scale:.3g}" if self.shape.planar else ""
        self._model_text = f"ω = [{w}] rad/s; {damping_text(r.damping, self.zeta.value)}{drawn}"
        self._on_component()

    def _on_component(self, change=None):
        if self._syncing:
            return
        j, name = self.point.value, self.component.value
        c = self.chain.state_names.index(name)
        s, r = self.static, self.response
        hist = r.states[j, c]
        self.tip_line.set_ydata(hist)
        ys, y0 = float(s.states[j, c]), float(hist[0])
        lim = 1.15 * (max(float(np.max(np.abs(hist))), abs(ys)) or 1.0)
        self.fit_limits(self.tip_ax, "y", -lim, lim, shrink=0.5)
        self.time_marker.set_ydata(self.tip_ax.get_ylim())
        unit = UNITS[name]
        tip = j == len(self.chain.elements) and c == (1 if self.shape.planar else 0)
        what = "tip deflection" if tip and name == "Y" else f"{name} at point {j}"
        label = f"{what} [{unit}]"
        if label != self.tip_ax.get_ylabel():
            self.tip_ax.set_ylabel(label)
        err = (f"error {abs(y0 - ys) / abs(ys):.1e}" if ys != 0
               else f"difference {abs(y0 - ys):.1e} {unit}")
        self._text = (f"static {what} (exact) {ys:.6f} {unit}; rebuilt from {len(r.modes)} "
                      f"mode(s) {y0:.6f} {unit} ({err}) &nbsp;|&nbsp; {self._model_text}")
        self._on_time()

    def _on_time(self, change=None):
        k = self.time.value
        self.time_marker.set_xdata([self.t[k], self.t[k]])
        self.shape.show("shape", self.deflection, self.shape_scale, k)
        d, j = self.deflection, self.point.value
        if self.shape.planar:
            x, y = d.deformed(self.shape_scale, points=True)
            self.point_marker.set_data(x[j:j + 1, k], y[j:j + 1, k])
        else:
            self.point_marker.set_data(d.x_points[j:j + 1], d.y_points[j:j + 1, k])
        err = "" if self.error is None else "<br>" + error_html("response", self.error)
        self.readout.value = f"{self._text}<br>t = {self.t[k]:.3f} s{err}"
        self.redraw(full=False)     # a new snapshot only moves the animated artists


def mstmm_response_explorer(mass_ratio: float | None = None, spring: float | None = None, *,
                            chain=None, params=None, loads=None, n_modes: int | None = None,
                            t_end: float | None = None, nt: int = 241) -> MstmmResponseExplorer:
    """Explore the release of a deflected chain: modal superposition of augmented eigenvectors.

    Parameters
    ----------
    mass_ratio : float, optional
        Default chain (:func:`~vibkit.widgets.mstmm.tip_chain`) only: tip mass / beam mass,
        in [0, 2] (default 0.5).
    spring : float, optional
        Default chain only: tip spring k L³ / EI, in [0, 100] (default 0).
    chain : Chain or callable, optional
        The chain (any kind, planar included): a :class:`vibkit.mstmm.Chain`, or a callable
        ``chain(**params)`` returning one, rebuilt whenever one of its sliders moves.
    params : dict, optional
        With a callable ``chain`` (required then): ``{"k": (lo, hi)}`` or ``(lo, hi, initial)``.
    loads : PointLoad, UniformLoad or list of them, optional
        The static load released at t = 0 (default :func:`default_load`: 1 N at the tip,
        along y).
    n_modes : int, optional
        Initial number of modes superposed, 1 .. 8 (default 2, at most the modes of a
        lumped chain).
    t_end : float, optional
        Length of the time window [s] (default 10 s for the tip chain, five periods of the
        lowest elastic mode otherwise).
    nt : int
        Number of time samples (>= 2).

    Returns
    -------
    MstmmResponseExplorer

    Raises
    ------
    ParameterError
        Bad numbers, ``chain`` or ``params`` (as :func:`~vibkit.widgets.mstmm_explorer`).
    ModelError
        A load that deflects nothing, an unrestrained chain, or modes that cannot be computed.

    Examples
    --------
    >>> from vibkit.widgets import mstmm_response_explorer
    >>> ex = mstmm_response_explorer(n_modes=1, nt=21)
    >>> print(round(float(ex.tip_line.get_ydata()[0]), 4), round(float(ex.static.Y[-1]), 4))
    0.3323 0.3333
    """
    return MstmmResponseExplorer(mass_ratio, spring, chain=chain, params=params, loads=loads,
                                 n_modes=n_modes, t_end=t_end, nt=nt)
