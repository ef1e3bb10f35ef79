"""vibkit.plotting: artists carry exactly the data given, axes are reused, nothing leaks.

References: the artists' data must equal the library's numbers bit for bit (they are copied,
not recomputed), so most comparisons are exact (``assert_array_equal``); derived quantities
name their closed form and tolerance where they appear.
"""

import numpy as np
import pytest

import matplotlib
import matplotlib.pyplot as plt

import vibkit as vk  # noqa: E402
from _references import assert_shows, contrast_ratio  # noqa: E402
from vibkit import plotting as vp  # noqa: E402
from vibkit.errors import OptionError, ParameterError, ShapeError  # noqa: E402


@pytest.fixture
def three():
    return vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]))


def test_plot_modes_lines_are_the_mode_shapes(three):
    lines = vp.plot_modes(three)
    assert len(lines) == 3
    for r, line in enumerate(lines):
        np.testing.assert_array_equal(line.get_xdata(), [1, 2, 3])
        np.testing.assert_array_equal(line.get_ydata(), three.shapes[:, r])
        # the label formats this very float with this format: equal digits by construction
        assert f"{three.omega[r]:.4g} rad/s" in line.get_label()
    ax = lines[0].axes
    assert [t.get_text() for t in ax.get_xticklabels()] == ["x1", "x2", "x3"]
    assert ax.get_legend() is not None


def test_plot_modes_subset_and_method_delegation(three):
    fig, ax = plt.subplots()
    lines = three.plot(ax=ax, modes_to_plot=[2, 0])
    assert [line.axes for line in lines] == [ax, ax]
    np.testing.assert_array_equal(lines[0].get_ydata(), three.shapes[:, 2])
    np.testing.assert_array_equal(lines[1].get_ydata(), three.shapes[:, 0])
    single = vp.plot_modes(three, ax=ax, modes_to_plot=1)
    np.testing.assert_array_equal(single[0].get_ydata(), three.shapes[:, 1])


def test_rigid_mode_label():
    m = vk.modes(vk.freight_cars([1.0, 1.0], [1.0]))
    lines = vp.plot_modes(m)
    assert "rigid body" in lines[0].get_label()


def test_ax_reuse_creates_no_figure(three):
    fig, ax = plt.subplots()
    before = plt.get_fignums()
    vp.plot_modes(three, ax=ax)
    o = vk.orthogonality(three)
    vp.plot_orthogonality(o, ax=ax, colorbar=False)
    vp.plot_frf(np.linspace(0, 2, 5), np.ones(5), ax=ax)
    vp.plot_expansion(three, [1.0, 0.0, 0.0], ax=ax, n_modes=2)
    vp.plot_characteristic(np.linspace(0, 1, 4), np.arange(4.0), ax=ax)
    vp.plot_deflection(np.linspace(0, 1, 4), np.zeros(4), ax=ax)
    assert plt.get_fignums() == before


def test_ax_none_makes_a_fresh_figure_each_time(three):
    a = vp.plot_modes(three)[0].axes
    b = vp.plot_modes(three)[0].axes
    assert a.figure is not b.figure
    assert len(plt.get_fignums()) == 2


def test_plot_modes_bad_input(three):
    with pytest.raises(ParameterError, match=r"modes_to_plot must hold mode indices in \[0, 3\); got 3"):
        vp.plot_modes(three, modes_to_plot=[3])
    with pytest.raises(ParameterError, match="modes must be a vibkit Modes"):
        vp.plot_modes(three.shapes)
    with pytest.raises(ParameterError, match="ax must be a matplotlib Axes"):
        vp.plot_modes(three, ax="left")
    with pytest.raises(ParameterError, match="at least one mode"):
        vp.plot_modes(three, modes_to_plot=[])


class _Resp:
    """A stand-in with the documented Response attributes (t, x, system)."""

    def __init__(self, t, x, system):
        self.t, self.x, self.system = t, x, system


def test_plot_response_lines_are_the_rows():
    s = vk.chain([1.0, 2.0], [1.0, 1.0])
    t = np.linspace(0.0, 2.0, 7)
    x = np.vstack([np.sin(t), np.cos(t)])
    lines = vp.plot_response(_Resp(t, x, s))
    for i, line in enumerate(lines):
        np.testing.assert_array_equal(line.get_xdata(), t)
        np.testing.assert_array_equal(line.get_ydata(), x[i])
        assert line.get_label() == s.dofs[i]
    (only,) = vp.plot_response(_Resp(t, x, s), dofs=["x2"])
    np.testing.assert_array_equal(only.get_ydata(), x[1])
    with pytest.raises(ShapeError, match=r"resp.x must have shape \(2, 7\)"):
        vp.plot_response(_Resp(t, x[:, :3], s))
    with pytest.raises(ParameterError, match="dof must be an index or one of"):
        vp.plot_response(_Resp(t, x, s), dofs=["x9"])


def test_plot_response_of_a_real_response():
    # vk.free_response of one mass on a spring: x = cos(2 t) for k = 4, m = 1 (closed form)
    t = np.linspace(0.0, 3.0, 31)
    r = vk.free_response(vk.chain([1.0], [4.0]), t, [1.0])
    (line,) = r.plot()
    np.testing.assert_array_equal(line.get_ydata(), r.x[0])
    # omega = sqrt(4) exactly; cos(omega t), omega t <= 6: error ~ eps omega t ~ 1e-15 (measured 0)
    np.testing.assert_allclose(line.get_ydata(), np.cos(2 * t), atol=1e-12)


def test_plot_orthogonality_image_is_the_normalised_matrix(three):
    # arbitrary vectors: the image must be A_ij / sqrt(A_ii A_jj) of A = XᵀMX (exact formula)
    X = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.3], [0.2, 0.0, 1.0]])
    o = vk.orthogonality(three.system, X)
    im = vp.plot_orthogonality(o)
    A = X.T @ three.system.M @ X
    d = np.sqrt(np.diag(A))
    # recomputed here, possibly in another order or with other (FMA) kernels: all entries of
    # A are sums of positive terms, so A and its normalisation carry <= ~6 roundings each
    # (6 eps = 1.3e-15 relative; measured 0 under both BLAS thread settings): rtol 1e-14
    np.testing.assert_allclose(im.get_array(), A / np.outer(d, d), rtol=1e-14)
    assert im.get_clim() == (-1.0, 1.0)
    assert len(im.texts) == 9
    assert_shows(im.texts[1].get_text(), A[0, 1] / (d[0] * d[1]), decimals=2, noise=1e-14)   # 0.4385
    raw = vp.plot_orthogonality(o, which="stiffness", normalized=False, annotate=False)
    np.testing.assert_array_equal(raw.get_array(), o.stiffness)
    assert raw.texts == []
    with pytest.raises(OptionError, match="which must be one of 'mass', 'stiffness'; got 'damping'"):
        vp.plot_orthogonality(o, which="damping")


def test_plot_frf_magnitude_log_scale():
    # single DOF receptance H = 1 / (k - m w^2 + i c w), m = k = 1, c = 0.1 (closed form)
    w = np.linspace(0.0, 3.0, 61)
    H = 1.0 / (1.0 - w**2 + 0.1j * w)
    (line,) = vp.plot_frf(w, H, omega_n=[1.0])
    # |H| by hypot, here and in plot_frf: within 1 ulp of each other on any libm (2 ulps,
    # 4.4e-16, for |2H| against 2|H| below); measured 0: rtol 1e-15
    np.testing.assert_allclose(line.get_ydata(), np.abs(H), rtol=1e-15)
    assert line.axes.get_yscale() == "log"
    lines = vp.plot_frf(w, np.vstack([H, 2 * H]), labels=["a", "b"])
    np.testing.assert_allclose(lines[1].get_ydata(), 2 * np.abs(H), rtol=1e-15)
    with pytest.raises(ShapeError, match=r"H must have shape \(61,\) or \(k, 61\)"):
        vp.plot_frf(w, H[:10])
    with pytest.raises(ShapeError, match="labels must have 2 entries"):
        vp.plot_frf(w, np.vstack([H, H]), labels=["a"])
    with pytest.raises(ParameterError, match="omega must be >= 0"):
        vp.plot_frf(-w, H)


def test_plot_frf_of_vk_frf():
    # vk.frf receptance; its peak near omega_1 of the lecture's 3-DOF chain (omega_1² = 0.19806)
    s = vk.modal_damping(vk.chain([1.0] * 3, [1.0] * 3), 0.02)
    w = np.linspace(0.05, 2.0, 400)
    H = vk.frf(s, w)
    (line,) = vp.plot_frf(w, H[2, 2])
    np.testing.assert_array_equal(line.get_ydata(), np.abs(H[2, 2]))
    assert abs(w[np.argmax(line.get_ydata())] - np.sqrt(0.19806)) < 0.01  # grid step 0.005


def test_truncated_expansion_against_hand_formula(three):
    # reference: mass-normalised modes give c = Xᵀ M x and error² = sum_{r>=k} c_r² (Parseval)
    x = np.array([0.3, -1.0, 2.0])
    X, M = three.shapes, three.system.M
    c = X.T @ M @ x
    for k in (1, 2, 3):
        e = vp.truncated_expansion(three, x, k)
        # same formulas, other evaluation order at most: |X|ᵀ|M||x| / |c| <= 2.2 and
        # |X||c| / |X c| <= 7.3 here, so a few roundings give <= ~5e-15 relative (measured
        # <= 3.7e-16 with LAPACK's drivers, a Cholesky + MRRR stand-in and either BLAS thread
        # setting); rtol 1e-13, and 1e-14 absolute on the error (<= 1; measured 3.2e-16)
        np.testing.assert_allclose(e.coefficients, c, rtol=1e-13)
        np.testing.assert_allclose(e.reconstruction, X[:, :k] @ c[:k], rtol=1e-13, atol=1e-15)
        assert e.error == pytest.approx(np.sqrt(np.sum(c[k:] ** 2) / (x @ M @ x)), abs=1e-14)
    with pytest.raises(ParameterError, match="n_modes must be <= 3; got 4"):
        vp.truncated_expansion(three, x, 4)
    with pytest.raises(ShapeError, match=r"x must have shape \(3,\)"):
        vp.truncated_expansion(three, [1.0, 2.0], 1)


def test_plot_expansion_lines(three):
    x = np.array([1.0, 0.0, 0.0])
    p = vp.plot_expansion(three, x, n_modes=1)
    np.testing.assert_array_equal(p.vector.get_ydata(), x)
    np.testing.assert_array_equal(p.reconstruction.get_ydata(), p.expansion.reconstruction)
    # error with one mode: sqrt(1 - c_1²), c_1 = X[0, 0] = 1/sqrt(1 + 1.8019² + 2.2470²) (the
    # lecture's shape to 4 decimals: their rounding moves the error by <= 3e-6; tolerance 1e-4)
    assert p.expansion.error == pytest.approx(np.sqrt(1 - 1 / (1 + 1.8019**2 + 2.2470**2)), abs=1e-4)
    full = vp.plot_expansion(three, x)
    # all modes: X Xᵀ M x = x up to eigh's M-orthonormality error, ~n eps = 7e-16 (measured
    # 1.1e-16 with every LAPACK driver and thread setting); atol 1e-14
    np.testing.assert_allclose(full.reconstruction.get_ydata(), x, atol=1e-14)


def test_plot_characteristic_roots_and_staircase():
    w = np.linspace(0.0, 10.0, 101)
    roots = np.pi / 2 + np.pi * np.arange(3)
    counts = np.searchsorted(roots, w, side="right")   # modes strictly below or at w
    p = vp.plot_characteristic(w, np.cos(w), roots=roots, counts=counts)
    np.testing.assert_array_equal(p.line.get_xdata(), w)
    np.testing.assert_array_equal(p.line.get_ydata(), np.cos(w))
    np.testing.assert_array_equal(p.roots.get_xdata(), roots)
    np.testing.assert_array_equal(p.roots.get_ydata(), 0.0 * roots)
    np.testing.assert_array_equal(p.counts.get_ydata(), counts)
    assert p.count_axes is not p.line.axes and p.counts.get_drawstyle() == "steps-post"
    bare = vp.plot_characteristic(w, np.cos(w))
    assert bare.roots is None and bare.counts is None and bare.count_axes is None
    wide = vp.plot_characteristic(w, np.exp(w) * np.cos(w), yscale="symlog")
    assert wide.line.axes.get_yscale() == "symlog"
    with pytest.raises(ShapeError, match=r"values must have the shape of omega \(101,\)"):
        vp.plot_characteristic(w, np.cos(w)[:-1])
    with pytest.raises(ShapeError, match="counts must have the shape of omega"):
        vp.plot_characteristic(w, np.cos(w), counts=[1, 2])
    with pytest.raises(OptionError, match="yscale must be one of 'linear', 'symlog'"):
        vp.plot_characteristic(w, np.cos(w), yscale="log")


def test_plot_deflection_line_and_points():
    x = np.array([0.0, 0.5, 1.0, 1.0, 2.0])   # repeated x: a jump at a zero-length spring
    y = np.array([0.0, 0.1, 0.3, 0.5, 0.9])
    p = vp.plot_deflection(x, y, points=([0.0, 1.0, 2.0], [0.0, 0.3, 0.9]), label="mode 1")
    np.testing.assert_array_equal(p.line.get_xdata(), x)
    np.testing.assert_array_equal(p.line.get_ydata(), y)
    np.testing.assert_array_equal(p.points.get_ydata(), [0.0, 0.3, 0.9])
    assert p.line.get_label() == "mode 1"
    with pytest.raises(ShapeError, match=r"x must be non-decreasing; x\[1\]=2.0 > x\[2\]=1.0"):
        vp.plot_deflection([0.0, 2.0, 1.0], [0.0, 0.0, 0.0])
    with pytest.raises(ShapeError, match=r"y must have the shape of x \(3,\)"):
        vp.plot_deflection([0.0, 1.0, 2.0], [0.0, 0.0])
    with pytest.raises(ShapeError, match="points must be two arrays of equal shape"):
        vp.plot_deflection(x, y, points=([0.0], [0.0, 1.0]))


def test_no_global_state_changed(three):
    before = dict(matplotlib.rcParams)
    vp.plot_modes(three)
    vp.plot_orthogonality(vk.orthogonality(three))
    assert dict(matplotlib.rcParams) == before


# -- MSTMM adapters ------------------------------------------------------------------------------
def _cantilever_shape(beta, x, L=1.0):
    """Closed-form cantilever mode: cosh bx - cos bx - s (sinh bx - sin bx)."""
    s = (np.cosh(beta * L) + np.cos(beta * L)) / (np.sinh(beta * L) + np.sin(beta * L))
    return np.cosh(beta * x) - np.cos(beta * x) - s * (np.sinh(beta * x) - np.sin(beta * x))


def test_deflection_line_of_a_cantilever_mode_matches_closed_form():
    # cantilever EI = rhoA = L = 1: beta_k = 1.8751041, 4.6940911 (omega = beta²); shapes in
    # closed form, compared after scaling to the tip value, to 1e-9 (bound: the roots are
    # exact to ~eps and cosh/sinh cancel ~e^(beta L) = 110: ~3e-14; measured 2.8e-14)
    from vibkit import mstmm as tm

    m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=2)
    for k in range(2):
        d = vp.deflection_line(m[k], n_per_member=30)
        assert d.x.size == 32 and d.x[0] == 0.0 and d.x[-1] == 1.0
        ref = _cantilever_shape(np.sqrt(m.omega[k]), d.x)
        np.testing.assert_allclose(d.y / d.y[-1], ref / ref[-1], rtol=1e-9, atol=1e-10)
        np.testing.assert_array_equal(d.x_points, [0.0, 1.0])
        np.testing.assert_allclose(d.y_points, m[k].Y, rtol=0)
        p = vp.plot_deflection(d.x, d.y, points=(d.x_points, d.y_points))
        np.testing.assert_array_equal(p.line.get_ydata(), d.y)


def test_deflection_line_of_a_static_response_with_a_spring_step():
    # cantilever EI = 1, L = 1, then a shear spring k = 4 and a free end with a tip load F = 1:
    # beam tip deflection F L³ / (3 EI) = 1/3 and Y(x) = F x² (3L - x) / (6 EI) (closed form);
    # the spring carries Q = F, so the points after it move by F / k = 0.25 more (|ΔY| check)
    from vibkit import mstmm as tm

    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    s = tm.static_response(c, loads=[tm.PointLoad(at=3, F=1.0)])
    d = vp.deflection_line(s, n_per_member=20)
    np.testing.assert_array_equal(d.x_points, [0.0, 1.0, 1.0, 1.0])
    beam = d.x < 1.0
    ref = d.x[beam] ** 2 * (3 - d.x[beam]) / 6
    # transfer matrices of one well-conditioned 4x4 problem: ~10 eps (measured 2.9e-16); 1e-12
    np.testing.assert_allclose(np.abs(d.y[beam]), ref, rtol=1e-12, atol=1e-15)
    assert abs(d.y_points[1]) == pytest.approx(1 / 3, rel=1e-12)
    assert abs(d.y_points[2] - d.y_points[1]) == pytest.approx(0.25, rel=1e-12)
    assert np.all(np.diff(d.x) >= 0)
    with pytest.raises(ParameterError, match="n_per_member must be >= 1"):
        vp.deflection_line(s, n_per_member=0)


def test_mstmm_objects_plot_directly():
    # plot_deflection(mode) samples the mode (deflection_line) and marks its points;
    # plot_characteristic(..., roots=ChainModes) marks its omega (same numbers, exact)
    from vibkit import mstmm as tm

    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5)])
    m = tm.modes(c, n=2)
    p = vp.plot_deflection(m[1])
    d = vp.deflection_line(m[1])
    np.testing.assert_array_equal(p.line.get_ydata(), d.y)
    np.testing.assert_array_equal(p.points.get_xdata(), [0.0, 1.0, 1.0])
    w = np.linspace(0.0, 1.2 * m.omega[-1], 50)
    q = vp.plot_characteristic(w, np.cos(w), roots=m)
    np.testing.assert_array_equal(q.roots.get_xdata(), m.omega)
    with pytest.raises(ParameterError, match="y must be given unless x is an MSTMM result"):
        vp.plot_deflection([0.0, 1.0])


# -- figure quality: layout, legends, contrast, symlog ticks, units ------------------------------
def _inside_figure(fig, tol=1.0):
    """True if every axes (with its tick labels, axis labels, title, legend) lies inside the
    figure after a draw; the reference is the figure bbox in pixels, tolerance 1 px."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    for ax in fig.axes:
        b = ax.get_tightbbox(r)
        if b.x0 < -tol or b.y0 < -tol or b.x1 > W + tol or b.y1 > H + tol:
            return False
    return True


def test_figures_made_by_vibkit_are_laid_out_and_keep_their_labels_inside(three):
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    t = np.linspace(0.0, 3.0, 31)
    w = np.linspace(0.0, 10.0, 101)
    artists = [vp.plot_modes(three)[0], vp.plot_orthogonality(vk.orthogonality(three)),
               vp.plot_frf(w, 1.0 / (1.0 - w**2 + 0.1j * w))[0],
               vp.plot_response(vk.free_response(vk.chain([1.0], [4.0]), t, [1.0]))[0],
               vp.plot_expansion(three, [1.0, 0.0, 0.0]).vector,
               vp.plot_characteristic(w, np.exp(w) * np.cos(w), counts=(w > 2).astype(int),
                                      yscale="symlog").line,
               vp.plot_deflection(w, np.sin(w)).line]
    for a in artists:
        fig = a.axes.figure
        assert isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine)
        assert _inside_figure(fig)


def test_plot_modes_legend_leaves_the_data_alone(three):
    # with a layout engine (ax=None) the legend sits right of the axes: its box starts at or
    # after the axes' right edge (pixels), so it cannot cover a line
    lines = vp.plot_modes(three)
    ax = lines[0].axes
    ax.figure.canvas.draw()
    assert ax.get_legend().get_window_extent().x0 >= ax.bbox.x1
    # a figure without a layout engine cannot make room: the legend goes where it covers least
    from matplotlib.figure import Figure

    plain = vp.plot_modes(three, Figure().add_subplot())[0].axes
    assert plain.get_legend()._loc == 0       # matplotlib's code of loc="best"


def test_plot_deflection_labels_connection_points_once():
    # three modes drawn into one axes: one "connection points" entry, one line per mode, each
    # line's points in the line's colour
    fig, ax = plt.subplots()
    x = np.linspace(0.0, 1.0, 5)
    ps = [vp.plot_deflection(x, (r + 1) * x, ax=ax, points=([0.0, 1.0], [0.0, r + 1.0]), label=f"mode {r + 1}")
          for r in range(3)]
    labels = [t.get_text() for t in ax.legend().get_texts()]
    assert labels == ["mode 1", "connection points", "mode 2", "mode 3"]
    assert len(labels) == len(set(labels))
    assert all(p.points.get_color() == p.line.get_color() for p in ps)
    assert len({p.line.get_color() for p in ps}) == 3


_contrast_ratio = contrast_ratio


@pytest.mark.parametrize("which", ["mass", "stiffness"])
def test_orthogonality_cell_numbers_contrast_with_their_cells(three, which):
    # a spoiled basis gives dark (|v| ~ 1) and light (|v| ~ 0) cells; every number must reach
    # the WCAG AA contrast 4.5 against its own cell colour (black on dark red is ~1.6)
    X = np.array([[1.0, 0.9, 0.0], [0.0, 1.0, 0.3], [0.2, 0.0, 1.0]])
    im = vp.plot_orthogonality(vk.orthogonality(three.system, X), which=which)
    a = im.get_array()
    assert len(im.texts) == 9            # both maps are annotated for small matrices
    for t, v in zip(im.texts, np.ravel(a)):
        # the cell's own float with the documented format (no "-0.00"): equal by construction
        assert t.get_text() == f"{np.round(v, 2) + 0.0:.2f}"
        assert _contrast_ratio(t.get_color(), im.cmap(im.norm(v))) >= 4.5
    assert {t.get_color() for t in im.texts} == {"white", "black"}
    assert "A_{ij}" in im.axes.get_title()     # the title states the normalisation


def test_normalized_matrix_ignores_the_zero_stiffness_of_a_rigid_mode():
    # freight cars: the rigid mode has X_1ᵀ K X_1 = 0 and X_1ᵀ K X_j = 0 (exact, K 1 = 0); to
    # rounding both are ~1e-16, and dividing by sqrt(B_11) would show O(1) noise
    # elastic off-diagonals: eigh's K-orthogonality error ~ n eps lambda_max / sqrt(lambda_i
    # lambda_j) ~ 2e-15 (measured 2.8e-16 with every driver): 1e-6 would catch O(1) noise
    m = vk.modes(vk.freight_cars([1.0, 2.0, 1.5], [1.0, 3.0]))
    B = vk.orthogonality(m).stiffness
    N = vp.normalized_matrix(B)
    assert np.max(np.abs(N - np.diag(np.diag(N)))) < 1e-6
    np.testing.assert_allclose(np.diag(N)[1:], 1.0, rtol=1e-12)
    assert vp.max_off_diagonal(B) < 1e-6
    # 1/sqrt(2*2) = 0.5 up to ~3 roundings (measured 1 ulp = 2.2e-16): 1e-14
    assert vp.max_off_diagonal([[2.0, 1.0], [1.0, 2.0]]) == pytest.approx(0.5, rel=1e-14, abs=0)


def test_symlog_characteristic_has_few_ticks_that_do_not_overlap():
    # a plain-determinant-like function (e^lambda cos lambda over 45 decades of |f|): the
    # labelled ticks are 0 and at most 3 decades either side, and no two labels overlap
    w = np.linspace(0.5, 45.0, 4001)
    fig, ax = plt.subplots(figsize=(5, 3.2), dpi=80, layout="constrained")
    p = vp.plot_characteristic(w, np.exp(w) * np.cos(w), ax=ax, yscale="symlog")
    fig.canvas.draw()
    lo, hi = ax.get_ylim()
    ticks = [t for t in ax.get_yticks() if lo <= t <= hi]
    assert 0.0 in ticks and len(ticks) <= 7
    boxes = sorted((t.get_window_extent() for t in ax.get_yticklabels()
                    if t.get_text() and lo <= t.get_position()[1] <= hi), key=lambda b: b.y0)
    assert len(boxes) == len(ticks)
    assert all(lo.y1 <= hi.y0 for lo, hi in zip(boxes, boxes[1:]))
    lt = p.line.axes.yaxis.get_transform().linthresh
    assert lt == vp.symlog_linthresh(np.exp(w) * np.cos(w))
    assert vp.symlog_linthresh(np.zeros(3)) == 1.0


def test_symlog_linthresh_and_ticks_by_hand():
    # 10th percentile of the non-zero |v| (numpy's linear interpolation: 1e-30 + 0.9 (1e-3 -
    # 1e-30) = 9e-4 here), floored at 1e-24 max|v| (20 samples of 1e-40 and one 1: the floor);
    # a few roundings each (measured <= 1.2e-16 relative); abs=0, else pytest's default
    # absolute 1e-12 would accept anything below 1e-12 for 1e-24
    v = np.array([1e-30, 1e-3, 1e-2, 1e-1, 1.0, 10.0, -100.0, 1e3, 1e4, 1e5])
    assert vp.symlog_linthresh(v) == pytest.approx(9e-4, rel=1e-12, abs=0)
    assert vp.symlog_linthresh([0.0, 2.0, -4.0]) == pytest.approx(2.2, rel=1e-12, abs=0)
    assert vp.symlog_linthresh([1e-40] * 20 + [1.0]) == pytest.approx(1e-24, rel=1e-14, abs=0)
    ticks = vp.symlog_ticks(1.0, 1e15)       # 15 decades: a tick every 5, the lowest kept
    assert ticks == [-1e15, -1e10, -1e5, 0.0, 1e5, 1e10, 1e15]


def test_axis_labels_carry_units():
    assert vp.dof_quantity(("x1", "x2", "x3")) == "displacement [m]"
    assert vp.dof_quantity(("theta1", "theta2")) == "rotation [rad]"
    assert vp.dof_quantity(("y", "theta")) == "x [m or rad]"
    assert vp.dof_quantity(("a", "b")) == "x [m or rad]"
    t = np.linspace(0.0, 1.0, 5)
    r = vk.free_response(vk.torsional_chain([1.0], [1.0], left="fixed"), t, [0.1])
    assert r.plot()[0].axes.get_ylabel() == "rotation [rad]"
    w = np.linspace(0.0, 2.0, 5)
    for kind, unit in (("receptance", "[m/N]"), ("mobility", "[m/(N s)]"), ("accelerance", "[m/(N s²)]")):
        (line,) = vp.plot_frf(w, np.ones(5), kind=kind)
        assert line.axes.get_ylabel() == f"|H(ω)| {unit}" and line.axes.get_xlabel() == "ω [rad/s]"
    with pytest.raises(OptionError, match="kind must be one of 'receptance', 'mobility', 'accelerance'"):
        vp.plot_frf(w, np.ones(5), kind="inertance")
    assert vp.plot_deflection(t, t).line.axes.get_ylabel() == "deflection Y [m]"


def test_assert_shows_reference_accepts_only_the_rounding_of_the_value():
    # the printed-number reference of these tests: half a unit of the last digit + noise
    assert_shows("0.44", 0.4385, decimals=2, noise=0.0)
    assert_shows("6.2e-04", 6.226e-4, significant=2, noise=0.0)
    for text in ("0.43", "0.45", "0.440", "4.4e-01"):
        with pytest.raises(AssertionError):
            assert_shows(text, 0.4385, decimals=2, noise=0.0)
    with pytest.raises(AssertionError):
        assert_shows("6.3e-04", 6.226e-4, significant=2, noise=0.0)
    # on a rounding boundary (within its noise) either neighbour is right, nothing else
    for text in ("0.12", "0.13"):
        assert_shows(text, 0.125 + 1e-15, decimals=2, noise=1e-14)
    with pytest.raises(AssertionError):
        assert_shows("0.14", 0.125, decimals=2, noise=1e-14)
