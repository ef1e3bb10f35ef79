"""Static, steady-state and periodic response of MSTMM chains.

Every test names its reference (closed form, classic matrices, FEM, modal sum, equilibrium)
and its tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError, ShapeError, SingularStiffnessError

EI, RHOA, L = 2.0e6, 30.0, 3.0


def beam(L=L, EI=EI, rhoA=RHOA):
    return tm.Beam(EI=EI, rhoA=rhoA, L=L)


# -- statics of single beams ----------------------------------------------------------------
@pytest.mark.parametrize("n", [1, 3])
def test_cantilever_tip_load(n):
    # Reference: Y(L) = P L^3 / 3EI, Theta(L) = P L^2 / 2EI, wall reaction -P and moment -P L
    # (clockwise); inside: Y(x) = P x^2 (3L - x) / 6EI; rel 1e-13.
    P = 1000.0
    c = tm.Chain([beam(L / n) for _ in range(n)])
    s = tm.static_response(c, loads=[tm.PointLoad(at=n, F=P)])
    assert s.kind == "static" and s.states.shape == (n + 1, 4) and not np.iscomplexobj(s.states)
    assert abs(s.Y[-1] / (P * L**3 / (3 * EI)) - 1) < 1e-13
    assert abs(s.Theta[-1] / (P * L**2 / (2 * EI)) - 1) < 1e-13
    np.testing.assert_allclose(s.M, P * (L - s.x), rtol=1e-13, atol=1e-10)
    (r,) = s.reactions
    assert r.where == "left" and abs(r.force + P) < 1e-10 and abs(r.moment + P * L) < 1e-9
    x = np.linspace(0, L / n, 7)
    Y = s.at(n - 1, x)[0]
    X = L - L / n + x
    np.testing.assert_allclose(Y, P * X**2 * (3 * L - X) / (6 * EI), rtol=1e-13)


def test_cantilever_tip_moment_and_uniform_load():
    # Reference: tip moment C (ccw): Y(L) = C L^2 / 2EI; uniform q: Y(L) = q L^4 / 8EI,
    # Theta(L) = q L^3 / 6EI; rel 1e-13.
    C, q = 500.0, -200.0
    c = tm.Chain([beam()])
    s = tm.static_response(c, loads=[tm.PointLoad(at=1, M=C)])
    assert abs(s.Y[-1] / (C * L**2 / (2 * EI)) - 1) < 1e-13
    s = tm.static_response(c, loads=[tm.UniformLoad(element=0, q=q)])
    assert abs(s.Y[-1] / (q * L**4 / (8 * EI)) - 1) < 1e-13
    assert abs(s.Theta[-1] / (q * L**3 / (6 * EI)) - 1) < 1e-13


def test_simply_supported_uniform_load_deflection_line():
    # Reference: Y(x) = q x (L^3 - 2 L x^2 + x^3) / 24EI (5 q L^4 / 384EI at mid-span),
    # M(x) = -q x (L - x) / 2 sign-adjusted: EI Y'' = q x (x - L) / 2; rel 1e-12.
    q = -150.0
    c = tm.Chain([beam()], left="pinned", right="pinned")
    s = tm.static_response(c, loads=[tm.UniformLoad(element=0, q=q)])
    assert abs(float(s.at(0, L / 2)[0]) / (5 * q * L**4 / (384 * EI)) - 1) < 1e-13
    x = np.linspace(0, L, 31)
    Y, Theta, M, Q = s.at(0, x)
    np.testing.assert_allclose(Y, q * x * (L**3 - 2 * L * x**2 + x**3) / (24 * EI), rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(M, q * x * (x - L) / 2, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(Q, q * (x - L / 2), rtol=1e-12, atol=1e-9)
    forces = [r.force for r in s.reactions]
    np.testing.assert_allclose(forces, [-q * L / 2] * 2, rtol=1e-13)


def test_clamped_clamped_and_propped_cantilever_reactions():
    # Reference: clamped-clamped uniform load: R = qL/2, fixed-end moments qL^2/12;
    # propped cantilever: R_clamped = 5qL/8, R_prop = 3qL/8, M_clamped = qL^2/8; rel 1e-12.
    q = -100.0
    cc = tm.static_response(tm.Chain([beam()], left="clamped", right="clamped"),
                            loads=[tm.UniformLoad(element=0, q=q)])
    (a, b) = cc.reactions
    np.testing.assert_allclose([a.force, b.force], [-q * L / 2] * 2, rtol=1e-12)
    np.testing.assert_allclose([a.moment, b.moment], [-q * L**2 / 12, q * L**2 / 12], rtol=1e-12)
    for chain in (tm.Chain([beam()], left="clamped", right="pinned"),
                  tm.Chain([beam(), tm.Support()], left="clamped", right="free")):
        p = tm.static_response(chain, loads=[tm.UniformLoad(element=0, q=q)])
        (a, b) = p.reactions
        np.testing.assert_allclose([a.force, b.force, a.moment], [-5 * q * L / 8, -3 * q * L / 8, -q * L**2 / 8],
                                   rtol=1e-12)


def test_rod_and_shaft_statics():
    # Reference: rod fixed-free tip force X(L) = F L / EA, self-weight along the axis
    # X(L) = q L^2 / 2EA; shaft tip torque Theta(L) = T L / GJ; rel 1e-13.
    EA, GJ = 3.0e7, 5.0e4
    r = tm.Chain([tm.Rod(EA=EA, rhoA=2.0, L=2.0)])
    assert abs(tm.static_response(r, loads=[tm.PointLoad(at=1, F=10.0)]).X[-1] / (10.0 * 2.0 / EA) - 1) < 1e-13
    s = tm.static_response(r, loads=[tm.UniformLoad(element=0, q=5.0)])
    assert abs(s.X[-1] / (5.0 * 4.0 / (2 * EA)) - 1) < 1e-13
    assert abs(s.Qx[0] + 10.0) < 1e-12 and abs(s.reactions[0].force + 10.0) < 1e-12
    sh = tm.Chain([tm.Shaft(GJ=GJ, rhoJ=0.1, L=1.5)])
    assert abs(tm.static_response(sh, loads=[tm.PointLoad(at=1, F=7.0)]).Theta_x[-1] / (7.0 * 1.5 / GJ) - 1) < 1e-13


# -- gun barrel: stepped beam under self-weight on two supports -------------------------------
def gun_barrel():
    """Stepped barrel (steel), pinned at the breech end, front cradle Support, muzzle overhang."""
    E, rho, g = 2.06e11, 7850.0, 9.81
    sections = [(0.6, 0.30, 0.12), (0.9, 0.22, 0.12), (1.6, 0.18, 0.12), (1.9, 0.16, 0.12)]  # L, D, d
    beams = [tm.Beam(EI=E * np.pi * (D**4 - d**4) / 64, rhoA=rho * np.pi * (D**2 - d**2) / 4, L=Ls)
             for Ls, D, d in sections]
    chain = tm.Chain([beams[0], beams[1], tm.Support(), beams[2], beams[3]], left="pinned", right="free")
    loads = [tm.UniformLoad(element=i, q=-b.rhoA * g) for i, b in zip((0, 1, 3, 4), beams)]
    return chain, loads, beams


def test_gun_barrel_reactions_by_equilibrium():
    # Reference: statically determinate: moment equilibrium about the breech pin gives the
    # cradle reaction R2 = sum(W_i x_i) / a, R1 = W - R2 (exact); rel 1e-12.
    chain, loads, beams = gun_barrel()
    s = tm.static_response(chain, loads=loads)
    x = chain.point_positions()
    W = np.array([b.rhoA * 9.81 * b.L for b in beams])
    xc = np.array([x[0] + beams[0].L / 2, x[1] + beams[1].L / 2, x[3] + beams[2].L / 2, x[4] + beams[3].L / 2])
    a = x[2]
    R2 = W @ xc / a
    (left, support) = s.reactions
    np.testing.assert_allclose([left.force, support.force], [W.sum() - R2, R2], rtol=1e-12)
    assert support.where == "Support (element 2)"
    assert s.Y[0] == 0 and abs(s.Y[2]) < 1e-16 and abs(s.Y[3]) < 1e-16
    assert abs(s.M[-1]) < 1e-9 and abs(s.M[0]) < 1e-9
    assert s.Y[-1] < 0                                          # the muzzle droops


def test_gun_barrel_against_fem_nodal_values():
    # Reference: Hermite FEM with consistent loads is nodally exact in statics (8 elements per
    # member): Y and Theta at every point, and inside the members at the FEM nodes; rel 1e-10.
    chain, loads, _ = gun_barrel()
    s = tm.static_response(chain, loads=loads)
    model = fem.from_chain(chain, elements_per_member=8)
    u = model.static(loads)
    pd = model.point_displacements(u)
    scale = np.abs(s.Y).max()
    np.testing.assert_allclose(pd[:, 0], s.Y, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(pd[:, 1], s.Theta, rtol=0, atol=1e-10 * np.abs(s.Theta).max())
    u_all = model.T @ u
    xs = model.x_all[0::2]
    along_x, along = s.along(n_per_element=8)
    inside = np.interp(xs, along_x, along[0])     # FEM nodes coincide with the samples
    np.testing.assert_allclose(u_all[0::2], inside, rtol=0, atol=1e-10 * scale)


# -- steady-state harmonic response ---------------------------------------------------------
def cantilever_receptance(Omega):
    """Closed form from the general solution of EI Y'''' = rhoA Omega^2 Y with Y(0) = Y'(0) = 0,
    Y''(L) = 0, EI Y'''(L) = -F: Y(L)/F = (sin l cosh l - cos l sinh l) / (EI b^3 (1 + cos l cosh l))."""
    b = (RHOA * Omega**2 / EI) ** 0.25
    lam = b * L
    return (np.sin(lam) * np.cosh(lam) - np.cos(lam) * np.sinh(lam)) / (EI * b**3 * (1 + np.cos(lam) * np.cosh(lam)))


@pytest.mark.parametrize("lam", [0.3, 1.0, 3.0, 6.5, 12.0, 30.0, 60.0, 100.0])
def test_cantilever_tip_receptance_closed_form(lam):
    # Reference: closed form above; rel 1e-11 up to lambda = 100 (plain forward propagation
    # of a single beam loses digits like e^lambda; the segment-wise solve does not).
    Omega = (lam / L) ** 2 * np.sqrt(EI / RHOA)
    h = tm.steady_state(tm.Chain([beam()]), Omega, loads=[tm.PointLoad(at=1, F=1.0)])
    assert np.iscomplexobj(h.states)
    ref = cantilever_receptance(Omega)
    assert abs(h.Y[-1] - ref) <= 1e-11 * abs(ref)


def _cantilever_lambdas(n):
    """Roots of 1 + cos l cosh l = 0, written as cos l + 1/cosh l = 0 (well conditioned)."""
    f = lambda x: np.cos(x) + 1 / np.cosh(x)
    return np.array([brentq(f, (r - 0.5) * np.pi - 0.5, (r - 0.5) * np.pi + 0.5, xtol=1e-15) for r in range(1, n + 1)])


@pytest.mark.parametrize("ratio", [0.4, 1.7, 4.2])
def test_cantilever_receptance_against_modal_sum_and_fem(ratio):
    # References: (1) modal sum with static correction (mode acceleration):
    # alpha = L^3/3EI + sum_r phi_r(L)^2/(rhoA L) [1/(w_r^2 - W^2) - 1/w_r^2], phi_r(L)^2 = 4 for
    # int phi^2 = L; 40 roots by brentq, then (r - 1/2) pi for r = 41 .. 20000 (exact to
    # e^-lambda_r < 1e-50), tail beyond ~W^2 / w_20000^4: rel 1e-10 (measured <= 1.3e-14).
    # (2) Hermite FEM with 64 elements, (K - W^2 M)^-1 at the tip: the h^4 discretisation
    # error, measured 2.1e-7 at W = 4.2 w_1 (identical under both BLAS thread settings): 3e-6.
    lams = np.concatenate([_cantilever_lambdas(40), (np.arange(41, 20001) - 0.5) * np.pi])
    w = (lams / L) ** 2 * np.sqrt(EI / RHOA)
    Omega = ratio * w[0]
    h = tm.steady_state(tm.Chain([beam()]), Omega, loads=[tm.PointLoad(at=1, F=1.0)])
    modal = L**3 / (3 * EI) + np.sum(4 / (RHOA * L) * (1 / (w**2 - Omega**2) - 1 / w**2))
    assert abs(h.Y[-1].real / modal - 1) < 1e-10 and abs(h.Y[-1].imag) == 0
    s = fem.beam(EI, RHOA, L, 64)
    F = np.zeros(s.n)
    F[s.dofs.index("Y@p1")] = 1.0
    X = np.linalg.solve(s.K - Omega**2 * s.M, F)
    assert abs(X[s.dofs.index("Y@p1")] / modal - 1) < 3e-6


def _damped_lumped_pair():
    """The same damped 3-mass chain, fixed-free, as a classic System and an MSTMM Chain."""
    m, k, c = [1.0, 2.0, 1.5], [100.0, 150.0, 80.0], [0.5, 0.2, 0.8]
    els = []
    for mi, ki, ci in zip(m, k, c):
        els += [tm.Spring(k=ki, c=ci), tm.LumpedMass(m=mi)]
    return vk.chain(m, k, dampers=c), tm.Chain(els)


def test_damped_lumped_chain_equals_classic_harmonic_response():
    # Reference: vk.harmonic_response of the classic damped chain, i.e.
    # (K - W^2 M + i W C)^-1 F; forces at two masses with a phase; rel 1e-12.
    sys, chain = _damped_lumped_pair()
    F = np.array([0.0, 2.0, 1.0 - 0.5j])
    for Omega in (0.0, 3.0, 7.1, 20.0):
        X = vk.harmonic_response(sys, F, Omega)
        h = tm.steady_state(chain, Omega, loads=[tm.PointLoad(at=4, F=2.0), tm.PointLoad(at=6, F=1.0 - 0.5j)])
        np.testing.assert_allclose(h.X[2::2], X, rtol=1e-12)
    # also through the FEM conversion of the same chain (damping matrix C included)
    np.testing.assert_allclose(fem.from_chain(chain).system.C, sys.C, rtol=0, atol=1e-15)


def test_sweep_cantilever_tip_receptance_closed_form():
    """A 1-D Omega is a frequency sweep: states (n_points, s, nW), r.Y[-1] the tip FRF.

    Reference: the closed-form tip receptance above over 200 frequencies up to lambda = 40,
    off the roots (grid between lambda = 0.2 and 40, never within 1e-3 of a natural
    frequency): rel 1e-10; and each frequency equals the scalar call (rel 1e-12)."""
    lam = np.linspace(0.2, 40.0, 200)
    lam = lam[np.min(np.abs(lam[:, None] / _cantilever_lambdas(13)[None, :] - 1), axis=1) > 1e-3]
    Omega = (lam / L) ** 2 * np.sqrt(EI / RHOA)
    c = tm.Chain([beam()])
    r = tm.steady_state(c, Omega, loads=[tm.PointLoad(at=1, F=1.0)])
    assert r.kind == "sweep" and r.states.shape == (2, 4, Omega.size) and r.Y.shape == (2, Omega.size)
    assert np.array_equal(r.Omega, Omega) and not r.Omega.flags.writeable
    ref = cantilever_receptance(Omega)
    assert np.max(np.abs(r.Y[-1] / ref - 1)) < 1e-10
    for k in (0, 57, Omega.size - 1):
        one = tm.steady_state(c, float(Omega[k]), loads=[tm.PointLoad(at=1, F=1.0)])
        np.testing.assert_allclose(r.states[..., k], one.states, rtol=1e-12, atol=1e-12 * np.abs(one.states).max())
    # inside the beam: a trailing frequency axis; the reaction at the clamp is an FRF too
    assert r.at(0, [0.25, 0.5]).shape == (4, 2, Omega.size)
    np.testing.assert_allclose(r.at(0, 1.0 * L)[0], r.Y[-1], rtol=1e-10)
    assert r.reactions[0].force.shape == Omega.shape
    assert "frequency sweep, " + str(Omega.size) + " frequencies" in repr(r)


def test_sweep_lumped_chain_equals_vk_frf():
    """Damped 3-mass chain swept over 0 .. 30 rad/s (through the resonances, damped):
    reference vk.frf(vk.chain(...)) column of the loaded mass, (K - W^2 M + i W C)^-1, rel 1e-12."""
    m, k, c = [1.0, 2.0, 1.5], [100.0, 150.0, 80.0], [0.5, 0.2, 0.8]
    els = []
    for mi, ki, ci in zip(m, k, c):
        els += [tm.Spring(k=ki, c=ci), tm.LumpedMass(m=mi)]
    W = np.linspace(0.0, 30.0, 301)
    r = tm.steady_state(tm.Chain(els), W, loads=[tm.PointLoad(at=4, F=1.0)])
    H = vk.frf(vk.chain(m, k, dampers=c), W)                          # (3, 3, nW)
    np.testing.assert_allclose(r.X[2::2], H[:, 1, :], rtol=1e-12)


def test_sweep_rejects_bad_frequencies():
    c = tm.Chain([beam()])
    ld = [tm.PointLoad(at=1, F=1.0)]
    with pytest.raises(ShapeError, match="non-empty 1-D array"):
        tm.steady_state(c, np.ones((2, 2)), loads=ld)
    with pytest.raises(ShapeError, match="non-empty 1-D array"):
        tm.steady_state(c, [], loads=ld)
    with pytest.raises(ParameterError, match="Omega must be >= 0; got -1.0"):
        tm.steady_state(c, [1.0, -1.0], loads=ld)
    with pytest.raises(ParameterError, match="Omega=2.0 rad/s is a natural frequency"):
        tm.steady_state(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)]), [1.0, 2.0], loads=ld)


def test_rod_steady_state_closed_form():
    # Reference: fixed-free rod with tip force F: X(L) = F tan(kL) / (EA k); rel 1e-12.
    EA, rhoA, Lr = 2.0e8, 8.0, 1.5
    for Omega in (100.0, 9000.0, 30000.0):
        h = tm.steady_state(tm.Chain([tm.Rod(EA=EA, rhoA=rhoA, L=Lr)]), Omega, loads=[tm.PointLoad(at=1, F=1.0)])
        kk = Omega * np.sqrt(rhoA / EA)
        assert abs(h.X[-1] / (np.tan(kk * Lr) / (EA * kk)) - 1) < 1e-12


def test_resonance_and_unrestrained_statics_raise():
    # Reference: spring-mass k = 4, m = 1 has omega = 2 exactly; cantilever beta L = 1.8751.
    c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    with pytest.raises(ParameterError, match="Omega=2.0 rad/s is a natural frequency of the undamped chain"):
        tm.steady_state(c, 2.0, loads=[tm.PointLoad(at=2, F=1.0)])
    w1 = (1.875104068711961 / L) ** 2 * np.sqrt(EI / RHOA)
    with pytest.raises(ParameterError, match="natural frequency"):
        tm.steady_state(tm.Chain([beam()]), w1, loads=[tm.PointLoad(at=1, F=1.0)])
    # 1e-6 away it is a regular (large) response: X ~ 1/(2 * 1e-6 * k)
    X = tm.steady_state(c, 2.0 * (1 + 1e-6), loads=[tm.PointLoad(at=2, F=1.0)]).X[-1]
    assert abs(X.real * (4.0 - 4.0 * (1 + 1e-6) ** 2) - 1) < 1e-8
    free = tm.Chain([beam()], left="free", right="free")
    with pytest.raises(SingularStiffnessError, match="unrestrained"):
        tm.static_response(free, loads=[tm.PointLoad(at=1, F=1.0)])
    # damping removes the resonance: |X| = F / (c Omega) at Omega = sqrt(k/m)
    d = tm.Chain([tm.Spring(k=4.0, c=0.1), tm.LumpedMass(m=1.0)])
    X = tm.steady_state(d, 2.0, loads=[tm.PointLoad(at=2, F=1.0)]).X[-1]
    assert abs(X - 1 / 0.2j) < 1e-12


# -- periodic steady state ------------------------------------------------------------------
def test_periodic_response_of_sinusoids_is_exact():
    # Reference: sum of harmonic solutions of 1 DOF: x = a0/k + Re sum F_h / (k - m W^2 + i W c)
    # e^{i W t}; rel 1e-12.
    k, m, c = 40.0, 2.0, 0.3
    chain = tm.Chain([tm.Spring(k=k, c=c), tm.LumpedMass(m=m)])
    t = np.linspace(0, 5, 41)
    f = lambda tt: 1.5 + np.cos(2 * tt) + 0.5 * np.sin(6 * tt)
    r = tm.periodic_steady_state(chain, t, loads=[tm.PointLoad(at=2, F=f)], period=np.pi, n_harmonics=5)
    H = lambda W: 1 / (k - m * W**2 + 1j * W * c)
    ref = 1.5 / k + np.real(H(2.0) * np.exp(2j * t)) + 0.5 * np.real(-1j * H(6.0) * np.exp(6j * t))
    np.testing.assert_allclose(r.X[-1], ref, rtol=1e-12, atol=1e-15)
    assert r.states.shape == (3, 2, t.size) and r.kind == "periodic"
    assert "harmonics solved: [0, 1, 3]" in repr(r)        # empty harmonics are skipped


def test_periodic_response_matches_classic_periodic_response():
    # Reference: vk.periodic_response (adaptive Fourier integrals of the classic 3-DOF damped
    # chain) for the smooth load exp(cos(W0 t)) on mass 2 (spectrum decays factorially);
    # 20 harmonics; rel 1e-9 of the largest displacement.
    sys, chain = _damped_lumped_pair()
    T = 1.3
    g = lambda tt: np.exp(np.cos(2 * np.pi * tt / T))
    t = np.linspace(0, 2 * T, 25)
    r = tm.periodic_steady_state(chain, t, loads=[tm.PointLoad(at=4, F=g)], period=T, n_harmonics=20)
    ref = vk.periodic_response(sys, t, lambda tau: np.array([0.0, g(tau), 0.0]), period=T, n_harmonics=20)
    np.testing.assert_allclose(r.X[2::2], ref.x, rtol=0, atol=1e-9 * np.abs(ref.x).max())


def test_periodic_inside_a_beam():
    # Reference: a single harmonic load cos(W t) at the tip of a cantilever: the periodic
    # response inside equals Re(steady_state.at(x) e^{iWt}); rel 1e-12.
    c = tm.Chain([beam()])
    W = 25.0
    t = np.linspace(0, 2 * np.pi / W, 9)
    r = tm.periodic_steady_state(c, t, loads=[tm.PointLoad(at=1, F=lambda tt: np.cos(W * tt))],
                                 period=2 * np.pi / W, n_harmonics=3)
    h = tm.steady_state(c, W, loads=[tm.PointLoad(at=1, F=1.0)])
    x = np.array([0.5, 2.0])
    ref = np.real(h.at(0, x)[..., None] * np.exp(1j * W * t))
    got = r.at(0, x)
    assert got.shape == (4, 2, t.size)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


# -- result object and bad input -------------------------------------------------------------
def test_state_response_object():
    s = tm.static_response(tm.Chain([beam(), tm.LumpedMass(m=5.0)]), loads=[tm.PointLoad(at=1, F=1.0)])
    assert "static response of a transverse chain (3 points)" in repr(s)
    with pytest.raises(AttributeError, match=r"state components are \('Y', 'Theta', 'M', 'Q'\)"):
        s.X
    with pytest.raises(ModelError, match="element 1 is a LumpedMass"):
        s.at(1, 0.0)
    with pytest.raises(ModelError, match="element must be an index in 0 .. 1"):
        s.at(2, 0.0)
    with pytest.raises(ParameterError, match=r"x must lie in \[0, L\]"):
        s.at(0, 3.5)
    x, st = s.along(n_per_element=10)
    assert x.shape == (13,) and st.shape == (4, 13)
    assert np.all(np.diff(x) >= 0)
    with pytest.raises(ValueError):
        s.states[0, 0] = 1.0


def test_bad_loads_and_arguments():
    c = tm.Chain([beam()])
    with pytest.raises(ModelError, match="PointLoad at=2 but the chain has points 0 .. 1"):
        tm.static_response(c, loads=[tm.PointLoad(at=2, F=1.0)])
    with pytest.raises(ModelError, match="UniformLoad needs a Beam, Rod or Shaft, but element 1 is a LumpedMass"):
        tm.static_response(tm.Chain([beam(), tm.LumpedMass(m=1.0)]), loads=[tm.UniformLoad(element=1, q=1.0)])
    with pytest.raises(ModelError, match="carries no bending moment"):
        tm.static_response(tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)]), loads=[tm.PointLoad(at=1, M=1.0)])
    with pytest.raises(ParameterError, match="static_response needs real load amplitudes"):
        tm.static_response(c, loads=[tm.PointLoad(at=1, F=1j)])
    with pytest.raises(ParameterError, match="callable of t"):
        tm.steady_state(c, 1.0, loads=[tm.PointLoad(at=1, F=np.cos)])
    with pytest.raises(ParameterError, match="Omega must be >= 0"):
        tm.steady_state(c, -1.0, loads=[])
    with pytest.raises(ParameterError, match="PointLoad F must be a number"):
        tm.PointLoad(at=1, F="1")
    with pytest.raises(ParameterError, match="PointLoad at must be an integer >= 0"):
        tm.PointLoad(at=-1, F=1.0)
    with pytest.raises(ModelError, match="chain must be a vibkit.mstmm.Chain"):
        tm.static_response([beam()])
    with pytest.raises(ModelError, match=r"loads\[0\] must be a PointLoad or UniformLoad"):
        tm.static_response(c, loads=[1.0])
    with pytest.raises(ParameterError, match="n_samples must be >= 2 n_harmonics"):
        tm.periodic_steady_state(c, [0.0], loads=[tm.PointLoad(at=1, F=np.cos)], period=1.0,
                                 n_harmonics=10, n_samples=8)


# -- reciprocity (Maxwell-Betti) on random chains --------------------------------------------
_piece = st.one_of(
    st.builds(lambda EI, rhoA, Lb: tm.Beam(EI=EI, rhoA=rhoA, L=Lb), st.floats(0.5, 5.0), st.floats(0.2, 2.0),
              st.floats(0.2, 1.5)),
    st.builds(lambda m, J: tm.LumpedMass(m=m, J=J), st.floats(0.1, 3.0), st.floats(0.0, 0.2)),
    st.builds(lambda k, c: tm.Spring(k=k, c=c), st.floats(5.0, 50.0), st.sampled_from([0.0, 0.3])),
    st.builds(lambda k: tm.RotationalSpring(k=k), st.floats(2.0, 30.0)),
    st.builds(lambda k: tm.GroundSpring(k=k), st.floats(1.0, 20.0)),
    st.builds(lambda m, J, Lb, a: tm.RigidBody(m=m, J=J, L=Lb, a=a), st.floats(0.1, 2.0), st.floats(0.01, 0.3),
              st.floats(0.1, 1.0), st.floats(0.0, 1.0)),
)


@settings(max_examples=30, deadline=None)
@given(parts=st.lists(_piece, min_size=2, max_size=6), Omega=st.floats(0.0, 3.0),
       right=st.sampled_from(["free", "pinned", "clamped", "sliding"]), data=st.data())
def test_receptance_is_reciprocal(parts, Omega, right, data):
    # Reference: Maxwell-Betti reciprocity of a linear (damped, complex-symmetric) structure:
    # Y_j for a unit force at i equals Y_i for a unit force at j, and Theta_j for a unit force
    # at i equals Y_i for a unit (ccw) moment at j. This checks the signs of the point loads
    # against the element matrices; rel 1e-9 of the largest response.
    chain = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0)] + parts, left="clamped", right=right)
    n = chain.n_points - 1
    i = data.draw(st.integers(1, n), label="i")
    j = data.draw(st.integers(1, n), label="j")
    try:
        hi = tm.steady_state(chain, Omega, loads=[tm.PointLoad(at=i, F=1.0)])
    except ParameterError:          # Omega hit a natural frequency of this undamped chain
        return
    hj = tm.steady_state(chain, Omega, loads=[tm.PointLoad(at=j, F=1.0)])
    mj = tm.steady_state(chain, Omega, loads=[tm.PointLoad(at=j, M=1.0)])
    # scale: the largest displacement of the three responses, floored by 1/50 m (the
    # compliance 1/k of the stiffest spring drawn: a physical displacement scale of a unit
    # load here): a load at a point that a clamped end fixes through zero-length elements
    # moves nothing, and both sides are rounding noise (~1e-47 after iterative refinement).
    floor = 1.0 / max([50.0] + [float(e.k) for e in parts if hasattr(e, "k")])
    scale = max(np.abs(hi.states[:, :2]).max(), np.abs(hj.states[:, :2]).max(), np.abs(mj.states[:, :2]).max(),
                floor)
    assert abs(hi.Y[j] - hj.Y[i]) <= 1e-9 * scale
    assert abs(hi.Theta[j] - mj.Y[i]) <= 1e-9 * scale


def test_long_chain_band_solve():
    # Reference: the closed-form tip receptance; the cantilever split into 200 Beam elements
    # (band system of 804 unknowns) at lambda = 60, and a free-free rod with an intermediate
    # Support (2-state support row): X = 0 there and X_end = F L2 / EA; rel 1e-11.
    lam = 60.0
    Omega = (lam / L) ** 2 * np.sqrt(EI / RHOA)
    c = tm.Chain([beam(L / 200)] * 200)
    h = tm.steady_state(c, Omega, loads=[tm.PointLoad(at=200, F=1.0)])
    ref = cantilever_receptance(Omega)
    assert abs(h.Y[-1] - ref) <= 1e-11 * abs(ref)
    EA = 4.0e6
    r = tm.Chain([tm.Rod(EA=EA, rhoA=1.0, L=1.0), tm.Support(), tm.Rod(EA=EA, rhoA=1.0, L=2.5)],
                 left="free", right="free")
    s = tm.static_response(r, loads=[tm.PointLoad(at=3, F=12.0)])
    assert abs(s.X[1]) <= 1e-15 * abs(s.X[-1]) and abs(s.X[-1] / (12.0 * 2.5 / EA) - 1) < 1e-12
    assert abs(s.reactions[0].force + 12.0) < 1e-12 and s.reactions[0].where == "Support (element 1)"
