"""Damping: Rayleigh, modal damping, the proportionality test, damping ratios, complex modes.

Every numerical test names its reference (closed form, second method, high precision) and
its tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import vibkit as vk
from vibkit.damping import (ComplexModes, RayleighCoefficients, complex_modes, damping_ratios,
                            is_proportional, modal_damping, proportionality_residual, rayleigh,
                            rayleigh_coefficients)
from vibkit.errors import DefinitenessError, NotFiniteError, ParameterError, ShapeError


def seed_3dof(m=1.0, K=1.0, springs=(2, 1, 2), dampers=None, C=0.1):
    """The MSTMM chapter's 3-mass system (fig. 3.6): springs 2K, K, 2K (fixed-free chain)."""
    d = None if dampers is None else [C * c for c in dampers]
    return vk.chain([m, m, m], [K * k for k in springs], d)


# -- Rayleigh ------------------------------------------------------------------------------
def test_rayleigh_matrix_and_ratios_match_closed_form():
    # reference: C = alpha M + beta K by definition; zeta_r = alpha/(2 w_r) + beta w_r/2
    # (closed form, orthogonality of modes); tolerance 1e-12 relative
    s = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0])
    a, b = 0.3, 0.02
    sd = rayleigh(s, a, b)
    np.testing.assert_allclose(sd.C, a * s.M + b * s.K, rtol=1e-15)   # same arithmetic: exact (measured 0)
    w = vk.modes(s).omega
    d = damping_ratios(sd)
    np.testing.assert_allclose(d.zeta, a / (2 * w) + b * w / 2, rtol=1e-12)
    np.testing.assert_allclose(d.c, a + b * w**2, rtol=1e-12)
    assert sd.dofs == s.dofs and not s.is_damped   # the original system is unchanged


def test_rayleigh_rejects_bad_coefficients():
    s = vk.chain([1.0, 1.0], [1.0, 1.0])
    with pytest.raises(DefinitenessError, match=r"alpha M \+ beta K must be positive semidefinite; with alpha=-1.0"):
        rayleigh(s, -1.0, 0.0)
    with pytest.raises(NotFiniteError, match="beta must be finite"):
        rayleigh(s, 0.1, float("nan"))
    with pytest.raises(ParameterError, match="alpha must be a real number"):
        rayleigh(s, "0.1", 0.0)
    with pytest.raises(ParameterError, match="system must be a vibkit System"):
        rayleigh(np.eye(2), 0.1, 0.0)


def test_rayleigh_coefficients_closed_form_and_round_trip():
    # reference: the 2x2 linear system zeta_i = alpha/(2 w_i) + beta w_i/2 solved by numpy;
    # tolerance 1e-13 relative
    w1, w2, z1, z2 = 2.0, 15.0, 0.02, 0.05
    r = rayleigh_coefficients(w1, w2, z1, z2)
    ref = np.linalg.solve([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]], [z1, z2])
    np.testing.assert_allclose([r.alpha, r.beta], ref, rtol=1e-13)
    assert isinstance(r, RayleighCoefficients)
    assert r.zeta(w1) == pytest.approx(z1, rel=1e-13) and r.zeta(w2) == pytest.approx(z2, rel=1e-13)
    np.testing.assert_allclose(r.zeta([w1, w2]), [z1, z2], rtol=1e-13)
    # the chain then really gets these ratios in the two matched modes (second route: damping_ratios)
    s = vk.chain([1.0, 1.0], [1.0, 1.0])
    w = vk.modes(s).omega
    rr = rayleigh_coefficients(w[0], w[1], 0.03, 0.03)
    np.testing.assert_allclose(damping_ratios(rayleigh(s, rr.alpha, rr.beta)).zeta, [0.03, 0.03], rtol=1e-12)


def test_rayleigh_coefficients_errors():
    with pytest.raises(ParameterError, match="omega1 and omega2 must differ"):
        rayleigh_coefficients(2.0, 2.0, 0.1, 0.1)
    with pytest.raises(ParameterError, match="omega1 must be > 0"):
        rayleigh_coefficients(0.0, 2.0, 0.1, 0.1)
    with pytest.raises(ParameterError, match="zeta2 must be >= 0"):
        rayleigh_coefficients(1.0, 2.0, 0.1, -0.1)


# -- modal damping -------------------------------------------------------------------------
def test_modal_damping_diagonalises_to_requested_ratios():
    # reference: definition Xᵀ C X = diag(2 zeta_r omega_r) (mass-normalised X); 1e-12 abs
    s = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0])
    zeta = np.array([0.01, 0.05, 0.2])
    sd = modal_damping(s, zeta)
    m = vk.modes(s)
    Cm = m.shapes.T @ sd.C @ m.shapes
    np.testing.assert_allclose(Cm, np.diag(2 * zeta * m.omega), atol=1e-12)
    np.testing.assert_allclose(damping_ratios(sd).zeta, zeta, rtol=1e-12)
    assert is_proportional(sd)


def test_modal_damping_leaves_rigid_modes_undamped():
    # reference: a rigid translation of freight cars stretches no damper, so C @ 1 = 0
    # (exact; tolerance 1e-13 abs), and the rigid modal coefficient c_0 = 0
    s = vk.freight_cars([1.0, 2.0, 1.0], [1.0, 3.0])
    sd = modal_damping(s, 0.1)
    np.testing.assert_allclose(sd.C @ np.ones(3), 0.0, atol=1e-13)
    d = damping_ratios(sd)
    assert d.rigid.tolist() == [True, False, False]
    assert d.c[0] == 0.0 and np.ma.is_masked(d.zeta[0])
    np.testing.assert_allclose(d.zeta[1:], 0.1, rtol=1e-12)
    assert not np.any(np.isnan(d.zeta.data)) and "--" in repr(d)


def test_modal_damping_errors():
    s = vk.freight_cars([1.0, 1.0], [1.0])
    with pytest.raises(ParameterError, match=r"zeta\[0\]=0.1 but mode 0 is a rigid-body mode"):
        modal_damping(s, [0.1, 0.1])
    with pytest.raises(ShapeError, match=r"zeta must be a scalar or have shape \(2,\)"):
        modal_damping(s, [0.1, 0.1, 0.1])
    with pytest.raises(ParameterError, match=r"every damping ratio must be >= 0; zeta\[1\]=-0.1"):
        modal_damping(s, [0.0, -0.1])
    with pytest.raises(NotFiniteError, match="zeta must be finite"):
        modal_damping(s, np.nan)


# -- proportionality -----------------------------------------------------------------------
def test_seed_example_with_dampers_beside_the_springs_is_proportional():
    # The chapter's fig. 3.6 (3 masses m; springs 2K, K, 2K; dampers 2C, C, 2C) comes with
    # the statement that [C_kp] is not diagonal.  If the dampers sit exactly where the springs
    # are (the layout assumed here; the figure itself was lost in extraction), C = (C/K) K is
    # stiffness-proportional and [C_kp] IS diagonal: the non-diagonal case needs another
    # damper layout, tested below with a single damper 2C at the wall.
    # Reference: C = (C/K) K exactly, so Xᵀ C X = (C/K) diag(omega²) (tolerance 1e-12 abs).
    s = seed_3dof(dampers=(2, 1, 2), C=0.1)
    # C and 0.1 K are built by the same products (measured difference and residual: 0)
    np.testing.assert_allclose(s.C, 0.1 * s.K, rtol=1e-15)
    assert is_proportional(s) and proportionality_residual(s) < 1e-15
    m = vk.modes(s)
    np.testing.assert_allclose(m.shapes.T @ s.C @ m.shapes, np.diag(0.1 * m.omega**2), atol=1e-12)


def test_single_damper_is_not_proportional_and_residual_is_scale_free():
    # reference: direct evaluation of ||C M^-1 K - K M^-1 C||_F (independent formula);
    # the residual must not change with the units of M (x1000) or C (x1e-3): 1e-12 relative
    s = seed_3dof(dampers=(2, 0, 0), C=0.1)
    assert not is_proportional(s)
    r = proportionality_residual(s)
    Mi = np.linalg.inv(s.M)
    raw = np.linalg.norm(s.C @ Mi @ s.K - s.K @ Mi @ s.C)
    assert raw > 1e-3 and 0.01 < r < 1.0
    scaled = vk.System(1e3 * s.M, s.K, 1e-3 * s.C)
    assert proportionality_residual(scaled) == pytest.approx(r, rel=1e-12)


def test_caughey_series_beyond_rayleigh_is_proportional():
    # reference: C = M (M^-1 K)^2 commutes in the Caughey-O'Kelly sense (exact algebra)
    s = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0])
    A = np.linalg.solve(s.M, s.K)
    C = s.M @ A @ A
    sd = s.with_damping(0.5 * (C + C.T) * 0.01)
    assert is_proportional(sd)
    w = vk.modes(s).omega
    np.testing.assert_allclose(damping_ratios(sd).zeta, 0.01 * w**4 / (2 * w), rtol=1e-10)


def test_undamped_counts_as_proportional_and_rtol_is_checked():
    s = vk.chain([1.0], [1.0])
    assert is_proportional(s) and proportionality_residual(s) == 0.0
    with pytest.raises(ParameterError, match="rtol must be > 0"):
        is_proportional(s, rtol=0.0)


def test_damping_ratios_refuses_non_proportional():
    s = seed_3dof(dampers=(2, 0, 0))
    with pytest.raises(ParameterError, match=r"needs proportional damping.*vk\.complex_modes"):
        damping_ratios(s)


def test_damping_ratios_repeated_frequencies_rotated_basis():
    # two identical uncoupled oscillators (repeated omega = 1) with C = diag(0.1, 0.3):
    # proportional (C M^-1 K = K M^-1 C since K = I); the basis must be rotated to the
    # coordinate axes so that the ratios are 0.05 and 0.15 (closed form c / (2 omega)), 1e-12
    s = vk.System(np.eye(2), np.eye(2), np.diag([0.1, 0.3]))
    d = damping_ratios(s)
    np.testing.assert_allclose(np.sort(d.zeta), [0.05, 0.15], rtol=1e-12)


# -- complex modes -------------------------------------------------------------------------
def test_complex_modes_sdof_closed_form_under_and_over_damped():
    # reference: s = -zeta w +- i w sqrt(1 - zeta²) and, over-damped, -zeta w +- w sqrt(zeta² - 1);
    # tolerance 1e-13 relative
    m, k = 2.0, 8.0
    w = 2.0
    for zeta in (0.1, 2.5):
        cm = complex_modes(vk.chain([m], [k], dampers=[2 * zeta * w * m]))
        root = np.sqrt(complex(zeta**2 - 1))
        ref = -zeta * w + w * np.array([root, -root])
        ref = ref[np.lexsort((-ref.imag, np.abs(ref)))]
        np.testing.assert_allclose(cm.s, ref, rtol=1e-13)
        if zeta < 1:
            assert cm.s[0].imag > 0 and cm.omega_d[0] == pytest.approx(w * np.sqrt(1 - zeta**2), rel=1e-13)
            np.testing.assert_allclose(cm.zeta, zeta, rtol=1e-13)
        else:
            assert np.all(cm.s.imag == 0) and abs(cm.s[0]) < abs(cm.s[1])


def test_complex_modes_of_proportional_system_are_real_modes():
    # reference: for proportional damping |s_r| = omega_r and -Re s/|s| = zeta_r from
    # damping_ratios (second method); shapes are the real modes (imag < 1e-12); tolerance 1e-12
    s = seed_3dof(dampers=(2, 1, 2), C=0.1)
    cm = complex_modes(s)
    m, d = vk.modes(s), damping_ratios(s)
    np.testing.assert_allclose(cm.omega_n[::2], m.omega, rtol=1e-12)
    np.testing.assert_allclose(cm.zeta[::2], d.zeta, rtol=1e-12)
    assert np.max(np.abs(cm.shapes.imag)) < 1e-12
    mx = vk.modes(s, normalize="max")
    np.testing.assert_allclose(np.abs(cm.shapes[:, ::2].real), np.abs(mx.shapes), atol=1e-12)


def _charpoly_roots_mp(system, digits=30):
    """Roots of det(s² M + s C + K) in 30-digit arithmetic (sympy + mpmath polyroots)."""
    s = sp.symbols("s")
    Q = sp.Matrix(system.M.tolist()) * s**2 + sp.Matrix(system.C.tolist()) * s + sp.Matrix(system.K.tolist())
    coeffs = sp.Poly(sp.expand(Q.det(method="berkowitz")), s).all_coeffs()
    import mpmath

    mpmath.mp.dps = digits
    return np.array([complex(r) for r in mpmath.polyroots([mpmath.mpf(str(c)) for c in coeffs],
                                                        maxsteps=200, extraprec=200)])


def test_complex_modes_non_proportional_2dof_against_numpy_polynomial_roots():
    # reference: numpy roots of det(s² M + s C + K) = (m1 s² + (c1+c2) s + k1 + k2)(m2 s² +
    # c2 s + k2) - (c2 s + k2)², built with numpy polynomial products; tolerance 1e-9 relative
    m1, m2, k1, k2, c1, c2 = 1.0, 2.0, 3.0, 1.0, 0.4, 0.0
    s = vk.chain([m1, m2], [k1, k2], dampers=[c1, c2])
    assert not is_proportional(s)
    P = np.polynomial.polynomial
    d = P.polysub(P.polymul([k1 + k2, c1 + c2, m1], [k2, c2, m2]), P.polymul([-k2, -c2], [-k2, -c2]))
    ref = P.polyroots(d)
    cm = complex_modes(s)
    got = cm.s
    for r in ref:
        assert np.min(np.abs(got - r)) <= 1e-9 * abs(r)
    assert cm.residual() < 1e-13
    # genuinely complex shapes: components are not in phase (unlike real modes)
    assert np.max(np.abs(cm.shapes.imag)) > 1e-3


def test_complex_modes_non_proportional_seed_layout_against_high_precision():
    # the chapter's 3-mass system with one damper 2C at the wall only (not proportional):
    # reference: 30-digit roots of the degree-6 characteristic polynomial (mpmath); 1e-10 rel
    s = seed_3dof(m=1.0, K=1.0, dampers=(2, 0, 0), C=0.2)
    ref = _charpoly_roots_mp(s)
    cm = complex_modes(s)
    assert len(cm) == 6 and isinstance(cm, ComplexModes)
    for r in ref:
        assert np.min(np.abs(cm.s - r)) <= 1e-10 * abs(r)
    # ordering: ascending |s|, Im s > 0 first in each pair
    assert np.all(np.diff(cm.omega_n) >= -1e-12 * cm.omega_n.max())
    assert np.all(cm.s[::2].imag > 0) and np.allclose(cm.s[1::2], cm.s[::2].conj(), rtol=1e-12)
    # the damped frequencies differ from the undamped ones (the damper matters)
    assert not np.allclose(cm.omega_n[::2], vk.modes(s).omega, rtol=1e-4)
    assert "ComplexModes of a 3-DOF system" in repr(cm)


def test_complex_modes_rigid_body_exact_zero_and_masked_ratio():
    # freight cars with a damper between the cars: rigid translation has s = 0 exactly
    # (double root, closed form), zeta masked, never NaN
    s = vk.freight_cars([1.0, 2.0], [1.0], dampers=[0.3])
    cm = complex_modes(s)
    assert cm.s[0] == 0 and cm.s[1] == 0 and cm.rigid[:2].all()
    assert np.ma.is_masked(cm.zeta[0]) and not np.any(np.isnan(cm.zeta.data))
    # elastic pair: reduced 1-DOF oscillator with mass mu = m1 m2/(m1+m2): s² mu + c s + k = 0
    mu = 2.0 / 3.0
    ref = np.roots([mu, 0.3, 1.0])
    np.testing.assert_allclose(np.sort_complex(cm.s[2:]), np.sort_complex(ref), rtol=1e-12)
