"""Statics of transverse chains with rigid bodies under their own weight (``tm.self_weight``)
and the four-panel field plot (``plot_static_fields``).

References: (1) a cantilever carrying a rigid body at its tip, by superposition of the
closed forms ``Y = F L^3/3EI + C L^2/2EI``, ``Theta = F L^2/2EI + C L/EI`` (tip force F, ccw
moment C) plus the beam's own weight ``q L^4/8EI``, ``q L^3/6EI``, the body's far end at
``Y + l Theta``; (2) a statically determinate barrel (two supports, free overhangs, breech and
muzzle bodies): reactions by moment balance about one support, and the bending moment and
shear at every interior section as the sums over the loads right of it (each load piece as
its resultant at its centroid, the bodies' weights at their centres of mass), independent of
the transfer matrices; (3) Hermite finite elements (``vibkit.fem``, bodies as rigid ties,
loads from ``self_weight``), nodally exact in statics.

Tolerances: every comparison is a static solve in double precision of a well-conditioned
chain (EI ratios up to 16, lengths of order 1): rounding of order 1e-15 relative (measured
below 1e-14 for MSTMM against every reference, both OPENBLAS_NUM_THREADS=1 and the default);
1e-10 relative to the largest value of the field leaves >= 1e4 headroom.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import ModelError, NotFiniteError, OptionError, ParameterError
from vibkit.plotting import plot_static_fields
from vibkit.plotting_mstmm import MIL_PER_RAD

G = 9.81
TOL = 1e-10


@settings(max_examples=25, deadline=None)
@given(m=st.floats(1.0, 500.0), frac=st.floats(0.0, 1.0), l_body=st.floats(0.05, 1.0),
       EI=st.floats(1e3, 1e8), L=st.floats(0.3, 3.0), rhoA=st.floats(1.0, 400.0))
def test_cantilever_with_a_rigid_tip_body_matches_superposition(m, frac, l_body, EI, L, rhoA):
    a = frac * l_body                                  # centre of mass anywhere on the body
    c = tm.Chain([tm.Beam(EI=EI, rhoA=rhoA, L=L), tm.RigidBody(m=m, J=0.1 * m, L=l_body, a=a)])
    s = tm.static_response(c, loads=tm.self_weight(c, g=G))
    F, C, q = -m * G, -m * G * a, -rhoA * G            # C: ccw moment of the weight about the tip
    Y = F * L**3 / (3 * EI) + C * L**2 / (2 * EI) + q * L**4 / (8 * EI)
    T = F * L**2 / (2 * EI) + C * L / EI + q * L**3 / (6 * EI)
    assert abs(s.Y[1] - Y) < TOL * abs(Y) and abs(s.Theta[1] - T) < TOL * abs(T)
    assert abs(s.Y[2] - (Y + l_body * T)) < TOL * (abs(Y) + l_body * abs(T))
    # root reactions: the whole weight, and its moment about the root (ccw on the structure)
    (root,) = s.reactions
    W = m * G + rhoA * L * G
    assert abs(root.force - W) < TOL * W
    arm = m * G * (L + a) + rhoA * G * L**2 / 2
    assert abs(root.moment - arm) < TOL * arm


def _barrel(breech_a=0.25, muzzle_a=0.15):
    segments = [(7.75e7, 407.0, 1.5), (1.82e7, 150.0, 1.5), (4.87e6, 51.6, 1.0)]
    b1, b2, b3 = (tm.Beam(EI=EI, rhoA=rA, L=Ls) for EI, rA, Ls in segments)
    breech = tm.RigidBody(m=350.0, J=12.0, L=0.6, a=breech_a)
    muzzle = tm.RigidBody(m=45.0, J=0.4, L=0.3, a=muzzle_a)
    return tm.Chain([breech, tm.Support(), b1, tm.Support(), b2, b3, muzzle], left="free", right="free")


def _pieces(chain):
    """(x_start, x_end, +y force per length) of the members and (x, +y force) of the bodies,
    read from the elements (masses and centres of mass), not from the loads."""
    x = chain.point_positions()
    dist, point = [], []
    for j, e in enumerate(chain.elements):
        if e.is_member:
            dist.append((x[j], x[j + 1], -e.rhoA * G))
        elif isinstance(e, tm.RigidBody):
            point.append((x[j] + e.a, -e.m * G))
    return dist, point


def _right_of(xs, dist, point):
    """Bending moment M = sum F (x_F - x) and shear Q = -sum F of the loads right of x."""
    M, Q = np.zeros_like(xs), np.zeros_like(xs)
    for a, b, q in dist:
        lo = np.clip(xs, a, b)
        M += q * (b - lo) * ((b + lo) / 2 - xs)
        Q -= q * (b - lo)
    for xf, F in point:
        right = xf > xs
        M += np.where(right, F * (xf - xs), 0.0)
        Q -= np.where(right, F, 0.0)
    return M, Q


@pytest.mark.parametrize("breech_a, muzzle_a", [(0.25, 0.15), (0.0, 0.3), (0.6, 0.0), (0.45, 0.1)])
def test_determinate_barrel_with_bodies_matches_equilibrium(breech_a, muzzle_a):
    c = _barrel(breech_a, muzzle_a)
    s = tm.static_response(c, loads=tm.self_weight(c, g=G))
    dist, point = _pieces(c)
    xA, xB = 0.6, 2.1
    total = sum((b - a) * -q for a, b, q in dist) + sum(-F for _, F in point)
    moment_A = sum((b - a) * -q * ((a + b) / 2 - xA) for a, b, q in dist) + sum(-F * (xf - xA) for xf, F in point)
    RB = moment_A / (xB - xA)
    RA = total - RB
    (rA, rB) = s.reactions
    assert abs(rA.force - RA) < TOL * total and abs(rB.force - RB) < TOL * total
    assert abs(rA.force + rB.force - total) < TOL * total
    # the reactions push up at the supports: point forces +R in the free-body sums
    point_all = point + [(xA, RA), (xB, RB)]
    scale_M = scale_Q = 0.0
    devs = []
    for j, e in enumerate(c.elements):
        if e.is_member:
            loc = np.linspace(0.0, e.L, 23)[1:-1]                  # interior sections
            xs = c.point_positions()[j] + loc
            Y, T, M, Q = s.at(j, loc)
            Mr, Qr = _right_of(xs, dist, point_all)
            devs.append((np.abs(M - Mr).max(), np.abs(Q - Qr).max()))
            scale_M, scale_Q = max(scale_M, np.abs(Mr).max()), max(scale_Q, np.abs(Qr).max())
    assert max(d[0] for d in devs) < TOL * scale_M and max(d[1] for d in devs) < TOL * scale_Q
    # shear jump across each support = its reaction; moment of the muzzle end zero (free),
    # and at the body's input the weight's moment about it (-m g (l - a) is carried by the body)
    for i, R in ((1, RA), (3, RB)):
        assert abs((s.Q[i + 1] - s.Q[i]) - R) < TOL * total
    muzzle = c.elements[-1]
    assert abs(s.at(5, np.array([1.0]))[2, 0] - (-muzzle.m * G * muzzle.a)) < TOL * scale_M
    assert s.M[-1] == 0.0 or abs(s.M[-1]) < TOL * scale_M
    assert abs(s.Q[-1]) < TOL * scale_Q


def test_barrel_deflection_and_rotation_match_fem():
    c = _barrel()
    loads = tm.self_weight(c, g=G)
    s = tm.static_response(c, loads=loads)
    md = fem.from_chain(c, elements_per_member=2)
    P = md.point_displacements(md.static(loads))
    assert np.abs(P[:, 0] - s.Y).max() < TOL * np.abs(s.Y).max()
    assert np.abs(P[:, 1] - s.Theta).max() < TOL * np.abs(s.Theta).max()
    assert s.Y[1] == 0.0 and s.Y[3] == 0.0 and s.Y[-1] < 0


def test_self_weight_lists_every_mass_and_refuses_chains_without_a_down():
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=2.0, L=1.0), tm.LumpedMass(m=3.0, J=0.5), tm.Spring(k=10.0),
                  tm.RigidBody(m=4.0, J=0.2, L=0.5, a=0.2), tm.GroundSpring(k=5.0)])
    loads = tm.self_weight(c, g=2.0)
    assert loads == (tm.UniformLoad(element=0, q=-4.0), tm.PointLoad(at=1, F=-6.0, M=0.0),
                     tm.PointLoad(at=3, F=-8.0, M=-8.0 * 0.2))
    with pytest.raises(ParameterError, match="g must be"):
        tm.self_weight(c, g=0.0)
    with pytest.raises(NotFiniteError, match="g must be finite"):
        tm.self_weight(c, g=float("nan"))
    rod = tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)], kind="longitudinal")
    with pytest.raises(ModelError, match="transverse or planar chain"):
        tm.self_weight(rod)
    with pytest.raises(ModelError):
        tm.self_weight("not a chain")


def test_plot_static_fields_values_units_and_bodies():
    import matplotlib.pyplot as plt

    c = _barrel()
    s = tm.static_response(c, loads=tm.self_weight(c, g=G))
    p = plot_static_fields(s)
    try:
        assert len(p.axes) == 4 and p.values.shape == (4, p.x.size)
        inside = (p.x > 0.0) & (p.x < 0.6)                         # the breech body's span
        assert not inside.any() or np.all(np.isnan(p.values[2:, inside]))
        body = np.isnan(p.values[2])
        assert body.sum() == 4                                      # two ends of each body
        # members: values are the states in mm, mil (6400 per turn), kN m, kN
        loc = np.linspace(0.0, 1.5, 41)
        Y, T, M, Q = s.at(2, loc)
        k = np.flatnonzero(np.isclose(p.x, 0.6 + loc[5]))[0]
        assert np.allclose(p.values[:, k], [Y[5] * 1e3, T[5] * 6400 / (2 * np.pi), M[5] / 1e3, Q[5] / 1e3],
                           rtol=1e-14, atol=0)
        assert MIL_PER_RAD == 6400 / (2 * np.pi)
        assert p.axes[1].get_ylabel() == "rotation\nΘ [mil]"
    finally:
        plt.close(p.axes[0].figure)
    si = plot_static_fields(s, units="SI")
    try:
        assert np.nanmax(np.abs(si.values[3])) == pytest.approx(np.nanmax(np.abs(p.values[3])) * 1e3, rel=1e-14)
    finally:
        plt.close(si.axes[0].figure)
    # supports drawn: the two Support elements; of the ends only those that hold Y
    for chain, lines in ((c, [0.6, 2.1]),
                         (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="clamped", right="sliding"), [0.0]),
                         (tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="pinned", right="pinned"), [0.0, 1.0])):
        q = plot_static_fields(tm.static_response(chain, loads=tm.self_weight(chain)))
        try:
            drawn = sorted({float(ln.get_xdata()[0]) for ln in q.axes[0].get_lines() if ln.get_linestyle() == ":"})
            assert drawn == lines
        finally:
            plt.close(q.axes[0].figure)
    with pytest.raises(OptionError, match="units"):
        plot_static_fields(s, units="imperial")
    with pytest.raises(ParameterError, match="static StateResponse"):
        plot_static_fields(tm.steady_state(c, 1.0, loads=tm.self_weight(c)))
    fig, ax = plt.subplots()
    try:
        with pytest.raises(ParameterError, match="4 matplotlib Axes"):
            plot_static_fields(s, axes=[ax])
    finally:
        plt.close(fig)
    rod = tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)], kind="longitudinal")
    with pytest.raises(ParameterError, match="transverse"):
        plot_static_fields(tm.static_response(rod, loads=[tm.PointLoad(at=1, F=1.0)]))
