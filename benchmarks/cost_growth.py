"""How the cost of the bem2d liquid grows with the elements (issue 10's cost-growth table).

The paper's Fig. 5 tank (1 m wide, 1 m high, 1 m deep, half full; water, damping 0.05), at
N = 20 to 160 free-surface elements, at a mildly disturbed surface xi = fill + 0.02
cos(pi (x / b + 1/2)) with Phi = 0 and the Fig. 5 sway's kinematics (the tank moving at 0.1 m/s
along x, not rotating, g = 9.8). For each N it prints the BEM matrix size M, the time of one
LU factorisation of the dense M x M matrix a stage factorises (``scipy.linalg.lu_factor`` of
``Bem2dLiquid.system_matrix``), of one right-hand-side evaluation without and with the
wrench W0 + H a, their ratios to the LU, and the log-log slope of each time against N (a
least-squares line through log N, log t over N >= 40, where the fixed costs no longer
dominate). One BLAS thread; each time is the median of repeated calls, the LU and the two
evaluations timed in turn so that the machine's load weighs on them alike.

The numbers are noisy: this machine has 2 cores shared with other jobs (medians; the slopes
move from run to run; --best takes the fastest call instead, which the load inflates
less). Nothing is asserted.

Usage: python benchmarks/cost_growth.py [--elements N ...] [--budget S] [--best]
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from scipy.linalg import lu_factor
from speed import median_times  # benchmarks/speed.py, beside this script
from threadpoolctl import threadpool_limits

import sloshpin as sp

ELEMENTS = (20, 30, 40, 60, 80, 120, 160)
FIT_FROM = 40  # the slopes are fitted over N >= this


def times(n: int, budget: float, stat=np.median) -> tuple[int, float, float, float]:
    """(M, one LU, one RHS, one RHS with the wrench) at N = ``n``, s."""
    tank = sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
    liquid = sp.Liquid(density=1000.0, damping=0.05)
    model = sp.Bem2dLiquid(tank, liquid, 9.8, sp.Discretisation(elements=n))
    b = tank.width
    xi = tank.fill + 0.02 * np.cos(math.pi * (model.x / b + 0.5))
    state = np.concatenate([xi, np.zeros_like(xi)])
    kin = sp.TankKinematics(np.array([0.1, 0.0, 0.0]), np.zeros(3), np.array([0.0, 0.0, -9.8]))
    a = model.system_matrix(state)
    with threadpool_limits(limits=1, user_api="blas"):
        t_lu, t_rhs, t_wr = median_times([lambda: lu_factor(a, check_finite=False),
                                          lambda: model.evaluate(state, kin),
                                          lambda: model.evaluate(state, kin, wrench=True)],
                                         budget, stat=stat)
    return a.shape[0], t_lu, t_rhs, t_wr


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", type=int, nargs="+", default=list(ELEMENTS), metavar="N")
    ap.add_argument("--budget", type=float, default=1.5,
                    help="seconds of repeated calls per N (default 1.5)")
    ap.add_argument("--best", action="store_true",
                    help="the fastest call instead of the median (steadier on a loaded machine)")
    args = ap.parse_args()
    stat, what = (np.min, "fastest calls") if args.best else (np.median, "medians")
    ns = sorted(args.elements)
    rows = [(n, *times(n, args.budget, stat)) for n in ns]
    print(f"bem2d cost against N, Fig. 5 tank (b = h = 1 m, fill 0.5 m), one BLAS thread, "
          f"{what}")
    print(f"{'N':>5s} {'M':>5s} {'M/N':>5s} {'LU us':>9s} {'RHS us':>9s} {'RHS+W us':>9s} "
          f"{'RHS/LU':>7s} {'RHS+W/LU':>9s} {'W extra/LU':>11s}")
    for n, m, t_lu, t_rhs, t_wr in rows:
        print(f"{n:5d} {m:5d} {m / n:5.2f} {1e6 * t_lu:9.1f} {1e6 * t_rhs:9.1f} "
              f"{1e6 * t_wr:9.1f} {t_rhs / t_lu:7.2f} {t_wr / t_lu:9.2f} "
              f"{(t_wr - t_rhs) / t_lu:11.2f}")
    fit = [r for r in rows if r[0] >= FIT_FROM]
    if len(fit) >= 2:
        log_n = np.log([r[0] for r in fit])
        slopes = [np.polyfit(log_n, np.log([r[k] for r in fit]), 1)[0] for k in (1, 2, 3, 4)]
        print(f"log-log slope against N over N >= {FIT_FROM}: M {slopes[0]:.2f}, "
              f"LU {slopes[1]:.2f}, RHS {slopes[2]:.2f}, RHS with wrench {slopes[3]:.2f}")
        print("  (a dense LU grows as M^3, a dense assembly and triangular solves as M^2; "
              "M grows as N here)")


if __name__ == "__main__":
    main()
