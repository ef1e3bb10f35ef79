"""vibkit.animation (vk.plotting.animate_mode, animate_response): films of modes and responses.

References: the requested frame count (read back from the GIF with PIL, counted in the
jshtml), the mode shapes of vk.modes / tm.modes and the samples of the response: after
saving, the artists show the last frame, k = frames - 1, so mass i sits at
``i + 1 + cos(2 pi k / frames) * scale * shape[i]`` (products and sums of floats: tolerance
1e-12 in drawing units of order 1).  Frame counts are kept small (a few frames) for speed.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

import vibkit as vk
from vibkit import mstmm as tm
from vibkit.drawing import centre
from vibkit.errors import ModelError, ParameterError, ShapeError, TimeGridError
from vibkit.plotting import animate_mode, animate_response

TOL = 1e-12


def _gif_frames(path) -> int:
    with Image.open(path) as im:
        return im.n_frames


def _html_frames(html: str) -> int:
    return html.count("data:image/png;base64,")


def test_mode_gif_has_the_requested_frames_and_no_figure_is_left_open(tmp_path):
    import matplotlib.pyplot as plt

    m = vk.modes(vk.chain([1.0, 2.0, 1.0], [1.0, 1.0, 1.0]))
    before = plt.get_fignums()
    anim = animate_mode(m, 1, frames=4)
    assert plt.get_fignums() == before          # its own figure, closed in pyplot at once
    anim.save(tmp_path / "mode.gif", writer="pillow")
    assert _gif_frames(tmp_path / "mode.gif") == 4


def test_chain_mode_jshtml_and_gif_have_the_requested_frames(tmp_path):
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5)])
    anim = animate_mode(tm.modes(c, n=2), -1, frames=4)
    assert _html_frames(anim.to_jshtml()) == 4
    anim.save(tmp_path / "beam.gif", writer="pillow")
    assert _gif_frames(tmp_path / "beam.gif") == 4


def test_last_frame_is_the_scaled_shape_times_cos():
    s = vk.chain([1.0, 1.0, 2.0], [1.0, 2.0, 1.0], right="free")
    m = vk.modes(s)
    ax = Figure().add_subplot()
    frames, r, scale = 5, 2, 0.2
    anim = animate_mode(m, r, ax=ax, frames=frames, scale=scale)
    html = anim.to_jshtml()
    assert _html_frames(html) == frames
    c = np.cos(2 * np.pi * (frames - 1) / frames)
    for i in range(s.n):
        assert abs(centre(ax, f"mass {i}")[0] - (i + 1) - c * scale * m.shapes[i, r]) < TOL
    assert "ω = " in ax.get_title() and "mode 3" in ax.get_title()      # r is a Python index


def test_chain_mode_last_frame_moves_the_tip_mass_by_the_mode():
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5)])
    modes = tm.modes(c, n=2)
    ax = Figure().add_subplot()
    base = vk.drawing.draw(c, Figure().add_subplot())
    anim = animate_mode(modes, 0, ax=ax, frames=3, scale=0.05)
    anim.to_jshtml()
    shift = centre(ax, "mass 1") - centre(base, "mass 1")
    assert abs(shift[1] - np.cos(2 * np.pi * 2 / 3) * 0.05 * modes[0].points[1, 0]) < TOL


def test_system_without_drawing_animates_dof_values():
    s = vk.System([[1.0, 0.0], [0.0, 2.0]], [[3.0, -1.0], [-1.0, 1.0]])
    m = vk.modes(s)
    ax = Figure().add_subplot()
    anim = animate_mode(m, 0, ax=ax, frames=4)
    assert _html_frames(anim.to_jshtml()) == 4
    line = next(a for a in ax.lines if a.get_gid() == "dofs")
    np.testing.assert_allclose(line.get_ydata(), np.cos(2 * np.pi * 3 / 4) * m.shapes[:, 0], rtol=0, atol=TOL)
    assert ax.get_ylabel() == "mode shape (mass-normalised)"        # a shape has no unit of length


def test_response_animation_frames_and_last_frame(tmp_path):
    s = vk.chain([1.0, 1.0], [1.0, 1.0])
    t = np.linspace(0.0, 6.0, 61)
    resp = vk.free_response(s, t, x0=[0.1, -0.05])
    anim = animate_response(resp, frames=4)
    anim.save(tmp_path / "resp.gif", writer="pillow")
    assert _gif_frames(tmp_path / "resp.gif") == 4
    ax = Figure().add_subplot()
    anim = animate_response(s, t, resp.x, ax=ax, frames=4, scale=2.0)
    assert _html_frames(anim.to_jshtml()) == 4
    for i in range(2):          # the last frame is the last sample
        assert abs(centre(ax, f"mass {i}")[0] - (i + 1) - 2.0 * resp.x[i, -1]) < TOL


def test_bad_input_is_refused_and_opens_no_figure():
    import matplotlib.pyplot as plt

    m = vk.modes(vk.chain([1.0, 1.0], [1.0, 1.0]))
    cm = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=2)
    s = m.system
    t = np.linspace(0.0, 1.0, 5)
    before = plt.get_fignums()
    cases = [
        (lambda: animate_mode(m, 2), ParameterError, r"r must be a mode index in \[-2, 2\).*got 2"),
        (lambda: animate_mode(m, -3), ParameterError, "r must"),
        (lambda: animate_mode(cm, 5), ParameterError, "r must"),
        (lambda: animate_mode(m, True), ParameterError, "r must"),
        (lambda: animate_mode(m, 0.0), ParameterError, "r must"),
        (lambda: animate_mode(s, 0), ModelError, "modes"),
        (lambda: animate_mode(m, 0, frames=0), ParameterError, "frames"),
        (lambda: animate_mode(m, 0, fps=-1.0), ParameterError, "fps"),
        (lambda: animate_mode(m, 0, scale="x"), ParameterError, "scale"),
        (lambda: animate_mode(vk.modes(s, shapes=False), 0), ParameterError, "shapes"),
        (lambda: animate_mode(m, 0, ax="axes"), ParameterError, "ax"),
        (lambda: animate_response(s, t, np.zeros((3, 5))), ShapeError, "x must have shape"),
        (lambda: animate_response(s, t[::-1], np.zeros((2, 5))), TimeGridError, "t must"),
        (lambda: animate_response(s, t), ParameterError, "x is required"),
        (lambda: animate_response(s), ParameterError, "t is required"),
        (lambda: animate_response(vk.free_response(s, t, x0=[1.0, 0.0]), t), ParameterError, "pass neither"),
        (lambda: animate_response(cm, t, np.zeros((2, 5))), ModelError, "model"),
        (lambda: animate_response(s, t, np.zeros((2, 5)), frames=-2), ParameterError, "frames"),
    ]
    for call, error, pattern in cases:
        with pytest.raises(error, match=pattern):
            call()
    assert plt.get_fignums() == before


def test_chain_responses_play_on_the_drawing():
    """Steady state: frame k shows Re(z e^{i 2 pi k / frames}); transient: the sampled times."""
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Spring(k=3.0, c=0.2), tm.LumpedMass(m=0.5)])
    load = [tm.PointLoad(at=3, F=1.0)]
    base = vk.drawing.draw(c, Figure().add_subplot())
    st = tm.steady_state(c, 2.0, loads=load)
    ax = Figure().add_subplot()
    assert _html_frames(animate_response(st, ax=ax, frames=4, scale=0.1).to_jshtml()) == 4
    shift = centre(ax, "mass 2") - centre(base, "mass 2")
    assert abs(shift[1] - 0.1 * np.real(st.states[2, 0] * np.exp(2j * np.pi * 3 / 4))) < TOL
    t = np.linspace(0.0, 2.0, 41)
    tr = tm.transient_response(c, t, initial=tm.static_response(c, loads=load), n_modes=4)
    ax = Figure().add_subplot()
    assert _html_frames(animate_response(tr, ax=ax, frames=5, scale=0.1).to_jshtml()) == 5
    shift = centre(ax, "mass 2") - centre(base, "mass 2")
    assert abs(shift[1] - 0.1 * tr.states[2, 0, -1]) < TOL          # last frame: t[-1]
    with pytest.raises(ParameterError, match="static"):
        animate_response(tm.static_response(c, loads=load))
    with pytest.raises(ParameterError, match="neither t nor x"):
        animate_response(tr, t)


def test_a_notebook_shows_the_player():
    from matplotlib.animation import FuncAnimation

    anim = animate_mode(vk.modes(vk.chain([1.0], [1.0])), 0, frames=3)
    assert isinstance(anim, FuncAnimation)
    html = anim._repr_html_()                 # what IPython displays for the cell's value
    assert "<script" in html and _html_frames(html) == 3


def test_renders_after_the_callers_figure_was_closed(tmp_path):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    anim = animate_mode(vk.modes(vk.chain([1.0, 1.0], [1.0, 1.0])), 0, ax=ax, frames=3)
    plt.close(fig)                      # closing stops the timer, not the saving
    assert _html_frames(anim.to_jshtml()) == 3
    anim.save(tmp_path / "closed.gif", writer="pillow")
    assert _gif_frames(tmp_path / "closed.gif") == 3
