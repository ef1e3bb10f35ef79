r"""The exact dynamic stiffness ``K(omega)`` of a chain, assembled element by element.

:class:`DynamicStiffness` is the engine behind the Wittrick-Williams count
(:mod:`vibkit.mstmm.count`): it builds ``K(omega)`` of any chain kind from the element
protocol (:class:`~vibkit.mstmm.base.Element`) in named phases,

1. **numbering** (:class:`~vibkit.mstmm.dofs.PointDofs`): the displacement components of
   every point as exact combinations of degrees of freedom (DOFs), from the elements' ties.
   Consecutive members with the same ``e.identity(kind)`` (a beam cut into 100 equal
   elements) are one uniform member, split into pieces with frequency parameter ``beta l``
   (``kappa l``) at most :data:`LAMBDA_CAP` at the design frequency (exact members, so this
   changes no frequency; it keeps every entry bounded and every member pole out of range);
2. **constraints**: boundaries and supports substituted exactly (same class;
   :func:`~vibkit.mstmm.dofs.redundant_supports`);
3. **members**: pieces and their lengths, checked to be representable;
4. **bandwidth** of the DOFs every element couples;
5. **assembly**: springs (``e.springs(kind)``) and masses (``e.mass_factors(kind)``, ``M =
   C^T diag(W) C``) once, members at every ``omega`` (:func:`~vibkit.mstmm.members.piece_stiffness`);
6. **deflation** of the free motions (:mod:`vibkit.mstmm.rigid`) with exact ``K R``;
7. **rest check** (:meth:`DynamicStiffness.check_rest`).

Deflation: in the congruent basis ``[e_d (d not in P), R]`` (``R`` the free motions, ``P``
as many DOFs fixing them) the dynamic stiffness is the banded ``K`` with the DOFs ``P``
removed, bordered by ``K R`` and ``R^T K R``, and ``K R`` is computed element by element
from exact expressions: members moved rigidly store no strain energy, their end forces are
the series below (:func:`~vibkit.mstmm.members.piece_rigid_forces`), exactly zero at rest;
masses give ``-omega^2 M R``, ground springs ``k d``, connection springs nothing (a rigid
motion does not stretch them).  So the rigid block is ``-omega^2 M_R + O(omega^4)`` at
every ``omega > 0`` and a ground spring of any stiffness acts exactly.

Member series.  Beam (DOFs ``[Y_I, Theta_I, Y_O, Theta_O]``, ``lambda = beta l``)::

    K = EI [[ k11/l^3,  k12/l^2,  k13/l^3,  k14/l^2],
            [ k12/l^2,  k22/l,   -k14/l^2,  k24/l  ],
            [ k13/l^3, -k14/l^2,  k11/l^3, -k12/l^2],
            [ k14/l^2,  k24/l,   -k12/l^2,  k22/l  ]]

(``12, 6, -12, 6, 4, 2`` at ``lambda = 0``).  A rigid motion of the member, translation
``t = [1, 0, 1, 0]`` or rotation about its input ``rho = [0, 1, l, 1]``, gives ``K t, K rho
= O(lambda^4)``: formed from the entries they would be differences of O(1) numbers; here they
come from their own power series, exact to rounding relative to themselves and exactly zero
at ``omega = 0``.  Rod or shaft (``S = EA`` or ``GJ``, ``theta = kappa l``): ``K = S/(l sinc
theta) [[cos theta, -1], [-1, cos theta]]`` and ``K [1, 1] = -(S/l) (theta^2 / 2)
sinc^2(theta/2) / sinc(theta) [1, 1]``.

Examples
--------
>>> import numpy as np
>>> t0, t1, r0, r1, r2, r3 = beam_rigid_forces(np.array([0.0, 1e-4]))
>>> print(t0[0], r1[0])                          # exactly zero at rest
0.0 0.0
>>> print(f"{t0[1]:.12e}")          # K t ~ -omega^2 rhoA l / 2: half the mass at each end
-5.000000000000e-17
>>> from vibkit import mstmm as tm
>>> frame = tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=50.0, angle=np.pi / 2), tm.Support(),
...                   tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=50.0)], kind="planar", left="pinned")
>>> ds = DynamicStiffness(frame)     # DOFs Theta_0, Theta_1, (X, Y, Theta)_2; member 2 couples 1..4
>>> ds.N, ds.b, ds.n_rigid
(5, 3, 0)
>>> free = tm.Chain(frame.elements[2:], kind="planar", left="free", right="free")
>>> DynamicStiffness(free).n_rigid, int(DynamicStiffness(free).count(1e-9))     # ax, ay, c
(3, 3)
"""

from __future__ import annotations

from fractions import Fraction
from math import factorial

import numpy as np
from scipy import sparse

from ..errors import ModelError, ParameterError
from .inertia import bordered_ldl
from .dofs import PointDofs, redundant_supports
from .kinds import KIND
from .members import (distinct_pieces, piece_clamped_count, piece_phase, piece_rigid_forces,
                      piece_stiffness)
from .rigid import exact_rank, rigid_motions

__all__ = ["beam_stiffness_entries", "beam_rigid_forces", "wave_rigid_force", "DynamicStiffness", "chain_stiffness",
           "redundant_supports", "LAMBDA_CAP", "MAX_PIECE_LAMBDA", "REST_PIVOT_RTOL"]

#: Largest frequency parameter (beta l or kappa l) of an internal piece at the design frequency.
LAMBDA_CAP = 3.0
#: Largest frequency parameter of a member piece at which the count is evaluated: 2^40
#: (its rounding, 2^40 eps ~ 2e-4, stays far below pi).
MAX_PIECE_LAMBDA = 2.0**40
#: A pivot of K(0) (rigid motions deflated) is certainly positive when it exceeds this times
#: (bandwidth + 1) times its diagonal entry: the rounding bound of a banded L D L^T of a positive
#: definite matrix is 2 (b + 1) eps K_ii; 8x margin.
REST_PIVOT_RTOL = 16 * np.finfo(float).eps


# -- member series ------------------------------------------------------------------------
#: lambda up to which the beam functions use their power series.
SERIES_MAX = 2.0
_NT = 12


def _coefficients(term) -> np.ndarray:
    """Series coefficients ``term(k)`` (exact rationals) for k = 0 .. _NT-1, as floats."""
    return np.array([float(term(k)) for k in range(_NT)])


def _horner(coef: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Series with coefficients ``coef`` (``(n,)``, or ``(m, n)`` for m series at once:
    shape ``(m,) + mu.shape``) at ``mu``, by Horner."""
    coef = np.asarray(coef)
    c = coef.reshape(coef.shape[:-1] + (1,) * mu.ndim + coef.shape[-1:])
    out = np.broadcast_to(c[..., -1], coef.shape[:-1] + mu.shape).copy()
    for k in range(coef.shape[-1] - 2, -1, -1):
        out *= mu
        out += c[..., k]
    return out


def _f(n: int) -> Fraction:
    return Fraction(1, factorial(n))


_ALT = {j: _coefficients(lambda k, j=j: (-4) ** k * _f(4 * k + j)) for j in range(1, 5)}
_POS = {j: _coefficients(lambda k, j=j: _f(4 * k + j)) for j in range(1, 4)}
# rigid-motion combinations: 2 c4 (k11 + k13), 2 c4 (k12 - k14) and the rows of 2 c4 K rho
# (l-scaled), each series starting at mu^1 (the mu^0 terms cancel exactly)
_RIGID = {
    "t0": _coefficients(lambda k: ((-4) ** k - 1) * _f(4 * k + 1)),
    "t1": _coefficients(lambda k: ((-4) ** k - 1) * _f(4 * k + 2)),
    "r0": _coefficients(lambda k: ((-4) ** k + 1) * _f(4 * k + 2) - _f(4 * k + 1)),
    "r1": _coefficients(lambda k: (2 * (-4) ** k + 1) * _f(4 * k + 3) - _f(4 * k + 2)),
    "r2": _coefficients(lambda k: (-4) ** k * _f(4 * k + 1) - ((-4) ** k + 1) * _f(4 * k + 2)),
    "r3": _coefficients(lambda k: (2 * (-4) ** k + 1) * _f(4 * k + 3) - (-4) ** k * _f(4 * k + 2)),
}


_ENTRY_SERIES = np.stack([_ALT[1], _ALT[2], _ALT[3], _ALT[4], _POS[1], _POS[2], _POS[3]])
_RIGID_SERIES = np.stack([_RIGID[k][1:] for k in ("t0", "t1", "r0", "r1", "r2", "r3")])


def beam_stiffness_entries(lam):
    """Dimensionless dynamic-stiffness functions of a beam member, stable for every lambda.

    Returns ``(k11, k12, k13, k14, k22, k24, d)`` (module docstring) and ``d`` of the sign
    of ``1 - cosh(lambda) cos(lambda)``.  Power series below ``lambda = 2``; beyond, every
    closed form is divided by ``cosh(lambda)`` so nothing overflows.
    """
    lam = np.asarray(lam, dtype=float)
    small = lam <= SERIES_MAX
    mu = np.where(small, lam, 0.0) ** 4
    a1, a2, a3, c4, p1, p2, p3 = _horner(_ENTRY_SERIES, mu)
    out_s = (a1 / (2 * c4), a2 / (2 * c4), -p1 / (2 * c4), p2 / (2 * c4), a3 / c4, p3 / (2 * c4), c4)
    if np.all(small):
        return out_s
    L = np.where(small, 3.0, lam)
    c, s, th = np.cos(L), np.sin(L), np.tanh(L)
    e = np.exp(-L)
    sech = 2 * e / (1 + e * e)
    D = sech - c
    L2, L3 = L * L, L * L * L
    out_l = (L3 * (c * th + s) / D, L2 * s * th / D, -L3 * (s * sech + th) / D,
             L2 * (1 - c * sech) / D, L * (s - c * th) / D, L * (th - s * sech) / D, D)
    return tuple(np.where(small, a, b) for a, b in zip(out_s, out_l))


def beam_rigid_forces(lam):
    """End forces of a beam member moved rigidly, dimensionless: ``(t0, t1, r0, r1, r2, r3)``.

    ``K t = EI/l^3 [t0, t1 l, t0, -t1 l]`` (translation ``t = [1, 0, 1, 0]``) and
    ``K rho = EI [r0/l^2, r1/l, r2/l^2, r3/l]`` (rotation about the input, ``rho = [0, 1, l,
    1]``); every function is ``O(lambda^4)`` and exactly 0 at ``lambda = 0``.
    """
    lam = np.asarray(lam, dtype=float)
    small = lam <= SERIES_MAX
    mu = np.where(small, lam, 0.0) ** 4
    two_c4 = 2 * _horner(_ALT[4], mu)
    out_s = tuple(mu * r / two_c4 for r in _horner(_RIGID_SERIES, mu))
    if np.all(small):
        return out_s
    k11, k12, k13, k14, k22, k24, _ = beam_stiffness_entries(np.where(small, 3.0, lam))
    out_l = (k11 + k13, k12 - k14, k12 + k13 + k14, k22 - k14 + k24, k11 - k12 - k14, k24 - k12 + k22)
    return tuple(np.where(small, a, b) for a, b in zip(out_s, out_l))


def wave_rigid_force(theta):
    """``(l / S) K [1, 1]`` of a rod or shaft member: ``-(theta^2/2) sinc^2(theta/2) / sinc(theta)``."""
    theta = np.asarray(theta, dtype=float)
    return -0.5 * theta**2 * np.sinc(theta / (2 * np.pi)) ** 2 / np.sinc(theta / np.pi)


_ZERO = Fraction(0)


# -- the engine ---------------------------------------------------------------------------------
def chain_stiffness(chain) -> "DynamicStiffness":
    """``DynamicStiffness(chain, 0.0)`` (one piece per member: the count's model), built once
    per chain (:meth:`~vibkit.mstmm.Chain.setup_cache`): its numbering, assembly maps,
    deflation and rest check depend on the chain alone.  A chain that fails them raises
    every time (nothing is cached)."""
    cache = chain.setup_cache()
    ds = cache.get("stiffness")
    if ds is None:
        ds = cache["stiffness"] = DynamicStiffness(chain, 0.0)
    return ds


class DynamicStiffness:
    """The exact dynamic stiffness ``K(omega)`` of a chain (phases: module docstring).

    Parameters
    ----------
    chain : Chain
    omega_design : float
        Members are split so that every piece has ``beta l`` (``kappa l``) at most
        :data:`LAMBDA_CAP` at this frequency [rad/s]; ``0`` keeps one piece per member.

    Raises
    ------
    ModelError
        A rigid motion without inertia (:func:`~vibkit.mstmm.rigid.rigid_motions`), a member
        stiffness outside the double range, or a static stiffness whose positive
        definiteness (rigid motions removed) double precision cannot confirm (:meth:`check_rest`).
    """

    def __init__(self, chain, omega_design: float = 0.0):
        self.chain, self.kind = chain, chain.kind
        self.nc = KIND[chain.kind].nc
        self.motions = rigid_motions(chain)
        self.dofs = PointDofs(chain, self._splitter(float(omega_design)))
        self.N = self.dofs.N
        self._members()
        self._collect()
        self._bandwidth()
        self._assemble()
        self._deflation()
        self.check_rest()

    @property
    def n_rigid(self) -> int:
        """Number of rigid-body modes (structural, :func:`~vibkit.mstmm.rigid.rigid_motions`)."""
        return self.motions.n_rigid

    @property
    def redundant_supports(self) -> dict:
        """:func:`redundant_supports` of the chain."""
        return self.dofs.redundant

    def mass_rank(self) -> int:
        """:meth:`PointDofs.mass_rank`."""
        return self.dofs.mass_rank()

    # -- phases ------------------------------------------------------------------------------
    def _splitter(self, omega_design):
        els, kind = self.chain.elements, self.kind

        def split(j):
            key = els[j].identity(kind)
            run = j + 1
            while run < len(els) and els[run].is_member and els[run].identity(kind) == key:
                run += 1
            length = float(sum(els[i].L for i in range(j, run)))
            lam = float(piece_phase([els[j]], np.array([length]), omega_design, kind)[0])
            return run, max(1, int(np.ceil(lam / LAMBDA_CAP)))
        return split

    def _members(self):
        """Phase 3: the member of every piece, its length and mass per length; the stiffness
        of every field (``S/l^3`` bending, ``S/l`` wave) must be a normal double."""
        els, pieces = self.chain.elements, self.dofs.pieces
        self.members = [els[p[0]] for p in pieces]
        self.ell = np.array([p[3] for p in pieces])
        fields = {j: els[j].fields(self.kind) for j in {p[0] for p in pieces}}
        self._rho = np.array([max(f.rho for f in fields[p[0]]) for p in pieces])
        # equal pieces (equal members, equal lengths: a beam cut evenly, [beam] * 100) share
        # their frequency-dependent functions: computed once per distinct piece
        self._u_where, rep = distinct_pieces(self.members, self.ell)
        self._u_members = [self.members[i] for i in rep]
        self._u_ell, self._u_rho = self.ell[rep], self._rho[rep]
        self._u_times = np.bincount(self._u_where, minlength=rep.size).astype(np.int64)
        for (j, _, _, ell) in pieces:
            for f in fields[j]:
                power = 3 if f.law == "bending" else 1
                lg = np.log10(f.S) - power * np.log10(ell)
                if abs(lg) > 300:
                    what = "EI/L^3" if f.law == "bending" else ("GJ/L" if self.kind == "torsional" else "EA/L")
                    raise ModelError(
                        f"element {j} ({type(els[j]).__name__}): its stiffness {what} = 10^{lg:.0f} is "
                        "outside the range double precision can work with (10^-300 .. 10^300); "
                        "express the chain's lengths, masses and times in other units")

    def _collect(self):
        """Phase 5 (first part): what the point elements contribute, constant stiffness blocks
        ``(locations, matrix)`` from ``e.springs(kind)`` and masses ``(node, M)`` from
        ``e.mass_factors(kind)``; the DOF locations of every member piece."""
        nc, kind, els = self.nc, self.kind, self.chain.elements
        self._piece_locs = [[(na, c) for c in range(nc)] + [(nb, c) for c in range(nc)]
                            for (_, na, nb, _) in self.dofs.pieces]
        self.springs, self.grounds, self.masses = [], [], []
        for j, a, out in self.dofs.points:
            e = els[j]
            for comp, k, _, ground in e.springs(kind):
                if ground and k > 0:
                    self.grounds.append((a, comp, k))
                elif not ground:
                    self.springs.append(([(a, comp), (out, comp)], k * np.array([[1.0, -1.0], [-1.0, 1.0]])))
            mf = e.mass_factors(kind)
            if mf is not None:
                W, C = mf
                self.masses.append((a, C.T @ (W[:, None] * C)))

    def _blocks(self):
        """Every constant stiffness block as ``(locations, matrix)``: springs, ground springs."""
        yield from self.springs
        for n_, comp, k in self.grounds:
            yield [(n_, comp)], np.array([[k]])

    def _bandwidth(self):
        """Phase 4: the largest DOF distance any element couples."""
        locs = self._piece_locs + [lc for lc, _ in self._blocks()]
        locs += [[(n_, c) for c in range(self.nc)] for n_, _ in self.masses]
        b = 0
        for lc in locs:
            ds = [d for (n_, c) in lc for d in self.dofs.exprs[n_][c]]
            if ds:
                b = max(b, max(ds) - min(ds))
        self.b = b

    def _band_map(self, locs):
        """``(source, band position, coefficient)`` of the lower-band entries of ``T^T k T``
        for a local matrix ``k`` on ``locs`` (source ``i * m + j`` indexes ``k.ravel()``)."""
        width, m = self.b + 1, len(locs)
        ex = [self.dofs.exprs[n_][c] for n_, c in locs]
        src, pos, val = [], [], []
        for i in range(m):
            for jj in range(m):
                for da, va in ex[i].items():
                    for db, vb in ex[jj].items():
                        if da >= db:
                            src.append(i * m + jj)
                            pos.append(da * width + (da - db))
                            val.append(va * vb)
        return np.array(src, int), np.array(pos, int), np.array(val, float)

    def _assemble(self):
        """Phase 5: constant stiffness and mass bands; the map from piece matrices to the band
        (``T^T k T`` of every block through the exact DOF expressions)."""
        size = self.N * (self.b + 1)
        self._Kc, self._Mc = np.zeros(size), np.zeros(size)
        for locs, k in self._blocks():
            src, pos, val = self._band_map(locs)
            np.add.at(self._Kc, pos, k.ravel()[src] * val)
        for n_, M in self.masses:
            src, pos, val = self._band_map([(n_, c) for c in range(self.nc)])
            np.add.at(self._Mc, pos, M.ravel()[src] * val)
        mm = (2 * self.nc) ** 2
        rows, cols, vals = [], [], []
        for p, locs in enumerate(self._piece_locs):
            src, pos, val = self._band_map(locs)
            rows.append(p * mm + src)
            cols.append(pos)
            vals.append(val)
        cat = (lambda v, t: np.concatenate(v) if v else np.zeros(0, t))
        self._S_pieces = sparse.csr_matrix((cat(vals, float), (cat(rows, int), cat(cols, int))),
                                           shape=(max(1, len(self._piece_locs)) * mm, size))
        self._S_T = self._S_pieces.T.tocsr()            # band = S_T @ piece entries
        # the same map from the distinct pieces' entries: entry t of piece p is entry t of
        # its distinct piece u(p)
        P = len(self._piece_locs)
        if P:
            E = sparse.csr_matrix((np.ones(P * mm), (np.arange(P * mm),
                                   (self._u_where[:, None] * mm + np.arange(mm)).ravel())),
                                  shape=(P * mm, self._u_ell.size * mm))
            self._S_U = (self._S_T @ E).tocsr()
        self._m_max = float(np.abs(self._Mc).max(initial=0.0))

    def _rigid_values(self, node) -> list:
        """Exact displacement components at ``node`` of every free motion: ``[comp][motion]``."""
        if node not in self._rv:
            mot = self.motions
            x, y = self.dofs.pos[node]
            rows = KIND[self.kind].rigid_rows(x - mot.ref[0], y - mot.ref[1])
            self._rv[node] = [[sum((r * v for r, v in zip(row, vec)), _ZERO) for vec in mot.free]
                              for row in rows]
        return self._rv[node]

    def _deflation(self):
        """Phase 6: free motions R (N x r_f), the DOFs P that fix them, and the exact data of K R."""
        mot, N, nc = self.motions, self.N, self.nc
        rf = mot.n_free if N else 0
        self.n_free = rf
        if not rf:
            return
        self._rv = {}
        exact = [self._rigid_values(n_)[c] for (n_, c) in self.dofs.origin]
        P, rows = [], []                    # the first DOFs whose rows of R are independent
        for d in range(N):
            if exact_rank([dict(enumerate(r)) for r in rows + [exact[d]]]) > len(rows):
                P.append(d)
                rows.append(exact[d])
                if len(P) == rf:
                    break
        self.P = P
        self._R = np.array([[float(v) for v in r] for r in exact])
        keep = np.ones((N, self.b + 1))
        for p in P:
            keep[p, :] = 0.0
            for d in range(1, self.b + 1):
                if p + d < N:
                    keep[p + d, d] = 0.0
        self._keep = keep
        self._unit = np.zeros((N, self.b + 1))
        self._unit[P, 0] = 1.0
        self._nonP = np.ones(N)
        self._nonP[P] = 0.0

        def forces(n_, c, f):
            """Generalised forces on the DOFs of a force ``f`` (r_f,) on component c at n_."""
            out = np.zeros((N, rf))
            for d, v in self.dofs.exprs[n_][c].items():
                out[d] += v * f
            return out

        values = {}
        for n_ in {g[0] for g in self.grounds} | {m[0] for m in self.masses} | {p[1] for p in self.dofs.pieces}:
            values[n_] = np.array([[float(v) for v in row] for row in self._rigid_values(n_)])
        self._KgR = sum((forces(n_, c, k * values[n_][c]) for n_, c, k in self.grounds), np.zeros((N, rf)))
        self._MR = np.zeros((N, rf))
        for n_, M in self.masses:
            f = M @ values[n_]
            for c in range(nc):
                self._MR += forces(n_, c, f[c])
        if self.dofs.pieces:
            m = 2 * nc
            r_, c_, v_ = [], [], []
            for p, locs in enumerate(self._piece_locs):
                for i, (n_, c) in enumerate(locs):
                    for d, v in self.dofs.exprs[n_][c].items():
                        r_.append(d)
                        c_.append(p * m + i)
                        v_.append(v)
            self._G = sparse.csr_matrix((v_, (r_, c_)), shape=(N, len(self._piece_locs) * m))
            self._d_in = np.stack([values[p[1]] for p in self.dofs.pieces])     # (P, nc, r_f)

    # -- frequency-dependent parts --------------------------------------------------------------
    def band(self, w):
        """Lower band of K(omega): shape ``w.shape + (N, b + 1)``, ``[..., r, d] = K[r, r - d]``."""
        w = np.asarray(w, float)
        out = np.broadcast_to(self._Kc, w.shape + self._Kc.shape) - (w**2)[..., None] * self._Mc
        if self.members:
            flat = piece_stiffness(self._u_members, self._u_ell, w, self.kind).reshape(-1, self._S_U.shape[1])
            out = out + (self._S_U @ flat.T).T.reshape(out.shape)
        return out.reshape(w.shape + (self.N, self.b + 1))

    def rigid_forces(self, w):
        """``K(omega) R`` from exact element expressions, shape ``w.shape + (N, r_f)``."""
        w = np.asarray(w, float)
        out = np.broadcast_to(self._KgR, w.shape + self._KgR.shape) - (w**2)[..., None, None] * self._MR
        if not self.members:
            return out
        loc = piece_rigid_forces(self.members, self.ell, w, self.kind, self._d_in)  # (..., P, m, r_f)
        flat = loc.reshape((-1, self._G.shape[1], self.n_free))                      # (nw, P m, r_f)
        add = self._G @ np.moveaxis(flat, 0, 1).reshape(self._G.shape[1], -1)        # (N, nw r_f)
        add = np.moveaxis(add.reshape(self.N, -1, self.n_free), 1, 0)
        return out + add.reshape(w.shape + (self.N, self.n_free))

    def clamped_count(self, w):
        """``J_0``: natural frequencies of the pieces with their ends clamped, strictly below
        ``w`` (:func:`~vibkit.mstmm.members.piece_clamped_count`), shape ``w.shape``."""
        w = np.asarray(w, float)
        if not self.members:
            return np.zeros(w.shape, np.int64)
        return piece_clamped_count(self._u_members, self._u_ell, w, self.kind).astype(np.int64) @ self._u_times

    def _factor(self, w):
        """Banded L D L^T of the deflated, bordered K(omega) (:func:`~vibkit.mstmm.inertia.bordered_ldl`).

        Returns ``(neg, piv, diag)``: negative pivots per frequency, all pivots (the N band
        pivots, the P ones equal to 1, then the r_f border pivots) and the diagonal entries
        they came from, shapes ``(nw,)``, ``(nw, N + r_f)``, ``(nw, N + r_f)``.
        """
        Kb = self.band(w)
        if not self.n_free:
            return bordered_ldl(Kb, None, None, 0, w)
        KR = self.rigid_forces(w)
        A = np.einsum("dc,wde->wce", self._R, KR)
        return bordered_ldl(Kb * self._keep + self._unit, KR * self._nonP[None, :, None],
                            0.5 * (A + np.swapaxes(A, 1, 2)), self.n_rigid, w)

    def negative_pivots(self, w):
        """s{K(omega)}: negative pivots of the deflated band L D L^T, shape ``w.shape``."""
        w = np.asarray(w, float)
        if self.N == 0:
            return np.zeros(w.shape, np.int64)
        return self._factor(w.ravel())[0].reshape(w.shape)

    def count(self, w):
        """Wittrick-Williams count ``J(omega) = J_0 + s{K}`` (strictly below), shape ``w.shape``.

        Raises
        ------
        ParameterError
            If ``omega`` is so large that the dynamic stiffness overflows double precision, or
            a piece's frequency parameter exceeds :data:`MAX_PIECE_LAMBDA`.
        """
        w = np.asarray(w, float)
        with np.errstate(over="ignore", invalid="ignore"):
            m_max = self._m_max
            bad = ~np.isfinite(w**2 * m_max if m_max > 0 else w**2)
            if self.members:
                lam = piece_phase(self._u_members, self._u_ell, w, self.kind)     # distinct pieces
                inertia = self._u_rho * self._u_ell * (w**2)[..., None]    # rho omega^2 l = S lambda^4 / l^3
                bad |= ~np.all(np.isfinite(lam) & np.isfinite(inertia), axis=-1)
                far = ~bad & np.any(lam > MAX_PIECE_LAMBDA, axis=-1)
                if far.any():
                    raise ParameterError(
                        f"omega = {float(w[far].flat[0]):.6g} rad/s is too large for this chain: "
                        f"a member's frequency parameter beta*l (kappa*l) there is "
                        f"{float(lam[far].max()):.3g}, above {MAX_PIECE_LAMBDA:.3g}, where its "
                        "rounding approaches pi and the count of the natural frequencies below "
                        "omega (about beta*l/pi per member) would not be exact")
            if bad.any():
                raise ParameterError(
                    f"omega = {float(w[bad].flat[0]):.6g} rad/s is too large for this chain: the "
                    "dynamic stiffness (omega^2 times a mass, or a member's EI beta^4 l) "
                    "overflows double precision")
            return self.clamped_count(w) + self.negative_pivots(w)

    def check_rest(self):
        """Phase 7: check ``J(omega -> 0+) = n_rigid``, the consistency of structure and arithmetic.

        At ``omega = 0`` the deflated factorisation must give exactly zero pivots for the
        rigid-body modes (their blocks vanish exactly) and, for every other DOF and for the
        soft directions, a pivot above its rounding level (:data:`REST_PIVOT_RTOL`); then for
        small ``omega > 0`` exactly the ``n_rigid`` rigid pivots ``-omega^2 m`` are negative.

        Raises
        ------
        ModelError
            If a pivot is at or below its rounding level: the chain's stiffnesses span more
            than double precision resolves (e.g. a spring 1e15 times stiffer or softer than
            the members it joins), so the count could not be trusted.
        """
        if self.N == 0:
            return
        _, piv, diag = self._factor(np.array([0.0]))
        piv, diag = piv[0], diag[0]
        N, rf, r = self.N, self.n_free, self.n_rigid
        rigid = np.zeros(N + rf, bool)
        rigid[N + rf - r:] = True
        if np.any(piv[rigid] != 0.0):              # pragma: no cover - would be a bug
            raise ModelError("internal inconsistency: a rigid-body block of K(0) is not exactly zero")
        nterms = np.where(np.arange(N + rf) < N, self.b + 1, N + rf)
        ok = piv[~rigid] > REST_PIVOT_RTOL * nterms[~rigid] * np.abs(diag[~rigid])
        if not np.all(ok):
            i = int(np.flatnonzero(~rigid)[np.flatnonzero(~ok)[0]])
            ratio = piv[i] / diag[i] if diag[i] else float("nan")
            where = (f"DOF {self._describe(i)}" if i < N else "a motion carried by ground springs only")
            raise ModelError(
                f"the count of natural frequencies cannot be trusted for this chain: the static "
                f"stiffness (its {r} rigid-body mode(s) removed) has a pivot of {ratio:.3g} "
                f"times its diagonal at {where}, which is at the rounding level of double "
                "precision: stiffnesses that differ by more than about 1e13 (a spring far "
                "stiffer or softer than the members it joins) cannot be resolved; make the "
                "joint rigid (one member) or the spring a Support/free end")

    def _describe(self, d):
        n_, c = self.dofs.origin[d]
        x, y = (float(v) for v in self.dofs.pos[n_])
        where = f"(x, y) = ({x:.6g}, {y:.6g}) m" if KIND[self.kind].planar else f"x = {x:.6g} m"
        return f"{KIND[self.kind].state_names[c]} at {where}"
