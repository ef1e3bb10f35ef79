"""Exercise 07: the transfer matrix method (MSTMM) for a spring-mass chain and a cantilever.

(a) Longitudinal chain, state ``z = [X, Qx]`` (displacement, force positive in compression)::

    |--k1--[m1]--k2--[m2]          clamped at the left (X = 0), free at the right (Qx = 0)

Transfer rules of :mod:`vibkit.mstmm.elements`: spring ``X_O = X_I - Qx/k``; mass
``Qx_O = Qx_I + m omega^2 X``; chain ``z_end = U_m2 U_k2 U_m1 U_k1 z_0``.  With ``X_0 = 0`` and
``Qx_end = 0`` the frequency equation is ``U_all[1, 1](omega) = 0``.

(b) Cantilever Euler-Bernoulli beam (EI, rhoA, L): omega_r = (beta_r L)^2 sqrt(EI / (rhoA L^4))
with beta_r L = 1.8751, 4.6941, 7.8548, ...

Expected answers: element and chain transfer matrices, :func:`vibkit.mstmm.modes` and
:func:`vibkit.mstmm.count_below`; the tests compare with :func:`vibkit.modes` of the same
chain as matrices and with the textbook beta_r L.
"""

from __future__ import annotations


import numpy as np

from .parts import Part
from .variants import Given, cache, spread

EXERCISE = "ex07"
GIVEN = Given(EXERCISE, {"m1": 2.0, "m2": 1.0,              # kg
                         "k1": 1000.0, "k2": 500.0,         # N/m
                         "omega": 10.0,                     # rad/s, trial frequency for the transfer matrices
                         "EI": 2.0e4, "rhoA": 7.8, "L": 1.5,  # N m^2, kg/m, m (cantilever)
                         "omega_star": 1000.0})              # rad/s, count the beam's frequencies below this
BETA_L = (1.875104068711961, 4.694091132974175, 7.854757438237613)   # cos(bL) cosh(bL) = -1


def _elements():
    from vibkit import mstmm as tm

    g = GIVEN
    return (tm.Spring(k=g["k1"]), tm.LumpedMass(m=g["m1"]), tm.Spring(k=g["k2"]),
            tm.LumpedMass(m=g["m2"]))


@cache
def _chain():
    from vibkit import mstmm as tm

    return tm.Chain(list(_elements()), left="clamped", right="free")


@cache
def _beam():
    from vibkit import mstmm as tm

    return tm.Chain([tm.Beam(EI=GIVEN["EI"], rhoA=GIVEN["rhoA"], L=GIVEN["L"])],
                    left="clamped", right="free")


def _u(i: int) -> np.ndarray:
    return np.array(_elements()[i].transfer(GIVEN["omega"], "longitudinal"))


def _beam_scale() -> float:
    g = GIVEN
    return float(np.sqrt(g["EI"] / (g["rhoA"] * g["L"] ** 4)))


def _spring_mistakes():
    k = GIVEN["k1"]
    return [
        (np.array([[1.0, 1.0 / k], [0.0, 1.0]]), "sign: Qx is positive in compression, and a "
                                                 "compressed spring shortens, so X_O = X_I - Qx/k"),
        (np.array([[1.0, -k], [0.0, 1.0]]), "the spring's extension is Qx/k: use the flexibility "
                                            "1/k, not the stiffness k"),
        (np.array([[1.0, 0.0], [-k, 1.0]]), "that is a ground spring (Qx_O = Qx_I - k X); a spring "
                                            "in the chain passes the force and changes X"),
    ]


def _mass_mistakes():
    m, w = GIVEN["m1"], GIVEN["omega"]
    return [
        (np.array([[1.0, 0.0], [m * w, 1.0]]), "the inertia force of x = X e^(i omega t) is "
                                               "m omega^2 X: square omega"),
        (np.array([[1.0, 0.0], [-m * w**2, 1.0]]), "sign: Newton for the mass, -m omega^2 X = Qx_I - "
                                                   "Qx_O, gives Qx_O = Qx_I + m omega^2 X"),
    ]


def _u_all_mistakes():
    U = [_u(i) for i in range(4)]
    return [(U[0] @ U[1] @ U[2] @ U[3], "wrong order: the state travels left to right, "
                                        "z_end = U_m2 U_k2 U_m1 U_k1 z_0, so the first element "
                                        "stands rightmost in the product")]


def _omega_mistakes():
    g = GIVEN
    return [(lambda a: a.size == 1 and np.isclose(a.item(), np.sqrt((g["k1"] + g["k2"]) / g["m1"]),
                                                  rtol=2e-3),
             "that is the root of U_all[0, 1] (X = 0 at the end, mass 2 held fixed); a free end "
             "has Qx = 0, so solve U_all[1, 1](omega) = 0")]


def _beam_mistakes():
    s = _beam_scale()
    bl = np.array(BETA_L)
    L = GIVEN["L"]
    return [
        (bl * s, "omega_r = (beta_r L)^2 sqrt(EI / (rhoA L^4)): square beta_r L"),
        (bl**2 * s * L**2, "omega_r = (beta_r L)^2 sqrt(EI / (rhoA L^4)): the root carries L^4"),
        ((np.arange(1, 4) * np.pi) ** 2 * s, "(r pi)^2 belongs to a pinned-pinned beam; the "
                                             "cantilever's roots solve cos(bL) cosh(bL) = -1"),
    ]


PARTS = [
    Part(f"{EXERCISE}.U_k1", "transfer matrix of spring k1 at the trial omega", "array",
         expected=lambda: _u(0), symbol="U_k1", mistakes=_spring_mistakes, elementwise=True,
         hint="z = [X, Qx]: the force passes unchanged, X_O = X_I - Qx/k.",
         flagged=("vibkit.mstmm.Spring.transfer",)),
    Part(f"{EXERCISE}.U_m1", "transfer matrix of mass m1 at the trial omega", "array",
         expected=lambda: _u(1), symbol="U_m1", mistakes=_mass_mistakes, elementwise=True,
         hint="The displacement passes unchanged, Qx_O = Qx_I + m omega^2 X.",
         flagged=("vibkit.mstmm.LumpedMass.transfer",)),
    Part(f"{EXERCISE}.U_all", "transfer matrix U_all of the whole chain at the trial omega", "array",
         expected=lambda: np.array(_chain().transfer_matrix(GIVEN["omega"])), symbol="U_all",
         mistakes=_u_all_mistakes, elementwise=True, hint="Multiply the four element matrices: U_m2 @ U_k2 @ U_m1 @ U_k1.",
         flagged=("vibkit.mstmm.Chain.transfer_matrix",)),
    Part(f"{EXERCISE}.omega", "natural frequencies omega [rad/s] of the chain", "frequencies",
         expected=lambda: np.array(_modes_chain()), symbol="omega", unit="rad/s",
         mistakes=_omega_mistakes,
         hint="With X_0 = 0 and Qx_end = 0 the frequency equation is U_all[1, 1](omega) = 0; "
              "scan omega, bracket the sign changes and refine.",
         note="The same frequencies as the classic matrices K X = omega^2 M X of this chain.",
         flagged=("vibkit.mstmm.modes", "vibkit.modes")),
    Part(f"{EXERCISE}.beam_omega", "first three natural frequencies [rad/s] of the cantilever",
         "frequencies", expected=lambda: np.array(_modes_beam()), symbol="omega_beam", unit="rad/s",
         mistakes=_beam_mistakes, hint="omega_r = (beta_r L)^2 sqrt(EI / (rhoA L^4)).",
         flagged=("vibkit.mstmm.modes",)),
    Part(f"{EXERCISE}.count", "number of cantilever frequencies below omega_star", "scalar",
         expected=lambda: float(_count()), symbol="count", generic=False,
         mistakes=lambda: [(lambda a: a != np.round(a), "a count is a whole number")],
         hint="Count the omega_r < omega_star; for r >= 3, beta_r L ~ (2r - 1) pi / 2.",
         note="vibkit.mstmm.count_below gives this number exactly (Wittrick-Williams) for any chain, "
              "without computing a single root.",
         flagged=("vibkit.mstmm.count_below", "vibkit.mstmm.modes")),
]


@cache
def _modes_chain():
    from vibkit import mstmm as tm

    return tuple(tm.modes(_chain()).omega)


@cache
def _modes_beam():
    from vibkit import mstmm as tm

    return tuple(tm.modes(_beam(), n=3).omega)


@cache
def _count() -> int:
    from vibkit import mstmm as tm

    return int(tm.count_below(_beam(), GIVEN["omega_star"]))


def draw(pick):
    """A variant: m1 1-3 kg, m2 0.5-2 kg, k1 500-2000 N/m, k2 250-1000 N/m, trial omega 5-15
    rad/s; cantilever EI 1e4-4e4 N m^2, rhoA 5-10 kg/m, L 1.2-2 m (L^2 far from 1: the
    slip that drops L^2 stays wrong); omega_star (to 10 rad/s)
    between two of its first four frequencies, 25 % clear of both."""
    g = {"m1": pick(1.0, 3.0, 0.1), "m2": pick(0.5, 2.0, 0.1), "k1": pick(500.0, 2000.0, 50.0),
         "k2": pick(250.0, 1000.0, 50.0), "omega": pick(5.0, 15.0, 0.5),
         "EI": pick(1.0e4, 4.0e4, 1.0e3), "rhoA": pick(5.0, 10.0, 0.1), "L": pick(1.2, 2.0, 0.05)}
    scale = float(np.sqrt(g["EI"] / (g["rhoA"] * g["L"] ** 4)))
    r = pick.choice((0, 1, 2))
    bl = (*BETA_L, 10.995540734875467)            # the fourth root of cos(bL) cosh(bL) = -1
    lo, hi = 1.25 * bl[r] ** 2 * scale, bl[r + 1] ** 2 * scale / 1.25
    g["omega_star"] = float(round(lo + pick.index(1001) / 1000 * (hi - lo), -1))
    return g


def well_posed(g):
    """The chain's two frequencies 15 % apart, the trial omega 15 % from both, and the slip
    sqrt((k1 + k2) / m1) 15 % from both roots."""
    w = np.array(_modes_chain())
    slip = np.sqrt((g["k1"] + g["k2"]) / g["m1"])
    if spread(w) < 0.15 or min(abs(g["omega"] / w - 1)) < 0.15 or min(abs(slip / w - 1)) < 0.15:
        return "two frequencies of the chain, the trial omega or the U_all[0, 1] root too close"
    return None
