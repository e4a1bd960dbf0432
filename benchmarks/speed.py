"""Speed of the liquid model on the paper's Fig. 5 case, on one core.

Prints the real-time factor (simulated seconds per wall-clock second) of the whole run, the
time of one right-hand-side evaluation (and of one with the wrench W0 + H a), and those
times divided by the time of one LU factorisation of the same BEM matrix, with the share of
each stage of an evaluation.

Usage: python benchmarks/speed.py [--elements N] [--duration S]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.linalg import lu_factor
from threadpoolctl import threadpool_limits

import sloshpin as sp
from sloshpin.liquid.bem2d.bem import MixedProblem, assemble


def best_time(fn, repeat: int = 200) -> float:
    """Median wall time of ``fn()`` over ``repeat`` calls, s."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", type=int, default=sp.Simulation().elements)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()

    tank = sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
    liquid = sp.Liquid(density=1000.0, damping=0.05)
    motion = sp.sway(0.025, 1.6)
    sim = sp.Simulation(duration=args.duration, elements=args.elements, gravity=9.8)
    out = sp.Output(probes=(0.05,))
    sp.run_prescribed(tank, liquid, motion, sp.Initial(), sp.Simulation(
        duration=0.05, elements=args.elements, gravity=9.8), out, progress=False)  # JIT warm-up
    res = sp.run_prescribed(tank, liquid, motion, sp.Initial(), sim, out, progress=False)
    rtf = res.summary["real_time_factor"]

    model = sp.Bem2dLiquid(tank, liquid, 9.8, sp.Discretisation(elements=args.elements))
    n = res.surface_elevation.shape[1]
    y = np.concatenate([res.surface_elevation[-1], np.zeros(n)])
    kin = motion.tank_state(1.0, 9.8)[0]
    m = model.mesh
    slot_xy = m.slot_coordinates(y[:n])
    point_xy = m.point_coordinates(slot_xy)
    infl = assemble(m.topology, slot_xy, point_xy)
    a = np.hstack([-infl.g[:, m.surface_slots], infl.k[:, m.free_points]])

    # one core, as in a run (run_prescribed limits BLAS to one thread; numba is serial)
    limit = threadpool_limits(limits=1, user_api="blas")
    t_lu = best_time(lambda: lu_factor(a, check_finite=False))
    t_asm = best_time(lambda: assemble(m.topology, slot_xy, point_xy))
    t_fac = best_time(lambda: MixedProblem(infl, np.arange(n), m.surface_slots, m.wall_slots,
                                           m.free_points))
    t_rhs = best_time(lambda: model.evaluate(y, kin))
    t_wr = best_time(lambda: model.evaluate(y, kin, wrench=True))
    limit.restore_original_limits()
    steps = res.summary["time_step"]
    print(f"Fig. 5 case (A = 25 mm, T_p = 1.6 s), N = {args.elements} free-surface elements, "
          f"BEM matrix {a.shape[0]} x {a.shape[1]}, dt = {steps:.5f} s "
          f"(T_1/{2 * math.pi / tank.natural_frequency(1, 9.8) / steps:.0f}), RK4")
    print(f"  real-time factor:                {rtf:8.2f}  (simulated s per wall s, "
          f"{args.duration} s run, one core)")
    print(f"  one LU factorisation:            {t_lu * 1e6:8.1f} us")
    print(f"  one RHS evaluation:              {t_rhs * 1e6:8.1f} us = {t_rhs / t_lu:6.1f} LU")
    print(f"  one RHS with wrench W0 + H a:    {t_wr * 1e6:8.1f} us = {t_wr / t_lu:6.1f} LU")
    print(f"    assembly of G and K:           {t_asm * 1e6:8.1f} us = {t_asm / t_lu:6.1f} LU "
          f"({100 * t_asm / t_rhs:.0f} % of an RHS)")
    print(f"    matrix build + LU:             {t_fac * 1e6:8.1f} us = {t_fac / t_lu:6.1f} LU "
          f"({100 * t_fac / t_rhs:.0f} %)")
    rest = t_rhs - t_asm - t_fac
    print(f"    the rest (solve, rates):       {rest * 1e6:8.1f} us = {rest / t_lu:6.1f} LU "
          f"({100 * rest / t_rhs:.0f} %)")


if __name__ == "__main__":
    main()
