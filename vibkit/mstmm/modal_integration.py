r"""Exact time integration of decoupled modal equations ``q'' + c q' + omega^2 q = f(t)``.

Two kinds of load, both integrated exactly up to rounding and quadrature error:

* **numbers and sampled values** (linear between the output times): the first-order-hold
  transition ``expm`` of the augmented state matrix, :func:`foh_matrices`;
* **callables f(t)**, functions of continuous time: the Duhamel integral over every output
  interval, ``x(t_{i+1}) = Phi x(t_i) + int_{t_i}^{t_{i+1}} [g, g'](t_{i+1} - tau) f(tau) dtau``,
  with the exact impulse response ``g`` of each mode (:func:`impulse_response`) and the load
  integrated by adaptive Gauss-Kronrod quadrature (7/15 points, :func:`duhamel_increments`).

What the quadrature resolves: every interval is first cut into segments no longer than
``PERIOD_FRACTION`` of the shortest modal period (and at the breakpoints); the 15 Kronrod
nodes of a segment are at most 10.4 % of its length apart, so any part of the load that
lasts longer than about 1/75 of the shortest period is evaluated, and the error estimate
then refines around it.  A shorter pulse can fall between the nodes: give its start and end
as ``breakpoints``.  Nothing is decided from the values at the output times.

Examples
--------
>>> import numpy as np
>>> t = np.array([0.0, 1.0, 2.0])                  # pulse on (0.2, 0.8), zero at every t
>>> pulse = lambda s: 1.0 if 0.2 < s < 0.8 else 0.0
>>> I = duhamel_increments(np.array([2.0]), np.array([0.0]), [(np.array([1.0]), pulse, "F")], t)
>>> x1 = I[0, 0, 0]                                 # q(1) from rest, undamped omega = 2
>>> print(round(x1, 10), round((np.cos(2 * 0.2) - np.cos(2 * 0.8)) / 4, 10))
0.2375651291 0.2375651291
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .loads import amplitude_samples

__all__ = ["PERIOD_FRACTION", "QUAD_RTOL", "MAX_EVALUATIONS", "foh_matrices", "impulse_response",
           "duhamel_increments", "integrate"]

#: Longest initial quadrature segment, as a fraction of the shortest modal period.
PERIOD_FRACTION = 1 / 8
#: A segment is accepted when |Kronrod - Gauss| <= QUAD_RTOL x the size of the forced response.
QUAD_RTOL = 1e-13
#: Largest number of evaluations of each load callable.
MAX_EVALUATIONS = 2_000_000
_CHUNK = 4096                      # segments evaluated together (bounds the memory)

# Gauss-Kronrod 7/15 nodes on [-1, 1] (QUADPACK qk15): Kronrod nodes and weights, and the
# weights of the 7-point Gauss rule on the odd-indexed nodes.
_XK = np.array([0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                0.207784955007898467600689403773245, 0.0])
_WK = np.array([0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                0.204432940075298892414161999234649, 0.209482141084727828012999174891714])
_WG = np.array([0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                0.381830050505118944950369775488975, 0.417959183673469387755102040816327])
_NODES = np.concatenate([-_XK[:-1], _XK[::-1]])                       # 15 nodes, ascending
_W15 = np.concatenate([_WK[:-1], _WK[::-1]])
_G7 = np.zeros(15)
_G7[[1, 3, 5]] = _WG[:3]
_G7[[9, 11, 13]] = _WG[2::-1]
_G7[7] = _WG[3]


def foh_matrices(omega, cdamp, h):
    """Phi, G0, G1 (shapes (..., 2, 2), (..., 2), (..., 2)) for x' = A x + [0, 1] u, u linear."""
    from scipy.linalg import expm

    omega, cdamp, h = np.broadcast_arrays(np.asarray(omega, float), np.asarray(cdamp, float),
                                          np.asarray(h, float))
    shp = omega.shape
    A = np.zeros(shp + (4, 4))
    A[..., 0, 1] = 1.0
    A[..., 1, 0] = -omega**2
    A[..., 1, 1] = -cdamp
    A[..., 1, 2] = 1.0
    A[..., 2, 3] = 1.0
    E = expm(A * h[..., None, None])
    return E[..., :2, :2], E[..., :2, 2], E[..., :2, 3] / h[..., None]


def impulse_response(omega, cdamp, s):
    """``g(s)`` and ``g'(s)`` of ``q'' + c q' + omega^2 q = delta(s)``, broadcast over the inputs.

    With ``a = c/2`` and ``d = a^2 - omega^2``: ``g = e^{-a s} sin(w_d s)/w_d`` (``d < 0``,
    ``w_d = sqrt(-d)``), ``s e^{-a s}`` (``d = 0``: critical damping, or a rigid-body mode
    without damping), ``e^{-a s} sinh(b s)/b`` (``d > 0``, ``b = sqrt(d)``), written without
    overflow or cancellation: ``e^{(b - a) s} (1 - e^{-2 b s}) / (2 b)``.
    ``g' = e^{-a s} (C(s) - a S(s))`` with ``C = cos, 1, cosh`` and ``S = g e^{a s}``.
    """
    omega, cdamp, s = np.broadcast_arrays(np.asarray(omega, float), np.asarray(cdamp, float),
                                          np.asarray(s, float))
    a = 0.5 * cdamp
    d = a * a - omega * omega
    osc = d <= 0
    wd = np.sqrt(np.where(osc, -d, 0.0))
    b = np.sqrt(np.where(osc, 0.0, d))
    decay = np.exp(-a * s)
    g_osc = decay * s * np.sinc(wd * s / np.pi)
    c_osc = decay * np.cos(wd * s)
    x = 2 * b * s
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(x > 0, -np.expm1(-x) / np.where(x > 0, x, 1.0), 1.0)   # (1-e^-x)/x
    grow = np.exp((b - a) * s)
    g_ovr = grow * s * ratio
    c_ovr = 0.5 * (grow + np.exp(-(a + b) * s))
    g = np.where(osc, g_osc, g_ovr)
    gd = np.where(osc, c_osc, c_ovr) - a * g
    return g, gd


def _segments(t, breakpoints, hmax):
    """Initial quadrature segments: (start, end, interval index), cut at breakpoints and hmax."""
    a, b, owner = [], [], []
    bp = np.asarray(breakpoints, float)
    for i in range(t.size - 1):
        lo, hi = float(t[i]), float(t[i + 1])
        cuts = bp[(bp > lo) & (bp < hi)]
        edges = np.concatenate([[lo], np.sort(cuts), [hi]])
        for e0, e1 in zip(edges[:-1], edges[1:]):
            m = max(1, int(np.ceil((e1 - e0) / hmax))) if np.isfinite(hmax) else 1
            x = np.linspace(e0, e1, m + 1)
            a.append(x[:-1])
            b.append(x[1:])
            owner.append(np.full(m, i))
    return np.concatenate(a), np.concatenate(b), np.concatenate(owner)


def _rule(omega, cdamp, P, terms, t, a, b, owner):
    """Kronrod estimates ``(n, m, 2)`` and error estimates ``(m, 2)`` on m segments, in chunks."""
    K = np.empty((omega.size, a.size, 2))
    err = np.empty((a.size, 2))
    for c0 in range(0, a.size, _CHUNK):
        sl = slice(c0, c0 + _CHUNK)
        mid, half = 0.5 * (a[sl] + b[sl]), 0.5 * (b[sl] - a[sl])
        tau = mid[:, None] + half[:, None] * _NODES                     # (m, 15)
        F = np.stack([amplitude_samples(f, tau, label) for _, f, label in terms])   # (l, m, 15)
        fk = np.einsum("lk,lsj->ksj", P, F)                             # (n, m, 15)
        g, gd = impulse_response(omega[:, None, None], cdamp[:, None, None],
                                 t[owner[sl] + 1][None, :, None] - tau[None])
        ker = np.stack([g * fk, gd * fk], -1)                           # (n, m, 15, 2)
        Kc = half[None, :, None] * np.einsum("ksjc,j->ksc", ker, _W15)
        Gc = half[None, :, None] * np.einsum("ksjc,j->ksc", ker, _G7)
        K[:, sl] = Kc
        err[sl] = np.max(np.abs(Kc - Gc), axis=0)
    return K, err


def duhamel_increments(omega, cdamp, terms, t, breakpoints=()):
    """``int_{t_i}^{t_{i+1}} [g, g'](t_{i+1} - tau) f_k(tau) dtau`` for every interval and mode.

    Parameters
    ----------
    omega, cdamp : ndarray, shape (n,)
        Natural frequencies [rad/s] and modal damping coefficients [1/s].
    terms : sequence of (P, callable, label)
        ``f_k(tau) = sum P[k] * callable(tau)`` (``P`` shape (n,)); ``label`` names the load
        in error messages (see :func:`vibkit.mstmm.loads.amplitude_samples`).
    t : ndarray, shape (nt,)
        Output times (strictly increasing).
    breakpoints : sequence of float
        Times where a load jumps or starts a short pulse: segments start and end there.

    Returns
    -------
    ndarray, shape (nt - 1, n, 2)
        The increments of ``[q, q']`` over each interval, from a zero state.

    Raises
    ------
    ParameterError
        If a callable fails (named), or the quadrature would need more than
        ``MAX_EVALUATIONS`` evaluations of a load (checked before the first evaluation for
        the initial segments; later for a load that is noisy or jumps at very many times).

    Notes
    -----
    A segment is accepted when ``|K15 - G7| <= QUAD_RTOL * S`` for every mode and for both
    ``q`` and ``q'``, where ``S`` is the largest accumulated ``sum |K15|`` of the first pass
    (the size of the forced response); otherwise it is halved.  Segments shorter than a few
    ulps of ``t`` are accepted as they are.
    """
    omega = np.asarray(omega, float)
    cdamp = np.asarray(cdamp, float)
    n = omega.size
    out = np.zeros((t.size - 1, n, 2))
    if not terms or t.size < 2:
        return out
    wmax = float(np.max(omega)) if n else 0.0
    hmax = PERIOD_FRACTION * 2 * np.pi / wmax if wmax > 0 else np.inf
    nseg = np.sum(np.ceil(np.diff(t) / hmax)) if np.isfinite(hmax) else t.size - 1
    if 15 * (nseg + len(breakpoints)) > MAX_EVALUATIONS:
        raise ParameterError(
            f"integrating the callable loads over t needs more than {MAX_EVALUATIONS} evaluations "
            f"of each: the span {float(t[-1] - t[0]):g} s holds {float(nseg) / 8:.3g} periods of the "
            f"highest mode superposed (omega = {wmax:.4g} rad/s), and the load is evaluated 15 "
            "times per 1/8 period to be resolved between the output times; shorten t or lower "
            "n_modes")
    a, b, owner = _segments(t, breakpoints, hmax)
    P = np.stack([np.asarray(p, float) for p, _, _ in terms])         # (n_terms, n)
    evaluations = 0
    tol = None
    while a.size:
        evaluations += 15 * a.size
        if evaluations > MAX_EVALUATIONS:
            raise ParameterError(
                f"the callable loads could not be integrated in time to relative {QUAD_RTOL:g} "
                f"within {MAX_EVALUATIONS} evaluations each; a load that jumps at many times or is "
                "noisy needs its jump times as breakpoints=")
        K, err = _rule(omega, cdamp, P, terms, t, a, b, owner)
        if tol is None:                 # the size of the forced response, from the first pass
            size = np.zeros((t.size - 1, n, 2))
            np.add.at(size, owner, np.moveaxis(np.abs(K), 1, 0))
            tol = QUAD_RTOL * np.maximum(np.max(np.cumsum(size, 0), axis=(0, 1)),
                                         np.finfo(float).tiny)             # (2,): q and q'
        short = 0.5 * (b - a) <= 8 * np.spacing(np.maximum(np.abs(a), np.abs(b)))
        done = np.all(err <= tol, axis=1) | short
        np.add.at(out, owner[done], np.moveaxis(K[:, done], 1, 0))
        keep = ~done
        a, b, owner = a[keep], b[keep], owner[keep]
        m = 0.5 * (a + b)
        a, b, owner = np.concatenate([a, m]), np.concatenate([m, b]), np.concatenate([owner, owner])
    return out


def integrate(omega, cdamp, f, t, x0, v0, Cext=None, increments=None):
    """Modal coordinates over t: exact for f linear between samples (and no external C).

    ``increments`` (nt - 1, n, 2): Duhamel increments of callable loads, added per interval.
    """
    n, nt = f.shape
    q = np.zeros((n, nt))
    qd = np.zeros((n, nt))
    q[:, 0], qd[:, 0] = x0, v0
    if nt == 1:
        return q, qd
    h = np.diff(t)
    uniform = np.allclose(h, h[0], rtol=1e-12, atol=0)
    if uniform:
        Phi, G0, G1 = foh_matrices(omega, cdamp, h[0])
    else:
        Phi, G0, G1 = foh_matrices(omega[:, None], cdamp[:, None], h[None, :])
    for i in range(nt - 1):
        u0, u1 = f[:, i], f[:, i + 1]
        if Cext is not None:
            fd = Cext @ qd[:, i]
            u0, u1 = u0 - fd, u1 - fd
        if uniform:
            P, g0, g1 = Phi, G0, G1
        else:
            P, g0, g1 = Phi[:, i], G0[:, i], G1[:, i]
        x = np.stack([q[:, i], qd[:, i]], -1)
        # x_{i+1} = Phi x_i + g0 u_i + g1 (u_{i+1} - u_i)
        nxt = np.einsum("kij,kj->ki", P, x) + g0 * u0[:, None] + g1 * (u1 - u0)[:, None]
        if increments is not None:
            nxt = nxt + increments[i]
        q[:, i + 1], qd[:, i + 1] = nxt[:, 0], nxt[:, 1]
    return q, qd
