r"""Modal (approximate) steady-state harmonic response of an MSTMM chain.

With unit-modal-mass augmented eigenvectors ``V^k`` and the loads ``Re(F e^{i Omega t})``,
the modal equations ``q'' + C q' + Omega_k^2 q = <F, V^k> e^{i Omega t}`` have the steady
state ``q = (diag(omega_k^2) - Omega^2 I + i Omega C)^{-1} f``, and the response is
``z = sum_k V^k q_k``.  ``C`` comes from ``damping=`` exactly as for
:func:`~vibkit.mstmm.transient_response` (the chapter's five treatments): ``"diagonal"``
keeps ``C_kk`` of the lumped dampers, ``"external"`` keeps their whole matrix (in the
frequency domain nothing lags: the coupled system is solved), Rayleigh and modal ratios are
diagonal, and the damping operator (``{"kind": "operator", "members": {j: c}, "coupling":
...}``) adds distributed damping along members (:mod:`vibkit.mstmm.damping_operator`;
couplings ``"full"`` and ``"external"`` solve the coupled system, ``"diagonal"`` keeps
``C_kk``).

Compared with :func:`~vibkit.mstmm.steady_state` (exact extended transfer matrices, lumped
dampers as ``k + i Omega c``), the errors are modal truncation and, with a diagonal
treatment, the dropped coupling: for a chain with a wall damper the two differ in the
third digit.

Examples
--------
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Spring(k=4.0, c=0.5), tm.LumpedMass(m=1.0)], kind="longitudinal")
>>> r = modal_steady_state(c, 1.0, loads=[tm.PointLoad(at=2, F=1.0)], damping="diagonal")
>>> X = complex(r.X[-1])                    # 1 / (k - m Omega^2 + i Omega c), one mode: exact
>>> print(round(X.real, 6), round(X.imag, 6))
0.324324 -0.054054
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import positive_int, readonly
from ..errors import ModelError, ParameterError
from .kinds import NamedStates

__all__ = ["ModalSteadyState", "modal_steady_state"]

#: Relative distance to a natural frequency of an undamped mode below which it is resonance.
RESONANCE_WINDOW = 1e-8


@dataclass(frozen=True, repr=False, eq=False)
class ModalSteadyState(NamedStates):
    """Steady-state amplitudes by modal superposition: ``z(t) = Re(Z e^{i Omega t})``.

    Attributes
    ----------
    chain : Chain
    Omega : float or ndarray (nW,)
        Load frequency [rad/s] (a sweep: an array).
    modes : ChainModes
    q : ndarray, complex, shape (n_modes,) or (n_modes, nW)
        Modal amplitudes.
    damping : str
    damping_matrix : ndarray (n_modes, n_modes)
        The ``C_kp`` used (diagonal for the diagonal treatments).
    states : ndarray, complex, shape (n_points, s) or (n_points, s, nW)
        Amplitudes at every connection point (``r.Y``, ``r.X``, ... by name).
    """

    chain: object
    Omega: object
    modes: object
    q: np.ndarray
    damping: str
    damping_matrix: np.ndarray
    states: np.ndarray

    def at(self, element: int, x) -> np.ndarray:
        """Amplitudes inside member ``element`` at ``x`` [m]: ``(s,) + x.shape`` (+ ``(nW,)``)."""
        parts = np.stack([v.at(element, x) for v in self.modes], -1)     # (s,) + x.shape + (n,)
        return parts @ self.q

    def __repr__(self) -> str:
        return (f"ModalSteadyState of a {self.chain.kind} chain: {self.q.shape[0]} modes, "
                f"damping={self.damping!r}")


def _forces(chain, loads, vecs, lay):
    """Generalised forces ``f_k = <F, V^k>`` (complex amplitudes allowed) and the sums of the
    absolute values of their terms (their rounding scale): two arrays ``(n,)``."""
    from .loads import PointLoad, field_index, point_components

    f = np.zeros(len(vecs), complex)
    size = np.zeros(len(vecs))
    for ld in loads:
        if isinstance(ld, PointLoad):
            parts = [(complex(amp), np.array([v.points[ld.at, comp] for v in vecs]), None)
                     for comp, amp, _ in point_components(chain.kind, ld)]
        else:
            e = chain.elements[ld.element]
            slot = e.fields(chain.kind)[field_index(chain, ld)].state[0]
            sel = [p for p, pc in enumerate(lay.pieces) if pc[2] == ld.element]
            g = np.stack([v.local_gauss_states[sel, :, slot] for v in vecs])
            parts = [(complex(ld.q), np.sum(lay.gw[sel] * g, axis=(1, 2)),
                      np.sum(np.abs(lay.gw[sel] * g), axis=(1, 2)))]
        for amp, P, Pabs in parts:
            f += amp * P
            size += abs(amp) * (np.abs(P) if Pabs is None else Pabs)
    return f, size


def modal_steady_state(chain, Omega, *, loads, n_modes: int = 20, damping=None) -> ModalSteadyState:
    """Steady-state response to ``Re(F e^{i Omega t})`` by modal superposition (module docstring).

    Parameters
    ----------
    chain : Chain
    Omega : float or array_like (nW,)
        Load frequency [rad/s] >= 0, or a 1-D sweep.
    loads : sequence of PointLoad / UniformLoad
        Amplitudes are numbers (complex for a phase).
    n_modes : int
        Number of lowest modes superposed (all of a lumped chain with fewer).
    damping : None, str or dict
        As for :func:`~vibkit.mstmm.transient_response`.

    Raises
    ------
    ParameterError
        ``Omega`` within ``RESONANCE_WINDOW`` (relative) of the frequency of a mode no damper
        reaches; a callable load amplitude; bad ``Omega``, ``n_modes`` or damping (as
        :func:`~vibkit.mstmm.transient_response`).
    ModelError
        A chain without mass.
    """
    from .chain import check_chain
    from .damping_operator import check_member_damping, damping_matrix
    from .eigen import modes as _modes
    from .harmonic import _frequency_argument
    from .loads import check_loads, is_time_dependent
    from .transient import _damping_spec

    chain = check_chain(chain)
    W, sweep = _frequency_argument(Omega)
    loads = check_loads(chain, loads)
    if is_time_dependent(loads):
        raise ParameterError("modal_steady_state needs load amplitudes that are numbers (complex for "
                             "a phase); got a callable of t")
    n_modes = positive_int("n_modes", n_modes)
    kind, par = _damping_spec(damping)
    if kind == "operator":
        check_member_damping(chain, par["members"], "damping['members']")
        check_member_damping(chain, par["strain_rate"], "damping['strain_rate']")
    if not any(e.is_member for e in chain.elements) and not any(
            e.mass_factors(chain.kind) is not None for e in chain.elements):
        raise ModelError("modal_steady_state needs modes, but the chain has no degree of freedom "
                         "with mass (no LumpedMass, Disk, RigidBody or member)")
    try:
        am = _modes(chain, n=n_modes)
    except ParameterError:
        if any(e.is_member for e in chain.elements):
            raise
        am = _modes(chain)                 # a lumped chain with fewer modes than n_modes: all
    vecs = list(am.vectors)
    omega = np.asarray(am.omega, float)
    n = len(vecs)
    if kind == "modal" and par["zeta"].size not in (1, n):
        raise ParameterError(f"damping['zeta'] must have 1 entry (for all modes) or {n} (one ratio "
                             f"per superposed mode); got {par['zeta'].size}")
    if kind in ("diagonal", "external"):
        C = damping_matrix(vecs)
    elif kind == "operator":
        C = damping_matrix(vecs, members=par["members"], strain_rate=par["strain_rate"])
    elif kind == "rayleigh":
        C = np.diag(par["alpha"] + par["beta"] * omega**2)
    elif kind == "modal":
        C = np.diag(2 * np.broadcast_to(par["zeta"], omega.shape) * omega)
    else:
        C = np.zeros((n, n))
    if kind == "diagonal" or (kind == "operator" and par["coupling"] == "diagonal"):
        C = np.diag(np.diag(C))
    f, fsize = _forces(chain, loads, vecs, lay=am.layout)
    # a generalised force within the rounding of its own terms is zero: the load does not
    # excite that mode (a symmetric mode under an antisymmetric load)
    f = np.where(np.abs(f) <= 16 * np.finfo(float).eps * fsize, 0.0, f)
    Ws = np.atleast_1d(np.asarray(W, float))
    # an undamped mode (its row of C zero: C is positive semi-definite) at its own frequency
    free = np.all(C == 0, axis=1)
    coupled = bool(np.any(C - np.diag(np.diag(C))))
    q = np.empty((n, Ws.size), complex)
    for i, Wi in enumerate(Ws):
        near = free & (np.abs(omega**2 - Wi**2) <= RESONANCE_WINDOW * np.maximum(omega**2, Wi**2))
        if np.any(near & (f != 0)):
            k = int(np.flatnonzero(near & (f != 0))[0])
            raise ParameterError(f"Omega = {Wi:g} rad/s is the natural frequency of mode {k} "
                                 f"(omega = {omega[k]:.10g} rad/s), which no damper reaches: the "
                                 "steady state is unbounded (resonance)")
        d = (omega**2 - Wi**2).astype(complex)
        d[near] = 1.0                     # an undamped, unloaded mode at its frequency: q_k = 0
        A = np.diag(d) + 1j * Wi * C
        q[:, i] = np.linalg.solve(A, f) if coupled else f / np.diag(A)
    points = np.stack([v.points for v in vecs], -1)                 # (n_points, s, n)
    states = points @ q
    if not sweep:
        q, states = q[:, 0], states[..., 0]
    return ModalSteadyState(chain, readonly(Ws.copy()) if sweep else float(W), am, readonly(q), kind,
                            readonly(C), readonly(states))
