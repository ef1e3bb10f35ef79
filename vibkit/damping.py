"""Viscous damping: Rayleigh and modal damping, the proportionality test, complex modes.

Equations of motion ``M x'' + C x' + K x = f``.  With the undamped, mass-normalised modes
``X`` (``Xᵀ M X = I``, ``Xᵀ K X = diag(omega²)``) the modal damping matrix is
``C_m = Xᵀ C X``.  Damping is *proportional* (classical) when ``C_m`` is diagonal: the
undamped modes then decouple the damped equations and each mode obeys

    q_r'' + 2 zeta_r omega_r q_r' + omega_r² q_r = X_rᵀ f.

Caughey and O'Kelly: this happens exactly when ``C M⁻¹ K = K M⁻¹ C``.  Otherwise the modes
are complex: the roots ``s`` of ``det(s² M + s C + K) = 0`` from the state-space problem.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array, readonly, scalar
from .errors import DefinitenessError, ParameterError, ShapeError
from .modal import Modes, modes
from .system import System

__all__ = ["rayleigh", "RayleighCoefficients", "rayleigh_coefficients", "modal_damping",
           "proportionality_residual", "is_proportional", "DampingRatios", "damping_ratios",
           "ComplexModes", "complex_modes", "PROPORTIONAL_RTOL"]

#: Default relative tolerance of :func:`is_proportional`.
PROPORTIONAL_RTOL = 1e-9
#: Entries of C_m = XᵀCX below this fraction of max|C_m| are rounding noise and set to 0.
_CM_RTOL = 1e-11


def _check_system(system) -> System:
    if not isinstance(system, System):
        raise ParameterError(f"system must be a vibkit System; got {type(system).__name__}")
    return system


# -- shared modal basis (internal, also used by vibkit.response) --------------------------
@dataclass(frozen=True, eq=False)
class _ModalBasis:
    """Mass-normalised undamped modes rotated so that C_m is as diagonal as possible."""

    omega: np.ndarray      # (n,) rad/s
    X: np.ndarray          # (n, n) columns, XᵀMX = I
    rigid: np.ndarray      # (n,) bool
    Cm: np.ndarray         # (n, n) XᵀCX with rounding noise removed  [1/s]
    coupled: np.ndarray    # (n,) bool: mode has a non-zero off-diagonal damping entry
    modes: Modes

    @property
    def c(self) -> np.ndarray:
        """Diagonal modal damping coefficients c_r = 2 zeta_r omega_r [1/s]."""
        return np.diag(self.Cm).copy()


def _times(A: np.ndarray, X: np.ndarray) -> np.ndarray:
    """A @ X for a symmetric A, through its diagonals when its band (exact zeros) is narrow:
    (2b + 1) n m operations instead of n² m."""
    from ._banded import half_bandwidth
    from ._dynamic_stiffness import BAND_RATIO

    n = A.shape[0]
    b = half_bandwidth(A, n // BAND_RATIO) if n >= 4 * BAND_RATIO else None
    if b is None:
        return A @ X
    out = np.diagonal(A)[:, None] * X
    for k in range(1, b + 1):
        d = np.diagonal(A, k)[:, None]          # A[i, i + k] = A[i + k, i]
        out[:-k] += d * X[k:]
        out[k:] += d * X[:-k]
    return out


def _modal_basis(system: System) -> _ModalBasis:
    m = modes(system, normalize="mass")
    X = np.array(m.shapes)
    n = X.shape[1]
    if not system.is_damped:
        Cm = np.zeros((n, n))
        return _ModalBasis(np.array(m.omega), X, np.array(m.rigid), Cm, np.zeros(n, bool), m)
    Cm = X.T @ _times(system.C, X)
    # repeated frequencies: any basis of the eigenspace is a set of modes; pick the one that
    # diagonalises the damping inside the cluster (possible whenever C is proportional):
    # X[:, g] -> X[:, g] Q, and C_m -> Q~ᵀ C_m Q~ on its rows and columns g
    for g in m.clusters:
        block = Cm[np.ix_(g, g)]
        if np.any(block != np.diag(np.diag(block))):
            _, Q = np.linalg.eigh(0.5 * (block + block.T))
            X[:, g] = X[:, g] @ Q
            Cm[:, g] = Cm[:, g] @ Q
            Cm[g, :] = Q.T @ Cm[g, :]
    Cm = 0.5 * (Cm + Cm.T)
    scale = float(np.max(np.abs(Cm))) if Cm.size else 0.0
    Cm = np.where(np.abs(Cm) <= _CM_RTOL * scale, 0.0, Cm)
    off = Cm - np.diag(np.diag(Cm))
    coupled = np.any(off != 0.0, axis=0)
    return _ModalBasis(np.array(m.omega), X, np.array(m.rigid), Cm, coupled, m)


def _sdof_roots(c: np.ndarray, w2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Roots of s² + c s + w² = 0 without cancellation; |first| <= |second|."""
    a = 0.5 * c
    disc = a * a - w2
    nu = np.sqrt(np.maximum(-disc, 0.0))
    mu = np.sqrt(np.maximum(disc, 0.0))
    big = a + mu
    under = disc < 0
    div = ~under & (big > 0)
    small = np.zeros_like(big)
    small[div] = -w2[div] / big[div]
    s1 = np.where(under, -a + 1j * nu, small + 0j)
    s2 = np.where(under, -a - 1j * nu, -big + 0j)
    return s1, s2


# -- Rayleigh -------------------------------------------------------------------------------
def rayleigh(system: System, alpha: float, beta: float) -> System:
    """A copy of ``system`` with Rayleigh damping C = alpha M + beta K (any old C is replaced).

    Parameters
    ----------
    system : System
    alpha : float
        Mass coefficient [1/s].
    beta : float
        Stiffness coefficient [s].

    Returns
    -------
    System
        Same M, K and dof names, new C.

    Raises
    ------
    ParameterError, NotFiniteError
        If alpha or beta is not a finite real number.
    DefinitenessError
        If alpha M + beta K is not positive semidefinite (e.g. a negative alpha).

    Notes
    -----
    Each mode gets zeta_r = alpha / (2 omega_r) + beta omega_r / 2; rigid-body modes
    (omega = 0) get the modal damping coefficient c_r = alpha (a drag proportional to mass).

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.rayleigh(vk.chain([1.0, 1.0], [1.0, 1.0]), 0.1, 0.01)
    >>> print(s.C.round(3))
    [[ 0.12 -0.01]
     [-0.01  0.11]]
    """
    system = _check_system(system)
    a = scalar("alpha", alpha)
    b = scalar("beta", beta)
    try:
        return system.with_damping(a * system.M + b * system.K)
    except DefinitenessError as exc:
        raise DefinitenessError(
            f"alpha M + beta K must be positive semidefinite; with alpha={a!r}, beta={b!r} it "
            f"is not ({exc})") from None


@dataclass(frozen=True)
class RayleighCoefficients:
    """Rayleigh coefficients that give ratios zeta1 at omega1 and zeta2 at omega2.

    Attributes
    ----------
    alpha : float
        Mass coefficient [1/s].
    beta : float
        Stiffness coefficient [s].
    omega1, omega2 : float
        The two matched frequencies [rad/s].
    zeta1, zeta2 : float
        The damping ratios required there.
    """

    alpha: float
    beta: float
    omega1: float
    omega2: float
    zeta1: float
    zeta2: float

    def zeta(self, omega):
        """Damping ratio alpha / (2 omega) + beta omega / 2 at ``omega`` > 0 [rad/s].

        ``omega`` is a real scalar or a non-empty 1-D array (like the frequencies of
        :func:`vibkit.frf`); complex, empty, zero or negative frequencies are refused.
        """
        from ._checks import positive_vector

        w = positive_vector("omega", omega)
        if w.size == 0:
            raise ShapeError("omega must hold at least one frequency [rad/s]; got an empty array")
        out = self.alpha / (2 * w) + self.beta * w / 2
        return float(out[0]) if np.ndim(omega) == 0 else out


def rayleigh_coefficients(omega1: float, omega2: float, zeta1: float, zeta2: float) -> RayleighCoefficients:
    """Solve zeta(omega_i) = alpha/(2 omega_i) + beta omega_i/2 = zeta_i for alpha and beta.

    Raises
    ------
    ParameterError, NotFiniteError
        If an argument is not a finite real number (complex refused), a frequency is not
        > 0, a ratio is negative, or omega1 == omega2.

    Notes
    -----
    alpha = 2 omega1 omega2 (zeta1 omega2 - zeta2 omega1) / (omega2² - omega1²),
    beta = 2 (zeta2 omega2 - zeta1 omega1) / (omega2² - omega1²).
    alpha can come out negative (zeta2 much larger than zeta1); :func:`rayleigh` then
    refuses the resulting C if it is not positive semidefinite.

    Examples
    --------
    >>> r = rayleigh_coefficients(1.0, 10.0, 0.05, 0.05)
    >>> print(round(r.alpha, 6), round(r.beta, 6), round(r.zeta(3.0), 6))
    0.090909 0.009091 0.028788
    """
    w1 = scalar("omega1", omega1, positive=True)
    w2 = scalar("omega2", omega2, positive=True)
    z1 = scalar("zeta1", zeta1, nonnegative=True)
    z2 = scalar("zeta2", zeta2, nonnegative=True)
    if abs(w2 - w1) <= 1e-12 * max(w1, w2):
        raise ParameterError(f"omega1 and omega2 must differ; got omega1={w1!r}, omega2={w2!r}")
    d = w2 * w2 - w1 * w1
    return RayleighCoefficients(2 * w1 * w2 * (z1 * w2 - z2 * w1) / d, 2 * (z2 * w2 - z1 * w1) / d,
                                w1, w2, z1, z2)


# -- modal damping --------------------------------------------------------------------------
def modal_damping(system: System, zeta) -> System:
    """A copy of ``system`` whose damping gives each elastic mode the ratio ``zeta_r``.

    Parameters
    ----------
    system : System
        Its C, if any, is replaced.
    zeta : float or array_like, shape (n,)
        One ratio for every elastic mode, or one per mode in ascending order.  Rigid-body
        modes (omega = 0) get no damping: a scalar applies to the elastic modes only, and an
        array must hold 0 at the rigid modes.

    Raises
    ------
    ParameterError, ShapeError, NotFiniteError
        Negative or complex ratios, wrong length, non-zero ratio for a rigid-body mode.

    Notes
    -----
    C = M X diag(2 zeta_r omega_r) Xᵀ M with mass-normalised X, so that
    Xᵀ C X = diag(2 zeta_r omega_r).

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.modal_damping(vk.chain([1.0, 1.0], [1.0, 1.0]), 0.05)
    >>> print(vk.damping_ratios(s).zeta.round(6))
    [0.05 0.05]
    """
    system = _check_system(system)
    basis = _modal_basis(system.undamped())
    n = system.n
    z = finite_array("zeta", zeta)
    if z.ndim == 0:
        z = np.where(basis.rigid, 0.0, float(z))
    elif z.shape != (n,):
        raise ShapeError(f"zeta must be a scalar or have shape ({n},) (one per mode); got shape {z.shape}")
    if np.any(z < 0):
        i = int(np.flatnonzero(z < 0)[0])
        raise ParameterError(f"every damping ratio must be >= 0; zeta[{i}]={float(z[i])!r}")
    if np.any(basis.rigid & (z != 0)):
        i = int(np.flatnonzero(basis.rigid & (z != 0))[0])
        raise ParameterError(
            f"zeta[{i}]={float(z[i])!r} but mode {i} is a rigid-body mode (omega = 0), which has "
            "no damping ratio; give 0 there (use rayleigh(system, alpha, 0) for a drag on it)")
    MX = system.M @ basis.X
    C = (MX * (2 * z * basis.omega)) @ MX.T
    return system.with_damping(0.5 * (C + C.T))


# -- proportionality ------------------------------------------------------------------------
def proportionality_residual(system: System) -> float:
    """Relative Caughey-O'Kelly residual of ``C M⁻¹ K - K M⁻¹ C`` (0 for proportional C).

    Computed in the symmetric form C~ = L⁻¹ C L⁻ᵀ, K~ = L⁻¹ K L⁻ᵀ (M = L Lᵀ) as
    ``||C~ K~ - K~ C~||_F / (2 ||C~||_F ||K~||_F)``, which lies in [0, 1] and does not
    depend on the units or the scale of M, C or K.

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[0.0, 0.3])
    >>> print(round(proportionality_residual(s), 4))
    0.1336
    """
    system = _check_system(system)
    if not system.is_damped:
        return 0.0
    from scipy.linalg import cholesky, solve_triangular

    L = cholesky(system.M, lower=True)

    def sym(A):
        B = solve_triangular(L, A, lower=True)
        return solve_triangular(L, B.T, lower=True).T

    Ct, Kt = sym(system.C), sym(system.K)
    denom = 2 * np.linalg.norm(Ct) * np.linalg.norm(Kt)
    return 0.0 if denom == 0 else float(np.linalg.norm(Ct @ Kt - Kt @ Ct) / denom)


def is_proportional(system: System, *, rtol: float = PROPORTIONAL_RTOL) -> bool:
    """True if the damping is proportional (classical): C M⁻¹ K = K M⁻¹ C to ``rtol``.

    An undamped system counts as proportional.  See :func:`proportionality_residual`.

    Raises
    ------
    ParameterError
        If ``system`` is not a System or ``rtol`` is not > 0.

    Notes
    -----
    Caughey & O'Kelly (1965): the undamped modes diagonalise C exactly when
    C M⁻¹ K = K M⁻¹ C.  Rayleigh damping alpha M + beta K and modal damping always pass; a
    single discrete damper in general does not.

    Examples
    --------
    >>> import vibkit as vk
    >>> is_proportional(vk.rayleigh(vk.chain([1.0, 2.0], [1.0, 1.0]), 0.1, 0.02))
    True
    >>> is_proportional(vk.chain([1.0, 2.0], [1.0, 1.0], dampers=[0.5, 0.0]))
    False
    """
    tol = scalar("rtol", rtol, positive=True)
    return proportionality_residual(system) <= tol


# -- damping ratios -------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, repr=False)
class DampingRatios:
    """Modal damping of a proportionally damped system.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Undamped natural frequencies [rad/s], ascending (rigid-body modes 0.0).
    c : ndarray, shape (n,)
        Modal damping coefficients c_r = X_rᵀ C X_r / (X_rᵀ M X_r) = 2 zeta_r omega_r [1/s];
        defined for every mode, including rigid-body modes (a drag on the rigid motion).
    zeta : numpy.ma.MaskedArray, shape (n,)
        Damping ratios c_r / (2 omega_r).  Masked (undefined, shown ``--``) for rigid-body
        modes, where omega_r = 0: never NaN, never -1.
    omega_d : ndarray, shape (n,)
        Damped frequencies omega_r sqrt(1 - zeta_r²) [rad/s]; 0 for rigid, critically and
        over-damped modes.
    rigid : ndarray of bool, shape (n,)
    """

    omega: np.ndarray
    c: np.ndarray
    zeta: np.ma.MaskedArray
    omega_d: np.ndarray
    rigid: np.ndarray

    def __repr__(self) -> str:
        lines = ["DampingRatios", "  r   omega [rad/s]   c [1/s]      zeta    omega_d [rad/s]"]
        for r in range(self.omega.size):
            z = "       --" if self.rigid[r] else f"{float(self.zeta.data[r]):9.5g}"
            lines.append(f"{r:3d} {self.omega[r]:15.6g} {self.c[r]:9.5g} {z} {self.omega_d[r]:15.6g}")
        return "\n".join(lines)


def damping_ratios(system: System) -> DampingRatios:
    """Modal damping ratios zeta_r = c_r / (2 omega_r m_r) of a proportionally damped system.

    Raises
    ------
    ParameterError
        If the damping is not proportional (the undamped modes do not decouple it): use
        :func:`complex_modes`, whose ``zeta`` is the ratio of each complex mode.

    Notes
    -----
    Rigid-body modes have no ratio (omega_r = 0): ``zeta`` is masked there and the modal
    damping coefficient ``c`` carries the information.

    Examples
    --------
    >>> import vibkit as vk
    >>> d = damping_ratios(vk.rayleigh(vk.freight_cars([1.0, 1.0], [1.0]), 0.0, 0.1))
    >>> print(d.zeta.round(6), d.c.round(6))
    [-- 0.070711] [0.  0.2]
    """
    system = _check_system(system)
    res = proportionality_residual(system)
    if res > PROPORTIONAL_RTOL:
        raise ParameterError(
            f"damping_ratios needs proportional damping (C M^-1 K = K M^-1 C); this system's "
            f"relative residual is {res:.3g}, so the undamped modes do not decouple C. Use "
            "vk.complex_modes(system): its .zeta gives the ratio of each complex mode")
    b = _modal_basis(system)
    c = b.c
    w = b.omega
    safe = np.where(b.rigid, 1.0, w)
    zeta = np.where(b.rigid, 0.0, c / (2 * safe))
    wd = np.where(b.rigid | (zeta >= 1), 0.0, w * np.sqrt(np.maximum(1 - zeta**2, 0.0)))
    zm = np.ma.masked_array(zeta, mask=b.rigid.copy())
    return DampingRatios(readonly(w), readonly(c), zm, readonly(wd), readonly(b.rigid.copy()))


# -- complex modes --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, repr=False)
class ComplexModes:
    """Eigenvalues and complex mode shapes of ``M x'' + C x' + K x = 0`` (x = psi e^{s t}).

    Attributes
    ----------
    s : ndarray of complex, shape (2n,)
        Roots of det(s² M + s C + K) = 0 [rad/s], ordered by ascending |s|; a conjugate pair
        is listed with Im s > 0 first; over-damped modes give two real roots.
    shapes : ndarray of complex, shape (n, 2n)
        Displacement parts psi of the state-space eigenvectors [psi; s psi], columns scaled
        so that the largest-magnitude component is exactly 1.
    omega_n : ndarray, shape (2n,)
        |s| [rad/s] (the undamped natural frequency for proportional damping).
    zeta : numpy.ma.MaskedArray, shape (2n,)
        -Re s / |s|; masked where s = 0 (rigid-body motion), never NaN.
    omega_d : ndarray, shape (2n,)
        Im s [rad/s], the damped frequency (0 for real roots).
    rigid : ndarray of bool, shape (2n,)
        True where s = 0.
    system : System
    """

    s: np.ndarray
    shapes: np.ndarray
    omega_n: np.ndarray
    zeta: np.ma.MaskedArray
    omega_d: np.ndarray
    rigid: np.ndarray
    system: System

    def __len__(self) -> int:
        return self.s.size

    def residual(self) -> float:
        """max_r ||(s² M + s C + K) psi|| / ((|s|² ||M|| + |s| ||C|| + ||K||) ||psi||)."""
        S = self.system
        out = 0.0
        for s, p in zip(self.s, self.shapes.T):
            r = (s * s * S.M + s * S.C + S.K) @ p
            d = (abs(s) ** 2 * np.linalg.norm(S.M, 2) + abs(s) * np.linalg.norm(S.C, 2)
                 + np.linalg.norm(S.K, 2)) * np.linalg.norm(p)
            out = max(out, float(np.linalg.norm(r) / d) if d else 0.0)
        return out

    def __repr__(self) -> str:
        lines = [f"ComplexModes of a {self.system.n}-DOF system",
                 "  r                      s [rad/s]     |s| [rad/s]      zeta   Im s [rad/s]"]
        for r in range(self.s.size):
            z = "       --" if self.rigid[r] else f"{float(self.zeta.data[r]) + 0.0:9.5g}"
            s = self.s[r]
            lines.append(f"{r:3d} {s.real + 0.0:14.6g} {s.imag:+14.6g}j {self.omega_n[r]:15.6g} {z} "
                         f"{self.omega_d[r]:14.6g}")
        return "\n".join(lines)


def _block_eig(W2: np.ndarray, Cb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigen-solution of q'' + Cb q' + W2 q = 0 (modal coordinates): s, psi (p, 2p)."""
    p = W2.shape[0]
    A = np.block([[np.zeros((p, p)), np.eye(p)], [-W2, -Cb]])
    s, V = np.linalg.eig(A)
    return s, V[:p]


def complex_modes(system: System) -> ComplexModes:
    """Solve the quadratic eigenproblem (s² M + s C + K) psi = 0 through the state space.

    Parameters
    ----------
    system : System
        Any damping (proportional or not); undamped gives s = ± i omega.

    Returns
    -------
    ComplexModes

    Raises
    ------
    ParameterError
        If ``system`` is not a System.

    Notes
    -----
    In mass-normalised undamped modal coordinates x = X q the state equation is
    z' = A z with A = [[0, I], [-diag(omega²), -XᵀCX]], which has the same eigenvalues as
    [[0, I], [-M⁻¹K, -M⁻¹C]] but is balanced.  Modes that damping does not couple to any
    other mode are solved in closed form, s = -c/2 ± sqrt(c²/4 - omega²) (exact s = 0 for an
    undamped rigid-body mode, which the state matrix would only give to ~1e-8 because it is
    defective there); the coupled ones by :func:`numpy.linalg.eig` of their block.

    Examples
    --------
    >>> import vibkit as vk
    >>> cm = vk.complex_modes(vk.chain([1.0], [4.0], dampers=[0.4]))
    >>> print(cm.s.round(6), cm.zeta.round(6))
    [-0.2+1.989975j -0.2-1.989975j] [0.1 0.1]
    """
    system = _check_system(system)
    b = _modal_basis(system)
    n = system.n
    dec = np.flatnonzero(~b.coupled)
    cpl = np.flatnonzero(b.coupled)
    s_list, psi_list = [], []
    if dec.size:
        s1, s2 = _sdof_roots(b.c[dec], b.omega[dec] ** 2)
        s_list += [s1, s2]
        psi_list += [b.X[:, dec].astype(complex)] * 2
    if cpl.size:
        s, P = _block_eig(np.diag(b.omega[cpl] ** 2), b.Cm[np.ix_(cpl, cpl)])
        # a rigid mode reached by damping has the exact root s = 0 (K X_r = 0); eig returns it
        # at rounding level: set the n_rigid smallest roots of the block to 0 if that small
        nr = int(np.count_nonzero(b.rigid[cpl]))
        if nr:
            small = np.argsort(np.abs(s))[:nr]
            tiny = np.abs(s[small]) <= 1e3 * np.finfo(float).eps * n * np.abs(s).max()
            s[small[tiny]] = 0.0
        s_list.append(s)
        psi_list.append(b.X[:, cpl] @ P)
    s = np.concatenate(s_list)
    psi = np.concatenate(psi_list, axis=1)
    mag = np.abs(s)
    scale = float(mag.max()) if mag.size else 0.0
    zero = mag == 0.0
    # conjugate pairs share |s| up to rounding: sort on |s| rounded to 12 significant digits
    key_mag = np.round(mag / scale, 12) if scale else mag
    order = np.lexsort((-s.imag, key_mag))
    s, psi, mag, zero = s[order], psi[:, order], mag[order], zero[order]
    idx = np.argmax(np.abs(psi) >= np.abs(psi).max(axis=0) * (1 - 1e-9), axis=0)
    psi = psi / psi[idx, np.arange(psi.shape[1])]
    safe = np.where(zero, 1.0, mag)
    zeta = np.ma.masked_array(np.where(zero, 0.0, -s.real / safe), mask=zero.copy())
    return ComplexModes(readonly(s), readonly(psi), readonly(mag), zeta, readonly(s.imag.copy()),
                        readonly(zero), system)
