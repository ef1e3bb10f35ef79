"""``explore``: sliders for the parameters of your own model, in the explorer that fits it.

:func:`explore` takes a function that builds a model (a classic :class:`vibkit.System` or an
MSTMM :class:`vibkit.mstmm.Chain`) from keyword arguments, and one range per argument; it
returns an explorer with one control per argument that calls the function again whenever a
control moves and shows the new model (the explorer's ``system=`` / ``chain=`` argument with
``params``, :mod:`._model_source`).
"""

from __future__ import annotations

from numbers import Real

import numpy as np

from .._checks import option
from ..errors import ParameterError
from ._model_source import Choice, ModelSource, Param

__all__ = ["explore", "EXPLORERS", "ranges_to_params"]

#: Explorers :func:`explore` can use, and the model each shows.
EXPLORERS = {"modes": "system", "orthogonality": "system", "expansion": "system", "response": "system",
             "mstmm": "chain", "mstmm_response": "chain"}


def _finite(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, Real) or not np.isfinite(value):
        raise ParameterError(f"{name} must be a finite real number; got {value!r}")
    return value


def ranges_to_params(ranges: dict) -> dict:
    """The explorers' ``params`` for :func:`explore`'s ``**ranges``.

    ``(lo, hi)`` -> :class:`Param` (log when 0 < lo and hi / lo >= 100); ``(lo, hi, step)``
    -> linear :class:`Param` with that step; a list -> :class:`Choice`; a number v > 0 -> a
    log slider over [v / 10, 10 v] starting at v; a Param or Choice as it is.

    >>> p = ranges_to_params({"k": (0.1, 10), "m": (0.5, 2.0, 0.1), "n": [2, 3]})
    >>> p["k"], p["m"].step, p["n"].options
    (Param(lo=0.1, hi=10, value=None, step=None, description=None, log=None), 0.1, (2, 3))
    """
    params = {}
    for name, spec in ranges.items():
        if isinstance(spec, (Param, Choice)):
            params[name] = spec
        elif isinstance(spec, tuple) and len(spec) in (2, 3):
            lo, hi = _finite(f"{name} lo", spec[0]), _finite(f"{name} hi", spec[1])
            if not lo < hi:
                raise ParameterError(f"{name} must be a range (lo, hi) with lo < hi; got {spec!r}")
            step = None
            if len(spec) == 3:
                step = _finite(f"{name} step", spec[2])
                if not 0 < step <= hi - lo:
                    raise ParameterError(f"{name} step must be in (0, hi - lo] = (0, {hi - lo:g}]; got {step!r}")
            params[name] = Param(lo, hi, step=step)
        elif isinstance(spec, list):
            if not spec:
                raise ParameterError(f"{name} must be a non-empty list of choices; got []")
            params[name] = Choice(tuple(spec))
        elif isinstance(spec, Real) and not isinstance(spec, bool):
            v = _finite(name, spec)
            if not v > 0:
                raise ParameterError(f"{name}={v!r}: a single value starts a log slider over "
                                     f"[v / 10, 10 v] and must be > 0; give a range (lo, hi) instead")
            params[name] = Param(v / 10, v * 10, value=v, log=True)
        else:
            raise ParameterError(f"{name} must be (lo, hi), (lo, hi, step), a list of choices, a "
                                 f"number > 0 (a log slider around it), a Param or a Choice; got {spec!r}")
    return params


class _AnyModel(ModelSource):
    what = "builder"
    type_text = "vibkit.System or a vibkit.mstmm.Chain"

    def __init__(self, builder, params):
        from ..mstmm.chain import Chain
        from ..system import System

        self.model_type = (System, Chain)
        super().__init__(builder, params)


def explore(builder, explorer: str | None = None, **ranges):
    """An explorer of your own model, with one control per argument of ``builder``.

    Parameters
    ----------
    builder : callable
        ``builder(**values)`` returns a :class:`vibkit.System` (any: builders,
        :mod:`vibkit.fem`, your matrices) or a :class:`vibkit.mstmm.Chain`.  It is called
        again with the new values whenever a control moves.  If it raises (or returns a model
        without modes) for some values, the explorer's readout shows the message and the
        figure keeps the last valid model; moving back recovers.
    explorer : {"modes", "orthogonality", "expansion", "response", "mstmm", "mstmm_response"}, optional
        Default: ``"modes"`` for a System, ``"mstmm"`` for a Chain (chosen from what
        ``builder`` returns for the initial values).
    **ranges
        One per argument of ``builder``:

        * ``(lo, hi)``: a slider, logarithmic when ``0 < lo`` and ``hi / lo >= 100`` (two
          decades or more), else linear with 100 steps;
        * ``(lo, hi, step)``: a linear slider with that step (integer lo, hi and step: an
          integer slider);
        * a list: a dropdown of these choices;
        * a number v > 0: a log slider over [v / 10, 10 v] starting at v;
        * :class:`Param` (``log=True`` / ``False`` chooses the scale, ``value`` the start)
          or :class:`Choice`.

        A slider starts at ``builder``'s default for that argument, if it has one, else at
        the midpoint of the range (geometric for a log slider).

    Returns
    -------
    Explorer
        The explorer; its ``parameters`` maps each argument to its control.

    Raises
    ------
    ParameterError, OptionError
        ``builder`` not callable, a bad range (named by its argument), ranges that do not
        match the arguments, ``builder`` failing for the initial values or returning
        neither a System nor a Chain, or an explorer that does not show that kind of model.

    Examples
    --------
    >>> import vibkit as vk
    >>> ex = explore(lambda k, m: vk.chain([m, m], [k, k, k], right="fixed"), k=(0.1, 10), m=(0.5, 2))
    >>> ex.parameters["k"].value = 4.0; ex.parameters["m"].value = 1.0
    >>> print(ex.modes.omega.round(6))    # sqrt(k/m), sqrt(3 k/m)
    [2.       3.464102]
    """
    from .expansion import expansion_explorer
    from .modes import modes_explorer
    from .mstmm import mstmm_explorer
    from .mstmm_response import mstmm_response_explorer
    from .orthogonality import orthogonality_explorer
    from .response import response_explorer

    if not callable(builder):
        raise ParameterError(f"builder must be a function returning a vibkit.System or a "
                             f"vibkit.mstmm.Chain; got {type(builder).__name__}")
    if explorer is not None:
        option("explorer", explorer, tuple(EXPLORERS))
    if not ranges:
        raise ParameterError("explore needs one range per argument of builder, e.g. "
                             "explore(builder, k=(0.1, 10)); got none")
    params = ranges_to_params(ranges)
    from ..mstmm.chain import Chain

    first = _AnyModel(builder, params).model       # checks the ranges and the first model
    shows = "chain" if isinstance(first, Chain) else "system"
    if explorer is None:
        explorer = "modes" if shows == "system" else "mstmm"
    elif EXPLORERS[explorer] != shows:
        fits = [n for n, what in EXPLORERS.items() if what == shows]
        raise ParameterError(f"explorer={explorer!r} shows a {EXPLORERS[explorer]}; builder returned a "
                             f"{type(first).__name__}: use explorer= one of {', '.join(map(repr, fits))}")
    make = {"modes": modes_explorer, "orthogonality": orthogonality_explorer,
            "expansion": expansion_explorer, "response": response_explorer,
            "mstmm": mstmm_explorer, "mstmm_response": mstmm_response_explorer}[explorer]
    return make(**{shows: builder, "params": params})

