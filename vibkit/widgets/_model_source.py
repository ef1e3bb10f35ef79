"""The model an explorer shows: fixed, or rebuilt by the user's function from sliders (internal).

:class:`ModelSource` turns an explorer's model argument into controls:

* a model object (a :class:`vibkit.System`, a :class:`vibkit.mstmm.Chain`) is shown as it
  is (no model sliders);
* a callable ``builder(**params)`` returning one gets one control per parameter, from
  ``params = {"k": (0.1, 10.0), ...}`` (or ``(lo, hi, initial)``, a :class:`Param` or a
  :class:`Choice`), and is called again with the control values whenever one moves.

A :class:`Param` is a slider: linear, or logarithmic (:class:`ipywidgets.FloatLogSlider`)
when ``log=True``, or, with ``log=None``, when ``0 < lo`` and ``hi / lo >= LOG_DECADES``
decades apart with no step given; integer lo, hi *and* step give an :class:`ipywidgets.IntSlider`
(whole numbers only; without a step every slider is a float slider).
A :class:`Choice` is a dropdown menu.  Every slider has ``continuous_update=True``, as the
other explorer sliders (a drag shows the models on its way; each callback costs one
rebuild and one incremental frame, :mod:`._frames`).
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from numbers import Integral, Real

import ipywidgets as widgets
import numpy as np

from ..errors import ParameterError

__all__ = ["Param", "Choice", "ModelSource", "LOG_DECADES", "call_text"]

#: A slider with ``log=None`` is logarithmic when 0 < lo and hi / lo >= 10**LOG_DECADES.
LOG_DECADES = 2


@dataclass(frozen=True)
class Param:
    """Slider of one parameter of a model function: range ``[lo, hi]``, initial ``value``
    (default: the function's default if in the range, else the midpoint, geometric for a
    log slider),
    ``step`` (default (hi - lo) / 100; a log slider moves in steps of 1/100 of its decades),
    ``description`` (default: the parameter's name) and ``log`` (True, False, or None: decided
    from the range, see the module docstring)."""

    lo: float
    hi: float
    value: float | None = None
    step: float | None = None
    description: str | None = None
    log: bool | None = None


@dataclass(frozen=True)
class Choice:
    """Dropdown of one parameter of a model function: ``options`` (a non-empty sequence),
    initial ``value`` (default: the function's default if among them, else the first)."""

    options: tuple
    value: object = None
    description: str | None = None


def _number(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, Real) or not np.isfinite(value):
        raise ParameterError(f"{name} must be a finite real number; got {value!r}")
    return float(value)


def call_text(name: str, values: dict) -> str:
    """``name(a=1, b=2)``: a call of the model function with these values, for messages."""
    def fmt(v):
        return f"{v:g}" if isinstance(v, Real) and not isinstance(v, bool) else repr(v)

    return f"{name}(" + ", ".join(f"{k}={fmt(v)}" for k, v in values.items()) + ")"


def _default(sig, name):
    if sig is None or name not in sig.parameters:
        return inspect.Parameter.empty
    return sig.parameters[name].default


def _slider(name: str, label: str, p: Param, default):
    lo, hi = _number(f"{label} lo", p.lo), _number(f"{label} hi", p.hi)
    if not lo < hi:
        raise ParameterError(f"{label} must have lo < hi; got lo={lo:g}, hi={hi:g}")
    if p.log not in (None, True, False):
        raise ParameterError(f"{label} log must be True, False or None (decided by the range); got {p.log!r}")
    log = p.log if p.log is not None else (p.step is None and lo > 0 and hi / lo >= 10.0 ** LOG_DECADES)
    if log and lo <= 0:
        raise ParameterError(f"{label} is logarithmic (log=True) and needs lo > 0; got lo={lo:g}")
    if log and p.step is not None:
        raise ParameterError(f"{label} step is for a linear slider; a log slider moves in 1/100 of "
                             f"its decades (give log=False for a step of {p.step!r})")
    value = p.value
    if value is None and isinstance(default, Real) and not isinstance(default, bool) \
            and np.isfinite(default) and lo <= default <= hi:
        value = default               # the function's default, when the range holds it
    if value is None or value is inspect.Parameter.empty:
        value = float(np.sqrt(lo * hi)) if log else 0.5 * (lo + hi)
    value = _number(f"{label} initial", value)
    if not lo <= value <= hi:
        raise ParameterError(f"{name} must be in [{lo:g}, {hi:g}]; got {value:g}")
    style = {"description_width": "initial"}
    desc = p.description or name
    if log:
        return widgets.FloatLogSlider(value=value, base=10, min=np.log10(lo), max=np.log10(hi),
                                      step=(np.log10(hi) - np.log10(lo)) / 100, description=desc,
                                      readout_format=".3g", continuous_update=True, style=style)
    step = (hi - lo) / 100 if p.step is None else _number(f"{label} step", p.step)
    if not 0 < step <= hi - lo:
        raise ParameterError(f"{label} step must be in (0, hi - lo]; got {step:g}")
    integral = all(isinstance(v, Integral) and not isinstance(v, bool) for v in (p.lo, p.hi, p.step))
    if integral:                   # integer lo, hi and step: whole numbers only
        value = int(lo + step * round((value - lo) / step))
        return widgets.IntSlider(value=min(value, int(hi)), min=int(lo), max=int(hi), step=int(step),
                                 description=desc, continuous_update=True, style=style)
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=desc,
                               readout_format=".3g", continuous_update=True, style=style)


def _dropdown(name: str, label: str, c: Choice, default):
    options = list(c.options) if isinstance(c.options, (tuple, list)) else None
    if not options:
        raise ParameterError(f"{label} must have a non-empty list of options; got {c.options!r}")
    value = c.value
    if value is None:
        value = default if any(default is o or default == o for o in options) else options[0]
    if not any(value is o or value == o for o in options):
        raise ParameterError(f"{name} must be one of {options!r}; got {value!r}")
    return widgets.Dropdown(options=[(str(o), o) for o in options], value=value,
                            description=c.description or name, style={"description_width": "initial"})


class ModelSource:
    """The model of an explorer: fixed, or rebuilt by ``builder(**values)`` from its controls.

    Subclasses set ``model_type`` (the class a model must be), ``what`` (the argument's
    name, "system" or "chain") and ``type_text`` (how messages name the class).

    Attributes
    ----------
    sliders : dict
        Parameter name -> control (:class:`ipywidgets.FloatSlider`, ``FloatLogSlider``,
        ``IntSlider`` or ``Dropdown``); empty for a fixed model.
    model : the model built at construction (``build()`` makes the current one).
    """

    model_type = object
    what = "model"
    type_text = "model"

    def __init__(self, model, params=None):
        self._call = None
        self.sliders = {}
        if isinstance(model, self.model_type):
            if params is not None:
                raise ParameterError(f"params gives slider ranges for the arguments of a {self.what} "
                                     f"callable; {self.what} is a fixed {type(model).__name__}, so params "
                                     f"must be None; got {params!r}")
            self.model = model
        elif callable(model):
            self._call = model
            self.sliders = self._controls(model, params)
            self.model = self._build(self.values())
        else:
            raise ParameterError(f"{self.what} must be a {self.type_text}, or a callable "
                                 f"{self.what}(**params) returning one with params giving the slider "
                                 f"ranges; got {type(model).__name__}")

    @property
    def fixed(self) -> bool:
        """True for a fixed model (no model sliders)."""
        return self._call is None

    def _controls(self, call, params) -> dict:
        if not isinstance(params, dict) or not params:
            raise ParameterError("params must be a non-empty dict name -> (lo, hi) giving the slider "
                                 f"range of each argument of the {self.what} callable; got {params!r}")
        try:
            sig = inspect.signature(call)
        except (TypeError, ValueError):          # a builtin without a signature: call and see
            sig = None
        controls = {}
        for name, spec in params.items():
            if not isinstance(name, str) or not name.isidentifier():
                raise ParameterError(f"params keys must be argument names of the {self.what} callable; "
                                     f"got {name!r}")
            label = f"params[{name!r}]"
            if isinstance(spec, Choice):
                controls[name] = _dropdown(name, label, spec, _default(sig, name))
                continue
            if isinstance(spec, Param):
                p = spec
            elif isinstance(spec, (tuple, list)) and len(spec) in (2, 3):
                p = Param(*spec)
            else:
                raise ParameterError(f"{label} must be (lo, hi), (lo, hi, initial), a Param or a Choice; "
                                     f"got {spec!r}")
            controls[name] = _slider(name, label, p, _default(sig, name))
        if sig is not None:
            try:
                sig.bind(**{name: c.value for name, c in controls.items()})
            except TypeError as exc:
                raise ParameterError(f"params must name exactly the arguments the {self.what} callable "
                                     f"needs; {self.what}{sig} refuses {sorted(controls)}: {exc}") from None
        return controls

    def values(self) -> dict:
        """Current control values, by parameter name (floats from float sliders)."""
        return {name: float(c.value) if isinstance(c, (widgets.FloatSlider, widgets.FloatLogSlider))
                else c.value for name, c in self.sliders.items()}

    def key(self) -> tuple:
        """What decides the model: the control values (empty for a fixed model)."""
        return tuple(c.value for c in self.sliders.values())

    def _build(self, values):
        try:
            model = self._call(**values)
        except Exception as exc:      # the user's callable: report it by name, chained
            raise ParameterError(f"{call_text(self.what, values)} raised {type(exc).__name__}: {exc}") from exc
        if not isinstance(model, self.model_type):
            raise ParameterError(f"{call_text(self.what, values)} must return a {self.type_text}; got "
                                 f"{type(model).__name__}")
        return model

    def build(self):
        """The model for the current control values (the fixed model itself if fixed)."""
        if self.fixed:
            return self.model
        return self._build(self.values())


class SystemSource(ModelSource):
    """A classic :class:`vibkit.System`, fixed or rebuilt by ``system(**params)``."""

    what = "system"
    type_text = "vibkit.System"

    def __init__(self, system, params=None):
        from ..system import System

        self.model_type = System
        super().__init__(system, params)

    @property
    def system(self):
        """The system built at construction."""
        return self.model
