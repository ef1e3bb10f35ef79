"""Structure checks of the lecture notebooks in ``notebooks/`` (and of the stored format of the
solved exercises in ``exercises/``).

These tests read the committed ``.ipynb`` files as JSON (no kernel is started); the
notebooks' outputs and their final ``assert`` cells are checked separately by strict nbval::

    pytest --nbval --nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg notebooks

and ``make portability`` (``tools/portability.py``) checks that every stored output, tagged
cells included, is what the code computes with one BLAS thread and with the default.  What is
enforced here (CONTRIBUTING.md, "Notebooks and widgets"; "the notebooks are tested for
mathematics, not digits"):

* the template: a title, a "Learning goals" cell, a "Try changing" prompt, a "Summary" and a
  last cell that is code containing ``assert`` (after a "Checks" heading that states the
  references and tolerances of those asserts);
* logic lives in vibkit: no ``def``/``class`` in a notebook, no solver calls of numpy/scipy
  (eigen-solvers, linear solves, inverses, ODE integrators), vibkit is imported;
* no network: no imports of ``requests``, ``urllib``, ``http``, ``socket`` ... and no shell
  escapes (``!pip``);
* committed executed, in order, without errors, with small outputs, no SVG (it embeds a date)
  and no run-dependent text (memory addresses, ``np.float64(...)`` reprs);
* stored by ``make notebooks`` (``tools/execute_notebooks.py``), in notebooks/ and exercises/:
  no execution timestamps, no widget state, widget model ids derived from the notebook, the
  ``python3`` kernelspec, consecutive pieces of one stream joined;
* compared outputs (cells without ``nbval-ignore-output``) print no rounding noise as digits:
  no negative zero (``-0.``: the sign of a rounding error) and no number like ``2.2e-16``
  (decimals and an exponent of -13 or below) unless it is a bound (``< 1e-13``, see
  ``vk.format_bound``); ``machine-dependent`` (a cell whose text depends on the machine by
  nature) is only allowed together with ``nbval-ignore-output``;
* widgets only through ipympl (``%matplotlib widget``), never ``interact``/``Output``
  (they fail strict nbval: the figure stored in the widget counts as an extra output).
* figures made in a notebook use a layout engine (``layout="constrained"``), never
  ``tight_layout`` (ipympl snapshots would clip labels; mixing engines warns).
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NB_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NB_DIR.glob("*.ipynb"))
#: every executed notebook of the repository: the lecture notebooks and the solved exercises
STORED = NOTEBOOKS + sorted((ROOT / "exercises").glob("*.ipynb"))
MACHINE_DEPENDENT = "machine-dependent"
#: a negative zero (``-0.``, ``-0.000``, ``-0``): the sign of a rounding error
NEGATIVE_ZERO = re.compile(r"(?<![\w.])-0(?:\.0*)?(?:e[+-]?\d+)?(?![\d.])")
#: digits of a number of size 1e-13 or below (rounding noise of O(1) quantities)
TINY_DIGITS = re.compile(r"(?<![\w.])[-+]?\d\.\d+e-(?:1[3-9]|[2-9]\d|\d{3})\b")
NAME_RE = re.compile(r"^(\d{2})_[a-z0-9_]+\.ipynb$")

#: the lecture notebooks that must exist: the classic MDOF lecture (S. Patel's MDOF lecture
#: notes), then the transfer matrix method for multibody systems (Rui Xiaoting et al.,
#: *Transfer Matrix Method for Multibody Systems*, chapter 3)
REQUIRED = [
    "01_equations_of_motion.ipynb",
    "02_lagrange.ipynb",
    "03_eigenvalue_problem.ipynb",
    "04_orthogonality.ipynb",
    "05_expansion_and_free_vibration.ipynb",
    "06_unrestrained_systems.ipynb",
    "07_forced_and_damped_response.ipynb",
    "08_transfer_matrices.ipynb",
    "09_mstmm_frequencies.ipynb",
    "10_augmented_eigenvectors.ipynb",
    "11_mstmm_response.ipynb",
    "12_carriage_and_beam.ipynb",
    "13_planar_multibody.ipynb",
    "14_explore_your_own_system.ipynb",
]
#: total size of the committed notebooks (outputs included)
MAX_TOTAL_BYTES = 3_000_000

NETWORK_MODULES = {"requests", "urllib", "urllib2", "urllib3", "http", "httpx", "aiohttp",
                   "socket", "ftplib", "smtplib", "webbrowser", "pooch", "wget"}
#: numerical solvers that belong in vibkit, not in a notebook
SOLVER_NAMES = {"eig", "eigh", "eigvals", "eigvalsh", "solve", "inv", "pinv", "lstsq",
                "solve_ivp", "odeint", "ode", "fsolve", "brentq", "root", "roots", "null_space"}
MAX_BYTES = 1_000_000


def _load(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


def _source(cell: dict) -> str:
    src = cell["source"]
    return "".join(src) if isinstance(src, list) else src


def _python(src: str) -> str:
    """Cell source with IPython magics removed, so it parses as Python."""
    return "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in src.splitlines())


def _code_cells(nb: dict) -> list[dict]:
    return [c for c in nb["cells"] if c["cell_type"] == "code"]


def _markdown(nb: dict) -> list[str]:
    return [_source(c) for c in nb["cells"] if c["cell_type"] == "markdown"]


def _has_heading(nb: dict, words: str) -> bool:
    pat = re.compile(rf"^#+\s.*{words}", re.IGNORECASE | re.MULTILINE)
    return any(pat.search(m) for m in _markdown(nb))


def _output_texts(cell: dict):
    for out in cell.get("outputs", []):
        if out["output_type"] == "stream":
            yield "".join(out["text"]) if isinstance(out["text"], list) else out["text"]
        elif out["output_type"] in ("execute_result", "display_data"):
            for mime in ("text/plain", "text/html", "text/latex", "text/markdown"):
                if mime in out.get("data", {}):
                    v = out["data"][mime]
                    yield "".join(v) if isinstance(v, list) else v


ids = [p.name for p in NOTEBOOKS]


def test_notebook_directory_is_populated():
    """The required lecture notebooks exist and all names follow ``NN_topic.ipynb``."""
    names = [p.name for p in NOTEBOOKS]
    missing = [n for n in REQUIRED if n not in names]
    assert not missing, f"missing lecture notebooks: {missing}"
    bad = [n for n in names if not NAME_RE.match(n)]
    assert not bad, f"notebook names must look like '01_topic.ipynb'; got {bad}"
    numbers = [int(NAME_RE.match(n).group(1)) for n in names]
    assert len(set(numbers)) == len(numbers), f"duplicate notebook numbers in {names}"
    total = sum(p.stat().st_size for p in NOTEBOOKS)
    assert total < MAX_TOTAL_BYTES, f"notebooks/ holds {total} bytes; keep outputs small"


def test_no_text_copies_in_notebook_dir():
    """No ``.py`` beside the notebooks: ``--doctest-modules`` would import it as a module."""
    assert not list(NB_DIR.glob("*.py")), "notebooks/ must hold only .ipynb files"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_template(path):
    """Title, learning goals, try-changing prompt, summary, final Checks cell with asserts."""
    nb = _load(path)
    cells = nb["cells"]
    assert cells[0]["cell_type"] == "markdown" and _source(cells[0]).startswith("# "), \
        "the first cell must be a markdown title ('# ...')"
    for words in ("Learning goals", "Try changing", "Summary", "Checks"):
        assert _has_heading(nb, words), f"no markdown heading containing {words!r}"
    last = cells[-1]
    assert last["cell_type"] == "code", "the last cell must be the code cell of checks"
    tree = ast.parse(_python(_source(last)))
    assert any(isinstance(n, ast.Assert) for n in ast.walk(tree)), \
        "the last cell must contain assert statements"
    assert re.search(r"^#+\s*Checks", _source(cells[-2]), re.MULTILINE), \
        "the checks cell must follow a '## Checks' markdown cell"
    assert re.search(r"reference", _source(cells[-2]), re.IGNORECASE) and re.search(r"1e-\d+", _source(cells[-2])), \
        "the '## Checks' cell must state the references and tolerances of the asserts"
    goals = next(m for m in _markdown(nb) if re.search(r"^#+\s.*Learning goals", m, re.I | re.M))
    assert re.search(r"^\s*(\d+\.|[-*])\s", goals, re.MULTILINE), "learning goals must be a list"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_logic_lives_in_vibkit(path):
    """No def/class, no solver calls, no scipy import, and vibkit is imported."""
    nb = _load(path)
    imports_vibkit = False
    for i, cell in enumerate(_code_cells(nb)):
        tree = ast.parse(_python(_source(cell)))
        for node in ast.walk(tree):
            assert not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)), \
                f"code cell {i} defines {node.name!r}: put functions and classes in vibkit"
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                mods = [node.module or ""]
            else:
                mods = []
            for mod in mods:
                top = mod.split(".")[0]
                imports_vibkit |= top == "vibkit"
                assert top not in NETWORK_MODULES, f"code cell {i} imports {mod!r} (no network)"
                assert top != "scipy", f"code cell {i} imports {mod!r}: numerics belong in vibkit"
            if isinstance(node, ast.Attribute) and node.attr in SOLVER_NAMES:
                base = ast.unparse(node.value)
                if base in ("np.linalg", "numpy.linalg", "np", "numpy", "la", "linalg"):
                    pytest.fail(f"code cell {i} calls {base}.{node.attr}: solvers belong in vibkit")
        for line in _source(cell).splitlines():
            assert not line.lstrip().startswith("!"), f"code cell {i} runs a shell command: {line}"
            assert not re.match(r"\s*%(pip|conda)\b", line), f"code cell {i} installs packages"
    assert imports_vibkit, "the notebook must import vibkit"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_widgets_use_ipympl(path):
    """Explorers need ``%matplotlib widget``; ``interact``/``Output`` fail strict nbval."""
    nb = _load(path)
    src = "\n".join(_source(c) for c in _code_cells(nb))
    assert not re.search(r"\binteract(ive)?\s*\(|\bOutput\s*\(", src), \
        "use the vibkit.widgets explorers (ipympl), not interact/interactive/Output"
    if "vk.widgets" in src or "vibkit.widgets" in src or "from vibkit import widgets" in src:
        assert "%matplotlib widget" in src, "a notebook with explorers must use %matplotlib widget"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_committed_executed_and_stable(path):
    """Executed top to bottom (counts 1, 2, ...), no errors, small, deterministic text."""
    nb = _load(path)
    assert nb["metadata"].get("kernelspec", {}).get("name") == "python3"
    assert path.stat().st_size < MAX_BYTES, f"{path.name} is {path.stat().st_size} bytes"
    counts = [c.get("execution_count") for c in _code_cells(nb)]
    assert None not in counts, "commit the notebook executed (a code cell has no execution count)"
    assert counts == list(range(1, len(counts) + 1)), f"not executed in order: {counts}"
    first = _source(_code_cells(nb)[0])
    assert "np.set_printoptions(" in first, "the first code cell must fix numpy's print options"
    everything = "\n".join(_source(c) for c in _code_cells(nb))
    if re.search(r"matplotlib|\.plot\(|plot_", everything):
        # an inherited MPLBACKEND (tests/conftest.py sets Agg) would otherwise change the outputs
        assert re.search(r"^%matplotlib (inline|widget)", first, re.MULTILINE), \
            "a notebook with figures must select its backend in the first code cell"
    for i, cell in enumerate(_code_cells(nb)):
        lines = _source(cell).rstrip().splitlines()
        # Jupyter hides a result after a trailing ';', nbval's kernel (cells run without
        # history) does not: the stored and the fresh outputs would differ
        assert not (lines and lines[-1].rstrip().endswith(";")), \
            f"code cell {i} ends in ';': write `_ = ...` to hide its result"
        for out in cell.get("outputs", []):
            assert out["output_type"] != "error", f"code cell {i} stored an error: {out.get('ename')}"
            assert "image/svg+xml" not in out.get("data", {}), f"code cell {i} has SVG output"
            html = out.get("data", {}).get("text/html", "")
            assert not ("image/png" in out.get("data", {})
                        and "data:image/png" in ("".join(html) if isinstance(html, list) else html)), \
                f"code cell {i} stores its figure twice (image/png and an HTML snapshot of it)"
            assert not (out["output_type"] == "stream" and out.get("name") == "stderr"), \
                f"code cell {i} wrote to stderr (a warning?)"
        for text in _output_texts(cell):
            assert "np.float64(" not in text and "np.int64(" not in text, \
                f"code cell {i} prints a numpy scalar repr; print it with an f-string"
            assert not re.search(r"at 0x[0-9a-f]{6,}", text), f"code cell {i} prints a memory address"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_figures_use_a_layout_engine(path):
    """Every ``plt.subplots``/``plt.figure`` passes ``layout=`` and no cell calls ``tight_layout``.

    ipympl snapshots are stored without ``bbox_inches="tight"``, so a figure without a layout
    engine clips its axis labels; ``tight_layout`` after a constrained layout warns on stderr.
    """
    nb = _load(path)
    for i, cell in enumerate(_code_cells(nb)):
        tree = ast.parse(_python(_source(cell)))
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
                continue
            if node.func.attr == "tight_layout":
                pytest.fail(f"code cell {i} calls tight_layout(); use layout='constrained'")
            if ast.unparse(node.func.value) == "plt" and node.func.attr in ("subplots", "figure"):
                assert any(k.arg == "layout" for k in node.keywords), \
                    f"code cell {i}: plt.{node.func.attr}(...) without layout='constrained'"


def _stored_ids():
    return [f"{p.parent.name}/{p.name}" for p in STORED]


def _executor():
    """tools/execute_notebooks.py, loaded by path (tools/ is not a package)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("execute_notebooks", ROOT / "tools" / "execute_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("path", STORED, ids=_stored_ids())
def test_stored_by_make_notebooks(path):
    """The format ``tools/execute_notebooks.py`` writes: no timestamps, no widget state,
    model ids from the notebook name, joined streams, the python3 kernelspec.  An execution
    by hand (JupyterLab, nbconvert) leaves run-dependent data behind and fails here."""
    import nbformat

    text = path.read_text(encoding="utf-8")
    nb = nbformat.reads(text, as_version=4)
    assert nb.metadata.get("kernelspec", {}).get("name") == "python3"
    assert "widgets" not in nb.metadata, "widget state stored: re-execute with `make notebooks`"
    for i, cell in enumerate(nb.cells):
        assert "execution" not in cell.metadata, f"cell {i} stores execution timestamps: `make notebooks`"
    expected = nbformat.reads(text, as_version=4)
    _executor().normalise(expected, path.name)
    assert nbformat.writes(expected) + "\n" == text, \
        f"{path.name} is not in the stored format (model ids, split streams): run `make notebooks`"


@pytest.mark.parametrize("path", STORED, ids=_stored_ids())
def test_compared_outputs_print_no_rounding_noise(path):
    """A compared output prints no digits of rounding noise (notebook policy)."""
    nb = _load(path)
    for i, cell in enumerate(_code_cells(nb)):
        tags = cell.get("metadata", {}).get("tags", [])
        if MACHINE_DEPENDENT in tags:
            assert "nbval-ignore-output" in tags, \
                f"code cell {i}: '{MACHINE_DEPENDENT}' needs 'nbval-ignore-output' as well"
        if "nbval-ignore-output" in tags:
            continue
        for text in _output_texts(cell):
            m = NEGATIVE_ZERO.search(text)
            assert not m, (f"code cell {i} prints a negative zero {m.group()!r} (the sign of a rounding "
                           f"error): add 0.0 after rounding, or print a bound")
            for m in TINY_DIGITS.finditer(text):
                assert text[:m.start()].rstrip().endswith("<"), \
                    (f"code cell {i} prints {m.group()!r}: digits of rounding noise; print a bound "
                     f"with vk.format_bound(value, noise)")


@pytest.mark.parametrize("text, bad", [
    ("[ 0. -0.  1.]", True), ("x = -0.000 m", True), ("-0", True), ("[-0.5 0.25]", False),
    ("-0.05", False), ("1e-07", False), ("a-0.", False),
])
def test_negative_zero_pattern(text, bad):
    assert bool(NEGATIVE_ZERO.search(text)) is bad


@pytest.mark.parametrize("text, bad", [
    ("error 2.2e-16", True), ("error 1.3e-07", False), ("below 1e-14", False),
    ("err -4.4e-17 m", True), ("< 1.0e-14", True), ("x 5.0e-130", True),
])
def test_tiny_digits_pattern(text, bad):
    # "< 1.0e-14" is matched by the pattern; the test above accepts it because of the "<"
    assert bool(TINY_DIGITS.search(text)) is bad


def test_developer_commands_exist():
    """The README's developer commands are Makefile targets that run the tools."""
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for target, tool in (("notebooks", "tools/execute_notebooks.py"), ("portability", "tools/portability.py")):
        assert f"make {target}" in readme
        rule = re.search(rf"^{target}:.*\n((?:\t.*\n)+)", makefile, re.M)
        assert rule and tool in rule.group(1), f"make {target} must run {tool}"
        assert (ROOT / tool).is_file()
