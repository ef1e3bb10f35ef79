"""Interactive explorers (ipywidgets): the only part of vibkit that imports ipywidgets.

Each explorer is a thin view: a pure vibkit function computes, the widget maps its controls
to that function's arguments and updates the figure's artists in place.  Display one as the
last expression of a cell; use ``%matplotlib widget`` (ipympl) for a live canvas, any other
backend shows a PNG image widget that is refreshed after every change.

* :func:`modes_explorer`: chains, torsional chains, freight cars; frequencies, shapes, animation.
* :func:`orthogonality_explorer`: XᵀMX and XᵀKX for true, perturbed and mixed-basis vectors.
* :func:`expansion_explorer`: a vector rebuilt from its lowest k modes.
* :func:`response_explorer`: initial conditions, harmonic force, damping; modal vs direct.
* :func:`mstmm_explorer`: characteristic function (naive or robust), exact mode count,
  augmented mode shapes and their orthogonality for any MSTMM chain, planar ones included
  (``chain=``: a Chain, or a callable with slider ``params``; default a cantilever with tip
  mass and tip spring).
* :func:`mstmm_response_explorer`: such a chain released from its static deflection, by modal
  superposition of n augmented eigenvectors.
* :func:`explore`: sliders for the parameters of your own model function (a System or a
  Chain), in the explorer that fits it.

Your own model: :func:`modes_explorer` and :func:`orthogonality_explorer` take a
:class:`vibkit.System` (``system=``, or as their first argument), :func:`expansion_explorer`
and :func:`response_explorer` take one as ``system``; the MSTMM explorers take a Chain as
``chain=``.  Those that take a callable (``system=`` / ``chain=`` with ``params``) rebuild
it from one control per parameter (:class:`Param`: a slider; :class:`Choice`: a dropdown).

Every explorer exposes its controls and artists as attributes (set ``ex.mode.value = 2``
and read ``ex.shape_line.get_ydata()``), so it can be tested without a browser.

>>> from vibkit.widgets import modes_explorer
>>> ex = modes_explorer("freight", n=3)
>>> print(ex.modes.omega.round(4))
[0.     1.     1.7321]
"""

from __future__ import annotations

from ._model_source import Choice, Param
from .expansion import ExpansionExplorer, expansion_explorer
from .explore import explore
from .modes import ModesExplorer, chain_system, modes_explorer
from .orthogonality import OrthogonalityExplorer, orthogonality_explorer
from .mstmm import MstmmExplorer, mstmm_explorer
from .mstmm_response import MstmmResponseExplorer, mstmm_response_explorer
from .response import ResponseExplorer, response_explorer

__all__ = ["ModesExplorer", "modes_explorer", "chain_system", "OrthogonalityExplorer",
           "orthogonality_explorer", "ExpansionExplorer", "expansion_explorer", "ResponseExplorer",
           "response_explorer", "MstmmExplorer", "mstmm_explorer", "MstmmResponseExplorer",
           "mstmm_response_explorer", "explore", "Param", "Choice"]
