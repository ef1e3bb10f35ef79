"""Re-execute the lecture notebooks and the solved exercises so their stored outputs are what
the code computes today.

Usage (from the repository root; ``make notebooks`` runs the first form)::

    .venv/bin/python tools/execute_notebooks.py                 # all of notebooks/ and exercises/
    .venv/bin/python tools/execute_notebooks.py notebooks/09_mstmm_frequencies.ipynb
    .venv/bin/python tools/execute_notebooks.py --check         # execute, compare, write nothing
    .venv/bin/python tools/execute_notebooks.py --out /tmp/run1  # write executed copies there

Each notebook runs top to bottom in a fresh kernel of *this* Python (the interpreter running
the script, i.e. the project's ``.venv``; a ``python3`` kernelspec installed elsewhere is not
used), with the notebook's folder as working directory and no ``MPLBACKEND`` inherited (the
notebooks choose their backend in the first cell).  The stored file keeps the committed format,
so strict nbval and ``tests/test_notebooks_meta.py`` accept it: cell ids, tags and the
``python3`` kernelspec are kept; execution counts run 1, 2, ...; no timestamps
(``metadata.execution``) and no widget state (``metadata.widgets``) are stored, and widget
model ids are derived from the notebook and cell, so executing twice gives the same file
unless a computed output (or a figure) changed.  A notebook is written only if its
text changed, and never when a cell fails (the error is printed and the exit status is 1).

``--check`` executes without writing and prints, per notebook, the code cells whose text
outputs differ from the stored ones (images and widget model ids are not compared): exit
status 1 if any differ or fail.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import difflib
import hashlib
import os
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("notebooks", "exercises")
#: seconds one cell may run (the slowest cell takes a few seconds on a laptop)
CELL_TIMEOUT = 600
ANSI = re.compile(r"\x1b\[[0-9;]*m")
#: output fields that are not text the reader sees, or that differ on every run
NOT_TEXT = ("image/png", "image/jpeg", "application/vnd.jupyter.widget-view+json")


def default_paths() -> list[Path]:
    return [p for folder in FOLDERS for p in sorted((ROOT / folder).glob("*.ipynb"))]


def _kernel_manager():
    """A kernel manager whose ``python3`` kernel is this interpreter (``sys.executable``)."""
    import ipykernel.kernelspec
    from jupyter_client import KernelManager
    from jupyter_client.kernelspec import KernelSpecManager

    class ThisPythonSpecs(KernelSpecManager):
        def get_kernel_spec(self, kernel_name):
            if kernel_name == "python3":
                return self.kernel_spec_class(resource_dir=ipykernel.kernelspec.RESOURCES,
                                              **ipykernel.kernelspec.get_kernel_dict())
            return super().get_kernel_spec(kernel_name)

    return KernelManager(kernel_name="python3", kernel_spec_manager=ThisPythonSpecs())


def _embeds_png(html) -> bool:
    """Whether a stored ``text/html`` value carries a base64 PNG (ipympl's static snapshot)."""
    if html is None:
        return False
    return "data:image/png;base64," in ("".join(html) if isinstance(html, list) else html)


def normalise(nb, name: str) -> None:
    """Remove run-dependent data in place: cell timings, widget state, and the random widget
    model ids (no widget state is stored, so an id refers to nothing; it becomes a hash of the
    notebook name, cell id and output number).  A figure widget keeps one picture: its
    ``image/png`` (what handouts, nbconvert and a viewer without widget state show), not also
    the HTML snapshot that embeds the same PNG.  Join the pieces of a stream that the kernel
    happened to flush in several messages: consecutive outputs of the same stream become one (a
    stream after a figure stays after it)."""
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type != "code":
            continue
        joined = []
        for k, out in enumerate(cell.outputs):
            data = out.get("data", {})
            view = data.get("application/vnd.jupyter.widget-view+json")
            if isinstance(view, dict) and "model_id" in view:
                view["model_id"] = hashlib.sha256(f"{name}:{cell.get('id')}:{k}".encode()).hexdigest()[:32]
            if view is not None and "image/png" in data and _embeds_png(data.get("text/html")):
                del data["text/html"]     # ipympl's snapshot: the same PNG again, under a "Figure" label
            if out.output_type == "execute_result":
                out.execution_count = cell.execution_count
            prev = joined[-1] if joined else None
            if (out.output_type == "stream" and prev is not None and prev.output_type == "stream"
                    and prev.name == out.name):
                prev.text += out.text
            else:
                joined.append(out)
        cell.outputs = joined


def text_outputs(cell) -> list[str]:
    """The text of a code cell's outputs, as a reader sees it (no images, no model ids)."""
    texts = []
    for out in cell.get("outputs", []):
        if out["output_type"] == "stream":
            texts.append(f"[{out['name']}]\n{out['text']}")
        elif out["output_type"] == "error":
            marked = [ln for tb in out.get("traceback", []) for ln in ANSI.sub("", tb).splitlines()
                      if ln.lstrip().startswith("---->")]
            texts.append(f"[error] {out['ename']}: {out['evalue']}" + (f"\n{marked[-1]}" if marked else ""))
        else:
            data = out.get("data", {})
            widget = "application/vnd.jupyter.widget-view+json" in data
            for mime in sorted(data):
                if mime in NOT_TEXT or (widget and mime in ("text/html", "text/plain")):
                    continue      # a widget: its HTML snapshot embeds a PNG, text/plain is its repr
                value = data[mime]
                texts.append(f"[{mime}]\n{''.join(value) if isinstance(value, list) else value}")
    return texts


def execute(path: Path, *, kernel_args: tuple[str, ...] = (), allow_errors: bool = False):
    """Execute one notebook in a fresh kernel; return (notebook, seconds).  Raises on a failed
    cell unless ``allow_errors``; ``kernel_args`` are extra IPython kernel options."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    kernelspec = dict(nb.metadata.get("kernelspec", {}))
    if kernelspec.get("name") != "python3":
        raise SystemExit(f"{path}: kernelspec name must be 'python3', found {kernelspec.get('name')!r}")
    env_backend = os.environ.pop("MPLBACKEND", None)
    t0 = time.perf_counter()
    try:
        client = NotebookClient(nb, km=_kernel_manager(), timeout=CELL_TIMEOUT, allow_errors=allow_errors,
                                record_timing=False, store_widget_state=False,
                                # the kernel's own log (a TCP-transport warning) is not ours
                                extra_arguments=["--IPKernelApp.log_level=ERROR", *kernel_args],
                                resources={"metadata": {"path": str(path.parent)}})
        client.execute()
    finally:
        if env_backend is not None:
            os.environ["MPLBACKEND"] = env_backend
    seconds = time.perf_counter() - t0
    nb.metadata["kernelspec"] = kernelspec
    version = nb.metadata.get("language_info", {}).get("version")
    here = ".".join(map(str, sys.version_info[:3]))
    if version != here:
        raise SystemExit(f"{path}: the kernel runs Python {version}, this script {here}")
    normalise(nb, path.name)
    return nb, seconds


def _diff_cells(old, new) -> list[str]:
    lines = []
    old_code = [c for c in old.cells if c.cell_type == "code"]
    new_code = [c for c in new.cells if c.cell_type == "code"]
    for i, (a, b) in enumerate(zip(old_code, new_code, strict=True)):
        ta, tb = "\n".join(text_outputs(a)), "\n".join(text_outputs(b))
        if ta != tb:
            tags = ",".join(b.metadata.get("tags", [])) or "compared"
            lines.append(f"  code cell {i} ({tags}):")
            lines += ["    " + s for s in difflib.unified_diff(ta.splitlines(), tb.splitlines(),
                                                               "stored", "computed", lineterm="", n=0)
                      if not s.startswith(("---", "+++"))]
    return lines


def run_one(path: Path, check: bool, out: Path | None = None) -> tuple[str, int, list[str]]:
    """Execute ``path``; write it (unless ``check``), or a copy to ``out/<folder>/<name>``.
    Returns (status, seconds, detail lines)."""
    import nbformat

    old_text = path.read_text(encoding="utf-8")
    old = nbformat.reads(old_text, as_version=4)
    try:
        nb, seconds = execute(path)
    except Exception as exc:                      # a failing cell: report, keep the file
        return "FAILED", 0, [f"  {type(exc).__name__}: {str(exc).strip()[-3000:]}"]
    diff = _diff_cells(old, nb)
    new_text = nbformat.writes(nb) + "\n"
    if out is not None:
        dest = out / path.parent.name / path.name
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_text(new_text, encoding="utf-8")
    if new_text == old_text:
        return "unchanged", seconds, []
    if check or out is not None:
        return ("outputs differ" if diff else "metadata differs"), seconds, diff
    path.write_text(new_text, encoding="utf-8")
    return ("updated" if diff else "updated (metadata)"), seconds, diff


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="*", type=Path, help="notebooks (default: notebooks/ and exercises/)")
    parser.add_argument("--check", action="store_true", help="execute and compare; write nothing")
    parser.add_argument("--out", type=Path, help="write the executed copies under OUT/<folder>/ instead")
    parser.add_argument("-j", "--jobs", type=int, default=1, help="notebooks executed at once (default 1)")
    args = parser.parse_args(argv)
    paths = [p.resolve() for p in args.paths] or default_paths()
    missing = [str(p) for p in paths if not p.is_file() or p.suffix != ".ipynb"]
    if missing:
        parser.error(f"not a notebook file: {', '.join(missing)}")
    t0 = time.perf_counter()
    bad = 0
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {p: pool.submit(run_one, p, args.check, args.out) for p in paths}
        for p, fut in futures.items():
            status, seconds, detail = fut.result()
            bad += status == "FAILED" or (args.check and status != "unchanged")
            print(f"{p.relative_to(ROOT) if p.is_relative_to(ROOT) else p}: {status} ({seconds:.1f} s)")
            for line in detail:
                print(line)
            sys.stdout.flush()
    print(f"{len(paths)} notebooks in {time.perf_counter() - t0:.0f} s; "
          f"{bad} {'failed or differ' if args.check else 'failed'}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
