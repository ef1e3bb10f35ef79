"""The single-DOF oscillator under harmonic forcing: magnification factor and phase lag.

For ``m x'' + c x' + k x = F cos(Omega t)`` the steady state is ``x = X cos(Omega t - phi)``
with, in terms of the frequency ratio ``r = Omega / omega_n`` (``omega_n = sqrt(k / m)``) and
the damping ratio ``zeta = c / (2 sqrt(k m))``::

    |X| / X_st = 1 / sqrt((1 - r²)² + (2 zeta r)²)      (X_st = F / k, the static deflection)
    phi        = atan2(2 zeta r, 1 - r²)                 (phase lag, 0 .. pi)

The magnification has its maximum at ``r_peak = sqrt(1 - 2 zeta²)`` with height
``1 / (2 zeta sqrt(1 - zeta²))`` for ``0 < zeta < 1/sqrt(2)``; for ``zeta >= 1/sqrt(2)`` it
decreases from 1 at ``r = 0``.  The same numbers come from :func:`vibkit.harmonic_response`
of a one-mass :class:`~vibkit.System` (tests/test_sdof.py).
"""

from __future__ import annotations

import numpy as np

from ._checks import entry, finite_array
from .errors import ParameterError

__all__ = ["magnification", "phase_lag", "resonance_peak"]


def _nonnegative(name: str, value) -> np.ndarray:
    arr = finite_array(name, value)
    if np.any(arr < 0):
        raise ParameterError(f"{name} must be >= 0; {entry(name, arr, arr < 0)}")
    return arr


def _at(name: str, arr: np.ndarray, idx: tuple) -> str:
    """``entry`` of ``arr`` at the entry that index ``idx`` of a broadcast shape reads."""
    own = tuple(0 if n == 1 else i for n, i in zip(arr.shape, idx[len(idx) - arr.ndim:]))
    mask = np.zeros(arr.shape, bool)
    mask[own] = True
    return entry(name, arr, mask)


def _ratios(r, zeta) -> tuple[np.ndarray, np.ndarray]:
    """Checked, broadcast ``r`` and ``zeta``; refuses the undamped resonance r = 1, zeta = 0."""
    r0 = _nonnegative("r", r)
    z0 = _nonnegative("zeta", zeta)
    try:
        r, zeta = np.broadcast_arrays(r0, z0)
    except ValueError:
        raise ParameterError(f"r and zeta must broadcast to one shape; got shapes {r0.shape} and "
                             f"{z0.shape}") from None
    bad = (r == 1.0) & (zeta == 0.0)
    if np.any(bad):
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        raise ParameterError(
            "r = 1 with zeta = 0 is the undamped resonance: the amplitude grows without bound and "
            "there is no steady state (magnification and phase lag undefined); got "
            f"{_at('r', r0, idx)} with {_at('zeta', z0, idx)}")
    return r, zeta


def _denominator(r: np.ndarray, zeta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real and imaginary parts of 1 - r² + 2 i zeta r, with 1 - r² as (1 - r)(1 + r): no
    cancellation next to r = 1; beyond r ~ 1e154 it overflows to -inf (the amplitude is then
    below the smallest float anyway)."""
    with np.errstate(over="ignore"):
        return (1.0 - r) * (1.0 + r), 2.0 * zeta * r


def magnification(r, zeta):
    """Dynamic magnification factor ``|X| / X_st = 1 / sqrt((1 - r²)² + (2 zeta r)²)``.

    Parameters
    ----------
    r : float or array_like
        Frequency ratio Omega / omega_n >= 0.
    zeta : float or array_like
        Damping ratio c / (2 sqrt(k m)) >= 0 (0: undamped); broadcast against ``r``.

    Returns
    -------
    float or ndarray
        The amplitude over the static deflection F / k, of the broadcast shape.

    Raises
    ------
    ParameterError
        A negative ratio, shapes that do not broadcast, or r = 1 exactly with zeta = 0 (the
        undamped resonance has no steady state).
    ShapeError, NotFiniteError
        Text, None, NaN or infinity.

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.magnification([0.0, 1.0, 2.0], 0.1).round(6))
    [1.       5.       0.330409]
    >>> print(vk.magnification(2.0, [0.0, 0.5]).round(6))
    [0.333333 0.27735 ]
    """
    r, zeta = _ratios(r, zeta)
    re, im = _denominator(r, zeta)
    out = 1.0 / np.hypot(re, im)
    return out[()] if out.ndim == 0 else out


def phase_lag(r, zeta, *, deg: bool = False):
    """Phase lag ``phi = atan2(2 zeta r, 1 - r²)`` of the displacement behind the force.

    ``x = X_st * magnification(r, zeta) * cos(Omega t - phi)``: phi is 0 at r = 0, pi/2 at
    r = 1 for any zeta > 0, and tends to pi as r grows (exactly pi for zeta = 0 and r > 1: the
    mass moves against the force).

    Parameters
    ----------
    r, zeta : float or array_like
        As in :func:`magnification`.
    deg : bool
        Degrees instead of radians.

    Returns
    -------
    float or ndarray
        In [0, pi] (or [0, 180] degrees).

    Raises
    ------
    ParameterError, ShapeError, NotFiniteError
        As :func:`magnification`.

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.phase_lag([0.0, 1.0, 2.0], 0.1, deg=True).round(4))
    [  0.      90.     172.4054]
    >>> print(vk.phase_lag(3.0, 0.0, deg=True))
    180.0
    """
    if not isinstance(deg, (bool, np.bool_)):
        raise ParameterError(f"deg must be True or False; got {deg!r}")
    r, zeta = _ratios(r, zeta)
    re, im = _denominator(r, zeta)
    out = np.arctan2(im, re)
    out = np.degrees(out) if deg else out
    return out[()] if out.ndim == 0 else out


def resonance_peak(zeta) -> tuple:
    """Where the magnification is largest and how large: ``(r_peak, height)``.

    ``r_peak = sqrt(1 - 2 zeta²)`` and ``height = 1 / (2 zeta sqrt(1 - zeta²))`` for
    ``0 < zeta < 1/sqrt(2)`` (from d|X|/dr = 0); for ``zeta >= 1/sqrt(2)`` the magnification
    decreases from r = 0, so ``(0.0, 1.0)``.

    Parameters
    ----------
    zeta : float or array_like
        Damping ratio > 0 (the undamped peak is infinite at r = 1).

    Returns
    -------
    tuple of (float or ndarray, float or ndarray)

    Raises
    ------
    ParameterError
        zeta <= 0.

    Examples
    --------
    >>> import vibkit as vk
    >>> r_p, h = vk.resonance_peak(0.1)
    >>> print(round(float(r_p), 6), round(float(h), 6))
    0.989949 5.025189
    """
    z = _nonnegative("zeta", zeta)
    if np.any(z == 0):
        raise ParameterError("zeta must be > 0: an undamped oscillator has an infinite peak at r = 1; "
                             f"got {entry('zeta', z, z == 0)}")
    below = z < np.sqrt(0.5)
    zb = np.where(below, z, 0.5)
    r_p = np.where(below, np.sqrt((1.0 - np.sqrt(2.0) * zb) * (1.0 + np.sqrt(2.0) * zb)), 0.0)
    h = np.where(below, 1.0 / (2.0 * zb * np.sqrt((1.0 - zb) * (1.0 + zb))), 1.0)
    return (r_p[()], h[()]) if z.ndim == 0 else (r_p, h)
