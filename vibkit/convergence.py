"""Lumped models converging to continuous ones: n masses on a taut string, n masses on a
massless simply supported Euler-Bernoulli beam.

String (tension T [N], mass per length mu [kg/m], length L, fixed ends): n beads of mass
m = mu h at spacing h = L / (n + 1), each segment a transverse spring k = T / h, i.e.
``vk.chain([m] * n, [k] * (n + 1), left="fixed", right="fixed")``.  Closed forms, with
theta_j = j pi / (n + 1)::

    omega_j(n) = 2 sqrt(k / m) sin(theta_j / 2)            (lumped)
    omega_j    = (j pi / L) sqrt(T / mu)                   (continuous)
    omega_j(n) / omega_j - 1 = sin(theta_j / 2) / (theta_j / 2) - 1 = -theta_j² / 24 + O(theta⁴)

so the relative error falls like (n + 1)⁻² (slope -2 on a log-log plot) and is always
negative (the lumped string is too soft).  A uniform rod in axial vibration (EA, rho A) has
the same matrices and numbers.

Beam (bending stiffness EI [N m²], mass per length rho A [kg/m], simply supported, length L):
n masses m = rho A h at x_i = i h, h = L / (n + 1), on a massless beam whose flexibility is
the static deflection under a unit load (for x <= b, load at b:
``(L - b) x (L² - (L - b)² - x²) / (6 EI L)``).  Closed forms::

    omega_j(n)² = 12 EI (1 - cos theta_j)² / (m h³ (2 + cos theta_j))      (lumped)
    omega_j     = (j pi / L)² sqrt(EI / (rho A))                            (continuous)
    omega_j(n) / omega_j - 1 = -theta_j⁴ / 1440 + O(theta⁶)

(the theta² terms cancel), a slope of -4.  The lumped values are computed as the largest
eigenvalues of the dynamical matrix m F (the flexibility form of notebook 03), accurate to
rounding for the lowest modes at any n.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import positive_int, readonly, scalar
from .errors import ParameterError, ShapeError

__all__ = ["Convergence", "string_convergence", "beam_convergence", "beam_flexibility", "MAX_MASSES"]

#: Largest number of masses accepted (the beam's flexibility matrix is dense: O(n³) work).
MAX_MASSES = 4096


@dataclass(frozen=True, repr=False, eq=False)
class Convergence:
    """The first k natural frequencies of n-mass models for several n, beside the continuous ones.

    Attributes
    ----------
    model : {"string", "beam"}
    ns : ndarray of int, shape (p,)
        Numbers of masses.
    lumped : ndarray, shape (p, k)
        omega_j of the n-mass model [rad/s], computed with vibkit (row per n).
    closed_form : ndarray, shape (p, k)
        The same from the lumped closed form (module docstring).
    continuous : ndarray, shape (k,)
        omega_j of the continuous string or beam [rad/s].
    rate : int
        The order of convergence: relative error ~ C_j / (n + 1)**rate (2 string, 4 beam).
    leading : ndarray, shape (k,)
        C_j of the leading error term: -(j pi)² / 24 (string), -(j pi)⁴ / 1440 (beam).
    """

    model: str
    ns: np.ndarray
    lumped: np.ndarray
    closed_form: np.ndarray
    continuous: np.ndarray
    rate: int
    leading: np.ndarray

    @property
    def error(self) -> np.ndarray:
        """Relative error omega_j(n) / omega_j - 1, shape (p, k) (negative: too soft)."""
        return self.lumped / self.continuous - 1.0

    @property
    def predicted(self) -> np.ndarray:
        """The leading-order error C_j / (n + 1)**rate, shape (p, k)."""
        return self.leading[None, :] / (self.ns[:, None] + 1.0) ** self.rate

    def observed_rate(self) -> np.ndarray:
        """Least-squares slope of -log|error| against log(n + 1) per mode, shape (k,)."""
        if self.ns.size < 2:
            raise ParameterError("observed_rate needs at least two values of n")
        x = np.log(self.ns + 1.0)
        y = np.log(np.abs(self.error))
        return -np.polyfit(x, y, 1)[0]

    @property
    def k(self) -> int:
        return self.continuous.size

    def __repr__(self) -> str:
        return (f"Convergence(model={self.model!r}, ns={self.ns.tolist()}, k={self.k}, "
                f"rate={self.rate})")


def _ns(ns, k: int) -> np.ndarray:
    if isinstance(ns, (int, np.integer)) and not isinstance(ns, bool):
        ns = [ns]
    try:
        values = list(ns)
    except TypeError:
        raise ParameterError(f"ns must be a sequence of numbers of masses; got {ns!r}") from None
    if not values:
        raise ShapeError("ns must have at least one number of masses; got an empty sequence")
    out = [positive_int(f"ns[{i}]", v, maximum=MAX_MASSES) for i, v in enumerate(values)]
    for i, v in enumerate(out):
        if v < k:
            raise ParameterError(f"ns[{i}] must be >= k = {k} (an n-mass model has n modes); got {v}")
    return np.array(out, dtype=int)


def _result(model, ns, lumped, closed, cont, rate, leading) -> Convergence:
    return Convergence(model=model, ns=readonly(ns), lumped=readonly(np.array(lumped)),
                       closed_form=readonly(np.array(closed)), continuous=readonly(cont), rate=rate,
                       leading=readonly(leading))


def string_convergence(ns, k: int = 3, *, tension: float = 1.0, density: float = 1.0,
                       length: float = 1.0) -> Convergence:
    """The first ``k`` frequencies of n beads on a taut string, for each n in ``ns``, and of
    the continuous string (fixed ends; module docstring).

    Parameters
    ----------
    ns : int or sequence of int
        Numbers of beads, each >= k (at most :data:`MAX_MASSES`).
    k : int
        How many modes.
    tension, density, length : float
        T [N] > 0, mu [kg/m] > 0, L [m] > 0.

    Returns
    -------
    Convergence
        ``lumped`` from :func:`vibkit.modes` of :func:`vibkit.chain`; relative error
        -(j pi)² / (24 (n + 1)²) to leading order (rate 2).

    Examples
    --------
    >>> import vibkit as vk
    >>> c = vk.string_convergence([4, 8, 16], k=2)
    >>> print(c.error.round(6))
    [[-0.016368 -0.064511]
     [-0.005069 -0.020184]
     [-0.001422 -0.005682]]
    >>> print(c.observed_rate().round(2))
    [2.   1.99]
    """
    k = positive_int("k", k, maximum=MAX_MASSES)
    T = scalar("tension", tension, positive=True)
    mu = scalar("density", density, positive=True)
    L = scalar("length", length, positive=True)
    n_list = _ns(ns, k)
    from .builders import chain
    from .modal import modes

    j = np.arange(1, k + 1)
    lumped, closed = [], []
    for n in n_list:
        h = L / (n + 1)                                    # spacing
        m, kk = mu * h, T / h
        lumped.append(modes(chain([m] * n, [kk] * (n + 1), left="fixed", right="fixed"), n=k).omega)
        closed.append(2 * np.sqrt(kk / m) * np.sin(j * np.pi / (2 * (n + 1))))
    cont = j * np.pi / L * np.sqrt(T / mu)
    return _result("string", n_list, lumped, closed, cont, 2, -((j * np.pi) ** 2) / 24)


def beam_flexibility(n: int, *, EI: float = 1.0, length: float = 1.0) -> np.ndarray:
    """Flexibility matrix [m/N] of a simply supported beam at the points x_i = i L / (n + 1):
    F[i, j] = deflection at x_i under a unit load at x_j (symmetric, Maxwell-Betti).

    Examples
    --------
    >>> from vibkit.convergence import beam_flexibility
    >>> print(beam_flexibility(1, EI=1.0, length=2.0))    # L³ / (48 EI) at midspan
    [[0.16666667]]
    """
    n = positive_int("n", n, maximum=MAX_MASSES)
    EI = scalar("EI", EI, positive=True)
    L = scalar("length", length, positive=True)
    x = L * np.arange(1, n + 1) / (n + 1)
    lo = np.minimum.outer(x, x)
    hi = np.maximum.outer(x, x)
    return (L - hi) * lo * (L * L - (L - hi) ** 2 - lo * lo) / (6 * EI * L)


def beam_convergence(ns, k: int = 3, *, EI: float = 1.0, density: float = 1.0,
                     length: float = 1.0) -> Convergence:
    """The first ``k`` frequencies of n equal masses on a massless simply supported beam, for
    each n in ``ns``, and of the continuous Euler-Bernoulli beam (module docstring).

    Parameters
    ----------
    ns : int or sequence of int
        Numbers of masses, each >= k (at most :data:`MAX_MASSES`).
    k : int
    EI, density, length : float
        Bending stiffness [N m²] > 0, mass per length rho A [kg/m] > 0, span [m] > 0.

    Returns
    -------
    Convergence
        ``lumped`` from the eigenvalues of the dynamical matrix m F; relative error
        -(j pi)⁴ / (1440 (n + 1)⁴) to leading order (rate 4).

    Examples
    --------
    >>> import vibkit as vk
    >>> c = vk.beam_convergence([4, 8, 16], k=2)
    >>> for n, e in zip(c.ns, c.error):
    ...     print(n, [f"{v:.3e}" for v in e])
    4 ['-1.187e-04', '-2.473e-03']
    8 ['-1.061e-05', '-1.849e-04']
    16 ['-8.165e-07', '-1.338e-05']
    >>> print(c.observed_rate().round(2))
    [4.07 4.26]
    """
    k = positive_int("k", k, maximum=MAX_MASSES)
    EI = scalar("EI", EI, positive=True)
    rho = scalar("density", density, positive=True)
    L = scalar("length", length, positive=True)
    n_list = _ns(ns, k)
    j = np.arange(1, k + 1)
    lumped, closed = [], []
    for n in n_list:
        h = L / (n + 1)                                    # spacing
        m = rho * h
        # D = F M = m F: its largest eigenvalues 1 / omega² are the lowest modes, to rounding
        lam = np.linalg.eigvalsh(m * beam_flexibility(n, EI=EI, length=L))[::-1][:k]
        lumped.append(1.0 / np.sqrt(lam))
        th = j * np.pi / (n + 1)
        c = 2 * np.sin(th / 2) ** 2                        # 1 - cos theta without cancellation
        closed.append(np.sqrt(12 * EI / (m * h**3 * (3 - c))) * c)
    cont = (j * np.pi / L) ** 2 * np.sqrt(EI / rho)
    return _result("beam", n_list, lumped, closed, cont, 4, -((j * np.pi) ** 4) / 1440)
