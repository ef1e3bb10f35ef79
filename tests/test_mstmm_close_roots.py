"""Nearly repeated and exactly repeated natural frequencies of MSTMM chains.

Two spans decoupled by a Support (rods, shafts: the support fixes the displacement, so each
span is fixed-free) have the exact frequencies (2n - 1) pi c / (2 L_i).  With lengths 1 and
1 + delta the roots are distinct for every delta > 0 and each mode lives on one span only;
with delta = 0 they are exactly repeated and any basis of the pair is a valid one.

What the method resolves (measured, both BLAS thread settings identical): every pair is
separated by the count down to delta = 1e-14 (64 rounding units of the frequency is the
cluster width), frequencies to <= 1e-15 relative, and each distinct root's shape is its own
null vector, accurate to the conditioning of an eigenvector, C eps / delta with C <= 16 for
the leakage onto the other span and for the orthogonality error (the polished root is
accepted within 18 eps, hence C ~ 20 at most); bound 200 eps / delta.
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import mstmm as tm

EPS = np.finfo(float).eps
SPANS = {"rod": lambda L: tm.Rod(EA=1.0, rhoA=1.0, L=L),
         "shaft": lambda L: tm.Shaft(GJ=2.0, rhoJ=0.5, L=L)}


def _pair(kind, delta):
    mk = SPANS[kind]
    return tm.Chain([mk(1.0), tm.Support(), mk(1.0 + delta)], left="free", right="free")


def _leak(m, delta):
    """Largest |displacement| on the other span / on its own span, over the modes."""
    x = np.linspace(0.0, 1.0, 21)
    out = []
    for v in m:
        a, b = np.abs(v.at(0, x)[0]).max(), np.abs(v.at(2, x * (1 + delta))[0]).max()
        out.append(min(a, b) / max(a, b))
    return max(out)


@pytest.mark.parametrize("kind", sorted(SPANS))
@pytest.mark.parametrize("delta", [1e-3, 1e-6, 1e-9, 1e-12, 1e-14])
def test_nearly_repeated_frequencies_keep_their_own_shapes(kind, delta):
    """Distinct roots, however close, are polished and shaped one by one: multiplicity 1,
    frequencies (2n - 1) pi c / (2 L) to 1e-13 (polished within 18 eps = 4e-15; measured
    <= 3.6e-15), no mode leaks onto the
    other span beyond 200 eps / delta (before, the pair at delta = 1e-6 was mixed about 50/50
    and the orthogonality error was ~3 delta)."""
    c = _pair(kind, delta)
    m = tm.modes(c, n=4)
    cw = np.sqrt(1.0 / 1.0) if kind == "rod" else np.sqrt(2.0 / 0.5)
    ref = np.sort([(2 * n - 1) * np.pi * cw / (2 * L) for n in (1, 2) for L in (1.0, 1.0 + delta)])
    assert m.multiplicity.tolist() == [1, 1, 1, 1]
    assert np.allclose(m.omega, ref, rtol=1e-13, atol=0)
    bound = 200 * EPS / delta
    assert _leak(m, delta) < bound
    assert m.orthogonality().error < bound


@pytest.mark.parametrize("kind", sorted(SPANS))
def test_exactly_repeated_frequencies_get_an_orthonormal_basis(kind):
    """delta = 0: every frequency is double (multiplicity 2, the count jumps by 2 at one
    floating-point number), the pair of vectors is M-orthonormal and K-orthogonal (1e-12:
    Gram matrices of quadrature sums, rounding ~ n eps; measured <= 1.1e-14), and each vector satisfies every element's transfer matrix at the
    repeated frequency (relative residual 1e-12; it is a null vector, not a mix of two
    frequencies)."""
    c = _pair(kind, 0.0)
    m = tm.modes(c, n=4)
    assert m.multiplicity.tolist() == [2, 2, 2, 2]
    o = m.orthogonality()
    assert np.allclose(o.mass, np.eye(4), rtol=0, atol=1e-12)
    assert o.error < 1e-12
    for v in m:
        P = v.points
        scale = np.abs(P).max(axis=0)
        for j, e in enumerate(c.elements):
            if isinstance(e, tm.Support):
                assert abs(P[j, 0]) <= 1e-12 * scale[0] and abs(P[j + 1, 0] - P[j, 0]) <= 1e-12 * scale[0]
                continue
            z = e.transfer(v.omega, c.kind) @ P[j]
            assert np.all(np.abs(z - P[j + 1]) <= 1e-12 * scale)


@pytest.mark.parametrize("gap", [1e-4, 1e-8, 1e-11])
def test_planar_beam_with_an_axial_and_a_bending_root_nearly_equal(gap):
    """A planar cantilever at 0.3 rad whose EA puts the first rod frequency at
    (1 + gap) times the second bending frequency (closed forms): the count separates the
    pair, both are polished to rel 1e-12 of the closed forms (measured <= 3e-15), and each
    shape is its own field -- axial or transverse -- to 200 eps / gap of its largest
    displacement (measured 9.9e-14, 1.0e-8, 1.0e-5: C ~ 45 eps / gap), orthogonality alike
    (measured 5.8e-13, 1.5e-8, 1.3e-5: C <= 68); identical under both BLAS thread settings."""
    from scipy.optimize import brentq

    EI, rA, L, angle = 2.0, 1.5, 1.3, 0.3
    lam2 = brentq(lambda x: np.cos(x) + 1 / np.cosh(x), np.pi, 2 * np.pi, xtol=1e-15, rtol=8.9e-16)
    w_bend = lam2**2 / L**2 * np.sqrt(EI / rA)
    w_rod = w_bend * (1 + gap)
    EA = (w_rod * 2 * L / np.pi) ** 2 * rA
    c = tm.Chain([tm.Beam(EI=EI, EA=EA, rhoA=rA, L=L, angle=angle)], kind="planar")
    m = tm.modes(c, n=4)
    assert m.multiplicity.tolist() == [1, 1, 1, 1]
    np.testing.assert_allclose(m.omega[1:3], [w_bend, w_rod], rtol=1e-12)
    x = np.linspace(0.0, L, 21)
    axis = np.array([np.cos(angle), np.sin(angle)])
    normal = np.array([-axis[1], axis[0]])
    for v, own, other in ((m[1], normal, axis), (m[2], axis, normal)):
        XY = v.body(0)(x)
        assert np.abs(other @ XY).max() <= 200 * EPS / gap * np.abs(own @ XY).max()
    assert m.orthogonality().error <= 200 * EPS / gap
