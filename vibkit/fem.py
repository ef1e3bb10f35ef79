r"""Finite elements for comparison with MSTMM: Hermite beams, linear rods and shafts, frames.

Element matrices (DOFs ``[Y_I, Theta_I, Y_O, Theta_O]`` for beams, ``[X_I, X_O]`` for rods,
same signs as :mod:`vibkit.mstmm.elements`: ``Theta = Y'`` counter-clockwise)::

    beam  k = EI/l^3 [[12, 6l, -12, 6l], [6l, 4l^2, -6l, 2l^2], [-12, -6l, 12, -6l],
                      [6l, 2l^2, -6l, 4l^2]]
          m = rhoA l/420 [[156, 22l, 54, -13l], [22l, 4l^2, 13l, -3l^2],
                          [54, 13l, 156, -22l], [-13l, -3l^2, -22l, 4l^2]]   (consistent)
    rod   k = EA/l [[1, -1], [-1, 1]],   m = rhoA l/6 [[2, 1], [1, 2]]

Hermite cubics are the exact static deflection shapes of a uniform beam, so with consistent
load vectors (``q l/2, q l^2/12, q l/2, -q l^2/12``) static nodal values are exact.  With
consistent mass the frequencies converge from above, at rate ``h^4`` for beams and ``h^2``
for rods.

:func:`from_chain` turns an MSTMM :class:`~vibkit.mstmm.Chain` of any kind into matrices:
every connection point is a node with its displacement DOFs (``Y, Theta`` transverse;
``X`` or ``Theta_x``; ``X, Y, Theta`` planar), members are meshed with their own element
matrices (:meth:`~vibkit.mstmm.members.Member.fem_matrices`: a planar beam is a frame
element, Hermite bending plus linear axial, rotated), and point elements tie the nodes by
constraints (``e.tie``: a lumped mass passes the displacements, a rigid body
``Y_O = Y_I + L Theta_I``, a support holds components), eliminated master-slave
(``u_all = T u``).

Examples
--------
>>> import numpy as np
>>> import vibkit as vk
>>> from vibkit import fem
>>> s = fem.beam(EI=1.0, rhoA=1.0, L=1.0, n_elements=16)        # cantilever
>>> print((np.sqrt(vk.modes(s).omega[:2])).round(5))             # beta_n L = 1.87510, 4.69409
[1.8751  4.69409]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import option, positive_int, readonly, scalar
from ._condensation import assemble, condense_massless
from ._fem_structure import FESystem, rigid_motion_columns
from .errors import ParameterError
from .system import System

__all__ = ["beam_element", "rod_element", "shaft_element", "beam", "rod", "from_chain", "FEModel",
           "FESystem", "STATIC_RESOLUTION"]

#: ``FEModel.static`` refuses a solution whose error bound ``eps * cond`` reaches this value.
STATIC_RESOLUTION = 1e-2


def _representable(kind: str, l: float, scales: dict) -> None:
    """Refuse an element whose matrix entries leave the double range (``EI / l^3`` with
    ``l = 1e-120`` is 1e360): ``scales`` maps a label to ``(coefficient, powers of l)``, the
    entries being ``coefficient * l^p`` times O(1) numbers."""
    for label, (coef, powers) in scales.items():
        if coef == 0.0:
            continue
        exponents = np.log10(coef) + np.log10(l) * np.asarray(powers, float)
        worst = float(exponents[np.argmax(np.abs(exponents))])
        if abs(worst) > 300:
            raise ParameterError(
                f"{kind} element with l={l!r}: its {label} entries reach 10^{worst:.0f}, outside "
                "the range double precision can work with (10^-300 .. 10^300); express lengths, "
                "masses and times in other units")


#: Powers of the element length in the stiffness and mass entries of each field law.
_POWERS = {"bending": ((-3, -2, -1), (1, 2, 3)), "wave": ((-1,), (1,))}


def _law_matrices(label: str, law: str, S: float, rho: float, l: float):
    """:func:`vibkit.mstmm.fields.fem_matrices`, refused by name when its entries leave the
    double range."""
    from .mstmm import fields

    ks, ms = _POWERS[law]
    _representable(label, l, {"stiffness": (S, ks), "mass": (rho, ms)})
    return fields.fem_matrices(law, S, rho, l)


def beam_element(EI, rhoA, l) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a Hermite Euler-Bernoulli beam element.

    Parameters
    ----------
    EI : float
        Bending stiffness [N m^2], > 0.
    rhoA : float
        Mass per length [kg/m], >= 0.
    l : float
        Element length [m], > 0.

    Returns
    -------
    k, m : ndarray, shape (4, 4)
        DOFs ``[Y_I, Theta_I, Y_O, Theta_O]`` [m, rad] (the ``"bending"`` law of
        :func:`vibkit.mstmm.fields.fem_matrices`).

    Examples
    --------
    >>> k, m = beam_element(1.0, 420.0, 1.0)
    >>> print(k[0], m[0])
    [ 12.   6. -12.   6.] [156.  22.  54. -13.]
    """
    EI = scalar("EI", EI, positive=True)
    rhoA = scalar("rhoA", rhoA, nonnegative=True)
    l = scalar("l", l, positive=True)
    return _law_matrices("beam", "bending", EI, rhoA, l)


def rod_element(EA, rhoA, l) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a linear rod element, DOFs ``[X_I, X_O]`` (the
    ``"wave"`` law of :func:`vibkit.mstmm.fields.fem_matrices`).

    Examples
    --------
    >>> k, m = rod_element(2.0, 6.0, 1.0)
    >>> print(k[0], m[0])
    [ 2. -2.] [2. 1.]
    """
    EA = scalar("EA", EA, positive=True)
    rhoA = scalar("rhoA", rhoA, nonnegative=True)
    l = scalar("l", l, positive=True)
    return _law_matrices("rod", "wave", EA, rhoA, l)


def shaft_element(GJ, rhoJ, l) -> tuple[np.ndarray, np.ndarray]:
    """Linear torsion element (same as :func:`rod_element` with GJ, rhoJ), DOFs ``[Theta_I, Theta_O]``."""
    return rod_element(GJ, rhoJ, l)


@dataclass(frozen=True, repr=False, eq=False)
class FEModel:
    """Finite-element matrices of a chain, with the map from connection points to DOFs.

    Attributes
    ----------
    K, M, C : ndarray, shape (n, n)
        Reduced stiffness, mass and damping matrices (constraints eliminated).
    dofs : tuple of str
        Names of the reduced DOFs, e.g. ``"Y@p3"`` (point 3) or ``"Theta@e2.n1"`` (node 1
        inside element 2).
    T : ndarray, shape (n_all, n)
        Full nodal displacements ``u_all = T u``.
    point_rows : ndarray of int, shape (n_points, d)
        Rows of ``u_all`` holding the displacement DOFs of each connection point
        (``chain.kind_info.displacement_names``: ``Y, Theta``; ``X``; ``X, Y, Theta`` planar).
    x_all : ndarray, shape (n_all,) or (n_all, 2)
        Position of the node of every full DOF [m]: axial (1-D kinds) or ``(x, y)`` (planar).
    chain : Chain
    condensed : tuple of str
        Names of the massless DOFs that were condensed out (static condensation, exact for
        DOFs without mass): e.g. the rotation at a LumpedMass with ``J = 0`` behind a
        RotationalSpring, or a point between two springs.  Their motion follows the masters,
        ``u_all = T u``, plus the static share of loads that act on them
        (:meth:`point_displacements` with ``loads=``).
    rigid_motions : ndarray, shape (n, k)
        The rigid-body motions of the reduced DOFs, from the chain's structure (exact
        arithmetic, :func:`vibkit.mstmm.rigid.rigid_motions`); ``k = 0`` when the model is
        restrained.  None if the chain has a rigid motion only through DOFs left out of the
        model (a turn of massless points), when the numerical test of :func:`vibkit.modes`
        decides.
    """

    K: np.ndarray
    M: np.ndarray
    C: np.ndarray
    dofs: tuple
    T: np.ndarray
    point_rows: np.ndarray
    x_all: np.ndarray
    chain: object
    _uniform: tuple
    condensed: tuple = ()
    _static: tuple | None = None
    rigid_motions: np.ndarray | None = None

    @property
    def system(self) -> System:
        """The classic :class:`vibkit.System` of the reduced DOFs.

        Massless DOFs are condensed out (:attr:`condensed`), so M is positive definite unless
        a mass is rank-deficient on its own (a RigidBody with ``J = 0`` whose centre of mass is
        off its input point and nothing else massive there), which System refuses.  It is an
        :class:`FESystem` carrying :attr:`rigid_motions`, so that :func:`vibkit.modes` takes the
        rigid-body modes from the structure.
        """
        C = self.C if np.any(self.C) else None
        if self.rigid_motions is None:
            return System(self.M, self.K, C, dofs=self.dofs)
        return FESystem(self.M, self.K, C, dofs=self.dofs, rigid_motions=self.rigid_motions)

    def load_vector(self, loads) -> np.ndarray:
        """Consistent load vector in the reduced DOFs for MSTMM PointLoad/UniformLoad."""
        return self.T.T @ self._full_load(loads)

    def _full_load(self, loads) -> np.ndarray:
        """The consistent load on every full DOF (before constraints and condensation).

        A point load puts its generalised forces (:func:`vibkit.mstmm.loads.point_components`)
        on its point's DOFs.  A uniform load ``q`` along a member field is ``int N^T q dx``,
        which is ``(q / rho) M_e t`` with ``t`` the unit translation of that field at both
        nodes (Hermite and linear shape functions reproduce a translation exactly, so
        ``M_e t = rho int N^T dx``): ``q [l/2, l^2/12, l/2, -l^2/12]`` for bending,
        ``q [l/2, l/2]`` axially, rotated with the member.
        """
        from .mstmm.loads import PointLoad, check_loads, field_index, point_components

        loads = check_loads(self.chain, loads)
        vals = [v for ld in loads for _, v in ld.amplitudes()]
        if any(callable(v) for v in vals):
            raise ParameterError("load_vector needs numeric amplitudes; got a callable of t")
        f = np.zeros(self.T.shape[0], dtype=np.result_type(float, *vals) if vals else float)
        kind = self.chain.kind
        for ld in loads:
            if isinstance(ld, PointLoad):
                rows = self.point_rows[ld.at]
                for comp, v, _ in point_components(kind, ld):
                    f[rows[comp]] += v
            else:
                pieces, Me = self._uniform[ld.element]
                fld = self.chain.elements[ld.element].fields(kind)[field_index(self.chain, ld)]
                piece_load = (ld.q / fld.rho) * (Me @ self._translation(ld.element, fld))
                for rows in pieces:
                    f[rows] += piece_load
        return f

    def _translation(self, element: int, fld) -> np.ndarray:
        """Unit translation of member field ``fld`` at both nodes, in global DOFs ``[d_I, d_O]``."""
        from .mstmm.members import rotation

        e, kd = self.chain.elements[element], self.chain.kind_info
        t = np.zeros(2 * kd.nc)
        t[[fld.dofs[0], fld.dofs[len(fld.dofs) // 2]]] = 1.0
        R = rotation(e.angle_in(self.chain.kind), self.chain.kind)[:kd.nc, :kd.nc]
        return np.concatenate([R @ t[:kd.nc], R @ t[kd.nc:]])

    def static(self, loads) -> np.ndarray:
        """Static displacements ``u`` (reduced DOFs) solving ``K u = f``.

        Singularity is decided by structure: K is singular exactly when the chain has a
        rigid-body motion (:func:`vibkit.mstmm.shooting.check_restrained`, exact arithmetic), never
        by a small eigenvalue (a clamped beam of 1000 elements has ``lambda_min / lambda_max
        ~ 4e-14``).  Otherwise K is positive definite and is solved by Cholesky after a
        symmetric diagonal scaling; the relative error is then bounded by about ``eps *
        cond`` (``cond`` of the scaled K, which grows like the number of elements to the
        fourth power for beams: 2e-3 at 1000 elements, 3.5e-2 at 2000; after one step of
        iterative refinement the tip deflection of a cantilever is within 4e-6 and 1e-4 of
        ``P L^3 / 3 EI``).  The bound is what is guaranteed, so a solution is returned only
        where it stays below 1e-2: a fine mesh up to about 1300 elements per unit-length
        cantilever; beyond, or with a joint 1e13 times stiffer than the members (whose error
        the bound does reach: 0.6 % at 1e14), a clear error says why.

        Raises
        ------
        SingularStiffnessError
            If the chain can move as a rigid body (unrestrained).
        ParameterError
            If ``eps * cond`` reaches ``STATIC_RESOLUTION`` = 1e-2: the stored stiffness matrix
            does not resolve the static solution to two digits (a Hermite cantilever of about
            1300 elements or more, or a joint or spring many orders of magnitude stiffer than
            the members); use fewer elements (Hermite elements are nodally exact in statics
            with any number).
        """
        from scipy.linalg import LinAlgError, cho_factor, cho_solve, get_lapack_funcs

        from .mstmm.shooting import check_restrained

        f = self.load_vector(loads)
        check_restrained(self.chain)
        d = 1.0 / np.sqrt(np.diag(self.K))
        Ks = self.K * d[:, None] * d[None, :]
        try:
            cf = cho_factor(Ks)
        except LinAlgError:
            rcond = 0.0
        else:
            pocon = get_lapack_funcs("pocon", (Ks,))
            rcond = float(pocon(cf[0], float(np.linalg.norm(Ks, 1)), uplo="L" if cf[1] else "U")[0])
        bound = np.finfo(float).eps / max(rcond, np.finfo(float).tiny)
        if not bound < STATIC_RESOLUTION:
            raise ParameterError(
                f"the FE stiffness matrix does not resolve the static solution in double "
                f"precision: its condition number after scaling is ~{1 / max(rcond, np.finfo(float).tiny):.1e}, "
                f"so eps * cond = {bound:.2g} bounds the relative error, above {STATIC_RESOLUTION:g} "
                f"(element stiffnesses such as EI / h^3 of a very fine mesh, or a joint "
                f"many orders of magnitude stiffer than the members); use fewer elements per "
                f"member (Hermite elements are nodally exact in statics with any number of them)")
        # one step of iterative refinement: the residual of the scaled system, solved again
        # (a tenth of the error of a fine mesh: 4e-5 -> 4e-6 at 1000 elements, 6e-4 -> 1e-4 at 2000)
        y = cho_solve(cf, d * f)
        y = y + cho_solve(cf, d * f - Ks @ y)
        return d * y

    def point_displacements(self, u, loads=()) -> np.ndarray:
        """Displacements of every connection point, shape ``(n_points, d)`` (``Y, Theta``; ``X``;
        planar ``X, Y, Theta``).

        ``loads``: the loads acting at this instant, needed only if one of them acts on a
        condensed massless DOF (:attr:`condensed`), whose displacement then has the static share
        ``K_ss^{-1} f_s`` besides ``T u``.
        """
        u_all = self.T @ np.asarray(u)
        if self._static is not None and loads:
            A, Ts = self._static
            u_all = u_all + A @ (Ts.T @ self._full_load(loads))
        return u_all[self.point_rows]

    def __repr__(self) -> str:
        return (f"FEModel({self.K.shape[0]} DOFs of a {self.chain.kind} chain with "
                f"{self.chain.n_points} points)")


class _Assembler:
    """Full DOFs (``nc`` displacement components per node) and the element parts on them."""

    def __init__(self, names: tuple, planar: bool):
        self.labels = names
        self.d = len(names)
        self.planar = planar
        self.names: list[str] = []
        self.x: list = []
        self.k: list = []        # (rows, matrix)
        self.m: list = []
        self.c: list = []
        self.ties: list = []     # (dependent row, {row: coef})  u_dep = sum coef u_row
        self.zeros: list = []

    def node(self, label: str, xy) -> np.ndarray:
        start = len(self.names)
        for nm in self.labels:
            self.names.append(f"{nm}@{label}")
            self.x.append(tuple(xy) if self.planar else xy[0])
        return np.arange(start, start + self.d)

    def member(self, e, kind, n, p_in, xy_in, xy_out, label) -> tuple:
        """Mesh a member with ``n`` elements; returns the output node and its pieces."""
        l = e.L / n
        for f in e.fields(kind):         # refused by name before any entry overflows
            _law_matrices(f"{type(e).__name__} {f.law}", f.law, f.S, f.rho, l)
        K, M = e.fem_matrices(l, kind)
        xy_in, xy_out = np.asarray(xy_in, float), np.asarray(xy_out, float)
        nodes = [p_in] + [self.node(f"{label}.n{j}", xy_in + (xy_out - xy_in) * (j / n))
                          for j in range(1, n)]
        return nodes, K, M, l

    def point_element(self, e, kind, p_in, p_out) -> None:
        """Ties (``e.tie``), springs and dampers (``e.springs``), mass (``e.mass_factors``)
        and held components (``e.fixed_components``) of a point element or rigid body."""
        T, released = e.tie(kind)
        for i in range(self.d):
            if i not in released:
                self.ties.append((p_out[i], {p_in[j]: float(T[i][j]) for j in range(self.d) if T[i][j]}))
        for comp, k, c, ground in e.springs(kind):
            rows = p_in[[comp]] if ground else np.array([p_in[comp], p_out[comp]])
            unit = np.array([[1.0]]) if ground else np.array([[1.0, -1.0], [-1.0, 1.0]])
            if k:
                self.k.append((rows, k * unit))
            if c:
                self.c.append((rows, c * unit))
        mf = e.mass_factors(kind)
        if mf is not None:
            W, C = mf
            self.m.append((p_in, C.T @ (W[:, None] * C)))
        self.zeros.extend(p_in[list(e.fixed_components(kind))])


def _mesh_counts(chain, elements_per_member):
    n_el = len(chain.elements)
    if isinstance(elements_per_member, (int, np.integer)) and not isinstance(elements_per_member, bool):
        counts = [positive_int("elements_per_member", elements_per_member)] * n_el
    else:
        try:
            counts = [positive_int(f"elements_per_member[{i}]", v) for i, v in enumerate(elements_per_member)]
        except TypeError:
            raise ParameterError("elements_per_member must be a positive int or one per element; "
                                 f"got {elements_per_member!r}") from None
        if len(counts) != n_el:
            raise ParameterError(f"elements_per_member must have {n_el} entries (one per element); "
                                 f"got {len(counts)}")
    return [c if e.is_member else 1 for c, e in zip(counts, chain.elements)]


def from_chain(chain, *, elements_per_member=8) -> FEModel:
    """Finite-element model of an MSTMM chain (members, masses, bodies, springs, supports).

    Parameters
    ----------
    chain : vibkit.mstmm.Chain
        Any kind; a planar chain gives frame elements (Hermite bending plus linear axial,
        rotated to the member's angle) with the DOFs ``X, Y, Theta`` at every node.
    elements_per_member : int or sequence of int
        Finite elements per member (Beam/Rod/Shaft; one value, or one per chain element).

    Returns
    -------
    FEModel
        ``.system`` (a :class:`vibkit.System`), ``.load_vector(loads)``, ``.static(loads)``,
        ``.point_displacements(u)``, ``.condensed`` (massless DOFs condensed out).

    Raises
    ------
    ModelError
        If ``chain`` is not a Chain; if a damper acts on a massless DOF (a first-order
        motion, with no ``M x'' + C x' + K x = f`` model), or massless DOFs can move without
        strain (a massless mechanism).

    Notes
    -----
    Assembled from the element protocol (:class:`~vibkit.mstmm.base.Element`) alone: members
    contribute :meth:`~vibkit.mstmm.members.Member.fem_matrices`; every other element ties
    its output point to its input (``e.tie``: ``d_O = T d_I`` except the released components
    of a spring), puts springs and dampers between points or to ground (``e.springs``), its
    mass ``C^T diag(W) C`` on the input point (``e.mass_factors``) and holds components
    (``e.fixed_components``).  DOFs that carry neither mass nor stiffness (the rotations of a
    transverse chain of shear springs and point masses without rotary inertia) are left out:
    they do not move.  DOFs that carry stiffness but no mass (the rotation at a LumpedMass with
    ``J = 0`` behind a RotationalSpring, a point between two springs) are condensed out
    statically, which is exact for massless DOFs, so ``M`` is positive definite; their names
    are in ``.condensed``.

    Examples
    --------
    >>> from vibkit import mstmm as tm, fem
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    >>> mdl = fem.from_chain(c)
    >>> mdl.dofs, mdl.K.tolist(), mdl.M.tolist()
    (('X@p1',), [[4.0]], [[1.0]])
    """
    from .mstmm.chain import check_chain

    chain = check_chain(chain)
    kind, kd = chain.kind, chain.kind_info
    counts = _mesh_counts(chain, elements_per_member)
    a = _Assembler(kd.displacement_names, kd.planar)
    xy = np.array(chain.point_positions(), float).reshape(chain.n_points, -1)
    pts = [a.node("p0", xy[0])]
    uniform = []
    for i, e in enumerate(chain.elements):
        p_in = pts[-1]
        pieces = []
        if e.is_member:
            nodes, K, M, l = a.member(e, kind, counts[i], p_in, xy[i], xy[i + 1], f"e{i}")
            nodes.append(a.node(f"p{i + 1}", xy[i + 1]))
            for j in range(counts[i]):
                rows = np.concatenate([nodes[j], nodes[j + 1]])
                a.k.append((rows, K))
                a.m.append((rows, M))
                pieces.append(rows)
            pts.append(nodes[-1])
            uniform.append((tuple(pieces), M))
        else:
            pts.append(a.node(f"p{i + 1}", xy[i + 1]))
            a.point_element(e, kind, p_in, pts[-1])
            uniform.append(((), None))
    for end, p in ((chain.left, pts[0]), (chain.right, pts[-1])):   # boundary conditions
        a.zeros.extend(p[list(kd.fixed(end))])
    n_all = len(a.names)
    Ts, masters = _constraints(n_all, a.ties, a.zeros)
    # symmetrised while sparse (the same sums 0.5 (a_ij + a_ji) as dense, without transposing
    # n x n arrays: 2000 beam elements spent 1.4 s there)
    K, M, C = ((0.5 * (S + S.T)).toarray() for S in (Ts.T @ assemble(parts, n_all) @ Ts
                                                      for parts in (a.k, a.m, a.c)))
    T = Ts.toarray()
    names = [a.names[j] for j in masters]
    # drop reduced DOFs with no mass, stiffness or damping at all (they cannot move)
    live = np.flatnonzero(np.any(K != 0, axis=1) | np.any(M != 0, axis=1) | np.any(C != 0, axis=1))
    if live.size < len(names):
        T, names = T[:, live], [names[j] for j in live]
        K, M, C = (A[np.ix_(live, live)] for A in (K, M, C))
    K, M, C, T, names, condensed, static = condense_massless(K, M, C, T, names, a.k)
    N = rigid_motion_columns(chain, a.names, a.x, a.d, names)
    return FEModel(readonly(K), readonly(M), readonly(C), tuple(names), readonly(T),
                   readonly(np.array(pts)), readonly(np.array(a.x, float)), chain, tuple(uniform),
                   tuple(condensed), static, None if N is None else readonly(N))


def _constraints(n_all, ties, zeros):
    """Master-slave elimination: ``u_all = T u`` with ties and zero conditions applied in order.

    Each full DOF is a sparse combination ``{master: coefficient}``; a tie replaces a
    dependent DOF by a combination of earlier ones, a zero condition eliminates the master
    with the largest coefficient of that DOF's combination.
    """
    from scipy.sparse import csr_matrix

    rows = [{j: 1.0} for j in range(n_all)]
    for dep, combo in ties:                       # dependents are always later than their masters
        new: dict = {}
        for r, coef in combo.items():
            for mst, v in rows[r].items():
                new[mst] = new.get(mst, 0.0) + coef * v
        rows[dep] = new
    for z in zeros:
        g = {k: v for k, v in rows[z].items() if v != 0.0}
        if not g:
            continue
        p = max(g, key=lambda k: abs(g[k]))
        sub = {k: -v / g[p] for k, v in g.items() if k != p}     # q_p = sum sub_k q_k
        for row in rows:
            if p in row:
                c = row.pop(p)
                for k, v in sub.items():
                    row[k] = row.get(k, 0.0) + c * v
    masters = sorted({k for row in rows for k, v in row.items() if v != 0.0})
    col = {m: j for j, m in enumerate(masters)}
    data, ri, ci = [], [], []
    for i, row in enumerate(rows):
        for k, v in row.items():
            if v != 0.0:
                data.append(v)
                ri.append(i)
                ci.append(col[k])
    return csr_matrix((data, (ri, ci)), shape=(n_all, len(masters))), masters


def beam(EI, rhoA, L, n_elements, *, left="clamped", right="free", tip_mass=0.0,
         tip_inertia=0.0) -> System:
    """A uniform Euler-Bernoulli beam meshed with ``n_elements`` Hermite elements.

    Parameters
    ----------
    EI, rhoA, L : float
        Bending stiffness [N m^2], mass per length [kg/m], length [m].
    n_elements : int
        Number of equal elements.
    left, right : {"clamped", "pinned", "free", "sliding"}
    tip_mass, tip_inertia : float
        Point mass [kg] and rotary inertia [kg m^2] at the right end.

    Returns
    -------
    System
        DOFs ``Y@..., Theta@...`` of the unconstrained nodes, left to right.

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> s = beam(1.0, 1.0, 1.0, 8, left="pinned", right="pinned")
    >>> print(round(float(np.sqrt(vk.modes(s).omega[0])) / np.pi, 6))      # beta_1 L = pi
    1.0
    """
    from . import mstmm as tm

    els = [tm.Beam(EI=EI, rhoA=rhoA, L=L)]
    option("left", left, ("clamped", "pinned", "free", "sliding"))
    option("right", right, ("clamped", "pinned", "free", "sliding"))
    tip_mass = scalar("tip_mass", tip_mass, nonnegative=True)
    tip_inertia = scalar("tip_inertia", tip_inertia, nonnegative=True)
    if tip_mass or tip_inertia:
        if not tip_mass:
            raise ParameterError("tip_inertia needs tip_mass > 0 (a LumpedMass)")
        els.append(tm.LumpedMass(m=tip_mass, J=tip_inertia))
    return from_chain(tm.Chain(els, left=left, right=right),
                      elements_per_member=positive_int("n_elements", n_elements)).system


def rod(EA, rhoA, L, n_elements, *, left="clamped", right="free", tip_mass=0.0) -> System:
    """A uniform rod meshed with ``n_elements`` linear elements (DOFs ``X@...``).

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> w = vk.modes(rod(1.0, 1.0, 1.0, 200)).omega[0]
    >>> print(round(float(w) / (np.pi / 2), 4))                # fixed-free: pi c / 2L
    1.0
    """
    from . import mstmm as tm

    els = [tm.Rod(EA=EA, rhoA=rhoA, L=L)]
    option("left", left, ("clamped", "free"))
    option("right", right, ("clamped", "free"))
    if scalar("tip_mass", tip_mass, nonnegative=True):
        els.append(tm.LumpedMass(m=tip_mass))
    return from_chain(tm.Chain(els, left=left, right=right),
                      elements_per_member=positive_int("n_elements", n_elements)).system
