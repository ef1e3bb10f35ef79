r"""Augmented eigenvectors of an MSTMM chain and their orthogonality.

An augmented eigenvector ``V^k`` stacks, body by body, the modal displacements of the chain:
values for lumped masses, disks and rigid bodies (their displacements at the input point:
``Y, Theta`` transverse, ``X, Y, Theta`` planar) and functions of ``x`` for members (beams,
rods, shafts; a planar beam's axial ``u`` and transverse ``v`` in its own axes).  With the
augmented operators, written from the element protocol only,

.. math::

    \langle M V^k, V^p\rangle = \sum_{\rm bodies} (C d^k)^T \operatorname{diag}(W)\, C d^p
        + \sum_{\rm fields} \int \rho\, w^k w^p\,dx = \delta_{kp} M_p

    \langle K V^k, V^p\rangle = \sum_{\rm fields} \int \frac{F^k F^p}{S}\,dx
        + \sum_{\rm springs} k\, \Delta d^k \Delta d^p = \delta_{kp}\,\omega_p^2 M_p

* bodies: ``M = C^T diag(W) C`` from :meth:`~vibkit.mstmm.base.Element.mass_factors` on the
  input displacements ``d`` (a rigid body: its mass at the centre of mass plus ``J``, so
  offsets couple translation and rotation);
* fields (:meth:`~vibkit.mstmm.members.Member.fields`): the displacement ``w`` with weight
  ``rho`` and the energy resultant ``F`` with ``1/S`` (:data:`ENERGY_SLOT`): bending
  ``rhoA v^2`` and ``M^2/EI`` (``EI v'' = M`` is taken from the state, so no derivative is
  formed numerically), wave ``rhoA u^2`` and ``N^2/EA`` (``rhoJ``, ``GJ`` for shafts);
* springs (:meth:`~vibkit.mstmm.base.Element.springs`): a connection spring's stretch
  ``d_O - d_I`` of its component, a ground spring's ``d_I``; dampers store no energy.

The integrals use Gauss-Legendre rules on pieces with ``lambda <= 5`` (16 points each, exact
to rounding for every mode the pieces were built for); :class:`ModeLayout` holds them.

Examples
--------
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.GroundSpring(k=100.0), tm.LumpedMass(m=2.0), tm.Beam(EI=1.0, rhoA=1.0, L=1.0)],
...              left="free", right="free")
>>> m = tm.modes(c, n=4)
>>> o = m.orthogonality()
>>> bool(o.error < 1e-11), o.modal_mass.round(12).tolist()
(True, [1.0, 1.0, 1.0, 1.0])
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import ModelError, ParameterError
from .members import to_local
from .mode_layout import ENERGY_SLOT, N_GAUSS, ModeLayout

__all__ = ["N_GAUSS", "ENERGY_SLOT", "ModeLayout", "AugmentedEigenvector", "AugmentedOrthogonality",
           "orthogonality"]

@dataclass(frozen=True, repr=False, eq=False)
class AugmentedEigenvector:
    """One augmented eigenvector (mode) of a chain: states everywhere, evaluated stably.

    Attributes
    ----------
    chain : Chain
    omega : float
        Natural frequency [rad/s].
    stations : ndarray, shape (n_stations, s)
        States at the multiple-shooting stations (internal; use :attr:`points`, :meth:`at`).
    layout : ModeLayout
        Stations, pieces and quadrature (shared by the modes of one chain).

    Notes
    -----
    ``v.points`` are the states at the connection points (``[Y, Theta, M, Q]`` transverse,
    ``[X, Y, Theta, M, Qx, Qy]`` planar, global axes), ``v.at(j, x)`` the state inside
    member ``j`` at distance ``x`` from its input, ``v.body(j)`` the body's coordinates
    (discrete bodies) or its displacement function (members).  Inside a step the state is
    propagated over at most ``lambda = GROUP_CAP = 5`` from the nearest station, so no
    exponential growth enters.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> v = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=1)[0]
    >>> Y, Theta, M, Q = v.at(0, np.array([0.0, 1.0]))
    >>> print(round(float(Y[1]), 6), round(float(M[0]), 3), abs(float(M[1])) < 1e-9)
    2.0 7.032 True
    """

    chain: object
    omega: float
    stations: np.ndarray
    layout: ModeLayout

    @property
    def system(self):
        """The shooting system the stations belong to."""
        return self.layout.system

    # -- propagation --------------------------------------------------------------------
    @cached_property
    def _piece_starts(self) -> dict:
        sysm, lay = self.layout.system, self.layout
        w = np.array(float(self.omega))
        Ue = {}
        if lay.P:
            U = lay.piece_transfer(float(self.omega))
            Ue = {(p[0], p[1]): U[i] for i, p in enumerate(lay.pieces)}
        starts = {}
        for k, st in enumerate(sysm.steps):
            z = self.stations[k]
            for q, (j, _, ell, _) in enumerate(st):
                starts[(k, q)] = z
                z = (Ue[(k, q)] if ell else sysm.point_transfer(j, w)) @ z
        return starts

    @cached_property
    def points(self) -> np.ndarray:
        """States at every connection point, shape ``(n_points, s)`` (point 0 = left end)."""
        sysm = self.layout.system
        out = np.empty((self.chain.n_points, sysm.s))
        for j in range(self.chain.n_points - 1):
            out[j] = self._piece_starts[sysm.point_loc[j]]
        out[-1] = self.stations[-1]
        return out

    @property
    def Y(self) -> np.ndarray:
        """First displacement component (Y, X or Theta_x; planar X) at every connection point."""
        return self.points[:, 0]

    def at(self, element: int, x) -> np.ndarray:
        """State inside member ``element`` at distance ``x`` [m] from its input.

        Returns shape ``(s,) + x.shape`` (components along axis 0, as
        :meth:`vibkit.mstmm.StateResponse.at`), so ``Y, Theta, M, Q = v.at(j, x)``
        (planar: ``X, Y, Theta, M, Qx, Qy`` in global axes).

        Raises
        ------
        ModelError
            If ``element`` is not a member (Beam, Rod, Shaft) of the chain.
        ParameterError
            If ``x`` lies outside ``[0, L]``.
        """
        e = _member(self.chain, element)
        x = e.positions(x)
        pcs = [(k, q, x0) for (k, q, j, x0, _) in self.layout.pieces if j == element]
        x0s = np.array([p[2] for p in pcs])
        idx = np.clip(np.searchsorted(x0s, x, side="right") - 1, 0, len(pcs) - 1)
        out = np.empty(x.shape + (self.layout.system.s,))
        for i, (k, q, x0) in enumerate(pcs):
            sel = idx == i
            if np.any(sel):
                U = e.transfer_at(float(self.omega), x[sel] - x0, self.chain.kind)
                out[sel] = U @ self._piece_starts[(k, q)]
        return np.moveaxis(out, -1, 0)

    def body(self, element: int):
        """Coordinates of body ``element``.

        Members: a function of ``x`` (vectorised) giving the displacement ``Y(x)`` (``X``,
        ``Theta_x``) in 1-D chains, and ``(X(x), Y(x))`` in global axes in planar chains
        (array ``(2,) + x.shape``).  Point elements: the displacements at the input point
        (``[Y, Theta]`` transverse, ``[X, Y, Theta]`` planar, ``[X]`` or ``[Theta_x]``
        otherwise; a rigid body's coordinates at its input point I).
        """
        if isinstance(element, bool) or not isinstance(element, (int, np.integer)) or \
                not 0 <= element < len(self.chain.elements):
            raise ParameterError(f"element must be an index in [0, {len(self.chain.elements)}); got {element!r}")
        if self.chain.elements[element].is_member:
            prim = list(self.layout.primary)
            if len(prim) == 1:
                return lambda x: self.at(element, x)[prim[0]]
            return lambda x: self.at(element, x)[prim]
        return self.points[element, :self.layout.nc].copy()

    # -- quadrature samples -------------------------------------------------------------
    @cached_property
    def gauss_states(self) -> np.ndarray:
        """States (global axes) at every Gauss point of every piece, ``(P, N_GAUSS, s)``."""
        lay = self.layout
        if not lay.P:
            return np.zeros((0, N_GAUSS, lay.system.s))
        Z0 = np.stack([self._piece_starts[(p[0], p[1])] for p in lay.pieces])   # (P, s)
        return lay.gauss_states(float(self.omega), Z0)

    @cached_property
    def local_gauss_states(self) -> np.ndarray:
        """:attr:`gauss_states` in member axes (``[u, v, theta, M, N, Q]`` planar)."""
        Z = self.gauss_states
        if not self.layout.P:
            return Z
        return np.swapaxes(to_local(self.layout.members, np.swapaxes(Z, 0, 1), self.chain.kind), 0, 1)

    def scaled(self, c: float) -> AugmentedEigenvector:
        """The same mode multiplied by ``c``."""
        return AugmentedEigenvector(self.chain, self.omega, self.stations * c, self.layout)

    def __repr__(self) -> str:
        with np.printoptions(precision=4, suppress=False, linewidth=100):
            return (f"AugmentedEigenvector(omega={self.omega:.10g} rad/s, "
                    f"{self.chain.state_names[0]} at points={self.Y})")


def _member(chain, element):
    if isinstance(element, bool) or not isinstance(element, (int, np.integer)) or \
            not 0 <= element < len(chain.elements):
        raise ParameterError(f"element must be an index in [0, {len(chain.elements)}); got {element!r}")
    e = chain.elements[element]
    if not e.is_member:
        raise ModelError(f"element {element} is a {type(e).__name__}, not a Beam, Rod or Shaft; "
                         "use .points (or .body(element)) for point elements and rigid bodies")
    return e


# -- augmented operators --------------------------------------------------------------------
def _mass_rows(v):
    """:meth:`ModeLayout.mass_rows` of vector ``v``."""
    return v.layout.mass_rows(v.local_gauss_states, v.points)


def _stiff_rows(v):
    """:meth:`ModeLayout.stiffness_rows` of vector ``v``."""
    return v.layout.stiffness_rows(v.local_gauss_states, v.points)


def mass_product(u, v) -> float:
    """<M u, v> of two augmented vectors of the same chain."""
    wu, a = _mass_rows(u)
    _, b = _mass_rows(v)
    return float(np.sum(wu * a * b))


def m_orthonormal(vecs):
    """M-orthonormal basis of a cluster of augmented vectors (Cholesky of the Gram matrix)."""
    rows = [_mass_rows(v) for v in vecs]
    W = rows[0][0]
    X = np.stack([r[1] for r in rows], 1)
    G = X.T @ (W[:, None] * X)
    L = np.linalg.cholesky(0.5 * (G + G.T))
    C = np.linalg.inv(L).T                      # new_j = sum_i C[i, j] old_i
    out = []
    for jn in range(len(vecs)):
        Z = sum(C[i, jn] * vecs[i].stations for i in range(len(vecs)))
        out.append(AugmentedEigenvector(vecs[0].chain, vecs[0].omega, Z, vecs[0].layout))
    return out


def refined(vecs, free, omega: float):
    """Rayleigh-Ritz of the null vectors ``vecs`` at ``omega`` with the free rigid motions.

    ``free`` are the chain's free rigid motions (at omega = 0).  The shooting matrix at a
    low frequency is near-singular along them too (residual ~ omega^2), so a null vector is
    fixed only modulo their span; the augmented operators are exact on rigid motions (no
    bending, springs stretched only by the motion itself) and resolve the combination.  The
    basis is M-orthonormal: the free motions, and the parts of the null vectors M-orthogonal
    to them (the elastic parts, small for a mode carried by soft ground springs, but exact to
    their own rounding), so nothing cancels.  In that basis the Galerkin condition at the
    known frequency, ``(H - omega^2 G) c = 0``, is solved for its ``len(vecs)``-dimensional
    null space (an exact eigenvector in the span is reproduced exactly); for a multiple root
    the basis of that space is then made M-orthonormal and K-diagonal.  Also used without
    free motions, for multiple roots alone.
    """
    from scipy.linalg import eigh

    basis = list(vecs) + list(free)
    m = len(vecs)
    mrows = [_mass_rows(v) for v in basis]
    krows = [_stiff_rows(v) for v in basis]
    W = mrows[0][0]
    X = np.stack([r[1] for r in mrows], 1)
    Xk = np.stack([r[1] for r in krows], 1) if krows[0][1].size else None
    eps = np.finfo(float).eps

    def orthonormal(C, ref=0.0):
        """M-orthonormal combinations (columns over ``basis``) of the columns C, massless
        dropped: mass below rounding of the largest, or below ``ref`` (a mass the columns
        had before a projection)."""
        V = X @ C
        G = V.T @ (W[:, None] * V)
        lam, Q = eigh(0.5 * (G + G.T))
        keep = lam > max(C.shape[1] * eps * max(lam.max(), 0.0), ref)
        return C @ (Q[:, keep] / np.sqrt(lam[keep]))

    def gram(C, Xr, Wr):
        V = Xr @ C
        return V.T @ (Wr[:, None] * V)

    E = np.eye(len(basis))
    F = orthonormal(E[:, m:]) if free else np.zeros((len(basis), 0))
    Z = E[:, :m]
    Zo = Z
    if F.shape[1]:
        Yu = (X @ F).T @ (W[:, None] * (X @ Z))                 # the null vectors' parts along F
        Z = Z - F @ Yu                                            # parts M-orthogonal to F
        # a remainder within the rounding of the null vectors' own values (relative amplitude
        # 16 sqrt(rows) eps) carries no information: the null vectors lie in the span of the
        # free motions (a chain whose every mass moves rigidly, e.g. a body on ground springs)
        floor = (16 * np.sqrt(W.size) * eps) ** 2 * float(np.max(np.diag(gram(E[:, :m], X, W))))
        Zo = orthonormal(Z, floor)
        if Zo.shape[1] < m:
            return _within_free(vecs, basis, F, Yu, X, W, krows, omega, gram)
    C = np.concatenate([Zo, F], 1)
    V = X @ C
    G = V.T @ (W[:, None] * V)
    H = np.zeros_like(G)
    if Xk is not None:
        Vk = Xk @ C
        H = Vk.T @ (krows[0][0][:, None] * Vk)
    # Galerkin condition at the known frequency: the m-dimensional null space of H - w^2 G,
    # solved after the symmetric scaling by 1/sqrt(H_ii + w^2 G_ii): the blocks are graded
    # (a soft mode's Ritz values ~1e-14 beside an elastic part's ~1e2), and only relative
    # to each row's own size are the small values resolved (a plain eigh of H is accurate to
    # eps * |H| only, and would mix a rigid-body mode with a soft mode)
    Y = _galerkin_null(H, G, omega, m)
    if m > 1:                 # a multiple root: M-orthonormal, K-diagonal basis of its space
        _, R = eigh(Y.T @ (0.5 * (H + H.T)) @ Y, Y.T @ (0.5 * (G + G.T)) @ Y)
        Y = Y @ R
    C = C @ Y
    out = []
    for jn in range(m):
        Zs = sum(C[i, jn] * basis[i].stations for i in range(len(basis)))
        out.append(AugmentedEigenvector(vecs[0].chain, float(omega), Zs, vecs[0].layout))
    return out


def _galerkin_null(H, G, omega, m):
    """The ``m``-dimensional null space of ``H - omega^2 G`` (columns), after the symmetric
    scaling by ``1/sqrt(H_ii + omega^2 G_ii)`` (see :func:`refined`)."""
    A = 0.5 * (H + H.T) - omega**2 * 0.5 * (G + G.T)
    d = 1.0 / np.sqrt(np.abs(np.diag(H)) + omega**2 * np.abs(np.diag(G)))
    _, _, Vt = np.linalg.svd(d[:, None] * A * d)
    return d[:, None] * Vt[-m:].T


def _within_free(vecs, basis, F, Yu, X, W, krows, omega, gram):
    """Refined null vectors whose displacements lie in the span of the free motions ``F``.

    The Galerkin condition within ``F`` gives the mode's displacements ``F y``; each null
    vector ``u`` (whose forces are the mode's, the free motions carry none) keeps its
    component along ``y`` and loses its other components along ``F``:
    ``u - F (I - y y^T) F^T M u``.  A multiple root is then made M-orthonormal and
    K-diagonal among the corrected vectors.
    """
    m = len(vecs)
    H = gram(F, np.stack([r[1] for r in krows], 1), krows[0][0]) if krows[0][1].size else \
        np.zeros((F.shape[1], F.shape[1]))
    Y, _ = np.linalg.qr(_galerkin_null(H, np.eye(F.shape[1]), omega, m))
    C = np.eye(len(basis))[:, :m] - F @ (Yu - Y @ (Y.T @ Yu))
    out = [AugmentedEigenvector(vecs[0].chain, float(omega),
                                sum(C[i, jn] * basis[i].stations for i in range(len(basis))), vecs[0].layout)
           for jn in range(m)]
    return refined(out, (), omega) if m > 1 else out


def normalized(v, how: str):
    """Unit modal mass (or max |displacement| = 1), largest displacement positive.

    The displacements compared are the translations (``Kind.translations``) at the
    points and inside the members; a chain without members compares every displacement
    component at its points."""
    lay = v.layout
    prim = list(lay.primary)
    if lay.P:
        disp = np.concatenate([v.points[:, prim].T.ravel(), np.moveaxis(v.gauss_states[..., prim], -1, 0).ravel()])
    else:
        disp = v.points[:, :lay.nc].T.ravel()
    i = int(np.argmax(np.abs(disp) >= np.abs(disp).max() * (1 - 1e-9)))
    sign = -1.0 if disp[i] < 0 else 1.0
    if how == "mass":
        mm = mass_product(v, v)
        return v.scaled(sign / np.sqrt(mm))
    return v.scaled(sign / np.abs(disp[i]))


@dataclass(frozen=True, repr=False, eq=False)
class AugmentedOrthogonality:
    """Augmented mass and stiffness products of a set of augmented eigenvectors.

    Attributes
    ----------
    mass : ndarray (n, n)
        ``<M V^k, V^p>`` (diagonal; the identity for unit-modal-mass vectors).
    stiffness : ndarray (n, n)
        ``<K V^k, V^p>`` (diagonal, ``omega_k^2 M_k``).
    omega : ndarray
        Frequencies of the vectors [rad/s].
    error : float
        Largest normalised off-diagonal entry, ``max(mass_error, stiffness_error)``.
    mass_error, stiffness_error : float
        ``|M_kp| / sqrt(M_kk M_pp)`` and ``|K_kp| / (sqrt(M_kk M_pp) max omega^2)``, k != p.
    rayleigh_error : float
        ``max_k |K_kk - omega_k^2 M_kk| / (max omega^2 M_kk)``: the check
        ``<K V^k, V^k> = omega_k^2 M_k``.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    omega: np.ndarray
    error: float
    mass_error: float
    stiffness_error: float
    rayleigh_error: float

    @property
    def modal_mass(self) -> np.ndarray:
        """Generalised masses ``M_k = <M V^k, V^k>``."""
        return np.diag(self.mass).copy()

    @property
    def modal_stiffness(self) -> np.ndarray:
        """Generalised stiffnesses ``K_k = <K V^k, V^k> = omega_k^2 M_k``."""
        return np.diag(self.stiffness).copy()

    def __repr__(self) -> str:
        with np.printoptions(precision=4, suppress=True, linewidth=100):
            return (f"AugmentedOrthogonality(error={self.error:.3e}, "
                    f"rayleigh_error={self.rayleigh_error:.3e})\n<M V^k, V^p> =\n{self.mass}\n"
                    f"<K V^k, V^p> =\n{self.stiffness}")


def vector_list(vectors) -> list:
    """The augmented eigenvectors of ``vectors`` (a ``ChainModes`` or a sequence; one vector
    alone is not a sequence) as a list, all of one chain; the one check of every function
    taking vectors.

    Raises
    ------
    ParameterError
        Not modes or a non-empty sequence of AugmentedEigenvector.
    ModelError
        Vectors of different chains.
    """
    try:
        vecs = [] if isinstance(vectors, AugmentedEigenvector) else list(getattr(vectors, "vectors", vectors))
    except TypeError:
        vecs = []
    if not vecs or not all(isinstance(v, AugmentedEigenvector) for v in vecs):
        raise ParameterError("vectors must be modes (vibkit.mstmm.modes) or a non-empty sequence of "
                             f"AugmentedEigenvector; got {type(vectors).__name__}")
    if any(v.chain is not vecs[0].chain for v in vecs):
        raise ModelError("all vectors must belong to the same chain")
    return vecs


def orthogonality(vectors) -> AugmentedOrthogonality:
    """Augmented mass and stiffness products of augmented eigenvectors of one chain.

    Parameters
    ----------
    vectors : sequence of AugmentedEigenvector
        Vectors of one chain (the quadrature is fixed by the pieces, :data:`N_GAUSS` points
        on each, exact to rounding for every mode the pieces were built for).

    Returns
    -------
    AugmentedOrthogonality

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=5)
    >>> bool(m.orthogonality().error < 1e-12)
    True
    """
    vectors = vector_list(vectors)
    mrows = [_mass_rows(v) for v in vectors]
    krows = [_stiff_rows(v) for v in vectors]
    Xm = np.stack([r[1] for r in mrows], 1)
    Xk = np.stack([r[1] for r in krows], 1)
    Mg = Xm.T @ (mrows[0][0][:, None] * Xm)
    Kg = Xk.T @ (krows[0][0][:, None] * Xk) if Xk.size else np.zeros_like(Mg)
    om = np.array([v.omega for v in vectors])
    d = np.sqrt(np.abs(np.diag(Mg)))
    norm = np.outer(d, d)
    off = ~np.eye(len(vectors), dtype=bool)
    w2 = max(float(np.max(om**2)), np.finfo(float).tiny)
    me = float(np.max(np.abs(Mg[off]) / norm[off])) if off.any() else 0.0
    ke = float(np.max(np.abs(Kg[off]) / (norm[off] * w2))) if off.any() else 0.0
    ray = float(np.max(np.abs(np.diag(Kg) - om**2 * np.diag(Mg))) / (w2 * np.max(np.diag(Mg))))
    return AugmentedOrthogonality(Mg, Kg, om, max(me, ke), me, ke, ray)
