r"""External loads on an MSTMM chain: point loads at connection points, uniform loads on members.

Loads are kept apart from the structure (a :class:`~vibkit.mstmm.Chain`) and passed to the
response functions.  Amplitudes are numbers (complex for harmonic loads, the phase of
``e^{i Omega t}``) or, for time-dependent analyses (:func:`~vibkit.mstmm.periodic_steady_state`,
:func:`~vibkit.mstmm.transient_response`), callables ``f(t)`` returning a real number.

Signs (see :mod:`vibkit.mstmm.elements`): a point force ``F`` acts along +y (+x, or is a
torque about +x in a torsional chain) and makes the force component jump,
``Q -> Q + F``; a point moment ``M`` is counter-clockwise and makes the bending moment jump,
``M -> M - M_ext``.  A uniform load ``q`` [N/m] along +y (+x; torque per length for a shaft)
enters the field equation ``Q' = rhoA omega^2 Y + q``, so the extended transfer matrix of the
element gets the forcing column ``q * element.uniform_load_state(omega)``.

Examples
--------
>>> from vibkit import mstmm as tm
>>> tm.PointLoad(at=2, F=1.0)
PointLoad(at=2, F=1.0, M=0.0)
>>> tm.UniformLoad(element=0, q=-9.81 * 7.8)
UniformLoad(element=0, q=-76.518)
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Number

import numpy as np

from ..errors import ModelError, NotFiniteError, ParameterError, ShapeError
from .elements import Beam, Rod, Shaft

__all__ = ["PointLoad", "UniformLoad", "element_forcing", "point_jumps", "check_loads",
           "is_time_dependent", "evaluate_loads", "amplitude_samples", "real_amplitudes"]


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


def _index(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ParameterError(f"{name} must be an integer >= 0; got {value!r}")
    return int(value)


@dataclass(frozen=True)
class PointLoad:
    """A force ``F`` [N] (+y, +x, or torque [N m] in a torsional chain) and a moment ``M`` [N m]
    (counter-clockwise; transverse chains only) at connection point ``at``.

    Point ``j`` is the input of element ``j``; 0 is the left end, ``len(elements)`` the right end.
    """

    at: int
    F: complex = 0.0
    M: complex = 0.0

    def __post_init__(self):
        object.__setattr__(self, "at", _index("PointLoad at", self.at))
        object.__setattr__(self, "F", _amplitude("PointLoad F", self.F))
        object.__setattr__(self, "M", _amplitude("PointLoad M", self.M))


@dataclass(frozen=True)
class UniformLoad:
    """A uniform distributed load ``q`` [N/m] (+y; +x on a rod; torque per length on a shaft)
    over the whole of element ``element`` (a Beam, Rod or Shaft)."""

    element: int
    q: complex

    def __post_init__(self):
        object.__setattr__(self, "element", _index("UniformLoad element", self.element))
        object.__setattr__(self, "q", _amplitude("UniformLoad q", self.q))


def check_loads(chain, loads) -> tuple:
    """Validate ``loads`` against ``chain``; return them as a tuple.

    Raises
    ------
    ModelError
        A point outside ``0 .. len(elements)``, an element index out of range or not a
        Beam/Rod/Shaft, a moment on a 2-state chain, or an object that is not a load.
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
    for i, ld in enumerate(loads):
        if isinstance(ld, PointLoad):
            if ld.at > n:
                raise ModelError(f"loads[{i}]: PointLoad at={ld.at} but the chain has points "
                                 f"0 .. {n}")
            if chain.state_size == 2 and (callable(ld.M) or ld.M != 0):
                raise ModelError(f"loads[{i}]: a {chain.kind} chain carries no bending moment; "
                                 f"PointLoad M must be 0, got {ld.M!r}")
        elif isinstance(ld, UniformLoad):
            if ld.element >= n:
                raise ModelError(f"loads[{i}]: UniformLoad element={ld.element} but the chain has "
                                 f"elements 0 .. {n - 1}")
            e = chain.elements[ld.element]
            if not isinstance(e, (Beam, Rod, Shaft)):
                raise ModelError(f"loads[{i}]: UniformLoad needs a Beam, Rod or Shaft, but element "
                                 f"{ld.element} is a {type(e).__name__}")
        else:
            raise ModelError(f"loads[{i}] must be a PointLoad or UniformLoad; got {type(ld).__name__}")
    return loads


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
        for name, v in zip(("F", "M") if isinstance(ld, PointLoad) else ("q",), _values(ld)):
            if not callable(v) and complex(v).imag != 0:
                raise ParameterError(
                    f"{where} needs real load amplitudes; loads[{i}].{name} = {v!r} is complex "
                    "(complex amplitudes are phases of harmonic loads: use steady_state)")


def is_time_dependent(loads) -> bool:
    """True if any amplitude is a callable of t."""
    return any(callable(v) for ld in loads for v in _values(ld))


def _values(ld):
    return (ld.F, ld.M) if isinstance(ld, PointLoad) else (ld.q,)


def _constant(loads, where: str):
    if is_time_dependent(loads):
        raise ParameterError(f"{where} needs load amplitudes that are numbers; a callable of t "
                             "belongs to periodic_steady_state or transient_response")


def evaluate_loads(loads, t: float) -> tuple:
    """The loads with every callable amplitude replaced by its value at time ``t``."""
    out = []
    for ld in loads:
        if isinstance(ld, PointLoad):
            F = ld.F(t) if callable(ld.F) else ld.F
            M = ld.M(t) if callable(ld.M) else ld.M
            out.append(PointLoad(ld.at, F, M))
        else:
            out.append(UniformLoad(ld.element, ld.q(t) if callable(ld.q) else ld.q))
    return tuple(out)


def point_jumps(chain, loads) -> np.ndarray:
    """Jump of the state at every point caused by point loads, shape ``(n_points, s)``.

    Transverse ``[0, 0, -M, F]``; 2-state ``[0, F]``.
    """
    loads = check_loads(chain, loads)
    _constant(loads, "this function")
    s = chain.state_size
    vals = [v for ld in loads for v in _values(ld)]
    J = np.zeros((chain.n_points, s), dtype=np.result_type(float, *vals) if vals else float)
    for ld in loads:
        if isinstance(ld, PointLoad):
            J[ld.at, s - 1] += ld.F
            if s == 4:
                J[ld.at, 2] -= ld.M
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
            f[ld.element] += ld.q * chain.elements[ld.element].uniform_load_state(w)
    return f
