"""Frequency-mark labels of a Nyquist plot (:func:`vibkit.plotting_frf.plot_nyquist`), placed
so that a projected figure stays legible: each label sits outside the circle of its mode, the
axes widen until the labels are inside, and a label that would overlap another label or a
mark's dot is hidden (its dot stays).  Decided in display pixels after drawing; internal.
matplotlib is imported inside the functions."""

from __future__ import annotations

import numpy as np

from ._checks import finite_array
from ._plot_context import scaled
from .errors import ParameterError

__all__ = ["mark_indices", "owner", "label_marks", "dot_boxes", "kept_labels", "place_labels"]

#: Gap between a frequency mark and its label [pt, notebook context] and the smallest free
#: space kept between two labels [px].
_MARK_GAP_PT = 5.0
_LABEL_PAD_PX = 2.0


def mark_indices(w, marks, circles):
    """Sample indices to mark: the samples nearest the given frequencies, ``marks`` evenly
    spaced samples for a count, or by default omega_r and the half-power points of each circle
    (6 even samples without circles)."""
    at = ([f for c in circles for f in (c.omega, c.half_power[0], c.half_power[1])] if circles else 6) \
        if marks is None else marks
    if isinstance(at, (int, np.integer)) and not isinstance(at, bool):
        if at < 0:
            raise ParameterError(f"marks must be >= 0 when it is a count; got {at}")
        return np.unique(np.linspace(0, w.size - 1, int(at)).round().astype(int)) if at else np.array([], int)
    f = np.atleast_1d(finite_array("marks", at))
    return np.unique(np.abs(w[None, :] - f[:, None]).argmin(axis=1))


def owner(wk: float, circles) -> int | None:
    """The circle a mark at frequency wk belongs to: nearest natural frequency on a log scale."""
    if not circles:
        return None
    return int(np.argmin([abs(np.log(wk / c.omega)) if wk > 0 else np.inf for c in circles]))


def label_marks(ax, w, h, idx, circles, color, fmt="ω = {:.3g}"):
    """Dots at h[idx] and labels ``ω = ...`` placed radially outward from the centre of the
    circle each mark belongs to (from the middle of the curve without circles); a label that
    would overlap an earlier one (the natural frequencies and the larger circles first) or
    leave the axes is hidden."""
    (dots,) = ax.plot(h.real[idx], h.imag[idx], ls="none", marker="o", ms=scaled(4.0), color=color,
                      gid="nyquist-marks")
    middle = complex(0.5 * (h.real.min() + h.real.max()), 0.5 * (h.imag.min() + h.imag.max()))
    gap = scaled(_MARK_GAP_PT)
    texts, rank = [], []
    for k in idx:
        o = owner(w[k], circles)
        d = h[k] - (middle if o is None else circles[o].center)
        d = d / abs(d) if abs(d) > 0 else complex(0.7, 0.7)
        ha = "left" if d.real > 0.38 else "right" if d.real < -0.38 else "center"
        va = "bottom" if d.imag > 0.38 else "top" if d.imag < -0.38 else "center"
        texts.append(ax.annotate(fmt.format(w[k]), (h.real[k], h.imag[k]), textcoords="offset points",
                                 xytext=(gap * d.real, gap * d.imag), ha=ha, va=va, fontsize="small",
                                 annotation_clip=False))
        texts[-1].set_in_layout(False)      # the layout engine sizes the axes; labels fit inside
        at_omega = o is not None and abs(w[k] - circles[o].omega) <= 0.5 * circles[o].zeta * circles[o].omega
        rank.append((0 if at_omega else 1, -(circles[o].diameter if o is not None else 0.0)))
    return dots, texts, rank


def dot_boxes(ax):
    """Display extents of the frequency-mark dots drawn in ``ax`` (labels keep clear of them)."""
    from matplotlib.transforms import Bbox

    out = []
    for line in ax.lines:
        if line.get_gid() != "nyquist-marks":
            continue
        half = 0.5 * line.get_markersize() * ax.figure.dpi / 72.0
        for x, y in ax.transData.transform(np.column_stack([line.get_xdata(), line.get_ydata()])):
            out.append(Bbox([[x - half, y - half], [x + half, y + half]]))
    return out


def kept_labels(ax, texts, rank, renderer):
    """Indices of the labels kept in rank order (no overlap with a kept one nor with a mark's
    dot) and their extents; hidden labels are not considered."""
    kept, boxes = [], []
    dots = dot_boxes(ax)
    for i in sorted(range(len(texts)), key=lambda i: rank[i]):
        if not texts[i].get_visible():
            continue
        e = texts[i].get_window_extent(renderer).padded(_LABEL_PAD_PX)
        if not any(e.overlaps(k) for k in boxes + dots):
            kept.append(i)
            boxes.append(e)
    return kept, boxes


def place_labels(fig, groups) -> None:
    """Widen each axes' limits until its kept labels are inside (a few passes: widening
    shrinks the scale), then hide every label that overlaps a kept one or is still outside."""
    from matplotlib.transforms import Bbox

    if not any(texts for _, texts, _ in groups):
        return
    for _ in range(8):
        fig.draw_without_rendering()
        renderer = fig._get_renderer()       # any canvas, also a bare Figure()
        changed = False
        for ax, texts, rank in groups:
            _, boxes = kept_labels(ax, texts, rank, renderer)
            box = ax.get_window_extent(renderer)
            out = [e for e in boxes if not (box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1)]
            if not out:
                continue
            changed = True
            corners = ax.transData.inverted().transform(Bbox.union(out).corners())
            if ax.get_adjustable() == "datalim":
                ax.update_datalim(corners)
                ax.autoscale_view()
            else:                          # a square zoom panel stays square about its centre
                (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
                cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
                half = 1.05 * max(0.5 * (x1 - x0), np.abs(corners[:, 0] - cx).max(),
                                  np.abs(corners[:, 1] - cy).max())
                ax.set_xlim(cx - half, cx + half)
                ax.set_ylim(cy - half, cy + half)
        if not changed:                    # the layout just drawn is final: no redraw
            break
    else:
        fig.draw_without_rendering()
        renderer = fig._get_renderer()
    for ax, texts, rank in groups:
        kept, boxes = kept_labels(ax, texts, rank, renderer)
        box = ax.get_window_extent(renderer)
        for i, e in zip(kept, boxes):
            if not (box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1):
                texts[i].set_visible(False)
        for i in set(range(len(texts))) - set(kept):
            texts[i].set_visible(False)
