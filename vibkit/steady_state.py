"""Steady-state response: harmonic amplitudes, frequency response functions, periodic forcing.

Harmonic force f(t) = Re(F e^{i Omega t}) on ``M x'' + C x' + K x = f``::

    X = (K - Omega^2 M + i Omega C)^-1 F,     H(omega) = (K - omega^2 M + i omega C)^-1

Periodic forces by Fourier series, each harmonic solved exactly.
"""

from __future__ import annotations

import numpy as np

from ._checks import finite_array, option, positive_int, positive_vector, scalar, time_grid
from ._dynamic_stiffness import (RESONANCE_FLOOR, RESONANCE_RTOL, needs_scaling, pencil, scale,
                                 scale_for, solve)
from .damping import _modal_basis
from .errors import ParameterError, ShapeError
from .response import Response, _check_system, _response
from .system import System

__all__ = ["harmonic_response", "frf", "periodic_response", "RESONANCE_RTOL", "MAX_HARMONICS"]
#: The modal FRF sums complex modes up to this multiple of the block's largest |s|.
_SUM_RANGE = 1e3
#: Largest n_harmonics of :func:`periodic_response` (the work grows as its square).
MAX_HARMONICS = 2000


# -- harmonic steady state ---------------------------------------------------------------------
def _omega_grid(name: str, Omega) -> tuple[np.ndarray, bool]:
    if type(Omega) is float and Omega >= 0.0 and Omega != np.inf:
        # one real frequency, finite and >= 0 (NaN fails the comparison): the checks below
        # would pass it unchanged; every other value takes them
        return np.array([Omega]), True
    arr = finite_array(name, Omega)
    if arr.ndim > 1:
        raise ShapeError(f"{name} must be a scalar or a 1-D array [rad/s]; got shape {arr.shape}")
    if arr.ndim == 1 and arr.size == 0:
        raise ShapeError(f"{name} must hold at least one frequency [rad/s]; got an empty array")
    return positive_vector(name, arr, allow_zero=True), arr.ndim == 0


def _omega_label(name: str):
    return lambda k, W: f"{name}[{k}]={W!r} rad/s"


def _check_resonance(system: System, W: np.ndarray, label, basis=None) -> None:
    """Refuse frequencies where Z(W) = K - W² M + i W C is singular (resonance).

    For real W and PSD C, Z u = 0 needs uᴴ Z u = 0, i.e. (K - W² M) u = 0 and W C u = 0: W is
    a natural frequency whose mode the damping does not reach (C X_r = 0, a zero column of
    XᵀCX), or W = 0 with a rigid-body mode.  This modal test replaces an SVD per frequency;
    it needs every mode, so the solves run it only where a cheap screen finds a frequency
    that it can refuse (see :mod:`vibkit._dynamic_stiffness`).  ``label(k, W)`` names
    frequency k in the message; ``basis`` is the modal basis if the caller has it.
    """
    b = _modal_basis(system) if basis is None else basis
    free = ~np.any(b.Cm != 0, axis=0) | b.rigid        # rigid: singular at W = 0 whatever C is
    w, rig = b.omega[free][:, None], b.rigid[free][:, None]
    wmax = float(b.omega.max())
    Wr = W[None]
    top = np.maximum(w, Wr)
    safe = np.where(top > 0, top, 1.0)
    # |omega² - W²| relative to max(omega², W²), written without squaring (no overflow) ...
    gap = (np.abs(w - Wr) / safe) * ((w + Wr) / safe)
    # ... against the relative resonance window plus the rounding floor of the computed
    # eigenvalues and of Z (a few eps times max(omega_max², W²)), so that stiff systems (fine
    # FEM meshes, lambda_max / lambda_1 ~ 1e12) keep sharp resonances
    floor = RESONANCE_FLOOR * (np.maximum(wmax, Wr) / safe) ** 2
    hit = ~rig & (gap <= RESONANCE_RTOL + floor)
    # a rigid-body mode: W = 0, or W² below the rounding floor 8 eps omega_max² of K
    small = np.sqrt(RESONANCE_FLOOR) * wmax
    hit |= rig & (Wr <= small)
    if not np.any(hit):
        return
    r_idx, k = (int(i[0]) for i in np.nonzero(hit.T)[::-1])
    r = int(np.flatnonzero(free)[r_idx])
    if b.rigid[r]:
        why = ("the frequency is 0 (or too small to be told from 0 next to the stiffness, <= "
               f"sqrt(8 eps) omega_max = {small:.3g} rad/s) and the system has a rigid-body mode: an "
               "unrestrained system has no static equilibrium under a force with a component along "
               "that mode (damping cannot change this); use a frequency > 0 or restrain the system")
    else:
        why = (f"it equals (to rounding) the natural frequency omega[{r}]={float(b.omega[r]):.12g} "
               "rad/s of a mode the damping does not reach (resonance of an undamped mode); add "
               "damping or change the frequency")
    raise ParameterError(f"no steady state: the dynamic stiffness K - Omega^2 M + i Omega C is "
                         f"singular at {label(k, float(W[k]))}: {why}")


def _harmonic(system: System, F: np.ndarray, W: np.ndarray, label, basis=None) -> np.ndarray:
    """X (n, nW) with Z(W_k) X[:, k] = F[:, k]; F (n, nW) complex.  With ``basis`` the modal
    resonance test runs first; without, only where the screen of the solve finds a suspect."""
    if basis is not None:
        _check_resonance(system, W, label, basis)
    check = None if basis is not None else (lambda: _check_resonance(system, W, label))
    p = pencil(system)
    scaled = needs_scaling(p, W)
    sig = scale(W) if scaled else np.ones(W.shape)
    X = solve(p, W, F, check, label, sig)[..., 0].T
    if scaled:                                   # X = Xs / sig² (sig = 1: nothing to undo)
        with np.errstate(over="ignore", under="ignore"):
            X = X / sig / sig
    if not np.isfinite(X).all():
        k = int(np.flatnonzero(~np.isfinite(X).all(axis=0))[0])
        raise ParameterError(f"the steady-state amplitude at {label(k, float(W[k]))} overflows double "
                             "precision (|X| > 1.8e308): the frequency is too close to 0 for a "
                             "rigid-body mode, or to an undamped resonance")
    return X


def harmonic_response(system: System, F, Omega):
    """Complex steady-state amplitudes X of M x'' + C x' + K x = Re(F e^{i Omega t}).

    Parameters
    ----------
    system : System
    F : array_like, shape (n,)
        Force amplitudes [N], complex where the forces have phases: F_j = |F_j| e^{i phi_j}
        is the force f_j(t) = |F_j| cos(Omega t + phi_j).  Real F: all forces in phase.
    Omega : float or array_like, shape (nW,)
        Forcing frequencies >= 0 [rad/s], real (a complex Omega is refused: it is not a
        forcing frequency), non-empty.

    Returns
    -------
    ndarray of complex, shape (n,) for scalar Omega or (n, nW)
        x(t) = Re(X e^{i Omega t}); |X| the amplitude, angle(X) the phase lead.

    Raises
    ------
    ParameterError
        At resonance of an undamped mode, or Omega = 0 (or too small to be told from 0)
        with a rigid-body mode: the dynamic stiffness is singular and there is no steady
        state; an amplitude beyond the float range; a complex Omega.
    ShapeError, NotFiniteError
        Wrong shapes, an empty Omega, NaN or infinity.

    Notes
    -----
    X = (K - Omega² M + i Omega C)⁻¹ F, linear in F: X(Fr + i Fi) = X(Fr) + i X(Fi).
    Where an entry of Z could near the float range it is solved as
    (K / s² - (Omega / s)² M + i (Omega / s) C / s) X = F / s² with s the power of two just
    above Omega: exact scaling (the same numbers wherever both are representable), so any
    finite Omega works (Omega = 1e300 gives X ~ -M⁻¹ F / Omega², which underflows to 0 below
    ~1e-308).  Banded systems (a lumped chain, a FEM model) are solved banded, and no
    eigen-solution is computed unless a frequency may be a resonance (see
    :mod:`vibkit._dynamic_stiffness`).

    Examples
    --------
    >>> import vibkit as vk
    >>> X = vk.harmonic_response(vk.chain([1.0], [4.0], dampers=[0.4]), [1.0], 2.0)
    >>> print(X.round(6))
    [0.-1.25j]
    """
    system = _check_system(system)
    n = system.n
    from ._checks import vector_of_length

    Fv = vector_of_length("F", F, n, dtype=complex)
    W, is_scalar = _omega_grid("Omega", Omega)
    X = _harmonic(system, np.broadcast_to(Fv[:, None], (n, W.size)), W, _omega_label("Omega"))
    return X[:, 0] if is_scalar else X


_KINDS = ("receptance", "mobility", "accelerance")


def frf(system: System, omega, *, kind: str = "receptance", method: str = "direct") -> np.ndarray:
    """Frequency response functions H[i, j, k]: response of DOF i to a unit force at DOF j.

    Parameters
    ----------
    system : System
    omega : float or array_like, shape (nW,)
        Frequencies >= 0 [rad/s], real and non-empty.
    kind : {"receptance", "mobility", "accelerance"}
        Displacement [m/N], velocity (i omega H) [m/(N s)] or acceleration (-omega² H)
        [m/(N s²)] per unit force.
    method : {"direct", "modal"}
        ``"direct"``: H = (K - omega² M + i omega C)⁻¹.  ``"modal"``: sum over modes,
        H = sum_r X_r X_rᵀ / (omega_r² - omega² + i omega c_r) for modes the damping does not
        couple, plus, for coupled modes, the complex-mode sum
        sum_j psi_j psi_jᵀ / (a_j (i omega - s_j)) with a_j = psi_jᵀ (2 s_j I + C_m) psi_j
        (if the coupled block is nearly defective, condition number of its eigenvectors
        > 1e5, or omega > 1e3 max |s_j|, where the sum cancels to eps omega / |s|, the
        block's modal dynamic stiffness is inverted instead).

    Returns
    -------
    ndarray of complex, shape (n, n) for scalar omega or (n, n, nW)
        Symmetric in (i, j) (reciprocity).

    Raises
    ------
    OptionError, ShapeError, NotFiniteError
        Unknown option; empty, multi-dimensional, NaN or infinite omega.
    ParameterError
        At an undamped resonance or omega = 0 with a rigid-body mode; a complex omega.

    Notes
    -----
    Receptance H(omega) = (K - omega² M + i omega C)⁻¹; x = H F for a force F e^{i omega t}.
    Z is symmetric, so H = Hᵀ (Maxwell-Betti reciprocity).  Scaled by the power of two
    just above omega as in :func:`harmonic_response` and multiplied per kind, so nothing
    overflows: at omega = 1e300 the accelerance is M⁻¹ to rounding.

    Examples
    --------
    >>> import vibkit as vk
    >>> H = vk.frf(vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[0.1, 0.1]), [0.5], kind="mobility")
    >>> print(H.shape, bool(abs(H[0, 1, 0] - H[1, 0, 0]) < 1e-15))
    (2, 2, 1) True
    """
    system = _check_system(system)
    option("kind", kind, _KINDS)
    option("method", method, ("direct", "modal"))
    W, is_scalar = _omega_grid("omega", omega)
    label = _omega_label("omega")
    if method == "direct":
        p = pencil(system)
        sig = scale_for(p, W)
        Hs = solve(p, W, None, lambda: _check_resonance(system, W, label), label, sig).transpose(1, 2, 0)
    else:
        sig = scale(W)
        b = _modal_basis(system)
        _check_resonance(system, W, label, b)
        Hs = _modal_frf(b, W, sig)
    # H = Hs / sig², formed per kind so that nothing overflows for huge omega
    ws = W / sig
    with np.errstate(under="ignore"):
        H = Hs * {"receptance": 1 / sig / sig, "mobility": 1j * ws / sig, "accelerance": -ws**2}[kind]
    return H[:, :, 0] if is_scalar else H


def _modal_frf(b, W: np.ndarray, sig: np.ndarray) -> np.ndarray:
    """sig² H(W) by modal superposition (see :func:`frf`), shape (n, n, nW); b the modal basis.

    Each frequency is a matrix product X diag(g) Xᵀ (a real GEMM for each of Re g and Im g),
    frequencies in chunks: the work of a hand-written modal sum, n² per mode and frequency.
    """
    from .damping import _block_eig

    X, c, w = b.X, np.diag(b.Cm), b.omega
    n = X.shape[0]
    ws = W / sig
    dec, cpl = np.flatnonzero(~b.coupled), np.flatnonzero(b.coupled)
    g = 1.0 / ((w[dec, None] / sig) ** 2 - ws[None] ** 2 + 1j * ws[None] * (c[dec, None] / sig))
    H = np.empty((W.size, n, n), complex)
    Xd = X[:, dec]
    chunk = max(1, 2**22 // max(n * dec.size, 1))
    for lo in range(0, W.size, chunk):
        G = g[:, lo:lo + chunk].T[:, None, :]
        H.real[lo:lo + chunk] = (Xd[None] * G.real) @ Xd.T
        H.imag[lo:lo + chunk] = (Xd[None] * G.imag) @ Xd.T
    if cpl.size:
        Cb = b.Cm[np.ix_(cpl, cpl)]
        s, P = _block_eig(np.diag(w[cpl] ** 2), Cb)
        V = np.vstack([P, P * s])
        # the complex-mode sum cancels to eps W / |s| far above the block's roots: there,
        # and for a (nearly) defective block, invert the block's modal dynamic stiffness
        summed = (W <= _SUM_RANGE * np.abs(s).max()) if np.linalg.cond(V) < 1e5 else np.zeros(W.size, bool)
        if summed.any():
            a = np.einsum("ij,ij->j", P, 2 * s * P + Cb @ P)
            psi = X[:, cpl] @ P
            Ws, sg = W[summed], sig[summed]
            gc = (sg[None] / (1j * Ws[None] - s[:, None])) * (sg[None] / a[:, None])
            H[summed] += (psi[None] * gc.T[:, None, :]) @ psi.T
        if not summed.all():
            Wi, sgi = ws[~summed], sig[~summed]
            Zb = ((((w[cpl][None] / sgi[:, None]) ** 2 - (Wi**2)[:, None])[:, :, None]
                   * np.eye(cpl.size))
                  + 1j * Wi[:, None, None] * (Cb[None] / sgi[:, None, None]))
            Xc = X[:, cpl]
            H[~summed] += (Xc[None] @ np.linalg.inv(Zb)) @ Xc.T
    return H.transpose(1, 2, 0)


# -- periodic steady state ---------------------------------------------------------------------
#: A callable periodic force is integrated on at least this many equal panels per period, and
#: on at least one half-panel per period of the highest harmonic kept (the 20-point Gauss
#: rule integrates e^{-i k w0 t} over one period to ~1e-28).
_MIN_PANELS = 32


def _panels(nh: int) -> int:
    return max(_MIN_PANELS, -(-(nh + 1) // 2))


_XG, _WG = np.polynomial.legendre.leggauss(20)


def _gauss(f, n: int, a: np.ndarray, b: np.ndarray):
    """20-point Gauss-Legendre rule on panels [a, b]: nodes, weights (p, 20), values (p, 20, n)."""
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    tau = mid[:, None] + half[:, None] * _XG[None]
    return tau, half[:, None] * _WG[None], np.array([f(x) for x in tau.ravel()]).reshape(a.size, _XG.size, n)


def _panel_quadrature(f, n: int, edges: np.ndarray, period: float):
    """Nodes, weights and values (nodes, n) that integrate f on [0, period] to ~1e-12.

    A panel's 20-point Gauss estimate of int f is compared with the sum of the estimates on
    its two halves (other nodes: the comparison cannot be fooled by the symmetry of one
    rule); a panel where they differ by more than 1e-12 x (int |f|) x width / period is
    replaced by its halves, down to the rounding limit of the times.  The rules on the
    halves of the accepted panels are returned.
    """
    a, b = edges[:-1], edges[1:]
    parent = _gauss(f, n, a, b)
    out = []
    total = np.einsum("pj,pjd->d", parent[1], np.abs(parent[2]))    # int |f|, per DOF
    count = 0
    while a.size:
        mid = 0.5 * (a + b)
        left, right = _gauss(f, n, a, mid), _gauss(f, n, mid, b)
        whole = np.einsum("pj,pjd->pd", parent[1], parent[2])
        halves = np.einsum("pj,pjd->pd", left[1], left[2]) + np.einsum("pj,pjd->pd", right[1], right[2])
        err = np.max(np.abs(whole - halves), axis=1)
        ok = (err <= 1e-12 * float(np.max(total)) * (b - a) / period) | (b - a <= 64 * np.spacing(period))
        out += [tuple(x[ok] for x in left), tuple(x[ok] for x in right)]
        count += 2 * int(np.count_nonzero(ok))
        # a jump keeps 2 panels pending per level, ~45 levels to 1e-12; noise doubles them
        pending = 2 * np.count_nonzero(~ok)
        if pending > edges.size + 200 or count + pending > 4 * edges.size + 10000:
            raise ParameterError("the Fourier coefficients of force(t) did not converge (it is not "
                                 "piecewise smooth); if it jumps, give the jump times as breakpoints=")
        bad = ~ok
        a, b = np.r_[a[bad], mid[bad]], np.r_[mid[bad], b[bad]]
        parent = tuple(np.concatenate([x[bad], y[bad]]) for x, y in zip(left, right))
    tau = np.concatenate([o[0].ravel() for o in out])
    wt = np.concatenate([o[1].ravel() for o in out])
    return tau, wt, np.concatenate([o[2].reshape(-1, n) for o in out])


def _fourier(force, n: int, period: float, nh: int, breakpoints) -> np.ndarray:
    """Complex coefficients F_k (n, nh + 1): f = F_0 + Re sum_k F_k e^{i k w0 t}."""
    w0 = 2 * np.pi / period
    if callable(force):
        from ._time_integration import breakpoint_times, load_function

        f = load_function("force", force, n)
        bp = () if breakpoints is None else breakpoint_times("breakpoints", breakpoints, 0.0, period)
        edges = np.union1d(np.linspace(0.0, period, _panels(nh) + 1), bp)
        tau, wt, fv = _panel_quadrature(f, n, edges, period)
        # e^{-i (q B + r) w0 tau} = e^{-i q B w0 tau} e^{-i r w0 tau}: 2 sqrt(N) exponentials per
        # node instead of N, then one matrix product per q
        B = int(np.ceil(np.sqrt(nh + 1)))
        G = (fv * wt[:, None]).T.astype(complex)
        Er = np.exp(-1j * w0 * np.outer(tau, np.arange(B)))
        val = np.zeros((n, nh + 1), complex)
        for q in range(-(-(nh + 1) // B)):
            cols = min(B, nh + 1 - q * B)
            val[:, q * B:q * B + cols] = (G * np.exp(-1j * w0 * q * B * tau)[None]) @ Er[:, :cols]
        val = val / period
    else:
        if breakpoints is not None:
            raise ParameterError("breakpoints apply to a force given as a callable f(t); samples "
                                 "have no breakpoints")
        S = finite_array("force", force)
        if S.ndim != 2 or S.shape[0] != n:
            raise ShapeError(f"force samples must have shape ({n}, ns) (one period, endpoint "
                             f"excluded); got shape {S.shape}")
        if nh > (S.shape[1] - 1) // 2:
            raise ParameterError(f"n_harmonics must be <= (ns - 1) // 2 = {(S.shape[1] - 1) // 2} "
                                 f"for {S.shape[1]} samples per period; got {nh}")
        val = np.fft.rfft(S, axis=1)[:, : nh + 1] / S.shape[1]
    val[:, 1:] *= 2
    return val


def periodic_response(system: System, t, force, *, period: float, n_harmonics: int,
                      breakpoints=None) -> Response:
    """Steady-state response to a periodic force by its truncated Fourier series.

    Parameters
    ----------
    system : System
    t : array_like, shape (nt,)
        Output times [s] (any range; the force's period starts at t = 0).
    force : callable or array_like
        ``f(tau) -> (n,)`` [N], real, on one period 0 <= tau < period (a function of
        continuous time: integrated adaptively, see Notes), or real samples of shape (n, ns)
        at tau_j = j period / ns (endpoint excluded).
    period : float
        Period T [s].
    n_harmonics : int
        Harmonics 1 .. N kept (plus the mean); at most ``MAX_HARMONICS``.
    breakpoints : array_like, optional
        Times in (0, period) where a callable force jumps or switches (needed for a pulse
        shorter than the resolution given in Notes; makes jumps cheaper).  Others ignored.

    Returns
    -------
    Response
        ``method`` is ``"fourier (N harmonics)"``.

    Raises
    ------
    ParameterError
        Resonance of an undamped mode with a harmonic; a mean force on a rigid-body mode
        (the system drifts: there is no periodic steady state); too many harmonics; a
        callable force that raises (chained to its exception, time named).
    ShapeError, NotFiniteError, TimeGridError
        Bad ``t``, samples or ``breakpoints``; a callable returning the wrong shape or
        non-finite values (complex values: ParameterError, the force is real).

    Notes
    -----
    f(t) = F_0 + Re sum_{k=1}^{N} F_k e^{i k w0 t}, w0 = 2 pi / T, F_k = (2/T) int_0^T f
    e^{-i k w0 t} dt; each harmonic X_k solves (K - (k w0)² M + i k w0 C) X_k = F_k; the mean
    by the static solution K X_0 = F_0 (rigid-body part set to zero: its position is
    arbitrary).

    A callable force's integrals F_k are computed by adaptive Gauss-Legendre quadrature:
    P = max(32, ceil((N + 1) / 2)) equal panels per period, each integrated by a 20-point
    rule on its two halves (at most one period of the highest harmonic per half); a panel
    whose whole-panel and two-halves estimates of int f differ by more than 1e-12 of int |f|
    (per unit time) is split, so jumps are refined until resolved and F_k is accurate to
    ~1e-12 of the mean |f|.  The nodes are at most 0.077 of a half-panel apart: any part of
    the force that lasts longer than T / (26 P) is seen; a shorter pulse can fall between
    nodes: give its start and end as ``breakpoints``.

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> s = vk.chain([1.0], [1.0], dampers=[0.2])
    >>> r = vk.periodic_response(s, [0.0], lambda tau: np.array([np.cos(2 * tau)]),
    ...                          period=np.pi, n_harmonics=3)
    >>> print(r.x.round(6))   # Re 1/(1 - 4 + 0.4 i) = -3/9.16
    [[-0.327511]]
    """
    system = _check_system(system)
    t = time_grid("t", t)
    T = scalar("period", period, positive=True)
    nh = positive_int("n_harmonics", n_harmonics, maximum=MAX_HARMONICS)
    n = system.n
    Fk = _fourier(force, n, T, nh, breakpoints)
    w0 = 2 * np.pi / T
    h = np.arange(1, nh + 1)
    b = _modal_basis(system)
    Xk = _harmonic(system, Fk[:, 1:], w0 * h,
                   lambda k, W: f"harmonic {k + 1} (frequency {k + 1} x 2 pi / period = {W!r} rad/s)", b)
    q0 = b.X.T @ Fk[:, 0].real
    scale = max(float(np.max(np.abs(Fk))), np.finfo(float).tiny) * float(np.max(np.abs(b.X)))
    if np.any(b.rigid & (np.abs(q0) > 1e-10 * scale)):
        raise ParameterError("the force has a non-zero mean along a rigid-body mode: the system drifts "
                             "and has no periodic steady state; remove the mean force "
                             f"(rigid-mode force {q0[b.rigid]})")
    el = ~b.rigid
    X0 = b.X[:, el] @ (q0[el] / b.omega[el] ** 2)
    ph = np.exp(1j * w0 * np.outer(h, t))
    x = X0[:, None] + (Xk @ ph).real
    v = ((Xk * (1j * w0 * h)) @ ph).real
    return _response(t, x, v, system, f"fourier ({nh} harmonics)")
