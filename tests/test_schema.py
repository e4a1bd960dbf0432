"""One source for the scenario keys: the README's tables, ``sloshpin keys`` and the error
messages come from the settings dataclasses and :mod:`sloshpin.io.schema`."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import sloshpin
from sloshpin.cli import main
from sloshpin.io import schema
from sloshpin.runs import STEPS_PER_PERIOD, smoothing_steps, time_step
from sloshpin.settings import key_docs

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_key_tables_are_the_generated_ones():
    text = README.read_text(encoding="utf-8")
    assert schema.update_readme(text) == text, (
        "the README's key tables differ from sloshpin.io.schema: regenerate them with "
        "`python -m sloshpin.io.schema README.md`")
    for table in schema.TABLES:
        assert f"<!-- keys: {table} -->" in text, table


def test_the_default_time_step_is_the_one_documented():
    """The key texts say min(T_1 / 30, 1 / omega_max) and smoothing every T_1 / 10; the code
    must use them (the step's text once said / 100 while the code used / 50)."""
    dt_doc = next(d for d in key_docs(sloshpin.Simulation) if d.name == "dt")
    assert dt_doc.default == f"min(T_1 / {STEPS_PER_PERIOD}, 1 / omega_max)"
    assert "omega_max^2 = g pi elements / width" in dt_doc.allowed
    # the mesh's cap binds at 40 elements, T_1 / 30 at 16 in a deep tank
    for fill, n in ((0.5, 40), (1.0, 16)):
        tank = sloshpin.Tank(width=1.0, height=2.0, depth=1.0, fill=fill)
        sim = sloshpin.Simulation(gravity=9.8, elements=n)
        liquid = sloshpin.make_liquid(tank, sloshpin.Liquid(), sim)
        omega_max = math.sqrt(9.8 * math.pi * n / 1.0)
        expected = min(liquid.first_period() / 30, 1.0 / omega_max)
        assert time_step(sim, liquid) == pytest.approx(expected, rel=1e-12)
        assert (expected == 1.0 / omega_max) == (n == 40)
        dt = time_step(sim, liquid)
        assert smoothing_steps(sim, liquid, dt) == max(1, round(liquid.first_period() / 10 / dt))
    smoothing = next(d for d in key_docs(sloshpin.Simulation) if d.name == "smoothing_every")
    assert smoothing.default == "T_1 / 10 in time" and sloshpin.Simulation().smoothing_every is None
    assert smoothing_steps(sloshpin.Simulation(smoothing_every=3), liquid, 0.01) == 3


def test_keys_command_lists_every_table(capsys):
    assert main(["keys"]) == 0
    out = capsys.readouterr().out
    for table, docs in schema.TABLES.items():
        assert f"[{table}]" in out
        for d in docs:
            assert d.name in out
    assert main(["keys", "simulation"]) == 0
    assert "smoothing_every" in capsys.readouterr().out
    assert main(["keys", "nonsense"]) == 2


def test_an_error_quotes_the_key_text(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text("[tank]\nwidth = 1.0\nheight = 1.0\ndepth = 1.0\n", encoding="utf-8")
    with pytest.raises(sloshpin.InputError, match=r"fill: m; 0 < fill < height"):
        sloshpin.load_scenario(p)
