"""Browser latency of every control of every explorer: key press -> changed canvas frame.

Run: ``.venv/bin/python benchmarks/browser_latency.py [MOVES [EXPLORER ...]]`` (needs
``/usr/bin/chromium`` and playwright, as the browser test; about four minutes; EXPLORER: the
names the fixture gives them, e.g. ``modes planar``).  Part of ``make bench`` (``run_all.py``
runs it after the ``bench_*.py`` scripts; ``make bench BENCH=browser``).  With
``VIBKIT_LATENCY_LOG=path`` the raw log (every kernel message, every move) is written there.

A throw-away JupyterLab (``tests/browser/lab.py``) runs the browser test's fixture notebook
``tests/browser/explorers.ipynb`` (every explorer under ``%matplotlib widget``, ipympl) with
one cell added after ``%matplotlib widget``: it wraps ``ipywidgets.Widget._handle_msg`` so
that the kernel logs, for every message of the front end (a control's change with its
callback, a ``draw`` request of ipympl's front end, ...), its wall-clock start, its duration,
its CPU time, and the complete draws, axes drawn on their own, constrained layouts and
``draw_idle`` calls it made.  Once every canvas has its first frame, headless Chromium
moves every control of every explorer ``MOVES`` times (default 4, rounded up to even, so
that each control ends where it began) as a user does (``tests/browser/drive.py``: arrow
keys on a slider's handle, the next option of a menu, a click on a toggle or a check box)
and waits for the frame.  Per control, medians over its moves:

* ``latency``: from the key press to the first ``drawImage`` of a new frame on that
  explorer's canvas (what the user waits for); ``last``: to the last one (``frames`` > 1:
  more than one frame per move);
* ``kernel``: the kernel's wall time on the messages of the move; ``cpu``: their CPU time
  (this part does not grow with the load of other processes, only through contention for
  caches); ``overhead = latency - kernel``, split into ``page`` (key press -> the message
  leaves the page), ``in`` (-> the kernel starts on it) and ``out`` (the kernel is done ->
  the first frame is drawn: transport, ipympl's front end, PNG decode, canvas draw);
* ``msgs``: the kernel's messages per move (1: the control's change, answered with the
  frame; more: also a ``draw`` request of the front end, one more round trip and a complete
  draw); ``draws``: the largest counts of one move, as four digits (complete draws, axes
  drawn on their own, layouts computed, ``draw_idle`` calls).

Targets (issue "Lectures a lecturer can project", CONTRIBUTING.md "Performance"): on a quiet
2-core machine the median latency of a slider under 100 ms, of a menu, toggle, check box or
a slider that changes the model's size (number of masses or of modes computed) under
250 ms.  The machine this runs on is shared, so a TARGET line compares the median latency
measured *now* (with the load average printed beside it), not a load-corrected guess; the
``cpu`` column is what argues the quiet-machine value when the load is high.  Exit status 1
if a target is missed.
"""

from __future__ import annotations

import importlib.util
import json
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from _timing import load_average
from run_all import target

ROOT = Path(__file__).resolve().parent.parent
BROWSER = ROOT / "tests" / "browser"
SLIDER_MS, CHOICE_MS = 100.0, 250.0

#: sliders whose move changes the size of the model (masses, modes computed or superposed):
#: the "choice" target
SIZE_SLIDERS = {"masses n", "modes", "modes superposed"}

_SETUP = r"""
import json, time
import ipywidgets
import matplotlib.layout_engine
from vibkit.widgets import _frames
import traceback
from matplotlib.backends import backend_webagg_core
# complete draws, axes drawn on their own, layouts computed, draw_idle calls (each asks the
# browser for a draw request: one more round trip and a complete draw)
KLOG, COUNTS, IDLE = [], [0, 0, 0, 0], []
def _counting(cls, name, i):
    orig = getattr(cls, name)
    def counted(*args, **kwargs):
        COUNTS[i] += 1
        return orig(*args, **kwargs)
    setattr(cls, name, counted)
_counting(_frames.Frames, "after_complete_draw", 0)
_counting(_frames.Frames, "_draw_static", 1)
_counting(matplotlib.layout_engine.ConstrainedLayoutEngine, "execute", 2)
_idle = backend_webagg_core.FigureCanvasWebAggCore.draw_idle
def _draw_idle(self):
    COUNTS[3] += 1
    IDLE.append("".join(traceback.format_stack(limit=12)[:-1]))
    return _idle(self)
backend_webagg_core.FigureCanvasWebAggCore.draw_idle = _draw_idle
_orig = ipywidgets.Widget._handle_msg
def _timed(self, msg):
    t0, c0, p0, n0 = time.time(), time.process_time(), time.perf_counter(), list(COUNTS)
    try:
        return _orig(self, msg)
    finally:
        data = msg["content"]["data"]
        what = data.get("method", "?") + ":" + (",".join(data.get("state", {})) if "state" in data
                                                else str(data.get("content", {}).get("type")))
        KLOG.append((1e3 * t0, 1e3 * (time.perf_counter() - p0), 1e3 * (time.process_time() - c0),
                     *(b - a for a, b in zip(n0, COUNTS)), type(self).__name__ + " " + what))
        if COUNTS[3] > n0[3]:
            IDLE[-1] = what + "\n" + IDLE[-1]
ipywidgets.Widget._handle_msg = _timed
"""

def _module(name: str):
    spec = importlib.util.spec_from_file_location(f"vibkit_browser_{name}", BROWSER / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _notebook(path: Path) -> int:
    """The fixture notebook with the timing cell after ``%matplotlib widget`` and one that
    prints the log at the end; the number of explorers it makes."""
    import nbformat

    nb = nbformat.read(BROWSER / "explorers.ipynb", as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code[0].source.strip() == "%matplotlib widget", code[0].source
    at = nb.cells.index(code[0]) + 1
    nb.cells.insert(at, nbformat.v4.new_code_cell(_SETUP))
    # run with the others (nothing printed), then again after the moves
    nb.cells.append(nbformat.v4.new_code_cell(
        "_klog_runs = globals().get('_klog_runs', 0) + 1\nif _klog_runs > 1:\n    print('KLOG=' + json.dumps([KLOG, IDLE[-20:]]))"))
    for c in nb.cells:
        c.pop("id", None)
    nb.nbformat_minor = 4
    nbformat.write(nb, path)
    return len(code) - 1


def main(argv) -> int:
    moves = 2 * -(-int(argv[0]) // 2) if argv else 4   # even: each control ends where it began
    only = argv[1:]                                     # names of explorers (default all)
    lab, drive = _module("lab"), _module("drive")
    if not os.access(lab.CHROMIUM, os.X_OK):
        print(f"{lab.CHROMIUM} is missing (make browser-deps)")
        return 1
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="vibkit-latency-") as tmp:
        tmp = Path(tmp)
        nb = tmp / "latency.ipynb"
        n_explorers = _notebook(nb)
        with lab.jupyterlab(tmp / "lab", [nb]) as url, sync_playwright() as pw:
            context = pw.chromium.launch_persistent_context(
                str(tmp / "profile"), executable_path=lab.CHROMIUM, headless=True,
                args=lab.CHROMIUM_FLAGS, viewport={"width": 1400, "height": 1800})
            try:
                return _measure(context, url, drive, n_explorers, moves, only)
            finally:
                context.close()


def _open(page, url, drive, n_explorers):
    page.set_default_timeout(60_000)
    page.goto(f"{url}/lab/tree/latency.ipynb?reset", wait_until="domcontentloaded")
    page.wait_for_function("() => window.jupyterapp && document.querySelector('.jp-Notebook .jp-Cell')")
    page.wait_for_function("""() => { const w = window.jupyterapp.shell.currentWidget;
        const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
        return !!k && k.connectionStatus === 'connected' && k.status === 'idle'; }""", timeout=90_000)
    drive.install(page)
    cells = page.evaluate("() => window.jupyterapp.shell.currentWidget.content.widgets"
                          ".filter(c => c.model.type === 'code').length")
    page.evaluate("() => { window.jupyterapp.commands.execute('notebook:run-all-cells'); }")
    page.wait_for_function(f"""() => {{ const p = [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')];
        return p.length === {cells} && p.every(e => /\\[\\d+\\]/.test(e.textContent)); }}""",
                           timeout=180_000)
    page.wait_for_function(f"() => document.querySelectorAll('.vibkit-explorer').length === {n_explorers} &&"
                           f" document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas').length >= {n_explorers}",
                           timeout=120_000)
    drive.wait_drawn(page, n_explorers)


def _measure(context, url, drive, n_explorers, moves, only=()) -> int:
    page = context.new_page()
    _open(page, url, drive, n_explorers)
    titles = page.evaluate("() => [...document.querySelectorAll('.jp-CodeCell')].filter(c => "
                           "c.querySelector('.vibkit-explorer')).map(c => c.querySelector('.jp-InputArea')"
                           ".innerText.split('\\n').find(l => /=\\s*vw\\./.test(l)))")
    rows = []
    for e in range(n_explorers):
        if only and titles[e].split("=")[0].strip() not in only:
            continue
        for c in drive.controls(page, e):
            for _ in range(moves):
                drive.step(page, c)
            rows.append((titles[e], c))
    # the kernel's log, printed by the last cell
    page.evaluate("() => { const nb = window.jupyterapp.shell.currentWidget.content;"
                  " nb.activeCellIndex = nb.widgets.length - 1; window.jupyterapp.commands.execute('notebook:run-cell'); }")
    out = page.wait_for_function("""() => { const o = [...document.querySelectorAll('.jp-OutputArea-output')]
        .map(e => e.textContent).find(t => t.startsWith('KLOG=')); return o || false; }""").json_value()
    entries, idle = json.loads(out[len("KLOG="):])
    entries = sorted(entries)
    if os.environ.get("VIBKIT_LATENCY_LOG"):
        Path(os.environ["VIBKIT_LATENCY_LOG"]).write_text(json.dumps(
            {"klog": entries, "idle": idle, "moves": [(t, c.name, c.records) for t, c in rows]}))
    klog = np.array([e[:7] for e in entries])
    return _report(rows, klog)


def _report(rows, klog) -> int:
    marks = sorted(r["mark"] for _, c in rows for r in c.records)
    nxt = dict(zip(marks, marks[1:] + [np.inf]))
    load = load_average()
    print(f"{load}; kernel messages logged: {len(klog)}")
    print(f"{'explorer: control':58s} {'kind':>6s} {'latency':>8s} {'last':>6s} {'kernel':>7s} {'cpu':>6s}"
          f" {'overhead':>8s} {'page':>5s} {'in':>5s} {'out':>5s} {'msgs':>5s} {'frames':>6s} {'draws':>5s} {'target':>7s}"
          "  (medians over moves, ms)")
    results = []
    for title, c in rows:
        lat, last, ker, cpu, msgs, frames, draws, legs = [], [], [], [], [], [], [], []
        for r in c.records:
            # the kernel's messages from this key press to the next one
            sel = (klog[:, 0] >= r["mark"] - 2.0) & (klog[:, 0] < nxt[r["mark"]] - 2.0)
            lat.append(r["first"])
            last.append(r["last"])
            ker.append(klog[sel, 1].sum())
            cpu.append(klog[sel, 2].sum())
            msgs.append(int(sel.sum()))
            frames.append(r["frames"])
            draws.append("%d%d%d%d" % tuple(klog[sel, 3:7].sum(axis=0)))
            # the overhead's legs: key press -> message sent (page), sent -> kernel starts
            # (transport in), kernel done -> first frame drawn (transport out, decode, draw)
            if sel.any() and r["sent"] is not None:
                k0, k1 = klog[sel, 0][0], (klog[sel, 0] + klog[sel, 1])[0]
                legs.append((r["sent"] - r["mark"], k0 - r["sent"], r["mark"] + r["first"] - k1))
        legs = np.median(np.array(legs), axis=0) if legs else np.full(3, np.nan)
        kind = "choice" if c.kind != "slider" or c.label in SIZE_SLIDERS else "slider"
        limit = CHOICE_MS if kind == "choice" else SLIDER_MS
        med = float(np.median(lat))
        name = f"{title.split('=')[0].strip()}: {c.name}"
        print(f"{name:58s} {kind:>6s} {med:8.1f} {np.median(last):6.1f} {np.median(ker):7.1f}"
              f" {np.median(cpu):6.1f} {med - np.median(ker):8.1f} {legs[0]:5.1f} {legs[1]:5.1f} {legs[2]:5.1f} {'/'.join(map(str, sorted(set(msgs)))):>5s}"
              f" {'/'.join(map(str, sorted(set(frames)))):>6s} {max(draws):>5s} {limit:5.0f}ms {'ok' if med < limit else 'MISSED'}",
              flush=True)
        results.append((name, kind, limit, med, float(np.median(ker)), float(np.median(cpu))))
    load = load_average()
    print(load)
    ok = [target(f"browser {name}", med < limit,
                 f"median {med:.1f} ms from key press to frame (kernel {ker:.1f} ms, of it CPU {cpu:.1f} ms;"
                 f" {kind} target < {limit:.0f} ms on a quiet machine; {load})")
          for name, kind, limit, med, ker, cpu in results]
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
