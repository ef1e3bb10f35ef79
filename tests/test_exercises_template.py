"""``vibkit-exercises new``: the template exercise passes what every exercise must pass.

The created data module is loaded as a member of ``vibkit.exercise_data`` and registered for
the test (the discovery finds only the package's own files); the solved notebook's code then
runs in-process: its hidden tests compare omega with the closed form of the 2x2 frequency
equation (rtol 1e-12, rounding of a quadratic's roots), its checks must all say correct; every
catalogued mistake gets its own hint; 25 variants are well posed (the test of
test_exercises_variants.py); the student and variant versions carry no solution.
"""

from __future__ import annotations

import importlib.util
import json
import sys

import nbformat
import pytest
from nbgrader.nbgraderformat import MetadataValidator

import vibkit.exercise_data as data_pkg
from vibkit import exercises as vx
from vibkit.errors import ParameterError
from vibkit.exercise_data.student import personalise, strip_notebook
from vibkit.exercise_data.nbgrader_course import metadata_problems
from vibkit.exercise_data.template import create


@pytest.fixture()
def template(tmp_path, monkeypatch):
    (tmp_path / "vibkit" / "exercise_data").mkdir(parents=True)
    mod_path, nb_path = create("ex99_two_masses", tmp_path)
    name = "vibkit.exercise_data.ex99_two_masses"
    spec = importlib.util.spec_from_file_location(name, mod_path)
    mod = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, name, mod)
    spec.loader.exec_module(mod)
    data_pkg._load()
    monkeypatch.setitem(data_pkg._MODULE, "ex99", mod)
    monkeypatch.setitem(data_pkg._GIVEN, "ex99", dict(mod.GIVEN.default))
    for part in mod.PARTS:
        monkeypatch.setitem(data_pkg._REGISTRY, part.id, part)
    yield mod, json.loads(nb_path.read_text(encoding="utf-8")), tmp_path
    vx.given("ex99")


def _run(nb) -> dict:
    ns: dict = {}
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            exec(compile("".join(cell["source"]), "<cell>", "exec"), ns)   # noqa: S102 - our template
    return ns


def test_template_exercise_passes_the_exercise_tests(template, capsys):
    mod, nb, root = template
    # an nbgrader source notebook as written: what nbgrader-annotate would write, and valid
    assert metadata_problems(nb, name="99_two_masses.ipynb") == []
    MetadataValidator().validate_nb(nbformat.reads(json.dumps(nb), as_version=4))
    ns = _run(nb)                                     # the hidden tests assert the closed form
    assert ns["report"].correct and "2 of 2 parts correct" in capsys.readouterr().out
    for part in mod.PARTS:
        for wrong, hint in part.mistakes():
            fb = vx.check(part.id, wrong)
            assert fb.status == "incorrect" and fb.hints == (hint,), (part.id, fb.message)
    from test_exercises_variants import _variants_apart

    _variants_apart("ex99", [f"s{i:03d}" for i in range(25)])
    # the student's variant: its own data, no solution, and the checks say "not answered yet"
    student = personalise(nb, name="99", student="s5")
    text = json.dumps(student)
    assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text and 'student=\\"s5\\"' in text
    ns = _run(student)
    assert ns["report"].n_answered == 0 and ns["data"] != vx.given("ex99")
    assert strip_notebook(nb)["cells"][-1]["source"] != nb["cells"][-1]["source"]
    # the same name twice, or a bad name, is refused
    assert vx.main(["new", "ex99_two_masses", "--root", str(root)]) == 1
    assert "exists already" in capsys.readouterr().err
    with pytest.raises(ParameterError, match="must look like ex14_beam_statics"):
        create("Ex9 beam", root)
    with pytest.raises(ParameterError, match="vibkit checkout"):
        create("ex98_x", root / "nowhere")
