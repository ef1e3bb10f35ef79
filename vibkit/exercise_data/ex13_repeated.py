"""Exercise 13: a repeated natural frequency: a hub carrying three absorbers tuned alike.

::

            [m1]    [m2]    [m3]          absorbers, each tuned to k_i / m_i = omega_a^2
             |k1     |k2     |k3
          ===+=======+=======+===  [m0]   hub
                     |k0
                   /////

Vertical motion, coordinates x = (x0, x1, x2, x3) (hub, absorbers 1-3).  With the hub at
rest (x0 = 0) each absorber vibrates at omega_a; the hub then stays at rest whenever the
absorber forces on it cancel, sum_i k_i x_i = 0.  That is a two-dimensional eigenspace of
omega_a^2: a repeated eigenvalue (multiplicity 2), whose mode shapes are not unique.  The
two other modes move all absorbers alike (x1 = x2 = x3), a 2-DOF problem of the hub and the
total absorber mass.  With the given data omega^2 = 200, 400, 400, 1200 rad^2/s^2.

Any M-orthonormal basis Y of the eigenspace is a right answer to part Y: it is checked by
projection (Y^T M Y = I and P Y = Y with the M-orthogonal projector P onto the eigenspace),
never by comparing vectors.  Expected answers: :func:`vibkit.modes` (its repeated cluster,
``Modes.clusters``) of the given system; the tests compare them with the closed form.
"""

from __future__ import annotations

import numpy as np

from .parts import Part, close
from .variants import Given, cache, spread

EXERCISE = "ex13"
GIVEN = Given(EXERCISE, {"m0": 10.0,                    # kg, hub
                         "k0": 6000.0,                  # N/m, hub mount
                         "m": (2.0, 3.0, 5.0),          # kg, absorbers 1-3
                         "k": (800.0, 1200.0, 2000.0),  # N/m, absorber springs (k_i/m_i = 400/s^2)
                         "x0": (0.0, 0.01, 0.0, 0.0)})  # m, initial displacement of the last part

_RTOL = 2e-3    # answers typed from 4-digit printouts pass (Y^T M Y off by ~4e-4 then)


def _matrices(*, hub_coupling: bool = True, to_hub: bool = True):
    """(M, K); the keywords build the typical wrong stiffness matrices."""
    m, k = np.array(GIVEN["m"]), np.array(GIVEN["k"])
    M = np.diag(np.r_[GIVEN["m0"], m])
    K = np.diag(np.r_[GIVEN["k0"] + (k.sum() if hub_coupling else 0.0), k])
    if to_hub:
        K[0, 1:] = K[1:, 0] = -k
    return M, K


@cache
def _modes():
    import vibkit as vk

    return vk.modes(vk.System(*_matrices()))


def _cluster() -> np.ndarray:
    """Indices of the repeated pair (vibkit's cluster: equal within the eigensolver's rounding)."""
    (g,) = _modes().clusters
    return np.asarray(g)


def _basis() -> np.ndarray:
    """vibkit's M-orthonormal basis of the repeated eigenvalue's eigenspace, shape (4, 2)."""
    return np.array(_modes().shapes[:, _cluster()])


def _omega_a() -> float:
    return float(_modes().omega[_cluster()[0]])


def _mass() -> np.ndarray:
    return _matrices()[0]


def _projector() -> np.ndarray:
    """P = E E^T M: the M-orthogonal projector onto the eigenspace (E M-orthonormal)."""
    E = _basis()
    return E @ E.T @ _mass()


def _mnorm(v) -> np.ndarray:
    """sqrt(v^T M v) of each column."""
    v = np.asarray(v, float).reshape(_mass().shape[0], -1)
    return np.sqrt(np.abs(np.einsum("ir,ij,jr->r", v, _mass(), v)))


def _directions(Y) -> np.ndarray:
    """Each column divided by its largest |entry| (zero columns stay zero): the decisions
    about directions then hold for answers of any size (no overflow or underflow)."""
    Y = np.asarray(Y, float).reshape(_mass().shape[0], -1)
    big = np.max(np.abs(Y), axis=0)
    return Y / np.where(big > 0, big, 1.0)


def _in_space(Y) -> np.ndarray:
    """Per column: lies in the eigenspace (M-norm of (I - P) y within _RTOL of that of y)."""
    U = _directions(Y)
    n = _mnorm(U)
    return (n > 0) & (_mnorm(U - _projector() @ U) <= _RTOL * np.where(n > 0, n, 1.0))


def _gram(Y, W=None) -> np.ndarray:
    return Y.T @ (_mass() if W is None else W) @ Y


def _orthonormal(Y, W=None) -> bool:
    return close(_gram(Y, W), np.eye(Y.shape[1]), _RTOL)


class SubspacePart(Part):
    """A part whose answer is any M-orthonormal basis of an eigenspace (columns).

    Correct when the shape matches, Y^T M Y = I and every column lies in the eigenspace
    (checked with the projector); no column is compared with vibkit's own basis.
    """

    def _equal(self, a, e) -> bool:
        with np.errstate(over="ignore", invalid="ignore"):   # huge entries: just not a basis
            return (a.shape == np.shape(e) and bool(np.all(_in_space(a)))
                    and _orthonormal(a))


def _classify(a) -> str:
    """Which of the recognised slips a (4, 2)-ish answer is (mutually exclusive keys)."""
    with np.errstate(over="ignore", invalid="ignore"):     # huge entries: no recognised slip
        return _classify_finite(a)


def _classify_finite(a) -> str:
    if a.shape == (2, 4):
        return "rows" if bool(np.all(_in_space(a.T))) and _orthonormal(a.T) else ""
    if a.shape == (4,):
        return "one" if bool(_in_space(a)[0]) else "one_outside"
    if a.shape != (4, 2):
        return ""
    if not np.all(np.any(a != 0, axis=0)):
        return "zero"
    U = _directions(a)
    n = _mnorm(U)
    inside = _in_space(a)
    if not np.all(inside):
        X = np.array(_modes().shapes)           # unit modal mass
        others = [r for r in range(4) if r not in set(_cluster().tolist())]
        for c in np.flatnonzero(~inside):
            if any(abs(U[:, c] @ _mass() @ X[:, r]) >= (1 - _RTOL) * n[c] for r in others):
                return "other"
        return "outside"
    Gu = _gram(U)
    cos = abs(Gu[0, 1]) / np.sqrt(Gu[0, 0] * Gu[1, 1])
    G = _gram(a)
    if cos >= 1 - _RTOL:
        return "parallel"
    if _orthonormal(a):
        return "right"
    if _orthonormal(a, np.eye(4)):
        return "euclid"
    unit = close(np.diag(G), np.ones(2), _RTOL)
    if cos <= _RTOL:
        return "scale"          # M-orthogonal, wrong modal masses
    return "not_orth" if unit else "neither"


_Y_HINTS = {
    "rows": "the basis vectors go in columns (Y[:, 0] and Y[:, 1]); yours are in rows: use Y.T",
    "one": "that is one mode of the repeated frequency; its eigenspace is two-dimensional: hand "
           "in two independent M-orthonormal vectors as the columns of a (4, 2) array",
    "one_outside": "hand in two vectors, the columns of a (4, 2) array; and this one is not a "
                   "mode of omega_a either: such a mode has x0 = 0 and k1 x1 + k2 x2 + k3 x3 = 0",
    "zero": "a zero column is not a mode; each column needs a non-zero entry",
    "other": "a column is the mode of another natural frequency (one that moves the hub); the "
             "modes of the repeated frequency omega_a leave the hub at rest, x0 = 0",
    "outside": "a column is not in the eigenspace of omega_a: check (K - omega_a^2 M) y = 0; a "
               "mode of omega_a has x0 = 0 and k1 x1 + k2 x2 + k3 x3 = 0",
    "parallel": "both columns are multiples of the same vector: the eigenspace of omega_a is "
                "two-dimensional, so a basis needs two independent vectors (for example two "
                "different choices of x1, x2 with x0 = 0 and x3 from k1 x1 + k2 x2 + k3 x3 = 0)",
    "euclid": "your columns are orthonormal with the ordinary dot product (Y^T Y = I, as "
              "np.linalg.qr or scipy.linalg.orth return them), but modes must be M-orthonormal, "
              "Y^T M Y = I: do Gram-Schmidt with the M inner product <u, v> = u^T M v",
    "not_orth": "each column has unit modal mass, but the two are not M-orthogonal "
                "(y1^T M y2 != 0): two modes of a repeated frequency are not orthogonal by "
                "themselves; replace y2 by y2 - (y1^T M y2) y1 and rescale it",
    "scale": "your columns lie in the eigenspace and are M-orthogonal, but not of unit modal "
             "mass: divide each by sqrt(y^T M y)",
    "neither": "both columns are modes of omega_a and span its eigenspace, but they are neither "
               "M-orthogonal nor of unit modal mass: M-orthonormalise them (Gram-Schmidt with "
               "<u, v> = u^T M v)",
}


def _y_mistakes():
    return [((lambda a, key=key: _classify(a) == key), hint) for key, hint in _Y_HINTS.items()]


@cache
def _omega_of(hub_coupling: bool = True, to_hub: bool = True) -> np.ndarray:
    import vibkit as vk

    return np.array(vk.modes(vk.System(*_matrices(hub_coupling=hub_coupling, to_hub=to_hub))).omega)


def _k_mistakes():
    K = _matrices()[1]
    return [
        (_matrices(hub_coupling=False)[1],
         f"K[0, 0] = {GIVEN['k0']:g} N/m is the hub mount alone; the absorber springs pull on the "
         "hub too: K[0, 0] = k0 + k1 + k2 + k3"),
        (_matrices(to_hub=False)[1] - np.diag([K[0, 0] - GIVEN["k0"], 0, 0, 0]),
         "the absorber springs join absorber i to the hub, not to the ground: they stretch by "
         "x_i - x0, so K[0, i] = K[i, 0] = -k_i and K[0, 0] = k0 + k1 + k2 + k3"),
    ]


def _omega_mistakes():
    w = _omega_of()
    g = _cluster()
    uncoupled = np.sort(np.r_[np.sqrt(GIVEN["k0"] / GIVEN["m0"]), np.full(3, _omega_a())])
    return [
        (np.delete(w, g[1:]), "the repeated frequency counts twice: a 4-DOF system has 4 natural "
                              "frequencies, and omega_a is a double root of det(K - omega^2 M) = 0; "
                              "list it twice"),
        (uncoupled, "these are the uncoupled frequencies (the hub on k0 alone, each absorber on a "
                    "fixed hub); the absorbers pull on the hub, so solve det(K - omega^2 M) = 0 "
                    "of the whole system"),
        (_omega_of(hub_coupling=False), "these come from a K whose K[0, 0] lacks the absorber "
                                        "springs; K[0, 0] = k0 + k1 + k2 + k3"),
    ]


def _x0() -> np.ndarray:
    return np.array(GIVEN["x0"], float)


def _x_rep() -> np.ndarray:
    """The part of x0 in the eigenspace: P x0 = E E^T M x0 (M-orthogonal projection)."""
    return _projector() @ _x0()


def _euclid_projection() -> np.ndarray:
    Q, _ = np.linalg.qr(_basis())
    return Q @ Q.T @ _x0()


def _x_rep_mistakes():
    E = _basis()
    return [
        (E @ E.T @ _x0(), "you left out M: with M-orthonormal modes the coefficient of x0 along y_r "
                          "is y_r^T M x0, so the component is Y (Y^T M x0)"),
        (_euclid_projection(), "this is the orthogonal projection with the ordinary dot product; "
                               "the expansion theorem uses the M inner product: Y (Y^T M x0) with "
                               "Y^T M Y = I"),
        (_x0() - _x_rep(), "this is the rest, the part of x0 along the two other modes; the "
                           "question asks for the part in the eigenspace of omega_a"),
        (lambda a: a.shape == (2,), "these are coefficients, and they depend on the basis you chose; "
                                    "the component in the eigenspace, Y @ (Y.T @ M @ x0), does not"),
    ]


_WHY = {
    "a": (True, "K (a y1 + b y2) = a omega_a^2 M y1 + b omega_a^2 M y2 = omega_a^2 M (a y1 + b y2): "
                "the eigenvalue equations are linear and both vectors share the same omega^2, so "
                "every non-zero combination satisfies it too, and any two independent "
                "combinations are an equally valid pair of modes."),
    "b": (False, "orthogonality is not needed: any two modes of the same omega^2 combine to a mode, "
                 "orthogonal or not; M-orthogonality only makes the basis convenient"),
    "c": (False, "the expansion theorem writes every vector as a combination of modes, but a "
                 "combination of modes of different frequencies is not a mode (no single omega^2 "
                 "fits K y = omega^2 M y); here both modes share omega_a"),
    "d": (False, "the repeated eigenvalue here is omega_a^2 = k_i / m_i, not 0: any repeated "
                 "eigenvalue, zero or not, has this freedom"),
}

PARTS = [
    Part(f"{EXERCISE}.K", "stiffness matrix K [N/m], coordinates (x0, x1, x2, x3)", "array",
         expected=lambda: _matrices()[1], symbol="K", unit="N/m", mistakes=_k_mistakes,
         hint="V = k0 x0^2 / 2 + sum_i k_i (x_i - x0)^2 / 2 and K_ij = d2V / dx_i dx_j."),
    Part(f"{EXERCISE}.omega", "natural frequencies omega [rad/s], ascending, repeated ones listed "
         "as often as they occur", "frequencies", expected=_omega_of, symbol="omega", unit="rad/s",
         mistakes=_omega_mistakes,
         hint="Solve K X = omega^2 M X (scipy.linalg.eigh(K, M) or vk.modes) and take square roots.",
         note="omega_a = sqrt(k_i / m_i) appears twice: a double eigenvalue."),
    SubspacePart(f"{EXERCISE}.Y", "an M-orthonormal basis Y (columns, shape (4, 2)) of the "
                 "eigenspace of the repeated frequency", "array", expected=_basis, symbol="Y",
                 mass=_mass, mistakes=_y_mistakes, generic=False,
                 hint="A mode of omega_a has x0 = 0 and k1 x1 + k2 x2 + k3 x3 = 0: pick two "
                      "independent such vectors and M-orthonormalise them (Gram-Schmidt with "
                      "<u, v> = u^T M v).",
                 note="Any M-orthonormal basis of this eigenspace is accepted: it is checked by "
                      "projection (Y^T M Y = I and (K - omega_a^2 M) Y = 0), not by comparing "
                      "with one particular pair of vectors.",
                 hints=("Two independent choices: y1 = (0, 1, 0, -k1/k3), y2 = (0, 0, 1, -k2/k3).",
                        "Gram-Schmidt with M: u1 = y1 / sqrt(y1^T M y1), w = y2 - (u1^T M y2) u1, "
                        "u2 = w / sqrt(w^T M w)."),
                 flagged=("vibkit.modes",)),
    Part(f"{EXERCISE}.why", "why any combination of the two modes of omega_a is a mode", "choice",
         expected=lambda: "a", choices=_WHY),
    Part(f"{EXERCISE}.x_rep", "the part x_rep [m] of x0 that lies in the eigenspace of omega_a",
         "array", expected=_x_rep, symbol="x_rep", unit="m", mistakes=_x_rep_mistakes,
         hint="Expansion theorem restricted to the eigenspace: x_rep = Y (Y^T M x0) with "
              "Y^T M Y = I.",
         note="x_rep is the same for every M-orthonormal basis Y: it vibrates at omega_a alone "
              "and never moves the hub.",
         hints=("c = Y.T @ M @ x0 are the coefficients of x0 along your two modes.",),
         flagged=("vibkit.modes", "vibkit.expand")),
]


def draw(pick):
    """A variant: hub 5-20 kg, absorbers 1-6 kg tuned alike to omega_a^2 = 200-800 1/s^2
    (k_i = omega_a^2 m_i, exact: grid values multiply exactly), the mount 1.2-3 times the
    absorbers' total stiffness (the K without the absorbers in K[0, 0], a catalogued mistake,
    then stays positive definite), absorber 1 displaced 5-20 mm."""
    wa2 = pick(200.0, 800.0, 50.0)
    m = tuple(pick(1.0, 6.0, 0.5) for _ in range(3))
    k = tuple(wa2 * mi for mi in m)
    return {"m0": pick(5.0, 20.0, 1.0), "k0": pick(1.2, 3.0, 0.1) * sum(k), "m": m, "k": k,
            "x0": (0.0, pick(0.005, 0.02, 0.001), 0.0, 0.0)}


def well_posed(g):
    """One repeated pair (vibkit's cluster of two), and the three distinct frequencies (the
    pair once) at least 5 % apart."""
    clusters = _modes().clusters
    if len(clusters) != 1 or len(clusters[0]) != 2:
        return "not exactly one repeated pair"
    w = _modes().omega
    if spread(np.delete(w, clusters[0][1:])) < 0.05:
        return "two distinct frequencies within 5 %"
    return None
