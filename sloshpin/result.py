"""Result arrays of a run, saved as DIR/result.npz and DIR/summary.json (DESIGN.md section 5)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ENERGY_COLUMNS = ("structure_kinetic", "structure_potential", "liquid_kinetic",
                  "liquid_potential")
WRENCH_COLUMNS = ("fx", "fy", "fz", "mx", "my", "mz")


@dataclass
class Result:
    """Time histories of a run. T samples, P probes, N + 1 surface nodes.

    Attributes:
        t: sample times, s, shape (T,).
        probe_x: probe positions, m from the left wall, shape (P,).
        probe_elevation: xi at the probes (height above the tank bottom), m, shape (T, P).
        surface_x: free-surface node positions, m from the left wall, shape (N + 1,).
        surface_elevation: xi at the nodes, m, shape (T, N + 1).
        wrench: the liquid's force (N) and moment (N m, about T's origin) on the tank, in T:
            fx, fy, fz, mx, my, mz, shape (T, 6).
        energy: structure kinetic, structure potential, liquid kinetic, liquid potential, J,
            shape (T, 4).
        volume: liquid volume, m^3, shape (T,).
        tank_pose: world pose (x, z, theta) of the tank frame, shape (T, 3).
        summary: run parameters, status, wall time, real-time factor, warnings.
    """

    t: np.ndarray
    probe_x: np.ndarray
    probe_elevation: np.ndarray
    surface_x: np.ndarray
    surface_elevation: np.ndarray
    wrench: np.ndarray
    energy: np.ndarray
    volume: np.ndarray
    tank_pose: np.ndarray
    summary: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)

    @classmethod
    def from_rows(cls, t: np.ndarray, rows: dict, probe_x: np.ndarray, surface_x: np.ndarray,
                  summary: dict) -> Result:
        """Stack per-sample rows (lists keyed by array name) into a Result."""
        n1, p = surface_x.size, probe_x.size

        def stack(key, width):
            v = rows.get(key, [])
            return np.array(v, float).reshape(len(v), *width) if v else np.zeros((0, *width))

        return cls(t=np.asarray(t, float), probe_x=probe_x,
                   probe_elevation=stack("probe_elevation", (p,)), surface_x=surface_x,
                   surface_elevation=stack("surface_elevation", (n1,)),
                   wrench=stack("wrench", (6,)), energy=stack("energy", (4,)),
                   volume=stack("volume", ()), tank_pose=stack("tank_pose", (3,)),
                   summary=summary)

    @property
    def status(self) -> str:
        """"completed" or "breakdown"."""
        return self.summary.get("status", "completed")

    @property
    def message(self) -> str:
        """Why the run stopped early ("" if it did not)."""
        return self.summary.get("message", "")

    @property
    def q(self) -> np.ndarray | None:
        """Joint positions of a coupled run, shape (T, n); None for prescribed motion."""
        return self.extra.get("q")

    @property
    def v(self) -> np.ndarray | None:
        """Joint velocities of a coupled run, shape (T, n); None for prescribed motion."""
        return self.extra.get("v")

    @property
    def total_energy(self) -> np.ndarray:
        """Sum of the energy columns, J, shape (T,)."""
        return self.energy.sum(axis=1)

    def arrays(self) -> dict[str, np.ndarray]:
        """All arrays by their result.npz names."""
        out = {k: getattr(self, k) for k in (
            "t", "probe_x", "probe_elevation", "surface_x", "surface_elevation", "wrench",
            "energy", "volume", "tank_pose")}
        out.update(self.extra)
        return out

    def save(self, directory: str | Path) -> Path:
        """Write ``result.npz`` and ``summary.json`` into ``directory`` (created)."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(d / "result.npz", **self.arrays())
        with open(d / "summary.json", "w", encoding="utf-8") as f:
            json.dump(_jsonable(self.summary), f, indent=2)
            f.write("\n")
        return d

    @classmethod
    def load(cls, directory: str | Path) -> Result:
        """Read a result written by :meth:`save`."""
        d = Path(directory)
        with np.load(d / "result.npz") as z:
            arrays = {k: z[k] for k in z.files}
        with open(d / "summary.json", encoding="utf-8") as f:
            summary = json.load(f)
        names = ("t", "probe_x", "probe_elevation", "surface_x", "surface_elevation", "wrench",
                 "energy", "volume", "tank_pose")
        res = cls(**{k: arrays.pop(k) for k in names}, summary=summary)
        res.extra = arrays
        return res

    def plot(self, directory: str | Path | None = None, show: bool = False) -> list[Path]:
        """Draw the standard figures; write them as PNG into ``directory`` if given."""
        from .plots import plot_result

        return plot_result(self, directory, show=show)

    def to_html(self, path: str | Path, light: bool = False,
                max_frames: int | None = None) -> Path:
        """Write a self-contained HTML animation of the run; see :func:`sloshpin.html.to_html`.

        ``light=True`` draws a structure's collision geometry and at most 25 frames per
        simulated second; ``max_frames`` caps the frame count. Returns the path written.
        """
        from .html import to_html

        return to_html(self, path, light=light, max_frames=max_frames)


def _jsonable(v):
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return _jsonable(v.tolist())
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return f if np.isfinite(f) else str(f)
    if isinstance(v, np.integer):
        return int(v)
    return v
