"""A catalogue of bad and odd user input given to the ``sloshpin`` command.

The contract (README, "The command line"): bad input exits with status 2 and ONE line on
stderr, ``sloshpin: error: FILE: ...``, naming the file, the key (``tank.fill``,
``structure.joints.slider.stiffness``, ``output.probes[0]``, ...) and what it allows; never
a traceback. A legal run that the model cannot carry through (the surface reaches the lid at
once, ...) exits with status 1, says "broke down", when (``t = ...``) and why, and still
writes DIR/result.npz and DIR/summary.json (``"status": "breakdown"``).

Only the command line and the top-level Python API are used here (``sloshpin.cli.main``,
``python -m sloshpin``, ``sloshpin.Tank`` ...), never internal modules. Most cases call
``main`` in-process (fast); a few run ``python -m sloshpin`` to check the real exit status.
Every case is a small scenario built from a valid base (a 1 m tank, half full, 0.05 s).
"""

from __future__ import annotations

import json
import math
import re
import shutil
import signal
import subprocess
import sys
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

import sloshpin
from sloshpin.cli import main

ROOT = Path(__file__).resolve().parents[1]
URDFS = ROOT / "urdf"
SCENARIO = "s.toml"
#: seconds an in-process case may run before it counts as hung (a run that should have been
#: refused, e.g. duration = 1e300, would otherwise never end)
TIMEOUT = 30.0
#: words that say what is allowed (a range, a type, a required form)
ALLOWED_WORDS = ("must", "allowed", "available", "expected", "need", "required", "one of",
                 "in [", "in (")
RUN = ("run", "{scenario}", "--out", "{out}", "--quiet", "--no-plots")
#: kinds whose messages must say what is allowed (types, ranges, keys, required keys)
RANGE_KINDS = {"type", "nonfinite", "sign", "absurd", "overflow", "keys", "missing", "table",
               "structure", "resolution"}
#: what a breakdown message says it was, one of these
CAUSES = ("lid", "bottom", "steep", "non-finite", "failed", "upside", "upright", "gravity")


# ---------------------------------------------------------------------------- scenario text
def _tables(**tables: dict[str, str]) -> dict[str, dict[str, str]]:
    return {name.replace("__", "."): dict(keys) for name, keys in tables.items()}


#: the valid base of every prescribed-motion case: values are TOML literals
BASE = _tables(
    tank={"width": "1.0", "height": "1.0", "depth": "1.0", "fill": "0.5"},
    simulation={"duration": "0.05", "elements": "12"},
)
#: the paper's Fig. 6 cart (urdf/spring_tank.urdf: one prismatic joint "slider")
SPRING = _tables(
    structure={"urdf": '"spring_tank.urdf"', "q0": "[0.01]"},
    structure__joints__slider={"stiffness": "20000.0", "damping": "266.83"},
    simulation={"duration": "0.05", "elements": "12"},
)
#: the paper's pendulum (urdf/pendulum_tank.urdf: one revolute joint "pivot")
PENDULUM = _tables(
    structure={"urdf": '"pendulum_tank.urdf"', "q0_deg": "[-5.0]"},
    structure__joints__pivot={"damping": "0.01"},
    simulation={"duration": "0.05", "elements": "12"},
)
SWAY = {"motion.type": '"sway"', "motion.amplitude": "0.01", "motion.period": "1.6"}
PD = {"controller.type": '"pd"', "controller.kp": "10.0", "controller.kd": "1.0"}
WAYPOINT = '\n[[controller.waypoints]]\nq_deg = [5.0]\nduration = 0.02\n'


def toml(base: dict = BASE, values: dict[str, str] | None = None,
         drop: tuple[str, ...] = (), extra: str = "") -> str:
    """The base scenario with ``table.key = literal`` set, ``table.key`` dropped (a table name
    drops the table) and raw TOML appended."""
    tables = {name: dict(keys) for name, keys in base.items()}
    for dotted, literal in (values or {}).items():
        table, key = dotted.rsplit(".", 1)
        tables.setdefault(table, {})[key] = literal
    for dotted in drop:
        if dotted in tables:
            del tables[dotted]
        else:
            table, key = dotted.rsplit(".", 1)
            del tables[table][key]
    text = "".join(f"[{name}]\n" + "".join(f"{k} = {v}\n" for k, v in keys.items()) + "\n"
                   for name, keys in tables.items())
    return text + extra


def sway(**keys: str) -> str:
    """The base with a sway motion, its keys overridden (motion.KEY = literal)."""
    return toml(values={**SWAY, **{f"motion.{k}": v for k, v in keys.items()}})


def spring(values: dict[str, str] | None = None, drop: tuple[str, ...] = (),
           extra: str = "") -> str:
    return toml(SPRING, values, drop, extra)


def pendulum(values: dict[str, str] | None = None, drop: tuple[str, ...] = (),
             extra: str = "") -> str:
    return toml(PENDULUM, values, drop, extra)


def slider(key: str, literal: str) -> str:
    """The spring cart with structure.joints.slider.KEY = literal."""
    return spring({f"structure.joints.slider.{key}": literal})


# ---------------------------------------------------------------------------- files
DIR = object()  # a file entry that is a folder


@dataclass(frozen=True)
class Copy:
    """A copy of urdf/NAME with text replaced: (old, new) pairs, each old present."""

    name: str
    replace: tuple[tuple[str, str], ...] = ()

    def text(self) -> str:
        s = (URDFS / self.name).read_text(encoding="utf-8")
        for old, new in self.replace:
            assert old in s, f"{old!r} is not in {self.name}: update the case"
            s = s.replace(old, new)
        return s


def table_csv(*rows: str, header: str = "t,x,z,theta") -> str:
    return "# a motion table\n" + "\n".join(((header,) if header else ()) + rows) + "\n"


GOOD_ROWS = ("0.0,0.0,0.0,0.0", "0.1,0.001,0.0,0.0", "0.2,0.002,0.0,0.0", "0.3,0.003,0.0,0.0",
             "0.4,0.003,0.0,0.0")
TABLE_SCENARIO = toml(values={"motion.type": '"table"', "motion.file": '"m.csv"'})


def table_case(*rows: str, header: str = "t,x,z,theta") -> dict:
    return {"m.csv": table_csv(*rows, header=header)}


# ---------------------------------------------------------------------------- cases
@dataclass(frozen=True)
class Case:
    """One input. ``expect``: each item must be in the message (a str), one of a tuple of
    alternatives, or a compiled regex found in it. ``forbid``: must not be in stderr."""

    id: str
    kind: str
    text: str | None
    expect: tuple = ()
    code: int = 2
    files: dict = field(default_factory=dict)
    args: tuple[str, ...] = RUN
    allowed: bool | None = None  # the message says what is allowed (a word like "must");
    #                                None: as the kind (RANGE_KINDS) says
    names_file: bool = True  # the message names the scenario file
    forbid: tuple[str, ...] = ()
    check: object = None   # extra check of a completed run: check(out_dir)


def key(k: str) -> re.Pattern:
    """The key ``k`` as a whole dotted name: ``tank.fill``, not ``tank.fill_level``."""
    return re.compile(re.escape(k) + r"(?![\w.])")


def indexed(prefix: str, rest: str = "") -> re.Pattern:
    """``prefix[i]rest`` for any index i, e.g. controller.waypoints[1].duration."""
    return re.compile(re.escape(prefix) + r"\[\d+\]" + re.escape(rest))


def twenty_steps(out: Path) -> None:
    # a 10 m tank: T_1 = 9.1 s, so the default step T_1 / 50 = 0.18 s is longer than the
    # 0.05 s run; the default is capped at a 20th of the duration (a run of one step would
    # sample nothing of it)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed", summary["message"]
    assert summary["time_step"] == pytest.approx(0.05 / 20)
    with np.load(out / "result.npz") as z:
        assert z["t"][0] == 0.0 and z["t"][-1] == pytest.approx(0.05)
        assert np.all(np.isfinite(z["surface_elevation"]))


BIG = "1" + "0" * 400  # an integer no float holds: 10**400
BINARY = bytes(range(256)) * 4

CASES = [
    # ----------------------------------------------------- wrong types
    Case("tank.width-string", "type", toml(values={"tank.width": '"1.0"'}), (key("tank.width"),)),
    Case("tank.fill-boolean", "type", toml(values={"tank.fill": "true"}), (key("tank.fill"),)),
    Case("tank.width-list", "type", toml(values={"tank.width": "[1.0]"}), (key("tank.width"),)),
    Case("tank.height-table", "type", toml(values={"tank.height": "{ value = 1.0 }"}),
         (key("tank.height"),)),
    Case("tank-not-a-table", "type", "tank = 5\n", (key("tank"),)),
    Case("liquid.density-string", "type", toml(values={"liquid.density": '"water"'}),
         (key("liquid.density"),)),
    Case("simulation.elements-float", "type", toml(values={"simulation.elements": "40.0"}),
         (key("simulation.elements"),)),
    Case("simulation.elements-string", "type", toml(values={"simulation.elements": '"many"'}),
         (key("simulation.elements"),)),
    Case("simulation.dt-table", "type", toml(values={"simulation.dt": "{ value = 0.01 }"}),
         (key("simulation.dt"),)),
    Case("simulation.duration-boolean", "type", toml(values={"simulation.duration": "true"}),
         (key("simulation.duration"),)),
    Case("motion.period-list", "type", sway(period="[1.6]"), (key("motion.period"),)),
    Case("motion.amplitude-string", "type", sway(amplitude='"big"'),
         (key("motion.amplitude"),)),
    Case("motion.type-number", "type", toml(values={"motion.type": "1"}), (key("motion.type"),)),
    Case("output.probes-scalar", "type", toml(values={"output.probes": "0.5"}),
         (key("output.probes"),)),
    Case("output.probes-strings", "type", toml(values={"output.probes": '["left"]'}),
         ("output.probes",)),
    Case("output.probes-nested-list", "type", toml(values={"output.probes": "[[0.5]]"}),
         ("output.probes",)),
    Case("output.plots-string", "type", toml(values={"output.plots": '"yes"'}),
         (key("output.plots"),)),
    Case("initial.mode-float", "type",
         toml(values={"initial.surface": '"mode"', "initial.mode": "1.5"}), (key("initial.mode"),)),
    Case("joint.stiffness-string", "type", slider("stiffness", '"stiff"'),
         (key("structure.joints.slider.stiffness"),)),
    Case("joint.stiffness-boolean", "type", slider("stiffness", "true"),
         (key("structure.joints.slider.stiffness"),)),
    Case("joint.stiffness-list", "type", slider("stiffness", "[20000.0]"),
         (key("structure.joints.slider.stiffness"),)),
    Case("joint.damping-table", "type", slider("damping", "{ c = 1.0 }"),
         (key("structure.joints.slider.damping"),)),
    Case("joint.rest-string", "type", slider("rest", '"middle"'),
         (key("structure.joints.slider.rest"),)),
    Case("structure.urdf-number", "type", spring({"structure.urdf": "5"}),
         (key("structure.urdf"),)),
    Case("structure.q0-scalar", "type", spring({"structure.q0": "0.1"}), (key("structure.q0"),)),
    Case("structure.q0-strings", "type", spring({"structure.q0": '["a"]'}),
         (key("structure.q0"),)),
    Case("controller.kp-string", "type", pendulum({**PD, "controller.kp": '"high"'}),
         (key("controller.kp"),)),
    Case("controller.payload-string", "type",
         pendulum({"controller.type": '"computed-torque"', "controller.payload": '"yes"'}),
         (key("controller.payload"),)),

    # ----------------------------------------------------- NaN and inf
    Case("tank.fill-nan", "nonfinite", toml(values={"tank.fill": "nan"}), (key("tank.fill"),)),
    Case("tank.width-inf", "nonfinite", toml(values={"tank.width": "inf"}), (key("tank.width"),)),
    Case("liquid.damping-nan", "nonfinite", toml(values={"liquid.damping": "nan"}),
         (key("liquid.damping"),)),
    Case("simulation.dt-nan", "nonfinite", toml(values={"simulation.dt": "nan"}),
         (key("simulation.dt"),)),
    Case("simulation.duration-inf", "nonfinite", toml(values={"simulation.duration": "inf"}),
         (key("simulation.duration"),)),
    Case("simulation.gravity-minus-inf", "nonfinite", toml(values={"simulation.gravity": "-inf"}),
         (key("simulation.gravity"),)),
    Case("motion.amplitude-nan", "nonfinite", sway(amplitude="nan"),
         (key("motion.amplitude"),)),
    Case("motion.phase-inf", "nonfinite", sway(phase="inf"), (key("motion.phase"),)),
    Case("output.probes-nan", "nonfinite", toml(values={"output.probes": "[nan]"}),
         ("output.probes[0]",)),
    Case("initial.surface_amplitude-nan", "nonfinite",
         toml(values={"initial.surface": '"mode1"', "initial.surface_amplitude": "nan"}),
         (key("initial.surface_amplitude"),)),
    Case("joint.stiffness-nan", "nonfinite", slider("stiffness", "nan"),
         (key("structure.joints.slider.stiffness"),)),
    Case("structure.q0-nan", "nonfinite", spring({"structure.q0": "[nan]"}),
         (key("structure.q0"),)),
    Case("structure.v0-inf", "nonfinite", spring({"structure.v0": "[inf]"}),
         (key("structure.v0"),)),
    Case("controller.kd-nan", "nonfinite", pendulum({**PD, "controller.kd": "nan"}),
         (key("controller.kd"),)),

    # ----------------------------------------------------- negative or zero where > 0
    Case("tank.width-zero", "sign", toml(values={"tank.width": "0.0"}), (key("tank.width"),)),
    Case("tank.depth-negative", "sign", toml(values={"tank.depth": "-1.0"}), (key("tank.depth"),)),
    Case("tank.fill-zero", "sign", toml(values={"tank.fill": "0.0"}), (key("tank.fill"),)),
    Case("tank.fill-above-height", "sign", toml(values={"tank.fill": "1.5"}),
         (key("tank.fill"), "tank.height")),
    Case("liquid.density-zero", "sign", toml(values={"liquid.density": "0"}),
         (key("liquid.density"),)),
    Case("liquid.damping-above-one", "sign", toml(values={"liquid.damping": "1.5"}),
         (key("liquid.damping"),)),
    Case("simulation.duration-zero", "sign", toml(values={"simulation.duration": "0"}),
         (key("simulation.duration"),)),
    Case("simulation.dt-negative", "sign", toml(values={"simulation.dt": "-0.01"}),
         (key("simulation.dt"),)),
    Case("simulation.gravity-zero", "sign", toml(values={"simulation.gravity": "0.0"}),
         (key("simulation.gravity"),)),
    Case("simulation.tolerance-zero", "sign",
         toml(values={"simulation.method": '"RK45"', "simulation.tolerance": "0.0"}),
         (key("simulation.tolerance"),)),
    Case("simulation.max_slope-zero", "sign", toml(values={"simulation.max_slope": "0"}),
         (key("simulation.max_slope"),)),
    Case("simulation.smoothing_every-negative", "sign",
         toml(values={"simulation.smoothing_every": "-1"}), (key("simulation.smoothing_every"),)),
    Case("simulation.elements-too-few", "sign", toml(values={"simulation.elements": "7"}),
         (key("simulation.elements"),)),
    Case("motion.period-zero", "sign", sway(period="0.0"), (key("motion.period"),)),
    Case("motion.period-negative", "sign", sway(period="-1.6"), (key("motion.period"),)),
    Case("motion.pitch-amplitude-beyond-90-degrees", "sign",
         toml(values={**SWAY, "motion.type": '"pitch"', "motion.amplitude": "2.0"}),
         (key("motion.amplitude"),)),
    Case("output.sample_interval-zero", "sign", toml(values={"output.sample_interval": "0"}),
         (key("output.sample_interval"),)),
    Case("output.probes-left-of-the-tank", "sign", toml(values={"output.probes": "[-0.1]"}),
         ("output.probes[0]",)),
    Case("output.probes-second-right-of-the-tank", "sign",
         toml(values={"output.probes": "[0.5, 1.5]"}), ("output.probes[1]",)),
    Case("initial.mode-zero", "sign",
         toml(values={"initial.surface": '"mode"', "initial.mode": "0"}),
         (key("initial.mode"),)),
    Case("joint.stiffness-negative", "sign", slider("stiffness", "-1.0"),
         (key("structure.joints.slider.stiffness"),)),
    Case("joint.coulomb-negative", "sign", slider("coulomb", "-0.1"),
         (key("structure.joints.slider.coulomb"),)),
    Case("joint.pin_friction-radius-zero", "sign",
         pendulum({"structure.joints.pivot.pin_friction": "{ coefficient = 0.4, radius = 0.0 }"}),
         (key("structure.joints.pivot.pin_friction.radius"),)),
    Case("controller.kp-negative", "sign", pendulum({**PD, "controller.kp": "-1.0"}),
         (key("controller.kp"),)),
    Case("controller.kd-negative-list", "sign", pendulum({**PD, "controller.kd": "[-1.0]"}),
         (key("controller.kd"),)),
    Case("waypoint.duration-zero", "sign",
         pendulum(PD, extra=WAYPOINT.replace("duration = 0.02", "duration = 0.0")),
         (indexed("controller.waypoints", ".duration"),)),
    Case("waypoint.pause-negative", "sign", pendulum(PD, extra=WAYPOINT + "pause = -1.0\n"),
         (indexed("controller.waypoints", ".pause"),)),

    # ----------------------------------------------------- absurd sizes
    Case("simulation.elements-1e9", "absurd", toml(values={"simulation.elements": "1000000000"}),
         (key("simulation.elements"),)),
    # a run of 1e300 s never ends: refuse it rather than start it
    Case("simulation.duration-1e300", "absurd", toml(values={"simulation.duration": "1e300"}),
         (key("simulation.duration"),)),
    # one sample per 1e300 s in a 0.05 s run: the user meant something else
    Case("output.sample_interval-1e300", "absurd",
         toml(values={"output.sample_interval": "1e300"}), (key("output.sample_interval"),)),
    # 0.05 s / 5e-324 s is not a number of steps
    Case("simulation.dt-subnormal", "absurd", toml(values={"simulation.dt": "5e-324"}),
         (key("simulation.dt"),)),
    # a tank 1e-300 m wide and 1 m high: a default step of ~1e-152 s, 1e150 steps
    Case("tank.width-1e-300", "absurd", toml(values={"tank.width": "1e-300"}),
         (("tank.width", "tank.fill", "tank.height"),)),
    # a 1000 km wide film 1 um deep: 12 elements of 83 km over 1 um of water
    Case("tank.aspect-1e12", "absurd",
         toml(values={"tank.width": "1e6", "tank.fill": "1e-6"}), (("tank.width", "tank.fill"),)),
    # mode 1e30 on 12 elements: an aliased, meaningless initial surface
    Case("initial.mode-1e30", "absurd",
         toml(values={"initial.surface": '"mode"', "initial.mode": "1" + "0" * 30,
                      "initial.surface_amplitude": "0.01"}), (key("initial.mode"),)),
    # fill + amplitude = 1.1 m > the 1 m lid at t = 0 (README: between the bottom and the lid)
    Case("initial.surface_amplitude-above-the-lid", "absurd",
         toml(values={"initial.surface": '"mode1"', "initial.surface_amplitude": "0.6"}),
         (key("initial.surface_amplitude"),)),

    # ----------------------------------------------------- integers too large for a float
    Case("simulation.duration-10e400", "overflow", toml(values={"simulation.duration": BIG}),
         (key("simulation.duration"),)),
    Case("tank.width-10e400", "overflow", toml(values={"tank.width": BIG}), (key("tank.width"),)),
    Case("motion.period-10e400", "overflow", sway(period=BIG), (key("motion.period"),)),
    Case("output.probes-10e400", "overflow", toml(values={"output.probes": f"[{BIG}]"}),
         ("output.probes[0]",)),
    Case("simulation.elements-10e400", "overflow", toml(values={"simulation.elements": BIG}),
         (key("simulation.elements"),)),
    Case("structure.q0-10e400", "overflow", spring({"structure.q0": f"[{BIG}]"}),
         (key("structure.q0"),)),
    Case("joint.stiffness-10e400", "overflow", slider("stiffness", BIG),
         (key("structure.joints.slider.stiffness"),)),
    Case("controller.kp-10e400", "overflow", pendulum({**PD, "controller.kp": BIG}),
         (key("controller.kp"),)),

    # ----------------------------------------------------- unknown, misspelt keys and tables
    Case("unknown-table", "keys", toml(values={"tanks.width": "1.0"}), ("tanks",)),
    Case("unknown-top-level-key", "keys", "foo = 1\n" + toml(), ("foo",)),
    Case("tank.width-misspelt", "keys", toml(values={"tank.widht": "1.0"}),
         (key("tank.widht"), "width")),
    Case("simulation.dt-misspelt", "keys", toml(values={"simulation.dtt": "0.01"}),
         (key("simulation.dtt"),)),
    Case("motion-key-of-another-type", "keys", sway(file='"m.csv"'), (key("motion.file"),)),
    Case("motion.type-unknown", "keys", sway(type='"wobble"'), (key("motion.type"),)),
    Case("simulation.method-unknown", "keys", toml(values={"simulation.method": '"euler"'}),
         (key("simulation.method"),)),
    Case("initial.surface-unknown", "keys", toml(values={"initial.surface": '"wavy"'}),
         (key("initial.surface"),)),
    Case("structure-key-misspelt", "keys", spring({"structure.q00": "[0.0]"}),
         (key("structure.q00"),)),
    Case("structure.liquid-unknown", "keys", spring({"structure.liquid": '"water"'}),
         (key("structure.liquid"),)),
    Case("joint-element-misspelt", "keys", slider("stifness", "1.0"),
         (key("structure.joints.slider.stifness"), "stiffness")),
    # these list the joints there are (slider) rather than a range
    Case("joint-unknown", "keys", spring({"structure.joints.nosuch.damping": "1.0"}),
         (key("structure.joints.nosuch"), "slider"), allowed=False),
    Case("joint-fixed", "keys", spring({"structure.joints.tank_mount.damping": "1.0"}),
         (key("structure.joints.tank_mount"), "slider"), allowed=False),
    Case("pin_friction-unknown-key", "keys",
         pendulum({"structure.joints.pivot.pin_friction":
                   "{ coefficient = 0.4, radius = 0.01, mu = 1.0 }"}),
         ("structure.joints.pivot.pin_friction",)),
    Case("controller.type-unknown", "keys", pendulum({"controller.type": '"magic"'}),
         (key("controller.type"),)),
    Case("controller-key-of-another-type", "keys", pendulum({"controller.kp": "1.0"}),
         (key("controller.kp"),)),
    Case("waypoint-key-unknown", "keys", pendulum(PD, extra=WAYPOINT + "time = 1.0\n"),
         (indexed("controller.waypoints", ".time"),)),

    # ----------------------------------------------------- missing keys
    Case("tank-missing", "missing", toml(drop=("tank",)), ("[tank]",)),
    Case("tank.fill-missing", "missing", toml(drop=("tank.fill",)), ("fill",)),
    Case("motion.period-missing", "missing", toml(values={**SWAY}, drop=("motion.period",)),
         (key("motion.period"),)),
    Case("motion.type-missing", "missing", toml(values={"motion.amplitude": "0.01"}),
         (key("motion.type"),)),
    Case("motion.file-missing", "missing", toml(values={"motion.type": '"table"'}),
         (key("motion.file"),)),
    Case("motion.components-missing", "missing", toml(values={"motion.type": '"sum"'}),
         (key("motion.components"),)),
    Case("structure.urdf-missing", "missing", spring(drop=("structure.urdf",)),
         (key("structure.urdf"),)),
    Case("waypoint-without-duration", "missing",
         pendulum(PD, extra="\n[[controller.waypoints]]\nq_deg = [5.0]\n"),
         (indexed("controller.waypoints", ".duration"),)),
    Case("waypoint-without-q", "missing",
         pendulum(PD, extra="\n[[controller.waypoints]]\nduration = 0.02\n"),
         (indexed("controller.waypoints"), "q_deg")),

    # ----------------------------------------------------- mutually exclusive keys
    Case("motion-with-structure", "exclusive", spring(SWAY), ("[motion]", "[structure]")),
    Case("controller-without-structure", "exclusive", toml(values=PD), ("[controller]",)),
    Case("q0-and-q0_deg", "exclusive", pendulum({"structure.q0": "[0.0]"}),
         (key("structure.q0"), key("structure.q0_deg"))),
    Case("target-and-waypoints", "exclusive",
         pendulum({**PD, "controller.target": "[0.0]"}, extra=WAYPOINT),
         (key("controller.target"), key("controller.waypoints"))),
    Case("waypoint-q-and-q_deg", "exclusive", pendulum(PD, extra=WAYPOINT + "q = [0.1]\n"),
         (indexed("controller.waypoints"), "q_deg")),
    Case("surface_amplitude-with-a-flat-surface", "exclusive",
         toml(values={"initial.surface_amplitude": "0.01"}), (key("initial.surface_amplitude"),)),
    Case("mode-without-surface-mode", "exclusive", toml(values={"initial.mode": "2"}),
         (key("initial.mode"),)),

    # ----------------------------------------------------- motion tables (CSV)
    Case("table-row-not-numbers", "table", TABLE_SCENARIO, ("motion.file", "m.csv", "row"),
         files=table_case(*GOOD_ROWS[:2], "0.15,abc,0.0,0.0", *GOOD_ROWS[2:]), allowed=False),
    Case("table-not-monotonic", "table", TABLE_SCENARIO, ("motion.file", "increasing"),
         files=table_case(GOOD_ROWS[0], GOOD_ROWS[2], GOOD_ROWS[1], *GOOD_ROWS[3:])),
    Case("table-repeated-time", "table", TABLE_SCENARIO, ("motion.file", "increasing"),
         files=table_case(*GOOD_ROWS[:2], GOOD_ROWS[1], *GOOD_ROWS[2:])),
    Case("table-three-rows", "table", TABLE_SCENARIO, ("motion.file", "4"),
         files=table_case(*GOOD_ROWS[:3])),
    Case("table-nan", "table", TABLE_SCENARIO, ("motion.file",),
         files=table_case(*GOOD_ROWS[:2], "0.15,nan,0.0,0.0", *GOOD_ROWS[2:])),
    Case("table-inf", "table", TABLE_SCENARIO, ("motion.file",),
         files=table_case(*GOOD_ROWS[:2], "0.15,0.0,inf,0.0", *GOOD_ROWS[2:])),
    Case("table-wrong-header", "table", TABLE_SCENARIO, ("motion.file", "t,x,z,theta"),
         files=table_case(*GOOD_ROWS, header="time,x,z,theta")),
    Case("table-no-header", "table", TABLE_SCENARIO, ("motion.file", "t,x,z,theta"),
         files=table_case(*GOOD_ROWS, header="")),
    Case("table-five-columns", "table", TABLE_SCENARIO, ("motion.file", "row"),
         files=table_case(*GOOD_ROWS[:2], "0.15,0.0,0.0,0.0,0.0", *GOOD_ROWS[2:])),
    Case("table-empty", "table", TABLE_SCENARIO, ("motion.file",), files={"m.csv": ""},
         allowed=False),
    Case("table-is-a-directory", "table", TABLE_SCENARIO, ("motion.file", "m.csv"),
         files={"m.csv": DIR}, allowed=False),
    Case("table-binary", "table", TABLE_SCENARIO, ("motion.file", "m.csv"),
         files={"m.csv": BINARY}, allowed=False),
    Case("table-not-utf8", "table", TABLE_SCENARIO, ("motion.file", "m.csv"),
         files={"m.csv": table_csv(*GOOD_ROWS).replace("# a", "# caf\xe9: a")
                .encode("latin-1")}, allowed=False),
    Case("table-missing", "table", TABLE_SCENARIO, ("motion.file", "m.csv"), allowed=False),
    Case("table-starts-after-zero", "table", TABLE_SCENARIO, ("motion.file",),
         files=table_case(*(f"{0.1 + i * 0.1:.1f},0.0,0.0,0.0" for i in range(5)))),
    Case("table-ends-before-the-run", "table",
         toml(values={"motion.type": '"table"', "motion.file": '"m.csv"',
                   "simulation.duration": "1.0"}), (key("simulation.duration"),),
         files=table_case(*GOOD_ROWS), allowed=False),
    Case("table-theta-beyond-90-degrees", "table", TABLE_SCENARIO, ("motion.file", "theta"),
         files=table_case(*GOOD_ROWS[:2], "0.15,0.0,0.0,2.0", *GOOD_ROWS[2:])),
    Case("table-clamped-string", "table", toml(values={"motion.type": '"table"',
                                                     "motion.file": '"m.csv"',
                                                     "motion.clamped": '"yes"'}),
         (key("motion.clamped"),), files=table_case(*GOOD_ROWS)),
    Case("sum-component-table-missing", "table",
         toml(extra='[motion]\ntype = "sum"\n[[motion.components]]\ntype = "table"\n'
                    'file = "nosuch.csv"\n'),
         (indexed("motion.components"), "nosuch.csv"), allowed=False),
    Case("sum-component-period-zero", "table",
         toml(extra='[motion]\ntype = "sum"\n[[motion.components]]\ntype = "sway"\n'
                    'amplitude = 0.01\nperiod = 0.0\n'),
         (indexed("motion.components", ".period"),)),

    # ----------------------------------------------------- the scenario file itself
    Case("scenario-is-a-directory", "file", None, (), files={SCENARIO: DIR}, allowed=False),
    Case("scenario-binary", "file", None, (), files={SCENARIO: BINARY}, allowed=False),
    Case("scenario-not-utf8", "file", None, (),
         files={SCENARIO: ("# caf\xe9\n" + toml()).encode("latin-1")}, allowed=False),
    Case("scenario-not-toml", "file", None, (), files={SCENARIO: "this is not TOML\n"},
         allowed=False),
    Case("scenario-duplicate-key", "file", None, (),
         files={SCENARIO: toml() + "[tank]\nwidth = 2.0\n"}, allowed=False),
    Case("scenario-missing", "file", None, (), allowed=False),
    Case("scenario-empty", "file", "", ("[tank]",)),

    # ----------------------------------------------------- the structure (URDF)
    Case("urdf-missing", "structure", spring({"structure.urdf": '"nosuch.urdf"'}),
         ("nosuch.urdf",), allowed=False),
    Case("urdf-is-a-directory", "structure", spring({"structure.urdf": '"d.urdf"'}),
         ("d.urdf",), files={"d.urdf": DIR}, allowed=False),
    Case("urdf-binary", "structure", spring({"structure.urdf": '"b.urdf"'}), ("b.urdf",),
         files={"b.urdf": BINARY}, allowed=False),
    Case("urdf-not-xml", "structure", spring({"structure.urdf": '"t.urdf"'}), ("t.urdf",),
         files={"t.urdf": "robot: not XML\n"}, allowed=False),
    Case("urdf-xml-not-a-robot", "structure", spring({"structure.urdf": '"x.urdf"'}),
         ("x.urdf",), files={"x.urdf": '<?xml version="1.0"?>\n<html><body/></html>\n'},
         allowed=False),
    Case("urdf-without-tank-element", "structure", spring({"structure.urdf": '"n.urdf"'}),
         ("n.urdf", "sloshpin:tank"),
         files={"n.urdf": Copy("spring_tank.urdf", (('<sloshpin:tank link="tank"',
                                                      '<!-- sloshpin:tank link="tank"'),
                                                     ('damping="0.05"/>', 'damping="0.05" -->')))},
         allowed=False),
    Case("urdf-namespace-undeclared", "structure", spring({"structure.urdf": '"ns.urdf"'}),
         ("ns.urdf", "xmlns:sloshpin"),
         files={"ns.urdf": Copy("spring_tank.urdf",
                                ((' xmlns:sloshpin="https://sloshpin.dev/urdf"', ""),))},
         allowed=False),
    # the tank element names the joint "slider" where a link belongs: Pinocchio has a frame
    # of that name (the joint's), but it is not a link
    Case("urdf-tank-link-is-a-joint", "structure", spring({"structure.urdf": '"j.urdf"'}),
         ("j.urdf", "slider", "link"),
         files={"j.urdf": Copy("spring_tank.urdf", (('tank link="tank"', 'tank link="slider"'),))},
         allowed=False),
    Case("urdf-tank-link-unknown", "structure", spring({"structure.urdf": '"u.urdf"'}),
         ("u.urdf", "bucket"),
         files={"u.urdf": Copy("spring_tank.urdf", (('tank link="tank"', 'tank link="bucket"'),))},
         allowed=False),
    Case("urdf-tank-fill-above-height", "structure", spring({"structure.urdf": '"f.urdf"'}),
         ("f.urdf", "fill"),
         files={"f.urdf": Copy("spring_tank.urdf", (('fill="0.5"', 'fill="1.5"'),))}),
    Case("urdf-tank-width-not-a-number", "structure", spring({"structure.urdf": '"w.urdf"'}),
         ("w.urdf", "width"),
         files={"w.urdf": Copy("spring_tank.urdf", (('width="1.0"', 'width="wide"'),))}),
    # a continuous joint is a joint like any other (q is (cos, sin) in result.npz)
    Case("urdf-continuous-joint", "structure", pendulum({"structure.urdf": '"c.urdf"'}),
         files={"c.urdf": Copy("pendulum_tank.urdf",
                               (('name="pivot" type="revolute"',
                                 'name="pivot" type="continuous"'),))}, code=0),
    Case("urdf-joint-parent-missing", "structure", spring({"structure.urdf": '"p.urdf"'}),
         ("p.urdf",), files={"p.urdf": Copy("spring_tank.urdf", (('<parent link="base"/>',
                                                                  '<parent link="ground"/>'),))},
         allowed=False),
    Case("structure.q0-wrong-length", "structure", spring({"structure.q0": "[0.1, 0.2]"}),
         (key("structure.q0"), "1")),
    Case("structure.v0-wrong-length", "structure", spring({"structure.v0": "[0.0, 0.0]"}),
         (key("structure.v0"),)),
    Case("structure.q0_deg-on-a-prismatic-joint", "structure",
         spring({"structure.q0_deg": "[5.0]"}, drop=("structure.q0",)),
         (key("structure.q0_deg"), "slider"), allowed=False),
    Case("structure.joints-not-a-table", "structure",
         spring(drop=("structure.joints.slider",), values={"structure.joints": "5"}),
         (key("structure.joints"),)),
    Case("structure.joints.slider-not-a-table", "structure",
         spring(drop=("structure.joints.slider",), values={"structure.joints.slider": "5"}),
         (key("structure.joints.slider"),)),
    Case("pin_friction-not-a-table", "structure",
         pendulum({"structure.joints.pivot.pin_friction": "0.4"}),
         (key("structure.joints.pivot.pin_friction"),)),
    Case("controller.kp-wrong-length", "structure", pendulum({**PD, "controller.kp": "[1.0, 2.0]"}),
         (key("controller.kp"),)),
    Case("controller.torque-wrong-length", "structure",
         pendulum({"controller.type": '"constant"', "controller.torque": "[1.0, 2.0]"}),
         (key("controller.torque"),)),
    Case("controller.target_deg-on-a-prismatic-joint", "structure",
         spring({**PD, "controller.target_deg": "[1.0]"}), (key("controller.target_deg"),),
         allowed=False),
    Case("controller.waypoints-not-tables", "structure",
         pendulum({**PD, "controller.waypoints": "[1, 2]"}), (key("controller.waypoints"),)),
    Case("waypoint.q-wrong-length", "structure",
         pendulum(PD, extra="\n[[controller.waypoints]]\nq = [0.1, 0.2]\nduration = 0.02\n"),
         (indexed("controller.waypoints", ".q"),)),
    Case("waypoint.q_deg-on-a-prismatic-joint", "structure",
         spring(PD, extra="\n[[controller.waypoints]]\nq_deg = [1.0]\nduration = 0.02\n"),
         (indexed("controller.waypoints", ".q_deg"),), allowed=False),

    # ----------------------------------------------------- output folder
    Case("out-is-a-file", "out", toml(), ("--out", "taken"), files={"taken": "a file\n"},
         args=("run", "{scenario}", "--out", "{tmp}/taken", "--quiet", "--no-plots"),
         allowed=False, names_file=False),
    Case("out-under-a-file", "out", toml(), ("--out", "taken"), files={"taken": "a file\n"},
         args=("run", "{scenario}", "--out", "{tmp}/taken/run", "--quiet", "--no-plots"),
         allowed=False, names_file=False),
    Case("out-summary-is-a-directory", "out", toml(), ("summary.json",),
         files={"out/summary.json": DIR}, allowed=False, names_file=False),
    Case("demo-unknown", "out", None, ("nosuch", "sway"),
         args=("demo", "nosuch", "--out", "{out}", "--quiet", "--no-plots"), names_file=False),

    # ----------------------------------------------------- forcing the step does not resolve
    # 1 ms sway with the default step of ~17 ms: the motion is sampled 0.06 times a period
    Case("sway-period-far-below-dt", "resolution", sway(period="0.001"),
         (("motion.period", "simulation.dt"),)),
    Case("sway-period-below-explicit-dt", "resolution",
         toml(values={**SWAY, "motion.period": "0.05", "simulation.dt": "0.1",
                   "simulation.duration": "0.2"}), (("motion.period", "simulation.dt"),)),
    # a 10 m tank's default step (0.18 s) is longer than the 0.05 s run: handled, not
    # refused: the default step is capped at duration / 20
    Case("default-step-longer-than-the-run", "resolution",
         toml(values={"tank.width": "10.0"}), code=0, check=twenty_steps),

    # ----------------------------------------------------- legal but doomed: exit 1
    # Fig. 5's tank swayed 0.5 m at 0.3 s (22 g): the surface reaches the lid at once
    Case("doomed-violent-sway", "doomed",
         toml(values={"motion.type": '"sway"', "motion.amplitude": "0.5", "motion.period": "0.3",
                   "simulation.duration": "1.0", "simulation.elements": "40",
                   "simulation.gravity": "9.8", "liquid.damping": "0.05"}), code=1),
    # 0.1 m at 0.2 s: the tank falls at up to 10 g, the liquid would leave the bottom; a
    # prescribed motion says so before the first step: refused, naming the motion
    Case("doomed-heave-beyond-gravity", "doomed",
         toml(values={"motion.type": '"heave"', "motion.amplitude": "0.1", "motion.period": "0.2",
                   "simulation.duration": "0.5"}), ("motion", "faster than gravity"), code=2,
         allowed=True),
    Case("doomed-violent-pitch", "doomed",
         toml(values={"motion.type": '"pitch"', "motion.amplitude": "1.2", "motion.period": "0.4",
                   "simulation.duration": "1.0"}), code=1),
    Case("doomed-shallow-sway-bares-the-bottom", "doomed",
         toml(values={"tank.fill": "0.05", "motion.type": '"sway"', "motion.amplitude": "0.3",
                   "motion.period": "0.5", "simulation.duration": "1.0"}), code=1),
    # the cart released from 0.9 m: 2 g at once
    Case("doomed-spring-cart-released-far", "doomed",
         spring({"structure.q0": "[0.9]", "simulation.duration": "1.0"}), code=1),
    # the pendulum's tank held above the pivot, upside down: refused at q0, naming it
    Case("doomed-upside-down-pendulum", "doomed",
         pendulum({"structure.q0_deg": "[180.0]", "simulation.duration": "1.5"}), code=2,
         expect=("structure.q0", ("upside down", "upside-down", "upright")),
         forbid=("too steep",), allowed=False),
]


# ---------------------------------------------------------------------------- running
class Hung(BaseException):
    """An in-process run went on past TIMEOUT (BaseException: no ``except Exception`` eats it)."""


def call_main(argv: list[str], seconds: float = TIMEOUT) -> int:
    """``main(argv)``, failing the test if it raises or runs longer than ``seconds``."""
    def on_alarm(signum, frame):
        raise Hung

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        return main(argv)
    except Hung:
        pytest.fail(f"main({argv}) was still running after {seconds:.0f} s (not refused)",
                    pytrace=False)
    except SystemExit as e:
        pytest.fail(f"main raised SystemExit({e.code}) instead of returning", pytrace=False)
    except Exception as e:  # the point: main must not raise
        tail = "".join(traceback.format_exception(e)[-3:]).strip()
        pytest.fail(f"main raised {type(e).__name__}: {e}\n{tail}", pytrace=False)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def materialise(case: Case, tmp_path: Path) -> list[str]:
    """Write the case's scenario and files into tmp_path; the CLI arguments."""
    for name in ("spring_tank.urdf", "pendulum_tank.urdf"):
        shutil.copy(URDFS / name, tmp_path / name)
    for name, content in case.files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if content is DIR:
            path.mkdir()
        elif isinstance(content, Copy):
            path.write_text(content.text(), encoding="utf-8")
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    if case.text is not None:
        (tmp_path / SCENARIO).write_text(case.text, encoding="utf-8")
    subs = {"{scenario}": str(tmp_path / SCENARIO), "{out}": str(tmp_path / "out"),
            "{tmp}": str(tmp_path)}
    args = []
    for a in case.args:
        for k, v in subs.items():
            a = a.replace(k, v)
        args.append(a)
    return args


def found(item, message: str) -> bool:
    if isinstance(item, re.Pattern):
        return item.search(message) is not None
    if isinstance(item, tuple):
        return any(found(i, message) for i in item)
    return item in message


def out_dir(argv: list[str]) -> Path:
    return Path(argv[argv.index("--out") + 1])


def check_refused(case: Case, code: int, stdout: str, stderr: str) -> None:
    assert "Traceback" not in stderr + stdout, stderr
    assert code == 2, f"exit {code}, expected 2; stderr: {stderr.strip()[-600:]!r}"
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {len(lines)}: {stderr!r}"
    msg = lines[0]
    assert msg.startswith("sloshpin: error: "), msg
    assert len(msg) > len("sloshpin: error: ") + 10, msg
    if case.names_file:
        assert SCENARIO in msg, f"the message does not name the scenario file: {msg!r}"
    missing = [getattr(i, "pattern", i) for i in case.expect if not found(i, msg)]
    assert not missing, f"the message does not name {missing}: {msg!r}"
    if case.allowed or (case.allowed is None and case.kind in RANGE_KINDS):
        assert any(w in msg for w in ALLOWED_WORDS), f"the message says nothing allowed: {msg!r}"


def check_broke_down(case: Case, code: int, stdout: str, stderr: str, out: Path) -> None:
    assert "Traceback" not in stderr + stdout, stderr
    assert code == 1, f"exit {code}, expected 1 (breakdown); stderr: {stderr.strip()[-600:]!r}"
    assert "broke down" in stderr, stderr
    assert re.search(r"t = \d", stderr), f"no time in {stderr!r}"
    missing = [i for i in case.expect if not found(i, stderr)]
    assert not missing, f"the message does not say {missing}: {stderr!r}"
    for word in case.forbid:
        assert word not in stderr, f"{word!r} in {stderr!r}"
    with np.load(out / "result.npz") as z:
        assert z["t"].size >= 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "breakdown"
    assert "t = " in summary["message"]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_cli_input(case: Case, tmp_path, capfd):
    argv = materialise(case, tmp_path)
    code = call_main(argv)
    captured = capfd.readouterr()  # capfd: also what C++ libraries print on fd 2
    if case.code == 2:
        check_refused(case, code, captured.out, captured.err)
    elif case.code == 1:
        check_broke_down(case, code, captured.out, captured.err, out_dir(argv))
    else:
        assert "Traceback" not in captured.err + captured.out, captured.err
        assert code == case.code, f"exit {code}; stderr: {captured.err.strip()[-600:]!r}"
        if case.check is not None:
            case.check(out_dir(argv))


def test_the_catalogue_covers_every_kind():
    kinds = {c.kind for c in CASES}
    assert kinds >= {"type", "nonfinite", "sign", "absurd", "overflow", "keys", "missing",
                     "exclusive", "table", "file", "structure", "out", "resolution", "doomed"}
    assert len(CASES) >= 60
    assert len({c.id for c in CASES}) == len(CASES)


# ---------------------------------------------------------------------------- end to end
def sloshpin_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """The command in a fresh interpreter, as a user runs it."""
    return subprocess.run([sys.executable, "-m", "sloshpin", *args], capture_output=True,
                          text=True, timeout=120, cwd=cwd)


BY_ID = {c.id: c for c in CASES}
END_TO_END = ["tank.fill-above-height", "scenario-not-utf8", "joint.stiffness-string",
              "simulation.dt-subnormal", "out-is-a-file", "urdf-joint-parent-missing",
              "doomed-violent-sway"]


@pytest.mark.parametrize("name", END_TO_END)
def test_end_to_end(name, tmp_path):
    case = BY_ID[name]
    argv = materialise(case, tmp_path)
    p = sloshpin_cli(*argv, cwd=tmp_path)
    if case.code == 2:
        check_refused(case, p.returncode, p.stdout, p.stderr)
    else:
        check_broke_down(case, p.returncode, p.stdout, p.stderr, out_dir(argv))


@pytest.mark.parametrize("argv", [["run", "{scenario}"], ["run", "{scenario}", "--fast"],
                                  ["demo", "--out", "{out}"], ["walk", "{scenario}"]],
                         ids=["run-without-out", "unknown-option", "demo-without-name",
                              "unknown-command"])
def test_usage_errors_exit_2_without_a_traceback(argv, tmp_path):
    # argparse's usage errors: "usage: ..." then one "sloshpin ...: error: ..." line
    (tmp_path / SCENARIO).write_text(toml(), encoding="utf-8")
    args = [a.replace("{scenario}", str(tmp_path / SCENARIO))
            .replace("{out}", str(tmp_path / "out")) for a in argv]
    p = sloshpin_cli(*args, cwd=tmp_path)
    assert p.returncode == 2, p.stderr
    assert "Traceback" not in p.stderr + p.stdout
    assert "error:" in p.stderr.strip().splitlines()[-1]


# ---------------------------------------------------------------------------- partial results
def test_a_doomed_run_keeps_its_partial_results(tmp_path, capfd):
    """The Fig. 5 tank swayed 0.5 m at 0.3 s: it breaks down early, and says when and why;
    everything up to then is written."""
    case = BY_ID["doomed-violent-sway"]
    argv = materialise(case, tmp_path)
    out = out_dir(argv)
    assert call_main(argv) == 1
    err = capfd.readouterr().err
    assert "broke down" in err and "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "breakdown"
    message = summary["message"]
    when = re.search(r"t = (\d+\.\d+) s", message)
    assert when, message
    assert any(c in message for c in CAUSES), f"the message does not say why: {message!r}"
    t_break = float(when.group(1))
    assert 0.0 < t_break < 1.0
    with np.load(out / "result.npz") as z:
        t = z["t"]
        assert t.size > 1
        assert np.all(np.diff(t) > 0) and t[-1] <= t_break + 1e-9
        assert z["surface_elevation"].shape[0] == t.size
        assert z["wrench"].shape == (t.size, 6)
        assert np.all(np.isfinite(z["surface_elevation"]))
    assert summary["simulated_time"] == pytest.approx(t[-1])


# ---------------------------------------------------------------------------- Python API
API = [
    ("Tank-width-string", lambda: sloshpin.Tank(width="1", height=1, depth=1, fill=0.5),
     "tank.width"),
    ("Tank-width-bool", lambda: sloshpin.Tank(width=True, height=1, depth=1, fill=0.5),
     "tank.width"),
    ("Tank-fill-nan", lambda: sloshpin.Tank(1.0, 1.0, 1.0, math.nan), "tank.fill"),
    ("Tank-fill-above-height", lambda: sloshpin.Tank(1.0, 1.0, 1.0, 1.5), "tank.fill"),
    ("Tank-width-10e400", lambda: sloshpin.Tank(10**400, 1.0, 1.0, 0.5), "tank.width"),
    ("Liquid-damping-nan", lambda: sloshpin.Liquid(damping=math.nan), "liquid.damping"),
    ("Liquid-density-list", lambda: sloshpin.Liquid(density=[1000.0]), "liquid.density"),
    ("Simulation-duration-bool", lambda: sloshpin.Simulation(duration=True),
     "simulation.duration"),
    ("Simulation-duration-10e400", lambda: sloshpin.Simulation(duration=10**400),
     "simulation.duration"),
    ("Simulation-dt-subnormal", lambda: sloshpin.Simulation(dt=5e-324), "simulation.dt"),
    ("Simulation-elements-float", lambda: sloshpin.Simulation(elements=40.0),
     "simulation.elements"),
    ("Simulation-method-unknown", lambda: sloshpin.Simulation(method="euler"),
     "simulation.method"),
    ("Output-probes-nan", lambda: sloshpin.Output(probes=(math.nan,)), "output.probes"),
    ("Output-probes-string", lambda: sloshpin.Output(probes="0.5"), "output.probes"),
    ("Output-sample_interval-zero", lambda: sloshpin.Output(sample_interval=0.0),
     "output.sample_interval"),
    ("Initial-surface_amplitude-string", lambda: sloshpin.Initial(surface="mode1",
                                                                  surface_amplitude="big"),
     "initial.surface_amplitude"),
    ("Initial-mode-zero", lambda: sloshpin.Initial(surface="mode", mode=0), "initial.mode"),
    ("Initial-velocity-unknown", lambda: sloshpin.Initial(velocity="still"), "initial.velocity"),
]


@pytest.mark.parametrize("build, expected", [a[1:] for a in API], ids=[a[0] for a in API])
def test_api_objects_raise_input_error_naming_the_key(build, expected):
    with pytest.raises(sloshpin.InputError) as e:
        build()
    assert isinstance(e.value, ValueError)
    assert expected in str(e.value), str(e.value)


# ---------------------------------------------------------------------------- controls
VALID = {
    "base": (toml(), {}),
    "sway": (sway(), {}),
    "table": (TABLE_SCENARIO, table_case(*GOOD_ROWS)),
    "spring": (spring(), {}),
    "pendulum": (pendulum(), {}),
    "pendulum-pd-waypoint": (pendulum(PD, extra=WAYPOINT), {}),
    "pendulum-pin-friction": (
        pendulum({"structure.joints.pivot.pin_friction": "{ coefficient = 0.4, radius = 0.01 }"}),
        {}),
}


@pytest.mark.parametrize("name", VALID)
def test_the_bases_of_the_cases_are_valid(name, tmp_path, capfd):
    # the cases differ from these by one thing: that thing is what a refusal is about
    text, files = VALID[name]
    argv = materialise(Case(name, "valid", text, code=0, files=files), tmp_path)
    assert call_main(argv) == 0, capfd.readouterr().err
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["status"] == "completed"
