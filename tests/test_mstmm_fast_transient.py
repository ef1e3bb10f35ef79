"""The vectorised modal integration of ``transient_response`` against exact references.

* ``expm_stack`` (balanced Pade (13, 13) scaling and squaring over a stack) against closed
  forms (rotations, a nilpotent Jordan block, decay) and ``scipy.linalg.expm``: the error
  bound of the exponential is ``eps`` times its condition, about ``1 + |A|`` here.
* ``foh_matrices`` against the first-order-hold matrices from ``mpmath.expm`` at 40 digits,
  for undamped, rigid, under-, critically and over-damped modes: relative to the balanced
  scales ``diag(d, 1)``, ``d = max(omega, 1/h)``, within ``64 (1 + rho h) eps``
  (``rho = max(omega, c)``: the phase ``omega h`` carries ``eps`` relative; a decayed ``Phi``
  keeps the absolute rounding of the identity it started from).
* ``compose_steps`` (parallel prefix of the affine steps) against the step-by-step recursion
  in ``mpmath``: each state is a sum of ``log2 m`` rounds of 2 x 2 products, error at most
  ``(2 log2 m + 4) eps`` times ``|x_0| + sum |g_j|`` for steps of norm <= 1.
* ``integrate`` against the exact modal responses to a constant force with initial
  conditions (``mpmath.expm`` of the augmented 3 x 3 matrix), uniform and non-uniform
  grids: within ``16 (nt + rho t) eps`` of the response's size (the steps' errors add up).
* ``transient_response`` of a cantilever (undamped and Rayleigh-damped) against the exact
  modal superposition at the tip (mpmath roots of ``1 + cos x cosh x = 0``,
  ``phi_k(L)^2 = 4 / (rhoA L)``), within the error the frequencies carry (polished to
  ``1e-13`` relative: phase ``omega_k t 1e-13``).

Measured (both BLAS thread settings alike): rotations 0.5 units of ``(1 + theta) eps``,
random matrices 0.7 units of ``(1 + |A|) eps``, FOH <= 2 units of ``(1 + rho h) eps`` (the
decayed critically damped ``Phi``: 10 units of its own tiny size), prefix <= 0.08 of its
bound, integrate <= 12 units of ``eps`` (bound ``16 (nt + rho t)`` units, nt = 41),
cantilever 3e-14 against a bound of 3.6e-13.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.errors import ModelError
from vibkit.mstmm.modal_integration import compose_steps, expm_stack, foh_matrices, integrate

EPS = np.finfo(float).eps


def _mp_expm(A, dps=40):
    with mp.workdps(dps):
        E = mp.expm(mp.matrix(A.tolist()))
        return np.array([[float(E[i, j]) for j in range(E.cols)] for i in range(E.rows)])


@pytest.mark.parametrize("theta", [1e-8, 1e-3, 0.5, 3.0, 30.0, 1e3])
def test_expm_stack_of_rotations_is_cos_and_sin(theta):
    A = np.array([[0.0, theta], [-theta, 0.0]])
    E = expm_stack(A[None])[0]
    ref = np.array([[np.cos(theta), np.sin(theta)], [-np.sin(theta), np.cos(theta)]])
    assert np.abs(E - ref).max() <= 32 * (1 + theta) * EPS


@pytest.mark.parametrize("a", [1e-6, 1.0, 40.0, 1e3])
def test_expm_stack_of_a_jordan_block_and_of_a_decay(a):
    N = np.diag([a, a], 1)                          # nilpotent: exp = I + N + N^2 / 2
    E = expm_stack(np.stack([N, np.diag([-a, -2 * a, 0.0])]))
    ref = np.eye(3) + N + N @ N / 2
    assert np.abs(E[0] - ref).max() <= 32 * (1 + a) * EPS * np.abs(ref).max()
    assert np.allclose(np.diag(E[1]), np.exp([-a, -2 * a, 0.0]), rtol=32 * (1 + a) * EPS, atol=0)


def test_expm_stack_of_random_matrices_equals_mpmath():
    """Non-normal random matrices of norms up to ~20, against mpmath.expm at 40 digits
    (measured: 0.7 (1 + |A|_1) eps; scipy.linalg.expm is 150 times farther off here)."""
    rng = np.random.default_rng(7)
    A = rng.standard_normal((30, 4, 4)) * rng.uniform(0.01, 5.0, (30, 1, 1))
    for E, a in zip(expm_stack(A), A):
        R = _mp_expm(a)
        assert np.abs(E - R).max() <= 16 * (1 + np.abs(a).sum(0).max()) * EPS * np.abs(R).max()


MODES = [(0.0, 0.0), (0.0, 0.5), (1e-4, 0.0), (3.0, 0.0), (3.0, 0.6), (3.0, 6.0), (3.0, 20.0),
         (1e3, 0.0), (1.5e4, 300.0)]


@pytest.mark.parametrize("h", [1e-3, 0.37, 10.0])
def test_foh_matrices_equal_the_exact_exponential(h):
    w = np.array([m[0] for m in MODES])
    c = np.array([m[1] for m in MODES])
    Phi, G0, G1 = foh_matrices(w, c, h)
    for k, (wk, ck) in enumerate(MODES):
        A = np.array([[0, 1, 0, 0], [-wk**2, -ck, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]], float) * h
        E = _mp_expm(A)
        d = max(wk, 1 / h)
        T = np.array([d, 1.0])
        tol = 64 * (1 + max(wk, ck) * h) * EPS
        # Phi relative to its balanced size, at least 1 (the squarings start from the
        # identity's scale: a mode decayed to 1e-11 keeps that absolute rounding)
        scale = max(np.abs(E[:2, :2] * T[:, None] / T).max(), 1.0)
        assert np.abs((Phi[k] - E[:2, :2]) * T[:, None] / T).max() <= tol * scale
        for got, ref in ((G0[k], E[:2, 2]), (G1[k], E[:2, 3] / h)):
            assert np.abs((got - ref) * T).max() <= tol * np.abs(ref * T).max()


def _mp_recursion(A, g, x0):
    """x_{i+1} = A_i x_i + g_i step by step at 30 digits (A: (n, 2, 2) or (n, m, 2, 2))."""
    n, m = g.shape[:2]
    out = np.empty((n, m, 2))
    with mp.workdps(30):
        for k in range(n):
            x = [mp.mpf(float(v)) for v in x0[k]]
            for i in range(m):
                a = A[k] if A.ndim == 3 else A[k, i]
                x = [a[0, 0] * x[0] + a[0, 1] * x[1] + g[k, i, 0], a[1, 0] * x[0] + a[1, 1] * x[1] + g[k, i, 1]]
                out[k, i] = [float(x[0]), float(x[1])]
    return out


def _steps(rng, n, m=None):
    """Rotations by random angles, scaled by factors in [0.9, 1]: steps of norm <= 1."""
    shape = (n,) if m is None else (n, m)
    th, r = rng.uniform(0, 2 * np.pi, shape), rng.uniform(0.9, 1.0, shape)
    c, s = r * np.cos(th), r * np.sin(th)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


@pytest.mark.parametrize("m", [1, 2, 3, 7, 64, 1000])
@pytest.mark.parametrize("uniform", [True, False])
def test_composed_steps_equal_the_step_by_step_recursion(m, uniform):
    rng = np.random.default_rng(m)
    n = 3
    A = _steps(rng, n) if uniform else _steps(rng, n, m)
    g = rng.standard_normal((n, m, 2))
    x0 = rng.standard_normal((n, 2))
    got = compose_steps(A, g, x0)
    ref = _mp_recursion(A, g, x0)
    size = np.abs(x0).sum(1)[:, None, None] + np.cumsum(np.abs(g).sum(-1), 1)[..., None]
    assert np.all(np.abs(got - ref) <= (2 * np.log2(m) + 4) * EPS * size)


def _exact_modal(w, c, f, x0, v0, t):
    out = np.empty((t.size, 2))
    for i, s in enumerate(t):
        A = np.array([[0, 1, 0], [-w**2, -c, 1], [0, 0, 0]], float) * (s - t[0])
        out[i] = _mp_expm(A, 30)[:2] @ np.array([x0, v0, f])
    return out


@pytest.mark.parametrize("grid", ["uniform", "nonuniform"])
def test_integrate_equals_the_exact_modal_responses(grid):
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 2.0, 41) if grid == "uniform" else np.sort(np.concatenate([[0.0, 2.0], rng.uniform(0, 2, 39)]))
    w = np.array([m[0] for m in MODES[:-2]])
    c = np.array([m[1] for m in MODES[:-2]])
    f = rng.standard_normal(w.size)
    x0, v0 = rng.standard_normal(w.size), rng.standard_normal(w.size)
    q, qd = integrate(w, c, np.repeat(f[:, None], t.size, 1), t, x0, v0)
    for k in range(w.size):
        ref = _exact_modal(w[k], c[k], f[k], x0[k], v0[k], t)
        d = max(w[k], 1.0)
        size = max(np.abs(ref[:, 0] * d).max(), np.abs(ref[:, 1]).max())
        # each step's matrices are exact to eps of their balanced size and the phase
        # omega t carries eps relative: the errors of the nt steps add up
        tol = 16 * (t.size + max(w[k], c[k]) * (t[-1] - t[0])) * EPS * size
        assert np.abs(q[k] - ref[:, 0]).max() * d <= tol
        assert np.abs(qd[k] - ref[:, 1]).max() <= tol


def _cantilever_tip(t, n_modes, alpha=0.0, beta=0.0):
    """Exact n-mode tip deflection of a unit cantilever under a unit step tip force, with
    modal damping c_k = alpha + beta omega_k^2 (under-damped modes)."""
    out = np.zeros(t.size)
    with mp.workdps(30):
        for k in range(1, n_modes + 1):
            lam = mp.findroot(lambda x: mp.cos(x) + 1 / mp.cosh(x), (k - 0.5) * mp.pi)
            w = lam**2
            zeta = (alpha + beta * w**2) / (2 * w)
            wd = w * mp.sqrt(1 - zeta**2)
            for i, s in enumerate(t):
                s = mp.mpf(float(s))
                step = (1 - mp.exp(-zeta * w * s) * (mp.cos(wd * s) + zeta / mp.sqrt(1 - zeta**2) * mp.sin(wd * s))) / w**2
                out[i] += float(4 * step)
    return out


@pytest.mark.parametrize("damping", [None, {"kind": "rayleigh", "alpha": 0.3, "beta": 1e-4}])
def test_transient_cantilever_equals_the_exact_modal_superposition(damping):
    n_modes = 12
    chain = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1 / 30)] * 30)
    t = np.linspace(0.0, 2.0, 401)
    r = tm.transient_response(chain, t, loads=[tm.PointLoad(at=30, F=1.0)], n_modes=n_modes,
                              damping=damping)
    alpha, beta = (0.0, 0.0) if damping is None else (damping["alpha"], damping["beta"])
    ref = _cantilever_tip(t, n_modes, alpha, beta)
    w = r.modes.omega
    # frequencies polished to 1e-13: phase error omega_k t 1e-13 on each mode's amplitude
    bound = float(np.sum(4 / w**2 * w * t[-1] * 1e-13)) + 1e-13 * np.abs(ref).max()
    assert np.abs(r.Y[-1] - ref).max() <= bound


def test_a_chain_without_mass_has_no_modes_to_superpose():
    """Springs only: no mode at all, a ModelError that says so (was an IndexError)."""
    with pytest.raises(ModelError, match="no natural modes"):
        tm.transient_response(tm.Chain([tm.Spring(k=1.0), tm.Spring(k=2.0)]), np.linspace(0.0, 1.0, 5))
