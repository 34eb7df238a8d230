"""The bar chart of ``ride sensitivity``, in the style of :mod:`ridecli.output.plots` (a
:class:`matplotlib.figure.Figure` without pyplot, matplotlib imported by the first figure)."""

from __future__ import annotations

import numpy as np

from ridecli.output.plots import _figure

#: Bars of each method: (index key, its confidence key, label).
_BARS = {"sobol": (("s1", "s1_conf", "first order S1"), ("st", "st_conf", "total order ST")),
         "morris": (("mu_star", "mu_star_conf", "mu*"), ("sigma", None, "sigma"))}


def sensitivity_figure(result):
    """One panel per response: each variable's indices as bars with their 95 % bootstrap
    intervals (Sobol: S1 and ST; Morris: mu* and sigma).

    Parameters
    ----------
    result : SensitivityResult
    """
    panels = [(record["term"], record["response"], record["speed_kmh"])
              for record in result.responses]
    names = [variable["name"] for variable in result.variables]
    columns = min(len(panels), 3)
    lines = -(-len(panels) // columns)
    figure = _figure(figsize=(4.2 * columns, 3.2 * lines), layout="constrained")
    position = np.arange(len(names))
    width = 0.4
    several = len({speed for _, _, speed in panels}) > 1
    for number, (term, response, speed) in enumerate(panels):
        axes = figure.add_subplot(lines, columns, number + 1)
        rows = {row["variable"]: row for row in result.rows
                if row["term"] == term and row["speed_kmh"] == speed}
        for bar, (key, conf, label) in enumerate(_BARS[result.method]):
            values = [rows[name][key] for name in names]
            errors = None if conf is None else [rows[name][conf] for name in names]
            axes.bar(position + (bar - 0.5) * width, values, width, yerr=errors, capsize=2,
                     color=f"C{bar}", label=label)
        axes.set_xticks(position, names, rotation=45, fontsize=8)
        where = f" at {speed:g} km/h" if several else ""
        axes.set_title(f"{term}: {response}{where}", fontsize=9)
        axes.grid(True, axis="y", alpha=0.3)
        if number == 0:
            axes.legend(fontsize=7)
    figure.suptitle(f"{result.method} sensitivity, {result.evaluations} evaluations "
                    f"({result.evaluation_method})", fontsize=10)
    return figure
