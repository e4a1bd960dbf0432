"""Reports on the recorded free surface: how the sloshing dies out."""

from __future__ import annotations

import numpy as np


def slosh_decay(t: np.ndarray, surface: np.ndarray, period: float) -> dict | None:
    """How the sloshing dies out: the range of the wall elevations per first-mode period.

    Args:
        t: sample times, s, shape (T,).
        surface: elevations, m, shape (T, N); the first and last columns are at the walls.
        period: the first-mode period T_1, s.

    Returns:
        ``ranges`` (m): max - min of xi at the two walls (the larger) over consecutive
        windows of one period from t = 0; ``settled_time`` (s): the start of the first window
        after which every range stays below 10 % of the first window's (None if it never
        does). None for a run shorter than two periods.
    """
    if t.size < 2 or t[-1] < 2 * period:
        return None
    n = int(t[-1] / period)
    ranges = []
    for k in range(n):
        m = (t >= k * period) & (t <= (k + 1) * period)
        walls = surface[m][:, [0, -1]]
        ranges.append(float(np.max(walls.max(axis=0) - walls.min(axis=0))))
    ranges = np.array(ranges)
    small = ranges < 0.1 * ranges[0]
    settled = None
    for k in range(n):
        if small[k:].all():
            settled = k * period
            break
    return {"period": period, "ranges": ranges.tolist(), "settled_time": settled,
            "criterion": "wall-elevation range per first-mode period below 10 % of the "
                         "first period's"}
