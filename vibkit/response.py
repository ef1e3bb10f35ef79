"""Free, forced, harmonic, periodic response and FRFs of ``M x'' + C x' + K x = f(t)``.

Modal route: with mass-normalised undamped modes X (x = X q) every mode obeys

    q_r'' + c_r q_r' + omega_r² q_r = p_r(t),   p_r = X_rᵀ f,   c_r = X_rᵀ C X_r,

(rigid-body modes have omega_r = 0: q = alpha + beta t when undamped).  Modes that the
damping couples (non-proportional C) are solved together as one exact state-space block.
Direct route (``method="direct"``): the physical equations integrated by scipy's DOP853
with tolerances set from the size of the solution, the independent reference.

Time grids: DOFs along axis 0, time along the last axis; initial conditions are the state
at ``t[0]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import finite_array, option, positive_int, readonly, time_grid
from ._first_order_hold import foh, foh_single
from ._time_integration import breakpoint_times, integrate, interpolant, load_function
from .damping import _modal_basis
from .errors import ParameterError, ShapeError
from .modal import Modes
from .system import System

__all__ = ["Response", "ModalConstants", "modal_constants", "free_response", "forced_response"]

def _check_system(system) -> System:
    if not isinstance(system, System):
        raise ParameterError(f"system must be a vibkit System; got {type(system).__name__}")
    return system


def _initial(name: str, value, n: int) -> np.ndarray:
    from ._checks import vector_of_length

    return np.zeros(n) if value is None else vector_of_length(name, value, n)


def _n_modes(n_modes, n: int) -> int:
    return n if n_modes is None else positive_int("n_modes", n_modes, maximum=n)


@dataclass(frozen=True, eq=False, repr=False)
class Response:
    """A time response of a :class:`~vibkit.System`.

    Attributes
    ----------
    t : ndarray, shape (nt,)
        Times [s].
    x : ndarray, shape (n, nt)
        Displacements [m or rad], one row per DOF.
    v : ndarray, shape (n, nt)
        Velocities [m/s or rad/s].
    system : System
    method : str
        How it was computed (e.g. ``"modal"``, ``"direct (DOP853)"``).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    system: System
    method: str

    def energy(self) -> np.ndarray:
        """Mechanical energy T + V = ½ vᵀ M v + ½ xᵀ K x at every sample [J], shape (nt,)."""
        return np.atleast_1d(self.system.kinetic_energy(self.v) + self.system.potential_energy(self.x))

    def at(self, dof) -> np.ndarray:
        """Displacement history of one DOF (name such as ``"x2"`` or index), shape (nt,)."""
        return self.x[self.system.index(dof)]

    def plot(self, ax=None, **kwargs):
        """Plot the displacements (see :func:`vibkit.plotting.plot_response`)."""
        from .plotting import plot_response

        return plot_response(self, ax=ax, **kwargs)

    def __repr__(self) -> str:
        peak = np.max(np.abs(self.x), axis=1)
        with np.printoptions(precision=4, linewidth=100):
            return (f"Response(method={self.method!r}, n={self.system.n}, nt={self.t.size}, "
                    f"t=[{self.t[0]:.6g}, {self.t[-1]:.6g}] s)\n  dofs: {self.system.dofs}\n"
                    f"  max |x|: {peak}")


def _response(t, x, v, system, method) -> Response:
    return Response(readonly(np.array(t)), readonly(np.ascontiguousarray(x)),
                    readonly(np.ascontiguousarray(v)), system, method)


# -- single-mode closed forms -----------------------------------------------------------------
def _sdof_free(c: np.ndarray, w2: np.ndarray, tau: np.ndarray):
    """Impulse response h and g = e^{-a tau} cosh(mu tau) of q'' + c q' + w2 q = 0, a = c/2.

    h(0) = 0, h'(0) = 1.  Then q = (g + a h) q0 + h v0 and q' = -w2 h q0 + (g - a h) v0.
    Under-damped: h = e^{-a tau} sin(nu tau)/nu; critical: tau e^{-a tau}; over-damped:
    (e^{r1 tau} - e^{r2 tau}) / (2 mu) with r1 = -w2/(a + mu), r2 = -(a + mu).  The forms are
    written so that none cancels near critical damping or overflows for large tau.
    """
    a = (0.5 * c)[:, None]
    w2 = w2[:, None]
    tau = tau[None, :]
    disc = a * a - w2
    h = np.empty(np.broadcast_shapes(disc.shape, tau.shape))
    g = np.empty_like(h)
    under = (disc < 0)[:, 0]
    crit = (disc == 0)[:, 0]
    over = (disc > 0)[:, 0]
    if under.any():
        nu = np.sqrt(-disc[under])
        e = np.exp(-a[under] * tau)
        h[under] = e * np.sin(nu * tau) / nu
        g[under] = e * np.cos(nu * tau)
    if crit.any():
        e = np.exp(-a[crit] * tau)
        h[crit] = tau * e
        g[crit] = e
    if over.any():
        mu = np.sqrt(disc[over])
        big = a[over] + mu
        r1, r2 = -w2[over] / big, -big
        e1, e2 = np.exp(r1 * tau), np.exp(r2 * tau)
        x = 2 * mu * tau
        small = e2 * np.expm1(np.minimum(x, 1.0)) / (2 * mu)
        h[over] = np.where(x < 1.0, small, (e1 - e2) / (2 * mu))
        g[over] = 0.5 * (e1 + e2)
    return h, g, a


# -- modal machinery ---------------------------------------------------------------------------
def _modal(system: System, n_modes: int):
    """Basis restricted to the lowest ``n_modes``; refuses truncation of coupled damping."""
    b = _modal_basis(system)
    if n_modes < system.n and b.coupled.any():
        raise ParameterError(
            f"n_modes={n_modes} truncation needs undamped or proportionally damped modes; this "
            "system's damping couples its modes (non-proportional), so every mode is kept exactly "
            "only with n_modes=None")
    return b


def _modal_solve(b, t, q0, qd0, P=None):
    """q, q' (m, nt) of the modal equations: closed forms (free) or exact FOH (P given)."""
    m = q0.size
    w2 = b.omega[:m] ** 2
    coupled = b.coupled[:m]
    dec, cpl = np.flatnonzero(~coupled), np.flatnonzero(coupled)
    q = np.empty((m, t.size))
    qd = np.empty((m, t.size))
    tau = t - t[0]
    c = np.diag(b.Cm)[:m]
    if dec.size:
        if P is None:
            h, g, a = _sdof_free(c[dec], w2[dec], tau)
            q[dec] = (g + a * h) * q0[dec, None] + h * qd0[dec, None]
            qd[dec] = -w2[dec, None] * h * q0[dec, None] + (g - a * h) * qd0[dec, None]
        else:
            qs, vs = foh_single(w2[dec], c[dec], t, P[dec], q0[dec], qd0[dec])
            if dec.size == m:
                return qs, vs                    # (m, nt) views, used as they are
            q[dec], qd[dec] = qs, vs
    if cpl.size:
        Pc = np.zeros((1, cpl.size, t.size)) if P is None else P[cpl][None]
        z = foh(np.diag(w2[cpl])[None], b.Cm[np.ix_(cpl, cpl)][None], t, Pc,
                 np.concatenate([q0[cpl], qd0[cpl]])[None])[0]
        q[cpl], qd[cpl] = z[:cpl.size], z[cpl.size:]
    return q, qd


def _modal_load(X: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Modal forces Xᵀ F (m, nt), from the rows of F that are not all zero (a force at a few
    DOFs costs n_loaded m nt, not n m nt)."""
    rows = np.flatnonzero(np.any(F != 0, axis=1))
    return X[rows].T @ F[rows] if rows.size < F.shape[0] // 2 else X.T @ F


def _method_name(b, m: int, base: str = "modal") -> str:
    name = base if m == b.omega.size else f"{base} ({m} of {b.omega.size} modes)"
    if b.coupled[:m].any():
        name += ", exact state-space block for damping-coupled modes"
    return name


# -- free vibration ----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False, repr=False)
class ModalConstants:
    """Free-vibration constants: x(t) = sum_r A_r X_r cos(omega_r t - phi_r) + rigid drift.

    Attributes
    ----------
    A : ndarray, shape (n,)
        Amplitudes A_r >= 0 of the elastic modes in the modes' own normalisation [same unit as
        the shape scaling]; 0 for rigid-body modes.
    phi : ndarray, shape (n,)
        Phase angles [rad] in (-pi, pi]; 0 where A_r = 0 and for rigid-body modes.
    alpha, beta : ndarray, shape (n,)
        Rigid-body motion q_r(t) = alpha_r + beta_r t of the rigid modes; 0 for elastic modes.
    omega : ndarray, shape (n,)
    rigid : ndarray of bool, shape (n,)
    modes : Modes
    """

    A: np.ndarray
    phi: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    omega: np.ndarray
    rigid: np.ndarray
    modes: Modes

    def __repr__(self) -> str:
        lines = [f"ModalConstants (normalization={self.modes.normalization!r})",
                 "  r   omega [rad/s]           A    phi [rad]   (rigid: alpha + beta t)"]
        for r in range(self.A.size):
            if self.rigid[r]:
                lines.append(f"{r:3d} {0.0:15.6g}   rigid: {self.alpha[r]:.6g} + {self.beta[r]:.6g} t")
            else:
                lines.append(f"{r:3d} {self.omega[r]:15.6g} {self.A[r]:11.6g} {self.phi[r]:12.6g}")
        return "\n".join(lines)


def modal_constants(modes: Modes, x0, v0=None) -> ModalConstants:
    """Amplitudes A_r and phases phi_r of undamped free vibration from x(0) and x'(0).

    Parameters
    ----------
    modes : Modes
        Modes of an undamped system, in any normalisation (the constants refer to it).
    x0, v0 : array_like, shape (n,)
        Initial displacements and velocities at t = 0 (v0 defaults to zeros).

    Raises
    ------
    ParameterError
        If ``modes`` belongs to a damped system (use :func:`free_response`); complex
        ``x0`` or ``v0``.
    ShapeError, NotFiniteError

    Notes
    -----
    With q_r0 = X_rᵀ M x0 / m_r and q'_r0 = X_rᵀ M v0 / m_r (expansion theorem):
    A_r cos phi_r = q_r0 and A_r omega_r sin phi_r = q'_r0, so
    A_r = sqrt(q_r0² + (q'_r0 / omega_r)²) and phi_r = atan2(q'_r0 / omega_r, q_r0).
    A rigid-body mode has no cosine form: it moves as alpha_r + beta_r t with
    alpha_r = q_r0, beta_r = q'_r0 (A_r = phi_r = 0 there, never NaN).

    Examples
    --------
    >>> import vibkit as vk
    >>> m = vk.modes(vk.chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]), normalize="first")
    >>> c = modal_constants(m, [1.0, 0.0, 0.0])
    >>> print(c.A.round(4), c.phi.round(4))
    [0.1076 0.5431 0.3493] [0. 0. 0.]
    """
    if not isinstance(modes, Modes):
        raise ParameterError(f"modes must be a Modes object (from vk.modes); got {type(modes).__name__}")
    system = modes.system
    if system.is_damped:
        raise ParameterError("modal_constants describes undamped free vibration, but the system "
                             "has damping; use vk.free_response(system, t, x0, v0)")
    n = system.n
    x0 = _initial("x0", x0, n)
    v0 = _initial("v0", v0, n)
    X, M = modes.shapes, system.M
    mr = np.einsum("ir,ir->r", X, M @ X)
    q0, qd0 = X.T @ (M @ x0) / mr, X.T @ (M @ v0) / mr
    rigid = np.array(modes.rigid)
    w = np.where(rigid, 1.0, modes.omega)
    B = np.where(rigid, 0.0, qd0 / w)
    Ael = np.where(rigid, 0.0, q0)
    A = np.hypot(Ael, B)
    phi = np.where(A > 0, np.arctan2(B, Ael), 0.0)
    phi = np.where(phi <= -np.pi, np.pi, phi)
    return ModalConstants(readonly(A), readonly(phi), readonly(np.where(rigid, q0, 0.0)),
                          readonly(np.where(rigid, qd0, 0.0)), np.array(modes.omega), rigid, modes)


def free_response(system: System, t, x0, v0=None, *, n_modes: int | None = None) -> Response:
    """Free vibration from x(t[0]) = x0, x'(t[0]) = v0 in closed form (no time stepping).

    Parameters
    ----------
    system : System
    t : array_like, shape (nt,)
        Strictly increasing times [s]; the initial state is at ``t[0]``.
    x0, v0 : array_like, shape (n,)
        Initial displacements [m] and velocities [m/s] (v0 defaults to zeros).
    n_modes : int, optional
        Keep only the lowest ``n_modes`` modes (undamped or proportional damping only).

    Returns
    -------
    Response

    Raises
    ------
    TimeGridError, ShapeError, NotFiniteError
        Bad ``t``, ``x0`` or ``v0``.
    ParameterError
        ``n_modes`` < 1, > n, or truncation of non-proportionally damped modes; complex
        ``t``, ``x0`` or ``v0`` (times and initial states are real: nothing is dropped).

    Notes
    -----
    Per mode, with a = c_r/2 and tau = t - t[0]: undamped q = q0 cos(omega tau) +
    (q0'/omega) sin(omega tau); rigid-body q = q0 + q0' tau (undamped) or
    q0 + q0' (1 - e^{-c tau})/c (a drag c on it); under-, critically and over-damped modes
    by their closed forms.  Damping that couples modes (non-proportional C) is solved
    exactly in the state space of those modes: z(t_k+1) = expm(A dt) z(t_k).

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> r = vk.free_response(vk.chain([1.0], [4.0]), np.array([0.0, np.pi / 4]), [1.0])
    >>> print(r.x.round(12), r.v.round(12))
    [[1. 0.]] [[ 0. -2.]]
    """
    system = _check_system(system)
    t = time_grid("t", t)
    n = system.n
    x0 = _initial("x0", x0, n)
    v0 = _initial("v0", v0, n)
    m = _n_modes(n_modes, n)
    b = _modal(system, m)
    X = b.X[:, :m]
    q, qd = _modal_solve(b, t, X.T @ (system.M @ x0), X.T @ (system.M @ v0))
    return _response(t, X @ q, X @ qd, system, _method_name(b, m, "modal closed form"))


# -- forced response ---------------------------------------------------------------------------
def _load(force, t: np.ndarray, n: int, breakpoints):
    """Validate ``force``: (samples (n, nt), checked callable or None, breakpoints)."""
    if callable(force):
        f = load_function("force", force, n)
        F = np.stack([f(tk) for tk in t], axis=1)   # checked at the outputs too (and a scale)
        bp = () if breakpoints is None else breakpoint_times("breakpoints", breakpoints, t[0], t[-1])
        return F, f, bp
    if breakpoints is not None:
        raise ParameterError("breakpoints apply to a force given as a callable f(t); an array force "
                             "is piecewise linear between its samples, whose times are its breakpoints")
    F = finite_array("force", force)
    if F.shape != (n, t.size):
        raise ShapeError(f"force must be a callable f(t) -> ({n},) or an array of shape ({n}, {t.size}) "
                         f"(DOFs x times); got shape {F.shape}")
    return F, None, ()


def forced_response(system: System, t, force, x0=None, v0=None, *, method: str = "modal",
                    n_modes: int | None = None, breakpoints=None) -> Response:
    """Response to a force history f(t) from the initial state (x0, v0) at ``t[0]``.

    Parameters
    ----------
    system : System
    t : array_like, shape (nt,)
        Strictly increasing output times [s].
    force : callable or array_like
        ``f(t) -> (n,)`` [N], a function of continuous time (evaluated wherever the
        integrator needs it, not only at ``t``); or real samples of shape (n, nt) on ``t``,
        taken as piecewise linear between samples (both methods use this same interpolant).
    x0, v0 : array_like, shape (n,), optional
        Initial displacements and velocities (default rest).
    method : {"modal", "direct"}
        ``"modal"``: superposition of all (or the lowest ``n_modes``) modes, rigid-body modes
        included.  For a sampled force it is exact (rounding only): each mode, or the block
        of modes coupled by non-proportional damping, is advanced by the exact transition of
        the state-space equations over a piecewise-linear force (first-order hold), which is
        the complex-mode solution computed without diagonalising.  For a callable force the
        modal equations (coupled through XᵀCX only where the damping is non-proportional) are
        integrated in continuous time by DOP853 (see Notes).
        ``"direct"``: the physical equations M x'' + C x' + K x = f integrated by DOP853
        (rtol 1e-11, atol scaled to the solution), the independent reference.
        Both integrations are accurate to ~1e-9 of the response's size for smooth loads;
        jumps cost some of it (measured on rectangular pulses: <= 3e-9 where the error
        control has to find the jumps, <= 2e-10 with them given as ``breakpoints``).
    n_modes : int, optional
        Number of lowest modes kept by the modal method (undamped or proportional only).
    breakpoints : array_like, optional
        Times where a callable force jumps or switches on or off (for example the start and
        end of a pulse).  The integration restarts there and integrates each piece between
        breakpoints on its own open interval: needed for a pulse shorter than a third of the
        step bound (see Notes), and it makes jumps cheaper and more accurate.  Times outside
        (t[0], t[-1]) cannot change the result and are ignored.  Not for array forces.

    Returns
    -------
    Response

    Raises
    ------
    TimeGridError, ShapeError, NotFiniteError
        Bad ``t``, ``x0``, ``v0`` or ``breakpoints``; a force array of the wrong shape; a
        callable that returns the wrong shape or non-finite values (at any time).
    OptionError
        Unknown ``method``.
    ParameterError
        Bad ``n_modes``, ``n_modes`` with ``method="direct"``, ``breakpoints`` with an array
        force, a callable force that raises (chained to its exception, time named); complex
        times, initial states or forces (a load in time is real: write a harmonic load as
        its real part, or use :func:`vibkit.harmonic_response` with complex amplitudes).

    Notes
    -----
    Modal equations q_r'' + c_r q_r' + omega_r² q_r = X_rᵀ f(t) (mass-normalised X), with
    q(t[0]) = Xᵀ M x0, q'(t[0]) = Xᵀ M v0; x = X q.  Exact first-order-hold step
    (Van Loan): expm([[A h, B h, 0], [0, 0, I], [0, 0, 0]]) = [[Phi, G0, G1], ...] and
    z_{k+1} = Phi z_k + G0 f_k + G1 (f_{k+1} - f_k).

    A callable force is integrated in continuous time, never judged by its values at the
    output times: every DOP853 step is at most 1/8 of the shortest period (of the kept modes,
    or 2 pi / sqrt(||M⁻¹K||) for ``"direct"``) and at most half of every output interval it
    touches.  The 12 stage times of a step are at most 0.267 of the step apart, so a load
    that is non-zero for longer than a third of that bound is always seen, wherever it lies
    between the output times.  A shorter pulse can be missed: give its start and end as
    ``breakpoints``.

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> s = vk.chain([1.0], [1.0])
    >>> t = np.linspace(0.0, np.pi, 3)
    >>> r = vk.forced_response(s, t, lambda tau: np.array([1.0]))   # step: x = 1 - cos t
    >>> print(r.x.round(8))
    [[0. 1. 2.]]

    A pulse between two output times (x = cos(t - 0.8) - cos(t - 0.2) after it):

    >>> r = vk.forced_response(s, [0.0, 1.0], lambda tau: np.array([1.0 * (0.2 < tau < 0.8)]))
    >>> print(round(float(r.x[0, -1]), 8), round(np.cos(0.2) - np.cos(0.8), 8))
    0.28335987 0.28335987
    """
    system = _check_system(system)
    t = time_grid("t", t)
    n = system.n
    option("method", method, ("modal", "direct"))
    if method == "direct" and n_modes is not None:
        raise ParameterError("n_modes applies to method='modal' only; got n_modes with method='direct'")
    x0 = _initial("x0", x0, n)
    v0 = _initial("v0", v0, n)
    m = _n_modes(n_modes, n)
    F, fun, bp = _load(force, t, n, breakpoints)
    if method == "direct":
        from scipy.linalg import cho_factor, cho_solve

        cf = cho_factor(system.M)
        f = fun if fun is not None else interpolant(F, t)
        Minv = cho_solve(cf, np.eye(n))
        MK, MC = cho_solve(cf, system.K), cho_solve(cf, system.C)

        # x'' = M⁻¹ f - M⁻¹C x' - M⁻¹K x in its first-order form y' = A y + [0; M⁻¹ f], one
        # product per evaluation (half the time per step)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n], A[n:, n:] = -MK, -MC

        def rhs(tau, y):
            dy = A @ y
            dy[n:] += Minv @ f(tau)
            return dy

        w2max = float(np.linalg.norm(MK, np.inf))   # >= largest omega^2
        sampled = fun is None   # piecewise linear: restart at every sample, nothing hidden between
        y = integrate(None, t, np.r_[x0, v0], omega_max=np.sqrt(w2max),
                      breakpoints=t[1:-1] if sampled else bp,
                      follow_spacing=not sampled, rhs=rhs, load_accel=lambda tau: Minv @ f(tau))
        return _response(t, y[:n], y[n:], system, "direct (DOP853)")
    b = _modal(system, m)
    X = b.X[:, :m]
    q0, qd0 = X.T @ (system.M @ x0), X.T @ (system.M @ v0)
    if fun is None:
        q, qd = _modal_solve(b, t, q0, qd0, _modal_load(X, F))
        return _response(t, X @ q, X @ qd, system, _method_name(b, m, "modal exact (first-order hold)"))
    W2, Cm = b.omega[:m] ** 2, b.Cm[:m, :m]
    diagonal = not b.coupled[:m].any()
    c = np.diag(Cm)

    def accel(tau, q, qd):
        damp = c * qd if diagonal else Cm @ qd
        return X.T @ fun(tau) - damp - W2 * q

    y = integrate(accel, t, np.r_[q0, qd0], omega_max=float(np.sqrt(W2.max())), breakpoints=bp)
    return _response(t, X @ y[:m], X @ y[m:], system, _method_name(b, m, "modal (DOP853 on modal equations)"))
