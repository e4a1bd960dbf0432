"""Boundary mesh of the liquid in a rectangular tank, in the tank frame T.

The liquid occupies -b/2 <= x <= b/2, 0 <= z <= xi(x). The free surface has N + 1 nodes at
fixed x (Eulerian, paper eq. 34); each wall has ``n_wall`` elements over its wetted height,
graded towards the free surface, the bottom ``n_bottom`` evenly spaced elements.
Counter-clockwise traversal: bottom (left to right), right wall (up), free surface (right to
left), left wall (down). Every corner is a double node.

Points are numbered free surface first (left to right, as the state is), then the bottom
(left to right), then the right wall's interior nodes (upwards), then the left wall's
(downwards).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bem import Topology


@dataclass(frozen=True)
class TankMesh:
    """Topology and node placement of the liquid boundary.

    Attributes:
        x: free-surface node abscissae in T, shape (N + 1,), from -b/2 to b/2.
        n_wall: elements per side wall; n_bottom: elements on the bottom.
    """

    x: np.ndarray
    n_wall: int
    n_bottom: int

    def __post_init__(self) -> None:
        n1 = self.x.size
        nb, nw = self.n_bottom, self.n_wall
        bottom = n1 + np.arange(nb + 1)
        right = n1 + nb + 1 + np.arange(nw - 1)
        left = n1 + nb + 1 + nw - 1 + np.arange(nw - 1)
        sides = {
            "bottom": bottom,
            "right": np.concatenate([[bottom[-1]], right, [n1 - 1]]),
            "surface": np.arange(n1)[::-1],
            "left": np.concatenate([[0], left, [bottom[0]]]),
        }
        slot_point, elem_a, ranges = [], [], {}
        start = 0
        for name, pts in sides.items():
            slot_point.append(pts)
            ranges[name] = np.arange(start, start + pts.size)
            elem_a.append(ranges[name][:-1])
            start += pts.size
        slot_point = np.concatenate(slot_point)
        elem_a = np.concatenate(elem_a)
        topo = Topology(elem_a=elem_a, elem_b=elem_a + 1, slot_point=slot_point,
                        n_points=n1 + nb + 1 + 2 * (nw - 1))
        set_ = object.__setattr__
        set_(self, "topology", topo)
        set_(self, "side_slots", ranges)
        # free-surface slots in point order (left to right)
        set_(self, "surface_slots", ranges["surface"][::-1])
        wall = np.concatenate([ranges["bottom"], ranges["right"], ranges["left"]])
        set_(self, "wall_slots", wall)
        set_(self, "free_points", np.arange(n1, topo.n_points))
        normals = np.zeros((slot_point.size, 2))
        normals[ranges["bottom"]] = (0.0, -1.0)
        normals[ranges["right"]] = (1.0, 0.0)
        normals[ranges["left"]] = (-1.0, 0.0)
        set_(self, "wall_normals", normals[wall])
        is_wall_elem = np.ones(elem_a.size, bool)
        is_wall_elem[np.isin(elem_a, ranges["surface"])] = False
        set_(self, "wall_elements", np.flatnonzero(is_wall_elem))
        # wall nodes graded towards the free surface: spacing there is half the mean, where
        # the corner singularity of the pressure problem sits (halves the S_x and J errors)
        frac = np.linspace(0.0, 1.0, nw + 1)
        set_(self, "_frac", frac + 0.5 * frac * (1.0 - frac))
        set_(self, "_xb", np.linspace(self.x[0], self.x[-1], nb + 1))

    @property
    def n_surface(self) -> int:
        """Number of free-surface nodes N + 1."""
        return self.x.size

    def slot_coordinates(self, xi: np.ndarray) -> np.ndarray:
        """Coordinates (x, z) in T of every slot for free-surface heights ``xi`` (N + 1,)."""
        r = self.side_slots
        xy = np.empty((self.topology.slot_point.size, 2))
        xy[r["bottom"], 0] = self._xb
        xy[r["bottom"], 1] = 0.0
        xy[r["right"], 0] = self.x[-1]
        xy[r["right"], 1] = xi[-1] * self._frac
        xy[r["surface"], 0] = self.x[::-1]
        xy[r["surface"], 1] = xi[::-1]
        xy[r["left"], 0] = self.x[0]
        xy[r["left"], 1] = xi[0] * self._frac[::-1]
        return xy

    def point_coordinates(self, slot_xy: np.ndarray) -> np.ndarray:
        """Coordinates of every point, shape (M, 2), from the slot coordinates."""
        return slot_xy[self.topology.primary_slot]
