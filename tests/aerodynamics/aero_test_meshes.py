"""Private mesh maker for the aerodynamics tests (flat / swept / tapered wing + canted winglet).

Corner grids in the layout.py convention: (n_chord + 1, n_span + 1, 3), i chordwise LE -> TE,
j spanwise root -> tip, surfaces concatenated.
"""
import numpy as np

from aeroelastic_components.common.layout import AeroLayout, AeroSurface


def spacing(n, kind="uniform"):
    """Fractions 0..1 of n intervals; 'cosine' clusters towards the tip (half-cosine)."""
    t = np.linspace(0.0, 1.0, n + 1)
    if kind == "cosine":
        return np.sin(0.5 * np.pi * t)
    if kind == "full_cosine":
        return 0.5 * (1.0 - np.cos(np.pi * t))
    return t


def trapezoid(root_le, span, c_root, c_tip, sweep_le_deg, n_chord, n_span, span_kind="uniform",
              dihedral_deg=0.0, twist_tip_deg=0.0):
    """Corner grid of a trapezoid starting at root_le, spanning +y rotated by the dihedral about x."""
    eta = spacing(n_span, span_kind)
    xi = np.linspace(0.0, 1.0, n_chord + 1)
    s = eta * span
    le_x = s * np.tan(np.deg2rad(sweep_le_deg))
    chord = c_root + (c_tip - c_root) * eta
    grid = np.zeros((n_chord + 1, n_span + 1, 3))
    tw = np.deg2rad(twist_tip_deg) * eta  # nose-up twist about the local leading edge
    for i, f in enumerate(xi):
        grid[i, :, 0] = le_x + f * chord * np.cos(tw)
        grid[i, :, 1] = s
        grid[i, :, 2] = -f * chord * np.sin(tw)
    d = np.deg2rad(dihedral_deg)
    y, z = grid[..., 1].copy(), grid[..., 2].copy()
    grid[..., 1] = y * np.cos(d) - z * np.sin(d)
    grid[..., 2] = y * np.sin(d) + z * np.cos(d)
    return grid + np.asarray(root_le, float)


def wing_and_winglet(span=5.0, c_root=1.0, c_tip=1.0, sweep_le_deg=0.0, n_chord=4, n_span=8,
                     winglet_span=1.0, winglet_c_tip=None, winglet_sweep_deg=0.0, cant_deg=45.0,
                     nw_span=4, dihedral_deg=0.0, span_kind="uniform", winglet=True, twist_tip_deg=0.0):
    """Layout and x_aero0 of a wing (+ optional winglet folded about the streamwise tip line).

    The winglet root chord equals the wing tip chord and shares its corner points' positions; it
    is rotated about the fold line (through the wing tip leading edge, along +x) by dihedral + cant.
    Returns (layout, x_aero0, hinge_point, hinge_axis).
    """
    wing = trapezoid((0, 0, 0), span, c_root, c_tip, sweep_le_deg, n_chord, n_span, span_kind,
                     dihedral_deg, twist_tip_deg)
    surfaces = [AeroSurface("wing", n_chord, n_span)]
    grids = [wing]
    hinge = wing[0, -1].copy()
    if winglet:
        ctw = c_tip if winglet_c_tip is None else winglet_c_tip
        local = trapezoid((0, 0, 0), winglet_span, c_tip, ctw, winglet_sweep_deg, n_chord, nw_span)
        # wing tip twist is kept: start from the tip chord's x/z profile
        local[..., 0] = wing[:, -1, 0][:, None] - hinge[0] + (local[..., 0] - local[:, :1, 0])
        local[..., 2] = wing[:, -1, 2][:, None] - hinge[2]
        phi = np.deg2rad(dihedral_deg + cant_deg)
        y, z = local[..., 1].copy(), local[..., 2].copy()
        local[..., 1] = y * np.cos(phi) - z * np.sin(phi) + hinge[1]
        local[..., 2] = y * np.sin(phi) + z * np.cos(phi) + hinge[2]
        local[..., 0] += hinge[0]
        surfaces.append(AeroSurface("winglet", n_chord, nw_span))
        grids.append(local)
    layout = AeroLayout(tuple(surfaces))
    x = np.concatenate([g.reshape(-1, 3) for g in grids])
    return layout, x, hinge, np.array([1.0, 0.0, 0.0])


def mirrored_full_span(layout, x):
    """Full-span layout: port copies (y -> -y, j reversed so normals flip only their y component)."""
    surfaces, grids = [], []
    for s in layout.surfaces:
        g = layout.grid(x, s.name)
        port = g[:, ::-1].copy()
        port[..., 1] *= -1.0
        surfaces.append(AeroSurface("port_" + s.name, s.n_chord, s.n_span))
        grids.append(port)
    for s in layout.surfaces:
        surfaces.append(s)
        grids.append(layout.grid(x, s.name))
    return AeroLayout(tuple(surfaces)), np.concatenate([g.reshape(-1, 3) for g in grids])


def elliptic_wing(aspect_ratio, n_chord, n_span, chord_line=0.25, semi_span=1.0, tip_chord_fraction=1e-3):
    """Half model of an elliptic wing: c(y) = c0 sqrt(1 - (y/s)^2), AR = b^2 / S = 4 b / (pi c0).

    The line at ``chord_line`` of the local chord (0.25: quarter-chord line, 0.5: mid-chord line) is
    straight and normal to the stream (x = chord_line * c0); corners at the half-cosine stations
    y = s sin(theta), theta uniform on [0, pi/2], so the tip boxes are small where the chord varies
    fastest; uniform chordwise. The tip chord is ``tip_chord_fraction * c0`` instead of 0 so that the
    tip boxes keep a finite area. Returns (layout, x_aero0, exact half-wing area pi s c0 / 4).
    """
    s = float(semi_span)
    c0 = 8.0 * s / (np.pi * aspect_ratio)
    y = s * np.sin(0.5 * np.pi * np.linspace(0.0, 1.0, n_span + 1))
    c = c0 * np.sqrt(np.maximum(1.0 - (y / s) ** 2, 0.0))
    c[-1] = max(c[-1], tip_chord_fraction * c0)
    x_le = chord_line * (c0 - c)
    grid = np.zeros((n_chord + 1, n_span + 1, 3))
    grid[..., 0] = x_le[None, :] + np.linspace(0.0, 1.0, n_chord + 1)[:, None] * c[None, :]
    grid[..., 1] = y[None, :]
    return AeroLayout((AeroSurface("wing", n_chord, n_span),)), grid.reshape(-1, 3), 0.25 * np.pi * s * c0
