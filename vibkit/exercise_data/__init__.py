"""Data behind :mod:`vibkit.exercises`: the given numbers, parts and expected answers.

One module per homework notebook, ``exNN_topic.py`` in this package, found automatically (no
list to keep): it defines ``EXERCISE`` (its id, ``"exNN"``), ``GIVEN`` (the data stated in the
notebook) and ``PARTS`` (the checkable answers); optionally ``draw`` and ``well_posed`` for
personal numbers (:mod:`.variants`).  Expected answers are computed by vibkit on first use,
never typed in.
"""

from __future__ import annotations

import importlib
import pkgutil
import re
import sys

from ..errors import ModelError, OptionError

__all__ = ["MODULES", "registry", "given", "module", "exercises"]

_NAME = re.compile(r"ex(\d\d)[a-z]?_\w+")


def _discover() -> tuple[str, ...]:
    names = [m.name for m in pkgutil.iter_modules(__path__) if _NAME.fullmatch(m.name)]
    return tuple(sorted(names))


#: Exercise modules, in course order (every ``exNN_*.py`` of this package, sorted by name).
MODULES = _discover()

_REGISTRY: dict = {}
_GIVEN: dict = {}
_MODULE: dict = {}


def _load() -> None:
    if _REGISTRY:
        return
    from .variants import data_of

    registry, given, modules = {}, {}, {}
    for name in MODULES:
        mod = importlib.import_module(f".{name}", __name__)
        ex = getattr(mod, "EXERCISE", None)
        if ex != name.split("_")[0]:
            raise ModelError(f"{mod.__name__}: EXERCISE must be {name.split('_')[0]!r} (the start of "
                             f"the module name); got {ex!r}")
        modules[ex] = mod
        given[ex] = data_of(mod)
        for part in mod.PARTS:
            if not part.id.startswith(ex + ".") or part.id in registry:
                raise ModelError(f"{mod.__name__}: part id {part.id!r} must start with {ex + '.'!r} "
                                 "and be unique")
            registry[part.id] = part
    _MODULE.update(modules)
    _GIVEN.update(given)
    _REGISTRY.update(registry)


def _from_outside() -> bool:
    """True if the caller of the public function is not vibkit itself (a student's cell)."""
    frame = sys._getframe(2)
    while frame is not None and frame.f_globals.get("__name__") == __name__ + ".probe":
        frame = frame.f_back        # the grader's call recorder (probe.py) is not the caller
    return frame is not None and not str(frame.f_globals.get("__name__", "")).startswith("vibkit")


def registry() -> dict:
    """``{part id: Part}`` for every exercise, in course order.

    Refused in a notebook that runs a graded variant (the parts know the expected answers);
    the grader flags the attempt.
    """
    _load()
    from .variants import kernel_state

    if _from_outside():
        graded = sorted(ex for ex, v in kernel_state().items() if v.graded)
        if graded:
            raise OptionError(f"the expected answers are not available while a graded variant "
                              f"({', '.join(graded)}) is active; use vx.check(...)")
    return _REGISTRY


def exercises() -> tuple[str, ...]:
    """The exercise ids, in course order."""
    _load()
    return tuple(_MODULE)


def module(exercise: str):
    """The data module of one exercise."""
    _load()
    if exercise not in _MODULE:
        raise OptionError(f"exercise must be one of {', '.join(map(repr, _MODULE))}; got {exercise!r}")
    return _MODULE[exercise]


def given(exercise: str) -> dict:
    """The default given data of one exercise (a copy)."""
    _load()
    return dict(_GIVEN[exercise])
