"""Prescribed rigid motions of the tank: harmonic translations and rotations, sums, tables.

A motion gives the pose of the tank frame T in the world at every time: the world position
p(t) of T's origin (m) and T's rotation R(t) (world from T). The world's z axis points up;
gravity points down it.

- :class:`Translation`: p(t) = amplitude sin(2 pi t / period + phase) along a direction of the
  world; :class:`Rotation`: R(t) the rotation by theta(t) = amplitude sin(...) about an axis
  of the world through T's origin (right-handed).
- :func:`sway`, :func:`heave` and :func:`pitch` are the planar shorthands (:class:`Harmonic`):
  translation along world x, along world z, rotation about world y. A positive pitch theta
  turns T's x axis towards -z (the right wall goes down).
- Sums (``a + b``, :class:`MotionSum`): translations add, rotations compose in the order
  given, R = R_1 R_2 ... R_k (each R_i the rotation by theta_i about its axis a_i). Read with
  fixed world axes, T is turned first by the last rotation, then by the one before, ...,
  last by the first; rotations about one axis simply add their angles.
- :class:`TableMotion`: a CSV table t, x, z, theta (planar) or t, x, y, z, roll, pitch, yaw
  (fixed-axis x-y-z: R = Rz(yaw) Ry(pitch) Rx(roll)), interpolated by a C2 cubic spline.

:meth:`Motion.tank_state` is what the rest of sloshpin uses: the tank's kinematics in T, its
classical acceleration in T and its world pose. Angular velocities and accelerations are
exact (no finite differences): for R = R_1 ... R_k with P_i = R_1 ... R_i,

    omega_i = omega_{i-1} + P_{i-1} a_i thdot_i,
    alpha_i = alpha_{i-1} + P_{i-1} a_i thddot_i + omega_{i-1} x (P_{i-1} a_i thdot_i).

A planar motion (in the world's x-z plane, rotating about y only) also has
:meth:`Motion.kinematics`, its pose (x, z, theta) and their derivatives, and its
``tank_state`` takes the planar path (the same numbers, bit for bit, as before 3D motions).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import checks
from .errors import InputError
from .liquid.base import TankKinematics

_AXES = {"sway": 0, "heave": 1, "pitch": 2}
_EX, _EY, _EZ = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)

#: a table's headers, by its column count
TABLE_HEADERS = {4: ("t", "x", "z", "theta"), 7: ("t", "x", "y", "z", "roll", "pitch", "yaw")}
_COUNT = {4: "four", 7: "seven"}

# an elementary rotation at one instant: (unit axis in its parent frame, angle, rate,
# second rate), rad, rad/s, rad/s^2
_Turn = tuple[tuple[float, float, float], float, float, float]


class Motion:
    """Base class: a prescribed tank motion. Add motions with ``+`` to superpose them.

    A planar motion (``planar`` true, the default) gives :meth:`kinematics`, its pose
    (x, z, theta) and their rates; a 3D one sets ``planar = False`` and gives :meth:`parts`.
    """

    #: the motion stays in the world's x-z plane, rotating about y only
    planar: bool = True

    def kinematics(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A planar motion's pose (x, z, theta), its first and second time derivatives at
        time ``t`` (s)."""
        if not self.planar:
            raise ValueError(f"{self!r} leaves the world's x-z plane: it has no planar pose "
                             f"(x, z, theta); use tank_state or world_state")
        raise NotImplementedError

    def parts(self, t: float) -> tuple[list[float], list[float], list[float], list[_Turn]]:
        """At time t: the world position, velocity and acceleration of T's origin (lists of
        3 floats, m, m/s, m/s^2) and T's rotation as a list of elementary rotations
        ``(axis, theta, theta_dot, theta_ddot)``, R = R_1 R_2 ... (axes unit 3-tuples).
        By default from a planar motion's :meth:`kinematics`."""
        p, v, a = (np.asarray(x, float).tolist() for x in self.kinematics(t))
        return ([p[0], 0.0, p[1]], [v[0], 0.0, v[1]], [a[0], 0.0, a[1]],
                [(_EY, p[2], v[2], a[2])])

    def __add__(self, other: Motion) -> Motion:
        return MotionSum((self, other))

    def world_state(self, t: float) -> tuple[np.ndarray, ...]:
        """At time t, in the world's axes: T's origin's position (3,), T's orientation as a
        unit quaternion (qx, qy, qz, qw) (4,), the origin's velocity (3,), T's angular
        velocity (3,), the origin's acceleration (3,) and T's angular acceleration (3,)."""
        p, v, a, turns = self.parts(t)
        q, w, al = _compose(turns)
        return (np.array(p, float), np.array(q), np.array(v, float), np.array(w),
                np.array(a, float), np.array(al))

    def tank_state(self, t: float, gravity: float
                   ) -> tuple[TankKinematics, np.ndarray, np.ndarray]:
        """At time t: the tank's kinematics in T (velocity, omega, gravity), its classical
        acceleration in T (6,) (of T's origin, m/s^2, then the angular acceleration,
        rad/s^2) and its world pose (x, y, z, qx, qy, qz, qw) (7,), for gravity g (m/s^2)
        along -z."""
        if self.planar:
            return _planar_state(self.kinematics(t), gravity)
        p, v, a, turns = self.parts(t)
        (qx, qy, qz, qw), w, al = _compose(turns)
        rot = _matrix(qx, qy, qz, qw)
        # rows R^T u for u = v, omega, a, alpha: (u^T R)
        local = np.array((v, w, a, al), float) @ rot
        g = -float(gravity)
        kin = TankKinematics(local[0], local[1], g * rot[2], float(p[2]))
        return kin, local[2:].reshape(6), np.array((p[0], p[1], p[2], qx, qy, qz, qw), float)

    def describe(self) -> dict:
        """The motion in the scenario file's terms (a table gives its file and time span)."""
        return {"type": type(self).__name__}

    def check_span(self, duration: float, source: str = "") -> None:
        """InputError if a run of ``duration`` s goes past the motion's end (a table's last
        row); ``source`` names the table files in the message."""
        if duration > self.end_time + 1e-12:
            files = f" ({source})" if source else ""
            raise InputError(f"simulation.duration = {duration:g} s runs past the end of the "
                             f"motion table{files} at t = {self.end_time:g} s; shorten "
                             f"simulation.duration or extend the table")

    @property
    def shortest_period(self) -> float:
        """The shortest period of the motion's harmonic parts, s (inf if none)."""
        return math.inf

    @property
    def time_scale(self) -> float:
        """The shortest time over which the motion changes, s: a harmonic's period, a
        table's row spacing (inf for a tank at rest)."""
        return self.shortest_period

    @property
    def start_time(self) -> float:
        """First time at which the motion is defined, s (-inf for analytic motions)."""
        return -math.inf

    @property
    def end_time(self) -> float:
        """Last time at which the motion is defined, s (inf for analytic motions)."""
        return math.inf


def _planar_state(kinematics, gravity: float):
    """tank_state of a planar pose (x, z, theta), its rates and second rates."""
    pose, vel, acc = kinematics
    c, s = math.cos(pose[2]), math.sin(pose[2])
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # world from T
    kin = TankKinematics.from_world(rot, (pose[0], 0.0, pose[1]),
                                    (vel[0], 0.0, vel[1]), (0.0, vel[2], 0.0), gravity)
    a_lin = rot.T @ np.array([acc[0], 0.0, acc[1]])
    quat = (0.0, math.sin(0.5 * pose[2]), 0.0, math.cos(0.5 * pose[2]))
    return (kin, np.array([a_lin[0], a_lin[1], a_lin[2], 0.0, acc[2], 0.0]),
            np.array([pose[0], 0.0, pose[1], *quat]))


def _compose(turns: Sequence[_Turn]) -> tuple[tuple[float, ...], tuple[float, ...],
                                              tuple[float, ...]]:
    """The quaternion (x, y, z, w) of R = R_1 R_2 ... R_k and its exact world angular
    velocity and acceleration, by the recurrence of the module's docstring."""
    qx = qy = qz = 0.0
    qw = 1.0
    wx = wy = wz = 0.0
    ax = ay = az = 0.0
    for (a0, a1, a2), th, thd, thdd in turns:
        # u = P a: the axis in the world (v + w t + q x t, t = 2 q x v)
        tx = 2.0 * (qy * a2 - qz * a1)
        ty = 2.0 * (qz * a0 - qx * a2)
        tz = 2.0 * (qx * a1 - qy * a0)
        ux = a0 + qw * tx + (qy * tz - qz * ty)
        uy = a1 + qw * ty + (qz * tx - qx * tz)
        uz = a2 + qw * tz + (qx * ty - qy * tx)
        ax += ux * thdd + (wy * uz - wz * uy) * thd
        ay += uy * thdd + (wz * ux - wx * uz) * thd
        az += uz * thdd + (wx * uy - wy * ux) * thd
        wx += ux * thd
        wy += uy * thd
        wz += uz * thd
        # P <- P q_i (Hamilton product)
        h = 0.5 * th
        s, bw = math.sin(h), math.cos(h)
        bx, by, bz = s * a0, s * a1, s * a2
        qx, qy, qz, qw = (qw * bx + qx * bw + qy * bz - qz * by,
                          qw * by - qx * bz + qy * bw + qz * bx,
                          qw * bz + qx * by - qy * bx + qz * bw,
                          qw * bw - qx * bx - qy * by - qz * bz)
    return (qx, qy, qz, qw), (wx, wy, wz), (ax, ay, az)


def _matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """The rotation matrix of the unit quaternion (x, y, z, w)."""
    return np.array([
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
        [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
        [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)]])


def _unit(key: str, value, what: str) -> tuple[float, float, float]:
    """A nonzero 3-vector, normalised."""
    v = checks.vector(key, value, 3, what=what)
    n = float(np.linalg.norm(v))
    if not n > 0.0 or not math.isfinite(n):
        raise InputError(f"{key} must be a nonzero vector [x, y, z] ({what}), got "
                         f"{list(value)!r}")
    return (float(v[0] / n), float(v[1] / n), float(v[2] / n))


def _harmonic_checks(obj, unit: str) -> None:
    object.__setattr__(obj, "period", checks.positive("motion.period", obj.period, "s"))
    object.__setattr__(obj, "amplitude",
                       checks.number("motion.amplitude", obj.amplitude, units=unit))
    object.__setattr__(obj, "phase", checks.number("motion.phase", obj.phase, units="rad"))


def _sine(amplitude: float, period: float, phase: float, t: float) -> tuple[float, ...]:
    """amplitude sin(w t + phase), its first and second derivatives (w = 2 pi / period)."""
    w = 2.0 * math.pi / period
    arg = w * t + phase
    s = math.sin(arg)
    return amplitude * s, amplitude * w * math.cos(arg), -amplitude * w * w * s


@dataclass(frozen=True)
class Still(Motion):
    """The tank at rest at a fixed planar pose (x, z, theta)."""

    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def kinematics(self, t):
        z = np.zeros(3)
        return np.asarray(self.pose, float), z, z.copy()

    def parts(self, t):
        x, z, th = (float(v) for v in self.pose)
        return [x, 0.0, z], [0.0] * 3, [0.0] * 3, [(_EY, th, 0.0, 0.0)]

    def describe(self) -> dict:
        return {"type": "none", "pose": list(self.pose)}


@dataclass(frozen=True)
class Harmonic(Motion):
    """``amplitude * sin(2 pi t / period + phase)`` along one planar axis.

    Attributes:
        axis: "sway" (world x, m), "heave" (world z, m) or "pitch" (rotation about y, rad).
        amplitude: m for sway and heave, rad for pitch.
        period: s, > 0.
        phase: rad.
    """

    axis: str
    amplitude: float
    period: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        checks.choice("motion.type", self.axis, tuple(_AXES))
        _harmonic_checks(self, "rad" if self.axis == "pitch" else "m")
        if self.axis == "pitch" and abs(self.amplitude) >= math.pi / 2:
            raise InputError(
                f"motion.amplitude for pitch must be in (-pi/2, pi/2) rad, got {self.amplitude}"
            )

    def kinematics(self, t):
        w = 2.0 * math.pi / self.period
        arg = w * t + self.phase
        out = [np.zeros(3) for _ in range(3)]
        i = _AXES[self.axis]
        out[0][i] = self.amplitude * math.sin(arg)
        out[1][i] = self.amplitude * w * math.cos(arg)
        out[2][i] = -self.amplitude * w * w * math.sin(arg)
        return out[0], out[1], out[2]

    def parts(self, t):
        x, v, a = _sine(self.amplitude, self.period, self.phase, t)
        if self.axis == "pitch":
            return [0.0] * 3, [0.0] * 3, [0.0] * 3, [(_EY, x, v, a)]
        i = 0 if self.axis == "sway" else 2
        p, vel, acc = [0.0] * 3, [0.0] * 3, [0.0] * 3
        p[i], vel[i], acc[i] = x, v, a
        return p, vel, acc, []

    def describe(self) -> dict:
        return {"type": self.axis, "amplitude": self.amplitude, "period": self.period,
                "phase": self.phase}

    @property
    def shortest_period(self) -> float:
        return self.period


def sway(amplitude: float, period: float, phase: float = 0.0) -> Harmonic:
    """Horizontal harmonic motion x(t) = A sin(2 pi t / T + phase), A in m."""
    return Harmonic("sway", amplitude, period, phase)


def heave(amplitude: float, period: float, phase: float = 0.0) -> Harmonic:
    """Vertical harmonic motion z(t) = A sin(2 pi t / T + phase), A in m."""
    return Harmonic("heave", amplitude, period, phase)


def pitch(amplitude: float, period: float, phase: float = 0.0) -> Harmonic:
    """Harmonic rotation about y: theta(t) = A sin(2 pi t / T + phase), A in rad."""
    return Harmonic("pitch", amplitude, period, phase)


@dataclass(frozen=True)
class Translation(Motion):
    """Harmonic translation p(t) = amplitude sin(2 pi t / period + phase) * direction.

    Attributes:
        amplitude: m (a finite number).
        period: s, > 0.
        phase: rad.
        direction: the direction in the world, [x, y, z], nonzero; stored normalised.
    """

    amplitude: float
    period: float
    phase: float = 0.0
    direction: tuple[float, float, float] = _EX

    def __post_init__(self) -> None:
        _harmonic_checks(self, "m")
        object.__setattr__(self, "direction", _unit(
            "motion.direction", self.direction, "the direction of the translation in the "
            "world, normalised"))
        object.__setattr__(self, "planar", self.direction[1] == 0.0)

    def kinematics(self, t):
        if not self.planar:
            return super().kinematics(t)
        x, v, a = _sine(self.amplitude, self.period, self.phase, t)
        out = [np.zeros(3) for _ in range(3)]
        for i, d in ((0, self.direction[0]), (1, self.direction[2])):
            if d != 0.0:
                out[0][i], out[1][i], out[2][i] = x * d, v * d, a * d
        return out[0], out[1], out[2]

    def parts(self, t):
        x, v, a = _sine(self.amplitude, self.period, self.phase, t)
        d = self.direction
        return ([x * d[0], x * d[1], x * d[2]], [v * d[0], v * d[1], v * d[2]],
                [a * d[0], a * d[1], a * d[2]], [])

    def describe(self) -> dict:
        return {"type": "translation", "amplitude": self.amplitude, "period": self.period,
                "phase": self.phase, "direction": list(self.direction)}

    @property
    def shortest_period(self) -> float:
        return self.period


@dataclass(frozen=True)
class Rotation(Motion):
    """Harmonic rotation of T about an axis of the world through T's origin, by
    theta(t) = amplitude sin(2 pi t / period + phase) (right-handed about ``axis``).

    Attributes:
        amplitude: rad (a finite number; the tilt it gives must keep the liquid on the
            bottom, which the run checks).
        period: s, > 0.
        phase: rad.
        axis: the axis's direction in the world, [x, y, z], nonzero; stored normalised.
            (0, 1, 0) is :func:`pitch`.
    """

    amplitude: float
    period: float
    phase: float = 0.0
    axis: tuple[float, float, float] = _EY

    def __post_init__(self) -> None:
        _harmonic_checks(self, "rad")
        object.__setattr__(self, "axis", _unit(
            "motion.axis", self.axis, "the rotation axis in the world, through the tank "
            "frame's origin, normalised"))
        object.__setattr__(self, "planar", self.axis[0] == 0.0 and self.axis[2] == 0.0)

    def kinematics(self, t):
        if not self.planar:
            return super().kinematics(t)
        x, v, a = _sine(self.amplitude, self.period, self.phase, t)
        sign = self.axis[1]  # +1 or -1
        return (np.array([0.0, 0.0, x * sign]), np.array([0.0, 0.0, v * sign]),
                np.array([0.0, 0.0, a * sign]))

    def parts(self, t):
        x, v, a = _sine(self.amplitude, self.period, self.phase, t)
        return [0.0] * 3, [0.0] * 3, [0.0] * 3, [(self.axis, x, v, a)]

    def describe(self) -> dict:
        return {"type": "rotation", "amplitude": self.amplitude, "period": self.period,
                "phase": self.phase, "axis": list(self.axis)}

    @property
    def shortest_period(self) -> float:
        return self.period


@dataclass(frozen=True)
class MotionSum(Motion):
    """Superposition of motions: translations add; rotations compose in the order of the
    terms, R = R_1 R_2 ... (for planar terms: poses, velocities and accelerations add)."""

    terms: tuple[Motion, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        object.__setattr__(self, "planar", all(m.planar for m in self.terms))

    def kinematics(self, t):
        if not self.planar:
            return super().kinematics(t)
        acc = [np.zeros(3), np.zeros(3), np.zeros(3)]
        for term in self.terms:
            for a, b in zip(acc, term.kinematics(t), strict=True):
                a += b
        return acc[0], acc[1], acc[2]

    def parts(self, t):
        p, v, a, turns = [0.0] * 3, [0.0] * 3, [0.0] * 3, []
        for term in self.terms:
            tp, tv, ta, tt = term.parts(t)
            for i in range(3):
                p[i] += tp[i]
                v[i] += tv[i]
                a[i] += ta[i]
            turns.extend(tt)
        return p, v, a, turns

    def __add__(self, other: Motion) -> Motion:
        return MotionSum((*self.terms, other))

    def describe(self) -> dict:
        return {"type": "sum", "components": [m.describe() for m in self.terms]}

    @property
    def shortest_period(self) -> float:
        return min((m.shortest_period for m in self.terms), default=math.inf)

    @property
    def time_scale(self) -> float:
        return min((m.time_scale for m in self.terms), default=math.inf)

    @property
    def start_time(self) -> float:
        return max((m.start_time for m in self.terms), default=-math.inf)

    @property
    def end_time(self) -> float:
        return min((m.end_time for m in self.terms), default=math.inf)


class TableMotion(Motion):
    """Tabulated pose, interpolated by a C2 cubic spline.

    Either planar, columns (t, x, z, theta), or 3D, columns (t, x, y, z, roll, pitch, yaw):
    the world position of T's origin (m) and its orientation R = Rz(yaw) Ry(pitch) Rx(roll)
    (rad; fixed axes: roll about world x, then pitch about world y, then yaw about world z).
    The angles are splined; the angular velocity and acceleration follow from them exactly.
    The spline has continuous acceleration, which the liquid's wall condition needs; its end
    conditions are "clamped" at zero velocity when ``clamped`` is true (a table that starts
    and ends at rest), "not-a-knot" otherwise. Outside the table the tank holds its end pose,
    at rest.

    Args:
        t: sample times, s, shape (K,), strictly increasing, K >= 4.
        poses: shape (K, 3): x, z, theta; or (K, 6): x, y, z, roll, pitch, yaw.
    """

    def __init__(self, t: Sequence[float], poses: np.ndarray, clamped: bool = False,
                 source: str = "motion.file"):
        t = np.asarray(t, float)
        poses = np.asarray(poses, float)
        if t.ndim != 1 or poses.ndim != 2 or poses.shape[0] != t.size \
                or poses.shape[1] + 1 not in TABLE_HEADERS:
            raise InputError(f"{source}: need columns {_headers_text()}; got times of shape "
                             f"{t.shape} and poses of shape {poses.shape}")
        if t.size < 4:
            raise InputError(f"{source}: need at least 4 rows, got {t.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(poses))):
            raise InputError(f"{source}: all values must be finite numbers")
        if np.any(np.diff(t) <= 0):
            raise InputError(f"{source}: column t must be strictly increasing")
        self.columns = TABLE_HEADERS[poses.shape[1] + 1]
        self.planar = poses.shape[1] == 3
        if self.planar and np.any(np.abs(poses[:, 2]) >= math.pi / 2):
            raise InputError(f"{source}: theta must stay in (-pi/2, pi/2) rad")
        # imported here, not at the top (start-up): only a table motion needs
        # scipy.interpolate, 0.15 s beyond what a run needs of scipy
        from scipy.interpolate import CubicSpline

        bc = "clamped" if clamped else "not-a-knot"
        self._spline = CubicSpline(t, poses, axis=0, bc_type=bc)
        self.t0, self.t1 = float(t[0]), float(t[-1])
        self._spacing = float(np.min(np.diff(t)))
        self.clamped, self.source = bool(clamped), source
        # the spline as plain floats, evaluated by Horner's rule in parts() (the 3D path):
        # three CubicSpline calls cost ~ 30 us, and tank_state runs 4 times a step
        self._knots = t.tolist()
        c = self._spline.c  # (4, K - 1, columns)
        self._coef = [[tuple(c[:, i, j].tolist()) for j in range(c.shape[2])]
                      for i in range(c.shape[1])]

    @classmethod
    def from_csv(cls, path: str | Path, clamped: bool = False) -> TableMotion:
        """Read a CSV with a header row ``t,x,z,theta`` or ``t,x,y,z,roll,pitch,yaw`` (SI
        units: s, m, rad; '#' starts a comment)."""
        path = Path(path)
        key = f"motion.file ({path})"
        try:
            with open(path, encoding="utf-8") as f:
                lines = [ln.split("#", 1)[0].strip() for ln in f]
        except OSError as e:
            raise InputError(f"{key}: cannot read the table: {e.strerror}") from None
        except UnicodeDecodeError:
            raise InputError(f"{key}: cannot read the table: it is not UTF-8 text") from None
        lines = [ln for ln in lines if ln]
        if not lines:
            raise InputError(f"{key}: the table is empty")
        header = tuple(h.strip().lower() for h in lines[0].split(","))
        if header not in TABLE_HEADERS.values():
            count = (f" (it has {len(header)} columns)"
                     if len(header) not in TABLE_HEADERS else "")
            raise InputError(f"{key}: the first row must be the header {_headers_text()}; "
                             f"got {lines[0]!r}{count}")
        n = len(header)
        rows = []
        for i, ln in enumerate(lines[1:], start=2):
            try:
                rows.append([float(v) for v in ln.split(",")])
            except ValueError:
                raise InputError(f"{key}: row {i} is not {_COUNT[n]} numbers "
                                 f"({','.join(header)}): {ln!r}") from None
            if len(rows[-1]) != n:
                raise InputError(f"{key}: row {i} has {len(rows[-1])} values, expected {n} "
                                 f"(the header's columns {','.join(header)})")
        data = np.array(rows, float).reshape(-1, n)
        return cls(data[:, 0], data[:, 1:], clamped=clamped, source=key)

    def _evaluate(self, t):
        s = self._spline
        if t < self.t0 or t > self.t1:
            z = np.zeros(s.c.shape[2])
            return s(min(max(t, self.t0), self.t1)), z, z.copy()
        return s(t), s(t, 1), s(t, 2)

    def kinematics(self, t):
        if not self.planar:
            return super().kinematics(t)
        return self._evaluate(t)

    def _horner(self, t: float) -> tuple[list[float], list[float], list[float]]:
        """The spline's value, first and second derivatives at t (as lists)."""
        knots = self._knots
        if t < self.t0 or t > self.t1:
            t = min(max(t, self.t0), self.t1)
            p = self._horner(t)[0]
            return p, [0.0] * len(p), [0.0] * len(p)
        i = min(max(bisect.bisect_right(knots, t) - 1, 0), len(knots) - 2)
        d = t - knots[i]
        p, v, a = [], [], []
        for c0, c1, c2, c3 in self._coef[i]:
            p.append(((c0 * d + c1) * d + c2) * d + c3)
            v.append((3.0 * c0 * d + 2.0 * c1) * d + c2)
            a.append(6.0 * c0 * d + 2.0 * c1)
        return p, v, a

    def parts(self, t):
        p, v, a = self._horner(t)
        if self.planar:
            return ([p[0], 0.0, p[1]], [v[0], 0.0, v[1]], [a[0], 0.0, a[1]],
                    [(_EY, p[2], v[2], a[2])])
        return (p[:3], v[:3], a[:3],
                [(_EZ, p[5], v[5], a[5]), (_EY, p[4], v[4], a[4]), (_EX, p[3], v[3], a[3])])

    def describe(self) -> dict:
        return {"type": "table", "columns": ",".join(self.columns), "t_start": self.t0,
                "t_end": self.t1, "clamped": self.clamped}

    def __repr__(self) -> str:
        return (f"TableMotion({self.source}, columns {','.join(self.columns)}, t from "
                f"{self.t0:g} to {self.t1:g} s{', clamped' if self.clamped else ''})")

    @property
    def time_scale(self) -> float:
        return self._spacing

    @property
    def start_time(self) -> float:
        return self.t0

    @property
    def end_time(self) -> float:
        return self.t1


def _headers_text() -> str:
    return " or ".join(f"{','.join(h)} ({len(h)} columns)" for h in TABLE_HEADERS.values())
