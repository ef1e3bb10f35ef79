r"""Characteristic functions of a chain: the naive determinant (for teaching) and a robust one.

The natural frequencies are the roots of the characteristic equation.  Three ways to look at it:

* :func:`naive_determinant` -- the textbook ``det U_all[B, A]`` (``U_all = U_n ... U_1``).
  Exact in exact arithmetic, but its entries grow like ``cosh(lambda)`` and the determinant
  is a difference of such products: it loses about ``2 lambda / ln 10`` digits (wrong by 1e-4
  at ``lambda = 30`` for a cantilever, noise beyond ~36).
* :func:`scan_sign_changes` -- the plain grid scan of a function for sign changes.  It misses
  a close pair between two samples and every root of even multiplicity, and it reports a
  pole (or rounding noise) as a root.  Kept for teaching: compare it with the count.
* :func:`characteristic` -- the determinant of the *multiple-shooting* system (states at
  every station, ``z_{k+1} - U_k z_k = 0`` plus the boundary rows), wavelength-scaled and
  LU-factorised with partial pivoting (every block O(1): no exponential growth, no poles,
  accurate near 1e-13 at any frequency), divided by an analytic envelope so it is O(1) and
  a function of ``omega`` alone.  The matrix itself is
  :class:`~vibkit.mstmm.scaled_shooting.ScaledShooting`.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])           # cantilever
>>> w = 1.875104068711961**2
>>> bool(np.sign(characteristic(c, w * 0.99)) != np.sign(characteristic(c, w * 1.01)))
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .base import frequencies
from .chain import check_chain
from .dofs import redundant_supports
from .scaled_shooting import ScaledShooting

__all__ = ["SignChanges", "characteristic", "naive_determinant", "scan_sign_changes"]


def naive_determinant(chain, omega) -> np.ndarray:
    """The plain characteristic determinant ``det U_all[B, A]`` at ``omega`` (vectorised).

    Parameters
    ----------
    chain : Chain
    omega : float or array_like
        Trial angular frequencies [rad/s], >= 0.

    Returns
    -------
    ndarray
        Same shape as ``omega`` (real for an undamped chain).

    Raises
    ------
    ModelError
        If the chain contains a Support (no plain transfer matrix exists).

    Notes
    -----
    ``U_all = U_n ... U_1``; ``A`` = state components unknown at the left end, ``B`` = those
    that vanish at the right end.  Teaching function: its rounding error grows like
    ``e^{2 lambda}`` -- compare with :func:`characteristic` and :func:`count_below`.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    >>> print(naive_determinant(c, [1.0, 2.0, 3.0]))
    [ 0.75  0.   -1.25]
    """
    chain = check_chain(chain)
    w = frequencies(omega)
    U = chain.transfer_matrix(w)
    A, B = chain.boundary_indices()
    sub = U[..., list(B), :][..., :, list(A)]
    return np.linalg.det(sub)


@dataclass(frozen=True, repr=False)
class SignChanges:
    """Result of :func:`scan_sign_changes`.

    Attributes
    ----------
    omega_grid : ndarray
        The trial frequencies [rad/s].
    values : ndarray
        The scanned function at each grid point.
    roots : ndarray
        One estimate (linear interpolation) per sign change found [rad/s].
    brackets : ndarray, shape (n, 2)
        The grid intervals in which the sign changed.
    """

    omega_grid: np.ndarray
    values: np.ndarray
    roots: np.ndarray
    brackets: np.ndarray

    def __len__(self) -> int:
        return self.roots.size

    def __repr__(self) -> str:
        with np.printoptions(precision=6, suppress=True):
            return f"SignChanges({self.roots.size} sign changes at omega ~ {self.roots})"


def scan_sign_changes(chain, omega_grid, *, function: str = "naive") -> SignChanges:
    """Plain grid scan for sign changes of a characteristic function (teaching).

    Parameters
    ----------
    chain : Chain
    omega_grid : array_like, 1-D, increasing
        Trial frequencies [rad/s].
    function : {"naive", "robust"}
        Scan :func:`naive_determinant` (default) or :func:`characteristic`.

    Returns
    -------
    SignChanges

    Notes
    -----
    Why this is not a root finder: two roots between neighbouring samples give no sign
    change, a root of even multiplicity never changes sign, a root exactly on a sample gives
    a zero (counted here) and, with the naive determinant, rounding noise at high ``lambda``
    produces sign changes where there is no root.  :func:`vibkit.mstmm.modes` brackets with
    the exact count instead.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    >>> r = scan_sign_changes(c, np.linspace(0.1, 100.0, 400))
    >>> print(len(r), int(tm.count_below(c, 100.0)))
    3 3
    """
    from .._checks import option

    chain = check_chain(chain)
    option("function", function, ("naive", "robust"))
    w = frequencies(omega_grid)
    if w.ndim != 1 or w.size < 2 or np.any(np.diff(w) <= 0):
        raise ParameterError(f"omega_grid must be a 1-D increasing array of >= 2 frequencies; "
                             f"got shape {w.shape}")
    f = naive_determinant(chain, w) if function == "naive" else characteristic(chain, w)
    sg = np.sign(f)
    roots, br = [], []
    for i in range(w.size - 1):
        if sg[i] == 0:
            roots.append(w[i])
            br.append((w[i], w[i]))
        elif sg[i] * sg[i + 1] < 0:
            t = f[i] / (f[i] - f[i + 1])
            roots.append(w[i] + t * (w[i + 1] - w[i]))
            br.append((w[i], w[i + 1]))
    if sg[-1] == 0:
        roots.append(w[-1])
        br.append((w[-1], w[-1]))
    return SignChanges(w, f, np.array(roots), np.array(br).reshape(-1, 2))


def characteristic(chain, omega) -> np.ndarray:
    r"""Well-scaled characteristic function: zero exactly at the natural frequencies.

    A function of ``omega`` alone: the value at one frequency does not depend on the other
    frequencies passed with it (vectorisation is only a speed-up).

    Parameters
    ----------
    chain : Chain
    omega : float or array_like
        Trial angular frequencies [rad/s], >= 0.

    Returns
    -------
    ndarray
        ``f(omega) = det A(omega) / G(omega)``, same shape as ``omega``, real, dimensionless.
        ``A`` is the wavelength-scaled multiple-shooting matrix (not row-equilibrated) and
        ``G > 0`` the analytic envelope below, so ``f`` has exactly the zeros and signs of
        ``det A`` (and of :func:`naive_determinant`, up to a fixed sign and a positive
        factor), is smooth, and stays O(1) over many decades of ``omega``: for a uniform
        cantilever ``f = (1 + cos lambda cosh lambda) / cosh lambda``, i.e. ``2`` at rest
        and ``~cos lambda`` at high frequency.

    Notes
    -----
    ``A z = 0`` collects the boundary rows and ``z_{k+1} - U_k z_k = 0`` for steps whose
    summed growth (the members' frequency parameters, plus that of the light point elements
    between them) is at most :data:`~vibkit.mstmm.scaled_shooting.GROUP_CAP`, states
    scaled field by field (:mod:`vibkit.mstmm.scaled_shooting`), e.g. bending
    ``[Y, Theta/beta, M/(EI beta^2), Q/(EI beta^3)]`` with the smooth wavelength
    ``beta = (rhoA omega^2 / EI + L_total^-4)^(1/4)`` (never the segment length).  Each
    entry is O(1) and the LU factorisation (rows equilibrated, the factors multiplied back
    exactly) uses partial pivoting, so the relative accuracy stays near 1e-13 at every
    frequency and the function has no poles.

    Eliminating the state of an interior station (a block ``[-U, I]`` with an identity) leaves
    the determinant unchanged and cancels that station's scaling, so ``det A`` does not
    depend on how members are cut; the cuts used at ``omega`` are those for the design
    frequency ``2^ceil(log2 omega)`` (a function of ``omega`` only, and ``>= omega``, so every
    step keeps ``lambda <= GROUP_CAP``).  The envelope

    .. math::  G(\omega) = \tfrac12 \cosh\Big(\sum_{\text{bending fields}} \lambda_j\Big)
               \prod_{\text{point elements}} \sqrt{1 + \lVert P_j - I\rVert_F^2}

    (``lambda_j = beta_j L_j``; ``P_j`` the transfer matrix of a spring, mass, rigid body
    ..., scaled by the fields of its nearest member) removes the exponential growth of the
    beam solutions and the polynomial growth of the point-element couplings; wave fields (rods, shafts, the axial
    part of a planar beam: oscillatory, no growth) need no factor.  Dampers ``c`` are ignored (natural frequencies of the undamped
    chain).

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    >>> print(characteristic(c, 2.0))
    0.0
    >>> b = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])           # cantilever, lambda = sqrt(omega)
    >>> lam = 2.0
    >>> print(round(float(characteristic(b, lam**2)), 12), round((1 + np.cos(lam) * np.cosh(lam)) / np.cosh(lam), 12))
    -0.150344607713 -0.150344607713
    >>> print(np.round(characteristic(b, [4.0, 1000.0]), 6), np.round(characteristic(b, 4.0), 6))
    [-0.150345  0.978683] -0.150345
    """
    chain = check_chain(chain)
    w = frequencies(omega)
    passive = redundant_supports(chain) if chain.supports else {}
    flat = w.ravel()
    out = np.zeros(flat.shape)
    if flat.size == 0:
        return out.reshape(w.shape)
    with np.errstate(divide="ignore"):
        design = np.where(flat > 0, 2.0 ** np.ceil(np.log2(np.where(flat > 0, flat, 1.0))), 0.0)
    groups = {}                                     # step structure -> (system, indices)
    for d in np.unique(design):
        sysm = ScaledShooting(chain, float(d), passive)
        key = tuple(tuple((j, x0, ell) for (j, x0, ell, _) in st) for st in sysm.steps)
        idx = np.flatnonzero(design == d)
        if key in groups:
            groups[key] = (groups[key][0], np.concatenate([groups[key][1], idx]))
        else:
            groups[key] = (sysm, idx)
    for sysm, idx in groups.values():
        wi = flat[idx]
        sg, logf = sysm.log_characteristic(wi)
        with np.errstate(over="ignore", under="ignore"):
            out[idx] = np.where(sg == 0, 0.0, sg * np.exp(np.where(sg == 0, 0.0, logf)))
    return out.reshape(w.shape)

