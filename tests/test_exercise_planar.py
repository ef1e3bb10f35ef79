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

Personal numbers: four students' variants get the same references computed from their own
data (the mpmath frame, the numpy FEM, the 60-point orthogonality theorem), every slip written
with their numbers gets its own hint and no other, and their graded sheet carries no answer;
tests/test_exercises_variants.py checks the separations on 80 ids.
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


def _v_members(d, col=np.pi / 2, arm=None, *, EA=True, J=None, lamp="tip", L=None):
    """Elements as a student writes them from the variant's data ``d``."""
    arm = np.deg2rad(d["arm_deg"]) if arm is None else arm
    L1, L2 = (d["L1"], d["L2"]) if L is None else L
    ea = {"EA": d["EA"]} if EA else {}
    b1 = tm.Beam(EI=d["EI"], rhoA=d["rhoA"], L=L1, angle=col, **ea)
    b2 = tm.Beam(EI=d["EI"], rhoA=d["rhoA"], L=L2, angle=arm, **ea)
    lm = tm.LumpedMass(m=d["m"], J=d["J"] if J is None else J)
    return {"tip": [b1, b2, lm], "corner": [b1, lm, b2], "none": [b1, b2]}[lamp]


def _members(col=np.pi / 2, arm=np.pi / 6, *, EA=True, J=None, lamp="tip", L=None):
    """Elements as a student writes them (the default data)."""
    return _v_members(G, col, arm, EA=EA, J=J, lamp=lamp, L=L)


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


def _products(modes, *, n_gauss=60, members=True, tip=True, J=True, comps=(0, 1), d=None):
    """<M V^k, V^p> by a Gauss rule of n_gauss points per member (not the module's 40)."""
    x, w = _rule(n_gauss)
    g = G if d is None else d
    cols = []
    for v in modes:
        parts = []
        if members:
            for j, L in enumerate((g["L1"], g["L2"])):
                z = v.at(j, x * L)
                parts += [np.sqrt(g["rhoA"] * L * w) * z[c] for c in comps]
        if tip:
            X, Y, T = v.points[2, :3]
            parts.append([np.sqrt(g["m"]) * X, np.sqrt(g["m"]) * Y, np.sqrt(g["J"]) * T * J])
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


# ---------------------------------------------------------------- personal numbers
# A few students' variants (tests/test_exercises_variants.py draws 80 ids and checks the
# separations there): arms at 15, 65, 25 and 55 deg, both length and mass ranges.  Every
# reference is computed from the variant's own data as a student would read it from the sheet.
VARIANT_IDS = ("s001", "s007", "s017", "s123")


@pytest.fixture
def variant(request):
    """Activate one student's variant (as the sheet's setup cell does); the default after."""
    sid = request.param
    d = vx.given("ex08", student=sid)
    assert d != G
    yield d
    vx.given("ex08")


@functools.cache
def _v_exact(key, col="pi/2", arm=None, n=4, boundaries=("clamped", "free"), EA_factor=1):
    """Exact frequencies (mpmath dynamic stiffness, 30 digits) of the variant ``dict(key)``;
    ``arm`` defaults to arm_deg * pi / 180 (a whole number of degrees: exact)."""
    d = dict(key)
    arm = f"{int(d['arm_deg'])} * pi / 180" if arm is None else arm
    props = dict(EI=d["EI"], EA=d["EA"] * EA_factor, rhoA=d["rhoA"])
    members = [dict(props, L=d["L1"], angle=sp.sympify(col)),
               dict(props, L=d["L2"], angle=sp.sympify(arm))]
    w = frame_frequencies_mp(members, boundaries, n, dps=30, joint_mass={2: (d["m"], d["J"])})
    return np.array([float(x) for x in w])


def _key(d):
    return tuple(sorted(d.items()))


@pytest.mark.parametrize("variant", VARIANT_IDS, indirect=True)
def test_variant_frequencies_against_exact_dynamic_stiffness(variant):
    d = variant
    ref = _v_exact(_key(d), n=5)
    # reference: exact dynamic stiffness of this student's frame in mpmath; rtol 1e-12 as for
    # the default data (roots polished to a few ulps)
    assert np.allclose(ex.frame_modes().omega, ref[:4], rtol=1e-12, atol=0)
    _status(vx.check("ex08.omega", ref[:4].round(4)), "correct")       # typed from a printout
    assert tm.count_below(ex.frame(), ref[3] * (1 + 1e-6)) == 4
    # well posed: the first five frequencies 5 % apart (a skipped root is another answer)
    assert np.min(ref[1:] / ref[:-1]) > 1.05
    assert not vx.check("ex08.omega", np.delete(ref, 1)).correct


@pytest.mark.parametrize("variant", VARIANT_IDS, indirect=True)
def test_variant_members_and_chain(variant):
    """Right answers (also turned and mirrored frames) pass; every slip, written with the
    variant's numbers, gets its own hint and no other one."""
    d = variant
    a = np.deg2rad(d["arm_deg"])
    for members in (_v_members(d), tuple(_v_members(d)), _v_members(d, -np.pi / 2, a + np.pi),
                    _v_members(d, arm=np.pi - a), _v_members(d, np.pi / 2 + 0.7, a + 0.7)):
        _status(vx.check("ex08.members", members), "correct", "in radians")
    slips = [
        (_v_members(d, 90.0, d["arm_deg"]), r"radians: angle=90 is 90 rad.*the arm np\.deg2rad\(%g\)"
         % d["arm_deg"]),
        (_v_members(d, 90.0), r"column's angle=90 is 90 rad"),
        (_v_members(d, arm=d["arm_deg"]), r"arm's angle=%g is %g rad.*np\.deg2rad\(%g\)"
         % ((d["arm_deg"],) * 3)),
        (_v_members(d, arm=np.pi / 2 - a), r"rises %g deg above the HORIZONTAL.*not np\.deg2rad\(%g\)"
         % (d["arm_deg"], 90 - d["arm_deg"])),
        (_v_members(d, arm=a + np.pi), r"points the wrong way"),
        (_v_members(d, arm=-a), r"points the wrong way"),
        (_v_members(d, col=3 * np.pi / 2), r"points the wrong way"),
        (_v_members(d, L=(d["L2"], d["L1"])), r"column is L1 = %g m long, the arm L2 = %g m"
         % (d["L1"], d["L2"])),
        (_v_members(d, J=0.0), r"moment of inertia"),
        (_v_members(d, lamp="none"), r"lamp is missing"),
        (_v_members(d, lamp="corner"), r"yours sits at the corner"),
        (_v_members(d, EA=False), r"pass its axial stiffness"),
    ]
    for members, pattern in slips:
        fb = _status(vx.check("ex08.members", members), "incorrect", pattern)
        assert len(fb.hints) == 1, fb.message
    # the same slips inside a chain with the right boundaries: the same hint
    fb = _status(vx.check("ex08.chain", tm.Chain(_v_members(d, arm=d["arm_deg"]), left="clamped",
                                                 right="free", kind="planar")),
                 "incorrect", r"arm's angle=%g is %g rad" % (d["arm_deg"], d["arm_deg"]))
    _status(vx.check("ex08.chain", tm.Chain(_v_members(d), left="clamped", right="free",
                                            kind="planar")), "correct")
    for ends, pattern in [(("pinned", "free"), r"welded"), (("free", "clamped"), r"left is point 0"),
                          (("clamped", "clamped"), r"lamp end is free"), (("clamped", "pinned"),
                                                                          r"not pinned"),
                          (("free", "free"), r"three rigid-body modes")]:
        chain = tm.Chain(_v_members(d), left=ends[0], right=ends[1], kind="planar")
        fb = _status(vx.check("ex08.chain", chain), "incorrect", pattern)
        assert len(fb.hints) == 1, fb.message


@pytest.mark.parametrize("variant", VARIANT_IDS, indirect=True)
def test_variant_slipped_frames_against_the_reference(variant):
    """The omega part names the slips from their exact frequencies (mpmath, not vibkit's), and
    each slipped frame differs from the right one by > 1 % in some mode (5x the tolerance)."""
    d = variant
    k = _key(d)
    ref = _v_exact(k)
    cases = [(_v_exact(k, "90", repr(d["arm_deg"])), r"angle=90 is 90 rad"),
             (_v_exact(k, arm=f"pi / 2 - {int(d['arm_deg'])} * pi / 180"), r"above the HORIZONTAL"),
             (_v_exact(k, boundaries=("pinned", "free")), r"welded"),
             # in-line members with EA x 1e8: axial and transverse motion decouple exactly and
             # the axial modes move 1e4 higher, so these are the straight transverse cantilever's
             (_v_exact(k, "0", "0", EA_factor=10**8), r"straight transverse cantilever")]
    for w, pattern in cases:
        assert np.max(np.abs(w / ref - 1)) > 1e-2
        fb = _status(vx.check("ex08.omega", w), "incorrect", pattern)
        assert len(fb.hints) == 1, fb.message
    _status(vx.check("ex08.omega", ref / (2 * np.pi)), "incorrect", "Hz")
    _status(vx.check("ex08.omega", ref**2), "incorrect", r"omega\^2")


@pytest.mark.parametrize("variant", VARIANT_IDS, indirect=True)
def test_variant_orthogonality(variant):
    d = variant
    modes = ex.frame_modes().normalize("max")
    O = _normalise(_products(modes, d=d))
    # reference: the orthogonality theorem, O = I; 60 Gauss points per member (rounding,
    # measured below 1e-14 on these variants; bound 1e-11)
    assert np.max(np.abs(O - np.eye(4))) < 1e-11
    _status(vx.check("ex08.ortho", O), "correct")
    _status(vx.check("ex08.ortho_error", np.max(np.abs(O - np.diag(np.diag(O))))), "correct")
    _status(vx.check("ex08.ortho", _products(modes, d=d)), "incorrect", r"raw products")
    for kw, pattern in [(dict(members=False), r"only the lamp's terms"),
                        (dict(tip=False), r"lamp is missing from the operator"),
                        (dict(J=False), r"lamp rotates too"),
                        (dict(comps=(1,)), r"not only the Y displacement"),
                        (dict(comps=(0,)), r"not only the X displacement")]:
        fb = _status(vx.check("ex08.ortho", _normalise(_products(modes, d=d, **kw))), "incorrect",
                     pattern)
        assert len(fb.hints) == 1, fb.message


@pytest.mark.parametrize("variant", VARIANT_IDS, indirect=True)
def test_variant_fem_error_and_order(variant):
    """Reference: the own numpy frame FEM relative to the exact mpmath frequency of mode 4."""
    d = variant
    props = dict(EI=d["EI"], EA=d["EA"], rhoA=d["rhoA"])
    a = np.deg2rad(d["arm_deg"])
    members = [dict(props, L=d["L1"], angle=np.pi / 2), dict(props, L=d["L2"], angle=a)]
    exact = _v_exact(_key(d))

    def errors(mode=3, meshes=(1, 2, 4, 8)):
        return np.array([frame_fem(members, ("clamped", "free"), n,
                                   joint_mass={2: (d["m"], d["J"])}).frequencies(4)[mode]
                         / exact[mode] - 1 for n in meshes])

    e = errors()
    assert np.all(e > 0) and 12 < e[-2] / e[-1] < 20          # h^4: "about 16" (answer b)
    # vibkit's from_chain against the reference FEM: the same elements, agreement to the eigen
    # solvers' rounding (as for the default data: 1e-5 relative on errors >= 1e-5)
    assert np.allclose(ex.fem_errors(), e, rtol=1e-5, atol=0)
    _status(vx.check("ex08.fem_error", e), "correct")
    _status(vx.check("ex08.fem_order", "b"), "correct")
    for wrong, pattern in [(1 / (1 + e) - 1, r"relative to the exact value"),
                           (-e, r"upper bounds"), (e * exact[3], r"absolute errors in rad/s"),
                           (100 * e, r"not in percent"), (errors(mode=0), r"that is mode 1"),
                           (errors(meshes=(2, 4, 8, 16)), r"EACH member: use 1, 2, 4, 8")]:
        fb = _status(vx.check("ex08.fem_error", wrong), "incorrect", pattern)
        assert len(fb.hints) == 1, fb.message


@pytest.mark.parametrize("variant", VARIANT_IDS, indirect=True)
def test_variant_every_catalogued_mistake_gets_its_own_hint(variant):
    """As tests/test_exercises.py does for the default data: each value in a part's mistake
    list is rejected with exactly its hint under the variant (none shadows another)."""
    n = 0
    for pid in vx.exercise_ids("ex08"):
        for wrong, hint in vx._part(pid).mistakes():
            if not callable(wrong):
                fb = vx.check(pid, wrong)
                assert fb.status == "incorrect" and fb.hints == (hint,), (pid, fb.message)
                n += 1
    assert n >= 25


def test_variant_notebook_states_the_data_and_no_answer():
    """The graded sheet of a student: that student's data in the setup cell, no solution, no
    hidden test, no default numbers in the text, and no expected answer of the variant (each
    number searched for to 4 significant digits); without a roster, the single version."""
    import json
    from pathlib import Path

    from vibkit.exercise_data.student import personalise
    from vibkit.exercise_data.variants import Variant, draw, using

    path = Path(__file__).resolve().parents[1] / "exercises" / "08_planar_frame.ipynb"
    nb = json.loads(path.read_text(encoding="utf-8"))
    out = personalise(nb, name=path.name, student="s042")
    text = json.dumps(out)
    g = draw(ex, "s042")
    assert f'vx.given(\\"ex08\\", student=\\"s042\\", data={g!r})' in text
    assert out["metadata"]["vibkit"] == {"exercise": "ex08", "student": "s042", "version": "graded"}
    assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text
    for default in ("30 deg", "deg2rad(30)", "pi / 6", "pi/6", "1.2 m", "0.8 m"):
        assert default not in text, default
    for data, sid in ((g, "s042"), (G, None)):
        with using(Variant("ex08", data, sid, graded=sid is not None)):
            answers = [ex.frame_modes().omega, ex.fem_errors(), ex._five()]
        for v in np.concatenate(answers):
            assert f"{v:.4g}" not in text, v
    single = json.dumps(personalise(nb, name=path.name))
    assert "BEGIN SOLUTION" not in single and "student=" not in single


def test_a_solved_chain_travels_to_the_grader():
    """The grader unpickles answers as vibkit classes and numpy arrays only: a chain that
    tm.modes has used (its setup cache holds scipy sparse matrices) must come back, without
    the cache, and pass on the variant it was built for."""
    import io
    import pickle

    from vibkit.exercise_data.grading import _Restricted
    from vibkit.exercise_data.variants import Variant, draw, using

    d = draw(ex, "s123")
    frame = tm.Chain(_v_members(d), left="clamped", right="free", kind="planar")
    w = tm.modes(frame, n=4).omega
    assert frame.setup_cache()
    back = _Restricted(io.BytesIO(pickle.dumps(frame))).load()
    assert "_setup" not in vars(back) and back.kind == "planar"
    # the same frame: identical frequencies from the rebuilt setup (same arithmetic)
    assert np.array_equal(tm.modes(back, n=4).omega, w)
    with using(Variant("ex08", d, "s123", graded=True)):
        _status(ex.PARTS[1].check(back), "correct")


# Corners of draw()'s box: the largest 16-element errors (3.1e-5 on mode 4, beyond the former
# fixed tolerance 3e-5 of the notebook's hidden check), and a 16-element mode 1 that rounding
# puts 9e-11 below the exact frequency (beyond the former "fine >= omega")
CORNERS = [dict(EI=200.0, EA=2.0e6, rhoA=3.0, L1=1.8, L2=0.5, arm_deg=15.0, m=1.0, J=0.01),
           dict(EI=200.0, EA=8.0e6, rhoA=3.0, L1=1.8, L2=0.5, arm_deg=15.0, m=1.0, J=0.01),
           dict(EI=200.0, EA=8.0e6, rhoA=1.0, L1=1.8, L2=0.5, arm_deg=65.0, m=4.0, J=0.01)]


@pytest.mark.parametrize("d", CORNERS)
def test_fine_fem_check_takes_its_bound_from_the_data(d):
    """Reference: the exact mpmath frequencies and the own numpy FEM on 8 and 16 elements per
    member. The notebook's hidden check (16-element error of each mode above minus the
    rounding eps (w_max / w_j)² and below 1 / FINE_FALL of its 8-element error) holds with
    the margin well_posed asks for (a fall of at least 2 FINE_FALL = 4 wherever the error is
    above rounding; h^4 gives 16), and vibkit's FEM spectrum gives the same verdict."""
    from vibkit.exercise_data import variants

    d = dict(d, n_modes=4, meshes=(1, 2, 4, 8))
    props = dict(EI=d["EI"], EA=d["EA"], rhoA=d["rhoA"])
    members = [dict(props, L=d["L1"], angle=np.pi / 2),
               dict(props, L=d["L2"], angle=np.deg2rad(d["arm_deg"]))]
    exact = _v_exact(_key(d))
    e8, e16 = (frame_fem(members, ("clamped", "free"), n, joint_mass={2: (d["m"], d["J"])})
               .frequencies(4) / exact - 1 for n in (8, 16))
    resolved = e16 > 1e-8                      # modes 2-4; mode 1 is within 1e3 of rounding
    assert np.all(e16[resolved] * 2 * ex.FINE_FALL < e8[resolved])
    with variants.using(variants.Variant("ex08", d, "corner", graded=True)):
        margin = ex.fine_fem_margin()
        assert np.all(margin > -1.0) and np.all(margin < 0.5), margin
        assert ex.well_posed(d) is None
        # vibkit's from_chain FEM against the reference FEM: the same elements, equal to 10 times
        # the eigensolvers' rounding eps (w_max / w_j)² (measured up to 0.09 of it)
        w16 = ex._fem_spectrum(16)
        rounding = np.finfo(float).eps * (w16[-1] / w16[:4]) ** 2
        assert np.all(np.abs(w16[:4] / exact - 1 - e16) < 10 * rounding)
        # the former check, fine >= omega and rtol 3e-5, fails on each of these corners
        omega = ex.frame_modes().omega[:4]
        assert not (np.all(w16[:4] >= omega) and np.allclose(w16[:4], omega, rtol=3e-5, atol=0))
