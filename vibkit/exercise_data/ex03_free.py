"""Exercise 03: free vibration of the lecture's 3-DOF chain from initial conditions.

Same chain as exercise 02 (k1 = k2 = k3 = k, m1 = m2 = m3 = m).  With first-component-1
modes X_i the free response is (the convention of :func:`vibkit.modal_constants`)::

    x(t) = sum_i A_i X_i cos(omega_i t - phi_i),    A_i >= 0,  -pi < phi_i <= pi

so x(0) = sum_i A_i cos(phi_i) X_i and v(0) = sum_i A_i omega_i sin(phi_i) X_i.

(a) the lecture's case x(0) = (x10, 0, 0), v(0) = 0: textbook A = (0.1076, 0.5431, 0.3493) x10,
phi = 0.  (b) x(0) = (x10, 0, x30) with x30 < 0 and v(0) = (0, 0, v30): there the first
coefficient c_1 = A_1 cos(phi_1) is negative, so phi_1 lies in the second quadrant and
arctan(s/c) (instead of arctan2(s, c)) is caught.  (c) x at time t1 for case (b).

Expected answers: :func:`vibkit.modal_constants` on the first-normalised modes of
:func:`vibkit.models.three_dof_chain`; (c) from :func:`vibkit.free_response`.
"""

from __future__ import annotations


import numpy as np

from .parts import Part, close
from .variants import Given, cache

EXERCISE = "ex03"
GIVEN = Given(EXERCISE, {"m": 10.0, "k": 4000.0,        # kg, N/m (as exercise 02)
                         "x10": 0.01,                   # m, initial displacement of mass 1 (both cases)
                         "x30": -0.01,                  # m, initial displacement of mass 3 in case (b)
                         "v30": 0.2,                    # m/s, initial velocity of mass 3 in case (b)
                         "t1": 0.25})                    # s


@cache
def _system():
    import vibkit as vk

    return vk.models.three_dof_chain(GIVEN["m"], GIVEN["k"])


@cache
def _modes(normalize: str = "first"):
    import vibkit as vk

    return vk.modes(_system(), normalize=normalize)


def _x0(case: str = "a"):
    return np.array([GIVEN["x10"], 0.0, 0.0 if case == "a" else GIVEN["x30"]])


def _v0(case: str):
    return np.zeros(3) if case == "a" else np.array([0.0, 0.0, GIVEN["v30"]])


@cache
def _amp_phase(case: str, normalize: str = "first"):
    """(A, phi) of x = sum A_i X_i cos(omega_i t - phi_i), A >= 0, phi in (-pi, pi]."""
    import vibkit as vk

    c = vk.modal_constants(_modes(normalize), _x0(case), _v0(case))
    return np.array(c.A), np.array(c.phi)


def _amp_no_omega() -> np.ndarray:
    """Case (b) amplitudes with the velocity coefficients not divided by omega (a mistake)."""
    import vibkit as vk

    m = _modes("first")
    return np.hypot(vk.expand(m, _x0("b")), vk.expand(m, _v0("b")))


def _cs(case: str = "b"):
    """c_i = A_i cos(phi_i) [m] and s_i = A_i sin(phi_i) [m] (first-normalised modes)."""
    import vibkit as vk

    m = _modes("first")
    return vk.expand(m, _x0(case)), vk.expand(m, _v0(case)) / m.omega


def _phi_arctan(case: str = "b"):
    """The quadrant slip phi_i = arctan(s_i / c_i) (wrong by pi where c_i < 0)."""
    c, s = _cs(case)
    return np.arctan(s / c)


def _negative_c(case: str = "b") -> str:
    c, _s = _cs(case)
    return ", ".join(str(i + 1) for i in np.flatnonzero(c < 0))


def _arctan_hint(case: str = "b") -> str:
    return (f"np.arctan(s / c) loses the quadrant: for mode(s) {_negative_c(case)} c_i = A_i cos(phi_i) "
            "is negative, so phi_i lies in the second or third quadrant and arctan is off by pi "
            "there; use np.arctan2(s, c) (s_i = A_i sin(phi_i) first, then c_i), which keeps A_i >= 0")


_NEG_A_HINT = ("A >= 0; put the sign into phi: -|A| cos(omega t - phi) = |A| cos(omega t - (phi + pi)), "
               "so hand in |A_i| and add pi to phi_i (np.hypot(c, s) and np.arctan2(s, c) do this for you)")


def _amp_mistakes(case: str):
    """Amplitude slips shared by cases (a) and (b): signed amplitudes."""
    A, _ = _amp_phase(case)
    return [(lambda a: a.shape == A.shape and bool(np.any(a < 0)) and close(np.abs(a), A, 2e-3),
             _NEG_A_HINT),
            (lambda a: a.shape == A.shape and bool(np.any(a < 0)) and not close(np.abs(a), A, 2e-3),
             _NEG_A_HINT + "; |A| does not match either, so check c = X^-1 x(0) and s too")]


def _x_t1(case: str = "b") -> np.ndarray:
    import vibkit as vk

    r = vk.free_response(_system(), np.array([0.0, GIVEN["t1"]]), _x0(case), _v0(case))
    return np.array(r.x[:, -1])


def _x_wrong(t: float, *, freq=None, phase_sign: float = 1.0, phi=None):
    """Typical wrong evaluations of the modal sum (for the mistake list)."""
    m = _modes("first")
    A, phi_b = _amp_phase("b")
    phi = phi_b if phi is None else phi
    w = m.omega if freq is None else freq
    return m.shapes @ (A * np.cos(w * t - phase_sign * phi))


def _a_mistakes():
    A, _ = _amp_phase("a")
    A_mass, _ = _amp_phase("a", "mass")
    return [
        (A / GIVEN["x10"], f"these are A_i / x10 (the textbook's numbers); multiply by x10 = "
                           f"{GIVEN['x10']:g} m"),
        (A_mass, "these amplitudes belong to mass-normalised modes; the exercise uses modes with "
                 "first component 1 (A_i depends on how X_i is scaled)"),
        (np.linalg.solve(_modes("first").shapes.T, _x0("a")),
         "you solved X^T A = x(0); the initial condition is x(0) = X A, i.e. sum_i X_i A_i "
         "(modes are the columns of X)"),
    ] + _amp_mistakes("a")


def _a_b_mistakes():
    return [
        (_amp_phase("a")[0], "these are the amplitudes of case (a); case (b) starts from "
                             "x(0) = (x10, 0, x30) and adds the velocity term (d_i / omega_i)^2 "
                             "under the root"),
        (_amp_no_omega(), "the velocity term must be divided by omega_i: "
                          "A_i = sqrt(c_i^2 + (d_i / omega_i)^2)"),
        (_amp_phase("b", "mass")[0], "these amplitudes belong to mass-normalised modes (vk.modes' "
                                     "default); the exercise uses the modes X with first component 1 "
                                     "(A_i scales inversely with X_i)"),
    ] + _amp_mistakes("b")


def _phi_mistakes(case: str):
    _A, phi = _amp_phase(case)
    if case == "a":
        return [(np.full(3, np.pi / 2), "phi = pi/2 belongs to x = A sin(omega t + phi); this exercise "
                                        "uses x = A cos(omega t - phi), so zero initial velocity gives "
                                        "phi = 0")]
    return [
        (-phi, "the phases have the wrong sign for this exercise's convention x = A cos(omega t - phi): "
               "then v(0) = A omega sin(phi), so phi_i = arctan2(d_i / omega_i, c_i)"),
        (np.rad2deg(phi), "the phases must be in radians; you seem to have given degrees"),
        (_phi_arctan("b"), _arctan_hint("b")),
    ] + _phi_mass_mistakes()


def _phi_mass_mistakes():
    """Phases of vk.modes' mass-normalised modes: a column with the opposite sign to the
    first-normalised one (negative first component) moves its phase by pi."""
    _A, phi = _amp_phase("b")
    _A, phi_mass = _amp_phase("b", "mass")
    flipped = np.flatnonzero(_modes("mass").shapes[0] < 0)
    if flipped.size == 0:
        return []
    modes = ", ".join(str(i + 1) for i in flipped)
    return [(phi_mass, f"these phases belong to mass-normalised modes (vk.modes' default), whose "
                       f"mode(s) {modes} point the other way (first component < 0): flipping the sign "
                       "of X_i moves phi_i by pi; use the modes X with first component 1")]


def _x_mistakes():
    t = GIVEN["t1"]
    m = _modes("first")
    return [
        (_x_wrong(t, freq=m.f_hz), "you used f in hertz inside the cosine; the argument is omega t "
                                   "with omega in rad/s"),
        (_x_wrong(t, phase_sign=-1.0), "the phases enter with the wrong sign: x = X A cos(omega t - phi)"),
        (_x_t1("a"), "this is case (a), without x30 and the initial velocity v30; use the "
                     "amplitudes and phases of case (b)"),
        (_x_wrong(t, phi=_phi_arctan("b")), "your phases lose the quadrant (np.arctan instead of "
                                            "np.arctan2): check phi_b first"),
    ]


PARTS = [
    Part(f"{EXERCISE}.A", "amplitudes A_i [m] for case (a)", "array",
         expected=lambda: _amp_phase("a")[0], symbol="A", unit="m", mistakes=_a_mistakes,
         hint="Write x(0) = sum_i A_i cos(phi_i) X_i and v(0) = sum_i A_i omega_i sin(phi_i) X_i "
              "and solve; with v(0) = 0 all phi_i = 0 and X A = x(0).",
         note="A_1 + A_2 + A_3 = x10 because every mode has first component 1; the lecture's "
              "A = (0.1076, 0.5431, 0.3493) x10.",
         flagged=("vibkit.modal_constants",)),
    Part(f"{EXERCISE}.phi", "phase angles phi_i [rad] for case (a)", "array",
         expected=lambda: _amp_phase("a")[1], symbol="phi", unit="rad", periodic=True,
         mistakes=lambda: _phi_mistakes("a"),
         hint="With zero initial velocity sin(phi_i) = 0; with A_i >= 0, phi_i = 0.",
         flagged=("vibkit.modal_constants",)),
    Part(f"{EXERCISE}.A_b", "amplitudes A_i [m] for case (b)", "array",
         expected=lambda: _amp_phase("b")[0], symbol="A_b", unit="m",
         mistakes=_a_b_mistakes,
         hint="A_i = sqrt(c_i^2 + (d_i / omega_i)^2) with c = X^-1 x(0) and d = X^-1 v(0).",
         flagged=("vibkit.modal_constants",)),
    Part(f"{EXERCISE}.phi_b", "phase angles phi_i [rad] for case (b)", "array",
         expected=lambda: _amp_phase("b")[1], symbol="phi_b", unit="rad", periodic=True,
         mistakes=lambda: _phi_mistakes("b"),
         hint="phi_i = arctan2(d_i / omega_i, c_i) keeps A_i >= 0 and picks the right quadrant.",
         flagged=("vibkit.modal_constants",)),
    Part(f"{EXERCISE}.x_t1", "displacements x(t1) [m] for case (b)", "array",
         expected=_x_t1, symbol="x_t1", unit="m", mistakes=_x_mistakes,
         hint="x(t1) = X @ (A * cos(omega * t1 - phi)) with the first-normalised X.",
         flagged=("vibkit.free_response", "vibkit.modal_constants")),
]


def draw(pick):
    """A variant: m and k as exercise 02, x10 and |x30| 5-20 mm, v30 0.05-0.4 m/s, t1 0.1-0.5 s."""
    return {"m": pick(2.0, 20.0, 0.5), "k": pick(1000.0, 9000.0, 100.0),
            "x10": pick(5.0, 20.0, 1.0) * 1e-3, "x30": -pick(5.0, 20.0, 1.0) * 1e-3,
            "v30": pick(0.05, 0.4, 0.01), "t1": pick(0.1, 0.5, 0.01)}


def well_posed(g):
    """Case (b) keeps a mode with c_i < 0 (the arctan slip is caught) and every amplitude above
    5 % of the largest (each phase is well defined)."""
    c, _s = _cs("b")
    A, _phi = _amp_phase("b")
    if not np.any(c < -0.05 * np.max(A)):
        return "no mode of case (b) with a clearly negative c_i"
    if np.min(A) < 0.05 * np.max(A):
        return "an amplitude of case (b) below 5 % of the largest"
    return None
