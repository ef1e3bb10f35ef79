"""Exercise 08: a planar frame with MSTMM (a lamp post: column, rising arm, lamp).

::

                       [lamp m, J]
                      /
                 arm / L2, rising at arm_deg above the horizontal
                    /
                   + corner
                   |
            column | L1, vertical
                   |
                 /////  clamped base at the origin

Chain from the base to the lamp, ``kind="planar"``, state ``[X, Y, Theta, M, Qx, Qy]`` in
global axes: ``Beam(angle=pi/2)`` (column), ``Beam(angle=deg2rad(arm_deg))`` (arm), ``LumpedMass(m, J)``,
``left="clamped"``, ``right="free"``.  Both members: bending ``EI``, axial ``EA``, ``rhoA``.

Parts: (a) the elements and the chain, judged by the frame's first four natural frequencies
(recognised: angles in degrees, an angle measured from the vertical, a member pointing the
wrong way, EA forgotten, the lamp or its J forgotten or misplaced, lengths swapped, the wrong
boundaries); (b) the first four natural frequencies (also: a missed root, the straight
transverse cantilever, and the generic Hz / omega^2 slips); (c) orthogonality of the augmented
eigenvectors: the normalised augmented mass products ``O_kp = <M V^k, V^p> / sqrt(M_k M_p)``
(the identity) and their largest off-diagonal (a bound, rounding-level); (d) the FEM frame
(:func:`vibkit.fem.from_chain`) on 1, 2, 4, 8 elements per member: relative error of mode 4 and
its order of convergence.

Expected answers are computed from :data:`GIVEN` at check time with :func:`vibkit.mstmm.modes`
and :func:`vibkit.fem.from_chain`; ``tests/test_exercise_planar.py`` checks them against an
independent exact dynamic-stiffness solution in high precision (``tests/_planar_reference.py``).
Personal numbers: :func:`draw` (the ranges) and :func:`well_posed`; every hint that names a
number (the arm's angle, the lengths) is computed from the active data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .feedback import Feedback
from .parts import InvalidAnswer, Part, close
from .variants import Given, cache, spread

EXERCISE = "ex08"
GIVEN = Given(EXERCISE, {"EI": 400.0, "EA": 4.0e6, "rhoA": 1.5,   # N m^2, N, kg/m (both members)
                         "L1": 1.2, "L2": 0.8,                   # m: column (vertical), arm
                         "arm_deg": 30.0,                        # deg, the arm rises this much above horizontal
                         "m": 2.0, "J": 0.02,                    # kg, kg m^2: the lamp at the arm's end
                         "n_modes": 4,
                         "meshes": (1, 2, 4, 8)})                 # FEM elements per member in part (d)
N = 4                      # modes asked for
RTOL = 2e-3                # frequencies typed from 4-digit printouts pass (parts.py)
#: bound on a normalised augmented product off the diagonal: the library's products are
#: orthogonal to <= 1e-12 and a Gauss rule of 40 points per member integrates these smooth
#: mode shapes (beta L up to 7.5 measured on the variants) to rounding (well_posed asks for 1e-11;
#: measured <= 4e-15), so 1e-8 leaves >= 1e3 headroom; an approximate mass operator (a FEM
#: mass matrix, a coarse rule) gives 1e-6 .. 1e-2
ORTHO_BOUND = 1e-8
_NG = 40                   # Gauss points per member for the products


# --------------------------------------------------------------------------- the frame
def _elements(col=None, arm=None, *, EA=True, lamp="tip", J=None, L=None):
    """The frame's elements, base to lamp; keywords give the variants of typical slips."""
    from vibkit import mstmm as tm

    g = GIVEN
    col = np.pi / 2 if col is None else col
    arm = np.deg2rad(g["arm_deg"]) if arm is None else arm
    L1, L2 = (g["L1"], g["L2"]) if L is None else L
    ea = {"EA": g["EA"]} if EA else {}
    beams = [tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=L1, angle=col, **ea),
             tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=L2, angle=arm, **ea)]
    mass = tm.LumpedMass(m=g["m"], J=g["J"] if J is None else J)
    return {"tip": beams + [mass], "corner": [beams[0], mass, beams[1]], "none": beams}[lamp]


def _chain(elements, left="clamped", right="free"):
    from vibkit import mstmm as tm

    return tm.Chain(list(elements), left=left, right=right, kind="planar")


@cache
def frame():
    """The lamp post as a planar chain (the exercise's answer to part (a))."""
    return _chain(_elements())


@cache
def frame_modes():
    from vibkit import mstmm as tm

    return tm.modes(frame(), n=N)


def _omega(chain) -> np.ndarray:
    from vibkit import mstmm as tm

    return np.asarray(tm.modes(chain, n=N).omega, dtype=float)


_DEG = "Beam(angle=...) is in radians: "


def _member_slips() -> tuple:
    """(name, elements keywords, hint): frames a slip in the elements builds (clamped-free),
    with the numbers of the active data (the arm's angle, the two lengths)."""
    g = GIVEN
    a = g["arm_deg"]
    arm = float(np.deg2rad(a))
    rad = f"np.deg2rad({a:g})"
    return (
        ("degrees", dict(col=90.0, arm=a), _DEG + "angle=90 is 90 rad (116.6 deg after whole "
         f"turns); the column is angle=np.pi/2, the arm {rad}"),
        ("column degrees", dict(col=90.0), _DEG + "the column's angle=90 is 90 rad, not 90 deg: "
         "use np.pi/2"),
        ("arm degrees", dict(arm=a), _DEG + f"the arm's angle={a:g} is {a:g} rad, not {a:g} deg: "
         f"use {rad}"),
        ("from vertical", dict(arm=np.pi / 2 - arm), f"the arm rises {a:g} deg above the "
         "HORIZONTAL: angles are measured counter-clockwise from global x, so angle = "
         f"{rad}, not np.deg2rad({90 - a:g}) (that is {a:g} deg from the vertical)"),
        ("reversed", dict(arm=arm + np.pi), "a member points the wrong way: angle is the "
         "direction from the member's input point to its output point (base -> corner -> lamp); "
         f"the arm runs from the corner up to the lamp at +{rad} ({rad} + np.pi points from the "
         f"lamp back to the corner, -{rad} down)"),
        ("lengths swapped", dict(L=(g["L2"], g["L1"])), f"the column is L1 = {g['L1']:g} m long, "
         f"the arm L2 = {g['L2']:g} m"),
        ("no J", dict(J=0.0), "the lamp also rotates: give its moment of inertia, "
         "LumpedMass(m=m, J=J)"),
        ("no lamp", dict(lamp="none"), "the lamp is missing: end the chain with LumpedMass(m=m, "
         "J=J) after the arm"),
        ("lamp at corner", dict(lamp="corner"), "the elements run from the base to the tip in "
         "order: column, arm, then the lamp at the arm's end (yours sits at the corner)"),
    )


#: (name, (left, right), hint): the right elements between the wrong boundaries
_BOUNDARY_SLIPS = (
    ("pinned base", ("pinned", "free"), "the base is welded to the ground: left='clamped' "
     "(X = Y = Theta = 0); 'pinned' lets the whole frame rotate about the base (a mode at 0 rad/s)"),
    ("ends swapped", ("free", "clamped"), "left is point 0, the input of the first element "
     "(the column's base): left='clamped', right='free' (yours holds the lamp and frees the base)"),
    ("tip clamped", ("clamped", "clamped"), "the lamp end is free: right='free' (M = Qx = Qy = 0)"),
    ("tip pinned", ("clamped", "pinned"), "the lamp end is free: right='free' (M = Qx = Qy = 0), "
     "not pinned"),
    ("free-free", ("free", "free"), "the base is clamped: left='clamped' (a free-free frame has "
     "three rigid-body modes)"),
)
_EA_HINT = ("in a planar chain every Beam stretches as well as bends: pass its axial stiffness, "
            "tm.Beam(EI=EI, rhoA=rhoA, L=..., EA=EA, angle=...) (the chain refuses a Beam "
            "without EA)")
_KIND_HINT = ("build the frame with kind='planar': a chain is planar only when asked for, and "
              "only then do members at an angle, X, Y and Theta exist")


@cache
def _slip_omega(name: str) -> np.ndarray:
    for n, kw, _ in _member_slips():
        if n == name:
            return _omega(_chain(_elements(**kw)))
    for n, ends, _ in _BOUNDARY_SLIPS:
        if n == name:
            return _omega(_chain(_elements(), *ends))
    if name == "straight":       # the column and the arm in one line, transverse
        from vibkit import mstmm as tm

        g = GIVEN
        return _omega(tm.Chain([tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L1"]),
                                tm.Beam(EI=g["EI"], rhoA=g["rhoA"], L=g["L2"]),
                                tm.LumpedMass(m=g["m"], J=g["J"])], left="clamped", right="free"))
    raise KeyError(name)


def _same(a, e) -> bool:
    return close(a, e, RTOL, elementwise=True)


# --------------------------------------------------------------------------- part (a)
def _read_elements(answer) -> list:
    from vibkit.mstmm.base import Element

    if isinstance(answer, (list, tuple)) and answer and all(isinstance(e, Element) for e in answer):
        return list(answer)
    if not isinstance(answer, (list, tuple)):
        found = f"a {type(answer).__name__}"
    else:
        found = "an empty list" if not answer else "a list holding other things than elements"
    raise InvalidAnswer("expected the list of the frame's elements, base to lamp, e.g. "
                        f"[tm.Beam(...), tm.Beam(...), tm.LumpedMass(...)]; got {found}")


def _frequencies_of(chain) -> np.ndarray:
    from vibkit.errors import VibkitError

    try:
        return _omega(chain)
    except (VibkitError, ValueError, ArithmeticError) as exc:
        raise InvalidAnswer(f"vibkit cannot find the first {N} modes of your chain: {exc}") from None


def _fmt(w) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in w) + "] rad/s"


def _diagnose_elements(elements) -> tuple[str, list]:
    """Judge elements between the right boundaries (clamped base, free lamp)."""
    from vibkit.errors import ModelError

    try:
        chain = _chain(elements)
    except ModelError as exc:
        if "EA=" in str(exc):
            return "incorrect", [_EA_HINT]
        raise InvalidAnswer(f"these elements do not make a planar chain: {exc}") from None
    w = _frequencies_of(chain)
    if _same(w, frame_modes().omega):
        return "correct", []
    hints = [h for name, _, h in _member_slips() if _same(w, _slip_omega(name))]
    if hints:
        return "incorrect", hints
    big = [a for a in (getattr(e, "angle", 0.0) for e in elements) if abs(a) > 2 * np.pi]
    if big:
        hints.append(_DEG + f"an angle of {big[0]:g} is more than a whole turn; give each "
                     "member's direction in radians (np.deg2rad(degrees))")
    return "incorrect", hints + [f"between a clamped base and a free lamp your elements give the "
                                 f"first {N} frequencies {_fmt(w)}, not the lamp post's: check "
                                 "each Beam (EI, rhoA, L, EA, angle) and the lamp (m, J)"]


@dataclass(frozen=True, eq=False)
class ModelPart(Part):
    """A part whose answer is a model (the frame's elements or its Chain), judged by the
    model's first natural frequencies against the frame's and those of typical slips;
    ``expected()`` returns the model itself."""

    chain_answer: bool = False

    def check(self, answer) -> Feedback:
        if answer is None or answer is Ellipsis:
            return super().check(answer)
        try:
            status, hints = (self._diagnose_chain(answer) if self.chain_answer
                             else _diagnose_elements(_read_elements(answer)))
        except InvalidAnswer as exc:
            status, hints = "invalid", [str(exc)]
        if status == "correct" and self.note:
            hints = [self.note]
        return self._fb(status, hints)

    @staticmethod
    def _diagnose_chain(answer) -> tuple[str, list]:
        from vibkit import mstmm as tm

        if not isinstance(answer, tm.Chain):
            raise InvalidAnswer(f"expected the frame as a tm.Chain(elements, left=..., right=..., "
                                f"kind='planar'); got a {type(answer).__name__}")
        if answer.kind != "planar":
            return "incorrect", [_KIND_HINT]
        w = _frequencies_of(answer)
        if _same(w, frame_modes().omega):
            return "correct", []
        hints = [h for name, _, h in _BOUNDARY_SLIPS if _same(w, _slip_omega(name))]
        if hints:
            return "incorrect", hints
        status, hints = _diagnose_elements(answer.elements)
        if (answer.left, answer.right) != ("clamped", "free"):
            hints = [h for h in hints if not h.startswith("between")]
            hints.append(f"the boundaries are left={answer.left!r}, right={answer.right!r}; the "
                         "base (point 0) is clamped and the lamp end free")
        return "incorrect", hints


# --------------------------------------------------------------------------- part (b)
def _omega_mistakes():
    out = [(_slip_omega(name), f"these are the frequencies of a frame with a slip in part (a): {h}")
           for name, _, h in _member_slips() + _BOUNDARY_SLIPS]
    out.append((_slip_omega("straight"), "these are the frequencies of a straight transverse "
                "cantilever of length L1 + L2 with the lamp: at the corner the column's bending "
                "couples with the arm's axial and transverse motion, so the frame needs the "
                "planar chain (kind='planar')"))
    five = _five()
    out.append((lambda a: a.shape == (N,) and any(_same(a, np.delete(five, i)) for i in range(N)),
                "a natural frequency is missing: your list skips one of the first four (a root "
                "missed between two samples of a scan); tm.count_below(frame, w) says how many "
                "frequencies lie below any w, tm.modes(frame, n=4) brackets every one"))
    return out


@cache
def _five() -> np.ndarray:
    from vibkit import mstmm as tm

    return np.asarray(tm.modes(frame(), n=N + 1).omega)


# --------------------------------------------------------------------------- part (c)
def _product_rows(v, *, members=True, tip=True, J=True, comps=(0, 1)) -> np.ndarray:
    """Weighted coordinates r of one augmented vector: <M u, v> = r(u) . r(v)."""
    g = GIVEN
    xg, wg = np.polynomial.legendre.leggauss(_NG)
    parts = []
    if members:
        for j, L in enumerate((g["L1"], g["L2"])):
            z = v.at(j, 0.5 * (xg + 1.0) * L)
            parts += [np.sqrt(g["rhoA"] * 0.5 * L * wg) * z[c] for c in comps]
    if tip:
        X, Y, T = v.points[2, :3]
        parts.append(np.array([np.sqrt(g["m"]) * X, np.sqrt(g["m"]) * Y,
                               np.sqrt(g["J"]) * T if J else 0.0]))
    return np.concatenate(parts)


@cache
def _normalised_products(**operator) -> np.ndarray:
    """O_kp = <M V^k, V^p> / sqrt(M_k M_p) of the first four modes (the operator's terms can
    be left out by keyword, to build the typical slips)."""
    R = np.stack([_product_rows(v, **operator) for v in frame_modes()], axis=1)
    G = R.T @ R
    d = np.sqrt(np.diag(G))
    return G / np.outer(d, d)


def _is_raw(a) -> bool:
    """Nearly diagonal but not unit diagonal: unnormalised products."""
    d = np.diag(a)
    if a.shape != (N, N) or np.any(d <= 0) or np.allclose(d, 1.0, rtol=1e-3):
        return False
    return bool(np.max(np.abs(a / np.sqrt(np.outer(d, d)) - np.eye(N))) <= 1e-6)


def _is_approximate(a) -> bool:
    """Unit diagonal, off-diagonals small but far above rounding: an approximate operator."""
    if a.shape != (N, N):
        return False
    off = np.max(np.abs(a - np.eye(N)))
    return bool(ORTHO_BOUND < off <= 0.05 and np.allclose(np.diag(a), 1.0, atol=1e-3))


def _ortho_mistakes():
    return [
        (_is_raw, "these are the raw products <M V^k, V^p>: their diagonal holds the modal "
                  "masses M_k, which depend on how each mode is scaled; normalise, "
                  "O_kp = M_kp / sqrt(M_kk M_pp) (d = np.sqrt(np.diag(Mkp)); Mkp / np.outer(d, d))"),
        (_normalised_products(members=False), "only the lamp's terms: the augmented mass operator "
         "also integrates rhoA (X^k X^p + Y^k Y^p) along both members"),
        (_normalised_products(tip=False), "the lamp is missing from the operator: add "
         "m (X^k X^p + Y^k Y^p) + J Theta^k Theta^p at the lamp"),
        (_normalised_products(J=False), "the lamp rotates too: its term is m (X^k X^p + Y^k Y^p) "
         "+ J Theta^k Theta^p"),
        (_normalised_products(comps=(1,)), "the members' mass moves in x and in y: integrate "
         "rhoA (X^k X^p + Y^k Y^p), not only the Y displacement of a transverse chain"),
        (_normalised_products(comps=(0,)), "the members' mass moves in x and in y: integrate "
         "rhoA (X^k X^p + Y^k Y^p), not only the X displacement"),
        (_is_approximate, "orthogonal only approximately: the augmented modes are orthogonal "
         "(to rounding) under the exact augmented operator, not under a finite-element mass "
         "matrix acting on their nodal values, nor with a quadrature too coarse for mode 4 "
         "(use e.g. 40 Gauss points per member)"),
    ]


@dataclass(frozen=True, eq=False)
class BoundPart(Part):
    """A part whose answer is a rounding-level quantity: correct when ``0 <= a <= bound``."""

    bound: float = ORTHO_BOUND

    def _check_numbers(self, a: np.ndarray) -> Feedback:
        if 0.0 <= a <= self.bound:
            return self._fb("correct", [self.note] if self.note else [])
        found = [hint for wrong, hint in self.mistakes() if self._matches(wrong, a)]
        return self._fb("incorrect", found or [self.hint])


def _error_mistakes():
    return [
        (lambda a: a < 0, "an error is a size: take the largest absolute value off the diagonal, "
                          "np.max(np.abs(O - np.diag(np.diag(O))))"),
        (lambda a: abs(a - 1.0) <= 1e-3, "that is a diagonal entry (O_kk = 1): the error is the "
                                         "largest entry OFF the diagonal"),
        (lambda a: ORTHO_BOUND < a <= 0.05, "too large for rounding: an approximate mass "
         "operator (a finite-element mass matrix on nodal values, a coarse quadrature) is only "
         "nearly orthogonal; use the augmented operator with enough Gauss points (40 per member)"),
    ]


# --------------------------------------------------------------------------- part (d)
@cache
def _fem_spectrum(n: int) -> np.ndarray:
    """All natural frequencies [rad/s] of the FEM frame with n elements per member."""
    import vibkit as vk
    from vibkit import fem

    return vk.modes(fem.from_chain(frame(), elements_per_member=n).system).omega


def _fem_omega(n: int, mode: int) -> float:
    return float(_fem_spectrum(n)[mode])


#: the notebook's hidden check: on 16 elements per member each mode's FEM error is below
#: 1 / FINE_FALL of its 8-element error (plus rounding). h^4 divides it by 16 per halving;
#: measured >= 8.1 over 250 variants, box corners included; well_posed asks for 2 FINE_FALL
FINE_FALL = 2.0


def fine_fem_margin() -> np.ndarray:
    """Per mode, the 16-element FEM error over what the hidden check allows,
    ``e16 / (e8 / FINE_FALL + noise)`` (< 1 passes; negative errors beyond the rounding
    ``eps (omega_max / omega_j)**2`` of the 16-element eigensolver give a value below -1)."""
    exact = frame_modes().omega[:N]
    w8, w16 = _fem_spectrum(8), _fem_spectrum(16)
    e8, e16 = w8[:N] / exact - 1.0, w16[:N] / exact - 1.0
    noise = np.finfo(float).eps * (w16[-1] / w16[:N]) ** 2
    return np.where(e16 >= 0, e16 / (e8 / FINE_FALL + noise), e16 / noise)


def fem_errors(mode: int = N - 1, meshes=None) -> np.ndarray:
    """Relative errors omega_FEM / omega - 1 of one mode on the meshes of :data:`GIVEN`."""
    meshes = GIVEN["meshes"] if meshes is None else meshes
    w = float(frame_modes().omega[mode])
    return np.array([_fem_omega(int(n), mode) / w - 1.0 for n in meshes])


def _fem_mistakes():
    w = float(frame_modes().omega[N - 1])
    e = fem_errors()
    return [
        (1.0 / (1.0 + e) - 1.0, "relative to the exact value: omega_FEM / omega_MSTMM - 1 (FEM "
                                "frequencies lie above the exact ones, so the errors are positive)"),
        (-e, "sign: FEM frequencies are upper bounds (Rayleigh-Ritz), omega_FEM >= omega, so "
             "omega_FEM / omega - 1 >= 0"),
        (e * w, "these are absolute errors in rad/s: divide by the exact omega_4"),
        (100.0 * e, "give the relative error as a fraction, not in percent"),
        # mode 1 on 8 elements is 8e-9, within 1e3 of the eigen solver's rounding: compare
        # the coarser meshes only
        (lambda a: a.shape == e.shape and close(a[:-1], fem_errors(0)[:-1], RTOL, elementwise=True),
         "that is mode 1 (omega[0]); the part asks for mode 4 (omega[3])"),
        (fem_errors(meshes=[2 * n for n in GIVEN["meshes"]]), "elements_per_member counts the "
         "elements of EACH member: use " + ", ".join(str(n) for n in GIVEN["meshes"])
         + " (yours are twice as many)"),
    ]


_ORDER = {
    "a": (False, "no: halving h divides the error of mode 4 by about 16 on these meshes, not 4"),
    "b": (True, "yes: about 16 per halving of h, the h^4 convergence of eigenvalues with "
                "Hermite cubic beam elements (errors positive: FEM is a Rayleigh-Ritz upper bound)"),
    "c": (False, "no: a first-order method would halve the error per halving of h; here it "
                 "falls by about 16"),
    "d": (False, "no: FEM frequencies converge from above (Rayleigh-Ritz), and the error falls "
                 "monotonically with the mesh"),
}

PARTS = [
    ModelPart(f"{EXERCISE}.members", "the frame's elements, base to lamp (column, arm, lamp)",
              "frequencies", expected=lambda: list(frame().elements), symbol="members",
              generic=False,
              note="Each member's angle is the direction from its input point to its output "
                   "point, in radians, counter-clockwise from global x."),
    ModelPart(f"{EXERCISE}.chain", "the lamp post as a planar chain with its boundaries",
              "frequencies", expected=frame, symbol="frame", generic=False, chain_answer=True),
    Part(f"{EXERCISE}.omega", "first four natural frequencies omega [rad/s] of the frame",
         "frequencies", expected=lambda: frame_modes().omega, symbol="omega", unit="rad/s",
         mistakes=_omega_mistakes, elementwise=True,
         hint="tm.modes(frame, n=4).omega: every root bracketed by the Wittrick-Williams count.",
         note="The count guarantees these are the first four: tm.count_below(frame, w) for any w."),
    Part(f"{EXERCISE}.ortho", "normalised augmented mass products O_kp = <M V^k, V^p> / "
         "sqrt(M_k M_p) of the first four modes (4 x 4)", "array",
         expected=lambda: np.eye(N), symbol="O", mistakes=_ortho_mistakes, rtol=ORTHO_BOUND,
         hint="<M V^k, V^p> = m (X^k X^p + Y^k Y^p) + J Theta^k Theta^p at the lamp + the "
              "integrals of rhoA (X^k X^p + Y^k Y^p) along both members.",
         note="The identity to rounding: augmented eigenvectors are orthogonal under the "
              "augmented mass operator (Rui et al., chapter 3)."),
    BoundPart(f"{EXERCISE}.ortho_error", "largest normalised off-diagonal |O_kp|, k != p",
              "scalar", expected=lambda: 0.0, symbol="ortho_error", mistakes=_error_mistakes,
              hint=f"ortho_error = np.max(np.abs(O - np.diag(np.diag(O)))); for an exact operator "
                   f"it is rounding, below {ORTHO_BOUND:g}.",
              note=f"Below {ORTHO_BOUND:g}: orthogonal to rounding (the bound, not the digits, is "
                   "what is machine-independent)."),
    Part(f"{EXERCISE}.fem_error", "relative error omega_FEM / omega - 1 of mode 4 with 1, 2, 4, "
         "8 frame elements per member", "array", expected=fem_errors, symbol="fem_error",
         mistakes=_fem_mistakes, elementwise=True,
         hint="fem.from_chain(frame, elements_per_member=n).system, vk.modes(...).omega[3], "
              "divided by the MSTMM omega[3], minus 1."),
    Part(f"{EXERCISE}.fem_order", "how the FEM error of mode 4 falls when h is halved "
         "(a: by 4, b: by 16, c: by 2, d: it grows)", "choice", expected=lambda: "b",
         choices=_ORDER),
]


# --------------------------------------------------------------------------- personal numbers
def draw(pick):
    """A variant: EI 200-800 N m^2, EA 2e6-8e6 N, rhoA 1-3 kg/m, column 1-1.8 m, arm 0.5-1 m
    (always the shorter: swapped lengths are another frame), the arm 15-35 or 55-65 deg above
    the horizontal (never near 45 deg, where the angle measured from the vertical would be
    the right one), lamp 1-4 kg and 0.01-0.05 kg m^2; the FEM meshes stay 1, 2, 4, 8."""
    return {"EI": pick(200.0, 800.0, 25.0), "EA": pick(2.0e6, 8.0e6, 0.5e6),
            "rhoA": pick(1.0, 3.0, 0.1), "L1": pick(1.0, 1.8, 0.05), "L2": pick(0.5, 1.0, 0.05),
            "arm_deg": pick.choice((15.0, 20.0, 25.0, 30.0, 35.0, 55.0, 60.0, 65.0)),
            "m": pick(1.0, 4.0, 0.25), "J": pick(0.01, 0.05, 0.005), "n_modes": N,
            "meshes": (1, 2, 4, 8)}


#: slipped frames must differ from each other by this factor times the tolerance (in some
#: frequency), so that each slip, even typed from a 4-digit printout, is named alone
SLIPS_APART = 3.0


def well_posed(g):
    """The first five frequencies 5 % apart (a skipped root is then another answer); the FEM
    error of mode 4 positive, falling by 12-20 per halving on the last meshes (the answer
    "about 16" of fem_order) and >= 1e-6 on 8 elements (compared at 2e-3 of itself, far above
    the eigensolvers' rounding); on 16 elements every mode's error within half the notebook's
    hidden bound (:func:`fine_fem_margin`, a fall by 2 FINE_FALL from 8 elements); the 40-point products orthogonal to 1e-3 ORTHO_BOUND; every
    two slipped frames apart by SLIPS_APART times the tolerance."""
    if spread(_five()) < 0.05:
        return "two of the first five frequencies within 5 %"
    e = fem_errors()
    if not (np.all(e > 0) and 12.0 < e[-2] / e[-1] < 20.0 and e[-1] >= 1e-6):
        return f"FEM errors of mode 4 {e} do not fall like h^4 on the meshes"
    margin = fine_fem_margin()
    if not (np.all(margin > -1.0) and np.all(margin < 0.5)):
        return (f"FEM errors on 16 elements per member {margin} of the hidden check's bound "
                "(half of it asked for)")
    if np.max(np.abs(_normalised_products() - np.eye(N))) > 1e-3 * ORTHO_BOUND:
        return "the 40-point products are not orthogonal to rounding"
    names = [n for n, _, _ in _member_slips() + _BOUNDARY_SLIPS] + ["straight"]
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if close(_slip_omega(a), _slip_omega(b), SLIPS_APART * RTOL, elementwise=True):
                return f"the slipped frames {a!r} and {b!r} are too close"
    return None
