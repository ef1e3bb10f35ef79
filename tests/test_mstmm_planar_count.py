"""Wittrick-Williams count of planar chains (vibkit.mstmm.count_below, kind="planar") against
independent references.

References: closed forms (cantilever 1 + cos cosh = 0 and free-free cos cosh = 1 roots from
mpmath at 40 digits, rod (2n - 1) pi / 2 and n pi), the eigenvalues of small K and M written
by hand from the energies of point-element chains (scipy eigh), the planar frame references
of tests/_planar_reference.py (exact dynamic stiffness in mpmath: L-frame, portal frame, a
Lagrange model of a rigid body), the 1-D kinds (a planar chain along x is the transverse
chain plus the longitudinal one) and rotation invariance.  The count is an integer: every
comparison is exact, at midpoints between consecutive reference frequencies and a relative
1e-6 either side of each (the count's rounding window, measured up to 1.6e-9 relative for
the high cantilever modes of one member, both BLAS thread settings, is 600x smaller; the
references are exact to 1e-15).  Both BLAS thread settings give identical counts.
"""

from __future__ import annotations

import numpy as np
import pytest
from _planar_reference import frame_frequencies_mp, l_frame, portal_frame, rigid_body_reference
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from mpmath import cos, cosh, findroot, mp, pi
from scipy.linalg import eigh

from vibkit import mstmm as tm
from vibkit.errors import ModelError
from vibkit.mstmm.dofs import PointDofs, redundant_supports
from vibkit.mstmm.dynamic_stiffness import DynamicStiffness

MP_DPS = mp.dps = 40  # each test runs at this precision (tests/conftest.py)
CANTILEVER = np.array([float(findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi)) for k in range(1, 31)])
FREE_FREE = np.array([float(findroot(lambda x: cos(x) - 1 / cosh(x), (k + 0.5) * pi)) for k in range(1, 31)])
EI, EA, RHOA, L = 2.0, 400.0, 1.5, 1.0


def beam(L=L, angle=0.0, EI=EI, EA=EA, rhoA=RHOA):
    return tm.Beam(EI=EI, rhoA=rhoA, L=L, EA=EA, angle=angle)


def assert_counts(count, ref, n_rigid=0):
    """``count(w)`` at midpoints between the sorted elastic ``ref`` and 1e-6 either side of
    each is exactly ``n_rigid +`` the number of ``ref`` below."""
    ref = np.asarray(ref, float)
    assert np.all(np.diff(ref) > 4e-6 * ref[1:]), "reference frequencies too close for the test"
    mids = np.concatenate([[0.5 * ref[0]], 0.5 * (ref[1:] + ref[:-1])])
    idx = n_rigid + np.arange(ref.size)
    assert np.array_equal(count(mids), idx)
    assert np.array_equal(count(ref * (1 - 1e-6)), idx)
    assert np.array_equal(count(ref * (1 + 1e-6)), idx + 1)


def union(bending, axial, n):
    return np.sort(np.concatenate([bending, axial]))[:n]


# -- one member -------------------------------------------------------------------------------
CANTILEVER_W = union(CANTILEVER**2 * np.sqrt(EI / (RHOA * L**4)),
                     (2 * np.arange(1, 31) - 1) * np.pi / (2 * L) * np.sqrt(EA / RHOA), 40)


@pytest.mark.parametrize("angle", [0.0, 0.3, np.pi / 2, 2.5])
def test_straight_cantilever_at_any_angle_is_the_union_of_bending_and_rod(angle):
    """Clamped-free planar beam at ``angle``: the first 40 frequencies are the union of the
    cantilever bending roots lambda_n^2 sqrt(EI / (rhoA L^4)) and the fixed-free rod
    (2n - 1) pi / (2L) sqrt(EA / rhoA).  One member; the same member as 50 equal elements (merged
    into one uniform member by count_below); and the engine split into pieces with beta l <= 3
    at the 40th frequency (kappa L = 89.5 there: 30 pieces, no member pole in range)."""
    one = tm.Chain([beam(angle=angle)], kind="planar")
    split = tm.Chain([beam(L / 50, angle)] * 50, kind="planar")
    assert_counts(lambda w: tm.count_below(one, w), CANTILEVER_W)
    assert_counts(lambda w: tm.count_below(split, w), CANTILEVER_W)
    fine = DynamicStiffness(split, CANTILEVER_W[-1])
    assert len(fine.members) == 30 and fine.N == 3 * 30
    assert_counts(fine.count, CANTILEVER_W)


@pytest.mark.parametrize("angle", [0.0, 1.1])
def test_free_free_planar_beam_has_three_rigid_modes(angle):
    """Free-free planar beam: three rigid-body modes (ax, ay, c) counted for every omega > 0
    (1e-200: omega^2 underflows), none at 0; then the union of the free-free bending roots
    (cos cosh = 1) and the free-free rod n pi / L sqrt(EA / rhoA)."""
    c = tm.Chain([beam(angle=angle)], kind="planar", left="free", right="free")
    assert tm.count_below(c, [0.0, 1e-200, 1e-9]).tolist() == [0, 3, 3]
    assert DynamicStiffness(c).n_rigid == 3
    ref = union(FREE_FREE**2 * np.sqrt(EI / (RHOA * L**4)), np.arange(1, 31) * np.pi / L * np.sqrt(EA / RHOA), 30)
    assert_counts(lambda w: tm.count_below(c, w), ref, n_rigid=3)


@pytest.mark.parametrize("angle, p", [(0.3, 0), (1.1, 0), (2.5, 0), (1.1, 200), (1.1, -200)])
def test_free_free_planar_beam_counted_exactly_at_its_cantilever_frequencies(angle, p):
    """The rigid motions (ax, ay, c) are deflated by fixing the left end, so at the
    cantilever frequencies (bending and rod, the reference of the first test) the remaining
    band is singular and one of its pivots at rounding level; the count there is still 3 +
    the free-free frequencies below (bending cos cosh = 1, rod n pi c / L; those within 1e-6
    of a cantilever frequency skipped: the high bending families are 2 sech(lambda) apart).
    Also with EI and EA times 10^p (frequencies times 10^(p/2)): border entries near 1e200."""
    c = tm.Chain([beam(angle=angle, EI=EI * 10.0**p, EA=EA * 10.0**p)], kind="planar", left="free", right="free")
    ff = union(FREE_FREE**2 * np.sqrt(EI / (RHOA * L**4)), np.arange(1, 31) * np.pi / L * np.sqrt(EA / RHOA), 60)
    wc = CANTILEVER_W[(np.min(np.abs(CANTILEVER_W[:, None] / ff[None, :] - 1), axis=1) > 1e-6)]
    assert wc.size >= 20
    assert np.array_equal(tm.count_below(c, wc * 10.0 ** (p / 2)), 3 + np.searchsorted(ff, wc))


@pytest.mark.parametrize("k", [1e-6, 1e-14])
@pytest.mark.parametrize("angle", [0.0, 0.7])
def test_soft_ground_spring_on_a_free_free_planar_beam(angle, k):
    """A GroundSpring k in X at the left end of a free-free planar beam (at ``angle``): two
    rigid modes (Y translation and the rotation about the spring, which keep X = 0 there),
    then the soft mode omega^2 = k (M^-1)_11 (rank-one stiffness k e_x e_x^T on the rigid
    coordinates (ax, ay, c) about the left end, M = [[m, 0, -m yc], [0, m, m xc], [-m yc, m xc,
    m L^2 / 3]], centroid (xc, yc)), exact to O(k L^3 / EI) <= 1e-6 relative here, and then the
    elastic modes (above 25 rad/s); the count is exact at any k (deflated exactly)."""
    c = tm.Chain([tm.GroundSpring(k=k, component="X"), beam(angle=angle)], kind="planar", left="free", right="free")
    m, (xc, yc) = RHOA * L, (0.5 * L * np.cos(angle), 0.5 * L * np.sin(angle))
    M = np.array([[m, 0, -m * yc], [0, m, m * xc], [-m * yc, m * xc, m * L**2 / 3]])
    w_soft = np.sqrt(k * np.linalg.inv(M)[0, 0])
    got = tm.count_below(c, [1e-200, w_soft * (1 - 1e-5), w_soft * (1 + 1e-5), 20.0])
    assert got.tolist() == [2, 2, 3, 3]


# -- point elements: K and M written by hand ---------------------------------------------------------
def _outer(*pairs):
    """sum of k g g^T over (k, g) pairs."""
    return sum(k * np.outer(g, g) for k, g in pairs)


def test_point_chain_clamped_free_equals_its_hand_written_k_and_m():
    """clamped - Spring X k1 - Spring Y k2 - RotationalSpring k3 - RigidBody (m, J, out, cm) -
    Spring X k4 - LumpedMass (m2, J2) + GroundSpring Y kg - free.  DOFs q = [X1, Y1, Theta1,
    X2] (the springs' stretches); the body's output is at (X1 - dy Theta1, Y1 + dx Theta1):
    V = (k1 q1^2 + k2 q2^2 + k3 q3^2 + k4 (q4 - q1 + dy q3)^2 + kg (q2 + dx q3)^2) / 2,
    T = (m |v_cm|^2 + J q3'^2 + m2 (q4'^2 + (q2' + dx q3')^2) + J2 q3'^2) / 2."""
    k1, k2, k3, k4, kg = 3.0, 5.0, 0.7, 2.0, 1.3
    m, J, (dx, dy), (cx, cy), m2, J2 = 1.2, 0.08, (0.6, -0.25), (0.2, 0.15), 0.4, 0.02
    c = tm.Chain([tm.Spring(k=k1, component="X"), tm.Spring(k=k2, component="Y"), tm.RotationalSpring(k=k3),
                  tm.RigidBody(m=m, J=J, out=(dx, dy), cm=(cx, cy)), tm.Spring(k=k4, component="X"),
                  tm.LumpedMass(m=m2, J=J2), tm.GroundSpring(k=kg, component="Y")], kind="planar")
    e = np.eye(4)
    K = _outer((k1, e[0]), (k2, e[1]), (k3, e[2]), (k4, [-1, 0, dy, 1]), (kg, [0, 1, dx, 0]))
    M = _outer((m, [1, 0, -cy, 0]), (m, [0, 1, cx, 0]), (J + J2, e[2]), (m2, e[3]), (m2, [0, 1, dx, 0]))
    ref = np.sqrt(eigh(K, M, eigvals_only=True))
    assert_counts(lambda w: tm.count_below(c, w), ref)
    assert DynamicStiffness(c).mass_rank() == 4


def test_point_chain_pinned_with_a_redundant_support_equals_its_hand_written_k_and_m():
    """pinned - RigidBody (out = (dx, 0), cm off the axis) - Spring Y k2 - Support X - LumpedMass
    (m2, J2) - RotationalSpring k3 - LumpedMass (m3, J3) - Spring X k4 - LumpedMass m4 +
    GroundSpring Y k5 + GroundSpring Theta k6 - free.  DOFs q = [Theta_body, Y2, Theta3, X4];
    X is already 0 where the Support stands (pinned input, horizontal body), so it is
    redundant: V = (k2 (q2 - dx q1)^2 + k3 (q3 - q1)^2 + k4 q4^2 + k5 q2^2 + k6 q3^2) / 2,
    T = ((m (cx^2 + cy^2) + J + J2) q1'^2 + (m2 + m3 + m4) q2'^2 + J3 q3'^2 + m4 q4'^2) / 2."""
    m, J, dx, (cx, cy) = 2.0, 0.1, 0.8, (0.3, 0.2)
    k2, k3, k4, k5, k6 = 40.0, 3.0, 25.0, 10.0, 2.0
    m2, J2, m3, J3, m4 = 0.5, 0.03, 0.3, 0.04, 0.7
    els = [tm.RigidBody(m=m, J=J, out=(dx, 0.0), cm=(cx, cy)), tm.Spring(k=k2, component="Y"),
           tm.Support(components=("X",)), tm.LumpedMass(m=m2, J=J2), tm.RotationalSpring(k=k3),
           tm.LumpedMass(m=m3, J=J3), tm.Spring(k=k4, component="X"), tm.LumpedMass(m=m4),
           tm.GroundSpring(k=k5, component="Y"), tm.GroundSpring(k=k6, component="Theta")]
    c = tm.Chain(els, kind="planar", left="pinned")
    e = np.eye(4)
    K = _outer((k2, [-dx, 1, 0, 0]), (k3, [-1, 0, 1, 0]), (k4, e[3]), (k5, e[1]), (k6, e[2]))
    M = np.diag([m * (cx**2 + cy**2) + J + J2, m2 + m3 + m4, J3, m4])
    ref = np.sqrt(eigh(K, M, eigvals_only=True))
    assert_counts(lambda w: tm.count_below(c, w), ref)
    assert redundant_supports(c) == {2: (0,)}
    assert PointDofs(c).N == 4


def test_rigid_body_with_offset_centre_of_mass_on_ground_springs_is_the_lagrange_model():
    """A rigid body (m = 2, J = 0.15 about its centre of mass at (0.3, 0.12), output point at
    (0.8, -0.05)) on ground springs kx = 800, ky = 1000 at its input and ky = 1500, kt = 20
    at its output, free-free.  Reference: the 3 x 3 Lagrange model in (X, Y, Theta) of the
    input point written here (T = m |v_cm|^2 / 2 + J Theta'^2 / 2, v_cm = (X' - cy Theta',
    Y' + cx Theta')), and the same model of tests/_planar_reference.py in mpmath (1e-12)."""
    _, d, ref_mp = rigid_body_reference()
    (cx, cy), (dx, dy) = d["cm"], d["out"]
    m, J = d["m"], d["J"]
    c = tm.Chain([tm.GroundSpring(k=800.0, component="X"), tm.GroundSpring(k=1000.0, component="Y"),
                  tm.RigidBody(m=m, J=J, out=(dx, dy), cm=(cx, cy)), tm.GroundSpring(k=1500.0, component="Y"),
                  tm.GroundSpring(k=20.0, component="Theta")], kind="planar", left="free", right="free")
    e = np.eye(3)
    K = _outer((800.0, e[0]), (1000.0, e[1]), (1500.0, [0, 1, dx]), (20.0, e[2]))
    M = _outer((m, [1, 0, -cy]), (m, [0, 1, cx]), (J, e[2]))
    ref = np.sqrt(eigh(K, M, eigvals_only=True))
    assert np.allclose(ref, [float(v) for v in ref_mp], rtol=1e-12, atol=0)
    assert_counts(lambda w: tm.count_below(c, w), ref)


# -- frames -------------------------------------------------------------------------------
def _frame(data, left=None, right=None):
    els = [beam(L=float(p["L"]), angle=float(p["angle"]), EI=p["EI"], EA=p["EA"], rhoA=p["rhoA"])
           for p in data["members"]]
    lb, rb = data["boundaries"]
    return tm.Chain(els, kind="planar", left=left or lb, right=right or rb)


@pytest.mark.parametrize("reference", [l_frame, portal_frame])
def test_frames_against_the_exact_dynamic_stiffness_in_mpmath(reference):
    """L-frame (clamped base, free tip) and portal frame (both bases clamped): the first 10
    frequencies of tests/_planar_reference.py (exact member dynamic stiffness, 30 digits)."""
    _, data, ref = reference()
    c = _frame(data)
    assert_counts(lambda w: tm.count_below(c, w), [float(v) for v in ref])


def test_free_free_l_frame_has_three_rigid_modes():
    """The L-frame of tests/_planar_reference.py free at both ends: three rigid-body modes for
    every omega > 0, then its first 6 elastic frequencies (mpmath exact dynamic stiffness)."""
    _, data, _ = l_frame()
    ref = frame_frequencies_mp(data["members"], ("free", "free"), 9, dps=20)
    assert [float(v) for v in ref[:3]] == [0.0, 0.0, 0.0]
    c = _frame(data, "free", "free")
    assert tm.count_below(c, [0.0, 1e-200, 1e-9]).tolist() == [0, 3, 3]
    assert_counts(lambda w: tm.count_below(c, w), [float(v) for v in ref[3:]], n_rigid=3)


@pytest.mark.parametrize("p, q", [(-60, 0), (-30, 10), (-8, -3), (8, 3), (30, -10), (60, 0), (200, 150)])
def test_counts_are_scale_free(p, q):
    """Stiffnesses (EI, EA, springs) times 10^p and masses (rhoA, m, J) times 10^q multiply
    every frequency by 10^((p - q) / 2) (dimensional analysis): the counts of the L-frame and
    of a rigid body on springs at the scaled trial frequencies are the unscaled counts."""
    s, t = 10.0**p, 10.0**q
    f = 10.0 ** ((p - q) / 2)
    _, data, ref = l_frame()
    frame = tm.Chain([tm.Beam(EI=e.EI * s, EA=e.EA * s, rhoA=e.rhoA * t, L=e.L, angle=e.angle)
                      for e in _frame(data).elements], kind="planar", right="free")
    assert_counts(lambda w: tm.count_below(frame, w * f), [float(v) for v in ref])
    body = tm.Chain([tm.GroundSpring(k=800.0 * s, component="X"), tm.GroundSpring(k=1000.0 * s, component="Y"),
                     tm.RigidBody(m=2.0 * t, J=0.15 * t, out=(0.8, -0.05), cm=(0.3, 0.12)),
                     tm.GroundSpring(k=1500.0 * s, component="Y"), tm.GroundSpring(k=20.0 * s, component="Theta")],
                    kind="planar", left="free", right="free")
    assert_counts(lambda w: tm.count_below(body, w * f), [float(v) for v in rigid_body_reference()[2]])


# -- class-level properties ------------------------------------------------------------------------
_ALONG_X = st.sampled_from(["beam", "mass", "body", "spring X", "spring Y", "hinge", "ground X", "ground Y",
                            "ground Theta", "support Y", "support XY"])


def _planar_and_1d(names, values):
    """The same chain along x as a planar chain, a transverse chain and a longitudinal chain
    (elements that do not act in a 1-D kind are left out of it)."""
    P, T, Lg = [], [], []
    for name, (a, b) in zip(names, values):
        if name == "beam":
            P.append(tm.Beam(EI=a, rhoA=b, L=0.5, EA=30 * a))
            T.append(tm.Beam(EI=a, rhoA=b, L=0.5))
            Lg.append(tm.Rod(EA=30 * a, rhoA=b, L=0.5))
        elif name == "mass":
            P.append(tm.LumpedMass(m=a, J=0.1 * b))
            T.append(tm.LumpedMass(m=a, J=0.1 * b))
            Lg.append(tm.LumpedMass(m=a))
        elif name == "body":
            P.append(tm.RigidBody(m=a, J=0.1 * b, L=0.3, a=0.1))
            T.append(tm.RigidBody(m=a, J=0.1 * b, L=0.3, a=0.1))
            Lg.append(tm.LumpedMass(m=a))
        elif name in ("spring X", "spring Y"):
            P.append(tm.Spring(k=a * 10, component=name[-1]))
            (Lg if name == "spring X" else T).append(tm.Spring(k=a * 10))
        elif name == "hinge":
            P.append(tm.RotationalSpring(k=a))
            T.append(tm.RotationalSpring(k=a))
        elif name.startswith("ground"):
            comp = name.split()[1]
            P.append(tm.GroundSpring(k=a, component=comp))
            if comp == "X":
                Lg.append(tm.GroundSpring(k=a))
            else:
                T.append(tm.GroundSpring(k=a, component=None if comp == "Y" else "Theta"))
        elif name == "support Y":
            P.append(tm.Support(components=("Y",)))
            T.append(tm.Support())
        else:
            P.append(tm.Support(components=("X", "Y")))
            T.append(tm.Support())
            Lg.append(tm.Support())
    return P, T, Lg


@settings(max_examples=40)
@given(st.lists(_ALONG_X, min_size=1, max_size=6), st.lists(st.tuples(st.floats(0.5, 2.0), st.floats(0.5, 2.0)),
                                                            min_size=6, max_size=6),
       st.sampled_from(["clamped", "pinned", "free"]), st.sampled_from(["clamped", "pinned", "free"]))
def test_planar_chain_along_x_is_the_transverse_plus_the_longitudinal_chain(names, values, left, right):
    """A planar chain along x (members, masses and bodies on the axis) decouples into the
    transverse chain (Y, Theta) and the longitudinal chain (X): its count is their sum at every
    trial frequency (planar clamped = transverse clamped + longitudinal clamped, pinned =
    pinned + clamped, free = free + free).  Each 1-D count is checked against independent
    references in test_mstmm_count.py."""
    names = ["beam"] + names
    P, T, Lg = _planar_and_1d(names, values + [(1.0, 1.0)])
    to_long = {"clamped": "clamped", "pinned": "clamped", "free": "free"}
    try:
        cp = tm.Chain(P, kind="planar", left=left, right=right)
        ct = tm.Chain(T, kind="transverse", left=left, right=right)
        cl = tm.Chain(Lg, kind="longitudinal", left=to_long[left], right=to_long[right])
        w = np.geomspace(0.05, 300.0, 40)
        counts = [tm.count_below(c, w) for c in (cp, ct, cl)]
    except ModelError as exc:                       # a motion without inertia: refused by every kind
        assume("neither stiffness nor inertia" not in str(exc))
        raise
    assert np.array_equal(counts[0], counts[1] + counts[2])


@settings(max_examples=30)
@given(st.lists(st.tuples(st.sampled_from(["beam", "body", "mass", "hinge", "pin", "ground"]),
                          st.floats(0.3, 2.0), st.floats(-3.0, 3.0)), min_size=1, max_size=5),
       st.floats(-np.pi, np.pi), st.sampled_from([("clamped", "free"), ("pinned", "pinned"), ("free", "free")]))
def test_count_is_invariant_under_rotation_of_the_whole_structure(parts, alpha, ends):
    """The whole structure rotated by alpha (member angles + alpha, rigid-body offsets rotated;
    isotropic ground springs kx = ky and pin supports are rotation invariant) has the same
    natural frequencies: its count at each trial frequency lies between the unrotated counts a
    relative 1e-8 below and above (the rounding window of the count, 1.6e-9, is 6x smaller)."""
    def build(rot):
        c, s = np.cos(rot), np.sin(rot)
        turn = (lambda v: (c * v[0] - s * v[1], s * v[0] + c * v[1]))
        els = [tm.Beam(EI=1.0, rhoA=1.0, L=0.7, EA=50.0, angle=0.4 + rot)]
        for name, a, ang in parts:
            if name == "beam":
                els.append(tm.Beam(EI=a, rhoA=1.0, L=0.5, EA=40.0 * a, angle=ang + rot))
            elif name == "body":
                els.append(tm.RigidBody(m=a, J=0.05, out=turn((0.3 * np.cos(ang), 0.3 * np.sin(ang))),
                                        cm=turn((0.1, 0.05 * ang))))
            elif name == "mass":
                els.append(tm.LumpedMass(m=a, J=0.01 * a))
            elif name == "hinge":
                els.append(tm.RotationalSpring(k=a))
            elif name == "pin":
                els.append(tm.Support(components=("X", "Y")))
            else:
                els += [tm.GroundSpring(k=5 * a, component="X"), tm.GroundSpring(k=5 * a, component="Y")]
        return tm.Chain(els, kind="planar", left=ends[0], right=ends[1])

    try:
        c0 = build(0.0)
        w = np.geomspace(0.05, 200.0, 30)
        lo, hi = tm.count_below(c0, w * (1 - 1e-8)), tm.count_below(c0, w * (1 + 1e-8))
    except ModelError as exc:
        assume("neither stiffness nor inertia" not in str(exc) and "cannot be trusted" not in str(exc))
        raise
    got = tm.count_below(build(alpha), w)
    assert np.all((lo <= got) & (got <= hi))


@pytest.mark.parametrize("make, expected", [
    (lambda b: tm.Chain([tm.Support(components=("X", "Y")), b], kind="planar", left="pinned"), {0: (0, 1)}),
    (lambda b: tm.Chain([tm.Support(components=("Y", "Theta")), b], kind="planar", left="pinned"), {0: (1,)}),
    (lambda b: tm.Chain([b, tm.Support(components=("X",)), tm.Support()], kind="planar"), {2: (0,)}),
    (lambda b: tm.Chain([tm.RigidBody(m=1.0, J=0.1, out=(0.5, 0.0)), tm.Support(components=("Y",)),
                         tm.Support(components=("X", "Y")), b], kind="planar", left="pinned"), {2: (0, 1)}),
    (lambda b: tm.Chain([b, tm.Support(components=("Y",)), b], kind="planar"), {}),
    (lambda b: tm.Chain([tm.Support(), tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], kind="transverse"), {0: (0,)}),
    (lambda b: tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0), tm.Support(), tm.Support()], left="free"), {2: (0,)}),
])
def test_redundant_supports_are_found_exactly(make, expected):
    """Supports whose components are already fixed (by a boundary, another support, or a rigid
    body tied to a pinned point: (0.5 Theta, ...) with Theta fixed by the first support) are
    found from the exact DOF numbering, without a frequency; the count does not change when
    they are removed."""
    b = tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=20.0)
    c = make(b)
    assert redundant_supports(c) == expected
    full = [j for j, comps in expected.items() if comps == c.elements[j].fixed_components(c.kind)]
    if full:
        rest = tm.Chain([e for j, e in enumerate(c.elements) if j not in full], kind=c.kind, left=c.left, right=c.right)
        w = np.geomspace(0.1, 500.0, 25)
        assert np.array_equal(tm.count_below(c, w), tm.count_below(rest, w))


@pytest.mark.parametrize("joint", [tm.RotationalSpring(k=1e16), tm.Spring(k=1e16, component="Y"),
                                   tm.RotationalSpring(k=1e-20), tm.Spring(k=1e-20, component="Y"),
                                   tm.Spring(k=1e-20, component="X")])
def test_planar_stiffness_ratios_beyond_double_precision_are_refused(joint):
    """A joint 1e16 times stiffer or 1e20 times softer than the beams it joins (EI / l^3 = 8,
    EA / l = 200): the rest check finds a pivot of K(0) at rounding level and says so."""
    c = tm.Chain([beam(0.5, 0.0, 1.0, 100.0, 1.0), joint, beam(0.5, 0.0, 1.0, 100.0, 1.0)], kind="planar")
    with pytest.raises(ModelError, match="cannot be trusted"):
        tm.count_below(c, 1.0)


def test_planar_rigid_motion_without_inertia_is_refused():
    """A point mass without rotary inertia, free in the plane: its rotation has neither
    stiffness nor inertia, so no frequency is defined (ModelError naming the rotation)."""
    c = tm.Chain([tm.LumpedMass(m=1.0)], kind="planar", left="free", right="free")
    with pytest.raises(ModelError, match="neither stiffness nor inertia.*rotation"):
        tm.count_below(c, 1.0)
