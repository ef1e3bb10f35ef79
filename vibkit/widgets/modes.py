"""Mode explorer: natural frequencies and animated mode shapes of lumped chains or your system.

The computation is :func:`chain_system` (sliders -> :class:`vibkit.System` through the
builders), or your own :class:`vibkit.System` (fixed, or rebuilt by your function from its
sliders), followed by :func:`vibkit.modes`; the widget only maps controls to those
arguments and updates its artists.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .._checks import option, positive_int, scalar
from .._plot_context import scaled
from ..builders import chain, freight_cars, torsional_chain
from ..errors import ParameterError, VibkitError
from ..modal import modes
from ._base import Explorer, index_ticks, stems
from ._chain_source import error_html, error_text
from ._model_source import SystemSource

__all__ = ["ModesExplorer", "modes_explorer", "chain_system", "KINDS"]

#: Label under the moving DOFs of a user's system (no chain layout is known).
USER_MOTION_LABEL = "each DOF moving about its place: i + 0.35 X_i cos ωt"
#: The chain arguments, with their defaults (left out when a system is given).
_CHAIN_DEFAULTS = {"n": 3, "mass": 1.0, "stiffness": 1.0, "left": "fixed", "right": "free"}

#: System types offered by the explorer.
KINDS = ("chain", "torsional", "freight")
_LABELS = {"chain": ("spring-mass chain", "m [kg]", "k [N/m]", "x"),
           "torsional": ("torsional chain", "J [kg m²]", "kt [N m/rad]", "θ"),
           "freight": ("freight cars (free-free)", "m [kg]", "k [N/m]", "x")}
PHASE_STEPS = 48


def chain_system(kind: str, n: int, mass: float, stiffness: float, *, left: str = "fixed",
                 right: str = "free"):
    """A uniform chain of ``n`` equal masses (or disks) and equal springs.

    Parameters
    ----------
    kind : {"chain", "torsional", "freight"}
        Spring-mass chain (:func:`vibkit.chain`), torsional chain
        (:func:`vibkit.torsional_chain`) or freight cars (:func:`vibkit.freight_cars`,
        always free-free; ``left`` and ``right`` are ignored).
    n : int
        Number of masses (>= 2 for freight cars).
    mass : float
        Every mass [kg] or inertia [kg m²], > 0.
    stiffness : float
        Every spring [N/m] or shaft segment [N m/rad], > 0.
    left, right : {"fixed", "free"}

    Returns
    -------
    vibkit.System

    Examples
    --------
    >>> s = chain_system("chain", 3, 1.0, 1.0)
    >>> s.K.tolist()
    [[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]]
    """
    option("kind", kind, KINDS)
    n = positive_int("n", n)
    m = scalar("mass", mass, positive=True)
    k = scalar("stiffness", stiffness, positive=True)
    if kind == "freight":
        if n < 2:
            raise ParameterError(f"n must be >= 2 for freight cars (one spring per gap); got {n}")
        return freight_cars([m] * n, [k] * (n - 1))
    count = n - 1 + (left == "fixed") + (right == "fixed")
    if count == 0:
        raise ParameterError("a single free-free mass has no spring; choose n >= 2 or a fixed end")
    build = chain if kind == "chain" else torsional_chain
    return build([m] * n, [k] * count, left=left, right=right)


def motion_label(left: str, right: str) -> str:
    """Label under the moving masses: which ends are walls.

    >>> print(motion_label("free", "free"))
    the masses moving along the chain (free-free: no walls)
    """
    fixed = [side for side, end in (("left", left), ("right", right)) if end == "fixed"]
    where = ("free-free: no walls" if not fixed else "walls: fixed ends" if len(fixed) == 2
             else f"wall: fixed {fixed[0]} end")
    return f"the masses moving along the chain ({where})"


class ModesExplorer(Explorer):
    """Natural frequencies and animated mode shapes of a uniform chain.

    Controls (attributes): ``kind``, ``n``, ``mass``, ``stiffness``, ``left``, ``right``,
    ``mode`` (1-based), ``play`` (an :class:`ipywidgets.Play` driving ``phase``).
    Artists: ``shape_line`` (mode shape, largest component 1), ``motion_line`` (shape times
    cos(phase)), ``masses`` (the masses displaced along the chain), ``freq_stems`` and
    ``freq_marker`` (all natural frequencies, the selected one marked).
    State: ``system`` and ``modes`` (the :func:`vibkit.modes` result shown).

    Your system (``system=``): a :class:`vibkit.System` (any: builders, :mod:`vibkit.fem`,
    your matrices; damping is ignored, the modes are those of K X = omega² M X), or a
    callable ``system(**params)`` returning one, with one control per parameter in
    ``parameters`` (ranges from ``params``, see :func:`vibkit.widgets.explore`).  Then the
    chain controls (``kind``, ``n``, ``mass``, ``stiffness``, ``left``, ``right``) are None;
    a system made by the chain builders (:func:`vibkit.chain`, :func:`vibkit.torsional_chain`,
    :func:`vibkit.freight_cars`: it has a schematic) is drawn with its springs and walls,
    any other each DOF about its own place (no springs, no walls); ``error`` says
    why the last control values gave no system or no modes (the figure keeps the last valid
    one), else None.

    Notes
    -----
    Mode r solves K X_r = omega_r^2 M X_r; the animation shows x(t) = X_r cos(omega_r t),
    with the phase omega_r t stepped by the Play control.
    """

    def __init__(self, kind="chain", n=None, mass=None, stiffness=None, *, left=None,
                 right=None, max_n=10, system=None, params=None):
        given = {k: v for k, v in (("n", n), ("mass", mass), ("stiffness", stiffness),
                                   ("left", left), ("right", right)) if v is not None}
        if not isinstance(kind, str) and system is None:      # modes_explorer(my_system)
            kind, system = None, kind
        self.error = None
        if system is not None:
            if kind not in (None, "chain") or given:
                extra = sorted(given) + (["kind"] if kind not in (None, "chain") else [])
                raise ParameterError(f"{', '.join(extra)} describe the built-in uniform chain; with "
                                     f"system=... leave them out (got {', '.join(extra)})")
            self.source = SystemSource(system, params)
            self._init_user()
            return
        if params is not None:
            raise ParameterError(f"params gives slider ranges for the arguments of a system callable; "
                                 f"no system was given, so params must be None; got {params!r}")
        self.source = None
        c = {**_CHAIN_DEFAULTS, **given}
        n, mass, stiffness, left, right = c["n"], c["mass"], c["stiffness"], c["left"], c["right"]
        max_n = positive_int("max_n", max_n)
        chain_system(kind, n, mass, stiffness, left=left, right=right)  # validate first
        if n > max_n:
            raise ParameterError(f"n must be <= max_n={max_n}; got {n}")
        style = {"description_width": "initial"}
        self.parameters = {}
        self.kind = widgets.Dropdown(options=[(_LABELS[k][0], k) for k in KINDS], value=kind,
                                     description="system", style=style)
        self.n = widgets.IntSlider(value=n, min=1, max=max_n, description="masses n", style=style)
        # log sliders spanning a decade either side of the initial value
        self.mass = widgets.FloatLogSlider(value=mass, base=10, min=np.log10(mass) - 1,
                                           max=np.log10(mass) + 1, step=0.01, description="m [kg]",
                                           style=style)
        self.stiffness = widgets.FloatLogSlider(value=stiffness, base=10, min=np.log10(stiffness) - 1,
                                                max=np.log10(stiffness) + 1, step=0.01,
                                                description="k [N/m]", style=style)
        self.left = widgets.Dropdown(options=["fixed", "free"], value=left, description="left end")
        self.right = widgets.Dropdown(options=["fixed", "free"], value=right, description="right end")
        self.mode = widgets.IntSlider(value=1, min=1, max=n, description="mode", style=style)
        self.phase = widgets.IntSlider(value=0, min=0, max=PHASE_STEPS - 1, description="phase",
                                       readout=False)
        self.play = widgets.Play(value=0, min=0, max=PHASE_STEPS - 1, interval=60, description="animate")
        widgets.link((self.play, "value"), (self.phase, "value"))
        super().__init__([self.kind, self.n, self.mass, self.stiffness, self.left, self.right,
                          self.mode, widgets.HBox([self.play, self.phase])], figsize=(9.0, 4.2))
        self._build_axes()
        self.animate(self.shape_line, self.motion_line, self.springs, self.masses, self.freq_stems,
                     self.freq_marker)
        self._holding = False
        self._layout = None
        self._ends = (left, right)
        self._observe(self._on_system, self.kind, self.n, self.mass, self.stiffness, self.left, self.right)
        self._observe(self._on_mode, self.mode)
        self._observe(self._on_phase, self.phase)
        self._on_system()

    def _init_user(self):
        """Controls, artists and first modes for a user's system (``self.source``)."""
        self.kind = self.n = self.mass = self.stiffness = self.left = self.right = None
        self.parameters = self.source.sliders
        self.system = self.source.system
        self.modes = modes(self.system, normalize="max")     # a first system without modes: raise
        style = {"description_width": "initial"}
        self.mode = widgets.IntSlider(value=1, min=1, max=self.system.n, description="mode", style=style)
        self.phase = widgets.IntSlider(value=0, min=0, max=PHASE_STEPS - 1, description="phase",
                                       readout=False)
        self.play = widgets.Play(value=0, min=0, max=PHASE_STEPS - 1, interval=60, description="animate")
        widgets.link((self.play, "value"), (self.phase, "value"))
        super().__init__(list(self.parameters.values()) + [self.mode, widgets.HBox([self.play, self.phase])],
                         figsize=(9.0, 4.2))
        self._build_axes()
        self.animate(self.shape_line, self.motion_line, self.springs, self.masses, self.freq_stems,
                     self.freq_marker)
        self._holding = False
        self._layout = None
        self._key = self.source.key()
        self._observe(self._on_user_system, *self.parameters.values())
        self._observe(self._on_mode, self.mode)
        self._observe(self._on_phase, self.phase)
        self._sym = "x"
        self._draw_system()
        self._on_mode()

    def _on_user_system(self, change=None):
        """Rebuild the user's system for the current control values; a failure is shown in
        the readout and changes nothing else (the figure keeps the last valid system)."""
        key = self.source.key()
        if key == self._key:            # back to the system shown: nothing to rebuild
            self.error = None
            self._on_mode()
            return
        try:
            system = self.source.build()
            m = modes(system, normalize="max")
        except VibkitError as exc:
            self.error = error_text(exc)
            self.readout.value = error_html("system", self.error, "system")
            return
        self.error = None
        self._key, self.system, self.modes = key, system, m
        self._holding = True
        try:
            self.mode.value = min(self.mode.value, system.n)
            self.mode.max = system.n
        finally:
            self._holding = False
        self._draw_system()
        self._on_mode()

    # -- figure -----------------------------------------------------------------------
    def _build_axes(self):
        fig = self.figure
        gs = fig.add_gridspec(2, 2, width_ratios=[2.2, 1], height_ratios=[3, 1])   # constrained layout
        self.shape_ax = fig.add_subplot(gs[0, 0])
        self.motion_ax = fig.add_subplot(gs[1, 0])
        self.freq_ax = fig.add_subplot(gs[:, 1])
        ax = self.shape_ax
        ax.axhline(0.0, color="0.6", lw=scaled(0.8), zorder=0)
        (self.shape_line,) = ax.plot([], [], "o--", color="0.55", lw=scaled(1), label="mode shape")
        (self.motion_line,) = ax.plot([], [], "o-", color="C0", lw=scaled(2), label="x(t) = X cos ωt")
        ax.set_ylim(-1.2, 1.2)
        ax.set_ylabel("shape (max = 1)")
        ax.legend(loc="lower left")
        ax = self.motion_ax
        (self.springs,) = ax.plot([], [], "-", color="0.5", lw=scaled(1))
        (self.masses,) = ax.plot([], [], "s", color="C0", ms=scaled(11))
        (self.walls,) = ax.plot([], [], "|", color="k", ms=scaled(22), mew=scaled(3))
        ax.set_ylim(-1, 1)
        ax.set_yticks([])
        ax.set_xticks([])     # aligned with the DOF axis above; fewer texts, faster redraws
        ax.set_xlabel(motion_label("fixed", "free"))
        ax = self.freq_ax
        (self.freq_stems,) = ax.plot([], [], "-", color="C0", lw=scaled(2))
        (self.freq_marker,) = ax.plot([], [], "o", color="C3", ms=scaled(9))
        ax.set_xlabel("ω [rad/s]")
        ax.set_ylabel("mode")
        ax.set_title("natural frequencies")

    # -- callbacks --------------------------------------------------------------------
    def _on_system(self, change=None):
        if self._holding:
            return
        kind = self.kind.value
        label, mlabel, klabel, sym = _LABELS[kind]
        self._holding = True
        try:
            freight = kind == "freight"
            if freight and not self.left.disabled:       # the menus show the ends: free-free
                self._ends = (self.left.value, self.right.value)
                self.left.value = self.right.value = "free"
            elif not freight and self.left.disabled:     # back to the ends chosen before
                self.left.value, self.right.value = self._ends
            self.left.disabled = self.right.disabled = freight
            self.n.min = 2 if freight or (self.left.value == "free" and self.right.value == "free") else 1
            self.mass.description, self.stiffness.description = mlabel, klabel
            self.system = chain_system(kind, self.n.value, self.mass.value, self.stiffness.value,
                                       left=self.left.value, right=self.right.value)
            self.modes = modes(self.system, normalize="max")
            self.mode.max = self.system.n
        finally:
            self._holding = False
        self._sym = sym
        self._draw_system()
        self._on_mode()

    def _draw_system(self):
        n = self.system.n
        w = self.modes.omega
        # horizontal stems from omega = 0 to omega_r at the height of mode r
        ys, xs = stems(np.arange(1, n + 1), w)
        self.freq_stems.set_data(xs, ys)
        wm = max(float(w[-1]), 1e-12)
        self.fit_limits(self.freq_ax, "x", -0.05 * wm, 1.12 * wm)
        user = self.source is not None and self._chain_layout() is None
        layout = (n, self._end("left"), self._end("right"), self.system.dofs, user)
        if layout == self._layout:       # same axes: only the animated artists change
            return
        self._layout = layout
        self.freq_ax.set_ylim(0.4, n + 0.6)
        index_ticks(self.freq_ax.yaxis, n)
        dof = np.arange(1, n + 1)
        self.shape_ax.set_xlim(0.5 if self._end("left") == "free" else -0.2, n + (0.5 if self._end("right") == "free" else 1.2))
        index_ticks(self.shape_ax.xaxis, n, self.system.dofs)
        self.motion_ax.set_xlim(self.shape_ax.get_xlim())
        walls = [x for x, end in ((0.0, self._end("left")), (n + 1.0, self._end("right"))) if end == "fixed"]
        self.walls.set_data(walls, np.zeros(len(walls)))
        self.motion_ax.set_xlabel(USER_MOTION_LABEL if user
                                  else motion_label(self._end("left"), self._end("right")))

    def _chain_layout(self):
        """The builder's schematic of a user's system (a chain drawn with its springs and
        walls), or None (drawn DOF by DOF)."""
        from ..schematic import schematic_of

        return schematic_of(self.system) if self.source is not None else None

    def _end(self, side: str) -> str:
        if self.source is not None:
            sch = self._chain_layout()
            return "free" if sch is None else getattr(sch, side)
        if self.kind.value == "freight":
            return "free"
        return getattr(self, side).value

    def _on_mode(self, change=None):
        if self._holding:
            return
        r = self.mode.value - 1
        X = self.modes.shapes[:, r]
        dof = np.arange(1, self.system.n + 1)
        self.shape_line.set_data(dof, X)
        self.freq_marker.set_data([self.modes.omega[r]], [r + 1])
        w = self.modes.omega[r]
        rows = "".join(
            f"<td style='padding:0 6px;{'font-weight:bold;color:#c00' if i == r else ''}'>"
            f"{om:.4f}</td>" for i, om in enumerate(self.modes.omega))
        if self.source is not None:     # any system: any scale of frequencies
            rows = "".join(
                f"<td style='padding:0 6px;{'font-weight:bold;color:#c00' if i == r else ''}'>"
                f"{om:.5g}</td>" for i, om in enumerate(self.modes.omega))
            kind = "rigid-body mode (ω = 0: the system moves without deforming)" \
                if self.modes.rigid[r] else f"ω = {w:.5g} rad/s, f = {w / (2 * np.pi):.5g} Hz"
        else:
            kind = "rigid-body mode (ω = 0: the whole chain moves without deforming a spring)" \
                if self.modes.rigid[r] else f"ω = {w:.4f} rad/s, f = {w / (2 * np.pi):.4f} Hz"
        note = ("<br>undamped modes: the system's damping matrix C is not used here"
                if self.source is not None and self.system.is_damped else "")
        self.readout.value = (f"<b>mode {r + 1} of {self.system.n}</b>: {kind}"
                              f"<table><tr><td>ω [rad/s]:</td>{rows}</tr></table>{note}")
        self._on_phase()

    def _on_phase(self, change=None):
        if self._holding:
            return
        r = self.mode.value - 1
        X = self.modes.shapes[:, r] * np.cos(2 * np.pi * self.phase.value / PHASE_STEPS)
        n = self.system.n
        dof = np.arange(1, n + 1)
        self.motion_line.set_data(dof, X)
        pos = dof + 0.35 * X
        ends = [0.0] if self._end("left") == "fixed" else []
        ends_r = [n + 1.0] if self._end("right") == "fixed" else []
        drawn = self.source is None or self._chain_layout() is not None
        sx = np.concatenate([ends, pos, ends_r]) if drawn else np.array([])
        self.springs.set_data(sx, np.zeros(sx.size))
        self.masses.set_data(pos, np.zeros(n))
        self.redraw(full=False)   # a new mode or phase only moves the animated artists


def modes_explorer(kind="chain", n: int | None = None, mass: float | None = None,
                   stiffness: float | None = None, *, left: str | None = None, right: str | None = None,
                   max_n: int = 10, system=None, params=None) -> ModesExplorer:
    """Explore the natural frequencies and mode shapes of a uniform chain, or of your system.

    Parameters
    ----------
    kind : {"chain", "torsional", "freight"} or vibkit.System or callable
        Initial system type (switchable in the widget); a System or a callable here is
        taken as ``system``.
    n : int
        Initial number of masses (default 3).
    mass, stiffness : float
        Initial mass [kg] (or inertia [kg m²]) and spring [N/m] (or [N m/rad]), default 1.
    left, right : {"fixed", "free"}
        Initial end conditions (default fixed-free; freight cars are always free-free).
    max_n : int
        Largest number of masses on the slider.
    system : vibkit.System or callable, optional
        Your system instead of the uniform chain (then leave ``n`` ... ``right`` out), or a
        callable ``system(**params)`` returning one, rebuilt whenever one of its controls moves.
    params : dict, optional
        With a callable ``system``: ``name -> (lo, hi)``, ``(lo, hi, initial)``,
        :class:`~vibkit.widgets.Param` or :class:`~vibkit.widgets.Choice`.

    Returns
    -------
    ModesExplorer
        An :class:`ipywidgets.VBox`; display it as the last expression of a cell.

    Raises
    ------
    OptionError, ParameterError
        For an unknown kind or end, invalid initial values, chain arguments given with a
        system, or a bad system, callable or ``params``.

    Examples
    --------
    >>> from vibkit.widgets import modes_explorer
    >>> ex = modes_explorer("chain", n=3)
    >>> ex.mode.value = 2
    >>> print(round(float(ex.freq_marker.get_xdata()[0]) ** 2, 5))
    1.55496
    """
    return ModesExplorer(kind, n, mass, stiffness, left=left, right=right, max_n=max_n, system=system,
                         params=params)
