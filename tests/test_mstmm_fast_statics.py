"""The batched shooting equations of loaded chains (statics, steady state, sweeps) against the
per-member assembly they replace.

``shooting.entries`` builds the equations once per chain layout and computes the member
blocks for the distinct members only, vectorised over the frequencies.  The reference here
is the assembly it replaced, written out: :meth:`Chain.point_entries` for the point
elements and supports, then every member's rows replaced by :func:`shooting.member_blocks`
of that member alone, its right-hand side ``RL jump + sum_f q_f rq_f``.  Both evaluate the
same formulas, so entries agree to a few rounding units of their row (tolerance 16 eps of
the row's largest entry; measured: equal, both BLAS thread settings).  The band solve is
checked against a dense LU solve of the reference system: both are backward stable, so they
agree within ``cond(A_eq) * N * eps`` of the equilibrated system (bound used: 10 times it).

Chains: a transverse cantilever of equal beams (the batched case: one distinct member) with
point loads, a moment and a uniform load; a mixed chain (springs, a rotational spring,
masses, a rigid body, a support, a ground spring) undamped and damped; an axial chain of
rods, spring and mass; a torsional chain of shafts and disks; a planar L-frame (members at
0 and 90 degrees, axial and transverse uniform loads); a continuous beam over two supports.
Frequencies: statics, low and mid frequencies (transfer form) and frequencies where beams
are in the wave form (beta L > 2).
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.mstmm import shooting
from vibkit.mstmm.loads import PointLoad

EPS = np.finfo(float).eps
B = tm.Beam


def _chains():
    return {
        "cantilever": (tm.Chain([B(EI=1.0, rhoA=1.0, L=0.05)] * 20),
                       [tm.PointLoad(at=20, F=1.0), tm.PointLoad(at=7, M=0.3),
                        tm.UniformLoad(element=4, q=-2.0), tm.UniformLoad(element=11, q=0.5)]),
        "mixed": (tm.Chain([B(EI=2.0, rhoA=1.5, L=0.3), tm.Spring(k=5e3), B(EI=2.0, rhoA=1.5, L=0.3),
                            tm.LumpedMass(m=0.2, J=0.01), tm.RotationalSpring(k=40.0),
                            B(EI=3.0, rhoA=1.0, L=0.5), tm.Support(), B(EI=3.0, rhoA=1.0, L=0.5),
                            tm.RigidBody(m=0.5, J=0.02, L=0.1), tm.GroundSpring(k=100.0),
                            B(EI=1.0, rhoA=0.7, L=0.4)], left="pinned", right="free"),
                  [tm.PointLoad(at=11, F=1.0), tm.UniformLoad(element=5, q=0.5),
                   tm.PointLoad(at=4, F=-0.3, M=0.1), tm.PointLoad(at=7, F=0.2, M=0.05)]),
        "mixed_damped": (tm.Chain([B(EI=2.0, rhoA=1.5, L=0.3), tm.Spring(k=5e3, c=2.0),
                                   B(EI=2.0, rhoA=1.5, L=0.3), tm.LumpedMass(m=0.2, J=0.01),
                                   tm.GroundSpring(k=100.0, c=0.5), B(EI=1.0, rhoA=0.7, L=0.4)]),
                         [tm.PointLoad(at=6, F=1.0), tm.UniformLoad(element=2, q=0.5)]),
        "axial": (tm.Chain([tm.Rod(EA=10.0, rhoA=1.0, L=0.1)] * 8 + [tm.Spring(k=50.0), tm.LumpedMass(m=0.3)]
                           + [tm.Rod(EA=20.0, rhoA=2.0, L=0.2)] * 3),
                  [tm.PointLoad(at=13, F=1.0), tm.UniformLoad(element=3, q=0.2)]),
        "torsion": (tm.Chain([tm.Shaft(GJ=3.0, rhoJ=0.1, L=0.2), tm.Disk(J=0.05), tm.Shaft(GJ=3.0, rhoJ=0.1, L=0.2),
                              tm.Disk(J=0.02), tm.Spring(k=30.0), tm.Shaft(GJ=1.0, rhoJ=0.1, L=0.3)]),
                    [tm.PointLoad(at=6, F=0.7), tm.UniformLoad(element=2, q=0.1)]),
        "lframe": (tm.Chain([B(EI=2.0, rhoA=1.0, L=0.1, EA=400.0, angle=np.pi / 2)] * 5
                            + [tm.LumpedMass(m=0.1, J=0.001)]
                            + [B(EI=1.0, rhoA=1.0, L=0.1, EA=300.0)] * 5, kind="planar"),
                   [tm.PointLoad(at=11, F=(0.3, -1.0), M=0.2), tm.UniformLoad(element=3, q=0.5),
                    tm.UniformLoad(element=8, q=-0.4, direction="axial")]),
        "continuous": (tm.Chain([B(EI=1.0, rhoA=1.0, L=0.25)] * 4 + [tm.Support()] + [B(EI=1.0, rhoA=1.0, L=0.25)] * 4
                                + [tm.Support()] + [B(EI=1.0, rhoA=1.0, L=0.5)], left="pinned", right="pinned"),
                       [tm.UniformLoad(element=i, q=-1.0) for i in range(4)]
                       + [tm.PointLoad(at=7, F=2.0), tm.PointLoad(at=4, F=0.6),      # at the supports:
                          tm.PointLoad(at=5, F=0.7, M=0.2), tm.PointLoad(at=10, M=-0.4)]),   # reactions take F
    }


CHAINS = _chains()


def _frequencies(chain):
    """Statics, two frequencies in the transfer form, two with every beam in the wave form."""
    w1 = float(tm.modes(chain, n=1).omega[0])
    lam_min = min((float(e.phase(1.0, chain.kind)) for e in chain.elements if e.is_member))
    wave = (3.0 / lam_min) ** 2                       # beta L >= 3 for every member (bending)
    return np.array([0.0, 0.37 * w1, 1.7 * w1, wave, 7.3 * wave])


def _dense(rows, cols, vals, N):
    A = np.zeros(vals.shape[:-1] + (N, N), dtype=vals.dtype)
    A[..., rows, cols] = vals
    return A


def _reference_system(chain, w, loads):
    """The per-member assembly (one frequency): point_entries with the members' rows
    replaced by member_blocks of each member."""
    kind, els, s = chain.kind, chain.elements, chain.state_size
    half = s // 2
    plain = tuple(ld for ld in loads if isinstance(ld, PointLoad))
    mats = [None if e.fixed_components(kind) else
            (np.zeros((1, s, s)) if e.is_member else e.transfer(np.array([w]), kind)) for e in els]
    rows, cols, vals, b = chain.point_entries(np.array([w]), plain, matrices=mats)
    q = shooting.member_loads(chain, loads)
    N = b.shape[-1]
    dtype = np.result_type(vals, b, *[v for v in q.values() if np.any(v.imag)] or [float])
    A = _dense(rows, cols, vals[0], N).astype(dtype)
    b = b[0].astype(dtype)
    for i, e in enumerate(els):
        if not e.is_member:
            continue
        r0, c0 = half + s * i, s * i
        R0, RL, rq = shooting.member_blocks(e, kind, np.array([w]))
        A[r0:r0 + s] = 0.0
        A[r0:r0 + s, c0:c0 + s] = R0[0]
        A[r0:r0 + s, c0 + s:c0 + 2 * s] = RL[0]
        b[r0:r0 + s] = RL[0] @ b[r0:r0 + s]
        if i in q:
            b[r0:r0 + s] += (q[i] if dtype.kind == "c" else q[i].real) @ rq[0]
    return A, b


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_batched_entries_equal_the_per_member_assembly(name):
    chain, loads = CHAINS[name]
    ws = _frequencies(chain)
    rows, cols, vals, b = shooting.entries(chain, ws, loads)
    N = b.shape[-1]
    # every (row, col) once: the band solve writes the entries without adding them
    assert np.unique(rows * N + cols).size == rows.size
    A = _dense(rows, cols, vals, N)
    for k, w in enumerate(ws):
        Ar, br = _reference_system(chain, float(w), loads)
        scale = np.abs(Ar).max(axis=1)                # row scale (16 eps: rounding of the row)
        assert np.all(np.abs(A[k] - Ar) <= 16 * EPS * scale[:, None]), (name, w)
        bscale = np.abs(Ar).max(axis=1) * np.abs(np.linalg.solve(Ar, br)).max()
        assert np.all(np.abs(b[k] - br) <= 16 * EPS * (np.abs(br) + bscale)), (name, w)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_band_solve_agrees_with_a_dense_solve(name):
    """The refined band LU of the layout against numpy's dense LU of the reference system,
    within 10 cond(A_eq) N eps (A_eq: rows, then columns scaled to unit largest entry)."""
    chain, loads = CHAINS[name]
    lay = shooting.layout(chain)
    damped = shooting.is_damped(chain)
    for w in _frequencies(chain)[:3]:
        Ar, br = _reference_system(chain, float(w), loads)
        r = np.abs(Ar).max(axis=1)
        Aeq = Ar / r[:, None]
        c = np.abs(Aeq).max(axis=0)
        Aeq = Aeq / c
        x_ref = np.linalg.solve(Ar, br)
        jumps = shooting.point_jumps(chain, tuple(ld for ld in loads if isinstance(ld, PointLoad)))
        vals, b = lay.entries(np.array([w]), jumps, shooting.member_loads(chain, loads))
        x = shooting.solve(lay, vals[0], b[0], float(w), damped=damped)
        bound = 10 * np.linalg.cond(Aeq) * x.size * EPS
        err = np.abs((x - x_ref) * c).max() / np.abs(x_ref * c).max()
        assert err <= bound, (name, w, err, bound)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_phases_equal_each_members_own(name):
    """The batched phases (equal members once) are each member's Member.phase (exactly the
    same formula: equal to rounding)."""
    chain, _ = CHAINS[name]
    ws = np.array([0.5, 3.0, 1e4])
    lam = shooting.phases(chain, ws)
    for i, e in enumerate(chain.elements):
        ref = e.phase(ws, chain.kind) if e.is_member else np.zeros(ws.size)
        assert np.allclose(lam[i], ref, rtol=4 * EPS, atol=0)


@pytest.mark.parametrize("name", ["cantilever", "mixed", "lframe", "continuous"])
def test_static_response_of_a_sweep_block_equals_single_solves(name):
    """A sweep (entries for many frequencies in one call) equals the frequencies one by one
    (same blocks; 16 eps of the response)."""
    chain, loads = CHAINS[name]
    ws = _frequencies(chain)[1:]
    sweep = tm.steady_state(chain, ws, loads=loads)
    for k, w in enumerate(ws):
        one = tm.steady_state(chain, float(w), loads=loads)
        scale = np.abs(one.states).max(axis=0)
        assert np.all(np.abs(sweep.states[..., k] - one.states) <= 16 * EPS * scale)


def test_layout_is_built_once_per_chain_and_loads_leave_it_alone():
    """The layout is a property of the chain (immutable): the same object for every call, and
    two load cases on one chain give the responses of two fresh chains (no state kept)."""
    chain, loads = CHAINS["mixed"]
    lay = shooting.layout(chain)
    a = tm.static_response(chain, loads=loads[:1])
    b = tm.static_response(chain, loads=loads)
    assert shooting.layout(chain) is lay
    fresh = tm.Chain(chain.elements, left=chain.left, right=chain.right)
    assert np.array_equal(tm.static_response(fresh, loads=loads[:1]).states, a.states)
    assert np.array_equal(tm.static_response(fresh, loads=loads).states, b.states)
