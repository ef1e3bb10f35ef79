"""The sparse finite-element model a user who knows scipy writes for a transverse MSTMM chain:
Euler-Bernoulli Hermite beam elements with consistent mass, assembled in ``scipy.sparse``
(csc), lowest modes by ``scipy.sparse.linalg.eigsh(K, k, M, sigma=0)`` (shift-invert).

Used by ``bench_mstmm.py`` as the baseline ``tm.modes`` is timed against.  Supported chain
elements (``vibkit/mstmm/elements.py``):

* ``Beam(EI, rhoA, L)``: subdivided into ``q`` Hermite elements, DOFs ``[Y, Theta]`` per node;
* ``LumpedMass(m, J)``: ``m`` on the node's ``Y``, ``J`` on its ``Theta`` (``Q_O = Q_I +
  m omega^2 Y``, ``M_O = M_I - J omega^2 Theta``);
* ``RotationalSpring(k)`` (no damper): a hinge, ``Theta_O = Theta_I + M/k`` with ``Y``, ``M``
  and ``Q`` continuous: a second rotation DOF at the same node, coupled to the first by
  ``k [[1, -1], [-1, 1]]``, the deflection shared.

Boundaries: left ``"clamped"`` (first ``Y`` and ``Theta`` removed), right ``"free"``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from vibkit import mstmm as tm


def hermite(EI: float, rhoA: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of one Hermite beam element of length ``h``,
    DOFs ``[Y1, Theta1, Y2, Theta2]``."""
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    m = rhoA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    return k, m


def chain_fem(elements, q: int) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """Sparse ``K``, ``M`` (csc) of a clamped-free transverse chain, every Beam cut into ``q``
    Hermite elements.  DOFs are numbered along the chain, so both matrices are banded."""
    rows, cols, kv, mv = [], [], [], []
    y, th, n = 0, 1, 2                      # current node's DOFs; DOFs 0, 1 are clamped

    def add(idx, k, m):                      # idx: (elements, dofs), one k and m for all
        idx = np.atleast_2d(idx)
        d = idx.shape[1]
        rows.append(np.repeat(idx, d, axis=1).ravel())
        cols.append(np.tile(idx, (1, d)).ravel())
        kv.append(np.tile(np.ravel(k), idx.shape[0]))
        mv.append(np.tile(np.ravel(m), idx.shape[0]))

    for el in elements:
        if isinstance(el, tm.Beam):
            k, m = hermite(el.EI, el.rhoA, el.L / q)
            ys = np.concatenate(([y], n + 2 * np.arange(q)))          # node deflections
            ts = np.concatenate(([th], n + 1 + 2 * np.arange(q)))     # node rotations
            idx = np.stack([ys[:-1], ts[:-1], ys[1:], ts[1:]], axis=1)  # (q, 4)
            add(idx, k, m)
            y, th, n = int(ys[-1]), int(ts[-1]), n + 2 * q
        elif isinstance(el, tm.LumpedMass):
            add([y, th], np.zeros((2, 2)), np.diag([el.m, el.J]))
        elif isinstance(el, tm.RotationalSpring):
            if el.c:
                raise ValueError("chain_fem: a RotationalSpring with a damper has no undamped FEM")
            add([th, n], el.k * np.array([[1.0, -1.0], [-1.0, 1.0]]), np.zeros((2, 2)))
            th, n = n, n + 1
        else:
            raise ValueError(f"chain_fem: element {type(el).__name__} not supported")
    r, c = np.concatenate(rows), np.concatenate(cols)
    K = sp.csc_matrix((np.concatenate(kv), (r, c)), shape=(n, n))[2:, 2:]
    M = sp.csc_matrix((np.concatenate(mv), (r, c)), shape=(n, n))[2:, 2:]
    return K.tocsc(), M.tocsc()


def fem_frequencies(K, M, k: int) -> np.ndarray:
    """The ``k`` lowest natural frequencies [rad/s], ascending: ``eigsh`` in shift-invert
    mode about 0 (``K`` is positive definite for a clamped chain)."""
    lam = spla.eigsh(K, k, M, sigma=0, which="LM", return_eigenvectors=False)
    return np.sqrt(np.sort(lam))
