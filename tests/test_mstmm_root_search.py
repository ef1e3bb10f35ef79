"""The root search of ``tm.modes``: where the count is sampled and what is polished.

References: the closed form ``1 + cos x cosh x = 0`` (mpmath, 30 digits) for cantilevers, the
exact Wittrick-Williams count (``tm.count_below``) between consecutive returned frequencies
for chains without a closed form, and :func:`tm.characteristic` for the polished function.
"""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import cos, cosh, findroot, mp, pi

from vibkit import mstmm as tm
from vibkit.mstmm.dofs import redundant_supports
from vibkit.mstmm.roots import PhaseScale
from vibkit.mstmm.scaled_shooting import ScaledShooting


def _mixed(n=100):
    els = []
    for i in range(n):
        j = i % 4
        els.append(tm.Beam(EI=1.0, rhoA=1.0, L=0.04) if j in (0, 2) else
                   tm.LumpedMass(m=0.01, J=1e-5) if j == 1 else tm.RotationalSpring(k=50.0))
    return tm.Chain(els)


@pytest.mark.parametrize("chain", [
    tm.Chain([tm.Beam(EI=2.0, rhoA=3.0, L=1.5)]),                                    # A only
    tm.Chain([tm.Rod(EA=5.0, rhoA=2.0, L=0.7)]),                                      # B only
    tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=90.0, angle=0.4)], kind="planar"),  # both
    tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)]),                               # none
])
def test_phase_scale_inverse_is_exact_to_rounding(chain):
    """u(omega) = A sqrt(omega) + B omega and its inverse: omega -> u -> omega within 4 eps
    (a quadratic in sqrt(omega) solved without cancellation), monotone midpoints strictly
    inside their brackets."""
    sc = PhaseScale(chain)
    w = np.geomspace(1e-6, 1e6, 61)
    assert np.max(np.abs(sc.inverse(sc.forward(w)) / w - 1)) < 4 * np.finfo(float).eps
    a, b = w[:-1], w[1:]
    m = sc.midpoints(a, b)
    assert np.all((m > a) & (m < b))
    b2 = a * (1 + 1e-14)                                  # narrow: the omega midpoint
    assert np.all((sc.midpoints(a, b2) >= a) & (sc.midpoints(a, b2) <= b2))


@pytest.mark.parametrize("chain", [tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), _mixed(24),
                                   tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=50.0, angle=np.pi / 2),
                                             tm.Support(), tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=50.0)],
                                            kind="planar", left="pinned")])
def test_polished_function_is_the_characteristic_function(chain):
    """``log_characteristic`` gives the signs and magnitudes of ``tm.characteristic`` at the
    same design frequency (the public function picks its own cuts per octave; det A does not
    depend on the cuts, so both agree to the LU's rounding: measured 9e-14 in log|f|; 1e-9)."""
    w = np.linspace(0.3, 900.0, 41)
    sysm = ScaledShooting(chain, 1024.0, redundant_supports(chain))
    sg, lg = sysm.log_characteristic(w)
    f = tm.characteristic(chain, w)
    assert np.array_equal(sg, np.sign(f))
    assert np.max(np.abs(lg - np.log(np.abs(f)))) < 1e-9


def test_cantilever_100_modes_from_one_count_sample():
    """100 cantilever modes: every root at <= 1e-14 of the mpmath roots of 1 + cos x cosh x
    (polished to ~4 eps; measured max 4e-15), the count verified."""
    mp.dps = 30
    ref = np.array([float(findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi)) ** 2
                    for k in range(1, 101)])
    for chain in (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
                  tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100)):
        m = tm.modes(chain, n=100)
        assert np.max(np.abs(m.omega / ref - 1)) < 1e-14
        assert m.count_at_top == tm.count_below(chain, m.omega_top) >= 100


def test_mixed_chain_every_root_is_where_the_count_jumps():
    """A 100-element chain of beams, masses and rotational springs, 100 modes (clusters of
    frequencies 8e-4 apart among them): between consecutive returned frequencies the count
    rises by exactly one, and the characteristic function changes sign across each root at
    +-1e-12 (the roots are polished to ~1e-15; a root 1e-12 off would show no sign change)."""
    c = _mixed()
    m = tm.modes(c, n=100)
    w = m.omega
    assert np.all(np.diff(w) > 0)
    mids = np.concatenate([[0.5 * w[0]], 0.5 * (w[1:] + w[:-1]), [w[-1] * (1 + 1e-6)]])
    assert np.array_equal(tm.count_below(c, mids), np.arange(101))
    lo, hi = tm.characteristic(c, w * (1 - 1e-12)), tm.characteristic(c, w * (1 + 1e-12))
    assert np.all(np.sign(lo) * np.sign(hi) < 0)


# Frequency equations of a uniform beam (x = beta L) for the end pairs whose roots lie near
# every multiple of pi/4 that occurs (0, 1/4, 1/2, 3/4 pi offsets): where the count is sampled
# must never matter.  Written out by hand, independent of vibkit's transfer matrices.
_BEAM_EQUATIONS = {
    ("clamped", "free"): lambda x: cos(x) + 1 / cosh(x),            # 1 + cos cosh = 0
    ("clamped", "clamped"): lambda x: cos(x) - 1 / cosh(x),         # 1 - cos cosh = 0
    ("free", "free"): lambda x: cos(x) - 1 / cosh(x),
    ("pinned", "pinned"): lambda x: mp.sin(x),
    ("clamped", "pinned"): lambda x: mp.sin(x) - mp.tanh(x) * cos(x),   # tan x = tanh x
    ("pinned", "free"): lambda x: mp.sin(x) - mp.tanh(x) * cos(x),
    ("clamped", "sliding"): lambda x: mp.sin(x) + mp.tanh(x) * cos(x),  # tan x = -tanh x
    ("pinned", "sliding"): lambda x: cos(x),
}


def _beam_roots(ends, k):
    """The first k elastic roots x_j (mpmath, 30 digits): starting values from the asymptotic
    spacing pi, each refined by findroot and checked to be new."""
    mp.dps = 30
    f = _BEAM_EQUATIONS[ends]
    rigid = {("free", "free"): 2, ("pinned", "free"): 1}.get(ends, 0)
    start = {("clamped", "free"): 0.5, ("clamped", "clamped"): 1.5, ("free", "free"): 1.5,
             ("pinned", "pinned"): 1.0, ("clamped", "pinned"): 1.25, ("pinned", "free"): 1.25,
             ("clamped", "sliding"): 0.75, ("pinned", "sliding"): 0.5}[ends]
    xs = [findroot(f, (start + j) * pi) for j in range(k)]
    assert all(b - a > 1 for a, b in zip(xs, xs[1:]))
    return rigid, np.array([float(x) ** 2 for x in xs])


@pytest.mark.parametrize("ends", sorted(_BEAM_EQUATIONS))
def test_every_end_pair_gives_every_root(ends):
    """30 modes of one uniform beam (EI = rhoA = L = 1, omega = x^2) and of the same beam as
    4 equal members: every frequency within 1e-13 of the frequency equation's mpmath roots
    (polished to ~4 eps; the frequency is x^2, so twice the relative error of x), rigid modes
    where the ends allow them, and the count at the top equal to count_below there."""
    rigid, ref = _beam_roots(ends, 30)
    left, right = ends
    for chain in (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left=left, right=right),
                  tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.25)] * 4, left=left, right=right)):
        m = tm.modes(chain, n=30)
        assert int(m.rigid.sum()) == rigid and np.all(m.omega[:rigid] == 0)
        assert np.max(np.abs(m.omega[rigid:] / ref[:30 - rigid] - 1)) < 1e-13
        assert m.count_at_top == tm.count_below(chain, m.omega_top) >= 30
