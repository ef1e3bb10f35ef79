"""Named textbook systems of the MDOF lecture, as numeric :class:`vibkit.System` objects.

Every model states its sketch, coordinates and modelling assumptions.  The models derived
with Lagrange's equations also have a ``*_lagrangian()`` function returning the sympy
energies (:class:`vibkit.symbolic.Lagrangian`): T, V, the Rayleigh dissipation function D,
the coordinates q and the generalised forces Q, with symbols named like the keyword
arguments of the numeric model, so that::

    model_lagrangian().to_system(subs=dict(m=..., k1=...))   ==   model(m=..., k1=...)

(the tests check this for every model).  Coordinates are measured from the static
equilibrium; SI units throughout (kg, kg m^2, m, N/m, N m/rad, N s/m).

======================================  ===========================================  =====
model                                   what it shows                                DOFs
======================================  ===========================================  =====
:func:`three_dof_chain`                 the lecture's fixed-free chain, cubic roots  3
:func:`freight_cars_example`            unrestrained system, rigid-body mode         3
:func:`compressor_turbine_generator`    torsional chain derived with Lagrange        3
:func:`rigid_bar`                       coupling depends on the coordinates          2
:func:`trailer_pendulum`                nonlinear T and V, linearised; inertia cpl.  2
:func:`mass_on_disk`                    translation coupled to rotation (static)     2
:func:`milling_machine`                 machine on mounts on a flexible floor        3
======================================  ===========================================  =====
"""

from __future__ import annotations

import numpy as np

from ._checks import option, positive_vector, scalar
from .builders import chain, freight_cars, torsional_chain
from .errors import ParameterError
from .system import System

__all__ = ["three_dof_chain", "freight_cars_example", "freight_cars_lagrangian",
           "compressor_turbine_generator", "compressor_turbine_generator_lagrangian",
           "rigid_bar", "rigid_bar_lagrangian", "trailer_pendulum", "trailer_pendulum_lagrangian",
           "mass_on_disk", "mass_on_disk_lagrangian", "milling_machine",
           "milling_machine_lagrangian", "BAR_COORDINATES"]

#: Reference points of the rigid bar's translation coordinate (see :func:`rigid_bar`).
BAR_COORDINATES = ("cg", "end", "elastic_center")


def _pos(**kw) -> list[float]:
    return [scalar(k, v, positive=True) for k, v in kw.items()]


def _nonneg(**kw) -> list[float]:
    return [scalar(k, v, nonnegative=True) for k, v in kw.items()]


def _sym():
    """sympy and the time symbol, imported only when a Lagrangian is requested."""
    import sympy as sp

    from . import symbolic

    return sp, symbolic, sp.Symbol("t")


def _symbols(sp, names: str) -> dict:
    return {s.name: s for s in sp.symbols(names, positive=True)}


# --- chains ----------------------------------------------------------------------------------
def three_dof_chain(m: float = 1.0, k: float = 1.0) -> System:
    """The lecture's three-DOF chain, fixed at the left and free at the right.

    ::

        |--k--[m]--k--[m]--k--[m]        x1, x2, x3 ->

    k1 = k2 = k3 = k [N/m], m1 = m2 = m3 = m [kg].  With lambda = m omega^2 / k the frequency
    equation is lambda^3 - 5 lambda^2 + 6 lambda - 1 = 0.

    Examples
    --------
    >>> import vibkit as vk
    >>> print((vk.modes(vk.models.three_dof_chain()).omega ** 2).round(5))
    [0.19806 1.55496 3.24698]
    """
    m, k = _pos(m=m, k=k)
    return chain([m] * 3, [k] * 3, left="fixed", right="free")


def freight_cars_example(m: float = 1.0, k: float = 1.0) -> System:
    """Three freight cars coupled by two springs (free-free, one rigid-body mode).

    ::

        [m]--k--[m]--k--[m]              x1, x2, x3 ->

    Natural frequencies 0, sqrt(k/m), sqrt(3 k/m).

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.modes(vk.models.freight_cars_example(2.0, 8.0)).omega.round(6))
    [0.       2.       3.464102]
    """
    m, k = _pos(m=m, k=k)
    return freight_cars([m] * 3, [k] * 2)


def freight_cars_lagrangian():
    """T = 1/2 m (x1'^2 + x2'^2 + x3'^2), V = 1/2 k [(x2 - x1)^2 + (x3 - x2)^2]."""
    sp, vs, t = _sym()
    p = _symbols(sp, "m k")
    x = [sp.Function(f"x{i}")(t) for i in (1, 2, 3)]
    T = p["m"] * sum(xi.diff(t) ** 2 for xi in x) / 2
    V = p["k"] * ((x[1] - x[0]) ** 2 + (x[2] - x[1]) ** 2) / 2
    return vs.Lagrangian(T, V, sp.S.Zero, tuple(x), (0, 0, 0), p)


# --- compressor, turbine, generator ----------------------------------------------------------
def compressor_turbine_generator(J=(20.0, 15.0, 40.0), kt=(2.0e6, 3.0e6, 4.0e6), *,
                                 left: str = "fixed") -> System:
    """Compressor (J1), turbine (J2) and generator (J3) on one shaft: a torsional chain.

    ::

        ///|--kt1--(J1)--kt2--(J2)--kt3--(J3)       theta1, theta2, theta3
           compressor   turbine    generator

    Coordinates are the rotation angles theta_i [rad] of the three rigid rotors; the shaft
    segments are massless torsional springs kt_i [N m/rad]; external moments M_ti act on the
    rotors (generalised forces, see :func:`compressor_turbine_generator_lagrangian`).  Layout as
    in the lecture's derivation, V = 1/2 kt1 theta1^2 + 1/2 kt2 (theta2 - theta1)^2
    + 1/2 kt3 (theta3 - theta2)^2: shaft kt1 ties the compressor to a fixed support.
    ``left="free"`` drops that support (``kt`` then has the two inner shafts only) and gives the
    free-free rotor with a rigid-body rotation.

    Parameters
    ----------
    J : 3 floats
        Mass moments of inertia [kg m^2] of compressor, turbine, generator.
    kt : 3 floats (2 with ``left="free"``)
        Torsional stiffnesses [N m/rad] from left to right.
    left : {"fixed", "free"}

    Raises
    ------
    ParameterError, NotFiniteError, OptionError

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.models.compressor_turbine_generator()
    >>> print(s.K / 1e6)
    [[ 5. -3.  0.]
     [-3.  7. -4.]
     [ 0. -4.  4.]]
    """
    option("left", left, ("fixed", "free"))
    J = positive_vector("J", J)
    if J.size != 3:
        raise ParameterError(f"J must have 3 entries (compressor, turbine, generator); got {J.size}")
    kt = positive_vector("kt", kt, allow_zero=True)
    need = 3 if left == "fixed" else 2
    if kt.size != need:
        raise ParameterError(f"kt must have {need} entries with left={left!r} (one per shaft "
                             f"segment{', the first to the support' if need == 3 else ''}); got {kt.size}")
    return torsional_chain(J, kt, left=left, right="free")


def compressor_turbine_generator_lagrangian(*, left: str = "fixed"):
    """T = 1/2 sum J_i theta_i'^2, V from the shaft twists, Q_i = M_ti(t) (external moments)."""
    option("left", left, ("fixed", "free"))
    sp, vs, t = _sym()
    p = _symbols(sp, "J1 J2 J3 kt1 kt2 kt3" if left == "fixed" else "J1 J2 J3 kt1 kt2")
    th = [sp.Function(f"theta{i}")(t) for i in (1, 2, 3)]
    T = sum(p[f"J{i + 1}"] * th[i].diff(t) ** 2 for i in range(3)) / 2
    twists = ([th[0]] if left == "fixed" else []) + [th[1] - th[0], th[2] - th[1]]
    V = sum(p[f"kt{i + 1}"] * w ** 2 for i, w in enumerate(twists)) / 2
    Q = tuple(sp.Function(f"M_t{i}")(t) for i in (1, 2, 3))
    return vs.Lagrangian(T, V, sp.S.Zero, tuple(th), Q, p)


# --- rigid bar on two springs ----------------------------------------------------------------
def _bar_offset(coordinates, l1, l2, k1, k2):
    """Signed distance e from G (towards spring 2) of the point whose displacement is used."""
    if coordinates == "cg":
        return 0 * l1
    if coordinates == "end":
        return -l1
    return (k2 * l2 - k1 * l1) / (k1 + k2)


def rigid_bar(m: float = 1000.0, J: float = 810.0, l1: float = 1.0, l2: float = 1.5,
              k1: float = 18.0e3, k2: float = 22.0e3, c1: float = 0.0, c2: float = 0.0, *,
              coordinates: str = "cg") -> System:
    """A rigid bar (mass m, pitch inertia J about G) on two springs: bounce and pitch.

    ::

              y_A                y_G               y_B
               ^      l1          ^       l2        ^
          A ===+==================G=================+=== B     theta (counter-clockwise)
               |                                    |
              k1 c1                               k2 c2
               |                                    |
            ///////                              ///////

    Coordinates (vertical displacement y of a reference point P, rotation theta):

    * ``"cg"``: P = G.  M is diagonal, K couples y and theta through k2 l2 - k1 l1
      (static coupling only).
    * ``"end"``: P = A, the end at spring k1.  M gains the off-diagonal m l1 (inertia
      coupling) and K stays coupled: both kinds at once.
    * ``"elastic_center"``: P at e = (k2 l2 - k1 l1)/(k1 + k2) from G, where a vertical force
      produces pure translation.  K becomes diagonal and only inertia coupling (-m e) remains:
      static coupling has turned into inertia coupling.

    The natural frequencies do not depend on the choice.  The defaults are the classic car
    model (m = 1000 kg, radius of gyration 0.9 m, l1 = 1.0 m, l2 = 1.5 m, front and rear
    springs 18 and 22 kN/m): omega = 5.8593 and 9.4341 rad/s.

    Assumptions: small motions about static equilibrium (gravity and spring preloads cancel),
    vertical springs and dampers acting at the bar's ends, P moving vertically.

    Parameters
    ----------
    m, J : float
        Mass [kg] and moment of inertia about G [kg m^2], > 0.
    l1, l2 : float
        Distances [m] from G to the springs 1 and 2, > 0.
    k1, k2, c1, c2 : float
        Spring stiffnesses [N/m] and damping coefficients [N s/m] at A and B, >= 0.
    coordinates : {"cg", "end", "elastic_center"}

    Raises
    ------
    ParameterError, NotFiniteError, OptionError

    Notes
    -----
    With the reference point at offset e from G, y_G = y - e theta and the spring ends move by
    y - (l1 + e) theta and y + (l2 - e) theta, so::

        M = [[m, -m e], [-m e, J + m e^2]]
        K = [[k1 + k2, k2 (l2 - e) - k1 (l1 + e)], [., k1 (l1 + e)^2 + k2 (l2 - e)^2]]

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.modes(vk.models.rigid_bar()).omega.round(4))
    [5.8593 9.4341]
    >>> c = vk.coupling(vk.models.rigid_bar(coordinates="elastic_center"))
    >>> c.static, c.inertia
    (False, True)
    """
    option("coordinates", coordinates, BAR_COORDINATES)
    m, J, l1, l2 = _pos(m=m, J=J, l1=l1, l2=l2)
    k1, k2, c1, c2 = _nonneg(k1=k1, k2=k2, c1=c1, c2=c2)
    if coordinates == "elastic_center" and k1 + k2 == 0:
        raise ParameterError("coordinates='elastic_center' needs k1 + k2 > 0; got k1 = k2 = 0")
    e = _bar_offset(coordinates, l1, l2, k1, k2)
    a, b = l1 + e, l2 - e           # lever arms of springs 1 and 2 about P

    def pair(s1, s2):
        return np.array([[s1 + s2, s2 * b - s1 * a], [s2 * b - s1 * a, s1 * a**2 + s2 * b**2]])

    M = np.array([[m, -m * e], [-m * e, J + m * e**2]])
    C = pair(c1, c2) if c1 or c2 else None
    return System(M, pair(k1, k2), C, dofs=("y", "theta"))


def rigid_bar_lagrangian(*, coordinates: str = "cg"):
    """Energies of :func:`rigid_bar` with exact rotation kinematics (sin, cos of theta)."""
    option("coordinates", coordinates, BAR_COORDINATES)
    sp, vs, t = _sym()
    p = _symbols(sp, "m J l1 l2 k1 k2 c1 c2")
    y, th = sp.Function("y")(t), sp.Function("theta")(t)
    e = _bar_offset(coordinates, p["l1"], p["l2"], p["k1"], p["k2"])
    # G relative to P along the bar: (-e cos theta, -e sin theta); P moves vertically only
    xG, yG = -e * sp.cos(th), y - e * sp.sin(th)
    T = p["m"] * (xG.diff(t) ** 2 + yG.diff(t) ** 2) / 2 + p["J"] * th.diff(t) ** 2 / 2
    d1 = y - (p["l1"] + e) * sp.sin(th)          # vertical displacement at spring 1
    d2 = y + (p["l2"] - e) * sp.sin(th)          # ... at spring 2
    V = (p["k1"] * d1**2 + p["k2"] * d2**2) / 2
    D = (p["c1"] * d1.diff(t) ** 2 + p["c2"] * d2.diff(t) ** 2) / 2
    return vs.Lagrangian(T, V, D, (y, th), (0, 0), p)


# --- trailer with compound pendulum ----------------------------------------------------------
def trailer_pendulum(M: float = 400.0, m: float = 40.0, l: float = 1.2, k1: float = 4.0e3,
                     k2: float = 4.0e3, c1: float = 0.0, c2: float = 0.0,
                     g: float = 9.81) -> System:
    """A trailer on springs with a compound pendulum hinged on it, linearised about rest.

    ::

               k1                                        k2
        |--/\\/\\/\\--+-----------------------------+--/\\/\\/\\--|
        |          |          trailer, M         |          |
        |---[c1]---+              O  (hinge)     +---[c2]---|
                   +--------------|--------------+
                       (o)        |\\         (o)     x ->
                                  | \\  theta
                                  |  C    centre of mass, l/2 from O
                                  |   \\
                                       *  tip, l from O: horizontal force F(t)

    Coordinates: trailer displacement x [m] and pendulum angle theta [rad] from the vertical.
    The pendulum is a uniform bar hinged at its top end O on the trailer (J_C = m l^2/12).  The
    springs k1, k2 and dampers c1, c2 both act on the trailer (in parallel).  The trailer rolls
    without friction.  Full energies (lowest position of C as datum)::

        T = 1/2 M x'^2 + 1/2 m (x_C'^2 + y_C'^2) + 1/2 (m l^2/12) theta'^2,
        x_C = x + (l/2) sin theta,  y_C = -(l/2) cos theta
        V = 1/2 (k1 + k2) x^2 + m g (l/2)(1 - cos theta),   D = 1/2 (c1 + c2) x'^2

    Linearised::

        M = [[M + m, m l/2], [m l/2, m l^2/3]],  K = diag(k1 + k2, m g l/2),
        C = diag(c1 + c2, 0)

    Raises
    ------
    ParameterError, NotFiniteError
        A mass, inertia or length <= 0, a stiffness or damping < 0, or a non-finite value.

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.models.trailer_pendulum()
    >>> print(s.M.round(3))
    [[440.   24. ]
     [ 24.   19.2]]
    """
    M_, m, l = _pos(M=M, m=m, l=l)
    k1, k2, c1, c2, g = _nonneg(k1=k1, k2=k2, c1=c1, c2=c2, g=g)
    Mm = np.array([[M_ + m, m * l / 2], [m * l / 2, m * l**2 / 3]])
    K = np.diag([k1 + k2, m * g * l / 2])
    C = np.diag([c1 + c2, 0.0]) if c1 or c2 else None
    return System(Mm, K, C, dofs=("x", "theta"))


def trailer_pendulum_lagrangian():
    """Energies of :func:`trailer_pendulum`; Q from a horizontal force F(t) at the pendulum tip
    and a moment M_t(t) on the pendulum: Q_x = F, Q_theta = F l cos(theta) + M_t."""
    sp, vs, t = _sym()
    p = _symbols(sp, "M m l k1 k2 c1 c2 g")
    x, th = sp.Function("x")(t), sp.Function("theta")(t)
    l = p["l"]
    xC, yC = x + l / 2 * sp.sin(th), -l / 2 * sp.cos(th)
    T = (p["M"] * x.diff(t) ** 2 + p["m"] * (xC.diff(t) ** 2 + yC.diff(t) ** 2)
         + p["m"] * l**2 / 12 * th.diff(t) ** 2) / 2
    V = (p["k1"] + p["k2"]) * x**2 / 2 + p["m"] * p["g"] * l / 2 * (1 - sp.cos(th))
    D = (p["c1"] + p["c2"]) * x.diff(t) ** 2 / 2
    F, Mt = sp.Function("F")(t), sp.Function("M_t")(t)
    Q = vs.generalized_forces([((F, 0), (x + l * sp.sin(th), -l * sp.cos(th))), (Mt, th)], [x, th])
    return vs.Lagrangian(T, V, D, (x, th), tuple(Q), p)


# --- translating mass on an oscillating disk -------------------------------------------------
def mass_on_disk(m: float = 5.0, J: float = 0.1, r: float = 0.2, k1: float = 2.0e3,
                 k2: float = 3.0e3, kt: float = 100.0, c1: float = 0.0,
                 c2: float = 0.0) -> System:
    """A translating mass attached by a spring to the rim of an oscillating disk.

    ::

               k1                    k2
        |--/\\/\\/\\--+-----+--/\\/\\/\\/\\--*   attached at the top of the rim: moves r sin(theta)
        |          |  m  |          .-*-.
        |---[c1]---+-----+        /       \\     disk: radius r, inertia J about the fixed
        |            x ->        |    O    |    centre O, rotation theta clockwise (the top
                                  \\       /     of the rim moves in +x); torsional spring kt
                                    '-.-'       on the axle; damper c2 parallel to k2

    Coordinates: x [m] of the mass (frictionless guide) and theta [rad] of the disk.  The
    springs are unstretched at x = theta = 0; spring k2 is long compared with r, so only the
    horizontal motion r sin(theta) of its attachment point stretches it.  Energies::

        T = 1/2 m x'^2 + 1/2 J theta'^2
        V = 1/2 k1 x^2 + 1/2 k2 (x - r sin theta)^2 + 1/2 kt theta^2
        D = 1/2 c1 x'^2 + 1/2 c2 (x' - r cos(theta) theta')^2

    Linearised: M = diag(m, J), K = [[k1 + k2, -k2 r], [-k2 r, k2 r^2 + kt]] (static coupling).

    Raises
    ------
    ParameterError, NotFiniteError
        A mass, inertia or length <= 0, a stiffness or damping < 0, or a non-finite value.

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.models.mass_on_disk().K)
    [[5000. -600.]
     [-600.  220.]]
    """
    m, J, r = _pos(m=m, J=J, r=r)
    k1, k2, kt, c1, c2 = _nonneg(k1=k1, k2=k2, kt=kt, c1=c1, c2=c2)
    K = np.array([[k1 + k2, -k2 * r], [-k2 * r, k2 * r**2 + kt]])
    C = np.array([[c1 + c2, -c2 * r], [-c2 * r, c2 * r**2]]) if c1 or c2 else None
    return System(np.diag([m, J]), K, C, dofs=("x", "theta"))


def mass_on_disk_lagrangian():
    """Energies of :func:`mass_on_disk`; Q from a force F(t) on the mass: Q = (F, 0)."""
    sp, vs, t = _sym()
    p = _symbols(sp, "m J r k1 k2 kt c1 c2")
    x, th = sp.Function("x")(t), sp.Function("theta")(t)
    rim = p["r"] * sp.sin(th)
    T = (p["m"] * x.diff(t) ** 2 + p["J"] * th.diff(t) ** 2) / 2
    V = (p["k1"] * x**2 + p["k2"] * (x - rim) ** 2 + p["kt"] * th**2) / 2
    D = (p["c1"] * x.diff(t) ** 2 + p["c2"] * (x - rim).diff(t) ** 2) / 2
    return vs.Lagrangian(T, V, D, (x, th), (sp.Function("F")(t), 0), p)


# --- milling machine on a flexible floor -----------------------------------------------------
def milling_machine(m: float = 1500.0, J: float = 600.0, a: float = 0.6, b: float = 0.9,
                    k1: float = 3.0e6, k2: float = 3.0e6, m_f: float = 4000.0,
                    k_f: float = 8.0e7, c1: float = 0.0, c2: float = 0.0,
                    c_f: float = 0.0) -> System:
    """A milling machine on two resilient mounts standing on a flexible floor (3 DOF).

    ::

                    +--------------------------+
                    |      milling machine     |   rigid body: mass m, pitch inertia J
                    |          G               |   about its centre of mass G;
                    +----+-----|---------+-----+   theta > 0 lifts the front (right) end
                         |<-a->|<---b--->|         a: rear mount, b: front mount, from G
                       k1 c1           k2 c2       resilient mounts
                    =====+===============+=====    floor patch, effective mass m_f, y_f
                         |     k_f  c_f  |         floor stiffness/damping to the building
                       /////           /////

    Coordinates: y [m] (vertical displacement of G), theta [rad] (pitch, positive when the
    front end rises) and y_f [m] (floor patch).  Assumptions: plane (vertical/pitch) motion
    only; the machine is rigid; the floor patch under both mounts moves as one lumped mass
    m_f (its first bay mode) on stiffness k_f; vertical mounts; small motions about static
    equilibrium, so gravity and preloads cancel and the height of G above the mounts plays no
    role.  Mount deflections: y - a sin(theta) - y_f and y + b sin(theta) - y_f.

    Linearised, with s = k2 b - k1 a::

        M = diag(m, J, m_f)
        K = [[k1 + k2, s, -(k1 + k2)], [s, k1 a^2 + k2 b^2, -s], [-(k1 + k2), -s, k1 + k2 + k_f]]

    and C likewise from c1, c2, c_f.

    Raises
    ------
    ParameterError, NotFiniteError
        A mass, inertia or length <= 0, a stiffness or damping < 0, or a non-finite value.

    Examples
    --------
    >>> import vibkit as vk
    >>> print(vk.modes(vk.models.milling_machine()).f_hz.round(2))
    [ 9.23 12.45 23.54]
    """
    m, J, a, b, m_f = _pos(m=m, J=J, a=a, b=b, m_f=m_f)
    k1, k2, k_f, c1, c2, c_f = _nonneg(k1=k1, k2=k2, k_f=k_f, c1=c1, c2=c2, c_f=c_f)

    def mat(s1, s2, sf):
        s = s2 * b - s1 * a
        return np.array([[s1 + s2, s, -(s1 + s2)], [s, s1 * a**2 + s2 * b**2, -s],
                         [-(s1 + s2), -s, s1 + s2 + sf]])

    C = mat(c1, c2, c_f) if c1 or c2 or c_f else None
    return System(np.diag([m, J, m_f]), mat(k1, k2, k_f), C, dofs=("y", "theta", "y_f"))


def milling_machine_lagrangian():
    """Energies of :func:`milling_machine` (exact sin/cos of the pitch angle at the mounts)."""
    sp, vs, t = _sym()
    p = _symbols(sp, "m J a b k1 k2 m_f k_f c1 c2 c_f")
    y, th, yf = sp.Function("y")(t), sp.Function("theta")(t), sp.Function("y_f")(t)
    d1 = y - p["a"] * sp.sin(th) - yf
    d2 = y + p["b"] * sp.sin(th) - yf
    T = (p["m"] * y.diff(t) ** 2 + p["J"] * th.diff(t) ** 2 + p["m_f"] * yf.diff(t) ** 2) / 2
    V = (p["k1"] * d1**2 + p["k2"] * d2**2 + p["k_f"] * yf**2) / 2
    D = (p["c1"] * d1.diff(t) ** 2 + p["c2"] * d2.diff(t) ** 2 + p["c_f"] * yf.diff(t) ** 2) / 2
    return vs.Lagrangian(T, V, D, (y, th, yf), (0, 0, 0), p)
