"""The damping linear operator: distributed (viscous and strain-rate) damping along members.

References: (1) uniform ``c = a rhoA`` on a cantilever: ``C_kp = a delta_kp`` and the free
decay of mode 1 in closed form, ``Y e^{-a t/2} (cos w_d t + a/(2 w_d) sin w_d t)``, with
``omega_1 = 1.8751^2 sqrt(EI / rhoA L^4)`` from mpmath; Kelvin-Voigt ``b``: ``C_kp = b
omega_k^2 delta_kp``; (2) a non-proportional distribution (the outer half damped, plus a
damper at the tip) against a fine FEM (vibkit.fem, Hermite elements, consistent damping
matrix ``int c N^T N dx``) integrated exactly in time by the matrix exponential of its
state-space form; (3) ``C_kp`` entries against scipy ``quad`` of ``int c(x) w_k w_p dx`` on
the modes' own states (``v.at``) plus the lumped dampers ``c Delta^k Delta^p``.

Tolerances: identities of the Gauss rule (exact for the pieces) 1e-12 (measured 1.3e-15);
the closed-form decay 1e-10 of the amplitude (measured 3e-15: expm exact, vectors 1e-10); the
FEM comparison 1e-4 of the largest tip displacement: modal truncation of the static
deflection (measured 8e-5, 2.4e-5, 1.0e-5 for 8, 12, 16 modes; 16 used; FEM with 32
elements per member; the step load the same, 1.0e-5) -- the diagonal coupling misses by
1.4e-2 and 9.8e-3, so the test tells them apart; quad 1e-11 of the largest entry (quad at
epsabs 1e-14; measured 5e-16).
Measured with OPENBLAS_NUM_THREADS=1 and the default: identical to the digits shown.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import cos, cosh, findroot, mp, pi
from scipy.integrate import quad
from scipy.linalg import expm

from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import NotFiniteError, OptionError, ParameterError, ShapeError
from vibkit.mstmm.damping_operator import damping_matrix

MP_DPS = mp.dps = 30  # each test runs at this precision (tests/conftest.py)
LAM1 = float(findroot(lambda x: cos(x) + 1 / cosh(x), 0.5 * pi))


def _operator(members, coupling="full", **extra):
    return {"kind": "operator", "members": members, "coupling": coupling, **extra}


@pytest.mark.parametrize("coupling", ["full", "diagonal"])
def test_uniform_viscous_damping_decouples_with_the_closed_form_ratio(coupling):
    """Cantilever EI = 1, rhoA = 2, L = 1 with c = a rhoA: C = a I (1e-12), zeta_1 = a / (2
    omega_1), and the free decay of mode 1 in closed form (1e-10 of its amplitude)."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=2.0, L=1.0)])
    m = tm.modes(c, n=6)
    a = 0.4
    assert np.abs(damping_matrix(m, members={0: a * 2.0}) - a * np.eye(6)).max() < 1e-12
    assert np.abs(damping_matrix(m, members={0: lambda x: 0 * x + a * 2.0}) - a * np.eye(6)).max() < 1e-12
    w1 = LAM1**2 * np.sqrt(1.0 / 2.0)
    assert abs(m.omega[0] - w1) < 1e-12 * w1
    t = np.linspace(0.0, 5.0, 51)
    r = tm.transient_response(c, t, initial=m[0], n_modes=6, damping=_operator({0: a * 2.0}, coupling))
    wd = np.sqrt(w1**2 - a**2 / 4)
    ref = m[0].Y[-1] * np.exp(-a * t / 2) * (np.cos(wd * t) + a / (2 * wd) * np.sin(wd * t))
    assert np.abs(r.Y[-1] - ref).max() < 1e-10 * abs(m[0].Y[-1])
    assert np.abs(r.damping_matrix - a * np.eye(6)).max() < 1e-12
    zeta = np.diag(r.damping_matrix) / (2 * np.asarray(m.omega))
    assert np.allclose(zeta, a / (2 * np.asarray(m.omega)), rtol=1e-12, atol=0)


def test_kelvin_voigt_strain_rate_is_stiffness_proportional():
    """c = b EI d^4/dx^4 on every member of a beam chain (no lumped masses): C = b diag(omega^2)
    (1e-12 of b omega_max^2), zeta_k = b omega_k / 2; with c = a rhoA besides, a + b omega^2."""
    c = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=0.4), tm.Beam(EI=2.0, rhoA=1.0, L=0.6)], left="pinned",
                 right="pinned")
    m = tm.modes(c, n=5)
    w2 = np.asarray(m.omega) ** 2
    b, a = 1e-3, 0.7
    C = damping_matrix(m, strain_rate={0: b, 1: b})
    assert np.abs(C - b * np.diag(w2)).max() < 1e-12 * b * w2.max()
    C = damping_matrix(m, members={0: a, 1: a}, strain_rate={0: b, 1: b})
    assert np.abs(C - np.diag(a + b * w2)).max() < 1e-12 * b * w2.max()


def _fem_reference(chain, damped_chain, ne, t, loads, initial_loads):
    """Tip displacement of the FEM model: ``M u'' + C u' + K u = f``, ``C`` = the springs'
    dampers plus ``int c N^T N dx`` (the consistent matrix of the damped member: the mass
    matrix of ``damped_chain``, whose member has ``rhoA + c``, minus that of ``chain``),
    from the static deflection under ``initial_loads``, advanced exactly by expm."""
    md = fem.from_chain(chain, elements_per_member=ne)
    Cf = md.C + (fem.from_chain(damped_chain, elements_per_member=ne).M - md.M)
    K, M = md.K, md.M
    n = K.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, Cf)]])
    us = md.static(loads) if loads else np.zeros(n)                   # the loaded equilibrium
    x = np.concatenate([md.static(initial_loads) if initial_loads else np.zeros(n), np.zeros(n)])
    xs = np.concatenate([us, np.zeros(n)])
    E = expm(A * (t[1] - t[0]))
    out = []
    for _ in t:
        out.append(md.point_displacements(x[:n])[-1, 0])
        x = xs + E @ (x - xs)
    return np.array(out)


def test_non_proportional_damping_matches_a_fine_fem_integrated_in_time():
    """Cantilever of two halves, the outer half with c = 0.8 N s/m^2, a damper c = 0.3 at the
    tip: the tip released from its static deflection under F = 1, and the response to a step
    load F = 1 from rest; MSTMM (16 modes, coupling 'full') vs FEM (32 elements per member,
    exact expm in time), 1e-4 of the largest displacement; coupling 'diagonal' misses by far
    more (> 5e-3)."""
    def chain(rho):
        return tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.Beam(EI=1.0, rhoA=rho, L=0.5),
                         tm.GroundSpring(k=0.0, c=0.3)])

    c0 = 0.8
    ch = chain(1.0)
    ld = [tm.PointLoad(at=2, F=1.0)]
    bare = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.Beam(EI=1.0, rhoA=1.0, L=0.5)])
    s0 = tm.static_response(bare, loads=ld)
    init = {0: lambda x: s0.at(0, x)[0], 1: lambda x: s0.at(1, x)[0]}
    t = np.linspace(0.0, 6.0, 61)
    cases = [({"initial": init}, _fem_reference(ch, chain(1.0 + c0), 32, t, [], ld)),
             ({"loads": ld}, _fem_reference(ch, chain(1.0 + c0), 32, t, ld, []))]
    for kw, ref in cases:
        scale = np.abs(ref).max()
        full = tm.transient_response(ch, t, n_modes=16, damping=_operator({1: c0}), **kw)
        diag = tm.transient_response(ch, t, n_modes=16, damping=_operator({1: c0}, "diagonal"), **kw)
        assert np.abs(full.Y[2] - ref).max() < 1e-4 * scale, kw.keys()
        assert np.abs(diag.Y[2] - ref).max() > 5e-3 * scale, kw.keys()
        C = full.damping_matrix
        assert np.abs(C - np.diag(np.diag(C))).max() > 0.05 * np.abs(C).max()   # really coupled


def test_full_coupling_on_an_uneven_time_grid_equals_the_even_one():
    """The coupled first-order-hold steps on a grid with two step lengths reproduce the values
    of the even grid at the shared times (1e-12: both exact for a constant load)."""
    ch = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.GroundSpring(k=0.0, c=0.5)])
    d = _operator({0: lambda x: 0.5 + x})
    ld = [tm.PointLoad(at=1, F=1.0)]
    t1 = np.linspace(0.0, 2.0, 21)
    t2 = np.concatenate([t1[:11], [1.05], t1[11:]])
    r1 = tm.transient_response(ch, t1, loads=ld, n_modes=6, damping=d)
    r2 = tm.transient_response(ch, t2, loads=ld, n_modes=6, damping=d)
    keep = np.r_[0:11, 12:22]
    assert np.abs(r2.Y[1][keep] - r1.Y[1]).max() < 1e-12 * np.abs(r1.Y[1]).max()


def test_coupled_integration_with_a_diagonal_matrix_equals_the_decoupled_one():
    """integrate_coupled with C diagonal vs the decoupled exact steps of integrate (20 modes,
    omega 0 .. 3e4 rad/s, h = 0.1 s: omega h up to 3e3), loads linear between samples; 1e-10
    of the largest value (both expm to rounding; measured 3e-13)."""
    from vibkit.mstmm.modal_integration import integrate, integrate_coupled

    omega = np.concatenate([[0.0], np.geomspace(1.0, 3e4, 19)])
    c = 0.02 * omega + 0.1
    t = np.linspace(0.0, 2.0, 21)
    rng = np.random.default_rng(0)
    f = rng.standard_normal((20, 1)) + np.linspace(0.0, 1.0, 21)[None] * rng.standard_normal((20, 1))
    x0, v0 = rng.standard_normal(20), rng.standard_normal(20)
    q1, d1 = integrate(omega, c, f, t, x0, v0)
    q2, d2 = integrate_coupled(omega, np.diag(c), f, t, x0, v0)
    assert np.abs(q1 - q2).max() < 1e-10 * np.abs(q1).max()
    assert np.abs(d1 - d2).max() < 1e-10 * np.abs(d1).max()


def _quad_reference(vecs, chain, members, strain=None):
    n = len(vecs)
    C = np.zeros((n, n))
    for j, cfun in members.items():
        e = chain.elements[j]
        for k in range(n):
            for p in range(n):
                def f(x):
                    zk, zp = vecs[k].at(j, np.array([x])), vecs[p].at(j, np.array([x]))
                    if chain.kind == "planar":                    # X X + Y Y: any axes
                        return cfun(x) * float(zk[0, 0] * zp[0, 0] + zk[1, 0] * zp[1, 0])
                    return cfun(x) * float(zk[0, 0] * zp[0, 0])
                C[k, p] += quad(f, 0.0, e.L, epsabs=1e-14, epsrel=1e-13, limit=200)[0]
    for j, b in (strain or {}).items():
        e = chain.elements[j]
        for k in range(n):
            for p in range(n):
                g = lambda x: b * float(vecs[k].at(j, np.array([x]))[2, 0] *  # noqa: E731
                                        vecs[p].at(j, np.array([x]))[2, 0]) / e.EI
                C[k, p] += quad(g, 0.0, e.L, epsabs=1e-14, epsrel=1e-13, limit=200)[0]
    for j, e in enumerate(chain.elements):
        for comp, _, cc, ground in e.springs(chain.kind):
            if cc > 0:
                d = np.array([v.points[j, comp] if ground else v.points[j + 1, comp] - v.points[j, comp]
                              for v in vecs])
                C += cc * np.outer(d, d)
    return C


def test_modal_damping_entries_match_quadrature_of_the_operator():
    """C_kp of a mixed transverse chain (c(x) = 1 + 3 x^2 on one beam, b on the other, a
    damped spring and a ground damper) and of a planar frame (c on a vertical member: both
    displacement components) against quad of the definition; 1e-11 of the largest entry."""
    fc = lambda x: 1.0 + 3.0 * np.asarray(x) ** 2                        # noqa: E731
    tr = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=0.8), tm.LumpedMass(m=0.4), tm.Spring(k=50.0, c=0.2),
                   tm.Beam(EI=1.0, rhoA=0.7, L=0.6), tm.GroundSpring(k=10.0, c=0.5)])
    m = tm.modes(tr, n=5)
    C = damping_matrix(m, members={0: fc}, strain_rate={3: 2e-3})
    ref = _quad_reference(list(m), tr, {0: fc}, {3: 2e-3})
    assert np.abs(C - ref).max() < 1e-11 * np.abs(ref).max()
    assert np.abs(ref - np.diag(np.diag(ref))).max() > 1e-3 * np.abs(ref).max()
    pl = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=300.0, angle=np.pi / 2),
                   tm.Beam(EI=1.0, rhoA=1.0, L=0.7, EA=200.0)], kind="planar")
    m = tm.modes(pl, n=4)
    C = damping_matrix(m, members={0: 0.6, 1: fc})
    ref = _quad_reference(list(m), pl, {0: lambda x: 0.6, 1: fc})
    assert np.abs(C - ref).max() < 1e-11 * np.abs(ref).max()


def test_rod_and_shaft_take_distributed_damping():
    """A rod and a shaft (c = a rho): C = a I, as for the beam (1e-12)."""
    for ch in (tm.Chain([tm.Rod(EA=3.0, rhoA=1.5, L=1.0)], kind="longitudinal"),
               tm.Chain([tm.Shaft(GJ=2.0, rhoJ=0.2, L=1.0)], kind="torsional")):
        m = tm.modes(ch, n=4)
        rho = ch.elements[0].fields(ch.kind)[0].rho
        assert np.abs(damping_matrix(m, members={0: 0.3 * rho}) - 0.3 * np.eye(4)).max() < 1e-12


def test_bad_damping_operator_input():
    """Every bad argument raises early, naming it."""
    ch = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5)])
    t = [0.0, 0.1]
    ld = [tm.PointLoad(at=1, F=1.0)]
    m = tm.modes(ch, n=2)
    cases = [
        ({"kind": "operator", "members": {0: 1.0}}, ParameterError, "missing 'coupling'"),
        ({"kind": "operator", "coupling": "full"}, ParameterError, "missing 'members'"),
        (_operator({0: 1.0}, "coupled"), OptionError, "coupling"),
        (_operator({0: 1.0}, zeta=0.1), OptionError, "unknown key"),
        (_operator({1: 1.0}), ParameterError, "LumpedMass, not a Beam"),
        (_operator({5: 1.0}), ParameterError, r"indices in \[0, 2\)"),
        (_operator({0: -1.0}), ParameterError, "finite number >= 0"),
        (_operator({0: float("nan")}), ParameterError, "finite number >= 0"),
        (_operator({0: "1"}), ParameterError, "finite number >= 0"),
        (_operator([1.0]), ParameterError, "must be a dict"),
        (_operator({0: 1.0}, strain_rate={0: -1.0}), ParameterError, "strain_rate"),
    ]
    for d, exc, msg in cases:
        with pytest.raises(exc, match=msg):
            tm.transient_response(ch, t, loads=ld, n_modes=2, damping=d)
    calls = [(lambda x: np.ones(3), ShapeError, "one coefficient per position"),
             (lambda x: np.nan * x, NotFiniteError, "finite"),
             (lambda x: -x - 1.0, ParameterError, ">= 0"),
             (lambda x: x + 1j, ParameterError, "complex"),
             (lambda x: 1 / 0, ParameterError, "raised ZeroDivisionError")]
    for f, exc, msg in calls:
        with pytest.raises(exc, match=msg):
            damping_matrix(m, members={0: f})
    with pytest.raises(ParameterError, match="not callables"):
        damping_matrix(m, strain_rate={0: lambda x: x})
    with pytest.raises(ParameterError, match="dampers must be True or False"):
        damping_matrix(m, dampers=1)
    with pytest.raises(ParameterError, match="vectors must be modes"):
        damping_matrix([])
    with pytest.raises(OptionError, match="callable of t: use coupling 'diagonal' or 'external'"):
        tm.transient_response(ch, t, loads=[tm.PointLoad(at=1, F=lambda s: 1.0)], n_modes=2,
                              damping=_operator({0: 1.0}))
    # the other couplings take callable loads
    r = tm.transient_response(ch, t, loads=[tm.PointLoad(at=1, F=lambda s: 1.0)], n_modes=2,
                              damping=_operator({0: 1.0}, "diagonal"))
    assert r.damping == "operator" and r.damping_matrix.shape == (2, 2)


@settings(max_examples=10, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["beam", "spring", "rot", "ground"]), st.floats(0.3, 3.0),
                          st.floats(0.3, 3.0)), min_size=1, max_size=4),
       st.sampled_from(["clamped", "pinned", "free", "sliding"]),
       st.sampled_from(["clamped", "pinned", "free", "sliding"]), st.floats(0.01, 10.0))
def test_mass_proportional_distribution_decouples_on_any_chain_of_members(spec, left, right, a):
    """Chains whose mass is all in their beams (springs between and to ground, any ends):
    c_j = a rhoA_j on every beam gives C = a I exactly (1e-12 a: the modes are M-orthonormal,
    16-point Gauss exact); the damping matrix is symmetric positive semi-definite whatever c."""
    make = {"beam": lambda p, q: tm.Beam(EI=p, rhoA=q, L=0.5 * p),
            "spring": lambda p, q: tm.Spring(k=10 * p),
            "rot": lambda p, q: tm.RotationalSpring(k=10 * p),
            "ground": lambda p, q: tm.GroundSpring(k=10 * p)}
    els = [make[k](p, q) for k, p, q in spec] + [tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]
    c = tm.Chain(els, left=left, right=right)
    m = tm.modes(c, n=5)
    beams = {j: a * e.rhoA for j, e in enumerate(els) if e.is_member}
    assert np.abs(damping_matrix(m, members=beams) - a * np.eye(5)).max() < 1e-12 * a
    C = damping_matrix(m, members={j: (lambda x, j=j: 0.1 * j + x) for j in beams}, strain_rate={0: 1e-3}
                       if els[0].is_member else None)
    assert np.array_equal(C, C.T) and np.linalg.eigvalsh(C).min() > -1e-12 * np.abs(C).max()
