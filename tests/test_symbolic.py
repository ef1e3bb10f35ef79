"""Tests of vibkit.symbolic: Lagrange linearisation, exact eigenproblems, chain matrices.

References are hand derivations written out below (compared exactly with
``simplify(A - B) == zeros``), the printed numbers of Patel's MDOF lecture notes, closed forms, and
``vibkit.chain`` / ``vk.modes`` as an independent numeric route.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy.physics.mechanics import dynamicsymbols

import vibkit as vk
from vibkit import symbolic as vs
from vibkit.errors import DefinitenessError, ModelError, OptionError, ParameterError, ShapeError

t = sp.Symbol("t")
x, y, th = (sp.Function(n)(t) for n in ("x", "y", "theta"))
m, k, J, l, l1, l2, k1, k2, c1, c2, g = sp.symbols("m k J l l1 l2 k1 k2 c1 c2 g", positive=True)


def d(f):
    return f.diff(t)


def same(A, B) -> bool:
    return sp.simplify(sp.Matrix(A) - sp.Matrix(B)) == sp.zeros(*sp.Matrix(A).shape)


# --- Lagrange: hand derivations --------------------------------------------------------------
def test_rigid_bar_at_cg_matches_hand_derivation():
    """Bar on springs k1 (at -l1) and k2 (at +l2), coordinates y, theta at G.

    Hand: M = diag(m, J); K = [[k1+k2, k2 l2 - k1 l1], [., k1 l1^2 + k2 l2^2]]; C likewise.
    """
    T = m * d(y) ** 2 / 2 + J * d(th) ** 2 / 2
    d1, d2 = y - l1 * sp.sin(th), y + l2 * sp.sin(th)
    V = (k1 * d1**2 + k2 * d2**2) / 2
    D = (c1 * d(d1) ** 2 + c2 * d(d2) ** 2) / 2
    M, C, K = vs.lagrange(T, V, [y, th], D)
    assert same(M, [[m, 0], [0, J]])
    assert same(K, [[k1 + k2, k2 * l2 - k1 * l1], [k2 * l2 - k1 * l1, k1 * l1**2 + k2 * l2**2]])
    assert same(C, [[c1 + c2, c2 * l2 - c1 * l1], [c2 * l2 - c1 * l1, c1 * l1**2 + c2 * l2**2]])


def test_rigid_bar_at_end_matches_hand_derivation():
    """Coordinates y_A (end at spring 1) and theta; G at y_A + l1 theta, L = l1 + l2.

    Hand: M = [[m, m l1], [m l1, J + m l1^2]] (inertia coupling), K = [[k1+k2, k2 L], [k2 L, k2 L^2]].
    """
    xG, yG = l1 * sp.cos(th), y + l1 * sp.sin(th)
    T = m * (d(xG) ** 2 + d(yG) ** 2) / 2 + J * d(th) ** 2 / 2
    V = (k1 * y**2 + k2 * (y + (l1 + l2) * sp.sin(th)) ** 2) / 2
    M, C, K = vs.lagrange(T, V, [y, th])
    L = l1 + l2
    assert same(M, [[m, m * l1], [m * l1, J + m * l1**2]])
    assert same(K, [[k1 + k2, k2 * L], [k2 * L, k2 * L**2]])
    assert C == sp.zeros(2, 2)


def test_trailer_pendulum_linearisation_matches_hand_derivation():
    """Trailer M on springs k1, k2 and dampers c1, c2; uniform bar pendulum (m, l) hinged at
    its top; T has cos(theta) x' theta', V has -cos(theta).

    Hand: M = [[M+m, m l/2], [m l/2, m l^2/3]], K = diag(k1+k2, m g l/2), C = diag(c1+c2, 0).
    """
    Mt = sp.Symbol("M", positive=True)
    xC, yC = x + l / 2 * sp.sin(th), -l / 2 * sp.cos(th)
    T = (Mt * d(x) ** 2 + m * (d(xC) ** 2 + d(yC) ** 2) + m * l**2 / 12 * d(th) ** 2) / 2
    assert (sp.expand(T).coeff(sp.cos(th)) != 0)          # genuinely nonlinear T
    V = (k1 + k2) * x**2 / 2 + m * g * l / 2 * (1 - sp.cos(th))
    D = (c1 + c2) * d(x) ** 2 / 2
    M, C, K = vs.lagrange(T, V, [x, th], D)
    assert same(M, [[Mt + m, m * l / 2], [m * l / 2, m * l**2 / 3]])
    assert same(K, [[k1 + k2, 0], [0, m * g * l / 2]])
    assert same(C, [[c1 + c2, 0], [0, 0]])


def test_compressor_turbine_generator_matches_lecture_equations():
    """Lecture (Lagrange): J1 th1'' + (kt1+kt2) th1 - kt2 th2 = Mt1,
    J2 th2'' - kt2 th1 + (kt2+kt3) th2 - kt3 th3 = Mt2, J3 th3'' - kt3 th2 + kt3 th3 = Mt3."""
    th1, th2, th3 = dynamicsymbols("theta1 theta2 theta3")
    J1, J2, J3, kt1, kt2, kt3 = sp.symbols("J1 J2 J3 kt1 kt2 kt3", positive=True)
    Mt = sp.symbols("Mt1:4")
    T = (J1 * d(th1) ** 2 + J2 * d(th2) ** 2 + J3 * d(th3) ** 2) / 2
    V = (kt1 * th1**2 + kt2 * (th2 - th1) ** 2 + kt3 * (th3 - th2) ** 2) / 2
    eqs = vs.equations_of_motion(T, V, [th1, th2, th3], Q=Mt)
    dd = [f.diff(t, 2) for f in (th1, th2, th3)]
    hand = [J1 * dd[0] + (kt1 + kt2) * th1 - kt2 * th2,
            J2 * dd[1] - kt2 * th1 + (kt2 + kt3) * th2 - kt3 * th3,
            J3 * dd[2] - kt3 * th2 + kt3 * th3]
    for e, h, Q in zip(eqs, hand, Mt):
        assert sp.simplify(e.lhs - h) == 0 and e.rhs == Q
    M, C, K = vs.lagrange(T, V, [th1, th2, th3])
    assert same(M, sp.diag(J1, J2, J3))
    assert same(K, [[kt1 + kt2, -kt2, 0], [-kt2, kt2 + kt3, -kt3], [0, -kt3, kt3]])


def test_full_trailer_equations_and_their_jacobian():
    """Nonlinear equations against the hand (textbook) form, and a second route to M, C, K:
    the Jacobians of the full equations at rest w.r.t. q'', q', q must equal lagrange()."""
    Mt = sp.Symbol("M", positive=True)
    F, Mom = sp.Function("F")(t), sp.Function("M_t")(t)
    xC, yC = x + l / 2 * sp.sin(th), -l / 2 * sp.cos(th)
    T = (Mt * d(x) ** 2 + m * (d(xC) ** 2 + d(yC) ** 2) + m * l**2 / 12 * d(th) ** 2) / 2
    V = (k1 + k2) * x**2 / 2 + m * g * l / 2 * (1 - sp.cos(th))
    D = (c1 + c2) * d(x) ** 2 / 2
    Q = vs.generalized_forces([((F, 0), (x + l * sp.sin(th), -l * sp.cos(th))), (Mom, th)], [x, th])
    assert same(Q, [F, F * l * sp.cos(th) + Mom])
    eqs = vs.equations_of_motion(T, V, [x, th], D, Q)
    hand = [(Mt + m) * x.diff(t, 2) + m * l / 2 * (sp.cos(th) * th.diff(t, 2) - sp.sin(th) * d(th) ** 2)
            + (k1 + k2) * x + (c1 + c2) * d(x),
            m * l**2 / 3 * th.diff(t, 2) + m * l / 2 * sp.cos(th) * x.diff(t, 2) + m * g * l / 2 * sp.sin(th)]
    for e, h in zip(eqs, hand):
        assert sp.simplify(e.lhs - h) == 0
    lin = vs.lagrange(T, V, [x, th], D)
    q = [x, th]
    plain = sp.symbols("a0:6")
    rep = {**{qi.diff(t, 2): plain[i] for i, qi in enumerate(q)},
           **{qi.diff(t): plain[2 + i] for i, qi in enumerate(q)}}
    lhs = [e.lhs.subs(rep).subs({qi: plain[4 + i] for i, qi in enumerate(q)}) for e in eqs]
    zero = dict.fromkeys(plain, 0)
    for mat, off in ((lin.M, 0), (lin.C, 2), (lin.K, 4)):
        jac = sp.Matrix(2, 2, lambda i, j: sp.diff(lhs[i], plain[off + j]).subs(zero))
        assert same(jac, mat)


def test_result_object_unpacks_and_is_frozen():
    res = vs.lagrange(m * d(x) ** 2 / 2, k * x**2 / 2, x)
    M, C, K = res
    assert (M, C, K) == (sp.Matrix([[m]]), sp.Matrix([[0]]), sp.Matrix([[k]]))
    assert res.q == (x,) and res.dofs == ("x",) and res.free_symbols == {m, k}
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.M = sp.Matrix([[1]])
    with pytest.raises(TypeError):
        res.M[0, 0] = 1                      # ImmutableMatrix
    assert "SymbolicMatrices(n=1" in repr(res)


def test_dynamicsymbols_and_explicit_t_accepted():
    q = dynamicsymbols("q")
    M, C, K = vs.lagrange(2 * d(q) ** 2, 3 * q**2 + q**4, [q], t=dynamicsymbols._t)
    assert (M[0], K[0]) == (4, 6)


# --- Lagrange: bad input ---------------------------------------------------------------------
@pytest.mark.parametrize("T, V, D, match", [
    (m * d(x) ** 2 / 2, k * x**2 / 2 + m * g * x, None, r"not an equilibrium: dV/dx = g\*m"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2 / 2, k * x**2 + g * sp.cos(th + 1), None,
     r"not an equilibrium: dV/dtheta"),
    (m * d(x) ** 2 / 2 + m * x * d(th), k * (x**2 + th**2), None, r"linear in the velocity of theta"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2 + g * th * d(x), k * (x**2 + th**2), None,
     r"linear in the velocity of x"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2 + k * x**2, k * (x**2 + th**2), None, r"velocity-free part"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2, k * sp.cos(t) * (x**2 + th**2), None, r"explicitly on time"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2, k * (x**2 + th**2) * sp.Function("u")(t), None,
     r"u\(t\).*not in q"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2 + x.diff(t, 2) ** 2, k * (x**2 + th**2), None,
     r"first derivatives"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2, k * (x**2 + th**2), c1 * d(x), r"D must be quadratic"),
    (m * d(x) ** 2 / 2 + m * d(th) ** 2, k * (x**2 + th**2), c1 * (d(x) ** 2 + 1), r"D must vanish"),
])
def test_lagrange_rejects_bad_energies(T, V, D, match):
    with pytest.raises(ModelError, match=match):
        vs.lagrange(T, V, [x, th], D)


@pytest.mark.parametrize("q, match", [
    ([sp.Symbol("x")], r"q\[0\] must be a function of time"),
    ([], r"at least one coordinate"),
    ([x, sp.Function("z")(sp.Symbol("s"))], r"same time symbol"),
    ([x, x], r"distinct coordinates"),
    ([sp.Function("f")(t, t)], r"q\[0\] must be a function of time"),
])
def test_lagrange_rejects_bad_coordinates(q, match):
    with pytest.raises(ParameterError, match=match):
        vs.lagrange(m * d(x) ** 2 / 2, k * x**2 / 2, q)


def test_equations_and_forces_reject_bad_shapes():
    with pytest.raises(ShapeError, match=r"Q must have 1 entries.*got 2"):
        vs.equations_of_motion(m * d(x) ** 2 / 2, k * x**2 / 2, [x], Q=[1, 2])
    with pytest.raises(ShapeError, match=r"loads\[0\]: F has 2 components but r has 1"):
        vs.generalized_forces([((1, 0), (x,))], [x])
    with pytest.raises(ShapeError, match=r"loads\[0\] must be a pair"):
        vs.generalized_forces([(1, 2, 3)], [x])


# --- characteristic polynomial and exact eigenvalues -----------------------------------------
def chain3(mm, kk):
    return sp.diag(mm, mm, mm), kk * sp.Matrix([[2, -1, 0], [-1, 2, -1], [0, -1, 1]])


def test_characteristic_polynomial_of_the_lecture_chain():
    """MDOF lecture notes: with lambda = m omega^2/k, lambda^3 - 5 lambda^2 + 6 lambda - 1 = 0.
    det(K - w2 M) = k^3 det(K^ - Lambda I) = -k^3 (Lambda^3 - 5 Lambda^2 + 6 Lambda - 1)."""
    M, K = chain3(m, k)
    w2, L = sp.symbols("omega2 Lambda")
    p = vs.characteristic_polynomial(M, K, w2)
    assert sp.simplify(p.subs(w2, L * k / m) + k**3 * (L**3 - 5 * L**2 + 6 * L - 1)) == 0
    p_default = vs.characteristic_polynomial(M, K)
    assert sp.simplify(p_default.subs(vs.LAMBDA, w2) - p) == 0
    roots = sorted(float(r) for r in sp.Poly(L**3 - 5 * L**2 + 6 * L - 1, L).nroots())
    # the lecture prints 0.19806, 1.55496, 3.24698 (5 decimals): tolerance 5e-6
    assert np.allclose(roots, [0.19806, 1.55496, 3.24698], rtol=0, atol=5e-6)


def test_exact_eigenvalues_of_the_chain_equal_numeric_modes():
    """Exact (trigonometric-form) roots vs vk.modes of vk.chain: 1e-12 relative (eigh's bound
    n eps omega_max²/omega_1² = 1.1e-14; measured <= 1.9e-14 with any LAPACK driver and BLAS
    thread setting); the lecture's 5 decimals at half a unit, 5e-6."""
    M, K = chain3(1, 1)
    lam = vs.eigenvalues(M, K)
    assert all(not sp.sympify(v).has(sp.I) for v in lam)
    num = vk.modes(vk.chain([1.0] * 3, [1.0] * 3)).omega ** 2
    assert np.allclose([float(v) for v in lam], num, rtol=1e-12, atol=0)
    assert np.allclose([float(v) for v in lam], [0.19806, 1.55496, 3.24698], rtol=0, atol=5e-6)


def test_exact_modes_of_the_chain_satisfy_the_eigenproblem_and_match_the_lecture():
    """Residual (K - lambda M) X evaluated with 50 digits must be < 1e-40; first-normalised
    shapes as printed in the lecture to 4 decimals: [1, 1.8019, 2.2470], [1, 0.4450, -0.8019],
    [1, -1.2470, 0.5550] (half a unit of the 4th decimal, 5e-5; the exact values are >= 8e-6
    from their rounding boundaries, so the rounding of the float evaluation cannot matter)."""
    M, K = chain3(1, 1)
    r = vs.exact_modes(M, K)
    for j, lam in enumerate(r.eigenvalues):
        res = ((K - lam * M) * r.shapes[:, j]).evalf(50)
        assert max(abs(v) for v in res) < 1e-40
    lecture = np.array([[1, 1.8019, 2.2470], [1, 0.4450, -0.8019], [1, -1.2470, 0.5550]]).T
    assert np.allclose(np.array(r.shapes.evalf(20), dtype=float), lecture, rtol=0, atol=5e-5)
    assert r.multiplicity == (1, 1, 1) and r.normalization == "first"


def test_symbolic_chain_eigenvalues_are_sorted():
    """With positive symbols m, k the exact roots k*(...)/m must still come out ascending:
    numerically (m = k = 1) 0.19806 < 1.55496 < 3.24698 (lecture, atol 5e-6)."""
    lam = vs.eigenvalues(*chain3(m, k))
    vals = [float(v.subs({m: 1, k: 1})) for v in lam]
    assert np.allclose(vals, [0.19806, 1.55496, 3.24698], rtol=0, atol=5e-6)


def test_freight_cars_exact_frequencies():
    """MDOF lecture notes: omega = 0, sqrt(k/m), sqrt(3k/m) exactly; shapes [1,1,1], [1,0,-1], [1,-2,1]."""
    M = sp.diag(m, m, m)
    K = k * sp.Matrix([[1, -1, 0], [-1, 2, -1], [0, -1, 1]])
    r = vs.exact_modes(M, K)
    for got, want in zip(r.omega, (0, sp.sqrt(k / m), sp.sqrt(3 * k / m))):
        assert sp.simplify(got - want) == 0
    assert same(r.shapes, sp.Matrix([[1, 1, 1], [1, 0, -2], [1, -1, 1]]))
    assert vs.eigenvalues(M, K) == [0, k / m, 3 * k / m]


def test_repeated_eigenvalue_example():
    """MDOF lecture notes, repeated eigenvalues: M = diag(1, 2, 1), K = v v^T with v = [1, -2, 1]
    (rank 1, PSD): lambda = 0, 0 and lambda3 = v^T M^-1 v = 4, eigenvector M^-1 v = [1, -1, 1].
    Every vector with x1 - 2 x2 + x3 = 0 is a mode of lambda = 0: any combination works."""
    M = sp.diag(1, 2, 1)
    K = sp.Matrix([[1, -2, 1], [-2, 4, -2], [1, -2, 1]])
    assert vs.eigenvalues(M, K) == [0, 0, 4]
    r = vs.exact_modes(M, K)
    assert r.multiplicity == (2, 2, 1)
    assert list(r.shapes[:, 2]) == [1, -1, 1]
    X1, X2 = r.shapes[:, 0], r.shapes[:, 1]
    assert K * X1 == sp.zeros(3, 1) and K * X2 == sp.zeros(3, 1)
    assert (X1.T * M * X2)[0] == 0                  # M-orthogonal basis of the cluster
    assert X1[0] == 1 and X2[0] == 1                # first-component normalisation
    p = sp.Symbol("p")
    assert sp.expand(K * (p * X1 + X2)) == sp.zeros(3, 1)
    raw = vs.exact_modes(M, K, orthogonalize=False, normalize="none")
    assert all(K * raw.shapes[:, j] == sp.zeros(3, 1) for j in (0, 1))
    # numerically the same cluster: vk.modes flags the two rigid modes and finds 4 (eigh: eps
    # lambda_max ~ 1e-15 absolute, measured 8.9e-16; the rigid ones are set to 0)
    num = vk.modes(vk.System(np.diag([1.0, 2, 1]), np.array(K, dtype=float)))
    assert np.allclose(num.omega**2, [0, 0, 4], rtol=0, atol=1e-12) and num.rigid.tolist() == [True, True, False]


def test_mass_normalised_exact_modes():
    """X^T M X = I exactly for normalize='mass' (2-DOF, M = diag(2, 1), K = [[3, -1], [-1, 1]])."""
    M, K = sp.diag(2, 1), sp.Matrix([[3, -1], [-1, 1]])
    r = vs.exact_modes(M, K, normalize="mass")
    assert sp.simplify(r.shapes.T * M * r.shapes - sp.eye(2)) == sp.zeros(2, 2)
    assert sp.simplify(r.shapes.T * K * r.shapes - sp.diag(*r.eigenvalues)) == sp.zeros(2, 2)
    # hand: det = (3 - 2 lam)(1 - lam) - 1 = 2 lam^2 - 5 lam + 2 = 0  ->  lam = 1/2, 2
    assert r.eigenvalues == (sp.Rational(1, 2), 2)
    assert "ExactModes(normalization='mass')" in repr(r)


def test_eigen_bad_input():
    with pytest.raises(ShapeError, match=r"K must have shape \(2, 2\) like M; got shape \(3, 3\)"):
        vs.characteristic_polynomial(sp.eye(2), sp.eye(3))
    with pytest.raises(ShapeError, match=r"M must be a non-empty square matrix; got shape \(2, 3\)"):
        vs.eigenvalues(sp.zeros(2, 3), sp.zeros(2, 3))
    with pytest.raises(ParameterError, match=r"M must be non-singular"):
        vs.eigenvalues(sp.diag(1, 0), sp.eye(2))
    with pytest.raises(OptionError, match=r"normalize must be one of 'first', 'mass', 'none'; got 'unit'"):
        vs.exact_modes(sp.eye(2), sp.eye(2), normalize="unit")


# --- chain matrices and to_system ------------------------------------------------------------
@pytest.mark.parametrize("left", ["fixed", "free"])
@pytest.mark.parametrize("right", ["fixed", "free"])
@pytest.mark.parametrize("n", [1, 2, 4])
def test_chain_matrices_equal_vibkit_chain(n, left, right):
    """Same layout as vk.chain (springs left to right, one per gap plus one per fixed end):
    numbers substituted must reproduce vk.chain (sums of two springs, each correctly rounded
    in sympy's 53-bit Floats and in numpy: equal, measured 0; 1e-14 allows another order)."""
    sym = vs.chain_matrices(n, left, right, damped=True)
    nk = n - 1 + (left == "fixed") + (right == "fixed")
    rng = np.random.default_rng(n)
    ms, ks, cs = rng.uniform(0.5, 3, n), rng.uniform(0.5, 3, nk), rng.uniform(0.1, 1, nk)
    subs = {**{f"m{i + 1}": v for i, v in enumerate(ms)}, **{f"k{i + 1}": v for i, v in enumerate(ks)},
            **{f"c{i + 1}": v for i, v in enumerate(cs)}}
    got = sym.to_system(subs)
    ref = vk.chain(ms, ks, cs, left=left, right=right)
    for a in ("M", "K", "C"):
        assert np.allclose(getattr(got, a), getattr(ref, a), rtol=1e-14, atol=0)
    assert got.dofs == ref.dofs == tuple(f"x{i + 1}" for i in range(n))
    assert vs.chain_matrices(n, left, right).C == sp.zeros(n, n)


@settings(max_examples=20, deadline=None)
@given(st.lists(st.floats(0.1, 10.0), min_size=6, max_size=6))
def test_to_system_substitutes_numbers_property(vals):
    """Fixed-free 3-chain: K from symbols equals vibkit.builders.chain_matrix to 1e-14."""
    sym = vs.chain_matrices(3)
    names = ["m1", "m2", "m3", "k1", "k2", "k3"]
    s = vs.to_system(sym.M, sym.K, None, dict(zip(names, vals)))
    assert np.allclose(s.K, vk.builders.chain_matrix(vals[3:], 3), rtol=1e-14, atol=0)
    assert np.array_equal(np.diag(s.M), vals[:3])


def test_to_system_errors():
    sym = vs.chain_matrices(2)
    with pytest.raises(ParameterError, match=r"K still contains the free symbols k2"):
        sym.to_system({"m1": 1, "m2": 1, "k1": 1})
    with pytest.raises(ParameterError, match=r"subs names kk, which do not appear"):
        sym.to_system({"m1": 1, "m2": 1, "k1": 1, "k2": 1, "kk": 2})
    with pytest.raises(ParameterError, match=r"K must be real after substitution"):
        sym.to_system({"m1": 1, "m2": 1, "k1": sp.I, "k2": 1})
    with pytest.raises(ParameterError, match=r"M is not finite after substitution"):
        vs.to_system(sp.Matrix([[1 / m]]), sp.Matrix([[1]]), subs={"m": 0})
    with pytest.raises(DefinitenessError, match=r"M must be positive definite"):
        sym.to_system({"m1": -1, "m2": 1, "k1": 1, "k2": 1})
    # symbols are matched by name whatever their assumptions
    s = vs.to_system(sp.Matrix([[sp.Symbol("m")]]), sp.Matrix([[sp.Symbol("k", positive=True)]]),
                     subs={sp.Symbol("m", positive=True): 2.0, "k": 8.0})
    assert (s.M[0, 0], s.K[0, 0]) == (2.0, 8.0)


def test_chain_matrices_bad_input():
    with pytest.raises(OptionError, match=r"left must be one of 'fixed', 'free'; got 'clamped'"):
        vs.chain_matrices(3, left="clamped")
    with pytest.raises(ParameterError, match=r"n must be >= 1; got 0"):
        vs.chain_matrices(0)


def test_single_dof_exact_modes_and_polynomial_method():
    """1 DOF: lambda = k/m, shape [1]; the SymbolicMatrices method equals the function."""
    r = vs.exact_modes([[m]], [[k]])
    assert r.eigenvalues == (k / m,) and r.shapes == sp.Matrix([[1]]) and r.omega == (sp.sqrt(k / m),)
    sym = vs.chain_matrices(2)
    assert sym.characteristic_polynomial() == vs.characteristic_polynomial(sym.M, sym.K)


def test_characteristic_polynomial_rejects_non_symmetric_K():
    # vk.System rejects the same matrix; the symbolic route must not accept it silently
    from vibkit.errors import SymmetryError

    with pytest.raises(SymmetryError, match=r"K must be symmetric; K\[0, 1\]=-1 but K\[1, 0\]=0"):
        vs.characteristic_polynomial([[1, 0], [0, 1]], [[2, -1], [0, 1]])
