"""Exercises 11 and 12 (MSTMM steady state against the modal approximation; transient response
with two damping treatments): expected answers against independent references, right answers
accepted, typical mistakes (built as a student would make them) given their hint.

References (none of them the MSTMM solver the part exercises):

* ex11: the closed-form receptance of a cantilever (beam functions) with the tip mass, the
  matrix exponential of the beam's field equations (scipy expm), the static flexibility sum
  sum Y_k^2 / omega_k^2 = L^3 / 3EI, FEM harmonic response (32 Hermite elements);
* ex12: direct time integration of the classic chain (scipy DOP853, rtol 1e-11), the exact
  complex-mode solution vk.free_response, the classic projection Phi^T C Phi.

tests/test_exercises_new.py holds exercises 09 and 10 and the personal-number checks of all four.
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


@pytest.fixture
def _default_data():
    yield
    for ex in ("ex11", "ex12"):
        vx.given(ex)          # back to the single version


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
    s, c, sh, ch = np.sin(lam), np.cos(lam), np.sinh(lam), np.cosh(lam)
    H = g["L"] ** 3 / (g["EI"] * lam**3) * (s * ch - c * sh) / (1 + c * ch)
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
    _status(vx.check("ex11.Y_tip", _ex11_closed_form(tip_mass=0.0)), "incorrect",
            "tip mass is missing")
    _status(vx.check("ex11.Y_tip", g["F"] * g["L"] ** 3 / (3 * g["EI"])), "incorrect",
            "static deflection")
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
    for kw, pattern in [(dict(cumulative=False), "single terms"),
                        (dict(squared=False), "enters twice"),
                        (dict(power=1), r"omega_k\^2 - Omega\^2"),
                        (dict(scale=scale), "unit modal mass"),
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


# ======================================================================= personal numbers
def test_ex11_variants_against_the_closed_form_receptance(_default_data):
    for sid in [f"s{i:03d}" for i in range(10)]:
        g = vx.given("ex11", student=sid)
        lam = g["L"] * (g["rhoA"] * g["Omega"] ** 2 / g["EI"]) ** 0.25
        H = g["L"] ** 3 / (g["EI"] * lam**3) * (np.sin(lam) * np.cosh(lam) - np.cos(lam) *
                                               np.sinh(lam)) / (1 + np.cos(lam) * np.cosh(lam))
        # the checker's tolerance 2e-3 is the bound here; both are exact (measured 1e-15)
        assert vx.check("ex11.Y_tip", g["F"] / (1 / H - g["m_tip"] * g["Omega"] ** 2)).correct, sid


def test_ex12_variants_against_direct_integration(_default_data):
    from scipy.integrate import solve_ivp

    for sid in ("s003", "s042"):
        g = vx.given("ex12", student=sid)
        t = np.linspace(0.0, g["T"], g["nt"])
        m, k, c = (np.array(g[key]) for key in ("masses", "springs", "dampers"))

        def chain_matrix(s):
            return np.diag(s + np.append(s[1:], 0.0)) - np.diag(s[1:], 1) - np.diag(s[1:], -1)

        Mi = np.diag(1 / m)
        A = np.block([[np.zeros((3, 3)), np.eye(3)],
                      [-Mi @ chain_matrix(k), -Mi @ chain_matrix(c)]])
        x = solve_ivp(lambda _, y: A @ y, (0.0, g["T"]), [0, 0, g["x0"], 0, 0, 0],
                      method="DOP853", t_eval=t, rtol=1e-11, atol=1e-15).y[2]
        chain = tm.Chain([e for kj, cj, mj in zip(k, c, m)
                          for e in (tm.Spring(k=kj, c=cj), tm.LumpedMass(m=mj))])
        errs = [np.max(np.abs(tm.transient_response(chain, t, initial={5: [g["x0"]]}, n_modes=3,
                                                    damping=d).Y[5] - x))
                for d in ("diagonal", "external")]
        assert vx.check("ex12.errors", errs).correct, sid
