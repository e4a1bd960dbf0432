"""Is the default resolution accurate? A grid of tanks, each run at the defaults and again at
twice the resolution and half the step (issue 10's criterion).

Cases (b = 1 m, damping 0.05, g = 9.81): fill / width 0.2, 0.5, 1.0 and 1.5, swayed near
resonance (period 1.1 T_1, amplitude 2 mm) and away from it (1.6 T_1, 20 mm), 10 first
periods each, probes at both walls; and the paper's Fig. 6 cart (M = 356 kg, K = 20000 N/m,
C = 266.83 N s/m) released from 3 % of the width in the tanks of fill / width 0.2 and 0.5,
5 s. For each: the elements and the step the defaults chose, and the differences from the
refined run (sloshpin.reports.refinement_error: probes over their peak, the in-plane force
and moment over the peaks of their excursions, q over its excursion), with a mark where
they exceed 0.5 % (probes, loads) or 0.3 % (q). The sample interval is a whole number of
both runs' steps, so they are compared at the same times.

Usage: python benchmarks/convergence_grid.py [--quick] [--cases NAME ...]
(--quick: 5 periods instead of 10; the full grid takes several minutes on one core.)
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import sloshpin as sp
from sloshpin.reports import refinement_error

ROOT = Path(__file__).resolve().parents[1]
G = 9.81
PEAK, AMPLITUDE = 0.005, 0.003


def first_period(width: float, fill: float) -> float:
    k = math.pi / width
    return 2 * math.pi / math.sqrt(G * k * math.tanh(k * fill))


def sway_case(ratio: float, near: bool, periods: float):
    tank = sp.Tank(width=1.0, height=max(2.5 * ratio, ratio + 0.4), depth=1.0, fill=ratio)
    liquid = sp.Liquid(density=1000.0, damping=0.05)
    t1 = first_period(1.0, ratio)
    motion = sp.sway(0.002, 1.1 * t1) if near else sp.sway(0.02, 1.6 * t1)

    def run(**sim):
        out = sp.Output(probes=(0.0, 1.0), sample_interval=sim.pop("sample"))
        return sp.run_prescribed(tank, liquid, motion, simulation=sp.Simulation(
            duration=periods * t1, gravity=G, **sim), output=out, progress=False)
    return run


def cart_case(ratio: float, duration: float):
    system = sp.load(ROOT / "urdf" / "spring_tank.urdf").with_overrides(
        tank={"fill": ratio, "height": max(2.5 * ratio, ratio + 0.4)},
        joints={"slider": sp.JointElements(stiffness=20000.0, damping=266.83)})

    def run(**sim):
        out = sp.Output(probes=(0.0, 1.0), sample_interval=sim.pop("sample"))
        return sp.run_coupled(system, q0=[0.03], simulation=sp.Simulation(
            duration=duration, gravity=G, **sim), output=out, progress=False)
    return run


def compare(run) -> tuple[dict, dict, dict, float]:
    """(default summary, reference summary, errors, wall s) for a case's runner."""
    t0 = time.perf_counter()
    res = run(sample=None)
    dt, n = res.summary["time_step"], res.summary["elements"]["surface"]
    # the reference samples at the default's sample times: every other step of its own
    ref = run(sample=float(res.t[1] - res.t[0]), elements=2 * n, dt=dt / 2)
    return res, ref, refinement_error(res, ref), time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="5 periods instead of 10")
    ap.add_argument("--cases", nargs="*", help="only these (e.g. sway-0.2-near cart-0.5)")
    args = ap.parse_args()
    periods = 5.0 if args.quick else 10.0
    cases = {}
    for ratio in (0.2, 0.5, 1.0, 1.5):
        for near in (True, False):
            cases[f"sway-{ratio}-{'near' if near else 'away'}"] = sway_case(ratio, near,
                                                                             periods)
    for ratio in (0.2, 0.5):
        cases[f"cart-{ratio}"] = cart_case(ratio, 5.0)
    names = args.cases or list(cases)
    print(f"{'case':16s} {'N':>4s} {'T1/dt':>6s} {'probes %':>14s} {'force %':>8s} "
          f"{'moment %':>8s} {'q %':>6s}  wall s  status")
    for name in names:
        res, ref, err, wall = compare(cases[name])
        t1 = res.summary["first_mode_period"]
        probes = " ".join(f"{100 * e:.3f}{'*' if e > PEAK else ''}" for e in err["probes"])
        q = ("-" if not err["q"] else
             " ".join(f"{100 * e:.3f}{'*' if e > AMPLITUDE else ''}" for e in err["q"]))
        flag = lambda e: f"{100 * e:.3f}{'*' if e > PEAK else ' '}"  # noqa: E731
        print(f"{name:16s} {res.summary['elements']['surface']:4d} "
              f"{t1 / res.summary['time_step']:6.1f} {probes:>14s} {flag(err['force']):>8s} "
              f"{flag(err['moment']):>8s} {q:>6s}  {wall:6.1f}  {res.status}/{ref.status}")
    print("* above 0.5 % (probes, loads) or 0.3 % (q) of the refined run. An impulsive "
          "release (the carts) starts with the surface meeting the walls away from a right "
          "angle: the flow is singular there and the wall elevations converge at about "
          "first order (README: Accuracy and speed).")


if __name__ == "__main__":
    main()
