"""MSTMM response benchmark: statics, mode shapes and transient response of a 100-element
cantilever against the finite-element code a user would write by hand.

Run: ``.venv/bin/python benchmarks/bench_mstmm_response.py``.

The chain: a unit cantilever (``EI = rhoA = L = 1``) made of 100 equal ``Beam`` elements.

1. **Statics** (target, CONTRIBUTING.md "Performance"): ``tm.static_response`` under a tip
   force against a hand-written Hermite-beam FEM with the same 100 elements -- element
   stiffnesses added into ``K`` in a Python loop, the band taken out, ``solveh_banded``.
   Hermite elements are exact at the nodes under nodal loads, so equal element counts
   compare equal models; both are checked against ``v(x) = F x^2 (3L - x) / (6 EI)`` at every
   node.  Target: MSTMM time <= 3 x FEM time.  The chain-level structure (rigid motions,
   entry positions) is built on the first call per Chain; that first call is timed too
   (printed, no target), and a vectorised FEM assembly for comparison.
2. **Mode shapes**: ``tm.modes(chain, n=40)`` (frequencies) and then ``.vectors`` (all 40
   augmented eigenvectors), both times printed, with the vectors' orthogonality error.
3. **Transient**: ``tm.transient_response`` with 40 modes at 1000 times against a
   hand-written modal superposition: ``scipy.linalg.eigh(K, M, subset_by_index=[0, 39])`` on
   the consistent-mass Hermite FEM and the exact step response
   ``q_k = p_k / omega_k^2 (1 - cos omega_k t)``.  Accuracy of each: the tip deflection
   against the exact 40-mode superposition (mpmath roots of ``1 + cos x cosh x = 0``,
   ``phi_k(L)^2 = 4 / (rhoA L)``); the FEM mesh is the most accurate of those tried (a finer
   mesh is less accurate: the dense eigen solve rounds relative to the highest mode).
   Ratio printed (no target: the frequencies, timed in part 2, dominate it).

Times are the best of several repeats, interleaved so that both methods see the same
machine load; every ratio is from this one run, printed beside the load average.  Exit
status 1 (and ``FAIL``) when the statics target is missed.
"""

from __future__ import annotations

import sys

import numpy as np
import scipy.linalg
from mpmath import cos, cosh, findroot, mp, pi

from vibkit import mstmm as tm
from _timing import load_average, timed
from run_all import target

N_ELEMENTS = 100
EI = RHOA = L = 1.0
F = 1.0
STATIC_TARGET = 3.0
N_MODES = 40
N_TIMES = 1000
FEM_MESHES = (50, 100, 200)


def element_matrices(h: float) -> tuple[np.ndarray, np.ndarray]:
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    m = RHOA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    return k, m


# -- the FEM a user writes ------------------------------------------------------------------
def fem_static(ne: int) -> np.ndarray:
    """Nodal deflections of the cantilever under a tip force: element loop, band, Cholesky."""
    k, _ = element_matrices(L / ne)
    n = 2 * (ne + 1)
    K = np.zeros((n, n))
    for e in range(ne):
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += k
    K = K[2:, 2:]                                     # clamped root
    ab = np.zeros((4, n - 2))                         # upper band storage
    for d in range(4):
        ab[3 - d, d:] = np.diagonal(K, d)
    f = np.zeros(n - 2)
    f[-2] = F
    u = scipy.linalg.solveh_banded(ab, f)
    return np.concatenate([[0.0], u[0::2]])


def fem_static_vectorised(ne: int) -> np.ndarray:
    """The same with the band assembled by array operations (no Python loop)."""
    k, _ = element_matrices(L / ne)
    n = 2 * (ne + 1)
    ab = np.zeros((4, n))
    e2 = 2 * np.arange(ne)
    for i in range(4):
        for j in range(i, 4):
            np.add.at(ab[3 + i - j], e2 + j, k[i, j])
    f = np.zeros(n - 2)
    f[-2] = F
    u = scipy.linalg.solveh_banded(ab[:, 2:], f)
    return np.concatenate([[0.0], u[0::2]])


def fem_matrices(ne: int) -> tuple[np.ndarray, np.ndarray]:
    k, m = element_matrices(L / ne)
    n = 2 * (ne + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(ne):
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += k
        M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += m
    return K[2:, 2:], M[2:, 2:]


def fem_transient(ne: int, t: np.ndarray) -> np.ndarray:
    """Tip deflection by modal superposition of the lowest N_MODES FEM modes (step force)."""
    K, M = fem_matrices(ne)
    lam, V = scipy.linalg.eigh(K, M, subset_by_index=[0, N_MODES - 1])
    f = np.zeros(K.shape[0])
    f[-2] = F
    q = (V.T @ f / lam)[:, None] * (1 - np.cos(np.sqrt(lam)[:, None] * t[None, :]))
    return V[-2] @ q


# -- references ---------------------------------------------------------------------------
def exact_tip(t: np.ndarray) -> np.ndarray:
    """The exact N_MODES-mode superposition of the tip deflection under a step tip force."""
    mp.dps = 30
    out = np.zeros(t.size)
    for k in range(1, N_MODES + 1):
        beta = findroot(lambda x: cos(x) + 1 / cosh(x), (k - 0.5) * pi) / L
        w = beta**2 * mp.sqrt(EI / RHOA)
        amp = 4 * F / (RHOA * L * w**2)
        out += np.array([float(amp * (1 - mp.cos(w * mp.mpf(float(s))))) for s in t])
    return out


def rel_err(a, ref) -> float:
    return float(np.max(np.abs(np.asarray(a) - ref)) / np.max(np.abs(ref)))


def best(fns, repeats: int):
    """Best time of each function, interleaved; and each one's last result."""
    times = [np.inf] * len(fns)
    out = [None] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            dt, out[i] = timed(fn)
            times[i] = min(times[i], dt)
    return times, out


def main() -> int:
    elements = [tm.Beam(EI=EI, rhoA=RHOA, L=L / N_ELEMENTS)] * N_ELEMENTS
    chain = tm.Chain(elements)
    loads = [tm.PointLoad(at=N_ELEMENTS, F=F)]
    x = np.linspace(0.0, L, N_ELEMENTS + 1)
    v_exact = F * x**2 * (3 * L - x) / (6 * EI)

    # 1. statics ------------------------------------------------------------------------
    tm.static_response(chain, loads=loads)                  # warm-up (imports, chain structure)
    (t_m, t_cold, t_f, t_v), (s, s_cold, v_f, v_v) = best(
        [lambda: tm.static_response(chain, loads=loads),
         lambda: tm.static_response(tm.Chain(elements), loads=loads),
         lambda: fem_static(N_ELEMENTS), lambda: fem_static_vectorised(N_ELEMENTS)], 200)
    e_m, e_f, e_v = rel_err(s.Y, v_exact), rel_err(v_f, v_exact), rel_err(v_v, v_exact)
    ratio = t_m / t_f
    print(f"statics, {N_ELEMENTS}-element cantilever, tip force ({load_average()}):")
    print(f"  MSTMM static_response            {t_m * 1e3:7.3f} ms   nodal error {e_m:.1e}")
    print(f"  FEM (element loop, solveh_banded) {t_f * 1e3:7.3f} ms   nodal error {e_f:.1e}")
    print(f"  ratio MSTMM / FEM {ratio:.2f} (target <= {STATIC_TARGET:g}), {load_average()}")
    print(f"  first call on a new Chain {t_cold * 1e3:.3f} ms (chain structure built once per "
          f"Chain): {t_cold / t_f:.2f} x the FEM; vectorised FEM assembly {t_v * 1e3:.3f} ms "
          f"(error {e_v:.1e}): MSTMM {t_m / t_v:.2f} x it")
    ok = target("MSTMM static_response / hand-written banded FEM solve (100 elements)",
                ratio <= STATIC_TARGET and e_m <= 1e-13,
                f"{ratio:.2f} (<= {STATIC_TARGET:g}), nodal error {e_m:.1e} vs FEM {e_f:.1e}, "
                f"{load_average()}")

    # 2. mode shapes --------------------------------------------------------------------
    tm.modes(chain, n=N_MODES).vectors                     # warm-up
    t_w = t_vec = np.inf
    for _ in range(5):
        dt, am = timed(lambda: tm.modes(chain, n=N_MODES))
        t_w = min(t_w, dt)
        dt, _ = timed(lambda: am.vectors)
        t_vec = min(t_vec, dt)
    orth = am.orthogonality().error
    print(f"\nmode shapes, {N_MODES} modes ({load_average()}):")
    print(f"  tm.modes (frequencies)  {t_w * 1e3:7.1f} ms")
    print(f"  .vectors (all {N_MODES})       {t_vec * 1e3:7.1f} ms   orthogonality error {orth:.1e}")
    print(f"  vectors / frequencies {t_vec / t_w:.2f}, {load_average()}")

    # 3. transient ----------------------------------------------------------------------
    t = np.linspace(0.0, 1.0, N_TIMES)
    u_ref = exact_tip(t)
    errs = {ne: rel_err(fem_transient(ne, t), u_ref) for ne in FEM_MESHES}
    ne = min(errs, key=errs.get)
    tm.transient_response(chain, t, loads=loads, n_modes=N_MODES)       # warm-up
    (t_tm, t_tf), (r, u_f) = best([lambda: tm.transient_response(chain, t, loads=loads, n_modes=N_MODES),
                                   lambda: fem_transient(ne, t)], 5)
    e_tm, e_tf = rel_err(r.Y[-1], u_ref), rel_err(u_f, u_ref)
    print(f"\ntransient, {N_MODES} modes x {N_TIMES} times, tip step force ({load_average()}):")
    print(f"  MSTMM transient_response              {t_tm * 1e3:7.1f} ms   tip error {e_tm:.1e}")
    print(f"  FEM eigh + modal superposition ({ne} el.) {t_tf * 1e3:7.1f} ms   tip error {e_tf:.1e} "
          f"(errors of the meshes tried: " + ", ".join(f"{k}: {v:.1e}" for k, v in errs.items()) + ")")
    print(f"  ratio MSTMM / FEM {t_tm / t_tf:.2f} at {e_tm / e_tf:.1e} times the FEM's error, "
          f"{load_average()}")
    if not ok:
        print("FAIL: the statics target is missed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
