"""Expansion explorer: a vector rebuilt from its lowest modes (the expansion theorem).

Computation: :func:`vibkit.modal.truncated_expansion` (coefficients by
:func:`vibkit.expand`) on the vectors of :func:`shape_vector`; the widget maps the controls
to those arguments and updates the lines in place.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .._checks import finite_array, option
from .._plot_context import scaled
from ..builders import chain
from ..errors import ModelError, ParameterError, ShapeError, VibkitError
from ..modal import modes, truncated_expansion
from ..plotting import dof_quantity
from ..system import System
from ._base import Explorer, index_ticks, stems
from ._chain_source import error_html, error_text
from ._model_source import SystemSource

__all__ = ["ExpansionExplorer", "expansion_explorer", "shape_vector", "VECTORS"]

#: Named vectors offered by the explorer.
VECTORS = ("tip load", "first mass", "uniform", "alternating")
#: y label of a named vector (scaled to a largest entry of 1).
NORMALIZED_LABEL = "x / max |x| (normalised)"
_LABELS = {"tip load": "static deflection under a load on the last mass (x = K⁻¹ e_n)",
           "first mass": "first mass displaced alone", "uniform": "all masses displaced equally",
           "alternating": "neighbours displaced in opposite directions", "custom": "your vector"}


def shape_vector(system: System, name: str) -> np.ndarray:
    """A named initial displacement for ``system``, scaled to a largest entry of 1.

    ``"tip load"``: the static deflection K⁻¹ e_n under a unit load on the last DOF (needs a
    restrained system); ``"first mass"``: e_1; ``"uniform"``: all ones; ``"alternating"``:
    +1, -1, +1, ...

    Examples
    --------
    >>> import vibkit as vk
    >>> print(shape_vector(vk.chain([1.0] * 3, [1.0] * 3), "tip load"))
    [0.33333333 0.66666667 1.        ]
    """
    option("name", name, VECTORS)
    n = system.n
    if name == "tip load":
        from ..modal import flexibility_matrix

        x = flexibility_matrix(system)[:, -1]
    elif name == "first mass":
        x = np.eye(n)[0]
    elif name == "uniform":
        x = np.ones(n)
    else:
        x = (-1.0) ** np.arange(n)
    return x / np.max(np.abs(x))


class ExpansionExplorer(Explorer):
    """A vector and its reconstruction from the lowest k modes, with the coefficients c_r.

    Controls: ``vector`` (a name of :data:`VECTORS`, or "custom" when a vector was given) and
    ``n_modes`` (k).  Artists: ``vector_line``, ``reconstruction_line`` (against the DOF
    number), ``coef_kept`` and ``coef_dropped`` (stems of |c_r| for the retained and the
    dropped modes).  State: ``x`` and ``expansion`` (the
    :class:`vibkit.plotting.Expansion` shown).

    Your system: any :class:`vibkit.System`, or a callable ``system(**params)`` returning one
    with one control per parameter in ``parameters`` (see :func:`vibkit.widgets.explore`),
    rebuilt when a control moves; it must keep the number of DOFs of the first one, and
    ``error`` says why the last values gave nothing to show (the figure keeps the last
    valid system), else None.

    Notes
    -----
    x = sum_r c_r X_r with c_r = X_rᵀ M x / (X_rᵀ M X_r); keeping k < n modes leaves the
    error ||x - x_k||_M / ||x||_M = sqrt(sum_{r >= k} c_r² M_r) / ||x||_M.
    """

    def __init__(self, system: System | None = None, x=None, *, n_modes: int = 1, params=None):
        if system is None:
            if params is not None:
                raise ParameterError("params gives slider ranges for the arguments of a system callable; "
                                     f"no system was given, so params must be None; got {params!r}")
            system = chain([1.0] * 6, [1.0] * 6)
        if not isinstance(system, System) and not callable(system):
            raise ParameterError(f"system must be a vibkit System, a callable system(**params) returning "
                                 f"one, or None; got {type(system).__name__}")
        self.source = SystemSource(system, params)
        self.parameters = self.source.sliders
        self.error = None
        system = self.source.system
        self.system = system
        self.modes = modes(system)
        names = [v for v in VECTORS if v != "tip load" or not self.modes.rigid.any()]
        self._custom = None
        if x is not None:
            xc = finite_array("x", x)
            if xc.shape != (system.n,):
                raise ShapeError(f"x must have shape ({system.n},); got shape {xc.shape}")
            self._custom = xc
            names = ["custom"] + names
        if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) \
                or not 1 <= n_modes <= system.n:
            raise ParameterError(f"n_modes must be an integer in [1, {system.n}]; got {n_modes!r}")
        style = {"description_width": "initial"}
        self.vector = widgets.Dropdown(options=names, value=names[0], description="vector x", style=style)
        self.n_modes = widgets.IntSlider(value=int(n_modes), min=1, max=system.n,
                                         description="modes kept k", style=style)
        super().__init__(list(self.parameters.values()) + [self.vector, self.n_modes], figsize=(9.0, 3.8))
        ax_x, ax_c = self.figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.6, 1]})
        self.vector_ax, self.coef_ax = ax_x, ax_c
        dof = np.arange(1, system.n + 1)
        ax_x.axhline(0.0, color="0.6", lw=scaled(0.8), zorder=0)
        (self.vector_line,) = ax_x.plot(dof, np.zeros(system.n), "o-", color="k", label="x")
        (self.reconstruction_line,) = ax_x.plot(dof, np.zeros(system.n), "s--", color="C3",
                                                label="sum of k modes")
        index_ticks(ax_x.xaxis, system.n, system.dofs)
        ax_x.legend(loc="best")
        self._quantity = dof_quantity(system.dofs)
        (self.coef_kept,) = ax_c.plot([], [], "-", color="C3", lw=scaled(5), solid_capstyle="butt", label="kept")
        (self.coef_dropped,) = ax_c.plot([], [], "-", color="0.7", lw=scaled(5), solid_capstyle="butt",
                                         label="dropped")
        ax_c.set_xlim(0.4, system.n + 0.6)
        index_ticks(ax_c.xaxis, system.n)
        ax_c.set_xlabel("mode r")
        ax_c.set_title("|c_r| √M_r (share of x)")
        ax_c.legend(loc="upper right")
        self.animate(self.reconstruction_line, self.coef_kept, self.coef_dropped)
        self._key = self.source.key()
        self._observe(self._on_model, *self.parameters.values())
        self._observe(self._on_vector, self.vector)
        self._observe(self._on_k, self.n_modes)
        self._on_vector()

    def _on_model(self, change=None):
        """Rebuild the user's system; a failure is shown in the readout and changes nothing."""
        key = self.source.key()
        try:
            system = self.source.build()
            if system.n != self.system.n:
                raise ModelError(f"the system has {system.n} DOFs for these values; the expansion "
                                 f"explorer shows systems of {self.system.n} DOFs (the first one built)")
            m = modes(system)
            x = self._custom if self.vector.value == "custom" else shape_vector(system, self.vector.value)
        except VibkitError as exc:
            self.error = error_text(exc)
            self.readout.value = error_html("system", self.error, "system")
            return
        self.error = None
        self.system, self.modes, self._key = system, m, key
        self._on_vector(x=x)

    def _on_vector(self, change=None, x=None):
        name = self.vector.value
        try:
            self.x = x if x is not None else (self._custom if name == "custom" else shape_vector(self.system, name))
        except VibkitError as exc:       # e.g. a tip load on a system that now has rigid modes
            self.error = error_text(exc)
            self.readout.value = error_html("vector", self.error, "vector")
            return
        self.vector_line.set_ydata(self.x)
        # the named vectors are scaled to a largest entry of 1: a shape, not a displacement
        label = self._quantity if name == "custom" else NORMALIZED_LABEL
        if label != self.vector_ax.get_ylabel():
            self.vector_ax.set_ylabel(label)
        lim = 1.15 * float(np.max(np.abs(self.x))) or 1.0
        self.vector_ax.set_ylim(-lim, lim)
        self._new_vector = True
        self._on_k()

    def _on_k(self, change=None):
        k = self.n_modes.value
        e = self.expansion = truncated_expansion(self.modes, self.x, k)
        self.reconstruction_line.set_ydata(e.reconstruction)
        share = np.abs(e.coefficients) * np.sqrt(self.modes.modal_mass)
        r = np.arange(1, self.system.n + 1)
        self.coef_kept.set_data(*stems(r[:k], share[:k]))
        self.coef_dropped.set_data(*stems(r[k:], share[k:]))
        if self._new_vector:   # the coefficients depend on x only: limits change with the vector
            self.coef_ax.set_ylim(0.0, 1.1 * max(float(share.max()), 1e-300))
            self._new_vector = False
        self.readout.value = (f"x: {_LABELS[self.vector.value]} &nbsp;|&nbsp; <b>k = {k} of "
                              f"{self.system.n} modes</b>: relative error ‖x − x_k‖_M / ‖x‖_M = "
                              f"{e.error:.3e}")
        self.redraw(full=False)


def expansion_explorer(system: System | None = None, x=None, *, n_modes: int = 1,
                       params=None) -> ExpansionExplorer:
    """Explore the expansion theorem: how many modes rebuild a vector.

    Parameters
    ----------
    system : vibkit.System or callable, optional
        Any System (builders, :mod:`vibkit.fem`, your matrices), or a callable
        ``system(**params)`` returning one (rebuilt when a control moves, same number of
        DOFs).  Default: a 6-mass fixed-free chain (m = 1 kg, k = 1 N/m).
    x : array_like, shape (n,), optional
        Your own vector; the named vectors of :data:`VECTORS` are offered as well.
    n_modes : int
        Initial number of modes kept.
    params : dict, optional
        Control ranges of a callable ``system`` (as :func:`~vibkit.widgets.modes_explorer`).

    Returns
    -------
    ExpansionExplorer

    Raises
    ------
    ParameterError, ShapeError, NotFiniteError

    Examples
    --------
    >>> from vibkit.widgets import expansion_explorer
    >>> ex = expansion_explorer()
    >>> ex.n_modes.value = 6
    >>> print(f"{ex.expansion.error:.1e}" if ex.expansion.error > 1e-12 else "exact")
    exact
    """
    return ExpansionExplorer(system, x, n_modes=n_modes, params=params)
