"""High-precision reference for MSTMM chains: the plain characteristic determinant
``det U_all[B, A]`` evaluated with mpmath at 60 digits, from the closed-form element
matrices (Rui Xiaoting et al., *Transfer Matrix Method for Multibody Systems*, chapter 3;
the sign conventions of vibkit.mstmm.elements), written here independently of vibkit's
numerics.  At 60 digits the determinant's loss of ``2 lambda / ln 10`` digits is harmless for
lambda <= 40, and soft springs (1e-14) or stiff joints (1e12) lose nothing.

Only chains without Support elements (a support has no transfer matrix).
"""

from __future__ import annotations

from mpmath import cos, cosh, findroot, matrix, mp, mpf, sin, sinh, sqrt

from vibkit import mstmm as tm

DPS = 60
_ZERO = {"transverse": {"clamped": (0, 1), "pinned": (0, 2), "free": (2, 3), "sliding": (1, 3)},
         "longitudinal": {"clamped": (0,), "free": (1,)}, "torsional": {"clamped": (0,), "free": (1,)}}


def _eye(s):
    return matrix([[mpf(1) if i == j else mpf(0) for j in range(s)] for i in range(s)])


def transfer(e, w, kind):
    """Transfer matrix of one element at angular frequency ``w`` (mpf)."""
    s = 4 if kind == "transverse" else 2
    U = _eye(s)
    w2 = w * w
    if isinstance(e, tm.Beam):
        EI, rA, L = mpf(e.EI), mpf(e.rhoA), mpf(e.L)
        b = (rA * w2 / EI) ** mpf(0.25)
        lam = b * L
        if lam == 0:
            return matrix([[1, L, L**2 / (2 * EI), L**3 / (6 * EI)], [0, 1, L / EI, L**2 / (2 * EI)],
                           [0, 0, 1, L], [0, 0, 0, 1]])
        S, T = (cosh(lam) + cos(lam)) / 2, (sinh(lam) + sin(lam)) / 2
        Uu, V = (cosh(lam) - cos(lam)) / 2, (sinh(lam) - sin(lam)) / 2
        return matrix([[S, T / b, Uu / (EI * b**2), V / (EI * b**3)],
                       [b * V, S, T / (EI * b), Uu / (EI * b**2)],
                       [EI * b**2 * Uu, EI * b * V, S, T / b],
                       [EI * b**3 * T, EI * b**2 * Uu, b * V, S]])
    if isinstance(e, (tm.Rod, tm.Shaft)):
        S_, rho = (mpf(e.EA), mpf(e.rhoA)) if isinstance(e, tm.Rod) else (mpf(e.GJ), mpf(e.rhoJ))
        L = mpf(e.L)
        k = w * sqrt(rho / S_)
        if k == 0:
            return matrix([[1, -L / S_], [0, 1]])
        return matrix([[cos(k * L), -sin(k * L) / (S_ * k)], [S_ * k * sin(k * L), cos(k * L)]])
    if isinstance(e, tm.LumpedMass):
        U[s - 1, 0] = mpf(e.m) * w2
        if s == 4:
            U[2, 1] = -mpf(e.J) * w2
        return U
    if isinstance(e, tm.Disk):
        U[1, 0] = mpf(e.J) * w2
        return U
    if isinstance(e, tm.Spring):
        U[0, s - 1] = -1 / mpf(e.k)
        return U
    if isinstance(e, tm.RotationalSpring):
        if s == 4:
            U[1, 2] = 1 / mpf(e.k)
        else:
            U[0, 1] = -1 / mpf(e.k)
        return U
    if isinstance(e, tm.GroundSpring):
        U[s - 1, 0] = -mpf(e.k)
        return U
    if isinstance(e, tm.RigidBody):
        m, J, L, a = mpf(e.m), mpf(e.J), mpf(e.L), mpf(e.a)
        U[0, 1] = L
        U[2, 3] = L
        U[3, 0] = m * w2
        U[3, 1] = m * a * w2
        U[2, 0] = (L - a) * m * w2
        U[2, 1] = (L - a) * a * m * w2 - J * w2
        return U
    raise TypeError(f"no reference transfer matrix for {type(e).__name__}")


def determinant(chain, w):
    """``det U_all[B, A]`` at ``w`` (converted to mpf), at DPS digits."""
    with mp.workdps(DPS):
        w = mpf(w)
        s = 4 if chain.kind == "transverse" else 2
        U = _eye(s)
        for e in chain.elements:
            U = transfer(e, w, chain.kind) * U
        zl = _ZERO[chain.kind][chain.left]
        A = [i for i in range(s) if i not in zl]
        B = list(_ZERO[chain.kind][chain.right])
        sub = matrix([[U[i, j] for j in A] for i in B])
        return mp.det(sub)


def root(chain, guess):
    """The root of the determinant nearest to ``guess`` [rad/s] (secant, DPS digits), as float."""
    with mp.workdps(DPS):
        g = mpf(guess)
        return float(findroot(lambda w: determinant(chain, w), (g * (1 - mpf(10) ** -6),
                                                                 g * (1 + mpf(10) ** -6)),
                              solver="secant", tol=mpf(10) ** (-2 * DPS // 3)))


def sign_changes(chain, grid):
    """Number of sign changes of the determinant on an increasing grid of frequencies."""
    vals = [determinant(chain, w) for w in grid]
    return sum(1 for a, b in zip(vals[:-1], vals[1:]) if a * b < 0)
