"""Inertia (signs of the pivots) of banded symmetric matrices bordered by a few dense
columns: the factorisation behind the Wittrick-Williams count of :mod:`vibkit.mstmm.count`.

The matrix ``[[D, B], [B^T, S]]`` (``D`` banded ``N x N``, ``B`` dense ``N x r``, ``S``
``r x r``) is factorised ``L D L^T`` in band order, vectorised over a stack of frequencies;
by Sylvester's law of inertia the number of negative eigenvalues of the block pivots is the
number of negative eigenvalues of the matrix.  An exact zero pivot of ``D`` or of a leading
border block is an eigenvalue at the trial frequency itself and is counted as positive (the
value just below); the last ``n_rigid`` border pivots are the rigid-body blocks
``-omega^2 m``, exactly zero at ``omega > 0`` only when ``omega^2`` underflows, and then
counted as negative.

Border pivoting.  ``D`` is the dynamic stiffness with the DOFs fixing the rigid motions
removed: at a natural frequency of that partly clamped structure (a free-free beam at its
cantilever frequencies) a band pivot ``p`` is at rounding level, and eliminating it alone
would add ``b^2 / p`` (``b`` its coupling to a border column) to the border block, whose small
rigid-body pivots would be lost in the cancellation that follows.  So when ``b_k^2 >
BORDER_GROWTH |p| |S_kk|`` the band DOF and border column ``k`` are eliminated together as a
2 x 2 block pivot ``[[p, b_k], [b_k, S_kk]]`` (Bunch-Kaufman's remedy, restricted to the
border so the band stays a band): its inverse is bounded by ``1 / b_k`` instead of ``1 / p``,
and its two eigenvalues are recorded as the two pivots.
"""

from __future__ import annotations

import numpy as np

__all__ = ["bordered_ldl", "BORDER_GROWTH"]

#: Largest growth ``b^2 / (|p| |S_kk|)`` of a border entry accepted from a 1 x 1 band pivot; a
#: larger one pairs the band DOF with the border column (module docstring).  At 1e3 the
#: rounding a 1 x 1 step adds to ``S_kk`` stays below 1e3 eps |S_kk|.
BORDER_GROWTH = 1e3
_SQRT_GROWTH = BORDER_GROWTH ** 0.5


def bordered_ldl(Kb, Bm, S, n_rigid: int, w):
    """Pivots of the bordered banded matrix, vectorised over the leading axis.

    Parameters
    ----------
    Kb : ndarray (nw, N, b + 1)
        Lower band of ``D``: ``Kb[:, r, d] = D[r, r - d]``.
    Bm : ndarray (nw, N, r) or None
        Border columns ``B``.
    S : ndarray (nw, r, r) or None
        Border block.
    n_rigid : int
        The last ``n_rigid`` border pivots are rigid-body blocks (see the module docstring).
    w : ndarray (nw,)
        The frequencies (only their sign matters, for underflowed rigid pivots).

    Returns
    -------
    neg : ndarray (nw,) of int
    piv, diag : ndarray (nw, N + r)
        Every pivot as computed (before a zero is replaced; for a 2 x 2 block pivot its two
        eigenvalues, at the band DOF and the border column) and the diagonal entry it came from.
    """
    nw, N, width = Kb.shape
    b = width - 1
    rf = 0 if Bm is None else Bm.shape[-1]
    S = None if S is None else S.copy()
    Bw = None
    if rf:
        Bw = np.zeros((nw, b + 1, rf))
        Bw[:, :min(b + 1, N)] = Bm[:, :b + 1]
        paired = np.zeros((nw, rf), bool)           # border columns already eliminated
        paired_piv = np.zeros((nw, rf))
    piv = np.zeros((nw, N + rf))
    diag = np.zeros((nw, N + rf))
    diag[:, :N] = Kb[:, :, 0]
    tiny = np.finfo(float).tiny
    W = np.zeros((nw, b + 1, b + 1))
    for r in range(min(b + 1, N)):
        for d in range(min(r, b) + 1):
            W[:, r, r - d] = W[:, r - d, r] = Kb[:, r, d]
    for r in range(N, b + 1):
        W[:, r, r] = 1.0
    for i in range(N):
        p = W[:, 0, 0]
        piv[:, i] = p
        r = i + b + 1
        row = Kb[:, r, ::-1] if r < N else np.eye(b + 1)[b][None, :].repeat(nw, 0)
        pair = None
        if rf:
            beta = Bw[:, 0, :]
            bound = _SQRT_GROWTH * np.sqrt(np.abs(p))[:, None] * np.sqrt(np.abs(np.diagonal(S, axis1=1, axis2=2)))
            grow = np.where(paired, -1.0, np.abs(beta) - bound)       # |b| > sqrt(G |p| |S_kk|): no overflow
            k = np.argmax(grow, axis=1)
            pair = grow[np.arange(nw), k] > 0
        if pair is not None and pair.any():
            W, Bw = _pair_step(W, Bw, S, p, k, pair, piv, i, N, paired, paired_piv, row, Bm, r)
        else:
            W, Bw = _single_step(W, Bw, S, p, row, Bm, r, rf, tiny)
    if rf:
        diag[:, N:] = np.diagonal(S, axis1=1, axis2=2)
        first_rigid = rf - n_rigid
        for k in range(rf):                      # soft directions first, rigid ones last
            p = np.where(paired[:, k], 1.0, S[:, k, k])
            z = p == 0
            under = z & (k >= first_rigid) & (w > 0)
            if z.any():
                ref = np.abs(S[:, k, :]).max(axis=1) + tiny
                p = np.where(z, np.where(under, -1.0, 1.0) * np.finfo(float).eps * ref, p)
            piv[:, N + k] = np.where(paired[:, k], paired_piv[:, k], np.where(under, p, S[:, k, k]))
            S[:, k + 1:, k + 1:] -= S[:, k + 1:, k, None] * (S[:, k, k + 1:] / p[:, None])[:, None, :]
    return np.sum(piv < 0, axis=1), piv, diag


def _single_step(W, Bw, S, p, row, Bm, r, rf, tiny):
    """Eliminate the leading band DOF alone (1 x 1 pivot ``p``); ``S`` is updated in place."""
    z = p == 0
    if z.any():
        # an exact zero pivot is an eigenvalue at omega itself: count it as positive
        # (the value just below omega), replaced by a tiny positive relative pivot
        ref = np.abs(W[:, 0, :]).max(axis=1) + tiny
        p = np.where(z, np.finfo(float).eps * ref, p)
    b = W.shape[1] - 1
    col = W[:, 1:, 0]
    Wn = np.empty_like(W)
    Wn[:, :b, :b] = W[:, 1:, 1:] - col[:, :, None] * (col / p[:, None])[:, None, :]
    Wn[:, b, :] = row
    Wn[:, :, b] = row
    if not rf:
        return Wn, Bw
    bi = Bw[:, 0, :] / p[:, None]
    S -= Bw[:, 0, :, None] * bi[:, None, :]
    Bn = np.zeros_like(Bw)
    Bn[:, :b] = Bw[:, 1:] - col[:, :, None] * bi[:, None, :]
    if r < Bm.shape[1]:
        Bn[:, b] = Bm[:, r]
    return Wn, Bn


def _pair_step(W, Bw, S, p, k, pair, piv, i, N, paired, paired_piv, row, Bm, r):
    """Eliminate the leading band DOF with border column ``k`` (2 x 2 pivot) where ``pair``,
    alone elsewhere."""
    rf = Bw.shape[-1]
    single = ~pair
    W1, B1 = W.copy(), Bw.copy()
    S1 = S.copy()
    Wn, Bn = _single_step(W1, B1, S1, p, row, Bm, r, rf, np.finfo(float).tiny)
    idx = np.flatnonzero(pair)
    kk = k[idx]
    b = W.shape[1] - 1
    c = W[idx, 1:, 0]                                        # band column of the DOF
    d = Bw[idx, 1:, kk]                                      # border column k, window rows
    e = Bw[idx, 0, :]                                        # DOF - border couplings
    f = S[idx, kk, :]                                        # border k - border couplings
    pp, beta, s = p[idx], Bw[idx, 0, kk], S[idx, kk, kk]
    t = (pp / beta) * (s / beta) - 1.0                       # det / beta^2 < 0, no overflow
    one = np.ones_like(t)
    iv = np.stack([np.stack([s / beta, -one], -1), np.stack([-one, pp / beta], -1)], -2) / (beta * t)[:, None, None]
    L = np.stack([c, d], -1)                                 # (m, b, 2)
    E = np.stack([e, f], -1)                                 # (m, rf, 2)
    Wp = np.empty((idx.size, b + 1, b + 1))
    Wp[:, :b, :b] = W[idx, 1:, 1:] - L @ iv @ np.swapaxes(L, -1, -2)
    Wp[:, b, :] = row[idx]
    Wp[:, :, b] = row[idx]
    Bp = np.zeros((idx.size, b + 1, rf))
    Bp[:, :b] = Bw[idx, 1:] - L @ iv @ np.swapaxes(E, -1, -2)
    if r < N:
        Bp[:, b] = Bm[idx, r]
    Sp = S[idx] - E @ iv @ np.swapaxes(E, -1, -2)
    Bp[np.arange(idx.size), :, kk] = 0.0
    Sp[np.arange(idx.size), kk, :] = 0.0
    Sp[np.arange(idx.size), :, kk] = 0.0
    Sp[np.arange(idx.size), kk, kk] = 1.0
    half, rad = 0.5 * (pp + s), np.hypot(0.5 * (pp - s), beta)
    piv[idx, i] = half - rad
    paired_piv[idx, kk] = half + rad
    paired[idx, kk] = True
    Wn[idx], Bn[idx] = Wp, Bp
    S[single] = S1[single]
    S[idx] = Sp
    return Wn, Bn
