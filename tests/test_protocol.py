"""Every liquid model behind the one protocol behaves as its physics says, and fails where
its inputs do not fit (found by a review of the restructuring)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import sloshpin
from sloshpin.liquid import TankKinematics

ROOT = Path(__file__).resolve().parents[1]
TANK = sloshpin.Tank(width=1.0, height=1.0, depth=0.5, fill=0.5)
G = 9.81


@pytest.mark.parametrize("model", ["frozen", "none"])
def test_rigid_and_absent_liquids_take_a_harmonic_motion(model):
    """A rigid liquid under a prescribed sway pushes back with -m a exactly (m = rho b h E);
    no liquid, with nothing."""
    amp, period = 0.01, 1.6
    res = sloshpin.run_prescribed(TANK, sloshpin.Liquid(model=model), sloshpin.sway(amp, period),
                                  simulation=sloshpin.Simulation(duration=0.5, gravity=G),
                                  progress=False)
    assert res.status == "completed", res.message
    w = 2 * math.pi / period
    a_x = -amp * w * w * np.sin(w * res.t)
    mass = 0.0 if model == "none" else 1000.0 * TANK.volume
    np.testing.assert_allclose(res.wrench[:, 0], -mass * a_x, rtol=0, atol=1e-9)  # identity
    np.testing.assert_allclose(res.wrench[:, 2], -mass * G, rtol=0, atol=1e-9)


@pytest.mark.parametrize("velocity, omega", [((0.0, 1.0, 0.0), (0.0, 0.0, 0.0)),
                                             ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
                                             ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
                                             ((0.3, 0.7, -0.2), (0.4, 0.0, -0.5))])
def test_bem2d_kinetic_energy_counts_the_motion_out_of_its_plane(velocity, omega):
    """With a still, flat surface and no rotation about y, the liquid moves as a rigid body:
    its kinetic energy is (1/2) v^T I6 v, the frozen liquid's, in-plane part included."""
    kin = TankKinematics(np.array(velocity), np.array(omega), np.array([0.0, 0.0, -G]))
    liquid = sloshpin.Liquid()
    bem = sloshpin.make_liquid(TANK, liquid, sloshpin.Simulation(elements=24, gravity=G))
    frozen = sloshpin.make_liquid(TANK, sloshpin.Liquid(model="frozen"),
                                  sloshpin.Simulation(gravity=G))
    k_bem = bem.energy(bem.state0(sloshpin.Initial(), kin), kin)[0]
    k_rigid = frozen.energy(frozen.state0(sloshpin.Initial(), kin), kin)[0]
    assert k_rigid > 1.0
    # the in-plane translation is the BEM's own (exact for a flat surface: phi = U.r)
    assert k_bem == pytest.approx(k_rigid, rel=1e-9)


def test_a_callers_linalg_error_is_not_a_breakdown():
    system = sloshpin.load(ROOT / "urdf" / "pendulum_tank.urdf")

    def torque(t, q, v, state):
        return np.linalg.solve(np.zeros((1, 1)), [1.0])

    with pytest.raises(np.linalg.LinAlgError):
        sloshpin.run_coupled(system, [0.1], controller=sloshpin.CallableTorque(torque),
                             simulation=sloshpin.Simulation(duration=0.05, elements=12),
                             progress=False)


def test_a_table_that_drops_the_tank_faster_than_gravity_is_refused(tmp_path):
    """A 2 mm dip over 12 ms in a 10 s table: the spline accelerates the tank down at more
    than g, between rows that 200 samples of the whole run would miss."""
    t = np.concatenate([np.linspace(0.0, 5.0, 6), [5.044, 5.050, 5.056], np.linspace(5.1, 10, 6)])
    z = np.where(np.abs(t - 5.05) < 1e-9, -0.002, 0.0)
    rows = "\n".join(f"{a:.6f},0,{b:.6f},0" for a, b in zip(t, z, strict=True))
    table = tmp_path / "dip.csv"
    table.write_text("t,x,z,theta\n" + rows + "\n")
    motion = sloshpin.TableMotion.from_csv(table)
    acc = min(motion.kinematics(s)[2][1] for s in np.linspace(5.0, 5.1, 2001))
    assert acc < -G  # the case is what it says
    with pytest.raises(sloshpin.InputError, match="faster than gravity"):
        sloshpin.run_prescribed(TANK, sloshpin.Liquid(), motion,
                                simulation=sloshpin.Simulation(duration=10.0, elements=12),
                                progress=False)


def test_free_fall_breaks_a_free_surface_at_once():
    system = sloshpin.load(ROOT / "urdf" / "floating_tank.urdf", root="free-flyer")
    res = sloshpin.run_coupled(system, [0, 0, 0, 0, 0, 0, 1],
                               simulation=sloshpin.Simulation(duration=0.1, dt=0.01,
                                                              elements=16),
                               progress=False)
    assert res.status == "breakdown"
    assert res.breakdown.t == 0.0
    assert "effective gravity" in res.breakdown.reason


@pytest.mark.parametrize("make, key", [
    (lambda: sloshpin.run_prescribed(
        TANK, sloshpin.Liquid(), None, sloshpin.Initial(surface="mode", mode=3,
                                                        surface_amplitude=0.01),
        sloshpin.Simulation(duration=0.1, elements=12), progress=False), "initial.mode"),
    (lambda: sloshpin.run_prescribed(
        TANK, sloshpin.Liquid(model="frozen"), None,
        sloshpin.Initial(surface="mode1", surface_amplitude=0.01),
        sloshpin.Simulation(duration=0.1), progress=False), r"\[initial\]"),
    (lambda: sloshpin.Simulation(duration=0.05, dt=1.0), "simulation.dt"),
])
def test_inputs_a_model_cannot_honour_are_refused(make, key):
    with pytest.raises(sloshpin.InputError, match=key):
        make()


def test_no_liquid_means_no_payload():
    system = sloshpin.load(ROOT / "urdf" / "pendulum_tank.urdf").with_overrides(
        liquid={"model": "none"})
    model = sloshpin.payload_model(system)
    assert sum(i.mass for i in model.inertias) == pytest.approx(
        sum(i.mass for i in system.model.inertias), rel=1e-15)
