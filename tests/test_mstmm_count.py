"""Wittrick-Williams count (vibkit.mstmm.count_below) against independent references.

References: roots of closed-form frequency equations computed with mpmath at 40 digits
(cantilever 1 + cos l cosh l = 0, clamped-clamped cos l cosh l = 1, rod (2n-1) pi/2), the
classic matrix eigenvalues of ``vibkit.chain`` / ``vibkit.torsional_chain`` (scipy eigh),
and the FE model of ``vibkit.fem.from_chain`` (exact for lumped elements and rigid bodies).
The count is an integer: every comparison is exact, evaluated at trial frequencies a
relative 1e-6 away from the reference roots (far above the reference error and the count's
rounding window, ~1e-8 for 100 members).  Both BLAS thread settings give identical counts.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import cos, cosh, findroot, mp, pi

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError

MP_DPS = mp.dps = 40  # each test runs at this precision (tests/conftest.py)


def _roots(f, guesses):
    return np.array([float(findroot(f, g)) for g in guesses])


CANTILEVER = _roots(lambda x: cos(x) + 1 / cosh(x), [(k - 0.5) * pi for k in range(1, 31)])
CLAMPED = _roots(lambda x: cos(x) - 1 / cosh(x), [(k + 0.5) * pi for k in range(1, 21)])


def _between(roots):
    """Trial points just below and just above every root (relative 1e-6)."""
    return roots * (1 - 1e-6), roots * (1 + 1e-6)


def test_cantilever_count_one_member_and_100_elements():
    """count_below jumps by one at each cantilever root (30 modes); same for 100 pieces."""
    w = CANTILEVER**2                            # EI = rhoA = L = 1: omega = (beta L)^2
    lo, hi = _between(w)
    one = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    split = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100)
    for c in (one, split):
        assert np.array_equal(tm.count_below(c, lo), np.arange(30))
        assert np.array_equal(tm.count_below(c, hi), np.arange(1, 31))


def test_clamped_clamped_count_is_j0_alone():
    """Clamped-clamped beam: no free DOF, so the count is the member term J_0 alone.

    Reference: roots of cos l cosh l = 1 (mpmath); tests the J_m formula directly.
    """
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="clamped", right="clamped")
    lo, hi = _between(CLAMPED**2)
    assert np.array_equal(tm.count_below(c, lo), np.arange(20))
    assert np.array_equal(tm.count_below(c, hi), np.arange(1, 21))


def test_count_is_strictly_below_and_exact_at_a_sample():
    """omega = 2 rad/s exactly (k = 4, m = 1): not counted at 2.0, counted just above."""
    c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    assert tm.count_below(c, 2.0) == 0
    assert tm.count_below(c, np.nextafter(2.0, 3.0)) == 1
    assert tm.count_below(c, 0.0) == 0
    assert isinstance(tm.count_below(c, 1.0), int)


def test_free_free_beam_counts_its_two_rigid_modes():
    """Free-free beam: 2 rigid-body modes counted for any omega > 0, then 4.7300^2, 7.8532^2."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="free", right="free")
    b1, b2 = 4.730040744862704, 7.853204624095838   # free-free beta L (closed form)
    got = tm.count_below(c, [0.0, 1e-6, 1.0, b1**2 * (1 - 1e-6), b1**2 * (1 + 1e-6),
                              b2**2 * (1 + 1e-6)])
    assert got.tolist() == [0, 2, 2, 2, 3, 4]


@pytest.mark.parametrize("EI, rhoA, L", [(1.0, 1.0, 1.0), (2.0, 1.5, 0.8), (3e4, 7.8, 2.5)])
def test_free_free_beam_counted_exactly_at_its_cantilever_frequencies(EI, rhoA, L):
    """The rigid motions of a free-free beam are deflated by fixing the left end, so at the
    cantilever frequencies (reference: 1 + cos cosh = 0, mpmath) the remaining band is singular
    and its pivot at rounding level; the count there is still 2 + the free-free roots below
    (cos cosh = 1).  Cantilever frequencies within 1e-6 of a free-free root are skipped: above
    lambda = 17 the two families are within 2 sech(lambda) (< 1e-7) of each other."""
    c = tm.Chain([tm.Beam(EI=EI, rhoA=rhoA, L=L)], left="free", right="free")
    scale = np.sqrt(EI / (rhoA * L**4))
    wc, wf = CANTILEVER**2 * scale, CLAMPED**2 * scale          # free-free roots = clamped-clamped
    wc = wc[(np.min(np.abs(wc[:, None] / wf[None, :] - 1), axis=1) > 1e-6) & (wc < wf[-1])]
    assert wc.size == 4
    assert np.array_equal(tm.count_below(c, wc), 2 + np.searchsorted(wf, wc))


@pytest.mark.parametrize("span", [0.5, 0.75])
def test_free_free_beam_counted_exactly_at_the_frequencies_of_its_leading_blocks(span):
    """A free-free unit beam cut into 4 pieces (the engine at omega_design = 100): the leading
    blocks of its deflated band are the left part of length ``span`` clamped at both ends, so at
    their frequencies (cos cosh = 1 roots / span^2) band pivots are at rounding level; the count
    is still 2 + the free-free roots below (the same roots / 1^2).  With every band pivot
    eliminated in place (no deferral to the border) 6 of these 9 (span 0.5) and 9 of 14
    (span 0.75) counts were wrong."""
    from vibkit.mstmm.dynamic_stiffness import DynamicStiffness

    ds = DynamicStiffness(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="free", right="free"), 100.0)
    assert len(ds.members) == 4
    w = CLAMPED**2 / span**2
    w = w[w < CLAMPED[-1] ** 2]
    assert np.array_equal(ds.count(w), 2 + np.searchsorted(CLAMPED**2, w))


def test_fixed_free_rod_count():
    """Fixed-free rod: roots (2n - 1) pi c / (2 L), c = sqrt(EA / rhoA)."""
    EA, rhoA, L = 3.0, 2.0, 1.5
    w = (2 * np.arange(1, 11) - 1) * np.pi * np.sqrt(EA / rhoA) / (2 * L)
    c = tm.Chain([tm.Rod(EA=EA, rhoA=rhoA, L=L)])
    lo, hi = _between(w)
    assert np.array_equal(tm.count_below(c, lo), np.arange(10))
    assert np.array_equal(tm.count_below(c, hi), np.arange(1, 11))


@pytest.mark.parametrize("make", [
    lambda: tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)]),
    lambda: tm.Chain([tm.Rod(EA=400.0, rhoA=1.5, L=1.0)]),
    lambda: tm.Chain([tm.Shaft(GJ=3.0, rhoJ=2.0, L=1.5)]),
    lambda: tm.Chain([tm.Rod(EA=3.0, rhoA=2.0, L=0.5)] * 3),
])
def test_count_at_the_poles_of_wave_members_is_exact(make):
    """omega = n pi c / L (c = sqrt(S / rho)), a clamped-clamped pole of the member's dynamic
    stiffness, lies midway between the fixed-free roots (2n - 1) pi c / (2L) and (2n + 1) ...,
    so exactly n of them are below: for the first 5000 n (before the pole rule agreed with the
    stiffness's sin(pi x), 1 in 6 of these were off by one)."""
    c = make()
    e = c.elements[0]
    S, rho = (e.EA, e.rhoA) if isinstance(e, tm.Rod) else (e.GJ, e.rhoJ)
    length = sum(el.L for el in c.elements)
    n = np.arange(1, 5001)
    assert np.array_equal(tm.count_below(c, n * np.pi / length * np.sqrt(S / rho)), n)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(0.2, 5.0), st.floats(0.2, 5.0)), min_size=1, max_size=6),
       st.sampled_from(["fixed", "free"]))
def test_random_lumped_chains_count_matches_classic_eigenvalues(pairs, right):
    """Random spring-mass chains: the count at points between the classic eigenvalues.

    Reference: vibkit.modes(vibkit.chain(...)) (scipy eigh), exact integer comparison at
    midpoints between consecutive eigenvalues (relative gap > 1e-6 enforced).
    """
    ms = [p[0] for p in pairs]
    ks = [p[1] for p in pairs] + ([1.3] if right == "fixed" else [])
    els = []
    for m, k in zip(ms, ks):
        els += [tm.Spring(k=k), tm.LumpedMass(m=m)]
    if right == "fixed":
        els.append(tm.Spring(k=ks[-1]))
    c = tm.Chain(els, left="clamped", right="clamped" if right == "fixed" else "free")
    ref = vk.modes(vk.chain(ms, ks, right=right)).omega
    if np.any(np.diff(ref) <= 1e-6 * ref[-1]):
        return
    mids = np.concatenate([[0.5 * ref[0]], 0.5 * (ref[1:] + ref[:-1]), [2 * ref[-1]]])
    assert np.array_equal(tm.count_below(c, mids), np.arange(len(ms) + 1))


def test_torsional_free_free_chain_matches_torsional_chain():
    """Disks on torsion springs, free-free: rigid rotation counted; classic eigh reference."""
    J, kt = [1.0, 2.0, 0.5, 3.0], [4.0, 1.0, 6.0]
    els = [tm.Disk(J=J[0])]
    for Ji, k in zip(J[1:], kt):
        els += [tm.Spring(k=k), tm.Disk(J=Ji)]
    c = tm.Chain(els, left="free", right="free", kind="torsional")
    ref = vk.modes(vk.torsional_chain(J, kt)).omega          # [0, w1, w2, w3]
    trial = np.concatenate([[1e-9], 0.5 * (ref[1:] + ref[:-1])[1:], [2 * ref[-1]]])
    assert tm.count_below(c, trial).tolist() == [1, 2, 3, 4]


def test_rigid_body_support_pinned_chain_matches_fem():
    """Transverse chain with a rigid body, springs, a support and pinned/sliding ends.

    Reference: eigenvalues of vibkit.fem.from_chain (exact here: no beams), scipy eigh.
    """
    c = tm.Chain([tm.Spring(k=30.0), tm.RigidBody(m=2.0, J=0.3, L=1.0), tm.RotationalSpring(k=5.0),
                  tm.LumpedMass(m=1.0, J=0.2), tm.Spring(k=10.0), tm.LumpedMass(m=0.5),
                  tm.GroundSpring(k=7.0)], left="pinned", right="sliding")
    from scipy.linalg import eigh

    mdl = fem.from_chain(c)
    ref = np.sqrt(eigh(mdl.K, mdl.M, eigvals_only=True))
    lo, hi = _between(ref)
    assert np.array_equal(tm.count_below(c, lo), np.arange(ref.size))
    assert np.array_equal(tm.count_below(c, hi), np.arange(1, ref.size + 1))


def test_count_rejects_bad_input():
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    with pytest.raises(ModelError, match="chain must be a vibkit.mstmm.Chain"):
        tm.count_below([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], 1.0)
    with pytest.raises(ParameterError, match="omega must be >= 0"):
        tm.count_below(c, -1.0)
    with pytest.raises(ParameterError, match="omega must be real"):
        tm.count_below(c, 1.0 + 1j)
