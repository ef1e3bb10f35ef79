"""Exercise 08 (a planar lamp-post frame with MSTMM): expected answers against independent
references, right answers accepted, every recognised typical mistake given its hint.

References (none of them vibkit's solver):

* ``tests/_planar_reference.frame_frequencies_mp``: the exact dynamic stiffness of the frame
  (rod and beam functions in mpmath, 30 digits), every root bracketed by its own
  Wittrick-Williams count;
* ``tests/_planar_reference.frame_fem``: an own numpy frame FEM (Hermite bending, linear axial,
  consistent mass), for the convergence part and for a finite-element mass matrix;
* the orthogonality theorem (the normalised augmented mass products are the identity).

Tolerances: the checker accepts ``2e-3`` relative per frequency (answers typed from 4-digit
printouts); every slipped frame differs from the right one by at least 1 % in some frequency
(measured with the reference, asserted below), so the verdicts cannot flip on rounding.
"""

from __future__ import annotations

import functools
import re

import numpy as np
import pytest
import sympy as sp

import vibkit as vk
from vibkit import exercises as vx
from vibkit import mstmm as tm
from vibkit.exercise_data import ex08_planar as ex

from _planar_reference import frame_fem, frame_frequencies_mp

G = vx.given("ex08")


def _status(fb, status, pattern=None):
    assert fb.status == status, fb.message
    if pattern is not None:
        assert re.search(pattern, fb.message), fb.message
    return fb


def _members(col=np.pi / 2, arm=np.pi / 6, *, EA=True, J=None, lamp="tip", L=None):
    """Elements as a student writes them."""
    L1, L2 = (G["L1"], G["L2"]) if L is None else L
    ea = {"EA": G["EA"]} if EA else {}
    b1 = tm.Beam(EI=G["EI"], rhoA=G["rhoA"], L=L1, angle=col, **ea)
    b2 = tm.Beam(EI=G["EI"], rhoA=G["rhoA"], L=L2, angle=arm, **ea)
    lm = tm.LumpedMass(m=G["m"], J=G["J"] if J is None else J)
    return {"tip": [b1, b2, lm], "corner": [b1, lm, b2], "none": [b1, b2]}[lamp]


def _frame(members=None, left="clamped", right="free"):
    return tm.Chain(_members() if members is None else members, left=left, right=right,
                    kind="planar")


@functools.cache
def _exact(col="pi/2", arm="pi/6", n=5, boundaries=("clamped", "free")):
    """Exact frequencies of the frame (mpmath dynamic stiffness, 30 digits) as floats."""
    props = dict(EI=G["EI"], EA=G["EA"], rhoA=G["rhoA"])
    members = [dict(props, L=G["L1"], angle=sp.sympify(col)),
               dict(props, L=G["L2"], angle=sp.sympify(arm))]
    w = frame_frequencies_mp(members, boundaries, n, dps=30, joint_mass={2: (G["m"], G["J"])})
    return np.array([float(x) for x in w])


# ---------------------------------------------------------------- expected answers
def test_frequencies_against_exact_dynamic_stiffness():
    ref = _exact()
    # reference: exact dynamic stiffness in mpmath (good to 25 digits); rtol 1e-12: roots
    # polished on the shooting determinant to a few ulps (measured 7e-16 with one BLAS thread
    # and with the default)
    assert np.allclose(ex.frame_modes().omega, ref[:4], rtol=1e-12, atol=0)
    _status(vx.check("ex08.omega", ref[:4]), "correct", "count guarantees")
    _status(vx.check("ex08.omega", ref[:4].round(4)), "correct")      # typed from a printout
    # the count sees exactly four frequencies below omega_4 (1 + 1e-6), none below omega_1
    assert tm.count_below(ex.frame(), ref[3] * (1 + 1e-6)) == 4
    assert tm.count_below(ex.frame(), ref[0] * (1 - 1e-6)) == 0


def test_slipped_frames_differ_from_the_frame_by_more_than_the_tolerance():
    """The reference frequencies of each geometric slip differ from the right ones by >= 1 %
    in some mode (the checker's tolerance is 0.2 %), and mirror / rotated frames do not."""
    ref = _exact(n=4)
    for col, arm in [("90", "30"), ("90", "pi/6"), ("pi/2", "30"), ("pi/2", "pi/3"),
                     ("pi/2", "7*pi/6")]:
        assert np.max(np.abs(_exact(col, arm, n=4) / ref - 1)) > 1e-2, (col, arm)
    for col, arm in [("-pi/2", "7*pi/6"), ("pi/2", "5*pi/6"), ("pi/2 + 0.7", "pi/6 + 0.7")]:
        # same frame rotated or mirrored: same frequencies (reference accuracy 1e-25)
        assert np.allclose(_exact(col, arm, n=4), ref, rtol=1e-20, atol=0), (col, arm)
    assert np.max(np.abs(_exact(boundaries=("pinned", "free"), n=4) / ref - 1)) > 1e-2


# ---------------------------------------------------------------- part (a): elements
@pytest.mark.parametrize("members", [
    _members(), tuple(_members()),
    _members(col=-np.pi / 2, arm=np.pi / 6 + np.pi),          # whole frame turned by pi
    _members(arm=5 * np.pi / 6),                              # mirror image
    _members(col=np.pi / 2 + 0.7, arm=np.pi / 6 + 0.7),       # turned by 0.7 rad
], ids=["list", "tuple", "turned-pi", "mirror", "turned-0.7"])
def test_members_right_answers_pass(members):
    # reference: rotation and mirror invariance, confirmed with the exact frequencies above
    _status(vx.check("ex08.members", members), "correct", "in radians")


@pytest.mark.parametrize("members, pattern", [
    (_members(col=90.0, arm=30.0), r"radians: angle=90 is 90 rad"),
    (_members(col=90.0), r"column's angle=90 is 90 rad"),
    (_members(arm=30.0), r"arm's angle=30 is 30 rad"),
    (_members(arm=np.pi / 3), r"above the HORIZONTAL"),
    (_members(arm=np.pi / 6 + np.pi), r"points the wrong way"),
    (_members(arm=-np.pi / 6), r"points the wrong way"),
    (_members(col=3 * np.pi / 2), r"points the wrong way"),
    (_members(L=(G["L2"], G["L1"])), r"column is L1 = 1.2 m"),
    (_members(J=0.0), r"moment of inertia"),
    (_members(lamp="none"), r"lamp is missing"),
    (_members(lamp="corner"), r"yours sits at the corner"),
    (_members(EA=False), r"pass its axial stiffness.*EA=EA"),
    ([tm.Beam(EI=2 * G["EI"], rhoA=G["rhoA"], L=G["L1"], EA=G["EA"], angle=np.pi / 2),
      *_members()[1:]], r"your elements give the first 4 frequencies \[.*check each Beam"),
    ([tm.Beam(EI=2 * G["EI"], rhoA=G["rhoA"], L=G["L1"], EA=G["EA"], angle=90.0),
      *_members()[1:]], r"in radians: an angle of 90 is more than a whole turn"),
], ids=["degrees", "column-degrees", "arm-degrees", "from-vertical", "arm-reversed",
        "arm-down", "column-reversed", "lengths-swapped", "no-J", "no-lamp", "lamp-at-corner",
        "no-EA", "unrecognised", "unrecognised-with-degrees"])
def test_members_mistakes_get_their_hint(members, pattern):
    _status(vx.check("ex08.members", members), "incorrect", pattern)


def test_members_without_EA_are_refused_by_the_chain_and_explained():
    """The slip the feedback explains is the library's refusal: a planar chain needs EA."""
    with pytest.raises(vk.errors.ModelError, match="EA"):
        _frame(_members(EA=False))
    fb = _status(vx.check("ex08.members", _members(EA=False)), "incorrect")
    assert len(fb.hints) == 1


@pytest.mark.parametrize("answer, pattern", [
    (3.0, "got a float"), ([], "got an empty list"), ([1.0, 2.0], "other things than elements"),
    ("beams", "got a str"), ([tm.Disk(J=1.0)], "do not make a planar chain"),
])
def test_members_bad_answers_are_invalid(answer, pattern):
    _status(vx.check("ex08.members", answer), "invalid", pattern)


# ---------------------------------------------------------------- part (a): chain
def test_chain_right_answers_pass():
    _status(vx.check("ex08.chain", _frame()), "correct")
    # the same frame described from the lamp to the base: reversed members, ends swapped
    rev = [tm.LumpedMass(m=G["m"], J=G["J"]),
           tm.Beam(EI=G["EI"], rhoA=G["rhoA"], L=G["L2"], EA=G["EA"], angle=np.pi / 6 + np.pi),
           tm.Beam(EI=G["EI"], rhoA=G["rhoA"], L=G["L1"], EA=G["EA"], angle=-np.pi / 2)]
    _status(vx.check("ex08.chain", _frame(rev, left="free", right="clamped")), "correct")


@pytest.mark.parametrize("ends, pattern", [
    (("pinned", "free"), r"welded.*left='clamped'"),
    (("free", "clamped"), r"left is point 0"),
    (("clamped", "clamped"), r"lamp end is free: right='free'"),
    (("clamped", "pinned"), r"not pinned"),
    (("free", "free"), r"three rigid-body modes"),
])
def test_chain_boundary_mistakes_get_their_hint(ends, pattern):
    _status(vx.check("ex08.chain", _frame(left=ends[0], right=ends[1])), "incorrect", pattern)


def test_chain_with_wrong_members_and_boundaries_names_both():
    fb = _status(vx.check("ex08.chain", _frame(_members(arm=30.0))), "incorrect",
                 r"arm's angle=30 is 30 rad")
    assert "the boundaries are" not in fb.message
    fb = _status(vx.check("ex08.chain", _frame(_members(J=0.0), left="pinned")), "incorrect",
                 r"moment of inertia")
    assert "left='pinned', right='free'" in fb.message


def test_chain_kind_and_bad_answers():
    straight = tm.Chain([tm.Beam(EI=G["EI"], rhoA=G["rhoA"], L=G["L1"]),
                         tm.Beam(EI=G["EI"], rhoA=G["rhoA"], L=G["L2"]),
                         tm.LumpedMass(m=G["m"], J=G["J"])], left="clamped", right="free")
    _status(vx.check("ex08.chain", straight), "incorrect", r"kind='planar'")
    _status(vx.check("ex08.chain", _members()), "invalid", r"expected the frame as a tm.Chain")
    _status(vx.check("ex08.chain", vk.chain([1.0], [1.0])), "invalid", r"got a System")


# ---------------------------------------------------------------- part (b)
def test_omega_mistakes_get_their_hint():
    ref = _exact()
    w = ref[:4]
    _status(vx.check("ex08.omega", w / (2 * np.pi)), "incorrect", "Hz")
    _status(vx.check("ex08.omega", w**2), "incorrect", r"omega\^2")
    for skipped in range(4):    # reference with one of the first four left out
        _status(vx.check("ex08.omega", np.delete(ref, skipped)), "incorrect",
                r"a natural frequency is missing.*count_below")
    # the frame built with the angles in degrees (exact reference of that frame)
    _status(vx.check("ex08.omega", _exact("90", "30", n=4)), "incorrect",
            r"slip in part \(a\).*angle=90 is 90 rad")
    _status(vx.check("ex08.omega", _exact(boundaries=("pinned", "free"), n=4)), "incorrect",
            r"slip in part \(a\).*welded")
    # straight transverse cantilever L1 + L2 with the lamp: a planar chain along x with no
    # axial mode among the first four (the rod's (2n-1) pi/(2L) sqrt(EA/rhoA) is 1283 rad/s)
    straight = _exact("0", "0", n=4)
    assert np.pi / (2 * (G["L1"] + G["L2"])) * np.sqrt(G["EA"] / G["rhoA"]) > 1.01 * straight[-1]
    _status(vx.check("ex08.omega", straight), "incorrect", r"straight transverse cantilever")


# ---------------------------------------------------------------- part (c)
def _rule(n):
    xg, wg = np.polynomial.legendre.leggauss(n)
    return 0.5 * (xg + 1), 0.5 * wg


def _products(modes, *, n_gauss=60, members=True, tip=True, J=True, comps=(0, 1)):
    """<M V^k, V^p> by a Gauss rule of n_gauss points per member (not the module's 40)."""
    x, w = _rule(n_gauss)
    cols = []
    for v in modes:
        parts = []
        if members:
            for j, L in enumerate((G["L1"], G["L2"])):
                z = v.at(j, x * L)
                parts += [np.sqrt(G["rhoA"] * L * w) * z[c] for c in comps]
        if tip:
            X, Y, T = v.points[2, :3]
            parts.append([np.sqrt(G["m"]) * X, np.sqrt(G["m"]) * Y, np.sqrt(G["J"]) * T * J])
        cols.append(np.concatenate(parts))
    R = np.array(cols).T
    return R.T @ R


def _normalise(Mkp):
    d = np.sqrt(np.diag(Mkp))
    return Mkp / np.outer(d, d)


def test_ortho_right_answers_pass():
    modes = ex.frame_modes().normalize("max")
    O = _normalise(_products(modes))
    # reference: the orthogonality theorem, O = I; a 60-point rule is exact to rounding for
    # these mode shapes (beta L < 6), so |O - I| is rounding (measured below 1e-13)
    assert np.max(np.abs(O - np.eye(4))) < 1e-11
    _status(vx.check("ex08.ortho", O), "correct", "identity to rounding")
    err = np.max(np.abs(O - np.diag(np.diag(O))))
    _status(vx.check("ex08.ortho_error", err), "correct", "Below 1e-08")
    _status(vx.check("ex08.ortho_error", 0.0), "correct")
    # vibkit's own products (its quadrature) say the same
    assert ex.frame_modes().orthogonality().error < 1e-12


def test_ortho_mistakes_get_their_hint():
    modes = ex.frame_modes().normalize("max")
    raw = _products(modes)
    assert not np.allclose(np.diag(raw), 1.0, rtol=1e-2)      # the scaling shows in M_k
    _status(vx.check("ex08.ortho", raw), "incorrect", r"raw products.*normalise")
    for kw, pattern in [(dict(members=False), r"only the lamp's terms"),
                        (dict(tip=False), r"lamp is missing from the operator"),
                        (dict(J=False), r"lamp rotates too"),
                        (dict(comps=(1,)), r"not only the Y displacement"),
                        (dict(comps=(0,)), r"not only the X displacement")]:
        O = _normalise(_products(modes, **kw))
        assert np.max(np.abs(O - np.eye(4))) > 1e-6, kw       # the slip is visible
        _status(vx.check("ex08.ortho", O), "incorrect", pattern)


def test_ortho_with_a_finite_element_mass_matrix_is_only_approximate():
    """The augmented modes' nodal values (X, Y, Theta at the nodes of 4 frame elements per
    member) in the reference FEM's consistent mass matrix: nearly, not exactly, orthogonal."""
    props = dict(EI=G["EI"], EA=G["EA"], rhoA=G["rhoA"])
    members = [dict(props, L=G["L1"], angle=np.pi / 2), dict(props, L=G["L2"], angle=np.pi / 6)]
    ne = 4
    model = frame_fem(members, ("clamped", "free"), ne, joint_mass={2: (G["m"], G["J"])})
    q = []
    for v in ex.frame_modes():
        nodes = [v.at(0, np.linspace(0, G["L1"], ne + 1))[:3].T,       # base .. corner
                 v.at(1, np.linspace(0, G["L2"], ne + 1)[1:])[:3].T]   # .. lamp
        q.append(np.concatenate(nodes).ravel())
    Q = np.array(q).T
    O = _normalise(Q.T @ model.M_full @ Q)
    off = np.max(np.abs(O - np.eye(4)))
    assert 1e-7 < off < 1e-2, off          # measured 1.7e-3 (2.1e-2 on 2 elements, 1.1e-4 on 8)
    _status(vx.check("ex08.ortho", O), "incorrect", r"finite-element mass matrix")
    _status(vx.check("ex08.ortho_error", off), "incorrect", r"approximate mass operator")


@pytest.mark.parametrize("value, pattern", [
    (-1e-14, r"an error is a size"), (1.0, r"diagonal entry"), (1e-4, r"too large for rounding"),
    (0.5, r"np.max\(np.abs\(O - np.diag"),
])
def test_ortho_error_mistakes_get_their_hint(value, pattern):
    _status(vx.check("ex08.ortho_error", value), "incorrect", pattern)


# ---------------------------------------------------------------- part (d)
def _fem_errors(mode=3, meshes=(1, 2, 4, 8)):
    """Reference: own frame FEM relative to the exact dynamic-stiffness frequency."""
    props = dict(EI=G["EI"], EA=G["EA"], rhoA=G["rhoA"])
    members = [dict(props, L=G["L1"], angle=np.pi / 2), dict(props, L=G["L2"], angle=np.pi / 6)]
    exact = _exact()[mode]
    return np.array([frame_fem(members, ("clamped", "free"), n,
                               joint_mass={2: (G["m"], G["J"])}).frequencies(4)[mode] / exact - 1
                     for n in meshes])


def test_fem_error_and_order():
    e = _fem_errors()
    assert np.all(e > 0)                               # Rayleigh-Ritz upper bounds
    ratio = e[:-1] / e[1:]
    assert 12 < ratio[-1] < 20                         # h^4: 16 per halving (measured 15.5)
    # reference FEM vs vibkit's from_chain: the same elements, so agreement to the eigen
    # solvers' rounding (eps lambda_max / lambda_4 ~ 1e-11 in omega, 3e-7 relative in the
    # smallest error 4.2e-5; measured 6.7e-9 under both BLAS settings), inside the check's 2e-3
    assert np.allclose(ex.fem_errors(), e, rtol=1e-5, atol=0)
    _status(vx.check("ex08.fem_error", e), "correct")
    _status(vx.check("ex08.fem_order", "b"), "correct", "h\\^4")
    for letter in "acd":
        _status(vx.check("ex08.fem_order", letter), "incorrect", "no:")


def test_fem_error_mistakes_get_their_hint():
    e = _fem_errors()
    w4 = _exact()[3]
    cases = [(1 / (1 + e) - 1, r"relative to the exact value"), (-e, r"upper bounds"),
             (e * w4, r"absolute errors in rad/s"), (100 * e, r"not in percent"),
             (_fem_errors(mode=0), r"that is mode 1"),
             (_fem_errors(meshes=(2, 4, 8, 16)), r"EACH member")]
    for wrong, pattern in cases:
        _status(vx.check("ex08.fem_error", wrong), "incorrect", pattern)


def test_every_part_is_registered_and_unanswered_placeholders():
    assert vx.exercise_ids("ex08") == ("ex08.members", "ex08.chain", "ex08.omega", "ex08.ortho",
                                       "ex08.ortho_error", "ex08.fem_error", "ex08.fem_order")
    for pid in vx.exercise_ids("ex08"):
        _status(vx.check(pid, ...), "unanswered")
