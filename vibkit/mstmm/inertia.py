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

Deferred band pivots.  ``D`` is the dynamic stiffness with the DOFs fixing the rigid motions
removed: at a natural frequency of that partly clamped structure (a free-free beam at its
cantilever frequencies), or of one of the sub-structures its leading blocks describe, a band
pivot ``p`` is at rounding level, and eliminating it would add ``b^2 / p`` (``b`` its coupling
to a border column) to the border block, whose small rigid-body pivots would then be lost in
cancellation.  So when ``|b_k| > sqrt(BORDER_GROWTH |p| |S_kk|)`` for some border column the
band DOF is not eliminated but moved to the border (its couplings lie inside the band window,
so the band stays a band), and the inertia of the final dense border block of such a
frequency is taken from its eigenvalues (``eigvalsh``, backward stable: absolute error ``eps``
times the block's norm, with no ``1 / p`` in it).
"""

from __future__ import annotations

import numpy as np

__all__ = ["bordered_ldl", "BORDER_GROWTH"]

#: Largest growth ``b^2 / (|p| |S_kk|)`` of a border entry accepted from a band pivot; a larger
#: one defers the band DOF to the border (module docstring).  At 1e3 the rounding an
#: elimination adds to ``S_kk`` stays below 1e3 eps |S_kk|.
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
        Number of negative eigenvalues.
    piv, diag : ndarray (nw, N + r)
        Every pivot as computed (before a zero is replaced; a deferred band DOF keeps the
        pivot it would have had) and the diagonal entry it came from.
    """
    nw, N, width = Kb.shape
    b = width - 1
    rf = 0 if Bm is None else Bm.shape[-1]
    if not rf:
        return _band_ldl(Kb)
    S = np.zeros((nw, 0, 0)) if S is None else S.copy()
    Bw = np.zeros((nw, b + 1, rf))
    Bw[:, :min(b + 1, N)] = Bm[:, :b + 1] if rf else 0.0
    deferred = np.zeros((nw, N), bool)
    used = np.ones((nw, rf), bool)                     # border slots in use, per frequency
    piv = np.zeros((nw, N + rf))
    diag = np.zeros((nw, N + rf))
    diag[:, :N] = Kb[:, :, 0]
    tiny = np.finfo(float).tiny
    W = _first_window(Kb)
    for i in range(N):
        p = W[:, 0, 0]
        piv[:, i] = p
        col = W[:, 1:, 0]
        r = i + b + 1
        defer = np.zeros(nw, bool)
        if rf:
            bound = _SQRT_GROWTH * np.sqrt(np.abs(p))[:, None] * np.sqrt(np.abs(np.diagonal(S, axis1=1, axis2=2)))
            defer = np.any(np.abs(Bw[:, 0, :]) > bound, axis=1)          # no overflow: |b| vs sqrt
        if defer.any():
            # the DOF joins the border: a new column (its couplings to the window rows); at the
            # frequencies that do not defer it the column is zero and not used
            newcol = np.zeros((nw, b + 1, 1))
            newcol[defer, 1:, 0] = col[defer]              # aligned with the window rows 1..b
            Bw = np.concatenate([Bw, newcol], axis=2)
            R = S.shape[-1]
            Sn = np.zeros((nw, R + 1, R + 1))
            Sn[:, :R, :R] = S
            Sn[:, R, :R] = Sn[:, :R, R] = np.where(defer[:, None], Bw[:, 0, :R], 0.0)
            Sn[:, R, R] = np.where(defer, p, 0.0)
            S = Sn
            used = np.concatenate([used, defer[:, None]], axis=1)
            deferred[:, i] = defer
        z = (p == 0) & ~defer
        if z.any():
            # an exact zero pivot is an eigenvalue at omega itself: count it as positive
            # (the value just below omega), replaced by a tiny positive relative pivot
            ref = np.abs(W[:, 0, :]).max(axis=1) + tiny
            p = np.where(z, np.finfo(float).eps * ref, p)
        keep = ~defer                                  # eliminate (1 / p) only where kept
        pk = np.where(keep, p, 1.0)
        ck = np.where(keep[:, None], col, 0.0)
        Wn = np.empty_like(W)
        Wn[:, :b, :b] = W[:, 1:, 1:] - ck[:, :, None] * (ck / pk[:, None])[:, None, :]
        row = Kb[:, r, ::-1] if r < N else np.eye(b + 1)[b][None, :].repeat(nw, 0)
        Wn[:, b, :] = row
        Wn[:, :, b] = row
        W = Wn
        if S.shape[-1]:
            bk = np.where(keep[:, None], Bw[:, 0, :], 0.0)
            bi = bk / pk[:, None]
            S -= bk[:, :, None] * bi[:, None, :]
            Bn = np.zeros_like(Bw)
            Bn[:, :b] = Bw[:, 1:] - ck[:, :, None] * bi[:, None, :]
            if r < N and rf:
                Bn[:, b, :rf] = Bm[:, r]
            Bw = Bn
    neg = np.sum((piv[:, :N] < 0) & ~deferred, axis=1)
    if rf:
        diag[:, N:] = np.diagonal(S[:, :rf, :rf], axis1=1, axis2=2)
        first_rigid = rf - n_rigid
        F = S.copy()
        for k in range(rf):                      # soft directions first, rigid ones last
            p = F[:, k, k].copy()
            z = p == 0
            under = z & (k >= first_rigid) & (w > 0)
            if z.any():
                ref = np.abs(F[:, k, :]).max(axis=1) + tiny
                p = np.where(z, np.where(under, -1.0, 1.0) * np.finfo(float).eps * ref, p)
            piv[:, N + k] = np.where(under, p, F[:, k, k])
            F[:, k + 1:, k + 1:] -= F[:, k + 1:, k, None] * (F[:, k, k + 1:] / p[:, None])[:, None, :]
        any_def = deferred.any(axis=1)
        border_neg = np.sum(piv[:, N:] < 0, axis=1)
        for f in np.flatnonzero(any_def):                 # the slots in use only
            u = np.flatnonzero(used[f])
            border_neg[f] = np.sum(np.linalg.eigvalsh(S[f][np.ix_(u, u)]) < 0)
        neg = neg + border_neg
    return neg, piv, diag


def _band_ldl(Kb):
    """:func:`bordered_ldl` without a border (no free rigid motion): the same pivots, by the
    same arithmetic, without the deferral bookkeeping.

    The band is factorised in place, row by row, with frequencies as the contiguous axis and
    a constant number of array operations per row (the count's cost is this loop); a frequency that meets an exact zero
    pivot is factorised again by :func:`_band_ldl_zero`, which counts it as positive."""
    nw, N, width = Kb.shape
    b = width - 1
    # frequencies last: every entry of the band is a contiguous vector over them
    A = np.zeros((N + b, width, nw))
    A[:N] = np.moveaxis(Kb, 0, -1)
    A[N:, 0] = 1.0                                      # identity rows past the end
    F = A.reshape((N + b) * width, nw)
    # entry (r, d) of the b rows below pivot i (flat rows (i + r) width + d, one contiguous
    # block) takes col[r] col[r - d] / p; where r - d <= 0 it lies in column i or left of it,
    # never read again, so the whole block is updated (the index clipped to 0 there)
    gidx = np.maximum(np.subtract.outer(np.arange(1, b + 1), np.arange(width)), 0)
    step = width + 1
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for i in range(N):
            base = i * width
            v = F[base:base + b * step + 1:step]            # K[i + t, i], t = 0 .. b
            rect = F[base + width:base + width + b * width].reshape(b, width, nw)
            rect -= v[1:, None, :] * (v / v[0])[gidx]
    # the pivots: no later row touches a row's diagonal entry
    piv = A[:N, 0].T.copy()
    zero = np.any(piv == 0, axis=1)
    if zero.any():
        piv[zero] = _band_ldl_zero(Kb[zero])
    return np.sum(piv < 0, axis=1), piv, Kb[:, :, 0].copy()


def _band_ldl_zero(Kb):
    """Pivots of :func:`_band_ldl` for frequencies with an exact zero pivot: the window form,
    which replaces such a pivot by a tiny positive one (an eigenvalue at omega itself is
    counted as the value just below omega)."""
    nw, N, width = Kb.shape
    b = width - 1
    piv = np.zeros((nw, N))
    W = _first_window(Kb)
    last = np.eye(b + 1)[b][None, :].repeat(nw, 0)
    eps, tiny = np.finfo(float).eps, np.finfo(float).tiny
    for i in range(N):
        p = W[:, 0, 0].copy()
        piv[:, i] = p
        z = p == 0
        if z.any():
            # an exact zero pivot is an eigenvalue at omega itself: count it as positive
            # (the value just below omega), replaced by a tiny positive relative pivot
            p[z] = eps * (np.abs(W[z, 0, :]).max(axis=1) + tiny)
        col = W[:, 1:, 0]
        Wn = np.empty_like(W)
        Wn[:, :b, :b] = W[:, 1:, 1:] - col[:, :, None] * (col / p[:, None])[:, None, :]
        r = i + b + 1
        row = Kb[:, r, ::-1] if r < N else last
        Wn[:, b, :] = row
        Wn[:, :, b] = row
        W = Wn
    return piv


def _first_window(Kb):
    """The leading ``(b + 1) x (b + 1)`` block of the band (identity rows past its end): the
    window the factorisation slides down the band."""
    nw, N, width = Kb.shape
    b = width - 1
    W = np.zeros((nw, b + 1, b + 1))
    for r in range(min(b + 1, N)):
        for d in range(min(r, b) + 1):
            W[:, r, r - d] = W[:, r - d, r] = Kb[:, r, d]
    for r in range(N, b + 1):
        W[:, r, r] = 1.0
    return W
