"""Figures made by the lectures and exercises themselves: through the figure context, with
symbols rather than spelled Greek in their labels, and no reST markup printed.

Reference: the source of every code cell (parsed with ``ast``) and the stored outputs.
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb")) + sorted((ROOT / "exercises").glob("*.ipynb"))
SPELLED = re.compile(r"\b(omega|Omega|lambda|zeta|beta|theta|phi)\b")
LABELS = {"set_xlabel", "set_ylabel", "set_title", "suptitle", "xlabel", "ylabel", "title"}


def _code(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] == "code":
            src = "".join(cell["source"])
            src = "\n".join(("pass" if line.lstrip().startswith(("%", "!")) else line) for line in src.splitlines())
            yield i, cell, ast.parse(src)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_figures_come_from_the_figure_context(path):
    """No ``plt.subplots`` / ``plt.figure`` with a fixed dpi: a notebook's figures come from
    ``vk.plotting.subplots`` (size, dpi and fonts of the figure context)."""
    for i, _, tree in _code(path):
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                    and ast.unparse(node.func.value) == "plt" and node.func.attr in ("subplots", "figure"):
                pytest.fail(f"code cell {i}: plt.{node.func.attr}(...); use vk.plotting.subplots(..., size=...)")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_axis_labels_use_symbols_not_spelled_greek(path):
    for i, _, tree in _code(path):
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in LABELS:
                for arg in node.args[:1]:
                    for s in ast.walk(arg):
                        if isinstance(s, ast.Constant) and isinstance(s.value, str):
                            assert not SPELLED.search(s.value), f"code cell {i}: label {s.value!r}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_no_rest_literal_markers_in_printed_text(path):
    """A docstring's ``::`` (reST: a literal block follows) is not printed above a sketch."""
    for i, cell, _ in _code(path):
        for out in cell.get("outputs", []):
            text = "".join(out.get("text", "")) + "".join(out.get("data", {}).get("text/plain", ""))
            assert not re.search(r"(?m)^\s*::\s*$", text), f"code cell {i} prints a bare '::' line"
