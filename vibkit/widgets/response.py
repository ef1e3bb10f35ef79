"""Response explorer: free and forced vibration by modal superposition, checked directly.

Computation: :func:`explorer_response` (modal damping by :func:`vibkit.modal_damping`, then
:func:`vibkit.free_response` or :func:`vibkit.forced_response` with ``method="modal"`` or
``"direct"``) and :func:`vibkit.frf`; the widget maps sliders to those arguments and updates
its lines in place.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .._checks import option, scalar, time_grid
from .._plot_context import scaled
from ..builders import chain
from ..errors import ModelError, ParameterError, VibkitError
from ..modal import modes
from ..plotting import dof_quantity
from ..system import System
from ._base import Explorer, stems
from ._chain_source import error_html, error_text
from ._model_source import SystemSource

__all__ = ["ResponseExplorer", "response_explorer", "explorer_response", "damped_system"]

#: Largest number of DOFs that get a legend entry each (more would crowd out the axes).
LEGEND_MAX = 8


def damped_system(system: System, zeta: float) -> System:
    """``system`` with the same modal damping ratio ``zeta`` on every elastic mode (0: undamped)."""
    from .. import modal_damping   # the flat public API (lazy)

    z = scalar("zeta", zeta, nonnegative=True)
    return system.undamped() if z == 0 else modal_damping(system, z)


def explorer_response(system: System, t, *, x0, v0, F0: float = 0.0, Omega: float = 0.0,
                      method: str = "modal"):
    """Response to initial conditions and a harmonic force F0 sin(Omega t) on the last DOF.

    Parameters
    ----------
    system : vibkit.System
        With its damping (see :func:`damped_system`).
    t : array_like, shape (nt,)
        Times [s], starting at the initial state.
    x0, v0 : array_like, shape (n,)
        Initial displacements [m] and velocities [m/s].
    F0 : float
        Force amplitude [N] on the last DOF; 0 gives free vibration.
    Omega : float
        Forcing frequency [rad/s], >= 0.
    method : {"modal", "direct"}
        ``"modal"``: :func:`vibkit.free_response` (closed form) when F0 = 0, otherwise
        :func:`vibkit.forced_response` (modal, exact for the piecewise-linear force through
        the samples on ``t``).  ``"direct"``: :func:`vibkit.forced_response` with
        ``method="direct"`` on the exact force f(t), the independent reference.

    Returns
    -------
    vibkit.Response

    Notes
    -----
    M x'' + C x' + K x = F0 sin(Omega t) e_n with x(t0) = x0, x'(t0) = v0.  The modal result
    differs from the direct one by the sampling of the force (relative ~ (Omega dt)² / 8)
    plus the integrator tolerance (~1e-9).

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> r = explorer_response(vk.chain([1.0], [4.0]), np.array([0.0, np.pi / 2]), x0=[1.0], v0=[0.0])
    >>> print(r.x.round(12))
    [[ 1. -1.]]
    """
    from .. import forced_response, free_response

    option("method", method, ("modal", "direct"))
    F0 = scalar("F0", F0)
    W = scalar("Omega", Omega, nonnegative=True)
    t = time_grid("t", t)
    n = system.n
    e = np.zeros(n)
    e[-1] = 1.0
    if method == "modal":
        if F0 == 0.0:
            return free_response(system, t, x0, v0)
        F = np.outer(e, F0 * np.sin(W * t))
        return forced_response(system, t, F, x0, v0, method="modal")
    return forced_response(system, t, lambda tau: e * (F0 * np.sin(W * tau)), x0, v0, method="direct")


class ResponseExplorer(Explorer):
    """Time response of a chain to initial conditions and a harmonic force, modal vs direct.

    Controls: ``x0`` (amplitude of an initial displacement with the shape of the static
    deflection under a tip load), ``v0`` (initial velocity of the last mass), ``F0`` and
    ``Omega`` (force F0 sin(Omega t) on the last mass), ``zeta`` (modal damping ratio of every
    mode) and ``compare`` (also integrate directly with DOP853, slower, and overlay it).
    Artists: ``lines`` (modal x_i(t), one per DOF), ``direct_lines`` (dashed; empty data when
    not compared), ``frf_line`` (|H_nn(omega)| of the last DOF), ``omega_marker`` (the
    forcing frequency) and ``natural_lines`` (stems at the natural frequencies).
    State: ``system`` (damped), ``response`` (modal), ``direct`` (or None; the direct
    response of the last values compared is kept, so ``compare`` off and on again with the
    same values integrates nothing again), ``difference`` (max |x_modal - x_direct| /
    max |x_direct|, or None).

    Your system: any :class:`vibkit.System` (its own damping is replaced by the modal
    damping of the slider, and the readout says so), or a callable ``system(**params)``
    returning one with one control per parameter in ``parameters`` (see
    :func:`vibkit.widgets.explore`), rebuilt when a control moves; it must keep the number
    of DOFs of the first one, and ``error`` says why the last values gave nothing to show
    (the figure keeps the last valid system), else None.

    Notes
    -----
    Modal superposition: x = X q with q_r'' + 2 zeta omega_r q_r' + omega_r² q_r = X_rᵀ f(t),
    q_r(0) = X_rᵀ M x0, q_r'(0) = X_rᵀ M v0 (mass-normalised X).
    """

    def __init__(self, system: System | None = None, *, t_end: float = 30.0, nt: int = 1201,
                 params=None):
        if system is None and params is not None:
            raise ParameterError("params gives slider ranges for the arguments of a system callable; "
                                 f"no system was given, so params must be None; got {params!r}")
        base = chain([1.0] * 3, [1.0] * 3) if system is None else system
        if not isinstance(base, System) and not callable(base):
            raise ParameterError(f"system must be a vibkit System, a callable system(**params) returning "
                                 f"one, or None; got {type(base).__name__}")
        self.source = SystemSource(base, params)
        self.parameters = self.source.sliders
        self.error = None
        self._busy = False
        self._direct_cache = None        # ((system, x0, v0, F0, Omega), direct response)
        base = self.source.system
        self.base = base.undamped()
        #: the readout says so when the given system's own damping is replaced
        self.replaced_damping = base.is_damped
        T = scalar("t_end", t_end, positive=True)
        if isinstance(nt, bool) or not isinstance(nt, (int, np.integer)) or nt < 2:
            raise ParameterError(f"nt must be an integer >= 2; got {nt!r}")
        self.t = np.linspace(0.0, T, int(nt))
        m = modes(self.base)
        self.omega_n = m.omega
        from .expansion import shape_vector

        self._shape = shape_vector(self.base, "tip load" if not m.rigid.any() else "first mass")
        wmax = float(m.omega.max()) or 1.0
        style = {"description_width": "initial"}
        self.x0 = widgets.FloatSlider(value=1.0, min=-1.0, max=1.0, step=0.05,
                                      description="initial displacement x0", style=style)
        self.v0 = widgets.FloatSlider(value=0.0, min=-1.0, max=1.0, step=0.05,
                                      description="initial velocity v0 (last)", style=style)
        self.zeta = widgets.FloatSlider(value=0.02, min=0.0, max=0.3, step=0.01,
                                        description="damping ratio ζ", style=style)
        self.F0 = widgets.FloatSlider(value=0.0, min=0.0, max=1.0, step=0.05,
                                      description="force F0 [N]", style=style)
        self.Omega = widgets.FloatSlider(value=round(float(m.omega[m.omega > 0][0]), 2) if (m.omega > 0).any() else 1.0,
                                         min=0.0, max=round(1.3 * wmax, 2), step=0.01,
                                         description="forcing Ω [rad/s]", style=style)
        self.compare = widgets.Checkbox(value=False, description="compare with direct integration",
                                        indent=False, layout=widgets.Layout(width="auto"))
        super().__init__(list(self.parameters.values()) + [self.x0, self.v0, self.zeta, self.F0,
                                                           self.Omega, self.compare], figsize=(9.5, 3.8))
        ax_t, ax_f = self.figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.8, 1]})
        self.time_ax, self.frf_ax = ax_t, ax_f
        n = self.base.n
        self.lines = [ax_t.plot(self.t, np.zeros_like(self.t), lw=scaled(1.5), label=d)[0] for d in self.base.dofs]
        self.direct_lines = [ax_t.plot([], [], "--", color="k", lw=scaled(0.9))[0] for _ in range(n)]
        self.direct_lines[0].set_label("direct")
        ax_t.set_xlim(self.t[0], self.t[-1])
        ax_t.set_xlabel("t [s]")
        quantity = dof_quantity(self.base.dofs)
        ax_t.set_ylabel(quantity)
        if n <= LEGEND_MAX:
            ax_t.legend(loc="upper right", ncol=2)
        else:
            ax_t.set_title(f"all {n} DOFs (no legend)")
        # cell-centred grid: never omega = 0 (rigid modes) and, to rounding, never exactly
        # an undamped natural frequency, where the receptance is infinite
        self._w = (np.arange(600) + 0.5) * (1.3 * wmax / 600)
        (self.frf_line,) = ax_f.plot(self._w, np.ones_like(self._w), color="C0")
        (self.natural_lines,) = ax_f.plot(*stems(self.omega_n, np.ones(n)), ":", color="0.5", lw=scaled(0.8))
        (self.omega_marker,) = ax_f.plot([], [], "o", color="C3")
        ax_f.set_yscale("log")
        ax_f.set_xlabel("ω [rad/s]")
        ax_f.set_ylabel("|H(ω)| " + {"displacement [m]": "[m/N]", "rotation [rad]": "[rad/(N m)]"}.get(
            quantity, "[m/N or rad/(N m)]"))
        ax_f.set_title(f"|H| at {self.base.dofs[-1]} (force there)")
        self.animate(*self.lines, *self.direct_lines, self.omega_marker, self.frf_line, self.natural_lines)
        ax_f.set_ylim(1.0, 10.0)
        self._observe(self._on_model, *self.parameters.values())
        self._observe(self._on_damping, self.zeta)
        self._observe(self._on_change, self.x0, self.v0, self.F0, self.Omega, self.compare)
        self._on_damping()

    def _on_model(self, change=None):
        """Rebuild the user's system; a failure is shown in the readout and changes nothing."""
        from .expansion import shape_vector

        try:
            system = self.source.build()
            if system.n != self.base.n:
                raise ModelError(f"the system has {system.n} DOFs for these values; the response "
                                 f"explorer shows systems of {self.base.n} DOFs (the first one built)")
            base = system.undamped()
            m = modes(base)
            shape = shape_vector(base, "tip load" if not m.rigid.any() else "first mass")
        except VibkitError as exc:
            self.error = error_text(exc)
            self.readout.value = error_html("system", self.error, "system")
            return
        self.error = None
        self.base, self.omega_n, self._shape = base, m.omega, shape
        self.replaced_damping = system.is_damped
        wmax = float(m.omega.max()) or 1.0
        self._w = (np.arange(600) + 0.5) * (1.3 * wmax / 600)
        self.frf_line.set_xdata(self._w)
        self.fit_limits(self.frf_ax, "x", 0.0, 1.3 * wmax, shrink=0.6)
        self._busy = True
        try:
            self.Omega.max = max(round(1.3 * wmax, 2), self.Omega.min + self.Omega.step)
        finally:
            self._busy = False
        self._on_damping()

    def _on_damping(self, change=None):
        from .. import frf

        if self._busy:
            return
        self.system = damped_system(self.base, self.zeta.value)
        H = np.abs(frf(self.system, self._w)[-1, -1])
        self.frf_line.set_ydata(H)
        lo, hi = float(H.min()), float(H.max())
        self.fit_limits(self.frf_ax, "y", lo / 2, hi * 2, shrink=0.6, log=True)
        y0, y1 = self.frf_ax.get_ylim()
        self.natural_lines.set_data(*stems(self.omega_n, np.full(self.omega_n.size, y1), base=y0))
        self._H = H
        self._on_change()

    def _on_change(self, change=None):
        if self._busy:
            return
        x0 = self.x0.value * self._shape
        v0 = np.zeros(self.base.n)
        v0[-1] = self.v0.value
        kw = dict(x0=x0, v0=v0, F0=self.F0.value, Omega=self.Omega.value)
        r = self.response = explorer_response(self.system, self.t, method="modal", **kw)
        for line, row in zip(self.lines, r.x):
            line.set_ydata(row)
        self.direct = self.difference = None
        if self.compare.value:
            # the direct integration of the last values is kept: the check box off and on
            # again, or back to the values compared, integrates nothing again
            key = (self.system, self.x0.value, self.v0.value, self.F0.value, self.Omega.value)
            cached = self._direct_cache
            if cached is not None and cached[0][0] is key[0] and cached[0][1:] == key[1:]:
                d = self.direct = cached[1]
            else:
                d = self.direct = explorer_response(self.system, self.t, method="direct", **kw)
                self._direct_cache = (key, d)
            self.difference = float(np.max(np.abs(r.x - d.x)) / max(np.max(np.abs(d.x)), 1e-300))
            for line, row in zip(self.direct_lines, d.x):
                line.set_data(self.t, row)
        else:
            for line in self.direct_lines:
                line.set_data([], [])
        peak = float(np.max(np.abs(r.x))) or 1.0
        # the force's amplitude scales the response: headroom for the next steps of a drag
        self.fit_limits(self.time_ax, "y", -1.15 * peak, 1.15 * peak, shrink=0.4, grow=1.3)
        W = self.Omega.value
        self.omega_marker.set_data([W], [np.interp(W, self._w, self._H)])
        text = (f"ζ = {self.zeta.value:.2f}, force {self.F0.value:.2f} sin({W:.2f} t) N; "
                f"ω_n = [{', '.join(f'{w:.4f}' for w in self.omega_n)}] rad/s; "
                f"max |x| = {peak:.4g} m ({r.method})")
        if self.replaced_damping:
            text += "<br>the system's own damping matrix C is replaced by modal damping ζ (slider)"
        if self.difference is not None:
            dt = float(self.t[1] - self.t[0])
            text += (f"<br>direct integration ({self.direct.method}): max |x_modal − x_direct| / "
                     f"max |x| = {self.difference:.2e} (the modal route takes the force as sampled "
                     f"on the time grid, expect about (Ω Δt)²/8 = {(W * dt) ** 2 / 8:.1e})")
        self.readout.value = text
        self.redraw(full=False)


def response_explorer(system: System | None = None, *, t_end: float = 30.0,
                      nt: int = 1201, params=None) -> ResponseExplorer:
    """Explore free and forced response: initial conditions, forcing frequency, damping.

    Parameters
    ----------
    system : vibkit.System, optional
        Any System (builders, :mod:`vibkit.fem`, your matrices), or a callable
        ``system(**params)`` returning one (rebuilt when a control moves, same number of
        DOFs).  Default: the 3-mass
        fixed-free chain (m = 1 kg, k = 1 N/m).  Its damping is replaced by modal damping
        ``zeta`` from the slider (the readout says so when it had a C).
    t_end : float
        Length of the time window [s].
    nt : int
        Number of time samples.
    params : dict, optional
        Control ranges of a callable ``system`` (as :func:`~vibkit.widgets.modes_explorer`).

    Returns
    -------
    ResponseExplorer

    Raises
    ------
    ParameterError

    Examples
    --------
    >>> from vibkit.widgets import response_explorer
    >>> ex = response_explorer(nt=201)
    >>> ex.zeta.value = 0.0
    >>> print(f"{ex.response.x[2, 0]:.4f}")   # x0 = static tip-load shape, last entry 1
    1.0000
    """
    return ResponseExplorer(system, t_end=t_end, nt=nt, params=params)
