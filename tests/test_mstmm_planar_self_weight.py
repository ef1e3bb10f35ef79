"""Own weight of planar chains (``tm.self_weight`` on a planar chain) in static response.

References, independent of vibkit's MSTMM: the decomposition of gravity into member axes
written out by hand; a clamped inclined cantilever under its own weight in closed form
(axial shortening q_u L^2 / (2 EA), deflection q_v L^4 / (8 EI), rotation q_v L^3 / (6 EI)
with q_u = -rhoA g sin a, q_v = -rhoA g cos a); the frame finite elements of
``vibkit.fem.from_chain`` with consistent loads (nodally exact for uniform loads); the
equilibrium of the whole structure (the clamp carries the total weight and its moment about
the base, every weight at its centre of mass); and the transverse chain, which a planar chain
along x must reproduce.  Tolerances: 1e-12 of the response's scale (double-precision solves of
well-conditioned systems of a few dozen unknowns), 1e-13 of the load scale for equilibrium.
"""

import numpy as np
import pytest

from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError

EI, EA, RHOA, G = 2.0, 400.0, 1.5, 9.81


def _frame():
    """Column up, a rigid body (corner bracket), an inclined arm and a lamp at its tip."""
    col = tm.Beam(EI=EI, rhoA=RHOA, L=1.2, EA=EA, angle=np.pi / 2)
    body = tm.RigidBody(m=0.8, J=0.02, out=(0.1, 0.05), cm=(0.06, 0.02))
    arm = tm.Beam(EI=EI, rhoA=RHOA, L=0.7, EA=EA, angle=np.radians(25.0))
    lamp = tm.LumpedMass(m=2.0, J=0.01)
    return tm.Chain([col, body, arm, lamp], left="clamped", right="free", kind="planar")


def test_planar_self_weight_lists_member_components_and_point_weights():
    c = _frame()
    loads = tm.self_weight(c, g=G)
    a = np.radians(25.0)
    w = RHOA * G
    assert loads[0] == tm.UniformLoad(element=0, q=-w, direction="axial")   # vertical column
    assert loads[1] == tm.PointLoad(at=1, F=(0.0, -0.8 * G), M=-0.8 * G * 0.06)
    assert loads[2] == tm.UniformLoad(element=2, q=-w * np.sin(a), direction="axial")
    assert loads[3] == tm.UniformLoad(element=2, q=-w * np.cos(a), direction="transverse")
    assert loads[4] == tm.PointLoad(at=3, F=(0.0, -2.0 * G), M=0.0)
    assert len(loads) == 5


@pytest.mark.parametrize("angle", [0.4, np.pi / 2, 2.3, -0.7])
def test_inclined_cantilever_under_own_weight_matches_closed_form(angle):
    L = 0.9
    c = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=L, EA=EA, angle=angle)], kind="planar")
    s = tm.static_response(c, loads=tm.self_weight(c, g=G))
    qu, qv = -RHOA * G * np.sin(angle), -RHOA * G * np.cos(angle)
    du, dv = qu * L**2 / (2 * EA), qv * L**4 / (8 * EI)
    cs, sn = np.cos(angle), np.sin(angle)
    tip = np.array([cs * du - sn * dv, sn * du + cs * dv, qv * L**3 / (6 * EI)])
    np.testing.assert_allclose(s.states[-1, :3], tip, rtol=0, atol=1e-12 * np.abs(tip).max())


def test_frame_under_own_weight_matches_fem_and_balances_the_weight():
    c = _frame()
    loads = tm.self_weight(c, g=G)
    s = tm.static_response(c, loads=loads)
    mdl = fem.from_chain(c, elements_per_member=3)
    u = mdl.point_displacements(mdl.static(loads))
    np.testing.assert_allclose(s.states[:, :3], u, rtol=0, atol=1e-12 * np.abs(u).max())
    # the clamp carries the total weight and its moment about the base (weights at their
    # centres of mass: mid-member, the body's cm, the lamp's point)
    xy = c.point_positions()
    a = np.radians(25.0)
    weights = [(RHOA * 1.2 * G, xy[0] + [0.0, 0.6]),
               (0.8 * G, xy[1] + [0.06, 0.02]),
               (RHOA * 0.7 * G, xy[2] + 0.35 * np.array([np.cos(a), np.sin(a)])),
               (2.0 * G, xy[3])]
    total = sum(w for w, _ in weights)
    moment = sum(-w * p[0] for w, p in weights)          # z moment of (0, -w) at p about 0
    (r,) = s.reactions
    np.testing.assert_allclose(r.force, [0.0, total], rtol=0, atol=1e-13 * total)
    assert abs(r.moment + moment) < 1e-13 * total


def test_planar_chain_along_x_under_own_weight_is_the_transverse_chain():
    beam = dict(EI=EI, rhoA=RHOA, L=0.5)
    els = [tm.Beam(**beam), tm.LumpedMass(m=1.5, J=0.1), tm.Beam(**beam),
           tm.RigidBody(m=0.7, J=0.05, L=0.2, a=0.08)]
    flat = tm.Chain(els, left="clamped", right="free")
    planar = tm.Chain([tm.Beam(**beam, EA=EA) if isinstance(e, tm.Beam) else e for e in els],
                      left="clamped", right="free", kind="planar")
    s_t = tm.static_response(flat, loads=tm.self_weight(flat, g=G))
    s_p = tm.static_response(planar, loads=tm.self_weight(planar, g=G))
    scale = np.abs(s_t.Y).max()
    np.testing.assert_allclose(s_p.states[:, 1], s_t.Y, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(s_p.states[:, 2], s_t.Theta, rtol=0, atol=1e-12 * np.abs(s_t.Theta).max())
    assert np.abs(s_p.states[:, 0]).max() <= 1e-12 * scale            # no axial load, no X


def test_self_weight_refuses_chains_whose_axis_has_no_down():
    shaft = tm.Chain([tm.Shaft(GJ=1.0, rhoJ=1.0, L=1.0)], kind="torsional")
    with pytest.raises(ModelError, match="transverse or planar chain"):
        tm.self_weight(shaft)
