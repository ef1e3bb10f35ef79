"""Loads given as functions of time, and their continuous-time integration (internal).

A load given as a callable ``f(t)`` is a function of continuous time.  It is integrated as
one: the equations of motion are advanced by an adaptive integrator (DOP853) whose step is
bounded by a fraction of the shortest period and of the output spacing, so the load is
evaluated between the output times, never only at them.  Nothing is decided from the values
at the output times.

What such an integrator resolves: with the step bound ``h`` (:func:`max_step_rule`), the
12 stage times of every DOP853 step are at most 0.267 h apart, so any part of the load that
lasts longer than h / 3 is evaluated, and the error control then refines the steps around
it.  A load that is non-zero only for a shorter time (a pulse much shorter than the step
bound) can fall between two stage times and be missed: give its start and end as
``breakpoints``; the integration then restarts there, and every piece between breakpoints
is integrated on its own open interval (a jump at a breakpoint is taken as a jump).
"""

from __future__ import annotations

import math

import numpy as np

from .errors import NotFiniteError, ParameterError, ShapeError

#: Relative tolerance of the final DOP853 pass (results are accurate to ~1e-9 of their size).
RTOL = 1e-11
#: Relative tolerance of the first pass, which only measures the size of the solution.
_RTOL_PROBE = 1e-7
#: Step bound as fractions of the shortest period 2 pi / omega_max and of the output spacing.
PERIOD_FRACTION = 1 / 8
SPACING_FRACTION = 1.0
#: Largest gap between the stage times of one DOP853 step, as a fraction of the step.
STAGE_GAP = 0.267


def load_function(name: str, force, n: int):
    """Wrap a load callable so that every call is checked and every failure named.

    The wrapper returns a float array of shape (n,) or raises a :mod:`vibkit.errors`
    exception naming ``name`` and the time: ``ParameterError`` (chained to the original
    exception) if the callable raises or returns complex values (a non-zero imaginary part),
    ``ShapeError`` for a wrong shape, text or objects, ``NotFiniteError`` for NaN or infinity.
    """

    def f(tau):
        tau = float(tau)
        try:
            raw = force(tau)
        except Exception as exc:  # noqa: BLE001 - re-raised with the argument and time named
            raise ParameterError(f"{name}(t) raised {type(exc).__name__} at t={tau!r}: {exc}") from exc
        return load_value(name, raw, tau, n)

    return f


def load_value(name: str, raw, tau: float, n: int) -> np.ndarray:
    """Check one value ``raw`` of a load callable at time ``tau`` (see :func:`load_function`)."""
    if type(raw) is np.ndarray and raw.dtype == np.float64 and raw.shape == (n,) \
            and math.isfinite(raw.sum()):       # the common case, fast (a copy: no aliasing)
        return raw.copy()
    try:
        fk = np.asarray(raw)
    except (TypeError, ValueError) as exc:
        raise ShapeError(f"{name}(t) must return {n} real numbers; {name}({tau!r}) returned {raw!r}") from exc
    if fk.dtype.kind == "c":   # as vibkit._checks: a zero imaginary part is a real number
        if np.any(fk.imag != 0):
            raise ParameterError(f"{name}(t) must return real numbers (a load in time is real; write "
                                 f"a harmonic load as its real part); {name}({tau!r}) returned {raw!r}")
        fk = fk.real
    if fk.dtype.kind not in "iuf":
        raise ShapeError(f"{name}(t) must return {n} real numbers (not text, booleans or objects); "
                         f"{name}({tau!r}) returned {raw!r}")
    if fk.shape != (n,):
        raise ShapeError(f"{name}(t) must return shape ({n},); {name}({tau!r}) returned shape {fk.shape}")
    fk = fk.astype(float)
    if not np.isfinite(fk.sum()) and not np.isfinite(fk).all():   # (the sum: a fast first test)
        raise NotFiniteError(f"{name}(t) must be finite; {name}({tau!r}) returned {fk}")
    return fk


def breakpoint_times(name: str, breakpoints, lo: float, hi: float) -> np.ndarray:
    """Sorted breakpoints strictly inside (lo, hi); those outside cannot change the result."""
    from ._checks import finite_array

    b = finite_array(name, breakpoints)
    if b.ndim > 1:
        raise ShapeError(f"{name} must be a 1-D sequence of times; got shape {b.shape}")
    b = np.unique(np.atleast_1d(b))
    return b[(b > lo) & (b < hi)]


def max_step_rule(t: np.ndarray, omega_max: float, follow_spacing: bool = True):
    """h(tau): the step bound of a step that starts at ``tau``.

    h <= PERIOD_FRACTION * 2 pi / omega_max (the shortest period of the equations) and, with
    ``follow_spacing``, h <= SPACING_FRACTION * (t[k+1] - t[k]) for every output interval k
    that the step [tau, tau + h] touches.
    """
    hp = PERIOD_FRACTION * 2 * np.pi / omega_max if omega_max > 0 else np.inf
    hp = min(hp, float(t[-1] - t[0]))
    if not follow_spacing:
        return lambda tau: hp
    dt = np.diff(t) * SPACING_FRACTION
    last = t.size - 2

    def h(tau):
        k = min(max(int(np.searchsorted(t, tau, side="right")) - 1, 0), last)
        step = min(hp, dt[k])
        while k < last and tau + step > t[k + 1]:
            k += 1
            step = min(step, dt[k])
        return step

    return h


def _edges(t: np.ndarray, breakpoints: np.ndarray) -> np.ndarray:
    """t[0], the breakpoints, t[-1]; a breakpoint within a few ulps of another edge dropped."""
    edges = [float(t[0])]
    for b in breakpoints:
        b = float(b)
        gap = 8 * np.spacing(max(abs(b), abs(edges[-1]), abs(float(t[-1]))))
        if b - edges[-1] > gap and t[-1] - b > gap:
            edges.append(b)
    edges.append(float(t[-1]))
    return np.array(edges)


def _run(rhs, t, y0, edges, rtol, atol, hmax):
    """One DOP853 pass over the pieces between ``edges``; the state at every time of ``t``."""
    from scipy.integrate import DOP853

    y = np.empty((y0.size, t.size))
    y[:, 0] = y0
    j = 1                      # next output to fill
    state, h = y0, None
    for a, b in zip(edges[:-1], edges[1:]):
        lo, hi = np.nextafter(a, b), np.nextafter(b, a)

        def fun(tau, z, lo=lo, hi=hi):   # the load on this piece's open interval
            return rhs(min(max(tau, lo), hi), z)

        solver = DOP853(fun, a, state, b, rtol=rtol, atol=atol, max_step=hmax(a),
                        first_step=None if h is None else min(h, b - a))
        while solver.status == "running":
            solver.max_step = hmax(solver.t)
            message = solver.step()
            if solver.status == "failed":
                raise ParameterError(
                    f"time integration failed at t={float(solver.t)!r}: {message}; if the force jumps "
                    "or has a short pulse there, give those times as breakpoints=")
            k = j
            while k < t.size and t[k] <= solver.t:
                k += 1
            if k > j:
                inside = t[j:k] < solver.t
                block = np.empty((y0.size, k - j))
                block[:, ~inside] = solver.y[:, None]
                if inside.any():
                    block[:, inside] = solver.dense_output()(t[j:k][inside])
                y[:, j:k] = block
                j = k
            if solver.step_size:
                h = solver.step_size
        state = solver.y
    return y


def _probe_times(t: np.ndarray, edges: np.ndarray, hmax) -> np.ndarray:
    """Times spaced by at most a third of the step bound, plus the middle of every piece."""
    pts = [t, 0.5 * (edges[:-1] + edges[1:])]
    for k in range(t.size - 1):
        a, b = float(t[k]), float(t[k + 1])
        count = int(np.ceil(3 * (b - a) / min(hmax(a), b - a)))
        pts.append(np.linspace(a, b, count + 1)[1:-1])
    return np.concatenate(pts)


def integrate(accel, t: np.ndarray, y0: np.ndarray, *, omega_max: float, breakpoints=(),
              follow_spacing: bool = True, rhs=None, load_accel=None) -> np.ndarray:
    """Integrate y = [x, x'] with x'' = accel(tau, x, x') by DOP853 in two passes; (2p, nt).

    The a-priori size of the solution (only for first-pass tolerances) comes from x0, v0 and
    the load's acceleration accel(tau, 0, 0) at times at most a third of the step bound apart
    (:func:`max_step_rule`, the integrator's own resolution).  Pass 1 (rtol 1e-7, steps
    bounded by the period only) measures the peaks of positions and velocities; pass 2, the
    result, uses rtol 1e-11, atol 1e-12 x those peaks (which makes it accurate to ~1e-9 of
    its own size whatever the units) and the full step bound.  Both passes restart at
    ``breakpoints``.  If the probes see no load and the state is zero, pass 1 starts with
    pure relative control; if it then meets a load (one the probes missed), it restarts
    with that load's size.  If nothing is seen at all, the result is zero.

    ``rhs(tau, y)``, if given, is the same right-hand side [x', accel(tau, x, x')] computed
    at once (a linear system's one matrix product: the same equations, the same
    integration, to rounding).  ``load_accel(tau)``, if given, is accel(tau, 0, 0) computed
    without the zero state (the probes' values, the same numbers).  With both given,
    ``accel`` is not used (None).
    """
    p = y0.size // 2
    if t.size == 1:
        return y0[:, None].copy()

    if rhs is None:
        def rhs(tau, y):
            return np.concatenate([y[p:], accel(tau, y[:p], y[p:])])

    edges = _edges(t, np.asarray(breakpoints, float))
    hmax = max_step_rule(t, omega_max, follow_spacing)
    if load_accel is None:
        zero = np.zeros(p)

        def load_accel(tau):
            return accel(tau, zero, zero)
    amax = max(float(np.max(np.abs(load_accel(tau)))) for tau in _probe_times(t, edges, hmax))
    T = float(t[-1] - t[0])
    x0, v0 = y0[:p], y0[p:]
    xm, vm = float(np.max(np.abs(x0))), float(np.max(np.abs(v0)))
    tiny = np.finfo(float).tiny
    seen = [0.0]     # largest |x''| met by pass 1

    def rhs1(tau, y):
        dy = rhs(tau, y)
        seen[0] = max(seen[0], float(np.max(np.abs(dy[p:]))))
        return dy

    def pass1(a):
        # a rigid body bounds the motion by |x0| + |v0| T + a T²/2; omega_max turns x0 into a speed
        sx = xm + vm * T + a * T * T / 2
        sv = vm + a * T + xm * omega_max
        atol = np.r_[np.full(p, max(1e-8 * sx, tiny)), np.full(p, max(1e-8 * sv, tiny))]
        # pass 1 only measures the size of the solution: the period bound is enough for it
        return _run(rhs1, t, y0, edges, _RTOL_PROBE, atol, max_step_rule(t, omega_max, False)), sx, sv

    try:
        y, sx, sv = pass1(amax)
    except ParameterError:
        if xm or vm or amax or not seen[0]:
            raise
        # the probes saw no load and pass 1 met one (pure relative control cannot start from
        # an exact zero): its size is now known
        y, sx, sv = pass1(seen[0])
    px, pv = float(np.max(np.abs(y[:p]))), float(np.max(np.abs(y[p:])))
    px, pv = (px or pv * T or sx), (pv or px / T or sv)
    atol = np.r_[np.full(p, max(1e-12 * px, tiny)), np.full(p, max(1e-12 * pv, tiny))]
    return _run(rhs, t, y0, edges, RTOL, atol, hmax)


def interpolant(F: np.ndarray, t: np.ndarray):
    """Piecewise-linear interpolant of the columns of F on t (the array-load convention)."""
    if t.size == 1:
        return lambda tau: F[:, 0]
    dt = np.diff(t)

    def f(tau):
        k = min(max(int(np.searchsorted(t, tau, side="right")) - 1, 0), t.size - 2)
        s = (tau - t[k]) / dt[k]
        return F[:, k] + s * (F[:, k + 1] - F[:, k])
    return f
