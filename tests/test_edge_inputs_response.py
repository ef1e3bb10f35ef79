"""Unusual inputs to the classic response functions: the right answer or a clear error.

Loads given as functions are functions of continuous time (a pulse between output times is
integrated, never judged by the samples); real-only arguments refuse complex numbers;
complex force amplitudes carry phase; every bad input gets a vibkit error naming the argument.
Each numerical test names its reference and tolerance.

Measured errors of the continuous-time integration (identical with OPENBLAS_NUM_THREADS=1
and the default): rectangular pulses whose jumps the error control has to find, up to 3.0e-9
of the response's peak; with the jumps given as breakpoints, up to 2.0e-10.  Tolerances
5e-8 and 5e-9 (DOP853 at rtol 1e-11, atol 1e-12 of the peak: the global error is a few
hundred local errors, plus what a jump inside a step leaves below the error estimate).
"""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit.errors import NotFiniteError, ParameterError, ShapeError, TimeGridError
from vibkit.response import forced_response, free_response
from vibkit.steady_state import MAX_HARMONICS, frf, harmonic_response, periodic_response

TOL_FREE = 5e-8     # measured <= 3.0e-9 (jumps found by the error control)
TOL_BREAKS = 5e-9   # measured <= 2.0e-10 (jumps at restarts: smooth pieces only)


def rel(a, b):
    """max |a - b| / max |b|."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


# -- closed forms ------------------------------------------------------------------------------
def chain3_modes():
    """Fixed-free chain of 3 unit masses and springs: omega_j = 2 sin((2j-1) pi / 14),
    X_j(i) = sin(i (2j-1) pi / 7) (textbook closed form), mass-normalised (M = I)."""
    j = np.arange(1, 4)
    X = np.sin(np.outer(np.arange(1, 4), (2 * j - 1) * np.pi / 7))
    return 2 * np.sin((2 * j - 1) * np.pi / 14), X / np.linalg.norm(X, axis=0)


def two_cars_modes(m1=1.0, m2=2.0, k=3.0):
    """Free-free pair of masses on one spring: a rigid mode (1, 1) and an elastic mode
    (m2, -m1) with omega² = k (1/m1 + 1/m2) (closed form), mass-normalised."""
    X = np.array([[1.0, m2], [1.0, -m1]])
    X = X / np.sqrt(np.array([m1 + m2, m1 * m2**2 + m2 * m1**2]))
    return np.array([0.0, np.sqrt(k * (1 / m1 + 1 / m2))]), X


def rect_pulse(omega, X, dof, a, b, P, t):
    """Undamped response from rest to a force P on ``dof`` during (a, b) (Duhamel, closed form):
    per mode q = p/w² [(1 - cos w(t-a)) H(t-a) - (1 - cos w(t-b)) H(t-b)], rigid modes
    q = p [(t-a)²/2 H(t-a) - (t-b)²/2 H(t-b)], p = X[dof] P.  Returns x, v (n, nt)."""
    t = np.asarray(t, float)[None]
    ta, tb = np.maximum(t - a, 0.0), np.maximum(t - b, 0.0)
    q, qd = np.empty((omega.size, t.size)), np.empty((omega.size, t.size))
    for r, w in enumerate(omega):
        p = X[dof, r] * P
        if w == 0:
            q[r] = p * (ta**2 - tb**2) / 2
            qd[r] = p * (ta - tb)
        else:
            q[r] = p / w**2 * ((1 - np.cos(w * ta)) - (1 - np.cos(w * tb)))
            qd[r] = p / w * (np.sin(w * ta) - np.sin(w * tb))
    return X @ q, X @ qd


def chain3():
    return vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])


def pulse(a, b, P=1.0, n=3, dof=0):
    def f(tau):
        out = np.zeros(n)
        out[dof] = P if a < tau < b else 0.0
        return out
    return f


# -- 1. callable loads are integrated in continuous time --------------------------------------
@pytest.mark.parametrize("method", ["modal", "direct"])
@pytest.mark.parametrize("breaks", [False, True])
def test_pulse_zero_at_every_output_time(method, breaks):
    # the example: the load is 0 at t = 0, 1, 2 but 1 on (0.2, 0.8).  Reference: the
    # closed-form Duhamel integral per mode (chain3_modes); at t = 2 it is
    # [0.380453239177, 0.211209162910, 0.0316475181383] (mpmath quadrature of the Duhamel
    # integral at 30 digits gives the same to 1e-14)
    t = [0.0, 1.0, 2.0]
    r = forced_response(chain3(), t, pulse(0.2, 0.8), method=method,
                        breakpoints=[0.2, 0.8] if breaks else None)
    w, X = chain3_modes()
    x, v = rect_pulse(w, X, 0, 0.2, 0.8, 1.0, t)
    np.testing.assert_allclose(x[:, -1], [0.380453239177013978, 0.211209162910185961, 0.0316475181383322947],
                               rtol=1e-14)
    tol = TOL_BREAKS if breaks else TOL_FREE
    assert rel(r.x, x) < tol and rel(r.v, v) < tol
    assert np.all(np.abs(r.x[:, -1]) > 0.03)


@pytest.mark.parametrize("a", [0.0, 0.13, 0.5, 0.85, 0.95, 2.4, 5.85])
@pytest.mark.parametrize("method", ["modal", "direct"])
def test_pulse_anywhere_between_samples(a, method):
    # a pulse of width 0.15 at several positions on the grid t = 0..6: starting at t[0],
    # inside an interval, straddling the output t = 1, ending at t[-1].  The documented
    # resolution is a third of the step bound min(T_min/8, dt) = 0.436 / 3 = 0.145 < 0.15.
    # Reference: closed-form Duhamel integral per mode, TOL_FREE (no breakpoints given)
    t = np.arange(7.0)
    b = a + 0.15
    r = forced_response(chain3(), t, pulse(a, b), method=method)
    w, X = chain3_modes()
    x, v = rect_pulse(w, X, 0, a, b, 1.0, t)
    assert rel(r.x, x) < TOL_FREE and rel(r.v, v) < TOL_FREE


@pytest.mark.parametrize("method", ["modal", "direct"])
def test_pulse_between_two_outputs_of_a_dense_grid(method):
    # dt = 0.1 << T_min / 8: the step bound follows the output spacing, so a pulse of width
    # 0.04 (> 0.267 dt) inside (2.0, 2.1) is seen.  Reference: closed form, TOL_FREE
    t = np.linspace(0.0, 10.0, 101)
    r = forced_response(chain3(), t, pulse(2.03, 2.07, P=5.0, dof=2), method=method)
    w, X = chain3_modes()
    x, v = rect_pulse(w, X, 2, 2.03, 2.07, 5.0, t)
    assert rel(r.x, x) < TOL_FREE and rel(r.v, v) < TOL_FREE


@pytest.mark.parametrize("width", [0.04, 1e-3, 1e-6])
@pytest.mark.parametrize("method", ["modal", "direct"])
def test_short_pulse_given_as_breakpoints(width, method):
    # pulses far shorter than the documented resolution (0.145 on this grid) are exact once
    # their start and end are given as breakpoints; width 1e-6 is an impulse P width.
    # Reference: closed form, TOL_BREAKS of the response's peak
    t = np.arange(7.0)
    a = 2.5
    b = a + width
    r = forced_response(chain3(), t, pulse(a, b, P=1.0 / width), method=method, breakpoints=[b, a, 99.0])
    w, X = chain3_modes()
    x, v = rect_pulse(w, X, 0, a, b, 1.0 / width, t)
    assert rel(r.x, x) < TOL_BREAKS and rel(r.v, v) < TOL_BREAKS


@pytest.mark.parametrize("method", ["modal", "direct"])
@pytest.mark.parametrize("breaks", [False, True])
def test_free_free_pair_drifts_after_a_pulse(method, breaks):
    # unrestrained pair (rigid-body mode) hit by a pulse on mass 1 between outputs.
    # References: closed-form modes of the pair (two_cars_modes) and the Duhamel integral;
    # momentum after the pulse is the impulse P (b - a), the centre of mass moves as
    # x_c = P (b - a) / (m1 + m2) (t - (a + b) / 2) (momentum theorem, exact)
    s = vk.freight_cars([1.0, 2.0], [3.0])
    t = np.linspace(0.0, 12.0, 7)      # dt = 2 > the pulse
    a, b, P = 3.1, 3.6, 2.0
    r = forced_response(s, t, pulse(a, b, P=P, n=2), method=method, breakpoints=[a, b] if breaks else None)
    w, X = two_cars_modes()
    x, v = rect_pulse(w, X, 0, a, b, P, t)
    tol = TOL_BREAKS if breaks else TOL_FREE
    assert rel(r.x, x) < tol and rel(r.v, v) < tol
    after = t > b
    xc = (1.0 * r.x[0] + 2.0 * r.x[1]) / 3.0
    np.testing.assert_allclose(xc[after], P * (b - a) / 3.0 * (t[after] - (a + b) / 2), rtol=tol)
    np.testing.assert_allclose(1.0 * r.v[0, after] + 2.0 * r.v[1, after], P * (b - a), rtol=tol)


@pytest.mark.parametrize("method", ["modal", "direct"])
def test_free_mass_pulse_on_one_long_output_interval(method):
    # a free mass has no period: the step bound is the output spacing (100), the probes are
    # 33 apart and miss a pulse on (40, 41); the integrator meets it and restarts with its
    # size.  Reference: momentum theorem, x(100) = I (100 - 40.5), v = I with I = 1; TOL_FREE
    s = vk.System([[1.0]], [[0.0]])
    r = forced_response(s, [0.0, 100.0], lambda tau: [1.0 * (40.0 < tau < 41.0)], method=method)
    np.testing.assert_allclose([r.x[0, -1], r.v[0, -1]], [59.5, 1.0], rtol=TOL_FREE)


def test_damped_sdof_pulse_and_non_proportional_chain():
    # damped SDOF: x = F/k [S(t-a) - S(t-b)], S the closed-form step response
    # 1 - e^{-z w tau} (cos wd tau + z / sqrt(1 - z²) sin wd tau) (Rao, ch. 4), TOL_FREE.
    # Non-proportional 3-DOF chain: modal (coupled block) vs direct, 2 TOL_FREE (two
    # independent integrations, each within TOL_FREE)
    m, k, z, F = 2.0, 8.0, 0.05, 3.0
    w = np.sqrt(k / m)
    wd = w * np.sqrt(1 - z * z)

    def S(tau):
        tau = np.maximum(tau, 0.0)
        return 1 - np.exp(-z * w * tau) * (np.cos(wd * tau) + z / np.sqrt(1 - z * z) * np.sin(wd * tau))

    t = np.arange(0.0, 9.0, 1.5)
    a, b = 1.6, 2.2
    s = vk.chain([m], [k], dampers=[2 * z * np.sqrt(k * m)])
    for method in ("modal", "direct"):
        r = forced_response(s, t, pulse(a, b, P=F, n=1), method=method)
        assert rel(r.x[0], F / k * (S(t - a) - S(t - b))) < TOL_FREE
    c = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0], dampers=[0.6, 0.0, 0.0])
    assert not vk.is_proportional(c)
    t = np.linspace(0.0, 8.0, 5)
    rm = forced_response(c, t, pulse(0.3, 0.9, dof=2))
    rd = forced_response(c, t, pulse(0.3, 0.9, dof=2), method="direct")
    assert "state-space block" in rm.method
    assert rel(rm.x, rd.x) < 2 * TOL_FREE and rel(rm.v, rd.v) < 2 * TOL_FREE


def test_callable_is_checked_between_samples_and_its_errors_are_chained():
    # the load is evaluated between the output times; every value there is checked too
    s = chain3()
    t = [0.0, 1.0]

    def raises_inside(tau):
        if 0.3 < tau < 0.5:
            raise KeyError("table has no entry")
        return np.zeros(3)

    for method in ("modal", "direct"):
        with pytest.raises(ParameterError, match=r"force\(t\) raised KeyError at t=0\.[34]") as info:
            forced_response(s, t, raises_inside, method=method)
        assert isinstance(info.value.__cause__, KeyError)
        with pytest.raises(ShapeError, match=r"force\(t\) must return shape \(3,\); force\(0\.[1-8]"):
            forced_response(s, t, lambda tau: np.zeros(3 if tau in (0.0, 1.0) else 2), method=method)
        with pytest.raises(ParameterError, match=r"real numbers.*force\(0\.[1-8]"):
            forced_response(s, t, lambda tau: np.zeros(3) + (0.0 if tau in (0.0, 1.0) else 1j), method=method)


def test_callable_reusing_one_output_buffer():
    # a load written into one array that is returned every time (a common way to avoid
    # allocations) must give the same answer as fresh arrays: every value is copied.
    # Reference: the closed-form Duhamel integral, TOL_FREE
    buf = np.zeros(3)

    def f(tau):
        buf[0] = 1.0 if 0.2 < tau < 0.8 else 0.0
        return buf

    t = [0.0, 1.0, 2.0]
    w, X = chain3_modes()
    x, _ = rect_pulse(w, X, 0, 0.2, 0.8, 1.0, t)
    for method in ("modal", "direct"):
        assert rel(forced_response(chain3(), t, f, method=method).x, x) < TOL_FREE
    # the periodic quadrature collects many values before using them: exact Fourier
    # coefficients of the pulse train (pulse_train_reference), 1e-10 of the peak
    one = np.zeros(1)

    def g(tau):
        one[0] = 1.0 if 0.2 < tau < 0.8 else 0.0
        return one

    tt = np.linspace(0.0, 2.0, 5)
    r = periodic_response(vk.chain([1.0], [1.0], [0.1]), tt, g, period=2.0, n_harmonics=20)
    ref = pulse_train_reference(1.0, 1.0, 0.1, 2.0, 0.2, 0.8, 20, tt)
    assert np.max(np.abs(r.x[0] - ref)) < 1e-10 * np.max(np.abs(ref))


def test_breakpoint_arguments():
    s = chain3()
    t = np.arange(4.0)
    with pytest.raises(ParameterError, match="breakpoints apply to a force given as a callable"):
        forced_response(s, t, np.zeros((3, 4)), breakpoints=[0.5])
    with pytest.raises(NotFiniteError, match="breakpoints must be finite"):
        forced_response(s, t, pulse(0.2, 0.8), breakpoints=[0.2, np.nan])
    with pytest.raises(ShapeError, match="breakpoints must be a 1-D sequence"):
        forced_response(s, t, pulse(0.2, 0.8), breakpoints=[[0.2, 0.8]])
    # breakpoints outside (t[0], t[-1]) or on an output time cannot change the answer
    a = forced_response(s, t, pulse(0.2, 0.8), breakpoints=[0.2, 0.8])
    b = forced_response(s, t, pulse(0.2, 0.8), breakpoints=[-1.0, 0.2, 0.8, 1.0, 3.0, 50.0])
    assert rel(a.x, b.x) < TOL_BREAKS


# -- periodic loads: Fourier coefficients of a callable --------------------------------------
def pulse_train_reference(m, k, c, T, a, b, nh, t):
    """Truncated Fourier series of the steady state of m x'' + c x' + k x = unit pulse on
    (a, b) each period T: F_0 = (b - a)/T, F_j = (2/T) (e^{-i j w0 a} - e^{-i j w0 b})/(i j w0)
    (exact integrals), X_j = F_j / (k - m (j w0)² + i c j w0)."""
    w0 = 2 * np.pi / T
    j = np.arange(1, nh + 1)
    Fj = (2 / T) * (np.exp(-1j * j * w0 * a) - np.exp(-1j * j * w0 * b)) / (1j * j * w0)
    Xj = Fj / (k - m * (j * w0) ** 2 + 1j * c * j * w0)
    return (b - a) / T / k + (Xj[None] * np.exp(1j * w0 * np.outer(t, j))).real.sum(axis=1)


@pytest.mark.parametrize("a,b", [(0.52, 0.56), (0.5, 0.53), (0.0, 0.31), (0.9, 1.0), (0.3301, 0.3302)])
@pytest.mark.parametrize("nh", [2, 40, 199])
def test_periodic_pulse_train_fourier_coefficients(a, b, nh):
    # jumps anywhere (a panel centre, a panel edge, the period's ends, a pulse of width 1e-4 =
    # T/10000 well above the resolution T/(26 * 32) only for... see the breakpoint case)
    # Reference: the exact Fourier coefficients (pulse_train_reference); the quadrature is
    # adaptive to 1e-12 of int |f|: asserted 1e-10 of the response's peak (measured <= 2e-14)
    m, k, c, T = 1.0, 1.0, 0.1, 1.0
    t = np.linspace(0.0, 2.0, 9)
    f = lambda tau: np.array([1.0 if a < tau % T < b else 0.0])  # noqa: E731
    bp = [a, b] if b - a < T / (26 * 32) else None    # shorter than the documented resolution
    r = periodic_response(vk.chain([m], [k], [c]), t, f, period=T, n_harmonics=nh, breakpoints=bp)
    ref = pulse_train_reference(m, k, c, T, a, b, nh, t)
    assert np.max(np.abs(r.x[0] - ref)) < 1e-10 * np.max(np.abs(ref))


def test_periodic_zero_force_costs_few_evaluations():
    # a zero force has zero coefficients; the adaptive quadrature stops at once (it used to
    # subdivide to its limit: 23 s).  Cost: 32 panels x 3 rules x 20 nodes = 1920 calls
    calls = []

    def f(tau):
        calls.append(tau)
        return np.zeros(3)

    r = periodic_response(chain3(), [0.0, 0.5], f, period=2.0, n_harmonics=5)
    assert np.all(r.x == 0) and len(calls) == 1920


def test_periodic_force_that_is_not_piecewise_smooth_is_refused_quickly():
    # an integrand that no panel resolves (sin(1e9 t)): every panel stays pending, so the
    # quadrature stops after a few levels with a clear error instead of refining for minutes
    with pytest.raises(ParameterError, match="did not converge.*breakpoints="):
        periodic_response(vk.chain([1.0], [1.0], [0.1]), [0.0], lambda tau: [np.sin(1e9 * tau)],
                          period=1.0, n_harmonics=3)


# -- 2. complex numbers: refused where they mean nothing, handled where they carry phase ------
def test_complex_force_amplitude_is_a_phase():
    # F = Fr + i Fi means f(t) = Re(F e^{i W t}) = Fr cos W t - Fi sin W t.  References:
    # (a) linearity: X(F) = X(Fr) + i X(Fi) from two real solves, 1e-14 relative;
    # (b) the same force written as a real callable and solved by periodic_response (its
    #     Fourier quadrature, an independent route), 1e-11 relative
    s = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0], dampers=[0.6, 0.0, 0.1])
    Fr, Fi = np.array([1.0, 0.0, -0.5]), np.array([0.0, 2.0, 0.3])
    for W in (0.7, np.array([0.3, 1.1, 2.5])):
        X = harmonic_response(s, Fr + 1j * Fi, W)
        Xr, Xi = harmonic_response(s, Fr, W), harmonic_response(s, Fi, W)
        assert rel(X, Xr + 1j * Xi) < 1e-14
    W = 1.3
    X = harmonic_response(s, Fr + 1j * Fi, W)
    t = np.linspace(0.0, 5.0, 11)
    p = periodic_response(s, t, lambda tau: Fr * np.cos(W * tau) - Fi * np.sin(W * tau),
                          period=2 * np.pi / W, n_harmonics=1)
    assert rel(p.x, (X[:, None] * np.exp(1j * W * t)[None]).real) < 1e-11


# -- 3. steady state at the edges of double precision -----------------------------------------
def test_huge_frequencies_give_the_limits_not_overflow():
    # for W -> infinity, Z ~ -W² M: the accelerance -W² H tends to M⁻¹ + O(|C| / (W |M|²))
    # (closed form), the mobility i W H to -i M⁻¹ / W; 1e-14 of |M⁻¹| (the O(1/W) terms are
    # 1e-150 and less); the receptance of an SDOF is F / (k - m W² + i c W) (closed form,
    # 1e-15 relative).  W = 1e300 used to raise OverflowError.
    s = vk.chain([2.0, 4.0], [3.0, 1.0], dampers=[0.5, 0.1])
    Minv = np.diag([0.5, 0.25])
    for method in ("direct", "modal"):
        for W in (1e150, 1e300):
            np.testing.assert_allclose(frf(s, W, kind="accelerance", method=method), Minv, rtol=0, atol=1e-14 * 0.5)
            np.testing.assert_allclose(frf(s, W, kind="mobility", method=method) * W, -1j * Minv,
                                       rtol=0, atol=1e-14 * 0.5)
    sd = vk.chain([2.0], [3.0], dampers=[0.5])
    for W in (1e3, 1e100, 1e150):
        X = harmonic_response(sd, [1.5], W)
        ref = 1.5 / (3.0 - 2.0 * W**2 + 0.5j * W)
        assert abs(X[0] - ref) <= 1e-15 * abs(ref)
    assert harmonic_response(sd, [1.5], 1e300)[0] == 0   # 1e-600 underflows (IEEE), no error


def test_frequency_near_zero_of_a_free_body():
    # a free mass: X = -F / (m W²) (closed form) for any W whose answer is representable; an
    # unrepresentable one (W = 1e-160: |X| = 1e320) is refused with a clear error
    s = vk.System([[2.0]], [[0.0]])
    for W in (1e-3, 1e-100):
        np.testing.assert_allclose(harmonic_response(s, [1.0], W), [-1.0 / (2.0 * W * W)], rtol=1e-15)
    with pytest.raises(ParameterError, match=r"Omega\[0\]=1e-160"):
        harmonic_response(s, [1.0], 1e-160)
    with pytest.raises(ParameterError, match=r"rigid-body mode"):
        harmonic_response(vk.freight_cars([1.0, 1.0], [1.0]), [1.0, 0.0], 1e-9)


# -- 3. a fuzz list of bad inputs: exception type and a phrase of the message -----------------
def _bad_inputs():
    s = chain3()
    t = np.linspace(0.0, 1.0, 5)
    F = np.zeros((3, 5))
    x0 = np.array([1.0, 0.0, 0.0])
    per = dict(period=1.0, n_harmonics=3)

    def boom(tau):
        raise RuntimeError("sensor offline")

    return [
        # empty, NaN, inf, wrong shape: frequencies
        ("frf empty", lambda: frf(s, []), ShapeError, "omega must hold at least one frequency"),
        ("frf empty array", lambda: frf(s, np.array([]), method="modal"), ShapeError, "omega must hold"),
        ("harmonic empty", lambda: harmonic_response(s, x0, []), ShapeError, "Omega must hold at least one"),
        ("harmonic nan", lambda: harmonic_response(s, x0, np.nan), NotFiniteError, "Omega must be finite"),
        ("harmonic inf in list", lambda: harmonic_response(s, x0, [1.0, np.inf]), NotFiniteError, "Omega[1]=inf"),
        ("frf negative", lambda: frf(s, [-2.0]), ParameterError, "every entry of omega must be >= 0"),
        ("frf text", lambda: frf(s, "1.0"), ShapeError, "omega must be an array of numbers"),
        ("F nan", lambda: harmonic_response(s, [np.nan, 0, 0], 1.0), NotFiniteError, "F must be finite"),
        ("F short", lambda: harmonic_response(s, [1.0, 0.0], 1.0), ShapeError, "F must have shape (3,)"),
        # time grids and initial conditions
        ("t nan", lambda: free_response(s, [0.0, np.nan], x0), NotFiniteError, "t must be finite"),
        ("t empty", lambda: free_response(s, [], x0), TimeGridError, "t must be a non-empty 1-D array"),
        ("t decreasing", lambda: forced_response(s, [1.0, 0.0], np.zeros((3, 2))), TimeGridError,
         "t must be strictly increasing"),
        ("x0 column", lambda: free_response(s, t, x0[:, None]), ShapeError, "x0 must have shape (3,); got shape (3, 1)"),
        ("x0 row", lambda: forced_response(s, t, F, x0[None]), ShapeError, "x0 must have shape (3,); got shape (1, 3)"),
        ("x0 scalar", lambda: free_response(s, t, 1.0), ShapeError, "x0 must have shape (3,); got shape ()"),
        ("v0 inf", lambda: free_response(s, t, x0, [0.0, np.inf, 0.0]), NotFiniteError, "v0 must be finite"),
        ("v0 ragged", lambda: forced_response(s, t, F, x0, [[0.0], [1.0, 2.0]]), ShapeError, "v0 must be an array"),
        # loads
        ("force inf", lambda: forced_response(s, t, np.full((3, 5), np.inf)), NotFiniteError, "force must be finite"),
        ("force transposed", lambda: forced_response(s, t, F.T), ShapeError, "force must be a callable"),
        ("callable scalar", lambda: forced_response(s, t, lambda tau: 1.0), ShapeError,
         "force(t) must return shape (3,)"),
        ("callable None", lambda: forced_response(s, t, lambda tau: None), ShapeError, "force(t) must return 3 real"),
        ("callable text", lambda: forced_response(s, t, lambda tau: ["a", "b", "c"]), ShapeError,
         "not text, booleans or objects"),
        ("callable nan later", lambda: forced_response(s, t, lambda tau: np.array([np.nan if tau > 0.6 else 0.0, 0, 0]),
                                                      method="direct"), NotFiniteError, "force(t) must be finite"),
        ("callable raises", lambda: forced_response(s, t, boom), ParameterError,
         "force(t) raised RuntimeError at t=0.0: sensor offline"),
        # periodic loads
        ("periodic raises", lambda: periodic_response(s, t, boom, **per), ParameterError,
         "force(t) raised RuntimeError at t="),
        ("periodic wrong shape", lambda: periodic_response(s, t, lambda tau: np.zeros(4), **per), ShapeError,
         "force(t) must return shape (3,)"),
        ("periodic nan", lambda: periodic_response(s, t, lambda tau: np.array([0.0, np.nan, 0.0]), **per),
         NotFiniteError, "force(t) must be finite"),
        ("periodic inf late", lambda: periodic_response(s, t, lambda tau: np.array([np.inf * (tau > 0.9), 0, 0]),
                                                       **per), NotFiniteError, "force(t) must be finite"),
        ("periodic complex", lambda: periodic_response(s, t, lambda tau: np.array([1j, 0, 0]), **per), ParameterError,
         "must return real numbers"),
        ("periodic samples nan", lambda: periodic_response(s, t, np.full((3, 8), np.nan), **per), NotFiniteError,
         "force must be finite"),
        ("periodic breakpoints with samples", lambda: periodic_response(s, t, np.zeros((3, 8)), breakpoints=[0.5],
                                                                       **per), ParameterError,
         "breakpoints apply to a force given as a callable"),
        ("period inf", lambda: periodic_response(s, t, np.zeros((3, 8)), period=np.inf, n_harmonics=3),
         NotFiniteError, "period must be finite"),
        ("period complex", lambda: periodic_response(s, t, np.zeros((3, 8)), period=1j, n_harmonics=3),
         ParameterError, "period must be real"),
        ("harmonics too many", lambda: periodic_response(s, t, boom, period=1.0, n_harmonics=MAX_HARMONICS + 1),
         ParameterError, f"n_harmonics must be <= {MAX_HARMONICS}"),
        ("harmonics zero", lambda: periodic_response(s, t, boom, period=1.0, n_harmonics=0), ParameterError,
         "n_harmonics must be >= 1"),
        ("harmonics bool", lambda: periodic_response(s, t, boom, period=1.0, n_harmonics=True), ParameterError,
         "n_harmonics must be a positive integer"),
        ("periodic resonance", lambda: periodic_response(s, t, lambda tau: np.array([np.cos(tau * 2 * np.pi), 0, 0]),
                                                        period=2 * np.pi / vk.modes(s).omega[0], n_harmonics=2),
         ParameterError, "singular at harmonic 1"),
        # damping arguments
        ("zeta nan", lambda: vk.modal_damping(s, np.nan), NotFiniteError, "zeta must be finite"),
        ("zeta negative", lambda: vk.modal_damping(s, [0.1, -0.1, 0.1]), ParameterError, "zeta[1]=-0.1"),
        ("zeta short", lambda: vk.modal_damping(s, [0.1, 0.1]), ShapeError, "zeta must be a scalar or have shape (3,)"),
        ("rayleigh inf", lambda: vk.rayleigh(s, np.inf, 0.0), NotFiniteError, "alpha must be finite"),
        ("rayleigh complex", lambda: vk.rayleigh(s, 0.1, 0.01j), ParameterError, "beta must be real"),
        ("rayleigh coefficients nan", lambda: vk.rayleigh_coefficients(1.0, np.nan, 0.1, 0.1), NotFiniteError,
         "omega2 must be finite"),
        ("rayleigh coefficients complex", lambda: vk.rayleigh_coefficients(1.0, 2.0, 0.1j, 0.1), ParameterError,
         "zeta1 must be real"),
        ("rayleigh zeta of nothing", lambda: vk.rayleigh_coefficients(1.0, 2.0, 0.1, 0.1).zeta([]), ShapeError,
         "omega must hold at least one frequency"),
        ("rayleigh zeta at 0", lambda: vk.rayleigh_coefficients(1.0, 2.0, 0.1, 0.1).zeta(0.0), ParameterError,
         "omega must be > 0"),
        ("proportional rtol nan", lambda: vk.is_proportional(s, rtol=np.nan), NotFiniteError, "rtol must be finite"),
    ]


BAD = _bad_inputs()


@pytest.mark.parametrize("name,call,exc,phrase", BAD, ids=[b[0] for b in BAD])
def test_bad_input_gives_a_named_error(name, call, exc, phrase):
    with pytest.raises(exc) as info:
        call()
    assert phrase in str(info.value), str(info.value)


# complex where it means nothing: every real-only argument of the classic response functions
def _complex_inputs():
    s = chain3()
    t = np.linspace(0.0, 1.0, 5)
    x0 = np.array([1.0, 0.0, 0.0])
    F = np.zeros((3, 5))
    return [
        ("free x0", lambda: free_response(s, t, np.array([1j, 0, 0])), "x0"),
        ("free v0", lambda: free_response(s, t, x0, [0, 0, 1 + 1e-300j]), "v0"),
        ("free t", lambda: free_response(s, t + 1j, x0), "t"),
        ("modal constants x0", lambda: vk.modal_constants(vk.modes(s), [1j, 0, 0]), "x0"),
        ("forced array", lambda: forced_response(s, t, F + 1j), "force"),
        ("forced x0", lambda: forced_response(s, t, F, x0 * 1j), "x0"),
        ("forced callable", lambda: forced_response(s, t, lambda tau: np.array([1j, 0, 0])), "force(t)"),
        ("forced breakpoints", lambda: forced_response(s, t, lambda tau: np.zeros(3), breakpoints=[0.5j]),
         "breakpoints"),
        ("harmonic Omega", lambda: harmonic_response(s, x0, 1 + 1j), "Omega"),
        ("harmonic Omega array", lambda: harmonic_response(s, x0, np.array([1.0, 2.0 - 0.5j])), "Omega"),
        ("frf omega", lambda: frf(s, [0.5j]), "omega"),
        ("periodic t", lambda: periodic_response(s, t * 1j, np.zeros((3, 8)), period=1.0, n_harmonics=2), "t"),
        ("periodic samples", lambda: periodic_response(s, t, np.zeros((3, 8)) + 1j, period=1.0, n_harmonics=2),
         "force"),
        ("modal damping zeta", lambda: vk.modal_damping(s, 0.1 + 0.1j), "zeta"),
        ("rayleigh zeta omega", lambda: vk.rayleigh_coefficients(1.0, 2.0, 0.1, 0.1).zeta(1 + 1j), "omega"),
    ]


COMPLEX = _complex_inputs()


@pytest.mark.parametrize("name,call,arg", COMPLEX, ids=[c[0] for c in COMPLEX])
def test_complex_refused_where_it_means_nothing(name, call, arg):
    # a complex number is never cut to its real part: the call fails and names the argument
    with pytest.raises(vk.VibkitError) as info:
        call()
    msg = str(info.value)
    assert msg.startswith(arg) or f" {arg}" in msg, msg
    assert "real" in msg or "complex" in msg, msg
