"""Modal assurance criterion (vk.mac): identity for M-normalised modes (mass-weighted),
invariance to scale and sign, high-precision values, convergence of a lumped rod's modes to the
continuous ones, and bad input."""

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import vibkit as vk
from vibkit.errors import DefinitenessError, NotFiniteError, ParameterError, ShapeError, SymmetryError

EPS = np.finfo(float).eps


def _systems():
    yield vk.chain([1.0, 2.0, 3.0], [3.0, 1.0, 2.0])
    yield vk.chain([1e3, 1.0, 1e-3, 5.0], [1e4, 1.0, 10.0, 1e-2, 2.0], left="fixed", right="fixed")
    yield vk.freight_cars([1.0, 2.0, 1.5], [1.0, 3.0])
    rng = np.random.default_rng(3)
    G = rng.normal(size=(6, 6))
    yield vk.System(G @ G.T + 6 * np.eye(6), np.diag(np.arange(1.0, 7.0)))   # mass-coupled


@pytest.mark.parametrize("system", list(_systems()), ids=["chain3", "spread4", "free-free", "coupled6"])
def test_mass_weighted_auto_mac_of_modes_is_identity(system):
    """Reference: X^T M X = I (vk.orthogonality) makes every off-diagonal MAC_ij = 0 and the
    diagonal 1.  Tolerance: the off-diagonals of X^T M X are ~n eps kappa-free rounding
    (vk.modes M-orthogonalises), squared in MAC, so 1e-20 for them; 1e-13 on the diagonal
    (n eps of sums of n products)."""
    m = vk.modes(system)
    A = vk.mac(m, M=system)
    assert A.shape == (system.n, system.n)
    np.testing.assert_allclose(np.diag(A), 1.0, atol=1e-13)
    off = A - np.diag(np.diag(A))
    assert np.max(off) <= 1e-20
    # the scale of M does not matter (homogeneous of degree 0), nor passing M as an array
    np.testing.assert_allclose(vk.mac(m, M=1e30 * np.asarray(system.M)), A, rtol=1e-13, atol=1e-20)


def test_plain_auto_mac_is_not_identity_when_mass_is_not_uniform():
    """Reference: for M = diag(1, 2) the M-orthogonal modes are not orthogonal in the plain
    dot product; MAC_12 = (x1ᵀx2)² / (|x1|² |x2|²) from the shapes directly."""
    s = vk.chain([1.0, 2.0], [3.0, 1.0])
    X = vk.modes(s).shapes
    ref = (X[:, 0] @ X[:, 1]) ** 2 / ((X[:, 0] @ X[:, 0]) * (X[:, 1] @ X[:, 1]))
    A = vk.mac(X)
    assert ref > 1e-3 and A[0, 1] == pytest.approx(ref, rel=1e-13) and A[1, 0] == A[0, 1]


vectors = st.lists(st.floats(-10, 10, allow_nan=False).filter(lambda v: abs(v) > 1e-3), min_size=4, max_size=4)
powers = st.integers(-300, 300)


@given(vectors, vectors, vectors, powers, powers, st.booleans())
def test_plain_mac_invariant_to_scale_and_sign(a, b, c, p, q, flip):
    """MAC is homogeneous of degree 0 in each vector: multiplying a column by ±10**p (any
    power that does not overflow) leaves it unchanged.  Tolerance 1e-12 relative: the scaled
    vectors carry one rounding (eps) per entry, amplified at most by 1/MAC in the ratio."""
    A = np.array([a, b]).T
    B = np.array([c, a]).T
    ref = vk.mac(A, B)
    sa = np.array([(-1.0 if flip else 1.0) * 10.0**p, 10.0**q])
    got = vk.mac(A * sa, B * np.array([10.0**q, -(10.0**p)]))
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)
    assert np.all(ref <= 1 + 4 * EPS) and np.all(ref >= 0)
    assert vk.mac(A, A)[0, 0] == pytest.approx(1.0, abs=4 * EPS)


def test_high_precision_and_complex():
    """Reference: the definition evaluated with mpmath (40 digits), real and complex vectors,
    plain and mass-weighted; tolerance 1e-14 relative (a few eps per dot product of 3 terms,
    amplified by at most 1/MAC ~ 10)."""
    mpmath.mp.dps = 40
    phi = np.array([1.0, -0.3 + 0.2j, 0.7j])
    psi = np.array([[0.2, 1.0], [1.0, 0.5 - 1j], [-0.4, 2.0]])
    W = np.array([[2.0, 0.5, 0.0], [0.5, 1.0, 0.1], [0.0, 0.1, 3.0]])
    for weight in (None, W):
        Wm = mpmath.eye(3) if weight is None else mpmath.matrix(W.tolist())
        got = vk.mac(phi, psi, M=weight)
        assert got.shape == (1, 2)
        p = mpmath.matrix([mpmath.mpc(v) for v in phi])
        for j in range(2):
            q = mpmath.matrix([mpmath.mpc(v) for v in psi[:, j]])
            pq = (p.H * Wm * q)[0]
            ref = abs(pq) ** 2 / ((p.H * Wm * p)[0].real * (q.H * Wm * q)[0].real)
            assert got[0, j] == pytest.approx(float(ref), rel=1e-14)
    mpmath.mp.dps = 15
    # a complex multiple is the same direction
    assert vk.mac(phi, (2 - 3j) * phi)[0, 0] == pytest.approx(1.0, abs=4 * EPS)


def test_extreme_entries_do_not_overflow():
    """Exact power-of-two column scaling: vectors with entries 1e300 or 1e-300 give the same
    MAC as the unit-size vectors (reference), to 1e-15."""
    a = np.array([[1.0, 2.0, -1.0], [0.5, 0.0, 3.0]]).T
    ref = vk.mac(a)
    np.testing.assert_allclose(vk.mac(a * np.array([1e300, 1e-300])), ref, rtol=1e-15, atol=1e-15)


def _rod_mac(n: int, k: int = 3) -> np.ndarray:
    """Fixed-free lumped rod (n equal masses at x_i = i L / n, the tip mass at the free end)
    against the continuous fixed-free rod shapes sin((2j - 1) pi x / (2L)) at the masses."""
    m = vk.modes(vk.chain([1.0] * n, [1.0] * n, left="fixed", right="free"))
    x = np.arange(1, n + 1) / n
    return vk.mac(m.shapes[:, :k], np.sin(np.outer(x, 2 * np.arange(1, k + 1) - 1) * np.pi / 2))


def test_lumped_rod_modes_tend_to_continuous_ones():
    """Reference: the chain's shapes are exactly sin(i theta_j), theta_j = (2j-1) pi / (2n+1),
    the continuous ones sin(i theta'_j), theta'_j = (2j-1) pi / (2n): the phases differ by
    O(j / n) at the tip, so 1 - MAC_jj and MAC_{j,j+1} fall like 1/n².  Checked: each doubling
    of n divides them by 4 within 15% (measured 3.66-4.07 for n = 8..64, modes 1-3), the diagonal tends to 1."""
    ns = [8, 16, 32, 64]
    gaps = np.array([1 - np.diag(_rod_mac(n)) for n in ns])
    offs = np.array([_rod_mac(n)[0, 1] for n in ns])
    ratios = gaps[:-1] / gaps[1:]
    assert np.all(np.abs(ratios / 4 - 1) < 0.15), ratios
    assert np.all(np.abs(offs[:-1] / offs[1:] / 4 - 1) < 0.15)
    assert np.all(gaps[-1] < 2e-3) and offs[-1] < 1e-3


def test_fixed_fixed_chain_shapes_are_exactly_sampled_string_modes():
    """Reference: the uniform fixed-fixed chain's modes are sin(j pi i / (n + 1)), exactly the
    continuous string's shapes at the masses, so their MAC is the identity for every n
    (tolerance 1e-12: eigenvector rounding ~ n eps / gap, squared off the diagonal)."""
    for n in (5, 20, 60):
        m = vk.modes(vk.chain([2.0] * n, [3.0] * (n + 1), left="fixed", right="fixed"))
        i = np.arange(1, n + 1)
        S = np.sin(np.outer(i, np.arange(1, 5)) * np.pi / (n + 1))
        np.testing.assert_allclose(vk.mac(m.shapes[:, :4], S), np.eye(4), atol=1e-12)


def test_bad_input_named():
    X = np.eye(3)[:, :2]
    with pytest.raises(ShapeError, match="B must have 3 rows like A"):
        vk.mac(X, np.ones((2, 2)))
    with pytest.raises(ParameterError, match="A must have no zero column.*column 1"):
        vk.mac(np.array([[1.0, 0.0], [2.0, 0.0]]))
    with pytest.raises(NotFiniteError, match="B must be finite"):
        vk.mac(X, [[np.nan], [1.0], [0.0]])
    with pytest.raises(ShapeError, match="A must be an \\(n, k\\) array"):
        vk.mac(np.ones((2, 2, 2)))
    with pytest.raises(ShapeError, match="A must be an \\(n, k\\) array"):
        vk.mac([])
    with pytest.raises(ShapeError, match=r"M must have shape \(3, 3\)"):
        vk.mac(X, M=np.eye(2))
    with pytest.raises(DefinitenessError, match="M must be positive definite"):
        vk.mac(X, M=np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(SymmetryError, match="M must be symmetric"):
        vk.mac(X, M=[[1.0, 0.5, 0], [0, 1.0, 0], [0, 0, 1.0]])
    with pytest.raises(ShapeError, match="A must be an array of numbers"):
        vk.mac("modes")
