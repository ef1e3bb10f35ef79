r"""Degrees of freedom of a chain's connection points, in exact rational arithmetic.

Every connection point (node) of a chain has the ``nc`` displacement components of its kind
(``Y, Theta`` transverse; ``X, Y, Theta`` planar; one component otherwise), each written as
an exact combination (:class:`fractions.Fraction` coefficients) of independent degrees of
freedom (DOFs), numbered from left to right:

* a point element ties its output point to its input (``e.tie(kind)``: ``d_O = T d_I``, the
  ``released`` components are new DOFs, e.g. a spring's stretch; a point mass shares the
  node);
* a member makes its output point independent; consecutive members may be merged and cut
  into pieces (``split``), each piece ending at a new node;
* the boundaries (``KIND[kind].fixed``) and supports (``e.fixed_components(kind)``) then
  remove DOFs by exact substitution, so a constraint already implied by earlier ones (a
  support at a clamped end, two supports tied by a rigid body) is recognised without any
  tolerance: :func:`redundant_supports`.

This is the topology the exact dynamic stiffness (:mod:`vibkit.mstmm.dynamic_stiffness`) is
assembled on; it needs no frequency-dependent work.

Examples
--------
>>> from vibkit import mstmm as tm
>>> beam = tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=9.0)
>>> d = PointDofs(tm.Chain([tm.RigidBody(m=1.0, J=0.1, out=(0.5, 0.2)), beam], kind="planar", left="pinned"))
>>> d.N, d.exprs[1]              # output of the body: X = -0.2 Theta, Y = 0.5 Theta (pinned input)
(4, [{0: -0.2}, {0: 0.5}, {0: 1.0}])
>>> redundant_supports(tm.Chain([tm.Support(components=("X", "Y")), beam], kind="planar", left="pinned"))
{0: (0, 1)}
"""

from __future__ import annotations

from fractions import Fraction

from .kinds import KIND
from .rigid import exact_rank, positions

__all__ = ["PointDofs", "redundant_supports"]


_ZERO, _ONE = Fraction(0), Fraction(1)


def _combine(row, comps):
    """``sum_k row[k] * comps[k]`` of exact DOF expressions (dicts ``dof -> Fraction``)."""
    out = {}
    for r, ex in zip(row, comps):
        if r:
            for d, v in ex.items():
                out[d] = out.get(d, _ZERO) + r * v
    return {d: v for d, v in out.items() if v}


class PointDofs:
    """The nodes of a chain and their displacement components as exact combinations of DOFs,
    after boundaries and supports (phases 1 and 2 of the module docstring).

    Parameters
    ----------
    chain : Chain
    split : callable, optional
        ``split(j) -> (run, nsub)``: the members ``j .. run - 1`` are one uniform member cut
        into ``nsub`` equal pieces; default one piece per member.

    Attributes
    ----------
    nc : int
        Displacement components per node.
    pos : list of (Fraction, Fraction)
        Exact position of every node.
    exact, exprs : list (node) of list (component) of dict
        ``dof -> coefficient`` (Fractions; floats).
    origin : list of (node, component)
        Where each DOF was created.
    point_node : list
        Node of every connection point (None inside a merged member).
    pieces : list of (element index, input node, output node, length)
    points : list of (element index, input node, output node) of the point elements.
    redundant : dict
        Support element index -> the components it holds that were already fixed (by a
        boundary or an earlier support).
    N : int
        Number of DOFs.
    """

    def __init__(self, chain, split=None):
        self.chain, self.kind = chain, chain.kind
        self.nc = KIND[chain.kind].nc
        self.pos, self.origin, self.point_node, self.pieces, self.points = [], [], [], [], []
        self._work = []
        self._walk(split or (lambda j: (j + 1, 1)))
        self.redundant = self._constrain()
        self._renumber()

    def _node(self, pos, comps=None):
        """A new node at exact ``pos``; components given as None get fresh DOFs."""
        comps = list(comps) if comps is not None else [None] * self.nc
        for c, ex in enumerate(comps):
            if ex is None:
                comps[c] = {len(self.origin): _ONE}
                self.origin.append((len(self._work), c))
        self._work.append(comps)
        self.pos.append(pos)
        return len(self._work) - 1

    def _walk(self, split):
        """Phase 1: nodes from the ties of point elements and the pieces of members."""
        kind, els, nc = self.kind, self.chain.elements, self.nc
        P = [p if isinstance(p, tuple) else (p, _ZERO) for p in positions(self.chain)]
        self.point_node.append(self._node(P[0]))
        j = 0
        while j < len(els):
            e, a = els[j], self.point_node[j]
            if e.is_member:
                run, nsub = split(j)
                ell = float(sum(els[i].L for i in range(j, run))) / nsub
                prev = a
                for p in range(1, nsub + 1):
                    nxt = self._node(P[run] if p == nsub else
                                     tuple(P[j][i] + (P[run][i] - P[j][i]) * p / nsub for i in (0, 1)))
                    self.pieces.append((j, prev, nxt, ell))
                    prev = nxt
                self.point_node += [None] * (run - j - 1) + [prev]
                j = run
                continue
            T, released = e.tie(kind)
            T = [[Fraction(v) for v in row] for row in T]
            if released or any(T[r][c] != (r == c) for r in range(nc) for c in range(nc)):
                src = self._work[a]
                out = self._node(P[j + 1], [None if c in released else _combine(T[c], src) for c in range(nc)])
            else:
                out = a
            self.points.append((j, a, out))
            self.point_node.append(out)
            j += 1

    def _constrain(self) -> dict:
        """Phase 2: boundaries and supports substituted exactly; returns the redundant ones."""
        k, chain = KIND[self.kind], self.chain
        cons = [(self.point_node[0], c, None) for c in k.fixed(chain.left)]
        cons += [(self.point_node[-1], c, None) for c in k.fixed(chain.right)]
        for j, a, _ in self.points:
            cons += [(a, c, j) for c in chain.elements[j].fixed_components(self.kind)]
        redundant = {}
        for node, comp, j in cons:
            con = dict(self._work[node][comp])          # earlier substitutions are already in
            if not con:
                if j is not None:
                    redundant[j] = redundant.get(j, ()) + (comp,)
                continue
            piv = max(con, key=lambda d: (abs(con[d]), d))
            cp = con.pop(piv)
            sub = {d: -v / cp for d, v in con.items()}
            for comps in self._work:
                for ex in comps:
                    if piv in ex:
                        coef = ex.pop(piv)
                        for d, v in sub.items():
                            nv = ex.get(d, _ZERO) + coef * v
                            if nv:
                                ex[d] = nv
                            else:
                                ex.pop(d, None)
        return redundant

    def _renumber(self):
        used = sorted({d for comps in self._work for ex in comps for d in ex})
        renum = {d: i for i, d in enumerate(used)}
        self.exact = [[{renum[d]: v for d, v in ex.items()} for ex in comps] for comps in self._work]
        self.exprs = [[{d: float(v) for d, v in ex.items()} for ex in comps] for comps in self.exact]
        self.origin = [self.origin[d] for d in used]
        self.N = len(used)
        del self._work

    def mass_rank(self) -> int:
        """Rank of the mass matrix of the point elements, exactly: the number of modes of a
        chain without members (the inertia rows :meth:`Element.inertia_directions` of each
        point element, at its point, through the exact substitutions)."""
        rows = []
        for j, a, _ in self.points:
            for _, coeffs in self.chain.elements[j].inertia_directions(self.kind):
                rows.append(_combine([Fraction(v) for v in coeffs], self.exact[a]))
        return exact_rank(rows)


def redundant_supports(chain) -> dict:
    """Support elements of ``chain`` that hold components already fixed (by a boundary or an
    earlier support): ``{element index: components}``, from the exact DOF numbering alone
    (no frequency-dependent work).  A 1-D support holds one component, so it is either in
    the dict or not."""
    return PointDofs(chain).redundant
