r"""The two one-dimensional field laws members are made of, vectorised over member pieces.

Every member (:mod:`vibkit.mstmm.members`) is, in its own axes, a sum of independent fields:

``"bending"`` (Euler-Bernoulli), state ``[v, theta, M, Q]``
    ``v' = theta``, ``theta' = M/S``, ``M' = Q``, ``Q' = rho omega^2 v + q`` with ``S = EI``,
    ``rho = rhoA``; ``lambda = beta l``, ``beta^4 = rho omega^2 / S``.
``"wave"`` (rod or shaft), state ``[u, N]``
    ``u' = -N/S``, ``N' = rho omega^2 u + q`` with ``S = EA`` (``GJ``), ``rho = rhoA``
    (``rhoJ``); ``lambda = kappa l``, ``kappa = omega sqrt(rho/S)``.

The functions take per-piece arrays ``S, rho, x`` of shape ``(P,)`` and frequencies ``w``
broadcastable against them (``w[..., None]`` for every piece at every frequency, ``w`` of
shape ``(P,)`` for piece ``p`` at ``w[p]``), and return ``broadcast shape + (...)``.  Matrices and the stable series they are
evaluated with are documented in :mod:`vibkit.mstmm.elements` (transfer matrices) and
:mod:`vibkit.mstmm.dynamic_stiffness` (dynamic stiffness, end forces under rigid motion).

Examples
--------
>>> import numpy as np
>>> U = transfer("wave", np.array([2.0]), np.array([1.0]), np.array([1.0]), np.array([0.0]))
>>> print(U[0])                       # static rod: X_O = X_I - N l / EA
[[ 1.  -0.5]
 [ 0.   1. ]]
"""

from __future__ import annotations

from math import factorial

import numpy as np

from ..errors import ParameterError

__all__ = ["beam_functions", "SERIES_LAMBDA", "MAX_LAMBDA", "LAWS", "SIZE", "transfer", "load_state", "phase", "stiffness", "clamped_count",
           "rigid_forces", "fem_matrices", "scale"]

#: lambda below which the beam functions use their power series.
SERIES_LAMBDA = 4.0
_N_TERMS = 18
#: lambda above which cosh(lambda) would overflow: the beam must be split.
MAX_LAMBDA = 700.0


#: 1 / (4k + j)! for k = 0 .. _N_TERMS - 1 (rows) and j = 0 .. 4 (columns).
_INV_FACT = np.array([[1.0 / factorial(4 * k + j) for j in range(5)] for k in range(_N_TERMS)])


def _series(mu: np.ndarray) -> np.ndarray:
    """``s_j = sum_k mu^k / (4k + j)!`` (``mu = lambda^4``) for j = 0 .. 4, by Horner: shape
    ``(5,) + mu.shape``."""
    m = mu[None]
    coef = _INV_FACT.reshape((_N_TERMS, 5) + (1,) * mu.ndim)
    out = np.broadcast_to(coef[-1], (5,) + mu.shape).copy()
    for k in range(_N_TERMS - 2, -1, -1):
        out *= m
        out += coef[k]
    return out


def beam_functions(lam) -> tuple[np.ndarray, ...]:
    """``(s0, s1, s2, s3, s4)`` of lambda: S, T/lambda, U/lambda^2, V/lambda^3, (S-1)/lambda^4.

    Power series for ``lambda <= SERIES_LAMBDA`` (all terms positive, no cancellation),
    hyperbolic/trigonometric closed forms beyond.
    """
    lam = np.asarray(lam, dtype=float)
    if np.any(lam > MAX_LAMBDA):
        raise ParameterError(
            f"beam frequency parameter lambda = beta*l = {float(lam.max()):.4g} exceeds "
            f"{MAX_LAMBDA:g} (cosh overflows); split the beam into shorter Beam elements")
    mu = lam**4
    small = lam <= SERIES_LAMBDA
    out = list(_series(np.where(small, mu, 0.0)))
    if not np.all(small):
        L = np.where(small, 1.0, lam)
        ch, sh, c, s = np.cosh(L), np.sinh(L), np.cos(L), np.sin(L)
        S = 0.5 * (ch + c)
        closed = [S, 0.5 * (sh + s) / L, 0.5 * (ch - c) / L**2, 0.5 * (sh - s) / L**3,
                  (S - 1.0) / L**4]
        out = [np.where(small, a, b) for a, b in zip(out, closed)]
    return tuple(out)


LAWS = ("bending", "wave")
#: Number of state components of each law (half of them displacements).
SIZE = {"bending": 4, "wave": 2}


def _stack(rows):
    shape = np.broadcast(*[v for r in rows for v in r]).shape
    return np.stack([np.stack([np.broadcast_to(v, shape) for v in r], -1) for r in rows], -2)


def phase(law, S, rho, x, w):
    """``beta x`` (bending) or ``kappa x`` (wave); no omega^2 formed."""
    w = np.asarray(w, float)
    if law == "bending":
        return x * (rho ** 0.25 / S ** 0.25) * np.sqrt(w)
    return x * (np.sqrt(rho) / np.sqrt(S)) * w


def transfer(law, S, rho, x, w):
    """Transfer matrices from a piece's input to distance ``x``: ``shape + (n, n)``.

    Exact and continuous at ``omega = 0`` and ``x = 0`` (power series of the beam functions
    for ``lambda <= 4``, ``sinc`` for the wave law).
    """
    w = np.asarray(w, float)
    x = np.asarray(x, float)
    if law == "bending":
        mu = rho * w**2 / S * x**4                              # lambda^4
        s0, s1, s2, s3, _ = beam_functions(mu**0.25)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = np.where(x > 0, 1.0 / np.where(x > 0, x, 1.0), 0.0)
        out = np.empty(np.broadcast(s0, x, S).shape + (4, 4))      # entries in place
        out[..., 0, 0] = out[..., 1, 1] = out[..., 2, 2] = out[..., 3, 3] = s0
        out[..., 0, 1] = out[..., 2, 3] = x * s1
        out[..., 0, 2] = out[..., 1, 3] = x**2 * s2 / S
        out[..., 0, 3] = x**3 * s3 / S
        out[..., 1, 0] = out[..., 3, 2] = mu * s3 * xi
        out[..., 1, 2] = x * s1 / S
        out[..., 2, 0] = out[..., 3, 1] = S * mu * s2 * xi**2
        out[..., 2, 1] = S * mu * s3 * xi
        out[..., 3, 0] = S * mu * s1 * xi**3
        return out
    kx = w * np.sqrt(rho / S) * x
    sinc = np.sinc(kx / np.pi)                                  # sin(kx)/(kx), 1 at kx = 0
    c = np.cos(kx)
    return _stack([[c, -x * sinc / S], [rho * w**2 * x * sinc, c]])


def load_state(law, S, rho, x, w):
    """State at ``x`` caused by a unit distributed load from a zero input state: ``shape + (n,)``.

    Bending ``[x^4 s4/S, x^3 s3/S, x^2 s2, x s1]``; wave ``[-(1 - cos kx)/(S k^2), sin(kx)/k]``
    (with sinc, exact at omega = 0).
    """
    w = np.asarray(w, float)
    x = np.asarray(x, float)
    if law == "bending":
        lam = (rho * w**2 / S) ** 0.25 * x
        _, s1, s2, s3, s4 = beam_functions(lam)
        out = [x**4 * s4 / S, x**3 * s3 / S, x**2 * s2, x * s1]
    else:
        kx = w * np.sqrt(rho / S) * x
        out = [-0.5 * x**2 * np.sinc(kx / (2 * np.pi)) ** 2 / S, x * np.sinc(kx / np.pi)]
    shape = np.broadcast(*out).shape
    return np.stack([np.broadcast_to(v, shape) for v in out], -1)


def stiffness(law, S, ell, lam):
    """Exact dynamic stiffness of pieces of length ``ell`` at frequency parameter ``lam``.

    Bending: DOFs ``[v_I, theta_I, v_O, theta_O]`` (4 x 4); wave: ``[u_I, u_O]`` (2 x 2).
    Shape ``lam.shape + (m, m)``.  Finite only below the first clamped-clamped frequency of
    the piece (``lambda < 4.73`` bending, ``< pi`` wave): callers cut members so.
    """
    from .dynamic_stiffness import beam_stiffness_entries

    if law == "bending":
        k11, k12, k13, k14, k22, k24, _ = beam_stiffness_entries(lam)
        a3, a2, a1 = S / ell**3, S / ell**2, S / ell
        A, B, C, D, E, F = k11 * a3, k12 * a2, k13 * a3, k14 * a2, k22 * a1, k24 * a1
        out = np.empty(np.broadcast(A, B).shape + (4, 4))           # entries in place
        out[..., 0, 0] = out[..., 2, 2] = A
        out[..., 0, 1] = out[..., 1, 0] = B
        out[..., 2, 3] = out[..., 3, 2] = -B
        out[..., 0, 2] = out[..., 2, 0] = C
        out[..., 0, 3] = out[..., 3, 0] = D
        out[..., 1, 2] = out[..., 2, 1] = -D
        out[..., 1, 1] = out[..., 3, 3] = E
        out[..., 1, 3] = out[..., 3, 1] = F
        return out
    f = S / (ell * np.sinc(lam / np.pi))
    c = np.cos(lam)
    return _stack([[f * c, -f], [-f, f * c]])


def clamped_count(law, lam):
    """Natural frequencies of a piece clamped at both ends strictly below ``lam``: ``lam.shape``.

    Bending ``i - [1 - (-1)^i sgn(1 - cosh lam cos lam)] / 2`` with ``i = floor(lam / pi)``;
    wave: the number of ``n pi`` strictly below ``lam``, on which side of the nearest ``n pi``
    decided by the sign of the same ``sin(pi x)``, ``x = lam / pi``, that :func:`stiffness`
    divides by (``np.sinc``), so at a pole the two agree (the count stays exact there).
    """
    from .dynamic_stiffness import beam_stiffness_entries

    if law == "bending":
        i = np.floor(lam / np.pi)
        d = beam_stiffness_entries(lam)[-1]
        sg = np.where(d >= 0, 1.0, -1.0)
        return i - (1 - (-1.0) ** i * sg) / 2
    x = lam / np.pi
    n = np.round(x)
    return np.where((-1.0) ** n * np.sin(np.pi * x) > 0, n, np.maximum(n - 1, 0))


def rigid_forces(law, S, ell, lam):
    """End forces of pieces moved rigidly, exact to rounding relative to themselves.

    Bending: ``(ft, fr)``, the forces on ``[v_I, theta_I, v_O, theta_O]`` of the translation
    ``v = 1`` and of the rotation ``theta = 1`` about the input, each ``lam.shape + (4,)``;
    wave: ``(ft,)`` of the translation ``u = 1`` (``lam.shape + (2,)``).  All ``O(lambda^4)``
    and exactly zero at ``omega = 0``.
    """
    from .dynamic_stiffness import beam_rigid_forces, wave_rigid_force

    if law == "bending":
        t0, t1, r0, r1, r2, r3 = beam_rigid_forces(lam)
        ft = np.stack([t0 / ell**3, t1 / ell**2, t0 / ell**3, -t1 / ell**2], -1) * S[..., None]
        fr = np.stack([r0 / ell**2, r1 / ell, r2 / ell**2, r3 / ell], -1) * S[..., None]
        return ft, fr
    f = wave_rigid_force(lam) * S / ell
    return (np.stack([f, f], -1),)


def fem_matrices(law, S, rho, l):
    """Finite-element stiffness and consistent mass of one element of length ``l``:
    Hermite cubic (bending, DOFs ``[v_I, theta_I, v_O, theta_O]``) or linear (wave)."""
    if law == "bending":
        k = S / l**3 * np.array([[12.0, 6 * l, -12.0, 6 * l], [6 * l, 4 * l * l, -6 * l, 2 * l * l],
                                 [-12.0, -6 * l, 12.0, -6 * l], [6 * l, 2 * l * l, -6 * l, 4 * l * l]])
        m = rho * l / 420 * np.array([[156.0, 22 * l, 54.0, -13 * l], [22 * l, 4 * l * l, 13 * l, -3 * l * l],
                                      [54.0, 13 * l, 156.0, -22 * l], [-13 * l, -3 * l * l, -22 * l, 4 * l * l]])
        return k, m
    return S / l * np.array([[1.0, -1.0], [-1.0, 1.0]]), rho * l / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])


def scale(law, S, rho, w, ltot):
    """State scales ``sigma`` (``z_scaled = sigma z``) of the multiple-shooting equations.

    With the smooth wavelength ``beta = (rho w^2/S + ltot^-4)^(1/4)`` (bending:
    ``[1, 1/beta, 1/(S beta^2), 1/(S beta^3)]``) or ``kappa = (rho w^2/S + ltot^-2)^(1/2)``
    (wave: ``[1, 1/(S kappa)]``), analytic in ``w``.  Shape ``w.shape + (n,)``.
    """
    w = np.asarray(w, float)
    one = np.ones_like(w)
    if law == "bending":
        beta = (rho * w**2 / S + ltot**-4.0) ** 0.25
        return np.stack([one, 1 / beta, 1 / (S * beta**2), 1 / (S * beta**3)], -1)
    kap = np.sqrt(w**2 * rho / S + ltot**-2.0)
    return np.stack([one, 1 / (S * kap)], -1)
