"""Classic eigen solves: ``vk.modes`` against the solvers a user would call by hand.

Run: ``.venv/bin/python benchmarks/bench_classic.py``.  Every ratio compares times measured in
this run (repeats interleaved, best of each), with the load average printed beside it,
because the machine is shared and multi-threaded BLAS suffers more from load than Python.

Cases and targets (CONTRIBUTING.md, "Performance"):

* a lumped chain of 1000 masses (diagonal M, tridiagonal K): ``vk.modes`` at least 3x faster
  than dense ``scipy.linalg.eigh(K, M)``; printed beside it ``eigh_tridiagonal`` of
  ``M^-1/2 K M^-1/2`` (the bare tridiagonal solver), frequencies only (``shapes=False``)
  against ``eigh(..., eigvals_only=True)``, and the lowest 20 (``n=20``) against
  ``eigh(..., subset_by_index=[0, 19])``;
* a cantilever of 400 Hermite elements (``vibkit.fem.beam``, 800 DOFs): ``vk.modes`` faster
  than dense ``eigh(K, M)``; printed beside it the lowest 20 (``n=20``) against sparse
  ``eigsh(K, 20, M, sigma=0)``, the solver a user of scipy writes for a FEM model.

Accuracies: for the chain, the relative residual ``max |K x - lam M x| / (lam_max |M x|)`` and
the M-orthogonality ``max |X^T M X - I|`` of each result; for the beam, the largest relative
error of the first 20 frequencies against the exact cantilever (roots of
``cos(bL) cosh(bL) = -1``; the mesh error of mode 20 is 4e-7 at 400 elements).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from _timing import load_average, timed
from run_all import target
from scipy.optimize import brentq
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import eigsh

import vibkit as vk
from vibkit import fem

CHAIN_TARGET = 3.0       # eigh / vk.modes on the chain
FEM_TARGET = 1.0         # eigh / vk.modes on the beam (faster: ratio above 1)


def _best(cases: dict, repeats: int) -> dict:
    """Best time and last result of every case, the cases interleaved in each repeat."""
    best = {name: (np.inf, None) for name in cases}
    for _ in range(repeats):
        for name, fn in cases.items():
            t, out = timed(fn)
            best[name] = (min(best[name][0], t), out)
    return best


def _chain_accuracy(K, M, lam, X) -> tuple[float, float]:
    MX = M @ X
    res = np.max(np.abs(K @ X - MX * lam)) / (np.max(lam) * np.max(np.abs(MX)))
    return float(res), float(np.max(np.abs(X.T @ MX - np.eye(X.shape[1]))))


def bench_chain(n: int = 1000, repeats: int = 7) -> dict:
    rng = np.random.default_rng(0)
    s = vk.chain(rng.uniform(1, 2, n), rng.uniform(1e3, 2e3, n))
    K, M = np.array(s.K), np.array(s.M)
    r = 1 / np.sqrt(np.diag(M))
    d, e = np.diag(K) * r * r, np.diag(K, 1) * r[:-1] * r[1:]
    cases = {
        "eigh": lambda: scipy.linalg.eigh(K, M),
        "modes": lambda: vk.modes(s),
        "eigh_tridiagonal": lambda: scipy.linalg.eigh_tridiagonal(d, e),
        "eigh values": lambda: scipy.linalg.eigh(K, M, eigvals_only=True),
        "modes shapes=False": lambda: vk.modes(s, shapes=False),
        "eigh subset 20": lambda: scipy.linalg.eigh(K, M, subset_by_index=[0, 19]),
        "modes n=20": lambda: vk.modes(s, n=20),
    }
    out = _best(cases, repeats)
    lam_e, X_e = out["eigh"][1]
    m = out["modes"][1]
    acc = {"eigh": _chain_accuracy(K, M, lam_e, X_e),
           "modes": _chain_accuracy(K, M, m.omega**2, m.shapes)}
    w_vals = np.sqrt(out["eigh values"][1])
    acc["values"] = float(np.max(np.abs(out["modes shapes=False"][1].omega - w_vals) / w_vals))
    w20 = np.sqrt(out["eigh subset 20"][1][0])
    acc["n=20"] = float(np.max(np.abs(out["modes n=20"][1].omega - w20) / w20))
    return {"n": n, "t": {k: v[0] for k, v in out.items()}, "acc": acc}


def _cantilever_exact(k: int) -> np.ndarray:
    f = lambda x: np.cos(x) * np.cosh(x) + 1           # noqa: E731
    return np.array([brentq(f, (j + 0.5) * np.pi - 0.5, (j + 0.5) * np.pi + 0.5) for j in range(k)]) ** 2


def bench_beam(n_el: int = 400, k: int = 20, repeats: int = 5) -> dict:
    s = fem.beam(1.0, 1.0, 1.0, n_el)
    K, M = np.array(s.K), np.array(s.M)
    Ks, Ms = csc_matrix(K), csc_matrix(M)
    v0 = np.ones(s.n)
    cases = {
        "eigh": lambda: scipy.linalg.eigh(K, M),
        "modes": lambda: vk.modes(s),
        "eigsh": lambda: eigsh(Ks, k, Ms, sigma=0, v0=v0),
        "modes n=20": lambda: vk.modes(s, n=k),
    }
    out = _best(cases, repeats)
    exact = _cantilever_exact(k)
    err = lambda w: float(np.max(np.abs(np.asarray(w)[:k] / exact - 1)))   # noqa: E731
    acc = {"eigh": err(np.sqrt(out["eigh"][1][0])), "modes": err(out["modes"][1].omega),
           "eigsh": err(np.sqrt(np.sort(out["eigsh"][1][0]))), "modes n=20": err(out["modes n=20"][1].omega)}
    return {"n_el": n_el, "k": k, "t": {k_: v[0] for k_, v in out.items()}, "acc": acc}


def main() -> int:
    ok = True
    c = bench_chain()
    t, a = c["t"], c["acc"]
    ratio = t["eigh"] / t["modes"]
    ok &= target(f"vk.modes / dense eigh(K, M), chain of {c['n']} masses", ratio >= CHAIN_TARGET,
                 f"eigh / modes {ratio:.2f} (>= {CHAIN_TARGET:g}), residual {a['modes'][0]:.1e} vs "
                 f"{a['eigh'][0]:.1e}, {load_average()}")
    print(f"chain of {c['n']} masses: vk.modes {t['modes'] * 1e3:.1f} ms (residual {a['modes'][0]:.1e}, "
          f"orthogonality {a['modes'][1]:.1e}); dense eigh(K, M) {t['eigh'] * 1e3:.1f} ms (residual "
          f"{a['eigh'][0]:.1e}, orthogonality {a['eigh'][1]:.1e}); eigh / modes = {ratio:.2f} "
          f"(target >= {CHAIN_TARGET}) [{load_average()}]")
    print(f"  eigh_tridiagonal(M^-1/2 K M^-1/2) {t['eigh_tridiagonal'] * 1e3:.1f} ms: "
          f"tridiagonal / modes = {t['eigh_tridiagonal'] / t['modes']:.2f}")
    print(f"  frequencies only: vk.modes(shapes=False) {t['modes shapes=False'] * 1e3:.1f} ms, "
          f"eigh(eigvals_only) {t['eigh values'] * 1e3:.1f} ms: ratio {t['eigh values'] / t['modes shapes=False']:.2f} "
          f"(omega equal to {a['values']:.1e})")
    print(f"  lowest 20: vk.modes(n=20) {t['modes n=20'] * 1e3:.1f} ms, eigh(subset_by_index) "
          f"{t['eigh subset 20'] * 1e3:.1f} ms: ratio {t['eigh subset 20'] / t['modes n=20']:.2f} "
          f"(omega equal to {a['n=20']:.1e}) [{load_average()}]")
    b = bench_beam()
    t, a = b["t"], b["acc"]
    ratio = t["eigh"] / t["modes"]
    ok &= target(f"vk.modes / dense eigh(K, M), cantilever of {b['n_el']} Hermite elements",
                 ratio > FEM_TARGET, f"eigh / modes {ratio:.2f} (> {FEM_TARGET:g}), first {b['k']} "
                 f"frequencies at {a['modes']:.1e} vs {a['eigh']:.1e}, {load_average()}")
    print(f"cantilever of {b['n_el']} Hermite elements ({2 * b['n_el']} DOFs): vk.modes {t['modes'] * 1e3:.0f} ms, "
          f"dense eigh(K, M) {t['eigh'] * 1e3:.0f} ms: eigh / modes = {ratio:.2f} (target > {FEM_TARGET}); "
          f"first {b['k']} frequencies vs exact: modes {a['modes']:.1e}, eigh {a['eigh']:.1e} [{load_average()}]")
    print(f"  lowest {b['k']}: vk.modes(n={b['k']}) {t['modes n=20'] * 1e3:.1f} ms at {a['modes n=20']:.1e}, "
          f"sparse eigsh(sigma=0) {t['eigsh'] * 1e3:.1f} ms at {a['eigsh']:.1e}: eigsh / modes = "
          f"{t['eigsh'] / t['modes n=20']:.2f} [{load_average()}]")
    print("PASS" if ok else "FAIL: a target is missed")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
