r"""Rigid-body motions of an MSTMM chain, decided by structure in exact rational arithmetic.

Every stiffness in a chain is positive (see :class:`~vibkit.mstmm.elements.Element`), so a
motion stores no strain energy exactly when nothing deforms: the whole chain moves rigidly,

* transverse: ``Y(x) = a + b (x - x_ref)``, ``Theta = b`` (beams do not bend, rigid bodies
  move as one, springs of zero length are not stretched or turned);
* longitudinal ``X = a``; torsional ``Theta_x = a``.

Each boundary, :class:`~vibkit.mstmm.Support` and :class:`~vibkit.mstmm.GroundSpring`
(``k > 0``) imposes linear conditions on ``(a, b)`` at its position (clamped: ``Y = Theta
= 0``; pinned and supports: ``Y = 0``; sliding ``Theta = 0``; a ground spring must not be
stretched).  The rigid-body modes are the solutions of this small system -- its null space,
computed exactly with :class:`fractions.Fraction` (every float is an exact rational, so no
tolerance enters) -- and each must carry inertia: a rigid motion with neither stiffness nor
inertia (a transverse chain of point masses without rotary inertia, free to turn) makes
``det(K - omega^2 M)`` vanish identically and is refused with a :class:`ModelError`.

The same analysis without the ground springs gives the *free* motions (boundaries and
supports only): :class:`~vibkit.mstmm.dynamic_stiffness.DynamicStiffness` deflates them
exactly from the dynamic stiffness, so rigid-body modes and modes carried by soft ground
springs are counted without rounding.

Examples
--------
>>> from vibkit import mstmm as tm
>>> beam = lambda: tm.Beam(EI=1.0, rhoA=1.0, L=1.0)
>>> rigid_motions(tm.Chain([beam()], left="free", right="free")).n_rigid
2
>>> rigid_motions(tm.Chain([beam()], left="pinned", right="free")).n_rigid
1
>>> g = rigid_motions(tm.Chain([tm.GroundSpring(k=1e-14), beam()], left="free", right="free"))
>>> g.n_free, g.n_rigid           # the soft spring removes one rigid mode, whatever its k
(2, 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..errors import ModelError
from .kinds import KIND

__all__ = ["RigidMotions", "rigid_motions", "exact_rank", "null_space"]

_ZERO = Fraction(0)


def exact_rank(rows) -> int:
    """Rank of sparse rational rows (dicts ``column -> Fraction``), by exact elimination."""
    pivots: dict = {}
    rank = 0
    for row in rows:
        row = {c: v for c, v in row.items() if v != 0}
        while row:
            c = min(row)
            p = pivots.get(c)
            if p is None:
                inv = 1 / row[c]
                pivots[c] = {k: v * inv for k, v in row.items()}
                rank += 1
                break
            f = row[c]
            for k, v in p.items():
                nv = row.get(k, _ZERO) - f * v
                if nv:
                    row[k] = nv
                else:
                    row.pop(k, None)
    return rank


def null_space(rows, n: int) -> list:
    """Exact basis of ``{v : row . v = 0 for every row}`` (rows and vectors of ``n`` Fractions).

    Reduced row echelon form; the basis vectors have a 1 at their free column and 0 at the
    other free columns, so the basis is unique (a function of the row space only).
    """
    A = [list(r) for r in rows]
    piv_cols = []
    i = 0
    for c in range(n):
        k = next((j for j in range(i, len(A)) if A[j][c] != 0), None)
        if k is None:
            continue
        A[i], A[k] = A[k], A[i]
        inv = 1 / A[i][c]
        A[i] = [v * inv for v in A[i]]
        for j in range(len(A)):
            if j != i and A[j][c] != 0:
                f = A[j][c]
                A[j] = [a - f * b for a, b in zip(A[j], A[i])]
        piv_cols.append(c)
        i += 1
    basis = []
    for fc in (c for c in range(n) if c not in piv_cols):
        v = [_ZERO] * n
        v[fc] = Fraction(1)
        for r, pc in enumerate(piv_cols):
            v[pc] = -A[r][fc]
        basis.append(tuple(v))
    return basis


def _point_row(kind, rel, coeffs) -> tuple:
    """Row on the rigid coordinates of ``coeffs . (displacement components)`` at ``rel``
    (exact ``(dx, dy)`` from the reference point)."""
    rows = KIND[kind].rigid_rows(rel[0], rel[1])
    c = [Fraction(v) for v in coeffs]
    return tuple(sum((c[i] * rows[i][k] for i in range(len(c))), _ZERO) for k in range(len(rows[0])))


@dataclass(frozen=True)
class RigidMotions:
    """The rigid motions of a chain (:func:`rigid_motions`).

    Attributes
    ----------
    kind : str
    ref : (Fraction, Fraction)
        Reference point [m] of the rotation coordinate (the middle of the chain's points).
    free : tuple of coordinate vectors
        Basis of the motions allowed by the boundaries and supports, ordered ``soft``
        (stretching some ground spring) first, then ``rigid``.
    n_free, n_rigid : int
        Dimensions; ``free[n_free - n_rigid:]`` are the rigid-body modes (no ground spring
        stretched), each carrying inertia.
    """

    kind: str
    ref: tuple
    free: tuple
    n_free: int
    n_rigid: int

    @property
    def rigid(self) -> tuple:
        """Basis vectors of the rigid-body modes (coordinates ``(a, b)`` or ``(a,)``)."""
        return self.free[self.n_free - self.n_rigid:]

    @property
    def x_ref(self) -> Fraction:
        """x of the reference point."""
        return self.ref[0]

    def _rows(self, x):
        p = x if isinstance(x, tuple) else (x, _ZERO)
        return KIND[self.kind].rigid_rows(Fraction(p[0]) - self.ref[0], Fraction(p[1]) - self.ref[1])

    def displacement(self, vec, x) -> float:
        """Displacement (Y, X or Theta_x; planar: the first component X) of ``vec`` at exact ``x``."""
        return self.values(vec, x, 0)

    def values(self, vec, x, comp: int) -> float:
        """Displacement component ``comp`` of motion ``vec`` at exact position ``x`` (a number
        on the axis, or ``(x, y)``)."""
        row = self._rows(x)[comp]
        return float(sum((r * v for r, v in zip(row, vec)), _ZERO))

    def states(self, vec, positions, s: int) -> np.ndarray:
        """States (displacements, zero forces) at exact ``positions``: a rigid motion at
        omega = 0 carries no force or moment anywhere."""
        nc = s // 2
        out = np.zeros((len(positions), s))
        for i, x in enumerate(positions):
            for c in range(nc):
                out[i, c] = self.values(vec, x, c)
        return out


def positions(chain) -> list:
    """Exact positions of the connection points of a chain: Fractions on the axis (1-D
    kinds) or pairs of Fractions ``(x, y)`` (planar)."""
    planar = KIND[chain.kind].planar
    spans = [e.span(chain.kind) for e in chain.elements]
    xs, ys = _exact_cumsum([d[0] for d in spans]), _exact_cumsum([d[1] for d in spans])
    return list(zip(xs, ys)) if planar else xs


def _exact_cumsum(values) -> list:
    """``[0, v0, v0 + v1, ...]`` as exact Fractions.  Every float is an integer times a power
    of two: the sums are taken in integers over the smallest power (the same Fractions as
    adding ``Fraction(v)`` one by one, whose normalisation took 2 ms for 100 elements)."""
    ratios = [v.as_integer_ratio() if isinstance(v, float) else Fraction(v).as_integer_ratio()
              for v in values]
    den = max((d for _, d in ratios), default=1)
    if any(den % d for _, d in ratios):                 # not all powers of two: plain sums
        out = [_ZERO]
        for v in values:
            out.append(out[-1] + Fraction(v))
        return out
    total, sums = 0, [0]
    for n, d in ratios:
        total += n * (den // d)
        sums.append(total)
    return [Fraction(t, den) for t in sums]


def _xy(p):
    return p if isinstance(p, tuple) else (p, _ZERO)


def rigid_motions(chain) -> RigidMotions:
    """The rigid-body motions of ``chain``, from its structure alone (module docstring).

    Raises
    ------
    ModelError
        If a rigid motion carries no inertia (its frequency is undefined).
    """
    cached = chain.__dict__.get("_rigid_motions")        # a Chain is immutable: once per chain
    if cached is None:
        cached = _rigid_motions(chain)
        chain.__dict__["_rigid_motions"] = cached
    return cached


def _rigid_motions(chain) -> RigidMotions:
    kind = chain.kind
    kd = KIND[kind]
    nc, nr = kd.nc, kd.n_rigid_coordinates
    # a member (distributed mass over a length > 0) gives every rigid motion kinetic energy:
    # its translation rows at two distinct points have full rank; then no inertia rows needed
    carried = any(e.is_member for e in chain.elements)
    P = [_xy(p) for p in positions(chain)]
    ref = ((P[0][0] + P[-1][0]) / 2, (P[0][1] + P[-1][1]) / 2)

    def rel(p, off=(0.0, 0.0)):
        return (p[0] + Fraction(off[0]) - ref[0], p[1] + Fraction(off[1]) - ref[1])

    def unit(c):
        return tuple(1.0 if i == c else 0.0 for i in range(nc))

    hard, elastic, inertia = [], [], []
    for side, p in ((chain.left, P[0]), (chain.right, P[-1])):
        for comp in kd.fixed(side):
            hard.append(_point_row(kind, rel(p), unit(comp)))
    for j, e in enumerate(chain.elements):
        for comp in e.fixed_components(kind):
            hard.append(_point_row(kind, rel(P[j]), unit(comp)))
        for comp, k, _, ground in e.springs(kind):
            if ground and k > 0:
                elastic.append(_point_row(kind, rel(P[j]), unit(comp)))
        if not carried:
            for off, coeffs in e.inertia_directions(kind):
                inertia.append(_point_row(kind, rel(P[j], off), coeffs))
    free = null_space(hard, nr)

    # rigid: free motions that stretch no ground spring; soft: a complement of them in free
    def coords(rows):
        return [tuple(sum((r[i] * v[i] for i in range(nr)), _ZERO) for v in free) for r in rows]
    sub = null_space(coords(elastic), len(free))
    rigid = [tuple(sum((c[i] * free[i][k] for i in range(len(free))), _ZERO) for k in range(nr))
             for c in sub]
    soft = []
    for v in free:
        if exact_rank([dict(enumerate(u)) for u in rigid + soft + [v]]) > len(rigid) + len(soft):
            soft.append(v)
        if len(soft) + len(rigid) == len(free):
            break
    # each rigid motion must carry inertia: the inertia rows restricted to them have full rank
    if rigid and not carried:
        on_rigid = [tuple(sum((r[i] * v[i] for i in range(nr)), _ZERO) for v in rigid) for r in inertia]
        massless = null_space(on_rigid, len(rigid))
        if massless:
            c = massless[0]
            v = [sum((c[i] * rigid[i][k] for i in range(len(rigid))), _ZERO) for k in range(nr)]
            raise ModelError(
                f"the {kind} chain has a rigid motion with neither stiffness nor inertia: "
                f"{_describe_motion(kind, v, ref)}; its natural frequencies are undefined "
                "(det(K - omega^2 M) = 0 for every omega).  Give a mass there inertia (e.g. "
                "LumpedMass J > 0 for a rotation), or restrain the motion with a spring, a "
                "support or another boundary")
    return RigidMotions(kind, ref, tuple(soft) + tuple(rigid), len(free), len(rigid))


def _describe_motion(kind, v, ref) -> str:
    if kind == "longitudinal":
        return "the whole chain moving as one (X = const)"
    if kind == "torsional":
        return "the whole chain turning as one (Theta_x = const)"
    if kind == "transverse":
        if v[1] == 0:
            return "a translation of the whole chain (Y = const)"
        return (f"a rotation of the whole chain about x = {float(ref[0] - v[0] / v[1]):.6g} m "
                "(Y = b (x - x0))")
    if v[2] == 0:
        return f"a translation of the whole chain (X, Y) = ({float(v[0]):.3g}, {float(v[1]):.3g}) * const"
    cx, cy = ref[0] - v[1] / v[2], ref[1] + v[0] / v[2]
    return f"a rotation of the whole chain about (x, y) = ({float(cx):.6g}, {float(cy):.6g}) m"

