r"""The chain kinds of MSTMM: state vectors, boundaries and rigid motions, written once.

A *kind* fixes what the state vector at a connection point holds.  Its first ``nc``
components are displacements, the other ``nc`` the forces conjugate to them (the force
that does work on each displacement); every algorithm reads these facts from here.

============  =====================================  ==========================  =========
kind          state ``z``                            boundaries                  rigid
============  =====================================  ==========================  =========
transverse    ``[Y, Theta, M, Q]``                   clamped pinned free sliding ``a, b``
longitudinal  ``[X, Qx]``                            clamped free                ``a``
torsional     ``[Theta_x, Mx]``                      clamped free                ``a``
planar        ``[X, Y, Theta, M, Qx, Qy]``           clamped pinned free         ``ax, ay, c``
============  =====================================  ==========================  =========

Sign conventions (the same rule in every kind): a force component (``Q``, ``Qx``, ``Qy``,
``Mx``) is the force the upstream (left) part of the chain exerts on the downstream part,
along +y, +x (or about +x); the bending moment ``M`` is *minus* the counter-clockwise moment
the upstream part exerts on the downstream part, so ``M = EI Theta'`` along a member.
In the planar kind all components are in global axes (``X, Y`` displacements along x and
y, ``Theta`` counter-clockwise); a planar chain along x whose axial motion is suppressed is
the transverse chain (``Y, Theta, M, Qy`` are ``Y, Theta, M, Q``), and its axial part the
longitudinal chain (``X, Qx``).

Rigid motions (:mod:`vibkit.mstmm.rigid`) are written in coordinates about a reference point
``(x_ref, y_ref)``: transverse ``Y = a + b (x - x_ref)``, ``Theta = b``; longitudinal
``X = a``; torsional ``Theta_x = a``; planar ``X = ax - c (y - y_ref)``,
``Y = ay + c (x - x_ref)``, ``Theta = c``.

Examples
--------
>>> from vibkit.mstmm.kinds import KIND
>>> p = KIND["planar"]
>>> p.state_names, p.nc, p.boundaries["pinned"]
(('X', 'Y', 'Theta', 'M', 'Qx', 'Qy'), 3, (0, 1, 3))
>>> [p.state_names[p.conjugate[i]] for i in range(p.nc)]
['Qx', 'Qy', 'M']
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

__all__ = ["Kind", "KIND", "NamedStates", "KINDS", "STATE_NAMES", "STATE_SIZE", "BOUNDARIES", "ZERO_COMPONENTS"]


@dataclass(frozen=True)
class Kind:
    """What a chain kind's state vector holds (module docstring).

    Attributes
    ----------
    name : str
    state_names : tuple of str
        Names of the ``s = 2 nc`` state components: ``nc`` displacements, then forces.
    conjugate : tuple of int
        ``conjugate[i]``: the state index of the force conjugate to displacement ``i``.
    boundaries : dict
        Boundary name -> state components that vanish there (``s/2`` of them).
    sign : tuple of int
        ``+1`` where the conjugate force is a force (``Q``-type: the force upstream exerts on
        downstream), ``-1`` where it is the bending moment ``M`` (minus that moment).  With
        it every point rule has one form: a generalised force ``F`` applied at a point
        (external load, ``+m omega^2 d`` of inertia, ``-k d`` of a ground spring) makes the
        conjugate component jump by ``sign * F``; a spring in the chain gives
        ``d_O = d_I - sign * f / k``.
    n_rigid_coordinates : int
        Coordinates of a rigid motion of the whole chain.
    planar : bool
        Points have two coordinates ``(x, y)``; otherwise they lie on one axis.
    """

    name: str
    state_names: tuple
    conjugate: tuple
    boundaries: dict
    sign: tuple
    n_rigid_coordinates: int
    planar: bool = False

    @property
    def s(self) -> int:
        """Length of the state vector."""
        return len(self.state_names)

    @property
    def nc(self) -> int:
        """Number of displacement components (= number of force components)."""
        return len(self.state_names) // 2

    @property
    def translations(self) -> tuple:
        """Displacement components conjugate to a force (``sign`` +1): ``Y`` / ``X, Y``
        (transverse / planar), the only displacement of the 1-D kinds; the others (``Theta``
        of the bending kinds) are rotations, conjugate to ``M``."""
        return tuple(i for i in range(self.nc) if self.sign[i] > 0)

    @property
    def displacement_names(self) -> tuple:
        return self.state_names[:self.nc]

    def fixed(self, boundary: str) -> tuple:
        """Displacement components fixed by ``boundary``."""
        return tuple(i for i in self.boundaries[boundary] if i < self.nc)

    def rigid_rows(self, dx, dy=0) -> tuple:
        """Displacement components of a rigid motion at ``(dx, dy)`` from the reference point,
        as rows (one per displacement component) of exact coefficients on the rigid
        coordinates: ``d = rows @ coordinates``."""
        one, zero = Fraction(1), Fraction(0)
        dx, dy = Fraction(dx), Fraction(dy)
        if self.name == "transverse":
            return ((one, dx), (zero, one))
        if self.name == "planar":
            return ((one, zero, -dy), (zero, one, dx), (zero, zero, one))
        return ((one,),)


KIND = {
    "transverse": Kind("transverse", ("Y", "Theta", "M", "Q"), (3, 2),
                       {"clamped": (0, 1), "pinned": (0, 2), "free": (2, 3), "sliding": (1, 3)}, (1, -1), 2),
    "longitudinal": Kind("longitudinal", ("X", "Qx"), (1,), {"clamped": (0,), "free": (1,)}, (1,), 1),
    "torsional": Kind("torsional", ("Theta_x", "Mx"), (1,), {"clamped": (0,), "free": (1,)}, (1,), 1),
    "planar": Kind("planar", ("X", "Y", "Theta", "M", "Qx", "Qy"), (4, 5, 3),
                   {"clamped": (0, 1, 2), "pinned": (0, 1, 3), "free": (3, 4, 5)}, (1, 1, -1), 3,
                   planar=True),
}
KINDS = tuple(KIND)
STATE_NAMES = {k: v.state_names for k, v in KIND.items()}
STATE_SIZE = {k: v.s for k, v in KIND.items()}
#: Boundary names allowed for each chain kind.
BOUNDARIES = {k: tuple(v.boundaries) for k, v in KIND.items()}
#: State components that vanish at each boundary.
ZERO_COMPONENTS = {k: dict(v.boundaries) for k, v in KIND.items()}


class NamedStates:
    """Mixin of results with ``chain`` and ``states`` (components along axis 1): each state
    component by its name, e.g. ``r.X``, ``r.Theta``, ``r.Qy`` (``r.states[:, i]``)."""

    def __getattr__(self, name):
        names = object.__getattribute__(self, "chain").state_names
        if name in names:
            return self.states[:, names.index(name)]
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}; state components "
                             f"are {names}")
