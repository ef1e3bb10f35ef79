"""Exercise 10: static response of a beam on an intermediate support (a two-span beam), MSTMM.

::

          q (downward, both spans)
     vvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvv
     o================================^==================o
     A (pinned)      L1               B (support)   L2   C (pinned)

Chain ``pinned - Beam(L1) - Support() - Beam(L2) - pinned`` (transverse, state
``[Y, Theta, M, Q]``, ``M = EI Y''``: sagging positive); elements 0, 1, 2; points 0 (A),
1 and 2 (B, either side of the support), 3 (C).  Loads ``UniformLoad(element=0, q=-q)`` and
``UniformLoad(element=2, q=-q)`` (``q`` is along +Y).

Parts: (a) the three support reactions (upward positive); (b) the bending moment over the
support; (c) the deflections at the middle of both spans; (d) the largest deflection of
span 1 and where it occurs.

Expected answers: :func:`vibkit.mstmm.static_response` from :data:`GIVEN`;
``tests/test_exercises_new.py`` checks them against the three-moment equation and the
closed forms of the simply supported span, and against FEM.
"""

from __future__ import annotations

import numpy as np

from .parts import Part
from .variants import Given, cache

EXERCISE = "ex10"
GIVEN = Given(EXERCISE, {"EI": 2.0e6,                 # N m^2 (both spans)
                         "q": 3000.0,                 # N/m, downward on both spans
                         "L1": 4.0, "L2": 3.0,        # m
                         "n_grid": 4001})             # samples along span 1 in part (d)


def _chain():
    from vibkit import mstmm as tm

    g = GIVEN
    return tm.Chain([tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L1"]), tm.Support(),
                     tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L2"])], left="pinned", right="pinned")


@cache
def solution():
    """The static response of the two-span beam under its load."""
    from vibkit import mstmm as tm

    q = GIVEN["q"]
    return tm.static_response(_chain(), loads=[tm.UniformLoad(element=0, q=-q),
                                               tm.UniformLoad(element=2, q=-q)])


def _reactions() -> np.ndarray:
    return np.array([float(r.force) for r in solution().reactions])


def _midspan() -> np.ndarray:
    g, s = GIVEN, solution()
    return np.array([float(s.at(0, g["L1"] / 2)[0]), float(s.at(2, g["L2"] / 2)[0])])


def _largest() -> np.ndarray:
    g, s = GIVEN, solution()
    x = np.linspace(0.0, g["L1"], g["n_grid"])
    Y = s.at(0, x)[0]
    i = int(np.argmin(Y))
    return np.array([x[i], Y[i]])


# --------------------------------------------------------------------------- slips
def _simple_spans():
    """Each span simply supported on its own (continuity over B ignored)."""
    g = GIVEN
    q, L1, L2 = g["q"], g["L1"], g["L2"]
    return np.array([q * L1 / 2, q * (L1 + L2) / 2, q * L2 / 2])


def _reaction_mistakes():
    g = GIVEN
    q, L1, L2 = g["q"], g["L1"], g["L2"]
    return [
        (_simple_spans(), "each span as a simply supported beam of its own ignores the "
         "continuity over B: the beam is one piece, and the hogging moment over B draws more "
         "load to B (R_B > q (L1 + L2) / 2)"),
        (np.array([3 * q * L1 / 8, 5 * q * (L1 + L2) / 8, 3 * q * L2 / 8]), "3/8 and 5/8 "
         "belong to a span clamped at B (a propped cantilever); B is a support, not a clamp, "
         "and with unequal spans it rotates: solve the continuous beam (three-moment "
         "equation, or tm.Support() in the chain)"),
        (np.array([q * (L1 + L2) / 2, 0.0, q * (L1 + L2) / 2]), "R_B = 0: the intermediate "
         "support is missing; put tm.Support() between the two beams"),
    ]


def _moment_mistakes():
    g = GIVEN
    q, L1, L2 = g["q"], g["L1"], g["L2"]
    three_moment = "the three-moment equation with M_A = M_C = 0 gives " \
                   "M_B = -q (L1^3 + L2^3) / (8 (L1 + L2))"
    return [
        (-q * L1**2 / 8, f"-q L1^2 / 8 is the moment over the middle support of two EQUAL spans "
                         f"L1; these spans differ: {three_moment}"),
        (-q * L2**2 / 8, f"-q L2^2 / 8 is the moment over the middle support of two EQUAL spans "
                         f"L2; these spans differ: {three_moment}"),
        (q * L1**2 / 8, "q L1^2 / 8 is the largest (sagging) moment of a simply supported span, "
                        "not the moment over the support, which is hogging"),
        (-q * (L1**2 + L2**2) / 16, "averaging the two spans' fixed-end moments weights them "
                                    f"equally, but the shorter span is stiffer: {three_moment}"),
        (0.0, "M_B = 0 would hold for two separate simply supported spans; the beam is "
              "continuous over B, where it hogs"),
    ]


def _midspan_mistakes():
    g = GIVEN
    q, EI, L1, L2 = g["q"], g["EI"], g["L1"], g["L2"]
    MB = float(solution().M[1])
    ss = -5 * q * np.array([L1, L2]) ** 4 / (384 * EI)
    lift = -MB * np.array([L1, L2]) ** 2 / (16 * EI)      # the end moment M_B lifts mid-span
    return [
        (ss, "-5 q L^4 / (384 EI) is a simply supported span alone: add the effect of the "
             "hogging moment M_B over the support, which lifts each span"),
        (ss - lift, "sign of the support moment's effect: the hogging M_B over B lifts the "
                    "middle of each span (by -M_B L^2 / (16 EI)); it does not push it down"),
        (-q * np.array([L1, L2]) ** 4 / (192 * EI), "q L^4 / (192 EI) belongs to a span "
         "clamped at B (propped cantilever); B is a support that lets the beam rotate"),
    ]


def _largest_mistakes():
    g = GIVEN
    e = _largest()
    return [
        (np.array([g["L1"] / 2, _midspan()[0]]), "the largest deflection of span 1 is not at "
         "its middle: the hogging moment over B shifts it towards A; sample s.at(0, x) along "
         "the span and take the minimum"),
        (np.array([g["L1"] - e[0], e[1]]), "x is measured from the span's input point A "
         "(point 0), not from the support B"),
        # a coarse grid: 11 samples (0.4 m) put x 0.18 m off and Y 0.5 % off the extremum
        (lambda a: a.shape == (2,) and abs(a[1] - e[1]) <= 0.02 * abs(e[1]) and
         abs(a[0] - e[0]) > 2e-3 * e[0] and abs(a[0] - e[0]) <= 0.1 * g["L1"] and
         abs(a[0] - g["L1"] / 2) > 2e-3 * g["L1"],          # mid-span: the first slip
         "nearly: x (and with it Y) is not precise enough; the minimum is flat, so sample "
         "finely, np.linspace(0, L1, n_grid)"),
    ]


PARTS = [
    Part(f"{EXERCISE}.reactions", "support reactions [R_A, R_B, R_C] [N], upward positive",
         "array", expected=_reactions, symbol="R", unit="N", mistakes=_reaction_mistakes,
         variable="R", points=2.0,
         hints=("The left and right ends are 'pinned'; R_A is s.reactions[0].force.",),
         hint="Chain([Beam(L1), Support(), Beam(L2)], left='pinned', right='pinned'); "
              "tm.static_response(...).reactions, each .force (upward on the beam).",
         note="R_A + R_B + R_C = q (L1 + L2): vertical equilibrium; the continuity over B "
              "makes the problem statically indeterminate (one redundant)."),
    Part(f"{EXERCISE}.M_B", "bending moment M_B [N m] over the support (sagging positive)",
         "scalar", expected=lambda: float(solution().M[1]), symbol="M_B", unit="N m",
         mistakes=_moment_mistakes, points=1.0,
         hints=("Sagging positive: over a support a continuous beam hogs, so M_B < 0.",),
         hint="s.M at point 1 (the support, element 1's input); by hand: the three-moment "
              "equation M_A L1 + 2 M_B (L1 + L2) + M_C L2 = -q L1^3 / 4 - q L2^3 / 4.",
         note="Negative: the beam hogs over the support."),
    Part(f"{EXERCISE}.Y_mid", "deflections [Y(L1/2) of span 1, Y(L2/2) of span 2] [m], up "
         "positive", "array", expected=_midspan, symbol="Y_mid", unit="m",
         mistakes=_midspan_mistakes, elementwise=True, points=1.0,
         hints=("x is measured from each member's input point: L2 / 2 along element 2.",),
         hint="s.at(0, L1 / 2)[0] and s.at(2, L2 / 2)[0] (element 2 is the second span).",
         note="The support moment lifts both spans: far less deflection than two simply "
              "supported spans."),
    Part(f"{EXERCISE}.largest", "largest deflection of span 1: [x, Y(x)] (x [m] from A, "
         "Y [m])", "array", expected=_largest, symbol="largest", mistakes=_largest_mistakes,
         elementwise=True, points=1.0,
         hint="Sample the deflection s.at(0, x)[0] on x = np.linspace(0, L1, n_grid) and "
              "take the minimum (np.argmin).",
         hints=("The deflection is negative (downward): the largest deflection is the "
                "minimum of Y.",),
         note="Closer to A than the middle: the hogging moment over B tilts the span's "
              "deflection curve."),
]


def draw(pick):
    """A variant: EI 1e6-5e6 N m^2, q 1-5 kN/m, L1 4-6 m, L2 = (0.5-0.8) L1 (unequal spans:
    the equal-span formulas stay wrong; span 1 the longer one, so it sags)."""
    L1 = pick(4.0, 6.0, 0.1)
    return {"EI": pick(1.0e6, 5.0e6, 1.0e5), "q": pick(1000.0, 5000.0, 100.0), "L1": L1,
            "L2": float(round(L1 * pick(0.5, 0.8, 0.01), 2)), "n_grid": 4001}


def well_posed(g):
    """Span 2 visibly deflects at its middle (|Y| >= 5 % of span 1's: compared entry by
    entry) and the largest deflection of span 1 lies 5 % of L1 away from its middle."""
    Y = _midspan()
    if abs(Y[1]) < 0.05 * abs(Y[0]):
        return "span 2 hardly deflects at its middle"
    if abs(_largest()[0] - g["L1"] / 2) < 0.05 * g["L1"]:
        return "the largest deflection of span 1 is too close to its middle"
    return None
