"""sloshpin.housner (the comparison curve of the spring-tank demo) against the independent
two-mass model of tests/coupled_theory.py (its own Lagrangian assembly and eigen-solution)."""

from __future__ import annotations

import coupled_theory as ct
import numpy as np

from sloshpin import Liquid, Tank
from sloshpin.housner import HousnerModel, spring_cart_response


def test_masses_and_frequency_match_the_oracle():
    hm = HousnerModel.of(Tank(1.0, 1.0, 1.0, 0.5), Liquid(1000.0, 0.05), 9.8)
    ref = ct.housner_model(1.0, 0.5, 1.0, 1000.0, g=9.8)
    np.testing.assert_allclose(hm.m0, ref.m_0, rtol=1e-12)
    np.testing.assert_allclose(hm.m1, ref.m_n[0], rtol=1e-12)
    np.testing.assert_allclose(hm.omega1, ref.omega[0], rtol=1e-12)


def test_cart_response_matches_the_oracle():
    t = np.linspace(0.0, 10.0, 501)
    hm = HousnerModel.of(Tank(1.0, 1.0, 1.0, 0.5), Liquid(1000.0, 0.05), 9.8)
    oracle = ct.spring_cart(model="housner", g=9.8)
    x = spring_cart_response(hm, 356.0, 20000.0, 266.83, oracle.mu, 0.1, t)
    ref = ct.response(oracle, t, [0.1]).q[:, 0]
    assert np.max(np.abs(x - ref)) < 1e-6 * 0.1, np.max(np.abs(x - ref))
