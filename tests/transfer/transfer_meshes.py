"""Private test meshes for the transfers: a flat tapered wing + a winglet canted about a
streamwise fold line at the tip, in the shared layouts (aeroelastic_components.common.layout).

Independent of the geometry package on purpose (the transfers are tested on their own).
"""
import numpy as np

from aeroelastic_components.common.layout import AeroLayout, AeroSurface, BeamLayout, BeamSegment


def _rot_x(points, y_fold, cant_deg):
    """Rotate points about the fold line (parallel to x through y = y_fold, z = 0) by the cant angle
    (positive = winglet tip up)."""
    g = np.radians(cant_deg)
    out = np.array(points, dtype=float)
    y, z = out[..., 1] - y_fold, out[..., 2]
    out[..., 1] = y_fold + y * np.cos(g) - z * np.sin(g)
    out[..., 2] = y * np.sin(g) + z * np.cos(g)
    return out


def make_wing_winglet(cant_deg=60.0, n_chord=3, n_span_wing=6, n_span_winglet=3,
                      n_el_wing=5, n_el_winglet=2, semi_span=13.5, root_chord=2.57, tip_chord=1.53,
                      winglet_span=1.5, winglet_tip_chord=0.72, le_sweep_deg=0.0, winglet_le_sweep_deg=0.0,
                      ea=0.4, aero_inset=0.0, cosine=False, twist_tip_deg=0.0, dihedral_deg=0.0):
    """Wing + winglet corner grids and beam line.

    aero_inset : fraction of each surface's span cut off at both ends of the aero grid (keeps the
                 aero stations strictly inside the beam segment, away from the end kinks of G)
    cosine     : cosine spanwise spacing of the aero grid (else uniform)
    twist_tip_deg : wing twist (nose up +), linear from 0 at the root, each section rotated about
                 the spanwise line through its elastic-axis point (puts points off the spline plane)
    dihedral_deg : the whole model rotated about the x axis through the root

    Returns x_aero0 (n_points, 3), x_struct0 (n_nodes, 3), AeroLayout, BeamLayout.
    """
    tan_w, tan_l = np.tan(np.radians(le_sweep_deg)), np.tan(np.radians(winglet_le_sweep_deg))

    def fractions(n):
        t = np.linspace(0.0, 1.0, n + 1)
        if cosine:
            t = 0.5 * (1 - np.cos(np.pi * t))
        return aero_inset + (1 - 2 * aero_inset) * t

    def grid(eta, span, c0, c1, x_le0, tan_le, y0):
        c = c0 + (c1 - c0) * eta / span
        x_le = x_le0 + eta * tan_le
        i = np.arange(n_chord + 1)[:, None] / n_chord
        return np.stack([x_le[None, :] + i * c[None, :], np.broadcast_to(y0 + eta, (n_chord + 1, len(eta))),
                         np.zeros((n_chord + 1, len(eta)))], axis=-1)

    eta_w = semi_span * fractions(n_span_wing)
    wing = grid(eta_w, semi_span, root_chord, tip_chord, 0.0, tan_w, 0.0)
    if twist_tip_deg:
        th = np.radians(twist_tip_deg) * eta_w / semi_span                 # nose up: LE up, TE down
        x_ea = eta_w * tan_w + ea * (root_chord + (tip_chord - root_chord) * eta_w / semi_span)
        dx = wing[..., 0] - x_ea[None, :]
        wing[..., 0] = x_ea[None, :] + dx * np.cos(th)[None, :]
        wing[..., 2] = -dx * np.sin(th)[None, :]
    x_le_tip = semi_span * tan_w
    eta_l = winglet_span * fractions(n_span_winglet)
    winglet = _rot_x(grid(eta_l, winglet_span, tip_chord, winglet_tip_chord, x_le_tip, tan_l, semi_span),
                     semi_span, cant_deg)

    yw = np.linspace(0.0, semi_span, n_el_wing + 1)
    cw = root_chord + (tip_chord - root_chord) * yw / semi_span
    beam_w = np.stack([yw * tan_w + ea * cw, yw, np.zeros_like(yw)], axis=1)
    el = np.linspace(0.0, winglet_span, n_el_winglet + 1)
    cl = tip_chord + (winglet_tip_chord - tip_chord) * el / winglet_span
    beam_l = _rot_x(np.stack([x_le_tip + el * tan_l + ea * cl, semi_span + el, np.zeros_like(el)], axis=1),
                    semi_span, cant_deg)

    aero = AeroLayout((AeroSurface("wing", n_chord, n_span_wing), AeroSurface("winglet", n_chord, n_span_winglet)))
    nw = n_el_wing + 1
    n_nodes = nw + n_el_winglet + 1
    beam = BeamLayout(n_nodes, (BeamSegment("wing", 0, nw - 1), BeamSegment("winglet", nw, n_nodes - 1)),
                      hinge=(nw - 1, nw))
    x_aero0 = np.concatenate([wing.reshape(-1, 3), winglet.reshape(-1, 3)])
    x_struct0 = np.concatenate([beam_w, beam_l])
    if dihedral_deg:
        x_aero0, x_struct0 = _rot_x(x_aero0, 0.0, dihedral_deg), _rot_x(x_struct0, 0.0, dihedral_deg)
    return x_aero0, x_struct0, aero, beam


def rigid_body_displacement(x_struct0, translation, rotation):
    """u_struct (6 n,) of a rigid motion: u = T + R x x (small rotation R, rad), r = R."""
    t = np.asarray(translation, float) + np.cross(np.asarray(rotation, float), x_struct0)
    return np.concatenate([t, np.broadcast_to(rotation, t.shape)], axis=1).ravel()
