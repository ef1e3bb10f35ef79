"""pytest plugin of the portability probe (``tools/portability.py``): records what one run of
the suite computed, so two runs can be compared.

Loaded with ``-p nbval_record`` (``tools/`` on ``PYTHONPATH``) and active only when
``VIBKIT_PROBE_DIR`` names a folder.  It writes there

* ``outcomes.json``: every test id with ``passed``, ``failed`` or ``skipped`` (the worst
  phase: setup, call or teardown), written by the controlling process;
* ``outputs/<folder>__<notebook>.json``: for every code cell nbval executed, whether nbval
  compares its output (not tagged ``nbval-ignore-output``), the computed and the stored output
  as nbval sees them (sanitised with ``--nbval-sanitize-with``, streams joined; images, widget
  model ids and the HTML/text stand-ins of a displayed widget left out), and whether the cell
  is tagged ``machine-dependent``; written by the process that ran the notebook.

Nothing is recorded, and nothing changes, without ``VIBKIT_PROBE_DIR``.
"""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path

import pytest

_DIR = os.environ.get("VIBKIT_PROBE_DIR")
#: tag of an ignored cell whose text depends on the machine by nature (e.g. the basis chosen in
#: a repeated eigenspace): the probe reports its differences as notes, never as failures
MACHINE_DEPENDENT = "machine-dependent"
_RANK = {"passed": 0, "skipped": 1, "failed": 2}
_outcomes: dict[str, str] = {}
_cells: dict[str, dict[str, dict]] = {}


def _view(item, outputs) -> list[str]:
    """Outputs as nbval compares them: one ``key: value`` string per field, sanitised."""
    from nbval.plugin import coalesce_streams, transform_streams_for_comparison

    skip = set(item.parent.skip_compare) | {"image/png", "image/jpeg"}
    lines = []
    for out in transform_streams_for_comparison(coalesce_streams([o.copy() for o in outputs])):
        data = out.get("data", {})
        widget = "application/vnd.jupyter.widget-view+json" in data
        for key in sorted(out):
            if key == "data":
                for mime in sorted(data):
                    # a widget's HTML snapshot embeds a PNG; its text/plain is the widget's repr
                    if mime not in skip and not (widget and mime in ("text/html", "text/plain")):
                        lines.append(f"{mime}: {item.sanitize(_text(data[mime]))}")
            elif key not in skip:
                lines.append(f"{key}: {item.sanitize(_text(out[key]))}")
    return lines


def _text(value) -> str:
    if isinstance(value, list):
        return "".join(map(str, value))
    return value if isinstance(value, str) else json.dumps(value, sort_keys=True)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    # nbval's comparison joins the stored streams in place; keep the stored outputs as committed
    if _DIR and hasattr(item, "test_outputs"):
        item._stored_outputs = copy.deepcopy(item.cell.outputs)
    yield


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    if not _DIR or call.when != "call" or not hasattr(item, "test_outputs"):
        return
    report = outcome.get_result()
    computed = item.test_outputs or []
    _cells.setdefault(str(item.path), {})[str(item.cell_num)] = {
        "compared": bool(item.options["check"]),
        "machine_dependent": MACHINE_DEPENDENT in item.cell.metadata.get("tags", []),
        "outcome": report.outcome,
        "computed": _view(item, computed),
        "stored": _view(item, getattr(item, "_stored_outputs", item.cell.outputs)),
        "source": item.cell.source,
    }


def pytest_runtest_logreport(report):
    if not _DIR:
        return
    old = _outcomes.get(report.nodeid, "passed")
    new = "skipped" if report.skipped else report.outcome
    _outcomes[report.nodeid] = max(old, new, key=_RANK.__getitem__)


def pytest_sessionfinish(session):
    if not _DIR:
        return
    out = Path(_DIR)
    (out / "outputs").mkdir(parents=True, exist_ok=True)
    for path, cells in _cells.items():
        p = Path(path)
        (out / "outputs" / f"{p.parent.name}__{p.stem}.json").write_text(
            json.dumps({"path": f"{p.parent.name}/{p.name}", "cells": cells}, indent=1), encoding="utf-8")
    if not hasattr(session.config, "workerinput"):          # the controller (or no xdist)
        (out / "outcomes.json").write_text(json.dumps(_outcomes, indent=1, sort_keys=True),
                                           encoding="utf-8")
