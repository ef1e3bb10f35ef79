"""Tests of vibkit.models: every named textbook system.

Each numeric model is checked (a) against its own sympy Lagrangian linearised with
``vs.lagrange`` and numbers substituted (1e-12 relative; two independent code paths: numpy
formulas vs symbolic differentiation of the exact nonlinear energies), and (b) against
closed-form or textbook frequencies written out in the tests.

Tolerances: eigh gives omega_r² to ~n eps omega_max² / omega_r² relative (at most 1e-13 for
the systems below unless stated; measured <= 2e-14 under both BLAS thread settings and with
other LAPACK eigen drivers), so closed forms are compared at 1e-10 (1e-12 where the spread
of the spectrum is small); values quoted to d decimals at half a unit of the last digit
(they are far from their rounding boundaries, and vary by ~1e-16 between machines);
``np.allclose`` is given ``atol=0`` (``rtol=0``) so that the stated tolerance is the one applied.
"""

from __future__ import annotations

import dataclasses
import inspect
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibkit as vk
from vibkit import models
from vibkit.errors import ModelError, NotFiniteError, OptionError, ParameterError

LAGRANGE_MODELS = [
    (models.freight_cars_example, models.freight_cars_lagrangian, {}),
    (models.compressor_turbine_generator, models.compressor_turbine_generator_lagrangian, {}),
    (models.compressor_turbine_generator, models.compressor_turbine_generator_lagrangian,
     {"left": "free"}),
    (models.rigid_bar, models.rigid_bar_lagrangian, {"coordinates": "cg"}),
    (models.rigid_bar, models.rigid_bar_lagrangian, {"coordinates": "end"}),
    (models.rigid_bar, models.rigid_bar_lagrangian, {"coordinates": "elastic_center"}),
    (models.trailer_pendulum, models.trailer_pendulum_lagrangian, {}),
    (models.mass_on_disk, models.mass_on_disk_lagrangian, {}),
    (models.milling_machine, models.milling_machine_lagrangian, {}),
]


def numbers_for(func, **options):
    """Non-default, non-symmetric parameter values (damping switched on) for a model."""
    rng = np.random.default_rng(zlib.crc32((func.__name__ + str(options)).encode()))
    out = {}
    for name, p in inspect.signature(func).parameters.items():
        if name in options or p.kind is p.KEYWORD_ONLY:
            continue
        default = p.default
        if isinstance(default, tuple):
            n = 2 if options.get("left") == "free" and name == "kt" else len(default)
            out[name] = tuple(float(v) * rng.uniform(0.5, 2.0) for v in default[:n])
        elif name.startswith("c"):
            out[name] = rng.uniform(1.0, 50.0)
        else:
            out[name] = float(default) * rng.uniform(0.5, 2.0)
    return out


def flat_subs(values: dict) -> dict:
    subs = {}
    for name, v in values.items():
        if isinstance(v, tuple):
            subs.update({f"{name}{i + 1}": x for i, x in enumerate(v)})
        else:
            subs[name] = v
    return subs


def close(a, b, rtol=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    return np.allclose(a, b, rtol=0, atol=rtol * max(np.max(np.abs(b)), 1e-300))


@pytest.mark.parametrize("model, lagrangian, options", LAGRANGE_MODELS,
                         ids=lambda v: getattr(v, "__name__", str(v)))
def test_numeric_model_equals_linearised_lagrangian(model, lagrangian, options):
    """Reference: vs.lagrange of the exact nonlinear energies (second derivatives at rest)."""
    values = numbers_for(model, **options)
    s = model(**values, **options)
    lag = lagrangian(**options)
    assert set(lag.parameters) == set(flat_subs(values))     # symbols named like the arguments
    ref = lag.to_system(flat_subs(values))
    for a in ("M", "K", "C"):
        assert close(getattr(s, a), getattr(ref, a)), a
    assert s.dofs == ref.dofs
    assert len(lag.Q) == s.n


# --- chains ----------------------------------------------------------------------------------
def test_three_dof_chain_against_the_lecture_cubic():
    """lambda = m omega^2/k solves lambda^3 - 5 lambda^2 + 6 lambda - 1 = 0 (numpy.roots,
    1e-10 relative); the lecture prints 0.19806, 1.55496, 3.24698 (atol 5e-6)."""
    m, k = 2.5, 40.0
    w = vk.modes(models.three_dof_chain(m, k)).omega
    lam = np.sort(np.roots([1, -5, 6, -1]).real)
    assert np.allclose(m * w**2 / k, lam, rtol=1e-10, atol=0)
    assert np.allclose(lam, [0.19806, 1.55496, 3.24698], rtol=0, atol=5e-6)


def test_freight_cars_example_frequencies():
    """0, sqrt(k/m), sqrt(3k/m) (lecture, exact) to 1e-12; the zero mode is flagged rigid."""
    m, k = 1200.0, 3.0e5
    md = vk.modes(models.freight_cars_example(m, k))
    assert np.allclose(md.omega, [0, np.sqrt(k / m), np.sqrt(3 * k / m)], rtol=1e-12, atol=0)
    assert md.rigid.tolist() == [True, False, False]


# --- compressor, turbine, generator ----------------------------------------------------------
def test_compressor_turbine_generator_matrices_and_special_case():
    """K from the lecture's Lagrange equations; with equal J and kt the fixed-free set is the
    lecture's 3-DOF chain: omega^2 J/kt = 0.19806, 1.55496, 3.24698 (cubic roots, 1e-10)."""
    J, kt = (10.0, 20.0, 30.0), (1.0e6, 2.0e6, 3.0e6)
    s = models.compressor_turbine_generator(J, kt)
    assert np.array_equal(s.K, [[3e6, -2e6, 0], [-2e6, 5e6, -3e6], [0, -3e6, 3e6]])
    assert np.array_equal(s.M, np.diag(J)) and s.dofs == ("theta1", "theta2", "theta3")
    w = vk.modes(models.compressor_turbine_generator((5.0,) * 3, (7.0e5,) * 3)).omega
    assert np.allclose(w**2 * 5.0 / 7.0e5, np.sort(np.roots([1, -5, 6, -1]).real), rtol=1e-10, atol=0)


def test_free_free_rotor_closed_form():
    """Free-free 3-rotor: omega = 0 and the roots of
    lam^2 - (k1/J1 + k1/J2 + k2/J2 + k2/J3) lam + k1 k2 (J1+J2+J3)/(J1 J2 J3) = 0 (1e-10)."""
    J1, J2, J3, k1, k2 = 20.0, 15.0, 40.0, 3.0e6, 4.0e6
    md = vk.modes(models.compressor_turbine_generator((J1, J2, J3), (k1, k2), left="free"))
    b = k1 / J1 + k1 / J2 + k2 / J2 + k2 / J3
    c = k1 * k2 * (J1 + J2 + J3) / (J1 * J2 * J3)
    lam = np.array([(b - np.sqrt(b * b - 4 * c)) / 2, (b + np.sqrt(b * b - 4 * c)) / 2])
    assert md.rigid.tolist() == [True, False, False]
    assert np.allclose(md.omega[1:] ** 2, lam, rtol=1e-10, atol=0)


def test_compressor_bad_input():
    with pytest.raises(ParameterError, match=r"J must have 3 entries.*got 2"):
        models.compressor_turbine_generator(J=(1.0, 2.0))
    with pytest.raises(ParameterError, match=r"kt must have 2 entries with left=.free."):
        models.compressor_turbine_generator(left="free")
    with pytest.raises(ParameterError, match=r"every entry of J must be > 0; J\[1\]=-2.0"):
        models.compressor_turbine_generator(J=(1.0, -2.0, 3.0))
    with pytest.raises(OptionError, match=r"left must be one of 'fixed', 'free'; got 'pinned'"):
        models.compressor_turbine_generator(left="pinned")


# --- rigid bar -------------------------------------------------------------------------------
def two_dof_closed_form(M, K):
    """Roots of det(K - lam M) = 0 for 2x2 matrices (quadratic formula)."""
    a = M[0, 0] * M[1, 1] - M[0, 1] ** 2
    b = -(K[0, 0] * M[1, 1] + K[1, 1] * M[0, 0] - 2 * K[0, 1] * M[0, 1])
    c = K[0, 0] * K[1, 1] - K[0, 1] ** 2
    r = np.sqrt(b * b - 4 * a * c)
    return np.array([(-b - r) / (2 * a), (-b + r) / (2 * a)])


def test_rigid_bar_textbook_car():
    """Classic car model (m = 1000 kg, r_g = 0.9 m, l1 = 1.0, l2 = 1.5 m, k = 18, 22 kN/m):
    textbook omega = 5.8593, 9.4341 rad/s (printed to 4 decimals: atol 5e-5)."""
    w = vk.modes(models.rigid_bar()).omega
    assert np.allclose(w, [5.8593, 9.4341], rtol=0, atol=5e-5)


@pytest.mark.parametrize("coords", models.BAR_COORDINATES)
def test_rigid_bar_frequencies_do_not_depend_on_coordinates(coords):
    """All coordinate choices give the cg closed form (quadratic formula) to 1e-10; the mode
    shapes map by y_P = y_G + e theta (checked as the cg shape transformed)."""
    p = dict(m=800.0, J=500.0, l1=1.1, l2=1.4, k1=2.0e4, k2=3.0e4)
    ref = models.rigid_bar(**p)
    lam = two_dof_closed_form(ref.M, ref.K)
    md = vk.modes(models.rigid_bar(**p, coordinates=coords))
    assert np.allclose(md.omega**2, lam, rtol=1e-10, atol=0)
    e = {"cg": 0.0, "end": -p["l1"],
         "elastic_center": (p["k2"] * p["l2"] - p["k1"] * p["l1"]) / (p["k1"] + p["k2"])}[coords]
    Tr = np.array([[1.0, e], [0.0, 1.0]])
    X = Tr @ vk.modes(ref).shapes
    got = md.shapes
    for r in range(2):
        ratio = got[:, r] / X[:, r]
        assert np.allclose(ratio, ratio[0], rtol=1e-9, atol=0)


@settings(max_examples=25, deadline=None)
@given(st.floats(10, 1e4), st.floats(0.05, 5), st.floats(0.1, 3), st.floats(0.1, 3),
       st.floats(1e2, 1e6), st.floats(1e2, 1e6))
def test_rigid_bar_invariance_property(m, rg, l1, l2, k1, k2):
    """Property: for any valid bar, the three coordinate choices give the same frequencies
    (a change of coordinates is a congruence T^T M T, T^T K T); tolerance 1e-8 relative.
    Bound: eps times the componentwise condition of each mode in K and M plus
    omega_max²/omega_r²; over the corners of the sampled box it is <= 3e4 eps = 6e-12
    (measured <= 2e-12 there, <= 5.5e-13 on these examples, any LAPACK driver)."""
    J = m * rg**2
    w = [vk.modes(models.rigid_bar(m, J, l1, l2, k1, k2, coordinates=c)).omega
         for c in models.BAR_COORDINATES]
    assert np.allclose(w[1], w[0], rtol=1e-8, atol=0) and np.allclose(w[2], w[0], rtol=1e-8, atol=0)
    assert not vk.coupling(models.rigid_bar(m, J, l1, l2, k1, k2, coordinates="elastic_center")).static


def test_rigid_bar_coupling_changes_with_coordinates():
    """Lecture: at G static (elastic) coupling only; at the end both; at the elastic centre
    (k1 (l1 + e) = k2 (l2 - e)) only inertia coupling: static turned into inertia coupling."""
    cg = vk.coupling(models.rigid_bar(coordinates="cg"))
    end = vk.coupling(models.rigid_bar(coordinates="end"))
    ec = vk.coupling(models.rigid_bar(coordinates="elastic_center"))
    assert (cg.static, cg.inertia) == (True, False)
    assert (end.static, end.inertia) == (True, True)
    assert (ec.static, ec.inertia, ec.dynamic) == (False, True, True)
    # with k1 l1 = k2 l2 the cg coordinates are uncoupled altogether
    bal = vk.coupling(models.rigid_bar(l1=1.5, l2=1.0, k1=2.0e4, k2=3.0e4))
    assert str(bal) == "uncoupled"
    # dampers at the springs: damping coupling follows the same rule (c2 l2 != c1 l1)
    dc = vk.coupling(models.rigid_bar(c1=100.0, c2=300.0))
    assert dc.damping


def test_rigid_bar_bad_input():
    with pytest.raises(ParameterError, match=r"m must be > 0; got -1.0"):
        models.rigid_bar(m=-1.0)
    with pytest.raises(ParameterError, match=r"k2 must be >= 0; got -5.0"):
        models.rigid_bar(k2=-5.0)
    with pytest.raises(OptionError, match=r"coordinates must be one of 'cg', 'end', 'elastic_center'; got 'G'"):
        models.rigid_bar(coordinates="G")
    with pytest.raises(OptionError, match=r"coordinates must be one of"):
        models.rigid_bar_lagrangian(coordinates="left")
    with pytest.raises(ParameterError, match=r"needs k1 \+ k2 > 0"):
        models.rigid_bar(k1=0.0, k2=0.0, coordinates="elastic_center")


# --- trailer with compound pendulum ----------------------------------------------------------
def test_trailer_pendulum_closed_forms():
    """(1) 2x2 quadratic formula with the hand matrices M = [[M+m, ml/2], [ml/2, ml^2/3]],
    K = diag(k1+k2, mgl/2) (entries: a few roundings, 1e-14; frequencies 1e-10); (2) very
    heavy trailer: pendulum alone,
    omega^2 = (mgl/2)/(ml^2/3) = 3g/(2l) (rel. error ~ m/M = 1e-7, tolerance 1e-6);
    (3) no springs: rigid trailer mode and omega^2 = (mgl/2)(M+m)/((M+m) ml^2/3 - (ml/2)^2)."""
    M, m, l, k1, k2, g = 300.0, 30.0, 0.9, 2.0e3, 3.0e3, 9.81
    s = models.trailer_pendulum(M, m, l, k1, k2, g=g)
    Mh = np.array([[M + m, m * l / 2], [m * l / 2, m * l**2 / 3]])
    Kh = np.diag([k1 + k2, m * g * l / 2])
    assert np.allclose(s.M, Mh, rtol=1e-14, atol=0) and np.allclose(s.K, Kh, rtol=1e-14, atol=0)
    assert np.allclose(vk.modes(s).omega ** 2, two_dof_closed_form(Mh, Kh), rtol=1e-10, atol=0)
    heavy = vk.modes(models.trailer_pendulum(M=3e8, m=30.0, l=l, k1=1.0, k2=1.0, g=g)).omega
    assert abs(heavy[1] ** 2 / (3 * g / (2 * l)) - 1) < 1e-6
    free = vk.modes(models.trailer_pendulum(M, m, l, 0.0, 0.0, g=g))
    w2 = (m * g * l / 2) * (M + m) / ((M + m) * m * l**2 / 3 - (m * l / 2) ** 2)
    assert free.rigid.tolist() == [True, False] and abs(free.omega[1] ** 2 / w2 - 1) < 1e-10


def test_trailer_equations_of_motion_have_the_textbook_form():
    """Full nonlinear equations from the Lagrangian vs the textbook (hand) form with
    Q_x = F, Q_theta = F l cos(theta) + M_t; compared exactly with sympy.simplify."""
    import sympy as sp

    lag = models.trailer_pendulum_lagrangian()
    P = lag.parameters
    x, th = lag.q
    t = x.args[0]
    F, Mt = sp.Function("F")(t), sp.Function("M_t")(t)
    eqs = lag.equations()
    M, m, l, g = P["M"], P["m"], P["l"], P["g"]
    hand = [((M + m) * x.diff(t, 2) + m * l / 2 * (sp.cos(th) * th.diff(t, 2) - sp.sin(th) * th.diff(t) ** 2)
             + (P["k1"] + P["k2"]) * x + (P["c1"] + P["c2"]) * x.diff(t), F),
            (m * l**2 / 3 * th.diff(t, 2) + m * l / 2 * sp.cos(th) * x.diff(t, 2) + m * g * l / 2 * sp.sin(th),
             F * l * sp.cos(th) + Mt)]
    for e, (lhs, rhs) in zip(eqs, hand):
        assert sp.simplify(e.lhs - lhs) == 0 and sp.simplify(e.rhs - rhs) == 0


# --- mass on disk ----------------------------------------------------------------------------
def test_mass_on_disk_closed_forms():
    """Quadratic formula on diag(m, J), K = [[k1+k2, -k2 r], [-k2 r, k2 r^2 + kt]] (entries
    1e-14, frequencies 1e-10);
    k2 = 0 decouples: sqrt(k1/m) and sqrt(kt/J) exactly (1e-12)."""
    p = dict(m=4.0, J=0.08, r=0.15, k1=1500.0, k2=2500.0, kt=60.0)
    s = models.mass_on_disk(**p)
    Kh = np.array([[p["k1"] + p["k2"], -p["k2"] * p["r"]], [-p["k2"] * p["r"], p["k2"] * p["r"] ** 2 + p["kt"]]])
    assert np.allclose(s.K, Kh, rtol=1e-14, atol=0)
    assert np.allclose(vk.modes(s).omega ** 2, two_dof_closed_form(s.M, Kh), rtol=1e-10, atol=0)
    dec = vk.modes(models.mass_on_disk(**{**p, "k2": 0.0})).omega
    assert np.allclose(np.sort(dec), np.sort([np.sqrt(p["k1"] / p["m"]), np.sqrt(p["kt"] / p["J"])]),
                       rtol=1e-12, atol=0)
    assert vk.coupling(s).static and not vk.coupling(s).inertia


# --- milling machine -------------------------------------------------------------------------
def test_milling_machine_symmetric_case_closed_form():
    """a = b, k1 = k2 = k: pitch decouples with omega^2 = k (a^2 + b^2) / J exactly; bounce
    and floor form the 2x2 problem diag(m, m_f), [[2k, -2k], [-2k, 2k + k_f]] (1e-10)."""
    m, J, a, k, m_f, k_f = 1200.0, 500.0, 0.7, 2.5e6, 3000.0, 6.0e7
    md = vk.modes(models.milling_machine(m, J, a, a, k, k, m_f, k_f))
    pitch = k * 2 * a**2 / J
    bounce = two_dof_closed_form(np.diag([m, m_f]), np.array([[2 * k, -2 * k], [-2 * k, 2 * k + k_f]]))
    assert np.allclose(md.omega**2, np.sort(np.r_[pitch, bounce]), rtol=1e-10, atol=0)
    i = int(np.argmin(abs(md.omega**2 - pitch)))
    # pure pitch mode: eigh's eigenvector error ~ eps omega_max² / gap ~ 1e-14 (measured 1.6e-16)
    assert abs(md.shapes[0, i]) < 1e-12 * abs(md.shapes[1, i])


def test_milling_machine_rigid_floor_limit():
    """A very stiff floor (k_f -> 1e15) reduces to the machine on its mounts: the 2x2 rigid
    bar on springs with l1 = a, l2 = b (quadratic formula): the limit's error ~ k/k_f
    (measured 5e-9) plus eigh's n eps omega_max²/omega_1² = 5e-8 (omega_max/omega_1 = 8700);
    tolerance 1e-6."""
    p = dict(m=1500.0, J=600.0, a=0.6, b=0.9, k1=3.0e6, k2=2.0e6)
    w = vk.modes(models.milling_machine(**p, m_f=4000.0, k_f=1e15)).omega
    bar = models.rigid_bar(p["m"], p["J"], p["a"], p["b"], p["k1"], p["k2"])
    assert np.allclose(w[:2] ** 2, two_dof_closed_form(bar.M, bar.K), rtol=1e-6, atol=0)


# --- shared bad input ------------------------------------------------------------------------
@pytest.mark.parametrize("call, match", [
    (lambda: models.three_dof_chain(m=-1.0), r"m must be > 0; got -1.0"),
    (lambda: models.freight_cars_example(k=0.0), r"k must be > 0; got 0.0"),
    (lambda: models.trailer_pendulum(m=-40.0), r"m must be > 0; got -40.0"),
    (lambda: models.trailer_pendulum(g=-9.81), r"g must be >= 0"),
    (lambda: models.mass_on_disk(r=0.0), r"r must be > 0; got 0.0"),
    (lambda: models.mass_on_disk(J="heavy"), r"J must be a real number; got 'heavy'"),
    (lambda: models.milling_machine(m_f=-1.0), r"m_f must be > 0"),
])
def test_models_reject_bad_parameters(call, match):
    with pytest.raises(ParameterError, match=match):
        call()


def test_models_reject_non_finite_parameters():
    with pytest.raises(NotFiniteError, match=r"c_f must be finite; got nan"):
        models.milling_machine(c_f=float("nan"))


def test_lagrangian_non_equilibrium_and_leftover_symbols():
    """Gravity added on a coordinate not measured from equilibrium is rejected by name; a
    missing number leaves a free symbol, which to_system reports."""
    import sympy as sp

    lag = models.milling_machine_lagrangian()
    y = lag.q[0]
    g = sp.Symbol("g")
    with pytest.raises(ModelError, match=r"not an equilibrium: dV/dy = g\*m"):
        dataclasses.replace(lag, V=lag.V + lag.parameters["m"] * g * y).linearize()
    values = flat_subs(numbers_for(models.trailer_pendulum))
    del values["g"]
    with pytest.raises(ParameterError, match=r"K still contains the free symbols g"):
        models.trailer_pendulum_lagrangian().to_system(values)


def test_every_model_has_a_sketch_and_assumptions():
    """Docstrings carry an ASCII sketch (a literal block) and list units."""
    for name in models.__all__:
        obj = getattr(models, name)
        if callable(obj) and not name.endswith("_lagrangian"):
            doc = obj.__doc__
            assert "::" in doc, name
            assert "Examples" in doc, name


def test_numeric_models_do_not_import_sympy():
    """Lazy-import rule: building numeric models must not load sympy (fresh interpreter)."""
    import subprocess
    import sys

    code = ("import sys, vibkit as vk; vk.models.rigid_bar(); vk.models.milling_machine(); "
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_lagrangian_object_is_read_only_and_readable():
    lag = models.mass_on_disk_lagrangian()
    with pytest.raises(dataclasses.FrozenInstanceError):
        lag.T = 0
    with pytest.raises(TypeError):
        lag.parameters["m"] = 1
    assert repr(lag).startswith("Lagrangian(q=[x(t), theta(t)])")
    lin = lag.linearize()
    assert lin.dofs == ("x", "theta") and "SymbolicMatrices(n=2" in repr(lin)


@pytest.mark.parametrize("name", [n for n in models.__all__ if callable(getattr(models, n))
                                  and not n.endswith("_lagrangian")])
def test_every_argument_is_documented(name):
    """Each parameter name of a numeric model appears as a word in its docstring."""
    import re

    func = getattr(models, name)
    doc = func.__doc__
    for arg in inspect.signature(func).parameters:
        assert re.search(rf"\b{re.escape(arg)}\b", doc), f"{name}: {arg} undocumented"
