"""Draw docs/tank-frame.png, the README's picture of where the tank frame T sits.

Usage: python docs/tank_frame.py
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, Polygon, Rectangle


def arrow(ax, x0, y0, x1, y1, colour, text, dx=0.0, dy=0.0):
    ax.add_patch(FancyArrowPatch((x0, y0), (x1, y1), arrowstyle="-|>", mutation_scale=14,
                                 lw=2, color=colour))
    ax.text(x1 + dx, y1 + dy, text, color=colour, fontsize=11, ha="center", va="center")


def main() -> None:
    fig = Figure(figsize=(7.0, 4.6), layout="tight")
    ax = fig.subplots()
    b, h, fill = 0.20, 0.15, 0.09
    # the robot's flange (the end link) and its frame, z pointing down as a tool's does
    ax.add_patch(Rectangle((-0.04, h + 0.01), 0.08, 0.05, color="0.75"))
    ax.text(0.05, h + 0.045, "end link (e.g. tool0)", fontsize=10, va="center")
    fx, fy = 0.0, h + 0.035
    ax.plot(fx, fy, "ko", ms=4)
    arrow(ax, fx, fy, fx + 0.03, fy, "C3", "x", dx=0.008)
    arrow(ax, fx, fy, fx, fy - 0.022, "C2", "", dy=0.0)
    ax.text(fx - 0.008, fy - 0.012, "z", color="C2", fontsize=11, ha="right", va="center")
    ax.text(-0.05, fy + 0.01, "link frame\n(z points down)", fontsize=9, color="0.3",
            ha="right", va="center")
    # the tank: walls, liquid with a sloshing surface, the lid
    ax.add_patch(Rectangle((-b / 2, 0), b, h, fill=False, lw=2, ec="0.25"))
    surf = [(-b / 2 + i * b / 40, fill + 0.012 * (1 - 2 * i / 40)) for i in range(41)]
    ax.add_patch(Polygon([(-b / 2, 0), *surf, (b / 2, 0)], color="#2a7fff", alpha=0.55))
    ax.plot([-b / 2, b / 2], [fill, fill], ls="--", lw=1, color="0.3")
    ax.text(b / 2 + 0.006, fill, "fill", fontsize=10, va="center")
    ax.annotate("", xy=(-b / 2, -0.022), xytext=(b / 2, -0.022),
                arrowprops={"arrowstyle": "<->", "color": "0.3"})
    ax.text(0, -0.034, "width (x)", ha="center", fontsize=10)
    ax.annotate("", xy=(b / 2 + 0.05, 0), xytext=(b / 2 + 0.05, h),
                arrowprops={"arrowstyle": "<->", "color": "0.3"})
    ax.text(b / 2 + 0.058, h / 2, "height (z)", rotation=90, va="center", fontsize=10)
    # T: origin at the centre of the inner bottom, x along the width, z up
    arrow(ax, 0, 0, 0.06, 0, "C3", "x", dx=0.012)
    arrow(ax, 0, 0, 0, 0.06, "C2", "z", dy=0.012)
    ax.plot(0, 0, "ko", ms=5)
    ax.text(-0.012, -0.012, "T", fontsize=12, weight="bold", ha="right")
    ax.text(0.01, 0.035, "y: along the depth,\ninto the page", fontsize=9, color="0.3")
    # the offset from the link frame to T
    xo = -b / 2 - 0.035
    ax.annotate("", xy=(xo, 0), xytext=(xo, fy),
                arrowprops={"arrowstyle": "-|>", "color": "0.2", "ls": ":"})
    ax.text(xo - 0.006, 0.5 * fy,
            'joint tank_mount\n(ur5_tank.urdf):\nxyz = "0 0 0.163"\nrpy = "3.1416 0 0"',
            fontsize=9, color="0.2", ha="right", va="center")
    ax.set_xlim(-0.25, 0.25)
    ax.set_ylim(-0.05, 0.21)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Where the tank frame T sits: the side view of the slosh plane (x-z)",
                 fontsize=11)
    fig.savefig(Path(__file__).with_name("tank-frame.png"), dpi=110)


if __name__ == "__main__":
    main()
