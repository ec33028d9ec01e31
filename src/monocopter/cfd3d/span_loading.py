"""The span loading of a translating-wing case: its lift in strips along the span, as the forces
function object's bins write it (binData, foam.forces.read_force_bins), and its plot.

A strip's section lift coefficient is lift / (1/2 rho V^2 c dy), c the wing's chord at the
strip's middle: what a blade element of that strip would need to lift in 2-D.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def strip_loading(case_dir: Path, wing, q: float, average_iterations: int) -> dict | None:
    """{y_edges_m, lift_N, chord_m, cl} of a case (the mean over its last average_iterations);
    q = 1/2 rho V^2 [Pa]; None for a case run before the bins were written."""
    from ..foam.forces import NoOutputError, read_force_bins
    try:
        _, edges, bins = read_force_bins(Path(case_dir) / "postProcessing" / "forces")
    except (NoOutputError, FileNotFoundError):
        return None
    lift = bins[-average_iterations:, :, 2].mean(axis=0)
    mid = 0.5 * (edges[1:] + edges[:-1])
    chord = np.interp(mid, wing.y, wing.chord)
    return {"y_edges_m": edges.tolist(), "lift_N": lift.tolist(), "chord_m": chord.tolist(),
            "cl": (lift / (q * chord * np.diff(edges))).tolist()}


def plot(cases: list[dict], path: Path, title: str, reference: tuple[str, float] | None = None) -> Path | None:
    """Strip cl against y / span, one line per case that has a span loading (label: its alpha);
    reference: (label, cl) drawn as a horizontal line.  None when no case has one."""
    rows = [c for c in cases if c.get("span_loading")]
    if not rows:
        return None
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..atomic import save_png
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, c in enumerate(sorted(rows, key=lambda c: c["spec"]["alpha_deg"])):
        sl = c["span_loading"]
        e = np.asarray(sl["y_edges_m"])
        x = 0.5 * (e[1:] + e[:-1])
        ax.step((np.r_[e[0], x, e[-1]] - e[0]) / (e[-1] - e[0]), np.r_[sl["cl"][0], sl["cl"], sl["cl"][-1]], where="mid",
                color=f"C{k}", label=f"CFD, alpha {c['spec']['alpha_deg']:g} deg")
    if reference:
        ax.axhline(reference[1], color="k", ls="--", lw=1, label=reference[0])
    ax.set_xlabel("y / span")
    ax.set_ylabel("strip section lift coefficient")
    ax.set_title(title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)
