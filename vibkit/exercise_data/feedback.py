"""Feedback objects returned by the homework checks (:mod:`vibkit.exercises`).

A :class:`Feedback` says whether one answer is right, and if not, what is wrong and what to
try next.  A :class:`Report` collects the feedback of a whole notebook.  Both print the same
deterministic text (nbval compares it) and render as a small coloured box in Jupyter.
"""

from __future__ import annotations

import html
from dataclasses import dataclass

__all__ = ["Feedback", "Report", "Note", "STATUSES"]

#: The four outcomes of a check, in the order a student meets them.
STATUSES = ("unanswered", "invalid", "incorrect", "correct")

_LABEL = {"unanswered": "not answered yet", "invalid": "cannot be checked",
          "incorrect": "not right yet", "correct": "correct"}
_COLOUR = {"unanswered": "#6c757d", "invalid": "#b35c00", "incorrect": "#b00020",
           "correct": "#1b7f3b"}


@dataclass(frozen=True)
class Feedback:
    """The outcome of checking one answer.

    Attributes
    ----------
    exercise : str
        The part checked, e.g. ``"ex01.K"``.
    title : str
        What the part asks for, with units, e.g. ``"stiffness matrix K [N/m]"``.
    status : {"unanswered", "invalid", "incorrect", "correct"}
        ``"unanswered"``: the placeholder ``...`` (or None) is still there.
        ``"invalid"``: the answer has the wrong type or shape to be compared.
        ``"incorrect"``: comparable but wrong.  ``"correct"``: matches vibkit's answer.
    hints : tuple of str
        What is right, what is wrong and what to try next (may be empty).
    """

    exercise: str
    title: str
    status: str
    hints: tuple = ()

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}; got {self.status!r}")
        object.__setattr__(self, "hints", tuple(str(h) for h in self.hints))

    @property
    def correct(self) -> bool:
        """True only for a correct answer."""
        return self.status == "correct"

    @property
    def answered(self) -> bool:
        """False while the placeholder is still in place."""
        return self.status != "unanswered"

    @property
    def message(self) -> str:
        """The full feedback text (what ``print(feedback)`` shows)."""
        head = f"[{self.exercise}] {self.title}: {_LABEL[self.status]}."
        return "\n".join([head, *(f"  - {h}" for h in self.hints)])

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return self.message

    def _repr_html_(self) -> str:
        colour = _COLOUR[self.status]
        items = "".join(f"<li>{html.escape(h)}</li>" for h in self.hints)
        body = f"<ul style='margin:0.2em 0 0 0'>{items}</ul>" if items else ""
        return (f"<div style='border-left:4px solid {colour};padding:0.2em 0.6em'>"
                f"<b>[{html.escape(self.exercise)}]</b> {html.escape(self.title)}: "
                f"<b style='color:{colour}'>{_LABEL[self.status]}</b>.{body}</div>")


@dataclass(frozen=True)
class Report:
    """Feedback for several parts (see :func:`vibkit.exercises.check_all`).

    Attributes
    ----------
    items : tuple of Feedback
    """

    items: tuple

    @property
    def correct(self) -> bool:
        """True if every part is correct."""
        return all(f.correct for f in self.items)

    @property
    def n_correct(self) -> int:
        """Number of correct parts."""
        return sum(f.correct for f in self.items)

    @property
    def n_answered(self) -> int:
        """Number of parts whose placeholder has been replaced."""
        return sum(f.answered for f in self.items)

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self):
        return iter(self.items)

    @property
    def message(self) -> str:
        """One line per part, then a total."""
        width = max((len(f.exercise) for f in self.items), default=0)
        lines = [f"{f.exercise:<{width}}  {_LABEL[f.status]:<17} {f.title}" for f in self.items]
        lines.append(f"{self.n_correct} of {len(self.items)} parts correct "
                     f"({self.n_answered} answered).")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return self.message

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td><code>{html.escape(f.exercise)}</code></td>"
            f"<td style='color:{_COLOUR[f.status]}'>{_LABEL[f.status]}</td>"
            f"<td>{html.escape(f.title)}</td></tr>" for f in self.items)
        return (f"<table>{rows}</table><p>{self.n_correct} of {len(self.items)} parts correct "
                f"({self.n_answered} answered).</p>")


@dataclass(frozen=True)
class Note:
    """Text the self-study helpers show (:func:`vibkit.exercises.hint`, ``solution``).

    Attributes
    ----------
    exercise : str
        The part, e.g. ``"ex01.K"``.
    title : str
        What the part asks for.
    lines : tuple of str
        The hints (or the worked solution) shown.
    footer : str
        What comes next (more hints, when the solution opens).
    shown : bool
        False if nothing new could be shown (no more hints, solution still locked).
    code : str
        Worked solution code (empty for hints).
    """

    exercise: str
    title: str
    lines: tuple = ()
    footer: str = ""
    shown: bool = True
    code: str = ""

    @property
    def message(self) -> str:
        out = [f"[{self.exercise}] {self.title}:"]
        out += [f"  {i + 1}. {h}" for i, h in enumerate(self.lines)]
        if self.code:
            out += ["", *("    " + x for x in self.code.split("\n"))]
        if self.footer:
            out.append(f"  ({self.footer})")
        return "\n".join(out)

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return self.message

    def _repr_html_(self) -> str:
        items = "".join(f"<li>{html.escape(h)}</li>" for h in self.lines)
        code = f"<pre>{html.escape(self.code)}</pre>" if self.code else ""
        foot = f"<p><i>{html.escape(self.footer)}</i></p>" if self.footer else ""
        return (f"<div style='border-left:4px solid #1f5fa8;padding:0.2em 0.6em'>"
                f"<b>[{html.escape(self.exercise)}]</b> {html.escape(self.title)}"
                f"<ol style='margin:0.2em 0 0 0'>{items}</ol>{code}{foot}</div>")
