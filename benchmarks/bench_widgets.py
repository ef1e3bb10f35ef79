"""Explorer update latency: one slider move = callback + Agg redraw (+ PNG for the view).

Run: ``.venv/bin/python benchmarks/bench_widgets.py``.  Each explorer is built under the Agg
backend, so its view is the PNG image widget and a move costs the callback (the library
call), the artist updates, a full Agg draw and the PNG encoding of the figure (under ipympl
the kernel does the same draw and encoding when the browser asks for the frame).  Slider
moves cycle through distinct values; the median over ``MOVES`` moves is reported.

Baseline, measured interleaved in the same run: a bare Agg draw + PNG of a figure of the
same size holding one line (the floor of any redraw), so the ratio says how much the
explorer adds on top of "just drawing".

Targets (CONTRIBUTING.md, "Performance"): median under 50 ms for the classic explorers, under 150 ms for MSTMM.
Exit status 1 if a target is missed.  The last column counts the constrained-layout runs
during the moves (a full draw reuses the axes positions found before for the same margin
texts, so a drag mostly runs none; each run costs about as much as a full draw).
"""

from __future__ import annotations

import io
import os
import sys
import time

os.environ["MPLBACKEND"] = "Agg"

import numpy as np  # noqa: E402

MOVES = 25
TARGET_MS = {"classic": 50.0, "mstmm": 150.0}


def _baseline_factory(figsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import Image

    fig = Figure(figsize=figsize, dpi=80)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    (line,) = ax.plot(np.arange(10.0), np.zeros(10))
    rng = np.random.default_rng(0)

    def run():
        line.set_ydata(rng.standard_normal(10))
        fig.canvas.draw()
        buf = io.BytesIO()
        Image.frombuffer("RGBA", fig.canvas.get_width_height(), fig.canvas.buffer_rgba(),
                         "raw", "RGBA", 0, 1).save(buf, "png", compress_level=1)
    return run


def _drag(lo, hi, n=MOVES):
    """Values a slider passes through when dragged from lo to hi and back."""
    up = list(np.round(np.linspace(lo, hi, n // 2 + 1), 6))
    return up + up[-2:0:-1]


def _cases():
    """(name, target group, explorer, control, values): drags, selectors, and moves that
    always need a full redraw (new axes layout), reported separately.  ``control`` is an
    attribute name or the widget itself (a chain parameter's slider)."""
    from vibkit import widgets as vw

    yield ("modes: mass (drag)", "classic", vw.modes_explorer("chain", n=5), "mass", _drag(1.0, 2.0))
    yield ("modes: animation frame", "classic", vw.modes_explorer("chain", n=5), "phase", list(range(1, 40)))
    yield ("modes: mode selector", "classic", vw.modes_explorer("chain", n=5), "mode", [1, 2, 3, 4, 5])
    yield ("modes: masses n (full redraw)", "classic", vw.modes_explorer("chain", n=5), "n", [3, 4, 5, 6, 7])
    yield ("orthogonality: perturbation (drag)", "classic", vw.orthogonality_explorer("star"),
           "perturbation", _drag(0.0, 0.3))
    yield ("orthogonality: basis angle (drag)", "classic", vw.orthogonality_explorer("star"), "angle",
           _drag(30.0, 90.0))
    yield ("expansion: modes kept", "classic", vw.expansion_explorer(), "n_modes", [1, 2, 3, 4, 5, 6])
    yield ("response: forcing frequency (drag)", "classic", _forced(vw.response_explorer()), "Omega",
           _drag(0.8, 1.2))
    yield ("response: damping (drag)", "classic", vw.response_explorer(), "zeta", _drag(0.02, 0.1))
    yield ("mstmm: tip mass (drag, new chain)", "mstmm", vw.mstmm_explorer(n_modes=4), "mass_ratio",
           _drag(0.25, 1.0))
    yield ("mstmm: mode shape", "mstmm", vw.mstmm_explorer(n_modes=4), "mode", [1, 2, 3, 4])
    yield ("mstmm: number of modes (full redraw)", "mstmm", vw.mstmm_explorer(n_modes=4), "n_modes",
           [3, 4, 5, 6])
    yield ("mstmm response: tip mass (drag)", "mstmm", vw.mstmm_response_explorer(n_modes=4),
           "mass_ratio", _drag(0.4, 0.8))
    yield ("mstmm response: snapshot (animation)", "mstmm", vw.mstmm_response_explorer(n_modes=4),
           "time", list(range(1, 60)))
    frame = _l_frame()
    yield ("mstmm planar L-frame: mode shape", "mstmm", vw.mstmm_explorer(chain=frame, n_modes=4), "mode",
           [1, 2, 3, 4])
    yield ("mstmm planar L-frame: naive/robust", "mstmm", vw.mstmm_explorer(chain=frame, n_modes=4),
           "function", ["naive", "scaled"])
    yield ("mstmm planar L-frame: modes (full redraw)", "mstmm", vw.mstmm_explorer(chain=frame, n_modes=4),
           "n_modes", [3, 4, 5, 6])
    ex = vw.mstmm_explorer(chain=_l_frame, params={"angle": (0.0, 1.0)}, n_modes=4)
    yield ("mstmm planar callable: angle (drag)", "mstmm", ex, ex.parameters["angle"], _drag(0.2, 0.6))
    yield ("mstmm response planar: snapshot", "mstmm", vw.mstmm_response_explorer(chain=frame, n_modes=4),
           "time", list(range(1, 60)))
    yield ("mstmm response planar: modes superposed", "mstmm",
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


def measure(ex, control, values, baseline) -> tuple[float, float]:
    slider = getattr(ex, control) if isinstance(control, str) else control
    times, base = [], []
    for i in range(MOVES):
        v = values[i % len(values)]
        if slider.value == v:                       # make every move a change
            v = values[(i + 1) % len(values)]
        t0 = time.perf_counter()
        slider.value = v
        times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        baseline()
        base.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times)), 1e3 * float(np.median(base))


def main() -> int:
    failed = 0
    print(f"{'explorer: control':38s} {'median ms':>10s} {'baseline ms':>12s} {'ratio':>7s} {'target':>8s}"
          f"      {'layouts':>7s}")
    for name, group, ex, control, values in _cases():
        before, laid = ex.updates, ex.layouts_computed
        baseline = _baseline_factory(tuple(ex.figure.get_size_inches()))
        med, base = measure(ex, control, values, baseline)
        assert ex.updates > before, f"{name}: the slider did not trigger an update"
        target = TARGET_MS[group]
        ok = med < target
        failed += not ok
        print(f"{name:38s} {med:10.1f} {base:12.1f} {med / base:7.2f} {target:6.0f}ms {'ok' if ok else 'MISSED':6s}"
              f" {ex.layouts_computed - laid:7d}", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
