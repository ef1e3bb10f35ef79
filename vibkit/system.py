"""The :class:`System`: validated, immutable mass, damping and stiffness matrices.

Equations of motion (DOFs along axis 0)::

    M x'' + C x' + K x = f(t)

Conventions (CONTRIBUTING.md): SI units, angular frequency ``omega`` in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array, readonly
from ._structure import EPS, unit_diagonal
from .errors import DefinitenessError, ParameterError, ShapeError, SymmetryError

__all__ = ["System", "Coupling", "coupling", "SYMMETRY_RTOL"]

#: Relative tolerance of the symmetry test, entry by entry:
#: ``|A_ij - A_ji| <= SYMMETRY_RTOL * max(|A_ij|, |A_ji|, sqrt(|A_ii A_jj|))``.
SYMMETRY_RTOL = 1e-9
#: Definiteness tolerance per row of the unit-diagonal form (times n, see ``_definiteness``).
DEFINITE_NTOL = 16 * EPS


def _square(name: str, value, n: int | None) -> np.ndarray:
    arr = finite_array(name, value)
    if arr.size == 0:
        raise ShapeError(f"{name} must be a non-empty square matrix; got shape {arr.shape}")
    arr = np.atleast_2d(arr) if arr.ndim < 2 else arr
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ShapeError(f"{name} must be a square 2-D matrix; got shape {arr.shape}")
    if n is not None and arr.shape != (n, n):
        raise ShapeError(f"{name} must have shape ({n}, {n}) like M; got shape {arr.shape}")
    return arr


def _pow2_exponent(A: np.ndarray) -> int:
    """E with max|A| < 2**E (0 for a zero matrix): A / 2**E is exact and has entries in (-1, 1)."""
    top = max(float(A.max()), -float(A.min())) if A.size else 0.0     # max |A|, no n x n temporary
    return int(np.frexp(top)[1]) if top > 0 else 0


def _band_width(*mats: np.ndarray) -> int | None:
    """The common half-bandwidth of the matrices' exact non-zero pattern where it is narrow
    (``8 b <= n``, n >= 64: finite elements numbered along a chain, lumped chains), else None.
    Only how the checks below are computed depends on it, never their verdict or result."""
    from ._banded import half_bandwidth

    n = mats[0].shape[0]
    if n < 64:
        return None
    b = 0
    for A in mats:
        bA = half_bandwidth(A, n // 8)
        if bA is None:
            return None
        b = max(b, bA)
    return b


def _symmetric(name: str, A: np.ndarray, band: int | None = None) -> np.ndarray:
    """Check symmetry entry by entry (scale-free) and return the exactly symmetric matrix;
    ``band``: A is zero outside that half-bandwidth (only its diagonals are compared)."""
    if band is not None:
        return _symmetric_band(name, A, band)
    As = np.ldexp(A, -_pow2_exponent(A))          # overflow-free differences
    d = np.sqrt(np.abs(np.diag(As)))
    scale = np.maximum(np.maximum(np.abs(As), np.abs(As.T)), np.outer(d, d))
    diff = np.abs(As - As.T)
    bad = diff > SYMMETRY_RTOL * scale
    if np.any(bad):
        i, j = (int(v) for v in np.argwhere(bad)[0])
        raise SymmetryError(
            f"{name} must be symmetric; {name}[{i}, {j}]={float(A[i, j])!r} but {name}[{j}, {i}]={float(A[j, i])!r}"
        )
    # the mean of each unequal pair (a change at rounding level); equal pairs stay exact
    return np.where(A == A.T, A, 0.5 * A + 0.5 * A.T)


def _symmetric_band(name: str, A: np.ndarray, b: int) -> np.ndarray:
    """:func:`_symmetric` on the diagonals ``-b .. b`` (the same test and the same result:
    outside the band both entries of a pair are zero)."""
    E = -_pow2_exponent(A)
    d = np.sqrt(np.abs(np.ldexp(np.diagonal(A), E)))
    out, bad = None, []
    for k in range(1, b + 1):
        up, lo = np.diagonal(A, k), np.diagonal(A, -k)
        if np.array_equal(up, lo):
            continue
        us, ls = np.ldexp(up, E), np.ldexp(lo, E)
        scale = np.maximum(np.maximum(np.abs(us), np.abs(ls)), d[:-k] * d[k:])
        i = np.flatnonzero(np.abs(us - ls) > SYMMETRY_RTOL * scale)
        if i.size:
            bad.append((int(i[0]), int(i[0]) + k))          # first in row-major order: i < j
            continue
        if out is None:
            out = A.copy()
        mean = np.where(up == lo, up, 0.5 * up + 0.5 * lo)
        r = np.arange(up.size)
        out[r, r + k] = out[r + k, r] = mean
    if bad:
        i, j = min(bad)
        raise SymmetryError(
            f"{name} must be symmetric; {name}[{i}, {j}]={float(A[i, j])!r} but {name}[{j}, {i}]={float(A[j, i])!r}"
        )
    return A if out is None else out


def _eigen_extremes(A: np.ndarray) -> tuple[float, float]:
    """Smallest and largest-magnitude eigenvalue, computed overflow-free (for messages)."""
    E = _pow2_exponent(A)
    w = np.linalg.eigvalsh(np.ldexp(A, -E))
    with np.errstate(over="ignore"):
        return float(np.ldexp(w[0], E)), float(np.ldexp(np.max(np.abs(w)), E))


def _definiteness(name: str, A: np.ndarray, *, strict: bool, band: int | None = None) -> None:
    """Positive (semi)definiteness, decided on the unit-diagonal form (scale-free).

    A positive diagonal is necessary for a positive definite matrix (a non-negative one for a
    semidefinite matrix, where a zero diagonal entry needs a zero row and column).  The rest
    is decided on ``B = S A S`` with ``S = diag(2**e)`` making the diagonal of B lie in
    [0.5, 2) (exact powers of two), which does not change when A is multiplied by a number or
    a coordinate changes units.  The eigenvalues of B lie in [0, 2n] for a semidefinite A and
    its entries are stored to rounding ``eps |B|``, so B is accepted as

    * positive definite when B - tau I has a Cholesky factor (smallest eigenvalue of B above
      tau), with tau = DEFINITE_NTOL * n = 16 n eps: positive definite by more than the
      rounding of its entries.  This is the stated limit for M: a mass matrix whose
      unit-diagonal form has condition number beyond ~1/(8 n eps) (4e12 for n = 3) is
      singular to working precision and refused;
    * positive semidefinite when B + tau I has one (no eigenvalue below -tau).
    """
    d = np.diag(A)
    kind = "definite" if strict else "semidefinite"
    bad = np.flatnonzero(d <= 0) if strict else np.flatnonzero(d < 0)
    if bad.size:
        i = int(bad[0])
        what = "every mass or inertia must be > 0" if name == "M" else "a diagonal entry must be >= 0"
        raise DefinitenessError(f"{name} must be positive {kind}; {name}[{i}, {i}]={float(d[i])!r} ({what})")
    zero = np.flatnonzero(d == 0)
    for i in zero:
        j = np.flatnonzero(A[i])
        if j.size:
            j = int(j[0])
            raise DefinitenessError(
                f"{name} must be positive semidefinite; {name}[{i}, {i}]=0.0 but {name}[{i}, {j}]="
                f"{float(A[i, j])!r} (a zero diagonal entry needs a zero row)")
    keep = np.flatnonzero(d > 0)
    if not keep.size:
        return
    tau = DEFINITE_NTOL * keep.size
    if band is not None and _band_cholesky(A, keep, band, -tau if strict else tau):
        return
    B, _ = unit_diagonal(A[np.ix_(keep, keep)])
    if band is None and np.all(np.isfinite(B)):
        try:
            np.linalg.cholesky(B + (-tau if strict else tau) * np.eye(keep.size))
            return
        except np.linalg.LinAlgError:
            pass
    bd = np.diag(B)
    with np.errstate(over="ignore", invalid="ignore"):
        minor = (B * B > np.outer(bd, bd) * (1 + 1e-12)) | ~np.isfinite(B)   # a 2x2 minor < 0
    witness = ""
    if np.any(minor):
        i, j = (int(keep[v]) for v in np.argwhere(minor)[0])
        witness = (f"; {name}[{i}, {j}]={float(A[i, j])!r} exceeds sqrt({name}[{i}, {i}] {name}[{j}, {j}])"
                   f"={float(np.sqrt(d[i]) * np.sqrt(d[j]))!r}")
    lo, hi = _eigen_extremes(A)
    blo = float(np.linalg.eigvalsh(B)[0]) if np.all(np.isfinite(B)) else -np.inf
    raise DefinitenessError(
        f"{name} must be positive {kind}; its smallest eigenvalue is {lo:.6g} (largest magnitude "
        f"{hi:.6g}), {blo:.3g} for its unit-diagonal form D^-1/2 {name} D^-1/2 (D = diag {name}), "
        f"{'not above' if strict else 'below'} the rounding tolerance "
        f"{'' if strict else '-'}{tau:.2g}{witness}"
    )


def _band_cholesky(A: np.ndarray, keep: np.ndarray, b: int, shift: float) -> bool:
    """Whether the unit-diagonal form of ``A[keep][:, keep]`` plus ``shift I`` has a Cholesky
    factor, computed on the band (LAPACK ``pbtrf``, ``O(n b^2)``; the dense test's ``potrf``
    is ``O(n^3)``: 2000 beam elements took 10 s)."""
    from scipy.linalg import LinAlgError, cholesky_banded

    from ._banded import _band_take, _band_unit_diagonal, upper_band

    ab = _band_take(upper_band(A, b), keep)
    with np.errstate(over="ignore"):
        B, _ = _band_unit_diagonal(ab)
    if not np.all(np.isfinite(B)):
        return False
    B[b] += shift
    try:
        cholesky_banded(B, lower=False, check_finite=False)
    except LinAlgError:
        return False
    return True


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
        With a message naming the matrix and the offending entry (a complex entry with a
        non-zero imaginary part is a ParameterError, never cut to its real part).

    Notes
    -----
    Every test is scale-free: multiplying a matrix by any number, or changing the units of a
    coordinate (``D A D`` with a positive diagonal ``D``), never changes the verdict.

    * Symmetry, entry by entry: ``|A_ij - A_ji| <= SYMMETRY_RTOL max(|A_ij|, |A_ji|,
      sqrt(|A_ii A_jj|))``; the stored matrix is exactly symmetric (each unequal pair
      replaced by its mean, computed without overflow).
    * Definiteness on the unit-diagonal form ``B = D^-1/2 A D^-1/2``, D = diag(A) (exact
      power-of-two scaling).  M needs a positive diagonal and B positive definite by more than
      16 n eps (the limit: a mass matrix whose B has condition number beyond ~1/(8 n eps),
      4e12 for n = 3, is singular to working precision).  K and C need a non-negative
      diagonal, a zero row wherever the diagonal is zero, and no eigenvalue of B below
      -16 n eps.  A large condition number of M itself (a heavy tip mass, masses of 1e6 and
      1e-6, rotation and translation DOFs in different units) is not a reason to refuse it.
    * Entries anywhere in the float range are stored exactly (1e308 stays 1e308).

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
        K = _square("K", self.K, n)
        C = np.zeros((n, n)) if self.C is None else _square("C", self.C, n)
        band = _band_width(M, K, C)
        M, K, C = (_symmetric(name, A, band) for name, A in (("M", M), ("K", K), ("C", C)))
        _definiteness("M", M, strict=True, band=band)
        _definiteness("K", K, strict=False, band=band)
        if np.any(C):
            _definiteness("C", C, strict=False, band=band)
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
        object.__setattr__(self, "M", readonly(M))
        object.__setattr__(self, "K", readonly(K))
        object.__setattr__(self, "C", readonly(C))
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
    """True if some |A_ij| (i != j) exceeds rtol * sqrt(A_ii A_jj) (scale-free; a zero diagonal
    entry of a semidefinite matrix has a zero row, so such rows never couple)."""
    d = np.sqrt(np.abs(np.diag(A)))
    off = np.abs(A - np.diag(np.diag(A)))
    return bool(np.any(off > rtol * np.outer(d, d)))


def coupling(system: System) -> Coupling:
    """Classify the coupling of a system.

    An off-diagonal entry couples coordinates i and j when |A_ij| > 1e-12 sqrt(A_ii A_jj): the
    coupling relative to the two diagonal entries it joins, which no choice of units changes
    (for a semidefinite matrix the ratio lies in [0, 1]).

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
