"""Standard figures of a run: probe elevations, surface snapshots, wrench, energy and volume.

Figures are built on :class:`matplotlib.figure.Figure` directly (Agg canvas), so plotting
neither needs a display nor changes pyplot's global backend; pyplot is used only to show
them on request.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..housner import HousnerModel, spring_cart_response
from ..result import Result

PLOT_NAMES = ("elevation.png", "surface.png", "wrench.png", "energy.png", "joints.png",
              "tracking.png", "housner.png")
"""Every file :func:`plot_result` may write."""

DPI = 120
SNAPSHOTS = 6


def plot_result(result: Result, directory: str | Path | None = None,
                show: bool = False) -> list[Path]:
    """Draw the standard figures of ``result``.

    Args:
        result: a run's result (a broken-down run plots what it computed).
        directory: write elevation.png, surface.png, wrench.png and energy.png here
            (created); None writes nothing.
        show: also open the figures in a window (pyplot's interactive backend).

    Returns:
        The PNG files written (empty when ``directory`` is None or there are no samples).
    """
    if result.t.size == 0:
        return []
    figures = {
        "elevation.png": _elevation(result, show),
        "surface.png": _surface(result, show),
        "wrench.png": _wrench(result, show),
        "energy.png": _energy(result, show),
    }
    if result.q is not None:
        figures["joints.png"] = _joints(result, show)
    if result.q_ref is not None:
        figures["tracking.png"] = _tracking(result, show)
    if "spring_cart" in result.summary:
        figures["housner.png"] = _housner(result, show)
    written = []
    if directory is not None:
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        for name, fig in figures.items():
            fig.savefig(d / name, dpi=DPI)
            written.append(d / name)
    if show:
        import matplotlib.pyplot as plt

        plt.show()
    return written


def _names(result: Result) -> list[str]:
    """Column names of q: the joints (with .cos/.sin or .x ... for multi-coordinate ones)."""
    if result.structure is not None:
        return list(result.structure.configuration_names)
    return [f"q{i}" for i in range(result.q.shape[1])]


def _figure(show: bool, rows: int = 1, height: float = 4.0) -> tuple[Figure, list]:
    """A figure 8 x ``height`` inches with ``rows`` axes sharing the x axis, laid out tightly."""
    size = (8.0, height)
    if show:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=size, layout="tight")
    else:
        fig = Figure(figsize=size, layout="tight")
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return fig, list(axes)


def _still_level(result: Result) -> float:
    """Still-liquid depth, m: the mean of the first surface (the volume is conserved)."""
    x, xi = result.surface_x, result.surface_elevation[0]
    area = 0.5 * float(np.sum(np.diff(x) * (xi[:-1] + xi[1:])))
    return area / float(x[-1] - x[0])


def _time_label(result: Result) -> str:
    label = "time t (s)"
    if result.status == "breakdown":
        label += f"  [run broke down at t = {result.t[-1]:.3f} s]"
    return label


def _elevation(result: Result, show: bool) -> Figure:
    """(a) elevation above the still level at each probe (or at the walls if no probes)."""
    fig, (ax,) = _figure(show)
    h = _still_level(result)
    if result.probe_x.size:
        series = [(f"probe at x = {x:.3f} m", result.probe_elevation[:, j])
                  for j, x in enumerate(result.probe_x)]
        title = "Free-surface elevation at the probes"
    else:
        # no probes asked for: the walls are where elevations are largest
        series = [("left wall (x = 0 m)", result.surface_elevation[:, 0]),
                  (f"right wall (x = {result.surface_x[-1]:.3f} m)",
                   result.surface_elevation[:, -1])]
        title = "Free-surface elevation at the walls (no probes given)"
    for label, xi in series:
        ax.plot(result.t, 1e3 * (xi - h), label=label)
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel=_time_label(result), ylabel=f"elevation above still level {h:.3g} m (mm)",
           title=title)
    ax.legend(loc="best", fontsize="small")
    return fig


def _snapshot_indices(n: int) -> list[int]:
    return sorted(set(np.linspace(0, n - 1, min(SNAPSHOTS, n)).round().astype(int).tolist()))


def _surface(result: Result, show: bool) -> Figure:
    """(b) the free surface at about six evenly spaced times, with walls and still level."""
    fig, (ax,) = _figure(show, height=4.5)
    x, h = result.surface_x, _still_level(result)
    idx = _snapshot_indices(result.t.size)
    colours = _viridis(len(idx))
    for c, i in zip(colours, idx, strict=True):
        ax.plot(x, result.surface_elevation[i], color=c, label=f"t = {result.t[i]:.2f} s")
    ax.axhline(h, color="0.4", ls="--", lw=1.0, label=f"still level {h:.3g} m")
    for wall in (x[0], x[-1]):
        ax.axvline(wall, color="0.2", lw=3.0)
    pad = 0.02 * (x[-1] - x[0])
    ax.set_xlim(x[0] - pad, x[-1] + pad)
    ax.set(xlabel="x from the left wall (m)", ylabel="surface height above the bottom (m)",
           title="Free surface in the tank frame (walls in black)")
    # outside the axes: the curves fill the whole tank width
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    return fig


def _viridis(n: int) -> list:
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(v) for v in np.linspace(0.0, 0.9, n)]


def _wrench(result: Result, show: bool) -> Figure:
    """(c) force (fx, fz) and moment (my) of the liquid on the tank, in the tank frame; also
    fy, mx and mz when the tank's motion left its x-z plane."""
    parts = [(0, "fx (N)", "C0"), (2, "fz (N)", "C1"), (4, "my (N m)", "C2")]
    if np.any(np.abs(result.wrench[:, [1, 3, 5]]) > 1e-9):
        parts += [(1, "fy (N)", "C3"), (3, "mx (N m)", "C4"), (5, "mz (N m)", "C5")]
    fig, axes = _figure(show, rows=len(parts), height=2.3 * len(parts) + 0.1)
    for ax, (col, label, colour) in zip(axes, parts, strict=True):
        ax.plot(result.t, result.wrench[:, col], color=colour)
        ax.set_ylabel(label)
    axes[0].set_title("Liquid's force and moment on the tank (tank frame, about its origin)")
    axes[-1].set_xlabel(_time_label(result))
    return fig


def _coordinates(result: Result, q: np.ndarray) -> tuple[list[str], np.ndarray]:
    """Columns of q to draw: a continuous joint's (cos, sin) as its (unwrapped) angle, a
    free-flyer's quaternion as its rotation vector (rad)."""
    names = _names(result)
    out_names, cols, i = [], [], 0
    while i < len(names):
        if names[i].endswith(".qx") and i + 3 < len(names) and names[i + 3].endswith(".qw"):
            # a quaternion as its rotation vector (axis times angle, rad): readable
            quat = q[:, i:i + 4] * np.sign(q[:, i + 3:i + 4] + 1e-300)
            sin_half = np.linalg.norm(quat[:, :3], axis=1)
            angle = 2.0 * np.arctan2(sin_half, quat[:, 3])
            scale = np.where(sin_half > 1e-12, angle / np.maximum(sin_half, 1e-300), 2.0)
            base = names[i][:-3]
            for k, axis in enumerate("xyz"):
                out_names.append(f"{base}.r{axis}")
                cols.append(quat[:, k] * scale)
            i += 4
        elif names[i].endswith(".cos") and i + 1 < len(names) and names[i + 1].endswith(".sin"):
            out_names.append(names[i][:-4])
            cols.append(np.unwrap(np.arctan2(q[:, i + 1], q[:, i])))
            i += 2
        else:
            out_names.append(names[i])
            cols.append(q[:, i])
            i += 1
    return out_names, np.array(cols).T.reshape(len(q), len(cols))


def _joints(result: Result, show: bool) -> Figure:
    """(e) joint positions and velocities of a coupled run."""
    fig, (ax_q, ax_v) = _figure(show, rows=2, height=6.0)
    names, q = _coordinates(result, result.q)
    for i, name in enumerate(names):
        ax_q.plot(result.t, q[:, i], label=name)
    dofs = (list(result.structure.dof_names) if result.structure is not None
            else [f"v{i}" for i in range(result.v.shape[1])])
    for i, name in enumerate(dofs):
        ax_v.plot(result.t, result.v[:, i], label=name)
    ax_q.set(ylabel="q (m or rad)", title="Joint positions and velocities")
    ax_v.set(xlabel=_time_label(result), ylabel="v (m/s or rad/s)")
    ax_q.legend(loc="best", fontsize="small")
    if len(dofs) != len(names):
        ax_v.legend(loc="best", fontsize="small")
    return fig


def _tracking(result: Result, show: bool) -> Figure:
    """(f) joint positions against their reference, and the tracking error q - q_ref."""
    fig, (ax_q, ax_e) = _figure(show, rows=2, height=6.0)
    names, q = _coordinates(result, result.q)
    _, q_ref = _coordinates(result, result.q_ref)
    for i, name in enumerate(names):
        line, = ax_q.plot(result.t, q[:, i], label=name)
        ax_q.plot(result.t, q_ref[:, i], color=line.get_color(), ls="--", lw=1.0)
        err = np.angle(np.exp(1j * (q[:, i] - q_ref[:, i]))) if names[i] not in _names(
            result) else q[:, i] - q_ref[:, i]  # a continuous joint's error wraps
        ax_e.plot(result.t, 1e3 * err, color=line.get_color())
    ax_q.set(ylabel="q (m or rad)",
             title="Joints (solid) and their reference (dashed); tracking error below")
    ax_e.set(xlabel=_time_label(result), ylabel="q - q_ref (mm or mrad)")
    ax_q.legend(loc="best", fontsize="small")
    track = result.summary.get("tracking")
    if track:
        ax_e.set_title(f"largest joint error {1e3 * track['max_joint_error']:.3g} mrad (or mm);"
                       f" tank position error up to {1e3 * track['max_tank_position_error']:.3g}"
                       f" mm", fontsize="small")
    return fig


def _housner(result: Result, show: bool) -> Figure:
    """(f) a spring-mounted cart: the BEM's q(t) beside Housner's two-mass model."""
    cart = result.summary["spring_cart"]
    tank, liquid, g = result.tank, result.liquid, result.gravity
    hm = HousnerModel.of(tank, liquid, g)
    x = spring_cart_response(hm, cart["mass"], cart["stiffness"], cart["damping"],
                             result.summary["rayleigh_mu"], cart["q0"], result.t)
    fig, (ax,) = _figure(show, rows=1, height=4.0)
    ax.plot(result.t, 1e3 * result.q[:, 0], label="sloshpin (nonlinear BEM, true interaction)")
    ax.plot(result.t, 1e3 * x, "--", label=f"Housner's two-mass model (m_0 = {hm.m0:.1f} kg, "
                                          f"m_1 = {hm.m1:.1f} kg)")
    ax.set(xlabel=_time_label(result), ylabel=f"{cart['joint']} position q (mm)",
           title=f"Spring-mounted cart: M = {cart['mass']:.4g} kg, K = {cart['stiffness']:.4g}"
                 f" N/m, C = {cart['damping']:.4g} N s/m")
    ax.legend(loc="best", fontsize="small")
    return fig


def _energy(result: Result, show: bool) -> Figure:
    """(d) kinetic, potential and total energy, and the relative volume drift."""
    fig, (ax_e, ax_v) = _figure(show, rows=2, height=6.0)
    kinetic, potential = result.energy[:, 2], result.energy[:, 3]
    structure = result.energy[:, 0] + result.energy[:, 1]
    if np.any(structure != 0.0):
        ax_e.plot(result.t, structure, label="structure (kinetic + potential + springs)")
        ax_e.plot(result.t, structure + kinetic + potential, "k--", lw=1.2, label="total")
    ax_e.plot(result.t, kinetic, label="liquid kinetic")
    ax_e.plot(result.t, potential, label="liquid potential")
    ax_e.plot(result.t, kinetic + potential, "k", lw=1.2, label="liquid total")
    ax_e.set(ylabel="energy (J)",
             title=("Energy" if np.any(structure != 0.0) else "Liquid energy")
             + " (liquid kinetic: absolute velocity; potential: relative to the still liquid "
               "at the origin)")
    ax_e.legend(loc="best", fontsize="small")
    v0 = result.volume[0]
    ax_v.plot(result.t, 1e6 * (result.volume - v0) / v0, color="C3")
    ax_v.set(xlabel=_time_label(result), ylabel="volume drift (ppm of V(0))",
             title=f"Liquid volume, V(0) = {v0:.4g} m^3")
    return fig
