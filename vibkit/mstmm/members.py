r"""Members: elements with distributed mass (Beam, Rod, Shaft), made of the field laws of
:mod:`vibkit.mstmm.fields` in their own axes.

A member says which fields it carries in a chain kind (:meth:`Member.fields`): a Beam is
``bending`` in a transverse chain and ``wave`` (axial, ``EA``) plus ``bending`` in a planar
one; a Rod is ``wave`` (``EA``), a Shaft ``wave`` (``GJ``, torsion).  In a planar chain the
member's axis points at ``angle`` (counter-clockwise from global x) from its input to its
output point; its local state ``[u, v, theta, M, N, Q]`` (axial and transverse displacement,
rotation, moment, axial and transverse force, laid out like the global
``[X, Y, Theta, M, Qx, Qy]``) turns into the global one with the rotation
``X = c u - s v``, ``Y = s u + c v`` (``Qx, Qy`` alike), ``c, s = cos, sin(angle)``.

Everything a solver needs from members is computed here, vectorised over the *pieces*
(members or parts of members) of one layout: transfer matrices (:func:`piece_transfer`),
exact dynamic stiffness in global DOFs ``[d_I, d_O]`` (:func:`piece_stiffness`), its
Wittrick-Williams clamped count (:func:`piece_clamped_count`), end forces under rigid motion
(:func:`piece_rigid_forces`), states in member axes (:func:`to_local`) and finite elements
(:meth:`Member.fem_matrices`).

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> b = tm.Beam(EI=2.0, rhoA=1.0, L=1.0, EA=50.0, angle=np.pi / 2)      # pointing up
>>> print(b.span("planar"))
(6.123233995736766e-17, 1.0)
>>> U = b.transfer(0.0, "planar")      # static: Y_O = Y_I - Qy L/EA; X_O = X_I + Qx L^3/(6 EI) + ...
>>> print(U[1, 5].round(6), U[0, 4].round(6))
-0.02 0.083333
"""

from __future__ import annotations

from dataclasses import dataclass, fields as dc_fields
from functools import lru_cache

import numpy as np

from .._checks import finite_array, scalar
from ..errors import ModelError, ParameterError
from . import fields as fl
from .base import Element, frequencies
from .kinds import KIND

__all__ = ["Member", "Beam", "Rod", "Shaft", "Field", "piece_transfer", "piece_stiffness",
           "member_transfer", "piece_clamped_count", "piece_phase", "piece_rigid_forces", "to_local", "rotation"]


@dataclass(frozen=True)
class Field:
    """One field law of a member in a chain kind: its law, stiffness ``S``, mass per length
    ``rho``, the indices of its state in the (local) state vector and of its displacements
    in the member's DOFs ``[d_I, d_O]`` (``2 nc``)."""

    law: str
    S: float
    rho: float
    state: tuple
    dofs: tuple


# where each law's state sits in each kind's state vector, and its DOFs in [d_I, d_O]
_SLOTS = {
    ("transverse", "bending"): ((0, 1, 2, 3), (0, 1, 2, 3)),
    ("longitudinal", "wave"): ((0, 1), (0, 1)),
    ("torsional", "wave"): ((0, 1), (0, 1)),
    ("planar", "wave"): ((0, 4), (0, 3)),
    ("planar", "bending"): ((1, 2, 3, 5), (1, 2, 4, 5)),
}


class Member(Element):
    """An element with distributed mass along its length ``L`` (shared behaviour).

    Subclasses define :meth:`_laws` (``[(law, S, rho), ...]`` per kind); every parameter
    must be a finite number > 0 except those named in ``_optional``.
    """

    is_member = True
    _optional: tuple = ()

    def __post_init__(self):
        for f in dc_fields(self):
            if f.name in self._optional:
                continue
            value = scalar(f"{type(self).__name__} {f.name}", getattr(self, f.name), positive=True)
            object.__setattr__(self, f.name, value)

    @property
    def length(self) -> float:
        return self.L

    def angle_in(self, kind: str) -> float:
        """Direction of the axis [rad] in a chain of ``kind`` (0 except in planar chains)."""
        return 0.0

    def span(self, kind: str) -> tuple:
        a = self.angle_in(kind)
        if a == 0.0:
            return (self.L, 0.0)
        return (float(self.L * np.cos(a)), float(self.L * np.sin(a)))

    def tie(self, kind: str):
        """Members connect two independent points: None."""
        return None

    def fields(self, kind: str) -> tuple:
        """The member's fields in a chain of ``kind`` (:class:`Field`), built once per kind."""
        cache = self.__dict__.setdefault("_fields", {})
        if kind not in cache:
            self._kind(kind)
            cache[kind] = tuple(Field(law, S, rho, *_SLOTS[(kind, law)]) for law, S, rho in self._laws(kind))
        return cache[kind]

    def identity(self, kind: str) -> tuple:
        """Key of members that are the same uniform member when joined (count merging)."""
        return (type(self).__name__, tuple((f.law, f.S, f.rho) for f in self.fields(kind)),
                self.angle_in(kind))

    def phase(self, omega, kind: str, x=None) -> np.ndarray:
        """Largest frequency parameter (``beta x``, ``kappa x``) of the fields, ``omega.shape``."""
        w = frequencies(omega)
        x = self.L if x is None else x
        return np.max(np.stack([fl.phase(f.law, f.S, f.rho, x, w)
                                for f in self.fields(kind)], 0), axis=0)

    def inertia_directions(self, kind: str) -> tuple:
        """Mass spread over a positive length: a rigid motion of the member has no kinetic
        energy only if its translation vanishes at both ends."""
        k = KIND[self._kind(kind)]
        nt = 2 if k.planar else 1
        rows = [tuple(1.0 if i == c else 0.0 for i in range(k.nc)) for c in range(nt)]
        end = self.span(kind)
        return tuple(((0.0, 0.0), r) for r in rows) + tuple((end, r) for r in rows)

    def _x(self, x) -> np.ndarray:
        xa = finite_array("x", x)
        if np.any(xa < 0) or np.any(xa > self.L * (1 + 1e-12)):
            bad = float(xa.flat[int(np.flatnonzero(((xa < 0) | (xa > self.L * (1 + 1e-12))).ravel())[0])])
            raise ParameterError(f"x must lie in [0, L] = [0, {self.L:g}] m; got {bad!r}")
        return np.minimum(xa, self.L)

    #: ``positions(x)``: distances from the input checked to lie in ``[0, L]`` (ParameterError).
    positions = _x

    def _default_kind(self, kind):
        return self._kind(kind if kind is not None else next(k for k in _DEFAULT_KIND if k in self.kinds))

    def transfer(self, omega, kind: str | None = None) -> np.ndarray:
        """Transfer matrix over the whole length, shape ``omega.shape + (s, s)``."""
        return self.transfer_at(omega, self.L, kind)

    def transfer_at(self, omega, x, kind: str | None = None) -> np.ndarray:
        """Matrix from the input to distance ``x`` [m]; shape ``broadcast(omega, x) + (s, s)``."""
        kind = self._default_kind(kind)
        w = frequencies(omega)
        x = self._x(x)
        w, x = np.broadcast_arrays(w, x)
        U = piece_transfer([self], x.reshape(-1), kind, w=w.reshape(-1), aligned=True)
        return U.reshape(w.shape + U.shape[-2:])

    def uniform_load_state(self, omega, x=None, kind: str | None = None, direction: int = -1) -> np.ndarray:
        """State at ``x`` caused by a unit uniform load from a zero input state, ``(..., s)``.

        ``direction`` picks the field loaded (in member axes): the last field by default
        (transverse for a planar beam: ``q`` along the member's local +v; ``0`` axial).
        """
        kind = self._default_kind(kind)
        w = frequencies(omega)
        x = self.L if x is None else self._x(x)
        w, x = np.broadcast_arrays(w, x)
        f = self.fields(kind)[direction]
        k = KIND[kind]
        loc = fl.load_state(f.law, np.array(f.S), np.array(f.rho), x.reshape(-1), w.reshape(-1))
        out = np.zeros((w.size, k.s))
        out[:, list(f.state)] = loc
        out = _rotate_states(out, self.angle_in(kind), kind)
        return out.reshape(w.shape + (k.s,))

    def fem_matrices(self, l: float, kind: str):
        """Finite-element stiffness and consistent mass of a piece of length ``l`` on the
        global DOFs ``[d_I, d_O]`` (Hermite bending, linear axial/torsion, rotated)."""
        k = KIND[self._kind(kind)]
        n = 2 * k.nc
        K, M = np.zeros((n, n)), np.zeros((n, n))
        for f in self.fields(kind):
            kf, mf = fl.fem_matrices(f.law, f.S, f.rho, l)
            K[np.ix_(f.dofs, f.dofs)] += kf
            M[np.ix_(f.dofs, f.dofs)] += mf
        R = _dof_rotation(self.angle_in(kind), kind)
        return R @ K @ R.T, R @ M @ R.T


_DEFAULT_KIND = ("transverse", "longitudinal", "torsional", "planar")


def rotation(angle: float, kind: str) -> np.ndarray:
    """Matrix taking a state in member axes to global axes (identity except planar)."""
    k = KIND[kind]
    T = np.eye(k.s)
    if k.planar and angle != 0.0:
        c, s = np.cos(angle), np.sin(angle)
        for i, j in ((0, 1), (4, 5)):
            T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _dof_rotation(angle: float, kind: str) -> np.ndarray:
    k = KIND[kind]
    T = np.eye(2 * k.nc)
    if k.planar and angle != 0.0:
        c, s = np.cos(angle), np.sin(angle)
        for i, j in ((0, 1), (3, 4)):
            T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _rotations(members, kind, dof=False):
    """Per-piece rotation matrices (P, n, n), or None when every member lies along x."""
    angles = tuple(m.angle_in(kind) for m in members)
    if not any(angles):
        return None
    return _rotation_stack(angles, kind, dof)


@lru_cache(maxsize=64)
def _rotation_stack(angles: tuple, kind: str, dof: bool) -> np.ndarray:
    f = _dof_rotation if dof else rotation
    out = np.stack([f(a, kind) for a in angles])
    out.flags.writeable = False
    return out


def _rotate_states(z, angle, kind):
    if angle == 0.0:
        return z
    return z @ rotation(angle, kind).T


def _law_arrays(members, kind):
    """Per law: (Field of the first member, S array, rho array) over the pieces."""
    layouts = [m.fields(kind) for m in members]
    first = layouts[0]
    if any(tuple(f.law for f in lay) != tuple(f.law for f in first) for lay in layouts):
        raise ValueError("pieces of one batch must share their field layout")   # pragma: no cover
    return [(first[i], np.array([lay[i].S for lay in layouts]), np.array([lay[i].rho for lay in layouts]))
            for i in range(len(first))]


def piece_phase(members, ell, w, kind):
    """Largest field parameter of every piece: ``w.shape + (P,)``."""
    ell = np.asarray(ell, float)
    wb = np.asarray(w, float)[..., None]
    return np.max(np.stack([fl.phase(f.law, S, rho, ell, wb) for f, S, rho in _law_arrays(members, kind)]),
                  axis=0)


def piece_transfer(members, x, kind, *, w, aligned: bool = False):
    """Transfer matrices of pieces over lengths ``x`` (P,), in global axes: ``w.shape + (P, s, s)``.

    ``members`` has one member per piece (or one for all).  With ``aligned=True``, ``w`` has
    shape ``(P,)`` and piece ``p`` is evaluated at ``w[p]`` only: shape ``(P, s, s)``.
    """
    k = KIND[kind]
    x = np.asarray(x, float)
    if len(members) == 1 and x.size != 1:
        members = list(members) * x.size
    w = np.asarray(w, float)
    wb = w if aligned else w[..., None]
    out = np.zeros(np.broadcast_shapes(wb.shape, x.shape) + (k.s, k.s))
    for f, S, rho in _law_arrays(members, kind):
        idx = np.ix_(f.state, f.state)
        out[..., idx[0], idx[1]] = fl.transfer(f.law, S, rho, x, wb)
    R = _rotations(members, kind)
    if R is not None:
        out = R @ out @ np.swapaxes(R, -1, -2)
    return out


def distinct_pieces(members, lengths):
    """Equal pieces (the same member, the same length: a beam cut evenly, ``[beam] * 100``)
    once: ``(where, reps)``, piece ``p`` is distinct piece ``where[p]``, whose first piece is
    ``reps[where[p]]`` (int arrays).  A member with unhashable field values is its own."""
    index, where, reps = {}, [], []
    for p, (m, ell) in enumerate(zip(members, np.asarray(lengths, float).tolist())):
        try:
            u = index.setdefault((m, ell), len(reps))
        except TypeError:                          # pragma: no cover - unhashable field values
            u = index.setdefault((id(m), ell), len(reps))
        if u == len(reps):
            reps.append(p)
        where.append(u)
    return np.array(where, int), np.array(reps, int)


def transfer_plan(members, x, kind):
    """How :func:`member_transfer` batches pieces: ``(where, n_unique, batches)`` -- equal
    pieces (a beam cut into equal elements) share one matrix (piece ``p`` has distinct matrix
    ``where[p]``), pieces of one field layout one call."""
    x = np.asarray(x, float)
    where, reps = distinct_pieces(members, x)
    groups = {}
    for u, p in enumerate(reps):
        groups.setdefault(tuple(f.law for f in members[p].fields(kind)), []).append(u)
    batches = [(us, [members[reps[u]] for u in us], x[[reps[u] for u in us]]) for us in groups.values()]
    return where, len(reps), batches


def member_transfer(members, x, kind, w):
    """Transfer matrices of member pieces over lengths ``x`` at frequencies ``w``, in global
    axes: ``w.shape + (P, s, s)``; pieces of different field layouts are batched separately
    (a caller that evaluates the same pieces often keeps their :func:`transfer_plan` and
    calls :func:`planned_transfer`)."""
    return planned_transfer(transfer_plan(members, x, kind), kind, w)


def planned_transfer(plan, kind, w):
    """:func:`member_transfer` of the pieces a :func:`transfer_plan` describes."""
    return unique_transfer(plan, kind, w)[..., plan[0], :, :]


def unique_transfer(plan, kind, w):
    """The distinct matrices of a :func:`transfer_plan`, ``w.shape + (n_unique, s, s)``:
    piece ``p`` has matrix ``plan[0][p]`` (a caller that needs a few pieces indexes these
    instead of copying one matrix per piece)."""
    w = np.asarray(w, float)
    s = KIND[kind].s
    _, n_unique, batches = plan
    Uu = np.empty(w.shape + (n_unique, s, s))
    for us, ms, xs in batches:
        Uu[..., us, :, :] = piece_transfer(ms, xs, kind, w=w)
    return Uu


def piece_stiffness(members, ell, w, kind):
    """Exact dynamic stiffness of pieces in global DOFs ``[d_I, d_O]``: ``w.shape + (P, 2nc, 2nc)``."""
    k = KIND[kind]
    ell = np.asarray(ell, float)
    out = np.zeros(np.shape(w) + (ell.size, 2 * k.nc, 2 * k.nc))
    for f, S, rho in _law_arrays(members, kind):
        Kf = fl.stiffness(f.law, S, ell, fl.phase(f.law, S, rho, ell, np.asarray(w, float)[..., None]))
        idx = np.ix_(f.dofs, f.dofs)
        out[..., idx[0], idx[1]] = Kf
    R = _rotations(members, kind, dof=True)
    if R is not None:
        out = R @ out @ np.swapaxes(R, -1, -2)
    return out


def piece_clamped_count(members, ell, w, kind):
    """Clamped-clamped natural frequencies of every piece strictly below ``w``: ``w.shape + (P,)``."""
    ell = np.asarray(ell, float)
    wb = np.asarray(w, float)[..., None]
    return sum(fl.clamped_count(f.law, fl.phase(f.law, S, rho, ell, wb))
               for f, S, rho in _law_arrays(members, kind))


def piece_rigid_forces(members, ell, w, kind, d_in):
    """End forces ``K_e(omega) r`` of pieces moved rigidly, global DOFs: ``w.shape + (P, 2nc, r)``.

    ``d_in``: ``(P, nc, r)`` the displacement components of ``r`` rigid motions at each
    piece's input (the motion inside a piece follows from them: translation plus rotation).
    Exact to rounding relative to the forces themselves, exactly zero at ``omega = 0``.
    """
    k = KIND[kind]
    ell = np.asarray(ell, float)
    R = _rotations(members, kind, dof=True)
    if R is not None:                       # displacements at the input in member axes
        d_loc = np.einsum("pji,pjr->pir", R[:, :k.nc, :k.nc], d_in)
    else:
        d_loc = d_in
    out = np.zeros(np.shape(w) + (ell.size, 2 * k.nc, d_in.shape[-1]))
    for f, S, rho in _law_arrays(members, kind):
        lam = fl.phase(f.law, S, rho, ell, np.asarray(w, float)[..., None])
        forces = fl.rigid_forces(f.law, S, ell, lam)
        if f.law == "bending":
            ft, fr = forces
            tv, th = f.dofs[0], f.dofs[1]                 # v and theta at the input
            loc = ft[..., None] * d_loc[:, tv, None, :] + fr[..., None] * d_loc[:, th, None, :]
        else:
            (ft,) = forces
            loc = ft[..., None] * d_loc[:, f.dofs[0], None, :]
        out[..., list(f.dofs), :] += loc
    if R is not None:
        out = R @ out
    return out


def to_local(members, z, kind):
    """States in member axes: ``z`` of shape ``(..., P, s)`` (global) -> same shape."""
    R = _rotations(members, kind)
    if R is None:
        return z
    return np.einsum("pji,...pj->...pi", R, z)


# -- the members -----------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class Beam(Member):
    """A uniform Euler-Bernoulli beam: transverse chains, and planar chains with ``EA``.

    Parameters
    ----------
    EI : float
        Bending stiffness [N m^2], > 0.
    rhoA : float
        Mass per unit length [kg/m], > 0.
    L : float
        Length [m], > 0.
    EA : float, optional
        Axial stiffness [N], > 0; required in a planar chain (bending plus axial rod in the
        member's own axes), ignored in a transverse one.
    angle : float, optional
        Direction of the axis from the input to the output point [rad], counter-clockwise
        from global x (planar chains; 0 in a transverse chain).

    Notes
    -----
    ``beta^4 = rhoA omega^2 / EI``; matrix in :mod:`vibkit.mstmm.elements`.  :meth:`transfer_at`
    is the matrix from the input to the section at distance ``x``.
    """

    EI: float
    rhoA: float
    L: float
    EA: float | None = None
    angle: float = 0.0
    kinds = frozenset({"transverse", "planar"})
    _optional = ("EA", "angle")

    def __post_init__(self):
        super().__post_init__()
        if self.EA is not None:
            object.__setattr__(self, "EA", scalar("Beam EA", self.EA, positive=True))
        object.__setattr__(self, "angle", scalar("Beam angle (radians)", self.angle))

    def check_fits(self, kind: str) -> None:
        if kind == "planar" and self.EA is None:
            raise ModelError("a Beam in a planar chain needs its axial stiffness: pass EA= [N] "
                             "(bending plus axial motion in the member's own axes)")
        if kind == "transverse" and self.angle != 0.0:
            raise ModelError(f"a Beam in a transverse chain lies along x: angle must be 0, got "
                             f"{self.angle!r} (use kind='planar' for members at an angle)")

    def angle_in(self, kind: str) -> float:
        return self.angle if kind == "planar" else 0.0

    def _laws(self, kind):
        if kind == "planar":
            self.check_fits(kind)
            return (("wave", self.EA, self.rhoA), ("bending", self.EI, self.rhoA))
        return (("bending", self.EI, self.rhoA),)

    def lam(self, omega, x=None) -> np.ndarray:
        """Frequency parameter ``lambda = beta x`` of bending (default ``x = L``)."""
        w = frequencies(omega)
        x = self.L if x is None else self._x(x)
        return (self.rhoA * w**2 / self.EI) ** 0.25 * x


@dataclass(frozen=True, repr=False)
class _Wave(Member):
    """Rod and shaft: the 2-state wave equation ``z' = [[0, -1/S], [rho w^2, 0]] z``."""

    def _params(self) -> tuple[float, float]:
        raise NotImplementedError

    def _laws(self, kind):
        return (("wave",) + tuple(self._params()),)

    def wavenumber(self, omega) -> np.ndarray:
        """``kappa = omega sqrt(rho / S)`` [rad/m]."""
        S, rho = self._params()
        return frequencies(omega) * np.sqrt(rho / S)


@dataclass(frozen=True, repr=False)
class Rod(_Wave):
    """A uniform rod in longitudinal vibration: ``EA`` [N], ``rhoA`` [kg/m], ``L`` [m].

    Notes
    -----
    ``U = [[cos kl, -sin(kl)/(EA k)], [EA k sin kl, cos kl]]``, ``k = omega sqrt(rhoA/EA)``.
    Fixed-free natural frequencies ``(2n - 1) pi c / (2L)``, ``c = sqrt(EA/rhoA)``.
    """

    EA: float
    rhoA: float
    L: float
    kinds = frozenset({"longitudinal"})

    def _params(self):
        return self.EA, self.rhoA


@dataclass(frozen=True, repr=False)
class Shaft(_Wave):
    """A uniform shaft in torsion: ``GJ`` [N m^2], ``rhoJ`` [kg m] (rho I_p), ``L`` [m].

    Notes
    -----
    Same matrix as :class:`Rod` with ``EA -> GJ``, ``rhoA -> rhoJ``; state ``[Theta_x, Mx]``.
    """

    GJ: float
    rhoJ: float
    L: float
    kinds = frozenset({"torsional"})

    def _params(self):
        return self.GJ, self.rhoJ
