"""The MSTMM exercises 09-12: expected answers against independent references, right answers
accepted, typical mistakes (built as a student would make them) given their hint.

References (none of them the MSTMM solver the part exercises):

* ex09 (augmented eigenvectors): a finite-element model of the same system (Hermite beam
  elements, consistent mass, 32 elements: h^4 convergence, measured deviations <= 1e-7), an own
  Gauss rule of 60 points (the module uses 40), the Rayleigh quotient K_k / M_k = omega_k^2;
* ex10 (static two-span beam): the three-moment equation (Clapeyron) and superposition of
  the simply supported span's closed forms; FEM with Hermite elements (exact at the nodes);
* ex11 (steady state vs modal approximation): the closed-form receptance of a cantilever with
  a tip mass (beam functions), FEM harmonic response;
* ex12 (transient, two damping treatments): direct time integration of the classic chain
  (scipy DOP853, rtol 1e-11) and the exact complex-mode solution ``vk.free_response``.

Every catalogued value mistake is also checked generically in tests/test_exercises.py.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import vibkit as vk
from vibkit import exercises as vx
from vibkit import fem
from vibkit import mstmm as tm


def _status(fb, status, pattern=None):
    assert fb.status == status, fb.message
    if pattern is not None:
        assert re.search(pattern, fb.message), fb.message
    return fb


def _gauss(L, n=60):
    xg, wg = np.polynomial.legendre.leggauss(n)
    return 0.5 * (xg + 1) * L, 0.5 * L * wg


# ======================================================================= exercise 09
G9 = vx.given("ex09")


def _ex09_chain(*, split=False, k=None):
    g = G9
    half = [tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"] / 2)] * 2
    beam = half if split else [tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"])]
    return tm.Chain([tm.Spring(k=g["k"] if k is None else k), tm.LumpedMass(m=g["m"]), *beam],
                    left="clamped", right="free")


def _ex09_fem(n=32):
    """FEM of the system with the beam in two halves (a node at L/2): frequencies, the tip-
    scaled first three modes at the points (clamp, carriage, root, L/2, tip), M_k and K_k."""
    model = fem.from_chain(_ex09_chain(split=True), elements_per_member=n)
    md = vk.modes(model.system)
    Y = model.point_displacements(md.shapes[:, :3])[:, 0, :]
    S = md.shapes[:, :3] / Y[-1]
    M, K = model.system.M, model.system.K
    return md.omega[:3], Y / Y[-1], np.diag(S.T @ M @ S), np.diag(S.T @ K @ S)


def _ex09_modes():
    am = tm.modes(_ex09_chain(), n=3)
    return am, [v.scaled(1 / v.points[-1, 0]) for v in am]


def _ex09_products(scaled, *, carriage=True, beam=True, rhoA=None):
    """<M V^k, V^p> with an own 60-point Gauss rule (the module uses 40)."""
    g = G9
    x, w = _gauss(g["L"])
    Ym = np.array([v.points[1, 0] for v in scaled])
    Yx = np.array([v.at(2, x)[0] for v in scaled])
    rho = g["rhoA"] if rhoA is None else rhoA
    return carriage * g["m"] * np.outer(Ym, Ym) + beam * (Yx * rho * w) @ Yx.T


def _ex09_stiffness(scaled, *, spring=True, beam=True):
    g = G9
    x, w = _gauss(g["L"])
    Ym = np.array([v.points[1, 0] for v in scaled])
    Mx = np.array([v.at(2, x)[2] for v in scaled])
    return np.diag(spring * g["k"] * np.outer(Ym, Ym) + beam * (Mx * w / g["EI"]) @ Mx.T)


def test_ex09_frequencies_against_fem():
    w_fem, *_ = _ex09_fem()
    am, _ = _ex09_modes()
    # reference: FEM, 32 Hermite elements, error ~h^4 from above (measured <= 3.4e-7 on mode
    # 3; 16 elements give 5.5e-6, so the order is 16 per halving); rtol 1e-5: 30x headroom
    assert np.all(w_fem >= am.omega) and np.allclose(w_fem, am.omega, rtol=1e-5, atol=0)
    _status(vx.check("ex09.omega", w_fem), "correct", "carriage bouncing")
    _status(vx.check("ex09.omega", w_fem.round(3)), "correct")              # typed from a printout
    _status(vx.check("ex09.omega", w_fem / (2 * np.pi)), "incorrect", "Hz")
    _status(vx.check("ex09.omega", w_fem**2), "incorrect", r"omega\^2")


def test_ex09_frequency_mistakes_from_slipped_chains():
    g = G9
    beam = tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"])
    cantilever = tm.modes(tm.Chain([beam]), n=3).omega
    # reference for the cantilever slip: beta_r L = 1.875104, 4.694091, 7.854757 (textbook)
    s = np.sqrt(g["EI"] / (g["rhoA"] * g["L"] ** 4))
    assert np.allclose(cantilever, np.array([1.875104, 4.694091, 7.854757]) ** 2 * s, rtol=1e-6)
    _status(vx.check("ex09.omega", cantilever), "incorrect", "plain cantilever")
    no_mass = tm.modes(tm.Chain([tm.Spring(k=g["k"]), beam]), n=3).omega
    _status(vx.check("ex09.omega", no_mass), "incorrect", "carriage mass is missing")
    rotating = tm.modes(tm.Chain([tm.GroundSpring(k=g["k"]), tm.LumpedMass(m=g["m"]), beam],
                                 left="free"), n=3).omega
    assert rotating[0] == 0.0          # the carriage can rotate: a rigid-body mode
    _status(vx.check("ex09.omega", rotating), "incorrect", "carriage may rotate")
    # a very stiff spring: the carriage stops, the beam is a cantilever (limit, rtol 1e-4)
    stiff = tm.modes(_ex09_chain(k=1e12), n=3).omega
    assert np.allclose(stiff, cantilever, rtol=1e-4)


def test_ex09_augmented_eigenvector_against_fem():
    _, Y, _, _ = _ex09_fem()
    V1 = Y[[1, 3, 4], 0]           # carriage, L/2, tip of mode 1 (tip = 1)
    # FEM nodal values of mode 1 (measured 8e-10 from MSTMM at 32 elements); checker 2e-3
    assert np.allclose(V1, vx._part("ex09.V1").expected(), rtol=1e-7, atol=0)
    _status(vx.check("ex09.V1", V1), "correct")
    _status(vx.check("ex09.V1", Y[[1, 3, 4], 1]), "incorrect", "that is mode 2")
    _status(vx.check("ex09.V1", Y[[0, 3, 4], 0]), "incorrect", r"point 1.*point 0 is the clamp")
    am, _ = _ex09_modes()
    v = am[0]                      # unit modal mass, not tip-scaled
    raw = np.array([v.body(1)[0], *v.body(2)(np.array([G9["L"] / 2, G9["L"]]))])
    _status(vx.check("ex09.V1", raw), "incorrect", r"other scaling: divide .* tip deflection")
    _status(vx.check("ex09.V1", -V1), "incorrect", "last entry is 1")     # tip -1


def test_ex09_mass_products_against_fem_and_own_quadrature():
    am, scaled = _ex09_modes()
    Mkp = _ex09_products(scaled)
    _, _, Mk_fem, _ = _ex09_fem()
    # FEM modal masses Phi^T M Phi of the tip-scaled modes, 32 elements (measured 1e-7
    # relative on mode 3, h^4); rtol 2e-6: 20x headroom
    assert np.allclose(np.diag(Mkp), Mk_fem, rtol=2e-6, atol=0)
    d = np.sqrt(np.diag(Mkp))
    # orthogonality theorem: the normalised off-diagonals are rounding (measured 3e-16)
    assert np.max(np.abs(Mkp / np.outer(d, d) - np.eye(3))) < 1e-12
    _status(vx.check("ex09.Mkp", Mkp), "correct", "orthogonal")
    for kw, pattern in [(dict(carriage=False), "carriage is missing from the operator"),
                        (dict(beam=False), "only the carriage's term"),
                        (dict(rhoA=1.0), "mass per length")]:
        _status(vx.check("ex09.Mkp", _ex09_products(scaled, **kw)), "incorrect", pattern)
    unit = _ex09_products(list(am))
    assert np.allclose(unit, np.eye(3), atol=1e-12)
    _status(vx.check("ex09.Mkp", unit), "incorrect", "unit-modal-mass vectors")
    g = G9
    x, w = _gauss(g["L"])
    Ym = np.array([v.points[1, 0] for v in scaled])
    Mx = np.array([v.at(2, x)[2] for v in scaled])
    Kkp = g["k"] * np.outer(Ym, Ym) + (Mx * w / g["EI"]) @ Mx.T
    _status(vx.check("ex09.Mkp", Kkp), "incorrect", "stiffness products")


def test_ex09_generalised_stiffness_against_rayleigh_and_fem():
    am, scaled = _ex09_modes()
    Kk = _ex09_stiffness(scaled)
    _, _, Mk_fem, Kk_fem = _ex09_fem()
    # Rayleigh quotient of an eigenvector: K_k = omega_k^2 M_k (rtol 1e-10: polished roots,
    # 60-point rule exact to rounding for beta L < 5; measured 2e-15)
    assert np.allclose(Kk, am.omega**2 * np.diag(_ex09_products(scaled)), rtol=1e-10, atol=0)
    # FEM Phi^T K Phi of the tip-scaled modes (measured 5e-8 relative, h^4), rtol 1e-6
    assert np.allclose(Kk, Kk_fem, rtol=1e-6, atol=0)
    _status(vx.check("ex09.Kk", Kk_fem), "correct", "Rayleigh quotient")
    _status(vx.check("ex09.Kk", _ex09_stiffness(scaled, spring=False)), "incorrect", "spring stores")
    _status(vx.check("ex09.Kk", _ex09_stiffness(scaled, beam=False)), "incorrect", "bending energy")
    _status(vx.check("ex09.Kk", am.omega**2), "incorrect", "Rayleigh quotients")
    _status(vx.check("ex09.Kk", Mk_fem), "incorrect", "modal masses")
    x, w = _gauss(G9["L"])
    Mx = np.array([v.at(2, x)[2] for v in scaled])
    Ym = np.array([v.points[1, 0] for v in scaled])
    times = G9["k"] * Ym**2 + (Mx**2 * w * G9["EI"]).sum(1)
    _status(vx.check("ex09.Kk", times), "incorrect", "you multiplied")


def test_ex09_parts_and_placeholders():
    assert vx.exercise_ids("ex09") == ("ex09.omega", "ex09.V1", "ex09.Mkp", "ex09.Kk")
    for pid in vx.exercise_ids("ex09"):
        _status(vx.check(pid, ...), "unanswered")
        n = sum(1 for _ in vx._part(pid).mistakes())
        assert n >= 2, pid                    # two or more recognised mistakes per part
    _status(vx.check("ex09.Mkp", np.eye(2)), "invalid", r"shape \(3, 3\)")


# ======================================================================= exercise 10
G10 = vx.given("ex10")


def _ex10_closed_form():
    """Three-moment equation (M_A = M_C = 0, one EI) and statics of each span: M_B, the
    reactions, the mid-span deflections (simply supported span under q plus the end moment
    M_B: -5 q L^4 / 384 EI - M_B L^2 / 16 EI) and the largest deflection of span 1 (root of
    Y'(x) = 0 of EI Y = R_A x^3/6 - q x^4/24 + C1 x, Y(L1) = 0)."""
    g = G10
    q, EI, L1, L2 = g["q"], g["EI"], g["L1"], g["L2"]
    MB = -q * (L1**3 + L2**3) / (8 * (L1 + L2))
    RA, RC = q * L1 / 2 + MB / L1, q * L2 / 2 + MB / L2
    R = np.array([RA, q * (L1 + L2) - RA - RC, RC])
    L = np.array([L1, L2])
    Y_mid = -5 * q * L**4 / (384 * EI) - MB * L**2 / (16 * EI)
    C1 = -(RA * L1**2 / 6 - q * L1**3 / 24)
    roots = np.roots([-q / 6, RA / 2, 0.0, C1])            # EI Y'(x) = 0
    x = float(next(r.real for r in roots if abs(r.imag) < 1e-12 and 0 < r.real < L1))
    Y = (RA * x**3 / 6 - q * x**4 / 24 + C1 * x) / EI
    return R, MB, Y_mid, np.array([x, Y])


def _ex10_beam(support=True, right="pinned"):
    g = G10
    mid = [tm.Support()] if support else []
    return tm.Chain([tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L1"]), *mid,
                     tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L2"])], left="pinned", right=right)


def _ex10_loads(support=True):
    return [tm.UniformLoad(element=0, q=-G10["q"]),
            tm.UniformLoad(element=2 if support else 1, q=-G10["q"])]


def test_ex10_expected_answers_against_three_moment_equation():
    R, MB, Y_mid, largest = _ex10_closed_form()
    # the banded static solve agrees with the closed forms to rounding (measured 4e-16);
    # rtol 1e-10
    assert np.allclose(vx._part("ex10.reactions").expected(), R, rtol=1e-10, atol=0)
    assert abs(vx._part("ex10.M_B").expected() - MB) < 1e-10 * abs(MB)
    assert np.allclose(vx._part("ex10.Y_mid").expected(), Y_mid, rtol=1e-10, atol=0)
    # the sampled minimum: x on a grid of L1/4000 = 1 mm (half a step: 1.3e-4 relative of
    # x), Y at a flat minimum (error ~ Y'' dx^2, 1e-7 relative)
    e = vx._part("ex10.largest").expected()
    assert abs(e[0] - largest[0]) <= 0.5 * G10["L1"] / (G10["n_grid"] - 1) + 1e-12
    assert abs(e[1] / largest[1] - 1) < 1e-6
    _status(vx.check("ex10.reactions", R), "correct", "indeterminate")
    _status(vx.check("ex10.M_B", MB), "correct", "hogs")
    _status(vx.check("ex10.Y_mid", Y_mid), "correct")
    _status(vx.check("ex10.largest", largest), "correct", "Closer to A")      # exact extremum


def test_ex10_against_fem():
    """FEM with Hermite elements and consistent loads is exact at the nodes for uniform
    spans: the spans split at mid-span (nodes there), one element per half."""
    g = G10
    halves = [tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L1"] / 2)] * 2 + [tm.Support()] + \
        [tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L2"] / 2)] * 2
    beam = tm.Chain(halves, left="pinned", right="pinned")
    loads = [tm.UniformLoad(element=j, q=-g["q"]) for j in (0, 1, 3, 4)]
    model = fem.from_chain(beam, elements_per_member=1)
    Y_fem = model.point_displacements(model.static(loads))[:, 0]     # A, mid 1, B, B, mid 2, C
    _, _, Y_mid, _ = _ex10_closed_form()
    # nodal exactness: rounding of the FEM solve only (measured 2e-16 relative); rtol 1e-10
    assert np.allclose(Y_fem[[1, 4]], Y_mid, rtol=1e-10, atol=0)
    assert np.all(np.abs(Y_fem[[0, 2, 3, 5]]) < 1e-10 * np.abs(Y_mid).max())
    _status(vx.check("ex10.Y_mid", Y_fem[[1, 4]]), "correct")
    # the split chain is the same beam for MSTMM too
    s = tm.static_response(beam, loads=loads)
    _status(vx.check("ex10.reactions", [r.force for r in s.reactions]), "correct")


def test_ex10_reaction_mistakes():
    g = G10
    q, L1, L2 = g["q"], g["L1"], g["L2"]
    R, *_ = _ex10_closed_form()
    _status(vx.check("ex10.reactions", [q * L1 / 2, q * (L1 + L2) / 2, q * L2 / 2]),
            "incorrect", "simply supported beam of its own")
    _status(vx.check("ex10.reactions", [3 * q * L1 / 8, 5 * q * L1 / 8 + 5 * q * L2 / 8,
                                        3 * q * L2 / 8]), "incorrect", "propped cantilever")
    # the support forgotten: one simply supported beam of L1 + L2
    s = tm.static_response(_ex10_beam(support=False), loads=_ex10_loads(support=False))
    _status(vx.check("ex10.reactions", [s.reactions[0].force, 0.0, s.reactions[1].force]),
            "incorrect", "support is missing")
    _status(vx.check("ex10.reactions", -R), "incorrect", "wrong sign")
    _status(vx.check("ex10.reactions", R / 1000), "incorrect", r"0\.001 times .*\(N\)")
    _status(vx.check("ex10.reactions", R[:2]), "invalid", r"shape \(3,\)")


def test_ex10_moment_and_deflection_mistakes():
    g = G10
    q, EI, L1, L2 = g["q"], g["EI"], g["L1"], g["L2"]
    _, MB, Y_mid, largest = _ex10_closed_form()
    for wrong, pattern in [(-q * L1**2 / 8, "EQUAL spans L1"), (-q * L2**2 / 8, "EQUAL spans L2"),
                           (q * L1**2 / 8, "simply supported span"), (0.0, "continuous over B"),
                           (-q * (L1**2 + L2**2) / 16, "averaging"), (-MB, "wrong sign")]:
        _status(vx.check("ex10.M_B", wrong), "incorrect", pattern)
    L = np.array([L1, L2])
    ss = -5 * q * L**4 / (384 * EI)
    _status(vx.check("ex10.Y_mid", ss), "incorrect", "simply supported span alone")
    _status(vx.check("ex10.Y_mid", ss + MB * L**2 / (16 * EI)), "incorrect", "lifts the middle")
    _status(vx.check("ex10.Y_mid", -q * L**4 / (192 * EI)), "incorrect", "propped cantilever")
    _status(vx.check("ex10.Y_mid", 1000 * Y_mid), "incorrect", r"1000 times .*\(m\)")
    _status(vx.check("ex10.Y_mid", -Y_mid), "incorrect", "wrong sign")
    # part (d): mid-span taken as the extremum, x from B, a coarse grid
    _status(vx.check("ex10.largest", [L1 / 2, Y_mid[0]]), "incorrect", "not at its middle")
    _status(vx.check("ex10.largest", [L1 - largest[0], largest[1]]), "incorrect", "not from the support B")
    s = tm.static_response(_ex10_beam(), loads=_ex10_loads())
    x = np.linspace(0.0, L1, 11)
    Y = s.at(0, x)[0]
    i = int(np.argmin(Y))
    assert abs(x[i] / largest[0] - 1) > 2e-3             # 0.4 m steps miss the extremum
    _status(vx.check("ex10.largest", [x[i], Y[i]]), "incorrect", "not precise enough")


def test_ex10_parts_and_placeholders():
    assert vx.exercise_ids("ex10") == ("ex10.reactions", "ex10.M_B", "ex10.Y_mid", "ex10.largest")
    for pid in vx.exercise_ids("ex10"):
        _status(vx.check(pid, ...), "unanswered")
        assert sum(1 for _ in vx._part(pid).mistakes()) >= 2, pid


# ======================================================================= exercise 11
G11 = vx.given("ex11")


def _ex11_closed_form(Omega=None, tip_mass=None):
    """Tip amplitude of the cantilever with a tip mass: the cantilever's closed-form tip
    receptance H (beam functions, lambda = L (rhoA Omega^2 / EI)^(1/4)) and Y = F / (1/H -
    m Omega^2)."""
    g = G11
    W = g["Omega"] if Omega is None else Omega
    m = g["m_tip"] if tip_mass is None else tip_mass
    lam = g["L"] * (g["rhoA"] * W**2 / g["EI"]) ** 0.25
    H = g["L"] ** 3 / (g["EI"] * lam**3) * (np.sin(lam) * np.cosh(lam) - np.cos(lam) * np.sinh(lam)) \
        / (1 + np.cos(lam) * np.cosh(lam))
    return g["F"] / (1 / H - m * W**2)


def _ex11_E_tip(m=None, F=None, W=None, power=2, row=3):
    g = G11
    E = np.eye(5)
    E[3, 0] = (g["m_tip"] if m is None else m) * (g["Omega"] if W is None else W) ** power
    E[row, 4] = g["F"] if F is None else F
    return E


def _ex11_E_beam():
    """The beam's transfer matrix from its field equations, z' = A z with Y' = Theta,
    Theta' = M / EI, M' = Q, Q' = rhoA Omega^2 Y: expm(A L) (scipy)."""
    from scipy.linalg import expm

    g = G11
    A = np.zeros((5, 5))
    A[0, 1], A[1, 2], A[2, 3], A[3, 0] = 1.0, 1 / g["EI"], 1.0, g["rhoA"] * g["Omega"] ** 2
    return expm(A * g["L"])


def _ex11_solve(E, row=0):
    a, b, c = E[2, 2], E[2, 3], -E[2, 4]
    d, e, f = E[3, 2], E[3, 3], -E[3, 4]
    det = a * e - b * d
    M0, Q0 = (c * e - b * f) / det, (a * f - c * d) / det
    return E[row, 2] * M0 + E[row, 3] * Q0 + E[row, 4]


def _ex11_chain():
    g = G11
    return tm.Chain([tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"]), tm.LumpedMass(m=g["m_tip"])],
                    left="clamped", right="free")


def test_ex11_matrices_against_field_equations():
    E_beam = _ex11_E_beam()
    E_tip = _ex11_E_tip()
    # expm of the field equations vs the library's closed-form beam functions: rounding
    # (measured 1.8e-16 of the largest entry); the checker compares entry by entry (2e-3)
    assert np.allclose(vx._part("ex11.E_all").expected(), E_tip @ E_beam, rtol=1e-12,
                       atol=1e-12 * np.abs(E_beam).max())
    _status(vx.check("ex11.E_tip", E_tip), "correct")
    _status(vx.check("ex11.E_all", E_tip @ E_beam), "correct")
    g = G11
    for wrong, pattern in [(_ex11_E_tip(F=-g["F"]), r"sign of the force"),
                           (_ex11_E_tip(power=1), "square Omega"),
                           (_ex11_E_tip(m=-g["m_tip"]), "sign of the inertia term"),
                           (_ex11_E_tip(F=0.0), "the force is missing"),
                           (_ex11_E_tip(row=2), "shear Q")]:
        _status(vx.check("ex11.E_tip", wrong), "incorrect", pattern)
    for wrong, pattern in [(E_beam @ E_tip, "wrong order"),
                           (_ex11_E_tip(F=0.0) @ E_beam, "load is missing"),
                           (_ex11_E_tip(m=0.0) @ E_beam, "tip mass is missing"),
                           (_ex11_E_tip(F=-g["F"]) @ E_beam, "sign of the force column")]:
        _status(vx.check("ex11.E_all", wrong), "incorrect", pattern)


def test_ex11_tip_amplitude_against_closed_form_and_fem():
    g = G11
    Y = _ex11_closed_form()
    Y_tm = _ex11_solve(_ex11_E_tip() @ _ex11_E_beam())
    # closed form vs the extended matrices: both exact; cosh(lambda) ~ 10 costs a digit
    # (measured 3e-16); rtol 1e-10
    assert abs(Y_tm / Y - 1) < 1e-10 and abs(vx._part("ex11.Y_tip").expected() / Y - 1) < 1e-10
    _status(vx.check("ex11.Y_tip", Y), "correct", "Exact")
    _status(vx.check("ex11.Y_tip", complex(Y)), "correct")               # a complex with 0j
    # FEM harmonic response, 32 Hermite elements (h^4; measured 3.4e-8 relative), rtol 1e-6
    chain = _ex11_chain()
    loads = [tm.PointLoad(at=2, F=g["F"])]
    model = fem.from_chain(chain, elements_per_member=32)
    X = vk.harmonic_response(model.system, model.load_vector(loads), g["Omega"])
    Y_fem = complex(model.point_displacements(X)[2, 0])
    assert abs(Y_fem / Y - 1) < 1e-6
    # mistakes
    _status(vx.check("ex11.Y_tip", -Y), "incorrect", "moves against the force")
    _status(vx.check("ex11.Y_tip", _ex11_solve(_ex11_E_tip() @ _ex11_E_beam(), row=1)),
            "incorrect", "tip rotation")
    _status(vx.check("ex11.Y_tip", _ex11_closed_form(tip_mass=0.0)), "incorrect", "tip mass is missing")
    _status(vx.check("ex11.Y_tip", g["F"] * g["L"] ** 3 / (3 * g["EI"])), "incorrect", "static deflection")
    _status(vx.check("ex11.Y_tip", _ex11_closed_form(Omega=g["Omega"] / (2 * np.pi))), "incorrect",
            "divided it by 2 pi")
    _status(vx.check("ex11.Y_tip", [Y, Y]), "invalid", "single number")


def _ex11_sums(am, *, Omega=None, squared=True, power=2, scale=None, cumulative=True):
    g = G11
    W = g["Omega"] if Omega is None else Omega
    Yk = np.array([v.points[-1, 0] for v in am])
    if scale is not None:
        Yk = Yk * scale
    t = (Yk**2 if squared else Yk) * g["F"] / (am.omega**power - W**2)
    return (np.cumsum(t) if cumulative else t)[:4]


def test_ex11_modal_approximation_converges_to_the_exact_amplitude():
    g = G11
    Y = _ex11_closed_form()
    am = tm.modes(_ex11_chain(), n=60)
    Yk = np.array([v.points[-1, 0] for v in am])
    # reference for the unit modal mass: at Omega = 0 the modal sum is the static tip
    # flexibility, sum Y_k^2 / omega_k^2 = L^3 / 3EI (60 modes: measured 3e-11 short)
    assert abs(np.sum(Yk**2 / am.omega**2) / (g["L"] ** 3 / (3 * g["EI"])) - 1) < 1e-8
    # ... and at Omega the sum over 60 modes is the closed form (measured 1.4e-10)
    assert abs(np.sum(Yk**2 * g["F"] / (am.omega**2 - g["Omega"] ** 2)) / Y - 1) < 1e-8
    sums = _ex11_sums(am)
    err = np.abs(sums - Y) / abs(Y)
    assert np.all(np.diff(err) < 0) and err[0] > 0.01 and err[-1] < 2e-4
    _status(vx.check("ex11.Y_modal", sums), "correct")
    _status(vx.check("ex11.modal_error", err), "correct", "falls fast")
    four = tm.modes(_ex11_chain(), n=4)
    mx = four.normalize("max")
    scale = np.array([mx[k].points[-1, 0] / four[k].points[-1, 0] for k in range(4)])
    for kw, pattern in [(dict(cumulative=False), "single terms"), (dict(squared=False), "enters twice"),
                        (dict(power=1), r"omega_k\^2 - Omega\^2"), (dict(scale=scale), "unit modal mass"),
                        (dict(Omega=g["Omega"] / (2 * np.pi)), "divided it by 2 pi")]:
        _status(vx.check("ex11.Y_modal", _ex11_sums(four, **kw)), "incorrect", pattern)
    _status(vx.check("ex11.Y_modal", -sums), "incorrect", "wrong sign")
    _status(vx.check("ex11.modal_error", np.abs(sums - Y)), "incorrect", "absolute errors")
    _status(vx.check("ex11.modal_error", 100 * err), "incorrect", "percent")
    _status(vx.check("ex11.modal_error", np.abs(sums - Y) / np.abs(sums)), "incorrect",
            "relative to the exact amplitude")


def test_ex11_parts_and_placeholders():
    assert vx.exercise_ids("ex11") == ("ex11.E_tip", "ex11.E_all", "ex11.Y_tip", "ex11.Y_modal",
                                       "ex11.modal_error")
    for pid in vx.exercise_ids("ex11"):
        _status(vx.check(pid, ...), "unanswered")
        assert sum(1 for _ in vx._part(pid).mistakes()) >= 2, pid


# ======================================================================= exercise 12
G12 = vx.given("ex12")


def _ex12_matrices(dampers=None):
    """Classic M, K, C of the chain typed from the free-body diagrams."""
    g = G12
    m, k = np.array(g["masses"]), np.array(g["springs"])
    c = np.array(g["dampers"] if dampers is None else dampers)

    def chain_matrix(s):
        A = np.diag(s + np.append(s[1:], 0.0))
        return A - np.diag(s[1:], 1) - np.diag(s[1:], -1)

    return np.diag(m), chain_matrix(k), chain_matrix(c)


def _ex12_integrated(t):
    """Direct time integration of M x'' + C x' + K x = 0 (scipy DOP853, rtol 1e-11)."""
    from scipy.integrate import solve_ivp

    M, K, C = _ex12_matrices()
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-Mi @ K, -Mi @ C]])
    y0 = np.array([0.0, 0.0, G12["x0"], 0.0, 0.0, 0.0])
    sol = solve_ivp(lambda _, y: A @ y, (t[0], t[-1]), y0, method="DOP853", t_eval=t,
                    rtol=1e-11, atol=1e-15)
    return sol.y[2]


def _ex12_chain(dampers=None):
    g = G12
    cs = g["dampers"] if dampers is None else dampers
    return tm.Chain([e for k, c, m in zip(g["springs"], cs, g["masses"])
                     for e in (tm.Spring(k=k, c=c), tm.LumpedMass(m=m))])


def _ex12_run(damping, t=None, point=5, element=5):
    t = np.linspace(0.0, G12["T"], G12["nt"]) if t is None else t
    r = tm.transient_response(_ex12_chain(), t, initial={element: [G12["x0"]]}, n_modes=3,
                              damping=damping)
    return t, r.Y[point]


def _ex12_idx(t):
    return np.abs(t[:, None] - np.array(G12["t_samples"])).argmin(axis=0)


def test_ex12_damping_matrix_against_classic_modes():
    M, K, C = _ex12_matrices()
    md = vk.modes(vk.System(M, K))             # classic unit-modal-mass modes (own signs)
    Ckp = md.shapes.T @ C @ md.shapes
    # the classic projection Phi^T C Phi equals the augmented <C V^k, V^p> up to the sign of
    # each mode (checker: any signs); rounding of the eigenvectors (measured 1.8e-15), 1e-12 here
    _status(vx.check("ex12.Ckp", Ckp), "correct", "couple")
    D = np.diag([1.0, -1.0, 1.0])
    _status(vx.check("ex12.Ckp", D @ Ckp @ D), "correct")
    e = vx._part("ex12.Ckp").expected()
    assert np.allclose(np.abs(e), np.abs(Ckp), rtol=0, atol=1e-12 * np.abs(e).max())
    assert np.max(np.abs(e - np.diag(np.diag(e)))) > 0.1 * np.max(np.abs(e))     # full
    # mistakes: a mass displacement for the stretch, the diagonal only, max-normalised modes
    Cwrong = np.diag(G12["dampers"])             # each damper acting on one mass alone
    _status(vx.check("ex12.Ckp", md.shapes.T @ Cwrong @ md.shapes), "incorrect", "its stretch")
    _status(vx.check("ex12.Ckp", np.diag(np.diag(Ckp))), "incorrect", "only the diagonal")
    S = md.shapes / np.abs(md.shapes).max(axis=0)
    _status(vx.check("ex12.Ckp", S.T @ C @ S), "incorrect", "unit-modal-mass")
    _status(vx.check("ex12.Ckp", 5.0 * np.eye(3)), "incorrect", "not proportional")
    _status(vx.check("ex12.Ckp", Ckp[:2, :2]), "invalid", r"shape \(3, 3\)")


def test_ex12_exact_reference_against_direct_integration():
    t = np.linspace(0.0, G12["T"], G12["nt"])
    x = _ex12_integrated(t)
    M, K, C = _ex12_matrices()
    exact = vk.free_response(vk.System(M, K, C), t, [0.0, 0.0, G12["x0"]]).x[2]
    # DOP853 at rtol 1e-11 over 6 periods of mode 1 vs complex modes: measured 1.4e-13 m
    # (x0 = 1e-2 m); atol 1e-10 m
    assert np.max(np.abs(x - exact)) < 1e-10
    # the treatments' errors against it, [diagonal, external] (measured 3.9e-4, 4.7e-5 m)
    errs = np.array([np.max(np.abs(_ex12_run(k)[1] - x)) for k in ("diagonal", "external")])
    _status(vx.check("ex12.errors", errs), "correct")
    assert errs[0] > 5 * errs[1] > 0
    idx = _ex12_idx(t)
    for pid, kind in (("ex12.X_diag", "diagonal"), ("ex12.X_ext", "external")):
        _status(vx.check(pid, _ex12_run(kind)[1][idx]), "correct")
        _status(vx.check(pid, x[idx]), "incorrect", "exact response")
    # error mistakes
    _status(vx.check("ex12.errors", errs[::-1]), "incorrect", "swapped")
    at = np.array([np.max(np.abs(_ex12_run(k)[1][idx] - x[idx])) for k in ("diagonal", "external")])
    _status(vx.check("ex12.errors", at), "incorrect", "not only at the five sample")
    undamped = np.max(np.abs(_ex12_run(None)[1] - x))
    _status(vx.check("ex12.errors", [undamped, errs[1]]), "incorrect", "undamped response")
    _status(vx.check("ex12.errors", errs / G12["x0"]), "incorrect", "in metres")


def test_ex12_treatment_mistakes():
    t = np.linspace(0.0, G12["T"], G12["nt"])
    idx = _ex12_idx(t)
    _status(vx.check("ex12.X_diag", _ex12_run(None)[1][idx]), "incorrect", "undamped")
    _status(vx.check("ex12.X_diag", _ex12_run("external")[1][idx]), "incorrect", "treatment 4")
    _status(vx.check("ex12.X_diag", _ex12_run("diagonal", point=3)[1][idx]), "incorrect", "mass 2")
    _status(vx.check("ex12.X_diag", _ex12_run("diagonal", element=3)[1][idx]), "incorrect",
            r"initial=\{3")
    coarse = np.concatenate([[0.0], G12["t_samples"]])
    _status(vx.check("ex12.X_ext", _ex12_run("external", t=coarse)[1][1:]), "incorrect",
            "sample times only")
    _status(vx.check("ex12.X_ext", _ex12_run("diagonal")[1][idx]), "incorrect", "treatment 1")
    _status(vx.check("ex12.X_ext", _ex12_run(None)[1][idx]), "incorrect", "undamped")
    _status(vx.check("ex12.X_ext", _ex12_run("external", point=3)[1][idx]), "incorrect", "mass 2")


def test_ex12_step_dependence_of_the_two_treatments():
    """The physics of part (e): the external treatment is first order in dt, the diagonal
    one's error is independent of dt (reference: direct integration on each grid)."""
    err = {}
    for nt in (G12["nt"], 10 * (G12["nt"] - 1) + 1):
        t = np.linspace(0.0, G12["T"], nt)
        x = _ex12_integrated(t)
        err[nt] = [np.max(np.abs(_ex12_run(k, t)[1] - x)) for k in ("diagonal", "external")]
    a, b = err.values()
    assert abs(a[0] / b[0] - 1) < 0.01            # measured 4e-5
    assert 5 < a[1] / b[1] < 20                   # measured 10.0
    _status(vx.check("ex12.finer", "b"), "correct", "first order")
    for letter in "acd":
        _status(vx.check("ex12.finer", letter), "incorrect", "no:")
    _status(vx.check("ex12.finer", "e"), "invalid")


def test_ex12_parts_and_placeholders():
    assert vx.exercise_ids("ex12") == ("ex12.Ckp", "ex12.X_diag", "ex12.X_ext", "ex12.errors",
                                       "ex12.finer")
    for pid in vx.exercise_ids("ex12"):
        _status(vx.check(pid, ...), "unanswered")
        part = vx._part(pid)
        n = len(part.choices) - 1 if part.kind == "choice" else sum(1 for _ in part.mistakes())
        assert n >= 2, pid
