"""vibkit.plotting.plot_planar_shape: the drawn coordinates are the planar deflection's data.

References: the artists must hold the numbers of ``deflection_line`` / ``PlanarDeflection``
bit for bit (they are copied, ``deformed(scale)`` computed once), so most comparisons are
exact; independent of the sampling, the deformed connection points must equal the point
positions plus ``scale`` times the displacements ``X, Y`` of the states (``v.points``,
``s.X``), and the auto scale must draw the largest displacement as the stated fraction of the
bounding-box diagonal (rtol 1e-14: one product and one quotient of doubles).
"""

import numpy as np
import pytest

import matplotlib.pyplot as plt

from vibkit import mstmm as tm
from vibkit import plotting as vp
from vibkit.errors import NotFiniteError, ParameterError


def _body_and_beam():
    """A rigid body with an offset centre of mass on X, Y, Theta ground springs, carrying a
    beam at 40 degrees (the system of notebook 13)."""
    return tm.Chain([tm.GroundSpring(k=800.0, component="X"), tm.GroundSpring(k=1000.0, component="Y"),
                     tm.GroundSpring(k=50.0, component="Theta"),
                     tm.RigidBody(m=2.0, J=0.15, out=(0.5, 0.1), cm=(0.3, -0.05)),
                     tm.Beam(EI=4.0, rhoA=1.2, L=1.0, EA=900.0, angle=np.deg2rad(40.0))],
                    left="free", right="free", kind="planar")


@pytest.fixture(scope="module")
def body_modes():
    return tm.modes(_body_and_beam(), n=4)


def test_drawn_coordinates_are_the_deflection_data(body_modes):
    fig, ax = plt.subplots()
    for k, v in enumerate(body_modes):
        p = vp.plot_planar_shape(v, ax=ax, label=f"mode {k + 1}")
        d = p.deflection
        x, y = d.deformed(p.scale)
        np.testing.assert_array_equal(p.deformed.get_xdata(), x)
        np.testing.assert_array_equal(p.deformed.get_ydata(), y)
        np.testing.assert_array_equal(p.undeformed.get_xdata(), d.xy[:, 0])
        np.testing.assert_array_equal(p.undeformed.get_ydata(), d.xy[:, 1])
        # independent of the sampling: connection points + scale x (X, Y) of the point states
        pos = body_modes.chain.point_positions()
        np.testing.assert_allclose(p.points.get_xdata(), pos[:, 0] + p.scale * v.points[:, 0], rtol=0, atol=1e-14)
        np.testing.assert_allclose(p.points.get_ydata(), pos[:, 1] + p.scale * v.points[:, 1], rtol=0, atol=1e-14)
        assert p.deformed.get_label() == f"mode {k + 1}" and p.points.get_color() == p.deformed.get_color()
        # auto scale: largest displacement drawn as PLANAR_SCALE_FRACTION of the bounding-box
        # diagonal (rtol 1e-14, a product and a quotient; measured 1.1e-16, both BLAS settings)
        size = np.hypot(*(d.xy.max(0) - d.xy.min(0)))
        drawn = p.scale * np.hypot(d.X, d.Y).max()
        np.testing.assert_allclose(drawn, vp.PLANAR_SCALE_FRACTION * size, rtol=1e-14)
    assert ax.get_aspect() == 1.0 and ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "y [m]"
    assert plt.get_fignums() == [fig.number]


def test_the_picture_does_not_depend_on_the_normalisation(body_modes):
    # unit modal mass and max-normalised vectors differ by one factor per mode; the auto
    # scale removes it, so the drawn shapes agree to rounding: 1e-13 m on a 1.6 m structure
    # (a few roundings of the factor and of the products; measured 4.4e-16 with one BLAS
    # thread and with the default)
    for v, w in zip(body_modes, body_modes.normalize("max")):
        a = vp.plot_planar_shape(v).deformed.get_xydata()
        b = vp.plot_planar_shape(w).deformed.get_xydata()
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-13)


def test_given_scale_and_a_static_response_of_an_l_frame():
    frame = tm.Chain([tm.Beam(EI=2.0, rhoA=1.5, L=1.0, EA=400.0, angle=np.pi / 2),
                      tm.Beam(EI=2.0, rhoA=1.5, L=0.8, EA=400.0)], kind="planar")
    s = tm.static_response(frame, loads=[tm.PointLoad(at=2, F=(1.0, -2.0))])
    p = vp.plot_planar_shape(s, scale=3.0, undeformed=False)
    assert p.undeformed is None and p.scale == 3.0
    # the tip: its position (0.8, 1.0) plus 3 x the static displacement of the last point
    np.testing.assert_allclose(p.points.get_xydata()[-1], [0.8 + 3.0 * s.X[-1], 1.0 + 3.0 * s.Y[-1]],
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(p.deformed.get_xydata()[-1], p.points.get_xydata()[-1])


def test_a_time_of_a_transient_response():
    chain = _body_and_beam()
    t = np.linspace(0.0, 0.5, 11)
    r = tm.transient_response(chain, t, loads=[tm.PointLoad(at=5, F=(0.0, 1.0))], n_modes=4)
    d = vp.deflection_line(r)
    for i in (0, 4, -1):
        p = vp.plot_planar_shape(r, time_index=i, scale=10.0)
        np.testing.assert_array_equal(p.deformed.get_xdata(), d.xy[:, 0] + 10.0 * d.X[:, i])
        np.testing.assert_array_equal(p.deformed.get_ydata(), d.xy[:, 1] + 10.0 * d.Y[:, i])
        np.testing.assert_array_equal(p.points.get_ydata(), d.xy_points[:, 1] + 10.0 * d.Y_points[:, i])
    # at t[0] the chain is at rest: nothing moves, the auto scale falls back to 1
    assert vp.plot_planar_shape(d, time_index=0).scale == 1.0
    # over every time, planar_scale draws the largest displacement of the whole motion as the
    # fraction of the size (rtol 1e-14: a product and a quotient)
    size = np.hypot(*(d.xy.max(0) - d.xy.min(0)))
    np.testing.assert_allclose(vp.planar_scale(d) * np.hypot(d.X, d.Y).max(), vp.PLANAR_SCALE_FRACTION * size,
                               rtol=1e-14)
    assert vp.plot_planar_shape(d, time_index=4).scale >= vp.planar_scale(d)   # one time moves less


def test_a_structure_without_extent_is_drawn_at_scale_one():
    # only point elements: every point at the origin, no size to scale to
    chain = tm.Chain([tm.Spring(k=3.0, component="X"), tm.Spring(k=5.0, component="Y"), tm.LumpedMass(m=1.0, J=0.1)],
                     left="clamped", kind="planar")
    p = vp.plot_planar_shape(tm.modes(chain)[0])
    assert p.scale == 1.0


@pytest.mark.parametrize("kwargs, error, match", [
    ({"scale": float("nan")}, NotFiniteError, "scale must be finite"),
    ({"scale": float("inf")}, NotFiniteError, "scale must be finite"),
    ({"scale": 1j}, ParameterError, "scale must be real"),
    ({"scale": "big"}, ParameterError, "scale must be a real number"),
    ({"time_index": 0}, ParameterError, "no time_index"),
    ({"ax": "axes"}, ParameterError, "ax must be a matplotlib Axes"),
])
def test_bad_arguments(body_modes, kwargs, error, match):
    with pytest.raises(error, match=match):
        vp.plot_planar_shape(body_modes[0], **kwargs)
    assert plt.get_fignums() == []        # refused before any figure is made


@pytest.mark.parametrize("time_index", [None, 11, -12, 1.0, True])
def test_bad_time_index_of_a_response_over_time(time_index):
    r = tm.transient_response(_body_and_beam(), np.linspace(0.0, 0.5, 11), n_modes=2,
                              initial_velocity={3: [0.0, 1.0, 0.0]})
    with pytest.raises(ParameterError, match="time_index"):
        vp.plot_planar_shape(r, time_index=time_index)


def test_results_that_are_not_planar_are_refused():
    beam = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=1)[0]
    with pytest.raises(ParameterError, match="transverse chain .*plot_deflection"):
        vp.plot_planar_shape(beam)
    with pytest.raises(ParameterError, match="PlanarDeflection or a result of a planar chain; got ndarray"):
        vp.plot_planar_shape(np.zeros((3, 2)))
    assert plt.get_fignums() == []        # refused before any figure is made
