"""Eigenvalue problem: the lecture's values, rigid-body modes, normalisation, repeated eigenvalues.

References
----------
* Patel's MDOF lecture notes, 3-DOF chain k1=k2=k3=k, m1=m2=m3=m (fixed-free): omega^2 = 0.19806, 1.55496,
  3.24698 k/m; modes (first component 1) [1, 1.8019, 2.2470], [1, 0.4450, -0.8019],
  [1, -1.2470, 0.5550]; printed to 4-5 digits, so tolerance 5e-5 absolute.
  Closed form: omega_r^2 = 4 sin^2((2r-1) pi / 14) k/m (fixed-free uniform chain), to 1e-13.
* Freight cars m, k: omega = 0, sqrt(k/m), sqrt(3k/m) (Patel's MDOF lecture notes), to 1e-13.
* Seed's repeated-eigenvalue example: lambda = 0, 0, 4, built as M = I, K = 4 u u^T with
  u = [1, -1, 1]/sqrt(3) (exact eigenpairs by construction), to 1e-14.
"""

import numpy as np
import pytest

import vibkit as vk
from vibkit.errors import NormalizationError, OptionError, ParameterError, ShapeError, SingularStiffnessError

SEED_W2 = [0.19806, 1.55496, 3.24698]
SEED_MODES = np.array([[1, 1.8019, 2.2470], [1, 0.4450, -0.8019], [1, -1.2470, 0.5550]]).T


@pytest.mark.parametrize("method", ["eigh", "dynamical"])
@pytest.mark.parametrize("m, k", [(1.0, 1.0), (2.5, 400.0)])
def test_seed_three_dof(method, m, k):
    s = vk.chain([m] * 3, [k] * 3)
    md = vk.modes(s, normalize="first", method=method)
    np.testing.assert_allclose(md.omega**2 * m / k, SEED_W2, atol=5e-6)
    np.testing.assert_allclose(md.shapes, SEED_MODES, atol=5e-5)
    closed = 4 * np.sin((2 * np.arange(1, 4) - 1) * np.pi / 14) ** 2 * k / m
    np.testing.assert_allclose(md.omega**2, closed, rtol=1e-13)
    assert not md.rigid.any()
    np.testing.assert_allclose(md.f_hz, md.omega / (2 * np.pi), rtol=1e-15)


def test_mass_normalisation_and_sign():
    s = vk.chain([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    md = vk.modes(s)
    X = md.shapes
    np.testing.assert_allclose(X.T @ s.M @ X, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(X.T @ s.K @ X, np.diag(md.omega**2), atol=1e-13 * md.omega.max() ** 2)
    for r in range(3):  # largest-magnitude component positive
        assert X[np.argmax(np.abs(X[:, r])), r] > 0
    mx = md.normalize("max")
    np.testing.assert_allclose(np.abs(mx.shapes).max(axis=0), 1.0, rtol=1e-15)
    assert mx.normalization == "max" and md.normalization == "mass"
    np.testing.assert_allclose(mx.normalize("mass").shapes, X, atol=1e-14)


def test_freight_cars_rigid_mode():
    m, k = 3.0, 12.0
    md = vk.modes(vk.freight_cars([m] * 3, [k] * 2))
    assert md.omega[0] == 0.0  # exactly zero
    np.testing.assert_array_equal(md.rigid, [True, False, False])
    np.testing.assert_allclose(md.omega[1:], [np.sqrt(k / m), np.sqrt(3 * k / m)], rtol=1e-13)
    np.testing.assert_allclose(md.shapes[:, 0], np.full(3, 1 / np.sqrt(3 * m)), rtol=1e-12)
    assert np.isinf(md.periods[0]) and md.periods[1] == pytest.approx(2 * np.pi / np.sqrt(k / m))


def test_rigid_detection_is_scale_aware():
    # the same freight cars in very different unit scales: rigid flag unchanged, and a
    # genuinely soft but restrained system (omega_1 ~ 1e-4 rad/s) is not called rigid
    for scale in (1e-9, 1.0, 1e9):
        md = vk.modes(vk.freight_cars([scale] * 3, [scale] * 2))
        np.testing.assert_array_equal(md.rigid, [True, False, False])
    soft = vk.modes(vk.chain([1.0, 1.0], [1e-8, 1.0]))
    assert not soft.rigid.any() and soft.omega[0] > 0
    np.testing.assert_allclose(soft.omega[0] ** 2, 0.5e-8, rtol=1e-6)  # ~k1/(m1+m2)


def test_all_rigid_and_two_rigid_modes():
    md = vk.modes(vk.System(np.eye(2), np.zeros((2, 2))))
    assert md.rigid.all() and np.all(md.omega == 0.0)
    np.testing.assert_allclose(md.shapes.T @ md.shapes, np.eye(2), atol=1e-15)
    # two unconnected pairs of cars: two rigid-body modes, M-orthonormal basis
    K = np.zeros((4, 4))
    K[:2, :2] = [[1, -1], [-1, 1]]
    K[2:, 2:] = [[1, -1], [-1, 1]]
    md = vk.modes(vk.System(np.eye(4), K))
    assert md.rigid.sum() == 2 and md.multiplicity[0] == 2
    np.testing.assert_allclose(md.shapes.T @ md.shapes, np.eye(4), atol=1e-14)


def test_repeated_eigenvalues_seed_like():
    # example with eigenvalues 0, 0, 4: K = 4 u u^T, u = [1, -1, 1]/sqrt(3): lambda = 4
    # for u and a two-dimensional zero space orthogonal to u (any combination in it is a mode)
    u = np.array([1.0, -1.0, 1.0]) / np.sqrt(3)
    s = vk.System(np.eye(3), 4 * np.outer(u, u))
    md = vk.modes(s)
    np.testing.assert_allclose(md.omega**2, [0.0, 0.0, 4.0], atol=1e-14)
    assert md.rigid.tolist() == [True, True, False]
    np.testing.assert_allclose(md.shapes.T @ md.shapes, np.eye(3), atol=1e-14)
    # any combination of the two zero-frequency modes is again a mode
    combo = 0.3 * md.shapes[:, 0] - 1.7 * md.shapes[:, 1]
    np.testing.assert_allclose(s.K @ combo, 0 * combo, atol=1e-14)
    np.testing.assert_allclose(abs(md.shapes[:, 2] @ u), 1.0, rtol=1e-14)


def test_repeated_nonzero_cluster_orthonormal():
    # two identical uncoupled oscillators plus a third: omega^2 = 2, 2, 5
    s = vk.System(np.diag([1.0, 1.0, 2.0]), np.diag([2.0, 2.0, 10.0]))
    md = vk.modes(s)
    np.testing.assert_allclose(md.omega**2, [2, 2, 5], rtol=1e-14)
    assert md.multiplicity.tolist() == [2, 2, 1]
    assert vk.orthogonality(md).error < 1e-14


def test_dynamical_route_refuses_singular_K():
    s = vk.freight_cars([1.0] * 3, [1.0, 1.0])
    with pytest.raises(SingularStiffnessError, match="unrestrained.*rigid-body mode"):
        vk.modes(s, method="dynamical")
    with pytest.raises(SingularStiffnessError, match="vk.modes"):
        vk.dynamical_matrix(s)
    # on a restrained system D = K^-1 M has eigenvalues 1/omega^2
    s = vk.chain([1.0] * 3, [1.0] * 3)
    D = vk.dynamical_matrix(s)
    np.testing.assert_allclose(np.sort(1 / np.linalg.eigvals(D).real), vk.modes(s).omega**2, rtol=1e-13)
    np.testing.assert_allclose(vk.flexibility_matrix(s) @ s.K, np.eye(3), atol=1e-14)


def test_first_normalisation_refuses_node_at_first_dof():
    # symmetric fixed-fixed 3-mass chain: mode 2 is [1, 0, -1]; reorder the DOFs (middle
    # mass first) so that this mode has a node at the first DOF
    s = vk.chain([1.0] * 3, [1.0] * 4, left="fixed", right="fixed")
    P = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 1]], float)
    sp = vk.System(P @ s.M @ P.T, P @ s.K @ P.T)
    with pytest.raises(NormalizationError, match="mode 1 has X\\[0, 1\\]"):
        vk.modes(sp, normalize="first")


def test_orthogonality_detects_wrong_vectors():
    s = vk.chain([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    X = vk.modes(s).shapes.copy()
    assert vk.orthogonality(s, X).error < 1e-14
    X[:, 1] += 0.1 * X[:, 0]
    o = vk.orthogonality(s, X)
    assert o.mass_error > 0.05 and o.error >= o.mass_error
    with pytest.raises(ShapeError, match=r"shapes must have shape \(3, k\)"):
        vk.orthogonality(s, np.eye(2))
    with pytest.raises(ParameterError, match="shapes must be given"):
        vk.orthogonality(s)


def test_expand_seed_and_reconstruction():
    # Patel's lecture, free vibration: x(0) = [x10, 0, 0] -> A = 0.1076, 0.5431, 0.3493 (x10)
    md = vk.modes(vk.chain([1.0] * 3, [1.0] * 3), normalize="first")
    c = vk.expand(md, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(c, [0.1076, 0.5431, 0.3493], atol=5e-5)
    x = np.array([0.3, -1.2, 2.0])
    np.testing.assert_allclose(md.shapes @ vk.expand(md, x), x, rtol=1e-13)
    # matrix input and truncation
    C = vk.expand(md, np.eye(3))
    np.testing.assert_allclose(md.shapes @ C, np.eye(3), atol=1e-14)
    assert vk.expand(md, x, n_modes=2).shape == (2,)
    with pytest.raises(ShapeError, match=r"x must have shape \(3,\)"):
        vk.expand(md, [1.0, 2.0])
    with pytest.raises(ParameterError, match="n_modes must be <= 3"):
        vk.expand(md, x, n_modes=4)


@pytest.mark.parametrize(
    "kwargs, match",
    [(dict(normalize="unit"), "normalize must be one of 'mass', 'first', 'max'; got 'unit'"),
     (dict(method="qr"), "method must be one of 'eigh', 'dynamical'")],
)
def test_bad_options(kwargs, match):
    with pytest.raises(OptionError, match=match):
        vk.modes(vk.chain([1.0], [1.0]), **kwargs)


def test_modes_needs_system():
    with pytest.raises(ParameterError, match="system must be a vibkit System"):
        vk.modes(np.eye(2))


def test_repr_lists_frequencies():
    text = repr(vk.modes(vk.freight_cars([1.0] * 3, [1.0] * 2)))
    assert "rigid" in text and "1.73205" in text


def test_rigid_and_cluster_tests_survive_fine_fem_meshes():
    """Regression: a fine FEM mesh has omega_max^2 / omega_1^2 ~ 1e12.  The rigid test must
    still find exactly the two rigid-body modes of a free-free beam (reference: a free-free
    Euler-Bernoulli beam has two, beta_1 L = 4.730040744862704), and distinct flexible modes
    must not be merged into a 'repeated' cluster (which would let damping rotate them)."""
    from vibkit import fem

    EI, rhoA, L = 2e5, 7.8, 3.0
    s = fem.beam(EI=EI, rhoA=rhoA, L=L, n_elements=400, left="free", right="free")
    md = vk.modes(s)
    assert md.rigid.sum() == 2 and np.all(md.omega[:2] == 0.0)
    beta1 = 4.730040744862704 / L
    # eigh alone is good to eps lambda_max / lambda_1 = 4e-5 here (lambda_max / lambda_1 =
    # 1.8e11; measured 1.7e-6 and 2.5e-6 on two CPUs).  vk.modes refines the low modes by
    # Rayleigh-Ritz, whose rounding is m eps |x|^T|K||x| / (x^T K x) relative on lambda
    # (m = 6 non-zeros per row), half of it on omega: 1.6e-6 for this mode, computed below.
    # Measured 4.8e-10 and 2.0e-9 (default and single-thread BLAS); the h^4 mesh error of
    # mode 1 with 400 elements is ~1e-11.
    x = md.shapes[:, 2]
    rtol = 0.5 * 6 * np.finfo(float).eps * (np.abs(x) @ np.abs(s.K) @ np.abs(x)) / (x @ s.K @ x)
    assert rtol < 2e-6
    np.testing.assert_allclose(md.omega[2], beta1**2 * np.sqrt(EI / rhoA), rtol=rtol)
    # only the rigid pair repeats among the physically meaningful modes (the top two FEM
    # modes of the symmetric mesh are a degenerate pair, equal to 3e-16 relative)
    assert [list(g) for g in md.clusters if g[0] < 700] == [[0, 1]]
    clamped = vk.modes(fem.beam(EI=EI, rhoA=rhoA, L=L, n_elements=400))
    assert not clamped.rigid.any() and not clamped.clusters
