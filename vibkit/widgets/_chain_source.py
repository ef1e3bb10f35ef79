"""The chain an MSTMM explorer shows, and how its deflections are drawn (internal).

:class:`ChainSource` turns the explorers' ``chain`` / ``params`` arguments into controls:

* a :class:`vibkit.mstmm.Chain` is shown as it is (no model sliders);
* a callable ``chain(**params)`` returning a Chain gets one slider per parameter, ranges
  from ``params = {"k": (0.1, 10.0), ...}`` (or ``(lo, hi, initial)``, a :class:`Param` or a
  :class:`Choice`: :mod:`._model_source`), and is called again with the slider values
  whenever one moves.

:class:`ShapeAxes` draws deflections of one chain on one axes: a 1-D chain as displacement
against the axial position; a planar chain as its deformed structure (global ``X, Y``
added to the undeformed positions, magnified by one factor) over the undeformed one, with
equal aspect.  Both update their artists in place (``set_data``).
"""

from __future__ import annotations

import numpy as np

from .._checks import positive_int
from .._plot_context import scaled
from ..errors import ModelError, ParameterError
from ..plotting import PLANAR_SCALE_FRACTION
from ._model_source import Choice, ModelSource, Param, call_text

__all__ = ["Param", "Choice", "ChainSource", "ShapeAxes", "UNITS", "planar_size", "mode_budget",
           "initial_modes", "html_escape", "error_text", "error_html"]

#: Units of the state components of every chain kind (:mod:`vibkit.mstmm.kinds`).
UNITS = {"X": "m", "Y": "m", "Theta": "rad", "Theta_x": "rad", "M": "N m", "Mx": "N m",
         "Q": "N", "Qx": "N", "Qy": "N"}


class ChainSource(ModelSource):
    """The chain of an explorer: fixed, or rebuilt by ``chain(**values)`` from its sliders.

    Parameters
    ----------
    chain : Chain or callable
    params : dict, optional
        Required with a callable, refused with a Chain: ``name -> (lo, hi)``,
        ``(lo, hi, initial)``, :class:`Param` or :class:`Choice` (see
        :mod:`._model_source`).

    Attributes
    ----------
    sliders : dict
        Parameter name -> control (empty for a fixed chain).
    chain : Chain
        The chain built at construction (``build()`` makes the current one).
    kind : str
        Its kind; every chain the callable returns must have it.

    Raises
    ------
    ParameterError
        ``chain`` neither a Chain nor a callable, bad ``params`` (names the callable does
        not accept, ranges, initial values), or the callable raising or returning no Chain.
    """

    what = "chain"
    type_text = "vibkit.mstmm.Chain"

    def __init__(self, chain, params=None):
        from ..mstmm.chain import Chain

        self.model_type = Chain
        super().__init__(chain, params)
        self.kind = self.chain.kind

    @property
    def chain(self):
        """The chain built at construction."""
        return self.model

    def build_for(self, n_modes: int) -> tuple:
        """``(chain, n)``: :meth:`build` and how many of ``n_modes`` it can show (all of a
        lumped chain's modes when it has fewer; a fixed chain was checked at construction)."""
        chain = self.build()
        budget = None if self.fixed else mode_budget(chain)
        return chain, n_modes if budget is None else min(n_modes, budget)

    def build(self):
        """The chain for the current slider values (the fixed chain itself if fixed).

        Raises ParameterError (the callable failed) or ModelError (it changed the kind)."""
        if self.fixed:
            return self.chain
        values = self.values()
        chain = self._build(values)
        if chain.kind != self.kind:
            raise ModelError(f"{call_text('chain', values)} returned a {chain.kind} chain; the explorer "
                             f"shows {self.kind} chains (the kind of the first chain built)")
        return chain


def mode_budget(chain):
    """How many modes ``chain`` has: None (infinitely many: it has beams, rods or shafts), or
    the number of its lumped modes (all of them, by :func:`vibkit.mstmm.modes`)."""
    from ..mstmm.eigen import modes as find_modes

    if any(e.is_member for e in chain.elements):
        return None
    return len(find_modes(chain))


def initial_modes(name: str, value, default: int, budget, maximum: int) -> int:
    """The initial number of modes of an explorer: ``value`` (checked against ``maximum`` and
    the chain's ``budget``) or, when None, ``default`` capped by both."""
    cap = maximum if budget is None else min(maximum, budget)
    if value is None:
        return min(default, cap)
    n = positive_int(name, value, maximum=maximum)
    if budget is not None and n > budget:
        raise ParameterError(f"{name} must be <= {budget}: the chain has only {budget} modes "
                             f"(one per degree of freedom with mass); got {n}")
    return n


def html_escape(text: str) -> str:
    """``text`` safe inside the HTML readout."""
    import html

    return html.escape(text, quote=False)


def error_text(exc) -> str:
    """How an explorer keeps a refused update: the exception's class and message."""
    return f"{type(exc).__name__}: {exc}"


def error_html(what: str, error: str, model: str = "chain") -> str:
    """Readout line of a refused update: ``these values give no <what> to show: <error>``
    (the figure keeps the last valid ``model``)."""
    return (f"<b style='color:#b00'>these values give no {what} to show</b>: {html_escape(error)} "
            f"(the figure shows the last valid {model})")


def _bbox(xy):
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return lo, hi, float(np.hypot(*(hi - lo)))


def planar_size(xy) -> float:
    """Size of a planar structure at positions ``xy``: the diagonal of its bounding box."""
    return _bbox(np.asarray(xy))[2]


class ShapeAxes:
    """Deflection artists of one chain kind on ``ax`` (see the module docstring).

    ``lines``: name -> ``plot`` keyword arguments of each deformed line (created empty).
    1-D chains: ``ax`` gets an axis line at 0; planar chains: ``structure_line`` (the
    undeformed structure, grey) and equal aspect.  :meth:`set_chain` fixes the limits for a
    chain; :meth:`show` sets one line's data.
    """

    def __init__(self, explorer, ax, planar: bool, lines: dict, *, xlabel="x [m]", ylabel=""):
        self.explorer, self.ax, self.planar = explorer, ax, planar
        if planar:
            (self.structure_line,) = ax.plot([], [], color="0.7", lw=scaled(1.2), zorder=1)
            explorer.animate(self.structure_line)      # a callable may move it
            ax.set_aspect("equal", adjustable="box")     # limits are set, the box follows
            ax.set_ylabel("y [m]")
        else:
            self.structure_line = None
            ax.axhline(0.0, color="0.6", lw=scaled(0.8))
            ax.set_ylabel(ylabel)
        ax.set_xlabel(xlabel)
        self.lines = {name: ax.plot([], [], **kw)[0] for name, kw in lines.items()}

    def set_chain(self, samples, reach: float = 0.0) -> bool:
        """Limits (and the undeformed structure) for a new chain; ``samples`` is a deflection
        line of it (:func:`vibkit.mstmm.sampling.deflection_line`), giving the positions;
        ``reach`` [m] the largest displacement that will be drawn (planar chains).  True if
        the limits changed (the figure then takes a complete draw).

        The limits follow the structure with hysteresis, so that a slider moving or resizing
        it a little keeps them and the update draws only the animated artists: planar, they
        are kept while the structure with its margin (``reach`` plus 5 % of its size) lies
        inside them and fills at least 60 % of them, else refitted with a tenth of that to
        spare; 1-D, by :meth:`Explorer.fit_limits`."""
        if self.planar:
            xy = samples.xy
            self.structure_line.set_data(xy[:, 0], xy[:, 1])
            lo, hi, size = _bbox(xy)
            pad = (reach + 0.05 * size) or 1.0        # nothing moves, no extent: a metre around
            need = np.array([lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad])
            have = np.array(self.ax.get_xlim() + self.ax.get_ylim())
            inside = np.all(have[::2] <= need[::2]) and np.all(need[1::2] <= have[1::2])
            filled = np.ptp(need.reshape(2, 2), axis=1).sum() >= 0.6 * np.ptp(have.reshape(2, 2), axis=1).sum()
            if inside and filled:
                return False
            room = 0.1 * (size or pad)                # refit with room to grow
            self.ax.set_xlim(need[0] - room, need[1] + room)
            self.ax.set_ylim(need[2] - room, need[3] + room)
            return True
        x = samples.x
        pad = 0.03 * (float(x[-1] - x[0]) or 1.0)
        xlim = self.ax.get_xlim()
        self.explorer.fit_limits(self.ax, "x", float(x[0]) - pad, float(x[-1]) + pad, shrink=0.8)
        return self.ax.get_xlim() != xlim

    def show(self, name: str, d, scale: float = 1.0, k=None, *, points: bool = False) -> None:
        """Set line ``name`` to the deflection ``d`` (time index ``k`` if it has a time axis),
        multiplied by ``scale``: 1-D ``(x, scale y)``; planar the deformed positions
        ``d.deformed(scale)`` (of the connection points with ``points=True``)."""
        sel = (slice(None),) if k is None else (slice(None), k)
        if self.planar:
            x, y = d.deformed(scale, points=points)
            self.lines[name].set_data(x[sel], y[sel])
        else:
            x, y = (d.x_points, d.y_points) if points else (d.x, d.y)
            self.lines[name].set_data(x, scale * y[sel])
