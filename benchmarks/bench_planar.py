"""Planar MSTMM benchmark: the planar kind against the transverse one, and an L-frame against
the sparse frame FEM a user would write.

Run: ``.venv/bin/python benchmarks/bench_planar.py``.

Targets (CONTRIBUTING.md, "Performance"):

1. A planar chain costs at most 3x the transverse chain with the same members and modes
   (state of 6 against 4): 20 modes of a cantilever of 100 Beam elements, both kinds.
2. ``tm.modes`` finds the first 20 natural frequencies of an L-frame of 2 x 50 Beam elements
   (clamped base, vertical member 1 m, horizontal member 0.8 m, EI = 2, EA = 400,
   rhoA = 1.5) to 1e-10 relative with the Wittrick-Williams count verified, in less time than
   the eigen solve of a planar frame FEM (Hermite bending + linear axial, consistent mass,
   ``scipy.sparse.linalg.eigsh(K, 20, M, sigma=0)``) on the coarsest mesh that reaches 1e-6
   on mode 20 (its linear axial elements converge as h^2, the Hermite bending as h^4).

Reference frequencies: the exact dynamic stiffness of the two members in mpmath at 30 digits,
bracketed by its own Wittrick-Williams count (``tests/_planar_reference.py``).  Times are
the best of interleaved repeats (both methods see the same load); the load average is
printed beside every ratio.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from vibkit import mstmm as tm

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from _planar_reference import frame_frequencies_mp  # noqa: E402
from _timing import load_average, timed  # noqa: E402

N_MODES = 20
EI, EA, RHOA = 2.0, 400.0, 1.5
MEMBERS = ((np.pi / 2, 1.0), (0.0, 0.8))          # (angle, length): up, then to the right


def frame_fem(n_el: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Sparse planar frame FEM of the L-frame, ``n_el`` elements per member, base clamped."""
    nodes = [np.zeros(2)]
    for angle, length in MEMBERS:
        d = length / n_el * np.array([np.cos(angle), np.sin(angle)])
        nodes += [nodes[-1] + d * (i + 1) for i in range(n_el)]
    rows, cols, kv, mv = [], [], [], []
    for e in range(len(nodes) - 1):
        dx, dy = nodes[e + 1] - nodes[e]
        h = float(np.hypot(dx, dy))
        c, s = dx / h, dy / h
        k = np.zeros((6, 6))
        m = np.zeros((6, 6))
        ax = [0, 3]
        bd = [1, 2, 4, 5]
        k[np.ix_(ax, ax)] = EA / h * np.array([[1, -1], [-1, 1]])
        m[np.ix_(ax, ax)] = RHOA * h / 6 * np.array([[2, 1], [1, 2]])
        k[np.ix_(bd, bd)] = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                                  [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
        m[np.ix_(bd, bd)] = RHOA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                                       [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
        R = np.eye(6)
        for i in (0, 3):
            R[i:i + 2, i:i + 2] = [[c, s], [-s, c]]     # local = R global
        k, m = R.T @ k @ R, R.T @ m @ R
        idx = np.arange(3 * e, 3 * e + 6)
        rows.append(np.repeat(idx, 6))
        cols.append(np.tile(idx, 6))
        kv.append(k.ravel())
        mv.append(m.ravel())
    n = 3 * len(nodes)
    r, cc = np.concatenate(rows), np.concatenate(cols)
    K = sp.csr_matrix((np.concatenate(kv), (r, cc)), shape=(n, n))[3:, 3:]
    M = sp.csr_matrix((np.concatenate(mv), (r, cc)), shape=(n, n))[3:, 3:]
    return K.tocsc(), M.tocsc()


def fem_frequencies(K, M) -> np.ndarray:
    lam = spla.eigsh(K, N_MODES, M, sigma=0, which="LM", return_eigenvectors=False)
    return np.sqrt(np.sort(lam))


def main(repeats: int = 5) -> int:
    ok = True
    # 1. planar vs transverse, same members and modes
    n = 100
    trans = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0 / n)] * n)
    plan = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0 / n, EA=1e4)] * n, kind="planar")
    tm.modes(trans, n=N_MODES)
    tm.modes(plan, n=N_MODES)
    t_t = t_p = np.inf
    for _ in range(repeats):
        t_t = min(t_t, timed(lambda: tm.modes(trans, n=N_MODES))[0])
        t_p = min(t_p, timed(lambda: tm.modes(plan, n=N_MODES))[0])
    ratio = t_p / t_t
    print(f"1. {N_MODES} modes of a {n}-element cantilever: transverse {t_t * 1e3:.1f} ms, planar "
          f"{t_p * 1e3:.1f} ms; planar / transverse = {ratio:.2f} (target <= 3; {load_average()})")
    ok &= ratio <= 3.0

    # 2. L-frame of 2 x 50 members against the sparse frame FEM at 1e-6
    ref = np.array([float(x) for x in frame_frequencies_mp(
        [dict(EI=EI, EA=EA, rhoA=RHOA, L=length, angle=angle) for angle, length in MEMBERS],
        ("clamped", "free"), N_MODES, dps=30)])
    els = [tm.Beam(EI=EI, rhoA=RHOA, L=length / 50, EA=EA, angle=angle)
           for angle, length in MEMBERS for _ in range(50)]
    frame = tm.Chain(els, left="clamped", right="free", kind="planar")
    am = tm.modes(frame, n=N_MODES)
    err_m = float(np.max(np.abs(am.omega / ref - 1)))
    verified = (am.count_at_top == int(tm.count_below(frame, am.omega_top))
                and int(np.sum(am.omega < am.omega_top)) == N_MODES and "MISMATCH" not in am.verification)
    n_el = 4
    while True:
        K, M = frame_fem(n_el)
        errs = np.abs(fem_frequencies(K, M) / ref - 1)
        if errs[-1] <= 1e-6 or n_el > 20000:
            break
        n_el = int(np.ceil(n_el * 1.25))
    err_f, err_max = float(errs[-1]), float(errs.max())
    t_m = t_f = np.inf
    for _ in range(repeats):
        t_m = min(t_m, timed(lambda: tm.modes(frame, n=N_MODES))[0])
        t_f = min(t_f, timed(lambda: fem_frequencies(K, M))[0])
    print(f"2. L-frame 2 x 50 members, {N_MODES} modes: tm.modes {t_m * 1e3:.1f} ms, max relative "
          f"error {err_m:.1e} (target 1e-10), count verified: {verified}")
    print(f"   sparse frame FEM, {n_el} elements per member ({K.shape[0]} DOFs), eigsh sigma=0: "
          f"{t_f * 1e3:.1f} ms, relative error on mode {N_MODES} {err_f:.1e} (largest over the 20: "
          f"{err_max:.1e})")
    print(f"   FEM time / MSTMM time = {t_f / t_m:.2f} (target >= 1; {load_average()})")
    ok &= err_m <= 1e-10 and verified and t_m < t_f
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
