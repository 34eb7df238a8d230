"""The mode shapes of ``ride modes`` on the vehicle's side view, in the style of
:mod:`ridecli.output.plots` (a :class:`matplotlib.figure.Figure` without pyplot)."""

from __future__ import annotations

from ridecli.output.plots import _figure

#: Drawn height of the largest displacement of a mode (its shapes are scaled to 1 m there), in
#: levels of the side view: 0.4 keeps a displaced body below the static line of the next.
DRAWN_DISPLACEMENT = 0.4

#: Half-length of the bar drawn for a body whose links all meet it at one point (a seat, an
#: axle) [m].
POINT_BODY = 0.25


def _bar(body, amplitude):
    """The ends (x [m]) and displaced heights [levels] of one body in one mode."""
    low, high = body["x_min"], body["x_max"]
    if high - low < 2 * POINT_BODY:
        low, high = body["x"] - POINT_BODY, body["x"] + POINT_BODY
    heave, pitch = amplitude.get((body["body"], "heave"), 0.0), amplitude.get(
        (body["body"], "pitch"), 0.0)
    ends = (low, high)
    heights = [body["level"] + DRAWN_DISPLACEMENT * (heave + (x - body["x"]) * pitch)
               for x in ends]
    return ends, heights


def modes_figure(result):
    """One panel per undamped mode: each body as a bar at its level (grey dashed: at rest;
    coloured: displaced by the mode, the largest displacement drawn 0.4 levels), the frequency,
    damped frequency and damping ratio in the panel's title.

    Parameters
    ----------
    result : ModesResult
    """
    count = len(result.rows)
    columns = min(count, 4)
    lines = -(-count // columns)
    figure = _figure(figsize=(3.6 * columns, 3.0 * lines + 0.6), layout="constrained")
    levels = sorted({body["level"] for body in result.bodies})
    names = {level: "\n".join(body["body"] for body in result.bodies if body["level"] == level)
             for level in levels}
    for number, row in enumerate(result.rows):
        axes = figure.add_subplot(lines, columns, number + 1)
        amplitude = {(shape["body"], shape["motion"]): shape["amplitude"]
                     for shape in result.shapes if shape["mode"] == row["mode"]}
        for index, body in enumerate(result.bodies):
            ends, heights = _bar(body, amplitude)
            axes.plot(ends, [body["level"]] * 2, color="0.6", linestyle="--", linewidth=1.0,
                      label="at rest" if index == 0 else None)
            axes.plot(ends, heights, color=f"C{index % 10}", linewidth=2.5, marker="o",
                      markersize=3, label=body["body"])
        damped = ("overdamped" if row["damped_frequency"] is None else
                  f"damped {row['damped_frequency']:.3g} Hz, zeta {row['damping_ratio']:.2g}")
        axes.set_title(f"{row['mode']}: {row['name']}\n{row['frequency']:.3g} Hz ({damped})",
                       fontsize=8)
        axes.set_yticks(levels, [names[level] for level in levels])
        axes.set_ylim(levels[0] - 0.7, levels[-1] + 0.7)
        axes.tick_params(labelsize=7)
        axes.grid(True, alpha=0.3)
        if number % columns == 0:
            axes.set_ylabel("bodies at rest; displacement normalised [-]", fontsize=7)
        if number >= count - columns:
            axes.set_xlabel("longitudinal position x [m], forward +", fontsize=7)
    handles, labels = figure.axes[0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 7),
                  fontsize=7)
    where = (f", statlin at {result.speed_kmh:g} km/h" if result.speed_kmh is not None else "")
    figure.suptitle(f"mode shapes on the side view (damping {result.damping}{where}); "
                    "largest displacement drawn as 0.4 levels", fontsize=9)
    return figure
