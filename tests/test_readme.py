"""The README's example runs and prints what its comments claim; its commands exist.

Reference: the value each comment claims.  A printed number is compared as a number: the
README prints ``x.round(n)`` or ``round(x, n)``, so the unrounded ``x`` must lie within half a
unit of the n-th decimal of the claim, plus a slack of 1e-12 relative for the solvers'
rounding (eigh of the 3-DOF chain: eps omega_max²/omega_1² = 4e-15; MSTMM roots and the
static transfer-matrix solve: measured <= 3.5e-16 relative).  Digits are never compared as
strings: a value within rounding noise of a boundary may print either way on another
machine.  Everything else (True/False, counts, the layout of the printed line) must match.
"""

import ast
import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
SLACK = 1e-12
_TOKEN = re.compile(r"True|False|[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?")


def _expected(line: str) -> str:
    """The printed value a comment claims: after '#', before '  (' or ': ' or ' = ' remarks,
    or after 'name = ' (e.g. '# beta L = [...]'); a trailing phrase after a number is dropped."""
    claim = line.split("#", 1)[1].strip().split("  (")[0].split(": ")[0].split(" = P")[0]
    if " = " in claim:
        claim = claim.split(" = ", 1)[1]
    if claim[:1].isdigit():
        claim = claim.split(" ")[0]
    return claim


def _rounding(node):
    """(x, n) for ``x.round(n)`` or ``round(x, n)`` with a literal n, else (node, None)."""
    if isinstance(node, ast.Call) and not node.keywords:
        if (isinstance(node.func, ast.Attribute) and node.func.attr == "round" and len(node.args) == 1
                and isinstance(node.args[0], ast.Constant)):
            return node.func.value, node.args[0].value
        if (isinstance(node.func, ast.Name) and node.func.id == "round" and len(node.args) == 2
                and isinstance(node.args[1], ast.Constant)):
            return node.args[0], node.args[1].value
    return node, None


class _RecordPrints(ast.NodeTransformer):
    """print(a, b.round(n)) -> _show(((a, None), (b, n)), a, b.round(n)): the values are
    recorded unrounded, with the decimals the README rounds them to, and printed as before."""

    def visit_Call(self, node):
        self.generic_visit(node)
        if not (isinstance(node.func, ast.Name) and node.func.id == "print"):
            return node
        pairs = [ast.Tuple([value, ast.Constant(n)], ast.Load()) for value, n in map(_rounding, node.args)]
        return ast.Call(ast.Name("_show", ast.Load()), [ast.Tuple(pairs, ast.Load()), *node.args], [])


def _run(code):
    """Execute the README code; returns its printed lines and, per print, [(value, n), ...]."""
    shown = []

    def _show(pairs, *args):
        shown.append(pairs)
        print(*args)

    tree = ast.fix_missing_locations(_RecordPrints().visit(ast.parse(code)))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(tree, "README.md", "exec"), {"_show": _show})
    return out.getvalue().splitlines(), shown


def _check_line(got: str, want: str, pairs):
    layout = [" ".join(_TOKEN.sub("#", s).split()) for s in (got, want)]
    assert layout[0] == layout[1], (got, want)
    claims = _TOKEN.findall(want)
    values = [(v, n) for value, n in pairs for v in np.ravel(np.asarray(value, dtype=object))]
    assert len(values) == len(claims), (got, want)
    for (v, n), claim in zip(values, claims):
        if claim in ("True", "False") or n is None:
            assert str(v) == claim, (got, want)
        else:
            v = float(v)
            assert abs(v - float(claim)) <= 0.5 * 10.0**-n + SLACK * max(1.0, abs(v)), (v, claim, n)


@pytest.mark.parametrize("index", [0, 1])
def test_readme_example_prints_what_it_says(index):
    code = re.findall(r"```python\n(.*?)```", README, re.S)[index]
    expected = [_expected(line) for line in code.splitlines() if line.startswith("print(")]
    printed, shown = _run(code)
    assert len(printed) == len(shown) == len(expected)
    for got, want, pairs in zip(printed, expected, shown):
        _check_line(got, want, pairs)


def test_readme_claims_are_checked_as_rounded_numbers():
    # the comparison above can fail: a claim off by one unit in its last decimal, a wrong
    # True/False and a changed layout are refused; a value on a rounding boundary is not
    _check_line("[0.19806 1.55496]", "[0.19806 1.55496]", [(np.array([0.198062, 1.554958]), 5)])
    _check_line("0.12", "0.13", [(0.125, 2)])             # 0.125 rounds either way: both fine
    for want in ("[0.19807 1.55496]", "[0.19806 1.55496 3.2]", "[0.19806, 1.55496]"):
        with pytest.raises(AssertionError):
            _check_line("[0.19806 1.55496]", want, [(np.array([0.198062, 1.554958]), 5)])
    with pytest.raises(AssertionError):
        _check_line("[ True False]", "[ True True]", [(np.array([True, False]), None)])
    with pytest.raises(AssertionError):
        _check_line("3", "4", [(3, None)])


def test_readme_commands_are_make_targets():
    makefile = (ROOT / "Makefile").read_text()
    for target in ("lab", "test"):
        assert f"make {target}" in README
        assert re.search(rf"^{target}:", makefile, re.M)
    assert "make test" in (ROOT / ".ci" / "run").read_text()
