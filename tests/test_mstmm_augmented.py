"""Augmented eigenvectors: shapes, states, orthogonality under the augmented operators.

References: the closed-form cantilever mode shape
``cosh bx - cos bx - s (sinh bx - sin bx)``, ``s = (cosh l + cos l) / (sinh l + sin l)``,
evaluated with mpmath (40 digits); the element transfer matrices of
:mod:`vibkit.mstmm.elements` (Engineer A's code: an independent check of the state
convention); numpy Gauss-Legendre quadrature of the closed-form shape (200 points) for the
modal mass; the classic eigenvectors of ``vibkit.modes`` for a lumped chain.

Tolerances: shapes 1e-10 of their largest value and transfer residuals 1e-10 (null vectors
of the scaled shooting matrix, exact to ~eps / relative gap, propagated over lambda <= 5);
orthogonality 1e-11 .. 1e-10 (the same, plus 16-point Gauss quadrature exact for the pieces).
Measured with both BLAS thread settings (identical): each used at most 0.5 % (>= 200x).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import cos, cosh, findroot, mp, mpf, pi, sin, sinh

import vibkit as vk
from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError

MP_DPS = mp.dps = 40  # each test runs at this precision (tests/conftest.py)
LAM = [findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi) for k in range(1, 9)]


def _cantilever_shape(k, x):
    lam = LAM[k]
    s = (cosh(lam) + cos(lam)) / (sinh(lam) + sin(lam))
    return np.array([float(cosh(lam * mpf(xi)) - cos(lam * mpf(xi))
                           - s * (sinh(lam * mpf(xi)) - sin(lam * mpf(xi)))) for xi in x])


def test_cantilever_shapes_match_closed_form():
    """Mode shapes of a unit cantilever (1 element and 100 elements) vs the closed form, 1e-10
    after both are scaled to unit modal mass (reference mass by 200-point Gauss-Legendre)."""
    xg, wg = np.polynomial.legendre.leggauss(200)
    xg, wg = 0.5 * (xg + 1), 0.5 * wg
    x = np.linspace(0.0, 1.0, 11)
    one = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=8)
    split = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100), n=8)
    for k in range(8):
        ref = _cantilever_shape(k, x)
        mass = np.sum(wg * _cantilever_shape(k, xg) ** 2)
        ref = ref / np.sqrt(mass)
        ref = ref * np.sign(ref[np.argmax(np.abs(ref))])
        y1 = one[k].body(0)(x)
        assert np.allclose(y1, ref, rtol=0, atol=1e-10 * np.abs(ref).max())
        y2 = split[k].Y[::10]                     # points 0, 10, ..., 100 at x = 0, 0.1, ..., 1
        assert np.allclose(y2, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_states_satisfy_every_element_transfer_matrix():
    """z_{j+1} = U_j z_j at the mode's frequency for every element of a mixed chain
    (transfer matrices from vibkit.mstmm.elements), relative residual < 1e-10."""
    c = tm.Chain([tm.GroundSpring(k=40.0), tm.LumpedMass(m=0.8, J=0.05), tm.Spring(k=200.0),
                  tm.Beam(EI=3.0, rhoA=1.2, L=0.7), tm.RotationalSpring(k=15.0),
                  tm.RigidBody(m=0.6, J=0.02, L=0.3, a=0.1), tm.Beam(EI=2.0, rhoA=0.9, L=1.1),
                  tm.LumpedMass(m=0.3)], left="free", right="free")
    m = tm.modes(c, n=8)
    for v in m:
        P = v.points
        scale = np.abs(P).max(axis=0)
        # force scale: at least (largest stiffness 200 N/m) x (largest displacement), so a
        # rigid-body mode (forces at rounding level) is checked against a physical scale
        scale[2:] = np.maximum(scale[2:], 200.0 * np.abs(P[:, :2]).max())
        for j, e in enumerate(c.elements):
            z = e.transfer(v.omega, c.kind) @ P[j]
            assert np.all(np.abs(z - P[j + 1]) <= 1e-10 * scale), (j, type(e).__name__)
        # boundary conditions: free ends, M = Q = 0
        assert np.all(np.abs(P[[0, -1]][:, 2:]) <= 1e-10 * scale[2:])


def test_at_inside_members_agrees_with_points():
    """v.at(j, 0) and v.at(j, L) equal the states at the member's two points (1e-12)."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.4), tm.LumpedMass(m=0.2), tm.Beam(EI=1.0, rhoA=2.0, L=0.6)])
    v = tm.modes(c, n=6)[5]
    for j, (p0, p1) in ((0, (0, 1)), (2, (2, 3))):
        z = v.at(j, np.array([0.0, c.elements[j].L]))
        assert z.shape == (4, 2)
        scale = np.abs(v.points).max()
        assert np.allclose(z[:, 0], v.points[p0], atol=1e-12 * scale)
        assert np.allclose(z[:, 1], v.points[p1], atol=1e-12 * scale)


def test_orthogonality_spring_mass_beam_system():
    """Rui's Figure 3.3 type: spring to ground, lumped mass, cantilever-like beam (free-free
    ends so the ground spring carries the system).  Off-diagonals ~1e-12, unit modal masses,
    <K V^k, V^k> = omega_k^2 M_k."""
    c = tm.Chain([tm.GroundSpring(k=100.0), tm.LumpedMass(m=2.0), tm.Beam(EI=5.0, rhoA=1.5, L=1.2)],
                 left="free", right="free")
    m = tm.modes(c, n=12)
    o = m.orthogonality()
    assert o.error < 1e-11
    assert np.allclose(o.modal_mass, 1.0, atol=1e-12)
    assert o.rayleigh_error < 1e-11
    assert np.allclose(o.modal_stiffness, m.omega**2, rtol=1e-10)
    assert "AugmentedOrthogonality(error=" in repr(o)


def test_orthogonality_100_element_beam_and_rigid_body():
    """100-element cantilever (30 modes) and a chain with a rigid body: error < 1e-11."""
    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100), n=30)
    assert m.orthogonality().error < 1e-11
    c = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0), tm.RigidBody(m=1.5, J=0.2, L=0.5, a=0.2),
                  tm.Spring(k=50.0), tm.Beam(EI=1.0, rhoA=0.5, L=0.8)], left="clamped", right="free")
    mc = tm.modes(c, n=10)
    o = mc.orthogonality()
    assert o.error < 1e-11 and o.rayleigh_error < 1e-11


def test_wrong_vectors_break_orthogonality():
    """Teaching contrast: mixing two modes gives a visible off-diagonal (not ~1e-12)."""
    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=3)
    from vibkit.mstmm.augmented import AugmentedEigenvector, orthogonality

    mix = AugmentedEigenvector(m.chain, m[0].omega, m[0].stations + 0.1 * m[1].stations, m[0].layout)
    assert orthogonality([mix, m[1]]).error > 1e-2


def test_lumped_chain_vectors_match_classic_eigenvectors():
    """Displacements at the masses = vibkit.modes unit-modal-mass eigenvectors (1e-10)."""
    ms, ks = [1.0, 2.0, 1.5], [3.0, 1.0, 2.0]
    els = []
    for m_, k in zip(ms, ks):
        els += [tm.Spring(k=k), tm.LumpedMass(m=m_)]
    m = tm.modes(tm.Chain(els))
    ref = vk.modes(vk.chain(ms, ks))
    for k in range(3):
        y = m[k].Y[1::2][:3]            # points 1, 3, 5: just right of each spring (the masses)
        assert np.allclose(y, ref.shapes[:, k], atol=1e-10)
        assert np.allclose(m[k].body(1), [m[k].Y[1]])


def test_max_normalisation_and_repr():
    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=2).normalize("max")
    y = m[1].body(0)(np.linspace(0, 1, 2001))
    assert np.isclose(np.abs(y).max(), 1.0, atol=1e-6) and y[np.argmax(np.abs(y))] > 0
    assert "AugmentedEigenvector(omega=" in repr(m[0])


def test_accessors_reject_bad_input():
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=1.0)])
    v = tm.modes(c, n=1)[0]
    with pytest.raises(ModelError, match="not a Beam, Rod or Shaft"):
        v.at(1, 0.0)
    with pytest.raises(ParameterError, match=r"x must lie in \[0, L\]"):
        v.at(0, 1.5)
    with pytest.raises(ParameterError, match="element must be an index"):
        v.body(7)
    assert np.allclose(v.body(1), v.points[1, :2])
    from vibkit.mstmm.augmented import orthogonality

    with pytest.raises(ParameterError, match="non-empty sequence"):
        orthogonality([])


_ELEMENT = st.sampled_from(["beam", "mass", "spring", "rot", "ground", "rigid"])


@settings(max_examples=12, deadline=None)
@given(st.lists(st.tuples(_ELEMENT, st.floats(0.3, 3.0), st.floats(0.3, 3.0)), min_size=1, max_size=5),
       st.sampled_from(["clamped", "pinned", "free", "sliding"]),
       st.sampled_from(["clamped", "pinned", "free", "sliding"]))
def test_random_mixed_chains_are_orthogonal_and_verified(spec, left, right):
    """Random transverse chains (beams, masses, springs, rigid bodies, any ends): 6 modes with
    the count verified, each simple root a sign change of the robust function (+-1e-11),
    augmented orthogonality and Rayleigh check < 1e-10 (property: holds for any valid chain)."""
    make = {"beam": lambda a, b: tm.Beam(EI=a, rhoA=b, L=0.5 * a),
            "mass": lambda a, b: tm.LumpedMass(m=a, J=0.01 * b),
            "spring": lambda a, b: tm.Spring(k=10 * a),
            "rot": lambda a, b: tm.RotationalSpring(k=10 * a),
            "ground": lambda a, b: tm.GroundSpring(k=10 * a),
            "rigid": lambda a, b: tm.RigidBody(m=a, J=0.05 * b, L=0.3 * b)}
    els = [make[k](a, b) for k, a, b in spec] + [tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]
    c = tm.Chain(els, left=left, right=right)
    m = tm.modes(c, n=6)
    assert "MISMATCH" not in m.verification and len(m) == 6
    el = ~m.rigid & (m.multiplicity == 1)
    lo = tm.characteristic(c, m.omega[el] * (1 - 1e-11))
    hi = tm.characteristic(c, m.omega[el] * (1 + 1e-11))
    assert np.all(np.sign(lo) * np.sign(hi) < 0)
    o = m.orthogonality()
    assert o.error < 1e-10 and o.rayleigh_error < 1e-10


# A chain whose every mass moves rigidly (bodies on ground springs, free ends): the null
# vector's displacements lie in the span of the free rigid motions, so the Rayleigh-Ritz
# refinement has nothing to add.  It must return the null vector itself (forces included),
# not a rounding-level remainder blown up to unit mass (orthogonality error was 0.13).
_BODY_ON_SPRINGS = {
    # (chain, body element, K, M): K and M written by hand on the body's coordinates
    "mass on Y and Theta ground springs": (
        tm.Chain([tm.GroundSpring(k=4.0), tm.LumpedMass(m=1.0, J=0.5),
                  tm.GroundSpring(k=3.0, component="Theta")], left="free", right="free",
                 kind="transverse"),
        1, np.diag([4.0, 3.0]), np.diag([1.0, 0.5])),
    "rigid bar on two springs": (
        tm.Chain([tm.GroundSpring(k=3.0), tm.RigidBody(m=2.0, J=0.4, L=1.5, a=0.6),
                  tm.GroundSpring(k=5.0)], left="free", right="free"),
        1, np.array([[8.0, 7.5], [7.5, 11.25]]),                 # k1 + k2, k2 L, k2 L^2
        np.array([[2.0, 1.2], [1.2, 2.0 * 0.36 + 0.4]])),        # m, m a, m a^2 + J
    "two masses on ground springs": (
        tm.Chain([tm.GroundSpring(k=2.0), tm.LumpedMass(m=1.0), tm.Spring(k=3.0),
                  tm.LumpedMass(m=2.0), tm.GroundSpring(k=1.0)], left="free", right="free"),
        None, np.array([[5.0, -3.0], [-3.0, 4.0]]), np.diag([1.0, 2.0])),
}


@pytest.mark.parametrize("name", sorted(_BODY_ON_SPRINGS))
def test_bodies_on_ground_springs_have_exact_orthogonal_vectors(name):
    """Frequencies and body coordinates vs the hand-written K, M (scipy eigh, rel 1e-12: both
    within ~10 eps); augmented orthogonality <= 1e-12 (exact to rounding: no quadrature); the
    states satisfy every element's transfer matrix to 1e-12 of their largest entry."""
    from scipy.linalg import eigh

    chain, body, K, M = _BODY_ON_SPRINGS[name]
    lam, X = eigh(K, M)
    m = tm.modes(chain)
    np.testing.assert_allclose(m.omega, np.sqrt(lam), rtol=1e-12)
    assert m.orthogonality().error <= 1e-12
    for k, v in enumerate(m):
        q = v.body(body) if body is not None else v.points[[1, 3], 0]
        assert abs(abs(q @ M @ X[:, k]) - 1.0) <= 1e-12            # unit modal mass, same shape
        for j, e in enumerate(chain.elements):
            U = e.transfer(v.omega, chain.kind)
            res = np.abs(v.points[j + 1] - U @ v.points[j]).max()
            assert res <= 1e-12 * np.abs(v.points).max()
