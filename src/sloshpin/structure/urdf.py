"""The structure side: a URDF carrying the tank, through Pinocchio.

``load(urdf)`` reads the robot with Pinocchio and the tank from the URDF extension element
(DESIGN.md section 5)::

    <robot name="..." xmlns:sloshpin="https://sloshpin.dev/urdf">
      ...
      <sloshpin:tank link="tank" width="1.0" height="1.0" depth="1.0" fill="0.5"
                     density="1000" damping="0.05" xyz="0 0 0" rpy="0 0 0"/>
    </robot>

The named link's frame, offset by xyz/rpy, is the tank frame T (origin at the centre of the
tank's inner bottom, x along the width, z up). The link carries the walls' inertia only: the
liquid enters through the coupling.
"""

from __future__ import annotations

import contextlib
import importlib.metadata
import io
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import InputError
from ..params import Liquid, Tank
from .joints import JointElements, joint_kind

ROOTS = ("fixed", "free-flyer", "planar")

NAMESPACE = "https://sloshpin.dev/urdf"
TANK_FRAME = "sloshpin_tank"


def example_robot_data_dir() -> Path | None:
    """The ``share`` folder of the installed example-robot-data, for package:// URIs."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in dist.files or ():
        if str(f).endswith("share/example-robot-data/package.xml"):
            return Path(dist.locate_file(f)).parent.parent
    return None


@dataclass
class System:
    """A Pinocchio model carrying a tank.

    Attributes:
        model, data: Pinocchio model (with the added tank frame) and its data.
        tank_frame: id of the frame T in ``model``.
        tank, liquid: parameters (from the URDF element, possibly overridden).
        urdf: the URDF file.
        package_dirs: folders searched for package:// meshes.
        joints: passive elements per joint name.
        root: the joint that attaches the URDF's root link to the world: "fixed",
            "free-flyer" (a floating base: a boat, a drone, a satellite) or "planar".
    """

    model: pin.Model
    data: pin.Data
    tank_frame: int
    tank: Tank
    liquid: Liquid
    urdf: Path
    package_dirs: list[Path] = field(default_factory=list)
    joints: dict[str, JointElements] = field(default_factory=dict)
    root: str = "fixed"

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def joint_names(self) -> list[str]:
        """Names of the joints with degrees of freedom, in the order of q."""
        return [self.model.names[j] for j in range(1, self.model.njoints)
                if self.model.joints[j].nv > 0]

    def joint_index(self, name: str) -> int:
        """Index in v of the 1-dof joint ``name``; InputError if unknown."""
        if not self.model.existJointName(name) or name == "universe":
            raise InputError(f"{self.urdf}: no joint named {name!r}; joints: "
                             f"{', '.join(self.joint_names)}")
        j = self.model.getJointId(name)
        if self.model.joints[j].nv != 1:
            raise InputError(f"{self.urdf}: joint {name!r} has {self.model.joints[j].nv} "
                             f"degrees of freedom; passive elements need 1")
        return self.model.joints[j].idx_v

    def joint_kinds(self) -> list[str]:
        """"revolute", "continuous", "prismatic" or "other" per joint of ``joint_names``."""
        return [joint_kind(self.model, j) for j in range(1, self.model.njoints)
                if self.model.joints[j].nv > 0]

    def neutral(self) -> np.ndarray:
        """Pinocchio's neutral configuration (nq,): zeros, unit quaternions, angle 0."""
        return np.array(pin.neutral(self.model), float)

    def with_overrides(self, tank: dict | None = None, liquid: dict | None = None,
                       joints: dict[str, JointElements] | None = None) -> System:
        """A copy with tank/liquid keys replaced (scenario keys override the URDF element)."""
        t = replace(self.tank, **(tank or {}))
        lq = replace(self.liquid, **(liquid or {}))
        js = dict(self.joints)
        for name in joints or {}:
            self.joint_index(name)
        js.update(joints or {})
        return System(self.model, self.model.createData(), self.tank_frame, t, lq, self.urdf,
                      list(self.package_dirs), js, self.root)

    def visual_model(self):
        """Pinocchio's visual GeometryModel, meshes resolved in ``package_dirs``."""
        return pin.buildGeomFromUrdf(self.model, str(self.urdf), pin.GeometryType.VISUAL,
                                     package_dirs=[str(p) for p in self.package_dirs])


def _floats(where: str, key: str, text: str | None, n: int, default=None):
    if text is None:
        if default is None:
            raise InputError(f"{where}: attribute {key!r} is missing")
        return default
    try:
        vals = [float(v) for v in text.split()]
    except ValueError:
        raise InputError(f"{where}: attribute {key}={text!r} must be {n} number(s)") from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise InputError(f"{where}: attribute {key}={text!r} must be {n} finite number(s)")
    return vals


@contextlib.contextmanager
def _stderr_to(sink: io.BytesIO):
    """Collect what C++ code (urdfdom) prints on file descriptor 2, instead of letting it
    reach the terminal: the error message then says it, once."""
    fd = 2  # C++ writes to the process's descriptor 2, whatever sys.stderr is
    with contextlib.suppress(AttributeError, OSError, ValueError):
        sys.stderr.flush()
    try:
        saved = os.dup(fd)
    except OSError:  # no descriptor 2 at all
        yield sink
        return
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), fd)
        try:
            yield sink
        finally:
            os.dup2(saved, fd)
            os.close(saved)
            tmp.seek(0)
            sink.write(tmp.read())


def read_tank_element(urdf: Path) -> tuple[str, Tank, Liquid, pin.SE3]:
    """Parse ``<sloshpin:tank>``: (link name, tank, liquid, offset of T in the link frame)."""
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError as e:
        hint = (f' (declare the namespace on <robot>: xmlns:sloshpin="{NAMESPACE}")'
                if "unbound prefix" in str(e) else "")
        raise InputError(f"{urdf}: not a valid URDF (XML): {e}{hint}") from None
    except OSError as e:
        raise InputError(f"{urdf}: cannot read the URDF: {e.strerror}") from None
    elems = root.findall(f"{{{NAMESPACE}}}tank")
    where = f"{urdf}: <sloshpin:tank>"
    if not elems:
        raise InputError(f"{urdf}: no <sloshpin:tank> element: declare "
                         f'xmlns:sloshpin="{NAMESPACE}" on <robot> and add '
                         f'<sloshpin:tank link="..." width=".." height=".." depth=".." '
                         f'fill=".."/> at the top level')
    if len(elems) > 1:
        raise InputError(f"{where}: only one tank per URDF is supported, found {len(elems)}")
    el = elems[0]
    allowed = {"link", "width", "height", "depth", "fill", "density", "damping", "model",
               "xyz", "rpy"}
    unknown = sorted(set(el.attrib) - allowed)
    if unknown:
        raise InputError(f"{where}: unknown attribute(s) {', '.join(unknown)}; allowed: "
                         f"{', '.join(sorted(allowed))}")
    link = el.get("link")
    if not link:
        raise InputError(f"{where}: attribute 'link' is missing (the link that holds the tank)")
    size = {k: _floats(where, k, el.get(k), 1)[0] for k in ("width", "height", "depth", "fill")}
    try:
        tank = Tank(**size)
        liquid = Liquid(density=_floats(where, "density", el.get("density"), 1, [1000.0])[0],
                        damping=_floats(where, "damping", el.get("damping"), 1, [0.0])[0],
                        model=el.get("model", Liquid.model))
    except InputError as e:
        # the dataclasses name scenario keys (tank.fill); here they are attributes
        msg = str(e)
        for table in ("tank.", "liquid."):
            msg = msg.replace(table, "attribute ", 1) if msg.startswith(table) else msg
        raise InputError(f"{where}: {msg}") from None
    xyz = _floats(where, "xyz", el.get("xyz"), 3, [0.0, 0.0, 0.0])
    rpy = _floats(where, "rpy", el.get("rpy"), 3, [0.0, 0.0, 0.0])
    offset = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))
    return link, tank, liquid, offset


def load(urdf_path: str | Path, package_dirs: list[str | Path] | None = None,
         root: str = "fixed") -> System:
    """Load a URDF with a ``<sloshpin:tank>`` element.

    Args:
        urdf_path: the URDF file.
        package_dirs: extra folders for package:// URIs; the URDF's folder and the installed
            example-robot-data are always searched.
        root: "fixed" (the URDF's root link is the world's), "free-flyer" (a floating base,
            q adds x, y, z, qx, qy, qz, qw) or "planar" (x, y and a rotation about z).

    Returns:
        The :class:`System`; its model has an extra frame ``sloshpin_tank`` (T).
    """
    if root not in ROOTS:
        raise InputError(f"structure.root must be one of {', '.join(map(repr, ROOTS))}, "
                         f"got {root!r}")
    urdf = Path(urdf_path).expanduser().resolve()
    if not urdf.is_file():
        kind = "a folder, not a file" if urdf.is_dir() else "no such file"
        raise InputError(f"{urdf_path}: cannot read the URDF: {kind}")
    link, tank, liquid, offset = read_tank_element(urdf)
    try:
        with _stderr_to(io.BytesIO()) as said:
            if root == "fixed":
                model = pin.buildModelFromUrdf(str(urdf))
            else:
                joint = (pin.JointModelFreeFlyer() if root == "free-flyer"
                         else pin.JointModelPlanar())
                model = pin.buildModelFromUrdf(str(urdf), joint)
    except (RuntimeError, ValueError) as e:
        detail = " ".join(said.getvalue().decode(errors="replace").split())
        raise InputError(f"{urdf}: Pinocchio cannot read this URDF: {e}"
                         + (f" ({detail})" if detail else "")) from None
    links = sorted({f.name for f in model.frames if f.type == pin.FrameType.BODY})
    if link not in links:
        what = "a joint's name, not a link's" if model.existJointName(link) else "no such link"
        raise InputError(f"{urdf}: <sloshpin:tank link={link!r}>: {what}; links: "
                         f"{', '.join(links)}")
    fid = model.getFrameId(link, pin.FrameType.BODY)
    parent = model.frames[fid]
    frame = pin.Frame(TANK_FRAME, parent.parentJoint, fid, parent.placement * offset,
                      pin.FrameType.OP_FRAME)
    tank_frame = model.addFrame(frame, False)
    dirs = [urdf.parent] + [Path(p) for p in package_dirs or ()]
    erd = example_robot_data_dir()
    if erd is not None:
        dirs.append(erd)
    return System(model, model.createData(), tank_frame, tank, liquid, urdf, dirs, root=root)
