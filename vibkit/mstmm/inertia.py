"""Inertia (signs of the pivots) of banded symmetric matrices bordered by a few dense
columns: the factorisation behind the Wittrick-Williams count of :mod:`vibkit.mstmm.count`.

The matrix ``[[D, B], [B^T, S]]`` (``D`` banded ``N x N``, ``B`` dense ``N x r``, ``S``
``r x r``) is factorised ``L D L^T`` without pivoting, vectorised over a stack of
frequencies; by Sylvester's law of inertia the number of negative pivots is the number of
negative eigenvalues.  An exact zero pivot of ``D`` or of a leading border block is an
eigenvalue at the trial frequency itself and is counted as positive (the value just below);
the last ``n_rigid`` border pivots are the rigid-body blocks ``-omega^2 m``, exactly zero at
``omega > 0`` only when ``omega^2`` underflows, and then counted as negative.
"""

from __future__ import annotations

import numpy as np

__all__ = ["bordered_ldl"]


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
        Every pivot as computed (before a zero is replaced) and the diagonal entry it came from.
    """
    nw, N, width = Kb.shape
    b = width - 1
    rf = 0 if Bm is None else Bm.shape[-1]
    S = None if S is None else S.copy()
    if rf:
        Bw = np.zeros((nw, b + 1, rf))
        Bw[:, :min(b + 1, N)] = Bm[:, :b + 1]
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
        z = p == 0
        if z.any():
            # an exact zero pivot is an eigenvalue at omega itself: count it as positive
            # (the value just below omega), replaced by a tiny positive relative pivot
            ref = np.abs(W[:, 0, :]).max(axis=1) + tiny
            p = np.where(z, np.finfo(float).eps * ref, p)
        col = W[:, 1:, 0]
        Wn = np.empty_like(W)
        Wn[:, :b, :b] = W[:, 1:, 1:] - col[:, :, None] * (col / p[:, None])[:, None, :]
        r = i + b + 1
        if r < N:
            row = Kb[:, r, ::-1]
        else:
            row = np.zeros((nw, b + 1))
            row[:, b] = 1.0
        Wn[:, b, :] = row
        Wn[:, :, b] = row
        W = Wn
        if rf:
            bi = Bw[:, 0, :] / p[:, None]
            S -= Bw[:, 0, :, None] * bi[:, None, :]
            Bn = np.zeros_like(Bw)
            Bn[:, :b] = Bw[:, 1:] - col[:, :, None] * bi[:, None, :]
            if r < N:
                Bn[:, b] = Bm[:, r]
            Bw = Bn
    if rf:
        diag[:, N:] = np.diagonal(S, axis1=1, axis2=2)
        first_rigid = rf - n_rigid
        for k in range(rf):                      # soft directions first, rigid ones last
            p = S[:, k, k].copy()
            z = p == 0
            under = z & (k >= first_rigid) & (w > 0)
            if z.any():
                ref = np.abs(S[:, k, :]).max(axis=1) + tiny
                p = np.where(z, np.where(under, -1.0, 1.0) * np.finfo(float).eps * ref, p)
            piv[:, N + k] = np.where(under, p, S[:, k, k])
            S[:, k + 1:, k + 1:] -= S[:, k + 1:, k, None] * (S[:, k, k + 1:] / p[:, None])[:, None, :]
    return np.sum(piv < 0, axis=1), piv, diag
