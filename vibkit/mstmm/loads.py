r"""External loads on an MSTMM chain: point loads at connection points, uniform loads on members.

Loads are kept apart from the structure (a :class:`~vibkit.mstmm.Chain`) and passed to the
response functions.  Amplitudes are numbers (complex for harmonic loads, the phase of
``e^{i Omega t}``) or, for time-dependent analyses (:func:`~vibkit.mstmm.periodic_steady_state`,
:func:`~vibkit.mstmm.transient_response`), callables ``f(t)`` returning a real number.

A point load is a generalised force on the displacement components of its point: ``F``
(+y transverse, +x longitudinal, a torque about +x torsional; in a planar chain the pair
``F = (Fx, Fy)`` in global axes) and a counter-clockwise moment ``M`` (transverse and
planar chains).  By the sign rule of :mod:`vibkit.mstmm.kinds` it makes the force
conjugate to each displacement jump by ``sign *`` itself: ``Q -> Q + F`` (``Qx, Qy`` alike)
and ``M -> M - M_ext``.

A uniform load ``q`` [N/m] acts along one field of a member, in the member's own axes:
``direction="transverse"`` (bending: local +v, which is +y for a member along x) or
``"axial"`` (local +u: the axial force of a rod or planar beam, torque per length on a
shaft); by default the transverse field of a beam and the only field of a rod or shaft.  It
enters that field's equation (``Q' = rhoA omega^2 v + q``), so the extended transfer matrix
of the member gets the forcing column
``q * member.uniform_load_state(omega, kind=..., direction=...)`` (rotated to global axes).

Examples
--------
>>> from vibkit import mstmm as tm
>>> tm.PointLoad(at=2, F=1.0)
PointLoad(at=2, F=1.0, M=0.0)
>>> tm.PointLoad(at=1, F=(0.0, -5.0), M=2.0)           # planar: (Fx, Fy) in global axes
PointLoad(at=1, F=(0.0, -5.0), M=2.0)
>>> tm.UniformLoad(element=0, q=-9.81 * 7.8)
UniformLoad(element=0, q=-76.518)
>>> tm.UniformLoad(element=1, q=3.0, direction="axial")
UniformLoad(element=1, q=3.0, direction='axial')

:func:`self_weight` lists the loads of a chain's own weight (gravity along -y): on a
horizontal transverse chain ``-rhoA g`` on every beam, ``-m g`` on every mass and rigid body,
the latter at its centre of mass, i.e. a force and a moment at its input point (a planar
chain's members carry the components of their weight in their own axes):

>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=2.0, L=1.0), tm.RigidBody(m=3.0, J=0.1, L=0.4, a=0.1)])
>>> for ld in tm.self_weight(c, g=10.0):
...     print(ld)
UniformLoad(element=0, q=-20.0)
PointLoad(at=1, F=-30.0, M=-3.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Number

import numpy as np

from ..errors import ModelError, NotFiniteError, ParameterError, ShapeError
from .kinds import KIND

__all__ = ["PointLoad", "UniformLoad", "DIRECTIONS", "element_forcing", "point_jumps", "check_loads",
           "point_components", "field_index", "is_time_dependent", "evaluate_loads",
           "amplitude_samples", "real_amplitudes", "self_weight"]

#: Field a uniform load acts along, in member axes: the law of :mod:`vibkit.mstmm.fields`.
DIRECTIONS = {"transverse": "bending", "axial": "wave"}


def _amplitude(name: str, value):
    if callable(value):
        return value
    if isinstance(value, bool) or not isinstance(value, (Number, np.number)):
        raise ParameterError(f"{name} must be a number (complex allowed) or a callable of t; "
                             f"got {value!r}")
    v = complex(value)
    if not (np.isfinite(v.real) and np.isfinite(v.imag)):
        raise NotFiniteError(f"{name} must be finite; got {value!r}")
    return float(v.real) if v.imag == 0 and not isinstance(value, complex) else v


def _force(value):
    """A point force: one amplitude (1-D chains) or a pair ``(Fx, Fy)`` (planar chains)."""
    if isinstance(value, (tuple, list)) or (isinstance(value, np.ndarray) and value.ndim):
        if len(value) != 2:
            raise ParameterError(f"PointLoad F must be a number (complex allowed), a callable of t, "
                                 f"or a pair (Fx, Fy) for a planar chain; got {value!r} "
                                 f"({len(value)} entries)")
        return tuple(_amplitude(f"PointLoad F[{i}]", v) for i, v in enumerate(value))
    try:
        return _amplitude("PointLoad F", value)
    except ParameterError:
        raise ParameterError(f"PointLoad F must be a number (complex allowed), a callable of t, or a "
                             f"pair (Fx, Fy) for a planar chain; got {value!r}") from None


def _index(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ParameterError(f"{name} must be an integer >= 0; got {value!r}")
    return int(value)


@dataclass(frozen=True)
class PointLoad:
    """A force ``F`` [N] and a counter-clockwise moment ``M`` [N m] at connection point ``at``.

    ``F``: along +y (transverse), +x (longitudinal), a torque [N m] about +x (torsional), or
    the pair ``(Fx, Fy)`` in global axes (planar chains).  ``M``: transverse and planar
    chains only.  Each amplitude is a number or a callable of t.  Point ``j`` is the input
    of element ``j``; 0 is the left end, ``len(elements)`` the right end.
    """

    at: int
    F: complex = 0.0
    M: complex = 0.0

    def __post_init__(self):
        object.__setattr__(self, "at", _index("PointLoad at", self.at))
        object.__setattr__(self, "F", _force(self.F))
        object.__setattr__(self, "M", _amplitude("PointLoad M", self.M))

    def amplitudes(self) -> tuple:
        """``((label, value), ...)``: every amplitude of the load, labelled as its argument."""
        if isinstance(self.F, tuple):
            return (("F[0]", self.F[0]), ("F[1]", self.F[1]), ("M", self.M))
        return (("F", self.F), ("M", self.M))

    def with_amplitudes(self, values) -> PointLoad:
        """The same load with its amplitudes (in :meth:`amplitudes` order) replaced."""
        values = tuple(values)
        if isinstance(self.F, tuple):
            return PointLoad(self.at, values[:2], values[2])
        return PointLoad(self.at, values[0], values[1])


@dataclass(frozen=True, repr=False)
class UniformLoad:
    """A uniform distributed load ``q`` [N/m] over the whole of member ``element`` (a Beam, Rod
    or Shaft), in the member's own axes.

    ``direction``: ``"transverse"`` (the bending field, local +v; +y for a member along x) or
    ``"axial"`` (local +u: along a rod or planar beam, torque per length on a shaft); None
    picks the transverse field of a beam and the only field of a rod or shaft.
    """

    element: int
    q: complex
    direction: str | None = None

    def __post_init__(self):
        object.__setattr__(self, "element", _index("UniformLoad element", self.element))
        object.__setattr__(self, "q", _amplitude("UniformLoad q", self.q))
        if self.direction is not None and self.direction not in DIRECTIONS:
            raise ParameterError(f"UniformLoad direction must be one of {list(DIRECTIONS)} or None; "
                                 f"got {self.direction!r}")

    def __repr__(self) -> str:
        extra = "" if self.direction is None else f", direction={self.direction!r}"
        return f"UniformLoad(element={self.element!r}, q={self.q!r}{extra})"

    def amplitudes(self) -> tuple:
        return (("q", self.q),)

    def with_amplitudes(self, values) -> UniformLoad:
        (q,) = tuple(values)
        return UniformLoad(self.element, q, self.direction)


def field_index(chain, ld: UniformLoad) -> int:
    """Index of the member field (:meth:`~vibkit.mstmm.members.Member.fields`) a uniform load
    acts along; ModelError if the member has no such field."""
    e = chain.elements[ld.element]
    laws = [f.law for f in e.fields(chain.kind)]
    if ld.direction is None:
        return len(laws) - 1
    law = DIRECTIONS[ld.direction]
    if law not in laws:
        have = [d for d, lw in DIRECTIONS.items() if lw in laws]
        raise ModelError(f"UniformLoad direction={ld.direction!r}: a {type(e).__name__} in a "
                         f"{chain.kind} chain carries no {ld.direction} field; expected one of {have}")
    return laws.index(law)


def point_components(kind: str, ld: PointLoad) -> tuple:
    """The generalised forces of a point load on the displacement components of ``kind``:
    ``((component, value, label), ...)`` (zero amplitudes left out)."""
    k = KIND[kind]
    if k.planar:
        F = ld.F if isinstance(ld.F, tuple) else (0.0, 0.0)
        parts = ((0, F[0], "F[0]"), (1, F[1], "F[1]"), (2, ld.M, "M"))
    elif k.nc == 2:
        parts = ((0, ld.F, "F"), (1, ld.M, "M"))
    else:
        parts = ((0, ld.F, "F"),)
    return tuple(p for p in parts if callable(p[1]) or p[1] != 0)


def check_loads(chain, loads) -> tuple:
    """Validate ``loads`` against ``chain``; return them as a tuple.

    Raises
    ------
    ModelError
        A point outside ``0 .. len(elements)``, an element index out of range or not a
        member (Beam, Rod, Shaft), a direction the member does not carry, a moment on a
        2-state chain, a scalar force in a planar chain or a pair in a 1-D one, or an object
        that is not a load.
    """
    if loads is None:
        return ()
    if isinstance(loads, (PointLoad, UniformLoad)):
        loads = (loads,)
    try:
        loads = tuple(loads)
    except TypeError:
        raise ModelError(f"loads must be a sequence of PointLoad/UniformLoad; got {loads!r}") from None
    n = len(chain.elements)
    planar = KIND[chain.kind].planar
    for i, ld in enumerate(loads):
        if isinstance(ld, PointLoad):
            if ld.at > n:
                raise ModelError(f"loads[{i}]: PointLoad at={ld.at} but the chain has points "
                                 f"0 .. {n}")
            if chain.state_size == 2 and (callable(ld.M) or ld.M != 0):
                raise ModelError(f"loads[{i}]: a {chain.kind} chain carries no bending moment; "
                                 f"PointLoad M must be 0, got {ld.M!r}")
            pair = isinstance(ld.F, tuple)
            if planar and not pair and (callable(ld.F) or ld.F != 0):
                raise ModelError(f"loads[{i}]: PointLoad F in a planar chain must be a pair (Fx, Fy) "
                                 f"in global axes [N]; got the scalar {ld.F!r}")
            if pair and not planar:
                raise ModelError(f"loads[{i}]: PointLoad F={ld.F!r} is a pair (Fx, Fy), which only a "
                                 f"planar chain takes; a {chain.kind} chain needs one number")
        elif isinstance(ld, UniformLoad):
            if ld.element >= n:
                raise ModelError(f"loads[{i}]: UniformLoad element={ld.element} but the chain has "
                                 f"elements 0 .. {n - 1}")
            e = chain.elements[ld.element]
            if not e.is_member:
                raise ModelError(f"loads[{i}]: UniformLoad needs a Beam, Rod or Shaft, but element "
                                 f"{ld.element} is a {type(e).__name__}")
            try:
                field_index(chain, ld)
            except ModelError as exc:
                raise ModelError(f"loads[{i}]: {exc}") from None
        else:
            raise ModelError(f"loads[{i}] must be a PointLoad or UniformLoad; got {type(ld).__name__}")
    return loads


def self_weight(chain, *, g: float = 9.81) -> tuple:
    """Loads of the own weight of a transverse or planar chain, gravity ``g`` [m/s^2] along -y.

    Transverse chains (horizontal axis): every Beam carries ``UniformLoad(j, q=-rhoA g)``.
    Planar chains: a member at ``angle`` a (its axis ``u = (cos a, sin a)``, ``v = (-sin a,
    cos a)``) carries the components of its weight per length in its own axes,
    ``UniformLoad(j, q=-rhoA g sin a, direction="axial")`` and ``UniformLoad(j, q=-rhoA g cos a,
    direction="transverse")`` (a component whose direction cosine is below ``4 eps``, the
    rounding of an axis along x or y, is left out).

    Every element with point mass (:meth:`~vibkit.mstmm.base.Element.mass_factors` ``W, C``:
    the vertical translation of its centre of mass is the row of ``C`` for y on the input
    displacements) carries its weight ``-W g`` as the generalised force ``-W g C[y]`` on its
    input point: ``PointLoad(at=j, F=-m g)`` for a LumpedMass (planar: ``F=(0, -m g)``), and
    for a RigidBody whose centre of mass lies ``cx`` in front of its input point also the
    moment ``M = -m g cx`` (counter-clockwise) of the weight about that point.  Springs and
    supports weigh nothing.  The states at the connection points are those of the weight at
    the centre of mass; inside a rigid body the chain has no states.

    Raises
    ------
    ModelError
        A chain that is neither transverse nor planar (the axis of a longitudinal or
        torsional chain has no "down").
    ParameterError, NotFiniteError
        ``g`` not a number > 0, or not finite.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> post = tm.Chain([tm.Beam(EI=1.0, rhoA=2.0, L=1.0, EA=10.0, angle=np.pi / 2),
    ...                  tm.LumpedMass(m=3.0)], kind="planar")
    >>> tm.self_weight(post, g=10.0)
    (UniformLoad(element=0, q=-20.0, direction='axial'), PointLoad(at=1, F=(0.0, -30.0), M=0.0))
    """
    from .._checks import scalar
    from .chain import check_chain

    chain = check_chain(chain)
    g = scalar("g", g, positive=True)
    if chain.kind not in ("transverse", "planar"):
        raise ModelError(f"self_weight needs a transverse or planar chain (gravity along -y); got a "
                         f"{chain.kind} chain, whose axis has no 'down'")
    planar = chain.kind == "planar"
    tiny = 4 * np.finfo(float).eps
    loads = []
    for j, e in enumerate(chain.elements):
        if e.is_member:
            w = e.rhoA * g
            if not planar:
                loads.append(UniformLoad(element=j, q=-w))
                continue
            a = e.angle_in(chain.kind)
            for direction, cosine in (("axial", np.sin(a)), ("transverse", np.cos(a))):
                if abs(cosine) > tiny:
                    loads.append(UniformLoad(element=j, q=-w * float(cosine), direction=direction))
            continue
        factors = e.mass_factors(chain.kind)
        if factors is None:
            continue
        W, C = factors
        y = 1 if planar else 0                     # the row of the vertical translation
        F = -float(W[y]) * g
        if planar:
            loads.append(PointLoad(at=j, F=(F * float(C[y, 0]) + 0.0, F * float(C[y, 1])),
                                   M=F * float(C[y, 2]) + 0.0))
        else:
            loads.append(PointLoad(at=j, F=F * float(C[y, 0]), M=F * float(C[y, 1]) + 0.0))
    return tuple(loads)


def amplitude_samples(value, times, label: str) -> np.ndarray:
    """Real values of one load amplitude at ``times``: shape ``(len(times),)``.

    A number is constant (its imaginary part must be zero); a callable is called once per time
    with a float and must return one real, finite number (a complex one with zero imaginary
    part counts as real).  Every failure is a vibkit error naming ``label`` (e.g.
    ``"loads[0].F"``) and the time: an exception raised by the callable (re-raised as
    ParameterError), an array instead of a number (ShapeError), a value with a non-zero
    imaginary part (ParameterError: a time history is real) or NaN/inf (NotFiniteError).
    """
    times = np.asarray(times, float)
    if not callable(value):
        v = complex(value)
        if v.imag != 0:
            raise ParameterError(f"{label} must be real for a response in time; got {value!r} "
                                 "(complex amplitudes are phases of harmonic loads: use "
                                 "steady_state)")
        return np.full(times.shape, v.real)
    out = np.empty(times.shape)
    for k, tk in enumerate(times.ravel()):
        tk = float(tk)
        try:
            raw = value(tk)
        except Exception as exc:  # noqa: BLE001 - re-raised with the load and the time named
            raise ParameterError(f"{label}(t) raised {type(exc).__name__} at t={tk!r}: {exc}") from exc
        arr = np.asarray(raw)
        if arr.ndim != 0:
            raise ShapeError(f"{label}(t) must return one number per time; {label}({tk!r}) "
                             f"returned an array of shape {arr.shape}")
        if arr.dtype.kind == "c":
            if arr.imag != 0:
                raise ParameterError(f"{label}(t) must return real numbers (a load in time is "
                                     f"real); {label}({tk!r}) returned {raw!r}")
            arr = arr.real                         # a zero imaginary part is real
        if arr.dtype.kind not in "iuf":
            raise ShapeError(f"{label}(t) must return a real number; {label}({tk!r}) returned "
                             f"{raw!r}")
        x = float(arr)
        if not np.isfinite(x):
            raise NotFiniteError(f"{label}(t) must be finite; {label}({tk!r}) returned {x!r}")
        out.flat[k] = x
    return out


def real_amplitudes(loads, where: str) -> None:
    """Refuse a complex number amplitude in ``loads`` (``where`` names the function)."""
    for i, ld in enumerate(loads):
        for name, v in ld.amplitudes():
            if not callable(v) and complex(v).imag != 0:
                raise ParameterError(
                    f"{where} needs real load amplitudes; loads[{i}].{name} = {v!r} is complex "
                    "(complex amplitudes are phases of harmonic loads: use steady_state)")


def is_time_dependent(loads) -> bool:
    """True if any amplitude is a callable of t."""
    return any(callable(v) for ld in loads for v in _values(ld))


def _values(ld):
    return tuple(v for _, v in ld.amplitudes())


def _constant(loads, where: str):
    if is_time_dependent(loads):
        raise ParameterError(f"{where} needs load amplitudes that are numbers; a callable of t "
                             "belongs to periodic_steady_state or transient_response")


def evaluate_loads(loads, t: float) -> tuple:
    """The loads with every callable amplitude replaced by its value at time ``t``."""
    return tuple(ld.with_amplitudes(v(t) if callable(v) else v for v in _values(ld)) for ld in loads)


def point_jumps(chain, loads) -> np.ndarray:
    """Jump of the state at every point caused by point loads, shape ``(n_points, s)``.

    The force conjugate to each displacement jumps by ``sign *`` the load on it
    (:mod:`vibkit.mstmm.kinds`): transverse ``[0, 0, -M, F]``, 2-state ``[0, F]``, planar
    ``[0, 0, 0, -M, Fx, Fy]``.
    """
    loads = check_loads(chain, loads)
    _constant(loads, "this function")
    k = KIND[chain.kind]
    vals = [v for ld in loads for v in _values(ld)]
    J = np.zeros((chain.n_points, k.s), dtype=np.result_type(float, *vals) if vals else float)
    for ld in loads:
        if isinstance(ld, PointLoad):
            for comp, v, _ in point_components(chain.kind, ld):
                J[ld.at, k.conjugate[comp]] += k.sign[comp] * v
    return J


def element_forcing(chain, omega, loads) -> np.ndarray:
    """Forcing column of every element at ``omega``: ``(n_elements,) + omega.shape + (s,)``."""
    loads = check_loads(chain, loads)
    _constant(loads, "this function")
    w = np.asarray(omega, dtype=float)
    s = chain.state_size
    qs = [ld.q for ld in loads if isinstance(ld, UniformLoad)]
    f = np.zeros((len(chain.elements),) + w.shape + (s,), dtype=np.result_type(float, *qs) if qs else float)
    for ld in loads:
        if isinstance(ld, UniformLoad):
            e = chain.elements[ld.element]
            f[ld.element] += ld.q * e.uniform_load_state(w, kind=chain.kind, direction=field_index(chain, ld))
    return f
