"""vibkit: vibration of multi-degree-of-freedom systems, for teaching.

Classic MDOF matrices (``vk.System``, ``vk.chain``, ``vk.modes``, responses) and the
transfer matrix method for multibody systems (``vibkit.mstmm``).  ``import vibkit`` is cheap
and has no side effects: scipy, sympy, matplotlib and ipywidgets load only when used.

>>> import vibkit as vk
>>> m = vk.modes(vk.freight_cars([1.0, 1.0, 1.0], [1.0, 1.0]))
>>> print(m.omega.round(6), m.rigid)
[0.       1.       1.732051] [ True False False]
"""

from __future__ import annotations

import importlib

from .builders import chain, freight_cars, torsional_chain
from .errors import VibkitError
from .modal import (Expansion, Modes, Orthogonality, dynamical_matrix, expand, flexibility_matrix, modes,
                    orthogonality, truncated_expansion)
from .system import Coupling, System, coupling

__version__ = "0.1.0"

# name -> module (relative) for attributes loaded on first use
_LAZY = {
    # response.py
    "Response": "response",
    "free_response": "response",
    "forced_response": "response",
    "ModalConstants": "response",
    "modal_constants": "response",
    # steady_state.py
    "harmonic_response": "steady_state",
    "frf": "steady_state",
    "periodic_response": "steady_state",
    # damping.py
    "rayleigh": "damping",
    "modal_damping": "damping",
    "is_proportional": "damping",
    "complex_modes": "damping",
    "ComplexModes": "damping",
    "damping_ratios": "damping",
    "DampingRatios": "damping",
    "rayleigh_coefficients": "damping",
    "RayleighCoefficients": "damping",
    "proportionality_residual": "damping",
    # _format.py: a rounding-limited number as digits above its noise or as a bound
    "format_bound": "_format",
    # sdof.py: magnification factor and phase lag of the single-DOF oscillator
    "magnification": "sdof",
    "phase_lag": "sdof",
    "resonance_peak": "sdof",
    # modal_assurance.py: modal assurance criterion
    "mac": "modal_assurance",
    # frf_geometry.py: FRF phase (Bode) and modal circles (Nyquist)
    "frf_phase": "frf_geometry",
    "modal_circles": "frf_geometry",
    "ModalCircle": "frf_geometry",
    # convergence.py: lumped string and beam models against the continuous ones
    "string_convergence": "convergence",
    "beam_convergence": "convergence",
    "Convergence": "convergence",
    # definiteness.py: free motion stable, rigid or divergent from the definiteness of K
    "stability": "definiteness",
    "Stability": "definiteness",
}
_SUBMODULES = ("models", "symbolic", "mstmm", "fem", "plotting", "widgets", "exercises", "drawing", "animation",
               "errors", "response", "steady_state", "damping", "builders", "modal", "system", "sdof", "modal_assurance",
               "frf_geometry", "plotting_frf", "convergence", "definiteness")

__all__ = ["System", "Coupling", "coupling", "chain", "torsional_chain", "freight_cars",
           "modes", "Modes", "Orthogonality", "orthogonality", "expand", "dynamical_matrix",
           "flexibility_matrix", "truncated_expansion", "Expansion", "VibkitError", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'vibkit' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__) | set(_SUBMODULES))
