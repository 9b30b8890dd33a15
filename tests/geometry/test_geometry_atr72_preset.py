"""ATR 72 preset vs atr72_seed.json: areas, spans, hinge location, Table 5 counts, box counts,
section presets."""
import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_near_equal

# Tolerances tighter than 1e-8 here are the round-off of closed-form geometry: at most ~40 roundings
# (sin, cos, hypot within 1 ulp; Rodrigues rotations; planform interpolation) of terms no larger than
# the coordinates (|x| <= 16 m) or than the areas summed, i.e. <= gamma_40 ~ 4.4e-15 relative; the
# values used (1e-12 to 1e-14) sit between that and any geometric defect (>= 1e-6 m). Where the two
# sides are copies of one computed value or rotations of a point on the rotation axis (exact: a zero
# arm), the comparison is exact by construction and 1e-15 is used.

from tests.tolerances import gamma
from aeroelastic_components.presets import (BOX_MESHES, ELEMENT_SIZES_M, atr72_folding_wing, load_seed,
                                            paper_sections, wingbox_parameters)

SEED = load_seed()
A = SEED["assumed"]


def box_areas(grid):
    """Areas of the quadrilateral boxes of a corner grid (nc+1, ns+1, 3): |d1 x d2| / 2 with
    the diagonals d1 = P[i+1,j+1] - P[i,j], d2 = P[i,j+1] - P[i+1,j] (exact for planar quads)."""
    d1 = grid[1:, 1:] - grid[:-1, :-1]
    d2 = grid[:-1, 1:] - grid[1:, :-1]
    return 0.5 * np.linalg.norm(np.cross(d1, d2), axis=-1)


@pytest.mark.parametrize("boxes", ["coarse", "fine"])
@pytest.mark.parametrize("cant", [0.0, 60.0])
def test_areas_match_tables_1_2(boxes, cant):
    # json: half-wing planform area = Table 1 A = 27.675 m^2, winglet area = Table 2 A = 1.6875 m^2
    geo = atr72_folding_wing(0.025, boxes, cant_deg=cant)
    x = geo.x_aero0()
    lay = geo.aero_layout
    assert_near_equal(box_areas(lay.grid(x, "wing")).sum(), SEED["wing_beam_section_table1"]["A"], 1e-12)
    assert_near_equal(box_areas(lay.grid(x, "winglet")).sum(), SEED["winglet_beam_section_table2"]["A"], 1e-12)


@pytest.mark.parametrize("boxes", ["coarse", "fine"])
def test_box_counts_section_8_2(boxes):
    rec = {r["name"]: r for r in SEED["aero_boxes_section8_2"]}[boxes]
    lay = atr72_folding_wing(0.025, boxes).aero_layout
    assert lay.surface("wing").n_chord == rec["wing_chordwise"]
    assert lay.surface("wing").n_span == rec["wing_spanwise"]
    assert lay.surface("wing").n_boxes == rec["wing_boxes"]
    assert lay.surface("winglet").n_boxes == rec["winglet_boxes"]
    assert BOX_MESHES[boxes].winglet_chordwise == rec["wing_chordwise"]  # box edges meet at the fold


def test_spans_chords_and_hinge_location():
    geo = atr72_folding_wing(0.025, "coarse", cant_deg=0.0)
    g = geo.aero_layout.grid(geo.x_aero0(), "wing")
    b, cr, ct = A["wing_semi_span_m"], A["wing_root_chord_m"], A["wing_tip_chord_m"]
    assert_near_equal(g[:, -1, 1], np.full(g.shape[0], b), 1e-14)
    assert_near_equal(g[-1, 0, 0] - g[0, 0, 0], cr, 1e-14)
    assert_near_equal(g[-1, -1, 0] - g[0, -1, 0], ct, 1e-14)
    # zero quarter-chord sweep (json): x_qc(tip) = x_qc(root)
    assert_near_equal(g[0, -1, 0] + 0.25 * ct, g[0, 0, 0] + 0.25 * cr, 1e-14)
    # fold line: streamwise through the tip chord, at y = b; hinge on the 0.4-chord point:
    # x = x_le(tip) + 0.4 c_t = 0.25 (c_r - c_t) + 0.4 c_t
    assert_near_equal(geo.hinge_point, [0.25 * (cr - ct) + A["elastic_axis_chord_fraction"] * ct, b, 0.0], 1e-14)
    assert_near_equal(geo.hinge_axis, [1.0, 0.0, 0.0], 1e-15)   # the preset's fold line: exact
    # winglet: span 1.5 m, chords 1.53 / 0.72 m, flat extension at cant 0
    gw = geo.aero_layout.grid(geo.x_aero0(), "winglet")
    assert_near_equal(gw[:, -1, 1], np.full(gw.shape[0], b + A["winglet_span_m"]), 1e-14)
    assert_near_equal(gw[-1, 0, 0] - gw[0, 0, 0], A["winglet_root_chord_m"], 1e-14)
    assert_near_equal(gw[-1, -1, 0] - gw[0, -1, 0], A["winglet_tip_chord_m"], 1e-14)
    # at 90 deg the winglet tip stands 1.5 m above the fold
    gv = geo.aero_layout.grid(geo.x_aero0(cant=90.0), "winglet")
    assert_near_equal(gv[:, -1, 2], np.full(gv.shape[0], A["winglet_span_m"]), 1e-14)


@pytest.mark.parametrize("row", SEED["beam_meshes_table5"], ids=lambda r: f"h={r['element_size_m']}")
def test_table5_node_and_element_counts(row):
    """Table 5: BeamLayout.n_elements = Table 5 elements; our fold is a coincident node pair
    where Femap's beam line had one shared grid, so n_nodes = Table 5 nodes + 1."""
    assert row["element_size_m"] in ELEMENT_SIZES_M
    geo = atr72_folding_wing(row["element_size_m"], "coarse")
    lay = geo.beam_layout
    assert lay.n_elements == row["elements"]
    assert lay.n_nodes - 1 == row["nodes"]
    assert lay.hinge == (lay.segment("wing").last_node, lay.segment("winglet").first_node)
    # element lengths within the nearest-integer rule: |L_seg / n - h| <= h / (2 n) for each segment
    x = geo.x_struct0()
    for name in ("wing", "winglet"):
        nodes = lay.segment(name).nodes
        le = np.linalg.norm(np.diff(x[nodes], axis=0), axis=1)
        n = len(le)
        # equal elements: differences of coordinates |x| <= 15 m, each off by u |x| / le relative
        assert_near_equal(le, np.full(n, le.mean()), 4 * gamma(2) * 15.0 / le.mean())
        # + 1e-15 m: the mean's own round-off (~u |x| / n, far below)
        assert abs(le.mean() - row["element_size_m"]) <= row["element_size_m"] / (2 * n) + 1e-15
    # the whole line root -> winglet tip is ~15.05 m (json note): 602 * 0.025 = 15.05
    total = sum(np.linalg.norm(np.diff(x[lay.segment(s).nodes], axis=0), axis=1).sum() for s in lay.names)
    assert abs(total - 15.05) < 0.01


def test_paper_sections_tables_1_2_per_element():
    geo = atr72_folding_wing(0.025, "coarse")
    sec = paper_sections(geo)
    lay = geo.beam_layout
    t1, t2 = SEED["wing_beam_section_table1"], SEED["winglet_beam_section_table2"]
    for name, t in (("wing", t1), ("winglet", t2)):
        sl = lay.element_slice(name)
        for key in ("A", "I1", "I2", "I12", "J"):
            np.testing.assert_array_equal(getattr(sec, key)[sl], t[key])
        # element y = chordwise orientation vector -> plane 1 = y shear area
        np.testing.assert_array_equal(sec.shear_area_1[sl], t["shear_area_y"])
        np.testing.assert_array_equal(sec.shear_area_2[sl], t["shear_area_z"])
    assert sec.A.shape == (lay.n_elements,)


def test_wingbox_parameters_chord_depth_and_root_stress():
    geo = atr72_folding_wing(0.025, "coarse")
    p = wingbox_parameters(geo)
    lay = geo.beam_layout
    b, cr, ct = A["wing_semi_span_m"], A["wing_root_chord_m"], A["wing_tip_chord_m"]
    n = lay.element_slice("wing").stop
    eta_mid = (np.arange(n) + 0.5) * b / n
    assert_near_equal(p.chord[:n], cr + (ct - cr) * eta_mid / b, 1e-13)
    assert_near_equal(p.depth, geo.beam_thickness(), 1e-15)     # the same values: exact
    assert_near_equal(p.depth[:n], 0.15 * p.chord[:n], 1e-14)
    assert 0.0 < p.front_spar < geo.wing.elastic_axis < p.rear_spar < 1.0
    assert np.all(p.skin_thickness > 0) and np.all(p.spar_thickness > 0)
    # sizing stated in the docstring: 2.5 g, MTOW 22.8 t, elliptic-load centroid 4b/(3 pi):
    # sigma_root = M / (t w h) with w = box width, h = depth, should be ~300 MPa (< 345 MPa yield)
    M = 2.5 * 22800 * 9.81 / 2 * 4 * b / (3 * np.pi)
    sigma = M / (p.skin_thickness[0] * (p.rear_spar - p.front_spar) * p.chord[0] * p.depth[0])
    assert 250e6 < sigma < 345e6
