"""vk.stability: stable / rigid-body modes / divergent from the definiteness of K, against
closed forms (inverted pendulum, 2-DOF negative spring), the state-space eigenvalues and
vk.modes, with scale-free decisions."""

import mpmath
import numpy as np
import pytest
from scipy.linalg import eigvals

import vibkit as vk
from vibkit.errors import DefinitenessError, ParameterError, ShapeError, SymmetryError


def _state_growth(M, K):
    """Largest real part of the eigenvalues of the first-order form [[0, I], [-M⁻¹K, 0]]
    (an independent route: the free motion x = Re(X e^{s t}))."""
    n = len(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), np.zeros((n, n))]])
    return float(np.max(eigvals(A).real))


@pytest.mark.parametrize("system, verdict, n_rigid", [
    (vk.chain([1.0, 2.0, 3.0], [3.0, 1.0, 2.0]), "stable", 0),
    (vk.chain([1.0, 1.0], [1e-10, 1.0]), "stable", 0),            # a very soft wall spring
    (vk.freight_cars([1.0, 2.0, 1.5], [1.0, 3.0]), "rigid", 1),
    (vk.System(np.eye(3), np.zeros((3, 3))), "rigid", 3),
    (vk.torsional_chain([1.0, 5.0, 2.0], [1e4, 1.0]), "rigid", 1),
], ids=["chain", "soft-wall", "freight", "free-masses", "rotor"])
def test_systems_are_stable_or_rigid_as_modes_say(system, verdict, n_rigid):
    """Reference: vk.modes (rigid flags decided by structure; eigenvalues omega², rigid exactly
    0).  vk.stability asks for frequencies only (another solver path), so the eigenvalues agree
    to the eigensolvers' absolute accuracy, 16 eps lam_max (measured 1.9 eps lam_max, both BLAS
    thread settings)."""
    s = vk.stability(system)
    m = vk.modes(system)
    assert s.verdict == verdict and s.n_rigid == n_rigid == int(m.rigid.sum())
    lam = m.omega**2
    np.testing.assert_allclose(s.eigenvalues, lam, rtol=0, atol=16 * np.finfo(float).eps * lam.max())
    assert np.all(s.eigenvalues[m.rigid] == 0.0)
    assert s.n_unstable == 0 and s.growth_rates.size == 0
    assert s.is_stable == (verdict == "stable")
    assert ("drift" in str(s)) == (verdict == "rigid")


def test_inverted_pendulum_grows_at_sqrt_g_over_l():
    """Reference: the linearised inverted pendulum m l² theta'' - m g l theta = 0 diverges like
    e^{sqrt(g/l) t}; tolerance 4 eps relative (one division and one square root)."""
    m, l, g = 2.0, 0.5, 9.81
    s = vk.stability([[m * l * l]], [[-m * g * l]])
    assert s.verdict == "unstable" and s.n_unstable == 1 and not s.is_stable
    assert s.growth_rates[0] == pytest.approx(np.sqrt(g / l), rel=4 * np.finfo(float).eps)
    assert "1 divergent mode" in str(s)
    # the text prints the notebook's symbol and the rate to 4 digits: sqrt(19.62) = 4.429...
    assert str(s).endswith(f"e^(σt), σ = {np.sqrt(g / l):.4g} 1/s")


def test_two_dof_negative_spring_closed_form_and_state_space():
    """Reference 1: det(K - lambda M) = 0 solved with mpmath (30 digits) for a chain whose wall
    spring pushes (k1 < 0, k1 k2 / (k1 + k2) < 0 makes K indefinite: one divergent mode).
    Reference 2: the largest real part of the state-space eigenvalues.  Tolerance 1e-13
    relative (eigh of a 2x2 pencil, cond ~ 10)."""
    m1, m2, k1, k2 = 1.0, 2.0, -0.5, 3.0
    M = np.diag([m1, m2])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    s = vk.stability(M, K)
    assert s.verdict == "unstable" and s.n_unstable == 1 and s.n_rigid == 0
    mpmath.mp.dps = 30
    a, b, c = m1 * m2, -((k1 + k2) * m2 + k2 * m1), (k1 + k2) * k2 - k2 * k2
    lam = sorted([(-b - mpmath.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + mpmath.sqrt(b * b - 4 * a * c)) / (2 * a)])
    mpmath.mp.dps = 15
    np.testing.assert_allclose(s.eigenvalues, [float(v) for v in lam], rtol=1e-13)
    assert s.growth_rates[0] == pytest.approx(float(mpmath.sqrt(-lam[0])), rel=1e-13)
    assert s.growth_rates[0] == pytest.approx(_state_growth(M, K), rel=1e-12)


def test_negative_definite_and_mixed_inertia():
    """Sylvester: as many divergent / zero modes as K has negative / zero eigenvalues."""
    s = vk.stability(np.eye(3), -np.diag([1.0, 4.0, 9.0]))
    assert s.n_unstable == 3
    np.testing.assert_allclose(s.growth_rates, [3.0, 2.0, 1.0], rtol=4 * np.finfo(float).eps)
    s = vk.stability(np.diag([1.0, 2.0, 3.0]), np.diag([-4.0, 0.0, 1.0]))
    assert (s.verdict, s.n_unstable, s.n_rigid) == ("unstable", 1, 1)
    assert s.growth_rates[0] == pytest.approx(2.0, rel=4 * np.finfo(float).eps)
    # a zero diagonal entry with a non-zero coupling is indefinite (a 2x2 minor < 0)
    s = vk.stability(np.eye(2), [[0.0, 1.0], [1.0, 0.0]])
    assert s.n_unstable == 1 and s.growth_rates[0] == pytest.approx(1.0, rel=1e-15)


CASES = [
    (np.diag([1.0, 2.0]), np.array([[2.5, -3.0], [-3.0, 3.0]])),            # indefinite
    (np.diag([1.0, 2.0, 1.5]), vk.freight_cars([1.0, 2.0, 1.5], [1.0, 3.0]).K),  # rigid
    (np.diag([3.0, 1.0]), np.array([[2.0, -1.0], [-1.0, 1.0]])),            # stable
    (np.eye(2), np.array([[1.0, 0.0], [0.0, -1e-6]])),                      # barely indefinite
]


@pytest.mark.parametrize("M, K", CASES, ids=["indefinite", "rigid", "stable", "barely"])
@pytest.mark.parametrize("pm, pk", [(0, 0), (-150, 150), (200, -100), (7, 7), (-300, -8)])
def test_decisions_are_scale_free(M, K, pm, pk):
    """Multiplying M by 10**pm and K by 10**pk keeps the verdict and the counts, and scales
    the growth rates by sqrt(10**(pk - pm)) (tolerance 1e-13 relative: one rounding per
    scaled entry).  A change of units of a coordinate (D M D, D K D) keeps them too."""
    ref = vk.stability(M, K)
    s = vk.stability(M * 10.0**pm, K * 10.0**pk)
    assert (s.verdict, s.n_rigid, s.n_unstable) == (ref.verdict, ref.n_rigid, ref.n_unstable)
    np.testing.assert_allclose(s.growth_rates, ref.growth_rates * np.sqrt(10.0 ** (pk - pm)), rtol=1e-13)
    D = np.diag(10.0 ** np.arange(0, 3 * len(M), 3))
    u = vk.stability(D @ M @ D, D @ K @ D)
    assert (u.verdict, u.n_rigid, u.n_unstable) == (ref.verdict, ref.n_rigid, ref.n_unstable)
    np.testing.assert_allclose(u.growth_rates, ref.growth_rates, rtol=1e-12)


def test_rounding_level_negative_is_semidefinite():
    """The same test as vk.System: a diagonal 1e-18 below a rigid K's (within 16 n eps of the
    unit-diagonal form) is rounding, so still "rigid"; 1e-6 below is a real pushing spring."""
    K = np.array([[1.0, -1.0], [-1.0, 1.0]])
    assert vk.stability(np.eye(2), K - np.diag([1e-18, 0.0])).verdict == "rigid"
    s = vk.stability(np.eye(2), K - np.diag([1e-6, 0.0]))
    assert s.verdict == "unstable"
    assert s.growth_rates[0] == pytest.approx(_state_growth(np.eye(2), K - np.diag([1e-6, 0.0])), rel=1e-6)


def test_bad_input_named():
    with pytest.raises(DefinitenessError, match="M must be positive definite"):
        vk.stability(np.diag([1.0, -1.0]), np.eye(2))
    with pytest.raises(ShapeError, match=r"K must have shape \(2, 2\)"):
        vk.stability(np.eye(2), np.eye(3))
    with pytest.raises(SymmetryError, match="K must be symmetric"):
        vk.stability(np.eye(2), [[1.0, 2.0], [0.0, 1.0]])
    with pytest.raises(ParameterError, match="K must be omitted"):
        vk.stability(vk.chain([1.0], [1.0]), np.eye(1))
    with pytest.raises(ParameterError, match="needs a System, or the matrices M and K"):
        vk.stability(np.eye(2))
