"""Personal numbers: one variant of an exercise's given data per student, and which data a
check uses.

An exercise module may declare ``draw(pick) -> dict``: the given data of one variant, drawn
with ``pick(lo, hi, step)`` (a number of the grid lo, lo + step, ..., hi) and
``pick.choice(options)``, with the keys of its default ``GIVEN``; optionally
``well_posed(g) -> str | None`` rejects a draw (returns the reason) where the problem would
be ill posed or two answers too close (it runs with ``g`` active, so the module's own cached
helpers see it).  A module without ``draw`` has a single version: every student gets
``GIVEN``.

The draw is a pure function of (exercise, student id): :class:`Picker` hashes them with
SHA-256, so the grader recomputes each student's data from the id alone, on any machine and
with any numpy version.

The data a check uses: inside :func:`using` (the grader) the data given there; else the data
a notebook activated with :func:`activate` (``vx.given(ex, student=..., data=...)``); else the
module's default.  Module code reads its data through ``GIVEN``, a :class:`Given` mapping that
looks the active data up on every access, and caches derived results with :func:`cache`
(keyed by the active data), so the same module serves every variant.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import hashlib
import json
import re
import threading
from collections.abc import Mapping
from dataclasses import dataclass

from ..errors import ModelError, ParameterError

__all__ = ["Given", "Picker", "Variant", "cache", "activate", "using", "current", "data_of",
           "draw", "normalise", "check_student_id", "MAX_ATTEMPTS"]

_SALT = "vibkit-exercises/1"
#: draws tried per student before giving up (each rejected by ``well_posed``).
MAX_ATTEMPTS = 50
_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,63}")


def check_student_id(student, *, where: str = "student") -> str:
    """``student`` if it is a usable id (letters, digits, '.', '_', '-'; at most 64)."""
    if not isinstance(student, str) or not _ID.fullmatch(student):
        raise ParameterError(f"{where} must be a student id of letters, digits, '.', '_' or '-' "
                             f"(starting with a letter or digit, at most 64 characters); got {student!r}")
    return student


def normalise(value):
    """Given data in one canonical form: tuples for sequences, floats/ints/bools/strings."""
    if isinstance(value, Mapping):
        return {str(k): normalise(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return tuple(normalise(v) for v in value)
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return normalise(value.tolist())
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    raise ParameterError(f"given data must be numbers, strings, lists or dicts; got "
                         f"{type(value).__name__} {value!r}")


def _round12(value):
    """Floats rounded to 12 significant digits (0.009 stays 0.009 after 9 * 1e-3)."""
    if isinstance(value, dict):
        return {k: _round12(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return tuple(_round12(v) for v in value)
    if isinstance(value, float):
        return float(f"{value:.12g}")
    return value


def _key(data: dict) -> str:
    return json.dumps(data, sort_keys=True, allow_nan=True)


@dataclass(frozen=True)
class Variant:
    """The data one exercise is checked with: whose (``student``, None for the default) and
    whether it is a graded variant (no solutions, no per-entry reports)."""

    exercise: str
    data: dict
    student: str | None = None
    graded: bool = False

    @property
    def key(self) -> str:
        return _key({"exercise": self.exercise, "data": self.data})


_KERNEL: dict[str, Variant] = {}                    # what notebooks activated (per process)
_SCOPE: contextvars.ContextVar = contextvars.ContextVar("vibkit_exercise_scope", default=None)


def activate(variant: Variant) -> None:
    """Make ``variant`` the data of its exercise in this process (a notebook's kernel)."""
    _KERNEL[variant.exercise] = variant


def deactivate(exercise: str) -> None:
    _KERNEL.pop(exercise, None)


@contextlib.contextmanager
def using(variant: Variant):
    """Check with ``variant`` inside the block (this thread/context only; the grader)."""
    scope = dict(_SCOPE.get() or {})
    scope[variant.exercise] = variant
    token = _SCOPE.set(scope)
    try:
        yield variant
    finally:
        _SCOPE.reset(token)


def current(exercise: str) -> Variant | None:
    """The active variant of ``exercise`` (None: the module's default data)."""
    scope = _SCOPE.get()
    if scope and exercise in scope:
        return scope[exercise]
    return _KERNEL.get(exercise)


def kernel_state() -> dict:
    """What the notebooks of this process activated, ``{exercise: Variant}`` (for the grader)."""
    return dict(_KERNEL)


def _fingerprint() -> tuple:
    active = dict(_KERNEL)
    active.update(_SCOPE.get() or {})
    return tuple(sorted(v.key for v in active.values()))


class Given(Mapping):
    """An exercise's given data as its module reads it: the active variant's, else ``default``.

    >>> g = Given("exDOC", {"m": 1.0})
    >>> with using(Variant("exDOC", {"m": 2.0})):
    ...     g["m"]
    2.0
    >>> g["m"], g.default["m"]
    (1.0, 1.0)
    """

    def __init__(self, exercise: str, default: Mapping):
        self.exercise = exercise
        self.default = normalise(default)

    def _data(self) -> dict:
        v = current(self.exercise)
        return v.data if v is not None else self.default

    def __getitem__(self, key):
        return self._data()[key]

    def __iter__(self):
        return iter(self._data())

    def __len__(self) -> int:
        return len(self._data())

    def __repr__(self) -> str:
        return f"Given({self.exercise!r}, {self._data()!r})"


def cache(fn):
    """Like :func:`functools.cache`, but one entry per active data (every variant its own);
    at most 256 entries are kept (grading a course visits many variants)."""
    store: dict = {}
    lock = threading.Lock()

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        key = (_fingerprint(), args, tuple(sorted(kwargs.items())))
        with lock:
            if key in store:
                return store[key]
        value = fn(*args, **kwargs)
        with lock:
            if len(store) >= 256:
                store.clear()
            store[key] = value
        return value

    wrapper.cache_clear = store.clear
    return wrapper


class Picker:
    """Reproducible numbers for one (exercise, student, attempt): SHA-256 of the three and a
    counter, so the same id gives the same data everywhere.

    >>> p = Picker("ex02", "s001", 0)
    >>> v = p(5.0, 20.0, 0.5)
    >>> 5.0 <= v <= 20.0 and (v * 2).is_integer() and v == Picker("ex02", "s001", 0)(5.0, 20.0, 0.5)
    True
    """

    def __init__(self, exercise: str, student: str, attempt: int = 0):
        self._seed = f"{_SALT}|{exercise}|{student}|{attempt}"
        self._count = 0

    def _u64(self) -> int:
        self._count += 1
        h = hashlib.sha256(f"{self._seed}|{self._count}".encode()).digest()
        return int.from_bytes(h[:8], "big")

    def index(self, n: int) -> int:
        """A whole number in 0 .. n - 1 (bias below n / 2^64)."""
        return self._u64() % n

    def __call__(self, lo: float, hi: float, step: float) -> float:
        """A number of the grid lo, lo + step, ..., hi, rounded to 12 significant digits."""
        n = int(round((hi - lo) / step)) + 1
        if n < 1:
            raise ParameterError(f"pick needs lo <= hi; got lo={lo!r}, hi={hi!r}")
        return float(f"{lo + self.index(n) * step:.12g}")

    def choice(self, options):
        """One of ``options`` (a sequence)."""
        options = list(options)
        return options[self.index(len(options))]


def data_of(module) -> dict:
    """The default given data of an exercise module (a plain dict)."""
    g = module.GIVEN
    return dict(g.default) if isinstance(g, Given) else normalise(g)


def mistakes_apart(parts, factor: float = 10.0) -> str | None:
    """A reason if a catalogued mistake (a value) of ``parts`` comes within ``factor`` times
    its part's tolerance of the right answer under the active data (measured as the checker
    measures: the part's own comparison at ``factor`` times its tolerance), else None.  Every
    draw is refused at 10x; a module's ``well_posed`` may ask for more."""
    import dataclasses

    import numpy as np

    for part in parts:
        if part.kind in ("choice", "flags"):
            continue
        wide = dataclasses.replace(part, rtol=factor * part.rtol)
        e = np.asarray(part.expected())
        for wrong, hint in part.mistakes():
            if not callable(wrong) and wide._matches(wrong, e):
                return f"{part.id}: the mistake {hint[:60]!r}... is within {factor:g}x the tolerance"
    return None


def _mistake_near_answer(module) -> str | None:
    """:func:`mistakes_apart` of a module's parts at 10x: the draw would not tell them apart."""
    return mistakes_apart(module.PARTS)


def draw(module, student: str) -> dict:
    """The given data of ``student``'s variant of the exercise in ``module``: the first draw
    that ``well_posed`` accepts and where no catalogued mistake (a value) comes within 10x a
    part's tolerance of the right answer."""
    check_student_id(student)
    default = data_of(module)
    fn = getattr(module, "draw", None)
    if fn is None:
        return default
    if not isinstance(module.GIVEN, Given):
        raise ModelError(f"{module.__name__} declares draw() but its GIVEN is a plain dict: "
                         "wrap it, GIVEN = Given(EXERCISE, {...}), and cache with variants.cache")
    reasons = []
    for attempt in range(MAX_ATTEMPTS):
        data = _round12(normalise(fn(Picker(module.EXERCISE, student, attempt))))
        if set(data) != set(default):
            raise ModelError(f"{module.__name__}.draw() must return the keys {sorted(default)}; "
                             f"got {sorted(data)}")
        check = getattr(module, "well_posed", None)
        with using(Variant(module.EXERCISE, data, student, graded=True)):
            reason = (check(data) if check is not None else None) or _mistake_near_answer(module)
        if not reason:
            return data
        reasons.append(reason)
    raise ModelError(f"{module.__name__}: no well-posed variant for student {student!r} in "
                     f"{MAX_ATTEMPTS} draws (last reason: {reasons[-1]}); widen the ranges of draw()")


def spread(values) -> float:
    """Smallest relative distance between two of ``values``, |a - b| / max(|a|, |b|) (1.0 for
    fewer than two): the draws keep masses, springs and frequencies apart with it."""
    vals = [abs(float(v)) for v in values]
    gaps = [abs(a - b) / max(a, b, 1e-300) for i, a in enumerate(vals) for b in vals[i + 1:]]
    return min(gaps, default=1.0)
