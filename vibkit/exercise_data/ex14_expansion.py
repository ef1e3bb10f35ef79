"""Exercise 14: the expansion theorem for a restrained chain: coefficients and truncation error.

::

    |--k1--[m1]--k2--[m2]--k3--[m3]--k4--[m4]--k5--[m5]--> P

A fixed-free chain of five unequal masses.  Two vectors are expanded in the modes X_r
(first component 1): the static deflection x_s = K^-1 F under a tip force P, and the
displacement x_t of the tip mass alone (the others at rest).  Expansion theorem::

    x = sum_r c_r X_r,   c_r = X_r^T M x / (X_r^T M X_r),

and the error of keeping the lowest k modes, measured in the M-norm ||u||_M = sqrt(u^T M u),
e_k = ||x - x_k||_M / ||x||_M = sqrt(sum_{r > k} c_r^2 M_r / sum_r c_r^2 M_r) (Parseval).
For the static deflection c_r = X_r^T F / (omega_r^2 M_r): the 1/omega_r^2 factor makes it
converge much faster than the tip displacement.

Expected answers: :func:`vibkit.expand` and :func:`vibkit.modal.truncated_expansion` on
:func:`vibkit.modes` of :func:`vibkit.chain`; the tests compare them with mpmath at 50 digits.
"""

from __future__ import annotations

import numpy as np

from .parts import Part, close
from .variants import Given, cache, mistakes_apart, spread

EXERCISE = "ex14"
GIVEN = Given(EXERCISE, {
    "masses": (3.0, 2.0, 2.0, 1.0, 1.0),                  # kg
    "springs": (4000.0, 3000.0, 3000.0, 2000.0, 1000.0),  # N/m, k1 to the wall
    "P": 100.0,                                           # N, static tip force (x_s)
    "d": 0.01,                                            # m, tip displacement (x_t)
    "tol": 0.10})                                         # accepted truncation error e_k


@cache
def _system():
    import vibkit as vk

    return vk.chain(list(GIVEN["masses"]), list(GIVEN["springs"]))


@cache
def _modes(normalize: str = "first"):
    import vibkit as vk

    return vk.modes(_system(), normalize=normalize)


def _n() -> int:
    return len(GIVEN["masses"])


def _x(which: str) -> np.ndarray:
    """x_s = K^-1 F (tip force P) or x_t (tip displaced by d, the rest at rest)."""
    e = np.zeros(_n())
    e[-1] = 1.0
    if which == "t":
        return GIVEN["d"] * e
    import vibkit as vk

    return vk.flexibility_matrix(_system()) @ (GIVEN["P"] * e)


def _coefficients(which: str = "s", normalize: str = "first") -> np.ndarray:
    import vibkit as vk

    return np.array(vk.expand(_modes(normalize), _x(which)))


@cache
def _errors(which: str) -> np.ndarray:
    from ..modal import truncated_expansion

    return np.array([truncated_expansion(_modes(), _x(which), k).error for k in range(1, _n() + 1)])


def _errors_with(which: str, norm) -> np.ndarray:
    """Truncation errors with another norm (for the mistake list)."""
    x, X, c = _x(which), np.array(_modes().shapes), _coefficients(which)
    return np.array([norm(x - X[:, :k] @ c[:k]) / norm(x) for k in range(1, _n() + 1)])


def _parseval_without_mass(which: str) -> np.ndarray:
    c2 = _coefficients(which) ** 2
    return np.sqrt(np.array([c2[k:].sum() for k in range(1, _n() + 1)]) / c2.sum())


def _needed(errors) -> int:
    """Smallest k with e_k < tol (e_n = 0, so one exists)."""
    return int(np.flatnonzero(np.asarray(errors) < GIVEN["tol"])[0] + 1)


def _n_needed() -> np.ndarray:
    return np.array([_needed(_errors("s")), _needed(_errors("t"))], float)


def _c_mistakes():
    X = np.array(_modes().shapes)
    M = _system().M
    x = _x("s")
    return [
        (X.T @ M @ x, "you did not divide by the modal mass: c_r = X_r^T M x / (X_r^T M X_r) (the "
                      "modes here have first component 1, not unit modal mass)"),
        ((X.T @ x) / np.sum(X * X, axis=0), "you projected with the ordinary dot product; the modes "
                                            "are orthogonal with respect to M, so c_r = X_r^T M x / "
                                            "(X_r^T M X_r)"),
        (np.linalg.solve(X.T, x), "you solved X^T c = x; the expansion is x = X c (modes are the "
                                  "columns of X)"),
        # either sign of each mass-normalised mode (vk.modes' convention or a solver's)
        (lambda a: a.shape == (_n(),) and close(np.abs(a), np.abs(_coefficients("s", "mass")), 2e-3),
         "these coefficients belong to mass-normalised modes; the exercise uses the modes with "
         "first component 1 (c_r scales inversely with X_r)"),
    ]


def _x2_mistakes():
    X, c = np.array(_modes().shapes), _coefficients("s")
    M = _system().M
    x = _x("s")
    Xm = np.array(_modes("mass").shapes)
    return [
        (X[:, -2:] @ c[-2:], "these are the two highest modes; truncation keeps the lowest ones, "
                             "r = 1 and 2 (columns 0 and 1)"),
        (c[1] * X[:, 1], "that is mode 2 alone; the two-mode approximation is c_1 X_1 + c_2 X_2"),
        (X[:, :2] @ (X[:, :2].T @ M @ x), "the first-normalised modes do not have unit modal mass: "
                                          "use x_2 = sum_r c_r X_r with c_r = X_r^T M x / M_r "
                                          "(or the mass-normalised modes)"),
        (Xm[:, :2] @ (Xm[:, :2].T @ x), "you left out M: with mass-normalised modes x_2 = "
                                        "X_2 (X_2^T M x)"),
    ]


def _err_mistakes(which: str):
    M = _system().M
    e = _errors(which)
    out = [
        (_errors_with(which, np.linalg.norm), "that is the error in the ordinary (Euclidean) norm; "
                                              "the exercise measures it in the M-norm "
                                              "||u||_M = sqrt(u^T M u)"),
        (e**2, "these are e_k^2 (the fraction of ||x||_M^2, i.e. of the 'mass-weighted energy'); "
               "take the square root"),
        (_errors_with(which, lambda u: float(np.sqrt(u @ M @ u))) * np.sqrt(_x(which) @ M @ _x(which)),
         "these are the absolute errors ||x - x_k||_M; divide by ||x||_M"),
        (_parseval_without_mass(which), "Parseval needs the modal masses: e_k^2 = sum_{r > k} c_r^2 "
                                        "M_r / sum_r c_r^2 M_r with M_r = X_r^T M X_r"),
    ]
    if which == "t":
        out.append((_errors("s"), "these are the errors of the static deflection x_s; expand the "
                                  "tip displacement x_t"))
    return out


def _needed_mistakes():
    right = _n_needed()
    cands = [
        (right - 1, "off by one: k counts the modes kept (e_1 keeps one mode), so the answer is "
                    "the position of the first e_k < tol in e plus 1"),
        (right[::-1], "the two numbers are swapped: first the static deflection x_s, then x_t"),
        (np.array([_needed(_errors_with(w, np.linalg.norm)) for w in "st"], float),
         "with the Euclidean norm; the errors e_k are measured in the M-norm"),
        (np.array([_needed(_errors(w) ** 2) for w in "st"], float),
         "you compared e_k^2 with tol; compare e_k itself"),
    ]
    return [(w, h) for w, h in cands if not np.array_equal(w, right)]


_WHY = {
    "a": (True, "c_r = X_r^T M x_s / M_r = X_r^T F / (omega_r^2 M_r) because K x_s = F and "
                "K X_r = omega_r^2 M X_r: the static deflection's coefficients carry a factor "
                "1/omega_r^2, so the high modes contribute little; x_t has no such factor."),
    "b": (False, "both vectors are expanded in the same modes, whose modal masses do not favour "
                 "either vector; the difference lies in the coefficients"),
    "c": (False, "x_t is not closer to a single mode: it is a localised displacement, which "
                 "every mode shares (its coefficients hardly decay)"),
    "d": (False, "both expansions are exact with all five modes (e_5 = 0); what differs is how "
                 "fast e_k falls before that"),
}

PARTS = [
    Part(f"{EXERCISE}.c", "coefficients c_r [m] of x_s in the modes with first component 1",
         "array", expected=_coefficients, symbol="c", unit="m", mistakes=_c_mistakes,
         hint="c_r = X_r^T M x_s / (X_r^T M X_r), or solve X c = x_s.",
         note="x_s = X c exactly; the coefficients fall off quickly with r.",
         flagged=("vibkit.expand",)),
    Part(f"{EXERCISE}.x_2", "the two-mode approximation x_2 [m] of x_s", "array",
         expected=lambda: np.array(_modes().shapes[:, :2]) @ _coefficients()[:2], symbol="x_2",
         unit="m", mistakes=_x2_mistakes,
         hint="x_2 = c_1 X_1 + c_2 X_2, the lowest two modes.",
         flagged=("vibkit.truncated_expansion", "vibkit.modal.truncated_expansion")),
    Part(f"{EXERCISE}.err_s", "truncation errors e_k of x_s for k = 1 ... 5 (M-norm, relative)",
         "array", expected=lambda: _errors("s"), symbol="err_s", mistakes=lambda: _err_mistakes("s"),
         hint="e_k = ||x - x_k||_M / ||x||_M with ||u||_M = sqrt(u^T M u) and x_k the sum of the "
              "lowest k terms.", hints=("Parseval: e_k^2 = sum_{r > k} c_r^2 M_r / sum_r c_r^2 M_r.",),
         flagged=("vibkit.truncated_expansion", "vibkit.modal.truncated_expansion")),
    Part(f"{EXERCISE}.err_t", "truncation errors e_k of x_t for k = 1 ... 5 (M-norm, relative)",
         "array", expected=lambda: _errors("t"), symbol="err_t", mistakes=lambda: _err_mistakes("t"),
         hint="Same as err_s, for the tip displacement x_t.",
         flagged=("vibkit.truncated_expansion", "vibkit.modal.truncated_expansion")),
    Part(f"{EXERCISE}.n_needed", "the fewest modes with e_k < tol, for x_s and for x_t", "array",
         expected=_n_needed, symbol="n_needed", mistakes=_needed_mistakes, generic=False,
         hint="n_needed = [k_s, k_t], the smallest k with e_k < tol for each vector."),
    Part(f"{EXERCISE}.why", "why the static deflection needs fewer modes", "choice",
         expected=lambda: "a", choices=_WHY),
]


def draw(pick):
    """A variant: masses 0.5-4 kg, springs 500-5000 N/m, P 50-200 N, d 5-20 mm (tol fixed)."""
    return {"masses": tuple(pick(0.5, 4.0, 0.25) for _ in range(5)),
            "springs": tuple(pick(500.0, 5000.0, 100.0) for _ in range(5)),
            "P": pick(50.0, 200.0, 10.0), "d": pick(0.005, 0.02, 0.001), "tol": 0.10}


def well_posed(g):
    """Frequencies 5 % apart, every truncation error at least 10 % from tol (the count of
    modes needed is clear-cut), and every catalogued mistake 12x the tolerance away (so the
    masses are unequal enough for the M inner product to matter)."""
    if spread(_modes().omega) < 0.05:
        return "two frequencies within 5 %"
    for which in "st":
        e = _errors(which)[:-1]
        if np.min(np.abs(e / g["tol"] - 1)) < 0.10:
            return f"a truncation error of x_{which} within 10 % of tol"
    return mistakes_apart(PARTS, factor=12.0)
