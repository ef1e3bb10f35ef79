"""Single-DOF magnification factor and phase lag (vibkit.sdof) against a second method
(vk.harmonic_response of a one-mass System), high-precision arithmetic and the closed-form peak."""

import re

import matplotlib.pyplot as plt
import mpmath
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import vibkit as vk
from vibkit.errors import NotFiniteError, ParameterError, ShapeError
from vibkit.plotting_frf import plot_magnification

EPS = np.finfo(float).eps
R = np.concatenate([np.linspace(0.0, 3.0, 61), [0.999, 1.001, 1e-8, 50.0, 1e3]])
ZETAS = [0.0, 0.01, 0.1, 0.3, 1 / np.sqrt(2), 1.0, 2.5]


@pytest.mark.parametrize("m, k", [(1.0, 1.0), (2.5, 4e3), (1e-6, 1e6), (3e4, 2e-3)])
@pytest.mark.parametrize("zeta", ZETAS)
def test_same_as_harmonic_response_of_one_mass(m, k, zeta):
    """Reference: X = (k - Omega² m + i Omega c)⁻¹ F from vk.harmonic_response, X_st = F / k.
    Tolerance: both sides are rounding of the denominator D = |1 - r² + 2i zeta r|; forming r
    from Omega and omega_n (a few eps each) moves 1 - r² by ~4 eps r² absolutely, so the
    relative difference is bounded by ~8 eps (1 + r²) / D; measured at most 6.2 eps (1 + r²) / D
    (OPENBLAS_NUM_THREADS=1 and default alike), so 100 eps (1 + r²) / D leaves 16x."""
    wn = np.sqrt(k / m)
    c = 2 * zeta * np.sqrt(k * m)
    r = R[R != 1.0] if zeta == 0 else R
    s = vk.chain([m], [k], dampers=[c])
    F = 3.0
    X = vk.harmonic_response(s, [F], r * wn)[0]
    ratio = np.abs(X) / (F / k)
    mag = vk.magnification(r, zeta)
    D = 1 / mag
    tol = 100 * EPS * (1 + r**2) / D
    assert np.all(np.abs(ratio / mag - 1) <= tol)
    # the phase lag is minus the phase (lead) of X; absolute tolerance: the same bound in radians
    lag = vk.phase_lag(r, zeta)
    assert np.all(np.abs(np.mod(-np.angle(X) - lag + np.pi, 2 * np.pi) - np.pi) <= tol + 4 * EPS)


def test_high_precision_values():
    """Reference: the formulas evaluated with mpmath at 50 digits; tolerance 4 eps relative
    (one hypot, one division, (1-r)(1+r) has no cancellation) and 4 eps absolute on the angle."""
    mpmath.mp.dps = 50
    for r, z in [(0.5, 0.05), (0.9999999, 1e-6), (1.0000001, 1e-3), (1.0, 1e-9), (7.0, 0.2),
                 (1e-5, 3.0), (1e150, 0.1)]:
        rm, zm = mpmath.mpf(r), mpmath.mpf(z)
        ref = 1 / mpmath.sqrt((1 - rm**2) ** 2 + (2 * zm * rm) ** 2)
        assert abs(vk.magnification(r, z) / float(ref) - 1) <= 4 * EPS
        assert abs(vk.phase_lag(r, z) - float(mpmath.atan2(2 * zm * rm, 1 - rm**2))) <= 4 * EPS
    mpmath.mp.dps = 15


@pytest.mark.parametrize("zeta", [1e-4, 0.01, 0.05, 0.2, 0.5, 0.7])
def test_peak_location_and_height(zeta):
    """Reference: a bounded numerical maximisation of the magnification (xatol 1e-10).
    At the maximum the curve is flat: a location error dr changes the height by ~h'' dr²/2,
    so the heights agree to 1e-12 relative and the locations to sqrt(eps)-level, 1e-6."""
    r_p, h = vk.resonance_peak(zeta)
    best = minimize_scalar(lambda x: -vk.magnification(x, zeta), bounds=(0.0, 1.5), method="bounded",
                           options={"xatol": 1e-10})
    assert abs(best.x - r_p) <= 1e-6
    assert abs(-best.fun / h - 1) <= 1e-12
    assert h == pytest.approx(vk.magnification(r_p, zeta), rel=4 * EPS)


def test_peak_without_resonance_and_vectorised():
    """zeta >= 1/sqrt(2): monotone decreasing from 1 at r = 0 (reference: the derivative of
    (1 - r²)² + 4 zeta² r² is 4 r (r² - 1 + 2 zeta²) >= 0)."""
    r_p, h = vk.resonance_peak([0.1, 1 / np.sqrt(2), 2.0])
    assert r_p.shape == (3,) and r_p[1] == 0.0 and r_p[2] == 0.0
    assert h[1] == 1.0 and h[2] == 1.0
    r = np.linspace(0, 5, 501)
    assert np.all(np.diff(vk.magnification(r, 0.71)) < 0)


def test_broadcasting_and_landmarks():
    """Closed-form landmarks: r = 0 gives 1 and 0 lag; r = 1 gives 1 / (2 zeta) and pi/2;
    zeta = 0, r > 1 gives 1 / (r² - 1) and exactly pi; large r tends to 1 / r²."""
    z = np.array([0.05, 0.2, 1.0])[:, None]
    r = np.array([0.0, 1.0])
    mag = vk.magnification(r, z)
    assert mag.shape == (3, 2)
    assert np.all(mag[:, 0] == 1.0)
    np.testing.assert_allclose(mag[:, 1], 1 / (2 * z[:, 0]), rtol=4 * EPS)
    assert np.all(vk.phase_lag(r, z)[:, 1] == np.pi / 2) and np.all(vk.phase_lag(r, z)[:, 0] == 0)
    assert vk.phase_lag(2.0, 0.0) == np.pi and vk.phase_lag(0.5, 0.0) == 0.0
    assert vk.magnification(2.0, 0.0) == pytest.approx(1 / 3, rel=2 * EPS)
    assert vk.magnification(1e6, 0.3) == pytest.approx(1e-12, rel=1e-10)
    assert isinstance(vk.magnification(0.5, 0.1), float)
    assert vk.magnification(1e200, 0.1) == 0.0             # below the smallest float, no warning
    assert vk.phase_lag(1.0, 0.5, deg=True) == 90.0


def test_undamped_resonance_is_refused():
    """r = 1 exactly with zeta = 0: no steady state, a ParameterError naming both, not inf/NaN;
    next to it, or with any zeta > 0, a finite value."""
    for call in (vk.magnification, vk.phase_lag):
        with pytest.raises(ParameterError, match="r = 1 with zeta = 0"):
            call([0.5, 1.0], 0.0)
        with pytest.raises(ParameterError, match="r = 1 with zeta = 0"):
            call(1.0, [0.1, 0.0])
        assert np.isfinite(call(np.nextafter(1.0, 2.0), 0.0))
    assert vk.magnification(1.0, 1e-300) == pytest.approx(5e299)
    with pytest.raises(ParameterError, match="zeta must be > 0"):
        vk.resonance_peak(0.0)


@pytest.mark.parametrize("call", [vk.magnification, vk.phase_lag])
def test_bad_input_named(call):
    with pytest.raises(ParameterError, match=r"r must be >= 0; r\[1\]=-0.5"):
        call([1.0, -0.5], 0.1)
    with pytest.raises(ParameterError, match=r"zeta must be >= 0; zeta=-0.1"):
        call(1.0, -0.1)
    with pytest.raises(NotFiniteError, match="r must be finite"):
        call([np.nan], 0.1)
    with pytest.raises(NotFiniteError, match="zeta must be finite"):
        call(1.0, np.inf)
    with pytest.raises(ShapeError, match="zeta must be an array of numbers"):
        call(1.0, "light")
    with pytest.raises(ParameterError, match="r must be real"):
        call(1.0 + 1e-3j, 0.1)
    with pytest.raises(ParameterError, match="broadcast"):
        call([1.0, 2.0], [0.1, 0.2, 0.3])
    with pytest.raises(ParameterError, match="resonance_peak|zeta must be >= 0"):
        vk.resonance_peak(-1.0)
    with pytest.raises(ParameterError, match="deg must be True or False"):
        vk.phase_lag(1.0, 0.1, deg="yes")


# ---- the entry a message names: scalars read as themselves, arrays name the first bad index ----
# Every check of the sdof functions (and finite_array behind them, vibkit._checks.entry) names
# the offending value as ``name=value`` for a scalar and ``name[i, j]=value`` for an array;
# before, a scalar resonance read "... at index ()".

SCALAR_CASES = [
    (lambda: vk.magnification(1.0, 0.0), ParameterError, "r=1.0 with zeta=0.0"),
    (lambda: vk.phase_lag(1, 0), ParameterError, "r=1.0 with zeta=0.0"),
    (lambda: vk.phase_lag(np.float64(1.0), np.array(0.0), deg=True), ParameterError, "r=1.0 with zeta=0.0"),
    (lambda: vk.magnification(-2.0, 0.1), ParameterError, "r=-2.0"),
    (lambda: vk.phase_lag(0.5, -0.1), ParameterError, "zeta=-0.1"),
    (lambda: vk.magnification(np.nan, 0.1), NotFiniteError, "r=nan"),
    (lambda: vk.magnification(1.0 + 2j, 0.1), ParameterError, "r=(1+2j)"),
    (lambda: vk.resonance_peak(0.0), ParameterError, "zeta=0.0"),
    (lambda: vk.resonance_peak(-0.5), ParameterError, "zeta=-0.5"),
    (lambda: vk.resonance_peak(np.inf), NotFiniteError, "zeta=inf"),
    (lambda: plot_magnification(-0.1), ParameterError, "zetas=-0.1"),
    (lambda: plot_magnification(0.1, r=-3), ParameterError, "r=-3.0"),
    (lambda: vk.harmonic_response(vk.chain([1.0], [1.0], dampers=[0.1]), [1.0], np.nan),
     NotFiniteError, "Omega=nan"),
]


@pytest.mark.parametrize("call, error, named", SCALAR_CASES)
def test_scalar_input_is_named_as_a_scalar(call, error, named):
    with pytest.raises(error) as info:
        call()
    msg = str(info.value)
    assert named in msg, msg
    assert "()" not in msg and "[]" not in msg and "index" not in msg, msg
    plt.close("all")


from hypothesis import given, strategies as st  # noqa: E402


@given(shape=st.lists(st.integers(1, 3), min_size=0, max_size=3).map(tuple), data=st.data())
def test_array_input_names_the_first_bad_entry(shape, data):
    """For any shape (0-d included) and any position of the bad value, the message names the
    index numpy's argwhere finds first, in the input's own indices (not the broadcast ones)."""
    n = int(np.prod(shape))
    pos = data.draw(st.integers(0, n - 1))
    idx = np.unravel_index(pos, shape)
    where = "" if not shape else "[" + ", ".join(str(int(i)) for i in idx) + "]"
    r = np.full(shape, 0.5)
    for value, error, fmt in ((-1.5, ParameterError, "r{}=-1.5"), (np.nan, NotFiniteError, "r{}=nan"),
                              (1.0, ParameterError, "r{}=1.0 with zeta=0.0")):
        rr = r.copy()
        rr[idx] = value
        with pytest.raises(error) as info:
            vk.magnification(rr, 0.0)
        assert fmt.format(where) in str(info.value), str(info.value)
    # zeta in a column broadcast against a row of r: each named at its own index
    z = np.full(shape + (1,), 0.1)
    z[idx] = 0.0
    with pytest.raises(ParameterError) as info:
        vk.phase_lag([0.5, 1.0], z)
    zwhere = "[" + ", ".join([str(int(i)) for i in idx] + ["0"]) + "]"
    assert f"r[1]=1.0 with zeta{zwhere}=0.0" in str(info.value), str(info.value)
    with pytest.raises(ParameterError, match=f"zeta{re.escape(where)}=0.0"):
        vk.resonance_peak(np.where(np.arange(n).reshape(shape) == pos, 0.0, 0.2))
