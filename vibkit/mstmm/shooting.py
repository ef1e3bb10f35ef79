r"""The multiple-shooting equations of a loaded chain at real frequencies, and their band solve.

The states at all connection points are unknowns, one block of ``s`` equations per element
(:meth:`~vibkit.mstmm.Chain.point_entries`): ``z_{j+1} - U_j z_j = f_j + jump_{j+1}``.  A
member's block (:func:`member_blocks`) is written field by field in the member's own axes
(:meth:`~vibkit.mstmm.members.Member.fields`) and turned to global axes by the member's
rotation, ``z_local = R^T z`` (entries at most 1, so nothing grows): a wave field (rod,
shaft, the axial part of a planar beam) in the transfer form ``[-U, I]`` (entries
``cos``, ``sin``: bounded at any frequency); a bending field in one of two exact forms,
chosen per frequency by its ``lambda = beta L``:

``lambda <= WAVE_LAMBDA`` (transfer form)
    ``[-U, I]`` with the transfer matrix ``U`` (entries at most ``cosh 2``).
``lambda > WAVE_LAMBDA`` (wave form, exponentially scaled)
    In the scaled state ``zh = [v, theta/b, M/(EI b^2), Q/(EI b^3)]`` the four waves
    ``e^{b x}, e^{-b x}, e^{+-i b x}`` are the eigenvectors ``[1, r, r^2, r^3]``,
    ``r = 1, -1, +-i``, and their amplitudes ``e = [1,1,1,1].zh``, ``d = [1,-1,1,-1].zh``,
    ``p = [1,0,-1,0].zh``, ``r = [0,-1,0,1].zh`` obey, over the beam (``E = e^{-lambda}``)::

        e_0 = E e_L,   d_L = E d_0,   p_L = cos(l) p_0 - sin(l) r_0,   r_L = sin(l) p_0 + cos(l) r_0

    Every coefficient is at most 1 whatever ``lambda``: the growing wave is referred to the
    beam's output, the decaying one to its input, so nothing of size ``e^lambda`` is formed.
    The cost per beam does not depend on ``lambda`` and no beam is cut into pieces.  A
    uniform load adds the particular solution ``v = -q / (rhoA Omega^2)``.

A planar beam thus keeps both properties at once: its axial equations and its bending
equations are each exact and bounded, and the rotation only combines their columns.

What does not depend on the frequency or the loads -- where every entry sits, which members
are equal -- is worked out once per chain (:class:`ShootingLayout`); the member blocks are
computed for the distinct members only and vectorised over the frequencies
(:func:`piece_blocks`: a beam cut into 100 equal elements costs one block per frequency),
and a member's load states only when a uniform load acts on a member of its layout.

The assembled band matrix is equilibrated (rows, then columns), factorised with partial
pivoting (LAPACK ``gbtrf``) and refined iteratively, so every component is accurate to
rounding, small ones included.  Whether the problem is regular is decided by structure
before: a static problem by the chain's rigid motions (:func:`check_restrained`), a
resonance of an undamped chain by the exact frequency count relative to each natural
frequency (:func:`check_resonance`); only for damped chains does the reciprocal condition
number of the equilibrated matrix flag a mode that the dampers do not reach.

Limits (checked before any work, :func:`check_frequencies`): the total phase
``sum(beta L) + sum(kappa L)`` of the members may not exceed ``MAX_PHASE = 1e9`` rad.  The
phase carries the rounding of ``Omega`` and of the element data (relative ``1.1e-16`` each),
so its absolute error is about ``1e-16 * phase``: at the limit ``1e-7`` rad, beyond it the
response stops being determined by the input.  (Euler-Bernoulli theory itself only holds
while the wavelength ``2 pi / beta`` is much longer than the depth of the cross-section;
vibkit does not know the cross-section, so that physical limit is the user's to respect.)
Terms such as ``m Omega^2`` that overflow double precision are refused too.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> b = tm.Beam(EI=1.0, rhoA=1.0, L=1.0)
>>> R0, RL, _ = member_blocks(b, "transverse", np.array([1e6]))     # lambda = 1000: wave form
>>> print(float(np.abs(R0).max()), float(np.abs(RL).max()))
1.0 1.0
>>> p = tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=1e3, angle=0.3)          # planar: rotated blocks
>>> R0, RL, _ = member_blocks(p, "planar", np.array([1e6]))
>>> bend = [1, 2, 3, 5]                  # bending rows: entries <= 1, rotated (<= sqrt 2)
>>> bool(np.abs(R0[0, bend]).max() <= 2**0.5 and np.abs(RL[0, bend]).max() <= 2**0.5)
True
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, SingularStiffnessError
from . import fields as fl
from .kinds import KIND, ZERO_COMPONENTS
from .loads import PointLoad, UniformLoad, field_index, point_jumps
from .members import _law_arrays, _rotations, piece_phase, rotation

__all__ = ["WAVE_LAMBDA", "MAX_PHASE", "RESONANCE_WINDOW", "RESONANCE_RCOND", "REFINEMENT_STEPS", "phases",
           "check_frequencies", "check_restrained", "check_resonance", "is_damped",
           "piece_blocks", "member_blocks", "member_loads", "ShootingLayout", "layout", "entries", "solve",
           "member_state"]

#: Beams with lambda = beta L above this are written in the exponentially scaled wave form.
WAVE_LAMBDA = 2.0
#: Largest total phase sum(beta L, kappa L) [rad] of the members at one frequency.
MAX_PHASE = 1e9
#: A frequency within this relative distance of a natural frequency of an undamped chain is a
#: resonance (refused).  The amplitude there is ~1 / (2 delta) times the static one and is
#: determined by the (rounded) input to about eps / delta: outside the window to ~2e-8.  (The
#: frequency count that decides it is exact up to rounding of its pivots' signs: measured
#: within 1e-14 of a root for clamped beams, up to 1e-9 for free-free beams; 1e-8 clears both.)
#: Above the 10^7-th mode the window narrows to 1/10 of the relative mode spacing ~1/N, so that
#: dense spectra (phases up to MAX_PHASE) keep frequencies between their modes.
RESONANCE_WINDOW = 1e-8
#: Reciprocal condition number (1-norm, equilibrated system) below which a *damped* chain's
#: system counts as singular: a mode that the dampers do not reach, at resonance.
RESONANCE_RCOND = 1e-13
#: Steps of iterative refinement after the band solve.  Plain LU with partial pivoting is
#: only normwise accurate: a displacement ``X ~ F / (m Omega^2)`` next to forces ``~ F`` lost
#: ``log10(m Omega^2 / k)`` digits (relative 3e-5 at ``Omega = 1e3 sqrt(k/m)``).  One step of
#: refinement in working precision makes the solve componentwise backward stable (Skeel 1980;
#: Higham, *Accuracy and Stability of Numerical Algorithms*, sec. 12.2); the second one costs
#: ``O(N)`` and covers an ill-conditioned system near a resonance.
REFINEMENT_STEPS = 2

_ONE = np.array([1.0, 1.0, 1.0, 1.0])
_ALT = np.array([1.0, -1.0, 1.0, -1.0])
_U = np.array([1.0, 0.0, -1.0, 0.0])
_V = np.array([0.0, -1.0, 0.0, 1.0])
_W = np.stack([_ONE, _ALT, _U, _V])                 # wave amplitudes = _W @ zh
_W_INV = _W.T / np.array([4.0, 4.0, 2.0, 2.0])       # rows of _W are orthogonal


def phases(chain, omegas: np.ndarray) -> np.ndarray:
    """Largest field parameter (``beta L`` of bending, ``kappa L`` of a wave field) of every
    member, ``(n_el, nW)``; 0 for point elements (:func:`~vibkit.mstmm.members.piece_phase`,
    written without ``omega^2`` so that it cannot overflow; equal members computed once)."""
    w = np.asarray(omegas, float).reshape(-1)
    lay = layout(chain)
    out = np.zeros((len(chain.elements), w.size))
    members = np.array(lay.members, int)
    for pos, reps, where in lay.groups:
        ph = piece_phase(reps, np.array([m.L for m in reps]), w, chain.kind)     # (nW, U)
        out[members[pos]] = ph[:, where].T
    return out


def check_frequencies(chain, omegas: np.ndarray, name: str = "Omega") -> np.ndarray:
    """Refuse frequencies whose total member phase exceeds :data:`MAX_PHASE`; return the phases."""
    if not np.any(omegas):                            # statics: every phase is 0
        return np.zeros((len(chain.elements), np.size(omegas)))
    lam = phases(chain, omegas)
    total = lam.sum(axis=0)
    if total.size and total.max() > MAX_PHASE:
        k = int(np.argmax(total > MAX_PHASE))
        raise ParameterError(
            f"{name}={float(omegas[k]):g} rad/s is too high for this chain: its members hold a "
            f"wave phase sum(beta L, kappa L) = {float(total[k]):.3g} rad, above the limit "
            f"{MAX_PHASE:g} rad. The phase inherits the rounding of Omega and of the element data "
            "(relative 1.1e-16 each), so beyond the limit the response is no longer determined "
            "by the input; Euler-Bernoulli beams (and plain rods) stop being physical much "
            "earlier, once the wavelength nears the cross-section size. Lower Omega, or model "
            "the high-frequency behaviour with a theory that holds there")
    return lam


def _bending_blocks(S, rho, ell, w, loads: bool = True):
    """Blocks ``R0 z_in + RL z_out = q rq`` of the bending fields (module docstring) of pieces
    ``S, rho, ell`` (each ``(P,)``) at frequencies ``w`` ``(nW,)``: ``(nW, P, 4, 4)`` twice
    and ``(nW, P, 4)`` (None unless ``loads``); transfer form up to ``WAVE_LAMBDA``, wave
    form above."""
    lam = fl.phase("bending", S, rho, ell, w[:, None])           # (nW, P)
    wave = lam > WAVE_LAMBDA
    ws = np.where(wave, 0.0, w[:, None])                          # the transfer form only where used
    R0 = -fl.transfer("bending", S, rho, ell, ws)
    RL = np.broadcast_to(np.eye(4), R0.shape).copy()
    rq = fl.load_state("bending", S, rho, ell, ws) if loads else None
    if np.any(wave):
        iw, ip = np.nonzero(wave)
        lw, ww = lam[iw, ip], w[iw]
        b = lw / ell[ip]
        E, c, s = np.exp(-lw)[:, None], np.cos(lw)[:, None], np.sin(lw)[:, None]
        A0 = np.stack([np.broadcast_to(_ONE, (lw.size, 4)), E * _ALT, -c * _U + s * _V,
                       -s * _U - c * _V], 1)
        AL = np.stack([-E * _ONE, np.broadcast_to(-_ALT, (lw.size, 4)),
                       np.broadcast_to(_U, (lw.size, 4)), np.broadcast_to(_V, (lw.size, 4))], 1)
        D = _bending_scale(S[ip], b)[:, None, :]
        R0[iw, ip], RL[iw, ip] = A0 * D, AL * D
        if loads:
            zp = np.zeros((lw.size, 4))
            zp[:, 0] = -1.0 / (rho[ip] * ww**2)
            rq[iw, ip] = np.einsum("kij,kj->ki", R0[iw, ip] + RL[iw, ip], zp)
    return R0, RL, rq


def _bending_scale(S, b):
    """``[1, 1/b, 1/(S b^2), 1/(S b^3)]``: the scaled bending state ``zh = D z``."""
    return np.stack([np.ones_like(b), 1 / b, 1 / (S * b**2), 1 / (S * b**3)], -1)


def piece_blocks(members, kind: str, omegas: np.ndarray, loads: bool = True):
    """The blocks ``R0 z_in + RL z_out = sum_f q_f rq[..., f, :]`` of members that share a
    field layout, at every frequency, all at once.

    Returns ``R0, RL`` of shape ``(nW, P, s, s)`` (acting on global states) and ``rq`` of
    shape ``(nW, P, n_fields, s)`` (the right-hand sides of a unit uniform load along each
    field of :meth:`~vibkit.mstmm.members.Member.fields`; None unless ``loads``).  Each
    field's equations fill its own rows (in member axes) and act on its state components of
    ``z_local = R^T z``.
    """
    k = KIND[kind]
    w = np.asarray(omegas, float).reshape(-1)
    ell = np.array([m.L for m in members], float)
    laws = _law_arrays(members, kind)
    R0 = np.zeros((w.size, ell.size, k.s, k.s))
    RL = np.zeros_like(R0)
    rq = np.zeros((w.size, ell.size, len(laws), k.s)) if loads else None
    for i, (f, S, rho) in enumerate(laws):
        if f.law == "bending":
            r0, rl, q = _bending_blocks(S, rho, ell, w, loads)
        else:
            r0 = -fl.transfer(f.law, S, rho, ell, w[:, None])
            rl = np.eye(2)
            q = fl.load_state(f.law, S, rho, ell, w[:, None]) if loads else None
        st = np.array(f.state)
        R0[..., st[:, None], st] = r0
        RL[..., st[:, None], st] = rl
        if loads:
            rq[..., i, st] = q
    R = _rotations(members, kind)
    if R is not None:                                 # z_local = R^T z
        Rt = np.swapaxes(R, -1, -2)
        R0, RL = R0 @ Rt, RL @ Rt
    return R0, RL, rq


def member_blocks(member, kind: str, omegas: np.ndarray):
    """:func:`piece_blocks` of one member: ``R0, RL`` ``(nW, s, s)``, ``rq`` ``(nW, n_fields, s)``."""
    R0, RL, rq = piece_blocks([member], kind, omegas)
    return R0[:, 0], RL[:, 0], rq[:, 0]


def member_loads(chain, loads) -> dict:
    """Uniform-load amplitude along every field of every loaded member: ``{element: (n_fields,)}``."""
    q = {}
    for ld in loads:
        if isinstance(ld, UniformLoad):
            e = chain.elements[ld.element]
            arr = q.setdefault(ld.element, np.zeros(len(e.fields(chain.kind)), dtype=complex))
            arr[field_index(chain, ld)] += ld.q
    return q


def _unique(items):
    """``(representatives, where)``: equal items (frozen elements compare by value) once;
    the same object repeated (``[beam] * 100``) is looked up by identity."""
    index, by_id, reps, where = {}, {}, [], []
    for it in items:
        u = by_id.get(id(it))
        if u is None:
            try:
                u = index.setdefault(it, len(reps))
            except TypeError:                      # pragma: no cover - unhashable field values
                u = len(reps)
            by_id[id(it)] = u
            if u == len(reps):
                reps.append(it)
        where.append(u)
    return reps, np.array(where, int)


class ShootingLayout:
    """Where every entry of a chain's loaded shooting equations sits (built once per chain).

    The equations are those of :meth:`~vibkit.mstmm.Chain.point_entries` (left boundary,
    one block of ``s`` rows per element, right boundary; a :class:`Support` holds its
    displacements), with every member block in the form of :func:`piece_blocks`.  The
    index arrays do not depend on the frequency or the loads, so they are built once per
    chain; the member blocks are computed for the distinct members only (a beam cut into
    equal elements: once), vectorised over the frequencies.

    Attributes
    ----------
    rows, cols : ndarray
        Row and column of every entry: the constant entries (``const``: boundaries,
        identities, supports), then the ``s x s`` block ``-U`` of every point element
        (``points``), then ``[R0, RL]`` of every member (``members``).
    """

    def __init__(self, chain):
        kind, els = chain.kind, chain.elements
        kd = KIND[kind]
        self.kind, self.s = kind, kd.s
        s, half, n = kd.s, kd.s // 2, len(els)
        self.n, self.N = n, s * (n + 1)
        self.zl = np.array(ZERO_COMPONENTS[kind][chain.left])
        self.zr = np.array(ZERO_COMPONENTS[kind][chain.right])
        self.positions = chain.point_positions()
        self.supports = chain.supports
        self.damped = any(c > 0 for e in els for _, _, c, _ in e.springs(kind))
        a = np.arange(s)
        sup = set(self.supports)
        self.members = [i for i, e in enumerate(els) if e.is_member]
        self.points = [i for i, e in enumerate(els) if not e.is_member and i not in sup]
        rc, cc, vc = [np.arange(half)], [self.zl], [np.ones(half)]
        self.free_rows = np.ones((n, s), bool)           # rows of the element blocks that take jumps
        for i in sorted(sup):                            # z_{i+1} = z_i but the held displacements
            r0, c0 = half + s * i, s * i
            held = els[i].fixed_components(kind)
            react = [kd.conjugate[c] for c in held]
            keep = np.array([c for c in range(s) if c not in react])
            rc += [r0 + keep, r0 + keep, r0 + np.array(react)]
            cc += [c0 + s + keep, c0 + keep, c0 + np.array(held)]
            vc += [np.ones(keep.size), -np.ones(keep.size), np.ones(len(held))]
            self.free_rows[i, react] = False
        pts, mem = np.array(self.points, int), np.array(self.members, int)
        rc.append((half + s * pts[:, None] + a).ravel())          # identity on z_{i+1}
        cc.append((s * pts[:, None] + s + a).ravel())
        vc.append(np.ones(pts.size * s))
        rc.append(self.N - half + np.arange(half))
        cc.append(s * n + self.zr)
        vc.append(np.ones(half))
        self.const = np.concatenate(vc)
        # -U of every point element, row-major; [R0, RL] of every member, row-major
        pr = np.repeat(half + s * pts[:, None] + a, s, axis=1)
        pc = np.tile(s * pts[:, None] + a, s)
        mr = np.repeat(half + s * mem[:, None] + a, 2 * s, axis=1)
        mc = np.tile(np.concatenate([s * mem[:, None] + a, s * mem[:, None] + s + a], 1), s)
        self.rows = np.concatenate(rc + [pr.ravel(), mr.ravel()])
        self.cols = np.concatenate(cc + [pc.ravel(), mc.ravel()])
        self.member_index = mem
        # band storage for LAPACK: every (row, col) once; rows and columns grouped for their maxima
        self.kl, self.ku = int(np.max(self.rows - self.cols)), int(np.max(self.cols - self.rows))
        self.band_rows = self.kl + self.ku + self.rows - self.cols
        self.by_row = np.argsort(self.rows, kind="stable")
        self.by_col = np.argsort(self.cols, kind="stable")
        self.row_starts = np.searchsorted(self.rows[self.by_row], np.arange(self.N))
        self.col_starts = np.searchsorted(self.cols[self.by_col], np.arange(self.N))
        self.point_elements, self.point_where = _unique([els[i] for i in self.points])
        # members batched per field layout, equal members once
        self.groups = []
        by_layout = {}
        for p, i in enumerate(self.members):
            by_layout.setdefault(tuple(f.law for f in els[i].fields(kind)), []).append(p)
        for pos in by_layout.values():
            reps, where = _unique([els[self.members[p]] for p in pos])
            self.groups.append((np.array(pos, int), reps, where))

    def entries(self, w, jumps, q):
        """``(vals (nW, nnz), b (nW, N))`` at frequencies ``w`` (1-D) for the point-load
        jumps ``jumps`` ``(n_points, s)`` and the uniform loads ``q`` (:func:`member_loads`)."""
        s, n, nw = self.s, self.n, w.size
        half = s // 2
        with np.errstate(over="ignore", invalid="ignore"):
            Up = [e.transfer(w, self.kind) for e in self.point_elements]
        cplx = [v for v in q.values() if np.any(v.imag)]
        dtype = np.result_type(float, jumps, *Up, *cplx)
        vals = np.empty((nw, self.rows.size), dtype)
        nc, npt = self.const.size, len(self.points) * s * s
        vals[:, :nc] = self.const
        if Up:
            vals[:, nc:nc + npt] = -np.stack(Up, 1)[:, self.point_where].reshape(nw, -1)
        b = np.zeros((nw, self.N), dtype)
        b[:, :half] = jumps[0, self.zl]                  # left boundary: (z_0 - jump_0)[c] = 0
        b[:, self.N - half:] = -jumps[n, self.zr]        # right boundary: (z_n + jump_n)[c] = 0
        nxt = np.zeros((n, s), dtype=jumps.dtype)
        nxt[:n - 1] = jumps[1:n] * self.free_rows[:n - 1]    # jump_{i+1} (the right end's: its rows)
        rhs = b[:, half:half + s * n].reshape(nw, n, s)
        rhs[:] = nxt
        if self.members:
            blocks = vals[:, nc + npt:].reshape(nw, len(self.members), s, 2 * s)    # [R0, RL]
            loaded = []
            with np.errstate(over="ignore", invalid="ignore"):
                for pos, reps, where in self.groups:
                    want = [p for p in pos if self.members[p] in q]
                    r0, rl, rq = piece_blocks(reps, self.kind, w, loads=bool(want))
                    blocks[:, pos, :, :s], blocks[:, pos, :, s:] = r0[:, where], rl[:, where]
                    loaded += [(self.members[p], rq[:, where[np.searchsorted(pos, p)]]) for p in want]
            m = self.member_index
            rhs[:, m] = np.einsum("kmij,mj->kmi", blocks[..., s:], nxt[m])     # RL jump_{i+1}
            for i, rq_i in loaded:                                          # + sum_f q_f rq_f
                rhs[:, i] += np.einsum("f,kfi->ki", q[i] if dtype.kind == "c" else q[i].real, rq_i)
        if not (np.isfinite(vals).all() and np.isfinite(b).all()):
            k = int(np.flatnonzero(~(np.isfinite(vals).all(-1) & np.isfinite(b).all(-1)))[0])
            raise ParameterError(
                f"Omega={float(w[k]):g} rad/s overflows double precision in this chain (a term "
                "such as m Omega^2 or k + i Omega c exceeds 1.8e308); lower Omega or rescale the "
                "units")
        return vals, b


def layout(chain) -> ShootingLayout:
    """The :class:`ShootingLayout` of ``chain`` (built on first use; a Chain is immutable)."""
    cached = chain.__dict__.get("_shooting_layout")
    if cached is None:
        cached = ShootingLayout(chain)
        chain.__dict__["_shooting_layout"] = cached
    return cached


def entries(chain, omegas: np.ndarray, loads):
    """The shooting equations of ``chain`` at ``omegas`` (nW,) under ``loads``: the entries of
    :meth:`Chain.point_entries` with every member block in the form of :func:`piece_blocks`.
    Returns ``(rows, cols, vals (nW, nnz), b (nW, N))``.

    Raises ParameterError if a term (such as ``m Omega^2``) overflows double precision.
    """
    lay = layout(chain)
    jumps = point_jumps(chain, tuple(ld for ld in loads if isinstance(ld, PointLoad)))
    vals, b = lay.entries(np.asarray(omegas, float).reshape(-1), jumps, member_loads(chain, loads))
    return lay.rows, lay.cols, vals, b


def check_restrained(chain) -> None:
    """Raise SingularStiffnessError if ``chain`` can move rigidly (no static solution).

    Decided by structure, in exact arithmetic (:func:`vibkit.mstmm.rigid.rigid_motions`):
    boundaries, supports and ground springs against the rigid motions of the chain, so a soft
    ground spring (``k = 1e-14``) restrains the chain as surely as a stiff one, whatever the
    condition number of the equations.
    """
    from ..errors import ModelError
    from .rigid import rigid_motions

    try:
        n = rigid_motions(chain).n_rigid
    except ModelError as exc:       # a rigid motion without inertia: unrestrained all the same
        raise SingularStiffnessError(
            "the static problem has no solution: the chain is unrestrained (it can move rigidly "
            "without straining any element); add a support, a ground spring or clamp/pin an "
            "end") from exc
    if n:
        raise SingularStiffnessError(
            f"the static problem has no solution: the chain is unrestrained ({n} rigid-body "
            "motion(s): it can move without straining any element); add a support, a ground "
            "spring or clamp/pin an end")


def is_damped(chain) -> bool:
    """True if any spring of the chain has a damper (``c > 0``, :meth:`Element.springs`)."""
    return layout(chain).damped


def check_resonance(chain, omegas: np.ndarray, name: str = "Omega") -> None:
    """Refuse a frequency within :data:`RESONANCE_WINDOW` (relative) of a natural frequency.

    Only for an undamped chain, where the steady-state amplitude there is unbounded.  Decided
    by the exact Wittrick-Williams count of natural frequencies below ``Omega (1 -+ window)``
    (:func:`vibkit.mstmm.count_below`): relative to each natural frequency, so a soft
    suspension mode at 1e-7 rad/s is told apart from ``Omega = 0.5e-7`` as surely as a mode at
    1e3 rad/s from 500 rad/s (a condition-number test on the whole system cannot: it measures
    the distance to a resonance against the stiffest parts of the chain).
    """
    from .count import count_below

    w = omegas[omegas > 0]
    if w.size == 0 or is_damped(chain):
        return
    below = np.atleast_1d(count_below(chain, w * (1 - RESONANCE_WINDOW)))
    delta = np.minimum(RESONANCE_WINDOW, 0.1 / np.maximum(below, 1))
    lo = np.atleast_1d(count_below(chain, w * (1 - delta)))
    hi = np.atleast_1d(count_below(chain, w * (1 + delta)))
    hit = np.flatnonzero(hi != lo)
    if hit.size:
        W, d = float(w[hit[0]]), float(delta[hit[0]])
        raise ParameterError(
            f"{name}={W!r} rad/s is a natural frequency of the undamped chain (one lies within "
            f"{d:.2g} relative of it): the steady-state amplitude is unbounded; add damping "
            "(Spring/GroundSpring c) or move Omega off the resonance")


def solve(lay, vals, b, Omega: float, *, damped: bool = True) -> np.ndarray:
    """Equilibrated band-LU solve with a resonance test (raises a vibkit error, never NaN).

    ``lay``: the chain's :class:`ShootingLayout`; ``vals`` ``(nnz,)`` and ``b`` ``(N,)``: one
    frequency's entries and right-hand side (:meth:`ShootingLayout.entries`).

    The caller decides regularity by structure where it can: at ``Omega = 0`` that the chain
    is restrained (:func:`check_restrained`), for an undamped chain that ``Omega`` is no
    natural frequency (:func:`check_resonance`); a tiny condition number then means soft
    parts, and the refined solution is backward stable componentwise.  For a ``damped`` chain
    at ``Omega > 0`` a reciprocal condition number below :data:`RESONANCE_RCOND` is a mode the
    dampers do not reach, at resonance.

    Rows, then columns, are scaled to unit largest entry; the band matrix is factorised with
    partial pivoting (LAPACK ``gbtrf``), for a damped chain at ``Omega > 0`` its 1-norm
    reciprocal condition number estimated (``gbcon``), then solved (``gbtrs``) with
    :data:`REFINEMENT_STEPS` steps of iterative refinement: ``O(N)`` work for a chain of
    ``N / s`` points.
    """
    from scipy.linalg import get_lapack_funcs

    rows, cols, N, kl, ku = lay.rows, lay.cols, lay.N, lay.kl, lay.ku
    r = np.maximum.reduceat(np.abs(vals)[lay.by_row], lay.row_starts)
    v = vals / r[rows]
    c = np.maximum.reduceat(np.abs(v)[lay.by_col], lay.col_starts)
    v = v / c[cols]
    ab = np.zeros((2 * kl + ku + 1, N), dtype=np.result_type(v, b))
    ab[lay.band_rows, cols] = v                     # every (row, col) occurs once
    gbtrf, gbtrs, gbcon = get_lapack_funcs(("gbtrf", "gbtrs", "gbcon"), (ab,))
    lu, piv, info = gbtrf(ab, kl, ku)
    rcond = 0.0
    if info == 0 and damped and Omega != 0.0:         # only a damped chain's test needs it
        anorm = float(np.max(np.add.reduceat(np.abs(v)[lay.by_col], lay.col_starts)))
        rcond, _ = gbcon(kl, ku, lu, piv, anorm)
    if Omega == 0.0 and info != 0:
        raise ParameterError(
            "the static equations are singular in double precision although the chain is "
            "restrained: its stiffnesses span more than the floating-point range (an exact zero "
            "pivot); rescale the units or stiffen the softest restraint")
    if Omega != 0.0 and (info != 0 or (damped and not rcond > RESONANCE_RCOND)):
        raise ParameterError(
            f"Omega={Omega!r} rad/s is a natural frequency of the "
            f"{'chain, of a mode its dampers do not reach' if damped else 'undamped chain'} "
            f"(reciprocal condition {rcond:.1e}): the steady-state amplitude is unbounded; add "
            "damping (Spring/GroundSpring c) or move Omega off the resonance")
    bs = (b / r).astype(ab.dtype)
    y = gbtrs(lu, kl, ku, bs[:, None], piv)[0][:, 0]
    for _ in range(REFINEMENT_STEPS):   # componentwise accuracy (small X next to large Q)
        res = bs - np.bincount(rows, weights=(v * y[cols]).real, minlength=N)
        if np.iscomplexobj(ab):
            res = res - 1j * np.bincount(rows, weights=(v * y[cols]).imag, minlength=N)
        y = y + gbtrs(lu, kl, ku, res[:, None], piv)[0][:, 0]
    return y / c


def member_state(e, kind: str, omegas: np.ndarray, zin: np.ndarray, zout: np.ndarray,
                 q: np.ndarray, x: np.ndarray) -> np.ndarray:
    """State (global axes) inside member ``e`` at ``x`` for every frequency: ``x.shape + (H, s)``.

    ``zin``, ``zout``: ``(H, s)`` states at the member's input and output; ``q``:
    ``(H, n_fields)`` uniform load along each field.  Field by field in member axes: a wave
    field, and a bending field up to ``beta x = WAVE_LAMBDA`` from the input, propagate the
    input state (entries at most ``cosh 2``); farther into a bending field in wave form the
    two ends are combined (every factor at most 1).
    """
    w = np.asarray(omegas, float)
    R = rotation(e.angle_in(kind), kind)
    zin_l, zout_l = zin @ R, zout @ R                            # z_local = R^T z (rows)
    flds = e.fields(kind)
    parts = [(_field_state(f, e.L, w, zin_l[:, list(f.state)], zout_l[:, list(f.state)], q[:, i], x), f)
             for i, f in enumerate(flds)]
    dtype = np.result_type(*[p for p, _ in parts])
    out = np.zeros(x.shape + (w.size, KIND[kind].s), dtype=dtype)
    for p, f in parts:
        out[..., list(f.state)] = p
    return out @ R.T


def _field_state(f, ell, w, zin, zout, q, x):
    """One field's state at ``x``: ``x.shape + (H, n)`` (see :func:`member_state`)."""
    xs = x[..., None]                                            # x.shape + (1,)
    if f.law == "bending":
        lam = fl.phase("bending", f.S, f.rho, ell, w)            # (H,)
        b = lam / ell
        far = (lam > WAVE_LAMBDA) & (b * xs > WAVE_LAMBDA)       # x.shape + (H,)
    else:
        far = np.zeros(np.broadcast_shapes(xs.shape, w.shape), bool)
    ws = np.where(far, 0.0, w)
    U = fl.transfer(f.law, f.S, f.rho, xs, ws)                   # x.shape + (H, n, n)
    out = np.einsum("...hij,hj->...hi", U, zin) + q[:, None] * fl.load_state(f.law, f.S, f.rho, xs, ws)
    if np.any(far):
        k = np.flatnonzero(np.any(far.reshape(-1, w.size), axis=0))   # harmonics in wave form
        bk = b[k]
        D = _bending_scale(f.S, bk)                              # (K, 4)
        zp = np.zeros((k.size, 4), dtype=np.result_type(q, float))
        zp[:, 0] = -q[k] / (f.rho * w[k] ** 2)
        a0 = (D * (zin[k] - zp)) @ _W.T                          # amplitudes at the input
        aL = (D * (zout[k] - zp)) @ _W.T                         # and at the output
        bx = np.minimum(bk * xs, lam[k])                         # x.shape + (K,)
        c, s = np.cos(bx), np.sin(bx)
        amp = np.stack([np.exp(bx - lam[k]) * aL[:, 0], np.exp(-bx) * a0[:, 1],
                        c * a0[:, 2] - s * a0[:, 3], s * a0[:, 2] + c * a0[:, 3]], -1)
        wave = (amp @ _W_INV.T) / D + zp                         # x.shape + (K, 4)
        out = out.astype(np.result_type(out, wave))
        out[..., k, :] = np.where(far[..., k, None], wave, out[..., k, :])
    return out
