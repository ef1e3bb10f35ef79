"""Handouts (``make handouts``, ``tools/handouts.py``): HTML pages and reveal.js slides in which
every explorer is a picture, one slide per section, the closing "Checks" section optional, and
exercise sheets without their solutions.

Built once per module from one lecture with an explorer and ipympl figures (notebook 05) and one
exercise sheet with a figure (exercise 07), each executed in a fresh kernel (about 20 s).  The
references are independent of the tool: explorers are counted from the stored notebook's
outputs, sections from its markdown, solution text from the solved notebook's marker blocks.
"""

from __future__ import annotations

import base64
import concurrent.futures
import hashlib
import importlib.util
import io
import re
import sys
from html.parser import HTMLParser
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
LECTURE = ROOT / "notebooks" / "05_expansion_and_free_vibration.ipynb"
SHEET = ROOT / "exercises" / "07_transfer_matrix_chain.ipynb"
REPR_TEXT = ("Explorer(", "children=(", "HBox(", "VBox(", "Canvas(", "Figure size")


def _tool():
    spec = importlib.util.spec_from_file_location("handouts", ROOT / "tools" / "handouts.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["handouts"] = module       # its functions run in a worker process (below)
    spec.loader.exec_module(module)
    return module


ho = _tool()


class _Page(HTMLParser):
    """The text a reader sees (scripts and styles left out), the images' sources, the
    scripts' and style sheets' addresses, and the reveal.js slide tree."""

    def __init__(self, text: str):
        super().__init__(convert_charrefs=True)
        self.raw = text
        self.text, self.images, self.links = [], [], []
        self.slides = []            # per slide: its number of sub-slides
        self._skip = 0
        self._stack = []            # open <section> depths / "slides" div marker
        self._in_slides = 0
        self.feed(text)
        self.text = "".join(self.text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in ("script", "style"):
            self._skip += 1
            if a.get("src"):
                self.links.append(a["src"])
        if tag == "link" and a.get("href"):
            self.links.append(a["href"])
        if tag == "img":
            self.images.append(a.get("src", ""))
        if tag == "section":
            depth = sum(1 for s in self._stack if s == "section")
            if depth == 0:
                self.slides.append(0)
            elif depth == 1:
                self.slides[-1] += 1
            self._stack.append("section")
        elif tag == "div":
            self._stack.append("div")

    def handle_endtag(self, tag):
        if tag in ("script", "style"):
            self._skip -= 1
        if tag in ("section", "div"):
            while self._stack:
                if self._stack.pop() == tag:
                    break

    def handle_data(self, data):
        if not self._skip:
            self.text.append(data)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """{(path, checks): (executed notebook, page, slides)} and the output folder with the
    offline assets."""
    out = tmp_path_factory.mktemp("handouts")
    ho.copy_static(out)
    result = {}
    stored = {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in (LECTURE, SHEET)}
    # executed in a worker process, as `make handouts` does: the kernel clients' sockets
    # close with it (in this process they would warn, unclosed, at garbage collection)
    with concurrent.futures.ProcessPoolExecutor(max_workers=1) as pool:
        executed = list(pool.map(ho.executed, (LECTURE, SHEET)))
    for path, nb in zip((LECTURE, SHEET), executed):
        for checks in (False, True):
            page, slides = ho.export(nb, path.name, checks=checks)
            result[path, checks] = (nb, _Page(page), _Page(slides))
    # the stored notebooks are read, never written (slide metadata goes on copies)
    assert {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in stored} == stored
    return result, out


def _stored(path):
    return nbformat.read(path, as_version=4)


def _explorer_outputs(nb):
    """Explorer outputs of a notebook: widget views whose repr names an ``...Explorer``."""
    return [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs
            if "application/vnd.jupyter.widget-view+json" in out.get("data", {})
            and re.match(r"\w+Explorer\(", out["data"].get("text/plain", ""))]


def _sections(nb):
    """(slides, sub-slides) expected: markdown cells opening with a level 1-2 (3) heading,
    the "Checks" section left out; read off the stored notebook's markdown."""
    slides = subslides = 0
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        first = cell.source.lstrip("\n").split("\n", 1)[0]
        if first.startswith(("# ", "## ")) and first.strip("# ").strip() != "Checks":
            slides += 1
        elif first.startswith("### "):
            subslides += 1
    return slides, subslides


@pytest.mark.parametrize("path", [LECTURE, SHEET], ids=["lecture", "sheet"])
@pytest.mark.parametrize("checks", [False, True], ids=["checks-hidden", "checks-shown"])
def test_no_widget_repr_text_survives(built, path, checks):
    _, page, slides = built[0][path, checks]
    for doc in (page, slides):
        found = [t for t in REPR_TEXT if t in doc.text]
        assert not found, f"{path.name}: widget repr text in the handout: {found}"


def test_every_explorer_has_its_picture(built):
    nb, page, slides = built[0][LECTURE, False]
    # reference: the explorers the stored notebook displays (one in notebook 05)
    stored = _explorer_outputs(_stored(LECTURE))
    assert len(stored) == 1
    pictures = [out["data"]["image/png"] for out in _explorer_outputs(nb)]
    assert len(pictures) == len(stored)
    from PIL import Image

    for png in pictures:
        image = Image.open(io.BytesIO(base64.b64decode(png))).convert("RGB")
        # the explorer's figure (8 x 4 in at dpi 80 or larger), drawn: not a blank canvas
        assert image.width >= 400 and image.height >= 200
        assert len(image.getcolors(maxcolors=1 << 20)) > 10
        for doc in (page, slides):
            assert f"data:image/png;base64,{png}" in doc.images
    # every image output of the handout is an <img> (ipympl figures: their PNG, no "Figure" label)
    images = sum("image/png" in out.get("data", {}) for cell in ho.for_handout(nb, checks=False).cells
                 if cell.cell_type == "code" for out in cell.outputs)
    for doc in (page, slides):
        assert sum(src.startswith("data:image/png") for src in doc.images) == images == 3


def test_explorer_bundle_has_png_only_when_asked(monkeypatch):
    # the hook in vibkit/widgets/_base.py: off by default, the view's PNG when asked (Agg view)
    from vibkit.widgets import modes_explorer

    ex = modes_explorer("chain", n=3)
    monkeypatch.delenv(ho.PNG_FLAG, raising=False)
    assert "image/png" not in ex._repr_mimebundle_()
    monkeypatch.setenv(ho.PNG_FLAG, "1")
    bundle = ex._repr_mimebundle_()
    assert base64.b64decode(bundle["image/png"]) == ex.view.value
    assert "application/vnd.jupyter.widget-view+json" in bundle


@pytest.mark.parametrize("path", [LECTURE, SHEET], ids=["lecture", "sheet"])
def test_one_slide_per_section(built, path):
    slides_want, subslides_want = _sections(_stored(path))
    assert slides_want >= 6
    _, _, slides = built[0][path, False]
    assert len(slides.slides) == slides_want
    assert sum(slides.slides) - len(slides.slides) == subslides_want
    # with the Checks section shown, it is one slide more
    assert len(built[0][path, True][2].slides) == slides_want + 1


@pytest.mark.parametrize("path, marker", [(LECTURE, "all checks passed"), (SHEET, "check_all")],
                         ids=["lecture", "sheet"])
def test_checks_section_hidden_or_shown(built, path, marker):
    for checks in (False, True):
        _, page, slides = built[0][path, checks]
        for doc in (page, slides):
            assert ('id="Checks"' in doc.raw) is checks       # the heading's anchor
            assert (marker in doc.text) is checks
    # the rest is there either way
    assert "Summary" in built[0][path, False][1].text


def test_sheet_has_no_solution_text(built):
    from vibkit.exercise_data.student import strip_notebook

    solved = _stored(SHEET)

    stripped = nbformat.from_dict(strip_notebook(solved, name=SHEET.name))
    kept = {ln.strip() for cell in stripped.cells for ln in "".join(cell.source).splitlines()}
    secret, inside = [], False
    for cell in solved.cells:
        for ln in cell.source.splitlines():
            if re.match(r"\s*#+\s*BEGIN (SOLUTION|HIDDEN TESTS)", ln):
                inside = True
            elif re.match(r"\s*#+\s*END (SOLUTION|HIDDEN TESTS)", ln):
                inside = False
            elif inside and len(ln.strip()) > 12 and ln.strip() not in kept:
                secret.append(ln.strip())
        if cell.cell_type == "code" and "BEGIN SOLUTION" in cell.source:
            for out in cell.outputs:     # what the solution printed
                secret += [ln.strip() for ln in out.get("text", "").splitlines() if len(ln.strip()) > 12]
    assert len(secret) >= 20
    for checks in (False, True):
        _, page, slides = built[0][SHEET, checks]
        for doc in (page, slides):
            leaked = [s for s in secret if s in doc.text]
            assert not leaked, leaked[:3]
            # a sheet before it is worked: given data shown, no feedback, no tracebacks
            assert "m1 = 2 kg, m2 = 1 kg" in doc.text and "YOUR CODE HERE" in doc.text
            for noise in ("not answered yet", "Traceback", "NotImplementedError", "Ellipsis"):
                assert noise not in doc.text


def test_pages_work_offline(built):
    results, out = built
    for (path, _), (_, page, slides) in results.items():
        for doc in (page, slides):
            assert doc.links, "MathJax (and reveal.js on slides) must be linked"
            for link in doc.links:
                assert not re.match(r"(https?:)?//", link), f"{path.name} loads {link} from the network"
                local = (out / path.parent.name / link.split("?")[0]).resolve()
                assert local.is_file() and local.is_relative_to(out), link
    assert any("reveal.js" in link for link in results[LECTURE, False][2].links)


def test_checks_cells_and_headings():
    nb = nbformat.v4.new_notebook(cells=[
        nbformat.v4.new_markdown_cell("# Title"),
        nbformat.v4.new_markdown_cell("## Checks ##\nasserts below"),
        nbformat.v4.new_code_cell("assert True"),
        nbformat.v4.new_markdown_cell("### a sub-heading stays inside"),
        nbformat.v4.new_markdown_cell("text with\n## a heading on line 2 is no heading cell"),
        nbformat.v4.new_markdown_cell("## After"),
        nbformat.v4.new_code_cell("x = 1"),
    ])
    assert ho.checks_cells(nb) == [1, 2, 3, 4]
    assert [ho.heading(c) for c in nb.cells] == [(1, "Title"), (2, "Checks"), None, (3, "a sub-heading stays inside"),
                                                None, (2, "After"), None]
    before = hashlib.sha256(nbformat.writes(nb).encode()).hexdigest()
    kinds = [c.metadata["slideshow"]["slide_type"] for c in ho.with_slides(nb).cells]
    assert kinds == ["slide", "slide", "-", "subslide", "-", "slide", "-"]
    assert [c.source for c in ho.for_handout(nb, checks=False).cells] == ["# Title", "## After", "x = 1"]
    assert hashlib.sha256(nbformat.writes(nb).encode()).hexdigest() == before     # copies only


def test_widget_output_without_picture_is_an_error():
    cell = nbformat.v4.new_code_cell("modes_explorer()")
    cell.outputs = [nbformat.v4.new_output("execute_result", execution_count=1, data={
        "text/plain": "ModesExplorer(children=(HBox(", "application/vnd.jupyter.widget-view+json":
        {"model_id": "0" * 32, "version_major": 2, "version_minor": 0}})]
    nb = nbformat.v4.new_notebook(cells=[cell])
    with pytest.raises(ValueError, match=r"demo\.ipynb, cell 0: widget output without a picture"):
        ho.for_handout(nb, checks=True, name="demo.ipynb")
