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

from . import _eigensolve
from ._banded import DensePencil, pencil
from ._checks import finite_array, option, readonly
from ._eigensolve import CLUSTER_EPS, _scale
from .errors import ParameterError, ShapeError
from .system import System

__all__ = ["Modes", "Orthogonality", "modes", "orthogonality", "expand", "dynamical_matrix",
           "flexibility_matrix", "Expansion", "truncated_expansion", "NORMALIZATIONS", "CLUSTER_EPS"]

NORMALIZATIONS = ("mass", "first", "max")


def _check_system(system) -> System:
    if not isinstance(system, System):
        raise ParameterError(f"system must be a vibkit System; got {type(system).__name__}")
    return system


def _known_rigid(system: System):
    """The rigid-body motions a model knows from its structure (``system.rigid_motions``, an
    ``(n, k)`` array, e.g. a finite-element model of a chain: boundary conditions and supports
    in exact arithmetic), or None: then the scale-free test on K decides."""
    N = getattr(system, "rigid_motions", None)
    return None if N is None else np.asarray(N, float).reshape(system.n, -1)


@dataclass(frozen=True, repr=False, eq=False)
class Modes:
    """Natural frequencies and mode shapes of a :class:`~vibkit.System`.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Natural frequencies [rad/s], ascending; rigid-body modes are exactly 0.0.
    shapes : ndarray, shape (n_dofs, n)
        Mode shapes as columns, ``shapes[:, r]`` belongs to ``omega[r]``.  Not computed by
        ``vk.modes(system, shapes=False)`` (frequencies only): reading it then raises
        :class:`~vibkit.errors.ParameterError`; see :attr:`has_shapes`.
    rigid : ndarray of bool, shape (n,)
        True for rigid-body (zero-frequency) modes.
    system : System
        The system the modes belong to.
    normalization : {"mass", "first", "max"}
        How the columns are scaled.
    """

    omega: np.ndarray
    _shapes: np.ndarray | None
    rigid: np.ndarray
    system: System
    normalization: str = "mass"
    method: str = "eigh"
    clusters: tuple = field(default=())

    @property
    def shapes(self) -> np.ndarray:
        """Mode shapes as columns (see the class docstring)."""
        if self._shapes is None:
            raise ParameterError(
                "these modes have no shapes: vk.modes(system, shapes=False) computes the "
                "natural frequencies only; call vk.modes(system) for mode shapes")
        return self._shapes

    @property
    def has_shapes(self) -> bool:
        """False for frequencies only (``vk.modes(system, shapes=False)``)."""
        return self._shapes is not None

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
        X = _scale(self.shapes, self.system.M, how, unit_mass=how == self.normalization == "mass")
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
                 "  r   omega [rad/s]     f [Hz]  rigid" + ("  shape" if self.has_shapes else "")]
        with np.printoptions(precision=4, suppress=True, linewidth=120):
            for r in range(self.n):
                shape = f"  {np.round(self._shapes[:, r], 12) + 0.0}" if self.has_shapes else ""
                lines.append(f"{r:3d} {self.omega[r]:15.6g} {self.f_hz[r]:10.5g}  "
                             f"{'yes' if self.rigid[r] else 'no ':>5}{shape}")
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


def flexibility_matrix(system: System) -> np.ndarray:
    """The flexibility (influence-coefficient) matrix a = K⁻¹.

    Raises :class:`~vibkit.errors.SingularStiffnessError` for an unrestrained system (decided
    by the same structural rigid-body test as :func:`modes`).
    """
    system = _check_system(system)
    N = _known_rigid(system)
    return _eigensolve.inverse(system.K, None if N is None else N.shape[1])


def modes(system: System, *, n: int | None = None, normalize: str = "mass", method: str = "eigh",
          shapes: bool = True) -> Modes:
    """Solve the undamped eigenvalue problem of ``system`` (damping, if any, is ignored).

    Parameters
    ----------
    system : System
    n : int, optional
        Compute only the ``n`` lowest modes (1 <= n <= number of DOFs); default all.  A
        repeated eigenvalue is never cut: if the ``n``-th frequency is repeated (the rigid-body
        modes are one repeated eigenvalue 0), all its modes are returned, so ``len(result)``
        can exceed ``n``.  The frequencies, shapes and flags are those of the full solution.
    normalize : {"mass", "first", "max"}
        ``"mass"``: unit modal mass XᵀMX = I (default).  ``"first"``: first component 1, as
        in hand calculations.  ``"max"``: largest-magnitude component 1.
    method : {"eigh", "dynamical"}
        ``"eigh"``: generalised symmetric problem (:func:`scipy.linalg.eigh`, or its banded
        and tridiagonal counterparts, see Notes).  ``"dynamical"``: standard problem
        D X = lambda X with D = K⁻¹M (teaching route; refuses unrestrained systems with
        :class:`~vibkit.errors.SingularStiffnessError`).
    shapes : bool
        ``False``: natural frequencies only (no eigenvectors are computed, except those of the
        refined low modes, see Notes); the result's ``omega``, ``rigid`` and ``clusters`` are
        those of ``shapes=True``, reading ``.shapes`` raises ParameterError.  ``normalize``
        must then stay ``"mass"`` (there is nothing to scale).

    Returns
    -------
    Modes

    Raises
    ------
    SingularStiffnessError
        ``method="dynamical"`` on an unrestrained system.
    ParameterError
        ``n`` not an integer in [1, number of DOFs]; a natural frequency whose square is beyond
        the float range (omega > 1.3e154 rad/s), or a restrained mode whose eigenvalue is
        below the resolution of double precision (not positive after refinement, or
        estimated error m eps / E above 0.5: its strain energy within twice its rounding,
        the rigid test's own limit).

    Notes
    -----
    Sign convention: the largest-magnitude component of every mode is positive.  Rigid-body
    modes are the null space of K (a structural test, see the module docstring; a model that
    knows them from its structure, such as :func:`vibkit.fem.from_chain`, gives them as
    ``system.rigid_motions``), with omega = 0.0 exactly; modes below 1e-8 of the largest
    eigenvalue are refined (inverse iteration and Rayleigh-Ritz, error of order m eps / E,
    see the module docstring).  Repeated eigenvalues (equal within ``CLUSTER_EPS`` eps of
    the largest, the eigensolver's rounding) get an M-orthonormal basis.  The problem is
    solved after exact power-of-two scalings, so entries near the ends of the float range
    (1e-308, 1e308) neither overflow nor underflow.

    The solver follows the structure of M and K (exact zeros, see :mod:`vibkit._banded`):
    diagonal M with tridiagonal K (a lumped chain) is solved as the tridiagonal matrix
    M^-1/2 K M^-1/2 (LAPACK ``stevd``, or bisection and inverse iteration for ``n`` much
    smaller than the DOFs); banded K and M (finite elements) through the banded Cholesky
    factor of M; anything else with dense ``eigh``.  Every path runs the same rigid-mode,
    refinement and cluster rules.

    Examples
    --------
    >>> import vibkit as vk
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]), normalize="first")
    >>> print((m.omega**2).round(5))
    [0.19806 1.55496 3.24698]
    >>> print(m.shapes[:, 0].round(4))
    [1.     1.8019 2.247 ]
    >>> low = vk.modes(vk.chain([1.0] * 100, [1.0] * 100), n=2, shapes=False)
    >>> print(low.omega.round(5), low.has_shapes)      # 2 sin((2r - 1) pi / 402)
    [0.01563 0.04689] False
    """
    return _modes(system, n=n, normalize=normalize, method=method, shapes=shapes)


def _count(n, system: System) -> int | None:
    if n is None:
        return None
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)):
        raise ParameterError(f"n must be a positive integer number of modes (or None for all "
                             f"{system.n}); got {n!r}")
    if not 1 <= int(n) <= system.n:
        raise ParameterError(f"n must be between 1 and {system.n} (the number of modes of this "
                             f"{system.n}-DOF system); got {int(n)}")
    return int(n)


def _modes(system, *, n=None, normalize="mass", method="eigh", shapes=True, banded=True) -> Modes:
    """:func:`modes`; ``banded=False`` forces the dense solver (the reference of the tests)."""
    system = _check_system(system)
    option("normalize", normalize, NORMALIZATIONS)
    option("method", method, ("eigh", "dynamical"))
    count = _count(n, system)
    if not isinstance(shapes, (bool, np.bool_)):
        raise ParameterError(f"shapes must be True or False; got {shapes!r}")
    if not shapes and normalize != "mass":
        raise ParameterError(f"normalize={normalize!r} scales mode shapes, but shapes=False "
                             "computes none (frequencies only); leave normalize at 'mass'")
    known = _known_rigid(system)
    if method == "eigh":
        pc = pencil(system.M, system.K, banded=banded)
        pc.known_rigid = known
        lam, X, k0, repeated, lam_max = _eigensolve.solve(pc, count, bool(shapes))
    else:
        pc = DensePencil(system.M, system.K)
        lam, X, k0, repeated, lam_max = _eigensolve.solve_dynamical(
            pc, None if known is None else known.shape[1])
        end = lam.size if count is None else count
        lam, X = lam[:end], (X[:, :end] if shapes else None)
        repeated = tuple(g_ for g_ in repeated if g_[-1] < end)
    w_max = np.sqrt(lam_max) * 2.0 ** (pc.g // 2)
    if w_max > np.sqrt(np.finfo(float).max):
        raise ParameterError(
            f"the largest natural frequency {w_max:.3g} rad/s has omega^2 beyond "
            "the float range (1.8e308): choose units with smaller stiffness-to-mass ratios")
    omega = np.ldexp(np.sqrt(lam), pc.g // 2)
    rigid = np.arange(lam.size) < k0
    if shapes:
        X = readonly(_eigensolve.finish_shapes(X, pc, system.M, normalize))
    return Modes(readonly(omega), X, readonly(rigid), system, normalize, method, repeated)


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

