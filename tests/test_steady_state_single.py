"""The cheap single-frequency path of ``harmonic_response`` gives what the general path gives.

* A Python-float ``Omega`` skips the array checks (finite, >= 0, real are decided by two
  comparisons); the result must equal, bitwise, that of the same frequency passed as a
  1-element array (the general path), for every storage (stacked, banded, dense), damped and
  undamped, unscaled and scaled (``Omega`` large enough that Z is solved divided by sig²).
  Reference: the general path itself, and an independent ``np.linalg.solve`` of
  K - Omega² M + i Omega C (tolerance 1e-10 relative: condition number of Z here < 1e4 times
  eps, 10x headroom over the spread between BLAS thread settings, measured ~1e-14).
* Bad Python floats (negative, NaN, infinite) take the general path and get its errors.
* ``_dynamic_stiffness._stack`` writes Z's real and imaginary parts in place; they must equal
  K/sig² - (W/sig)² M and (W/sig) C/sig formed plainly (bitwise: the same operations).
"""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import _dynamic_stiffness as ds
from vibkit.errors import NotFiniteError, ParameterError


def _dense(n, damped=True):
    rng = np.random.default_rng(5)
    A, B, D = (rng.standard_normal((n, n)) for _ in range(3))
    C = 0.01 * D @ D.T if damped else np.zeros((n, n))
    return vk.System(A @ A.T + n * np.eye(n), B @ B.T + n * np.eye(n), C)


def _chain(n, damped=True):
    rng = np.random.default_rng(6)
    s = vk.chain(rng.uniform(1.0, 2.0, n), rng.uniform(1e3, 2e3, n))
    return vk.rayleigh(s, 0.01, 1e-4) if damped else s


SYSTEMS = {"stacked dense 6": lambda: _dense(6), "dense 40": lambda: _dense(40),
           "dense 40 undamped": lambda: _dense(40, False), "chain 100": lambda: _chain(100),
           "chain 100 undamped": lambda: _chain(100, False)}


@pytest.mark.parametrize("name", sorted(SYSTEMS))
@pytest.mark.parametrize("Omega", [0.37, 7.3, 3e150])
def test_python_float_equals_array_path(name, Omega):
    s = SYSTEMS[name]()
    F = np.linspace(1.0, 2.0, s.n)
    fast = vk.harmonic_response(s, F, Omega)
    general = vk.harmonic_response(s, F, np.array([Omega]))[:, 0]
    assert fast.shape == (s.n,)
    np.testing.assert_array_equal(fast, general)            # the same numbers
    if Omega < 1e100:                                       # independent solve (see docstring)
        ref = np.linalg.solve(s.K - Omega**2 * s.M + 1j * Omega * s.C, F)
        assert np.max(np.abs(fast - ref)) <= 1e-10 * np.max(np.abs(ref))
    else:                                                   # X -> -M^-1 F / Omega^2
        ref = -np.linalg.solve(s.M, F) / Omega**2
        assert np.max(np.abs(fast - ref)) <= 1e-10 * np.max(np.abs(ref))


@pytest.mark.parametrize("Omega, error, text", [(-1.0, ParameterError, "Omega"),
                                                (float("nan"), NotFiniteError, "Omega must be finite"),
                                                (float("inf"), NotFiniteError, "Omega must be finite"),
                                                (-float("inf"), NotFiniteError, "Omega must be finite")])
def test_bad_python_floats_take_the_checks(Omega, error, text):
    s = _dense(40)
    with pytest.raises(error, match=text):
        vk.harmonic_response(s, np.ones(40), Omega)


def test_resonance_still_refused_for_a_python_float():
    s = _chain(30, damped=False)
    w = float(vk.modes(s).omega[3])
    with pytest.raises(ParameterError, match="resonance|singular"):
        vk.harmonic_response(s, np.ones(30), w)


@pytest.mark.parametrize("damped", [True, False])
@pytest.mark.parametrize("W", [[0.5, 7.3], [3e150, 1e200]])
def test_stack_in_place_equals_plain_formula(damped, W):
    s = _dense(30, damped)
    p = ds.Pencil(s)
    W = np.array(W)
    sig = ds.scale(W)
    pe = np.frexp(sig)[1] - 1
    ws = W / sig
    A, Z = ds._stack(p, pe, ws, slice(None))
    f = np.ldexp(1.0, -pe)[:, None, None]
    Kf = (s.K[None] * f) * f
    real = Kf - (ws * ws)[:, None, None] * s.M[None]
    np.testing.assert_array_equal(A, real)
    if damped:
        np.testing.assert_array_equal(Z.real, real)
        np.testing.assert_array_equal(Z.imag, s.C[None] * (ws[:, None, None] * f))
        A2, Z2 = ds._stack(p, pe, ws, slice(None), real=False)
        assert A2 is None
        np.testing.assert_array_equal(Z2, Z)
    else:
        assert Z is None
