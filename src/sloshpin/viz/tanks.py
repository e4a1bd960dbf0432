"""The tanks of a result, one view each, for the figures and the animation.

A result holds its first tank's arrays at the top level and, with several tanks, each tank's
in ``result.tanks`` (TankResult). :func:`tank_views` gives the per-tank arrays uniformly, and
:func:`suffixes` the file-name suffixes ("-<name>") that tell several tanks' figures apart;
:data:`PLOT_NAMES` and :func:`plot_names` the figures' file names (here, not in
:mod:`~sloshpin.viz.plots`, so that the command line reads them without loading matplotlib).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from types import SimpleNamespace

PLOT_NAMES = ("elevation.png", "surface.png", "wrench.png", "energy.png", "joints.png",
              "tracking.png", "housner.png")
"""Every file :func:`~sloshpin.viz.plots.plot_result` may write for a run with one tank (see
:func:`plot_names` for several)."""

TANK_PLOTS = ("elevation.png", "surface.png", "wrench.png")
"""The figures drawn once per tank: with several tanks, ``elevation-<tank>.png`` etc."""

FIELDS = ("probe_x", "probe_xy", "probe_elevation", "surface_x", "surface_xy",
          "surface_elevation", "wrench", "volume", "tank", "tank_pose")


def suffixes(names: Sequence[str]) -> list[str]:
    """File-name suffixes "-<name>" of several tanks: letters, digits, "_", "." and "-"
    only (others become "_"), and unique."""
    out: list[str] = []
    for k, name in enumerate(names):
        safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", str(name)).strip("._") or f"tank{k}"
        out.append(f"-{safe}" if f"-{safe}" not in out else f"-{safe}_{k}")
    return out


def suffixed(name: str, suffix: str) -> str:
    """``name`` with ``suffix`` before its extension: ("wrench.png", "-cup") -> wrench-cup.png."""
    stem, ext = name.rsplit(".", 1)
    return f"{stem}{suffix}.{ext}"


def plot_names(tanks: Sequence[str] = ()) -> tuple[str, ...]:
    """Every file :func:`~sloshpin.viz.plots.plot_result` may write for a run with these
    tanks (their names, in the result's order): :data:`PLOT_NAMES` for one tank (or none
    given); for several, the :data:`TANK_PLOTS` of each tank suffixed with its name
    (``wrench-cup2.png``), then energy.png, joints.png, tracking.png and housner.png."""
    tanks = list(tanks)
    if len(tanks) <= 1:
        return PLOT_NAMES
    per_tank = [suffixed(n, s) for s in suffixes(tanks) for n in TANK_PLOTS]
    return tuple(per_tank) + tuple(n for n in PLOT_NAMES if n not in TANK_PLOTS)


def tank_views(result) -> list[tuple[str, SimpleNamespace]]:
    """(suffix, view) per tank. A view has ``t``, ``status``, ``name``, ``index`` (in
    ``result.tanks``), ``label`` (" - tank <name>" for titles, "" for a single tank) and the
    arrays of :data:`FIELDS` (None where absent). A single tank (no ``tanks``, or one):
    ("", the result's own arrays)."""
    t, status = result.t, result.status
    tanks = list(getattr(result, "tanks", None) or [])
    if len(tanks) <= 1:
        name = str(getattr(tanks[0], "name", "") or "") if tanks else ""
        return [("", SimpleNamespace(t=t, status=status, name=name, label="", index=0,
                                     **{f: getattr(result, f, None) for f in FIELDS}))]
    names = [str(getattr(k, "name", "") or f"tank{i}") for i, k in enumerate(tanks)]
    views = []
    for i, (suffix, name, k) in enumerate(zip(suffixes(names), names, tanks, strict=True)):
        arrays = {f: getattr(k, f, None) for f in FIELDS}
        views.append((suffix, SimpleNamespace(t=t, status=status, name=name, index=i,
                                              label=f" - tank {name}", **arrays)))
    return views
