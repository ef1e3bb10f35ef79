"""Modal steady-state harmonic response (vibkit.mstmm.modal_harmonic) against exact ones.

References: (1) a lumped chain with a wall damper: the exact extended-transfer-matrix steady
state (``tm.steady_state``) and the classic ``(K - W^2 M + i W C)^{-1} F`` of the FEM matrices
(vibkit.fem: exact for lumped chains); with all modes and the full damping matrix the modal
solution is exact (1e-12: a 3 x 3 complex solve, measured 1e-15), the diagonal treatment
differs by 7-32 %; (2) a cantilever, the outer half with c = 0.8 N s/m^2 and a tip damper,
against the FEM harmonic solve with the consistent damping matrix (32 elements per member):
modal truncation of a point force, measured 1.9e-6 (W = 2) and 2.9e-5 (W = 10) with 24 modes,
tolerance 3e-4; (3) one mass on a spring: Rayleigh and modal ratios in closed form (1e-13).
Measured with OPENBLAS_NUM_THREADS=1 and the default: the same digits.
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import fem
from vibkit import mstmm as tm
from vibkit.errors import OptionError, ParameterError


def _wall_chain():
    return tm.Chain([tm.Spring(k=2.0, c=0.6), tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=1.5),
                     tm.Spring(k=1.0), tm.LumpedMass(m=1.0)], kind="longitudinal")


@pytest.mark.parametrize("W", [0.5, 1.0, 1.7])
def test_wall_damper_full_coupling_is_exact_and_diagonal_is_not(W):
    c = _wall_chain()
    ld = [tm.PointLoad(at=6, F=1.0)]
    ex = complex(tm.steady_state(c, W, loads=ld).X[-1])
    md = fem.from_chain(c)
    cl = md.point_displacements(np.linalg.solve(md.K - W**2 * md.M + 1j * W * md.C, md.load_vector(ld)))[-1, 0]
    assert abs(ex - cl) < 1e-12 * abs(cl)
    for d in ("external", {"kind": "operator", "members": {}, "coupling": "full"}):
        r = tm.modal_steady_state(c, W, loads=ld, damping=d)
        assert abs(complex(r.X[-1]) - cl) < 1e-12 * abs(cl), d
    r = tm.modal_steady_state(c, W, loads=ld, damping="diagonal")
    assert abs(complex(r.X[-1]) - cl) > 1e-2 * abs(cl)
    assert np.count_nonzero(r.damping_matrix - np.diag(np.diag(r.damping_matrix))) == 0


def _damped_cantilever(rho):
    return tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.Beam(EI=1.0, rhoA=rho, L=0.5),
                     tm.GroundSpring(k=0.0, c=0.3)])


def test_distributed_damping_steady_state_matches_fem():
    """Sweep W = 2, 10 rad/s: modal (24 modes, full coupling) vs the FEM harmonic solve, and
    without the distributed part vs the exact steady_state (lumped damper only), 3e-4."""
    ch = _damped_cantilever(1.0)
    ld = [tm.PointLoad(at=2, F=1.0)]
    W = np.array([2.0, 10.0])
    md = fem.from_chain(ch, elements_per_member=32)
    Cf = md.C + (fem.from_chain(_damped_cantilever(1.8), elements_per_member=32).M - md.M)
    ref = np.array([md.point_displacements(np.linalg.solve(md.K - w**2 * md.M + 1j * w * Cf,
                                                             md.load_vector(ld)))[2, 0] for w in W])
    r = tm.modal_steady_state(ch, W, loads=ld, n_modes=24,
                              damping={"kind": "operator", "members": {1: 0.8}, "coupling": "full"})
    assert r.Y.shape == (4, 2) and r.q.shape == (24, 2)            # 4 points, 2 frequencies
    assert np.all(np.abs(r.Y[2] - ref) < 3e-4 * np.abs(ref))
    lumped = tm.modal_steady_state(ch, W, loads=ld, n_modes=24,
                                   damping={"kind": "operator", "members": {}, "coupling": "full"})
    ex = tm.steady_state(ch, W, loads=ld).Y[2]
    assert np.all(np.abs(lumped.Y[2] - ex) < 3e-4 * np.abs(ex))
    # inside a member: at(element, x) with the trailing frequency axis
    assert r.at(1, np.array([0.5])).shape == (4, 1, 2)
    assert np.allclose(r.at(1, np.array([0.5]))[0, 0], r.Y[2], rtol=1e-12, atol=0)


def test_rayleigh_and_modal_ratios_on_one_mass():
    """One mass m = 2 on k = 8 (omega = 2): X = F / (k - m W^2 + i W m c_1), c_1 = a + b w^2 or
    2 zeta w (unit modal mass), 1e-13."""
    c = tm.Chain([tm.Spring(k=8.0), tm.LumpedMass(m=2.0)], kind="longitudinal")
    ld = [tm.PointLoad(at=2, F=1.0 + 0.5j)]
    for d, c1 in (({"kind": "rayleigh", "alpha": 0.1, "beta": 0.02}, 0.1 + 0.02 * 4.0),
                  ({"kind": "modal", "zeta": 0.05}, 2 * 0.05 * 2.0)):
        for W in (0.0, 1.3, 2.0, 5.0):
            ref = (1.0 + 0.5j) / (8.0 - 2.0 * W**2 + 1j * W * 2.0 * c1)
            r = tm.modal_steady_state(c, W, loads=ld, damping=d)
            assert abs(complex(r.X[-1]) - ref) < 1e-13 * abs(ref), (d, W)


def test_bad_input_and_resonance():
    c = tm.Chain([tm.Spring(k=8.0), tm.LumpedMass(m=2.0)], kind="longitudinal")
    ld = [tm.PointLoad(at=2, F=1.0)]
    with pytest.raises(ParameterError, match="natural frequency of mode 0"):
        tm.modal_steady_state(c, 2.0, loads=ld)
    with pytest.raises(ParameterError, match="callable of t"):
        tm.modal_steady_state(c, 1.0, loads=[tm.PointLoad(at=2, F=lambda t: 1.0)])
    with pytest.raises(ParameterError, match="Omega must be a real frequency"):
        tm.modal_steady_state(c, 1.0 + 1j, loads=ld)
    with pytest.raises(OptionError, match="damping"):
        tm.modal_steady_state(c, 1.0, loads=ld, damping="viscous")
    with pytest.raises(ParameterError, match="LumpedMass, not a Beam"):
        tm.modal_steady_state(c, 1.0, loads=ld,
                              damping={"kind": "operator", "members": {1: 0.1}, "coupling": "full"})
    # an undamped mode that the load does not excite is not a resonance: the symmetric mode of
    # two equal masses loaded antisymmetrically at its frequency
    c2 = tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0), tm.Spring(k=1.0), tm.LumpedMass(m=1.0),
                   tm.Spring(k=1.0)], kind="longitudinal", right="clamped")
    w1 = float(tm.modes(c2).omega[0])
    r = tm.modal_steady_state(c2, w1, loads=[tm.PointLoad(at=2, F=1.0), tm.PointLoad(at=4, F=-1.0)])
    assert np.all(np.isfinite(r.states)) and abs(r.q[0]) == 0.0


_FULL = {"kind": "operator", "members": {}, "coupling": "full"}
_NON_PROPORTIONAL = {
    # (chain, loads, response point): one damper somewhere, so C_kp is full
    "cantilever, tip mass and tip damper": (
        lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0), tm.LumpedMass(m=0.2), tm.GroundSpring(k=0.0, c=0.1)]),
        [tm.PointLoad(at=3, F=1.0)], 3),
    "pinned-pinned, damper to ground inside the span": (
        lambda: tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=0.4), tm.GroundSpring(k=0.0, c=0.5),
                          tm.Beam(EI=2.0, rhoA=1.0, L=0.6)], left="pinned", right="pinned"),
        [tm.PointLoad(at=2, F=1.0)], 2),
    "cantilever with a damped hinge and a damped tip spring": (
        lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.5), tm.RotationalSpring(k=20.0, c=0.05),
                          tm.Beam(EI=1.0, rhoA=2.0, L=0.5), tm.GroundSpring(k=3.0, c=0.2)]),
        [tm.PointLoad(at=4, F=1.0)], 4),
}


@pytest.mark.parametrize("case", sorted(_NON_PROPORTIONAL))
@pytest.mark.parametrize("W", [2.0, 10.0, 30.0])
def test_full_coupling_converges_with_modes_and_diagonal_stays_off(case, W):
    """Reference: the exact extended-transfer-matrix steady state (tm.steady_state, itself
    checked against FEM and the classic solve above).  With the full C_kp the error is modal
    truncation only: a point force excites mode k by V^k(x) and the response has V^k(x)^2 /
    omega_k^2 ~ k^-4, so the tail falls like n^-3 or faster (a factor 8 or more per doubling; measured 4.9 to 31
    over 4 -> 8 -> 16 -> 32 modes, asserted > 2) and is below 1e-4 at 32 modes (measured 7.3e-5 at
    most).  With C diagonal the error settles on the dropped coupling (measured 6e-4 to 0.13 at
    32 modes, changing by at most 18 % from 16 to 32 modes, asserted 25 %) above 5 times the
    full-coupling one (measured 11 at least)."""
    make, loads, point = _NON_PROPORTIONAL[case]
    chain = make()
    exact = complex(tm.steady_state(chain, W, loads=loads).Y[point])

    def error(n, damping):
        z = complex(tm.modal_steady_state(chain, W, loads=loads, n_modes=n, damping=damping).Y[point])
        return abs(z - exact) / abs(exact)

    full = [error(n, _FULL) for n in (4, 8, 16, 32)]
    assert all(b < a / 2 for a, b in zip(full, full[1:])), full
    assert full[-1] < 1e-4
    diag16, diag32 = error(16, "diagonal"), error(32, "diagonal")
    assert abs(diag32 - diag16) < 0.25 * diag32 and diag32 > 5 * full[-1]
