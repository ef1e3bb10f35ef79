"""Guaranteed eigen solver (vibkit.mstmm.modes) and the characteristic functions.

References (each test states its own): closed-form frequency equations solved with mpmath at
40 digits, classic matrix eigenvalues (scipy eigh via vibkit.modes / vibkit.torsional_chain /
vibkit.fem.from_chain for lumped and rigid elements, exact there), and exact algebra
(omega = 2 for k = 4, m = 1).  In every test the count at ``omega_top`` equals the number of
frequencies returned below it.

Tolerances: frequencies 1e-12 relative (a root is accepted only where the characteristic
function, accurate to ~1e-13, changes sign across omega (1 -+ 4e-15); the references are
exact to ~1e-16); eigh references of lumped chains 1e-10 .. 1e-12 (their own error ~eps
cond(K)).  Measured with both OPENBLAS_NUM_THREADS=1 and the default (identical values):
every tolerance here is used at most 8 % (>= 12x headroom).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import cos, cosh, findroot, mp, mpf, pi, sin, sinh, tan

import vibkit as vk
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError

MP_DPS = mp.dps = 40  # each test runs at this precision (tests/conftest.py)
CANTILEVER = np.array([float(findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi))
                       for k in range(1, 31)])


def _verified(m):
    """The record of the count check: count_below(omega_top) == number found below it."""
    assert "MISMATCH" not in m.verification
    below = int(np.sum(m.omega < m.omega_top))
    assert m.count_at_top == int(tm.count_below(m.chain, m.omega_top))
    assert below <= m.count_at_top
    if len(m) < m.count_at_top:           # truncated at n: every returned mode is below the top
        assert below == len(m)
    else:
        assert below == m.count_at_top


def test_cantilever_30_modes_one_beam_and_100_elements():
    """beta L from 1 + cos x cosh x = 0 (mpmath, 40 digits), 30 modes, 1e-12 relative.

    Also the textbook values 1.875104068711961, 4.694091132974175, 7.854757438237613,
    10.995540734875467 (16 significant digits: rounding <= 5e-16 relative; measured 1.2e-16),
    to 1e-14.
    """
    book = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613, 10.995540734875467])
    assert np.allclose(CANTILEVER[:4], book, rtol=1e-14, atol=0)
    for c in (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
              tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100)):
        m = tm.modes(c, n=30)
        assert len(m) == 30 and not m.rigid.any()
        assert np.max(np.abs(np.sqrt(m.omega) / CANTILEVER - 1)) < 1e-12
        _verified(m)


def test_cantilever_physical_units():
    """omega_n = (beta_n L)^2 sqrt(EI / (rhoA L^4)) with EI = 2.1e5, rhoA = 7.8, L = 2.5."""
    EI, rhoA, L = 2.1e5, 7.8, 2.5
    m = tm.modes(tm.Chain([tm.Beam(EI=EI, rhoA=rhoA, L=L / 4)] * 4), n=6)
    ref = CANTILEVER[:6] ** 2 * np.sqrt(EI / (rhoA * L**4))
    assert np.allclose(m.omega, ref, rtol=1e-12, atol=0)


def test_pinned_pinned_n_pi():
    """Simply supported beam: beta L = n pi exactly; 12 modes to 1e-12."""
    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="pinned", right="pinned"), n=12)
    assert np.allclose(np.sqrt(m.omega), np.pi * np.arange(1, 13), rtol=1e-12, atol=0)
    _verified(m)


def test_free_free_two_rigid_modes_flagged():
    """Free-free: omega = 0.0 exactly (flagged) twice, then 4.730040744862704, 7.853204624095838."""
    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="free", right="free"), n=4)
    assert m.omega[:2].tolist() == [0.0, 0.0]
    assert m.rigid.tolist() == [True, True, False, False]
    assert np.allclose(np.sqrt(m.omega[2:]), [4.730040744862704, 7.853204624095838], rtol=1e-12)
    _verified(m)


@pytest.mark.parametrize("mu", [0.2, 1.0, 5.0])
def test_cantilever_with_tip_mass(mu):
    """Root of 1 + cos l cosh l + mu l (cos l sinh l - sin l cosh l) = 0, mu = M_tip / (rhoA L).

    mpmath roots seeded from the computed values (the bracket comes from the count, so a
    wrong seed would show as a mismatch), 1e-12 relative, 5 modes.
    """
    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=mu)]), n=5)
    f = lambda x: (1 + cos(x) * cosh(x) + mu * x * (cos(x) * sinh(x) - sin(x) * cosh(x))) / cosh(x)
    ref = np.array([float(findroot(f, mpf(float(np.sqrt(w))))) for w in m.omega])
    assert np.allclose(np.sqrt(m.omega), ref, rtol=1e-12, atol=0)
    assert np.all(np.diff(ref) > 0.5)          # distinct roots: no two seeds converged together
    _verified(m)


def test_fixed_free_rod_with_and_without_tip_mass():
    """Rod: (2n - 1) pi c / (2L); with tip mass M: l tan l = rhoA L / M, l = omega L / c."""
    EA, rhoA, L, M = 4.0, 1.0, 2.0, 0.7
    cw = np.sqrt(EA / rhoA)
    m = tm.modes(tm.Chain([tm.Rod(EA=EA, rhoA=rhoA, L=L)]), n=8)
    assert np.allclose(m.omega, (2 * np.arange(1, 9) - 1) * np.pi * cw / (2 * L), rtol=1e-12)
    mt = tm.modes(tm.Chain([tm.Rod(EA=EA, rhoA=rhoA, L=L), tm.LumpedMass(m=M)]), n=6)
    lam = mt.omega * L / cw
    ref = [float(findroot(lambda x: x * tan(x) - rhoA * L / M, mpf(float(x)))) for x in lam]
    assert np.allclose(lam, ref, rtol=1e-12)
    assert np.all((lam > np.pi * np.arange(6)) & (lam < np.pi * (np.arange(6) + 0.5)))
    _verified(mt)


def test_torsional_holzer_chain_with_shafts():
    """Disks on massless torsion springs (free-free): vibkit.torsional_chain + eigh, 1e-12;
    then a Shaft segment with lumped end inertia converges to the same with rhoJ -> 0."""
    J, kt = [2.0, 1.0, 3.0], [5.0, 2.0]
    els = [tm.Disk(J=J[0]), tm.Spring(k=kt[0]), tm.Disk(J=J[1]), tm.Spring(k=kt[1]), tm.Disk(J=J[2])]
    m = tm.modes(tm.Chain(els, left="free", right="free", kind="torsional"))
    ref = vk.modes(vk.torsional_chain(J, kt)).omega
    assert m.omega[0] == 0.0 and m.rigid[0]
    assert np.allclose(m.omega, ref, rtol=1e-12, atol=1e-12)
    # a shaft of stiffness GJ/L = kt and almost no inertia replaces each spring
    sh = [tm.Disk(J=J[0]), tm.Shaft(GJ=kt[0] * 0.5, rhoJ=1e-9, L=0.5), tm.Disk(J=J[1]),
          tm.Shaft(GJ=kt[1] * 2.0, rhoJ=1e-9, L=2.0), tm.Disk(J=J[2])]
    ms = tm.modes(tm.Chain(sh, left="free", right="free"), n=3)
    assert np.allclose(ms.omega, ref, rtol=1e-8, atol=1e-8)


def test_root_exactly_on_a_power_of_two_sample():
    """k = 4, m = 1: omega = 2.0 exactly, which the bisection samples exactly (2 = 2^1)."""
    m = tm.modes(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)]))
    assert m.omega.tolist() == [2.0]
    c2 = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    ref = vk.modes(vk.chain([1.0, 1.0], [4.0, 4.0])).omega
    m2 = tm.modes(c2)
    assert np.allclose(m2.omega, ref, rtol=1e-14)
    _verified(m2)


def test_repeated_frequency_has_multiplicity_and_orthonormal_basis():
    """Two identical oscillators separated by a rigid support: omega^2 = 2k/m twice (exact)."""
    osc = [tm.Spring(k=1.0), tm.LumpedMass(m=1.0), tm.Spring(k=1.0)]
    c = tm.Chain(osc + [tm.Support()] + osc, left="clamped", right="clamped")
    m = tm.modes(c)
    assert np.allclose(m.omega, [np.sqrt(2.0)] * 2, rtol=1e-14)
    assert m.multiplicity.tolist() == [2, 2]
    o = m.orthogonality()
    assert np.allclose(o.mass, np.eye(2), atol=1e-12)
    _verified(m)
    # an even-multiplicity root never changes sign: a grid scan cannot see it
    grid = np.linspace(1.0, 2.0, 101)                # sqrt(2) is not a grid point
    assert len(tm.scan_sign_changes(c, grid, function="robust")) == 0
    assert tm.count_below(c, 2.0) - tm.count_below(c, 1.0) == 2


@pytest.mark.parametrize("kw", [1e-4, 1e-8, 1e-12])
def test_close_pair_from_a_very_weak_spring(kw):
    """Two unit oscillators joined by kw: omega = 1 and sqrt(1 + 2 kw) (exact), 1e-14 absolute
    (polished to 4 eps = 9e-16; measured <= 2.2e-16).  The roots are distinct, so each shape
    is its own null vector: symmetric / antisymmetric [1, +-1]/sqrt(2) (exact) up to the
    conditioning of an eigenvector, rounding / gap: measured |error| and the orthogonality
    error <= 1.7 eps / gap for gaps 1e-2 .. 1e-14 (both BLAS thread settings), bound
    20 eps / gap."""
    c = tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0), tm.Spring(k=kw), tm.LumpedMass(m=1.0),
                  tm.Spring(k=1.0)], left="clamped", right="clamped")
    m = tm.modes(c)
    assert m.multiplicity.tolist() == [1, 1]
    assert np.allclose(m.omega, [1.0, np.sqrt(1 + 2 * kw)], rtol=0, atol=1e-14)
    bound = 20 * np.finfo(float).eps / (np.sqrt(1 + 2 * kw) - 1)
    assert m.orthogonality().error < bound
    Y = np.array([v.Y[[1, 3]] for v in m])           # the masses (points 1 and 3)
    ref = np.array([[1, 1], [1, -1]]) / np.sqrt(2)    # up to sign (largest |Y| made positive)
    assert np.abs(Y * np.sign(Y[:, :1]) - ref).max() < bound
    # the plain grid scan misses the pair when it falls between two samples
    r = tm.scan_sign_changes(c, np.linspace(0.55, 1.45, 10))
    assert len(r) == 0
    assert tm.count_below(c, 1.5) == 2


def test_rigid_body_chain_matches_fem():
    """Rigid body on ground springs + lumped mass, free-free transverse: fem.from_chain + eigh."""
    from scipy.linalg import eigh

    c = tm.Chain([tm.GroundSpring(k=10.0), tm.RigidBody(m=2.0, J=0.3, L=1.0, a=0.4),
                  tm.GroundSpring(k=20.0), tm.Spring(k=5.0), tm.LumpedMass(m=1.0, J=0.1),
                  tm.GroundSpring(k=3.0)], left="free", right="free", kind="transverse")
    mdl = fem.from_chain(c)
    ref = np.sqrt(eigh(mdl.K, mdl.M, eigvals_only=True))
    m = tm.modes(c)
    assert np.allclose(m.omega, ref, rtol=1e-12)
    _verified(m)


@settings(max_examples=20, deadline=None)
@given(st.lists(st.tuples(st.floats(0.1, 10.0), st.floats(0.1, 10.0)), min_size=1, max_size=7),
       st.booleans())
def test_random_spring_mass_chains_match_classic_modes(pairs, free):
    """MSTMM frequencies of random chains = vibkit.modes(vibkit.chain(...)) (eigh), 1e-10."""
    ms = [p[0] for p in pairs]
    ks = [p[1] for p in pairs]
    els = []
    for m_, k in zip(ms, ks):
        els += [tm.Spring(k=k), tm.LumpedMass(m=m_)]
    if not free:
        els.append(tm.Spring(k=ks[0]))
    c = tm.Chain(els, left="clamped", right="free" if free else "clamped")
    ref = vk.modes(vk.chain(ms, ks + ([] if free else [ks[0]]), right="free" if free else "fixed")).omega
    m = tm.modes(c)
    assert len(m) == len(ms)
    assert np.allclose(m.omega, ref, rtol=1e-10, atol=0)
    assert f"has {len(ms)} mode" in m.verification and m.omega_top == 2 * m.omega.max()
    _verified(m)


def test_verification_of_lumped_chains_is_meaningful():
    """Reviewer's finding: spring-only chains reported "count_below(1.42109e-13)".

    Lumped chains have finitely many modes, one per DOF with mass (rank of M); when all are
    returned the record says so and the count is taken at twice the highest frequency.
    References: 3-mass chain = vibkit.modes(vibkit.chain(...)) (eigh, 1e-12); free-free
    2-mass chain: one rigid mode and omega = sqrt(k (m1 + m2) / (m1 m2)) = sqrt(1.5) (1e-12);
    transverse chain with J = 0: the rotations carry no mass (2 modes, not 4)."""
    c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=2.0), tm.LumpedMass(m=3.0),
                  tm.Spring(k=1.0), tm.LumpedMass(m=0.5)])
    m = tm.modes(c)
    ref = vk.modes(vk.chain([1.0, 3.0, 0.5], [4.0, 2.0, 1.0])).omega
    assert np.allclose(m.omega, ref, rtol=1e-12, atol=0)
    assert m.verification.startswith("the chain has 3 modes in all (one per degree of freedom "
                                     "with mass, rank of M = 3); count_below(")
    assert m.omega_top == pytest.approx(2 * ref[-1], rel=1e-12) and m.count_at_top == 3
    assert "e-13" not in m.verification and "e-13" not in repr(m)
    _verified(m)
    # only some modes asked for: the count between the last returned and the next root
    part = tm.modes(c, n=2)
    assert ref[1] < part.omega_top < ref[2] and part.verification.startswith("count_below(")
    _verified(part)
    # springs only: no mass, no modes
    for springs in (tm.Chain([tm.Spring(k=4.0)]),
                    tm.Chain([tm.Spring(k=4.0), tm.Spring(k=2.0)], right="clamped")):
        e = tm.modes(springs)
        assert len(e) == 0 and e.count_at_top == 0
        assert e.verification.startswith("the chain has no degree of freedom with mass (rank of "
                                         "M = 0), so no modes: count_below(omega) = 0 for omega = ")
        _verified(e)
    ff = tm.modes(tm.Chain([tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=2.0)], left="free"))
    assert ff.rigid.tolist() == [True, False] and ff.omega[1] == pytest.approx(np.sqrt(1.5), rel=1e-12)
    assert "has 2 modes in all" in ff.verification and "1 rigid" in ff.verification
    _verified(ff)
    one = tm.modes(tm.Chain([tm.LumpedMass(m=1.0)], left="free"))
    assert one.verification.startswith("the chain has 1 mode in all, all rigid")
    _verified(one)
    tr = tm.modes(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=4.0),
                            tm.LumpedMass(m=1.0)], kind="transverse"))
    assert len(tr) == 2 and "has 2 modes in all" in tr.verification
    _verified(tr)


def test_omega_max_and_n_together():
    """omega_max returns every mode below it; with n, at most n."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    m = tm.modes(c, omega_max=100.0)            # 3.516, 22.03, 61.70
    assert len(m) == 3 and m.count_at_top == 3
    assert len(tm.modes(c, n=2, omega_max=100.0)) == 2


def test_repr_and_indexing():
    m = tm.modes(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)]))
    text = repr(m)
    assert "ChainModes: 1 modes" in text and "count_below(" in text
    assert isinstance(m[0], tm.AugmentedEigenvector)
    assert np.isclose(m.f_hz[0], 2.0 / (2 * np.pi))
    with pytest.raises(ParameterError, match="mode index"):
        m[5]


def test_modes_rejects_bad_input():
    beam = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    with pytest.raises(ParameterError, match="needs n"):
        tm.modes(beam)
    with pytest.raises(ParameterError, match="n must be"):
        tm.modes(beam, n=0)
    with pytest.raises(ParameterError, match="omega_max must be > 0"):
        tm.modes(beam, omega_max=-1.0)
    with pytest.raises(ParameterError, match="has only 1 modes"):
        tm.modes(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)]), n=3)
    with pytest.raises(ModelError, match="chain must be"):
        tm.modes("beam", n=1)


# -- characteristic functions -----------------------------------------------------------------
def test_naive_determinant_closed_form_and_precision_loss():
    """Cantilever: det U_all[B, A] = (1 + cos l cosh l) / 2 (derived from the beam matrix).

    Reference mpmath at 50 digits.  At l = 3 it agrees to 1e-13; at l = 30 the double-precision
    product has lost digits (the pitfall the robust function avoids: error > 1e-7 there).
    """
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    mp.dps = 50
    exact = lambda lam: float((1 + cos(mpf(lam)) * cosh(mpf(lam))) / 2)
    assert abs(tm.naive_determinant(c, 9.0) / exact(3.0) - 1) < 1e-13
    assert abs(tm.naive_determinant(c, 900.0) / exact(30.0) - 1) > 1e-7
    mp.dps = 40


def test_grid_scan_invents_roots_where_the_count_does_not():
    """Below lambda = 45 the cantilever has 14 roots (count); the naive scan finds far more."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    r = tm.scan_sign_changes(c, np.linspace(1.0, 45.0**2, 4000))
    assert tm.count_below(c, 45.0**2) == 14
    assert len(r) > 100
    robust = tm.scan_sign_changes(c, np.linspace(1.0, 45.0**2, 4000), function="robust")
    assert len(robust) == 14


def test_characteristic_changes_sign_exactly_at_each_root():
    """Robust function: opposite signs at root * (1 -+ 1e-12) for all 30 cantilever roots."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    w = CANTILEVER**2
    lo = tm.characteristic(c, w * (1 - 1e-12))
    hi = tm.characteristic(c, w * (1 + 1e-12))
    assert np.all(np.sign(lo) * np.sign(hi) < 0)
    assert np.all(np.isfinite(lo)) and tm.characteristic(c, 0.0).shape == ()


_CHAINS = {
    "cantilever": lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
    "tip mass": lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=2.0)]),
    "beam-mass-beam": lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=1.0, J=0.1),
                                        tm.Beam(EI=2.0, rhoA=1.0, L=0.5)], left="pinned", right="pinned"),
    "support": lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Support(),
                                 tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
    "lumped": lambda: tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=3.0),
                                tm.LumpedMass(m=2.0)]),
    "rod": lambda: tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=1.0)]),
}


@pytest.mark.parametrize("name", sorted(_CHAINS))
def test_characteristic_is_a_function_of_omega_alone(name):
    """The value at omega does not depend on the other frequencies passed with it.

    Reference: the same function evaluated alone (scalar call), inside the reviewer's arrays
    [4, 100] and [4, 1000] and inside a 0..1000 grid; tolerance 1e-12 relative.  Continuity
    across the octave boundaries where the internal cuts change (2^k -+ 1e-14 relative): the
    two sides agree to 1e-9 relative (the function is smooth; mathematically the cuts do not
    change the determinant).
    """
    c = _CHAINS[name]()
    grid = np.linspace(0.0, 1000.0, 257)
    f_grid = tm.characteristic(c, grid)
    for k in (3, 64, 200, 256):
        alone = float(tm.characteristic(c, grid[k]))
        assert alone == pytest.approx(f_grid[k], rel=1e-12, abs=0.0)
    f4 = float(tm.characteristic(c, 4.0))
    for arr in ([4.0, 100.0], [4.0, 1000.0], [1e-3, 4.0, 1e5]):
        f = tm.characteristic(c, arr)
        assert f[arr.index(4.0)] == pytest.approx(f4, rel=1e-12, abs=0.0)
    edges = 2.0 ** np.arange(-3, 11)
    lo = tm.characteristic(c, edges * (1 - 1e-14))
    hi = tm.characteristic(c, edges * (1 + 1e-14))
    assert np.allclose(lo, hi, rtol=1e-9, atol=1e-10 * np.abs(f_grid).max())


@pytest.mark.parametrize("name", sorted(_CHAINS))
def test_characteristic_is_order_one_with_the_same_zeros(name):
    """O(1) over seven decades (measured: |log10 |f|| < 2.5 away from roots, for the
    grid 1e-2 .. 1e5 rad/s sampled off the roots), and the same sign changes as the count:
    between consecutive grid points the number of roots (count_below, exact) is odd exactly
    when f changes sign, for a grid of 0..1000 rad/s."""
    c = _CHAINS[name]()
    w = np.geomspace(1e-2, 1e5, 43)
    f = tm.characteristic(c, w)
    far = np.abs(np.asarray(tm.count_below(c, w * 1.02)) - tm.count_below(c, w / 1.02)) == 0
    assert np.all(np.isfinite(f))
    assert np.all(np.abs(np.log10(np.abs(f[far]))) < 2.5)
    g = np.linspace(0.5, 1000.0, 601)
    fg, cg = tm.characteristic(c, g), tm.count_below(c, g)
    assert np.array_equal(np.sign(fg[1:]) != np.sign(fg[:-1]), (np.diff(cg) % 2) == 1)


def test_characteristic_cantilever_closed_form_over_0_1000():
    """Cantilever (EI = rhoA = L = 1, lambda = sqrt(omega)): f = (1 + cos l cosh l) / cosh l
    exactly (det of the scaled shooting system = (1 + cos l cosh l) / 2, divided by the
    envelope cosh(l) / 2), 1e-11 absolute on 0..1000 rad/s (LU of the scaled system with
    O(1) entries, ~1e-13; measured 9.9e-14): a readable curve ~cos(lambda); the reviewer's
    values at omega = 4 (-13254 and -2.1e12 inside arrays) are gone."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    w = np.linspace(0.0, 1000.0, 2001)
    lam = np.sqrt(w)
    ref = (1 + np.cos(lam) * np.cosh(lam)) / np.cosh(lam)
    assert np.max(np.abs(tm.characteristic(c, w) - ref)) < 1e-11
    assert np.max(np.abs(tm.characteristic(c, w))) <= 2.0 + 1e-11
    assert float(tm.characteristic(c, [4.0, 100.0])[0]) == pytest.approx(ref[8], rel=1e-12)


def test_scan_rejects_bad_grid_and_option():
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    with pytest.raises(ParameterError, match="omega_grid must be a 1-D increasing"):
        tm.scan_sign_changes(c, [3.0, 2.0])
    from vibkit.errors import OptionError

    with pytest.raises(OptionError, match="function must be one of"):
        tm.scan_sign_changes(c, [1.0, 2.0], function="riccati")
    with pytest.raises(ModelError, match="Support"):
        tm.naive_determinant(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Support(),
                                       tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), 1.0)


def test_redundant_support_adds_nothing():
    """A Support at an already pinned end, or two Supports at one point, change nothing:
    clamped-pinned beta L = 3.9266023120, 7.0685827500 (roots of tan x = tanh x, mpmath) and
    the two-span pinned beam n pi / 3.9266 (symmetric / antisymmetric spans)."""
    b = lambda: tm.Beam(EI=1.0, rhoA=1.0, L=1.0)
    ref = [float(findroot(lambda x: tan(x) - sinh(x) / cosh(x), g)) for g in (3.9, 7.07)]
    m = tm.modes(tm.Chain([b(), tm.Support()], left="clamped", right="pinned"), n=2)
    assert np.allclose(np.sqrt(m.omega), ref, rtol=1e-12)
    one = tm.modes(tm.Chain([b(), tm.Support(), b()], left="pinned", right="pinned"), n=3)
    two = tm.modes(tm.Chain([b(), tm.Support(), tm.Support(), b()], left="pinned", right="pinned"), n=3)
    assert np.allclose(one.omega, two.omega, rtol=1e-13)
    assert np.allclose(np.sqrt(one.omega[[0, 2]]), [np.pi, 2 * np.pi], rtol=1e-12)
    _verified(two)


def test_non_uniform_100_element_chain_self_consistent():
    """Alternating rhoA (no merging possible): each of 25 roots is where the robust function
    changes sign (+-1e-12) and the count jumps (+-1e-6), and the shapes are orthogonal."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0 + 0.3 * (i % 2), L=0.01) for i in range(100)])
    m = tm.modes(c, n=25)
    lo = tm.characteristic(c, m.omega * (1 - 1e-12))
    hi = tm.characteristic(c, m.omega * (1 + 1e-12))
    assert np.all(np.sign(lo) * np.sign(hi) < 0)
    assert np.array_equal(tm.count_below(c, m.omega * (1 - 1e-6)), np.arange(25))
    assert np.array_equal(tm.count_below(c, m.omega * (1 + 1e-6)), np.arange(1, 26))
    assert m.orthogonality().error < 1e-11
    _verified(m)
