"""Prescribed in-plane motions of the tank: harmonic sway, heave and pitch, sums, tables.

A motion gives the pose of the tank frame T in the world's x-z plane as
``(x, z, theta)``: the world position of T's origin (m) and T's rotation about the world
y axis (rad, right-handed: a positive theta turns T's x axis towards -z, so the right wall
goes down). ``kinematics(t)`` returns pose, velocity and acceleration, each of shape (3,).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from . import checks
from .errors import InputError
from .liquid.base import TankKinematics

_AXES = {"sway": 0, "heave": 1, "pitch": 2}


class Motion:
    """Base class: a prescribed tank motion. Add motions with ``+`` to superpose them."""

    def kinematics(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pose (x, z, theta), its first and second time derivatives at time ``t`` (s)."""
        raise NotImplementedError

    def __add__(self, other: Motion) -> Motion:
        return MotionSum((self, other))

    def tank_state(self, t: float, gravity: float
                   ) -> tuple[TankKinematics, np.ndarray, np.ndarray]:
        """At time t: the tank's kinematics in T, its classical acceleration in T (6,) and
        its world pose (x, y, z, qx, qy, qz, qw) (7,), for gravity g (m/s^2) along -z."""
        pose, vel, acc = self.kinematics(t)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # world from T
        kin = TankKinematics.from_world(rot, (pose[0], 0.0, pose[1]),
                                        (vel[0], 0.0, vel[1]), (0.0, vel[2], 0.0), gravity)
        a_lin = rot.T @ np.array([acc[0], 0.0, acc[1]])
        quat = (0.0, math.sin(0.5 * pose[2]), 0.0, math.cos(0.5 * pose[2]))
        return (kin, np.array([a_lin[0], a_lin[1], a_lin[2], 0.0, acc[2], 0.0]),
                np.array([pose[0], 0.0, pose[1], *quat]))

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


@dataclass(frozen=True)
class Still(Motion):
    """The tank at rest at a fixed pose (x, z, theta)."""

    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def kinematics(self, t):
        z = np.zeros(3)
        return np.asarray(self.pose, float), z, z.copy()


@dataclass(frozen=True)
class Harmonic(Motion):
    """``amplitude * sin(2 pi t / period + phase)`` along one axis.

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
        object.__setattr__(self, "period", checks.positive("motion.period", self.period, "s"))
        unit = "rad" if self.axis == "pitch" else "m"
        object.__setattr__(self, "amplitude",
                           checks.number("motion.amplitude", self.amplitude, units=unit))
        object.__setattr__(self, "phase", checks.number("motion.phase", self.phase,
                                                        units="rad"))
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
class MotionSum(Motion):
    """Superposition of motions: poses, velocities and accelerations add."""

    terms: tuple[Motion, ...] = field(default_factory=tuple)

    def kinematics(self, t):
        acc = [np.zeros(3), np.zeros(3), np.zeros(3)]
        for term in self.terms:
            for a, b in zip(acc, term.kinematics(t), strict=True):
                a += b
        return acc[0], acc[1], acc[2]

    def __add__(self, other: Motion) -> Motion:
        return MotionSum((*self.terms, other))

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
    """Tabulated pose (t, x, z, theta), interpolated by a C2 cubic spline.

    The spline has continuous acceleration, which the liquid's wall condition needs; its end
    conditions are "clamped" at zero velocity when ``clamped`` is true (a table that starts
    and ends at rest), "not-a-knot" otherwise.

    Args:
        t: sample times, s, shape (K,), strictly increasing, K >= 4.
        poses: shape (K, 3): x (m), z (m), theta (rad) of T in the world.
    """

    def __init__(self, t: Sequence[float], poses: np.ndarray, clamped: bool = False,
                 source: str = "motion.file"):
        t = np.asarray(t, float)
        poses = np.asarray(poses, float)
        if t.ndim != 1 or poses.shape != (t.size, 3):
            raise InputError(f"{source}: need columns t, x, z, theta; got shape {poses.shape}")
        if t.size < 4:
            raise InputError(f"{source}: need at least 4 rows, got {t.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(poses))):
            raise InputError(f"{source}: all values must be finite numbers")
        if np.any(np.diff(t) <= 0):
            raise InputError(f"{source}: column t must be strictly increasing")
        if np.any(np.abs(poses[:, 2]) >= math.pi / 2):
            raise InputError(f"{source}: theta must stay in (-pi/2, pi/2) rad")
        bc = "clamped" if clamped else "not-a-knot"
        self._spline = CubicSpline(t, poses, axis=0, bc_type=bc)
        self.t0, self.t1 = float(t[0]), float(t[-1])
        self._spacing = float(np.min(np.diff(t)))

    @classmethod
    def from_csv(cls, path: str | Path, clamped: bool = False) -> TableMotion:
        """Read a CSV with a header row ``t,x,z,theta`` (SI units; '#' starts a comment)."""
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
        header = [h.strip().lower() for h in lines[0].split(",")]
        if header != ["t", "x", "z", "theta"]:
            raise InputError(f"{key}: the first row must be the header t,x,z,theta; "
                             f"got {lines[0]!r}")
        rows = []
        for i, ln in enumerate(lines[1:], start=2):
            try:
                rows.append([float(v) for v in ln.split(",")])
            except ValueError:
                raise InputError(f"{key}: row {i} is not four numbers: {ln!r}") from None
            if len(rows[-1]) != 4:
                raise InputError(f"{key}: row {i} has {len(rows[-1])} values, expected 4")
        data = np.array(rows, float).reshape(-1, 4)
        return cls(data[:, 0], data[:, 1:], clamped=clamped, source=key)

    def kinematics(self, t):
        s = self._spline
        if t < self.t0 or t > self.t1:
            # outside the table the tank holds its end pose, at rest
            z = np.zeros(3)
            return s(min(max(t, self.t0), self.t1)), z, z.copy()
        return s(t), s(t, 1), s(t, 2)

    @property
    def time_scale(self) -> float:
        return self._spacing

    @property
    def start_time(self) -> float:
        return self.t0

    @property
    def end_time(self) -> float:
        return self.t1
