"""The drawing of an MSTMM chain (used by :func:`vibkit.drawing.draw`; internal).

Points of a 1-D chain lie on the x axis at the members' and rigid bodies' lengths, every
spring in the chain (a zero-length element) given a gap of its own so that it can be seen;
a planar chain is drawn at its true positions.  A displacement field along the chain
(:class:`ChainField`, from a mode or a response) moves the points and the samples inside the
members: transverse chains along y, longitudinal along x, planar both; a torsional chain's
twist turns the rim marker of each disk and the painted line along each shaft (a point of
the rim seen from the side at height ``R sin(angle)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import drawing_symbols as sym
from .drawing import BODY_COLOR, DEFORM_FRACTION, TWIST_ANGLE, Scene, scaled
from .errors import ModelError, ShapeError
from .mstmm.elements import Disk, GroundSpring, LumpedMass, RigidBody, RotationalSpring, Spring, Support
from .mstmm.loads import PointLoad, check_loads

__all__ = ["ChainField", "ChainScene", "check_source", "check_labels"]


@dataclass(frozen=True)
class ChainField:
    """Displacements along a chain in drawing axes: ``off`` (n_points, 2) translations of the
    points, ``inner[j]`` (k, 2) at the samples inside member ``j``; ``ang`` and
    ``inner_ang[j]`` the rotation (torsional twist) at the same places."""

    off: np.ndarray
    inner: dict
    ang: np.ndarray
    inner_ang: dict

    def scaled(self, c: float, c_ang: float | None = None) -> ChainField:
        ca = c if c_ang is None else c_ang
        return ChainField(c * self.off, {j: c * v for j, v in self.inner.items()}, ca * self.ang,
                          {j: ca * v for j, v in self.inner_ang.items()})


def check_source(chain, obj) -> np.ndarray:
    """The states at the points of ``obj``, a mode or response of ``chain``; raise otherwise."""
    if getattr(obj, "chain", None) is not chain:
        raise ModelError("displacement must be a mode or response of the drawn chain (its .chain is "
                         f"this Chain); got {type(obj).__name__}")
    pts = np.asarray(obj.points if hasattr(obj, "points") else obj.states)
    if pts.ndim != 2 or pts.shape != (chain.n_points, chain.state_size):
        raise ShapeError(f"displacement must hold one state per connection point, shape "
                         f"({chain.n_points}, {chain.state_size}); got shape {pts.shape} (a response "
                         "over time has a time axis: draw one instant of it)")
    return pts


def check_labels(chain, labels) -> dict | None:
    """The names to write on a drawing of ``chain`` as {element index: (text, below)}:
    ``labels`` a mapping {element index: text or (text, "above" | "below")} (a bool names
    nothing on an MSTMM chain); raise on anything else."""
    from .errors import OptionError

    if isinstance(labels, (bool, np.bool_)):
        return None
    if not hasattr(labels, "items"):
        raise OptionError("labels must be a bool or, for an MSTMM chain, a mapping {element index: name}; "
                          f"got {type(labels).__name__}")
    n = len(chain.elements)
    out = {}
    for j, text in labels.items():
        if isinstance(j, (bool, np.bool_)) or not isinstance(j, (int, np.integer)) or not 0 <= j < n:
            raise OptionError(f"labels keys must be element indices 0..{n - 1} of the chain; got {j!r}")
        where = "above"
        if isinstance(text, tuple) and len(text) == 2:
            text, where = text
        if not isinstance(text, str) or where not in ("above", "below"):
            raise OptionError(f"labels[{j}] must be a str (the element's name) or a pair (name, 'above' or "
                              f"'below'); got {labels[j]!r}")
        out[int(j)] = (text, where == "below")
    return out


def _direction(name: str | None, kind: str) -> np.ndarray:
    if kind == "transverse":
        return np.array([0.0, 1.0])
    if kind in ("longitudinal", "torsional"):
        return np.array([1.0, 0.0])
    return np.array([0.0, 1.0]) if name == "Y" else np.array([1.0, 0.0])


class ChainScene(Scene):
    """An MSTMM chain, its supports and loads."""

    def __init__(self, ax, chain, *, loads=(), labels=True, n_per_member: int = 24,
                 own_figure: bool = False):
        super().__init__(ax, own_figure)
        from ._checks import positive_int

        self.chain, self.kind = chain, chain.kind
        self.planar = chain.kind_info.planar
        self.n_per_member = positive_int("n_per_member", n_per_member)
        self.loads = check_loads(chain, loads)
        els = chain.elements
        members = sum(e.length for e in els if e.is_member or isinstance(e, RigidBody))
        if self.planar:
            self.P = chain.point_positions().astype(float)
            span = np.ptp(self.P, axis=0)
            extent = float(max(np.hypot(*span), 1e-300))
            self.u = 0.04 * extent
        else:
            self.u = 0.04 * members if members > 0 else 0.15
            gap = 5 * self.u
            spans = [e.span(chain.kind)[0] if (e.is_member or isinstance(e, RigidBody)) else
                     (gap if self._gapped(e) else 0.0) for e in els]
            x = np.concatenate([[0.0], np.cumsum(spans)])
            self.P = np.column_stack([x, np.zeros_like(x)])
            extent = float(max(x[-1], 1e-300))
        self.extent = extent
        self._samples = {}
        self._bodies = {}           # point -> geometry(d) of the blocks and bodies drawn there
        for j, e in enumerate(els):
            if e.is_member:
                xi = np.linspace(0.0, e.length, self.n_per_member + 2)[1:-1]
                t = xi / e.length
                self._samples[j] = (xi, self.P[j] + np.outer(t, self.P[j + 1] - self.P[j]))
        self._artists = {}          # element -> the artists drawn for it (where its name goes)
        for j, e in enumerate(els):
            before = {id(a) for a in list(self.ax.lines) + list(self.ax.patches)}
            self._element(j, e)
            self._artists[j] = [a for a in list(self.ax.lines) + list(self.ax.patches) if id(a) not in before]
        for j, (text, below) in (check_labels(chain, labels) or {}).items():
            self._name(j, text, below)
        self._boundary("left", 0)
        self._boundary("right", chain.n_points - 1)
        for i, ld in enumerate(self.loads):
            self._load(i, ld)
        lo, hi = self.P.min(axis=0), self.P.max(axis=0)
        pad = 8 * self.u
        self.finish(((lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)))

    # -- geometry -------------------------------------------------------------------------
    def _in_line_spring(self, e) -> bool:
        return isinstance(e, Spring) or (isinstance(e, RotationalSpring) and self.kind == "torsional")

    def _gapped(self, e) -> bool:
        """A zero-length spring of a 1-D chain, drawn in a gap of its own (a hinge spring's coil
        would otherwise lie over the body or block beside it)."""
        return isinstance(e, (Spring, RotationalSpring))

    def hinge(self, d, j: int) -> np.ndarray:
        """A hinge spring between points ``j`` and ``j + 1`` of a 1-D chain: a line from point
        ``j`` to the middle of the gap, a coil about it and a line from its outer end to point
        ``j + 1``.  Its radius, 1.0 u, keeps it clear of the largest block or body that can sit
        at either end (a point body, 1.3 u from its point) across half the gap (2.5 u)."""
        a, b = self.at(d, j), self.at(d, j + 1)
        c = 0.5 * (a + b)
        return sym.join([a, c], sym.coil(c, self.u), [c + [self.u, 0.0], b])

    def at(self, d, j) -> np.ndarray:
        """Drawn position of point ``j``."""
        return self.P[j] if d is None else self.P[j] + d.off[j]

    def _twist(self, d, j):
        return 0.0 if d is None else float(d.ang[j])

    # -- elements -------------------------------------------------------------------------
    def _element(self, j: int, e) -> None:
        u, at = self.u, self.at
        if e.is_member:
            name = type(e).__name__.lower()
            xi, base = self._samples[j]

            def line(d, j=j, base=base):
                mid = base if d is None else base + d.inner[j]
                return np.vstack([at(d, j), mid, at(d, j + 1)])

            if self.kind == "torsional":
                self.patch(f"{name} {j}", lambda d: sym.bar(self.P[j], self.P[j + 1], 0.8 * u),
                           static=True, facecolor="0.85", zorder=2)

                def painted(d, j=j, base=base):
                    angle = np.zeros(len(base) + 2) if d is None else np.concatenate(
                        [[d.ang[j]], d.inner_ang[j], [d.ang[j + 1]]])
                    xy = np.vstack([self.P[j], base, self.P[j + 1]])
                    return np.column_stack([xy[:, 0], 0.8 * u * np.sin(angle)])

                self.line(f"{name} {j} twist", painted, color="C3", lw=1.2, zorder=2.5)
            elif self.kind == "longitudinal":     # ticks along the rod show its stretch
                def ticks(d):
                    return sym.join(*([p + [0.0, -1.2 * u], p + [0.0, 1.2 * u]] for p in line(d)[1:-1:3]))

                self.line(f"{name} {j}", line, lw=4, zorder=2)
                self.line(f"{name} {j} ticks", ticks, lw=1.0, zorder=2)
            else:
                self.line(f"{name} {j}", line, lw=4, zorder=2)
        elif isinstance(e, LumpedMass):
            self.patch(f"mass {j}", self._body(j, lambda d, j=j: sym.rectangle(at(d, j), u, u)))
        elif isinstance(e, Disk):
            R = 3 * u
            self.patch(f"mass {j}", lambda d, j=j: sym.rectangle(self.P[j], 0.4 * u, R), static=True)
            self.line(f"marker {j}", lambda d, j=j: np.array([[self.P[j][0], R * np.sin(self._twist(d, j))]]),
                      ls="none", marker="o", ms=6, color="C3", zorder=4)
        elif isinstance(e, RigidBody):
            if self.P[j + 1][0] != self.P[j][0] or self.P[j + 1][1] != self.P[j][1]:
                self.patch(f"body {j}", self._body(j, lambda d, j=j: sym.bar(at(d, j), at(d, j + 1), 0.9 * u)),
                           facecolor=BODY_COLOR, hatch="//")
            else:
                self.patch(f"body {j}", self._body(j, lambda d, j=j: sym.rectangle(at(d, j), 1.3 * u, 1.3 * u)),
                           facecolor=BODY_COLOR, hatch="//")
        elif self._in_line_spring(e):
            self._spring(j, e)
        elif isinstance(e, RotationalSpring) and not self.planar:
            self.line(f"spring {j}", lambda d, j=j: self.hinge(d, j), zorder=4)
        elif isinstance(e, RotationalSpring):    # planar: at its true (single) point
            self.line(f"spring {j}", lambda d, j=j: sym.coil(at(d, j), 1.4 * u), zorder=4)
        elif isinstance(e, GroundSpring):
            self._ground_spring(j, e)
        elif isinstance(e, Support):
            self._support(j, e)
        else:                                 # pragma: no cover - every element class above
            raise ModelError(f"element {j} ({type(e).__name__}) has no drawing")

    def _name(self, j: int, text: str, below: bool) -> None:
        """``text`` just above (``below``: below) what is drawn for element ``j`` (the top or
        bottom of its artists, at the middle of their extent), clear of the symbol by the gap
        of :meth:`Scene.label`."""
        arts = self._artists[j]
        xy = np.vstack([np.asarray(a.get_xy() if hasattr(a, "get_xy") else a.get_xydata(), float) for a in arts])
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        lw = max(a.get_linewidth() for a in arts) / scaled(1.0)      # back in notebook points
        y = xy[:, 1].min() if below else xy[:, 1].max()
        self.label(text, (0.5 * (xy[:, 0].min() + xy[:, 0].max()), y), below=below, lw=lw)

    def _body(self, j: int, geometry):
        """Record the corners ``geometry(d)`` of the block or body of element ``j`` at both its
        points (where a load on it stops); return ``geometry``."""
        for p in (j, j + 1):
            self._bodies.setdefault(p, []).append(geometry)
        return geometry

    def face(self, d, j: int, v) -> np.ndarray:
        """Where a push along the unit vector ``v`` meets what is drawn at point ``j``: the
        face of its block or body (the first crossing of the ray coming in along ``v``), or
        the point itself on a member or a junction."""
        p = self.at(d, j)
        far = p - 40 * self.u * v           # beyond any block or short body at p
        hits = [t for g in self._bodies.get(j, ()) if (t := sym.entry(far, p, g(d))) is not None]
        return far + min(hits) * (p - far) if hits else p

    def over(self, d, j: int) -> np.ndarray:
        """A point 1.5 u above the top of what is drawn at point ``j`` (a block or body, else
        the rod's ticks, 1.2 u high): where an axial load on a longitudinal chain is drawn."""
        p = self.at(d, j)
        tops = [float(np.max(g(d)[:, 1])) - p[1] for g in self._bodies.get(j, ())]
        return p + [0.0, max(tops + [1.2 * self.u]) + 1.5 * self.u]

    def _spring(self, j: int, e) -> None:
        u, at = self.u, self.at
        if self.planar:                  # a zero-length spring: a symbol along its direction
            t = _direction(e.component, self.kind)

            def ends(d, j=j):
                return at(d, j) - 2 * u * t, at(d, j + 1) + 2 * u * t
        else:
            t = np.array([1.0, 0.0])

            def ends(d, j=j):
                return at(d, j), at(d, j + 1)
        nrm = np.array([-t[1], t[0]])
        shift = 0.8 * u * nrm if e.c > 0 else 0.0 * nrm
        self.line(f"spring {j}", lambda d: sym.zigzag(*(p + shift for p in ends(d)), 1.4 * u), zorder=2.5)
        if e.c > 0:
            self.line(f"damper {j}", lambda d: sym.dashpot(*(p - shift for p in ends(d)), 1.1 * u), zorder=2.5)

    def _ground_spring(self, j: int, e) -> None:
        u, at = self.u, self.at
        if e.component == "Theta":
            self.line(f"ground spring {j}", lambda d: sym.coil(at(d, j), 1.4 * u), zorder=4)
            self.line(f"ground {j}", lambda d: sym.ground(self.P[j] - [0.0, 2.2 * u], 3 * u), static=True)
            return
        horizontal = self.planar and e.component == "X"
        down = np.array([-1.0, 0.0]) if horizontal else np.array([0.0, -1.0])
        side = np.array([-down[1], down[0]])
        foot = self.P[j] + 6 * u * down
        both = e.k > 0 and e.c > 0
        for what, sign in (("spring", 1.0), ("damper", -1.0)):
            value = e.k if what == "spring" else e.c
            if value <= 0:
                continue
            shift = (0.9 * u * sign if both else 0.0) * side
            make = sym.zigzag if what == "spring" else sym.dashpot
            width = 1.4 * u if what == "spring" else 1.1 * u
            # drawn from the foot, so that a dashpot's cylinder stays on the ground
            self.line(f"ground {what} {j}", lambda d, s=shift, mk=make, w=width: mk(
                foot + s, at(d, j) + s, w), zorder=2.5)
        if horizontal:
            self.line(f"ground {j}", lambda d: sym.wall(foot, -down, 4 * u), static=True)
        else:
            self.line(f"ground {j}", lambda d: sym.ground(foot, 4 * u), static=True)

    def _support(self, j: int, e) -> None:
        held = set(self.chain.kind_info.displacement_names[c] for c in e.fixed_components(self.kind))
        p, u = self.P[j], self.u
        if "Theta" in held:
            geo = sym.clamp(p, 2.5 * u)
        elif held == {"Y"} and self.planar:
            geo = sym.roller(p, 2.5 * u)
        elif held == {"X"}:
            geo = sym.roller(p, 2.5 * u, vertical_track=True) if self.planar else sym.pin(p, 2.5 * u)
        else:
            geo = sym.pin(p, 2.5 * u)
        self.line(f"support {j}", lambda d: geo, static=True)

    def _boundary(self, side: str, j: int) -> None:
        bc = getattr(self.chain, side)
        if bc == "free":
            return
        order = self.P if side == "left" else self.P[::-1]
        away = order - order[0]
        moved = np.flatnonzero(np.any(away != 0, axis=1))   # past the zero-length end elements
        inward = away[moved[0]] if moved.size else np.array([1.0 if side == "left" else -1.0, 0.0])
        inward = inward / np.hypot(*inward)
        p, u = self.P[j], self.u
        if bc == "clamped":
            geo = sym.wall(p, inward, 7 * u)
            name = "wall"
        elif bc == "pinned":
            geo, name = sym.pin(p, 2.5 * u), "pin"
        else:                       # sliding: Theta = 0, Y free: a wall with a roller gap
            t = np.linspace(0.0, 2 * np.pi, 13)
            circ = 0.5 * u * np.column_stack([np.cos(t), np.sin(t)])
            back = p - 1.0 * u * inward
            geo = sym.join(sym.wall(back, inward, 7 * u), circ + p - 0.5 * u * inward + [0, 1.5 * u],
                           circ + p - 0.5 * u * inward - [0, 1.5 * u])
            name = "sliding"
        self.line(f"{name} {side}", lambda d: geo, static=True)

    def _load(self, i: int, ld) -> None:
        u, at = self.u, self.at
        sign = (lambda v: 1.0 if callable(v) else float(np.sign(np.real(v)) or 1.0))  # noqa: E731
        if isinstance(ld, PointLoad):
            j = ld.at
            if isinstance(ld.F, tuple):
                v = np.array([0.0 if not callable(f) and f == 0 else sign(f) for f in ld.F], float)
                v = v / np.hypot(*v) if np.any(v) else v
            elif not callable(ld.F) and ld.F == 0:
                v = np.zeros(2)
            else:
                v = sign(ld.F) * _direction(None, self.kind)
            parts = []
            if np.any(v):
                if self.kind == "torsional":
                    self.line(f"load {i}", lambda d: sym.moment_arrow(at(d, j), 3.5 * u, v[0] > 0, 1.2 * u),
                              color="C3", lw=1.8, zorder=5)
                    return
                if self.kind == "longitudinal":     # over the point, shorter than a spring's gap (5 u)
                    parts.append(lambda d: sym.arrow(self.over(d, j) - 1.5 * u * v, 3 * u * v, 1.2 * u))
                else:                               # the tip on the face of the block or body
                    parts.append(lambda d: sym.arrow(self.face(d, j, v) - 5 * u * v, 5 * u * v, 1.2 * u))
            if callable(ld.M) or ld.M != 0:
                ccw = sign(ld.M) > 0
                parts.append(lambda d: sym.moment_arrow(at(d, j), 2.2 * u, ccw, 1.0 * u))
            if parts:
                self.line(f"load {i}", lambda d: sym.join(*(f(d) for f in parts)), color="C3", lw=1.8, zorder=5)
            return
        j = ld.element                             # a uniform load along member j
        e = self.chain.elements[j]
        axis = self.P[j + 1] - self.P[j]
        axis = axis / np.hypot(*axis)
        direction = ld.direction or ("transverse" if type(e).__name__ == "Beam" else "axial")
        v = sign(ld.q) * (np.array([-axis[1], axis[0]]) if direction == "transverse" else axis)
        _, base = self._samples[j]
        pick = np.linspace(0, len(base) - 1, 6).round().astype(int)

        def row(d):
            pts = base[pick] if d is None else base[pick] + d.inner[j][pick]
            if direction == "transverse":
                return sym.join(*(sym.arrow(p - 3.5 * u * v, 3.5 * u * v, 0.9 * u) for p in pts),
                                [pts[0] - 3.5 * u * v, pts[-1] - 3.5 * u * v])
            return sym.join(*(sym.arrow(p + 1.2 * u * np.array([-axis[1], axis[0]]), 2 * u * v, 0.8 * u)
                              for p in pts))

        self.line(f"load {i}", row, color="C3", lw=1.4, zorder=5)

    # -- displacement -----------------------------------------------------------------------
    def field(self, obj) -> ChainField:
        """The displacement field of ``obj`` (a mode ``tm.modes(chain)[r]``, a StateResponse)."""
        if isinstance(obj, ChainField):
            return obj
        pts = np.real(check_source(self.chain, obj))
        inner = {j: np.real(obj.at(j, xi)) for j, (xi, _) in self._samples.items()}
        return self._field(pts, inner)

    def _field(self, pts, inner) -> ChainField:
        k, n = self.kind, len(pts)
        zeros = np.zeros(n)
        if k == "torsional":
            return ChainField(np.zeros((n, 2)), {j: np.zeros((z.shape[1], 2)) for j, z in inner.items()},
                              pts[:, 0], {j: z[0] for j, z in inner.items()})
        if k == "planar":
            off = pts[:, :2]
            return ChainField(off, {j: z[:2].T for j, z in inner.items()}, pts[:, 2],
                              {j: z[2] for j, z in inner.items()})
        col = (lambda v: np.column_stack([np.zeros_like(v), v]) if k == "transverse"   # noqa: E731
               else np.column_stack([v, np.zeros_like(v)]))
        ang = pts[:, 1] if k == "transverse" else zeros
        return ChainField(col(pts[:, 0]), {j: col(z[0]) for j, z in inner.items()}, ang,
                          {j: z[1] if k == "transverse" else np.zeros(z.shape[1]) for j, z in inner.items()})

    def auto_scale(self, f: ChainField) -> float:
        if self.kind == "torsional":
            top = max([np.max(np.abs(f.ang))] + [np.max(np.abs(v)) for v in f.inner_ang.values()])
            return TWIST_ANGLE / top if top > 0 else 1.0
        top = max([np.max(np.hypot(*f.off.T))] + [np.max(np.hypot(*v.T)) for v in f.inner.values()])
        return 0.5 * DEFORM_FRACTION * self.extent / top if top > 0 else 1.0

    def drawn(self, f: ChainField, scale: float) -> ChainField:
        return f.scaled(scale)

