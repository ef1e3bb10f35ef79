"""Personal numbers, graded variants and the self-study mode of the homework exercises.

References and what is checked:

* every exercise module that declares ``draw`` gives, for 80 student ids, a reproducible
  variant with the keys of its default data; under that variant vibkit's own answer passes
  every part, and no catalogued mistake (a value) comes within 10x the part's tolerance of
  the right answer (the test's own loop, not the generator's); frequencies are distinct
  (spread >= 5 %, relative; a repeated frequency counts once);
* independent references on the variants: the equal 3-DOF chain's closed form (lambda^3 -
  5 lambda^2 + 6 lambda - 1 = 0, np.roots) for exercises 02 and 05's system, the
  tridiagonal K of exercise 01 typed from the springs, the freight cars' 0, sqrt(k/m),
  sqrt(3k/m); the checker's tolerance (2e-3 relative) is the acceptance bound;
* graded variants show no entry-by-entry report, refuse the registry, hints and solutions;
  their notebooks carry the student's data and no solution text or answer;
* self-study: hints grow by one per call; the solution opens after SOLUTION_AFTER failed
  checks, with the solved notebook's code.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from vibkit import exercises as vx
from vibkit.errors import ModelError, OptionError, ParameterError
from vibkit.exercise_data import exercises, module, registry, selfstudy
from vibkit.exercise_data.student import notebook_exercise, personalise, read_roster
from vibkit.exercise_data.variants import Picker, Variant, draw, spread, using

EX_DIR = Path(__file__).resolve().parents[1] / "exercises"
IDS = [f"s{i:03d}" for i in range(80)]
VARIED = [ex for ex in exercises() if hasattr(module(ex), "draw")]


@pytest.fixture(autouse=True)
def _clean_kernel_state():
    """Each test starts with no variant active and no self-study state."""
    yield
    for ex in exercises():
        vx.given(ex)
    selfstudy.reset()


def test_the_first_seven_exercises_have_personal_numbers():
    assert {"ex01", "ex02", "ex03", "ex04", "ex05", "ex06", "ex07"} <= set(VARIED)


@pytest.mark.parametrize("ex", VARIED)
def test_variants_are_well_posed_and_keep_the_mistakes_apart(ex):
    """25 ids per exercise here; 55 more in the slow test below."""
    _variants_apart(ex, IDS[:25])


@pytest.mark.slow
@pytest.mark.parametrize("ex", VARIED)
def test_variants_of_80_ids(ex):
    """Ids 25-79: with the 25 above, 80 students (a course) per exercise; every draw is also
    checked when it is made (draw rejects what would break these checks), and 200 ids took
    2 min per heavy exercise on two cores."""
    _variants_apart(ex, IDS[25:80])


def _variants_apart(ex, ids):
    mod = module(ex)
    default = vx.given(ex)
    parts = [p for p in registry().values() if p.exercise == ex]
    seen = set()
    for sid in ids:
        g = draw(mod, sid)
        assert g == draw(mod, sid) and set(g) == set(default)
        seen.add(json.dumps(g, sort_keys=True))
        with using(Variant(ex, g, sid, graded=True)):
            for p in parts:
                e = p.expected()
                answer = {"ex04.why_D": "b"}.get(p.id, e)
                assert p.check(answer).correct, (sid, p.id)
                if p.kind in ("choice", "flags"):
                    continue
                e = np.asarray(e)
                for wrong, hint in p.mistakes():
                    if callable(wrong):
                        continue
                    w = np.asarray(wrong)
                    if w.shape != e.shape or p.kind == "modes":
                        continue
                    # separation 10x the tolerance, measured like the checker (max-norm
                    # relative to max|e|, entry by entry where the part compares so)
                    if p.periodic:     # angles: modulo 2 pi, relative to max(|e|, 1) rad
                        d = np.abs(np.angle(np.exp(1j * (w - e)))) / max(np.max(np.abs(e)), 1.0)
                    elif p.elementwise:
                        d = np.abs(w - e) / (np.abs(e) + 1e-12 * np.max(np.abs(e)))
                    else:
                        d = np.abs(w - e) / np.max(np.abs(e))
                    assert np.max(d) > 10 * p.rtol, (sid, p.id, hint)
                if p.kind == "frequencies" and e.dtype != object:   # not a model (ex08's frame)
                    w = np.sort(np.asarray(e)[np.asarray(e) > 0])
                    # a repeated frequency (ex13's pair, equal to the eigensolver's rounding)
                    # counts once; distinct ones must be 5 % apart
                    w = w[np.r_[True, np.diff(w) > 1e-9 * w[1:]]]
                    assert spread(w) >= 0.05, (sid, p.id, w)
    assert len(seen) >= 0.95 * len(ids)          # (almost) all different data


def test_variants_against_closed_forms():
    lam = np.sort(np.roots([1.0, -5.0, 6.0, -1.0]).real)    # m omega^2 / k of the equal chain
    for sid in IDS[:50]:
        g = vx.given("ex02", student=sid)
        assert g != vx.given("ex02")
        vx.given("ex02", student=sid)
        assert vx.check("ex02.omega", np.sqrt(lam * g["k"] / g["m"])).correct
        g1 = vx.given("ex01", student=sid)
        k1, k2, k3 = g1["springs"]
        K = np.array([[k1 + k2, -k2, 0], [-k2, k2 + k3, -k3], [0, -k3, k3]])
        assert vx.check("ex01.K", K).correct
        x = np.array(g1["x"])
        assert vx.check("ex01.V", 0.5 * x @ K @ x).correct
        g4 = vx.given("ex04", student=sid)
        assert vx.check("ex04.omega", [0.0, np.sqrt(g4["k"] / g4["m"]), np.sqrt(3 * g4["k"] / g4["m"])]).correct
        g5 = vx.given("ex05", student=sid)
        w = np.sqrt(lam * g5["k"] / g5["m"])
        assert 1.15 * w[0] <= g5["Omega"] <= w[1] / 1.15


def test_picker_is_a_pure_function_of_exercise_and_id():
    a, b = Picker("ex02", "s1"), Picker("ex02", "s1")
    assert [a(0.0, 100.0, 0.5) for _ in range(5)] == [b(0.0, 100.0, 0.5) for _ in range(5)]
    c, d = Picker("ex03", "s1"), Picker("ex02", "s2")
    first = Picker("ex02", "s1")(0.0, 1e6, 1.0)
    assert first != c(0.0, 1e6, 1.0) and first != d(0.0, 1e6, 1.0)
    # the value of one draw is pinned: a change of the hash would change every student's data
    assert draw(module("ex02"), "s001") == {"m": 11.0, "k": 2100.0}


def test_bad_ids_rosters_and_draws_are_refused(tmp_path):
    for bad in ("", "a b", "../x", 7, "x" * 65):
        with pytest.raises(ParameterError, match="student id"):
            vx.given("ex02", student=bad)
    with pytest.raises(ParameterError, match="must have the keys"):
        vx.given("ex02", student="s1", data={"m": 1.0})
    with pytest.raises(ParameterError, match="pass student"):
        vx.given("ex02", data={"m": 1.0, "k": 2.0})
    roster = tmp_path / "r.csv"
    roster.write_text("student\ns1\n\ns2,extra\n", encoding="utf-8")
    assert read_roster(roster) == ["s1", "s2"]
    roster.write_text("s1\ns2\ns1\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="rows 1 and 3"):
        read_roster(roster)
    roster.write_text("s1\nbad id\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="row 2"):
        read_roster(roster)

    class Impossible:
        EXERCISE = "ex02"
        GIVEN = module("ex02").GIVEN
        PARTS = ()
        draw = staticmethod(lambda pick: {"m": pick(1.0, 2.0, 1.0), "k": 1.0})
        well_posed = staticmethod(lambda g: "never")

    with pytest.raises(ModelError, match=r"no well-posed variant .* \(last reason: never\)"):
        draw(Impossible, "s1")


def test_graded_variant_hides_what_would_locate_the_answer():
    vx.given("ex01", student="s007")
    fb = vx.check("ex01.M", np.diag([1.0, 2.0, 3.0]))
    assert fb.status == "incorrect" and "entries do not match" not in fb.message
    assert fb.hints[0] == "your M does not match"
    # a recognised mistake is still named (the hint is computed from the student's data)
    g = vx.given("ex01", student="s007")
    k1, k2, k3 = g["springs"]
    own = np.diag([k1, k2, k3]) + np.diag([-k2, -k3], 1) + np.diag([-k2, -k3], -1)
    assert "K[i, i] = k_i + k_(i+1)" in vx.check("ex01.K", own).message
    with pytest.raises(OptionError, match="not available while a graded variant"):
        registry()
    for helper in (vx.hint, vx.solution):
        with pytest.raises(OptionError, match="graded variant"):
            helper("ex01.K")
    with pytest.raises(OptionError, match="self-study version only"):
        vx.self_study("ex01", selfstudy.encode({}))
    vx.given("ex01")                                      # the single version again
    assert "entries do not match" in vx.check("ex01.M", np.diag([1.0, 2.0, 3.0])).message
    assert registry()


def assert_no_answer_in(text: str, part, given) -> None:
    """No expected answer of ``part`` (real and imaginary parts, 4 significant digits) appears
    in ``text``, except numbers that are given data themselves and answers that are integers
    up to rounding (a unit entry of a normalised vector is 1 - 2e-16 on some machines and
    prints as 1, which any text holds)."""
    for v in np.atleast_1d(np.asarray(part.expected(), dtype=complex)).ravel():
        for x in (v.real, v.imag):
            near_int = abs(x - round(x)) <= 1e-9 * max(1.0, abs(x))
            if abs(x) > 1e-9 and not near_int and not np.any(np.isclose(x, given, rtol=1e-12)):
                assert f"{x:.4g}" not in text, (part.id, x)


@pytest.mark.parametrize("path", sorted(EX_DIR.glob("0[1-7]_*.ipynb")), ids=lambda p: p.name)
def test_variant_notebooks_state_the_data_and_no_answer(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    ex = notebook_exercise(nb)
    out = personalise(nb, name=path.name, student="s042")
    text = json.dumps(out)
    g = draw(module(ex), "s042")
    assert f'vx.given(\\"{ex}\\", student=\\"s042\\", data={g!r}' in text.replace("'", "'")
    assert out["metadata"]["vibkit"] == {"exercise": ex, "student": "s042", "version": "graded"}
    assert "BEGIN SOLUTION" not in text and "self_study" not in text
    # no expected answer of this variant appears (each number to 4 significant digits),
    # except entries that are given data themselves (the masses on the diagonal of M)
    given = [float(v) for v in np.hstack([np.ravel(x) for x in g.values()
                                          if not isinstance(x, str)])]
    with using(Variant(ex, g, "s042", graded=True)):
        for p in registry().values():
            if p.exercise != ex or p.kind in ("choice", "flags"):
                continue
            assert_no_answer_in(text, p, given)
    with pytest.raises(ParameterError, match="never carries solutions"):
        personalise(nb, student="s042", self_study=True)


def test_self_study_hints_and_solution():
    nb = json.loads((EX_DIR / "02_eigenproblem.ipynb").read_text(encoding="utf-8"))
    out = personalise(nb, name="02", self_study=True)
    setup = next("".join(c["source"]) for c in out["cells"] if "vx.self_study(" in "".join(c["source"]))
    blob = re.search(r'solutions="([^"]+)"', setup).group(1)
    assert "BEGIN SOLUTION" not in json.dumps(out)
    vx.given("ex02")
    vx.self_study("ex02", blob)
    seen = []
    for _ in range(6):
        note = vx.hint("ex02.omega")
        seen.append(note.lines)
    assert [len(x) for x in seen[:3]] == [1, 2, 3]          # one more each call
    assert seen[0][0] == registry()["ex02.omega"].hint
    assert seen[-1] == seen[-2] and not vx.hint("ex02.omega").shown
    locked = vx.solution("ex02.omega")
    assert not locked.shown and "after 3 more failed check(s)" in locked.message
    for _ in range(selfstudy.SOLUTION_AFTER):
        assert not vx.check("ex02.omega", [1.0, 2.0, 3.0]).correct
    sol = vx.solution("ex02.omega")
    assert sol.shown and "np.linalg.eigvals(np.linalg.solve(M, K))" in sol.code
    assert "Part 1" in sol.lines[0] and "<pre>" in sol._repr_html_()
    # other parts stay locked; a notebook without self-study has no solutions at all
    assert not vx.solution("ex02.X_mass").shown
    selfstudy.reset()
    with pytest.raises(OptionError, match="self-study version"):
        vx.solution("ex02.omega")


def test_command_line_writes_one_set_per_student_and_a_self_study_set(tmp_path, capsys):
    roster = tmp_path / "roster.csv"
    roster.write_text("student\nanna\nben\n", encoding="utf-8")
    srcs = [str(EX_DIR / "01_chain_matrices.ipynb"), str(EX_DIR / "02_eigenproblem.ipynb")]
    assert vx.main(["student", *srcs, "-o", str(tmp_path / "out"), "--roster", str(roster)]) == 0
    assert "wrote 4 notebooks for 2 students" in capsys.readouterr().out
    data = {}
    for sid in ("anna", "ben"):
        text = (tmp_path / "out" / sid / "02_eigenproblem.ipynb").read_text(encoding="utf-8")
        assert f'student=\\"{sid}\\"' in text and "BEGIN SOLUTION" not in text
        data[sid] = re.search(r"data=(\{[^}]*\})", text).group(1)
    assert data["anna"] != data["ben"]
    # without a roster: today's single version, no student, no solutions
    assert vx.main(["student", srcs[1], "-o", str(tmp_path / "one")]) == 0
    one = json.loads((tmp_path / "one" / "02_eigenproblem.ipynb").read_text(encoding="utf-8"))
    assert one["metadata"]["vibkit"]["version"] == "single" and "student=" not in json.dumps(one)
    assert vx.main(["student", srcs[1], "-o", str(tmp_path / "self"), "--self-study"]) == 0
    assert "vx.self_study(" in (tmp_path / "self" / "02_eigenproblem.ipynb").read_text(encoding="utf-8")
    assert vx.main(["student", srcs[1], "-o", str(tmp_path / "x"), "--self-study", "--roster",
                    str(roster)]) == 1
    assert "exclude each other" in capsys.readouterr().err
