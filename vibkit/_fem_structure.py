"""What a finite-element model of a chain knows from its structure (internal, for
:mod:`vibkit.fem`): its rigid-body motions, and the :class:`FESystem` that carries them.

The condition number of a Hermite beam mesh grows like ``n_elements^4``; on a fine mesh the
strain energy of the first elastic motion falls to the rounding level of K's entries, where
no test on K alone can tell it from a rigid motion.  The chain's boundaries, supports and
ground springs can (:func:`vibkit.mstmm.rigid.rigid_motions`, exact rational arithmetic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import readonly
from .system import System

__all__ = ["FESystem", "rigid_motion_columns"]


@dataclass(frozen=True, eq=False, repr=False)
class FESystem(System):
    """A :class:`vibkit.System` of a finite-element model that knows its rigid-body motions.

    ``rigid_motions`` (shape ``(n, k)``, ``k = 0`` when restrained) are the chain's rigid
    motions (:func:`vibkit.mstmm.rigid.rigid_motions`: boundaries, supports and ground springs
    in exact rational arithmetic) at the DOFs.  :func:`vibkit.modes` and
    :func:`vibkit.flexibility_matrix` take them instead of deciding on K numerically: the
    condition number of a beam mesh grows like ``n_elements^4``, and on a fine mesh the
    strain energy of the first elastic motion falls to the rounding level of K's entries,
    where no test on K alone can tell it from a rigid motion.  The structure can.
    """

    rigid_motions: np.ndarray | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        N = np.asarray(self.rigid_motions if self.rigid_motions is not None else (), float)
        N = N.reshape(self.n, -1) if N.size else np.zeros((self.n, 0))
        object.__setattr__(self, "rigid_motions", readonly(N))

    def with_damping(self, C) -> "FESystem":
        """A new FESystem with the same M, K, dofs, rigid motions and damping matrix ``C``."""
        return FESystem(self.M, self.K, C, dofs=self.dofs, rigid_motions=self.rigid_motions)

    def undamped(self) -> "FESystem":
        """A new FESystem with C = 0."""
        return self.with_damping(None)


def rigid_motion_columns(chain, full_names: list, x_all: list, d: int, names: list):
    """The chain's rigid motions at the reduced DOFs ``names`` (columns), or None.

    ``full_names``, ``x_all``: name and node position of every full DOF (``d`` displacement
    components per node, consecutive), as :func:`vibkit.fem.from_chain` numbers them.

    Each rigid motion is exact (:func:`vibkit.mstmm.rigid.rigid_motions`); a displacement
    component is linear in the position, ``c0 + cx dx + cy dy`` from the reference point, with
    exact coefficients, evaluated at every node position.  A reduced DOF is a full DOF (the
    masters of the constraints and condensation keep their own value), so its row is the
    motion at that DOF.  None when the chain has a rigid motion without inertia: the DOFs
    that move in it carry neither mass nor stiffness and are left out of the model.
    """
    from fractions import Fraction

    from .errors import ModelError
    from .mstmm.kinds import KIND
    from .mstmm.rigid import rigid_motions

    try:
        rm = rigid_motions(chain)
    except ModelError:
        return None
    full = {nm: i for i, nm in enumerate(full_names)}
    rows = np.array([full[nm] for nm in names], int)
    comp = rows % d
    xy = np.array(x_all, float).reshape(len(full_names), -1)[rows]
    ref = [float(r) for r in rm.ref]
    kind = KIND[chain.kind]
    N = np.zeros((len(names), rm.n_rigid))
    for k, vec in enumerate(rm.rigid):
        at = [kind.rigid_rows(dx, dy) for dx, dy in ((0, 0), (1, 0), (0, 1))]
        coef = [[float(sum((Fraction(r) * v for r, v in zip(rws[c], vec)), Fraction(0)))
                 for c in range(d)] for rws in at]
        c0, cx, cy = (np.array(cf) for cf in coef)
        N[:, k] = c0[comp] + (cx - c0)[comp] * (xy[:, 0] - ref[0])
        if xy.shape[1] > 1:
            N[:, k] += (cy - c0)[comp] * (xy[:, 1] - ref[1])
    return N
