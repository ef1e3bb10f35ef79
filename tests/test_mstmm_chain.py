"""MSTMM Chain: kind inference, boundaries, products of transfer matrices, point system.

Tolerances (products of a few O(1)-conditioned matrices: rounding ~ n eps): 1e-13 .. 1e-12
relative to the largest entry; measured with both BLAS thread settings (identical), each used
at most 0.03 % of its tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.errors import ModelError, OptionError


def cantilever(n=1, L=2.0):
    return tm.Chain([tm.Beam(EI=5.0, rhoA=1.5, L=L / n) for _ in range(n)])


def test_kind_inference_and_defaults():
    assert tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0)]).kind == "longitudinal"
    assert tm.Chain([tm.Spring(k=1.0), tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]).kind == "transverse"
    assert tm.Chain([tm.Disk(J=1.0), tm.Spring(k=1.0)], left="free").kind == "torsional"
    assert tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0)], kind="transverse").state_size == 4
    c = tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)])
    assert (c.left, c.right, c.state_names, c.state_size) == ("clamped", "free", ("X", "Qx"), 2)
    assert tm.Chain([tm.Shaft(GJ=1.0, rhoJ=1.0, L=1.0)]).state_names == ("Theta_x", "Mx")


def test_incompatible_kinds_name_the_element():
    with pytest.raises(ModelError, match=r"element 2 \(Rod\) fits only \['longitudinal'\]"):
        tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Spring(k=1.0), tm.Rod(EA=1.0, rhoA=1.0, L=1.0)])
    with pytest.raises(ModelError, match=r"element 1 \(Disk\) .* kind='transverse'"):
        tm.Chain([tm.Spring(k=1.0), tm.Disk(J=1.0)], kind="transverse")
    with pytest.raises(ModelError, match="cannot infer the chain kind"):
        tm.Chain([tm.RotationalSpring(k=1.0)])
    with pytest.raises(ModelError, match="at least one element"):
        tm.Chain([])
    with pytest.raises(ModelError, match="element 1 must be a vibkit.mstmm element"):
        tm.Chain([tm.Spring(k=1.0), 3.0])
    with pytest.raises(ModelError, match="got a single Beam"):
        tm.Chain(tm.Beam(EI=1.0, rhoA=1.0, L=1.0))


def test_boundaries_are_checked_per_kind():
    with pytest.raises(OptionError, match=r"left \(for a longitudinal chain\) must be one of 'clamped', 'free'; got 'pinned'"):
        tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0)], left="pinned")
    with pytest.raises(OptionError, match="right .* got 'fixed'"):
        cantilever().__class__(cantilever().elements, right="fixed")
    with pytest.raises(OptionError, match="kind must be one of"):
        tm.Chain([tm.Spring(k=1.0)], kind="spatial")


@pytest.mark.parametrize("left, right, A, B", [
    ("clamped", "free", (2, 3), (2, 3)), ("pinned", "pinned", (1, 3), (0, 2)),
    ("free", "clamped", (0, 1), (0, 1)), ("sliding", "sliding", (0, 2), (1, 3)),
])
def test_boundary_indices_transverse(left, right, A, B):
    # Reference: clamped Y=Theta=0, pinned Y=M=0, free M=Q=0, sliding Theta=Q=0 (vibkit/mstmm/elements.py, the sign convention).
    assert tm.Chain(cantilever().elements, left=left, right=right).boundary_indices() == (A, B)


def test_points_and_positions():
    c = tm.Chain([tm.Spring(k=1.0), tm.RigidBody(m=1.0, J=0.1, L=0.5), tm.Beam(EI=1.0, rhoA=1.0, L=2.0),
                  tm.LumpedMass(m=1.0), tm.Support(), tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    assert c.n_points == 7 and c.supports == (4,)
    np.testing.assert_array_equal(c.point_positions(), [0, 0, 0.5, 2.5, 2.5, 2.5, 3.5])
    assert "Chain(kind='transverse'" in repr(c) and "[4] Support()" in repr(c)


def test_transfer_matrix_is_the_ordered_product_and_vectorised():
    # Reference: explicit U3 @ U2 @ U1 per frequency (exact up to rounding, 1e-13).
    els = [tm.Beam(EI=2.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.5, J=0.1), tm.Spring(k=30.0),
           tm.Beam(EI=1.0, rhoA=2.0, L=0.5)]
    c = tm.Chain(els)
    w = np.array([[0.0, 1.0, 3.0], [5.0, 8.0, 13.0]])
    U = c.transfer_matrix(w)
    assert U.shape == (2, 3, 4, 4)
    assert c.transfer_matrices(w).shape == (4, 2, 3, 4, 4)
    for idx in np.ndindex(w.shape):
        ref = np.eye(4)
        for e in els:
            ref = e.transfer(float(w[idx])) @ ref
        assert np.abs(U[idx] - ref).max() <= 1e-13 * np.abs(ref).max()


def test_splitting_a_beam_does_not_change_the_transfer_matrix():
    # Reference: one beam of length L vs 4 pieces (semigroup), rel 1e-12.
    U1 = cantilever(1).transfer_matrix(6.0)
    U4 = cantilever(4).transfer_matrix(6.0)
    assert np.abs(U1 - U4).max() <= 1e-12 * np.abs(U1).max()


def test_support_has_no_plain_transfer_matrix():
    c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.Support(), tm.Beam(EI=1.0, rhoA=1.0, L=1.0)],
                 left="pinned")
    with pytest.raises(ModelError, match="element 1 is a Support"):
        c.transfer_matrix(1.0)


def test_point_system_is_singular_exactly_at_the_cantilever_roots():
    # Reference: beta L = 1.875104068711961 (cantilever); the smallest singular value of the
    # row-scaled point system is ~1e-15 relative at the root and above 1e-6 one per cent away.
    EI, rhoA, L = 5.0, 1.5, 2.0
    c = cantilever(3, L)
    w1 = (1.875104068711961 / L) ** 2 * np.sqrt(EI / rhoA)

    def smin(w):
        A, b = c.point_system(w)
        assert not np.any(b)
        A = A / np.abs(A).max(axis=1, keepdims=True)
        s = np.linalg.svd(A, compute_uv=False)
        return s[-1] / s[0]
    assert smin(w1) < 1e-13
    assert smin(1.01 * w1) > 1e-6


def test_point_system_of_a_support_chain_gives_the_pinned_pinned_beam():
    # Reference: a beam on a pinned end and an intermediate Support at its right end behaves as
    # pinned-pinned: omega_n = (n pi / L)^2 sqrt(EI/rhoA). Chain pinned - Beam - Support - free.
    EI, rhoA, L = 2.0, 0.5, 1.5
    c = tm.Chain([tm.Beam(EI=EI, rhoA=rhoA, L=L), tm.Support()], left="pinned", right="free")
    w1 = (np.pi / L) ** 2 * np.sqrt(EI / rhoA)

    def smin(w):
        A, _ = c.point_system(w)
        A = A / np.abs(A).max(axis=1, keepdims=True)
        s = np.linalg.svd(A, compute_uv=False)
        return s[-1] / s[0]
    assert smin(w1) < 1e-13
    assert smin(1.01 * w1) > 1e-6


def test_extended_transfer_matrix_reproduces_the_static_solution():
    # Reference: static_response (segment-wise solve). From [z_n + jump_n; 1] = E_all [z_0; 1]
    # with z_0 = [0, 0, M0, Q0] (clamped) and (z_n + jump_n)[M, Q] = 0, solve for M0, Q0 by
    # hand; cantilever of two beams with a uniform load on one, an interior point force and a
    # tip moment; rel 1e-12. Also: the forcing column of one loaded beam at omega = 0 is the
    # closed form [q l^4/24EI, q l^3/6EI, q l^2/2, q l].
    c = tm.Chain([tm.Beam(EI=5.0, rhoA=1.5, L=1.0), tm.LumpedMass(m=2.0), tm.Beam(EI=3.0, rhoA=1.0, L=0.8)])
    loads = [tm.UniformLoad(element=0, q=-4.0), tm.PointLoad(at=1, F=2.5), tm.PointLoad(at=3, M=1.5)]
    E = c.extended_transfer_matrix(0.0, loads)
    assert E.shape == (5, 5) and np.all(E[4] == [0, 0, 0, 0, 1])
    A, B = c.boundary_indices()
    z0 = np.zeros(4)
    z0[list(A)] = np.linalg.solve(E[np.ix_(B, A)], -E[list(B), 4])
    s = tm.static_response(c, loads=loads)
    np.testing.assert_allclose(z0, s.states[0], rtol=1e-12, atol=1e-14)
    Ej = c.extended_transfer_matrices(np.array([0.0, 2.0]), loads)
    assert Ej.shape == (3, 2, 5, 5)
    np.testing.assert_allclose(Ej[0, 0, :4, 4], -4.0 * np.array([1 / 120, 1 / 30, 0.5, 1.0]) + [0, 0, 0, 2.5],
                               rtol=1e-15)


def test_point_system_is_vectorised_over_omega():
    # Reference: the scalar calls, exactly.
    c = tm.Chain([tm.Beam(EI=5.0, rhoA=1.5, L=1.0), tm.Spring(k=3.0, c=0.1), tm.LumpedMass(m=1.0)])
    w = np.array([0.0, 1.5, 4.0])
    A, b = c.point_system(w, [tm.PointLoad(at=3, F=1.0)])
    assert A.shape == (3, 16, 16) and b.shape == (3, 16) and np.iscomplexobj(A)
    for i, wi in enumerate(w):
        Ai, bi = c.point_system(wi, [tm.PointLoad(at=3, F=1.0)])
        np.testing.assert_array_equal(A[i], Ai)
        np.testing.assert_array_equal(b[i], bi)
