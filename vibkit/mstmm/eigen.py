r"""Guaranteed natural frequencies and augmented eigenvectors of an MSTMM chain.

:func:`modes` never misses or invents a mode, and says how it knows:

0. **Rigid-body modes from the structure.**  Their number and shapes are the rigid motions
   ``Y = a + b x`` (``X = a``, ``Theta_x = a``; planar ``X = a_x - c y``, ``Y = a_y + c x``,
   ``Theta = c``) that the boundaries, supports and ground springs allow
   (:mod:`vibkit.mstmm.rigid`, exact rational arithmetic): returned as exactly
   ``0.0``, flagged, with exact shapes.  No small number decides it: a ground spring of
   1e-14 N/m or a joint of 1e12 N m/rad is elastic.  The count confirms it, ``J(0+) =
   n_rigid``, or a :class:`~vibkit.errors.ModelError` is raised
   (:meth:`~vibkit.mstmm.dynamic_stiffness.DynamicStiffness.check_rest`).
1. **Bracketing with the exact count.**  :func:`~vibkit.mstmm.count_below` (Wittrick-Williams)
   gives the exact number of natural frequencies below any trial ``omega``; elastic roots are
   bracketed above zero.  The count is sampled once on a grid even in the summed frequency
   parameter of the members (``sum beta L + kappa L``, in which their natural frequencies lie
   nearly evenly: two points per expected root), and brackets that still hold two or more
   roots are halved, all in one call per round, until every root sits in a bracket ``[a, b)``
   with ``J(b) - J(a) = 1`` (a cantilever: no halving at all).  Because the count is
   "strictly below", a root that falls exactly on a sample point (a lumped chain with
   ``omega = 2.0``) still sits inside the bracket that starts there.  The search range comes
   from the chain's own parameters (no absolute frequency): the same chain in other units
   gives the same ``beta L``.
2. **Polishing.**  Every isolated root is polished, all brackets at once, on
   :func:`~vibkit.mstmm.characteristic` -- the wavelength-scaled multiple-shooting
   determinant divided by its analytic envelope, LU with partial pivoting, smooth, O(1) and
   free of poles -- by regula falsi with the Illinois correction and secant steps through the
   last two iterates, from the brackets as the count left them, to a few 1e-15 relative
   (:mod:`vibkit.mstmm.roots`: about 9 evaluations per root).  The count must then jump within
   ``AGREE_RTOL`` of every polished root (one count call), or a
   :class:`~vibkit.errors.ModelError` says that the two disagree.
3. **Multiplicity.**  Only a bracket whose count still jumps by ``m >= 2`` at a relative width
   of ``CLUSTER_RTOL`` (a few rounding units of the frequency) is an ``m``-fold root: it is
   returned ``m`` times, with an orthonormal (unit-modal-mass) basis of its null space, whose
   dimension is checked.  Roots that the count separates are distinct and keep their own
   shapes, however close (measured: two decoupled rods whose lengths differ by 1e-14 are two
   simple roots; each shape is its own null vector, accurate to ~16 eps / gap).
4. **Verification.**  ``count_below(omega_top)`` equals the number of frequencies returned
   below ``omega_top`` (recorded in :attr:`ChainModes.verification`).  A chain without
   beams, rods or shafts has finitely many modes (the exact rank of its mass matrix); when
   all are returned the record says so and counts at twice the highest frequency.  A
   polished root is accepted only when the characteristic function changes sign across
   ``omega (1 -+ VERIFY_RTOL)``.

The count is exact for the assembled dynamic stiffness, but right at a root its sign is
decided by rounding: for a chain of 100 short members the window is ~1e-8 relative.  That
is why roots are polished on the characteristic function and not on the count; a bracket end
that happens to fall inside such a window (no sign change of the characteristic function) is
widened by ``NOISE_RTOL``, then 100 and 10^4 times more (never into a neighbouring bracket),
and polished again; if no widened bracket holds exactly one root by the count and a sign
change of the characteristic function, the two disagree by more than 1e-2 and a
:class:`~vibkit.errors.ModelError` is raised (a soft or stiff spring beyond what double
precision resolves) -- never a root from the count alone.

Limits, decided before any heavy work: at most :data:`MAX_MODES` modes per call (the work
grows as ``n^2``), and natural frequencies whose square stays within double precision
(about 1e-150 .. 1e150 rad/s): outside, a clear error asks for other units.

Examples
--------
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)])              # cantilever
>>> m = tm.modes(c, n=3)
>>> print((m.omega ** 0.5).round(6))                             # beta L = sqrt(omega) here
[1.875104 4.694091 7.854757]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from math import log

import numpy as np

from .._checks import positive_int, readonly, scalar
from ..errors import ModelError, ParameterError
from .chain import check_chain
from .dynamic_stiffness import chain_stiffness
from .mode_layout import ModeLayout
from .kinds import KIND
from .scaled_shooting import ScaledShooting
from .roots import MAX_ROUNDS, NOISE_RTOL, POLISH_RTOL, PhaseScale, illinois

__all__ = ["CLUSTER_RTOL", "MAX_MODES", "POLISH_RTOL", "ChainModes", "modes"]

#: Relative width below which a bracket whose count still jumps by m >= 2 is an m-fold root:
#: 64 rounding units of the frequency (the count's sign decisions are exact integers; below
#: this width the brackets' ends are a few ulps apart and nothing smaller is resolvable).
CLUSTER_RTOL = 64 * np.finfo(float).eps
#: Largest relative distance between a polished root (characteristic function) and the jump
#: of the count that bracketed it; beyond it the two disagree and a ModelError is raised.
AGREE_RTOL = 1e4 * NOISE_RTOL
#: Largest relative residual of a null vector accepted as part of a multiple root (a sanity
#: check: at a multiple root the residuals are at rounding level, ~1e-15).
NULLITY_RTOL = 1e-8
#: Most modes one call computes: bracketing and shapes cost ~n^2 (n = 1000: minutes).
MAX_MODES = 2000
#: Natural frequencies are computed in [OMEGA_RANGE[0], OMEGA_RANGE[1]] rad/s: omega^2 and
#: omega^2 times masses must stay finite and normal in double precision.
OMEGA_RANGE = (1e-150, 1e150)


@dataclass(frozen=True, repr=False, eq=False)
class ChainModes:
    """Natural frequencies and augmented eigenvectors of a :class:`~vibkit.mstmm.Chain`.

    Attributes
    ----------
    chain : Chain
    omega : ndarray
        Natural frequencies [rad/s], ascending; rigid-body modes are exactly 0.0.
    rigid : ndarray of bool
        True for rigid-body modes.
    multiplicity : ndarray of int
        Multiplicity of each frequency (1 for a simple root).
    omega_top : float
        The count was evaluated here [rad/s]: ``count_below(omega_top) >= len(omega)``.
    count_at_top : int
        ``count_below(chain, omega_top)``.
    verification : str
        How the result was verified (count vs number found, sign changes).
    normalization : {"mass", "max"}
        ``"mass"``: unit modal mass <M V, V> = 1 (default); ``"max"``: largest displacement
        = 1 (translations at the points and inside members; without members every
        displacement component at the points).
    layout : ModeLayout
        The shooting system (``layout.system``) and quadrature the vectors are evaluated on
        (:class:`~vibkit.mstmm.mode_layout.ModeLayout`).

    Indexing ``m[k]`` gives the :class:`~vibkit.mstmm.AugmentedEigenvector` of mode ``k``.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> m = tm.modes(tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)]))
    >>> len(m), m.omega.tolist(), int(m.count_below(2.5))
    (1, [2.0], 1)
    >>> print(m[0].Y.round(6))                   # unit modal mass: m Y^2 = 1
    [0. 1. 1.]
    """

    chain: object
    omega: np.ndarray
    rigid: np.ndarray
    multiplicity: np.ndarray
    omega_top: float
    count_at_top: int
    verification: str
    normalization: str = "mass"
    layout: object = field(default=None, repr=False)
    _free: tuple = field(default=(), repr=False)
    _n_rigid: int = 0

    def __len__(self) -> int:
        return self.omega.size

    @property
    def f_hz(self) -> np.ndarray:
        """Natural frequencies in hertz."""
        return self.omega / (2 * np.pi)

    def count_below(self, omega):
        """Exact number of natural frequencies of the chain strictly below ``omega``."""
        from .count import count_below

        return count_below(self.chain, omega)

    @cached_property
    def vectors(self) -> tuple:
        """All augmented eigenvectors (computed once, stably).

        Rigid-body modes: the exact rigid motions (``[a + b x, b, 0, 0]`` at every station),
        M-orthonormalised.  Every distinct elastic frequency: the null vector of the shooting
        matrix at that frequency alone, so nearly equal frequencies keep their own shapes.
        An ``m``-fold frequency (equal to rounding, :data:`CLUSTER_RTOL`): an ``m``-dimensional
        null space, M-orthonormal and K-diagonal (Rayleigh-Ritz) -- only there is a basis a
        choice.  When the chain has free rigid motions (rigid-body modes, or motions held only
        by ground springs), each null vector is refined by Rayleigh-Ritz together with them
        (:func:`~vibkit.mstmm.augmented.refined`): at low frequencies the shooting matrix
        cannot tell a mode from a rigid motion, the augmented operators can.
        """
        from .mode_vectors import chain_vectors          # all modes at once

        return chain_vectors(self)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return self.vectors[k]
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not -len(self) <= k < len(self):
            raise ParameterError(f"mode index must be an integer in [0, {len(self)}); got {k!r}")
        return self.vectors[int(k)]

    def __iter__(self):
        return iter(self.vectors)

    def orthogonality(self):
        """Augmented mass and stiffness products of all modes: an
        :class:`~vibkit.mstmm.AugmentedOrthogonality` (``.mass``, ``.stiffness``, ``.error``)."""
        from .augmented import orthogonality

        return orthogonality(list(self.vectors))

    def normalize(self, how: str = "mass") -> ChainModes:
        """A new :class:`ChainModes` scaled ``"mass"`` (unit modal mass) or ``"max"`` (max |Y| = 1)."""
        from .._checks import option

        option("normalize", how, ("mass", "max"))
        return ChainModes(self.chain, self.omega, self.rigid, self.multiplicity, self.omega_top,
                          self.count_at_top, self.verification, how, self.layout, self._free,
                          self._n_rigid)

    def __repr__(self) -> str:
        lines = [(f"ChainModes: {len(self)} modes of a {self.chain.kind} chain "
                  f"({len(self.chain.elements)} elements, left={self.chain.left!r}, "
                  f"right={self.chain.right!r})"),
                 f"  verified: {self.verification}",
                 "  k   omega [rad/s]        f [Hz]  rigid  mult"]
        for k in range(len(self)):
            lines.append(f"{k:3d} {self.omega[k]:16.10g} {self.f_hz[k]:13.7g}  "
                         f"{'yes' if self.rigid[k] else 'no ':>5}  {int(self.multiplicity[k]):4d}")
        return "\n".join(lines)


def _has_members(chain) -> bool:
    return any(e.is_member for e in chain.elements)


def mass_rank(model) -> int:
    """Number of degrees of freedom with mass of a chain without members (exact rank of ``M``)."""
    return model.mass_rank()


#: Power of the length in a field's frequency scale: ``sqrt(S / rho) / L^n``.
_LENGTH_POWER = {"bending": 2.0, "wave": 1.0}


def _log_scale(chain) -> float:
    """ln of a typical natural frequency [rad/s] of the chain's parts, from its parameters.

    Members: ``sqrt(S / rho) / L^2`` per bending field (``EI``, ``rhoA``), ``sqrt(S / rho) / L``
    per wave field (``EA`` or ``GJ``); point elements: ``sqrt(k / m)`` of the median spring
    stiffness and inertia acting on the translations (``Kind.translations``).  Only
    the start of the search (in logarithms, so nothing overflows): any unit system gives
    the same search.
    """
    kind = chain.kind
    prim = KIND[kind].translations
    logs, ks, ms = [], [], []
    for e in chain.elements:
        if e.is_member:
            logs += [0.5 * (log(f.S) - log(f.rho)) - _LENGTH_POWER[f.law] * log(e.length)
                     for f in e.fields(kind)]
            continue
        ks += [log(k) for comp, k, _, _ in e.springs(kind) if k > 0]
        mf = e.mass_factors(kind)
        if mf is not None:
            ms += [log(w) for w, row in zip(*mf) if w > 0 and any(row[c] for c in prim)]
    if ks and ms:
        logs.append(0.5 * (float(np.median(ks)) - float(np.median(ms))))
    return float(np.mean(logs)) if logs else 0.0


def _range_error(log_s, what):
    return ModelError(
        f"{what}: natural frequencies are computed between {OMEGA_RANGE[0]:g} and "
        f"{OMEGA_RANGE[1]:g} rad/s (omega^2 times a mass must stay within double precision); "
        f"this chain's own frequency scale is about 10^{log_s / log(10):.0f} rad/s (from its "
        "parameters): express its lengths, masses and times in units that bring its "
        "frequencies nearer 1 rad/s")


def _find_top(model, n, log_s):
    """Smallest frequency of a geometric grid (ratio 8, around the chain's own scale) with at
    least ``n`` roots below it, refined to within 1/32, and the count there.  Raises
    ModelError outside OMEGA_RANGE."""
    ln8 = log(8.0)
    lo_l, hi_l = log(OMEGA_RANGE[0]), log(OMEGA_RANGE[1])
    k_lo, k_hi = -8, 8
    while True:
        ks = np.arange(k_lo, k_hi + 1)
        lg = np.clip(log_s + ln8 * ks, lo_l, hi_l)
        grid = np.unique(np.exp(lg))
        try:
            cnt = np.maximum.accumulate(model.count(grid))
        except ParameterError:
            raise _range_error(log_s, f"the lowest {n} natural frequencies of this "
                               "chain could not be reached") from None
        if cnt[-1] < n:
            if lg[-1] >= hi_l:
                raise _range_error(log_s, f"fewer than n={n} natural frequencies lie "
                                   f"below {OMEGA_RANGE[1]:g} rad/s")
            k_lo, k_hi = k_hi, k_hi + 16
            continue
        if cnt[0] >= n and n > model.n_rigid and lg[0] > lo_l:
            k_lo, k_hi = k_lo - 16, k_lo
            continue
        if cnt[0] > model.n_rigid and lg[0] <= lo_l:
            raise _range_error(log_s, f"natural frequencies lie below {OMEGA_RANGE[0]:g} rad/s")
        break
    hi = float(grid[np.flatnonzero(cnt >= n)[0]])
    fine = np.linspace(hi / 8, hi, 29)[1:]            # tighten to within 1/32 of the top
    c = model.count(fine)
    i = int(np.flatnonzero(np.maximum.accumulate(c) >= n)[0])
    return float(fine[i]), int(c[i])


def _finite_verification(model, omega, r, log_s):
    """Verification record of a chain with finitely many modes, all of them returned."""
    n = omega.size
    if n and omega.max() > 0:
        w_chk = 2.0 * float(omega.max())
        c = int(model.count(np.array(w_chk)))
        text = (f"the chain has {n} mode{'s' if n > 1 else ''} in all (one per degree of freedom with mass, "
                f"rank of M = {n}); count_below({w_chk:.6g}) = {c} at twice the highest "
                f"frequency; {n} returned ({r} rigid); every root bracketed by a count jump")
        return w_chk, c, text, c == n
    grid = np.exp(np.clip(log_s + np.log(8.0) * np.arange(-8, 9), log(OMEGA_RANGE[0]), log(OMEGA_RANGE[1])))
    cs = np.asarray(model.count(grid))
    span = f"omega = {grid[0]:.3g} .. {grid[-1]:.3g} rad/s (8^-8 .. 8^8 times the chain's scale)"
    if n == 0:
        text = ("the chain has no degree of freedom with mass (rank of M = 0), so no modes: "
                f"count_below(omega) = {int(cs.max())} for {span}")
    else:
        text = (f"the chain has {n} mode{'s' if n > 1 else ''} in all, all rigid (rank of M = {n} = "
                f"number of rigid-body motions, no elastic mode): count_below(omega) = {n} for {span}")
    return float(grid[-1]), int(cs[-1]), text, bool(np.all(cs == n))


def _free_states(chain, sysm, motions):
    """Station states of the free rigid motions (soft ones first, the rigid-body modes last),
    one array (n_st, s) each: exact, no force anywhere."""
    from fractions import Fraction

    from .rigid import positions

    if not motions.free:                          # a held chain: nothing to evaluate
        return ()
    X = positions(chain)
    els = chain.elements

    def station(j, x0):
        if not x0:
            return X[j]
        if not isinstance(X[j], tuple):
            return X[j] + Fraction(x0)
        t = x0 / els[j].length                     # a cut at x0 along the member's span
        dx, dy = els[j].span(chain.kind)
        return (X[j][0] + Fraction(t * dx), X[j][1] + Fraction(t * dy))

    st = [station(j, x0) for (j, x0, _, _) in (step[0] for step in sysm.steps)] + [X[-1]]
    return tuple(motions.states(v, st, sysm.s) for v in motions.free)


#: Shooting systems kept per chain (one per omega_top: per n or omega_max asked for).
_SHOOTING_KEPT = 8


def phase_scale(chain) -> PhaseScale:
    """:class:`~vibkit.mstmm.roots.PhaseScale` of the chain, built once per chain."""
    cache = chain.setup_cache()
    if "phase_scale" not in cache:
        cache["phase_scale"] = PhaseScale(chain)
    return cache["phase_scale"]


def _shooting(chain, omega_top, coarse):
    """The shooting system designed for ``omega_top`` with its mode layout and the states of
    the free rigid motions, ``(sysm, (layout, free_states))``: frequency-independent setup,
    built once per chain and ``omega_top`` (the last :data:`_SHOOTING_KEPT` kept)."""
    cache = chain.setup_cache().setdefault("shooting", {})
    key = float(omega_top)
    hit = cache.get(key)
    if hit is None:
        sysm = ScaledShooting(chain, omega_top, coarse.redundant_supports)
        hit = (sysm, (ModeLayout(sysm), _free_states(chain, sysm, coarse.motions)))
        if len(cache) >= _SHOOTING_KEPT:
            cache.pop(next(iter(cache)))
        cache[key] = hit
    return hit


def modes(chain, n: int | None = None, omega_max: float | None = None) -> ChainModes:
    """Natural frequencies and augmented eigenvectors of an MSTMM chain, none missed.

    Parameters
    ----------
    chain : Chain
    n : int, optional
        Number of lowest modes (rigid-body modes included), at most :data:`MAX_MODES`.
    omega_max : float, optional
        Return every mode strictly below this frequency [rad/s] (with ``n``: at most ``n``).
        One of ``n`` / ``omega_max`` is required when the chain has beams, rods or shafts;
        a purely lumped chain defaults to all its modes.

    Returns
    -------
    ChainModes

    Raises
    ------
    ModelError
        If ``chain`` is not a Chain, has a rigid motion without inertia, stiffnesses beyond
        what double precision resolves, or natural frequencies outside :data:`OMEGA_RANGE`.
    ParameterError
        Bad ``n`` / ``omega_max``, neither given for a chain with continuous members, ``n``
        larger than the number of modes of a lumped chain, or more than :data:`MAX_MODES`
        modes asked for (``n``, or the count below ``omega_max``).

    Notes
    -----
    Rigid-body modes from the structure; elastic roots bracketed by the Wittrick-Williams
    count ``J(omega)`` (exact) sampled evenly in the members' frequency parameter, polished
    all together on the scaled multiple-shooting determinant; multiple roots are brackets
    whose count jumps by ``m`` and that cannot be split below ``CLUSTER_RTOL``.  The augmented eigenvectors are
    null vectors of the scaled multiple-shooting matrix (banded inverse iteration) at each
    frequency, evaluated on demand.

    Examples
    --------
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0)], left="free", right="free")
    >>> m = tm.modes(c, n=4)
    >>> print(m.omega.round(4), m.rigid)
    [ 0.      0.     22.3733 61.6728]  [ True  True False False]
    """
    chain = check_chain(chain)
    if n is not None:
        n = positive_int("n", n)
    if omega_max is not None:
        omega_max = scalar("omega_max", omega_max, positive=True)
    members = _has_members(chain)
    if members and n is None and omega_max is None:
        raise ParameterError("modes needs n (number of modes) or omega_max for a chain with "
                             "beams, rods or shafts (they have infinitely many modes); got neither")
    if n is not None and n > MAX_MODES:
        raise ParameterError(
            f"n={n} is more than MAX_MODES={MAX_MODES} modes per call: the work grows as n^2 "
            "(n = 1000 takes minutes); ask for fewer modes" +
            (" (the chain has beams, rods or shafts, so it has infinitely many)" if members else ""))
    # the count's model: one piece per member (the model of count_below; exact for any
    # piece length, J_0 accounts for member poles), built once per chain
    coarse = chain_stiffness(chain)
    r = coarse.n_rigid
    cache = chain.setup_cache()
    if "log_scale" not in cache:
        cache["log_scale"] = _log_scale(chain)
    log_s = cache["log_scale"]
    if not members:
        total = coarse.mass_rank()
        if n is not None and n > total:
            raise ParameterError(f"n={n} but the chain has only {total} modes "
                                 f"(one per degree of freedom with mass)")
        if n is None and omega_max is None:
            n = total
    grid = None
    if omega_max is None:
        if n > 0:
            grid = _phase_grid(coarse, n)
        if grid is not None:
            omega_top, c_top = float(grid[0][-1]), int(grid[1][-1])
        elif n > 0:
            omega_top, c_top = _find_top(coarse, n, log_s)
        else:
            omega_top = float(np.exp(np.clip(log_s, -300, 300)))
            c_top = int(coarse.count(np.array(omega_top)))
    else:
        omega_top = omega_max
        c_max = c_top = int(coarse.count(np.array(omega_top)))
        if min(c_max, n if n is not None else c_max) > MAX_MODES:
            raise ParameterError(
                f"omega_max={omega_max:g} rad/s lies above {c_max} natural frequencies, more than "
                f"MAX_MODES={MAX_MODES} per call (the work grows as n^2); lower omega_max or "
                "pass n")
    sysm, layout = _shooting(chain, omega_top, coarse)
    target = c_top if n is None else min(n, c_top)
    target = max(target, 0)
    roots, mult = _elastic_roots(coarse, sysm, omega_top, r, target, grid)
    omega = np.concatenate([np.zeros(r), np.repeat(roots, mult)])
    multiplicity = np.concatenate([np.full(r, r, int) if r else np.zeros(0, int),
                                   np.repeat(mult, mult)])
    omega, multiplicity = omega[:target], multiplicity[:target]
    rigid = np.zeros(omega.size, bool)
    rigid[:min(r, omega.size)] = True
    found_below = int(np.sum(omega < omega_top)) if omega.size else 0
    ok = (found_below == target) and (target == c_top or n is not None)
    verification = (f"count_below({omega_top:.6g}) = {c_top}; {omega.size} returned "
                    f"({r} rigid, by structure; count at 0+ = {r}); every root bracketed by a "
                    "count jump")
    if not members and omega.size == coarse.mass_rank():
        # finitely many modes, all returned: say so, and count well above the highest one
        omega_top, c_top, verification, ok = _finite_verification(coarse, omega, r, log_s)
    if not ok:                                   # pragma: no cover - would be a bug
        raise ModelError(f"internal inconsistency in the mode count ({verification})")
    return ChainModes(chain, readonly(omega), readonly(rigid), readonly(multiplicity),
                      float(omega_top), c_top, verification, "mass", layout[0], layout[1], r)


def _disagreement(w: float) -> ModelError:
    """The count and the characteristic function place a root more than AGREE_RTOL apart."""
    return ModelError(
        f"the frequency count and the characteristic function disagree near {w:.10g} rad/s "
        f"by more than {AGREE_RTOL:g} (relative): the count rounds relative to the largest "
        "stiffness at a node, and this chain's stiffnesses differ by more than double precision "
        "resolves there (e.g. a spring 1e15 times stiffer, or softer, than the members it "
        "joins); make the joint rigid (one member) or the spring a Support")


def _phase_grid(model, n):
    """The count on a grid even in the members' summed frequency parameter ``u`` up to where
    ``n`` roots are expected (``u = pi (n + 1)``: member roots lie about ``pi`` apart in ``u``),
    in one count call; cut one point above the first point
    counting ``n`` or more, which becomes ``omega_top`` (so that root ``n``, even within the
    count's rounding of that first point, lies below it).  None (the geometric search of
    :func:`_find_top` decides) for a chain without members, or where the count there is below
    ``n`` (lumped parts or supports shift it) or above ``4 n`` (brackets would hold several
    roots each)."""
    scale = phase_scale(model.chain)
    if not (scale.A or scale.B):
        return None
    npts = max(8, 2 * (n + 1))
    # four points per expected root, at the odd multiples of pi/8: the roots of uniform
    # members lie near multiples of pi/4 for every end condition (pi apart, offset 0, 1/4,
    # 1/2 or 3/4 pi), and a grid point at a root would sit in the count's rounding window;
    # below u = 2 pi, where omega ~ u^2 makes the brackets widest relative to the root and
    # the fields are not yet periodic, eight (odd multiples of pi/16).  Measured on
    # cantilevers (1 and 100 members, 20 and 100 modes): 6 polishing calls and 5.6
    # evaluations per root, against 8 calls and 8 per root at two points per root (the
    # count's cost hardly depends on the number of points); eight per root everywhere puts
    # points on roots again.
    u = np.pi / 8 + np.pi / 4 * np.arange(2 * npts + 2)
    u = np.concatenate([np.pi / 16 * np.arange(1, 32, 2), u[u > 2 * np.pi]])
    w = scale.inverse(u)
    w = np.unique(w[w > 0])
    if w.size < 2 or w[0] < OMEGA_RANGE[0] or w[-1] > OMEGA_RANGE[1]:
        return None
    cnt = np.maximum.accumulate(np.asarray(model.count(w)))
    reach = np.flatnonzero(cnt >= n)
    if not reach.size or reach[0] + 1 >= w.size or cnt[-1] > 4 * n:
        return None
    i = int(reach[0]) + 1
    return w[:i + 1], cnt[:i + 1]


def _elastic_roots(model, sysm, omega_top, r, target, grid=None):
    """Elastic roots below ``omega_top`` (bracketed above 0 by the count) and multiplicities.

    The count is sampled on a grid even in the summed frequency parameter (:class:`~vibkit.mstmm.roots.PhaseScale`,
    two points per expected root; ``grid``: points and counts already sampled so, ending at
    ``omega_top``), brackets holding two or more roots are halved until each holds one (or is
    a cluster), and every isolated root is polished by :func:`illinois` from its bracket as
    the count left it.
    """
    scale = phase_scale(model.chain)
    if grid is None:
        npts = max(8, 2 * target)
        grid = scale.inverse(np.linspace(0.0, float(scale.forward(omega_top)), npts + 1)[1:])
        grid[-1] = omega_top
        grid = np.unique(grid[grid > 0])
        cnt = model.count(grid)
    else:
        grid, cnt = grid
    pts = np.concatenate([[0.0], grid])
    cnt = np.concatenate([[r], cnt])
    cnt = np.maximum.accumulate(cnt)
    for _ in range(MAX_ROUNDS):
        a, b, ca, cb = pts[:-1], pts[1:], cnt[:-1], cnt[1:]
        diff = cb - ca
        relevant = ca < target
        split = relevant & (((diff >= 2) & (b - a > CLUSTER_RTOL * b)) |
                            ((diff == 1) & (a == 0) & (r > 0)))
        if not split.any():
            break
        mids = scale.midpoints(a[split], b[split])
        cm = model.count(mids)
        pts = np.concatenate([pts, mids])
        cnt = np.concatenate([cnt, cm])
        order = np.argsort(pts, kind="stable")
        pts, cnt = pts[order], cnt[order]
        cnt = np.maximum.accumulate(cnt)       # the count is non-decreasing in omega
    a, b, ca, cb = pts[:-1], pts[1:], cnt[:-1], cnt[1:]
    diff = cb - ca
    keep = (diff > 0) & (ca < target)
    a, b, ca, diff = a[keep], b[keep], ca[keep], diff[keep]
    simple = diff == 1
    roots = np.empty(a.size)
    mult = diff.copy()
    if simple.any():
        sa, sb = a[simple], b[simple]
        rt, bad = illinois(sysm, sa, sb, scale)
        bad |= np.isnan(rt)                     # not converged in MAX_ROUNDS: as no sign change
        if bad.any():
            # no sign change of the characteristic function in the bracket: a bracket end
            # sat within the count's rounding window of the root (the count's rounding is
            # relative to the largest stiffness at a node, the characteristic function's is
            # not: a soft spring beside stiff ones widens the window).  Widen by NOISE_RTOL,
            # then 100 and 10^4 times more (never into a neighbouring bracket), and accept
            # the first widened bracket whose ends the count separates by exactly one root
            # and across which the characteristic function changes sign; if none, fall back
            # to nothing: a ModelError says the chain is too ill-conditioned (the count alone
            # would be off by its rounding window).
            idx = np.flatnonzero(bad)
            pos = np.flatnonzero(simple)[idx]                 # index among all brackets
            prev_end = np.where(pos > 0, b[np.maximum(pos - 1, 0)], 0.0)
            next_start = np.where(pos < a.size - 1, a[np.minimum(pos + 1, a.size - 1)], np.inf)
            for widen in (NOISE_RTOL, 100 * NOISE_RTOL, AGREE_RTOL):
                wa = np.maximum(sa[idx] * (1 - widen), prev_end)
                wb = np.minimum(sb[idx] * (1 + widen), next_start)
                ok = model.count(wb) - model.count(wa) == 1
                rt2, bad2 = illinois(sysm, wa, wb)
                good = ok & ~bad2 & np.isfinite(rt2)
                rt[idx[good]] = rt2[good]
                idx, prev_end, next_start = idx[~good], prev_end[~good], next_start[~good]
                if not idx.size:
                    break
            if idx.size:
                raise _disagreement(0.5 * (sa[idx[0]] + sb[idx[0]]))
        # the count must jump within AGREE_RTOL of every polished root (one count call): the
        # characteristic function's root and the count's jump are the same root
        # (never past the sampled points where the count is still ca below and ca + 1 above,
        # so that no neighbouring root is counted)
        sca = ca[simple]
        lo = np.maximum(rt * (1 - AGREE_RTOL), pts[np.searchsorted(cnt, sca, "left")])
        hi = np.minimum(rt * (1 + AGREE_RTOL), pts[np.searchsorted(cnt, sca + 1, "right") - 1])
        c2 = model.count(np.concatenate([lo, hi]))
        off = (c2[:rt.size] != sca) | (c2[rt.size:] != sca + 1)
        if off.any():
            raise _disagreement(float(rt[off][0]))
        roots[simple] = rt
    roots[~simple] = 0.5 * (a[~simple] + b[~simple])
    # a multiple root must have a null space of that dimension: the count's jump is checked
    # against the residuals of as many independent null vectors
    for w_c, m_c in zip(roots[~simple], mult[~simple]):
        res = sysm.residuals(w_c, sysm.null_states(w_c, int(m_c)))
        if np.max(res) > NULLITY_RTOL:
            raise ModelError(
                f"the count jumps by {int(m_c)} within {CLUSTER_RTOL:.1e} (relative) of "
                f"{w_c:.10g} rad/s, but only {int(np.sum(res <= NULLITY_RTOL))} null vector(s) "
                "exist there: the chain is too ill-conditioned to separate these frequencies")
    return roots, mult
