"""The public API (README.md, CONTRIBUTING.md) exists under its documented names, and imports stay light."""

import subprocess
import sys

import vibkit as vk
from vibkit import mstmm as tm

CLASSIC = ["System", "chain", "torsional_chain", "freight_cars", "modes", "Modes", "orthogonality",
           "expand", "free_response", "forced_response", "harmonic_response", "frf",
           "periodic_response", "rayleigh", "modal_damping", "coupling", "is_proportional",
           "complex_modes", "dynamical_matrix", "modal_constants", "VibkitError"]
MSTMM = ["Chain", "Spring", "RotationalSpring", "GroundSpring", "LumpedMass", "RigidBody", "Beam",
         "Rod", "Shaft", "Disk", "Support", "PointLoad", "UniformLoad", "modes", "count_below",
         "static_response", "steady_state", "periodic_steady_state", "transient_response",
         "naive_determinant", "scan_sign_changes", "characteristic", "AugmentedEigenvector"]


def test_classic_names():
    for name in CLASSIC:
        assert callable(getattr(vk, name)), name
    for name in vk.__all__:
        getattr(vk, name)


def test_mstmm_names_are_functions_and_classes():
    import vibkit.mstmm.eigen  # noqa: F401  (importing submodules must not shadow names)

    for name in MSTMM:
        obj = getattr(tm, name)
        assert callable(obj) and not isinstance(obj, type(tm)), name
    for name in tm.__all__:
        getattr(tm, name)


def test_symbolic_names():
    from vibkit import symbolic as vs

    for name in ("lagrange", "characteristic_polynomial", "eigenvalues", "exact_modes",
                 "chain_matrices", "to_system", "equations_of_motion"):
        assert callable(getattr(vs, name)), name


def test_import_is_light_and_silent():
    code = ("import sys, vibkit; heavy = [m for m in ('scipy', 'sympy', 'matplotlib', 'ipywidgets') "
            "if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]" and out.stderr == ""
