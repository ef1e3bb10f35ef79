"""The element protocol of MSTMM chains, and the frequency check every element uses.

Each element class (:mod:`vibkit.mstmm.elements`, :mod:`vibkit.mstmm.members`) says what it
contributes through the methods of :class:`Element`; the solvers iterate over elements and
call them, with no list of element types anywhere else.
"""

from __future__ import annotations

import numpy as np

from .._checks import finite_array, option, scalar
from ..errors import ModelError, ParameterError
from .kinds import KIND, KINDS

__all__ = ["Element", "frequencies"]


def frequencies(omega) -> np.ndarray:
    """Check trial angular frequencies [rad/s]: finite, real, >= 0; returns a float array."""
    if isinstance(omega, bool):
        raise ParameterError(f"omega must be a real number or array >= 0; got {omega!r}")
    if np.iscomplexobj(np.asarray(omega)):
        raise ParameterError("omega must be real (angular frequency in rad/s); got a complex value")
    w = finite_array("omega", omega)
    if np.any(w < 0):
        bad = float(w.flat[int(np.flatnonzero(w.ravel() < 0)[0])])
        raise ParameterError(f"omega must be >= 0 [rad/s]; got {bad!r}")
    return w


class Element:
    """What every element contributes, behind one protocol (all methods take the chain kind).

    ``kinds``
        The chain kinds the element fits; :meth:`check_fits` adds element-specific rules
        (e.g. a planar Beam needs ``EA``).
    ``transfer(omega, kind)``
        The transfer matrix ``z_O = U z_I`` (``omega.shape + (s, s)``).
    ``span(kind)``
        The vector ``(dx, dy)`` [m] from the input point to the output point.
    ``tie(kind)``
        How the output point's displacements follow the input's: ``(T, released)`` with
        ``d_O = T d_I`` except the components in ``released``, which are new, independent
        degrees of freedom (a spring's stretch); ``None`` for members (the output point is
        independent and the member's dynamic stiffness connects the two).
    ``springs(kind)``
        Stiffness and damping the element puts between points: rows
        ``(component, k, c, to_ground)``; a connection spring acts on
        ``d_O[component] - d_I[component]``, a ground spring on ``d_I[component]``.
    ``mass_factors(kind)``
        ``(W, C)`` with the element's mass matrix on the input displacements
        ``M = C^T diag(W) C`` (from the body's own structure: a rigid body's mass at its
        centre plus ``J`` on the rotation), or ``None`` for massless elements.
    ``fixed_components(kind)``
        Displacement components held at zero at the element's point (supports).
    ``is_member``
        True for elements with distributed mass (:class:`~vibkit.mstmm.members.Member`:
        fields, exact dynamic stiffness, clamped counts, finite elements).

    Every stiffness is positive (springs ``k > 0``, members ``EI, EA, GJ > 0``; a ground
    spring with ``k = 0`` is a pure damper and stores no energy), so a motion of a chain
    stores no strain energy exactly when it moves the whole chain rigidly: that is how
    :mod:`vibkit.mstmm.rigid` finds the rigid-body modes from these facts alone.
    """

    kinds: frozenset = frozenset()
    is_member = False

    @property
    def length(self) -> float:
        """Distance from the input point to the output point along the axis [m] (0 for point elements)."""
        return 0.0

    def check_fits(self, kind: str) -> None:
        """Raise a ModelError if the element cannot be used in a chain of ``kind``."""

    def span(self, kind: str) -> tuple:
        """Vector from the input point to the output point [m] (point elements: zero)."""
        return (0.0, 0.0)

    def tie(self, kind: str):
        """``(T, released)``: point elements keep every displacement (``T = I``)."""
        nc = KIND[self._kind(kind)].nc
        return (tuple(tuple(1.0 if i == j else 0.0 for j in range(nc)) for i in range(nc)), ())

    def springs(self, kind: str) -> tuple:
        """Rows ``(component, k, c, to_ground)``; none by default."""
        return ()

    def mass_factors(self, kind: str):
        """``(W, C)`` with ``M = C^T diag(W) C`` on the input displacements, or None."""
        return None

    def fixed_components(self, kind: str) -> tuple:
        """Displacement components held at zero at the element's point (none by default)."""
        return ()

    #: How the element ties its point to ground: None, "rigid" (a Support) or "elastic" (a
    #: ground spring with k > 0: a rigid motion must not stretch it).
    grounding: str | None = None

    def inertia_directions(self, kind: str) -> tuple:
        """Where the element carries inertia, as rows ``(offset, coefficients)``.

        ``coefficients`` act on the displacement components of the kind at ``offset``
        (``(dx, dy)`` [m] from the input point); the kinetic energy of a motion vanishes
        exactly when every row gives zero.  Point elements: the rows of ``C`` with ``W > 0``.
        """
        mf = self.mass_factors(kind)
        if mf is None:
            return ()
        W, C = mf
        return tuple(((0.0, 0.0), tuple(float(v) for v in C[i])) for i in range(len(W)) if W[i] > 0)

    def _kind(self, kind: str) -> str:
        option("kind", kind, KINDS)
        if kind not in self.kinds:
            raise ModelError(f"{type(self).__name__} fits {sorted(self.kinds)} chains, not {kind!r}")
        self.check_fits(kind)
        return kind

    def _point_transfer(self, w: np.ndarray, kind: str) -> np.ndarray:
        """Transfer matrix of a point element from its mass and springs (the rules of
        :mod:`vibkit.mstmm.kinds`): inertia ``+omega^2 M d`` and ground springs ``-k* d`` make
        the conjugate forces jump by ``sign *`` themselves; a spring in the chain gives
        ``d_O = d_I - sign * f / k*``."""
        k = KIND[kind]
        rows = self.springs(kind)
        stiff = [(comp, _stiffness(kk, cc, w), ground) for comp, kk, cc, ground in rows]
        dtype = np.result_type(float, *[ks for _, ks, _ in stiff])
        U = self._eye(w, k.s, dtype)
        mf = self.mass_factors(kind)
        if mf is not None:
            W, C = mf
            M = C.T @ (W[:, None] * C)
            for i in range(k.nc):
                for j in range(k.nc):
                    if M[i, j]:
                        U[..., k.conjugate[i], j] += k.sign[i] * M[i, j] * w**2
        for comp, ks, ground in stiff:
            f = k.conjugate[comp]
            if ground:
                U[..., f, comp] -= k.sign[comp] * ks
            else:
                U[..., comp, f] -= k.sign[comp] / ks
        return U

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        """Transfer matrix ``z_O = U z_I``, shape ``omega.shape + (s, s)``."""
        w = frequencies(omega)
        return self._point_transfer(w, self._kind(kind))

    def __repr__(self) -> str:
        """``Name(field=value, ...)`` without the optional fields left at their defaults."""
        from dataclasses import MISSING, fields

        parts = []
        for f in fields(self):
            v = getattr(self, f.name)
            if f.default is not MISSING and f.name in self._quiet_defaults and v == f.default:
                continue
            parts.append(f"{f.name}={v!r}")
        return f"{type(self).__name__}({', '.join(parts)})"

    #: Optional fields left out of the repr while they keep their default value.
    _quiet_defaults: tuple = ("component", "components", "EA", "angle")

    @staticmethod
    def _eye(w: np.ndarray, s: int, dtype=float) -> np.ndarray:
        return np.broadcast_to(np.eye(s, dtype=dtype), w.shape + (s, s)).copy()


def _stiffness(k: float, c: float, w: np.ndarray):
    """Complex stiffness k + i omega c (real when c == 0 or omega == 0 everywhere)."""
    if c and np.any(w):
        return k + 1j * w * c
    return np.full(w.shape, k)


def _check_damper(element: str, k, c) -> tuple[float, float]:
    return (scalar(f"{element} k", k, positive=True),
            scalar(f"{element} c (damping)", c, nonnegative=True))


