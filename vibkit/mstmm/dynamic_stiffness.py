r"""Exact dynamic stiffness of beam, rod and shaft members, and their end forces under a rigid
motion, evaluated without cancellation at every frequency (used by the frequency count).

Beam member (DOFs ``[Y_I, Theta_I, Y_O, Theta_O]``, forces on the member ``[Q_I, -M_I, -Q_O,
M_O]``), ``lambda = beta l``::

    K = EI [[ k11/l^3,  k12/l^2,  k13/l^3,  k14/l^2],
            [ k12/l^2,  k22/l,   -k14/l^2,  k24/l  ],
            [ k13/l^3, -k14/l^2,  k11/l^3, -k12/l^2],
            [ k14/l^2,  k24/l,   -k12/l^2,  k22/l  ]]

(``12, 6, -12, 6, 4, 2`` at ``lambda = 0``).  A rigid motion of the member, translation
``t = [1, 0, 1, 0]`` or rotation about its input ``rho = [0, 1, l, 1]``, stores no strain
energy, so ``K(0) t = K(0) rho = 0`` and ``K(omega) t, K(omega) rho = O(lambda^4)``: the
inertia forces of the moving member.  Formed from the entries they would be differences of
O(1) numbers (rounding ``~eps * EI / l^3`` however small ``omega`` is); here they come from
their own power series (every term proportional to ``lambda^4``), so they are exact to
rounding *relative to themselves* and exactly zero at ``omega = 0``.

Rod or shaft (``S = EA`` or ``GJ``, ``theta = kappa l``): ``K = S/(l sinc theta) [[cos
theta, -1], [-1, cos theta]]`` and ``K [1, 1] = -(S/l) (theta^2 / 2) sinc^2(theta/2) /
sinc(theta) [1, 1]`` (``1 - cos theta = 2 sin^2(theta/2)``, no cancellation).

Examples
--------
>>> import numpy as np
>>> t0, t1, r0, r1, r2, r3 = beam_rigid_forces(np.array([0.0, 1e-4]))
>>> print(t0[0], r1[0])                          # exactly zero at rest
0.0 0.0
>>> print(f"{t0[1]:.12e}")          # K t ~ -omega^2 rhoA l / 2: half the mass at each end
-5.000000000000e-17
"""

from __future__ import annotations

from fractions import Fraction
from math import factorial

import numpy as np

from ..errors import ModelError
from .elements import Beam, Rod, Shaft

__all__ = ["beam_stiffness_entries", "beam_rigid_forces", "wave_rigid_force"]

#: lambda up to which the beam functions use their power series.
SERIES_MAX = 2.0
_NT = 12


def _coefficients(term) -> np.ndarray:
    """Series coefficients ``term(k)`` (exact rationals) for k = 0 .. _NT-1, as floats."""
    return np.array([float(term(k)) for k in range(_NT)])


def _horner(coef: np.ndarray, mu: np.ndarray) -> np.ndarray:
    out = np.full(mu.shape, coef[-1])
    for c in coef[-2::-1]:
        out = out * mu + c
    return out


def _f(n: int) -> Fraction:
    return Fraction(1, factorial(n))


_ALT = {j: _coefficients(lambda k, j=j: (-4) ** k * _f(4 * k + j)) for j in range(1, 5)}
_POS = {j: _coefficients(lambda k, j=j: _f(4 * k + j)) for j in range(1, 4)}
# rigid-motion combinations: 2 c4 (k11 + k13), 2 c4 (k12 - k14) and the rows of 2 c4 K rho
# (l-scaled), each series starting at mu^1 (the mu^0 terms cancel exactly)
_RIGID = {
    "t0": _coefficients(lambda k: ((-4) ** k - 1) * _f(4 * k + 1)),
    "t1": _coefficients(lambda k: ((-4) ** k - 1) * _f(4 * k + 2)),
    "r0": _coefficients(lambda k: ((-4) ** k + 1) * _f(4 * k + 2) - _f(4 * k + 1)),
    "r1": _coefficients(lambda k: (2 * (-4) ** k + 1) * _f(4 * k + 3) - _f(4 * k + 2)),
    "r2": _coefficients(lambda k: (-4) ** k * _f(4 * k + 1) - ((-4) ** k + 1) * _f(4 * k + 2)),
    "r3": _coefficients(lambda k: (2 * (-4) ** k + 1) * _f(4 * k + 3) - (-4) ** k * _f(4 * k + 2)),
}


def beam_stiffness_entries(lam):
    """Dimensionless dynamic-stiffness functions of a beam member, stable for every lambda.

    Returns ``(k11, k12, k13, k14, k22, k24, d)`` (module docstring) and ``d`` of the sign
    of ``1 - cosh(lambda) cos(lambda)``.  Power series below ``lambda = 2``; beyond, every
    closed form is divided by ``cosh(lambda)`` so nothing overflows.
    """
    lam = np.asarray(lam, dtype=float)
    small = lam <= SERIES_MAX
    mu = np.where(small, lam, 0.0) ** 4
    c4 = _horner(_ALT[4], mu)
    out_s = (_horner(_ALT[1], mu) / (2 * c4), _horner(_ALT[2], mu) / (2 * c4),
             -_horner(_POS[1], mu) / (2 * c4), _horner(_POS[2], mu) / (2 * c4),
             _horner(_ALT[3], mu) / c4, _horner(_POS[3], mu) / (2 * c4), c4)
    if np.all(small):
        return out_s
    L = np.where(small, 3.0, lam)
    c, s, th = np.cos(L), np.sin(L), np.tanh(L)
    e = np.exp(-L)
    sech = 2 * e / (1 + e * e)
    D = sech - c
    L2, L3 = L * L, L * L * L
    out_l = (L3 * (c * th + s) / D, L2 * s * th / D, -L3 * (s * sech + th) / D,
             L2 * (1 - c * sech) / D, L * (s - c * th) / D, L * (th - s * sech) / D, D)
    return tuple(np.where(small, a, b) for a, b in zip(out_s, out_l))


def beam_rigid_forces(lam):
    """End forces of a beam member moved rigidly, dimensionless: ``(t0, t1, r0, r1, r2, r3)``.

    ``K t = EI/l^3 [t0, t1 l, t0, -t1 l]`` (translation ``t = [1, 0, 1, 0]``) and
    ``K rho = EI [r0/l^2, r1/l, r2/l^2, r3/l]`` (rotation about the input, ``rho = [0, 1, l,
    1]``); every function is ``O(lambda^4)`` and exactly 0 at ``lambda = 0``.
    """
    lam = np.asarray(lam, dtype=float)
    small = lam <= SERIES_MAX
    mu = np.where(small, lam, 0.0) ** 4
    two_c4 = 2 * _horner(_ALT[4], mu)
    out_s = tuple(mu * _horner(_RIGID[k][1:], mu) / two_c4 for k in ("t0", "t1", "r0", "r1", "r2", "r3"))
    if np.all(small):
        return out_s
    k11, k12, k13, k14, k22, k24, _ = beam_stiffness_entries(np.where(small, 3.0, lam))
    out_l = (k11 + k13, k12 - k14, k12 + k13 + k14, k22 - k14 + k24, k11 - k12 - k14, k24 - k12 + k22)
    return tuple(np.where(small, a, b) for a, b in zip(out_s, out_l))


def wave_rigid_force(theta):
    """``(l / S) K [1, 1]`` of a rod or shaft member: ``-(theta^2/2) sinc^2(theta/2) / sinc(theta)``."""
    theta = np.asarray(theta, dtype=float)
    return -0.5 * theta**2 * np.sinc(theta / (2 * np.pi)) ** 2 / np.sinc(theta / np.pi)


def member_params(e):
    """(stiffness, mass per length) of a Beam, Rod or Shaft."""
    return (stiff_param(e), mass_param(e))


def stiff_param(e):
    """EI, EA or GJ."""
    return e.EI if isinstance(e, Beam) else (e.EA if isinstance(e, Rod) else e.GJ)


def mass_param(e):
    """rhoA or rhoJ."""
    return e.rhoJ if isinstance(e, Shaft) else e.rhoA


def design_lambda(e, w):
    """beta L or kappa L of a member at frequency w."""
    if isinstance(e, Beam):
        return (e.rhoA * w * w / e.EI) ** 0.25 * e.L
    return w * np.sqrt(mass_param(e) / stiff_param(e)) * e.L


def check_piece_range(chain, pieces, S, ell, nc):
    """Member stiffnesses EI/l^3 (EA/l, GJ/l) of the pieces must be normal doubles."""
    power = 3 if nc == 2 else 1
    lg = np.log10(S) - power * np.log10(ell)
    bad = (lg > 300) | (lg < -300)
    if bad.any():
        j = pieces[int(np.flatnonzero(bad)[0])][0]
        e = chain.elements[j]
        what = "EI/L^3" if nc == 2 else ("EA/L" if isinstance(e, Rod) else "GJ/L")
        raise ModelError(
            f"element {j} ({type(e).__name__}): its stiffness {what} = 10^{lg[bad][0]:.0f} is "
            "outside the range double precision can work with (10^-300 .. 10^300); express "
            "the chain's lengths, masses and times in other units")
