"""Phase and Nyquist geometry of frequency response functions (Bode and Nyquist plots).

:func:`frf_phase` is the phase of H(omega) in degrees, continuous along the frequency axis;
:func:`modal_circles` gives, for each elastic mode of a damped system, the circle that the
Nyquist curve of a receptance H_ij follows near that resonance (the modal circle): with
mass-normalised modes X_r and modal damping c_r = X_rᵀ C X_r,

    H_ij(omega) ~ R_ij + X_ir X_jr / (omega_r² - omega² + i omega c_r)     near omega_r

(R_ij: the other modes, nearly constant across the half-power band).  The mobility term
``i omega X_ir X_jr / (...)`` traces an exact circle of diameter ``|X_ir X_jr| / c_r``; the
receptance is that divided by ``i omega``, a circle of diameter ``|X_ir X_jr| / (c_r omega_r)``
to a relative O(zeta_r) across the band, through R_ij and, diametrically opposite, through
``R_ij - i X_ir X_jr / (c_r omega_r)`` at omega = omega_r.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import entry, finite_array
from .errors import ParameterError, ShapeError

__all__ = ["frf_phase", "ModalCircle", "modal_circles"]


def frf_phase(H, *, deg: bool = True) -> np.ndarray:
    """Phase of a frequency response, unwrapped along its last (frequency) axis.

    Parameters
    ----------
    H : array_like, complex, shape (nw,) or (..., nw)
        Samples in increasing frequency (e.g. ``vk.frf(system, w)[i, j]``).
    deg : bool
        Degrees (default) or radians.

    Returns
    -------
    ndarray of float, the shape of H
        angle(H) plus the multiple of 360° that makes it continuous from sample to sample
        (steps of less than 180° between samples; sample finely enough across each
        resonance).  The first sample is in (-180°, 180°]; a negative real value counts as
        -180° (the lightly damped limit of a phase lag), so an undamped H shows 0° / -180°.

    Raises
    ------
    ShapeError, NotFiniteError
        Empty, NaN or infinite H.
    ParameterError
        A sample exactly 0 (no phase).

    Examples
    --------
    >>> import numpy as np, vibkit as vk
    >>> w = np.linspace(0.0, 3.0, 7)
    >>> H = vk.frf(vk.chain([1.0], [1.0], dampers=[0.2]), w)[0, 0]
    >>> print(vk.frf_phase(H).round(1))
    [   0.    -7.6  -90.  -166.5 -172.4 -174.6 -175.7]
    """
    if not isinstance(deg, (bool, np.bool_)):
        raise ParameterError(f"deg must be True or False; got {deg!r}")
    Hc = finite_array("H", H, dtype=complex)
    if Hc.ndim == 0 or Hc.shape[-1] == 0:
        raise ShapeError(f"H must have a non-empty frequency axis (the last); got shape {Hc.shape}")
    if np.any(Hc == 0):
        raise ParameterError(f"H must be non-zero to have a phase; got {entry('H', Hc, Hc == 0)}")
    # -0.0 imaginary part: a negative real H (undamped, above resonance) is at -pi, not +pi
    phase = np.arctan2(np.where(Hc.imag == 0, -0.0, Hc.imag), Hc.real)
    phase = np.unwrap(phase, axis=-1)
    return np.degrees(phase) if deg else phase


@dataclass(frozen=True)
class ModalCircle:
    """The circle a receptance H_ij follows near the resonance of mode ``mode`` (a Python index
    like ``modes.shapes[:, mode]``).

    Attributes
    ----------
    mode : int
    omega : float
        Natural frequency omega_r [rad/s].
    zeta : float
        Modal damping ratio c_r / (2 omega_r).
    diameter : float
        |X_ir X_jr| / (c_r omega_r) [m/N].
    center : complex
        R_ij - i X_ir X_jr / (2 c_r omega_r), R_ij = H_ij(omega_r) minus the mode's own term
        (the other modes).
    resonance : complex
        H_ij(omega_r), the point opposite R_ij.
    """

    mode: int
    omega: float
    zeta: float
    diameter: float
    center: complex
    resonance: complex

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def half_power(self) -> tuple[float, float]:
        """omega_r (1 -+ zeta_r): the band over which the curve covers the half of the circle
        around the resonance point (the phase of the mode's term turns from -45° to -135°)."""
        return (self.omega * (1.0 - self.zeta), self.omega * (1.0 + self.zeta))


def modal_circles(system, i, j) -> list[ModalCircle]:
    """Modal circles of the receptance H_ij of a damped :class:`~vibkit.System`, one per
    elastic mode with modal damping c_r > 0 (see the module docstring).

    Parameters
    ----------
    system : vibkit.System
        With damping; X_rᵀ C X_r is used per mode (the off-diagonal modal damping of a
        non-proportional C is left out: the approximation is good where the modes are light
        damped and well separated).
    i, j : int or str
        Response and force DOFs (index or name).

    Returns
    -------
    list of ModalCircle
        In the order of the modes.

    Raises
    ------
    ParameterError
        An undamped system (every circle would be infinite), a bad DOF.

    Examples
    --------
    >>> import vibkit as vk
    >>> s = vk.chain([1.0], [4.0], dampers=[0.04])
    >>> (c,) = vk.modal_circles(s, 0, 0)
    >>> print(c.omega, c.zeta, round(c.diameter, 6), round(c.center.imag, 6))
    2.0 0.01 12.5 -6.25
    """
    from .modal import _check_system, modes
    from .steady_state import frf

    system = _check_system(system)
    ii, jj = system.index(i), system.index(j)
    if not system.is_damped:
        raise ParameterError("system must be damped for modal circles (C = 0: an undamped receptance "
                             "is real and its circles have infinite diameter)")
    m = modes(system)
    X = m.shapes
    out = []
    for r in range(m.n):
        c = float(X[:, r] @ system.C @ X[:, r])
        w = float(m.omega[r])
        if m.rigid[r] or not c > 0:
            continue
        A = float(X[ii, r] * X[jj, r])
        H = complex(frf(system, w)[ii, jj])
        own = A / (1j * w * c)
        rest = H - own
        out.append(ModalCircle(mode=r, omega=w, zeta=c / (2 * w), diameter=abs(A) / (c * w),
                               center=rest + 0.5 * own, resonance=H))
    return out
