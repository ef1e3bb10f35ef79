"""The MSTMM explorers on any chain: fixed 1-D and planar chains, and callables with sliders.

Moving a control must set the artists to what an independent reference gives for the new
chain, and to what the library itself computes (``tm.modes``, ``deflection_line``,
``tm.naive_determinant``, ``tm.static_response``, ``tm.transient_response``) from a fresh call.

References and tolerances
-------------------------
* Natural frequencies: closed forms (fixed-free rod (2n - 1) pi / (2L) sqrt(EA/rhoA); the
  cantilever lambda_n from 1 + cos cosh = 0 by brentq; the planar straight cantilever at any
  angle is the union of both; a 2-mass fixed-free chain 2 sqrt(k/m) sin((2r - 1) pi / 10)) and
  the L-frame's exact dynamic stiffness in 30-digit mpmath (tests/_planar_reference.py), to
  rtol 1e-10: tm.modes polishes each root on the scaled shooting determinant to ~1e-13
  relative (CONTRIBUTING.md section 4); measured <= 6.7e-16 with both BLAS thread settings.
* Drawn shapes against the library's own result recomputed here: the same arithmetic on the
  same inputs, to rtol 1e-12 (the two calls differ at most by the summation order of
  threaded BLAS; measured 0.0 with both settings).  The planar magnification is the rule of
  vibkit.plotting.plot_planar_shape, recomputed here: 0.15 x the bounding-box diagonal over
  the largest |(X, Y)|.
* The first bending mode of a straight planar cantilever at angle a moves normal to its axis
  only, as cosh - cos - s (sinh - sin) (closed form at the computed beta), to 1e-8 relative
  (the cosh/sinh cancellation of the closed form at x = L, as in tests/test_widgets_mstmm.py).
* Statics: the L-frame tip under F = (0, 1) by Castigliano (exact rationals,
  tests/_planar_reference.l_frame_castigliano); an inclined cantilever tip
  X = sin a cos a (L/EA - L^3/(3 EI)), Y = cos^2 a L^3/(3 EI) + sin^2 a L/EA (its transverse
  and axial flexibilities rotated); a clamped-clamped beam under a midspan force
  F L^3 / (192 EI).  static_response is exact (extended transfer matrices): rtol 1e-12.
"""

import re

import numpy as np
import pytest
from scipy.optimize import brentq

import ipywidgets  # noqa: F401  (a hard dependency: a broken install must fail, not skip)
from _planar_reference import l_frame, l_frame_castigliano
from vibkit import mstmm as tm
from vibkit.errors import ModelError, ParameterError
from vibkit.mstmm.sampling import deflection_line
from vibkit.widgets import MstmmExplorer, MstmmResponseExplorer, mstmm_explorer, mstmm_response_explorer
from vibkit.widgets.mstmm import characteristic_view, tip_chain
from vibkit.widgets.mstmm_response import default_load

RTOL_ROOTS = 1e-10
RTOL_SAME = 1e-12


def _cantilever_lambdas(n):
    f = lambda x: 1 + np.cos(x) * np.cosh(x)    # noqa: E731
    return np.array([brentq(f, (k - 0.5) * np.pi - 0.6, (k - 0.5) * np.pi + 0.6, xtol=1e-15)
                     for k in range(1, n + 1)])


def _planar_union(n, EI, EA, rhoA, L):
    bend = _cantilever_lambdas(n) ** 2 * np.sqrt(EI / (rhoA * L**4))
    axial = (2 * np.arange(1, n + 1) - 1) * np.pi / (2 * L) * np.sqrt(EA / rhoA)
    return np.sort(np.concatenate([bend, axial]))[:n]


def _l_frame_chain():
    _, data, freqs = l_frame()
    members = [tm.Beam(EI=m["EI"], rhoA=m["rhoA"], L=m["L"], EA=m["EA"], angle=float(m["angle"]))
               for m in data["members"]]
    return tm.Chain(members, left="clamped", right="free", kind="planar"), np.array([float(f) for f in freqs])


def _inclined(angle=0.4, EA=100.0):
    """Straight planar cantilever EI = rhoA = L = 1 at ``angle``, split at mid-length."""
    b = dict(EI=1.0, rhoA=1.0, L=0.5, EA=EA, angle=angle)
    return tm.Chain([tm.Beam(**b), tm.Beam(**b)], left="clamped", right="free", kind="planar")


def _planar_scale(d):
    # the rule of vibkit.plotting.plot_planar_shape, written out
    return 0.15 * np.hypot(*np.ptp(d.xy, axis=0)) / np.max(np.hypot(d.X, d.Y))


def _assert_planar_shape(ex, k):
    """The shape artists are the deformed structure of the library's mode k (fresh call)."""
    d = deflection_line(tm.modes(ex.chain, n=len(ex.characteristic.modes))[k])
    scale = _planar_scale(d)
    assert ex.shape_scale == pytest.approx(scale, rel=RTOL_SAME)
    x, y = d.deformed(scale)
    np.testing.assert_allclose(ex.shape_line.get_xdata(), x, rtol=RTOL_SAME, atol=1e-12)
    np.testing.assert_allclose(ex.shape_line.get_ydata(), y, rtol=RTOL_SAME, atol=1e-12)
    xp, yp = d.deformed(scale, points=True)
    np.testing.assert_allclose(ex.shape_points.get_xdata(), xp, rtol=RTOL_SAME, atol=1e-12)
    np.testing.assert_allclose(ex.shape_points.get_ydata(), yp, rtol=RTOL_SAME, atol=1e-12)
    np.testing.assert_array_equal(np.column_stack(ex.structure_line.get_data()), d.xy)
    return d, scale


# -- characteristic explorer: fixed chains -----------------------------------------------------
def test_fixed_rod_chain_roots_count_and_shapes_against_closed_forms():
    EA, rhoA, L = 4.0, 1.0, 2.0
    chain = tm.Chain([tm.Rod(EA=EA, rhoA=rhoA, L=L)], left="clamped", right="free")
    ex = mstmm_explorer(chain=chain, n_modes=3)
    assert ex.parameters == {} and ex.n_modes.max == 8
    ref = (2 * np.arange(1, 4) - 1) * np.pi / (2 * L) * np.sqrt(EA / rhoA)
    np.testing.assert_allclose(ex.root_markers.get_xdata(), ref, rtol=RTOL_ROOTS)
    grid = ex.char_line.get_xdata()
    np.testing.assert_array_equal(ex.count_line.get_ydata(), np.searchsorted(ref, grid, side="left"))
    np.testing.assert_allclose(ex.char_line.get_ydata(), tm.characteristic(chain, grid), rtol=RTOL_SAME)
    ex.mode.value = 2
    # mode 2: X = sin(3 pi x / (2 L)), drawn with max |X| = 1 (closed form, sign by the library)
    x, y = ex.shape_line.get_data()
    shape = np.sin(3 * np.pi * x / (2 * L))
    np.testing.assert_allclose(y * np.sign(y[-1] * shape[-1]), shape, atol=1e-9)
    assert ex.shape_ax.get_ylabel() == "X / max |X|" and ex.shape_ax.get_xlim() == (-0.06, 2.06)
    assert "mode 2 of 3" in ex.readout.value


def test_fixed_lumped_chain_caps_the_mode_slider_at_its_modes():
    # two masses m on two springs k, fixed-free: 2 sqrt(k/m) sin((2r - 1) pi / 10) (closed form)
    k, m = 3.0, 0.5
    chain = tm.Chain([tm.Spring(k=k), tm.LumpedMass(m=m), tm.Spring(k=k), tm.LumpedMass(m=m)])
    ex = mstmm_explorer(chain=chain)
    assert ex.n_modes.value == 2 and ex.n_modes.max == 2
    ref = 2 * np.sqrt(k / m) * np.sin((2 * np.arange(1, 3) - 1) * np.pi / 10)
    np.testing.assert_allclose(ex.root_markers.get_xdata(), ref, rtol=RTOL_ROOTS)
    with pytest.raises(ParameterError, match="n_modes must be <= 2: the chain has only 2 modes"):
        mstmm_explorer(chain=chain, n_modes=3)
    r = mstmm_response_explorer(chain=chain, nt=11)
    assert r.n_modes.max == 2 and r.n_modes.value == 2


# -- planar chains -----------------------------------------------------------------------------
def test_planar_l_frame_explorer_against_the_exact_dynamic_stiffness():
    chain, ref = _l_frame_chain()
    ex = mstmm_explorer(chain=chain, n_modes=6)
    np.testing.assert_allclose(ex.root_markers.get_xdata(), ref[:6], rtol=RTOL_ROOTS)
    grid = ex.char_line.get_xdata()
    np.testing.assert_array_equal(ex.count_line.get_ydata(), np.searchsorted(ref, grid, side="left"))
    np.testing.assert_allclose(ex.orth_image.get_array(), np.eye(6), atol=1e-10)   # measured 8e-16
    assert ex.shape_ax.get_aspect() == 1.0 and ex.shape_ax.get_ylabel() == "y [m]"
    shapes = []
    for mode in (1, 2, 5):
        ex.mode.value = mode
        d, scale = _assert_planar_shape(ex, mode - 1)
        # the clamped base does not move (null vector: to rounding of its largest entry, measured
        # 5e-19 of 0.19); the largest displacement is drawn as 0.15 diagonal
        base = np.hypot(ex.shape_line.get_xdata()[0], ex.shape_line.get_ydata()[0])
        assert base <= 1e-12 * 0.15 * np.hypot(0.8, 1.0)
        assert scale * np.hypot(d.X, d.Y).max() == pytest.approx(0.15 * np.hypot(0.8, 1.0), rel=1e-12)
        assert f"mode {mode} of 6" in ex.readout.value and f"× {scale:.3g}" in ex.readout.value
        shapes.append(ex.shape_line.get_ydata().copy())
    assert not np.allclose(shapes[0], shapes[1])


def test_planar_naive_and_robust_functions():
    chain, ref = _l_frame_chain()
    ex = mstmm_explorer(chain=chain, n_modes=4)
    roots = ex.root_markers.get_xdata().copy()
    grid = ex.char_line.get_xdata()
    robust = ex.char_line.get_ydata().copy()
    ex.function.value = "naive"
    naive = ex.char_line.get_ydata()
    np.testing.assert_array_equal(ex.char_line.get_xdata(), grid)
    np.testing.assert_allclose(naive, tm.naive_determinant(chain, grid), rtol=RTOL_SAME)
    assert np.max(np.abs(naive - robust)) > 0.1 and "naive" in ex.char_ax.get_title()
    np.testing.assert_array_equal(ex.root_markers.get_xdata(), roots)     # roots do not depend on it
    # det U_all[B, A] of the 6 x 6 planar product (3 x 3 block) changes sign exactly in the grid
    # intervals holding the reference frequencies (lambda <= 6 here: the naive determinant
    # loses <= 2 lambda / ln 10 ~ 5 digits, far from deciding a sign wrongly between roots).
    # The grid ends at 1.15 omega_4 with 300 points, so grid[260] is omega_4 itself (to
    # rounding): there the sign is noise, and the interval on either side may hold the flip.
    inside = ref[ref < grid[-1]]
    flips = np.flatnonzero(np.sign(naive[:-1]) != np.sign(naive[1:]))
    assert flips.size == inside.size
    tol = 1e-9 * grid[-1]          # >> the rounding of the grid, << its spacing 0.084
    assert np.all(grid[flips] <= inside + tol) and np.all(inside - tol <= grid[flips + 1])
    ex.function.value = "scaled"
    np.testing.assert_allclose(ex.char_line.get_ydata(), tm.characteristic(chain, grid), rtol=RTOL_SAME)


def test_naive_toggle_says_why_it_is_not_drawn():
    beam = tm.Beam(EI=1.0, rhoA=1.0, L=0.5)
    supported = tm.Chain([beam, tm.Support(), beam])
    damped = tm.Chain([beam, tm.Spring(k=10.0, c=0.5), tm.LumpedMass(m=1.0)])
    for chain, why in ((supported, "Support"), (damped, "complex")):
        with pytest.raises(ModelError, match=f"function='naive' is not available for this chain.*{why}"):
            characteristic_view(chain, 2, function="naive")
        ex = mstmm_explorer(chain=chain, n_modes=3)
        grid = ex.char_line.get_xdata().copy()
        ex.function.value = "naive"
        assert ex.char_line.get_xdata().size == 0 and why in ex.function_note
        assert "not defined here" in ex.char_ax.get_title() and why in ex.readout.value
        assert ex.count_line.get_xdata().size == grid.size       # count and roots still shown
        ex.function.value = "scaled"
        assert ex.function_note is None
        np.testing.assert_allclose(ex.char_line.get_ydata(), tm.characteristic(chain, grid), rtol=RTOL_SAME)


def test_planar_point_mass_without_extent_is_drawn_inside_the_axes():
    # a mass m = 1, J = 1 on ground springs kx = 1, ky = 4, ktheta = 9: omega = 1, 2, 3 (closed
    # form sqrt(k/m), sqrt(k/J)); the structure has no extent, so the unit-modal-mass
    # displacements (|X| = 1 m, |Y| = 1 m) are drawn at scale 1 and the axes hold them
    chain = tm.Chain([tm.GroundSpring(k=1.0, component="X"), tm.GroundSpring(k=4.0, component="Y"),
                      tm.GroundSpring(k=9.0, component="Theta"), tm.LumpedMass(m=1.0, J=1.0)],
                     left="free", right="free", kind="planar")
    ex = mstmm_explorer(chain=chain)
    np.testing.assert_allclose(ex.root_markers.get_xdata(), [1.0, 2.0, 3.0], rtol=RTOL_ROOTS)
    (x0, x1), (y0, y1) = ex.shape_ax.get_xlim(), ex.shape_ax.get_ylim()
    for mode, moved in ((1, (1.0, 0.0)), (2, (0.0, 1.0)), (3, (0.0, 0.0))):
        ex.mode.value = mode
        assert ex.shape_scale == 1.0
        x, y = ex.shape_points.get_data()          # every point sits at (0, 0) undeformed
        np.testing.assert_allclose(np.abs(x), moved[0], atol=1e-12)
        np.testing.assert_allclose(np.abs(y), moved[1], atol=1e-12)
        assert x0 < x.min() and x.max() < x1 and y0 < y.min() and y.max() < y1


# -- callables with sliders --------------------------------------------------------------------
def test_callable_planar_cantilever_sliders_rebuild_the_chain():
    ex = mstmm_explorer(chain=_inclined, params={"angle": (0.0, np.pi), "EA": (50.0, 400.0)}, n_modes=4)
    assert list(ex.parameters) == ["angle", "EA"]
    assert (ex.parameters["angle"].value, ex.parameters["EA"].value) == (0.4, 100.0)   # its defaults
    np.testing.assert_allclose(ex.root_markers.get_xdata(), _planar_union(4, 1.0, 100.0, 1.0, 1.0),
                               rtol=RTOL_ROOTS)
    for angle in (0.4, 1.3, 2.9):
        ex.parameters["angle"].value = angle
        assert ex.chain.elements[0].angle == angle
        # rotation invariance: the frequencies stay the closed-form union at every angle
        np.testing.assert_allclose(ex.root_markers.get_xdata(), _planar_union(4, 1.0, 100.0, 1.0, 1.0),
                                   rtol=RTOL_ROOTS)
        ex.mode.value = 1
        d, scale = _assert_planar_shape(ex, 0)
        # mode 1 bends: its displacement is normal to the axis, as the cantilever's first mode
        axis, normal = np.array([np.cos(angle), np.sin(angle)]), np.array([-np.sin(angle), np.cos(angle)])
        u = np.column_stack([d.X, d.Y])
        s = d.xy @ axis
        b = float(np.sqrt(ex.root_markers.get_xdata()[0]))
        c = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
        phi = np.cosh(b * s) - np.cos(b * s) - c * (np.sinh(b * s) - np.sin(b * s))
        v = u @ normal
        np.testing.assert_allclose(u @ axis, 0.0, atol=1e-10 * np.abs(v).max())
        np.testing.assert_allclose(v * phi[-1] / v[-1], phi, rtol=1e-8, atol=1e-9)
        np.testing.assert_allclose(ex.structure_line.get_xdata()[-1], np.cos(angle), rtol=1e-12, atol=1e-15)
    ex.parameters["EA"].value = 400.0        # axial frequencies move as sqrt(EA), bending ones stay
    np.testing.assert_allclose(ex.root_markers.get_xdata(), _planar_union(4, 1.0, 400.0, 1.0, 1.0),
                               rtol=RTOL_ROOTS)


def test_callable_default_is_the_midpoint_and_tuple_initial_values():
    def spring_mass(k, m=2.0):
        return tm.Chain([tm.Spring(k=k), tm.LumpedMass(m=m)])

    ex = mstmm_explorer(chain=spring_mass, params={"k": (1.0, 9.0), "m": (0.5, 4.0, 1.0)})
    assert ex.parameters["k"].value == 5.0 and ex.parameters["m"].value == 1.0
    np.testing.assert_allclose(ex.root_markers.get_xdata(), [np.sqrt(5.0)], rtol=RTOL_ROOTS)
    ex.parameters["m"].value = 4.0
    np.testing.assert_allclose(ex.root_markers.get_xdata(), [np.sqrt(5.0 / 4.0)], rtol=RTOL_ROOTS)


def _lumped(k=1.0):
    return tm.Chain([tm.Spring(k=k), tm.LumpedMass(m=1.0)])


_BAD = [
    (dict(chain=42), ParameterError, "chain must be a vibkit.mstmm.Chain, or a callable"),
    (dict(chain=_lumped(), params={"k": (1, 2)}), ParameterError, "chain is a fixed Chain, so params must be None"),
    (dict(chain=_lumped), ParameterError, "params must be a non-empty dict"),
    (dict(chain=_lumped, params={}), ParameterError, "params must be a non-empty dict"),
    (dict(chain=_lumped, params={"q": (1.0, 2.0)}), ParameterError, "params must name exactly the arguments"),
    (dict(chain=_lumped, params={"k": (2.0, 1.0)}), ParameterError, r"params\['k'\] must have lo < hi"),
    (dict(chain=_lumped, params={"k": (1.0, np.inf)}), ParameterError, r"params\['k'\] hi must be a finite"),
    (dict(chain=_lumped, params={"k": (1.0, 2.0, 3.0)}), ParameterError, r"k must be in \[1, 2\]; got 3"),
    (dict(chain=_lumped, params={"k": [1.0]}), ParameterError, r"params\['k'\] must be \(lo, hi\)"),
    (dict(chain=_lumped, params={"k": ("a", 2.0)}), ParameterError, r"params\['k'\] lo must be a finite"),
    (dict(chain=lambda k: 1 / 0, params={"k": (1.0, 2.0)}), ParameterError,
     r"chain\(k=1.5\) raised ZeroDivisionError"),
    (dict(chain=lambda k: "beam", params={"k": (1.0, 2.0)}), ParameterError,
     r"chain\(k=1.5\) must return a vibkit.mstmm.Chain; got str"),
    (dict(chain=_lumped(), mass_ratio=0.5), ParameterError, "mass_ratio and spring set the default tip chain"),
    (dict(mass_ratio=_lumped()), ParameterError, "pass a chain as chain="),
    (dict(chain=tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="free", right="free"), n_modes=9),
     ParameterError, "n_modes must be <= 8"),
]


@pytest.mark.parametrize("make", [MstmmExplorer, MstmmResponseExplorer])
@pytest.mark.parametrize("kwargs, exc, match", _BAD)
def test_bad_chains_and_params_are_refused_by_name(make, kwargs, exc, match):
    kwargs = dict(kwargs)
    args = (kwargs.pop("mass_ratio"),) if "mass_ratio" in kwargs else ()
    with pytest.raises(exc, match=match):
        make(*args, **kwargs)


def test_slider_values_without_a_chain_are_reported_and_change_nothing():
    def picky(k=1.0, planar=0.0):
        if k > 3.0:
            raise ValueError("too stiff for this model")
        if planar > 0.5:
            return tm.Chain([tm.GroundSpring(k=k, component="X"), tm.LumpedMass(m=1.0)], kind="planar")
        return tm.Chain([tm.Spring(k=k), tm.LumpedMass(m=1.0)])

    ex = mstmm_explorer(chain=picky, params={"k": (0.5, 5.0, 1.0), "planar": (0.0, 1.0, 0.0)})
    before = [a.get_xdata().copy() for a in (ex.root_markers, ex.char_line)]
    chain = ex.chain
    for name, value, why in (("k", 4.0, r"chain\(k=4, planar=0\) raised ValueError: too stiff"),
                             ("planar", 1.0, "returned a planar chain; the explorer shows longitudinal")):
        ex.parameters[name].value = value
        assert ex.error is not None and re.search(why, ex.error), ex.error
        assert "these values give no chain to show" in ex.readout.value
        assert ex.chain is chain
        for a, old in zip((ex.root_markers, ex.char_line), before):
            np.testing.assert_array_equal(a.get_xdata(), old)
        ex.parameters[name].value = 1.0 if name == "k" else 0.0
        assert ex.error is None
    ex.parameters["k"].value = 2.0
    np.testing.assert_allclose(ex.root_markers.get_xdata(), [np.sqrt(2.0)], rtol=RTOL_ROOTS)


# -- response explorer -------------------------------------------------------------------------
@pytest.mark.parametrize("planar", [False, True], ids=["tip", "L-frame"])
def test_response_explorer_damping_move_keeps_the_static_state(planar):
    # a move of zeta alone keeps the chain and its static state (the same objects) and gives
    # the transient that released_response (a fresh static_response and transient_response)
    # gives for that zeta, to the digit; a change of the number of modes builds all again
    from vibkit.widgets.mstmm_response import released_response

    chain = _l_frame_chain()[0] if planar else None
    ex = mstmm_response_explorer(chain=chain, n_modes=3, nt=41)
    static, exact = ex.static, ex._exact
    for z in (0.1, 0.0, 0.05):
        ex.zeta.value = z
        assert ex.static is static and ex._exact is exact
        s, r = released_response(ex.chain, ex.t, n_modes=3, zeta=z)
        np.testing.assert_array_equal(ex.static.Y, s.Y)
        np.testing.assert_array_equal(ex.response.Y, r.Y)
    ex.n_modes.value = 4
    assert ex.static is not static


def test_planar_response_explorer_static_by_castigliano_transient_by_the_library():
    chain, ref = _l_frame_chain()
    ex = mstmm_response_explorer(chain=chain, n_modes=4, nt=61)
    ex.zeta.value = 0.0
    cast = l_frame_castigliano(0.0, 1.0, 0.0)            # default load: F = (0, 1) N at the tip
    assert float(ex.static.X[-1]) == pytest.approx(float(cast["X"]), rel=RTOL_SAME)
    assert float(ex.static.Y[-1]) == pytest.approx(float(cast["Y"]), rel=RTOL_SAME)
    assert float(ex.static.Theta[-1]) == pytest.approx(float(cast["Theta"]), rel=RTOL_SAME)
    assert ex.t[-1] == pytest.approx(5 * 2 * np.pi / ref[0], rel=RTOL_ROOTS)   # five periods of mode 1
    s = tm.static_response(chain, loads=[tm.PointLoad(at=2, F=(0.0, 1.0))])
    r = tm.transient_response(chain, ex.t, initial=s, n_modes=4)
    np.testing.assert_allclose(ex.tip_line.get_ydata(), r.Y[-1], rtol=RTOL_SAME, atol=1e-14)
    assert ex.tip_ax.get_ylabel() == "tip deflection [m]"
    d = deflection_line(s, n_per_member=30)
    scale = _planar_scale(d)
    assert ex.shape_scale == pytest.approx(scale, rel=RTOL_SAME)
    np.testing.assert_allclose(np.column_stack(ex.static_line.get_data()), np.column_stack(d.deformed(scale)),
                               rtol=RTOL_SAME, atol=1e-14)
    ex.time.value = 20
    dr = deflection_line(r, n_per_member=30)
    x, y = dr.deformed(scale)
    np.testing.assert_allclose(ex.shape_line.get_xdata(), x[:, 20], rtol=RTOL_SAME, atol=1e-14)
    np.testing.assert_allclose(ex.shape_line.get_ydata(), y[:, 20], rtol=RTOL_SAME, atol=1e-14)
    np.testing.assert_allclose(ex.point_marker.get_xdata(), x[-1:, 20], rtol=RTOL_SAME, atol=1e-14)
    # the menus pick the corner's X: Castigliano X at the corner is the tip's X (-1/5, member 2
    # is inextensible-stiff in X only through EA: X_corner = X_tip - Fx L2 / EA2 = X_tip here)
    ex.point.value, ex.component.value = 1, "X"
    np.testing.assert_allclose(ex.tip_line.get_ydata(), r.X[1], rtol=RTOL_SAME, atol=1e-14)
    assert float(ex.static.X[1]) == pytest.approx(float(cast["X"]), rel=RTOL_SAME)
    assert ex.tip_ax.get_ylabel() == "X at point 1 [m]" and "static X at point 1" in ex.readout.value
    ex.component.value = "M"
    assert ex.tip_ax.get_ylabel() == "M at point 1 [N m]"
    # more modes rebuild the released static shape better (expansion in augmented eigenvectors)
    ex.point.value, ex.component.value = 2, "Y"
    errors = []
    for n in (1, 2, 4, 8):
        ex.n_modes.value = n
        errors.append(abs(ex.tip_line.get_ydata()[0] - float(cast["Y"])))
    assert errors == sorted(errors, reverse=True) and errors[-1] < 1e-3 * float(cast["Y"])


def test_response_callable_inclined_cantilever_statics_closed_form():
    ex = mstmm_response_explorer(chain=_inclined, params={"angle": (0.0, np.pi / 2)}, nt=11)
    L, EI, EA = 1.0, 1.0, 100.0
    for a in (0.4, 0.0, 1.2):
        ex.parameters["angle"].value = a
        X = np.sin(a) * np.cos(a) * (L / EA - L**3 / (3 * EI))
        Y = np.cos(a) ** 2 * L**3 / (3 * EI) + np.sin(a) ** 2 * L / EA
        assert float(ex.static.X[-1]) == pytest.approx(X, rel=RTOL_SAME, abs=1e-15)
        assert float(ex.static.Y[-1]) == pytest.approx(Y, rel=RTOL_SAME)
        d = deflection_line(ex.static, n_per_member=30)
        np.testing.assert_allclose(ex.static_line.get_ydata(), d.deformed(_planar_scale(d))[1], rtol=RTOL_SAME)
    # the time window stays that of the first chain: five cantilever periods
    b1 = _cantilever_lambdas(1)[0]
    assert ex.t[-1] == pytest.approx(5 * 2 * np.pi / b1**2, rel=RTOL_ROOTS)


def test_response_point_menu_follows_the_elements_of_a_callable():
    ex = mstmm_response_explorer(0.5, 0.0, n_modes=2, nt=11)     # the default tip chain
    assert [v for _, v in ex.point.options] == [0, 1, 2] and ex.point.value == 2
    ex.mass_ratio.value = 0.0                                   # the tip mass is left out
    assert [v for _, v in ex.point.options] == [0, 1] and ex.point.value == 1
    np.testing.assert_array_equal(ex.tip_line.get_ydata(), ex.response.Y[-1])
    ex.point.value = 0
    ex.spring.value = 10.0                                       # a ground spring is added
    assert ex.point.value == 0 and len(ex.point.options) == 3
    np.testing.assert_array_equal(ex.tip_line.get_ydata(), ex.response.Y[0])   # the clamp: 0


def test_response_loads_default_and_refusals():
    # clamped-clamped beam of two halves: the default force goes to the midpoint, F L^3 / (192 EI)
    half = tm.Beam(EI=2.0, rhoA=1.0, L=0.5)
    cc = tm.Chain([half, half], right="clamped")
    assert default_load(cc) == tm.PointLoad(at=1, F=1.0)
    ex = mstmm_response_explorer(chain=cc, n_modes=3, nt=11)
    assert ex.point.value == 2 and float(ex.static.Y[1]) == pytest.approx(1.0 / (192 * 2.0), rel=RTOL_SAME)
    assert "difference" in ex.readout.value          # the clamped right end: static value 0
    with pytest.raises(ModelError, match="give no static deflection of this chain"):
        mstmm_response_explorer(chain=tm.Chain([half], right="clamped"), nt=11)
    with pytest.raises(ModelError, match="chain: no static deflection to release from"):
        mstmm_response_explorer(chain=tm.Chain([half], left="free"), t_end=1.0, nt=11)
    planar = _inclined(0.0)
    assert default_load(planar) == tm.PointLoad(at=2, F=(0.0, 1.0))
    ex = mstmm_response_explorer(chain=planar, loads=tm.PointLoad(at=2, F=(1.0, 0.0)), nt=11)
    assert float(ex.static.X[-1]) == pytest.approx(1.0 / 100.0, rel=RTOL_SAME)    # F L / EA


# -- drawing: fast path (the layout test: tests/test_widgets_figures.py) -----------------------
def _frame(ex):
    return np.array(ex.figure.canvas.buffer_rgba(), copy=True)


@pytest.mark.parametrize("make, control, value", [
    (lambda: mstmm_explorer(chain=_l_frame_chain()[0], n_modes=3), "mode", 2),
    (lambda: mstmm_response_explorer(chain=_l_frame_chain()[0], nt=21), "time", 7),
    # a small move of a chain parameter keeps every limit (hysteresis): the rotated beam and
    # the new characteristic curve are blitted
    (lambda: mstmm_explorer(chain=_inclined, params={"angle": (0.3, 0.5)}, n_modes=2), "angle", 0.42),
])
def test_planar_fast_update_blits_the_frame_a_full_draw_paints(make, control, value):
    # reference: a complete Agg draw paints, pixel for pixel, what the fast path composed
    ex = make()
    draws = []
    ex.figure.canvas.mpl_connect("draw_event", lambda event: draws.append(1))
    (ex.parameters[control] if control in ex.parameters else getattr(ex, control)).value = value
    assert draws == []
    fast = _frame(ex)
    ex.redraw(full=True)
    assert draws == [1]
    np.testing.assert_array_equal(fast, _frame(ex))


def test_default_explorers_are_the_tip_chain_callable():
    # chain=None is tip_chain with the sliders mass_ratio in [0, 2] and spring in [0, 100]
    ex = mstmm_explorer(0.5, 10.0, n_modes=3)
    same = mstmm_explorer(chain=tip_chain, params={"mass_ratio": (0.0, 2.0, 0.5), "spring": (0.0, 100.0, 10.0)},
                          n_modes=3)
    np.testing.assert_array_equal(ex.root_markers.get_xdata(), same.root_markers.get_xdata())
    assert ex.mass_ratio is ex.parameters["mass_ratio"] and ex.spring.description == "tip spring kL³/EI"
    assert (ex.mass_ratio.min, ex.mass_ratio.max, ex.spring.min, ex.spring.max) == (0.0, 2.0, 0.0, 100.0)
