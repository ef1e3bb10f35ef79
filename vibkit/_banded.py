"""Structure of the undamped eigenvalue problem: dense, tridiagonal and banded pencils (internal).

:func:`vibkit.modes` solves ``K X = M X Lambda`` after exact power-of-two scalings (``Ms = S M
S`` with a unit-size diagonal, ``Ks = 2**-g S K S``; eigenvectors ``S Y``, eigenvalues ``2**g``
times).  Which solver runs is decided by the structure of the stored matrices -- which entries
are exactly zero -- never by their sizes:

* :class:`TridiagonalPencil`: M diagonal and K tridiagonal (a lumped chain, ``vk.chain``).  The
  symmetric scaling ``D^-1/2 Ks D^-1/2`` (D = diag Ms) is tridiagonal; LAPACK ``stevd``
  (divide and conquer, what a dense ``eigh(K, M)`` runs after reducing to this very matrix)
  gives every mode, bisection and inverse iteration (``stebz``, ``stein``) the lowest k.
* :class:`BandPencil`: K and M banded (half-bandwidth ``b`` with ``8 b <= n``: finite
  elements numbered along a chain).  Every mode: the standard form ``U^-T Ks U^-1`` with the
  banded Cholesky factor ``Ms = U^T U`` formed by banded triangular solves (``O(n^2 b)``,
  where a dense ``eigh(K, M)`` spends ``~2 n^3`` on its Cholesky factor, reduction and
  back-substitution).  The lowest k: shift-invert subspace iteration on the band with the
  count verified by Sylvester's law of inertia (:mod:`vibkit._shift_invert`), else bisection on
  the tridiagonal reduction of that standard form.  Products, shifted solves and the rigid-body
  test work on the band.
* :class:`DensePencil`: anything else, with :func:`scipy.linalg.eigh` on the pencil.

Every pencil offers the same operations (``eig``, ``lam_max``, products ``K``, ``M``,
``absK``, ``solve_shifted`` and ``rigid``), so that :mod:`vibkit._eigensolve` runs one
algorithm -- rigid modes, refinement of the low modes, clusters -- on all of them.

The rigid-body test on a band (:func:`band_rigid_basis`) is the test of
:func:`vibkit._structure.rigid_basis` (static modes of the coordinates whose condensed
stiffness is below ``CANDIDATE_PIVOT``, decided by the energy test) with the candidates found
by a banded Cholesky factorisation that defers such a coordinate instead of pivoting: a
coordinate whose pivot, given the coordinates before it, is below the filter (or not
positive) is set aside and the factorisation repeated without it.  For a positive
semidefinite K this finds every null vector: the last coordinate that a null vector moves
gets a zero pivot, whatever happens elsewhere.
"""

from __future__ import annotations

import numpy as np

from ._structure import CANDIDATE_PIVOT, EPS, _condense, pow2_exponents, rigid_basis, unit_diagonal

__all__ = ["pencil", "half_bandwidth", "band_rigid_basis", "DensePencil", "TridiagonalPencil",
           "BandPencil"]

#: Subsets of at most n / SUBSET_FRACTION modes are computed alone (bisection and inverse
#: iteration, LAPACK subset drivers); larger ones as part of the whole spectrum.
SUBSET_FRACTION = 5


def half_bandwidth(A: np.ndarray, limit: int) -> int | None:
    """Smallest b with ``A[i, j] == 0`` exactly for ``|i - j| > b``, or None if that b
    exceeds ``limit``."""
    total = np.count_nonzero(A)
    inside = np.count_nonzero(np.diagonal(A))
    for b in range(0, min(limit, A.shape[0] - 1) + 1):
        if b:
            inside += np.count_nonzero(np.diagonal(A, b)) + np.count_nonzero(np.diagonal(A, -b))
        if inside == total:
            return b
    return None


def upper_band(A: np.ndarray, b: int) -> np.ndarray:
    """LAPACK upper band storage ``ab[b + i - j, j] = A[i, j]`` (shape ``(b + 1, n)``)."""
    n = A.shape[0]
    ab = np.zeros((b + 1, n))
    for i in range(b + 1):
        ab[b - i, i:] = np.diagonal(A, i)
    return ab


def _band_exponents(e: np.ndarray, b: int) -> np.ndarray:
    """``E[b - i, j] = e[j - i] + e[j]``: the scaling exponent of every band entry."""
    E = np.zeros((b + 1, e.size), int)
    for i in range(b + 1):
        E[b - i, i:] = e[: e.size - i] + e[i:]
    return E


def _band_valid(b: int, n: int) -> np.ndarray:
    """Mask of the band storage entries that lie inside the matrix."""
    valid = np.ones((b + 1, n), bool)
    for i in range(1, b + 1):
        valid[b - i, :i] = False
    return valid


def _band_sparse(ab: np.ndarray):
    """The symmetric matrix of an upper band as a CSR array."""
    from scipy.sparse import csr_array, dia_array

    b, n = ab.shape[0] - 1, ab.shape[1]
    offsets, data = [0], [ab[b]]
    for i in range(1, b + 1):
        up = np.zeros(n)
        up[i:] = ab[b - i, i:]              # dia storage: data[k, j] = A[j - off, j]
        low = np.zeros(n)
        low[: n - i] = ab[b - i, i:]        # A[j + i, j] = A[j, j + i]
        offsets += [i, -i]
        data += [up, low]
    return csr_array(dia_array((np.array(data), np.array(offsets)), shape=(n, n)))


def _band_dense(ab: np.ndarray) -> np.ndarray:
    """The symmetric matrix of an upper band, dense (Fortran order, for LAPACK)."""
    b, n = ab.shape[0] - 1, ab.shape[1]
    A = np.zeros((n, n), order="F")
    for i in range(b + 1):
        j = np.arange(i, n)
        A[j - i, j] = A[j, j - i] = ab[b - i, i:]
    return A


def _row_nonzeros(ab: np.ndarray) -> int:
    """Largest number of non-zero entries in a row of the symmetric banded matrix."""
    b, n = ab.shape[0] - 1, ab.shape[1]
    count = (ab[b] != 0).astype(int)
    for i in range(1, b + 1):
        nz = (ab[b - i, i:] != 0).astype(int)
        count[i:] += nz
        count[: n - i] += nz
    return max(int(count.max()), 1) if n else 1


def _band_take(ab: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Upper band of ``A[idx][:, idx]`` (idx increasing: the half-bandwidth does not grow)."""
    if idx.size == ab.shape[1]:
        return ab
    S = _band_sparse(ab)[idx][:, idx]
    b, m = ab.shape[0] - 1, idx.size
    out = np.zeros((b + 1, m))
    for i in range(min(b, max(m - 1, 0)) + 1):
        out[b - i, i:] = S.diagonal(i)
    return out


def _band_unit_diagonal(ab: np.ndarray):
    """:func:`vibkit._structure.unit_diagonal` of a banded matrix: ``(B band, e)``."""
    b = ab.shape[0] - 1
    e = pow2_exponents(ab[b])
    return np.ldexp(ab, _band_exponents(e, b)), e


def _band_static_modes(B: np.ndarray):
    """Candidate static modes of the unit-diagonal band ``B`` (module docstring).

    Returns ``Y`` (columns: unit displacement at a candidate coordinate, the other candidates
    held at zero, static equilibrium everywhere else), like the dense ``dpstrf`` candidates.
    """
    from scipy.linalg import cho_solve_banded
    from scipy.linalg.lapack import dpbtrf

    b, n = B.shape[0] - 1, B.shape[1]
    keep, cand = np.arange(n), []
    c = None
    while keep.size:
        c, info = dpbtrf(_band_take(B, keep))
        stop = info - 1 if info > 0 else keep.size
        small = np.flatnonzero(c[b, :stop] ** 2 <= CANDIDATE_PIVOT)
        j = int(small[0]) if small.size else (stop if info > 0 else -1)
        if j < 0:
            break
        cand.append(int(keep[j]))
        keep = np.delete(keep, j)
    Y = np.zeros((n, len(cand)))
    if cand:
        Y[cand, np.arange(len(cand))] = 1.0
        if keep.size:
            S = _band_sparse(B)
            rows = S[keep]
            solve = lambda R: cho_solve_banded((c, False), R)    # noqa: E731
            Y[keep] = -solve(rows[:, cand].toarray())
            # one step of iterative refinement of the equilibrium rows
            Y[keep] -= solve(rows @ Y)
    return Y


def band_rigid_basis(ab: np.ndarray) -> np.ndarray:
    """Rigid-body modes (columns, not normalised) of the symmetric positive semidefinite K
    given by its upper band: :func:`vibkit._structure.rigid_basis` on a band."""
    b, n = ab.shape[0] - 1, ab.shape[1]
    diag = ab[b]
    free = np.flatnonzero(diag == 0)
    out = [np.zeros((n, free.size))]
    out[0][free, np.arange(free.size)] = 1.0
    idx = np.flatnonzero(diag != 0)
    if idx.size:
        Kf = _band_take(ab, idx)
        B, e = _band_unit_diagonal(Kf)
        Y = _band_static_modes(B)
        if Y.shape[1]:
            tau = 2 * _row_nonzeros(Kf) * EPS          # RIGID_TAU of the dense test
            Y = _condense(_band_sparse(Kf), _band_sparse(B), e, Y, tau)
            X = np.zeros((n, Y.shape[1]))
            X[idx] = np.ldexp(Y, e[:, None])
            out.append(X)
    return np.concatenate(out, axis=1)


def _eigen_exponent(K_entries: np.ndarray, E: np.ndarray) -> int:
    """g of the scaled pencil: the largest binary exponent of the scaled K, rounded up to even."""
    nz = K_entries != 0
    g = int(np.max(np.frexp(K_entries[nz])[1] + E[nz])) if np.any(nz) else 0
    return g + g % 2


def _apply_q(c: np.ndarray, tau: np.ndarray, Z: np.ndarray, nb: int = 64) -> np.ndarray:
    """``Q Z`` for the orthogonal ``Q`` of LAPACK ``dsytrd`` (lower): ``Q = H(0) ... H(n-2)``,
    ``H(i) = I - tau_i v v^T`` with ``v[i + 1] = 1`` and ``v[i + 2:] = c[i + 2:, i]``, applied in
    blocks of ``nb`` reflectors as ``I - V T V^T`` (the compact WY form of LAPACK ``dlarft``)."""
    n = c.shape[0]
    V = np.tril(c, -2)
    V[np.arange(1, n), np.arange(n - 1)] = 1.0
    Z = Z.copy()
    for j0 in range(((n - 2) // nb) * nb, -1, -nb):
        j1 = min(j0 + nb, n - 1)
        Vb, t = V[j0 + 1:, j0:j1], tau[j0:j1]
        G = Vb.T @ Vb
        T = np.zeros((j1 - j0, j1 - j0))
        for j in range(j1 - j0):
            T[j, j] = t[j]
            T[:j, j] = -t[j] * (T[:j, :j] @ G[:j, j])
        Z[j0 + 1:] -= Vb @ (T @ (Vb.T @ Z[j0 + 1:]))
    return Z


class _StandardForm:
    """A dense standard form ``C`` (``_standard()``, eigenvectors ``_back(Y)``), reduced once to
    the tridiagonal ``T = Q^T C Q`` when a subset or the largest eigenvalue is asked for:
    bisection and inverse iteration on T (``stebz``, ``stein``), then ``Q`` and ``_back``."""

    _tri = None

    def _reduced(self):
        if self._tri is None:
            from scipy.linalg.lapack import dsytrd, dsytrd_lwork

            lwork, _ = dsytrd_lwork(self.n, lower=1)
            c, d, e, tau, _ = dsytrd(self._standard(), lower=1, lwork=max(int(lwork), 1))
            self._tri = (c, d, e, tau)
        return self._tri

    def _tri_eig(self, hi: int, vectors: bool):
        from scipy.linalg import eigh_tridiagonal

        c, d, e, tau = self._reduced()
        kw = dict(select="i", select_range=(0, hi - 1)) if hi < self.n else {}
        out = eigh_tridiagonal(d, e, eigvals_only=not vectors, **kw)
        lam, Z = (out, None) if not vectors else out
        if not kw:
            self._all(lam)
        return lam[:hi], (self._back(_apply_q(c, tau, Z[:, :hi])) if vectors else None)

    def count_below(self, sigma: float) -> int:
        """Number of eigenvalues <= sigma (bisection on the tridiagonal reduction)."""
        from scipy.linalg import eigh_tridiagonal

        _, d, e, _ = self._reduced()
        if self.n == 1:
            return int(d[0] <= sigma)
        return len(eigh_tridiagonal(d, e, eigvals_only=True, select="v", select_range=(-np.inf, sigma)))

    def _lam_max(self) -> float:
        from scipy.linalg import eigh_tridiagonal

        _, d, e, _ = self._reduced()
        if self.n == 1:
            return float(d[0])
        return float(eigh_tridiagonal(d, e, eigvals_only=True, select="i",
                                      select_range=(self.n - 1, self.n - 1))[0])


class _Pencil:
    """Common part: the scaling (``e``, ``g``), the structural rigid basis if known."""

    n: int
    e: np.ndarray
    g: int
    m_nz: int
    known_rigid: np.ndarray | None = None
    _top: float | None = None

    def lam_max(self) -> float:
        """The largest eigenvalue (from a whole spectrum already computed, else on its own)."""
        if self._top is None:
            self._top = self._lam_max()
        return self._top

    def _all(self, lam: np.ndarray) -> np.ndarray:
        """Note the largest of a whole spectrum just computed."""
        self._top = float(lam[-1])
        return lam

    def rigid(self) -> np.ndarray:
        """Rigid-body modes in scaled coordinates (structural if the model knows them)."""
        if self.known_rigid is not None:
            return np.ldexp(self.known_rigid, -self.e[:, None])
        return self._rigid()

    def _subset(self, hi: int) -> bool:
        return hi < self.n and hi * SUBSET_FRACTION <= self.n

    def modal_masses(self, X: np.ndarray) -> np.ndarray:
        """diag(X^T M X) of the columns of X."""
        return np.einsum("ir,ir->r", X, self.M(X))


class DensePencil(_StandardForm, _Pencil):
    """Dense matrices: :func:`scipy.linalg.eigh` on the scaled pencil (subsets: its standard
    form ``L^-1 Ks L^-T``, ``Ms = L L^T``, reduced to tridiagonal once)."""

    structure = "dense"

    def __init__(self, M: np.ndarray, K: np.ndarray):
        Ms, e = unit_diagonal(M)
        E = e[:, None] + e[None, :]
        self.g = _eigen_exponent(K, E)
        self.Ms, self.Ks, self.e, self.n = Ms, np.ldexp(K, E - self.g), e, M.shape[0]
        self.m_nz = int(np.max(np.count_nonzero(self.Ks, axis=1))) if self.n else 1
        self._absK = None
        self._L = None

    def _standard(self):
        from scipy.linalg.lapack import dsygst

        self._L = np.linalg.cholesky(self.Ms)
        return dsygst(self.Ks, self._L, itype=1, lower=1)[0]

    def _back(self, Y):
        from scipy.linalg import solve_triangular

        return solve_triangular(self._L, Y, lower=True, trans="T")

    def eig(self, hi: int, vectors: bool):
        from scipy.linalg import eigh

        if self._subset(hi) or (not vectors and self._tri is not None):
            return self._tri_eig(hi, vectors)
        out = eigh(self.Ks, self.Ms, eigvals_only=not vectors)
        lam, X = (out, None) if not vectors else out
        return self._all(lam)[:hi], (X[:, :hi] if vectors else None)

    def K(self, V):
        return self.Ks @ V

    def M(self, V):
        return self.Ms @ V

    def absK(self, V):
        if self._absK is None:
            self._absK = np.abs(self.Ks)
        return self._absK @ V

    def solve_shifted(self, sigma: float, R: np.ndarray):
        """``(K + sigma M)^-1 R`` by Cholesky on the unit-diagonal form; None if not definite."""
        from scipy.linalg import solve_triangular

        B, e = unit_diagonal(self.Ks + sigma * self.Ms)
        try:
            L = np.linalg.cholesky(B)
        except np.linalg.LinAlgError:
            return None
        W = solve_triangular(L, solve_triangular(L, np.ldexp(R, e[:, None]), lower=True),
                             lower=True, trans="T")
        return np.ldexp(W, e[:, None])

    def _rigid(self):
        return rigid_basis(self.Ks)


class _BandOps(_Pencil):
    """Products, shifted solves and the rigid test on the scaled bands ``self.kb``, ``self.mb``."""

    def _setup(self, mb: np.ndarray, kb: np.ndarray) -> None:
        b = kb.shape[0] - 1
        e = pow2_exponents(mb[b])
        E = _band_exponents(e, b)
        valid = _band_valid(b, mb.shape[1])
        self.g = _eigen_exponent(kb[valid], E[valid])
        self.e, self.n, self.b = e, mb.shape[1], b
        self.mb, self.kb = np.ldexp(mb, E), np.ldexp(kb, E - self.g)
        self.m_nz = _row_nonzeros(self.kb)
        self._ops = {}

    def _op(self, name: str):
        if name not in self._ops:
            band = {"K": self.kb, "M": self.mb, "absK": np.abs(self.kb)}[name]
            self._ops[name] = _band_sparse(band)
        return self._ops[name]

    def K(self, V):
        return self._op("K") @ V

    def M(self, V):
        return self._op("M") @ V

    def absK(self, V):
        return self._op("absK") @ V

    def solve_shifted(self, sigma: float, R: np.ndarray):
        from scipy.linalg import cho_solve_banded
        from scipy.linalg.lapack import dpbtrf

        B, e = _band_unit_diagonal(self.kb + sigma * self.mb)
        c, info = dpbtrf(B)
        if info != 0:
            return None
        return np.ldexp(cho_solve_banded((c, False), np.ldexp(R, e[:, None])), e[:, None])

    def _rigid(self):
        return band_rigid_basis(self.kb)


class TridiagonalPencil(_BandOps):
    """M diagonal, K tridiagonal: the tridiagonal standard form ``D^-1/2 Ks D^-1/2``."""

    structure = "tridiagonal"

    def __init__(self, M: np.ndarray, K: np.ndarray):
        self._setup(upper_band(M, 1), upper_band(K, 1))
        self.r = 1.0 / np.sqrt(self.mb[1])
        self.d = self.kb[1] * self.r**2
        self.off = self.kb[0, 1:] * self.r[:-1] * self.r[1:]

    def M(self, V):
        return self.mb[1][:, None] * V

    def modal_masses(self, X: np.ndarray) -> np.ndarray:
        return self.mb[1] @ (X * X)

    def eig(self, hi: int, vectors: bool):
        from scipy.linalg import eigh_tridiagonal

        kw = dict(select="i", select_range=(0, hi - 1)) if self._subset(hi) else {}
        out = eigh_tridiagonal(self.d, self.off, eigvals_only=not vectors, **kw)
        lam, Y = (out, None) if not vectors else out
        if not kw:
            self._all(lam)
        return lam[:hi], (self.r[:, None] * Y[:, :hi] if vectors else None)

    def count_below(self, sigma: float) -> int:
        """Number of eigenvalues <= sigma (bisection)."""
        from scipy.linalg import eigh_tridiagonal

        if self.n == 1:
            return int(self.d[0] <= sigma)
        return len(eigh_tridiagonal(self.d, self.off, eigvals_only=True, select="v",
                                    select_range=(-np.inf, sigma)))

    def _lam_max(self) -> float:
        from scipy.linalg import eigh_tridiagonal

        if self.n == 1:
            return float(self.d[0])
        return float(eigh_tridiagonal(self.d, self.off, eigvals_only=True, select="i",
                                      select_range=(self.n - 1, self.n - 1))[0])


class BandPencil(_StandardForm, _BandOps):
    """K and M banded: the standard form ``U^-T Ks U^-1`` (``Ms = U^T U``, banded U)."""

    structure = "banded"

    def __init__(self, M: np.ndarray, K: np.ndarray, b: int):
        from scipy.linalg.lapack import dpbtrf

        self._setup(upper_band(M, b), upper_band(K, b))
        U, info = dpbtrf(self.mb)
        if info != 0:       # System accepted M as positive definite: only a rounding edge
            raise np.linalg.LinAlgError("banded Cholesky of the unit-diagonal mass matrix failed")
        self.U = U
        self._C = None

    def _standard(self):
        from scipy.linalg.lapack import dtbtrs

        if self._C is None:
            W = dtbtrs(self.U, _band_dense(self.kb), uplo="U", trans="T", overwrite_b=1)[0]
            # W = U^-T K; C = W U^-1 is symmetric, so C = C^T = U^-T W^T
            self._C = dtbtrs(self.U, W.T, uplo="U", trans="T", overwrite_b=1)[0]
        return self._C

    def _back(self, Y):
        from scipy.linalg.lapack import dtbtrs

        return dtbtrs(self.U, np.asfortranarray(Y), uplo="U", trans="N", overwrite_b=1)[0]

    def eig(self, hi: int, vectors: bool):
        from scipy.linalg import eigh

        from . import _shift_invert

        if self._subset(hi) and self._tri is None:
            out = _shift_invert.lowest(self, hi, self.lam_max())
            if out is not None:
                return out[0], (out[1] if vectors else None)
        if self._subset(hi) or not vectors:
            return self._tri_eig(hi, vectors)
        C, self._C = self._standard(), None          # overwritten by LAPACK, not kept
        lam, Y = eigh(C, driver="evd", overwrite_a=True, check_finite=False)
        return self._all(lam)[:hi], self._back(Y[:, :hi])

    def count_below(self, sigma: float) -> int:
        """Number of eigenvalues below sigma: Sylvester's inertia of the band ``K - sigma M``
        (the tridiagonal reduction's bisection once that exists)."""
        from . import _shift_invert

        if self._tri is not None:
            return super().count_below(sigma)
        return _shift_invert._count_below(self, sigma)

    def _lam_max(self) -> float:
        from . import _shift_invert

        top = None if self._tri is not None else _shift_invert.lam_max(self)
        return top if top is not None else super()._lam_max()


def pencil(M: np.ndarray, K: np.ndarray, *, banded: bool = True) -> _Pencil:
    """The pencil of the system matrices, chosen by their structure (``banded=False``: dense)."""
    n = M.shape[0]
    if banded:
        bm = half_bandwidth(M, max(n // 8, 1))
        bk = half_bandwidth(K, max(n // 8, 1))
        if bm == 0 and bk is not None and bk <= 1:
            return TridiagonalPencil(M, K)
        if bm is not None and bk is not None and 8 * max(bm, bk) <= n:
            return BandPencil(M, K, max(bm, bk, 1))
    return DensePencil(M, K)
