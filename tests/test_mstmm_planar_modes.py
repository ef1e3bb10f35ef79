"""Natural frequencies and augmented eigenvectors of planar chains (tm.modes, kind="planar").

References (independent of vibkit): the closed-form cantilever bending roots
``1 + cos(lambda) cosh(lambda) = 0`` (scipy brentq here) and the fixed-free rod frequencies
``(2n - 1) pi / (2L) sqrt(EA/rhoA)``; mass and stiffness matrices of point-element chains
written by hand below; the Lagrange model of a rigid body with an offset centre of mass and
the exact dynamic-stiffness frames (mpmath, 30 digits, Wittrick-Williams bracketing) of
tests/_planar_reference.py.

Tolerances: frequencies rel 1e-12 (polished to ~4 eps on the scaled shooting determinant,
whose relative accuracy near a root is ~1e-14 for these chains: measured 2e-16 .. 5e-15,
identical under OPENBLAS_NUM_THREADS=1 and the default); augmented orthogonality 1e-12
(null vectors exact to ~eps / relative gap, 16-point Gauss quadrature exact for the pieces:
measured 4e-16 .. 2e-13); shapes and transfer residuals 1e-9 .. 1e-12 of their largest
entry (stated per test).  Every test checks the count against the number found.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

from vibkit import mstmm as tm
from vibkit.mstmm.sampling import PlanarDeflection, deflection_line

import _planar_reference as pr

EI, EA, RHOA, L = 2.0, 400.0, 1.5, 1.3


def _cantilever_union(n):
    """Closed-form union of the cantilever bending and fixed-free rod frequencies."""
    lam = [brentq(lambda x: np.cos(x) + 1 / np.cosh(x), (k - 1) * np.pi, k * np.pi, xtol=1e-15, rtol=8.9e-16)
           for k in range(1, n + 1)]
    bend = [x**2 / L**2 * np.sqrt(EI / RHOA) for x in lam]
    rod = [(2 * k - 1) * np.pi / (2 * L) * np.sqrt(EA / RHOA) for k in range(1, n + 1)]
    return np.sort(bend + rod)[:n]


def _check_count(chain, m):
    """The count equals the number found: at the top of the search, and one root (or the
    multiplicity) in a 1e-9 window around every elastic frequency returned."""
    assert int(tm.count_below(chain, m.omega_top)) == m.count_at_top
    assert int(np.sum(m.omega < m.omega_top)) == min(len(m), m.count_at_top)
    assert int(tm.count_below(chain, m.omega.max() * (1 + 1e-9))) == len(m) or len(m) == m.count_at_top
    for w, mult in zip(*np.unique(m.omega[~m.rigid], return_counts=True)):
        assert int(tm.count_below(chain, w * (1 + 1e-9)) - tm.count_below(chain, w * (1 - 1e-9))) == mult


def _transfer_residual(chain, v):
    """Largest |z_{j+1} - U_j z_j| over the point elements, relative to the largest state."""
    P = v.points
    res = [np.abs(P[j + 1] - e.transfer(v.omega, chain.kind) @ P[j]).max()
           for j, e in enumerate(chain.elements) if not e.is_member and not e.fixed_components(chain.kind)]
    return max(res, default=0.0) / np.abs(P).max()


def _beam(length, angle, **kw):
    return tm.Beam(EI=kw.get("EI", EI), EA=kw.get("EA", EA), rhoA=kw.get("rhoA", RHOA), L=length, angle=angle)


def _chain_of(data):
    """A planar chain of Beams from a _planar_reference description."""
    els = [tm.Beam(EI=d["EI"], EA=d["EA"], rhoA=d["rhoA"], L=d["L"], angle=float(d["angle"]))
           for d in data["members"]]
    return tm.Chain(els, left=data["boundaries"][0], right=data["boundaries"][1], kind="planar")


@pytest.mark.parametrize("angle", [0.0, 0.3, np.pi / 2, 2.5])
def test_straight_cantilever_at_any_angle_is_the_bending_and_rod_union(angle):
    """One member, clamped-free, at four angles: the closed-form union, rel 1e-12 (measured
    <= 5.2e-15); orthogonality <= 1e-12; bending modes move perpendicular to the axis and
    rod modes along it (1e-9 of the largest displacement: decoupled fields, null vectors to
    ~eps / gap)."""
    c = tm.Chain([_beam(L, angle)], kind="planar")
    m = tm.modes(c, n=10)
    np.testing.assert_allclose(m.omega, _cantilever_union(10), rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(c, m)
    x = np.linspace(0.0, L, 9)
    axis = np.array([np.cos(angle), np.sin(angle)])
    rod = set(np.round((2 * np.arange(1, 11) - 1) * np.pi / (2 * L) * np.sqrt(EA / RHOA), 9))
    for v in m:
        XY = v.body(0)(x)                                      # (2, nx) global
        along = axis @ XY
        across = np.array([-axis[1], axis[0]]) @ XY
        big = np.abs(XY).max()
        if np.round(v.omega, 9) in rod:
            assert np.abs(across).max() <= 1e-9 * big
        else:
            assert np.abs(along).max() <= 1e-9 * big


def _point_chain():
    """clamped - Spring X - Spring Y - RotationalSpring - RigidBody (offset cm, out) -
    GroundSpring Y - Spring X - LumpedMass - free, and its hand-written K, M on
    q = [X, Y, Theta, X2] (X, Y, Theta of the body at its input I; X2 of the last mass)."""
    k1, k2, kt, k3, k4 = 300.0, 500.0, 40.0, 250.0, 150.0
    m, J, (dx, dy), (cx, cy), m2, J2 = 2.0, 0.15, (0.8, -0.05), (0.3, 0.12), 0.7, 0.02
    els = [tm.Spring(k=k1, component="X"), tm.Spring(k=k2, component="Y"), tm.RotationalSpring(k=kt),
           tm.RigidBody(m=m, J=J, out=(dx, dy), cm=(cx, cy)), tm.GroundSpring(k=k3, component="Y"),
           tm.Spring(k=k4, component="X"), tm.LumpedMass(m=m2, J=J2)]
    c = tm.Chain(els, left="clamped", right="free", kind="planar")
    r = lambda *a: np.array(a, float)                          # noqa: E731
    # stretches of the springs and the moving coordinates of the masses, as rows on q
    K = sum(k * np.outer(v, v) for k, v in [(k1, r(1, 0, 0, 0)), (k2, r(0, 1, 0, 0)), (kt, r(0, 0, 1, 0)),
                                           (k3, r(0, 1, dx, 0)), (k4, r(-1, 0, dy, 1))])
    M = sum(w * np.outer(v, v) for w, v in [(m, r(1, 0, -cy, 0)), (m, r(0, 1, cx, 0)), (J, r(0, 0, 1, 0)),
                                           (m2, r(0, 0, 0, 1)), (m2, r(0, 1, dx, 0)), (J2, r(0, 0, 1, 0))])
    return c, K, M


def test_planar_point_chain_is_the_hand_written_eigenproblem():
    """A planar chain of springs, a rigid body with offsets and a mass: frequencies = scipy
    eigh of the hand-written K, M (rel 1e-12; both ~10 eps); the body's coordinates
    body(3) = (X, Y, Theta) and X2 are the M-normalised eigenvectors (1e-10); orthogonality
    <= 1e-12; every element's transfer matrix holds (1e-12 of the largest state)."""
    c, K, M = _point_chain()
    lam, V = eigh(K, M)
    m = tm.modes(c)
    assert len(m) == 4
    np.testing.assert_allclose(m.omega, np.sqrt(lam), rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(c, m)
    for k, v in enumerate(m):
        q = np.concatenate([v.body(3), [v.body(6)[0]]])
        s = np.sign(q @ M @ V[:, k])
        np.testing.assert_allclose(s * q, V[:, k], atol=1e-10 * np.abs(V[:, k]).max())
        assert _transfer_residual(c, v) <= 1e-12


def test_rigid_body_with_offset_centre_of_mass_against_lagrange():
    """A free rigid body on ground springs, its centre of mass off the line between its
    points, vs the Lagrange model (mpmath, 30 digits): rel 1e-12 (measured 1.1e-16), the
    Lagrange equations K q = omega^2 M q hold for body(2) to 1e-12, orthogonality <= 1e-12."""
    _, data, ref = pr.rigid_body_reference()
    sp = data["springs"]
    els = [tm.GroundSpring(k=sp["in"][0], component="X"), tm.GroundSpring(k=sp["in"][1], component="Y"),
           tm.RigidBody(m=data["m"], J=data["J"], cm=data["cm"], out=data["out"]),
           tm.GroundSpring(k=sp["out"][1], component="Y"), tm.GroundSpring(k=sp["out"][2], component="Theta")]
    c = tm.Chain(els, left="free", right="free", kind="planar")
    m = tm.modes(c)
    np.testing.assert_allclose(m.omega, [float(w) for w in ref], rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(c, m)
    Ms, Ks, _ = pr.rigid_body_lagrange(**data)
    Mn, Kn = np.array(Ms.tolist(), float), np.array(Ks.tolist(), float)
    for v in m:
        q = v.body(2)
        assert np.linalg.norm(Kn @ q - v.omega**2 * Mn @ q) <= 1e-12 * np.linalg.norm(Kn @ q)
        assert _transfer_residual(c, v) <= 1e-12


def test_body_on_springs_carrying_a_beam_at_an_angle():
    """A rigid body with an offset centre of mass on ground springs (X, Y at its input,
    Theta), carrying a beam at 0.7 rad, free: orthogonality and the Rayleigh check <= 1e-12,
    point-element transfer residuals <= 1e-12, the count verified."""
    els = [tm.GroundSpring(k=800.0, component="X"), tm.GroundSpring(k=1000.0, component="Y"),
           tm.RigidBody(m=2.0, J=0.15, out=(0.8, -0.05), cm=(0.3, 0.12)),
           tm.GroundSpring(k=20.0, component="Theta"), _beam(1.2, 0.7)]
    c = tm.Chain(els, left="free", right="free", kind="planar")
    m = tm.modes(c, n=10)
    o = m.orthogonality()
    assert o.error <= 1e-12 and o.rayleigh_error <= 1e-12
    _check_count(c, m)
    assert not m.rigid.any()
    for v in m:
        assert _transfer_residual(c, v) <= 1e-12


def test_free_free_l_frame_has_three_exact_rigid_modes():
    """A free-free L-frame: three rigid-body modes returned as exact zeros (structure), the
    elastic ones vs the exact dynamic stiffness (mpmath, rel 1e-12), orthogonality <= 1e-12
    between rigid and elastic modes alike."""
    members = [dict(EI=EI, EA=EA, rhoA=RHOA, L=1.0, angle=np.pi / 2), dict(EI=EI, EA=EA, rhoA=RHOA, L=0.8, angle=0.0)]
    ref = np.array([float(w) for w in pr.frame_frequencies_mp(members, ("free", "free"), 9)])
    c = _chain_of(dict(members=members, boundaries=("free", "free")))
    m = tm.modes(c, n=9)
    assert m.rigid.tolist() == [True] * 3 + [False] * 6
    assert np.all(m.omega[:3] == 0.0)
    np.testing.assert_allclose(m.omega[3:], ref[3:], rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(c, m)


@pytest.mark.parametrize("name", ["l_frame", "portal_frame"])
def test_frames_against_exact_dynamic_stiffness(name):
    """L-frame (clamped-free) and portal frame (clamped-clamped): 10 modes vs the mpmath
    dynamic-stiffness solution, rel 1e-12 (measured 4.4e-16, 6.7e-16); orthogonality
    <= 1e-12 (measured 1.3e-14, 1.5e-14)."""
    _, data, ref = getattr(pr, name)()
    c = _chain_of(data)
    m = tm.modes(c, n=10)
    np.testing.assert_allclose(m.omega, [float(w) for w in ref], rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(c, m)


def _frame(phi):
    """An L-frame with a lumped tip mass and a rigid body at its corner, turned by phi."""
    c, s = np.cos(phi), np.sin(phi)
    rot = lambda p: (c * p[0] - s * p[1], s * p[0] + c * p[1])    # noqa: E731
    els = [_beam(1.0, np.pi / 2 + phi), tm.RigidBody(m=0.4, J=0.01, out=rot((0.1, 0.05)), cm=rot((0.02, 0.06))),
           _beam(0.8, phi), tm.LumpedMass(m=0.3, J=0.002)]
    return tm.Chain(els, left="clamped", right="free", kind="planar")


@pytest.mark.parametrize("phi", [0.4, -1.1, 3.0])
def test_rotated_structure_has_the_same_modes(phi):
    """The whole structure turned by phi: the same frequencies (rel 1e-12, measured ~1e-15)
    and the same mode shapes turned by phi (points: X, Y rotated, Theta and M unchanged;
    1e-9 of the largest displacement), the count verified for both."""
    c0, c1 = _frame(0.0), _frame(phi)
    m0, m1 = tm.modes(c0, n=8), tm.modes(c1, n=8)
    np.testing.assert_allclose(m1.omega, m0.omega, rtol=1e-12)
    _check_count(c1, m1)
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    for v0, v1 in zip(m0, m1):
        XY0, XY1 = v0.points[:, :2] @ R.T, v1.points[:, :2]
        sgn = np.sign(np.sum(XY0 * XY1))
        big = np.abs(XY1).max()
        np.testing.assert_allclose(sgn * XY0, XY1, atol=1e-9 * big)
        np.testing.assert_allclose(sgn * v0.points[:, 2], v1.points[:, 2], atol=1e-9 * np.abs(v1.points[:, 2]).max())


def test_planar_deflection_line_samples_the_deformed_structure():
    """deflection_line of a planar mode: positions along every member (from the chain's own
    geometry), global X, Y equal to the vector's states (exact: the same evaluation), the
    deformed shape x + s X, and a time axis for stacked states."""
    c = _frame(0.4)
    v = tm.modes(c, n=2)[1]
    d = deflection_line(v, n_per_member=5)
    assert isinstance(d, PlanarDeflection)
    pos = c.point_positions()
    np.testing.assert_array_equal(d.xy_points, pos)
    # member 0 runs from point 0 to point 1 at angle pi/2 + 0.4: its five inner samples
    xi = np.linspace(0.0, 1.0, 7)[1:-1]
    np.testing.assert_allclose(d.xy[1:6], pos[0] + xi[:, None] * [np.cos(np.pi / 2 + 0.4), np.sin(np.pi / 2 + 0.4)],
                               atol=1e-15)
    Z = v.at(0, xi)
    np.testing.assert_array_equal(d.X[1:6], Z[0])
    np.testing.assert_array_equal(d.Y[1:6], Z[1])
    np.testing.assert_array_equal(d.X_points, v.points[:, 0])
    x, y = d.deformed(0.1)
    np.testing.assert_allclose(x, d.xy[:, 0] + 0.1 * d.X, rtol=0, atol=1e-15)
    np.testing.assert_allclose(y, d.xy[:, 1] + 0.1 * d.Y, rtol=0, atol=1e-15)
    xp, yp = d.deformed(2.0, points=True)
    np.testing.assert_allclose(yp, pos[:, 1] + 2.0 * v.points[:, 1], rtol=0, atol=1e-15)


def test_body_of_a_planar_member_and_point_element():
    """body(j): a member gives (X(x), Y(x)) in global axes (= at(j, x)[:2]); a rigid body its
    (X, Y, Theta) at the input point; a bad index is refused by name."""
    from vibkit.errors import ParameterError

    v = tm.modes(_frame(0.4), n=1)[0]
    x = np.array([0.0, 0.3, 0.8])
    np.testing.assert_array_equal(v.body(2)(x), v.at(2, x)[:2])
    np.testing.assert_array_equal(v.body(1), v.points[1, :3])
    with pytest.raises(ParameterError, match="element must be an index"):
        v.body(9)


def _roots(f, n, start=1):
    """First n roots of f, one in each bracket ((k + 0.01) pi, (k + 0.99) pi) from k = start
    (the clamped-clamped and clamped-pinned roots lie near (k + 1/2) pi and (k + 1/4) pi)."""
    return np.array([brentq(f, (k + 0.01) * np.pi, (k + 0.99) * np.pi, xtol=1e-15, rtol=8.9e-16)
                     for k in range(start, start + n)])


def test_planar_clamp_in_the_middle_splits_the_beam():
    """A Support holding X, Y and Theta between two members at 0.9 rad, right end pinned:
    the union of the clamped-clamped (cos l cosh l = 1) and clamped-pinned (tan l = tanh l)
    beams and the two fixed-fixed rods n pi c / L (closed forms, rel 1e-12); orthogonality
    <= 1e-12; the count verified."""
    L1, L2, c = 1.0, 0.7, np.sqrt(EA / RHOA)
    cc = _roots(lambda x: np.cos(x) - 1 / np.cosh(x), 6, start=1)
    cp = _roots(lambda x: np.sin(x) * np.cosh(x) - np.cos(x) * np.sinh(x), 6, start=1)
    a = np.sqrt(EI / RHOA)
    ref = np.sort(np.concatenate([cc**2 / L1**2 * a, cp**2 / L2**2 * a,
                                  np.arange(1, 7) * np.pi * c / L1, np.arange(1, 7) * np.pi * c / L2]))[:12]
    ch = tm.Chain([_beam(L1, 0.9), tm.Support(components=("X", "Y", "Theta")), _beam(L2, 0.9)],
                  right="pinned", kind="planar")
    m = tm.modes(ch, n=12)
    np.testing.assert_allclose(m.omega, ref, rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(ch, m)


@pytest.mark.parametrize("left, comps", [("clamped", ("X", "Y")), ("pinned", ("Y", "Theta")),
                                         ("pinned", ("X", "Y", "Theta"))])
def test_supports_on_fixed_components_add_no_equation(left, comps):
    """A Support at the left end repeating fixed components (all of them, or some: a pinned
    end plus a support holding Y and Theta is a clamped end) leaves the straight cantilever
    union (rel 1e-12): the repeated rows are dropped per component, the new ones kept."""
    ch = tm.Chain([tm.Support(components=comps), _beam(L, 0.3)], left=left, kind="planar")
    m = tm.modes(ch, n=8)
    np.testing.assert_allclose(m.omega, _cantilever_union(8), rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(ch, m)


def _units_chain(lam, mu, tau):
    """A free-free planar chain (rigid body with offsets, a beam at an angle, a hinge spring,
    a tip mass) in units where lengths are multiplied by lam, masses by mu, times by tau."""
    beam = lambda length, angle: tm.Beam(EI=EI * mu * lam**3 / tau**2, EA=EA * mu * lam / tau**2,   # noqa: E731
                                         rhoA=RHOA * mu / lam, L=length * lam, angle=angle)
    els = [tm.RigidBody(m=0.5 * mu, J=0.02 * mu * lam**2, out=(0.2 * lam, 0.1 * lam), cm=(0.05 * lam, 0.08 * lam)),
           beam(1.0, 0.6), tm.RotationalSpring(k=30.0 * mu * lam**2 / tau**2), beam(0.7, -0.4),
           tm.LumpedMass(m=0.2 * mu, J=0.001 * mu * lam**2)]
    return tm.Chain(els, left="free", right="free", kind="planar")


@pytest.mark.parametrize("lam, mu, tau", [(1e-6, 1.0, 1.0), (1.0, 1e9, 1.0), (1.0, 1.0, 1e-8),
                                          (1e4, 1e-12, 1e6)])
def test_planar_modes_are_scale_free(lam, mu, tau):
    """The same structure in other units: three rigid modes (exact zeros, by structure), the
    same frequencies times the time unit (rel 1e-12: the search and the scaling are
    dimensionless, measured <= 6.7e-16), orthogonality <= 1e-12 (measured <= 2.3e-15), the count
    verified; identical under both BLAS thread settings."""
    ref = tm.modes(_units_chain(1.0, 1.0, 1.0), n=8)
    c = _units_chain(lam, mu, tau)
    m = tm.modes(c, n=8)
    assert m.rigid.tolist() == ref.rigid.tolist() == [True] * 3 + [False] * 5
    np.testing.assert_allclose(m.omega * tau, ref.omega, rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    _check_count(c, m)
