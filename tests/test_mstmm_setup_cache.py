"""The per-chain setup cache (``Chain.setup_cache``) changes no result and keeps no chain alive.

``tm.modes`` and ``tm.count_below`` keep what depends on the chain alone (the count's
dynamic stiffness with its numbering and rest check, the shooting system designed for
``omega_top``, its mode layout, the free rigid motions' states, the phase scale).  Checks:

* a repeat call (cache filled) returns bitwise the frequencies, counts and mode shapes of a
  first call on an equal, freshly built chain (reference: the first call itself), for chains
  of several classes: a cantilever of 100 equal Beams, a mixed chain with masses and hinges,
  a free-free beam (rigid-body modes), a lumped chain, a planar frame with a Support;
* a chain whose setup fails (a rigid motion without inertia) raises the same ModelError on
  every call (a failure is not cached);
* the cache is frequency independent: after ``modes(chain, n=5)`` and ``modes(chain, n=20)``
  it holds setup objects only (no arrays of results);
* a chain with a filled cache is freed when the user drops it (no reference from a module
  level cache keeps it alive); pickles and deep copies carry the chain without the cache.
"""

from __future__ import annotations

import gc
import weakref

import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.errors import ModelError


def _cantilever():
    return tm.Chain([tm.Beam(EI=1.0, rhoA=1.0, L=0.01)] * 100)


def _mixed():
    b, m, h = tm.Beam(EI=1.0, rhoA=1.0, L=0.04), tm.LumpedMass(m=0.01, J=1e-5), tm.RotationalSpring(k=50.0)
    return tm.Chain([b, m, b, h] * 6)


def _free_free():
    return tm.Chain([tm.Beam(EI=2.0, rhoA=1.0, L=1.0)] * 3, left="free", right="free")


def _lumped():
    return tm.Chain([tm.Spring(k=4.0), tm.LumpedMass(m=1.0), tm.Spring(k=2.0), tm.LumpedMass(m=3.0)])


def _frame():
    beam = dict(EI=2.0, rhoA=1.0, L=1.0, EA=50.0)
    return tm.Chain([tm.Beam(angle=np.pi / 2, **beam), tm.Support(), tm.Beam(**beam)],
                    kind="planar", left="pinned")


CHAINS = {"100 beams": (_cantilever, 20), "mixed": (_mixed, 12), "free-free": (_free_free, 6),
          "lumped": (_lumped, None), "planar frame": (_frame, 6)}


@pytest.mark.parametrize("name", sorted(CHAINS))
def test_repeat_call_equals_first_call(name):
    build, n = CHAINS[name]
    fresh, used = build(), build()
    kw = {} if n is None else {"n": n}
    tm.modes(used, **kw)                                   # fills used's cache
    assert used.setup_cache()
    a, b = tm.modes(fresh, **kw), tm.modes(used, **kw)     # first call vs repeat call
    np.testing.assert_array_equal(a.omega, b.omega)
    assert (a.omega_top, a.count_at_top, a.verification) == (b.omega_top, b.count_at_top, b.verification)
    probe = np.concatenate([[a.omega[-1] * 0.5], a.omega[-1] * np.array([1.01, 1.5])])
    np.testing.assert_array_equal(tm.count_below(fresh, probe), tm.count_below(used, probe))
    for k in range(len(a)):
        np.testing.assert_array_equal(a[k].points, b[k].points)


def test_failed_setup_raises_every_time():
    # a lone spring between free ends: its translation has neither stiffness nor inertia
    bad = tm.Chain([tm.Spring(k=1.0)], left="free", right="free")
    for call in (lambda: tm.modes(bad), lambda: tm.count_below(bad, 1.0), lambda: tm.modes(bad)):
        with pytest.raises(ModelError, match="neither stiffness nor inertia"):
            call()
    assert "stiffness" not in bad.setup_cache()


def test_cache_holds_setup_only():
    c = _cantilever()
    tm.modes(c, n=5)
    tm.modes(c, n=20)
    cache = c.setup_cache()
    assert set(cache) <= {"stiffness", "phase_scale", "log_scale", "shooting"}
    assert len(cache["shooting"]) <= 2                       # one per omega_top
    for sysm, (layout, free) in cache["shooting"].values():
        assert type(sysm).__name__ == "ScaledShooting" and type(layout).__name__ == "ModeLayout"


def test_chain_with_cache_is_freed():
    c = _mixed()
    tm.modes(c, n=4)
    tm.count_below(c, 10.0)
    ref = weakref.ref(c)
    del c
    gc.collect()
    assert ref() is None


def test_pickle_and_deepcopy_carry_the_chain_not_its_cache():
    import copy
    import pickle

    c = _mixed()
    m = tm.modes(c, n=5)
    for twin in (pickle.loads(pickle.dumps(c)), copy.deepcopy(c)):
        assert "_setup" not in twin.__dict__
        assert (twin.elements, twin.left, twin.right, twin.kind) == (c.elements, c.left, c.right, c.kind)
        np.testing.assert_array_equal(tm.modes(twin, n=5).omega, m.omega)
