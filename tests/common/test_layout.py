"""Layouts: offsets of surfaces and segments in the flat arrays, and their input checks."""
import numpy as np
import pytest

from aeroelastic_components.common.layout import AeroLayout, AeroSurface, BeamLayout, BeamSegment


def test_aero_layout_offsets():
    lay = AeroLayout([AeroSurface("wing", 10, 60), AeroSurface("winglet", 10, 20)])
    assert lay.n_boxes == 800 and lay.n_points == 11 * 61 + 11 * 21
    assert lay.point_slice("winglet") == slice(11 * 61, 11 * 61 + 11 * 21)
    assert lay.box_slice("winglet") == slice(600, 800)
    x = np.arange(lay.n_points * 3, dtype=float).reshape(-1, 3)
    g = lay.grid(x, "winglet")
    assert g.shape == (11, 21, 3)
    np.testing.assert_array_equal(g[0, 0], x[11 * 61])


def test_beam_layout_elements_skip_hinge():
    lay = BeamLayout(7, [BeamSegment("wing", 0, 3), BeamSegment("winglet", 4, 6)], hinge=(3, 4))
    np.testing.assert_array_equal(lay.elements, [[0, 1], [1, 2], [2, 3], [4, 5], [5, 6]])
    assert lay.element_slice("winglet") == slice(3, 5)


@pytest.mark.parametrize("bad", [0, -1, 2.5])
def test_aero_surface_rejects_bad_counts(bad):
    with pytest.raises(ValueError, match="n_chord"):
        AeroSurface("wing", bad, 4)


def test_beam_layout_rejects_bad_topology():
    with pytest.raises(ValueError, match="n_nodes"):
        BeamLayout(3, [BeamSegment("wing", 0, 5)])
    with pytest.raises(ValueError, match="at least one element"):
        BeamLayout(3, [BeamSegment("wing", 1, 1)])
