"""Batch grading of submitted notebooks (``vibkit-exercises grade SUBMISSIONS/ -o grades.csv``).

Submissions are named by student id: ``SUBMISSIONS/<id>/<any>.ipynb`` (one or more exercises)
or ``SUBMISSIONS/<id>.ipynb``.  Each notebook runs top to bottom in a fresh kernel of this
Python (nbclient) within a time limit; nothing it stored or printed is trusted.  After the
run the grader reads every part's answer from the kernel as plain data (:mod:`.probe`) and
checks it in its own process with the data of the student's variant, derived from the id
(:func:`.variants.draw`): a notebook whose given data were edited, or that is another
student's variant, is graded with the submitter's own data and reported.  Syntax errors,
exceptions, an infinite loop (the time limit interrupts it), deleted or reordered cells and
renamed variables (the expression handed to the notebook's own ``vx.check`` call is tried
too) cost only the parts they spoil; a file that is not a notebook scores 0 with the reason.
A part computed by calling a vibkit function it declares in ``Part.flagged`` keeps its points
and is flagged for the lecturer.
"""

from __future__ import annotations

import ast
import asyncio
import base64
import csv
import html
import io
import json
import logging
import pickle
import re
import sys
import time
import types
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from . import exercises, module, registry
from .feedback import Feedback
from .probe import MARK
from .student import notebook_exercise
from .variants import Variant, check_student_id, draw, using

__all__ = ["PartResult", "NotebookResult", "StudentResult", "find_submissions", "grade_notebook",
           "grade", "write_csv", "write_feedback", "TIMEOUT"]

#: Default time limit per notebook [s].
TIMEOUT = 120.0
_HARVEST_TIMEOUT = 30.0          # s, for the grader's own last cell
_REGISTRY_CALL = "vibkit.exercise_data.registry"


@dataclass
class PartResult:
    """One part of one submission: the feedback, the points, the flags."""

    feedback: Feedback
    points: float
    max_points: float
    flags: list = field(default_factory=list)


@dataclass
class NotebookResult:
    """One submitted notebook: its exercise, the parts, and why anything could not be graded."""

    path: str
    exercise: str | None
    parts: dict = field(default_factory=dict)          # part id -> PartResult
    reasons: list = field(default_factory=list)
    seconds: float = 0.0


@dataclass
class StudentResult:
    """Everything one student handed in."""

    student: str
    notebooks: list = field(default_factory=list)

    def points(self, pid: str) -> float:
        return sum(nb.parts[pid].points for nb in self.notebooks if pid in nb.parts)


def _parts_of(exercise: str) -> list:
    return [p for p in registry().values() if p.exercise == exercise]


def find_submissions(folder) -> dict:
    """``{student id: [notebook paths]}`` of a submissions folder, sorted by id."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ParameterError(f"SUBMISSIONS must be a folder of submissions named by student id; got "
                             f"{str(folder)!r}")
    found: dict = {}
    for entry in sorted(folder.iterdir()):
        if entry.is_dir():
            found.setdefault(check_student_id(entry.name, where=f"folder {entry.name!r}"), []).extend(
                sorted(entry.glob("*.ipynb")))
        elif entry.suffix == ".ipynb":
            found.setdefault(check_student_id(entry.stem, where=f"file {entry.name!r}"), []).append(entry)
    if not found:
        raise ParameterError(f"{folder} holds no submissions (<id>/*.ipynb or <id>.ipynb)")
    return found


# ---------------------------------------------------------------- what the notebook hands in
def _candidates(nb, parts) -> dict:
    """For each part, the expressions that may hold the answer: those handed to the notebook's
    own check calls (last first: a renamed variable), then the part's variable name."""
    found: dict = {p.id: [] for p in parts}
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        try:
            tree = ast.parse(_text(cell))
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            name = getattr(node.func, "attr", getattr(node.func, "id", ""))
            if name == "check" and len(node.args) >= 2 and isinstance(node.args[0], ast.Constant):
                if node.args[0].value in found:
                    found[node.args[0].value].insert(0, ast.unparse(node.args[1]))
            elif name == "check_all" and node.args:
                arg = node.args[0]
                if isinstance(arg, ast.Dict):
                    for k, v in zip(arg.keys, arg.values):
                        if isinstance(k, ast.Constant) and k.value in found:
                            found[k.value].insert(0, ast.unparse(v))
                elif isinstance(arg, ast.Name):
                    for pid in found:
                        found[pid].append(f"{arg.id}[{pid!r}]")
    for p in parts:
        found[p.id].append(p.variable)
    return {pid: list(dict.fromkeys(e)) for pid, e in found.items()}


def _assigned(node) -> set:
    """Names bound by one statement (assignment targets, loop variables, definitions)."""
    out = set()
    targets = []
    if isinstance(node, (ast.Assign,)):
        targets = node.targets
    elif isinstance(node, (ast.AugAssign, ast.AnnAssign, ast.For, ast.AsyncFor)):
        targets = [node.target]
    elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
        out.add(node.name)
    elif isinstance(node, (ast.With, ast.AsyncWith)):
        targets = [i.optional_vars for i in node.items if i.optional_vars is not None]
    for t in targets:
        out |= {n.id for n in ast.walk(t) if isinstance(n, ast.Name)}
    return out


def _tainted(cells, sources: set) -> set | None:
    """Names that carry a result of a flagged call: everything bound in the cells whose
    source is in ``sources`` (the cells the calls came from), and (in run order) every name
    later bound from an expression of tainted names alone (``omega = w``, ``np.sort(w)``,
    ``res.omega``; a computation with other data, such as a mode shape solved by hand with a
    flagged omega, is the student's own work).  None if no cell matches (the
    call came from elsewhere: a function defined in another cell, an exec)."""
    tainted: set = set()
    sources = {s.strip() for s in sources}
    if not any(_text(c).strip() in sources for c in cells):
        return None
    for cell in cells:
        try:
            tree = ast.parse(_text(cell))
        except SyntaxError:
            continue
        flagged = _text(cell).strip() in sources
        for node in ast.walk(tree):
            if not isinstance(node, ast.stmt):
                continue
            bound = _assigned(node)
            if not bound:
                continue
            value = getattr(node, "value", None)
            used = {n.id for n in ast.walk(value) if isinstance(n, ast.Name)} if value is not None else set()
            if flagged or (used & tainted and used <= tainted | _NEUTRAL):
                tainted |= bound
    return tainted


_NEUTRAL = {"np", "numpy", "sp", "sympy", "sorted", "list", "tuple", "float", "complex", "abs",
            "dict", "bool", "int", "round"}


def _roots(expr: str) -> set:
    try:
        return {n.id for n in ast.walk(ast.parse(expr, mode="eval")) if isinstance(n, ast.Name)}
    except SyntaxError:
        return set()


def _text(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else str(src)


#: what a pickled answer may reconstruct: vibkit's classes, numpy arrays, plain values
_SAFE = {("numpy", "ndarray"), ("numpy", "dtype"), ("numpy.core.multiarray", "_reconstruct"),
         ("numpy._core.multiarray", "_reconstruct"), ("numpy.core.multiarray", "scalar"),
         ("numpy._core.multiarray", "scalar"), ("numpy._core.numeric", "_frombuffer"),
         ("numpy.core.numeric", "_frombuffer"), ("copyreg", "_reconstructor"),
         ("fractions", "Fraction"), ("builtins", "complex"), ("builtins", "object"),
         ("builtins", "set"), ("builtins", "frozenset"), ("builtins", "slice")}


class _Restricted(pickle.Unpickler):
    """Unpickles only vibkit classes and the few numpy/builtin helpers in :data:`_SAFE`: a
    submission cannot make the grader call anything else."""

    def find_class(self, mod, name):
        if (mod, name) in _SAFE:
            return super().find_class(mod, name)
        if mod.startswith("vibkit.") and "." not in name:
            obj = super().find_class(mod, name)
            if isinstance(obj, type):
                return obj
        raise pickle.UnpicklingError(f"{mod}.{name} is not allowed in an answer")


def _answer(d):
    """The plain data of :func:`.probe.plain` back as something ``Part.check`` reads."""
    t = d.get("t")
    if t == "none":
        return None
    if t in ("bool", "str"):
        return d["v"]
    if t == "dict":
        return {k: _answer(v) for k, v in d["v"].items()}
    if t == "array":
        re_, im = np.array(d["re"], dtype=float), np.array(d["im"], dtype=float)
        arr = (re_ + 1j * im) if d.get("complex") else re_
        return arr.reshape(d["shape"])
    if t == "modal":
        return types.SimpleNamespace(omega=_answer(d["omega"]), shapes=_answer(d["shapes"]))
    if t == "pickle":
        try:
            return _Restricted(io.BytesIO(base64.b64decode(d["v"]))).load()
        except Exception as exc:     # noqa: BLE001 - anything else is an unreadable answer
            return type(f"unreadable {type(exc).__name__}", (), {})()
    if t == "symbols":
        import sympy as sp

        return sum(sp.Symbol(n) for n in d["v"])
    return type(d.get("type", "object"), (), {})()


# ---------------------------------------------------------------- running the notebook
def _kernel_manager_class():
    """nbclient's (async) kernel manager, with ``python3`` meaning this interpreter."""
    import ipykernel.kernelspec
    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import AsyncKernelManager   # nbclient's timeouts need the async one

    class ThisPython(KernelSpecManager):
        def get_kernel_spec(self, kernel_name):
            return self.kernel_spec_class(resource_dir=ipykernel.kernelspec.RESOURCES,
                                          **ipykernel.kernelspec.get_kernel_dict())

    class ThisPythonKernelManager(AsyncKernelManager):
        def _kernel_spec_manager_default(self):
            return ThisPython(data_dir=self.data_dir)

    return ThisPythonKernelManager


def _run(nb, parts, timeout: float, workdir: Path):
    """Execute the student's cells (time limit ``timeout`` for all of them), then the harvest
    cell; returns (harvest dict or None, reasons)."""
    import nbformat
    from nbclient import NotebookClient

    flagged = sorted({n for p in parts for n in p.flagged} | {_REGISTRY_CALL})
    spec = {"parts": _candidates(nb, parts)}
    cells = [c for c in nb.cells if c.get("cell_type") == "code"]
    # the probe also makes SIGINT interrupt the kernel, which it does not when the grader was
    # started with SIGINT ignored (a background job): the time limit relies on it
    probe = nbformat.v4.new_code_cell(
        "import signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"import vibkit.exercise_data.probe as __vibkit_probe\n__vibkit_probe.install({flagged!r})")
    last = nbformat.v4.new_code_cell(f"__vibkit_probe.harvest(globals(), {spec!r})")
    run = nbformat.v4.new_notebook(cells=[probe, *cells, last], metadata=nb.get("metadata", {}))
    client = NotebookClient(run, kernel_manager_class=_kernel_manager_class(), kernel_name="python3",
                            allow_errors=True, interrupt_on_timeout=True,
                            error_on_timeout={"ename": "TimeoutError", "evalue": "time limit",
                                              "traceback": []},
                            timeout=int(timeout), startup_timeout=60,
                            resources={"metadata": {"path": str(workdir)}})
    client.log = logging.getLogger("vibkit.grading.nbclient")
    client.log.setLevel(logging.CRITICAL)
    reasons = []
    # in an event loop of its own (closed after), whichever thread grades this notebook;
    # nbclient shuts the kernel down when its setup_kernel block ends
    asyncio.run(_execute(client, run, timeout, reasons))
    for out in run.cells[-1].get("outputs", []):
        for line in str(out.get("text", "")).splitlines():
            if line.startswith(MARK):
                harvest = json.loads(line[len(MARK):])
                harvest["cells"] = [c for c in run.cells[1:-1] if c.get("execution_count")]
                harvest["spec"] = spec
                return harvest, reasons
    reasons.append("the answers could not be read back from the kernel after the run")
    return None, reasons


async def _execute(client, run, timeout: float, reasons: list) -> None:
    async with client.async_setup_kernel():
        deadline = time.monotonic() + timeout        # the kernel's start-up is not counted
        for i, cell in enumerate(run.cells[:-1]):
            left = deadline - time.monotonic()
            if left <= 0:
                reasons.append(f"time limit of {timeout:g} s reached: cells from {i} on were not run")
                break
            client.timeout = max(1, int(np.ceil(left)))
            t0 = time.monotonic()
            await client.async_execute_cell(cell, i)
            if time.monotonic() - t0 >= left - 0.05:
                reasons.append(f"code cell {i} ran into the time limit of {timeout:g} s (an endless "
                               "loop?) and was interrupted; the cells after it were not run")
                break
            for out in cell.get("outputs", []):
                if out.get("output_type") == "error" and i > 0:
                    reasons.append(f"code cell {i} failed: {out.get('ename')}: "
                                   f"{str(out.get('evalue'))[:200]}")
        client.timeout = int(_HARVEST_TIMEOUT)
        await client.async_execute_cell(run.cells[-1], len(run.cells) - 1)


def _diff(found: dict, expected: dict) -> str:
    keys = [k for k in expected if found.get(k) != expected[k]]
    return ", ".join(f"{k} = {found.get(k)!r} instead of {expected[k]!r}" for k in keys[:3])


def grade_notebook(path, student: str, *, timeout: float = TIMEOUT) -> NotebookResult:
    """Grade one submitted notebook of ``student`` (never raises for a bad submission)."""
    import tempfile

    import nbformat

    path = Path(path)
    result = NotebookResult(str(path), None)
    t0 = time.monotonic()
    try:
        nb = nbformat.reads(path.read_text(encoding="utf-8"), as_version=4)
        exercise = notebook_exercise(nb)
    except Exception as exc:            # noqa: BLE001 - any unreadable file is graded 0
        nb, exercise = None, None
        result.reasons.append(f"{path.name} is not a readable notebook ({type(exc).__name__}: "
                              f"{str(exc).splitlines()[0][:120] if str(exc) else ''})")
    if exercise not in exercises():
        m = re.match(r"(\d\d)_", path.name)
        exercise = f"ex{m.group(1)}" if m and f"ex{m.group(1)}" in exercises() else None
    result.exercise = exercise
    if exercise is None:
        result.reasons.append(f"{path.name}: cannot tell which exercise this is")
        return result
    parts = _parts_of(exercise)
    data = draw(module(exercise), student)
    variant = Variant(exercise, data, student, graded=True)
    harvest = None
    if nb is not None:
        with tempfile.TemporaryDirectory(prefix="vibkit-grade-") as tmp:
            try:
                harvest, reasons = _run(nb, parts, timeout, Path(tmp))
            except Exception as exc:     # noqa: BLE001 - a dead kernel must not stop the course
                harvest, reasons = None, [f"the notebook could not be run ({type(exc).__name__}: "
                                          f"{str(exc).splitlines()[0][:160] if str(exc) else ''})"]
        result.reasons += reasons
    if harvest is not None:
        result.reasons += _variant_reasons(harvest.get("variants", {}).get(exercise), variant,
                                           has_draw=hasattr(module(exercise), "draw"))
    calls = (harvest or {}).get("calls", {})
    with using(variant):
        for part in parts:
            ans = (harvest or {}).get("answers", {}).get(part.id, {"t": "missing"})
            if ans.get("t") == "missing":
                fb = Feedback(part.id, part.title, "unanswered",
                              (f"no answer found: none of {', '.join(ans.get('tried', [part.variable]))} "
                               "is defined after the run",))
            else:
                fb = part.check(_answer(ans))
            flags = _flags(part, calls, harvest)
            result.parts[part.id] = PartResult(fb, part.points if fb.correct else 0.0, part.points, flags)
    result.seconds = time.monotonic() - t0
    return result


def _flags(part, calls: dict, harvest) -> list:
    """Why ``part`` is flagged: a call of one of its flagged functions (or of the registry)
    whose result reaches the part's answer (see :func:`_tainted`)."""
    out = []
    exprs = harvest["spec"]["parts"].get(part.id, [part.variable]) if harvest else []
    names = set().union(*(_roots(e) for e in exprs)) if exprs else set()
    for name in (*part.flagged, _REGISTRY_CALL):
        if name not in calls:
            continue
        tainted = _tainted(harvest.get("cells", []), {src for _line, src in calls[name]})
        if name == _REGISTRY_CALL or tainted is None or names & tainted:
            lines = "; ".join(dict.fromkeys(line for line, _c in calls[name]))
            out.append(f"computed with {name} ({lines})")
    return out


def _variant_reasons(record, variant: Variant, *, has_draw: bool) -> list:
    if record is None:
        if not has_draw:
            return []
        return [f"the notebook never opened its variant (vx.given({variant.exercise!r}, student=..., "
                f"data=...) was removed or changed); graded with the data of {variant.student}"]
    out = []
    if record.get("student") != variant.student:
        out.append(f"another student's variant: this notebook is {record.get('student')}'s; graded "
                   f"with the data of {variant.student}")
    data = json.loads(json.dumps(record.get("data") or {}))
    expected = json.loads(json.dumps(variant.data))
    if record.get("student") == variant.student and data != expected:
        out.append(f"tampered: the given data were edited ({_diff(data, expected)}); graded with "
                   "the data of this student's variant")
    return out


# ---------------------------------------------------------------- the course
def _progress(done: int, total: int, label: str, stream) -> None:
    width = 30
    filled = int(width * done / max(total, 1))
    stream.write(f"\rgrading [{'#' * filled}{'.' * (width - filled)}] {done}/{total} {label:<20}")
    if done == total:
        stream.write("\n")
    stream.flush()


def grade(folder, *, timeout: float = TIMEOUT, jobs: int = 1, progress=sys.stderr) -> list:
    """Grade every submission in ``folder``; a list of :class:`StudentResult` sorted by id.
    ``progress``: a stream for the progress bar (None: silent)."""
    if not isinstance(jobs, int) or jobs < 1:
        raise ParameterError(f"jobs must be a whole number >= 1; got {jobs!r}")
    if not (isinstance(timeout, (int, float)) and timeout > 0):
        raise ParameterError(f"timeout must be a positive number of seconds; got {timeout!r}")
    subs = find_submissions(folder)
    todo = [(sid, p) for sid, paths in subs.items() for p in paths]
    results = {sid: StudentResult(sid) for sid in subs}
    done = 0
    if progress is not None:
        _progress(0, len(todo), "", progress)
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(grade_notebook, p, sid, timeout=timeout): (sid, p) for sid, p in todo}
        for fut in futures:         # in submission order (the bar advances as they finish)
            sid, p = futures[fut]
            results[sid].notebooks.append(fut.result())
            done += 1
            if progress is not None:
                _progress(done, len(todo), sid, progress)
    return [results[sid] for sid in sorted(results)]


def _columns(results) -> list:
    seen = {nb.exercise for r in results for nb in r.notebooks if nb.exercise}
    return [pid for pid, p in registry().items() if p.exercise in seen]


def write_csv(results, path) -> list:
    """One row per student, one column per part (points), then total, max, flags, notes."""
    cols = _columns(results)
    maxima = {pid: registry()[pid].points for pid in cols}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["student", *cols, "total", "max", "flagged", "notes"])
        for r in results:
            pts = [r.points(pid) for pid in cols]
            flags = [pid for nb in r.notebooks for pid, pr in nb.parts.items() if pr.flags]
            notes = [f"{Path(nb.path).name}: {x}" for nb in r.notebooks for x in nb.reasons]
            w.writerow([r.student, *(f"{x:g}" for x in pts), f"{sum(pts):g}",
                        f"{sum(maxima.values()):g}", " ".join(flags), " | ".join(notes)])
    return cols


def write_feedback(result: StudentResult, folder) -> Path:
    """One HTML page for a student: per notebook the reasons, per part the points, the same
    hints the immediate feedback gives, and the flags."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    body = [f"<h1>Feedback for {html.escape(result.student)}</h1>"]
    for nb in result.notebooks:
        got = sum(p.points for p in nb.parts.values())
        full = sum(p.max_points for p in nb.parts.values())
        body.append(f"<h2>{html.escape(Path(nb.path).name)} ({html.escape(str(nb.exercise))}): "
                    f"{got:g} of {full:g} points</h2>")
        if nb.reasons:
            body.append("<ul class='reasons'>" + "".join(f"<li>{html.escape(x)}</li>" for x in nb.reasons)
                        + "</ul>")
        for pid, pr in nb.parts.items():
            flags = "".join(f"<p class='flag'>flagged: {html.escape(f)}</p>" for f in pr.flags)
            body.append(f"<div class='part'><p><b>{pr.points:g} / {pr.max_points:g}</b></p>"
                        f"{pr.feedback._repr_html_()}{flags}</div>")
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>Feedback "
            f"{html.escape(result.student)}</title><style>body{{font-family:sans-serif;max-width:60em}}"
            ".flag{color:#8a5a00}.reasons{color:#b35c00}.part{margin:0.6em 0}</style></head><body>"
            + "\n".join(body) + "</body></html>\n")
    dest = folder / f"{result.student}.html"
    dest.write_text(page, encoding="utf-8")
    return dest
