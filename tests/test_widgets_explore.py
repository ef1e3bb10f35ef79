"""Explorers on the user's own models, and vk.widgets.explore (sliders for a model function).

References: closed forms (2-DOF fixed-fixed chain, freight cars, cantilever beam roots),
scipy's generalized symmetric eigensolver on the raw matrices, and the FEM model of an MSTMM
chain (vibkit.fem.from_chain) as a second method for the MSTMM explorer.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np
import pytest
import scipy.linalg

import vibkit as vk
import vibkit.fem as fem
import vibkit.mstmm as tm
from vibkit.errors import OptionError, ParameterError
from vibkit.widgets import (Choice, Param, explore, expansion_explorer, modes_explorer,
                            mstmm_explorer, mstmm_response_explorer, orthogonality_explorer,
                            response_explorer)

M3 = np.diag([2.0, 1.0, 3.0])
K3 = np.array([[5.0, -2.0, 0.0], [-2.0, 3.0, -1.0], [0.0, -1.0, 1.0]])
#: cantilever roots beta_r L of cos(bL) cosh(bL) = -1 (Blevins, table 8-1)
BETA_L = np.array([1.8751040687, 4.6940911330, 7.8547574382])


def _matrix_reference():
    return np.sqrt(scipy.linalg.eigh(K3, M3, eigvals_only=True))


def _beam_reference():
    return BETA_L ** 2 * np.sqrt(2.0 / (0.5 * 1.5 ** 4))     # EI = 2, rhoA = 0.5, L = 1.5


# (system, reference frequencies [rad/s], rtol and where it comes from)
USER_SYSTEMS = {
    # eigh on the same matrices: both backward stable, 1e-12 >> 10 eps cond
    "3-DOF from matrices": (lambda: vk.System(M3, K3), _matrix_reference, 1e-12),
    # 24 Hermite elements: discretisation error ~ h^4 (omega_3: 1.24e-4 measured at 12
    # elements, 7.9e-6 at 24); 1e-4 leaves >10x headroom, BLAS spread ~1e-14
    "fem.beam cantilever": (lambda: fem.beam(2.0, 0.5, 1.5, 24), _beam_reference, 1e-4),
    # freight cars m = 1, k = 1: omega = 0, 1, sqrt(3) (closed form); rigid omega is 0 by structure
    "freight cars": (lambda: vk.freight_cars([1.0] * 3, [1.0] * 2),
                     lambda: np.array([0.0, 1.0, np.sqrt(3.0)]), 1e-12),
}


@pytest.mark.parametrize("name", list(USER_SYSTEMS))
def test_modes_explorer_shows_the_frequencies_of_a_user_system(name):
    make, ref, rtol = USER_SYSTEMS[name]
    system = make()
    ex = modes_explorer(system)
    expect = ref()
    k = len(expect)
    np.testing.assert_allclose(ex.modes.omega[:k], expect, rtol=rtol, atol=1e-9 * expect[-1])
    # the figure's stems end at omega_r, at the height of mode r
    xs = ex.freq_stems.get_xdata().reshape(-1, 3)[:, 1]
    np.testing.assert_allclose(xs, vk.modes(system).omega, rtol=1e-12, atol=1e-12)
    assert ex.kind is None and ex.parameters == {}
    ex.mode.value = 2
    assert f"{ex.modes.omega[1]:.5g}" in ex.readout.value
    assert ex.freq_marker.get_xdata()[0] == ex.modes.omega[1]
    if name == "freight cars":       # a builder's chain: drawn with its springs, no walls
        assert ex.springs.get_xdata().size == system.n and len(ex.walls.get_xdata()) == 0
        assert ex.motion_ax.get_xlabel() == "the masses moving along the chain (free-free: no walls)"
    else:
        assert ex.springs.get_xdata().size == 0          # no chain layout is invented
        assert ex.motion_ax.get_xlabel().startswith("each DOF moving")


@pytest.mark.parametrize("name", list(USER_SYSTEMS))
def test_orthogonality_and_expansion_and_response_take_a_user_system(name):
    make, ref, rtol = USER_SYSTEMS[name]
    system = make()
    o = orthogonality_explorer(system)
    # off-diagonal rounding of XᵀKX grows with the spread of the eigenvalues: bound
    # eps (omega_max / omega_min)² (measured 6.3e-10 against 2.1e-8 for the beam), floor 1e-12
    w = vk.modes(system).omega
    w = w[w > 0]
    bound = max(1e-12, np.finfo(float).eps * (w[-1] / w[0]) ** 2)
    assert o.case is None and o.mass_error < bound and o.stiffness_error < bound
    # the readout's omega² are those of the system (4 decimals)
    w2 = ", ".join(f"{v:.4f}" for v in vk.modes(system).omega ** 2)
    assert w2 in o.readout.value
    e = expansion_explorer(system, n_modes=system.n)
    assert e.expansion.error < 1e-10       # all modes rebuild any vector (M-orthonormal basis)
    r = response_explorer(system, nt=21)
    assert r.system.n == system.n


def test_mstmm_explorer_on_a_chain_with_a_rigid_body_matches_fem():
    chain = tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.RigidBody(m=0.5, J=0.02, L=0.2)],
                     left="clamped", right="free")
    ex = mstmm_explorer(chain=chain, n_modes=3)
    roots = np.sort(ex.root_markers.get_xdata())
    # second method: Hermite elements, error ~ h^4 (omega_3: 1.7e-7 measured at 40 elements,
    # so ~1.1e-8 at 80); 1e-6 leaves ~90x headroom, BLAS spread ~1e-14
    ref = vk.modes(fem.from_chain(chain, elements_per_member=80).system).omega[:3]
    np.testing.assert_allclose(roots, ref, rtol=1e-6)
    np.testing.assert_allclose(roots, tm.modes(chain, n=3).omega, rtol=1e-12)


def _two_dof(k=1.0, m=1.0):
    return vk.chain([m, m], [k, k, k], right="fixed")


def _two_dof_closed(k, m):
    return np.sqrt([k / m, 3 * k / m])         # fixed-fixed equal masses and springs


def test_explore_makes_one_control_per_parameter_with_the_given_ranges():
    ex = explore(lambda k, m, c, n, s: vk.chain([m] * n, [k] * n, right="free"),
                 k=(0.1, 10), m=(0.5, 2.0), c=(0.0, 1.0, 0.25), n=[2, 3, 4], s=5.0)
    p = ex.parameters
    assert list(p) == ["k", "m", "c", "n", "s"]
    assert isinstance(p["k"], widgets.FloatLogSlider) and (p["k"].min, p["k"].max) == (-1.0, 1.0)
    assert p["k"].value == pytest.approx(1.0)                 # geometric midpoint
    assert isinstance(p["m"], widgets.FloatSlider) and (p["m"].min, p["m"].max) == (0.5, 2.0)
    assert p["m"].value == 1.25 and p["m"].step == pytest.approx(0.015)
    assert p["c"].step == 0.25 and not isinstance(p["c"], widgets.FloatLogSlider)
    assert isinstance(p["n"], widgets.Dropdown) and list(p["n"].options) == [("2", 2), ("3", 3), ("4", 4)]
    assert isinstance(p["s"], widgets.FloatLogSlider) and p["s"].value == pytest.approx(5.0)
    assert p["s"].min == pytest.approx(np.log10(0.5)) and p["s"].max == pytest.approx(np.log10(50.0))
    for c in p.values():
        assert c in ex.controls
    p["n"].value = 4
    assert ex.system.n == 4 and ex.mode.max == 4
    # a fixed-free chain from the builder: its wall on the left, springs to each mass
    assert list(ex.walls.get_xdata()) == [0.0] and ex.springs.get_xdata().size == 5
    assert ex.motion_ax.get_xlabel() == "the masses moving along the chain (wall: fixed left end)"


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_log_or_linear_is_decided_by_the_ratio_of_the_range(scale):
    ex = explore(lambda a, b: _two_dof(a, b), a=(0.1 * scale, 10.0 * scale), b=(0.2 * scale, 10.0 * scale))
    assert isinstance(ex.parameters["a"], widgets.FloatLogSlider)          # two decades
    assert type(ex.parameters["b"]) is widgets.FloatSlider                 # 1.7 decades
    lin = explore(lambda a: _two_dof(a), a=Param(0.1 * scale, 10.0 * scale, log=False))
    assert type(lin.parameters["a"]) is widgets.FloatSlider


def test_integer_sliders_only_with_integer_lo_hi_and_step():
    ex = explore(lambda n, k: vk.chain([1.0] * n, [k] * n), n=(2, 6, 1), k=(0, 10))
    n, k = ex.parameters["n"], ex.parameters["k"]
    assert isinstance(n, widgets.IntSlider) and (n.min, n.max, n.step, n.value) == (2, 6, 1, 4)
    assert type(k) is widgets.FloatSlider and k.value == 5.0 and k.step == 0.1
    n.value = 5
    assert ex.system.n == 5 and isinstance(ex.source.values()["n"], int)
    odd = explore(lambda n: vk.chain([1.0] * n, [1.0] * n), n=(2, 7, 2))
    assert odd.parameters["n"].value in (4, 6) and (odd.parameters["n"].value - 2) % 2 == 0


def test_explore_uses_the_builders_defaults_as_initial_values():
    ex = explore(_two_dof, k=(0.1, 10.0), m=(0.5, 2.0))
    assert ex.parameters["k"].value == pytest.approx(1.0) and ex.parameters["m"].value == 1.0


def test_moving_a_slider_rebuilds_the_model_and_the_readout():
    ex = explore(lambda k, m: vk.chain([m, m], [k, k, k], right="fixed"), k=(0.1, 10), m=(0.5, 2))
    k0, m0 = ex.parameters["k"].value, ex.parameters["m"].value
    # closed form, rounding only: 1e-12
    np.testing.assert_allclose(ex.modes.omega, _two_dof_closed(k0, m0), rtol=1e-12)
    for k, m in [(4.0, 1.0), (0.2, 2.0), (9.0, 0.5)]:
        ex.parameters["k"].value = k
        ex.parameters["m"].value = m
        k, m = ex.parameters["k"].value, ex.parameters["m"].value     # as the slider holds them
        w = _two_dof_closed(k, m)
        np.testing.assert_allclose(ex.modes.omega, w, rtol=1e-12)
        ex.mode.value = 2
        assert f"ω = {w[1]:.5g} rad/s" in ex.readout.value
        xs = ex.freq_stems.get_xdata().reshape(-1, 3)[:, 1]
        np.testing.assert_allclose(xs, w, rtol=1e-12)


def _picky(k=1.0):
    if k > 3.0:
        raise RuntimeError("this model needs k <= 3")
    return _two_dof(k, 1.0)


@pytest.mark.parametrize("explorer", ["modes", "orthogonality"])
def test_a_failing_model_shows_its_message_and_recovers(explorer):
    ex = explore(_picky, explorer, k=(0.5, 5.0))
    before = ex.modes.omega.copy()
    ex.parameters["k"].value = 4.0
    assert "this model needs k &lt;= 3" in ex.readout.value or "this model needs k <= 3" in ex.readout.value
    assert "system(k=4) raised RuntimeError" in ex.error
    np.testing.assert_array_equal(ex.modes.omega, before)         # the last valid model stays
    ex.parameters["k"].value = 2.0
    assert ex.error is None
    np.testing.assert_allclose(ex.modes.omega, _two_dof_closed(2.0, 1.0), rtol=1e-12)
    assert "raised" not in ex.readout.value


def test_explore_picks_the_mstmm_explorers_for_a_chain():
    def cantilever(EI=1.0, m=0.5):
        return tm.Chain([tm.Beam(EI=EI, rhoA=1.0, L=1.0), tm.RigidBody(m=m, J=0.01, L=0.1)])

    ex = explore(cantilever, EI=(0.5, 2.0), m=(0.1, 1.0))
    assert type(ex).__name__ == "MstmmExplorer" and list(ex.parameters) == ["EI", "m"]
    assert ex.parameters["EI"].value == 1.0 and ex.parameters["m"].value == 0.5    # the defaults
    w1 = np.sort(ex.root_markers.get_xdata())
    np.testing.assert_allclose(w1, tm.modes(cantilever(), n=len(w1)).omega, rtol=1e-12)
    ex.parameters["EI"].value = 2.0
    # only EI changed: every omega scales by sqrt(EI ratio) (dimensional analysis); the
    # roots are polished to ~1e-12 relative, 1e-9 leaves wide headroom
    np.testing.assert_allclose(np.sort(ex.root_markers.get_xdata()), np.sqrt(2.0) * w1, rtol=1e-9)
    r = explore(cantilever, "mstmm_response", EI=(0.5, 2.0), m=(0.1, 1.0))
    assert type(r).__name__ == "MstmmResponseExplorer"


_BAD_RANGES = [
    (dict(k=(2.0, 1.0)), r"k must be a range \(lo, hi\) with lo < hi"),
    (dict(k=(1.0, np.nan)), "k hi must be a finite real number"),
    (dict(k=(1.0, 2.0, 0.0)), r"k step must be in \(0, hi - lo\]"),
    (dict(k=(1.0, 2.0, 5.0)), r"k step must be in \(0, hi - lo\]"),
    (dict(k=[]), "k must be a non-empty list of choices"),
    (dict(k=-1.0), "k=-1.0: a single value starts a log slider"),
    (dict(k="stiff"), r"k must be \(lo, hi\), \(lo, hi, step\), a list of choices"),
    (dict(k=(1.0, 2.0, 0.1, 4)), r"k must be \(lo, hi\), \(lo, hi, step\)"),
    (dict(k=Param(0.0, 10.0, log=True)), r"params\['k'\] is logarithmic \(log=True\) and needs lo > 0"),
    (dict(k=Choice((1.0, 2.0), value=3.0)), r"k must be one of \[1.0, 2.0\]; got 3.0"),
    (dict(k=(1.0, 2.0), q=(1.0, 2.0)), "params must name exactly the arguments"),
    (dict(), "explore needs one range per argument of builder"),
]


@pytest.mark.parametrize("ranges, match", _BAD_RANGES)
def test_bad_ranges_are_refused_by_name(ranges, match):
    with pytest.raises(ParameterError, match=match):
        explore(lambda k: _two_dof(k), **ranges)


def test_bad_builders_and_explorers_are_refused():
    with pytest.raises(ParameterError, match="builder must be a function"):
        explore(_two_dof(), k=(1.0, 2.0))
    with pytest.raises(ParameterError, match=r"builder\(k=1.5\) must return a vibkit.System or a vibkit.mstmm.Chain; got str"):
        explore(lambda k: "beam", k=(1.0, 2.0))
    with pytest.raises(ParameterError, match=r"builder\(k=5\) raised RuntimeError: this model needs k <= 3"):
        explore(_picky, k=(4.0, 6.0))
    with pytest.raises(ParameterError, match="explorer='mstmm' shows a chain; builder returned a System: "
                                             "use explorer= one of 'modes', 'orthogonality', 'expansion', 'response'"):
        explore(_two_dof, "mstmm", k=(1.0, 2.0))
    chain = lambda k: tm.Chain([tm.Spring(k=k), tm.LumpedMass(m=1.0)])     # noqa: E731
    with pytest.raises(ParameterError, match="explorer='response' shows a system; builder returned a Chain: "
                                             "use explorer= one of 'mstmm', 'mstmm_response'"):
        explore(chain, "response", k=(1.0, 2.0))
    with pytest.raises(OptionError, match="explorer must be one of"):
        explore(_two_dof, "drawing", k=(1.0, 2.0))


def test_explorers_refuse_a_model_they_cannot_show_by_argument():
    chain = tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0)])
    with pytest.raises(ParameterError, match="system must be a vibkit.System, or a callable"):
        modes_explorer(system=chain)
    with pytest.raises(ParameterError, match="system must be a vibkit.System, or a callable"):
        orthogonality_explorer(chain)
    with pytest.raises(ParameterError, match="chain must be a vibkit.mstmm.Chain, or a callable"):
        mstmm_explorer(chain=_two_dof())
    with pytest.raises(ParameterError, match="chain must be a vibkit.mstmm.Chain, or a callable"):
        mstmm_response_explorer(chain=_two_dof())
    with pytest.raises(ParameterError, match="n, right describe the built-in uniform chain"):
        modes_explorer(system=_two_dof(), n=4, right="fixed")
    with pytest.raises(ParameterError, match="kind describe the built-in uniform chain"):
        modes_explorer("torsional", system=_two_dof())
    with pytest.raises(ParameterError, match="no system was given, so params must be None"):
        modes_explorer(params={"k": (1.0, 2.0)})
    with pytest.raises(ParameterError, match="system is a fixed System, so params must be None"):
        modes_explorer(_two_dof(), params={"k": (1.0, 2.0)})
    with pytest.raises(ParameterError, match="case chooses a built-in system"):
        orthogonality_explorer("chain", system=_two_dof())


@pytest.mark.parametrize("explorer", ["expansion", "response"])
def test_expansion_and_response_rebuild_a_model_function(explorer):
    ex = explore(_picky, explorer, k=(0.5, 5.0))
    assert list(ex.parameters) == ["k"] and ex.parameters["k"] in ex.controls
    ex.parameters["k"].value = 2.0
    # closed form of the rebuilt model (rounding only, 1e-12)
    np.testing.assert_allclose(ex.modes.omega if explorer == "expansion" else ex.omega_n,
                               _two_dof_closed(2.0, 1.0), rtol=1e-12)
    if explorer == "expansion":
        ex.n_modes.value = 2
        assert ex.expansion.error < 1e-12            # both modes rebuild any 2-vector
    else:
        assert f"{np.sqrt(2.0):.4f}, {np.sqrt(6.0):.4f}" in ex.readout.value
        # free vibration from the static tip-load shape: x(0) is that shape (K⁻¹ e_n scaled to 1)
        np.testing.assert_allclose(ex.response.x[:, 0], [0.5, 1.0], rtol=1e-12)
    before = ex.readout.value
    ex.parameters["k"].value = 4.0
    assert "system(k=4) raised RuntimeError: this model needs k &lt;= 3" in ex.readout.value
    ex.parameters["k"].value = 2.0
    assert ex.error is None and ex.readout.value == before


@pytest.mark.parametrize("explorer", ["expansion", "response"])
def test_a_model_function_must_keep_its_number_of_dofs_where_the_explorer_needs_it(explorer):
    ex = explore(lambda n: vk.chain([1.0] * n, [1.0] * n), explorer, n=[2, 3])
    ex.parameters["n"].value = 3
    assert f"the system has 3 DOFs for these values; the {explorer} explorer shows systems of 2 DOFs" in ex.error


def test_a_damped_user_system_says_its_damping_is_replaced():
    damped = vk.chain([1.0, 1.0], [1.0, 1.0], [0.1, 0.1])
    r = response_explorer(damped, nt=21)
    assert "damping matrix C is replaced by modal damping" in r.readout.value
    assert "replaced" not in response_explorer(_two_dof(), nt=21).readout.value
    m = modes_explorer(damped)
    assert "undamped modes: the system's damping matrix C is not used" in m.readout.value
    np.testing.assert_allclose(m.modes.omega, vk.modes(damped.undamped()).omega, rtol=1e-14)
    assert "not used" not in modes_explorer(damped.undamped()).readout.value
