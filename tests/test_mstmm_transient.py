"""Transient response by modal superposition of augmented eigenvectors.

References: single-DOF closed forms (undamped, step load, viscous damping), exact rigid-body
drift, and a finite-element model of the same chain (``vibkit.fem.from_chain``, Hermite
beams): on a fine mesh (160 elements per beam) the FE equations are solved in closed form in
this file (scipy eigh of the FE matrices, every FE mode kept, exact responses to step and
ramp loads), and -- marked slow -- integrated by DOP853 (``vibkit.forced_response(...,
method="direct")``) on a coarse mesh.  Half-sine pulses on chains of rigid bodies, beams and
springs: the exact FE solution (all modes, closed form per mode) against the modal truncation
bound 1.77 F0 G_res(n) (static residual flexibility times the half-sine's shock spectrum
peak).  Tolerances are stated per test (FE discretisation and modal truncation budgets
measured: ~1e-5 and ~1e-6 relative for the fine mesh and 20 modes).
"""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import OptionError, ParameterError, TimeGridError

SDOF = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])          # omega = 2 rad/s


def test_sdof_free_and_step_response_closed_form():
    """x0 = 1: cos 2t; step force F = 2 from rest: (F/k)(1 - cos 2t).  1e-12 (exact FOH)."""
    t = np.linspace(0.0, 10.0, 401)
    r = tm.transient_response(SDOF, t, initial={1: [1.0]})
    assert np.allclose(r.Y[1], np.cos(2 * t), atol=1e-12)
    assert r.Y.shape == (3, t.size) and r.states.shape == (3, 2, t.size)
    r2 = tm.transient_response(SDOF, t, loads=[tm.PointLoad(at=1, F=2.0)])
    assert np.allclose(r2.Y[1], 0.5 * (1 - np.cos(2 * t)), atol=1e-12)
    assert np.allclose(r2.velocity[1], np.sin(2 * t), atol=1e-12)


def test_sdof_harmonic_force_closed_form():
    """F = sin(3t) from rest: x = (sin 3t - 1.5 sin 2t) / (k - 9 m).  The callable is a
    function of continuous time (Duhamel integral with the exact impulse response, adaptive
    Gauss-Kronrod), so the output grid does not limit the accuracy: measured 6e-14 at dt =
    0.01 (sampled at the outputs and taken linear it was ~dt^2/12); tolerance 1e-12."""
    t = np.linspace(0.0, 5.0, 501)
    r = tm.transient_response(SDOF, t, loads=[tm.PointLoad(at=1, F=lambda s: np.sin(3 * s))])
    ref = (np.sin(3 * t) - 1.5 * np.sin(2 * t)) / (4.0 - 9.0)
    assert np.abs(r.Y[1] - ref).max() < 1e-12


def _damped(t, w, zeta):
    wd = w * np.sqrt(1 - zeta**2)
    return np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))


def test_modal_rayleigh_and_diagonal_damping_closed_form():
    """Damped SDOF released from x0 = 1: e^{-zeta w t}(cos w_d t + zeta/sqrt(1-zeta^2) sin w_d t).

    modal zeta = 0.05; Rayleigh alpha + beta w^2 = 2 zeta w; a dashpot c = 2 zeta w m in the
    spring ("diagonal": <C V, V> = c Y^2 for a unit modal mass).  All 1e-12.
    """
    t = np.linspace(0.0, 8.0, 321)
    ref = _damped(t, 2.0, 0.05)
    r = tm.transient_response(SDOF, t, initial={1: [1.0]}, damping={"kind": "modal", "zeta": [0.05]})
    assert np.allclose(r.Y[1], ref, atol=1e-12)
    r = tm.transient_response(SDOF, t, initial={1: [1.0]},          # 0.08 + 0.03 * 4 = 0.2
                              damping={"kind": "rayleigh", "alpha": 0.08, "beta": 0.03})
    assert np.allclose(r.Y[1], ref, atol=1e-12)
    damped = tm.Chain([tm.Spring(k=4.0, c=0.2), tm.LumpedMass(m=1.0)])
    r = tm.transient_response(damped, t, initial={1: [1.0]}, damping="diagonal")
    assert np.allclose(r.Y[1], ref, atol=1e-12)
    assert r.damping == "diagonal"


def test_external_damping_is_first_order_in_the_step():
    """Damping as an external force from the previous step: error vs the exact damped
    solution shrinks ~linearly with dt (explicit treatment), and is small for small dt."""
    damped = tm.Chain([tm.Spring(k=4.0, c=0.2), tm.LumpedMass(m=1.0)])
    errs = []
    for nt in (401, 1601):
        t = np.linspace(0.0, 8.0, nt)
        r = tm.transient_response(damped, t, initial={1: [1.0]}, damping="external")
        errs.append(np.abs(r.Y[1] - _damped(t, 2.0, 0.05)).max())
    assert errs[1] < 2e-3
    assert 2.5 < errs[0] / errs[1] < 6.0          # first order: x4 steps -> error / ~4


def test_free_free_beam_rigid_drift():
    """Uniform initial velocity v0 on a free-free beam + mass: pure translation Y = v0 t."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5)], left="free", right="free")
    t = np.linspace(0.0, 2.0, 11)
    v0 = {0: lambda x: 0.3 * np.ones_like(x), 1: [0.3, 0.0]}
    r = tm.transient_response(c, t, initial_velocity=v0, n_modes=6)
    assert np.allclose(r.Y, 0.3 * t[None, :], atol=1e-12)
    assert np.allclose(r.at(0, np.array([0.25, 0.75]))[0], 0.3 * t[None, :], atol=1e-12)


SYSTEM = tm.Chain([tm.Spring(k=50.0), tm.LumpedMass(m=0.5), tm.Beam(EI=2.0, rhoA=1.0, L=1.0)],
                  left="clamped", right="free")
TIP = [tm.PointLoad(at=3, F=1.0)]


def _fem_points(mdl, x):
    return (mdl.T @ x)[mdl.point_rows[:, 0]]


def _fe_closed_form(mdl, t, u0=None, a=None, b=None):
    """Exact solution of M u'' + K u = a + b t, u(0) = u0, u'(0) = 0 with all FE modes.

    Mode i: q'' + w^2 q = a_i + b_i t gives
    q = q0 cos wt + a_i (1 - cos wt) / w^2 + b_i (t - sin(wt) / w) / w^2.
    """
    from scipy.linalg import eigh

    lam, X = eigh(mdl.K, mdl.M)
    w = np.sqrt(lam)[:, None]
    n = lam.size
    q0 = X.T @ mdl.M @ u0 if u0 is not None else np.zeros(n)
    ai = X.T @ a if a is not None else np.zeros(n)
    bi = X.T @ b if b is not None else np.zeros(n)
    wt = w * t[None, :]
    q = (q0[:, None] * np.cos(wt) + ai[:, None] * (1 - np.cos(wt)) / w**2
         + bi[:, None] * (t[None, :] - np.sin(wt) / w) / w**2)
    return X @ q


def test_release_from_static_deflection_vs_fem():
    """Spring - mass - cantilever released from the static tip-load deflection (from
    static_response): MSTMM, 20 modes, vs the closed-form solution of the FE equations
    (160 Hermite elements, all 321 FE modes).  Budget: FE 1e-5 + truncation 1e-5 -> 1e-4
    (measured 5.3e-6; the FE reference itself moves by 5e-7 between BLAS thread settings,
    eigh of a 321-DOF pencil with lambda_max / lambda_1 ~ 1e10).  The projection of u0 on 20
    modes is the modal truncation of a static shape: measured 5.3e-6, tolerance 1e-4."""
    t = np.linspace(0.0, 0.5, 101)
    s = tm.static_response(SYSTEM, loads=TIP)
    r = tm.transient_response(SYSTEM, t, initial=s, n_modes=20)
    assert np.allclose(r.Y[:, 0], s.Y, rtol=0, atol=1e-4 * np.abs(s.Y).max())   # projection of u0
    mdl = fem.from_chain(SYSTEM, elements_per_member=160)
    x = _fe_closed_form(mdl, t, u0=mdl.static(TIP))
    Yf = _fem_points(mdl, x)
    assert np.abs(r.Y - Yf).max() < 1e-4 * np.abs(Yf).max()
    # inside the beam as well (x = 0.5 of element 2)
    mid = r.at(2, 0.5)[0]
    i_mid = int(np.flatnonzero(np.isclose(mdl.x_all, 0.5))[0])      # the Y row of that node
    assert mid.shape == (t.size,)
    assert np.abs(mid - (mdl.T @ x)[i_mid]).max() < 1e-4 * np.abs(Yf).max()


def test_uniform_and_time_dependent_loads_vs_fem():
    """Suddenly applied uniform load q on the beam plus a ramp tip force F = 2t, from rest:
    MSTMM (20 modes) vs the closed-form FE solution (160 elements, all modes), 1e-4."""
    t = np.linspace(0.0, 0.5, 101)
    loads = [tm.UniformLoad(element=2, q=-3.0), tm.PointLoad(at=3, F=lambda s: 2.0 * s)]
    r = tm.transient_response(SYSTEM, t, loads=loads, n_modes=20)
    mdl = fem.from_chain(SYSTEM, elements_per_member=160)
    fq = mdl.load_vector([tm.UniformLoad(element=2, q=-3.0)])
    fF = mdl.load_vector([tm.PointLoad(at=3, F=1.0)])
    Yf = _fem_points(mdl, _fe_closed_form(mdl, t, a=fq, b=2.0 * fF))
    assert np.abs(r.Y - Yf).max() < 1e-4 * np.abs(Yf).max()


@pytest.mark.slow
def test_release_vs_fem_direct_integration():
    """The same release against FEM integrated by DOP853 (``method="direct"``) on a coarse
    8-element mesh: agreement within its discretisation error (measured 3e-4), < 2e-3."""
    t = np.linspace(0.0, 0.3, 61)
    s = tm.static_response(SYSTEM, loads=TIP)
    r = tm.transient_response(SYSTEM, t, initial=s, n_modes=20)
    mdl = fem.from_chain(SYSTEM, elements_per_member=8)
    rf = vk.forced_response(mdl.system, t, np.zeros((mdl.K.shape[0], t.size)), x0=mdl.static(TIP),
                            method="direct")
    Yf = _fem_points(mdl, rf.x)
    assert np.abs(r.Y - Yf).max() < 2e-3 * np.abs(Yf).max()


def test_damping_keys_are_required_and_checked():
    """Reviewer's finding: {"kind": "rayleigh", "alpha": 0.1} ran with beta silently 0.
    Every missing / unknown key and an unknown kind now raise, naming the key and the keys
    expected; a zeta of the wrong length raises; zeta > 1 (overdamped) is legal and gives the
    closed-form overdamped SDOF decay (reference: x = (r2 e^{r1 t} - r1 e^{r2 t}) / (r2 - r1),
    r = omega (-zeta +- sqrt(zeta^2 - 1)), x(0) = 1, v(0) = 0; tolerance 1e-10)."""
    t = np.linspace(0.0, 2.0, 21)
    with pytest.raises(ParameterError, match="needs the keys 'kind', 'alpha', 'beta'; missing 'beta'"):
        tm.transient_response(SDOF, t, damping={"kind": "rayleigh", "alpha": 0.1})
    with pytest.raises(ParameterError, match="missing 'alpha', 'beta'"):
        tm.transient_response(SDOF, t, damping={"kind": "rayleigh"})
    with pytest.raises(ParameterError, match="needs the keys 'kind', 'zeta'; missing 'zeta'"):
        tm.transient_response(SDOF, t, damping={"kind": "modal"})
    with pytest.raises(OptionError, match="takes the keys 'kind', 'alpha', 'beta'; got unknown key.*'gamma'"):
        tm.transient_response(SDOF, t, damping={"kind": "rayleigh", "alpha": 0.1, "beta": 0.0,
                                                "gamma": 1.0})
    with pytest.raises(OptionError, match="takes the keys 'kind'; got unknown key.*'zeta'"):
        tm.transient_response(SDOF, t, damping={"kind": "diagonal", "zeta": 0.1})
    with pytest.raises(OptionError, match="damping\\['kind'\\] must be one of .*'rayleigh'.*'modal'"):
        tm.transient_response(SDOF, t, damping={"kind": "Rayleigh", "alpha": 0.1, "beta": 0.0})
    with pytest.raises(OptionError, match="dict with a 'kind' key"):
        tm.transient_response(SDOF, t, damping={"alpha": 0.1, "beta": 0.0})
    two = tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=1.0)])
    with pytest.raises(ParameterError, match="one ratio per superposed mode.*got 3"):
        tm.transient_response(two, t, damping={"kind": "modal", "zeta": [0.1, 0.2, 0.3]})
    with pytest.raises(ParameterError, match="1-D sequence"):
        tm.transient_response(two, t, damping={"kind": "modal", "zeta": [[0.1, 0.2]]})
    with pytest.raises(ParameterError, match="ratios"):
        tm.transient_response(two, t, damping={"kind": "modal", "zeta": "five percent"})
    # both terms given explicitly: accepted; zeta = 2.5 (overdamped) accepted, closed form
    tm.transient_response(SDOF, t, damping={"kind": "rayleigh", "alpha": 0.1, "beta": 0.0})
    r = tm.transient_response(SDOF, t, initial={1: [1.0]}, damping={"kind": "modal", "zeta": 2.5})
    w0 = float(tm.modes(SDOF).omega[0])
    r1, r2 = w0 * (-2.5 + np.sqrt(2.5**2 - 1)), w0 * (-2.5 - np.sqrt(2.5**2 - 1))
    ref = (r2 * np.exp(r1 * t) - r1 * np.exp(r2 * t)) / (r2 - r1)
    assert np.abs(r.Y[1] - ref).max() < 1e-10


def test_transient_rejects_bad_input():
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(OptionError, match="damping"):
        tm.transient_response(SDOF, t, damping="viscous")
    with pytest.raises(OptionError, match="damping\\['kind'\\] must be one of"):
        tm.transient_response(SDOF, t, damping={"kind": "hysteretic"})
    with pytest.raises(OptionError, match="unknown"):
        tm.transient_response(SDOF, t, damping={"kind": "modal", "zeta": 0.1, "alpha": 1.0})
    with pytest.raises(ParameterError, match="zeta"):
        tm.transient_response(SDOF, t, damping={"kind": "modal", "zeta": [-0.1]})
    with pytest.raises(ParameterError, match="must have 1 entry .* or 1 .*got 2"):
        tm.transient_response(SDOF, t, damping={"kind": "modal", "zeta": [0.1, 0.2]})
    with pytest.raises(ParameterError, match="damping\\['alpha'\\] must be a finite number >= 0"):
        tm.transient_response(SDOF, t, damping={"kind": "rayleigh", "alpha": -1.0, "beta": 0.0})
    with pytest.raises(TimeGridError, match="strictly increasing"):
        tm.transient_response(SDOF, [0.0, 1.0, 0.5])
    with pytest.raises(ParameterError, match="initial keys"):
        tm.transient_response(SDOF, t, initial={5: [1.0]})
    with pytest.raises(ParameterError, match="initial must be None"):
        tm.transient_response(SDOF, t, initial=[1.0, 2.0])
    with pytest.raises(ParameterError, match="n_modes"):
        tm.transient_response(SDOF, t, n_modes=0)
    with pytest.raises(ParameterError, match=r"needs real load amplitudes; loads\[0\].F = \(1\+2j\) is complex"):
        tm.transient_response(SDOF, t, loads=[tm.PointLoad(at=1, F=1.0 + 2.0j)])


def _half_sine_fe(mdl, f, t, F0, Tp):
    """Exact FE response to the force ``f F0 sin(pi t / Tp)`` on ``[0, Tp]`` (zero after), from
    rest, with all FE modes: mode i during the pulse ``q = f_i (sin a t - (a / w) sin w t) /
    (w^2 - a^2)``, ``a = pi / Tp``, and free vibration from its state at ``Tp`` afterwards."""
    from scipy.linalg import eigh

    lam, X = eigh(mdl.K, mdl.M)
    w, a = np.sqrt(lam)[:, None], np.pi / Tp
    s = np.minimum(t, Tp)[None, :]
    q = (np.sin(a * s) - (a / w) * np.sin(w * s)) / (w**2 - a**2)
    v = a * (np.cos(a * s) - np.cos(w * s)) / (w**2 - a**2)
    after = t[None, :] - Tp
    q = np.where(after <= 0, q, q * np.cos(w * after) + v / w * np.sin(w * after))
    return X @ ((X.T @ f)[:, None] * F0 * q)


RIGID_FLEXIBLE = {   # chain, loaded point, pulse duration Tp [s], end time [s]
    "carriage with a payload on a joint": (
        tm.Chain([tm.Spring(k=2 * np.pi**2), tm.LumpedMass(m=0.5), tm.Beam(EI=0.0547, rhoA=1.0, L=1.0),
                  tm.RotationalSpring(k=0.2), tm.RigidBody(m=0.1, J=1e-3, L=0.1)]), 1, 0.5, 5.0),
    "beam - rigid body - joint - beam, pushed at the tip": (
        tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.6), tm.RigidBody(m=0.4, J=0.02, L=0.3),
                  tm.RotationalSpring(k=20.0), tm.Beam(EI=1.0, rhoA=1.0, L=0.5)]), 4, 0.05, 1.0),
    "pinned beam on a ground spring, mass, beam and rigid body": (
        tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=0.7), tm.GroundSpring(k=30.0), tm.LumpedMass(m=0.3, J=0.01),
                  tm.Beam(EI=1.0, rhoA=0.8, L=0.5), tm.RigidBody(m=0.2, J=0.005, L=0.2)],
                 left="pinned", right="free"), 2, 0.1, 2.0),
}


@pytest.mark.parametrize("name", list(RIGID_FLEXIBLE))
def test_half_sine_pulse_on_rigid_flexible_chains_within_the_truncation_bound(name):
    """A half-sine pulse F0 sin(pi t / Tp) at a point of a chain of rigid bodies, beams and
    springs: the n-mode response at the loaded point differs from the exact FE solution (80
    Hermite elements per beam, all FE modes, closed form per mode) by at most the modal
    truncation bound 1.77 F0 G_res(n), where G_res(n) = G - sum_{k<=n} Y_k^2 / omega_k^2 is the
    static flexibility the n modes leave out (G from static_response, the transfer matrices)
    and 1.77 the largest value of the half-sine's shock response spectrum (every left-out term
    has the sign of the flexibility at the loaded point).  Measured 0.5-1.64 F0 G_res over n =
    1 ... 8; from 6 modes on the left-out modes respond quasi-statically, so the error is also
    at least 0.8 F0 G_res (measured 1.0-1.19): the bound is sharp.  FE budget 1e-6 of the peak
    (80 elements: discretisation ~1e-8 relative at these modes)."""
    chain, at, Tp, T = RIGID_FLEXIBLE[name]
    F0 = 1.0
    t = np.linspace(0.0, T, 201)
    mdl = fem.from_chain(chain, elements_per_member=80)
    Yf = mdl.point_displacements(_half_sine_fe(mdl, mdl.load_vector([tm.PointLoad(at=at, F=1.0)]), t, F0, Tp))[at, 0]
    G = tm.static_response(chain, loads=[tm.PointLoad(at=at, F=1.0)]).Y[at]
    am = tm.modes(chain, n=8)
    Ya = np.array([v.points[at, 0] for v in am])
    pulse = lambda s: F0 * np.sin(np.pi * s / Tp) if 0.0 <= s <= Tp else 0.0   # noqa: E731
    for n in (1, 2, 3, 4, 6, 8):
        r = tm.transient_response(chain, t, loads=[tm.PointLoad(at=at, F=pulse)], n_modes=n, breakpoints=[Tp])
        G_res = G - np.sum(Ya[:n] ** 2 / am.omega[:n] ** 2)
        dev = np.abs(r.Y[at] - Yf).max()
        assert G_res > 0, (name, n)
        assert dev <= 1.77 * F0 * G_res + 1e-6 * np.abs(Yf).max(), (name, n, dev / (F0 * G_res))
        if n >= 6:
            assert dev >= 0.8 * F0 * G_res, (name, n, dev / (F0 * G_res))
