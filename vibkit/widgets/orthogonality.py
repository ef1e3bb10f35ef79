"""Orthogonality explorer: XᵀMX and XᵀKX of true modes, wrong vectors and repeated eigenvalues.

Computation: :func:`candidate_vectors` (true modes, perturbed, or an arbitrary basis of a
repeated eigenspace) and :func:`vibkit.orthogonality`; the widget maps sliders to those
arguments and updates two heat maps in place.
"""

from __future__ import annotations

from types import SimpleNamespace

import ipywidgets as widgets
import numpy as np

from .._checks import option, scalar
from ..errors import ParameterError, VibkitError
from ..modal import Modes, modes, orthogonality
from ..plotting import max_off_diagonal, normalized_matrix, plot_orthogonality, update_cell_texts
from ..system import System
from ._base import Explorer
from ._chain_source import error_html, error_text
from ._model_source import SystemSource

__all__ = ["OrthogonalityExplorer", "orthogonality_explorer", "candidate_vectors", "star_system",
           "CASES"]

CASES = ("chain", "star")
#: The normalisation of both heat maps and of the readout's errors, in HTML.
NORMALIZED_HTML = "|A<sub>ij</sub>| / √(A<sub>ii</sub> A<sub>jj</sub>)"


def star_system(m0: float = 1.0, m: float = 1.0, k0: float = 1.0, k: float = 1.0) -> System:
    """A centre mass m0 on a ground spring k0 with three equal masses m tied to it by springs k.

    ::

        ground --k0-- [m0] --k-- [m]   (three times: masses a, b, c)

    The three outer masses are interchangeable, so omega^2 = k/m is a repeated eigenvalue of
    multiplicity 2: with the centre at rest, any outer motion [0, a, b, c] with
    a + b + c = 0 satisfies K x = (k/m) M x.

    Examples
    --------
    >>> import vibkit as vk
    >>> print((vk.modes(star_system()).omega ** 2).round(4))
    [0.2087 1.     1.     4.7913]
    """
    m0, m, k0, k = (scalar(nm, v, positive=True) for nm, v in
                    (("m0", m0), ("m", m), ("k0", k0), ("k", k)))
    K = np.array([[k0 + 3 * k, -k, -k, -k], [-k, k, 0, 0], [-k, 0, k, 0], [-k, 0, 0, k]])
    return System(np.diag([m0, m, m, m]), K, dofs=["x0", "xa", "xb", "xc"])


def _case_system(case: str) -> System:
    from ..builders import chain

    option("case", case, CASES)
    return chain([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]) if case == "chain" else star_system()


def candidate_vectors(m: Modes, *, perturbation: float = 0.0, angle: float = 90.0,
                      seed: int = 0) -> np.ndarray:
    """Columns to test for orthogonality: the modes of ``m``, possibly spoiled.

    Parameters
    ----------
    m : vibkit.Modes
    perturbation : float
        Relative size epsilon of a fixed random error: X + epsilon * max|X| * R, with R drawn
        once from a normal distribution (``seed``).  0 gives the true modes.
    angle : float
        Angle [degrees] between the two basis vectors used for the first repeated
        eigenvalue: the second vector becomes cos(angle) X_a + sin(angle) X_b.  Both are still
        modes (any combination within the eigenspace is), but only 90 degrees gives an
        M-orthogonal pair.  Ignored when ``m`` has no repeated eigenvalue.
    seed : int
        Seed of R.

    Returns
    -------
    ndarray, shape (n, n)

    Examples
    --------
    >>> import vibkit as vk
    >>> m = vk.modes(star_system())
    >>> o = vk.orthogonality(m.system, candidate_vectors(m, angle=45.0))
    >>> print(round(o.mass_error, 4))
    0.7071
    """
    if not isinstance(m, Modes):
        raise ParameterError(f"m must be a vibkit Modes object; got {type(m).__name__}")
    eps = scalar("perturbation", perturbation, nonnegative=True)
    theta = np.deg2rad(scalar("angle", angle))
    X = np.array(m.shapes)
    if m.clusters:
        a, b = m.clusters[0][:2]
        X[:, b] = np.cos(theta) * X[:, a] + np.sin(theta) * X[:, b]
    if eps:
        R = np.random.default_rng(seed).standard_normal(X.shape)
        X = X + eps * np.max(np.abs(X)) * R
    return X


def eigen_residual(system: System, X: np.ndarray) -> float:
    """Largest relative residual ||K x - λ M x|| / ||K x|| of the columns, λ their Rayleigh quotient.

    0 (to rounding) when every column is a mode, whatever its scaling or orthogonality.
    """
    KX, MX = system.K @ X, system.M @ X
    lam = np.einsum("ir,ir->r", X, KX) / np.einsum("ir,ir->r", X, MX)
    res = np.linalg.norm(KX - MX * lam, axis=0)
    scale = np.maximum(np.linalg.norm(KX, axis=0), np.linalg.norm(MX * lam, axis=0))
    scale = np.where(scale > 0, scale, 1.0)
    return float(np.max(res / scale))


class OrthogonalityExplorer(Explorer):
    """XᵀMX and XᵀKX heat maps (each normalised to its own diagonal) with live error readout.

    Controls: ``case`` ("chain": 3 equal masses, distinct frequencies; "star": a repeated
    frequency), ``perturbation`` (epsilon of :func:`candidate_vectors`) and ``angle`` (the
    basis angle within the repeated eigenspace; disabled for the chain).
    Artists: ``mass_image`` and ``stiffness_image`` (``get_array()`` is the normalised
    matrix), their cell texts in ``.texts``.  State: ``modes``, ``vectors``, ``result``
    (the :class:`vibkit.Orthogonality` shown), ``mass_error`` and ``stiffness_error`` (the
    largest off-diagonal |A_ij| / sqrt(A_ii A_jj) of each map, as in the readout).

    Your system (``system=``, or a System or callable as ``case``): any :class:`vibkit.System`,
    or a callable ``system(**params)`` returning one with one control per parameter in
    ``parameters`` (see :func:`vibkit.widgets.explore`); ``case`` is then None and ``error``
    says why the last control values gave no system (the maps keep the last valid one).

    Notes
    -----
    True modes satisfy X_iᵀ M X_j = 0 and X_iᵀ K X_j = 0 for i != j.  For a repeated
    eigenvalue any combination of its modes is a mode, so the solver must choose an
    M-orthogonal basis; an arbitrary one is not orthogonal.  Maps and readout use one
    normalisation, A_ij / sqrt(A_ii A_jj) of A = XᵀMX or XᵀKX (the cosine of the angle between
    X_i and X_j in the M or K inner product); within a repeated eigenspace XᵀKX = omega² XᵀMX,
    so both show the same number there.
    """

    def __init__(self, case="star", perturbation: float = 0.0, angle: float = 90.0, *, system=None,
                 params=None):
        if not isinstance(case, str) and system is None:      # orthogonality_explorer(my_system)
            case, system = None, case
        if system is not None:
            if case not in (None, "star"):
                raise ParameterError(f"case chooses a built-in system; with system=... leave it out "
                                     f"(got case={case!r})")
            self.source = SystemSource(system, params)
        else:
            if params is not None:
                raise ParameterError("params gives slider ranges for the arguments of a system callable; "
                                     f"no system was given, so params must be None; got {params!r}")
            option("case", case, CASES)
            self.source = None
        self.error = None
        eps = scalar("perturbation", perturbation, nonnegative=True)
        ang = scalar("angle", angle)
        if eps > 0.5 or not 0.0 <= ang <= 180.0:
            raise ParameterError(f"perturbation must be in [0, 0.5] and angle in [0, 180]; got {eps}, {ang}")
        style = {"description_width": "initial"}
        self.parameters = {} if self.source is None else self.source.sliders
        self.case = None if self.source is not None else widgets.Dropdown(
            options=[("3-mass chain (distinct ω)", "chain"), ("star: repeated ω² = k/m", "star")],
            value=case, description="system", style=style)
        self.perturbation = widgets.FloatSlider(value=eps, min=0.0, max=0.5, step=0.01,
                                                description="perturbation ε", style=style)
        self.angle = widgets.FloatSlider(value=ang, min=0.0, max=180.0, step=5.0,
                                         description="basis angle [°]", style=style)
        first = list(self.parameters.values()) if self.source is not None else [self.case]
        super().__init__(first + [self.perturbation, self.angle], figsize=(8.5, 3.8))
        self.system = _case_system(case) if self.source is None else self.source.system
        self._images(self.system.n)
        self._key = None
        self._observe(self._on_case, *first)
        self._observe(self._on_change, self.perturbation, self.angle)
        self._on_case()

    def _images(self, n: int) -> None:
        self.figure.clear()
        self.frames.reset()
        ax_m, ax_k = self.figure.subplots(1, 2)
        identity = SimpleNamespace(mass=np.eye(n), stiffness=np.eye(n))  # replaced in _on_change
        self.mass_image = plot_orthogonality(identity, ax_m, which="mass", colorbar=False)
        self.stiffness_image = plot_orthogonality(identity, ax_k, which="stiffness", colorbar=True)
        self.animate(self.mass_image, self.stiffness_image, *self.mass_image.texts,
                     *self.stiffness_image.texts)
        self._n = n

    def _on_case(self, change=None):
        if self.source is None:
            self.system = _case_system(self.case.value)
            self.modes = modes(self.system)
        else:
            key = self.source.key()
            if key != self._key:
                try:
                    system = self.source.build() if self._key is not None else self.source.system
                    m = modes(system)
                except VibkitError as exc:
                    if self._key is None:
                        raise                       # a first system without modes: refused
                    self.error = error_text(exc)
                    self.readout.value = error_html("system", self.error, "system")
                    return
                self.system, self.modes, self._key = system, m, key
            self.error = None
        self.angle.disabled = not self.modes.clusters
        if self.system.n != self._n:
            self._images(self.system.n)
        self._on_change()

    def _on_change(self, change=None):
        X = candidate_vectors(self.modes, perturbation=self.perturbation.value, angle=self.angle.value)
        self.vectors = X
        self.result = o = orthogonality(self.system, X)
        for im, A in ((self.mass_image, o.mass), (self.stiffness_image, o.stiffness)):
            im.set_data(normalized_matrix(A))
            update_cell_texts(im)
        self.mass_error, self.stiffness_error = max_off_diagonal(o.mass), max_off_diagonal(o.stiffness)
        res = eigen_residual(self.system, X)
        verdict = ("orthogonal (to rounding)" if max(self.mass_error, self.stiffness_error) < 1e-10 else
                   "NOT orthogonal" + (" although every vector is still a mode"
                                       if res < 1e-10 else " (and the vectors are not modes)"))
        w2 = ", ".join(f"{v:.4f}" for v in self.modes.omega ** 2)
        self.readout.value = (
            f"ω² = [{w2}] rad²/s² &nbsp; | &nbsp; <b>{verdict}</b><br>"
            f"largest off-diagonal {NORMALIZED_HTML} (as in the maps): XᵀMX {self.mass_error:.2e}, "
            f"XᵀKX {self.stiffness_error:.2e}; mode residual ‖Kx − λMx‖/‖Kx‖ = {res:.2e}")
        self.redraw(full=False)   # sliders only change the images and their texts


def orthogonality_explorer(case="star", *, perturbation: float = 0.0, angle: float = 90.0,
                           system=None, params=None) -> OrthogonalityExplorer:
    """Explore the orthogonality of mode shapes with respect to M and K.

    Parameters
    ----------
    case : {"chain", "star"} or vibkit.System or callable
        Initial system: a 3-mass chain (distinct frequencies) or the star of
        :func:`star_system` (a repeated frequency); a System or a callable is taken as
        ``system``.
    perturbation : float
        Initial relative error added to the vectors, in [0, 0.5].
    angle : float
        Initial angle [degrees] between the basis vectors of the repeated eigenspace, in
        [0, 180]; 90 is the M-orthogonal basis that :func:`vibkit.modes` returns.
    system : vibkit.System or callable, optional
        Your system, or ``system(**params)`` returning one (rebuilt when a control moves).
    params : dict, optional
        Control ranges of a callable ``system`` (as :func:`~vibkit.widgets.modes_explorer`).

    Returns
    -------
    OrthogonalityExplorer

    Raises
    ------
    OptionError, ParameterError

    Examples
    --------
    >>> from vibkit.widgets import orthogonality_explorer
    >>> ex = orthogonality_explorer("star")
    >>> print(ex.result.error < 1e-12)
    True
    >>> ex.angle.value = 45.0
    >>> print(round(ex.result.mass_error, 4))
    0.7071
    """
    return OrthogonalityExplorer(case, perturbation, angle, system=system, params=params)
