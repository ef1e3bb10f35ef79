"""The explorers render and respond in a real JupyterLab driven by headless Chromium.

Recipe (CONTRIBUTING.md, "Notebooks and widgets"): Debian's /usr/bin/chromium through Python playwright (never
``playwright install``), a throw-away JupyterLab on 127.0.0.1 without token, the fixture
notebook ``tests/browser/explorers.ipynb`` (every explorer under ``%matplotlib widget``:
modes, orthogonality, the MSTMM explorer on a planar L-frame, notebook 14's
``vk.widgets.explore`` of a shear frame with a tuned mass damper, expansion, response, the
MSTMM explorer of the default tip chain and the MSTMM response of the tip chain and of the
L-frame) copied to a temporary folder, outputs cleared, Run All.  Checks: every code cell
ran (all prompts numbered), no widget error ("Error displaying widget", "model not found"),
every ipympl canvas is drawn, then ArrowRight on the "masses n" slider handle moves it, the
slider readout and the HTML readout change to 4 masses, and the canvas image
(``toDataURL()``) changes; then the "mode" slider (a blitted, fast update) changes the
readout to mode 2 and the canvas again.  On the planar explorer the "shape of mode" slider
(blitted: the deformed frame) changes its readout to mode 2 and its canvas, and the "naive
det U[B, A]" toggle (a full redraw: new title and curve) changes the canvas again.  On the
``explore`` explorer, ArrowRight on the log slider "k" of the user's model function
rebuilds the model: the readout's frequency and the canvas change.  Then every control of
every explorer (``tests/browser/drive.py``: each slider, menu, toggle and check box, as a
user moves it: arrow keys on a slider's handle, the next option of a menu, a click) is
moved, menus, toggles and check boxes there and back: each move brings a new frame to that
explorer's canvas, its picture changes, and no error appears (no widget error, no
traceback or stderr output in the notebook, no "raised" in the readout).  How long each
move takes is measured by ``benchmarks/browser_latency.py``, not here.  Everything polls
with generous timeouts; the server's process group and its kernels are stopped even on
failure.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import re
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def _load(name):
    spec = importlib.util.spec_from_file_location(f"vibkit_browser_{name}", HERE / "browser" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


lab, drive = _load("lab"), _load("drive")
N_EXPLORERS = 9

NOTEBOOK = HERE / "browser" / "explorers.ipynb"
TIMEOUT_MS = 30_000

pytestmark = pytest.mark.browser

# the notebook's kernel session exists, is connected and idle (a Run All before that opens a
# "Select Kernel" dialog instead of running)
_KERNEL_IDLE = """() => {
    const w = window.jupyterapp.shell.currentWidget;
    const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
    return !!k && k.connectionStatus === 'connected' && k.status === 'idle';
}"""

_CANVAS_IN = "(el) => el.toDataURL()"   # the canvas element itself (inside one explorer)

_CANVAS_PNG = """(fig) => {
    const c = document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas')[fig];
    return c ? c.toDataURL() : null;
}"""


def _chromium_or_fail() -> None:
    if not os.access(lab.CHROMIUM, os.X_OK):
        pytest.fail(f"{lab.CHROMIUM} is missing: the browser test needs Debian's chromium; "
                    "run `make browser-deps` (never `playwright install`)")


def _local_only(route):
    url = route.request.url
    if url.startswith(("http://127.0.0.1", "data:", "blob:", "about:")):
        return route.continue_()
    return route.abort()


def test_explorers_render_and_respond_in_jupyterlab(tmp_path):
    _chromium_or_fail()
    from playwright.sync_api import sync_playwright

    with lab.jupyterlab(tmp_path, [NOTEBOOK]) as url, sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(tmp_path / "chromium-profile"), executable_path=lab.CHROMIUM, headless=True,
            args=lab.CHROMIUM_FLAGS, viewport={"width": 1400, "height": 1800})
        try:
            context.route("**/*", _local_only)
            page = context.new_page()
            page.set_default_timeout(TIMEOUT_MS)
            page.goto(f"{url}/lab/tree/{NOTEBOOK.name}?reset", wait_until="domcontentloaded")
            page.wait_for_function("() => window.jupyterapp && document.querySelector('.jp-Notebook .jp-Cell')")
            drive.install(page)
            # wait for the kernel, clear any outputs, run every cell
            page.wait_for_function(
                _KERNEL_IDLE, timeout=45_000)
            # commands.execute returns a promise; do not await it (evaluate has no timeout)
            page.evaluate("() => { window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs'); }")
            page.evaluate("() => { window.jupyterapp.commands.execute('notebook:run-all-cells'); }")
            page.wait_for_function(
                "() => { const p = [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')];"
                " return p.length === 10 && p.every(e => /\\[\\d+\\]/.test(e.textContent)); }",
                timeout=120_000)
            # the explorers render, with their ipympl canvases drawn
            page.wait_for_function(
                f"() => document.querySelectorAll('.vibkit-explorer').length === {N_EXPLORERS} &&"
                f" document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas').length >= {N_EXPLORERS}")
            page.wait_for_function(
                "() => [...document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas')]"
                ".every(c => c.width > 100 && c.height > 100)")
            drive.wait_drawn(page, N_EXPLORERS)
            body = page.inner_text("body")
            for bad in ("Error displaying widget", "model not found", "Traceback"):
                assert bad not in body, f"{bad!r} in the page"
            modes = page.locator(".vibkit-explorer").nth(0)
            html = modes.locator(".widget-html-content").first
            assert "mode 1 of 3" in html.inner_text()
            page.wait_for_function(f"() => ({_CANVAS_PNG})(0) && ({_CANVAS_PNG})(0).length > 1000")
            before = page.evaluate(_CANVAS_PNG, 0)

            slider = modes.locator(".widget-slider", has_text="masses n").first
            readout = slider.locator(".widget-readout")
            assert readout.inner_text().strip() == "3"
            handle = slider.locator(".noUi-handle").first
            box0 = handle.bounding_box()
            handle.focus()
            page.keyboard.press("ArrowRight")
            page.wait_for_function("(el) => el.textContent.trim() === '4'", arg=readout.element_handle())
            page.wait_for_function("(el) => el.textContent.includes('mode 1 of 4')",
                                   arg=html.element_handle())
            assert handle.bounding_box()["x"] > box0["x"], "slider handle did not move"
            page.wait_for_function(f"(old) => ({_CANVAS_PNG})(0) !== old", arg=before)
            # a fast (blitted) update: the mode selector only moves the animated artists
            before = page.evaluate(_CANVAS_PNG, 0)
            mode = modes.locator(".widget-slider", has_text="mode").first
            mode.locator(".noUi-handle").first.focus()
            page.keyboard.press("ArrowRight")
            page.wait_for_function("(el) => el.textContent.includes('mode 2 of 4')",
                                   arg=html.element_handle())
            page.wait_for_function(f"(old) => ({_CANVAS_PNG})(0) !== old", arg=before)
            # the planar MSTMM explorer: a blitted mode change, then the naive/robust toggle
            planar = page.locator(".vibkit-explorer").nth(2)
            p_html = planar.locator(".widget-html-content").first
            assert "mode 1 of 3" in p_html.inner_text()
            canvas = planar.locator(".jupyter-matplotlib-canvas-div canvas").first.element_handle()
            page.wait_for_function(f"(c) => ({_CANVAS_IN})(c).length > 1000", arg=canvas)
            before = page.evaluate(_CANVAS_IN, canvas)
            planar.locator(".widget-slider", has_text="shape of mode").first.locator(".noUi-handle").first.focus()
            page.keyboard.press("ArrowRight")
            page.wait_for_function("(el) => el.textContent.includes('mode 2 of 3')",
                                   arg=p_html.element_handle())
            page.wait_for_function(f"(a) => ({_CANVAS_IN})(a[0]) !== a[1]", arg=[canvas, before])
            before = page.evaluate(_CANVAS_IN, canvas)
            planar.get_by_role("button", name="naive det U[B, A]").click()
            page.wait_for_function(f"(a) => ({_CANVAS_IN})(a[0]) !== a[1]", arg=[canvas, before])
            # explore(): a slider of the user's model function rebuilds the model
            tmd = page.locator(".vibkit-explorer").nth(3)
            t_html = tmd.locator(".widget-html-content").first
            assert "mode 1 of 3" in t_html.inner_text()
            text0 = t_html.inner_text()
            canvas = tmd.locator(".jupyter-matplotlib-canvas-div canvas").first.element_handle()
            page.wait_for_function(f"(c) => ({_CANVAS_IN})(c).length > 1000", arg=canvas)
            before = page.evaluate(_CANVAS_IN, canvas)
            k_slider = tmd.locator(".widget-slider").filter(
                has=page.locator(".widget-label", has_text=re.compile(r"^k$"))).first
            k_slider.locator(".noUi-handle").first.focus()
            page.keyboard.press("ArrowRight")
            page.wait_for_function("(a) => a[0].textContent.includes('mode 1 of 3') && a[0].innerText !== a[1]",
                                   arg=[t_html.element_handle(), text0])
            page.wait_for_function(f"(a) => ({_CANVAS_IN})(a[0]) !== a[1]", arg=[canvas, before])
            assert "raised" not in t_html.inner_text()
            assert "Error displaying widget" not in page.inner_text("body")
            _every_control(page)
            page.goto("about:blank")
        except Exception:
            with contextlib.suppress(Exception):   # evidence for the failure report
                page.screenshot(path=str(tmp_path / "failure.png"), full_page=True)
                print(f"screenshot: {tmp_path / 'failure.png'}; server log: {tmp_path / 'lab.log'}")
            raise
        finally:
            context.close()


_ERRORS = """() => [...document.querySelectorAll('.jp-OutputArea-output')]
    .filter(e => e.dataset.mimeType === 'application/vnd.jupyter.stderr'
                 || /Traceback|Error displaying widget|model not found/.test(e.textContent))
    .map(e => e.textContent.slice(0, 500))"""


def _every_control(page) -> None:
    """Move every control of every explorer (menus, toggles, check boxes there and back):
    each move brings its explorer a new, different frame, without an error."""
    boxes = page.locator(".vibkit-explorer")
    moved = 0
    for e in range(N_EXPLORERS):
        canvas = boxes.nth(e).locator(".jupyter-matplotlib-canvas-div canvas").first.element_handle()
        readout = boxes.nth(e).locator(".widget-html-content").first
        found = drive.controls(page, e)
        assert len(found) >= 2, f"explorer {e}: controls {[c.name for c in found]}"
        for c in found:
            for _ in range(1 if c.kind == "slider" else 2):
                before = page.evaluate(_CANVAS_IN, canvas)
                drive.step(page, c, quiet_ms=250.0)
                assert page.evaluate(_CANVAS_IN, canvas) != before, \
                    f"explorer {e}, {c.name}: the frame drawn is the one before"
                assert "raised" not in readout.inner_text(), f"explorer {e}, {c.name}: {readout.inner_text()}"
                moved += 1
        assert page.evaluate(_ERRORS) == [], f"explorer {e}: errors in the notebook"
    assert moved >= 40, moved


def test_missing_chromium_fails_with_the_install_hint(monkeypatch):
    # without the browser the test must fail (never skip) and say how to install it
    monkeypatch.setattr(lab, "CHROMIUM", "/nonexistent/chromium")
    with pytest.raises(pytest.fail.Exception, match="run `make browser-deps`"):
        _chromium_or_fail()
