r"""Body and connection elements of MSTMM chains, with their transfer matrices.

Every element maps the state vector at its input point I to the state at its output point O,
``z_O = U z_I``, for harmonic motion ``e^{i omega t}``.  The sign convention below is the only
one used in vibkit; it is tested in ``tests/test_mstmm_elements.py``.

State vectors
-------------
transverse (s = 4), ``z = [Y, Theta, M, Q]``
    ``Y`` deflection [m] (positive along +y), ``Theta = Y'`` rotation [rad]
    (counter-clockwise), ``M = EI Y''`` bending moment [N m], ``Q = dM/dx = EI Y'''`` shear
    force [N].  ``Q`` is the +y force the upstream (left) part exerts on the downstream part;
    ``M`` is minus the counter-clockwise moment the upstream part exerts on the downstream part.
longitudinal (s = 2), ``z = [X, Qx]``
    ``X`` axial displacement [m], ``Qx = -EA X'`` [N]: the +x force the upstream part exerts
    on the downstream part (positive in compression).
torsional (s = 2), ``z = [Theta_x, Mx]``
    twist [rad] and ``Mx = -GJ Theta_x'`` [N m], the torque the upstream part exerts on the
    downstream part.

``Q``, ``Qx`` and ``Mx`` are each the action of the upstream part on the downstream part, so
their rules have the same form in the three kinds (``Q`` stands for ``Q``, ``Qx`` or ``Mx``,
``Y`` for ``Y``, ``X`` or ``Theta_x``; ``k* = k + i omega c`` is the complex stiffness of a
spring with damper)::

    point mass m:                  Q_O = Q_I + m omega^2 Y
    disk J (torsional):            Mx_O = Mx_I + J omega^2 Theta_x
    spring k (in the chain):       Y_O = Y_I - Q / k*
    ground spring k (to ground):   Q_O = Q_I - k* Y
    external point force F (+y):   Q_O = Q_I + F

The bending moment ``M`` of the transverse kind is *minus* the upstream part's moment (so that
``M = EI Y''``), so the rules for ``M`` carry the opposite sign: the rotary inertia ``J`` of a
``LumpedMass`` (``J Theta'' = M_O - M_I``), a rotational spring and a point moment give::

    rotary inertia J (transverse): M_O = M_I - J omega^2 Theta    (a Disk adds +J omega^2)
    rotational spring k (transv.): Theta_O = Theta_I + M / k*     (a torsional spring: - Mx / k*)
    point moment C (ccw):          M_O = M_I - C

Euler-Bernoulli beam (``z' = A z``: ``Y' = Theta``, ``Theta' = M/EI``, ``M' = Q``,
``Q' = rhoA omega^2 Y + q``), with ``beta^4 = rhoA omega^2 / EI`` and ``lambda = beta l``::

    S=(cosh+cos)/2  T=(sinh+sin)/2  U=(cosh-cos)/2  V=(sinh-sin)/2   (of lambda)
    U_beam = [[S,       T/b,     U/(EI b^2), V/(EI b^3)],
              [b V,     S,       T/(EI b),   U/(EI b^2)],
              [EI b^2 U, EI b V, S,          T/b       ],
              [EI b^3 T, EI b^2 U, b V,      S         ]]

evaluated through ``s_j(lambda) = sum_k lambda^(4k) / (4k + j)!`` (``S = s_0``,
``T = lambda s_1``, ``U = lambda^2 s_2``, ``V = lambda^3 s_3``): a power series for
``lambda <= 4`` (exact and continuous at ``omega = 0``, no 0/0), closed forms beyond.
Rod (``X' = -Qx/EA``, ``Qx' = rhoA omega^2 X + q``), ``kappa = omega sqrt(rhoA/EA)``::

    U_rod = [[cos kappa l, -sin(kappa l)/(EA kappa)], [EA kappa sin kappa l, cos kappa l]]

and the shaft is the same with ``GJ``, ``rhoJ`` (mass polar moment of inertia per length).

Boundaries: clamped (Y = Theta = 0), pinned (Y = M = 0), free (M = Q = 0), sliding
(Theta = Q = 0); for 2-state chains clamped (X = 0) and free (Qx = 0).

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> b = tm.Beam(EI=2.0, rhoA=1.0, L=1.0)
>>> print(b.transfer(0.0, "transverse").round(4))
[[1.     1.     0.25   0.0833]
 [0.     1.     0.5    0.25  ]
 [0.     0.     1.     1.    ]
 [0.     0.     0.     1.    ]]
>>> print(tm.LumpedMass(m=2.0).transfer(np.array([1.0, 3.0]), "longitudinal")[:, 1, 0])
[ 2. 18.]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import scalar
from ..errors import ModelError, ParameterError
from .base import Element, _check_damper, frequencies
from .fields import MAX_LAMBDA, SERIES_LAMBDA, beam_functions
from .kinds import KIND, KINDS, STATE_NAMES, STATE_SIZE
from .members import Beam, Member, Rod, Shaft

__all__ = ["LumpedMass", "RigidBody", "Beam", "Rod", "Shaft", "Disk", "Spring",
           "RotationalSpring", "GroundSpring", "Support", "KINDS", "STATE_NAMES",
           "STATE_SIZE", "Element", "Member", "frequencies"]

def _component(element, value, kind: str, allowed: tuple) -> int:
    """Index of the displacement component an element acts on in a chain of ``kind``.

    ``value`` None means the chain's displacement (Y, X or Theta_x) in a 1-D chain; a planar
    chain needs it named ('X', 'Y' or 'Theta').
    """
    k = KIND[kind]
    names = [n for n in k.displacement_names if n in allowed]
    if value is None:
        if k.planar:
            raise ModelError(f"a {type(element).__name__} in a planar chain needs component= one of "
                             f"{names} (the global direction it acts in)")
        return 0
    if value not in names:
        raise ModelError(f"{type(element).__name__} component={value!r} does not exist in a {kind} "
                         f"chain; expected one of {names}")
    return k.displacement_names.index(value)


_COMPONENT_NAMES = ("X", "Y", "Theta", "Theta_x")


def _check_component_name(element: str, value):
    if value is not None and value not in _COMPONENT_NAMES:
        raise ParameterError(f"{element} component must be one of {list(_COMPONENT_NAMES)} or None; "
                             f"got {value!r}")
    return value


# -- point elements --------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class LumpedMass(Element):
    """A point mass ``m`` [kg] with rotary inertia ``J`` [kg m^2] (J enters transverse and
    planar chains only; in a planar chain the mass moves in x and y and rotates).

    Notes
    -----
    ``Q_O = Q_I + m omega^2 Y``; transverse and planar also ``M_O = M_I - J omega^2 Theta``
    (planar: ``Qx`` and ``Qy`` alike).
    """

    m: float
    J: float = 0.0
    kinds = frozenset({"transverse", "longitudinal", "planar"})

    def __post_init__(self):
        object.__setattr__(self, "m", scalar("LumpedMass m", self.m, positive=True))
        object.__setattr__(self, "J", scalar("LumpedMass J", self.J, nonnegative=True))

    def mass_factors(self, kind: str):
        nc = KIND[self._kind(kind)].nc
        W = np.array([self.m] * (nc - 1) + [self.J]) if nc > 1 else np.array([self.m])
        return W, np.eye(nc)


@dataclass(frozen=True, repr=False)
class Disk(Element):
    """A rigid disk of polar moment of inertia ``J`` [kg m^2] in a torsional chain.

    Notes
    -----
    ``Mx_O = Mx_I + J omega^2 Theta_x``.
    """

    J: float
    kinds = frozenset({"torsional"})

    def __post_init__(self):
        object.__setattr__(self, "J", scalar("Disk J", self.J, positive=True))

    def transfer(self, omega, kind: str = "torsional") -> np.ndarray:
        return super().transfer(omega, kind)

    def mass_factors(self, kind: str):
        self._kind(kind)
        return np.array([self.J]), np.eye(1)


class _SpringElement(Element):
    """Shared parts of connection springs: stiffness ``k``, damper ``c``, and the component
    they act on; the output point is free in that component (a new degree of freedom)."""

    def __post_init__(self):
        k, c = _check_damper(type(self).__name__, self.k, self.c)
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "c", c)

    def _comp(self, kind: str) -> int:
        raise NotImplementedError

    def tie(self, kind: str):
        T, _ = super().tie(kind)
        return T, (self._comp(kind),)

    def springs(self, kind: str) -> tuple:
        return ((self._comp(self._kind(kind)), self.k, self.c, False),)


@dataclass(frozen=True, repr=False)
class Spring(_SpringElement):
    """A spring of stiffness ``k`` (with damper ``c``) in the chain, between two points.

    Transverse: a shear spring ``Y_O = Y_I - Q/k*`` that passes rotation and moment (Rui's
    transverse spring); longitudinal ``X_O = X_I - Qx/k*`` [k in N/m]; torsional
    ``Theta_O = Theta_I - Mx/k*`` [k in N m/rad]; planar: ``component="X"`` or ``"Y"`` (the
    global direction it stretches in; the other components pass).  ``k* = k + i omega c``.
    """

    k: float
    c: float = 0.0
    component: str | None = None
    kinds = frozenset(KINDS)

    def __post_init__(self):
        super().__post_init__()
        _check_component_name("Spring", self.component)

    def check_fits(self, kind: str) -> None:
        _component(self, self.component, kind, ("Y", "X", "Theta_x"))

    def _comp(self, kind: str) -> int:
        return _component(self, self.component, kind, ("Y", "X", "Theta_x"))


@dataclass(frozen=True, repr=False)
class RotationalSpring(_SpringElement):
    """A rotational (hinge) spring ``k`` [N m/rad] in a transverse or planar chain.

    ``Theta_O = Theta_I + M/k*`` (passes the displacements and forces).  In a torsional
    chain it is the torsion spring ``Theta_O = Theta_I - Mx/k*`` (the same as :class:`Spring`).
    """

    k: float
    c: float = 0.0
    kinds = frozenset({"transverse", "torsional", "planar"})

    def _comp(self, kind: str) -> int:
        return KIND[kind].nc - 1


@dataclass(frozen=True, repr=False)
class GroundSpring(Element):
    """A spring ``k`` (with damper ``c``) from the point to ground: ``Q_O = Q_I - k* Y``.

    ``k = 0`` with ``c > 0`` is a pure damper to ground.  ``component`` is the displacement
    it acts on: the chain's displacement by default in 1-D chains; ``"Theta"`` for a
    rotational spring to ground (``M_O = M_I + k* Theta``); in a planar chain ``"X"``,
    ``"Y"`` or ``"Theta"`` is required.
    """

    k: float
    c: float = 0.0
    component: str | None = None
    kinds = frozenset(KINDS)

    def __post_init__(self):
        k = scalar("GroundSpring k", self.k, nonnegative=True)
        c = scalar("GroundSpring damping c", self.c, nonnegative=True)
        if k == 0 and c == 0:
            raise ParameterError("GroundSpring needs k > 0 or c > 0; got k=0.0 and c=0.0")
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "c", c)
        _check_component_name("GroundSpring", self.component)

    def check_fits(self, kind: str) -> None:
        self._comp(kind)

    def _comp(self, kind: str) -> int:
        return _component(self, self.component, kind, _COMPONENT_NAMES)

    @property
    def grounding(self) -> str | None:
        """``"elastic"`` when ``k > 0``; a pure damper (``k = 0``) stores no energy: None."""
        return "elastic" if self.k > 0 else None

    def springs(self, kind: str) -> tuple:
        return ((self._comp(self._kind(kind)), self.k, self.c, True),)


@dataclass(frozen=True, repr=False)
class Support(Element):
    """An intermediate rigid support: displacement components held at zero at this point.

    1-D chains: the displacement (Y, X or Theta_x).  Planar chains: ``components`` among
    ``"X"``, ``"Y"``, ``"Theta"``; default ``("X", "Y")`` (a pin), ``("Y",)`` is a roller
    on a horizontal track.  The reactions are extra unknowns, so a support has no transfer
    matrix: chains containing one are solved point by point
    (:meth:`vibkit.mstmm.Chain.point_system`).  The other components pass unchanged; the
    conjugate forces jump by the reactions.
    """

    components: tuple | None = None
    kinds = frozenset(KINDS)

    def __post_init__(self):
        comps = self.components
        if comps is not None:
            if isinstance(comps, str):
                comps = (comps,)
            try:
                comps = tuple(comps)
            except TypeError:
                raise ParameterError(f"Support components must be a sequence of names; got {comps!r}") from None
            if not comps or len(set(comps)) != len(comps) or any(c not in ("X", "Y", "Theta") for c in comps):
                raise ParameterError("Support components must be distinct names among 'X', 'Y', 'Theta'; "
                                     f"got {self.components!r}")
            object.__setattr__(self, "components", comps)

    def check_fits(self, kind: str) -> None:
        if self.components is not None and not KIND[kind].planar:
            raise ModelError(f"Support components= is for planar chains; in a {kind} chain a "
                             "Support holds the displacement (leave components unset)")

    @property
    def grounding(self) -> str | None:
        return "rigid"

    def fixed_components(self, kind: str) -> tuple:
        k = KIND[self._kind(kind)]
        if not k.planar:
            return (0,)
        names = self.components or ("X", "Y")
        return tuple(sorted(k.displacement_names.index(n) for n in names))

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        raise ModelError(
            "a Support has no transfer matrix (its reaction force is an unknown); solve the "
            "chain point by point with Chain.point_system or the response functions")


# -- rigid bodies -------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class RigidBody(Element):
    """A rigid body in a transverse or planar chain.

    Parameters
    ----------
    m : float
        Mass [kg], > 0.
    J : float
        Moment of inertia about the centre of mass [kg m^2], >= 0.
    L : float, optional
        Distance from the input point I to the output point O along the axis [m], >= 0
        (a body on the chain's axis; or give ``out``).
    a : float, optional
        Distance of the centre of mass from I along the axis [m]; default ``L/2``.
    out : (dx, dy), optional
        Planar chains: position of the output point relative to I [m] (instead of ``L``).
    cm : (cx, cy), optional
        Planar chains: position of the centre of mass relative to I [m] (instead of ``a``);
        default the midpoint of I and O.  Offsets couple translation and rotation.

    Notes
    -----
    Small motion: the body turns by ``Theta`` about I.  Newton and Euler about the centre of
    mass give, transverse (``u_c = Y_I + a Theta_I``)::

        Y_O = Y_I + L Theta_I,   Theta_O = Theta_I,
        Q_O = Q_I + m omega^2 u_c,
        M_O = M_I + L Q_I + (L - a) m omega^2 u_c - J omega^2 Theta_I

    and planar (``d = out``, ``c = cm``, ``a x b = a_x b_y - a_y b_x``)::

        X_O = X_I - d_y Theta,  Y_O = Y_I + d_x Theta,  Theta_O = Theta_I,
        Q_O = Q_I + m omega^2 (X_I - c_y Theta, Y_I + c_x Theta),
        M_O = M_I - J omega^2 Theta + c x Q_I + (d - c) x Q_O
    """

    m: float
    J: float
    L: float | None = None
    a: float | None = None
    out: tuple | None = None
    cm: tuple | None = None
    kinds = frozenset({"transverse", "planar"})

    def __post_init__(self):
        object.__setattr__(self, "m", scalar("RigidBody m", self.m, positive=True))
        object.__setattr__(self, "J", scalar("RigidBody J", self.J, nonnegative=True))
        if self.out is None:
            if self.L is None:
                raise ParameterError("RigidBody needs L (its length along the axis) or out=(dx, dy)")
            L = scalar("RigidBody L", self.L, nonnegative=True)
            out = (L, 0.0)
        else:
            if self.L is not None:
                raise ParameterError("RigidBody takes either L or out=(dx, dy), not both")
            out = _point2("RigidBody out", self.out)
            L = out[0] if out[1] == 0.0 else float(np.hypot(*out))
        if self.cm is None:
            if self.a is None:
                cm = (0.5 * out[0], 0.5 * out[1])
            else:
                cm = (scalar("RigidBody a", self.a), 0.0)
        else:
            if self.a is not None:
                raise ParameterError("RigidBody takes either a or cm=(cx, cy), not both")
            cm = _point2("RigidBody cm", self.cm)
        object.__setattr__(self, "L", L)
        object.__setattr__(self, "out", out)
        object.__setattr__(self, "cm", cm)
        object.__setattr__(self, "a", cm[0] if cm[1] == 0.0 else None)

    def __repr__(self) -> str:
        if self.out[1] == 0.0 and self.cm[1] == 0.0:
            return f"RigidBody(m={self.m!r}, J={self.J!r}, L={self.L!r}, a={self.a!r})"
        return f"RigidBody(m={self.m!r}, J={self.J!r}, out={self.out!r}, cm={self.cm!r})"

    def check_fits(self, kind: str) -> None:
        if kind == "transverse" and (self.out[1] != 0.0 or self.cm[1] != 0.0):
            raise ModelError("a RigidBody in a transverse chain lies on the chain's axis: out and cm "
                             f"need dy = 0; got out={self.out}, cm={self.cm} (use kind='planar')")

    @property
    def length(self) -> float:
        return self.L

    def span(self, kind: str) -> tuple:
        self._kind(kind)
        return self.out

    def tie(self, kind: str):
        dx, dy = self.out
        if KIND[self._kind(kind)].planar:
            return ((1.0, 0.0, -dy), (0.0, 1.0, dx), (0.0, 0.0, 1.0)), ()
        return ((1.0, dx), (0.0, 1.0)), ()

    def mass_factors(self, kind: str):
        cx, cy = self.cm
        if KIND[self._kind(kind)].planar:
            return (np.array([self.m, self.m, self.J]),
                    np.array([[1.0, 0.0, -cy], [0.0, 1.0, cx], [0.0, 0.0, 1.0]]))
        return np.array([self.m, self.J]), np.array([[1.0, cx], [0.0, 1.0]])

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        w = frequencies(omega)
        kind = self._kind(kind)
        m, J = self.m, self.J
        w2 = w**2
        (dx, dy), (cx, cy) = self.out, self.cm
        if not KIND[kind].planar:
            L, a = dx, cx
            U = self._eye(w, 4)
            U[..., 0, 1] = L
            U[..., 2, 3] = L
            U[..., 3, 0] = m * w2
            U[..., 3, 1] = m * a * w2
            U[..., 2, 0] = (L - a) * m * w2
            U[..., 2, 1] = (L - a) * a * m * w2 - J * w2
            return U
        # state [X, Y, Theta, M, Qx, Qy]
        U = self._eye(w, 6)
        U[..., 0, 2] = -dy
        U[..., 1, 2] = dx
        U[..., 4, 0] = m * w2                     # Qx_O = Qx_I + m w^2 (X - cy Theta)
        U[..., 4, 2] = -m * cy * w2
        U[..., 5, 1] = m * w2                     # Qy_O = Qy_I + m w^2 (Y + cx Theta)
        U[..., 5, 2] = m * cx * w2
        # M_O = M_I - J w^2 Theta + (cx Qy_I - cy Qx_I) + (ex Qy_O - ey Qx_O), e = d - c
        ex, ey = dx - cx, dy - cy
        U[..., 3, :] = 0.0
        U[..., 3, 3] = 1.0
        U[..., 3, 2] = -J * w2
        U[..., 3, 5] += cx
        U[..., 3, 4] += -cy
        U[..., 3, :] += ex * U[..., 5, :] - ey * U[..., 4, :]
        return U


def _point2(name: str, value) -> tuple:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a pair of finite numbers (dx, dy) [m]; got {value!r}") from None
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be a pair of finite numbers (dx, dy) [m]; got {value!r}")
    return (float(arr[0]), float(arr[1]))


