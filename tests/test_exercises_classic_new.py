"""Tests of the classic exercises 13-15 (repeated eigenvalues, the expansion theorem, the
damped rigid bar): their physics against independent references, and their feedback.

References (none uses vibkit's solvers):

* ex13: the closed form of a hub carrying absorbers tuned alike (k_i / m_i = omega_a^2):
  omega_a^2 twice, and the two modes that move every absorber alike from the 2-DOF problem
  of the hub and the total absorber mass (np.roots of its quadratic); the eigenspace
  {x0 = 0, sum k_i x_i = 0} typed by hand;
* ex14: the closed form of the uniform fixed-free chain, omega_r = 2 sqrt(k/m)
  sin((2r - 1) pi / (2 (2n + 1))), X_jr = sin(j (2r - 1) pi / (2n + 1)), and Parseval's
  identity for the truncation error;
* ex15: the damping matrix typed from the Rayleigh dissipation function, the roots of the
  quartic det(s^2 M + s C + K) = 0 (np.roots), and a direct time integration (scipy DOP853,
  rtol 1e-11) of the damped free vibration.

Every part must accept the reference answer at the checker's tolerance (2e-3 of the largest
entry), and reject at least two typical mistakes with the matching hint.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibkit as vk
from vibkit import exercises as vx
from vibkit.exercise_data.feedback import Feedback


def _status(fb: Feedback, status: str, pattern: str | None = None):
    assert isinstance(fb, Feedback)
    assert fb.status == status, fb.message
    if pattern is not None:
        assert re.search(pattern, fb.message), fb.message


# ================================================================ exercise 13
def _ex13_reference():
    """(M, K, omega^2 ascending, an M-orthonormal eigenspace basis) typed from the data."""
    g = vx.given("ex13")
    m, k = np.array(g["m"]), np.array(g["k"])
    M = np.diag([g["m0"], *m])
    K = np.diag([g["k0"] + k.sum(), *k])
    K[0, 1:] = K[1:, 0] = -k
    wa2 = k[0] / m[0]
    # all absorbers alike (x_i = u): [[m0, 0], [0, mt]] and [[k0 + kt, -kt], [-kt, kt]];
    # det = m0 mt s^2 - (m0 kt + mt (k0 + kt)) s + k0 kt with s = omega^2
    mt, kt = m.sum(), k.sum()
    s = np.sort(np.roots([g["m0"] * mt, -(g["m0"] * kt + mt * (g["k0"] + kt)), g["k0"] * kt]).real)
    w2 = np.sort(np.r_[s, wa2, wa2])
    y1 = np.array([0.0, 1.0, 0.0, -k[0] / k[2]])
    y2 = np.array([0.0, 0.0, 1.0, -k[1] / k[2]])
    u1 = y1 / np.sqrt(y1 @ M @ y1)
    w = y2 - (u1 @ M @ y2) * u1
    Y = np.column_stack([u1, w / np.sqrt(w @ M @ w)])
    return M, K, w2, Y


def test_ex13_physics_against_the_closed_form():
    M, K, w2, Y = _ex13_reference()
    # the given data are the round case omega^2 = 200, 400, 400, 1200 1/s^2
    assert np.allclose(w2, [200.0, 400.0, 400.0, 1200.0], rtol=1e-12)   # np.roots: a few ulps
    assert np.allclose(vx._part("ex13.K").expected(), K, rtol=0, atol=0)
    # vibkit's frequencies: symmetric eigensolver, error ~ eps * lam_max / lam (< 1e-13 here)
    assert np.allclose(vx._part("ex13.omega").expected() ** 2, w2, rtol=1e-12)
    # vibkit's basis spans the hand-made eigenspace: same M-orthogonal projector (rounding)
    E = vx._part("ex13.Y").expected()
    assert np.allclose(E @ E.T @ M, Y @ Y.T @ M, atol=1e-12)
    assert np.allclose(E.T @ M @ E, np.eye(2), atol=1e-12)
    # x_rep of x0 = (0, a, 0, 0): remove the part along (0, 1, 1, 1) (M-weight m1 / sum m)
    a = vx.given("ex13")["x0"][1]
    ref = np.array([0.0, a, 0.0, 0.0]) - a * 2.0 / 10.0 * np.array([0.0, 1.0, 1.0, 1.0])
    assert np.allclose(vx._part("ex13.x_rep").expected(), ref, rtol=0, atol=1e-15)
    _status(vx.check("ex13.K", K), "correct")
    _status(vx.check("ex13.omega", np.sqrt(w2)), "correct")
    _status(vx.check("ex13.Y", Y), "correct", "Any M-orthonormal basis")
    _status(vx.check("ex13.x_rep", ref), "correct")
    _status(vx.check("ex13.why", "a"), "correct")


@pytest.mark.parametrize("scale", [1e-8, 1e-3, 1.0, 1e4, 1e9])
def test_ex13_repeated_pair_is_found_at_every_scale(scale):
    """The expected basis comes from vibkit's repeated cluster: the same pair (indices 1, 2)
    for M and K multiplied by any power of ten, and for M alone scaled."""
    M, K, _, _ = _ex13_reference()
    for Ms, Ks in ((scale * M, scale * K), (scale * M, K)):
        m = vk.modes(vk.System(Ms, Ks))
        assert [list(g) for g in m.clusters] == [[1, 2]]


@settings(max_examples=40, deadline=None)
@given(angle=st.floats(0.0, 2 * np.pi), flip=st.booleans(), swap=st.booleans())
def test_ex13_any_M_orthonormal_basis_is_accepted(angle, flip, swap):
    """Rotations, reflections and reorderings of an M-orthonormal pair are all accepted, and
    give the same x_rep (the projection does not depend on the basis)."""
    M, _, _, Y = _ex13_reference()
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    if flip:
        R = R @ np.diag([1.0, -1.0])
    if swap:
        R = R[:, ::-1]
    Z = Y @ R
    _status(vx.check("ex13.Y", Z), "correct")
    x0 = np.array(vx.given("ex13")["x0"])
    _status(vx.check("ex13.x_rep", Z @ (Z.T @ M @ x0)), "correct")


def test_ex13_basis_typed_from_four_decimals_is_accepted():
    _, _, _, Y = _ex13_reference()
    _status(vx.check("ex13.Y", np.round(Y, 4)), "correct")
    _status(vx.check("ex13.Y", np.round(vx._part("ex13.Y").expected(), 4)), "correct")


def test_ex13_basis_mistakes():
    """Each class of wrong basis, with two members where the class has several."""
    M, K, _, Y = _ex13_reference()
    g = vx.given("ex13")
    k = np.array(g["k"])
    y1 = np.array([0.0, 1.0, 0.0, -k[0] / k[2]])
    y2 = np.array([0.0, 0.0, 1.0, -k[1] / k[2]])
    y3 = np.array([0.0, 1.0, 1.0, -(k[0] + k[1]) / k[2]])
    mn = lambda v: v / np.sqrt(v @ M @ v)                       # noqa: E731
    # orthonormal with the ordinary dot product (QR of two different spanning pairs)
    for A in (np.column_stack([y1, y2]), np.column_stack([y3, y2])):
        Q, _ = np.linalg.qr(A)
        _status(vx.check("ex13.Y", Q), "incorrect", r"ordinary dot product .*u\^T M v")
    # unit modal mass each, not M-orthogonal
    for A in (np.column_stack([mn(y1), mn(y2)]), np.column_stack([mn(y3), mn(y1)])):
        _status(vx.check("ex13.Y", A), "incorrect", r"not M-orthogonal .*y2 - \(y1\^T M y2\) y1")
    # M-orthogonal, wrong length
    _status(vx.check("ex13.Y", Y * [2.0, 1.0]), "incorrect", "not of unit modal mass")
    _status(vx.check("ex13.Y", Y * np.sqrt(10.0)), "incorrect", "not of unit modal mass")
    # neither orthogonal nor unit
    _status(vx.check("ex13.Y", np.column_stack([y1, y2])), "incorrect", "neither M-orthogonal")
    # parallel columns
    for A in (np.column_stack([Y[:, 0], Y[:, 0]]), np.column_stack([Y[:, 1], -3 * Y[:, 1]])):
        _status(vx.check("ex13.Y", A), "incorrect", "multiples of the same vector")
    # a column that moves the hub: a mode of another frequency, or no mode at all
    X = vk.modes(vk.System(M, K)).shapes
    for r in (0, 3):
        _status(vx.check("ex13.Y", np.column_stack([X[:, r], Y[:, 1]])), "incorrect",
                "mode of another natural frequency")
    for bad in (Y[:, 0] + 0.1 * X[:, 0], Y[:, 0] + [0.0, 0.0, 0.05, 0.0]):
        _status(vx.check("ex13.Y", np.column_stack([bad, Y[:, 1]])), "incorrect",
                r"not in the eigenspace of omega_a: check \(K - omega_a\^2 M\) y = 0")
    # layout
    _status(vx.check("ex13.Y", Y.T), "incorrect", "yours are in rows: use Y.T")
    _status(vx.check("ex13.Y", Y[:, 0]), "incorrect", "two-dimensional: hand in two")
    _status(vx.check("ex13.Y", np.column_stack([Y[:, 0], np.zeros(4)])), "incorrect", "zero column")
    _status(vx.check("ex13.Y", Y[:3]), "invalid", r"shape \(4, 2\)")
    _status(vx.check("ex13.Y", np.hstack([Y, Y[:, :1]])), "invalid", r"shape \(4, 2\); yours has shape \(4, 3\)")


@pytest.mark.parametrize("scale", [1e-250, 1e-8, 10.0, 1e7, 1e250])
def test_ex13_basis_diagnosis_is_scale_free(scale):
    """Directions are decided on columns scaled to a largest entry of 1, so the diagnosis of a
    basis does not change with its size (no overflow, no underflow), and only the
    normalisation hint depends on the size."""
    M, _, _, Y = _ex13_reference()
    g = vx.given("ex13")
    k = np.array(g["k"])
    pair = np.column_stack([[0.0, 1.0, 0.0, -k[0] / k[2]], [0.0, 0.0, 1.0, -k[1] / k[2]]])
    _status(vx.check("ex13.Y", scale * Y), "incorrect", "not of unit modal mass")
    _status(vx.check("ex13.Y", scale * pair), "incorrect", "neither M-orthogonal")
    _status(vx.check("ex13.Y", scale * np.column_stack([Y[:, 0], Y[:, 0]])), "incorrect",
            "multiples of the same vector")
    _status(vx.check("ex13.Y", scale * np.column_stack([Y[:, 0], np.ones(4)])), "incorrect",
            "not in the eigenspace")
    _status(vx.check("ex13.Y", scale * np.ones(4)), "incorrect", "hand in two vectors")


@settings(max_examples=60, deadline=None)
@given(shape=st.sampled_from([(4, 2), (4,), (2, 4), (4, 3)]),
       exponent=st.integers(-300, 300), seed=st.integers(0, 2**16))
def test_ex13_basis_check_never_raises(shape, exponent, seed):
    """Any finite array of any size gets a Feedback (filterwarnings=error turns an overflow
    into a failure here)."""
    a = np.random.default_rng(seed).standard_normal(shape) * 10.0**exponent
    fb = vx.check("ex13.Y", a)
    assert fb.status in ("incorrect", "invalid")


def test_ex13_other_parts_mistakes():
    M, K, w2, Y = _ex13_reference()
    g = vx.given("ex13")
    k = np.array(g["k"])
    w = np.sqrt(w2)
    no_hub = K.copy()
    no_hub[0, 0] = g["k0"]
    _status(vx.check("ex13.K", no_hub), "incorrect", r"K\[0, 0\] = 6000 N/m is the hub mount alone")
    _status(vx.check("ex13.K", np.diag([g["k0"], *k])), "incorrect", "not to the ground")
    _status(vx.check("ex13.K", np.abs(K)), "incorrect", "off-diagonal entry has the wrong sign")
    _status(vx.check("ex13.omega", np.unique(w)), "incorrect", "counts twice")
    _status(vx.check("ex13.omega", np.sort([np.sqrt(g["k0"] / g["m0"]), *np.sqrt(k / np.array(g["m"]))])),
            "incorrect", "uncoupled frequencies")
    _status(vx.check("ex13.omega", w / (2 * np.pi)), "incorrect", "Hz")
    _status(vx.check("ex13.omega", w2), "incorrect", "omega\\^2")
    x0 = np.array(g["x0"])
    x_rep = Y @ (Y.T @ M @ x0)
    _status(vx.check("ex13.x_rep", Y @ (Y.T @ x0)), "incorrect", "you left out M")
    Q, _ = np.linalg.qr(Y)
    _status(vx.check("ex13.x_rep", Q @ (Q.T @ x0)), "incorrect", "ordinary dot product")
    _status(vx.check("ex13.x_rep", x0 - x_rep), "incorrect", "this is the rest")
    _status(vx.check("ex13.x_rep", Y.T @ M @ x0), "incorrect", "depend on the basis you chose")
    for letter, pattern in (("b", "orthogonality is not needed"), ("c", "different frequencies"),
                            ("d", "not 0")):
        _status(vx.check("ex13.why", letter), "incorrect", pattern)


# ================================================================ exercise 14
def _ex14_reference():
    """Modes (first component 1), coefficients and errors at 50 digits (mpmath), as floats."""
    import mpmath as mp

    g = vx.given("ex14")
    m, k = list(g["masses"]), list(g["springs"])
    n = len(m)
    with mp.workdps(50):
        K = mp.zeros(n, n)
        for i in range(n):
            K[i, i] = k[i] + (k[i + 1] if i + 1 < n else 0)
            if i + 1 < n:
                K[i, i + 1] = K[i + 1, i] = -k[i + 1]
        Mh = mp.diag([1 / mp.sqrt(mi) for mi in m])            # M^-1/2
        lam, Q = mp.eigsy(Mh * K * Mh)
        order = sorted(range(n), key=lambda r: lam[r])
        X = Mh * Q
        X = mp.matrix([[X[i, r] / X[0, r] for r in order] for i in range(n)])
        Mm = mp.diag(m)
        F = mp.matrix([0] * (n - 1) + [g["P"]])
        x_s = mp.lu_solve(K, F)
        x_t = mp.matrix([0] * (n - 1) + [g["d"]])
        out = {"omega": [mp.sqrt(lam[r]) for r in order], "X": X}
        for name, x in (("s", x_s), ("t", x_t)):
            Mr = [(X[:, r].T * Mm * X[:, r])[0] for r in range(n)]
            c = [(X[:, r].T * Mm * x)[0] / Mr[r] for r in range(n)]
            tot = sum(c[r] ** 2 * Mr[r] for r in range(n))
            out["c_" + name] = c
            out["err_" + name] = [mp.sqrt(sum(c[r] ** 2 * Mr[r] for r in range(kk, n)) / tot)
                                  for kk in range(1, n + 1)]
            out["x_" + name] = x
    def f(v):
        a = np.array(v.tolist() if hasattr(v, "tolist") else v, dtype=float)
        return a[:, 0] if a.ndim == 2 and a.shape[1] == 1 else a

    return {key: f(val) for key, val in out.items()}


def test_ex14_physics_against_mpmath():
    ref = _ex14_reference()
    # vibkit (double precision, symmetric solver) against 50 digits: 1e-10 relative covers
    # eps * lam_max / lam_min = 2.2e-16 * 28 and the conditioning of the expansion
    assert np.allclose(vk.modes(vk.chain(list(vx.given("ex14")["masses"]),
                                         list(vx.given("ex14")["springs"]))).omega, ref["omega"], rtol=1e-10)
    assert np.allclose(vx._part("ex14.c").expected(), ref["c_s"], rtol=1e-10)
    assert np.allclose(vx._part("ex14.err_s").expected(), ref["err_s"], rtol=1e-9, atol=1e-12)
    assert np.allclose(vx._part("ex14.err_t").expected(), ref["err_t"], rtol=1e-9, atol=1e-12)
    x2 = ref["X"][:, :2] @ ref["c_s"][:2]
    assert np.allclose(vx._part("ex14.x_2").expected(), x2, rtol=1e-10)
    tol = vx.given("ex14")["tol"]
    need = [int(np.argmax(ref[f"err_{w}"] < tol)) + 1 for w in "st"]
    assert need == [2, 5]
    # the decision has margin: the errors on both sides of tol differ from it by > 10 %
    for w, kk in zip("st", need, strict=True):
        e = ref[f"err_{w}"]
        assert e[kk - 1] < 0.9 * tol and (kk == 1 or e[kk - 2] > 1.1 * tol)
    for pid, val in (("ex14.c", ref["c_s"]), ("ex14.x_2", x2), ("ex14.err_s", ref["err_s"]),
                     ("ex14.err_t", ref["err_t"]), ("ex14.n_needed", need), ("ex14.why", "a")):
        _status(vx.check(pid, val), "correct")
    # typed from 4 significant digits
    _status(vx.check("ex14.err_s", np.round(ref["err_s"], 4)), "correct")
    _status(vx.check("ex14.c", np.array([float(f"{v:.4g}") for v in ref["c_s"]])), "correct")


def test_ex14_mistakes():
    ref = _ex14_reference()
    g = vx.given("ex14")
    M = np.diag(g["masses"])
    X, x_s, x_t = ref["X"], ref["x_s"], ref["x_t"]
    Mr = np.sum(X * (M @ X), axis=0)
    # coefficients: modal mass forgotten, Euclidean projection, transposed system, other scaling
    _status(vx.check("ex14.c", X.T @ M @ x_s), "incorrect", "divide by the modal mass")
    _status(vx.check("ex14.c", X.T @ x_s / np.sum(X * X, axis=0)), "incorrect", "ordinary dot product")
    _status(vx.check("ex14.c", np.linalg.solve(X.T, x_s)), "incorrect", r"solved X\^T c = x")
    Xm = X / np.sqrt(Mr)
    _status(vx.check("ex14.c", Xm.T @ M @ x_s), "incorrect", "mass-normalised modes")
    _status(vx.check("ex14.c", -(Xm.T @ M @ x_s)), "incorrect")
    # two-mode approximation
    c = ref["c_s"]
    _status(vx.check("ex14.x_2", X[:, -2:] @ c[-2:]), "incorrect", "two highest modes")
    _status(vx.check("ex14.x_2", c[1] * X[:, 1]), "incorrect", "mode 2 alone")
    _status(vx.check("ex14.x_2", X[:, :2] @ (X[:, :2].T @ M @ x_s)), "incorrect", "unit modal mass")
    _status(vx.check("ex14.x_2", Xm[:, :2] @ (Xm[:, :2].T @ x_s)), "incorrect", "you left out M")
    _status(vx.check("ex14.x_2", x_s), "incorrect")
    # errors: Euclidean norm, squared, absolute, Parseval without modal masses (both vectors)
    for w, x in (("s", x_s), ("t", x_t)):
        cw = ref[f"c_{w}"]
        e = ref[f"err_{w}"]
        eu = [np.linalg.norm(x - X[:, :kk] @ cw[:kk]) / np.linalg.norm(x) for kk in range(1, 6)]
        _status(vx.check(f"ex14.err_{w}", eu), "incorrect", "Euclidean")
        _status(vx.check(f"ex14.err_{w}", e**2), "incorrect", "take the square root")
        _status(vx.check(f"ex14.err_{w}", e * np.sqrt(x @ M @ x)), "incorrect", "absolute errors")
        nomass = np.sqrt([np.sum(cw[kk:] ** 2) / np.sum(cw**2) for kk in range(1, 6)])
        _status(vx.check(f"ex14.err_{w}", nomass), "incorrect", "Parseval needs the modal masses")
    _status(vx.check("ex14.err_t", ref["err_s"]), "incorrect", "static deflection x_s")
    _status(vx.check("ex14.n_needed", [1, 4]), "incorrect", "off by one")
    _status(vx.check("ex14.n_needed", [5, 2]), "incorrect", "swapped")
    _status(vx.check("ex14.n_needed", [3, 5]), "incorrect", "smallest k with e_k < tol")
    for letter, pattern in (("b", "modal masses do not favour"), ("c", "localised"), ("d", "exact")):
        _status(vx.check("ex14.why", letter), "incorrect", pattern)


# ================================================================ exercise 15
def _ex15_reference():
    """(M, C, K) at G and C at end A: C as sympy's Hessian of the dissipation function with
    the given numbers (exact rationals), M and K typed from T and V."""
    import sympy as sp

    g = vx.given("ex15")
    v, w = sp.symbols("v w")                               # y' and theta' (or y1', theta')
    n = {k: sp.nsimplify(val) for k, val in g.items()}
    R = n["c1"] * (v - n["l1"] * w) ** 2 / 2 + n["c2"] * (v + n["l2"] * w) ** 2 / 2
    R_end = n["c1"] * v**2 / 2 + n["c2"] * (v + (n["l1"] + n["l2"]) * w) ** 2 / 2
    C = np.array(sp.hessian(R, (v, w)).tolist(), dtype=float)
    C_end = np.array(sp.hessian(R_end, (v, w)).tolist(), dtype=float)
    M = np.diag([g["m"], g["J"]])
    a, b = g["k2"] * g["l2"] - g["k1"] * g["l1"], g["k1"] * g["l1"] ** 2 + g["k2"] * g["l2"] ** 2
    K = np.array([[g["k1"] + g["k2"], a], [a, b]])
    return M, C, K, C_end


def _quartic_roots(M, C, K):
    """Roots of det(s^2 M + s C + K) = 0 with Im s > 0, ascending Im s (np.roots)."""
    P = [np.poly1d([M[i, j], C[i, j], K[i, j]]) for i in range(2) for j in range(2)]
    r = (P[0] * P[3] - P[1] * P[2]).roots
    r = r[r.imag > 0]
    return r[np.argsort(r.imag)]


def test_ex15_physics_against_sympy_and_the_quartic():
    M, C, K, C_end = _ex15_reference()
    # exact rationals turned into floats: C equals vibkit's to the last bit of a few products
    assert np.allclose(vx._part("ex15.C_cg").expected(), C, rtol=1e-14)
    assert np.allclose(vx._part("ex15.C_end").expected(), C_end, rtol=1e-14)
    r = _quartic_roots(M, C, K)
    # simple roots of a well-scaled quartic: np.roots (companion eigenvalues) ~1e-14 relative;
    # 1e-9 leaves room for the conditioning of the polynomial form
    assert np.allclose(vx._part("ex15.s").expected(), r, rtol=1e-9)
    assert np.allclose(vx._part("ex15.zeta").expected(), -r.real / np.abs(r), rtol=1e-9)
    assert not vk.is_proportional(vk.System(M, K, C))
    for pid, val in (("ex15.C_cg", C), ("ex15.C_end", C_end), ("ex15.s", r),
                     ("ex15.zeta", -r.real / np.abs(r)), ("ex15.why", "c")):
        _status(vx.check(pid, val), "correct")
    _status(vx.check("ex15.s", np.round(r, 3)), "correct")            # typed from 4 digits


def test_ex15_roots_against_direct_time_integration():
    """Started on the real part of a complex mode, the free vibration of M q'' + C q' + K q = 0
    is Re(e^(s t) psi): DOP853 (rtol 1e-11) agrees to 1e-7 of the initial amplitude at t = 1 s
    and 2 s (integration error ~1e-10), and a wrong s (the proportional approximation,
    5 % off) misses it by far more."""
    from scipy.integrate import solve_ivp

    M, C, K, _ = _ex15_reference()
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    cm = vk.complex_modes(vk.System(M, K, C))
    for s_r in vx._part("ex15.s").expected():
        j = int(np.argmin(np.abs(cm.s - s_r)))
        psi = cm.shapes[:, j]
        z0 = np.real(np.r_[psi, s_r * psi])
        sol = solve_ivp(lambda t, z: A @ z, (0.0, 2.0), z0, method="DOP853", rtol=1e-11,
                        atol=1e-14 * np.abs(z0).max(), t_eval=[1.0, 2.0], dense_output=False)
        for i, t in enumerate(sol.t):
            exact = np.real(np.exp(s_r * t) * np.r_[psi, s_r * psi])
            assert np.abs(sol.y[:, i] - exact).max() <= 1e-7 * np.abs(z0).max()


def test_ex15_mistakes():
    M, C, K, C_end = _ex15_reference()
    g = vx.given("ex15")
    _status(vx.check("ex15.C_cg", C * [[1, -1], [-1, 1]]), "incorrect", "sign of the coupling term")
    _status(vx.check("ex15.C_cg", np.diag(np.diag(C))), "incorrect", "C is not diagonal")
    lever = C.copy()
    lever[1, 1] = g["c1"] * g["l1"] + g["c2"] * g["l2"]
    _status(vx.check("ex15.C_cg", lever), "incorrect", r"c1 l1\^2 \+ c2 l2\^2")
    _status(vx.check("ex15.C_cg", 2 * C), "incorrect", "without the 1/2 in R")
    _status(vx.check("ex15.C_cg", K), "incorrect", "stiffness matrix K")
    _status(vx.check("ex15.C_cg", C[::-1, ::-1]), "incorrect")
    _status(vx.check("ex15.C_end", C), "incorrect", "this is C at G")
    Tq = np.array([[1.0, g["l1"]], [0.0, 1.0]])
    _status(vx.check("ex15.C_end", Tq @ C @ Tq.T), "incorrect", r"T\^T C_cg T, not T C_cg T\^T")
    short = C_end.copy()
    short[0, 1] = short[1, 0] = g["c2"] * g["l2"]
    short[1, 1] = g["c2"] * g["l2"] ** 2
    _status(vx.check("ex15.C_end", short), "incorrect", "l1 \\+ l2 from end A")
    r = _quartic_roots(M, C, K)
    # the proportional approximation, built independently: diag of X^T C X, X from the closed
    # 2x2 eigenproblem (np.roots of det(K - w^2 M) and the first row of (K - w^2 M) x = 0)
    w2 = np.sort(np.roots([M[0, 0] * M[1, 1], -(M[0, 0] * K[1, 1] + M[1, 1] * K[0, 0]),
                           K[0, 0] * K[1, 1] - K[0, 1] ** 2]).real)
    X = np.array([[K[0, 1], K[0, 1]], [-(K[0, 0] - w2[0] * M[0, 0]), -(K[0, 0] - w2[1] * M[0, 0])]])
    X = X / np.sqrt(np.sum(X * (M @ X), axis=0))
    cr = np.diag(X.T @ C @ X)
    prop = -cr / 2 + 1j * np.sqrt(w2 - cr**2 / 4)
    _status(vx.check("ex15.s", prop), "incorrect", "proportional approximation")
    _status(vx.check("ex15.s", np.conj(r)), "incorrect", "negative imaginary part")
    _status(vx.check("ex15.s", -np.conj(r)), "incorrect", "grow without bound")
    _status(vx.check("ex15.s", 1j * np.sqrt(w2)), "incorrect", "undamped bar")
    _status(vx.check("ex15.s", r[::-1]), "incorrect", "ascending imaginary part")
    _status(vx.check("ex15.s", np.r_[r, np.conj(r)]), "incorrect", "only the two roots")
    z = -r.real / np.abs(r)
    _status(vx.check("ex15.zeta", cr / (2 * np.sqrt(w2))), "incorrect", "proportional approximation")
    _status(vx.check("ex15.zeta", -r.real / r.imag), "incorrect", r"-Re s / \|s\|")
    _status(vx.check("ex15.zeta", 100 * z), "incorrect", "not percent")
    _status(vx.check("ex15.zeta", -r.real / np.sqrt(w2)), "incorrect", "not the undamped omega_r")
    for letter, pattern in (("a", "symmetric"), ("b", "pattern of K"), ("d", "diagonal M")):
        _status(vx.check("ex15.why", letter), "incorrect", pattern)


def test_ex15_proportional_damping_needs_equal_ratios_or_J_equal_m_l1_l2():
    """The claim behind ex15.why: two end dampers give C = alpha M + beta K exactly when
    c_i = beta k_i + a_i with a2 / a1 = l1 / l2 and, for a1 != 0, J = m l1 l2."""
    g = dict(vx.given("ex15"))
    base = dict(g, c1=0.05 * g["k1"], c2=0.05 * g["k2"])           # c = beta K
    assert vk.is_proportional(vk.models.rigid_bar(**base))
    assert not vk.is_proportional(vk.models.rigid_bar(**g))
    a1 = 400.0
    conj = dict(base, J=g["m"] * g["l1"] * g["l2"], c1=base["c1"] + a1,
                c2=base["c2"] + a1 * g["l1"] / g["l2"])              # + alpha M at J = m l1 l2
    assert vk.is_proportional(vk.models.rigid_bar(**conj))
    assert not vk.is_proportional(vk.models.rigid_bar(**dict(conj, J=g["J"])))


# ================================================================ grading the new exercises
def _submission(path, sid, edits=()):
    """The solved notebook as student ``sid`` hands it in: the student's variant data (where
    the exercise has personal numbers), hidden tests and outputs removed, ``edits`` applied."""
    import json

    from vibkit.exercise_data import module
    from vibkit.exercise_data.variants import draw

    nb = json.loads(path.read_text(encoding="utf-8"))
    applied = [0] * len(edits)
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        src = re.sub(r"### BEGIN HIDDEN TESTS.*?### END HIDDEN TESTS\n?", "", src, flags=re.S)
        m = re.search(r'vx\.given\("(ex\d\d)"\)', src)
        if m and hasattr(module(m.group(1)), "draw"):
            g = draw(module(m.group(1)), sid)
            src = src.replace(m.group(0), f'vx.given("{m.group(1)}", student="{sid}", data={g!r})')
        for i, (old, new) in enumerate(edits):
            src, count = re.subn(old, new, src)
            applied[i] += count
        cell["source"] = src
        if cell["cell_type"] == "code":
            cell["outputs"], cell["execution_count"] = [], None
    assert all(applied), f"an edit matched nothing: {edits}"
    return json.dumps(nb)


@pytest.mark.slow
def test_new_exercises_graded_end_to_end(tmp_path):
    """vibkit-exercises grade on scripted submissions of exercises 13 and 15: right answers
    get every point on the student's own variant; a recognised slip loses its part and the
    feedback page names it; an answer taken from the function the part asks to derive keeps
    its points and is flagged (with what is derived from it alone)."""
    import csv
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[1] / "exercises"
    ex13, ex15 = root / "13_repeated_eigenvalues.ipynb", root / "15_damped_rigid_bar.ipynb"
    subs = tmp_path / "subs"
    files = {
        "s01": {ex13.name: _submission(ex13, "s01"), ex15.name: _submission(ex15, "s01")},
        "s02": {ex15.name: _submission(ex15, "s02", edits=[
            (r"zeta = -s\.real / np\.abs\(s\)", "zeta = -s.real / s.imag"),
            (r"roots = np\.linalg\.eigvals\(A\)", "roots = vk.complex_modes(vk.System(M_cg, K_cg, C_cg)).s")])},
        "s03": {ex13.name: _submission(ex13, "s03", edits=[
            (r"x_rep = Y @ \(Y\.T @ M @ x0\)", "x_rep = Y @ (Y.T @ x0)"),
            (r"Y = np\.column_stack\(\[u1, w2 / np\.sqrt\(w2 @ M @ w2\)\]\)",
             "Y = modes.shapes[:, modes.clusters[0]]")])},
    }
    for sid, nbs in files.items():
        (subs / sid).mkdir(parents=True)
        for name, text in nbs.items():
            (subs / sid / name).write_text(text, encoding="utf-8")
    out = tmp_path / "grades.csv"
    # in a child process, as a lecturer runs it (the kernel clients' sockets stay out of
    # this test's warning filters)
    run = subprocess.run([sys.executable, "-m", "vibkit.exercises", "grade", str(subs), "-o", str(out),
                          "--timeout", "120", "--quiet"], capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    with out.open(encoding="utf-8") as f:
        rows = {r["student"]: r for r in csv.DictReader(f)}
    p13, p15 = vx.exercise_ids("ex13"), vx.exercise_ids("ex15")
    assert all(float(rows["s01"][p]) == 1 for p in (*p13, *p15)) and rows["s01"]["flagged"] == ""
    assert [float(rows["s02"][p]) for p in p15] == [1, 1, 1, 1, 0]        # zeta: -Re s / Im s
    assert "ex15.s" in rows["s02"]["flagged"] and "ex15.C_cg" not in rows["s02"]["flagged"]
    assert [float(rows["s03"][p]) for p in p13] == [1, 1, 1, 1, 0]        # x_rep without M
    assert "ex13.Y" in rows["s03"]["flagged"]
    page = (tmp_path / "grades_feedback" / "s03.html").read_text(encoding="utf-8")
    assert "you left out M" in page and "computed with vibkit.modes" in page
    page = (tmp_path / "grades_feedback" / "s02.html").read_text(encoding="utf-8")
    assert "-Re s / Im s = zeta / sqrt(1 - zeta^2)" in page


@pytest.mark.parametrize("name", ["13_repeated_eigenvalues.ipynb", "14_expansion_theorem.ipynb",
                                  "15_damped_rigid_bar.ipynb"])
def test_new_student_notebooks_state_no_answer(name):
    """The student version (graded variant where the exercise has personal numbers, else the
    single version) carries no solution and no expected answer of its data, each number that
    is not whole at 4 significant digits searched for; the self-study version carries the worked
    solution of every part."""
    import json

    from vibkit.exercise_data import module
    from vibkit.exercise_data.student import personalise
    from vibkit.exercise_data.variants import Variant, draw, using

    path = Path(__file__).resolve().parents[1] / "exercises" / name
    nb = json.loads(path.read_text(encoding="utf-8"))
    ex = "ex" + name[:2]
    varied = hasattr(module(ex), "draw")
    out = personalise(nb, name=name, student="s042" if varied else None)
    text = json.dumps(out)
    assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text
    g = draw(module(ex), "s042") if varied else vx.given(ex)
    with using(Variant(ex, g, "s042", graded=varied)):
        for pid in vx.exercise_ids(ex):
            p = vx._part(pid)
            if p.kind in ("choice", "flags"):
                continue
            for v in np.atleast_1d(np.asarray(p.expected(), dtype=complex)).ravel():
                for x in (v.real, v.imag):
                    digits = f"{x:.4g}"
                    if abs(x) > 1e-9 and "." in digits:      # whole numbers occur everywhere
                        assert digits not in text, (pid, x)
    study = json.dumps(personalise(nb, name=name, self_study=True))
    assert "BEGIN SOLUTION" not in study and "vx.self_study(" in study
