"""Exercise 05: forced harmonic response of the 3-DOF chain, direct and modal; damping.

Chain of exercise 02 (k1 = k2 = k3 = k, m1 = m2 = m3 = m) with a force F0 cos(Omega t) on
mass 3::

    |--k--[m]--k--[m]--k--[m]--> F0 cos(Omega t)

Steady state x(t) = Re(X e^(i Omega t)) with (K - Omega^2 M + i Omega C) X = F.  Modal form
with mass-orthonormal modes: X = sum_r X_r X_r^T F / (omega_r^2 - Omega^2) (undamped).
Expected answers: :func:`vibkit.harmonic_response` of :func:`vibkit.models.three_dof_chain`
(damped with :func:`vibkit.rayleigh`); the one-mode answer from :func:`vibkit.modes`.
"""

from __future__ import annotations


import numpy as np

from .parts import Part
from .variants import Given, cache

EXERCISE = "ex05"
GIVEN = Given(EXERCISE, {"m": 10.0, "k": 4000.0,       # kg, N/m (as exercise 02)
                         "F0": 50.0,                   # N, on mass 3
                         "Omega": 15.0,                # rad/s, forcing frequency of parts (a) and (b)
                         "alpha": 0.5, "beta": 1e-4})   # Rayleigh damping C = alpha M + beta K [1/s, s]


@cache
def _system():
    import vibkit as vk

    return vk.models.three_dof_chain(GIVEN["m"], GIVEN["k"])


@cache
def _damped():
    import vibkit as vk

    return vk.rayleigh(_system(), GIVEN["alpha"], GIVEN["beta"])


@cache
def _modes(normalize: str = "mass"):
    import vibkit as vk

    return vk.modes(_system(), normalize=normalize)


def _force(at: int = 2):
    F = np.zeros(3)
    F[at] = GIVEN["F0"]
    return F


def _solve(M, K, C, Omega, F):
    return np.linalg.solve(K - Omega**2 * M + 1j * Omega * C, F)


def _x_undamped(Omega=None, F=None, *, square=True):
    s = _system()
    W = GIVEN["Omega"] if Omega is None else Omega
    Z = s.K - (W**2 if square else W) * s.M
    return np.linalg.solve(Z, _force() if F is None else F)


def _x_one_mode(normalize: str = "mass"):
    m = _modes(normalize)
    X1 = m.shapes[:, 0]
    return X1 * (X1 @ _force()) / (m.omega[0] ** 2 - GIVEN["Omega"] ** 2)


def _omega1() -> float:
    return float(_modes().omega[0])


def _x_expected() -> np.ndarray:
    import vibkit as vk

    return np.real(vk.harmonic_response(_system(), _force(), GIVEN["Omega"]))


def _x_damped(*, swap=False, no_omega=False):
    """Complex amplitudes at Omega = omega_1 (or two typical slips: alpha and beta swapped in
    C, or the damping term written i C instead of i Omega C)."""
    import vibkit as vk

    if not (swap or no_omega):
        return vk.harmonic_response(_damped(), _force(), _omega1())
    s = _damped()
    if swap:
        C = GIVEN["alpha"] * s.K + GIVEN["beta"] * s.M
        return _solve(s.M, s.K, C, _omega1(), _force())
    return np.linalg.solve(s.K - _omega1() ** 2 * s.M + 1j * s.C, _force())


def _damped_mistakes():
    X = _x_damped()
    return [
        (_x_damped(swap=True), "Rayleigh damping is C = alpha M + beta K; you swapped alpha and beta"),
        (_x_damped(no_omega=True), "the damping term is i Omega C (x = X e^(i Omega t) gives "
                                   "C x' = i Omega C X e^(i Omega t)); you left out Omega"),
        (np.abs(X), "these are the magnitudes |X_i| only; hand in the complex amplitudes X (they "
                    "carry the phase too: x_i(t) = |X_i| cos(Omega t + angle(X_i)))"),
        (np.real(X), "this is Re(X) only; hand in the complex amplitudes X (keep the imaginary "
                     "part, which dominates at resonance)"),
    ]


def _x_mistakes():
    s = _system()
    W = GIVEN["Omega"]
    return [
        (_x_undamped(square=False), "the inertia term is -Omega^2 M (x = X cos(Omega t) gives "
                                    "x'' = -Omega^2 x); you used Omega instead of Omega^2"),
        (np.linalg.solve(s.K + W**2 * s.M, _force()),
         "sign of the inertia term: (K - Omega^2 M) X = F, not K + Omega^2 M"),
        (_x_undamped(2 * np.pi * W), "Omega is already in rad/s: do not multiply it by 2 pi"),
        (_x_undamped(W / (2 * np.pi)), f"you used Omega in hertz (Omega / 2 pi = {W / (2 * np.pi):.4g}); "
                                       f"the inertia term is -Omega^2 M with Omega = {W:g} rad/s as given"),
        (np.linalg.solve(s.K, _force()), "this is the static deflection K^-1 F (Omega = 0); include "
                                         "the inertia term -Omega^2 M"),
        (_x_undamped(F=_force(0)), "the force acts on mass 3 (F = (0, 0, F0)), not on mass 1"),
    ]


def _one_mode_mistakes():
    return [
        (_x_one_mode("first"), "with modes that are not mass-normalised divide by the modal mass too: "
                               "X ~ X_1 X_1^T F / (M_1 (omega_1^2 - Omega^2))"),
        (_x_undamped(), "this is the exact response with all three modes; keep only mode 1"),
    ]


PARTS = [
    Part(f"{EXERCISE}.X", "undamped steady-state amplitudes X [m] at Omega", "array",
         expected=_x_expected, symbol="X", unit="m", mistakes=_x_mistakes,
         hint="Solve (K - Omega^2 M) X = F with F = (0, 0, F0).",
         note="Omega is above omega_1: the dominant first mode responds in anti-phase, and here all "
              "three masses move against the force (X_i < 0).",
         flagged=("vibkit.harmonic_response", "vibkit.frf")),
    Part(f"{EXERCISE}.X_1mode", "one-mode approximation of X [m] (mode 1 only)", "array",
         expected=_x_one_mode, symbol="X_1mode", unit="m", mistakes=_one_mode_mistakes,
         hint="Use the mass-orthonormal mode X_1: X ~ X_1 (X_1^T F) / (omega_1^2 - Omega^2).",
         flagged=("vibkit.harmonic_response", "vibkit.frf")),
    Part(f"{EXERCISE}.X_damped", "complex amplitudes X [m] at Omega = omega_1 with Rayleigh damping",
         "array", expected=_x_damped, symbol="X_damped", unit="m", complex_ok=True,
         mistakes=_damped_mistakes,
         hint="Solve (K - Omega^2 M + i Omega C) X = F with C = alpha M + beta K and Omega = omega_1.",
         note="At resonance only damping limits the amplitude, and the response lags the force by "
              "about 90 degrees (X is nearly imaginary).",
         flagged=("vibkit.harmonic_response", "vibkit.frf")),
]


def draw(pick):
    """A variant: m and k as exercise 02, F0 10-100 N, Omega 0.6-0.9 sqrt(k/m) (between omega_1
    and omega_2, rounded to 0.1 rad/s), alpha 0.1-1 1/s, beta 0.5e-4-3e-4 s."""
    m, k = pick(2.0, 20.0, 0.5), pick(1000.0, 9000.0, 100.0)
    return {"m": m, "k": k, "F0": pick(10.0, 100.0, 5.0),
            "Omega": round(pick(0.6, 0.9, 0.01) * float(np.sqrt(k / m)), 1),
            "alpha": pick(0.1, 1.0, 0.05), "beta": pick(0.5, 3.0, 0.1) * 1e-4}


def well_posed(g):
    """Omega at least 15 % from omega_1 and omega_2, and every mass moving against the force
    (the note of part X says so)."""
    w = _modes().omega
    if min(abs(g["Omega"] / w[0] - 1), abs(g["Omega"] / w[1] - 1)) < 0.15:
        return "Omega within 15 % of a natural frequency"
    if not np.all(_x_expected() < 0):
        return "a mass moving with the force"
    return None
