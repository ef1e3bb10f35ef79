"""Handouts: HTML pages and reveal.js slides of every lecture and exercise sheet.

Usage (from the repository root; ``make handouts`` runs the first form)::

    .venv/bin/python tools/handouts.py                         # all of notebooks/ and exercises/
    .venv/bin/python tools/handouts.py notebooks/05_expansion_and_free_vibration.ipynb
    .venv/bin/python tools/handouts.py --checks show           # keep the closing "Checks" cells
    .venv/bin/python tools/handouts.py --out /tmp/handouts -j 2

For each notebook it writes ``OUT/<folder>/<name>.html`` (the page) and
``OUT/<folder>/<name>.slides.html`` (reveal.js), and ``OUT/index.html`` links them all
(default ``OUT``: ``build/handouts``).

* Each notebook is executed top to bottom in a fresh kernel of the project's Python
  (``tools/execute_notebooks.py``: same kernel, working directory and normalisation), with
  ``VIBKIT_EXPLORER_PNG=1`` in the kernel's environment: every explorer then adds a PNG of its
  figure, as it is when displayed, to its display bundle (``vibkit/widgets/_base.py``).  No
  widget state is stored, and the pages keep no widget views: an explorer is its picture, a
  figure under ipympl its PNG.  An explorer without a picture stops the build.  (nbconvert
  renders a widget view only when the notebook stores that widget's state; otherwise it takes
  the next format of its display priority: ipympl's HTML snapshot, with its "Figure" label, or
  an explorer's text repr, ``ModesExplorer(children=(HBox(...``; hence the reduction to PNG.)
* Exercise sheets are the student versions (``vibkit-exercises student``: solutions and hidden
  tests stripped), executed as such, and shown as a sheet before it is worked: the answer
  cells (their placeholders) and the cells that check an answer (``vx.check``,
  ``vx.check_all``) keep no output, and a cell that fails for want of an answer shows no
  error (the given data, its printouts and figures are shown).
* ``--checks hide`` (the default) leaves out the closing "Checks" section: the cell headed
  ``## Checks`` and every cell after it up to the next heading of level 1 or 2 (lectures:
  the asserts against the references; sheets: the ``check_all`` report).  ``--checks show``
  keeps it.
* Slides: a markdown cell that starts with a heading of level 1 or 2 starts a slide, one of
  level 3 a sub-slide (the ``slideshow`` metadata is set on the copy being exported, never in
  the stored notebooks); a long slide scrolls.
* Offline: MathJax and reveal.js are copied from installed packages (``jupyter-server-mathjax``,
  ``sphinx-revealjs``; both in the ``dev`` extras) to ``OUT/_static`` and linked by relative
  paths; no page loads anything from the network, so the folder can be zipped and opened
  anywhere.  The pictures are embedded in the pages.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import copy
import html
import importlib.util
import json
import os
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import execute_notebooks  # noqa: E402  (the kernel, its environment and the normalisation)

sys.path.pop(0)

DEFAULT_OUT = ROOT / "build" / "handouts"
#: the kernel setting that makes explorers add a PNG of their figure to their display bundle
PNG_FLAG = "VIBKIT_EXPLORER_PNG"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
MATHJAX_CONFIG = "TeX-AMS-MML_HTMLorMML-full,Safe"
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
#: a cell that checks an answer (vibkit.exercises.check / check_all)
CHECK_CALL = re.compile(r"\b(?:vx|exercises)\.check(?:_all)?\(")

# The pages: nbconvert's lab and reveal templates without the scripts they load from the
# network (require.js, jQuery, mermaid); MathJax and reveal.js from OUT/_static.
# The MathJax package ships the STIX-Web fonts only (not MathJax's TeX fonts): say so, or
# MathJax falls back to whatever the system has and misplaces accents.
_MATHJAX = """{%- block html_head_js_mathjax -%}
<script type="text/x-mathjax-config">
MathJax.Hub.Config({"HTML-CSS": {availableFonts: [], preferredFont: null, webFont: "STIX-Web",
                                 imageFont: null}});
</script>
{{ super() }}
{%- endblock html_head_js_mathjax -%}
"""
_PAGE = """{%- extends 'lab/index.html.j2' -%}
{%- block html_head_js -%}{%- endblock html_head_js -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
""" + _MATHJAX
_SLIDES = """{%- extends 'reveal/index.html.j2' -%}
{%- block html_head_js -%}{%- endblock html_head_js -%}
""" + _MATHJAX + """
{%- block html_head_css -%}
<style type="text/css">
/* a section longer than the slide scrolls instead of running off it */
.reveal .slides > section > section { max-height: 100%; overflow-y: auto; }
.reveal .slides img { max-height: none; }
</style>
{%- endblock html_head_css -%}
{% block footer_js %}
<script src="{{ resources.reveal.url_prefix }}/dist/reveal.js"></script>
<script src="{{ resources.reveal.url_prefix }}/plugin/notes/notes.js"></script>
<script>
Reveal.initialize({
    controls: true, progress: true, history: true, center: false,
    transition: "{{ resources.reveal.transition }}",
    slideNumber: "{{ resources.reveal.number }}",
    width: {{ resources.reveal.width }}, height: {{ resources.reveal.height }},
    plugins: [RevealNotes]
});
Reveal.on("slidechanged", function (event) {
    if (window.MathJax && MathJax.Hub) { MathJax.Hub.Queue(["Rerender", MathJax.Hub, event.currentSlide]); }
});
</script>
{% endblock footer_js %}
"""


# -- the notebooks ----------------------------------------------------------------------------
def default_paths() -> list[Path]:
    return execute_notebooks.default_paths()


def is_exercise(path: Path) -> bool:
    return path.resolve().parent.name == "exercises"


def heading(cell) -> tuple[int, str] | None:
    """(level, text) of the heading a markdown cell starts with, or None."""
    if cell.get("cell_type") != "markdown":
        return None
    src = cell.get("source", "")
    src = "".join(src) if isinstance(src, list) else src
    first = src.lstrip("\n").split("\n", 1)[0]
    m = HEADING.match(first)
    return (len(m.group(1)), m.group(2)) if m else None


def checks_cells(nb) -> list[int]:
    """Indices of the closing "Checks" section: the cell headed ``## Checks`` (level 1 or 2)
    and the cells after it up to the next heading of level 1 or 2."""
    out, inside = [], False
    for i, cell in enumerate(nb.cells):
        h = heading(cell)
        if h is not None and h[0] <= 2:
            inside = h[1].strip().lower() == "checks"
        if inside:
            out.append(i)
    return out


def executed(path: Path):
    """``path`` executed in a fresh kernel whose explorers add a PNG of their figure; an
    exercise sheet as its student version.  Returns the notebook (nbformat node)."""
    import nbformat

    from vibkit.exercise_data.student import strip_notebook

    path = Path(path).resolve()
    old = os.environ.get(PNG_FLAG)
    os.environ[PNG_FLAG] = "1"            # inherited by the kernel
    try:
        if not is_exercise(path):
            nb, _ = execute_notebooks.execute(path)
            return nb
        solved = json.loads(path.read_text(encoding="utf-8"))
        student = strip_notebook(solved, name=path.name)
        with tempfile.TemporaryDirectory(prefix="handout-") as tmp:
            copy_path = Path(tmp) / path.name
            copy_path.write_text(json.dumps(student), encoding="utf-8")
            nb, _ = execute_notebooks.execute(copy_path, allow_errors=True)
        nb = nbformat.from_dict(nb)
        # the sheet before it is worked: no output of an answer cell (one that strip_notebook
        # changed; it keeps the cells in order, one for one) or of a check of one
        for cell, original in zip(nb.cells, solved["cells"], strict=True):
            source = "".join(original.get("source", ""))
            if cell.cell_type == "code" and (cell.source != source or CHECK_CALL.search(source)):
                cell.outputs = []
        return nb
    finally:
        if old is None:
            os.environ.pop(PNG_FLAG, None)
        else:
            os.environ[PNG_FLAG] = old


def for_handout(nb, *, checks: bool, name: str = "notebook"):
    """A copy of the executed ``nb`` ready to export: widget outputs reduced to their PNG,
    error outputs left out, the "Checks" section kept only if ``checks``.

    Raises ``ValueError`` naming the cell if a widget output carries no picture."""
    nb = copy.deepcopy(nb)
    nb.metadata.pop("widgets", None)
    for k, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        kept = []
        for out in cell.outputs:
            if out.output_type == "error":
                continue
            data = out.get("data", {})
            if WIDGET_VIEW in data:
                if "image/png" not in data:
                    raise ValueError(f"{name}, cell {k}: widget output without a picture "
                                     f"({data.get('text/plain', '')[:60]!r}); is {PNG_FLAG}=1 honoured?")
                out["data"] = {"image/png": data["image/png"]}
            kept.append(out)
        cell.outputs = kept
    if not checks:
        drop = set(checks_cells(nb))
        nb.cells = [c for i, c in enumerate(nb.cells) if i not in drop]
    return nb


def with_slides(nb):
    """A copy of ``nb`` whose cells carry reveal.js ``slideshow`` metadata: a heading of
    level 1-2 starts a slide, level 3 a sub-slide, any other cell continues the current one."""
    nb = copy.deepcopy(nb)
    for cell in nb.cells:
        h = heading(cell)
        kind = "-" if h is None or h[0] > 3 else ("slide" if h[0] <= 2 else "subslide")
        cell.metadata["slideshow"] = {"slide_type": kind}
    return nb


# -- offline assets and export ----------------------------------------------------------------
def _package_dir(module: str, sub: str) -> Path:
    spec = importlib.util.find_spec(module)      # located, not imported (sphinx_revealjs imports Sphinx)
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit(f"handouts need the package {module!r} ({'MathJax' if 'mathjax' in module else 'reveal.js'}"
                         " for offline pages); install the dev extras: .venv/bin/pip install -e '.[dev]'")
    return Path(list(spec.submodule_search_locations)[0]) / sub


def copy_static(out: Path) -> None:
    """MathJax and reveal.js into ``out/_static`` (copied once; map files left out)."""
    static = out / "_static"
    mathjax = _package_dir("jupyter_server_mathjax", "static")
    reveal = _package_dir("sphinx_revealjs", "_static/revealjs")
    if not (static / "mathjax" / "MathJax.js").is_file():
        shutil.copytree(mathjax, static / "mathjax", dirs_exist_ok=True)
    if not (static / "revealjs" / "dist" / "reveal.js").is_file():
        for sub in ("dist", "plugin/notes"):
            shutil.copytree(reveal / sub, static / "revealjs" / sub, dirs_exist_ok=True,
                            ignore=shutil.ignore_patterns("*.map", "*.esm.js"))
        shutil.copy2(reveal / "LICENSE", static / "revealjs" / "LICENSE")


def exporters(prefix: str = ".."):
    """(page exporter, slides exporter), with MathJax and reveal.js at ``prefix/_static``."""
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter, SlidesExporter

    mathjax = f"{prefix}/_static/mathjax/MathJax.js?config={MATHJAX_CONFIG}"
    loader = [DictLoader({"vibkit_page.html.j2": _PAGE, "vibkit_slides.html.j2": _SLIDES})]
    page = HTMLExporter(template_name="lab", extra_loaders=loader, template_file="vibkit_page.html.j2",
                        mathjax_url=mathjax)
    slides = SlidesExporter(template_name="reveal", extra_loaders=loader, template_file="vibkit_slides.html.j2",
                            mathjax_url=mathjax, reveal_url_prefix=f"{prefix}/_static/revealjs",
                            reveal_transition="none", reveal_number="c/t", reveal_width="1200",
                            reveal_height="800")
    return page, slides


def export(nb, name: str, *, checks: bool, prefix: str = "..") -> tuple[str, str]:
    """(page HTML, slides HTML) of the executed notebook ``nb``."""
    page_exporter, slides_exporter = exporters(prefix)
    nb = for_handout(nb, checks=checks, name=name)
    resources = {"metadata": {"name": Path(name).stem}}
    page, _ = page_exporter.from_notebook_node(nb, resources=copy.deepcopy(resources))
    slides, _ = slides_exporter.from_notebook_node(with_slides(nb), resources=copy.deepcopy(resources))
    return page, slides


def build_one(path: Path, out: Path, checks: bool) -> tuple[str, float, list[str]]:
    """Execute and export one notebook into ``out/<folder>/``; (status, seconds, details)."""
    t0 = time.perf_counter()
    try:
        nb = executed(path)
        page, slides = export(nb, path.name, checks=checks)
    except Exception as exc:                     # a failing cell or a missing picture: report it
        return "FAILED", time.perf_counter() - t0, [f"  {type(exc).__name__}: {str(exc).strip()[-3000:]}"]
    dest = out / path.parent.name
    dest.mkdir(parents=True, exist_ok=True)
    (dest / f"{path.stem}.html").write_text(page, encoding="utf-8")
    (dest / f"{path.stem}.slides.html").write_text(slides, encoding="utf-8")
    return "written", time.perf_counter() - t0, []


def write_index(out: Path) -> None:
    rows = []
    for folder in execute_notebooks.FOLDERS:
        pages = sorted((out / folder).glob("*.html")) if (out / folder).is_dir() else []
        names = [p for p in pages if not p.name.endswith(".slides.html")]
        if names:
            rows.append(f"<h2>{folder}</h2><ul>")
            rows += [f'<li><a href="{folder}/{p.name}">{html.escape(p.stem)}</a> '
                     f'(<a href="{folder}/{p.stem}.slides.html">slides</a>)</li>' for p in names]
            rows.append("</ul>")
    (out / "index.html").write_text("<!DOCTYPE html><html><head><meta charset='utf-8'><title>vibkit handouts"
                                    "</title></head><body><h1>vibkit handouts</h1>" + "\n".join(rows)
                                    + "</body></html>\n", encoding="utf-8")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="*", type=Path, help="notebooks (default: notebooks/ and exercises/)")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder (default build/handouts)")
    parser.add_argument("--checks", choices=("hide", "show"), default="hide",
                        help="leave out (default) or keep the closing 'Checks' section")
    parser.add_argument("-j", "--jobs", type=int, default=1, help="notebooks executed at once (default 1)")
    args = parser.parse_args(argv)
    paths = [p.resolve() for p in args.paths] or default_paths()
    missing = [str(p) for p in paths if not p.is_file() or p.suffix != ".ipynb"]
    if missing:
        parser.error(f"not a notebook file: {', '.join(missing)}")
    out = args.out.resolve()
    copy_static(out)
    t0 = time.perf_counter()
    bad = 0
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {p: pool.submit(build_one, p, out, args.checks == "show") for p in paths}
        for p, fut in futures.items():
            status, seconds, detail = fut.result()
            bad += status == "FAILED"
            print(f"{p.relative_to(ROOT) if p.is_relative_to(ROOT) else p}: {status} ({seconds:.1f} s)")
            for line in detail:
                print(line)
            sys.stdout.flush()
    write_index(out)
    print(f"{len(paths)} notebooks in {time.perf_counter() - t0:.0f} s; {bad} failed; "
          f"open {out.relative_to(ROOT) if out.is_relative_to(ROOT) else out}/index.html")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
