"""What a lumped chain built by :mod:`vibkit.builders` is made of, kept for drawing it.

A :class:`~vibkit.System` holds matrices only.  The builders (:func:`vibkit.chain`,
:func:`vibkit.torsional_chain`, :func:`vibkit.freight_cars` and the models built on them)
attach a :class:`Schematic` to the System they return: the masses, the springs and dampers
in the builders' left-to-right layout and the end conditions, so that
:func:`vibkit.drawing.draw` can draw the chain::

    |--k1--[m1]--k2--[m2]--k3--[m3]

The schematic lives beside the System (a weak reference, nothing is added to the System
itself): a System made from matrices, or a new System derived from a built one
(``with_damping``), has none.

Examples
--------
>>> import vibkit as vk
>>> from vibkit.schematic import schematic_of
>>> s = schematic_of(vk.chain([1.0, 2.0], [3.0, 4.0]))
>>> s.kind, s.n, s.left, s.right, s.links()
('translational', 2, 'fixed', 'free', ((None, 0), (0, 1)))
>>> schematic_of(vk.System([[1.0]], [[1.0]])) is None
True
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from .errors import ModelError

__all__ = ["Schematic", "attach", "schematic_of"]

_KINDS = ("translational", "torsional")
_BY_SYSTEM: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class Schematic:
    """The structure of a lumped chain (values already checked by the builder).

    Attributes
    ----------
    kind : {"translational", "torsional"}
        Masses on springs (DOFs ``x1 ..``) or disks on shaft segments (``theta1 ..``).
    masses : tuple of float
        Masses [kg] or polar moments of inertia [kg m^2], left to right.
    springs : tuple of float
        Stiffnesses left to right, one per gap plus one per fixed end (the builders' layout).
    dampers : tuple of float or None
        Damping coefficients in the same layout, or None (undamped).
    left, right : {"fixed", "free"}
        End conditions.
    """

    kind: str
    masses: tuple
    springs: tuple
    dampers: tuple | None
    left: str
    right: str

    @property
    def n(self) -> int:
        """Number of masses (DOFs)."""
        return len(self.masses)

    def links(self) -> tuple:
        """``(i, j)`` per spring (and damper) in layout order: the masses it joins, None for a wall."""
        n, first = self.n, self.left == "fixed"
        pairs = [(None, 0)] if first else []
        pairs += [(i, i + 1) for i in range(n - 1)]
        if self.right == "fixed":
            pairs.append((n - 1, None))
        return tuple(pairs)


def attach(system, kind: str, masses, springs, dampers, left: str, right: str):
    """Record the schematic of ``system`` (a builder's checked values) and return ``system``."""
    if kind not in _KINDS:
        raise ModelError(f"schematic kind must be one of {_KINDS}; got {kind!r}")
    as_tuple = (lambda v: tuple(float(x) for x in np.ravel(np.asarray(v, float))))
    sch = Schematic(kind, as_tuple(masses), as_tuple(springs),
                    None if dampers is None else as_tuple(dampers), left, right)
    if sch.n != system.n or len(sch.springs) != len(sch.links()):
        raise ModelError(f"schematic of {sch.n} masses and {len(sch.springs)} springs does not fit "
                         f"a System of {system.n} DOFs")
    _BY_SYSTEM[system] = sch
    return system


def schematic_of(system) -> Schematic | None:
    """The :class:`Schematic` a builder attached to ``system``, or None."""
    try:
        return _BY_SYSTEM.get(system)
    except TypeError:                 # not weak-referenceable: certainly not a built System
        return None
