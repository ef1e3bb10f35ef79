"""The exercises as nbgrader source notebooks, and courses graded by nbgrader and by
``vibkit-exercises grade`` with equal points.

The reference for every score is vibkit's own grader (tests/test_exercises_grading.py pins it
against points worked out by hand); nbgrader must give the same points per part, except where
the difference is stated and tested exactly (a renamed answer variable: nbgrader puts the
locked check cell back as written, so it names the original variable; vibkit's grader reads
the renamed one from the student's own check call).  Points are sums of whole part points, so
they are compared exactly.

nbgrader runs as ``python -m nbgrader`` in a course folder under tmp_path with Jupyter's
config, data and runtime folders and IPython's folder there too (nothing is written outside
tmp, nothing is fetched: HTTP proxies point to a closed port); this venv's bin comes first on PATH (nbgrader calls ``alembic``,
the kernelspec calls ``python``).
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbgrader.api import Gradebook
from nbgrader.nbgraderformat import MetadataValidator

from vibkit import exercises as vx
from vibkit.errors import ParameterError
from vibkit.exercise_data import module, registry
from vibkit.exercise_data.nbgrader_course import annotate, grade_id, metadata_problems
from vibkit.exercise_data.student import strip_notebook
from vibkit.exercise_data.variants import draw

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = sorted((ROOT / "exercises").glob("*.ipynb"))


# ---------------------------------------------------------------- the metadata
@pytest.mark.parametrize("path", EXERCISES, ids=[p.name for p in EXERCISES])
def test_every_exercise_notebook_carries_consistent_nbgrader_metadata(path):
    """What annotate writes is in the committed notebook (it changes nothing), nbgrader's own
    validator accepts it, and the test cells' points are the exercise data's Part.points."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    assert metadata_problems(nb, name=path.name) == []
    MetadataValidator().validate_nb(nbformat.reads(path.read_text(encoding="utf-8"), as_version=4))
    graded = {c["metadata"]["nbgrader"]["grade_id"]: c["metadata"]["nbgrader"]["points"]
              for c in nb["cells"] if c["metadata"].get("nbgrader", {}).get("grade")}
    ex = next(iter(graded)).split("_")[0]
    assert graded == {grade_id(pid): p.points for pid, p in registry().items() if p.exercise == ex}
    for c in nb["cells"]:
        meta = c["metadata"].get("nbgrader")
        if c["cell_type"] == "markdown":
            assert meta["locked"] and not meta["grade"] and not meta["solution"]
        elif "vx.given(" in "".join(c["source"]):
            assert meta is None          # a personal variant's numbers live there
        if meta is not None:
            assert meta["schema_version"] == 3


def test_annotate_is_idempotent_and_refuses_what_nbgrader_cannot_grade():
    nb = json.loads((ROOT / "exercises" / "02_eigenproblem.ipynb").read_text(encoding="utf-8"))
    bare = json.loads(json.dumps(nb))
    for c in bare["cells"]:
        c["metadata"].pop("nbgrader", None)
        c["source"] = re.sub(r"\n### BEGIN HIDDEN TESTS\nfrom vibkit.*?### END HIDDEN TESTS", "",
                             "".join(c["source"]), flags=re.S)
    once = annotate(bare, name="02")

    def cells(n):
        return [(c["metadata"], "".join(c["source"])) for c in n["cells"]]

    assert cells(once) == cells(nb) and annotate(once, name="02") == once
    # the student version keeps nothing of the hidden tests
    text = json.dumps(strip_notebook(once))
    assert "require" not in text and "HIDDEN" not in text
    cell = next(c for c in bare["cells"] if "".join(c["source"]).startswith('vx.check("ex02.omega"'))
    for bad, what in ((['vx.check("ex02.omega", omega)\nprint(1)'], "one vx.check"),
                      (['vx.check("ex02.nothing", omega)'], "not a part of ex02"),
                      (['vx.check("ex01.K", omega)'], "not a part of ex02")):
        cell["source"] = bad
        with pytest.raises(ParameterError, match=what):
            annotate(bare, name="02")
    with pytest.raises(ParameterError, match="no setup cell with vx.given"):
        annotate({"cells": [{"cell_type": "code", "source": "x = 1", "metadata": {}}]})
    with pytest.raises(ParameterError, match="must be a notebook"):
        annotate([1, 2])


def test_annotate_cli_check_and_course_layout(tmp_path, capsys):
    src = tmp_path / "02_eigenproblem.ipynb"
    nb = json.loads((ROOT / "exercises" / "02_eigenproblem.ipynb").read_text(encoding="utf-8"))
    nb["cells"][6]["metadata"].pop("nbgrader")
    src.write_text(json.dumps(nb), encoding="utf-8")
    assert vx.main(["nbgrader-annotate", "--check", str(src)]) == 1
    assert vx.main(["nbgrader-annotate", str(src)]) == 0
    assert vx.main(["nbgrader-annotate", "--check", str(src)]) == 0
    assert metadata_problems(json.loads(src.read_text(encoding="utf-8"))) == []
    course = tmp_path / "course"
    assert vx.main(["nbgrader-course", str(course), str(src)]) == 0
    assert (course / "source" / "ex02" / src.name).is_file()
    assert "c.ClearHiddenTests.enforce_metadata = False" in (course / "nbgrader_config.py").read_text()
    assert vx.main(["nbgrader-course", str(course), str(src)]) == 1          # no silent overwrite
    assert "exists" in capsys.readouterr().err
    assert vx.main(["nbgrader-course", str(course), str(src), "--force", "--assignment", "hw1"]) == 0
    assert (course / "source" / "hw1" / src.name).is_file()
    # bad input: a clear message, and nothing written
    other = tmp_path / "other"
    for args, what in ((["--assignment", "bad name"], "assignment must be a folder name"),
                       (["--timeout", "-1"], "timeout must be a positive number"),
                       ([str(tmp_path / "missing.ipynb")], "missing.ipynb is not a readable notebook")):
        assert vx.main(["nbgrader-course", str(other), str(src), *args]) == 1
        assert what in capsys.readouterr().err and not other.exists()
    assert vx.main(["nbgrader-annotate", str(tmp_path / "missing.ipynb")]) == 1
    assert "is not a readable notebook" in capsys.readouterr().err


def test_require_grades_with_the_submitters_numbers(tmp_path, monkeypatch, capsys):
    """The hidden test of a part: silent pass for a right answer, AssertionError with the
    immediate feedback's hint for a wrong one; under nbgrader's autograde (its environment
    variable, the autograded/<student>/<assignment>/ folder) the submitter's numbers count,
    as in vibkit-exercises grade.  Reference: the omega of vibkit's modal solver for those
    numbers (the chain's closed form is pinned in test_exercises_variants.py)."""
    import numpy as np

    import vibkit as vk
    from vibkit.exercise_data.nbgrader_course import require

    def omega(sid=None):
        g = vx.given("ex02") if sid is None else draw(module("ex02"), sid)
        return vk.modes(vk.models.three_dof_chain(g["m"], g["k"])).omega

    vx.given("ex02")
    require("ex02.omega", omega())                                 # the single version
    with pytest.raises(AssertionError, match="not right yet.*Solve det"):
        require("ex02.omega", 2 * np.pi * omega())
    with pytest.raises(ParameterError, match="part_id must be a part"):
        require("ex02.nothing", omega())
    try:
        vx.given("ex02", student="s01")
        require("ex02.omega", omega("s01"))                        # outside nbgrader: s01's
        folder = tmp_path / "autograded" / "s05" / "ex02"
        folder.mkdir(parents=True)
        monkeypatch.chdir(folder)
        monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
        capsys.readouterr()
        with pytest.raises(AssertionError, match="another student's variant: this notebook is s01's"):
            require("ex02.omega", omega("s01"))
        require("ex02.omega", omega("s05"))                        # s05's numbers count
        assert "graded with the data of s05" in capsys.readouterr().out
        monkeypatch.delenv("NBGRADER_EXECUTION")                   # not nbgrader: the notebook's
        require("ex02.omega", omega("s01"))
    finally:
        vx.given("ex02")


# ---------------------------------------------------------------- courses
def _env(tmp: Path) -> dict:
    env = dict(os.environ)
    for var, sub in (("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_DATA_DIR", "data"),
                     ("JUPYTER_RUNTIME_DIR", "runtime"), ("IPYTHONDIR", "ipython")):
        (tmp / "jupyter" / sub).mkdir(parents=True, exist_ok=True)
        env[var] = str(tmp / "jupyter" / sub)
    env.pop("JUPYTER_PATH", None)
    env.pop("JUPYTER_CONFIG_PATH", None)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    # nothing may be fetched: an HTTP(S) request through these proxies fails (the kernels talk
    # over local ZeroMQ sockets, which no proxy touches)
    for var in ("http_proxy", "https_proxy", "HTTP_PROXY", "HTTPS_PROXY"):
        env[var] = "http://127.0.0.1:9"
    return env


def _nbgrader(course: Path, env: dict, *args, wait: bool = True):
    cmd = [sys.executable, "-m", "nbgrader", *args]
    proc = subprocess.Popen(cmd, cwd=course, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    return _finish(proc) if wait else proc


def _finish(proc) -> str:
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out[-3000:]
    assert "| ERROR]" not in out, out[-3000:]
    return out


def _answered(sheet: dict, solved: dict, edits=()) -> dict:
    """A student's sheet with the work done: each solution cell gets the worked code of the
    solved notebook (markers removed), then ``edits`` (regex, replacement) apply to every
    code cell."""
    worked = {c["id"]: "".join(c["source"]) for c in solved["cells"]}
    nb = json.loads(json.dumps(sheet))
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        src = "".join(cell["source"])
        if (cell["metadata"].get("nbgrader") or {}).get("solution"):
            src = "\n".join(x for x in worked[cell["id"]].split("\n")
                            if x.strip() not in ("### BEGIN SOLUTION", "### END SOLUTION"))
        for old, new in edits:
            src = re.sub(old, new, src)
        cell["source"] = src
    return nb


def _sheets(tmp: Path, src: Path, ids) -> dict:
    """The personal sheets of ``ids`` as ``vibkit-exercises student --roster`` writes them."""
    roster = tmp / "roster.csv"
    roster.write_text("student\n" + "\n".join(ids) + "\n", encoding="utf-8")
    assert vx.main(["student", str(src), "-o", str(tmp / "sheets"), "--roster", str(roster)]) == 0
    return {sid: json.loads((tmp / "sheets" / sid / src.name).read_text(encoding="utf-8")) for sid in ids}


def _hand_in(subs: dict, name: str, vibkit_dir: Path, courses: list, assignment: str) -> None:
    """Each submission to vibkit (SUBMISSIONS/<id>/name) and to nbgrader
    (submitted/<id>/<assignment>/name of the course copy that grades that student)."""
    for i, (sid, nb) in enumerate(sorted(subs.items())):
        text = nb if isinstance(nb, str) else json.dumps(nb)
        for folder in (vibkit_dir / sid, courses[i % len(courses)] / "submitted" / sid / assignment):
            folder.mkdir(parents=True)
            (folder / name).write_text(text, encoding="utf-8")


def _vibkit_points(tmp: Path, subs_dir: Path, jobs: int) -> dict:
    out = tmp / "grades.csv"
    assert vx.main(["grade", str(subs_dir), "-o", str(out), "--jobs", str(jobs), "--timeout", "60",
                    "--quiet"]) == 0
    with out.open(encoding="utf-8") as fh:
        return {r["student"]: r for r in csv.DictReader(fh)}


def _nbgrader_points(course: Path, assignment: str, notebook: str) -> dict:
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gb:
        return {s.student.id: {g.name: g.score for g in s.notebooks[0].grades}
                for s in gb.find_assignment(assignment).submissions
                if s.notebooks and s.notebooks[0].name == notebook}


def _course(tmp: Path, src: Path, assignment: str, copies: int = 1):
    """An nbgrader course for ``src`` (vibkit-exercises nbgrader-course), its assignment
    generated; ``copies`` - 1 copies of it (database included) to autograde in parallel."""
    env = _env(tmp)
    course = tmp / "course"
    assert vx.main(["nbgrader-course", str(course), str(src), "--timeout", "60"]) == 0
    _nbgrader(course, env, "generate_assignment", assignment)
    out = [course]
    for i in range(1, copies):
        shutil.copytree(course, tmp / f"course{i}")
        out.append(tmp / f"course{i}")
    return env, out


@pytest.mark.slow
def test_nbgrader_generates_and_autogrades_three_submissions_like_vibkit(tmp_path):
    """Exercise 07 (MSTMM): release, then three submissions (all right; typical mistakes: the
    spring's transfer matrix with +1/k, the point matrices multiplied in the wrong order;
    broken: a syntax error and an exception) autograded by nbgrader and graded by vibkit."""
    src = ROOT / "exercises" / "07_transfer_matrix_chain.ipynb"
    env, (course,) = _course(tmp_path, src, "ex07")
    # the release is vibkit's student version (solution blocks out, placeholders kept, hidden
    # tests out), up to the blank line nbgrader's empty stub leaves
    release = json.loads((course / "release" / "ex07" / src.name).read_text(encoding="utf-8"))
    ours = strip_notebook(json.loads(src.read_text(encoding="utf-8")))

    def lines(c):
        return [x for x in "".join(c["source"]).split("\n") if x.strip()]

    assert [lines(c) for c in release["cells"]] == [lines(c) for c in ours["cells"]]
    solved = json.loads(src.read_text(encoding="utf-8"))
    sheets = _sheets(tmp_path, src, ["a01", "a02", "a03"])
    subs = {"a01": _answered(sheets["a01"], solved),
            "a02": _answered(sheets["a02"], solved, [(r"-1\.0 / k1", "1.0 / k1"),
                                                      (r"U_m2 @ U_k2 @ U_m1 @ U_k1", "U_k1 @ U_m1 @ U_k2 @ U_m2")]),
            "a03": _answered(sheets["a03"], solved, [(r"roots = \[\]", "roots = [)"),
                                                      (r"omega_all = beta_L", "omega_all = beta_l")])}
    _hand_in(subs, src.name, tmp_path / "subs", [course], "ex07")
    proc = _nbgrader(course, env, "autograde", "ex07", wait=False)
    ours_rows = _vibkit_points(tmp_path, tmp_path / "subs", 1)
    _finish(proc)
    theirs = _nbgrader_points(course, "ex07", src.stem)
    parts = [pid for pid, p in registry().items() if p.exercise == "ex07"]
    full = sum(registry()[p].points for p in parts)
    for sid in subs:
        assert {grade_id(p): float(ours_rows[sid][p]) for p in parts} == theirs[sid], sid
    assert float(ours_rows["a01"]["total"]) == full
    assert float(ours_rows["a02"]["total"]) < full and float(ours_rows["a03"]["total"]) < full
    assert ours_rows["a02"]["ex07.U_k1"] == "0" and ours_rows["a02"]["ex07.U_all"] == "0"
    assert ours_rows["a03"]["ex07.omega"] == "0" and "SyntaxError" in ours_rows["a03"]["notes"]


#: The 30-student course on exercise 02: who hands in what (regex edits of the worked code).
_SLIP_MASS = (r"X_mass = X_first / np\.sqrt\(modal_mass\)", "X_mass = X_first / modal_mass")
_SLIP_XTKX = (r"XtKX = X_mass\.T @ K @ X_mass", "XtKX = np.diag(omega)")
_SLIP_HZ = (r"omega = np\.sqrt\(lam\)", "omega = np.sqrt(lam) / (2 * np.pi)")
_SYNTAX = (r"X_mass = X_first / np\.sqrt\(modal_mass\)", "X_mass = X_first / np.sqrt(modal_mass")
_RAISE = (r"X_first = np\.ones\(\(3, 3\)\)", "X_first = np.ones((3, 3))\nraise RuntimeError('stuck')")
_RENAME = (r"(?<![.\w\"])omega(?![\w\"])", "w")
_FLAGGED = (r"omega = np\.sqrt\(lam\)", "omega = vk.modes(system).omega")
_TAMPER = (r"'m': ([0-9.]+)", lambda m: f"'m': {float(m.group(1)) + 1.0}")

PLAN = {**{f"s{i:02d}": ("right",) for i in range(1, 9)},
        "s09": ("slip", _SLIP_MASS), "s10": ("slip", _SLIP_MASS), "s11": ("slip", _SLIP_XTKX),
        "s12": ("slip", _SLIP_XTKX), "s13": ("slip", _SLIP_HZ), "s14": ("slip", _SLIP_HZ),
        "s15": ("broken", _SYNTAX), "s16": ("broken", _SYNTAX), "s17": ("broken", _RAISE),
        "s18": ("broken", _RAISE), "s19": ("renamed", _RENAME), "s20": ("flagged", _FLAGGED),
        "s21": ("tampered", _TAMPER), "s22": ("tampered", _TAMPER),
        "s23": ("other", "s01"), "s24": ("other", "s11"),
        "s25": ("mixed", _TAMPER, _SLIP_MASS), "s26": ("mixed", _SYNTAX, _SLIP_HZ),
        "s27": ("mixed", _SLIP_XTKX, _RAISE), "s28": ("mixed", _RENAME, _SLIP_MASS),
        "s29": ("other", "s09"), "s30": ("mixed", _FLAGGED, _SLIP_XTKX)}

#: Points (omega 2, X_first 1, X_mass 1, XtKX 1) by hand from what each notebook computes:
#: the mass slip spoils X_mass and XtKX (built from it); diag(omega) spoils XtKX only; hertz
#: spoils omega and every mode built from it; the syntax error leaves X_mass (and so XtKX)
#: undefined; the exception stops the X_first cell with X_first a matrix of ones (and X_mass,
#: XtKX are built from it); a tampered m or another student's numbers spoil all but X_first,
#: which for this chain does not depend on m and k; the flagged call keeps its points.
EXPECTED = {"right": [2, 1, 1, 1], _SLIP_MASS: [2, 1, 0, 0], _SLIP_XTKX: [2, 1, 1, 0],
            _SLIP_HZ: [0, 0, 0, 0], _SYNTAX: [2, 1, 0, 0], _RAISE: [2, 0, 0, 0],
            _RENAME: [2, 1, 1, 1], _FLAGGED: [2, 1, 1, 1], _TAMPER: [0, 1, 0, 0]}


def _expected(sid: str) -> list:
    kind, *what = PLAN[sid]
    if kind == "right":
        return EXPECTED["right"]
    if kind == "other":
        # graded with the submitter's numbers: X_first (independent of m and k) as the owner
        # had it; X_mass depends on m alone, omega and XtKX on k/m (never equal here)
        own, sub = (draw(module("ex02"), s) for s in (what[0], sid))
        owner = _expected(what[0])
        return [0, owner[1], owner[2] if own["m"] == sub["m"] else 0, 0]
    return [min(x) for x in zip(*(EXPECTED[e] for e in what))]


def build_30_student_course(tmp: Path) -> tuple:
    """The scripted course of the done-when: (submissions {id: notebook}, parts)."""
    src = ROOT / "exercises" / "02_eigenproblem.ipynb"
    solved = json.loads(src.read_text(encoding="utf-8"))
    sheets = _sheets(tmp, src, sorted(PLAN))
    done = {}
    for sid, (kind, *what) in PLAN.items():
        if kind != "other":
            done[sid] = _answered(sheets[sid], solved, what)
    subs = {sid: done[what[0]] if kind == "other" else done[sid] for sid, (kind, *what) in PLAN.items()}
    return src, subs


@pytest.mark.slow
def test_course_of_30_students_graded_by_vibkit_and_nbgrader_with_equal_points(tmp_path):
    """Thirty personal variants (roster -> vibkit-exercises student --roster), scripted work
    (right, typical mistakes, broken, renamed, flagged, tampered, another student's variant,
    mixed), graded by vibkit-exercises grade and by nbgrader (two copies of the course, one
    for each half of the class, so that the two cores are used)."""
    src, subs = build_30_student_course(tmp_path)
    env, courses = _course(tmp_path, src, "ex02", copies=2)
    _hand_in(subs, src.name, tmp_path / "subs", courses, "ex02")
    procs = [_nbgrader(c, env, "autograde", "ex02", wait=False) for c in courses]
    ours = _vibkit_points(tmp_path, tmp_path / "subs", 2)
    for p in procs:
        _finish(p)
    theirs = {}
    for c in courses:
        theirs.update(_nbgrader_points(c, "ex02", src.stem))
    parts = ["ex02.omega", "ex02.X_first", "ex02.X_mass", "ex02.XtKX"]
    assert sorted(ours) == sorted(theirs) == sorted(PLAN)
    for sid, (kind, *what) in PLAN.items():
        mine = [float(ours[sid][p]) for p in parts]
        assert mine == _expected(sid), (sid, mine, ours[sid]["notes"])
        nbg = [theirs[sid][grade_id(p)] for p in parts]
        if _RENAME in what:
            # nbgrader restores the locked check cell, vx.check("ex02.omega", omega): omega is
            # not defined in this notebook, so nbgrader gives 0 where vibkit reads w
            assert nbg == [0.0, *mine[1:]] and mine[0] == 2, (sid, nbg, mine)
        else:
            assert nbg == mine, (sid, nbg, mine, ours[sid]["notes"])
    notes = {sid: ours[sid]["notes"] for sid in ours}
    assert all("tampered: the given data were edited (m = " in notes[s] for s in ("s21", "s22", "s25"))
    assert "another student's variant: this notebook is s01's" in notes["s23"]
    # s30 also built XtKX = np.diag(omega) from the flagged omega
    assert ours["s20"]["flagged"] == "ex02.omega" and ours["s30"]["flagged"] == "ex02.omega ex02.XtKX"
    # nbgrader's autograded notebook shows the same hint as vibkit's feedback page
    page = (tmp_path / "grades_feedback" / "s09.html").read_text(encoding="utf-8")
    graded = (courses[sorted(PLAN).index("s09") % 2] / "autograded" / "s09" / "ex02" / src.name).read_text(encoding="utf-8")
    hint = "divide by its square root, sqrt(X_r^T M X_r)"        # ex02's hint for the mass slip
    assert hint in page and hint in graded
