"""Figures of ``ride damper``: bench data against the fitted law, and a vehicle's damper laws.

Each function returns a :class:`matplotlib.figure.Figure` built from the result alone;
:func:`ridecli.output.plots.png` makes the PNG bytes.
"""

from __future__ import annotations

import numpy as np

from ridecli.output.plots import _figure, png


def fit_figure(result):
    """Bench data against the fitted law with its 95 % confidence band, and the residuals.

    Parameters
    ----------
    result : DamperFitResult
    """
    figure = _figure(figsize=(7.5, 6.5), layout="constrained")
    top, bottom = figure.subplots(2, 1, sharex=True, height_ratios=(3, 1.3))
    velocity = np.array([row["velocity"] for row in result.rows])
    force = np.array([row["force"] for row in result.rows])
    residual = np.array([row["residual"] for row in result.rows])
    curve = {key: np.array([record[key] for record in result.curve])
             for key in ("velocity", "force", "force_lower", "force_upper")}
    fit = result.fit
    level = f"{fit['confidence'] * 100:g} %"
    top.fill_between(curve["velocity"], curve["force_lower"] / 1e3, curve["force_upper"] / 1e3,
                     color="C0", alpha=0.25, linewidth=0, label=f"{level} confidence band")
    top.plot(curve["velocity"], curve["force"] / 1e3, color="C0",
             label=f"fitted {fit['law']} law")
    top.plot(velocity, force / 1e3, "k.", markersize=6, label="bench data")
    top.axhline(0.0, color="0.5", linewidth=0.6)
    top.axvline(0.0, color="0.5", linewidth=0.6)
    top.set_ylabel("damper force F [kN]")
    top.set_title(", ".join(f"{p['parameter']} = {p['value']:.4g} ± "
                            f"{p['upper'] - p['value']:.2g}"
                            + ("" if p["unit"] == "-" else f" {p['unit']}")
                            for p in result.parameters) + f" ({level} intervals)", fontsize=9)
    _sides(top)
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="upper left")
    spread = fit["residual_sd"]
    bottom.plot(velocity, residual, "k.", markersize=6)
    for sign in (-2, 2):
        bottom.axhline(sign * spread, color="C3", linestyle="--", linewidth=0.8,
                       label="±2 residual SD" if sign > 0 else None)
    bottom.axhline(0.0, color="0.5", linewidth=0.6)
    bottom.set_xlabel("relative velocity v [m/s] (extension positive)")
    bottom.set_ylabel("residual [N]")
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=8, loc="lower left")
    figure.suptitle(f"ride damper fit: {result.bench_file}, {fit['points']} points, "
                    f"residual SD {spread:.3g} N", fontsize=10)
    return figure


def _sides(axes, height=0.5):
    """Name the two sides of a force-velocity axes at ``height`` (a fraction of the axes),
    away from the curves [-]."""
    for x, text, align in ((0.97, "rebound\nv > 0, F > 0", "right"),
                           (0.03, "compression\nv < 0, F < 0", "left")):
        axes.text(x, height, text, transform=axes.transAxes, ha=align, va="center", fontsize=8,
                  color="0.3")


def laws_figure(result):
    """Every drawn link's force-velocity law over both sides, with its linear coefficient
    and, in an inset, the bleed region.

    Parameters
    ----------
    result : DamperPlotResult
    """
    count = len(result.dampers)
    columns = min(count, 3)
    lines = -(-count // columns)
    figure = _figure(figsize=(5.2 * columns, 4.3 * lines), layout="constrained")
    for index, damper in enumerate(result.dampers):
        axes = figure.add_subplot(lines, columns, index + 1)
        rows = [row for row in result.rows if row["link"] == damper["link"]]
        velocity = np.array([row["velocity"] for row in rows])
        force = np.array([row["force"] for row in rows])
        axes.plot(velocity, force / 1e3, "k", linewidth=2, label=f"{damper['law']} law")
        axes.plot(velocity, damper["damping"] * velocity / 1e3, color="C0", linestyle="--",
                  linewidth=1, label=f"linear damping {damper['damping']:g} N s/m")
        axes.axhline(0.0, color="0.5", linewidth=0.6)
        axes.axvline(0.0, color="0.5", linewidth=0.6)
        ratio = damper["rebound_compression_ratio"]
        axes.set_title(damper["link"] + ("" if ratio is None else
                                         f" (rebound/compression {ratio:.2f})"), fontsize=10)
        axes.set_xlabel("relative velocity v [m/s] (extension positive)")
        axes.set_ylabel("damper force F [kN]")
        _sides(axes, 0.62)  # between the legend and the inset
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, 0.88))
        bleed = damper["v_bleed"]
        if bleed:
            near = np.abs(velocity) <= 5 * bleed * (1 + 1e-9)
            inset = axes.inset_axes([0.6, 0.1, 0.36, 0.34])
            inset.plot(velocity[near] * 1e3, force[near], "k")
            inset.axvspan(-bleed * 1e3, bleed * 1e3, color="0.85")
            inset.set_title(f"bleed region |v| < {bleed * 1e3:g} mm/s (linear)", fontsize=7)
            inset.set_xlabel("v [mm/s]", fontsize=7)
            inset.set_ylabel("F [N]", fontsize=7)
            inset.tick_params(labelsize=6)
    figure.suptitle("ride damper plot: force-velocity laws (eq. 5 sign convention)",
                    fontsize=11)
    return figure


def fit_png(result):
    """PNG bytes of :func:`fit_figure`."""
    return png(fit_figure(result))


def laws_png(result):
    """PNG bytes of :func:`laws_figure`."""
    return png(laws_figure(result))
