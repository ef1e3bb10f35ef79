"""Searching and polishing the natural frequencies of an MSTMM chain (internal to :func:`~vibkit.mstmm.modes`).

* :class:`PhaseScale` -- the members' summed frequency parameter, in which the count is
  sampled and wide brackets are interpolated;
* :func:`illinois` -- regula falsi with the Illinois correction and secant steps on the
  characteristic function ``det A / G`` of the scaled multiple-shooting matrix
  (:class:`~vibkit.mstmm.scaled_shooting.ScaledShooting`), vectorised over brackets, each
  root accepted only where the function changes sign across ``omega (1 -+ VERIFY_RTOL)``.

All tolerances are relative to the frequency (no absolute frequency enters).
"""

from __future__ import annotations

import numpy as np

__all__ = ["POLISH_RTOL", "STEP_RTOL", "STEP_PRODUCT", "VERIFY_RTOL", "NOISE_RTOL", "MAX_ROUNDS", "PhaseScale", "illinois"]

#: Relative bracket width at which polishing stops: twice the sign check's half-width (a
#: bracket this narrow whose ends have opposite signs is the same proof as the check).
POLISH_RTOL = 8e-15
#: Relative step between the last two iterates below which the secant step through them is
#: checked (superlinear convergence: its error is then of the order of the two steps'
#: product; a failed check costs two evaluations, no extra round).
STEP_RTOL = 1e-7
#: Product of the last two relative steps below which a secant step is checked instead of
#: iterated on (its predicted error, K * product with K <= 10 the relative curvature of F,
#: is then below a quarter of VERIFY_RTOL; a wrong prediction costs one round, never a
#: result).
STEP_PRODUCT = 1e-16
#: Half-width of the sign check that accepts a polished root.
VERIFY_RTOL = 4e-15
#: Relative widening of a bracket whose ends show no sign change (count rounding window).
NOISE_RTOL = 1e-6
#: Most rounds of count halving and of polishing (200 halvings of a bracket go far beyond
#: the 53 bits of a double).
MAX_ROUNDS = 200


class PhaseScale:
    """The summed frequency parameter of the chain's member fields, ``u(omega) = A sqrt(omega)
    + B omega`` (bending fields: ``beta L``; wave fields: ``kappa L``), and its inverse.

    Natural frequencies of members lie nearly evenly in ``u`` (about one per ``pi``: the
    count's asymptotic density), so a grid even in ``u`` isolates them with few points; a
    chain without members has ``A = B = 0`` and the grid is even in ``omega``.  Only where
    the count is sampled depends on it, never a result.
    """

    def __init__(self, chain):
        kind = chain.kind
        fs = [(f.law, f.S, f.rho, e.length) for e in chain.elements if e.is_member
              for f in e.fields(kind)]
        self.A = sum(L * (rho / S) ** 0.25 for law, S, rho, L in fs if law == "bending")
        self.B = sum(L * (rho / S) ** 0.5 for law, S, rho, L in fs if law != "bending")

    def forward(self, w):
        if not (self.A or self.B):
            return np.asarray(w, float)
        return self.A * np.sqrt(w) + self.B * np.asarray(w, float)

    def inverse(self, u):
        u = np.asarray(u, float)
        if not (self.A or self.B):
            return u
        if not self.B:
            return (u / self.A) ** 2
        if not self.A:
            return u / self.B
        q = 2 * u / (self.A + np.sqrt(self.A**2 + 4 * self.B * u))     # sqrt(omega), no cancellation
        return q * q

    def midpoints(self, a, b):
        """Midpoints in ``u`` of wide brackets, in ``omega`` of narrow ones (relative width
        below 1e-3, where ``u`` would add rounding), always strictly inside ``(a, b)``."""
        mid = 0.5 * (a + b)
        wide = (b - a) > 1e-3 * b
        if wide.any():
            mu = self.inverse(0.5 * (self.forward(a[wide]) + self.forward(b[wide])))
            ok = (mu > a[wide]) & (mu < b[wide])
            mid[wide] = np.where(ok, mu, mid[wide])
        return mid


def illinois(sysm, a, b, scale=None):
    """Polish roots bracketed in [a, b) (one sign change each), vectorised; ``scale``: a
    monotone map ``forward`` / ``inverse`` of omega in which wide brackets are interpolated.

    The values interpolated are those of the characteristic function ``f = det A / G``
    (:meth:`~vibkit.mstmm.scaled_shooting.ScaledShooting.log_characteristic`): smooth and
    O(1), ``~cos(beta L)`` for a cantilever, so regula falsi converges from brackets as wide
    as the count leaves them (measured on cantilevers of 1 and 100 elements, 20 and 100
    modes: 8-9 evaluations per root from brackets of half the root spacing, in 8 rounds; the
    row-equilibrated determinant, kinked by the row maxima and growing like ``cosh(beta L)``,
    took 16-17 evaluations).
    """
    F = sysm.log_characteristic
    ends, where = np.unique(np.concatenate([a, b]), return_inverse=True)   # shared ends once
    se, le = F(ends)
    sa, la, sb, lb = se[where[:a.size]], le[where[:a.size]], se[where[a.size:]], le[where[a.size:]]
    a, b = a.copy(), b.copy()
    root = np.full(a.shape, np.nan)
    root[sa == 0] = a[sa == 0]
    bad = (sa * sb > 0)
    active = np.isnan(root) & ~bad
    side = np.zeros(a.shape, int)
    prev = np.full(a.shape, np.nan)            # previous iterate and its (sign, log|F|)
    sprev = np.zeros(a.shape)
    lprev = np.zeros(a.shape)
    prev0 = np.full(a.shape, np.nan)           # the one before
    sprev0 = np.zeros(a.shape)
    lprev0 = np.zeros(a.shape)
    pend, pend_x = np.zeros(0, int), np.zeros(0)   # candidates whose sign check is due
    snapped = np.zeros(a.shape, bool)
    for _ in range(MAX_ROUNDS):
        iterate = active.copy()
        iterate[pend] = False
        idx = np.flatnonzero(iterate)
        if not idx.size and not pend.size:
            break
        A, B = a[idx], b[idx]
        t = 1.0 / (1.0 + np.exp(np.clip(lb[idx] - la[idx], -700, 700)))
        x = A + (B - A) * t
        if scale is not None:
            # wide brackets: interpolate in the summed frequency parameter u (eigen's phase
            # scale), in which f is nearly sinusoidal (measured: 100 cantilever roots in 11
            # rounds instead of 17)
            wide = (B - A) > 1e-3 * B
            if wide.any():
                uA, uB = scale.forward(A[wide]), scale.forward(B[wide])
                x[wide] = scale.inverse(uA + (uB - uA) * t[wide])
        # an end whose value is at rounding level beside the other's (the interpolation lands
        # on it) is the root to rounding: its sign check is due now (measured: bisection crept
        # from such an end on 22 of 100 cantilever roots, one bit per round)
        gap = 0.5 * VERIFY_RTOL * np.abs(B)
        snap_a = np.isfinite(x) & (x - A <= gap)
        snap_b = np.isfinite(x) & (B - x <= gap) & ~snap_a
        snap = (snap_a | snap_b) & (B - A > 4 * gap) & ~snapped[idx]
        if snap.any():
            snapped[idx[snap]] = True           # once per root: a failed check falls back
            pend = np.concatenate([pend, idx[snap]])
            pend_x = np.concatenate([pend_x, np.where(snap_a, A, B)[snap]])
            keep = ~snap
            idx, A, B, x, t = idx[keep], A[keep], B[keep], x[keep], t[keep]
        mid = 0.5 * (A + B)
        x = np.where((x <= A) | (x >= B) | ~np.isfinite(x), mid, x)
        # a secant step through the last two iterates where it stays inside the bracket and
        # at least halves the last step (superlinear where regula falsi keeps one far end:
        # measured, 6 of 100 cantilever roots took 12-20 Illinois halvings)
        p1, p0 = prev[idx], prev0[idx]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            r = sprev0[idx] * sprev[idx] * np.exp(np.clip(lprev0[idx] - lprev[idx], -700, 700))
            xs = p1 - (p1 - p0) / (1.0 - r)
            sec = np.isfinite(xs) & (xs > A) & (xs < B) & (np.abs(xs - p1) < 0.5 * np.abs(p1 - p0))
        x = np.where(sec, xs, x)
        # a secant step whose predicted error (the product of this step and the last) is far
        # below the check's half-width is checked at once instead of evaluated (measured on
        # cantilevers: the last roots finish one call earlier)
        early = sec & (np.abs(xs - p1) * np.abs(p1 - p0) <= STEP_PRODUCT * B * B) & ~snapped[idx]
        if early.any():
            snapped[idx[early]] = True          # once per root, like a snapped end
            pend = np.concatenate([pend, idx[early]])
            pend_x = np.concatenate([pend_x, x[early]])
            keep = ~early
            idx, A, B, x = idx[keep], A[keep], B[keep], x[keep]
        # one evaluation call per round: the iterates, and the sign checks of the previous
        # round's candidates (a small step alone is no proof -- regula falsi can creep from
        # one side: a candidate is accepted only if F changes sign across
        # x (1 -+ VERIFY_RTOL); those two values also tighten its bracket when it does not)
        lo_, hi_ = pend_x * (1 - VERIFY_RTOL), pend_x * (1 + VERIFY_RTOL)
        sv, lv = F(np.concatenate([x, lo_, hi_]))
        n, k = idx.size, pend.size
        sx, lx = sv[:n], lv[:n]
        if k:
            ic, xc = pend, pend_x
            s_lo, s_hi, l_lo, l_hi = sv[n:n + k], sv[n + k:], lv[n:n + k], lv[n + k:]
            good = (s_lo != 0) & (s_hi != 0) & (s_lo != s_hi)
            good |= (s_lo == 0) | (s_hi == 0)
            root[ic[good]] = np.where(s_lo[good] == 0, lo_[good], np.where(s_hi[good] == 0, hi_[good], xc[good]))
            for pts, sg, lg in ((lo_, s_lo, l_lo), (hi_, s_hi, l_hi)):
                inside = ~good & (pts > a[ic]) & (pts < b[ic]) & (sg != 0)
                to_a = inside & (sg == sa[ic])
                to_b = inside & (sg != sa[ic])
                a[ic[to_a]], la[ic[to_a]] = pts[to_a], lg[to_a]
                b[ic[to_b]], lb[ic[to_b]] = pts[to_b], lg[to_b]
        hit = sx == 0
        root[idx[hit]] = x[hit]
        left = (sx == sa[idx]) & ~hit           # root in [x, b)
        right = ~left & ~hit
        il, ir = idx[left], idx[right]
        a[il], la[il] = x[left], lx[left]
        b[ir], lb[ir] = x[right], lx[right]
        # Illinois: halve the retained end's value when the same side moves twice
        lb[il[side[il] == 1]] -= np.log(2.0)
        la[ir[side[ir] == -1]] -= np.log(2.0)
        side[il], side[ir] = 1, -1
        # converged: the bracket is at rounding level, or the iterates agree to STEP_RTOL;
        # then one plain secant step through the last two iterates (no extra evaluation)
        # squares the remaining error
        xp, sp, lp = prev[idx], sprev[idx], lprev[idx]
        step = np.abs(x - xp)
        width = (b[idx] - a[idx]) <= POLISH_RTOL * np.abs(b[idx])
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            r = sp * sx * np.exp(np.clip(lp - lx, -700, 700))        # F(xp) / F(x)
            xs = x - (x - xp) / (1.0 - r)
        ok = np.isfinite(xs) & (xs >= a[idx]) & (xs <= b[idx]) & ~width
        # the secant step's error is ~ K |xs - x| |x - xp| (K the relative curvature of F,
        # below 10 for roots more than a tenth of their value apart): a product of the last
        # two steps below STEP_PRODUCT predicts a candidate well inside the sign check
        # (measured: most cantilever roots become candidates one round earlier than by the
        # last step alone); a wrong prediction costs one round, never a result
        bb = b[idx] * b[idx]
        done = width | (step <= STEP_RTOL * np.abs(b[idx])) | \
            (ok & (np.abs(xs - x) * step <= STEP_PRODUCT * bb))
        final = np.where(ok, xs, x)
        prev0[idx], sprev0[idx], lprev0[idx] = prev[idx], sprev[idx], lprev[idx]
        prev[idx], sprev[idx], lprev[idx] = x, sx, lx
        root[idx[width & ~hit]] = final[width & ~hit]
        cand = done & ~hit & ~width
        pend, pend_x = idx[cand], final[cand]
        active = np.isnan(root) & ~bad
    return root, bad

