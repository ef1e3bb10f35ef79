"""Checks of the independent planar references in tests/_planar_reference.py: the exact member
dynamic stiffness, the Wittrick-Williams frame solver, the rigid-body Lagrange model and the
Castigliano statics, each against a closed form or a second method (the frame FEM of the same
module, with Richardson extrapolation).  None of it uses vibkit."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import sympy as sp
from mpmath import cos, cosh, findroot, mp, mpf, sin, sinh, sqrt

from _planar_reference import (FrameFEM, cantilever_lambdas, clamped_lambda, frame_count_mp,
                               frame_fem, frame_frequencies_mp, l_frame, l_frame_castigliano,
                               member_dynamic_stiffness_mp, portal_frame, rigid_body_lagrange,
                               rigid_body_reference, straight_cantilever)

@pytest.fixture(autouse=True)
def _mp_precision():
    """40 digits in every test: mpmath rounds each result (also K.T) to the current precision."""
    with mp.workdps(40):
        yield


MEMBER = dict(EI=2.0, EA=400.0, rhoA=1.5, L=0.8)
ANGLES = [0.0, 0.3, sp.pi / 2, 2.0, -sp.pi / 3, sp.pi]


def _mp(x):
    """mpf of a test number with the module's convention: a float means its decimal text."""
    return mpf(repr(x)) if isinstance(x, float) else mpf(str(sp.N(x, 45)))


def _rel(a, b):
    return abs(a - b) / abs(b)


def _mp_rotation(angle):
    c, s = cos(angle), sin(angle)
    return mp.matrix([[c, s, 0, 0, 0, 0], [-s, c, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0],
                      [0, 0, 0, c, s, 0], [0, 0, 0, -s, c, 0], [0, 0, 0, 0, 0, 1]])


def _textbook_matrices(EI, EA, rA, L):
    """Local static frame stiffness and consistent mass (Hermite bending, linear axial)."""
    a, b, m = EA / L, EI / L**3, rA * L / 420
    K = mp.matrix([[a, 0, 0, -a, 0, 0], [0, 12 * b, 6 * L * b, 0, -12 * b, 6 * L * b],
                   [0, 6 * L * b, 4 * L**2 * b, 0, -6 * L * b, 2 * L**2 * b],
                   [-a, 0, 0, a, 0, 0], [0, -12 * b, -6 * L * b, 0, 12 * b, -6 * L * b],
                   [0, 6 * L * b, 2 * L**2 * b, 0, -6 * L * b, 4 * L**2 * b]])
    M = mp.matrix([[140 * m, 0, 0, 70 * m, 0, 0], [0, 156 * m, 22 * L * m, 0, 54 * m, -13 * L * m],
                   [0, 22 * L * m, 4 * L**2 * m, 0, 13 * L * m, -3 * L**2 * m],
                   [70 * m, 0, 0, 140 * m, 0, 0], [0, 54 * m, 13 * L * m, 0, 156 * m, -22 * L * m],
                   [0, -13 * L * m, -3 * L**2 * m, 0, -22 * L * m, 4 * L**2 * m]])
    return K, M


def _norm(A):
    return max(abs(v) for v in A)


# ----------------------------------------------------------------- member dynamic stiffness
@pytest.mark.parametrize("angle", ANGLES)
def test_member_static_limit_and_consistent_mass(angle):
    # Reference: the textbook frame element.  K(0) is the static stiffness exactly; for small
    # lam, K(w) = K0 - w^2 M + O(w^4) with M the consistent (Hermite + linear) mass: at
    # lam = 1e-3 the O(w^4) term is lam^8 ~ 1e-24 of K0 (tolerance 1e-21), while the mass term
    # itself is lam^4 = 1e-12 of K0, so M is checked to 1e-9 relative.
    with mp.workdps(40):
        a = _mp(angle)
        EI, EA, rA, L = (mpf(repr(v)) for v in MEMBER.values())
        T = _mp_rotation(a)
        K0, M = _textbook_matrices(EI, EA, rA, L)
        K0, M = T.T * K0 * T, T.T * M * T
        assert _norm(member_dynamic_stiffness_mp(**MEMBER, angle=angle, omega=0) - K0) <= \
            mpf(10) ** -28 * _norm(K0)
        w = (mpf(10) ** -3 / L) ** 2 * sqrt(EI / rA)                 # lam = 1e-3
        Kw = member_dynamic_stiffness_mp(**MEMBER, angle=angle, omega=w)
        assert _norm(Kw - (K0 - w**2 * M)) <= mpf(10) ** -21 * _norm(K0)


@pytest.mark.parametrize("angle", ANGLES)
def test_member_static_stiffness_has_the_three_rigid_motions(angle):
    # Reference: a rigid translation in x, in y and a rotation about the input end
    # (X, Y) = theta (-(y - y_I), x - x_I) cost no force at w = 0 (exact; 1e-28 of |K| at 30 dps).
    with mp.workdps(40):
        a, L = _mp(angle), mpf("0.8")
        K = member_dynamic_stiffness_mp(**MEMBER, angle=angle, omega=0)
        for q in ([1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0],
                  [0, 0, 1, -L * sin(a), L * cos(a), 1]):
            assert _norm(K * mp.matrix(q)) <= mpf(10) ** -28 * _norm(K)


@pytest.mark.parametrize("omega", [0.7, 9.0, 31.0, 62.0, 150.0, 400.0])
def test_member_dynamic_stiffness_is_symmetric(omega):
    # Reference: reciprocity (Betti) makes K(w) symmetric at every w, also beyond the member's
    # clamped-clamped frequencies (lam up to 11, kappa L up to 15.5 here).  Tolerance 1e-27 of
    # the largest entry: 30-digit arithmetic with the cancellations of D = 1 - cos cosh.
    K = member_dynamic_stiffness_mp(**MEMBER, angle=0.4, omega=omega)
    assert _norm(K - K.T) <= mpf(10) ** -27 * _norm(K)


@pytest.mark.parametrize("omega", [0.3, 7.0, 40.0, 120.0])
def test_member_dynamic_stiffness_from_the_boundary_value_problem(omega):
    # Reference: a second derivation, numerical: the general solutions u = A cos + B sin
    # (kappa x), v = a cos + b sin + c cosh + d sinh (beta x); F (end forces of the
    # coefficients) times D^-1 (end displacements of the coefficients), at 40 digits.
    # Tolerance 1e-25 of the largest entry (the closed form is accurate to ~1e-30).
    with mp.workdps(40):
        EI, EA, rA, L = (mpf(repr(v)) for v in MEMBER.values())
        w = _mp(omega)
        b, k = sqrt(sqrt(rA * w**2 / EI)), w * sqrt(rA / EA)

        def phi(x):                        # v, v', v'', v''' for the four coefficients
            return [[cos(b * x), sin(b * x), cosh(b * x), sinh(b * x)],
                    [-b * sin(b * x), b * cos(b * x), b * sinh(b * x), b * cosh(b * x)],
                    [-b**2 * cos(b * x), -b**2 * sin(b * x), b**2 * cosh(b * x), b**2 * sinh(b * x)],
                    [b**3 * sin(b * x), -b**3 * cos(b * x), b**3 * sinh(b * x), b**3 * cosh(b * x)]]
        p0, pL = phi(mpf(0)), phi(L)
        Dv = mp.matrix([p0[0], p0[1], pL[0], pL[1]])
        Fv = mp.matrix([[EI * v for v in p0[3]], [-EI * v for v in p0[2]],
                        [-EI * v for v in pL[3]], [EI * v for v in pL[2]]])
        Kv = Fv * mp.inverse(Dv)
        Du = mp.matrix([[1, 0], [cos(k * L), sin(k * L)]])             # u(0), u(L)
        Fu = mp.matrix([[0, -EA * k], [-EA * k * sin(k * L), EA * k * cos(k * L)]])  # -EAu'(0), EAu'(L)
        Ku = Fu * mp.inverse(Du)
        K = member_dynamic_stiffness_mp(**MEMBER, angle=0, omega=omega)
        idx_v, idx_u = (1, 2, 4, 5), (0, 3)
        err = max([abs(K[idx_v[i], idx_v[j]] - Kv[i, j]) for i in range(4) for j in range(4)]
                  + [abs(K[idx_u[i], idx_u[j]] - Ku[i, j]) for i in range(2) for j in range(2)])
        assert err <= mpf(10) ** -25 * _norm(K)


def _condensed_fem(member, n_el, w, axial):
    """Dynamic stiffness K - w^2 M of a FEM of one member, condensed to its end DOFs."""
    fe = frame_fem([member], ("free", "free"), n_el, axial=axial)
    D = fe.K_full - w**2 * fe.M_full
    b = fe.joint_dofs[0] + fe.joint_dofs[-1]
    i = [k for k in range(len(D)) if k not in b]
    return D[np.ix_(b, b)] - D[np.ix_(b, i)] @ np.linalg.solve(D[np.ix_(i, i)], D[np.ix_(i, b)])


@pytest.mark.parametrize("omega", [3.0, 30.0, 80.0])              # lam = 1.6, 5.1, 8.3
def test_member_dynamic_stiffness_is_the_limit_of_condensed_fem(omega):
    # Reference: the FEM of one member (L = 1, angle 0.6) with 4, 8, 16 elements, condensed
    # to the end DOFs.  Observed orders (max-norm error, 8 -> 16): 3.975..3.999 with quadratic
    # axial elements, 1.986..2.060 with linear ones (the axial entries); Richardson:
    # quadratic one term (h^4), linear two terms (h^2, h^4).  The exact K must lie within
    # 0.2 |S_16 - R| of R (the extrapolated error of the finest mesh); measured <= 0.019
    # (quadratic) and 0.017 (linear), either BLAS thread count (>= 10x headroom).  Finer
    # meshes reach the condensation's rounding floor (~5e-12 relative) at w = 3.
    m = dict(MEMBER, L=1.0, angle=0.6)
    K = np.array(member_dynamic_stiffness_mp(**m, omega=omega).tolist(), dtype=float)
    for axial, (lo, hi) in (("quadratic", (3.9, 4.1)), ("linear", (1.9, 2.2))):
        S = [_condensed_fem(m, n, omega, axial) for n in (4, 8, 16)]
        e = [np.max(np.abs(s - K)) for s in S]
        assert lo <= math.log2(e[1] / e[2]) <= hi
        R = S[2] + (S[2] - S[1]) / 15 if axial == "quadratic" else (64 * S[2] - 20 * S[1] + S[0]) / 45
        assert np.max(np.abs(K - R)) <= 0.2 * np.max(np.abs(S[2] - R))


# ----------------------------------------------------------------- frames: closed forms
@pytest.mark.parametrize("angle", ANGLES)
def test_straight_cantilever_is_bending_union_axial_at_any_angle(angle):
    # Reference: closed form, union of lam_n^2 sqrt(EI/(rhoA L^4)) (1 + cos cosh = 0) and
    # (2n - 1) pi/(2L) sqrt(EA/rhoA).  Tolerance 1e-20 relative (solver at 30 digits).
    _, data, ref = straight_cantilever(angle, n=6)
    got = frame_frequencies_mp(data["members"], data["boundaries"], 6)
    assert all(_rel(g, r) <= mpf(10) ** -20 for g, r in zip(got, ref))


def _closed_form_union(bending_lams, EI, EA, rA, L, axial_multiples, n):
    with mp.workdps(40):
        EI, EA, rA, L = (mpf(repr(v)) for v in (EI, EA, rA, L))
        f = [lam**2 * sqrt(EI / (rA * L**4)) for lam in bending_lams]
        f += [q * mp.pi / L * sqrt(EA / rA) for q in axial_multiples]
        return sorted(f)[:n]


@pytest.mark.parametrize("case", ["cc", "cc-split", "pp", "ff-split", "pf"])
def test_single_line_chains_against_closed_forms(case):
    # Reference: closed forms of a straight member of length 1 at angle 0.4 (EI = 1, EA = 100,
    # rhoA = 1): clamped-clamped (1 - cos cosh = 0 | n pi, fixed-fixed rod: no free DOF, all
    # from J0), the same as two collinear halves (the even axial modes keep the middle joint
    # at rest: found at the member's clamped-clamped frequency), pinned-pinned (n pi | n pi),
    # free-free (three 0 rad/s, then 1 - cos cosh = 0 | n pi), pinned-free (one 0 rad/s, then
    # tan = tanh | (n - 1/2) pi).  Tolerance 1e-20 relative.
    p = dict(EI=1.0, EA=100.0, rhoA=1.0, angle=0.4)
    one, two = [dict(p, L=1.0)], [dict(p, L=0.5)] * 2
    with mp.workdps(40):
        cc = [clamped_lambda(k, 40) for k in range(1, 9)]
        pf = [findroot(lambda x: mp.tan(x) - mp.tanh(x), (k + mpf(1) / 4) * mp.pi) for k in range(1, 9)]
        pp = [k * mp.pi for k in range(1, 9)]
    n = 8
    whole, half = range(1, 9), [k - mpf(1) / 2 for k in range(1, 9)]

    def union(lams, multiples, count):
        return _closed_form_union(lams, 1, 100, 1, 1, multiples, count)
    members, bc, ref = {
        "cc": (one, ("clamped", "clamped"), union(cc, whole, n)),
        "cc-split": (two, ("clamped", "clamped"), union(cc, whole, n)),
        "pp": (one, ("pinned", "pinned"), union(pp, whole, n)),
        "ff-split": (two, ("free", "free"), [0] * 3 + union(cc, whole, n - 3)),
        "pf": (two, ("pinned", "free"), [0] + union(pf, half, n - 1)),
    }[case]
    got = frame_frequencies_mp(members, bc, n)
    for g, r in zip(got, ref):
        assert (g == 0) if r == 0 else _rel(g, r) <= mpf(10) ** -20


def test_tip_mass_cantilever_against_its_boundary_value_problem():
    # Reference: a cantilever at angle 0.5 with a tip mass m = 0.6 and rotary inertia J = 0.02
    # (joint_mass): axial modes from kappa L tan(kappa L) = rhoA L / m, bending modes from the
    # 4x4 determinant of v(0) = v'(0) = 0, EI v''(L) = J w^2 v'(L), -EI v'''(L) = m w^2 v(L),
    # each root bracketed on a grid and refined (independent of the dynamic stiffness).
    # Tolerance 1e-20 relative.
    EI, EA, rA, L, m, J = 2, 400, mpf("1.5"), 1, mpf("0.6"), mpf("0.02")
    data = [dict(EI=2.0, EA=400.0, rhoA=1.5, L=1.0, angle=0.5)]
    got = frame_frequencies_mp(data, ("clamped", "free"), 8, joint_mass={1: (0.6, 0.02)})
    with mp.workdps(40):
        def bend(lam):
            b = lam / L
            w2 = b**4 * EI / rA
            c, s, C, S = cos(lam), sin(lam), cosh(lam), sinh(lam)
            rows = [[1, 0, 1, 0], [0, 1, 0, 1],                       # v(0), v'(0)/b
                    [EI * b**2 * (-c) - J * w2 * b * (-s), EI * b**2 * (-s) - J * w2 * b * c,
                     EI * b**2 * C - J * w2 * b * S, EI * b**2 * S - J * w2 * b * C],
                    [-EI * b**3 * s - m * w2 * c, EI * b**3 * c - m * w2 * s,
                     -EI * b**3 * S - m * w2 * C, -EI * b**3 * C - m * w2 * S]]
            return mp.det(mp.matrix(rows))
        grid = [mpf(k) / 20 for k in range(1, 20 * 16)]       # roots ~pi apart
        vals = [bend(x) for x in grid]
        lams = [findroot(bend, (a, b), solver="anderson") for a, b, fa, fb in
                zip(grid, grid[1:], vals, vals[1:]) if fa * fb < 0]
        ref = [lam**2 * sqrt(EI / (rA * L**4)) for lam in lams]
        mu = rA * L / m
        ref += [findroot(lambda x: x * sin(x) - mu * cos(x), ((k - 1) * mp.pi, (k - mpf(1) / 2) * mp.pi),
                         solver="anderson") / L * sqrt(EA / rA) for k in range(1, 9)]
        ref = sorted(ref)[:8]
    assert all(_rel(g, r) <= mpf(10) ** -20 for g, r in zip(got, ref))


# ----------------------------------------------------------------- frames: against FEM
FRAMES = {"L-frame": l_frame, "portal": portal_frame}


@functools.lru_cache(maxsize=None)
def _fem_frequencies(name, axial, n_el):
    _, data, _ = FRAMES[name]()
    return frame_fem(data["members"], data["boundaries"], n_el, axial=axial).frequencies(10)


@pytest.mark.parametrize("name", FRAMES)
def test_fem_observed_order(name):
    # Reference: theory.  Hermite bending elements with consistent mass converge as h^4;
    # linear axial elements as h^2 and dominate the frame frequencies; quadratic axial
    # elements bring the frame to h^4.  Observed p = log2((f8 - f16)/(f16 - f32)), measured:
    # quadratic 3.946..4.000, linear 1.978..2.457 (the h^4 part still visible), either BLAS
    # thread count.
    for axial, lo, hi in (("quadratic", 3.85, 4.1), ("linear", 1.9, 2.7)):
        f = [_fem_frequencies(name, axial, n) for n in (8, 16, 32)]
        p = np.log2(np.abs(f[0] - f[1]) / np.abs(f[1] - f[2]))
        assert np.all((lo <= p) & (p <= hi)), (axial, p)


@pytest.mark.parametrize("name", FRAMES)
def test_exact_frequencies_are_the_richardson_limit_of_fem(name):
    # Reference: FEM on 8, 16, 32 elements per member, Richardson-extrapolated to R
    # (quadratic axial: one term h^4; linear axial: two terms h^2, h^4).  The exact value must
    # agree with the extrapolated FEM error estimate of the finest mesh: |exact - R| <=
    # tol |f32 - R|, tol = 0.15 (quadratic) / 0.01 (linear); measured <= 0.0116 / 0.00083
    # with either BLAS thread count (>= 12x headroom).  |f32 - R| is 3.8e-10..2.9e-6
    # (quadratic) and 1.4e-7..7.6e-4 (linear) relative; the two thread counts move f32 by
    # <= 1e-12 relative (eigen solver rounding).
    _, _, ref = FRAMES[name]()
    ref = np.array([float(x) for x in ref])
    for axial, tol in (("quadratic", 0.15), ("linear", 0.01)):
        f = [_fem_frequencies(name, axial, n) for n in (8, 16, 32)]
        R = f[2] + (f[2] - f[1]) / 15 if axial == "quadratic" else (64 * f[2] - 20 * f[1] + f[0]) / 45
        assert np.all(np.abs(ref - R) <= tol * np.abs(f[2] - R)), (axial, (ref - R) / (f[2] - R))
        assert np.all(f[2] > ref)                  # consistent mass: Rayleigh-Ritz upper bounds


@pytest.mark.parametrize("name", FRAMES)
def test_count_equals_fem_eigenvalues_below_each_midpoint(name):
    # Reference: the FEM with quadratic axial elements; its frequencies are upper bounds
    # (consistent mass) with errors <= 2.9e-6 (32 elements per member) and <= 4.6e-5 (16)
    # relative, >= 60x below the closest half-gap (0.14 %, modes 9 and 10 of the portal).
    # At each midpoint between consecutive exact frequencies, the Wittrick-Williams count, the
    # number of FEM eigenvalues (32 elements) below it and the inertia of K - w^2 M
    # (16 elements) must all equal the index (exact integers).
    _, data, ref = FRAMES[name]()
    fine = _fem_frequencies(name, "quadratic", 32)
    fe = frame_fem(data["members"], data["boundaries"], 16, axial="quadratic")
    for k in range(1, 10):
        mid = (ref[k - 1] + ref[k]) / 2
        assert frame_count_mp(data["members"], data["boundaries"], mid) == k
        assert np.sum(fine < float(mid)) == k and fe.count_below(float(mid)) == k


def test_reference_data_as_briefed():
    # Reference: the stated geometry and properties (the numbers later tests rely on).
    _, data, fl = l_frame()
    assert [float(m["angle"]) for m in data["members"]] == [math.pi / 2, 0.0]
    assert [m["L"] for m in data["members"]] == [1.0, 0.8] and data["boundaries"] == ("clamped", "free")
    assert all((m["EI"], m["EA"], m["rhoA"]) == (2.0, 400.0, 1.5) for m in data["members"])
    _, data, fp = portal_frame()
    assert [float(m["angle"]) for m in data["members"]] == [math.pi / 2, 0.0, -math.pi / 2]
    assert [m["L"] for m in data["members"]] == [1.0, 1.2, 1.0] and data["boundaries"] == ("clamped",) * 2
    assert len(fl) == len(fp) == 10
    assert all(a < b for a, b in zip(fl, fl[1:])) and all(a < b for a, b in zip(fp, fp[1:]))


# ----------------------------------------------------------------- rigid body (Lagrange)
def test_rigid_bar_on_two_springs_is_the_textbook_two_dof_bar():
    # Reference: the textbook rigid bar on two springs (coordinates: cm deflection x and
    # rotation theta; k1 at l1 left of the cm, k2 at l2 right): m J w^4 - (m K22 + J K11) w^2
    # + K11 K22 - K12^2 = 0, K11 = k1 + k2, K12 = k2 l2 - k1 l1, K22 = k1 l1^2 + k2 l2^2; plus
    # the axial mode sqrt(kx/m).  Exact rationals; tolerance 1e-25 relative.
    m, J, a, L, k1, k2, kx = 3, sp.Rational(1, 4), sp.Rational(2, 5), 1, 200, 500, 900
    M, K, w = rigid_body_lagrange(m, J, (a, 0), (L, 0), {"in": (kx, k1, 0), "out": (0, k2, 0)})
    l1, l2 = a, L - a
    K11, K12, K22 = k1 + k2, k2 * l2 - k1 * l1, k1 * l1**2 + k2 * l2**2
    w2 = sp.symbols("w2")
    roots = sp.solve(m * J * w2**2 - (m * K22 + J * K11) * w2 + K11 * K22 - K12**2, w2)
    ref = sorted([sp.sqrt(r) for r in roots] + [sp.sqrt(sp.Rational(kx, m))], key=float)
    assert all(_rel(g, mpf(str(sp.N(r, 40)))) <= mpf(10) ** -25 for g, r in zip(w, ref))


def test_rigid_body_off_line_against_centre_of_mass_coordinates():
    # Reference: a second derivation in centre-of-mass coordinates (numpy): M = diag(m, m, J),
    # a spring at r from the cm moves by B q, B = [[1, 0, -r_y], [0, 1, r_x]], K = sum B^T k B
    # + kt; eigenvalues by scipy.  Tolerance 1e-12 relative (double precision, cond(K) = 7;
    # measured 3.5e-16).
    import scipy.linalg
    _, d, w = rigid_body_reference()
    m, J, c = d["m"], d["J"], np.array(d["cm"])
    Mc, Kc = np.diag([m, m, J]), np.zeros((3, 3))
    for key, (kx, ky, kt) in d["springs"].items():
        r = (np.zeros(2) if key == "in" else np.array(d["out"])) - c
        B = np.array([[1, 0, -r[1]], [0, 1, r[0]]])
        Kc += B.T @ np.diag([kx, ky]) @ B
        Kc[2, 2] += kt
    ref = np.sqrt(scipy.linalg.eigh(Kc, Mc, eigvals_only=True))
    assert np.allclose([float(x) for x in w], ref, rtol=1e-12, atol=0)
    assert abs(d["cm"][1]) > 0.05 and abs(d["cm"][1] - d["cm"][0] * d["out"][1] / d["out"][0]) > 0.05


def test_rigid_body_mass_matrix_and_point_limits():
    # Reference: with every offset zero the body is a lumped mass and rotor: M = diag(m, m, J)
    # and w = sqrt(kx/m), sqrt(ky/m), sqrt(kt/J) exactly; with offsets, the mass matrix is
    # [[m, 0, -m cy], [0, m, m cx], [-m cy, m cx, J + m (cx^2 + cy^2)]] (parallel axes).
    M, K, w = rigid_body_lagrange(2, sp.Rational(1, 10), (0, 0), (0, 0), {"in": (8, 18, 1)})
    assert M == sp.diag(2, 2, sp.Rational(1, 10)) and K == sp.diag(8, 18, 1)
    assert all(_rel(g, r) <= mpf(10) ** -25 for g, r in zip(w, [2, 3, sqrt(10)]))
    M, _, _ = rigid_body_lagrange(2, sp.Rational(1, 10), (sp.Rational(3, 10), sp.Rational(-1, 5)),
                                  (1, 0), {"in": (1, 1, 0), "out": (0, 1, 0)})
    cx, cy = sp.Rational(3, 10), sp.Rational(-1, 5)
    assert M == sp.Matrix([[2, 0, -2 * cy], [0, 2, 2 * cx],
                           [-2 * cy, 2 * cx, sp.Rational(1, 10) + 2 * (cx**2 + cy**2)]])


# ----------------------------------------------------------------- statics (Castigliano)
LOADS = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (3.0, -2.0, 0.5)]


@pytest.mark.parametrize("load", LOADS)
@pytest.mark.parametrize("n_el", [1, 5])
def test_castigliano_l_frame_against_fem_statics(load, n_el):
    # Reference: the frame FEM (Hermite bending and linear axial elements are nodally exact
    # for end loads, any mesh).  Tolerance 1e-11 of the largest tip displacement (reactions:
    # of the largest load): double rounding times the condition number of K; measured
    # <= 6.4e-13 with either BLAS thread count.
    _, data, _ = l_frame()
    ref = l_frame_castigliano(*load)
    u, R = FrameFEM(data["members"], data["boundaries"], n_el).static({2: load})
    tip = [float(ref[k]) for k in ("X", "Y", "Theta")]
    scale = max(abs(v) for v in tip)
    assert np.max(np.abs(u[2] - tip)) <= 1e-11 * scale
    reactions = [float(ref[k]) for k in ("Rx", "Ry", "M_base")]
    assert np.max(np.abs(R[:3] - reactions)) <= 1e-11 * max(map(abs, load))


def test_castigliano_closed_form_as_printed():
    # Reference: the formulas of the docstring of l_frame_castigliano, exactly (rationals).
    EI1, EA1, L1, EI2, EA2, L2 = (sp.Rational(v) for v in ("2", "400", "1", "2", "400", "0.8"))
    for load in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (3, -2, "0.5")]:
        Fx, Fy, M0 = (sp.Rational(v) for v in load)
        r = l_frame_castigliano(Fx, Fy, M0)
        assert r["X"] == (Fx * L1**3 / 3 - (M0 + L2 * Fy) * L1**2 / 2) / EI1 + Fx * L2 / EA2
        assert r["Y"] == ((M0 * L2**2 / 2 + Fy * L2**3 / 3) / EI2
                          + ((M0 + L2 * Fy) * L1 * L2 - Fx * L1**2 * L2 / 2) / EI1 + Fy * L1 / EA1)
        assert r["Theta"] == ((M0 * L2 + Fy * L2**2 / 2) / EI2
                              + ((M0 + L2 * Fy) * L1 - Fx * L1**2 / 2) / EI1)
        assert r["M_base"] == -(M0 + L2 * Fy - L1 * Fx) and (r["Rx"], r["Ry"]) == (-Fx, -Fy)


# ----------------------------------------------------------------- input checks
def test_bad_boundary_and_empty_chain_are_refused():
    # Reference: the names of the arguments in the messages.
    with pytest.raises(ValueError, match="boundaries"):
        frame_frequencies_mp([dict(MEMBER, angle=0)], ("clamped", "sliding"), 2)
    with pytest.raises(ValueError, match="members"):
        frame_frequencies_mp([], ("clamped", "free"), 2)
    with pytest.raises(ValueError, match="axial"):
        frame_fem([dict(MEMBER, angle=0)], ("clamped", "free"), 2, axial="cubic")
    with pytest.raises(ValueError, match=r"members\[0\].*angle"):
        frame_fem([MEMBER], ("clamped", "free"), 2)
    with pytest.raises(ValueError, match="joint_mass"):
        frame_frequencies_mp([dict(MEMBER, angle=0)], ("clamped", "free"), 2, joint_mass={2: (1, 1)})
    with pytest.raises(ValueError, match="springs"):
        rigid_body_lagrange(1, 1, (0, 0), (1, 0), {"tip": (1, 1, 1)})
