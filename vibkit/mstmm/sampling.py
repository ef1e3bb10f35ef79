"""Sampling an MSTMM result along the chain: the deflection line of a mode shape, a static
or steady-state response, or a transient response over time (for plots and widgets).

1-D chains give a :class:`DeflectionLine` (displacement against the axial position); planar
chains a :class:`PlanarDeflection` (global displacements ``X, Y`` at sampled points of the
undeformed structure), whose :meth:`PlanarDeflection.deformed` is the deformed shape to
draw, e.g. ``ax.plot(*d.deformed(scale))`` beside ``ax.plot(*d.xy.T)``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ShapeError

__all__ = ["DeflectionLine", "PlanarDeflection", "deflection_line"]


@dataclass(frozen=True)
class DeflectionLine:
    """A chain's deflection sampled along its axis (:func:`deflection_line`): positions ``x``
    [m] (non-decreasing, repeated at zero-length elements so a spring's jump is a vertical
    step) and displacements ``y``; the connection points ``x_points``, ``y_points``."""

    x: np.ndarray
    y: np.ndarray
    x_points: np.ndarray
    y_points: np.ndarray


@dataclass(frozen=True)
class PlanarDeflection:
    """A planar chain's displacements sampled along the structure (:func:`deflection_line`).

    Attributes
    ----------
    xy : ndarray, shape (nx, 2)
        Undeformed positions [m] in global axes, in chain order (along every member, with
        the connection points; repeated at zero-length elements, so a spring's jump is a
        step; a rigid body is its straight segment from I to O, along which a rigid motion
        is linear).
    X, Y : ndarray, shape (nx,) or (nx, nt)
        Global displacements at ``xy`` (real parts of complex amplitudes; a response over
        time adds the time axis).
    xy_points : ndarray, shape (n_points, 2)
    X_points, Y_points : ndarray, shape (n_points,) or (n_points, nt)
        The same at the connection points.
    """

    xy: np.ndarray
    X: np.ndarray
    Y: np.ndarray
    xy_points: np.ndarray
    X_points: np.ndarray
    Y_points: np.ndarray

    def deformed(self, scale: float = 1.0, *, points: bool = False) -> tuple:
        """Deformed positions ``(x + scale X, y + scale Y)`` (of the samples, or of the
        connection points with ``points=True``); with a time axis, shape ``(nx, nt)`` each."""
        from .._checks import scalar

        c = scalar("scale", scale)
        xy, X, Y = (self.xy_points, self.X_points, self.Y_points) if points else (self.xy, self.X, self.Y)
        ext = (slice(None),) + (None,) * (X.ndim - 1)
        return xy[:, 0][ext] + c * X, xy[:, 1][ext] + c * Y


def deflection_line(obj, *, n_per_member: int = 40) -> DeflectionLine:
    """Sample the displacement of an MSTMM result along the whole chain.

    Parameters
    ----------
    obj : AugmentedEigenvector, StateResponse or TransientResponse
        Anything with ``chain``, ``at(element, x)`` (state inside a Beam, Rod or Shaft,
        components along axis 0) and the states at the connection points (``points`` or
        ``states``, displacement first).  Complex (steady-state) amplitudes give their real
        part, the deflection at t = 0; a response over time (states of shape
        (n_points, s, nt)) gives ``y`` of shape (nx, nt) and ``y_points`` (n_points, nt).
    n_per_member : int
        Samples inside each member (its ends are the connection points).

    Returns
    -------
    DeflectionLine or PlanarDeflection
        1-D chains: feed ``(d.x, d.y)`` and ``points=(d.x_points, d.y_points)`` to
        :func:`plot_deflection`.  Planar chains: :class:`PlanarDeflection` (global ``X, Y``
        along the undeformed structure; ``d.deformed(scale)`` to draw).

    Notes
    -----
    Between connection points a member's deflection is the first state component of
    ``obj.at(j, x)`` (planar: the first two, ``X`` and ``Y``); rigid bodies move linearly
    and zero-length elements (masses, springs) add a point at the same position, so a
    spring's Delta Y = -Q/k shows as a step.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> from vibkit.mstmm.sampling import deflection_line
    >>> m = tm.modes(tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)]), n=1)
    >>> d = deflection_line(m[0], n_per_member=3)
    >>> print(d.x, round(abs(d.y_points[-1]) / abs(d.y).max(), 6))
    [0.   0.25 0.5  0.75 1.  ] 1.0
    """
    from .._checks import positive_int

    n = positive_int("n_per_member", n_per_member)
    chain = obj.chain
    pts = np.asarray(obj.points if hasattr(obj, "points") else obj.states)
    if pts.ndim not in (2, 3) or pts.shape[0] != chain.n_points:
        raise ShapeError(f"obj must hold one state per connection point ({chain.n_points}); got shape {pts.shape}")
    if chain.kind_info.planar:
        return _planar(obj, chain, pts, n)
    yp = np.real(pts[:, 0])                       # (n_points,) or (n_points, nt)
    pos = chain.point_positions()
    xs, ys = [pos[:1]], [yp[:1]]
    for j, e in enumerate(chain.elements):
        if e.is_member:
            xi = np.linspace(0.0, e.length, n + 2)[1:-1]
            xs.append(pos[j] + xi)
            ys.append(np.real(obj.at(j, xi)[0]))
        xs.append(pos[j + 1: j + 2])
        ys.append(yp[j + 1: j + 2])
    return DeflectionLine(np.concatenate(xs), np.concatenate(ys), pos.copy(), yp.copy())


def _planar(obj, chain, pts, n) -> PlanarDeflection:
    Xp, Yp = np.real(pts[:, 0]), np.real(pts[:, 1])
    pos = chain.point_positions()                     # (n_points, 2)
    xy, X, Y = [pos[:1]], [Xp[:1]], [Yp[:1]]
    for j, e in enumerate(chain.elements):
        if e.is_member:
            xi = np.linspace(0.0, e.length, n + 2)[1:-1]
            direction = np.asarray(e.span(chain.kind)) / e.length
            xy.append(pos[j] + xi[:, None] * direction)
            z = obj.at(j, xi)
            X.append(np.real(z[0]))
            Y.append(np.real(z[1]))
        xy.append(pos[j + 1: j + 2])
        X.append(Xp[j + 1: j + 2])
        Y.append(Yp[j + 1: j + 2])
    return PlanarDeflection(np.concatenate(xy), np.concatenate(X), np.concatenate(Y), pos.copy(),
                            Xp.copy(), Yp.copy())
