"""Stability of the free motion ``M x'' + K x = 0`` from the definiteness of K.

With M positive definite, each eigenvalue lambda of ``K x = lambda M x`` gives a motion
``x(t) = X q(t)`` with ``q'' + lambda q = 0``:

* lambda > 0: an oscillation at omega = sqrt(lambda) (bounded);
* lambda = 0: a rigid-body mode, q = a + b t (drifts at constant speed; neutrally stable);
* lambda < 0: divergence, q = a e^{sigma t} + b e^{-sigma t} with growth rate
  sigma = sqrt(-lambda) [1/s] (for example an inverted pendulum, or a spring that pushes).

By Sylvester's law of inertia the pencil (K, M) has as many negative (zero, positive)
eigenvalues as K itself, so the verdict is the definiteness of K: positive definite ->
``"stable"``; positive semidefinite and singular -> ``"rigid"``; indefinite (or negative
definite) -> ``"unstable"``.  A :class:`~vibkit.System` always has a semidefinite K (it
refuses others), so :func:`stability` also takes the bare matrices M and K.

The decisions are scale-free (CONTRIBUTING.md): semidefiniteness is the test that
:class:`~vibkit.System` applies (the unit-diagonal form, tolerance 16 n eps), the rigid-body
modes are those :func:`vibkit.modes` finds by structure (an exact cancellation of spring
forces), and the number of divergent modes is the number of eigenvalues of the
power-of-two scaled K below -16 n eps; none changes when M or K is multiplied by a power of
ten.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import readonly
from .errors import DefinitenessError, ParameterError

__all__ = ["Stability", "stability", "VERDICTS"]

VERDICTS = ("stable", "rigid", "unstable")


@dataclass(frozen=True, repr=False, eq=False)
class Stability:
    """What the definiteness of K says about the free motion of ``M x'' + K x = 0``.

    Attributes
    ----------
    verdict : {"stable", "rigid", "unstable"}
        K positive definite, positive semidefinite with rigid-body modes, or indefinite.
    eigenvalues : ndarray, shape (n,)
        lambda of K x = lambda M x, ascending [1/s²]: omega² for oscillating modes, exactly
        0.0 for rigid-body modes (as :func:`vibkit.modes`), -sigma² for divergent ones.
    n_rigid : int
        Number of rigid-body (zero-frequency) modes.
    growth_rates : ndarray, shape (n_unstable,)
        sigma = sqrt(-lambda) of the divergent modes [1/s], largest first (empty unless
        unstable).
    """

    verdict: str
    eigenvalues: np.ndarray
    n_rigid: int
    growth_rates: np.ndarray

    @property
    def n_unstable(self) -> int:
        """Number of divergent modes (negative eigenvalues of K)."""
        return self.growth_rates.size

    @property
    def is_stable(self) -> bool:
        """True only for a positive definite K (every free motion bounded)."""
        return self.verdict == "stable"

    def __str__(self) -> str:
        if self.verdict == "stable":
            return "stable: K is positive definite, every mode oscillates"
        if self.verdict == "rigid":
            return (f"rigid-body modes: K is positive semidefinite with {self.n_rigid} zero-frequency "
                    "mode(s) that drift at constant speed (neutrally stable)")
        rates = ", ".join(f"{s:.4g}" for s in self.growth_rates)
        return (f"unstable: K is indefinite, {self.n_unstable} divergent mode(s) growing like "
                f"e^(σt), σ = {rates} 1/s")

    __repr__ = __str__


def _matrices(M, K):
    from .system import System, _definiteness, _square, _symmetric

    if isinstance(M, System):
        if K is not None:
            raise ParameterError("K must be omitted when the first argument is a System (it has its own K)")
        return M.M, M.K
    if K is None:
        raise ParameterError("stability needs a System, or the matrices M and K")
    Mm = _symmetric("M", _square("M", M, None))
    _definiteness("M", Mm, strict=True)
    Km = _symmetric("K", _square("K", K, Mm.shape[0]))
    return Mm, Km


def _scaled(A: np.ndarray) -> tuple[np.ndarray, int]:
    """A / 2**E with max |A / 2**E| in [0.5, 1) (exact; E = 0 for a zero matrix)."""
    top = float(np.max(np.abs(A)))
    E = int(np.frexp(top)[1]) if top > 0 else 0
    return np.ldexp(A, -E), E


def stability(M, K=None) -> Stability:
    """Classify the free motion of ``M x'' + K x = 0`` by the definiteness of K.

    Parameters
    ----------
    M : array_like, shape (n, n), or vibkit.System
        Mass matrix, symmetric positive definite; or a System (then K is omitted).
    K : array_like, shape (n, n)
        Stiffness matrix, symmetric; any definiteness.

    Returns
    -------
    Stability

    Raises
    ------
    ShapeError, NotFiniteError, SymmetryError
        Bad matrices (messages name M or K).
    DefinitenessError
        M not positive definite.

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.stability([[1.0]], [[4.0]]))
    stable: K is positive definite, every mode oscillates
    >>> print(vk.stability(vk.freight_cars([1.0, 1.0], [2.0])).n_rigid)
    1
    >>> s = vk.stability(vk.freight_cars([1.0, 1.0], [2.0]).M, [[-1.0, 0.0], [0.0, 4.0]])
    >>> print(s.verdict, s.growth_rates)
    unstable [1.]
    """
    Mm, Km = _matrices(M, K)
    from .modal import _modes
    from .system import DEFINITE_NTOL, System, _definiteness

    try:
        _definiteness("K", Km, strict=False)
    except DefinitenessError:
        pass
    else:
        m = _modes(System(Mm, Km), shapes=False)
        n_rigid = int(np.count_nonzero(m.rigid))
        return Stability(verdict="rigid" if n_rigid else "stable", eigenvalues=readonly(m.omega**2),
                         n_rigid=n_rigid, growth_rates=readonly(np.zeros(0)))
    from scipy.linalg import eigh

    n = Km.shape[0]
    # inertia of K on its power-of-two scaled form: coordinates of any units weigh alike
    d = np.abs(np.diag(Km))
    rows = np.max(np.abs(Km), axis=1)
    size = np.where(d > 0, d, rows)
    e = np.where(size > 0, -(np.frexp(np.where(size > 0, size, 1.0))[1] // 2), 0)
    with np.errstate(over="ignore"):
        B = np.ldexp(Km, e[:, None] + e[None, :])
    B, _ = _scaled(B)
    beta = np.linalg.eigvalsh(B)
    tau = DEFINITE_NTOL * n
    n_neg = max(int(np.count_nonzero(beta < -tau)), 1)    # indefinite: at least one
    n_zero = int(np.count_nonzero(np.abs(beta) <= tau))
    Ks, EK = _scaled(Km)
    Ms, EM = _scaled(Mm)
    lam = np.ldexp(eigh(Ks, Ms, eigvals_only=True), EK - EM)
    sigma = np.sqrt(np.abs(lam[:n_neg]))
    return Stability(verdict="unstable", eigenvalues=readonly(lam), n_rigid=n_zero,
                     growth_rates=readonly(sigma))
