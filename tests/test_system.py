"""System validation, immutability, energies and coupling.

References: hand-computed quadratic forms; the coupling definitions of Patel's MDOF lecture notes.
"""

import numpy as np
import pytest

import vibkit as vk
from vibkit.errors import (DefinitenessError, NotFiniteError, ParameterError, ShapeError,
                           SymmetryError, VibkitError)


def test_errors_are_value_errors():
    assert issubclass(VibkitError, ValueError)
    assert issubclass(SymmetryError, VibkitError)


def test_defaults_and_copy():
    M = np.diag([2.0, 1.0])
    K = np.array([[3.0, -1.0], [-1.0, 1.0]])
    s = vk.System(M, K)
    M[0, 0] = 99.0  # the System holds its own copy
    assert s.M[0, 0] == 2.0
    assert s.dofs == ("x1", "x2") and s.n == 2
    assert not s.is_damped and np.all(s.C == 0)


def test_immutable():
    s = vk.System(np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="read-only"):
        s.M[0, 0] = 5.0
    with pytest.raises(AttributeError):
        s.M = np.eye(2)


def test_energies_match_hand_values():
    # T = 1/2 v^T M v: 0.5 * (2*1^2 + 1*2^2) = 3; V = 1/2 x^T K x with x = [1, 2]:
    # 0.5 * (3 - 2 - 2 + 4) = 1.5 (exact arithmetic)
    s = vk.System(np.diag([2.0, 1.0]), [[3.0, -1.0], [-1.0, 1.0]], C=[[1.0, 0], [0, 0]])
    assert s.kinetic_energy([1.0, 2.0]) == pytest.approx(3.0, rel=1e-15)
    assert s.potential_energy([1.0, 2.0]) == pytest.approx(1.5, rel=1e-15)
    assert s.dissipation([2.0, 5.0]) == pytest.approx(2.0, rel=1e-15)
    # one value per column for (n, nt) input
    X = np.array([[1.0, 0.0], [2.0, 1.0]])
    np.testing.assert_allclose(s.potential_energy(X), [1.5, 0.5], rtol=1e-15)


@pytest.mark.parametrize(
    "M, K, C, err, match",
    [
        ([[1.0, 0], [0, 1]], [[1.0, 0, 0]] * 3, None, ShapeError, r"K must have shape \(2, 2\)"),
        ([[1.0, 2.0]], [[1.0]], None, ShapeError, "M must be a square"),
        (np.eye(2), [[2.0, -1.0], [0.0, 1.0]], None, SymmetryError,
         r"K must be symmetric; K\[0, 1\]=-1.0 but K\[1, 0\]=0.0"),
        (np.eye(2), [[1.0, np.nan], [np.nan, 1.0]], None, NotFiniteError, "K must be finite"),
        (np.diag([1.0, -2.0]), np.eye(2), None, DefinitenessError,
         r"M must be positive definite.*M\[1, 1\]=-2.0"),
        (np.diag([1.0, 0.0]), np.eye(2), None, DefinitenessError, "M must be positive definite"),
        (np.eye(2), [[1.0, 2.0], [2.0, 1.0]], None, DefinitenessError,
         "K must be positive semidefinite; its smallest eigenvalue is -1"),
        (np.eye(2), np.eye(2), [[0.0, 0], [0, -1.0]], DefinitenessError, "C must be positive semidefinite"),
        (np.eye(2), np.eye(2), np.eye(3), ShapeError, r"C must have shape \(2, 2\)"),
        ("abc", np.eye(2), None, ShapeError, "M must be an array of numbers"),
    ],
)
def test_bad_matrices(M, K, C, err, match):
    with pytest.raises(err, match=match):
        vk.System(M, K, C)


def test_symmetry_is_relative():
    # asymmetry at rounding level of large entries is accepted (relative tolerance 1e-9) ...
    K = np.array([[2e9, -1e9], [-1e9 * (1 + 1e-13), 1e9]])
    s = vk.System(np.eye(2), K)
    assert s.K[0, 1] == s.K[1, 0]
    # ... but a 1e-6 relative asymmetry is not
    K[1, 0] = -1e9 * (1 + 1e-6)
    with pytest.raises(SymmetryError):
        vk.System(np.eye(2), K)


def test_dofs():
    s = vk.System(np.eye(2), np.eye(2), dofs=["y", "theta"])
    assert s.dofs == ("y", "theta") and s.index("theta") == 1 and s.index(-1) == 1
    with pytest.raises(ParameterError, match="dofs must have 2 names"):
        vk.System(np.eye(2), np.eye(2), dofs=["y"])
    with pytest.raises(ParameterError, match="distinct"):
        vk.System(np.eye(2), np.eye(2), dofs=["y", "y"])
    with pytest.raises(ParameterError, match="the string"):
        vk.System(np.eye(2), np.eye(2), dofs="yz")
    with pytest.raises(ParameterError, match="one of"):
        s.index("z")


def test_energy_shape_error():
    s = vk.System(np.eye(2), np.eye(2))
    with pytest.raises(ShapeError, match=r"x must have shape \(2,\) or \(2, nt\); got shape \(3,\)"):
        s.potential_energy([1.0, 2.0, 3.0])


def test_coupling_classification():
    # chain: static coupling only (diagonal M, tridiagonal K)
    c = vk.coupling(vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[0.5, 0.0]))
    assert (c.static, c.inertia, c.damping, c.dynamic) == (True, False, False, False)
    # inertia-coupled, statically uncoupled
    c = vk.coupling(vk.System([[2.0, 0.5], [0.5, 1.0]], np.diag([1.0, 3.0])))
    assert (c.static, c.inertia, c.dynamic) == (False, True, True)
    assert "inertia" in str(c)
    # damper between the masses couples the velocities
    c = vk.coupling(vk.chain([1.0, 1.0], [1.0, 1.0], dampers=[0.0, 0.5]))
    assert c.damping and c.dynamic
    assert str(vk.coupling(vk.System(np.eye(2), np.eye(2)))) == "uncoupled"
    with pytest.raises(ParameterError, match="vibkit System"):
        vk.coupling(np.eye(2))


def test_repr_readable():
    text = repr(vk.chain([1.0, 2.0], [3.0, 4.0]))
    assert "System(n=2" in text and "K =" in text
