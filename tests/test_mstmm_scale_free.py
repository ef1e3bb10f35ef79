"""The MSTMM eigen solver is scale-free: the same chain in other units gives the same modes.

Dimensional analysis is the reference: expressing lengths, masses and times in units 10^-p m,
10^-q kg, 10^-t s multiplies every parameter by its dimension (EI [kg m^3 s^-2] by
10^(q + 3p - 2t), rhoA [kg/m] by 10^(q - p), a spring [kg s^-2] by 10^(q - 2t) or, per
radian, 10^(q + 2p - 2t), ...) and every angular frequency by 10^-t; beta L, the rigid-body
count and the multiplicities do not change.  Measured over 96 random unit systems (p, q, t in
-30 .. 30) and the eight chains below: frequencies agree to <= 2.7e-15 relative (bound 1e-12:
roots are polished to ~18 eps and the powers of ten perturb each input by ~1 eps), the
orthogonality error stays <= 4.7e-11 (bound 1e-9: the closest pair, 2.6e-3 apart in "rods
support", has null vectors accurate to (root error) / gap).
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError
from vibkit.mstmm.eigen import MAX_MODES


def _scaled_element(e, kind, Lf, Mf, Tf):
    """Element ``e`` expressed in units where 1 m, 1 kg, 1 s read Lf, Mf, Tf."""
    F = Mf * Lf / Tf**2                           # a force
    if isinstance(e, tm.Beam):
        return tm.Beam(EI=e.EI * F * Lf**2, rhoA=e.rhoA * Mf / Lf, L=e.L * Lf)
    if isinstance(e, tm.Rod):
        return tm.Rod(EA=e.EA * F, rhoA=e.rhoA * Mf / Lf, L=e.L * Lf)
    if isinstance(e, tm.Shaft):
        return tm.Shaft(GJ=e.GJ * F * Lf**2, rhoJ=e.rhoJ * Mf * Lf, L=e.L * Lf)
    if isinstance(e, tm.LumpedMass):
        return tm.LumpedMass(m=e.m * Mf, J=e.J * Mf * Lf**2)
    if isinstance(e, tm.Disk):
        return tm.Disk(J=e.J * Mf * Lf**2)
    if isinstance(e, tm.RigidBody):
        return tm.RigidBody(m=e.m * Mf, J=e.J * Mf * Lf**2, L=e.L * Lf, a=e.a * Lf)
    if isinstance(e, tm.Support):
        return tm.Support()
    per_radian = kind == "torsional" or isinstance(e, tm.RotationalSpring)
    k = F * Lf if per_radian else F / Lf          # N m / rad or N / m
    return type(e)(k=e.k * k, c=e.c * k * Tf)


def scaled(chain, p, q, t):
    Lf, Mf, Tf = 10.0**p, 10.0**q, 10.0**t
    return tm.Chain([_scaled_element(e, chain.kind, Lf, Mf, Tf) for e in chain.elements],
                    left=chain.left, right=chain.right, kind=chain.kind)


def B(EI=1.0, rhoA=1.0, L=1.0):
    return tm.Beam(EI=EI, rhoA=rhoA, L=L)


CHAINS = {
    "cantilever with tip mass": (lambda: tm.Chain([B(2.0, 1.5, 0.8), tm.LumpedMass(m=0.7, J=0.05)]), 5),
    "soft ground springs, free-free": (
        lambda: tm.Chain([tm.GroundSpring(k=1e-8), B(), tm.GroundSpring(k=3e-8)], left="free", right="free"), 5),
    "mixed, pinned-free": (
        lambda: tm.Chain([B(3.0, 1.2, 0.7), tm.RigidBody(m=0.6, J=0.02, L=0.3, a=0.1), tm.RotationalSpring(k=15.0),
                          B(2.0, 0.9, 1.1), tm.LumpedMass(m=0.3), tm.Spring(k=200.0), tm.GroundSpring(k=40.0)],
                         left="pinned", right="free"), 6),
    "floating spans": (
        lambda: tm.Chain([B(), tm.Spring(k=1.0), B(1.0, 1.0, 0.7), tm.RotationalSpring(k=2.0), B(1.0, 2.0, 1.3)],
                         left="free", right="free"), 6),
    "stiff joint and soft spring": (
        lambda: tm.Chain([B(1.0, 1.0, 0.5), tm.RotationalSpring(k=1e9), B(1.0, 1.0, 0.5), tm.Spring(k=1e-6),
                          tm.LumpedMass(m=0.2)]), 5),
    "rods support": (
        lambda: tm.Chain([tm.Rod(EA=4.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5), tm.Support(),
                          tm.Rod(EA=2.0, rhoA=1.5, L=0.6), tm.Spring(k=3.0), tm.LumpedMass(m=0.4)], left="free"), 5),
    "shafts and disks, free-free": (
        lambda: tm.Chain([tm.Disk(J=2.0), tm.Shaft(GJ=1.0, rhoJ=0.1, L=0.5), tm.Disk(J=1.0), tm.Spring(k=2.0),
                          tm.Disk(J=3.0)], left="free", right="free"), 5),
    "lumped transverse": (
        lambda: tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0, J=0.2), tm.RotationalSpring(k=3.0),
                          tm.LumpedMass(m=2.0, J=0.1), tm.GroundSpring(k=1.0)], kind="transverse"), None),
}
_REFERENCE = {}


def _modes(chain, n):
    return tm.modes(chain, n=n) if n else tm.modes(chain)


@settings(max_examples=96, deadline=None)
@given(st.sampled_from(sorted(CHAINS)), st.integers(-30, 30), st.integers(-30, 30), st.integers(-30, 30))
def test_frequencies_transform_as_dimensional_analysis_says(name, p, q, t):
    """omega(in new units) = omega * 10^-t to 1e-12; rigid flags and multiplicities equal;
    modes orthogonal to 1e-9 (bounds: module docstring)."""
    make, n = CHAINS[name]
    if name not in _REFERENCE:
        _REFERENCE[name] = _modes(make(), n)
    ref = _REFERENCE[name]
    m = _modes(scaled(make(), p, q, t), n)
    assert m.rigid.tolist() == ref.rigid.tolist()
    assert m.multiplicity.tolist() == ref.multiplicity.tolist()
    el = ~ref.rigid
    assert np.allclose(m.omega[el] * 10.0**t, ref.omega[el], rtol=1e-12, atol=0)
    assert np.all(m.omega[~el] == 0.0)
    assert m.orthogonality().error < 1e-9


@pytest.mark.parametrize("p", [-60, -30, -10, 0, 10, 30, 60])
def test_cantilever_beta_l_in_any_length_unit(p):
    """A unit cantilever with its length in 10^-p m (EI, rhoA scaled consistently): beta_n L =
    1.875104068711961, 4.694091132974175 at every p, 1e-13 (measured <= 4e-16).  The same
    frequencies in rad/s (omega = (beta L)^2 sqrt(EI / (rhoA L^4)) does not depend on p)."""
    L = 10.0**p
    c = tm.Chain([B(EI=L**3, rhoA=1.0 / L, L=L)])
    m = tm.modes(c, n=2)
    assert np.allclose(np.sqrt(m.omega), [1.875104068711961, 4.694091132974175], rtol=1e-13)


@pytest.mark.parametrize("L", [1e-3, 1e-6, 1e-20, 1e-35])
def test_stiff_short_beams_far_above_1e12_rad_s(L):
    """A cantilever with EI = rhoA = 1 and length L has omega_1 = 1.8751^2 / L^2 (up to 3.5e70
    rad/s here; before, anything above ~4e12 rad/s was 'only 0 modes'): beta_1 L = 1.8751...
    to 1e-13 (measured <= 4e-16)."""
    m = tm.modes(tm.Chain([B(L=L)]), n=3)
    assert np.allclose(np.sqrt(m.omega) * L, [1.875104068711961, 4.694091132974175, 7.854757438237613],
                       rtol=1e-13)


def test_frequencies_beyond_double_precision_are_a_clear_error():
    """A cantilever of length 1e-120 (EI = rhoA = 1): EI / L^3 = 1e360 and omega ~ 1e240 have
    no double-precision representation; the answer is a ModelError saying so (before: 'one
    rigid mode').  count_below refuses frequencies whose dynamic stiffness overflows, and
    those above 2^40 / (beta l per rad/s), where the count would no longer be exact."""
    with pytest.raises(ModelError, match="outside the range double precision"):
        tm.modes(tm.Chain([B(L=1e-120)]), n=2)
    with pytest.raises(ModelError, match="natural frequencies are computed between"):
        tm.modes(tm.Chain([B(L=1e-80)]), n=2)          # omega_1 ~ 1e160: omega^2 overflows
    beam = tm.Chain([B()])
    with pytest.raises(ParameterError, match="omega = 1e\\+200 rad/s is too large"):
        tm.count_below(beam, 1e200)
    with pytest.raises(ParameterError, match="beta\\*l .* above"):
        tm.count_below(beam, 1e25)
    assert tm.count_below(beam, 1e24) == 318309886184     # floor(1e12 / pi) modes, exactly


def test_too_many_modes_are_refused_before_any_work():
    """n = 10^9 for a beam: a ParameterError naming MAX_MODES and the reason (work ~ n^2; a beam
    has infinitely many modes) within a second; omega_max above more than MAX_MODES roots
    likewise.  A lumped chain really has one mode per degree of freedom with mass."""
    beam = tm.Chain([B()])
    t0 = time.perf_counter()
    with pytest.raises(ParameterError, match=f"n=1000000000 is more than MAX_MODES={MAX_MODES}.*infinitely many"):
        tm.modes(beam, n=10**9)
    with pytest.raises(ParameterError, match=f"more than MAX_MODES={MAX_MODES}"):
        tm.modes(beam, omega_max=1e12)
    assert time.perf_counter() - t0 < 1.0
    with pytest.raises(ParameterError, match="has only 2 modes \\(one per degree of freedom with mass\\)"):
        tm.modes(tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=1.0)]), n=3)
