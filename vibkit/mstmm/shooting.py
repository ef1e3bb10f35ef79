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
from .kinds import KIND
from .loads import PointLoad, UniformLoad, field_index, point_jumps
from .members import piece_phase, rotation

__all__ = ["WAVE_LAMBDA", "MAX_PHASE", "RESONANCE_WINDOW", "RESONANCE_RCOND", "REFINEMENT_STEPS", "phases",
           "check_frequencies", "check_restrained", "check_resonance", "is_damped",
           "member_blocks", "member_loads", "entries", "solve", "member_state"]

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
    written without ``omega^2`` so that it cannot overflow)."""
    w = np.asarray(omegas, float)
    out = np.zeros((len(chain.elements), w.size))
    for i, e in enumerate(chain.elements):
        if e.is_member:
            out[i] = piece_phase([e], np.array([e.L]), w, chain.kind)[..., 0]
    return out


def check_frequencies(chain, omegas: np.ndarray, name: str = "Omega") -> np.ndarray:
    """Refuse frequencies whose total member phase exceeds :data:`MAX_PHASE`; return the phases."""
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


def _bending_blocks(f, ell: float, w: np.ndarray):
    """Block ``R0 z_in + RL z_out = q rq`` of a bending field (module docstring), ``(nW, 4, 4)``
    twice and ``(nW, 4)``: transfer form up to ``WAVE_LAMBDA``, wave form above."""
    lam = fl.phase("bending", f.S, f.rho, ell, w)
    wave = lam > WAVE_LAMBDA
    ws = np.where(wave, 0.0, w)                       # the transfer form only where it is used
    R0 = -fl.transfer("bending", f.S, f.rho, ell, ws)
    RL = np.broadcast_to(np.eye(4), w.shape + (4, 4)).copy()
    rq = fl.load_state("bending", f.S, f.rho, ell, ws)
    if np.any(wave):
        lw, ww = lam[wave], w[wave]
        b = lw / ell
        E, c, s = np.exp(-lw)[:, None], np.cos(lw)[:, None], np.sin(lw)[:, None]
        A0 = np.stack([np.broadcast_to(_ONE, (lw.size, 4)), E * _ALT, -c * _U + s * _V,
                       -s * _U - c * _V], 1)
        AL = np.stack([-E * _ONE, np.broadcast_to(-_ALT, (lw.size, 4)),
                       np.broadcast_to(_U, (lw.size, 4)), np.broadcast_to(_V, (lw.size, 4))], 1)
        D = _bending_scale(f.S, b)[:, None, :]
        R0[wave], RL[wave] = A0 * D, AL * D
        zp = np.zeros((lw.size, 4))
        zp[:, 0] = -1.0 / (f.rho * ww**2)
        rq[wave] = np.einsum("kij,kj->ki", R0[wave] + RL[wave], zp)
    return R0, RL, rq


def _bending_scale(S, b):
    """``[1, 1/b, 1/(S b^2), 1/(S b^3)]``: the scaled bending state ``zh = D z``."""
    return np.stack([np.ones_like(b), 1 / b, 1 / (S * b**2), 1 / (S * b**3)], -1)


def member_blocks(member, kind: str, omegas: np.ndarray):
    """The member's block ``R0 z_in + RL z_out = sum_f q_f rq[:, f]`` at every frequency.

    Returns ``R0, RL`` of shape ``(nW, s, s)`` (acting on global states) and ``rq`` of shape
    ``(nW, n_fields, s)`` (the right-hand sides of a unit uniform load along each field of
    :meth:`~vibkit.mstmm.members.Member.fields`).  Each field's equations fill its own rows
    (in member axes) and act on its state components of ``z_local = R^T z``.
    """
    k = KIND[kind]
    w = np.asarray(omegas, float)
    flds = member.fields(kind)
    R0 = np.zeros(w.shape + (k.s, k.s))
    RL = np.zeros(w.shape + (k.s, k.s))
    rq = np.zeros(w.shape + (len(flds), k.s))
    for i, f in enumerate(flds):
        if f.law == "bending":
            r0, rl, q = _bending_blocks(f, member.L, w)
        else:
            r0 = -fl.transfer(f.law, f.S, f.rho, member.L, w)
            rl = np.broadcast_to(np.eye(2), w.shape + (2, 2))
            q = fl.load_state(f.law, f.S, f.rho, member.L, w)
        st = np.array(f.state)
        R0[..., st[:, None], st] = r0
        RL[..., st[:, None], st] = rl
        rq[..., i, st] = q
    angle = member.angle_in(kind)
    if angle != 0.0:
        Rt = rotation(angle, kind).T                  # z_local = R^T z
        R0, RL = R0 @ Rt, RL @ Rt
    return R0, RL, rq


def member_loads(chain, loads) -> dict:
    """Uniform-load amplitude along every field of every loaded member: ``{element: (n_fields,)}``."""
    q = {}
    for ld in loads:
        if isinstance(ld, UniformLoad):
            e = chain.elements[ld.element]
            arr = q.setdefault(ld.element, np.zeros(len(e.fields(chain.kind)), dtype=complex))
            arr[field_index(chain, ld)] += ld.q
    return q


def entries(chain, omegas: np.ndarray, loads):
    """:meth:`Chain.point_entries` at ``omegas`` (nW,) with every member block in the form of
    :func:`member_blocks`.  Returns ``(rows, cols, vals (nW, nnz), b (nW, N))``.

    Raises ParameterError if a term (such as ``m Omega^2``) overflows double precision.
    """
    w = np.asarray(omegas, float)
    els, kind, s = chain.elements, chain.kind, chain.state_size
    half = s // 2
    members = [i for i, e in enumerate(els) if e.is_member]
    plain = tuple(ld for ld in loads if isinstance(ld, PointLoad))    # uniform loads: on members
    q = member_loads(chain, loads)
    with np.errstate(over="ignore", invalid="ignore"):
        mats = [None if e.fixed_components(kind) else
                (np.zeros(w.shape + (s, s)) if e.is_member else e.transfer(w, kind))
                for e in els]
        rows, cols, vals, b = chain.point_entries(w, plain, matrices=mats)
        if members:
            N = b.shape[-1]
            in_member = np.zeros(N, bool)
            extra_r, extra_c, extra_v = [], [], []
            a = np.arange(s)
            dtype = np.result_type(vals, b, *[v for v in q.values() if np.any(v.imag)] or [float])
            b = b.astype(dtype)
            for i in members:
                r0, c0 = half + s * i, s * i
                in_member[r0:r0 + s] = True
                R0, RL, rq = member_blocks(els[i], kind, w)
                jump = b[:, r0:r0 + s].copy()          # jump_{i+1} (the loads at point i+1)
                b[:, r0:r0 + s] = np.einsum("kij,kj->ki", RL, jump)
                if i in q:
                    b[:, r0:r0 + s] += np.einsum("f,kfi->ki", q[i] if dtype.kind == "c" else q[i].real, rq)
                extra_r.append(np.repeat(r0 + a, 2 * s))
                extra_c.append(np.tile(np.concatenate([c0 + a, c0 + s + a]), s))
                extra_v.append(np.concatenate([R0, RL], -1).reshape(w.shape + (2 * s * s,)))
            keep = ~in_member[rows]
            rows = np.concatenate([rows[keep]] + extra_r)
            cols = np.concatenate([cols[keep]] + extra_c)
            vals = np.concatenate([vals[..., keep]] + extra_v, -1).astype(dtype)
    if not (np.all(np.isfinite(vals)) and np.all(np.isfinite(b))):
        k = int(np.flatnonzero(~(np.isfinite(vals).all(-1) & np.isfinite(b).all(-1)))[0])
        raise ParameterError(
            f"Omega={float(w[k]):g} rad/s overflows double precision in this chain (a term such "
            "as m Omega^2 or k + i Omega c exceeds 1.8e308); lower Omega or rescale the units")
    return rows, cols, vals, b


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
    return any(c > 0 for e in chain.elements for _, _, c, _ in e.springs(chain.kind))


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


def solve(rows, cols, vals, b, Omega: float, *, damped: bool = True) -> np.ndarray:
    """Equilibrated band-LU solve with a resonance test (raises a vibkit error, never NaN).

    The caller decides regularity by structure where it can: at ``Omega = 0`` that the chain
    is restrained (:func:`check_restrained`), for an undamped chain that ``Omega`` is no
    natural frequency (:func:`check_resonance`); a tiny condition number then means soft
    parts, and the refined solution is backward stable componentwise.  For a ``damped`` chain
    at ``Omega > 0`` a reciprocal condition number below :data:`RESONANCE_RCOND` is a mode the
    dampers do not reach, at resonance.

    Rows, then columns, are scaled to unit largest entry; the band matrix is factorised with
    partial pivoting (LAPACK ``gbtrf``) and its 1-norm reciprocal condition number estimated
    (``gbcon``) before solving (``gbtrs``), then :data:`REFINEMENT_STEPS` steps of iterative
    refinement: ``O(N)`` work for a chain of ``N / s`` points.
    """
    from scipy.linalg import get_lapack_funcs

    N = b.shape[-1]
    mag = np.abs(vals)
    r = np.zeros(N)
    np.maximum.at(r, rows, mag)
    v = vals / r[rows]
    c = np.zeros(N)
    np.maximum.at(c, cols, np.abs(v))
    v = v / c[cols]
    kl, ku = int(np.max(rows - cols)), int(np.max(cols - rows))
    ab = np.zeros((2 * kl + ku + 1, N), dtype=np.result_type(v, b))
    np.add.at(ab, (kl + ku + rows - cols, cols), v)
    anorm = float(np.max(np.bincount(cols, weights=np.abs(v), minlength=N)))
    gbtrf, gbtrs, gbcon = get_lapack_funcs(("gbtrf", "gbtrs", "gbcon"), (ab,))
    lu, piv, info = gbtrf(ab, kl, ku)
    rcond = 0.0
    if info == 0:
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


def member_ends(chain, z: np.ndarray, loads) -> tuple[np.ndarray, np.ndarray]:
    """States at the input and output of every element, ``(n_el, s)`` each, from the point
    states ``z`` (state just right of each point; the last point just left of the right end)."""
    n = len(chain.elements)
    jumps = point_jumps(chain, loads)
    zout = z[1:].copy()
    zout[:-1] -= jumps[1:n]
    return z[:-1], zout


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
