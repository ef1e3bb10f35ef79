"""Element rules of a chain kind hold whether the kind is given or inferred.

Reference: the element protocol (vibkit/mstmm/base.py, ``check_fits``): a Beam at an angle or
a RigidBody with off-axis points exists only in a planar chain; a planar Beam needs EA; a
planar spring needs its direction.  Each rule is checked for the inferred kind (Chain without
``kind=``) and the explicit one, and the message names the element and what to pass.
"""

from __future__ import annotations

import numpy as np
import pytest

from vibkit import mstmm as tm
from vibkit.errors import ModelError

BENT = tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=100.0, angle=0.5)
OFF_AXIS = tm.RigidBody(m=1.0, J=0.1, out=(1.0, 0.2))


@pytest.mark.parametrize("kind", [None, "transverse"])
@pytest.mark.parametrize("element, match", [
    (BENT, r"element 0 \(Beam\): a Beam in a transverse chain lies along x: angle must be 0, got 0.5"),
    (OFF_AXIS, r"element 0 \(RigidBody\): a RigidBody in a transverse chain lies on the chain's axis"),
])
def test_planar_only_geometry_is_refused_in_a_transverse_chain(element, match, kind):
    with pytest.raises(ModelError, match=match):
        tm.Chain([element], kind=kind)


@pytest.mark.parametrize("element, match", [
    (tm.Beam(EI=1.0, rhoA=1.0, L=1.0), r"element 0 \(Beam\): a Beam in a planar chain needs its axial stiffness: pass EA="),
    (tm.Spring(k=1.0), r"element 0 \(Spring\): a Spring in a planar chain needs component= one of \['X', 'Y'\]"),
    (tm.GroundSpring(k=1.0), r"element 0 \(GroundSpring\): a GroundSpring in a planar chain needs component="),
])
def test_planar_chains_need_what_1d_chains_imply(element, match):
    with pytest.raises(ModelError, match=match):
        tm.Chain([element, tm.LumpedMass(m=1.0)], kind="planar")


def test_the_same_elements_are_accepted_where_they_fit():
    # Reference: kinds.py - a planar chain takes the angle and the offsets; a transverse chain
    # along x takes an EA it ignores (its transfer matrix is the bending one, exactly).
    c = tm.Chain([BENT, OFF_AXIS], kind="planar")
    np.testing.assert_allclose(c.point_positions()[-1], [np.cos(0.5) + 1.0, np.sin(0.5) + 0.2], rtol=0, atol=1e-15)
    straight = tm.Beam(EI=1.0, rhoA=1.0, L=1.0, EA=100.0)
    assert tm.Chain([straight]).kind == "transverse"
    np.testing.assert_array_equal(straight.transfer(2.0, "transverse"),
                                  tm.Beam(EI=1.0, rhoA=1.0, L=1.0).transfer(2.0, "transverse"))
