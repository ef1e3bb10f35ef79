"""Immediate feedback for the homework notebooks in ``exercises/``.

Each exercise part has an id such as ``"ex01.K"``.  ``check(id, answer)`` compares a
student's answer with the one vibkit computes from the exercise's given data and returns a
:class:`Feedback` that says what is right, what is wrong and what to try next; typical
mistakes (Hz instead of rad/s, omega^2 instead of omega, the wrong normalisation, modes in
rows, a forgotten wall spring, ...) are recognised and named.  A bad answer (wrong type or
shape, NaN, sympy symbols left in) gives a readable "cannot be checked" message, never a
traceback.  The placeholder ``...`` gives "not answered yet".

Personal numbers: ``given(exercise, student=..., data=...)`` (the setup cell of a student's
variant) makes the checks use that student's data; in such a graded variant wrong answers get
the recognised-mistake hints but no entry-by-entry report, and the self-study helpers
(:func:`hint`, :func:`solution`) refuse.  The grader recomputes each student's data from the id.

Command line (``vibkit-exercises`` or ``python -m vibkit.exercises``)::

    vibkit-exercises student exercises/*.ipynb -o out/                      # one version
    vibkit-exercises student exercises/*.ipynb -o out/ --roster roster.csv  # one per student
    vibkit-exercises student exercises/*.ipynb -o out/ --self-study         # hints, solutions
    vibkit-exercises grade submissions/ -o grades.csv --jobs 2
    vibkit-exercises new ex14_my_topic
    vibkit-exercises list
"""

from __future__ import annotations

import sys
from pathlib import Path

from .errors import OptionError, ParameterError
from .exercise_data import _REGISTRY, _load
from .exercise_data import given as _given
from .exercise_data import module as _module
from .exercise_data import selfstudy as _selfstudy
from .exercise_data import variants as _variants
from .exercise_data.feedback import Feedback, Note, Report
from .exercise_data.student import strip_notebook, write_student_version

__all__ = ["Feedback", "Report", "Note", "check", "check_all", "exercise_ids", "given", "describe",
           "hint", "solution", "self_study", "make_student_version", "strip_notebook", "main"]


def _registry() -> dict:
    _load()
    return _REGISTRY


def exercise_ids(exercise: str | None = None) -> tuple[str, ...]:
    """Ids of every checkable part, or of one exercise's parts (``exercise_ids("ex02")``).

    Examples
    --------
    >>> from vibkit import exercises as vx
    >>> vx.exercise_ids("ex02")
    ('ex02.omega', 'ex02.X_first', 'ex02.X_mass', 'ex02.XtKX')
    """
    ids = tuple(_registry())
    if exercise is None:
        return ids
    exercises = sorted({i.split(".")[0] for i in ids})
    if exercise not in exercises:
        raise OptionError(f"exercise must be one of {', '.join(map(repr, exercises))}; got {exercise!r}")
    return tuple(i for i in ids if i.startswith(exercise + "."))


def _part(exercise_id: str):
    reg = _registry()
    if not isinstance(exercise_id, str) or exercise_id not in reg:
        prefix = exercise_id.split(".")[0] if isinstance(exercise_id, str) else ""
        near = [i for i in reg if i.startswith(prefix + ".")] or list(reg)
        raise OptionError(f"exercise_id must be one of {', '.join(map(repr, near))}; got {exercise_id!r}")
    return reg[exercise_id]


def given(exercise: str, *, student: str | None = None, data: dict | None = None) -> dict:
    """The given data of an exercise (SI units), the numbers the notebook states.

    Without ``student``: the single (default) version, and the self-study helpers work.  With
    ``student`` (a graded variant's setup cell): the checks of this exercise use ``data`` (the
    numbers written into that student's notebook; drawn from the id if omitted) until the
    kernel restarts; the grader recomputes the data from the id and reports a notebook whose
    data differ.

    Examples
    --------
    >>> from vibkit import exercises as vx
    >>> vx.given("ex02")
    {'m': 10.0, 'k': 4000.0}
    >>> g = vx.given("ex02", student="s001")
    >>> g
    {'m': 11.0, 'k': 2100.0}
    >>> vx.check("ex02.omega", [1.0, 2.0, 3.0]).hints[0]     # no entry-by-entry report
    'your omega does not match'
    >>> _ = vx.given("ex02")                                 # back to the single version
    """
    exercise_ids(exercise)     # validates the name
    if student is None:
        if data is not None:
            raise ParameterError("data belongs to a student's variant: pass student=... with it")
        _variants.deactivate(exercise)
        return _given(exercise)
    _variants.check_student_id(student)
    default = _given(exercise)
    if data is None:
        data = _variants.draw(_module(exercise), student)
    if not isinstance(data, dict):
        raise ParameterError(f"data must be a dict of the given data of {exercise}; got "
                             f"{type(data).__name__}")
    data = _variants.normalise(data)
    if set(data) != set(default):
        raise ParameterError(f"data of {exercise} must have the keys {sorted(default)}; got "
                             f"{sorted(data)}")
    _variants.activate(_variants.Variant(exercise, data, student, graded=True))
    return dict(data)


def describe(exercise_id: str) -> str:
    """What part ``exercise_id`` asks for (its title with units).

    Examples
    --------
    >>> from vibkit import exercises as vx
    >>> vx.describe("ex07.U_all")
    'transfer matrix U_all of the whole chain at the trial omega'
    """
    return _part(exercise_id).title


def check(exercise_id: str, answer) -> Feedback:
    """Check one answer and return actionable feedback.

    Parameters
    ----------
    exercise_id : str
        Which part, e.g. ``"ex01.K"`` (see :func:`exercise_ids`).
    answer : object
        The student's answer: an array-like (list, numpy array, sympy Matrix without symbols),
        a number, a dict of True/False flags or a letter, as the part asks.  ``...`` or None
        means "not answered yet".

    Returns
    -------
    Feedback
        ``.correct``, ``.status`` (``"correct"``, ``"incorrect"``, ``"invalid"``,
        ``"unanswered"``), ``.hints`` and ``.message``; displays as text or HTML.

    Raises
    ------
    OptionError
        Only for an unknown ``exercise_id`` (the message lists the valid ones).  A bad
        *answer* never raises.

    Notes
    -----
    Arrays match when ``max|answer - expected| <= 2e-3 max|expected|`` (answers typed from
    4-digit printouts pass; the recognised mistakes change values by far more).  Mode shapes
    asked for with unit modal mass may have either sign per column.

    Examples
    --------
    >>> from vibkit import exercises as vx
    >>> print(vx.check("ex02.omega", [1.4166, 3.9692, 5.7359]))
    [ex02.omega] natural frequencies omega [rad/s], ascending: not right yet.
      - frequencies must be in rad/s; you seem to have given Hz (f = omega / 2 pi): multiply by 2*pi
    >>> vx.check("ex02.omega", ...).status
    'unanswered'
    """
    part = _part(exercise_id)
    fb = part.check(answer)
    _selfstudy.record(part, fb.status)
    return fb


def hint(exercise_id: str) -> Note:
    """Self-study: one more hint for a part each call (refused in a graded variant).

    Examples
    --------
    >>> from vibkit import exercises as vx
    >>> print(vx.hint("ex01.M"))
    [ex01.M] mass matrix M [kg] of chain (a):
      1. M is diagonal: M[i, i] = m_(i+1).
      (2 more hint(s): call vx.hint('ex01.M') again)
    """
    return _selfstudy.hint(_part(exercise_id))


def solution(exercise_id: str) -> Note:
    """Self-study: the worked solution of a part, after it failed its check
    :data:`~vibkit.exercise_data.selfstudy.SOLUTION_AFTER` times (self-study version only)."""
    return _selfstudy.solution(_part(exercise_id))


def self_study(exercise: str, solutions: str, *, after: int = _selfstudy.SOLUTION_AFTER) -> None:
    """Turn on the self-study mode of ``exercise`` (the self-study version's setup cell)."""
    exercise_ids(exercise)
    _selfstudy.register(exercise, solutions, after)


def check_all(answers: dict) -> Report:
    """Check several answers at once, ``{exercise_id: answer}``; returns a :class:`Report`.

    Examples
    --------
    >>> from vibkit import exercises as vx
    >>> r = vx.check_all({"ex04.why_D": "b", "ex04.drift": ...})
    >>> print(r)
    ex04.why_D  correct           why D = K^-1 M cannot be used here
    ex04.drift  not answered yet  velocity beta [m/s] of the rigid-body motion alpha + beta t
    1 of 2 parts correct (1 answered).
    """
    if not isinstance(answers, dict):
        raise OptionError(f"answers must be a dict {{exercise_id: answer}}; got {type(answers).__name__}")
    return Report(tuple(check(k, v) for k, v in answers.items()))


def make_student_version(src, out_dir, *, overwrite: bool = False, student: str | None = None,
                         self_study: bool = False) -> Path:
    """Write the student version of the solved notebook ``src`` into ``out_dir``.

    Solution blocks are removed (the ``name = ...  # YOUR CODE HERE`` placeholder stays),
    hidden tests dropped, outputs cleared.  ``student``: that student's graded variant (their
    numbers in the setup cell); ``self_study``: the self-study version (worked solutions for
    :func:`solution`).  See :mod:`vibkit.exercise_data.student`.
    """
    return write_student_version(src, out_dir, overwrite=overwrite, student=student,
                                 self_study=self_study)


def main(argv=None) -> int:
    """Command-line entry point (see :mod:`vibkit.exercise_data.cli`)."""
    from .exercise_data.cli import main as _main

    return _main(argv)


if __name__ == "__main__":   # pragma: no cover
    sys.exit(main())
