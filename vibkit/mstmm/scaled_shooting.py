r"""The wavelength-scaled multiple-shooting matrix of a free chain: determinant, null vectors.

The unknowns are the states at *stations*: the connection points plus cuts inside long
members.  Consecutive pieces are grouped into steps whose summed growth is at most
:data:`GROUP_CAP` at a design frequency: a member piece counts its frequency parameter
(``beta l``, ``kappa l``), a point element between members ``log sqrt(1 + ||P - I||_F^2)``
of its scaled transfer matrix ``P`` (the factor it adds to the envelope below).  A point
element whose growth exceeds :data:`POINT_CAP` (a soft spring or a heavy mass beside the
members), a support, an element with a ground spring, and every point element of a chain
without members is a step of its own, so such an element never sits inside a propagation.  The rows are the left boundary, ``z_{k+1} - U_k z_k = 0`` per step (a support
replaces the rows of the forces conjugate to its held components by ``d_k[c] = 0``) and the
right boundary.  Every algorithm reads the elements through their protocol
(:mod:`vibkit.mstmm.base`): pieces from ``is_member`` and ``phase``, step matrices from
:func:`~vibkit.mstmm.members.piece_transfer` and ``transfer``, held components from
``fixed_components``.

State scaling (``z_scaled = sigma z`` per station) makes every block O(1) and the scaled
determinant a smooth function of ``omega``:

* a station near a member takes the scales of the nearest member's fields
  (:func:`vibkit.mstmm.fields.scale`: ``[1, 1/beta, 1/(EI beta^2), 1/(EI beta^3)]`` for
  bending, ``[1, 1/(EA kappa)]`` for the wave law) at the state slots of each field;
  components that a member rotation mixes (planar ``X, Y`` and ``Qx, Qy``) share one scale,
  the root mean square of their fields' scales (isotropic, so the scaling does not depend on
  the member's angle, and analytic in ``omega``): ``X, Y`` get 1, ``Qx, Qy`` get
  ``sqrt((1/(EA kappa)^2 + 1/(EI beta^3)^2) / 2)``;
* a chain without members uses reference values from its point elements
  (:func:`_point_references`).

Rows are equilibrated (each divided by its largest entry) before the banded LU with partial
pivoting; the factors are returned so the unequilibrated determinant can be recovered.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=2.0, EA=800.0, rhoA=2.0, L=1.0, angle=0.3)], kind="planar")
>>> sysm = ScaledShooting(c, 100.0)
>>> print(sysm.scales(0.0)[0].round(6))          # X, Y; Theta; M; Qx, Qy (isotropic)
[1.       1.       1.       0.5      0.353554 0.353554]
>>> w = np.pi / 2 * 20.0                         # first fixed-free rod frequency, c = 20 m/s
>>> Z = sysm.null_states(w)[0]                   # axial motion: along the axis at 0.3 rad
>>> bool(sysm.residuals(w, Z[None])[0] < 1e-14), bool(abs(Z[-1, 1] / Z[-1, 0] - np.tan(0.3)) < 1e-12)
(True, True)
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import ModelError
from . import fields as fl
from .kinds import KIND
from .members import rotation, transfer_plan, unique_transfer

__all__ = ["GROUP_CAP", "POINT_CAP", "ScaledShooting", "banded_slogdet"]

#: Largest summed growth of one multiple-shooting step: frequency parameters (beta l,
#: kappa l) of its member pieces plus the growth of its point elements (module docstring).
GROUP_CAP = 5.0
#: Largest growth ``log sqrt(1 + ||P - I||_F^2)`` (P scaled, at the design frequency) of a
#: point element that shares a step with members; above it the element is a step of its own.
#: At 1 its scaled matrix has entries below e: it adds no more than a member piece of
#: ``beta l = 1`` does.
POINT_CAP = 1.0


def banded_slogdet(Ab: np.ndarray, l: int, u: int):
    """``(sign, log|det|)`` of banded matrices by LU with partial pivoting (LAPACK ``gbtrf``).

    ``Ab[..., r, k] = A[r, r - l + k]`` (``k = 0 .. l + u``), stacked over the leading axis;
    slots outside the matrix are not read.  ``sign`` is 0 and ``log|det|`` is ``-inf`` where a
    pivot is exactly zero, both NaN for a matrix with a non-finite entry.  Each matrix's
    result is its own (the same as factorised alone).
    """
    from .mode_vectors import stacked_lu

    nw, N, _ = Ab.shape
    if not nw:
        return np.zeros(0), np.zeros(0)
    lu, piv, _, bad = stacked_lu(Ab, l, u)
    diag = lu[l + u].reshape(nw, N)
    piv = piv.reshape(nw, N) - N * np.arange(nw, dtype=piv.dtype)[:, None]
    swaps = np.count_nonzero(piv != np.arange(N, dtype=piv.dtype), axis=1)
    zero = np.any(diag == 0.0, axis=1)
    sgn = np.where(swaps % 2, -1.0, 1.0) * np.prod(np.sign(diag), axis=1)
    with np.errstate(divide="ignore"):
        logd = np.sum(np.log(np.abs(diag)), axis=1)
    sgn[zero] = 0.0
    logd[zero] = -np.inf
    sgn[bad] = logd[bad] = np.nan
    return sgn, logd


class ScaledShooting:
    """The scaled multiple-shooting matrix of a chain at frequencies near ``omega_design``.

    Parameters
    ----------
    chain : Chain
    omega_design : float
        Members are cut so that every step has summed ``lambda <= GROUP_CAP`` here [rad/s].
    passive_supports : dict
        Supports whose held components are already fixed (by a boundary or another support),
        ``{element: components}`` (:func:`~vibkit.mstmm.dofs.redundant_supports`).  They add no row
        (theirs would repeat one), their forces pass unchanged.

    Attributes
    ----------
    steps : list of lists of ``(element, x0, length, lambda)``
        The pieces of every step (point elements: one piece of length 0).
    n_st, N : int
        Number of stations and of unknowns (``n_st * s``).
    point_loc : dict
        Connection point ``j`` -> ``(step, number of pieces of that step before it)``.
    undamped : tuple
        Each element without its dampers (natural frequencies are those of the undamped
        chain); None for a pure damper, which then does nothing.
    """

    def __init__(self, chain, omega_design: float = 0.0, passive_supports=None):
        self.chain = chain
        self.kind = chain.kind
        kd = KIND[self.kind]
        self.s, self.h = kd.s, kd.nc
        self.passive = self._passive_components(passive_supports or {})
        self.undamped = tuple(_undamped(e, self.kind) for e in chain.elements)
        self._groups = _isotropic_groups(self.kind)
        # wavelength scaling floor: 1 / (total member length), i.e. the static wavelength
        self._ltot = float(sum(e.length for e in chain.elements if e.is_member)) or 1.0
        self._point_reps = self._representatives()
        self._member_indices = [i for i, e in enumerate(chain.elements) if e.is_member]
        self.steps = self._group(self._pieces(float(omega_design)))
        self.n_st = len(self.steps) + 1
        self.N = self.s * self.n_st
        self.point_loc = self._point_locations()
        self._held_rows = [(k, dict((f, c) for c, f in self._held(k)))
                           for k in range(len(self.steps)) if self._held(k)]
        self.ref = self._station_members()
        first = {}                           # equal members (a cut beam) share their scales
        self._ref_index = np.array([first.setdefault(e, len(first)) for e in self.ref], int)
        self._ref_unique = list(first)
        self._envelope_points = self._envelope_groups()
        self._plan = None                    # step_matrices' batching, on first use
        self._point_ref = _point_references(chain)
        # sum of the bending fields' lambda = this times sqrt(omega) (fields.phase)
        self._bending_rate = float(sum(e.length * (f.rho ** 0.25 / f.S ** 0.25)
                                       for e in chain.elements if e.is_member
                                       for f in e.fields(self.kind) if f.law == "bending"))

    # -- phases of the construction ----------------------------------------------------
    @staticmethod
    def _passive_components(passive):
        """``{element: components}`` -> the set of ``(element, component)`` pairs."""
        return frozenset((j, c) for j, comps in dict(passive).items() for c in comps)

    def _nearest_member(self, j):
        """The member nearest (by element index) to element ``j``, the first of two as near;
        None in a chain without members."""
        cont = self._member_indices
        return self.chain.elements[min(cont, key=lambda c: abs(c - j))] if cont else None

    def _pieces(self, wd):
        """(element, x0, length, growth at design) of every piece, members cut at GROUP_CAP:
        a member piece's growth is its lambda, a point element's that of :meth:`_point_growth`
        (``inf``: a step of its own)."""
        pieces, lams, grow = [], {}, {}
        for j, e in enumerate(self.chain.elements):
            if e.is_member:
                if e not in lams:                  # equal members: one phase
                    lams[e] = float(e.phase(wd, self.kind))
                lam = lams[e]
                n = max(1, int(np.ceil(lam / GROUP_CAP)))
                pieces += [(j, p * e.length / n, e.length / n, lam / n) for p in range(n)]
                continue
            g = np.inf
            # a support, and a ground spring (the free rigid motions the mode shapes are
            # refined with are propagated through a step at omega = 0: a ground spring
            # would add its force to them), keep a step of their own
            grounded = any(ground and k > 0 for _, k, _, ground in e.springs(self.kind))
            if self._member_indices and not e.fixed_components(self.kind) and not grounded:
                ref = self._nearest_member(j)
                key = (self._point_reps[j], ref)
                if key not in grow:                # equal elements beside equal members: once
                    grow[key] = self._point_growth(j, ref, wd)
                g = grow[key]
            pieces.append((j, 0.0, 0.0, g if g <= POINT_CAP else np.inf))
        return pieces

    def _point_growth(self, j, ref, wd):
        """``log sqrt(1 + ||P - I||_F^2)`` of point element ``j``'s transfer matrix scaled by
        the fields of member ``ref`` at ``wd`` (its factor in :meth:`log_envelope`)."""
        w = np.array([wd])
        sig = self._member_scales(ref, w)[0]
        P = sig[:, None] * self.point_transfer(j, w)[0] / sig[None, :]
        return float(0.5 * np.log1p(((P - np.eye(self.s)) ** 2).sum()))

    @staticmethod
    def _group(pieces):
        """Pieces grouped while their summed growth stays within GROUP_CAP; a point element
        of infinite growth (above POINT_CAP, a support, no members) is its own step."""
        steps, cur, acc = [], [], 0.0
        for pc in pieces:
            if cur and (acc + pc[3] > GROUP_CAP or not np.isfinite(acc)):
                steps.append(cur)
                cur, acc = [], 0.0
            cur.append(pc)
            acc += pc[3]
        steps.append(cur)
        return steps

    def _point_locations(self):
        loc = {}
        for k, st in enumerate(self.steps):
            for q, (j, x0, _, _) in enumerate(st):
                if x0 == 0.0 and j not in loc:
                    loc[j] = (k, q)
        loc[len(self.chain.elements)] = (len(self.steps), 0)
        return loc

    def _station_members(self):
        """The member whose fields scale each station (the nearest by element index to the
        element the station starts, the last station: to the last element), or None.  The
        end stations' scales do not cancel from the determinant, so they depend on the chain
        alone, never on how its pieces are grouped into steps (which changes with the design
        frequency): the characteristic function stays a function of omega alone."""
        last = len(self.chain.elements) - 1
        return [self._nearest_member(self.steps[k][0][0] if k < len(self.steps) else last)
                for k in range(self.n_st)]

    # -- scaling ------------------------------------------------------------------------
    def scales(self, w):
        """State scales sigma per station, shape ``w.shape + (n_st, s)`` (z_scaled = sigma z)."""
        w = np.asarray(w, float)
        each = np.stack([self._point_scales(w) if e is None else self._member_scales(e, w)
                         for e in self._ref_unique], axis=-2)
        return each[..., self._ref_index, :]

    def _member_scales(self, e, w):
        sig = np.ones(w.shape + (self.s,))
        for f in e.fields(self.kind):
            sig[..., list(f.state)] = fl.scale(f.law, f.S, f.rho, w, self._ltot)
        for g in self._groups:                     # components a rotation mixes: one scale
            sig[..., list(g)] = np.sqrt(np.mean(sig[..., list(g)] ** 2, axis=-1))[..., None]
        return sig

    def _point_scales(self, w):
        """Translations 1, rotations L; their forces 1/k_r and 1/(k_r L), k_r = k + omega^2 m."""
        k_ref, m_ref, L = self._point_ref
        kr = k_ref + w**2 * m_ref                  # smooth in omega
        kd = KIND[self.kind]
        prim = KIND[self.kind].translations
        sig = np.empty(w.shape + (self.s,))
        for c in range(kd.nc):
            length = 1.0 if c in prim else L
            sig[..., c] = length
            sig[..., kd.conjugate[c]] = 1.0 / (kr * length)
        return sig

    # -- step matrices ------------------------------------------------------------------
    def member_pieces(self):
        """``(step, position in step, element, x0, length)`` of every member piece."""
        return [(k, q, j, x0, ell) for k, st in enumerate(self.steps)
                for q, (j, x0, ell, _) in enumerate(st) if ell]

    def point_matrices(self, w):
        """``{j: undamped transfer matrix}`` of every point element at ``w`` (1-D), each
        distinct element computed once (a chain of 50 equal masses: one call)."""
        out, done = {}, {}
        for j, rep in self._point_reps.items():
            if rep not in done:
                done[rep] = self.point_transfer(rep, w)
            out[j] = done[rep]
        return out

    def _representatives(self):
        """Point element -> the first equal one (equal undamped elements share a matrix)."""
        reps, first = {}, {}
        for j, e in enumerate(self.undamped):
            if self.chain.elements[j].is_member:
                continue
            try:
                reps[j] = first.setdefault((type(e), e), j)
            except TypeError:                       # an element holding an array: by identity
                reps[j] = first.setdefault(id(e), j)
        return reps

    def point_transfer(self, j, w):
        """Undamped transfer matrix of point element ``j`` (identity for a support or a pure
        damper: a support's rows are written by :meth:`band`)."""
        e = self.undamped[j]
        if e is None or e.fixed_components(self.kind):
            return np.broadcast_to(np.eye(self.s), np.shape(w) + (self.s, self.s))
        return e.transfer(w, self.kind)

    def step_matrices(self, w, points=None):
        """Unscaled transfer matrix of every step, shape ``w.shape + (n_steps, s, s)``.

        The matrices of all member pieces are computed in one vectorised call per layout;
        ``points`` (:meth:`point_matrices` at ``w``) when the caller has them already.
        """
        w = np.asarray(w, float)
        if points is None:
            points = self.point_matrices(w)
        if self._plan is None:
            self._plan = self._step_plan()
        plan, single, multi, at_points = self._plan
        out = np.empty(w.shape + (len(self.steps), self.s, self.s))
        # the distinct member matrices (a chain of equal beams: one), indexed per piece
        Uu = unique_transfer(plan, self.kind, w) if plan else None
        where = plan[0] if plan else None
        if single[0].size:                              # steps of one member piece
            out[..., single[0], :, :] = Uu[..., where[single[1]], :, :]
        for k, j in at_points:
            out[..., k, :, :] = points[j]
        for ks, parts in multi:                         # steps of several pieces, each
            U = None                                    # distinct sequence once
            for i, j in parts:
                Uj = Uu[..., where[i], :, :] if i is not None else points[j]
                U = Uj if U is None else Uj @ U
            out[..., ks, :, :] = U[..., None, :, :]
        return out

    def _step_plan(self):
        """How :meth:`step_matrices` fills its steps (computed once): the member pieces'
        :func:`~vibkit.mstmm.members.transfer_plan`, the steps of one member piece with
        its index, the steps of several pieces, and the steps of one point element."""
        els = self.chain.elements
        cont = self.member_pieces()
        index = {(c[0], c[1]): i for i, c in enumerate(cont)}
        plan = transfer_plan([els[c[2]] for c in cont], [c[4] for c in cont], self.kind) if cont else None
        single_k, single_i, multi, at_points = [], [], {}, []
        where = plan[0] if plan else None
        for k, st in enumerate(self.steps):
            parts = [(index.get((k, q)), j) for q, (j, _, _, _) in enumerate(st)]
            if len(parts) > 1:
                # steps whose pieces are equal one by one have one product
                key = tuple(("m", int(where[i])) if i is not None else ("p", self._point_reps[j])
                            for i, j in parts)
                multi.setdefault(key, ([], parts))[0].append(k)
            elif parts[0][0] is not None:
                single_k.append(k)
                single_i.append(parts[0][0])
            else:
                at_points.append((k, parts[0][1]))
        multi = [(np.array(ks, int), parts) for ks, parts in multi.values()]
        return plan, (np.array(single_k, int), np.array(single_i, int)), multi, at_points

    # -- the matrix ---------------------------------------------------------------------
    def _held(self, k):
        """``(held component, its force row)`` of a support at step ``k`` (passive ones left out)."""
        j = self.steps[k][0][0]
        kd = KIND[self.kind]
        return [(c, kd.conjugate[c]) for c in self.chain.elements[j].fixed_components(self.kind)
                if (j, c) not in self.passive]

    def band(self, w, *, row_log: bool = False, points=None, sig=None):
        """Band storage of the scaled multiple-shooting matrix at frequencies ``w`` (1-D).

        The rows are equilibrated (divided by their largest entry); with ``row_log=True``
        the sum of the logarithms of those factors is returned too, shape ``w.shape``.
        ``points``, ``sig``: :meth:`point_matrices` and :meth:`scales` at ``w``, when the
        caller has them.
        """
        w = np.asarray(w, float)
        s, h, N = self.s, self.h, self.N
        l, u = h + s - 1, s + h - 1
        kd = KIND[self.kind]
        if sig is None:
            sig = self.scales(w)                        # (nw, n_st, s)
        Ab = np.zeros(w.shape + (N, l + u + 1))
        for r, c in enumerate(kd.boundaries[self.chain.left]):
            Ab[:, r, l + c - r] = 1.0
        n_steps = len(self.steps)
        Us = sig[:, 1:, :, None] * self.step_matrices(w, points) / sig[:, :-1, None, :]
        # step k, row i: -Us[k][i, :] on z_k and 1 on z_{k+1}[i]; in band columns the offsets
        # do not depend on k (row h + s k + i, column s k + c -> band position l - h - i + c)
        steps = Ab[:, h:h + s * n_steps].reshape(w.shape + (n_steps, s, l + u + 1))
        for i in range(s):
            steps[:, :, i, l - h - i:l - h - i + s] = -Us[:, :, i, :]
            steps[:, :, i, l + s - h] = 1.0
        for k, held in self._held_rows:                 # held displacement at the support = 0
            for f, c in held.items():
                steps[:, k, f, :] = 0.0
                steps[:, k, f, l - h - f + c] = 1.0
        for r, c in enumerate(kd.boundaries[self.chain.right]):
            row = N - h + r
            Ab[:, row, l + (N - s + c) - row] = 1.0
        # row equilibration (a positive factor per row: roots, signs and null space unchanged)
        rmax = np.abs(Ab).max(axis=-1, keepdims=True)
        Ab /= rmax
        if row_log:
            return Ab, l, u, np.log(rmax[..., 0]).sum(axis=-1)
        return Ab, l, u

    def log_characteristic(self, w):
        """``(sign, log|f|)`` of the characteristic function ``f = det A / G`` at frequencies
        ``w`` (1-D, checked by the caller): the signs of ``det A`` (the row factors and
        ``G`` are positive), the smooth, O(1) values of
        :func:`~vibkit.mstmm.characteristic` (the row factors multiplied back, the envelope
        :meth:`log_envelope` divided out)."""
        w = np.asarray(w, float)
        points, sig = self.point_matrices(w), self.scales(w)
        Ab, l, u, rows = self.band(w, row_log=True, points=points, sig=sig)
        sg, ld = banded_slogdet(Ab, l, u)
        return sg, ld + rows - self.log_envelope(w, points, sig)

    def log_envelope(self, w, points=None, sig=None):
        r"""``log G(omega)`` of :func:`~vibkit.mstmm.characteristic`, shape ``w.shape``:
        ``G = cosh(sum of the bending fields' lambda) / 2`` times
        ``prod sqrt(1 + ||P_j - I||_F^2)`` over the point elements' scaled matrices ``P_j``
        (wave fields oscillate and need no factor)."""
        w = np.asarray(w, float)
        lam = self._bending_rate * np.sqrt(w)
        g = np.logaddexp(lam, -lam) - np.log(4.0)          # log(cosh / 2), no overflow
        if not self._envelope_points:
            return g
        if points is None:
            points = self.point_matrices(w)
        if sig is None:
            sig = self.scales(w)
        eye = np.eye(self.s)
        for k, ref, j, times in self._envelope_points:
            sc = sig[..., k, :] if k is not None else self._member_scales(ref, w)
            P = sc[..., :, None] * points[j] / sc[..., None, :]
            g = g + times * (0.5 * np.log1p(((P - eye) ** 2).sum(axis=(-2, -1))))
        return g

    def _envelope_groups(self):
        """``(station, member, element, times)`` of the point elements in the envelope, each
        scaled by the fields of its nearest member (by element index; None without members:
        the element's own station): ``station`` is a station scaled alike (its scales are
        those numbers), or None when no station is (then the member's scales are computed).
        Equal elements scaled alike are one entry, counted ``times``."""
        unique = {e: u for u, e in enumerate(self._ref_unique)}
        station_of = {}
        for k, u in enumerate(self._ref_index):
            station_of.setdefault(int(u), k)
        groups = {}
        for k, st in enumerate(self.steps):
            for j, _, ell, _ in st:
                e = self.undamped[j]
                if ell or e is None or e.fixed_components(self.kind):
                    continue
                if self._member_indices:
                    ref = self._nearest_member(j)
                    u = unique.get(ref)
                    at = station_of.get(u) if u is not None else None
                else:                              # every point element has its own station
                    ref, at = None, k
                key = (self._point_reps[j], at if at is not None else ref)
                k0, r0, j0, n = groups.get(key, (at, ref, j, 0))
                groups[key] = (k0, r0, j0, n + 1)
        return list(groups.values())

    # -- null vectors ---------------------------------------------------------------------
    def residuals(self, w: float, Z: np.ndarray) -> np.ndarray:
        """Relative residuals ``|A z| / (max|A| |z|)`` of unscaled station states ``Z`` (m, n_st, s)."""
        Ab, l, u = self.band(np.array([float(w)]))
        Ab = Ab[0]
        N = self.N
        sig = self.scales(np.array([float(w)]))[0]
        X = (Z * sig[None]).reshape(Z.shape[0], N)
        Xp = np.zeros((Z.shape[0], N + l + u))
        Xp[:, l:l + N] = X
        # (A x)[r] = sum_k Ab[r, k] x[r - l + k]
        idx = np.arange(N)[:, None] + np.arange(l + u + 1)[None, :]
        y = np.einsum("rk,mrk->mr", Ab, Xp[:, idx])
        return np.linalg.norm(y, axis=1) / (np.abs(Ab).max() * np.linalg.norm(X, axis=1))

    def null_states(self, w: float, m: int = 1, *, rng_seed: int = 0) -> np.ndarray:
        """Unscaled states at every station spanning the ``m``-dim null space at ``w``.

        Inverse iteration on ``A^T A`` of the scaled matrix ``A`` (a banded LU with partial
        pivoting of ``A`` and of ``A^T``): it converges to the right singular vectors of the
        smallest singular values, monotonically, whatever the Jordan structure of ``A`` at
        its zero eigenvalue (plain inverse iteration on a non-normal ``A`` can alternate
        between the null vector and a vector 1e-5 off: measured on a rigid bar on two
        ground springs).  Returns an array ``(m, n_st, s)``.
        """
        from scipy.linalg import LinAlgError, qr, solve_banded

        Ab, l, u = self.band(np.array([float(w)]))
        Ab = Ab[0]
        N = self.N
        # LAPACK band layout: ab[u + r - c, c] = A[r, c]; abT the same of A^T (bandwidths swapped)
        ab = np.zeros((l + u + 1, N))
        abT = np.zeros((l + u + 1, N))
        for k in range(l + u + 1):
            off = k - l                                 # c = r + off
            r = np.arange(max(0, -off), min(N, N - off))
            ab[u - off, r + off] = Ab[r, k]
            abT[l + off, r] = Ab[r, k]                  # A^T[r + off, r] = A[r, r + off]
        norm = np.abs(Ab).max()
        rng = np.random.default_rng(rng_seed)
        X = rng.standard_normal((N, m))
        shift, done = 0.0, 0
        while done < 3:
            try:
                a_, t_ = ab.copy(), abT.copy()
                a_[u] += shift
                t_[l] += shift
                Y = solve_banded((l, u), a_, solve_banded((u, l), t_, X, check_finite=False),
                                 check_finite=False)
            except (LinAlgError, ValueError):
                Y = None
            if Y is None or not np.all(np.isfinite(Y)):
                if shift > 1e-6 * norm:                 # pragma: no cover - a regular shift always works
                    raise ModelError(f"no null vector of the shooting matrix at {w:.10g} rad/s: "
                                     "its LU failed for every diagonal shift up to 1e-6")
                shift = 1e-14 * norm if shift == 0 else shift * 10
                continue
            X, _ = qr(Y, mode="economic")
            done += 1
        sig = self.scales(np.array([float(w)]))[0]        # (n_st, s)
        return X.T.reshape(m, self.n_st, self.s) / sig[None]


def _isotropic_groups(kind):
    """Sets of state components that a member rotation mixes (planar: X, Y and Qx, Qy)."""
    R = rotation(1.0, kind) != 0
    groups, seen = [], set()
    for i in range(R.shape[0]):
        if i in seen:
            continue
        g = sorted(set(np.flatnonzero(R[i] | R[:, i])) | {i})
        seen.update(g)
        if len(g) > 1:
            groups.append(tuple(int(c) for c in g))
    return tuple(groups)


def _undamped(e, kind):
    """The element without its dampers; None for a pure damper (every spring row k = 0)."""
    rows = () if e.is_member else e.springs(kind)
    if not any(c for _, _, c, _ in rows):
        return e
    if all(k == 0.0 for _, k, _, _ in rows):
        return None
    return replace(e, c=0.0)


def _point_references(chain):
    """Reference stiffness, inertia and length ``(k, m, L)`` of stations without a member.

    Dimensionally consistent, so the scaled system is the same in every unit system: the
    stiffness acts on the translations (``Kind.translations``: N/m of springs and ground
    springs; rotational springs divided by the length squared; torsional chains: N m/rad),
    the inertia is a mass (a disk's J in torsion) and the length is the median distance
    between a rigid body's points, else a radius of gyration sqrt(J/m), else
    sqrt(k_theta/k).  Medians of the chain's own values (springs from ``springs``, inertia
    from the weights of ``mass_factors`` whose rows move a translation); a missing reference
    follows from the others (omega = 1 rad/s only when the chain has no stiffness or no
    inertia at all: then it has no elastic mode).
    """
    kind = chain.kind
    prim = KIND[kind].translations
    med = (lambda v: float(np.median(v)) if v else None)
    k_tr, k_rot, masses, inertias, lengths = [], [], [], [], []
    for e in chain.elements:
        if e.is_member:
            continue
        for comp, k, _, _ in e.springs(kind):
            if k > 0:
                (k_tr if comp in prim else k_rot).append(k)
        mf = e.mass_factors(kind)
        if mf is not None:
            W, C = mf
            for wi, row in zip(W, C):
                if wi > 0:
                    (masses if any(row[c] for c in prim) else inertias).append(float(wi))
        span = float(np.hypot(*e.span(kind)))
        if span > 0:
            lengths.append(span)
    k_tr, k_rot, m, J, L = med(k_tr), med(k_rot), med(masses), med(inertias), med(lengths)
    if L is None and J is not None and m is not None:
        L = float(np.sqrt(J / m))
    if L is None and k_rot is not None and k_tr is not None:
        L = float(np.sqrt(k_rot / k_tr))
    if L is None:
        L = 1.0                       # no length scale at all: translations and rotations never interact
    if k_tr is None and k_rot is not None:
        k_tr = k_rot / L**2
    if k_tr is None:
        k_tr = m if m is not None else 1.0
    if m is None:
        m = k_tr
    return k_tr, m, L
