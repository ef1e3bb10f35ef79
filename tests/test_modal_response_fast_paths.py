"""Fast paths of the modal time responses against references.

* ``damping._modal_basis``: C_m = Xᵀ (C X) with C X from the diagonals of a banded C, no
  products for C = 0, and the cluster rotation applied to C_m's rows and columns instead of
  recomputing Xᵀ C X.  Reference: the dense products of the code before.
* ``_first_order_hold.foh_single`` (single modes: the balanced transition matrices of
  ``mstmm.modal_integration``, the 2 x 2 steps written out) against the closed-form SDOF
  responses (free vibration; a step force from rest), on even and uneven time grids.
* ``response._modal_load`` (only the loaded rows of F) against Xᵀ F.
"""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import fem
from vibkit._banded import half_bandwidth
from vibkit.damping import _CM_RTOL, _modal_basis, _times
from vibkit.response import _modal_load, forced_response, free_response

EPS = np.finfo(float).eps


def _chain(n, seed=0, **kw):
    rng = np.random.default_rng(seed)
    return vk.chain(rng.uniform(1.0, 2.0, n), rng.uniform(1e3, 2e3, n), **kw)


def _twins(n):
    """Two identical uncoupled chains: every eigenvalue repeated (clusters of two)."""
    s = _chain(n)
    Z = np.zeros((n, n))
    return vk.System(np.block([[s.M, Z], [Z, s.M]]), np.block([[s.K, Z], [Z, s.K]]))


@pytest.mark.parametrize("make", [
    lambda: vk.rayleigh(_chain(60), 0.01, 1e-4),                 # band 1
    lambda: _chain(60, dampers=np.r_[np.zeros(59), 3.0]),        # one damper
    lambda: vk.rayleigh(fem.beam(2e5, 7.8, 3.0, 30), 0.5, 1e-5),  # band 3
    lambda: vk.rayleigh(_twins(30), 0.1, 1e-4),                  # clusters, proportional
    lambda: _twins(30).with_damping(np.diag(np.r_[np.zeros(59), 2.0])),   # clusters, one damper
])
def test_modal_damping_matrix_equals_the_dense_products(make):
    # reference: Xᵀ C X by dense products with the basis after the cluster rotation (the code
    # before); the rotation is applied to C_m's rows and columns (Q̃ᵀ C_m Q̃), which differs
    # by the rounding of those products, <= 4 n eps max|C_m| (measured 0.004 of it, both BLAS
    # thread settings); entries cleared as rounding
    # noise (<= _CM_RTOL max|C_m|) may differ only where the reference is below twice that
    s = make()
    b = _modal_basis(s)
    ref = b.X.T @ s.C @ b.X
    ref = 0.5 * (ref + ref.T)
    scale = np.max(np.abs(ref))
    kept = b.Cm != 0
    assert np.all(np.abs(b.Cm - ref)[kept] <= 4 * s.n * EPS * scale)
    assert np.all(np.abs(ref[~kept]) <= 2 * _CM_RTOL * scale)


def test_undamped_basis_has_no_products():
    b = _modal_basis(_chain(40))
    assert not np.any(b.Cm) and not np.any(b.coupled)


@pytest.mark.parametrize("make", [lambda: _chain(64).K, lambda: fem.beam(2e5, 7.8, 3.0, 30).M,
                                  lambda: np.random.default_rng(3).standard_normal((64, 64))])
def test_band_product_equals_the_matrix_product(make):
    # reference: A @ X; the diagonal sums add the same (at most 2b + 1) products per entry in
    # another order: within 2 (2b + 1) eps (|A| |X|) entrywise (rounding bound of a sum)
    A = make()
    A = 0.5 * (A + A.T)
    X = np.random.default_rng(4).standard_normal((A.shape[0], 7))
    b = half_bandwidth(A, A.shape[0])
    np.testing.assert_array_less(np.abs(_times(A, X) - A @ X), 2 * (2 * b + 1) * EPS * (np.abs(A) @ np.abs(X)) + 1e-300)


@pytest.mark.parametrize("nb,nt", [(1, 3), (2, 5), (3, 100), (50, 1000), (7, 2049), (120, 777)])
def test_blocked_steps_equal_the_step_by_step_recursion(nb, nt):
    # reference: _steps_2x2, one step at a time; the blocks form the same products in another
    # association, so they differ by the rounding of nt steps: <= 4 nt eps of the largest
    # state (error growth linear in the number of steps for |eig Phi| <= 1; measured <= 0.02
    # of it, both BLAS thread settings)
    from vibkit._first_order_hold import _blocked_steps, _steps_2x2

    rng = np.random.default_rng(nb * nt)
    th, r = rng.uniform(0.0, 0.3, nb), np.exp(-rng.uniform(0.0, 0.01, nb))
    coef = (r * np.cos(th), r * np.sin(th), -r * np.sin(th), r * np.cos(th))
    g0, g1 = rng.standard_normal((nt - 1, nb)), rng.standard_normal((nt - 1, nb))
    Q, V = np.empty((nt, nb)), np.empty((nt, nb))
    Q[0], V[0] = rng.standard_normal(nb), rng.standard_normal(nb)
    Qr, Vr = Q.copy(), V.copy()
    _blocked_steps(coef, g0, g1, Q, V)
    _steps_2x2([coef], None, g0, g1, Qr, Vr, 0, nt - 1)
    assert np.max(np.abs(Q - Qr)) <= 4 * nt * EPS * np.max(np.abs(Qr))
    assert np.max(np.abs(V - Vr)) <= 4 * nt * EPS * np.max(np.abs(Vr))


def _closed_form(s, t, x0, v0, F0):
    """Free vibration from (x0, v0) plus the step response to F0 from rest, every mode
    under-damped (closed forms of q'' + c q' + w² q = p, with eigh of the pencil)."""
    import scipy.linalg

    w2, X = scipy.linalg.eigh(s.K, s.M)
    a = 0.5 * np.einsum("ir,ir->r", X, s.C @ X)
    wd = np.sqrt(w2 - a * a)
    q0, p0, f = X.T @ (s.M @ x0), X.T @ (s.M @ v0), X.T @ F0
    e = np.exp(-a[:, None] * t[None])
    cs, sn = np.cos(wd[:, None] * t[None]), np.sin(wd[:, None] * t[None])
    q = e * (q0[:, None] * cs + ((p0 + a * q0) / wd)[:, None] * sn)
    qd = e * (p0[:, None] * cs - ((w2 * q0 + a * p0) / wd)[:, None] * sn)
    q += (f / w2)[:, None] * (1 - e * (cs + (a / wd)[:, None] * sn))
    qd += (f / wd)[:, None] * e * sn
    return X @ q, X @ qd


@pytest.mark.parametrize("n", [30, 100, 300])       # blocked (<= 256 modes) and plain steps
def test_step_and_free_response_equal_the_closed_forms(n):
    # reference: the closed-form SDOF solutions in modal coordinates (eigh of the pencil, an
    # independent eigen-solution); a constant force is piecewise linear, so the first-order
    # hold is exact: the difference is rounding, <= 1e-11 of the largest displacement and
    # velocity (the recursion's rounding, 4 nt eps = 9e-13 for 1000 steps, plus the
    # eigenvectors', measured <= 9e-14 with both BLAS thread settings)
    s = vk.rayleigh(_chain(n), 0.01, 1e-4)
    t = np.linspace(0.0, 1.0, 1000)
    rng = np.random.default_rng(n)
    x0, v0 = rng.standard_normal(n), rng.standard_normal(n)
    F0 = np.zeros(n)
    F0[-1] = 1.0
    x, v = _closed_form(s, t, x0, v0, F0)
    r = forced_response(s, t, F0[:, None] * np.ones(t.size), x0, v0)
    assert np.max(np.abs(r.x - x)) <= 1e-11 * np.max(np.abs(x))
    assert np.max(np.abs(r.v - v)) <= 1e-11 * np.max(np.abs(v))
    x, v = _closed_form(s, t, x0, v0, np.zeros(n))
    r = free_response(s, t, x0, v0)
    assert np.max(np.abs(r.x - x)) <= 1e-11 * np.max(np.abs(x))
    assert np.max(np.abs(r.v - v)) <= 1e-11 * np.max(np.abs(v))


def test_uneven_time_steps_use_every_step_size():
    # reference: the same response on a grid of two step sizes (the recursion switches
    # between their transitions) equals the closed form at those times, same tolerance
    s = vk.rayleigh(_chain(40), 0.01, 1e-4)
    t = np.r_[np.linspace(0.0, 0.5, 400, endpoint=False), np.linspace(0.5, 1.0, 200)]
    x0 = np.random.default_rng(1).standard_normal(40)
    F0 = np.zeros(40)
    F0[3] = 2.0
    x, v = _closed_form(s, t, x0, np.zeros(40), F0)
    r = forced_response(s, t, F0[:, None] * np.ones(t.size), x0)
    assert np.max(np.abs(r.x - x)) <= 1e-11 * np.max(np.abs(x))


def test_loaded_rows_only():
    # reference: Xᵀ F (all rows): the zero rows of F add exact zeros
    X = np.random.default_rng(5).standard_normal((50, 50))
    F = np.zeros((50, 30))
    F[[3, 17]] = np.random.default_rng(6).standard_normal((2, 30))
    np.testing.assert_allclose(_modal_load(X, F), X.T @ F, rtol=4 * EPS, atol=1e-300)
    G = np.random.default_rng(7).standard_normal((50, 30))
    np.testing.assert_array_equal(_modal_load(X, G), X.T @ G)
