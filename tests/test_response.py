"""Free, forced, harmonic, FRF and periodic response against closed forms and second methods.

Every numerical test names its reference and tolerance.  "direct" is scipy DOP853 on the
physical equations (rtol 1e-11, atol 1e-12 of the solution's peak); "modal" is mode
superposition, exact for sampled (piecewise-linear) forces.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

import vibkit as vk
from vibkit.builders import chain_matrix
from vibkit.errors import NotFiniteError, OptionError, ParameterError, ShapeError, TimeGridError
from vibkit.response import ModalConstants, Response, forced_response, free_response, modal_constants
from vibkit.steady_state import frf, harmonic_response, periodic_response


def rel(a, b):
    """max |a - b| / max |b|."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


# -- Patel's lecture: the 3-DOF chain -------------------------------------------------------
def chain3(m=1.0, k=1.0):
    return vk.chain([m, m, m], [k, k, k])


def closed_form_chain3(m=1.0, k=1.0):
    """Fixed-free chain of 3 equal masses: omega_j = 2 sqrt(k/m) sin((2j-1) pi / 14),
    X_j(i) = sin(i (2j-1) pi / 7), i = 1..3 (textbook closed form), first component scaled to 1."""
    j = np.arange(1, 4)
    w = 2 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / 14)
    X = np.sin(np.outer(np.arange(1, 4), (2 * j - 1) * np.pi / 7))
    return w, X / X[0]


@pytest.mark.parametrize("m,k,x10", [(1.0, 1.0, 1.0), (3.0, 7.0, 2.5)])
def test_seed_modal_constants(m, k, x10):
    # reference: Patel's MDOF lecture notes, A = 0.1076, 0.5431, 0.3493 (x x10), phi = 0 (4 digits: abs 5e-5 x10)
    modes = vk.modes(chain3(m, k), normalize="first")
    c = modal_constants(modes, [x10, 0.0, 0.0])
    assert isinstance(c, ModalConstants)
    np.testing.assert_allclose(c.A / x10, [0.1076, 0.5431, 0.3493], atol=5e-5)
    np.testing.assert_array_equal(c.phi, 0.0)
    assert "phi [rad]" in repr(c)


def test_seed_free_response_equals_closed_form_sum():
    # reference: x(t) = sum_i A_i X_i cos(w_i t - phi_i) with the textbook closed-form w_i, X_i
    # (independent of vk.modes) and A_i from the lecture's initial conditions; tolerance 1e-12
    w, X = closed_form_chain3()
    t = np.linspace(0.0, 30.0, 301)
    r = free_response(chain3(), t, [1.0, 0.0, 0.0])
    A = np.linalg.solve(X, [1.0, 0.0, 0.0])     # v0 = 0 so phi = 0 and X A = x0
    np.testing.assert_allclose(A, [0.1076, 0.5431, 0.3493], atol=5e-5)
    ref = X @ (A[:, None] * np.cos(np.outer(w, t)))
    assert rel(r.x, ref) < 1e-12
    vref = X @ (-(A * w)[:, None] * np.sin(np.outer(w, t)))
    assert rel(r.v, vref) < 1e-12
    assert r.method.startswith("modal closed form")


def test_modal_constants_phase_range_and_velocity_start():
    # reference: SDOF x = A cos(w t - phi): x0 = 0, v0 = +w -> A = 1, phi = +pi/2;
    # x0 = -1, v0 = 0 -> phi = pi (range (-pi, pi]); exact to 1e-15
    s = vk.chain([1.0], [4.0])
    m = vk.modes(s)
    c = modal_constants(m, [0.0], [2.0])
    assert c.A[0] == pytest.approx(1.0 / m.shapes[0, 0], rel=1e-15) and c.phi[0] == pytest.approx(np.pi / 2)
    c = modal_constants(m, [-1.0])
    assert c.phi[0] == pytest.approx(np.pi) and c.A[0] > 0
    c = modal_constants(m, [-1.0], [-1e-300])
    assert -np.pi < c.phi[0] <= np.pi


def test_modal_constants_rigid_mode_drift_and_no_nan():
    # freight cars: rigid mode has no cosine form; alpha + beta t of the rigid coordinate.
    # reference: centre-of-mass motion x_c = x_c0 + v_c0 t (momentum conservation), 1e-13
    s = vk.freight_cars([1.0, 2.0, 1.0], [1.0, 3.0])
    m = vk.modes(s, normalize="first")   # rigid mode shape (1, 1, 1)
    c = modal_constants(m, [0.1, 0.0, -0.3], [1.0, 2.0, 0.5])
    assert c.rigid.tolist() == [True, False, False]
    assert c.A[0] == 0.0 and c.phi[0] == 0.0 and not np.any(np.isnan(c.A))
    mass = np.array([1.0, 2.0, 1.0])
    assert c.alpha[0] == pytest.approx(mass @ [0.1, 0.0, -0.3] / 4, rel=1e-13)
    assert c.beta[0] == pytest.approx(mass @ [1.0, 2.0, 0.5] / 4, rel=1e-13)
    assert "rigid" in repr(c)


def test_modal_constants_refuses_damped_system():
    m = vk.modes(vk.chain([1.0], [1.0], dampers=[0.1]))
    with pytest.raises(ParameterError, match="undamped free vibration, but the system has damping"):
        modal_constants(m, [1.0])
    with pytest.raises(ParameterError, match="modes must be a Modes object"):
        modal_constants(vk.chain([1.0], [1.0]), [1.0])


def test_freight_cars_drift_alpha_plus_beta_t():
    # reference: centre of mass moves uniformly (momentum), and the free-free elastic modes of
    # 3 equal cars have omega = sqrt(k/m), sqrt(3k/m) (closed form): energy is constant; 1e-12
    m, k = 2.0, 5.0
    s = vk.freight_cars([m, m, m], [k, k])
    t = np.linspace(0.0, 20.0, 201)
    x0, v0 = np.array([0.2, 0.0, -0.1]), np.array([1.0, 0.5, 0.0])
    r = free_response(s, t, x0, v0)
    xc = r.x.mean(axis=0)
    np.testing.assert_allclose(xc, x0.mean() + v0.mean() * t, rtol=0, atol=1e-12 * np.abs(xc).max())
    np.testing.assert_allclose(vk.modes(s).omega, [0.0, np.sqrt(k / m), np.sqrt(3 * k / m)], rtol=1e-12)
    E = r.energy()
    assert np.ptp(E) < 1e-12 * E[0]


# -- SDOF closed forms -----------------------------------------------------------------------
def sdof_free_ref(m, c, k, x0, v0, t):
    """Textbook free response of m x'' + c x' + k x = 0 (Rao, ch. 2), written independently."""
    w = np.sqrt(k / m)
    z = c / (2 * np.sqrt(k * m))
    if z < 1:
        wd = w * np.sqrt(1 - z * z)
        return np.exp(-z * w * t) * (x0 * np.cos(wd * t) + (v0 + z * w * x0) / wd * np.sin(wd * t))
    if z == 1:
        return np.exp(-w * t) * (x0 + (v0 + w * x0) * t)
    s1 = (-z + np.sqrt(z * z - 1)) * w
    s2 = (-z - np.sqrt(z * z - 1)) * w
    C1 = (x0 * s2 - v0) / (s2 - s1)
    C2 = (v0 - x0 * s1) / (s2 - s1)
    return C1 * np.exp(s1 * t) + C2 * np.exp(s2 * t)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 1.0, 3.0])
def test_sdof_free_damped_closed_forms(zeta):
    # reference: textbook under/critical/over-damped formulas; tolerance 1e-12 relative
    m, k = 2.0, 18.0
    c = 2 * zeta * np.sqrt(k * m)
    t = np.linspace(0.0, 10.0, 501)
    r = free_response(vk.chain([m], [k], dampers=[c] if c else None), t, [0.3], [-1.1])
    assert rel(r.x[0], sdof_free_ref(m, c, k, 0.3, -1.1, t)) < 1e-12
    # velocity reference: complex-step derivative of the same closed form (exact to rounding)
    v_ref = sdof_free_ref(m, c, k, 0.3, -1.1, t + 1e-30j).imag / 1e-30
    assert rel(r.v[0], v_ref) < 1e-12


def test_sdof_near_critical_is_continuous():
    # reference: the critical closed form; zeta = 1 -/+ 1e-9 must stay within ~1e-8 of it (no
    # cancellation in the under/over-damped forms near zeta = 1)
    m, k = 1.0, 4.0
    t = np.linspace(0.0, 8.0, 401)
    ref = sdof_free_ref(m, 4.0, k, 1.0, 0.5, t)
    for z in (1 - 1e-9, 1 + 1e-9):
        r = free_response(vk.chain([m], [k], dampers=[4.0 * z]), t, [1.0], [0.5])
        assert rel(r.x[0], ref) < 1e-8


def test_damped_rigid_mode_closed_form():
    # a free mass on a dashpot (k = 0): x = x0 + v0 m/c (1 - e^{-c t/m}) (closed form); 1e-13
    m, c = 2.0, 0.5
    s = vk.System([[m]], [[0.0]], [[c]])
    t = np.linspace(0.0, 40.0, 81)
    r = free_response(s, t, [0.2], [3.0])
    ref = 0.2 + 3.0 * m / c * (1 - np.exp(-c * t / m))
    assert rel(r.x[0], ref) < 1e-13
    assert rel(r.v[0], 3.0 * np.exp(-c * t / m)) < 1e-13


def test_free_response_starts_at_t0_and_initial_state_kept():
    # initial conditions are the state at t[0] (documented); reference: shifted closed form
    s = vk.chain([1.0], [4.0])
    t = np.linspace(5.0, 8.0, 31)
    r = free_response(s, t, [1.0], [0.0])
    np.testing.assert_allclose(r.x[0], np.cos(2 * (t - 5.0)), rtol=0, atol=1e-14)


@pytest.mark.parametrize("kind", ["callable", "array"])
def test_sdof_step_and_ramp_duhamel(kind):
    # references (Duhamel integral, closed form): step F on damped SDOF from rest
    # x = F/k [1 - e^{-z w t}(cos wd t + z/sqrt(1-z²) sin wd t)]; ramp f = a t on undamped
    # x = a/k (t - sin(w t)/w).  A piecewise-linear sampled force is exact for both, so the
    # array route must match to 1e-12; the callable route to 1e-9 (DOP853 on modal equations).
    m, k, z, F = 1.5, 6.0, 0.1, 2.0
    w = np.sqrt(k / m)
    wd = w * np.sqrt(1 - z * z)
    t = np.linspace(0.0, 12.0, 241)
    s = vk.chain([m], [k], dampers=[2 * z * np.sqrt(k * m)])
    f = (lambda tau: np.array([F])) if kind == "callable" else np.full((1, t.size), F)
    r = forced_response(s, t, f)
    ref = F / k * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z / np.sqrt(1 - z * z) * np.sin(wd * t)))
    tol = 1e-12 if kind == "array" else 1e-9
    assert rel(r.x[0], ref) < tol
    a = 0.7
    s0 = vk.chain([m], [k])
    f = (lambda tau: np.array([a * tau])) if kind == "callable" else (a * t)[None]
    r = forced_response(s0, t, f)
    assert rel(r.x[0], a / k * (t - np.sin(w * t) / w)) < tol
    assert rel(r.v[0], a / k * (1 - np.cos(w * t))) < tol


def test_sdof_harmonic_from_rest():
    # reference: m x'' + k x = F0 sin(W t), x(0) = x'(0) = 0 (closed form):
    # x = F0/(k - m W²) (sin W t - (W/w) sin w t); callable, modal and direct to 1e-9
    m, k, F0, W = 1.0, 4.0, 3.0, 1.3
    w = 2.0
    s = vk.chain([m], [k])
    t = np.linspace(0.0, 25.0, 501)
    ref = F0 / (k - m * W**2) * (np.sin(W * t) - W / w * np.sin(w * t))
    for method in ("modal", "direct"):
        r = forced_response(s, t, lambda tau: np.array([F0 * np.sin(W * tau)]), method=method)
        assert rel(r.x[0], ref) < 1e-9


# -- modal vs direct -------------------------------------------------------------------------
def _systems():
    base = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0])
    return {
        "chain undamped": base,
        "chain Rayleigh": vk.rayleigh(base, 0.05, 0.02),
        "chain one damper (non-proportional)": base.with_damping(chain_matrix([0.6, 0.0, 0.0], 3)),
        "free-free undamped (rigid mode)": vk.freight_cars([1.0, 2.0, 1.0], [1.0, 3.0]),
        "free-free non-proportional": vk.freight_cars([1.0, 2.0, 1.0], [1.0, 3.0], [0.4, 0.0]),
        "dashpot to ground on free body": vk.System(np.diag([1.0, 2.0]), [[1.0, -1.0], [-1.0, 1.0]],
                                                     np.diag([0.3, 0.0])),
    }


SYSTEMS = _systems()


def _force(n):
    return lambda tau: np.array([np.sin(1.3 * tau), 0.2, np.cos(0.7 * tau) ** 2][:n])


@pytest.mark.parametrize("name", list(SYSTEMS))
@pytest.mark.parametrize("kind", ["callable", "array"])
def test_modal_equals_direct(name, kind):
    # reference: method="direct" (independent DOP853 integration of M x'' + C x' + K x = f)
    # target 1e-7 relative, asserted at 1e-8 for x and v
    s = SYSTEMS[name]
    n = s.n
    t = np.linspace(0.0, 15.0, 301)
    f = _force(n)
    if kind == "array":
        f = np.array([f(tau) for tau in t]).T
    x0, v0 = np.r_[0.1, np.zeros(n - 1)], np.r_[np.zeros(n - 1), 0.2]
    a = forced_response(s, t, f, x0, v0, method="modal")
    b = forced_response(s, t, f, x0, v0, method="direct")
    assert rel(a.x, b.x) < 1e-8 and rel(a.v, b.v) < 1e-8
    assert b.method == "direct (DOP853)"
    if not vk.damping.is_proportional(s):
        assert "state-space block" in a.method


def test_free_response_non_proportional_equals_direct():
    # reference: direct integration with zero force (DOP853), 1e-8 relative
    s = SYSTEMS["chain one damper (non-proportional)"]
    t = np.linspace(0.0, 20.0, 201)
    a = free_response(s, t, [0.1, -0.2, 0.3], [0.0, 1.0, 0.0])
    b = forced_response(s, t, np.zeros((3, t.size)), [0.1, -0.2, 0.3], [0.0, 1.0, 0.0], method="direct")
    assert rel(a.x, b.x) < 1e-8 and rel(a.v, b.v) < 1e-8
    assert np.all(np.diff(a.energy()) <= 1e-12 * a.energy()[0])   # a damper only removes energy


def test_non_uniform_grid_exact_for_piecewise_linear_force():
    # reference: the same force on a uniform fine grid containing every sample (piecewise-linear
    # force identical on both), exact FOH recurrence both times; 1e-12 relative
    s = SYSTEMS["chain Rayleigh"]
    tf = np.linspace(0.0, 6.0, 601)
    tc = np.unique(np.r_[tf[::7], tf[::11], tf[-1]])
    f = lambda tau: np.array([np.sin(2 * tau), 1.0, 0.0])  # noqa: E731
    Fc = np.array([f(x) for x in tc]).T
    Ff = np.array([np.interp(tf, tc, row) for row in Fc])
    a = forced_response(s, tc, Fc)
    b = forced_response(s, tf, Ff)
    idx = np.searchsorted(tf, tc)
    assert rel(a.x, b.x[:, idx]) < 1e-12


def test_truncation_converges_in_mass_norm():
    # reference: for undamped modes the truncated response is the M-orthogonal projection of the
    # full one (x_m = X_m X_mᵀ M x), so the M-norm error sum_{r>m} q_r² never grows with m and
    # vanishes at m = n (to 1e-12)
    s = vk.chain([1.0] * 6, [1.0] * 6)
    t = np.linspace(0.0, 10.0, 101)
    F = np.zeros((6, t.size))
    F[5] = 1.0
    full = forced_response(s, t, F)
    X = vk.modes(s).shapes
    errs = []
    for m in range(1, 7):
        r = forced_response(s, t, F, n_modes=m)
        assert rel(r.x, X[:, :m] @ (X[:, :m].T @ s.M @ full.x)) < 1e-12
        errs.append(float(np.max(np.einsum("it,ij,jt->t", full.x - r.x, s.M, full.x - r.x))))
        assert ("of 6 modes" in r.method) == (m < 6)
    assert all(e2 <= e1 * (1 + 1e-12) for e1, e2 in zip(errs, errs[1:]))
    assert errs[-1] < 1e-24 * np.max(full.x**2) + 1e-30 and errs[0] > 1e-6
    rf = free_response(s, t, np.ones(6), n_modes=2)
    assert rel(rf.x, X[:, :2] @ (X[:, :2].T @ s.M @ free_response(s, t, np.ones(6)).x)) < 1e-12


# -- harmonic response and FRF ---------------------------------------------------------------
def test_harmonic_sdof_closed_form_and_equation_of_motion():
    # reference: X = F / (k - m W² + i c W) (closed form), 1e-14 relative; and for a 3-DOF
    # non-proportional system (K - W² M + i W C) X = F to 1e-13 of ||Z|| ||X||
    m, k, c, F = 2.0, 8.0, 0.3, 1.5
    W = np.array([0.0, 1.0, 2.0, 5.0])
    X = harmonic_response(vk.chain([m], [k], dampers=[c]), [F], W)
    np.testing.assert_allclose(X[0], F / (k - m * W**2 + 1j * c * W), rtol=1e-14)
    s = SYSTEMS["chain one damper (non-proportional)"]
    Fv = np.array([1.0, 0.5j, -2.0])
    X = harmonic_response(s, Fv, 1.7)
    Z = s.K - 1.7**2 * s.M + 1.7j * s.C
    assert X.shape == (3,) and np.linalg.norm(Z @ X - Fv) < 1e-13 * np.linalg.norm(Z, 2) * np.linalg.norm(X)


def test_harmonic_resonance_of_undamped_system_raises():
    s = chain3()
    w = vk.modes(s).omega
    with pytest.raises(ParameterError, match=r"no steady state.*omega\[1\]=1\.24697960"):
        harmonic_response(s, [1.0, 0, 0], w[1])
    with pytest.raises(ParameterError, match=r"Omega\[2\]=.*resonance"):
        harmonic_response(s, [1.0, 0, 0], [0.1, 0.2, w[2]])
    with pytest.raises(ParameterError, match="rigid-body mode"):
        harmonic_response(vk.freight_cars([1.0, 1.0], [1.0], [0.1]), [1.0, 0.0], 0.0)
    # near (not at) resonance is a legitimate large finite answer
    X = harmonic_response(s, [1.0, 0, 0], w[1] * (1 + 1e-6))
    assert np.all(np.isfinite(X)) and np.max(np.abs(X)) > 1e4


def test_frf_2dof_closed_form_kinds_and_reciprocity():
    # reference: 2-DOF receptance by Cramer's rule H = adj(Z)/det(Z) (closed form), 1e-13;
    # mobility = i W H, accelerance = -W² H
    m1, m2, k1, k2, c1, c2 = 1.0, 2.0, 3.0, 1.0, 0.2, 0.05
    s = vk.chain([m1, m2], [k1, k2], dampers=[c1, c2])
    W = np.linspace(0.1, 3.0, 40)
    z11 = k1 + k2 - m1 * W**2 + 1j * (c1 + c2) * W
    z22 = k2 - m2 * W**2 + 1j * c2 * W
    z12 = -k2 - 1j * c2 * W
    det = z11 * z22 - z12**2
    ref = np.array([[z22, -z12], [-z12, z11]]) / det
    H = frf(s, W)
    assert H.shape == (2, 2, 40) and rel(H, ref) < 1e-13
    assert rel(frf(s, W, kind="mobility"), 1j * W * ref) < 1e-13
    assert rel(frf(s, W, kind="accelerance"), -(W**2) * ref) < 1e-13
    assert np.max(np.abs(H - H.transpose(1, 0, 2))) < 1e-15 * np.max(np.abs(H))
    assert frf(s, 1.0).shape == (2, 2)


@pytest.mark.parametrize("name", ["chain Rayleigh", "chain one damper (non-proportional)",
                                  "free-free non-proportional", "dashpot to ground on free body"])
def test_frf_modal_sum_equals_direct(name):
    # reference: direct inverse of the dynamic stiffness; the modal (real or complex-mode) sum
    # must agree to 1e-10 relative (per frequency)
    s = SYSTEMS[name]
    W = np.linspace(0.05, 4.0, 60)
    Hd, Hm = frf(s, W), frf(s, W, method="modal")
    scale = np.max(np.abs(Hd), axis=(0, 1))
    assert np.max(np.abs(Hd - Hm).max(axis=(0, 1)) / scale) < 1e-10


# -- periodic response -----------------------------------------------------------------------
def test_periodic_square_wave_sdof_closed_form():
    # reference: exact periodic steady state of a damped SDOF under a square wave (+F0 on the
    # first half period, -F0 on the second), from half-wave symmetry z(T/2) = -z(0):
    # (I + Phi) z0 = (Phi - I) s, s = (F0/k, 0), x(t) = s + Phi(t)(z0 - s) for 0 <= t < T/2.
    # Fourier truncation after N harmonics leaves ~ 4 F0 / (pi k (w0 N)²/w²) / N: at N = 199,
    # asserted to 2e-5 of the amplitude.
    m, k, c, F0, T = 1.0, 4.0, 0.4, 1.0, 2.0
    w = 2.0
    zeta = c / (2 * np.sqrt(k * m))
    wd = w * np.sqrt(1 - zeta**2)

    def Phi(t):
        e = np.exp(-zeta * w * t)
        return e * np.array([[np.cos(wd * t) + zeta * w / wd * np.sin(wd * t), np.sin(wd * t) / wd],
                             [-w**2 / wd * np.sin(wd * t), np.cos(wd * t) - zeta * w / wd * np.sin(wd * t)]])

    sv = np.array([F0 / k, 0.0])
    z0 = np.linalg.solve(np.eye(2) + Phi(T / 2), (Phi(T / 2) - np.eye(2)) @ sv)
    t = np.linspace(0.1, 0.9, 9)
    ref = np.array([sv + Phi(tt) @ (z0 - sv) for tt in t])
    sq = lambda tau: np.array([F0 if (tau % T) < T / 2 else -F0])  # noqa: E731
    r = periodic_response(vk.chain([m], [k], dampers=[c]), t, sq, period=T, n_harmonics=199)
    assert r.method == "fourier (199 harmonics)"
    assert np.max(np.abs(r.x[0] - ref[:, 0])) < 2e-5 * np.max(np.abs(ref[:, 0]))


def test_periodic_equals_long_direct_integration_after_transients():
    # reference: forced_response(method="direct") from rest over 40 periods of a damped
    # (zeta ~ 0.1-0.2) 3-DOF chain; the transient decays like e^{-0.1 t} ~ e^{-25}, so the
    # last period equals the steady state; the force is a trigonometric polynomial of
    # degree 3, for which 3 harmonics are exact.  Tolerance 1e-8 relative.
    s = vk.modal_damping(vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0]), 0.2)
    T = 2 * np.pi / 0.8
    f = lambda tau: np.array([np.cos(0.8 * tau) + 0.3, 0.5 * np.sin(2.4 * tau), 0.2 * np.cos(1.6 * tau + 1)])  # noqa: E731
    t_long = np.linspace(0.0, 40 * T, 4001)
    d = forced_response(s, t_long, f, method="direct")
    tail = t_long[-101:]
    p = periodic_response(s, tail, f, period=T, n_harmonics=3)
    assert rel(p.x, d.x[:, -101:]) < 1e-8 and rel(p.v, d.v[:, -101:]) < 1e-8
    # samples over one period give the same coefficients (DFT exact for degree < ns/2): 1e-12
    ns = 16
    S = np.array([f(j * T / ns) for j in range(ns)]).T
    q = periodic_response(s, tail, S, period=T, n_harmonics=3)
    assert rel(q.x, p.x) < 1e-12


def test_periodic_free_system_zero_mean_force_and_drift_refused():
    # zero-mean force on freight cars: steady state exists (rigid part set to zero mean);
    # reference: harmonic_response of the single harmonic (second method), 1e-13
    s = vk.freight_cars([1.0, 2.0], [1.0], [0.1])
    t = np.linspace(0.0, 5.0, 11)
    r = periodic_response(s, t, lambda tau: np.array([np.cos(tau), 0.0]), period=2 * np.pi, n_harmonics=2)
    X = harmonic_response(s, [1.0, 0.0], 1.0)
    assert rel(r.x, (X[:, None] * np.exp(1j * t)).real) < 1e-12
    with pytest.raises(ParameterError, match="non-zero mean along a rigid-body mode"):
        periodic_response(s, t, lambda tau: np.array([1.0 + np.cos(tau), 0.0]), period=2 * np.pi, n_harmonics=2)


# -- Response object -------------------------------------------------------------------------
def test_response_object_helpers():
    s = vk.chain([1.0, 1.0], [1.0, 1.0])
    t = np.linspace(0.0, 1.0, 5)
    r = free_response(s, t, [1.0, 0.0])
    assert isinstance(r, Response) and r.x.shape == (2, 5) and r.v.shape == (2, 5)
    np.testing.assert_array_equal(r.at("x2"), r.x[1])
    np.testing.assert_array_equal(r.at(0), r.x[0])
    # energy at t = 0 is V = ½ x0ᵀ K x0 = 1.0 (closed form)
    assert r.energy().shape == (5,) and r.energy()[0] == pytest.approx(1.0, rel=1e-15)
    assert "Response(method='modal closed form'" in repr(r) and "max |x|" in repr(r)
    with pytest.raises(ValueError):
        r.x[0, 0] = 1.0                     # frozen arrays
    with pytest.raises(ParameterError, match="dof must be an index or one of"):
        r.at("nope")


def test_response_plot_draws_the_response_data():
    # Response.plot delegates to plot_response: one line per DOF (or per requested DOF) on the
    # given axes, x data the times, y data that DOF's displacement, labelled by the DOF name
    r = free_response(vk.chain([1.0, 1.0], [1.0, 1.0]), np.linspace(0, 1, 5), [1.0, 0.0])
    ax = Figure().add_subplot()
    lines = r.plot(ax=ax)
    assert lines == ax.get_lines() and len(lines) == 2
    for i, line in enumerate(lines):
        np.testing.assert_array_equal(line.get_xdata(), r.t)
        np.testing.assert_array_equal(line.get_ydata(), r.x[i])
        assert line.get_label() == r.system.dofs[i]
    ax2 = Figure().add_subplot()
    (only,) = r.plot(ax=ax2, dofs=["x2"])
    np.testing.assert_array_equal(only.get_ydata(), r.x[1])
    assert ax2.get_xlabel() == "time t [s]"


def test_single_sample_grid():
    s = vk.chain([1.0], [1.0])
    r = forced_response(s, [0.0], np.ones((1, 1)), [0.5], [0.1], method="direct")
    assert r.x.tolist() == [[0.5]] and r.v.tolist() == [[0.1]]
    assert forced_response(s, [0.0], np.ones((1, 1)), [0.5]).x.tolist() == [[0.5]]


# -- bad input -------------------------------------------------------------------------------
def test_bad_inputs_raise_named_errors_and_change_nothing():
    s = chain3()
    M0, K0 = s.M.copy(), s.K.copy()
    t = np.linspace(0.0, 1.0, 11)
    x0 = np.array([1.0, 0.0, 0.0])
    x0_copy = x0.copy()
    F = np.zeros((3, 11))
    with pytest.raises(ShapeError, match=r"x0 must have shape \(3,\); got shape \(2,\)"):
        free_response(s, t, [1.0, 0.0])
    with pytest.raises(TimeGridError, match=r"t must be strictly increasing; t\[1\]=0.5 but t\[2\]=0.5"):
        free_response(s, [0.0, 0.5, 0.5], x0)
    with pytest.raises(TimeGridError, match="non-empty 1-D"):
        forced_response(s, np.zeros((2, 2)), F)
    bad = F.copy()
    bad[1, 4] = np.nan
    with pytest.raises(NotFiniteError, match=r"force must be finite; force\[1, 4\]=nan"):
        forced_response(s, t, bad, x0)
    with pytest.raises(ShapeError, match=r"force must be a callable f\(t\) -> \(3,\) or an array of shape \(3, 11\)"):
        forced_response(s, t, F[:, :5], x0)
    with pytest.raises(ShapeError, match=r"force\(t\) must return shape \(3,\); force\(0.0\) returned shape \(2,\)"):
        forced_response(s, t, lambda tau: np.zeros(2))
    with pytest.raises(NotFiniteError, match=r"force\(t\) must be finite; force\(0.5\)"):
        forced_response(s, t, lambda tau: np.array([0.0, np.inf if tau == 0.5 else 0.0, 0.0]))
    for method in ("modal", "direct"):
        # NaN between the samples (at the integrator's own times) is caught too: never NaN out
        with pytest.raises(NotFiniteError, match=r"force\(t\) must be finite; force\(0\.0[1-8]"):
            forced_response(s, t, lambda tau: np.array([np.nan if 0.01 < tau < 0.09 else 0.0, 0.0, 1.0]),
                            method=method)
    with pytest.raises(ParameterError, match=r"force\(t\) raised ZeroDivisionError at t=0.0"):
        forced_response(s, t, lambda tau: np.array([1 / tau, 0.0, 0.0]))
    with pytest.raises(OptionError, match=r"method must be one of 'modal', 'direct'; got 'newmark'"):
        forced_response(s, t, F, method="newmark")
    with pytest.raises(ParameterError, match="n_modes must be >= 1; got -1"):
        forced_response(s, t, F, n_modes=-1)
    with pytest.raises(ParameterError, match="n_modes must be <= 3; got 4"):
        free_response(s, t, x0, n_modes=4)
    with pytest.raises(ParameterError, match="n_modes applies to method='modal' only"):
        forced_response(s, t, F, method="direct", n_modes=2)
    with pytest.raises(ParameterError, match="n_modes=2 truncation needs undamped or proportionally"):
        free_response(SYSTEMS["chain one damper (non-proportional)"], t, x0, n_modes=2)
    with pytest.raises(ParameterError, match="system must be a vibkit System"):
        free_response(np.eye(3), t, x0)
    with pytest.raises(OptionError, match=r"kind must be one of 'receptance', 'mobility', 'accelerance'"):
        frf(s, [1.0], kind="compliance")
    with pytest.raises(OptionError, match="method must be one of 'direct', 'modal'"):
        frf(s, [1.0], method="exact")
    with pytest.raises(ParameterError, match=r"every entry of Omega must be >= 0; Omega\[1\]=-1.0"):
        harmonic_response(s, x0, [1.0, -1.0])
    with pytest.raises(ShapeError, match=r"Omega must be a scalar or a 1-D array"):
        harmonic_response(s, x0, np.ones((2, 2)))
    with pytest.raises(ShapeError, match=r"F must have shape \(3,\)"):
        harmonic_response(s, [1.0], 1.0)
    with pytest.raises(ParameterError, match=r"n_harmonics must be <= \(ns - 1\) // 2 = 3"):
        periodic_response(s, t, np.zeros((3, 8)), period=1.0, n_harmonics=4)
    with pytest.raises(ShapeError, match=r"force samples must have shape \(3, ns\)"):
        periodic_response(s, t, np.zeros((2, 8)), period=1.0, n_harmonics=2)
    with pytest.raises(ParameterError, match="period must be > 0"):
        periodic_response(s, t, np.zeros((3, 8)), period=0.0, n_harmonics=2)
    with pytest.raises(ParameterError, match="n_harmonics must be a positive integer"):
        periodic_response(s, t, np.zeros((3, 8)), period=1.0, n_harmonics=2.0)
    np.testing.assert_array_equal(x0, x0_copy)
    np.testing.assert_array_equal(s.M, M0)
    np.testing.assert_array_equal(s.K, K0)
    assert not s.is_damped


def test_frf_modal_undamped_and_nearly_defective_block():
    # reference: direct inverse of Z (second method), 1e-10 relative per frequency.
    # (a) undamped chain: H = sum X_r X_rᵀ / (omega_r² - W²) away from resonance;
    # (b) a system whose damping-coupled block is nearly defective (a rigid mode weakly
    #     coupled by damping, two roots near s = 0; found by Hypothesis): the complex-mode sum
    #     is ill-conditioned there, so the block's modal dynamic stiffness is inverted instead.
    W = np.linspace(0.1, 2.9, 15)
    s = chain3()
    assert rel(frf(s, W, method="modal"), frf(s, W)) < 1e-10
    b = 0.04296875
    d = 0.0416666666666666
    sd = vk.System(0.5 * np.eye(2), [[1.0, b], [b, b * b]], 0.16875 * np.array([[1.0, d], [d, d * d]]))
    Hd, Hm = frf(sd, W), frf(sd, W, method="modal")
    scale = np.max(np.abs(Hd), axis=(0, 1))
    assert np.max(np.abs(Hd - Hm).max(axis=(0, 1)) / scale) < 1e-10
    with pytest.raises(ParameterError, match="rigid-body mode"):
        frf(vk.freight_cars([1.0, 1.0], [1.0], [0.2]), [0.0, 1.0], method="modal")


def test_resonance_window_is_relative_on_stiff_fem_models():
    """Regression: on a 400-element FEM cantilever (lambda_max / lambda_1 = 7.4e12) a drive 1 %
    above omega_1 is not a resonance.  Reference: closed-form tip receptance of a uniform
    cantilever (sin l cosh l - cos l sinh l) / (EI beta^3 (1 + cos l cosh l)).  A fine mesh
    in double precision is rounding-limited (the mesh error itself is < 1e-9): the normwise
    bound eps lambda_max / |lambda_1 - W²| is 2e-3, 8e-2, 2e-4 at W / omega_1 = 0.5, 1.01, 3;
    measured 4.6e-6, 2.3e-4, 1.3e-7 (both BLAS thread settings alike); tolerances 10-20x
    above the measured errors."""
    from vibkit import fem

    EI, rhoA, L = 2e5, 7.8, 3.0
    s = fem.beam(EI, rhoA, L, 400)
    w1 = vk.modes(s).omega[0]
    F = np.zeros(s.n)
    F[s.dofs.index("Y@p1")] = 1.0
    for ratio, rtol in ((0.5, 1e-4), (1.01, 3e-3), (3.0, 2e-6)):
        W = ratio * w1
        beta = (rhoA * W**2 / EI) ** 0.25
        lam = beta * L
        exact = (np.sin(lam) * np.cosh(lam) - np.cos(lam) * np.sinh(lam)) / (
            EI * beta**3 * (1 + np.cos(lam) * np.cosh(lam)))
        X = vk.harmonic_response(s, F, W)
        np.testing.assert_allclose(X[s.dofs.index("Y@p1")].real, exact, rtol=rtol)
    with pytest.raises(ParameterError, match=r"equals \(to rounding\) the natural frequency omega\[0\]"):
        vk.harmonic_response(s, F, w1)
