"""The modal assurance criterion (MAC) between two sets of mode shapes.

For vectors phi_i (columns of A) and psi_j (columns of B)::

    MAC_ij = |phi_iᴴ W psi_j|² / ((phi_iᴴ W phi_i) (psi_jᴴ W psi_j))

with W = I (the plain MAC, as used to compare measured with computed shapes) or W = M (the
mass-weighted MAC, where mass-orthogonal modes give exactly 0 off the diagonal).  It is the
squared cosine of the angle between the two vectors, so it lies in [0, 1] (to rounding), is 1
for parallel vectors and does not change when a vector is scaled by any non-zero number
(sign included).  Complex shapes use the conjugate transpose.
"""

from __future__ import annotations

import numpy as np

from ._checks import finite_array
from .errors import ParameterError, ShapeError

__all__ = ["mac"]


def _shapes(name: str, value) -> np.ndarray:
    """The columns of an (n, k) array, a 1-D vector (one column) or a :class:`vibkit.Modes`."""
    from .modal import Modes

    if isinstance(value, Modes):
        value = value.shapes
    arr = finite_array(name, value, dtype=complex)
    arr = arr[:, None] if arr.ndim == 1 else arr
    if arr.ndim != 2 or arr.size == 0:
        raise ShapeError(f"{name} must be an (n, k) array of mode shapes as columns (or a vibkit Modes); "
                         f"got shape {np.shape(value)}")
    top = np.max(np.abs(arr), axis=0)
    if np.any(top == 0):
        raise ParameterError(f"{name} must have no zero column (a zero vector has no direction); "
                             f"column {int(np.flatnonzero(top == 0)[0])} is zero")
    # exact power-of-two scaling of each column to max |entry| in [0.5, 1): no overflow or
    # underflow in the products below, and the MAC of the scaled vectors is the same
    arr = np.ldexp(arr.real, -np.frexp(top)[1]) + 1j * np.ldexp(arr.imag, -np.frexp(top)[1])
    return arr if np.any(arr.imag) else arr.real


def _weight(M, n: int) -> np.ndarray:
    from .system import System, _definiteness, _square, _symmetric

    if isinstance(M, System):
        M = M.M
    A = _square("M", M, None)
    if A.shape != (n, n):
        raise ShapeError(f"M must have shape ({n}, {n}) to match the mode shapes; got shape {A.shape}")
    A = _symmetric("M", A)
    _definiteness("M", A, strict=True)
    # the same exact scaling as the shapes (MAC is homogeneous of degree 0 in W)
    return np.ldexp(A, -int(np.frexp(np.max(np.abs(A)))[1]))


def mac(A, B=None, *, M=None) -> np.ndarray:
    """Modal assurance criterion between the columns of ``A`` and those of ``B``.

    Parameters
    ----------
    A : array_like, shape (n, p), or vibkit.Modes
        Mode shapes as columns (a 1-D array is one shape); real or complex.
    B : array_like, shape (n, q), or vibkit.Modes, optional
        The second set (default: ``A`` itself, the auto-MAC).
    M : array_like, shape (n, n), or vibkit.System, optional
        Mass matrix (symmetric positive definite) for the mass-weighted MAC; None: plain MAC.

    Returns
    -------
    ndarray, shape (p, q)
        ``MAC[i, j]`` compares ``A[:, i]`` with ``B[:, j]``; in [0, 1] to rounding.

    Raises
    ------
    ShapeError
        Not 2-D, empty, or the row counts (or M) do not match.
    ParameterError
        A zero column; an M that is not symmetric positive definite (DefinitenessError,
        SymmetryError).
    NotFiniteError
        NaN or infinity.

    Notes
    -----
    Each column is first scaled by a power of two (exact), so the MAC of vectors with entries
    near the float limits is computed without overflow.  Mass-normalised modes of a System
    give the identity for ``mac(modes, M=system)`` (X^T M X = I); the plain auto-MAC of the
    same modes has off-diagonal entries wherever M is not a multiple of I.

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.chain([1.0, 2.0], [3.0, 1.0])
    >>> m = vk.modes(s)
    >>> print(vk.mac(m, M=s).round(12))
    [[1. 0.]
     [0. 1.]]
    >>> print(vk.mac(m).round(4))
    [[1.     0.0172]
     [0.0172 1.    ]]
    >>> print(vk.mac([1.0, 1.0], [[-3.0, 1.0], [-3.0, 0.0]]).round(4))
    [[1.  0.5]]
    """
    X = _shapes("A", A)
    Y = X if B is None else _shapes("B", B)
    if Y.shape[0] != X.shape[0]:
        raise ShapeError(f"B must have {X.shape[0]} rows like A; got shape {Y.shape}")
    WY = Y if M is None else _weight(M, X.shape[0]) @ Y
    WX = X if M is None else (WY if B is None else _weight(M, X.shape[0]) @ X)
    cross = X.conj().T @ WY
    nx = np.sum(X.conj() * WX, axis=0).real
    ny = np.sum(Y.conj() * WY, axis=0).real
    return np.abs(cross) ** 2 / np.outer(nx, ny)
