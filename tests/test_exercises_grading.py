"""Batch grading (``vibkit-exercises grade``) of a scripted mini course on exercise 02.

Nine submissions built in tmp_path from the solved notebook, each with the personal numbers
of its student (vibkit-exercises' own variant data): right; typical mistakes (with the solved
notebook's stored "correct" outputs left in, which must not count); broken (a renamed
variable, a syntax error, a deleted check cell); an endless loop (short time limit); tampered
data; another student's variant; vk.modes used for omega (flagged); a corrupt file; reordered
cells.  The expected points are worked out by hand below from what each notebook computes;
the reference for "right" is the check itself on vibkit's answer for the student's data (the
closed form of the chain is tested in test_exercises_variants.py).
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest

from vibkit import exercises as vx
from vibkit.exercise_data import module, registry
from vibkit.exercise_data.grading import _answer, _candidates, _tainted
from vibkit.exercise_data.probe import plain
from vibkit.exercise_data.variants import draw

SRC = Path(__file__).resolve().parents[1] / "exercises" / "02_eigenproblem.ipynb"
PARTS = ["ex02.omega", "ex02.X_first", "ex02.X_mass", "ex02.XtKX"]


def _solved(sid, *, data=None, edits=(), keep_outputs=False):
    """The solved notebook as student ``sid`` would hand it in (hidden tests removed)."""
    nb = json.loads(SRC.read_text(encoding="utf-8"))
    g = draw(module("ex02"), sid) if data is None else data
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        src = re.sub(r"### BEGIN HIDDEN TESTS.*?### END HIDDEN TESTS\n?", "", src, flags=re.S)
        src = src.replace('vx.given("ex02")', f'vx.given("ex02", student="{sid}", data={g!r})')
        for old, new in edits:
            src = re.sub(old, new, src)
        cell["source"] = src
        if cell["cell_type"] == "code" and not keep_outputs:
            cell["outputs"], cell["execution_count"] = [], None
    return nb


def _write(folder: Path, sid: str, nb) -> None:
    (folder / sid).mkdir(parents=True)
    text = nb if isinstance(nb, str) else json.dumps(nb)
    (folder / sid / "02_eigenproblem.ipynb").write_text(text, encoding="utf-8")


def _course(folder: Path) -> None:
    _write(folder, "s01", _solved("s01"))
    _write(folder, "s02", _solved("s02", keep_outputs=True, edits=[
        (r"X_mass = X_first / np\.sqrt\(modal_mass\)", "X_mass = X_first / modal_mass"),
        (r"XtKX = X_mass\.T @ K @ X_mass", "XtKX = np.diag(omega)\nX_ok = X_first / np.sqrt(modal_mass)")]))
    broken = _solved("s03", edits=[(r"(?<![.\w])omega(?!\w)", "w"),
                                   (r"X_mass = X_first / np\.sqrt\(modal_mass\)", "X_mass = X_first / np.sqrt(modal_mass")])
    broken["cells"] = [c for c in broken["cells"] if 'vx.check("ex02.X_first"' not in "".join(c["source"])]
    _write(folder, "s03", broken)
    _write(folder, "s04", _solved("s04", edits=[(r"X_mass = \.\.\.  # YOUR CODE HERE", "while True:\n    pass")]))
    g5 = dict(draw(module("ex02"), "s05"))
    g5["m"] += 1.0
    _write(folder, "s05", _solved("s05", data=g5))
    _write(folder, "s06", _solved("s01"))
    _write(folder, "s07", _solved("s07", edits=[(r"omega = np\.sqrt\(lam\)", "omega = vk.modes(system).omega")]))
    _write(folder, "s08", "{this is not a notebook")
    shuffled = _solved("s09")
    cells = shuffled["cells"]
    i = next(k for k, c in enumerate(cells) if "X_mass = ...  # YOUR CODE HERE" in "".join(c["source"]))
    j = next(k for k, c in enumerate(cells) if "omega = ...  # YOUR CODE HERE" in "".join(c["source"]))
    cells.insert(j, cells.pop(i))
    _write(folder, "s09", shuffled)


#: points by hand: omega is worth 2 (ex02's data), the others 1.  s03 renamed omega to w (the
#: check call finds it) and broke X_mass (syntax error; XtKX then has no X_mass); s04 loops
#: in the X_mass cell; s05's edited m spoils every answer except the first-normalised modes,
#: which do not depend on m and k for this chain; s06 hands in s01's numbers; s09 runs the
#: X_mass cell before X_first exists.
EXPECTED = {"s01": [2, 1, 1, 1], "s02": [2, 1, 0, 0], "s03": [2, 1, 0, 0], "s04": [2, 1, 0, 0],
            "s05": [0, 1, 0, 0], "s06": [0, 1, 0, 0], "s07": [2, 1, 1, 1], "s08": [0, 0, 0, 0],
            "s09": [2, 1, 0, 0]}


@pytest.mark.slow
def test_mini_course_graded_end_to_end(tmp_path, capsys):
    subs = tmp_path / "subs"
    _course(subs)
    out = tmp_path / "grades.csv"
    assert vx.main(["grade", str(subs), "-o", str(out), "--jobs", "2", "--timeout", "20"]) == 0
    assert "grading [##############################] 9/9" in capsys.readouterr().err
    with out.open(encoding="utf-8") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    assert list(rows) == sorted(EXPECTED)
    for sid, pts in EXPECTED.items():
        assert [float(rows[sid][p]) for p in PARTS] == pts, (sid, rows[sid])
        assert float(rows[sid]["total"]) == sum(pts) and float(rows[sid]["max"]) == 5
    notes = {sid: rows[sid]["notes"] for sid in rows}
    assert notes["s01"] == "" and rows["s01"]["flagged"] == ""
    assert "SyntaxError" in notes["s03"] and "NameError" in notes["s03"]
    assert "time limit of 20 s" in notes["s04"]
    assert "tampered: the given data were edited (m = " in notes["s05"]
    assert "another student's variant: this notebook is s01's" in notes["s06"]
    assert rows["s07"]["flagged"] == "ex02.omega"
    assert "not a readable notebook" in notes["s08"]
    assert "NameError" in notes["s09"]
    # the feedback page gives the hints of the immediate feedback, for the student's data
    page = (tmp_path / "grades_feedback" / "s02.html").read_text(encoding="utf-8")
    from vibkit.exercise_data.ex02_eigen import _mass_shape_mistakes

    vx.given("ex02", student="s02")
    try:
        wrong, hint = _mass_shape_mistakes()[0]       # X_first / modal_mass, s02's slip
        fb = vx.check("ex02.X_mass", wrong)
    finally:
        vx.given("ex02")
    assert fb.status == "incorrect" and fb.hints == (hint,)
    assert fb._repr_html_() in page and "3 of 5 points" in page
    assert "computed with vibkit.modes (omega = vk.modes(system).omega)" in (
        tmp_path / "grades_feedback" / "s07.html").read_text(encoding="utf-8")


def test_answers_cross_the_kernel_boundary_as_plain_data():
    """What the probe sends is read back as the same answer (arrays, complex, dicts, strings,
    the placeholder, sympy symbols, a modal result, an unreadable object)."""
    import types

    import sympy as sp

    for value in (np.arange(6.0).reshape(2, 3), np.array([1 + 2j, 3.0]), 2.5, [1, 2],
                  {"static": True, "inertia": np.bool_(False)}, "b"):
        back = _answer(json.loads(json.dumps(plain(value))))
        if isinstance(value, dict):
            assert back == {"static": True, "inertia": False}
        elif isinstance(value, str):
            assert back == "b"
        else:
            assert np.array_equal(back, np.asarray(value))
    assert _answer(plain(...)) is None
    k = sp.Symbol("k")
    fb = vx.check("ex01.K", _answer(plain(sp.Matrix([[k, 0], [0, 1]]))))
    assert fb.status == "invalid" and "symbols k" in fb.message
    res = types.SimpleNamespace(omega=np.array([1.0, 2.0]), shapes=np.eye(2))
    assert np.array_equal(_answer(plain(res)).omega, [1.0, 2.0])
    assert vx.check("ex01.K", _answer(plain(lambda: 1))).status == "invalid"
    # model objects (an MSTMM chain) travel pickled, and come back only as vibkit classes
    import base64
    import os
    import pickle

    from vibkit import mstmm as tm

    chain = tm.Chain([tm.Spring(k=10.0), tm.LumpedMass(m=1.0)], left="clamped", right="free")
    back = _answer(json.loads(json.dumps(plain(chain))))
    assert np.allclose(tm.modes(back).omega, tm.modes(chain).omega, rtol=1e-14)

    class Evil:
        def __reduce__(self):
            return (os.system, ("echo owned",))

    evil = {"t": "pickle", "v": base64.b64encode(pickle.dumps(Evil())).decode()}
    assert type(_answer(evil)).__name__ == "unreadable UnpicklingError"


def test_renamed_answers_and_flag_attribution_by_reading_the_notebook():
    parts = [p for p in registry().values() if p.exercise == "ex02"]
    nb = {"cells": [{"cell_type": "code", "source": 'vx.check("ex02.omega", w)\nvx.check_all({"ex02.XtKX": G})'},
                    {"cell_type": "code", "source": "report = vx.check_all(answers)"},
                    {"cell_type": "code", "source": "def broken(:"}]}
    cand = _candidates(nb, parts)
    assert cand["ex02.omega"] == ["w", "answers['ex02.omega']", "omega"]
    assert cand["ex02.XtKX"][0] == "G"
    cells = [{"source": "res = vk.modes(system)\nw = res.omega"},
             {"source": "omega = np.sort(w)\nX = np.linalg.solve(K - omega[0] * M, f)"}]
    t = _tainted(cells, {cells[0]["source"]})
    assert {"res", "w", "omega"} <= t and "X" not in t      # a computation of one's own is not
    assert _tainted(cells, {"some other cell"}) is None


def _solved_variant(path: Path, sid: str) -> dict:
    """A solved notebook handed in by ``sid``: its own data, solutions kept, hidden tests
    (which assert the default data's textbook values) removed."""
    from vibkit.exercise_data.student import notebook_exercise

    nb = json.loads(path.read_text(encoding="utf-8"))
    ex = notebook_exercise(nb)
    g = draw(module(ex), sid)
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        src = re.sub(r"### BEGIN HIDDEN TESTS.*?### END HIDDEN TESTS\n?", "", src, flags=re.S)
        cell["source"] = src.replace(f'vx.given("{ex}")', f'vx.given("{ex}", student="{sid}", data={g!r})')
    return nb


@pytest.mark.slow
def test_every_solved_exercise_scores_full_marks_without_flags(tmp_path):
    """The intended solutions of exercises 01-08, each on a student's own numbers: every part
    gets its points, no part is flagged (no declared flagged call is what the solution does),
    nothing is reported."""
    from vibkit.exercise_data.grading import grade

    subs = tmp_path / "subs"
    paths = sorted((SRC.parent).glob("0[1-8]_*.ipynb"))
    for path in paths:
        (subs / "s123").mkdir(parents=True, exist_ok=True)
        (subs / "s123" / path.name).write_text(json.dumps(_solved_variant(path, "s123")), encoding="utf-8")
    (result,) = grade(subs, timeout=120, jobs=2, progress=None)
    assert len(result.notebooks) == len(paths)
    for nb in result.notebooks:
        assert nb.reasons == [], (nb.path, nb.reasons)
        for pid, pr in nb.parts.items():
            assert pr.points == pr.max_points == registry()[pid].points and not pr.flags, (pid, pr)
