"""Joint torque sources: none, constant, a callable, PD with gravity compensation and
computed torque; and the joint-space references they follow (a held position, minimum-jerk
waypoints).

A controller is an object with ``torque(t, q, v, model, data) -> tau`` (shape (nv,), N or
N m). A controller that follows a reference exposes it as the public attribute
``reference``: a callable t -> (q_ref, v_ref, a_ref) (or (q_ref, v_ref)), shapes (nv,), in
m or rad, m/s or rad/s, m/s^2 or rad/s^2; ``None`` when there is nothing to follow. The run
loop reads ``getattr(controller, "reference", None)`` to report the tracking error and to
store q_ref.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .tank import InputError


class Controller:
    """Joint torques tau(t, q, v), shape (nv,), in N or N m."""

    def torque(self, t: float, q: np.ndarray, v: np.ndarray, model: pin.Model,
               data: pin.Data) -> np.ndarray:
        raise NotImplementedError


@dataclass(frozen=True)
class NoTorque(Controller):
    """No actuation: the structure is passive."""

    def torque(self, t, q, v, model, data):
        return np.zeros(model.nv)


@dataclass(frozen=True)
class ConstantTorque(Controller):
    """A constant torque vector, shape (nv,)."""

    tau: tuple[float, ...]

    def torque(self, t, q, v, model, data):
        tau = np.asarray(self.tau, float)
        if tau.shape != (model.nv,):
            raise InputError(f"controller.torque must have {model.nv} values, got {tau.size}")
        return tau


@dataclass(frozen=True)
class CallableTorque(Controller):
    """``fn(t, q, v, state)`` returning the torques; ``state`` is a dict the callable may use."""

    fn: Callable
    state: dict | None = None

    def torque(self, t, q, v, model, data):
        tau = np.asarray(self.fn(t, q, v, self.state if self.state is not None else {}), float)
        if tau.shape != (model.nv,):
            raise InputError(f"the torque callable must return {model.nv} values, "
                             f"got shape {tau.shape}")
        return tau


# ---------------------------------------------------------------------------- references
def minimum_jerk_profile(tau):
    """The minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau in [0, 1].

    Returns (s, ds/dtau, d2s/dtau2), same shape as ``tau``; s goes from 0 to 1 with zero
    first and second derivatives at both ends. Peaks: ds/dtau = 15/8 at tau = 1/2,
    |d2s/dtau2| = 10/sqrt(3) at tau = (3 -+ sqrt(3))/6.
    """
    tau = np.asarray(tau, float)
    t2 = tau * tau
    u = 1.0 - tau
    return (t2 * tau * (10.0 + tau * (6.0 * tau - 15.0)), 30.0 * t2 * u * u,
            60.0 * tau * u * (1.0 - 2.0 * tau))


@dataclass(frozen=True)
class Waypoint:
    """One point of a joint-space path.

    Attributes:
        q: joint positions to reach, shape (nv,), m or rad.
        duration: time to move there from the previous point, s, > 0.
        pause: rest at this point before the next segment starts, s, >= 0.
    """

    q: tuple[float, ...]
    duration: float
    pause: float = 0.0

    def __post_init__(self) -> None:
        q = np.atleast_1d(np.asarray(self.q, float))
        if q.ndim != 1 or not np.all(np.isfinite(q)):
            raise InputError(f"waypoint q must be a list of finite numbers, got {self.q!r}")
        object.__setattr__(self, "q", tuple(float(x) for x in q))
        d = _float(self.duration, "waypoint duration")
        if not (math.isfinite(d) and d > 0.0):
            raise InputError(f"waypoint duration must be > 0 s, got {self.duration!r}")
        p = _float(self.pause, "waypoint pause")
        if not (math.isfinite(p) and p >= 0.0):
            raise InputError(f"waypoint pause must be >= 0 s, got {self.pause!r}")
        object.__setattr__(self, "duration", d)
        object.__setattr__(self, "pause", p)


def _frozen_vector(value, what: str) -> np.ndarray:
    """``value`` as a read-only 1-D float array of finite numbers, or an InputError."""
    try:
        v = np.atleast_1d(np.asarray(value, float))
    except (TypeError, ValueError):
        v = np.array([np.nan])
    if v.ndim != 1 or not np.all(np.isfinite(v)):
        raise InputError(f"{what} must be a list of finite numbers, got {value!r}")
    v.setflags(write=False)
    return v


def _float(v, what: str) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, got {v!r}") from None


@dataclass(frozen=True, eq=False)
class MinimumJerk:
    """Joint-space waypoints joined by minimum-jerk segments.

    Segment k moves from the previous point p_{k-1} (p_0 = ``start``) to waypoint k in
    its ``duration`` T_k as q = p_{k-1} + (p_k - p_{k-1}) s((t - t_k) / T_k), s the
    :func:`minimum_jerk_profile`, so velocity and acceleration are zero at every waypoint
    and the reference is C2 throughout; then it rests there for the waypoint's ``pause``.
    Before t = 0 the reference is ``start``; after the last segment, the last point.

    Args:
        start: joint positions at t = 0, shape (nv,), m or rad (a scenario uses q0).
        waypoints: :class:`Waypoint` objects, or tuples (q, duration[, pause]) or dicts
            with the keys q, duration and pause (s); at least one.

    Calling it: ``traj(t)`` with t in s, a float or an array of shape (T,), returns
    (q_ref, v_ref, a_ref), each of shape (nv,) (or (T, nv)), in m or rad, per s, per s^2.
    """

    start: np.ndarray
    waypoints: tuple[Waypoint, ...]
    _seg: tuple = field(init=False, repr=False)
    _begin: list = field(init=False, repr=False)
    _dur: list = field(init=False, repr=False)

    def __post_init__(self) -> None:
        start = _frozen_vector(self.start, "the trajectory's start")
        object.__setattr__(self, "start", start)
        wps = []
        for i, w in enumerate(self.waypoints if isinstance(self.waypoints, Iterable) else ()):
            if isinstance(w, dict):
                w = Waypoint(**w)
            elif not isinstance(w, Waypoint):
                w = Waypoint(*w)
            if len(w.q) != start.size:
                raise InputError(f"waypoints[{i}].q has {len(w.q)} values; the start has "
                                 f"{start.size} (one per joint)")
            wps.append(w)
        if not wps:
            raise InputError("a minimum-jerk trajectory needs at least one waypoint")
        object.__setattr__(self, "waypoints", tuple(wps))
        ends = np.array([start] + [w.q for w in wps])          # (K + 1, nv)
        dur = np.array([w.duration for w in wps])
        pause = np.array([w.pause for w in wps])
        begin = np.concatenate([[0.0], np.cumsum(dur + pause)[:-1]])
        object.__setattr__(self, "_seg", (begin, dur, ends[:-1], ends[1:],
                                          np.diff(ends, axis=0)))
        object.__setattr__(self, "_begin", begin.tolist())
        object.__setattr__(self, "_dur", dur.tolist())

    @property
    def nv(self) -> int:
        return self.start.size

    @property
    def arrival_times(self) -> tuple[float, ...]:
        """Time each waypoint is reached, s."""
        begin, dur = self._seg[:2]
        return tuple(float(x) for x in begin + dur)

    @property
    def end_time(self) -> float:
        """End of the schedule, s: arrival at the last waypoint plus its pause. From then on
        (from the arrival, in fact) the reference holds the last point."""
        w = self.waypoints[-1]
        return self.arrival_times[-1] + w.pause

    def __call__(self, t):
        # q = (1 - s) p0 + s p1: exactly p0 and p1 at the segment's ends
        begin, dur, p0, p1, dq = self._seg
        if isinstance(t, (float, int)):  # the run loop's case: a scalar path, ~4x faster
            k = bisect.bisect_right(self._begin, t) - 1
            if k < 0:
                z = np.zeros(self.start.size)
                return self.start.copy(), z, z.copy()
            d = self._dur[k]
            tau = min(max((t - self._begin[k]) / d, 0.0), 1.0)
            u = 1.0 - tau
            s = tau * tau * tau * (10.0 + tau * (6.0 * tau - 15.0))
            ds = 30.0 * tau * tau * u * u / d
            dds = 60.0 * tau * u * (1.0 - 2.0 * tau) / (d * d)
            step = dq[k]
            return (1.0 - s) * p0[k] + s * p1[k], ds * step, dds * step
        t = np.asarray(t, float)
        k = np.searchsorted(begin, t, side="right") - 1
        kk = np.maximum(k, 0)
        tau = np.where(k < 0, 0.0, np.clip((t - begin[kk]) / dur[kk], 0.0, 1.0))
        s, ds, dds = minimum_jerk_profile(tau)
        inv = 1.0 / dur[kk]
        step = dq[kk]
        s = s[..., None]
        return ((1.0 - s) * p0[kk] + s * p1[kk], step * (ds * inv)[..., None],
                step * (dds * inv * inv)[..., None])

    def __repr__(self) -> str:
        pts = ", ".join(f"({list(w.q)}, {w.duration:g}" + (f", {w.pause:g})" if w.pause else ")")
                        for w in self.waypoints)
        return f"MinimumJerk(start={self.start.tolist()}, waypoints=[{pts}])"


@dataclass(frozen=True, eq=False)
class Hold:
    """A constant reference: q_ref = q (shape (nv,), m or rad), v_ref = a_ref = 0."""

    q: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", _frozen_vector(self.q, "the held position"))

    def __call__(self, t):
        z = np.zeros_like(self.q)
        return self.q, z, z

    def __repr__(self) -> str:
        return f"Hold({self.q.tolist()})"


def _reference_of(reference, hold):
    if reference is not None and hold is not None:
        raise InputError("give the controller a reference or a position to hold, not both")
    if hold is not None:
        return Hold(hold)
    if reference is not None and not callable(reference):
        raise InputError(f"the controller's reference must be a callable t -> (q, v[, a]), "
                         f"got {reference!r}")
    return reference


def _evaluate(reference, t: float, q: np.ndarray, nv: int):
    """(q_ref, v_ref, a_ref) of ``reference`` at t, shapes (nv,); a_ref = 0 for a 2-tuple,
    and q_ref = q, v_ref = a_ref = 0 without a reference."""
    if reference is None:
        z = np.zeros(nv)
        return q, z, z
    out = reference(t)
    if len(out) == 2:
        q_ref, v_ref = out
        a_ref = np.zeros(nv)
    elif len(out) == 3:
        q_ref, v_ref, a_ref = out
    else:
        raise InputError(f"the controller's reference must return (q, v) or (q, v, a), got "
                         f"{len(out)} values")
    q_ref, v_ref, a_ref = (np.asarray(x, float) for x in (q_ref, v_ref, a_ref))
    for name, x in (("q", q_ref), ("v", v_ref), ("a", a_ref)):
        if x.shape != (nv,):
            raise InputError(f"the controller's reference returned {name} of shape {x.shape}; "
                             f"the structure has {nv} joints")
    return q_ref, v_ref, a_ref


def _gains(kp, kd, what: str):
    out = []
    for key, g in (("kp", kp), ("kd", kd)):
        g = np.atleast_1d(np.asarray(g, float))
        if g.ndim != 1 or not np.all(np.isfinite(g)) or np.any(g < 0):
            raise InputError(f"controller gains kp and kd must be finite and >= 0 ({what}), "
                             f"got {key} = {g.tolist()}")
        out.append(g)
    return out


def _check_size(gains, nv: int) -> None:
    for key, g in zip(("kp", "kd"), gains, strict=True):
        if g.size not in (1, nv):
            raise InputError(f"controller.{key} must have 1 or {nv} values (one per joint), "
                             f"got {g.size}")


class JointPD(Controller):
    """Joint PD with gravity compensation tracking q_ref(t):

        tau = Kp (q_ref - q) + Kd (v_ref - v) + g(q)

    Args:
        kp, kd: gains per joint (N m/rad or N/m, N m s/rad or N s/m), shape (nv,) or scalars,
            >= 0.
        reference: callable t -> (q_ref, v_ref) or (q_ref, v_ref, a_ref) (a_ref is ignored),
            e.g. a :class:`MinimumJerk`.
        hold: joint positions to hold, shape (nv,), instead of a reference (it becomes the
            reference ``Hold(hold)``). With neither, q_ref = q and v_ref = 0 (a damper).

    Attributes:
        reference: the callable followed (None with neither reference nor hold).
    """

    def __init__(self, kp, kd, reference: Callable | None = None,
                 hold: Sequence[float] | None = None):
        self.kp, self.kd = _gains(kp, kd, "N m/rad, N m s/rad")
        self.reference = _reference_of(reference, hold)

    def torque(self, t, q, v, model, data):
        _check_size((self.kp, self.kd), model.nv)
        q_ref, v_ref, _ = _evaluate(self.reference, t, q, model.nv)
        gravity = pin.computeGeneralizedGravity(model, data, q)
        return self.kp * (q_ref - q) + self.kd * (v_ref - v) + gravity

    def __repr__(self) -> str:
        return (f"JointPD(kp={self.kp.tolist()}, kd={self.kd.tolist()}, "
                f"reference={self.reference!r})")


class ComputedTorque(Controller):
    """Computed torque (inverse dynamics) tracking q_ref(t):

        tau = M(q) (a_ref + Kp (q_ref - q) + Kd (v_ref - v)) + b(q, v)

    M the joint-space mass matrix and b the Coriolis, centrifugal and gravity terms, of
    ``model`` (Pinocchio's RNEA). With an exact model the tracking error e = q_ref - q obeys
    e'' + Kd e' + Kp e = 0 joint by joint. The joints' passive springs, dampers and friction
    and the liquid's loads (beyond a rigid payload in ``model``) are not compensated.

    Args:
        kp: stiffness gains, 1/s^2, shape (nv,) or a scalar, >= 0 (Kp = omega^2).
        kd: damping gains, 1/s, shape (nv,) or a scalar, >= 0 (Kd = 2 zeta omega).
        reference: callable t -> (q_ref, v_ref, a_ref) (or (q_ref, v_ref), a_ref = 0), e.g.
            a :class:`MinimumJerk`.
        hold: joint positions to hold, shape (nv,), instead of a reference.
        model: the Pinocchio model the controller believes in, e.g. :func:`payload_model`
            (the structure with the still liquid as a rigid payload); None uses the model it
            is called with (the structure's, without the liquid). Its gravity is set to that
            of the model it is called with (the simulation's) at every call.

    Attributes:
        reference: the callable followed (None with neither reference nor hold).
        model: as given.
    """

    def __init__(self, kp, kd, reference: Callable | None = None,
                 hold: Sequence[float] | None = None, model: pin.Model | None = None):
        self.kp, self.kd = _gains(kp, kd, "1/s^2, 1/s")
        self.reference = _reference_of(reference, hold)
        if model is not None and not isinstance(model, pin.Model):
            raise InputError(f"ComputedTorque's model must be a pinocchio.Model, got "
                             f"{type(model).__name__}")
        self.model = model
        self._own = None if model is None else model.createData()
        self._cache: tuple | None = None  # (structure model, its data for this controller)

    def _model_data(self, model: pin.Model):
        if self.model is not None:
            if self.model.nv != model.nv or self.model.nq != model.nq:
                raise InputError(f"the computed-torque controller's model has nv = "
                                 f"{self.model.nv}; the structure has {model.nv}")
            self.model.gravity = model.gravity
            return self.model, self._own
        if self._cache is None or self._cache[0] is not model:
            self._cache = (model, model.createData())  # never disturb the caller's data
        return self._cache

    def torque(self, t, q, v, model, data):
        _check_size((self.kp, self.kd), model.nv)
        q_ref, v_ref, a_ref = _evaluate(self.reference, t, q, model.nv)
        m, d = self._model_data(model)
        a = a_ref + self.kp * (q_ref - q) + self.kd * (v_ref - v)
        return np.array(pin.rnea(m, d, q, v, a), float).reshape(model.nv)

    def __repr__(self) -> str:
        which = "structure" if self.model is None else f"{self.model.name or 'custom'} " \
            f"({self.model.nbodies} bodies)"
        return (f"ComputedTorque(kp={self.kp.tolist()}, kd={self.kd.tolist()}, "
                f"reference={self.reference!r}, model={which})")


def payload_model(system, gravity: float | None = None) -> pin.Model:
    """A copy of ``system.model`` with the still liquid appended as a rigid payload.

    The liquid at rest is a box b x E x h (tank width, depth, fill) of mass
    density * b * E * h with its centre at (0, 0, h/2) in the tank frame T; its inertia is
    added to the body of T's parent joint (as ``CoupledModel`` does in liquid mode
    "frozen", so a computed-torque controller with this model is exact for that mode).

    Args:
        system: a :class:`~sloshpin.structure.System`.
        gravity: g, m/s^2, along the world's -z; None keeps ``system.model.gravity``
            (:class:`ComputedTorque` sets its model's gravity at each call anyway).
    """
    model = pin.Model(system.model)
    tank = system.tank
    mass = system.liquid.density * tank.width * tank.depth * tank.fill
    box = pin.Inertia.FromBox(mass, tank.width, tank.depth, tank.fill)
    in_t = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.5 * tank.fill])).act(box)
    frame = model.frames[system.tank_frame]
    model.appendBodyToJoint(frame.parentJoint, frame.placement.act(in_t), pin.SE3.Identity())
    if gravity is not None:
        model.gravity = pin.Motion(np.array([0.0, 0.0, -float(gravity)]), np.zeros(3))
    return model
