r"""Transient response of an MSTMM chain by modal superposition with augmented eigenvectors.

With unit-modal-mass augmented eigenvectors ``V^k`` (:func:`vibkit.mstmm.modes`), the body
dynamics equations decouple into ``q_k'' + c_k q_k' + omega_k^2 q_k = f_k(t)``, with

* the generalised force ``f_k(t) = <f, V^k> = sum F(t) Y^k(point) + C(t) Theta^k(point)
  + sum q(t) int Y^k dx`` (point forces, counter-clockwise point moments, uniform loads;
  planar ``Fx X^k + Fy Y^k + C Theta^k`` and ``int q v^k dx`` along the loaded member field);
* initial conditions projected with the augmented mass operator,
  ``q_k(0) = <M u_0, V^k>``, ``q_k'(0) = <M v_0, V^k>``;
* the response ``u(x, t) = sum_k V^k(x) q_k(t)`` (states too: ``M``, ``Q`` are superposed
  the same way).

Each modal equation is advanced *exactly* from output time to output time
(:mod:`vibkit.mstmm.modal_integration`): loads given as numbers (constant from ``t[0]``) by
the matrix exponential of the augmented state matrix; loads given as callables ``f(t)`` are
functions of continuous time, entered through the Duhamel integral with each mode's exact
impulse response and the load integrated by adaptive Gauss-Kronrod quadrature between the
output times (a pulse that is zero at every output time still acts).  The only errors are
modal truncation and the quadrature (relative ``~1e-12``).

Damping (the chapter's five treatments), ``damping=``:

``None``
    undamped.
``"diagonal"`` or ``{"kind": "diagonal"}``
    ``C_kp = <C V^k, V^p>`` from the dampers ``c`` of the elements' spring rows (Spring,
    RotationalSpring, GroundSpring; :meth:`~vibkit.mstmm.base.Element.springs`); only the
    diagonal ``c_k = C_kk`` is kept (off-diagonal dropped).
``{"kind": "rayleigh", "alpha": a, "beta": b}``
    proportional damping ``C = a M + b K``: ``c_k = a + b omega_k^2`` (exactly decoupled).
    Both keys are required (write ``0.0`` for a term you do not want) [a: 1/s, b: s].
``{"kind": "modal", "zeta": [z_1, ...]}``
    measured modal damping ratios: ``c_k = 2 zeta_k omega_k``.  ``zeta`` is a *ratio*
    (``0.05`` for 5 %, not ``5``); one entry per superposed mode (``len(zeta)`` must equal
    the number of modes used, ``min(n_modes, number of modes)``) or a single number for all.
    ``zeta >= 1`` is accepted: critically damped or overdamped modes (no oscillation).
``"external"`` or ``{"kind": "external"}``
    the full ``C_kp`` coupling kept as an external force evaluated with the modal velocities
    of the previous step, ``f_k -= sum_p C_kp q_p'(t_{i})`` held over ``[t_i, t_{i+1}]``
    (explicit: accurate when ``max c * dt`` is small).
``{"kind": "operator", "members": {j: c}, "coupling": ...}`` (optional ``"strain_rate": {j: b}``)
    the damping linear operator (:mod:`vibkit.mstmm.damping_operator`): the lumped dampers
    plus distributed viscous damping ``c`` [N s/m^2] along members ``j`` (a number or a
    callable ``c(x)``) and Kelvin-Voigt strain-rate damping ``b`` [s], projected on the modes:
    ``C_kp = <C V^k, V^p>`` (:func:`~vibkit.mstmm.damping_operator.damping_matrix`).
    ``"coupling"`` says how the modal equations take it: ``"full"`` keeps the whole matrix and
    integrates the coupled equations exactly (loads given as numbers; the first-order-hold
    ``expm`` of the ``2n``-state system, :func:`~vibkit.mstmm.modal_integration.integrate_coupled`),
    ``"diagonal"`` keeps ``C_kk`` (exact when ``C`` is diagonal, e.g. ``c = a rhoA`` on a
    beam), ``"external"`` as the ``"external"`` kind.  ``"members"`` may be ``{}`` (the lumped
    dampers only).

A missing or unknown key, or an unknown ``kind``, raises (the message names the key and the
keys expected); nothing defaults silently.

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0)])          # omega = 2 rad/s
>>> t = np.linspace(0.0, np.pi, 5)
>>> r = tm.transient_response(c, t, initial={1: [1.0]}, n_modes=1)
>>> print(r.Y[1].round(6))                                          # cos(2 t)
[ 1. -0. -1.  0.  1.]
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Real

import numpy as np

from .._checks import finite_array, option, positive_int, readonly, time_grid
from ..errors import ModelError, NotFiniteError, OptionError, ParameterError, ShapeError
from .kinds import NamedStates
from .chain import check_chain
from .members import to_local
from .damping_operator import check_member_damping, damping_matrix
from .modal_integration import duhamel_increments, integrate, integrate_coupled

__all__ = ["DAMPING_KINDS", "COUPLINGS", "TransientResponse", "transient_response"]

DAMPING_KINDS = ("none", "diagonal", "rayleigh", "modal", "external", "operator")
#: How the modal equations take the damping operator's matrix (``damping["coupling"]``).
COUPLINGS = ("full", "diagonal", "external")


@dataclass(frozen=True, repr=False, eq=False)
class TransientResponse(NamedStates):
    """Time response of a chain by modal superposition.

    Attributes
    ----------
    chain : Chain
    t : ndarray, shape (nt,)
        Times [s].
    modes : ChainModes
        The modes used (``n_modes`` lowest).
    q, qdot : ndarray, shape (n_modes, nt)
        Modal coordinates and velocities (unit-modal-mass vectors).
    damping : str
        The damping treatment used.
    damping_matrix : ndarray (n_modes, n_modes) or None
        ``C_kp = <C V^k, V^p>`` of the ``"operator"`` kind (None for the other kinds).
    states : ndarray, shape (n_points, s, nt)
        State at every connection point over time (``[Y, Theta, M, Q]`` transverse), also by
        name: ``r.X``, ``r.Theta``, ``r.Qy``, ... (``chain.state_names``), ``(n_points, nt)``.
    """

    chain: object
    t: np.ndarray
    modes: object
    q: np.ndarray
    qdot: np.ndarray
    damping: str
    states: np.ndarray
    damping_matrix: np.ndarray | None = None

    @property
    def Y(self) -> np.ndarray:
        """Displacement ``Y`` at every connection point, shape ``(n_points, nt)`` (the chain's
        displacement ``X`` or ``Theta_x`` in longitudinal and torsional chains)."""
        names = self.chain.state_names
        return self.states[:, names.index("Y") if "Y" in names else 0, :]

    @property
    def velocity(self) -> np.ndarray:
        """Velocity of the displacements at every point: ``(n_points, nt)`` in 1-D chains (of
        the first displacement, as :attr:`Y`), ``(n_points, 3, nt)`` (``X, Y, Theta``) planar."""
        nc = self.chain.kind_info.nc
        Pk = np.stack([v.points[:, :nc] for v in self.modes], -1)          # (n_points, nc, n)
        out = Pk @ self.qdot
        if self.chain.kind_info.planar:
            return out
        return out[:, self.chain.state_names.index("Y") if "Y" in self.chain.state_names else 0]

    def at(self, element: int, x) -> np.ndarray:
        """State inside member ``element`` at ``x`` [m] over time, shape ``(s,) + x.shape + (nt,)``."""
        parts = np.stack([v.at(element, x) for v in self.modes], -1)     # (s,) + x.shape + (n,)
        return parts @ self.q

    def __repr__(self) -> str:
        with np.printoptions(precision=4, suppress=True, linewidth=100):
            return (f"TransientResponse of a {self.chain.kind} chain: {self.q.shape[0]} modes, "
                    f"{self.t.size} times in [{self.t[0]:g}, {self.t[-1]:g}] s, "
                    f"damping={self.damping!r}\n  Y at the right end, first samples: "
                    f"{self.Y[-1, :6]}")


# -- damping ----------------------------------------------------------------------------
_DAMPING_KEYS = {"none": (), "diagonal": (), "external": (), "rayleigh": ("alpha", "beta"),
                 "modal": ("zeta",), "operator": ("members", "coupling")}
_OPTIONAL_KEYS = {"operator": ("strain_rate",)}


def _damping_spec(damping):
    """Validate ``damping=``: ``(kind, parameters)``; every key of the kind is required."""
    if damping is None:
        return "none", {}
    if isinstance(damping, str):
        option("damping", damping, ("none", "diagonal", "external"))
        return damping, {}
    if not isinstance(damping, dict) or "kind" not in damping:
        raise OptionError(f"damping must be None, 'diagonal', 'external' or a dict with a 'kind' "
                          f"key ({', '.join(map(repr, DAMPING_KINDS))}); got {damping!r}")
    kind = option("damping['kind']", damping["kind"], DAMPING_KINDS)
    expected = _DAMPING_KEYS[kind]
    shown = ", ".join(["'kind'"] + [repr(k) for k in expected])
    optional = _OPTIONAL_KEYS.get(kind, ())
    shown_all = shown + "".join(f", optional {k!r}" for k in optional)
    extra = sorted(set(damping) - {"kind"} - set(expected) - set(optional), key=str)
    if extra:
        raise OptionError(f"damping kind {kind!r} takes the keys {shown_all}; got unknown key(s) "
                          f"{', '.join(map(repr, extra))}")
    missing = [k for k in expected if k not in damping]
    if missing:
        raise ParameterError(f"damping kind {kind!r} needs the keys {shown}; missing "
                             f"{', '.join(map(repr, missing))} (give 0.0 explicitly for a term "
                             f"you do not want)" if kind == "rayleigh" else
                             f"damping kind {kind!r} needs the keys {shown}; missing "
                             f"{', '.join(map(repr, missing))} ('members': {{member index: c}}, "
                             f"possibly {{}}; 'coupling': one of {', '.join(map(repr, COUPLINGS))})"
                             if kind == "operator" else
                             f"damping kind {kind!r} needs the keys {shown}; missing "
                             f"{', '.join(map(repr, missing))} (one damping ratio per mode, or "
                             f"one for all)")
    if kind == "rayleigh":
        out = {}
        for key in expected:
            v = damping[key]
            if isinstance(v, bool) or not isinstance(v, Real) or not np.isfinite(v) or v < 0:
                raise ParameterError(f"damping['{key}'] must be a finite number >= 0; got {v!r}")
            out[key] = float(v)
        return kind, out
    if kind == "modal":
        zeta = damping["zeta"]
        try:
            z = np.atleast_1d(np.asarray(zeta, dtype=float))
        except (TypeError, ValueError):
            raise ParameterError(f"damping['zeta'] must be damping ratios (numbers); got {zeta!r}") from None
        if z.ndim != 1 or z.size == 0 or not np.all(np.isfinite(z)) or np.any(z < 0):
            raise ParameterError(f"damping['zeta'] must be a number or a 1-D sequence of finite "
                                 f"ratios >= 0; got {zeta!r}")
        return kind, {"zeta": z}
    if kind == "operator":
        return kind, {"members": damping["members"], "strain_rate": damping.get("strain_rate"),
                      "coupling": option("damping['coupling']", damping["coupling"], COUPLINGS)}
    return kind, {}


def _modal_damping_matrix(vecs):
    """``C_kp`` of the lumped dampers (:func:`~vibkit.mstmm.damping_operator.damping_matrix`)."""
    return damping_matrix(vecs)


# -- projections --------------------------------------------------------------------------
def _field_local(chain, lay, field, name):
    """A displacement field at the Gauss points of ``lay``, in member axes: ``(P, N_GAUSS, s)``
    (state slots other than the displacements are zero), and its point coordinates
    ``(n_points, nc)``."""
    kd = chain.kind_info
    pts = np.zeros((chain.n_points, kd.nc))
    for j, e in enumerate(chain.elements):
        if not e.is_member and e.mass_factors(chain.kind) is not None:
            pts[j] = _field_point(field, chain, j, kd.nc, name)
    if not lay.P:
        return np.zeros((0, 0, kd.s)), pts
    Z = np.zeros((lay.P, lay.gx.shape[1], kd.s))
    for i, (_, _, j, x0, _) in enumerate(lay.pieces):
        Z[i, :, :] = _field_member(field, chain, lay, j, x0 + lay.gx[i], name).T
    return np.swapaxes(to_local(lay.members, np.swapaxes(Z, 0, 1), chain.kind), 0, 1), pts


def _field_member(field, chain, lay, j, x, name):
    """Global state ``(s, nx)`` of ``field`` inside member ``j`` (displacements only for a
    dict: 1-D a callable returning the displacement, planar ``(X(x), Y(x))``)."""
    s = chain.state_size
    prim = list(lay.primary)
    if not isinstance(field, dict):
        return np.asarray(field.at(j, x)).real
    out = np.zeros((s, x.size))
    f = field.get(j)
    if f is None:
        return out
    if not callable(f):
        raise ParameterError(f"{name}[{j}] must be a callable of x for a member; got {f!r}")
    try:
        raw = f(x)
    except Exception as exc:  # noqa: BLE001 - re-raised with the argument named
        raise ParameterError(f"{name}[{j}](x) raised {type(exc).__name__}: {exc} (it is called "
                             f"with an array of positions x [m] inside element {j})") from exc
    y = np.asarray(raw)
    if y.dtype.kind == "c":
        raise ParameterError(f"{name}[{j}](x) must return real displacements; got complex values")
    if y.dtype.kind not in "iuf":
        raise ShapeError(f"{name}[{j}](x) must return real numbers; got {raw!r}")
    want = (len(prim),) + x.shape if len(prim) > 1 else x.shape
    what = "(X(x), Y(x)) in global axes" if len(prim) > 1 else "one displacement per position"
    if y.shape != want:
        if y.ndim != 0 and not (len(prim) > 1 and y.shape == (len(prim),)):
            raise ShapeError(f"{name}[{j}](x) must return {what}: shape {want} for x of shape "
                             f"{x.shape} (or constants); got shape {y.shape}")
        y = np.broadcast_to(y.reshape(y.shape + (1,) * (len(want) - y.ndim)), want)
    y = y.astype(float)
    if not np.all(np.isfinite(y)):
        raise NotFiniteError(f"{name}[{j}](x) must be finite")
    out[prim] = y.reshape(len(prim), -1)
    return out


def _field_point(field, chain, j, nc, name):
    if isinstance(field, dict):
        f = field.get(j)
        if f is None:
            return np.zeros(nc)
        what = ", ".join(chain.kind_info.displacement_names)
        raw = np.asarray(f) if not callable(f) else None
        if raw is None or raw.dtype.kind not in "iufc":
            raise ShapeError(f"{name}[{j}] must hold the {nc} coordinate(s) [{what}] of element {j} "
                             f"({type(chain.elements[j]).__name__}) as numbers; got {f!r}")
        if raw.dtype.kind == "c":
            raise ParameterError(f"{name}[{j}] must be real coordinates; got {f!r}")
        arr = np.atleast_1d(raw.astype(float))
        if arr.size == 1 and nc == 2:
            arr = np.array([arr[0], 0.0])
        if arr.shape != (nc,):
            raise ShapeError(f"{name}[{j}] must hold {nc} coordinate(s) [{what}] of element {j} "
                             f"({type(chain.elements[j]).__name__}); got {f!r}")
        if not np.all(np.isfinite(arr)):
            raise NotFiniteError(f"{name}[{j}] must be finite; got {f!r}")
        return arr
    pts = getattr(field, "points", None)
    if pts is None:
        pts = field.states
    return np.asarray(pts)[j, :nc].real


def _check_field(chain, field, name):
    if field is None:
        return None
    if isinstance(field, dict):
        for key in field:
            if isinstance(key, bool) or not isinstance(key, (int, np.integer)) or not 0 <= key < len(chain.elements):
                raise ParameterError(f"{name} keys must be element indices in [0, {len(chain.elements)}); "
                                     f"got {key!r}")
            e = chain.elements[key]
            if not e.is_member and e.mass_factors(chain.kind) is None:
                raise ParameterError(
                    f"{name}[{key}]: element {key} is a {type(e).__name__}, which has no mass and no "
                    "coordinates of its own; give the field of the bodies (a callable of x for a "
                    "Beam, Rod or Shaft; coordinates for a LumpedMass, Disk or RigidBody)")
        return field
    if hasattr(field, "at") and (hasattr(field, "points") or hasattr(field, "states")):
        if getattr(field, "chain", chain) is not chain:
            raise ModelError(f"{name} belongs to a different chain")
        st = getattr(field, "states", None)
        if st is not None and np.ndim(st) != 2:
            raise ParameterError(f"{name} must be a static (or single-time) state: states of shape "
                                 f"(n_points, s); got shape {np.shape(st)}")
        if st is not None and np.iscomplexobj(st):
            raise ParameterError(f"{name} must be a real field; got a {getattr(field, 'kind', 'complex')} "
                                 "response of complex amplitudes (use static_response, or build the "
                                 "field at one instant as a dict)")
        return field
    raise ParameterError(f"{name} must be None, a StateResponse (e.g. static_response), an "
                         f"AugmentedEigenvector or a dict {{element: callable(x) or coordinates}}; "
                         f"got {type(field).__name__}")


def _load_terms(chain, loads, vecs, lay):
    """The generalised forces ``f_k(t) = sum P_k * amplitude(t)``: ``(constant (n,), callables)``.

    A point load works on the displacements of its point (its generalised forces,
    :func:`~vibkit.mstmm.loads.point_components`); a uniform load on the displacement of its
    member field, ``int q v^k dx`` on the quadrature of ``lay`` (member axes).
    ``callables`` is a list of ``(P, f, label)``; the constant part sums the number amplitudes
    (real: a load in time is real; complex amplitudes are refused by name).
    """
    from .loads import PointLoad, amplitude_samples, field_index, point_components

    const = np.zeros(len(vecs))
    terms = []
    for i, ld in enumerate(loads):
        if isinstance(ld, PointLoad):
            parts = [(np.array([v.points[ld.at, comp] for v in vecs]), amp, f"loads[{i}].{label}")
                     for comp, amp, label in point_components(chain.kind, ld)]
        else:
            e = chain.elements[ld.element]
            slot = e.fields(chain.kind)[field_index(chain, ld)].state[0]
            sel = [p for p, pc in enumerate(lay.pieces) if pc[2] == ld.element]
            parts = [(np.array([np.sum(lay.gw[sel] * v.local_gauss_states[sel, :, slot]) for v in vecs]),
                      ld.q, f"loads[{i}].q")]
        for P, amp, label in parts:
            if callable(amp):
                terms.append((P, amp, label))
            else:
                const += P * float(amplitude_samples(amp, 0.0, label))
    return const, terms


def _breakpoints(breakpoints, t):
    b = finite_array("breakpoints", breakpoints)
    if b.ndim > 1:
        raise ShapeError(f"breakpoints must be a 1-D sequence of times [s]; got shape {b.shape}")
    return np.unique(np.atleast_1d(b))


def transient_response(chain, t, *, initial=None, initial_velocity=None, loads=None,
                       n_modes: int = 20, damping=None, breakpoints=()) -> TransientResponse:
    """Transient response of a chain by modal superposition of augmented eigenvectors.

    Parameters
    ----------
    chain : Chain
    t : array_like, shape (nt,)
        Strictly increasing times [s]; the initial conditions hold at ``t[0]``.
    initial, initial_velocity : optional
        Initial displacement [m] and velocity [m/s] fields: a
        :class:`~vibkit.mstmm.StateResponse` (e.g. ``static_response(chain, loads=...)``, the
        deflection released at ``t[0]``), an :class:`~vibkit.mstmm.AugmentedEigenvector`, or a
        dict ``{element: value}`` with a callable ``x -> displacement`` for members (Beam, Rod,
        Shaft; planar: ``x -> (X(x), Y(x))`` in global axes, an array ``(2,) + x.shape``) and
        the coordinates (``[Y, Theta]``, ``[X]``; planar ``[X, Y, Theta]``) for lumped masses,
        disks and rigid bodies.  Default: at rest.
    loads : sequence of PointLoad / UniformLoad, optional
        Amplitudes are real numbers (constant from ``t[0]``) or callables ``f(t)`` [N, N m,
        N/m] returning one real number for a float ``t``; a callable is a function of
        continuous time, evaluated between the output times too.
    n_modes : int
        Number of lowest modes superposed (rigid-body modes included).
    damping : None, str or dict
        See the module docstring: None, ``"diagonal"``, ``"external"``,
        ``{"kind": "rayleigh", "alpha": a, "beta": b}`` (both required),
        ``{"kind": "modal", "zeta": z}`` (``z`` a ratio such as 0.05, not a percentage),
        ``{"kind": "operator", "members": {j: c}, "coupling": "full"}`` (distributed damping
        along members plus the lumped dampers; optional ``"strain_rate": {j: b}``).
    breakpoints : sequence of float, optional
        Times [s] where a callable load jumps or a short pulse starts or ends.  The load is
        evaluated at least every 1/75 of the shortest modal period (15 Gauss-Kronrod nodes
        per segment of 1/8 period), so only features shorter than that need them.

    Returns
    -------
    TransientResponse

    Raises
    ------
    ModelError
        ``chain`` not a Chain, a chain without mass (no modes), or a field from another
        chain.
    TimeGridError
        ``t`` not 1-D strictly increasing.
    OptionError, ParameterError
        Unknown damping kind, keys or coupling, negative ratios or damping coefficients,
        a ``damping['members']`` key that is not a member, a callable load with coupling
        ``"full"``; bad fields, loads or ``n_modes``; a
        complex load amplitude; a field key naming an element without mass (a spring); a
        callable load or field that raises (re-raised as ParameterError naming it).
    ShapeError, NotFiniteError
        A callable load returning an array, text or NaN; a field of the wrong shape.

    Notes
    -----
    ``q_k'' + c_k q_k' + omega_k^2 q_k = <f(t), V^k>``, ``q_k(t_0) = <M u_0, V^k>``,
    ``q_k'(t_0) = <M v_0, V^k>`` (unit modal mass), advanced with the exact transition
    ``expm`` of ``[[0, 1, 0, 0], [-omega^2, -c, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]] h``; a
    callable load adds ``int [g, g'](t_{i+1} - tau) f_k(tau) dtau`` over each interval.

    Examples
    --------
    >>> import numpy as np
    >>> from vibkit import mstmm as tm
    >>> c = tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0)])
    >>> r = tm.transient_response(c, [0.0, np.pi], loads=[tm.PointLoad(at=1, F=1.0)], n_modes=1)
    >>> print(r.Y[1].round(6))                              # 1 - cos t
    [0. 2.]
    """
    from .eigen import modes as _modes

    chain = check_chain(chain)
    t = time_grid("t", t)
    n_modes = positive_int("n_modes", n_modes)
    kind, par = _damping_spec(damping)
    if kind == "operator":           # checked before any mode is computed
        check_member_damping(chain, par["members"], "damping['members']")
        check_member_damping(chain, par["strain_rate"], "damping['strain_rate']")
    initial = _check_field(chain, initial, "initial")
    initial_velocity = _check_field(chain, initial_velocity, "initial_velocity")
    from .loads import check_loads, is_time_dependent, real_amplitudes

    loads = check_loads(chain, loads)
    real_amplitudes(loads, "transient_response")
    if kind == "operator" and par["coupling"] == "full" and is_time_dependent(loads):
        raise OptionError(
            "damping coupling 'full' integrates the coupled modal equations for loads given as "
            "numbers; a load amplitude is a callable of t: use coupling 'diagonal' or 'external' "
            "for callable loads")
    bps = _breakpoints(breakpoints, t)
    if any(e.is_member for e in chain.elements):
        am = _modes(chain, n=n_modes)      # infinitely many modes: n_modes is always available
    else:
        try:
            am = _modes(chain, n=n_modes)
        except ParameterError:
            am = _modes(chain)             # a lumped chain with fewer modes than n_modes: all
    if kind == "modal" and par["zeta"].size not in (1, len(am)):
        raise ParameterError(f"damping['zeta'] must have 1 entry (for all modes) or {len(am)} "
                             f"(one ratio per superposed mode, n_modes={n_modes}); got "
                             f"{par['zeta'].size}")
    if not len(am):
        raise ModelError("transient_response needs modes to superpose, but the chain has no "
                         "degree of freedom with mass (no LumpedMass, Disk, RigidBody or member): "
                         "it has no natural modes; add the masses of the bodies")
    vecs = list(am.vectors)
    lay = am.layout
    omega = np.asarray(am.omega, float)
    points = np.stack([v.points for v in vecs])                  # (n, n_points, s)
    W, Xm = lay.mass_rows(np.stack([v.local_gauss_states for v in vecs]), points)   # all modes

    def project(field, name):
        """``<M u, V^k>`` of a displacement (or velocity) field, all modes: ``(n,)``."""
        if field is None:
            return np.zeros(len(vecs))
        return Xm @ (W * lay.mass_rows(*_field_local(chain, lay, field, name))[1])

    x0, v0 = project(initial, "initial"), project(initial_velocity, "initial_velocity")
    const, terms = _load_terms(chain, loads, vecs, lay)
    f = np.repeat(const[:, None], t.size, 1)
    cdamp = np.zeros(len(vecs))
    Cext = None
    if kind == "diagonal":
        cdamp = np.diag(_modal_damping_matrix(vecs)).copy()
    elif kind == "rayleigh":
        cdamp = par["alpha"] + par["beta"] * omega**2
    elif kind == "modal":
        cdamp = 2 * np.broadcast_to(par["zeta"], omega.shape) * omega
    elif kind == "external":
        Cext = _modal_damping_matrix(vecs)
    Cop = None
    if kind == "operator":
        Cop = damping_matrix(vecs, members=par["members"], strain_rate=par["strain_rate"])
        if par["coupling"] == "diagonal":
            cdamp = np.diag(Cop).copy()
        elif par["coupling"] == "external":
            Cext = Cop
    if kind == "operator" and par["coupling"] == "full":
        q, qd = integrate_coupled(omega, Cop, f, t, x0, v0)
    else:
        inc = duhamel_increments(omega, cdamp, terms, t, bps) if terms else None
        q, qd = integrate(omega, cdamp, f, t, x0, v0, Cext, inc)
    states = np.moveaxis(points, 0, -1) @ q                      # (n_points, s, nt)
    return TransientResponse(chain, readonly(t), am, readonly(q), readonly(qd), kind,
                             readonly(states), None if Cop is None else readonly(Cop))
