"""Classic-library benchmarks: ``vk.modes`` vs bare ``scipy.linalg.eigh`` and import time.

Run: ``.venv/bin/python benchmarks/bench_classic.py``.  Ratios are measured in the same run
(best of several repeats, interleaved) because the machine is noisy.

Targets (CONTRIBUTING.md, "Performance"): ``vk.modes`` on a 1000-DOF chain within 1.5x of ``eigh(K, M)``;
``python -c "import vibkit"`` under 0.3 s.
"""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import scipy.linalg

import vibkit as vk
from _timing import timed


def bench_modes(n: int = 1000, repeats: int = 7) -> dict:
    rng = np.random.default_rng(0)
    s = vk.chain(rng.uniform(1, 2, n), rng.uniform(1e3, 2e3, n))
    K, M = np.array(s.K), np.array(s.M)
    t_eigh, t_modes = np.inf, np.inf
    for _ in range(repeats):  # interleave so both see the same machine load
        t_eigh = min(t_eigh, timed(lambda: scipy.linalg.eigh(K, M))[0])
        t_modes = min(t_modes, timed(lambda: vk.modes(s))[0])
    return {"n": n, "eigh_s": t_eigh, "modes_s": t_modes, "ratio": t_modes / t_eigh}


def bench_import(repeats: int = 7) -> dict:
    code = "import time; t=time.perf_counter(); import vibkit; print(time.perf_counter()-t)"
    inner = min(float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                     check=True).stdout) for _ in range(repeats))
    base = min(float(subprocess.run([sys.executable, "-c", code.replace("vibkit", "numpy")],
                                    capture_output=True, text=True, check=True).stdout)
               for _ in range(repeats))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import vibkit"], check=True)
    whole = time.perf_counter() - t0
    lazy = subprocess.run([sys.executable, "-c",
                           "import sys, vibkit; print(sorted(m for m in ('scipy', 'sympy', "
                           "'matplotlib', 'ipywidgets') if m in sys.modules))"],
                          capture_output=True, text=True, check=True).stdout.strip()
    return {"import_vibkit_s": inner, "import_numpy_s": base, "python_c_import_s": whole,
            "heavy_modules_loaded": lazy}


def main() -> int:
    m = bench_modes()
    print(f"modes() on a {m['n']}-DOF chain: {m['modes_s'] * 1e3:.1f} ms; bare eigh(K, M): "
          f"{m['eigh_s'] * 1e3:.1f} ms; ratio {m['ratio']:.2f} (target <= 1.5)")
    i = bench_import()
    print(f"import vibkit: {i['import_vibkit_s'] * 1e3:.0f} ms in-process (numpy alone "
          f"{i['import_numpy_s'] * 1e3:.0f} ms); whole `python -c \"import vibkit\"`: "
          f"{i['python_c_import_s'] * 1e3:.0f} ms (target < 300 ms); heavy modules loaded: "
          f"{i['heavy_modules_loaded']}")
    ok = m["ratio"] <= 1.5 and i["python_c_import_s"] < 0.3
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
