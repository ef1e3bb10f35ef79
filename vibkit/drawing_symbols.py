"""Geometry of the symbols of a mechanical sketch, as plain numpy polylines (internal).

Every function returns vertices ``(k, 2)`` of one polyline; NaN rows split it into pieces,
so a whole symbol (a spring, a hatched wall, an arrow) is one matplotlib line whose data a
frame of an animation replaces.  Points are ``(x, y)`` pairs in drawing units.  No
matplotlib here (used by :mod:`vibkit.drawing`).

>>> import numpy as np
>>> z = zigzag((0.0, 0.0), (1.0, 0.0), 0.2, coils=2)
>>> z[0].tolist(), z[-1].tolist(), float(np.abs(z[:, 1]).max())
([0.0, 0.0], [1.0, 0.0], 0.1)
"""

from __future__ import annotations

import numpy as np

_BREAK = np.array([[np.nan, np.nan]])


def _frame(a, b):
    """Origin, unit direction a -> b (x axis if a == b), unit normal (90 deg ccw), length."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = b - a
    length = float(np.hypot(*d))
    e = d / length if length > 0 else np.array([1.0, 0.0])
    return a, e, np.array([-e[1], e[0]]), length


def join(*parts) -> np.ndarray:
    """Polylines joined into one, NaN rows between them."""
    out = []
    for p in parts:
        if out:
            out.append(_BREAK)
        out.append(np.asarray(p, float).reshape(-1, 2))
    return np.concatenate(out) if out else np.empty((0, 2))


def zigzag(a, b, width: float, *, coils: int = 5, lead: float = 0.2) -> np.ndarray:
    """A spring from ``a`` to ``b``: straight leads (``lead`` of the length each) and a zig-zag
    of ``coils`` teeth, ``width`` wide, between them."""
    o, e, nrm, L = _frame(a, b)
    s = np.concatenate([[0.0, lead], lead + (1 - 2 * lead) * (np.arange(2 * coils) + 0.5) / (2 * coils),
                        [1 - lead, 1.0]])
    w = np.concatenate([[0.0, 0.0], 0.5 * width * np.tile([1.0, -1.0], coils), [0.0, 0.0]])
    return o + np.outer(s * L, e) + np.outer(w, nrm)


def dashpot(a, b, width: float) -> np.ndarray:
    """A dashpot from ``a`` to ``b``: a rod with a piston plate entering a cylinder open
    towards ``a``; the cylinder is fixed to ``b`` (its depth a fixed share of ``width``)."""
    o, e, nrm, L = _frame(a, b)
    h = 0.5 * width
    depth = min(1.6 * width, 0.6 * L) if L > 0 else 1.6 * width
    bottom = L - 0.2 * L                    # cylinder bottom, 20 % lead on the b side
    top = bottom - depth
    piston = 0.5 * (top + bottom) if L > 0 else top
    p = lambda s, w: o + s * e + w * nrm     # noqa: E731
    cylinder = [p(top, h), p(bottom, h), p(bottom, -h), p(top, -h)]
    return join([p(0.0, 0.0), p(piston, 0.0)], [p(piston, 0.8 * h), p(piston, -0.8 * h)], cylinder,
                [p(bottom, 0.0), p(L, 0.0)])


def hatched(a, b, side, spacing: float) -> np.ndarray:
    """The line ``a`` -> ``b`` with short hatch strokes on the side ``side`` (a unit vector
    pointing away from the structure): a wall or the ground."""
    o, e, _, L = _frame(a, b)
    side = np.asarray(side, float)
    n = max(2, int(round(L / spacing)) + 1)
    starts = o + np.outer(np.linspace(0.0, L, n), e)
    stroke = spacing * (side - 0.7 * e)
    strokes = [np.array([p, p + stroke]) for p in starts[1:]]
    return join(np.array([o, o + L * e]), *strokes)


def wall(point, normal, size: float) -> np.ndarray:
    """A hatched wall through ``point``, perpendicular to ``normal`` (pointing from the wall
    into the structure), ``size`` long."""
    p, nrm = np.asarray(point, float), np.asarray(normal, float)
    t = np.array([-nrm[1], nrm[0]])
    return hatched(p - 0.5 * size * t, p + 0.5 * size * t, -nrm, size / 6)


def ground(point, size: float) -> np.ndarray:
    """Hatched ground: a horizontal line centred on ``point`` with strokes below it."""
    p = np.asarray(point, float)
    return hatched(p - [0.5 * size, 0.0], p + [0.5 * size, 0.0], (0.0, -1.0), size / 5)


def pin(point, size: float) -> np.ndarray:
    """A pin support: a triangle with its apex at ``point``, on hatched ground."""
    p = np.asarray(point, float)
    h = 0.8 * size
    tri = np.array([p, p + [-0.5 * size, -h], p + [0.5 * size, -h], p])
    return join(tri, ground(p + [0.0, -h], 1.4 * size))


def roller(point, size: float, *, vertical_track: bool = False) -> np.ndarray:
    """A roller: a triangle on two small wheels on a track (horizontal, or vertical to the
    left of ``point`` when ``vertical_track``)."""
    p = np.asarray(point, float)
    h, r = 0.6 * size, 0.12 * size
    t = np.linspace(0.0, 2 * np.pi, 13)
    circle = np.column_stack([np.cos(t), np.sin(t)]) * r
    tri = np.array([[0.0, 0.0], [-0.5 * size, -h], [0.5 * size, -h], [0.0, 0.0]])
    wheels = [circle + [-0.25 * size, -h - r], circle + [0.25 * size, -h - r]]
    track = hatched([-0.7 * size, -h - 2 * r], [0.7 * size, -h - 2 * r], (0.0, -1.0), size / 5)
    parts = [tri, *wheels, track]
    if vertical_track:
        rot = np.array([[0.0, -1.0], [1.0, 0.0]])          # turn the sketch by -90 deg
        parts = [q @ rot for q in parts]
    return join(*[q + p for q in parts])


def clamp(point, size: float) -> np.ndarray:
    """A clamp at a point of a frame: a small hatched block below ``point``."""
    p = np.asarray(point, float)
    box = np.array([[-0.5, 0.0], [0.5, 0.0], [0.5, -0.5], [-0.5, -0.5], [-0.5, 0.0]]) * size + p
    return join(box, ground(p + [0.0, -0.5 * size], 1.3 * size))


def rectangle(center, half_w: float, half_h: float) -> np.ndarray:
    """Corners of an axis-aligned rectangle (for a block), counter-clockwise."""
    c = np.asarray(center, float)
    return c + np.array([[-half_w, -half_h], [half_w, -half_h], [half_w, half_h], [-half_w, half_h]])


def bar(a, b, half_h: float) -> np.ndarray:
    """Corners of a rectangle of half-thickness ``half_h`` around the segment ``a`` -> ``b``
    (a rigid body seen from the side)."""
    o, e, nrm, L = _frame(a, b)
    return np.array([o - half_h * nrm, o + L * e - half_h * nrm, o + L * e + half_h * nrm, o + half_h * nrm])


def arrow(tail, vector, head: float) -> np.ndarray:
    """An arrow from ``tail`` along ``vector`` with a V head ``head`` long at its tip."""
    o, e, nrm, L = _frame(tail, np.asarray(tail, float) + np.asarray(vector, float))
    tip = o + L * e
    back = tip - head * e
    return join([o, tip], [back + 0.5 * head * nrm, tip, back - 0.5 * head * nrm])


def entry(a, b, polygon) -> float | None:
    """Where the segment ``a`` -> ``b`` first crosses the boundary of the closed ``polygon``
    (corners ``(k, 2)``), as the fraction t in [0, 1] of the way from ``a``; None if it
    does not.  A load arrow ends there: on the face of the body it pushes, not inside it.

    >>> entry((-2.0, 0.0), (0.0, 0.0), rectangle((0.0, 0.0), 1.0, 0.5))
    0.5
    >>> entry((-2.0, 3.0), (0.0, 3.0), rectangle((0.0, 0.0), 1.0, 0.5)) is None
    True
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    p = np.asarray(polygon, float)
    q = np.roll(p, -1, axis=0)
    r, s = b - a, q - p
    den = r[0] * s[:, 1] - r[1] * s[:, 0]              # cross(r, s) per edge
    w = p - a
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * s[:, 1] - w[:, 1] * s[:, 0]) / den
        u = (w[:, 0] * r[1] - w[:, 1] * r[0]) / den
    hit = (den != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    return float(np.min(t[hit])) if np.any(hit) else None


def moment_arrow(center, radius: float, ccw: bool, head: float) -> np.ndarray:
    """A curved arrow (three quarters of a circle) about ``center``: a point moment."""
    c = np.asarray(center, float)
    t = np.linspace(-0.75 * np.pi, 0.75 * np.pi, 25)
    if not ccw:
        t = t[::-1]
    arc = c + radius * np.column_stack([np.cos(t), np.sin(t)])
    e = arc[-1] - arc[-2]
    e /= np.hypot(*e)
    nrm = np.array([-e[1], e[0]])
    tip = arc[-1]
    return join(arc, [tip - head * e + 0.5 * head * nrm, tip, tip - head * e - 0.5 * head * nrm])


def coil(center, radius: float) -> np.ndarray:
    """A spiral of two turns about ``center``: a rotational (hinge) spring."""
    c = np.asarray(center, float)
    t = np.linspace(0.0, 4 * np.pi, 49)
    r = radius * (0.25 + 0.75 * t / t[-1])
    return c + np.column_stack([r * np.cos(t), r * np.sin(t)])
