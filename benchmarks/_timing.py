"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/bench_*.py``)."""

from __future__ import annotations

import os
import time


def timed(fn):
    """``(seconds, result)`` of one call of ``fn``; the scripts interleave repeats and keep
    the best, so that every method sees the same machine load."""
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def load_average() -> str:
    """The 1, 5 and 15 minute load averages, printed beside every ratio."""
    return "load average %.2f %.2f %.2f" % os.getloadavg()
