"""The MSTMM exercises 09-12: expected answers against independent references, right answers
accepted, typical mistakes (built as a student would make them) given their hint.

References (none of them the MSTMM solver the part exercises):

* ex09 (augmented eigenvectors): a finite-element model of the same system (Hermite beam
  elements, consistent mass, 32 elements: h^4 convergence, measured deviations <= 1e-7), an own
  Gauss rule of 60 points (the module uses 40), the Rayleigh quotient K_k / M_k = omega_k^2;
* ex10 (static two-span beam): the three-moment equation (Clapeyron) and superposition of
  the simply supported span's closed forms; FEM with Hermite elements (exact at the nodes);
* exercises 11 and 12: tests/test_exercises_mstmm_response.py (the personal numbers of all
  four are checked here).

Every catalogued value mistake is also checked generically in tests/test_exercises.py.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import vibkit as vk
from vibkit import exercises as vx
from vibkit import fem
from vibkit import mstmm as tm
from vibkit.exercise_data import module as _module
from vibkit.exercise_data.student import personalise
from vibkit.exercise_data.variants import Variant, draw, using

from test_exercises_variants import assert_no_answer_in  # the shared check of no answer in a sheet


def _status(fb, status, pattern=None):
    assert fb.status == status, fb.message
    if pattern is not None:
        assert re.search(pattern, fb.message), fb.message
    return fb


def _gauss(L, n=60):
    xg, wg = np.polynomial.legendre.leggauss(n)
    return 0.5 * (xg + 1) * L, 0.5 * L * wg


# ======================================================================= exercise 09
G9 = vx.given("ex09")


def _ex09_chain(*, split=False, k=None):
    g = G9
    half = [tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"] / 2)] * 2
    beam = half if split else [tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"])]
    return tm.Chain([tm.Spring(k=g["k"] if k is None else k), tm.LumpedMass(m=g["m"]), *beam],
                    left="clamped", right="free")


def _ex09_fem(n=32):
    """FEM of the system with the beam in two halves (a node at L/2): frequencies, the tip-
    scaled first three modes at the points (clamp, carriage, root, L/2, tip), M_k and K_k."""
    model = fem.from_chain(_ex09_chain(split=True), elements_per_member=n)
    md = vk.modes(model.system)
    Y = model.point_displacements(md.shapes[:, :3])[:, 0, :]
    S = md.shapes[:, :3] / Y[-1]
    M, K = model.system.M, model.system.K
    return md.omega[:3], Y / Y[-1], np.diag(S.T @ M @ S), np.diag(S.T @ K @ S)


def _ex09_modes():
    am = tm.modes(_ex09_chain(), n=3)
    return am, [v.scaled(1 / v.points[-1, 0]) for v in am]


def _ex09_products(scaled, *, carriage=True, beam=True, rhoA=None):
    """<M V^k, V^p> with an own 60-point Gauss rule (the module uses 40)."""
    g = G9
    x, w = _gauss(g["L"])
    Ym = np.array([v.points[1, 0] for v in scaled])
    Yx = np.array([v.at(2, x)[0] for v in scaled])
    rho = g["rhoA"] if rhoA is None else rhoA
    return carriage * g["m"] * np.outer(Ym, Ym) + beam * (Yx * rho * w) @ Yx.T


def _ex09_stiffness(scaled, *, spring=True, beam=True):
    g = G9
    x, w = _gauss(g["L"])
    Ym = np.array([v.points[1, 0] for v in scaled])
    Mx = np.array([v.at(2, x)[2] for v in scaled])
    return np.diag(spring * g["k"] * np.outer(Ym, Ym) + beam * (Mx * w / g["EI"]) @ Mx.T)


def test_ex09_frequencies_against_fem():
    w_fem, *_ = _ex09_fem()
    am, _ = _ex09_modes()
    # reference: FEM, 32 Hermite elements, error ~h^4 from above (measured <= 3.4e-7 on mode
    # 3; 16 elements give 5.5e-6, so the order is 16 per halving); rtol 1e-5: 30x headroom
    assert np.all(w_fem >= am.omega) and np.allclose(w_fem, am.omega, rtol=1e-5, atol=0)
    _status(vx.check("ex09.omega", w_fem), "correct", "none is missed")
    _status(vx.check("ex09.omega", w_fem.round(3)), "correct")              # typed from a printout
    _status(vx.check("ex09.omega", w_fem / (2 * np.pi)), "incorrect", "Hz")
    _status(vx.check("ex09.omega", w_fem**2), "incorrect", r"omega\^2")


def test_ex09_frequency_mistakes_from_slipped_chains():
    g = G9
    beam = tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L"])
    cantilever = tm.modes(tm.Chain([beam]), n=3).omega
    # reference for the cantilever slip: beta_r L = 1.875104, 4.694091, 7.854757 (textbook)
    s = np.sqrt(g["EI"] / (g["rhoA"] * g["L"] ** 4))
    assert np.allclose(cantilever, np.array([1.875104, 4.694091, 7.854757]) ** 2 * s, rtol=1e-6)
    _status(vx.check("ex09.omega", cantilever), "incorrect", "plain cantilever")
    no_mass = tm.modes(tm.Chain([tm.Spring(k=g["k"]), beam]), n=3).omega
    _status(vx.check("ex09.omega", no_mass), "incorrect", "carriage mass is missing")
    rotating = tm.modes(tm.Chain([tm.GroundSpring(k=g["k"]), tm.LumpedMass(m=g["m"]), beam],
                                 left="free"), n=3).omega
    assert rotating[0] == 0.0          # the carriage can rotate: a rigid-body mode
    _status(vx.check("ex09.omega", rotating), "incorrect", "carriage may rotate")
    # a very stiff spring: the carriage stops, the beam is a cantilever (limit, rtol 1e-4)
    stiff = tm.modes(_ex09_chain(k=1e12), n=3).omega
    assert np.allclose(stiff, cantilever, rtol=1e-4)


def test_ex09_augmented_eigenvector_against_fem():
    _, Y, _, _ = _ex09_fem()
    V1 = Y[[1, 3, 4], 0]           # carriage, L/2, tip of mode 1 (tip = 1)
    # FEM nodal values of mode 1 (measured 8e-10 from MSTMM at 32 elements); checker 2e-3
    assert np.allclose(V1, vx._part("ex09.V1").expected(), rtol=1e-7, atol=0)
    _status(vx.check("ex09.V1", V1), "correct")
    _status(vx.check("ex09.V1", Y[[1, 3, 4], 1]), "incorrect", "that is mode 2")
    _status(vx.check("ex09.V1", Y[[0, 3, 4], 0]), "incorrect", r"point 1.*point 0 is the clamp")
    am, _ = _ex09_modes()
    v = am[0]                      # unit modal mass, not tip-scaled
    raw = np.array([v.body(1)[0], *v.body(2)(np.array([G9["L"] / 2, G9["L"]]))])
    _status(vx.check("ex09.V1", raw), "incorrect", r"other scaling: divide .* tip deflection")
    _status(vx.check("ex09.V1", -V1), "incorrect", "last entry is 1")     # tip -1


def test_ex09_mass_products_against_fem_and_own_quadrature():
    am, scaled = _ex09_modes()
    Mkp = _ex09_products(scaled)
    _, _, Mk_fem, _ = _ex09_fem()
    # FEM modal masses Phi^T M Phi of the tip-scaled modes, 32 elements (measured 1e-7
    # relative on mode 3, h^4); rtol 2e-6: 20x headroom
    assert np.allclose(np.diag(Mkp), Mk_fem, rtol=2e-6, atol=0)
    d = np.sqrt(np.diag(Mkp))
    # orthogonality theorem: the normalised off-diagonals are rounding (measured 3e-16)
    assert np.max(np.abs(Mkp / np.outer(d, d) - np.eye(3))) < 1e-12
    _status(vx.check("ex09.Mkp", Mkp), "correct", "orthogonal")
    for kw, pattern in [(dict(carriage=False), "carriage is missing from the operator"),
                        (dict(beam=False), "only the carriage's term"),
                        (dict(rhoA=1.0), "mass per length")]:
        _status(vx.check("ex09.Mkp", _ex09_products(scaled, **kw)), "incorrect", pattern)
    unit = _ex09_products(list(am))
    assert np.allclose(unit, np.eye(3), atol=1e-12)
    _status(vx.check("ex09.Mkp", unit), "incorrect", "unit-modal-mass vectors")
    g = G9
    x, w = _gauss(g["L"])
    Ym = np.array([v.points[1, 0] for v in scaled])
    Mx = np.array([v.at(2, x)[2] for v in scaled])
    Kkp = g["k"] * np.outer(Ym, Ym) + (Mx * w / g["EI"]) @ Mx.T
    _status(vx.check("ex09.Mkp", Kkp), "incorrect", "stiffness products")


def test_ex09_generalised_stiffness_against_rayleigh_and_fem():
    am, scaled = _ex09_modes()
    Kk = _ex09_stiffness(scaled)
    _, _, Mk_fem, Kk_fem = _ex09_fem()
    # Rayleigh quotient of an eigenvector: K_k = omega_k^2 M_k (rtol 1e-10: polished roots,
    # 60-point rule exact to rounding for beta L < 5; measured 2e-15)
    assert np.allclose(Kk, am.omega**2 * np.diag(_ex09_products(scaled)), rtol=1e-10, atol=0)
    # FEM Phi^T K Phi of the tip-scaled modes (measured 5e-8 relative, h^4), rtol 1e-6
    assert np.allclose(Kk, Kk_fem, rtol=1e-6, atol=0)
    _status(vx.check("ex09.Kk", Kk_fem), "correct", "Rayleigh quotient")
    _status(vx.check("ex09.Kk", _ex09_stiffness(scaled, spring=False)), "incorrect",
            "spring stores")
    _status(vx.check("ex09.Kk", _ex09_stiffness(scaled, beam=False)), "incorrect", "bending energy")
    _status(vx.check("ex09.Kk", am.omega**2), "incorrect", "Rayleigh quotients")
    _status(vx.check("ex09.Kk", Mk_fem), "incorrect", "modal masses")
    x, w = _gauss(G9["L"])
    Mx = np.array([v.at(2, x)[2] for v in scaled])
    Ym = np.array([v.points[1, 0] for v in scaled])
    times = G9["k"] * Ym**2 + (Mx**2 * w * G9["EI"]).sum(1)
    _status(vx.check("ex09.Kk", times), "incorrect", "you multiplied")


def test_ex09_parts_and_placeholders():
    assert vx.exercise_ids("ex09") == ("ex09.omega", "ex09.V1", "ex09.Mkp", "ex09.Kk")
    for pid in vx.exercise_ids("ex09"):
        _status(vx.check(pid, ...), "unanswered")
        n = sum(1 for _ in vx._part(pid).mistakes())
        assert n >= 2, pid                    # two or more recognised mistakes per part
    _status(vx.check("ex09.Mkp", np.eye(2)), "invalid", r"shape \(3, 3\)")


# ======================================================================= exercise 10
G10 = vx.given("ex10")


def _ex10_closed_form():
    """Three-moment equation (M_A = M_C = 0, one EI) and statics of each span: M_B, the
    reactions, the mid-span deflections (simply supported span under q plus the end moment
    M_B: -5 q L^4 / 384 EI - M_B L^2 / 16 EI) and the largest deflection of span 1 (root of
    Y'(x) = 0 of EI Y = R_A x^3/6 - q x^4/24 + C1 x, Y(L1) = 0)."""
    g = G10
    q, EI, L1, L2 = g["q"], g["EI"], g["L1"], g["L2"]
    MB = -q * (L1**3 + L2**3) / (8 * (L1 + L2))
    RA, RC = q * L1 / 2 + MB / L1, q * L2 / 2 + MB / L2
    R = np.array([RA, q * (L1 + L2) - RA - RC, RC])
    L = np.array([L1, L2])
    Y_mid = -5 * q * L**4 / (384 * EI) - MB * L**2 / (16 * EI)
    C1 = -(RA * L1**2 / 6 - q * L1**3 / 24)
    roots = np.roots([-q / 6, RA / 2, 0.0, C1])            # EI Y'(x) = 0
    x = float(next(r.real for r in roots if abs(r.imag) < 1e-12 and 0 < r.real < L1))
    Y = (RA * x**3 / 6 - q * x**4 / 24 + C1 * x) / EI
    return R, MB, Y_mid, np.array([x, Y])


def _ex10_beam(support=True, right="pinned"):
    g = G10
    mid = [tm.Support()] if support else []
    return tm.Chain([tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L1"]), *mid,
                     tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L2"])], left="pinned", right=right)


def _ex10_loads(support=True):
    return [tm.UniformLoad(element=0, q=-G10["q"]),
            tm.UniformLoad(element=2 if support else 1, q=-G10["q"])]


def test_ex10_expected_answers_against_three_moment_equation():
    R, MB, Y_mid, largest = _ex10_closed_form()
    # the banded static solve agrees with the closed forms to rounding (measured 4e-16);
    # rtol 1e-10
    assert np.allclose(vx._part("ex10.reactions").expected(), R, rtol=1e-10, atol=0)
    assert abs(vx._part("ex10.M_B").expected() - MB) < 1e-10 * abs(MB)
    assert np.allclose(vx._part("ex10.Y_mid").expected(), Y_mid, rtol=1e-10, atol=0)
    # the sampled minimum: x on a grid of L1/4000 = 1 mm (half a step: 1.3e-4 relative of
    # x), Y at a flat minimum (error ~ Y'' dx^2, 1e-7 relative)
    e = vx._part("ex10.largest").expected()
    assert abs(e[0] - largest[0]) <= 0.5 * G10["L1"] / (G10["n_grid"] - 1) + 1e-12
    assert abs(e[1] / largest[1] - 1) < 1e-6
    _status(vx.check("ex10.reactions", R), "correct", "indeterminate")
    _status(vx.check("ex10.M_B", MB), "correct", "hogs")
    _status(vx.check("ex10.Y_mid", Y_mid), "correct")
    _status(vx.check("ex10.largest", largest), "correct", "Closer to A")      # exact extremum


def test_ex10_against_fem():
    """FEM with Hermite elements and consistent loads is exact at the nodes for uniform
    spans: the spans split at mid-span (nodes there), one element per half."""
    g = G10
    halves = [tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L1"] / 2)] * 2 + [tm.Support()] + \
        [tm.Beam(EI=g["EI"], rhoA=1.0, L=g["L2"] / 2)] * 2
    beam = tm.Chain(halves, left="pinned", right="pinned")
    loads = [tm.UniformLoad(element=j, q=-g["q"]) for j in (0, 1, 3, 4)]
    model = fem.from_chain(beam, elements_per_member=1)
    Y_fem = model.point_displacements(model.static(loads))[:, 0]     # A, mid 1, B, B, mid 2, C
    _, _, Y_mid, _ = _ex10_closed_form()
    # nodal exactness: rounding of the FEM solve only (measured 2e-16 relative); rtol 1e-10
    assert np.allclose(Y_fem[[1, 4]], Y_mid, rtol=1e-10, atol=0)
    assert np.all(np.abs(Y_fem[[0, 2, 3, 5]]) < 1e-10 * np.abs(Y_mid).max())
    _status(vx.check("ex10.Y_mid", Y_fem[[1, 4]]), "correct")
    # the split chain is the same beam for MSTMM too
    s = tm.static_response(beam, loads=loads)
    _status(vx.check("ex10.reactions", [r.force for r in s.reactions]), "correct")


def test_ex10_reaction_mistakes():
    g = G10
    q, L1, L2 = g["q"], g["L1"], g["L2"]
    R, *_ = _ex10_closed_form()
    _status(vx.check("ex10.reactions", [q * L1 / 2, q * (L1 + L2) / 2, q * L2 / 2]),
            "incorrect", "simply supported beam of its own")
    _status(vx.check("ex10.reactions", [3 * q * L1 / 8, 5 * q * L1 / 8 + 5 * q * L2 / 8,
                                        3 * q * L2 / 8]), "incorrect", "propped cantilever")
    # the support forgotten: one simply supported beam of L1 + L2
    s = tm.static_response(_ex10_beam(support=False), loads=_ex10_loads(support=False))
    _status(vx.check("ex10.reactions", [s.reactions[0].force, 0.0, s.reactions[1].force]),
            "incorrect", "support is missing")
    _status(vx.check("ex10.reactions", -R), "incorrect", "wrong sign")
    _status(vx.check("ex10.reactions", R / 1000), "incorrect", r"0\.001 times .*\(N\)")
    _status(vx.check("ex10.reactions", R[:2]), "invalid", r"shape \(3,\)")


def test_ex10_moment_and_deflection_mistakes():
    g = G10
    q, EI, L1, L2 = g["q"], g["EI"], g["L1"], g["L2"]
    _, MB, Y_mid, largest = _ex10_closed_form()
    for wrong, pattern in [(-q * L1**2 / 8, "EQUAL spans L1"), (-q * L2**2 / 8, "EQUAL spans L2"),
                           (q * L1**2 / 8, "simply supported span"), (0.0, "continuous over B"),
                           (-q * (L1**2 + L2**2) / 16, "averaging"), (-MB, "wrong sign")]:
        _status(vx.check("ex10.M_B", wrong), "incorrect", pattern)
    L = np.array([L1, L2])
    ss = -5 * q * L**4 / (384 * EI)
    _status(vx.check("ex10.Y_mid", ss), "incorrect", "simply supported span alone")
    _status(vx.check("ex10.Y_mid", ss + MB * L**2 / (16 * EI)), "incorrect", "lifts the middle")
    _status(vx.check("ex10.Y_mid", -q * L**4 / (192 * EI)), "incorrect", "propped cantilever")
    _status(vx.check("ex10.Y_mid", 1000 * Y_mid), "incorrect", r"1000 times .*\(m\)")
    _status(vx.check("ex10.Y_mid", -Y_mid), "incorrect", "wrong sign")
    # part (d): mid-span taken as the extremum, x from B, a coarse grid
    _status(vx.check("ex10.largest", [L1 / 2, Y_mid[0]]), "incorrect", "not at its middle")
    _status(vx.check("ex10.largest", [L1 - largest[0], largest[1]]), "incorrect",
            "not from the support B")
    s = tm.static_response(_ex10_beam(), loads=_ex10_loads())
    x = np.linspace(0.0, L1, 11)
    Y = s.at(0, x)[0]
    i = int(np.argmin(Y))
    assert abs(x[i] / largest[0] - 1) > 2e-3             # 0.4 m steps miss the extremum
    _status(vx.check("ex10.largest", [x[i], Y[i]]), "incorrect", "not precise enough")


def test_ex10_parts_and_placeholders():
    assert vx.exercise_ids("ex10") == ("ex10.reactions", "ex10.M_B", "ex10.Y_mid", "ex10.largest")
    for pid in vx.exercise_ids("ex10"):
        _status(vx.check(pid, ...), "unanswered")
        assert sum(1 for _ in vx._part(pid).mistakes()) >= 2, pid


# ======================================================================= personal numbers

MINE = ("ex09", "ex10", "ex11", "ex12")
NB = {"ex09": "09_augmented_eigenvectors.ipynb", "ex10": "10_continuous_beam.ipynb",
      "ex11": "11_steady_state_modal.ipynb", "ex12": "12_transient_damping.ipynb"}


@pytest.fixture
def _default_data():
    yield
    for ex in MINE:
        vx.given(ex)          # back to the single version


@pytest.mark.parametrize("ex", MINE)
def test_variants_pass_their_own_answers_and_declare_points(ex, _default_data):
    """A few ids per exercise (tests/test_exercises_variants.py loops over 200): reproducible
    draws with the default's keys, vibkit's answer correct under each, points and flagged
    calls declared, two or more recognised mistakes per part."""
    mod = _module(ex)
    for sid in ("s001", "s017", "s123"):
        g = draw(mod, sid)
        assert g == draw(mod, sid) and set(g) == set(vx.given(ex)) and g != vx.given(ex)
        with using(Variant(ex, g, sid, graded=True)):
            for p in mod.PARTS:
                answer = "b" if p.kind == "choice" else p.expected()
                assert p.check(answer).correct, (sid, p.id)
    for p in mod.PARTS:
        assert p.points > 0
        n = len(p.choices) - 1 if p.kind == "choice" else sum(1 for _ in p.mistakes())
        assert n >= 2, p.id


def test_ex10_variants_against_the_three_moment_equation(_default_data):
    for sid in [f"s{i:03d}" for i in range(20)]:
        g = vx.given("ex10", student=sid)
        q, EI, L1, L2 = g["q"], g["EI"], g["L1"], g["L2"]
        MB = -q * (L1**3 + L2**3) / (8 * (L1 + L2))
        RA, RC = q * L1 / 2 + MB / L1, q * L2 / 2 + MB / L2
        L = np.array([L1, L2])
        assert abs(L1 / L2 - 1) > 0.15                   # unequal spans in every variant
        assert vx.check("ex10.reactions", [RA, q * (L1 + L2) - RA - RC, RC]).correct, sid
        assert vx.check("ex10.M_B", MB).correct, sid
        assert vx.check("ex10.Y_mid", -5 * q * L**4 / (384 * EI) - MB * L**2 / (16 * EI)).correct
        # the equal-span formula is recognised as such in every variant
        assert "EQUAL spans" in vx.check("ex10.M_B", -q * L1**2 / 8).message


@pytest.mark.parametrize("ex", MINE)
def test_variant_notebooks_carry_the_data_and_no_answer(ex, _default_data):
    import json

    path = Path(__file__).resolve().parents[1] / "exercises" / NB[ex]
    nb = json.loads(path.read_text(encoding="utf-8"))
    out = personalise(nb, name=path.name, student="s042")
    text = json.dumps(out)
    g = draw(_module(ex), "s042")
    assert "BEGIN SOLUTION" not in text and out["metadata"]["vibkit"]["student"] == "s042"
    given = [float(v) for v in np.hstack([np.ravel(x) for x in g.values()])]
    with using(Variant(ex, g, "s042", graded=True)):
        for p in _module(ex).PARTS:
            if p.kind == "choice":
                continue
            assert_no_answer_in(text, p, given)


# ======================================================================= batch grading
_GRADE_EDITS = {
    ("ex10", "mistake"): [(r"M_B = float\(s\.M\[1\]\)", "M_B = -q * L1**2 / 8")],
    ("ex11", "flagged"): [(r"Y_tip = E_all\[0, 2\] \* M0 \+ E_all\[0, 3\] \* Q0 \+ E_all\[0, 4\]",
                           "Y_tip = complex(tm.steady_state(chain, Omega, loads=loads)"
                           ".Y[-1]).real")],
}


def _submission(folder, ex, sid, edits=()):
    """The solved notebook as student ``sid`` hands it in: the variant's data, no hidden
    tests, no outputs (what the grader re-runs)."""
    import json

    src = Path(__file__).resolve().parents[1] / "exercises" / NB[ex]
    nb = json.loads(src.read_text(encoding="utf-8"))
    g = draw(_module(ex), sid)
    applied = dict.fromkeys((old for old, _ in edits), 0)
    for cell in nb["cells"]:
        s = "".join(cell["source"])
        s = re.sub(r"### BEGIN HIDDEN TESTS.*?### END HIDDEN TESTS\n?", "", s, flags=re.S)
        s = s.replace(f'vx.given("{ex}")', f'vx.given("{ex}", student="{sid}", data={g!r})')
        for old, new in edits:
            s, n = re.subn(old, new, s)
            applied[old] += n
        cell["source"] = s
        if cell["cell_type"] == "code":
            cell["outputs"], cell["execution_count"] = [], None
    assert all(n == 1 for n in applied.values()), applied      # each edit applies once
    path = folder / sid / NB[ex]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(nb), encoding="utf-8")
    return path


@pytest.mark.slow
def test_graded_end_to_end(tmp_path, _default_data):
    """vibkit's grader on real submissions (one kernel each): the solved notebooks with each
    student's variant get full points; a typical mistake loses its part only; a part computed
    with its flagged call keeps its points and is flagged."""
    from vibkit.exercise_data.grading import grade_notebook

    for ex in MINE:
        r = grade_notebook(_submission(tmp_path, ex, "s001"), "s001", timeout=300)
        assert not r.reasons, r.reasons
        assert all(p.points == p.max_points and not p.flags for p in r.parts.values()), ex
    r = grade_notebook(_submission(tmp_path, "ex10", "s002", _GRADE_EDITS["ex10", "mistake"]),
                       "s002", timeout=300)
    assert [k for k, p in r.parts.items() if p.points < p.max_points] == ["ex10.M_B"]
    assert "EQUAL spans" in r.parts["ex10.M_B"].feedback.message
    r = grade_notebook(_submission(tmp_path, "ex11", "s003", _GRADE_EDITS["ex11", "flagged"]),
                       "s003", timeout=300)
    y = r.parts["ex11.Y_tip"]
    assert y.points == y.max_points and "vibkit.mstmm.steady_state" in " ".join(y.flags)
