"""One checkable part of a homework exercise, and how an answer is compared with it.

A :class:`Part` knows the expected answer (computed by vibkit on first use), the kind of
answer (array, frequencies, mode shapes, scalar, yes/no flags, multiple choice) and a list of
typical mistakes, each with the hint a student should read.  :meth:`Part.check` turns any
student answer into a :class:`~vibkit.exercise_data.feedback.Feedback`; it never raises for
a bad answer (wrong type, shape, NaN, sympy symbols): those give ``status="invalid"`` with a
message saying what was expected.

Comparison: arrays match when ``max|a - e| <= rtol * max|e|`` (default ``rtol = 2e-3``, so
answers typed from 4-digit printouts are accepted while the typical mistakes, which change
values by 10 % or more, are not).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .feedback import Feedback

__all__ = ["Part", "KINDS", "close", "parallel", "to_array", "InvalidAnswer"]

KINDS = ("array", "frequencies", "modes", "scalar", "flags", "choice")
_TWO_PI = 2 * np.pi


class InvalidAnswer(Exception):
    """Internal: the answer cannot be compared (carries the student-facing message)."""


def close(a, e, rtol: float, *, elementwise: bool = False) -> bool:
    """True if arrays ``a`` and ``e`` have the same shape and agree to ``rtol * max|e|``.

    With ``elementwise`` every entry must agree to ``rtol * |e_ij|`` (plus ``1e-12 max|e|``):
    for arrays whose entries have different units, such as transfer matrices.
    """
    a, e = np.asarray(a), np.asarray(e)
    if a.shape != e.shape:
        return False
    scale = max(float(np.max(np.abs(e))) if e.size else 0.0, 1e-300)
    if elementwise:
        return bool(np.all(np.abs(a - e) <= rtol * np.abs(e) + 1e-12 * scale))
    return bool(np.max(np.abs(a - e), initial=0.0) <= rtol * scale)


def parallel(v, w, rtol: float = 2e-3) -> bool:
    """True if vector ``v`` is a non-zero multiple of ``w`` (to ``rtol``)."""
    v, w = np.asarray(v), np.asarray(w)
    if v.shape != w.shape or not np.any(w):
        return False
    s = np.dot(v, w) / np.dot(w, w)
    return bool(s != 0 and close(v / s, w, rtol))


def to_array(answer, *, complex_ok: bool = False, what: str = "an array of numbers",
             nan_hint: str = "") -> np.ndarray:
    """Read a student answer (list, numpy array, sympy Matrix) as a float/complex array.

    ``nan_hint`` replaces the default advice for a NaN entry (e.g. where a NaN most likely
    comes from the square root of a rounding-level negative eigenvalue).
    """
    mod = type(answer).__module__ or ""
    if mod.startswith("sympy"):
        syms = getattr(answer, "free_symbols", set())
        if syms:
            names = ", ".join(sorted(str(s) for s in syms))
            raise InvalidAnswer(f"your answer still contains the symbols {names}; substitute the "
                                "given numbers, e.g. expr.subs({...}), before checking")
        answer = answer.tolist() if hasattr(answer, "tolist") else complex(answer)
    if isinstance(answer, (str, bytes, dict, set)) or callable(answer):
        raise InvalidAnswer(f"expected {what}; got a {type(answer).__name__}")
    try:
        arr = np.array(answer, dtype=complex)
    except (TypeError, ValueError):
        raise InvalidAnswer(f"expected {what}; could not read your {type(answer).__name__} as "
                            "numbers (are all rows the same length?)") from None
    if not np.all(np.isfinite(arr)):
        if nan_hint and np.any(np.isnan(arr)):
            where = ", ".join(str(int(i)) for i in np.flatnonzero(np.isnan(arr))[:4])
            raise InvalidAnswer(f"your answer contains NaN (entry {where}); {nan_hint}")
        raise InvalidAnswer("your answer contains NaN or infinity; check for a division by zero "
                            "(for example 1/omega of a rigid-body mode)")
    if complex_ok:
        return arr
    if np.any(arr.imag != 0):
        raise InvalidAnswer(f"expected real numbers; your answer is complex (largest imaginary "
                            f"part {np.max(np.abs(arr.imag)):.3g}): take .real only if the "
                            "imaginary part should vanish")
    return arr.real.copy()


_SQRT_NAN_HINT = ("a NaN among frequencies comes from np.sqrt of a negative number: an "
                  "eigenvalue omega^2 that should be 0 (a rigid-body mode) is computed as a "
                  "rounding-level negative value such as -1e-15; clip it to 0 (np.clip(lam, 0, None) "
                  "or np.maximum(lam, 0)) before the square root")


def _fmt(x) -> str:
    x = complex(x)
    if x.imag == 0:
        return f"{x.real:.6g}"
    return f"{x.real:.6g}{x.imag:+.6g}j"


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


@dataclass(frozen=True, eq=False)
class Part:
    """A checkable part of an exercise.

    Parameters
    ----------
    id : str
        ``"ex01.K"`` style identifier (exercise, dot, answer name).
    title : str
        What is asked, with units; shown in every message.
    kind : {"array", "frequencies", "modes", "scalar", "flags", "choice"}
    expected : callable
        ``expected()`` returns the reference answer, computed by vibkit (cached by the caller).
    symbol : str
        Name of the answer in messages (``"K"``).
    unit : str
        Unit of the answer, shown with numbers.
    mistakes : callable, optional
        ``mistakes()`` returns ``[(wrong, hint), ...]``; ``wrong`` is a value (compared like the
        answer) or a predicate ``wrong(answer_array) -> bool``.  Checked before the generic
        ones; every entry that matches contributes its hint (once), so combined slips are all
        named.  The generic diagnosis of mode shapes likewise reports rows, order and scaling
        together.
    hint : str
        Shown when the answer is wrong in no recognised way.
    note : str
        Shown with a correct answer (what to notice).
    rtol : float
        Relative tolerance of the comparison.
    complex_ok : bool
        Accept complex answers (harmonic amplitudes).
    normalization : {"mass", "first", None}
        For ``kind="modes"``: the scaling asked for (None: any scaling of each column).
    mass : callable, optional
        For ``kind="modes"``: ``mass()`` returns M, used to diagnose the normalisation.
    choices : dict, optional
        For ``kind="choice"``: ``{letter: (is_correct, explanation)}``.
    flags : dict, optional
        For ``kind="flags"``: ``{key: {True: explanation, False: explanation}}``.
    periodic : bool
        The answer is an angle [rad]: it is compared modulo 2 pi.
    elementwise : bool
        Compare entry by entry (relative to each entry), for arrays mixing units.
    generic : bool
        Try the generic mistakes of the kind (factor 2, Hz, transposed, ...); False for
        answers such as counts where they make no sense.
    points : float
        What the part is worth in the grade (``vibkit-exercises grade``).
    flagged : tuple of str
        Dotted names of the vibkit callables that compute this answer outright
        (``"vibkit.modes"``, ``"vibkit.mstmm.Chain.transfer_matrix"``): the grader flags (does
        not zero) the part when the student's code calls one of them.
    hints : tuple of str
        Further hints after ``hint``, revealed one per call of ``vx.hint(part)`` in the
        self-study version (the recognised mistakes follow them).
    variable : str, optional
        The notebook's name for the answer (default: the id after the dot).
    """

    id: str
    title: str
    kind: str
    expected: Callable[[], Any]
    symbol: str = "answer"
    unit: str = ""
    mistakes: Callable[[], list] = field(default=list)
    hint: str = ""
    note: str = ""
    rtol: float = 2e-3
    complex_ok: bool = False
    normalization: str | None = None
    mass: Callable[[], np.ndarray] | None = None
    choices: dict | None = None
    flags: dict | None = None
    periodic: bool = False
    generic: bool = True
    elementwise: bool = False
    points: float = 1.0
    flagged: tuple = ()
    hints: tuple = ()
    variable: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}; got {self.kind!r}")
        if not (isinstance(self.points, (int, float)) and self.points >= 0):
            raise ValueError(f"points must be a number >= 0; got {self.points!r}")
        object.__setattr__(self, "flagged", tuple(self.flagged))
        object.__setattr__(self, "hints", tuple(self.hints))
        if self.variable is None:
            object.__setattr__(self, "variable", self.id.split(".", 1)[1])

    @property
    def exercise(self) -> str:
        """The exercise this part belongs to (``"ex02"``)."""
        return self.id.split(".", 1)[0]

    @property
    def graded(self) -> bool:
        """True while a graded variant of this part's exercise is active: wrong answers then
        get the recognised-mistake hints but no entry-by-entry report."""
        from .variants import current

        v = current(self.exercise)
        return v is not None and v.graded

    def hint_levels(self) -> list:
        """The progressive hints of the self-study mode: ``hint``, ``hints``, then the hint of
        each recognised mistake (computed from the active data)."""
        out = [self.hint] if self.hint else []
        out += list(self.hints)
        try:
            out += [h for _wrong, h in self.mistakes()]
        except Exception:    # noqa: BLE001 - a mistake catalogue that fails only loses hints
            pass
        return list(dict.fromkeys(h for h in out if h))

    # -- public -----------------------------------------------------------------------------
    def check(self, answer) -> Feedback:
        """Compare ``answer`` with the expected one and explain the result."""
        if answer is None or answer is Ellipsis:
            return self._fb("unanswered", [f"replace the placeholder `...` with your {self.symbol}, "
                                           "run that cell, then run this check again"])
        try:
            if self.kind == "choice":
                return self._check_choice(answer)
            if self.kind == "flags":
                return self._check_flags(answer)
            a = self._read(answer)
            return self._check_numbers(a)
        except InvalidAnswer as exc:
            return self._fb("invalid", [str(exc)])

    # -- helpers ------------------------------------------------------------------------------
    def _close(self, a, e) -> bool:
        return close(a, e, self.rtol, elementwise=self.elementwise)

    def _fb(self, status: str, hints) -> Feedback:
        return Feedback(self.id, self.title, status, tuple(hints))

    def _read(self, answer) -> np.ndarray:
        # objects students may hand in directly
        if self.kind == "frequencies" and hasattr(answer, "omega") and hasattr(answer, "shapes"):
            answer = answer.omega
        elif self.kind == "modes" and hasattr(answer, "omega") and hasattr(answer, "shapes"):
            answer = answer.shapes
        elif type(answer).__name__ == "System":
            raise InvalidAnswer(f"expected the array {self.symbol}, not a whole System; "
                                f"hand in the matrix itself (e.g. sys.K or sys.M)")
        what = "a number" if self.kind == "scalar" else "an array of numbers"
        nan_hint = _SQRT_NAN_HINT if self.kind == "frequencies" else ""
        a = to_array(answer, complex_ok=self.complex_ok, what=what, nan_hint=nan_hint)
        if self.kind == "scalar":
            if a.size != 1:
                raise InvalidAnswer(f"expected a single number{_unit(self.unit)}; got an array of "
                                    f"shape {a.shape}")
            a = a.reshape(())
        return a

    def _matches(self, wrong, a) -> bool:
        if callable(wrong):
            try:
                return bool(wrong(a))
            except (ValueError, IndexError, TypeError, np.linalg.LinAlgError):
                return False
        if self.periodic:
            return self._equal(a, np.asarray(wrong))
        return self._close(a, wrong)

    def _check_numbers(self, a: np.ndarray) -> Feedback:
        e = np.asarray(self.expected())
        if self._equal(a, e):
            return self._fb("correct", [self.note] if self.note else [])
        found = [hint for wrong, hint in self.mistakes() if self._matches(wrong, a)]
        if found:      # every recognised slip, once each, in catalogue order
            return self._fb("incorrect", list(dict.fromkeys(found)))
        generic = {"frequencies": self._generic_frequencies, "modes": self._generic_modes,
                   "scalar": self._generic_scalar}.get(self.kind, self._generic_array)(a, e) \
            if self.generic else []
        if generic:
            return self._fb("incorrect", generic)
        if a.shape != e.shape:
            return self._fb("invalid", [self._shape_message(a, e)])
        if self.kind == "modes" and e.ndim == 1:
            return self._fb("incorrect", [f"{self.symbol} is not a multiple of the expected shape"]
                            + ([self.hint] if self.hint else []))
        return self._fb("incorrect", self._entry_report(a, e))

    def _equal(self, a, e) -> bool:
        if self.periodic and a.shape == e.shape:
            d = np.angle(np.exp(1j * (a - e)))
            return bool(np.max(np.abs(d), initial=0.0) <= self.rtol * max(float(np.max(np.abs(e))), 1.0))
        if self.kind != "modes":
            return self._close(a, e)
        if a.shape != e.shape:
            return False
        if e.ndim == 1:
            return self._parallel(a, e)
        if self.normalization == "first":
            return self._close(a, e)
        b = self._align(a, e, allow_scale=self.normalization is None)
        return b is not None and self._close(b, e)

    @staticmethod
    def _align(a, e, *, allow_scale: bool):
        """a with each column's sign (or scale) fitted to e; None if a column is zero."""
        num = np.sum(a * e, axis=0)
        den = np.sum(e * e, axis=0)
        if allow_scale:
            s = num / den
        else:
            s = np.sign(num)
        if np.any(s == 0):
            return None
        return a / s if allow_scale else a * s

    def _shape_message(self, a, e) -> str:
        msg = f"{self.symbol} must have shape {e.shape}; yours has shape {a.shape}"
        if a.ndim == 1 and e.ndim == 2 and e.shape[0] == e.shape[1] == a.size:
            off = e - np.diag(np.diag(e))
            if not np.any(off):
                return msg + ": that looks like the diagonal only; build the matrix with np.diag(...)"
        if a.size == e.size:
            return msg + ": the numbers may be right but arranged differently; check rows vs columns"
        if e.ndim >= 1 and a.ndim >= 1 and a.shape[0] != e.shape[0]:
            return msg + f" (one row per degree of freedom: {e.shape[0]} rows)"
        return msg

    def _entry_report(self, a, e) -> list:
        scale = max(float(np.max(np.abs(e))), 1e-300)
        tol = self.rtol * np.abs(e) + 1e-12 * scale if self.elementwise else self.rtol * scale
        bad = np.argwhere(np.abs(a - e) > tol)
        if self.graded:      # no entry-by-entry report: it would locate the answer
            return [f"your {self.symbol} does not match"] + ([self.hint] if self.hint else [])
        if e.ndim == 0:
            out = [f"your {self.symbol} = {_fmt(a)}{_unit(self.unit)} does not match"]
        else:
            names = [f"{self.symbol}[{', '.join(str(int(i)) for i in idx)}]" for idx in bad[:4]]
            more = f" and {len(bad) - 4} more" if len(bad) > 4 else ""
            ok = a.size - len(bad)
            out = [f"{len(bad)} of {a.size} entries do not match: {', '.join(names)}{more}"
                   + (f" (the other {ok} are right)" if ok else "")]
        if self.hint:
            out.append(self.hint)
        return out

    # -- generic mistakes by kind ----------------------------------------------------------------
    def _generic_array(self, a, e) -> list:
        if a.shape != e.shape:
            return []
        if e.ndim == 2 and not close(e, e.T, 1e-12) and self._close(a.T, e):
            return [f"{self.symbol} is transposed: rows and columns are swapped (try {self.symbol}.T)"]
        if self._close(-a, e):
            return [f"{self.symbol} has the wrong sign everywhere; check the sign convention"]
        if self.complex_ok and self._close(np.conj(a), e):
            return [f"{self.symbol} is the complex conjugate of the answer: with x(t) = Re(X e^(i Omega t)) "
                    "the damping term is +i Omega C"]
        if e.ndim == 2 and e.shape[0] == e.shape[1]:
            if close(e, e.T, 1e-12) and not self._close(a, a.T):
                diff = np.abs(a - a.T)
                i, j = np.unravel_index(int(np.argmax(diff)), diff.shape)
                return [f"{self.symbol} must be symmetric, but {self.symbol}[{i}, {j}] = {_fmt(a[i, j])} "
                        f"and {self.symbol}[{j}, {i}] = {_fmt(a[j, i])}"]
            d = np.eye(e.shape[0], dtype=bool)
            if np.any(e[~d]) and self._close(np.where(d, a, -a), e):
                return [f"the diagonal of {self.symbol} is right but every off-diagonal entry has the wrong "
                        "sign: an element joining coordinates i and j gives a negative "
                        f"{self.symbol}[i, j] (it pulls the two back towards each other)"]
        ratio = self._ratio(a, e)
        if ratio is not None:
            return [f"your {self.symbol} is {ratio:.4g} times the expected one everywhere: the pattern "
                    "is right, check a common factor or the units" + (f" ({self.unit})" if self.unit else "")]
        return []

    @staticmethod
    def _ratio(a, e):
        """The common real factor r with a = r e (r != 1), or None."""
        if a.shape != e.shape or not np.any(e):
            return None
        i = int(np.argmax(np.abs(e)))
        r = complex(a.flat[i] / e.flat[i])
        if r.imag != 0 or r.real == 0 or abs(r.real - 1) < 1e-3:
            return None
        return r.real if close(a, r.real * e, 2e-3) else None

    def _generic_scalar(self, a, e) -> list:
        e = complex(e)
        x = complex(a)
        if e == 0:
            return []
        r = x / e
        if abs(r - 2) < 2e-3:
            return ["your value is twice the expected one: did you forget a factor 1/2?"]
        if abs(r - 0.5) < 2e-3:
            return ["your value is half the expected one: check for a factor 1/2 too many"]
        if abs(r + 1) < 2e-3:
            return ["right magnitude, wrong sign; check the sign convention"]
        if "rad/s" in self.unit and abs(r * _TWO_PI - 1) < 2e-3:
            return [f"{self.symbol} must be in rad/s; you seem to have given Hz: multiply by 2*pi"]
        if "rad" in self.unit and abs(r - 180 / np.pi) < 2e-3:
            return [f"{self.symbol} must be in radians; you seem to have given degrees (use np.deg2rad)"]
        return []

    def _generic_frequencies(self, a, e) -> list:
        es = np.sort(e)
        if a.ndim != 1:
            return []
        if a.shape == e.shape:
            if self._close(a * _TWO_PI, e) or self._close(np.sort(a) * _TWO_PI, es):
                return ["frequencies must be in rad/s; you seem to have given Hz (f = omega / 2 pi): "
                        "multiply by 2*pi"]
            if self._close(a, e**2) or self._close(np.sort(a), es**2):
                return ["you gave omega^2 (the eigenvalues of K X = omega^2 M X); take the square root"]
            nz = e > 0
            if np.all(nz) and np.all(a > 0) and self._close(np.sort(a), np.sort(1 / e**2)):
                return ["these are lambda = 1/omega^2, the eigenvalues of the dynamical matrix "
                        "D = K^-1 M; the natural frequencies are omega = 1/sqrt(lambda), in ascending order"]
            if self._close(np.sort(a), es):
                return ["the values are right but not in ascending order: sort them (np.sort) so that "
                        "omega[0] is the fundamental frequency"]
        nonzero = e[e > 0]
        if a.size == nonzero.size and nonzero.size < e.size and self._close(np.sort(a), np.sort(nonzero)):
            k = e.size - nonzero.size
            return [f"the elastic frequencies are right, but {k} rigid-body mode(s) with omega = 0 are "
                    "missing: an unrestrained system can move without deforming a spring; include 0.0 "
                    "as the first frequency"]
        return []

    def _generic_modes(self, a, e) -> list:
        """Every recognised problem of a modal matrix (layout, order, scaling), not just one."""
        n = e.shape[0]
        zero = self._zero_columns(a, e)
        if zero:
            return zero
        if e.ndim == 1:
            return []
        if a.ndim == 1 and a.size == n:
            return [f"{self.symbol} must hold every mode as a column (shape {e.shape}); you gave one vector"]
        if a.shape != e.shape:
            return []
        hints = []
        perm = self._permutation(a, e)
        if perm is None and self._permutation(a.T, e) is not None:
            hints.append(f"mode shapes go in columns ({self.symbol}[:, r] is mode r); yours are in rows: "
                         f"use {self.symbol}.T")
            a = a.T
            perm = self._permutation(a, e)
        if perm is None:
            match = [self._match_column(a[:, r], e) for r in range(n)]
            good = [r + 1 for r in range(n) if match[r] == r]
            bad = [r + 1 for r in range(n) if match[r] != r]
            msg = (f"column(s) {', '.join(map(str, bad))} do not match the mode shape of the "
                   f"same column's frequency: check (K - omega_r^2 M) X_r = 0 for them")
            if good and not self.graded:
                msg += f"; column(s) {', '.join(map(str, good))} are right"
            return [msg, self.hint] if self.hint else [msg]
        if perm != list(range(n)):
            hints.append("every column is a mode shape, but they are not in ascending frequency order "
                         "(np.linalg.eig returns them in no particular order): sort the columns with "
                         "the frequencies, order = np.argsort(omega); X[:, order], so that column r "
                         "belongs to omega[r]")
            a = a[:, np.argsort(perm)]
        if not self._equal(a, e):
            hints += self._normalization_hint(a, e)
        return hints

    def _permutation(self, a, e):
        """perm[r] = the expected mode that column r of a is parallel to, if a's columns are a
        permutation of the expected modes; else None."""
        if a.shape != e.shape:
            return None
        perm = [self._match_column(a[:, r], e) for r in range(e.shape[1])]
        return perm if sorted(p for p in perm if p is not None) == list(range(e.shape[1])) else None

    def _zero_columns(self, a, e) -> list:
        if a.shape != e.shape:
            return []
        if e.ndim == 1:
            return ([f"{self.symbol} is the zero vector, and a zero vector is not a mode: x = 0 "
                     "solves every eigenproblem trivially; a mode shape needs at least one non-zero "
                     "entry (fix its scaling, e.g. x[0] = 1)"] if not np.any(a) else [])
        cols = [r + 1 for r in range(a.shape[1]) if not np.any(a[:, r])]
        if not cols:
            return []
        return [f"column(s) {', '.join(map(str, cols))} of {self.symbol} are zero, and a zero vector "
                "is not a mode: each column needs at least one non-zero entry"]

    def _normalization_hint(self, a, e) -> list:
        """Columns are the right modes but scaled differently from what was asked."""
        M = self.mass() if self.mass is not None else np.eye(e.shape[0])
        mm = np.einsum("ir,ij,jr->r", a, M, a)
        if self.normalization == "first":
            if np.allclose(a[0], -1, rtol=self.rtol):
                return ["every column has first component -1; the exercise asks for +1 (divide each "
                        "column by its first component)"]
            return ["right mode shapes, wrong scaling: the exercise asks for the first component of "
                    "each mode to be 1, so divide each column by its first entry: X / X[0]"]
        if np.allclose(a[0], 1, rtol=self.rtol):
            return ["your columns have first component 1 but not unit modal mass: divide each column "
                    "by sqrt(X_r^T M X_r) so that X^T M X = I"]
        if np.allclose(np.sum(a * a, axis=0), 1, rtol=self.rtol) and not np.allclose(mm, 1, rtol=self.rtol):
            return ["your columns have unit length (x^T x = 1, as np.linalg.eig returns them) but the "
                    f"modal masses X_r^T M X_r are {', '.join(f'{v:.4g}' for v in mm)}, not 1 "
                    "(X^T M X must be I): scale with M, X_r / sqrt(X_r^T M X_r)"]
        return ["right mode shapes, but not mass-normalised: X^T M X must be the identity, so divide "
                "each column by sqrt(X_r^T M X_r) (not by X_r^T M X_r itself)"]

    def _match_column(self, v, e):
        for p in range(e.shape[1]):
            if self._parallel(v, e[:, p]):
                return p
        return None

    def _parallel(self, v, w) -> bool:
        return parallel(v, w, self.rtol)

    # -- non-numeric kinds --------------------------------------------------------------------
    def _check_choice(self, answer) -> Feedback:
        valid = ", ".join(repr(c) for c in self.choices)
        if not isinstance(answer, str):
            raise InvalidAnswer(f"answer with one of the letters {valid} as a string; got "
                                f"{type(answer).__name__} {answer!r}")
        key = answer.strip().strip("()").strip().lower()
        if key not in self.choices:
            raise InvalidAnswer(f"answer with one of the letters {valid}; got {answer!r}")
        right, why = self.choices[key]
        return self._fb("correct" if right else "incorrect", [why])

    def _check_flags(self, answer) -> Feedback:
        expected = self.expected()
        keys = list(expected)
        if not isinstance(answer, dict):
            if all(hasattr(answer, k) for k in keys):
                answer = {k: getattr(answer, k) for k in keys}
            else:
                raise InvalidAnswer(f"expected a dict with the keys {keys} and True/False values; got "
                                    f"a {type(answer).__name__}")
        missing = [k for k in keys if k not in answer]
        if missing:
            raise InvalidAnswer(f"your dict lacks the key(s) {missing}; expected the keys {keys}")
        extra = [k for k in answer if k not in expected]
        if extra:
            raise InvalidAnswer(f"unknown key(s) {extra}; expected exactly the keys {keys}")
        for k in keys:
            if not isinstance(answer[k], (bool, np.bool_)):
                raise InvalidAnswer(f"the value for {k!r} must be True or False; got {answer[k]!r}")
        wrong = [k for k in keys if bool(answer[k]) != expected[k]]
        if not wrong:
            return self._fb("correct", [self.note] if self.note else [])
        return self._fb("incorrect", [self.flags[k][expected[k]] for k in wrong])
