"""MSTMM benchmark: ``tm.modes`` against the sparse FEM a user who knows scipy would write.

Run: ``.venv/bin/python benchmarks/bench_mstmm.py``.

Baseline (``benchmarks/_sparse_fem.py``): Euler-Bernoulli Hermite elements, consistent mass,
assembled in ``scipy.sparse`` (csc), the k lowest modes by ``eigsh(K, k, M, sigma=0)``, on the
coarsest mesh whose frequency k is within 1e-6 relative (searched in the setup: element count
doubled until mode k passes, then bisected to the coarsest integer).  Mode k is the criterion
because it carries the discretisation error (~(k h)^4); the lowest modes carry the rounding of
the assembled matrices instead, ~eps ||K|| / (omega_1^2 ||M||), growing as ~n^4.7: on a
cantilever mode 1 is already 1e-6 off at 800 elements and 3.3e-6 at 1600 (the Rayleigh
quotient of the eigsh vector too), so no mesh brings all of 100 modes within 1e-6.  The
largest error over the k modes is printed beside the error of mode k.  The FEM time is the ``eigsh`` call alone (matrices assembled beforehand; the assembly time is
printed beside it): the stricter baseline.

Targets (CONTRIBUTING.md, "Performance"): FEM time / ``tm.modes`` time >= 1, every MSTMM
frequency within 1e-12 relative of its reference, the count verified.

1. Cantilever, EI = rhoA = L = 1, k = 20 and k = 100: ``tm.Chain([tm.Beam(1, 1, 1)])`` (one
   member) and a chain of 100 Beams of length 0.01.  Reference: the roots of
   ``1 + cos x cosh x = 0`` (mpmath, 40 digits).
2. A 100-element clamped-free mixed chain, 20 modes: elements i = 0..99 are Beam(EI=1,
   rhoA=1, L=0.04) for i % 4 in (0, 2), LumpedMass(m=0.01, J=1e-5) for i % 4 == 1 and
   RotationalSpring(k=50) for i % 4 == 3.  Reference: the clamped-free frequency equation
   ``det U[2:, 2:] = 0`` of the transfer matrices written out in mpmath (50 digits: the
   hyperbolic terms reach ~1e23 at mode 20 and cancel), each root found in a bracket taken
   from the FEM with 2 elements per beam (an upper bound, within 5e-5), its sign change
   checked.  That this reference encodes the same physics as the FEM is checked by the FEM
   converging to it at the h^4 rate of Hermite elements (printed); its agreement with the
   Richardson extrapolation of the two finest FEM meshes is printed too.

Verification of the count (both cases): ``count_at_top == count_below(omega_top)``, exactly k
modes below ``omega_top``, no MISMATCH in ``verification``, and ``count_below`` at the midpoints
between consecutive frequencies (and at half the first) equal to 0, 1, ..., k-1.

The BLAS thread setting is printed: ARPACK's dense reorthogonalisation in ``eigsh`` is what
suffers from load with several threads (100 modes at 1605 elements under load 7: 0.49 s with
``OPENBLAS_NUM_THREADS=1``, 2.5-4.9 s with the default 2 threads); run it both ways.

Times are the best of ``REPEATS`` interleaved repeats (every method sees the same load), each
after one warm-up call and a ``gc.collect()``; the load average is printed beside every ratio.
``tm.modes`` keeps the frequency-independent setup of a chain (``Chain.setup_cache``), as the
FEM baseline keeps its assembled matrices: the target compares repeat calls; the first call
on a chain (cache cleared, setup included) is printed beside, for information.
Exit status 1 (FAIL) if any ratio < 1 or any accuracy or verification check fails.
"""

from __future__ import annotations

import gc
import os

import numpy as np
import scipy.sparse.linalg as spla
from mpmath import mp
import mpmath

from vibkit import mstmm as tm
from _sparse_fem import chain_fem, fem_frequencies
from _timing import load_average, timed
from run_all import target

REPEATS = 5
FEM_RTOL = 1e-6          # the FEM mesh: the coarsest with frequency k this close
MSTMM_RTOL = 1e-12       # target accuracy of every tm.modes frequency
#: Hermite elements: frequency error ~ h^4; the observed rate on mode k between meshes q and 2q
#: must lie in this window for the FEM sequence to confirm the reference.
RATE_WINDOW = (3.5, 4.5)


# -- references -------------------------------------------------------------------------
def cantilever_reference(k: int) -> np.ndarray:
    """omega_j = x_j^2 (EI = rhoA = L = 1), x_j the roots of 1 + cos x cosh x = 0."""
    mp.dps = 40
    xs = [mp.findroot(lambda x: mp.cos(x) + 1 / mp.cosh(x), (j - 0.5) * mp.pi) for j in range(1, k + 1)]
    return np.array([float(x**2) for x in xs])


def _transfer_mp(el, w):
    """Transfer matrix of one element, state [Y, Theta, M, Q] (vibkit/mstmm/elements.py)."""
    U = mp.eye(4)
    if isinstance(el, tm.Beam):
        EI = mp.mpf(el.EI)
        b = mp.root(mp.mpf(el.rhoA) * w * w / EI, 4)
        lam = b * mp.mpf(el.L)
        ch, c, sh, s = mp.cosh(lam), mp.cos(lam), mp.sinh(lam), mp.sin(lam)
        S, T, Uu, V = (ch + c) / 2, (sh + s) / 2, (ch - c) / 2, (sh - s) / 2
        return mp.matrix([[S, T / b, Uu / (EI * b**2), V / (EI * b**3)],
                          [b * V, S, T / (EI * b), Uu / (EI * b**2)],
                          [EI * b**2 * Uu, EI * b * V, S, T / b],
                          [EI * b**3 * T, EI * b**2 * Uu, b * V, S]])
    if isinstance(el, tm.LumpedMass):        # Q_O = Q_I + m w^2 Y, M_O = M_I - J w^2 Theta
        U[3, 0] = mp.mpf(el.m) * w * w
        U[2, 1] = -mp.mpf(el.J) * w * w
        return U
    if isinstance(el, tm.RotationalSpring):  # Theta_O = Theta_I + M / k
        U[1, 2] = 1 / mp.mpf(el.k)
        return U
    raise TypeError(type(el).__name__)


def chain_reference(unit, repeats: int, brackets) -> np.ndarray:
    """Roots of det U[2:, 2:] (clamped-free) of the chain ``unit * repeats``, one in each
    bracket (lo, hi), mpmath at 50 digits (unit matrix raised to ``repeats`` by squaring)."""
    mp.dps = 50

    def f(w):
        P = mp.eye(4)
        for el in unit:
            P = _transfer_mp(el, w) * P
        R, n = mp.eye(4), repeats
        while n:
            if n & 1:
                R = P * R
            P, n = P * P, n >> 1
        return R[2, 2] * R[3, 3] - R[2, 3] * R[3, 2]

    roots = []
    for lo, hi in brackets:
        a, b = mp.mpf(lo), mp.mpf(hi)
        if mp.sign(f(a)) == mp.sign(f(b)):
            raise AssertionError(f"reference: no sign change in [{lo}, {hi}]")
        roots.append(mp.findroot(f, (a, b), solver="anderson"))
    return np.array([float(r) for r in roots])


# -- checks -----------------------------------------------------------------------------
def verified(chain, am, k: int) -> tuple[bool, str]:
    w = am.omega
    mids = np.concatenate(([w[0] / 2], (w[:-1] + w[1:]) / 2))
    counts = np.asarray(tm.count_below(chain, mids))
    ok = (len(w) == k and am.count_at_top == int(tm.count_below(chain, am.omega_top))
          and int(np.sum(w < am.omega_top)) == k and "MISMATCH" not in am.verification
          and np.array_equal(counts, np.arange(k)))
    return bool(ok), f"midpoint counts 0..{k - 1} {'ok' if np.array_equal(counts, np.arange(k)) else counts}"


def rel(a, b) -> np.ndarray:
    return np.abs(np.asarray(a) / np.asarray(b) - 1)


def mode_error(K, M, w_ref: float) -> float:
    """Relative error of the FEM frequency nearest ``w_ref`` (shift-invert about ``w_ref^2``:
    one factorisation, cheap; FEM errors ~1e-6 are far below the mode spacing)."""
    lam = spla.eigsh(K, 1, M, sigma=w_ref**2, which="LM", return_eigenvectors=False)
    return abs(np.sqrt(lam[0]) / w_ref - 1)


def coarsest_mesh(build, w_k: float, start: int) -> int:
    """Smallest mesh parameter n whose FEM frequency k is within FEM_RTOL of ``w_k``
    (doubling, then bisection; the discretisation error of mode k falls as n^-4)."""
    def good(n):
        return mode_error(*build(n), w_k) <= FEM_RTOL
    lo, hi = 0, start
    while not good(hi):
        if hi > 1 << 15:
            raise AssertionError("FEM mesh search: no mesh up to 32768 reaches FEM_RTOL")
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if good(mid) else (mid, hi)
    return hi


def first_call(chain, k: int):
    """``tm.modes(chain, n=k)`` as a first call on the chain: its setup cache
    (``Chain.setup_cache``: numbering, the count's dynamic stiffness, the shooting layout) cleared."""
    def run():
        chain.setup_cache().clear()
        return tm.modes(chain, n=k)
    return run


def best_times(fns: dict) -> dict:
    """Best of REPEATS interleaved repeats of each callable (after one warm-up call each)."""
    for fn in fns.values():
        fn()
    best = dict.fromkeys(fns, np.inf)
    for _ in range(REPEATS):
        for name, fn in fns.items():
            gc.collect()
            best[name] = min(best[name], timed(fn)[0])
    return best


# -- cases ------------------------------------------------------------------------------
def cantilever(k: int) -> bool:
    ref = cantilever_reference(k)
    chains = {"one Beam member": tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]),
              "100 Beams of 0.01": tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100)}
    def build(n):
        return chain_fem([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], n)
    n_el = coarsest_mesh(build, ref[-1], start=k)
    K, M = build(n_el)
    t_asm = min(timed(lambda: build(n_el))[0] for _ in range(3))
    fns = {name: (lambda c=c: tm.modes(c, n=k)) for name, c in chains.items()}
    fns.update({f"{name}, first call": first_call(c, k) for name, c in chains.items()})
    fns["FEM"] = lambda: fem_frequencies(K, M, k)
    t = best_times(fns)
    err_f = rel(fem_frequencies(K, M, k), ref)
    print(f"\n1. cantilever, {k} modes (reference: roots of 1 + cos x cosh x, mpmath 40 digits)")
    print(f"   sparse FEM: coarsest mesh at {FEM_RTOL:g}: {n_el} elements ({K.shape[0]} DOFs); eigsh "
          f"{t['FEM'] * 1e3:.1f} ms (assembly {t_asm * 1e3:.1f} ms more); relative error on mode {k} "
          f"{err_f[-1]:.2e} (largest over the {k}: {err_f.max():.2e}, mode {err_f.argmax() + 1})")
    ok = True
    for name, chain in chains.items():
        am = tm.modes(chain, n=k)
        err = rel(am.omega, ref).max()
        ver, how = verified(chain, am, k)
        ratio = t["FEM"] / t[name]
        print(f"   tm.modes, {name}: {t[name] * 1e3:.1f} ms (first call on the chain, setup "
              f"included: {t[name + ', first call'] * 1e3:.1f} ms); max relative error {err:.2e} "
              f"(target {MSTMM_RTOL:g}); count verified: {ver} ({how}; {am.verification})")
        print(f"   FEM time / MSTMM time = {ratio:.2f} (target >= 1; {load_average()})")
        ok &= target(f"tm.modes {k} cantilever modes, {name}, vs sparse FEM", ratio >= 1,
                     f"FEM/MSTMM time {ratio:.2f} (>= 1), {load_average()}")
        ok &= target(f"tm.modes {k} cantilever modes, {name}, accuracy and count",
                     err <= MSTMM_RTOL and ver, f"max rel error {err:.1e} (<= {MSTMM_RTOL:g}), "
                     f"count verified {ver}")
    return ok


def mixed_elements() -> list:
    beam = tm.Beam(EI=1.0, rhoA=1.0, L=0.04)
    mass = tm.LumpedMass(m=0.01, J=1e-5)
    hinge = tm.RotationalSpring(k=50.0)
    return [beam if i % 4 in (0, 2) else mass if i % 4 == 1 else hinge for i in range(100)]


def mixed(k: int = 20) -> bool:
    els = mixed_elements()
    chain = tm.Chain(els)                   # clamped-free
    w_q2 = fem_frequencies(*chain_fem(els, 2), k)
    ref = chain_reference(els[:4], 25, [(w * (1 - 1e-4), w * (1 + 1e-9)) for w in w_q2])
    q = coarsest_mesh(lambda n: chain_fem(els, n), ref[-1], start=1)
    K, M = chain_fem(els, q)
    t_asm = min(timed(lambda: chain_fem(els, q))[0] for _ in range(3))
    t = best_times({"MSTMM": lambda: tm.modes(chain, n=k), "first": first_call(chain, k),
                    "FEM": lambda: fem_frequencies(K, M, k)})
    am = tm.modes(chain, n=k)
    err_m = rel(am.omega, ref).max()
    ver, how = verified(chain, am, k)
    # convergence study: meshes q, 2q, 4q (FEM frequencies are upper bounds, error ~ h^4)
    ws = {n: fem_frequencies(*chain_fem(els, n), k) for n in (q, 2 * q, 4 * q)}
    e_ref = {n: rel(w, ref)[-1] for n, w in ws.items()}
    e_mst = {n: rel(w, am.omega)[-1] for n, w in ws.items()}
    rates_ref = [np.log2(e_ref[n] / e_ref[2 * n]) for n in (q, 2 * q)]
    rates_mst = [np.log2(e_mst[n] / e_mst[2 * n]) for n in (q, 2 * q)]
    richardson = ws[4 * q] + (ws[4 * q] - ws[2 * q]) / 15
    agree_r = rel(am.omega, richardson).max()
    low = min(float(np.min(w / ref - 1)) for w in ws.values())     # upper bounds: ~0 or above
    err_f = rel(ws[q], ref)
    ratio = t["FEM"] / t["MSTMM"]
    rate_ok = all(RATE_WINDOW[0] <= r <= RATE_WINDOW[1] for r in rates_ref + rates_mst)
    print(f"\n2. mixed chain of 100 elements (50 Beams, 25 LumpedMass, 25 RotationalSpring), "
          f"clamped-free, {k} modes")
    print(f"   sparse FEM: coarsest mesh at {FEM_RTOL:g}: {q} elements per beam ({K.shape[0]} DOFs); "
          f"eigsh {t['FEM'] * 1e3:.1f} ms (assembly {t_asm * 1e3:.1f} ms more); relative error on "
          f"mode {k} {err_f[-1]:.2e} (largest over the {k}: {err_f.max():.2e}, mode {err_f.argmax() + 1})")
    print(f"   FEM convergence on mode {k}, meshes q = {q}, {2 * q}, {4 * q}: error vs mpmath "
          f"{e_ref[q]:.2e}, {e_ref[2 * q]:.2e}, {e_ref[4 * q]:.2e} (observed rates "
          f"{rates_ref[0]:.2f}, {rates_ref[1]:.2f}); vs tm.modes: rates {rates_mst[0]:.2f}, "
          f"{rates_mst[1]:.2f} (Hermite: 4); smallest signed FEM error (upper bounds: >= -rounding) "
          f"{low:.1e}")
    print(f"   tm.modes: {t['MSTMM'] * 1e3:.1f} ms (first call on the chain, setup included: "
          f"{t['first'] * 1e3:.1f} ms); max relative error vs mpmath {err_m:.2e} (target "
          f"{MSTMM_RTOL:g}); vs Richardson FEM ({2 * q}, {4 * q}) {agree_r:.2e}; count verified: "
          f"{ver} ({how}; {am.verification})")
    print(f"   FEM time / MSTMM time = {ratio:.2f} (target >= 1; {load_average()})")
    ok = target(f"tm.modes {k} modes of the mixed chain vs sparse FEM", ratio >= 1,
                f"FEM/MSTMM time {ratio:.2f} (>= 1), {load_average()}")
    # the Richardson value is limited by the FEM's own rounding (grows ~q^2 on mode 1, ~1e-9
    # at the finest mesh): it must confirm tm.modes 100x better than the FEM mesh it times
    ok &= target(f"tm.modes {k} modes of the mixed chain, accuracy and count",
                 err_m <= MSTMM_RTOL and ver and rate_ok and agree_r <= FEM_RTOL / 100,
                 f"max rel error {err_m:.1e} (<= {MSTMM_RTOL:g}), count verified {ver}, FEM rates "
                 f"{min(rates_ref + rates_mst):.2f}..{max(rates_ref + rates_mst):.2f} (in {RATE_WINDOW}), "
                 f"Richardson agreement {agree_r:.1e} (<= {FEM_RTOL / 100:g})")
    return ok


def main() -> int:
    print(f"bench_mstmm: best of {REPEATS} interleaved repeats; OPENBLAS_NUM_THREADS="
          f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}; {load_average()}")
    results = {"cantilever, 20 modes": cantilever(20), "cantilever, 100 modes": cantilever(100),
               "mixed chain, 20 modes": mixed(20)}
    print()
    for name, passed in results.items():
        print(f"{name}: {'PASS' if passed else 'FAIL'}")
    ok = all(results.values())
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
