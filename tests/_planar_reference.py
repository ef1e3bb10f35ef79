"""Independent high-precision references for in-plane (planar) vibration of frames and rigid
bodies, written from first principles and without vibkit (the planar MSTMM kind is tested
against them).

Conventions.  Global axes x, y; every displacement and force in global axes; each joint has
the three degrees of freedom (X, Y, Theta), Theta counter-clockwise.  A member is a uniform
Euler-Bernoulli beam with axial stiffness (EI [N m^2], EA [N], rhoA [kg/m], L [m]); its axis
makes the angle ``angle`` [rad] counter-clockwise with global x and runs from its input joint to
its output joint.  Rotary inertia of the cross-section is ignored; rhoA is the mass per length
for axial and transverse motion alike.  Boundaries at an end joint: "clamped" (X = Y = Theta =
0), "pinned" (X = Y = 0), "free".

Numbers may be given as int, float, str, mpf or sympy expressions (``sympy.pi / 2``); a float
is read as its shortest decimal text (0.8 means 8/10), so that the references are exact for the
decimal data a test writes.

Contents
* member_dynamic_stiffness_mp: the exact 6x6 dynamic stiffness of a member (rod + beam
  functions, rotated).
* frame_frequencies_mp: natural frequencies of a serial frame by the exact dynamic stiffness,
  every root bracketed by the Wittrick-Williams count (Wittrick & Williams, Q. J. Mech. Appl.
  Math. 24 (1971) 263).
* Reference systems returning (description, data, frequencies): straight_cantilever,
  l_frame, portal_frame, rigid_body_reference; rigid_body_lagrange (Lagrange model of a rigid
  body on springs); l_frame_castigliano (statics by Castigliano's theorem).
* frame_fem / FrameFEM: a planar frame FEM in numpy (Hermite bending, linear or quadratic
  axial, consistent mass), the second method of the tests.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import scipy.linalg
import sympy as sp
from mpmath import cos, cosh, findroot, mp, mpf, sin, sinh, sqrt

BOUNDARIES = ("clamped", "pinned", "free")
_FIXED = {"clamped": (0, 1, 2), "pinned": (0, 1), "free": ()}


def _num(x):
    """An mpf at the current precision from int, float (decimal text), str, mpf or sympy."""
    if isinstance(x, sp.Basic):
        return mpf(str(sp.N(x, mp.dps + 5)))
    if isinstance(x, float):
        return mpf(repr(x))
    return mpf(x)


def _check_chain(members, boundaries, joint_mass=None):
    """One check of the chain arguments for the exact solver and the FEM (clear messages)."""
    if not members:
        raise ValueError("members: expected at least one member, found none")
    for i, d in enumerate(members):
        missing = [k for k in ("EI", "EA", "rhoA", "L", "angle") if k not in d]
        if missing:
            raise ValueError(f"members[{i}]: expected keys EI, EA, rhoA, L, angle, missing {missing}")
    if len(boundaries) != 2 or any(b not in BOUNDARIES for b in boundaries):
        raise ValueError(f"boundaries: expected (left, right) from {BOUNDARIES}, found {boundaries!r}")
    bad = [j for j in (joint_mass or {}) if not 0 <= j <= len(members)]
    if bad:
        raise ValueError(f"joint_mass: expected joints 0..{len(members)}, found {bad}")


def _rat(x):
    """An exact sympy number (floats read as their decimal text)."""
    return sp.Rational(repr(x)) if isinstance(x, float) else sp.nsimplify(x, rational=False)


# --------------------------------------------------------------------------- members
def _static_local(EI, EA, L):
    """Static 6x6 frame element stiffness in member axes [u, v, theta] x 2 (textbook)."""
    a, b = EA / L, EI / L**3
    return _assemble_local(a, -a, [[12 * b, 6 * L * b, -12 * b, 6 * L * b],
                                   [6 * L * b, 4 * L**2 * b, -6 * L * b, 2 * L**2 * b],
                                   [-12 * b, -6 * L * b, 12 * b, -6 * L * b],
                                   [6 * L * b, 2 * L**2 * b, -6 * L * b, 4 * L**2 * b]])


def _assemble_local(a11, a12, vb):
    """6x6 list of rows from the axial entries (a11 = a22, a12) and the 4x4 bending block."""
    K = [[mpf(0)] * 6 for _ in range(6)]
    K[0][0] = K[3][3] = a11
    K[0][3] = K[3][0] = a12
    idx = (1, 2, 4, 5)
    for i in range(4):
        for j in range(4):
            K[idx[i]][idx[j]] = vb[i][j]
    return K


def _local_dynamic(EI, EA, rhoA, L, w):
    """Exact dynamic stiffness in member axes (6x6 list): end forces [N_I, V_I, M_I, N_O, V_O,
    M_O] applied to the member, as function of [u_I, v_I, th_I, u_O, v_O, th_O] (mpf, w >= 0).

    Axial: u'' + kappa^2 u = 0, kappa = w sqrt(rhoA/EA), end forces N_I = -EA u'(0),
    N_O = EA u'(L): K = EA kappa / sin(kappa L) [[cos, -1], [-1, cos]].
    Bending: EI v'''' = rhoA w^2 v, beta^4 = rhoA w^2 / EI, v = a cos + b sin + c cosh + d sinh
    (beta x); end forces V_I = EI v'''(0), M_I = -EI v''(0), V_O = -EI v'''(L), M_O = EI v''(L)
    (the boundary terms of the virtual work).  Eliminating a..d gives, with lam = beta L,
    c, s, C, S = cos, sin, cosh, sinh (lam) and D = 1 - c C, the classic functions below.
    """
    if w == 0:
        return _static_local(EI, EA, L)
    kL = w * sqrt(rhoA / EA) * L
    f = EA * kL / (L * sin(kL))
    beta = sqrt(sqrt(rhoA * w**2 / EI))
    lam = beta * L
    c, s, C, S = cos(lam), sin(lam), cosh(lam), sinh(lam)
    D = 1 - c * C
    k11 = EI * beta**3 * (s * C + c * S) / D
    k12 = EI * beta**2 * s * S / D
    k13 = -EI * beta**3 * (S + s) / D
    k14 = EI * beta**2 * (C - c) / D
    k22 = EI * beta * (s * C - c * S) / D
    k24 = EI * beta * (S - s) / D
    return _assemble_local(f * cos(kL), -f, [[k11, k12, k13, k14], [k12, k22, -k14, k24],
                                             [k13, -k14, k11, -k12], [k14, k24, -k12, k22]])


def _rotate(Kl, c, s):
    """T^T Kl T for T = blockdiag(R, 1, R, 1), R = [[c, s], [-s, c]] (local = T global)."""
    cols = [((0, c), (1, -s)), ((0, s), (1, c)), ((2, 1),)]     # nonzeros of R, by column
    KT = [[sum(Kl[i][3 * (j // 3) + r] * v for r, v in cols[j % 3]) for j in range(6)]
          for i in range(6)]                                      # Kl T
    return [[sum(v * KT[3 * (i // 3) + r][j] for r, v in cols[i % 3]) for j in range(6)]
            for i in range(6)]                                    # T^T (Kl T)


def _extra_digits(EI, rhoA, L, w):
    """Digits lost to cancellation in D = 1 - cos cosh ~ lam^4/6 and s C - c S ~ 2 lam^3/3."""
    lam = float(L * (float(rhoA) * float(w) ** 2 / float(EI)) ** 0.25) if w else 1.0
    return 10 + (int(4 * math.log10(1 / lam)) if 0 < lam < 1 else 0)


def member_dynamic_stiffness_mp(EI, EA, rhoA, L, angle, omega, dps=30):
    """Exact 6x6 dynamic stiffness of a member in global axes at angular frequency omega.

    Rows: end forces [Fx_I, Fy_I, M_I, Fx_O, Fy_O, M_O] applied to the member; columns: end
    displacements [X_I, Y_I, Theta_I, X_O, Y_O, Theta_O].  K = T^T K_local T (T: direction
    cosines of ``angle``).  Computed with the extra digits that the small-lam cancellation
    needs, returned as an mpmath matrix of dps-digit accuracy (work with it at mp.dps >= dps:
    mpmath rounds to the current precision, also in K.T).
    """
    with mp.workdps(dps):
        args = [_num(v) for v in (EI, EA, rhoA, L, omega)]
    with mp.workdps(dps + _extra_digits(args[0], args[2], args[3], args[4])):
        EI, EA, rhoA, L, w, a = [_num(v) for v in (EI, EA, rhoA, L, omega, angle)]
        return mp.matrix(_rotate(_local_dynamic(EI, EA, rhoA, L, w), cos(a), sin(a)))


def bending_cc_count(lam):
    """Clamped-clamped beam frequencies strictly below lam = beta L (Wittrick-Williams J_m)."""
    i = int(mp.floor(lam / mp.pi))
    sg = mp.sign(1 - cosh(lam) * cos(lam))
    return i - int((1 - (-1) ** i * sg) / 2)


def axial_cc_count(kL):
    """Fixed-fixed rod frequencies n pi strictly below kL."""
    return int(mp.ceil(kL / mp.pi)) - 1 if kL > 0 else 0


# --------------------------------------------------------------------------- frames
class _Frame:
    """A serial chain joint0 - member0 - joint1 - ... parsed at the current precision."""

    def __init__(self, members, boundaries, joint_mass):
        _check_chain(members, boundaries, joint_mass)
        left, right = boundaries
        self.m = [{k: _num(d[k]) for k in ("EI", "EA", "rhoA", "L", "angle")} for d in members]
        self.cs = [(cos(d["angle"]), sin(d["angle"])) for d in self.m]
        nj = len(members) + 1
        self.mass = {int(j): (_num(mj), _num(Jj)) for j, (mj, Jj) in (joint_mass or {}).items()}
        fixed = {3 * 0 + i for i in _FIXED[left]} | {3 * (nj - 1) + i for i in _FIXED[right]}
        self.free = [i for i in range(3 * nj) if i not in fixed]
        self.pos = {i: k for k, i in enumerate(self.free)}
        self.n_rigid = self._rigid_modes(left, right)

    def _rigid_modes(self, left, right):
        """Rigid-body modes of the whole chain, decided by the boundaries (structure)."""
        if "clamped" in (left, right):
            return 0
        if (left, right) == ("free", "free"):
            return 3
        if "free" in (left, right):
            return 1
        x = sum(d["L"] * cos(d["angle"]) for d in self.m)     # pinned-pinned: a rotation
        y = sum(d["L"] * sin(d["angle"]) for d in self.m)     # is free only if both pins
        span = sum(d["L"] for d in self.m)                    # are at the same point
        return 1 if sqrt(x * x + y * y) <= span * mpf(10) ** (-mp.dps + 5) else 0

    def stiffness(self, w):
        """Dynamic stiffness of the free joint DOFs (list of rows) and the clamped-clamped
        count J0 of the members (axial and bending)."""
        n = len(self.free)
        K = [[mpf(0)] * n for _ in range(n)]
        J0 = 0
        for e, (d, (c, s)) in enumerate(zip(self.m, self.cs)):
            Ke = _rotate(_local_dynamic(d["EI"], d["EA"], d["rhoA"], d["L"], w), c, s)
            dofs = [3 * e + i for i in range(6)]
            for a, ga in enumerate(dofs):
                if ga in self.pos:
                    for b, gb in enumerate(dofs):
                        if gb in self.pos:
                            K[self.pos[ga]][self.pos[gb]] += Ke[a][b]
            if w > 0:
                J0 += bending_cc_count(d["L"] * sqrt(sqrt(d["rhoA"] * w**2 / d["EI"])))
                J0 += axial_cc_count(w * sqrt(d["rhoA"] / d["EA"]) * d["L"])
        for j, (mj, Jj) in self.mass.items():
            for i, v in zip(range(3), (mj, mj, Jj)):
                if 3 * j + i in self.pos:
                    K[self.pos[3 * j + i]][self.pos[3 * j + i]] -= w**2 * v
        return K, J0

    def count(self, w):
        """Wittrick-Williams: number of natural frequencies strictly below w (> 0)."""
        K, J0 = self.stiffness(w)
        return J0 + negative_eigenvalues(K)

    def poles(self, a, b):
        """Clamped-clamped member frequencies in (a, b): where K(w) has poles."""
        out = []
        for d in self.m:
            c_ax = sqrt(d["EA"] / d["rhoA"]) / d["L"]
            n = int(mp.floor(a / (mp.pi * c_ax)))
            while (n + 1) * mp.pi * c_ax < b:
                n += 1
                if n * mp.pi * c_ax > a:
                    out.append(n * mp.pi * c_ax)
            c_b = sqrt(d["EI"] / d["rhoA"]) / d["L"] ** 2
            k = max(1, int(mp.floor(sqrt(a / c_b) / mp.pi)) - 1)
            while True:
                lam = clamped_lambda(k, mp.dps)
                k += 1
                if lam**2 * c_b >= b:
                    break
                if lam**2 * c_b > a:
                    out.append(lam**2 * c_b)
        return sorted(out)


@functools.lru_cache(maxsize=None)
def clamped_lambda(k, dps):
    """k-th root of 1 - cos(lam) cosh(lam) = 0 (clamped-clamped beam), k >= 1, dps digits."""
    with mp.workdps(dps):
        return findroot(lambda x: 1 - cos(x) * cosh(x), (k + mpf(1) / 2) * mp.pi)


def frame_count_mp(members, boundaries, omega, dps=30, joint_mass=None):
    """Wittrick-Williams count of the frame: natural frequencies strictly below omega > 0."""
    with mp.workdps(dps + 10):
        return _Frame(members, boundaries, joint_mass).count(_num(omega))


def negative_eigenvalues(K):
    """Number of negative eigenvalues of a real symmetric matrix (mp matrix or list of rows of
    mpf): the signs of the LDL^T pivots (Sylvester's law of inertia); a pivot below
    1e-(dps-5) of the largest entry falls back to the eigenvalues (mp.eigsy)."""
    A0 = K.tolist() if isinstance(K, mp.matrix) else K
    A = [list(r) for r in A0]
    n = len(A)
    if n == 0:
        return 0
    tiny = max(abs(v) for r in A for v in r) * mpf(10) ** (-mp.dps + 5)
    neg = 0
    for k in range(n):
        p = A[k][k]
        if abs(p) <= tiny:
            return sum(1 for e in mp.eigsy(mp.matrix(A0), eigvals_only=True) if e < 0)
        neg += p < 0
        for i in range(k + 1, n):
            f = A[i][k] / p
            for j in range(k + 1, n):
                A[i][j] -= f * A[k][j]
    return neg


def frame_frequencies_mp(members, boundaries, n, dps=30, joint_mass=None):
    """Lowest ``n`` natural frequencies [rad/s] of a serial planar frame, as mpf.

    members: list of dicts {EI, EA, rhoA, L, angle}; joint j joins member j-1 and member j;
    boundaries = (left, right) at joint 0 and joint len(members); joint_mass = {j: (m, J)}.
    Exact dynamic stiffness of the free joint DOFs; every root bracketed by the Wittrick-
    Williams count J(w) = J0(w) + s{K(w)} (so modes with every joint at rest are found too),
    isolated by bisection on the count, then refined by a bracketing secant on det K (or, when
    a member's clamped-clamped frequency lies in the bracket, taken as that frequency if the
    count jumps there).  Each root is finally verified: J(r (1 - d)) < k <= J(r (1 + d)) with
    d = 10^-(dps - 10).  Rigid-body modes (0 rad/s, decided by the boundaries) come first.
    """
    work = dps + 10
    with mp.workdps(work):
        fr = _Frame(members, boundaries, joint_mass)
        out = [mpf(0)] * min(n, fr.n_rigid)
        scale = min(min(sqrt(d["EI"] / d["rhoA"]) / d["L"] ** 2, sqrt(d["EA"] / d["rhoA"]) / d["L"])
                    for d in fr.m)
        samples = {mpf(0): fr.n_rigid}
        hi = scale
        while fr.count(hi) < n:
            hi *= 2
        samples[hi] = fr.count(hi)
        for k in range(fr.n_rigid + 1, n + 1):
            out.append(_root(fr, k, samples, dps))
    with mp.workdps(dps):
        return [+r for r in out]


def _bracket(samples, k):
    lo = max(w for w, J in samples.items() if J < k)
    hi = min(w for w, J in samples.items() if J >= k)
    return lo, hi


def _bisect(fr, k, samples, rel, isolate=False):
    """Bisect on the count until the bracket of root k is narrower than rel (relative) and,
    with isolate, holds root k alone (or is narrower than 1e-8: a (nearly) repeated root)."""
    lo, hi = _bracket(samples, k)
    while hi - lo > rel * hi or (isolate and samples[hi] - samples[lo] > 1
                                 and hi - lo > mpf(10) ** -8 * hi):
        mid = (lo + hi) / 2
        samples[mid] = fr.count(mid)
        lo, hi = _bracket(samples, k)
    return lo, hi


def _jumps(fr, r, k, dps):
    """True if the count brackets root k at r: J(r (1 - d)) < k <= J(r (1 + d))."""
    d = r * mpf(10) ** (-dps + 10)
    with mp.workdps(2 * dps + 10):                  # entries ~ 1/d near a member pole
        return fr.count(r - d) < k <= fr.count(r + d)


def _root(fr, k, samples, dps):
    """Root k (1-based, rigid modes included) to about dps - 5 digits."""
    lo, hi = _bisect(fr, k, samples, mpf(10) ** -3, isolate=True)
    if samples[hi] - samples[lo] == 1:              # a simple, isolated root
        poles = fr.poles(lo, hi)
        for p in poles:
            if _jumps(fr, p, k, dps):
                return p                            # a mode with the joints at rest
        e = mpf(10) ** -20
        cuts = [lo] + [q for p in poles for q in (p * (1 - e), p * (1 + e))] + [hi]
        for a, b in zip(cuts[0::2], cuts[1::2]):    # pole-free pieces: det K is analytic
            if fr.count(b) >= k > (fr.count(a) if a > 0 else fr.n_rigid):
                try:                                # the eigenvalues of K(w) decrease with w:
                    r = findroot(lambda w: mp.det(mp.matrix(fr.stiffness(w)[0])), (a, b),
                                 solver="anderson")  # det changes sign once in (a, b)
                except (ValueError, ZeroDivisionError):
                    break
                if a <= r <= b and _jumps(fr, r, k, dps):
                    return r
                break
    lo, hi = _bisect(fr, k, samples, mpf(10) ** (-dps - 2))    # multiple root or fallback
    return (lo + hi) / 2


# --------------------------------------------------------------------------- references
def cantilever_lambdas(n, dps=30):
    """Roots of 1 + cos(lam) cosh(lam) = 0 (clamped-free beam), the first n."""
    with mp.workdps(dps + 10):
        return [findroot(lambda x: 1 + cos(x) * cosh(x), (k - mpf(1) / 2) * mp.pi)
                for k in range(1, n + 1)]


def straight_cantilever(angle, n=8, EI=2.0, EA=400.0, rhoA=1.5, L=1.0, dps=30):
    """(a) One member clamped at joint 0, free at joint 1, at any angle: the frequencies are the
    union of lam_n^2 sqrt(EI/(rhoA L^4)) and (2n - 1) pi / (2 L) sqrt(EA/rhoA) (closed form)."""
    data = dict(members=[dict(EI=EI, EA=EA, rhoA=rhoA, L=L, angle=angle)],
                boundaries=("clamped", "free"), joint_mass={})
    with mp.workdps(dps + 10):
        EI_, EA_, rA, L_ = (_num(v) for v in (EI, EA, rhoA, L))
        bend = [lam**2 * sqrt(EI_ / (rA * L_**4)) for lam in cantilever_lambdas(n, dps)]
        ax = [(2 * j - 1) * mp.pi / (2 * L_) * sqrt(EA_ / rA) for j in range(1, n + 1)]
        freqs = sorted(bend + ax)[:n]
    return f"straight cantilever at angle {angle}: bending and axial closed forms", data, freqs


def _frame_reference(description, members, boundaries, n, dps):
    data = dict(members=members, boundaries=boundaries, joint_mass={})
    return description, data, frame_frequencies_mp(members, boundaries, n, dps)


@functools.lru_cache(maxsize=None)
def l_frame(n=10, dps=30):
    """(b) L-frame: clamped base at (0, 0), member 1 up (angle pi/2, L = 1) to the corner,
    member 2 along +x (angle 0, L = 0.8) to the free tip; EI = 2.0, EA = 400.0, rhoA = 1.5.
    The angles in ``data`` are sympy numbers (exact here; float() them for a double model,
    which moves the frequencies by ~1e-16 relative); the frequencies are mpf, 30 digits."""
    props = dict(EI=2.0, EA=400.0, rhoA=1.5)
    members = [dict(props, L=1.0, angle=sp.pi / 2), dict(props, L=0.8, angle=0)]
    return _frame_reference("L-frame, clamped base, free tip (exact dynamic stiffness)",
                            members, ("clamped", "free"), n, dps)


@functools.lru_cache(maxsize=None)
def portal_frame(n=10, dps=30):
    """(c) Open portal frame clamped at both bases: up (pi/2, L = 1), across (0, L = 1.2),
    down (-pi/2, L = 1); EI = 1, EA = 100, rhoA = 1."""
    props = dict(EI=1.0, EA=100.0, rhoA=1.0)
    members = [dict(props, L=1.0, angle=sp.pi / 2), dict(props, L=1.2, angle=0),
               dict(props, L=1.0, angle=-sp.pi / 2)]
    return _frame_reference("portal frame, both bases clamped (exact dynamic stiffness)",
                            members, ("clamped", "clamped"), n, dps)


def rigid_body_lagrange(m, J, cm, out, springs, dps=30):
    """(d) Lagrange model of a rigid body in the plane on ground springs.

    Coordinates q = [X, Y, Theta] of the input point (global axes, small rotation).  The centre
    of mass is at cm = (cx, cy) from the input point, the output point at out = (dx, dy); J is
    the moment of inertia about the centre of mass.  A point at r from the input point moves
    by (X - r_y Theta, Y + r_x Theta).  T = 1/2 m |v_cm|^2 + 1/2 J Theta_dot^2;
    V = sum over springs of 1/2 (kx u_x^2 + ky u_y^2 + kt Theta^2), springs = {"in": (kx, ky,
    kt), "out": (kx, ky, kt)} (either key may be missing).  Returns (M, K, omegas): exact sympy
    matrices (the Hessians of T and V) and the frequencies [rad/s] as mpf, ascending.
    """
    if not springs or any(key not in ("in", "out") for key in springs):
        raise ValueError(f"springs: expected keys 'in' and/or 'out', found {list(springs)!r}")
    X, Y, Th, Xd, Yd, Thd = sp.symbols("X Y Theta Xd Yd Thetad", real=True)
    m, J = _rat(m), _rat(J)
    cx, cy = (_rat(v) for v in cm)
    at = {"in": (0, 0), "out": tuple(_rat(v) for v in out)}
    T = m / 2 * ((Xd - cy * Thd) ** 2 + (Yd + cx * Thd) ** 2) + J / 2 * Thd**2
    V = 0
    for key, ks in springs.items():
        rx, ry = at[key]
        kx, ky, kt = (_rat(v) for v in ks)
        V += (kx * (X - ry * Th) ** 2 + ky * (Y + rx * Th) ** 2 + kt * Th**2) / 2
    M = sp.hessian(T, (Xd, Yd, Thd))
    K = sp.hessian(V, (X, Y, Th))
    return M, K, generalized_frequencies_mp(M, K, dps)


def generalized_frequencies_mp(M, K, dps=30):
    """sqrt of the eigenvalues of K x = w^2 M x (M positive definite), via Cholesky, mpmath."""
    with mp.workdps(dps + 10):
        Mm = mp.matrix([[_num(v) for v in row] for row in M.tolist()])
        Km = mp.matrix([[_num(v) for v in row] for row in K.tolist()])
        Li = mp.inverse(mp.cholesky(Mm))
        E = mp.eigsy(Li * Km * Li.T, eigvals_only=True)
        return [sqrt(max(e, 0)) for e in sorted(E)]


def rigid_body_reference(dps=30):
    """(d) A rigid body whose centre of mass is off the line between its points: m = 2,
    J = 0.15, cm at (0.3, 0.12), output point at (0.8, -0.05) from the input point; ground
    springs kx = 800, ky = 1000 at the input point and ky = 1500, kt = 20 at the output point."""
    data = dict(m=2.0, J=0.15, cm=(0.3, 0.12), out=(0.8, -0.05),
                springs={"in": (800.0, 1000.0, 0.0), "out": (0.0, 1500.0, 20.0)})
    M, K, w = rigid_body_lagrange(dps=dps, **data)
    return "rigid body, cm off the line between its points, on ground springs", data, w


def l_frame_castigliano(Fx, Fy, M0, EI1=2.0, EA1=400.0, L1=1.0, EI2=2.0, EA2=400.0, L2=0.8):
    """(e) Statics of the L-frame of l_frame (base clamped at (0, 0), corner (0, L1), tip
    (L2, L1)) under a tip load (Fx, Fy) and a counter-clockwise tip moment M0, by Castigliano.

    Bending moments (counter-clockwise moment of the loads beyond the section):
    member 2, s from the corner: M2 = M0 + (L2 - s) Fy, normal force N2 = Fx;
    member 1, t from the base: M1 = M0 + L2 Fy - (L1 - t) Fx, normal force N1 = Fy.
    U = int M^2/(2 EI) + N^2 L/(2 EA); (X, Y, Theta) = dU/d(Fx, Fy, M0) at the tip:
    X = (Fx L1^3/3 - (M0 + L2 Fy) L1^2/2)/EI1 + Fx L2/EA2,
    Y = (M0 L2^2/2 + Fy L2^3/3)/EI2 + ((M0 + L2 Fy) L1 L2 - Fx L1^2 L2/2)/EI1 + Fy L1/EA1,
    Theta = (M0 L2 + Fy L2^2/2)/EI2 + ((M0 + L2 Fy) L1 - Fx L1^2/2)/EI1.
    Returns exact sympy numbers {X, Y, Theta, M_base, Rx, Ry}: M_base, Rx, Ry the moment and
    forces the clamp applies to the frame (M_base = -M1(0)).
    """
    fx, fy, m0 = _LOADS
    tip, M1_base = _castigliano_l_frame(*(_rat(v) for v in (EI1, EA1, L1, EI2, EA2, L2)))
    sub = {fx: _rat(Fx), fy: _rat(Fy), m0: _rat(M0)}
    out = {name: d.subs(sub) for name, d in zip(("X", "Y", "Theta"), tip)}
    out["M_base"] = -M1_base.subs(sub)
    out["Rx"], out["Ry"] = -sub[fx], -sub[fy]
    return out


_LOADS = sp.symbols("F_x F_y M_0", real=True)


@functools.lru_cache(maxsize=None)
def _castigliano_l_frame(EI1, EA1, L1, EI2, EA2, L2):
    """dU/dFx, dU/dFy, dU/dM0 (symbolic in the loads) and the moment M1 at the base."""
    fx, fy, m0 = _LOADS
    s, t = sp.symbols("s t", real=True)
    M2 = m0 + (L2 - s) * fy
    M1 = m0 + L2 * fy - (L1 - t) * fx
    U = (sp.integrate(M2**2 / (2 * EI2), (s, 0, L2)) + sp.integrate(M1**2 / (2 * EI1), (t, 0, L1))
         + fx**2 * L2 / (2 * EA2) + fy**2 * L1 / (2 * EA1))
    return tuple(sp.diff(U, v) for v in (fx, fy, m0)), M1.subs(t, 0)


# --------------------------------------------------------------------------- FEM
def _frame_element(EI, EA, rhoA, l, axial):
    """Local stiffness and consistent mass of one frame element.  DOFs [u1, v1, th1, u2, v2,
    th2] (+ u_mid for quadratic axial, last).  Hermite cubic bending (textbook 12/6/4/2 and
    rhoA l/420 [156 22l 54 -13l; ...]); linear axial EA/l [1 -1; -1 1], rhoA l/6 [2 1; 1 2];
    quadratic axial (nodes 0, l, l/2): EA/(3l) [7 1 -8; 1 7 -8; -8 -8 16], rhoA l/30
    [4 -1 2; -1 4 2; 2 2 16]."""
    n = 7 if axial == "quadratic" else 6
    K, M = np.zeros((n, n)), np.zeros((n, n))
    b = [1, 2, 4, 5]
    K[np.ix_(b, b)] = EI / l**3 * np.array([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l**2, -6 * l, 2 * l**2],
                                            [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l**2, -6 * l, 4 * l**2]])
    M[np.ix_(b, b)] = rhoA * l / 420 * np.array([[156, 22 * l, 54, -13 * l],
                                                 [22 * l, 4 * l**2, 13 * l, -3 * l**2],
                                                 [54, 13 * l, 156, -22 * l],
                                                 [-13 * l, -3 * l**2, -22 * l, 4 * l**2]])
    if axial == "quadratic":
        a = [0, 3, 6]
        K[np.ix_(a, a)] = EA / (3 * l) * np.array([[7, 1, -8], [1, 7, -8], [-8, -8, 16]])
        M[np.ix_(a, a)] = rhoA * l / 30 * np.array([[4, -1, 2], [-1, 4, 2], [2, 2, 16]])
    elif axial == "linear":
        a = [0, 3]
        K[np.ix_(a, a)] = EA / l * np.array([[1, -1], [-1, 1]])
        M[np.ix_(a, a)] = rhoA * l / 6 * np.array([[2, 1], [1, 2]])
    else:
        raise ValueError(f"axial: expected 'linear' or 'quadratic', found {axial!r}")
    return K, M


class FrameFEM:
    """Planar frame FEM of a serial chain: ``n_el`` elements per member, consistent mass,
    element matrices rotated by the member angle; joint masses diag(m, m, J) at the joints.

    Attributes: K, M (free DOFs), K_full, M_full, free (indices into the full DOF vector),
    joint_dofs[j] (the full indices of X, Y, Theta of joint j).
    """

    def __init__(self, members, boundaries, n_el, joint_mass=None, axial="linear"):
        _check_chain(members, boundaries, joint_mass)
        n_el = [n_el] * len(members) if np.ndim(n_el) == 0 else list(n_el)
        nodes = 1 + sum(n_el)
        extra = sum(n_el) if axial == "quadratic" else 0
        N = 3 * nodes + extra
        Kf, Mf = np.zeros((N, N)), np.zeros((N, N))
        self.joint_dofs, node, mid = [[0, 1, 2]], 0, 3 * nodes
        for d, ne in zip(members, n_el):
            a = float(d["angle"])
            c, s = math.cos(a), math.sin(a)
            T = np.eye(7 if axial == "quadratic" else 6)
            for o in (0, 3):
                T[o:o + 2, o:o + 2] = [[c, s], [-s, c]]
            Ke, Me = _frame_element(float(d["EI"]), float(d["EA"]), float(d["rhoA"]),
                                    float(d["L"]) / ne, axial)
            Ke, Me = T.T @ Ke @ T, T.T @ Me @ T      # u_mid is axial: its row of T is 1
            for _ in range(ne):
                idx = list(range(3 * node, 3 * node + 6)) + ([mid] if axial == "quadratic" else [])
                Kf[np.ix_(idx, idx)] += Ke
                Mf[np.ix_(idx, idx)] += Me
                node, mid = node + 1, mid + (axial == "quadratic")
            self.joint_dofs.append([3 * node, 3 * node + 1, 3 * node + 2])
        for j, (mj, Jj) in (joint_mass or {}).items():
            Mf[self.joint_dofs[j], self.joint_dofs[j]] += [float(mj), float(mj), float(Jj)]
        fixed = {self.joint_dofs[0][i] for i in _FIXED[boundaries[0]]}
        fixed |= {self.joint_dofs[-1][i] for i in _FIXED[boundaries[1]]}
        self.free = np.array([i for i in range(N) if i not in fixed])
        self.K_full, self.M_full = Kf, Mf
        self.K, self.M = Kf[np.ix_(self.free, self.free)], Mf[np.ix_(self.free, self.free)]

    def frequencies(self, n):
        """The lowest n natural frequencies [rad/s].  A supported frame (K positive definite)
        solves M x = mu K x for the largest mu = 1/w^2 (scipy.linalg.eigh): the absolute error
        eps |mu_max| is a relative error eps (w_k / w_1)^2 on mode k, where K x = w^2 M x would
        give eps |K| / (w_k^2 |M|), 1e-7 on the first mode of a fine mesh."""
        try:
            scipy.linalg.cholesky(self.K)
        except np.linalg.LinAlgError:              # rigid modes: the direct problem
            lam = scipy.linalg.eigh(self.K, self.M, eigvals_only=True, subset_by_index=(0, n - 1))
            return np.sqrt(np.clip(lam, 0, None))
        N = len(self.K)
        mu = scipy.linalg.eigh(self.M, self.K, eigvals_only=True, subset_by_index=(N - n, N - 1))
        return np.sort(1 / np.sqrt(mu))

    def count_below(self, w):
        """Number of FEM eigenvalues below w^2: negative eigenvalues of K - w^2 M (inertia of
        the symmetric LDL^T factorisation)."""
        _, D, _ = scipy.linalg.ldl(self.K - w**2 * self.M)
        return int(np.sum(np.linalg.eigvalsh(D) < 0))

    def static(self, loads):
        """Static solution for joint loads {j: (Fx, Fy, M)}: (displacements of every joint as an
        array (n_joints, 3), reactions R_full = K_full u - f at every DOF)."""
        f = np.zeros(len(self.K_full))
        for j, F in loads.items():
            f[self.joint_dofs[j]] += F
        u = np.zeros(len(f))
        u[self.free] = np.linalg.solve(self.K, f[self.free])
        return u[np.array(self.joint_dofs)], self.K_full @ u - f


def frame_fem(members, boundaries, n_el, joint_mass=None, axial="linear"):
    """Planar frame FEM of the chain (see FrameFEM)."""
    return FrameFEM(members, boundaries, n_el, joint_mass, axial)
