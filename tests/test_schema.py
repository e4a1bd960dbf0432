"""One source for the scenario keys: the README's tables, ``sloshpin keys`` and the error
messages come from the settings dataclasses and :mod:`sloshpin.io.schema`."""

from __future__ import annotations

from pathlib import Path

import pytest

import sloshpin
from sloshpin.cli import main
from sloshpin.io import schema
from sloshpin.runs import STEPS_PER_PERIOD, time_step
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
    """The key text says T_1 / 50; the code must use it (it once said / 100, used / 50)."""
    dt_doc = next(d for d in key_docs(sloshpin.Simulation) if d.name == "dt")
    assert dt_doc.default == f"T_1 / {STEPS_PER_PERIOD}"
    tank = sloshpin.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
    liquid = sloshpin.make_liquid(tank, sloshpin.Liquid(), sloshpin.Simulation(gravity=9.8))
    assert time_step(sloshpin.Simulation(gravity=9.8), liquid) == pytest.approx(
        liquid.first_period() / 50, rel=1e-12)
    smoothing = next(d for d in key_docs(sloshpin.Simulation) if d.name == "smoothing_every")
    assert smoothing.default == str(sloshpin.Simulation().smoothing_every)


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
