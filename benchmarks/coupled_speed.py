"""Speed of coupled runs: the spring-tank, pendulum, UR5 and Panda carry demos, on one core.

Prints each demo's real-time factor (simulated seconds per wall-clock second, over the first
DURATION seconds, or the whole demo if shorter), one coupled stage against one LU of a matrix
the size of the BEM's, and the split of one coupled stage between the liquid (BEM with the wrench
W0 + H a) and the structure side (Pinocchio's M, b, J and drifts, and the n x n solve), with
the Pinocchio calls alone.

Usage: python benchmarks/coupled_speed.py [--duration S] [--demos NAME ...]
"""

from __future__ import annotations

import argparse

import numpy as np
import pinocchio as pin
from scipy.linalg import lu_factor
from speed import best_time  # benchmarks/speed.py, beside this script
from threadpoolctl import threadpool_limits

import sloshpin as sp
from sloshpin.coupling import CoupledModel
from sloshpin.demos import demo_path
from sloshpin.liquid import Bem2dLiquid, Discretisation, TankKinematics
from sloshpin.liquid.bem2d import PlaneKinematics


def stage_split(sc: sp.Scenario) -> tuple[float, float, float, float, int]:
    """(coupled stage, liquid part, Pinocchio calls, one LU) times, s, at the scenario's
    start, and the BEM's matrix size m; the LU is of a dense m x m matrix."""
    st = sc.structure
    system = st.system
    g = sc.simulation.gravity
    liq = Bem2dLiquid(system.tank, system.liquid, g,
                      Discretisation(elements=sc.simulation.elements))
    cm = CoupledModel(system, liq, st.controller, g)
    q0, v0 = np.asarray(st.q0), np.asarray(st.v0) + 0.1
    yl = liq.initial_state(liq.initial_surface("mode", 0.1 * system.tank.fill),
                           PlaneKinematics(np.zeros(2), 0.0, np.array([0.0, -g])))
    kin = TankKinematics(np.array([0.1, 0.0, 0.0]), np.array([0.0, 0.2, 0.0]),
                         np.array([0.0, 0.0, -g]))
    model, data, fid = cm.model, cm.data, cm.frame

    def pinocchio_calls():  # what one coupled stage asks of Pinocchio
        pin.computeFrameJacobian(model, data, q0, fid, pin.LOCAL)
        pin.forwardKinematics(model, data, q0, v0, np.zeros(model.nv))
        pin.updateFramePlacement(model, data, fid)
        pin.getFrameVelocity(model, data, fid, pin.LOCAL)
        pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL)
        pin.crba(model, data, q0)
        pin.nonLinearEffects(model, data, q0, v0)

    with threadpool_limits(limits=1, user_api="blas"):
        t_stage = best_time(lambda: cm.evaluate(0.0, q0, v0, yl))
        t_liquid = best_time(lambda: liq.evaluate(yl, kin, wrench=True, energy=False))
        t_pin = best_time(pinocchio_calls)
        m = liq.mesh.topology.n_points
        a = np.random.default_rng(0).standard_normal((m, m)) + m * np.eye(m)
        t_lu = best_time(lambda: lu_factor(a, check_finite=False))
    return t_stage, t_liquid, t_pin, t_lu, m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.5, help="simulated s per demo")
    ap.add_argument("--demos", nargs="+", metavar="NAME",
                    default=["spring-tank", "pendulum", "ur5-carry", "panda-carry"])
    args = ap.parse_args()
    for name in args.demos:
        sc = sp.load_scenario(demo_path(name))
        sim = sc.simulation
        duration = min(args.duration, sim.duration)
        sc.simulation = sp.Simulation(**{**sim.__dict__, "duration": duration})
        res = sp.run(sc, progress=False)
        t_stage, t_liquid, t_pin, t_lu, m = stage_split(sc)
        other = t_stage - t_liquid
        print(f"{name}: {res.status} over {res.t[-1]:.2f} s, dt = "
              f"{res.summary['time_step'] * 1e3:.2f} ms, "
              f"N = {res.summary['elements']['surface']}")
        print(f"  real-time factor:            {res.summary['real_time_factor']:7.2f}")
        print(f"  one coupled stage:           {t_stage * 1e6:7.0f} us "
              f"= {t_stage / t_lu:.1f} LU of {m} x {m}")
        print(f"    liquid (BEM + wrench):     {t_liquid * 1e6:7.0f} us "
              f"({100 * t_liquid / t_stage:.0f} %)")
        print(f"    structure side, all:       {other * 1e6:7.0f} us "
              f"({100 * other / t_stage:.0f} %)")
        print(f"    of which Pinocchio calls:  {t_pin * 1e6:7.1f} us "
              f"({100 * t_pin / t_stage:.1f} %)")


if __name__ == "__main__":
    main()
