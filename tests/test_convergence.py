"""Lumped models converging to continuous ones (vibkit.convergence): the n-bead string and the
n-mass beam against their closed forms, the rates -2 and -4, and the plot."""

import numpy as np
import pytest
import sympy as sp

import vibkit as vk
from vibkit.convergence import MAX_MASSES, beam_flexibility
from vibkit.errors import ParameterError, ShapeError
from vibkit.plotting_frf import plot_convergence

EPS = np.finfo(float).eps
NS = [4, 8, 16, 32, 64, 128, 256]


def _series(expr, t, order):
    """Taylor coefficients of expr in t (sympy, exact) up to t**order."""
    s = sp.series(expr, t, 0, order + 1).removeO()
    return [float(s.coeff(t, p)) for p in range(order + 1)]


def test_string_lumped_equals_closed_form():
    """Reference: omega_j(n) = 2 sqrt(k/m) sin(j pi / (2(n+1))) for the uniform fixed-fixed
    chain.  Tolerance: an eigensolver's absolute error eps lam_max is eps lam_max / lam_1 ~
    0.4 eps (n + 1)² relative on lam_1, half that on omega; 2 eps (n + 1)² leaves 10x over
    that bound (measured 3e-13 at n = 256, 100x below it, both BLAS thread settings)."""
    c = vk.string_convergence(NS, k=4, tension=3.0, density=0.5, length=2.0)
    rel = np.abs(c.lumped / c.closed_form - 1)
    assert np.all(rel <= 2 * EPS * (c.ns[:, None] + 1.0) ** 2)
    np.testing.assert_allclose(c.continuous, np.arange(1, 5) * np.pi / 2.0 * np.sqrt(3.0 / 0.5), rtol=4 * EPS)
    assert np.all(c.error < 0)                     # the lumped string is too soft


def test_string_error_is_the_series_of_the_closed_form():
    """Reference: sympy's series of sin(t/2)/(t/2) - 1 = -t²/24 + t⁴/1920 - ...: the stated
    leading term -(j pi)²/24 / (n+1)², and the remainder below the next term t⁴/1920 (the
    series alternates with decreasing terms for t < pi)."""
    t = sp.symbols("t")
    coef = _series(sp.sin(t / 2) / (t / 2) - 1, t, 4)
    assert coef[2] == pytest.approx(-1 / 24, rel=1e-15) and coef[4] == pytest.approx(1 / 1920, rel=1e-15)
    c = vk.string_convergence(NS, k=3)
    np.testing.assert_allclose(c.leading, coef[2] * (np.arange(1, 4) * np.pi) ** 2, rtol=1e-15)
    theta = np.arange(1, 4)[None, :] * np.pi / (c.ns[:, None] + 1.0)
    remainder = np.abs(c.error - c.predicted)
    rounding = 2 * EPS * (c.ns[:, None] + 1.0) ** 2            # of the lumped values, as above
    assert np.all(remainder <= coef[4] * theta**4 + rounding)
    rate = c.observed_rate()
    assert np.all(np.abs(rate - 2) < 0.03), rate                # measured 1.991-1.999


def test_beam_lumped_equals_closed_form_and_a_second_method():
    """Reference 1: omega_j(n)² = 12 EI (1 - cos theta)² / (m h³ (2 + cos theta)); tolerance
    1e-12 relative (eigvalsh of m F: eps of the largest eigenvalue, and the k lowest modes are
    the largest; measured 3.2e-15).  Reference 2: vk.modes of System(m I, F⁻¹) for small n
    (stiffness form), tolerance 1e-10 (F⁻¹ costs cond(F) ~ n⁴ eps: measured 5e-14 for n = 10)."""
    c = vk.beam_convergence(NS, k=4, EI=2.0, density=3.0, length=1.5)
    np.testing.assert_allclose(c.lumped, c.closed_form, rtol=1e-12)
    np.testing.assert_allclose(c.continuous, (np.arange(1, 5) * np.pi / 1.5) ** 2 * np.sqrt(2.0 / 3.0),
                               rtol=4 * EPS)
    for n in (5, 10):
        F = beam_flexibility(n, EI=2.0, length=1.5)
        K = np.linalg.inv(F)
        m = 3.0 * 1.5 / (n + 1)
        w = vk.modes(vk.System(m * np.eye(n), 0.5 * (K + K.T))).omega[:4]
        np.testing.assert_allclose(vk.beam_convergence(n, k=4, EI=2.0, density=3.0, length=1.5).lumped[0],
                                   w, rtol=1e-10)


def test_beam_flexibility_textbook_values():
    """Reference: simply supported beam, unit load at midspan: L³/(48 EI) under the load; load
    at b from the right support, deflection at x <= a from the left: b x (L² - b² - x²)/(6 EI L)
    (Gere and Timoshenko); Maxwell-Betti symmetry."""
    F = beam_flexibility(3, EI=5.0, length=4.0)     # points 1, 2, 3 m
    assert F[1, 1] == pytest.approx(4.0**3 / (48 * 5.0), rel=1e-15)
    assert F[0, 2] == pytest.approx(1.0 * 1.0 * (16 - 1 - 1) / (6 * 5.0 * 4.0), rel=1e-15)
    assert np.array_equal(F, F.T)


def test_beam_error_is_the_series_of_the_closed_form():
    """Reference: sympy's series of sqrt(12 (1 - cos t)² / (t⁴ (2 + cos t))) - 1: the t² term
    cancels, -t⁴/1440 leads (the stated rate 4 and constant), and the remainder is below twice
    the t⁶ term for t <= pi/5 (n + 1 >= 5 j)."""
    t = sp.symbols("t")
    coef = _series(sp.sqrt(12 * (1 - sp.cos(t)) ** 2 / (t**4 * (2 + sp.cos(t)))) - 1, t, 6)
    assert coef[1] == coef[2] == coef[3] == 0.0
    assert coef[4] == pytest.approx(-1 / 1440, rel=1e-15)
    c = vk.beam_convergence(NS, k=3)
    np.testing.assert_allclose(c.leading, coef[4] * (np.arange(1, 4) * np.pi) ** 4, rtol=1e-15)
    theta = np.arange(1, 4)[None, :] * np.pi / (c.ns[:, None] + 1.0)
    ok = theta <= np.pi / 5
    remainder = np.abs(c.error - c.predicted)
    assert np.all(remainder[ok] <= 2 * abs(coef[6]) * theta[ok] ** 6 + 1e-13)
    late = vk.beam_convergence([16, 32, 64, 128], k=3)
    rate = late.observed_rate()
    assert np.all(np.abs(rate - 4) < 0.05), rate                # measured 4.004-4.034


@pytest.mark.parametrize("p", [-6, -2, 3, 8])
def test_relative_error_does_not_depend_on_units(p):
    """The relative error depends on n and j only: multiplying T, mu, L (EI, rho A, L) by
    powers of ten scales omega but leaves the error unchanged (to 1e-9 of it: rounding of
    omega, a few n eps relative, over errors >= 1e-7)."""
    s0 = vk.string_convergence([8, 32], k=3)
    s = vk.string_convergence([8, 32], k=3, tension=10.0**p, density=10.0 ** (-p), length=10.0 ** (p // 2))
    np.testing.assert_allclose(s.error, s0.error, rtol=1e-9)
    b0 = vk.beam_convergence([8, 16], k=3)
    b = vk.beam_convergence([8, 16], k=3, EI=10.0**p, density=10.0 ** (p // 2), length=10.0 ** (-p // 3))
    np.testing.assert_allclose(b.error, b0.error, rtol=1e-7)   # errors >= 8e-7: 1e-7 of them ~ 1e-13


def test_bad_input_named():
    for call in (vk.string_convergence, vk.beam_convergence):
        with pytest.raises(ShapeError, match="ns must have at least one"):
            call([])
        with pytest.raises(ParameterError, match=r"ns\[1\] must be >= 1"):
            call([4, 0])
        with pytest.raises(ParameterError, match=r"ns\[0\] must be a positive integer"):
            call([True])
        with pytest.raises(ParameterError, match=r"ns\[0\] must be a positive integer"):
            call([4.5])
        with pytest.raises(ParameterError, match=r"ns\[0\] must be >= k = 3"):
            call([2, 8])
        with pytest.raises(ParameterError, match=f"must be <= {MAX_MASSES}"):
            call([MAX_MASSES + 1])
        with pytest.raises(ParameterError, match="k must be >= 1"):
            call([4], k=0)
        with pytest.raises(ParameterError, match="length must be > 0"):
            call([4], length=-1.0)
    with pytest.raises(ParameterError, match="tension must be > 0"):
        vk.string_convergence([4], tension=0.0)
    with pytest.raises(ParameterError, match="EI must be > 0"):
        vk.beam_convergence([4], EI=-2.0)
    with pytest.raises(ParameterError, match="at least two values of n"):
        vk.string_convergence(8).observed_rate()
    with pytest.raises(ParameterError, match="ns must be a sequence"):
        vk.string_convergence(None)


def test_plot_convergence_lines_and_slope():
    c = vk.beam_convergence([4, 8, 16, 32], k=2)
    p = plot_convergence(c)
    ax = p.errors[0].axes
    assert ax.get_xscale() == ax.get_yscale() == "log"
    np.testing.assert_array_equal(p.errors[1].get_ydata(), np.abs(c.error[:, 1]))
    np.testing.assert_array_equal(p.predicted[0].get_ydata(), np.abs(c.predicted[:, 0]))
    # the symbols as mathtext (subscripts typeset), and matplotlib can parse it
    assert ax.get_title() == r"beam: $|\omega_j(n)\,/\,\omega_j - 1| \sim (n + 1)^{-4}$"
    ax.figure.canvas.draw()
    assert [t.get_text() for t in ax.get_xticklabels()] == ["4", "8", "16", "32"]
    with pytest.raises(ParameterError, match="conv must be a vibkit Convergence"):
        plot_convergence(c.error)
