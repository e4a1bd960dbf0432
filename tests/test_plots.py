"""The standard figures: four readable PNG files, also for runs without probes or cut short."""

from __future__ import annotations

import dataclasses

import pytest

from sloshpin import Liquid, Output, Simulation, Tank, pitch, run_prescribed, sway
from sloshpin.viz.plots import plot_result

NAMES = ["elevation.png", "surface.png", "wrench.png", "energy.png"]
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def result():
    return run_prescribed(Tank(1.0, 1.0, 0.5, 0.5), Liquid(damping=0.05), sway(0.01, 1.6),
                          simulation=Simulation(duration=0.3, elements=12),
                          output=Output(probes=(0.05, 0.5)), progress=False)


def test_plots_write_the_four_pngs(tmp_path, result):
    paths = plot_result(result, tmp_path / "plots")
    assert [p.name for p in paths] == NAMES
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(PNG) and len(data) > 10_000, p.name


def test_no_directory_writes_nothing(result):
    assert plot_result(result) == []


def test_without_probes_and_cut_short(tmp_path):
    # no probes: the elevation plot shows the walls; max_slope tiny: a run of a few samples
    r = run_prescribed(Tank(1.0, 1.0, 0.5, 0.5), Liquid(), pitch(0.02, 1.2),
                       simulation=Simulation(duration=0.3, elements=12, max_slope=0.003),
                       progress=False)
    assert r.status == "breakdown" and r.probe_x.size == 0
    assert [p.name for p in plot_result(r, tmp_path)] == NAMES


def test_a_single_sample(tmp_path, result):
    one = dataclasses.replace(result, **{k: v[:1] if k not in ("probe_x", "surface_x") else v
                                         for k, v in result.arrays().items()})
    assert one.t.size == 1 and one.surface_elevation.shape[0] == 1
    assert [p.name for p in plot_result(one, tmp_path)] == NAMES
