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
