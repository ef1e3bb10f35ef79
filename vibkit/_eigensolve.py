"""The undamped eigenvalue algorithm behind :func:`vibkit.modes` (internal).

One algorithm on every pencil of :mod:`vibkit._banded` (dense, tridiagonal, banded): the
eigensolver's modes; the rigid-body modes (the null space of K, decided by structure); one
static inverse-iteration step and Rayleigh-Ritz for the modes below ``_RITZ_BELOW`` of the
largest eigenvalue; the other modes made M-orthogonal to that block; repeated eigenvalues
within the eigensolver's rounding given an M-orthonormal basis.  The physics and the error
bounds are stated in the :mod:`vibkit.modal` docstring.

``count`` asks for the lowest modes only: the eigensolver computes as few as it needs (the
requested ones, the whole refined block and one more to see where a repeated eigenvalue ends),
and ``vectors=False`` computes no eigenvectors except those of the refined block.
"""

from __future__ import annotations

import numpy as np

from ._structure import EPS, rigid_basis, unit_diagonal
from .errors import NormalizationError, ParameterError, SingularStiffnessError

#: Eigenvalues closer than CLUSTER_EPS * eps * (largest eigenvalue) are one repeated eigenvalue:
#: the rounding of the symmetric eigensolver.  Measured gaps of exactly repeated eigenvalues
#: (random congruences with three repeats, n <= 200; two identical chains in rotated
#: coordinates; both BLAS thread settings): at most 15 eps; 256 leaves a factor 17.
CLUSTER_EPS = 256
#: Eigenvalues below this fraction of the largest are refined by Rayleigh-Ritz (where the
#: eigensolver's absolute error eps * largest eigenvalue exceeds ~1e-8 of the eigenvalue).
_RITZ_BELOW = 1e-8
_FIRST_RTOL = 1e-8


def _repeated(joined: np.ndarray, end: int) -> tuple:
    """The repeated eigenvalues among the first ``end``: groups of two or more consecutive
    indices, ``joined[i]`` telling that eigenvalue i equals eigenvalue i - 1 to rounding."""
    starts = np.flatnonzero(~joined[:end])
    lengths = np.diff(np.append(starts, end))
    return tuple(np.arange(a, a + k) for a, k in zip(starts[lengths > 1], lengths[lengths > 1]))


def _m_orthonormalize(X: np.ndarray, M) -> np.ndarray:
    """Re-orthonormalise the columns of X in the M inner product (Cholesky of XᵀMX); ``M`` a
    matrix or a product function."""
    G = X.T @ (M(X) if callable(M) else M @ X)
    L = np.linalg.cholesky(0.5 * (G + G.T))
    return np.linalg.solve(L, X.T).T


def _sign_fix(X: np.ndarray) -> np.ndarray:
    """Make the largest-magnitude component of each column positive (first one on ties)."""
    A = np.abs(X)
    i = np.argmax(A >= A.max(axis=0) * (1 - 1e-9), axis=0)
    return X * np.where(X[i, np.arange(X.shape[1])] < 0, -1.0, 1.0)


def _scale(X: np.ndarray, M: np.ndarray, how: str, *, unit_mass: bool = False) -> np.ndarray:
    """Sign convention and normalisation ``how``; ``unit_mass``: the columns already have unit
    modal mass (as every column of the eigensolver does), which is then not computed again."""
    X = _sign_fix(X)
    if how == "mass":
        return X if unit_mass else X / np.sqrt(np.sum(X * (M @ X), axis=0))
    if how == "max":
        idx = np.argmax(np.abs(X) >= np.abs(X).max(axis=0) * (1 - 1e-9), axis=0)
        return X / X[idx, np.arange(X.shape[1])]
    first = X[0, :]
    tiny = np.abs(first) <= _FIRST_RTOL * np.abs(X).max(axis=0)
    if np.any(tiny):
        r = int(np.flatnonzero(tiny)[0])
        raise NormalizationError(
            f"normalize='first' needs a non-zero first component, but mode {r} has "
            f"X[0, {r}]={first[r]:.3g} (a node at the first DOF); use 'mass' or 'max'"
        )
    return X / first


def finish_shapes(X: np.ndarray, pc, M: np.ndarray, how: str) -> np.ndarray:
    """The shapes in the original coordinates: unit modal mass (to rounding: the eigensolvers
    leave n eps, up to eps cond(M) with a dense M; computed with the pencil's own product,
    O(n^2) for a band), the sign convention and the normalisation ``how``, in as few passes over
    the n x n array as these take (the row scaling 2**e is exact)."""
    mass = pc.modal_masses(X)
    X = X * np.ldexp(1.0, pc.e)[:, None]
    A = np.abs(X)
    i = np.argmax(A >= A.max(axis=0) * (1 - 1e-9), axis=0)
    X *= np.where(X[i, np.arange(X.shape[1])] < 0, -1.0, 1.0) / np.sqrt(mass)
    return X if how == "mass" else _scale(X, M, how, unit_mass=True)


def _m_orthonormal_columns(V: np.ndarray, pc, k: int) -> np.ndarray:
    """The k columns of V with the largest M-norm, in their order, M-orthonormalised by
    Cholesky (Gram-Schmidt order: column 1 keeps its direction).  Keeping the order matters:
    a rotated basis would mix a low mode with stiffer ones, and the rounding of the projected
    stiffness would then be that of the stiffer modes."""
    norms = np.sqrt(np.einsum("ir,ir->r", V, pc.M(V)))
    keep = np.sort(np.argsort(-norms, kind="stable")[:k])
    return _m_orthonormalize(V[:, keep] / norms[keep], pc.M)


def _unresolvable(r: int, lam_r: float, lam_max: float, est: float) -> ParameterError:
    return ParameterError(
        f"mode {r} is restrained (K is not zero on it) but its eigenvalue is below the "
        f"resolution of double precision (computed {lam_r:.3g} rad^2/s^2, estimated relative "
        f"error {est:.2g}, largest eigenvalue {lam_max:.3g}): a spring or joint many orders of "
        "magnitude softer or stiffer than the rest (model it as absent or as rigid instead), or "
        "a finite-element mesh so fine that its element stiffnesses (EI / h^3) dwarf the strain "
        "energy of this mode (use fewer elements)")


def _low_block(lam: np.ndarray, k0: int, lam_max: float) -> int:
    """Size of the block of lowest eigenvalues refined by Rayleigh-Ritz: those below
    _RITZ_BELOW of the largest, and at least the k0 rigid ones.

    The block's eigenvectors mix with each mode j outside it by at most eps lam_max / lam_j
    <= eps / _RITZ_BELOW (2e-8), so the Ritz value of a low mode is off by at most
    (eps lam_max)^2 / lam_j <= 5e-24 lam_max from that mixing; its own rounding is that of
    the quadratic forms (relative to the energies of the motion).
    """
    return max(k0, int(np.count_nonzero(lam <= _RITZ_BELOW * lam_max)))


def _inverse_iteration(pc, V: np.ndarray, sigma: float) -> np.ndarray:
    """One step V <- (K + sigma M)^-1 M V, solved by Cholesky on the unit-diagonal form.

    The eigensolver's low vectors are accurate only to eps lam_max / lam in norm; a static
    solve restores the equilibrium of every row (e.g. across a stiff joint, where that noise
    would cost spurious strain energy).  sigma is the first eigenvalue above the block, so
    K + sigma M is positive definite and span(V) is kept.  Measured on two beams joined by a
    rotational spring k (clamped-free): the error of omega_1^2 drops from 1.3e-3 to 4e-6
    (k = 1e11) and from 5e-2 to 2e-4 (k = 1e12).
    """
    if not sigma > 0:
        return V
    W = pc.solve_shifted(sigma, pc.M(V))
    return V if W is None else _m_orthonormal_columns(W, pc, V.shape[1])


def _refine(pc, lam, X, N, m, lam_max, vectors):
    """Rigid modes, refined low block and the rest M-orthogonal to them (module docstring).

    Returns ``lam, X, block_tol``: eigenvalues (rigid ones exactly 0), vectors (None when not
    asked for) and the cluster tolerance of the refined block.
    """
    from scipy.linalg import eigh

    n, k0, hi = pc.n, N.shape[1], lam.size
    block_tol = CLUSTER_EPS * EPS * lam_max
    # rigid part: the null space of K; elastic part of the low block: one static
    # inverse-iteration step, then Rayleigh-Ritz on its M-orthogonal complement to N
    Nm = _m_orthonormal_columns(N, pc, k0) if k0 else N
    lam_b, X_b = np.zeros(0), np.zeros((n, 0))
    if m > k0:
        Xm = X[:, :m] if vectors else pc.eig(m, True)[1]
        V = _inverse_iteration(pc, Xm, lam[m] if m < hi else 0.0)
        if k0:
            V = V - Nm @ (Nm.T @ pc.M(V))
        Vb = _m_orthonormal_columns(V, pc, m - k0)
        A, G = Vb.T @ pc.K(Vb), Vb.T @ pc.M(Vb)
        lam_b, Z = eigh(0.5 * (A + A.T), 0.5 * (G + G.T))
        X_b = Vb @ Z
        # rounding of each Rayleigh quotient: eps |x|^T |K| |x| (x M-normalised)
        d = np.einsum("ir,ir->r", np.abs(X_b), pc.absK(np.abs(X_b)))
        block_tol = CLUSTER_EPS * EPS * np.maximum(d[:-1], d[1:])
        # error estimate m eps / E of each refined eigenvalue (E = lam / d): a strain
        # energy within twice its rounding (the rigid test's limit) resolves nothing
        with np.errstate(divide="ignore"):
            est = np.where(lam_b > 0, pc.m_nz * EPS * d / np.where(lam_b > 0, lam_b, 1.0), np.inf)
        if np.any(est > 0.5):
            r = int(np.flatnonzero(est > 0.5)[0])
            raise _unresolvable(r + k0, np.ldexp(lam_b[r], pc.g), np.ldexp(lam_max, pc.g), est[r])
    Q = np.concatenate([Nm, X_b], axis=1)
    if vectors:
        # the other modes: M-orthogonal to the refined block (a change of the size of the
        # block's correction, <= eps / _RITZ_BELOW); the caller restores unit modal mass
        X = np.concatenate([Q, X[:, m:] - Q @ (Q.T @ pc.M(X[:, m:]))], axis=1)
    return np.concatenate([np.zeros(k0), lam_b, lam[m:]]), X, block_tol


def solve(pc, count: int | None, vectors: bool):
    """Eigenvalues (scaled, ascending, rigid ones exactly 0), M-orthogonal vectors in scaled
    coordinates (None if ``vectors`` is False; their modal masses are 1 to O(eps / _RITZ_BELOW)
    and are normalised by the caller), the number of rigid modes, the repeated clusters and the
    largest eigenvalue of the pencil ``pc``.

    ``count``: the lowest ``count`` modes only (None: all), extended to the end of a repeated
    eigenvalue that the count would cut (the rigid modes are one such eigenvalue).
    """
    n = pc.n
    N = pc.rigid()
    k0 = N.shape[1]
    hi = n if count is None else min(n, max(count, k0) + 1)
    if hi < n:
        # the refined block must be computed whole: size the subset on a count of it
        hi = min(n, max(hi, pc.count_below(_RITZ_BELOW * pc.lam_max()) + 2))
    while True:
        lam, X = pc.eig(hi, vectors)
        lam_max = pc.lam_max()
        m = _low_block(lam, k0, lam_max) if lam_max > 0 else n
        if hi < n and m >= hi:           # the refined block reaches past the computed modes
            hi = min(n, 2 * hi)
            continue
        if m:
            lam, X, block_tol = _refine(pc, lam, X, N, m, lam_max, vectors)
        else:
            block_tol = 0.0
        if np.any(lam[k0:] <= 0):
            r = int(np.flatnonzero(lam[k0:] <= 0)[0]) + k0
            raise _unresolvable(r, np.ldexp(lam[r], pc.g), np.ldexp(lam_max, pc.g), np.inf)
        # joined[i]: eigenvalue i repeats eigenvalue i - 1 (rigid ones all repeat each other)
        joined = np.zeros(hi, bool)
        joined[1:k0] = True
        for lo, top, tol in ((k0, m, block_tol), (m, hi, CLUSTER_EPS * EPS * lam_max)):
            if top - lo > 1:
                tol = np.broadcast_to(np.asarray(tol, float), (top - lo - 1,))
                joined[lo + 1:top] = np.diff(lam[lo:top]) <= tol
        # the end of the repeated eigenvalue that contains mode count - 1
        end = n if count is None else count + int(np.argmin(np.append(joined[count:], False)))
        if end >= hi and hi < n:        # it may go on past the computed modes
            hi = min(n, 2 * hi)
            continue
        break
    repeated = _repeated(joined, end)
    if vectors:
        X = X[:, :end]
        for g_ in repeated:
            X[:, g_] = _m_orthonormalize(X[:, g_], pc.M)
    return lam[:end], X, k0, repeated, lam_max


def singular_error(K: np.ndarray, rank: int) -> SingularStiffnessError:
    return SingularStiffnessError(
        f"K is singular (rank {rank} of {K.shape[0]}): the system is "
        "unrestrained and has a rigid-body mode, so K has no inverse and the dynamical matrix "
        "D = K^-1 M does not exist; solve the generalised problem K X = omega^2 M X with "
        "vk.modes(system) instead"
    )


def inverse(K: np.ndarray, n_rigid: int | None = None) -> np.ndarray:
    """K^-1 of a restrained K, through the Cholesky factor of its unit-diagonal form.

    The rigid-body test decides singularity (``n_rigid`` when the model knows it from its
    structure, else the scale-free test on K); a K that passes it but whose unit-diagonal
    form has no Cholesky factor is singular to working precision.
    """
    k0 = rigid_basis(K).shape[1] if n_rigid is None else n_rigid
    if k0:
        raise singular_error(K, K.shape[0] - k0)
    B, e = unit_diagonal(K)
    try:
        L = np.linalg.cholesky(B)
    except np.linalg.LinAlgError:
        raise SingularStiffnessError(
            "K is singular to working precision: no rigid-body mode, but its unit-diagonal form "
            "D^-1/2 K D^-1/2 has no Cholesky factor (a restraint near the rounding of the "
            "stiffness it is added to); K^-1 and D = K^-1 M cannot be computed, use "
            "vk.modes(system)") from None
    Linv = np.linalg.inv(L)
    return np.ldexp(Linv.T @ Linv, e[:, None] + e[None, :])


def solve_dynamical(pc, n_rigid: int | None):
    """The teaching route D X = lambda X, D = K^-1 M, on the dense scaled pencil ``pc``:
    eigenvalues, M-orthonormal vectors, 0 rigid modes, repeated clusters, largest eigenvalue."""
    n = pc.n
    mu, X = np.linalg.eig(inverse(pc.Ks, n_rigid) @ pc.Ms)
    mu, X = mu.real, X.real   # D is similar to a symmetric matrix: real spectrum
    order = np.argsort(-mu)
    lam, X = 1.0 / mu[order], X[:, order]
    if np.any(lam <= 0):
        r = int(np.flatnonzero(lam <= 0)[0])
        raise _unresolvable(r, np.ldexp(lam[r], pc.g), np.ldexp(lam[-1], pc.g), np.inf)
    repeated = _repeated(np.append(False, np.diff(lam) <= CLUSTER_EPS * EPS * lam[-1]), n)
    for g_ in repeated:
        X[:, g_] = _m_orthonormalize(X[:, g_], pc.Ms)
    if not repeated:
        X = _m_orthonormalize(X, pc.Ms)
    return lam, X, 0, repeated, float(lam[-1])
