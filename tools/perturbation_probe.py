"""Audit aid: which printed digits move when the linear-algebra inputs are rounded differently?

Usage::

    .venv/bin/python tools/perturbation_probe.py [--delta 2e-14] [--seeds 2] [NOTEBOOK ...]

Each notebook (default: all of ``notebooks/`` and ``exercises/``) is executed once plainly and
once per seed with ``tools/perturb_kernel.py`` loaded in the kernel: every floating-point
array passed to numpy's or scipy's dense linear algebra is multiplied entry by entry by
``1 + delta * u``, ``u`` uniform in [-1, 1].  Every code cell whose text output changes is
listed with a diff, compared cells (those nbval checks) marked ``FAIL``; exit status 1 if a
compared cell changed.  With the default ``delta = 2e-14`` (about 90 rounding units, the
notebook policy's 100x) an unchanged output is that far above the rounding of its inputs.

This is a heuristic, not a proof: it does not model the algorithms' own normwise backward
error (see ``tools/perturb_kernel.py``), and a digit can be fragile yet not move in a few
random trials.  ``make portability`` is the gate; this helps decide how many digits a new
printout may show.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import execute_notebooks as ex  # noqa: E402

PATCH = Path(__file__).resolve().parent / "perturb_kernel.py"


def _texts(nb):
    return [("\n".join(ex.text_outputs(c)), "nbval-ignore-output" in c.metadata.get("tags", []))
            for c in nb.cells if c.cell_type == "code"]


def probe(path: Path, delta: float, seeds: int) -> tuple[int, list[str]]:
    os.environ.pop("VIBKIT_PERTURB", None)
    plain, _ = ex.execute(path, allow_errors=True)
    base = _texts(plain)
    lines, fails = [], 0
    for seed in range(seeds):
        os.environ["VIBKIT_PERTURB"] = repr(delta)
        os.environ["VIBKIT_PERTURB_SEED"] = str(seed)
        try:
            perturbed, _ = ex.execute(path, allow_errors=True,
                                      kernel_args=(f"--IPKernelApp.exec_files=['{PATCH}']",))
        finally:
            os.environ.pop("VIBKIT_PERTURB", None)
        for i, ((a, tagged), (b, _)) in enumerate(zip(base, _texts(perturbed), strict=True)):
            if a != b:
                fails += not tagged
                lines.append(f"  {'note' if tagged else 'FAIL'} code cell {i} (seed {seed}):")
                lines += ["    " + s for s in ex.difflib.unified_diff(a.splitlines(), b.splitlines(), "plain",
                                                                       "perturbed", lineterm="", n=0)
                          if not s.startswith(("---", "+++", "@@"))]
    return fails, lines


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="*", type=Path)
    parser.add_argument("--delta", type=float, default=2e-14,
                        help="relative perturbation (default 2e-14, about 90 rounding units)")
    parser.add_argument("--seeds", type=int, default=2, help="perturbed executions per notebook (default 2)")
    args = parser.parse_args(argv)
    paths = [p.resolve() for p in args.paths] or ex.default_paths()
    total = 0
    for p in paths:
        fails, lines = probe(p, args.delta, args.seeds)
        total += fails
        print(f"{p.relative_to(ex.ROOT)}: {'unchanged' if not lines else f'{fails} compared cell change(s)'}")
        print("\n".join(lines)) if lines else None
        sys.stdout.flush()
    print(f"{len(paths)} notebooks, delta = {args.delta:g}: {total} compared cell change(s)")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
