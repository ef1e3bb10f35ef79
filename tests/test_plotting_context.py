"""The figure context (vibkit.plotting.set_context / context): every plot and every explorer
takes its size, dpi and fonts; tick labels, legends and heat-map numbers are legible
(font size in pt * dpi / 72 >= 11 px at 100 % zoom) in "notebook" and "lecture"; bad names
are refused by name; the context comes back after a ``with`` block, also after an error.

Reference of every size check: the definition of a font's pixel height, s pt * dpi / 72
(72 pt per inch); the PNG's pixel size is the figure's size in inches times its dpi, exact up
to matplotlib's rounding to whole pixels (one pixel).
"""

from __future__ import annotations

import subprocess
import sys

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

import vibkit as vk
import vibkit.plotting as vp
from vibkit import mstmm as tm
from vibkit import widgets as vw
from vibkit.errors import OptionError

CONTEXTS = ("notebook", "lecture", "print")


@pytest.fixture(autouse=True)
def _notebook_context_and_no_figures_left():
    with matplotlib.rc_context():        # set_context sets rcParams: give the others theirs back
        yield
        vp.set_context("notebook")
    plt.close("all")


def _texts_px(fig):
    """Pixel heights of the visible tick labels, legend texts and heat-map numbers of ``fig``
    after a draw (the draw makes the ticks that the figure shows)."""
    fig.canvas.draw()
    ticks, other = [], []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for tick in axis.get_major_ticks():
                inside = lo - 1e-9 * abs(hi - lo) <= tick.get_loc() <= hi + 1e-9 * abs(hi - lo)
                for label in (tick.label1, tick.label2):
                    if label.get_visible() and label.get_text() and inside:
                        ticks.append(label.get_fontsize() * fig.dpi / 72)
        legend = ax.get_legend()
        if legend is not None:
            other += [t.get_fontsize() * fig.dpi / 72 for t in legend.get_texts()]
        for im in ax.images:
            other += [t.get_fontsize() * fig.dpi / 72 for t in getattr(im, "texts", [])]
    return ticks, other


def _plots():
    """One representative figure of every plotting function (ax=None: vibkit makes it)."""
    three = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]))
    t = np.linspace(0.0, 3.0, 31)
    w = np.linspace(0.0, 10.0, 101)
    cantilever = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="clamped", right="free")
    frame = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=2.0, EA=100.0, angle=0.5)], kind="planar")
    return {
        "plot_modes": lambda: vp.plot_modes(three)[0].axes,
        "plot_response": lambda: vp.plot_response(vk.free_response(vk.chain([1.0], [4.0]), t, [1.0]))[0].axes,
        "plot_orthogonality": lambda: vp.plot_orthogonality(vk.orthogonality(three), which="stiffness").axes,
        "plot_frf": lambda: vp.plot_frf(w, 1.0 / (1.0 - w**2 + 0.1j * w), labels=["H"])[0].axes,
        "plot_expansion": lambda: vp.plot_expansion(three, [1.0, 0.0, 0.0]).vector.axes,
        "plot_characteristic": lambda: vp.plot_characteristic(
            w, np.exp(w) * np.cos(w), counts=(w > 2).astype(int), yscale="symlog").line.axes,
        "plot_deflection": lambda: vp.plot_deflection(tm.modes(cantilever, n=2)[1]).line.axes,
        "plot_planar_shape": lambda: vp.plot_planar_shape(tm.modes(frame, n=1)[0]).deformed.axes,
    }


def _explorers():
    return {
        "modes": lambda: vw.modes_explorer("chain", n=4),
        "orthogonality": lambda: vw.orthogonality_explorer("star"),
        "expansion": lambda: vw.expansion_explorer(),
        "response": lambda: vw.response_explorer(nt=101),
        "mstmm": lambda: vw.mstmm_explorer(n_modes=8),
        "mstmm_response": lambda: vw.mstmm_response_explorer(nt=21),
    }


@pytest.mark.parametrize("name", CONTEXTS)
@pytest.mark.parametrize("plot", sorted(_plots()))
def test_every_plot_has_the_size_dpi_and_legible_ticks_of_its_context(name, plot):
    ctx = vp.CONTEXTS[name]
    with vp.context(name):
        ax = _plots()[plot]()
    fig = ax.figure
    assert fig.dpi == ctx.dpi
    assert np.allclose(fig.get_size_inches(), np.multiply((6.4, 4.0), ctx.scale))
    ticks, other = _texts_px(fig)
    assert ticks, f"{plot}: no tick label drawn"
    # tick labels carry the context's size (pinned: ticks made at draw time keep it)
    assert np.allclose(ticks, ctx.px(ctx.tick)), (plot, sorted(set(ticks)))
    if name != "print":          # on screen: every text at least 11 px at 100 % zoom
        assert min(ticks + other) >= vp.LEGIBLE_PX, (plot, min(ticks + other))


@pytest.mark.parametrize("name", CONTEXTS)
@pytest.mark.parametrize("explorer", sorted(_explorers()))
def test_every_explorer_renders_in_its_context_with_legible_ticks(name, explorer):
    from PIL import Image
    import io

    ctx = vp.CONTEXTS[name]
    with vp.context(name):
        ex = _explorers()[explorer]()
    assert ex.figure_context is ctx and ex.figure.dpi == ctx.dpi
    ex.redraw()
    png = Image.open(io.BytesIO(ex.view.value))
    w, h = ex.figure.get_size_inches() * ctx.dpi
    assert abs(png.size[0] - w) <= 1 and abs(png.size[1] - h) <= 1      # matplotlib rounds to pixels
    ticks, other = _texts_px(ex.figure)
    assert ticks and np.allclose(ticks, ctx.px(ctx.tick)), (explorer, sorted(set(ticks)))
    if name != "print":
        assert min(ticks + other) >= vp.LEGIBLE_PX, (explorer, min(ticks + other))


def test_an_explorer_keeps_its_context_in_its_callbacks():
    """Made in "lecture", changed after the global context went back to "notebook": the new
    heat-map numbers and ticks of the MSTMM explorer are the lecture's."""
    with vp.context("lecture"):
        ex = vw.mstmm_explorer(n_modes=3)
    before = dict(matplotlib.rcParams)
    ex.n_modes.value = 5           # new cell texts, new ticks on the map
    assert dict(matplotlib.rcParams) == before
    lec = vp.CONTEXTS["lecture"]
    assert len(ex.orth_image.texts) == 25 and not ex.orth_image.numbers_left_out
    ticks, other = _texts_px(ex.figure)
    assert np.allclose(ticks, lec.px(lec.tick))
    assert min(other) >= vp.LEGIBLE_PX and max(other) <= lec.px(lec.annotation) + 1e-9
    assert vp.get_context().name == "notebook"


def test_invalid_context_names_the_argument_and_changes_nothing():
    vp.set_context("print")
    for bad in ("slides", "Lecture", None, 3):
        with pytest.raises(OptionError, match=r"name must be one of 'notebook', 'lecture', 'print'; got"):
            vp.set_context(bad)
        with pytest.raises(OptionError, match="name must be one of"):
            with vp.context(bad):
                pass                                        # never reached
        assert vp.get_context().name == "print"
    with pytest.raises(OptionError, match="figsize is set by the figure context"):
        vp.subplots(figsize=(3, 2))


def test_context_is_restored_after_the_block_and_after_an_error():
    assert vp.get_context().name == "notebook"
    with vp.context("lecture") as ctx:
        assert ctx is vp.get_context() is vp.CONTEXTS["lecture"]
        with vp.context("print"):
            assert vp.get_context().name == "print"
        assert vp.get_context().name == "lecture"
    assert vp.get_context().name == "notebook"
    with pytest.raises(ZeroDivisionError):
        with vp.context("print"):
            1 / 0
    assert vp.get_context().name == "notebook"
    before = dict(matplotlib.rcParams)
    with pytest.raises(ZeroDivisionError):
        with vp.context("lecture"):
            vp.plot_frf([0.0, 1.0], [1.0, 2.0])
            1 / 0
    assert dict(matplotlib.rcParams) == before


def test_set_context_sets_the_rcparams_of_a_notebooks_own_texts():
    """A figure from vp.subplots, then the notebook's own title, legend and line: in the
    context set (like seaborn.set_context); plot functions themselves change no rcParams."""
    vp.set_context("lecture")
    lec = vp.CONTEXTS["lecture"]
    fig, ax = vp.subplots(size=(4, 3))
    (line,) = ax.plot([0, 1], [0, 1], label="a")
    title = ax.set_title("own title")
    legend = ax.legend()
    assert title.get_fontsize() == lec.title and legend.get_texts()[0].get_fontsize() == lec.legend
    assert line.get_linewidth() == lec.line and matplotlib.rcParams["font.size"] == lec.font
    before = dict(matplotlib.rcParams)
    vp.plot_modes(vk.modes(vk.chain([1.0, 1.0], [1.0, 1.0])))
    with vp.context("print"):
        assert matplotlib.rcParams["figure.dpi"] == 200.0
    assert dict(matplotlib.rcParams) == before


def test_contexts_are_one_layout_at_three_scales():
    """Font sizes grow with the figure: the ratio of each font to the figure scale is the
    notebook's within 10 % (print rounds to half points)."""
    nb = vp.CONTEXTS["notebook"]
    for ctx in vp.CONTEXTS.values():
        for field in ("font", "tick", "legend"):
            assert getattr(ctx, field) / ctx.scale == pytest.approx(getattr(nb, field) / nb.scale, rel=0.1)


# -- heat-map numbers -----------------------------------------------------------------------
def _orth(n):
    m = vk.modes(vk.chain([1.0] * n, [1.0] * n))
    return vk.orthogonality(m)


@pytest.mark.parametrize("name", ["notebook", "lecture"])
def test_heat_maps_keep_legible_numbers_or_say_they_left_them_out(name):
    with vp.context(name):
        small = vp.plot_orthogonality(_orth(8), which="stiffness")
        big = vp.plot_orthogonality(_orth(30))
    assert len(small.texts) == 64 and not small.numbers_left_out
    assert min(t.get_fontsize() for t in small.texts) * small.axes.figure.dpi / 72 >= vp.LEGIBLE_PX
    assert vp.NUMBERS_LEFT_OUT not in small.axes.get_title()
    # a number fits its cell: its drawn extent lies inside (the figure laid out and drawn)
    fig = small.axes.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    from vibkit._plot_axes import cell_pixels

    cw, ch = cell_pixels(small)
    for t in small.texts[:9]:
        e = t.get_window_extent(r)
        assert e.width < cw and e.height < ch
    assert big.texts == [] and big.numbers_left_out
    assert vp.NUMBERS_LEFT_OUT in big.axes.get_title()


def test_heat_map_numbers_forced_or_refused():
    im = vp.plot_orthogonality(_orth(30), annotate=True)
    assert len(im.texts) == 900 and im.texts[0].get_fontsize() == pytest.approx(vp.get_context().points(11.0))
    im = vp.plot_orthogonality(_orth(3), annotate=False)
    assert im.texts == [] and vp.NUMBERS_LEFT_OUT not in im.axes.get_title()


# -- integer counts, math labels -------------------------------------------------------------
def _integer_ticks(axis):
    from matplotlib.ticker import MaxNLocator

    loc = axis.get_major_locator()
    return isinstance(loc, MaxNLocator) and loc._integer


def test_counts_get_whole_number_ticks():
    w = np.linspace(0.0, 4.0, 81)
    for top in (1, 2, 3):                # few modes: where MaxNLocator would pick 0.5 steps
        p = vp.plot_characteristic(w, np.cos(w), counts=np.minimum(top, (w > 1).astype(int) * top))
        assert _integer_ticks(p.count_axes.yaxis)
        p.count_axes.figure.canvas.draw()
        locs = p.count_axes.get_yticks()
        assert np.all(locs == np.round(locs))
    ex = vw.mstmm_explorer(n_modes=2)
    assert _integer_ticks(ex.count_ax.yaxis)
    ex.redraw()
    assert np.all(ex.count_ax.get_yticks() == np.round(ex.count_ax.get_yticks()))


def test_axis_labels_use_symbols_not_spelled_greek():
    labels = []
    for make in _plots().values():
        for ax in make().figure.axes:
            labels += [ax.get_xlabel(), ax.get_ylabel(), ax.get_title()]
    for make in _explorers().values():
        for ax in make().figure.axes:
            labels += [ax.get_xlabel(), ax.get_ylabel(), ax.get_title()]
    words = ("omega", "lambda", "zeta", "theta")
    assert not [s for s in labels if any(w in s.lower() for w in words)]


# -- explorer defects ------------------------------------------------------------------------
def test_freight_cars_show_free_ends_and_no_walls():
    ex = vw.modes_explorer("chain", n=3, left="fixed", right="fixed")
    assert ex.motion_ax.get_xlabel().endswith("(walls: fixed ends)")
    ex.kind.value = "freight"
    assert (ex.left.value, ex.right.value) == ("free", "free") and ex.left.disabled and ex.right.disabled
    assert ex.motion_ax.get_xlabel().endswith("(free-free: no walls)")
    assert len(ex.walls.get_xdata()) == 0 and ex.modes.rigid[0]
    ex.kind.value = "torsional"             # the ends chosen before come back
    assert (ex.left.value, ex.right.value) == ("fixed", "fixed") and not ex.left.disabled
    assert ex.system.n == 3 and not ex.modes.rigid.any()
    ex.right.value = "free"
    assert ex.motion_ax.get_xlabel().endswith("(wall: fixed left end)")
    ex = vw.modes_explorer("freight", n=3)
    assert (ex.left.value, ex.right.value) == ("free", "free")
    assert ex.motion_ax.get_xlabel().endswith("(free-free: no walls)")
    ex.kind.value = "chain"                 # the constructor's ends (default fixed-free)
    assert (ex.left.value, ex.right.value) == ("fixed", "free")


def test_response_checkbox_shows_its_whole_label():
    ex = vw.response_explorer(nt=51)
    c = ex.compare
    assert c.description == "compare with direct integration"
    assert c.indent is False and c.layout.width == "auto"   # label beside the box, not cut at the indent


def test_mstmm_response_readout_names_the_damping_in_words():
    ex = vw.mstmm_response_explorer(nt=21)
    import re

    raw = re.compile(r"; (modal|none|rayleigh|diagonal|external)(?! damping)\b")   # a bare kind name
    text = ex.readout.value
    assert "; modal damping, ζ = 0.02 on every mode" in text and not raw.search(text)
    ex.zeta.value = 0.0
    assert "; undamped" in ex.readout.value and not raw.search(ex.readout.value)


def test_expansion_explorer_labels_a_normalised_vector_as_such():
    ex = vw.expansion_explorer()
    assert ex.vector_ax.get_ylabel() == "x / max |x| (normalised)"
    ex = vw.expansion_explorer(x=[0.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert ex.vector.value == "custom" and ex.vector_ax.get_ylabel() == "displacement [m]"
    ex.vector.value = "uniform"
    assert ex.vector_ax.get_ylabel() == "x / max |x| (normalised)"


def test_ipympl_canvases_have_no_figure_header():
    """Under ``%matplotlib widget``: explorers and vp.subplots hide ipympl's "Figure N"
    header (a fresh interpreter, so that this process keeps its Agg backend)."""
    code = ("import matplotlib; matplotlib.use('module://ipympl.backend_nbagg')\n"
            "import vibkit.plotting as vp; from vibkit.widgets import modes_explorer\n"
            "fig, ax = vp.subplots(); ex = modes_explorer()\n"
            "print(fig.canvas.header_visible, ex.uses_ipympl, ex.figure.canvas.header_visible)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "True", "False"]


@pytest.mark.parametrize("name", ["lecture", "print"])
@pytest.mark.parametrize("index", range(9))
def test_incremental_frames_equal_a_complete_draw_in_every_context(name, index):
    """The explorers' incremental frames (tests/test_widgets_frames.py, notebook context)
    are those a complete draw paints also at the lecture's and print's sizes, pixel for pixel."""
    from test_widgets_frames import MOVES, _control, _frame

    make, moves = MOVES[index]
    with vp.context(name):
        ex = make()
    for control, value in moves:
        _control(ex, control).value = value
        composed = _frame(ex)
        ex.redraw(full=True)
        np.testing.assert_array_equal(composed, _frame(ex), err_msg=f"after {control} = {value!r}")
