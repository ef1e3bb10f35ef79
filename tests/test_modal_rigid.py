"""Rigid-body modes decided by structure, tiny elastic eigenvalues, and repeated eigenvalues.

A rigid-body mode is a motion x with K x = 0.  vibkit decides it on K alone: the strain
energy of a candidate static mode vanishes at the rounding level of its terms,
|x^T K x| <= RIGID_TAU |x|^T |K| |x| with RIGID_TAU = 2 m eps (m: non-zeros per row of K;
derivation in vibkit/_structure.py).  The verdict cannot depend on units or scale.

References
----------
* Exact eigenvalues of the *stored* matrices by mpmath (40 digits).
* Euler-Bernoulli beams: cantilever beta_1 L = 1.875104068711961, free-free
  beta_1 L = 4.730040744862704 (omega = beta^2 sqrt(EI / rhoA)).
* Flexibility of a fixed-free chain: a_ij = sum_{k <= min(i, j)} 1 / k_k.
* Eigenvector perturbation (Davis-Kahan): a computed eigenvector of an eigenvalue separated
  by a gap g from the rest is off by at most ~ eps lambda_max / g.

Tolerances
----------
* Rayleigh-Ritz frequencies (low modes): quadratic forms rounded to m eps |x|^T |K| |x|, so
  lambda is good to m eps / E, E = x^T K x / |x|^T |K| |x| (computed from the mode itself).
* Other eigenvalues: eigh's absolute error, CLUSTER_EPS eps lambda_max at most.
"""

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit._structure import energy_ratio, rigid_basis, rigid_tau
from vibkit.errors import SingularStiffnessError

EPS = np.finfo(float).eps


def _ritz_rtol(s, x):
    """m eps / E: the rounding bound of a Rayleigh quotient of x (relative, on lambda)."""
    K = s.K
    m = int(np.max(np.count_nonzero(K, axis=1)))
    return m * EPS / energy_ratio(K, np.abs(K), x[:, None])[0]


def _exact_eigenvalues(s):
    """Eigenvalues of the stored (K, M) of a diagonal-mass system, 40 digits."""
    mp.mp.dps = 40
    n = s.n
    r = [1 / mp.sqrt(mp.mpf(float(s.M[i, i]))) for i in range(n)]
    A = mp.matrix(n, n)
    for i in range(n):
        for j in range(n):
            A[i, j] = mp.mpf(float(s.K[i, j])) * r[i] * r[j]
    return sorted(mp.eigsy(A, eigvals_only=True))


def _joint(k, left, n_el=50):
    ch = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.RotationalSpring(k=k),
                   tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left=left, right="free")
    return fem.from_chain(ch, elements_per_member=n_el).system


def _random_chain(seed, spread, left):
    rng = np.random.default_rng(seed)
    n = 200
    springs = 10 ** rng.uniform(-spread / 2, spread / 2, n - (left == "free"))
    return vk.chain(list(rng.uniform(0.1, 10, n)), list(springs), left=left, right="free")


# (system builder, number of rigid-body modes)
RIGID_CASES = {
    "freight cars": (lambda: vk.freight_cars([1.0, 2.0, 3.0], [4.0, 5.0]), 1),
    "freight cars, coupling 1e-10": (lambda: vk.freight_cars([1.0, 1.0, 1.0], [1e-10, 1.0]), 1),
    "free-free chain of 20": (lambda: vk.chain([1.0] * 20, [1.0] * 19, left="free", right="free"), 1),
    "free-free chain, springs over 1e10": (lambda: _random_chain(1, 10, "free"), 1),
    "two unconnected pairs": (lambda: vk.System(np.eye(4), np.kron(np.eye(2), [[1.0, -1.0], [-1.0, 1.0]])), 2),
    "free-free FEM beam, 400 elements": (lambda: fem.beam(2e5, 7.8, 3.0, 400, left="free", right="free"), 2),
    "pinned-free FEM beam, 400 elements": (lambda: fem.beam(1.0, 1.0, 1.0, 400, left="pinned"), 1),
    "free-free beams, joint 1e6": (lambda: _joint(1e6, "free"), 2),
    "free-free beams, joint 1e10": (lambda: _joint(1e10, "free"), 2),
    "free-free beams, joint 1e14": (lambda: _joint(1e14, "free"), 2),
    "wall spring 1e-16 lost in assembly": (lambda: vk.chain([1.0] * 3, [1e-16, 1.0, 1.0]), 1),
}
ELASTIC_CASES = {
    "wall spring 1e-10, 3 masses": lambda: vk.chain([1.0] * 3, [1e-10, 1.0, 1.0]),
    "wall spring 1e-10, 10 masses": lambda: vk.chain([1.0] * 10, [1e-10] + [1.0] * 9),
    "wall spring 1e-12, 3 masses": lambda: vk.chain([1.0] * 3, [1e-12, 1.0, 1.0]),
    "fixed-free chain, springs over 1e10": lambda: _random_chain(2, 10, "fixed"),
    "cantilever FEM beam, 400 elements": lambda: fem.beam(1.0, 1.0, 1.0, 400),
    "clamped beams, joint 1e10": lambda: _joint(1e10, "clamped"),
}


@pytest.mark.parametrize("name", RIGID_CASES)
def test_rigid_modes_found_with_margin(name):
    build, r = RIGID_CASES[name]
    s = build()
    K, tau = s.K, rigid_tau(s.K)
    # the verdict holds with RIGID_TAU / 10 and 10 RIGID_TAU (measured: rigid motions stay
    # below 0.02 RIGID_TAU, the elastic candidates of these systems above 10 RIGID_TAU)
    for t in (tau / 10, tau, 10 * tau):
        assert rigid_basis(K, tau=t).shape[1] == r, (name, t)
    md = vk.modes(s)
    assert md.rigid.sum() == r and np.all(md.omega[:r] == 0.0) and np.all(md.omega[r:] > 0)
    # the rigid shapes are null vectors of K: strain energy at rounding level
    assert np.all(energy_ratio(K, np.abs(K), md.shapes[:, :r]) <= tau / 10)
    # and M-orthogonal to every elastic mode (eigh's rounding: n eps relative)
    assert vk.orthogonality(md).mass_error < s.n * EPS


@pytest.mark.parametrize("name", ELASTIC_CASES)
def test_restrained_systems_have_no_rigid_mode(name):
    s = ELASTIC_CASES[name]()
    for t in (rigid_tau(s.K), 10 * rigid_tau(s.K)):
        assert rigid_basis(s.K, tau=t).shape[1] == 0, (name, t)
    md = vk.modes(s)
    assert not md.rigid.any() and md.omega[0] > 0.0 and not md.clusters


@pytest.mark.parametrize("n, k_wall", [(3, 1e-10), (10, 1e-10), (3, 1e-12), (10, 1e-13)])
def test_soft_wall_spring_frequencies(n, k_wall):
    # the first mode is the nearly rigid translation restrained by k_wall: omega_1^2 ~ k_wall / n
    # (chain([1]*10, [1e-10] + [1]*9): omega_1 = 3.1622777e-6; three masses: 5.7735027e-6)
    s = vk.chain([1.0] * n, [k_wall] + [1.0] * (n - 1))
    md = vk.modes(s)
    exact = _exact_eigenvalues(s)
    for r in range(n):
        rtol = _ritz_rtol(s, md.shapes[:, r]) if r == 0 else CLUSTER_RTOL_OF(md, r)
        assert abs(md.omega[r] ** 2 / float(exact[r]) - 1) <= rtol, (r, rtol)
    assert md.omega[0] == pytest.approx(np.sqrt(k_wall / n), rel=1e-2 * n)   # the physics


def CLUSTER_RTOL_OF(md, r):
    """eigh's absolute eigenvalue error, 64 eps lambda_max, relative to lambda_r."""
    lam = md.omega**2
    return 64 * EPS * lam[-1] / lam[r]


def test_stiff_joint_keeps_its_first_frequency():
    # two beams (EI = rhoA = L = 1) joined by a rotational spring k, clamped-free: for k -> inf
    # a cantilever of length 2, omega_1 = (1.875104068711961 / 2)^2 (joint compliance 1/k and
    # the h^4 mesh error are below 1e-9).  eigh alone puts lambda_1 / lambda_max at 4e-19,
    # far below its rounding; the old threshold called this mode rigid with omega = 0.
    s = _joint(1e10, "clamped")
    md = vk.modes(s)
    assert not md.rigid.any()
    ref = (1.875104068711961 / 2) ** 2
    rtol = _ritz_rtol(s, md.shapes[:, 0]) + 1e-9
    assert abs(md.omega[0] ** 2 / ref**2 - 1) <= rtol
    # the free-free pair: two rigid modes, then beta_1 L = 4.730040744862704 over L = 2.  The
    # omega error: mesh 3.5e-9 (a single 100-element beam, same h), joint compliance 6e-11, and
    # rounding of order m eps / (2 E) = 7.7e-9; measured 1.7e-8 (both BLAS thread settings),
    # rtol 2e-7 leaves 12x
    md = vk.modes(_joint(1e10, "free"))
    assert md.rigid.tolist()[:3] == [True, True, False]
    assert md.omega[2] == pytest.approx((4.730040744862704 / 2) ** 2, rel=2e-7)


def test_unresolvable_eigenvalue_is_a_clear_error():
    # a joint of 1e16 N m/rad on beams with EI/l = 50: the beam's own stiffness is 5e-15 of the
    # joint rows, the lowest eigenvalue is not resolved after refinement: refused by name.  The
    # model is clamped (its structure says so: no rigid mode), so that is mode 0; the test on K
    # alone took mode 0 for rigid and refused mode 1
    with pytest.raises(vk.VibkitError, match=r"mode 0 is restrained .* below the resolution of double precision"):
        vk.modes(_joint(1e16, "clamped"))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["free", "fixed"]), st.integers(-12, -2),
       st.integers(-150, 150), st.integers(-150, 150), st.integers(0, 5), st.integers(-100, 100))
def test_rigid_verdict_and_frequencies_are_scale_free(seed, left, soft, p, q, i, u):
    # a chain of 6 with one soft spring 10^soft, restrained or not; K * 10^p, M * 10^q and a
    # change of units of coordinate i (x_i -> 10^u x_i) must give the same verdict, and the
    # frequencies scaled by 10^((p - q)/2), within eigh's rounding (64 eps lambda_max) or the
    # Ritz bound m eps / E of the low modes
    rng = np.random.default_rng(seed)
    springs = list(rng.uniform(0.5, 2.0, 6 - (left == "free")))
    springs[int(rng.integers(len(springs)))] = 10.0**soft
    base = vk.chain(list(rng.uniform(0.5, 2.0, 6)), springs, left=left, right="free")
    d = np.ones(6)
    d[i] = 10.0**u
    s = vk.System(10.0**q * (base.M * d).T * d, 10.0**p * (base.K * d).T * d)
    a, b = vk.modes(base), vk.modes(s)
    assert b.rigid.tolist() == a.rigid.tolist() == [left == "free"] + [False] * 5
    assert b.multiplicity.tolist() == a.multiplicity.tolist()
    lam_a, lam_b = a.omega**2, b.omega**2 / 10.0 ** (p - q)
    for r in range(int(a.rigid.sum()), 6):
        rtol = max(2 * _ritz_rtol(base, a.shapes[:, r]), CLUSTER_RTOL_OF(a, r))
        assert abs(lam_b[r] / lam_a[r] - 1) <= rtol, (r, rtol)


def test_flexibility_uses_the_same_rigid_test():
    # a restrained chain with a soft wall spring has a flexibility matrix (closed form); before,
    # K was called singular below 100 eps of its largest eigenvalue
    ks = [1e-13, 1.0, 1.0]
    s = vk.chain([1.0] * 3, ks)
    a = vk.flexibility_matrix(s)
    cum = np.cumsum(1 / np.array(ks))
    exact = cum[np.minimum.outer(np.arange(3), np.arange(3))]
    # Cholesky inverse of the unit-diagonal form: normwise n eps cond(B)
    B = s.K / np.sqrt(np.outer(np.diag(s.K), np.diag(s.K)))
    np.testing.assert_allclose(a, exact, rtol=3 * EPS * np.linalg.cond(B))
    md, mdd = vk.modes(s), vk.modes(s, method="dynamical")
    assert mdd.omega[0] == pytest.approx(md.omega[0], rel=_ritz_rtol(s, md.shapes[:, 0]))
    for unrestrained in (vk.freight_cars([1.0] * 3, [1.0, 1e-10]), RIGID_CASES["wall spring 1e-16 lost in assembly"][0]()):
        with pytest.raises(SingularStiffnessError, match="rank 2 of 3"):
            vk.flexibility_matrix(unrestrained)
        with pytest.raises(SingularStiffnessError, match="rigid-body mode"):
            vk.modes(unrestrained, method="dynamical")


# --- repeated eigenvalues: only within the eigensolver's rounding ------------------------------
@pytest.mark.parametrize("scale", [1e-200, 1.0, 1e200])
@pytest.mark.parametrize("delta", [1e-6, 1e-9, 1e-12])
def test_nearly_repeated_frequencies_keep_pure_shapes(delta, scale):
    # two decoupled unit oscillators, k = 1 and 1 + delta, seen in coordinates rotated by 0.3 rad
    # (x = Q y): each mode must live on one oscillator (y = e_1 or e_2).  Davis-Kahan: eigh's
    # vectors are off by ~eps / delta (measured <= 0.4 eps / delta); 4 eps / delta is the test.
    # Before, gaps below 1e-9 relative were a "repeated" cluster, free to be rotated 50/50.
    c, s_ = np.cos(0.3), np.sin(0.3)
    Q = np.array([[c, -s_], [s_, c]])
    sys_ = vk.System(scale * np.eye(2), scale * Q @ np.diag([1.0, 1.0 + delta]) @ Q.T)
    md = vk.modes(sys_)
    assert md.multiplicity.tolist() == [1, 1] and not md.clusters
    Y = Q.T @ md.shapes
    for r in range(2):
        mix = np.abs(Y[1 - r, r]) / np.abs(Y[r, r])
        assert mix <= 4 * EPS / delta, (r, mix)


@pytest.mark.parametrize("delta", [0.0, 1e-15])
def test_repeated_within_rounding_get_an_orthonormal_basis(delta):
    # equal within 256 eps of lambda_max (the measured eigh spread of exact repeats is 15 eps)
    c, s_ = np.cos(0.3), np.sin(0.3)
    Q = np.array([[c, -s_], [s_, c]])
    md = vk.modes(vk.System(np.diag([2.0, 2.0]), Q @ np.diag([1.0, 1.0 + delta]) @ Q.T))
    assert md.multiplicity.tolist() == [2, 2]
    np.testing.assert_allclose(md.shapes.T @ md.system.M @ md.shapes, np.eye(2), atol=4 * EPS)
