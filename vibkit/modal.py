"""Natural frequencies and mode shapes: the undamped eigenvalue problem.

Generalised symmetric form (default)::

    K X = omega^2 M X,        X^T M X = I (unit modal mass),  X^T K X = diag(omega^2)

Teaching form through the dynamical matrix (flexibility form, needs K invertible)::

    D = K^-1 M,   D X = lambda X,   lambda = 1 / omega^2

Rigid-body modes (unrestrained systems, singular K) get ``omega == 0.0`` exactly and are
flagged in :attr:`Modes.rigid`.  A rigid-body mode is a property of the structure, a motion
x with K x = 0, not of an eigenvalue being small: it is decided on K alone by an exact
cancellation of the spring forces (strain energy at the rounding level of its terms, see
:mod:`vibkit._structure`), which no change of units or scale alters.  The rigid subspace is
then the null space of K, M-orthonormalised, and the elastic modes are M-orthogonal to it.
A restrained system whose lowest eigenvalues are tiny compared with the largest (a very soft
spring, a very stiff joint) keeps its computed frequencies, never 0.0.  The eigensolver alone
is good to eps lam_max absolutely (for two beams joined by a 1e10 N m/rad spring that is
1e3 times lambda_1), so the modes below 1e-8 lam_max are refined: one static
inverse-iteration step (a Cholesky solve, which keeps every row in equilibrium), then
Rayleigh-Ritz.  Their relative error is then of the order of m eps / E, E = x^T K x /
(|x|^T |K| |x|) (the rounding of the quadratic form; m non-zeros per row of K): measured
1.1e-7 for that joint (estimate 4.7e-5), 5e-10 for mode 1 of a 400-element free-free beam
(estimate 1.1e-6), at most twice the estimate in the cases tried (tests/test_modal_rigid.py).

Repeated eigenvalues: only eigenvalues equal within the rounding of the eigensolver
(``CLUSTER_EPS`` machine epsilons of the largest eigenvalue) form a repeated cluster whose
vectors may be rotated; distinct eigenvalues, however close, keep their own eigenvectors.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._checks import finite_array, option, readonly
from ._structure import EPS, rigid_basis, unit_diagonal
from .errors import NormalizationError, ParameterError, ShapeError, SingularStiffnessError
from .system import System

__all__ = ["Modes", "Orthogonality", "modes", "orthogonality", "expand", "dynamical_matrix",
           "flexibility_matrix", "Expansion", "truncated_expansion", "NORMALIZATIONS", "CLUSTER_EPS"]

NORMALIZATIONS = ("mass", "first", "max")
#: Eigenvalues closer than CLUSTER_EPS * eps * (largest eigenvalue) are one repeated eigenvalue:
#: the rounding of the symmetric eigensolver.  Measured gaps of exactly repeated eigenvalues
#: (random congruences with three repeats, n <= 200; two identical chains in rotated
#: coordinates; both BLAS thread settings): at most 15 eps; 256 leaves a factor 17.
CLUSTER_EPS = 256
#: Eigenvalues below this fraction of the largest are refined by Rayleigh-Ritz (where the
#: eigensolver's absolute error eps * largest eigenvalue exceeds ~1e-8 of the eigenvalue).
_RITZ_BELOW = 1e-8
_FIRST_RTOL = 1e-8


def _check_system(system) -> System:
    if not isinstance(system, System):
        raise ParameterError(f"system must be a vibkit System; got {type(system).__name__}")
    return system


def _clusters(lam: np.ndarray, tol) -> list[np.ndarray]:
    """Index groups of sorted eigenvalues whose neighbours differ by at most ``tol`` (a number,
    or one value per gap: ``tol[i]`` for the gap between ``lam[i]`` and ``lam[i + 1]``)."""
    tol = np.broadcast_to(np.asarray(tol, float), (max(lam.size - 1, 0),))
    groups, start = [], 0
    for i in range(1, lam.size + 1):
        if i == lam.size or lam[i] - lam[i - 1] > tol[i - 1]:
            groups.append(np.arange(start, i))
            start = i
    return groups


def _m_orthonormalize(X: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Re-orthonormalise the columns of X in the M inner product (Cholesky of XᵀMX)."""
    G = X.T @ M @ X
    L = np.linalg.cholesky(0.5 * (G + G.T))
    return np.linalg.solve(L, X.T).T


def _sign_fix(X: np.ndarray) -> np.ndarray:
    """Make the largest-magnitude component of each column positive (first one on ties)."""
    X = X.copy()
    for r in range(X.shape[1]):
        col = np.abs(X[:, r])
        i = int(np.flatnonzero(col >= col.max() * (1 - 1e-9))[0])
        if X[i, r] < 0:
            X[:, r] *= -1
    return X


def _scale(X: np.ndarray, M: np.ndarray, how: str) -> np.ndarray:
    X = _sign_fix(X)
    if how == "mass":
        return X / np.sqrt(np.sum(X * (M @ X), axis=0))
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


@dataclass(frozen=True, repr=False, eq=False)
class Modes:
    """Natural frequencies and mode shapes of a :class:`~vibkit.System`.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Natural frequencies [rad/s], ascending; rigid-body modes are exactly 0.0.
    shapes : ndarray, shape (n, n)
        Mode shapes as columns, ``shapes[:, r]`` belongs to ``omega[r]``.
    rigid : ndarray of bool, shape (n,)
        True for rigid-body (zero-frequency) modes.
    system : System
        The system the modes belong to.
    normalization : {"mass", "first", "max"}
        How the columns are scaled.
    """

    omega: np.ndarray
    shapes: np.ndarray
    rigid: np.ndarray
    system: System
    normalization: str = "mass"
    method: str = "eigh"
    clusters: tuple = field(default=())

    @property
    def n(self) -> int:
        """Number of modes."""
        return self.omega.size

    def __len__(self) -> int:
        return self.n

    @property
    def f_hz(self) -> np.ndarray:
        """Natural frequencies in hertz."""
        return self.omega / (2 * np.pi)

    @property
    def eigenvalues(self) -> np.ndarray:
        """omega^2 [rad^2/s^2]."""
        return self.omega**2

    @property
    def periods(self) -> np.ndarray:
        """Natural periods 2 pi / omega [s]; ``inf`` for rigid-body modes."""
        with np.errstate(divide="ignore"):
            return np.where(self.rigid, np.inf, 2 * np.pi / np.where(self.rigid, 1.0, self.omega))

    @property
    def modal_mass(self) -> np.ndarray:
        """Generalised masses diag(Xᵀ M X)."""
        X = self.shapes
        return np.sum(X * (self.system.M @ X), axis=0)

    @property
    def modal_stiffness(self) -> np.ndarray:
        """Generalised stiffnesses diag(Xᵀ K X) = omega^2 * modal mass."""
        X = self.shapes
        return np.sum(X * (self.system.K @ X), axis=0)

    @property
    def multiplicity(self) -> np.ndarray:
        """Multiplicity of each mode's eigenvalue (1 for distinct frequencies)."""
        out = np.ones(self.n, int)
        for g in self.clusters:
            out[g] = len(g)
        return out

    def normalize(self, how: str = "mass") -> "Modes":
        """A new :class:`Modes` scaled ``"mass"`` (XᵀMX = I), ``"first"`` or ``"max"``."""
        option("normalize", how, NORMALIZATIONS)
        X = _scale(self.shapes, self.system.M, how)
        return Modes(self.omega, readonly(X), self.rigid, self.system, how, self.method, self.clusters)

    def mode(self, r: int) -> np.ndarray:
        """Shape of mode ``r`` (a copy); ``r`` an integer in [-n, n), negative from the end."""
        if isinstance(r, (bool, np.bool_)) or not isinstance(r, (int, np.integer)):
            raise ParameterError(f"r must be an integer mode index in [-{self.n}, {self.n}); got {r!r}")
        if not -self.n <= int(r) < self.n:
            raise ParameterError(f"r must be in [-{self.n}, {self.n}) (there are {self.n} modes); got {int(r)}")
        return self.shapes[:, int(r)].copy()

    def plot(self, ax=None, **kwargs):
        """Plot the mode shapes (see :func:`vibkit.plotting.plot_modes`)."""
        from .plotting import plot_modes

        return plot_modes(self, ax=ax, **kwargs)

    def __repr__(self) -> str:
        lines = [f"Modes of a {self.system.n}-DOF system (normalization={self.normalization!r}, "
                 f"method={self.method!r})",
                 "  r   omega [rad/s]     f [Hz]  rigid  shape"]
        with np.printoptions(precision=4, suppress=True, linewidth=120):
            for r in range(self.n):
                lines.append(f"{r:3d} {self.omega[r]:15.6g} {self.f_hz[r]:10.5g}  "
                             f"{'yes' if self.rigid[r] else 'no ':>5}  {np.round(self.shapes[:, r], 12) + 0.0}")
        return "\n".join(lines)


def dynamical_matrix(system: System) -> np.ndarray:
    """The dynamical matrix D = K⁻¹ M (with D X = (1/omega²) X).

    Raises
    ------
    SingularStiffnessError
        If K is singular: an unrestrained system (free-free chain, freight cars) can move as a
        rigid body without deforming any spring, so K x = 0 has a non-zero solution, K has no
        inverse and omega = 0 would need lambda = 1/omega² = infinity.  Use
        ``vk.modes(system)`` (the generalised problem), which handles rigid-body modes.
    """
    return flexibility_matrix(_check_system(system)) @ system.M


def _singular(K: np.ndarray, rank: int) -> SingularStiffnessError:
    return SingularStiffnessError(
        f"K is singular (rank {rank} of {K.shape[0]}): the system is "
        "unrestrained and has a rigid-body mode, so K has no inverse and the dynamical matrix "
        "D = K^-1 M does not exist; solve the generalised problem K X = omega^2 M X with "
        "vk.modes(system) instead"
    )


def _inverse(K: np.ndarray) -> np.ndarray:
    """K^-1 of a restrained K, through the Cholesky factor of its unit-diagonal form.

    The rigid-body test (structural, scale-free) decides singularity; a K that passes it but
    whose unit-diagonal form has no Cholesky factor is singular to working precision.
    """
    N = rigid_basis(K)
    if N.shape[1]:
        raise _singular(K, K.shape[0] - N.shape[1])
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


def flexibility_matrix(system: System) -> np.ndarray:
    """The flexibility (influence-coefficient) matrix a = K⁻¹.

    Raises :class:`~vibkit.errors.SingularStiffnessError` for an unrestrained system (decided
    by the same structural rigid-body test as :func:`modes`).
    """
    return _inverse(_check_system(system).K)


def _scaled_pencil(M: np.ndarray, K: np.ndarray):
    """Power-of-two scalings ``Ms = S M S`` (unit-size diagonal) and ``Ks = 2**-g S K S``
    (largest entry below 1, g even).  Exact, overflow-free, and the eigenvectors of the
    original pencil are ``S Y``, its eigenvalues ``2**g`` times those of (Ks, Ms)."""
    Ms, e = unit_diagonal(M)
    E = e[:, None] + e[None, :]
    nz = K != 0
    g = int(np.max(np.frexp(K[nz])[1] + E[nz])) if np.any(nz) else 0
    g += g % 2
    return Ms, np.ldexp(K, E - g), e, g


def _m_orthonormal_columns(V: np.ndarray, M: np.ndarray, k: int) -> np.ndarray:
    """The k columns of V with the largest M-norm, in their order, M-orthonormalised by
    Cholesky (Gram-Schmidt order: column 1 keeps its direction).  Keeping the order matters:
    a rotated basis would mix a low mode with stiffer ones, and the rounding of the projected
    stiffness would then be that of the stiffer modes."""
    norms = np.sqrt(np.einsum("ir,ir->r", V, M @ V))
    keep = np.sort(np.argsort(-norms, kind="stable")[:k])
    return _m_orthonormalize(V[:, keep] / norms[keep], M)


def _unresolvable(r: int, lam_r: float, lam_max: float, est: float) -> ParameterError:
    return ParameterError(
        f"mode {r} is restrained (K is not zero on it) but its eigenvalue is below the "
        f"resolution of double precision (computed {lam_r:.3g} rad^2/s^2, estimated relative "
        f"error {est:.2g}, largest eigenvalue {lam_max:.3g}): a spring or joint many orders of "
        "magnitude softer or stiffer than the rest; model it as absent or as rigid instead")


def _low_block(lam: np.ndarray, k0: int) -> int:
    """Size of the block of lowest eigenvalues refined by Rayleigh-Ritz: those below
    _RITZ_BELOW of the largest, and at least the k0 rigid ones.

    The block's eigenvectors mix with each mode j outside it by at most eps lam_max / lam_j
    <= eps / _RITZ_BELOW (2e-8), so the Ritz value of a low mode is off by at most
    (eps lam_max)^2 / lam_j <= 5e-24 lam_max from that mixing; its own rounding is that of
    the quadratic forms (relative to the energies of the motion).
    """
    return max(k0, int(np.count_nonzero(lam <= _RITZ_BELOW * lam[-1])))


def _inverse_iteration(K: np.ndarray, M: np.ndarray, V: np.ndarray, sigma: float) -> np.ndarray:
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
    B, e = unit_diagonal(K + sigma * M)
    try:
        L = np.linalg.cholesky(B)
    except np.linalg.LinAlgError:
        return V
    from scipy.linalg import solve_triangular

    R = np.ldexp(M @ V, e[:, None])
    W = solve_triangular(L, solve_triangular(L, R, lower=True), lower=True, trans="T")
    return _m_orthonormal_columns(np.ldexp(W, e[:, None]), M, V.shape[1])


def modes(system: System, *, normalize: str = "mass", method: str = "eigh") -> Modes:
    """Solve the undamped eigenvalue problem of ``system`` (damping, if any, is ignored).

    Parameters
    ----------
    system : System
    normalize : {"mass", "first", "max"}
        ``"mass"``: unit modal mass XᵀMX = I (default).  ``"first"``: first component 1, as
        in hand calculations.  ``"max"``: largest-magnitude component 1.
    method : {"eigh", "dynamical"}
        ``"eigh"``: generalised symmetric problem with :func:`scipy.linalg.eigh`.
        ``"dynamical"``: standard problem D X = lambda X with D = K⁻¹M (teaching route;
        refuses unrestrained systems with :class:`~vibkit.errors.SingularStiffnessError`).

    Returns
    -------
    Modes

    Raises
    ------
    SingularStiffnessError
        ``method="dynamical"`` on an unrestrained system.
    ParameterError
        A natural frequency whose square is beyond the float range (omega > 1.3e154 rad/s),
        or a restrained mode whose eigenvalue is below the resolution of double precision
        (not positive after refinement, or estimated error m eps / E above 0.5: its strain
        energy within twice its rounding, the rigid test's own limit).

    Notes
    -----
    Sign convention: the largest-magnitude component of every mode is positive.  Rigid-body
    modes are the null space of K (a structural test, see the module docstring), with
    omega = 0.0 exactly; modes below 1e-8 of the largest eigenvalue are refined (inverse
    iteration and Rayleigh-Ritz, error of order m eps / E, see the module docstring).  Repeated eigenvalues (equal within ``CLUSTER_EPS`` eps of the
    largest, the eigensolver's rounding) get an M-orthonormal basis.  The problem is solved
    after exact power-of-two scalings, so entries near the ends of the float range (1e-308,
    1e308) neither overflow nor underflow.

    Examples
    --------
    >>> import vibkit as vk
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]), normalize="first")
    >>> print((m.omega**2).round(5))
    [0.19806 1.55496 3.24698]
    >>> print(m.shapes[:, 0].round(4))
    [1.     1.8019 2.247 ]
    """
    system = _check_system(system)
    option("normalize", normalize, NORMALIZATIONS)
    option("method", method, ("eigh", "dynamical"))
    n = system.n
    M, K, e, g = _scaled_pencil(system.M, system.K)
    if method == "eigh":
        from scipy.linalg import eigh

        lam, X = eigh(K, M)
        N = rigid_basis(K)
        k0 = N.shape[1]
        m = _low_block(lam, k0) if lam[-1] > 0 else n
        tols = [CLUSTER_EPS * EPS * lam[-1]] * 2
        if m:
            # rigid part: the null space of K; elastic part of the low block: one static
            # inverse-iteration step, then Rayleigh-Ritz on its M-orthogonal complement to N
            Nm = _m_orthonormal_columns(N, M, k0) if k0 else N
            V = _inverse_iteration(K, M, X[:, :m], lam[m] if m < n else 0.0)
            if k0:
                V = V - Nm @ (Nm.T @ (M @ V))
            lam_b, X_b = np.zeros(0), np.zeros((n, 0))
            if m > k0:
                Vb = _m_orthonormal_columns(V, M, m - k0)
                A, G = Vb.T @ K @ Vb, Vb.T @ M @ Vb
                lam_b, Z = eigh(0.5 * (A + A.T), 0.5 * (G + G.T))
                X_b = Vb @ Z
                # rounding of each Rayleigh quotient: eps |x|^T |K| |x| (x M-normalised)
                d = np.einsum("ir,ir->r", np.abs(X_b), np.abs(K) @ np.abs(X_b))
                tols[0] = CLUSTER_EPS * EPS * np.maximum(d[:-1], d[1:])
                # error estimate m eps / E of each refined eigenvalue (E = lam / d): a strain
                # energy within twice its rounding (the rigid test's limit) resolves nothing
                m_nz = int(np.max(np.count_nonzero(K, axis=1)))
                with np.errstate(divide="ignore"):
                    est = np.where(lam_b > 0, m_nz * EPS * d / np.where(lam_b > 0, lam_b, 1.0), np.inf)
                if np.any(est > 0.5):
                    r = int(np.flatnonzero(est > 0.5)[0])
                    raise _unresolvable(r + k0, np.ldexp(lam_b[r], g), np.ldexp(lam[-1], g), est[r])
            # the other modes: M-orthogonal to the refined block (a change of the size of the
            # block's correction, <= eps / _RITZ_BELOW), unit modal mass again
            Q = np.concatenate([Nm, X_b], axis=1)
            rest = X[:, m:] - Q @ (Q.T @ (M @ X[:, m:]))
            rest = rest / np.sqrt(np.einsum("ir,ir->r", rest, M @ rest))
            lam = np.concatenate([np.zeros(k0), lam_b, lam[m:]])
            X = np.concatenate([Q, rest], axis=1)
        blocks = [(k0, m, tols[0]), (m, n, tols[1])]
    else:
        mu, X = np.linalg.eig(_inverse(K) @ M)
        mu, X = mu.real, X.real   # D is similar to a symmetric matrix: real spectrum
        order = np.argsort(-mu)
        mu, X = mu[order], X[:, order]
        lam, k0 = 1.0 / mu, 0
        blocks = [(0, n, CLUSTER_EPS * EPS * lam[-1])]
    rigid = np.arange(n) < k0
    if np.any(lam[k0:] <= 0):
        r = int(np.flatnonzero(lam[k0:] <= 0)[0]) + k0
        raise _unresolvable(r, np.ldexp(lam[r], g), np.ldexp(lam[-1], g), np.inf)
    groups = [np.arange(k0)] if k0 else []
    for lo, hi, tol in blocks:
        groups += [g_ + lo for g_ in _clusters(lam[lo:hi], tol)]
    repeated = tuple(g_ for g_ in groups if len(g_) > 1)
    for g_ in repeated:
        X[:, g_] = _m_orthonormalize(X[:, g_], M)
    if method == "dynamical":
        X = _m_orthonormalize(X, M) if not repeated else X
    w = np.sqrt(lam)
    if w[-1] * 2.0 ** (g // 2) > np.sqrt(np.finfo(float).max):
        raise ParameterError(
            f"the largest natural frequency {w[-1] * 2.0 ** (g // 2):.3g} rad/s has omega^2 beyond "
            "the float range (1.8e308): choose units with smaller stiffness-to-mass ratios")
    omega = np.ldexp(w, g // 2)
    X = _scale(np.ldexp(X, e[:, None]), system.M, normalize)
    return Modes(readonly(omega), readonly(X), readonly(rigid), system, normalize, method, repeated)


@dataclass(frozen=True, repr=False, eq=False)
class Orthogonality:
    """Generalised mass and stiffness matrices of a set of mode shapes.

    Attributes
    ----------
    mass : ndarray
        Xᵀ M X (diagonal for true modes; identity with unit-modal-mass normalisation).
    stiffness : ndarray
        Xᵀ K X (diagonal, = diag(omega²) for mass-normalised modes).
    error : float
        Largest normalised off-diagonal entry: |A_ij| / sqrt(A_ii A_jj) of the mass matrix and
        |B_ij| / (sqrt(A_ii A_jj) max(omega²)) of the stiffness matrix.  ~1e-15 for exact modes.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    error: float
    mass_error: float
    stiffness_error: float

    def __repr__(self) -> str:
        with np.printoptions(precision=4, suppress=True, linewidth=100):
            return (f"Orthogonality(error={self.error:.3e})\nXᵀMX =\n{self.mass}\n"
                    f"XᵀKX =\n{self.stiffness}")


def orthogonality(modes_or_system, shapes=None) -> Orthogonality:
    """Check orthogonality of mode shapes with respect to M and K.

    ``orthogonality(m)`` checks a :class:`Modes`; ``orthogonality(system, X)`` checks any
    candidate vectors ``X`` (columns), e.g. to show what breaks with wrong shapes.

    Examples
    --------
    >>> import vibkit as vk
    >>> o = vk.orthogonality(vk.modes(vk.chain([1.0, 2.0], [3.0, 1.0])))
    >>> bool(o.error < 1e-12), o.mass.round(12).tolist()
    (True, [[1.0, 0.0], [0.0, 1.0]])
    """
    if isinstance(modes_or_system, Modes):
        if shapes is not None:
            raise ParameterError("shapes must be None when a Modes object is given")
        system, X = modes_or_system.system, modes_or_system.shapes
    else:
        system = _check_system(modes_or_system)
        if shapes is None:
            raise ParameterError("shapes must be given (columns of candidate mode shapes) with a System")
        X = finite_array("shapes", shapes)
        if X.ndim == 1:
            X = X[:, None]
        if X.ndim != 2 or X.shape[0] != system.n or X.shape[1] == 0:
            raise ShapeError(f"shapes must have shape ({system.n}, k) with k >= 1 columns; got shape {X.shape}")
    A = X.T @ system.M @ X
    B = X.T @ system.K @ X
    d = np.sqrt(np.abs(np.diag(A)))
    if np.any(d == 0):
        raise ParameterError("shapes must not contain a zero column")
    norm = np.outer(d, d)
    off = ~np.eye(A.shape[0], dtype=bool)
    mass_err = float(np.max(np.abs(A[off]) / norm[off])) if off.any() else 0.0
    lam_max = float(np.max(np.abs(np.diag(B)) / d**2))
    stiff_err = float(np.max(np.abs(B[off]) / (norm[off] * lam_max))) if off.any() and lam_max else 0.0
    return Orthogonality(A, B, max(mass_err, stiff_err), mass_err, stiff_err)


def expand(m: Modes, x, *, n_modes: int | None = None) -> np.ndarray:
    """Expansion theorem: coefficients c with ``x = m.shapes @ c``.

    c_r = X_rᵀ M x / (X_rᵀ M X_r), valid for any normalisation.  ``x`` may be a vector (n,)
    or a matrix (n, k) of vectors; ``n_modes`` keeps only the lowest modes (truncation).

    Examples
    --------
    >>> import vibkit as vk
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]), normalize="first")
    >>> c = vk.expand(m, [1.0, 0.0, 0.0])
    >>> print(c.round(4))
    [0.1076 0.5431 0.3493]
    """
    if not isinstance(m, Modes):
        raise ParameterError(f"m must be a Modes object (from vk.modes); got {type(m).__name__}")
    n = m.system.n
    x = finite_array("x", x)
    if x.ndim not in (1, 2) or x.shape[0] != n:
        raise ShapeError(f"x must have shape ({n},) or ({n}, k); got shape {x.shape}")
    X = m.shapes
    if n_modes is not None:
        from ._checks import positive_int

        X = X[:, : positive_int("n_modes", n_modes, maximum=n)]
    return (X.T @ (m.system.M @ x)) / np.sum(X * (m.system.M @ X), axis=0).reshape(
        (-1,) + (1,) * (x.ndim - 1))


@dataclass(frozen=True)
class Expansion:
    """A truncated normal-mode expansion x ≈ x_k = sum_{r < k} c_r X_r: all ``coefficients``
    c_r (``vk.expand``), the ``reconstruction`` x_k, its relative ``error``
    ||x - x_k||_M / ||x||_M (0 for x = 0) and ``n_modes`` = k."""

    coefficients: np.ndarray
    reconstruction: np.ndarray
    error: float
    n_modes: int


def truncated_expansion(modes, x, n_modes: int) -> Expansion:
    """Expansion theorem truncated to the lowest ``n_modes`` modes.

    Notes
    -----
    c_r = X_rᵀ M x / (X_rᵀ M X_r) (``vk.expand``), x_k = sum_{r < k} c_r X_r, and the error
    ||x - x_k||_M / ||x||_M with ||u||_M = sqrt(uᵀ M u), which is 0 up to rounding for k = n.

    Examples
    --------
    >>> import vibkit as vk
    >>> from vibkit.modal import truncated_expansion
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]))
    >>> print(round(truncated_expansion(m, [1.0, 0.0, 0.0], 1).error, 4))
    0.9447
    """
    from ._checks import positive_int

    c = expand(modes, x)
    k = positive_int("n_modes", n_modes, maximum=modes.n)
    x = np.asarray(x, float)
    xk = modes.shapes[:, :k] @ c[:k]
    M = modes.system.M
    r = x - xk
    nx = float(np.sqrt(x @ M @ x))
    err = float(np.sqrt(max(float(r @ M @ r), 0.0))) / nx if nx > 0 else 0.0
    return Expansion(c, xk, err, k)
