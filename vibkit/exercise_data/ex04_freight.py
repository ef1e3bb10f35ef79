"""Exercise 04: three freight cars coupled by two springs (an unrestrained system).

::

    [m1]--k1--[m2]--k2--[m3]          (no wall: free at both ends)

Patel's MDOF lecture notes, m1 = m2 = m3 = m, k1 = k2 = k: omega = 0, sqrt(k/m), sqrt(3k/m); rigid-body
mode (1, 1, 1).  Expected answers come from :func:`vibkit.models.freight_cars_example`,
:func:`vibkit.modes` and :func:`vibkit.expand`.
"""

from __future__ import annotations


import numpy as np

from .parts import Part, parallel
from .variants import Given, cache

EXERCISE = "ex04"
GIVEN = Given(EXERCISE, {"m": 4000.0,       # kg, each car
                         "k": 1.0e5,        # N/m, each coupling spring
                         "v1": 1.5})         # m/s, initial velocity of car 1 (the others at rest, x(0) = 0)


@cache
def _system():
    import vibkit as vk

    return vk.models.freight_cars_example(GIVEN["m"], GIVEN["k"])


@cache
def _modes(normalize: str = "mass"):
    import vibkit as vk

    return vk.modes(_system(), normalize=normalize)


def _v0():
    return np.array([GIVEN["v1"], 0.0, 0.0])


def _drift() -> float:
    """Velocity beta of the rigid-body motion alpha + beta t (first-normalised rigid mode)."""
    import vibkit as vk

    m = _modes("first")
    return float(vk.expand(m, _v0())[0])


def _k_mistakes():
    import vibkit as vk

    m, k = GIVEN["m"], GIVEN["k"]
    return [
        (vk.chain([m] * 3, [k] * 3).K, "you tied car 1 to a wall: freight cars are not attached to "
                                       "anything, only the 2 coupling springs act (K[0, 0] = k1)"),
        (vk.chain([m] * 3, [k] * 4, right="fixed").K,
         "there are no walls: the 3 cars have only 2 springs, one per gap, so K[0, 0] = k1 and "
         "K[2, 2] = k2"),
    ]


PARTS = [
    Part(f"{EXERCISE}.K", "stiffness matrix K [N/m] of the three cars", "array",
         expected=lambda: _system().K, symbol="K", unit="N/m", mistakes=_k_mistakes,
         hint="Spring k1 stretches by x2 - x1, spring k2 by x3 - x2; V = k1 (x2 - x1)^2 / 2 + "
              "k2 (x3 - x2)^2 / 2 and K = d2V / dx dx.",
         note="Every row of K sums to zero, so K (1, 1, 1) = 0: K is singular.",
         flagged=("vibkit.freight_cars", "vibkit.models.freight_cars_example")),
    Part(f"{EXERCISE}.omega", "natural frequencies omega [rad/s], ascending", "frequencies",
         expected=lambda: _modes().omega, symbol="omega", unit="rad/s",
         hint="Expand det(K - omega^2 M) = 0: it factors as omega^2 (k - m omega^2)(3k - m omega^2) "
              "for equal cars.",
         note="omega_1 = 0 is the rigid-body (zero) mode: the train rolls away without vibrating.",
         flagged=("vibkit.modes",)),
    Part(f"{EXERCISE}.rigid", "shape of the rigid-body mode (any non-zero scaling)", "modes",
         expected=lambda: _modes("first").shapes[:, 0], symbol="x_rigid",
         mistakes=lambda: [(lambda a: any(parallel(a, _modes("first").shapes[:, r])
                                          for r in (1, 2)),
                            "this is an elastic mode (omega > 0); the rigid-body mode stretches no "
                            "spring, so every car moves by the same amount")],
         hint="Solve K x = 0: every spring must keep its length.",
         flagged=("vibkit.modes",)),
    Part(f"{EXERCISE}.why_D", "why D = K^-1 M cannot be used here", "choice",
         expected=lambda: "b",
         choices={"a": (False, "M = diag(m1, m2, m3) is positive definite and invertible; the "
                               "trouble is elsewhere"),
                  "b": (True, "K x = 0 has the non-zero solution x = (1, 1, 1): det K = 0, K^-1 "
                              "does not exist, and lambda = 1/omega^2 would be infinite for the "
                              "rigid-body mode. Solve K X = omega^2 M X instead (vk.modes)."),
                  "c": (False, "the three frequencies 0, sqrt(k/m), sqrt(3k/m) are distinct; "
                               "repeated frequencies do not prevent inverting K anyway"),
                  "d": (False, "D is not symmetric, but its eigenvalues are still real (D is "
                               "similar to a symmetric matrix); that is not what fails")}),
    Part(f"{EXERCISE}.drift", "velocity beta [m/s] of the rigid-body motion alpha + beta t", "scalar",
         expected=_drift, symbol="beta", unit="m/s",
         mistakes=lambda: [(GIVEN["v1"], "that is the initial velocity of car 1 alone; the rigid-body "
                                         "mode carries the momentum of the whole train"),
                           (GIVEN["m"] * GIVEN["v1"], "that is the momentum [kg m/s]; divide by the "
                                                      "total mass to get a velocity")],
         hint="Expansion theorem: beta = X_1^T M v(0) / (X_1^T M X_1) with X_1 = (1, 1, 1).",
         note="beta is the velocity of the centre of mass: total momentum / total mass.",
         flagged=("vibkit.expand", "vibkit.modal_constants")),
]


def draw(pick):
    """A variant: m 1000-8000 kg per car, k 2e4-2e5 N/m per spring, v1 0.5-3 m/s."""
    return {"m": pick(1000.0, 8000.0, 100.0), "k": pick(2.0e4, 2.0e5, 1.0e3),
            "v1": pick(0.5, 3.0, 0.1)}
