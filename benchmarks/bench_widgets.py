"""Explorer update latency in the kernel, as under ``%matplotlib widget`` (ipympl).

Run: ``.venv/bin/python benchmarks/bench_widgets.py``.

What is timed is the kernel's work for one control move in the course's setting, the ipympl
canvas: the callback (the library call and the artist updates), the drawing (the animated
artists that changed, or a complete draw) and the diff image ipympl encodes and sends.  The
explorers are built on real ipympl canvases without a front end: this script sends each
canvas the front end's ``initialized`` (so frames are sent as they are drawn, without
data-URL copies) and answers ``draw`` requests as the browser does.  Controls cycle through
distinct values; the median over ``MOVES`` moves is reported.

Baseline, measured interleaved in the same run: a bare ipympl figure of the same size with
one line, drawn and sent (Agg draw + diff image): the floor of a complete draw.

Targets: the browser budgets of CONTRIBUTING.md ("Performance": a slider under 100 ms
median, a menu or toggle under 250 ms) minus what the browser adds to the kernel time this
script measures.  ``benchmarks/browser_latency.py`` measures that in a real JupyterLab
(headless Chromium, same machine) for every control of every explorer: from the key press
to the first frame on the canvas, minus the kernel's time for the move, 16-75 ms per control
(median of 4 moves, load 1.7-2.6; every move is one message to the kernel and one frame
back): under 1 ms in the page before the message leaves, 3-10 ms to the kernel, 18-44 ms
from the kernel's frame to the canvas (transport, ipympl's front end, PNG decode, draw).
With 50 ms for the browser:

* ``drag``, a slider dragged through a continuous parameter: 100 - 50 -> ``DRAG_MS`` = 50 ms;
* ``choice``, a menu, a toggle or a slider stepping through a few discrete choices (mode
  number, number of modes or masses, often a new layout and a complete draw):
  250 - 50 -> ``CHOICE_MS`` = 200 ms;
* ``animation``, a frame of a ``Play`` control: also under the ``Play`` interval (60 ms for
  the modes explorer, 50 ms for the MSTMM response), so that frames do not queue.

Load: this 2-core machine is shared, and within one run the bare draw's median swings
between 25 and 45 ms with the load; the explorer's moves swing with it.  A target is
therefore checked on the move's time in units of the bare draw measured beside it:
``ratio x BARE_DRAW_MS``, the time of the move when the bare draw takes ``BARE_DRAW_MS`` =
25 ms (its median here at load 2-3).  The absolute median is printed too.

Exit status 1 if a target is missed.  The columns: the median, the median of its part
spent in vibkit's library calls (``LIBRARY``: solvers, responses, characteristic function
and count, deflection lines; the rest is the widget's: artists, readout, draw, image), the
baseline, the ratio median / baseline, that ratio x ``BARE_DRAW_MS`` (checked against the
target), the target, and during the ``MOVES`` moves the complete draws, the moves that drew
some axes again on their own (the others drew only animated artists) and the
constrained-layout runs (a complete draw reuses the axes positions found before for the
same margin texts; each run costs about one draw).
"""

from __future__ import annotations

import functools
import importlib
import os
import sys
import time

os.environ["MPLBACKEND"] = "module://ipympl.backend_nbagg"

import numpy as np  # noqa: E402

from _timing import load_average  # noqa: E402
from run_all import target  # noqa: E402

MOVES = 25
DRAG_MS, CHOICE_MS = 50.0, 200.0
BARE_DRAW_MS = 25.0


#: The library functions the explorers call, as (module, attribute): their time is the
#: "library" column (outermost calls only).
LIBRARY = [("vibkit.widgets.modes", "modes"), ("vibkit.widgets.orthogonality", "modes"),
           ("vibkit.widgets.orthogonality", "orthogonality"), ("vibkit.widgets.expansion", "modes"),
           ("vibkit.widgets.expansion", "truncated_expansion"), ("vibkit.widgets.response", "modes"),
           ("vibkit", "forced_response"), ("vibkit", "free_response"), ("vibkit", "frf"),
           ("vibkit", "modal_damping"), ("vibkit.mstmm.eigen", "modes"),
           ("vibkit.mstmm.eigen", "ChainModes.orthogonality"), ("vibkit.mstmm.eigen", "ChainModes.__getitem__"),
           ("vibkit.mstmm.frequency_equation", "characteristic"),
           ("vibkit.mstmm.frequency_equation", "naive_determinant"), ("vibkit.mstmm.count", "count_below"),
           ("vibkit.widgets.mstmm", "deflection_line"), ("vibkit.widgets.mstmm_response", "deflection_line"),
           ("vibkit.mstmm", "static_response"), ("vibkit.mstmm", "transient_response")]


class LibraryClock:
    """Seconds spent in the ``LIBRARY`` functions (outermost calls), summed in ``total``."""

    def __init__(self):
        self.total, self.per, self._depth = 0.0, {}, 0
        for module, name in LIBRARY:
            owner = importlib.import_module(module)
            *path, attr = name.split(".")
            for part in path:
                owner = getattr(owner, part)
            setattr(owner, attr, self._wrap(getattr(owner, attr), f"{module.rsplit('.', 1)[-1]}.{name}"))

    def _wrap(self, fn, label):
        @functools.wraps(fn)
        def timed(*args, **kwargs):
            if self._depth:
                return fn(*args, **kwargs)
            self._depth += 1
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                dt = time.perf_counter() - t0
                self.total += dt
                self.per[label] = self.per.get(label, 0.0) + dt
                self._depth -= 1
        return timed


CLOCK = None


class Frontend:
    """Stands in for the browser side of one ipympl canvas: says it is initialized, and
    answers each ``draw`` event with the ``draw`` request that makes the kernel draw."""

    def __init__(self, canvas):
        self.canvas, self.pending = canvas, False
        send = canvas.send_event

        def send_event(event_type, **kwargs):
            if event_type == "draw":
                self.pending = True
            return send(event_type, **kwargs)

        canvas.send_event = send_event
        canvas._handle_message(canvas, {"type": "initialized"}, [])
        canvas.handle_event({"type": "draw"})           # the first frame

    def settle(self) -> None:
        if self.pending:
            self.pending = False
            self.canvas.handle_event({"type": "draw"})


def _baseline_factory(figsize, dpi):
    import matplotlib.pyplot as plt

    with plt.ioff():
        fig = plt.figure(figsize=figsize, dpi=dpi)
    ax = fig.subplots()
    (line,) = ax.plot(np.arange(10.0), np.zeros(10))
    front = Frontend(fig.canvas)
    rng = np.random.default_rng(0)

    def run():
        line.set_ydata(rng.standard_normal(10))
        fig.canvas.draw_idle()
        front.settle()
    return run


def _drag(lo, hi, n=MOVES):
    """Values a slider passes through when dragged from lo to hi and back."""
    up = list(np.round(np.linspace(lo, hi, n // 2 + 1), 6))
    return up + up[-2:0:-1]


def _cases():
    """(name, kind, target ms, explorer, control, values).  ``control`` is an attribute name
    or the widget itself (a chain parameter's slider)."""
    from vibkit import widgets as vw

    def modes():
        return vw.modes_explorer("chain", n=5)

    def tip(**kw):
        return vw.mstmm_explorer(n_modes=4, **kw)

    ex = modes()
    yield "modes: mass", "drag", DRAG_MS, modes(), "mass", _drag(1.0, 2.0)
    yield ("modes: animation frame", "animation", min(DRAG_MS, ex.play.interval), ex, "phase",
           list(range(1, 40)))
    yield "modes: mode selector", "choice", CHOICE_MS, modes(), "mode", [1, 2, 3, 4, 5]
    yield "modes: masses n", "choice", CHOICE_MS, modes(), "n", [3, 4, 5, 6, 7]
    yield ("orthogonality: perturbation", "drag", DRAG_MS, vw.orthogonality_explorer("star"),
           "perturbation", _drag(0.0, 0.3))
    yield ("orthogonality: basis angle", "drag", DRAG_MS, vw.orthogonality_explorer("star"), "angle",
           _drag(30.0, 90.0))
    yield "expansion: modes kept", "choice", CHOICE_MS, vw.expansion_explorer(), "n_modes", [1, 2, 3, 4, 5, 6]
    yield ("response: forcing frequency", "drag", DRAG_MS, _forced(vw.response_explorer()), "Omega",
           _drag(0.8, 1.2))
    yield "response: damping", "drag", DRAG_MS, vw.response_explorer(), "zeta", _drag(0.02, 0.1)
    yield "mstmm: tip mass (new chain)", "drag", DRAG_MS, tip(), "mass_ratio", _drag(0.25, 1.0)
    yield "mstmm: mode shape", "choice", CHOICE_MS, tip(), "mode", [1, 2, 3, 4]
    yield "mstmm: number of modes", "choice", CHOICE_MS, tip(), "n_modes", [3, 4, 5, 6]
    yield ("mstmm response: tip mass", "drag", DRAG_MS, vw.mstmm_response_explorer(n_modes=4),
           "mass_ratio", _drag(0.4, 0.8))
    ex = vw.mstmm_response_explorer(n_modes=4)
    yield ("mstmm response: snapshot", "animation", min(DRAG_MS, ex.play.interval), ex, "time",
           list(range(1, 60)))
    frame = _l_frame()
    yield ("planar L-frame: mode shape", "choice", CHOICE_MS, tip(chain=frame), "mode", [1, 2, 3, 4])
    yield ("planar L-frame: naive/robust", "choice", CHOICE_MS, tip(chain=frame), "function",
           ["naive", "scaled"])
    yield "planar L-frame: number of modes", "choice", CHOICE_MS, tip(chain=frame), "n_modes", [3, 4, 5, 6]
    ex = tip(chain=_l_frame, params={"angle": (0.0, 1.0)})
    yield "planar callable: angle", "drag", DRAG_MS, ex, ex.parameters["angle"], _drag(0.2, 0.6)
    ex = vw.mstmm_response_explorer(chain=frame, n_modes=4)
    yield ("planar response: snapshot", "animation", min(DRAG_MS, ex.play.interval), ex, "time",
           list(range(1, 60)))
    yield ("planar response: modes superposed", "choice", CHOICE_MS,
           vw.mstmm_response_explorer(chain=frame, n_modes=4), "n_modes", [2, 3, 4, 5])


def _l_frame(angle=0.0):
    """Planar L-frame: a column (L = 1) and a beam (L = 0.8) at ``angle`` from x, EI = 2,
    EA = 400, rhoA = 1.5, clamped base, free tip."""
    from vibkit import mstmm as tm

    beam = dict(EI=2.0, rhoA=1.5, EA=400.0)
    return tm.Chain([tm.Beam(L=1.0, angle=np.pi / 2, **beam), tm.Beam(L=0.8, angle=angle, **beam)],
                    kind="planar")


def _forced(ex):
    ex.F0.value = 0.5
    return ex


def measure(ex, control, values, baseline) -> tuple[float, float, float]:
    """Median kernel time of a move of ``control``, of its library part (when the
    ``LibraryClock`` is installed, else nan) and of the baseline redraw [ms]."""
    slider = getattr(ex, control) if isinstance(control, str) else control
    front = ex.frontend
    times, lib, base = [], [], []
    for i in range(MOVES):
        v = values[i % len(values)]
        if slider.value == v:                       # make every move a change
            v = values[(i + 1) % len(values)]
        lib0 = CLOCK.total if CLOCK else np.nan
        t0 = time.perf_counter()
        slider.value = v
        front.settle()
        times.append(time.perf_counter() - t0)
        lib.append((CLOCK.total if CLOCK else np.nan) - lib0)
        t0 = time.perf_counter()
        baseline()
        base.append(time.perf_counter() - t0)
    return tuple(1e3 * float(np.median(x)) for x in (times, lib, base))


def main() -> int:
    import matplotlib
    import matplotlib.pyplot as plt

    global CLOCK
    CLOCK = LibraryClock()
    print(f"backend {matplotlib.get_backend()}; {load_average()}")
    print(f"{'explorer: control':36s} {'kind':>9s} {'median ms':>10s} {'library':>8s} {'baseline':>9s}"
          f" {'ratio':>6s} {'at 25 ms':>8s} {'target':>8s}        {'complete':>8s} {'axes':>6s} {'layouts':>7s}")
    rows = []
    for name, kind, limit, ex, control, values in _cases():
        if not ex.uses_ipympl:
            raise RuntimeError(f"{name}: the explorer does not use the ipympl canvas")
        ex.frontend = Frontend(ex.figure.canvas)
        before, laid, drawn, own = ex.updates, ex.layouts_computed, ex.frames.complete_draws, ex.frames.static_draws
        baseline = _baseline_factory(tuple(ex.figure.get_size_inches()), ex.figure.dpi)
        per0 = dict(CLOCK.per)
        med, lib, base = measure(ex, control, values, baseline)
        assert ex.updates > before, f"{name}: the control did not trigger an update"
        split = sorted(((v - per0.get(k, 0.0)) / MOVES, k) for k, v in CLOCK.per.items())[::-1]
        norm = med / base * BARE_DRAW_MS
        print(f"{name:36s} {kind:>9s} {med:10.1f} {lib:8.1f} {base:9.1f} {med / base:6.2f} {norm:8.1f}"
              f" {limit:6.0f}ms {'ok' if norm < limit else 'MISSED':6s} {ex.frames.complete_draws - drawn:8d}"
              f" {ex.frames.static_draws - own:6d} {ex.layouts_computed - laid:7d}", flush=True)
        if norm >= limit:           # where the library part goes (mean per move)
            print("    library per move: " + ", ".join(f"{k} {1e3 * v:.1f} ms" for v, k in split if v > 5e-4))
        rows.append((name, kind, limit, med, lib, base, norm))
        plt.close("all")
    load = load_average()
    ok = [target(f"widget {name}", norm < limit,
                 f"{norm:.1f} ms at a {BARE_DRAW_MS:.0f} ms bare draw (median {med:.1f} ms, library "
                 f"{lib:.1f} ms, bare draw {base:.1f} ms; {kind} target < {limit:.0f} ms; {load})")
          for name, kind, limit, med, lib, base, norm in rows]
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main())
