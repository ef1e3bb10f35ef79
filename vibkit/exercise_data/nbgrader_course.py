"""The exercises as nbgrader source notebooks, and an nbgrader course to grade them in.

:func:`annotate` gives a solved exercise notebook the cell metadata nbgrader (0.9, metadata
schema 3) reads; it is idempotent, so a new exercise gets it the same way
(``vibkit-exercises nbgrader-annotate exercises/NN_topic.ipynb``):

* a code cell with a ``### BEGIN SOLUTION`` block is a *solution* cell (``exNN_solution_<cell
  id>``), unlocked;
* a check cell ``vx.check("exNN.part", answer)`` is an *autograded test* cell, locked, with
  ``grade_id`` ``exNN_part`` and the part's points (``Part.points``).  It gains a hidden test
  that calls :func:`require` on the same answer: nbgrader removes it from the released sheet
  and puts it back when it autogrades, so a wrong answer fails the cell (0 points) with the
  hint the immediate feedback gives;
* the markdown cells (the statement) are *locked* (``exNN_text_<cell id>``);
* the setup cell (``vx.given``) stays unlocked: a personal variant
  (``vibkit-exercises student --roster``) has its own numbers there, and nbgrader would put
  the default numbers back into a locked cell.  Tampering is caught by :func:`require`
  instead.  The other code cells (plots, try-outs) and the closing "Checks" cell are left
  alone: the hidden asserts of the closing cell test the solved notebook's default numbers,
  not a student's answers (the course configuration removes them from the release without
  asking for a grade cell).

:func:`require` grades a part the way ``vibkit-exercises grade`` does: with the data derived
from the student id, not with the numbers the notebook holds.  nbgrader tells a kernel nothing
about whose submission it runs, but its autograde step runs each notebook in
``autograded/<student>/<assignment>/`` (the layout :func:`write_course` configures), and
``NBGRADER_EXECUTION=autograde`` is set: from these the submitter is known, so a notebook
from another student's variant is graded with the submitter's numbers, as the vibkit grader
does.  Elsewhere (a custom layout, the solved notebook) the notebook's own student counts.

:func:`write_course` writes the course layout: ``nbgrader_config.py`` and
``source/<assignment>/<notebook>.ipynb`` (annotated).  Run nbgrader in that folder
(``nbgrader generate_assignment ex02``, ``nbgrader autograde ex02``); its database
``gradebook.db`` lives there too.  Nothing of it needs the internet.
"""

from __future__ import annotations

import ast
import copy
import json
import os
import re
from pathlib import Path

from ..errors import ParameterError

__all__ = ["SCHEMA_VERSION", "annotate", "annotate_file", "metadata_problems", "grade_id",
           "require", "write_course", "CONFIG"]

#: nbgrader's cell metadata schema (nbgrader 0.9 reads and writes version 3).
SCHEMA_VERSION = 3
_CHECK = re.compile(r'^\s*vx\.check\(\s*"(ex\d\d[a-z]?\.[^"]+)"')
_HIDDEN = ("### BEGIN HIDDEN TESTS", "### END HIDDEN TESTS")
_REQUIRE_IMPORT = "from vibkit.exercise_data.nbgrader_course import require"

#: ``nbgrader_config.py`` of the course :func:`write_course` writes.
CONFIG = '''\
"""nbgrader configuration of a vibkit course (written by vibkit-exercises nbgrader-course).
Run nbgrader in this folder; the gradebook (gradebook.db) lives here."""
c = get_config()  # noqa: F821 - provided by nbgrader
c.CourseDirectory.course_id = {course!r}
# the released sheet keeps the "name = ...  # YOUR CODE HERE" line written before each
# solution block, as vibkit-exercises student does, and adds nothing to it
c.ClearSolutions.code_stub = {{"python": ""}}
c.ClearSolutions.text_stub = "*YOUR ANSWER HERE*"
# the closing "Checks" cell's hidden asserts test the solved notebook's default numbers; they
# are removed from the release, and that cell is not graded (the parts' test cells are)
c.ClearHiddenTests.enforce_metadata = False
c.Execute.timeout = {timeout!r}
'''


def grade_id(part_id: str) -> str:
    """nbgrader's name of a part's test cell: ``"ex02.omega"`` -> ``"ex02_omega"``."""
    return re.sub(r"[^A-Za-z0-9_-]", "_", part_id)


def _text(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else str(src)


def _set_text(cell, text: str) -> None:
    lines = text.split("\n")
    cell["source"] = [x + "\n" for x in lines[:-1]] + ([lines[-1]] if lines[-1] else [])


def _meta(grade_id_: str, *, grade: bool = False, solution: bool = False, locked: bool = False,
          points=None) -> dict:
    meta = {"grade": grade, "grade_id": grade_id_, "locked": locked,
            "schema_version": SCHEMA_VERSION, "solution": solution, "task": False}
    if grade:
        meta["points"] = float(points)
    return meta


def _check_call(text: str, where: str):
    """(part id, answer expression) of a check cell ``vx.check("exNN.part", answer)`` (hidden
    tests aside), or None for any other cell."""
    head = text.split(_HIDDEN[0])[0]
    m = _CHECK.match(head)
    if m is None:
        return None
    try:
        tree = ast.parse(head)
    except SyntaxError:
        raise ParameterError(f"{where}: the check cell of {m.group(1)} is not valid Python") from None
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
             and getattr(n.func, "attr", "") == "check" and len(n.args) >= 2]
    if len(tree.body) != 1 or len(calls) != 1:
        raise ParameterError(f"{where}: a check cell must hold one vx.check(\"{m.group(1)}\", answer) "
                             f"call and nothing else (nbgrader grades the cell as a whole); got "
                             f"{head.strip()!r}")
    return m.group(1), ast.unparse(calls[0].args[1])


def _hidden_block(part_id: str, expr: str) -> str:
    return "\n".join([_HIDDEN[0], _REQUIRE_IMPORT, f'require("{part_id}", {expr})', _HIDDEN[1]])


def annotate(nb: dict, *, name: str = "notebook", parts=None) -> dict:
    """The solved notebook ``nb`` with nbgrader cell metadata and the hidden test of each check
    cell (a new dict; running it on its own result changes nothing).  ``parts``: the parts
    ``{id: Part}`` to grade by (default: every registered exercise's; ``vibkit-exercises new``
    passes the parts of the module it has just written).

    Raises
    ------
    ParameterError
        If the notebook has no ``vx.given("exNN")`` setup cell, a check cell holds more than
        one call, or checks a part of another exercise or one that does not exist.
    """
    from . import registry
    from .student import notebook_exercise

    if not isinstance(nb, dict) or not isinstance(nb.get("cells"), list):
        raise ParameterError(f"{name} must be a notebook (a dict with a list of 'cells'); got "
                             f"{type(nb).__name__}")
    exercise = notebook_exercise(nb)
    if exercise is None:
        raise ParameterError(f"{name} has no setup cell with vx.given(\"exNN\"); nbgrader metadata "
                             "is written for exercise notebooks only")
    if parts is None:
        parts = registry()
    nb = copy.deepcopy(nb)
    for i, cell in enumerate(nb["cells"]):
        where = f"{name}, cell {i}"
        key = cell.get("id") or str(i)
        text = _text(cell)
        meta = cell.setdefault("metadata", {})
        meta.pop("nbgrader", None)
        if cell.get("cell_type") == "markdown":
            meta["nbgrader"] = _meta(f"{exercise}_text_{key}", locked=True)
            continue
        if cell.get("cell_type") != "code":
            continue
        if "### BEGIN SOLUTION" in text:
            meta["nbgrader"] = _meta(f"{exercise}_solution_{key}", solution=True)
            continue
        found = _check_call(text, where)
        if found is None:
            continue
        pid, expr = found
        if pid not in parts or parts[pid].exercise != exercise:
            raise ParameterError(f"{where}: checks {pid!r}, which is not a part of {exercise} "
                                 f"(vibkit-exercises list shows the parts)")
        head = text.split(_HIDDEN[0])[0].rstrip("\n")
        _set_text(cell, head + "\n" + _hidden_block(pid, expr))
        meta["nbgrader"] = _meta(grade_id(pid), grade=True, locked=True, points=parts[pid].points)
    return nb


def annotate_file(path, *, check: bool = False) -> bool:
    """Annotate the notebook file ``path`` in place; True if it changed.  ``check``: only say
    whether it would change (nothing written)."""
    path = Path(path)
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ParameterError(f"{path} is not a readable notebook ({type(exc).__name__}: {exc})") from None
    new = annotate(nb, name=path.name)
    if new == nb:
        return False
    if not check:
        path.write_text(json.dumps(new, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return True


def metadata_problems(nb: dict, *, name: str = "notebook") -> list:
    """What is missing or inconsistent in an exercise notebook's nbgrader metadata (empty if
    :func:`annotate` would change nothing and every part of the exercise is a test cell
    worth its ``Part.points``)."""
    from . import registry
    from .student import notebook_exercise

    out = []
    try:
        expected = annotate(nb, name=name)
    except ParameterError as exc:
        return [str(exc)]
    for i, (have, want) in enumerate(zip(nb["cells"], expected["cells"])):
        if have != want:
            out.append(f"{name}, cell {i}: nbgrader metadata or hidden test differs from what "
                       f"vibkit-exercises nbgrader-annotate writes ({_text(have)[:60]!r}); run it "
                       "on the notebook")
    exercise = notebook_exercise(nb)
    graded = {c["metadata"]["nbgrader"]["grade_id"]: c["metadata"]["nbgrader"]["points"]
              for c in expected["cells"] if c.get("metadata", {}).get("nbgrader", {}).get("grade")}
    for pid, part in registry().items():
        if part.exercise == exercise and graded.get(grade_id(pid)) != float(part.points):
            out.append(f"{name}: part {pid} should be a test cell worth {part.points:g} points; "
                       f"found {graded.get(grade_id(pid))!r}")
    return out


# ---------------------------------------------------------------- inside the kernel
def _submitter() -> str | None:
    """The student whose submission nbgrader autogrades in this kernel, or None."""
    if os.environ.get("NBGRADER_EXECUTION") != "autograde":
        return None
    here = Path.cwd()
    if here.parent.parent.name != "autograded":
        return None
    from .variants import check_student_id

    try:
        return check_student_id(here.parent.name)
    except ValueError:
        return None


def require(part_id: str, answer) -> None:
    """nbgrader's hidden test of one part: show the feedback and raise AssertionError unless
    ``answer`` is right for the submitter's own numbers (see the module notes).  What the
    vibkit grader reports (tampered data, another student's variant) is shown with it."""
    from . import module, registry
    from .grading import _variant_reasons
    from .variants import Variant, draw, kernel_state, using

    part = registry().get(part_id) if isinstance(part_id, str) else None
    if part is None:
        raise ParameterError(f"part_id must be a part of an exercise (vibkit-exercises list); got "
                             f"{part_id!r}")
    active = kernel_state().get(part.exercise)
    student = _submitter() or (active.student if active is not None else None)
    mod = module(part.exercise)
    if student is None:     # the single version (vx.given("exNN") activates no variant)
        from . import given

        variant, reasons = Variant(part.exercise, given(part.exercise), None), []
    else:
        variant = Variant(part.exercise, draw(mod, student), student, graded=True)
        record = None if active is None else {"student": active.student, "data": active.data}
        reasons = _variant_reasons(record, variant, has_draw=hasattr(mod, "draw"))
    with using(variant):
        fb = part.check(answer)
    from IPython.display import display      # IPython comes with ipywidgets and jupyterlab

    display(fb)
    for r in reasons:
        print(r)
    if not fb.correct:
        raise AssertionError(" ".join([fb.message.replace("\n", " "), *reasons]))


# ---------------------------------------------------------------- the course layout
def write_course(folder, notebooks, *, assignment: str | None = None, course: str = "vibkit",
                 timeout: float = 120, overwrite: bool = False) -> list:
    """Write an nbgrader course into ``folder``: ``nbgrader_config.py`` and
    ``source/<assignment>/<notebook>.ipynb`` for each solved notebook (annotated).  The
    assignment of a notebook is its exercise id (``ex02``), or ``assignment`` for all of them.
    Returns the paths written.  Existing files are replaced only with ``overwrite``."""
    from .student import notebook_exercise
    from .variants import _ID            # a safe folder name, the rule of student ids

    folder = Path(folder)
    if assignment is not None and not (isinstance(assignment, str) and _ID.fullmatch(assignment)):
        raise ParameterError("assignment must be a folder name of letters, digits, '.', '_' or '-' "
                             f"(starting with a letter or digit, at most 64 characters); got "
                             f"{assignment!r}")
    if not (isinstance(timeout, (int, float)) and timeout > 0):
        raise ParameterError(f"timeout must be a positive number of seconds; got {timeout!r}")
    todo = []
    for src in map(Path, notebooks):
        try:
            nb = json.loads(src.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            raise ParameterError(f"{src} is not a readable notebook ({type(exc).__name__})") from None
        new = annotate(nb, name=src.name)
        for cell in new["cells"]:
            if cell.get("cell_type") == "code":
                cell["outputs"], cell["execution_count"] = [], None
        todo.append((folder / "source" / (assignment or notebook_exercise(nb)) / src.name, new))
    if not todo:
        raise ParameterError("notebooks must name at least one solved exercise notebook")
    config = folder / "nbgrader_config.py"
    for dest in [config, *(d for d, _ in todo)]:
        if dest.exists() and not overwrite:
            raise ParameterError(f"{dest} exists; remove it or pass overwrite=True (--force)")
    folder.mkdir(parents=True, exist_ok=True)
    config.write_text(CONFIG.format(course=course, timeout=int(timeout)), encoding="utf-8")
    for dest, nb in todo:
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return [config, *(d for d, _ in todo)]
