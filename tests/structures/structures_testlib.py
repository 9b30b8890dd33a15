"""Shared builders for the structures tests (layouts, frames, sections)."""
import numpy as np

from aeroelastic_components.common.layout import BeamLayout, BeamSegment
from aeroelastic_components.structures.section import BeamSection

SEC = dict(A=0.012, I1=4.0e-5, I2=1.2e-5, I12=0.0, J=2.5e-5, shear_area_1=0.005, shear_area_2=0.004)


def straight_beam(n, length=2.0, axis=(0.0, 1.0, 0.0)):
    """n elements along ``axis`` from the origin; returns (layout, x_struct0)."""
    lay = BeamLayout(n + 1, [BeamSegment("wing", 0, n)])
    x = np.outer(np.linspace(0.0, length, n + 1), np.asarray(axis, dtype=float))
    return lay, x


def wing_winglet(n_wing, n_winglet, cant_deg, span=13.5, winglet=1.5, hinge=True):
    """Wing along +y then winglet at cant (direction (0, cos c, sin c)); fold hinge node pair if ``hinge``."""
    c = np.radians(cant_deg)
    d = np.array([0.0, np.cos(c), np.sin(c)])
    xw = np.outer(np.linspace(0, span, n_wing + 1), [0.0, 1.0, 0.0])
    xl = np.array([0.0, span, 0.0]) + np.outer(np.linspace(0, winglet, n_winglet + 1), d)
    if hinge:
        lay = BeamLayout(n_wing + n_winglet + 2,
                         [BeamSegment("wing", 0, n_wing), BeamSegment("winglet", n_wing + 1, n_wing + n_winglet + 1)],
                         hinge=(n_wing, n_wing + 1))
        x = np.vstack([xw, xl])
    else:
        lay = BeamLayout(n_wing + n_winglet + 1,
                         [BeamSegment("wing", 0, n_wing), BeamSegment("winglet", n_wing, n_wing + n_winglet)])
        x = np.vstack([xw, xl[1:]])
    return lay, x


def uniform(lay, **over):
    props = dict(SEC)
    props.update(over)
    return BeamSection.uniform(lay.n_elements, **props)


def tip_load(lay, vec6, node=None):
    f = np.zeros(lay.n_dof)
    node = lay.n_nodes - 1 if node is None else node
    f[6 * node:6 * node + 6] = vec6
    return f
