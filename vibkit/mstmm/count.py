r"""The Wittrick-Williams count of the natural frequencies of a chain.

:func:`count_below` returns the *exact* number of natural frequencies strictly below a trial
``omega`` (rigid-body modes at 0 included for ``omega > 0``):

.. math::  J(\omega) = J_0(\omega) + s\{\mathbf K(\omega)\}

``K(omega)`` is the assembled exact dynamic stiffness of the chain
(:class:`~vibkit.mstmm.dynamic_stiffness.DynamicStiffness`: the end forces of every member as
exact functions of its end displacements, with no discretisation error) and ``s{K}`` the
number of its negative eigenvalues, counted as the negative pivots of a banded ``L D L^T``
factorisation (Sylvester's law of inertia, :mod:`vibkit.mstmm.inertia`).  ``J_0`` adds, for
every member piece, the natural frequencies it has below ``omega`` when all its end
displacements are clamped (:func:`~vibkit.mstmm.members.piece_clamped_count`, per field):

* Euler-Bernoulli bending, ``lambda = beta l``, ``i = floor(lambda / pi)``:
  ``J_m = i - [1 - (-1)^i sgn(1 - cosh lambda cos lambda)] / 2``;
* axial or torsional wave, ``kappa l``: the number of ``n pi`` strictly below ``kappa l``;

a planar member has both (its axial and bending fields are uncoupled in member axes).

Why the count is exact (Wittrick and Williams 1971): the eigenvalues of ``K(omega)``
decrease monotonically with ``omega`` (``dK/domega`` is minus twice the kinetic-energy
matrix of the exact member modes), so one of them crosses zero from above exactly at each
natural frequency that involves the nodes, and ``J_0`` supplies the frequencies whose modes
vanish at every node; a member pole makes ``s`` drop by one exactly when ``J_0`` rises by one.
Because only *signs* of pivots are used, the result is an integer that needs no tolerance:
rounding can only move a count jump by the rounding error of the frequency itself.  The
count is exact for any piece length: ``J_0`` accounts for member poles.

Rigid-body modes are decided by structure (:mod:`vibkit.mstmm.rigid`), never by a small
number: the free motions of the chain are deflated exactly from ``K(omega)``, so the count is
``n_rigid`` at ``omega -> 0+`` without any threshold.  That is checked once per chain
(:meth:`~vibkit.mstmm.dynamic_stiffness.DynamicStiffness.check_rest`): every other pivot of
``K(0)`` must be positive above its rounding level, else a :class:`~vibkit.errors.ModelError`
says the stiffnesses span more than double precision resolves.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> beam = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])        # cantilever, omega_1 = 3.516
>>> count_below(beam, [3.5, 3.6, 22.0, 22.1])
array([0, 1, 1, 2])
>>> frame = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=100.0, angle=np.pi / 2)], kind="planar")
>>> count_below(frame, [3.5, 3.6, 15.6, 15.8])     # + the axial mode (pi / 2) sqrt(EA / rhoA) = 15.71
array([0, 1, 1, 2])
"""

from __future__ import annotations

from .base import frequencies
from .chain import check_chain
from .dynamic_stiffness import chain_stiffness

__all__ = ["count_below"]


def count_below(chain, omega):
    """Exact number of natural frequencies strictly below ``omega`` (Wittrick-Williams).

    Parameters
    ----------
    chain : Chain
        An MSTMM chain of any kind (any boundaries; damping is ignored: undamped natural
        frequencies).
    omega : float or array_like
        Trial angular frequencies [rad/s], >= 0.

    Returns
    -------
    int or ndarray of int
        ``J(omega)``, same shape as ``omega``.  Rigid-body modes (at 0) are counted for every
        ``omega > 0``; ``count_below(chain, 0) == 0``.

    Raises
    ------
    ParameterError
        If ``omega`` is negative, complex or not finite, or so large that the dynamic
        stiffness overflows or a member's ``beta l`` exceeds ``MAX_PIECE_LAMBDA``.
    ModelError
        If ``chain`` is not a :class:`~vibkit.mstmm.Chain`, has a rigid motion without inertia
        (frequencies undefined), or stiffnesses whose ratio double precision cannot resolve
        (:meth:`~vibkit.mstmm.dynamic_stiffness.DynamicStiffness.check_rest`).

    Notes
    -----
    ``J = J_0 + s{K(omega)}`` with ``s`` the number of negative pivots of the exact dynamic
    stiffness (module docstring).  The count is exact (an integer computed from signs): it is
    what :func:`vibkit.mstmm.modes` uses to guarantee that no mode is missed or invented.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])   # omega = 2 exactly
    >>> int(count_below(c, 2.0)), int(count_below(c, 2.0 + 1e-12))
    (0, 1)
    """
    chain = check_chain(chain)
    w = frequencies(omega)
    out = chain_stiffness(chain).count(w)
    return int(out) if out.ndim == 0 else out

