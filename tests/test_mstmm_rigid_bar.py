"""The lecture's rigid bar on two springs as an MSTMM chain, against the classic System.

Reference: ``vibkit.models.rigid_bar`` (Patel's MDOF lecture notes: a bar of mass m and pitch
inertia J about G on springs k1 at A (l1 before G) and k2 at B (l2 after G), dampers c1, c2),
whose M, K, C are written by hand from its Lagrangian and tested against it in
tests/test_models.py.  The MSTMM chain is GroundSpring(k1, c1) - RigidBody(m, J, L = l1 + l2,
a = l1) - GroundSpring(k2, c2), free at both ends; in a planar chain the springs act along Y
and the bar is free in X (one rigid mode, exactly 0).

Tolerances: frequencies and steady-state amplitudes of both methods are exact to rounding
(two 2 x 2 problems; measured: frequencies 4.4e-16, steady state 1.5e-15 relative; 1e-12 allowed); orthogonality of
the augmented eigenvectors 1e-12 as everywhere in the MSTMM tests.
"""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import models
from vibkit import mstmm as tm

BARS = [dict(), dict(m=2.0, J=0.3, l1=0.4, l2=0.9, k1=50.0, k2=80.0),
        dict(m=1e-3, J=2e-7, l1=0.01, l2=0.03, k1=3e3, k2=1e3)]


def _chain(p, kind="transverse", damped=False):
    m, J, l1, l2 = p.get("m", 1000.0), p.get("J", 810.0), p.get("l1", 1.0), p.get("l2", 1.5)
    k1, k2 = p.get("k1", 18.0e3), p.get("k2", 22.0e3)
    c1, c2 = (0.02 * k1, 0.03 * k2) if damped else (0.0, 0.0)
    comp = "Y" if kind == "planar" else None
    els = [tm.GroundSpring(k=k1, c=c1, component=comp), tm.RigidBody(m=m, J=J, L=l1 + l2, a=l1),
           tm.GroundSpring(k=k2, c=c2, component=comp)]
    return tm.Chain(els, left="free", right="free", kind=kind), (c1, c2)


@pytest.mark.parametrize("p", BARS)
@pytest.mark.parametrize("kind", ["transverse", "planar"])
def test_rigid_bar_frequencies_and_shapes_equal_the_system(p, kind):
    chain, _ = _chain(p, kind)
    ref = vk.modes(models.rigid_bar(**p, coordinates="end"))       # coordinates (y_A, theta)
    am = tm.modes(chain, omega_max=1.5 * ref.omega[-1])
    elastic = am.omega[~am.rigid]
    assert am.rigid.sum() == (1 if kind == "planar" else 0)           # the free X translation
    np.testing.assert_allclose(elastic, ref.omega, rtol=1e-12, atol=0)
    yi, ti = (1, 2) if kind == "planar" else (0, 1)
    def unit(v):                  # unit 2-norm, largest component positive (same coordinates)
        v = v / np.linalg.norm(v)
        return v * np.sign(v[np.argmax(np.abs(v))])

    for r in range(2):
        v = am[int(np.flatnonzero(~am.rigid)[r])]
        shape = v.points[1, [yi, ti]]                                  # (Y_A, Theta) of the bar
        # both are null vectors of 2 x 2 problems: equal to ~1e-15 (1e-10 allowed); the third
        # bar's first mode is a pure bounce (k1 l1 = k2 l2), Theta = 0 to rounding in both
        np.testing.assert_allclose(unit(shape), unit(ref.shapes[:, r]), rtol=0, atol=1e-10)
    assert am.orthogonality().error < 1e-12


@pytest.mark.parametrize("p", BARS[:2])
def test_damped_rigid_bar_steady_state_equals_the_system(p):
    chain, (c1, c2) = _chain(p, "transverse", damped=True)
    sysm = models.rigid_bar(**p, c1=c1, c2=c2, coordinates="end")
    w = vk.modes(models.rigid_bar(**p)).omega
    for Omega in (0.5 * w[0], w[0], 0.5 * (w[0] + w[1]), 2.0 * w[1]):
        # unit force along +y at B: point 2 of the chain, generalised forces (F, F (l1 + l2))
        l12 = p.get("l1", 1.0) + p.get("l2", 1.5)
        X = vk.harmonic_response(sysm, np.array([1.0, l12]), Omega)
        s = tm.steady_state(chain, Omega, loads=[tm.PointLoad(at=2, F=1.0)])
        got = np.array([s.Y[1], s.Theta[1]])
        np.testing.assert_allclose(got, X, rtol=1e-12, atol=1e-12 * np.abs(X).max())
