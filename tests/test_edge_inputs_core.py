"""Edge inputs of the classic core: complex numbers, the ends of the float range, scale-free
definiteness and symmetry, and errors that name the right argument.

References: exact arithmetic of hand-sized matrices (closed-form 2x2 eigenvalues); Sylvester's
law of inertia (a congruence D A D with positive diagonal D keeps the signs of the
eigenvalues, so the definiteness verdict must not change).  Tolerances are stated next to
each assertion.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibkit as vk
from vibkit import models
from vibkit._checks import finite_array, scalar
from vibkit.builders import chain_matrix
from vibkit.errors import DefinitenessError, NotFiniteError, ParameterError, ShapeError, SymmetryError

EPS = np.finfo(float).eps
S3 = vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])


# --- 1. complex numbers where a real value is required ----------------------------------------
# numpy's own cast np.array(1j, dtype=float) only warns (ComplexWarning) and keeps the real part;
# the tests below silence warnings, as a user's session does, so that only a raised error passes.
COMPLEX_CASES = [
    (lambda: vk.System([[1 + 1j]], [[1.0]]), r"M must be real; M\[0, 0\]=\(1\+1j\)"),
    (lambda: vk.System(np.eye(2), [[2.0, -1j], [1j, 1.0]]), r"K must be real; K\[0, 1\]=\(-0-1j\)"),
    (lambda: vk.System(np.eye(2), np.eye(2), [[0.1, 0], [0, 0.1 + 1e-30j]]), r"C must be real; C\[1, 1\]"),
    (lambda: vk.chain([1.0, 2j], [1.0, 1.0]), r"masses must be real; masses\[1\]=2j"),
    (lambda: vk.chain([1.0, 2.0], [1.0, 1.0 + 1j]), r"springs must be real; springs\[1\]"),
    (lambda: vk.chain([1.0, 2.0], [1.0, 1.0], dampers=[0.1j, 0.0]), r"dampers must be real; dampers\[0\]"),
    (lambda: vk.torsional_chain([1.0, 2.0], [1j]), r"stiffnesses must be real; stiffnesses\[0\]"),
    (lambda: vk.freight_cars([1j, 1.0], [1.0]), r"masses must be real; masses\[0\]"),
    (lambda: models.rigid_bar(m=1000 + 1j), r"m must be real; got \(1000\+1j\)"),
    (lambda: models.three_dof_chain(k=np.complex128(1 + 1e-9j)), r"k must be real"),
    (lambda: S3.potential_energy([1.0, 1j, 0.0]), r"x must be real; x\[1\]=1j"),
    (lambda: S3.kinetic_energy(np.array([[1.0], [0.0], [1j]])), r"v must be real; v\[2, 0\]=1j"),
    (lambda: vk.expand(vk.modes(S3), [1.0, 0.0, 1j]), r"x must be real; x\[2\]=1j"),
    (lambda: vk.orthogonality(S3, np.eye(3) * (1 + 1j)), r"shapes must be real; shapes\[0, 0\]"),
    (lambda: vk.free_response(S3, [0.0, 1.0], np.array([1j, 0, 0])), r"x0 must be real; x0\[0\]=1j"),
    (lambda: vk.free_response(S3, [0.0, 1j], [1.0, 0.0, 0.0]), r"t must be real; t\[1\]=1j"),
    (lambda: scalar("Omega", 1 + 1j), r"Omega must be real; got \(1\+1j\)"),
]


@pytest.mark.parametrize("call, match", COMPLEX_CASES)
def test_complex_where_real_is_required_is_refused_by_name(call, match):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # the user's path: a ComplexWarning would be lost
        with pytest.raises(ParameterError, match=match):
            call()


def test_exactly_real_complex_values_are_accepted_and_complex_dtype_kept():
    # an imaginary part that is exactly zero loses nothing: same matrices as the real input
    s = vk.System(np.array([[2.0, 0], [0, 1]], complex), np.array([[3.0, -1], [-1, 1]], complex))
    np.testing.assert_array_equal(s.K, [[3.0, -1], [-1, 1]])
    assert s.K.dtype == float and scalar("k", np.complex128(2.0)) == 2.0
    assert scalar("k", np.array(3.0)) == 3.0            # a 0-d array is its value
    # arguments that are phasors ask for dtype=complex and keep the imaginary part exactly
    F = finite_array("F", [1j, 2.0], dtype=complex)
    np.testing.assert_array_equal(F, [1j, 2.0])
    with pytest.raises(NotFiniteError, match=r"F must be finite; F\[0\]=\(nan\+1j\)"):
        finite_array("F", [complex(np.nan, 1.0)], dtype=complex)


def test_non_numbers_and_out_of_range_integers_are_named():
    with pytest.raises(ShapeError, match=r"M must be an array of numbers \(not text, booleans or None\)"):
        vk.System([[1.0, None], [None, 1.0]], np.eye(2))
    with pytest.raises(NotFiniteError, match=r"masses must be finite; an entry is beyond the float range"):
        vk.chain([10**400], [1.0])
    with pytest.raises(NotFiniteError, match=r"k must be finite; got an integer beyond the float range"):
        models.three_dof_chain(k=10**400)


# --- 2. the ends of the float range -----------------------------------------------------------
@pytest.mark.parametrize("c", [1.7e308, 1e308, 1e-300, 1e-308, 1e-320])
def test_extreme_entries_are_stored_exactly(c):
    # 0.5 * (K + K.T) overflowed to inf for 1e308; every entry must be stored as given
    K = c * np.array([[1.0, -1.0], [-1.0, 1.0]])
    s = vk.System(np.eye(2) * c, K)
    np.testing.assert_array_equal(s.K, K)
    np.testing.assert_array_equal(s.M, np.eye(2) * c)
    if c < 1e-300:
        return   # a subnormal's last bit is a relative change of up to 5e-4: not rounding level
    # an asymmetry at rounding level (one ulp), also next to the largest float: the mean, finite
    Ka = K.copy()
    Ka[1, 0] = np.nextafter(Ka[1, 0], 0.0)
    sa = vk.System(np.eye(2), Ka)
    assert np.all(np.isfinite(sa.K)) and sa.K[0, 1] == sa.K[1, 0]


@settings(max_examples=80, deadline=None)
@given(st.integers(-300, 300), st.integers(-300, 300))
def test_two_mass_free_chain_at_any_scale(p, q):
    # K = 10^p [[1, -1], [-1, 1]], M = 10^q I: omega = 0 (rigid) and sqrt(2 * 10^(p - q)),
    # to 8 eps (eigh's rounding on a 2x2, for omega half of it; power-of-two scalings are exact)
    if abs(p - q) > 307:
        return
    kk, mm = 10.0**p, 10.0**q
    md = vk.modes(vk.System(mm * np.eye(2), kk * np.array([[1.0, -1.0], [-1.0, 1.0]])))
    assert md.rigid.tolist() == [True, False] and md.omega[0] == 0.0
    expected = np.sqrt(2.0) * np.sqrt(kk) / np.sqrt(mm)
    assert md.omega[1] == pytest.approx(expected, rel=8 * EPS)


def test_frequency_beyond_the_float_range_is_refused():
    # omega^2 = 2e308 is not a float: a clear error instead of inf; 1e308 is fine
    big = vk.System(np.eye(2), 1e308 * np.array([[1.0, -1.0], [-1.0, 1.0]]))
    with pytest.raises(ParameterError, match=r"omega\^2 beyond the float range"):
        vk.modes(big)
    md = vk.modes(vk.System(np.eye(2), 0.5e308 * np.array([[1.0, -1.0], [-1.0, 1.0]])))
    assert md.omega[1] == pytest.approx(1e154, rel=8 * EPS) and np.isfinite(md.eigenvalues[1])


# --- 3. scale-free definiteness and symmetry --------------------------------------------------
def test_valid_matrices_refused_before_are_accepted():
    from vibkit import fem

    s = vk.System([[1e300]], [[1e300]])
    assert vk.modes(s).omega[0] == pytest.approx(1.0, rel=4 * EPS)
    # cond(M) ~ 1e12 is a valid (positive definite) mass matrix
    s = vk.chain([1e6, 1e-6], [1.0, 1.0])
    # closed form: lambda^2 - b lambda + c = 0 with b = 2/m1 + 1/m2, c = 1/(m1 m2);
    # roots without cancellation: lambda_2 = (b + sqrt(b^2 - 4c))/2, lambda_1 = c / lambda_2
    b, c = 2 / 1e6 + 1 / 1e-6, 1.0
    lam2 = (b + np.sqrt(b * b - 4 * c)) / 2
    np.testing.assert_allclose(vk.modes(s).omega ** 2, [c / lam2, lam2], rtol=1e-13)  # eigh on 2x2
    for beam in (fem.beam(1.0, 1.0, 1.0, 1000), fem.beam(1.0, 1.0, 1.0, 20, tip_mass=100.0)):
        assert beam.n in (2000, 40)


def _unit_diagonal_congruence(rng, n, lam_min):
    """A random symmetric matrix with unit diagonal whose inertia is that of diag(lam_min, 1..2)."""
    Q = np.linalg.qr(rng.normal(size=(n, n)))[0]
    w = np.concatenate([[lam_min], rng.uniform(1.0, 2.0, n - 1)])
    A = (Q * w) @ Q.T
    d = 1 / np.sqrt(np.abs(np.diag(A)))
    B = (A * d).T * d                      # D A D, a congruence: same inertia as A
    return 0.5 * (B + B.T)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 6), st.integers(0, 2**32 - 1), st.sampled_from([0.3, 0.0, -0.3]),
       st.integers(-280, 280), st.lists(st.integers(-12, 12), min_size=6, max_size=6))
def test_definiteness_verdict_is_scale_free(n, seed, lam_min, p, q):
    # Sylvester: 10^p D A D has the inertia of A for any positive diagonal D (units of the
    # coordinates), so the verdict (M positive definite, K semidefinite) may not change.
    if n == 1 and lam_min == 0.0:
        return  # the 1x1 case with a zero eigenvalue is K = [[0]], covered elsewhere
    rng = np.random.default_rng(seed)
    A = _unit_diagonal_congruence(rng, n, lam_min) if n > 1 else np.array([[lam_min + 1.0]])
    if lam_min == 0.0:           # exactly singular: a Gram matrix of rank n - 1
        F = rng.normal(size=(n, n - 1))
        A = F @ F.T
    D = 10.0 ** np.array(q[:n], float)
    S = 10.0**p * (A * D).T * D
    S = 0.5 * (S + S.T)
    M = np.diag(np.diag(np.abs(S)) + 0.0)            # a valid mass matrix at the same scale
    if lam_min > 0 or n == 1:
        vk.System(S, S)                              # PD mass and PSD stiffness: accepted
    elif lam_min == 0.0:
        vk.System(M, S, S)                           # PSD stiffness and damping: accepted
        with pytest.raises(DefinitenessError, match="M must be positive definite"):
            vk.System(S, S)
    else:
        for kw in (dict(M=S, K=M), dict(M=M, K=S), dict(M=M, K=M, C=S)):
            with pytest.raises(DefinitenessError, match=r"must be positive (semi)?definite"):
                vk.System(**kw)


def test_definiteness_limit_and_messages():
    # the stated limit: the unit-diagonal form must be positive definite by more than 16 n eps
    vk.System([[1.0, 1 - 1e-3], [1 - 1e-3, 1.0]], np.eye(2))
    with pytest.raises(DefinitenessError, match=r"M must be positive definite; its smallest eigenvalue is .* "
                                                r"not above the rounding tolerance 7.1e-15"):
        vk.System([[1.0, 1 - 4 * EPS], [1 - 4 * EPS, 1.0]], np.eye(2))
    with pytest.raises(DefinitenessError, match=r"K\[0, 0\]=0.0 but K\[0, 1\]=1e-20 \(a zero diagonal entry"):
        vk.System(np.eye(2), [[0.0, 1e-20], [1e-20, 1.0]])
    with pytest.raises(DefinitenessError, match=r"C\[1, 1\]=-1e-30 \(a diagonal entry must be >= 0\)"):
        vk.System(np.eye(2), np.eye(2), [[1.0, 0.0], [0.0, -1e-30]])
    with pytest.raises(DefinitenessError, match=r"K\[0, 1\]=-1e\+300 exceeds sqrt\(K\[0, 0\] K\[1, 1\]\)"):
        vk.System(np.eye(2), [[1e300, -1e300], [-1e300, 0.5e300]])


@pytest.mark.parametrize("scale", [1e-200, 1e-6, 1.0, 1e6, 1e200])
def test_symmetry_and_coupling_are_decided_entry_by_entry(scale):
    # the asymmetry of K[1, 0] is 10% of its own entry: refused at any units of coordinate 0,
    # also when coordinate 0 is so stiff that it is 1e-13 of the largest entry
    for d0 in (1e-6, 1.0, 1e6):
        D = np.diag([d0, 1.0]) * np.sqrt(scale)
        K = D @ np.array([[2.0, -1.0], [-1.1, 1.0]]) @ D
        with pytest.raises(SymmetryError, match=r"K must be symmetric; K\[0, 1\]"):
            vk.System(D @ D, K)
        # coupling of M: an off-diagonal entry of 1e-3 relative to sqrt(M_00 M_11) couples
        M = D @ np.array([[1.0, 1e-3], [1e-3, 1.0]]) @ D
        assert vk.coupling(vk.System(M, D @ D)).inertia
        assert not vk.coupling(vk.System(D @ D, D @ D)).inertia


# --- 6. errors that name the right thing ------------------------------------------------------
ERROR_CASES = [
    (lambda: vk.chain([], []), ParameterError, "masses must have at least one entry"),
    (lambda: vk.freight_cars([], []), ParameterError, "masses must have at least one entry"),
    (lambda: vk.torsional_chain([], []), ParameterError, "inertias must have at least one entry"),
    (lambda: vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[np.nan, 1.0]), NotFiniteError,
     r"dampers must be finite; dampers\[0\]=nan"),
    (lambda: vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[1.0]), ParameterError, "dampers must have 2 entries"),
    (lambda: vk.torsional_chain([1.0, 1.0], [np.nan]), NotFiniteError, r"stiffnesses must be finite"),
    (lambda: vk.torsional_chain([1.0, 1.0], [1.0], dampers=[-1.0]), ParameterError,
     r"every entry of dampers must be >= 0; dampers\[0\]=-1.0"),
    (lambda: vk.freight_cars([1.0, 1.0], ["1"]), ShapeError, "springs must be an array of numbers"),
    (lambda: models.compressor_turbine_generator(kt=(1.0, np.nan, 1.0)), NotFiniteError, r"kt must be finite; kt\[1\]"),
    (lambda: models.compressor_turbine_generator(kt=(1.0, 2.0)), ParameterError, "kt must have 3 entries with left='fixed'"),
    (lambda: chain_matrix([1.0], 0), ParameterError, r"n \(number of masses\) must be >= 1"),
    (lambda: chain_matrix([1.0], 1.5), ParameterError, r"n \(number of masses\) must be a positive integer"),
    (lambda: chain_matrix([1.0, -1.0], 2, name="dampers"), ParameterError, r"every entry of dampers must be >= 0"),
    (lambda: vk.modes(S3).mode(1.5), ParameterError, r"r must be an integer mode index in \[-3, 3\); got 1.5"),
    (lambda: vk.modes(S3).mode(True), ParameterError, r"r must be an integer mode index"),
    (lambda: vk.modes(S3).mode("1"), ParameterError, r"r must be an integer mode index"),
    (lambda: vk.modes(S3).mode(3), ParameterError, r"r must be in \[-3, 3\) \(there are 3 modes\); got 3"),
    (lambda: vk.orthogonality(S3, np.zeros((3, 0))), ShapeError, r"shapes must have shape \(3, k\) with k >= 1"),
    (lambda: vk.System([], []), ShapeError, r"M must be a non-empty square matrix; got shape \(0,\)"),
    (lambda: vk.System([[]], [[]]), ShapeError, r"M must be a non-empty square matrix; got shape \(1, 0\)"),
]


@pytest.mark.parametrize("call, err, match", ERROR_CASES)
def test_errors_name_the_argument(call, err, match):
    with pytest.raises(err, match=match):
        call()


def test_mode_accepts_numpy_and_negative_integers():
    md = vk.modes(S3)
    np.testing.assert_array_equal(md.mode(np.int64(1)), md.shapes[:, 1])
    np.testing.assert_array_equal(md.mode(-1), md.shapes[:, 2])
