"""A self-contained HTML animation of a run: meshcat's viewer, recorded in-process.

``to_html(result, path)`` writes one HTML file that plays the run at real-time speed, looping,
with no server and no network: meshcat's JavaScript is inlined and every scene command is a
``data:`` URI, exactly as ``meshcat.Visualizer.static_html()`` would produce. meshcat 0.3.2
only makes that page through its server process (zmq + tornado), so :class:`Recorder` stands
in for the server: it keeps the same scene tree (``meshcat.servers.tree``) and writes the same
page. No server process is ever started.

The scene (world z up, SI units):

- a coupled run: the structure's URDF visuals (``light=True``: its collision geometry, far
  smaller), placed per frame from ``result.q`` through Pinocchio;
- a prescribed run: a platform under the tank, following ``result.tank_pose``;
- both: the tank's walls (transparent) and edges, and the liquid: one triangle mesh per frame
  (meshcat animates object properties, not vertices), shown in its frame only by a
  ``visible`` track.
"""

from __future__ import annotations

import base64
import math
import uuid
import xml.etree.ElementTree as ET
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import numpy as np
import umsgpack
from meshcat.animation import Animation
from meshcat.servers.tree import SceneTree, find_node, walk

from .tank import InputError

LIQUID_RGB = (30, 80, 255)
"""The liquid's colour (0-255 RGB): a saturated blue nothing else in the scene uses."""

BACKGROUND_RGB = (242, 242, 242)
"""The page's background, uniform (0-255 RGB)."""

WALL_RGB = (170, 180, 190)
EDGE_RGB = (60, 64, 70)
PLATFORM_RGB = (200, 120, 40)

LIGHT_FPS = 25.0
"""At most this many frames per second of simulated time with ``light=True``."""

_MAX_NODES = 201  # surface nodes drawn per frame (16-bit indices); finer ones are subsampled


def _hex(rgb) -> int:
    return (int(rgb[0]) << 16) | (int(rgb[1]) << 8) | int(rgb[2])


# --------------------------------------------------------------------------- the recorder
class Recorder:
    """An in-process stand-in for meshcat's server: ``meshcat.Visualizer(window=Recorder())``.

    ``send`` updates a scene tree the way ``meshcat.servers.zmqserver`` does;
    ``get_scene`` returns the page that the server's ``get_scene`` (``static_html()``) returns.
    """

    def __init__(self) -> None:
        self.tree = SceneTree()

    def send(self, command) -> None:
        data = command.lower()
        if data["type"] == "set_object":
            _no_depth_write_if_transparent(data["object"])
            parts = _collada_parts(data["object"])
            if len(parts) > 1:
                for k, part in enumerate(parts):
                    self._record({**data, "path": f"{data['path']}/part{k}", "object": part})
                return
        self._record(data)

    def _record(self, data: dict) -> None:
        path = [p for p in data["path"].split("/") if p]
        packed = umsgpack.packb(data)
        kind = data["type"]
        if kind == "set_transform":
            find_node(self.tree, path).transform = packed
        elif kind == "set_object":
            node = find_node(self.tree, path)
            node.object = packed
            node.properties = []
        elif kind == "set_property":
            find_node(self.tree, path).properties.append(packed)
        elif kind == "set_animation":
            find_node(self.tree, path).animation = packed
        elif kind == "delete":
            if path:
                find_node(self.tree, path[:-1]).pop(path[-1], None)
            else:
                self.tree = SceneTree()
        else:
            raise ValueError(f"meshcat command {kind!r} cannot be recorded")

    def get_image(self):  # pinocchio checks that the viewer has it; a page has no image
        raise NotImplementedError("a recorded scene has no image; open the HTML file")

    def get_scene(self) -> str:
        """The self-contained page (the text of meshcat's ``static_html()``)."""
        commands = []
        for node in walk(self.tree):
            if node.object is not None:
                commands.append(create_command(node.object))
            commands += [create_command(p) for p in node.properties]
            if node.transform is not None:
                commands.append(create_command(node.transform))
            if node.animation is not None:
                commands.append(create_command(node.animation))
        with open(VIEWER_ROOT / "main.min.js", encoding="utf-8") as f:
            js = f.read()
        # the template of meshcat.servers.zmqserver's get_scene, unchanged
        return _PAGE.format(mainminjs=js, commands="".join(commands))


# meshcat.servers.zmqserver's page and command templates, copied: importing that module
# pulls in tornado and zmq's deprecated event loop, which the recorder does not need.
VIEWER_ROOT = Path(meshcat.__file__).parent / "viewer" / "dist"


def create_command(data: bytes) -> str:
    """One scene command (msgpack bytes) as the JavaScript that replays it in the page."""
    return """
fetch("data:application/octet-binary;base64,{}")
    .then(res => res.arrayBuffer())
    .then(buffer => viewer.handle_command_bytearray(new Uint8Array(buffer)));
    """.format(base64.b64encode(data).decode("utf-8"))


_PAGE = """
<!DOCTYPE html>
<html>
    <head> <meta charset=utf-8> <title>sloshpin</title> </head>
    <body>
        <div id="meshcat-pane">
        </div>
        <script>
            {mainminjs}
        </script>
        <script>
            var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
            {commands}
        </script>
         <style>
            body {{margin: 0; }}
            #meshcat-pane {{
                width: 100vw;
                height: 100vh;
                overflow: hidden;
            }}
        </style>
        <script id="embedded-json"></script>
    </body>
</html>
"""


def _collada_parts(obj: dict) -> list[dict]:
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


def _no_depth_write_if_transparent(obj: dict) -> None:
    # A transparent surface that writes depth hides what lies behind it whenever three.js
    # draws it first (it sorts transparent objects by centre only): the URDF's own
    # see-through walls would hide the liquid. meshcat passes extra material keys through.
    for m in obj.get("materials", []):
        if m.get("transparent"):
            m["depthWrite"] = False


# --------------------------------------------------------------------------- geometry
def _rot_y(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _pose(rotation: np.ndarray, translation) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = rotation
    m[:3, 3] = translation
    return m


def _liquid_mesh(x: np.ndarray, xi: np.ndarray, width: float, depth: float):
    """Vertices (4 (N+1), 3) and faces of the liquid prism, in the tank frame T (m).

    x: node positions from the left wall, xi: heights above the bottom, shape (N + 1,).
    The prism spans y in [-depth/2, depth/2]; vertices are shared by the faces (flat shading
    in the material gives each face its own normal). It is drawn inset by 0.2 % of the
    tank's size: faces that coincide with a URDF's walls flicker (z-fighting).
    """
    n1 = x.size
    eps = 0.002 * max(width, depth)
    xs = np.clip(x - 0.5 * width, -0.5 * width + eps, 0.5 * width - eps)
    lo, hi = -0.5 * depth + eps, 0.5 * depth - eps
    z0 = np.full(n1, eps)
    # four rows of n1 vertices: front bottom, front top, back bottom, back top
    v = np.concatenate([np.column_stack([xs, np.full(n1, y), z]) for y, z in
                        ((lo, z0), (lo, xi), (hi, z0), (hi, xi))])
    fb, ft, bb, bt = (np.arange(n1) + k * n1 for k in range(4))

    def strip(a, b):  # quads (a_i, a_i+1, b_i+1, b_i) as two triangles each
        return np.concatenate([np.column_stack([a[:-1], a[1:], b[1:]]),
                               np.column_stack([a[:-1], b[1:], b[:-1]])])

    faces = np.concatenate([  # no bottom face: it is never seen through the tank's bottom
        strip(fb, ft), strip(bt, bb), strip(ft, bt),  # front, back, top
        [[fb[0], ft[0], bt[0]], [fb[0], bt[0], bb[0]]],  # left wall
        [[fb[-1], bt[-1], ft[-1]], [fb[-1], bb[-1], bt[-1]]],  # right wall
    ])
    return v, faces


class _SmallMesh(mg.TriangularMeshGeometry):
    """A triangle mesh with 16-bit indices: a liquid frame is a third smaller than with
    meshcat's 32-bit ones (the viewer's msgpack decodes ext type 0x14 as a Uint16Array)."""

    def lower(self, object_data):
        data = super().lower(object_data)
        faces = np.asarray(self.faces, np.uint16)
        data["data"]["index"] = {"itemSize": 3, "type": "Uint16Array", "normalized": False,
                                 "array": umsgpack.Ext(0x14, faces.tobytes())}
        return data


def _box_edges(lo, hi) -> np.ndarray:
    """The 12 edges of an axis-aligned box as line-segment end points, shape (3, 24)."""
    c = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                  for z in (lo[2], hi[2])])
    pairs = [(i, j) for i in range(8) for j in range(i + 1, 8)
             if bin(i ^ j).count("1") == 1]
    return np.array([c[k] for p in pairs for k in p]).T


def _draw_tank(vis, tank: dict, platform: bool) -> np.ndarray:
    """Draw the tank's walls, edges (and a platform) under ``vis``, in T's coordinates.

    Returns the corners of what was drawn, in T (m), shape (8, 3).
    """
    w, h, d = tank["width"], tank["height"], tank["depth"]
    t = 0.01 * max(w, d)  # wall thickness, drawn outside the liquid's volume
    g = 0.2 * t  # a gap: faces that coincide with the liquid's flicker (z-fighting)
    walls = mg.MeshPhongMaterial(color=_hex(WALL_RGB), opacity=0.2, transparent=True,
                                 depthWrite=False)
    wo, do = w + 2 * (g + t), d + 2 * (g + t)  # outer size
    for name, size, centre in (
            ("bottom", (wo, do, t), (0, 0, -g - t / 2)),
            ("left", (t, do, h), (-(wo - t) / 2, 0, h / 2)),
            ("right", (t, do, h), ((wo - t) / 2, 0, h / 2)),
            ("front", (wo - 2 * t, t, h), (0, -(do - t) / 2, h / 2)),
            ("back", (wo - 2 * t, t, h), (0, (do - t) / 2, h / 2))):
        vis["walls"][name].set_object(mg.Box(size), walls)
        vis["walls"][name].set_transform(_pose(np.eye(3), centre))
    edges = np.hstack([_box_edges((-wo / 2 + t, -do / 2 + t, -g), (wo / 2 - t, do / 2 - t, h)),
                       _box_edges((-wo / 2, -do / 2, -g - t), (wo / 2, do / 2, h))])
    vis["edges"].set_object(mg.LineSegments(mg.PointsGeometry(edges.astype(np.float32)),
                                            mg.LineBasicMaterial(color=_hex(EDGE_RGB))))
    if platform:
        slab = 0.08 * max(w, d)
        vis["platform"].set_object(mg.Box((1.3 * w, 1.3 * d, slab)),
                                   mg.MeshLambertMaterial(color=_hex(PLATFORM_RGB)))
        vis["platform"].set_transform(_pose(np.eye(3), (0, 0, -g - t - slab / 2)))
    a, b, zlo = (0.65 * w, 0.65 * d, -g - t - slab) if platform else (wo / 2, do / 2, -g - t)
    return np.array([[sx * a, sy * b, z] for sx in (-1, 1) for sy in (-1, 1) for z in (zlo, h)])


# --------------------------------------------------------------------------- input
def _frames(t: np.ndarray, light: bool, max_frames: int | None) -> np.ndarray:
    """Indices of the samples drawn: first and last always, evenly spread in between."""
    n = t.size
    if light and n > 1:
        n = min(n, int(math.ceil((t[-1] - t[0]) * LIGHT_FPS)) + 1)
    if max_frames is not None:
        n = min(n, max_frames)
    return np.unique(np.round(np.linspace(0, t.size - 1, max(n, 1))).astype(int))


def _tank_params(result) -> dict:
    params = (result.summary or {}).get("parameters", {})
    tank = params.get("tank") or (result.summary or {}).get("tank")
    try:
        tank = {k: float(tank[k]) for k in ("width", "height", "depth", "fill")}
    except (TypeError, KeyError, ValueError):
        raise InputError("the result has no tank in summary['parameters']['tank'] (width, "
                         "height, depth, fill in m): cannot draw it") from None
    return tank


def _check(result) -> None:
    t = np.asarray(result.t, float)
    if t.ndim != 1 or t.size == 0:
        raise InputError("the result is empty (no samples): nothing to animate")
    xs, xi = np.asarray(result.surface_x), np.asarray(result.surface_elevation)
    if xi.shape != (t.size, xs.size) or xs.size < 2:
        raise InputError(f"result.surface_elevation has shape {xi.shape}, expected "
                         f"(T, N + 1) = ({t.size}, {xs.size}) with N >= 1")


# --------------------------------------------------------------------------- export
def to_html(result, path: str | Path, *, light: bool = False,
            max_frames: int | None = None) -> Path:
    """Write a self-contained HTML animation of a run (meshcat's viewer, works offline).

    The page plays the run at real-time speed (the sample times, s), looping, from load.
    The tank is drawn in its frame T (origin at the centre of its bottom, x along the width,
    z up; the liquid fills 0 <= z <= xi(x) over the depth), at its world pose: from
    ``result.q`` and the URDF in ``summary["parameters"]["urdf"]`` for a coupled run, from
    ``result.tank_pose`` (x, z in m, theta in rad about +y) for a prescribed one.

    Args:
        result: a :class:`~sloshpin.result.Result`, fresh from a run or from ``Result.load``.
        path: the HTML file to write (its folder is created).
        light: a smaller file: the structure's collision geometry instead of its visual
            meshes, and at most :data:`LIGHT_FPS` frames per simulated second.
        max_frames: at most this many frames (>= 1), evenly spread; None: every sample.

    Returns:
        The path written.

    Raises:
        InputError: an empty or inconsistent result, no tank parameters, a missing URDF.
    """
    _check(result)
    if max_frames is not None and (isinstance(max_frames, bool) or int(max_frames) != max_frames
                                   or max_frames < 1):
        raise InputError(f"max_frames must be an integer >= 1 or None, got {max_frames!r}")
    tank = _tank_params(result)
    t = np.asarray(result.t, float)
    idx = _frames(t, light, max_frames)
    xi = np.asarray(result.surface_elevation, float)
    idx = idx[np.isfinite(xi[idx]).all(axis=1)]  # a breakdown's last sample may not be
    if idx.size == 0:
        raise InputError("the result has no finite free surface to draw")

    duration = t[idx[-1]] - t[idx[0]]
    fps = (idx.size - 1) / duration if duration > 0 else 1.0
    key = (t[idx] - t[idx[0]]) * fps  # key times in frames of the clip: real time
    last = float(key[-1])

    rec = Recorder()
    vis = meshcat.Visualizer(window=rec)  # never without window=: that starts a server
    anim = Animation()
    params = (result.summary or {}).get("parameters", {})
    if result.q is not None and params.get("urdf"):
        tank_poses, points = _structure(vis, anim, result, params["urdf"], idx, key, light)
    elif result.q is not None:
        raise InputError("a coupled result without summary['parameters']['urdf']: cannot "
                         "draw its structure")
    else:
        tank_poses, points = _platform(result, idx)

    tank_vis = vis["sloshpin"]["tank"]
    corners = _draw_tank(tank_vis, tank, platform=result.q is None)
    xs = np.asarray(result.surface_x, float)
    keep = np.unique(np.round(np.linspace(0, xs.size - 1, min(xs.size, _MAX_NODES))).astype(int))
    # flat shading shows the waves' slopes; some emission keeps the shaded faces blue
    liquid = mg.MeshPhongMaterial(color=_hex(LIQUID_RGB), flatShading=True, shininess=5,
                                  emissive=_hex(np.array(LIQUID_RGB) // 4))
    for k, i in enumerate(idx):
        node = tank_vis["liquid"][f"{k:05d}"]
        v, f = _liquid_mesh(xs[keep], xi[i, keep], tank["width"], tank["depth"])
        node.set_object(_SmallMesh(v, f), liquid)
        node.set_property("visible", k == 0)
        # discrete keys at the clip's first and last frame too, so that every track has
        # the same length and the looping tracks stay in step
        keys = {0.0: k == 0, float(key[k]): True, last: k == idx.size - 1}
        if k + 1 < idx.size:
            keys[float(key[k + 1])] = False
        for time, on in sorted(keys.items()):
            anim.at_frame(node, time).set_property("visible", "boolean", bool(on))
    for k, pose in enumerate(tank_poses):
        with anim.at_frame(vis, float(key[k])) as frame:
            frame["sloshpin"]["tank"].set_transform(pose)
    tank_vis.set_transform(tank_poses[0])

    for pose in tank_poses:
        points.append(corners @ pose[:3, :3].T + pose[:3, 3])
    _camera_and_background(vis, np.vstack(points), tank_poses[0])
    if idx.size > 1:
        for clip in anim.clips.values():
            clip.fps = fps
        vis.set_animation(anim, play=True, repetitions=math.inf)

    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(rec.get_scene(), encoding="utf-8")
    return out


def _platform(result, idx):
    """World poses (4x4) of T per drawn frame, from tank_pose (x, z, theta)."""
    pose = np.asarray(result.tank_pose, float)
    if pose.shape != (np.asarray(result.t).size, 3):
        raise InputError(f"result.tank_pose has shape {pose.shape}, expected (T, 3)")
    return [_pose(_rot_y(p[2]), (p[0], 0.0, p[1])) for p in pose[idx]], []


def _structure(vis, anim, result, urdf, idx, key, light):
    """Draw the URDF's geometry and animate it; world poses of T per frame, and points."""
    import pinocchio as pin
    from pinocchio.visualize import MeshcatVisualizer

    from .structure import load

    if not Path(urdf).is_file():
        raise InputError(f"{urdf}: no such URDF file (the structure of this result)")
    system = load(urdf)
    q = np.asarray(result.q, float)
    if q.shape != (np.asarray(result.t).size, system.nq):
        raise InputError(f"result.q has shape {q.shape}, expected (T, nq) = "
                         f"({np.asarray(result.t).size}, {system.nq}) for {urdf}")
    model, data = system.model, system.data
    geom = None
    if light:
        geom = pin.buildGeomFromUrdf(model, str(system.urdf), pin.GeometryType.COLLISION,
                                     package_dirs=[str(p) for p in system.package_dirs])
    if geom is None or geom.ngeoms == 0:  # no collision geometry: draw the visuals
        geom = system.visual_model()
    elif hasattr(pin, "coal"):
        # Collision STLs often carry zero facet normals (the UR5's do: drawn black). Send the
        # triangles Pinocchio already loaded (scaled) instead; the viewer computes normals.
        for g in geom.geometryObjects:
            if isinstance(g.geometry, pin.coal.BVHModelBase):
                g.meshPath = ""
                g.meshScale = np.ones(3)
    viz = MeshcatVisualizer(model, None, geom)
    viz.initViewer(viewer=vis)
    # collision geometry has no colour of its own (pinocchio draws it black)
    viz.loadViewerModel(rootNodeName="structure",
                        visual_color=[0.62, 0.64, 0.67, 1.0] if light else None)
    gdata = viz.visual_data
    names = [viz.getViewerNodeName(g, pin.GeometryType.VISUAL) for g in geom.geometryObjects]
    poses, points = [], []
    for k, i in enumerate(idx):
        pin.forwardKinematics(model, data, q[i])
        pin.updateFramePlacements(model, data)
        pin.updateGeometryPlacements(model, data, geom, gdata)
        poses.append(data.oMf[system.tank_frame].homogeneous)
        with anim.at_frame(vis, float(key[k])) as frame:
            for g, name in enumerate(names):
                # unscaled placement: meshcat drops scale inside an animated transform;
                # loadViewerModel's static transform already carries meshScale
                frame[name].set_transform(gdata.oMg[g].homogeneous)
                points.append(gdata.oMg[g].translation[None, :])
    viz.display(q[idx[0]])
    return poses, points


def _camera_and_background(vis, points: np.ndarray, tank0: np.ndarray) -> None:
    """Frame the scene's bounding box; a plain background, no grid (for clear pixels)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.05)
    # look at the slosh plane (T's x-z plane) from T's -y side, a little from above
    y = tank0[:3, 1].copy()
    y[2] = 0.0
    if np.linalg.norm(y) < 0.3:
        y = np.array([0.0, 1.0, 0.0])
    y /= np.linalg.norm(y)
    side = np.cross(y, [0.0, 0.0, 1.0])
    direction = -y + 0.25 * side + np.array([0.0, 0.0, 0.45])
    direction /= np.linalg.norm(direction)
    # the viewer's camera (75 degree vertical field of view) always looks at the world
    # origin in meshcat 0.3.2 (its orbit target): move the scene, not the target
    offset = direction * 1.1 * radius / math.sin(math.radians(75.0) / 2)
    vis.set_transform(_pose(np.eye(3), -centre))
    # the camera's own position is in the viewer's Y-up frame: (x, z, -y)
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(offset[0]), float(offset[2]), float(-offset[1])])
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)
    bg = [c / 255 for c in BACKGROUND_RGB]
    vis["/Background"].set_property("top_color", bg)
    vis["/Background"].set_property("bottom_color", bg)

