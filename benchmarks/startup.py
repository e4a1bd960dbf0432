"""Start-up of the ``sloshpin`` command: where the time before the first time step goes.

For ``sloshpin demo NAME`` (default ``sway``, the paper's Fig. 5 case: a prescribed motion
and the 2D BEM), each measured in fresh processes, best of ``--repeat``:

- python + imports: from the process's start (the parent's clock just before it starts the
  child) to the modules imported that a run through the command line imports before it
  reads the scenario (``sloshpin.cli``, ``sloshpin.io.scenario`` and what they import);
- scenario: reading and checking the scenario file (for a coupled demo also the URDF and
  its Pinocchio model);
- model build: the liquid model of each tank (``make_liquid``: mesh, surface operators);
- numba kernel load: ``model.preload()``, the first BEM assembly (the kernels loaded from
  numba's cache);
- first time step: from the process's start to the first step of ``sloshpin demo NAME
  --no-plots --quiet`` run in the process (its set-up included: checks, time step, the
  problem);
- the whole process ``sloshpin demo NAME --no-plots --quiet --out TMP`` (its wall time from
  outside), and the simulated duration divided by it: the whole-process real-time factor
  (beside the loop's own, summary.json's ``real_time_factor``).

Beside each wall time, the process's CPU time (user + system) over the same span: on a busy
machine the wall times grow with the load, the CPU times much less.

``--importtime`` adds the heaviest top-level imports of that process (``python -X
importtime``, cumulative, in one run). Times only: nothing is asserted.

Usage: python benchmarks/startup.py [--demo NAME] [--repeat N] [--importtime]
"""

from __future__ import annotations

# only the standard library up here: the children time sloshpin's imports from a cold start
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time


def _command() -> list[str]:
    """The ``sloshpin`` command: its console script, or ``python -m sloshpin``."""
    script = shutil.which("sloshpin")
    return [script] if script else [sys.executable, "-m", "sloshpin"]


# ---------------------------------------------------------------------------- children
def _child_phases(t_spawn: float, name: str) -> dict:
    """The phases up to the first step, in this (fresh) process: times since t_spawn."""
    import sloshpin.cli  # noqa: F401  (what the command imports before anything else)
    from sloshpin.demos import demo_path
    from sloshpin.io.files import save_result  # noqa: F401  (imported by a run)
    from sloshpin.io.scenario import load_scenario
    from sloshpin.liquid import make_liquid

    t_import, c_import = time.time(), time.process_time()
    sc = load_scenario(demo_path(name))
    t_scenario, c_scenario = time.time(), time.process_time()
    tanks = [(sc.tank, sc.liquid)] if sc.structure is None else [
        (spec.tank, spec.liquid) for spec in sc.structure.system.tanks]
    models = [make_liquid(tank, liquid, sc.simulation) for tank, liquid in tanks]
    t_model, c_model = time.time(), time.process_time()
    for m in models:
        m.preload()
    t_preload, c_preload = time.time(), time.process_time()
    return {"import": (t_import - t_spawn, c_import),
            "scenario": (t_scenario - t_import, c_scenario - c_import),
            "model": (t_model - t_scenario, c_model - c_scenario),
            "preload": (t_preload - t_model, c_preload - c_model),
            "duration": sc.simulation.duration, "models": [m.name for m in models]}


def _child_first_step(t_spawn: float, name: str, out: str) -> dict:
    """The command line's own run in this process; the time of its first step since
    t_spawn, taken where the run hands its problem to the integrator."""
    import sloshpin.runs as runs
    from sloshpin import cli

    integrate, first = runs.integrate, []

    def timed(*args, **kwargs):
        first.append((time.time() - t_spawn, time.process_time()))
        return integrate(*args, **kwargs)

    runs.integrate = timed
    code = cli.main(["demo", name, "--no-plots", "--quiet", "--out", out])
    return {"first_step": first[0], "exit": code}


def _spawn(mode: str, name: str, out: str = "") -> dict:
    t_spawn = time.time()
    proc = subprocess.run([sys.executable, __file__, "--child", mode, repr(t_spawn), name,
                           out], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


# ---------------------------------------------------------------------------- parent
def whole_process(name: str, repeat: int) -> tuple[float, float, dict]:
    """Best wall and CPU times (s) of the whole command, and the last run's summary.json."""
    wall, cpu, summary = float("inf"), float("inf"), {}
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            t0, r0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run(_command() + ["demo", name, "--no-plots", "--quiet", "--out", tmp],
                           check=True, capture_output=True, cwd=tmp)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            wall = min(wall, time.perf_counter() - t0)
            cpu = min(cpu, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
            with open(os.path.join(tmp, "summary.json"), encoding="utf-8") as f:
                summary = json.load(f)
    return wall, cpu, summary


def import_breakdown(name: str, threshold: float = 0.01) -> list[tuple[float, str]]:
    """(cumulative s, module) of the top-level imports of one run of the command that take
    at least ``threshold`` s, heaviest first."""
    with tempfile.TemporaryDirectory() as tmp:
        proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "sloshpin", "demo",
                               name, "--no-plots", "--quiet", "--out", tmp],
                              check=True, capture_output=True, text=True, cwd=tmp)
    rows = []
    for line in proc.stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        _, cumulative, module = line.split("|")
        if module.startswith("  "):  # nested: counted in its top-level importer
            continue
        rows.append((int(cumulative) * 1e-6, module.strip()))
    return sorted((r for r in rows if r[0] >= threshold), reverse=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--demo", default="sway", help="a bundled demo (default sway)")
    ap.add_argument("--repeat", type=int, default=3, help="processes per measure, best of")
    ap.add_argument("--importtime", action="store_true",
                    help="also list the heaviest top-level imports")
    ap.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        mode, t_spawn, name, out = args.child
        t_spawn = float(t_spawn)
        if mode == "phases":
            print(json.dumps(_child_phases(t_spawn, name)))
        else:
            print(json.dumps(_child_first_step(t_spawn, name, out)))
        return

    keys = ("import", "scenario", "model", "preload")
    phases = [_spawn("phases", args.demo) for _ in range(args.repeat)]
    best = {k: [min(p[k][i] for p in phases) for i in (0, 1)] for k in keys}
    to_first = [min(sum(p[k][i] for k in keys) for p in phases) for i in (0, 1)]
    with tempfile.TemporaryDirectory() as tmp:
        steps = [_spawn("first", args.demo, tmp) for _ in range(args.repeat)]
    first_step = [min(s["first_step"][i] for s in steps) for i in (0, 1)]
    wall, cpu, summary = whole_process(args.demo, args.repeat)
    duration = phases[0]["duration"]
    print(f"`sloshpin demo {args.demo}` ({', '.join(phases[0]['models'])}; {duration:g} s "
          f"simulated), best of {args.repeat} fresh processes, wall (CPU) s:")
    rows = [("python + imports:", best["import"], ""),
            ("scenario:", best["scenario"], ""),
            ("model build:", best["model"], ""),
            ("numba kernel load:", best["preload"], "model.preload(), the first BEM assembly"),
            ("sum of these:", to_first, ""),
            ("first time step at:", first_step,
             "from the process's start, through the command line"),
            ("whole process:", (wall, cpu),
             f"sloshpin demo {args.demo} --no-plots --quiet --out TMP")]
    for label, (w, c), note in rows:
        print(f"  {label:26s}{w:6.3f} ({c:5.3f})" + (f"   {note}" if note else ""))
    print(f"  whole-process real time:  {duration / wall:6.2f} x  (simulated s per wall s; "
          f"the loop alone: {summary['real_time_factor']:.2f} x)")
    if args.importtime:
        print("  heaviest top-level imports (cumulative, one process):")
        for seconds, module in import_breakdown(args.demo):
            print(f"    {seconds:6.3f} s  {module}")


if __name__ == "__main__":
    main()
