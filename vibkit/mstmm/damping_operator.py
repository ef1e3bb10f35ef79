r"""The damping augmented operator of a chain and its modal matrix ``C_kp = <C V^k, V^p>``.

A viscously damped chain obeys ``M V'' + C V' + K V = f`` with the damping augmented operator
``C`` acting body by body on the velocities, like ``M`` on the accelerations (the chapter's
fifth treatment: the damping linear operator).  vibkit's ``C`` has three parts:

* **lumped dampers** ``c`` of the spring rows (Spring, RotationalSpring, GroundSpring;
  :meth:`~vibkit.mstmm.base.Element.springs`): the force ``c Delta'`` on the stretch
  ``Delta = d_O - d_I`` (to ground: ``d_I``);
* **distributed (external) viscous damping** ``c(x)`` along a member [N s/m^2: force per
  length per velocity; N m s/m for a shaft]: the force per length ``-c(x) w'(x, t)`` on every
  displacement field ``w`` of the member (a planar beam: axial and transverse, in member
  axes);
* **strain-rate (Kelvin-Voigt) damping** ``b`` [s] of a member: the stress ``b E eps'``, so the
  moment ``b EI v''`` (force ``b EA u'``, torque ``b GJ theta'``), the operator ``b K`` of the
  member: along a beam ``c = a rhoA + b EI d^4/dx^4`` is proportional damping.

Integrating by parts as for ``K`` (:mod:`vibkit.mstmm.body_stiffness`), its products are

.. math::

    C_{kp} = \langle C V^k, V^p\rangle = \sum_{\rm dampers} c\,\Delta^k \Delta^p
        + \sum_{\rm members} \int c(x) \sum_{\rm fields} w^k w^p\,dx
        + \sum_{\rm members} b \int \frac{F^k F^p}{S}\,dx

(``F`` the moment ``M`` or force ``N``, ``S`` = ``EI``, ``EA``, ``GJ``), symmetric, but not
diagonal unless ``C`` is a combination of ``M`` and ``K``: ``c = a rho`` on every member of a
chain whose mass is all in its members gives ``C = a I`` (unit modal mass), a common ``b`` on
every member of a chain whose stiffness is all in its members ``C = b diag(omega_k^2)``, so
``zeta_k = a / (2 omega_k) + b omega_k / 2`` exactly.

The integrals use the Gauss-Legendre points of the modes' layout (16 per piece of
``lambda <= 5``): exact to rounding for constant ``c``; for a callable ``c(x)`` the rule
integrates ``c`` times the modes' products, accurate to rounding when ``c`` is smooth on
every member (a ``c`` with a jump inside a member: split the member there).

Examples
--------
>>> import numpy as np
>>> from vibkit import mstmm as tm
>>> c = tm.Chain([tm.Beam(EI=1.0, rhoA=2.0, L=1.0)])                    # cantilever
>>> m = tm.modes(c, n=3)
>>> C = damping_matrix(m, members={0: 0.6})                               # c = 0.3 rhoA
>>> print(np.round(C, 12) + 0.0)                          # + 0.0: no -0.
[[0.3 0.  0. ]
 [0.  0.3 0. ]
 [0.  0.  0.3]]
"""

from __future__ import annotations

from numbers import Real

import numpy as np

from ..errors import NotFiniteError, ParameterError, ShapeError

__all__ = ["damping_matrix", "check_member_damping", "damper_rows"]


def check_member_damping(chain, members, name: str) -> dict:
    """Validated ``{element: c}`` for the members of ``chain`` (``c`` a number >= 0 or a
    callable of ``x``; None means none).  Keys must be indices of Beam, Rod or Shaft elements."""
    if members is None:
        return {}
    if not isinstance(members, dict):
        raise ParameterError(f"{name} must be a dict {{member index: coefficient}}; got "
                             f"{type(members).__name__}")
    out = {}
    for key, value in members.items():
        if isinstance(key, bool) or not isinstance(key, (int, np.integer)) or \
                not 0 <= key < len(chain.elements):
            raise ParameterError(f"{name} keys must be element indices in [0, {len(chain.elements)}); "
                                 f"got {key!r}")
        e = chain.elements[key]
        if not e.is_member:
            raise ParameterError(f"{name}[{key}]: element {key} is a {type(e).__name__}, not a Beam, "
                                 "Rod or Shaft (damping along a length needs a member; a lumped "
                                 "damper is the c of a Spring or GroundSpring)")
        if callable(value):
            out[int(key)] = value
            continue
        if isinstance(value, bool) or not isinstance(value, Real) or not np.isfinite(value) or value < 0:
            raise ParameterError(f"{name}[{key}] must be a finite number >= 0 or a callable of x [m] "
                                 f"returning such numbers; got {value!r}")
        out[int(key)] = float(value)
    return out


def _coefficient_values(c, x, name: str, element: int) -> np.ndarray:
    """``c(x)`` at the positions ``x`` (array) of member ``element``, checked."""
    if not callable(c):
        return np.full(x.shape, c)
    try:
        raw = c(x)
    except Exception as exc:  # noqa: BLE001 - re-raised with the argument named
        raise ParameterError(f"{name}[{element}](x) raised {type(exc).__name__}: {exc} (it is called "
                             f"with an array of positions x [m] inside element {element})") from exc
    y = np.asarray(raw)
    if y.dtype.kind not in "iuf":
        raise ParameterError(f"{name}[{element}](x) must return real numbers; got {raw!r}"
                             if y.dtype.kind != "c" else
                             f"{name}[{element}](x) must return real coefficients; got complex values")
    if y.shape not in ((), x.shape):
        raise ShapeError(f"{name}[{element}](x) must return one coefficient per position: shape "
                         f"{x.shape} for x of shape {x.shape} (or a constant); got shape {y.shape}")
    y = np.broadcast_to(y.astype(float), x.shape)
    if not np.all(np.isfinite(y)):
        raise NotFiniteError(f"{name}[{element}](x) must be finite")
    if np.any(y < 0):
        raise ParameterError(f"{name}[{element}](x) must be >= 0 (a damper takes energy out); got "
                             f"{float(y.min())!r}")
    return y


def damper_rows(v):
    """Rows (c, values) with <C u, v> = sum c * u_row * v_row over the lumped dampers: every
    spring row with ``c > 0`` (:meth:`~vibkit.mstmm.base.Element.springs`), on ``d_O - d_I``
    of its component or, to ground, on ``d_I``."""
    P, kind = v.points, v.chain.kind
    c, vals = [], []
    for j, e in enumerate(v.chain.elements):
        for comp, _, cc, ground in e.springs(kind):
            if cc > 0:
                c.append(cc)
                vals.append(P[j, comp] if ground else P[j + 1, comp] - P[j, comp])
    return np.array(c), np.array(vals)


def damping_matrix(vectors, *, members=None, strain_rate=None, dampers: bool = True) -> np.ndarray:
    """``C_kp = <C V^k, V^p>`` of augmented eigenvectors (module docstring), shape ``(n, n)``.

    Parameters
    ----------
    vectors : ChainModes or sequence of AugmentedEigenvector
        Modes of one chain (unit modal mass: ``C_kk = 2 zeta_k omega_k`` when ``C`` is diagonal).
    members : dict, optional
        ``{member index: c}``, distributed viscous damping ``c`` [N s/m^2] along the member: a
        number >= 0, or a callable ``c(x)`` of the distance ``x`` [m] from the member's input
        (called with an array, returning an array of the same shape or a constant).
    strain_rate : dict, optional
        ``{member index: b}``, Kelvin-Voigt coefficient ``b`` [s] >= 0 (numbers only).
    dampers : bool
        Include the lumped dampers of the springs (default True).

    Raises
    ------
    ParameterError, ShapeError, NotFiniteError
        Keys that are not members, negative or non-finite coefficients, a callable that
        raises or returns the wrong shape.
    ModelError
        Vectors of different chains.
    """
    from .augmented import vector_list

    vecs = vector_list(vectors)
    chain = vecs[0].chain
    if not isinstance(dampers, (bool, np.bool_)):
        raise ParameterError(f"dampers must be True or False; got {dampers!r}")
    members = check_member_damping(chain, members, "members")
    strain = check_member_damping(chain, strain_rate, "strain_rate")
    if any(callable(b) for b in strain.values()):
        raise ParameterError("strain_rate values must be numbers b [s] (one per member), not callables")
    n = len(vecs)
    C = np.zeros((n, n))
    if dampers:
        rows = [damper_rows(v) for v in vecs]
        if rows[0][0].size:
            X = np.stack([r[1] for r in rows], 1)
            C += X.T @ (rows[0][0][:, None] * X)
    if not (members or strain):
        return C
    lay = vecs[0].layout
    L = np.stack([v.local_gauss_states for v in vecs])                 # (n, P, G, s)
    p, slot, _, S, energy = lay.fields
    coef = {}
    for f in range(p.size):
        j, x0 = lay.pieces[p[f]][2], lay.pieces[p[f]][3]
        w = lay.gw[p[f]]
        if j in members:
            if p[f] not in coef:
                coef[p[f]] = _coefficient_values(members[j], x0 + lay.gx[p[f]], "members", j)
            u = L[:, p[f], :, slot[f]]
            C += (u * (coef[p[f]] * w)) @ u.T
        if strain.get(j, 0.0) > 0:
            F = L[:, p[f], :, energy[f]]
            C += (F * (strain[j] * w / S[f])) @ F.T
    return 0.5 * (C + C.T)
