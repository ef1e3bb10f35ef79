"""Self-study mode: progressive hints and, after enough failed checks, the worked solution.

The worked solutions are not part of the library: ``vibkit-exercises student --self-study``
takes them from the solved notebook (the ``### BEGIN SOLUTION`` blocks of the cell that
computes each part, with the part's statement and its note) and hands them to the self-study
version's setup cell, ``vx.self_study("ex02", solutions="...")`` (compressed, so the answer is
not read by accident).  A graded variant (``vx.given(ex, student=...)``) has none, and
:func:`hint` and :func:`solution` refuse there.
"""

from __future__ import annotations

import ast
import base64
import json
import zlib
from collections import Counter

from ..errors import OptionError, ParameterError
from .feedback import Note
from .variants import current

__all__ = ["SOLUTION_AFTER", "extract_solutions", "encode", "register", "hint", "solution",
           "record", "reset"]

#: Failed checks of a part before its worked solution opens.
SOLUTION_AFTER = 3

_FAILED: Counter = Counter()      # part id -> failed checks in this kernel
_SHOWN: Counter = Counter()       # part id -> hints shown
_BOOKS: dict = {}                 # exercise -> {"solutions": {part: {...}}, "after": int}


def _text(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else str(src)


def _checked_ids(code: str) -> list:
    """Part ids named by vx.check("id", ...) calls in one code cell."""
    try:
        tree = ast.parse(code)
    except SyntaxError:
        return []
    out = []
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) == "check"
                and node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
            out.append(node.args[0].value)
    return out


def _solution_code(code: str) -> str:
    lines, inside, out = code.split("\n"), False, []
    for line in lines:
        s = line.strip()
        if s.endswith("BEGIN SOLUTION"):
            inside = True
            continue
        if s.endswith("END SOLUTION"):
            inside = False
            continue
        if inside or "YOUR CODE HERE" not in line:
            out.append(line)
    return "\n".join(out).strip("\n")


def extract_solutions(nb: dict) -> dict:
    """``{part id: {"statement": markdown, "code": solution code}}`` of a solved notebook: for
    each check cell, the nearest code cell above it with a solution block, and the markdown
    cell above that one."""
    cells = nb.get("cells", [])
    out = {}
    for i, cell in enumerate(cells):
        if cell.get("cell_type") != "code":
            continue
        for pid in _checked_ids(_text(cell)):
            j = i - 1
            while j >= 0 and not (cells[j].get("cell_type") == "code" and "BEGIN SOLUTION" in _text(cells[j])):
                j -= 1
            if j < 0 or pid in out:
                continue
            k = j - 1
            while k >= 0 and cells[k].get("cell_type") != "markdown":
                k -= 1
            out[pid] = {"statement": _text(cells[k]).strip() if k >= 0 else "",
                        "code": _solution_code(_text(cells[j]))}
    return out


def encode(solutions: dict) -> str:
    """The solutions as one compressed ASCII string (for the setup cell)."""
    raw = json.dumps(solutions, ensure_ascii=False, sort_keys=True).encode()
    return base64.b64encode(zlib.compress(raw, 9)).decode("ascii")


def _decode(blob: str) -> dict:
    try:
        return json.loads(zlib.decompress(base64.b64decode(blob.encode("ascii"))))
    except (ValueError, zlib.error, UnicodeError):
        raise ParameterError("solutions must be the string vibkit-exercises wrote into the "
                             "self-study notebook; it could not be read") from None


def _graded(exercise: str) -> bool:
    v = current(exercise)
    return v is not None and v.graded


def register(exercise: str, solutions: str, after: int = SOLUTION_AFTER) -> None:
    """Turn on the self-study mode of ``exercise`` in this kernel (the setup cell does it)."""
    if _graded(exercise):
        raise OptionError(f"{exercise} runs a graded variant here; the self-study mode (hints and "
                          "solutions) is for the self-study version only")
    if not isinstance(after, int) or after < 0:
        raise ParameterError(f"after must be a whole number >= 0; got {after!r}")
    _BOOKS[exercise] = {"solutions": _decode(solutions), "after": after}


def record(part, status: str) -> None:
    """Count a failed check (``incorrect`` or ``invalid``) of ``part``."""
    if status in ("incorrect", "invalid"):
        _FAILED[part.id] += 1


def reset() -> None:
    """Forget the self-study state of this kernel (hints shown, failed checks, solutions)."""
    _FAILED.clear()
    _SHOWN.clear()
    _BOOKS.clear()


def _refuse_graded(part, what: str) -> None:
    if _graded(part.exercise):
        raise OptionError(f"{what} is not available in a graded variant ({part.exercise} was "
                          "opened with a student id); vx.check(...) still gives feedback")


def hint(part) -> Note:
    """One more hint each call (the part's hint, its further hints, then each recognised
    mistake to avoid)."""
    _refuse_graded(part, "vx.hint")
    levels = part.hint_levels()
    if not levels:
        return Note(part.id, part.title, (), "this part has no hints", shown=False)
    n = min(_SHOWN[part.id] + 1, len(levels))
    new = _SHOWN[part.id] < len(levels)
    _SHOWN[part.id] = n
    if n < len(levels):
        foot = f"{len(levels) - n} more hint(s): call vx.hint({part.id!r}) again"
    else:
        foot = "no more hints" + _solution_footer(part)
    return Note(part.id, part.title, tuple(levels[:n]), foot, shown=new)


def _solution_footer(part) -> str:
    book = _BOOKS.get(part.exercise)
    if book is None:
        return ""
    left = book["after"] - _FAILED[part.id]
    if left > 0:
        return f"; the worked solution opens after {left} more failed check(s)"
    return f"; vx.solution({part.id!r}) shows the worked solution"


def solution(part) -> Note:
    """The worked solution of ``part`` (statement, code, what to notice), once the part has
    failed its check ``after`` times (self-study version only)."""
    _refuse_graded(part, "vx.solution")
    book = _BOOKS.get(part.exercise)
    if book is None:
        raise OptionError(f"no worked solutions are loaded for {part.exercise}: they come with the "
                          "self-study version of the notebook (vibkit-exercises student --self-study)")
    entry = book["solutions"].get(part.id)
    if entry is None:
        raise OptionError(f"the self-study notebook has no worked solution for {part.id}")
    left = book["after"] - _FAILED[part.id]
    if left > 0:
        return Note(part.id, part.title, (), f"the worked solution opens after {left} more failed "
                    f"check(s) of {part.id}; vx.hint({part.id!r}) meanwhile", shown=False)
    lines = tuple(x for x in (entry["statement"], part.note) if x)
    return Note(part.id, part.title, lines, "", code=entry["code"])
