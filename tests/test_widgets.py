"""Classic explorers (modes, orthogonality, expansion, response): moving a control updates
the artists to what the library (or a closed form) gives for the new parameters.

References and tolerances
-------------------------
* Uniform chains of n masses m and springs k (closed forms, to 1e-12 relative; the eigh bound
  is n eps omega_max² / omega_r² <= 2e-14 for these chains, measured <= 2.6e-14 with a
  Cholesky + MRRR solver standing in for another LAPACK, <= 2.1e-15 with LAPACK's drivers
  and either BLAS thread setting):
  fixed-free  omega_r = 2 sqrt(k/m) sin((2r - 1) pi / (2 (2n + 1))),
  fixed-fixed omega_r = 2 sqrt(k/m) sin(r pi / (2 (n + 1))),
  free-free   omega_r = 2 sqrt(k/m) sin((r - 1) pi / (2 n))  (freight cars; rigid mode r = 1).
* Star system (centre m0 on k0, three masses m on springs k, all 1): the antisymmetric outer
  motions give omega² = k/m twice; the symmetric ones solve lambda² - 5 lambda + 1 = 0,
  lambda = (5 -+ sqrt 21)/2 (hand derivation), to 1e-12.
* Mixed basis of the repeated eigenspace at angle theta: X_aᵀ M (cos theta X_a + sin theta X_b)
  = cos theta for M-orthonormal X_a, X_b (exact), to 1e-12.
* Expansion with mass-normalised modes: c = Xᵀ M x, error² = sum_{r >= k} c_r² / xᵀMx
  (Parseval), to 1e-12.  Static tip deflection of a fixed-free uniform chain: x_i = i F / k.
* Numbers shown as text (readouts, cell labels) are compared as numbers: within half a unit
  of the last printed digit plus the value's error bound (``_references.assert_shows``).
"""

import re

import numpy as np
import pytest

import ipywidgets  # noqa: F401  (a hard dependency: a broken install must fail, not skip)
import matplotlib.pyplot as plt

import vibkit as vk  # noqa: E402
from _references import assert_shows  # noqa: E402
from vibkit.errors import OptionError, ParameterError, ShapeError  # noqa: E402
from vibkit.widgets import (expansion_explorer, modes_explorer,  # noqa: E402
                            orthogonality_explorer, response_explorer)
from vibkit.widgets.modes import PHASE_STEPS, chain_system  # noqa: E402
from vibkit.widgets.orthogonality import candidate_vectors, star_system  # noqa: E402
from vibkit.widgets.response import damped_system, explorer_response  # noqa: E402


def _omega_closed(n, m, k, ends):
    r = np.arange(1, n + 1)
    arg = {"fixed-free": (2 * r - 1) * np.pi / (2 * (2 * n + 1)),
           "fixed-fixed": r * np.pi / (2 * (n + 1)),
           "free-free": (r - 1) * np.pi / (2 * n)}[ends]
    return 2 * np.sqrt(k / m) * np.sin(arg)


def _stem_tops(line):
    """omega values of the horizontal frequency stems (x of every stem's second point)."""
    return line.get_xdata()[1::3]


# -- modes explorer ----------------------------------------------------------------------------
def test_modes_explorer_initial_state_matches_closed_form():
    ex = modes_explorer("chain", n=3, mass=1.0, stiffness=1.0)
    np.testing.assert_allclose(_stem_tops(ex.freq_stems), _omega_closed(3, 1.0, 1.0, "fixed-free"),
                               rtol=1e-12)
    np.testing.assert_array_equal(ex.freq_stems.get_ydata()[::3], [1, 2, 3])
    X = vk.modes(vk.chain([1.0] * 3, [1.0] * 3), normalize="max").shapes
    np.testing.assert_array_equal(ex.shape_line.get_ydata(), X[:, 0])
    assert "mode 1 of 3" in ex.readout.value
    assert ex.uses_ipympl is False and ex.view in ex.children and len(ex.view.value) > 1000


def test_modes_explorer_sliders_update_frequencies_and_shapes():
    ex = modes_explorer("chain", n=3)
    png = ex.view.value
    ex.n.value = 5
    ex.mass.value = 2.0
    ex.stiffness.value = 8.0
    assert ex.mode.max == 5
    np.testing.assert_allclose(_stem_tops(ex.freq_stems), _omega_closed(5, 2.0, 8.0, "fixed-free"),
                               rtol=1e-12)
    ex.right.value = "fixed"
    w = _omega_closed(5, 2.0, 8.0, "fixed-fixed")
    np.testing.assert_allclose(_stem_tops(ex.freq_stems), w, rtol=1e-12)
    ex.mode.value = 4
    ref = vk.modes(vk.chain([2.0] * 5, [8.0] * 6, left="fixed", right="fixed"), normalize="max")
    # the explorer calls vk.modes on the same matrices (measured 0 apart); were the order of
    # operations to differ, eigh's bound eps omega_max² / gap ~ 1e-15 on entries <= 1 applies
    np.testing.assert_allclose(ex.shape_line.get_ydata(), ref.shapes[:, 3], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(ex.freq_marker.get_xdata(), [w[3]], rtol=1e-12)
    shown = re.search(r"ω = ([0-9.]+) rad/s", ex.readout.value).group(1)
    assert_shows(shown, w[3], decimals=4, noise=1e-12 * w[3])
    assert "mode 4 of 5" in ex.readout.value
    assert ex.view.value != png
    # walls drawn at both fixed ends
    np.testing.assert_array_equal(ex.walls.get_xdata(), [0.0, 6.0])


def test_modes_explorer_freight_cars_and_torsional():
    ex = modes_explorer("chain", n=4, mass=1.0, stiffness=1.0)
    ex.kind.value = "freight"
    assert ex.left.disabled and ex.right.disabled and ex.n.min == 2
    np.testing.assert_allclose(_stem_tops(ex.freq_stems), _omega_closed(4, 1.0, 1.0, "free-free"),
                               atol=1e-12)
    assert ex.modes.rigid[0] and "rigid-body mode" in ex.readout.value
    ex.kind.value = "torsional"   # default ends of the explorer stay fixed-free
    assert not ex.left.disabled and ex.mass.description.startswith("J")
    np.testing.assert_allclose(_stem_tops(ex.freq_stems), _omega_closed(4, 1.0, 1.0, "fixed-free"),
                               rtol=1e-12)
    assert ex.system.dofs[0] == "theta1"


def test_modes_explorer_animation_phase():
    ex = modes_explorer("chain", n=3)
    ex.mode.value = 2
    X = ex.modes.shapes[:, 1]
    ex.phase.value = 8
    # recomputed here: the angle pi/3 to an ulp, cos to (1 + |tan| angle) eps = 3 eps, one
    # product (measured 0 apart): rtol 1e-14
    np.testing.assert_allclose(ex.motion_line.get_ydata(), X * np.cos(2 * np.pi * 8 / PHASE_STEPS),
                               rtol=1e-14)
    # the Play control drives the phase: a quarter period is zero displacement, i.e.
    # |X| cos(fl(pi/2)) <= 6.1e-17 (|X| <= 1, measured 6.1e-17): atol 1e-15
    ex.play.value = PHASE_STEPS // 4
    assert ex.phase.value == PHASE_STEPS // 4
    np.testing.assert_allclose(ex.motion_line.get_ydata(), 0 * X, atol=1e-15)
    # masses sit at their equilibrium positions 1..n plus the scaled displacement (2 roundings)
    ex.phase.value = 0
    np.testing.assert_allclose(ex.masses.get_xdata(), np.arange(1, 4) + 0.35 * X, rtol=1e-14)


def test_modes_explorer_bad_input():
    with pytest.raises(OptionError, match="kind must be one of 'chain', 'torsional', 'freight'"):
        modes_explorer("beam")
    with pytest.raises(ParameterError, match="n must be <= max_n=10; got 12"):
        modes_explorer(n=12)
    with pytest.raises(ParameterError, match="mass must be > 0"):
        modes_explorer(mass=-1.0)
    with pytest.raises(ParameterError, match="n must be >= 2 for freight cars"):
        chain_system("freight", 1, 1.0, 1.0)
    with pytest.raises(OptionError, match="left must be one of 'fixed', 'free'"):
        modes_explorer(left="clamped")


# ipympl 0.10 itself passes the canvas on to DOMWidget.__init__ and traitlets warns (not ours)
@pytest.mark.filterwarnings(r"ignore:Passing unrecognized arguments to super\(Toolbar\):DeprecationWarning")
def test_explorer_uses_ipympl_canvas_under_widget_backend():
    import ipympl  # noqa: F401
    plt.switch_backend("module://ipympl.backend_nbagg")
    try:
        ex = modes_explorer("chain", n=3)
        assert ex.uses_ipympl and ex.figure.canvas in ex.children
        ex.n.value = 4   # updating through draw_idle works without a front end
        np.testing.assert_allclose(_stem_tops(ex.freq_stems), _omega_closed(4, 1.0, 1.0, "fixed-free"),
                                   rtol=1e-12)
    finally:
        plt.switch_backend("Agg")


# -- orthogonality explorer --------------------------------------------------------------------
def test_star_system_has_a_repeated_frequency():
    w2 = vk.modes(star_system()).omega ** 2
    s21 = np.sqrt(21.0)
    np.testing.assert_allclose(w2, [(5 - s21) / 2, 1.0, 1.0, (5 + s21) / 2], rtol=1e-12)


def test_orthogonality_explorer_true_modes_then_mixed_basis():
    ex = orthogonality_explorer("star")
    # eigh's orthogonality error ~ n eps = 1e-15 (measured <= 1.9e-16 with every driver)
    assert ex.result.error < 1e-12 and "orthogonal (to rounding)" in ex.readout.value
    np.testing.assert_allclose(ex.mass_image.get_array(), np.eye(4), atol=1e-12)
    a, b = ex.modes.clusters[0]
    ex.angle.value = 60.0
    # both columns are still modes, but X_aᵀ M X_b' = cos 60° = 0.5
    np.testing.assert_allclose(ex.mass_image.get_array()[a, b], 0.5, rtol=1e-12)
    assert ex.result.mass_error == pytest.approx(0.5, rel=1e-12)
    assert "still a mode" in ex.readout.value
    assert_shows(ex.mass_image.texts[a * 4 + b].get_text(), 0.5, decimals=2, noise=1e-12)
    X = ex.vectors
    np.testing.assert_allclose(ex.system.K @ X[:, b], 1.0 * ex.system.M @ X[:, b], atol=1e-12)


def test_orthogonality_explorer_perturbation_matches_library():
    ex = orthogonality_explorer("chain")
    assert ex.angle.disabled and ex.mass_image.get_array().shape == (3, 3)
    ex.perturbation.value = 0.2
    m = vk.modes(vk.chain([1.0] * 3, [1.0] * 3))
    X = m.shapes + 0.2 * np.max(np.abs(m.shapes)) * np.random.default_rng(0).standard_normal((3, 3))
    np.testing.assert_allclose(ex.vectors, X, rtol=1e-12)
    ref = vk.orthogonality(m.system, X)
    A = X.T @ m.system.M @ X
    d = np.sqrt(np.diag(A))
    np.testing.assert_allclose(ex.mass_image.get_array(), A / np.outer(d, d), rtol=1e-12)
    B = X.T @ m.system.K @ X
    e = np.sqrt(np.abs(np.diag(B)))
    np.testing.assert_allclose(ex.stiffness_image.get_array(), B / np.outer(e, e), rtol=1e-12)
    assert ex.result.error == pytest.approx(ref.error, rel=1e-12) and ref.error > 0.01
    assert "NOT orthogonal" in ex.readout.value and "not modes" in ex.readout.value
    ex.case.value = "star"
    assert not ex.angle.disabled and ex.mass_image.get_array().shape == (4, 4)


def test_candidate_vectors_bad_input():
    m = vk.modes(star_system())
    with pytest.raises(ParameterError, match="perturbation must be >= 0"):
        candidate_vectors(m, perturbation=-0.1)
    with pytest.raises(ParameterError, match="m must be a vibkit Modes"):
        candidate_vectors(m.shapes)
    with pytest.raises(OptionError, match="case must be one of 'chain', 'star'"):
        orthogonality_explorer("ring")
    with pytest.raises(ParameterError, match=r"angle in \[0, 180\]"):
        orthogonality_explorer(angle=270.0)


# -- expansion explorer ------------------------------------------------------------------------
def test_expansion_explorer_reconstruction_and_error():
    ex = expansion_explorer()      # 6-mass fixed-free chain, vector "tip load"
    n = 6
    np.testing.assert_allclose(ex.vector_line.get_ydata(), np.arange(1, n + 1) / n, rtol=1e-12)
    m = vk.modes(vk.chain([1.0] * n, [1.0] * n))
    X, M = m.shapes, m.system.M
    for k in (2, 4, 6):
        ex.n_modes.value = k
        x = ex.x
        c = X.T @ M @ x
        np.testing.assert_allclose(ex.reconstruction_line.get_ydata(), X[:, :k] @ c[:k],
                                   rtol=1e-12, atol=1e-14)
        err = np.sqrt(np.sum(c[k:] ** 2) / (x @ M @ x))
        assert ex.expansion.error == pytest.approx(err, abs=1e-12)
        assert f"k = {k} of 6" in ex.readout.value
        # small coefficients carry n eps (|X|ᵀ M |x|) / |c_r| <= 6 eps 214 = 2.9e-13 relative
        # if summed in another order (measured 9.5e-15): rtol 1e-11
        np.testing.assert_allclose(ex.coef_kept.get_ydata()[1::3], np.abs(c[:k]), rtol=1e-11)
        assert ex.coef_dropped.get_ydata()[1::3].size == n - k
    # all 6 modes: eigh's M-orthonormality error, ~n eps = 1.3e-15 (measured <= 1.7e-15)
    assert ex.expansion.error < 1e-13


def test_expansion_explorer_vector_choice_and_custom():
    ex = expansion_explorer(x=[0.0, 0.0, 0.0, 0.0, 0.0, 2.0], n_modes=3)
    assert ex.vector.value == "custom"
    np.testing.assert_array_equal(ex.vector_line.get_ydata(), [0, 0, 0, 0, 0, 2.0])
    ex.vector.value = "alternating"
    np.testing.assert_array_equal(ex.x, [1, -1, 1, -1, 1, -1])
    free = expansion_explorer(vk.freight_cars([1.0] * 3, [1.0, 1.0]))
    assert "tip load" not in free.vector.options     # K is singular: no static deflection
    with pytest.raises(ShapeError, match=r"x must have shape \(6,\)"):
        expansion_explorer(x=[1.0, 2.0])
    with pytest.raises(ParameterError, match=r"n_modes must be an integer in \[1, 6\]"):
        expansion_explorer(n_modes=7)


# -- response explorer -------------------------------------------------------------------------


def test_response_explorer_free_vibration_closed_form():
    # undamped free vibration from rest: x(t) = sum_r X_r (X_rᵀ M x0) cos(omega_r t), with
    # modes from scipy.linalg.eigh directly (independent of vk.modes), to 1e-10 absolute
    from scipy.linalg import eigh

    ex = response_explorer(t_end=10.0, nt=101)
    ex.zeta.value = 0.0
    ex.x0.value = 0.5
    s = vk.chain([1.0] * 3, [1.0] * 3)
    lam, X = eigh(s.K, s.M)
    x0 = 0.5 * np.array([1.0, 2.0, 3.0]) / 3.0          # static tip-load shape x_i = i / n
    ref = X @ ((X.T @ s.M @ x0)[:, None] * np.cos(np.sqrt(lam)[:, None] * ex.t[None, :]))
    for i, line in enumerate(ex.lines):
        np.testing.assert_allclose(line.get_ydata(), ref[i], atol=1e-10)
    assert ex.direct is None and len(ex.direct_lines[0].get_xdata()) == 0


def test_response_explorer_forced_modal_vs_library_and_direct():
    ex = response_explorer(t_end=10.0, nt=401)
    ex.zeta.value = 0.05
    ex.F0.value = 0.5
    ex.Omega.value = 1.1
    sd = vk.modal_damping(vk.chain([1.0] * 3, [1.0] * 3), 0.05)
    np.testing.assert_allclose(vk.damping_ratios(ex.system).zeta, 0.05, rtol=1e-10)
    F = np.zeros((3, ex.t.size))
    F[2] = 0.5 * np.sin(1.1 * ex.t)
    ref = vk.forced_response(sd, ex.t, F, x0=np.array([1.0, 2.0, 3.0]) / 3.0, v0=np.zeros(3))
    for i, line in enumerate(ex.lines):
        np.testing.assert_allclose(line.get_ydata(), ref.x[i], rtol=1e-12, atol=1e-12)
    ex.compare.value = True
    # direct integration of the exact sin force: differs by the force sampling of the modal
    # route, bounded by (Omega dt)²/8 = 1.9e-4 for dt = 0.025; allow 5e-4 of max |x|
    assert ex.difference is not None and ex.difference < 5e-4
    np.testing.assert_allclose(ex.direct_lines[2].get_ydata(), ex.direct.x[2], rtol=0)
    assert "direct integration" in ex.readout.value
    ex.compare.value = False
    assert ex.direct is None and "direct integration" not in ex.readout.value


def test_response_explorer_direct_kept_for_the_values_compared():
    # the check box off and on again shows the direct response of the same values without
    # integrating again; any other value (force, damping: a new system) integrates again.
    # Reference: a fresh direct integration (the library call), equal to the digit
    ex = response_explorer(t_end=5.0, nt=201)
    ex.F0.value = 0.5
    ex.compare.value = True
    first = ex.direct
    ex.compare.value = False
    ex.compare.value = True
    assert ex.direct is first
    for name, value in (("Omega", 0.7), ("zeta", 0.1), ("x0", 0.5), ("v0", 0.3), ("F0", 0.2)):
        getattr(ex, name).value = value
        assert ex.direct is not first
        first = ex.direct
        kw = dict(x0=ex.x0.value * ex._shape, v0=np.r_[0.0, 0.0, ex.v0.value], F0=ex.F0.value,
                  Omega=ex.Omega.value)
        ref = explorer_response(ex.system, ex.t, method="direct", **kw)
        np.testing.assert_array_equal(ex.direct.x, ref.x)


def test_response_explorer_frf_single_dof_closed_form():
    # 1 DOF, m = k = 1: |H(w)| = 1 / sqrt((1 - w²)² + (2 zeta w)²), to 1e-12 relative
    ex = response_explorer(vk.chain([1.0], [1.0]), t_end=5.0, nt=51)
    ex.zeta.value = 0.1
    w = ex.frf_line.get_xdata()
    ref = 1.0 / np.sqrt((1 - w**2) ** 2 + (0.2 * w) ** 2)
    np.testing.assert_allclose(ex.frf_line.get_ydata(), ref, rtol=1e-12)
    ex.Omega.value = 0.8
    # the marker sits on the drawn curve: linear interpolation of the closed form between the
    # grid points around 0.8 (exact up to rounding, 1e-12; it is 1.1e-5 from the closed form
    # 1 / sqrt(0.36² + 0.16²) itself, inside the interpolation bound h²/8 max|H''| = 1.5e-5)
    np.testing.assert_allclose(ex.omega_marker.get_ydata(), [np.interp(0.8, w, ref)], rtol=1e-12)


def test_response_helpers_bad_input():
    s = vk.chain([1.0], [1.0])
    with pytest.raises(OptionError, match="method must be one of 'modal', 'direct'"):
        explorer_response(s, [0.0, 1.0], x0=[1.0], v0=[0.0], method="euler")
    with pytest.raises(ParameterError, match="zeta must be >= 0"):
        damped_system(s, -0.1)
    with pytest.raises(ParameterError, match="nt must be an integer >= 2"):
        response_explorer(nt=1)
