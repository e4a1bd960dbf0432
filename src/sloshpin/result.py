"""The typed result of a run (DESIGN.md section 5). It knows no plotting and no files:
:mod:`sloshpin.io.files` saves and loads it, :mod:`sloshpin.viz` draws it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import Breakdown
from .params import Liquid, Tank

ENERGY_COLUMNS = ("structure_kinetic", "structure_potential", "liquid_kinetic",
                  "liquid_potential")
WRENCH_COLUMNS = ("fx", "fy", "fz", "mx", "my", "mz")
POSE_COLUMNS = ("x", "y", "z", "qx", "qy", "qz", "qw")
STATUSES = ("completed", "breakdown", "interrupted")


@dataclass(frozen=True)
class StructureInfo:
    """The structure of a coupled run, as the result needs it.

    Attributes:
        urdf: the URDF file.
        root: "fixed", "free-flyer" or "planar".
        package_dirs: folders searched for package:// meshes.
        configuration_names, configuration_units: one per entry of q (nq).
        dof_names, dof_units: one per degree of freedom (nv), units of v (qdd: per s).
    """

    urdf: str
    root: str
    package_dirs: tuple[str, ...]
    configuration_names: tuple[str, ...]
    configuration_units: tuple[str, ...]
    dof_names: tuple[str, ...]
    dof_units: tuple[str, ...]


@dataclass
class Result:
    """Time histories of a run. T samples, P probes, N surface points, n degrees of freedom.

    Attributes:
        t: sample times, s, shape (T,).
        probe_x: probe positions, m from the left wall, shape (P,).
        probe_elevation: xi at the probes (height above the tank bottom), m, shape (T, P).
        surface_x: free-surface points, m from the left wall, shape (N,).
        surface_elevation: xi there, m, shape (T, N).
        wrench: the liquid's force (N) and moment (N m, about T's origin) on the tank, in T:
            fx, fy, fz, mx, my, mz, shape (T, 6).
        energy: structure kinetic, structure potential (with springs), liquid kinetic,
            liquid potential, J, shape (T, 4).
        volume: liquid volume, m^3, shape (T,).
        tank_pose: world pose of T: x, y, z (m), quaternion qx, qy, qz, qw, shape (T, 7).
        tank, liquid: the parameters of the run.
        gravity: g, m/s^2, along the world's -z.
        status: "completed", "breakdown" or "interrupted".
        breakdown: when and why the run broke down (None otherwise).
        structure: the structure of a coupled run (None for a prescribed motion).
        q: joint configurations, shape (T, nq); v, qdd: velocities and accelerations,
            shape (T, nv) (None for a prescribed motion).
        q_ref: the controller's reference configurations, shape (T, nq), or None.
        summary: everything else summary.json holds (timing, reports, warnings, settings).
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
    tank: Tank
    liquid: Liquid
    gravity: float
    status: str = "completed"
    breakdown: Breakdown | None = None
    structure: StructureInfo | None = None
    q: np.ndarray | None = None
    v: np.ndarray | None = None
    qdd: np.ndarray | None = None
    q_ref: np.ndarray | None = None
    summary: dict = field(default_factory=dict)

    ARRAYS = ("t", "probe_x", "probe_elevation", "surface_x", "surface_elevation", "wrench",
              "energy", "volume", "tank_pose", "q", "v", "qdd", "q_ref")

    @property
    def message(self) -> str:
        """Why the run stopped early ("" if it did not)."""
        if self.breakdown is not None:
            return self.breakdown.message
        return self.summary.get("message", "")

    @property
    def warnings(self) -> list[str]:
        """What the run warns about (steep surface, motion out of the plane, ...)."""
        return list(self.summary.get("warnings", []))

    @property
    def simulated_time(self) -> float:
        """The last sample's time, s."""
        return float(self.t[-1]) if self.t.size else 0.0

    @property
    def total_energy(self) -> np.ndarray:
        """Sum of the energy columns, J, shape (T,)."""
        return self.energy.sum(axis=1)

    def arrays(self) -> dict[str, np.ndarray]:
        """All arrays present, by their result.npz names."""
        return {k: getattr(self, k) for k in self.ARRAYS if getattr(self, k) is not None}

    def columns(self) -> dict[str, dict[str, list[str]]]:
        """Each array's column names and units: {name: {"columns": [...], "units": [...]}}
        (one entry per column; a 1-D array has one)."""
        probes = [f"xi(x={x:g})" for x in self.probe_x]
        out = {
            "t": (["t"], ["s"]),
            "probe_x": (["x"], ["m"]),
            "probe_elevation": (probes, ["m"] * len(probes)),
            "surface_x": (["x"], ["m"]),
            "surface_elevation": (["xi"], ["m"]),
            "wrench": (list(WRENCH_COLUMNS), ["N"] * 3 + ["N m"] * 3),
            "energy": (list(ENERGY_COLUMNS), ["J"] * 4),
            "volume": (["volume"], ["m^3"]),
            "tank_pose": (list(POSE_COLUMNS), ["m"] * 3 + ["-"] * 4),
        }
        s = self.structure
        if s is not None:
            per_s = [f"{u}/s" if u != "-" else "1/s" for u in s.dof_units]
            out["q"] = (list(s.configuration_names), list(s.configuration_units))
            out["v"] = (list(s.dof_names), per_s)
            out["qdd"] = (list(s.dof_names), [f"{u}/s" for u in per_s])
            if self.q_ref is not None:
                out["q_ref"] = (list(s.configuration_names), list(s.configuration_units))
        return {k: {"columns": c, "units": u} for k, (c, u) in out.items()
                if getattr(self, k) is not None}
