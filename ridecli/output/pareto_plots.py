"""Figures of ``ride pareto``: the fronts (pairwise for three or more objectives) with every
evaluated design, the original and the knee marked, and the hypervolume convergence. Each
returns a matplotlib Figure (no pyplot); :func:`png` gives its bytes."""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np

from ridecli.output.plots import _figure, png

__all__ = ["convergence_figure", "front_figure", "png"]


def _label(objective):
    return f"{objective['objective']} [{objective['unit']}]"


def front_figure(result):
    """The front in each pair of objectives: evaluated designs (grey, infeasible ones orange
    crosses), feasible nondominated ones (blue), the original (black square), the compared
    designs (diamonds) and the knee (red star)."""
    pairs = list(combinations(range(len(result.objectives)), 2))
    figure = _figure(figsize=(4.2 * len(pairs), 3.8), layout="constrained")
    axes = figure.subplots(1, len(pairs), squeeze=False)[0]
    knee = result.chosen.get("knee")
    for ax, (a, b) in zip(axes, pairs, strict=True):
        ca, cb = result.objectives[a]["column"], result.objectives[b]["column"]
        for feasible, style in ((True, {"color": "0.7", "label": "evaluated, feasible"}),
                                (False, {"color": "C1", "marker": "x", "alpha": 0.4,
                                         "label": "evaluated, infeasible"})):
            every = np.array([[e[ca], e[cb]] for e in result.evaluations
                              if e["feasible"] == feasible and np.isfinite(e[ca])
                              and np.isfinite(e[cb])]).reshape(-1, 2)
            ax.scatter(every[:, 0], every[:, 1], s=4, **style)
        front = np.array([[r[ca], r[cb]] for r in result.rows]).reshape(-1, 2)
        ax.scatter(front[:, 0], front[:, 1], s=10, color="C0", label="nondominated")
        ax.plot(result.original[ca], result.original[cb], "ks", label="original")
        for k, row in enumerate(result.compared):
            ax.plot(row[ca], row[cb], "D", color=f"C{k + 2}", label=Path(row["design"]).name)
        if knee is not None:
            row = result.evaluations[knee]
            ax.plot(row[ca], row[cb], "r*", markersize=12, label="knee")
        ax.set_xlabel(_label(result.objectives[a]))
        ax.set_ylabel(_label(result.objectives[b]))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    figure.suptitle(f"ride pareto: {result.algorithm.upper()}, {result.nfev} evaluations, "
                    f"{len(result.rows)} nondominated feasible designs")
    return figure


def convergence_figure(result):
    """Hypervolume of the feasible front against evaluations."""
    figure = _figure(figsize=(5.5, 3.8), layout="constrained")
    ax = figure.subplots()
    ax.plot([c["nfev"] for c in result.convergence],
            [c["hypervolume"] for c in result.convergence], "o-", markersize=3)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("hypervolume (objectives scaled to the final front) [-]")
    ax.grid(alpha=0.3)
    return figure
