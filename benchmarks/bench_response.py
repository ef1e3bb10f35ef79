"""Response functions against what a user who knows numpy/scipy writes by hand.

Run: ``.venv/bin/python benchmarks/bench_response.py``.  Systems: a chain of n lumped masses
(m in [1, 2] kg, k in [1e3, 2e3] N/m, fixed at one end), n = 1000 and n = 100 (where Python
overhead dominates), Rayleigh damped (alpha = 0.01 1/s, beta = 1e-4 s: every mode under-damped) unless stated, and a
dense 1000-DOF system (random SPD M and K, C = 0.01 D Dᵀ) for the single-frequency solves.

Cases (the hand baseline in brackets, written plainly):

* ``frf(method="modal")``, 5 frequencies [``eigh(K, M)``, ``c = diag(Xᵀ C X)``, per
  frequency ``(X / (w2 - W² + i W c)) @ X.T``];
* ``harmonic_response`` and ``frf`` at one frequency [one linear solve:
  ``np.linalg.solve(K - W² M + i W C, F)``, ``np.linalg.inv(Z)``];
* a 500-frequency ``harmonic_response`` sweep, undamped and damped [the band of Z per
  frequency and ``scipy.linalg.solve_banded((1, 1), ...)``];
* ``free_response`` (1000 times) and ``forced_response`` (a step force at the last mass, 1000
  samples) [``eigh(K, M)``, modal coordinates, closed-form under-damped SDOF, ``X @ q`` and
  ``X @ qd``].

The steady-state solves analyse a system's structure once (band, Gershgorin bounds, the
damping test; kept while the system lives).  Sweeps and the modal cases are timed cold (the
analysis cleared before every call, so it is part of the time); a single-frequency call is
timed both cold ("first call", printed for information) and on a system already used
("repeat call", the target: what a loop over single frequencies pays per call).  Repeats
are interleaved and the best kept; each line prints both times, the largest difference of
the results relative to the baseline's largest entry, the ratio vibkit / hand and the load
average.  Target (CONTRIBUTING.md, "Performance"): every targeted ratio <= 1.5; the script
prints FAIL and exits 1 otherwise.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

import vibkit as vk
from _timing import load_average, timed
from run_all import target as run_all_target
from vibkit import _dynamic_stiffness

TARGET = 1.5


def chain(n: int, damped: bool = True) -> vk.System:
    rng = np.random.default_rng(0)
    s = vk.chain(rng.uniform(1.0, 2.0, n), rng.uniform(1e3, 2e3, n))
    return vk.rayleigh(s, 0.01, 1e-4) if damped else s


def dense(n: int) -> vk.System:
    rng = np.random.default_rng(1)
    A, B, D = (rng.standard_normal((n, n)) for _ in range(3))
    return vk.System(A @ A.T + n * np.eye(n), B @ B.T, 0.01 * D @ D.T)


def cold(fn):
    """fn after clearing the steady-state structure cache (a first call on a system)."""
    def run():
        _dynamic_stiffness._PENCILS.clear()
        return fn()
    return run


def compare(label: str, vib, hand, repeats: int, rows: list, target: bool = True) -> None:
    t_v = t_h = np.inf
    for _ in range(repeats):        # interleaved: both see the same machine load
        dt, a = timed(vib)
        t_v = min(t_v, dt)
        dt, b = timed(hand)
        t_h = min(t_h, dt)
    diff = float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))
    ratio = t_v / t_h
    if target:
        rows.append(ratio)
    goal = f"target <= {TARGET}" if target else "no target"
    print(f"{label}: vibkit {t_v * 1e3:.2f} ms, hand {t_h * 1e3:.2f} ms, max rel diff {diff:.1e}, "
          f"ratio {ratio:.2f} ({goal}), {load_average()}", flush=True)
    if target:
        run_all_target(label, ratio <= TARGET, f"vibkit / hand {ratio:.2f} (<= {TARGET}), {load_average()}")


# -- hand-written baselines ------------------------------------------------------------------
def hand_modal_frf(s, W):
    K, M, C = s.K, s.M, s.C
    w2, X = scipy.linalg.eigh(K, M)
    c = np.einsum("ir,ir->r", X, C @ X)
    H = np.empty((s.n, s.n, W.size), complex)
    for k, w in enumerate(W):
        H[:, :, k] = (X / (w2 - w * w + 1j * w * c)) @ X.T
    return H


def hand_sweep(s, F, W):
    def band(A):
        return np.array([np.r_[0.0, np.diag(A, 1)], np.diag(A), np.r_[np.diag(A, -1), 0.0]])

    Kb, Mb, Cb = band(s.K), band(s.M), band(s.C)
    X = np.empty((s.n, W.size), complex)
    for k, w in enumerate(W):
        Z = Kb - w * w * Mb + 1j * w * Cb if s.is_damped else Kb - w * w * Mb
        X[:, k] = scipy.linalg.solve_banded((1, 1), Z, F)
    return X


def hand_modal(s):
    w2, X = scipy.linalg.eigh(s.K, s.M)
    c = np.einsum("ir,ir->r", X, s.C @ X)
    a = 0.5 * c
    wd = np.sqrt(w2 - a * a)
    return w2, X, a, wd


def hand_free(s, t, x0, v0):
    w2, X, a, wd = hand_modal(s)
    q0, p0 = X.T @ (s.M @ x0), X.T @ (s.M @ v0)
    e = np.exp(-a[:, None] * t[None])
    cs, sn = np.cos(wd[:, None] * t[None]), np.sin(wd[:, None] * t[None])
    q = e * (q0[:, None] * cs + ((p0 + a * q0) / wd)[:, None] * sn)
    qd = e * (p0[:, None] * cs - ((w2 * q0 + a * p0) / wd)[:, None] * sn)
    return np.concatenate([X @ q, X @ qd])


def hand_step(s, t, F0):
    w2, X, a, wd = hand_modal(s)
    p = X.T @ F0
    e = np.exp(-a[:, None] * t[None])
    cs, sn = np.cos(wd[:, None] * t[None]), np.sin(wd[:, None] * t[None])
    q = (p / w2)[:, None] * (1 - e * (cs + (a / wd)[:, None] * sn))
    qd = (p / wd)[:, None] * e * sn
    return np.concatenate([X @ q, X @ qd])


def main() -> int:
    ratios: list = []
    for n in (1000, 100):
        heavy = 3 if n == 1000 else 15
        s, su = chain(n), chain(n, damped=False)
        F = np.zeros(n)
        F[-1] = 1.0
        W = np.linspace(1.0, 40.0, 5)
        compare(f"n={n} frf(method='modal'), 5 frequencies vs eigh + (X / den) @ X.T",
                cold(lambda: vk.frf(s, W, method="modal")), lambda: hand_modal_frf(s, W),
                heavy, ratios)
        for name, sys_ in (("chain", s), ("dense", dense(n))):
            Z = lambda w: sys_.K - w * w * sys_.M + 1j * w * sys_.C   # noqa: E731
            reps = heavy if n == 1000 else 50
            for call, run, ref in (("harmonic_response", lambda: vk.harmonic_response(sys_, F, 7.3),
                                    lambda: np.linalg.solve(Z(7.3), F)),
                                   ("frf", lambda: vk.frf(sys_, 7.3), lambda: np.linalg.inv(Z(7.3)))):
                base = "np.linalg.solve(Z, F)" if call == "harmonic_response" else "np.linalg.inv(Z)"
                compare(f"n={n} {name} {call}, 1 frequency, first call vs {base}", cold(run), ref,
                        reps, ratios, target=False)
                compare(f"n={n} {name} {call}, 1 frequency, repeat call vs {base}", run, ref, reps, ratios)
        Ws = np.linspace(0.5, 60.0, 500)
        for label, sys_ in (("damped", s), ("undamped", su)):
            compare(f"n={n} harmonic_response sweep, 500 frequencies, {label} vs solve_banded per frequency",
                    cold(lambda: vk.harmonic_response(sys_, F, Ws)), lambda: hand_sweep(sys_, F, Ws),
                    heavy, ratios)
        t = np.linspace(0.0, 1.0, 1000)
        rng = np.random.default_rng(2)
        x0, v0 = rng.standard_normal(n), rng.standard_normal(n)
        compare(f"n={n} free_response, 1000 times vs eigh + closed-form SDOF",
                lambda: np.concatenate([(r := vk.free_response(s, t, x0, v0)).x, r.v]),
                lambda: hand_free(s, t, x0, v0), heavy, ratios)
        Fs = np.zeros((n, t.size))
        Fs[-1] = 1.0
        compare(f"n={n} forced_response, step force, 1000 samples vs eigh + closed-form SDOF",
                lambda: np.concatenate([(r := vk.forced_response(s, t, Fs)).x, r.v]),
                lambda: hand_step(s, t, Fs[:, 0]), heavy, ratios)
    ok = max(ratios) <= TARGET
    print("PASS" if ok else f"FAIL: {sum(r > TARGET for r in ratios)} ratio(s) above {TARGET}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
