"""Printing a number that is known only to within its rounding noise.

A computed number carries rounding noise: on another CPU, BLAS or thread count its last bits
differ.  A printed digit that is not well above that noise can change from machine to
machine (and then a stored notebook output no longer matches), and a value that *is* noise
(an orthogonality error of 1e-16) says nothing as digits.  :func:`format_bound` prints only
the digits that are at least ``margin`` times the noise, and a value below that resolution as
a bound: ``"< 1e-06"``.

>>> from vibkit import format_bound
>>> format_bound(1.039e-7, noise=5e-12)          # last digit 1e-9 >= 100 x noise
'1.04e-07'
>>> format_bound(1.039e-7, noise=5e-9)           # resolution 1e-6: the value is below it
'< 1e-06'
>>> format_bound(3.3739e-7, noise=8e-10)         # resolution 1e-7: one digit survives
'3e-07'
>>> format_bound(2.4e-16, noise=1e-15)           # rounding noise itself
'< 1e-13'
"""

from __future__ import annotations

import math
from numbers import Complex, Integral, Real

from .errors import NotFiniteError, ParameterError

__all__ = ["format_bound"]


def _real(name: str, value) -> float:
    """A finite real number (numpy scalars included); a complex value with a non-zero
    imaginary part, a bool, a string or an array is refused by name."""
    if isinstance(value, bool) or not isinstance(value, Complex):
        raise ParameterError(f"{name} must be a real number; got {value!r}")
    if not isinstance(value, Real):
        if value.imag != 0:
            raise ParameterError(f"{name} must be a real number; got the complex value {value!r}")
        value = value.real
    value = float(value)
    if not math.isfinite(value):
        raise NotFiniteError(f"{name} must be finite; got {value!r}")
    return value


def _exponent_ceil(x: float) -> int:
    """The smallest k with 10**k >= x (x > 0), exact at powers of ten (``1e-7`` gives -7)."""
    k = math.floor(math.log10(x))
    while 10.0**k < x * (1 - 1e-12):   # log10 may be one off either way near a power of ten
        k += 1
    while 10.0 ** (k - 1) >= x * (1 - 1e-12):
        k -= 1
    return k


def format_bound(value, noise, *, margin: float = 100.0, digits: int = 3) -> str:
    """Text for ``value`` whose rounding noise is about ``noise`` (absolute, same units).

    The resolution is ``P = 10**k``, the smallest power of ten at least ``margin * noise``.
    If ``value`` rounds to zero at that resolution (``|value| < P/2``) the text is the bound
    ``"< P"`` (for example ``"< 1e-06"``): what is known is only that ``|value| < P``.
    Otherwise ``value`` is rounded to a multiple of ``P`` (to at most ``digits`` significant
    digits) and printed in ``e`` notation: every printed digit is then at least ``margin``
    times the noise, so the text is the same on every machine unless the value lies within a
    few noise units of a rounding boundary (chance about ``noise / P``, at most ``1/margin``).

    Parameters
    ----------
    value : float
        The computed number (finite, real).
    noise : float
        Its rounding noise, absolute, >= 0: e.g. ``eps * lambda_max / lambda_k`` for the
        relative error of an eigenvalue ``lambda_k`` from a symmetric solver.  ``0`` means
        exact: ``value`` is printed to ``digits`` significant digits.
    margin : float
        Required ratio of the last printed digit to the noise (>= 1; default 100, the
        notebook policy in CONTRIBUTING.md).
    digits : int
        At most this many significant digits (>= 1; default 3).

    Returns
    -------
    str
        ``"< 1e-06"`` or a number such as ``"1.04e-07"``, ``"-3e-07"``, ``"2.51e-06"``.

    Raises
    ------
    NotFiniteError
        If ``value``, ``noise`` or ``margin`` is NaN or infinite.
    ParameterError
        If a value is not a real number, ``noise < 0``, ``margin < 1`` or ``digits < 1``.

    Examples
    --------
    >>> format_bound(0.0, noise=1e-16)
    '< 1e-14'
    >>> format_bound(-2.08e-6, noise=1.3e-10)        # resolution 1e-7: two digits
    '-2.1e-06'
    >>> format_bound(9.97e-7, noise=1e-10, digits=2)  # rounding carries into the next decade
    '1.0e-06'
    >>> format_bound(0.123456789, noise=0.0)
    '1.23e-01'
    >>> format_bound(1e-7, noise=1e-9)               # margin * noise is exactly 1e-7
    '1e-07'
    """
    value = _real("value", value)
    noise = _real("noise", noise)
    margin = _real("margin", margin)
    if noise < 0:
        raise ParameterError(f"noise must be >= 0 (an absolute rounding error); got {noise!r}")
    if margin < 1:
        raise ParameterError(f"margin must be >= 1 (last digit / noise); got {margin!r}")
    if isinstance(digits, bool) or not isinstance(digits, Integral) or digits < 1:
        raise ParameterError(f"digits must be an integer >= 1; got {digits!r}")
    digits = int(digits)
    k = _exponent_ceil(margin * noise) if noise > 0 else None
    if value == 0.0 or (k is not None and abs(value) < 0.5 * 10.0**k):
        if k is None:
            return "0"
        return f"< {10.0**k:.0e}"
    top = math.floor(math.log10(abs(value)))          # decade of the leading digit
    if k is None or top - k + 1 > digits:
        k = top - digits + 1
    q = round(value / 10.0**k)                        # integer number of units of 10**k
    n = len(str(abs(q)))                              # its significant digits (carry included)
    if n > digits:                                    # 9.97 -> 10.0: one unit coarser
        k += 1
        q = round(value / 10.0**k)
        n = len(str(abs(q)))
    return f"{q * 10.0**k:.{n - 1}e}"
