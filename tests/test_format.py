"""vibkit.format_bound: a number printed only to digits well above its rounding noise.

References: the contract itself, checked on the parsed text (the printed number is the value
rounded to its last printed place P, with P >= margin * noise and at most ``digits``
significant digits; a bound "< P" only when the value rounds to zero at P, P the smallest
power of ten >= margin * noise), hand-worked cases from the FEM tables of notebooks 09 and 10,
and invariance: the same text for any input within the noise of a value that is not near a
rounding boundary, and the same mantissa when value and noise are scaled by a power of ten.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import vibkit as vk
from vibkit.errors import NotFiniteError, ParameterError

NUMBER = re.compile(r"^(-?)(\d)(?:\.(\d+))?e([+-]\d+)$")


def _parse(text: str):
    """(value, place of the last digit, significant digits) of '-1.04e-07'."""
    m = NUMBER.match(text)
    assert m, text
    sign, lead, frac, exp = m.groups()
    frac = frac or ""
    place = 10.0 ** (int(exp) - len(frac))
    return float(text), place, 1 + len(frac)


finite = st.floats(min_value=-1e200, max_value=1e200, allow_nan=False, allow_infinity=False)
noises = st.floats(min_value=1e-200, max_value=1e100)


@given(value=finite, noise=noises, margin=st.sampled_from([1.0, 10.0, 100.0, 1000.0]),
       digits=st.integers(1, 6))
def test_contract_on_the_printed_text(value, noise, margin, digits):
    text = vk.format_bound(value, noise, margin=margin, digits=digits)
    k = math.ceil(math.log10(margin * noise) - 1e-12)      # smallest power of ten >= margin noise
    P = 10.0**k
    if text.startswith("< "):
        bound = float(text[2:])
        assert math.isclose(bound, P, rel_tol=1e-9) or math.isclose(bound, 10 * P, rel_tol=1e-9)
        assert abs(value) < 0.5 * bound * (1 + 1e-9)
    else:
        shown, place, n = _parse(text)
        assert n <= digits
        assert place >= P * (1 - 1e-9)                         # every digit >= margin x noise
        assert abs(shown - value) <= 0.5 * place * (1 + 1e-9)  # correctly rounded at its place
        assert abs(value) >= 0.5 * P * (1 - 1e-9)


@given(mantissa=st.integers(1, 999), frac=st.floats(0.05, 0.45), exp=st.integers(-150, 150),
       sign=st.sampled_from([1.0, -1.0]), jitter=st.floats(-1.0, 1.0))
def test_same_text_within_the_noise_away_from_rounding_boundaries(mantissa, frac, exp, sign, jitter):
    # noise = P / 100 with P = 10^exp, so the resolution (margin 100) is P; value = (mantissa +
    # frac) P lies at least 0.05 P = 5 noise units from the rounding boundaries (m +- 1/2) P,
    # so moving it by one noise unit must not change the text
    unit = 10.0**exp
    value = sign * (mantissa + frac) * unit
    noise = unit / 100
    assert vk.format_bound(value + jitter * noise, noise, digits=6) == vk.format_bound(value, noise, digits=6)


@pytest.mark.parametrize("shift", [-200, -30, -7, 0, 5, 100])
@pytest.mark.parametrize("value, noise", [(1.039e-7, 5e-9), (1.039e-7, 5e-12), (3.3739e-7, 8e-10),
                                          (-2.08e-6, 1.3e-10), (6.75e-9, 6.8e-8), (0.5, 0.0)])
def test_scale_free(value, noise, shift):
    """Scaling value and noise by 10^shift only shifts the printed exponent."""
    base = vk.format_bound(value, noise)
    scaled = vk.format_bound(value * 10.0**shift, noise * 10.0**shift)
    strip = lambda t: re.sub(r"e([+-]\d+)$", lambda m: f"e{int(m.group(1))}", t)   # noqa: E731
    b_m, b_e = strip(base).rsplit("e", 1)
    s_m, s_e = strip(scaled).rsplit("e", 1)
    assert b_m == s_m and int(s_e) == int(b_e) + shift, (base, scaled)


def test_fem_table_cases():
    """Notebook 10, 16 elements (eps lambda_max / lambda_k noise, margin 100, 2 digits):
    mode 1 1.039e-7 at noise 5e-9 is below the 1e-6 resolution; mode 2 3.37e-7 at 8e-10 keeps
    one digit; mode 3 5.45e-6 at 8e-11 keeps two."""
    assert vk.format_bound(1.0391e-07, 5.0e-9, digits=2) == "< 1e-06"
    assert vk.format_bound(3.3739e-07, 8.0e-10, digits=2) == "3e-07"
    assert vk.format_bound(5.4497e-06, 8.2e-11, digits=2) == "5.4e-06"
    assert vk.format_bound(1.7225e-03, 3.0e-13, digits=2) == "1.7e-03"


def test_exact_values_and_boundaries():
    assert vk.format_bound(0.0, 0.0) == "0"
    assert vk.format_bound(0.0, 1e-16) == "< 1e-14"
    assert vk.format_bound(1e-7, 1e-9) == "1e-07"           # margin * noise exactly 1e-7
    assert vk.format_bound(0.49e-7, 1e-9) == "< 1e-07"
    assert vk.format_bound(9.97e-7, 1e-10, digits=2) == "1.0e-06"   # carry into the next decade
    assert vk.format_bound(123.456, 0.0, digits=4) == "1.235e+02"
    assert vk.format_bound(np.float64(2.5e-3), np.float64(1e-9)) == "2.50e-03"
    assert vk.format_bound(np.complex128(2.5e-3 + 0j), 1e-9) == "2.50e-03"   # zero imaginary part
    assert vk.format_bound(7, 0.01, margin=1, digits=3) == "7.00e+00"


@pytest.mark.parametrize("kwargs, error, pattern", [
    ({"value": float("nan"), "noise": 1e-9}, NotFiniteError, "value must be finite; got nan"),
    ({"value": 1.0, "noise": float("inf")}, NotFiniteError, "noise must be finite"),
    ({"value": 1j, "noise": 1e-9}, ParameterError, "value must be a real number; got the complex value 1j"),
    ({"value": "1e-7", "noise": 1e-9}, ParameterError, "value must be a real number; got '1e-7'"),
    ({"value": True, "noise": 1e-9}, ParameterError, "value must be a real number; got True"),
    ({"value": np.array([1.0]), "noise": 1e-9}, ParameterError, r"value must be a real number; got array"),
    ({"value": 1.0, "noise": -1e-9}, ParameterError, "noise must be >= 0"),
    ({"value": 1.0, "noise": 1e-9, "margin": 0.5}, ParameterError, "margin must be >= 1"),
    ({"value": 1.0, "noise": 1e-9, "digits": 0}, ParameterError, "digits must be an integer >= 1; got 0"),
    ({"value": 1.0, "noise": 1e-9, "digits": 2.0}, ParameterError, "digits must be an integer >= 1; got 2.0"),
])
def test_bad_input_is_refused_by_name(kwargs, error, pattern):
    with pytest.raises(error, match=pattern):
        vk.format_bound(**kwargs)
