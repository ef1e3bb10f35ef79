"""Incremental frames (vibkit/widgets/_frames.py): what a control move composes from the last
frame must be what a complete draw paints, and it must draw less.

Reference: after every move, the explorer's canvas is compared pixel for pixel with the frame
a complete Agg draw of the same figure paints (``ex.redraw(full=True)``).  Both are rasters
of the same artists by the same renderer; the incremental path only copies pixels (saved
backgrounds of axes groups, unchanged heat-map cells), so the tolerance is zero.  The
explorers are tested through every kind of control (sliders that move animated artists,
sliders and menus that change limits, ticks, titles or the number of axes, heat maps whose
cells partly change), one move at a time and in sequences without a complete draw between.
"""

import numpy as np
import pytest

import matplotlib.text
from vibkit import mstmm as tm
from vibkit.widgets import (expansion_explorer, modes_explorer, mstmm_explorer, mstmm_response_explorer,
                            orthogonality_explorer, response_explorer)


def _frame(ex):
    return np.array(ex.figure.canvas.buffer_rgba(), copy=True)


def _l_frame():
    beam = dict(EI=2.0, rhoA=1.5, EA=400.0)
    return tm.Chain([tm.Beam(L=1.0, angle=np.pi / 2, **beam), tm.Beam(L=0.8, **beam)], kind="planar")


def _tilted(angle=0.3):
    b = dict(EI=1.0, rhoA=1.0, L=0.5, EA=100.0, angle=angle)
    return tm.Chain([tm.Beam(**b), tm.Beam(**b)], left="clamped", right="free", kind="planar")


def _control(ex, name):
    return ex.parameters[name] if name in getattr(ex, "parameters", {}) else getattr(ex, name)


# (explorer, [(control, value), ...]): every move of the list in turn
MOVES = [
    (lambda: modes_explorer("chain", n=4),
     [("phase", 5), ("phase", 9), ("mode", 3), ("mass", 1.05), ("mass", 1.6), ("stiffness", 2.0),
      ("n", 5), ("mode", 5), ("right", "fixed"), ("kind", "freight")]),
    (lambda: orthogonality_explorer("star"),
     [("angle", 40.0), ("angle", 45.0), ("angle", 135.0), ("perturbation", 0.05),
      ("perturbation", 0.1), ("angle", 90.0), ("perturbation", 0.0), ("case", "chain"),
      ("perturbation", 0.2), ("case", "star")]),
    (lambda: expansion_explorer(), [("n_modes", 2), ("n_modes", 4), ("vector", "tip load"), ("n_modes", 1)]),
    (lambda: response_explorer(nt=201),
     [("Omega", 1.0), ("Omega", 1.05), ("F0", 0.5), ("Omega", 0.3), ("zeta", 0.1), ("x0", -0.5),
      ("compare", True), ("v0", 0.5)]),
    (lambda: mstmm_explorer(n_modes=3),
     [("mode", 2), ("mass_ratio", 0.5), ("mass_ratio", 0.55), ("spring", 10.0), ("n_modes", 4),
      ("mode", 4), ("function", "naive"), ("mass_ratio", 0.6), ("function", "scaled"), ("n_modes", 2)]),
    (lambda: mstmm_response_explorer(nt=21),
     [("time", 5), ("time", 7), ("mass_ratio", 0.4), ("zeta", 0.05), ("n_modes", 2), ("time", 20)]),
    (lambda: mstmm_explorer(chain=_l_frame(), n_modes=3),
     [("mode", 2), ("mode", 3), ("function", "naive"), ("n_modes", 4), ("mode", 1)]),
    (lambda: mstmm_explorer(chain=_tilted, params={"angle": (0.2, 0.6)}, n_modes=2),
     [("angle", 0.31), ("angle", 0.33), ("mode", 2), ("angle", 0.55)]),
    (lambda: mstmm_response_explorer(chain=_l_frame(), nt=21), [("time", 3), ("time", 11), ("n_modes", 2)]),
]


@pytest.mark.parametrize("make, moves", MOVES)
def test_every_move_composes_the_frame_a_complete_draw_paints(make, moves):
    ex = make()
    for name, value in moves:
        _control(ex, name).value = value
        composed = _frame(ex)
        ex.redraw(full=True)
        np.testing.assert_array_equal(composed, _frame(ex), err_msg=f"after {name} = {value!r}")


@pytest.mark.parametrize("make, moves", MOVES)
def test_a_sequence_of_moves_composes_the_frame_a_complete_draw_paints(make, moves):
    # no complete draw in between but those the moves themselves need: what each move keeps
    # of the last frame must still be right after the next ones
    ex = make()
    for name, value in moves:
        _control(ex, name).value = value
    composed = _frame(ex)
    ex.redraw(full=True)
    np.testing.assert_array_equal(composed, _frame(ex))


@pytest.fixture
def text_draws(monkeypatch):
    """Counts the Text.draw calls (each renders the text's glyphs) during a move."""
    calls = []
    draw = matplotlib.text.Text.draw

    def counted(self, renderer):
        calls.append(self.get_text())
        return draw(self, renderer)

    monkeypatch.setattr(matplotlib.text.Text, "draw", counted)
    return calls


def test_heat_map_cells_are_drawn_again_only_where_they_changed(text_draws):
    # star system at 90 -> 40 degrees: only the cells of the repeated pair change (2 x 2 off
    # the diagonal of each map, and nothing else), of the 2 x 16 cell texts
    ex = orthogonality_explorer("star")
    before = [t.get_text() for im in (ex.mass_image, ex.stiffness_image) for t in im.texts]
    text_draws.clear()
    ex.angle.value = 40.0
    after = [t.get_text() for im in (ex.mass_image, ex.stiffness_image) for t in im.texts]
    changed = sum(a != b for a, b in zip(before, after))
    assert 0 < changed < 32 and len(text_draws) <= changed + 4
    assert ex.frames.complete_draws == 1


def test_groups_where_nothing_changed_keep_their_pixels(text_draws):
    # another mode of the MSTMM explorer changes the shape axes only: no text of the
    # orthogonality map or of any axes is drawn
    ex = mstmm_explorer(n_modes=4)
    text_draws.clear()
    ex.mode.value = 3
    assert text_draws == [] and ex.frames.complete_draws == 1


def test_axes_whose_ticks_change_are_drawn_again_on_their_own():
    # masses n 4 -> 5 in the modes explorer: new ticks and limits, the same layout (both
    # states laid out once before), so those axes are drawn again without a complete draw
    ex = modes_explorer("chain", n=4)
    ex.n.value = 5
    ex.n.value = 4
    complete, axes = ex.frames.complete_draws, ex.frames.static_draws
    ex.n.value = 5
    assert ex.frames.complete_draws == complete and ex.frames.static_draws == axes + 1
    composed = _frame(ex)
    ex.redraw(full=True)
    np.testing.assert_array_equal(composed, _frame(ex))


@pytest.mark.parametrize("colour", ["0.9", "#fdf6e3", (0.2, 0.3, 0.4)])
def test_regions_are_cleared_to_the_figure_colour(colour):
    # a cleared region must hold the figure colour exactly as Agg paints it
    ex = modes_explorer("chain", n=4)
    ex.figure.set_facecolor(colour)
    ex.redraw(full=True)
    axes = ex.frames.static_draws
    for n in (5, 4, 5):
        ex.n.value = n
        composed = _frame(ex)
        ex.redraw(full=True)
        np.testing.assert_array_equal(composed, _frame(ex))
    assert ex.frames.static_draws > axes


def test_a_new_layout_takes_a_complete_draw():
    # a title of three lines over the characteristic function: the axes move, all is drawn
    ex = mstmm_explorer(chain=_l_frame(), n_modes=3)
    complete = ex.frames.complete_draws
    before = [ax.get_position().bounds for ax in ex.figure.axes]
    ex.char_ax.set_title("one\ntwo\nthree", y=1.0)
    ex.redraw(full=False)
    assert ex.frames.complete_draws == complete + 1
    assert [ax.get_position().bounds for ax in ex.figure.axes] != before
    ex.mode.value = 2
    assert ex.frames.complete_draws == complete + 1


@pytest.mark.parametrize("chain", [None, _l_frame()], ids=["tip", "planar"])
def test_function_toggle_keeps_the_layout(chain):
    # the naive determinant's tick labels (10^4) and the scaled function's (10^-1) differ in
    # width; the y label sits where the widest of them leaves room: no axes moves, only the
    # characteristic function's axes are drawn again, the frame equals a complete draw
    # (pixel for pixel), and the y label never overlaps a tick label
    ex = mstmm_explorer(chain=chain, n_modes=3)
    renderer = ex.figure.canvas.get_renderer()
    before = [ax.get_position().bounds for ax in ex.figure.axes]
    complete = ex.frames.complete_draws
    for f in ("naive", "scaled", "naive"):
        ex.function.value = f
        assert ex.characteristic.function == f
        assert [ax.get_position().bounds for ax in ex.figure.axes] == before
        assert ex.frames.complete_draws == complete
        label = ex.char_ax.yaxis.label.get_window_extent(renderer)
        ticks = [t.get_window_extent(renderer) for t in ex.char_ax.get_yticklabels() if t.get_text()]
        assert ticks and label.x1 <= min(b.x0 for b in ticks)
        composed = _frame(ex)
        ex.redraw(full=True)
        complete = ex.frames.complete_draws
        np.testing.assert_array_equal(composed, _frame(ex))


def test_a_figure_with_artists_of_its_own_is_one_group():
    # a text of the figure itself may lie anywhere: the whole figure is then one group (its
    # background restored whole), and a change of that text takes a complete draw
    ex = modes_explorer("chain", n=4)
    note = ex.figure.text(0.01, 0.99, "note", va="top")
    ex.redraw(full=True)
    assert len(ex.frames.groups) == 1
    drawn = ex.frames.complete_draws
    for name, value in [("phase", 5), ("mode", 2)]:
        _control(ex, name).value = value
        composed = _frame(ex)
        ex.redraw(full=True)
        np.testing.assert_array_equal(composed, _frame(ex))
    assert ex.frames.complete_draws == drawn + 2        # the two reference draws only
    note.set_text("changed")
    ex.mode.value = 3
    assert ex.frames.complete_draws == drawn + 3


@pytest.mark.parametrize("make", [lambda: mstmm_explorer(n_modes=3),
                                  lambda: mstmm_explorer(chain=_l_frame(), n_modes=3)])
def test_more_modes_of_the_same_chain_leave_the_shape_axes_alone(make):
    # the number of modes changes the count, the roots and the map, not the chain: the
    # shape axes (structure, limits) are not drawn again, and the frame is still the one a
    # complete draw paints; a new chain (the tip mass) sets them again
    ex = make()
    ex.n_modes.value = 4
    ex.n_modes.value = 3                   # both states laid out once
    drawn = []
    draw = ex.shape_ax.draw
    ex.shape_ax.draw = lambda renderer: (drawn.append(1), draw(renderer))[1]
    complete = ex.frames.complete_draws
    ex.n_modes.value = 4
    assert drawn == [] and ex.frames.complete_draws == complete
    composed = _frame(ex)
    ex.redraw(full=True)
    np.testing.assert_array_equal(composed, _frame(ex))
    if "mass_ratio" in ex.parameters:
        calls = []
        set_chain = ex.shape.set_chain
        ex.shape.set_chain = lambda *a: (calls.append(1), set_chain(*a))[1]
        ex.mass_ratio.value = 0.7
        assert calls == [1]


def test_response_limits_keep_headroom_while_the_force_grows():
    """Stepping F0 up and down about 0.5 (the forced part dominates, the peak grows ~10 % a
    step), as the browser benchmark moves it: the time axis keeps its limits (each change is a
    complete draw), where limits fitted to the data alone change on both steps up; the data
    never leave the limits."""
    ex = response_explorer()
    ex.F0.value = 0.5
    changes = 0
    for v in (0.55, 0.6, 0.55, 0.5):
        before = ex.time_ax.get_ylim()
        ex.F0.value = v
        lo, hi = ex.time_ax.get_ylim()
        peak = float(np.max(np.abs(ex.response.x)))
        assert lo <= -peak and peak <= hi
        changes += (lo, hi) != before
    assert changes == 0


def test_tip_frequency_axis_keeps_room_while_the_spring_stiffens():
    """The tip explorer's spring slider moved as the browser benchmark moves it (+ + - -):
    the frequency axis keeps its limits (new limits are a complete draw; fitted to 1.15
    omega_n alone they changed on both steps up), and the characteristic curve and the count
    still reach its end and lie past 1.15 omega_n."""
    ex = mstmm_explorer()
    lims = ex.char_ax.get_xlim()
    for k in (1, 2, 1, 0):
        ex.spring.value = k * ex.spring.step
        assert ex.char_ax.get_xlim() == lims
        v = ex.characteristic
        assert v.omega[-1] == pytest.approx(lims[1], rel=1e-12)
        assert v.omega[-1] >= 1.15 * v.modes.omega[-1]


def test_fit_limits_room_to_grow_goes_to_the_sides_the_data_left():
    """grow=1.3: data leaving both limits get a span 1.3 times theirs about their middle;
    data from 0 leaving the top keep the 0; data inside (filling enough) change nothing."""
    ex = response_explorer()
    ax = ex.time_ax
    ax.set_ylim(-1.0, 1.0)
    ex.fit_limits(ax, "y", -2.0, 2.0, shrink=0.4, grow=1.3)
    assert ax.get_ylim() == pytest.approx((-2.6, 2.6), rel=1e-12)
    ax.set_ylim(0.0, 1.0)
    ex.fit_limits(ax, "y", 0.0, 2.0, shrink=0.4, grow=1.3)
    assert ax.get_ylim() == pytest.approx((0.0, 2.6), rel=1e-12)
    ex.fit_limits(ax, "y", 0.0, 2.5, shrink=0.4, grow=1.3)
    assert ax.get_ylim() == pytest.approx((0.0, 2.6), rel=1e-12)


def test_mstmm_curve_and_count_stop_at_the_next_mode():
    """The grid reaches the axis' end (up to 1.15 / 0.75 omega_n); the drawn curve and count
    stop before the root of mode n + 1, which has no marker (8 modes of the cantilever:
    omega_9 / omega_8 = 1.27 lies inside such a grid)."""
    ex = mstmm_explorer()
    ex.n_modes.value = 8
    n = len(ex.characteristic.modes)
    assert int(ex.count_line.get_ydata().max()) == n
    assert ex.characteristic.counts.max() > n                 # the grid passes omega_{n+1}
    assert ex.char_line.get_xdata()[-1] < tm.modes(ex.chain, n=n + 1).omega[-1]
