"""A newcomer's path: what the command line does around a run (no timing involved).

Ctrl-C keeps what was computed; warnings reach the terminal; a reused --out folder keeps
no stale file; ``sloshpin --version`` loads none of the heavy libraries; ``python -m
sloshpin`` works from the folder that holds a clone named sloshpin.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

import sloshpin
from sloshpin.cli import main
from sloshpin.demos import demo_path

ROOT = Path(__file__).resolve().parents[1]


def _scenario(tmp_path: Path, extra: str = "") -> Path:
    p = tmp_path / "s.toml"
    p.write_text("[tank]\nwidth = 1.0\nheight = 1.0\ndepth = 1.0\nfill = 0.5\n"
                 "[motion]\ntype = \"sway\"\namplitude = 0.01\nperiod = 1.6\n"
                 "[simulation]\nduration = 0.5\nelements = 16\n"
                 "[output]\nprobes = [0.05]\n" + extra, encoding="utf-8")
    return p


def test_ctrl_c_keeps_what_was_computed(tmp_path, monkeypatch, capsys):
    from sloshpin import problems

    real = problems.PrescribedProblem.end_step

    def interrupted(self, t, y, smooth):
        if t > 0.2:
            raise KeyboardInterrupt
        return real(self, t, y, smooth)

    monkeypatch.setattr(problems.PrescribedProblem, "end_step", interrupted)
    out = tmp_path / "out"
    assert main(["run", str(_scenario(tmp_path)), "--out", str(out), "--no-plots"]) == 130
    err = capsys.readouterr().err
    assert "interrupted" in err and "written to" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    with np.load(out / "result.npz") as z:
        t = z["t"]
    # the last good state (t just below 0.2 s) is kept besides the samples before it
    assert 0.18 <= t[-1] <= 0.2 and t.size > 5


def test_warnings_are_printed_unless_quiet(tmp_path, capsys):
    # a steep start: the flat surface in a tank swayed hard warns about the slope
    scenario = _scenario(tmp_path).read_text().replace("amplitude = 0.01", "amplitude = 0.06")
    scenario = scenario.replace("period = 1.6", "period = 1.1")
    p = tmp_path / "steep.toml"
    p.write_text(scenario.replace("duration = 0.5", "duration = 1.5"), encoding="utf-8")
    assert main(["run", str(p), "--out", str(tmp_path / "a"), "--no-plots"]) == 0
    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert summary["warnings"], "the case must warn for this test to mean anything"
    err = capsys.readouterr().err
    for w in summary["warnings"]:
        assert f"sloshpin: warning: {w}" in err
    assert main(["run", str(p), "--out", str(tmp_path / "b"), "--no-plots", "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_a_reused_out_folder_keeps_no_stale_file(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for name in ("joints.png", "tracking.png", "housner.png", "animation.html"):
        (out / name).write_text("from an earlier run")
    (out / "notes.txt").write_text("the user's own file")
    assert main(["run", str(_scenario(tmp_path)), "--out", str(out), "--quiet"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ["elevation.png", "energy.png", "notes.txt", "result.npz",
                     "summary.json", "surface.png", "wrench.png"]


def test_version_and_help_load_no_heavy_library():
    code = ("import sys; from sloshpin.cli import main\n"
            "try:\n    main(['--version'])\nexcept SystemExit:\n    pass\n"
            "heavy = [m for m in ('pinocchio', 'matplotlib', 'meshcat', 'numba', 'scipy')"
            " if m in sys.modules]\nprint('HEAVY', heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert "HEAVY []" in out, out


def test_python_m_from_the_folder_that_holds_a_clone(tmp_path):
    clone = tmp_path / "sloshpin"  # as `git clone .../sloshpin` makes it: no __init__.py
    (clone / "tests").mkdir(parents=True)
    (clone / "README.md").write_text("a clone")
    run = subprocess.run([sys.executable, "-m", "sloshpin", "--version"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == f"sloshpin {sloshpin.__version__}"


def test_a_demo_runs_as_its_file(tmp_path):
    assert demo_path("sway").is_file()
    assert (ROOT / "demos" / "sway.toml").read_text() == demo_path("sway").read_text()


def test_a_breakdown_from_an_unstable_step_says_so():
    """RK4 is stable for omega dt < 2.83; the mesh's fastest wave has omega^2 = g pi N / b.
    At N = 80 in a 1 m tank that limits dt to 0.057 s: 0.15 s blows up (whatever the surface
    then does), 0.05 s does not."""
    tank, liquid = sloshpin.Tank(1.0, 1.0, 1.0, 0.5), sloshpin.Liquid()
    initial = sloshpin.Initial(surface="mode1", surface_amplitude=0.01)

    def run(dt):
        sim = sloshpin.Simulation(duration=3.0, dt=dt, elements=80, smoothing_every=0)
        return sloshpin.run_prescribed(tank, liquid, None, initial, sim, progress=False)

    bad = run(0.15)
    assert bad.status == "breakdown"
    assert "beyond RK4's stability limit" in bad.breakdown.reason
    assert "simulation.dt" in bad.message
    good = run(0.05)
    assert good.status == "completed", good.message
