"""Student versions of solved homework notebooks (nbgrader-style markers).

Markers, each on a line of its own (``#`` comments in code, plain lines in markdown)::

    ### BEGIN SOLUTION        ...  ### END SOLUTION        the worked solution
    ### BEGIN HIDDEN TESTS    ...  ### END HIDDEN TESTS    instructor-only asserts

In code cells the solution block is removed; the student's placeholder, written just before
the block as ``name = ...  # YOUR CODE HERE``, stays, so a check cell run on it reports "not
answered yet" instead of crashing.  A code cell without such a placeholder gets
``raise NotImplementedError()`` (the nbgrader default).  In markdown cells the block becomes
``*YOUR ANSWER HERE*``.  Hidden tests are removed.  Every output and execution count is
cleared.  The notebook is handled as plain JSON (nbformat 4), so nothing needs installing.

Versions: with ``student`` the setup cell's ``vx.given("exNN")`` becomes
``vx.given("exNN", student="ID", data={...})`` with that student's numbers (a graded variant;
nothing else of the solution is kept); with ``self_study`` the setup cell also loads the worked
solutions for ``vx.solution`` (never together with ``student``).  The notebook metadata
``vibkit`` records the exercise, the student and the version.
"""

from __future__ import annotations

import copy
import csv
import json
import re
from pathlib import Path

from ..errors import ParameterError

__all__ = ["strip_notebook", "write_student_version", "personalise", "read_roster",
           "notebook_exercise", "PLACEHOLDER", "MARKERS"]

_GIVEN_CALL = re.compile(r'vx\.given\(\s*"(ex\d\d[a-z]?)"\s*\)')

PLACEHOLDER = "YOUR CODE HERE"
MARKERS = {"SOLUTION": ("### BEGIN SOLUTION", "### END SOLUTION"),
           "HIDDEN TESTS": ("### BEGIN HIDDEN TESTS", "### END HIDDEN TESTS")}
_ALL = tuple(m for pair in MARKERS.values() for m in pair)


def _source(cell) -> list[str]:
    src = cell.get("source", "")
    text = "".join(src) if isinstance(src, list) else str(src)
    return text.split("\n")


def _marker(line: str) -> str | None:
    s = line.strip()
    for m in _ALL:
        if s == m or (s.startswith("#") and s.lstrip("# ").strip() == m.lstrip("# ")):
            return m
    return None


def _strip_lines(lines: list[str], where: str, *, markdown: bool) -> list[str]:
    out, inside, start = [], None, 0
    for i, line in enumerate(lines):
        m = _marker(line)
        if m is None:
            if inside is None:
                out.append(line)
            continue
        kind = next(k for k, (b, e) in MARKERS.items() if m in (b, e))
        begin = m == MARKERS[kind][0]
        if begin:
            if inside is not None:
                raise ParameterError(f"{where}: line {i + 1} opens {m!r} inside an open "
                                     f"{MARKERS[inside][0]!r} block (line {start + 1})")
            inside, start = kind, i
            if kind == "SOLUTION" and markdown:
                out.append("*YOUR ANSWER HERE*")
        else:
            if inside != kind:
                raise ParameterError(f"{where}: line {i + 1} closes {m!r} but no such block is open")
            inside = None
    if inside is not None:
        raise ParameterError(f"{where}: {MARKERS[inside][0]!r} on line {start + 1} is never closed")
    return out


def strip_notebook(nb: dict, *, name: str = "notebook") -> dict:
    """Return the student version of a solved notebook (a new dict; ``nb`` is unchanged).

    Raises
    ------
    ParameterError
        If a marker block is not closed, is closed twice or nests inside another block; the
        message names the notebook, the cell and the line.
    """
    if not isinstance(nb, dict) or "cells" not in nb:
        raise ParameterError(f"{name} must be a notebook (a dict with 'cells'); got {type(nb).__name__}")
    nb = copy.deepcopy(nb)
    for c, cell in enumerate(nb["cells"]):
        where = f"{name}, cell {c}"
        lines = _source(cell)
        had_solution = any(_marker(x) == MARKERS["SOLUTION"][0] for x in lines)
        new = _strip_lines(lines, where, markdown=cell.get("cell_type") == "markdown")
        if cell.get("cell_type") == "code":
            while new and not new[-1].strip():
                new.pop()
            if had_solution and not any(PLACEHOLDER in x for x in new):
                new += [f"# {PLACEHOLDER}", "raise NotImplementedError()"]
            cell["outputs"] = []
            cell["execution_count"] = None
            cell.get("metadata", {}).pop("execution", None)
        parts = "\n".join(new).split("\n")
        cell["source"] = [p + "\n" for p in parts[:-1]] + ([parts[-1]] if parts[-1] else [])
    return nb


def notebook_exercise(nb: dict) -> str | None:
    """The exercise a notebook states its data for (its ``vx.given("exNN")`` call), or None."""
    meta = (nb.get("metadata") or {}).get("vibkit") or {}
    if isinstance(meta, dict) and isinstance(meta.get("exercise"), str):
        return meta["exercise"]
    for cell in nb.get("cells", []):
        m = re.search(r'vx\.given\(\s*"(ex\d\d[a-z]?)"', "\n".join(_source(cell)))
        if cell.get("cell_type") == "code" and m:
            return m.group(1)
    return None


def personalise(nb: dict, *, name: str = "notebook", student: str | None = None,
                self_study: bool = False) -> dict:
    """The student version of a solved notebook: the single version, ``student``'s graded
    variant, or the self-study version (a new dict)."""
    from . import module
    from .selfstudy import encode, extract_solutions
    from .variants import check_student_id, draw

    if student is not None and self_study:
        raise ParameterError("a graded variant (student=...) never carries solutions; choose "
                             "student or self_study")
    solutions = extract_solutions(nb) if self_study else None
    out = strip_notebook(nb, name=name)
    exercise = notebook_exercise(nb)
    meta = {"exercise": exercise, "student": student,
            "version": "graded" if student else "self-study" if self_study else "single"}
    if student is not None or self_study:
        if exercise is None:
            raise ParameterError(f"{name} has no setup cell with vx.given(\"exNN\"); a variant or "
                                 "self-study version needs it")
        cell = next(c for c in out["cells"] if c.get("cell_type") == "code"
                    and _GIVEN_CALL.search("\n".join(_source(c))))
        text = "\n".join(_source(cell))
        if student is not None:
            check_student_id(student)
            data = draw(module(exercise), student)
            call = f'vx.given("{exercise}", student="{student}", data={data!r})'
            text = _GIVEN_CALL.sub(lambda m: call, text, count=1)
        else:
            lines = text.split("\n")
            i = next(i for i, x in enumerate(lines) if _GIVEN_CALL.search(x))
            lines.insert(i + 1, f'vx.self_study("{exercise}", solutions="{encode(solutions)}")')
            text = "\n".join(lines)
        parts = text.split("\n")
        cell["source"] = [p + "\n" for p in parts[:-1]] + ([parts[-1]] if parts[-1] else [])
    out.setdefault("metadata", {})["vibkit"] = meta
    return out


def read_roster(path) -> list:
    """Student ids from a roster file: the first column of each non-empty row (a header row
    "student" / "id" / "student_id" is skipped)."""
    from .variants import check_student_id

    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"roster must be an existing file with one student id per row; got "
                             f"{str(path)!r}")
    ids, seen = [], {}
    with path.open(newline="", encoding="utf-8-sig") as fh:
        for row_no, row in enumerate(csv.reader(fh), start=1):
            sid = row[0].strip() if row and row[0].strip() else None
            if sid is None or (row_no == 1 and sid.lower() in ("student", "id", "student_id")):
                continue
            check_student_id(sid, where=f"{path.name}, row {row_no}")
            if sid in seen:
                raise ParameterError(f"{path.name}: student id {sid!r} on rows {seen[sid]} and {row_no}")
            seen[sid] = row_no
            ids.append(sid)
    if not ids:
        raise ParameterError(f"{path.name} lists no student ids (one per row expected)")
    return ids


def write_student_version(src, out_dir, *, overwrite: bool = False, student: str | None = None,
                          self_study: bool = False) -> Path:
    """Read the solved notebook ``src``, write its student version into ``out_dir``.

    Returns the path written (same file name as ``src``).  ``out_dir`` is created if needed
    and must not be the folder of ``src`` (the solved version would be overwritten).  An
    existing file of the same name is replaced only with ``overwrite=True`` (it may hold a
    student's answers).  ``student`` / ``self_study``: see :func:`personalise`.
    """
    src, out_dir = Path(src), Path(out_dir)
    if not src.is_file():
        raise ParameterError(f"src must be an existing .ipynb file; got {str(src)!r}")
    if out_dir.exists() and out_dir.resolve() == src.parent.resolve():
        raise ParameterError(f"out_dir must differ from the folder of {src.name} "
                             "(the solved notebook would be overwritten)")
    try:
        nb = json.loads(src.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ParameterError(f"{src} is not a valid notebook (JSON error: {exc.msg} at line "
                             f"{exc.lineno})") from None
    version = personalise(nb, name=src.name, student=student, self_study=self_study)
    out_dir.mkdir(parents=True, exist_ok=True)
    dest = out_dir / src.name
    if dest.exists() and not overwrite:
        raise ParameterError(f"{dest} exists (it may hold a student's work); remove it or pass "
                             "overwrite=True (--force on the command line)")
    dest.write_text(json.dumps(version, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return dest
