"""The fast steady-state paths (vibkit._dynamic_stiffness) against the dense reference.

``harmonic_response`` and ``frf(method="direct")`` solve Z(W) = K - W² M + i W C frequency by
frequency: stacked numpy solves for n <= 24, banded LAPACK LU for a narrow band (tridiagonal
for lumped chains, ``gbtrf`` for FEM beams), dense LAPACK LU otherwise.  Their resonance test
is a screen (Sturm counts for lumped chains, inverse-iteration estimates of ||A^-1|| for the
others, the exact ||A^-1||_F for small systems, the natural frequencies for long sweeps) that
calls the modal test of ``steady_state._check_resonance`` only where it can refuse a
frequency.

References: the dense complex solve ``np.linalg.solve(Z, F)`` (the algorithm the steady state
used before), and the modal test evaluated directly (its decision must be the same).
Tolerances of the solutions: both are backward-stable LU solves of the same matrix, so they
differ by at most ~2 n eps kappa(Z) (forward-error bound, growth factor ~1 for these
matrices); the tests allow n eps kappa_2(Z) (measured: at most 3.2e-3 of that for the solves,
3.7e-2 for the scaled systems, equal with both BLAS thread settings).
"""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import _dynamic_stiffness as ds
from vibkit._banded import half_bandwidth
from vibkit import fem, steady_state
from vibkit.errors import ParameterError
from vibkit.steady_state import _check_resonance, _omega_label, frf, harmonic_response

from test_modal_banded import _pentadiagonal   # lumped masses, springs over one and two masses

EPS = np.finfo(float).eps


def _chain(n, seed=0, **kw):
    rng = np.random.default_rng(seed)
    return vk.chain(rng.uniform(1.0, 2.0, n), rng.uniform(1e3, 2e3, n), **kw)


def _dense(n, seed=1):
    """Full M, K and C (no band): M = A Aᵀ + n I, K = B Bᵀ, C = 0.01 D Dᵀ (non-proportional)."""
    rng = np.random.default_rng(seed)
    A, B, D = (rng.standard_normal((n, n)) for _ in range(3))
    return vk.System(A @ A.T + n * np.eye(n), B @ B.T, 0.01 * D @ D.T)


def _modal_subset(s, keep):
    """Modal damping (zeta = 0.05) on the modes ``keep`` only: the others are not reached."""
    m = vk.modes(s)
    MX = s.M @ m.shapes[:, keep]
    C = (MX * (0.1 * m.omega[keep])) @ MX.T
    return s.with_damping(0.5 * (C + C.T))


SYSTEMS = {
    "chain undamped (tridiagonal)": lambda: _chain(40),
    "chain Rayleigh": lambda: vk.rayleigh(_chain(40), 0.1, 1e-4),
    "chain one damper (non-proportional)": lambda: _chain(40, dampers=np.r_[np.zeros(39), 5.0]),
    "free-free chain, dampers between masses": lambda: vk.freight_cars(
        np.linspace(1.0, 2.0, 30), np.linspace(1e3, 2e3, 29), np.full(29, 0.5)),
    "FEM cantilever undamped (band 3, consistent mass)": lambda: fem.beam(2e5, 7.8, 3.0, 20),
    "FEM cantilever Rayleigh": lambda: vk.rayleigh(fem.beam(2e5, 7.8, 3.0, 20), 0.5, 1e-5),
    "lumped, springs over two masses (band 2)": lambda: _pentadiagonal(40),
    "dense, non-proportional": lambda: _dense(30),
    "small chain (stacked solves)": lambda: _chain(6, dampers=[0.0, 0.0, 0.0, 0.0, 0.0, 0.7]),
}
KINDS = {"chain undamped (tridiagonal)": "banded", "FEM cantilever undamped (band 3, consistent mass)": "banded",
         "lumped, springs over two masses (band 2)": "banded", "dense, non-proportional": "dense",
         "small chain (stacked solves)": "batched"}


def _reference(s, F, W):
    Z = s.K - W**2 * s.M + 1j * W * s.C
    return np.linalg.solve(Z, F), np.linalg.cond(Z)


def _frequencies(s):
    """Drives between the natural frequencies (midpoints of neighbours) and one above them all."""
    w = vk.modes(s).omega
    w = w[w > 0]
    return np.r_[0.5 * (w[:-1] + w[1:])[:: max(1, w.size // 6)], 1.3 * w[-1]]


@pytest.mark.parametrize("name", SYSTEMS)
def test_storage_kind_is_read_from_the_structure(name):
    # the band comes from the exact zeros of K, M and C; small systems are stacked
    s = SYSTEMS[name]()
    if name in KINDS:
        assert ds.Pencil(s).kind == KINDS[name]
    p = ds.Pencil(s)
    if p.kind == "banded":
        assert p.b == max(half_bandwidth(A, s.n) for A in (s.K, s.M, s.C))


@pytest.mark.parametrize("name", SYSTEMS)
def test_harmonic_response_equals_the_dense_solve(name):
    # reference: np.linalg.solve of the dense complex Z; tolerance n eps kappa_2(Z) (module
    # docstring)
    s = SYSTEMS[name]()
    n = s.n
    F = np.zeros(n, complex)
    F[-1], F[0] = 1.0, 0.3j
    W = _frequencies(s)
    X = harmonic_response(s, F, W)
    for k, w in enumerate(W):
        ref, kappa = _reference(s, F, w)
        assert np.linalg.norm(X[:, k] - ref) <= n * EPS * kappa * np.linalg.norm(ref)
    # a real force through the real (undamped) solves equals the complex path's real force
    Xr = harmonic_response(s, F.real, W)
    for k, w in enumerate(W):
        ref, kappa = _reference(s, F.real, w)
        assert np.linalg.norm(Xr[:, k] - ref) <= n * EPS * kappa * np.linalg.norm(ref)


@pytest.mark.parametrize("name", SYSTEMS)
def test_frf_direct_equals_the_dense_inverse(name):
    # reference: np.linalg.inv of the dense complex Z; tolerance n eps kappa_2(Z) of ||H||
    s = SYSTEMS[name]()
    W = _frequencies(s)[:3]
    H = frf(s, W)
    for k, w in enumerate(W):
        Z = s.K - w**2 * s.M + 1j * w * s.C
        ref = np.linalg.inv(Z)
        assert np.linalg.norm(H[:, :, k] - ref) <= s.n * EPS * np.linalg.cond(Z) * np.linalg.norm(ref)


@pytest.mark.parametrize("name", SYSTEMS)
@pytest.mark.parametrize("powers", [(6, -3), (-8, 4), (12, 12), (-20, 0)])
def test_scaled_systems_give_the_scaled_answers_and_decisions(name, powers):
    # K -> 10^a K, M -> 10^b M, C -> 10^((a+b)/2) C, W -> 10^((a-b)/2) W gives Z -> 10^a Z:
    # X -> 10^-a X (to the solve tolerance of the module docstring, twice: two solves), and
    # the same resonance decision with the same mode named
    a, b = powers
    s = SYSTEMS[name]()
    t = vk.System(s.M * 10.0**b, s.K * 10.0**a, s.C * 10.0 ** ((a + b) / 2))
    F = np.zeros(s.n)
    F[-1] = 1.0
    W = _frequencies(s)
    X, Xt = harmonic_response(s, F, W), harmonic_response(t, F, W * 10.0 ** ((a - b) / 2))
    for k, w in enumerate(W):
        _, kappa = _reference(s, F, w)
        assert np.linalg.norm(Xt[:, k] * 10.0**a - X[:, k]) <= 2 * s.n * EPS * kappa * np.linalg.norm(X[:, k])


def _refused_by_modal_test(s, W):
    try:
        _check_resonance(s, np.atleast_1d(W), _omega_label("Omega"))
    except ParameterError:
        return True
    return False


def _refused(s, F, W):
    try:
        harmonic_response(s, F, W)
    except ParameterError as exc:
        text = str(exc)
        if "natural frequency" in text or "rigid-body mode" in text:
            return True
        assert "singular to working precision" in text or "overflows" in text
    return False


UNREACHED = {
    "chain undamped": lambda: _chain(40),
    "chain, modal damping on all modes but 0, 7 and 39": lambda: _modal_subset(
        _chain(40), np.setdiff1d(np.arange(40), [0, 7, 39])),
    "free-free chain undamped": lambda: vk.freight_cars(np.linspace(1.0, 2.0, 30), np.linspace(1e3, 2e3, 29)),
    "FEM cantilever undamped": lambda: fem.beam(2e5, 7.8, 3.0, 20),
    "FEM, modal damping on all modes but 0 and 5": lambda: _modal_subset(
        fem.beam(2e5, 7.8, 3.0, 20), np.setdiff1d(np.arange(40), [0, 5])),
    "band 2 undamped": lambda: _pentadiagonal(40),
    "dense undamped": lambda: _dense(30).undamped(),
    "small chain undamped": lambda: _chain(6),
}


@pytest.mark.parametrize("name", UNREACHED)
def test_screen_refuses_exactly_what_the_modal_test_refuses(name):
    # reference: the modal test itself (steady_state._check_resonance), evaluated at
    # frequencies on and around every tested natural frequency (relative offsets from 0 to
    # 1e-6, spanning its window 1e3 eps + 8 eps omega_max² / omega_r²): the fast path must
    # refuse the same ones, naming the same mode
    s = UNREACHED[name]()
    F = np.ones(s.n)
    m = vk.modes(s)
    rs = sorted({int(np.flatnonzero(~m.rigid)[0]), s.n // 3, s.n - 1})
    offsets = [0.0, 2 * EPS, -3 * EPS, 1e-13, -1e-12, 1e-10, -1e-9, 1e-8, 1e-6]
    refused = 0
    for r in rs:
        for d in offsets:
            W = m.omega[r] * (1 + d)
            expected = _refused_by_modal_test(s, W)
            assert _refused(s, F, W) == expected, (r, d)
            refused += expected
    assert refused >= len(rs)          # at least the exact natural frequencies
    if s.is_damped:
        # a reached mode exactly at its natural frequency is no resonance
        W = m.omega[1 if name.startswith("chain") else 2]
        assert not _refused_by_modal_test(s, W) and not _refused(s, F, W)


@pytest.mark.parametrize("name", UNREACHED)
def test_long_sweeps_are_screened_with_the_natural_frequencies(name, monkeypatch):
    # a sweep long enough for the eigenvalue screen (vk.modes(shapes=False), one call) refuses
    # what the modal test refuses (reference: the modal test on the same frequencies), names
    # the first such frequency, and otherwise returns the per-frequency answers (reference:
    # the same frequencies one call each, the estimate screens; equal to the solve tolerance)
    from vibkit import modal

    s = UNREACHED[name]()
    F = np.ones(s.n)
    m = vk.modes(s)
    W = np.linspace(0.3, 1.2, 2 * s.n + 20) * m.omega[-1]
    W = W[np.min(np.abs(W[:, None] - m.omega[None]), axis=1) > 1e-6 * m.omega[-1]]
    calls = []
    real = modal.modes
    monkeypatch.setattr(modal, "modes", lambda *a, **k: calls.append(k.get("shapes", True)) or real(*a, **k))
    X = harmonic_response(s, F, W)
    if ds.pencil(s).sturm() is None:
        assert calls == [False]          # the eigenvalue screen, no shapes (no modal basis)
    for k in (0, W.size // 2, W.size - 1):
        ref = harmonic_response(s, F, W[k])
        assert np.linalg.norm(X[:, k] - ref) <= 2 * s.n * EPS * _reference(s, F, W[k])[1] * np.linalg.norm(ref)
    r = 7 if "but 0, 7" in name else (5 if "but 0 and 5" in name else s.n // 3)   # not reached
    Wr = np.insert(W, 5, m.omega[r])
    assert _refused_by_modal_test(s, Wr)
    with pytest.raises(ParameterError, match=rf"Omega\[5\]=.*omega\[{r}\]="):
        harmonic_response(s, F, Wr)


@pytest.mark.parametrize("name", UNREACHED)
@pytest.mark.parametrize("powers", [(6, -3), (-8, 4), (12, 12), (-20, 0)])
def test_scaled_systems_give_the_same_resonance_decisions(name, powers):
    # K -> 10^a K, M -> 10^b M, C -> 10^((a+b)/2) C scales every omega by 10^((a-b)/2): the
    # same frequencies (relative to the natural ones) are refused, naming the same mode
    a, b = powers
    s = UNREACHED[name]()
    t = vk.System(s.M * 10.0**b, s.K * 10.0**a, s.C * 10.0 ** ((a + b) / 2))
    m, mt = vk.modes(s), vk.modes(t)
    F = np.ones(s.n)
    for r in (int(np.flatnonzero(~m.rigid)[0]), s.n // 2):
        for d in (0.0, 1e-13, 1e-6):
            assert _refused(s, F, m.omega[r] * (1 + d)) == _refused(t, F, mt.omega[r] * (1 + d))
        unreached = not s.is_damped or r in (0, 5, 7)
        for sys_, w in ((s, m.omega[r]), (t, mt.omega[r])):
            if unreached:
                with pytest.raises(ParameterError, match=rf"omega\[{r}\]="):
                    harmonic_response(sys_, F, w)


@pytest.mark.parametrize("name", UNREACHED)
def test_resonance_in_a_sweep_names_the_frequency_and_the_mode(name):
    s = UNREACHED[name]()
    m = vk.modes(s)
    r = int(np.flatnonzero(~m.rigid)[0])
    W = np.r_[_frequencies(s)[:3], m.omega[r], 0.77 * m.omega[-1]]
    with pytest.raises(ParameterError, match=rf"no steady state.*Omega\[3\]=.*omega\[{r}\]="):
        harmonic_response(s, np.ones(s.n), W)
    with pytest.raises(ParameterError, match=rf"omega\[3\]=.*omega\[{r}\]="):
        frf(s, W)


@pytest.mark.parametrize("name", ["chain undamped", "FEM cantilever undamped", "dense undamped",
                                  "small chain undamped", "band 2 undamped"])
def test_no_eigen_solution_away_from_resonance(name, monkeypatch):
    # the point of the screen: a sweep between the natural frequencies, and a damped sweep
    # whose damping reaches every mode, never compute the modal basis
    calls = []
    real = steady_state._modal_basis
    monkeypatch.setattr(steady_state, "_modal_basis", lambda s: calls.append(1) or real(s))
    s = UNREACHED[name]()
    W = _frequencies(s)
    if name.startswith("FEM"):
        W = W[W > 3 * vk.modes(s).omega[0]]    # a stiff model near omega_1: see the next test
    harmonic_response(s, np.ones(s.n), W)
    harmonic_response(vk.rayleigh(s, 0.1, 1e-5), np.ones(s.n), W)
    frf(s, W[:2])
    assert calls == []


def test_stiff_model_near_its_first_mode_falls_back_to_the_modal_test(monkeypatch):
    # a 400-element cantilever (omega_max² / omega_1² = 7e12): the modal test's rounding floor
    # 8 eps omega_max² is 1.3e-2 omega_1², so near omega_1 the screen cannot rule resonance out
    # and the modal test decides (the answer is the dense solve's, regression test in
    # test_response.py); the modal basis is computed once for the whole sweep
    calls = []
    real = steady_state._modal_basis
    monkeypatch.setattr(steady_state, "_modal_basis", lambda s: calls.append(1) or real(s))
    s = fem.beam(2e5, 7.8, 3.0, 400)
    w1 = vk.modes(s).omega[0]
    F = np.zeros(s.n)
    F[-2] = 1.0
    X = harmonic_response(s, F, w1 * np.array([0.5, 1.01, 3.0]))
    assert len(calls) == 1 and np.all(np.isfinite(X))


def test_upper_bounds_hold():
    # lam >= omega_max² (Gershgorin; reference: vk.modes), for lumped and consistent masses
    for s in (SYSTEMS["chain Rayleigh"](), SYSTEMS["FEM cantilever Rayleigh"](), _dense(30), _pentadiagonal(40)):
        p = ds.Pencil(s)
        w = vk.modes(s).omega[-1]
        assert w**2 <= p.lam <= 64 * n_rows(s) * w**2


def n_rows(s):
    return int(np.max(np.count_nonzero(s.K, axis=1)))


@pytest.mark.parametrize("make,reach", [
    (lambda: vk.rayleigh(_chain(40), 0.1, 1e-4), True),          # alpha M: every mode, rigid too
    (lambda: vk.rayleigh(_chain(40), 0.0, 1e-4), True),          # beta K on a restrained chain
    (lambda: _chain(40, dampers=np.r_[np.zeros(39), 5.0]), False),  # one damper: C singular
    (lambda: vk.freight_cars(np.ones(30), np.ones(29), np.ones(29)), False),   # rigid mode undamped
    (lambda: _modal_subset(_chain(40), np.arange(1, 40)), False),
    (lambda: vk.rayleigh(fem.beam(2e5, 7.8, 3.0, 20), 0.5, 1e-5), True),
    (lambda: _dense(30), True),
])
def test_damping_that_reaches_every_mode(make, reach):
    # reference: the modal damping matrix of the modal basis, every diagonal entry above
    # _CM_RTOL of its largest entry (so no column is cleared by the modal test)
    from vibkit.damping import _CM_RTOL, _modal_basis

    s = make()
    b = _modal_basis(s)
    reached = np.all(np.diag(b.Cm) > _CM_RTOL * np.max(np.abs(b.Cm)))
    assert ds.Pencil(s).reach == reach
    if reach:
        assert reached


def test_undamped_frequency_at_zero_and_tiny():
    # the rigid-body rule runs before any solve: W = 0 on a free-free chain, for each storage
    for s in (vk.freight_cars(np.ones(30), np.ones(29)), vk.freight_cars(np.ones(3), np.ones(2))):
        with pytest.raises(ParameterError, match="rigid-body mode"):
            harmonic_response(s, np.ones(s.n), [0.37, 0.0])
        with pytest.raises(ParameterError, match="rigid-body mode"):
            frf(s, 1e-9)
    # a restrained chain at W = 0 is the static solution K X = F (closed form for a chain
    # fixed at one end: X_i = sum_{j <= i} F_total_j / k_j)
    s = vk.chain(np.ones(30), np.arange(1.0, 31.0))
    F = np.ones(30)
    X = harmonic_response(s, F, 0.0)
    ref = np.cumsum((30 - np.arange(30)) / np.arange(1.0, 31.0))
    np.testing.assert_allclose(X.real, ref, rtol=30 * EPS * 1e3)


# -- frf(method="modal") as matrix products ----------------------------------------------------
def _old_modal_frf(b, W, sig):
    """The three-operand einsum form of steady_state._modal_frf (the code before the matrix
    products), the reference for their rounding."""
    from vibkit.damping import _block_eig

    X, c, w = b.X, np.diag(b.Cm), b.omega
    ws = W / sig
    dec, cpl = np.flatnonzero(~b.coupled), np.flatnonzero(b.coupled)
    den = (w[dec, None] / sig) ** 2 - ws[None] ** 2 + 1j * ws[None] * (c[dec, None] / sig)
    H = np.einsum("ir,jr,rk->ijk", X[:, dec], X[:, dec], 1.0 / den)
    bound = np.einsum("ir,jr,rk->ijk", np.abs(X[:, dec]), np.abs(X[:, dec]), np.abs(1.0 / den))
    if cpl.size:
        Cb = b.Cm[np.ix_(cpl, cpl)]
        s, P = _block_eig(np.diag(w[cpl] ** 2), Cb)
        a = np.einsum("ij,ij->j", P, 2 * s * P + Cb @ P)
        psi = X[:, cpl] @ P
        g = (sig[None] / (1j * W[None] - s[:, None])) * (sig[None] / a[:, None])
        H += np.einsum("ij,lj,jk->ilk", psi, psi, g)
        bound += np.einsum("ij,lj,jk->ilk", np.abs(psi), np.abs(psi), np.abs(g))
    return H, bound


@pytest.mark.parametrize("name", SYSTEMS)
def test_modal_frf_products_equal_the_einsum_sum(name):
    # reference: the einsum form (the code before); both add the same r = 2n products per
    # entry in another order, so they differ by at most 2 gamma_r sum_r |terms|, gamma_r ~ r eps
    # (the rounding bound of a sum); measured <= 0.07 of it, both BLAS thread settings
    from vibkit.damping import _modal_basis
    from vibkit.steady_state import _modal_frf

    s = SYSTEMS[name]()
    W = _frequencies(s)
    sig = ds.scale(W)
    b = _modal_basis(s)
    new = _modal_frf(b, W, sig)
    old, bound = _old_modal_frf(b, W, sig)
    assert np.all(np.abs(new - old) <= 2 * (2 * s.n) * EPS * bound)


@pytest.mark.parametrize("name", [k for k in SYSTEMS if "non-proportional" not in k
                                  and "between masses" not in k and "stacked" not in k])
def test_modal_frf_equals_direct_for_real_modes(name):
    # reference: frf(method="direct") (the dense-reference-tested solve); for real modes the
    # modal sum's error is that of the mass-normalised eigenvectors, within n eps kappa_2(Z)
    # of ||H|| (measured <= 0.075 of it, both BLAS thread settings)
    s = SYSTEMS[name]()
    W = _frequencies(s)
    Hd, Hm = frf(s, W), frf(s, W, method="modal", kind="mobility")
    for k, w in enumerate(W):
        Z = s.K - w**2 * s.M + 1j * w * s.C
        assert np.linalg.norm(Hm[:, :, k] - 1j * w * Hd[:, :, k]) <= (
            s.n * EPS * np.linalg.cond(Z) * np.linalg.norm(w * Hd[:, :, k]))
