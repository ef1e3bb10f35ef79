"""MSTMM explorers (the cantilever with tip mass and spring: characteristic function, count,
modes; its released response): moving a control updates the artists to what the library (or
a closed form) gives for the new parameters.

References and tolerances
-------------------------
* Cantilever roots beta L: textbook, 8 decimals: each is within 5e-9 (2.7e-9 relative) of the
  root, so rtol 1e-8.
* Cantilever with tip mass ratio mu and tip spring kappa: roots lambda = beta L of
  1 + cos l cosh l + mu l (cos l sinh l - sin l cosh l)
    + (kappa / l³) (sin l cosh l - cos l sinh l) = 0   (derived from EI Y''' = -(m w² - k) Y
  at the tip; kappa -> inf gives the clamped-pinned tan l = tanh l), solved by brentq, to 1e-9.
* Plain cantilever EI = rhoA = L = 1 under a unit tip load, released: undamped
  Y(L, t) = sum_{k<n} 4 / beta_k^4 cos(beta_k² t) (closed form), to 1e-9 absolute.
* Numbers shown as text (readouts, cell labels) are compared as numbers: within half a unit
  of the last printed digit plus the value's error bound (``_references.assert_shows``).
"""

import re

import numpy as np
import pytest

import ipywidgets  # noqa: F401  (a hard dependency: a broken install must fail, not skip)
from scipy.optimize import brentq  # noqa: E402

from _references import assert_shows  # noqa: E402
from vibkit.errors import OptionError, ParameterError  # noqa: E402
from vibkit.widgets import mstmm_explorer  # noqa: E402
from vibkit.widgets.mstmm import characteristic_view, tip_chain  # noqa: E402
from vibkit.widgets.mstmm_response import mstmm_response_explorer, released_response  # noqa: E402


# -- MSTMM explorer ----------------------------------------------------------------------------

# textbook, 8 decimals: each is within 5e-9 (2.7e-9 relative) of the root, so rtol 1e-8
CANTILEVER_BETA_L = [1.87510407, 4.69409113, 7.85475744, 10.99554073]


def _tip_roots(mu, kappa, n):
    """Roots lambda = beta L of the cantilever with tip mass ratio mu and tip spring kappa:
    1 + cos l cosh l + mu l (cos l sinh l - sin l cosh l)
      + (kappa / l³) (sin l cosh l - cos l sinh l) = 0   (derived from EI Y''' = -(m w² - k) Y
    at the tip; kappa -> inf gives the clamped-pinned tan l = tanh l), solved by brentq."""
    def f(lam):
        c, ch, s, sh = np.cos(lam), np.cosh(lam), np.sin(lam), np.sinh(lam)
        return (1 + c * ch + mu * lam * (c * sh - s * ch) + kappa / lam**3 * (s * ch - c * sh)) / ch
    grid = np.linspace(0.05, 4 * n + 4, 20000)
    v = f(grid)
    idx = np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))[:n]
    return np.array([brentq(f, grid[i], grid[i + 1], xtol=1e-14) for i in idx])


def test_tip_roots_reference_reproduces_the_cantilever():
    np.testing.assert_allclose(_tip_roots(0.0, 0.0, 4), CANTILEVER_BETA_L, rtol=1e-8)


def test_mstmm_explorer_cantilever_roots_count_and_shape():
    ex = mstmm_explorer(n_modes=4)
    w = ex.root_markers.get_xdata()
    np.testing.assert_allclose(np.sqrt(w), CANTILEVER_BETA_L, rtol=1e-8)      # omega = (beta L)²
    grid = ex.char_line.get_xdata()
    # the staircase is the number of reference roots strictly below each trial frequency
    ref_count = np.searchsorted(np.array(CANTILEVER_BETA_L) ** 2, grid, side="left")
    np.testing.assert_array_equal(ex.count_line.get_ydata(), ref_count)
    from vibkit.mstmm.frequency_equation import characteristic

    np.testing.assert_allclose(ex.char_line.get_ydata(), characteristic(ex.chain, grid), rtol=1e-12)
    np.testing.assert_allclose(ex.orth_image.get_array(), np.eye(4), atol=1e-10)
    # mode 2 shape against the closed form at the computed beta (checked above to 1e-8; the
    # 9-digit textbook beta would limit the shape to ~1e-8 through cosh/sinh cancellation)
    ex.mode.value = 2
    x = ex.shape_line.get_xdata()
    b = float(np.sqrt(w[1]))
    s = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
    ref = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
    y = ex.shape_line.get_ydata()
    np.testing.assert_allclose(y * ref[-1] / y[-1], ref, rtol=1e-8, atol=1e-9)
    assert np.max(np.abs(y)) == pytest.approx(1.0)
    assert "mode 2 of 4" in ex.readout.value and "count_below" in ex.readout.value


def test_mstmm_explorer_tip_mass_and_spring_sliders():
    ex = mstmm_explorer(n_modes=3)
    ex.mass_ratio.value = 1.0
    np.testing.assert_allclose(np.sqrt(ex.root_markers.get_xdata()), _tip_roots(1.0, 0.0, 3), rtol=1e-9)
    # the tip mass shows as a connection point at x = L moving with the beam end
    assert ex.shape_points.get_xdata()[-1] == 1.0
    ex.mass_ratio.value = 0.0
    ex.spring.value = 10.0
    np.testing.assert_allclose(np.sqrt(ex.root_markers.get_xdata()), _tip_roots(0.0, 10.0, 3), rtol=1e-9)
    ex.n_modes.value = 5
    assert ex.mode.max == 5 and ex.orth_image.get_array().shape == (5, 5)
    np.testing.assert_allclose(np.sqrt(ex.root_markers.get_xdata()), _tip_roots(0.0, 10.0, 5), rtol=1e-9)
    assert ex.orthogonality.error < 1e-10          # augmented eigenvectors: measured 5.2e-15


def test_mstmm_explorer_naive_determinant_toggle():
    from vibkit.mstmm.frequency_equation import naive_determinant

    ex = mstmm_explorer(0.5, 0.0, n_modes=3)
    roots = ex.root_markers.get_xdata().copy()
    ex.function.value = "naive"
    grid = ex.char_line.get_xdata()
    np.testing.assert_allclose(ex.char_line.get_ydata(), naive_determinant(ex.chain, grid), rtol=1e-12)
    np.testing.assert_array_equal(ex.root_markers.get_xdata(), roots)   # roots do not depend on it
    assert "naive" in ex.char_ax.get_title()


def test_mstmm_helpers_bad_input():
    with pytest.raises(ParameterError, match="mass_ratio must be >= 0"):
        tip_chain(-1.0)
    with pytest.raises(OptionError, match="function must be one of 'scaled', 'naive'"):
        characteristic_view(tip_chain(), 2, function="det")
    with pytest.raises(ParameterError, match="margin must be > 1"):
        characteristic_view(tip_chain(), 2, margin=0.9)
    with pytest.raises(ParameterError, match=r"mass_ratio must be in \[0, 2\]"):
        mstmm_explorer(mass_ratio=3.0)
    with pytest.raises(ParameterError, match="n_modes must be <= 8"):
        mstmm_explorer(n_modes=9)


# -- MSTMM response explorer -------------------------------------------------------------------
def test_mstmm_response_explorer_cantilever_closed_form():
    # plain cantilever EI = rhoA = L = 1 under a unit tip load, released: the modes
    # phi_k(L)² / int phi_k² = 4 give q_k(0) phi_k(L) = 4 / beta_k^4 (static tip 1/3 = the full
    # sum), and undamped Y(L, t) = sum_{k<n} 4 / beta_k^4 cos(beta_k² t) (closed form, beta
    # from cos b cosh b = -1 by brentq), to 1e-9 absolute
    beta = _tip_roots(0.0, 0.0, 4)
    ex = mstmm_response_explorer(0.0, 0.0, n_modes=4, t_end=5.0, nt=101)
    ex.zeta.value = 0.0
    assert float(ex.static.Y[-1]) == pytest.approx(1 / 3, rel=1e-12)
    ref = (4 / beta[:, None] ** 4 * np.cos(beta[:, None] ** 2 * ex.t[None, :])).sum(0)
    np.testing.assert_allclose(ex.tip_line.get_ydata(), ref, atol=1e-9)
    err = abs(ref[0] - 1 / 3) / (1 / 3)                     # 6.2e-4; noise: the 1e-9 above, x 3
    assert_shows(re.search(r"error ([0-9.]+e[-+]\d+)", ex.readout.value).group(1), err, significant=2,
                 noise=3e-9)
    # the snapshot is the deflection line of the response at that time
    draws = []
    ex.figure.canvas.mpl_connect("draw_event", lambda event: draws.append(1))
    ex.time.value = 40
    assert draws == []
    np.testing.assert_array_equal(ex.shape_line.get_ydata(), ex.deflection.y[:, 40])
    assert ex.shape_line.get_ydata()[-1] == pytest.approx(ref[40], abs=1e-9)
    np.testing.assert_array_equal(ex.time_marker.get_xdata(), [ex.t[40]] * 2)


def test_mstmm_response_more_modes_rebuild_the_static_shape_better():
    ex = mstmm_response_explorer(0.5, 0.0, n_modes=1, nt=11)
    errors = []
    for n in (1, 2, 4):
        ex.n_modes.value = n
        errors.append(abs(ex.tip_line.get_ydata()[0] - 1 / 3))
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-4
    with pytest.raises(ParameterError, match="n_modes must be <= 8"):
        mstmm_response_explorer(n_modes=9)
    with pytest.raises(ParameterError, match="zeta must be >= 0"):
        released_response(tip_chain(), [0.0, 1.0], n_modes=1, zeta=-0.1)
