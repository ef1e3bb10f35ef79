"""Frequency-mark labels of a Nyquist plot (:func:`vibkit.plotting_frf.plot_nyquist`), placed
so that a projected figure stays legible: each label sits outside the circle of its mode (also
when the curve's sample lies inside it), the axes widen until the labels are inside, and a
label that would meet another label, a mark's dot, a drawn circle's outline or the FRF curve
is turned about its mark or moved out, and hidden (its dot stays) where no such place is free.  Decided in display pixels after drawing; internal.
matplotlib is imported inside the functions."""

from __future__ import annotations

import numpy as np

from ._checks import finite_array
from ._plot_context import scaled
from .errors import ParameterError

__all__ = ["mark_indices", "owner", "label_marks", "dot_boxes", "curve_segments", "crosses_curve",
           "circle_rings", "crosses_ring", "kept_labels", "place_labels"]

#: Gap between a frequency mark and its label [pt, notebook context] and the smallest free
#: space kept between two labels [px].
_MARK_GAP_PT = 5.0
_LABEL_PAD_PX = 2.0
#: Offsets tried for a label that meets an obstacle, in order: (turn from the outward direction
#: [deg], multiple of the gap).
_TRIES = ((0.0, 1.0), (25.0, 1.0), (-25.0, 1.0), (0.0, 2.5), (50.0, 1.0), (-50.0, 1.0),
          (25.0, 2.5), (-25.0, 2.5))


def _aim(t, d: complex, gap: float) -> None:
    """Put label t at gap points from its anchor in the direction d, aligned so that its box
    lies on that side of the anchor."""
    t.set_position((gap * d.real, gap * d.imag))
    t.set_horizontalalignment("left" if d.real > 0.38 else "right" if d.real < -0.38 else "center")
    t.set_verticalalignment("bottom" if d.imag > 0.38 else "top" if d.imag < -0.38 else "center")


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


def label_marks(ax, w, h, idx, circles, color, fmt="ω = {:.3g} rad/s"):
    """Dots at h[idx] and labels ``ω = ... rad/s`` placed radially outward from the centre of
    the circle each mark belongs to (from the middle of the curve without circles), starting
    at the sample or, when the sample lies inside its circle (a mode that is not dominant
    leaves its circle), at the circle's edge; a label that would overlap an earlier one (the
    natural frequencies and the larger circles first) or leave the axes is hidden."""
    (dots,) = ax.plot(h.real[idx], h.imag[idx], ls="none", marker="o", ms=scaled(4.0), color=color,
                      gid="nyquist-marks")
    middle = complex(0.5 * (h.real.min() + h.real.max()), 0.5 * (h.imag.min() + h.imag.max()))
    gap = scaled(_MARK_GAP_PT)
    texts, rank = [], []
    for k in idx:
        o = owner(w[k], circles)
        d = h[k] - (middle if o is None else circles[o].center)
        d = d / abs(d) if abs(d) > 0 else complex(0.7, 0.7)
        at = h[k] if o is None else circles[o].center + d * max(abs(h[k] - circles[o].center), circles[o].radius)
        t = ax.annotate(fmt.format(w[k]), (at.real, at.imag), textcoords="offset points",
                        xytext=(0.0, 0.0), fontsize="small", annotation_clip=False)
        t.set_in_layout(False)              # the layout engine sizes the axes; labels fit inside
        t.vibkit_outward = (d, gap)         # kept_labels turns the label from here
        _aim(t, d, gap)
        texts.append(t)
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


def curve_segments(ax):
    """Display coordinates of the FRF curves drawn in ``ax`` (gid "nyquist-curve"), as an
    array of segments of shape (m, 2, 2)."""
    out = [np.zeros((0, 2, 2))]
    for line in ax.lines:
        if line.get_gid() == "nyquist-curve":
            p = ax.transData.transform(np.column_stack([line.get_xdata(), line.get_ydata()]))
            out.append(np.stack([p[:-1], p[1:]], axis=1))
    return np.concatenate(out)


def crosses_curve(e, seg) -> bool:
    """Whether a segment of seg (m, 2, 2) [px] meets the box e: their bounding boxes overlap
    and the box's corners are not all on one side of the segment's line."""
    a, b = seg[:, 0], seg[:, 1]
    near = ((np.minimum(a[:, 0], b[:, 0]) <= e.x1) & (np.maximum(a[:, 0], b[:, 0]) >= e.x0)
            & (np.minimum(a[:, 1], b[:, 1]) <= e.y1) & (np.maximum(a[:, 1], b[:, 1]) >= e.y0))
    if not near.any():
        return False
    a, b = a[near], b[near]
    side = np.stack([(b[:, 0] - a[:, 0]) * (y - a[:, 1]) - (b[:, 1] - a[:, 1]) * (x - a[:, 0])
                     for x in (e.x0, e.x1) for y in (e.y0, e.y1)])
    return bool(np.any(~(np.all(side > 0, axis=0) | np.all(side < 0, axis=0))))


def circle_rings(ax):
    """Display centre and radius of each modal circle drawn in ``ax`` (gid "nyquist-circle";
    the Nyquist axes have equal scales, so a circle stays round)."""
    out = []
    for p in ax.patches:
        if p.get_gid() != "nyquist-circle":
            continue
        (cx, cy), (ex, _) = ax.transData.transform([p.center, (p.center[0] + p.get_radius(), p.center[1])])
        out.append((cx, cy, abs(ex - cx)))
    return out


def crosses_ring(e, ring) -> bool:
    """Whether the box e meets the outline of the circle ring = (cx, cy, radius) [px]: the
    nearest point of the box is inside the circle and the farthest corner outside it."""
    cx, cy, rad = ring
    near = np.hypot(cx - np.clip(cx, e.x0, e.x1), cy - np.clip(cy, e.y0, e.y1))
    far = max(np.hypot(x - cx, y - cy) for x in (e.x0, e.x1) for y in (e.y0, e.y1))
    return bool(near <= rad <= far)


def kept_labels(ax, texts, rank, renderer):
    """Indices of the labels kept in rank order and their extents: each label takes the first
    offset of ``_TRIES`` (turned from its outward direction, or farther out) at which it meets
    no kept label, no mark's dot, no modal circle's outline and no FRF curve; a label with no
    such offset goes back to its outward place and is not kept.  Hidden labels are not
    considered."""
    kept, boxes = [], []
    dots = dot_boxes(ax)
    rings = circle_rings(ax)
    seg = curve_segments(ax)
    for i in sorted(range(len(texts)), key=lambda i: rank[i]):
        t = texts[i]
        if not t.get_visible():
            continue
        d, gap = getattr(t, "vibkit_outward", (None, None))
        for turn, far in (_TRIES if d is not None else ((0.0, 1.0),)):
            if d is not None:
                _aim(t, d * np.exp(1j * np.radians(turn)), far * gap)
            e = t.get_window_extent(renderer).padded(_LABEL_PAD_PX)
            if not (any(e.overlaps(k) for k in boxes + dots) or any(crosses_ring(e, g) for g in rings)
                    or crosses_curve(e, seg)):
                kept.append(i)
                boxes.append(e)
                break
        else:
            if d is not None:
                _aim(t, d, gap)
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
