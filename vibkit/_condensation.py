"""Static condensation of massless degrees of freedom of an FE model (internal, for
:func:`vibkit.fem.from_chain`).

A DOF that no mass element touches has no inertia: its equation ``K_ss u_s + K_sm u_m = f_s``
holds at every instant, so eliminating it (Guyan) is exact.  The Schur complement is formed by
star-mesh elimination of rank-one spring terms, without cancellation; whether the massless
DOFs can move without strain is decided in exact rational arithmetic from the element
structure.
"""

from __future__ import annotations

import numpy as np

from .errors import ModelError

__all__ = ["assemble", "condense_massless"]


def assemble(parts, n_all):
    """Sparse sum of element matrices ``(rows, matrix)`` (duplicates summed)."""
    from scipy.sparse import coo_matrix

    if not parts:
        return coo_matrix((n_all, n_all)).tocsr()
    r = np.concatenate([np.repeat(rows, len(rows)) for rows, _ in parts])
    c = np.concatenate([np.tile(rows, len(rows)) for rows, _ in parts])
    v = np.concatenate([np.asarray(mat, float).ravel() for _, mat in parts])
    return coo_matrix((v, (r, c)), shape=(n_all, n_all)).tocsr()


def _rank_one_terms(parts, T, s):
    """Split the stiffness parts that touch the massless DOFs ``s`` into rank-one terms.

    Returns ``(terms, rest)``: ``terms`` a list of ``(k, v)`` with ``sum k v v^T`` their share of
    the reduced K (``v = T_rows^T d`` over the reduced DOFs, with ``d = (1, -1)`` for a spring
    ``k [[1, -1], [-1, 1]]`` and ``d = (1)`` for a ground spring: exact numbers, the geometry of
    the ties only), ``rest`` the parts that do not touch ``s`` (beams and rods carry mass, so
    their DOFs are never massless).
    """
    terms, rest = [], []
    for rows, mat in parts:
        sub = T[rows]
        if not np.any(sub[:, s]):
            rest.append((rows, mat))
            continue
        mat = np.asarray(mat, float)
        if mat.shape == (1, 1):
            terms.append((float(mat[0, 0]), sub[0]))
        elif mat.shape == (2, 2) and mat[0, 0] == mat[1, 1] == -mat[0, 1] == -mat[1, 0]:
            terms.append((float(mat[0, 0]), sub[0] - sub[1]))
        else:                                  # pragma: no cover - no such element touches s
            lam, U = np.linalg.eigh(mat)
            terms += [(float(lam[j]), U[:, j] @ sub) for j in np.flatnonzero(lam > 1e-12 * lam.max())]
    return terms, rest


def _stiffness_rank_deficit(terms, s) -> int:
    """How many independent strain-free motions the massless DOFs ``s`` have (structural test).

    ``K_ss = sum k v_s v_s^T`` is singular exactly when the vectors ``v`` restricted to the
    massless DOFs do not span them.  Their entries are the tie geometry (1, -1, lengths), so
    the rank is computed exactly in rational arithmetic (:func:`vibkit.mstmm.rigid.exact_rank`):
    no tolerance, and the stiffness values do not enter.
    """
    from fractions import Fraction

    from .mstmm.rigid import exact_rank

    rows = [{i: Fraction(float(v[j])) for i, j in enumerate(s) if v[j] != 0} for _, v in terms]
    return s.size - exact_rank(rows)


def _star_mesh(terms, s):
    """Eliminate the DOFs ``s`` from ``sum k v v^T`` without cancellation; the remaining terms.

    Eliminating one DOF ``j`` from the terms that touch it (``S = sum k_e v_e[j]^2``) leaves,
    for every pair of them, ``(k_e k_f / S) w w^T`` with ``w = v_f[j] v_e - v_e[j] v_f`` (the
    star-mesh transform of a spring network, in general form; Lagrange's identity makes it
    equal to the Schur complement).  Every weight is a product of positive stiffnesses, so a
    soft spring in series with a stiff one keeps its digits (the plain Schur complement
    ``k_b - k_b^2 / (k_a + k_b)`` loses ``log10(k_b / k_a)`` of them).
    """
    for j in s:
        touch = [(k, v) for k, v in terms if v[j] != 0]
        terms = [(k, v) for k, v in terms if v[j] == 0]
        S = sum(k * v[j] ** 2 for k, v in touch)
        for a_, (ka, va) in enumerate(touch):
            for kb, vb in touch[a_ + 1:]:
                w = vb[j] * va - va[j] * vb
                w[j] = 0.0
                if np.any(w):
                    terms.append((ka * kb / S, w))
    return terms


def condense_massless(K, M, C, T, names, parts):
    """Static (Guyan) condensation of the DOFs that carry no mass: exact for them.

    A DOF is massless when its row of the assembled M is exactly zero: no mass element touches
    it (a structural fact, not a threshold).  Its equation has no inertia,
    ``K_ss u_s + K_sm u_m = f_s``, so ``u_s = G u_m + K_ss^{-1} f_s`` with
    ``G = -K_ss^{-1} K_sm``: the masters keep ``M_mm``, the Schur complement
    ``K_mm - K_ms K_ss^{-1} K_sm`` (formed by :func:`_star_mesh`, without cancellation) and
    ``u_all = (T_m + T_s G) u_m`` (the reduced load ``T^T f`` is then exact too).  Returns the
    reduced matrices, ``T``, the DOF names, the names of the condensed DOFs and ``(A, B)``
    with the static share ``A (B^T f_all)`` of loads that act on condensed DOFs.
    """
    from scipy.linalg import cho_factor, cho_solve

    s = np.flatnonzero(~np.any(M != 0, axis=1))
    if s.size == 0:
        return K, M, C, T, names, [], None
    m = np.flatnonzero(np.any(M != 0, axis=1))
    gone = [names[j] for j in s]
    if np.any(C[s] != 0):
        bad = [names[j] for j in s if np.any(C[j] != 0)]
        raise ModelError(f"a damper acts on the massless DOF(s) {', '.join(bad)}: with no mass there "
                         "the motion is first order and has no M x'' + C x' + K x = f model; give "
                         "the point a mass (LumpedMass m, J) or move the damper")
    terms, rest = _rank_one_terms(parts, T, s)
    if _stiffness_rank_deficit(terms, s):
        raise ModelError(f"the massless DOF(s) {', '.join(gone)} can move without strain: springs "
                         "that reach no mass and no support (a massless mechanism, e.g. a free "
                         "rotation between rotational springs); give a point rotary inertia "
                         "(LumpedMass J) or restrain it")
    factor = cho_factor(K[np.ix_(s, s)])
    G = -cho_solve(factor, K[np.ix_(s, m)])
    Ts = T[:, s]
    A = Ts @ cho_solve(factor, np.eye(s.size))
    n_all = T.shape[0]
    Kr = T[:, m].T @ (assemble(rest, n_all) @ T[:, m])
    for k, v in _star_mesh(terms, s):
        vm = v[m]
        Kr = Kr + k * np.outer(vm, vm)
    Kr = 0.5 * (Kr + Kr.T)
    return (Kr, M[np.ix_(m, m)], C[np.ix_(m, m)], T[:, m] + Ts @ G, [names[j] for j in m], gone,
            (A, Ts))
