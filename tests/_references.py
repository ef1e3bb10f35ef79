"""Independent reference definitions shared by the plotting and widget tests."""

import re

import numpy as np


def contrast_ratio(c1, c2):
    """WCAG 2 contrast ratio (L1 + 0.05) / (L2 + 0.05) of two colours (definition)."""
    from matplotlib.colors import to_rgb

    def lum(c):
        c = np.array(to_rgb(c))
        lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
        return float(lin @ [0.2126, 0.7152, 0.0722])
    a, b = sorted((lum(c1), lum(c2)), reverse=True)
    return (a + 0.05) / (b + 0.05)


def assert_shows(text, value, *, decimals=None, significant=None, noise):
    """Assert that the printed number ``text`` is ``value`` rounded to ``decimals`` places
    (``"0.44"``) or to ``significant`` digits in e-notation (``"6.2e-04"``).

    Reference: rounding puts the printed number within half a unit of its last digit of the
    exact value; the computed value may differ from ``value`` by its error bound ``noise``, so
    the printed number must lie within half a unit + ``noise`` of ``value``.  The digits are
    not compared as a string: a value within ``noise`` of a rounding boundary may print either
    way on another machine, and both are right.
    """
    if (decimals is None) == (significant is None):
        raise TypeError("give exactly one of decimals, significant")
    if decimals is not None:
        assert re.fullmatch(rf"-?\d+\.\d{{{decimals}}}", text), f"{text!r} is not a number with {decimals} decimals"
        half = 0.5 * 10.0 ** -decimals
    else:
        m = re.fullmatch(r"-?\d\.(\d*)e([-+]\d+)", text)
        assert m and len(m.group(1)) == significant - 1, f"{text!r} is not a {significant}-digit e-number"
        half = 0.5 * 10.0 ** (int(m.group(2)) - significant + 1)
    # 4 eps |value|: the decimal text itself is converted to the nearest double
    tol = half + noise + 4 * np.finfo(float).eps * abs(value)
    assert abs(float(text) - value) <= tol, f"{text!r} is not {value!r} rounded (to within {tol:.3g})"
