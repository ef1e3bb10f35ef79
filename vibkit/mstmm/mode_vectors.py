r"""The augmented eigenvectors of all the modes of a chain at once (:attr:`ChainModes.vectors`).

The vectors are those of :mod:`vibkit.mstmm.augmented`, computed with the same algorithm
(inverse iteration for the null vector of the scaled shooting matrix at each frequency,
Rayleigh-Ritz with the free rigid motions, unit modal mass), but the work that repeats from
mode to mode is done once for all of them:

* **Null vectors of all simple roots together.**  The scaled shooting matrices of the roots
  are stacked into one block-diagonal band matrix, factorised by one LAPACK ``gbtrf``, and
  the inverse iteration on ``A^T A`` (:meth:`ScaledShooting.null_states
  <vibkit.mstmm.scaled_shooting.ScaledShooting.null_states>`) solves for every root in each
  ``gbtrs`` call (``A^T`` from the same factors).  The blocks stay independent: partial
  pivoting picks, in every column, the largest entry of the column's own block (the next
  block's entries there are zero), so the factors are exactly those of each block alone.  An
  exactly zero pivot (the matrix is singular at its root to the last bit) is replaced by
  ``eps |A|``, as inverse iteration does (Wilkinson): the factors are then those of
  ``A + E``, ``|E| <= eps |A|``, whose null vector is ``A``'s to rounding; a block whose
  iterate is still not finite is computed again on its own by ``null_states``.
* **States everywhere, for all vectors together.**  Station states are propagated to the
  connection points and to the Gauss points of every member piece with the transfer
  matrices of all the vectors' frequencies at once
  (:func:`~vibkit.mstmm.members.member_transfer`: equal pieces computed once, vectorised
  over the frequencies), in chunks that bound the memory.
* **Normalisation from those arrays**, and the normalised vectors carry them: nothing is
  propagated twice, and nothing before the vectors are asked for.

Multiple roots (an ``m``-dimensional null space) and the Rayleigh-Ritz refinement with the
chain's free rigid motions (:func:`~vibkit.mstmm.augmented.refined`) stay per mode.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.25)] * 4)          # cantilever, 4 elements
>>> m = tm.modes(c, n=6)
>>> v = m.vectors                                                  # all six at once
>>> bool(m.orthogonality().error < 1e-12), [round(float(abs(x.Y[-1])), 6) for x in v[:2]]
(True, [2.0, 2.0])
"""

from __future__ import annotations

import functools

import numpy as np

from ..errors import ModelError
from .augmented import N_GAUSS, AugmentedEigenvector, m_orthonormal, refined
from .members import member_transfer, to_local

__all__ = ["CHUNK_FLOATS", "lapack_band", "null_states", "evaluate", "evaluated", "normalized", "chain_vectors"]

#: Largest number of floats a batch of vectors holds in its Gauss-point states (vectors x
#: pieces x Gauss points x s); more vectors are evaluated in chunks.
CHUNK_FLOATS = 4_000_000
#: Inverse-iteration steps (as :meth:`ScaledShooting.null_states`).
_STEPS = 3


def null_states(sysm, omegas, *, rng_seed: int = 0) -> np.ndarray:
    """Null vectors (unscaled station states) of the shooting matrix at simple roots
    ``omegas`` (1-D), all at once: shape ``(len(omegas), n_st, s)``.

    The same inverse iteration as :meth:`~vibkit.mstmm.scaled_shooting.ScaledShooting.null_states`
    (same start vector, three steps on ``A^T A``) on the block-diagonal stack of the
    matrices (module docstring); an exactly zero pivot becomes ``eps |A|``, and a block whose
    iterate is not finite is computed on its own by ``null_states``.
    """
    w = np.asarray(omegas, float).reshape(-1)
    out = np.empty((w.size, sysm.n_st, sysm.s))
    if not w.size:
        return out
    N = sysm.N
    per = max(1, int(CHUNK_FLOATS // (N * (4 * sysm.s + 1))))
    for k0 in range(0, w.size, per):
        sl = slice(k0, k0 + per)
        out[sl] = _null_chunk(sysm, w[sl], rng_seed)
    return out


def lapack_band(Ab, l, u):
    """LAPACK ``gbtrf`` storage of the block-diagonal stack of the band matrices ``Ab``
    ``(nb, N, l + u + 1)`` (``Ab[b, r, k] = A_b[r, r - l + k]``): ``(2 l + u + 1, nb N)``,
    ``l`` extra rows for the fill, ``ab[l + u + r - c, c] = A[r, c]``.  The slots of ``Ab``
    outside a block's own columns (``r - l + k < 0`` or ``>= N``) are not read: the stacked
    matrix has zeros there (the blocks do not couple)."""
    nb, N, width = Ab.shape
    NT = nb * N
    ab = np.zeros((2 * l + u + 1, NT))
    flat = np.where(_inside(N, l, u), Ab, 0.0).reshape(NT, width)
    # band column k of row r is column c = r - l + k
    for k in range(width):
        r0, r1 = max(0, l - k), min(NT, NT + l - k)    # rows whose column r - l + k exists
        ab[2 * l + u - k, r0 - l + k:r1 - l + k] = flat[r0:r1, k]
    return ab


def stacked_lu(Ab, l, u):
    """LU with partial pivoting (LAPACK ``gbtrf``) of the block-diagonal stack of the band
    matrices ``Ab`` (:func:`lapack_band`): ``(lu, piv, info, bad)``.  Pivoting never leaves a
    block (its rows have zeros in the other blocks' columns, and a multiplier across a
    block's end is 0 over a finite or zero pivot); a matrix with a non-finite entry would pass
    NaN multipliers on to its neighbours, so it is factorised as the identity in its place
    and flagged in ``bad`` (nb,)."""
    from scipy.linalg import get_lapack_funcs

    bad = ~np.isfinite(Ab).all(axis=(1, 2))
    if bad.any():
        Ab = Ab.copy()
        Ab[bad] = 0.0
        Ab[bad, :, l] = 1.0
    ab = lapack_band(Ab, l, u)
    (gbtrf,) = get_lapack_funcs(("gbtrf",), (ab,))
    lu, piv, info = gbtrf(ab, l, u, overwrite_ab=True)
    return lu, piv, info, bad


@functools.lru_cache(maxsize=64)
def _inside(N: int, l: int, u: int) -> np.ndarray:
    """Which band slots ``(N, l + u + 1)`` of one block lie inside its columns (read-only)."""
    c = np.arange(N)[:, None] - l + np.arange(l + u + 1)[None, :]
    out = (c >= 0) & (c < N)
    out.setflags(write=False)
    return out


def _null_chunk(sysm, w, rng_seed):
    from scipy.linalg import get_lapack_funcs

    Ab, l, u = sysm.band(w)                           # (nb, N, l + u + 1), rows equilibrated
    nb, N, _ = Ab.shape
    # a matrix with a non-finite entry (bad) is left to the one-frequency path below
    lu, piv, info, bad = stacked_lu(Ab, l, u)
    (gbtrs,) = get_lapack_funcs(("gbtrs",), (lu,))
    if info != 0:         # an exactly zero pivot (the matrix is singular at the root): replaced
        zero = np.flatnonzero(lu[l + u] == 0.0)     # by eps |A| (rows are equilibrated: |A| = 1),
        lu[l + u, zero] = np.finfo(float).eps       # the factors of A + E, |E| <= eps |A|
    X = np.tile(np.random.default_rng(rng_seed).standard_normal(N), nb)
    for _ in range(_STEPS):
        y = gbtrs(lu, l, u, X[:, None], piv, trans=1)[0]              # A^T y = x
        Y = gbtrs(lu, l, u, y, piv)[0][:, 0].reshape(nb, N)            # A x' = y
        bad |= ~np.isfinite(Y).all(axis=1)
        norm = np.linalg.norm(np.where(bad[:, None], 0.0, Y), axis=1)
        bad |= ~(norm > 0)
        X = (np.where(bad[:, None], 0.0, Y) / np.where(bad, 1.0, norm)[:, None]).ravel()
    sig = sysm.scales(w)                              # (nb, n_st, s)
    Z = X.reshape(nb, sysm.n_st, sysm.s) / sig
    for i in np.flatnonzero(bad):
        Z[i] = sysm.null_states(float(w[i]), 1, rng_seed=rng_seed)[0]
    return Z


def _states(lay, omegas, stations):
    """Points ``(nv, n_points, s)`` and Gauss-point states (global and member axes,
    ``(nv, P, N_GAUSS, s)``) of station states ``(nv, n_st, s)`` at ``omegas`` (nv,)."""
    sysm, chain = lay.system, lay.system.chain
    s, nv = sysm.s, omegas.size
    index = {(p[0], p[1]): i for i, p in enumerate(lay.pieces)}
    Ue = lay.piece_transfer(omegas) if lay.P else None          # (nv, P, s, s)
    before = {}
    starts = np.empty((nv, lay.P, s))
    pmat = {}
    for k, st in enumerate(sysm.steps):
        z = stations[:, k]
        for q, (j, _, ell, _) in enumerate(st):
            before[(k, q)] = z
            if ell:
                i = index[(k, q)]
                starts[:, i] = z
                U = Ue[:, i]
            else:
                if j not in pmat:
                    pmat[j] = np.broadcast_to(sysm.point_transfer(j, omegas), (nv, s, s))
                U = pmat[j]
            z = np.einsum("kij,kj->ki", U, z)
    pt = np.empty((nv, chain.n_points, s))
    for j in range(chain.n_points - 1):
        pt[:, j] = before[sysm.point_loc[j]]
    pt[:, -1] = stations[:, -1]
    if not lay.P:
        empty = np.zeros((nv, 0, N_GAUSS, s))
        return pt, empty, empty
    G = lay.gauss_states(omegas, starts)                        # (nv, P, N_GAUSS, s)
    if lay.rotated is None:                                     # member axes are global axes
        return pt, G, G
    return pt, G, np.swapaxes(to_local(lay.members, np.swapaxes(G, 1, 2), chain.kind), 1, 2)


def _attach(v, points, gauss, local):
    """Give vector ``v`` its evaluated states (the cached properties of AugmentedEigenvector)."""
    v.__dict__["points"] = points
    v.__dict__["gauss_states"] = gauss
    v.__dict__["local_gauss_states"] = local
    return v


def evaluate(lay, omegas, stations):
    """:func:`_states` in chunks of :data:`CHUNK_FLOATS`: ``(points, gauss, local)``."""
    nv = len(omegas)
    per = max(1, int(CHUNK_FLOATS // max(1, lay.P * N_GAUSS * lay.system.s)))
    parts = [_states(lay, np.asarray(omegas[k0:k0 + per], float), np.asarray(stations[k0:k0 + per]))
             for k0 in range(0, nv, per)]
    if len(parts) == 1:
        return parts[0]
    pt, G, L = (np.concatenate(x) for x in zip(*parts))
    return pt, G, (G if lay.rotated is None else L)


def evaluated(lay, omegas, stations):
    """AugmentedEigenvectors of station states ``(nv, n_st, s)`` at ``omegas``, their points
    and Gauss-point states evaluated together (:func:`evaluate`)."""
    chain = lay.system.chain
    pt, G, L = evaluate(lay, omegas, stations)
    return [_attach(AugmentedEigenvector(chain, float(w), Z, lay), *x)
            for w, Z, *x in zip(omegas, stations, pt, G, L)]


def normalized(lay, omegas, stations, how):
    """The vectors of station states ``(nv, n_st, s)`` at ``omegas``, normalised as
    :func:`~vibkit.mstmm.augmented.normalized` does it (unit modal mass, or largest
    displacement 1; largest displacement positive), each carrying its evaluated states."""
    chain = lay.system.chain
    nv = len(omegas)
    if not nv:
        return []
    pt, G, L = evaluate(lay, omegas, stations)
    prim = list(lay.primary)
    if lay.P:
        disp = np.concatenate([np.swapaxes(pt[..., prim], 1, 2).reshape(nv, -1),
                               np.moveaxis(G[..., prim], -1, 1).reshape(nv, -1)], 1)
    else:
        disp = np.swapaxes(pt[..., :lay.nc], 1, 2).reshape(nv, -1)
    a = np.abs(disp)
    i = np.argmax(a >= a.max(axis=1, keepdims=True) * (1 - 1e-9), axis=1)
    big = disp[np.arange(nv), i]
    sign = np.where(big < 0, -1.0, 1.0)
    if how == "mass":
        W, X = lay.mass_rows(L, pt)
        c = sign / np.sqrt(np.sum(W * X * X, axis=-1))
    else:
        c = sign / np.abs(big)
    c3, c4 = c[:, None, None], c[:, None, None, None]
    Zc, ptc, Gc = stations * c3, pt * c3, G * c4
    Lc = Gc if L is G else L * c4
    return [_attach(AugmentedEigenvector(chain, float(w), Z, lay), *x)
            for w, Z, *x in zip(omegas, Zc, ptc, Gc, Lc)]


def chain_vectors(cm) -> tuple:
    """All augmented eigenvectors of :class:`~vibkit.mstmm.ChainModes` ``cm``, normalised as
    ``cm.normalization`` says (the algorithm of :attr:`ChainModes.vectors`, batched)."""
    chain, lay = cm.chain, cm.layout
    sysm = lay.system
    n = cm.omega.size
    free = [AugmentedEigenvector(chain, 0.0, Z, lay) for Z in cm._free]
    final_w, final_z = [], []
    if cm._n_rigid:
        for v in m_orthonormal(free[len(free) - cm._n_rigid:])[:n]:
            final_w.append(0.0)
            final_z.append(v.stations)
    k = len(final_w)
    simple = [i for i in range(k, n) if cm.multiplicity[i] == 1]
    Zs = null_states(sysm, cm.omega[simple]) if simple else np.zeros((0, sysm.n_st, sysm.s))
    if free and simple:                # the refinement reads their mass and stiffness rows
        batch = dict(zip(simple, evaluated(lay, cm.omega[simple], Zs)))
    else:
        batch = {i: AugmentedEigenvector(chain, float(cm.omega[i]), Zs[p], lay) for p, i in enumerate(simple)}
    while k < n:
        m = int(cm.multiplicity[k])
        w = float(cm.omega[k])
        if m == 1:
            vecs = [batch[k]]
        else:
            Z = sysm.null_states(w, m)
            vecs = [AugmentedEigenvector(chain, w, Z[i], lay) for i in range(m)]
        if m > 1 or free:
            vecs = refined(vecs, free, w)
        for v in vecs[:n - k]:
            final_w.append(w)
            final_z.append(v.stations)
        k += m
    if len(final_w) != n:                             # pragma: no cover - would be a bug
        raise ModelError(f"internal inconsistency: {len(final_w)} vectors for {n} modes")
    return tuple(normalized(lay, np.array(final_w), np.stack(final_z) if final_z else
                            np.zeros((0, sysm.n_st, sysm.s)), cm.normalization))
