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

import math
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation
from pinocchio.visualize import MeshcatVisualizer

from ...errors import InputError
from ...structure import load
from .recorder import Recorder, SmallMesh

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
    t = result.tank
    return {"width": t.width, "height": t.height, "depth": t.depth, "fill": t.fill}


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
    ``result.q`` and the URDF of ``result.structure`` for a coupled run, from
    ``result.tank_pose`` (x, y, z in m, quaternion) for a prescribed one.

    Args:
        result: a :class:`~sloshpin.result.Result`, fresh from a run or
            from :func:`sloshpin.load_result`.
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
    if result.structure is not None:
        tank_poses, points = _structure(vis, anim, result, idx, key, light)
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
        node.set_object(SmallMesh(v, f), liquid)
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
    """World poses (4x4) of T per drawn frame, from tank_pose (x, y, z, qx, qy, qz, qw)."""
    pose = np.asarray(result.tank_pose, float)
    if pose.shape != (np.asarray(result.t).size, 7):
        raise InputError(f"result.tank_pose has shape {pose.shape}, expected (T, 7)")
    return [_pose(_quat_matrix(p[3:]), p[:3]) for p in pose[idx]], []


def _quat_matrix(q) -> np.ndarray:
    """Rotation matrix of the unit quaternion (qx, qy, qz, qw)."""
    x, y, z, w = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _structure(vis, anim, result, idx, key, light):
    """Draw the URDF's geometry and animate it; world poses of T per frame, and points."""
    urdf = result.structure.urdf
    if not Path(urdf).is_file():
        raise InputError(f"{urdf}: no such URDF file (the structure of this result)")
    system = load(urdf, package_dirs=list(result.structure.package_dirs),
                  root=result.structure.root)
    q = np.asarray(result.q, float)
    if q.shape != (np.asarray(result.t).size, system.nq):
        raise InputError(f"result.q has shape {q.shape}, expected (T, nq) = "
                         f"({np.asarray(result.t).size}, {system.nq}) for {urdf}")
    model, data = system.model, system.data
    geom = None
    try:
        if light:
            geom = pin.buildGeomFromUrdf(model, str(system.urdf), pin.GeometryType.COLLISION,
                                         package_dirs=[str(p) for p in system.package_dirs])
        collision = geom is not None and geom.ngeoms > 0
        if not collision:  # no collision geometry: draw the visuals
            geom = system.visual_model()
    except (RuntimeError, ValueError, OSError) as e:  # a mesh that cannot be found or read
        raise InputError(f"{urdf}: cannot load the structure's meshes for the animation: "
                         f"{e}") from None
    if collision and hasattr(pin, "coal"):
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

