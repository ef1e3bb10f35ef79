"""MSTMM responses at the edges: very high frequencies, extreme magnitudes, callable loads
between the output times, and every class of bad input (table-driven).

References: mpmath (high-precision closed forms and transfer-matrix products written from
the formulas of vibkit.mstmm.elements, independent of the code under test), single-DOF closed
forms, and the FE model of the same chain solved in closed form.
"""

from __future__ import annotations

import time

import mpmath as mp
import numpy as np
import pytest

from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, NotFiniteError, ParameterError, ShapeError
from vibkit.mstmm import shooting

EPS = np.finfo(float).eps
EI, RHOA, L = 2.0, 3.0, 1.7
CANTILEVER = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=L)])
TIP = [tm.PointLoad(at=1, F=1.0)]


def _omega(lam, beam_L=L, EI=EI, rhoA=RHOA):
    return float((lam / beam_L) ** 2 * np.sqrt(EI / rhoA))


def _cantilever_Y(Omega, x):
    """Y(x) for a unit tip force, mpmath (60 digits), written without large cancellations:
    Y = [sinh(l-X) + sin l cosh X - cos l sinh X - (sinh l + sin l) cos X
         + (cosh l + cos l) sin X] / (2 EI b^3 (1 + cos l cosh l)),  X = b x, l = b L
    (from Y = a1 (cosh - cos) + a2 (sinh - sin), M(L) = 0, Q(L) = F)."""
    with mp.workdps(60):
        E, b = mp.mpf(EI), (mp.mpf(RHOA) * mp.mpf(Omega) ** 2 / mp.mpf(EI)) ** mp.mpf(0.25)
        l, X = b * mp.mpf(L), b * mp.mpf(x)
        num = (mp.sinh(l - X) + mp.sin(l) * mp.cosh(X) - mp.cos(l) * mp.sinh(X)
               - (mp.sinh(l) + mp.sin(l)) * mp.cos(X) + (mp.cosh(l) + mp.cos(l)) * mp.sin(X))
        return float(num / (2 * E * b**3 * (1 + mp.cos(l) * mp.cosh(l))))


# -- steady state at any beta L ---------------------------------------------------------------
# lambda = beta L chosen off the resonances (|cos lambda| > 0.3; the roots of 1 + cos cosh are
# within e^-lambda of cos lambda = 0).
LAMBDAS = [1.0, 2.5, 10.0, 100.0, 1e3, 1e4, 1e6, 1e8]


@pytest.mark.parametrize("lam", LAMBDAS)
def test_cantilever_at_any_beta_L_against_mpmath(lam):
    # Reference: the closed form above in 60-digit arithmetic, at the tip and inside.
    # Bound: the phase lambda = L (rhoA/EI)^(1/4) sqrt(Omega) carries the rounding of its
    # inputs, a few eps * lambda absolute, and the receptance changes by |d ln Y / d lambda|
    # = O(1) per radian off the resonances: error <= C eps (lambda + 1); measured C <= 1.9
    # (lambda = 1e8: 1.9e-8 = 0.9 eps lambda; lambda = 100: 2.3e-14) under both BLAS thread
    # settings (identical digits); tolerance 50 eps (lambda + 1) relative to max |Y| (>= 25x).
    assert abs(np.cos(lam)) > 0.3
    Omega = _omega(lam)
    h = tm.steady_state(CANTILEVER, Omega, loads=TIP)
    xs = np.array([L, 0.37 * L, 1e-3 * L, L * (1 - 3 / max(lam, 6))])
    ref = np.array([_cantilever_Y(Omega, x) for x in xs])
    got = np.concatenate([[h.Y[-1]], h.at(0, xs[1:])[0]])
    scale = np.abs(ref).max()
    assert np.all(np.abs(got.imag) == 0)
    np.testing.assert_allclose(got.real, ref, rtol=0, atol=50 * EPS * (lam + 1) * scale)


def test_high_frequency_costs_what_low_frequency_costs():
    # The case: Omega = 1e12 rad/s on a cantilever used to cut the beam into pieces
    # of lambda <= 2 (cost ~ sqrt(Omega): minutes).  The wave form costs O(1) per beam:
    # each call well under a second (measured ~2 ms), and the answer is the mpmath one
    # (lambda = 7.1e5 here; tolerance 50 eps lambda as above).
    c = tm.Chain([tm.Beam(EI=2.0e6, rhoA=30.0, L=3.0)])
    for Omega in (1e12, 1e16):
        t0 = time.perf_counter()
        h = tm.steady_state(c, Omega, loads=[tm.PointLoad(at=1, F=1.0)])
        assert time.perf_counter() - t0 < 1.0
    assert h.states.shape == (2, 4)
    lam = 3.0 * (30.0 / 2.0e6) ** 0.25 * np.sqrt(1e12)
    with mp.workdps(60):
        b = (mp.mpf(30) * mp.mpf(1e12) ** 2 / mp.mpf(2.0e6)) ** mp.mpf(0.25)
        lm = b * 3
        ref = float((mp.sin(lm) * mp.cosh(lm) - mp.cos(lm) * mp.sinh(lm))
                    / (mp.mpf(2.0e6) * b**3 * (1 + mp.cos(lm) * mp.cosh(lm))))
    h = tm.steady_state(c, 1e12, loads=[tm.PointLoad(at=1, F=1.0)])
    assert abs(h.Y[-1].real - ref) <= 50 * EPS * lam * abs(ref)


def _mp_transfer(e, w):
    """Transfer matrix of one element in mpmath, from the formulas of vibkit.mstmm.elements."""
    I4 = mp.eye(4)
    w = mp.mpf(w)
    if isinstance(e, tm.Beam):
        E, b = mp.mpf(e.EI), (mp.mpf(e.rhoA) * w**2 / mp.mpf(e.EI)) ** mp.mpf(0.25)
        lam = b * mp.mpf(e.L)
        S, T = (mp.cosh(lam) + mp.cos(lam)) / 2, (mp.sinh(lam) + mp.sin(lam)) / 2
        U, V = (mp.cosh(lam) - mp.cos(lam)) / 2, (mp.sinh(lam) - mp.sin(lam)) / 2
        return mp.matrix([[S, T / b, U / (E * b**2), V / (E * b**3)],
                          [b * V, S, T / (E * b), U / (E * b**2)],
                          [E * b**2 * U, E * b * V, S, T / b],
                          [E * b**3 * T, E * b**2 * U, b * V, S]])
    M = I4.copy()
    if isinstance(e, tm.LumpedMass):
        M[3, 0] = mp.mpf(e.m) * w**2
        M[2, 1] = -mp.mpf(e.J) * w**2
    elif isinstance(e, tm.Spring):
        M[0, 3] = -1 / mp.mpf(e.k)
    elif isinstance(e, tm.RotationalSpring):
        M[1, 2] = 1 / mp.mpf(e.k)
    elif isinstance(e, tm.GroundSpring):
        M[3, 0] = -mp.mpf(e.k)
    else:
        raise AssertionError(type(e))
    return M


@pytest.mark.parametrize("lam", [40.0, 700.0, 5000.0])
def test_mixed_chain_at_high_beta_L_against_mpmath_transfer_product(lam):
    # Reference: the plain transfer-matrix product (clamped-free, unit tip force) in mpmath
    # with lambda_total/2.3 + 40 digits (the product loses e^lambda_total), states at every
    # point.  lambda = beta L of the first beam; the three beams hold lambda_total ~ 2.1
    # lambda.  Bound as in the single beam, C eps lambda_total; measured <= 0.7 eps
    # lambda_total (4e-14 at lambda_total = 1490); tolerance 50 eps lambda_total of each
    # component's largest value.
    b1 = tm.Beam(EI=2.0, rhoA=3.0, L=1.0)
    Omega = _omega(lam, 1.0, 2.0, 3.0)
    els = [b1, tm.Spring(k=50.0), tm.LumpedMass(m=0.7, J=0.05), tm.Beam(EI=5.0, rhoA=1.0, L=0.8),
           tm.RotationalSpring(k=30.0), tm.GroundSpring(k=9.0), tm.Beam(EI=1.0, rhoA=2.0, L=0.6)]
    c = tm.Chain(els)
    total = float(shooting.phases(c, np.array([Omega])).sum())
    h = tm.steady_state(c, Omega, loads=[tm.PointLoad(at=len(els), F=1.0)])
    with mp.workdps(int(total / 2.3) + 40):
        mats = [_mp_transfer(e, Omega) for e in els]
        U = mp.eye(4)
        for Mj in mats:
            U = Mj * U
        # z_0 = [0, 0, M0, Q0]; free end: (U z_0)[2] = 0 and (U z_0)[3] + F = 0
        A = mp.matrix([[U[2, 2], U[2, 3]], [U[3, 2], U[3, 3]]])
        m0q0 = mp.lu_solve(A, mp.matrix([0, -1]))
        z = mp.matrix([0, 0, m0q0[0], m0q0[1]])
        ref = [[float(v) for v in z]]
        for Mj in mats:
            z = Mj * z
            ref.append([float(v) for v in z])
    ref = np.array(ref)
    got = h.states.real.copy()
    assert np.all(h.states.imag == 0)
    err = np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)
    assert np.all(err <= 50 * EPS * total), err


def test_sweep_across_both_forms_equals_single_calls():
    # A sweep whose frequencies fall on both sides of WAVE_LAMBDA = 2 and far above gives the
    # single-frequency results (the same computation per frequency: rel 1e-13 of max |state|).
    lam = np.array([0.5, 1.9, 2.1, 30.0, 1e4])
    W = np.array([_omega(x) for x in lam])
    c = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=L), tm.LumpedMass(m=0.5), tm.Beam(EI=EI, rhoA=RHOA, L=0.5)])
    sw = tm.steady_state(c, W, loads=[tm.PointLoad(at=3, F=1.0), tm.UniformLoad(element=0, q=2.0)])
    x = np.array([0.0, 0.3, 1.2, L])
    for k, w in enumerate(W):
        one = tm.steady_state(c, float(w), loads=[tm.PointLoad(at=3, F=1.0), tm.UniformLoad(element=0, q=2.0)])
        np.testing.assert_allclose(sw.states[..., k], one.states, rtol=0,
                                   atol=1e-13 * np.abs(one.states).max())
        np.testing.assert_allclose(sw.at(0, x)[..., k], one.at(0, x), rtol=0,
                                   atol=1e-13 * np.abs(one.at(0, x)).max())


def test_uniform_load_inside_a_beam_in_wave_form():
    # Reference: clamped-clamped beam under uniform q at frequency Omega, mpmath closed form
    # Y = -q/(rhoA W^2) (1 - (cosh(X - l/2) / cosh(l/2) ... )) written by superposition:
    # Y = Yp + A cosh(b(x - L/2)) + B cos(b(x - L/2)) (symmetric), Y(0) = Y'(0) = 0; rel 1e-12.
    lam = 60.0
    c = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=L)], left="clamped", right="clamped")
    Omega = _omega(lam)
    q = -3.0
    h = tm.steady_state(c, Omega, loads=[tm.UniformLoad(element=0, q=q)])
    xs = np.linspace(0, L, 9)
    with mp.workdps(60):
        b = (mp.mpf(RHOA) * mp.mpf(Omega) ** 2 / mp.mpf(EI)) ** mp.mpf(0.25)
        Yp = -mp.mpf(q) / (mp.mpf(RHOA) * mp.mpf(Omega) ** 2)
        h2 = b * mp.mpf(L) / 2
        # Y(0) = 0: Yp + A cosh h2 + B cos h2 = 0;  Y'(0) = 0: -A sinh h2 + B sin h2 = 0
        M = mp.matrix([[mp.cosh(h2), mp.cos(h2)], [-mp.sinh(h2), mp.sin(h2)]])
        A, B = mp.lu_solve(M, mp.matrix([-Yp, 0]))
        ref = np.array([float(Yp + A * mp.cosh(b * (mp.mpf(x) - mp.mpf(L) / 2))
                              + B * mp.cos(b * (mp.mpf(x) - mp.mpf(L) / 2))) for x in xs])
    got = h.at(0, xs)[0]
    np.testing.assert_allclose(got.real, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("Omega", [1e2, 1e4, 1e8, 1e50, 1e70])
def test_small_displacements_next_to_large_forces_keep_their_digits(Omega):
    # Reference: a two-mass chain (classic (K - W^2 M)^-1 F in closed form):
    # X1 = (k2 - m2 W^2) / D, X2 = k2 / D, D = (k1 + k2 - m1 W^2)(k2 - m2 W^2) - k2^2.
    # X ~ F / (m W^2) beside forces ~ F: the band LU alone lost log10(m W^2 / k) digits
    # (3e-5 at W = 1e3 sqrt(k/m)); iterative refinement restores componentwise accuracy
    # (Skeel): a few roundings, measured <= 2 eps (X2 ~ 1e-280 at W = 1e70); rel 32 eps.
    k1, k2, m1, m2 = 4.0, 3.0, 1.0, 2.0
    c = tm.Chain([tm.Spring(k=k1), tm.LumpedMass(m=m1), tm.Spring(k=k2), tm.LumpedMass(m=m2)])
    h = tm.steady_state(c, Omega, loads=[tm.PointLoad(at=1, F=1.0)])
    with mp.workdps(50):
        W2 = mp.mpf(Omega) ** 2
        D = (k1 + k2 - m1 * W2) * (k2 - m2 * W2) - k2**2
        X1, X2 = float((k2 - m2 * W2) / D), float(k2 / D)
    assert X2 != 0
    assert h.X[1].real == pytest.approx(X1, rel=32 * EPS)
    assert h.X[3].real == pytest.approx(X2, rel=32 * EPS)


# -- transient: callable loads are functions of continuous time -------------------------------
SDOF = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])          # omega = 2 rad/s
T1, T2 = 0.2, 0.8


def _pulse(s):
    return 1.0 if T1 < s < T2 else 0.0


def _step(t, zeta, w=2.0):
    """Response of q'' + 2 zeta w q' + w^2 q = H(t) from rest (closed forms)."""
    t = np.maximum(t, 0.0)
    if zeta < 1:
        wd = w * np.sqrt(1 - zeta**2)
        return (1 - np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))) / w**2
    if zeta == 1:
        return (1 - (1 + w * t) * np.exp(-w * t)) / w**2
    r1, r2 = w * (-zeta + np.sqrt(zeta**2 - 1)), w * (-zeta - np.sqrt(zeta**2 - 1))
    return (1 - (r2 * np.exp(r1 * t) - r1 * np.exp(r2 * t)) / (r2 - r1)) / w**2


@pytest.mark.parametrize("zeta", [0.0, 0.05, 1.0, 2.5])
@pytest.mark.parametrize("breakpoints", [(), (T1, T2)])
def test_pulse_between_output_times_acts(zeta, breakpoints):
    # The class: a load that is zero at every output time (t = 0, 1, ..., 6) gave an
    # identically zero response.  Reference: H(t - T1) - H(t - T2) through the closed-form
    # step response, undamped, under-, critically and over-damped (modal zeta).  The
    # integration is exact but for the quadrature: the jumps are located by bisection to
    # QUAD_RTOL (measured 1.4e-14 .. 6.5e-14 without breakpoints, <= 3.5e-15 with them);
    # tolerance 1e-11 of the peak.
    t = np.linspace(0.0, 6.0, 7)
    assert all(_pulse(s) == 0 for s in t)
    damping = None if zeta == 0 else {"kind": "modal", "zeta": zeta}
    r = tm.transient_response(SDOF, t, loads=[tm.PointLoad(at=1, F=_pulse)], damping=damping,
                              breakpoints=breakpoints)
    ref = _step(t - T1, zeta) - _step(t - T2, zeta)
    assert np.abs(ref).max() > 0.03
    np.testing.assert_allclose(r.Y[1], ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_smooth_callable_load_is_exact_on_a_coarse_grid():
    # Reference: F = sin 3t from rest: x = (sin 3t - 1.5 sin 2t) / (k - 9 m).  With the load
    # sampled only at the output times (linear in between) 11 samples gave errors ~1e-1;
    # integrated in continuous time the answer is exact to quadrature (measured 7e-16);
    # tolerance 1e-12.
    t = np.linspace(0.0, 5.0, 11)
    r = tm.transient_response(SDOF, t, loads=[tm.PointLoad(at=1, F=lambda s: np.sin(3 * s))])
    ref = (np.sin(3 * t) - 1.5 * np.sin(2 * t)) / (4.0 - 9.0)
    np.testing.assert_allclose(r.Y[1], ref, rtol=0, atol=1e-12)
    # a complex value with zero imaginary part is a real load (the same arithmetic: equal)
    rc = tm.transient_response(SDOF, t, loads=[tm.PointLoad(at=1, F=lambda s: complex(np.sin(3 * s), 0.0))])
    np.testing.assert_array_equal(rc.Y, r.Y)


def test_rigid_body_mode_under_a_pulse_and_a_damped_rigid_mode():
    # Reference: a free mass m: x = F/m [(t - T1)^2 / 2 - (t - T2)^2 / 2] after the pulse
    # (omega = 0, g(s) = s); with Rayleigh alpha: q'' + alpha q' = F/m, step:
    # q = (t - (1 - e^{-alpha t}) / alpha) / (alpha m).  Callable and number loads agree.
    free = tm.Chain([tm.LumpedMass(m=2.0)], left="free", right="free")
    t = np.linspace(0.0, 6.0, 7)
    r = tm.transient_response(free, t, loads=[tm.PointLoad(at=0, F=_pulse)], n_modes=1)
    ref = (np.maximum(t - T1, 0) ** 2 - np.maximum(t - T2, 0) ** 2) / 2 / 2.0
    np.testing.assert_allclose(r.Y[0], ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    al = 0.7
    ray = {"kind": "rayleigh", "alpha": al, "beta": 0.0}
    ref = (t - (1 - np.exp(-al * t)) / al) / al / 2.0
    for F in (1.0, lambda s: 1.0):
        r = tm.transient_response(free, t, loads=[tm.PointLoad(at=0, F=F)], n_modes=1, damping=ray)
        np.testing.assert_allclose(r.Y[0], ref, rtol=0, atol=1e-13 * np.abs(ref).max())


def test_beam_pulse_between_output_times_vs_fem():
    # Spring - mass - cantilever, tip pulse on (0.0105, 0.0195) s, outputs every 0.01 s so the
    # pulse is zero at every output time.  Reference: the FE model (160 Hermite elements,
    # all modes) solved in closed form, u = s(t - T1) - s(t - T2) with the FE step response
    # s; MSTMM with 20 modes; budget FE discretisation 1e-5 + truncation 1e-6 -> 1e-4 of max.
    from scipy.linalg import eigh

    chain = tm.Chain([tm.Spring(k=50.0), tm.LumpedMass(m=0.5), tm.Beam(EI=2.0, rhoA=1.0, L=1.0)])
    a, b = 0.0105, 0.0195
    t = np.linspace(0.0, 0.3, 31)
    pulse = lambda s: 1.0 if a < s < b else 0.0
    assert all(pulse(s) == 0 for s in t)
    r = tm.transient_response(chain, t, loads=[tm.PointLoad(at=3, F=pulse)], n_modes=20)
    mdl = fem.from_chain(chain, elements_per_member=160)
    lam, X = eigh(mdl.K, mdl.M)
    fi = X.T @ mdl.load_vector([tm.PointLoad(at=3, F=1.0)])

    def step(tt):
        tt = np.maximum(tt, 0.0)[None, :]
        return X @ (fi[:, None] * (1 - np.cos(np.sqrt(lam)[:, None] * tt)) / lam[:, None])

    Yf = (mdl.T @ (step(t - a) - step(t - b)))[mdl.point_rows[:, 0]]
    assert np.abs(Yf).max() > 0
    assert np.abs(r.Y - Yf).max() < 1e-4 * np.abs(Yf).max()


# -- bad input: every class, table-driven ------------------------------------------------------
BEAM = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
LUMP = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
ROD = tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)])
MIXED = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Spring(k=5.0), tm.LumpedMass(m=1.0)])


def _raises(*a):
    raise ZeroDivisionError("boom")


def _steady(Omega, chain=BEAM, loads=TIP):
    return lambda: tm.steady_state(chain, Omega, loads=loads)


def _periodic(F, chain=LUMP):
    return lambda: tm.periodic_steady_state(chain, [0.0, 0.5], period=1.0, n_harmonics=4,
                                            loads=[tm.PointLoad(at=2, F=F)])


def _transient(chain=LUMP, **kw):
    return lambda: tm.transient_response(chain, np.linspace(0.0, 1.0, 5), **kw)


def _F(F):
    return [tm.PointLoad(at=1, F=F)]


BAD = {
    # Omega: complex (never cut to its real part), negative, NaN, inf, empty, wrong shape,
    # not a number; too high for the members; overflowing lumped terms
    "Omega complex": (_steady(1 + 1j), ParameterError, r"real frequency .* complex value\(s\) \(1\+1j\)"),
    "Omega complex, zero imaginary": (_steady(np.complex128(2.0)), ParameterError, "complex"),
    "Omega complex in sweep": (_steady([1.0, 2.0 + 1j]), ParameterError, "complex"),
    "Omega negative": (_steady(-1.0), ParameterError, "Omega must be >= 0; got -1.0"),
    "Omega negative in sweep": (_steady([1.0, -2.0]), ParameterError, "Omega must be >= 0; got -2.0"),
    "Omega NaN": (_steady(float("nan")), NotFiniteError, "Omega must be finite"),
    "Omega inf": (_steady(float("inf")), NotFiniteError, "Omega must be finite"),
    "Omega NaN in sweep": (_steady([1.0, np.nan]), NotFiniteError, r"Omega must be finite; Omega\[1\]"),
    "Omega empty sweep": (_steady([]), ShapeError, r"non-empty 1-D array .* shape \(0,\)"),
    "Omega 2-D sweep": (_steady([[1.0, 2.0]]), ShapeError, r"shape \(1, 2\)"),
    "Omega text": (_steady("1"), ParameterError, "Omega must be a real number"),
    "Omega bool": (_steady(True), ParameterError, "Omega must be a real number"),
    "Omega None": (_steady(None), ParameterError, "Omega must be a real number"),
    "Omega 1e300 beam": (_steady(1e300), ParameterError, r"too high for this chain: .* phase .* 1e\+150 rad"),
    "Omega 1e19 beam": (_steady(1e19), ParameterError, r"above the limit 1e\+09 rad"),
    "Omega 1e12 rod": (_steady(1e12, ROD), ParameterError, "too high for this chain"),
    "Omega 1e300 lumped": (_steady(1e300, LUMP, [tm.PointLoad(at=2, F=1.0)]), ParameterError,
                           "overflows double precision"),
    "Omega 1e300 in periodic": (lambda: tm.periodic_steady_state(
        BEAM, [0.0], period=1e-299, n_harmonics=1, loads=[tm.PointLoad(at=1, F=lambda t: np.cos(2e299 * np.pi * t))]),
                                ParameterError, "the harmonic h Omega_0=.* too high"),
    # loads at points or elements that do not exist, of the wrong kind, NaN, complex
    "PointLoad beyond the chain": (lambda: tm.static_response(BEAM, loads=[tm.PointLoad(at=5, F=1.0)]),
                                   ModelError, r"PointLoad at=5 but the chain has points 0 \.\. 1"),
    "PointLoad negative point": (lambda: tm.PointLoad(at=-1, F=1.0), ParameterError, "integer >= 0"),
    "PointLoad float point": (lambda: tm.PointLoad(at=1.0, F=1.0), ParameterError, "integer >= 0"),
    "UniformLoad beyond the chain": (lambda: tm.steady_state(BEAM, 1.0, loads=[tm.UniformLoad(element=3, q=1.0)]),
                                     ModelError, r"element=3 but the chain has elements 0 \.\. 0"),
    "UniformLoad on a mass": (lambda: tm.static_response(MIXED, loads=[tm.UniformLoad(element=2, q=1.0)]),
                              ModelError, "needs a Beam, Rod or Shaft, but element 2 is a LumpedMass"),
    "moment on a rod": (lambda: tm.static_response(ROD, loads=[tm.PointLoad(at=1, M=1.0)]), ModelError,
                        "carries no bending moment"),
    "NaN force": (lambda: tm.PointLoad(at=1, F=float("nan")), NotFiniteError, "PointLoad F must be finite"),
    "inf uniform load": (lambda: tm.UniformLoad(element=0, q=float("inf")), NotFiniteError, "q must be finite"),
    "complex NaN moment": (lambda: tm.PointLoad(at=1, M=complex(1, np.nan)), NotFiniteError, "M must be finite"),
    "text force": (lambda: tm.PointLoad(at=1, F="1"), ParameterError, "must be a number"),
    "array force": (lambda: tm.PointLoad(at=1, F=np.array([1.0, 2.0, 3.0])), ParameterError, "must be a number"),
    # a pair is the planar (Fx, Fy); in a 1-D chain it is refused naming F when the chain is known
    "pair force on a 1-D chain": (lambda: tm.static_response(BEAM, loads=[tm.PointLoad(at=1, F=(1.0, 2.0))]),
                                  ModelError, r"PointLoad F=\(1.0, 2.0\) is a pair \(Fx, Fy\), which only a planar"),
    "loads not a sequence": (lambda: tm.static_response(BEAM, loads=5), ModelError, "sequence of PointLoad"),
    "load of the wrong type": (lambda: tm.static_response(BEAM, loads=[1.0]), ModelError,
                               r"loads\[0\] must be a PointLoad"),
    "complex load in statics": (lambda: tm.static_response(BEAM, loads=[tm.PointLoad(at=1, F=1j)]),
                                ParameterError, r"static_response needs real load amplitudes; loads\[0\].F"),
    "callable load in statics": (lambda: tm.static_response(BEAM, loads=[tm.PointLoad(at=1, F=np.cos)]),
                                 ParameterError, "callable of t"),
    "callable load in steady state": (_steady(1.0, BEAM, [tm.PointLoad(at=1, F=np.cos)]), ParameterError,
                                      "callable of t"),
    "FE load vector beyond the chain": (lambda: fem.from_chain(BEAM).load_vector([tm.PointLoad(at=4, F=1.0)]),
                                        ModelError, "PointLoad at=4"),
    # periodic: a callable amplitude that returns an array, text, complex or NaN, or raises
    "periodic: complex constant": (lambda: tm.periodic_steady_state(LUMP, [0.0], period=1.0,
                                                                    loads=[tm.PointLoad(at=2, F=1j)]),
                                   ParameterError, "periodic_steady_state needs real load amplitudes"),
    "periodic: F returns an array": (_periodic(lambda t: np.array([1.0, 2.0])), ShapeError,
                                     r"loads\[0\].F\(t\) must return one number per time; .* shape \(2,\)"),
    "periodic: F returns a 1-array": (_periodic(lambda t: np.array([1.0])), ShapeError, "one number per time"),
    "periodic: F returns text": (_periodic(lambda t: "1"), ShapeError, "must return a real number"),
    "periodic: F returns None": (_periodic(lambda t: None), ShapeError, "must return a real number"),
    "periodic: F returns complex": (_periodic(lambda t: 1j * t), ParameterError,
                                    r"must return real numbers \(a load in time is real\); loads\[0\].F\(0.00390625\)"),
    "periodic: F returns NaN": (_periodic(lambda t: np.nan), NotFiniteError, r"loads\[0\].F\(t\) must be finite"),
    "periodic: F raises": (_periodic(_raises), ParameterError,
                           r"loads\[0\].F\(t\) raised ZeroDivisionError at t=0.0: boom"),
    # transient: the same classes for the loads ...
    "transient: F returns an array": (_transient(loads=_F(lambda t: np.ones(3))), ShapeError,
                                      r"loads\[0\].F\(t\) must return one number per time"),
    "transient: F returns complex": (_transient(loads=_F(lambda t: 1j)), ParameterError, "real numbers"),
    "transient: F returns NaN between the samples": (_transient(loads=_F(lambda t: np.nan if 0.1 < t < 0.2 else 0.0)),
                                                     NotFiniteError, "must be finite"),
    "transient: F raises between the samples": (_transient(loads=_F(lambda t: 1 / 0 if 0.1 < t < 0.2 else 0.0)),
                                                ParameterError, r"raised ZeroDivisionError at t=0\.1"),
    "transient: F returns text": (_transient(loads=_F(lambda t: "x")), ShapeError, "real number"),
    "transient: complex constant": (_transient(loads=_F(2 + 1j)), ParameterError,
                                    r"transient_response needs real load amplitudes; loads\[0\].F = \(2\+1j\)"),
    "transient: moment callable complex": (_transient(BEAM, loads=[tm.PointLoad(at=1, M=lambda t: 1j)], n_modes=2),
                                           ParameterError, r"loads\[0\].M\(t\) must return real"),
    "transient: load beyond the chain": (_transient(loads=[tm.PointLoad(at=7, F=1.0)]), ModelError, "PointLoad at=7"),
    "transient: breakpoints 2-D": (_transient(loads=_F(np.cos), breakpoints=[[0.1]]), ShapeError, "breakpoints must be"),
    "transient: breakpoints NaN": (_transient(loads=_F(np.cos), breakpoints=[np.nan]), NotFiniteError, "breakpoints"),
    # ... and for the initial fields: wrong shape, wrong type, complex, NaN, a spring, raising
    "initial: too many coordinates": (_transient(initial={1: [1.0, 2.0, 3.0]}), ShapeError,
                                      r"initial\[1\] must hold 1 coordinate\(s\) \[X\] of element 1 \(LumpedMass\)"),
    "initial: 2-D coordinates": (_transient(initial={1: [[1.0]]}), ShapeError, r"initial\[1\] must hold 1"),
    "initial: text": (_transient(initial={1: "a"}), ShapeError, "as numbers"),
    "initial: callable for a mass": (_transient(initial={1: lambda x: x}), ShapeError, "as numbers"),
    "initial: complex coordinate": (_transient(initial={1: [1j]}), ParameterError, "real coordinates"),
    "initial: NaN coordinate": (_transient(initial={1: [np.nan]}), NotFiniteError, r"initial\[1\] must be finite"),
    "initial: key of a spring": (_transient(initial={0: [1.0]}), ParameterError,
                                 r"initial\[0\]: element 0 is a Spring, which has no mass"),
    "initial: key out of range": (_transient(initial={5: [1.0]}), ParameterError, r"keys must be element indices in \[0, 2\)"),
    "initial: float key": (_transient(initial={1.0: [1.0]}), ParameterError, "keys must be element indices"),
    "initial: number for a member": (_transient(BEAM, initial={0: 1.0}, n_modes=2), ParameterError,
                                     r"initial\[0\] must be a callable of x"),
    "initial: member field of the wrong shape": (_transient(BEAM, initial={0: lambda x: np.ones(3)}, n_modes=2),
                                                 ShapeError, r"one displacement per position.*got shape \(3,\)"),
    "initial: member field raises": (_transient(BEAM, initial={0: _raises}, n_modes=2), ParameterError,
                                     r"initial\[0\]\(x\) raised ZeroDivisionError"),
    "initial: member field complex": (_transient(BEAM, initial={0: lambda x: 1j * x}, n_modes=2), ParameterError,
                                      "real displacements"),
    "initial: member field NaN": (_transient(BEAM, initial={0: lambda x: x * np.nan}, n_modes=2), NotFiniteError,
                                  "must be finite"),
    "initial: a list": (_transient(initial=[1.0, 2.0]), ParameterError, "initial must be None"),
    "initial: a steady state (complex)": (_transient(BEAM, initial=tm.steady_state(BEAM, 1.0, loads=TIP), n_modes=2),
                                          ParameterError, "must be a real field; got a steady_state response"),
    "initial: a sweep": (_transient(BEAM, initial=tm.steady_state(BEAM, [1.0, 2.0], loads=TIP), n_modes=2),
                         ParameterError, "static .* state"),
    "initial: another chain's field": (_transient(BEAM, initial=tm.static_response(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
                                                                                   loads=TIP), n_modes=2),
                                       ModelError, "different chain"),
    "initial_velocity: key of a spring": (_transient(initial_velocity={0: [1.0]}), ParameterError,
                                          r"initial_velocity\[0\]: element 0 is a Spring"),
    "initial_velocity: wrong shape": (_transient(initial_velocity={1: [1.0, 0.0, 0.0]}), ShapeError,
                                      r"initial_velocity\[1\] must hold 1"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_gets_a_clear_error(case):
    # (a complex value with zero imaginary part is real: 1j * t passes at t = 0 and is refused
    # at the next sample, as the classic response functions do)
    call, exc, phrase = BAD[case]
    with pytest.raises(exc, match=phrase):
        call()


def test_bad_input_answers_within_a_second():
    # Every refusal is decided before any heavy work (section 3 of the issue).
    for case, (call, exc, _) in BAD.items():
        t0 = time.perf_counter()
        with pytest.raises(exc):
            call()
        assert time.perf_counter() - t0 < 1.0, case


# -- statics: restrained or not is decided by structure -------------------------------------------
@pytest.mark.parametrize("p", [-6, -14, -100, -300])
def test_soft_ground_springs_restrain_exactly(p):
    # A free-free beam held only by two ground springs k = 10^p at its ends, unit force at
    # the left end.  Reference (equilibrium, exact): the beam turns rigidly about its right
    # end, Y = [F/k, F/k, 0, 0], Theta = -F/(k L), no bending.  The equations have condition
    # ~1/k, and the old test "reciprocal condition < 1e-13" called this chain unrestrained;
    # restraint is now decided by structure (exact rational rigid-motion analysis), and the
    # refined band solve is componentwise accurate: measured <= 0.7 eps; rel 32 eps.
    k = 10.0**p
    c = tm.Chain([tm.GroundSpring(k=k), tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.GroundSpring(k=k)],
                 left="free", right="free")
    s = tm.static_response(c, loads=[tm.PointLoad(at=1, F=1.0)])
    np.testing.assert_allclose(s.Y, [1 / k, 1 / k, 0.0, 0.0], rtol=0, atol=32 * EPS / k)
    np.testing.assert_allclose(s.Theta, -1 / k, rtol=32 * EPS)
    assert np.all(s.M == 0) and np.all(s.Q == 0)


@pytest.mark.parametrize("p", [-200, -10, 0, 10, 200])
def test_unrestrained_statics_refused_at_every_scale(p):
    # Structural: a free-free beam (2 rigid motions), a transverse lumped chain free to turn
    # (a rigid motion without inertia); every stiffness times 10^p; MSTMM and FEM agree.
    from vibkit.errors import SingularStiffnessError

    f = 10.0**p
    for chain in (tm.Chain([tm.Beam(EI=f, rhoA=1.0, L=1.0)], left="free", right="free"),
                  tm.Chain([tm.Spring(k=f), tm.LumpedMass(m=1.0)], left="free", right="free", kind="transverse")):
        with pytest.raises(SingularStiffnessError, match="unrestrained"):
            tm.static_response(chain, loads=[tm.PointLoad(at=1, F=1.0)])
        with pytest.raises(SingularStiffnessError, match="unrestrained"):
            fem.from_chain(chain).static([tm.PointLoad(at=1, F=1.0)])


@pytest.mark.parametrize("p", [-14, -20, -40])
def test_soft_suspension_steady_state_and_its_resonances(p):
    # A free-free beam (m = 1, J_c = 1/12) on two ground springs k = 10^p: the suspension
    # modes are omega = sqrt(2k) (bounce) and sqrt(6k) (pitch), far below the first bending
    # mode (22.4 rad/s).  Reference: the rigid bar, (K - W^2 M) q = [F, -F L/2] with K =
    # diag(2k, k L^2/2), M = diag(m, m L^2/12); the bending correction is ~(F L^3/EI) / |q|
    # <= 1e-12 of the response.  The old resonance test (reciprocal condition < 1e-13 of the
    # whole system) refused every Omega near these modes (0.5 sqrt(2k) included); resonance is
    # now decided relative to each natural frequency by the exact frequency count: measured
    # <= 3e-15; rel 1e-12; the two suspension frequencies themselves are refused.
    k = 10.0**p
    c = tm.Chain([tm.GroundSpring(k=k), tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.GroundSpring(k=k)],
                 left="free", right="free")
    w1, w2 = np.sqrt(2 * k), np.sqrt(6 * k)
    for W in (0.5 * w1, 1.5 * w1, 3 * w2):
        s = tm.steady_state(c, W, loads=[tm.PointLoad(at=1, F=1.0)])
        q = np.linalg.solve(np.diag([2 * k, k / 2]) - W**2 * np.diag([1.0, 1 / 12]), [1.0, -0.5])
        ref = np.array([q[0] - q[1] / 2] * 2 + [q[0] + q[1] / 2] * 2)
        np.testing.assert_allclose(s.Y.real, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    for W in (w1, w2):
        with pytest.raises(ParameterError, match="is a natural frequency of the undamped chain"):
            tm.steady_state(c, W, loads=[tm.PointLoad(at=1, F=1.0)])
