"""Explorers' frames and figures: a fast (blitted) update paints the frame a full draw paints;
the figures are laid out, keep their labels inside, use one normalisation and readable numbers
and ticks, and label their axes with units.

References and tolerances
-------------------------
* Fast updates: the frame after a complete Agg draw must equal, pixel for pixel, the frame the
  fast path composed from the saved background and the animated artists.
* Layout: the figure bbox in pixels (1 px tolerance) must hold every axes with its tick labels,
  axis labels, titles and legends; stored positions reused for the same margins equal what the
  constrained layout computes afresh (to 1e-12 in figure coordinates).
* Mixed basis of the repeated eigenspace at angle theta: X_aᵀ M (cos theta X_a + sin theta X_b)
  = cos theta for M-orthonormal X_a, X_b (exact), to 1e-12.
* Contrast of the numbers in the maps with their cells: WCAG 2 contrast ratio >= 4.5
  (definition in ``_references.contrast_ratio``).
* Numbers shown as text (readouts, cell labels) are compared as numbers: within half a unit
  of the last printed digit plus the value's error bound (``_references.assert_shows``).
"""

import re

import numpy as np
import pytest

import ipywidgets  # noqa: F401  (a hard dependency: a broken install must fail, not skip)
import matplotlib.pyplot as plt

import vibkit as vk  # noqa: E402
from _references import assert_shows, contrast_ratio  # noqa: E402
from vibkit.widgets import (expansion_explorer, modes_explorer, mstmm_explorer,  # noqa: E402
                            orthogonality_explorer, response_explorer)
from vibkit.widgets.mstmm_response import mstmm_response_explorer  # noqa: E402


# -- fast updates (blitting) -------------------------------------------------------------------
def _frame(ex):
    return np.array(ex.figure.canvas.buffer_rgba(), copy=True)


@pytest.mark.parametrize("make, control, value", [
    (lambda: modes_explorer("chain", n=4), "phase", 7),
    (lambda: modes_explorer("chain", n=4), "mode", 3),
    (lambda: modes_explorer("chain", n=4), "mass", 1.05),
    (lambda: orthogonality_explorer("star"), "angle", 40.0),
    (lambda: expansion_explorer(), "n_modes", 4),
    (lambda: response_explorer(nt=201), "Omega", 1.0),
    (lambda: mstmm_explorer(n_modes=3), "mode", 2),
])
def test_fast_update_blits_the_same_frame_a_full_draw_paints(make, control, value):
    # reference: the frame after a complete Agg draw must equal, pixel for pixel, the frame
    # the fast path composed from the saved background and the animated artists
    ex = make()
    draws = []
    ex.figure.canvas.mpl_connect("draw_event", lambda event: draws.append(1))
    png = ex.view.value
    getattr(ex, control).value = value
    assert draws == [], "a slider that changes artist data only should not trigger a full draw"
    assert ex.view.value != png
    fast = _frame(ex)
    ex.redraw(full=True)
    assert draws == [1]
    np.testing.assert_array_equal(fast, _frame(ex))


def test_layout_change_takes_a_full_draw():
    ex = modes_explorer("chain", n=4)
    draws = []
    ex.figure.canvas.mpl_connect("draw_event", lambda event: draws.append(1))
    ex.n.value = 5
    assert draws == [1]
    assert [t.get_text() for t in ex.shape_ax.get_xticklabels()] == [f"x{i}" for i in range(1, 6)]


def test_explorers_leave_pyplot_alone_under_agg():
    # under a non-widget backend the figures live outside pyplot (nothing to close, no leak)
    plt.close("all")
    exs = [modes_explorer(), orthogonality_explorer(), expansion_explorer(), response_explorer(nt=51),
           mstmm_explorer(n_modes=2), mstmm_response_explorer(nt=11)]
    assert plt.get_fignums() == []
    assert all(not ex.uses_ipympl and len(ex.view.value) > 1000 for ex in exs)


# -- figure quality: layout, one normalisation, readable numbers and ticks ---------------------
def _planar_frame():
    """A planar L-frame for the MSTMM explorers (its physics: tests/test_widgets_mstmm_chains.py)."""
    beam = dict(EI=2.0, rhoA=1.5, EA=400.0)
    return vk.mstmm.Chain([vk.mstmm.Beam(L=1.0, angle=np.pi / 2, **beam), vk.mstmm.Beam(L=0.8, **beam)],
                          kind="planar")


_EXPLORERS = [lambda: modes_explorer("chain", n=4), lambda: modes_explorer("torsional", n=10),
              lambda: orthogonality_explorer("star"), lambda: expansion_explorer(),
              lambda: response_explorer(nt=51), lambda: mstmm_explorer(n_modes=3),
              lambda: mstmm_response_explorer(nt=11),
              lambda: mstmm_explorer(chain=_planar_frame(), n_modes=3),
              lambda: mstmm_response_explorer(chain=_planar_frame(), nt=11)]


@pytest.mark.parametrize("make", _EXPLORERS)
def test_explorer_figure_is_laid_out_and_keeps_its_labels_inside(make):
    # reference: the figure bbox in pixels (1 px tolerance) must hold every axes with its tick
    # labels, axis labels, titles and legends (a fixed size at dpi 80 without a layout engine
    # clipped the x labels)
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    ex = make()
    assert isinstance(ex.layout_engine, ConstrainedLayoutEngine) and ex.layouts_computed >= 1
    r = ex.figure.canvas.get_renderer()
    W, H = ex.figure.bbox.width, ex.figure.bbox.height
    for ax in ex.figure.axes:
        b = ax.get_tightbbox(r)
        assert b.x0 >= -1 and b.y0 >= -1 and b.x1 <= W + 1 and b.y1 <= H + 1, ax


def test_explorer_layout_is_reused_for_the_same_margins_and_matches_a_fresh_one():
    # n 4 -> 5 -> 4: the second n = 4 reuses the stored positions, which must equal what the
    # constrained layout computes afresh for that state (to 1e-12 in figure coordinates)
    ex = modes_explorer("chain", n=4)
    ex.n.value = 5
    done = ex.layouts_computed
    ex.n.value = 4
    assert ex.layouts_computed == done
    cached = [ax.get_position().bounds for ax in ex.figure.axes]
    ex.layout_engine.execute(ex.figure)
    np.testing.assert_allclose(cached, [ax.get_position().bounds for ax in ex.figure.axes], atol=1e-12)


def _readout_numbers(ex, names=("XᵀMX", "XᵀKX")):
    return [float(re.search(rf"{n} ([0-9.e+-]+)", ex.readout.value).group(1)) for n in names]


def test_orthogonality_readout_and_maps_use_one_normalisation():
    # star at 45°: within the repeated eigenspace XᵀKX = omega² XᵀMX with omega² = 1, so both
    # maps show cos 45° = 0.7071 (exact) at (a, b), and the readout states the same numbers
    # (3 digits) as the largest off-diagonal of each map
    ex = orthogonality_explorer("star", angle=45.0)
    a, b = ex.modes.clusters[0]
    for im in (ex.mass_image, ex.stiffness_image):
        A = im.get_array()
        assert A[a, b] == pytest.approx(np.sqrt(0.5), rel=1e-12)
        assert_shows(im.texts[a * 4 + b].get_text(), np.sqrt(0.5), decimals=2, noise=1e-12)
    m_err, k_err = _readout_numbers(ex)
    # the readout has 3 significant digits: within half a unit, <= 5e-3 relative (measured 1.5e-4)
    off = ~np.eye(4, dtype=bool)
    for im, shown in ((ex.mass_image, m_err), (ex.stiffness_image, k_err)):
        assert shown == pytest.approx(np.max(np.abs(im.get_array()[off])), rel=5e-3)
    assert k_err == pytest.approx(0.707, rel=1e-3) and "√(A" in ex.readout.value
    ex.case.value = "chain"
    ex.perturbation.value = 0.2
    m_err, k_err = _readout_numbers(ex)
    assert k_err == pytest.approx(np.max(np.abs(ex.stiffness_image.get_array()[~np.eye(3, dtype=bool)])),
                                  rel=5e-3)


_contrast_ratio = contrast_ratio


def test_orthogonality_explorer_numbers_in_both_maps_contrast_with_their_cells():
    # both maps carry n² numbers; each is white on a dark cell, black on a light one, reaching
    # WCAG contrast 4.5 (definition in _contrast_ratio)
    ex = orthogonality_explorer("star", angle=45.0)
    for im in (ex.mass_image, ex.stiffness_image):
        assert len(im.texts) == 16
        for t, v in zip(im.texts, im.get_array().ravel()):
            assert _contrast_ratio(t.get_color(), im.cmap(im.norm(v))) >= 4.5
    ex.angle.value = 90.0                 # orthogonal again: the 0.71 cells turn light, text black
    a, b = ex.modes.clusters[0]
    assert ex.stiffness_image.texts[a * 4 + b].get_color() == "black"


def test_mstmm_explorer_map_numbers_readout_and_symlog_ticks():
    ex = mstmm_explorer(n_modes=3)
    assert len(ex.orth_image.texts) == 9 and ex.orth_image.texts[0].get_color() == "white"
    ex.n_modes.value = 5
    assert len(ex.orth_image.texts) == 25
    assert sum(t.axes is ex.orth_ax for t in ex.orth_ax.texts) == 25      # old ones removed
    assert "(as in the map)" in ex.readout.value
    ex.function.value = "naive"
    ex.redraw()
    lo, hi = ex.char_ax.get_ylim()
    ticks = [t for t in ex.char_ax.get_yticks() if lo <= t <= hi]
    assert 0.0 in ticks and len(ticks) <= 7
    boxes = sorted((t.get_window_extent() for t in ex.char_ax.get_yticklabels()
                    if t.get_text() and lo <= t.get_position()[1] <= hi), key=lambda b: b.y0)
    assert len(boxes) == len(ticks) and all(p.y1 <= q.y0 for p, q in zip(boxes, boxes[1:]))


def test_explorer_axis_labels_carry_units():
    assert response_explorer(nt=51).time_ax.get_ylabel() == "displacement [m]"
    tors = response_explorer(vk.torsional_chain([1.0, 1.0], [1.0, 1.0], left="fixed"), nt=51)
    assert tors.time_ax.get_ylabel() == "rotation [rad]" and tors.frf_ax.get_ylabel() == "|H(ω)| [rad/(N m)]"
    assert response_explorer(nt=51).frf_ax.get_ylabel() == "|H(ω)| [m/N]"
    # a named vector is scaled to max 1 (a shape); a vector of one's own keeps its unit
    assert expansion_explorer().vector_ax.get_ylabel() == "x / max |x| (normalised)"
    assert expansion_explorer(x=[1.0, 0, 0, 0, 0, 0]).vector_ax.get_ylabel() == "displacement [m]"
    assert mstmm_explorer(n_modes=2).char_ax.get_xlabel() == "ω [rad/s]"
