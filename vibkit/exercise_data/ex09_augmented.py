"""Exercise 09: augmented eigenvectors of a spring-carriage-beam system and their orthogonality.

::

    /////|--k--[m]===================== beam (EI, rhoA, L) =====  free tip
    clamp spring carriage (slides, does not rotate: Theta = 0 at the beam root)

Chain ``clamped - Spring(k) - LumpedMass(m) - Beam(EI, rhoA, L) - free`` (transverse, state
``[Y, Theta, M, Q]``; elements 0, 1, 2; points 0 clamp, 1 carriage, 2 beam root, 3 tip).

Parts: (a) the first three natural frequencies; (b) the augmented eigenvector of mode 1 at
three places, ``V^1 = [Y_m, Y_b(L/2), Y_b(L)]`` scaled to a unit tip deflection; (c) the
augmented mass products ``M_kp = <M V^k, V^p> = m Y_m^k Y_m^p + int rhoA Y_b^k Y_b^p dx`` of
the first three modes, each scaled to a unit tip deflection (diagonal: the modal masses);
(d) the generalised stiffnesses ``K_k = <K V^k, V^k> = k (Y_m^k)^2 + int (M^k)^2 / EI dx``.

Expected answers: :func:`vibkit.mstmm.modes` and the library's augmented products
(:func:`vibkit.mstmm.augmented.orthogonality`) of the scaled modes;
``tests/test_exercises_new.py`` checks them against a finite-element model of the same
system (Hermite beam elements, h^4 convergence) and an own Gauss rule.
"""

from __future__ import annotations

import numpy as np

from .parts import Part, parallel
from .variants import Given, cache, spread

EXERCISE = "ex09"
GIVEN = Given(EXERCISE, {"k": 800.0, "m": 1.5,                     # N/m, kg: spring, carriage
                         "EI": 120.0, "rhoA": 2.4, "L": 1.2,       # N m^2, kg/m, m: the beam
                         "n_modes": 3})
N = 3
_NG = 40          # Gauss points on the beam for the operator slips (beta L < 6: exact)


def _chain(variant: str = "right"):
    from vibkit import mstmm as tm

    g = GIVEN
    beam = tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"])
    spring, carriage = tm.Spring(k=g["k"]), tm.LumpedMass(m=g["m"])
    elements, left = {
        "right": ([spring, carriage, beam], "clamped"),
        "cantilever": ([beam], "clamped"),                             # spring and carriage lost
        "no mass": ([spring, beam], "clamped"),                        # carriage mass forgotten
        "rotating": ([tm.GroundSpring(k=g["k"]), carriage, beam], "free"),   # Theta free
    }[variant]
    return tm.Chain(elements, left=left, right="free")


@cache
def _modes(variant: str = "right", n: int = N):
    from vibkit import mstmm as tm

    return tm.modes(_chain(variant), n=n)


def tip_scaled():
    """The first three modes, each scaled to a unit tip deflection ``Y_b(L) = 1``."""
    return [v.scaled(1.0 / v.points[-1, 0]) for v in _modes()]


def _samples(v) -> np.ndarray:
    L = GIVEN["L"]
    return np.array([v.points[1, 0], *v.at(2, np.array([0.5 * L, L]))[0]])


# --------------------------------------------------------------------------- part (a)
def _omega_mistakes():
    return [
        (np.asarray(_modes("cantilever").omega), "these are the frequencies of a plain "
         "cantilever: the beam root is not clamped, it sits on the carriage m, which slides on "
         "the spring k; chain Spring(k), LumpedMass(m), Beam, clamped at the left"),
        (np.asarray(_modes("no mass").omega), "the carriage mass is missing: put "
         "LumpedMass(m=m) between the spring and the beam"),
        (np.asarray(_modes("rotating").omega), "with a GroundSpring and a free left end the "
         "carriage may rotate (M = 0 at the root); it slides without rotating: use Spring(k) "
         "from a clamped left end, which carries the moment and keeps Theta = 0"),
    ]


# --------------------------------------------------------------------------- part (b)
def _v1_mistakes():
    e = _samples(tip_scaled()[0])
    return [
        (_samples(tip_scaled()[1]), "that is mode 2: Python counts from 0, so am[0] is "
                                    "V^1 (mode 1) and am[1] is V^2"),
        (np.array([0.0, e[1], e[2]]), "Y_m is the carriage's deflection, at point 1 (the "
                                      "input of element 1): v.points[1, 0] or v.body(1)[0]; "
                                      "point 0 is the clamp, where Y = 0"),
        (lambda a: a.shape == e.shape and abs(a[-1] - 1.0) > 1e-3 and parallel(a, e),
         "right mode shape, other scaling: divide the whole vector by the tip deflection "
         "Y_b(L) so that its last entry is 1"),
    ]


# --------------------------------------------------------------------------- parts (c), (d)
def _rows(v, *, carriage=True, beam=True, rhoA=True):
    """Weighted coordinates r(v) with <M u, v> = r(u) . r(v) (keywords drop terms)."""
    g = GIVEN
    xg, wg = np.polynomial.legendre.leggauss(_NG)
    x, w = 0.5 * (xg + 1.0) * g["L"], 0.5 * g["L"] * wg
    rho = g["rhoA"] if rhoA else 1.0
    parts = [[np.sqrt(g["m"]) * v.points[1, 0]] if carriage else [],
             np.sqrt(rho * w) * v.at(2, x)[0] if beam else []]
    return np.concatenate(parts)


def _stiff_rows(v, *, spring=True, beam=True, times_EI=False):
    g = GIVEN
    xg, wg = np.polynomial.legendre.leggauss(_NG)
    x, w = 0.5 * (xg + 1.0) * g["L"], 0.5 * g["L"] * wg
    weight = w * g["EI"] if times_EI else w / g["EI"]
    parts = [[np.sqrt(g["k"]) * v.points[1, 0]] if spring else [],
             np.sqrt(weight) * v.at(2, x)[2] if beam else []]
    return np.concatenate(parts)


def _gram(rows, **kw) -> np.ndarray:
    R = np.stack([rows(v, **kw) for v in tip_scaled()], axis=1)
    return R.T @ R


@cache
def _products():
    from vibkit.mstmm.augmented import orthogonality

    return orthogonality(tip_scaled())


def _mkp_mistakes():
    return [
        (np.eye(N), "these are the products of unit-modal-mass vectors (tm.modes(...) scales "
                    "them so); the part asks for the modes scaled to a unit tip deflection, whose "
                    "modal masses M_k are not 1"),
        (_gram(_rows, carriage=False), "the carriage is missing from the operator: add "
                                       "m Y_m^k Y_m^p to the beam's integral"),
        (_gram(_rows, beam=False), "only the carriage's term: the augmented mass operator also "
                                   "integrates rhoA Y_b^k Y_b^p along the beam"),
        (_gram(_rows, rhoA=False), "the beam's integral needs the mass per length: "
                                   "int rhoA Y_b^k Y_b^p dx"),
        (np.array(_products().stiffness), "these are the stiffness products <K V^k, V^p> "
                                          "(diagonal omega_k^2 M_k); the mass operator has "
                                          "m Y_m^k Y_m^p + int rhoA Y_b^k Y_b^p dx"),
    ]


def _kk_mistakes():
    M = np.diag(_products().mass)
    return [
        (np.diag(_gram(_stiff_rows, spring=False)), "the spring stores energy too: add "
         "k (Delta Y)^2 with its stretch Delta Y = Y_m - 0 (the clamp does not move)"),
        (np.diag(_gram(_stiff_rows, beam=False)), "only the spring's term: add the bending "
         "energy of the beam, int (M^k)^2 / EI dx (with M = EI Y'' taken from the state)"),
        (np.diag(_gram(_stiff_rows, times_EI=True)), "EI Y''^2 = M^2 / EI: divide the squared "
         "bending moment by EI (you multiplied)"),
        (np.asarray(_modes().omega) ** 2, "these are omega_k^2 = K_k / M_k, the Rayleigh "
         "quotients; K_k itself is omega_k^2 times the modal mass M_k of the scaled mode"),
        (M, "these are the modal masses M_k = <M V^k, V^k>; K_k is <K V^k, V^k>"),
    ]


PARTS = [
    Part(f"{EXERCISE}.omega", "first three natural frequencies omega [rad/s]", "frequencies",
         expected=lambda: np.asarray(_modes().omega), symbol="omega", unit="rad/s",
         mistakes=_omega_mistakes, elementwise=True, points=1.0,
         hint="Chain([Spring(k), LumpedMass(m), Beam(EI, rhoA, L)], left='clamped', "
              "right='free'); tm.modes(chain, n=3).omega.",
         hints=("The spring is element 0 (from the clamp to the carriage), the carriage "
                "element 1, the beam element 2; the right end is free.",),
         note="Every mode moves the carriage and bends the beam together; tm.modes brackets "
              "each root by the exact frequency count, so none is missed."),
    Part(f"{EXERCISE}.V1", "augmented eigenvector of mode 1, [Y_m, Y_b(L/2), Y_b(L)], "
         "scaled to Y_b(L) = 1", "array", expected=lambda: _samples(tip_scaled()[0]),
         symbol="V1", mistakes=_v1_mistakes, points=1.0,
         hint="v = am[0]; Y_m = v.body(1)[0] (the carriage), Y_b = v.body(2) (a function of "
              "x along the beam); divide by Y_b(L).",
         hints=("Y_b takes an array of positions: Yb(np.array([L / 2, L])).",),
         note="V^1 is a number for the carriage and a function for the beam: both together "
              "are one augmented eigenvector."),
    Part(f"{EXERCISE}.Mkp", "augmented mass products <M V^k, V^p> [kg] of modes 1-3, each "
         "scaled to a unit tip deflection (3 x 3)", "array",
         expected=lambda: np.array(_products().mass), symbol="Mkp", unit="kg",
         mistakes=_mkp_mistakes, points=2.0,
         flagged=("vibkit.mstmm.augmented.orthogonality", "vibkit.mstmm.ChainModes.orthogonality"),
         hint="<M V^k, V^p> = m Y_m^k Y_m^p + int_0^L rhoA Y_b^k(x) Y_b^p(x) dx; integrate "
              "with a Gauss-Legendre rule (40 points on [0, L]).",
         hints=("xg, wg = np.polynomial.legendre.leggauss(40); x = (xg + 1) L / 2, "
                "w = wg L / 2; the beam's deflection at x is v.at(2, x)[0].",
                "With Ym (3,) and Yx (3, 40): m np.outer(Ym, Ym) + (Yx * rhoA * w) @ Yx.T."),
         note="Diagonal (off-diagonals at rounding): the augmented eigenvectors are orthogonal "
              "under the augmented mass operator; the diagonal holds the modal masses M_k."),
    Part(f"{EXERCISE}.Kk", "generalised stiffnesses K_k = <K V^k, V^k> [N/m] of the same "
         "scaled modes 1-3", "array", expected=lambda: np.diag(_products().stiffness).copy(),
         symbol="Kk", unit="N/m", mistakes=_kk_mistakes, elementwise=True, points=2.0,
         flagged=("vibkit.mstmm.augmented.orthogonality", "vibkit.mstmm.ChainModes.orthogonality"),
         hint="<K V^k, V^k> = k (Y_m^k)^2 + int_0^L (M^k(x))^2 / EI dx, with the bending "
              "moment M = v.at(2, x)[2].",
         hints=("The spring's stretch is Y_m - 0: the clamp does not move.",),
         note="K_k / M_k = omega_k^2: the Rayleigh quotient of an eigenvector is its "
              "eigenvalue."),
]


def draw(pick):
    """A variant: k 400-1600 N/m, m 0.8-2.5 kg, EI 60-200 N m^2, rhoA 1.5-3.5 kg/m (far from
    1: the slip without rhoA stays wrong), L 0.9-1.5 m."""
    return {"k": pick(400.0, 1600.0, 50.0), "m": pick(0.8, 2.5, 0.1),
            "EI": pick(60.0, 200.0, 5.0), "rhoA": pick(1.5, 3.5, 0.1),
            "L": pick(0.9, 1.5, 0.05), "n_modes": 3}


def well_posed(g):
    """Frequencies 15 % apart; the modal masses of the tip-scaled modes 5 % away from 1 (else
    unit-mass products and omega_k^2 would pass for M_kp and K_k); the carriage moves in
    mode 1 (|Y_m| >= 0.1 of the tip) so that its term and its point matter."""
    M = np.diag(_products().mass)
    if spread(_modes().omega) < 0.15:
        return "two frequencies within 15 %"
    if np.min(np.abs(M - 1.0)) < 0.05:
        return "a modal mass of the tip-scaled modes within 5 % of 1"
    if abs(_samples(tip_scaled()[0])[0]) < 0.1:
        return "the carriage hardly moves in mode 1"
    return None
