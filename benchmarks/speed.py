"""Speed and accuracy of every bem2d demo, as shipped, in one run (issue 10's evidence).

For each demo whose liquid model is bem2d (the bundled ones, `sloshpin demo --list`, and the
scenario files in the repository's demos/ folder that are not bundled, such as
table_motion) it prints:

- the free-surface elements N and the time step dt the run chose (its own settings, exactly
  as the scenario file gives them), the BEM matrix size M and T_1 / dt;
- the loop real-time factor: simulated s per wall s of the integration loop
  (``summary["real_time_factor"]``, one BLAS thread, as every run);
- the whole-process real-time factor: simulated s over the wall time of
  ``sloshpin demo NAME --no-plots --quiet --out TMP`` (``sloshpin run FILE ...`` for a file
  that is not bundled) in a subprocess, best of 2 (the console script is started directly,
  not through a pyenv shim). A demo with ``[output] compare`` runs its comparison too, as the
  command does;
- the cost of one right-hand-side evaluation, without and with the wrench W0 + H a, in units
  of one LU factorisation (``scipy.linalg.lu_factor``) of the dense BEM matrix a stage
  factorises (``Bem2dLiquid.system_matrix``), at a mid-run surface (Phi = 0) and the tank's
  mid-run velocity, angular velocity and gravity (from the recorded pose), one BLAS thread,
  medians of repeated calls taken in turn;
- unless --no-reference: the difference from a run at twice the resolution and half the step
  (2N elements, dt / 2, an explicit smoothing_every doubled so that the smoothing acts at the
  same times, samples at the same times), max over t of |difference| over max over t of the
  reference's excursion, in %: each probe's eta = elevation - fill (over max |eta_ref|);
  f_x and f_z (over the peak of |(f_x, f_z) - (f_x, f_z)(0)|), m_y (over max |m_y - m_y(0)|);
  and each moving joint's q (over max |q_ref - q_ref(0)|). Values above issue 10's targets
  (0.5 % for the probes and the wrench, 0.3 % for q) are starred.

--before COMMIT runs the same demos' loop and whole-process real-time factors with the code at
COMMIT as well (a temporary ``git worktree``, imported through PYTHONPATH in subprocesses,
the demo files of that commit), interleaved demo by demo with the current code's, and prints
before | after | ratio. Issue 10's baseline is a7e4061.

The numbers are noisy: this machine has 2 cores shared with other jobs, so a real-time factor
can move by tens of percent from run to run (the per-RHS costs are medians, the whole-process
times best of 2; compare before and after from one invocation). Nothing is asserted.

Usage: python benchmarks/speed.py [--demos NAME ...] [--no-reference] [--before COMMIT]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.linalg import lu_factor
from scipy.spatial.transform import Rotation
from threadpoolctl import threadpool_limits

from sloshpin.demos import demo_names, demo_path
from sloshpin.io.scenario import load_scenario, run
from sloshpin.liquid import TankKinematics, make_liquid

REPO = Path(__file__).resolve().parents[1]
PROBE_TARGET, WRENCH_TARGET, Q_TARGET = 0.5, 0.5, 0.3  # %, issue 10
# the loop of a run at another commit, in a subprocess that imports that commit's code
BEFORE_SCRIPT = """
import json, sys
import sloshpin
from sloshpin.demos import demo_path
from sloshpin.io.scenario import load_scenario, run
spec = sys.argv[1]
path = demo_path(spec[5:]) if spec.startswith("demo:") else spec
res = run(load_scenario(path), progress=False)
s = res.summary
e = s["elements"]
print(json.dumps({"module": sloshpin.__file__, "rtf": s["real_time_factor"],
                  "elements": e["surface"] if isinstance(e, dict) else e,
                  "time_step": s["time_step"], "simulated": res.simulated_time,
                  "status": res.status}))
"""


def best_time(fn, repeat: int = 200) -> float:
    """Median wall time of ``fn()`` over ``repeat`` calls (after one untimed call), s."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def median_times(fns, budget: float = 1.0, lo: int = 15, hi: int = 300,
                 stat=np.median) -> list[float]:
    """Median wall times of each of ``fns``, s, timed in turn round after round (so that a
    shared machine's load weighs on all alike and their ratios are steadier), with as many
    rounds (``lo`` to ``hi``) as fit in about ``budget`` s (``stat``: np.min for the best)."""
    first = []
    for fn in fns:
        t0 = time.perf_counter()
        fn()
        first.append(time.perf_counter() - t0)
    rounds = int(np.clip(budget / max(sum(first), 1e-9), lo, hi))
    times = np.empty((rounds, len(fns)))
    for r in range(rounds):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            times[r, k] = time.perf_counter() - t0
    return [float(v) for v in stat(times, axis=0)]


# ---------------------------------------------------------------------------- demos
@dataclass
class Demo:
    """A bem2d demo: its name, its scenario file, and how the command runs it."""

    name: str
    path: Path
    bundled: bool

    @property
    def spec(self) -> str:
        """What the subprocess script loads: a bundled demo by name, else the file."""
        return f"demo:{self.name}" if self.bundled else str(self.path)

    def command(self, out: str, repo: Path = REPO) -> list[str]:
        """The command line of the whole process (``repo``: the checkout whose files run)."""
        exe = Path(sys.executable).with_name("sloshpin")
        cmd = [str(exe)] if exe.is_file() else [sys.executable, "-m", "sloshpin"]
        what = ["demo", self.name] if self.bundled \
            else ["run", str(repo / self.path.relative_to(REPO))]
        return cmd + what + ["--no-plots", "--quiet", "--out", out]


def bem2d_demos() -> list[Demo]:
    """The bundled demos with a bem2d liquid, then the repository's other demo files."""
    out = [Demo(n, demo_path(n), True) for n in demo_names()]
    bundled = {d.name for d in out}
    out += [Demo(p.stem, p, False) for p in sorted((REPO / "demos").glob("*.toml"))
            if p.stem not in bundled]
    return [d for d in out if load_scenario(d.path).liquid.model == "bem2d"]


def process_time(demo: Demo, env: dict | None = None, repo: Path = REPO,
                 repeat: int = 2) -> tuple[float, int]:
    """Best wall time of the whole command over ``repeat`` runs, s, and its last exit code."""
    best, code = float("inf"), 0
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            proc = subprocess.run(demo.command(tmp, repo), env=env, capture_output=True,
                                  text=True)
            best = min(best, time.perf_counter() - t0)
            code = proc.returncode
            if code not in (0, 1):
                print(f"  {' '.join(demo.command(tmp, repo))} exited with {code}:\n"
                      f"{proc.stderr.strip()}", file=sys.stderr)
    return best, code


# ---------------------------------------------------------------------------- one demo
@dataclass
class Row:
    """What is measured on one demo."""

    name: str
    status: str = ""
    elements: int = 0
    size: int = 0
    dt: float = 0.0
    periods: float = 0.0  # T_1 / dt
    smoothing: str = ""
    loop_rtf: float = 0.0
    simulated: float = 0.0
    process_wall: float = 0.0
    lu: float = 0.0
    rhs: float = 0.0
    rhs_wrench: float = 0.0
    message: str = ""
    ref_status: str = ""
    ref_message: str = ""
    ref_wall: float = 0.0
    probes: list[float] = field(default_factory=list)
    wrench: list[float] = field(default_factory=list)  # fx, fz, my
    q: list[tuple[str, float]] = field(default_factory=list)
    q_skipped: int = 0
    before: dict | None = None

    @property
    def process_rtf(self) -> float:
        return self.simulated / self.process_wall if self.process_wall > 0 else float("nan")


def surface_elements(summary: dict) -> int:
    e = summary["elements"]
    return int(e["surface"] if isinstance(e, dict) else e)


def kinematics(result, k: int) -> TankKinematics:
    """The tank's velocity, angular velocity and gravity in its frame at sample ``k``, from
    the recorded poses (central differences)."""
    t, pose = result.t, result.tank_pose
    k = int(np.clip(k, 1, t.size - 2))
    rot = [Rotation.from_quat(pose[i, 3:7]).as_matrix() for i in (k - 1, k, k + 1)]
    h = t[k + 1] - t[k - 1]
    r = rot[1]
    skew = r.T @ (rot[2] - rot[0]) / h
    omega = np.array([skew[2, 1] - skew[1, 2], skew[0, 2] - skew[2, 0],
                      skew[1, 0] - skew[0, 1]]) / 2.0
    velocity = r.T @ (pose[k + 1, :3] - pose[k - 1, :3]) / h
    return TankKinematics(velocity, omega, r.T @ np.array([0.0, 0.0, -result.gravity]))


def rhs_cost(scenario, result, elements: int) -> tuple[float, float, float, int]:
    """(one LU, one RHS, one RHS with the wrench) times, s, and the BEM size M, at the
    run's mid-point surface."""
    sim = dataclasses.replace(scenario.simulation, elements=elements)
    model = make_liquid(scenario.tank, scenario.liquid, sim)
    k = result.t.size // 2
    xi = result.surface_elevation[k]
    state = np.concatenate([xi, np.zeros_like(xi)])
    kin = kinematics(result, k)
    a = model.system_matrix(state)
    with threadpool_limits(limits=1, user_api="blas"):
        t_lu, t_rhs, t_wr = median_times([lambda: lu_factor(a, check_finite=False),
                                          lambda: model.evaluate(state, kin),
                                          lambda: model.evaluate(state, kin, wrench=True)])
    return t_lu, t_rhs, t_wr, a.shape[0]


def common_times(t: np.ndarray, t_ref: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Indices (i, j) with t[i] == t_ref[j] (to a millionth of a step)."""
    j = np.clip(np.searchsorted(t_ref, t - 1e-6 * dt), 0, max(t_ref.size - 1, 0))
    ok = np.abs(t_ref[j] - t) <= 1e-6 * dt if t_ref.size else np.zeros(t.size, bool)
    return np.flatnonzero(ok), j[ok]


def relative(diff: np.ndarray, scale: float) -> float:
    """100 max |diff| / scale (nan where the reference does not move)."""
    return 100.0 * float(np.max(np.abs(diff))) / scale if scale > 0 else float("nan")


def reference_errors(row: Row, scenario, result) -> None:
    """Run at 2N and dt / 2 and fill ``row``'s differences from it."""
    sim = scenario.simulation
    every = sim.smoothing_every
    ref_sim = dataclasses.replace(sim, elements=2 * row.elements, dt=row.dt / 2.0,
                                  smoothing_every=None if every is None else 2 * every)
    interval = float(result.t[1] - result.t[0]) if result.t.size > 1 else None
    ref_out = dataclasses.replace(scenario.output, sample_interval=interval, compare=())
    t0 = time.perf_counter()
    ref = run(dataclasses.replace(scenario, simulation=ref_sim, output=ref_out),
              progress=False)
    row.ref_wall = time.perf_counter() - t0
    row.ref_status, row.ref_message = ref.status, ref.message
    i, j = common_times(result.t, ref.t, row.dt)
    if i.size < 2:
        row.ref_status += " (no common samples)"
        return
    fill = scenario.tank.fill
    p, pr = result.probe_elevation[i], ref.probe_elevation[j]
    row.probes = [relative(p[:, c] - pr[:, c], float(np.max(np.abs(pr[:, c] - fill))))
                  for c in range(pr.shape[1])]
    w, wr = result.wrench[i], ref.wrench[j]
    f_exc = float(np.max(np.linalg.norm(wr[:, [0, 2]] - wr[0, [0, 2]], axis=1)))
    m_exc = float(np.max(np.abs(wr[:, 4] - wr[0, 4])))
    row.wrench = [relative(w[:, 0] - wr[:, 0], f_exc), relative(w[:, 2] - wr[:, 2], f_exc),
                  relative(w[:, 4] - wr[:, 4], m_exc)]
    if result.q is not None and ref.q is not None:
        q, qr = result.q[i], ref.q[j]
        exc = np.max(np.abs(qr - qr[0]), axis=0)
        names = result.structure.configuration_names
        moving = exc > max(1e-6, 1e-3 * float(exc.max()))
        row.q = [(names[c], relative(q[:, c] - qr[:, c], float(exc[c])))
                 for c in np.flatnonzero(moving)]
        row.q_skipped = int((~moving).sum())


def measure(demo: Demo, reference: bool, before_env: dict | None,
            before_repo: Path | None) -> Row:
    """Everything for one demo (the commit's first, when asked, then this code's)."""
    row = Row(demo.name)
    if before_env is not None:
        wall, _ = process_time(demo, before_env, before_repo)
        spec = demo.spec if demo.bundled else str(before_repo / demo.path.relative_to(REPO))
        proc = subprocess.run([sys.executable, "-c", BEFORE_SCRIPT, spec], env=before_env,
                              capture_output=True, text=True)
        lines = proc.stdout.strip().splitlines()
        if proc.returncode != 0 or not lines:
            print(f"  before run of {demo.name} failed:\n{proc.stderr.strip()}",
                  file=sys.stderr)
        else:
            row.before = {**json.loads(lines[-1]), "process_wall": wall}
            if not row.before["module"].startswith(str(before_repo)):
                print(f"  warning: the before run imported {row.before['module']}",
                      file=sys.stderr)
    row.process_wall, _ = process_time(demo)
    scenario = load_scenario(demo.path)
    result = run(scenario, progress=False)
    s = result.summary
    row.status, row.message = result.status, result.message
    row.elements, row.dt = surface_elements(s), float(s["time_step"])
    row.periods = s["first_mode_period"] / row.dt
    every = scenario.simulation.smoothing_every
    row.smoothing = "T1/10" if every is None else str(every)
    row.loop_rtf, row.simulated = float(s["real_time_factor"]), result.simulated_time
    row.lu, row.rhs, row.rhs_wrench, row.size = rhs_cost(scenario, result, row.elements)
    if reference:
        reference_errors(row, scenario, result)
    return row


# ---------------------------------------------------------------------------- tables
def pct(v: float, target: float) -> str:
    return "  n/a" if not np.isfinite(v) else f"{v:5.2f}{'*' if v > target else ' '}"


def print_speed(rows: list[Row]) -> None:
    print("Speed, one core (loop: integration loop; process: `sloshpin demo NAME --no-plots "
          "--quiet`, best of 2)")
    print(f"{'demo':13s} {'N':>4s} {'M':>4s} {'dt ms':>7s} {'T1/dt':>6s} {'smooth':>6s} "
          f"{'loop RTF':>9s} {'proc RTF':>9s} {'proc s':>7s} {'LU us':>7s} {'RHS/LU':>7s} "
          f"{'RHS+W/LU':>9s}  status")
    for r in rows:
        print(f"{r.name:13s} {r.elements:4d} {r.size:4d} {1e3 * r.dt:7.3f} {r.periods:6.1f} "
              f"{r.smoothing:>6s} {r.loop_rtf:9.2f} {r.process_rtf:9.2f} "
              f"{r.process_wall:7.2f} {1e6 * r.lu:7.1f} {r.rhs / r.lu:7.2f} "
              f"{r.rhs_wrench / r.lu:9.2f}  {r.status}")
    print("  N free-surface elements, M the BEM matrix size, smooth: smoothing every so many "
          "steps (T1/10: every T_1 / 10 of time);\n  RHS/LU, RHS+W/LU: one evaluation "
          "without / with the wrench over one LU of the M x M matrix (medians)")
    for r in rows:
        if r.status != "completed":
            print(f"  {r.name}: {r.status}: {r.message}")


def print_accuracy(rows: list[Row]) -> None:
    print("\nDifference from a run at 2N elements and dt / 2, % of the reference's excursion "
          f"(* above issue 10's {PROBE_TARGET:g} % / {Q_TARGET:g} % for q)")
    print(f"{'demo':13s} {'ref':>10s} {'ref s':>6s} {'probes eta':>26s}  {'fx':>5s}  "
          f"{'fz':>5s}  {'my':>5s}   q (moving joints)")
    for r in rows:
        probes = " ".join(pct(v, PROBE_TARGET) for v in r.probes)
        wr = " ".join(pct(v, WRENCH_TARGET) for v in r.wrench) if r.wrench else ""
        q = ", ".join(f"{n} {pct(v, Q_TARGET).strip()}" for n, v in r.q)
        if r.q_skipped:
            q += f" ({r.q_skipped} still)"
        status = "" if r.ref_status == "completed" else f"  ref {r.ref_status}"
        print(f"{r.name:13s} {f'{2 * r.elements}, dt/2':>10s} {r.ref_wall:6.0f} "
              f"{probes:>27s} {wr:>20s}  {q or '-'}{status}")
    for r in rows:
        if r.ref_status != "completed":
            print(f"  {r.name}: the reference: {r.ref_status}: {r.ref_message} (compared up to "
                  f"then)")


def ratio(after: float, before: float) -> str:
    return f"{after / before:6.2f}" if before > 0 else "   n/a"


def print_before(rows: list[Row], commit: str) -> None:
    print(f"\nBefore ({commit}) | after (this tree), same invocation, demo by demo")
    print(f"{'demo':13s} {'N, dt ms before':>16s} {'after':>12s}   "
          f"{'loop RTF before':>15s} {'after':>7s} {'ratio':>6s}   "
          f"{'proc RTF before':>15s} {'after':>7s} {'ratio':>6s}")
    print("  (a run that stopped early is timed over what it simulated)")
    for r in rows:
        b = r.before
        if b is None:
            print(f"{r.name:13s} (the run at {commit} failed)")
            continue
        b_proc = b["simulated"] / b["process_wall"]
        status = "".join(f"  {when}: {st}" for when, st in (("before", b["status"]),
                                                             ("after", r.status))
                         if st != "completed")
        was = f"{b['elements']}, {1e3 * b['time_step']:.2f}"
        now = f"{r.elements}, {1e3 * r.dt:.2f}"
        print(f"{r.name:13s} {was:>16s} {now:>12s}   {b['rtf']:15.2f} "
              f"{r.loop_rtf:7.2f} {ratio(r.loop_rtf, b['rtf'])}   {b_proc:15.2f} "
              f"{r.process_rtf:7.2f} {ratio(r.process_rtf, b_proc)}{status}")


# ---------------------------------------------------------------------------- main
def worktree(commit: str) -> tuple[Path, Path]:
    """A detached worktree of ``commit`` in a new temporary folder: (folder, worktree)."""
    tmp = Path(tempfile.mkdtemp(prefix="sloshpin-before-"))
    tree = tmp / "tree"
    proc = subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(tree),
                           commit], capture_output=True, text=True)
    if proc.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        raise SystemExit(f"--before {commit}: git worktree add failed: {proc.stderr.strip()}")
    return tmp, tree


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--demos", nargs="+", metavar="NAME", help="only these demos")
    ap.add_argument("--no-reference", action="store_true",
                    help="skip the runs at 2N elements and dt / 2 (they are slow)")
    ap.add_argument("--before", metavar="COMMIT",
                    help="also time the demos with the code at COMMIT (e.g. a7e4061)")
    args = ap.parse_args()
    demos = bem2d_demos()
    if args.demos:
        known = {d.name: d for d in demos}
        unknown = [n for n in args.demos if n not in known]
        if unknown:
            ap.error(f"not a bem2d demo: {', '.join(unknown)}; the bem2d demos: "
                     f"{', '.join(known)}")
        demos = [known[n] for n in args.demos]
    tmp = tree = env = None
    if args.before:
        tmp, tree = worktree(args.before)
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(
            [str(tree / "src"), *filter(None, [os.environ.get("PYTHONPATH")])])}
    rows = []
    try:
        for d in demos:
            print(f"{d.name} ...", file=sys.stderr, flush=True)
            rows.append(measure(d, not args.no_reference, env, tree))
    finally:
        if tree is not None:
            subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force",
                            str(tree)], capture_output=True)
            shutil.rmtree(tmp, ignore_errors=True)
    print_speed(rows)
    if not args.no_reference:
        print_accuracy(rows)
    if args.before:
        print_before(rows, args.before)


if __name__ == "__main__":
    main()
