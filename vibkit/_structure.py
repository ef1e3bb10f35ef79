"""Scale-free structural tests on symmetric matrices (internal).

Two tools shared by :mod:`vibkit.system` (definiteness) and :mod:`vibkit.modal` (rigid-body
modes, singular stiffness):

* :func:`unit_diagonal` rescales a matrix by powers of two to a unit-size diagonal.  The
  scaling is exact (no rounding) and overflow-free, and it removes the units of the
  coordinates: ``D A D`` for any positive diagonal ``D`` (a change of units of one
  coordinate) gives the same scaled matrix up to a power of two per coordinate.
* :func:`rigid_basis` finds the rigid-body modes of a stiffness matrix: the vectors x with
  K x = 0, decided by structure (an exact cancellation of spring forces), not by the size of
  an eigenvalue.

The rigid-body test
-------------------
A candidate x is a rigid-body motion when its strain energy vanishes at the rounding level of
the energy terms that cancel::

    |x^T K x|  <=  RIGID_TAU(K) * |x|^T |K| |x|,      RIGID_TAU = 2 m eps

(m: the largest number of non-zero entries in a row of K).  Both sides are unchanged when K
is multiplied by any number and when a coordinate changes units (x_i -> c x_i with
K -> D K D), so the verdict is scale-free.  The tolerance is the rounding bound of the test
itself: for an exact rigid motion of the *intended* structure, the stored K differs by the
rounding of its assembly, |dK| <= m u |K| (u = eps/2; each entry a sum of at most m
contributions), and evaluating x^T K x adds at most m u |x|^T |K| |x| (row sums of m terms;
the final dot product multiplies residuals that are themselves at rounding level).  That is
m eps to first order; RIGID_TAU leaves a factor 2.  The error of the computed candidate
enters only to second order, because the energy is stationary at a null vector.  Measured
with both BLAS thread settings (tests/test_modal_rigid.py): rigid motions of free-free
chains (spring spreads up to 1e12), freight cars, free-free FEM beams with up to 1000
elements and beams joined by rotational springs up to 1e14 N m/rad stay below 0.02
RIGID_TAU; the elastic side: a wall spring of 1e-10 on a unit chain gives 2e3 RIGID_TAU,
the first static mode of a 1000-element cantilever 1e2, a clamped beam with a 1e10 N m/rad
joint 8e3.

What the test can resolve is stated by the same inequality: a restraint whose strain energy
is below RIGID_TAU of the energy terms of the motion (for example a wall spring below ~1e-14
of the springs of a unit chain, which the stored diagonal ``k_wall + k`` hardly records) is
within the rounding of K, and the motion counts as rigid.

Candidates come from a Cholesky factorisation with diagonal pivoting of the unit-diagonal
form of K (LAPACK ``dpstrf``): the coordinates left when every remaining pivot (condensed
stiffness relative to its own diagonal) is below ``CANDIDATE_PIVOT`` give static modes
(unit displacement at one of them, static equilibrium everywhere else).  That threshold is
only a filter (a rigid motion has condensed stiffness at rounding level, 1e-8 leaves a
margin of 1e5 over the measured 1e-13 of a 2000-DOF free-free beam); the energy test above
decides.  A static mode that fails it is condensed away (its coordinate freed) and the test
repeated on the rest.
"""

from __future__ import annotations

import numpy as np

EPS = float(np.finfo(float).eps)
#: Candidate filter: a coordinate whose condensed stiffness relative to its own diagonal is
#: below this value is tested for a rigid-body motion (the energy test decides).
CANDIDATE_PIVOT = 1e-8


def pow2_exponents(d: np.ndarray) -> np.ndarray:
    """Integer exponents e with ``d * 4**e`` in [0.5, 2) for d > 0 (0 where d <= 0)."""
    e = np.zeros(d.shape, int)
    pos = d > 0
    e[pos] = -(np.frexp(d[pos])[1] // 2)
    return e


def unit_diagonal(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(B, e)`` with ``B = S A S``, ``S = diag(2**e)``: diagonal in [0.5, 2) where A_ii > 0.

    Exact (powers of two), and overflow-free for every positive semidefinite A, whose
    off-diagonal entries are bounded by sqrt(A_ii A_jj).  Rows with A_ii <= 0 are not scaled.
    """
    e = pow2_exponents(np.diag(A))
    with np.errstate(over="ignore"):   # only a matrix that is not semidefinite can overflow
        B = np.ldexp(A, e[:, None] + e[None, :])
    return B, e


def rigid_tau(K: np.ndarray) -> float:
    """RIGID_TAU(K) = 2 m eps, m = the largest number of non-zero entries in a row of K."""
    m = int(np.max(np.count_nonzero(K, axis=1))) if K.size else 1
    return 2 * max(m, 1) * EPS


def energy_ratio(K: np.ndarray, absK: np.ndarray, X: np.ndarray) -> np.ndarray:
    """|x^T K x| / (|x|^T |K| |x|) for every column x of X (0 for a zero denominator)."""
    num = np.abs(np.einsum("ir,ir->r", X, K @ X))
    den = np.einsum("ir,ir->r", np.abs(X), absK @ np.abs(X))
    return np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)


def _static_modes(Kf: np.ndarray):
    """Unit-diagonal form (B, e) of Kf and its candidate static modes Y (scaled coordinates)."""
    from scipy.linalg import solve_triangular
    from scipy.linalg.lapack import dpstrf

    B, e = unit_diagonal(Kf)
    c, piv, rank, _ = dpstrf(B, tol=CANDIDATE_PIVOT, lower=0)
    piv = piv - 1                                     # B[piv][:, piv] = R^T R, R upper
    kc = Kf.shape[0] - int(rank)
    Y = np.zeros((Kf.shape[0], kc))
    if kc:
        R11 = np.triu(c[:rank, :rank])
        head, tail = piv[:rank], piv[rank:]
        Y[tail] = np.eye(kc)
        if rank:
            Y[head] = -solve_triangular(R11, c[:rank, rank:])
            # one step of iterative refinement of the equilibrium rows
            r = B[head] @ Y
            Y[head] -= solve_triangular(R11, solve_triangular(R11, r, trans="T"))
    return B, e, Y


def candidates(K: np.ndarray) -> np.ndarray:
    """The static modes tested for rigidity (columns, unscaled; coordinates with K_ii > 0)."""
    idx = np.flatnonzero(np.diag(K) != 0)
    _, e, Y = _static_modes(K[np.ix_(idx, idx)])
    X = np.zeros((K.shape[0], Y.shape[1]))
    X[idx] = np.ldexp(Y, e[:, None])
    return X


def rigid_basis(K: np.ndarray, tau: float | None = None) -> np.ndarray:
    """Rigid-body modes of a symmetric positive semidefinite K: columns with K x = 0.

    Returns an (n, k) array (k = 0 for a restrained system), not normalised.  Coordinates
    without any stiffness (K_ii = 0, hence a zero row) give exact unit vectors.  ``tau``
    overrides RIGID_TAU(K) (the tests use it to show the margins of the verdict).
    """
    n = K.shape[0]
    out = [np.eye(n)[:, np.flatnonzero(np.diag(K) == 0)]]   # no stiffness at all: exactly rigid
    idx = np.flatnonzero(np.diag(K) != 0)
    if idx.size:
        Kf = K[np.ix_(idx, idx)]
        B, e, Y = _static_modes(Kf)
        if Y.shape[1]:
            Y = _condense(Kf, B, e, Y, rigid_tau(Kf) if tau is None else tau)
            X = np.zeros((n, Y.shape[1]))
            X[idx] = np.ldexp(Y, e[:, None])
            out.append(X)
    return np.concatenate(out, axis=1)


def _condense(K, B, e, Y, tau):
    """Keep the static modes whose energy passes the rigid test; free the worst until all do."""
    absK = np.abs(K)
    while Y.shape[1]:
        ratio = energy_ratio(K, absK, np.ldexp(Y, e[:, None]))
        j = int(np.argmax(ratio))
        if ratio[j] <= tau:
            break
        S = Y.T @ (B @ Y)                 # condensed stiffness of the static modes
        if S[j, j] > 0:                   # free coordinate j: the others stay in equilibrium
            Y = Y - np.outer(Y[:, j], S[j] / S[j, j])
        Y = np.delete(Y, j, axis=1)
    return Y
