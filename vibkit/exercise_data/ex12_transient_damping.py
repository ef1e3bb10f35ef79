"""Exercise 12: transient response by modal superposition with two of the chapter's damping
treatments (dropping the off-diagonal terms; damping as an external force), compared.

::

    |--k1,c1--[m1]--k2,c2--[m2]--k3--[m3]          clamped left, free right

Chain ``Spring(k1, c1), LumpedMass(m1), Spring(k2, c2), LumpedMass(m2), Spring(k3),
LumpedMass(m3)`` (longitudinal, elements 0..5; the masses are elements 1, 3, 5 with input
points 1, 3, 5).  Released at rest from ``X = x0`` at mass 3 (``initial={5: [x0]}``).

The dampers are not proportional to M and K, so the modal damping matrix
``C_kp = <C V^k, V^p> = sum_dampers c (Delta X^k)(Delta X^p)`` (``Delta X`` the damper's
stretch) is full.  Treatment 1 (``damping="diagonal"``) keeps its diagonal; treatment 4
(``damping="external"``) keeps all of it as a force from the previous step's velocities.

Parts: (a) ``C_kp`` of the unit-modal-mass modes (either sign of each mode accepted);
(b), (c) the displacement of mass 3 at the sample times with each treatment; (d) each
treatment's largest error over the time grid against the exact response; (e) what a ten
times finer grid does to the two errors.

Expected answers: :func:`vibkit.mstmm.transient_response`, :func:`vibkit.free_response`
(exact: complex modes); ``tests/test_exercises_new.py`` checks them against direct time
integration of the classic matrices (scipy DOP853).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
import numpy as np

from .parts import Part, close
from .variants import Given, cache, spread

EXERCISE = "ex12"
GIVEN = Given(EXERCISE, {"masses": (1.0, 1.5, 1.0),            # kg
                         "springs": (400.0, 300.0, 200.0),     # N/m
                         "dampers": (1.0, 4.0, 0.0),           # N s/m, parallel to the springs
                         "x0": 0.01,                           # m, mass 3 at t = 0
                         "T": 5.0, "nt": 2001,                 # s, samples of the time grid t
                         "t_samples": (1.0, 2.0, 3.0, 4.0, 5.0)})


def _chain(dampers=None):
    from vibkit import mstmm as tm

    g = GIVEN
    cs = g["dampers"] if dampers is None else dampers
    return tm.Chain([e for k, c, m in zip(g["springs"], cs, g["masses"])
                     for e in (tm.Spring(k=k, c=c), tm.LumpedMass(m=m))])


def time_grid(nt=None) -> np.ndarray:
    return np.linspace(0.0, GIVEN["T"], GIVEN["nt"] if nt is None else nt)


def _sample_index(t) -> np.ndarray:
    return np.array([int(np.argmin(np.abs(t - s))) for s in GIVEN["t_samples"]])


@cache
def _run(damping, nt=None, initial_element=5):
    """``(t, X at every point)`` over the grid: the treatment's response, or 'exact' (the
    classic chain's, at the masses' points 1, 3, 5)."""
    from vibkit import mstmm as tm

    g = GIVEN
    t = time_grid(nt) if nt != "samples" else np.array((0.0,) + tuple(g["t_samples"]))
    if damping == "exact":
        import vibkit as vk

        sys = vk.chain(list(g["masses"]), list(g["springs"]), dampers=list(g["dampers"]))
        x = vk.free_response(sys, t, [0.0, 0.0, g["x0"]]).x
        X = np.zeros((7, t.size))
        X[[1, 3, 5]] = x
        return t, X
    d = None if damping == "none" else damping
    r = tm.transient_response(_chain(), t, initial={initial_element: [g["x0"]]}, n_modes=3,
                              damping=d)
    return t, np.asarray(r.Y)


def _response(damping, nt=None, point=5, initial_element=5):
    """Mass displacement (point ``point``) over the grid."""
    t, X = _run(damping, nt, initial_element)
    return t, X[point]


def samples(damping, **kw) -> np.ndarray:
    t, y = _response(damping, **kw)
    if kw.get("nt") == "samples":
        return y[1:]
    return y[_sample_index(t)]


def errors(nt=None) -> np.ndarray:
    ref = _response("exact", nt)[1]
    return np.array([np.max(np.abs(_response(k, nt)[1] - ref)) for k in ("diagonal", "external")])


# --------------------------------------------------------------------------- part (a)
@cache
def _modes():
    from vibkit import mstmm as tm

    return tm.modes(_chain())


def _damping_matrix(*, stretch=True, scaling="mass") -> np.ndarray:
    """sum_dampers c dX^k dX^p over the modes (keywords build the typical slips)."""
    g = GIVEN
    am = _modes().normalize("max") if scaling == "max" else _modes()
    P = np.stack([v.points[:, 0] for v in am], axis=1)        # (points, modes)
    C = np.zeros((3, 3))
    for j, c in enumerate(g["dampers"]):
        i_in, i_out = 2 * j, 2 * j + 1                        # spring element 2j
        d = P[i_out] - P[i_in] if stretch else P[i_out]
        C += c * np.outer(d, d)
    return C


@dataclass(frozen=True, eq=False)
class ModalMatrixPart(Part):
    """A matrix of modal products: equal when it matches for some choice of mode signs
    (``D A D`` with ``D = diag(+-1)``), since a mode's sign is free."""

    def _close(self, a, e) -> bool:
        a, e = np.asarray(a), np.asarray(e)
        if a.shape != e.shape or a.ndim != 2 or a.shape[0] != a.shape[1]:
            return close(a, e, self.rtol)
        for signs in itertools.product((1.0, -1.0), repeat=a.shape[0] - 1):
            d = np.array((1.0,) + signs)
            if close(d[:, None] * a * d[None, :], e, self.rtol):
                return True
        return False


def _ckp_mistakes():
    C = _damping_matrix()
    return [
        (_damping_matrix(stretch=False), "a damper acts on its stretch: Delta X = X_O - X_I "
         "between its two points (the damper between m1 and m2 stretches by X_2 - X_1), not "
         "on the displacement of one mass"),
        (np.diag(np.diag(C)), "that is only the diagonal (what treatment 1 keeps); the modal "
                              "damping matrix of non-proportional dampers is full: give all "
                              "C_kp"),
        (_damping_matrix(scaling="max"), "use the unit-modal-mass modes (as tm.modes returns "
                                         "them): the modal equations q'' + C q' + Omega^2 q "
                                         "= f assume <M V^k, V^k> = 1"),
        (sum(GIVEN["dampers"]) * np.eye(3), "the dampers are not proportional to M: project "
         "them on the modes, C_kp = sum c Delta X^k Delta X^p"),
    ]


# --------------------------------------------------------------------------- parts (b), (c)
_EXACT = ("that is the exact response (complex modes); this part asks for the modal "
          "superposition with the given damping treatment, on the grid t")
_M2 = ("that is mass 2: results are indexed by connection point, and mass 3 is element 5, "
       "whose input point is 5: r.Y[5]")


def _diag_mistakes():
    return [
        (samples("none"), "undamped: pass damping='diagonal'"),
        (samples("external"), "that is treatment 4, damping='external'; this part asks for "
                              "damping='diagonal' (off-diagonal terms dropped)"),
        (samples("diagonal", point=3), _M2),
        (samples("diagonal", initial_element=3), "initial={3: [x0]} displaces mass 2 (element "
         "3); mass 3 is element 5: initial={5: [x0]}"),
        (samples("exact"), _EXACT),
    ]


def _ext_mistakes():
    return [
        (samples("external", nt="samples"), "computed on the sample times only: the external "
         "treatment is explicit (the damping force of the previous step is held over the "
         "step), so it needs the fine grid t; compute on t and read the samples"),
        (samples("diagonal"), "that is treatment 1, damping='diagonal'; this part asks for "
                              "damping='external'"),
        (samples("none"), "undamped: pass damping='external'"),
        (samples("external", point=3), _M2),
    ]


# --------------------------------------------------------------------------- part (d)
def _error_mistakes():
    e = errors()
    t = time_grid()
    idx = _sample_index(t)
    ref = _response("exact")[1]
    at_samples = np.array([np.max(np.abs(_response(k)[1][idx] - ref[idx]))
                           for k in ("diagonal", "external")])
    undamped = np.max(np.abs(_response("none")[1] - ref))
    return [
        (e[::-1], "swapped: the order is [diagonal, external]"),
        (at_samples, "the largest error over the whole grid t, not only at the five sample "
                     "times"),
        (lambda a: a.shape == (2,) and np.any(np.isclose(a, undamped, rtol=2e-3)),
         "that error belongs to the undamped response: compare each treatment's response "
         "with the exact damped one, vk.free_response(vk.chain(masses, springs, dampers=...))"),
        (e / GIVEN["x0"], "give the errors in metres (the largest |X - X_exact|), not "
                          "relative to x0"),
    ]


_WHICH = {
    "a": (False, "no: the diagonal treatment's error is a model error (the coupling dropped); "
                 "it does not depend on the time step"),
    "b": (True, "yes: the external force lags one step behind (first order), so its error "
                "falls about tenfold; dropping the coupling is a model error that no grid "
                "removes"),
    "c": (False, "no: it is the other way round; the diagonal treatment integrates each "
                 "modal equation exactly between samples, the external one is explicit"),
    "d": (False, "no: the external treatment's error falls with the step (first order)"),
}


PARTS = [
    ModalMatrixPart(f"{EXERCISE}.Ckp", "modal damping matrix C_kp = <C V^k, V^p> [1/s] of "
                    "the unit-modal-mass modes (3 x 3)", "array",
                    expected=_damping_matrix, symbol="Ckp", unit="1/s", mistakes=_ckp_mistakes,
                    points=2.0, flagged=("vibkit.mstmm.transient._modal_damping_matrix",),
                    hints=("The damper of spring element 2j stretches by P[2j + 1] - P[2j]; "
                           "the first one's input point is the wall (X = 0).",),
                    hint="am = tm.modes(chain); P[j] = X at point j of each mode; damper j sits "
                         "in spring element 2j between points 2j and 2j + 1: "
                         "C += c_j np.outer(P[2j+1] - P[2j], P[2j+1] - P[2j]).",
                    note="Full, not diagonal: these dampers couple the modal equations."),
    Part(f"{EXERCISE}.X_diag", "displacement X of mass 3 [m] at the sample times, "
         "damping='diagonal'", "array", expected=lambda: samples("diagonal"), symbol="X_diag",
         unit="m", mistakes=_diag_mistakes, points=1.0,
         hints=("Mass 3 is element 5 and sits at point 5: initial={5: [x0]}, r.Y[5][idx].",),
         hint="tm.transient_response(chain, t, initial={5: [x0]}, n_modes=3, "
              "damping='diagonal'); r.Y[5] at the sample times."),
    Part(f"{EXERCISE}.X_ext", "displacement X of mass 3 [m] at the sample times, "
         "damping='external'", "array", expected=lambda: samples("external"), symbol="X_ext",
         unit="m", mistakes=_ext_mistakes, points=1.0,
         hint="the same call with damping='external', on the fine grid t (this treatment "
              "is close to the exact response, but not equal to it: it lags one step)."),
    Part(f"{EXERCISE}.errors", "largest error max_t |X - X_exact| of mass 3 [m] over the "
         "grid: [diagonal, external]", "array", expected=errors, symbol="errors", unit="m",
         mistakes=_error_mistakes, elementwise=True, points=1.0,
         hint="X_exact = vk.free_response(vk.chain(masses, springs, dampers=dampers), t, "
              "[0, 0, x0]).x[2] (complex modes: exact); np.max(np.abs(X - X_exact)) for each."),
    Part(f"{EXERCISE}.finer", "with a ten times finer grid (a: both errors fall tenfold, "
         "b: only the external one does, c: only the diagonal one does, d: neither changes)",
         "choice", expected=lambda: "b", choices=_WHICH, points=1.0),
]


def draw(pick):
    """A variant: masses 0.8-2 kg, springs 150-500 N/m, dampers 0.5-2 and 2-6 N s/m in the
    first two springs (not proportional to M and K), x0 5-20 mm; the grid (c dt <= 0.015
    per mode: the external treatment in its first-order range) and the sample times fixed."""
    return {"masses": tuple(pick(0.8, 2.0, 0.1) for _ in range(3)),
            "springs": tuple(pick(150.0, 500.0, 10.0) for _ in range(3)),
            "dampers": (pick(0.5, 2.0, 0.1), pick(2.0, 6.0, 0.5), 0.0),
            "x0": pick(0.005, 0.02, 0.001), "T": 5.0, "nt": 2001,
            "t_samples": (1.0, 2.0, 3.0, 4.0, 5.0)}


def well_posed(g):
    """Frequencies 15 % apart; the coupling visible (the diagonal treatment's error at
    least three times the external one's), so part (e)'s answer shows in the numbers."""
    if spread(_modes().omega) < 0.15:
        return "two frequencies within 15 %"
    e = errors()
    if e[0] < 3 * e[1]:
        return "the coupling too weak to tell the treatments apart"
    return None
