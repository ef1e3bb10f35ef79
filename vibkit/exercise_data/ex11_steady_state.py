"""Exercise 11: steady-state response with the extended transfer matrix against the modal
approximation (a cantilever with a tip mass driven at its tip).

::

    /////|=============== beam (EI, rhoA, L) ===============[m_t]  <- F cos(Omega t)
    clamp                                                    tip mass, free end

Chain ``clamped - Beam - LumpedMass(m_t) - free`` (transverse, state ``[Y, Theta, M, Q]``;
points 0 root, 1 beam end, 2 tip after the mass), load ``PointLoad(at=2, F=F)``; Omega lies
between the first two natural frequencies.

Extended transfer matrices ``[z_O; 1] = [[U, f], [0, 1]] [z_I; 1]``: the tip's (mass and
force) ``E_tip``, the whole chain's ``E_all = E_tip E_beam``; with ``z_0 = [0, 0, M_0, Q_0]``
and ``M = Q = 0`` at the free end two rows of ``E_all`` give ``M_0, Q_0`` and the first row
the tip amplitude (exact: no modes).  The modal approximation with unit-modal-mass
augmented eigenvectors: ``Y_n = sum_{k <= n} Y_k(tip)^2 F / (omega_k^2 - Omega^2)``.

Expected answers: :meth:`vibkit.mstmm.Chain.extended_transfer_matrices`,
:func:`vibkit.mstmm.steady_state` and :func:`vibkit.mstmm.modes`;
``tests/test_exercises_new.py`` checks them against the closed-form receptance of the
cantilever (beam functions), the matrix exponential of the beam's field equations, the
static flexibility sum ``sum Y_k^2 / omega_k^2 = L^3 / 3EI`` and FEM.
"""

from __future__ import annotations

import numpy as np

from .parts import Part
from .variants import Given, cache

EXERCISE = "ex11"
GIVEN = Given(EXERCISE, {"EI": 50.0, "rhoA": 1.2, "L": 1.0,      # N m^2, kg/m, m
                         "m_tip": 0.3,                            # kg
                         "F": 2.0,                                # N, tip force amplitude
                         "Omega": 40.0,                           # rad/s
                         "n_list": (1, 2, 3, 4)})                 # modes in the modal sums


def _chain(tip_mass: bool = True):
    from vibkit import mstmm as tm

    g = GIVEN
    beam = tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"])
    elements = [beam, tm.LumpedMass(m=g["m_tip"])] if tip_mass else [beam]
    return tm.Chain(elements, left="clamped", right="free")


def _loads(F=None, at=2):
    from vibkit import mstmm as tm

    return [tm.PointLoad(at=at, F=GIVEN["F"] if F is None else F)]


def _E(Omega=None, F=None) -> np.ndarray:
    """The extended matrices [E_beam, E_tip] at Omega (F = 0: without the load)."""
    W = GIVEN["Omega"] if Omega is None else Omega
    return np.array(_chain().extended_transfer_matrices(W, _loads(F) if F != 0 else ()))


def _tip(E: np.ndarray, row: int = 0) -> float:
    """Tip state ``row`` from an overall extended matrix: clamped root, free tip (Cramer)."""
    a, b, c = E[2, 2], E[2, 3], -E[2, 4]
    d, e, f = E[3, 2], E[3, 3], -E[3, 4]
    det = a * e - b * d
    M0, Q0 = (c * e - b * f) / det, (a * f - c * d) / det
    return float(E[row, 2] * M0 + E[row, 3] * Q0 + E[row, 4])


@cache
def tip_amplitude(Omega=None, tip_mass=True) -> float:
    from vibkit import mstmm as tm

    W = GIVEN["Omega"] if Omega is None else Omega
    h = tm.steady_state(_chain(tip_mass), W, loads=_loads(at=2 if tip_mass else 1))
    return complex(h.Y[-1]).real      # undamped: a real amplitude (in phase or opposite)


@cache
def _modes(n: int):
    from vibkit import mstmm as tm

    return tm.modes(_chain(), n=n)


def modal_sums(Omega=None, *, squared=True, omega_power=2, scaling="mass",
               cumulative=True) -> np.ndarray:
    """Partial modal sums of the tip amplitude (keywords build the typical slips)."""
    g = GIVEN
    W = g["Omega"] if Omega is None else Omega
    am = _modes(max(g["n_list"]))
    vecs = am.normalize("max") if scaling == "max" else am
    Yk = np.array([v.points[-1, 0] for v in vecs])
    terms = (Yk**2 if squared else Yk) * g["F"] / (am.omega**omega_power - W**2)
    s = np.cumsum(terms) if cumulative else terms
    return s[np.array(g["n_list"]) - 1]


def modal_errors() -> np.ndarray:
    return np.abs(modal_sums() - tip_amplitude()) / abs(tip_amplitude())


# --------------------------------------------------------------------------- slips
def _tip_mistakes():
    g = GIVEN
    E = _E()[1]
    m, W, F = g["m_tip"], g["Omega"], g["F"]

    def with_(r, c, v, *more):
        X = E.copy()
        X[r, c] = v
        for r2, c2, v2 in more:
            X[r2, c2] = v2
        return X

    return [
        (with_(3, 4, -F), "sign of the force: a force F along +Y makes the shear jump by "
                          "+F, so f = [0, 0, 0, F] (Q -> Q + F)"),
        (with_(3, 0, m * W), "the inertia force of Y e^(i Omega t) is m Omega^2 Y: square Omega"),
        (with_(3, 0, -m * W**2), "sign of the inertia term: Q_O = Q_I + m Omega^2 Y for a mass "
                                 "moving with Y e^(i Omega t)"),
        (with_(3, 4, 0.0), "the force is missing: its column f = [0, 0, 0, F] makes the "
                           "matrix extended; without it E_tip is only [[U_m, 0], [0, 1]]"),
        (with_(2, 4, F, (3, 4, 0.0)), "a force enters "
         "the shear Q (row 3), not the bending moment M (row 2)"),
    ]


def _no_mass(E_tip):
    X = E_tip.copy()
    X[3, 0] = 0.0
    return X


def _all_mistakes():
    E = _E()
    no_load = _E(F=0)
    return [
        (E[0] @ E[1], "wrong order: the state travels from the root to the tip, "
                      "E_all = E_tip @ E_beam (the first element stands rightmost)"),
        (no_load[1] @ no_load[0], "the load is missing: the extended matrix's last column "
                                  "carries the force"),
        (_no_mass(E[1]) @ E[0], "the tip mass is missing from E_tip: "
         "U_m has m Omega^2 in row 3, column 0"),
        (_E(F=-GIVEN["F"])[1] @ _E(F=-GIVEN["F"])[0], "sign of the force column: Q -> Q + F"),
    ]


def _Y_mistakes():
    g = GIVEN
    E = _E()
    E_all = E[1] @ E[0]
    Y = tip_amplitude()
    return [
        (-Y, "above the first natural frequency the tip moves against the force: Y < 0 "
             "(phase 180 deg); keep the sign"),
        (_tip(E_all, row=1), "that is the tip rotation Theta (row 1 of E_all); the deflection "
                             "Y is row 0"),
        (tip_amplitude(tip_mass=False), "the tip mass is missing: it is part of the chain "
                                        "(LumpedMass after the beam)"),
        (g["F"] * g["L"] ** 3 / (3 * g["EI"]), "F L^3 / 3EI is the static deflection "
                                                "(Omega = 0); the load oscillates at Omega"),
        (tip_amplitude(Omega=g["Omega"] / (2 * np.pi)), "Omega is in rad/s already; you "
                                                        "seem to have divided it by 2 pi"),
    ]


def _modal_mistakes():
    g = GIVEN
    return [
        (modal_sums(cumulative=False), "these are the single terms; the approximation with n "
                                       "modes is the SUM of the first n terms (np.cumsum)"),
        (modal_sums(squared=False), "the mode shape enters twice: once to project the force "
                                    "(<f, V^k> = F Y_k(tip)) and once to read the response at "
                                    "the tip, so Y_k(tip)^2"),
        (modal_sums(omega_power=1), "the modal equation is q'' + omega_k^2 q = f_k: "
                                    "denominator omega_k^2 - Omega^2"),
        (modal_sums(scaling="max"), "the modes must have unit modal mass (tm.modes scales them "
                                    "so); with another scaling divide each term by M_k"),
        (modal_sums(Omega=g["Omega"] / (2 * np.pi)), "Omega is in rad/s already; you seem "
                                                     "to have divided it by 2 pi"),
    ]


def _error_mistakes():
    Y = tip_amplitude()
    Yn = modal_sums()
    return [
        (np.abs(Yn - Y), "these are absolute errors [m]: divide by |Y_exact|"),
        (100 * modal_errors(), "give the relative error as a fraction, not in percent"),
        (np.abs(Yn - Y) / np.abs(Yn), "relative to the exact amplitude: |Y_n - Y| / |Y|, "
                                      "the extended-transfer-matrix value"),
    ]


PARTS = [
    Part(f"{EXERCISE}.E_tip", "extended transfer matrix E_tip of the tip mass with the force "
         "at Omega (5 x 5)", "array", expected=lambda: _E()[1], symbol="E_tip",
         mistakes=_tip_mistakes, elementwise=True, points=1.0,
         hints=("Start from np.eye(5): only row 3 (the shear Q) changes, in column 0 (the "
                "mass) and column 4 (the force).",),
         hint="E_tip = [[U_m, f], [0, 1]]: U_m passes Y, Theta, M and adds m Omega^2 Y to Q; "
              "f = [0, 0, 0, F]."),
    Part(f"{EXERCISE}.E_all", "extended transfer matrix E_all of the whole chain at Omega "
         "(5 x 5)", "array", expected=lambda: _E()[1] @ _E()[0], symbol="E_all",
         mistakes=_all_mistakes, elementwise=True, points=1.0,
         flagged=("vibkit.mstmm.Chain.extended_transfer_matrix",),
         hint="E_beam = the beam's extended matrix (no load on it): "
              "chain.extended_transfer_matrices(Omega, loads)[0]; E_all = E_tip @ E_beam."),
    Part(f"{EXERCISE}.Y_tip", "tip amplitude Y [m] from E_all (exact)", "scalar",
         expected=tip_amplitude, symbol="Y_tip", unit="m", mistakes=_Y_mistakes, points=2.0,
         flagged=("vibkit.mstmm.steady_state",),
         hints=("Cramer: with a, b, c = E[2, 2], E[2, 3], -E[2, 4] and d, e, f = E[3, 2], "
                "E[3, 3], -E[3, 4], M_0 = (c e - b f) / (a e - b d), Q_0 = (a f - c d) / "
                "(a e - b d).",),
         hint="z_0 = [0, 0, M_0, Q_0]: rows 2 and 3 of E_all @ [z_0; 1] vanish (free end); "
              "solve them for M_0, Q_0 and take row 0.",
         note="Exact (no modes, no truncation); tm.steady_state solves the same equations."),
    Part(f"{EXERCISE}.Y_modal", "modal approximation of the tip amplitude [m] with 1, 2, 3, "
         "4 modes", "array", expected=modal_sums, symbol="Y_modal", unit="m",
         mistakes=_modal_mistakes, elementwise=True, points=2.0,
         hints=("np.cumsum(terms) gives the sums of the first 1, 2, 3, 4 terms.",),
         hint="am = tm.modes(chain, n=4) (unit modal mass); Y_k = am[k].points[-1, 0]; "
              "Y_n = sum over the first n of Y_k^2 F / (omega_k^2 - Omega^2)."),
    Part(f"{EXERCISE}.modal_error", "relative error |Y_n - Y| / |Y| of the modal "
         "approximation with 1, 2, 3, 4 modes", "array", expected=modal_errors,
         symbol="modal_error", mistakes=_error_mistakes, elementwise=True, points=1.0,
         hint="np.abs(Y_modal - Y_tip) / abs(Y_tip).",
         note="The error falls fast: a left-out mode k adds about F Y_k^2 / omega_k^2 "
              "(its static share), and omega_k^2 grows like k^4 along a beam."),
]


_BETA1 = 1.875104068711961          # first root of cos(bL) cosh(bL) = -1 (cantilever)


def draw(pick):
    """A variant: EI 30-100 N m^2, rhoA 0.8-2 kg/m, L 0.8-1.4 m, tip mass 0.1-0.6 kg, F 1-5
    N; Omega (to 0.1 rad/s) 1.5-3.5 times the bare cantilever's first frequency (the tip
    mass lowers omega_1, so Omega lies above it)."""
    g = {"EI": pick(30.0, 100.0, 5.0), "rhoA": pick(0.8, 2.0, 0.1), "L": pick(0.8, 1.4, 0.05),
         "m_tip": pick(0.1, 0.6, 0.05), "F": pick(1.0, 5.0, 0.5), "n_list": (1, 2, 3, 4)}
    w1 = _BETA1**2 * float(np.sqrt(g["EI"] / (g["rhoA"] * g["L"] ** 4)))
    g["Omega"] = float(round(pick(1.5, 3.5, 0.05) * w1, 1))
    return g


def well_posed(g):
    """Omega 15 % above omega_1 and 30 % below omega_2; the modal errors fall with every mode
    added and stay 1e-7 above rounding (so the relative errors are well defined)."""
    w = _modes(max(g["n_list"])).omega
    if g["Omega"] < 1.15 * w[0] or g["Omega"] > w[1] / 1.3:
        return "Omega too close to a natural frequency"
    e = modal_errors()
    if np.any(np.diff(e) >= 0) or e[-1] < 1e-7:
        return "modal errors not decreasing clearly"
    return None
