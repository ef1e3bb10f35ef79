"""Tests of the homework feedback checks (vibkit.exercises) and the student-version tool.

What is checked, and against what:

* every part accepts its reference answer computed *independently of vibkit's solvers*
  (closed forms typed from the exercise statement, the lecture's printed textbook values, the
  cubic frequency equation solved with ``np.roots``, direct numerical integration with
  scipy's DOP853 at rtol 1e-11); a reference is "accepted" at the checker's tolerance,
  max|answer - expected| <= 2e-3 max|expected| (entry by entry for transfer matrices), and
  the references themselves are compared with vibkit at the tolerances stated where used;
* every part rejects at least two typical wrong answers with the matching hint;
* bad answers (wrong type, shape, NaN, sympy symbols) give ``status="invalid"`` with a
  readable message and never raise; only an unknown part id raises OptionError;
* the student versions contain no solution text and no hidden tests, keep the placeholders,
  have no outputs, and run top to bottom giving "not answered yet" (executed with nbclient);
* the committed solved notebooks show "correct" in every stored check output.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import vibkit as vk
from vibkit import exercises as vx
from vibkit.errors import OptionError, ParameterError
from vibkit.exercise_data.feedback import STATUSES, Feedback, Report
from vibkit.exercise_data.student import strip_notebook, write_student_version

EX_DIR = Path(__file__).resolve().parents[1] / "exercises"
NOTEBOOKS = sorted(EX_DIR.glob("*.ipynb"))


# ---------------------------------------------------------------- independent references
def _chain3_modes(m, k):
    """Closed form of the lecture's equal 3-DOF chain: lambda = m omega^2 / k solves
    lambda^3 - 5 lambda^2 + 6 lambda - 1 = 0; with X1 = 1 the rows of (K - omega^2 M) X = 0 give
    X2 = 2 - lambda and X3 = (2 - lambda)^2 - 1."""
    lam = np.sort(np.roots([1.0, -5.0, 6.0, -1.0]).real)
    omega = np.sqrt(lam * k / m)
    X = np.vstack([np.ones(3), 2 - lam, (2 - lam) ** 2 - 1])
    return omega, X


def _chain3_matrices(m, k):
    return m * np.eye(3), k * np.array([[2.0, -1, 0], [-1, 2, -1], [0, -1, 1]])


def _status(fb: Feedback, status: str, pattern: str | None = None):
    assert isinstance(fb, Feedback)
    assert fb.status == status, fb.message
    if pattern is not None:
        assert re.search(pattern, fb.message), fb.message


def test_every_part_accepts_vibkits_own_answer_and_has_a_title():
    """Self-consistency (every part of every exercise): the expected value passes its own
    comparison.  The parts of the first eight exercises are exactly the ones their notebooks
    check (5 + 4 + 5 + 5 + 3 + 7 + 6 + 7 parts); every part a notebook checks exists."""
    ids = vx.exercise_ids()
    used = {pid for path in NOTEBOOKS
            for pid in re.findall(r'check\(\\?"(ex\d\d\.\w+)', path.read_text())}
    first = {i for i in ids if i[:4] <= "ex08"}
    assert len(ids) == len(set(ids)) and len(first) == 42
    assert first == {i for i in used if i[:4] <= "ex08"} and used <= set(ids)
    for pid in ids:
        part = vx._part(pid)
        e = part.expected()
        answer = {"ex04.why_D": "b"}.get(pid, e)
        _status(vx.check(pid, answer), "correct")
        assert vx.describe(pid) == part.title and part.title


def test_every_catalogued_mistake_gets_its_own_hint():
    """Each value in a part's mistake list is rejected with exactly its hint: no mistake
    coincides with the right answer, and no earlier entry shadows a later one."""
    n = 0
    for pid in vx.exercise_ids():
        for wrong, hint in vx._part(pid).mistakes():
            if callable(wrong):
                continue
            fb = vx.check(pid, wrong)
            assert fb.status == "incorrect" and fb.hints == (hint,), (pid, fb.message)
            n += 1
    assert n >= 40


# ---------------------------------------------------------------- exercise 01
def test_ex01_reference_and_mistakes():
    g = vx.given("ex01")
    m1, m2, m3 = g["masses"]
    k1, k2, k3 = g["springs"]
    k4 = g["k4"]
    x = np.array(g["x"])
    # reference: the tridiagonal chain matrix typed from the free-body diagrams
    K = np.array([[k1 + k2, -k2, 0], [-k2, k2 + k3, -k3], [0, -k3, k3]])
    M = np.diag([m1, m2, m3])
    _status(vx.check("ex01.M", M), "correct")
    _status(vx.check("ex01.M", M.tolist()), "correct")               # lists are fine
    _status(vx.check("ex01.K", K), "correct")
    Kf = K + np.diag([0, 0, k4])
    _status(vx.check("ex01.K_fixed", Kf), "correct")
    _status(vx.check("ex01.coupling", {"static": True, "inertia": False}), "correct")
    _status(vx.check("ex01.coupling", vk.coupling(vk.System(M, K))), "correct")
    stretch = np.diff(np.concatenate([[0.0], x]))
    V = 0.5 * np.sum(np.array([k1, k2, k3]) * stretch**2)          # energy spring by spring
    _status(vx.check("ex01.V", V), "correct")

    # typical mistakes
    _status(vx.check("ex01.M", [m1, m2, m3]), "invalid", r"diagonal only; .*np\.diag")
    _status(vx.check("ex01.M", np.diag([m3, m2, m1])), "incorrect", "reverse order")
    no_wall = K.copy()
    no_wall[0, 0] = k2
    _status(vx.check("ex01.K", no_wall), "incorrect", r"K\[0, 0\] = 800 N/m is k2 alone; .*wall spring k1")
    _status(vx.check("ex01.K", np.abs(K)), "incorrect", "off-diagonal entry has the wrong sign")
    _status(vx.check("ex01.K", np.diag([k1, k2, k3]) + (K - np.diag(np.diag(K)))), "incorrect",
            r"every spring attached to mass i")
    _status(vx.check("ex01.K", Kf), "incorrect", "free end")
    unsym = K.copy()
    unsym[0, 1] = -k1
    _status(vx.check("ex01.K", unsym), "incorrect", "must be symmetric")
    _status(vx.check("ex01.K", K[:2, :2]), "invalid", r"shape \(3, 3\); yours has shape \(2, 2\)")
    _status(vx.check("ex01.K_fixed", K), "incorrect", r"n \+ 1 = 4 springs")
    _status(vx.check("ex01.K_fixed", Kf / 1000), "incorrect", r"0\.001 times the expected")
    _status(vx.check("ex01.coupling", {"static": False, "inertia": False}), "incorrect",
            "statically")
    _status(vx.check("ex01.coupling", {"static": True, "inertia": True}), "incorrect",
            "no inertia")
    _status(vx.check("ex01.coupling", {"static": True}), "invalid", "lacks the key")
    _status(vx.check("ex01.coupling", {"static": "yes", "inertia": False}), "invalid", "True or False")
    _status(vx.check("ex01.V", 2 * V), "incorrect", "half of it")
    _status(vx.check("ex01.V", 0.5 * np.sum(np.array([k1, k2, k3]) * x**2)), "incorrect",
            r"stretches by x_i - x_\(i-1\)")


# ---------------------------------------------------------------- exercise 02
def test_ex02_printed_values_are_accepted():
    """The values the notebook quotes, omega = (0.44504, 1.24698, 1.80194) sqrt(k/m) (exact
    roots of lambda^3 - 5 lambda^2 + 6 lambda - 1, 5-6 digits), and 4-decimal printouts of the
    frequencies and modes, as the lecture notebooks print them (1.2470, 1.8019), are accepted;
    so is a rounding to 1.8025 (3e-4 relative off), inside the checker's 2e-3."""
    g = vx.given("ex02")
    s = np.sqrt(g["k"] / g["m"])
    lam = np.sort(np.roots([1.0, -5.0, 6.0, -1.0]).real)
    # quoted digits: half a unit of the 5th decimal (the roots are >= 2.7e-6 from a boundary)
    assert np.allclose(np.sqrt(lam), [0.44504, 1.24698, 1.80194], rtol=0, atol=5e-6)
    _status(vx.check("ex02.omega", s * np.array([0.44504, 1.24698, 1.80194])), "correct")
    _status(vx.check("ex02.omega", s * np.array([0.4450, 1.2470, 1.8019])), "correct")
    _status(vx.check("ex02.omega", s * np.array([0.44504, 1.2471, 1.8025])), "correct")
    X_printed = np.array([[1, 1, 1], [1.8019, 0.4450, -1.2470], [2.2470, -0.8019, 0.5550]])
    _status(vx.check("ex02.X_first", X_printed), "correct")


def test_ex02_closed_form_and_mistakes():
    g = vx.given("ex02")
    m, k = g["m"], g["k"]
    M, _K = _chain3_matrices(m, k)
    omega, X = _chain3_modes(m, k)          # reference: cubic frequency equation (np.roots)
    Xm = X / np.sqrt(np.diag(X.T @ M @ X))
    _status(vx.check("ex02.omega", omega), "correct")
    _status(vx.check("ex02.X_first", X), "correct")
    _status(vx.check("ex02.X_mass", Xm), "correct")
    _status(vx.check("ex02.X_mass", Xm * [1, -1, -1]), "correct")      # sign per column is free
    _status(vx.check("ex02.XtKX", np.diag(omega**2)), "correct")

    _status(vx.check("ex02.omega", omega / (2 * np.pi)), "incorrect", "given Hz")
    _status(vx.check("ex02.omega", omega**2), "incorrect", r"omega\^2")
    _status(vx.check("ex02.omega", omega[::-1]), "incorrect", "ascending order")
    _status(vx.check("ex02.omega", np.sort(1 / omega**2)), "incorrect", "dynamical matrix")
    _status(vx.check("ex02.omega", omega / np.sqrt(k / m)), "incorrect", r"multiply by sqrt\(k/m\) = 20")
    _status(vx.check("ex02.omega", omega[:2]), "invalid", r"shape \(3,\)")
    _status(vx.check("ex02.X_first", X.T), "incorrect", "in rows")
    _status(vx.check("ex02.X_first", Xm), "incorrect", "first component of each mode to be 1")
    _status(vx.check("ex02.X_first", X / X[-1]), "incorrect", "last component")
    _status(vx.check("ex02.X_first", X[:, [1, 0, 2]]), "incorrect", "ascending frequency order")
    bad = X.copy()
    bad[:, 1] = [1.0, 0.5, -0.5]
    _status(vx.check("ex02.X_first", bad), "incorrect", r"column\(s\) 2 do not match.*1, 3 are right")
    _status(vx.check("ex02.X_first", X[:, 0]), "incorrect", "you gave one vector")
    _status(vx.check("ex02.X_mass", X), "incorrect", r"first component 1 but not unit modal mass")
    _status(vx.check("ex02.X_mass", X / np.linalg.norm(X, axis=0)), "incorrect", "unit length")
    _status(vx.check("ex02.X_mass", X / np.diag(X.T @ M @ X)), "incorrect", "square root")
    _status(vx.check("ex02.XtKX", np.diag(omega)), "incorrect", r"not diag\(omega\)")
    _status(vx.check("ex02.XtKX", np.eye(3)), "incorrect", "identity")


# ---------------------------------------------------------------- exercise 03
def _ex03_reference():
    """A_i, phi_i for x = sum A_i X_i cos(omega_i t - phi_i) from the closed-form modes."""
    g = vx.given("ex03")
    omega, X = _chain3_modes(g["m"], g["k"])
    x0 = np.array([g["x10"], 0, 0])
    out = {}
    for case, x0, v0 in (("a", x0, np.zeros(3)),
                         ("b", np.array([g["x10"], 0, g["x30"]]), np.array([0, 0, g["v30"]]))):
        c = np.linalg.solve(X, x0)
        s = np.linalg.solve(X, v0) / omega
        out[case] = (np.hypot(c, s), np.arctan2(s, c))
    return g, omega, X, out


def test_ex03_textbook_and_direct_integration():
    from scipy.integrate import solve_ivp

    g, omega, X, ref = _ex03_reference()
    # textbook (Patel's MDOF lecture notes): A = (0.1076, 0.5431, 0.3493) x10, phi = 0
    _status(vx.check("ex03.A", g["x10"] * np.array([0.1076, 0.5431, 0.3493])), "correct")
    _status(vx.check("ex03.phi", [0.0, 0.0, 0.0]), "correct")
    A_b, phi_b = ref["b"]
    _status(vx.check("ex03.A_b", A_b), "correct")
    _status(vx.check("ex03.phi_b", phi_b), "correct")
    _status(vx.check("ex03.phi_b", phi_b + 2 * np.pi), "correct")      # angles modulo 2 pi
    # x(t1): direct numerical integration of M x'' + K x = 0 (DOP853, rtol 1e-11), compared
    # with the checker at its 2e-3; the integration itself agrees with the modal sum to 1e-8
    # (DOP853 at rtol 1e-11 over 1.4 periods of the fastest mode: measured 5e-12 relative)
    M, K = _chain3_matrices(g["m"], g["k"])
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), np.zeros((3, 3))]])
    y0 = np.concatenate([[g["x10"], 0, g["x30"]], [0, 0, g["v30"]]])
    sol = solve_ivp(lambda t, y: A @ y, (0, g["t1"]), y0, method="DOP853", rtol=1e-11, atol=1e-14)
    x_direct = sol.y[:3, -1]
    x_modal = X @ (A_b * np.cos(omega * g["t1"] - phi_b))
    assert np.allclose(x_direct, x_modal, rtol=1e-8, atol=1e-12)
    _status(vx.check("ex03.x_t1", x_direct), "correct")


def test_ex03_mistakes():
    g, omega, X, ref = _ex03_reference()
    A, _ = ref["a"]
    A_b, phi_b = ref["b"]
    Xm = X / np.sqrt(np.diag(X.T @ X) * g["m"])
    _status(vx.check("ex03.A", A / g["x10"]), "incorrect", "multiply by x10")
    _status(vx.check("ex03.A", np.linalg.solve(Xm, [g["x10"], 0, 0])), "incorrect", "mass-normalised modes")
    _status(vx.check("ex03.A", np.linalg.solve(X.T, [g["x10"], 0, 0])), "incorrect", r"X\^T A = x\(0\)")
    _status(vx.check("ex03.phi", np.full(3, np.pi / 2)), "incorrect", r"A sin\(omega t \+ phi\)")
    _status(vx.check("ex03.phi", [0.3, 0.0, 0.0]), "incorrect", r"phi\[0\]")
    _status(vx.check("ex03.phi_b", -phi_b), "incorrect", "wrong sign")
    _status(vx.check("ex03.phi_b", np.degrees(phi_b)), "incorrect", "degrees")
    _status(vx.check("ex03.A_b", A), "incorrect", r"case \(a\)")
    c = np.linalg.solve(X, [g["x10"], 0, g["x30"]])
    d = np.linalg.solve(X, [0, 0, g["v30"]])
    _status(vx.check("ex03.A_b", np.hypot(c, d)), "incorrect", "divided by omega_i")
    t1 = g["t1"]
    _status(vx.check("ex03.x_t1", X @ (A_b * np.cos(omega / (2 * np.pi) * t1 - phi_b))), "incorrect", "hertz")
    _status(vx.check("ex03.x_t1", X @ (A_b * np.cos(omega * t1 + phi_b))), "incorrect", "wrong sign")
    _status(vx.check("ex03.x_t1", X @ (A * np.cos(omega * t1))), "incorrect", r"case \(a\)")


# ---------------------------------------------------------------- exercise 04
def test_ex04_closed_form_and_mistakes():
    g = vx.given("ex04")
    m, k, v1 = g["m"], g["k"], g["v1"]
    K = k * np.array([[1.0, -1, 0], [-1, 2, -1], [0, -1, 1]])
    omega = np.array([0.0, np.sqrt(k / m), np.sqrt(3 * k / m)])   # lecture's closed form
    _status(vx.check("ex04.K", K), "correct")
    _status(vx.check("ex04.omega", omega), "correct")
    _status(vx.check("ex04.omega", omega + [1e-7, 0, 0]), "correct")   # rounding-level zero
    _status(vx.check("ex04.rigid", [-2.0, -2.0, -2.0]), "correct")     # any non-zero scaling
    _status(vx.check("ex04.why_D", " (B) "), "correct")
    _status(vx.check("ex04.drift", v1 / 3), "correct")                # momentum / total mass

    _status(vx.check("ex04.K", K + np.diag([k, 0, 0])), "incorrect", "wall")
    _status(vx.check("ex04.K", K + np.diag([k, 0, k])), "incorrect", "no walls")
    _status(vx.check("ex04.omega", omega[1:]), "incorrect", r"rigid-body mode\(s\) with omega = 0 are missing")
    _status(vx.check("ex04.omega", omega / (2 * np.pi)), "incorrect", "Hz")
    _status(vx.check("ex04.rigid", [1.0, 0.0, -1.0]), "incorrect", "elastic mode")
    _status(vx.check("ex04.rigid", [1.0, 2.0, 3.0]), "incorrect", "K x = 0")
    _status(vx.check("ex04.why_D", "a"), "incorrect", "positive definite")
    _status(vx.check("ex04.why_D", "d"), "incorrect", "real")
    _status(vx.check("ex04.why_D", "e"), "invalid", "one of the letters 'a', 'b', 'c', 'd'")
    _status(vx.check("ex04.why_D", 2), "invalid", "as a string")
    _status(vx.check("ex04.drift", v1), "incorrect", "car 1 alone")
    _status(vx.check("ex04.drift", m * v1), "incorrect", "momentum")


# ---------------------------------------------------------------- exercise 05
def test_ex05_direct_solution_and_mistakes():
    g = vx.given("ex05")
    M, K = _chain3_matrices(g["m"], g["k"])
    omega, X = _chain3_modes(g["m"], g["k"])
    Xm = X / np.sqrt(np.diag(X.T @ M @ X))
    F = np.array([0.0, 0.0, g["F0"]])
    W = g["Omega"]
    # reference: modal superposition over the closed-form modes (the checker solves directly)
    X_ref = Xm @ ((Xm.T @ F) / (omega**2 - W**2))
    _status(vx.check("ex05.X", X_ref), "correct")
    X1 = Xm[:, 0] * (Xm[:, 0] @ F) / (omega[0] ** 2 - W**2)
    _status(vx.check("ex05.X_1mode", X1), "correct")
    C = g["alpha"] * M + g["beta"] * K
    Xd = np.linalg.solve(K - omega[0] ** 2 * M + 1j * omega[0] * C, F)
    _status(vx.check("ex05.X_damped", Xd), "correct")

    _status(vx.check("ex05.X", np.linalg.solve(K - W * M, F)), "incorrect", r"Omega instead of Omega\^2")
    _status(vx.check("ex05.X", np.linalg.solve(K, F)), "incorrect", "static deflection")
    _status(vx.check("ex05.X", np.linalg.solve(K - W**2 * M, F[::-1])), "incorrect", "not on mass 1")
    _status(vx.check("ex05.X", np.linalg.solve(K - (2 * np.pi * W) ** 2 * M, F)), "incorrect",
            "already in rad/s")
    _status(vx.check("ex05.X", np.linalg.solve(K + W**2 * M, F)), "incorrect", "sign of the inertia")
    X1_first = X[:, 0] * (X[:, 0] @ F) / (omega[0] ** 2 - W**2)
    _status(vx.check("ex05.X_1mode", X1_first), "incorrect", "divide by the modal mass")
    _status(vx.check("ex05.X_1mode", X_ref), "incorrect", "keep only mode 1")
    _status(vx.check("ex05.X_damped", np.conj(Xd)), "incorrect", "complex conjugate")
    C_swapped = g["alpha"] * K + g["beta"] * M
    _status(vx.check("ex05.X_damped", np.linalg.solve(K - omega[0] ** 2 * M + 1j * omega[0] * C_swapped, F)),
            "incorrect", "swapped alpha and beta")
    _status(vx.check("ex05.X", Xd), "invalid", "complex")        # complex where real is asked


# ---------------------------------------------------------------- specific hints (review findings)
def test_ex02_unsorted_and_unnormalised_eig_output_gets_both_hints():
    """np.linalg.eig(M^-1 K) returns unit-length columns in LAPACK's order (here descending):
    both problems are reported, with the modal masses X_r^T M X_r = m = 10 kg (unit-length
    columns, M = m I)."""
    g = vx.given("ex02")
    M, K = _chain3_matrices(g["m"], g["k"])
    omega, X = _chain3_modes(g["m"], g["k"])
    V = (X / np.linalg.norm(X, axis=0))[:, [2, 0, 1]]     # unit length, not ascending
    fb = vx.check("ex02.X_mass", V)
    _status(fb, "incorrect", "not in ascending frequency order")
    assert len(fb.hints) == 2 and re.search(r"modal masses X_r\^T M X_r are 10, 10, 10, not 1", fb.hints[1])
    lam, W = np.linalg.eig(np.linalg.solve(M, K))          # the real thing, whatever its order
    _status(vx.check("ex02.X_mass", W[:, np.argsort(lam)] * np.sqrt(1 / g["m"])), "correct")
    fb = vx.check("ex02.X_mass", W)                        # eig's own output, unsorted or not
    assert any("10, 10, 10" in h for h in fb.hints), fb.message
    assert any("ascending" in h for h in fb.hints) == (not np.all(np.diff(lam) > 0)), fb.message
    # rows and order and scaling: three hints
    fb = vx.check("ex02.X_mass", V.T)
    assert fb.status == "incorrect" and len(fb.hints) == 3 and "in rows" in fb.hints[0], fb.message
    # order only, right scaling: one hint
    Xm = X / np.sqrt(np.diag(X.T @ M @ X))
    fb = vx.check("ex02.X_mass", Xm[:, [1, 0, 2]])
    assert fb.status == "incorrect" and len(fb.hints) == 1 and "ascending" in fb.hints[0], fb.message
    # order and first-component scaling asked for: order hint only when X[0] = 1 already
    fb = vx.check("ex02.X_first", X[:, [2, 1, 0]])
    assert len(fb.hints) == 1 and "ascending" in fb.hints[0], fb.message
    fb = vx.check("ex02.X_first", Xm[:, [2, 1, 0]])
    assert len(fb.hints) == 2 and "divide each column by its first entry" in fb.hints[1], fb.message


def test_ex03_case_b_catches_the_arctan_slip():
    """Case (b) is chosen so that c_1 = A_1 cos(phi_1) < 0 (closed-form modes): np.arctan(s/c)
    is then off by pi in mode 1 (compared modulo 2 pi) and gets its own hint; arctan2 passes."""
    g, omega, X, ref = _ex03_reference()
    c = np.linalg.solve(X, [g["x10"], 0, g["x30"]])
    s = np.linalg.solve(X, [0, 0, g["v30"]]) / omega
    assert c[0] < 0 < c[1] and c[2] > 0                   # the data make the quadrant matter
    phi_atan = np.arctan(s / c)
    A_b, phi_b = ref["b"]
    # arctan and arctan2 of the same s, c: a few ulps of pi apart (~1e-15; measured 0)
    assert abs(abs(phi_atan[0] - phi_b[0]) - np.pi) < 1e-12
    assert np.allclose(phi_atan[1:], phi_b[1:], rtol=1e-12, atol=1e-15)
    _status(vx.check("ex03.phi_b", phi_b), "correct")
    _status(vx.check("ex03.phi_b", phi_atan), "incorrect", r"np\.arctan\(s / c\) loses the quadrant: "
            r"for mode\(s\) 1 .*np\.arctan2\(s, c\)")
    _status(vx.check("ex03.phi_b", phi_atan + 2 * np.pi), "incorrect", "loses the quadrant")
    # x(t1) with the arctan phases (and A >= 0) is wrong and says why
    x_atan = X @ (A_b * np.cos(omega * g["t1"] - phi_atan))
    _status(vx.check("ex03.x_t1", x_atan), "incorrect", r"arctan instead of np\.arctan2")
    # signed amplitudes with the arctan phases reproduce the motion, but A must be >= 0
    A_signed = c / np.cos(phi_atan)
    assert A_signed[0] < 0 and np.allclose(np.abs(A_signed), A_b, rtol=1e-12, atol=0)   # ulps apart
    _status(vx.check("ex03.A_b", A_signed), "incorrect", r"A >= 0; put the sign into phi")
    _status(vx.check("ex03.x_t1", X @ (A_signed * np.cos(omega * g["t1"] - phi_atan))), "correct")


def test_ex03_negative_amplitudes_and_mass_normalised_modes():
    g, omega, X, ref = _ex03_reference()
    A, _ = ref["a"]
    A_b, _ = ref["b"]
    M, _K = _chain3_matrices(g["m"], g["k"])
    _status(vx.check("ex03.A", A), "correct")
    fb = vx.check("ex03.A", -A)
    assert fb.status == "incorrect" and fb.hints == (fb.hints[0],) and fb.hints[0].startswith(
        "A >= 0; put the sign into phi"), fb.message
    fb = vx.check("ex03.A_b", A_b * [1, -1, 1])
    assert fb.hints[0].startswith("A >= 0; put the sign into phi") and len(fb.hints) == 1
    fb = vx.check("ex03.A_b", A_b * [1, -2, 1])               # wrong sign and wrong size
    _status(fb, "incorrect", r"A >= 0; .*\|A\| does not match either")
    # mass-normalised modes (reference: closed-form modes scaled to X_r^T M X_r = 1)
    Xm = X / np.sqrt(np.diag(X.T @ M @ X))
    cm = np.linalg.solve(Xm, [g["x10"], 0, g["x30"]])
    sm = np.linalg.solve(Xm, [0, 0, g["v30"]]) / omega
    _status(vx.check("ex03.A_b", np.hypot(cm, sm)), "incorrect", r"mass-normalised modes .*first component 1")
    # phases: positive scaling (own mass normalisation) leaves them right; the columns of
    # vk.modes' mass-normalised modes that point the other way move theirs by pi
    _status(vx.check("ex03.phi_b", np.arctan2(sm, cm)), "correct")
    flips = np.sign(vk.modes(vk.models.three_dof_chain(g["m"], g["k"])).shapes[0])
    assert np.any(flips < 0)          # vibkit's sign convention flips at least one mode here
    c_f = np.linalg.solve(Xm * flips, [g["x10"], 0, g["x30"]])
    s_f = np.linalg.solve(Xm * flips, [0, 0, g["v30"]]) / omega
    mode = ", ".join(str(i + 1) for i in np.flatnonzero(flips < 0))
    _status(vx.check("ex03.phi_b", np.arctan2(s_f, c_f)), "incorrect",
            rf"mass-normalised modes .*mode\(s\) {mode} point the other way")


def test_ex04_rounding_nan_and_zero_vector():
    """sqrt of the rigid mode's rounding-level eigenvalue (-1e-15) is NaN: the hint says to clip
    it; a zero vector is not a mode.  The clipped answer is accepted (closed form 0, sqrt(k/m),
    sqrt(3k/m))."""
    g = vx.given("ex04")
    m, k = g["m"], g["k"]
    lam = np.array([-1e-15, k / m, 3 * k / m])
    with np.errstate(invalid="ignore"):
        omega_nan = np.sqrt(lam)
    _status(vx.check("ex04.omega", omega_nan), "invalid",
            r"NaN \(entry 0\).*clip .*to 0 \(np\.clip\(lam, 0, None\) or np\.maximum\(lam, 0\)\) "
            "before the square root")
    _status(vx.check("ex04.omega", np.sqrt(np.clip(lam, 0, None))), "correct")
    _status(vx.check("ex04.omega", np.sqrt(np.maximum(lam, 0))), "correct")
    _status(vx.check("ex04.omega", [np.inf, 5.0, 8.66]), "invalid", "division by zero")
    _status(vx.check("ex01.K", [[np.nan] * 3] * 3), "invalid", "division by zero")   # not a frequency
    _status(vx.check("ex04.rigid", [0.0, 0.0, 0.0]), "incorrect", "a zero vector is not a mode")
    _status(vx.check("ex04.rigid", [1.0, 1.0, 1.0]), "correct")
    _status(vx.check("ex02.X_first", np.zeros((3, 3))), "incorrect", r"column\(s\) 1, 2, 3 of X are zero")


def test_ex05_hz_magnitude_and_missing_omega_in_damping():
    """References: direct solves of the closed-form matrices (as in the test above)."""
    g = vx.given("ex05")
    M, K = _chain3_matrices(g["m"], g["k"])
    omega, _X = _chain3_modes(g["m"], g["k"])
    F = np.array([0.0, 0.0, g["F0"]])
    W = g["Omega"]
    _status(vx.check("ex05.X", np.linalg.solve(K - W**2 * M, F)), "correct")
    _status(vx.check("ex05.X", np.linalg.solve(K - (W / (2 * np.pi)) ** 2 * M, F)), "incorrect",
            r"Omega in hertz \(Omega / 2 pi = 2\.387\).*Omega = 15 rad/s")
    C = g["alpha"] * M + g["beta"] * K
    w1 = omega[0]
    Xd = np.linalg.solve(K - w1**2 * M + 1j * w1 * C, F)
    _status(vx.check("ex05.X_damped", Xd), "correct")
    _status(vx.check("ex05.X_damped", np.abs(Xd)), "incorrect", r"magnitudes \|X_i\| only")
    _status(vx.check("ex05.X_damped", Xd.real), "incorrect", r"Re\(X\) only")
    _status(vx.check("ex05.X_damped", np.linalg.solve(K - w1**2 * M + 1j * C, F)), "incorrect",
            r"i Omega C .*you left out Omega")


def test_every_detected_problem_is_reported():
    """Catalogued slips are collected, not only the first: a predicate and a value both
    matching give both hints, each once."""
    from vibkit.exercise_data.parts import Part

    part = Part("exXX.v", "v", "array", expected=lambda: np.array([1.0, 2.0]), symbol="v",
                mistakes=lambda: [(np.array([2.0, 4.0]), "doubled"),
                                  (lambda a: bool(np.all(a > 1.5)), "too big"),
                                  (lambda a: bool(np.all(a > 1.5)), "too big")])
    assert part.check([2.0, 4.0]).hints == ("doubled", "too big")
    assert part.check([3.0, 3.0]).hints == ("too big",)
    assert part.check([1.0, 2.0]).correct


def test_wrong_shape_against_a_non_square_matrix_is_feedback():
    """A vector where a 3 x 2 matrix is expected gets a shape message (it raised a numpy
    broadcasting error while looking for a diagonal-only answer, which needs a square matrix)."""
    from vibkit.exercise_data.parts import Part

    part = Part("exXX.Y", "Y", "array", expected=lambda: np.arange(6.0).reshape(3, 2) + 1, symbol="Y")
    fb = part.check([1.0, 2.0, 3.0])
    assert not fb.correct and "must have shape (3, 2)" in str(fb)
    square = Part("exXX.D", "D", "array", expected=lambda: np.diag([1.0, 2.0, 3.0]), symbol="D")
    assert "diagonal only" in str(square.check([1.0, 2.0, 3.0]))


# ---------------------------------------------------------------- exercise 06
def test_ex06_closed_forms_lagrange_and_mistakes():
    import sympy as sp
    from vibkit import symbolic as vs

    g = vx.given("ex06")
    m, J, l1, l2, k1, k2 = (g[n] for n in ("m", "J", "l1", "l2", "k1", "k2"))
    l = l1 + l2
    # closed forms from T and V written out by hand
    M_cg = np.diag([m, J])
    K_cg = np.array([[k1 + k2, k2 * l2 - k1 * l1], [k2 * l2 - k1 * l1, k1 * l1**2 + k2 * l2**2]])
    M_end = np.array([[m, m * l1], [m * l1, J + m * l1**2]])
    K_end = np.array([[k1 + k2, k2 * l], [k2 * l, k2 * l**2]])
    for pid, ref in (("ex06.M_cg", M_cg), ("ex06.K_cg", K_cg), ("ex06.M_end", M_end),
                     ("ex06.K_end", K_end)):
        _status(vx.check(pid, ref), "correct")
    # a sympy Matrix from Lagrange's equations, numbers substituted, is accepted as it is
    t = sp.Symbol("t")
    y1, th = sp.Function("y1")(t), sp.Function("theta")(t)
    yG = y1 + sp.nsimplify(l1) * th
    T = sp.nsimplify(m) * yG.diff(t) ** 2 / 2 + sp.nsimplify(J) * th.diff(t) ** 2 / 2
    Ms, _, Ks = vs.lagrange(T, k1 * y1**2 / 2 + k2 * (y1 + sp.nsimplify(l) * th) ** 2 / 2, [y1, th])
    _status(vx.check("ex06.M_end", Ms), "correct")
    _status(vx.check("ex06.K_end", Ks), "correct")
    # textbook car model: omega = 5.8593, 9.4341 rad/s
    _status(vx.check("ex06.omega", [5.8593, 9.4341]), "correct")
    _status(vx.check("ex06.coupling_cg", {"static": True, "inertia": False}), "correct")
    _status(vx.check("ex06.coupling_end", {"static": True, "inertia": True}), "correct")

    _status(vx.check("ex06.M_cg", np.diag([J, m])), "incorrect", r"order of the coordinates")
    _status(vx.check("ex06.M_cg", np.diag([m, J + m * l1**2])), "incorrect", "already the moment of inertia")
    _status(vx.check("ex06.M_cg", M_end), "incorrect", "no cross term")
    _status(vx.check("ex06.coupling_cg", {"static": True, "inertia": True}), "incorrect", "no inertia coupling")
    _status(vx.check("ex06.coupling_end", {"static": False, "inertia": True}), "incorrect", "statically")
    _status(vx.check("ex06.omega", np.array([5.8593, 9.4341]) ** 2), "incorrect", r"omega\^2")
    msym = sp.Symbol("m")
    _status(vx.check("ex06.M_cg", sp.Matrix([[msym, 0], [0, J]])), "invalid", "symbols m")
    _status(vx.check("ex06.K_cg", K_cg * [[1, -1], [-1, 1]]), "incorrect", "sign of the coupling")
    _status(vx.check("ex06.K_cg", np.diag(np.diag(K_cg))), "incorrect", "not diagonal here")
    _status(vx.check("ex06.K_cg", np.array([[k1 + k2, K_cg[0, 1]], [K_cg[0, 1], k1 * l1 + k2 * l2]])),
            "incorrect", "lever arm")
    _status(vx.check("ex06.M_end", [[m, m * l1], [m * l1, J]]), "incorrect", "parallel-axis")
    _status(vx.check("ex06.M_end", np.diag([m, J + m * l1**2])), "incorrect", "inertia-coupling")
    _status(vx.check("ex06.M_end", M_cg), "incorrect", "coordinates at G")
    _status(vx.check("ex06.K_end", [[k1 + k2, k2 * l2], [k2 * l2, k2 * l2**2]]), "incorrect", r"l1 \+ l2")
    _status(vx.check("ex06.K_end", K_cg), "incorrect", "coordinates at G")
    _status(vx.check("ex06.coupling_end", {"static": True, "inertia": False}), "incorrect", "m l1")
    _status(vx.check("ex06.coupling_cg", {"static": False, "inertia": False}), "incorrect", "statically")
    _status(vx.check("ex06.omega", np.array([5.8593, 9.4341]) / (2 * np.pi)), "incorrect", "Hz")


# ---------------------------------------------------------------- exercise 07 (MSTMM)
def test_ex07_transfer_matrices_closed_forms_and_mistakes():
    g = vx.given("ex07")
    m1, m2, k1, k2, w = (g[n] for n in ("m1", "m2", "k1", "k2", "omega"))
    # element rules typed from the statement: X_O = X_I - Qx/k, Qx_O = Qx_I + m w^2 X
    Uk = [np.array([[1.0, -1.0 / k], [0.0, 1.0]]) for k in (k1, k2)]
    Um = [np.array([[1.0, 0.0], [m * w**2, 1.0]]) for m in (m1, m2)]
    U_all = Um[1] @ Uk[1] @ Um[0] @ Uk[0]
    _status(vx.check("ex07.U_k1", Uk[0]), "correct")
    _status(vx.check("ex07.U_m1", Um[0]), "correct")
    _status(vx.check("ex07.U_all", U_all), "correct")
    # entries of different units are compared one by one: a sign error in -1/k (1e-3 against
    # entries of 1) must not pass as a small error
    _status(vx.check("ex07.U_k1", [[1.0, 1.0 / k1], [0.0, 1.0]]), "incorrect", "compressed spring")
    _status(vx.check("ex07.U_k1", [[1.0, -k1], [0.0, 1.0]]), "incorrect", "flexibility 1/k")
    _status(vx.check("ex07.U_k1", [[1.0, -1.0005 / k1], [0.0, 1.0]]), "correct")   # 5e-4 relative
    _status(vx.check("ex07.U_m1", [[1.0, 0.0], [m1 * w, 1.0]]), "incorrect", "square omega")
    _status(vx.check("ex07.U_m1", [[1.0, 0.0], [-m1 * w**2, 1.0]]), "incorrect", "Newton")
    _status(vx.check("ex07.U_all", Uk[0] @ Um[0] @ Uk[1] @ Um[1]), "incorrect", "wrong order")
    _status(vx.check("ex07.U_all", U_all + [[0, 1e-4], [0, 0]]), "incorrect", r"U_all\[0, 1\]")


def test_ex07_frequencies_against_classic_matrices_and_textbook():
    g = vx.given("ex07")
    # second method: det(K - w^2 M) = 0 of the same chain in closed form; here
    # w^2 = 250 and 1000 exactly (m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0)
    a, b, c = g["m1"] * g["m2"], -(g["m1"] * g["k2"] + g["m2"] * (g["k1"] + g["k2"])), g["k1"] * g["k2"]
    w2 = np.sort(np.roots([a, b, c]))
    assert np.allclose(w2, [250.0, 1000.0], rtol=1e-12, atol=0)   # np.roots: a few ulps (measured 0)
    _status(vx.check("ex07.omega", np.sqrt(w2)), "correct")
    _status(vx.check("ex07.omega", [np.sqrt((g["k1"] + g["k2"]) / g["m1"])]), "incorrect", r"U_all\[1, 1\]")
    _status(vx.check("ex07.omega", np.sqrt(w2) / (2 * np.pi)), "incorrect", "Hz")
    # cantilever, textbook beta_r L = 1.8751, 4.6941, 7.8548 (4 decimals)
    s = np.sqrt(g["EI"] / (g["rhoA"] * g["L"] ** 4))
    bl = np.array([1.8751, 4.6941, 7.8548])
    _status(vx.check("ex07.beam_omega", bl**2 * s), "correct")
    _status(vx.check("ex07.beam_omega", bl * s), "incorrect", r"square beta_r L")
    _status(vx.check("ex07.beam_omega", (np.arange(1, 4) * np.pi) ** 2 * s), "incorrect", "pinned-pinned")
    # count below 1000 rad/s: omega_2 = 495.9 < 1000 < omega_3 = 1388.5
    assert bl[1] ** 2 * s < g["omega_star"] < bl[2] ** 2 * s
    _status(vx.check("ex07.count", 2), "correct")
    _status(vx.check("ex07.count", 2.5), "incorrect", "whole number")
    _status(vx.check("ex07.count", 4), "incorrect", "Count the omega_r")   # no "twice" hint
    assert "twice" not in vx.check("ex07.count", 4).message


# ---------------------------------------------------------------- bad input, API
@pytest.mark.parametrize("answer, pattern", [
    ("K", "got a str"),
    ({"a": 1}, "got a dict"),
    ([[1.0, 2.0], [3.0]], "same length"),
    ([[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]], "NaN or infinity"),
    (np.eye(3) * (1 + 1j), "complex"),
    (vk.chain([1.0], [1.0]), "not a whole System"),
    (print, "got a builtin_function_or_method"),
])
def test_bad_answers_are_invalid_with_a_message(answer, pattern):
    _status(vx.check("ex01.K", answer), "invalid", pattern)


def test_scalar_parts_reject_arrays_and_unanswered_placeholders():
    _status(vx.check("ex01.V", [1.0, 2.0]), "invalid", r"single number .*J.*shape \(2,\)")
    _status(vx.check("ex01.V", np.array([[0.28]])), "correct")
    for pid in vx.exercise_ids():
        _status(vx.check(pid, ...), "unanswered", "replace the placeholder `...`")
        _status(vx.check(pid, None), "unanswered")


def test_unknown_ids_raise_option_error():
    with pytest.raises(OptionError, match=r"exercise_id must be one of 'ex01.M', .*got 'ex01.k'"):
        vx.check("ex01.k", 1.0)
    with pytest.raises(OptionError, match="exercise_id must be one of"):
        vx.check(3, 1.0)
    with pytest.raises(OptionError, match=r"exercise must be one of 'ex01', .*got 'ex9'"):
        vx.exercise_ids("ex9")
    with pytest.raises(OptionError, match="exercise must be one of"):
        vx.given("nope")
    with pytest.raises(OptionError, match=r"answers must be a dict"):
        vx.check_all([("ex01.V", 1.0)])


_ANSWERS = st.one_of(
    st.none(), st.just(...), st.booleans(), st.integers(-10, 10), st.floats(allow_nan=True),
    st.text(max_size=5), st.lists(st.floats(-1e3, 1e3), max_size=5),
    st.lists(st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=3), max_size=3),
    st.dictionaries(st.sampled_from(["static", "inertia", "x"]), st.booleans()),
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(pid=st.sampled_from(vx.exercise_ids()), answer=_ANSWERS)
def test_checks_never_raise_and_are_deterministic(pid, answer):
    """Any answer gives a Feedback with a valid status; checking twice prints the same text."""
    fb = vx.check(pid, answer)
    assert fb.status in STATUSES and fb.message.startswith(f"[{pid}]")
    assert vx.check(pid, answer).message == fb.message
    assert fb.correct == (fb.status == "correct")


def test_feedback_and_report_display():
    fb = vx.check("ex04.why_D", "a")
    assert repr(fb) == str(fb) == fb.message
    assert fb.message.splitlines()[0] == "[ex04.why_D] why D = K^-1 M cannot be used here: not right yet."
    html = fb._repr_html_()
    assert "K^-1 M" in html and "<li>" in html and "#b00020" in html
    tricky = Feedback("x", "a <b> & c", "invalid", ("1 < 2",))
    assert "a &lt;b&gt; &amp; c" in tricky._repr_html_() and "1 &lt; 2" in tricky._repr_html_()
    with pytest.raises(ValueError, match="status must be one of"):
        Feedback("x", "t", "maybe")
    r = vx.check_all({"ex04.why_D": "b", "ex04.drift": ..., "ex04.K": "oops"})
    assert isinstance(r, Report) and len(r) == 3 and not r.correct
    assert (r.n_correct, r.n_answered) == (1, 2)
    assert r.message.splitlines()[-1] == "1 of 3 parts correct (2 answered)."
    assert "<table>" in r._repr_html_() and [f.exercise for f in r] == ["ex04.why_D", "ex04.drift", "ex04.K"]


def test_given_returns_a_copy():
    g = vx.given("ex01")
    g["masses"] = (0.0,)
    assert vx.given("ex01")["masses"] == (2.0, 1.0, 1.5)


# ---------------------------------------------------------------- student versions
def _src(cell) -> str:
    s = cell["source"]
    return "".join(s) if isinstance(s, list) else s


def _solution_lines(nb) -> set[str]:
    """Non-trivial lines inside solution / hidden-test blocks that occur nowhere else."""
    inside, outside, state = set(), set(), False
    for cell in nb["cells"]:
        for line in _src(cell).splitlines():
            s = line.strip()
            if s.startswith("### BEGIN"):
                state = True
            elif s.startswith("### END"):
                state = False
            elif s and not s.startswith("#"):
                (inside if state else outside).add(s)
    return inside - outside


def test_exercise_notebooks_exist():
    names = [p.name for p in NOTEBOOKS]
    assert len(names) >= 6, names
    assert all(re.match(r"^\d{2}_[a-z0-9_]+\.ipynb$", n) for n in names), names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_solved_notebook_structure(path):
    """Template (title, goals, try changing, summary, checks cell with asserts), executed in
    order without errors or stderr, stable print options, explicit backend for figures."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    cells = nb["cells"]
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    assert cells[0]["cell_type"] == "markdown" and _src(cells[0]).startswith("# Exercise ")
    headings = "\n".join(_src(c) for c in cells if c["cell_type"] == "markdown")
    for words in ("Learning goals", "Try changing", "Summary", "Checks"):
        assert re.search(rf"^#+ .*{words}", headings, re.MULTILINE), words
    assert cells[-1]["cell_type"] == "code" and "assert report.correct" in _src(cells[-1])
    code_cells = [c for c in cells if c["cell_type"] == "code"]
    assert [c["execution_count"] for c in code_cells] == list(range(1, len(code_cells) + 1))
    first = _src(code_cells[0])
    assert "np.set_printoptions(precision=6, suppress=True)" in first
    if any(".plot" in _src(c) for c in code_cells):
        assert first.startswith("%matplotlib inline")
    for c in code_cells:
        for o in c["outputs"]:
            assert o["output_type"] != "error" and o.get("name") != "stderr", _src(c)
            assert "image/svg+xml" not in o.get("data", {})
    assert path.stat().st_size < 300_000


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_student_version_has_no_solutions(path, tmp_path):
    solved = json.loads(path.read_text(encoding="utf-8"))
    dest = write_student_version(path, tmp_path)
    student = json.loads(dest.read_text(encoding="utf-8"))
    assert json.loads(path.read_text(encoding="utf-8")) == solved           # source untouched
    text = "\n".join(_src(c) for c in student["cells"])
    assert "BEGIN SOLUTION" not in text and "END SOLUTION" not in text and "HIDDEN TESTS" not in text
    secret = _solution_lines(solved)
    assert secret, "a solved notebook must contain solutions"
    leaked = [s for s in secret if s in {ln.strip() for ln in text.splitlines()}]
    assert not leaked, f"solution lines left in the student version: {leaked}"
    assert "assert" not in _src(student["cells"][-1]), "hidden tests must be removed"
    for c_solved, c_student in zip(solved["cells"], student["cells"], strict=True):
        if c_student["cell_type"] == "code":
            assert c_student["outputs"] == [] and c_student["execution_count"] is None
            if "### BEGIN SOLUTION" in _src(c_solved):
                assert "= ...  # YOUR CODE HERE" in _src(c_student)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_solved_notebook_outputs_show_correct_checks(path):
    """Every stored check output of the committed solved notebook says 'correct', and every
    part of the exercise is checked in the notebook."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    checked = set()
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":      # markdown may suggest a check to try
            continue
        src = _src(cell)
        for pid in re.findall(r'vx\.check\("([^"]+)"', src):
            checked.add(pid)
            texts = ["".join(o["data"]["text/plain"]) for o in cell["outputs"] if "data" in o]
            assert texts and all(f"[{pid}]" in t and ": correct." in t for t in texts), (pid, texts)
    exercise = next(iter(checked)).split(".")[0]
    assert checked == set(vx.exercise_ids(exercise))
    last = "".join("".join(o.get("text", "")) for o in nb["cells"][-1]["outputs"])
    n = len(vx.exercise_ids(exercise))
    assert f"{n} of {n} parts correct ({n} answered)." in last


@pytest.mark.slow
def test_student_versions_run_and_report_not_answered(tmp_path):
    """Execute every student version (nbclient, one kernel each): no cell fails, every check
    says 'not answered yet'."""
    import nbformat
    from nbclient import NotebookClient

    for path in NOTEBOOKS:
        dest = write_student_version(path, tmp_path)
        nb = nbformat.read(dest, as_version=4)
        NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
        n_checks = 0
        for cell in nb.cells:
            if cell.cell_type != "code":
                continue
            assert all(o.output_type != "error" for o in cell.outputs), (path.name, cell.source)
            if re.search(r'vx\.check\("', cell.source):
                n_checks += 1
                text = "".join(o.get("data", {}).get("text/plain", "") for o in cell.outputs)
                assert ": not answered yet." in text, (path.name, text)
        assert n_checks >= 3
        final = "".join(o.get("text", "") for o in nb.cells[-1].outputs)
        assert "0 of" in final and "(0 answered)." in final


def test_strip_notebook_rules():
    nb = {"cells": [
        {"cell_type": "markdown", "metadata": {}, "source": "Answer:\n### BEGIN SOLUTION\nbecause K is singular\n### END SOLUTION\n"},
        {"cell_type": "code", "metadata": {"execution": {"t": 1}}, "execution_count": 3, "outputs": [{"x": 1}],
         "source": ["x = 1\n", "### BEGIN SOLUTION\n", "y = 2\n", "### END SOLUTION\n"]},
        {"cell_type": "code", "metadata": {}, "execution_count": 4, "outputs": [],
         "source": "ok = True\n### BEGIN HIDDEN TESTS\nassert ok\n### END HIDDEN TESTS"},
    ], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    out = strip_notebook(nb)
    assert _src(out["cells"][0]) == "Answer:\n*YOUR ANSWER HERE*\n"
    assert _src(out["cells"][1]) == "x = 1\n# YOUR CODE HERE\nraise NotImplementedError()"
    assert out["cells"][1]["outputs"] == [] and out["cells"][1]["execution_count"] is None
    assert "execution" not in out["cells"][1]["metadata"]
    assert _src(out["cells"][2]) == "ok = True"
    assert nb["cells"][1]["outputs"] == [{"x": 1}]          # input unchanged


@pytest.mark.parametrize("source, pattern", [
    ("### BEGIN SOLUTION\nx = 1\n", r"cell 0: '### BEGIN SOLUTION' on line 1 is never closed"),
    ("x = 1\n### END SOLUTION\n", r"cell 0: line 2 closes '### END SOLUTION' but no such block is open"),
    ("### BEGIN SOLUTION\n### BEGIN HIDDEN TESTS\n", r"line 2 opens '### BEGIN HIDDEN TESTS' inside"),
])
def test_strip_notebook_rejects_broken_markers(source, pattern):
    nb = {"cells": [{"cell_type": "code", "metadata": {}, "outputs": [], "execution_count": None,
                     "source": source}]}
    with pytest.raises(ParameterError, match=pattern):
        strip_notebook(nb, name="hw.ipynb")
    with pytest.raises(ParameterError, match="must be a notebook"):
        strip_notebook([], name="hw.ipynb")


def test_command_line(tmp_path, capsys):
    src = NOTEBOOKS[0]
    assert vx.main(["student", str(src), "-o", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / src.name).is_file()
    assert f"wrote {tmp_path / 'out' / src.name}" in capsys.readouterr().out
    assert vx.main(["list"]) == 0
    listing = capsys.readouterr().out
    assert "ex01.K" in listing and "stiffness matrix K [N/m] of chain (a)" in listing
    broken = tmp_path / "broken.ipynb"
    broken.write_text("{not json", encoding="utf-8")
    assert vx.main(["student", str(broken), "-o", str(tmp_path / "out")]) == 1
    assert "is not a valid notebook" in capsys.readouterr().err
    with pytest.raises(ParameterError, match="out_dir must differ"):
        vx.make_student_version(src, src.parent)
    with pytest.raises(ParameterError, match="existing .ipynb file"):
        vx.make_student_version(tmp_path / "missing.ipynb", tmp_path)


def test_student_version_never_overwrites_silently(tmp_path, capsys):
    # a student may already have worked in the output folder: refuse unless --force
    src = NOTEBOOKS[0]
    out = tmp_path / "out"
    assert vx.main(["student", str(src), "-o", str(out)]) == 0
    (out / src.name).write_text("student work", encoding="utf-8")
    assert vx.main(["student", str(src), "-o", str(out)]) == 1
    assert "exists (it may hold a student's work)" in capsys.readouterr().err
    assert (out / src.name).read_text(encoding="utf-8") == "student work"
    assert vx.main(["student", str(src), "-o", str(out), "--force"]) == 0
    assert "BEGIN SOLUTION" not in (out / src.name).read_text(encoding="utf-8")
