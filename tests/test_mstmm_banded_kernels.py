"""The two banded kernels of the MSTMM root search, stacked over frequencies.

* ``inertia._band_ldl`` (the count's ``L D L^T``, no border): its pivots equal, bit for bit,
  those of the window form ``inertia._band_ldl_zero`` (the same arithmetic, one row at a
  time), and its negative pivots are the negative eigenvalues of the dense matrix (numpy
  ``eigvalsh``; matrices with an eigenvalue within 1e-8 of the norm from zero skipped).
* ``scaled_shooting.banded_slogdet`` (the characteristic function's determinant, one LAPACK
  ``gbtrf`` of the block-diagonal stack): per matrix the sign and log|det| of numpy's dense
  ``slogdet`` (tolerance 1e-12 on log|det|, rounding of LU on matrices of size <= 12), with
  each matrix's result independent of the others in the stack (a non-finite matrix, an
  exactly singular one, junk in the slots outside the matrix).
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit.mstmm import inertia
from vibkit.mstmm.scaled_shooting import banded_slogdet


def _symmetric_bands(rng, nw, N, b, integer=False):
    Kb = np.zeros((nw, N, b + 1))
    dense = []
    for f in range(nw):
        D = rng.normal(size=(N, N))
        if integer:
            D = np.round(2 * D)                        # exact zero pivots happen
        D = D + D.T
        D[np.abs(np.subtract.outer(np.arange(N), np.arange(N))) > b] = 0.0
        for i in range(N):
            for d in range(min(i, b) + 1):
                Kb[f, i, d] = D[i, i - d]
        dense.append(D)
    return Kb, dense


@pytest.mark.parametrize("seed", range(6))
def test_band_ldl_pivots_are_the_window_form_and_count_the_negative_eigenvalues(seed):
    rng = np.random.default_rng(seed)
    for N in (1, 2, 5, 17):
        for b in range(0, min(N, 5)):
            Kb, dense = _symmetric_bands(rng, 7, N, b, integer=seed % 2 == 1)
            neg, piv, diag = inertia._band_ldl(Kb)
            np.testing.assert_array_equal(diag, Kb[:, :, 0])
            zero = np.any(inertia._band_ldl_zero(Kb) == 0, axis=1)
            np.testing.assert_array_equal(piv, inertia._band_ldl_zero(Kb))
            for f, D in enumerate(dense):
                ev = np.linalg.eigvalsh(D)
                if zero[f] or np.min(np.abs(ev)) <= 1e-8 * np.max(np.abs(ev)):
                    continue
                assert int(neg[f]) == int(np.sum(ev < 0))


def test_band_ldl_of_no_frequencies():
    neg, piv, diag = inertia._band_ldl(np.zeros((0, 6, 3)))
    assert neg.shape == (0,) and piv.shape == (0, 6) and diag.shape == (0, 6)


def _general_band(A, l, u):
    N = A.shape[0]
    Ab = np.zeros((N, l + u + 1))
    for r in range(N):
        for k in range(l + u + 1):
            c = r - l + k
            if 0 <= c < N:
                Ab[r, k] = A[r, c]
    return Ab


def test_stacked_slogdet_is_each_matrix_own():
    rng = np.random.default_rng(4)
    N, l, u = 12, 3, 2
    mats = []
    for _ in range(6):
        A = rng.normal(size=(N, N))
        A[np.subtract.outer(np.arange(N), np.arange(N)) > l] = 0.0
        A[np.subtract.outer(np.arange(N), np.arange(N)) < -u] = 0.0
        mats.append(A)
    mats[2][:, 4] = 0.0                                 # exactly singular
    Ab = np.stack([_general_band(A, l, u) for A in mats])
    # junk in the slots outside the matrices (column < 0 or >= N) must not be read
    Ab[:, 0, :l] = 7.0
    Ab[:, -1, l + 1:] = -3.0
    ref = [np.linalg.slogdet(A) for A in mats]
    sg, ld = banded_slogdet(Ab.copy(), l, u)
    for f, (s_ref, l_ref) in enumerate(ref):
        if f == 2:
            assert sg[f] == 0.0 and ld[f] == -np.inf
            continue
        assert sg[f] == s_ref
        assert abs(ld[f] - l_ref) <= 1e-12 * max(1.0, abs(l_ref))
    # a non-finite matrix gives NaN and leaves the others as they were
    bad = Ab.copy()
    bad[1, 5, 2] = np.nan
    bad[3, 0, l] = np.inf
    sg2, ld2 = banded_slogdet(bad, l, u)
    assert np.isnan(sg2[[1, 3]]).all() and np.isnan(ld2[[1, 3]]).all()
    keep = [0, 2, 4, 5]
    np.testing.assert_array_equal(sg2[keep], sg[keep])
    np.testing.assert_array_equal(ld2[keep], ld[keep])


def test_null_vectors_of_a_stack_are_each_frequency_own():
    """mode_vectors._null_chunk factorises the stack of all frequencies at once; a frequency
    whose band holds a non-finite entry is solved on its own (here: the clean band), and the
    others are exactly what they are without it (reference: the same call on the clean
    stack; each null vector also against its frequency's one-frequency null_states, to 1e-10
    of the vector's size after fixing the sign)."""
    from vibkit import mstmm as tm
    from vibkit.mstmm import mode_vectors
    from vibkit.mstmm.dynamic_stiffness import chain_stiffness
    from vibkit.mstmm.eigen import _shooting

    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.LumpedMass(m=0.3), tm.Beam(EI=1.0, rhoA=1.0, L=0.5)])
    w = tm.modes(c, n=4).omega
    sysm, _ = _shooting(c, float(w[-1]) * 1.1, chain_stiffness(c))
    clean = mode_vectors._null_chunk(sysm, w, 0)

    class Poisoned:
        def __init__(self, inner):
            self.inner = inner

        def __getattr__(self, name):
            return getattr(self.inner, name)

        def band(self, ws):
            Ab, l, u = self.inner.band(ws)
            if ws.size > 1:
                Ab = Ab.copy()
                Ab[1, 3, 2] = np.nan
            return Ab, l, u

    mixed = mode_vectors._null_chunk(Poisoned(sysm), w, 0)
    keep = [0, 2, 3]
    np.testing.assert_array_equal(mixed[keep], clean[keep])
    for k in range(w.size):
        one = sysm.null_states(float(w[k]), 1)[0]
        a, b = mixed[k].ravel(), one.ravel()
        b = b * np.sign(a @ b) * np.linalg.norm(a) / np.linalg.norm(b)
        assert np.abs(a - b).max() <= 1e-10 * np.abs(a).max()
