"""The lowest eigenpairs of a banded pencil without a dense matrix (internal, for
:class:`vibkit._banded.BandPencil`).

A finite-element pencil ``(K, M)`` of n DOFs in band storage (half-bandwidth b) has its k
lowest modes for ``O(n b^2 + n p^2)`` per step, where the dense standard form costs
``O(n^3)``:

* the largest eigenvalue by Lanczos (ARPACK, a fixed start vector) on ``U^-T K U^-1``
  (``M = U^T U``, the banded Cholesky factor), to ``LANCZOS_TOL`` relative (it sets
  tolerances only: the refined block and the cluster test of :mod:`vibkit._eigensolve`);
* block inverse iteration ``W <- (K + c M)^-1 M V`` on ``p`` vectors with Rayleigh-Ritz after
  every step, from a fixed pseudo-random start (the same result every run).  ``c = 0`` when
  K has a banded Cholesky factor, else the smallest ``c = 2^j m eps lambda_max`` that gives
  one (rigid-body modes).  A Ritz pair ``(theta, v)`` is converged when its residual
  ``|K v - theta M v|_{M^-1}`` is below ``RESIDUAL_EPS m eps lambda_max`` (the residual of a
  backward-stable dense solve; m the non-zeros per row of K), or has stopped decreasing
  for five steps below ``1e4`` times that;
* the count, by Sylvester's law of inertia: the number of negative pivots of the band
  ``L D L^T`` of ``K - sigma M`` (:func:`vibkit.mstmm.inertia.bordered_ldl`) at ``sigma``
  between the last wanted Ritz value and the next one.  Ritz values are upper bounds of the
  eigenvalues of their rank, so a count equal to the number of Ritz values below ``sigma``
  proves that none is missing.

Anything that does not verify -- a count that differs, Lanczos or the iteration not
converging, no clear gap after the wanted modes within ``p`` -- returns None, and the caller
uses its dense standard form (bisection on the tridiagonal reduction).
"""

from __future__ import annotations

import numpy as np

from ._structure import EPS

#: Relative accuracy asked of Lanczos for the largest eigenvalue (a tolerance scale only).
LANCZOS_TOL = 1e-10
#: Converged residual, in units of m eps lambda_max (a dense backward-stable solve leaves ~1).
RESIDUAL_EPS = 64
#: A gap after the wanted modes: neighbouring Ritz values differing by this fraction.
GAP = 1e-6
MAX_STEPS = 200


def lam_max(pc) -> float | None:
    """The largest eigenvalue of the banded pencil ``pc`` by Lanczos, or None."""
    from scipy.linalg.lapack import dtbtrs
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, LinearOperator, eigsh

    def op(x):
        y = dtbtrs(pc.U, np.asarray(x, float).reshape(-1, 1), uplo="U", trans="N")[0]
        return dtbtrs(pc.U, pc.K(y), uplo="U", trans="T")[0].ravel()

    A = LinearOperator((pc.n, pc.n), matvec=op, dtype=float)
    try:
        w = eigsh(A, k=1, which="LA", v0=np.ones(pc.n), tol=LANCZOS_TOL, ncv=min(pc.n, 24),
                  return_eigenvectors=False)
    except (ArpackNoConvergence, ArpackError):
        return None
    return float(w[0]) if w[0] > 0 else None


def _shifted_factor(pc, lam_top: float):
    """Banded Cholesky factor of the unit-diagonal form of ``K + c M`` and its ``c``, ``e``."""
    from scipy.linalg.lapack import dpbtrf

    from ._banded import _band_unit_diagonal

    for j in range(-1, 60):
        c = 0.0 if j < 0 else 2.0**j * pc.m_nz * EPS * lam_top
        B, e = _band_unit_diagonal(pc.kb + c * pc.mb)
        f, info = dpbtrf(B)
        if info == 0:
            return f, c, e
    return None


def _count_below(pc, sigma: float) -> int:
    """Eigenvalues below ``sigma``: negative pivots of ``L D L^T = K - sigma M`` (band)."""
    from .mstmm.inertia import bordered_ldl

    A = pc.kb - sigma * pc.mb
    b = A.shape[0] - 1
    Kb = np.zeros((1, pc.n, b + 1))
    for d in range(b + 1):                 # Kb[0, r, d] = A[r, r - d] = upper band[b - d, r]
        Kb[0, d:, d] = A[b - d, d:]
    return int(bordered_ldl(Kb, None, None, 0, np.ones(1))[0][0])


def _upper_sparse(ab: np.ndarray):
    """The upper triangular matrix of an upper band (LAPACK storage) as a CSR array."""
    from scipy.sparse import csr_array, dia_array

    b, n = ab.shape[0] - 1, ab.shape[1]
    data = np.zeros((b + 1, n))
    for i in range(b + 1):             # dia storage: data[k, j] = U[j - i, j] = ab[b - i, j]
        data[i, i:] = ab[b - i, i:]
    return csr_array(dia_array((data, np.arange(b + 1)), shape=(n, n)))


def lowest(pc, hi: int, lam_top: float):
    """The ``hi`` lowest eigenvalues and M-orthonormal eigenvectors of the banded pencil
    ``pc`` (scaled coordinates), or None if they cannot be verified (module docstring).

    The iteration works in the coordinates ``y = U x`` of the standard form, where an
    M-orthonormal basis is an orthonormal one: each step orthonormalises by Householder QR,
    which stays accurate while the columns converge towards the same eigenvectors.
    """
    from scipy.linalg import cho_solve_banded, eigh
    from scipy.linalg.lapack import dtbtrs

    n = pc.n
    p = min(n, max(2 * hi, hi + 8))
    got = _shifted_factor(pc, lam_top)
    if p <= hi or got is None:
        return None
    f, c, e = got
    U = _upper_sparse(pc.U)
    back = lambda Y: dtbtrs(pc.U, Y, uplo="U", trans="N")[0]                     # noqa: E731  U^-1 Y
    Minv = lambda R: cho_solve_banded((pc.U, False), R)                          # noqa: E731
    Y = np.linalg.qr(np.random.default_rng(0).standard_normal((n, p)))[0]
    tol = RESIDUAL_EPS * pc.m_nz * EPS * lam_top
    best = np.full(p, np.inf)
    stalled = np.zeros(p, int)
    for _ in range(MAX_STEPS):
        # W = (K + c M)^-1 M X with X = U^-1 Y, i.e. U W = U (K + c M)^-1 U^T Y
        W = np.ldexp(cho_solve_banded((f, False), np.ldexp(U.T @ Y, e[:, None])), e[:, None])
        Y = np.linalg.qr(U @ W)[0]
        X = back(Y)
        KX = pc.K(X)
        H = X.T @ KX
        theta, Z = eigh(0.5 * (H + H.T))
        X, KX, Y = X @ Z, KX @ Z, Y @ Z
        R = KX - pc.M(X) * theta
        res = np.sqrt(np.maximum(np.einsum("ir,ir->r", R, Minv(R)), 0.0))
        # stalled: no new low of the residual for a few steps (at its rounding floor)
        stalled = np.where(res < 0.9 * best, 0, stalled + 1)
        best = np.minimum(best, res)
        done = (res <= tol) | ((stalled >= 5) & (res <= 1e4 * tol))
        # the first gap at or after hi among converged Ritz values
        for j in range(hi, p - 1):
            if not done[:j + 1].all():
                break
            if theta[j] - theta[j - 1] > GAP * max(abs(theta[j]), tol):
                sigma = 0.5 * (theta[j - 1] + theta[j])
                if _count_below(pc, sigma) != j:
                    return None
                return theta[:hi], X[:, :hi]
    return None
