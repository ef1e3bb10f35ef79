"""Chain builders: spring layout (one per gap plus one per fixed end), validation.

Reference: the lecture's stiffness matrix of a fixed-fixed chain,
K_ii = k_i + k_{i+1}, K_{i,i+1} = -k_{i+1} (Patel's MDOF lecture notes, Newton's second law derivation).
"""

import numpy as np
import pytest

import vibkit as vk
from vibkit.errors import OptionError, ParameterError


def test_fixed_fixed_layout():
    s = vk.chain([1.0, 2.0, 3.0], [1.0, 2.0, 3.0, 4.0], dampers=[0.1, 0.2, 0.3, 0.4],
                 left="fixed", right="fixed")
    K = np.array([[3.0, -2.0, 0.0], [-2.0, 5.0, -3.0], [0.0, -3.0, 7.0]])
    np.testing.assert_array_equal(s.K, K)
    np.testing.assert_allclose(s.C, K / 10, rtol=1e-15)
    np.testing.assert_array_equal(s.M, np.diag([1.0, 2.0, 3.0]))


@pytest.mark.parametrize(
    "left, right, springs, K",
    [
        ("fixed", "free", [1.0, 2.0], [[3.0, -2.0], [-2.0, 2.0]]),
        ("free", "fixed", [1.0, 2.0], [[1.0, -1.0], [-1.0, 3.0]]),
        ("free", "free", [5.0], [[5.0, -5.0], [-5.0, 5.0]]),
    ],
)
def test_end_conditions(left, right, springs, K):
    np.testing.assert_array_equal(vk.chain([1.0, 1.0], springs, left=left, right=right).K, K)


def test_torsional_and_freight():
    t = vk.torsional_chain([1.0, 2.0, 3.0], [4.0, 5.0])
    assert t.dofs == ("theta1", "theta2", "theta3")
    np.testing.assert_array_equal(t.K, [[4, -4, 0], [-4, 9, -5], [0, -5, 5]])
    f = vk.freight_cars([1.0, 1.0, 1.0], [1.0, 1.0])
    np.testing.assert_array_equal(f.K, vk.chain([1.0] * 3, [1.0, 1.0], left="free", right="free").K)


def test_single_mass():
    np.testing.assert_array_equal(vk.chain([2.0], [3.0]).K, [[3.0]])
    np.testing.assert_array_equal(vk.freight_cars([2.0], []).K, [[0.0]])


@pytest.mark.parametrize(
    "kwargs, err, match",
    [
        (dict(masses=[1.0, 2.0], springs=[1.0]), ParameterError,
         r"springs must have 2 entries for 2 masses with left='fixed', right='free'.*got 1"),
        (dict(masses=[1.0, 2.0], springs=[1.0, 1.0], dampers=[1.0]), ParameterError,
         "dampers must have 2 entries"),
        (dict(masses=[1.0, -2.0], springs=[1.0, 1.0]), ParameterError,
         r"every entry of masses must be > 0; masses\[1\]=-2.0"),
        (dict(masses=[1.0, 0.0], springs=[1.0, 1.0]), ParameterError, "masses must be > 0"),
        (dict(masses=[1.0, 1.0], springs=[1.0, -1.0]), ParameterError,
         r"every entry of springs must be >= 0; springs\[1\]=-1.0"),
        (dict(masses=[1.0, 1.0], springs=[1.0, 1.0], left="clamped"), OptionError,
         "left must be one of 'fixed', 'free'; got 'clamped'"),
    ],
)
def test_bad_chain_input(kwargs, err, match):
    with pytest.raises(err, match=match):
        vk.chain(**kwargs)


def test_bad_torsional_names_argument():
    with pytest.raises(ParameterError, match="stiffnesses must have 1 entries"):
        vk.torsional_chain([1.0, 2.0], [1.0, 2.0])
    with pytest.raises(ParameterError, match="inertias must be > 0"):
        vk.torsional_chain([1.0, -2.0], [1.0])


def test_text_and_booleans_are_not_numbers():
    # numpy would silently convert "1" to 1.0; vibkit refuses (no silent repair of input)
    from vibkit.errors import ShapeError

    with pytest.raises(ShapeError, match=r"masses must be an array of numbers \(not text, booleans or None\)"):
        vk.chain(["1", 1.0, 1.0], [1.0, 1.0, 1.0])
    with pytest.raises(ShapeError, match="springs must be an array of numbers"):
        vk.chain([1.0, 1.0], [True, True])
    with pytest.raises(ShapeError, match="K must be an array of numbers"):
        vk.System(np.eye(2), [["1", "0"], ["0", "1"]])
