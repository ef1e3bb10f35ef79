r"""A chain of MSTMM elements between two boundaries, and its transfer matrices.

Connection points are numbered ``0 .. len(elements)``: point ``j`` is the input of element
``j`` and the output of element ``j - 1``; point 0 is the left end, the last point the right
end.  The overall transfer matrix is ``U_all = U_n ... U_2 U_1`` (``z_right = U_all z_left``).

Characteristic equation: with ``A`` the indices of the state components that are unknown at
the left end and ``B`` those that vanish at the right end (:meth:`Chain.boundary_indices`),
the natural frequencies are the roots of ``det U_all[B][:, A] = 0``.

Examples
--------
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])     # clamped - k - m - free
>>> c.kind, c.state_names, c.boundary_indices()
('longitudinal', ('X', 'Qx'), ((1,), (1,)))
>>> U = c.transfer_matrix([1.0, 2.0])
>>> print(U[:, 1, 1])                      # det U_all[B, A] = 1 - m w^2 / k: root at w = 2
[0.75 0.  ]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import option
from ..errors import ModelError
from .elements import Element, frequencies
from .kinds import BOUNDARIES, KIND, KINDS, STATE_NAMES, STATE_SIZE, ZERO_COMPONENTS

__all__ = ["Chain", "check_chain", "BOUNDARIES", "ZERO_COMPONENTS"]


def check_chain(chain):
    """``chain`` itself if it is a :class:`Chain`; otherwise a ModelError naming what it is."""
    if not isinstance(chain, Chain):
        raise ModelError(f"chain must be a vibkit.mstmm.Chain; got {type(chain).__name__}")
    return chain


def _infer_kind(elements, kind):
    if kind is not None:
        option("kind", kind, KINDS)
        for i, e in enumerate(elements):
            if kind not in e.kinds:
                raise ModelError(f"element {i} ({type(e).__name__}) fits {sorted(e.kinds)} chains, "
                                 f"not the requested kind={kind!r}")
            try:
                e.check_fits(kind)
            except ModelError as exc:
                raise ModelError(f"element {i} ({type(e).__name__}): {exc}") from None
        return kind
    # the planar kind is never guessed: a chain is planar only when asked for
    common = set(KINDS) - {"planar"}
    for i, e in enumerate(elements):
        new = common & e.kinds
        if not new:
            raise ModelError(
                f"element {i} ({type(e).__name__}) fits only {sorted(e.kinds)} chains, but the "
                f"elements before it fit only {sorted(common)}: incompatible kinds in one chain")
        common = new
    if len(common) == 1:
        return _infer_kind(elements, next(iter(common)))      # with the element-specific checks
    if "longitudinal" in common:
        return _infer_kind(elements, "longitudinal")
    raise ModelError(f"cannot infer the chain kind: every element fits {sorted(common)}; "
                     f"pass kind= explicitly")


@dataclass(frozen=True, repr=False, eq=False)
class Chain:
    """An MSTMM chain: elements from left to right between two boundaries.

    Parameters
    ----------
    elements : sequence of elements
        Instances of :mod:`vibkit.mstmm.elements` classes, left to right.
    left, right : str
        Boundaries: ``"clamped"``, ``"pinned"``, ``"free"``, ``"sliding"`` (transverse),
        ``"clamped"``, ``"pinned"``, ``"free"`` (planar) or ``"clamped"``, ``"free"``
        (longitudinal and torsional).  Default clamped-free.
    kind : {"transverse", "longitudinal", "torsional", "planar"}, optional
        Inferred from the typed elements (beams are transverse, rods longitudinal, shafts
        and disks torsional); a chain of lumped elements only defaults to "longitudinal".
        A planar chain (state ``[X, Y, Theta, M, Qx, Qy]`` in global axes, members at any
        angle) is never inferred: pass ``kind="planar"``.

    Raises
    ------
    ModelError
        Empty chain, an object that is not an element, or elements of incompatible kinds
        (the message names the element index).
    OptionError
        A boundary or kind outside the allowed set.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=2.0), tm.LumpedMass(m=0.5)])
    >>> c.kind, c.n_points, c.point_positions().tolist()
    ('transverse', 3, [0.0, 2.0, 2.0])
    """

    elements: tuple
    left: str = "clamped"
    right: str = "free"
    kind: str | None = None

    def __post_init__(self):
        if isinstance(self.elements, Element):
            raise ModelError("elements must be a sequence of elements; got a single "
                             f"{type(self.elements).__name__} (wrap it in a list)")
        try:
            elements = tuple(self.elements)
        except TypeError:
            raise ModelError(f"elements must be a sequence of elements; got {self.elements!r}") from None
        if not elements:
            raise ModelError("elements must contain at least one element; got an empty sequence")
        for i, e in enumerate(elements):
            if not isinstance(e, Element):
                raise ModelError(f"element {i} must be a vibkit.mstmm element (LumpedMass, Beam, ...); "
                                 f"got {type(e).__name__}")
        kind = _infer_kind(elements, self.kind)
        option(f"left (for a {kind} chain)", self.left, BOUNDARIES[kind])
        option(f"right (for a {kind} chain)", self.right, BOUNDARIES[kind])
        object.__setattr__(self, "elements", elements)
        object.__setattr__(self, "kind", kind)

    def __getstate__(self):
        # pickles and deep copies carry the chain, not its setup cache (rebuilt on first use)
        state = self.__dict__.copy()
        state.pop("_setup", None)
        return state

    def setup_cache(self) -> dict:
        """The chain's cache of frequency-independent setup (DOF numbering, the count's
        dynamic stiffness, shooting layouts), filled by the solvers on first use and kept
        while the chain lives: a Chain and its elements are immutable (frozen, scalar
        parameters), so what depends only on them is computed once.  Never a result at a
        frequency."""
        cache = self.__dict__.get("_setup")
        if cache is None:
            cache = {}
            object.__setattr__(self, "_setup", cache)
        return cache

    def __getstate__(self):
        """Pickled without :meth:`setup_cache` (solver objects, rebuilt on first use)."""
        return {k: v for k, v in self.__dict__.items() if k != "_setup"}

    # -- description -------------------------------------------------------------------
    @property
    def kind_info(self):
        """The :class:`~vibkit.mstmm.kinds.Kind` of the chain (state layout, boundaries)."""
        return KIND[self.kind]

    @property
    def state_size(self) -> int:
        """Length s of the state vector (4 transverse, 6 planar, 2 otherwise)."""
        return STATE_SIZE[self.kind]

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the state components, e.g. ``("Y", "Theta", "M", "Q")``."""
        return STATE_NAMES[self.kind]

    @property
    def n_points(self) -> int:
        """Number of connection points, ``len(elements) + 1``."""
        return len(self.elements) + 1

    @property
    def supports(self) -> tuple[int, ...]:
        """Indices of the :class:`Support` elements (intermediate rigid supports)."""
        return tuple(i for i, e in enumerate(self.elements) if e.fixed_components(self.kind))

    def point_positions(self) -> np.ndarray:
        """Position [m] of every connection point: the axial coordinate (1-D kinds, shape
        ``(n_points,)``) or ``(x, y)`` in the plane (planar, shape ``(n_points, 2)``)."""
        spans = np.array([e.span(self.kind) for e in self.elements], float).reshape(-1, 2)
        xy = np.concatenate([np.zeros((1, 2)), np.cumsum(spans, axis=0)])
        return xy if KIND[self.kind].planar else xy[:, 0]

    def boundary_indices(self) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """``(A, B)``: unknown state components at the left end, vanishing ones at the right end."""
        s = self.state_size
        zero_left = ZERO_COMPONENTS[self.kind][self.left]
        A = tuple(i for i in range(s) if i not in zero_left)
        B = ZERO_COMPONENTS[self.kind][self.right]
        return A, B

    # -- transfer matrices -------------------------------------------------------------
    def transfer_matrices(self, omega) -> np.ndarray:
        """Every element's transfer matrix, stacked: shape ``(n_elements,) + omega.shape + (s, s)``.

        Real when the chain is undamped (or omega == 0), complex otherwise.

        Raises
        ------
        ModelError
            If the chain contains a :class:`Support` (no transfer matrix exists for it).
        """
        w = frequencies(omega)
        if self.supports:
            raise ModelError(
                f"element {self.supports[0]} is a Support, whose reaction is an unknown, so the "
                "chain has no plain transfer matrix; use Chain.point_system (segment-wise "
                "equations) or the response functions")
        mats = [e.transfer(w, self.kind) for e in self.elements]
        return np.stack(np.broadcast_arrays(*mats) if len(mats) > 1 else mats)

    def transfer_matrix(self, omega) -> np.ndarray:
        """Overall transfer matrix ``U_all = U_n ... U_1``, shape ``omega.shape + (s, s)``."""
        U = self.transfer_matrices(omega)
        out = U[0]
        for Uj in U[1:]:
            out = Uj @ out
        return out

    def extended_transfer_matrices(self, omega, loads=()) -> np.ndarray:
        """Extended ``(s+1) x (s+1)`` matrices per element, forcing column included.

        Element ``j``'s matrix maps ``[z_j; 1]`` (input, after the loads at point ``j``) to
        ``[z_{j+1}; 1]`` after the loads at point ``j + 1`` (the loads at the right end are
        included in the last matrix, those at point 0 are not; see :func:`point_jumps`).
        Shape ``(n_elements,) + omega.shape + (s+1, s+1)``.
        """
        from .loads import element_forcing, point_jumps

        w = frequencies(omega)
        U = self.transfer_matrices(w)
        s = self.state_size
        f = element_forcing(self, w, loads)          # (n_el,) + w.shape + (s,)
        jumps = point_jumps(self, loads)              # (n_points, s)
        E = np.zeros(U.shape[:-2] + (s + 1, s + 1), dtype=np.result_type(U, f, jumps))
        E[..., :s, :s] = U
        E[..., :s, s] = f + jumps[1:].reshape((-1,) + (1,) * w.ndim + (s,))
        E[..., s, s] = 1.0
        return E

    def extended_transfer_matrix(self, omega, loads=()) -> np.ndarray:
        """Overall extended matrix: ``[z_right; 1] = E_all [z_0; 1]``, shape ``omega.shape + (s+1, s+1)``.

        ``z_0`` is the left-end state after the loads at point 0; ``z_right`` the right-end
        state after the loads at the last point (so the right boundary applies to it).
        """
        E = self.extended_transfer_matrices(omega, loads)
        out = E[0]
        for Ej in E[1:]:
            out = Ej @ out
        return out

    def point_system(self, omega, loads=(), *, matrices=None):
        """Segment-wise (multiple-shooting) linear equations for the states at every point.

        Unknowns ``z = [z_0; z_1; ...; z_n]`` (``n_points * s``), where ``z_j`` is the state just
        right of point ``j`` (the input of element ``j``) and ``z_n`` the state just left of the
        right end.  Rows: the left boundary (on ``z_0`` minus the loads at point 0), one block
        ``z_{j+1} - U_j z_j = f_j + jump_{j+1}`` per element, the right boundary (on ``z_n`` plus
        the loads at point n).  A :class:`Support` element ``j`` replaces the rows of the
        forces conjugate to its held components by ``displacement(z_j) = 0``: its reactions
        are ``Q_{j+1} - Q_j`` minus the load.

        Parameters
        ----------
        omega : float or array_like
            Trial frequencies [rad/s], >= 0.
        loads : sequence of PointLoad / UniformLoad
            Numeric amplitudes (complex allowed).
        matrices : sequence of arrays, optional
            Precomputed element transfer matrices indexed by element (entries of Support
            elements are ignored), to reuse work across calls.

        Returns
        -------
        A : ndarray, shape ``omega.shape + (N, N)``, ``N = n_points * s``
        b : ndarray, shape ``omega.shape + (N,)``
            Zero when ``loads`` is empty; the homogeneous system ``A z = 0`` has a non-trivial
            solution exactly at the natural frequencies.
        """
        w = frequencies(omega)
        rows, cols, vals, b = self.point_entries(w, loads, matrices=matrices)
        N = b.shape[-1]
        A = np.zeros(w.shape + (N, N), dtype=vals.dtype)
        A[..., rows, cols] = vals
        return A, b

    def point_entries(self, omega, loads=(), *, matrices=None):
        """The non-zero entries of :meth:`point_system` (a sparse, banded matrix).

        Returns ``(rows, cols, vals, b)``: index arrays of the ``nnz`` entries, their values of
        shape ``omega.shape + (nnz,)`` and the right-hand side ``omega.shape + (N,)``.  The
        matrix is banded (lower and upper bandwidth about ``1.5 s``), so long chains can be
        solved in ``O(N)`` with a band LU (as the response functions do).
        """
        from .loads import element_forcing, point_jumps

        w = frequencies(omega)
        s, n = self.state_size, len(self.elements)
        N = s * (n + 1)
        half = s // 2
        kd = KIND[self.kind]
        sup = {i: self.elements[i].fixed_components(self.kind) for i in self.supports}
        if matrices is None:
            mats = {i: e.transfer(w, self.kind) for i, e in enumerate(self.elements) if i not in sup}
        else:
            mats = {i: np.asarray(matrices[i]) for i in range(n) if i not in sup}
        f = element_forcing(self, w, loads)
        jumps = point_jumps(self, loads)
        dtype = np.result_type(float, f, jumps, *mats.values())
        b = np.zeros(w.shape + (N,), dtype=dtype)
        ones = np.ones(w.shape + (s,))
        zl = list(ZERO_COMPONENTS[self.kind][self.left])
        zr = list(ZERO_COMPONENTS[self.kind][self.right])
        rows, cols, vals = [np.arange(half)], [np.array(zl)], [ones[..., :half]]
        b[..., :half] = jumps[0, zl]                       # left boundary: (z_0 - jump_0)[c] = 0
        a = np.arange(s)
        for i in range(n):
            r0, c0 = half + s * i, s * i
            nxt = jumps[i + 1] if i + 1 < n else np.zeros(s)
            if i in sup:
                # z_{i+1} = z_i except the forces conjugate to the held components, whose rows
                # say the held displacements of z_i are zero (their jumps are the reactions)
                held = sup[i]
                react = [kd.conjugate[c] for c in held]
                keep = np.array([c for c in range(s) if c not in react])
                rows += [r0 + keep, r0 + keep, r0 + np.array(react)]
                cols += [c0 + s + keep, c0 + keep, c0 + np.array(held)]
                vals += [ones[..., :keep.size], -ones[..., :keep.size], ones[..., :len(held)]]
                b[..., r0 + keep] = nxt[keep]
            else:                                          # z_{i+1} - U_i z_i = f_i + jump_{i+1}
                rows += [r0 + a, np.repeat(r0 + a, s)]
                cols += [c0 + s + a, np.tile(c0 + a, s)]
                vals += [ones, -mats[i].reshape(w.shape + (s * s,))]
                b[..., r0:r0 + s] = f[i] + nxt
        rows.append(N - half + np.arange(half))            # right boundary: (z_n + jump_n)[c] = 0
        cols.append(s * n + np.array(zr))
        vals.append(ones[..., :half])
        b[..., N - half:] = -jumps[n, zr]
        vals = np.concatenate([np.broadcast_to(v, w.shape + v.shape[-1:]) for v in vals], -1).astype(dtype)
        return np.concatenate(rows), np.concatenate(cols), vals, b

    def __repr__(self) -> str:
        lines = [f"Chain(kind={self.kind!r}, left={self.left!r}, right={self.right!r}, "
                 f"{len(self.elements)} elements)"]
        x = self.point_positions()
        for i, e in enumerate(self.elements):
            if x.ndim == 2:
                where = f"(x, y) = ({x[i, 0]:g}, {x[i, 1]:g}) -> ({x[i + 1, 0]:g}, {x[i + 1, 1]:g}) m"
            else:
                where = f"x = {x[i]:g} -> {x[i + 1]:g} m"
            lines.append(f"  [{i}] {e!r}   (points {i} -> {i + 1}, {where})")
        return "\n".join(lines)
