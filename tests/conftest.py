"""Shared pytest fixtures: close every matplotlib figure a test opens; Agg backend; each test
runs at its module's mpmath precision and cannot change the next test's."""

from __future__ import annotations

import sys

import matplotlib
import pytest

# Agg for this process only: an MPLBACKEND environment variable would leak into the nbval
# and JupyterLab kernels that tests start, and change what notebooks display.
matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")



@pytest.fixture(autouse=True)
def _mpmath_precision(request):
    """mpmath's working precision is global to the process. A module that needs more digits
    says so with ``MP_DPS = mp.dps = 40`` (its import-time references use them too); every test
    runs at its module's ``MP_DPS`` (default 15), and whatever precision a test sets is undone
    after it. Without this a test that set ``mp.dps = 15`` lowered the references of the next
    module run in the same worker, which depends on how xdist shares files out."""
    if "mpmath" not in sys.modules:
        yield
        return
    import mpmath

    module = getattr(request.node, "module", None)          # None for doctests and notebook cells
    with mpmath.workdps(getattr(module, "MP_DPS", 15)):
        yield


# Hypothesis: reproducible examples in CI (same inputs every run), no per-example deadline.
from hypothesis import settings  # noqa: E402

settings.register_profile("vibkit", derandomize=True, deadline=None, print_blob=True)
settings.load_profile("vibkit")

# Fixture notebooks of the browser test are opened by JupyterLab, not executed by nbval.
collect_ignore_glob = ["browser/*"]
