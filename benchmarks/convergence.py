"""Convergence of the nonlinear liquid under refinement of elements and time step.

Runs a prescribed-sway case at several free-surface resolutions N and time steps, and prints
the probe elevation's error against the finest run (max over time, as a fraction of the
finest run's peak elevation) with the observed order of convergence between successive
refinements. Cases: the paper's Fig. 5 (A = 25 mm, T_p = 1.6 s) and sway near resonance
(T_p = 1.05 T_1, where crests grow large).

Usage: python benchmarks/convergence.py [fig5|resonance|energy] [--quick]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import sloshpin as sp

G = 9.8


def fig5_case(period: float = 1.6, amplitude: float = 0.025, duration: float = 10.0):
    tank = sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
    liquid = sp.Liquid(density=1000.0, damping=0.05)
    return tank, liquid, sp.sway(amplitude, period), duration


def run(tank, liquid, motion, duration, elements, dt, sample, smoothing_every=10):
    sim = sp.Simulation(duration=duration, dt=dt, elements=elements, gravity=G,
                        smoothing_every=smoothing_every)
    t0 = time.perf_counter()
    res = sp.run_prescribed(tank, liquid, motion, sp.Initial(), sim,
                            sp.Output(probes=(0.05,), sample_interval=sample), progress=False)
    return res, time.perf_counter() - t0


def study(tank, liquid, motion, duration, elements, dts, label):
    t1 = 2 * math.pi / tank.natural_frequency(1, G)
    print(f"\n== {label}: T_1 = {t1:.4f} s, duration {duration} s, probe 0.05 m from the "
          f"left wall")
    print("-- refinement in elements (dt = T_1/200, smoothing every T_1/10):")
    runs = []
    for n in elements:
        res, wall = run(tank, liquid, motion, duration, n, t1 / 200, t1 / 20, 20)
        runs.append(res)
        print(f"   N = {n:4d}: status {res.status}, peak |eta| = "
              f"{np.abs(res.probe_elevation[:, 0] - tank.fill).max() * 1e3:.3f} mm, "
              f"wall {wall:.1f} s {res.message}")
    _errors(runs, elements, tank, "N")
    # a whole number of T_1, so that every step size samples at the same times (T_1/20)
    dur = t1 * max(1, round(duration / t1))
    print(f"-- refinement in time step (N = {elements[-2]}, {dur:.3f} s, smoothing every T_1/10):")
    runs = []
    for k in dts:
        # smoothing every T_1/10 whatever the step, so that only dt changes
        res, wall = run(tank, liquid, motion, dur, elements[-2], t1 / k, t1 / 20, k // 10)
        runs.append(res)
        print(f"   dt = T_1/{k:<4d}: status {res.status}, wall {wall:.1f} s")
    _errors(runs, dts, tank, "1/dt")


def _errors(runs, levels, tank, name):
    # a run that broke down is no level of a refinement study: report it and leave it out
    kept = [(r, lev) for r, lev in zip(runs, levels, strict=True) if r.status == "completed"]
    for r, lev in zip(runs, levels, strict=True):
        if r.status != "completed":
            print(f"   {name} = {lev}: left out of the study ({r.status}: {r.message})")
    if len(kept) < 2:
        print("   fewer than two completed runs: no errors to report")
        return
    runs, levels = [r for r, _ in kept], [lev for _, lev in kept]
    # every run of a study samples at the same times (checked), so they compare directly
    n = min(r.t.size for r in runs)
    for r in runs:
        assert np.allclose(r.t[:n], runs[-1].t[:n], rtol=0, atol=1e-9), "sample times differ"
    curves = [r.probe_elevation[:n, 0] - tank.fill for r in runs]
    peak = np.abs(curves[-1]).max()
    errs = []
    for c, lev in zip(curves[:-1], levels[:-1], strict=True):
        e = np.abs(c - curves[-1]).max() / peak
        errs.append(e)
        print(f"   {name} = {lev}: max error vs finest = {100 * e:.4f} % of the peak")
    for i in range(len(errs) - 1):
        ratio = levels[i + 1] / levels[i]
        # error against the finest run: e_i ~ C lev_i^-p (finest run taken as exact)
        if errs[i + 1] > 0:
            p = math.log(errs[i] / errs[i + 1]) / math.log(ratio)
            print(f"   observed order between {name} = {levels[i]} and {levels[i + 1]}: {p:.2f}")


def energy_study(quick: bool):
    """Energy drift of free nonlinear sloshing (no damping, no smoothing) under refinement."""
    tank = sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
    liquid = sp.Liquid(density=1000.0, damping=0.0)
    t1 = 2 * math.pi / tank.natural_frequency(1, G)
    print(f"\n== energy: mode-1 start, amplitude 0.05 m (10 % of h), five periods "
          f"({5 * t1:.2f} s), damping 0, no smoothing")
    prev = None
    for n, k in ((20, 50), (40, 100), (80, 200))[: 2 if quick else 3]:
        sim = sp.Simulation(duration=5 * t1, dt=t1 / k, elements=n, gravity=G, smoothing_every=0)
        res = sp.run_prescribed(tank, liquid, None, sp.Initial("mode1", 0.05), sim,
                                sp.Output(sample_interval=t1 / 20), progress=False)
        e = res.total_energy
        drift = np.abs(e - e[0]).max() / e[0]
        line = f"   N = {n}, dt = T_1/{k}: max |E - E0| / E0 = {100 * drift:.4f} %"
        if prev is not None:
            line += f", observed order {math.log(prev / drift) / math.log(2):.2f}"
        print(line)
        prev = drift


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", nargs="?", default="all", choices=("all", "fig5", "resonance",
                                                              "energy"))
    ap.add_argument("--quick", action="store_true", help="coarser levels, shorter runs")
    args = ap.parse_args()
    elements = (20, 40, 60) if args.quick else (20, 30, 40, 60, 80, 120)
    dts = (20, 40, 80, 160, 320) if not args.quick else (20, 40, 80, 160)
    if args.case in ("all", "fig5"):
        tank, liquid, motion, duration = fig5_case(duration=6.0 if args.quick else 10.0)
        study(tank, liquid, motion, duration, elements, dts, "Fig. 5, A = 25 mm, T_p = 1.6 s")
    if args.case in ("all", "resonance"):
        tank = sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
        t1 = 2 * math.pi / tank.natural_frequency(1, G)
        tank, liquid, motion, duration = fig5_case(period=1.05 * t1, amplitude=0.005,
                                                   duration=6.0 if args.quick else 10.0)
        study(tank, liquid, motion, duration, elements, dts,
              f"near resonance, A = 5 mm, T_p = 1.05 T_1 = {1.05 * t1:.4f} s")
    if args.case in ("all", "energy"):
        energy_study(args.quick)


if __name__ == "__main__":
    main()
