"""Solves of the dynamic stiffness Z(W) = K - W² M + i W C, frequency by frequency (internal).

Used by :mod:`vibkit.steady_state` (``harmonic_response``, ``frf``, ``periodic_response``).
Every Z(W) is solved as Zs = Z / sig² = K / sig² - (W / sig)² M + i (W / sig) C / sig with
sig the power of two just above W (exact scaling: nothing overflows for any finite W).

Storage
-------
The half-bandwidth b is read from the exact zeros of K, M and C (``_banded.half_bandwidth``).  Small
systems (n <= ``BATCH_N``) are solved as one stacked numpy solve per chunk of frequencies.
Larger ones are solved frequency by frequency with LAPACK: banded when b <= n / ``BAND_RATIO``
(``gttrf/gttrs`` for b = 1, a lumped chain; ``gbtrf/gbtrs`` otherwise, e.g. a FEM model),
dense (``getrf/getrs``) otherwise.  The banded LU is the dense LU with partial pivoting
restricted to the band (the same pivots: the entries outside the band are zeros), in
O(n b²) work instead of O(n³); an undamped Z is real and factorised in real arithmetic.

Resonance screen
----------------
The modal test of ``steady_state._check_resonance`` refuses W when a mode that the damping
does not reach has |omega_r² - W²| <= rho max(omega_r², W²) + 8 eps max(omega_max², W²)
(rho = ``RESONANCE_RTOL``), or W <= sqrt(8 eps) omega_max with a rigid-body mode.  It needs
every mode (an eigen-solution).  The screen finds the frequencies where that test can hit,
from what the solve has anyway, and the modal test then runs once, for all frequencies, only
if some frequency is suspect (it raises the error naming the mode and the frequency):

1. Bound.  Let A = D (K - W² M) D / sig² with D the power-of-two diagonal that brings
   max(K_ii, W² M_ii) / sig² into [0.5, 2) (so that the screen does not depend on units).
   If the modal test hits mode r, y = D⁻¹ X_r gives A y = ((omega_r² - W²) / W²) ws² M~ y
   (ws = W / sig, M~ = D M D), and the hit condition bounds |omega_r² - W²| by
   (rho W² + 8 eps max(lam, W²)) / (1 - rho) (lam >= omega_max²), so
   sigma_min(A) <= beta = 1.01 (rho ||ws² M~|| + 8 eps max(lam / sig² ||M~||, ||ws² M~||))
   (infinity norms, which bound the 2-norm of a symmetric matrix).  lam is a Gershgorin
   bound of the largest eigenvalue of (K, M): no eigen-solution.
2. Test.  For a lumped chain (M diagonal, K and C tridiagonal) the test is exact: LAPACK
   ``stebz`` counts the eigenvalues of T = M^-1/2 K M^-1/2 in the window
   W² +- 16 * 1.01 (rho W² + 8 eps max(lam, W²)) (two Sturm counts; the count is exact for a
   matrix within a few eps of T, and 16 times the modal test's window leaves room for the
   rounding of T and of the computed omega_r).  Otherwise ||A⁻¹|| is estimated by two steps
   of inverse iteration on two fixed pseudo-random vectors r:
   est = max ||A⁻² r|| / ||A⁻¹ r|| <= ||A⁻¹|| = 1 / sigma_min, and a frequency is suspect
   when ``SCREEN_MARGIN`` beta est >= 1.  That misses a hit only if both vectors are nearly
   orthogonal to the near-null vector v of A (|r.v| below sqrt(n) sigma_min /
   (SCREEN_MARGIN sigma_2), sigma_2 the next singular value); the estimate costs two solves
   with the LU of A (for an undamped system the LU of Z itself).  Small systems (stacked
   solves) use the exact ||A⁻¹||_F >= ||A⁻¹||_2 instead.  A long sweep (see
   :func:`_eigen_screen_from`) is screened once with the natural frequencies themselves
   (``vk.modes(shapes=False)``, no vectors), in the same widened window, where that is less
   work than an estimate per frequency.
3. Damping that reaches every mode: if C - tau M is positive definite with
   tau = 8 _CM_RTOL c (c >= lambda_max(C, M), a Gershgorin bound; _CM_RTOL the level below
   which the modal test counts a modal damping entry as rounding), every mode has
   X_rᵀ C X_r >= tau and the modal test can only hit the rigid-body rule: no per-frequency
   screen (one Cholesky per system).
4. W <= 1.01 sqrt(8 eps lam) is suspect (the rigid-body rule, decided by the modal test).

The structure, the bounds and the damping test are computed once per system
(:func:`pencil`; a System is immutable): a loop over single frequencies pays them once.
"""

from __future__ import annotations

import functools
import weakref

import numpy as np

from ._banded import half_bandwidth
from ._structure import EPS, pow2_exponents

#: Relative level of |omega_r² - W²| / max(omega_r², W²) at which an undamped mode resonates.
RESONANCE_RTOL = 1e3 * EPS
#: Rounding floor of the computed eigenvalues: 8 eps max(omega_max², W²).
RESONANCE_FLOOR = 8 * EPS
#: A frequency is suspect when this multiple of the bound beta reaches 1 / ||A⁻¹||.
SCREEN_MARGIN = 16.0
#: Systems up to this size are solved as stacked numpy solves (chunks of frequencies).
BATCH_N = 24
#: Banded storage when the half-bandwidth b <= n / BAND_RATIO.
BAND_RATIO = 8
_CHUNK = 2**20            # entries per chunk of stacked frequencies
_REACH_MAX_N = 10**4      # the reach test's rounding argument holds for n eps << 1e-11
_PROBES = 2
_SEED = 20240610
_STURM_WIDEN = 16         # the chains' eigenvalue window: 16 times the modal test's


def to_band(A: np.ndarray, b: int) -> np.ndarray:
    """General band storage for the LU (shape (2b + 1, n)): rows u = b + i - j of A, row b the
    diagonal, row b - k the k-th superdiagonal A[j - k, j] at column j (rows 0..b: LAPACK's
    upper band storage, as ``_banded.upper_band``), row b + k the k-th subdiagonal A[j + k, j]."""
    n = A.shape[0]
    out = np.zeros((2 * b + 1, n), A.dtype)
    for k in range(-b, b + 1):
        out[b - k, max(k, 0):n + min(k, 0)] = np.diagonal(A, k)
    return out


def _row_sums(A: np.ndarray, b: int | None, d: np.ndarray, absolute: bool = False) -> np.ndarray:
    """sum_j |A_ij| d_i d_j for every row i (d of shape (..., n)); A dense (b None) or band
    rows (see :func:`to_band`); ``absolute``: A holds |A| already."""
    if b is None:
        return d * (d @ (A if absolute else np.abs(A)))          # A symmetric
    n = A.shape[1]
    out = np.zeros(d.shape)
    for u in range(2 * b + 1):
        s = u - b                            # row i = j + s
        lo, hi = max(0, -s), min(n, n - s)   # columns j with 0 <= j + s < n
        out[..., lo + s:hi + s] += np.abs(A[u, lo:hi]) * d[..., lo:hi]
    return d * out


def scale(W: np.ndarray) -> np.ndarray:
    """sig = 1 for W <= 1, else the power of two just above W (exact scaling of Z)."""
    _, e = np.frexp(W)
    return np.where(W > 1, np.ldexp(1.0, e), 1.0)


def scale_for(p: "Pencil", W: np.ndarray) -> np.ndarray:
    """:func:`scale`, or ones where no entry of Z(W) can come near the float range.

    Scaling by powers of two commutes with rounding in the normal range, so the scaled and
    the unscaled solve give the same numbers there (bitwise); scaling is needed only where
    |Z_ij| <= K_max + W² M_max + W C_max (diagonals bound a PSD matrix's entries) might pass
    2^1000, which leaves a factor 2^23 for the growth of the LU."""
    return scale(W) if needs_scaling(p, W) else np.ones(W.shape)


def needs_scaling(p: "Pencil", W: np.ndarray) -> bool:
    """Whether :func:`scale_for` scales (an entry of some Z(W) might pass 2^1000)."""
    top = float(W.max())
    return not (top < 2.0**450 and max(p.kmax, top * top * p.mmax, top * p.cmax) < 2.0**1000)


class Pencil:
    """K, M, C of a system as solved frequency by frequency, with the screen's bounds.

    Built once per system (:func:`pencil` keeps it while the system lives): the storage
    (batched, banded or dense), ``lam`` >= omega_max², and ``screen`` (False when the damping
    reaches every mode, module docstring point 3).
    """

    def __init__(self, system):
        K, M, C = system.K, system.M, system.C
        n = system.n
        self.n = n
        self._system = weakref.ref(system)      # the cache must not keep its key alive
        nnz = [np.count_nonzero(A) for A in (K, M, C)]
        self.damped = nnz[2] > 0
        self.lumped = nnz[1] == np.count_nonzero(np.diagonal(M))
        self.kmax, self.mmax, self.cmax = (float(np.max(np.diagonal(A))) for A in (K, M, C))
        lim = n // BAND_RATIO
        if n <= BATCH_N:
            self.kind, self.b = "batched", None
        elif max(nnz) > n * (2 * lim + 1):          # more entries than the widest band holds
            self.kind, self.b = "dense", None
        else:
            bs = [half_bandwidth(A, lim) for A in (K, M, C)[:3 if self.damped else 2]]
            b = None if None in bs else max(bs)
            self.kind, self.b = ("banded", b) if b is not None else ("dense", None)
        if self.kind == "banded":
            self.K, self.M = to_band(K, self.b), to_band(M, self.b)
            self.C = to_band(C, self.b) if self.damped else np.zeros_like(self.K)
        else:
            self.K, self.M, self.C = K, M, C
        self._solvers, self._sturm, self._abs_M = {}, None, None
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            # Gershgorin: lambda_max(A, M) <= max_i sum_j |A_ij| d_i d_j / floor, with d = M_ii^-1/2
            # (lumped: floor 1, the rows of M^-1/2 A M^-1/2) or d = 2**e, the exact scaling to
            # a unit-size diagonal, and floor <= lambda_min(S M S); an overflow only gives an
            # infinite bound, i.e. every frequency suspect
            if self.lumped:
                d, floor = 1 / np.sqrt(np.diagonal(M)), 1.0
            else:
                d = np.ldexp(1.0, pow2_exponents(np.diagonal(M)))
                floor = self._mass_floor(self.M, d)

            def bound(A):
                top = float(np.max(_row_sums(A, self.b, d)))
                return top / floor * (1 + 1e-10) if floor > 0 else np.inf

            self.lam = bound(self.K)
            self.reach = self.damped and n <= _REACH_MAX_N and self._reaches_every_mode(bound(self.C))
        if not np.isfinite(self.lam):
            self.lam = np.inf
        self.rigid_limit = 1.01 * np.sqrt(RESONANCE_FLOOR * self.lam)   # module docstring, 4.
        self.screen = not self.reach      # undamped, or damping that may miss a mode

    # -- bounds (once per system) ----------------------------------------------------------
    def abs_M(self) -> np.ndarray:
        """|M| in this pencil's storage, kept after the first call (the screen takes the row
        sums of D |M| D at every frequency; a dense |M| costs as much as the sums)."""
        if self._abs_M is None:
            self._abs_M = np.abs(self.M)
            self._abs_M.setflags(write=False)
        return self._abs_M

    def _diag(self, A: np.ndarray) -> np.ndarray:
        return np.diagonal(A) if self.b is None else A[self.b]

    def _mass_floor(self, M: np.ndarray, d: np.ndarray) -> float:
        """A lower bound of lambda_min(Ms), Ms = D M D (D = diag(d), powers of two, unit-size
        diagonal; Ms SPD).

        Gershgorin where Ms is diagonally dominant; otherwise 1 / ||L^-1||_F² <= 1 /
        ||L^-1||_2² with the Cholesky factor Ms = L Lᵀ (dense: potrf and trtri, n³ / 3 each,
        no eigensolver) or the smallest eigenvalue of the band (eig_banded, O(n b²))."""
        rows = _row_sums(M, self.b, d)
        diag = self._diag(M) * d * d
        gersh = float(np.min(2 * diag - rows))
        if gersh > 0:
            return gersh * (1 - 1e-12)
        if self.b is None:
            from scipy.linalg.lapack import dpotrf, dtrtri

            L, info = dpotrf(M * d[:, None] * d[None, :], lower=1, clean=1)
            Li, info2 = dtrtri(L, lower=1) if info == 0 else (None, 1)
            # the computed inverse factor is accurate to ~kappa eps: a 1e-6 margin
            return 0.0 if info2 else (1 - 1e-6) / float(np.einsum("ij,ij->", Li, Li))
        from scipy.linalg import eig_banded

        Ms = np.zeros((self.b + 1, self.n))
        for u in range(self.b + 1):                  # upper rows u = b - k: M[j - k, j]
            k = self.b - u
            Ms[u, k:] = M[u, k:] * d[:self.n - k] * d[k:]
        low = float(eig_banded(Ms, eigvals_only=True, select="i", select_range=(0, 0))[0])
        # the computed eigenvalue is within a few n eps ||Ms|| of the exact one
        return low - 8 * self.n * EPS * float(np.max(rows))

    def _reaches_every_mode(self, c_bar: float) -> bool:
        """True if C - tau M is positive definite, tau = 8 _CM_RTOL c_bar (c_bar >= lambda_max(C, M));
        Cholesky, whose verdict a power-of-two diagonal scaling does not change."""
        from .damping import _CM_RTOL

        if not (np.isfinite(c_bar) and c_bar > 0):
            return False
        B = self.C - (8 * _CM_RTOL * c_bar) * self.M
        if self.b is None:
            try:
                np.linalg.cholesky(B)
            except np.linalg.LinAlgError:
                return False
            return True
        from scipy.linalg.lapack import dpbtrf

        return dpbtrf(B[:self.b + 1])[1] == 0

    @property
    def system(self):
        return self._system()

    # -- solvers (built on first use) -------------------------------------------------------
    def solver(self, complex_: bool) -> "_Lapack":
        if complex_ not in self._solvers:
            self._solvers[complex_] = _Lapack(self.kind, self.b, complex_)
        return self._solvers[complex_]

    def sturm(self) -> "_Sturm | None":
        """Eigenvalue counts of a lumped chain (b = 1), None for other systems."""
        if self._sturm is None and self.kind == "banded" and self.b == 1 and self.lumped \
                and np.isfinite(self.lam):
            self._sturm = _Sturm(self)
        return self._sturm


_PENCILS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def pencil(system) -> Pencil:
    """The :class:`Pencil` of ``system``, built on first use and kept while the (immutable)
    system lives."""
    p = _PENCILS.get(system)
    if p is None:
        p = _PENCILS[system] = Pencil(system)
    return p


# -- per-frequency solves -------------------------------------------------------------------------
class _Lapack:
    """One-shot solves (``sv``) and factor/solve pairs (``trf``/``trs``) for one storage; a
    factorisation with an exactly zero pivot gives None."""

    def __init__(self, kind: str, b, complex_: bool):
        from scipy.linalg import lapack

        t = "z" if complex_ else "d"
        self.b = b
        self.form = "dense" if kind == "dense" else ("tri" if b == 1 else "band")
        name = {"dense": ("gesv", "getrf", "getrs"), "tri": ("gtsv", "gttrf", "gttrs"),
                "band": ("gbsv", "gbtrf", "gbtrs")}[self.form]
        self._sv, self._trf, self._trs = (getattr(lapack, t + x) for x in name)

    def _ab(self, A):
        ab = np.zeros((3 * self.b + 1, A.shape[1]), A.dtype)
        ab[self.b:] = A
        return ab

    def sv(self, A, B):
        if self.form == "dense":
            x, info = self._sv(A, B, overwrite_a=True)[2:]
        elif self.form == "tri":
            x, info = self._sv(A[2, :-1], A[1], A[0, 1:], B)[3:]
        else:
            x, info = self._sv(self.b, self.b, self._ab(A), B, overwrite_ab=True)[2:]
        return None if info else x

    def trf(self, A):
        if self.form == "dense":
            lu, piv, info = self._trf(A, overwrite_a=True)
            return None if info else (lu, piv)
        if self.form == "tri":
            *f, info = self._trf(A[2, :-1], A[1], A[0, 1:])
            return None if info else f
        lu, piv, info = self._trf(self._ab(A), self.b, self.b, overwrite_ab=True)
        return None if info else (lu, piv)

    def trs(self, f, B):
        if self.form == "dense":
            return self._trs(f[0], f[1], B)[0]
        if self.form == "tri":
            return self._trs(*f, B)[0]
        return self._trs(f[0], self.b, self.b, B, f[1])[0]


@functools.lru_cache(maxsize=8)
def _probes(n: int) -> np.ndarray:
    """The screen's fixed pseudo-random vectors (n, _PROBES), read-only."""
    R = np.random.default_rng(_SEED).standard_normal((n, _PROBES))
    R.setflags(write=False)
    return R


def _screen_terms(p: Pencil, pe: np.ndarray, ws: np.ndarray):
    """D^-1 (chunk, n) and beta (chunk,) of the screen (module docstring, point 1)."""
    f = np.ldexp(1.0, -pe)[:, None]
    dK = (p._diag(p.K)[None] * f) * f
    dM = (ws * ws)[:, None] * p._diag(p.M)[None]
    e = pow2_exponents(np.maximum(dK, dM))
    rs = np.max(_row_sums(p.abs_M(), p.b, np.ldexp(1.0, e), absolute=True), axis=-1)   # ||D M D||_inf
    lam_s = (p.lam * f[:, 0]) * f[:, 0]                               # lam / sig²
    beta = 1.01 * rs * (RESONANCE_RTOL * ws * ws + RESONANCE_FLOOR * np.maximum(lam_s, ws * ws))
    return np.ldexp(1.0, -e), beta


class _Sturm:
    """Eigenvalue counts of a lumped chain (M diagonal, K tridiagonal) in a window around W²:
    LAPACK ``stebz`` on T = M^-1/2 K M^-1/2 (scaled by 2**-g), two Sturm counts per window
    (module docstring, point 2 for chains)."""

    def __init__(self, p: Pencil):
        from scipy.linalg.lapack import dstebz

        self.stebz = dstebz
        self.g = int(np.frexp(p.lam)[1])
        m = np.sqrt(p.M[1])
        self.d = np.ldexp(p.K[1] / m / m, -self.g)
        self.e = np.ldexp(p.K[0, 1:] / m[1:] / m[:-1], -self.g)
        self.lam = p.lam

    def suspect(self, W: float) -> bool:
        W2 = W * W
        h = _STURM_WIDEN * 1.01 * (RESONANCE_RTOL * W2 + RESONANCE_FLOOR * max(self.lam, W2))
        lo, hi = np.ldexp(W2 - h, -self.g), np.ldexp(W2 + h, -self.g)
        # abstol = the window: the count is all that is needed (no bisection to full accuracy)
        return self.stebz(self.d, self.e, 1, lo, hi, 1, 1, hi - lo, "E")[0] > 0


def _singular(label, k: int, W: float):
    from .errors import ParameterError

    return ParameterError("no steady state: the dynamic stiffness K - Omega^2 M + i Omega C is "
                          f"singular to working precision at {label(k, W)}")


class _Check:
    """The modal test, run at most once (at the first suspect frequency or failed solve)."""

    def __init__(self, check, screen: bool):
        self.check, self.done, self._screen = check, check is None, screen

    @property
    def screen(self) -> bool:
        """Whether the frequencies still need the per-frequency screen."""
        return self._screen and not self.done

    def __call__(self):
        if not self.done:
            self.done = True
            self.check()


def solve(p: Pencil, W: np.ndarray, F, check, label, sig=None) -> np.ndarray:
    """Xs (nW, n, m) with Zs(W_k) Xs[k] = F[:, k] (m = 1) or the identity (F None, m = n).

    ``check()`` is the modal resonance test on all of W (raises, or returns if there is no
    resonance); it is called at the first frequency the screen finds suspect, or before an
    exactly singular or non-finite solve is reported (``None``: resonance already decided).
    ``sig`` is ``scale(W)`` if the caller has it.
    """
    check = _Check(check, p.screen)
    sig = scale(W) if sig is None else sig
    pe = np.frexp(sig)[1] - 1                    # sig = 2**pe
    ws = W / sig
    if not check.done and (W[0] if W.size == 1 else W.min()) <= p.rigid_limit:
        check()                                  # the rigid-body rule: W (nearly) 0
    if check.screen and p.sturm() is None and W.size >= _eigen_screen_from(p):
        _eigen_screen(p, W, check)
    run = _batched if p.kind == "batched" else _loop
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        return run(p, W, pe, ws, F, check, label)


def _eigen_screen_from(p: Pencil) -> int:
    """Sweeps of at least this many frequencies are screened with the natural frequencies
    (one eigen-solution without vectors) instead of per-frequency estimates, where that is
    cheaper: the estimates cost a real LU per frequency for damping that may miss a mode,
    two triangular solves (and, per call, ~30 us) for an undamped system."""
    n = p.n
    if p.kind == "dense":
        return 4 if p.damped else max(8, n // 8)
    return 16 if p.kind == "batched" else max(16, n)


def _eigen_screen(p: Pencil, W: np.ndarray, check: "_Check") -> None:
    """The modal test's window, widened _STURM_WIDEN times, around every natural frequency
    (``vk.modes(shapes=False)``: the frequencies of the modal test itself): suspects run the
    modal test; none ends the screen.  If the eigen-solution refuses the system (a mode
    below the resolution of double precision), the per-frequency screen stays."""
    from .errors import VibkitError
    from .modal import modes

    try:
        lam = np.sort(modes(p.system, shapes=False).omega) ** 2
    except VibkitError:
        return
    with np.errstate(over="ignore"):
        W2 = W * W
        h = _STURM_WIDEN * 1.01 * (RESONANCE_RTOL * W2 + RESONANCE_FLOOR * np.maximum(lam[-1], W2))
    hit = np.searchsorted(lam, W2 + h, side="right") > np.searchsorted(lam, W2 - h, side="left")
    if np.any(hit):
        check()
    check._screen = False


def _stack(p: Pencil, pe, ws, sl, real: bool = True):
    """Zs for the frequencies sl, shape (c,) + storage: its real part A (None when ``real``
    is False and the system is damped) and, if damped, Zs itself (complex, else None).

    K / sig² is formed as (K * 2**-pe) * 2**-pe: multiplications by powers of two, exact
    wherever the result is representable (as K / sig / sig; np.ldexp is ~10x slower).  A
    damped Zs is written into its real and imaginary parts in place (K - ws² M and ws C:
    the same numbers as forming K - ws² M + i ws C, without the complex temporaries)."""
    w = ws[sl][:, None, None]
    scaled = bool(np.any(pe[sl]))
    f = np.ldexp(1.0, -pe[sl])[:, None, None] if scaled else None
    shape = (w.shape[0],) + p.K.shape
    Z = np.empty(shape, complex) if p.damped else None
    A = Z.real if p.damped else np.empty(shape)
    np.multiply(p.M[None], -(w * w), out=A)           # -(ws² M) + K = K - ws² M exactly
    if scaled:
        Ks = p.K[None] * f
        Ks *= f
        A += Ks
    else:
        A += p.K[None]
    if not p.damped:
        return A, None
    np.multiply(p.C[None], w * f if scaled else w, out=Z.imag)
    return (A.copy() if real else None), Z


def _batched(p, W, pe, ws, F, check, label):
    n = p.n
    out = np.empty((W.size, n, n if F is None else 1), complex)
    eye = np.eye(n)
    chunk = max(1, _CHUNK // (n * n))
    for lo in range(0, W.size, chunk):
        sl = slice(lo, lo + chunk)
        A, Z = _stack(p, pe, ws, sl)
        damped = Z is not None
        Z = Z if damped else A.astype(complex)
        rhs = eye[None] if F is None else F.T[sl, :, None]
        try:
            X = np.linalg.solve(Z, rhs)
            bad = ~np.isfinite(X).reshape(len(Z), -1).all(axis=1)
        except np.linalg.LinAlgError:
            X, bad = None, np.ones(len(Z), bool)
        if np.any(bad):
            k = lo + (_first_singular(Z, rhs) if X is None else int(np.flatnonzero(bad)[0]))
            check()
            raise _singular(label, k, float(W[k]))
        out[sl] = X
        if check.screen:
            # exact ||A^-1||_F >= ||A^-1||_2 = 1 / sigma_min (no estimate for small systems)
            Dinv, beta = _screen_terms(p, pe[sl], ws[sl])
            try:
                inv = X.real if (not damped and F is None) else np.linalg.solve(A, eye[None])
                fro = np.linalg.norm(Dinv[:, :, None] * inv * Dinv[:, None, :], axis=(1, 2))
                suspect = np.any(~np.isfinite(fro) | (SCREEN_MARGIN * beta * fro >= 1))
            except np.linalg.LinAlgError:
                suspect = True
            if suspect:
                check()
    return out


def _first_singular(Z, rhs) -> int:
    for j in range(len(Z)):
        try:
            x = np.linalg.solve(Z[j], rhs[min(j, len(rhs) - 1)])
        except np.linalg.LinAlgError:
            return j
        if not np.all(np.isfinite(x)):
            return j
    return 0


def _loop(p, W, pe, ws, F, check, label):
    n = p.n
    m = n if F is None else 1
    out = np.empty((W.size, n, m), complex)
    real, cplx = p.solver(False), p.solver(True)
    sturm = p.sturm() if check.screen else None
    R = _probes(n) if check.screen and sturm is None else None
    eye = np.eye(n) if F is None else None
    if F is not None and not p.damped:   # undamped solves are real: F as one or two real columns
        Fre = F.real if not np.any(F.imag) else None
    chunk = max(1, _CHUNK // p.K.size)
    for lo in range(0, W.size, chunk):
        sl = slice(lo, lo + chunk)
        probe = check.screen and sturm is None
        A, Z = _stack(p, pe, ws, sl, real=probe)       # the real part only for the probes
        nk = (A if Z is None else Z).shape[0]
        # a dense Zs is symmetric: its transpose is the same matrix in the Fortran order that
        # LAPACK overwrites in place (no copy); band rows are copied by the wrappers
        own = (lambda X: X.T) if p.kind == "dense" else (lambda X: X)
        if probe:
            Dinv, beta = _screen_terms(p, pe[sl], ws[sl])
        for j in range(nk):
            k = lo + j
            if sturm is not None and check.screen and sturm.suspect(float(W[k])):
                check()
            probe = probe and check.screen
            if F is None:
                rhs = eye
            elif Z is not None:
                rhs = F[:, k:k + 1]
            else:
                rhs = Fre[:, k:k + 1] if Fre is not None else np.stack([F[:, k].real, F[:, k].imag], 1)
            if not probe:
                X = (real if Z is None else cplx).sv(own((A if Z is None else Z)[j]), rhs)
                if X is None:
                    check()
                    raise _singular(label, k, float(W[k]))
                fa = Y = None
            elif Z is None:                    # undamped: the LU of Zs = A serves the screen
                fa = real.trf(own(A[j]))
                if fa is None:
                    check()
                    raise _singular(label, k, float(W[k]))
                sol = real.trs(fa, np.hstack([rhs, Dinv[j][:, None] * R]))
                X, Y = sol[:, :-_PROBES], sol[:, -_PROBES:]
            else:
                X = cplx.sv(own(Z[j]), rhs)
                if X is None:
                    check()
                    raise _singular(label, k, float(W[k]))
                fa = real.trf(own(A[j]))
                Y = None if fa is None else real.trs(fa, Dinv[j][:, None] * R)
            if Z is None and X.shape[1] == 2 * m:
                out[k] = X[:, :m] + 1j * X[:, m:]
            else:
                out[k] = X
            if probe and _suspect(real, fa, Y, Dinv[j], beta[j]):
                check()
        bad = ~np.isfinite(out[sl]).reshape(nk, -1).all(axis=1)
        if np.any(bad):
            k = lo + int(np.flatnonzero(bad)[0])
            check()
            raise _singular(label, k, float(W[k]))
    return out


def _suspect(lap: _Lapack, fa, Y, Dinv, beta) -> bool:
    """One more inverse-iteration step from Y = A_s^-1 D^-1 R: True if the estimate of
    ||A^-1|| (A = D A_s D) reaches 1 / (SCREEN_MARGIN beta) (module docstring, point 2)."""
    if fa is None:
        return True
    Y1 = Dinv[:, None] * Y                                       # A^-1 r
    Y2 = Dinv[:, None] * lap.trs(fa, Dinv[:, None] * Y1)         # A^-2 r
    ratio = np.einsum("ij,ij->j", Y2, Y2) / np.einsum("ij,ij->j", Y1, Y1)
    est2 = float(np.max(ratio))                                  # est² = max ||A^-2 r||² / ||A^-1 r||²
    return not np.isfinite(est2) or (SCREEN_MARGIN * beta) ** 2 * est2 >= 1
