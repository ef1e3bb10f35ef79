"""FRF phase (vk.frf_phase), modal circles (vk.modal_circles) and the plots of
vibkit.plotting_frf: magnification, Bode, Nyquist, MAC heat map."""

import re

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

import vibkit as vk
import vibkit.plotting as vp
from vibkit.errors import OptionError, ParameterError, ShapeError
from vibkit.plotting_frf import plot_bode, plot_mac, plot_magnification, plot_nyquist


def _chain(beta=1e-3):
    s = vk.chain([1.0, 2.0, 1.5], [3.0, 1.0, 2.0])
    return s.with_damping(beta * np.asarray(s.K))           # stiffness-proportional, c_r = beta w_r²


W = np.linspace(0.0, 3.0, 3001)


# -- frf_phase -------------------------------------------------------------------------------
@pytest.mark.parametrize("system", [_chain(), _chain(0.05),
                                    vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[0.3, 0.0])],
                         ids=["light", "heavy", "non-proportional"])
def test_phase_is_the_phase_of_harmonic_response(system):
    """Reference: angle(X_i) of vk.harmonic_response for a unit force at j (the same physics
    solved per DOF); compared modulo 360°, tolerance 1e-9° (both are rounding of the same
    complex solve; measured 1.1e-13°, both BLAS thread settings)."""
    for i in range(system.n):
        for j in range(system.n):
            F = np.zeros(system.n)
            F[j] = 1.0
            X = vk.harmonic_response(system, F, W[1:])[i]
            ph = vk.frf_phase(vk.frf(system, W[1:])[i, j])
            d = np.mod(ph - np.degrees(np.angle(X)) + 180.0, 360.0) - 180.0
            assert np.max(np.abs(d)) < 1e-9
            assert np.max(np.abs(np.diff(ph))) < 180.0           # continuous: unwrapped


def test_phase_of_a_transfer_without_zeros_falls_by_180_per_mode():
    """Reference: H_13 of a fixed-free 3-mass chain (force at the tip, response at the first
    mass) has no zeros (a chain transmits through every spring), so each pole turns its phase
    by -180°: 0° at omega = 0, -90° - 180°(r - 1) at omega_r (to O(zeta)), -540° far above
    (each pole short of it by about beta omega rad with stiffness-proportional damping, 0.6° at
    omega = 10: the three within 3°).
    The driving-point H_11 alternates poles and zeros and stays in [-180°, 0°]."""
    s = _chain()
    w = np.linspace(0.0, 10.0, 20001)
    H = vk.frf(s, w)
    ph = vk.frf_phase(H[0, 2])
    assert ph[0] == 0.0 and abs(ph[-1] + 540.0) < 3.0
    wr = vk.modes(s).omega
    at = vk.frf_phase(vk.frf(s, np.sort(np.r_[w, wr]))[0, 2])[np.searchsorted(np.sort(np.r_[w, wr]), wr)]
    np.testing.assert_allclose(at, [-90.0, -270.0, -450.0], atol=0.5)   # zeta_r <= 1e-3: ~0.1°
    d = vk.frf_phase(H[0, 0])
    assert d.min() > -180.0 and d.max() <= 1e-9


def test_phase_of_undamped_frf_is_0_or_minus_180():
    """Undamped: H real; negative values count as -180° (the lightly damped limit)."""
    s = vk.chain([1.0], [1.0])
    ph = vk.frf_phase(vk.frf(s, [0.5, 2.0, 3.0])[0, 0])
    assert list(ph) == [0.0, -180.0, -180.0]
    assert vk.frf_phase([1.0 + 0j, -1.0 + 0j], deg=False)[1] == -np.pi


def test_phase_bad_input():
    with pytest.raises(ParameterError, match="H must be non-zero"):
        vk.frf_phase([1.0, 0.0, 1.0j])
    with pytest.raises(ShapeError, match="non-empty frequency axis"):
        vk.frf_phase([])
    with pytest.raises(ShapeError, match="non-empty frequency axis"):
        vk.frf_phase(1.0)
    with pytest.raises(ParameterError, match="deg must be True or False"):
        vk.frf_phase([1.0], deg=1)


# -- modal circles ---------------------------------------------------------------------------
def _fitted_circle(h):
    """Least-squares (Kasa) circle through the points h: centre, radius (an independent fit)."""
    x, y = h.real, h.imag
    (a, b, c), *_ = np.linalg.lstsq(np.c_[2 * x, 2 * y, np.ones_like(x)], x * x + y * y, rcond=None)
    return complex(a, b), float(np.sqrt(c + a * a + b * b))


@pytest.mark.parametrize("beta", [1e-3, 1e-4])
@pytest.mark.parametrize("i, j", [(0, 0), (0, 2), (1, 2)])
def test_nyquist_curve_near_resonance_is_the_modal_circle(beta, i, j):
    """Reference: a circle fitted to vk.frf samples across each half-power band against
    D = |X_ir X_jr| / (c_r omega_r).  Tolerance, the modal approximation's error: the
    receptance circle is distorted by O(zeta_r) relative, and the other modes' contribution R
    moves by dR = sum_s |X_is X_js| 2 omega_r (2 zeta_r omega_r) / (omega_s² - omega_r²)² across
    the band; bound zeta_r + dR / D (measured at most 0.27 of it for the diameter, 0.5 for
    the centre: zeta_r / 2 D), and both errors fall with beta (O(zeta))."""
    s = _chain(beta)
    m = vk.modes(s)
    X = m.shapes
    circles = vk.modal_circles(s, i, j)
    assert [c.mode for c in circles] == [0, 1, 2]
    for c in circles:
        wr = c.omega
        assert wr == m.omega[c.mode] and c.zeta == pytest.approx(beta * wr / 2, rel=1e-12)
        assert c.diameter == pytest.approx(abs(X[i, c.mode] * X[j, c.mode]) / (beta * wr**3), rel=1e-12)
        lo, hi = c.half_power
        h = vk.frf(s, np.linspace(lo, hi, 201))[i, j]
        centre, radius = _fitted_circle(h)
        dR = sum(abs(X[i, q] * X[j, q]) * 2 * wr * 2 * c.zeta * wr / (m.omega[q] ** 2 - wr**2) ** 2
                 for q in range(3) if q != c.mode)
        bound = c.zeta + dR / c.diameter
        assert abs(2 * radius / c.diameter - 1) <= bound
        assert abs(centre - c.center) <= bound * c.diameter
        assert c.resonance == vk.frf(s, wr)[i, j]
        assert abs(abs(c.resonance - c.center) - c.radius) <= 1e-12 * c.diameter   # on the circle


def test_modal_circles_single_dof_closed_form():
    """Reference: H = 1 / (k - m w² + i c w) is -i / (c w_n) at w_n: a circle of diameter
    1 / (c w_n) centred at -i / (2 c w_n) (no other modes: R = 0).  Tolerance 1e-12 absolute:
    the computed w_n carries a rounding (eps w_n), which moves Re H at resonance by
    |H|² 2 m w_n² eps = 4.4e-14 (measured exactly that)."""
    (c,) = vk.modal_circles(vk.chain([2.0], [8.0], dampers=[0.1]), 0, 0)
    assert c.omega == pytest.approx(2.0, rel=1e-15) and c.diameter == pytest.approx(5.0, rel=1e-15)
    assert abs(c.center - (-2.5j)) < 1e-12 and abs(c.resonance + 5j) < 1e-12


def test_modal_circles_bad_input():
    with pytest.raises(ParameterError, match="system must be damped"):
        vk.modal_circles(vk.chain([1.0], [1.0]), 0, 0)
    with pytest.raises(ParameterError, match="dof"):
        vk.modal_circles(_chain(), 0, 7)
    with pytest.raises(ParameterError, match="system must be a vibkit System"):
        vk.modal_circles(np.eye(2), 0, 0)
    # a free-free system: the rigid mode has no circle
    s = vk.freight_cars([1.0, 1.0], [1.0], dampers=[0.01])
    assert [c.mode for c in vk.modal_circles(s, 0, 1)] == [1]


# -- plots -----------------------------------------------------------------------------------
def test_plot_magnification_marks_the_peaks():
    """The drawn curves are vk.magnification / vk.phase_lag; the peaks are r = sqrt(1 - 2 zeta²)
    for the zetas below 1/sqrt(2) only; zeta = 0 leaves out exactly the point r = 1."""
    zetas = [0.0, 0.05, 0.3, 0.8]
    p = plot_magnification(zetas)
    r = p.magnitude[0].get_xdata()
    y0 = p.magnitude[0].get_ydata()
    assert np.isnan(y0[r == 1.0]).all() and np.isnan(y0).sum() == 1
    np.testing.assert_array_equal(p.magnitude[2].get_ydata(), vk.magnification(r, 0.3))
    np.testing.assert_array_equal(p.phase[3].get_ydata(), vk.phase_lag(r, 0.8, deg=True))
    rp, hp = vk.resonance_peak(np.array([0.05, 0.3]))
    np.testing.assert_array_equal(p.peaks.get_xdata(), rp)
    np.testing.assert_array_equal(p.peaks.get_ydata(), hp)
    assert p.axes[0].get_ylim() == (0.0, 6.0)
    # the symbols typeset as mathtext (subscripts, Greek as in the lecture's formulas); matplotlib
    # parses every label when the figure is drawn
    assert p.axes[0].get_ylabel() == r"$|X|\,/\,X_{st}$"
    assert p.axes[1].get_xlabel() == r"frequency ratio $r = \Omega\,/\,\omega_n$"
    assert p.axes[1].get_ylabel() == r"phase lag $\varphi$ [°]"
    assert [t.get_text() for t in p.axes[0].get_legend().get_texts()][:2] == [r"$\zeta$ = 0", r"$\zeta$ = 0.05"]
    p.axes[0].figure.canvas.draw()
    with pytest.raises(ParameterError, match=r"zetas must be >= 0; zetas\[1\]=-0.1"):
        plot_magnification([0.1, -0.1])
    with pytest.raises(ParameterError, match=r"r must be >= 0; r\[2\]=-2.0"):   # the caller's index
        plot_magnification([0.1], r=[1.0, 1.0, -2.0])
    with pytest.raises(ParameterError, match="axes must be a pair"):
        plot_magnification([0.1], axes=Figure().add_subplot())


def test_plot_bode_phase_and_db():
    s = _chain(0.01)
    H = vk.frf(s, W[1:])
    b = plot_bode(W[1:], [H[0, 0], H[0, 2]], db=True, labels=["H11", "H13"], omega_n=vk.modes(s).omega)
    np.testing.assert_array_equal(b.phase[1].get_ydata(), vk.frf_phase(H[0, 2]))
    np.testing.assert_allclose(b.magnitude[0].get_ydata(), 20 * np.log10(np.abs(H[0, 0])), rtol=1e-15)
    assert "dB" in b.axes[0].get_ylabel() and b.axes[1].get_ylabel() == "phase [°]"
    ticks = b.axes[1].get_yticks()
    assert np.all(np.mod(ticks, 90) == 0)
    fig = Figure()
    ax = fig.subplots(2, 1)
    b = plot_bode(W[1:], H[1, 1], axes=tuple(ax), kind="mobility")
    assert b.axes[0].get_yscale() == "log" and "m/(N s)" in b.axes[0].get_ylabel()
    with pytest.raises(ShapeError, match="H must have shape"):
        plot_bode(W, H[0, 0])
    with pytest.raises(ParameterError, match="strictly increasing"):
        plot_bode(W[::-1], np.ones(W.size))
    with pytest.raises(OptionError, match="kind"):
        plot_bode(W[1:], H[0, 0], kind="inertance")


def test_plot_nyquist_circles_and_marks():
    s = _chain(1e-3)
    circles = vk.modal_circles(s, 0, 0)
    w = np.linspace(0.05, 3.0, 20001)
    H = vk.frf(s, w)[0, 0]
    p = plot_nyquist(w, H, circles=circles)
    np.testing.assert_array_equal(p.line.get_xdata(), H.real)
    np.testing.assert_array_equal(p.line.get_ydata(), H.imag)
    assert [c.get_radius() for c in p.circles] == [c.radius for c in circles]
    at = [f for c in circles for f in (c.half_power[0], c.omega, c.half_power[1])]
    near = np.unique(np.abs(w[None, :] - np.array(at)[:, None]).argmin(axis=1))
    assert [t.get_text() for t in p.mark_texts] == [f"ω = {w[k]:.3g} rad/s" for k in near]
    np.testing.assert_array_equal(p.marks.get_xdata(), H.real[near])
    assert p.line.axes.get_aspect() == 1.0
    q = plot_nyquist(w, H, Figure().add_subplot(), marks=[1.0, 2.0])
    assert [t.get_text() for t in q.mark_texts] == ["ω = 1 rad/s", "ω = 2 rad/s"]
    with pytest.raises(ParameterError, match="circles must be ModalCircle"):
        plot_nyquist(w, H, circles=[1.0])
    with pytest.raises(ShapeError, match="one FRF"):
        plot_nyquist(w, np.ones((2, w.size)))


def test_plot_mac_annotations_legible_or_left_out():
    """Numbers are written where they fit at the legible size in the figure context
    (vibkit.plotting.cell_texts); a 60 x 60 MAC in a small axes leaves them out and says so."""
    A = vk.mac(vk.modes(vk.chain([1.0, 2.0, 3.0], [1.0, 1.0, 1.0])))
    im = plot_mac(A)
    assert len(im.texts) == 9 and not im.numbers_left_out
    assert im.texts[0].get_text() == "1.00"
    np.testing.assert_array_equal(im.get_array(), A)
    assert im.get_clim() == (0.0, 1.0)
    big = plot_mac(np.eye(60), Figure(figsize=(3, 3)).add_subplot())
    assert big.texts == [] and big.numbers_left_out and "numbers left out" in big.axes.get_title()
    with pytest.raises(ShapeError, match="values must be a non-empty"):
        plot_mac(np.ones(3))


@pytest.mark.parametrize("bad, where", [(2.0, "values[0, 1]=2.0"), (-0.5, "values[0, 1]=-0.5"),
                                        (1.0 + 1e-6, "values[0, 1]=1.000001")])
def test_plot_mac_refuses_values_outside_zero_one(bad, where):
    """A MAC lies in [0, 1] (Cauchy-Schwarz); values outside (beyond rounding, MAC_SLACK)
    are not a MAC and are refused with the first one named, before any axes are made."""
    A = np.eye(2)
    A[0, 1] = bad
    with pytest.raises(ParameterError, match=re.escape(where)):
        plot_mac(A)
    # the rounding of vk.mac (a few eps above 1 on the diagonal) is a MAC
    plot_mac(np.eye(2) * (1.0 + 4e-16), Figure().add_subplot())


def test_figures_honour_the_figure_context():
    """vibkit.plotting.context sets size, dpi and tick fonts of every new figure (the
    "lecture" values of the figure-context documentation: scale 1.3, tick 12 pt)."""
    with vp.context("lecture"):
        p = plot_magnification([0.1])
        b = plot_bode(W[1:], vk.frf(_chain(), W[1:])[0, 0])
        im = plot_mac(np.eye(2))
    for fig in (p.axes[0].figure, b.axes[0].figure):
        assert fig.get_size_inches() == pytest.approx([6.4 * 1.3, 5.2 * 1.3])
    for fig in (p.axes[0].figure, b.axes[0].figure, im.axes.figure):
        fig.canvas.draw()
        assert fig.axes[-1].yaxis.get_ticklabels()[0].get_fontsize() == 12.0
        assert fig.dpi == 100.0
    plt.close("all")


# ---- Nyquist labels and zoom panels (legible when projected) ----

def _rayleigh_chain():
    """The Rayleigh-damped three-mass chain of lecture 07 (5 % in modes 1 and 3): in H33 the
    circles are 27.4, 2.67 and 0.33 m/N across, and modes 2 and 3 meet near the origin."""
    from vibkit.damping import rayleigh_coefficients

    s0 = vk.models.three_dof_chain(m=1.0, k=1.0)
    om = vk.modes(s0).omega
    rc = rayleigh_coefficients(om[0], om[2], 0.05, 0.05)
    return vk.rayleigh(s0, rc.alpha, rc.beta)


NYQUIST_CASES = [  # (system, i, j, marks)
    (_rayleigh_chain(), 2, 2, None),
    (_rayleigh_chain(), 0, 2, None),
    (_rayleigh_chain(), 2, 2, 15),
    (_chain(1e-3), 0, 0, None),
    (_chain(1e-2), 1, 0, [0.9, 1.0, 1.1, 1.7, 1.8, 1.9]),
    (vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[0.05, 0.05]), 0, 0, None),
]


def _extents(texts, renderer):
    return [t.get_window_extent(renderer) for t in texts if t.get_visible()]


def _curve_points(ax, per_segment=16):
    """The FRF curves of ax in display pixels, each segment sampled at per_segment points
    (an independent check of the library's exact segment/box test: the samples are < 2 px
    apart here, less than the 2 px padding the library keeps around a label)."""
    pts = []
    for ln in ax.lines:
        if ln.get_gid() == "nyquist-curve":
            p = ax.transData.transform(np.column_stack([ln.get_xdata(), ln.get_ydata()]))
            u = np.linspace(0.0, 1.0, per_segment, endpoint=False)[None, :, None]
            pts.append((p[:-1, None, :] + u * (p[1:, None, :] - p[:-1, None, :])).reshape(-1, 2))
    return np.concatenate(pts)


def _rings(ax):
    """(centre, radius) of every modal circle patch of ax in display pixels."""
    out = []
    for c in ax.patches:
        if c.get_gid() == "nyquist-circle":
            (cx, cy), (ex, _) = ax.transData.transform([c.center, (c.center[0] + c.get_radius(), c.center[1])])
            out.append((np.array([cx, cy]), abs(ex - cx)))
    return out


def _box_radii(e, centre):
    """Nearest and farthest distance of the box e from a point (corners for the farthest)."""
    near = np.hypot(*(centre - np.clip(centre, [e.x0, e.y0], [e.x1, e.y1])))
    far = max(np.hypot(x - centre[0], y - centre[1]) for x in (e.x0, e.x1) for y in (e.y0, e.y1))
    return near, far


@pytest.mark.parametrize("ctx", ["notebook", "lecture"])
@pytest.mark.parametrize("zoom", [False, True])
@pytest.mark.parametrize("case", range(len(NYQUIST_CASES)))
def test_nyquist_labels_do_not_overlap(ctx, zoom, case):
    """In every panel, the visible frequency labels overlap neither each other nor a mark's
    dot and stay inside their axes (measured in display pixels after drawing); the label of
    the largest circle's natural frequency is always shown, and with zoom every panel shows
    the label of its own natural frequency."""
    s, i, j, marks = NYQUIST_CASES[case]
    w = np.linspace(0.01, 2.5, 3001)
    H = vk.frf(s, w)[i, j]
    circles = vk.modal_circles(s, i, j)
    with vp.context(ctx):
        p = plot_nyquist(w, H, circles=circles, marks=marks, zoom=zoom)
    fig = p.line.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    panels = [(p.axes[0], p.mark_texts)] + list(zip(p.axes[1:], p.zoom_texts))
    for ax, texts in panels:
        boxes = _extents(texts, r)
        box = ax.get_window_extent(r)
        dots = [ln for ln in ax.lines if ln.get_gid() == "nyquist-marks"]
        dot_px = ax.transData.transform(np.column_stack([dots[0].get_xdata(), dots[0].get_ydata()]))
        curve = _curve_points(ax)
        for a, e in enumerate(boxes):
            assert box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1
            assert not any(e.overlaps(f) for f in boxes[a + 1:])
            assert not any(e.contains(x, y) for x, y in dot_px)
            # neither the FRF curve nor a circle's dashed outline runs through a label
            assert not np.any((curve[:, 0] >= e.x0) & (curve[:, 0] <= e.x1)
                              & (curve[:, 1] >= e.y0) & (curve[:, 1] <= e.y1))
            for centre, rad in _rings(ax):
                near, far = _box_radii(e, centre)
                assert not near <= rad <= far
    if marks is None:
        big = int(np.argmax([c.diameter for c in circles]))
        k = int(np.abs(w - circles[big].omega).argmin())
        assert any(t.get_visible() and t.get_text() == f"ω = {w[k]:.3g} rad/s" for t in p.mark_texts)
        for texts in p.zoom_texts:
            assert sum(t.get_visible() for t in texts) >= 1
    plt.close("all")


@pytest.mark.parametrize("ctx", ["notebook", "lecture"])
def test_nyquist_label_outside_its_circle_when_the_sample_is_inside(ctx):
    """Mode 3 of H33 (lecture 07's chain) is not dominant: the curve leaves its circle and the
    half-power sample at 1.71 rad/s lies inside it (0.12 of 0.165 m/N from the centre).  Every
    label of the panel, that one included, lies wholly outside the circle's disk, each is
    shown, and the overview's labels carry the unit."""
    s = _rayleigh_chain()
    w = np.linspace(0.01, 2.5, 3001)
    H = vk.frf(s, w)[2, 2]
    circles = vk.modal_circles(s, 2, 2)
    c3 = circles[2]
    k = int(np.abs(w - c3.half_power[0]).argmin())
    assert abs(H[k] - c3.center) < 0.8 * c3.radius             # the case: the sample is inside
    with vp.context(ctx):
        p = plot_nyquist(w, H, circles=circles, zoom=True)
    fig = p.line.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    ax = p.axes[2]
    assert [t.get_text() for t in p.zoom_texts[1]] == [f"{w[q]:.3g}" for q in
                                                    np.abs(w[None, :] - np.array([[c3.half_power[0]], [c3.omega],
                                                                                  [c3.half_power[1]]])).argmin(1)]
    assert all(t.get_visible() for t in p.zoom_texts[1])
    (centre, rad), = _rings(ax)
    for e in _extents(p.zoom_texts[1], r):
        assert _box_radii(e, centre)[0] > rad
    assert "rad/s" in ax.get_title()
    assert all(t.get_text().endswith(" rad/s") for t in p.mark_texts)
    plt.close("all")


def test_nyquist_zoom_panels_show_the_small_circles():
    """zoom=True adds one panel per circle below a third of the largest (H33 of the lecture's
    chain: modes 2 and 3), each containing its whole circle at >= 20 % of the panel width;
    the overview keeps every dot but labels only the unzoomed circles."""
    from vibkit.plotting_frf import ZOOM_BELOW

    s = _rayleigh_chain()
    w = np.linspace(0.01, 2.5, 3001)
    H = vk.frf(s, w)[2, 2]
    circles = vk.modal_circles(s, 2, 2)
    small = [c for c in circles if c.diameter < ZOOM_BELOW * max(d.diameter for d in circles)]
    assert [c.mode for c in small] == [1, 2]
    with vp.context("lecture"):
        p = plot_nyquist(w, H, circles=circles, zoom=True)
    p.line.figure.canvas.draw()
    assert p.line.figure.get_size_inches() == pytest.approx([6.4 * 1.3, 4.4 * 1.3])   # lecture scale
    assert all(a.yaxis.get_ticklabels()[0].get_fontsize() == 12.0 for a in p.axes)
    assert len(p.axes) == 3 and len(p.zoom_texts) == 2
    for a, c in zip(p.axes[1:], small):
        (x0, x1), (y0, y1) = a.get_xlim(), a.get_ylim()
        assert x0 < c.center.real - c.radius and c.center.real + c.radius < x1
        assert y0 < c.center.imag - c.radius and c.center.imag + c.radius < y1
        assert c.diameter / (x1 - x0) >= 0.2
        assert a.get_title().startswith(f"mode {c.mode + 1}")
    assert len(p.marks.get_xdata()) == 9                     # 3 marks per circle, all dotted
    assert not any(t.get_visible() for t in p.mark_texts[3:])  # modes 2, 3: labelled in panels
    # a single-mode FRF has nothing to zoom: one axes
    s1 = vk.chain([1.0], [4.0], dampers=[0.04])
    q = plot_nyquist(w, vk.frf(s1, w)[0, 0], circles=vk.modal_circles(s1, 0, 0), zoom=True)
    assert len(q.axes) == 1 and q.zoom_texts == []
    # given axes: the overview and one per small circle
    fig = Figure()
    given = [fig.add_subplot(1, 3, q) for q in (1, 2, 3)]
    g = plot_nyquist(w, H, given, circles=circles, zoom=True)
    assert list(g.axes) == given
    with pytest.raises(ParameterError, match="sequence of 3 matplotlib Axes"):
        plot_nyquist(w, H, given[:2], circles=circles, zoom=True)
    with pytest.raises(ParameterError, match="zoom=True needs circles"):
        plot_nyquist(w, H, zoom=True)
    with pytest.raises(ParameterError, match="zoom must be True or False"):
        plot_nyquist(w, H, circles=circles, zoom="yes")
    plt.close("all")
