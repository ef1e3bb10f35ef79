"""Exact time stepping of modal equations under a piecewise-linear force (internal).

Blocks q'' + C_b q' + W_b q = p(t) (a single mode, or the modes that non-proportional damping
couples) with p linear between samples advance exactly from sample to sample:
z_{k+1} = Phi z_k + G0 p_k + G1 (p_{k+1} - p_k), z = [q, q'], with Phi, G0, G1 from one matrix
exponential per block and step size (Van Loan).  Used by :func:`vibkit.forced_response`.
Single modes use the vectorised transition matrices of :mod:`vibkit.mstmm.modal_integration`
(one copy for both libraries).
"""

from __future__ import annotations

import numpy as np


def _steps(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Group the steps of ``t`` that are equal to rounding: (representative dts, group index)."""
    dt = np.diff(t)
    if dt.size == 0:
        return dt, np.zeros(0, int)
    tol = 64 * np.finfo(float).eps * max(abs(t[0]), abs(t[-1]))
    order = np.argsort(dt)
    ds = dt[order]
    gid = np.empty(dt.size, int)
    reps, start, g = [], 0, 0
    for i in range(1, ds.size + 1):
        if i == ds.size or ds[i] - ds[start] > tol:
            reps.append(ds[start:i].mean())
            gid[order[start:i]] = g
            g, start = g + 1, i
    return np.array(reps), gid


def _transitions(W2: np.ndarray, Cb: np.ndarray, dts: np.ndarray):
    """Phi, G0, G1 (ndt, nb, 2p, .) of blocks q'' + Cb q' + W2 q = p over steps dts (Van Loan):
    expm([[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]) = [[Phi, G0, G1], ...]."""
    from scipy.linalg import expm

    nb, p = W2.shape[:2]
    E = np.zeros((dts.size, nb, 4 * p, 4 * p))
    I = np.eye(p)
    d = dts[:, None, None, None]
    E[:, :, :p, p:2 * p] = I * d
    E[:, :, p:2 * p, :p] = -W2 * d
    E[:, :, p:2 * p, p:2 * p] = -Cb * d
    E[:, :, p:2 * p, 2 * p:3 * p] = I * d
    E[:, :, 2 * p:3 * p, 3 * p:] = I
    F = expm(E)
    return F[..., :2 * p, :2 * p], F[..., :2 * p, 2 * p:3 * p], F[..., :2 * p, 3 * p:]


def foh(W2: np.ndarray, Cb: np.ndarray, t: np.ndarray, P: np.ndarray, z0: np.ndarray):
    """Exact response of blocks q'' + Cb q' + W2 q = p(t), p piecewise linear between samples.

    W2, Cb: (nb, p, p); P: (nb, p, nt); z0: (nb, 2p) = [q0, q0'].  Returns (nb, 2p, nt).
    Each step uses the exact transition of the augmented matrix (:func:`_transitions`):
    z_{k+1} = Phi z_k + G0 p_k + G1 (p_{k+1} - p_k).
    """
    nb, p = W2.shape[:2]
    if t.size == 1:
        return np.asarray(z0, float)[:, :, None].copy()
    dts, gid = _steps(t)
    Phi, G0, G1 = _transitions(W2, Cb, dts)
    dP = np.diff(P, axis=2)
    # the forcing terms of all steps at once (one product per step size), then the recursion
    # z_{k+1} = Phi z_k + u_k, stored time-major
    U = np.empty((t.size - 1, nb, 2 * p))
    for g in range(dts.size):
        k = np.flatnonzero(gid == g) if dts.size > 1 else slice(None)
        U[k] = (G0[g] @ P[:, :, :-1][:, :, k] + G1[g] @ dP[:, :, k]).transpose(2, 0, 1)
    zt = np.empty((t.size, nb, 2 * p))
    zt[0] = z0
    for k in range(t.size - 1):
        zt[k + 1] = np.einsum("bij,bj->bi", Phi[gid[k]], zt[k]) + U[k]
    return zt.transpose(1, 2, 0)


def foh_single(w2: np.ndarray, c: np.ndarray, t: np.ndarray, P: np.ndarray, q0, v0):
    """:func:`foh` for uncoupled modes q_r'' + c_r q_r' + w2_r q_r = P_r(t) (P (m, nt)): q, q'
    (m, nt).

    The transition matrices come from ``mstmm.modal_integration.foh_matrices`` (balanced, all
    modes at once), the forcing terms of all steps from one product each, and the steps
    q_{k+1} = a q_k + b v_k + g0_k, v_{k+1} = c q_k + d v_k + g1_k run on (m,) arrays, in
    blocks on a uniform grid (:func:`_blocked_steps`).  (The parallel prefix
    ``compose_steps`` of that module makes log2 nt passes over all times: 2.5x the plain
    steps' time at m = 100, 8x the blocked steps'.)
    """
    from .mstmm.modal_integration import foh_matrices

    if t.size == 1:
        return q0[:, None].copy(), v0[:, None].copy()
    dts, gid = _steps(t)
    Phi, G0, G1 = foh_matrices(np.sqrt(w2)[:, None], c[:, None], dts[None])   # (m, ndt, ...)
    Pk, dP = P[:, :-1].T, np.diff(P, axis=1).T                                 # (nt - 1, m)
    one = dts.size == 1
    G0k, G1k = (G[:, 0] if one else G[:, gid].transpose(1, 0, 2) for G in (G0, G1))
    g0, g1 = (G0k[..., i] * Pk + G1k[..., i] * dP for i in (0, 1))           # (nt - 1, m)
    coef = [tuple(np.ascontiguousarray(Phi[:, j, r, s]) for r, s in ((0, 0), (0, 1), (1, 0), (1, 1)))
            for j in range(dts.size)]
    Q, V = np.empty((t.size, q0.size)), np.empty((t.size, q0.size))
    Q[0], V[0] = q0, v0
    if one and q0.size <= BLOCKED_MAX:
        _blocked_steps(coef[0], g0, g1, Q, V)
    else:
        _steps_2x2(coef, gid, g0, g1, Q, V, 0, t.size - 1)
    return Q.T, V.T


#: Up to this many modes a uniform grid is stepped in blocks (fewer, larger array operations:
#: 2-7x faster at 3-120 modes x 100-2000 steps; at 1000 modes the plain steps are 1.6x faster).
BLOCKED_MAX = 256


def _steps_2x2(coef, gid, g0, g1, Q, V, start: int, stop: int):
    """Rows start + 1 .. stop of Q, V (time-major) from row start: q_{k+1} = a q_k + b v_k +
    g0_k, v_{k+1} = c q_k + d v_k + g1_k, [[a, b], [c, d]] = coef[gid[k]], one step at a time."""
    a, b, c, d = coef[0]
    tmp = np.empty(Q.shape[1])
    for k in range(start, stop):
        if len(coef) > 1:
            a, b, c, d = coef[gid[k]]
        q, v, qn, vn = Q[k], V[k], Q[k + 1], V[k + 1]
        np.multiply(a, q, out=qn)
        qn += np.multiply(b, v, out=tmp)
        qn += g0[k]
        np.multiply(c, q, out=vn)
        vn += np.multiply(d, v, out=tmp)
        vn += g1[k]


def _blocked_steps(coef, g0, g1, Q, V):
    """:func:`_steps_2x2` for one step matrix Phi, in blocks of S ~ sqrt(N / 2) of the N steps:
    the input of each block, sum_i Phi^(S-1-i) g_{jS+i} (Horner over i, all blocks at once),
    then the states at the block ends one by one (Phi^S), then the states inside the blocks
    (offset by offset, all blocks at once).  The same products as step by step in another
    association (rounding of the same size); ~2 sqrt(2 N) whole-array steps instead of N."""
    N = g0.shape[0]
    S = max(1, int(np.sqrt(N / 2)))
    J = N // S
    a, b, c, d = coef
    if J < 2 or S < 2:
        _steps_2x2([coef], None, g0, g1, Q, V, 0, N)
        return
    G0, G1 = np.zeros((J, a.size)), np.zeros((J, a.size))
    pa, pb, pc, pd = np.ones_like(a), np.zeros_like(a), np.zeros_like(a), np.ones_like(a)
    for i in range(S):                         # block inputs, and Phi^S
        x0, x1 = g0[i:J * S:S], g1[i:J * S:S]
        G0, G1 = a * G0 + b * G1 + x0, c * G0 + d * G1 + x1
        pa, pb, pc, pd = a * pa + b * pc, a * pb + b * pd, c * pa + d * pc, c * pb + d * pd
    for j in range(J):                         # block ends
        q, v = Q[j * S], V[j * S]
        Q[(j + 1) * S] = pa * q + pb * v + G0[j]
        V[(j + 1) * S] = pc * q + pd * v + G1[j]
    for i in range(1, S):                      # inside the blocks
        q, v = Q[i - 1:J * S:S], V[i - 1:J * S:S]
        Q[i:J * S:S] = a * q + b * v + g0[i - 1:J * S:S]
        V[i:J * S:S] = c * q + d * v + g1[i - 1:J * S:S]
    _steps_2x2([coef], None, g0, g1, Q, V, J * S, N)
