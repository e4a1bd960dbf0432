"""Scenario files: TOML -> validated objects, every key checked (DESIGN.md section 5).

A scenario names a tank, its liquid, the tank's prescribed motion, the initial condition,
the numerical settings and what to record. Every error raised here is an
:class:`~sloshpin.tank.InputError` whose message starts with the file name and names the
``table.key`` at fault and what it allows.
"""

from __future__ import annotations

import difflib
import math
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from .motion import Harmonic, Motion, MotionSum, Still, TableMotion
from .result import Result
from .simulate import METHODS, Initial, Output, Simulation, run_coupled, run_prescribed
from .tank import InputError, Liquid, Tank

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

_REQUIRED = object()  # marks a key without a default

# Units and allowed range of each key, quoted in error messages (the type is said there).
KEYS: dict[str, dict[str, str]] = {
    "tank": {
        "width": "m, > 0 (inner width b along x, the slosh direction)",
        "height": "m, > 0 (inner height up to the lid)",
        "depth": "m, > 0 (inner depth E along y)",
        "fill": "m, 0 < fill < height (still-liquid depth h)",
    },
    "liquid": {
        "density": "kg/m^3, > 0 (default 1000)",
        "damping": "first-mode damping ratio in [0, 1] (default 0)",
    },
    "motion": {
        "type": "one of none, sway, heave, pitch, table, sum",
        "amplitude": "m for sway and heave, rad for pitch",
        "period": "s, > 0",
        "phase": "rad (default 0)",
        "file": "CSV t,x,z,theta, relative to the scenario file",
        "clamped": "the table starts and ends at rest (default false)",
        "components": "[[motion.components]] tables (sway, heave, pitch, table)",
    },
    "initial": {
        "surface": "one of flat, level, mode1, mode (default flat)",
        "surface_amplitude": "m, elevation at the left wall for mode1 / mode (default 0)",
        "mode": ">= 1, the mode number for surface = mode (default 1)",
        "velocity": "one of with-tank, rest (default with-tank)",
    },
    "simulation": {
        "duration": "s, > 0 (default 10)",
        "dt": "s, > 0 (default: first sloshing period / 100)",
        "method": f"one of {', '.join(METHODS)} (default rk4)",
        "tolerance": "in (0, 0.1], relative tolerance of adaptive methods (default 1e-6)",
        "elements": "in [8, 2000], free-surface elements (default 40)",
        "gravity": "m/s^2, > 0 (default 9.81)",
        "smoothing_every": ">= 0, steps between smoothing passes, 0 = off (default 10)",
        "max_slope": "> 0, stop when |dxi/dx| exceeds it (default 5)",
    },
    "structure": {
        "urdf": "URDF file with a <sloshpin:tank> element, relative to the scenario file",
        "q0": "initial joint positions (m or rad), one per joint (default zeros)",
        "q0_deg": "initial joint positions in degrees, revolute joints only",
        "v0": "initial joint velocities (m/s or rad/s), one per joint (default zeros)",
        "liquid": "one of bem (true interaction), frozen (rigid liquid), none (default bem)",
        "joints": "[structure.joints.NAME] tables: stiffness, rest, damping, coulomb, "
                  "pin_friction",
    },
    "controller": {
        "type": "one of none, constant, pd, computed-torque (default none)",
        "torque": "N or N m per joint, for type = constant",
        "kp": "one per joint or one for all, >= 0 (default 0): N m/rad (or N/m) for pd, "
              "1/s^2 for computed-torque",
        "kd": "one per joint or one for all, >= 0 (default 0): N m s/rad (or N s/m) for pd, "
              "1/s for computed-torque",
        "target": "joint positions to hold, m or rad (default q0); excludes waypoints",
        "target_deg": "the target in degrees, revolute joints only",
        "waypoints": "[[controller.waypoints]] tables, from q0: q (m or rad) or q_deg, "
                     "duration (s, > 0), pause (s, >= 0, default 0); minimum-jerk segments",
        "payload": "true or false (default true): the computed-torque model includes the "
                   "still liquid as a rigid payload",
    },
    "output": {
        "probes": "m from the left wall, each in [0, tank.width] (default [])",
        "sample_interval": "s, > 0 (default about 0.02)",
        "plots": "write PNG plots from the CLI (default true)",
        "html": "write DIR/animation.html from the CLI (default false; --html)",
        "html_light": "a lighter animation: collision meshes, at most 25 frames/s "
                      "(default false; --light)",
    },
}

# Motion keys allowed for each motion type (besides "type").
_MOTION_KEYS = {
    "none": (),
    "sway": ("amplitude", "period", "phase"),
    "heave": ("amplitude", "period", "phase"),
    "pitch": ("amplitude", "period", "phase"),
    "table": ("file", "clamped"),
    "sum": ("components",),
}
_COMPONENT_TYPES = ("sway", "heave", "pitch", "table")



@dataclass
class StructureSpec:
    """The coupled part of a scenario: the structure that carries the tank.

    Attributes:
        system: the loaded URDF with its joint elements (tank and liquid overridden by the
            scenario's [tank] and [liquid] keys).
        q0, v0: initial joint positions and velocities, shape (nv,).
        mode: "bem" (true interaction), "frozen" (rigid liquid) or "none" (no liquid).
        controller: the joint torques.
    """

    system: Any
    q0: Any
    v0: Any
    mode: str = "bem"
    controller: Any = None


@dataclass
class Scenario:
    """A complete prescribed-motion run, as read from a scenario file.

    Attributes:
        tank, liquid, motion, initial, simulation, output: the validated parameters.
        source: the scenario file (None for a scenario built in Python).
        motion_spec: the ``[motion]`` table as read (table paths made absolute), for the
            run's summary; None describes ``motion`` from the object itself.
    """

    tank: Tank
    liquid: Liquid
    motion: Motion = field(default_factory=Still)
    initial: Initial = field(default_factory=Initial)
    simulation: Simulation = field(default_factory=Simulation)
    output: Output = field(default_factory=Output)
    source: Path | None = None
    motion_spec: dict | None = None
    structure: StructureSpec | None = None

    def parameters(self) -> dict[str, Any]:
        """The scenario as plain dicts (for summary.json): one entry per table, plus source."""
        return {
            "tank": asdict(self.tank),
            "liquid": asdict(self.liquid),
            "motion": self.motion_spec if self.motion_spec is not None
            else describe_motion(self.motion),
            "initial": asdict(self.initial),
            "simulation": asdict(self.simulation),
            "output": asdict(self.output),
            "source": str(self.source) if self.source is not None else None,
            "structure": None if self.structure is None else {
                "urdf": str(self.structure.system.urdf), "q0": list(self.structure.q0),
                "v0": list(self.structure.v0), "liquid": self.structure.mode,
                "joints": {k: asdict(v) for k, v in self.structure.system.joints.items()},
                "controller": repr(self.structure.controller)},
        }


def describe_motion(motion: Motion) -> dict[str, Any]:
    """A motion object as a dict in the scenario file's terms (tables give their time span)."""
    if isinstance(motion, Still):
        return {"type": "none", "pose": list(motion.pose)}
    if isinstance(motion, Harmonic):
        return {"type": motion.axis, "amplitude": motion.amplitude, "period": motion.period,
                "phase": motion.phase}
    if isinstance(motion, MotionSum):
        return {"type": "sum", "components": [describe_motion(m) for m in motion.terms]}
    if isinstance(motion, TableMotion):
        return {"type": "table", "t_start": motion.t0, "t_end": motion.t1}
    return {"type": type(motion).__name__}


# ---------------------------------------------------------------------------- loading
def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Args:
        path: the TOML file. Table files named in it are relative to its folder.

    Raises:
        InputError: the file cannot be read, is not valid TOML, or any key is unknown, of
            the wrong type or out of range; the message starts with the file name.
    """
    path = Path(path)
    with in_file(path):
        doc = _read_toml(path)
        return _build(doc, path)


@contextmanager
def in_file(path: str | Path | None) -> Iterator[None]:
    """Prefix the message of any :class:`InputError` raised inside with ``path``."""
    try:
        yield
    except InputError as e:
        msg = str(e)
        if path is None or msg.startswith(f"{path}:"):
            raise
        raise InputError(f"{path}: {msg}") from None


def _read_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except OSError as e:
        raise InputError(f"cannot read the scenario file: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"not a valid TOML file: {e}") from None
    except UnicodeDecodeError:
        raise InputError("not a valid TOML file: it is not UTF-8 text") from None


def _build(doc: dict, path: Path) -> Scenario:
    _check_keys(doc, KEYS, "", what="tables")
    tables = {name: _table(doc, name) for name in KEYS}
    if "structure" in doc:
        return _build_coupled(doc, tables, path)
    if "controller" in doc:
        raise InputError("[controller] needs a [structure] (a coupled run)")
    if "tank" not in doc:
        raise InputError("the [tank] table is required: width, height, depth, fill (m)")
    tank = _tank(tables["tank"])
    liquid = _liquid(tables["liquid"])
    motion, spec = _motion(tables["motion"], path.parent) if "motion" in doc \
        else (Still(), {"type": "none"})
    initial = _initial(tables["initial"])
    simulation = _simulation(tables["simulation"])
    output = _output(tables["output"], tank)
    _check_table_span(motion, spec, simulation)
    return Scenario(tank=tank, liquid=liquid, motion=motion, initial=initial,
                    simulation=simulation, output=output, source=path, motion_spec=spec)


def _build_coupled(doc: dict, tables: dict, path: Path) -> Scenario:
    from .structure import _check_joint_elements, load

    if "motion" in doc:
        raise InputError("[motion] and [structure] exclude each other: with a structure the "
                         "tank's motion is computed, not prescribed")
    st = tables["structure"]
    _check_keys(st, KEYS["structure"], "structure")
    urdf = Path(_string(st, "structure", "urdf")).expanduser()
    if not urdf.is_absolute():
        urdf = path.parent / urdf
    system = load(urdf)
    _check_keys(tables["tank"], KEYS["tank"], "tank")
    _check_keys(tables["liquid"], KEYS["liquid"], "liquid")
    tank_over = {k: _number(tables["tank"], "tank", k) for k in tables["tank"]}
    liquid_over = {k: _number(tables["liquid"], "liquid", k) for k in tables["liquid"]}
    joints_t = st.get("joints", {})
    if not isinstance(joints_t, dict):
        raise InputError("structure.joints must be tables [structure.joints.NAME]")
    joints = {}
    for name, jt in joints_t.items():
        if not isinstance(jt, dict):
            raise InputError(f"structure.joints.{name} must be a table")
        joints[name] = _check_joint_elements(jt, f"structure.joints.{name}")
    for name in joints:
        try:
            system.joint_index(name)
        except InputError as e:
            raise InputError(f"[structure.joints.{name}]: {e}") from None
    system = system.with_overrides(tank=tank_over, liquid=liquid_over, joints=joints)
    n = system.nv
    names = ", ".join(system.joint_names)
    if "q0" in st and "q0_deg" in st:
        raise InputError("give structure.q0 or structure.q0_deg, not both")
    q0 = _vector(st, "structure", "q0_deg" if "q0_deg" in st else "q0", n, names)
    if "q0_deg" in st:
        _revolute_only(system, "structure.q0_deg", "structure.q0")
        q0 = [math.radians(a) for a in q0]
    v0 = _vector(st, "structure", "v0", n, names)
    mode = _choice(st, "structure", "liquid", ("bem", "frozen", "none"), "bem")
    controller = _controller(tables["controller"], system, q0)
    tank = system.tank
    initial = _initial(tables["initial"])
    simulation = _simulation(tables["simulation"])
    output = _output(tables["output"], tank)
    return Scenario(tank=tank, liquid=system.liquid, initial=initial, simulation=simulation,
                    output=output, source=path, motion_spec={"type": "computed"},
                    structure=StructureSpec(system, q0, v0, mode, controller))


def _vector(t: dict, where: str, key: str, n: int, names: str) -> list[float]:
    v = t.get(key, [0.0] * n)
    if not isinstance(v, list) or len(v) != n or not all(_is_number(x) for x in v):
        raise InputError(f"{where}.{key} must be a list of {n} numbers (joints {names}), "
                         f"got {v!r}")
    return [float(x) for x in v]


_CONTROLLER_KEYS = {
    "none": ("type",),
    "constant": ("type", "torque"),
    "pd": ("type", "kp", "kd", "target", "target_deg", "waypoints"),
    "computed-torque": ("type", "kp", "kd", "target", "target_deg", "waypoints", "payload"),
}
_WAYPOINT_KEYS = ("q", "q_deg", "duration", "pause")


def _controller(t: dict, system, q0: list[float]):
    """The [controller] table: torques, PD or computed torque holding a target or following
    minimum-jerk waypoints from q0."""
    from .control import (
        ComputedTorque,
        ConstantTorque,
        JointPD,
        MinimumJerk,
        NoTorque,
        Waypoint,
        payload_model,
    )

    n = system.nv
    names = ", ".join(system.joint_names)
    kind = _choice(t, "controller", "type", tuple(_CONTROLLER_KEYS), "none")
    _check_keys(t, _CONTROLLER_KEYS[kind], "controller", what=f"keys for type = {kind!r}")
    if kind == "none":
        return NoTorque()
    if kind == "constant":
        return ConstantTorque(tuple(_vector(t, "controller", "torque", n, names)))

    units = {"pd": {"kp": "N m/rad or N/m", "kd": "N m s/rad or N s/m"},
             "computed-torque": {"kp": "1/s^2", "kd": "1/s"}}[kind]

    def gains(key):
        v = t.get(key, 0.0)
        if _is_number(v):
            v = [v] * n
        if not isinstance(v, list) or len(v) != n or not all(_is_number(x) for x in v):
            raise InputError(f"controller.{key} must be a number or a list of {n} numbers "
                             f"(joints {names}), >= 0, in {units[key]}; got {t[key]!r}")
        if not all(math.isfinite(x) and x >= 0 for x in v):
            raise InputError(f"controller.{key} must be >= 0 ({units[key]}), got {t[key]!r}")
        return [float(x) for x in v]

    kp, kd = gains("kp"), gains("kd")
    given = [k for k in ("target", "target_deg", "waypoints") if k in t]
    if len(given) > 1:
        raise InputError(f"controller.{given[0]} and controller.{given[1]} exclude each "
                         f"other: hold one target or follow waypoints from q0")
    reference, hold = None, list(q0)
    if "target" in t:
        hold = _vector(t, "controller", "target", n, names)
    elif "target_deg" in t:
        _revolute_only(system, "controller.target_deg", "controller.target")
        hold = [math.radians(a) for a in _vector(t, "controller", "target_deg", n, names)]
    elif "waypoints" in t:
        hold = None
        reference = MinimumJerk(q0, tuple(Waypoint(*w) for w in _waypoints(t, system)))
    if kind == "pd":
        return JointPD(kp, kd, reference=reference, hold=hold)
    payload = _boolean(t, "controller", "payload", True)
    return ComputedTorque(kp, kd, reference=reference, hold=hold,
                          model=payload_model(system) if payload else None)


def _waypoints(t: dict, system) -> list[tuple[list[float], float, float]]:
    """controller.waypoints as (q in SI, duration, pause) per waypoint, every key checked."""
    n = system.nv
    names = ", ".join(system.joint_names)
    wps = t["waypoints"]
    if not isinstance(wps, list) or not wps or not all(isinstance(w, dict) for w in wps):
        raise InputError(f"controller.waypoints must be a non-empty list of tables "
                         f"([[controller.waypoints]] with q or q_deg, duration and pause), "
                         f"got {wps!r}")
    out = []
    for i, w in enumerate(wps, start=1):
        where = f"controller.waypoints[{i}]"
        _check_keys(w, _WAYPOINT_KEYS, where, what="keys for a waypoint")
        if ("q" in w) == ("q_deg" in w):
            raise InputError(f"{where} needs exactly one of q (m or rad, one per joint: "
                             f"{names}) and q_deg (degrees, revolute joints only)")
        key = "q" if "q" in w else "q_deg"
        q = _vector(w, where, key, n, names)
        if not all(math.isfinite(x) for x in q):
            raise InputError(f"{where}.{key} must be finite numbers, got {w[key]!r}")
        if key == "q_deg":
            _revolute_only(system, f"{where}.q_deg", f"{where}.q")
            q = [math.radians(a) for a in q]
        if "duration" not in w:
            raise InputError(f"{where}.duration is required (s, > 0: the time to move there "
                             f"from the previous point)")
        d = w["duration"]
        if not _is_number(d) or not (math.isfinite(d) and d > 0):
            raise InputError(f"{where}.duration must be > 0 (s, the time to move there from "
                             f"the previous point), got {d!r}")
        p = w.get("pause", 0.0)
        if not _is_number(p) or not (math.isfinite(p) and p >= 0):
            raise InputError(f"{where}.pause must be >= 0 (s, the rest at the point before "
                             f"the next segment; default 0), got {p!r}")
        out.append((q, float(d), float(p)))
    return out


def _revolute_only(system, key: str, si_key: str) -> None:
    for j in range(1, system.model.njoints):
        jm = system.model.joints[j]
        if jm.nv and not jm.shortname().startswith("JointModelR"):
            raise InputError(f"{key}: joint {system.model.names[j]!r} is not revolute; give "
                             f"{si_key} in SI units (m and rad)")


def _tank(t: dict) -> Tank:
    _check_keys(t, KEYS["tank"], "tank")
    missing = [k for k in KEYS["tank"] if k not in t]
    if missing:
        raise InputError(f"[tank] is missing the required key(s) {', '.join(missing)}; "
                         f"give width, height, depth and fill, in m")
    return Tank(**{k: _number(t, "tank", k) for k in KEYS["tank"]})


def _liquid(t: dict) -> Liquid:
    _check_keys(t, KEYS["liquid"], "liquid")
    d = Liquid()
    return Liquid(density=_number(t, "liquid", "density", d.density),
                  damping=_number(t, "liquid", "damping", d.damping))


def _motion(t: dict, folder: Path) -> tuple[Motion, dict]:
    """Build the ``[motion]`` table; returns the motion and its description for summaries."""
    # an empty [motion] is a tank at rest; any other key needs the type to make sense
    kind = _choice(t, "motion", "type", tuple(_MOTION_KEYS), _REQUIRED if t else "none")
    _check_keys(t, ("type", *_MOTION_KEYS[kind]), "motion",
                what=f"keys for a motion of type {kind!r}")
    if kind == "none":
        return Still(), {"type": "none"}
    if kind == "sum":
        comps = t.get("components", _REQUIRED)
        if comps is _REQUIRED:
            raise InputError("motion.components is required for type = 'sum': add one "
                             "[[motion.components]] table per motion to superpose")
        if not isinstance(comps, list) or not comps or \
                not all(isinstance(c, dict) for c in comps):
            raise InputError(f"motion.components must be a non-empty list of tables "
                             f"([[motion.components]]), got {comps!r}")
        built = [_component(c, i, folder) for i, c in enumerate(comps, start=1)]
        return MotionSum(tuple(m for m, _ in built)), \
            {"type": "sum", "components": [s for _, s in built]}
    return _single_motion(t, kind, folder, "motion")


def _component(t: dict, index: int, folder: Path) -> tuple[Motion, dict]:
    where = f"motion.components[{index}]"
    kind = _choice(t, where, "type", _COMPONENT_TYPES)
    _check_keys(t, ("type", *_MOTION_KEYS[kind]), where,
                what=f"keys for a component of type {kind!r}")
    try:
        return _single_motion(t, kind, folder, where)
    except InputError as e:
        # the motion classes say "motion.key": say which component
        msg = str(e)
        raise InputError(msg if msg.startswith(where) else f"{where}: {msg}") from None


def _single_motion(t: dict, kind: str, folder: Path, where: str) -> tuple[Motion, dict]:
    if kind == "table":
        return _table_motion(t, folder, where)
    values = {"amplitude": _number(t, where, "amplitude"), "period": _number(t, where, "period"),
              "phase": _number(t, where, "phase", 0.0)}
    return Harmonic(kind, **values), {"type": kind, **values}


def _table_motion(t: dict, folder: Path, where: str) -> tuple[Motion, dict]:
    name = _string(t, where, "file")
    clamped = _boolean(t, where, "clamped", False)
    file = Path(name).expanduser()
    if not file.is_absolute():
        file = folder / file
    table = TableMotion.from_csv(file, clamped=clamped)
    if table.t0 > 0.0:
        raise InputError(f"{where}.file ({file}): the table must start at t <= 0 s (runs "
                         f"start at t = 0), its first row is at t = {table.t0} s")
    return table, {"type": "table", "file": str(file.resolve()), "clamped": clamped}


def _check_table_span(motion: Motion, spec: dict, sim: Simulation) -> None:
    if sim.duration > motion.end_time + 1e-12:
        raise InputError(f"simulation.duration = {sim.duration} s runs past the end of the "
                         f"motion table ({_table_files(spec)}) at t = {motion.end_time} s; "
                         f"shorten simulation.duration or extend the table")


def _table_files(spec: dict) -> str:
    if spec["type"] == "table":
        return spec["file"]
    return ", ".join(c["file"] for c in spec.get("components", []) if c["type"] == "table")


def _initial(t: dict) -> Initial:
    _check_keys(t, KEYS["initial"], "initial")
    surface = _choice(t, "initial", "surface", ("flat", "level", "mode1", "mode"), "flat")
    amplitude = _number(t, "initial", "surface_amplitude", 0.0)
    mode = _integer(t, "initial", "mode", 1)
    if amplitude != 0.0 and surface not in ("mode1", "mode"):
        raise InputError(f"initial.surface_amplitude applies to surface = 'mode1' or 'mode' "
                         f"only; remove it or set the surface (got surface = {surface!r})")
    if "mode" in t and surface != "mode":
        raise InputError(f"initial.mode applies to surface = 'mode' only "
                         f"(got surface = {surface!r})")
    velocity = _choice(t, "initial", "velocity", ("with-tank", "rest"), "with-tank")
    return Initial(surface=surface, surface_amplitude=amplitude, mode=mode, velocity=velocity)


def _simulation(t: dict) -> Simulation:
    _check_keys(t, KEYS["simulation"], "simulation")
    d = Simulation()  # the defaults live in one place: the dataclass
    return Simulation(
        duration=_number(t, "simulation", "duration", d.duration),
        dt=_number(t, "simulation", "dt", d.dt),
        method=_choice(t, "simulation", "method", METHODS, d.method),
        tolerance=_number(t, "simulation", "tolerance", d.tolerance),
        elements=_integer(t, "simulation", "elements", d.elements),
        gravity=_number(t, "simulation", "gravity", d.gravity),
        smoothing_every=_integer(t, "simulation", "smoothing_every", d.smoothing_every),
        max_slope=_number(t, "simulation", "max_slope", d.max_slope),
    )


def _output(t: dict, tank: Tank) -> Output:
    _check_keys(t, KEYS["output"], "output")
    probes = t.get("probes", [])
    if not isinstance(probes, list) or not all(_is_number(p) for p in probes):
        raise InputError(f"output.probes must be a list of numbers ({KEYS['output']['probes']}),"
                         f" got {probes!r}")
    for i, p in enumerate(probes):
        if not (math.isfinite(p) and 0.0 <= p <= tank.width):
            raise InputError(f"output.probes[{i}] = {p} m is outside the tank: probes are x "
                             f"from the left wall, in [0, tank.width = {tank.width}] m")
    d = Output()
    return Output(probes=tuple(float(p) for p in probes),
                  sample_interval=_number(t, "output", "sample_interval", d.sample_interval),
                  plots=_boolean(t, "output", "plots", d.plots),
                  html=_boolean(t, "output", "html", d.html),
                  html_light=_boolean(t, "output", "html_light", d.html_light))


# ---------------------------------------------------------------------------- key checks
def _table(doc: dict, name: str) -> dict:
    t = doc.get(name, {})
    if not isinstance(t, dict):
        raise InputError(f"{name} must be a table ([{name}]), got {t!r}")
    return t


def _check_keys(t: dict, allowed, where: str, what: str = "") -> None:
    """Raise for the first key of ``t`` not in ``allowed``, listing the allowed ones."""
    allowed = sorted(allowed)
    for key in t:
        if key in allowed:
            continue
        name = f"{where}.{key}" if where else key
        kind = what or f"keys in [{where}]"
        close = difflib.get_close_matches(key, allowed, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        label = "key" if where else "table or top-level key"
        raise InputError(f"unknown {label} {name}{hint}; allowed {kind}: {', '.join(allowed)}")


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _describe(where: str, key: str) -> str:
    table = where.split("[", 1)[0]
    return KEYS.get(table, {}).get(key, "")


def _get(t: dict, where: str, key: str, default: Any) -> Any:
    if key in t:
        return t[key]
    if default is _REQUIRED:
        raise InputError(f"{where}.{key} is required ({_describe(where, key)})")
    return default


def _number(t: dict, where: str, key: str, default: Any = _REQUIRED) -> Any:
    v = _get(t, where, key, default)
    if v is default and default is not _REQUIRED:
        return v
    if not _is_number(v):
        raise InputError(f"{where}.{key} must be a number ({_describe(where, key)}), got {v!r}")
    return float(v)


def _integer(t: dict, where: str, key: str, default: Any = _REQUIRED) -> Any:
    v = _get(t, where, key, default)
    if v is default and default is not _REQUIRED:
        return v
    if not isinstance(v, int) or isinstance(v, bool):
        raise InputError(f"{where}.{key} must be an integer ({_describe(where, key)}), "
                         f"got {v!r}")
    return v


def _boolean(t: dict, where: str, key: str, default: Any = _REQUIRED) -> Any:
    v = _get(t, where, key, default)
    if not isinstance(v, bool):
        raise InputError(f"{where}.{key} must be true or false, got {v!r}")
    return v


def _string(t: dict, where: str, key: str, default: Any = _REQUIRED) -> Any:
    v = _get(t, where, key, default)
    if not isinstance(v, str):
        raise InputError(f"{where}.{key} must be a string ({_describe(where, key)}), got {v!r}")
    return v


def _choice(t: dict, where: str, key: str, choices: tuple[str, ...],
            default: Any = _REQUIRED) -> str:
    v = _get(t, where, key, default)
    if v not in choices or not isinstance(v, str):
        raise InputError(f"{where}.{key} must be one of {', '.join(choices)}, got {v!r}")
    return v


# ---------------------------------------------------------------------------- running
def run(scenario_or_path: Scenario | str | Path, progress: bool = True) -> Result:
    """Run a scenario (or a scenario file) with its prescribed tank motion.

    Args:
        scenario_or_path: a :class:`Scenario` or the path of a scenario file.
        progress: show a progress bar on runs that take more than two seconds.

    Returns:
        The :class:`~sloshpin.result.Result`; its ``summary`` also holds the scenario's
        parameters (``tank``, ``liquid``, ``motion``, ``initial``, ``simulation``,
        ``output``) and ``source``. On breakdown ``status == "breakdown"``.

    Raises:
        InputError: bad input, the message prefixed with the scenario file's name.
    """
    from . import __version__

    sc = scenario_or_path if isinstance(scenario_or_path, Scenario) \
        else load_scenario(scenario_or_path)
    with in_file(sc.source):
        if sc.structure is not None:
            st = sc.structure
            result = run_coupled(st.system, st.q0, st.v0, st.mode, st.controller, sc.initial,
                                 sc.simulation, sc.output, progress=progress)
        else:
            result = run_prescribed(sc.tank, sc.liquid, sc.motion, sc.initial,
                                    sc.simulation, sc.output, progress=progress)
    result.summary.update(sc.parameters())
    result.summary["sloshpin_version"] = __version__
    return result
