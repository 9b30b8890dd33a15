"""A restrained ``FrameGraph`` as the coupled groups' ``BeamLayout`` (the same structure, one code path).

Each beam chain gets its own run of layout nodes (a BeamSegment); a grid that several chains share is
the node of its first chain, and each later chain's copy is tied to it by a locked ``BeamJoint`` (all
six dofs slaved: the equations of the shared grid, ``beam_model``). Joint springs become BeamJoints
with their axis and stiffness, or the fold hinge (``hinge``: its axis then the components' input),
SPCs NodeConstraints, RBE2-like rigid links (all six components) BeamLinks. Not (yet) in the coupled
groups: rigid links of some components only, SUPORT (free flying), several materials; concentrated and line masses are not loads of the restrained static analysis and are left out.
"""
from dataclasses import dataclass

import numpy as np

from ..common.layout import BeamJoint, BeamLayout, BeamLink, NodeConstraint, BeamSegment
from .frame_graph import FrameModelError, parse_components
from .section import SECTION_KEYS


@dataclass(frozen=True)
class FrameLayout:
    """What the coupled groups take of a FrameGraph.

    layout : BeamLayout;  x_struct0 : (n_nodes, 3) m;  section : {PBEAM key: (n_el,)}
    orientation : (n_el, 3) CBEAM v;  material : Material
    hinge_axis (3,) or None, hinge_stiffness : the fold hinge's (``hinge`` spring) axis and spring
    node_of : {grid id: layout node} (a shared grid: its first chain's node)
    """
    layout: BeamLayout
    x_struct0: np.ndarray
    section: dict
    orientation: np.ndarray
    material: object
    hinge_axis: np.ndarray
    hinge_stiffness: float
    node_of: dict


def frame_layout(graph, splines=(), hinge=None):
    """FrameLayout of a restrained FrameGraph.

    splines : {aero surface name: chain name} (or pairs), the chain each lattice surface is splined to
              (surfaces not listed: the chain of their own name)
    hinge   : name of the JointSpring whose axis becomes the ``hinge_axis`` input (None: every spring
              keeps its axis fixed)
    """
    partial = [r.name for r in graph.rigid_links if parse_components(r.components, r.name) != tuple(range(6))]
    if partial:
        raise FrameModelError(f"rigid links {partial}: only all six components (RBE2 123456) in the coupled groups "
                              f"(use StaticTrimModel for partial ones)")
    if graph.suport:
        raise FrameModelError("SUPORT: the coupled groups solve the restrained (SPC) model; a free-flying model "
                              "is StaticTrimModel's")
    material = graph.chains[0].material
    for c in graph.chains[1:]:
        if (c.material.E, c.material.G) != (material.E, material.G):
            raise FrameModelError(f"chain {c.name!r}: material differs from chain {graph.chains[0].name!r}'s; the "
                                  f"coupled groups take one material (scale the section properties instead)")
    node_of, x, segments, joints, sections, orient = {}, [], [], [], [], []
    for c in graph.chains:
        first = len(x)
        for g in c.nodes:
            k = len(x)
            x.append(graph.x[graph.index(g, f"chain {c.name!r} nodes")])
            if int(g) in node_of:
                joints.append(BeamJoint(node_of[int(g)], k, name=f"grid {g} ({c.name})"))
            else:
                node_of[int(g)] = k
        segments.append(BeamSegment(c.name, first, len(x) - 1))
        props = c.section.as_dict() if hasattr(c.section, "as_dict") else dict(c.section)
        sections.append({k: np.broadcast_to(np.asarray(props[k], dtype=float), (c.n_elements,)) for k in SECTION_KEYS})
        orient.append(np.broadcast_to(np.asarray(c.orientation, dtype=float), (c.n_elements, 3)))
    links = []
    for r in graph.rigid_links:
        for d in ((r.dependent,) if np.ndim(r.dependent) == 0 else tuple(r.dependent)):
            for g in (r.independent, d):
                if int(g) not in node_of:
                    raise FrameModelError(f"rigid link {r.name!r}: grid {g} is in no beam chain")
            links.append(BeamLink(node_of[int(r.independent)], node_of[int(d)], f"{r.name} -> {d}"))
    missing = [g for g in graph.node_ids if g not in node_of]
    if missing:
        raise FrameModelError(f"grid(s) {missing[:10]} are in no beam chain")
    hinge_pair, hinge_axis, hinge_k = None, None, np.inf
    names = [s.name for s in graph.springs]
    if hinge is not None and hinge not in names:
        raise FrameModelError(f"hinge: {hinge!r} is not a joint spring (springs are {names})")
    for s in graph.springs:
        a, b = node_of[int(s.node_a)], node_of[int(s.node_b)]
        if s.name == hinge:
            hinge_pair, hinge_k = (a, b), float(s.stiffness)
            hinge_axis = np.asarray(s.axis, dtype=float) / np.linalg.norm(s.axis)
        else:
            joints.append(BeamJoint(a, b, tuple(s.axis), float(s.stiffness), s.name))
    spcs = {}
    for con in graph.spcs:
        node = node_of[int(con.node)]
        comps = spcs.get(node, ()) + tuple(parse_components(con.components, f"SPC on grid {con.node}"))
        spcs[node] = comps
    if not spcs:
        raise FrameModelError("spcs: the restrained model needs SPCs (a clamp)")
    spc_list = [NodeConstraint(n, "".join(str(c + 1) for c in sorted(set(cs)))) for n, cs in spcs.items()]
    pairs = tuple(splines.items()) if isinstance(splines, dict) else tuple(splines)
    layout = BeamLayout(len(x), segments, hinge=hinge_pair, joints=joints, spcs=spc_list, splines=pairs,
                        links=links)
    section = {k: np.concatenate([s[k] for s in sections]) for k in SECTION_KEYS}
    return FrameLayout(layout, np.array(x), section, np.concatenate(orient), material, hinge_axis, hinge_k, node_of)
