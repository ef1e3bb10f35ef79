"""Exercise 01: mass and stiffness matrices of a spring-mass chain; coupling; energy.

Given system (fixed-free, springs left to right, k1 ties mass 1 to the wall)::

    |--k1--[m1]--k2--[m2]--k3--[m3]            (a)
    |--k1--[m1]--k2--[m2]--k3--[m3]--k4--|     (b) both ends fixed

Expected answers come from :func:`vibkit.chain` and :meth:`vibkit.System.potential_energy`.
"""

from __future__ import annotations


import numpy as np

from .parts import Part
from .variants import Given, cache, spread

EXERCISE = "ex01"
GIVEN = Given(EXERCISE, {
    "masses": (2.0, 1.0, 1.5),          # kg
    "springs": (1200.0, 800.0, 400.0),  # N/m, k1 (wall), k2, k3
    "k4": 600.0,                        # N/m, right wall spring of variant (b)
    "x": (0.01, 0.02, -0.01),           # m, displacement for the energy part
})


@cache
def _system():
    import vibkit as vk

    return vk.chain(GIVEN["masses"], GIVEN["springs"])


@cache
def _system_fixed():
    import vibkit as vk

    return vk.chain(GIVEN["masses"], (*GIVEN["springs"], GIVEN["k4"]), right="fixed")


def _k_mistakes():
    from vibkit.builders import chain_matrix

    k1, k2, k3 = GIVEN["springs"]
    K = _system().K
    own = np.diag([k1, k2, k3]) + np.diag([-k2, -k3], 1) + np.diag([-k2, -k3], -1)
    return [
        (chain_matrix([0.0, k2, k3], 3),
         f"your K[0, 0] = {k2:g} N/m is k2 alone; remember the wall spring k1 also acts on mass 1: "
         "K[0, 0] = k1 + k2"),
        (own, "each diagonal entry K[i, i] must hold every spring attached to mass i: "
              "K[i, i] = k_i + k_(i+1) for the inner masses (you have only k_i)"),
        (lambda a: a.shape == (3, 3) and a[2, 2] > k3 * (1 + 1e-3)
         and np.allclose(np.where(np.eye(3) * [0, 0, 1] > 0, K, a), K, rtol=1e-3),
         "mass 3 is at the free end: only k3 acts on it, so K[2, 2] = k3 (there is no fourth spring)"),
        (lambda a: a.shape == (3, 3) and np.allclose(np.diag(a), np.diag(K))
         and np.allclose([a[0, 1], a[1, 0]], -k1, rtol=1e-3),
         "the diagonal is right, but the spring between masses 1 and 2 is k2, so K[0, 1] = K[1, 0] = -k2 "
         "(k1 ties mass 1 to the wall)"),
        (np.diag(np.diag(K)),
         "the off-diagonal entries are missing: a spring between masses i and i+1 couples them, "
         "K[i, i+1] = K[i+1, i] = -k_(i+1)"),
    ]


def _k4_mistakes():
    return [
        (_system().K, "this is the fixed-free K: with both ends fixed there are n + 1 = 4 springs, "
                      "and k4 also acts on mass 3 (K[2, 2] = k3 + k4)"),
    ]


def _m_mistakes():
    m = np.asarray(GIVEN["masses"])
    return [
        (np.diag(m[::-1]), "the masses are in reverse order: M[0, 0] belongs to coordinate x1 (mass m1)"),
        (lambda a: a.shape == (3, 3) and np.allclose(np.diag(a), m) and np.any(a - np.diag(m)),
         "the diagonal is right, but with the absolute displacements x_i as coordinates the kinetic "
         "energy is sum(m_i xdot_i^2)/2, so M has no off-diagonal entries"),
    ]


def _energy_mistakes():
    x = np.asarray(GIVEN["x"])
    k = np.asarray(GIVEN["springs"])
    return [
        (0.5 * float(np.sum(k * x**2)),
         "you used sum(k_i x_i^2)/2, but spring i stretches by x_i - x_(i-1) (x_0 = 0 at the wall): "
         "use V = x^T K x / 2"),
        (float(x @ _system().K @ x), "this is x^T K x; the potential energy is half of it"),
    ]


PARTS = [
    Part(f"{EXERCISE}.M", "mass matrix M [kg] of chain (a)", "array",
         expected=lambda: _system().M, symbol="M", unit="kg", mistakes=_m_mistakes,
         hint="M is diagonal: M[i, i] = m_(i+1).",
         flagged=("vibkit.chain",)),
    Part(f"{EXERCISE}.K", "stiffness matrix K [N/m] of chain (a)", "array",
         expected=lambda: _system().K, symbol="K", unit="N/m", mistakes=_k_mistakes,
         hint="Free-body diagram of mass i: springs k_i (left) and k_(i+1) (right) act on it; "
              "K[i, i] is their sum and K[i, i+1] = -k_(i+1).",
         note="K is symmetric and tridiagonal; its last entry is k3 alone (free end).",
         flagged=("vibkit.chain", "vibkit.builders.chain_matrix")),
    Part(f"{EXERCISE}.K_fixed", "stiffness matrix K [N/m] of chain (b), both ends fixed", "array",
         expected=lambda: _system_fixed().K, symbol="K_fixed", unit="N/m", mistakes=_k4_mistakes,
         hint="Only K[2, 2] changes with respect to chain (a).",
         flagged=("vibkit.chain", "vibkit.builders.chain_matrix")),
    Part(f"{EXERCISE}.coupling", "coupling of chain (a)", "flags",
         expected=lambda: {"static": _coupling().static, "inertia": _coupling().inertia},
         flags={"static": {True: "K has non-zero off-diagonal entries, so the equations are "
                                 "statically (elastically) coupled",
                           False: "K is diagonal, so there is no static coupling"},
                "inertia": {True: "M has non-zero off-diagonal entries: inertia coupling",
                            False: "M is diagonal (absolute displacements as coordinates), so "
                                   "there is no inertia (mass) coupling"}},
         note="Statically coupled only: each equation involves the neighbours' displacements, "
              "so the equations must be solved together.",
         flagged=("vibkit.coupling",)),
    Part(f"{EXERCISE}.V", "potential energy V [J] at the given x", "scalar",
         expected=lambda: float(_system().potential_energy(GIVEN["x"])), symbol="V", unit="J",
         mistakes=_energy_mistakes, hint="V = x^T K x / 2 with x in metres.",
         flagged=("vibkit.System.potential_energy",)),
]


@cache
def _coupling():
    import vibkit as vk

    return vk.coupling(_system())


def draw(pick):
    """A variant: masses 0.5-3 kg, springs 200-2000 N/m, k4 200-1000 N/m, |x_i| 5-30 mm."""
    return {"masses": tuple(pick(0.5, 3.0, 0.1) for _ in range(3)),
            "springs": tuple(pick(200.0, 2000.0, 50.0) for _ in range(3)),
            "k4": pick(200.0, 1000.0, 50.0),
            "x": tuple(pick(5.0, 30.0, 1.0) * pick.choice((-1e-3, 1e-3)) for _ in range(3))}


def well_posed(g):
    """Masses and springs 15 % apart (reversed masses, k1 for k2, ... stay recognisable), and
    the spring stretches 15 % apart (sum k_i x_i^2 / 2 stays far from x^T K x / 2)."""
    if spread(g["masses"]) < 0.15:
        return "two masses within 15 %"
    if spread((*g["springs"], g["k4"])) < 0.15:
        return "two springs within 15 %"
    if spread(np.diff(np.concatenate([[0.0], g["x"]]))) < 0.15:
        return "two spring stretches within 15 %"
    return None
