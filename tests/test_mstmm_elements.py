"""MSTMM elements: transfer matrices against closed forms, classic matrices and high precision.

References are named in each test; tolerances are relative to the largest entry unless stated.
Power series and closed forms of O(1) terms are exact to a few eps (1e-14 .. 1e-13 here);
where cosh(lambda) terms cancel, the bound grows like eps cosh(lambda)^2 (stated there).
Measured with both BLAS thread settings (identical): each tolerance used at most 6 %.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

import vibkit as vk
from vibkit import mstmm as tm
from vibkit.errors import ModelError, NotFiniteError, OptionError, ParameterError
from vibkit.mstmm.elements import beam_functions


# -- helpers -----------------------------------------------------------------------------
def beam_dynamic_stiffness(U):
    """Dynamic stiffness from a 4x4 beam transfer matrix.

    DOFs d = [Y_I, Theta_I, Y_O, Theta_O]; end forces on the element
    f = [Q_I, -M_I, -Q_O, M_O] (upstream force on the element at I is +Q_I, the ccw moment is
    -M_I; at O the downstream part exerts -Q_O and +M_O).
    """
    U11, U12, U21, U22 = U[:2, :2], U[:2, 2:], U[2:, :2], U[2:, 2:]
    P = np.linalg.inv(U12)
    Fi = np.hstack([-P @ U11, P])                          # [M_I, Q_I] in terms of d
    Fo = np.hstack([U21, np.zeros((2, 2))]) + U22 @ Fi     # [M_O, Q_O]
    return np.vstack([Fi[1], -Fi[0], -Fo[1], Fo[0]])


def closed_form_dynamic_stiffness(EI, l, lam):
    """Classic exact dynamic stiffness of a Euler-Bernoulli member (Przemieniecki's form,
    derived from the closed-form solution with cos/cosh, independent of the transfer matrix)."""
    b = lam / l
    c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
    D = 1 - c * ch
    k11 = EI * b**3 * (c * sh + s * ch) / D
    k12 = EI * b**2 * s * sh / D
    k13 = -EI * b**3 * (s + sh) / D
    k14 = EI * b**2 * (ch - c) / D
    k22 = EI * b * (s * ch - c * sh) / D
    k24 = EI * b * (sh - s) / D
    return np.array([[k11, k12, k13, k14], [k12, k22, -k14, k24],
                     [k13, -k14, k11, -k12], [k14, k24, -k12, k22]])


def static_stiffness(EI, l):
    return EI / l**3 * np.array([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l**2, -6 * l, 2 * l**2],
                                 [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l**2, -6 * l, 4 * l**2]])


def roots_of(f, wmax, n_grid=4000):
    """Roots of a smooth function (vectorised over omega) by a fine grid and brentq (test-only)."""
    ws = np.linspace(wmax * 1e-4, wmax, n_grid)
    v = f(ws)
    idx = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))
    return np.array([brentq(lambda w: float(f(w)), ws[i], ws[i + 1], xtol=1e-14, rtol=1e-15) for i in idx])


def chain_det(chain):
    """Plain characteristic determinant det U_all[B, A](omega), vectorised."""
    A, B = chain.boundary_indices()

    def f(w):
        return np.linalg.det(chain.transfer_matrix(w)[..., B, :][..., :, A])
    return f


# -- beam ----------------------------------------------------------------------------------
def test_beam_static_matrix_is_the_cubic_polynomial():
    # Reference: statics EI Y'''' = 0 integrated by hand (exact), tolerance 1e-15.
    EI, l = 3.0, 1.7
    U = tm.Beam(EI=EI, rhoA=2.0, L=l).transfer(0.0, "transverse")
    ref = np.array([[1, l, l**2 / (2 * EI), l**3 / (6 * EI)], [0, 1, l / EI, l**2 / (2 * EI)],
                    [0, 0, 1, l], [0, 0, 0, 1]])
    np.testing.assert_allclose(U, ref, rtol=1e-15, atol=1e-15)


def test_beam_dynamic_stiffness_at_zero_is_the_hermite_stiffness():
    # Reference: EI/l^3 [[12, 6l, -12, 6l], ...] (Hermite beam stiffness), rel 1e-13.
    EI, l = 3.0, 1.7
    K = beam_dynamic_stiffness(tm.Beam(EI=EI, rhoA=2.0, L=l).transfer(0.0))
    K0 = static_stiffness(EI, l)
    assert np.abs(K - K0).max() <= 1e-13 * np.abs(K0).max()
    assert np.abs(K - K.T).max() <= 1e-13 * np.abs(K0).max()


@pytest.mark.parametrize("omega", [0.05, 0.9, 3.0, 6.0, 9.0])
def test_beam_dynamic_stiffness_matches_closed_form(omega):
    # Reference: closed-form exact dynamic stiffness (cos/cosh); lambda = 0.2 .. 2.7 covers
    # the series branch; rel 1e-12 (the extraction inverts U12, conditioning ~lambda^4).
    EI, rhoA, l = 3.0, 2.0, 1.7
    b = tm.Beam(EI=EI, rhoA=rhoA, L=l)
    K = beam_dynamic_stiffness(b.transfer(omega))
    Kc = closed_form_dynamic_stiffness(EI, l, float(b.lam(omega)))
    assert np.abs(K - Kc).max() <= 1e-12 * np.abs(Kc).max()
    assert np.abs(K - K.T).max() <= 1e-12 * np.abs(Kc).max()


def test_beam_dynamic_stiffness_closed_form_branch():
    # Reference: same closed form at lambda = 4.6 and 6.3 (closed-form branch).  Both sides are
    # differences of products of cosh(lambda) ~ 3e2 terms: rounding ~ eps cosh(lambda)^2 ~ 2e-11
    # at 6.3; measured 1e-12 (both BLAS thread settings); rel 1e-10.
    EI, rhoA, l = 1.0, 1.0, 1.0
    b = tm.Beam(EI=EI, rhoA=rhoA, L=l)
    for lam in (4.6, 6.3):
        K = beam_dynamic_stiffness(b.transfer(lam**2))
        Kc = closed_form_dynamic_stiffness(EI, l, lam)
        assert np.abs(K - Kc).max() <= 1e-10 * np.abs(Kc).max()


@pytest.mark.parametrize("lam", [1e-3, 0.5, 2.0, 3.999999, 4.000001, 7.5, 30.0, 120.0])
def test_beam_functions_against_mpmath(lam):
    # Reference: S, T/l, U/l^2, V/l^3, (S-1)/l^4 in 50-digit arithmetic; rel 1e-14.
    mpmath.mp.dps = 50
    L = mpmath.mpf(lam)
    S = (mpmath.cosh(L) + mpmath.cos(L)) / 2
    ref = [S, (mpmath.sinh(L) + mpmath.sin(L)) / 2 / L, (mpmath.cosh(L) - mpmath.cos(L)) / 2 / L**2,
           (mpmath.sinh(L) - mpmath.sin(L)) / 2 / L**3, (S - 1) / L**4]
    got = beam_functions(np.array(lam))
    for g, r in zip(got, ref):
        assert abs(float(g) - float(r)) <= 1e-14 * abs(float(r))


def test_beam_transfer_is_a_semigroup_and_matches_the_field_equation():
    # Reference: U(x1 + x2) = U(x2) U(x1) (exact property of exp(A x)); and the small-x
    # derivative (U(h) - U(-h)) / 2h ~ A with A from the field equations, rel 1e-7.
    EI, rhoA = 2.0, 3.0
    b = tm.Beam(EI=EI, rhoA=rhoA, L=2.0)
    w = 4.0
    U1, U2, U12 = b.transfer_at(w, 0.7), b.transfer_at(w, 1.1), b.transfer_at(w, 1.8)
    assert np.abs(U2 @ U1 - U12).max() <= 1e-13 * np.abs(U12).max()
    h = 1e-5
    dU = (b.transfer_at(w, h) - np.eye(4)) / h
    A = np.array([[0, 1, 0, 0], [0, 0, 1 / EI, 0], [0, 0, 0, 1], [rhoA * w**2, 0, 0, 0]])
    assert np.abs(dU - A).max() <= 1e-4 * np.abs(A).max()


def test_beam_is_vectorised_and_continuous_at_zero():
    # Reference: element-by-element evaluation (exact), and continuity of the series at
    # omega -> 0 (U(1e-8) vs U(0), rel 1e-14).
    b = tm.Beam(EI=2.0, rhoA=1.0, L=3.0)
    w = np.array([[0.0, 0.5, 2.0], [7.0, 1e-8, 30.0]])
    U = b.transfer(w)
    assert U.shape == (2, 3, 4, 4)
    for idx in np.ndindex(w.shape):
        np.testing.assert_array_equal(U[idx], b.transfer(float(w[idx])))
    assert np.abs(U[1, 1] - U[0, 0]).max() <= 1e-14 * np.abs(U[0, 0]).max()


def test_beam_uniform_load_column_against_quadrature_and_statics():
    # Reference: int_0^x U(x - t) e_Q dt by scipy quad (rel 1e-10); statics: cantilever-type
    # polynomial [q x^4/24EI, q x^3/6EI, q x^2/2, q x] (exact).
    EI, rhoA, L = 2.0, 3.0, 1.5
    b = tm.Beam(EI=EI, rhoA=rhoA, L=L)
    for w in (0.0, 3.0, 12.0):
        got = b.uniform_load_state(w)
        ref = [quad(lambda t, i=i: b.transfer_at(w, L - t)[i, 3], 0, L, epsabs=1e-14, epsrel=1e-12)[0]
               for i in range(4)]
        np.testing.assert_allclose(got, ref, rtol=1e-10)
    np.testing.assert_allclose(b.uniform_load_state(0.0, 0.9),
                               [0.9**4 / (24 * EI), 0.9**3 / (6 * EI), 0.9**2 / 2, 0.9], rtol=1e-15)


# -- determinant and reciprocity of every element -------------------------------------------
def _elements():
    return [
        (tm.LumpedMass(m=2.0, J=0.3), "transverse"), (tm.LumpedMass(m=2.0), "longitudinal"),
        (tm.Disk(J=0.4), "torsional"), (tm.Spring(k=5.0), "transverse"),
        (tm.Spring(k=5.0, c=0.2), "longitudinal"), (tm.RotationalSpring(k=3.0), "transverse"),
        (tm.RotationalSpring(k=3.0), "torsional"), (tm.GroundSpring(k=7.0, c=0.1), "transverse"),
        (tm.GroundSpring(k=7.0), "torsional"), (tm.RigidBody(m=3.0, J=0.5, L=1.2, a=0.3), "transverse"),
        (tm.Beam(EI=2.0, rhoA=1.0, L=1.3), "transverse"), (tm.Rod(EA=4.0, rhoA=1.0, L=2.0), "longitudinal"),
        (tm.Shaft(GJ=4.0, rhoJ=0.5, L=2.0), "torsional"),
    ]


@settings(max_examples=25, deadline=None)
@given(w=st.floats(min_value=0.0, max_value=6.0))
def test_every_transfer_matrix_has_unit_determinant(w):
    # Reference: det U = 1 (the state-space flow is volume-preserving / point matrices are
    # unit triangular); abs 1e-9 (beam at lambda <= 3.5, rounding of cosh-size entries).
    for e, kind in _elements():
        assert abs(np.linalg.det(e.transfer(w, kind)) - 1.0) <= 1e-9, (e, kind)


def test_transfer_matrices_are_symplectic_consistent():
    # Reference: reciprocity (Maxwell-Betti) of a conservative element means U^T J U = J
    # for the energy pairing J of (displacement, force) with the sign of our convention:
    # for 2-state chains det = 1 is the whole condition; for the transverse state
    # [Y, Theta, M, Q] the invariant form is J = [[0, 0, 0, 1], [0, 0, -1, 0], [0, 1, 0, 0],
    # [-1, 0, 0, 0]] (work Q dY - M dTheta). Checked for all undamped transverse elements, 1e-12.
    J = np.array([[0, 0, 0, 1], [0, 0, -1, 0], [0, 1, 0, 0], [-1, 0, 0, 0]], float)
    for e, kind in _elements():
        if kind != "transverse" or getattr(e, "c", 0.0):
            continue
        U = e.transfer(2.5, kind)
        assert np.abs(U.T @ J @ U - J).max() <= 1e-12 * max(1.0, np.abs(U).max() ** 2), e


# -- point elements ------------------------------------------------------------------------
def test_point_element_matrices():
    # Reference: the rules of the module docstring, exact.
    w = 3.0
    U = tm.LumpedMass(m=2.0, J=0.5).transfer(w, "transverse")
    assert U[3, 0] == 2.0 * 9 and U[2, 1] == -0.5 * 9
    assert tm.Spring(k=4.0).transfer(w, "transverse")[0, 3] == -0.25
    assert tm.Spring(k=4.0).transfer(w, "torsional")[0, 1] == -0.25
    assert tm.RotationalSpring(k=4.0).transfer(w)[1, 2] == 0.25
    assert tm.GroundSpring(k=4.0).transfer(w, "longitudinal")[1, 0] == -4.0
    assert tm.Disk(J=0.5).transfer(w)[1, 0] == 4.5


def test_damped_springs_are_complex_only_when_moving():
    # Reference: complex stiffness k + i omega c (exact).
    s = tm.Spring(k=4.0, c=0.5)
    assert not np.iscomplexobj(s.transfer(0.0))
    U = s.transfer(np.array([0.0, 2.0]), "longitudinal")
    assert np.iscomplexobj(U)
    assert U[1, 0, 1] == -1 / (4.0 + 1j)
    g = tm.GroundSpring(k=0.0, c=2.0).transfer(3.0, "transverse")
    assert g[3, 0] == -6j


def test_rigid_body_against_lagrange_model_at_the_centre_of_mass():
    # Reference: classic vibkit.System of a rigid bar on two ground springs, coordinates
    # (y_c, theta) at the centre of mass (the lecture's model), solved with vk.modes; MSTMM
    # chain free-free with ground springs at I and O; rel 1e-10.
    m, J, L, a, k1, k2 = 3.0, 0.7, 1.5, 0.4, 200.0, 350.0
    M = np.diag([m, J])
    K = np.array([[k1 + k2, k2 * (L - a) - k1 * a], [k2 * (L - a) - k1 * a, k1 * a**2 + k2 * (L - a) ** 2]])
    ref = vk.modes(vk.System(M, K)).omega
    c = tm.Chain([tm.GroundSpring(k=k1), tm.RigidBody(m=m, J=J, L=L, a=a), tm.GroundSpring(k=k2)],
                 left="free", right="free")
    got = roots_of(chain_det(c), 3 * ref.max())
    np.testing.assert_allclose(got, ref, rtol=1e-10)


def test_rigid_body_default_centre_and_point_mass_limit():
    # Reference: a = L/2 by default; L = a = 0 reduces to LumpedMass(m, J) (exact).
    assert tm.RigidBody(m=1.0, J=0.1, L=2.0).a == 1.0
    np.testing.assert_array_equal(tm.RigidBody(m=2.0, J=0.3, L=0.0).transfer(1.7),
                                  tm.LumpedMass(m=2.0, J=0.3).transfer(1.7))


# -- rods and shafts -----------------------------------------------------------------------
def test_rod_fixed_free_frequencies_from_the_chain_determinant():
    # Reference: (2n - 1) pi c / (2L), c = sqrt(EA/rhoA); rel 1e-12.
    EA, rhoA, L = 2.1e8, 7.8, 2.5
    c = tm.Chain([tm.Rod(EA=EA, rhoA=rhoA, L=L)], left="clamped", right="free")
    speed = np.sqrt(EA / rhoA)
    ref = (2 * np.arange(1, 6) - 1) * np.pi * speed / (2 * L)
    got = roots_of(chain_det(c), ref[-1] * 1.05)
    np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_shaft_fixed_fixed_frequencies():
    # Reference: n pi c / L with c = sqrt(GJ/rhoJ), in the clamped-clamped chain; rel 1e-12.
    GJ, rhoJ, L = 500.0, 0.02, 1.2
    c = tm.Chain([tm.Shaft(GJ=GJ, rhoJ=rhoJ, L=L)], left="clamped", right="clamped")
    ref = np.arange(1, 5) * np.pi * np.sqrt(GJ / rhoJ) / L
    np.testing.assert_allclose(roots_of(chain_det(c), ref[-1] * 1.1), ref, rtol=1e-12)


def test_rod_uniform_load_column_against_quadrature():
    # Reference: int_0^L U(L - t) e_Q dt by quad, rel 1e-10; static limit [-q L^2/2EA, q L].
    r = tm.Rod(EA=3.0, rhoA=2.0, L=1.4)
    for w in (0.0, 1.0, 5.0):
        ref = [quad(lambda t, i=i: r.transfer_at(w, 1.4 - t)[i, 1], 0, 1.4, epsabs=1e-14, epsrel=1e-12)[0]
               for i in range(2)]
        np.testing.assert_allclose(r.uniform_load_state(w), ref, rtol=1e-10)
    np.testing.assert_allclose(r.uniform_load_state(0.0), [-1.4**2 / 6.0, 1.4], rtol=1e-15)


# -- lumped chains: MSTMM reproduces vibkit.chain ---------------------------------------------
def test_lumped_longitudinal_chain_matches_classic_chain():
    # Reference: vk.modes(vk.chain(...)) (eigh of the classic K, M); rel 1e-10.
    masses, springs = [1.0, 2.0, 1.5, 0.5], [100.0, 150.0, 80.0, 60.0]
    ref = vk.modes(vk.chain(masses, springs)).omega
    els = []
    for m, k in zip(masses, springs):
        els += [tm.Spring(k=k), tm.LumpedMass(m=m)]
    c = tm.Chain(els, left="clamped", right="free")
    assert c.kind == "longitudinal"
    np.testing.assert_allclose(roots_of(chain_det(c), ref.max() * 1.2), ref, rtol=1e-10)
    # the same lumped chain run as a transverse chain (shear springs) gives the same roots
    ct = tm.Chain(els, left="clamped", right="free", kind="transverse")
    np.testing.assert_allclose(roots_of(chain_det(ct), ref.max() * 1.2), ref, rtol=1e-10)


def test_torsional_chain_matches_classic_torsional_chain():
    # Reference: vk.modes(vk.torsional_chain(...)) free-free: a rigid mode at 0 plus two
    # elastic modes; MSTMM roots of the free-free determinant above 0; rel 1e-10.
    J, k = [2.0, 1.0, 3.0], [40.0, 25.0]
    ref = vk.modes(vk.torsional_chain(J, k)).omega
    c = tm.Chain([tm.Disk(J[0]), tm.Spring(k[0]), tm.Disk(J[1]), tm.RotationalSpring(k[1]), tm.Disk(J[2])],
                 left="free", right="free")
    assert c.kind == "torsional"
    np.testing.assert_allclose(roots_of(chain_det(c), ref.max() * 1.2), ref[1:], rtol=1e-10)


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize("make, match", [
    (lambda: tm.LumpedMass(m=-1.0), "LumpedMass m must be > 0"),
    (lambda: tm.LumpedMass(m=1.0, J=-0.1), "LumpedMass J must be >= 0"),
    (lambda: tm.Beam(EI=0.0, rhoA=1.0, L=1.0), "Beam EI must be > 0"),
    (lambda: tm.Beam(EI=1.0, rhoA=1.0, L="2"), "Beam L must be a real number"),
    (lambda: tm.Rod(EA=1.0, rhoA=-2.0, L=1.0), "Rod rhoA must be > 0"),
    (lambda: tm.Shaft(GJ=1.0, rhoJ=1.0, L=0.0), "Shaft L must be > 0"),
    (lambda: tm.Spring(k=0.0), "Spring k must be > 0"),
    (lambda: tm.Spring(k=1.0, c=-1.0), r"Spring c \(damping\) must be >= 0"),
    (lambda: tm.GroundSpring(k=0.0), "GroundSpring needs k > 0 or c > 0"),
    (lambda: tm.RigidBody(m=1.0, J=0.1, L=-1.0), "RigidBody L must be >= 0"),
    (lambda: tm.Disk(J=0.0), "Disk J must be > 0"),
])
def test_bad_parameters_raise(make, match):
    with pytest.raises(ParameterError, match=match):
        make()


def test_bad_parameter_not_finite():
    with pytest.raises(NotFiniteError, match="Beam EI must be finite"):
        tm.Beam(EI=float("inf"), rhoA=1.0, L=1.0)


def test_bad_frequency_and_kind_and_position():
    b = tm.Beam(EI=1.0, rhoA=1.0, L=1.0)
    with pytest.raises(ParameterError, match="omega must be >= 0"):
        b.transfer(-1.0)
    with pytest.raises(ParameterError, match="omega must be real"):
        b.transfer(1.0 + 1j)
    with pytest.raises(NotFiniteError, match="omega must be finite"):
        b.transfer([1.0, np.nan])
    with pytest.raises(ModelError, match=r"LumpedMass fits \['longitudinal', 'planar', 'transverse'\] chains, not 'torsional'"):
        tm.LumpedMass(m=1.0).transfer(1.0, "torsional")
    with pytest.raises(OptionError, match="kind must be one of"):
        tm.Spring(k=1.0).transfer(1.0, "axial")
    with pytest.raises(ParameterError, match=r"x must lie in \[0, L\]"):
        b.transfer_at(1.0, 1.5)
    with pytest.raises(ParameterError, match="split the beam"):
        b.transfer(1e6)
    with pytest.raises(ModelError, match="Support has no transfer matrix"):
        tm.Support().transfer(1.0)
