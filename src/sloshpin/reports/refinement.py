"""How far a result is from a reference run of the same scenario (finer mesh, shorter
step): the differences that README's accuracy statements are about, each over the
reference's own scale.

- probes: max_t |eta - eta_ref| / max_t |eta_ref|, eta the elevation above the still level,
  per probe;
- force: max_t |(f_x, f_z) - ref| / max_t |(f_x, f_z)_ref - (f_x, f_z)_ref(0)|, the in-plane
  force against the peak of its excursion from t = 0 (the hydrostatic weight does not count
  as scale); moment: the same for m_y;
- q (coupled runs): per joint that moves, max_t |q - q_ref| / max_t |q_ref - q_ref(0)|.

The two results are compared at the times they share (to 1e-9 s): give the reference a
step that divides the result's and the same sample interval.
"""

from __future__ import annotations

import numpy as np

from ..result import Result

MOVING = 1e-9  # a joint whose excursion is below this (rad or m) does not move


def refinement_error(result: Result, reference: Result) -> dict:
    """The differences of ``result`` from ``reference`` (fractions, not %), as in the module
    docstring: ``{"probes": [...], "force": f, "moment": m, "q": [...] or None, "times": n}``
    with n the number of shared sample times.

    Raises:
        ValueError: the two share fewer than two sample times.
    """
    t, tr = np.asarray(result.t), np.asarray(reference.t)
    k = np.searchsorted(tr, t)
    k = np.clip(k, 0, max(tr.size - 1, 0))
    same = np.abs(tr[k] - t) < 1e-9 if tr.size else np.zeros(t.size, bool)
    if same.sum() < 2:
        raise ValueError("the result and the reference share fewer than two sample times: "
                         "give the reference a step that divides the result's and the same "
                         "output.sample_interval")
    i, j = np.flatnonzero(same), k[same]
    fill = result.tank.fill

    def scaled(a, b, scale):
        return float(np.abs(a - b).max() / scale) if scale > 0 else 0.0

    out = {"times": int(i.size), "probes": []}
    pe, pr = result.probe_elevation[i] - fill, reference.probe_elevation[j] - fill
    for c in range(pr.shape[1]):
        out["probes"].append(scaled(pe[:, c], pr[:, c], np.abs(pr[:, c]).max()))
    w, wr = result.wrench[i], reference.wrench[j]
    f, fr = w[:, [0, 2]], wr[:, [0, 2]]
    out["force"] = float(np.linalg.norm(f - fr, axis=1).max()
                         / max(np.linalg.norm(fr - fr[0], axis=1).max(), 1e-300))
    out["moment"] = scaled(w[:, 4], wr[:, 4], np.abs(wr[:, 4] - wr[0, 4]).max())
    if result.q is not None and reference.q is not None and len(reference.q):
        q, qr = result.q[i], reference.q[j]
        errs = []
        for c in range(qr.shape[1]):
            excursion = np.abs(qr[:, c] - qr[0, c]).max()
            if excursion > MOVING:
                errs.append(scaled(q[:, c], qr[:, c], excursion))
        out["q"] = errs
    else:
        out["q"] = None
    return out
