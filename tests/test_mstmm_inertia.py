"""Inertia of bordered banded matrices (vibkit.mstmm.inertia.bordered_ldl), the factorisation
behind the Wittrick-Williams count.

Reference: the number of negative eigenvalues of the same matrix assembled densely
(numpy eigvalsh), for random banded matrices with dense border columns; matrices with an
eigenvalue within 1e-8 of the matrix norm from zero are skipped (their inertia is not
decided by double precision).  Every band DOF is also forced to the border (growth bound 0)
and never (1e300): the inertia must not depend on the deferral decisions.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from vibkit.mstmm import inertia


def _banded_bordered(seed, N, b, r):
    rng = np.random.default_rng(seed)
    D = rng.normal(size=(N, N))
    D = D + D.T
    D[np.abs(np.subtract.outer(np.arange(N), np.arange(N))) > b] = 0.0
    B = rng.normal(size=(N, r)) * 10.0 ** rng.integers(-3, 4, size=r)
    S = rng.normal(size=(r, r))
    S = S + S.T
    Kb = np.zeros((1, N, b + 1))
    for i in range(N):
        for d in range(min(i, b) + 1):
            Kb[0, i, d] = D[i, i - d]
    full = np.block([[D, B], [B.T, S]])
    return Kb, B[None], S[None], full


@settings(max_examples=150)
@given(st.integers(0, 10**6), st.integers(1, 9), st.integers(0, 3), st.integers(1, 3),
       st.sampled_from([None, 0.0, 1e150]))
def test_bordered_inertia_is_the_dense_inertia(seed, N, b, r, sqrt_growth):
    """Negative pivots (1 x 1 and deferred to the border) = negative eigenvalues."""
    b = min(b, N - 1)
    Kb, B, S, full = _banded_bordered(seed, N, b, r)
    ev = np.linalg.eigvalsh(full)
    if np.min(np.abs(ev)) <= 1e-8 * np.max(np.abs(ev)):
        return
    old = inertia._SQRT_GROWTH
    try:
        if sqrt_growth is not None:
            inertia._SQRT_GROWTH = sqrt_growth
        neg, _, _ = inertia.bordered_ldl(Kb, B, S, 0, np.array([1.0]))
    finally:
        inertia._SQRT_GROWTH = old
    assert int(neg[0]) == int(np.sum(ev < 0))
