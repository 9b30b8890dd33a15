"""Data layouts shared by the disciplines: aerodynamic box grids and the beam line.

Every discipline reads and writes its arrays in these layouts, so the geometry,
the vortex lattice, the beam and the transfers can be developed and tested apart.

Aerodynamic points (``x_aero0``, ``u_aero``, ``f_aero``), shape (n_points, 3)
    The corner grids of all surfaces, concatenated in the order of
    ``AeroLayout.surfaces``. Surface s holds (n_chord + 1) x (n_span + 1) corner
    points in C order: index i runs chordwise from the leading edge (i = 0) to the
    trailing edge, index j spanwise from the surface root (wing: y = 0, winglet:
    the fold line) to its tip. Box (i, j) has corners P[i, j], P[i, j + 1],
    P[i + 1, j], P[i + 1, j + 1]; boxes are numbered in the same C order,
    surface after surface. The box normal is the normalised cross product of the
    diagonals (P[i+1, j+1] - P[i, j]) x (P[i, j+1] - P[i+1, j]): +z for a flat
    starboard wing, -y (inboard) for a winglet canted 90 deg up.

Beam nodes (``x_struct0``), shape (n_nodes, 3); states ``u_struct`` flat,
shape (6 n_nodes,), node-major [ux, uy, uz, rx, ry, rz] in global axes.
    One line from the clamped root (node 0) to the winglet tip. Beam elements
    join the node pairs listed in ``BeamLayout.elements``. A fold hinge is a pair
    of coincident nodes (the wing's last node and the winglet's first) that is not
    a beam element: the structures discipline joins them by rigid links in all
    dofs but the rotation about the hinge axis, which has a spring.
"""
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class AeroSurface:
    """One lifting surface as a Nastran CAERO1 grid of boxes.

    name    : surface name; the transfer splines it to the beam segment of the same name
    n_chord : number of chordwise boxes (>= 1)
    n_span  : number of spanwise boxes (>= 1)
    """
    name: str
    n_chord: int
    n_span: int

    def __post_init__(self):
        for key in ("n_chord", "n_span"):
            value = getattr(self, key)
            if int(value) != value or value < 1:
                raise ValueError(f"AeroSurface {self.name!r}: {key} must be an integer >= 1, got {value!r}")

    @property
    def n_points(self):
        return (self.n_chord + 1) * (self.n_span + 1)

    @property
    def n_boxes(self):
        return self.n_chord * self.n_span


@dataclass(frozen=True)
class AeroLayout:
    """The surfaces of an aerodynamic model and where each sits in the flat arrays."""
    surfaces: tuple

    def __post_init__(self):
        object.__setattr__(self, "surfaces", tuple(self.surfaces))
        if not self.surfaces:
            raise ValueError("AeroLayout: surfaces must hold at least one AeroSurface")
        names = [s.name for s in self.surfaces]
        if len(set(names)) != len(names):
            raise ValueError(f"AeroLayout: surface names must be unique, got {names}")

    @property
    def names(self):
        return tuple(s.name for s in self.surfaces)

    @property
    def n_points(self):
        return sum(s.n_points for s in self.surfaces)

    @property
    def n_boxes(self):
        return sum(s.n_boxes for s in self.surfaces)

    def surface(self, name):
        for s in self.surfaces:
            if s.name == name:
                return s
        raise KeyError(f"AeroLayout has no surface {name!r}; surfaces are {self.names}")

    def point_slice(self, name):
        """Slice of the rows of ``x_aero0`` (n_points, 3) that belong to surface ``name``."""
        return _slice_of(self.surfaces, name, lambda s: s.n_points, "AeroLayout", "surface")

    def box_slice(self, name):
        """Slice of the box-wise arrays (n_boxes, ...) that belong to surface ``name``."""
        return _slice_of(self.surfaces, name, lambda s: s.n_boxes, "AeroLayout", "surface")

    def grid(self, x, name):
        """View of the corner grid of surface ``name``: shape (n_chord + 1, n_span + 1, 3)."""
        s = self.surface(name)
        return np.asarray(x)[self.point_slice(name)].reshape(s.n_chord + 1, s.n_span + 1, -1)


@dataclass(frozen=True)
class BeamSegment:
    """A run of beam nodes first..last (inclusive) joined by consecutive elements."""
    name: str
    first_node: int
    last_node: int

    @property
    def nodes(self):
        return np.arange(self.first_node, self.last_node + 1)


@dataclass(frozen=True)
class BeamLayout:
    """Topology of the beam line.

    n_nodes  : number of nodes
    segments : BeamSegment per surface, in order root -> tip; consecutive nodes of a
               segment are joined by beam elements
    hinge    : (node_inboard, node_outboard) of the fold hinge, coincident nodes that
               end one segment and start the next; None for a wing without a fold
    clamp    : the clamped node (the wing root)
    """
    n_nodes: int
    segments: tuple
    hinge: tuple = None
    clamp: int = 0
    elements: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "segments", tuple(self.segments))
        elements = []
        for seg in self.segments:
            if seg.last_node <= seg.first_node:
                raise ValueError(f"BeamSegment {seg.name!r}: needs at least one element "
                                 f"(first_node {seg.first_node}, last_node {seg.last_node})")
            elements += [(i, i + 1) for i in range(seg.first_node, seg.last_node)]
        object.__setattr__(self, "elements", np.array(elements, dtype=int).reshape(-1, 2))
        if self.elements.size and self.elements.max() >= self.n_nodes:
            raise ValueError(f"BeamLayout: segments reach node {self.elements.max()} "
                             f"but n_nodes is {self.n_nodes}")
        if not 0 <= self.clamp < self.n_nodes:
            raise ValueError(f"BeamLayout: clamp must be a node in [0, {self.n_nodes - 1}], got {self.clamp}")
        if self.hinge is not None:
            a, b = self.hinge
            if not (0 <= a < self.n_nodes and 0 <= b < self.n_nodes and a != b):
                raise ValueError(f"BeamLayout: hinge must name two distinct nodes, got {self.hinge}")

    @property
    def n_elements(self):
        """Beam elements (the hinge joint is not counted)."""
        return len(self.elements)

    @property
    def n_dof(self):
        return 6 * self.n_nodes

    @property
    def names(self):
        return tuple(s.name for s in self.segments)

    def segment(self, name):
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(f"BeamLayout has no segment {name!r}; segments are {self.names}")

    def element_slice(self, name):
        """Slice of the element-wise arrays (n_elements, ...) that belong to segment ``name``."""
        return _slice_of(self.segments, name, lambda s: s.last_node - s.first_node, "BeamLayout", "segment")


def _slice_of(parts, name, size, owner, kind):
    """Slice of part ``name`` in arrays that concatenate ``parts`` with ``size(part)`` rows each."""
    start = 0
    for part in parts:
        if part.name == name:
            return slice(start, start + size(part))
        start += size(part)
    raise KeyError(f"{owner} has no {kind} {name!r}; {kind}s are {tuple(p.name for p in parts)}")
