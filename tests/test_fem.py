"""Hermite beam and linear rod finite elements, and the MSTMM-chain to FEM conversion."""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, OptionError, ParameterError

#: Cantilever beta_n L (roots of 1 + cos x cosh x = 0), textbook values to 7 digits.
BL = np.array([1.875104, 4.694091, 7.854757, 10.995541])


def test_beam_element_properties():
    # Reference: rigid-body motions (translation [1,0,1,0], rotation [0,1,l,1]) carry no
    # strain energy, and the consistent mass gives the exact kinetic energy of a translation
    # (rhoA l) and of a rotation about the input (rhoA l^3 / 3); rel 1e-14.
    EI, rhoA, l = 3.0, 2.0, 0.7
    k, m = fem.beam_element(EI, rhoA, l)
    for u in (np.array([1.0, 0, 1.0, 0]), np.array([0, 1.0, l, 1.0])):
        assert np.abs(k @ u).max() < 1e-13 * np.abs(k).max()
    assert abs(np.array([1.0, 0, 1, 0]) @ m @ np.array([1.0, 0, 1, 0]) - rhoA * l) < 1e-14
    r = np.array([0, 1.0, l, 1.0])
    assert abs(r @ m @ r - rhoA * l**3 / 3) < 1e-14
    np.testing.assert_array_equal(k, k.T)
    np.testing.assert_array_equal(m, m.T)
    kr, mr = fem.rod_element(4.0, 3.0, 2.0)
    np.testing.assert_array_equal(kr, [[2.0, -2.0], [-2.0, 2.0]])
    assert np.ones(2) @ mr @ np.ones(2) == 6.0


def _cantilever_bl(n):
    """beta_n L to full precision: roots of cos x + 1/cosh x = 0 (brentq, xtol 1e-15)."""
    from scipy.optimize import brentq
    f = lambda x: np.cos(x) + 1 / np.cosh(x)
    return np.array([brentq(f, (r - 0.5) * np.pi - 0.5, (r - 0.5) * np.pi + 0.5, xtol=1e-15)
                     for r in range(1, n + 1)])


def test_cantilever_frequencies_converge_from_above_at_rate_h4():
    # Reference: beta_n L of the cantilever (textbook BL to 6 decimals, and the roots of
    # 1 + cos x cosh x = 0 to full precision); consistent-mass Hermite FEM is an upper bound
    # (Rayleigh-Ritz) and its eigenvalue error falls like h^4: halving h divides the error by
    # ~16 (accepted 12 .. 20 for modes 1-3 from 4 to 8 and 8 to 16 elements).
    exact = _cantilever_bl(4)
    np.testing.assert_allclose(exact, BL, atol=1e-6)
    errs = []
    for n in (4, 8, 16):
        bl = np.sqrt(vk.modes(fem.beam(1.0, 1.0, 1.0, n)).omega[:4])
        assert np.all(bl > exact)
        errs.append(bl - exact)
    for coarse, fine in zip(errs[:-1], errs[1:]):
        ratio = coarse[:3] / fine[:3]
        assert np.all((ratio > 12) & (ratio < 20)), ratio
    # 32 elements: within 1e-5 (measured 4.8e-6 for mode 4, the h^4 discretisation error; the
    # eigenvalue rounding eps * lambda_max / lambda_1 ~ 1e-8 is far below)
    np.testing.assert_allclose(np.sqrt(vk.modes(fem.beam(1.0, 1.0, 1.0, 32)).omega[:4]), exact, rtol=1e-5)


def test_rod_frequencies_converge_from_above_at_rate_h2():
    # Reference: fixed-free (2n - 1) pi c / 2L; linear elements with consistent mass: upper
    # bound, error ratio ~4 per halving (accepted 3.6 .. 4.4).  At 400 elements the error is
    # the leading term of the dispersion relation, (k h)^2 / 24 (next term O((k h)^4), 1e-5
    # of it here): ratio to it within 1e-3.  Measured <= 5e-6 off, which is the eigenvalue
    # rounding eps lambda_max / lambda_k (~1e-10 relative on omega_1, 1e-5 of its error): the
    # ratio moves by 4.4e-6 between BLAS thread settings, 230x below the tolerance.
    EA, rhoA, L = 2.0e8, 8.0, 1.5
    ref = (2 * np.arange(1, 4) - 1) * np.pi * np.sqrt(EA / rhoA) / (2 * L)
    e = []
    for n in (50, 100):
        w = vk.modes(fem.rod(EA, rhoA, L, n)).omega[:3]
        assert np.all(w > ref)
        e.append(w - ref)
    assert np.all((e[0] / e[1] > 3.6) & (e[0] / e[1] < 4.4))
    kh = (2 * np.arange(1, 4) - 1) * np.pi / (2 * L) * (L / 400)
    err = vk.modes(fem.rod(EA, rhoA, L, 400)).omega[:3] / ref - 1
    np.testing.assert_allclose(err / (kh**2 / 24), 1.0, rtol=1e-3)


def test_boundary_conditions_of_beam():
    # Reference: pinned-pinned beta_n L = n pi; clamped-clamped beta_1 L = 4.730041; free-free
    # has two rigid modes then 4.730041; 32 elements, rel 1e-5.
    w = vk.modes(fem.beam(1.0, 1.0, 1.0, 32, left="pinned", right="pinned")).omega[:3]
    np.testing.assert_allclose(np.sqrt(w), np.pi * np.arange(1, 4), rtol=1e-5)
    w = vk.modes(fem.beam(1.0, 1.0, 1.0, 32, left="clamped", right="clamped")).omega[0]
    assert abs(np.sqrt(w) / 4.730041 - 1) < 1e-5
    m = vk.modes(fem.beam(1.0, 1.0, 1.0, 32, left="free", right="free"))
    assert m.rigid[:2].all() and not m.rigid[2]
    assert abs(np.sqrt(m.omega[2]) / 4.730041 - 1) < 1e-5


def test_tip_mass_cantilever_against_mstmm():
    # Reference: MSTMM chain Beam + LumpedMass(m, J) (exact frequencies, plain determinant
    # root by brentq); FEM from above, error ratio ~16 from 8 to 16 elements (h^4), and at 16
    # elements below 5e-8 (measured 1.2e-8; FE eigenvalue rounding eps lambda_max/lambda_1
    # ~ 1e-9).
    from scipy.optimize import brentq
    EI, rhoA, L, mt, Jt = 1.0, 1.0, 1.0, 0.5, 0.02
    c = tm.Chain([tm.Beam(EI=EI, rhoA=rhoA, L=L), tm.LumpedMass(m=mt, J=Jt)])
    A, B = c.boundary_indices()
    f = lambda w: np.linalg.det(c.transfer_matrix(w)[np.ix_(B, A)])
    w1 = brentq(f, 0.5, 3.0, xtol=1e-14)
    e8, e16 = (vk.modes(fem.beam(EI, rhoA, L, n, tip_mass=mt, tip_inertia=Jt)).omega[0] / w1 - 1
               for n in (8, 16))
    assert e8 > 0 and e16 > 0 and 12 < e8 / e16 < 20 and e16 < 5e-8


def test_from_chain_lumped_chain_equals_classic_chain():
    # Reference: vk.chain matrices (exact); transverse version: same K, M on the Y DOFs and
    # the decoupled rotations are left out.
    m, k, c = [1.0, 2.0, 1.5], [100.0, 150.0, 80.0], [0.5, 0.0, 0.8]
    els = []
    for mi, ki, ci in zip(m, k, c):
        els += [tm.Spring(k=ki, c=ci), tm.LumpedMass(m=mi)]
    sys = vk.chain(m, k, dampers=c)
    for kind in ("longitudinal", "transverse"):
        model = fem.from_chain(tm.Chain(els, kind=kind))
        np.testing.assert_array_equal(model.K, sys.K)
        np.testing.assert_array_equal(model.M, sys.M)
        np.testing.assert_array_equal(model.C, sys.C)
    assert fem.from_chain(tm.Chain(els, kind="transverse")).dofs == ("Y@p1", "Y@p3", "Y@p5")


def test_from_chain_rigid_body_equals_lagrange_matrices():
    # Reference: T = 1/2 m (y + a th)'^2 + 1/2 J th'^2, V = 1/2 k1 y^2 + 1/2 k2 (y + L th)^2 in
    # the coordinates (y, th) of the input point I (Lagrange by hand); exact.
    mb, J, L, a, k1, k2 = 3.0, 0.7, 1.5, 0.4, 200.0, 350.0
    c = tm.Chain([tm.GroundSpring(k=k1), tm.RigidBody(m=mb, J=J, L=L, a=a), tm.GroundSpring(k=k2)],
                 left="free", right="free")
    model = fem.from_chain(c)
    np.testing.assert_allclose(model.M, [[mb, mb * a], [mb * a, J + mb * a**2]], rtol=1e-15)
    np.testing.assert_allclose(model.K, [[k1 + k2, k2 * L], [k2 * L, k2 * L**2]], rtol=1e-15)
    assert model.dofs == ("Y@p0", "Theta@p0")


def test_from_chain_static_is_nodally_exact_with_springs_and_supports():
    # Reference: MSTMM static response (exact extended transfer equations); Hermite FEM with
    # consistent loads is nodally exact, here with a rotational spring (hinge), a ground
    # spring, a lumped mass, an intermediate support and a point moment; rel 1e-10.
    b = lambda Lb: tm.Beam(EI=5.0e4, rhoA=10.0, L=Lb)
    c = tm.Chain([b(1.0), tm.RotationalSpring(k=2.0e4), b(0.8), tm.GroundSpring(k=3.0e4), tm.Support(),
                  b(1.2), tm.LumpedMass(m=3.0), b(0.5)], left="clamped", right="free")
    loads = [tm.UniformLoad(element=0, q=-200.0), tm.UniformLoad(element=5, q=100.0),
             tm.PointLoad(at=8, F=-300.0, M=150.0), tm.PointLoad(at=2, F=50.0)]
    s = tm.static_response(c, loads=loads)
    model = fem.from_chain(c, elements_per_member=[3, 1, 2, 1, 1, 4, 1, 2])
    pd = model.point_displacements(model.static(loads))
    np.testing.assert_allclose(pd[:, 0], s.Y, rtol=0, atol=1e-10 * np.abs(s.Y).max())
    np.testing.assert_allclose(pd[:, 1], s.Theta, rtol=0, atol=1e-10 * np.abs(s.Theta).max())
    assert s.Theta[1] != s.Theta[2]                       # the hinge spring kinks the line


def test_from_chain_longitudinal_and_torsional_members():
    # Reference: MSTMM statics of a rod with a tip spring and of a shaft with a disk; linear
    # rod elements are nodally exact in statics for point loads; rel 1e-12.
    c = tm.Chain([tm.Rod(EA=1e6, rhoA=5.0, L=2.0), tm.GroundSpring(k=1e5), tm.LumpedMass(m=1.0)])
    s = tm.static_response(c, loads=[tm.PointLoad(at=3, F=40.0)])
    model = fem.from_chain(c, elements_per_member=5)
    np.testing.assert_allclose(model.point_displacements(model.static([tm.PointLoad(at=3, F=40.0)]))[:, 0],
                               s.X, rtol=1e-12)
    ct = tm.Chain([tm.Shaft(GJ=2e3, rhoJ=0.1, L=1.0), tm.Disk(J=0.3)])
    assert fem.from_chain(ct).dofs[-1] == "Theta_x@p1"


def test_bad_input():
    with pytest.raises(ParameterError, match="EI must be > 0"):
        fem.beam_element(-1.0, 1.0, 1.0)
    with pytest.raises(ParameterError, match="n_elements must be >= 1"):
        fem.beam(1.0, 1.0, 1.0, 0)
    with pytest.raises(OptionError, match="left must be one of"):
        fem.beam(1.0, 1.0, 1.0, 4, left="fixed")
    with pytest.raises(ParameterError, match="elements_per_member must have 2 entries"):
        fem.from_chain(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=1.0)]), elements_per_member=[2])
    with pytest.raises(ModelError, match="chain must be a vibkit.mstmm.Chain"):
        fem.from_chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    with pytest.raises(ParameterError, match="tip_inertia needs tip_mass > 0"):
        fem.beam(1.0, 1.0, 1.0, 4, tip_inertia=1.0)
    # a damper on a massless point: first order, no M x'' + C x' + K x model
    with pytest.raises(ModelError, match="a damper acts on the massless DOF.*X@p1"):
        fem.from_chain(tm.Chain([tm.Spring(k=1.0, c=0.5), tm.Spring(k=2.0), tm.LumpedMass(m=1.0)]))
    # a massless rotation that can turn without strain (between two rotational springs at a
    # free end, no rotary inertia anywhere on it): a massless mechanism
    with pytest.raises(ModelError, match="can move without strain"):
        fem.from_chain(tm.Chain([tm.RotationalSpring(k=1.0), tm.RotationalSpring(k=2.0),
                                 tm.LumpedMass(m=1.0)], left="free", right="free"))


def test_massless_point_between_springs_is_condensed():
    # Reference: springs in series, k_eff = k1 k2 / (k1 + k2) = 2/3 (exact); the massless
    # middle point moves as X1 = X2 k2 / (k1 + k2) (static condensation is exact there), and a
    # force on it adds its static share K_ss^-1 f_s; checked against the MSTMM static response.
    # A few roundings each (measured <= 3 eps): rel 32 eps for K and T, 1e-14 for statics.
    c = tm.Chain([tm.Spring(k=1.0), tm.Spring(k=2.0), tm.LumpedMass(m=1.0)])
    model = fem.from_chain(c)
    assert model.dofs == ("X@p2",) and model.condensed == ("X@p1",)
    eps = np.finfo(float).eps
    np.testing.assert_allclose(model.K, [[2.0 / 3.0]], rtol=32 * eps)
    np.testing.assert_array_equal(model.M, [[1.0]])
    np.testing.assert_allclose(model.T[model.point_rows[1, 0]], [2.0 / 3.0], rtol=32 * eps)
    assert vk.modes(model.system).omega[0] == pytest.approx(np.sqrt(2.0 / 3.0), rel=32 * eps)
    for loads in ([tm.PointLoad(at=1, F=3.0)], [tm.PointLoad(at=3, F=3.0)],
                  [tm.PointLoad(at=1, F=3.0), tm.PointLoad(at=2, F=-1.0)]):
        ref = tm.static_response(c, loads=loads).X
        got = model.point_displacements(model.static(loads), loads)[:, 0]
        np.testing.assert_allclose(got, ref, rtol=1e-14, atol=1e-15 * np.abs(ref).max())


@pytest.mark.parametrize("p", [-30, -8, 0, 8, 30])
def test_condensation_is_scale_free_and_keeps_soft_springs_in_series(p):
    # Reference: springs in series k_eff = k1 k2 / (k1 + k2) (exact), with stiffness ratios
    # up to 1e40 and every stiffness times 10^p: the star-mesh elimination forms k1 k2 /
    # (k1 + k2) without cancellation (the plain Schur complement k2 - k2^2 / (k1 + k2) gave 0
    # for k1 = 1e-20, k2 = 1e20); at most 3 roundings each in the code and in the reference,
    # measured <= 2 eps: rel 32 eps.  The mechanism test (a massless rotation between
    # rotational springs at free ends) and the condensed DOFs do not depend on p.
    f = 10.0**p
    for k1, k2 in ((1.0, 2.0), (1e-20, 1e20), (1e20, 1e-20), (3.0, 1e12)):
        model = fem.from_chain(tm.Chain([tm.Spring(k=k1 * f), tm.Spring(k=k2 * f), tm.LumpedMass(m=1.0)]))
        assert model.condensed == ("X@p1",)
        assert model.K[0, 0] == pytest.approx(k1 * k2 / (k1 + k2) * f, rel=32 * np.finfo(float).eps)
    with pytest.raises(ModelError, match="can move without strain"):
        fem.from_chain(tm.Chain([tm.RotationalSpring(k=f), tm.RotationalSpring(k=1e-10 * f),
                                 tm.LumpedMass(m=1.0)], left="free", right="free"))
    with pytest.raises(ModelError, match=r"Theta@p0, Y@p3 can move without strain"):
        # a point mass on a massless rigid bar (J = 0, mass at the input) whose far end holds a
        # spring to nothing: the bar turns freely
        fem.from_chain(tm.Chain([tm.GroundSpring(k=3.0 * f), tm.RigidBody(m=1.0, J=0.0, L=2.0, a=0.0),
                                 tm.Spring(k=5.0 * f)], left="free", right="free"))
    model = fem.from_chain(_beam_spring_mass_scaled(f))
    assert model.condensed == ("Theta@p2",)


def _beam_spring_mass_scaled(f):
    return tm.Chain([tm.Beam(EI=f, rhoA=1.0, L=1.0), tm.RotationalSpring(k=5.0 * f), tm.LumpedMass(m=0.5)])


def _beam_spring_mass(J=0.0):
    """Beam - RotationalSpring - LumpedMass(J): with J = 0 the rotation behind the spring is
    massless (the FE model refused it as 'M[16,16]=0.0' before it was condensed)."""
    return tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.RotationalSpring(k=5.0),
                     tm.LumpedMass(m=0.5, J=J)])


def test_beam_rotational_spring_lumped_mass_frequencies_converge_to_mstmm():
    # Reference: tm.modes of the same chain (exact transfer matrices, roots to rounding).
    # Consistent-mass Hermite FEM with the massless rotation condensed (exact for it) is a
    # Rayleigh-Ritz upper bound converging like h^4: the error ratio per halving of h is
    # ~16 (measured 15.0 .. 16.1 for modes 1-5 from 8 to 16 elements, 15.4 .. 16.0 from 16 to
    # 32; accepted 12 .. 20; mode 1 at 32 elements, 9e-10, is left out of the second ratio as
    # it nears the eps * lambda_max / lambda_1 rounding of the FE eigenvalues).  At 32
    # elements the five modes are within 1e-4 (measured 2.1e-5 for mode 5, as h^4 predicts).
    c = _beam_spring_mass()
    exact = np.asarray(tm.modes(c, n=5).omega)
    errs = {}
    for n in (8, 16, 32):
        model = fem.from_chain(c, elements_per_member=n)
        assert model.condensed == ("Theta@p2",) and "Theta@p2" not in model.dofs
        errs[n] = vk.modes(model.system).omega[:5] / exact - 1
        assert np.all(errs[n] > 0)
    for coarse, fine in ((errs[8], errs[16]), (errs[16][1:], errs[32][1:])):
        ratio = coarse[:fine.size] / fine
        assert np.all((ratio > 12) & (ratio < 20)), ratio
    assert np.all(errs[32] < 1e-4), errs[32]
    # with rotary inertia the rotation keeps its DOF, and nothing is condensed
    assert fem.from_chain(_beam_spring_mass(J=0.01)).condensed == ()


def test_condensed_rotation_statics_with_a_moment_on_it():
    # Reference: MSTMM static response (exact); a tip moment acts on the condensed rotation:
    # its static share K_ss^-1 f_s is added by point_displacements(u, loads); Hermite FEM is
    # nodally exact in statics; rel 1e-12 of the largest value.
    c = _beam_spring_mass()
    loads = [tm.PointLoad(at=2, F=0.3, M=0.7), tm.UniformLoad(element=0, q=-1.0)]
    s = tm.static_response(c, loads=loads)
    model = fem.from_chain(c, elements_per_member=4)
    pd = model.point_displacements(model.static(loads), loads)
    np.testing.assert_allclose(pd, s.states[:, :2], rtol=0, atol=1e-12 * np.abs(s.states[:, :2]).max())
    assert s.Theta[2] != s.Theta[1]                   # the spring kinks the rotation


def test_static_of_a_fine_mesh_is_not_refused_as_singular():
    # A clamped cantilever meshed with 700 elements has lambda_min / lambda_max(K) ~ 2e-13:
    # the old test "smallest eigenvalue <= 1e-12 of the largest" called it unrestrained.
    # Restraint is decided by structure now, and the solution is the Hermite one (nodally
    # exact in statics) up to the rounding bound eps * cond(Jacobi-scaled K) ~ 3e-4 (cond
    # grows like n^4: 6.8e11 at 600 elements); measured error of the tip deflection PL^3/3EI
    # ~2e-5, both BLAS thread settings; tolerance 3e-3.
    model = fem.from_chain(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), elements_per_member=700)
    w = np.linalg.eigvalsh(model.K)
    assert w[0] < 1e-12 * w[-1]
    u = model.static([tm.PointLoad(at=1, F=1.0)])
    assert abs(model.point_displacements(u)[-1, 0] * 3 - 1) < 3e-3


def _ritz_rtol(s, md, k):
    """Rounding bound of mode k's frequency (Rayleigh-Ritz on the stored matrices): m eps
    |x|^T |K| |x| / (x^T K x) relative on lambda, m = 6 non-zeros per row, half on omega."""
    x = md.shapes[:, k]
    return 0.5 * 6 * np.finfo(float).eps * (np.abs(x) @ np.abs(s.K) @ np.abs(x)) / (x @ s.K @ x)


@pytest.mark.slow
def test_fine_mesh_of_1000_elements_is_accepted_and_exact():
    # fem.beam(1, 1, 1, 1000) was refused by a cond(M) > 1e10 test (M of a fine mesh spans
    # l^3 / 420 to 156 l / 420).  Reference: cantilever beta_n L (brentq roots); the h^4 mesh
    # error at 1000 elements is ~1e-13, so what remains is the eigenvalue rounding, bounded
    # by the Ritz bound above (2.6e-3 for mode 1 .. 2.2e-6 for mode 4); measured 1.1e-6 /
    # 3.2e-6 for mode 1 (the two BLAS thread settings), <= 3e-8 for modes 2-4.
    s = fem.beam(1.0, 1.0, 1.0, 1000)
    md = vk.modes(s)
    exact = _cantilever_bl(4) ** 2
    for k in range(4):
        assert abs(md.omega[k] / exact[k] - 1) < _ritz_rtol(s, md, k)


def test_heavy_tip_mass_is_accepted_and_converges_to_mstmm():
    # fem.beam(..., tip_mass=100) (M spanning 100 kg to l^3/420) was refused as badly
    # conditioned.  Reference: tm.modes of Beam + LumpedMass(100) (exact).  Modes 2-4 converge
    # like h^4 (ratio 12 .. 20 per halving; measured 15.5 .. 16.0), and at 400 elements lie
    # within their Ritz rounding bounds (3e-6 .. 8e-8; measured <= 4e-9).  Mode 1, the mass on
    # the beam as a spring, has a mesh error of 1.2e-11 at 8 elements (falling like h^4) and
    # then only rounding: within 1e-10 + its Ritz bound (1.2e-11 at 8 .. 6.4e-5 at 400
    # elements; measured 1.2e-11, 1.9e-12, 5.8e-12, and 5.7e-8 / 4.4e-8 at 400 under the two
    # BLAS thread settings).
    exact = np.asarray(tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=100.0)]), n=4).omega)
    errs = {}
    for n in (8, 16, 32, 400):
        s = fem.beam(1.0, 1.0, 1.0, n, tip_mass=100.0)
        md = vk.modes(s)
        errs[n] = md.omega[:4] / exact - 1
        assert abs(errs[n][0]) < 1e-10 + _ritz_rtol(s, md, 0)
        if n == 400:
            assert np.all(np.abs(errs[n][1:]) < [_ritz_rtol(s, md, k) for k in (1, 2, 3)])
    for coarse, fine in ((errs[8], errs[16]), (errs[16], errs[32])):
        ratio = coarse[1:] / fine[1:]
        assert np.all((ratio > 12) & (ratio < 20)), ratio


@pytest.mark.parametrize("build", [
    lambda: fem.beam(1.0, 1.0, 1e-120, 4),          # EI / l^3 = 1e362 (was a raw ZeroDivisionError)
    lambda: fem.beam(1e300, 1.0, 1e-3, 4),          # EI / l^3 = 1e311
    lambda: fem.beam(1.0, 1e-200, 1e-60, 2),        # rhoA l^3 = 1e-380
    lambda: fem.rod(1.0, 1.0, 1e-310, 2),           # EA / l beyond the double range
])
def test_element_matrices_outside_the_double_range_are_refused_by_name(build):
    # reference: the entries of the element matrices are EI/l^3 (1, l, l^2) and rhoA l (1, l, l^2)
    # times O(1) numbers; a power of ten beyond +-300 cannot be represented
    with pytest.raises(ParameterError, match=r"element with l=.*outside the range double precision"):
        build()


def test_element_matrices_at_extreme_but_representable_scales_are_exact():
    # reference: k = EI/l^3 [12, ...] computed in exact powers of two (EI = 2^-500, l = 2^100)
    k, m = fem.beam_element(2.0**-500, 2.0**-500, 2.0**100)
    assert k[0, 0] == 12 * 2.0**-800 and m[0, 0] == 156 * 2.0**-400 / 420
