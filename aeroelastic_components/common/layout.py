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
    Beam segments (chains) are runs of consecutive node indices joined by beam
    elements (``BeamLayout.elements`` lists the node pairs). Segments branch at
    joints: pairs of coincident nodes that are not a beam element, the second node
    tied to the first rigidly (locked) or in all dofs but the rotation about an
    axis, which has a spring. The fold hinge is one such joint (its axis an input of
    the components); further joints (``BeamJoint``) have their axis and spring here. Rigid links
    (``BeamLink``, RBE2-like in all six dofs) tie a node to another's rigid motion across an arm.
    Supports are SPC-like dof components per node (``NodeConstraint``; default: the
    clamp, all six dofs of one node). Today's wing + winglet is the instance
    "wing segment, winglet segment, the fold hinge, a clamp at node 0".
"""
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class AeroSurface:
    """One lifting surface as a Nastran CAERO1 grid of boxes.

    name    : surface name; the transfer splines it to the beam segment of the same name, or to the
              one ``BeamLayout.splines`` maps it to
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

    @property
    def n_elements(self):
        return self.last_node - self.first_node


@dataclass(frozen=True)
class BeamJoint:
    """A joint between coincident nodes a, b: b follows a rigidly, or except the rotation alpha about
    ``axis`` (theta_b = theta_a + alpha h, h = axis normalised) held by a spring ``stiffness`` (N m/rad).

    stiffness = inf: locked (b rigidly tied to a: a branch of one segment off another). The fold hinge
    is not a BeamJoint: its axis is a component input (``BeamLayout.hinge``).
    """
    node_a: int
    node_b: int
    axis: tuple = None
    stiffness: float = np.inf
    name: str = "joint"

    def __post_init__(self):
        k = float(self.stiffness)
        if not k > 0:
            raise ValueError(f"BeamJoint {self.name!r}: stiffness must be > 0 N*m/rad (inf = locked), got "
                             f"{self.stiffness!r}")
        object.__setattr__(self, "stiffness", k)
        if np.isfinite(k):
            h = np.asarray(self.axis if self.axis is not None else (), dtype=float)
            if h.shape != (3,) or not np.all(np.isfinite(h)) or not np.linalg.norm(h) > 1e-12:
                raise ValueError(f"BeamJoint {self.name!r}: a spring joint needs a finite non-zero axis (3,), "
                                 f"got {self.axis!r}")
            object.__setattr__(self, "axis", tuple(float(v) for v in h / np.linalg.norm(h)))
        else:
            object.__setattr__(self, "axis", None)

    @property
    def locked(self):
        return not np.isfinite(self.stiffness)


@dataclass(frozen=True)
class BeamLink:
    """RBE2-like rigid link, all six components: ``dependent`` follows the rigid motion of ``independent``,
    u_d = u_i + theta_i x (x_d - x_i), theta_d = theta_i, the arm from the nodes' coordinates (an
    all-moving tail or a pylon hung off a fuselage node)."""
    independent: int
    dependent: int
    name: str = "rigid link"


@dataclass(frozen=True)
class NodeConstraint:
    """SPC-like: the dof ``components`` of ``node`` held at zero (Nastran's numbering "123456":
    1-3 translations x, y, z, 4-6 rotations)."""
    node: int
    components: str = "123456"

    def __post_init__(self):
        text = str(self.components)
        if not text or any(c not in "123456" for c in text) or len(set(text)) != len(text):
            raise ValueError(f"NodeConstraint on node {self.node}: components must be distinct digits 1-6 "
                             f"(1-3 translations x, y, z; 4-6 rotations), got {self.components!r}")
        object.__setattr__(self, "components", "".join(sorted(text)))

    @property
    def dofs(self):
        """Global dof indices (node-major, 6 per node)."""
        return np.array([6 * self.node + int(c) - 1 for c in self.components], dtype=np.int64)


@dataclass(frozen=True)
class BeamLayout:
    """Topology of the beam structure: segments, joints, supports and the aero-surface -> segment map.

    n_nodes  : number of nodes
    segments : BeamSegment per chain (a wing, a winglet, a fuselage stick, ...); consecutive nodes
               of a segment are joined by beam elements; a segment may end on another's first node
               (a continuous line) and branches at joints
    hinge    : (node_a, node_b) of the fold hinge, coincident nodes (its axis and spring are the
               components' ``hinge_axis`` input and ``hinge_stiffness`` option); None without a fold
    clamp    : the node whose six dofs are fixed (default 0) when ``spcs`` is empty; with ``spcs``
               the node of the first constraint (the root of ``root_reaction`` / ``root_bending_moment``)
    joints   : further BeamJoint (locked branches, springs with their own axis)
    links    : BeamLink (rigid links with an arm: the dependent node need not coincide)
    spcs     : NodeConstraint per supported node (empty: the clamp)
    splines  : ((aero surface, segment), ...): surfaces splined to another segment than the one of
               their own name (several lattice sections of a kinked surface onto one chain)
    """
    n_nodes: int
    segments: tuple
    hinge: tuple = None
    clamp: int = None
    joints: tuple = ()
    spcs: tuple = ()
    splines: tuple = ()
    links: tuple = ()
    elements: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        for key in ("segments", "joints", "spcs", "links"):
            object.__setattr__(self, key, tuple(getattr(self, key)))
        object.__setattr__(self, "splines", tuple((str(a), str(b)) for a, b in self.splines))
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
        names = self.names
        if len(set(names)) != len(names):
            raise ValueError(f"BeamLayout: segment names must be unique, got {names}")
        if not self.spcs:
            clamp = 0 if self.clamp is None else self.clamp
            if int(clamp) != clamp or not 0 <= clamp < self.n_nodes:
                raise ValueError(f"BeamLayout: clamp must be a node in [0, {self.n_nodes - 1}], got {self.clamp}")
            object.__setattr__(self, "spcs", (NodeConstraint(int(clamp), "123456"),))
        for con in self.spcs:
            if not isinstance(con, NodeConstraint):
                raise ValueError(f"BeamLayout: spcs must be NodeConstraint objects, got {type(con).__name__}")
            self._check_node(con.node, f"spcs: NodeConstraint node")
        if self.clamp is None:
            object.__setattr__(self, "clamp", self.spcs[0].node)
        elif self.clamp not in [c.node for c in self.spcs]:
            raise ValueError(f"BeamLayout: clamp {self.clamp} is not a node of spcs {[c.node for c in self.spcs]}")
        spc = np.concatenate([c.dofs for c in self.spcs])
        if np.unique(spc).size != spc.size:
            d = int(spc[np.flatnonzero(np.bincount(spc) > 1)[0]]) if spc.size else 0
            raise ValueError(f"BeamLayout: spcs hold node {d // 6} component {d % 6 + 1} twice")
        if self.hinge is not None:
            a, b = self.hinge
            if not (0 <= a < self.n_nodes and 0 <= b < self.n_nodes and a != b):
                raise ValueError(f"BeamLayout: hinge must name two distinct nodes, got {self.hinge}")
        dependent = {}
        for a, b, what in self.joint_pairs():
            self._check_node(a, f"{what} node_a")
            self._check_node(b, f"{what} node_b")
            if a == b:
                raise ValueError(f"BeamLayout: {what} joins node {a} to itself")
            if b in dependent:
                raise ValueError(f"BeamLayout: node {b} is node_b of both {dependent[b]} and {what} (a node follows "
                                 f"one joint)")
            dependent[b] = what
        for a, b, what in self.joint_pairs():
            if a in dependent:
                raise ValueError(f"BeamLayout: node {a} is node_a of {what} and node_b of {dependent[a]}: joints "
                                 f"in series are not supported (tie both to the same node_a)")
        for con in self.spcs:
            if con.node in dependent:
                raise ValueError(f"BeamLayout: node {con.node} has an SPC but follows {dependent[con.node]} "
                                 f"(constrain its node_a instead)")
        for surface, segment in self.splines:
            if segment not in names:
                raise ValueError(f"BeamLayout.splines: surface {surface!r} is mapped to segment {segment!r}, which "
                                 f"is not a segment (segments are {names})")

    def _check_node(self, node, what):
        if int(node) != node or not 0 <= node < self.n_nodes:
            raise ValueError(f"BeamLayout: {what} {node!r} is not a node (nodes are 0..{self.n_nodes - 1})")

    def joint_pairs(self):
        """(node_a, node_b, description) of the fold hinge (first, if any), every BeamJoint, then every
        BeamLink (independent, dependent)."""
        out = [] if self.hinge is None else [(int(self.hinge[0]), int(self.hinge[1]), "the fold hinge")]
        for j in self.joints:
            if not isinstance(j, BeamJoint):
                raise ValueError(f"BeamLayout: joints must be BeamJoint objects, got {type(j).__name__}")
            out.append((int(j.node_a), int(j.node_b), f"joint {j.name!r}"))
        for link in self.links:
            if not isinstance(link, BeamLink):
                raise ValueError(f"BeamLayout: links must be BeamLink objects, got {type(link).__name__}")
            out.append((int(link.independent), int(link.dependent), f"rigid link {link.name!r}"))
        return out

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

    @property
    def spc_dofs(self):
        """Sorted global dof indices held by the spcs."""
        return np.sort(np.concatenate([c.dofs for c in self.spcs]))

    @property
    def is_line(self):
        """True for the original topology: one clamp (all six dofs of one node) and at most the fold hinge."""
        return not self.joints and not self.links and len(self.spcs) == 1 and self.spcs[0].components == "123456"

    def segment(self, name):
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(f"BeamLayout has no segment {name!r}; segments are {self.names}")

    def spline_segment(self, surface):
        """The segment aero surface ``surface`` is splined to (``splines``, else the one of its own name)."""
        return self.segment(dict(self.splines).get(surface, surface))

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
