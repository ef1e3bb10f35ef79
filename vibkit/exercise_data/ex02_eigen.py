"""Exercise 02: the 3-DOF eigenvalue problem of the lecture (k1 = k2 = k3 = k, m1 = m2 = m3 = m).

::

    |--k--[m]--k--[m]--k--[m]

Exact answer (roots of lambda^3 - 5 lambda^2 + 6 lambda - 1 = 0, lambda = m omega^2 / k):
omega = (0.44504, 1.24698, 1.80194) sqrt(k/m); modes with first component 1:
(1, 1.80194, 2.24698), (1, 0.44504, -0.80194), (1, -1.24698, 0.55496).
Expected answers come from :func:`vibkit.modes` of :func:`vibkit.models.three_dof_chain`; the
tests compare them with the closed form.
"""

from __future__ import annotations


import numpy as np

from .parts import Part
from .variants import Given, cache

EXERCISE = "ex02"
GIVEN = Given(EXERCISE, {"m": 10.0, "k": 4000.0})   # kg, N/m  ->  sqrt(k/m) = 20 rad/s


@cache
def _system():
    import vibkit as vk

    return vk.models.three_dof_chain(GIVEN["m"], GIVEN["k"])


@cache
def _modes(normalize: str = "mass"):
    import vibkit as vk

    return vk.modes(_system(), normalize=normalize)


def _scale() -> float:
    return float(np.sqrt(GIVEN["k"] / GIVEN["m"]))


def _omega_mistakes():
    w = _modes().omega
    return [
        (w / _scale(), "these are omega / sqrt(k/m), the dimensionless numbers of the textbook; "
                       f"multiply by sqrt(k/m) = {_scale():g} rad/s"),
        (w**2 / _scale()**2, "these are omega^2 m / k; multiply by k/m and take the square root"),
    ]


def _shape_mistakes():
    X = np.array(_modes("first").shapes)
    return [(X / X[-1, :], "you normalised the last component to 1; the exercise asks for "
                                    "the first component (x1) to be 1")]


def _mass_shape_mistakes():
    X1 = np.array(_modes("first").shapes)
    M = _system().M
    mm = np.einsum("ir,ij,jr->r", X1, M, X1)
    return [(X1 / mm, "you divided each column by X_r^T M X_r; divide by its square root, "
                      "sqrt(X_r^T M X_r), so that the modal mass becomes 1")]


def _xtkx_mistakes():
    w = _modes().omega
    return [(np.diag(w), "X^T K X of mass-normalised modes is diag(omega^2), not diag(omega)"),
            (np.eye(3), "X^T M X is the identity; X^T K X is diag(omega^2)")]


PARTS = [
    Part(f"{EXERCISE}.omega", "natural frequencies omega [rad/s], ascending", "frequencies",
         expected=lambda: _modes().omega, symbol="omega", unit="rad/s", mistakes=_omega_mistakes,
         points=2.0,
         hint="Solve det(K - omega^2 M) = 0 for omega^2 (e.g. scipy.linalg.eigh(K, M)), then take "
              "square roots.",
         note="omega_1 is the fundamental frequency; all three are distinct. The lecture's values: "
              "omega = 0.44504, 1.24698, 1.80194 sqrt(k/m) (exact roots to 5-6 digits; tables "
              "that round differently, e.g. 1.8025, are within the 0.2 % tolerance).",
         flagged=("vibkit.modes",)),
    Part(f"{EXERCISE}.X_first", "modal matrix X (modes as columns, first component 1)", "modes",
         expected=lambda: _modes("first").shapes, symbol="X", normalization="first",
         mass=lambda: _system().M, mistakes=_shape_mistakes,
         hint="For each omega_r solve (K - omega_r^2 M) X = 0 with X[0] = 1.",
         flagged=("vibkit.modes",)),
    Part(f"{EXERCISE}.X_mass", "mass-orthonormal modal matrix (X^T M X = I)", "modes",
         expected=lambda: _modes("mass").shapes, symbol="X", normalization="mass",
         mass=lambda: _system().M, mistakes=_mass_shape_mistakes,
         hint="Divide each column of the first-normalised X by sqrt(X_r^T M X_r).",
         note="Each column may be multiplied by -1 and stay mass-orthonormal; both signs are accepted.",
         flagged=("vibkit.modes",)),
    Part(f"{EXERCISE}.XtKX", "generalised stiffness matrix X^T K X [1/s^2] of the mass-orthonormal modes",
         "array", expected=lambda: np.diag(_modes().omega**2), symbol="XtKX", unit="1/s^2",
         mistakes=_xtkx_mistakes, rtol=2e-3,
         hint="Compute X.T @ K @ X with the mass-orthonormal X; the off-diagonal entries vanish.",
         flagged=("vibkit.modes", "vibkit.orthogonality")),
]


def draw(pick):
    """A variant: m 2-20 kg, k 1000-9000 N/m (the frequencies stay 0.445, 1.247, 1.802 sqrt(k/m))."""
    return {"m": pick(2.0, 20.0, 0.5), "k": pick(1000.0, 9000.0, 100.0)}
