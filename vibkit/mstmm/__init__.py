"""Transfer matrix method for multibody systems (MSTMM), after Rui Xiaoting et al.

``from vibkit import mstmm as tm``.  State vectors, sign conventions and boundaries are
documented once in :mod:`vibkit.mstmm.elements`.  Names load lazily on first use.
"""

from __future__ import annotations

import importlib

# public name -> submodule that defines it
_LAZY = {
    # elements.py: body and connection elements
    "LumpedMass": "elements", "RigidBody": "elements", "Beam": "elements", "Rod": "elements",
    "Shaft": "elements", "Disk": "elements", "Spring": "elements",
    "RotationalSpring": "elements", "GroundSpring": "elements", "Support": "elements",
    # chain.py
    "Chain": "chain",
    # loads.py
    "PointLoad": "loads", "UniformLoad": "loads", "self_weight": "loads",
    # harmonic.py: static and steady-state response with extended transfer matrices
    "static_response": "harmonic", "steady_state": "harmonic", "periodic_steady_state": "harmonic",
    "StateResponse": "harmonic", "Reaction": "harmonic",
    # count.py: Wittrick-Williams frequency count
    "count_below": "count",
    # frequency_equation.py: characteristic functions (naive determinant for teaching, robust)
    "naive_determinant": "frequency_equation", "scan_sign_changes": "frequency_equation",
    "characteristic": "frequency_equation", "SignChanges": "frequency_equation",
    # eigen.py / augmented.py
    "modes": "eigen", "ChainModes": "eigen",
    "AugmentedEigenvector": "augmented", "AugmentedOrthogonality": "augmented",
    # sampling.py: deflection lines for plots
    "deflection_line": "sampling", "DeflectionLine": "sampling",
    # transient.py
    "transient_response": "transient", "TransientResponse": "transient",
    # body_stiffness.py: per-body symmetric parts and end terms of <K V^k, V^p>
    "stiffness_terms": "body_stiffness", "StiffnessTerms": "body_stiffness",
    # damping_operator.py / modal_harmonic.py: C_kp of the damping operator, modal steady state
    "damping_matrix": "damping_operator", "modal_steady_state": "modal_harmonic",
    "ModalSteadyState": "modal_harmonic",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vibkit.mstmm' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
