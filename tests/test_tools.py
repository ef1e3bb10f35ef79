"""The developer tools in ``tools/``: notebook execution (``make notebooks``) and the
portability probe's comparison (``make portability``).

References: the stored format the tool promises (no timestamps, no widget state, model ids
from the notebook, consecutive stream pieces joined, later ones kept in place), executing a
small notebook twice gives the same file and runs in the notebook's folder; the probe's
verdicts on hand-made records of two runs (every kind of difference it must report, and the
notes it must not count as failures).
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool(name: str):
    """The tool as the one module of its name: ``tools/handouts.py`` imports
    ``execute_notebooks`` too, and a process pool pickles functions by module name, so a
    second copy (this test file and test_handouts in one worker) could not be pickled."""
    path = ROOT / "tools" / f"{name}.py"
    loaded = sys.modules.get(name)
    if loaded is not None and Path(getattr(loaded, "__file__", "")).resolve() == path:
        return loaded
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


ex = _tool("execute_notebooks")
probe = _tool("portability")


def _notebook(cells):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    nb.cells = cells
    return nb


def test_normalise_removes_run_dependent_data():
    nb = _notebook([nbformat.v4.new_code_cell("x", id="c1")])
    nb.metadata["widgets"] = {"state": {}}
    cell = nb.cells[0]
    cell.execution_count = 3
    cell.metadata["execution"] = {"iopub.execute_input": "2026-01-01T00:00:00Z"}
    cell.outputs = [
        nbformat.v4.new_output("stream", name="stdout", text="a\n"),
        nbformat.v4.new_output("stream", name="stdout", text="b\n"),
        nbformat.v4.new_output("display_data", data={
            "application/vnd.jupyter.widget-view+json": {"model_id": "f" * 32, "version_major": 2},
            "text/plain": "Canvas()"}),
        nbformat.v4.new_output("stream", name="stdout", text="c\n"),
        nbformat.v4.new_output("execute_result", data={"text/plain": "1"}, execution_count=99),
    ]
    ex.normalise(nb, "demo.ipynb")
    assert "widgets" not in nb.metadata and "execution" not in cell.metadata
    kinds = [(o.output_type, o.get("text")) for o in cell.outputs]
    # the two consecutive stdout pieces are joined; the one after the widget stays after it
    assert kinds == [("stream", "a\nb\n"), ("display_data", None), ("stream", "c\n"), ("execute_result", None)]
    model_id = cell.outputs[1].data["application/vnd.jupyter.widget-view+json"]["model_id"]
    assert len(model_id) == 32 and model_id != "f" * 32
    assert cell.outputs[3].execution_count == 3
    again = _notebook([nbformat.v4.new_code_cell("x", id="c1")])
    again.cells[0].outputs = [nbformat.v4.new_output("display_data", data={
        "application/vnd.jupyter.widget-view+json": {"model_id": "0" * 32}})]
    ex.normalise(again, "demo.ipynb")
    other = again.cells[0].outputs[0].data["application/vnd.jupyter.widget-view+json"]["model_id"]
    assert other != model_id      # another output number gives another id
    ex.normalise(again, "demo.ipynb")
    assert again.cells[0].outputs[0].data["application/vnd.jupyter.widget-view+json"]["model_id"] == other


def test_text_outputs_leave_out_images_and_widget_stand_ins():
    cell = nbformat.v4.new_code_cell("x")
    cell.outputs = [nbformat.v4.new_output("display_data", data={
        "image/png": "iVBOR", "text/plain": "<Figure>", "application/vnd.jupyter.widget-view+json": {}}),
        nbformat.v4.new_output("display_data", data={"image/png": "iVBOR", "text/plain": "<Figure 1>"}),
        nbformat.v4.new_output("error", ename="AssertionError", evalue="", traceback=["\x1b[0;31m----> 3 assert x\x1b[0m"])]
    texts = ex.text_outputs(cell)
    assert texts == ["[text/plain]\n<Figure 1>", "[error] AssertionError: \n----> 3 assert x"]


@pytest.mark.slow
def test_execute_is_deterministic_and_runs_in_the_notebook_folder(tmp_path):
    (tmp_path / "data.txt").write_text("42", encoding="utf-8")
    source = 'print(open("data.txt").read())\nimport sys\nprint(sys.executable)'
    nb = _notebook([nbformat.v4.new_code_cell(source, id="a"),
                    nbformat.v4.new_code_cell("for i in range(3):\n    print(i, flush=True)", id="b")])
    path = tmp_path / "demo.ipynb"
    nbformat.write(nb, path)
    assert ex.main([str(path)]) == 0
    first = path.read_text(encoding="utf-8")
    stored = nbformat.reads(first, as_version=4)
    out = stored.cells[0].outputs[0].text.splitlines()
    assert out == ["42", sys.executable]              # the notebook's folder; this Python's kernel
    assert [o.output_type for o in stored.cells[1].outputs] == ["stream"]
    assert stored.cells[1].outputs[0].text == "0\n1\n2\n"
    assert [c.execution_count for c in stored.cells] == [1, 2]
    assert ex.main([str(path), "--check"]) == 0      # executing again changes nothing
    assert path.read_text(encoding="utf-8") == first


@pytest.mark.slow
def test_a_failing_cell_keeps_the_file(tmp_path, capsys):
    nb = _notebook([nbformat.v4.new_code_cell("raise ValueError('broken')", id="a")])
    path = tmp_path / "bad.ipynb"
    nbformat.write(nb, path)
    before = path.read_text(encoding="utf-8")
    assert ex.main([str(path)]) == 1
    assert "FAILED" in capsys.readouterr().out and path.read_text(encoding="utf-8") == before


# ---------------------------------------------------------------- the probe's comparison
def test_recorded_view_joins_streams_and_leaves_the_outputs_alone():
    record = _tool("nbval_record")

    class Item:                                   # the two attributes of an nbval cell item used
        class parent:
            skip_compare = ("metadata", "traceback", "execution_count", "output_type", "name",
                            "application/vnd.jupyter.widget-view+json")

        @staticmethod
        def sanitize(text):
            return text.replace("0x1234", "0xADDRESS")

    outputs = [nbformat.v4.new_output("stream", name="stdout", text="a 0x1234\n"),
               nbformat.v4.new_output("display_data", data={"text/plain": "M", "image/png": "iVBOR"}),
               nbformat.v4.new_output("stream", name="stdout", text="b\n"),
               nbformat.v4.new_output("display_data", data={
                   "text/plain": "Canvas()", "text/html": "<img>", "application/vnd.jupyter.widget-view+json": {}})]
    before = [dict(o) for o in outputs]
    view = record._view(Item, outputs)
    assert view == ["stdout: a 0xADDRESS\nb\n", "text/plain: M"]
    assert [dict(o) for o in outputs] == before and record._view(Item, outputs) == view



def _record(base: Path, name: str, outcomes: dict, cells: dict) -> Path:
    rec = base / name
    (rec / "outputs").mkdir(parents=True)
    (rec / "outcomes.json").write_text(json.dumps(outcomes), encoding="utf-8")
    (rec / "outputs" / "notebooks__demo.json").write_text(
        json.dumps({"path": "notebooks/demo.ipynb", "cells": cells}), encoding="utf-8")
    return rec


def _cell(computed, stored=None, compared=True, machine=False):
    return {"compared": compared, "machine_dependent": machine, "outcome": "passed",
            "computed": computed, "stored": computed if stored is None else stored, "source": "print(x)"}


def test_probe_reports_every_kind_of_difference(tmp_path):
    same = _cell(["stdout: 1.0"])
    a = _record(tmp_path, "one-thread", {"t::ok": "passed", "t::flaky": "passed", "t::bad": "failed"}, {
        "0": same, "1": _cell(["stdout: 1.31e-07"]), "2": _cell(["stdout: x"], ["stdout: y"]),
        "3": _cell(["stdout: new"], ["stdout: old"], compared=False),
        "4": _cell(["stdout: basis A"], ["stdout: basis B"], compared=False, machine=True),
        "5": _cell(["stdout: 2e-12"], compared=False)})
    b = _record(tmp_path, "default-threads", {"t::ok": "passed", "t::flaky": "failed", "t::bad": "failed"}, {
        "0": same, "1": _cell(["stdout: 1.30e-07"]), "2": _cell(["stdout: x"], ["stdout: y"]),
        "3": _cell(["stdout: new"], ["stdout: old"], compared=False),
        "4": _cell(["stdout: basis A"], ["stdout: basis B"], compared=False, machine=True),
        "5": _cell(["stdout: 6e-13"], compared=False)})
    problems, notes = probe.compare([a, b])
    heads = [p for p in problems if not p.startswith(" ")]
    assert any("t::flaky: one-thread passed, default-threads failed" in p for p in heads)
    assert any("t::bad: one-thread failed, default-threads failed" in p for p in heads)
    assert not any("t::ok" in p for p in heads)
    assert any("code cell 1 (compared): output differs between the runs" in p for p in heads)
    assert "      -stdout: 1.31e-07" in problems and "      +stdout: 1.30e-07" in problems
    assert any("code cell 2 (compared): differs from the stored output" in p for p in heads)
    assert any("code cell 3 (nbval-ignore-output): stored output is stale" in p for p in heads)
    assert len(heads) == 5
    note_heads = [n for n in notes if not n.startswith(" ")]
    assert any("code cell 4" in n and "stale" in n for n in note_heads)          # machine-dependent
    assert any("code cell 5" in n and "differs between the runs" in n for n in note_heads)
    assert len(note_heads) == 2


def test_probe_reports_a_run_that_did_not_finish(tmp_path):
    a = _record(tmp_path, "one-thread", {"t::ok": "passed"}, {"0": _cell(["stdout: 1"])})
    b = tmp_path / "default-threads"
    (b / "outputs").mkdir(parents=True)
    problems, _ = probe.compare([a, b])
    assert any("default-threads: no outcomes recorded" in p for p in problems)
    assert any("t::ok: one-thread passed, default-threads not run (collected in one run only" in p
               for p in problems)
    assert any("notebooks/demo.ipynb: executed in only one run" in p for p in problems)


def test_probe_needs_the_suite_arguments(capsys):
    with pytest.raises(SystemExit):
        probe.main([])
    assert "give the suite's pytest arguments" in capsys.readouterr().err
