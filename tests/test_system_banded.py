"""System's symmetry and definiteness checks on banded matrices (n >= 64, 8 b <= n: FEM
models and lumped chains) are computed on the band; the reference is the dense computation of
the same checks (``_band_width`` forced to None): the same verdict, the same message and a
bitwise equal stored matrix."""

from __future__ import annotations

import numpy as np
import pytest

import vibkit as vk
from vibkit import fem, system as system_mod
from vibkit.errors import VibkitError


def _outcome(M, K, C=None, dense=False, monkeypatch=None):
    if dense:
        monkeypatch.setattr(system_mod, "_band_width", lambda *a: None)
    try:
        s = vk.System(M, K, C)
        out = ("ok", s.M.copy(), s.K.copy(), s.C.copy())
    except VibkitError as e:
        out = (type(e).__name__, str(e))
    if dense:
        monkeypatch.undo()
    return out


def _same(a, b):
    assert a[0] == b[0]
    if a[0] == "ok":
        assert all(np.array_equal(x, y) for x, y in zip(a[1:], b[1:]))
    else:
        assert a[1] == b[1]


def _band_spd(n, b, rng, shift):
    """Random symmetric banded matrix G G^T (G lower banded) plus shift I."""
    G = np.tril(np.triu(rng.standard_normal((n, n)), -b), 0)
    return G @ G.T + shift * np.eye(n)


CASES = {
    "spd": lambda rng: (_band_spd(80, 2, rng, 0.1), _band_spd(80, 2, rng, 0.0)),
    "K indefinite": lambda rng: (_band_spd(80, 2, rng, 0.1), _band_spd(80, 2, rng, -0.5)),
    "M singular": lambda rng: (np.diag(np.r_[np.ones(79), 0.0]), _band_spd(80, 1, rng, 0.0)),
    "M indefinite, positive diagonal": lambda rng: (
                                                    np.eye(80) + 0.6 * (np.eye(80, k=1) + np.eye(80, k=-1)),
                                                    _free_chain(80)),
    "K semidefinite (rigid)": lambda rng: (np.eye(96), _free_chain(96)),
    "K unsymmetric at 1e-6": lambda rng: (np.eye(70), _perturbed(_free_chain(70), 3, 4, 1e-6)),
    "K unsymmetric at 1e-12 (averaged)": lambda rng: (np.eye(70), _perturbed(_free_chain(70), 5, 6, 1e-12)),
    "K zero row": lambda rng: (np.eye(72), _zero_row(_free_chain(72), 10)),
    "K zero diagonal, non-zero row": lambda rng: (np.eye(72), _zero_diag(_free_chain(72), 10)),
    "scaled 1e200": lambda rng: (1e200 * _band_spd(64, 3, rng, 0.1), 1e-200 * _band_spd(64, 3, rng, 0.2)),
}


def _free_chain(n):
    K = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    K[0, 0] = K[-1, -1] = 1.0
    return K


def _perturbed(K, i, j, rel):
    K = K.copy()
    K[i, j] *= 1 + rel
    return K


def _zero_row(K, i):
    K = K.copy()
    K[i, :] = K[:, i] = 0.0
    return K


def _zero_diag(K, i):
    K = K.copy()
    K[i, i] = 0.0
    return K


@pytest.mark.parametrize("case", sorted(CASES))
def test_band_checks_equal_the_dense_ones(case, monkeypatch):
    rng = np.random.default_rng(7)
    M, K = CASES[case](rng)
    C = 0.01 * K if case == "spd" else None
    assert system_mod._band_width(M, K, np.zeros_like(M) if C is None else C) is not None
    _same(_outcome(M, K, C), _outcome(M, K, C, dense=True, monkeypatch=monkeypatch))


def test_wide_or_small_matrices_take_the_dense_path():
    """The band is used only where it is narrow (8 b <= n) and n >= 64."""
    rng = np.random.default_rng(3)
    assert system_mod._band_width(_band_spd(63, 1, rng, 1.0)) is None
    assert system_mod._band_width(_band_spd(80, 11, rng, 1.0)) is None
    assert system_mod._band_width(_band_spd(80, 10, rng, 1.0)) == 10
    A = np.eye(80)
    A[0, 40] = 1.0                                      # one far entry, one triangle only
    assert system_mod._band_width(A) is None


def test_fine_fem_mesh_builds_and_agrees_with_beta_l():
    """A 1200-element cantilever (2400 DOFs) builds through the band, and its first frequency
    is the Euler-Bernoulli 1.8751^2: the mesh error (h^4) is ~1e-13 here, what is left is the
    rounding of the assembled matrices, which grows as ~n^4.7 on mode 1 (measured 6.3e-7 at
    1200 elements, both BLAS settings; 1e-6 at 800 and 3.3e-6 at 1600): 1e-5."""
    m = fem.beam(EI=1.0, rhoA=1.0, L=1.0, n_elements=1200)
    w = vk.modes(m, n=2, shapes=False).omega
    assert abs(w[0] / 1.8751040687119611 ** 2 - 1) < 1e-5
