r"""Static, steady-state harmonic and periodic response of MSTMM chains (no eigenvectors needed).

The loaded chain obeys, element by element, the extended transfer equation
``[z_O; 1] = [[U, f], [0, 1]] [z_I; 1]`` (forcing column ``f`` from uniform loads, jumps from
point loads; see :mod:`vibkit.mstmm.loads`).  Instead of multiplying these matrices from one
end to the other (which loses digits like ``e^{lambda}`` for long beams at high frequency),
the states at all connection points are solved together: multiple shooting, one block of
equations per element, band-LU-factorised in ``O(N)`` for a chain of ``N`` points
(:mod:`vibkit.mstmm.shooting`).  A beam whose ``lambda = beta L`` exceeds 2 enters in an
exponentially scaled wave form whose coefficients are at most 1, so the cost and the
accuracy do not depend on ``lambda``: ``Omega = 1e12`` rad/s on a 1 m beam (``lambda = 1e6``)
costs what ``Omega = 1`` costs.  Frequencies whose total member phase exceeds
:data:`~vibkit.mstmm.shooting.MAX_PHASE` (``1e9`` rad) are refused with the reason.

Statics is ``Omega = 0``; a damped spring ``k, c`` enters as ``k + i Omega c``, so the
damped steady state is exact.  Periodic loads are expanded in a Fourier series and each
harmonic ``h Omega_0`` is one steady-state solve::

    f(t) = c_0 + sum_{h=1}^{H} 2 Re(c_h e^{i h Omega_0 t}),
    z(t) = Z_0 + sum_{h=1}^{H} 2 Re(Z_h e^{i h Omega_0 t}),   Z_h = steady state at h Omega_0

Examples
--------
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.5)])                 # cantilever
>>> s = tm.static_response(c, loads=[tm.PointLoad(at=1, F=1.0)])
>>> print(round(s.Y[-1], 6), round(1.5**3 / (3 * 2.0), 6))          # P L^3 / 3EI
0.5625 0.5625
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import finite_array, positive_int, readonly, scalar, time_grid
from ..errors import ModelError, ParameterError, ShapeError
from .kinds import NamedStates
from .chain import Chain, check_chain
from .loads import amplitude_samples, check_loads, is_time_dependent, point_jumps, real_amplitudes
from .shooting import MAX_PHASE, RESONANCE_RCOND, RESONANCE_WINDOW, check_frequencies, check_resonance, \
    check_restrained, layout, member_loads, member_state, solve

__all__ = ["StateResponse", "Reaction", "static_response", "steady_state", "periodic_steady_state",
           "MAX_PHASE", "RESONANCE_WINDOW", "RESONANCE_RCOND"]


@dataclass(frozen=True)
class Reaction:
    """Reaction of a support on the structure at connection ``point``.

    ``components`` maps each displacement the support holds (``chain.kind_info
    .displacement_names``) to the generalised force it exerts *on* the structure along it: a
    force [N] along +y / +x (a torque [N m] about +x in a torsional chain), a moment [N m]
    counter-clockwise for ``Theta``.  ``force`` and ``moment`` are the same numbers: in 1-D
    chains ``force`` is the translational (or torsional) reaction and ``moment`` the one on
    ``Theta`` (transverse; 0 otherwise); in planar chains ``force`` is the array
    ``[Rx, Ry]`` in global axes.  Scalars (complex for steady state) or arrays over time
    (periodic) or frequency (sweep).
    """

    point: int
    where: str
    force: complex
    moment: complex
    components: dict


def _reactions(chain: Chain, z: np.ndarray, jumps: np.ndarray, supports) -> list:
    """Reactions ``(point, where, {name: value})`` at the ends that hold something and at
    every Support, from the point states ``z`` and load jumps ``(n_points, s, H)`` (values of
    shape ``(H,)``).

    By the sign rule of :mod:`vibkit.mstmm.kinds` the force conjugate to a held displacement
    ``c`` carries ``sign[c] *`` the generalised reaction on it: the state just right of the
    left end (loads at point 0 removed), minus it just left of the right end (loads at the
    last point added), and the jump across a Support not caused by the loads there.
    """
    kd, n = chain.kind_info, len(chain.elements)
    names = kd.displacement_names
    sign, conj = np.array(kd.sign)[:, None], np.array(kd.conjugate)
    out = []

    def add(point, where, held, values):
        out.append((point, where, {names[c]: values[c] for c in held}))

    if kd.fixed(chain.left):
        add(0, "left", kd.fixed(chain.left), sign * (z[0] - jumps[0])[conj])
    for i in supports:
        jump = jumps[i + 1] if i + 1 < n else 0.0
        add(i, f"Support (element {i})", chain.elements[i].fixed_components(chain.kind),
            sign * (z[i + 1] - z[i] - jump)[conj])
    if kd.fixed(chain.right):
        add(n, "right", kd.fixed(chain.right), -sign * (z[n] + jumps[n])[conj])
    return out


@dataclass(frozen=True, repr=False, eq=False)
class StateResponse(NamedStates):
    """State of a chain at every connection point: static, steady-state or periodic.

    Attributes
    ----------
    chain : Chain
    kind : {"static", "steady_state", "sweep", "periodic"}
    x : ndarray, shape (n_points,) or (n_points, 2)
        Position of each connection point [m]: axial (1-D kinds) or ``(x, y)`` (planar).
    states : ndarray
        ``(n_points, s)`` (static: real; steady state: complex amplitudes of ``e^{i Omega t}``)
        or ``(n_points, s, nt)`` (periodic: real, over ``t``) or ``(n_points, s, nW)``
        (sweep: complex amplitudes, one per frequency of ``Omega``).  Point ``j`` holds the state
        just right of point ``j`` (after its point loads), the last point the state just left
        of the right end.  Components in ``chain.state_names`` order, also available by name:
        ``r.Y``, ``r.Theta``, ``r.M``, ``r.Q`` (transverse), ``r.X``, ``r.Qx``, ``r.Theta_x``,
        ``r.Mx``; planar ``r.X``, ``r.Y``, ``r.Theta``, ``r.M``, ``r.Qx``, ``r.Qy`` (global
        axes), each of shape ``(n_points,)`` or ``(n_points, nt)``.
    Omega : float or ndarray
        Load frequency [rad/s] (0 for statics; the fundamental 2 pi / period for periodic;
        the 1-D array of frequencies, shape ``(nW,)``, for a sweep).
    t : ndarray or None
        Times [s] of a periodic response.
    reactions : tuple of Reaction
        Support reactions on the structure (ends that are not free, and every Support).
    """

    chain: Chain
    kind: str
    x: np.ndarray
    states: np.ndarray
    Omega: float
    t: np.ndarray | None
    reactions: tuple
    _zin: np.ndarray        # (n_elements, s, H) state at each element's input, per harmonic
    _zout: np.ndarray       # (n_elements, s, H) state at each element's output
    _q: dict                # {element: (H, n_fields)} uniform load along each field, per harmonic
    _omegas: np.ndarray     # (H,)
    _E: np.ndarray | None   # (H, nt) time combination (periodic)

    def _combine(self, z: np.ndarray) -> np.ndarray:
        if self._E is not None:
            return np.real(z @ self._E)
        if self.kind == "sweep":
            return z.astype(complex)                   # trailing frequency axis kept
        z = z[..., 0]
        return np.real(z) if self.kind == "static" else z.astype(complex)

    def at(self, element: int, x) -> np.ndarray:
        """State inside a member (Beam, Rod, Shaft) at distance ``x`` [m] from its input.

        Returns an array of shape ``(s,) + x.shape`` (``+ (nt,)`` for periodic), components
        in ``chain.state_names`` order (global axes), so ``Y, Theta, M, Q = r.at(2, x)`` (a
        sweep adds a trailing frequency axis, ``+ (nW,)``).  Includes the particular
        solution of a uniform load.

        Raises
        ------
        ModelError
            If ``element`` is out of range or not a Beam, Rod or Shaft.
        ParameterError
            If ``x`` lies outside ``[0, L]``.
        """
        els = self.chain.elements
        if isinstance(element, bool) or not isinstance(element, (int, np.integer)) or not 0 <= element < len(els):
            raise ModelError(f"element must be an index in 0 .. {len(els) - 1}; got {element!r}")
        e = els[element]
        if not e.is_member:
            raise ModelError(f"element {element} is a {type(e).__name__}; states inside are only "
                             "defined for Beam, Rod and Shaft (use the point states)")
        xa = e._x(x)
        nf = len(e.fields(self.chain.kind))
        q = self._q.get(element, np.zeros((self._omegas.size, nf)))
        zx = member_state(e, self.chain.kind, self._omegas, self._zin[element].T,
                          self._zout[element].T, q, xa)                   # x.shape + (H, s)
        out = self._combine(np.moveaxis(zx, -2, -1))                  # x.shape + (s,) [+ (nt,)]
        return np.moveaxis(out, xa.ndim, 0)

    def along(self, n_per_element: int = 40) -> tuple[np.ndarray, np.ndarray]:
        """Sample the state along the whole chain for plotting a continuous line.

        Returns ``(x, states)``: positions [m] (``(nx,)``, or ``(nx, 2)`` in the plane) and
        states of shape ``(s, nx)`` (``+ (nt,)``), ``n_per_element`` samples inside every
        member and the point states elsewhere.
        """
        n_per_element = positive_int("n_per_element", n_per_element)
        xs, parts = [], []
        x0 = self.x
        for i, e in enumerate(self.chain.elements):
            if e.is_member:
                loc = np.linspace(0.0, e.L, n_per_element + 1)
                step = np.asarray(e.span(self.chain.kind), float) / e.L
                xs.append(x0[i] + (loc[:, None] * step if x0.ndim == 2 else loc))
                parts.append(self.at(i, loc))
            else:
                xs.append(x0[i:i + 2])
                parts.append(np.moveaxis(self.states[i:i + 2], 0, 1))
        return np.concatenate(xs), np.concatenate(parts, axis=1)

    def __repr__(self) -> str:
        if self.kind == "static":
            head = "static response"
        elif self.kind == "steady_state":
            head = f"steady state at Omega={self.Omega:g} rad/s"
        elif self.kind == "sweep":
            head = (f"steady-state frequency sweep, {self.Omega.size} frequencies Omega = "
                    f"{self.Omega.min():g} .. {self.Omega.max():g} rad/s")
        else:
            hs = (self._omegas / self.Omega).round().astype(int).tolist()
            head = (f"periodic steady state, Omega_0={self.Omega:g} rad/s, harmonics solved: {hs}, "
                    f"{self.t.size} times")
        lines = [f"StateResponse: {head} of a {self.chain.kind} chain ({self.chain.n_points} points)"]
        if self.kind in ("static", "steady_state"):
            names = self.chain.state_names
            planar = self.x.ndim == 2
            where = "  point      x [m]      y [m]  " if planar else "  point      x [m]  "
            lines.append(where + "  ".join(f"{n:>22}" for n in names))
            fmt = (lambda v: f"{v.real:22.6g}") if self.kind == "static" else (lambda v: f"{complex(v):22.4g}")
            for j in range(self.chain.n_points):
                xj = " ".join(f"{v:10.4g}" for v in np.atleast_1d(self.x[j]))
                lines.append(f"  {j:5d} {xj}  " + "  ".join(fmt(v) for v in self.states[j]))
        return "\n".join(lines)


def _build(chain, kind, omegas, per_harmonic_loads, E, t, Omega):
    """Solve each harmonic and assemble the StateResponse."""
    omegas = np.asarray(omegas, float)
    name = "the harmonic h Omega_0" if kind == "periodic" else "Omega"
    check_frequencies(chain, omegas, name)
    if np.any(omegas == 0):
        check_restrained(chain)
    check_resonance(chain, omegas, name)
    lay = layout(chain)
    s, n = lay.s, lay.n
    # harmonics that share their loads (a sweep) get their entries in blocks of 256
    if kind == "sweep":
        blocks = [(np.arange(k0, min(k0 + 256, omegas.size)), per_harmonic_loads[0])
                  for k0 in range(0, omegas.size, 256)]
    else:
        blocks = [(np.array([i]), lds) for i, lds in enumerate(per_harmonic_loads)]
    zs, js, qs = [], [], []
    for idx, lds in blocks:
        jumps, qh = point_jumps(chain, lds), member_loads(chain, lds)
        vals, b = lay.entries(omegas[idx], jumps, qh)
        for k, i in enumerate(idx):
            zs.append(solve(lay, vals[k], b[k], float(omegas[i]), damped=lay.damped).reshape(n + 1, s))
            js.append(jumps)
            qs.append(qh)
    zall = np.stack(zs, -1)                                            # (n_points, s, H)
    jall = np.stack(js, -1)                                            # load jumps, alike
    zout = zall[1:].copy()                         # states at the element outputs: before
    zout[:-1] -= jall[1:n]                         # the loads at the next point
    loaded = sorted({j for qh in qs for j in qh})          # {member: (H, n_fields)}
    q = {j: np.stack([qh[j] if j in qh else np.zeros(len(chain.elements[j].fields(chain.kind)), complex)
                      for qh in qs]) for j in loaded}
    resp = StateResponse.__new__(StateResponse)
    fields = dict(chain=chain, kind=kind, x=readonly(lay.positions.copy()), Omega=Omega,
                  t=None if t is None else readonly(t.copy()), _zin=zall[:-1],
                  _zout=zout, _q=q, _omegas=omegas, _E=E, states=None, reactions=())
    for k, v in fields.items():
        object.__setattr__(resp, k, v)
    states = resp._combine(zall)
    reactions = []
    names = chain.kind_info.displacement_names
    for point, where, values in _reactions(chain, zall, jall, lay.supports):
        comps = {}
        for nm, v in values.items():
            v = resp._combine(v)
            comps[nm] = v if np.ndim(v) else v.item()
        zero = 0.0 * next(iter(comps.values()))
        if chain.kind_info.planar:
            force = np.array([comps.get("X", zero), comps.get("Y", zero)])
            moment = comps.get("Theta", zero)
        else:
            force = comps.get(names[0], zero)
            moment = comps.get(names[1], zero) if len(names) > 1 else zero
        reactions.append(Reaction(point, where, force, moment, comps))
    object.__setattr__(resp, "states", readonly(np.ascontiguousarray(states)))
    object.__setattr__(resp, "reactions", tuple(reactions))
    return resp


def static_response(chain, *, loads=()) -> StateResponse:
    """Static deflection, rotation, moment and shear of a chain under loads (``Omega = 0``).

    Parameters
    ----------
    chain : Chain
    loads : sequence of PointLoad / UniformLoad
        Real amplitudes (e.g. self-weight ``UniformLoad(element, q=-rhoA * g)``).

    Returns
    -------
    StateResponse
        Real states at every point, ``.at(element, x)`` inside members, ``.reactions``.

    Raises
    ------
    SingularStiffnessError
        If the chain is unrestrained (a free-free chain has no static solution), decided by
        structure (:func:`~vibkit.mstmm.shooting.check_restrained`): a chain held only by
        soft ground springs is restrained, and solved to rounding.
    ModelError, ParameterError
        Bad chain or loads (complex amplitudes, callables).

    Notes
    -----
    Solves the extended transfer equations ``z_{j+1} = U_j(0) z_j + f_j`` of all elements and
    the boundary conditions together; intermediate :class:`Support` elements add ``Y = 0``
    with an unknown reaction.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=2.0)], left="pinned", right="pinned")
    >>> s = tm.static_response(c, loads=[tm.UniformLoad(element=0, q=-1.0)])
    >>> print(round(float(s.at(0, 1.0)[0]), 6), round(-5 * 2.0**4 / 384, 6))   # 5 q L^4 / 384 EI
    -0.208333 -0.208333
    """
    chain = check_chain(chain)
    loads = check_loads(chain, loads)
    if is_time_dependent(loads):
        raise ParameterError("static_response needs load amplitudes that are numbers; got a "
                             "callable of t (use periodic_steady_state or transient_response)")
    real_amplitudes(loads, "static_response")
    return _build(chain, "static", np.array([0.0]), [loads], None, None, 0.0)


def _frequency_argument(Omega):
    """``(Omega, sweep)``: a float >= 0, or a non-empty 1-D float array (a sweep).

    Refuses complex values by name (never cut to the real part), booleans, text, NaN, inf,
    negative frequencies and empty or multi-dimensional arrays.
    """
    try:
        raw = np.asarray(Omega)
    except (TypeError, ValueError):
        raw = None
    if raw is not None and (raw.dtype.kind == "c" or (raw.dtype.kind == "O" and any(
            isinstance(v, complex) for v in raw.ravel()))):
        raise ParameterError(f"Omega must be a real frequency [rad/s] >= 0; got the complex value(s) "
                             f"{Omega!r} (a steady state oscillates at a real Omega; damping enters "
                             "through the c of Spring, RotationalSpring and GroundSpring)")
    if raw is None or raw.ndim != 0:
        W = finite_array("Omega", Omega)
        if W.ndim != 1 or W.size == 0:
            raise ShapeError(f"Omega must be a number or a non-empty 1-D array of frequencies "
                             f"[rad/s]; got shape {W.shape}")
        if np.any(W < 0):
            raise ParameterError(f"Omega must be >= 0; got {float(W[W < 0][0])!r} in the sweep")
        return W, True
    return scalar("Omega", Omega, nonnegative=True), False


def steady_state(chain, Omega, *, loads=()) -> StateResponse:
    """Steady-state harmonic response to loads ``Re(F e^{i Omega t})``: complex amplitudes.

    Parameters
    ----------
    chain : Chain
    Omega : float or array_like, shape (nW,)
        Load frequency [rad/s], >= 0; a 1-D array is a frequency sweep (the same load
        amplitudes at every frequency; e.g. a unit force gives the receptance FRF).
    loads : sequence of PointLoad / UniformLoad
        Complex amplitudes allowed (phase).

    Returns
    -------
    StateResponse
        Complex amplitudes ``Z`` with ``z(t) = Re(Z e^{i Omega t})`` at every point: states
        ``(n_points, s)`` for a scalar ``Omega``; for a sweep ``kind = "sweep"``, states
        ``(n_points, s, nW)`` (``r.Y[j]`` is the FRF of point ``j``, shape ``(nW,)``),
        reaction forces of shape ``(nW,)`` and ``.at(element, x)`` with a trailing
        frequency axis.

    Raises
    ------
    ParameterError
        If ``Omega`` (or a frequency of the sweep) is a natural frequency: of an undamped
        chain, within ``RESONANCE_WINDOW = 1e-8`` relative of one (decided by the exact
        frequency count, relative to each mode, so soft and stiff modes alike); of a damped
        chain, a mode its dampers do not reach.  If ``Omega`` is complex, negative, or not
        finite; too high for the chain's members (total phase above ``MAX_PHASE = 1e9``
        rad, :mod:`vibkit.mstmm.shooting`) or overflowing a term such as ``m Omega^2``.
    ShapeError
        A sweep that is not 1-D, or empty.
    SingularStiffnessError
        ``Omega = 0`` on an unrestrained chain (decided by structure).

    Notes
    -----
    Exact with damping: a spring ``k, c`` contributes ``k + i Omega c``.  For a lumped chain
    this equals ``(K - Omega^2 M + i Omega C)^{-1} F`` of the classic system.  Exact at any
    frequency: the cost and the accuracy do not depend on ``beta L`` (beams in wave form);
    the response is determined by the rounded input to about ``eps`` over the relative
    distance to the nearest natural frequency.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0, c=0.5), tm.LumpedMass(m=1.0)])
    >>> h = tm.steady_state(c, 1.0, loads=[tm.PointLoad(at=2, F=1.0)])
    >>> X = complex(h.X[-1])                    # 1 / (k - m Omega^2 + i Omega c)
    >>> print(round(X.real, 6), round(X.imag, 6))
    0.324324 -0.054054
    >>> sweep = tm.steady_state(c, [0.0, 1.0, 3.0], loads=[tm.PointLoad(at=2, F=1.0)])
    >>> print(sweep.X[-1].shape, np.round(sweep.X[-1].real, 6))   # Re 1 / (4 - W^2 + 0.5 i W)
    (3,) [ 0.25      0.324324 -0.183486]
    """
    chain = check_chain(chain)
    Omega, sweep = _frequency_argument(Omega)
    loads = check_loads(chain, loads)
    if is_time_dependent(loads):
        raise ParameterError("steady_state needs load amplitudes that are numbers (complex for a "
                             "phase); got a callable of t (use periodic_steady_state)")
    if sweep:
        return _build(chain, "sweep", Omega, [loads] * Omega.size, None, None, readonly(Omega.copy()))
    return _build(chain, "steady_state", np.array([Omega]), [loads], None, None, Omega)


def periodic_steady_state(chain, t, *, loads, period, n_harmonics: int = 16,
                          n_samples: int | None = None) -> StateResponse:
    """Steady-state response to periodic loads, by Fourier series over steady-state solves.

    Parameters
    ----------
    chain : Chain
    t : array_like, shape (nt,)
        Times [s] at which to evaluate the (periodic) response.
    loads : sequence of PointLoad / UniformLoad
        Amplitudes are callables ``f(t)`` of period ``period`` (numbers count as constant).
    period : float
        Period T [s] of the loads; fundamental ``Omega_0 = 2 pi / T``.
    n_harmonics : int
        Number H of harmonics kept (besides the mean).
    n_samples : int, optional
        Samples per period for the FFT of the loads; default ``max(256, 8 (H + 1))``.

    Returns
    -------
    StateResponse
        Real states of shape ``(n_points, s, nt)``; ``.at(element, x)`` of shape
        ``(s,) + x.shape + (nt,)``.

    Raises
    ------
    ParameterError
        If a harmonic ``h Omega_0`` hits a natural frequency (as in :func:`steady_state`) or
        is too high for the chain; a complex number amplitude; a load callable that raises
        (re-raised, naming the load and the time) or returns a complex value.
    ShapeError, NotFiniteError
        A load callable returning an array, text, or NaN/inf.
    SingularStiffnessError
        If the loads have a non-zero mean on an unrestrained chain.

    Notes
    -----
    ``c_h = (1/N) sum_k f(t_k) e^{-i h Omega_0 t_k}`` (FFT), ``f = c_0 + sum 2 Re(c_h e^{i h
    Omega_0 t})`` and ``z = Z_0 + sum 2 Re(Z_h e^{i h Omega_0 t})``; harmonics whose load
    coefficients all vanish (below 1e-13 of the largest) are not solved.  The truncation error is
    that of the Fourier series of the loads weighted by the receptance at ``h Omega_0``.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    >>> r = tm.periodic_steady_state(c, [0.0, np.pi / 2], period=2 * np.pi, n_harmonics=4,
    ...                              loads=[tm.PointLoad(at=2, F=lambda t: np.cos(t) + np.sin(3 * t))])
    >>> print(r.X[-1].round(6))                # cos(t) / (4 - 1) + sin(3t) / (4 - 9)
    [0.333333 0.2     ]
    """
    chain = check_chain(chain)
    t = time_grid("t", t)
    T = scalar("period", period, positive=True)
    H = positive_int("n_harmonics", n_harmonics, maximum=10000)
    N = max(256, 8 * (H + 1)) if n_samples is None else positive_int("n_samples", n_samples)
    if N < 2 * H + 1:
        raise ParameterError(f"n_samples must be >= 2 n_harmonics + 1 = {2 * H + 1}; got {N}")
    loads = check_loads(chain, loads)
    W0 = 2 * np.pi / T
    ts = np.arange(N) * (T / N)
    real_amplitudes(loads, "periodic_steady_state")
    samples = []                      # per load, per amplitude: coefficients c_0 .. c_H
    for i, ld in enumerate(loads):
        coef = []
        for name, v in ld.amplitudes():
            if callable(v):
                vals = amplitude_samples(v, ts, f"loads[{i}].{name}")
                coef.append(np.fft.fft(vals)[:H + 1] / N)
            else:
                c = np.zeros(H + 1, complex)
                c[0] = complex(v).real
                coef.append(c)
        samples.append(coef)
    per_h = []
    for h in range(H + 1):
        per_h.append(tuple(ld.with_amplitudes(complex(c[h]) for c in coef)
                           for ld, coef in zip(loads, samples)))
    # harmonics without load content (|c_h| <= 1e-13 of the largest) are skipped: they add
    # nothing, and skipping them lets a load avoid a resonance it does not excite
    scale = max([float(np.max(np.abs(c))) for cs in samples for c in cs] + [0.0])
    present = [h for h in range(H + 1)
               if any(abs(c[h]) > 1e-13 * scale for cs in samples for c in cs)]
    hs = np.array(present or [1])
    E = np.where(hs[:, None] == 0, 1.0, 2.0) * np.exp(1j * W0 * hs[:, None] * t[None, :])
    return _build(chain, "periodic", W0 * hs, [per_h[h] for h in hs], E, t, W0)

