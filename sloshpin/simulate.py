"""Time integration of the liquid under prescribed tank motion: the run loop, sampling,
smoothing, breakdown detection and progress.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from threadpoolctl import threadpool_limits

from .liquid.model import Discretisation, Kinematics, PotentialFlowLiquid, acceleration_in_tank
from .motion import Motion, Still
from .result import Result
from .tank import InputError, Liquid, Tank, check_positive, check_range

METHODS = ("rk4", "RK45", "DOP853", "Radau", "BDF", "LSODA")
# planar_motion_error above which the summary warns that the model's 2D premise is strained
PLANAR_WARNING = 0.2


@dataclass(frozen=True)
class Initial:
    """Initial condition of the liquid.

    Attributes:
        surface: "flat" (xi = fill in the tank frame), "level" (horizontal in the world for
            the tank's initial tilt) or "mode1" (fill + surface_amplitude times the first
            sloshing mode, +amplitude at the left wall). "mode" with ``mode = n`` gives mode n.
        surface_amplitude: m, for "mode1" / "mode".
        mode: mode number for surface = "mode".
        velocity: "with-tank" (no motion relative to the tank at t = 0, the paper's "zero local
            velocities") or "rest" (liquid at absolute rest while the tank already moves).
    """

    surface: str = "flat"
    surface_amplitude: float = 0.0
    mode: int = 1
    velocity: str = "with-tank"

    def __post_init__(self) -> None:
        if self.surface not in ("flat", "level", "mode1", "mode"):
            raise InputError(f"initial.surface must be one of 'flat', 'level', 'mode1' (or "
                             f"'mode' with initial.mode = n), got {self.surface!r}")
        if self.velocity not in ("with-tank", "rest"):
            raise InputError(f"initial.velocity must be 'with-tank' or 'rest', "
                             f"got {self.velocity!r}")
        a = float(self.surface_amplitude)
        if not math.isfinite(a):
            raise InputError(f"initial.surface_amplitude must be a finite number (m), got {a}")
        object.__setattr__(self, "surface_amplitude", a)
        if not isinstance(self.mode, int) or isinstance(self.mode, bool) or self.mode < 1:
            raise InputError(f"initial.mode must be an integer >= 1, got {self.mode!r}")


@dataclass(frozen=True)
class Simulation:
    """Numerical settings of a run.

    Attributes:
        duration: simulated time, s (> 0).
        dt: time step, s, for method "rk4"; None gives T_1 / 50 (T_1 the first sloshing
            period: the Fig. 5 probe elevation is then within 0.01 % of its dt -> 0 limit,
            benchmarks/convergence.py), shortened if RK4's stability needs it at fine
            meshes (see ``time_step``). For the adaptive methods, the interval between
            smoothing passes and samples.
        method: "rk4" (classical fixed-step Runge-Kutta) or a scipy ``solve_ivp`` method:
            "RK45", "DOP853" (explicit), "Radau", "BDF", "LSODA" (implicit / stiff).
        tolerance: relative tolerance of the adaptive methods (absolute: tolerance times the
            fill depth).
        elements: free-surface elements N.
        gravity: g, m/s^2, along the world's -z axis.
        smoothing_every: apply the paper's smoothing every this many steps (0: never).
        max_slope: stop when |dxi/dx| exceeds this (an Eulerian surface cannot overturn).
    """

    duration: float = 10.0
    dt: float | None = None
    method: str = "rk4"
    tolerance: float = 1e-6
    elements: int = 40
    gravity: float = 9.81
    smoothing_every: int = 5
    max_slope: float = 5.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", check_positive("simulation.duration", self.duration))
        if self.dt is not None:
            object.__setattr__(self, "dt", check_positive("simulation.dt", self.dt))
        if self.method not in METHODS:
            raise InputError(f"simulation.method must be one of {', '.join(METHODS)}, "
                             f"got {self.method!r}")
        object.__setattr__(self, "tolerance",
                           check_range("simulation.tolerance", self.tolerance, 0.0, 0.1,
                                       lo_open=True))
        object.__setattr__(self, "gravity", check_positive("simulation.gravity", self.gravity))
        Discretisation(elements=self.elements)  # validates
        if (not isinstance(self.smoothing_every, int) or isinstance(self.smoothing_every, bool)
                or self.smoothing_every < 0):
            raise InputError(f"simulation.smoothing_every must be an integer >= 0 (0: off), "
                             f"got {self.smoothing_every!r}")
        object.__setattr__(self, "max_slope",
                           check_positive("simulation.max_slope", self.max_slope))

    def time_step(self, tank: Tank) -> float:
        """dt, or by default T_1 / 50 capped for stability, s.

        Classical RK4 is stable for |omega dt| < 2.83; the fastest free-surface wave the mesh
        carries has omega_max^2 = g pi N / b (wavelength two elements). The default keeps
        omega_max dt <= 2 (it binds above N of about 150 for a 1 m tank).
        """
        if self.dt is not None:
            return self.dt
        t1 = 2.0 * math.pi / tank.natural_frequency(1, self.gravity)
        omega_max = math.sqrt(self.gravity * math.pi * self.elements / tank.width)
        return min(t1 / 50.0, 2.0 / omega_max)


@dataclass(frozen=True)
class Output:
    """What a run records.

    Attributes:
        probes: x positions of wave probes, m from the tank's left wall, in [0, width].
        sample_interval: s between recorded samples; None: about 0.02 s (a whole number of
            time steps).
        plots: write PNG plots when saving from the CLI.
        html: write DIR/animation.html when saving from the CLI.
        html_light: make that file lighter (collision meshes, at most 25 frames/s).
    """

    probes: tuple[float, ...] = ()
    sample_interval: float | None = None
    plots: bool = True
    html: bool = False
    html_light: bool = False

    def __post_init__(self) -> None:
        try:
            probes = tuple(float(p) for p in self.probes)
        except (TypeError, ValueError):
            raise InputError(f"output.probes must be a list of numbers (m from the left wall), "
                             f"got {self.probes!r}") from None
        object.__setattr__(self, "probes", probes)
        if self.sample_interval is not None:
            object.__setattr__(self, "sample_interval",
                               check_positive("output.sample_interval", self.sample_interval))


class Breakdown(RuntimeError):
    """The run cannot go on: the message says when and why."""


class _Prescribed:
    """The liquid alone, the tank's motion prescribed: state [xi, Phi]."""

    def __init__(self, model: PotentialFlowLiquid, motion: Motion, interp: np.ndarray):
        self.model, self.motion, self.interp = model, motion, interp
        self._row = None  # (t, y, rates) of the last sample row: see _cached_rates

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        cached = _cached_rates(self, t, y)
        if cached is not None:
            return cached
        pose, vel, _ = self.motion.kinematics(t)
        return self.model.evaluate(y, Kinematics.from_pose(pose, vel)).rates

    def smooth(self, y: np.ndarray) -> np.ndarray:
        return self.model.smooth(y)

    def check(self, y: np.ndarray, t: float, sim: Simulation) -> None:
        _check(self.model, y, t, sim)

    def row(self, t: float, y: np.ndarray) -> dict:
        pose, vel, acc = self.motion.kinematics(t)
        kin = Kinematics.from_pose(pose, vel)
        ev = self.model.evaluate(y, kin, wrench=True)
        self._row = (t, y, ev.rates)
        w = ev.w0 + ev.h @ acceleration_in_tank(pose, acc)
        xi, _ = self.model.split(y)
        return {
            "surface_elevation": xi.copy(),
            "probe_elevation": self.interp @ xi,
            "wrench": np.array([w[0], 0.0, w[1], 0.0, w[2], 0.0]),
            "energy": np.array([0.0, 0.0, ev.kinetic, ev.potential]),
            "volume": ev.volume,
            "tank_pose": np.asarray(pose, float).copy(),
        }


def _cached_rates(problem, t: float, y: np.ndarray) -> np.ndarray | None:
    """The rates a sample row already computed at this (t, y), else None.

    A sample at t is followed by the next step's first stage at the same t and the same
    state object: the row's full evaluation serves both (one BEM solve fewer per sample).
    """
    row = problem._row
    if row is not None and row[0] == t and row[1] is y:
        problem._row = None
        return row[2]
    return None


@dataclass
class _Recorder:
    problem: object
    t: list = field(default_factory=list)
    rows: dict = field(default_factory=dict)

    def record(self, t: float, y: np.ndarray) -> None:
        values = self.problem.row(t, y)
        self.t.append(t)
        for k, v in values.items():
            self.rows.setdefault(k, []).append(v)


def _progress(total: float, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency
        return None
    return tqdm(total=total, unit="s", unit_scale=False, delay=2.0, leave=False,
                bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s simulated [{elapsed}<{remaining}]")


def run_prescribed(tank: Tank, liquid: Liquid, motion: Motion | None = None,
                   initial: Initial | None = None, simulation: Simulation | None = None,
                   output: Output | None = None, progress: bool = True,
                   callback: Callable[[float, np.ndarray], None] | None = None) -> Result:
    """Simulate the liquid in a tank whose motion is prescribed.

    Args:
        tank, liquid: parameters.
        motion: prescribed tank motion (default: at rest at the world origin).
        initial, simulation, output: settings (defaults as in their dataclasses).
        progress: show a progress bar on runs that take more than two seconds.
        callback: called as ``callback(t, y)`` after every step (for monitoring).

    Returns:
        The :class:`~sloshpin.result.Result`; on breakdown it holds what was computed up to
        then, with ``status == "breakdown"`` and the reason in ``message``.
    """
    motion = motion or Still()
    initial = initial or Initial()
    sim = simulation or Simulation()
    output = output or Output()
    for p in output.probes:
        check_range("output.probes", p, 0.0, tank.width)
    if motion.start_time > 1e-12:
        raise InputError(f"the motion table starts at t = {motion.start_time} s: it must start "
                         f"at t <= 0")
    if sim.duration > motion.end_time + 1e-12:
        raise InputError(f"simulation.duration = {sim.duration} s runs past the end of the "
                         f"motion table at t = {motion.end_time} s")

    model = PotentialFlowLiquid(tank, liquid, sim.gravity, Discretisation(elements=sim.elements))
    pose0, vel0, _ = motion.kinematics(0.0)
    kind = "mode" if initial.surface in ("mode1", "mode") else initial.surface
    mode = 1 if initial.surface == "mode1" else initial.mode
    xi0 = model.initial_surface(kind, initial.surface_amplitude, mode, theta=float(pose0[2]))
    y = model.initial_state(xi0, Kinematics.from_pose(pose0, vel0), initial.velocity)

    dt, n_steps, every = _steps(sim, tank, output)
    res = _execute(_Prescribed(model, motion, _probe_matrix(model, output)), model, sim,
                   output, y, dt, n_steps, every, progress, callback)
    res.summary.update({
        "parameters": {
            "tank": asdict(tank), "liquid": asdict(liquid), "motion": repr(motion),
            "initial": asdict(initial), "simulation": asdict(sim), "output": asdict(output),
            "elements": {"surface": sim.elements, "wall": model.mesh.n_wall,
                         "bottom": model.mesh.n_bottom},
        },
    })
    _slope_report(model, res.surface_elevation, res.t, res.summary)
    return res


def _steps(sim: Simulation, tank: Tank, output: Output) -> tuple[float, int, int]:
    """(dt, number of steps, steps between samples): dt shortened to divide the duration."""
    dt = sim.time_step(tank)
    n_steps = max(1, int(math.ceil(sim.duration / dt - 1e-9)))
    dt = sim.duration / n_steps
    every = max(1, int(round((output.sample_interval or 0.02) / dt)))
    return dt, n_steps, every


def _probe_matrix(model: PotentialFlowLiquid, output: Output) -> np.ndarray:
    """Spline interpolation from the surface nodes to the probes, shape (P, N + 1)."""
    probe_x = np.asarray(output.probes, float)
    if not probe_x.size:
        return np.zeros((0, model.x.size))
    return CubicSpline(model.x, np.eye(model.x.size), axis=0)(probe_x - 0.5 * model.tank.width)


def _execute(problem, model: PotentialFlowLiquid, sim: Simulation, output: Output,
             y: np.ndarray, dt: float, n_steps: int, every: int, progress: bool,
             callback) -> Result:
    """Integrate ``problem`` from y at t = 0, timed, into a Result with the common summary.

    The joint rows of coupled runs (q, v, qdd) go to ``extra``.
    """
    tank = model.tank
    rec = _Recorder(problem)
    model.load_kernel()
    wall0 = time.perf_counter()
    # The BEM matrices are small (~100 x 100): threaded BLAS only adds overhead there, and
    # on a busy machine a great deal of it. Limited for this run only.
    with threadpool_limits(limits=1, user_api="blas"):
        status, message, _ = _integrate(problem, sim, y, dt, n_steps, every, rec,
                                        _progress(sim.duration, progress), callback,
                                        scale=tank.fill)
    wall = time.perf_counter() - wall0
    t_end = rec.t[-1] if rec.t else 0.0
    res = Result.from_rows(
        t=np.array(rec.t), rows=rec.rows, probe_x=np.asarray(output.probes, float),
        surface_x=model.x + 0.5 * tank.width,
        summary={
            "status": status, "message": message, "simulated_time": t_end,
            "wall_time": wall, "real_time_factor": t_end / wall if wall > 0 else math.inf,
            "gravity": sim.gravity, "time_step": dt, "rayleigh_mu": model.mu,
            "first_mode_period": 2 * math.pi / tank.natural_frequency(1, sim.gravity),
            "warnings": [message] if message else [],
        })
    for key in ("q", "v", "qdd"):
        if key in rec.rows:
            res.extra[key] = np.array(rec.rows[key], float)
    return res


def _integrate(problem, sim, y, dt, n_steps, every, rec, bar, callback, scale=1.0):
    """Step from t = 0 to the end, recording samples; returns (status, message, t).

    ``problem`` has rhs(t, y), smooth(y), check(y, t, sim) and row(t, y). ``scale`` is the
    absolute tolerance's scale for the adaptive methods.
    """
    rhs = problem.rhs
    status, message = "completed", ""
    t = 0.0
    try:
        rec.record(0.0, y)
        for step in range(1, n_steps + 1):
            t_prev = (step - 1) * dt
            if sim.method == "rk4":
                k1 = rhs(t_prev, y)
                k2 = rhs(t_prev + 0.5 * dt, y + 0.5 * dt * k1)
                k3 = rhs(t_prev + 0.5 * dt, y + 0.5 * dt * k2)
                k4 = rhs(t_prev + dt, y + dt * k3)
                y_new = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            else:
                sol = solve_ivp(rhs, (t_prev, t_prev + dt), y, method=sim.method,
                                rtol=sim.tolerance, atol=sim.tolerance * scale)
                if not sol.success:
                    raise Breakdown(f"t = {t_prev:.4f} s: the {sim.method} integrator failed: "
                                    f"{sol.message}")
                y_new = sol.y[:, -1]
            t = step * dt
            if sim.smoothing_every and step % sim.smoothing_every == 0:
                y_new = problem.smooth(y_new)
            problem.check(y_new, t, sim)
            y = y_new
            if callback is not None:
                callback(t, y)
            if step % every == 0 or step == n_steps:
                rec.record(t, y)
            if bar is not None:
                bar.update(dt)
    except Breakdown as e:
        status, message = "breakdown", str(e)
    except (np.linalg.LinAlgError, FloatingPointError, ValueError) as e:
        status, message = "breakdown", f"t = {t:.4f} s: a BEM solve failed: {e}"
    finally:
        if bar is not None:
            bar.close()
    return status, message, t


class _Coupled:
    """Structure and liquid together: state [q, v, xi, Phi] ([q, v] without a liquid state)."""

    def __init__(self, cm, interp: np.ndarray):
        self.cm, self.interp = cm, interp
        self._row = None  # (t, y, rates) of the last sample row: see _cached_rates
        self.model = cm.liquid
        self.n = 2 * cm.nv

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        cached = _cached_rates(self, t, y)
        if cached is not None:
            return cached
        return self._rates(self.cm.evaluate(t, y), y)

    def _rates(self, st, y: np.ndarray) -> np.ndarray:
        parts = [y[self.n // 2:self.n], st.qdd]
        if st.liquid_rates is not None:
            parts.append(st.liquid_rates)
        return np.concatenate(parts)

    def smooth(self, y: np.ndarray) -> np.ndarray:
        if not self.cm.has_liquid_state:
            return y
        return np.concatenate([y[:self.n], self.model.smooth(y[self.n:])])

    def check(self, y: np.ndarray, t: float, sim: Simulation) -> None:
        if not np.all(np.isfinite(y[:self.n])):
            raise Breakdown(f"t = {t:.4f} s: the structure's state became non-finite")
        if self.cm.has_liquid_state:
            _check(self.model, y[self.n:], t, sim)

    def row(self, t: float, y: np.ndarray) -> dict:
        st = self.cm.evaluate(t, y, energy=True)
        self._row = (t, y, self._rates(st, y))
        nv = self.cm.nv
        if self.cm.has_liquid_state:
            xi = self.model.split(y[self.n:])[0].copy()
        else:
            xi = np.full(self.model.n_nodes, self.model.tank.fill)
        placement = self.cm.system.data.oMf[self.cm.system.tank_frame]
        r = placement.rotation
        return {
            "surface_elevation": xi,
            "probe_elevation": self.interp @ xi,
            "wrench": st.wrench.copy(),
            "energy": np.array([st.kinetic, st.potential, st.liquid_kinetic,
                                st.liquid_potential]),
            "volume": st.volume,
            "tank_pose": np.array([placement.translation[0], placement.translation[2],
                                   np.arctan2(r[0, 2], r[2, 2])]),
            "q": y[:nv].copy(),
            "v": y[nv:2 * nv].copy(),
            "qdd": st.qdd.copy(),
        }


def run_coupled(system, q0=None, v0=None, mode: str = "bem", controller=None,
                initial: Initial | None = None, simulation: Simulation | None = None,
                output: Output | None = None, progress: bool = True,
                callback: Callable[[float, np.ndarray], None] | None = None) -> Result:
    """Simulate a structure and the liquid it carries, both motions unknown.

    Args:
        system: a :class:`~sloshpin.structure.System` from :func:`sloshpin.load`.
        q0, v0: initial joint positions and velocities, shape (nq,), (nv,) (default zeros).
        mode: "bem" (true interaction), "frozen" (the liquid as a rigid body) or "none".
        controller: joint torques (:mod:`sloshpin.control`; default none).
        initial, simulation, output: as for :func:`run_prescribed`; "level" uses the tank's
            initial tilt about its y axis.

    Returns:
        The :class:`~sloshpin.result.Result`, with ``q``, ``v`` and ``qdd`` (T x n) added.
    """
    from .coupling import CoupledModel

    initial = initial or Initial()
    sim = simulation or Simulation()
    output = output or Output()
    tank = system.tank
    for p in output.probes:
        check_range("output.probes", p, 0.0, tank.width)
    n = system.nv
    q0 = np.zeros(n) if q0 is None else np.asarray(q0, float)
    v0 = np.zeros(n) if v0 is None else np.asarray(v0, float)
    for key, val in (("structure.q0", q0), ("structure.v0", v0)):
        if val.shape != (n,) or not np.all(np.isfinite(val)):
            raise InputError(f"{key} must be {n} finite numbers (joints "
                             f"{', '.join(system.joint_names)}), got {val.tolist()}")
    model = PotentialFlowLiquid(tank, system.liquid, sim.gravity,
                                Discretisation(elements=sim.elements))
    cm = CoupledModel(system, model, mode, controller, sim.gravity)
    dt, n_steps, every = _steps(sim, tank, output)
    cm.relax = 2.0 * dt
    interp = _probe_matrix(model, output)

    _, vf, _, _, placement = cm.tank_kinematics(q0, v0)
    r = placement.rotation
    theta0 = float(np.arctan2(r[0, 2], r[2, 2]))
    y = np.concatenate([q0, v0])
    if mode == "bem":
        kind = "mode" if initial.surface in ("mode1", "mode") else initial.surface
        m_n = 1 if initial.surface == "mode1" else initial.mode
        xi0 = model.initial_surface(kind, initial.surface_amplitude, m_n, theta=theta0)
        up = r.T @ np.array([0.0, 0.0, 1.0])
        kin = Kinematics(velocity=vf.linear[[0, 2]], omega=float(vf.angular[1]),
                         up=up[[0, 2]], height=float(placement.translation[2]))
        y = np.concatenate([y, model.initial_state(xi0, kin, initial.velocity)])
    res = _execute(_Coupled(cm, interp), model, sim, output, y, dt, n_steps, every, progress,
                   callback)
    res.summary.update({
        "joint_names": system.joint_names,
        "parameters": {
            "urdf": str(system.urdf), "liquid_mode": mode, "q0": q0.tolist(),
            "v0": v0.tolist(), "joints": {k: asdict(v) for k, v in system.joints.items()},
            "controller": repr(controller), "tank": asdict(tank),
            "liquid": asdict(system.liquid), "initial": asdict(initial),
            "simulation": asdict(sim), "output": asdict(output),
        },
    })
    for key in ("q", "v", "qdd"):
        res.extra[key] = res.extra.get(key, np.zeros(0)).reshape(-1, n)
    if mode == "bem":
        _slope_report(model, res.surface_elevation, res.t, res.summary)
        decay = slosh_decay(res, res.summary["first_mode_period"])
        if decay is not None:
            res.summary["slosh_decay"] = decay
    cart = _spring_cart(system, cm, q0)
    if cart is not None:
        res.summary["spring_cart"] = cart
    _motion_reports(system, controller, res, sim.gravity)
    return res


def _motion_reports(system, controller, res: Result, gravity: float) -> None:
    """Add planar_motion (and, for a controller with a reference, tracking and q_ref)."""
    from .reports import planar_motion, tracking

    q, v, qdd = (res.extra[k] for k in ("q", "v", "qdd"))
    planar = planar_motion(system, q, v, qdd, gravity, 0.5 * system.tank.width)
    if planar is not None:
        err = planar["planar_motion_error"]
        res.summary["planar_motion_error"] = err
        res.summary["planar_motion"] = planar
        if err is not None and err > PLANAR_WARNING:
            res.summary["warnings"].append(
                f"the tank's motion left its x-z plane (planar_motion_error = {err:.2f}: the "
                f"out-of-plane accelerations are {100 * err:.0f} % of the in-plane ones): that "
                f"part moves the liquid as a rigid body; sloshing across the tank's depth is "
                f"not modelled")
    reference = getattr(controller, "reference", None)
    if reference is not None and len(res.t):
        res.summary["tracking"], res.extra["q_ref"] = tracking(system, reference, res.t, q)


def slosh_decay(result: Result, period: float) -> dict | None:
    """How the sloshing dies out: the range of the wall elevations per first-mode period.

    ``ranges`` (m): max - min of xi at the two walls (the larger) over consecutive windows of
    one period T_1 from t = 0; ``settled_time`` (s): the start of the first window after
    which every range stays below 10 % of the first window's (None if it never does). A
    liquid that moves as a rigid body with its tank keeps only the slow quasi-static changes
    of its surface.
    """
    t, xi = result.t, result.surface_elevation
    if t.size < 2 or t[-1] < 2 * period:
        return None
    n = int(t[-1] / period)
    ranges = []
    for k in range(n):
        m = (t >= k * period) & (t <= (k + 1) * period)
        walls = xi[m][:, [0, -1]]
        ranges.append(float(np.max(walls.max(axis=0) - walls.min(axis=0))))
    ranges = np.array(ranges)
    small = ranges < 0.1 * ranges[0]
    settled = None
    for k in range(n):
        if small[k:].all():
            settled = k * period
            break
    return {"period": period, "ranges": ranges.tolist(), "settled_time": settled,
            "criterion": "wall-elevation range per first-mode period below 10 % of the "
                         "first period's"}


def _spring_cart(system, cm, q0) -> dict | None:
    """Mass, spring and damper of a one-joint cart sliding along the tank's x axis, else None.

    What a comparison with Housner's two-mass model (the paper's Fig. 6) needs.
    """
    import pinocchio as pin

    model = system.model
    if model.nv != 1 or not model.joints[1].shortname().startswith("JointModelP"):
        return None
    jac = cm.tank_kinematics(np.asarray(q0, float), np.zeros(1))[0]
    if not np.allclose(jac[:, 0], [1.0, 0, 0, 0, 0, 0], atol=1e-9):
        return None
    pin.computeSubtreeMasses(model, system.data)
    name = model.names[1]
    el = system.joints.get(name)
    return {"joint": name, "mass": float(system.data.mass[1]),
            "stiffness": el.stiffness if el else 0.0, "damping": el.damping if el else 0.0,
            "q0": float(q0[0])}


def _slope_report(model: PotentialFlowLiquid, surface: np.ndarray, t: np.ndarray,
                  summary: dict) -> None:
    """Record the steepest surface slope of the samples; warn where smoothing shapes it."""
    if surface.size == 0:
        return
    slopes = np.abs(surface @ model.d_dx.T).max(axis=1)
    i = int(np.argmax(slopes))
    summary["max_surface_slope"] = float(slopes[i])
    summary["max_surface_slope_time"] = float(t[i])
    if slopes[i] > 1.0:
        summary["warnings"].append(
            f"the free surface became steep (|dxi/dx| up to {slopes[i]:.2f} at t = {t[i]:.3f} s): "
            f"there the result depends on the smoothing (simulation.smoothing_every) and on "
            f"the resolution; check it under refinement")


def _check(model: PotentialFlowLiquid, y: np.ndarray, t: float, sim: Simulation) -> None:
    """Raise :class:`Breakdown` if the state left the model's range of validity."""
    xi, phi = model.split(y)
    if not (np.all(np.isfinite(xi)) and np.all(np.isfinite(phi))):
        raise Breakdown(f"t = {t:.4f} s: the state became non-finite (the solution blew up; "
                        f"try a smaller simulation.dt or more smoothing)")
    top = model.tank.height
    i = int(np.argmax(xi))
    if xi[i] >= top:
        raise Breakdown(f"t = {t:.4f} s: the free surface reached the lid (z = {top} m) at "
                        f"x = {model.x[i] + 0.5 * model.tank.width:.4f} m from the left wall")
    i = int(np.argmin(xi))
    if xi[i] <= 0.0:
        raise Breakdown(f"t = {t:.4f} s: the free surface reached the bottom at "
                        f"x = {model.x[i] + 0.5 * model.tank.width:.4f} m from the left wall")
    slope = np.abs(model.d_dx @ xi)
    i = int(np.argmax(slope))
    if slope[i] > sim.max_slope:
        raise Breakdown(f"t = {t:.4f} s: the free surface is too steep (|dxi/dx| = "
                        f"{slope[i]:.2f} > simulation.max_slope = {sim.max_slope}) at x = "
                        f"{model.x[i] + 0.5 * model.tank.width:.4f} m from the left wall: the "
                        f"wave is breaking or overturning, which a single-valued surface "
                        f"cannot represent")
