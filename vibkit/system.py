"""The :class:`System`: validated, immutable mass, damping and stiffness matrices.

Equations of motion (DOFs along axis 0)::

    M x'' + C x' + K x = f(t)

Conventions (CONTRIBUTING.md): SI units, angular frequency ``omega`` in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array, readonly
from .errors import DefinitenessError, ParameterError, ShapeError, SymmetryError

__all__ = ["System", "Coupling", "coupling", "SYMMETRY_RTOL"]

#: Relative tolerance of the symmetry test: ``|A - A.T| <= SYMMETRY_RTOL * max|A|``.
SYMMETRY_RTOL = 1e-9
#: Relative tolerance of the semidefiniteness test on eigenvalues (scale: largest |eigenvalue|).
_PSD_RTOL = 1e-10


def _square(name: str, value, n: int | None) -> np.ndarray:
    arr = finite_array(name, value)
    arr = np.atleast_2d(arr) if arr.ndim < 2 else arr
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ShapeError(f"{name} must be a square 2-D matrix; got shape {arr.shape}")
    if n is not None and arr.shape != (n, n):
        raise ShapeError(f"{name} must have shape ({n}, {n}) like M; got shape {arr.shape}")
    return arr


def _symmetric(name: str, A: np.ndarray) -> None:
    scale = float(np.max(np.abs(A))) if A.size else 0.0
    diff = np.abs(A - A.T)
    if scale and np.max(diff) > SYMMETRY_RTOL * scale:
        i, j = np.unravel_index(int(np.argmax(diff)), diff.shape)
        raise SymmetryError(
            f"{name} must be symmetric; {name}[{i}, {j}]={float(A[i, j])!r} but {name}[{j}, {i}]={float(A[j, i])!r}"
        )


def _eigen_extremes(A: np.ndarray) -> tuple[float, float]:
    w = np.linalg.eigvalsh(0.5 * (A + A.T))
    return float(w[0]), float(np.max(np.abs(w))) if w.size else 0.0


def _cholesky_ok(A: np.ndarray, shift: float) -> bool:
    """True if A + shift*I has a Cholesky factor (i.e. its smallest eigenvalue > -shift)."""
    try:
        np.linalg.cholesky(A + shift * np.eye(A.shape[0]))
    except np.linalg.LinAlgError:
        return False
    return True


def _positive_definite(name: str, A: np.ndarray) -> None:
    # fast path: a Cholesky factor of A - tol*||A|| I exists => smallest eigenvalue > tol*||A||
    scale = float(np.linalg.norm(A))
    if scale > 0 and _cholesky_ok(A, -_PSD_RTOL * scale):
        return
    lo, scale = _eigen_extremes(A)
    diag = np.diag(A)
    hint = ""
    if np.any(diag <= 0):
        i = int(np.flatnonzero(diag <= 0)[0])
        hint = f"; {name}[{i}, {i}]={float(diag[i])!r} (every mass or inertia must be > 0)"
    raise DefinitenessError(
        f"{name} must be positive definite; its smallest eigenvalue is {lo:.6g}{hint}"
    )


def _positive_semidefinite(name: str, A: np.ndarray) -> None:
    scale = float(np.linalg.norm(A))
    if scale == 0 or _cholesky_ok(A, _PSD_RTOL * scale):
        return
    lo, scale = _eigen_extremes(A)
    raise DefinitenessError(
        f"{name} must be positive semidefinite; its smallest eigenvalue is {lo:.6g} "
        f"(largest magnitude {scale:.6g})"
    )


@dataclass(frozen=True, eq=False, repr=False)
class System:
    """A linear MDOF system ``M x'' + C x' + K x = f``.

    Parameters
    ----------
    M : array_like, shape (n, n)
        Mass matrix [kg or kg m^2]; symmetric positive definite.
    K : array_like, shape (n, n)
        Stiffness matrix [N/m or N m/rad]; symmetric positive semidefinite (singular for an
        unrestrained system with rigid-body modes).
    C : array_like, shape (n, n), optional
        Viscous damping matrix [N s/m]; symmetric positive semidefinite.  ``None`` means
        undamped (stored as zeros).
    dofs : sequence of str, optional
        Names of the coordinates; default ``("x1", ..., "xn")``.

    Raises
    ------
    ShapeError, NotFiniteError, SymmetryError, DefinitenessError, ParameterError
        With a message naming the matrix and the offending entry.

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.System([[2.0, 0], [0, 1]], [[3.0, -1], [-1, 1]])
    >>> s.n, s.dofs, s.is_damped
    (2, ('x1', 'x2'), False)
    >>> print(round(s.potential_energy([1.0, 0.0]), 6))
    1.5
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray | None = None
    dofs: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        M = _square("M", self.M, None)
        n = M.shape[0]
        if n == 0:
            raise ShapeError("M must have at least one row; got shape (0, 0)")
        K = _square("K", self.K, n)
        C = np.zeros((n, n)) if self.C is None else _square("C", self.C, n)
        for name, A in (("M", M), ("K", K), ("C", C)):
            _symmetric(name, A)
        _positive_definite("M", M)
        _positive_semidefinite("K", K)
        if np.any(C):
            _positive_semidefinite("C", C)
        if self.dofs is None:
            dofs = tuple(f"x{i + 1}" for i in range(n))
        else:
            if isinstance(self.dofs, str):
                raise ParameterError(f"dofs must be a sequence of {n} names; got the string {self.dofs!r}")
            dofs = tuple(str(d) for d in self.dofs)
            if len(dofs) != n:
                raise ParameterError(f"dofs must have {n} names (one per row of M); got {len(dofs)}")
            if len(set(dofs)) != n:
                raise ParameterError(f"dofs must be distinct names; got {dofs}")
        # symmetrise exactly (the test above guarantees the change is at rounding level)
        object.__setattr__(self, "M", readonly(0.5 * (M + M.T)))
        object.__setattr__(self, "K", readonly(0.5 * (K + K.T)))
        object.__setattr__(self, "C", readonly(0.5 * (C + C.T)))
        object.__setattr__(self, "dofs", dofs)

    # -- basic properties -------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[0]

    @property
    def is_damped(self) -> bool:
        """True if C has any non-zero entry."""
        return bool(np.any(self.C))

    def with_damping(self, C) -> "System":
        """A new System with the same M, K, dofs and damping matrix ``C``."""
        return System(self.M, self.K, C, dofs=self.dofs)

    def undamped(self) -> "System":
        """A new System with C = 0."""
        return System(self.M, self.K, None, dofs=self.dofs)

    def index(self, dof) -> int:
        """Row index of a DOF given by name or integer."""
        if isinstance(dof, (int, np.integer)) and not isinstance(dof, bool):
            if not -self.n <= int(dof) < self.n:
                raise ParameterError(f"dof index must be in [0, {self.n}); got {dof}")
            return int(dof) % self.n
        if dof in self.dofs:
            return self.dofs.index(dof)
        raise ParameterError(f"dof must be an index or one of {self.dofs}; got {dof!r}")

    # -- energies ---------------------------------------------------------------------
    def _state(self, name: str, x) -> np.ndarray:
        arr = finite_array(name, x)
        if arr.ndim not in (1, 2) or arr.shape[0] != self.n:
            raise ShapeError(f"{name} must have shape ({self.n},) or ({self.n}, nt); got shape {arr.shape}")
        return arr

    def kinetic_energy(self, v):
        """T = ½ vᵀ M v [J]; ``v`` of shape (n,) or (n, nt) (one value per column)."""
        v = self._state("v", v)
        return 0.5 * np.sum(v * (self.M @ v), axis=0)[()]

    def potential_energy(self, x):
        """V = ½ xᵀ K x [J]; ``x`` of shape (n,) or (n, nt)."""
        x = self._state("x", x)
        return 0.5 * np.sum(x * (self.K @ x), axis=0)[()]

    def dissipation(self, v):
        """Rayleigh dissipation function R = ½ vᵀ C v [W]."""
        v = self._state("v", v)
        return 0.5 * np.sum(v * (self.C @ v), axis=0)[()]

    def __repr__(self) -> str:
        with np.printoptions(precision=4, suppress=True, linewidth=100):
            parts = [f"System(n={self.n}, dofs={self.dofs}, damped={self.is_damped})",
                     f"M =\n{self.M}", f"K =\n{self.K}"]
            if self.is_damped:
                parts.append(f"C =\n{self.C}")
        return "\n".join(parts)


@dataclass(frozen=True)
class Coupling:
    """Which matrices couple the coordinates (have non-zero off-diagonal entries).

    ``static`` (elastic): K is not diagonal.  ``inertia``: M is not diagonal.
    ``damping`` (velocity): C is not diagonal.  ``dynamic`` = inertia or damping, as in the
    lecture ("both mass and damping coupling are also known as dynamic coupling").
    """

    static: bool
    inertia: bool
    damping: bool

    @property
    def dynamic(self) -> bool:
        return self.inertia or self.damping

    def __str__(self) -> str:
        kinds = [k for k, v in (("static (elastic)", self.static), ("inertia (mass)", self.inertia),
                                ("damping (velocity)", self.damping)) if v]
        return "coupled: " + ", ".join(kinds) if kinds else "uncoupled"


def _offdiag(A: np.ndarray, rtol: float = 1e-12) -> bool:
    scale = float(np.max(np.abs(A))) if A.size else 0.0
    off = A - np.diag(np.diag(A))
    return bool(scale and np.max(np.abs(off)) > rtol * scale)


def coupling(system: System) -> Coupling:
    """Classify the coupling of a system (off-diagonal entries relative to the largest entry).

    Examples
    --------
    >>> import vibkit as vk
    >>> c = vk.coupling(vk.System([[1.0, 0], [0, 1]], [[2.0, -1], [-1, 1]]))
    >>> c.static, c.inertia, c.dynamic
    (True, False, False)
    """
    if not isinstance(system, System):
        raise ParameterError(f"system must be a vibkit System; got {type(system).__name__}")
    return Coupling(static=_offdiag(system.K), inertia=_offdiag(system.M), damping=_offdiag(system.C))
