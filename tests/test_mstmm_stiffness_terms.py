"""Per-element symmetric parts and end terms of <K V^k, V^p> (vibkit.mstmm.body_stiffness).

References: (1) the closed-form cantilever mode shape (mpmath, 40 digits) and its
derivatives, for the end terms at a junction inside a uniform cantilever; (2) body by body,
``S_j + B_j = omega_k^2 <M V^k, V^p>_j``: the end terms come from the point states (the
transfer matrices), the right side from Gauss quadrature of the mass (two independent
computations); (3) the sum over the chain against ``omega_k^2 delta_kp`` (unit modal mass)
and against ``orthogonality().stiffness``.

Tolerances: relative to ``scale = max omega_k^2 M_k``: 1e-10 for identities of the states
(null vectors exact to ~eps / relative gap, 16-point Gauss exact for the pieces; measured
<= 1e-15 with OPENBLAS_NUM_THREADS=1 and default, identical), 1e-9 against the closed form
(mpmath shape at 40 digits, the vectors at 1e-10 of their size; measured 1.1e-16).  An
unsymmetric body is one whose end terms differ from their transpose by at least 1e-3 of the
scale (measured >= 0.017 on every body of the chains below).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import cos, cosh, diff, findroot, mp, mpf, pi, quad, sin, sinh

from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError

MP_DPS = mp.dps = 40  # each test runs at this precision (tests/conftest.py)

CHAINS = {
    "cantilever, two beams and a mass": (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.LumpedMass(m=0.2),
                                                   tm.Beam(EI=1.0, rhoA=1.0, L=0.5)]), 5),
    "free-free mixed": (tm.Chain([tm.GroundSpring(k=40.0), tm.LumpedMass(m=0.8, J=0.05), tm.Spring(k=200.0),
                                  tm.Beam(EI=3.0, rhoA=1.2, L=0.7), tm.RotationalSpring(k=15.0),
                                  tm.RigidBody(m=0.6, J=0.02, L=0.3, a=0.1), tm.Beam(EI=2.0, rhoA=0.9, L=1.1),
                                  tm.LumpedMass(m=0.3)], left="free", right="free"), 6),
    "pinned rigid bodies on springs": (tm.Chain([tm.RigidBody(m=1.0, J=0.1, L=0.4), tm.RotationalSpring(k=30.0),
                                                 tm.RigidBody(m=2.0, J=0.3, L=0.6, a=0.2),
                                                 tm.GroundSpring(k=50.0)], left="pinned", right="free"), 2),
    "lumped longitudinal": (tm.Chain([tm.Spring(k=2.0), tm.LumpedMass(m=1.0), tm.Spring(k=1.0),
                                      tm.LumpedMass(m=3.0), tm.Spring(k=2.0)], kind="longitudinal",
                                     right="clamped"), 2),
    "rod with tip mass": (tm.Chain([tm.Rod(EA=5.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5),
                                    tm.Spring(k=3.0), tm.LumpedMass(m=0.7)], kind="longitudinal"), 4),
    "torsional shaft and disks": (tm.Chain([tm.Shaft(GJ=2.0, rhoJ=0.1, L=1.0), tm.Disk(J=0.3),
                                            tm.Spring(k=4.0), tm.Disk(J=0.2)], kind="torsional"), 4),
    "planar L-frame with a rigid body": (tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=200.0),
                                                   tm.RigidBody(m=0.5, J=0.02, out=(0.2, 0.0)),
                                                   tm.Beam(EI=1.0, rhoA=0.8, L=0.8, EA=150.0, angle=np.pi / 2)],
                                                  kind="planar", left="clamped", right="free"), 5),
    "beam over a support": (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.6), tm.Support(),
                                      tm.Beam(EI=1.5, rhoA=1.0, L=0.9)], left="pinned", right="pinned"), 4),
}

_BODIES = ("LumpedMass", "Disk", "RigidBody", "Beam", "Rod", "Shaft")


@pytest.fixture(scope="module", params=list(CHAINS))
def terms(request):
    chain, n = CHAINS[request.param]
    m = tm.modes(chain, n=n)
    return request.param, m, tm.stiffness_terms(m)


def test_each_body_is_its_symmetric_part_plus_its_end_terms(terms):
    """S_j + B_j = omega_k^2 <M V^k, V^p>_j for every element (massless ones: 0), 1e-10."""
    name, _, s = terms
    err = np.abs(s.body - s.inertia).max() / s.scale
    assert err < 1e-10, (name, err)


def test_end_terms_of_bodies_are_unsymmetric_and_of_springs_symmetric(terms):
    """Bodies with mass: |B - B^T| >= 1e-3 scale; springs: B = -S, symmetric (1e-12)."""
    name, _, s = terms
    for j, e in enumerate(s.chain.elements):
        kind = type(e).__name__
        if kind in _BODIES:
            assert s.asymmetry(s.boundary[j]) > 1e-3, (name, j, kind)
            assert s.asymmetry(s.elastic[j]) < 1e-13           # symmetric by construction
        else:
            assert s.asymmetry(s.boundary[j]) < 1e-12, (name, j, kind)
            assert np.abs(s.boundary[j] + s.elastic[j]).max() < 1e-12 * s.scale, (name, j, kind)


def test_sum_over_the_chain_is_symmetric_and_diagonal(terms):
    """sum_j (S_j + B_j) symmetric to 1e-12 and equal to omega_k^2 delta_kp (unit modal mass)
    and to orthogonality().stiffness (1e-10); the end terms telescope to W at the chain's
    ends, which vanish at homogeneous boundaries (1e-12)."""
    name, m, s = terms
    assert s.asymmetry(s.total) < 1e-12, name
    assert np.abs(s.total - np.diag(np.asarray(m.omega) ** 2)).max() < 1e-10 * s.scale, name
    assert np.abs(s.total - m.orthogonality().stiffness).max() < 1e-10 * s.scale, name
    assert np.abs(s.boundary.sum(0) - (s.ends[1] - s.ends[0])).max() < 1e-12 * s.scale
    assert np.abs(s.ends).max() < 1e-12 * s.scale, name


def test_junction_terms_match_the_closed_form_cantilever():
    """A unit cantilever cut at x = a into two Beams: the first beam's end terms are
    ``W = Q_k(a) Y_p(a) - M_k(a) Theta_p(a)`` (at x = 0 the clamp makes them vanish), the second
    beam's are ``-W``; reference: the closed-form shape, unit modal mass by mpmath quadrature,
    largest displacement (the tip) positive, derivatives by mpmath (40 digits); 1e-9 scale."""
    a = mpf("0.35")
    lam = [findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi) for k in range(1, 5)]

    def shape(k):
        L = lam[k]
        s = (cosh(L) + cos(L)) / (sinh(L) + sin(L))
        f = lambda x: cosh(L * x) - cos(L * x) - s * (sinh(L * x) - sin(L * x))   # noqa: E731
        c = 1 / mp.sqrt(quad(lambda x: f(x) ** 2, [0, 1]))
        c = c if f(1) > 0 else -c
        return lambda x, d=0: c * diff(f, x, d)

    ref = np.zeros((4, 4))
    for k in range(4):
        for p in range(4):
            fk, fp = shape(k), shape(p)
            ref[k, p] = float(fk(a, 3) * fp(a) - fk(a, 2) * fp(a, 1))     # EI = 1: Q = Y''', M = Y''
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=float(a)), tm.Beam(EI=1.0, rhoA=1.0, L=1 - float(a))])
    s = tm.stiffness_terms(tm.modes(c, n=4))
    assert np.abs(s.boundary[0] - ref).max() < 1e-9 * s.scale
    assert np.abs(s.boundary[1] + ref).max() < 1e-9 * s.scale
    assert s.asymmetry(ref) > 1e-2                             # the reference is unsymmetric


def _scaled_terms(factor):
    c = tm.Chain([tm.GroundSpring(k=40.0 * factor), tm.LumpedMass(m=0.8 * factor),
                  tm.Beam(EI=3.0 * factor, rhoA=1.2 * factor, L=0.7), tm.LumpedMass(m=0.3 * factor)],
                 left="free", right="free")
    return tm.stiffness_terms(tm.modes(c, n=4))


@pytest.mark.parametrize("factor", [1e-6, 1e-2, 1e5, 1e12])
def test_scale_free(factor):
    """Stiffnesses and masses times a power of ten leave the frequencies and the unit-modal-
    mass products unchanged: the same asymmetries per element (relative 1e-8: rounding of
    the vectors, 1e-10), the same verdicts."""
    ref, s = _scaled_terms(1.0), _scaled_terms(factor)
    a_ref = np.array([ref.asymmetry(b) for b in ref.boundary])
    a = np.array([s.asymmetry(b) for b in s.boundary])
    assert np.all(a[1:] > 1e-3) and a[0] < 1e-12                  # bodies; the ground spring
    assert np.allclose(a[1:], a_ref[1:], rtol=1e-8, atol=0)
    assert s.asymmetry(s.total) < 1e-12
    assert np.abs(s.body - s.inertia).max() < 1e-10 * s.scale


def test_bad_input():
    m = tm.modes(CHAINS["cantilever, two beams and a mass"][0], n=2)
    other = tm.modes(CHAINS["torsional shaft and disks"][0], n=1)
    with pytest.raises(ParameterError, match="vectors must be modes"):
        tm.stiffness_terms([])
    with pytest.raises(ParameterError, match="vectors must be modes"):
        tm.stiffness_terms([1.0, 2.0])
    with pytest.raises(ParameterError, match="got AugmentedEigenvector"):
        tm.stiffness_terms(m[0])
    with pytest.raises(ModelError, match="same chain"):
        tm.stiffness_terms([m[0], other[0]])
    assert "asymmetry of the end terms per element (Beam:" in repr(tm.stiffness_terms(m))


_ELEMENT = st.sampled_from(["beam", "mass", "spring", "rot", "ground", "rigid"])


@settings(max_examples=10, deadline=None)
@given(st.lists(st.tuples(_ELEMENT, st.floats(0.3, 3.0), st.floats(0.3, 3.0)), min_size=1, max_size=5),
       st.sampled_from(["clamped", "pinned", "free", "sliding"]),
       st.sampled_from(["clamped", "pinned", "free", "sliding"]))
def test_random_chains_split_and_cancel(spec, left, right):
    """Random transverse chains (any ends, rigid-body modes included): every element's
    S_j + B_j equals omega_k^2 <M V^k, V^p>_j, springs' end terms are -S_j, and the sum over
    the chain is symmetric and omega_k^2 delta_kp (1e-10 of the scale; property of any chain)."""
    make = {"beam": lambda a, b: tm.Beam(EI=a, rhoA=b, L=0.5 * a),
            "mass": lambda a, b: tm.LumpedMass(m=a, J=0.01 * b),
            "spring": lambda a, b: tm.Spring(k=10 * a),
            "rot": lambda a, b: tm.RotationalSpring(k=10 * a),
            "ground": lambda a, b: tm.GroundSpring(k=10 * a),
            "rigid": lambda a, b: tm.RigidBody(m=a, J=0.05 * b, L=0.3 * b)}
    c = tm.Chain([make[k](a, b) for k, a, b in spec] + [tm.Beam(EI=1.0, rhoA=1.0, L=1.0)],
                 left=left, right=right)
    m = tm.modes(c, n=5)
    s = tm.stiffness_terms(m)
    assert np.abs(s.body - s.inertia).max() < 1e-10 * s.scale
    for j, e in enumerate(c.elements):
        if type(e).__name__ not in _BODIES:
            assert np.abs(s.boundary[j] + s.elastic[j]).max() < 1e-10 * s.scale
    assert s.asymmetry(s.total) < 1e-10
    assert np.abs(s.total - np.diag(np.asarray(m.omega) ** 2)).max() < 1e-10 * s.scale
    assert np.abs(s.ends).max() < 1e-10 * s.scale


_TRANSVERSE = ["cantilever, two beams and a mass", "free-free mixed", "pinned rigid bodies on springs",
               "beam over a support"]


@pytest.mark.parametrize("name", _TRANSVERSE)
def test_bodies_against_mass_products_of_the_shapes(name):
    """Each body's S_j + B_j (end terms from the point states) against omega_k^2 <M V^k, V^p>_j
    computed here from the mode shapes alone: a 40-point Gauss-Legendre rule over each whole
    Beam on ``v.body(j)(x)`` (exact for the pieces to rounding), ``m u_c^k u_c^p + J Theta^k
    Theta^p`` for a RigidBody (``u_c = Y_I + a Theta_I``) and ``m Y^k Y^p + J Theta^k Theta^p``
    for a LumpedMass; zero for springs and supports.  1e-10 of the scale (vectors to ~1e-10;
    measured <= 3.5e-15); the entries (k, p) and (p, k) of a body are in the ratio
    omega_k^2 / omega_p^2 wherever the mass product is not small (> 1e-3, ratio to 1e-8)."""
    chain, n = CHAINS[name]
    m = tm.modes(chain, n=n)
    s = tm.stiffness_terms(m)
    xg, wg = np.polynomial.legendre.leggauss(40)
    w2 = np.asarray(m.omega) ** 2
    for j, e in enumerate(chain.elements):
        if isinstance(e, tm.Beam):
            x = 0.5 * e.L * (xg + 1.0)
            Y = np.array([v.body(j)(x) for v in m])
            M = (Y * (0.5 * e.L * wg * e.rhoA)) @ Y.T
        elif isinstance(e, (tm.RigidBody, tm.LumpedMass)):
            Yi, Th = np.array([v.body(j) for v in m]).T
            u = Yi + e.a * Th if isinstance(e, tm.RigidBody) else Yi
            M = e.m * np.outer(u, u) + e.J * np.outer(Th, Th)
        else:
            M = np.zeros((len(m), len(m)))
        assert np.abs(s.body[j] - w2[:, None] * M).max() < 1e-10 * s.scale, (name, j)
        big = np.abs(M) > 1e-3 * np.abs(M).max() if np.any(M) else np.zeros_like(M, bool)
        k, p = np.nonzero(big & (w2[None, :] > 0) & (w2[:, None] > 0))
        assert np.allclose(s.body[j][k, p] * w2[p], s.body[j][p, k] * w2[k], rtol=1e-8, atol=0), (name, j)
