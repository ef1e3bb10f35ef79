"""Exercise 06: Lagrange's equations of a rigid bar on two springs, two choices of coordinates.

::

        y1 (left end)        G (centre of gravity)
        |<------ l1 ------->|<---------- l2 ---------->|
        ==============================================      bar: mass m, J_G about G
        |                                             |
        k1                                            k2
        |                                             |
      /////                                         /////

y upward, theta counter-clockwise (small).  (a) coordinates (y, theta) at G; (b) (y1, theta) with
y1 the left end, where k1 is attached (y_G = y1 + l1 theta).  Expected matrices come from
:func:`vibkit.models.rigid_bar` (the classic car model: omega = 5.8593, 9.4341 rad/s); the tests
re-derive them with :func:`vibkit.symbolic.lagrange` from

    T = m y_G'^2 / 2 + J_G theta'^2 / 2,   V = k1 (y_G - l1 theta)^2 / 2 + k2 (y_G + l2 theta)^2 / 2
"""

from __future__ import annotations


import numpy as np

from .parts import Part
from .variants import Given, cache, spread

EXERCISE = "ex06"
GIVEN = Given(EXERCISE, {"m": 1000.0,    # kg
                         "J": 810.0,     # kg m^2, about G
                         "l1": 1.0,      # m, G to spring 1 (left end)
                         "l2": 1.5,      # m, G to spring 2 (right end)
                         "k1": 18000.0,  # N/m
                         "k2": 22000.0})  # N/m


@cache
def _matrices(coords: str):
    """(M, K) in coordinates 'cg' or 'end' (see :func:`vibkit.models.rigid_bar`)."""
    import vibkit as vk

    s = vk.models.rigid_bar(**GIVEN, coordinates=coords)
    return np.array(s.M), np.array(s.K)


@cache
def _omega():
    import vibkit as vk

    M, K = _matrices("cg")
    return vk.modes(vk.System(M, K)).omega


def _flags(coords: str):
    import vibkit as vk

    c = vk.coupling(vk.System(*_matrices(coords)))
    return {"static": c.static, "inertia": c.inertia}


def _k_cg_mistakes():
    m = GIVEN
    K = _matrices("cg")[1]
    flip = K * np.array([[1, -1], [-1, 1]])
    return [
        (flip, "sign of the coupling term: spring 1 sits at x = -l1 and stretches by y - l1 theta, "
               "spring 2 by y + l2 theta, so K[0, 1] = k2 l2 - k1 l1"),
        (np.diag(np.diag(K)), "K is not diagonal here: the term k2 l2 - k1 l1 couples y and theta "
                              "(it would vanish only if k1 l1 = k2 l2)"),
        (np.array([[K[0, 0], K[0, 1]], [K[1, 0], m["k1"] * m["l1"] + m["k2"] * m["l2"]]]),
         "K[1, 1] = k1 l1^2 + k2 l2^2: the spring force k l theta acts with lever arm l"),
    ]


def _m_cg_mistakes():
    m, J, l1 = GIVEN["m"], GIVEN["J"], GIVEN["l1"]
    return [
        (np.diag([J, m]), "the order of the coordinates is (y, theta): M[0, 0] = m, M[1, 1] = J_G"),
        (np.diag([m, J + m * l1**2]), "J_G is already the moment of inertia about G; the "
                                      "parallel-axis term m l1^2 belongs to rotation about the end"),
        (_matrices("end")[0], "this is M for the end coordinates; at G, T = m y'^2/2 + J_G theta'^2/2 "
                              "has no cross term"),
    ]


def _m_end_mistakes():
    m, J, l1 = GIVEN["m"], GIVEN["J"], GIVEN["l1"]
    return [
        (np.array([[m, m * l1], [m * l1, J]]), "rotation about the end: the (2, 2) entry is "
                                               "J_G + m l1^2 (parallel-axis theorem), not J_G"),
        (np.diag([m, J + m * l1**2]), "y_G = y1 + l1 theta, so T contains m l1 y1' theta': M has the "
                                      "inertia-coupling entries M[0, 1] = M[1, 0] = m l1"),
        (_matrices("cg")[0], "this is M for coordinates at G; with y1 at the end, y_G = y1 + l1 theta"),
    ]


def _k_end_mistakes():
    k2, l2 = GIVEN["k2"], GIVEN["l2"]
    return [
        (np.array([[GIVEN["k1"] + k2, k2 * l2], [k2 * l2, k2 * l2**2]]),
         "spring 2 is l = l1 + l2 from the left end: it stretches by y1 + (l1 + l2) theta"),
        (_matrices("cg")[1], "this is K for coordinates at G; with y1 at the end spring 1 stretches "
                             "by y1 alone"),
    ]


_FLAG_TEXT = {"static": {True: "K has an off-diagonal entry, so y and theta are statically "
                               "(elastically) coupled",
                         False: "K is diagonal: no static coupling"},
              "inertia": {True: "M has an off-diagonal entry (m l1 with end coordinates): inertia "
                                "(dynamic) coupling",
                          False: "with coordinates at the centre of gravity T = m y'^2/2 + J theta'^2/2 "
                                 "has no cross term, so M is diagonal: no inertia coupling"}}

PARTS = [
    Part(f"{EXERCISE}.M_cg", "mass matrix M [kg, kg m^2] in coordinates (y, theta) at G", "array",
         expected=lambda: _matrices("cg")[0], symbol="M_cg", mistakes=_m_cg_mistakes,
         hint="T = m y'^2 / 2 + J_G theta'^2 / 2 and M_ij = d2T / dq'_i dq'_j.",
         flagged=("vibkit.models.rigid_bar",)),
    Part(f"{EXERCISE}.K_cg", "stiffness matrix K in coordinates (y, theta) at G", "array",
         expected=lambda: _matrices("cg")[1], symbol="K_cg", mistakes=_k_cg_mistakes,
         hint="V = k1 (y - l1 theta)^2 / 2 + k2 (y + l2 theta)^2 / 2 and K_ij = d2V / dq_i dq_j.",
         flagged=("vibkit.models.rigid_bar",)),
    Part(f"{EXERCISE}.M_end", "mass matrix M in coordinates (y1, theta) at the left end", "array",
         expected=lambda: _matrices("end")[0], symbol="M_end", mistakes=_m_end_mistakes,
         hint="Substitute y_G = y1 + l1 theta into T and expand.",
         flagged=("vibkit.models.rigid_bar",)),
    Part(f"{EXERCISE}.K_end", "stiffness matrix K in coordinates (y1, theta) at the left end", "array",
         expected=lambda: _matrices("end")[1], symbol="K_end", mistakes=_k_end_mistakes,
         hint="Spring 1 stretches by y1, spring 2 by y1 + (l1 + l2) theta.",
         flagged=("vibkit.models.rigid_bar",)),
    Part(f"{EXERCISE}.coupling_cg", "coupling with coordinates at G", "flags",
         expected=lambda: _flags("cg"), flags=_FLAG_TEXT),
    Part(f"{EXERCISE}.coupling_end", "coupling with coordinates at the left end", "flags",
         expected=lambda: _flags("end"), flags=_FLAG_TEXT,
         note="Coupling is a property of the coordinates, not of the system."),
    Part(f"{EXERCISE}.omega", "natural frequencies omega [rad/s] (either coordinates)", "frequencies",
         expected=_omega, symbol="omega", unit="rad/s",
         hint="Solve K X = omega^2 M X with either pair of matrices: the frequencies must agree.",
         note="Same frequencies in both coordinates: a change of coordinates changes M and K but "
              "not the physics."),
]


def draw(pick):
    """A variant: m 500-1500 kg, J 300-1200 kg m^2, l1 0.8-1.4 m, l2 1.0-2.0 m, k1 and k2
    1e4-3e4 N/m."""
    return {"m": pick(500.0, 1500.0, 10.0), "J": pick(300.0, 1200.0, 10.0),
            "l1": pick(0.8, 1.4, 0.05), "l2": pick(1.0, 2.0, 0.05),
            "k1": pick(1.0e4, 3.0e4, 500.0), "k2": pick(1.0e4, 3.0e4, 500.0)}


def well_posed(g):
    """Statically coupled at G (|k2 l2 - k1 l1| >= 15 % of the larger), m and J 15 % apart (the
    swapped diagonal stays recognisable), l1 and l2 too, the two frequencies 15 % apart."""
    a, b = g["k1"] * g["l1"], g["k2"] * g["l2"]
    if abs(a - b) < 0.15 * max(a, b):
        return "k1 l1 and k2 l2 within 15 % (nearly uncoupled)"
    if spread((g["m"], g["J"])) < 0.15 or spread((g["l1"], g["l2"])) < 0.15:
        return "m and J, or l1 and l2, within 15 %"
    if spread(_omega()) < 0.15:
        return "the two frequencies within 15 %"
    return None
