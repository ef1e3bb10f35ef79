"""MSTMM benchmark: first 20 modes of a 100-element cantilever chain vs an 800-DOF beam FEM.

Run: ``.venv/bin/python benchmarks/bench_mstmm.py``.

Target (CONTRIBUTING.md, "Performance"): ``vibkit.mstmm.modes`` finds the first 20 natural frequencies of a
cantilever made of 100 Beam elements to 1e-10 relative, with the Wittrick-Williams count
verified, in less time than the eigen solve of an 800-DOF Hermite-beam finite-element model
of the same beam (``scipy.linalg.eigh(K, M)``), which is accurate to only ~3e-4 on mode 20.

Reference frequencies: the roots of ``1 + cos x cosh x = 0`` computed with mpmath at 40 digits.
Times are the best of several repeats, interleaved so that both methods see the same machine
load; the ratio is taken from this single run.  The FEM is also timed with
``subset_by_index=[0, 19]`` (only the 20 wanted eigenpairs) and reported for comparison.
"""

from __future__ import annotations


import numpy as np
import scipy.linalg
from mpmath import cos, cosh, findroot, mp, pi

from vibkit import mstmm as tm
from _timing import timed

N_MODES = 20
N_ELEMENTS = 100
FEM_ELEMENTS = 400          # 2 DOFs per node, clamped root: 800 DOFs
EI = RHOA = L = 1.0


def reference() -> np.ndarray:
    mp.dps = 40
    lam = [findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi) for k in range(1, N_MODES + 1)]
    return np.array([float(x) for x in lam]) ** 2 * np.sqrt(EI / (RHOA * L**4))


def hermite_cantilever(ne: int) -> tuple[np.ndarray, np.ndarray]:
    """Consistent-mass Euler-Bernoulli FEM of a cantilever, DOFs [Y, Theta] per free node."""
    h = L / ne
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    m = RHOA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    n = 2 * (ne + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(ne):
        s = slice(2 * e, 2 * e + 4)
        K[s, s] += k
        M[s, s] += m
    return K[2:, 2:], M[2:, 2:]


def main(repeats: int = 7) -> int:
    ref = reference()
    chain = tm.Chain([tm.Beam(EI=EI, rhoA=RHOA, L=L / N_ELEMENTS)] * N_ELEMENTS)
    K, M = hermite_cantilever(FEM_ELEMENTS)
    tm.modes(chain, n=N_MODES)                              # warm-up (imports, caches)
    t_m = t_f = t_s = np.inf
    for _ in range(repeats):                                # interleaved repeats
        dt, am = timed(lambda: tm.modes(chain, n=N_MODES))
        t_m = min(t_m, dt)
        dt, lam = timed(lambda: scipy.linalg.eigh(K, M, eigvals_only=False))
        t_f = min(t_f, dt)
        dt, _ = timed(lambda: scipy.linalg.eigh(K, M, subset_by_index=[0, N_MODES - 1]))
        t_s = min(t_s, dt)
    err_m = np.abs(am.omega / ref - 1)
    w_f = np.sqrt(lam[0][:N_MODES])
    err_f = np.abs(w_f / ref - 1)
    verified = (am.count_at_top == int(tm.count_below(chain, am.omega_top))
                and int(np.sum(am.omega < am.omega_top)) == N_MODES
                and "MISMATCH" not in am.verification)
    print(f"MSTMM modes(): {N_MODES} modes of a {N_ELEMENTS}-element cantilever in "
          f"{t_m * 1e3:.1f} ms; max relative error {err_m.max():.2e} (target 1e-10); "
          f"count verified: {verified} ({am.verification})")
    print(f"FEM {K.shape[0]}-DOF Hermite beam, scipy.linalg.eigh(K, M): {t_f * 1e3:.1f} ms; "
          f"relative error on mode {N_MODES}: {err_f[-1]:.2e} (max {err_f.max():.2e})")
    print(f"FEM eigh with subset_by_index=[0, {N_MODES - 1}]: {t_s * 1e3:.1f} ms")
    print(f"ratio MSTMM / FEM full eigh: {t_m / t_f:.2f}; MSTMM / FEM subset eigh: {t_m / t_s:.2f} "
          f"(best of {repeats}, same run)")
    ok = err_m.max() < 1e-10 and verified and t_m < t_f
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
