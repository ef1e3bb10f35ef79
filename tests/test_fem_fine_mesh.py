"""Fine finite-element meshes are valid input: rigid-body modes from the structure, and
frequencies and statics against the closed forms up to 2000 Hermite elements.

Why fine meshes failed: decisions taken on a number whose scale moves with the mesh.  The
condition number of a Hermite beam's K grows like n^4 (n elements), and the strain energy of
the first elastic mode relative to the rounding of its terms, E = x^T K x / |x|^T |K| |x|,
falls like n^-4: 1.9e-14 at 2000 elements, 7.3 times RIGID_TAU = 2 m eps.  A test on K alone
cannot tell such a mode from a rigid motion at a few thousand elements (and a stiff joint gets
there with a coarse mesh).  A finite-element model of a chain knows its rigid motions from its
boundaries and supports (exact arithmetic, vibkit.mstmm.rigid): FEModel.rigid_motions, carried
by FEModel.system (an FESystem) into vk.modes and vk.flexibility_matrix.

References
----------
* Cantilever beta_n L: roots of cos x cosh x = -1; free-free: cos x cosh x = 1 (brentq, 1e-15);
  omega = beta^2 sqrt(EI / rhoA).
* Static cantilever: tip deflection P L^3 / 3 EI (point load), q L^4 / 8 EI (uniform load);
  Hermite elements with consistent loads are nodally exact in statics.
* Rigid motions of a chain: translation and rotation Y = a + b (x - x0), Theta = b (X = a,
  Theta_x = a in 1-D chains, (X, Y, Theta) planar), restricted by boundaries and supports.

Tolerances
----------
* Frequencies: the mesh error of Hermite elements (consistent mass, from above) is below
  (beta h)^4 / 1440 relative on omega (h the element length; test_fem measures it), plus the
  rounding of the Rayleigh quotient, half of m eps / E on omega (E from the mode itself; the
  eigensolver's own bound, test_modal_rigid).
* Statics: eps cond(Jacobi-scaled K) (LAPACK's dpocon estimate), the normwise bound of the
  Cholesky solve (2e-3 and 3.5e-2 at 1000 and 2000 elements); the measured errors are
  300-500x below it (4e-6 and 1e-4, both BLAS thread settings).
* Rigid motions are null vectors of K to the rounding of its entries: energy ratio below
  RIGID_TAU / 10 (the dense test's own margin).
"""

from fractions import Fraction

import numpy as np
import pytest
from scipy.optimize import brentq

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit._structure import energy_ratio, rigid_tau
from vibkit.errors import ParameterError
from vibkit.mstmm.kinds import KIND
from vibkit.mstmm.rigid import rigid_motions

EPS = np.finfo(float).eps


def _roots(sign, k):
    """The first k positive roots of cos x cosh x + sign = 0 near (j + 1/2) pi (cantilever: +1)."""
    f = lambda x: np.cos(x) * np.cosh(x) + sign          # noqa: E731
    return np.array([brentq(f, (j + 0.5) * np.pi - 0.5, (j + 0.5) * np.pi + 0.5, xtol=1e-15)
                     for j in range(k)])


def _beam(**kw):
    return tm.Beam(EI=kw.get("EI", 1.0), rhoA=kw.get("rhoA", 1.0), L=kw.get("L", 1.0),
                   **{k: v for k, v in kw.items() if k in ("EA", "angle")})


CHAINS = {
    "cantilever": (lambda: tm.Chain([_beam()]), 0),
    "pinned-free beam": (lambda: tm.Chain([_beam()], left="pinned"), 1),
    "free-free beam": (lambda: tm.Chain([_beam(L=3.0)], left="free", right="free"), 2),
    "sliding-sliding beam": (lambda: tm.Chain([_beam()], left="sliding", right="sliding"), 1),
    "free-free beam on a soft ground spring": (
        lambda: tm.Chain([tm.GroundSpring(k=1e-14), _beam()], left="free", right="free"), 1),
    "free-free beam on a middle support": (
        lambda: tm.Chain([_beam(), tm.Support(), _beam()], left="free", right="free"), 1),
    "free-free beams with a rotational joint": (
        lambda: tm.Chain([_beam(), tm.RotationalSpring(k=1e3), _beam(L=0.5)], left="free",
                         right="free"), 2),
    "free-free rod": (lambda: tm.Chain([tm.Rod(EA=2.0, rhoA=1.0, L=1.5)], left="free", right="free"), 1),
    "free-free masses on springs (massless point condensed)": (
        lambda: tm.Chain([tm.LumpedMass(m=1.0), tm.Spring(k=2.0), tm.Spring(k=3.0), tm.LumpedMass(m=2.0)],
                         left="free", right="free", kind="longitudinal"), 1),
    "free-free shaft": (lambda: tm.Chain([tm.Shaft(GJ=1.0, rhoJ=1.0, L=1.0)], left="free", right="free"), 1),
    "free-free planar L-frame": (
        lambda: tm.Chain([_beam(EA=50.0), _beam(EA=50.0, angle=np.pi / 2)], left="free", right="free",
                         kind="planar"), 3),
    "clamped planar L-frame": (
        lambda: tm.Chain([_beam(EA=50.0), _beam(EA=50.0, angle=np.pi / 2)], kind="planar"), 0),
}


@pytest.mark.parametrize("name", CHAINS)
def test_rigid_motions_come_from_the_structure(name):
    build, r = CHAINS[name]
    chain = build()
    mdl = fem.from_chain(chain, elements_per_member=6)
    N = mdl.rigid_motions
    assert N.shape == (len(mdl.dofs), r) and rigid_motions(chain).n_rigid == r
    s = mdl.system
    assert isinstance(s, fem.FESystem) and s.rigid_motions.shape[1] == r
    assert s.with_damping(np.zeros((s.n, s.n))).rigid_motions.shape[1] == r
    if not r:
        return
    K = mdl.K
    assert np.all(energy_ratio(K, np.abs(K), N) <= rigid_tau(K) / 10)
    # u_all = T u: the reduced rigid motion gives the rigid motion at every node, including the
    # DOFs eliminated by ties and supports and the condensed massless ones
    rm = rigid_motions(chain)
    d = len(KIND[chain.kind].displacement_names)
    # the assembler's layout: every node holds its d displacement components consecutively
    assert all(list(rows) == list(range(rows[0], rows[0] + d)) and rows[0] % d == 0
               for rows in np.asarray(mdl.point_rows))
    x_all = np.asarray(mdl.x_all, float).reshape(mdl.T.shape[0], -1)
    at = [tuple(Fraction(v) for v in x) if x.size > 1 else Fraction(x[0]) for x in x_all]
    for k, vec in enumerate(rm.rigid):
        want = np.array([rm.values(vec, at[i], i % d) for i in range(len(at))])
        np.testing.assert_allclose(mdl.T @ N[:, k], want, rtol=0, atol=1e-13 * np.abs(want).max())


@pytest.fixture(scope="module")
def cantilever_2000():
    return fem.from_chain(tm.Chain([_beam()]), elements_per_member=2000)


def _check_cantilever(mdl, n_el):
    s = mdl.system
    md = vk.modes(s, n=4)
    assert md.n == 4 and not md.rigid.any() and not md.clusters
    bl = _roots(1.0, 4)
    h = 1.0 / n_el
    for r in range(4):
        mesh = (bl[r] * h) ** 4 / 1440
        ritz = 0.5 * 6 * EPS / energy_ratio(s.K, np.abs(s.K), md.shapes[:, r:r + 1])[0]
        assert abs(md.omega[r] / bl[r] ** 2 - 1) <= mesh + ritz, (r, mesh, ritz)
    return md


@pytest.mark.slow
@pytest.mark.parametrize("n_el", [640, 1000])
def test_fine_cantilever_frequencies(n_el):
    _check_cantilever(fem.from_chain(tm.Chain([_beam()]), elements_per_member=n_el), n_el)


@pytest.mark.slow
def test_cantilever_of_2000_elements(cantilever_2000):
    md = _check_cantilever(cantilever_2000, 2000)
    # the test on K alone is at its limit here: E of mode 1 is within a factor 10 of RIGID_TAU
    # (it scales like n^-4; measured 7.3 x RIGID_TAU, 116 x at 1000), the structure has none
    K = cantilever_2000.K
    E = energy_ratio(K, np.abs(K), md.shapes[:, :1])[0]
    assert E < 10 * rigid_tau(K)
    assert cantilever_2000.rigid_motions.shape[1] == 0


@pytest.mark.slow
def test_free_free_beam_of_2000_elements():
    EI, rhoA, L = 2e5, 7.8, 3.0
    s = fem.beam(EI, rhoA, L, 2000, left="free", right="free")
    md = vk.modes(s, n=3)
    assert md.rigid.tolist() == [True, True, False] and np.all(md.omega[:2] == 0.0)
    bl = brentq(lambda x: np.cos(x) * np.cosh(x) - 1, 4.5, 5.0, xtol=1e-15)    # 4.730040744862704
    ref = (bl / L) ** 2 * np.sqrt(EI / rhoA)
    ritz = 0.5 * 6 * EPS / energy_ratio(s.K, np.abs(s.K), md.shapes[:, 2:3])[0]
    assert abs(md.omega[2] / ref - 1) <= (bl / 2000) ** 4 / 1440 + ritz
    # the rigid shapes are null vectors of K, M-orthogonal to the elastic one
    assert np.all(energy_ratio(s.K, np.abs(s.K), md.shapes[:, :2]) <= rigid_tau(s.K) / 10)
    assert abs(md.shapes[:, :2].T @ s.M @ md.shapes[:, 2]).max() < s.n * EPS


def _bound(mdl):
    from scipy.linalg import cho_factor, get_lapack_funcs

    d = 1 / np.sqrt(np.diag(mdl.K))
    Ks = mdl.K * d[:, None] * d[None, :]
    cf = cho_factor(Ks)
    rcond = get_lapack_funcs("pocon", (Ks,))(cf[0], float(np.linalg.norm(Ks, 1)),
                                            uplo="L" if cf[1] else "U")[0]
    return EPS / rcond


@pytest.mark.slow
def test_static_of_fine_meshes(cantilever_2000):
    # a solution is returned where eps cond stays below STATIC_RESOLUTION (1000 elements: 2e-3)
    # and is within that bound of P L^3 / 3 EI and q L^4 / 8 EI; 2000 elements (3.5e-2) is
    # refused by name, with the bound in the message
    mdl = fem.from_chain(tm.Chain([_beam()]), elements_per_member=1000)
    bound = _bound(mdl)
    assert bound < fem.STATIC_RESOLUTION
    for load, exact in (([tm.PointLoad(at=1, F=1.0)], 1 / 3), ([tm.UniformLoad(element=0, q=1.0)], 1 / 8)):
        tip = mdl.point_displacements(mdl.static(load))[-1, 0]
        assert abs(tip / exact - 1) <= bound
    assert _bound(cantilever_2000) >= fem.STATIC_RESOLUTION
    with pytest.raises(ParameterError, match=r"does not resolve the static solution .* eps \* cond = "):
        cantilever_2000.static([tm.PointLoad(at=1, F=1.0)])


def test_static_refuses_only_what_double_precision_cannot_resolve():
    # two unit beams joined by a rotational spring k: eps cond ~ 1.5e-3 k / 1e12.  k = 1e12 is
    # solved within its bound (1.5e-3); k = 1e14 (bound 0.14, actual error 0.6 %) is refused
    def model(k):
        ch = tm.Chain([_beam(), tm.RotationalSpring(k=k), _beam()])
        return fem.from_chain(ch, elements_per_member=20)

    mdl = model(1e12)
    tip = mdl.point_displacements(mdl.static([tm.PointLoad(at=3, F=1.0)]))[-1, 0]
    exact = 8 / 3 + 1 / 1e12          # P L^3 / 3 EI for L = 2, plus the joint's turn P L2 / k times L2
    assert abs(tip / exact - 1) <= _bound(mdl) < fem.STATIC_RESOLUTION
    for k in (1e14, 1e16):
        with pytest.raises(ParameterError, match=r"does not resolve the static solution .* eps \* cond = "):
            model(k).static([tm.PointLoad(at=3, F=1.0)])
