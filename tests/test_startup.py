"""Start-up: a run loads matplotlib, meshcat, the HTML code and scipy.interpolate only when it
uses them (issue 10: the whole process of ``sloshpin demo sway --no-plots`` starts in under
a second; ``benchmarks/startup.py`` measures it, no test is timed).

Each case runs the command line in a fresh interpreter and reads its ``sys.modules`` after
the run. The scenario is the bundled sway demo (prescribed motion, bem2d) cut to 0.3 s
simulated, run with ``sloshpin run``: the same path as ``sloshpin demo sway``, shorter.
"""

from __future__ import annotations

import json
import subprocess
import sys
from importlib import resources
from pathlib import Path

HEAVY = ("matplotlib", "meshcat", "umsgpack", "scipy.interpolate", "sloshpin.viz.plots",
         "sloshpin.viz.html", "sloshpin.viz.html.scene", "sloshpin.viz.html.recorder",
         "sloshpin.viz.html.collada", "sloshpin.viz.surface3d", "tqdm")

# runs the command line, then prints its exit status and which of HEAVY it loaded
RUNNER = """
import json, sys
from sloshpin.cli import main
code = main(sys.argv[2:])
heavy = json.loads(sys.argv[1])
print(json.dumps({"exit": code, "loaded": sorted(m for m in heavy if m in sys.modules)}))
"""


def _short_sway(tmp_path: Path) -> Path:
    text = resources.files("sloshpin").joinpath("data", "sway.toml").read_text("utf-8")
    assert "duration = 10.0" in text
    path = tmp_path / "sway.toml"
    path.write_text(text.replace("duration = 10.0", "duration = 0.3"), encoding="utf-8")
    return path


def _loaded(*args: str) -> set[str]:
    proc = subprocess.run([sys.executable, "-c", RUNNER, json.dumps(HEAVY), *args],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert report["exit"] == 0, proc.stderr
    return set(report["loaded"])


def test_a_run_without_plots_loads_nothing_heavy(tmp_path):
    loaded = _loaded("run", str(_short_sway(tmp_path)), "--out", str(tmp_path / "out"),
                     "--no-plots", "--quiet")
    assert loaded == set()
    assert (tmp_path / "out" / "result.npz").is_file()


def test_plots_and_html_load_what_they_use(tmp_path):
    out = tmp_path / "out"
    loaded = _loaded("run", str(_short_sway(tmp_path)), "--out", str(out), "--quiet", "--html")
    assert {"matplotlib", "sloshpin.viz.plots", "meshcat", "sloshpin.viz.html",
            "sloshpin.viz.html.recorder"} <= loaded
    assert "scipy.interpolate" not in loaded  # only a table motion needs it
    assert (out / "elevation.png").is_file() and (out / "animation.html").is_file()


def test_a_table_motion_loads_scipy_interpolate_when_built():
    code = ("import sys, numpy as np\n"
            "import sloshpin.io.scenario\n"
            "before = 'scipy.interpolate' in sys.modules\n"
            "from sloshpin.motion import TableMotion\n"
            "TableMotion(np.linspace(0.0, 1.0, 5), np.zeros((5, 3)))\n"
            "print(before, 'scipy.interpolate' in sys.modules)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["False", "True"]
