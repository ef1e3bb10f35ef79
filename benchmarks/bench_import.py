"""``import vibkit``: what it costs on top of what it needs (numpy), and what it loads.

Run: ``.venv/bin/python benchmarks/bench_import.py``.

Measured in fresh interpreters, interleaved, best of ``REPEATS`` each (so that every command
sees the same machine load):

* the whole process ``python -c "import vibkit"``, beside the baselines
  ``python -c "import numpy"`` (the one package vibkit needs at import: scipy, sympy,
  matplotlib and ipywidgets load inside the functions that use them) and ``python -c pass``;
* in-process, ``import vibkit`` after ``import numpy``: the cost of vibkit's own modules;
* the heavy packages present in ``sys.modules`` after ``import vibkit``;
* vibkit's costliest modules (self time) from one ``python -X importtime`` run.

Bytecode: a user's interpreter keeps compiled modules in ``__pycache__`` after the first
import, so the timed interpreters cache theirs too, in a temporary ``PYTHONPYCACHEPREFIX``
(nothing is written into the repository), warmed by one untimed run, also when the calling
environment sets ``PYTHONDONTWRITEBYTECODE``.  The import with every module compiled from
source (no cache at all) is printed for information.

Targets (CONTRIBUTING.md, "Performance"):

1. vibkit's own modules: ``import vibkit`` after ``import numpy`` under ``OWN_MS`` (50 ms,
   half of the 100 ms at which a delay becomes noticeable; measured 10-20 ms);
2. no heavy package loaded (``HEAVY``);
3. the whole ``python -c "import vibkit"`` under ``WHOLE_S`` (0.5 s), the ceiling a user
   would notice; most of it is the interpreter and numpy (printed beside it: numpy alone
   takes 0.19-0.26 s on this 2-core machine under load 2-4; ``import scipy.linalg`` alone
   would add 0.3-0.4 s).

Exit status 1 (and FAIL) if a target is missed.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

from _timing import load_average
from run_all import target

REPEATS = 9
OWN_MS = 50.0
WHOLE_S = 0.5
HEAVY = ("scipy", "sympy", "mpmath", "matplotlib", "ipywidgets", "IPython", "PIL", "pandas")

_OWN = ("import numpy, time\nt = time.perf_counter()\nimport vibkit\n"
        "print(time.perf_counter() - t)")
_LOADED = ("import sys, vibkit\nprint(' '.join(m for m in %r if m in sys.modules))" % (HEAVY,))


def _env(cache: str | None) -> dict:
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env.pop("PYTHONPYCACHEPREFIX", None)
    if cache is None:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        env["PYTHONPYCACHEPREFIX"] = tempfile.mkdtemp(prefix="vibkit-nocache-")   # empty, never written
    else:
        env["PYTHONPYCACHEPREFIX"] = cache
    return env


def _whole(code: str, env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], env=env, check=True)
    return time.perf_counter() - t0


def _stdout(code: str, env: dict, *flags: str) -> str:
    return subprocess.run([sys.executable, *flags, "-c", code], env=env, check=True,
                          capture_output=True, text=True)


def _costliest(env: dict, k: int = 5) -> str:
    """vibkit's ``k`` costliest modules by self time, from ``-X importtime`` (after numpy)."""
    err = _stdout("import numpy; import vibkit", env, "-X", "importtime").stderr
    rows = []
    for line in err.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[2].strip().startswith("vibkit"):
            rows.append((int(parts[0].split(":")[1]), parts[2].strip()))
    rows.sort(reverse=True)
    return ", ".join(f"{name} {us / 1e3:.1f} ms" for us, name in rows[:k])


def measure() -> dict:
    with tempfile.TemporaryDirectory(prefix="vibkit-pycache-") as cache:
        env, cold = _env(cache), _env(None)
        _stdout(_OWN, env)                               # compile once, as a user's first import
        best = {k: float("inf") for k in ("pass", "numpy", "vibkit", "own", "own_uncached")}
        for _ in range(REPEATS):
            best["pass"] = min(best["pass"], _whole("pass", env))
            best["numpy"] = min(best["numpy"], _whole("import numpy", env))
            best["vibkit"] = min(best["vibkit"], _whole("import vibkit", env))
            best["own"] = min(best["own"], float(_stdout(_OWN, env).stdout))
            best["own_uncached"] = min(best["own_uncached"], float(_stdout(_OWN, cold).stdout))
        best["loaded"] = _stdout(_LOADED, env).stdout.split()
        best["costliest"] = _costliest(env)
    return best


def main() -> int:
    m = measure()
    load = load_average()
    print(f"whole process, best of {REPEATS}: python -c pass {m['pass'] * 1e3:.0f} ms, "
          f"import numpy {m['numpy'] * 1e3:.0f} ms, import vibkit {m['vibkit'] * 1e3:.0f} ms "
          f"(vibkit - numpy = {(m['vibkit'] - m['numpy']) * 1e3:.0f} ms; {load})")
    print(f"in-process after numpy: import vibkit {m['own'] * 1e3:.1f} ms with bytecode cached, "
          f"{m['own_uncached'] * 1e3:.1f} ms compiling every module (no cache, for information)")
    print(f"vibkit's costliest modules (self time, one -X importtime run): {m['costliest']}")
    ok = [
        target("import vibkit: own modules", m["own"] * 1e3 < OWN_MS,
               f"{m['own'] * 1e3:.1f} ms after numpy (target < {OWN_MS:.0f} ms; {load})"),
        target("import vibkit: heavy packages", not m["loaded"],
               f"loaded {' '.join(m['loaded']) or 'none'} of {' '.join(HEAVY)} (target none)"),
        target("import vibkit: whole process", m["vibkit"] < WHOLE_S,
               f"{m['vibkit']:.3f} s, numpy alone {m['numpy']:.3f} s "
               f"(target < {WHOLE_S} s; {load})"),
    ]
    print("PASS" if all(ok) else "FAIL")
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main())
