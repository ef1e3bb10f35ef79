"""Browser round trip of the explorers: where the budgets of ``bench_widgets.py`` come from.

Run: ``.venv/bin/python benchmarks/browser_latency.py`` (needs ``/usr/bin/chromium`` and
playwright, as the browser test; a few minutes).  Not part of ``make bench``: it measures
the overhead that the widget benchmark's Python-side targets leave room for, not vibkit.

A throw-away JupyterLab (``tests/browser/lab.py``) runs a notebook with three explorers
under ``%matplotlib widget`` (ipympl), the ones of the browser test: modes (3-mass chain),
orthogonality (star) and the MSTMM explorer on a planar L-frame.  Before they are built,
the kernel wraps ``ipywidgets.Widget._handle_msg`` to log the time it spends on every
message from the front end (the slider or toggle change with its callback, the drawing and
the diff image ipympl sends, and any ``draw`` request of the front end).  In the page, a keydown
(or click) listener and a wrapped ``CanvasRenderingContext2D.drawImage`` record when a
move starts and when its frame reaches the canvas.  Per move:

* ``latency``: from the key press to the last ``drawImage`` of the new frame (what the user
  waits for);
* ``kernel``: the kernel's time on that move's messages;
* ``overhead = latency - kernel``: websockets, ipywidgets and ipympl messages, PNG decode
  and canvas draws in the browser;
* ``msgs``: the kernel's messages per move (1: the control's change, answered with the frame;
  2 or more: also a ``draw`` request of the front end, one more round trip).

Also timed, before the server starts and with no browser running: the same moves as
``bench_widgets.py`` times them (``bench``).  ``latency - bench`` is what the browser adds to
the benchmark's number, CPU contention included (the kernel shares the cores with Chromium
and the server): the widget benchmark's targets are the browser budgets of CONTRIBUTING.md
minus the largest median ``latency - bench`` of their kind of update (blitted drag, full
redraw), rounded down (see ``bench_widgets.py``).  Printed: medians per control and the
load average; nothing is asserted.
"""

from __future__ import annotations

import importlib.util
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from _timing import load_average

ROOT = Path(__file__).resolve().parent.parent
MOVES = 9

_SETUP = r"""
import json, time
import ipywidgets
KLOG = []
_orig = ipywidgets.Widget._handle_msg
def _timed(self, msg):
    t0 = time.perf_counter()
    try:
        return _orig(self, msg)
    finally:
        KLOG.append((t0, time.perf_counter() - t0))
ipywidgets.Widget._handle_msg = _timed
"""

_CELLS = [
    "%matplotlib widget",
    _SETUP,
    'import vibkit.widgets as vw\nmodes = vw.modes_explorer("chain", n=3)\nmodes',
    'orth = vw.orthogonality_explorer("star")\north',
    "import numpy as np\nfrom vibkit import mstmm as tm\n"
    "beam = dict(EI=2.0, rhoA=1.5, EA=400.0)\n"
    "frame = tm.Chain([tm.Beam(L=1.0, angle=np.pi / 2, **beam), tm.Beam(L=0.8, **beam)], kind='planar')\n"
    "planar = vw.mstmm_explorer(chain=frame, n_modes=3)\nplanar",
    "print('KLOG=' + json.dumps(KLOG))",
]

_HOOKS = """() => {
    window.__marks = []; window.__draws = [];
    const mark = () => window.__marks.push(performance.now());
    document.addEventListener('keydown', mark, true);
    document.addEventListener('mousedown', mark, true);
    const orig = CanvasRenderingContext2D.prototype.drawImage;
    CanvasRenderingContext2D.prototype.drawImage = function (...args) {
        if (this.canvas.isConnected) window.__draws.push(performance.now());
        return orig.apply(this, args);
    };
}"""


def _notebook(path: Path) -> None:
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(c) for c in _CELLS]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)


def _lab():
    spec = importlib.util.spec_from_file_location("vibkit_browser_lab", ROOT / "tests" / "browser" / "lab.py")
    lab = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(lab)
    return lab


def _settle(page, quiet_ms: float = 600.0, timeout_s: float = 20.0) -> None:
    """Wait until a frame was drawn after the last mark and nothing was drawn for quiet_ms."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        done = page.evaluate(f"""() => {{
            const m = window.__marks.at(-1), d = window.__draws.at(-1);
            return d !== undefined && m !== undefined && d > m && performance.now() - d > {quiet_ms};
        }}""")
        if done:
            return
        time.sleep(0.05)
    raise TimeoutError("no frame reached the canvas after the move")


#: the controls moved (explorer index in the notebook, label, bench attribute, values it
#: passes through: the browser presses ArrowRight twice, ArrowLeft twice, ...)
CONTROLS = [
    (0, "mode", "mode", [2, 3, 2, 1]),
    (0, "masses n", "n", [4, 5, 4, 3]),
    (1, "basis angle", "angle", [95.0, 100.0, 95.0, 90.0]),
    (2, "shape of mode", "mode", [2, 3, 2, 1]),
    (2, None, "function", ["naive", "scaled"]),
]
NAMES = ["modes: mode selector (blit)", "modes: masses n (complete draw)",
         "orthogonality: basis angle (blit, cell texts)", "mstmm planar: shape of mode (blit)",
         "mstmm planar: naive/robust (complete draw)"]


def bench_side() -> dict:
    """The same moves timed as ``bench_widgets.py`` times them (no browser running)."""
    import bench_widgets as bw
    import matplotlib.pyplot as plt
    from vibkit import mstmm as tm
    from vibkit import widgets as vw

    beam = dict(EI=2.0, rhoA=1.5, EA=400.0)
    frame = tm.Chain([tm.Beam(L=1.0, angle=np.pi / 2, **beam), tm.Beam(L=0.8, **beam)], kind="planar")
    make = [lambda: vw.modes_explorer("chain", n=3), lambda: vw.orthogonality_explorer("star"),
            lambda: vw.mstmm_explorer(chain=frame, n_modes=3)]
    out = {}
    for name, (ex_i, _, attr, values) in zip(NAMES, CONTROLS):
        ex = make[ex_i]()
        ex.frontend = bw.Frontend(ex.figure.canvas)
        out[name] = bw.measure(ex, attr, values, lambda: None)[0]
        plt.close("all")
    return out


def main() -> int:
    bench = bench_side()
    lab = _lab()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="vibkit-latency-") as tmp:
        tmp = Path(tmp)
        nb = tmp / "latency.ipynb"
        _notebook(nb)
        with lab.jupyterlab(tmp / "lab", [nb]) as url, sync_playwright() as pw:
            context = pw.chromium.launch_persistent_context(
                str(tmp / "profile"), executable_path=lab.CHROMIUM, headless=True,
                args=lab.CHROMIUM_FLAGS, viewport={"width": 1400, "height": 1800})
            try:
                return _measure(context, url, bench)
            finally:
                context.close()


def _measure(context, url, bench) -> int:
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.goto(f"{url}/lab/tree/latency.ipynb?reset", wait_until="domcontentloaded")
    page.wait_for_function("() => window.jupyterapp && document.querySelector('.jp-Notebook .jp-Cell')")
    page.wait_for_function("""() => { const w = window.jupyterapp.shell.currentWidget;
        const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
        return !!k && k.connectionStatus === 'connected' && k.status === 'idle'; }""", timeout=90_000)
    page.evaluate(_HOOKS)
    run = "(n) => { const nb = window.jupyterapp.shell.currentWidget.content; nb.activeCellIndex = n; window.jupyterapp.commands.execute('notebook:run-cell'); }"
    for i in range(len(_CELLS) - 1):
        page.evaluate(run, i)
        page.wait_for_function(f"""() => {{ const p = document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')[{i}];
            return p && /\\[\\d+\\]/.test(p.textContent); }}""", timeout=90_000)
    page.wait_for_function("() => document.querySelectorAll('.vibkit-explorer').length === 3 &&"
                           " document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas').length >= 3")
    time.sleep(3.0)
    boxes = page.locator(".vibkit-explorer")

    def slider(ex, text):
        handle = boxes.nth(ex).locator(".widget-slider", has_text=text).first.locator(".noUi-handle").first
        def move(i):
            handle.focus()
            page.keyboard.press("ArrowRight" if (i // 2) % 2 == 0 else "ArrowLeft")
        return move

    def toggle(ex, names):
        def move(i):
            boxes.nth(ex).get_by_role("button", name=names[i % 2]).click()
        return move

    controls = [(name, slider(i, label) if label else toggle(i, ["naive det U[B, A]", "scaled (robust)"]))
                for name, (i, label, _, _) in zip(NAMES, CONTROLS)]
    spans = []                       # (control, browser start, browser end)
    for name, move in controls:
        for i in range(MOVES):
            n0 = page.evaluate("() => window.__marks.length")
            move(i)
            page.wait_for_function(f"() => window.__marks.length > {n0}")
            try:
                _settle(page)
            except TimeoutError:
                body = page.inner_text("body")
                raise TimeoutError(f"{name}, move {i}: no frame reached the canvas; page says "
                                   f"{body[-1500:]!r}") from None
            t0, t1 = page.evaluate("() => [window.__marks.at(-1), window.__draws.at(-1)]")
            spans.append((name, t0, t1))
    # the kernel's log, read by the last cell
    page.evaluate(run, len(_CELLS) - 1)
    out = page.wait_for_function("""() => { const o = [...document.querySelectorAll('.jp-OutputArea-output')]
        .map(e => e.textContent).find(t => t.startsWith('KLOG=')); return o || false; }""").json_value()
    klog = sorted(json.loads(out[len("KLOG="):]))
    # assign kernel entries to moves: moves are separated by >= 600 ms of quiet, so group the
    # kernel entries the same way (gaps > 300 ms start a new group); the last groups are the moves
    groups, last = [], None
    for t0, dt in klog:
        if last is None or t0 - last > 0.3:
            groups.append([])
        groups[-1].append(dt)
        last = t0 + dt
    groups = groups[-len(spans):]
    print(f"{'control':46s} {'latency':>8s} {'kernel':>7s} {'overhead':>9s} {'bench':>6s}"
          f" {'latency-bench':>14s} {'msgs':>5s}  (medians, ms)")
    by = {}
    for (name, t0, t1), g in zip(spans, groups):
        by.setdefault(name, []).append((t1 - t0, 1e3 * sum(g), len(g)))
    for name, rows in by.items():
        lat = np.array([r[0] for r in rows])
        ker = np.array([r[1] for r in rows])
        msgs = "/".join(map(str, sorted({r[2] for r in rows})))
        print(f"{name:46s} {np.median(lat):8.1f} {np.median(ker):7.1f} {np.median(lat - ker):9.1f}"
              f" {bench[name]:6.1f} {np.median(lat) - bench[name]:14.1f} {msgs:>5s}")
    print(load_average())
    return 0


if __name__ == "__main__":
    sys.exit(main())
