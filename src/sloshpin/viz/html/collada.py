"""COLLADA meshes for meshcat: one object per node of a .dae file.

meshcat merges the nodes of a .dae file and misplaces the parts when there are several (the
UR5's visual meshes have 2-3 nodes plus a camera): each node is sent as its own object.
"""

from __future__ import annotations

import uuid
import xml.etree.ElementTree as ET


def collada_parts(obj: dict) -> list[dict]:
    """A COLLADA mesh object split into one object per geometry node of its scene.

    meshcat's viewer merges the nodes of a .dae file into one geometry, and with several
    nodes (the UR5's visual meshes have two or three, each with its own materials) the parts
    come out misplaced. One node per file draws right. Each part keeps only its own
    geometries, so the split does not grow the file. Other objects: ``[obj]`` unchanged.
    """
    inner = obj.get("object", {})
    if inner.get("type") != "_meshfile_object" or inner.get("format") != "dae":
        return [obj]
    text = inner["data"]
    root = ET.fromstring(text)
    ns = root.tag[:root.tag.index("}") + 1] if root.tag.startswith("{") else ""
    scene = root.find(f"{ns}library_visual_scenes/{ns}visual_scene")
    library = root.find(f"{ns}library_geometries")
    if scene is None or library is None:
        return [obj]
    nodes = [n.get("id") for n in scene.findall(f"{ns}node")]
    geoms = [g.get("id") for g in library.findall(f"{ns}geometry")]
    meshes = [(n.get("id"), {g.get("url", "").lstrip("#")
                             for g in n.iter(f"{ns}instance_geometry")})
              for n in scene.findall(f"{ns}node")]
    meshes = [(i, used) for i, used in meshes if used]
    if len(meshes) < 2 or None in nodes or None in geoms:
        return [obj]
    # cut the text, not a re-serialised tree (ElementTree would rename the namespace): a
    # top-level element runs from its start tag to its next sibling's (or its parent's end)
    node_spans = _sibling_spans(text, "node", nodes, "</visual_scene>")
    geom_spans = _sibling_spans(text, "geometry", geoms, "</library_geometries>")
    if node_spans is None or geom_spans is None:
        return [obj]
    parts = []
    for keep, used in meshes:
        drop = [sp for i, sp in node_spans.items() if i != keep]
        drop += [sp for i, sp in geom_spans.items() if i not in used]
        pieces, at = [], 0
        for a, b in sorted(drop):
            pieces.append(text[at:a])
            at = b
        pieces.append(text[at:])
        parts.append({**obj, "object": {**inner, "uuid": str(uuid.uuid4()),
                                        "data": "".join(pieces)}})
    return parts


def _sibling_spans(text: str, tag: str, ids: list[str], closing: str):
    """{id: (start, end)} of consecutive sibling elements ``<tag id="...">`` in ``text``."""
    starts = []
    for i in ids:
        k = text.find(f'<{tag} id="{i}"')
        if k < 0:
            return None
        starts.append(k)
    if starts != sorted(starts):
        return None
    end = text.find(closing, starts[-1])
    if end < 0:
        return None
    return dict(zip(ids, zip(starts, [*starts[1:], end], strict=True), strict=True))


