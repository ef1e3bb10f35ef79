"""Point elements inside shooting steps (``ScaledShooting``: growth up to ``POINT_CAP``).

A point element whose scaled transfer matrix stays near the identity (growth
``log sqrt(1 + ||P - I||_F^2) <= POINT_CAP`` at the design frequency) shares a step with
the members beside it; a heavier or softer one, a support, and every point element of a
chain without members stays a step of its own.  Eliminating an interior station leaves the
determinant unchanged, so the characteristic function is the same function.

Reference: the same shooting system with every point element a step of its own (POINT_CAP
below every growth), the construction before the merge.  Tolerances:

* characteristic function: |f_merged - f_own| <= 1e-12 max(1, |f|) -- both are LU
  determinants of O(1) scaled blocks (relative accuracy ~1e-14 measured, module docstring of
  frequency_equation: "accurate near 1e-13"), 10x headroom;
* natural frequencies: 1e-13 relative (polished to a few 1e-15; measured spread <= 1e-15
  between BLAS thread settings);
* mode shapes at the points: 1e-9 of their largest entry (null vectors, accurate to ~eps
  times the condition of the shooting matrix, ~1e-12 here).

Class-level: random transverse chains (beams, masses, springs, hinges, ground springs, rigid
bodies, any ends) give frequencies and mode shapes that are augmented-orthogonal
(``tests/test_mstmm_augmented.py``); here a ground spring at a free end, the case where a
shared step would corrupt the free rigid motion the shapes are refined with.
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.mstmm import scaled_shooting as ssm
from vibkit.mstmm.dofs import redundant_supports
from vibkit.mstmm.mode_layout import ModeLayout
from vibkit.mstmm.mode_vectors import _states


def _mixed():
    b, m, h = tm.Beam(EI=1.0, rhoA=1.0, L=0.04), tm.LumpedMass(m=0.01, J=1e-5), tm.RotationalSpring(k=50.0)
    return tm.Chain([b if i % 4 in (0, 2) else m if i % 4 == 1 else h for i in range(40)])


def _heavy_and_soft():
    b = tm.Beam(EI=1.0, rhoA=1.0, L=0.25)
    return tm.Chain([b, tm.LumpedMass(m=50.0), b, tm.RotationalSpring(k=1e-3), b, tm.Spring(k=3.0), b,
                     tm.GroundSpring(k=0.5), b])


def _supported():
    b = tm.Beam(EI=2.0, rhoA=1.0, L=0.5)
    return tm.Chain([b, tm.LumpedMass(m=0.05), b, tm.Support(), b, tm.RotationalSpring(k=80.0), b],
                    left="pinned", right="free")


def _planar():
    beam = dict(EI=2.0, rhoA=1.0, EA=400.0)
    return tm.Chain([tm.Beam(L=0.5, angle=np.pi / 2, **beam), tm.LumpedMass(m=0.02, J=1e-4),
                     tm.Beam(L=0.5, angle=np.pi / 2, **beam), tm.RotationalSpring(k=60.0),
                     tm.Beam(L=1.0, **beam)], kind="planar", left="clamped", right="free")


def _free_free():
    b = tm.Beam(EI=1.0, rhoA=1.0, L=0.3)
    return tm.Chain([b, tm.LumpedMass(m=0.02), b, tm.RotationalSpring(k=40.0), b], left="free", right="free")


def _unequal():
    return tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.2, J=0.01),
                     tm.Beam(EI=2.0, rhoA=1.0, L=0.5), tm.RotationalSpring(k=30.0),
                     tm.Beam(EI=0.5, rhoA=2.0, L=0.4)], left="pinned", right="pinned")


CHAINS = {"unequal members": (_unequal, 8), "mixed": (_mixed, 12), "heavy and soft": (_heavy_and_soft, 8), "supported": (_supported, 8),
          "planar": (_planar, 8), "free-free": (_free_free, 8)}


def _own_steps(monkeypatch, chain, omega):
    with monkeypatch.context() as mp:
        mp.setattr(ssm, "POINT_CAP", -1.0)
        return ssm.ScaledShooting(chain, omega, redundant_supports(chain) if chain.supports else {})


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_merged_steps_give_the_same_function_roots_and_shapes(name, monkeypatch):
    build, n = CHAINS[name]
    chain = build()
    m = tm.modes(chain, n=n)
    merged = m.layout.system
    own = _own_steps(monkeypatch, chain, m.omega_top)
    n_points = sum(1 for e in chain.elements if not e.is_member)
    assert len(own.steps) >= len(merged.steps)
    assert sum(len(st) for st in own.steps) == sum(len(st) for st in merged.steps)
    w = np.linspace(0.01, 1.0, 41) * m.omega_top
    f = [s * np.exp(l) for s, l in (sysm.log_characteristic(w) for sysm in (merged, own))]
    assert np.max(np.abs(f[0] - f[1]) / np.maximum(1.0, np.abs(f[1]))) <= 1e-12
    # the roots of the own-step function (each a sign change across omega (1 -+ 1e-13))
    el = m.omega[~m.rigid]
    for sysm in (merged, own):
        s_lo, _ = sysm.log_characteristic(el * (1 - 1e-13))
        s_hi, _ = sysm.log_characteristic(el * (1 + 1e-13))
        assert np.all(s_lo * s_hi < 0)
    # shapes: null vectors of either system, propagated to the connection points, agree
    for k in np.flatnonzero(~m.rigid)[:3]:
        w_k = np.array([m.omega[k]])
        pts = [_states(ModeLayout(sysm), w_k, sysm.null_states(float(w_k[0]))[None, 0])[0][0]
               for sysm in (merged, own)]
        a, b = (p / p.flat[np.argmax(np.abs(p))] for p in pts)
        assert np.max(np.abs(a - b)) <= 1e-9
    assert n_points == 0 or len(merged.steps) <= len(own.steps)


def test_which_point_elements_share_a_step():
    """Light mass and stiff hinge beside short beams share steps; a 50 kg mass and a
    1e-3 N m/rad hinge beside 0.25 m beams (growth far above POINT_CAP), supports and ground
    springs (whatever their stiffness) do not;
    a chain without members keeps every element on its own."""
    def alone(chain, omega):
        sysm = ssm.ScaledShooting(chain, omega, redundant_supports(chain) if chain.supports else {})
        single = {st[0][0] for st in sysm.steps if len(st) == 1}
        return {j for j, e in enumerate(chain.elements) if not e.is_member and j in single}, sysm

    lone, sysm = alone(_mixed(), 800.0)
    assert lone == set() and len(sysm.steps) < 40 // 2
    lone, _ = alone(_heavy_and_soft(), 400.0)
    assert {1, 3, 7} <= lone                                 # 7: a ground spring
    lone, _ = alone(_supported(), 400.0)
    assert 3 in lone
    lumped = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    lone, sysm = alone(lumped, 10.0)
    assert lone == {0, 1, 2, 3} and len(sysm.steps) == 4


@pytest.mark.parametrize("left, right", [("free", "pinned"), ("free", "free"), ("pinned", "free")])
def test_ground_spring_at_a_free_end_keeps_orthogonal_shapes(left, right):
    """A ground spring beside a beam whose end is free: the motion it alone holds is refined
    with the shapes; orthogonality and Rayleigh check < 1e-10 (as in test_mstmm_augmented)."""
    c = tm.Chain([tm.GroundSpring(k=10.0), tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left=left, right=right)
    m = tm.modes(c, n=6)
    o = m.orthogonality()
    assert o.error < 1e-10 and o.rayleigh_error < 1e-10


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_characteristic_stays_continuous_where_the_grouping_changes(name):
    """``tm.characteristic`` cuts and groups at the design frequency 2^ceil(log2 omega), so
    the grouping (which point elements share steps) changes at every octave; the end
    stations' scales do not, so both sides of each octave edge agree (1e-9 relative, as
    tests/test_mstmm_eigen.py::test_characteristic_is_a_function_of_omega_alone; measured
    <= 2e-12)."""
    c = CHAINS[name][0]()
    edges = 2.0 ** np.arange(-2, 14)
    lo = tm.characteristic(c, edges * (1 - 1e-14))
    hi = tm.characteristic(c, edges * (1 + 1e-14))
    scale = np.abs(tm.characteristic(c, np.linspace(0.0, edges[-1], 200))).max()
    assert np.allclose(lo, hi, rtol=1e-9, atol=1e-10 * scale)
