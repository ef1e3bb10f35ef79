"""The batched augmented eigenvectors (``mode_vectors``) against the per-mode path they replace.

Three parts, each with its own reference:

* null vectors of the stacked block-diagonal band matrix against
  ``ScaledShooting.null_states`` of each root alone.  Both are inverse iteration with a
  backward-stable LU; each result ``x`` (scaled, unit) is within ``sin angle <= |A x| /
  sigma_{N-1}(A)`` of the true null vector (``sigma_{N-1}``: the second smallest singular
  value, dense SVD), so the two agree within the sum of their a-posteriori bounds (10 times
  it asserted), also where a block is singular to the last bit (a lumped chain at its
  exact root: an exact zero pivot, replaced by ``eps |A|``).
* the states at the connection points and Gauss points, all vectors at once, against each
  piece propagated alone with its member's ``transfer_at`` and each point element's
  ``transfer``: every factor has entries at most ``cosh 5`` (a step holds ``lambda <= 5``),
  so the two agree to ``1e-12`` of the vector's largest state (rounding ``74 * 4 eps = 7e-14``).
* the normalised vectors against the per-mode algorithm of ``ChainModes.vectors`` before it
  was batched (written out below): simple roots equal within the null-vector bound times the
  propagation growth (``100``); a repeated root's basis is a choice, so its span is compared
  (principal angles).

Chains: a transverse cantilever of equal beams, a mixed chain (spring, rotational spring,
mass, rigid body, support, ground spring), an axial and a torsional chain, a planar L-frame
and planar free chain with a rigid body (rigid-body modes: Rayleigh-Ritz path), a free-free
beam with a mass (two rigid-body modes), masses on soft ground springs (free motions) and
two rods behind a support, nearly and exactly repeated.
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.mstmm import mode_vectors
from vibkit.mstmm.augmented import AugmentedEigenvector, m_orthonormal, normalized, refined

EPS = np.finfo(float).eps
B = tm.Beam


def _chains():
    return {
        "cantilever": tm.Chain([B(EI=1.0, rhoA=1.0, L=0.05)] * 20),
        "mixed": tm.Chain([B(EI=2.0, rhoA=1.5, L=0.3), tm.Spring(k=5e3), B(EI=2.0, rhoA=1.5, L=0.3),
                           tm.LumpedMass(m=0.2, J=0.01), tm.RotationalSpring(k=40.0),
                           B(EI=3.0, rhoA=1.0, L=0.5), tm.Support(), B(EI=3.0, rhoA=1.0, L=0.5),
                           tm.RigidBody(m=0.5, J=0.02, L=0.1), tm.GroundSpring(k=100.0),
                           B(EI=1.0, rhoA=0.7, L=0.4)], left="pinned"),
        "axial": tm.Chain([tm.Rod(EA=10.0, rhoA=1.0, L=0.1)] * 8 + [tm.Spring(k=50.0), tm.LumpedMass(m=0.3)]
                          + [tm.Rod(EA=20.0, rhoA=2.0, L=0.2)] * 3),
        "torsion": tm.Chain([tm.Shaft(GJ=3.0, rhoJ=0.1, L=0.2), tm.Disk(J=0.05), tm.Shaft(GJ=3.0, rhoJ=0.1, L=0.2),
                             tm.Disk(J=0.02), tm.Spring(k=30.0), tm.Shaft(GJ=1.0, rhoJ=0.1, L=0.3)]),
        "lframe": tm.Chain([B(EI=2.0, rhoA=1.0, L=0.1, EA=400.0, angle=np.pi / 2)] * 5
                           + [tm.LumpedMass(m=0.1, J=0.001)] + [B(EI=1.0, rhoA=1.0, L=0.1, EA=300.0)] * 5,
                           kind="planar"),
        "planar_free": tm.Chain([B(EI=2.0, rhoA=1.0, L=0.3, EA=100.0, angle=0.4)] * 4
                                + [tm.RigidBody(m=0.4, J=0.02, L=0.2)]
                                + [B(EI=1.0, rhoA=1.0, L=0.3, EA=80.0, angle=-1.0)] * 3,
                                kind="planar", left="free", right="free"),
        "free_free": tm.Chain([B(EI=1.0, rhoA=1.0, L=0.1)] * 10 + [tm.LumpedMass(m=0.3, J=0.01)]
                              + [B(EI=2.0, rhoA=1.0, L=0.2)] * 3, left="free", right="free"),
        "soft_ground": tm.Chain([tm.GroundSpring(k=1e-6), B(EI=1.0, rhoA=1.0, L=0.5), tm.LumpedMass(m=0.5),
                                 B(EI=1.0, rhoA=1.0, L=0.5), tm.GroundSpring(k=3e-6)], left="free", right="free"),
        "close_pair": tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0), tm.Support(), tm.Rod(EA=1.0, rhoA=1.0, L=1.0 + 1e-9)],
                               left="free", right="free"),
        "repeated": tm.Chain([tm.Rod(EA=1.0, rhoA=1.0, L=1.0), tm.Support(), tm.Rod(EA=1.0, rhoA=1.0, L=1.0)],
                             left="free", right="free"),
    }


CHAINS = _chains()
N_MODES = 10


def _per_mode_vectors(cm):
    """ChainModes.vectors before batching: one null vector per root, normalised one by one."""
    lay, chain = cm.layout, cm.chain
    sysm, n = lay.system, cm.omega.size
    free = [AugmentedEigenvector(chain, 0.0, Z, lay) for Z in cm._free]
    out = []
    if cm._n_rigid:
        out += [normalized(v, cm.normalization) for v in m_orthonormal(free[len(free) - cm._n_rigid:])[:n]]
    k = len(out)
    while k < n:
        m, w = int(cm.multiplicity[k]), float(cm.omega[k])
        Z = sysm.null_states(w, m)
        vecs = [AugmentedEigenvector(chain, w, Z[i], lay) for i in range(m)]
        if m > 1 or free:
            vecs = refined(vecs, free, w)
        out += [normalized(v, cm.normalization) for v in vecs[:n - k]]
        k += m
    return out


def _dense(sysm, w):
    Ab, l, u = sysm.band(np.array([w]))
    Ab, N = Ab[0], sysm.N
    A = np.zeros((N, N))
    for k in range(l + u + 1):
        off = k - l
        r = np.arange(max(0, -off), min(N, N - off))
        A[r, r + off] = Ab[r, k]
    return A


def _angle_bound(sysm, w, *Zs):
    """Sum over ``Zs`` of ``|A x| / sigma_{N-1}(A)`` (x: the scaled unit station vector)."""
    A = _dense(sysm, w)
    sv = np.linalg.svd(A, compute_uv=False)
    sig = sysm.scales(np.array([w]))[0]
    out = 0.0
    for Z in Zs:
        x = (Z * sig).ravel()
        x = x / np.linalg.norm(x)
        out += np.linalg.norm(A @ x) / sv[-2]
    return out, sig


def _sin_angle(x, y):
    """``|x - (x.y) y|`` of the unit vectors (the sine of their angle, without cancellation)."""
    x, y = x.ravel() / np.linalg.norm(x), y.ravel() / np.linalg.norm(y)
    return float(np.linalg.norm(x - (x @ y) * y))


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_stacked_null_vectors_equal_each_roots_own(name):
    cm = tm.modes(CHAINS[name], n=N_MODES)
    sysm = cm.layout.system
    simple = [k for k in range(len(cm)) if cm.multiplicity[k] == 1 and not cm.rigid[k]]
    Zb = mode_vectors.null_states(sysm, cm.omega[simple])
    for Z, k in zip(Zb, simple):
        w = float(cm.omega[k])
        Zr = sysm.null_states(w, 1)[0]
        bound, sig = _angle_bound(sysm, w, Z, Zr)
        assert _sin_angle(Z * sig, Zr * sig) <= 10 * bound + 16 * EPS, (name, k)


def test_an_exactly_singular_block_leaves_the_others_alone():
    """Spring k = 4, mass m = 1: at omega = 2 exactly the scaled matrix is singular to the
    last bit (an exact zero pivot: checked), here twice in a stack with two regular
    frequencies.  The pivot becomes eps |A|; every block's null vector agrees with its own
    null_states (which shifts the diagonal instead) within the a-posteriori bound, and at the
    root its residual is at rounding level (16 N eps)."""
    from scipy.linalg import get_lapack_funcs

    sysm = tm.modes(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])).layout.system
    ws = np.array([1.3, 2.0, 2.7, 2.0])
    Ab, l, u = sysm.band(ws)
    gbtrf = get_lapack_funcs(("gbtrf",), (Ab,))[0]
    assert [gbtrf(mode_vectors.lapack_band(Ab[k:k + 1], l, u), l, u)[2] != 0 for k in range(4)] == \
        [False, True, False, True]                 # the case this test is about
    Zb = mode_vectors.null_states(sysm, ws)
    for Z, w in zip(Zb, ws):
        Zr = sysm.null_states(float(w), 1)[0]
        bound, sig = _angle_bound(sysm, float(w), Z, Zr)
        assert _sin_angle(Z * sig, Zr * sig) <= 10 * bound + 16 * EPS
        if w == 2.0:
            assert sysm.residuals(2.0, Z[None])[0] <= 16 * sysm.N * EPS


def _piecewise_states(v):
    """Points and Gauss-point states of vector ``v`` propagated piece by piece with the
    elements' own matrices (Member.transfer_at, Element.transfer)."""
    lay, chain = v.layout, v.chain
    sysm, kind, w = lay.system, chain.kind, float(v.omega)
    before = {}
    for k, st in enumerate(sysm.steps):
        z = v.stations[k]
        for q, (j, x0, ell, _) in enumerate(st):
            before[(k, q)] = z
            e = chain.elements[j]
            if ell:
                z = e.transfer_at(w, ell, kind) @ z
            elif not e.fixed_components(kind):
                z = sysm.point_transfer(j, w) @ z
    pts = np.array([before[sysm.point_loc[j]] for j in range(chain.n_points - 1)] + [v.stations[-1]])
    gauss = np.array([chain.elements[j].transfer_at(w, lay.gx[i], kind) @ before[(k, q)]
                      for i, (k, q, j, _, _) in enumerate(lay.pieces)]).reshape(lay.P, -1, sysm.s)
    return pts, gauss


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_states_of_all_vectors_equal_each_piece_propagated_alone(name):
    cm = tm.modes(CHAINS[name], n=N_MODES)
    for v in cm.vectors:
        pts, gauss = _piecewise_states(v)
        scale = np.abs(pts).max()
        assert np.abs(v.points - pts).max() <= 1e-12 * scale
        if v.layout.P:
            assert np.abs(v.gauss_states - gauss).max() <= 1e-12 * scale
            assert np.array_equal(v.local_gauss_states.shape, gauss.shape)


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_batched_vectors_equal_the_per_mode_algorithm(name):
    cm = tm.modes(CHAINS[name], n=N_MODES)
    new, old = cm.vectors, _per_mode_vectors(cm)
    sysm = cm.layout.system
    k = 0
    while k < len(cm):
        m = int(cm.multiplicity[k])
        if m == 1 and not cm.rigid[k]:
            a, b = new[k], old[k]
            bound, _ = _angle_bound(sysm, float(cm.omega[k]), a.stations, b.stations)
            tol = 100 * (10 * bound + 16 * EPS)
            scale = np.abs(b.points).max()
            assert np.abs(a.points - b.points).max() <= tol * scale, (name, k)
            assert np.abs(a.gauss_states - b.gauss_states).max() <= tol * scale, (name, k)
        else:                              # a basis of the space is a choice: compare spans
            X = np.stack([v.points.ravel() for v in new[k:k + m]], 1)
            Y = np.stack([v.points.ravel() for v in old[k:k + m]], 1)
            Qx, Qy = np.linalg.qr(X)[0], np.linalg.qr(Y)[0]
            cosines = np.linalg.svd(Qx.T @ Qy, compute_uv=False)
            assert np.all(cosines >= 1 - 1e-12), (name, k, cosines)
        k += m
    o = cm.orthogonality()
    assert np.allclose(o.modal_mass, 1.0, rtol=1e-12, atol=0)


def test_max_normalisation_of_the_batch_equals_one_by_one():
    cm = tm.modes(CHAINS["mixed"], n=N_MODES).normalize("max")
    for a, b in zip(cm.vectors, _per_mode_vectors(cm)):
        scale = np.abs(b.points).max()
        assert np.abs(a.points - b.points).max() <= 1e-10 * scale
        assert np.abs(np.concatenate([a.points[:, 0], a.gauss_states[..., 0].ravel()])).max() == pytest.approx(1.0, rel=1e-12)


def test_many_vectors_are_evaluated_in_chunks(monkeypatch):
    """The vectors do not depend on the chunk size (memory bound): one vector per chunk
    gives the same vectors as all at once (equal to rounding)."""
    chain = CHAINS["cantilever"]
    ref = tm.modes(chain, n=N_MODES).vectors
    monkeypatch.setattr(mode_vectors, "CHUNK_FLOATS", 1)
    small = tm.modes(chain, n=N_MODES).vectors
    for a, b in zip(small, ref):
        assert np.abs(a.points - b.points).max() <= 16 * EPS * np.abs(b.points).max()
