"""Small argument checks shared by every module (internal).

Each check either returns a clean value or raises a :mod:`vibkit.errors` exception whose
message names the argument.  Nothing here repairs input.

Real and complex values: a check asked for real values (the default ``dtype=float``) refuses
a complex number with a non-zero imaginary part (:class:`~vibkit.errors.ParameterError`
naming the first such entry) instead of dropping the imaginary part, which is what
``np.array(z, dtype=float)`` does (with only a ``ComplexWarning``).  A complex number whose
imaginary part is exactly zero is a real number and is accepted: nothing is lost.  Arguments
where complex values make sense (phasor amplitudes) ask for ``dtype=complex``.
"""

from __future__ import annotations

from collections.abc import Iterable
from numbers import Real

import numpy as np

from .errors import NotFiniteError, OptionError, ParameterError, ShapeError, TimeGridError


def option(name: str, value, choices: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``choices``; raise :class:`OptionError` otherwise."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        raise OptionError(f"{name} must be one of {listed}; got {value!r}")
    return value


def _where(arr: np.ndarray, bad: np.ndarray) -> tuple[str, tuple]:
    """Index text ``[i, j]`` (empty for a 0-d array) of the first True entry of ``bad``."""
    idx = tuple(int(i) for i in np.argwhere(bad)[0]) if arr.ndim else ()
    return (f"[{', '.join(str(i) for i in idx)}]" if arr.ndim else ""), idx


def entry(name: str, arr: np.ndarray, bad: np.ndarray) -> str:
    """``name[i, j]=value`` for the first True entry of ``bad``, or ``name=value`` when
    ``arr`` is 0-d (a scalar reads as itself, with no empty index)."""
    arr = np.asarray(arr)
    bad = np.broadcast_to(bad, arr.shape)
    where, idx = _where(arr, bad)
    return f"{name}{where}={arr[idx].item()!r}"


def _not_numbers(name: str, value) -> ShapeError:
    return ShapeError(f"{name} must be an array of numbers; got {value!r}")


def finite_array(name: str, value, *, ndim: int | None = None, dtype=float) -> np.ndarray:
    """Copy ``value`` to a float (or complex) array, check its dimension and finiteness.

    With a real ``dtype`` a non-zero imaginary part is refused (see the module docstring).
    """
    raw = value if isinstance(value, np.ndarray) else None
    if raw is None:
        try:
            raw = np.asarray(value)
        except (TypeError, ValueError) as exc:  # ragged nesting
            raise _not_numbers(name, value) from exc
    if raw.dtype.kind in "USb" or (raw.dtype.kind == "O" and any(
            v is None or isinstance(v, (str, bytes, bool, np.bool_)) for v in raw.ravel())):
        raise ShapeError(f"{name} must be an array of numbers (not text, booleans or None); "
                         f"got {value!r}")
    real = np.dtype(dtype).kind != "c"
    try:
        # decide on the complex form first, so that no imaginary part is dropped silently
        arr = np.array(raw, dtype=complex if real and raw.dtype.kind in "cO" else dtype)
    except OverflowError as exc:  # a Python int beyond the float range
        raise NotFiniteError(f"{name} must be finite; an entry is beyond the float range "
                             f"(|x| > {np.finfo(float).max:.3g})") from exc
    except (TypeError, ValueError) as exc:
        raise _not_numbers(name, value) from exc
    if ndim is not None and arr.ndim != ndim:
        raise ShapeError(f"{name} must be {ndim}-dimensional; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise NotFiniteError(f"{name} must be finite; {entry(name, arr, ~np.isfinite(arr))}")
    if real and arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise ParameterError(f"{name} must be real; {entry(name, arr, arr.imag != 0)}")
        arr = np.array(arr.real, dtype=dtype)
    return arr


def scalar(name: str, value, *, positive: bool = False, nonnegative: bool = False) -> float:
    """Check a finite real scalar, optionally > 0 or >= 0.

    A 0-d array counts as its value; a complex number is refused unless its imaginary part
    is exactly zero (see the module docstring).
    """
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (complex, np.complexfloating)):
        z = complex(value)
        if not (np.isfinite(z.real) and np.isfinite(z.imag)):
            raise NotFiniteError(f"{name} must be finite; got {value!r}")
        if z.imag != 0:
            raise ParameterError(f"{name} must be real; got {value!r}")
        value = z.real
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ParameterError(f"{name} must be a real number; got {value!r}")
    try:
        v = float(value)
    except OverflowError:  # a Python int beyond the float range
        raise NotFiniteError(f"{name} must be finite; got an integer beyond the float range "
                             f"(|x| > {np.finfo(float).max:.3g})") from None
    if not np.isfinite(v):
        raise NotFiniteError(f"{name} must be finite; got {v!r}")
    if positive and not v > 0:
        raise ParameterError(f"{name} must be > 0; got {v!r}")
    if nonnegative and not v >= 0:
        raise ParameterError(f"{name} must be >= 0; got {v!r}")
    return v


def positive_vector(name: str, value, *, allow_zero: bool = False) -> np.ndarray:
    """A finite 1-D array whose entries are all > 0 (or >= 0 with ``allow_zero``)."""
    arr = finite_array(name, value, ndim=None)
    arr = np.atleast_1d(arr)
    if arr.ndim != 1:
        raise ShapeError(f"{name} must be a 1-D sequence; got shape {arr.shape}")
    bad = np.flatnonzero(arr < 0) if allow_zero else np.flatnonzero(arr <= 0)
    if bad.size:
        i = int(bad[0])
        rel = ">= 0" if allow_zero else "> 0"
        raise ParameterError(f"every entry of {name} must be {rel}; {name}[{i}]={float(arr[i])!r}")
    return arr


def time_grid(name: str, t) -> np.ndarray:
    """A finite, 1-D, strictly increasing time array with at least one sample."""
    arr = finite_array(name, t)
    if arr.ndim != 1 or arr.size < 1:
        raise TimeGridError(f"{name} must be a non-empty 1-D array of times; got shape {arr.shape}")
    steps = np.diff(arr)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        raise TimeGridError(
            f"{name} must be strictly increasing; {name}[{i}]={float(arr[i])!r} but "
            f"{name}[{i + 1}]={float(arr[i + 1])!r}"
        )
    return arr


def vector_of_length(name: str, value, n: int, *, dtype=float) -> np.ndarray:
    """A finite vector of exactly ``n`` entries (the system's number of DOFs)."""
    arr = finite_array(name, value, dtype=dtype)
    if arr.shape != (n,):
        raise ShapeError(f"{name} must have shape ({n},); got shape {arr.shape}")
    return arr


def positive_int(name: str, value, *, maximum: int | None = None) -> int:
    """An int >= 1 (and <= maximum if given)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ParameterError(f"{name} must be a positive integer; got {value!r}")
    v = int(value)
    if v < 1:
        raise ParameterError(f"{name} must be >= 1; got {v}")
    if maximum is not None and v > maximum:
        raise ParameterError(f"{name} must be <= {maximum}; got {v}")
    return v


def readonly(arr: np.ndarray) -> np.ndarray:
    """Mark an array read-only (results and System matrices are immutable)."""
    arr.setflags(write=False)
    return arr
