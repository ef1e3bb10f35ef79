"""Exercise 15: the damped rigid bar: Lagrange's equations with a Rayleigh dissipation function.

::

        y_A (end A)          G (centre of gravity)               y_B (end B)
        |<------ l1 ------->|<---------- l2 ---------->|
        A ==================G========================== B    bar: mass m, J_G about G
        |                                              |
      k1 c1                                          k2 c2
        |                                              |
      /////                                          /////

The bar of exercise 06 (bounce y and pitch theta) with a viscous damper beside each spring.
The dampers enter Lagrange's equations through the Rayleigh dissipation function

    R = c1 (y' - l1 theta')^2 / 2 + c2 (y' + l2 theta')^2 / 2,    C_ij = d2R / dq'_i dq'_j,

which at G has the pattern of K with c for k.  With c1 / k1 != c2 / k2 the damping is not
proportional (C is no combination alpha M + beta K): the undamped modes do not decouple it,
and the free vibration follows from the quadratic eigenproblem (s^2 M + s C + K) psi = 0,
s_r = -zeta_r omega_r + i omega_r sqrt(1 - zeta_r^2).

Expected answers: :func:`vibkit.models.rigid_bar` (with c1, c2) and
:func:`vibkit.complex_modes`; the tests re-derive C with sympy's Hessian of R and the roots
s from the quartic det(s^2 M + s C + K) = 0 (np.roots).
"""

from __future__ import annotations

import numpy as np

from .parts import Part, close
from .variants import Given, cache, mistakes_apart, spread

EXERCISE = "ex15"
GIVEN = Given(EXERCISE, {"m": 1000.0,    # kg
                         "J": 810.0,     # kg m^2, about G
                         "l1": 1.0,      # m, G to end A (spring k1, damper c1)
                         "l2": 1.5,      # m, G to end B (spring k2, damper c2)
                         "k1": 18000.0,  # N/m
                         "k2": 22000.0,  # N/m
                         "c1": 3000.0,   # N s/m
                         "c2": 600.0})   # N s/m


@cache
def _system(coords: str = "cg"):
    import vibkit as vk

    return vk.models.rigid_bar(**dict(GIVEN), coordinates=coords)


def _C(coords: str = "cg") -> np.ndarray:
    return np.array(_system(coords).C)


@cache
def _roots():
    """(s, s of the proportional approximation, undamped omega): the roots with Im s > 0,
    in ascending Im s."""
    import vibkit as vk

    s = np.array(vk.complex_modes(_system()).s)
    s = s[s.imag > 0]
    s = s[np.argsort(s.imag)]
    m = vk.modes(_system())
    X = np.array(m.shapes)
    c = np.diag(X.T @ _C() @ X)                     # modal damping, off-diagonal terms dropped
    w = np.array(m.omega)
    prop = -c / 2 + 1j * np.sqrt((w**2 - c**2 / 4).astype(complex))   # complex if overdamped
    return s, prop, w


def _zeta(s) -> np.ndarray:
    return -s.real / np.abs(s)


def _c_cg_mistakes():
    g = GIVEN
    C = _C()
    return [
        (C * np.array([[1, -1], [-1, 1]]), "sign of the coupling term: damper 1 at A moves with "
                                           "y' - l1 theta', damper 2 at B with y' + l2 theta', so "
                                           "C[0, 1] = c2 l2 - c1 l1"),
        (np.diag(np.diag(C)), "C is not diagonal here: c2 l2 - c1 l1 couples y' and theta' (it "
                              "would vanish only if c1 l1 = c2 l2)"),
        (np.array([[C[0, 0], C[0, 1]], [C[1, 0], g["c1"] * g["l1"] + g["c2"] * g["l2"]]]),
         "C[1, 1] = c1 l1^2 + c2 l2^2: the damper force c l theta' acts with the lever arm l"),
        (2 * C, "R = (1/2) sum c v^2 and C_ij = d2R / dq'_i dq'_j; without the 1/2 in R every "
                "entry doubles"),
        (np.array(_system().K), "that is the stiffness matrix K; C comes from R with the damper "
                                "coefficients c1, c2 in place of k1, k2"),
    ]


def _c_end_mistakes():
    g = GIVEN
    c1, c2, l1, l2 = g["c1"], g["c2"], g["l1"], g["l2"]
    Tq = np.array([[1.0, l1], [0.0, 1.0]])          # (y, theta) = Tq (y1, theta)
    return [
        (_C("cg"), "this is C at G; with y1 at end A, damper 1 moves with y1' and damper 2 "
                   "with y1' + (l1 + l2) theta'"),
        (np.array([[c1 + c2, c2 * l2], [c2 * l2, c2 * l2**2]]),
         "damper 2 sits l1 + l2 from end A: it moves with y1' + (l1 + l2) theta'"),
        (Tq @ _C("cg") @ Tq.T, "the coordinate change is (y, theta) = T (y1, theta) with "
                               "T = [[1, l1], [0, 1]]; then C_end = T^T C_cg T, not T C_cg T^T"),
    ]


def _s_mistakes():
    s, prop, w = _roots()
    return [
        (prop, "these are the roots of the proportional approximation (the off-diagonal terms "
               "of X^T C X dropped); the damping here is not proportional, so solve the coupled "
               "problem (s^2 M + s C + K) psi = 0, e.g. the eigenvalues of the state matrix "
               "[[0, I], [-M^-1 K, -M^-1 C]]"),
        (np.conj(s), "these are the roots with negative imaginary part; the exercise asks for "
                     "the two with Im s > 0 (the others are their conjugates)"),
        (-np.conj(s), "Re s > 0 would grow without bound: the state matrix is "
                      "[[0, I], [-M^-1 K, -M^-1 C]], with -M^-1 C (damping removes energy)"),
        (1j * w, "these are i omega_r of the undamped bar; the dampers shift the roots into the "
                 "left half-plane, s = -zeta omega + i omega sqrt(1 - zeta^2)"),
        (s[::-1], "sort the two roots by ascending imaginary part (the bounce-like mode first)"),
        (lambda a: a.shape == (4,) and close(np.sort_complex(a[a.imag > 0]), s, 2e-3),
         "hand in only the two roots with positive imaginary part, in ascending Im s; the "
         "other two are their complex conjugates"),
    ]


def _zeta_mistakes():
    s, prop, w = _roots()
    z = _zeta(s)
    return [
        (_zeta(prop), "these are the damping ratios of the proportional approximation "
                      "(diag(X^T C X) / (2 omega_r)); take zeta_r = -Re s_r / |s_r| of the "
                      "coupled roots"),
        (-s.real / s.imag, "-Re s / Im s = zeta / sqrt(1 - zeta^2); the damping ratio is "
                           "-Re s / |s|"),
        (100 * z, "the damping ratios are fractions, not percent"),
        (-s.real / w, "|s_r| (not the undamped omega_r) is the natural frequency of the coupled "
                      "damped mode: zeta_r = -Re s_r / |s_r|"),
    ]


_WHY = {
    "a": (False, "C is symmetric (every matrix from a dissipation function is), but so is any "
                 "non-proportional damping matrix; symmetry says nothing about decoupling"),
    "b": (False, "C has the pattern of K, but with c1, c2 in place of k1, k2: it is a multiple "
                 "of K only if c1 / k1 = c2 / k2"),
    "c": (True, "two dampers give C = alpha M + beta K only if c_i = beta k_i + a_i with a mass-"
                "proportional part a_i that two end dampers can produce only when J = m l1 l2; "
                "for this bar (J != m l1 l2) that leaves c1 / k1 = c2 / k2, and the ratios "
                "differ: X^T C X has off-diagonal terms, the undamped modes stay coupled."),
    "d": (False, "a diagonal M does not decide it; what matters is whether X^T C X is diagonal "
                 "for the undamped modes X"),
}

PARTS = [
    Part(f"{EXERCISE}.C_cg", "damping matrix C [N s/m, N s, N s m] in coordinates (y, theta) at G",
         "array", expected=_C, symbol="C_cg", mistakes=_c_cg_mistakes,
         hint="R = c1 (y' - l1 theta')^2 / 2 + c2 (y' + l2 theta')^2 / 2 and C_ij = d2R / dq'_i dq'_j.",
         hints=("With vibkit.symbolic: M, C, K = vs.lagrange(T, V, [y, theta], R).",),
         flagged=("vibkit.models.rigid_bar",)),
    Part(f"{EXERCISE}.C_end", "damping matrix C in coordinates (y1, theta) at end A", "array",
         expected=lambda: _C("end"), symbol="C_end", mistakes=_c_end_mistakes,
         hint="Damper 1 moves with y1', damper 2 with y1' + (l1 + l2) theta'.",
         flagged=("vibkit.models.rigid_bar",)),
    Part(f"{EXERCISE}.why", "why the undamped modes do not decouple this damping", "choice",
         expected=lambda: "c", choices=_WHY),
    Part(f"{EXERCISE}.s", "the two roots s_r [1/s] of det(s^2 M + s C + K) = 0 with Im s > 0, "
         "ascending Im s", "array", expected=lambda: _roots()[0], symbol="s", unit="1/s",
         complex_ok=True, mistakes=_s_mistakes,
         hint="The eigenvalues of the state matrix A = [[0, I], [-M^-1 K, -M^-1 C]] are the four "
              "roots; keep those with Im s > 0 and sort them by Im s.",
         note="Re s < 0: both modes decay; Im s is the damped frequency omega_d.",
         flagged=("vibkit.complex_modes", "vibkit.damping_ratios")),
    Part(f"{EXERCISE}.zeta", "damping ratios zeta_r of the two modes (same order as s)", "array",
         expected=lambda: _zeta(_roots()[0]), symbol="zeta", mistakes=_zeta_mistakes,
         hint="s_r = -zeta_r omega_r + i omega_r sqrt(1 - zeta_r^2), so zeta_r = -Re s_r / |s_r|.",
         flagged=("vibkit.complex_modes", "vibkit.damping_ratios")),
]


def draw(pick):
    """A variant near the car model: m 800-1400 kg, radius of gyration 0.75-0.9 m, l1 0.8-1.1 m,
    l2 1.35-1.8 m, springs 12-30 kN/m, a stiff damper at A (1500-4000 N s/m) and a soft one
    at B (300-1000 N s/m); well_posed keeps the damping clearly non-proportional."""
    m = pick(800.0, 1400.0, 50.0)
    return {"m": m, "J": round(m * pick(0.75, 0.90, 0.01) ** 2, 6),
            "l1": pick(0.8, 1.1, 0.05), "l2": pick(1.35, 1.8, 0.05),
            "k1": pick(12000.0, 30000.0, 500.0), "k2": pick(12000.0, 30000.0, 500.0),
            "c1": pick(1500.0, 4000.0, 100.0), "c2": pick(300.0, 1000.0, 50.0)}


def well_posed(g):
    """Coupled at G in K and C (|k2 l2 - k1 l1|, |c2 l2 - c1 l1| >= 15 % of the larger term);
    m and J, l1 and l2, J and m l1 l2, and the two frequencies 15 % apart; both modes
    underdamped (zeta < 0.7); clearly non-proportional (the proportional approximation of s
    off by >= 3 % of |s|, c1/k1 and c2/k2 30 % apart); every catalogued mistake 12x the
    tolerance away."""
    for a, b in ((g["k1"] * g["l1"], g["k2"] * g["l2"]), (g["c1"] * g["l1"], g["c2"] * g["l2"])):
        if abs(a - b) < 0.15 * max(a, b):
            return "k1 l1 and k2 l2, or c1 l1 and c2 l2, within 15 %"
    if spread((g["m"], g["J"])) < 0.15 or spread((g["l1"], g["l2"])) < 0.15:
        return "m and J, or l1 and l2, within 15 %"
    if spread((g["J"], g["m"] * g["l1"] * g["l2"])) < 0.15:
        return "J within 15 % of m l1 l2 (mass-proportional damping by the end dampers possible)"
    if spread((g["c1"] / g["k1"], g["c2"] / g["k2"])) < 0.3:
        return "c1/k1 and c2/k2 within 30 % (nearly proportional)"
    s, prop, w = _roots()
    if s.size != 2 or spread(w) < 0.15 or np.max(_zeta(s)) > 0.7:
        return "an overdamped or strongly damped mode, or two frequencies within 15 %"
    if np.max(np.abs(prop - s)) < 0.03 * np.max(np.abs(s)):
        return "the proportional approximation within 3 %"
    return mistakes_apart(PARTS, factor=12.0)
