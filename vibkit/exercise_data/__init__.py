"""Data behind :mod:`vibkit.exercises`: the given numbers, parts and expected answers.

One module per homework notebook (``exNN_topic.py``) defines ``EXERCISE`` (its id), ``GIVEN``
(the data stated in the notebook) and ``PARTS`` (the checkable answers).  Expected answers are
computed by vibkit on first use, never typed in.
"""

from __future__ import annotations

import importlib

__all__ = ["MODULES", "registry", "given"]

#: Exercise modules, in course order.
MODULES = ("ex01_chain", "ex02_eigen", "ex03_free", "ex04_freight", "ex05_harmonic",
           "ex06_rigid_bar", "ex07_transfer", "ex08_planar")

_REGISTRY: dict = {}
_GIVEN: dict = {}


def _load() -> None:
    if _REGISTRY:
        return
    for name in MODULES:
        mod = importlib.import_module(f".{name}", __name__)
        _GIVEN[mod.EXERCISE] = mod.GIVEN
        for part in mod.PARTS:
            _REGISTRY[part.id] = part


def registry() -> dict:
    """``{part id: Part}`` for every exercise, in course order."""
    _load()
    return _REGISTRY


def given(exercise: str) -> dict:
    """The given data of one exercise (a copy)."""
    _load()
    return dict(_GIVEN[exercise])
