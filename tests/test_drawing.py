"""vibkit.drawing: sketches of the builders' systems and of MSTMM chains.

References: the structure each model is built from (the builders' inputs, the chain's
element list: which artists must exist, in which order), and the mode shapes of vk.modes and
tm.modes for the deformed drawings (a drawn offset is scale * shape entry, a product and a sum
of floats: rounding only, tolerance 1e-12 in drawing units of order 1).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

import vibkit as vk
from vibkit import mstmm as tm
from vibkit.drawing import DEFORM_FRACTION, TWIST_ANGLE, centre, draw
from vibkit.errors import ModelError, NotFiniteError, ParameterError, ShapeError

TOL = 1e-12          # drawing units are O(1); offsets are scale * shape: rounding only


def _axes():
    return Figure().add_subplot()        # no pyplot: nothing to close


def _gids(ax, prefix):
    arts = list(ax.patches) + list(ax.lines)
    return sorted(a.get_gid() for a in arts if (a.get_gid() or "").startswith(prefix))


def _count(ax, word):
    """Artists whose gid is ``word <index>`` (e.g. "spring 2", not "spring 2 twist")."""
    arts = list(ax.patches) + list(ax.lines)
    return sum(1 for a in arts if (g := a.get_gid() or "").split(" ")[0] == word and len(g.split(" ")) == 2)


BUILT = {
    "chain fixed-free": lambda: vk.chain([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]),
    "chain fixed-fixed damped": lambda: vk.chain([1.0, 1.0], [1.0, 2.0, 3.0], [0.1, 0.0, 0.3], right="fixed"),
    "chain free-fixed, a zero spring": lambda: vk.chain([1.0, 1.0, 1.0], [1.0, 0.0, 2.0], left="free",
                                                         right="fixed"),
    "torsional chain": lambda: vk.torsional_chain([1.0, 2.0, 1.0], [3.0, 4.0]),
    "torsional fixed, damped": lambda: vk.torsional_chain([1.0, 2.0], [3.0, 4.0], [0.5, 0.0], left="fixed"),
    "freight cars": lambda: vk.freight_cars([1.0, 1.0, 1.0, 2.0], [1.0, 1.0, 3.0]),
    "model three_dof_chain": lambda: vk.models.three_dof_chain(),
    "model compressor_turbine_generator": lambda: vk.models.compressor_turbine_generator(),
}


@pytest.mark.parametrize("name", sorted(BUILT))
def test_builder_systems_draw_their_parts(name):
    s = BUILT[name]()
    from vibkit.schematic import schematic_of

    sch = schematic_of(s)
    ax = draw(s, _axes())
    assert _count(ax, "mass") == s.n == sch.n
    assert _count(ax, "spring") == sum(k > 0 for k in sch.springs)
    assert _count(ax, "damper") == (0 if sch.dampers is None else sum(c > 0 for c in sch.dampers))
    walls = _gids(ax, "wall")
    assert walls == sorted(f"wall {side}" for side in ("left", "right") if getattr(sch, side) == "fixed")
    x = [centre(ax, f"mass {i}")[0] for i in range(s.n)]
    assert np.all(np.diff(x) > 0)                       # masses left to right, in DOF order
    # every spring lies between the parts it joins (wall at 0 and n + 1, mass i at i + 1)
    for k, (i, j) in enumerate(sch.links()):
        if sch.springs[k] > 0:
            line = next(a for a in ax.lines if a.get_gid() == f"spring {k}")
            xs = line.get_xdata()
            lo = 0.0 if i is None else x[i]
            hi = s.n + 1.0 if j is None else x[j]
            assert lo <= np.nanmin(xs) < np.nanmax(xs) <= hi


@pytest.mark.parametrize("name", ["chain fixed-free", "chain fixed-fixed damped", "freight cars"])
def test_deformed_chain_moves_mass_i_by_scaled_shape(name):
    s = BUILT[name]()
    m = vk.modes(s)
    for r in range(s.n):
        ax = draw(s, _axes(), displacement=m.shapes[:, r], scale=0.25)
        for i in range(s.n):
            c = centre(ax, f"mass {i}")
            assert abs(c[0] - (i + 1) - 0.25 * m.shapes[i, r]) < TOL
            assert c[1] == 0.0
    # default scale: the largest offset is DEFORM_FRACTION of the mass spacing
    u = m.shapes[:, -1]
    ax = draw(s, _axes(), displacement=u)
    off = np.array([centre(ax, f"mass {i}")[0] - (i + 1) for i in range(s.n)])
    assert abs(np.max(np.abs(off)) - DEFORM_FRACTION) < TOL
    np.testing.assert_allclose(off, DEFORM_FRACTION * u / np.max(np.abs(u)), rtol=0, atol=TOL)


def test_deformed_torsional_chain_turns_rim_markers():
    s = BUILT["torsional chain"]()
    m = vk.modes(s)
    ax = draw(s, _axes(), displacement=m.shapes[:, 1])
    theta = m.shapes[:, 1]
    angle = TWIST_ANGLE * theta / np.max(np.abs(theta))
    R = vk.drawing._LumpedScene.DISK[1]
    for i in range(s.n):
        # a rim point seen from the side, turned by the drawn angle, is at height R sin(angle)
        assert abs(centre(ax, f"marker {i}")[1] - R * np.sin(angle[i])) < TOL
        assert centre(ax, f"mass {i}")[0] == i + 1           # disks do not translate


def _beam(L=1.0):
    return tm.Beam(EI=1.0, rhoA=1.0, L=L)


CHAINS = {
    "cantilever with tip mass": (lambda: tm.Chain([_beam(), tm.LumpedMass(m=0.5)]),
                                 {"beam 0", "mass 1", "wall left"}),
    "beam on support, spring-damper, mass on ground spring": (
        lambda: tm.Chain([_beam(), tm.Support(), _beam(), tm.Spring(k=5.0, c=0.1), tm.LumpedMass(m=0.5),
                          tm.GroundSpring(k=3.0, c=0.2)], left="pinned", right="free"),
        {"beam 0", "support 1", "beam 2", "spring 3", "damper 3", "mass 4", "ground spring 5",
         "ground damper 5", "ground 5", "pin left"}),
    "rigid body, hinge spring, sliding end": (
        lambda: tm.Chain([_beam(), tm.RigidBody(m=1.0, J=0.1, L=0.5), tm.RotationalSpring(k=2.0), _beam(),
                          tm.GroundSpring(k=0.0, c=1.0)], left="clamped", right="sliding"),
        {"beam 0", "body 1", "spring 2", "beam 3", "ground damper 4", "ground 4", "wall left",
         "sliding right"}),
    "longitudinal springs, masses and rod": (
        lambda: tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Rod(EA=1.0, rhoA=1.0, L=1.0),
                          tm.LumpedMass(m=2.0), tm.Spring(k=1.0)], right="clamped"),
        {"spring 0", "mass 1", "rod 2", "rod 2 ticks", "mass 3", "spring 4", "wall left", "wall right"}),
    "torsional shaft and disks": (
        lambda: tm.Chain([tm.Shaft(GJ=1.0, rhoJ=1.0, L=1.0), tm.Disk(J=1.0), tm.Spring(k=2.0), tm.Disk(J=0.5)]),
        {"shaft 0", "shaft 0 twist", "mass 1", "marker 1", "spring 2", "mass 3", "marker 3", "wall left"}),
    "planar portal frame": (
        lambda: tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=100.0, angle=np.pi / 2),
                          tm.RigidBody(m=1.0, J=0.1, L=1.0),
                          tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=100.0, angle=-np.pi / 2),
                          tm.Support(components=("Y",))], left="clamped", right="pinned", kind="planar"),
        {"beam 0", "body 1", "beam 2", "support 3", "wall left", "pin right"}),
}


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_mstmm_chains_draw_one_artist_per_part(name):
    make, expected = CHAINS[name]
    c = make()
    ax = draw(c, _axes())
    got = {a.get_gid() for a in list(ax.patches) + list(ax.lines)}
    assert got == expected
    # masses, bodies and disks along the chain in element order (1-D: drawn x increases)
    if not c.kind_info.planar:
        x = [centre(ax, g)[0] for j in range(len(c.elements)) for g in (f"mass {j}", f"body {j}") if g in got]
        assert np.all(np.diff(x) > 0)


def test_deformed_transverse_chain_follows_the_mode():
    c = tm.Chain([_beam(), tm.Spring(k=5.0), tm.LumpedMass(m=0.5), tm.GroundSpring(k=3.0)])
    modes = tm.modes(c, n=3)
    base = draw(c, _axes())
    for r in range(3):
        v = modes[r]
        ax = draw(c, _axes(), displacement=v, scale=0.1)
        # the mass (element 2, at point 2) moves along y by 0.1 Y_2 of the mode
        shift = centre(ax, "mass 2") - centre(base, "mass 2")
        assert abs(shift[0]) < TOL and abs(shift[1] - 0.1 * v.points[2, 0]) < TOL
        # the beam line: its ends at the points, inside it 0.1 Y(x) at the samples
        line = next(a for a in ax.lines if a.get_gid() == "beam 0").get_xydata()
        x = line[1:-1, 0]
        np.testing.assert_allclose(line[1:-1, 1], 0.1 * v.at(0, x)[0], rtol=0, atol=TOL)
        assert abs(line[-1, 1] - 0.1 * v.points[1, 0]) < TOL


def test_deformed_longitudinal_and_planar_chains_follow_the_mode():
    c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=2.0), tm.LumpedMass(m=1.0)])
    v = tm.modes(c, n=2)[1]
    base, ax = draw(c, _axes()), draw(c, _axes(), displacement=v, scale=0.3)
    for j in (1, 3):                       # masses move along x by 0.3 X at their point
        shift = centre(ax, f"mass {j}") - centre(base, f"mass {j}")
        assert abs(shift[0] - 0.3 * v.points[j, 0]) < TOL and shift[1] == 0.0
    make, _ = CHAINS["planar portal frame"]
    p = make()
    v = tm.modes(p, n=1)[0]
    base, ax = draw(p, _axes()), draw(p, _axes(), displacement=v, scale=0.2)
    body0, body = (next(a for a in axx.patches if a.get_gid() == "body 1").get_xy()[:4] for axx in (base, ax))
    # the rigid body's corners follow its end points (X, Y at points 1 and 2), up to its rotation
    mid = 0.5 * (v.points[1, :2] + v.points[2, :2])
    np.testing.assert_allclose(body.mean(axis=0) - body0.mean(axis=0), 0.2 * mid, rtol=0, atol=1e-9)


def test_loads_are_arrows_at_their_points():
    c = tm.Chain([_beam(), _beam(), tm.LumpedMass(m=1.0)], left="pinned", right="free")
    loads = [tm.PointLoad(at=1, F=-2.0), tm.PointLoad(at=3, M=1.0), tm.UniformLoad(element=0, q=-1.0)]
    ax = draw(c, _axes(), loads=loads)
    assert _count(ax, "load") == 3
    arrow = next(a for a in ax.lines if a.get_gid() == "load 0").get_xydata()
    # the shaft ends at point 1 (x = 1, on the axis), pointing down for F < 0
    assert arrow[1].tolist() == [1.0, 0.0] and arrow[0, 1] > 0
    p = CHAINS["planar portal frame"][0]()
    ax = draw(p, _axes(), loads=[tm.PointLoad(at=1, F=(3.0, 0.0))])
    arrow = next(a for a in ax.lines if a.get_gid() == "load 0").get_xydata()
    np.testing.assert_allclose(arrow[1], p.point_positions()[1], atol=1e-15)
    assert arrow[0, 0] < arrow[1, 0] and arrow[0, 1] == arrow[1, 1]      # along +x


def test_bad_input_is_refused_before_drawing():
    s = vk.chain([1.0, 1.0], [1.0, 1.0])
    c = tm.Chain([_beam(), tm.LumpedMass(m=1.0)])
    ax = _axes()
    cases = [
        (lambda: draw(vk.System([[1.0]], [[1.0]]), ax), ModelError, "schematic"),
        (lambda: draw(s.with_damping(np.eye(2) * 0.1), ax), ModelError, "schematic"),
        (lambda: draw(3.0, ax), ModelError, "model"),
        (lambda: draw(s, ax, displacement=[1.0, 2.0, 3.0]), ShapeError, "displacement"),
        (lambda: draw(s, ax, displacement=[1.0, np.nan]), NotFiniteError, "displacement"),
        (lambda: draw(s, ax, displacement=[1.0, 1.0], scale="big"), ParameterError, "scale"),
        (lambda: draw(s, ax, displacement=[1.0, 1.0], scale=np.inf), NotFiniteError, "scale"),
        (lambda: draw(s, ax, loads=[tm.PointLoad(at=0, F=1.0)]), ModelError, "loads"),
        (lambda: draw(c, ax, displacement=tm.modes(tm.Chain([_beam()]), n=1)[0]), ModelError, "displacement"),
        (lambda: draw(c, ax, displacement=[0.0, 1.0]), ModelError, "displacement"),
        (lambda: draw(c, ax, loads=[tm.PointLoad(at=5, F=1.0)]), ModelError, "at=5"),
        (lambda: draw(s, "axes"), ParameterError, "ax"),
        (lambda: draw(tm.Chain([tm.LumpedMass(m=1.0)], kind="planar"), ax), ModelError, "extent"),
    ]
    for call, error, word in cases:
        with pytest.raises(error, match=word):
            call()
    assert not ax.lines and not ax.patches and not ax.texts       # a failed call drew nothing
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    for call in (lambda: draw(s, displacement=[np.inf, 0.0]), lambda: draw(c, loads=[3.0])):
        with pytest.raises(vk.VibkitError):
            call()
    assert plt.get_fignums() == before                              # nor opened a figure


def test_own_figure_is_sized_to_the_drawing_in_the_figure_context():
    import matplotlib.pyplot as plt

    ax = draw(vk.chain([1.0] * 4, [1.0] * 4))
    w, h = ax.figure.get_size_inches()
    assert w > 2 * h                   # a chain is wide and low
    assert ax.figure.number in plt.get_fignums()   # a plain figure, shown like every vibkit plot


@settings(max_examples=12)      # each example draws two sketches (no rendering): ~0.1 s
@given(n=st.integers(1, 6), left=st.sampled_from(["fixed", "free"]), right=st.sampled_from(["fixed", "free"]),
       damped=st.booleans(), power=st.integers(-250, 250), data=st.data())
def test_any_built_chain_draws_its_parts_and_its_deformation_scale_free(n, left, right, damped, power, data):
    n_springs = n - 1 + (left == "fixed") + (right == "fixed")
    assume(n_springs > 0)                   # a single free-free mass is no chain
    values = st.lists(st.floats(0.1, 10.0), min_size=n_springs, max_size=n_springs)
    k = data.draw(values)
    c = data.draw(values) if damped else None
    masses = data.draw(st.lists(st.floats(0.1, 10.0), min_size=n, max_size=n))
    s = vk.chain(masses, k, c, left=left, right=right)
    u = np.array(data.draw(st.lists(st.floats(-1.0, 1.0), min_size=n, max_size=n)))
    if not np.any(np.abs(u) > 1e-3):
        u[0] = 1.0
    ax = draw(s, _axes(), displacement=u)
    assert (_count(ax, "mass"), _count(ax, "spring"), _count(ax, "damper")) == (n, n_springs, n_springs if damped else 0)
    assert len(_gids(ax, "wall")) == (left == "fixed") + (right == "fixed")
    off = np.array([centre(ax, f"mass {i}")[0] - (i + 1) for i in range(n)])
    np.testing.assert_allclose(off, DEFORM_FRACTION * u / np.max(np.abs(u)), rtol=0, atol=TOL)
    # the automatic scale makes the picture independent of the displacement's units: 10^power u
    ax2 = draw(s, _axes(), displacement=u * 10.0 ** power)
    off2 = np.array([centre(ax2, f"mass {i}")[0] - (i + 1) for i in range(n)])
    np.testing.assert_allclose(off2, off, rtol=0, atol=TOL)


def test_drawings_honour_the_figure_context():
    """A lecture figure is 1.3 times the notebook one, its lines and labels larger too."""
    import matplotlib.pyplot as plt

    import vibkit.plotting as vp

    s = vk.chain([1.0, 1.0], [1.0, 1.0])
    sizes, widths, fonts = [], [], []
    for name in ("notebook", "lecture"):
        with vp.context(name):
            ax = draw(s)
        sizes.append(ax.figure.get_size_inches())
        widths.append(next(a for a in ax.lines if a.get_gid() == "spring 0").get_linewidth())
        fonts.append(ax.texts[0].get_fontsize())
        plt.close(ax.figure)
    ctx = vp.CONTEXTS
    np.testing.assert_allclose(sizes[1], sizes[0] * ctx["lecture"].scale / ctx["notebook"].scale, rtol=1e-12)
    assert abs(widths[1] / widths[0] - ctx["lecture"].line / ctx["notebook"].line) < 1e-12
    assert abs(fonts[1] / fonts[0] - ctx["lecture"].font / ctx["notebook"].font) < 1e-12


# -- where labels and load arrows sit (geometry in display and drawing coordinates) -----------

def _display_boxes(ax):
    """Window extents [px] of the labels and of the drawn symbols (a line's widened by half
    its line width: matplotlib's extent of a Line2D is that of its vertices)."""
    fig = ax.figure
    r = fig.canvas.get_renderer()
    labels = [(t.get_text(), t.get_window_extent(r)) for t in ax.texts]
    symbols = []
    for a in list(ax.lines) + list(ax.patches):
        box = a.get_window_extent(r)
        symbols.append((a.get_gid(), box.padded(0.5 * a.get_linewidth() * fig.dpi / 72.0)))
    return labels, symbols


def _gap(a, b) -> float:
    """Separation of two boxes [px]: > 0 apart, <= 0 touching or overlapping."""
    return max(b.x0 - a.x1, a.x0 - b.x1, b.y0 - a.y1, a.y0 - b.y1)


LABELLED = {
    "1 mass, fixed-fixed, damped": lambda n: vk.chain([1.0], [1.0, 1.0], [0.1, 0.1], right="fixed"),
    "fixed-free": lambda n: vk.chain([1.0] * n, [1.0] * n),
    "fixed-fixed, damped": lambda n: vk.chain([1.0] * n, [1.0] * (n + 1), [0.1] * (n + 1), right="fixed"),
    "free-free cars": lambda n: vk.freight_cars([1.0] * n, [1.0] * (n - 1)),
    "torsional, damped": lambda n: vk.torsional_chain([1.0] * n, [1.0] * n, [0.1] * n, left="fixed"),
}


@pytest.mark.parametrize("context", ["notebook", "lecture", "print"])
@pytest.mark.parametrize("n", [2, 5, 10])
@pytest.mark.parametrize("name", sorted(LABELLED))
def test_labels_clear_their_symbols_and_each_other_on_screen(name, n, context):
    """Every name is at least 1 px clear of every spring, damper, block, disk and wall, and of
    every other name, in display coordinates (the defect: spring names touching the teeth of
    an 8-mass chain, whose drawing units shrink against the font)."""
    import matplotlib.pyplot as plt

    import vibkit.plotting as vp

    s = LABELLED[name](n)
    with vp.context(context):
        ax = draw(s)
    try:
        labels, symbols = _display_boxes(ax)
        assert len(labels) >= 2 * s.n - 1       # a name per mass and per spring (n - 1 or more)
        for text, box in labels:
            for gid, other in symbols:
                assert _gap(box, other) >= 1.0, (text, gid, _gap(box, other))
        for i, (t1, b1) in enumerate(labels):
            for t2, b2 in labels[i + 1:]:
                assert _gap(b1, b2) >= 1.0, (t1, t2, _gap(b1, b2))
    finally:
        plt.close(ax.figure)


def test_labels_clear_their_symbols_in_a_small_axes_of_ones_own():
    """The gap is in points, so a drawing squeezed into a small subplot keeps it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure(figsize=(3.0, 1.0), dpi=100)
    FigureCanvasAgg(fig)
    ax = draw(vk.chain([1.0] * 6, [1.0] * 7, [0.1] * 7, right="fixed"), fig.add_subplot())
    labels, symbols = _display_boxes(ax)
    for text, box in labels:
        assert min(_gap(box, other) for _, other in symbols) >= 1.0, text


def _on_boundary(point, polygon, tol) -> bool:
    """Distance from ``point`` to the polygon's edges below ``tol``."""
    p = np.asarray(polygon, float)
    q = np.roll(p, -1, axis=0)
    d = q - p
    t = np.clip(np.einsum("ij,ij->i", point - p, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
    return float(np.min(np.hypot(*(p + t[:, None] * d - point).T))) < tol


def _inside(point, polygon) -> bool:
    from matplotlib.path import Path

    return bool(Path(np.asarray(polygon, float)).contains_point(point))


LOADED = {     # chain, load, gid of the block or body it pushes
    "down on a tip mass": (lambda: tm.Chain([_beam(), tm.LumpedMass(m=1.0)]),
                           tm.PointLoad(at=2, F=-1.0), "mass 1"),
    "up on a mid mass": (lambda: tm.Chain([_beam(), tm.LumpedMass(m=1.0), _beam()], right="pinned"),
                         tm.PointLoad(at=1, F=2.0), "mass 1"),
    "on the near end of a mass": (lambda: tm.Chain([_beam(), tm.LumpedMass(m=1.0), _beam()]),
                                  tm.PointLoad(at=2, F=-1.0, M=0.5), "mass 1"),
    "on a point body": (lambda: tm.Chain([_beam(), tm.RigidBody(m=1.0, J=0.1, L=0.0), _beam()]),
                        tm.PointLoad(at=1, F=-1.0), "body 1"),
    "on a long body's end": (lambda: tm.Chain([_beam(), tm.RigidBody(m=1.0, J=0.1, L=0.5)]),
                             tm.PointLoad(at=2, F=1.0), "body 1"),
    "planar, sideways on the portal's beam": (lambda: CHAINS["planar portal frame"][0](),
                                              tm.PointLoad(at=2, F=(-3.0, 0.0)), "body 1"),
    "planar, down on the portal's beam": (lambda: CHAINS["planar portal frame"][0](),
                                          tm.PointLoad(at=1, F=(0.0, -1.0)), "body 1"),
}


@pytest.mark.parametrize("deformed", [False, True])
@pytest.mark.parametrize("name", sorted(LOADED))
def test_load_arrow_ends_on_the_face_of_the_body_it_pushes(name, deformed):
    """The tip lies on the body's outline (to rounding of the crossing: 1e-12 of drawing units
    of order 1) and the shaft outside it, undeformed and on a mode (the defect: the tip at the
    block's centre)."""
    make, load, gid = LOADED[name]
    c = make()
    ax = draw(c, _axes(), loads=[load], displacement=tm.modes(c, n=1)[0] if deformed else None)
    arrow = next(a for a in ax.lines if a.get_gid() == "load 0").get_xydata()
    body = next(a for a in ax.patches if a.get_gid() == gid).get_xy()[:-1]
    tail, tip = arrow[0], arrow[1]
    assert _on_boundary(tip, body, 1e-12), (tip, body)
    assert not _inside(tail, body) and not _inside(0.5 * (tail + tip), body)
    length = np.hypot(*(tip - tail))
    if c.kind_info.planar:                           # u = 4 % of the drawing's extent (or length)
        u = 0.04 * np.hypot(*np.ptp(c.point_positions(), axis=0))
    else:
        u = 0.04 * sum(e.length for e in c.elements if e.is_member or isinstance(e, tm.RigidBody))
    assert abs(length - 5 * u) < 1e-12               # the arrow keeps its length of 5 u
    base = draw(c, _axes(), displacement=tm.modes(c, n=1)[0] if deformed else None)
    pushed = centre(base, gid)
    v = (tip - tail) / length
    assert np.dot(pushed - tip, v) > 0               # it pushes towards the body, not away


def test_load_arrow_at_a_junction_ends_at_the_point():
    c = tm.Chain([_beam(), _beam(), tm.LumpedMass(m=1.0)], left="pinned")
    ax = draw(c, _axes(), loads=[tm.PointLoad(at=1, F=-1.0)])
    arrow = next(a for a in ax.lines if a.get_gid() == "load 0").get_xydata()
    assert arrow[1].tolist() == [1.0, 0.0]           # no body there: exactly the point


def test_axial_load_arrows_of_a_longitudinal_chain_clear_the_chain():
    """Along the axis an arrow would run through the springs: it is drawn over its point,
    clear of every spring, block and wall and of the next arrow (drawing-unit boxes)."""
    c = tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=2.0), tm.LumpedMass(m=1.0),
                  tm.Rod(EA=1.0, rhoA=1.0, L=1.0)], left="clamped")
    loads = [tm.PointLoad(at=1, F=-1.0), tm.PointLoad(at=3, F=1.0), tm.PointLoad(at=5, F=1.0)]
    ax = draw(c, _axes(), loads=loads)
    arrows = [next(a for a in ax.lines if a.get_gid() == f"load {i}").get_xydata() for i in range(3)]
    others = [np.asarray(a.get_xy() if hasattr(a, "get_xy") else a.get_xydata(), float)
              for a in list(ax.lines) + list(ax.patches) if not (a.get_gid() or "").startswith("load")]
    for i, a in enumerate(arrows):
        lo, hi = np.nanmin(a, axis=0), np.nanmax(a, axis=0)
        for o in others:
            assert np.nanmin(o[:, 1]) > hi[1] or np.nanmax(o[:, 1]) < lo[1] or \
                np.nanmin(o[:, 0]) > hi[0] or np.nanmax(o[:, 0]) < lo[0]
        for b in arrows[i + 1:]:
            assert np.nanmin(b[:, 0]) > hi[0] or np.nanmax(b[:, 0]) < lo[0]
        assert np.sign(a[1, 0] - a[0, 0]) == np.sign(loads[i].F)       # points the way F acts


@settings(max_examples=40)
@given(angle=st.floats(0.0, 2 * np.pi), body_angle=st.floats(0.0, np.pi),
       length=st.just(0.0) | st.floats(0.05, 3.0),      # a block, or a bar >= 1/40 of its half-width long
       half=st.floats(0.1, 2.0), power=st.integers(-100, 100))
def test_entry_is_the_first_crossing_of_a_body_outline(angle, body_angle, length, half, power):
    """drawing_symbols.entry on bars and blocks of any size, orientation and scale: a ray from
    far outside towards the centre meets the outline at the returned fraction (on an edge to
    rounding, 1e-12 of the body's size), outside just before it and inside just after it
    (reference: matplotlib's point-in-polygon test)."""
    from vibkit import drawing_symbols as sym

    c = 10.0 ** power
    a = np.array([0.0, 0.0])
    b = length * c * np.array([np.cos(body_angle), np.sin(body_angle)])
    body = sym.bar(a, b, half * c) if length > 0 else sym.rectangle(a, half * c, half * c)
    target = body.mean(axis=0)
    far = target - 10 * (length + 2 * half) * c * np.array([np.cos(angle), np.sin(angle)])
    t = sym.entry(far, target, body)
    assert t is not None
    hit = far + t * (target - far)
    size = (length + half) * c
    assert _on_boundary(hit, body, 1e-12 * size)
    step = 1e-6 * (target - far)
    assert not _inside(hit - step, body) and _inside(hit + step, body)
    assert sym.entry(far, far + 0.01 * (target - far), body) is None     # stops short of the body


# -- hinge springs clear of the bodies beside them; names of an MSTMM chain's elements --------

HINGED = {     # chain, index of the RotationalSpring
    "beam, hinge, rigid body at the root of the body": (
        lambda: tm.Chain([_beam(), tm.RotationalSpring(k=0.2), tm.RigidBody(m=0.1, J=1e-3, L=0.1)]), 1),
    "rigid body, hinge, beam": (
        lambda: tm.Chain([_beam(), tm.RigidBody(m=1.0, J=0.1, L=0.5), tm.RotationalSpring(k=2.0), _beam()]), 2),
    "clamp, hinge, long rigid body": (
        lambda: tm.Chain([tm.RotationalSpring(k=1.0), tm.RigidBody(m=1.0, J=0.1, L=1.0)]), 0),
    "mass, hinge, point body, short beam": (
        lambda: tm.Chain([_beam(), tm.LumpedMass(m=1.0), tm.RotationalSpring(k=1.0),
                          tm.RigidBody(m=1.0, J=0.1, L=0.0), _beam(0.05)]), 2),
    "carriage chain with a payload on a flexible joint": (
        lambda: tm.Chain([tm.Spring(k=20.0), tm.LumpedMass(m=0.5), tm.Beam(EI=0.0547, rhoA=1.0, L=1.0),
                          tm.RotationalSpring(k=0.2), tm.RigidBody(m=0.1, J=1e-3, L=0.1)]), 3),
}


@pytest.mark.parametrize("deformed", [False, True])
@pytest.mark.parametrize("name", sorted(HINGED))
def test_hinge_spring_coil_clears_the_bodies_beside_it(name, deformed):
    """Every vertex of a transverse chain's hinge-spring symbol lies outside every block and
    body polygon (matplotlib's point-in-polygon test; the defect: the coil drawn about the
    joint point, over the payload block at the root of a rigid body), undeformed and on the
    first mode; the symbol joins its two points (its first and last vertex are the drawn
    points: on a body's outline where a body begins there)."""
    make, j = HINGED[name]
    c = make()
    ax = draw(c, _axes(), displacement=tm.modes(c, n=1)[0] if deformed else None)
    hinge = next(a for a in ax.lines if a.get_gid() == f"spring {j}").get_xydata()
    hinge = hinge[np.all(np.isfinite(hinge), axis=1)]          # NaN rows split the polyline
    bodies = [a.get_xy()[:-1] for a in ax.patches if (a.get_gid() or "").split(" ")[0] in ("body", "mass")]
    assert bodies
    for poly in bodies:
        for v in hinge[1:-1]:                        # the coil and the middle of its leads
            assert not _inside(v, poly), (v, poly)
    u = 0.04 * sum(e.length for e in c.elements if e.is_member or isinstance(e, tm.RigidBody))
    if not deformed:                                 # the gap of 5 u, the coil 1 u about its middle
        assert abs(np.hypot(*(hinge[-1] - hinge[0])) - 5 * u) < 1e-12
        mid = 0.5 * (hinge[0] + hinge[-1])
        assert np.max(np.hypot(*(hinge[1:-1] - mid).T)) < u + 1e-12


def test_chain_element_names_sit_clear_above_or_below_their_symbols():
    """labels={index: name} on an MSTMM chain: each name's display box is at least 1 px clear
    of its own element's symbols and on the requested side of them; names of neighbours do
    not overlap (display coordinates, the notebook's 5 x 1.4 in axes)."""
    import matplotlib.pyplot as plt

    c = HINGED["carriage chain with a payload on a flexible joint"][0]()
    names = {0: "$K$", 1: "$m$", 2: "$EI$", 3: r"$k_\theta$", 4: ("payload", "below")}
    fig, ax = vk.plotting.subplots(size=(5.0, 1.4))
    try:
        draw(c, ax, loads=[tm.PointLoad(at=1, F=1.0)], labels=names)
        fig.canvas.draw()
        labels, symbols = _display_boxes(ax)
        assert [t for t, _ in labels] == ["$K$", "$m$", "$EI$", r"$k_\theta$", "payload"]
        own = {0: ["spring 0"], 1: ["mass 1"], 2: ["beam 2"], 3: ["spring 3"], 4: ["body 4"]}
        for (text, box), j in zip(labels, range(5)):
            for gid, other in symbols:
                if gid in own[j]:
                    assert _gap(box, other) >= 1.0, (text, gid)
                    if j == 4:
                        assert box.y1 < other.y0
                    else:
                        assert box.y0 > other.y1
        for i, (t1, b1) in enumerate(labels):
            for t2, b2 in labels[i + 1:]:
                assert _gap(b1, b2) >= 1.0, (t1, t2)
    finally:
        plt.close(fig)


@pytest.mark.parametrize("labels", [{5: "x"}, {-1: "x"}, {"0": "x"}, {True: "x"}, {0: 3.0},
                                    {0: ("x", "left")}, ["K"], "K"])
def test_bad_chain_labels_raise_before_anything_is_drawn(labels):
    from vibkit.errors import OptionError

    c = tm.Chain([tm.Spring(k=1.0), tm.LumpedMass(m=1.0), _beam(), tm.RotationalSpring(k=1.0), _beam()])
    ax = _axes()
    with pytest.raises(OptionError, match="labels"):
        draw(c, ax, labels=labels)
    assert not ax.lines and not ax.patches and not ax.texts


def test_lumped_chain_labels_must_be_a_bool():
    from vibkit.errors import OptionError

    ax = _axes()
    with pytest.raises(OptionError, match="labels must be a bool"):
        draw(vk.chain([1.0, 1.0], [1.0, 1.0]), ax, labels={0: "m"})
    assert not ax.patches
