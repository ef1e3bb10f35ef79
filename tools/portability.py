"""Portability probe: run the whole suite twice, with one BLAS thread and with the default
thread count, and report every result that depends on the run.

Usage (``make portability`` passes the same arguments as ``make test``)::

    .venv/bin/python tools/portability.py [--dir DIR] -- -n 2 --dist loadfile tests vibkit \\
        notebooks exercises --nbval --nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg

Why: the number of BLAS threads changes the order of floating-point sums, so results change
at rounding level, as they do on another CPU or with another BLAS build.  A test or a stored
notebook output that passes only with one summation order would fail on someone else's
machine.  Run 1 sets ``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` to
1; run 2 removes all three (the library's default: one thread per core).  Each run is one
pytest over the arguments given (unit and property tests, doctests, strict nbval: every
notebook is executed once per run in a fresh kernel), with ``tools/nbval_record.py``
recording each test's outcome and each notebook cell's computed output.

Reported, and each makes the exit status 1:

* a test (or notebook cell) that failed in either run, with the run it failed in;
* a compared notebook output (a cell not tagged ``nbval-ignore-output``) whose text differs
  between the two runs, or from the stored output (a diff of the lines);
* a tagged cell whose output is the same in both runs but differs from the stored one: the
  stored notebook is stale (``make notebooks`` re-executes it).

A tagged cell whose output differs between the two runs is listed as a note (that is why it
is tagged), not as a failure; so is a stale cell tagged ``machine-dependent`` as well (its text
depends on the machine by nature, e.g. the basis returned for a repeated eigenvalue).  Images
and displayed widgets are not compared.  Exit status 0 means: the same results with both thread counts
and the stored outputs are what the code computes.  Logs and records stay in DIR (a new
temporary folder unless ``--dir`` is given).
"""

from __future__ import annotations

import argparse
import difflib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
RUNS = (("one-thread", "1"), ("default-threads", None))


def run_suite(name: str, threads: str | None, pytest_args: list[str], base: Path) -> tuple[Path, float, str]:
    """One pytest run with the given BLAS thread setting; returns (record dir, seconds, summary)."""
    rec = base / name
    rec.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    for var in THREAD_VARS:
        env.pop(var, None)
        if threads is not None:
            env[var] = threads
    env["VIBKIT_PROBE_DIR"] = str(rec)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "tools"), *filter(None, [env.get("PYTHONPATH")])])
    cmd = [sys.executable, "-m", "pytest", "-p", "nbval_record", "-p", "no:cacheprovider", *pytest_args]
    setting = ", ".join(f"{v}={threads}" for v in THREAD_VARS) if threads else \
        f"{', '.join(THREAD_VARS)} unset ({os.cpu_count()} CPUs)"
    print(f"[{name}] {setting}", flush=True)
    t0 = time.perf_counter()
    with open(rec / "pytest.log", "w", encoding="utf-8") as log:
        subprocess.run(cmd, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT, check=False)
    seconds = time.perf_counter() - t0
    lines = (rec / "pytest.log").read_text(encoding="utf-8", errors="replace").strip().splitlines()
    summary = lines[-1].strip("= ") if lines else "(no output)"
    print(f"[{name}] {summary}; {seconds:.0f} s; log {rec / 'pytest.log'}", flush=True)
    return rec, seconds, summary


def _load_outputs(rec: Path) -> dict[str, dict]:
    found = {}
    for f in sorted((rec / "outputs").glob("*.json")):
        data = json.loads(f.read_text(encoding="utf-8"))
        found[data["path"]] = data["cells"]
    return found


def _diff(a: list[str], b: list[str], name_a: str, name_b: str) -> list[str]:
    text_a, text_b = "\n".join(a).splitlines(), "\n".join(b).splitlines()
    return ["      " + s for s in difflib.unified_diff(text_a, text_b, name_a, name_b, lineterm="", n=0)
            if not s.startswith(("---", "+++", "@@"))]


def compare(recs: list[Path]) -> tuple[list[str], list[str]]:
    """Failures and notes from the records of the two runs."""
    (na, ra), (nb, rb) = [(r.name, r) for r in recs]
    problems, notes = [], []
    outcomes = []
    for r in recs:
        f = r / "outcomes.json"
        if not f.is_file():
            problems.append(f"{r.name}: no outcomes recorded (pytest did not finish; see {r / 'pytest.log'})")
        outcomes.append(json.loads(f.read_text(encoding="utf-8")) if f.is_file() else {})
    oa, ob = outcomes
    for nodeid in sorted(set(oa) | set(ob)):
        a, b = oa.get(nodeid, "not run"), ob.get(nodeid, "not run")
        if "failed" in (a, b):
            problems.append(f"test {nodeid}: {na} {a}, {nb} {b}")
        elif a != b and "not run" in (a, b):
            problems.append(f"test {nodeid}: {na} {a}, {nb} {b} (collected in one run only: "
                            f"did the tree change during the probe?)")
        elif a != b:
            notes.append(f"test {nodeid}: {na} {a}, {nb} {b}")
    cells_a, cells_b = _load_outputs(ra), _load_outputs(rb)
    for path in sorted(set(cells_a) | set(cells_b)):
        if path not in cells_a or path not in cells_b:
            problems.append(f"{path}: executed in only one run")
            continue
        for num in sorted(set(cells_a[path]) | set(cells_b[path]), key=int):
            ca, cb = cells_a[path].get(num), cells_b[path].get(num)
            if ca is None or cb is None:
                problems.append(f"{path} code cell {num}: executed in only one run")
                continue
            where = f"{path} code cell {num} ({'compared' if ca['compared'] else 'nbval-ignore-output'})"
            first = (ca["source"].strip().splitlines() or [""])[0][:70]
            if ca["computed"] != cb["computed"]:
                lines = [f"{where}: output differs between the runs  [{first}]",
                         *_diff(ca["computed"], cb["computed"], na, nb)]
                (problems if ca["compared"] else notes).extend(lines)
            elif ca["computed"] != ca["stored"]:
                kind = "differs from the stored output" if ca["compared"] else \
                    "stored output is stale (the same in both runs, not what is stored)"
                lines = [f"{where}: {kind}  [{first}]", *_diff(ca["stored"], ca["computed"], "stored", "computed")]
                machine = not ca["compared"] and ca.get("machine_dependent")
                (notes if machine else problems).extend(lines)
    return problems, notes


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     usage="%(prog)s [--dir DIR] -- PYTEST_ARGS...")
    parser.add_argument("--dir", type=Path, help="keep logs and records here (default: a new temporary folder)")
    parser.add_argument("pytest_args", nargs=argparse.REMAINDER)
    args = parser.parse_args(argv)
    pytest_args = args.pytest_args[1:] if args.pytest_args[:1] == ["--"] else args.pytest_args
    if not pytest_args:
        parser.error("give the suite's pytest arguments after '--' (see make portability)")
    base = args.dir.resolve() if args.dir else Path(tempfile.mkdtemp(prefix="vibkit-portability-"))
    base.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    recs = [run_suite(name, threads, pytest_args, base)[0] for name, threads in RUNS]
    problems, notes = compare(recs)
    print()
    for line in notes:
        print("NOTE " + line if not line.startswith(" ") else line)
    for line in problems:
        print("FAIL " + line if not line.startswith(" ") else line)
    verdict = "portability probe FAILED" if problems else "portability probe passed"
    n_fail = sum(not line.startswith(" ") for line in problems)
    print(f"\n{verdict}: {n_fail} problem(s), {sum(not s.startswith(' ') for s in notes)} note(s); "
          f"{time.perf_counter() - t0:.0f} s in all; records in {base}")
    (base / "report.txt").write_text("\n".join(notes + problems + [verdict]) + "\n", encoding="utf-8")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
