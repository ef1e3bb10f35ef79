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

With these signs every rule has the same form in the three kinds (``Q`` stands for ``Q``,
``Qx`` or ``Mx``; ``k* = k + i omega c`` is the complex stiffness of a spring with damper)::

    point mass m (or disk J):      Q_O = Q_I + m omega^2 Y        (M_O = M_I - J omega^2 Theta)
    spring k (in the chain):       Y_O = Y_I - Q / k*
    ground spring k (to ground):   Q_O = Q_I - k* Y
    rotational spring k (transv.): Theta_O = Theta_I + M / k*
    external point force F (+y):   Q_O = Q_I + F,   point moment C (ccw):  M_O = M_I - C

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

from dataclasses import dataclass, fields
from math import factorial

import numpy as np

from .._checks import finite_array, option, scalar
from ..errors import ModelError, ParameterError

__all__ = ["LumpedMass", "RigidBody", "Beam", "Rod", "Shaft", "Disk", "Spring",
           "RotationalSpring", "GroundSpring", "Support", "KINDS", "STATE_NAMES",
           "STATE_SIZE", "Element", "frequencies"]

KINDS = ("transverse", "longitudinal", "torsional")
STATE_NAMES = {"transverse": ("Y", "Theta", "M", "Q"), "longitudinal": ("X", "Qx"),
               "torsional": ("Theta_x", "Mx")}
STATE_SIZE = {k: len(v) for k, v in STATE_NAMES.items()}
#: lambda below which the beam functions use their power series.
SERIES_LAMBDA = 4.0
_N_TERMS = 18
#: lambda above which cosh(lambda) would overflow: the beam must be split.
MAX_LAMBDA = 700.0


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


def _series(mu: np.ndarray, j: int) -> np.ndarray:
    """s_j = sum_k mu^k / (4k + j)!  (mu = lambda^4), by Horner."""
    out = np.full(mu.shape, 1.0 / factorial(4 * (_N_TERMS - 1) + j))
    for k in range(_N_TERMS - 2, -1, -1):
        out = out * mu + 1.0 / factorial(4 * k + j)
    return out


def beam_functions(lam) -> tuple[np.ndarray, ...]:
    """``(s0, s1, s2, s3, s4)`` of lambda: S, T/lambda, U/lambda^2, V/lambda^3, (S-1)/lambda^4.

    Power series for ``lambda <= SERIES_LAMBDA`` (all terms positive, no cancellation),
    hyperbolic/trigonometric closed forms beyond.
    """
    lam = np.asarray(lam, dtype=float)
    if np.any(lam > MAX_LAMBDA):
        raise ParameterError(
            f"beam frequency parameter lambda = beta*l = {float(lam.max()):.4g} exceeds "
            f"{MAX_LAMBDA:g} (cosh overflows); split the beam into shorter Beam elements")
    mu = lam**4
    small = lam <= SERIES_LAMBDA
    out = [_series(np.where(small, mu, 0.0), j) for j in range(5)]
    if not np.all(small):
        L = np.where(small, 1.0, lam)
        ch, sh, c, s = np.cosh(L), np.sinh(L), np.cos(L), np.sin(L)
        S = 0.5 * (ch + c)
        closed = [S, 0.5 * (sh + s) / L, 0.5 * (ch - c) / L**2, 0.5 * (sh - s) / L**3,
                  (S - 1.0) / L**4]
        out = [np.where(small, a, b) for a, b in zip(out, closed)]
    return tuple(out)


class Element:
    """Common behaviour: the chain kinds an element fits and the kind check, and the
    structural facts the solvers read (length, grounding, inertia).

    Every stiffness of an element is positive (springs ``k > 0``, members ``EI, EA, GJ > 0``;
    a ground spring with ``k = 0`` is a pure damper and stores no energy), so a motion of a
    chain stores no strain energy exactly when it moves the whole chain rigidly: that is how
    :mod:`vibkit.mstmm.rigid` finds the rigid-body modes from these facts alone.
    """

    kinds: frozenset = frozenset()
    #: How the element ties its point to ground: None, "rigid" (Support: the displacement is
    #: zero) or "elastic" (a GroundSpring with k > 0: a rigid motion must not stretch it).
    grounding: str | None = None

    @property
    def length(self) -> float:
        """Distance from the input point to the output point along the axis [m] (0 for point elements)."""
        return 0.0

    def inertia_directions(self, kind: str) -> tuple:
        """Where the element carries inertia, as rows ``(offset, coefficients)``.

        ``coefficients`` act on the displacement components ``(Y, Theta)`` (transverse) or
        ``(X,)`` / ``(Theta_x,)`` at distance ``offset`` [m] from the input point; the kinetic
        energy of a motion vanishes exactly when every row gives zero.  Empty for massless
        elements (springs, supports).
        """
        return ()

    def _kind(self, kind: str) -> str:
        option("kind", kind, KINDS)
        if kind not in self.kinds:
            raise ModelError(f"{type(self).__name__} fits {sorted(self.kinds)} chains, not {kind!r}")
        return kind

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


# -- point elements --------------------------------------------------------------------
@dataclass(frozen=True)
class LumpedMass(Element):
    """A point mass ``m`` [kg] with rotary inertia ``J`` [kg m^2] (J enters transverse chains only).

    Notes
    -----
    ``Q_O = Q_I + m omega^2 Y``; transverse also ``M_O = M_I - J omega^2 Theta``.
    """

    m: float
    J: float = 0.0
    kinds = frozenset({"transverse", "longitudinal"})

    def __post_init__(self):
        object.__setattr__(self, "m", scalar("LumpedMass m", self.m, positive=True))
        object.__setattr__(self, "J", scalar("LumpedMass J", self.J, nonnegative=True))

    def inertia_directions(self, kind: str) -> tuple:
        if kind == "transverse":
            return ((0.0, (1.0, 0.0)),) + (((0.0, (0.0, 1.0)),) if self.J > 0 else ())
        return ((0.0, (1.0,)),)

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        w = frequencies(omega)
        s = STATE_SIZE[self._kind(kind)]
        U = self._eye(w, s)
        U[..., s - 1, 0] = self.m * w**2
        if s == 4:
            U[..., 2, 1] = -self.J * w**2
        return U


@dataclass(frozen=True)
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

    def inertia_directions(self, kind: str) -> tuple:
        return ((0.0, (1.0,)),)

    def transfer(self, omega, kind: str = "torsional") -> np.ndarray:
        w = frequencies(omega)
        self._kind(kind)
        U = self._eye(w, 2)
        U[..., 1, 0] = self.J * w**2
        return U


class _SpringElement(Element):
    """Shared check of connection springs: stiffness ``k`` and damper ``c`` (``_check_damper``)."""

    def __post_init__(self):
        k, c = _check_damper(type(self).__name__, self.k, self.c)
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "c", c)


@dataclass(frozen=True)
class Spring(_SpringElement):
    """A spring of stiffness ``k`` (with damper ``c``) in the chain, between two points.

    Transverse: a shear spring ``Y_O = Y_I - Q/k*`` that passes rotation and moment (Rui's
    transverse spring); longitudinal ``X_O = X_I - Qx/k*`` [k in N/m]; torsional
    ``Theta_O = Theta_I - Mx/k*`` [k in N m/rad].  ``k* = k + i omega c``.
    """

    k: float
    c: float = 0.0
    kinds = frozenset(KINDS)

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        w = frequencies(omega)
        s = STATE_SIZE[self._kind(kind)]
        ks = _stiffness(self.k, self.c, w)
        U = self._eye(w, s, ks.dtype)
        U[..., 0, s - 1] = -1.0 / ks
        return U


@dataclass(frozen=True)
class RotationalSpring(_SpringElement):
    """A rotational (hinge) spring ``k`` [N m/rad] in a transverse chain.

    ``Theta_O = Theta_I + M/k*`` (passes Y, M and Q).  In a torsional chain it is the torsion
    spring ``Theta_O = Theta_I - Mx/k*`` (the same as :class:`Spring` there).
    """

    k: float
    c: float = 0.0
    kinds = frozenset({"transverse", "torsional"})

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        w = frequencies(omega)
        s = STATE_SIZE[self._kind(kind)]
        ks = _stiffness(self.k, self.c, w)
        U = self._eye(w, s, ks.dtype)
        if s == 4:
            U[..., 1, 2] = 1.0 / ks
        else:
            U[..., 0, 1] = -1.0 / ks
        return U


@dataclass(frozen=True)
class GroundSpring(Element):
    """A spring ``k`` (with damper ``c``) from the point to ground: ``Q_O = Q_I - k* Y``.

    ``k = 0`` with ``c > 0`` is a pure damper to ground.
    """

    k: float
    c: float = 0.0
    kinds = frozenset(KINDS)

    def __post_init__(self):
        k = scalar("GroundSpring k", self.k, nonnegative=True)
        c = scalar("GroundSpring damping c", self.c, nonnegative=True)
        if k == 0 and c == 0:
            raise ParameterError("GroundSpring needs k > 0 or c > 0; got k=0.0 and c=0.0")
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "c", c)

    @property
    def grounding(self) -> str | None:
        """``"elastic"`` when ``k > 0``; a pure damper (``k = 0``) stores no energy: None."""
        return "elastic" if self.k > 0 else None

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        w = frequencies(omega)
        s = STATE_SIZE[self._kind(kind)]
        ks = _stiffness(self.k, self.c, w)
        U = self._eye(w, s, ks.dtype)
        U[..., s - 1, 0] = -ks
        return U


@dataclass(frozen=True)
class Support(Element):
    """An intermediate rigid support: the displacement (Y, X or Theta_x) is zero at this point.

    The reaction is an extra unknown, so a support has no transfer matrix: chains containing
    one are solved point by point (:meth:`vibkit.mstmm.Chain.point_system`).  Rotation and
    moment pass unchanged; the force component jumps by the reaction.
    """

    kinds = frozenset(KINDS)
    grounding = "rigid"

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        raise ModelError(
            "a Support has no transfer matrix (its reaction force is an unknown); solve the "
            "chain point by point with Chain.point_system or the response functions")


# -- bodies with length ------------------------------------------------------------------
@dataclass(frozen=True)
class RigidBody(Element):
    """A planar rigid body in a transverse chain.

    Parameters
    ----------
    m : float
        Mass [kg], > 0.
    J : float
        Moment of inertia about the centre of mass [kg m^2], >= 0.
    L : float
        Distance from the input point I to the output point O along the axis [m], >= 0.
    a : float, optional
        Distance of the centre of mass from I along the axis [m]; default ``L/2``.

    Notes
    -----
    Small motion ``Y(x) = Y_I + x Theta_I``; Newton and Euler about the centre of mass give::

        Y_O = Y_I + L Theta_I,   Theta_O = Theta_I,
        Q_O = Q_I + m omega^2 (Y_I + a Theta_I),
        M_O = M_I + L Q_I + (L - a) m omega^2 (Y_I + a Theta_I) - J omega^2 Theta_I
    """

    m: float
    J: float
    L: float
    a: float | None = None
    kinds = frozenset({"transverse"})

    def __post_init__(self):
        object.__setattr__(self, "m", scalar("RigidBody m", self.m, positive=True))
        object.__setattr__(self, "J", scalar("RigidBody J", self.J, nonnegative=True))
        object.__setattr__(self, "L", scalar("RigidBody L", self.L, nonnegative=True))
        a = 0.5 * self.L if self.a is None else scalar("RigidBody a", self.a)
        object.__setattr__(self, "a", a)

    @property
    def length(self) -> float:
        return self.L

    def inertia_directions(self, kind: str) -> tuple:
        """The mass at the centre of mass (``Y_I + a Theta_I``) and, with ``J > 0``, the rotation."""
        return ((0.0, (1.0, self.a)),) + (((0.0, (0.0, 1.0)),) if self.J > 0 else ())

    def transfer(self, omega, kind: str = "transverse") -> np.ndarray:
        w = frequencies(omega)
        self._kind(kind)
        m, J, L, a = self.m, self.J, self.L, self.a
        w2 = w**2
        U = self._eye(w, 4)
        U[..., 0, 1] = L
        U[..., 2, 3] = L
        U[..., 3, 0] = m * w2
        U[..., 3, 1] = m * a * w2
        U[..., 2, 0] = (L - a) * m * w2
        U[..., 2, 1] = (L - a) * a * m * w2 - J * w2
        return U


class _Continuous(Element):
    """Shared checks of elements with distributed mass (Beam, Rod, Shaft): every parameter
    (a stiffness, a mass per length, the length L) must be a finite number > 0."""

    def __post_init__(self):
        for f in fields(self):
            value = scalar(f"{type(self).__name__} {f.name}", getattr(self, f.name), positive=True)
            object.__setattr__(self, f.name, value)

    @property
    def length(self) -> float:
        return self.L

    def inertia_directions(self, kind: str) -> tuple:
        """Mass spread over a positive length: a rigid motion of the member (linear in x) has
        no kinetic energy only if its displacement vanishes at both ends."""
        one = (1.0, 0.0) if kind == "transverse" else (1.0,)
        return ((0.0, one), (self.L, one))

    def _x(self, x) -> np.ndarray:
        xa = finite_array("x", x)
        if np.any(xa < 0) or np.any(xa > self.L * (1 + 1e-12)):
            bad = float(xa.flat[int(np.flatnonzero(((xa < 0) | (xa > self.L * (1 + 1e-12))).ravel())[0])])
            raise ParameterError(f"x must lie in [0, L] = [0, {self.L:g}] m; got {bad!r}")
        return np.minimum(xa, self.L)

    def transfer(self, omega, kind: str | None = None) -> np.ndarray:
        """Transfer matrix over the whole length, shape ``omega.shape + (s, s)``."""
        self._kind(kind or next(iter(self.kinds)))
        return self.transfer_at(omega, self.L)


@dataclass(frozen=True)
class Beam(_Continuous):
    """A uniform Euler-Bernoulli beam in a transverse chain.

    Parameters
    ----------
    EI : float
        Bending stiffness [N m^2], > 0.
    rhoA : float
        Mass per unit length [kg/m], > 0.
    L : float
        Length [m], > 0.

    Notes
    -----
    ``beta^4 = rhoA omega^2 / EI``; matrix in the module docstring.  :meth:`transfer_at` is
    the matrix from the input to the section at distance ``x``.
    """

    EI: float
    rhoA: float
    L: float
    kinds = frozenset({"transverse"})

    def lam(self, omega, x=None) -> np.ndarray:
        """Frequency parameter ``lambda = beta x`` (default ``x = L``)."""
        w = frequencies(omega)
        x = self.L if x is None else self._x(x)
        return (self.rhoA * w**2 / self.EI) ** 0.25 * x

    def transfer_at(self, omega, x) -> np.ndarray:
        """Matrix from the input to distance ``x`` [m]; shape ``broadcast(omega, x) + (4, 4)``."""
        w = frequencies(omega)
        x = self._x(x)
        w, x = np.broadcast_arrays(w, x)
        EI = self.EI
        mu = self.rhoA * w**2 / EI * x**4                  # lambda^4
        s0, s1, s2, s3, _ = beam_functions(mu**0.25)
        U = np.empty(w.shape + (4, 4))
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = np.where(x > 0, 1.0 / np.where(x > 0, x, 1.0), 0.0)
        U[..., 0, :] = np.stack([s0, x * s1, x**2 * s2 / EI, x**3 * s3 / EI], -1)
        U[..., 1, :] = np.stack([mu * s3 * xi, s0, x * s1 / EI, x**2 * s2 / EI], -1)
        U[..., 2, :] = np.stack([EI * mu * s2 * xi**2, EI * mu * s3 * xi, s0, x * s1], -1)
        U[..., 3, :] = np.stack([EI * mu * s1 * xi**3, EI * mu * s2 * xi**2, mu * s3 * xi, s0], -1)
        return U

    def uniform_load_state(self, omega, x=None) -> np.ndarray:
        """State at ``x`` caused by a unit uniform load q = 1 N/m (+y) from a zero input state.

        ``q * [x^4 s4/EI, x^3 s3/EI, x^2 s2, x s1]``: the forcing column of the extended
        transfer matrix (``int_0^x U(x - t) e_Q dt``).
        """
        w = frequencies(omega)
        x = self.L if x is None else self._x(x)
        w, x = np.broadcast_arrays(w, x)
        lam = (self.rhoA * w**2 / self.EI) ** 0.25 * x
        _, s1, s2, s3, s4 = beam_functions(lam)
        return np.stack([x**4 * s4 / self.EI, x**3 * s3 / self.EI, x**2 * s2, x * s1], -1)


@dataclass(frozen=True)
class _Wave(_Continuous):
    """Rod and shaft: the 2-state wave equation ``z' = [[0, -1/S], [rho w^2, 0]] z``."""

    def _params(self) -> tuple[float, float]:
        raise NotImplementedError

    def wavenumber(self, omega) -> np.ndarray:
        """``kappa = omega sqrt(rho / S)`` [rad/m]."""
        S, rho = self._params()
        return frequencies(omega) * np.sqrt(rho / S)

    def transfer_at(self, omega, x) -> np.ndarray:
        """Matrix from the input to distance ``x`` [m]; shape ``broadcast(omega, x) + (2, 2)``."""
        S, rho = self._params()
        w = frequencies(omega)
        x = self._x(x)
        w, x = np.broadcast_arrays(w, x)
        kx = w * np.sqrt(rho / S) * x
        sinc = np.sinc(kx / np.pi)                    # sin(kx)/(kx), 1 at kx = 0
        U = np.empty(w.shape + (2, 2))
        U[..., 0, 0] = U[..., 1, 1] = np.cos(kx)
        U[..., 0, 1] = -x * sinc / S
        U[..., 1, 0] = rho * w**2 * x * sinc
        return U

    def uniform_load_state(self, omega, x=None) -> np.ndarray:
        """State at ``x`` from a unit distributed load (1 N/m or 1 N m/m) from a zero input.

        ``[-(1 - cos kx)/(S k^2), sin(kx)/k]``, written with sinc so it is exact at omega = 0.
        """
        S, rho = self._params()
        w = frequencies(omega)
        x = self.L if x is None else self._x(x)
        w, x = np.broadcast_arrays(w, x)
        kx = w * np.sqrt(rho / S) * x
        return np.stack([-0.5 * x**2 * np.sinc(kx / (2 * np.pi)) ** 2 / S,
                         x * np.sinc(kx / np.pi)], -1)


@dataclass(frozen=True)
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


@dataclass(frozen=True)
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
