"""vk.modes by structure (tridiagonal, banded, dense) against the dense reference; n= and shapes=False.

vk.modes picks its eigensolver from the exact zeros of M and K (vibkit._banded): diagonal M
with tridiagonal K (lumped chains: LAPACK stevd on M^-1/2 K M^-1/2, stebz/stein for subsets),
banded K and M (finite elements: the banded Cholesky factor of M; subsets by shift-invert
subspace iteration with the count verified by Sylvester's inertia), dense otherwise.  The
reference is the dense solver (``vibkit.modal._modes(..., banded=False)``: scipy.linalg.eigh
on the scaled pencil, the path every system took before), run on the same system.

Tolerances, each from the error bound of the two computations compared, measured with both
BLAS thread settings (OPENBLAS_NUM_THREADS=1 and the default):
* eigenvalues: both solvers are backward stable, each |dlambda| <= c eps lambda_max; the
  test allows 2 x 64 eps lambda_max, the largest spread over SYSTEMS is 6.2 eps lambda_max.
  Modes below 1e-8 lambda_max are refined by Rayleigh-Ritz in both: each within the larger of
  that and the Ritz bound m eps / E relative (test_modal_rigid); measured at most 0.015 of it.
* eigenvectors of a simple eigenvalue: Davis-Kahan, each within eps lambda_max / gap
  (gap = distance to the nearest other eigenvalue) of the exact one; the test allows
  2 x 64 eps lambda_max / gap for the sine of the angle in the M inner product, measured at
  most 5.6 eps lambda_max / gap.
* repeated eigenvalues: the spans (largest principal angle), with the gap to the rest of the
  spectrum.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibkit as vk
from vibkit import _banded, _shift_invert, fem
from vibkit import mstmm as tm
from vibkit._banded import band_rigid_basis, pencil, upper_band
from vibkit._structure import energy_ratio, rigid_basis, rigid_tau
from vibkit.errors import ParameterError
from vibkit.modal import _modes

EPS = np.finfo(float).eps
C = 64          # each solver's eigenvalue error, in eps lambda_max (measured spread <= 10)


def _chain(seed, n, left="fixed", right="free", spread=0.3):
    rng = np.random.default_rng(seed)
    springs = n - 1 + (left != "free") + (right != "free")
    return vk.chain(list(10 ** rng.uniform(-spread, spread, n)),
                    list(10 ** rng.uniform(-spread, spread, springs)) if springs else [],
                    left=left, right=right)


def _copies(s: vk.System, k: int) -> vk.System:
    """k uncoupled copies of s, one after the other: exactly repeated eigenvalues, and the
    same structure (a block-diagonal band)."""
    return vk.System(np.kron(np.eye(k), s.M), np.kron(np.eye(k), s.K))


def _scaled(s: vk.System, p: int, q: int, seed: int) -> vk.System:
    """K * 10^p, M * 10^q and every coordinate in other units (x_i -> 10^u_i x_i)."""
    d = 10.0 ** np.random.default_rng(seed).integers(-40, 40, s.n)
    return vk.System(10.0**q * (s.M * d).T * d, 10.0**p * (s.K * d).T * d)


def _pentadiagonal(n=60, seed=5):
    """Diagonal M, K = sum of springs between neighbours and next neighbours (a band of 2)."""
    rng = np.random.default_rng(seed)
    K = np.zeros((n, n))
    for off in (1, 2):
        for i in range(n - off):
            k = rng.uniform(0.5, 2.0)
            K[np.ix_([i, i + off], [i, i + off])] += k * np.array([[1, -1], [-1, 1]])
    K[0, 0] += 1.0
    return vk.System(np.diag(rng.uniform(1, 3, n)), K)


def _joint(k, left, n_el=40):
    ch = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.RotationalSpring(k=k),
                   tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left=left, right="free")
    return fem.from_chain(ch, elements_per_member=n_el).system


SYSTEMS = {
    "one mass": lambda: vk.chain([2.0], [3.0]),
    "two masses, free-free": lambda: vk.chain([1.0, 2.0], [3.0], left="free", right="free"),
    "fixed-free chain of 3": lambda: vk.chain([1.0] * 3, [1.0] * 3),
    "random fixed-free chain of 200": lambda: _chain(1, 200),
    "random fixed-fixed chain of 150": lambda: _chain(2, 150, right="fixed"),
    "random free-free chain of 200": lambda: _chain(3, 200, left="free"),
    "free-free chain, springs over 1e10": lambda: _chain(4, 200, left="free", spread=5),
    "fixed-free chain, springs over 1e10": lambda: _chain(5, 200, spread=5),
    "wall spring 1e-10": lambda: vk.chain([1.0] * 10, [1e-10] + [1.0] * 9),
    "freight cars": lambda: vk.freight_cars([1.0, 2.0, 3.0], [4.0, 5.0]),
    "three copies of a chain of 40": lambda: _copies(_chain(6, 40), 3),
    "two copies of a free-free chain": lambda: _copies(_chain(7, 30, left="free"), 2),
    "chain of 120 scaled 1e150 / 1e-90": lambda: _scaled(_chain(8, 120), 150, -90, 0),
    "free-free chain scaled 1e-200 / 1e100": lambda: _scaled(_chain(9, 80, left="free"), -200, 100, 1),
    "pentadiagonal K, diagonal M": _pentadiagonal,
    "cantilever, 60 Hermite elements": lambda: fem.beam(1.0, 1.0, 1.0, 60),
    "free-free beam, 60 elements": lambda: fem.beam(2e5, 7.8, 3.0, 60, left="free", right="free"),
    "pinned beam with tip mass": lambda: fem.beam(1.0, 1.0, 1.0, 50, left="pinned", tip_mass=5.0,
                                                  tip_inertia=0.1),
    "rod, 100 linear elements": lambda: fem.rod(3.0, 2.0, 1.5, 100),
    "clamped beams, joint 1e10": lambda: _joint(1e10, "clamped"),
    "free-free beams, joint 1e8": lambda: _joint(1e8, "free"),
    "the same FEM matrices without their structure": lambda: vk.System(
        fem.beam(1.0, 1.0, 1.0, 60, left="free", right="free").M,
        fem.beam(1.0, 1.0, 1.0, 60, left="free", right="free").K),
}
STRUCTURE = {"one mass": "tridiagonal", "random free-free chain of 200": "tridiagonal",
             "pentadiagonal K, diagonal M": "banded", "cantilever, 60 Hermite elements": "banded",
             "rod, 100 linear elements": "banded", "freight cars": "tridiagonal"}


def _ritz_rtol(s, x):
    """m eps / E: the rounding bound of a Rayleigh quotient of x (relative, on lambda)."""
    m = int(np.max(np.count_nonzero(s.K, axis=1)))
    return m * EPS / energy_ratio(s.K, np.abs(s.K), x[:, None])[0]


def _eigen_tolerances(s, ref):
    """Allowed |lambda_a - lambda_b| per mode (module docstring)."""
    lam = ref.omega**2
    tol = 2 * C * EPS * lam[-1] * np.ones(lam.size)
    for r in np.flatnonzero((lam < 1e-8 * lam[-1]) & ~ref.rigid):
        tol[r] = max(tol[r], 2 * _ritz_rtol(s, ref.shapes[:, r]) * lam[r])
    return tol


def _gaps(lam, groups):
    """Distance of each cluster (index group) to the rest of the spectrum."""
    out = {}
    for g in groups:
        rest = np.setdiff1d(np.arange(lam.size), g)
        out[tuple(g)] = np.min(np.abs(lam[rest][:, None] - lam[g][None, :])) if rest.size else np.inf
    return out


def _groups(md):
    """Every mode's cluster: the repeated ones, and singletons for the others."""
    rep = [list(map(int, g)) for g in md.clusters]
    inside = {i for g in rep for i in g}
    return rep + [[i] for i in range(md.n) if i not in inside]


def _compare(a, b, s, k=None):
    """a (the structured solver, possibly the lowest k modes) against b (dense, all modes)."""
    k = a.n if k is None else k
    assert a.rigid.tolist() == b.rigid[:k].tolist()
    assert np.all(a.omega[a.rigid] == 0.0)
    assert [list(g) for g in a.clusters] == [list(g) for g in b.clusters if g[-1] < k]
    assert a.normalization == b.normalization and a.method == b.method and a.system is s
    tol = _eigen_tolerances(s, b)
    assert np.all(np.abs(a.omega**2 - b.omega[:k] ** 2) <= tol[:k])
    if not a.has_shapes:
        return
    X, Y, M = a.shapes, b.shapes[:, :k], s.M
    # unit modal mass (renormalised: the rounding of the n-term sums, here and in vk.modes) and the sign
    # convention: the largest-magnitude component of every shape is positive
    np.testing.assert_allclose(np.sum(X * (M @ X), axis=0), 1.0, rtol=0, atol=(s.n + 4) * EPS)
    A = np.abs(X)
    first = np.argmax(A >= A.max(axis=0) * (1 - 1e-9), axis=0)
    assert np.all(X[first, np.arange(k)] > 0)
    lam = b.omega**2
    gaps = _gaps(lam, [np.array(g) for g in _groups(b)])
    for g in _groups(b):
        if g[-1] >= k:
            continue
        bound = 2 * C * EPS * lam[-1] / gaps[tuple(g)] + 4 * s.n * EPS    # + rounding of R
        if bound >= 1:
            continue
        # sine of the largest principal angle between the spans in the M inner product (both
        # M-orthonormal): |Y - X X^T M Y|_M, invariant under changes of units of coordinates
        R = Y[:, g] - X[:, g] @ (X[:, g].T @ (M @ Y[:, g]))
        d = np.sqrt(max(np.linalg.eigvalsh(R.T @ (M @ R))[-1], 0.0))
        assert d <= bound, (g, d, bound)


@pytest.mark.parametrize("name", SYSTEMS)
def test_structured_solver_equals_dense_reference(name):
    s = SYSTEMS[name]()
    if name in STRUCTURE:
        assert pencil(s.M, s.K).structure == STRUCTURE[name]
    a, b = vk.modes(s), _modes(s, banded=False)
    _compare(a, b, s)
    for how in ("max", "first"):
        # the other normalisations: the same scaling of the same shapes, or the same error
        try:
            ref = a.normalize(how)
        except vk.VibkitError as exc:          # a node at the first DOF
            with pytest.raises(type(exc)):
                vk.modes(s, normalize=how)
            continue
        c = vk.modes(s, normalize=how)
        assert c.normalization == how
        np.testing.assert_allclose(c.shapes, ref.shapes, rtol=1e-13, atol=0)
        top = np.abs(c.shapes).max(axis=0) if how == "max" else c.shapes[0]
        # "max": the first component within 1e-9 of the largest magnitude is 1 (ties)
        np.testing.assert_allclose(top, 1.0, rtol=1e-9 if how == "max" else 1e-15)


@pytest.mark.parametrize("name", ["random fixed-free chain of 200", "random free-free chain of 200",
                                  "free-free chain, springs over 1e10", "three copies of a chain of 40",
                                  "two copies of a free-free chain", "pentadiagonal K, diagonal M",
                                  "cantilever, 60 Hermite elements", "free-free beam, 60 elements",
                                  "free-free beams, joint 1e8", "rod, 100 linear elements",
                                  "chain of 120 scaled 1e150 / 1e-90",
                                  "the same FEM matrices without their structure"])
@pytest.mark.parametrize("k", [1, 3, 12])
def test_lowest_modes_are_those_of_the_whole_solution(name, k):
    s = SYSTEMS[name]()
    full = _modes(s, banded=False)
    for shapes in (True, False):
        a = vk.modes(s, n=k, shapes=shapes)
        # a repeated eigenvalue is never cut: the count ends where a cluster of the full
        # solution ends (the rigid modes are one cluster)
        ends = {g[-1] + 1 for g in _groups(full)}
        assert a.n >= k and a.n in ends and all(e_ <= k or e_ >= a.n for e_ in ends if e_ > k)
        assert a.has_shapes is shapes
        _compare(a, full, s, a.n)


def test_free_free_beam_n1_returns_both_rigid_modes():
    s = SYSTEMS["free-free beam, 60 elements"]()
    for shapes in (True, False):
        m = vk.modes(s, n=1, shapes=shapes)
        assert m.n == 2 and m.rigid.all() and m.multiplicity.tolist() == [2, 2]
    m = vk.modes(_copies(_chain(6, 40), 3), n=4)     # eigenvalue 2 of three copies: modes 3-5
    assert m.n == 6 and m.multiplicity.tolist() == [3] * 6


def test_subset_of_a_dense_system():
    # a dense SPD pencil: subsets through the tridiagonal reduction of L^-1 K L^-T (LAPACK
    # dsytrd, its Householder vectors applied blockwise) against the full eigh
    rng = np.random.default_rng(11)
    A, B = rng.normal(size=(80, 80)), rng.normal(size=(80, 60))
    s = vk.System(A @ A.T + 80 * np.eye(80), B @ B.T)
    assert pencil(s.M, s.K).structure == "dense"
    full = _modes(s, banded=False)
    assert full.rigid.sum() == 20
    for k in (1, 5, 25):
        _compare(vk.modes(s, n=k), full, s, max(k, 20) if k <= 20 else k)


def test_banded_subset_falls_back_when_unverified(monkeypatch):
    # the shift-invert subset is used only when its count verifies; without it the banded
    # pencil bisects its tridiagonal reduction, with the same results
    s = SYSTEMS["free-free beam, 60 elements"]()
    full = _modes(s, banded=False)
    calls = []
    real = _shift_invert.lowest
    monkeypatch.setattr(_shift_invert, "lowest", lambda *a: calls.append(1) or real(*a))
    _compare(vk.modes(s, n=5), full, s)
    assert calls
    monkeypatch.setattr(_shift_invert, "lowest", lambda *a: None)
    _compare(vk.modes(s, n=5), full, s)


def test_shift_invert_count_is_the_inertia():
    # Sylvester: negative pivots of the band L D L^T of K - sigma M = eigenvalues below sigma
    s = SYSTEMS["pinned beam with tip mass"]()
    pc = pencil(s.M, s.K)
    scaled = np.ldexp(_modes(s, banded=False).omega ** 2, -pc.g)
    for j in (1, 2, 7, 30):
        sigma = 0.5 * (scaled[j - 1] + scaled[j])
        assert _shift_invert._count_below(pc, sigma) == j


@pytest.mark.parametrize("name", ["random free-free chain of 200", "free-free chain, springs over 1e10",
                                  "two copies of a free-free chain", "freight cars", "wall spring 1e-10",
                                  "the same FEM matrices without their structure",
                                  "random fixed-free chain of 200", "pentadiagonal K, diagonal M"])
def test_band_rigid_test_equals_the_dense_one(name):
    # the banded Cholesky with deferred pivots finds as many rigid-body modes as the pivoted
    # dense dpstrf, and they are null vectors of K to the rounding of its entries (energy ratio
    # below RIGID_TAU / 10; measured <= 0.02 RIGID_TAU for the dense test).  The two bases are
    # static modes of different free coordinates: their spans agree to the rounding of the
    # static solve, eps cond(K), and vk.modes compares the rigid shapes in the M-norm above
    s = SYSTEMS[name]()
    K = np.array(s.K)
    b = _banded.half_bandwidth(K, s.n)
    Na, Nb = band_rigid_basis(upper_band(K, max(b, 1))), rigid_basis(K)
    assert Na.shape[1] == Nb.shape[1]
    if Na.shape[1]:
        assert np.all(energy_ratio(K, np.abs(K), Na) <= rigid_tau(K) / 10)


def test_frequencies_only():
    s = SYSTEMS["free-free chain, springs over 1e10"]()
    m, full = vk.modes(s, shapes=False), vk.modes(s)
    _compare(m, _modes(s, banded=False), s)
    assert not m.has_shapes and full.has_shapes
    assert m.multiplicity.tolist() == full.multiplicity.tolist()
    assert "shape" not in repr(m).splitlines()[1] and "yes" in repr(m)
    for read in (lambda: m.shapes, lambda: m.mode(0), lambda: m.modal_mass, lambda: m.normalize("max"),
                 lambda: vk.orthogonality(m), lambda: vk.expand(m, np.ones(s.n))):
        with pytest.raises(ParameterError, match=r"shapes=False\) computes the natural frequencies only"):
            read()
    np.testing.assert_array_equal(m.periods[1:], 2 * np.pi / m.omega[1:])


@pytest.mark.parametrize("kwargs, match", [
    (dict(n=0), r"n must be between 1 and 3 \(the number of modes of this 3-DOF system\); got 0"),
    (dict(n=4), r"n must be between 1 and 3 .*; got 4"),
    (dict(n=-2), r"n must be between 1 and 3 .*; got -2"),
    (dict(n=1.5), r"n must be a positive integer number of modes \(or None for all 3\); got 1.5"),
    (dict(n=True), r"n must be a positive integer .*; got True"),
    (dict(n="2"), r"n must be a positive integer .*; got '2'"),
    (dict(shapes="no"), r"shapes must be True or False; got 'no'"),
    (dict(shapes=False, normalize="first"), r"normalize='first' scales mode shapes, but shapes=False"),
])
def test_bad_n_and_shapes(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        vk.modes(vk.chain([1.0] * 3, [1.0] * 3), **kwargs)


def test_n_with_the_dynamical_route():
    s = _chain(12, 20)
    a, b = vk.modes(s, n=4, method="dynamical"), vk.modes(s, method="dynamical")
    np.testing.assert_array_equal(a.omega, b.omega[:4])
    np.testing.assert_array_equal(a.shapes, b.shapes[:, :4])
    assert vk.modes(s, n=4, method="dynamical", shapes=False).omega.tolist() == a.omega.tolist()


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 40), st.integers(0, 2**32 - 1), st.sampled_from(["fixed", "free"]),
       st.sampled_from(["fixed", "free"]), st.integers(0, 10), st.integers(1, 12))
def test_random_chains_equal_the_dense_reference(n, seed, left, right, spread, k):
    # any lumped chain (masses and springs over 10^spread, free or fixed ends): the tridiagonal
    # solver, its subsets and frequencies only equal the dense reference (module tolerances)
    s = _chain(seed, n, left, right, spread / 2)
    assert pencil(s.M, s.K).structure == "tridiagonal"
    ref = _modes(s, banded=False)
    _compare(vk.modes(s), ref, s)
    sub = vk.modes(s, n=min(k, n), shapes=bool(seed % 2))
    _compare(sub, ref, s, sub.n)
