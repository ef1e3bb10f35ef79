"""Run every benchmark script in this folder (``make bench``), then print one table of all
their targets, met or missed; exit status 1 if any target is missed or any script fails.

Run: ``.venv/bin/python benchmarks/run_all.py [NAME ...]`` (NAME: a part of a script's
name, e.g. ``widgets``; default every ``bench_*.py``, then ``browser_latency.py``).  The scripts run one after another,
each in its own interpreter, their output shown as it comes.

The summary protocol: a script reports each target as one line written by :func:`target`,
``TARGET ok <what>: <measured vs target>`` or ``TARGET MISSED ...``.  A script that prints
no such line is summarised by its exit status alone (one row); a script whose exit status
is not 0 gets a failing row even when every line it printed was ``ok`` (it crashed, or it
checks more than it reports).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
_LINE = re.compile(r"^TARGET (ok|MISSED) (.*)$")


def target(what: str, ok: bool, detail: str) -> bool:
    """Print the summary line of one target (see the module docstring); returns ``ok``."""
    print(f"TARGET {'ok' if ok else 'MISSED'} {what}: {detail}", flush=True)
    return ok


def _load() -> str:
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def run(script: Path) -> tuple[int, list[tuple[bool, str]]]:
    """Run one script, echoing its output; its exit status and its TARGET lines."""
    proc = subprocess.Popen([sys.executable, "-u", str(script)], stdout=subprocess.PIPE,
                            text=True)
    rows = []
    for line in proc.stdout:
        sys.stdout.write(line)
        m = _LINE.match(line.rstrip("\n"))
        if m:
            rows.append((m.group(1) == "ok", m.group(2)))
    return proc.wait(), rows


def main(argv: list[str]) -> int:
    scripts = sorted(HERE.glob("bench_*.py")) + [HERE / "browser_latency.py"]   # the browser last
    if argv:
        scripts = [s for s in scripts if any(a in s.name for a in argv)]
        if not scripts:
            print(f"no benchmark script matches {argv}", file=sys.stderr)
            return 2
    print(f"benchmarks: {', '.join(s.name for s in scripts)} ({_load()})", flush=True)
    table = []
    for script in scripts:
        print(f"\n== {script.name} ({_load()})", flush=True)
        status, rows = run(script)
        table += [(script.name, ok, text) for ok, text in rows]
        if not rows:
            table.append((script.name, status == 0, f"exit status {status} (no TARGET lines)"))
        elif status != 0 and all(ok for ok, _ in rows):
            table.append((script.name, False, f"exit status {status} although every target was met"))
    width = max(len(name) for name, _, _ in table)
    print(f"\n== summary ({_load()})")
    for name, ok, text in table:
        print(f"{name:{width}s}  {'met   ' if ok else 'MISSED'}  {text}")
    missed = sum(not ok for _, ok, _ in table)
    print(f"{len(table) - missed} of {len(table)} targets met" + (f", {missed} MISSED" if missed else ""))
    return 1 if missed else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
