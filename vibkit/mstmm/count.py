r"""Exact dynamic stiffness of a chain and the Wittrick-Williams count of natural frequencies.

:func:`count_below` returns the *exact* number of natural frequencies strictly below a trial
``omega`` (rigid-body modes at 0 included for ``omega > 0``):

.. math::  J(\omega) = J_0(\omega) + s\{\mathbf K(\omega)\}

``K(omega)`` is the assembled exact dynamic stiffness of the chain (the end forces of every
member as exact functions of its end displacements, with no discretisation error) and
``s{K}`` the number of its negative eigenvalues, counted as the negative pivots of a banded
``L D L^T`` factorisation (Sylvester's law of inertia).  ``J_0`` adds, for every member, the
natural frequencies it has below ``omega`` when all its end displacements are clamped:

* Euler-Bernoulli member, ``lambda = beta l``, ``i = floor(lambda / pi)``:
  ``J_m = i - [1 - (-1)^i sgn(1 - cosh lambda cos lambda)] / 2``;
* rod or shaft member, ``kappa l``: the number of ``n pi`` strictly below ``kappa l``.

Why the count is exact (Wittrick and Williams 1971): the eigenvalues of ``K(omega)``
decrease monotonically with ``omega`` (``dK/domega`` is minus twice the kinetic-energy
matrix of the exact member modes), so one of them crosses zero from above exactly at each
natural frequency that involves the nodes, and ``J_0`` supplies the frequencies whose modes
vanish at every node; a member pole makes ``s`` drop by one exactly when ``J_0`` rises by one.
Because only *signs* of pivots are used, the result is an integer that needs no tolerance:
rounding can only move a count jump by the rounding error of the frequency itself.

Rigid-body modes are decided by structure (:mod:`vibkit.mstmm.rigid`), never by a small
number.  The *free* motions of the chain (rigid motions allowed by its boundaries and
supports, ``Y = a + b x``) are deflated exactly: in the congruent basis ``[e_d (d not in P),
R]`` (``R`` the free motions, ``P`` as many DOFs fixing them) the dynamic stiffness is the
banded ``K`` with the DOFs ``P`` removed, bordered by ``K R`` and ``R^T K R``, and ``K R`` is
computed element by element from exact expressions (members moved rigidly store no strain
energy: their end forces are the series of :mod:`~vibkit.mstmm.dynamic_stiffness`, exactly
zero at rest; masses give ``-omega^2 M R``; ground springs ``k Y``).  So the rigid block is
``-omega^2 M_R + O(omega^4)`` at every ``omega > 0`` and a ground spring of any stiffness
acts exactly: the count is ``n_rigid`` at ``omega -> 0+`` without any threshold.  That is
checked once per model (:meth:`DynamicModel.check_rest`): every other pivot of ``K(0)`` must
be positive above its rounding level, else a :class:`~vibkit.errors.ModelError` says the
stiffnesses span more than double precision resolves.

Nodes and degrees of freedom (DOFs) follow the chain: each connection point has the
displacements of its state (``Y, Theta`` transverse, one component otherwise).  Springs share
the passed component (a transverse :class:`~vibkit.mstmm.Spring` passes ``Theta``; a
:class:`~vibkit.mstmm.RotationalSpring` passes ``Y``), point elements share both, a rigid body
ties its output point to its input (``Y_O = Y_I + L Theta_I``), and boundaries and supports
remove DOFs by substitution.  Consecutive identical members joined directly (a beam cut
into 100 equal Beam elements) are one uniform member for the count; members are split
internally into pieces with ``lambda <= LAMBDA_CAP`` at the design frequency (exact members,
so this changes no frequency; it keeps every entry bounded and every member pole out of
range).  The count is exact for any piece length: ``J_0`` accounts for member poles.

Examples
--------
>>> from vibkit import mstmm as tm
>>> beam = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])        # cantilever, omega_1 = 3.516
>>> count_below(beam, [3.5, 3.6, 22.0, 22.1])
array([0, 1, 1, 2])
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ..errors import ModelError, ParameterError
from .dynamic_stiffness import (beam_rigid_forces, beam_stiffness_entries, check_piece_range, design_lambda,
                                mass_param, member_params, stiff_param, wave_rigid_force)
from .elements import (Beam, Disk, GroundSpring, LumpedMass, RigidBody, Rod, RotationalSpring, Shaft, Spring,
                       Support, frequencies)
from .inertia import bordered_ldl
from .rigid import exact_rank, mass_rank, positions, rigid_motions

__all__ = ["LAMBDA_CAP", "MAX_PIECE_LAMBDA", "REST_PIVOT_RTOL", "DynamicModel", "count_below"]

#: Largest frequency parameter (beta l or kappa l) of an internal piece at the design frequency.
LAMBDA_CAP = 3.0
#: Largest frequency parameter of a member piece at which the count is evaluated: 2^40
#: (its rounding, 2^40 eps ~ 2e-4, stays far below pi).
MAX_PIECE_LAMBDA = 2.0**40
#: A pivot of K(0) (rigid motions deflated) is certainly positive when it exceeds this times
#: (bandwidth + 1) times its diagonal entry: the rounding bound of a banded L D L^T of a positive
#: definite matrix is 2 (b + 1) eps K_ii; 8x margin.
REST_PIVOT_RTOL = 16 * np.finfo(float).eps
_BOUNDARY_ZERO = {"clamped": (0, 1), "pinned": (0,), "sliding": (1,), "free": ()}


class DynamicModel:
    """The exact dynamic-stiffness model of a chain (internal engine of count/eigen/augmented).

    Parameters
    ----------
    chain : Chain
    omega_design : float
        Beams, rods and shafts are split so that every piece has ``beta l`` (or
        ``kappa l``) at most :data:`LAMBDA_CAP` at this frequency [rad/s].  ``0`` keeps one
        piece per member.

    Raises
    ------
    ModelError
        A rigid motion without inertia (:func:`~vibkit.mstmm.rigid.rigid_motions`), or a
        static stiffness whose positive definiteness (rigid motions removed) double precision
        cannot confirm (:meth:`check_rest`).
    """

    def __init__(self, chain, omega_design: float = 0.0):
        self.chain = chain
        self.kind = chain.kind
        self.nc = nc = 2 if chain.kind == "transverse" else 1
        self.motions = rigid_motions(chain)
        exprs = []                     # per node, per component: {dof: Fraction coefficient}
        self.point_node = []
        node_X = []                    # exact axial position of each node
        origin = []                    # (node, component) at which each fresh DOF was created
        self.pieces = []               # (element index, node_a, node_b, x0, length)
        springs, grounds, masses = [], [], []   # (comp, na, nb, k) / (node, comp, k) / (node, M)
        supports = []
        one = Fraction(1)

        def new_node(X):
            exprs.append([{len(origin) + c: one} for c in range(nc)])
            origin.extend((len(exprs) - 1, c) for c in range(nc))
            node_X.append(X)
            return len(exprs) - 1

        X_pts = positions(chain)
        self.point_node.append(new_node(X_pts[0]))
        els = chain.elements
        j = 0
        while j < len(els):
            e = els[j]
            a = self.point_node[j]
            if isinstance(e, (Beam, Rod, Shaft)):
                # consecutive identical members joined directly are one uniform member
                run = j + 1
                while run < len(els) and type(els[run]) is type(e) and member_params(els[run]) == member_params(e):
                    run += 1
                L_run = float(sum(els[i].L for i in range(j, run)))
                lam = design_lambda(e, float(omega_design)) * L_run / e.L
                nsub = max(1, int(np.ceil(lam / LAMBDA_CAP)))
                ell = L_run / nsub
                prev = a
                for p in range(nsub):
                    nxt = new_node(X_pts[j] + (X_pts[run] - X_pts[j]) * (p + 1) / nsub)
                    self.pieces.append((j, prev, nxt, p * ell, ell))
                    prev = nxt
                self.point_node.extend([None] * (run - j - 1) + [prev])
                j = run
                continue
            elif isinstance(e, (Spring, RotationalSpring)):
                comp = 1 if (isinstance(e, RotationalSpring) and nc == 2) else 0
                out = new_node(X_pts[j + 1])
                for c in range(nc):
                    if c != comp:
                        exprs[out][c] = dict(exprs[a][c])
                springs.append((comp, a, out, e.k))
            elif isinstance(e, RigidBody):
                out = new_node(X_pts[j + 1])
                ya, ta = exprs[a]
                yo = dict(ya)
                for d, v in ta.items():
                    yo[d] = yo.get(d, 0) + Fraction(e.L) * v
                exprs[out] = [{d: v for d, v in yo.items() if v}, dict(ta)]
                m, J, aa = e.m, e.J, e.a
                masses.append((a, np.array([[m, m * aa], [m * aa, m * aa * aa + J]])))
            else:
                out = a
                if isinstance(e, LumpedMass):
                    masses.append((a, np.diag([e.m, e.J]) if nc == 2 else np.array([[e.m]])))
                elif isinstance(e, Disk):
                    masses.append((a, np.array([[e.J]])))
                elif isinstance(e, GroundSpring):
                    if e.k > 0:
                        grounds.append((a, 0, e.k))
                elif isinstance(e, Support):
                    supports.append((j, a))
                else:                                     # pragma: no cover - future elements
                    raise TypeError(f"element {j}: {type(e).__name__} is not supported by the count")
            self.point_node.append(out)
            j += 1

        # constraints (boundaries and supports), substituted in exact rational arithmetic, so
        # a constraint already implied by earlier ones is recognised exactly (no tolerance)
        zl = _BOUNDARY_ZERO[chain.left] if nc == 2 else ((0,) if chain.left == "clamped" else ())
        zr = _BOUNDARY_ZERO[chain.right] if nc == 2 else ((0,) if chain.right == "clamped" else ())
        cons = [(self.point_node[0], c) for c in zl] + [(self.point_node[-1], c) for c in zr]
        cons += [(n, 0) for (_, n) in supports]
        n_bc = len(cons) - len(supports)
        #: Support elements whose point is already fixed (by a boundary or another support)
        self.redundant_supports = set()
        for ic, (cn, cc) in enumerate(cons):
            con = dict(exprs[cn][cc])          # earlier substitutions are already in exprs
            if not con:
                if ic >= n_bc:
                    self.redundant_supports.add(supports[ic - n_bc][0])
                continue
            piv = max(con, key=lambda d: (abs(con[d]), d))
            cp = con.pop(piv)
            sub = {d: -v / cp for d, v in con.items()}
            for n_ in range(len(exprs)):
                for c in range(nc):
                    ex = exprs[n_][c]
                    if piv in ex:
                        coef = ex.pop(piv)
                        for d, v in sub.items():
                            nv = ex.get(d, 0) + coef * v
                            if nv:
                                ex[d] = nv
                            else:
                                ex.pop(d, None)
        used = sorted({d for ex in exprs for comp in ex for d in comp})
        renum = {d: i for i, d in enumerate(used)}
        self._exact = [[{renum[d]: v for d, v in comp.items()} for comp in ex] for ex in exprs]
        self.exprs = [[{d: float(v) for d, v in comp.items()} for comp in ex] for ex in self._exact]
        self.N = N = len(used)
        self.node_X = node_X
        self.node_x = np.array([float(x) for x in node_X])
        self.dof_origin = [origin[d] for d in used]

        # local blocks: list of (local comps [(node, comp)], ...)
        def dofs_of(locs):
            return sorted({d for (n_, c) in locs for d in self.exprs[n_][c]})

        blocks = []
        for (j, na, nb, x0, ell) in self.pieces:
            blocks.append([(na, 0), (na, 1), (nb, 0), (nb, 1)] if nc == 2 else [(na, 0), (nb, 0)])
        for (comp, na, nb, k) in springs:
            blocks.append([(na, comp), (nb, comp)])
        for (n_, comp, k) in grounds:
            blocks.append([(n_, comp)])
        for (n_, Mm) in masses:
            blocks.append([(n_, c) for c in range(Mm.shape[0])])
        b = 0
        for locs in blocks:
            ds = dofs_of(locs)
            if ds:
                b = max(b, ds[-1] - ds[0])
        self.b = b
        width = b + 1

        def scatter(locs, nsrc_offset, rows, cols, vals):
            """Entries of T^T k T in the lower band, for each local entry (i, j)."""
            m = len(locs)
            for i in range(m):
                ei = self.exprs[locs[i][0]][locs[i][1]]
                for jj in range(m):
                    ej = self.exprs[locs[jj][0]][locs[jj][1]]
                    src = nsrc_offset + i * m + jj
                    for da, va in ei.items():
                        for db, vb in ej.items():
                            if da >= db:
                                rows.append(src)
                                cols.append(da * width + (da - db))
                                vals.append(va * vb)

        from scipy import sparse

        # continuous pieces: source entries (piece p, i, j) -> band
        r_, c_, v_ = [], [], []
        m_loc = 4 if nc == 2 else 2
        for p, locs in enumerate(blocks[:len(self.pieces)]):
            scatter(locs, p * m_loc * m_loc, r_, c_, v_)
        self._S_pieces = sparse.csr_matrix((v_, (r_, c_)), shape=(max(1, len(self.pieces)) * m_loc * m_loc,
                                                                 N * width))
        # constant stiffness (springs, ground springs) and mass parts, assembled directly
        Kc = np.zeros(N * width)
        Mc = np.zeros(N * width)
        pos = len(self.pieces)
        for (comp, na, nb, k) in springs:
            r_, c_, v_ = [], [], []
            scatter(blocks[pos], 0, r_, c_, v_)
            kl = k * np.array([1.0, -1.0, -1.0, 1.0])
            np.add.at(Kc, c_, kl[r_] * np.array(v_))
            pos += 1
        for (n_, comp, k) in grounds:
            r_, c_, v_ = [], [], []
            scatter(blocks[pos], 0, r_, c_, v_)
            np.add.at(Kc, c_, k * np.array(v_))
            pos += 1
        for (n_, Mm) in masses:
            r_, c_, v_ = [], [], []
            scatter(blocks[pos], 0, r_, c_, v_)
            np.add.at(Mc, c_, Mm.ravel()[r_] * np.array(v_))
            pos += 1
        self._Kc, self._Mc = Kc, Mc
        self.springs, self.grounds, self.masses = springs, grounds, masses
        self.supports = supports
        if self.pieces:
            el = [chain.elements[p[0]] for p in self.pieces]
            self._pS = np.array([stiff_param(e) for e in el])
            self._pR = np.array([mass_param(e) for e in el])
            self._pL = np.array([p[4] for p in self.pieces])
            check_piece_range(chain, self.pieces, self._pS, self._pL, nc)
        self._deflation()
        self.check_rest()

    # -- structure ---------------------------------------------------------------------------
    @property
    def n_rigid(self) -> int:
        """Number of rigid-body modes (structural, :func:`~vibkit.mstmm.rigid.rigid_motions`)."""
        return self.motions.n_rigid

    def _deflation(self):
        """Free motions R (N x r_f), the DOFs P that fix them, and the exact data of K R."""
        mot, N, nc = self.motions, self.N, self.nc
        rf = mot.n_free if N else 0
        self.n_free = rf
        if not rf:
            return

        def value(node, comp, vec):
            return mot.values(vec, self.node_X[node], comp)

        exact = [[Fraction(value(n_, c, v)) for v in mot.free] for (n_, c) in self.dof_origin]
        # P: the first DOFs (left to right) whose rows of R are independent, exactly
        P, rows = [], []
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

        def scatter(locs, local):
            """Generalised forces on the DOFs of local forces (len(locs), r_f)."""
            out = np.zeros((N, rf))
            for (n_, c), f in zip(locs, np.asarray(local, float)):
                for d, v in self.exprs[n_][c].items():
                    out[d] += v * f
            return out

        # ground springs: k Y (Y exact: 0.0 exactly for motions that do not stretch the spring)
        KgR = np.zeros((N, rf))
        for (n_, comp, k) in self.grounds:
            KgR += scatter([(n_, 0)], [[k * value(n_, 0, v) for v in mot.free]])
        MR = np.zeros((N, rf))
        for (n_, Mm) in self.masses:
            vloc = np.array([[value(n_, c, v) for v in mot.free] for c in range(Mm.shape[0])])
            MR += scatter([(n_, c) for c in range(Mm.shape[0])], Mm @ vloc)
        self._KgR, self._MR = KgR, MR
        # members: K_e v = alpha K_e t + beta K_e rho, alpha = Y at the input, beta = rotation
        if self.pieces:
            from scipy import sparse

            m_loc = 2 * nc
            r_, c_, v_ = [], [], []
            for p, (j, na, nb, x0, ell) in enumerate(self.pieces):
                locs = [(na, 0), (na, 1), (nb, 0), (nb, 1)] if nc == 2 else [(na, 0), (nb, 0)]
                for i, (n_, c) in enumerate(locs):
                    for d, v in self.exprs[n_][c].items():
                        r_.append(d)
                        c_.append(p * m_loc + i)
                        v_.append(v)
            self._G = sparse.csr_matrix((v_, (r_, c_)), shape=(N, len(self.pieces) * m_loc))
            self._alpha = np.array([[value(p[1], 0, v) for v in mot.free] for p in self.pieces])
            self._beta = (np.array([[float(v[1]) for v in mot.free] for _ in self.pieces])
                          if nc == 2 else None)

    def rigid_forces(self, w):
        """``K(omega) R`` from exact element expressions, shape ``w.shape + (N, r_f)``."""
        w = np.asarray(w, float)
        out = np.broadcast_to(self._KgR, w.shape + self._KgR.shape) - (w**2)[..., None, None] * self._MR
        if not self.pieces:
            return out
        lam = self.piece_lambda(w)                                  # (..., P)
        S, ell = self._pS, self._pL
        if self.nc == 2:
            t0, t1, r0, r1, r2, r3 = beam_rigid_forces(lam)
            ft = np.stack([t0 / ell**3, t1 / ell**2, t0 / ell**3, -t1 / ell**2], -1) * S[:, None]
            fr = np.stack([r0 / ell**2, r1 / ell, r2 / ell**2, r3 / ell], -1) * S[:, None]
            loc = ft[..., None] * self._alpha[:, None, :] + fr[..., None] * self._beta[:, None, :]
        else:
            f = wave_rigid_force(lam) * S / ell
            loc = np.stack([f, f], -1)[..., None] * self._alpha[:, None, :]
        flat = loc.reshape((-1, loc.shape[-3] * loc.shape[-2], self.n_free))   # (nw, P*m, r_f)
        add = np.stack([self._G @ flat[i] for i in range(flat.shape[0])])
        return out + add.reshape(w.shape + (self.N, self.n_free))

    # -- frequency-dependent parts ------------------------------------------------------------
    def piece_lambda(self, w):
        """Frequency parameter of every piece, shape ``w.shape + (n_pieces,)``."""
        w = np.asarray(w, float)[..., None]
        if self.nc == 2:
            return (self._pR / self._pS * w**2) ** 0.25 * self._pL
        return w * np.sqrt(self._pR / self._pS) * self._pL

    def piece_matrices(self, w):
        """Dynamic stiffness of every piece, shape ``w.shape + (n_pieces, m, m)``."""
        lam = self.piece_lambda(w)
        S, ell = self._pS, self._pL
        if self.nc == 2:
            k11, k12, k13, k14, k22, k24, _ = beam_stiffness_entries(lam)
            a3, a2, a1 = S / ell**3, S / ell**2, S / ell
            A, B, C, D, E, F = k11 * a3, k12 * a2, k13 * a3, k14 * a2, k22 * a1, k24 * a1
            rows = [[A, B, C, D], [B, E, -D, F], [C, -D, A, -B], [D, F, -B, E]]
            return np.stack([np.stack(r, -1) for r in rows], -2)
        kl = lam
        sinc = np.sinc(kl / np.pi)
        c = np.cos(kl)
        f = S / (ell * sinc)
        return np.stack([np.stack([f * c, -f], -1), np.stack([-f, f * c], -1)], -2)

    def band(self, w):
        """Lower band of K(omega): shape ``w.shape + (N, b + 1)``, ``[..., r, d] = K[r, r - d]``."""
        w = np.asarray(w, float)
        out = np.broadcast_to(self._Kc, w.shape + self._Kc.shape) - (w**2)[..., None] * self._Mc
        if self.pieces:
            P = self.piece_matrices(w).reshape(w.shape + (-1,))
            flat = P.reshape(-1, P.shape[-1])
            out = out + (self._S_pieces.T @ flat.T).T.reshape(out.shape)
        return out.reshape(w.shape + (self.N, self.b + 1))

    def j0(self, w):
        """Sum of the clamped-member counts of every piece, shape ``w.shape``."""
        w = np.asarray(w, float)
        if not self.pieces:
            return np.zeros(w.shape, int)
        lam = self.piece_lambda(w)
        if self.nc == 2:
            i = np.floor(lam / np.pi)
            d = beam_stiffness_entries(lam)[-1]
            sg = np.where(d >= 0, 1.0, -1.0)
            J = i - (1 - (-1.0) ** i * sg) / 2
        else:
            J = np.maximum(np.ceil(lam / np.pi) - 1, 0)
        return J.sum(-1).astype(np.int64)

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
            return np.zeros(w.shape, int)
        return self._factor(w.ravel())[0].reshape(w.shape)

    def count(self, w):
        """Wittrick-Williams count J(omega) (strictly below), shape ``w.shape``.

        Raises
        ------
        ParameterError
            If ``omega`` is so large that the dynamic stiffness overflows double precision.
        """
        w = np.asarray(w, float)
        with np.errstate(over="ignore", invalid="ignore"):
            m_max = float(np.abs(self._Mc).max(initial=0.0))
            bad = ~np.isfinite(w**2 * m_max if m_max > 0 else w**2)
            if self.pieces:
                lam = self.piece_lambda(w)
                S = self._pS / self._pL ** (3 if self.nc == 2 else 1)
                bad |= ~np.all(np.isfinite(lam) & np.isfinite(S * lam**4), axis=-1)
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
            return self.j0(w) + self.negative_pivots(w)

    def check_rest(self):
        """Check ``J(omega -> 0+) = n_rigid``: the consistency of structure and arithmetic.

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
        n_, c = self.dof_origin[d]
        names = self.chain.state_names
        return f"{names[c]} at x = {self.node_x[n_]:.6g} m"

    def mass_rank(self) -> int:
        """Rank of the mass matrix, exactly: the number of modes of a chain without members
        (:func:`~vibkit.mstmm.rigid.mass_rank`)."""
        return mass_rank(self)


def count_below(chain, omega):
    """Exact number of natural frequencies strictly below ``omega`` (Wittrick-Williams).

    Parameters
    ----------
    chain : Chain
        An MSTMM chain (any boundaries; damping is ignored: undamped natural frequencies).
    omega : float or array_like
        Trial angular frequencies [rad/s], >= 0.

    Returns
    -------
    int or ndarray of int
        ``J(omega)``, same shape as ``omega``.  Rigid-body modes (at 0) are counted for every
        ``omega > 0``; ``count_below(chain, 0) == 0``.

    Raises
    ------
    ParameterError
        If ``omega`` is negative, complex or not finite, or so large that the dynamic
        stiffness overflows or a member's ``beta l`` exceeds ``MAX_PIECE_LAMBDA``.
    ModelError
        If ``chain`` is not a :class:`~vibkit.mstmm.Chain`, has a rigid motion without inertia
        (frequencies undefined), or stiffnesses whose ratio double precision cannot resolve
        (:meth:`DynamicModel.check_rest`).

    Notes
    -----
    ``J = J_0 + s{K(omega)}`` with ``s`` the number of negative pivots of the exact dynamic
    stiffness (module docstring).  The count is exact (an integer computed from signs): it is
    what :func:`vibkit.mstmm.modes` uses to guarantee that no mode is missed or invented.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])   # omega = 2 exactly
    >>> int(count_below(c, 2.0)), int(count_below(c, 2.0 + 1e-12))
    (0, 1)
    """
    chain = _check_chain(chain)
    w = frequencies(omega)
    model = DynamicModel(chain, 0.0)
    out = model.count(w)
    return int(out) if out.ndim == 0 else out


def _check_chain(chain):
    from ..errors import ModelError
    from .chain import Chain

    if not isinstance(chain, Chain):
        raise ModelError(f"chain must be a vibkit.mstmm.Chain; got {type(chain).__name__}")
    return chain
