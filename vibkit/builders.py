"""Builders of lumped chains: translational, torsional and free-free (freight cars).

Springs (and dampers) run left to right: one per gap between neighbouring masses, plus one
per *fixed* end.  For ``n`` masses with ``left="fixed", right="free"`` that is ``n``
springs ``k1 .. kn`` where ``k1`` ties mass 1 to the wall, as in the lecture's chain::

    |--k1--[m1]--k2--[m2]--k3--[m3]

Stiffness matrix (fixed-fixed, springs k_1 .. k_{n+1})::

    K_ii = k_i + k_{i+1},   K_{i,i+1} = K_{i+1,i} = -k_{i+1}
"""

from __future__ import annotations

import numpy as np

from ._checks import option, positive_int, positive_vector
from .errors import ParameterError
from .schematic import attach
from .system import System

__all__ = ["chain", "torsional_chain", "freight_cars", "chain_matrix"]

_ENDS = ("fixed", "free")


def _count(n: int, left: str, right: str) -> int:
    return n - 1 + (left == "fixed") + (right == "fixed")


def chain_matrix(values, n: int, *, left: str = "fixed", right: str = "free",
                 name: str = "springs") -> np.ndarray:
    """Tridiagonal matrix of springs (or dampers) ``values`` joining ``n`` masses in a line.

    Parameters
    ----------
    values : sequence of float, length ``n - 1 + (left == "fixed") + (right == "fixed")``
        Spring stiffnesses (or damping coefficients) from left to right, all >= 0.
    n : int
        Number of masses, >= 1.
    left, right : {"fixed", "free"}
        End conditions.
    name : str
        The argument's name in error messages (``"springs"``, ``"dampers"``, ...).

    Examples
    --------
    >>> chain_matrix([1.0, 2.0], 2, left="fixed", right="free")
    array([[ 3., -2.],
           [-2.,  2.]])
    """
    option("left", left, _ENDS)
    option("right", right, _ENDS)
    n = positive_int("n (number of masses)", n)
    k = positive_vector(name, values, allow_zero=True)
    need = _count(n, left, right)
    if k.size != need:
        raise ParameterError(
            f"{name} must have {need} entries for {n} masses with left={left!r}, right={right!r} "
            f"(one per gap, plus one per fixed end); got {k.size}"
        )
    # pad to n + 1 springs: k_full[i] sits left of mass i, k_full[i + 1] right of it
    k_full = np.concatenate([k[:1] if left == "fixed" else [0.0],
                             k[int(left == "fixed"): int(left == "fixed") + n - 1],
                             k[-1:] if right == "fixed" else [0.0]])
    K = np.diag(k_full[:-1] + k_full[1:])
    off = -k_full[1:-1]
    K += np.diag(off, 1) + np.diag(off, -1)
    return K


def _build(masses, springs, dampers, left, right, prefix, mass_name, spring_name):
    m = positive_vector(mass_name, masses)
    if m.size == 0:
        raise ParameterError(f"{mass_name} must have at least one entry (one per mass); got none")
    n = m.size
    K = chain_matrix(springs, n, left=left, right=right, name=spring_name)
    C = None if dampers is None else chain_matrix(dampers, n, left=left, right=right, name="dampers")
    system = System(np.diag(m), K, C, dofs=[f"{prefix}{i + 1}" for i in range(n)])
    # what the chain is made of, for vibkit.drawing (values checked by chain_matrix above)
    return attach(system, "torsional" if prefix == "theta" else "translational", m, springs, dampers, left, right)


def chain(masses, springs, dampers=None, *, left: str = "fixed", right: str = "free") -> System:
    """A translational spring-mass(-damper) chain.

    Parameters
    ----------
    masses : sequence of float
        Masses m_1 .. m_n [kg], all > 0.
    springs : sequence of float
        Stiffnesses [N/m], left to right: one per gap plus one per fixed end.
    dampers : sequence of float, optional
        Damping coefficients [N s/m], same layout as ``springs``.
    left, right : {"fixed", "free"}
        End conditions (default fixed-free, the lecture's 3-DOF example).

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])
    >>> s.K
    array([[ 2., -1.,  0.],
           [-1.,  2., -1.],
           [ 0., -1.,  1.]])
    """
    return _build(masses, springs, dampers, left, right, "x", "masses", "springs")


def torsional_chain(inertias, stiffnesses, dampers=None, *, left: str = "free",
                    right: str = "free") -> System:
    """A torsional chain of disks J_i [kg m^2] on shaft segments k_t [N m/rad].

    Same layout rules as :func:`chain`; the default is free-free (a rotor with a rigid-body
    rotation, like the compressor-turbine-generator set).  DOFs are named ``theta1 ...``.

    Examples
    --------
    >>> import vibkit as vk
    >>> vk.torsional_chain([1.0, 2.0], [3.0]).K
    array([[ 3., -3.],
           [-3.,  3.]])
    """
    return _build(inertias, stiffnesses, dampers, left, right, "theta", "inertias", "stiffnesses")


def freight_cars(masses, springs, dampers=None) -> System:
    """Cars coupled by springs, free at both ends (``len(springs) == len(masses) - 1``).

    The stiffness matrix is singular: the train has a rigid-body mode with omega = 0.

    Examples
    --------
    >>> import vibkit as vk
    >>> vk.freight_cars([1.0, 1.0, 1.0], [1.0, 1.0]).K
    array([[ 1., -1.,  0.],
           [-1.,  2., -1.],
           [ 0., -1.,  1.]])
    """
    return _build(masses, springs, dampers, "free", "free", "x", "masses", "springs")
