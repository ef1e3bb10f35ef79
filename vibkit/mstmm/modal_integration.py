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

__all__ = ["PERIOD_FRACTION", "QUAD_RTOL", "MAX_EVALUATIONS", "expm_stack", "foh_matrices", "impulse_response",
           "duhamel_increments", "integrate", "integrate_coupled", "compose_steps"]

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


# Pade (13, 13) coefficients and the largest 1-norm at which it is accurate to rounding
# (Higham 2005, "The scaling and squaring method for the matrix exponential revisited")
_PADE13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
           129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
           40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152


def expm_stack(A):
    """``exp(A)`` of a stack of small matrices ``(..., m, m)``: scaling and squaring with the
    (13, 13) Pade approximant, the scaling chosen per matrix from its 1-norm (Higham 2005;
    backward error below the unit roundoff), all matrices at once (no BLAS call per matrix)."""
    A = np.asarray(A, float)
    m = A.shape[-1]
    norm = np.abs(A).sum(axis=-2).max(axis=-1)
    with np.errstate(divide="ignore"):
        s = np.maximum(0, np.ceil(np.log2(norm / _THETA13))).astype(int)
    A = A / (2.0 ** s)[..., None, None]
    b = _PADE13
    eye = np.eye(m)
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A4 @ A2
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
    E = np.linalg.solve(V - U, V + U)
    for k in range(int(s.max(initial=0))):
        E = np.where((k < s)[..., None, None], E @ E, E)
    return E


def foh_matrices(omega, cdamp, h):
    """Phi, G0, G1 (shapes (..., 2, 2), (..., 2), (..., 2)) for x' = A x + [0, 1] u, u linear.

    The first-order-hold transition ``expm`` of the augmented matrix
    ``[[0, 1, 0, 0], [-omega^2, -c, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]] h`` (states
    ``q, q'``, the load and its slope), evaluated in the balanced coordinates
    ``diag(d, 1, h, h^2)`` with ``d = max(omega, 1/h)``, where every entry is at most
    ``max(omega h, c h, 1)`` (the unbalanced matrix holds ``omega^2 h``: more squarings).
    """
    omega, cdamp, h = np.broadcast_arrays(np.asarray(omega, float), np.asarray(cdamp, float),
                                          np.asarray(h, float))
    d = np.maximum(omega, 1.0 / h)
    T = np.stack([d, np.ones_like(h), h, h * h], -1)        # balanced x' = T x
    A = np.zeros(omega.shape + (4, 4))
    A[..., 0, 1] = d * h
    A[..., 1, 0] = -omega**2 * h / d
    A[..., 1, 1] = -cdamp * h
    A[..., 1, 2] = 1.0
    A[..., 2, 3] = 1.0
    E = expm_stack(A) * T[..., None, :] / T[..., :, None]    # back: E = T^-1 E' T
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

    ``f`` (n, nt): generalised forces at the output times; ``increments`` (nt - 1, n, 2):
    Duhamel increments of callable loads, added per interval.  Without ``Cext`` the steps
    ``x_{i+1} = Phi_i x_i + g_i`` are composed for all intervals at once
    (:func:`compose_steps`); with it (forces from the previous step's velocities) one by one.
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
    if Cext is None:
        # x_{i+1} = Phi x_i + g0 u_i + g1 (u_{i+1} - u_i) (+ increments), every interval
        g0 = G0 if not uniform else G0[:, None, :]
        g1 = G1 if not uniform else G1[:, None, :]
        g = g0 * f[:, :-1, None] + g1 * np.diff(f, axis=1)[..., None]
        if increments is not None:
            g = g + np.swapaxes(increments, 0, 1)
        x = compose_steps(Phi, g, np.stack([q[:, 0], qd[:, 0]], -1))
        q[:, 1:], qd[:, 1:] = x[..., 0], x[..., 1]
        return q, qd
    for i in range(nt - 1):
        fd = Cext @ qd[:, i]
        u0, u1 = f[:, i] - fd, f[:, i + 1] - fd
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


def compose_steps(A, g, x0):
    """States ``x_1 .. x_m`` of ``x_{i+1} = A_i x_i + g_i`` from ``x_0``, all at once.

    ``A``: ``(n, 2, 2)`` (the same step matrix for every interval) or ``(n, m, 2, 2)``; ``g``
    ``(n, m, 2)``, ``x0`` ``(n, 2)``; returns ``(n, m, 2)``.  The affine maps are composed by
    a parallel prefix (Hillis-Steele): after round ``r`` entry ``i`` holds the composition of
    the ``2^r`` steps ending at ``i``, so every state is a sum of ``log2 m`` products
    instead of ``m`` steps, and each round is a few whole-array operations (2 x 2 products
    written out, no per-interval Python).  With one step matrix the rounds compose with
    its powers ``A^(2^r)`` only.
    """
    g = np.asarray(g, float)
    x0 = np.asarray(x0, float)
    n, m = g.shape[:2]
    # the initial state enters as the forcing of a step before the first: y_0 = x_0
    b0 = np.concatenate([x0[:, None, 0], g[..., 0]], 1)
    b1 = np.concatenate([x0[:, None, 1], g[..., 1]], 1)
    A = np.asarray(A, float)
    d = 1
    if A.ndim == 3:                                   # one step matrix: its powers
        p00, p01, p10, p11 = (A[:, i, j, None].copy() for i in (0, 1) for j in (0, 1))
        while d <= m:
            c0, c1 = b0[:, :-d], b1[:, :-d]
            t0 = p00 * c0
            t0 += p01 * c1
            t1 = p10 * c0
            t1 += p11 * c1                            # both from the earlier values
            b0[:, d:] += t0
            b1[:, d:] += t1
            d *= 2
            if d <= m:
                p00, p01, p10, p11 = (p00 * p00 + p01 * p10, p00 * p01 + p01 * p11,
                                      p10 * p00 + p11 * p10, p10 * p01 + p11 * p11)
        return np.stack([b0[:, 1:], b1[:, 1:]], -1)
    # a step matrix per interval; the step before the first has the identity (any matrix)
    a00, a01, a10, a11 = (np.concatenate([np.full((n, 1), float(i == j)), A[..., i, j]], 1)
                          for i in (0, 1) for j in (0, 1))
    while d <= m:
        e00, e01, e10, e11 = a00[:, :-d], a01[:, :-d], a10[:, :-d], a11[:, :-d]
        f00, f01, f10, f11 = a00[:, d:], a01[:, d:], a10[:, d:], a11[:, d:]
        c0, c1 = b0[:, :-d], b1[:, :-d]
        n0 = b0[:, d:] + f00 * c0 + f01 * c1
        n1 = b1[:, d:] + f10 * c0 + f11 * c1
        m00, m01 = f00 * e00 + f01 * e10, f00 * e01 + f01 * e11
        m10, m11 = f10 * e00 + f11 * e10, f10 * e01 + f11 * e11
        b0[:, d:], b1[:, d:] = n0, n1
        a00[:, d:], a01[:, d:], a10[:, d:], a11[:, d:] = m00, m01, m10, m11
        d *= 2
    return np.stack([b0[:, 1:], b1[:, 1:]], -1)


def integrate_coupled(omega, C, f, t, x0, v0):
    """Modal coordinates of ``q'' + C q' + diag(omega^2) q = f`` with the full damping matrix
    ``C`` (n, n): exact for ``f`` (n, nt) linear between the output times.

    The first-order-hold transition of the coupled state ``x = [q, q']``: with
    ``A = [[0, I], [-Omega^2, -C]]``, ``B = [0, I]``, the ``expm`` of
    ``[[A h, B h, 0], [0, 0, I], [0, 0, 0]]`` holds ``Phi = e^{A h}``,
    ``G0 = int_0^h e^{A s} ds B`` and ``G1 = int_0^h e^{A (h - s)} B s/h ds``, and
    ``x_{i+1} = Phi x_i + G0 f_i + G1 (f_{i+1} - f_i)``.  One ``expm`` per distinct step,
    in the balanced coordinates of :func:`foh_matrices` (``q`` times ``max(omega, 1/h)``).
    """
    from scipy.linalg import expm

    omega = np.asarray(omega, float)
    n, nt = f.shape
    q = np.zeros((n, nt))
    qd = np.zeros((n, nt))
    q[:, 0], qd[:, 0] = x0, v0
    if nt == 1:
        return q, qd
    C = np.asarray(C, float)
    steps = {}
    x = np.concatenate([q[:, 0], qd[:, 0]])
    for i, h in enumerate(np.diff(t)):
        if h not in steps:
            # balanced as foh_matrices: q scaled by d = max(omega, 1/h), so no entry holds
            # omega^2 h (every entry at most max(omega h, |C| h, 1))
            d = np.maximum(omega, 1.0 / h)
            E = np.zeros((4 * n, 4 * n))
            E[:n, n:2 * n] = np.diag(d * h)
            E[n:2 * n, :n] = -np.diag(omega**2 * h / d)
            E[n:2 * n, n:2 * n] = -C * h
            E[n:2 * n, 2 * n:3 * n] = h * np.eye(n)
            E[2 * n:3 * n, 3 * n:] = np.eye(n)            # the slope block: f_{i+1} - f_i
            E = expm(E)
            E[:n] /= d[:, None]                           # back: q = q_hat / d
            E[:, :n] *= d[None, :]
            steps[h] = (E[:2 * n, :2 * n], E[:2 * n, 2 * n:3 * n], E[:2 * n, 3 * n:])
        Phi, G0, G1 = steps[h]
        x = Phi @ x + G0 @ f[:, i] + G1 @ (f[:, i + 1] - f[:, i])
        q[:, i + 1], qd[:, i + 1] = x[:n], x[n:]
    return q, qd
