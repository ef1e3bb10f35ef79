r"""Characteristic functions of a chain: the naive determinant (for teaching) and a robust one.

The natural frequencies are the roots of the characteristic equation.  Three ways to look at it:

* :func:`naive_determinant` -- the textbook ``det U_all[B, A]`` (``U_all = U_n ... U_1``).
  Exact in exact arithmetic, but its entries grow like ``cosh(lambda)`` and the determinant
  is a difference of such products: it loses about ``2 lambda / ln 10`` digits (wrong by 1e-4
  at ``lambda = 30`` for a cantilever, noise beyond ~36).
* :func:`scan_sign_changes` -- the plain grid scan of a function for sign changes.  It misses
  a close pair between two samples and every root of even multiplicity, and it reports a
  pole (or rounding noise) as a root.  Kept for teaching: compare it with the count.
* :func:`characteristic` -- the determinant of the *multiple-shooting* system (states at
  every station, ``z_{k+1} - U_k z_k = 0`` plus the boundary rows), wavelength-scaled and
  LU-factorised with partial pivoting (every block O(1): no exponential growth, no poles,
  accurate near 1e-13 at any frequency), divided by an analytic envelope so it is O(1) and
  a function of ``omega`` alone.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])           # cantilever
>>> w = 1.875104068711961**2
>>> bool(np.sign(characteristic(c, w * 0.99)) != np.sign(characteristic(c, w * 1.01)))
True
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import ParameterError
from .count import _check_chain
from .elements import (Beam, Disk, GroundSpring, LumpedMass, RigidBody, Rod, RotationalSpring, Shaft,
                       Spring, Support, frequencies)

__all__ = [
    "GROUP_CAP",
    "ShootingSystem",
    "SignChanges",
    "banded_slogdet",
    "characteristic",
    "naive_determinant",
    "scan_sign_changes",
]

#: Largest summed frequency parameter (beta l, kappa l) of one multiple-shooting step.
GROUP_CAP = 5.0
_ZERO = {"transverse": {"clamped": (0, 1), "pinned": (0, 2), "free": (2, 3), "sliding": (1, 3)},
         "longitudinal": {"clamped": (0,), "free": (1,)},
         "torsional": {"clamped": (0,), "free": (1,)}}


def banded_slogdet(Ab: np.ndarray, l: int, u: int):
    """``(sign, log|det|)`` of banded matrices by LU with partial pivoting, vectorised.

    ``Ab[..., r, k] = A[r, r - l + k]`` (``k = 0 .. l + u``), stacked over the leading axis.
    """
    nw, N, _ = Ab.shape
    w = l + u + 1
    pad = np.zeros((nw, N + l + 1, w + l))          # rows padded with identity, fill columns
    pad[:, :N, :w] = Ab
    pad[:, N:, l] = 1.0
    # window rows i .. i+l, columns i .. i+l+u (+ fill up to l+u)
    W = np.zeros((nw, l + 1, l + u + 1))
    for r in range(l + 1):
        W[:, r, :u + r + 1] = pad[:, r, l - r:l + u + 1]
    sgn = np.ones(nw)
    logd = np.zeros(nw)
    prod = np.ones(nw)
    zero = np.zeros(nw, bool)
    ar = np.arange(nw)
    for i in range(N):
        col = W[:, :, 0]
        piv = np.argmax(np.abs(col), axis=1)
        if piv.any():
            top = W[ar, piv]
            W[ar, piv] = W[:, 0]
            W[:, 0] = top
            sgn[piv != 0] *= -1.0
        p = W[:, 0, 0]
        z = p == 0
        if z.any():
            zero |= z
            p = np.where(z, 1.0, p)
        prod *= p
        if i % 64 == 63:                       # keep the running product in range
            logd += np.log(np.abs(prod))
            sgn *= np.sign(prod)
            prod[:] = 1.0
        f = W[:, 1:, 0] / p[:, None]
        W[:, :l, :l + u] = W[:, 1:, 1:] - f[:, :, None] * W[:, 0:1, 1:]
        W[:, :l, l + u] = 0.0
        W[:, l, :] = pad[:, i + l + 1, :l + u + 1]
    logd += np.log(np.abs(prod))
    sgn *= np.sign(prod)
    sgn[zero] = 0.0
    logd[zero] = -np.inf
    return sgn, logd


class ShootingSystem:
    """The scaled multiple-shooting system of a chain (internal engine).

    Stations are the connection points plus cuts inside long members; consecutive pieces
    (and point elements) are grouped into steps with summed ``lambda <= GROUP_CAP`` at the
    design frequency.  Every step's transfer matrix is the product of the elements' own
    ``transfer`` / ``transfer_at`` matrices over its pieces.
    """

    def __init__(self, chain, omega_design: float = 0.0, passive_supports=()):
        self.chain = chain
        # supports at points already fixed add no equation (their row would be redundant)
        self.passive = frozenset(passive_supports)
        self.kind = chain.kind
        self.s = s = chain.state_size
        # natural frequencies are those of the undamped chain: dampers c are dropped here
        self.undamped = tuple(_undamped(e) for e in chain.elements)
        self.h = s // 2
        wd = float(omega_design)
        # pieces: (element index, x0, length, lambda at design)
        pieces = []
        for j, e in enumerate(chain.elements):
            if isinstance(e, (Beam, Rod, Shaft)):
                lam = _lam(e, wd)
                n = max(1, int(np.ceil(lam / GROUP_CAP)))
                for p in range(n):
                    pieces.append((j, p * e.L / n, e.L / n, lam / n))
            else:
                pieces.append((j, 0.0, 0.0, 0.0))
        # member pieces are grouped up to GROUP_CAP; every point element is its own step,
        # so every connection point between them is a station (no propagation across a
        # soft spring or a heavy mass)
        steps, cur, acc = [], [], 0.0
        for pc in pieces:
            member = pc[2] > 0
            if cur and (not member or not cur[-1][2] or acc + pc[3] > GROUP_CAP):
                steps.append(cur)
                cur, acc = [], 0.0
            cur.append(pc)
            acc += pc[3]
        steps.append(cur)
        self.steps = steps
        self.n_st = len(steps) + 1
        self.N = s * self.n_st
        # where every chain point lies: (step k, number of pieces of step k before it)
        self.point_loc = {}
        for k, st in enumerate(steps):
            for q, (j, x0, ell, _) in enumerate(st):
                if x0 == 0.0 and j not in self.point_loc:
                    self.point_loc[j] = (k, q)
        self.point_loc[len(chain.elements)] = (len(steps), 0)
        # reference member for the scaling of each station
        cont = [i for i, e in enumerate(chain.elements) if isinstance(e, (Beam, Rod, Shaft))]
        self.ref = []
        for k in range(self.n_st):
            st = steps[min(k, len(steps) - 1)]
            j = st[0][0]
            if cont:
                j = min(cont, key=lambda c: abs(c - j))
                self.ref.append(chain.elements[j])
            else:
                self.ref.append(None)
        self._kref, self._mref, self._lref = _point_references(chain)
        # wavelength scaling floor: 1 / (total member length), i.e. the static wavelength
        self._ltot = float(sum(e.L for e in chain.elements if isinstance(e, (Beam, Rod, Shaft)))) or 1.0

    # -- scaling ------------------------------------------------------------------------
    def scales(self, w):
        """State scales sigma per station, shape ``w.shape + (n_st, s)`` (z_scaled = sigma z)."""
        w = np.asarray(w, float)
        out = np.empty(w.shape + (self.n_st, self.s))
        for k, e in enumerate(self.ref):
            if e is None:
                kr = self._kref + w**2 * self._mref          # smooth in omega
                if self.s == 4:
                    L = self._lref
                    sig = [np.ones_like(w), np.full(w.shape, L), 1 / (kr * L), 1 / kr]
                else:
                    sig = [np.ones_like(w), 1 / kr]
            elif isinstance(e, Beam):
                # smooth floor at the static wavelength 1 / L_total (analytic in omega)
                beta = (e.rhoA * w**2 / e.EI + self._ltot**-4.0) ** 0.25
                sig = [np.ones_like(w), 1 / beta, 1 / (e.EI * beta**2), 1 / (e.EI * beta**3)]
            else:
                S, rho = (e.EA, e.rhoA) if isinstance(e, Rod) else (e.GJ, e.rhoJ)
                kap = np.sqrt(w**2 * rho / S + self._ltot**-2.0)
                sig = [np.ones_like(w), 1 / (S * kap)]
            out[..., k, :] = np.stack(sig, -1)
        return out

    # -- step matrices ------------------------------------------------------------------
    def step_matrices(self, w):
        """Unscaled transfer matrix of every step, a list of ``w.shape + (s, s)`` arrays.

        A Support step is returned as the identity (its rows are special, see :meth:`band`).
        The matrices of all member pieces are computed in one vectorised call.
        """
        w = np.asarray(w, float)
        els = self.chain.elements
        cont = [(k, q, j, ell) for k, st in enumerate(self.steps) for q, (j, x0, ell, _) in enumerate(st)
                if ell]
        piece_U = {}
        if cont:
            Ue = _piece_transfer([els[j] for (_, _, j, _) in cont], np.array([c[3] for c in cont]), w)
            for i, (k, q, _, _) in enumerate(cont):
                piece_U[(k, q)] = Ue[..., i, :, :]
        out = []
        eye = np.broadcast_to(np.eye(self.s), w.shape + (self.s, self.s))
        for k, st in enumerate(self.steps):
            U = None
            for q, (j, x0, ell, _) in enumerate(st):
                e = els[j]
                if isinstance(e, Support):
                    Uj = eye
                elif ell:
                    Uj = piece_U[(k, q)]
                elif self.undamped[j] is None:          # a pure damper: no undamped effect
                    Uj = eye
                else:
                    Uj = self.undamped[j].transfer(w, self.kind)
                U = Uj if U is None else Uj @ U
            out.append(U)
        return out

    def band(self, w, *, row_log: bool = False):
        """Band storage of the scaled multiple-shooting matrix at frequencies ``w`` (1-D).

        The rows are equilibrated (divided by their largest entry); with ``row_log=True``
        the sum of the logarithms of those factors is returned too, shape ``w.shape``.
        """
        w = np.asarray(w, float)
        s, h, N = self.s, self.h, self.N
        l, u = h + s - 1, s + h - 1
        sig = self.scales(w)                            # (nw, n_st, s)
        Ab = np.zeros(w.shape + (N, l + u + 1))
        zl = _ZERO[self.kind][self.chain.left]
        zr = _ZERO[self.kind][self.chain.right]
        for r, c in enumerate(zl):
            Ab[:, r, l + c - r] = 1.0
        mats = self.step_matrices(w)
        els = self.chain.elements
        for k, U in enumerate(mats):
            j0 = self.steps[k][0][0]
            sup = isinstance(els[j0], Support) and j0 not in self.passive
            Us = sig[:, k + 1, :, None] * U / sig[:, k, None, :]
            for i in range(s):
                r = h + s * k + i
                c0 = s * k
                if sup and i == s - 1:
                    Ab[:, r, l + c0 - r] = 1.0           # displacement at the support = 0
                    continue
                # -Us[i, :] on z_k, identity on z_{k+1}
                Ab[:, r, l + c0 - r: l + c0 - r + s] = -Us[:, i, :]
                Ab[:, r, l + c0 + s + i - r] = 1.0
        for r, c in enumerate(zr):
            row = N - h + r
            Ab[:, row, l + (N - s + c) - row] = 1.0
        # row equilibration (a positive factor per row: roots, signs and null space unchanged)
        rmax = np.abs(Ab).max(axis=-1, keepdims=True)
        Ab /= rmax
        if row_log:
            return Ab, l, u, np.log(rmax[..., 0]).sum(axis=-1)
        return Ab, l, u

    def slogdet(self, w):
        """``(sign, log|det|)`` of the scaled system at each frequency (any shape)."""
        w = frequencies(w)
        shape = w.shape
        Ab, l, u = self.band(w.ravel())
        sg, ld = banded_slogdet(Ab, l, u)
        return sg.reshape(shape), ld.reshape(shape)

    def residuals(self, w: float, Z: np.ndarray) -> np.ndarray:
        """Relative residuals ``|A z| / (max|A| |z|)`` of unscaled station states ``Z`` (m, n_st, s)."""
        Ab, l, u = self.band(np.array([float(w)]))
        Ab = Ab[0]
        N = self.N
        sig = self.scales(np.array([float(w)]))[0]
        X = (Z * sig[None]).reshape(Z.shape[0], N)
        Xp = np.zeros((Z.shape[0], N + l + u))
        Xp[:, l:l + N] = X
        # (A x)[r] = sum_k Ab[r, k] x[r - l + k]
        idx = np.arange(N)[:, None] + np.arange(l + u + 1)[None, :]
        y = np.einsum("rk,mrk->mr", Ab, Xp[:, idx])
        return np.linalg.norm(y, axis=1) / (np.abs(Ab).max() * np.linalg.norm(X, axis=1))

    def null_states(self, w: float, m: int = 1, *, rng_seed: int = 0) -> np.ndarray:
        """Unscaled states at every station spanning the ``m``-dim null space at ``w``.

        Banded inverse iteration on the scaled matrix (LU with partial pivoting); returns an
        array ``(m, n_st, s)``.
        """
        from scipy.linalg import LinAlgError, qr, solve_banded

        Ab, l, u = self.band(np.array([float(w)]))
        Ab = Ab[0]
        N = self.N
        # LAPACK band layout: ab[u + r - c, c] = A[r, c]
        ab = np.zeros((l + u + 1, N))
        for k in range(l + u + 1):
            off = k - l                                 # c = r + off
            r = np.arange(max(0, -off), min(N, N - off))
            ab[u - off, r + off] = Ab[r, k]
        norm = np.abs(Ab).max()
        rng = np.random.default_rng(rng_seed)
        X = rng.standard_normal((N, m))
        shift = 0.0
        for it in range(3):
            try:
                abs_ = ab.copy()
                abs_[u] += shift
                X = solve_banded((l, u), abs_, X, check_finite=False)
            except (LinAlgError, ValueError):
                shift = 1e-14 * norm if shift == 0 else shift * 10
                continue
            if not np.all(np.isfinite(X)):
                shift = 1e-14 * norm if shift == 0 else shift * 10
                X = rng.standard_normal((N, m))
                continue
            X, _ = qr(X, mode="economic")
        sig = self.scales(np.array([float(w)]))[0]        # (n_st, s)
        Z = X.T.reshape(m, self.n_st, self.s) / sig[None]
        return Z


def _point_references(chain):
    """Reference stiffness, inertia and length of stations without a member nearby.

    Dimensionally consistent, so the scaled system is the same in every unit system: the
    stiffness acts on the displacement (transverse and longitudinal: N/m of springs and ground
    springs, rotational springs divided by the length squared; torsional: N m/rad), the
    inertia is a mass (a disk's J in torsion) and the length (transverse) is the median
    rigid-body length, else a radius of gyration sqrt(J/m), else sqrt(k_theta/k).  Medians
    of the chain's own values; a missing reference follows from the others (omega = 1 rad/s
    only when the chain has no stiffness or no inertia at all: then it has no elastic mode).
    """
    els = chain.elements
    transverse = chain.kind == "transverse"
    med = (lambda v: float(np.median(v)) if v else None)
    k_tr = med([e.k for e in els if isinstance(e, Spring) or (isinstance(e, GroundSpring) and e.k > 0)]
               if chain.kind != "torsional" else
               [e.k for e in els if isinstance(e, (Spring, RotationalSpring)) or
                (isinstance(e, GroundSpring) and e.k > 0)])
    k_rot = med([e.k for e in els if isinstance(e, RotationalSpring)]) if transverse else None
    m = med([e.m for e in els if isinstance(e, (LumpedMass, RigidBody))] if chain.kind != "torsional"
            else [e.J for e in els if isinstance(e, Disk)])
    J = med([e.J for e in els if isinstance(e, (LumpedMass, RigidBody)) and e.J > 0]) if transverse else None
    L = med([e.L for e in els if isinstance(e, RigidBody) and e.L > 0]) if transverse else None
    if L is None and J is not None and m is not None:
        L = float(np.sqrt(J / m))
    if L is None and k_rot is not None and k_tr is not None:
        L = float(np.sqrt(k_rot / k_tr))
    if L is None:
        L = 1.0                       # no length scale at all: Y and Theta never interact
    if k_tr is None and k_rot is not None:
        k_tr = k_rot / L**2
    if k_tr is None:
        k_tr = m if m is not None else 1.0
    if m is None:
        m = k_tr
    return k_tr, m, L


def _piece_transfer(elements, ell, w):
    """Transfer matrices of member pieces of lengths ``ell``: shape ``w.shape + (P, s, s)``.

    The same formulas as ``Beam.transfer_at`` / ``Rod.transfer_at``, vectorised over pieces.
    """
    from .elements import beam_functions

    w = np.asarray(w, float)[..., None]
    if isinstance(elements[0], Beam):
        EI = np.array([e.EI for e in elements])
        rA = np.array([e.rhoA for e in elements])
        x = ell
        mu = rA * w**2 / EI * x**4
        s0, s1, s2, s3, _ = beam_functions(mu**0.25)
        xi = 1.0 / x
        rows = [[s0, x * s1, x**2 * s2 / EI, x**3 * s3 / EI],
                [mu * s3 * xi, s0, x * s1 / EI, x**2 * s2 / EI],
                [EI * mu * s2 * xi**2, EI * mu * s3 * xi, s0, x * s1],
                [EI * mu * s1 * xi**3, EI * mu * s2 * xi**2, mu * s3 * xi, s0]]
    else:
        S = np.array([e.EA if isinstance(e, Rod) else e.GJ for e in elements])
        rho = np.array([e.rhoA if isinstance(e, Rod) else e.rhoJ for e in elements])
        kx = w * np.sqrt(rho / S) * ell
        sinc = np.sinc(kx / np.pi)
        c = np.cos(kx)
        rows = [[c, -ell * sinc / S], [rho * w**2 * ell * sinc, c]]
    return np.stack([np.stack([np.broadcast_to(v, np.broadcast(*r).shape) for v in r], -1)
                     for r in rows], -2)


def _undamped(e):
    """The element without its damper (None for a pure damper, k = 0: it then does nothing)."""
    if not getattr(e, "c", 0.0):
        return e
    if getattr(e, "k", 1.0) == 0.0:
        return None
    return replace(e, c=0.0)


def _lam(e, w):
    if isinstance(e, Beam):
        return (e.rhoA * w * w / e.EI) ** 0.25 * e.L
    S, rho = (e.EA, e.rhoA) if isinstance(e, Rod) else (e.GJ, e.rhoJ)
    return w * np.sqrt(rho / S) * e.L


def naive_determinant(chain, omega) -> np.ndarray:
    """The plain characteristic determinant ``det U_all[B, A]`` at ``omega`` (vectorised).

    Parameters
    ----------
    chain : Chain
    omega : float or array_like
        Trial angular frequencies [rad/s], >= 0.

    Returns
    -------
    ndarray
        Same shape as ``omega`` (real for an undamped chain).

    Raises
    ------
    ModelError
        If the chain contains a Support (no plain transfer matrix exists).

    Notes
    -----
    ``U_all = U_n ... U_1``; ``A`` = state components unknown at the left end, ``B`` = those
    that vanish at the right end.  Teaching function: its rounding error grows like
    ``e^{2 lambda}`` -- compare with :func:`characteristic` and :func:`count_below`.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    >>> print(naive_determinant(c, [1.0, 2.0, 3.0]))
    [ 0.75  0.   -1.25]
    """
    chain = _check_chain(chain)
    w = frequencies(omega)
    U = chain.transfer_matrix(w)
    A, B = chain.boundary_indices()
    sub = U[..., list(B), :][..., :, list(A)]
    return np.linalg.det(sub)


@dataclass(frozen=True, repr=False)
class SignChanges:
    """Result of :func:`scan_sign_changes`.

    Attributes
    ----------
    omega_grid : ndarray
        The trial frequencies [rad/s].
    values : ndarray
        The scanned function at each grid point.
    roots : ndarray
        One estimate (linear interpolation) per sign change found [rad/s].
    brackets : ndarray, shape (n, 2)
        The grid intervals in which the sign changed.
    """

    omega_grid: np.ndarray
    values: np.ndarray
    roots: np.ndarray
    brackets: np.ndarray

    def __len__(self) -> int:
        return self.roots.size

    def __repr__(self) -> str:
        with np.printoptions(precision=6, suppress=True):
            return f"SignChanges({self.roots.size} sign changes at omega ~ {self.roots})"


def scan_sign_changes(chain, omega_grid, *, function: str = "naive") -> SignChanges:
    """Plain grid scan for sign changes of a characteristic function (teaching).

    Parameters
    ----------
    chain : Chain
    omega_grid : array_like, 1-D, increasing
        Trial frequencies [rad/s].
    function : {"naive", "robust"}
        Scan :func:`naive_determinant` (default) or :func:`characteristic`.

    Returns
    -------
    SignChanges

    Notes
    -----
    Why this is not a root finder: two roots between neighbouring samples give no sign
    change, a root of even multiplicity never changes sign, a root exactly on a sample gives
    a zero (counted here) and, with the naive determinant, rounding noise at high ``lambda``
    produces sign changes where there is no root.  :func:`vibkit.mstmm.modes` brackets with
    the exact count instead.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])
    >>> r = scan_sign_changes(c, np.linspace(0.1, 100.0, 400))
    >>> print(len(r), int(tm.count_below(c, 100.0)))
    3 3
    """
    from .._checks import option

    chain = _check_chain(chain)
    option("function", function, ("naive", "robust"))
    w = frequencies(omega_grid)
    if w.ndim != 1 or w.size < 2 or np.any(np.diff(w) <= 0):
        raise ParameterError(f"omega_grid must be a 1-D increasing array of >= 2 frequencies; "
                             f"got shape {w.shape}")
    f = naive_determinant(chain, w) if function == "naive" else characteristic(chain, w)
    sg = np.sign(f)
    roots, br = [], []
    for i in range(w.size - 1):
        if sg[i] == 0:
            roots.append(w[i])
            br.append((w[i], w[i]))
        elif sg[i] * sg[i + 1] < 0:
            t = f[i] / (f[i] - f[i + 1])
            roots.append(w[i] + t * (w[i + 1] - w[i]))
            br.append((w[i], w[i + 1]))
    if sg[-1] == 0:
        roots.append(w[-1])
        br.append((w[-1], w[-1]))
    return SignChanges(w, f, np.array(roots), np.array(br).reshape(-1, 2))


def characteristic(chain, omega) -> np.ndarray:
    r"""Well-scaled characteristic function: zero exactly at the natural frequencies.

    A function of ``omega`` alone: the value at one frequency does not depend on the other
    frequencies passed with it (vectorisation is only a speed-up).

    Parameters
    ----------
    chain : Chain
    omega : float or array_like
        Trial angular frequencies [rad/s], >= 0.

    Returns
    -------
    ndarray
        ``f(omega) = det A(omega) / G(omega)``, same shape as ``omega``, real, dimensionless.
        ``A`` is the wavelength-scaled multiple-shooting matrix (not row-equilibrated) and
        ``G > 0`` the analytic envelope below, so ``f`` has exactly the zeros and signs of
        ``det A`` (and of :func:`naive_determinant`, up to a fixed sign and a positive
        factor), is smooth, and stays O(1) over many decades of ``omega``: for a uniform
        cantilever ``f = (1 + cos lambda cosh lambda) / cosh lambda``, i.e. ``2`` at rest
        and ``~cos lambda`` at high frequency.

    Notes
    -----
    ``A z = 0`` collects the boundary rows and ``z_{k+1} - U_k z_k = 0`` for steps whose
    frequency parameter is at most :data:`GROUP_CAP`, states scaled as
    ``[Y, Theta/beta, M/(EI beta^2), Q/(EI beta^3)]`` with the smooth wavelength
    ``beta = (rhoA omega^2 / EI + L_total^-4)^(1/4)`` (never the segment length).  Each
    entry is O(1) and the LU factorisation (rows equilibrated, the factors multiplied back
    exactly) uses partial pivoting, so the relative accuracy stays near 1e-13 at every
    frequency and the function has no poles.

    Eliminating the state of an interior station (a block ``[-U, I]`` with an identity) leaves
    the determinant unchanged and cancels that station's scaling, so ``det A`` does not
    depend on how members are cut; the cuts used at ``omega`` are those for the design
    frequency ``2^ceil(log2 omega)`` (a function of ``omega`` only, and ``>= omega``, so every
    step keeps ``lambda <= GROUP_CAP``).  The envelope

    .. math::  G(\omega) = \tfrac12 \cosh\Big(\sum_{\text{beams}} \lambda_j\Big)
               \prod_{\text{point elements}} \sqrt{1 + \lVert P_j - I\rVert_F^2}

    (``lambda_j = beta_j L_j``; ``P_j`` the scaled transfer matrix of a spring, mass, rigid
    body ... at its station) removes the exponential growth of the beam solutions and the
    polynomial growth of the point-element couplings; rods and shafts (oscillatory, no
    growth) need no factor.  Dampers ``c`` are ignored (natural frequencies of the undamped
    chain).

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])
    >>> print(characteristic(c, 2.0))
    0.0
    >>> b = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])           # cantilever, lambda = sqrt(omega)
    >>> lam = 2.0
    >>> print(round(float(characteristic(b, lam**2)), 12), round((1 + np.cos(lam) * np.cosh(lam)) / np.cosh(lam), 12))
    -0.150344607713 -0.150344607713
    >>> print(np.round(characteristic(b, [4.0, 1000.0]), 6), np.round(characteristic(b, 4.0), 6))
    [-0.150345  0.978683] -0.150345
    """
    chain = _check_chain(chain)
    w = frequencies(omega)
    from .count import DynamicModel

    passive = DynamicModel(chain, 0.0).redundant_supports if chain.supports else ()
    flat = w.ravel()
    out = np.zeros(flat.shape)
    if flat.size == 0:
        return out.reshape(w.shape)
    with np.errstate(divide="ignore"):
        design = np.where(flat > 0, 2.0 ** np.ceil(np.log2(np.where(flat > 0, flat, 1.0))), 0.0)
    groups = {}                                     # step structure -> (system, indices)
    for d in np.unique(design):
        sysm = ShootingSystem(chain, float(d), passive)
        key = tuple(tuple((j, x0, ell) for (j, x0, ell, _) in st) for st in sysm.steps)
        idx = np.flatnonzero(design == d)
        if key in groups:
            groups[key] = (groups[key][0], np.concatenate([groups[key][1], idx]))
        else:
            groups[key] = (sysm, idx)
    for sysm, idx in groups.values():
        wi = flat[idx]
        Ab, l, u, rows = sysm.band(wi, row_log=True)
        sg, ld = banded_slogdet(Ab, l, u)
        logf = ld + rows - _log_envelope(sysm, wi)
        with np.errstate(over="ignore", under="ignore"):
            out[idx] = np.where(sg == 0, 0.0, sg * np.exp(np.where(sg == 0, 0.0, logf)))
    return out.reshape(w.shape)


def _log_envelope(sysm, w):
    """``log G(omega)`` of :func:`characteristic` (see its Notes), shape ``w.shape``."""
    els = sysm.chain.elements
    lam = np.zeros(w.shape)
    for e in els:
        if isinstance(e, Beam):
            lam = lam + _lam(e, w)
    g = np.logaddexp(lam, -lam) - np.log(4.0)          # log(cosh / 2), no overflow
    sig = sysm.scales(w)
    eye = np.eye(sysm.s)
    for k, st in enumerate(sysm.steps):
        j, _, ell, _ = st[0]
        e = sysm.undamped[j]
        if ell or e is None or isinstance(e, Support):
            continue
        P = sig[:, k, :, None] * e.transfer(w, sysm.kind) / sig[:, k, None, :]
        g = g + 0.5 * np.log1p(((P - eye) ** 2).sum(axis=(-2, -1)))
    return g
