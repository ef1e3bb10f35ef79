"""Planar chains through the finite-element counterpart and the response functions.

References (independent of vibkit's MSTMM output): closed-form cantilever frequencies (bending
lambda_n from 1 + cos cosh = 0 and fixed-free rod), hand-written Lagrange matrices of a chain
of point elements, Castigliano's theorem for an L-frame (tests/_planar_reference.py), finite
elements that are exact for the case at hand (point elements; nodally exact statics), and
direct time integration (scipy solve_ivp) of the finite-element equations of motion.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError

from _planar_reference import l_frame_castigliano, member_dynamic_stiffness_mp

EI, EA, RHOA = 2.0, 400.0, 1.5


def _cantilever_references(n, L=1.0):
    """(bending, axial) fixed-free frequencies [rad/s]: lambda_n^2 sqrt(EI/(rhoA L^4)) with
    1 + cos(lam) cosh(lam) = 0 (brentq), and (2n - 1) pi / (2L) sqrt(EA / rhoA)."""
    lam = [brentq(lambda x: 1 + np.cos(x) * np.cosh(x), (k - 0.5) * np.pi - 0.6, (k - 0.5) * np.pi + 0.6,
                  xtol=1e-15) for k in range(1, n + 1)]
    bend = np.array(lam) ** 2 * np.sqrt(EI / (RHOA * L**4))
    ax = (2 * np.arange(1, n + 1) - 1) * np.pi / (2 * L) * np.sqrt(EA / RHOA)
    return bend, ax


@pytest.mark.parametrize("angle", [0.0, 0.3, np.pi / 2, 2.0, -2.5])
def test_fem_planar_cantilever_at_any_angle_is_the_union_of_bending_and_rod(angle):
    # reference: the union of the closed-form bending and axial frequencies (rotation changes
    # nothing).  Consistent-mass Hermite bending converges from above as (beta h)^4 / 1440 and
    # linear rods as (kappa h)^2 / 24 (the leading terms of the element dispersion relations;
    # measured 1.31e-7 vs 1.31e-7 for mode 1 and 4.016e-4 vs 4.016e-4 for the first axial
    # mode at h = 1/16).  Tolerance: the error lies in [0, 1.1 x] its leading term, and halving
    # h divides it by 16 (bending) or 4 (axial) within 10 %: the convergence order.
    bend, ax = _cantilever_references(4)
    chain = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=1.0, EA=EA, angle=angle)], kind="planar")
    ref = np.concatenate([bend, ax])
    order = np.argsort(ref)[:6]
    errs = {}
    for n in (16, 32):
        h = 1.0 / n
        omega = vk.modes(fem.from_chain(chain, elements_per_member=n).system).omega[:6]
        err = omega / ref[order] - 1
        lead = np.where(order < 4, (np.sqrt(ref[order] * np.sqrt(RHOA / EI)) * h) ** 4 / 1440,
                        (ref[order] * np.sqrt(RHOA / EA) * h) ** 2 / 24)
        assert np.all(err > 0) and np.all(err < 1.1 * lead), (n, err, lead)
        errs[n] = err
    ratio = errs[16] / errs[32]
    want = np.where(order < 4, 16.0, 4.0)
    np.testing.assert_allclose(ratio, want, rtol=0.1)


def test_fem_planar_point_chain_matches_hand_written_lagrange_matrices():
    # reference: the kinetic and potential energy written by hand in the coordinates
    # q = (X0, Theta0, X5, Theta7) left after the roller Y7 = 0 (which makes Y0 = -dx Theta0):
    #   rigid body: centre of mass velocity (X0' - cy Th0', Y0' + cx Th0'), J about it;
    #   point masses at p5 (X5, Y5 = Y0 + dx Th0 = 0, Th0) and p7 (X5, 0, Th7);
    #   springs k1 X0^2, k2 Y0^2, kt Th0^2 (to ground), k3 (X5 - X0 + dy Th0)^2, k4 (Th7 - Th0)^2;
    #   dampers c1 on X0, c3 on the X spring.
    # Tolerance 1e-14 relative: both are sums of a few products of the data (rounding only).
    m, J, (dx, dy), (cx, cy) = 2.0, 0.3, (0.5, 0.2), (0.2, -0.1)
    k1, k2, k3, k4, kt, c1, c3 = 50.0, 80.0, 40.0, 30.0, 9.0, 0.3, 0.2
    m2, J2, m3, J3 = 0.7, 0.05, 0.4, 0.02
    chain = tm.Chain([tm.GroundSpring(k=k1, c=c1, component="X"), tm.GroundSpring(k=k2, component="Y"),
                      tm.GroundSpring(k=kt, component="Theta"), tm.RigidBody(m=m, J=J, out=(dx, dy), cm=(cx, cy)),
                      tm.Spring(k=k3, c=c3, component="X"), tm.LumpedMass(m=m2, J=J2),
                      tm.RotationalSpring(k=k4), tm.LumpedMass(m=m3, J=J3),
                      tm.Support(components=("Y",))], left="free", right="free", kind="planar")
    mdl = fem.from_chain(chain)
    names = ("X@p0", "Theta@p0", "X@p5", "Theta@p7")
    assert sorted(mdl.dofs) == sorted(names)
    # Jacobians of each body's velocities (rows) on q
    B_cm = np.array([[1.0, -cy, 0, 0], [0, cx - dx, 0, 0]])         # Y0 + cx Th0 = (cx - dx) Th0
    B_th0 = np.array([[0, 1.0, 0, 0]])
    B_p4 = np.array([[0, 0, 1.0, 0]])                               # Y5 = 0
    B_th6 = np.array([[0, 0, 0, 1.0]])
    M = m * B_cm.T @ B_cm + (J + J2) * B_th0.T @ B_th0 + (m2 + m3) * B_p4.T @ B_p4 + J3 * B_th6.T @ B_th6
    s_x0 = np.array([1.0, 0, 0, 0])
    s_y0 = np.array([0, -dx, 0, 0])
    s_3 = np.array([-1.0, dy, 1.0, 0])
    s_4 = np.array([0, -1.0, 0, 1.0])
    s_t0 = np.array([0, 1.0, 0, 0])
    K = (k1 * np.outer(s_x0, s_x0) + k2 * np.outer(s_y0, s_y0) + kt * np.outer(s_t0, s_t0)
         + k3 * np.outer(s_3, s_3) + k4 * np.outer(s_4, s_4))
    C = c1 * np.outer(s_x0, s_x0) + c3 * np.outer(s_3, s_3)
    perm = [mdl.dofs.index(nm) for nm in names]
    for got, want in ((mdl.M, M), (mdl.K, K), (mdl.C, C)):
        np.testing.assert_allclose(got[np.ix_(perm, perm)], want, rtol=0, atol=1e-14 * np.abs(want).max())


def _l_frame(n_split=1):
    b1 = tm.Beam(EI=EI, rhoA=RHOA, L=1.0 / n_split, EA=EA, angle=np.pi / 2)
    b2 = tm.Beam(EI=EI, rhoA=RHOA, L=0.8 / n_split, EA=EA, angle=0.0)
    return tm.Chain([b1] * n_split + [b2] * n_split, kind="planar")


@pytest.mark.parametrize("Fx, Fy, M0", [(1.0, 0.0, 0.0), (0.0, -2.0, 0.0), (0.0, 0.0, 0.7), (3.0, -2.0, 0.7)])
def test_static_l_frame_against_castigliano_and_fem(Fx, Fy, M0):
    # reference: Castigliano (bending + axial energy, exact rationals) for the tip displacements
    # and the clamp's reactions; tolerance 1e-13 relative to the largest value: the band solve
    # is componentwise backward stable, the data are O(1) (measured 1.8e-16).  Second method:
    # frame finite elements, nodally exact in statics (Hermite bending is the exact static
    # shape, linear axial elements are nodally exact for -EA u'' = 0): 1e-12 (Cholesky of a
    # 2-element-per-member K of condition ~1e4; measured 7.3e-14).
    chain = _l_frame()
    loads = [tm.PointLoad(at=2, F=(Fx, Fy), M=M0)]
    s = tm.static_response(chain, loads=loads)
    ref = {k: float(v) for k, v in l_frame_castigliano(Fx, Fy, M0).items()}
    got = np.array([s.X[-1], s.Y[-1], s.Theta[-1]])
    want = np.array([ref["X"], ref["Y"], ref["Theta"]])
    scale = np.abs(want).max()
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * scale)
    (r,) = s.reactions
    assert r.where == "left" and set(r.components) == {"X", "Y", "Theta"}
    np.testing.assert_allclose([*r.force, r.moment], [ref["Rx"], ref["Ry"], ref["M_base"]],
                               rtol=0, atol=1e-13 * max(1.0, abs(ref["M_base"])))
    mdl = fem.from_chain(chain, elements_per_member=2)
    u = mdl.point_displacements(mdl.static(loads))
    np.testing.assert_allclose(s.states[:, :3], u, rtol=0, atol=1e-12 * scale)


def test_static_planar_uniform_loads_in_member_axes_against_fem():
    # reference: frame FEM with consistent loads, nodally exact for uniform loads (Hermite for
    # EI v'''' = q, linear elements for -EA u'' = q); tolerance 1e-12 relative.  The loads act
    # in member axes: q transverse on the column (local +v = global -x) and axial on the arm.
    chain = _l_frame(n_split=2)
    loads = [tm.UniformLoad(element=0, q=2.0), tm.UniformLoad(element=1, q=-1.0, direction="axial"),
             tm.UniformLoad(element=2, q=-3.0, direction="transverse"), tm.UniformLoad(element=3, q=0.5,
                                                                                       direction="axial")]
    s = tm.static_response(chain, loads=loads)
    mdl = fem.from_chain(chain, elements_per_member=3)
    u = mdl.point_displacements(mdl.static(loads))
    np.testing.assert_allclose(s.states[:, :3], u, rtol=0, atol=1e-12 * np.abs(u).max())
    # inside a member: the state at the FEM node at one third of element 2
    rows = np.flatnonzero(np.all(np.isclose(mdl.x_all, [0.4 / 3, 1.0], rtol=0, atol=1e-12), axis=1))
    node = mdl.T[rows] @ mdl.static(loads)                        # X, Y, Theta of node e2.n1
    np.testing.assert_allclose(s.at(2, 0.4 / 3)[:3], node, rtol=0, atol=1e-12 * np.abs(u).max())
    # equilibrium of the whole frame: the clamp balances the resultant of the loads
    (r,) = s.reactions
    total = np.array([-2.0 * 0.5 + 0.0, -1.0 * 0.5]) + np.array([0.0, -3.0 * 0.4]) + np.array([0.5 * 0.4, 0.0])
    np.testing.assert_allclose(r.force, -total, rtol=0, atol=1e-13)


@pytest.mark.parametrize("kind", ["static", "steady"])
def test_planar_chain_along_x_with_axial_motion_held_is_the_transverse_chain(kind):
    # reference: the transverse chain of the same beams (the planar kind's definition, with
    # the axial motion held: the clamp and an X support at the joint; the free arm carries no
    # axial load, so its X stays 0); tolerance 1e-12 relative (two exact solves, measured
    # <= 1e-15).
    beams = [tm.Beam(EI=EI, rhoA=RHOA, L=0.6, EA=EA), tm.Beam(EI=3.0, rhoA=0.8, L=0.5, EA=EA)]
    pl = tm.Chain([beams[0], tm.Support(components=("X",)), beams[1]], left="clamped", right="free", kind="planar")
    tr = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=0.6), tm.Beam(EI=3.0, rhoA=0.8, L=0.5)])
    lp = [tm.PointLoad(at=3, F=(0.0, 1.5), M=-0.4), tm.UniformLoad(element=2, q=0.7)]
    lt = [tm.PointLoad(at=2, F=1.5, M=-0.4), tm.UniformLoad(element=1, q=0.7)]
    if kind == "static":
        a, b = tm.static_response(pl, loads=lp), tm.static_response(tr, loads=lt)
    else:
        a, b = tm.steady_state(pl, 7.3, loads=lp), tm.steady_state(tr, 7.3, loads=lt)
    za = a.states[[0, 1, 3]][:, [1, 2, 3, 5]]             # Y, Theta, M, Qy at the beam ends
    np.testing.assert_allclose(za, b.states, rtol=0, atol=1e-12 * np.abs(b.states).max())
    np.testing.assert_allclose(a.X, 0.0, atol=1e-14)


@pytest.mark.parametrize("lam", [1.3, 3.1, 30.0, 200.0, 2000.0])
def test_steady_state_of_a_planar_beam_at_an_angle_in_transfer_and_wave_form(lam):
    # reference: the exact 6x6 dynamic stiffness of the member in mpmath (60 digits,
    # tests/_planar_reference.py): tip displacements d = K_OO^-1 [Fx, Fy, M] of a cantilever
    # at angle 0.7.  beta L = lam spans the transfer form (<= 2) and the wave form (> 2) of the
    # bending rows, rotated together with the axial rows.  Tolerance 50 eps (1 + lam) of the
    # largest displacement: the phase lam carries the rounding of the data (absolute error
    # ~eps lam; measured 3.8e-16, 2.6e-16, 2.5e-15, 1.3e-14, 1.2e-13, both BLAS settings).
    from mpmath import lu_solve, matrix, mp

    ang, F = 0.7, (0.4, -1.0, 0.3)
    chain = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=1.0, EA=EA, angle=ang)], kind="planar")
    W = float(lam**2 * np.sqrt(EI / RHOA))
    s = tm.steady_state(chain, W, loads=[tm.PointLoad(at=1, F=F[:2], M=F[2])])
    with mp.workdps(60):
        K = member_dynamic_stiffness_mp(EI, EA, RHOA, 1.0, ang, W, dps=50)
        ref = np.array([float(v) for v in lu_solve(K[3:, 3:], matrix(list(F)))])
    got = s.states[-1, :3]
    np.testing.assert_allclose(got, ref, rtol=0, atol=50 * np.finfo(float).eps * (1 + lam) * np.abs(ref).max())


def _damped_point_chain(c=(0.3, 0.2, 0.5)):
    return tm.Chain([tm.GroundSpring(k=60.0, c=c[0], component="X"), tm.GroundSpring(k=90.0, component="Y"),
                     tm.GroundSpring(k=25.0, c=c[2], component="Theta"),
                     tm.RigidBody(m=2.0, J=0.3, out=(0.6, 0.2), cm=(0.25, -0.1)),
                     tm.Spring(k=40.0, c=c[1], component="X"), tm.Spring(k=55.0, component="Y"),
                     tm.LumpedMass(m=0.8, J=0.05), tm.RotationalSpring(k=12.0), tm.LumpedMass(m=0.5, J=0.04)],
                    left="free", right="free", kind="planar")


def test_steady_state_of_a_damped_planar_point_chain_equals_the_fem_harmonic_solve():
    # reference: (K - Omega^2 M + i Omega C) u = f of the FE model, exact for point elements
    # (no discretisation); tolerance 1e-11 relative: both solves are backward stable and the
    # damped system's condition number is < 1e3 at these frequencies (measured 2.3e-15).
    chain = _damped_point_chain()
    loads = [tm.PointLoad(at=9, F=(1.0, -0.5j), M=0.2), tm.PointLoad(at=3, F=(0.0, 2.0))]
    mdl = fem.from_chain(chain)
    f = mdl.load_vector(loads)
    Omegas = np.array([0.0, 1.3, 4.0, 7.7, 15.0])
    sweep = tm.steady_state(chain, Omegas, loads=loads)
    for k, W in enumerate(Omegas):
        u = np.linalg.solve(mdl.K - W**2 * mdl.M + 1j * W * mdl.C, f)
        want = mdl.point_displacements(u)
        one = tm.steady_state(chain, float(W), loads=loads)
        scale = np.abs(want).max()
        np.testing.assert_allclose(one.states[:, :3], want, rtol=0, atol=1e-11 * scale)
        np.testing.assert_allclose(sweep.states[:, :3, k], want, rtol=0, atol=1e-11 * scale)


def test_steady_state_of_a_planar_frame_on_a_damped_body_converges_to_mstmm():
    # reference: frame FEM; the harmonic response error of consistent-mass Hermite/linear
    # elements falls like h^2 (the axial part) or faster, so doubling the mesh divides the
    # difference by >= 3.5, and at 64 elements per member it is below 1e-5 relative (the
    # leading axial term (kappa h)^2/24 ~ 1e-7 scaled by the dynamic amplification < 100).
    chain = tm.Chain([tm.GroundSpring(k=200.0, c=1.0, component="X"), tm.GroundSpring(k=300.0, c=0.5, component="Y"),
                      tm.GroundSpring(k=80.0, component="Theta"),
                      tm.RigidBody(m=1.5, J=0.2, out=(0.3, 0.1), cm=(0.1, 0.2)),
                      tm.Beam(EI=EI, rhoA=RHOA, L=1.2, EA=EA, angle=0.9)], left="free", right="free", kind="planar")
    loads = [tm.PointLoad(at=5, F=(0.3, 1.0)), tm.UniformLoad(element=4, q=0.4)]
    Omega = 3.1
    s = tm.steady_state(chain, Omega, loads=loads)
    diffs = []
    for n in (16, 32, 64):
        mdl = fem.from_chain(chain, elements_per_member=n)
        u = np.linalg.solve(mdl.K - Omega**2 * mdl.M + 1j * Omega * mdl.C, mdl.load_vector(loads))
        want = mdl.point_displacements(u)
        diffs.append(np.abs(s.states[:, :3] - want).max() / np.abs(want).max())
    assert diffs[0] / diffs[1] > 3.5 and diffs[1] / diffs[2] > 3.5, diffs
    assert diffs[2] < 1e-5, diffs


def _integrate_fem(mdl, t, u0, load_unit, amp, C):
    n = mdl.K.shape[0]
    Minv = np.linalg.inv(mdl.M)

    def rhs(tt, y):
        u, v = y[:n], y[n:]
        return np.concatenate([v, Minv @ (load_unit * amp(tt) - mdl.K @ u - C @ v)])

    sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([u0, np.zeros(n)]), t_eval=t, method="DOP853",
                    rtol=1e-12, atol=1e-14)
    return sol.y[:n]


@pytest.mark.parametrize("damping", [None, {"kind": "rayleigh", "alpha": 0.05, "beta": 0.002}])
def test_transient_of_a_planar_point_chain_equals_direct_time_integration(damping):
    # reference: the FE equations M u'' + C u' + K u = f(t) (exact for point elements)
    # integrated by scipy's DOP853 at rtol 1e-12; modal superposition of all 6 modes is exact
    # (for Rayleigh damping C = a M + b K it decouples exactly).  Initial state: the static
    # deflection under a tip load, released; a callable load Fx(t) = sin(3 t) at the tip.
    # Tolerance 1e-10 of the largest displacement: the integrator's global error at rtol 1e-12
    # (measured 7.8e-13 undamped, 5.5e-13 Rayleigh, both BLAS thread settings) with > 100x
    # headroom.
    chain = _damped_point_chain(c=(0.0, 0.0, 0.0))
    pre = [tm.PointLoad(at=9, F=(0.5, -1.0), M=0.1)]
    static = tm.static_response(chain, loads=pre)
    t = np.linspace(0.0, 3.0, 61)
    amp = lambda tt: np.sin(3.0 * tt)                                  # noqa: E731
    r = tm.transient_response(chain, t, initial=static, n_modes=6, damping=damping,
                              loads=[tm.PointLoad(at=9, F=(amp, 0.0))])
    mdl = fem.from_chain(chain)
    C = np.zeros_like(mdl.K) if damping is None else damping["alpha"] * mdl.M + damping["beta"] * mdl.K
    u = _integrate_fem(mdl, t, mdl.static(pre), mdl.load_vector([tm.PointLoad(at=9, F=(1.0, 0.0))]), amp, C)
    want = np.stack([mdl.point_displacements(u[:, k]) for k in range(t.size)], -1)   # (n_points, 3, nt)
    got = r.states[:, :3]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-10 * np.abs(want).max())
    np.testing.assert_allclose(r.X, got[:, 0])
    assert r.velocity.shape == (chain.n_points, 3, t.size)


BEAM_P = tm.Beam(EI=EI, rhoA=RHOA, L=1.0, EA=EA, angle=0.4)
PLANAR = tm.Chain([BEAM_P, tm.LumpedMass(m=1.0, J=0.1)], kind="planar")


@pytest.mark.parametrize("call, exc, phrase", [
    (lambda: tm.static_response(PLANAR, loads=[tm.PointLoad(at=2, F=1.0)]), ModelError,
     r"PointLoad F in a planar chain must be a pair \(Fx, Fy\)"),
    (lambda: tm.steady_state(PLANAR, 1.0, loads=[tm.PointLoad(at=1, F=lambda t: t)]), ModelError,
     r"PointLoad F in a planar chain must be a pair"),
    (lambda: tm.transient_response(PLANAR, [0.0, 1.0], loads=[tm.PointLoad(at=2, F=2.0)]), ModelError,
     r"PointLoad F in a planar chain must be a pair"),
    (lambda: fem.from_chain(PLANAR).load_vector([tm.PointLoad(at=2, F=-1.0)]), ModelError,
     r"PointLoad F in a planar chain must be a pair"),
    (lambda: tm.PointLoad(at=1, F=(1.0, 2.0, 3.0)), ParameterError, r"PointLoad F must be a number .* or a pair"),
    (lambda: tm.PointLoad(at=1, F=(1.0, "a")), ParameterError, r"PointLoad F\[1\] must be a number"),
    (lambda: tm.PointLoad(at=1, F=(1.0, np.nan)), vk.errors.NotFiniteError, r"PointLoad F\[1\] must be finite"),
    (lambda: tm.UniformLoad(element=0, q=1.0, direction="along"), ParameterError, "direction must be one of"),
    (lambda: tm.static_response(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
                                loads=[tm.UniformLoad(element=0, q=1.0, direction="axial")]), ModelError,
     r"direction='axial': a Beam in a transverse chain carries no axial field; expected one of \['transverse'\]"),
    (lambda: tm.static_response(tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)]),
                                loads=[tm.UniformLoad(element=0, q=1.0, direction="transverse")]), ModelError,
     r"a Rod in a longitudinal chain carries no transverse field"),
])
def test_planar_load_mismatches_are_refused_by_name(call, exc, phrase):
    # a scalar force in a planar chain, a pair elsewhere, a direction the member does not carry
    with pytest.raises(exc, match=phrase):
        call()


def test_planar_zero_force_with_a_moment_is_accepted_and_repr_shows_positions():
    # reference: a tip moment C on a cantilever at any angle turns the tip by C L / EI and
    # moves it by C L^2 / (2 EI) perpendicular to the axis (closed form); 1e-13 relative
    s = tm.static_response(PLANAR, loads=[tm.PointLoad(at=2, M=0.6)])
    a = BEAM_P.angle
    d = 0.6 / (2 * EI)
    np.testing.assert_allclose([s.X[-1], s.Y[-1], s.Theta[-1]], [-np.sin(a) * d, np.cos(a) * d, 0.6 / EI],
                               rtol=1e-13)
    text = repr(s)
    assert "y [m]" in text and "Qy" in text


@pytest.mark.parametrize("lam", [1.3, 30.0, 200.0])
def test_state_inside_a_planar_beam_equals_the_joint_state_of_the_split_beam(lam):
    # reference: the same cantilever cut at x = 0.37 into two members, whose joint state is a
    # point state of the block solve (a second path: StateResponse.at propagates the end
    # states inside the member, from the input or, in wave form, from both ends).  Tolerance
    # 50 eps (1 + lam) of the largest state: both carry the phase rounding eps lam (measured
    # 1.3e-16, 1.0e-14, 2.5e-14, both BLAS thread settings).
    b = dict(EI=EI, rhoA=RHOA, EA=EA, angle=-1.1)
    W = float(lam**2 * np.sqrt(EI / RHOA))
    loads = [tm.PointLoad(at=1, F=(0.3, 0.8), M=-0.2)]
    whole = tm.steady_state(tm.Chain([tm.Beam(L=1.0, **b)], kind="planar"), W, loads=loads)
    split = tm.steady_state(tm.Chain([tm.Beam(L=0.37, **b), tm.Beam(L=0.63, **b)], kind="planar"), W,
                            loads=[tm.PointLoad(at=2, F=(0.3, 0.8), M=-0.2)])
    got, want = whole.at(0, 0.37), split.states[1]
    scale = np.abs(want).max()
    np.testing.assert_allclose(got, want, rtol=0, atol=50 * np.finfo(float).eps * (1 + lam) * scale)


def test_planar_support_reactions_balance_the_loads():
    # reference: static equilibrium of the whole frame (forces and moments about the origin),
    # exact; tolerance 1e-13 of the load scale.  An L-frame pinned at the base, with a roller
    # holding X at the corner (Support components=("X",)) and a pin (X, Y) at the tip.
    b1 = tm.Beam(EI=EI, rhoA=RHOA, L=1.0, EA=EA, angle=np.pi / 2)
    b2 = tm.Beam(EI=EI, rhoA=RHOA, L=0.8, EA=EA, angle=0.0)
    chain = tm.Chain([b1, tm.Support(components=("X",)), b2, tm.LumpedMass(m=0.5)], left="pinned",
                     right="free", kind="planar")
    loads = [tm.PointLoad(at=2, F=(2.0, -1.0), M=0.5), tm.UniformLoad(element=2, q=-3.0),
             tm.PointLoad(at=4, F=(0.0, -0.7))]
    s = tm.static_response(chain, loads=loads)
    xy = chain.point_positions()

    def cross(a, b):                                     # z component of a x b in the plane
        return a[0] * b[1] - a[1] * b[0]

    F = np.array([2.0, -1.0 - 3.0 * 0.8 - 0.7])
    Mz = 0.5 + cross(xy[2], [2.0, -1.0]) + cross([0.4, 1.0], [0.0, -2.4]) + cross(xy[4], [0.0, -0.7])
    R = sum(np.asarray(r.force) for r in s.reactions)
    MR = sum(r.moment + cross(xy[r.point], r.force) for r in s.reactions)
    assert [r.where for r in s.reactions] == ["left", "Support (element 1)"]
    assert set(s.reactions[1].components) == {"X"} and s.reactions[1].force[1] == 0.0
    np.testing.assert_allclose(R, -F, rtol=0, atol=1e-13 * 4)
    assert abs(MR + Mz) < 1e-13 * 4


def test_planar_periodic_steady_state_is_the_sum_of_its_harmonics():
    # reference: steady_state at Omega and 3 Omega (exact solves) combined by hand,
    # z(t) = Re(Z1 e^{i t}) + Re(Z3 e^{3 i t}) for Fx = cos t, Fy = sin 3t = Re(-i e^{3it});
    # tolerance 1e-12: the Fourier coefficients of the two harmonics are exact to rounding.
    chain = _damped_point_chain()
    t = np.linspace(0.0, 2 * np.pi, 7)
    r = tm.periodic_steady_state(chain, t, period=2 * np.pi, n_harmonics=4,
                                 loads=[tm.PointLoad(at=9, F=(np.cos, lambda tt: np.sin(3 * tt)))])
    Z1 = tm.steady_state(chain, 1.0, loads=[tm.PointLoad(at=9, F=(1.0, 0.0))]).states
    Z3 = tm.steady_state(chain, 3.0, loads=[tm.PointLoad(at=9, F=(0.0, -1j))]).states
    want = np.real(Z1[..., None] * np.exp(1j * t)) + np.real(Z3[..., None] * np.exp(3j * t))
    np.testing.assert_allclose(r.states, want, rtol=0, atol=1e-12 * np.abs(want).max())


def test_planar_transient_released_from_a_mode_shape_oscillates_in_that_mode():
    # reference: u(x, 0) = V^k (unit modal mass) released at rest moves as V^k cos(omega_k t)
    # (closed form).  The initial field enters as the AugmentedEigenvector itself and as a dict
    # of its parts (the members' (X(x), Y(x)) callables, the tip mass's [X, Y, Theta]): both are
    # projected in member axes on the modes' quadrature.  Tolerance 1e-11: ten times the
    # augmented orthogonality bound (<= 1e-12) on unit modal amplitudes, the transition
    # matrices being exact (measured 3.3e-13, both BLAS thread settings).
    chain = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=1.0, EA=EA, angle=np.pi / 2),
                      tm.Beam(EI=EI, rhoA=RHOA, L=0.8, EA=EA, angle=0.0), tm.LumpedMass(m=0.3, J=0.01)],
                     kind="planar")
    md = tm.modes(chain, n=5)
    k = 2
    v = md[k]
    t = np.linspace(0.0, 2.0, 9)
    as_dict = {0: v.body(0), 1: v.body(1), 2: v.points[2, :3]}
    for initial in (v, as_dict):
        r = tm.transient_response(chain, t, initial=initial, n_modes=5)
        want = np.zeros((5, t.size))
        want[k] = np.cos(md.omega[k] * t)
        np.testing.assert_allclose(r.q, want, rtol=0, atol=1e-11)
        np.testing.assert_allclose(r.states[:, :3], v.points[:, :3, None] * want[k], rtol=0,
                                   atol=1e-11 * np.abs(v.points[:, :3]).max())


def test_planar_massless_rotations_are_condensed_exactly():
    # reference: the FE model, exact for point elements: rotations without rotary inertia
    # (J = 0 masses behind a rotational spring, a ground rotation spring) are condensed
    # statically, which is exact for massless DOFs; a moment acting on a condensed rotation
    # enters through its static share.  Tolerance 1e-13 of the largest displacement (rounding
    # of a 3-DOF solve; measured 5.6e-17); a damper on a massless rotation is refused by name.
    els = [tm.GroundSpring(k=50.0, component="X"), tm.GroundSpring(k=70.0, component="Y"), tm.LumpedMass(m=1.0),
           tm.RotationalSpring(k=5.0), tm.GroundSpring(k=3.0, component="Theta"), tm.Spring(k=20.0, component="Y"),
           tm.LumpedMass(m=0.5)]
    chain = tm.Chain(els, left="free", right="free", kind="planar")
    mdl = fem.from_chain(chain)
    assert mdl.dofs == ("X@p0", "Y@p0", "Y@p6") and mdl.condensed == ("Theta@p0", "Theta@p4")
    loads = [tm.PointLoad(at=7, F=(0.3, 1.0)), tm.PointLoad(at=4, M=0.5)]
    for W in (0.0, 2.0, 9.0):
        u = np.linalg.solve(mdl.K - W**2 * mdl.M, mdl.load_vector(loads))
        want = mdl.point_displacements(u, loads)
        got = tm.steady_state(chain, W, loads=loads).states[:, :3]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * np.abs(want).max())
    damped = tm.Chain(els[:4] + [tm.GroundSpring(k=3.0, c=0.2, component="Theta")] + els[5:], left="free",
                      right="free", kind="planar")
    with pytest.raises(ModelError, match=r"a damper acts on the massless DOF\(s\) Theta@p4"):
        fem.from_chain(damped)
