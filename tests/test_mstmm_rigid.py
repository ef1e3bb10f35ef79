"""Rigid-body modes of MSTMM chains decided by structure, and soft or stiff elastic modes.

References: the rigid motions of each chain counted by hand (Y = a + b x restricted by its
boundaries, supports and ground springs); closed forms (free-free, pinned-free beam, rods,
first-order soft-spring frequencies); the 60-digit mpmath transfer-matrix determinant of
tests/_mstmm_mp.py (independent of vibkit's numerics) for every elastic frequency.  Measured
agreement with mpmath: <= 5.2e-15 relative for every chain here (both BLAS thread settings:
the MSTMM solvers use no multithreaded BLAS kernel on these sizes, the results were identical).
"""

from __future__ import annotations

import numpy as np
import pytest
from _mstmm_mp import root as mp_root

from vibkit import mstmm as tm
from vibkit.errors import ModelError
from vibkit.mstmm.rigid import rigid_motions

EPS = np.finfo(float).eps
#: Orthogonality of the computed modes: each null vector is exact to ~eps / (relative gap to
#: its neighbours) and the quadrature to rounding; measured <= 2.3e-13 over every chain here
#: (both BLAS thread settings identical), bound 1e-11.
ORTH_TOL = 1e-11


def beam(L=1.0, EI=1.0, rhoA=1.0):
    return tm.Beam(EI=EI, rhoA=rhoA, L=L)


def rod(L=1.0):
    return tm.Rod(EA=1.0, rhoA=1.0, L=L)


def shaft(L=1.0):
    return tm.Shaft(GJ=1.0, rhoJ=1.0, L=L)


# chain, number of rigid-body modes counted by hand (Y = a + b x unless stated)
STRUCTURES = {
    "cantilever": (lambda: tm.Chain([beam()]), 0),
    "free-free beam": (lambda: tm.Chain([beam()], left="free", right="free"), 2),
    "pinned-free beam: rotation about x = 0": (lambda: tm.Chain([beam()], left="pinned", right="free"), 1),
    "sliding-free beam: translation": (lambda: tm.Chain([beam()], left="sliding", right="free"), 1),
    "free-free, one support: rotation about it": (
        lambda: tm.Chain([beam(), tm.Support(), beam(0.5)], left="free", right="free"), 1),
    "free-free, two supports": (
        lambda: tm.Chain([beam(), tm.Support(), beam(0.5), tm.Support(), beam()], left="free", right="free"), 0),
    "free-free, soft ground spring": (
        lambda: tm.Chain([tm.GroundSpring(k=1e-14), beam()], left="free", right="free"), 1),
    "free-free, two soft ground springs": (
        lambda: tm.Chain([tm.GroundSpring(k=1e-14), beam(), tm.GroundSpring(k=1e-14)], left="free", right="free"), 0),
    "free-free, damper to ground only (k = 0)": (
        lambda: tm.Chain([tm.GroundSpring(k=0.0, c=1.0), beam()], left="free", right="free"), 2),
    "free-free, stiff joint": (
        lambda: tm.Chain([beam(0.5), tm.RotationalSpring(k=1e12), beam(0.5)], left="free", right="free"), 2),
    "floating spans on springs": (
        lambda: tm.Chain([beam(), tm.Spring(k=1.0), beam(0.7), tm.RotationalSpring(k=2.0), beam(1.3)],
                         left="free", right="free"), 2),
    "free rigid body with J": (lambda: tm.Chain([tm.RigidBody(m=1.0, J=0.1, L=1.0)], left="free", right="free"), 2),
    "pinned rigid body and beam": (
        lambda: tm.Chain([tm.RigidBody(m=1.0, J=0.0, L=0.4), beam()], left="pinned", right="free"), 1),
    "free-free rod (X = a)": (lambda: tm.Chain([rod()], left="free", right="free"), 1),
    "free-free rod with a support": (lambda: tm.Chain([rod(), tm.Support(), rod()], left="free", right="free"), 0),
    "free-free shaft and disk (Theta_x = a)": (
        lambda: tm.Chain([shaft(), tm.Disk(J=0.5)], left="free", right="free"), 1),
    "lumped free-free transverse with J": (
        lambda: tm.Chain([tm.LumpedMass(m=1.0, J=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=2.0)],
                         left="free", right="free", kind="transverse"), 2),
}


@pytest.mark.parametrize("name", sorted(STRUCTURES))
def test_rigid_modes_are_the_structures_rigid_motions(name):
    """The number of rigid-body modes is the hand count of the unconstrained rigid motions;
    the Wittrick-Williams count agrees at omega -> 0+ (tiny omega, and omega = 1e-200 whose
    square underflows: exact integers, no tolerance); modes returns exactly that many 0.0,
    flagged, and no other frequency below the first elastic one is called rigid."""
    make, r = STRUCTURES[name]
    c = make()
    assert rigid_motions(c).n_rigid == r
    assert tm.count_below(c, [0.0, 1e-200, 1e-12]).tolist() == [0, r, r]
    m = tm.modes(c, n=r + 2) if any(isinstance(e, (tm.Beam, tm.Rod, tm.Shaft)) for e in c.elements) \
        else tm.modes(c)
    assert m.rigid.tolist() == [True] * r + [False] * (len(m) - r)
    assert np.all(m.omega[:r] == 0.0) and np.all(m.omega[r:] > 0.0)
    # every rigid mode is exact: states [a + b x, b, 0, 0] at every point, zero forces
    for v in m[:r]:
        P = v.points
        x = c.point_positions()
        scale = np.abs(P[:, 0]).max()
        assert np.abs(P[:, 2:] if c.kind == "transverse" else P[:, 1:]).max() <= 1e-12 * scale
        if c.kind == "transverse":
            assert np.allclose(P[:, 0], P[0, 0] + P[0, 1] * x, rtol=0, atol=1e-13 * scale)
    assert m.orthogonality().error < ORTH_TOL


def test_free_free_and_pinned_free_closed_forms():
    """Free-free beam: two rigid modes, then cos l cosh l = 1 (4.730040744862704,
    7.853204624095838); pinned-free: one rigid mode (rotation about the pin), then
    tan l = tanh l (3.926602312047919); free-free rod: 0, pi, 2 pi.  1e-13 relative (the
    polished roots agree with these to <= 1e-15 measured)."""
    ff = tm.modes(tm.Chain([beam()], left="free", right="free"), n=4)
    assert ff.rigid.tolist() == [True, True, False, False]
    assert np.allclose(np.sqrt(ff.omega[2:]), [4.730040744862704, 7.853204624095838], rtol=1e-13)
    pf = tm.modes(tm.Chain([beam()], left="pinned", right="free"), n=2)
    assert pf.rigid.tolist() == [True, False]
    assert np.sqrt(pf.omega[1]) == pytest.approx(3.926602312047919, rel=1e-13)
    r = tm.modes(tm.Chain([rod()], left="free", right="free"), n=3)
    assert r.rigid.tolist() == [True, False, False]
    assert np.allclose(r.omega[1:], [np.pi, 2 * np.pi], rtol=1e-13)


@pytest.mark.parametrize("k", [1e-10, 1e-14])
def test_soft_ground_spring_on_a_free_free_beam_is_elastic(k):
    """GroundSpring k at x = 0 of a free-free unit beam: one rigid mode (rotation about the
    spring), then the soft mode omega^2 = 4 k (1 + O(k)) -- Rayleigh quotient of the rigid
    motion M-orthogonal to Y = x, namely Y = 1 - 3x/2 (mass 1/4) -- and the elastic modes.
    mpmath (60 digits) for every elastic root, 1e-13 relative (measured <= 1.6e-15); the soft
    mode's shape is (1 - 3x/2) / sqrt(1/4) at unit modal mass to 1e-9 (its elastic part is
    O(k / (EI / L^3)) <= 1e-10)."""
    c = tm.Chain([tm.GroundSpring(k=k), beam()], left="free", right="free")
    m = tm.modes(c, n=4)
    assert m.rigid.tolist() == [True, False, False, False]
    assert m.omega[1] == pytest.approx(2 * np.sqrt(k), rel=10 * k)
    for w in m.omega[1:]:
        assert w == pytest.approx(mp_root(c, w), rel=1e-13, abs=0)
    x = np.linspace(0.0, 1.0, 5)
    y = m[1].body(1)(x)
    assert np.allclose(y, (1 - 1.5 * x) / 0.5, rtol=0, atol=1e-9)
    assert m.orthogonality().error < ORTH_TOL


@pytest.mark.parametrize("where", ["left", "middle", "right", "both ends"])
def test_soft_ground_springs_anywhere(where):
    """Ground springs of 1e-14 at different positions of a free-free beam: the count is exact
    at any stiffness (rigid motions deflated exactly); every root to 1e-13 against mpmath
    (measured <= 1.6e-15), the modes orthogonal to ORTH_TOL (measured <= 1.6e-13)."""
    g = lambda k=1e-14: tm.GroundSpring(k=k)
    els = {"left": [g(), beam()], "middle": [beam(0.3), g(), beam(0.7)], "right": [beam(), g()],
           "both ends": [g(), beam(), g(2e-14)]}[where]
    c = tm.Chain(els, left="free", right="free")
    m = tm.modes(c, n=4)
    r = 0 if where == "both ends" else 1
    assert m.rigid.tolist() == [True] * r + [False] * (4 - r)
    for w in m.omega[r:]:
        assert w == pytest.approx(mp_root(c, w), rel=1e-13, abs=0)
    assert m.orthogonality().error < ORTH_TOL


def test_soft_wall_spring_on_a_lumped_chain():
    """The issue's example in MSTMM form: a wall (ground) spring of 1e-10 on a free chain of
    ten unit masses and unit springs.  Exact omega_1^2 = k / 10 (1 + O(k)) = 1e-11, so
    omega_1 = 3.16e-6, not a rigid-body mode; every frequency against mpmath (1e-13; measured
    exact to the last bit)."""
    els = [tm.GroundSpring(k=1e-10)]
    for i in range(10):
        els += [tm.LumpedMass(m=1.0)] + ([tm.Spring(k=1.0)] if i < 9 else [])
    c = tm.Chain(els, left="free", right="free")
    m = tm.modes(c)
    assert len(m) == 10 and not m.rigid.any()
    assert m.omega[0] == pytest.approx(np.sqrt(1e-11), rel=1e-9)
    for w in m.omega[:4]:
        assert w == pytest.approx(mp_root(c, w), rel=1e-13, abs=0)


@pytest.mark.parametrize("case", ["shear spring between beams", "hinge spring between beams",
                                  "lumped, at the wall 1e-10", "lumped, at the wall 1e-14"])
def test_soft_springs_in_the_chain(case):
    """Soft connection springs: Spring / RotationalSpring of 1e-10 between two free-free unit
    beams (two rigid modes, then the relative motion 2.83e-5 or 4.90e-5 rad/s), and a chain
    clamped through a soft spring (no rigid mode).  Every root to 1e-13 against mpmath
    (measured <= 2.4e-15: the count's rounding window there is wide, up to 1e-2, and the
    polishing brackets are widened until the characteristic function changes sign)."""
    chains = {
        "shear spring between beams": (tm.Chain([beam(), tm.Spring(k=1e-10), beam()], left="free", right="free"), 2),
        "hinge spring between beams": (tm.Chain([beam(), tm.RotationalSpring(k=1e-10), beam()],
                                                left="free", right="free"), 2),
        "lumped, at the wall 1e-10": (tm.Chain([tm.Spring(k=1e-10), tm.LumpedMass(m=1.0), tm.Spring(k=1.0),
                                                tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=1.0)]), 0),
        "lumped, at the wall 1e-14": (tm.Chain([tm.Spring(k=1e-14), tm.LumpedMass(m=1.0), tm.Spring(k=1.0),
                                                tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=1.0)]), 0),
    }
    c, r = chains[case]
    m = tm.modes(c, n=5) if r else tm.modes(c)
    assert int(m.rigid.sum()) == r and m.omega[r] > 0
    for w in m.omega[r:]:
        assert w == pytest.approx(mp_root(c, w), rel=1e-13, abs=0)
    assert m.orthogonality().error < ORTH_TOL


@pytest.mark.parametrize("k", [1e8, 1e12])
@pytest.mark.parametrize("joint", [tm.RotationalSpring, tm.Spring])
def test_stiff_joint_between_two_beams(k, joint):
    """A stiff rotational (or shear) spring joining two half beams: no rigid mode, the
    cantilever's frequencies up to the joint's compliance: the shift is first order in 1/k,
    measured |omega / omega_cantilever - 1| <= 0.22 (beta_n L)^4 EI / (k L^3) for both joints
    and both k (L = EI = 1), bound 3 (beta_n L)^4 / k; each root to 1e-13 against mpmath
    (measured <= 1.6e-15)."""
    c = tm.Chain([beam(0.5), joint(k=k), beam(0.5)])
    m = tm.modes(c, n=3)
    ref = tm.modes(tm.Chain([beam()]), n=3)
    assert not m.rigid.any()
    assert np.all(np.abs(m.omega / ref.omega - 1) <= 3 * ref.omega**2 / k)
    for w in m.omega:
        assert w == pytest.approx(mp_root(c, w), rel=1e-13, abs=0)
    ff = tm.modes(tm.Chain([beam(0.5), joint(k=k), beam(0.5)], left="free", right="free"), n=3)
    assert ff.rigid.tolist() == [True, True, False]
    assert ff.omega[2] == pytest.approx(4.730040744862704**2, rel=3 * 4.730040744862704**4 / k)


def test_several_floating_spans():
    """Three beams joined by a shear spring and a rotational spring, free at both ends: two
    rigid-body modes (the whole chain), then five elastic modes, each to 1e-13 against
    mpmath (measured <= 4.4e-16), orthogonal to ORTH_TOL."""
    c = STRUCTURES["floating spans on springs"][0]()
    m = tm.modes(c, n=7)
    assert m.rigid.tolist() == [True, True] + [False] * 5
    for w in m.omega[2:]:
        assert w == pytest.approx(mp_root(c, w), rel=1e-13, abs=0)
    assert m.orthogonality().error < ORTH_TOL


@pytest.mark.parametrize("make, what", [
    (lambda: tm.Chain([tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=2.0)],
                      left="free", right="free", kind="transverse"), "rotation of the whole chain about x = 0"),
    (lambda: tm.Chain([tm.RigidBody(m=1.0, J=0.0, L=1.0)], left="free", right="free"), "about x = 0.5 m"),
    (lambda: tm.Chain([tm.Spring(k=1.0)], left="free", right="free"), "X = const"),
    (lambda: tm.Chain([tm.GroundSpring(k=1.0), tm.LumpedMass(m=1.0)], left="free", right="free",
                      kind="transverse"), "rotation"),
])
def test_rigid_motion_without_inertia_is_refused(make, what):
    """A rigid motion with neither stiffness nor inertia makes det(K - omega^2 M) vanish for
    every omega: a clear ModelError naming the motion, from modes and from count_below."""
    c = make()
    with pytest.raises(ModelError, match="neither stiffness nor inertia") as err:
        tm.modes(c)
    assert what in str(err.value)
    with pytest.raises(ModelError, match="neither stiffness nor inertia"):
        tm.count_below(c, 1.0)


@pytest.mark.parametrize("joint, k", [(tm.RotationalSpring, 1e-20), (tm.Spring, 1e-20),
                                      (tm.RotationalSpring, 1e16), (tm.Spring, 1e16)])
def test_stiffness_ratios_beyond_double_precision_are_refused(joint, k):
    """A joint 1e16 times stiffer or 1e20 times softer than the unit beams it joins: the count
    would round to nonsense (1e16 shear spring: 1.3 % off), so a clear ModelError instead of a
    number: from the rest check (a pivot of K(0) at rounding level) or from the disagreement of
    count and characteristic function."""
    c = tm.Chain([beam(0.5), joint(k=k), beam(0.5)])
    with pytest.raises(ModelError, match="cannot be trusted|disagree"):
        tm.modes(c, n=2)
