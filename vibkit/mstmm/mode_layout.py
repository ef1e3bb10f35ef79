"""Where the augmented eigenvectors of an MSTMM chain are evaluated: :class:`ModeLayout`.

The shooting system's stations, the member pieces with their Gauss-Legendre points
(:data:`N_GAUSS` per piece, ``lambda <= 5``: exact to rounding for every mode the pieces
were built for), the transfer matrices to those points (equal pieces once) and the rows of
the augmented mass and stiffness operators (:mod:`vibkit.mstmm.augmented`), batched over
vectors.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from .kinds import KIND
from .members import _rotations, distinct_pieces, member_transfer

__all__ = ["N_GAUSS", "ENERGY_SLOT", "ModeLayout"]

#: Gauss-Legendre points per member piece.
N_GAUSS = 16
_GL = np.polynomial.legendre.leggauss(N_GAUSS)
#: Position, in a field's state, of the stress resultant whose square over ``S`` is the
#: strain energy density: the moment ``M`` (bending, ``M^2 / EI``), the force ``N`` (wave).
ENERGY_SLOT = {"bending": 2, "wave": 1}


class ModeLayout:
    """Where the augmented products of a chain's modes are evaluated (shared by its vectors).

    Built once per :class:`~vibkit.mstmm.ChainModes` from its shooting system
    (:class:`~vibkit.mstmm.scaled_shooting.ScaledShooting`), from the element protocol only.

    Attributes
    ----------
    system : ScaledShooting
    pieces : list of ``(step, position in step, element, x0, length)``
        Member pieces, :data:`N_GAUSS` Gauss points each: offsets ``gx`` and weights ``gw``
        (``(P, N_GAUSS)``).
    fields : arrays ``piece, slot, rho, S, energy``
        One entry per field of every piece: its displacement's slot in the member-axes state,
        ``rho`` and ``S``, and the slot of its energy resultant (:data:`ENERGY_SLOT`).
    bodies, body_factors : lists
        Point elements with mass: ``(element, M)`` on its input displacements, and the
        factors ``(W, C)`` with ``M = C^T diag(W) C`` (from the element's own structure: no
        eigen-decomposition of a matrix mixing kg and kg m^2).
    springs : list of ``(element, component, k, to_ground)``
        Every spring with ``k > 0`` (dampers store no energy).
    """

    def __init__(self, system):
        self.system = system
        chain = system.chain
        self.kind = kind = chain.kind
        self.nc = KIND[kind].nc
        self.primary = KIND[kind].translations
        els = chain.elements
        self.pieces = system.member_pieces()
        self.P = len(self.pieces)
        self.members = [els[p[2]] for p in self.pieces]
        xg, wg = _GL
        ell = np.array([p[4] for p in self.pieces])
        self.gx = (0.5 * (xg[None, :] + 1.0)) * ell[:, None]      # offsets inside each piece
        self.gw = 0.5 * wg[None, :] * ell[:, None]
        ent = [(p, f.state[0], f.rho, f.S, f.state[ENERGY_SLOT[f.law]])
               for p, m in enumerate(self.members) for f in m.fields(kind)]
        cols = list(zip(*ent)) if ent else [(), (), (), (), ()]
        self.fields = tuple(np.array(c, dtype=int if i in (0, 1, 4) else float) for i, c in enumerate(cols))
        self.bodies, self.body_factors, self.springs = [], [], []
        for j, e in enumerate(els):
            if e.is_member:
                continue
            mf = e.mass_factors(kind)
            if mf is not None:
                W, C = mf
                self.bodies.append((j, C.T @ (W[:, None] * C)))
                self.body_factors.append((W, C))
            self.springs += [(j, comp, k, ground) for comp, k, _, ground in e.springs(kind) if k > 0]

    def mass_rows(self, local, points):
        """Rows ``(weights, values)`` with ``<M u, v> = sum w u_row v_row``: every field's
        displacement in member axes (``local``, states at the Gauss points ``(P, N_GAUSS,
        s)``) with weight ``rho dx``, every body's ``C d`` (``points``, states or
        displacements at the connection points) with ``W``.  Leading axes of ``local`` and
        ``points`` (several vectors) are kept: values ``(..., rows)``."""
        w, vals = [], []
        lead = np.shape(points)[:-2]
        if self.P:
            p, slot, rho, _, _ = self.fields
            w.append((self.gw[p] * rho[:, None]).ravel())
            vals.append(self._field_values(local, slot, lead))
        for (j, Mb), (W, C) in zip(self.bodies, self.body_factors):
            w.append(W)
            vals.append(points[..., j, :Mb.shape[0]] @ C.T)
        return _rows(w, vals, lead)

    def stiffness_rows(self, local, points):
        """Rows with ``<K u, v> = sum w u_row v_row``: every field's energy resultant (``M``,
        ``N``, member axes) with weight ``dx / S``, every spring's stretch (connection:
        ``d_O - d_I`` of its component; ground: ``d_I``) with ``k`` (leading axes as
        :meth:`mass_rows`)."""
        w, vals = [], []
        lead = np.shape(points)[:-2]
        if self.P:
            p, _, _, S, energy = self.fields
            w.append((self.gw[p] / S[:, None]).ravel())
            vals.append(self._field_values(local, energy, lead))
        for j, comp, k, ground in self.springs:
            w.append(np.array([k]))
            d = points[..., j, comp] if ground else points[..., j + 1, comp] - points[..., j, comp]
            vals.append(np.asarray(d)[..., None])
        return _rows(w, vals, lead)

    @cached_property
    def rotated(self):
        """The pieces' rotations ``(P, s, s)``; None when member axes are global axes."""
        return _rotations(self.members, self.kind) if self.P else None

    @cached_property
    def _distinct(self):
        """Equal pieces (same member, same length) once: ``(members, lengths, where, pieces
        of each)``."""
        lengths = np.array([p[4] for p in self.pieces], float)
        where, reps = distinct_pieces(self.members, lengths)
        ms = [self.members[i] for i in reps]
        return ms, lengths[reps], where, [np.flatnonzero(where == u) for u in range(len(ms))]

    def piece_transfer(self, w) -> np.ndarray:
        """Transfer matrices over every whole piece at ``w`` (any shape): ``w.shape + (P, s, s)``."""
        ms, ls, where, _ = self._distinct
        return member_transfer(ms, ls, self.kind, np.asarray(w, float))[..., where, :, :]

    def gauss_states(self, w, starts) -> np.ndarray:
        """States at the Gauss points from the states ``starts`` at the pieces' starts: ``w``
        ``(nv,)``, ``starts`` ``(nv, P, s)`` -> ``(nv, P, N_GAUSS, s)`` (``w`` a number: no
        ``nv`` axis).  Equal pieces' matrices computed once, applied in one product."""
        w = np.asarray(w, float)
        s = KIND[self.kind].s
        ms, ls, _, members_of = self._distinct
        gx = (0.5 * (_GL[0][None, :] + 1.0)) * ls[:, None]        # as self.gx, per distinct piece
        wv = w.reshape(-1)
        z = np.asarray(starts).reshape(wv.shape + (self.P, s))
        U = member_transfer([m for m in ms for _ in range(N_GAUSS)], gx.ravel(), self.kind, wv)
        T = np.swapaxes(U.reshape(wv.shape + (len(ms), N_GAUSS * s, s)), -1, -2)   # (nv, D, s, G s)
        out = np.empty(wv.shape + (self.P, N_GAUSS, s))
        for u, sel in enumerate(members_of):
            out[:, sel] = (z[:, sel] @ T[:, u]).reshape(wv.shape + (sel.size, N_GAUSS, s))
        return out.reshape(w.shape + (self.P, N_GAUSS, s))

    def _field_values(self, local, slot, lead):
        """Every field's state ``slot`` at the Gauss points of ``local`` ``lead + (P, N_GAUSS,
        s)``, flattened: ``lead + (fields x N_GAUSS,)``."""
        s = KIND[self.kind].s
        index = ((self.fields[0][:, None] * N_GAUSS + np.arange(N_GAUSS)) * s + slot[:, None]).ravel()
        return np.asarray(local).reshape(lead + (-1,))[..., index]


def _rows(w, vals, lead=()):
    if not w:
        return np.zeros(0), np.zeros(lead + (0,))
    return np.concatenate(w), np.concatenate(vals, -1)
