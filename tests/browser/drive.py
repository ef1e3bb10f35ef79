"""Drive every control of the explorers in a real JupyterLab page (helpers, not tests).

Shared by ``tests/test_browser.py`` (does every control change its canvas, without error?)
and ``benchmarks/browser_latency.py`` (how long from the key press to that frame?).

The page is a JupyterLab tab (``tests/browser/lab.py``) of the fixture notebook
``explorers.ipynb``: every explorer of :mod:`vibkit.widgets` under ``%matplotlib widget``.
:data:`HOOKS` (evaluated in the page before the cells run) records

* ``window.__marks``: the wall-clock time [ms] of every ``keydown`` and ``mousedown``, the
  start of a move;
* ``window.__sends``: the time of every message the page sends on a websocket (to the
  kernel: the first one after a key press carries the control's change);
* ``window.__draws``: ``[time, explorer]`` of every ``drawImage`` on a canvas in the page
  (ipympl draws each frame it receives on its canvas with ``drawImage``), ``explorer`` being
  the index of the ``.vibkit-explorer`` box holding the canvas (-1: none).

:func:`controls` lists the controls of one explorer box in page order: every slider
(``.widget-slider``), menu (``.widget-dropdown``), toggle (``.widget-toggle-buttons``) and
check box (``.widget-checkbox``); the ``Play`` buttons are left out (they run a timer that
moves the ``phase`` / ``snapshot`` slider, which is driven itself).  :func:`move` makes one
move as a user would: a slider's handle gets the focus and ``ArrowRight`` / ``ArrowLeft``
(in a ``+ + - -`` pattern, turning at the ends), a menu's next or previous option is selected
(alternately; the move starts when the element fires ``change``), a toggle's other button or the check box is
clicked.  :func:`settle` waits until a frame was drawn on that explorer's canvas after the
move and nothing more for ``quiet_ms``; it returns the move's record (times in ms from the
key press to the first and to the last frame, the number of frames, and when the first
message after the key press left the page).
"""

from __future__ import annotations

import time

HOOKS = """() => {
    if (window.__marks) return;
    window.__marks = []; window.__draws = [];
    const now = () => performance.timeOrigin + performance.now();
    const mark = () => window.__marks.push(now());
    document.addEventListener('keydown', mark, true);
    document.addEventListener('mousedown', mark, true);
    window.__sends = [];
    const send = WebSocket.prototype.send;
    WebSocket.prototype.send = function (...args) {
        window.__sends.push(now());
        return send.apply(this, args);
    };
    const orig = CanvasRenderingContext2D.prototype.drawImage;
    CanvasRenderingContext2D.prototype.drawImage = function (...args) {
        const c = this.canvas;
        if (c.isConnected) {
            const box = c.closest('.vibkit-explorer');
            const all = [...document.querySelectorAll('.vibkit-explorer')];
            window.__draws.push([now(), box ? all.indexOf(box) : -1]);
        }
        return orig.apply(this, args);
    };
}"""

_SELECTOR = ".widget-slider, .widget-dropdown, .widget-toggle-buttons, .widget-checkbox"

_LIST = """(box) => [...box.querySelectorAll('%s')].map(el => {
    const kind = el.classList.contains('widget-slider') ? 'slider'
        : el.classList.contains('widget-dropdown') ? 'menu'
        : el.classList.contains('widget-toggle-buttons') ? 'toggle' : 'checkbox';
    // a check box says what it is beside its box (its left label holds a zero-width space)
    const text = (sel) => { const l = el.querySelector(sel); return l ? l.textContent.replace('\u200b', '').trim() : ''; };
    return [kind, text('.widget-label') || text('.widget-label-basic') || text('label')];
})""" % _SELECTOR

_SLIDER_NOW = "(el) => el.getAttribute('aria-valuetext')"   # aria-valuenow is rounded


class Control:
    """One control of one explorer: ``kind`` ("slider", "menu", "toggle", "checkbox"), its
    ``label`` and the ``records`` of its moves."""

    def __init__(self, explorer: int, index: int, kind: str, label: str):
        self.explorer, self.index, self.kind, self.label = explorer, index, kind, label
        self.direction, self.moves, self.records = 1, 0, []

    @property
    def name(self) -> str:
        return f"{self.kind} {self.label!r}" if self.label else self.kind


def install(page) -> None:
    page.evaluate(HOOKS)


def wait_drawn(page, n_explorers: int, *, quiet_ms: float = 1500.0, timeout_ms: float = 180_000) -> None:
    """Wait until every explorer's canvas got its first frame and no canvas was drawn for
    ``quiet_ms`` (the kernel has drawn them all: moves made before would wait behind it)."""
    page.wait_for_function("""(a) => {
        const seen = new Set(window.__draws.map(d => d[1]));
        const t = performance.timeOrigin + performance.now();
        return [...Array(a[0]).keys()].every(i => seen.has(i)) && t - window.__draws.at(-1)[0] > a[1];
    }""", arg=[n_explorers, quiet_ms], timeout=timeout_ms, polling=100)


def controls(page, explorer: int) -> list[Control]:
    box = page.locator(".vibkit-explorer").nth(explorer)
    return [Control(explorer, i, kind, label)
            for i, (kind, label) in enumerate(box.evaluate(_LIST))]


def _element(page, c: Control):
    return page.locator(".vibkit-explorer").nth(c.explorer).locator(_SELECTOR).nth(c.index)


def move(page, c: Control) -> None:
    """One move of ``c`` (see the module docstring); raises if the control did not change."""
    el = _element(page, c)
    if c.kind == "slider":
        handle = el.locator(".noUi-handle").first
        handle.focus()
        if c.moves and c.moves % 2 == 0:
            c.direction = -c.direction               # + + - - + + ...
        for _ in range(2):
            before = handle.evaluate(_SLIDER_NOW)
            page.keyboard.press("ArrowRight" if c.direction > 0 else "ArrowLeft")
            if handle.evaluate(_SLIDER_NOW) != before:
                break
            c.direction = -c.direction               # at an end: turn
        else:
            raise AssertionError(f"explorer {c.explorer}, {c.name}: the slider does not move")
    elif c.kind == "menu":
        # the next (or previous) option, chosen as a click on the open menu does: the
        # selection changes and the element fires "change" (the move starts there)
        select = el.locator("select").first
        n, i = select.evaluate("(s) => [s.options.length, s.selectedIndex]")
        if n < 2:
            raise AssertionError(f"explorer {c.explorer}, {c.name}: the menu has one option")
        if not 0 <= i + c.direction < n:
            c.direction = -c.direction
        select.evaluate("""(s, i) => { window.__marks.push(performance.timeOrigin + performance.now());
            s.selectedIndex = i; s.dispatchEvent(new Event('change', {bubbles: true})); }""", i + c.direction)
        c.direction = -c.direction                   # alternate
    elif c.kind == "toggle":
        el.locator("button:not(.mod-active)").first.click()
    else:
        el.locator("input[type=checkbox]").first.click()
    c.moves += 1


def frames_since(page, explorer: int, t0: float) -> list[float]:
    return page.evaluate("(a) => window.__draws.filter(d => d[1] === a[0] && d[0] > a[1]).map(d => d[0])",
                         [explorer, t0])


def settle(page, c: Control, n_marks: int, *, quiet_ms: float = 500.0, timeout_s: float = 30.0) -> dict:
    """Wait for the move's frames (see the module docstring); its record."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        state = page.evaluate("""(a) => {
            if (window.__marks.length <= a[1]) return null;
            const m = window.__marks.at(-1);
            const d = window.__draws.filter(x => x[1] === a[0] && x[0] > m).map(x => x[0]);
            const t = performance.timeOrigin + performance.now();
            const sent = window.__sends.find(x => x >= m);
            return {mark: m, draws: d, quiet: d.length ? t - d.at(-1) : 0, sent: sent === undefined ? null : sent};
        }""", [c.explorer, n_marks])
        if state is not None and state["draws"] and state["quiet"] > quiet_ms:
            d = state["draws"]
            rec = {"mark": state["mark"], "first": d[0] - state["mark"], "last": d[-1] - state["mark"],
                   "end": d[-1], "frames": len(d), "sent": state["sent"]}
            c.records.append(rec)
            return rec
        time.sleep(0.03)
    raise TimeoutError(f"explorer {c.explorer}, {c.name}: no frame reached its canvas within "
                       f"{timeout_s:.0f} s of the move")


def step(page, c: Control, **kw) -> dict:
    """:func:`move` then :func:`settle`."""
    n0 = page.evaluate("() => window.__marks.length")
    move(page, c)
    return settle(page, c, n0, **kw)
