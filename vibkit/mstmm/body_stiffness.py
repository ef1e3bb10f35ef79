r"""Body by body, the stiffness products of augmented eigenvectors: symmetric part and end terms.

:func:`~vibkit.mstmm.augmented.orthogonality` evaluates ``<K V^k, V^p>`` of the whole chain
in the strain-energy form, symmetric in ``k, p`` term by term.  Body by body the product is
*not* symmetric; it becomes symmetric only when summed over the system.  With the states
``z = [d, F]`` of the mode (displacements ``d``, conjugate forces ``F``, signs of
:attr:`~vibkit.mstmm.kinds.Kind.sign`), the work of the forces of mode ``k`` on the
displacements of mode ``p`` at a point is

.. math::

    W(z^k, z^p) = \sum_c \mathrm{sign}_c\, F_c^k\, d_c^p
    \qquad (Q Y - M \Theta \text{ transverse}, \; Q_x X \text{ longitudinal},
    \; M_x \Theta_x \text{ torsional}, \; Q_x X + Q_y Y - M \Theta \text{ planar}).

For element ``j`` between the points ``I = j`` and ``O = j + 1`` of the chain:

* the body's product ``<K V^k, V^p>_j``: the elastic restoring force of mode ``k`` on the
  body, ``K V^k = omega_k^2 M V^k`` (the body's equation of free motion), worked on ``V^p``:
  ``T_j = omega_k^2 <M V^k, V^p>_j`` (zero for massless springs and supports);
* integrated by parts it splits into a symmetric part and end terms,
  ``T_j = S_j + B_j`` with ``B_j = W(z_O^k, z_O^p) - W(z_I^k, z_I^p)``:

  - a beam (``EI v'''' = rhoA omega^2 v``, ``M = EI v''``, ``Q = M'``):
    ``int (EI v_k'')'' v_p dx = [Q_k v_p - M_k theta_p]_I^O + int M_k M_p / EI dx``, so
    ``S_j = int M^k M^p / EI dx``; a rod or shaft: ``S_j = int N^k N^p / EA dx`` and
    ``B_j = [Q_x^k X^p]_I^O`` (``Q_x = -EA X'``); a planar beam both, in member axes;
  - a lumped mass, disk or rigid body stores no strain energy: ``S_j = 0`` and ``B_j = T_j``
    (the jumps of its end forces are its inertia forces: ``Q_O - Q_I = m omega^2 Y`` ...);
  - a spring ``k``: ``S_j = k Delta^k Delta^p`` (its stretch), ``B_j = -S_j`` (it is
    massless: the force through it is ``k Delta``), both symmetric.

The end terms ``B_j`` of the bodies are unsymmetric in ``k, p`` (``T_j`` is ``omega_k^2``
times a symmetric matrix; ``S_j`` is symmetric).  Over the chain they telescope: every
connection point is the output of one element and the input of the next, with one state
(the hinge relations are what the transfer matrices enforce), so
``sum_j B_j = W(z_end^k, z_end^p) - W(z_0^k, z_0^p)``, and at a clamped, pinned, free or
sliding end every product ``F_c d_c`` has a factor zero.  Hence

.. math::

    \sum_j T_j = \sum_j S_j = \langle K V^k, V^p\rangle = \omega_k^2 \delta_{kp} M_p,

symmetric (Rui et al., ch. 3, the orthogonality of the augmented eigenvectors about ``K``).

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.LumpedMass(m=0.2),
...               tm.Beam(EI=1.0, rhoA=1.0, L=0.5)])                   # cantilever
>>> s = tm.stiffness_terms(tm.modes(c, n=3))
>>> B = s.boundary[0]                                     # end terms of the first beam
>>> bool(abs(B[0, 1] - B[1, 0]) > 1.0)                    # unsymmetric body by body
True
>>> bool(s.asymmetry(s.total) < 1e-12)                   # symmetric over the chain
True
>>> bool(np.allclose(s.total, np.diag(s.omega**2), atol=1e-12 * s.scale))   # omega_k^2 delta_kp
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


__all__ = ["StiffnessTerms", "stiffness_terms", "end_work"]


def end_work(kind, zk, zp) -> np.ndarray:
    """``W(z^k, z^p) = sum_c sign_c F_c^k d_c^p`` of states ``zk (..., n, s)`` and ``zp
    (..., n, s)`` for every pair: ``(..., n, n)`` (``[..., k, p]``)."""
    sign = np.asarray(kind.sign, float)
    F = zk[..., list(kind.conjugate)] * sign                 # (..., n, nc)
    d = zp[..., :kind.nc]
    return F @ np.swapaxes(d, -1, -2)


@dataclass(frozen=True, repr=False, eq=False)
class StiffnessTerms:
    """Per-element parts of ``<K V^k, V^p>`` (module docstring), arrays ``(n_elements, n, n)``
    indexed ``[j, k, p]``.

    Attributes
    ----------
    chain : Chain
    omega : ndarray (n,)
        Frequencies of the vectors [rad/s].
    elastic : ndarray
        ``S_j``: ``int M^k M^p / EI + N^k N^p / EA`` of a member, ``k Delta^k Delta^p`` of a
        spring, zero for masses and rigid bodies (symmetric in k, p).
    boundary : ndarray
        ``B_j = W(z_O^k, z_O^p) - W(z_I^k, z_I^p)``, the end terms of integrating by parts
        (unsymmetric for the bodies).
    inertia : ndarray
        ``omega_k^2 <M V^k, V^p>_j`` (the body's own mass product, by quadrature).
    ends : ndarray (2, n, n)
        ``W`` at the left and right end of the chain (zero at homogeneous boundaries).
    """

    chain: object
    omega: np.ndarray
    elastic: np.ndarray
    boundary: np.ndarray
    inertia: np.ndarray
    ends: np.ndarray

    @property
    def body(self) -> np.ndarray:
        """Each element's ``<K V^k, V^p>_j = S_j + B_j`` (equals :attr:`inertia` to rounding)."""
        return self.elastic + self.boundary

    @property
    def total(self) -> np.ndarray:
        """``sum_j <K V^k, V^p>_j`` over the chain: symmetric, ``omega_k^2 delta_kp M_p``."""
        return self.body.sum(axis=0)

    @property
    def scale(self) -> float:
        """``max omega^2 M_kk``: the size the products are compared with."""
        return max(float(np.max(np.abs(np.diagonal(self.inertia.sum(0))))), np.finfo(float).tiny)

    def asymmetry(self, A) -> float:
        """``max |A - A^T| / scale`` of a matrix ``(n, n)`` (or per element ``(m, n, n)``: the
        largest)."""
        A = np.asarray(A, float)
        return float(np.max(np.abs(A - np.swapaxes(A, -1, -2)))) / self.scale

    def __repr__(self) -> str:
        names = [type(e).__name__ for e in self.chain.elements]
        per = ", ".join(f"{n}: {self.asymmetry(b):.2e}" for n, b in zip(names, self.boundary))
        return (f"StiffnessTerms of {len(self.omega)} modes; asymmetry of the end terms per "
                f"element ({per}); of the sum {self.asymmetry(self.total):.2e}")


def stiffness_terms(vectors) -> StiffnessTerms:
    """Per-element symmetric parts and end terms of ``<K V^k, V^p>`` (module docstring).

    Parameters
    ----------
    vectors : ChainModes or sequence of AugmentedEigenvector
        Modes of one chain (as for :func:`~vibkit.mstmm.augmented.orthogonality`).

    Returns
    -------
    StiffnessTerms

    Raises
    ------
    ParameterError
        If ``vectors`` is not modes or a non-empty sequence of AugmentedEigenvector.
    ModelError
        If the vectors belong to different chains.
    """
    from .augmented import vector_list

    vecs = vector_list(vectors)
    chain = vecs[0].chain
    lay, kd = vecs[0].layout, chain.kind_info
    n, ne = len(vecs), len(chain.elements)
    om = np.array([v.omega for v in vecs], float)
    pts = np.stack([v.points for v in vecs], 1)                       # (n_points, n, s)
    W = end_work(kd, pts, pts)                                         # (n_points, n, n)
    elastic, mass = np.zeros((ne, n, n)), np.zeros((ne, n, n))
    if lay.P:
        L = np.stack([v.local_gauss_states for v in vecs])             # (n, P, G, s)
        p, slot, rho, S, energy = lay.fields
        for f in range(p.size):
            j = lay.pieces[p[f]][2]
            w = lay.gw[p[f]]
            u, F = L[:, p[f], :, slot[f]], L[:, p[f], :, energy[f]]       # (n, G)
            mass[j] += (u * (rho[f] * w)) @ u.T
            elastic[j] += (F * (w / S[f])) @ F.T
    for (j, _), (Wb, C) in zip(lay.bodies, lay.body_factors):
        D = pts[j, :, :C.shape[0]] @ C.T                               # (n, rows)
        mass[j] += (D * Wb) @ D.T
    for j, comp, k, ground in lay.springs:
        d = pts[j, :, comp] if ground else pts[j + 1, :, comp] - pts[j, :, comp]
        elastic[j] += k * np.outer(d, d)
    boundary = W[1:] - W[:-1]
    return StiffnessTerms(chain, om, elastic, boundary, (om**2)[None, :, None] * mass,
                          np.stack([W[0], W[-1]]))
