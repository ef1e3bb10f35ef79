"""Every control of every explorer on the ipympl canvas sends one frame and no draw request.

Under ``%matplotlib widget`` the kernel runs in matplotlib's interactive mode, and after
every message of the browser (a slider's change included) the kernel triggers IPython's
``post_execute`` event (``comm.BaseComm.handle_msg``), on which pyplot redraws every stale
figure: ``plt.draw_all()``, which for an ipympl canvas sends the browser a ``draw`` event
that the browser answers with a ``draw`` request, a second and complete draw one round trip
after the move (measured in the browser, load 10: the planar MSTMM explorer's blitted
"shape of mode" slider took 22 ms of kernel CPU for its frame, then 140 ms for that draw).
An explorer composes and sends its frames itself, so a move followed by what the kernel
does after each message must send exactly one frame and no ``draw`` event.  The canvas is
a real ipympl canvas whose front end is a stub (it says it is initialized and records what
the kernel sends).
"""

from __future__ import annotations

import io

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pytest
from PIL import Image

import vibkit as vk
from vibkit import mstmm as tm
from vibkit import widgets as vw

# ipympl 0.10 itself passes the canvas on to DOMWidget.__init__ and traitlets warns (not ours)
pytestmark = pytest.mark.filterwarnings(
    r"ignore:Passing unrecognized arguments to super\(Toolbar\):DeprecationWarning")


def _frame():
    beam = dict(EI=2.0, rhoA=1.5, EA=400.0)
    return tm.Chain([tm.Beam(L=1.0, angle=np.pi / 2, **beam), tm.Beam(L=0.8, **beam)], kind="planar")


def _tmd():
    w1 = vk.modes(vk.chain([1.0, 1.0], [1.0, 1.0])).omega[0]
    return vw.explore(lambda mu, tuning, k: vk.chain([1.0, 1.0, mu], [k, k, mu * (tuning * w1) ** 2 * k]),
                      mu=(0.01, 0.2), tuning=(0.5, 1.5), k=(0.1, 10.0))


def _forced():
    ex = vw.response_explorer()
    ex.F0.value = 0.5
    return ex


#: the explorers of the browser fixture (tests/browser/explorers.ipynb)
EXPLORERS = {
    "modes": lambda: vw.modes_explorer("chain", n=3),
    "orthogonality": lambda: vw.orthogonality_explorer("star"),
    "planar": lambda: vw.mstmm_explorer(chain=_frame(), n_modes=3),
    "explore": _tmd,
    "expansion": vw.expansion_explorer,
    "response": _forced,
    "tip": vw.mstmm_explorer,
    "tip response": vw.mstmm_response_explorer,
    "frame response": lambda: vw.mstmm_response_explorer(chain=_frame()),
}


def controls(ex):
    """The explorer's enabled value controls (sliders, menus, toggles, check boxes); the
    Play buttons are left out (they move the phase or snapshot slider, which is here)."""
    out = []

    def walk(w):
        if isinstance(w, widgets.Play):
            return
        if isinstance(w, widgets.Box):
            for c in w.children:
                walk(c)
        elif isinstance(w, widgets.ValueWidget) and not w.disabled:
            out.append(w)

    for row in ex.children:
        if row is not ex.readout and row is not ex.view:
            walk(row)
    return out


def other_value(w):
    """A value of control ``w`` next to its current one (one key press or click)."""
    if isinstance(w, (widgets.Dropdown, widgets.ToggleButtons)):
        values = [o[1] if isinstance(o, tuple) else o for o in w.options]
        i = w.index
        return values[i + 1 if i + 1 < len(values) else i - 1]
    if isinstance(w, widgets.Checkbox):
        return not w.value
    if isinstance(w, widgets.FloatLogSlider):
        e = np.log10(w.value)
        return 10 ** (e + w.step if e + w.step <= w.max else e - w.step)
    v = w.value + w.step
    return v if v <= w.max else w.value - w.step


class Front:
    """Records what the kernel sends one canvas: ``draw`` events and frames; ``pixels``:
    the picture a browser shows, each frame drawn as ipympl's front end draws it (a "full"
    frame replaces the picture, a "diff" frame is drawn over it: its transparent pixels keep
    the ones below)."""

    def __init__(self, canvas):
        self.events, self.frames, self.pixels = [], 0, None
        send_event, send_binary = canvas.send_event, canvas.send_binary

        def event(event_type, **kw):
            self.events.append(event_type)
            return send_event(event_type, **kw)

        def binary(data):
            self.frames += 1
            img = np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))
            if canvas._current_image_mode == "full" or self.pixels is None:
                self.pixels = img.copy()
            else:
                self.pixels = np.where(img[..., 3:] > 0, img, self.pixels)
            return send_binary(data)

        canvas.send_event, canvas.send_binary = event, binary
        canvas._handle_message(canvas, {"type": "initialized"}, [])
        canvas.handle_event({"type": "draw"})         # the first frame, as the browser asks


@pytest.fixture
def widget_backend():
    import ipympl  # noqa: F401

    plt.switch_backend("module://ipympl.backend_nbagg")
    plt.ion()                                   # as %matplotlib widget leaves the kernel
    try:
        yield
    finally:
        plt.ioff()
        plt.close("all")
        plt.switch_backend("Agg")


@pytest.mark.parametrize("name", list(EXPLORERS))
def test_every_move_sends_one_frame_and_no_draw_request(name, widget_backend):
    ex = EXPLORERS[name]()
    assert ex.uses_ipympl
    front = Front(ex.figure.canvas)
    seen = controls(ex)
    assert len(seen) >= 2, [w.description for w in seen]
    for w in seen:
        for _ in range(2):                      # there and back
            front.events.clear()
            frames, updates = front.frames, ex.updates
            w.value = other_value(w)
            plt.draw_all()                      # what the kernel does after each message
            assert ex.updates > updates, f"{name}: {w.description!r} did not update the figure"
            assert "draw" not in front.events, f"{name}: {w.description!r} asked the browser for a draw"
            assert front.frames - frames == 1, f"{name}: {w.description!r} sent {front.frames - frames} frames"
            # the browser's picture is the canvas, pixel for pixel (PNG is lossless)
            np.testing.assert_array_equal(front.pixels, np.asarray(ex.figure.canvas.buffer_rgba()),
                                          err_msg=f"{name}: {w.description!r}")


def test_the_stub_sees_pyplots_draw_request(widget_backend):
    # the test above can fail: a stale figure of pyplot asks the browser for a draw
    with plt.ioff():
        fig = plt.figure()
    (line,) = fig.subplots().plot([0.0, 1.0])
    front = Front(fig.canvas)
    front.events.clear()
    line.set_ydata([1.0, 0.0])
    plt.draw_all()
    assert front.events == ["draw"]
