"""The grader's side inside a submission's kernel (``vibkit-exercises grade``).

The grader runs every submission in a fresh kernel with one cell of its own before the
student's (:func:`install`: record the calls of the flagged vibkit functions made from the
student's code) and one after (:func:`harvest`: print the student's answers as plain data,
the variant the notebook activated and the recorded calls, one JSON line).  Nothing here
decides a grade: the grader re-checks the plain answers in its own process against the data it
derives from the student id.
"""

from __future__ import annotations

import functools
import importlib
import json
import linecache
import sys

__all__ = ["MARK", "install", "harvest", "plain"]

#: Prefix of the line :func:`harvest` prints.
MARK = "VIBKIT-HARVEST "
_CALLS: dict = {}          # flagged name -> [[source line, source of its cell] per call, <= 5]
_OWN = __name__


def _caller_outside(frame) -> bool:
    while frame is not None and frame.f_globals.get("__name__") == _OWN:
        frame = frame.f_back
    return frame is not None and not str(frame.f_globals.get("__name__", "")).startswith("vibkit")


def _resolve(name: str):
    """(owner, attribute) of a dotted name such as ``vibkit.mstmm.Chain.transfer_matrix``."""
    parts = name.split(".")
    for i in range(len(parts) - 1, 0, -1):
        try:
            owner = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for p in parts[i:-1]:
            owner = getattr(owner, p)
        return owner, parts[-1]
    raise ImportError(name)


def _wrap(name: str, fn):
    @functools.wraps(fn)
    def recorded(*args, **kwargs):
        frame = sys._getframe(1)
        if _caller_outside(frame):
            while frame is not None and frame.f_globals.get("__name__") == _OWN:
                frame = frame.f_back
            line = linecache.getline(frame.f_code.co_filename, frame.f_lineno).strip()
            seen = _CALLS.setdefault(name, [])
            entry = [line, "".join(linecache.getlines(frame.f_code.co_filename))]
            if len(seen) < 5 and entry not in seen:
                seen.append(entry)
        return fn(*args, **kwargs)

    recorded.__vibkit_probe__ = True
    return recorded


def install(names) -> None:
    """Record calls of the callables ``names`` (dotted) made from outside vibkit."""
    for name in names:
        try:
            owner, attr = _resolve(name)
        except (ImportError, AttributeError):
            continue
        raw = owner.__dict__.get(attr) if isinstance(owner, type) else getattr(owner, attr, None)
        if raw is None or getattr(raw, "__vibkit_probe__", False) or not callable(raw):
            continue
        wrapped = _wrap(name, raw)
        setattr(owner, attr, wrapped)
        home = sys.modules.get(getattr(raw, "__module__", "") or "")
        if home is not None and home is not owner and getattr(home, attr, None) is raw:
            setattr(home, attr, wrapped)


def plain(value, depth: int = 0):
    """``value`` as JSON-ready data the grader can check again (arrays as real/imaginary lists)."""
    if value is None or value is Ellipsis:
        return {"t": "none"}
    if depth > 4:
        return {"t": "other", "type": type(value).__name__}
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return {"t": "bool", "v": bool(value)}
    if isinstance(value, str):
        return {"t": "str", "v": value}
    if isinstance(value, dict):
        return {"t": "dict", "v": {str(k): plain(v, depth + 1) for k, v in value.items()}}
    if hasattr(value, "omega") and hasattr(value, "shapes"):
        return {"t": "modal", "omega": plain(value.omega, depth + 1),
                "shapes": plain(value.shapes, depth + 1)}
    if type(value).__name__ == "System":
        return {"t": "other", "type": "System"}
    if _is_model(value):            # MSTMM elements and chains: pickled (read back restricted)
        import base64
        import pickle

        try:
            return {"t": "pickle", "v": base64.b64encode(pickle.dumps(value)).decode("ascii")}
        except Exception:                          # noqa: BLE001 - not picklable: unreadable
            return {"t": "other", "type": type(value).__name__}
    if (type(value).__module__ or "").startswith("sympy") and getattr(value, "free_symbols", None):
        return {"t": "symbols", "v": sorted(str(s) for s in value.free_symbols)}
    try:
        import numpy as np

        if (type(value).__module__ or "").startswith("sympy"):
            value = value.tolist() if hasattr(value, "tolist") else complex(value)
        if callable(value) or isinstance(value, (bytes, set)):
            raise TypeError
        arr = np.array(value, dtype=complex)
        return {"t": "array", "shape": list(arr.shape), "re": arr.real.ravel().tolist(),
                "im": arr.imag.ravel().tolist(), "complex": bool(np.iscomplexobj(value))}
    except (TypeError, ValueError, OverflowError):
        return {"t": "other", "type": type(value).__name__}


def _is_model(value) -> bool:
    """A vibkit model object, or a list/tuple of them (an answer made of elements)."""
    if isinstance(value, (list, tuple)):
        return bool(value) and all(_is_model(v) for v in value)
    return (type(value).__module__ or "").startswith("vibkit.") and not callable(value)


def harvest(namespace: dict, spec: dict) -> None:
    """Print the answers of ``spec["parts"]`` ({part id: [expressions]}), the activated
    variants and the recorded calls as one line ``MARK + json``."""
    from .variants import kernel_state

    answers = {}
    for pid, exprs in spec["parts"].items():
        found = {"t": "missing", "tried": list(exprs)}
        for expr in exprs:
            try:
                value = eval(expr, namespace)      # noqa: S307 - the student's own expression, in their kernel
            except Exception:                      # noqa: BLE001 - a name that is not there
                continue
            found = plain(value)
            if found["t"] != "none":
                break
        answers[pid] = found
    variants = {ex: {"student": v.student, "data": v.data} for ex, v in kernel_state().items()}
    print(MARK + json.dumps({"answers": answers, "variants": variants, "calls": _CALLS},
                            allow_nan=True))
