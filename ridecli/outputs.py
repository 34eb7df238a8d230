"""What each command writes into ``--out``: file names, CSV columns and figures, each
command's files as one unit (:func:`ridecli.outdir.commit`).

``ride optimise`` writes through :func:`ridecli.optimisation.write_outputs`.
"""

from __future__ import annotations

from ridecli import io, outdir, plots, study


def simulate_columns(document):
    """CSV columns (key, header) of a ``simulate`` document's rows."""
    columns = []
    for key, unit in document["units"].items():
        header = key if key == "comfort" else f"{'speed' if key == 'speed_kmh' else key} [{unit}]"
        columns.append((key, header))
        if document.get("realisations", 1) > 1 and key not in ("speed_kmh", "comfort"):
            columns.append((f"{key}_se", f"{key}_se [{unit}]"))
    return columns


def comparison_columns(document):
    """CSV columns of a compare-damping document: each response, its SE, ratio and ratio SE."""
    columns = [("speed_kmh", "speed [km/h]"), ("model", "model")]
    for key, unit in document["units"].items():
        if key in ("speed_kmh", "model"):
            continue
        if key == "comfort" or key.startswith("c_eq "):
            columns.append((key, key if key == "comfort" else f"{key} [{unit}]"))
            continue
        columns += [(key, f"{key} [{unit}]"), (f"{key}_se", f"{key}_se [{unit}]"),
                    (f"{key}_ratio", f"{key}_ratio [-]"),
                    (f"{key}_ratio_se", f"{key}_ratio_se [-]")]
    return columns


def write_simulate(document, out):
    """``simulate.csv`` and ``simulate.json``."""
    outdir.commit(out, "simulate", {
        "simulate.csv": io.csv_text(document["rows"], simulate_columns(document)),
        "simulate.json": io.json_text(document)})


def write_compare_damping(setup, document, out):
    """``compare-damping.csv``, ``.json`` and the three figures."""
    files = {"compare-damping.csv": io.csv_text(document["rows"], comparison_columns(document)),
             "compare-damping.json": io.json_text(document),
             **study.compare_damping_figures(setup, document)}
    outdir.commit(out, "compare-damping", files)


def write_sweep(document, out):
    """``table4.csv`` (header ``quantity,row,<speed> km/h...,Average (%)``), ``table4.json``
    and ``f-vs-speed.png``."""
    columns = [("quantity", "quantity"), ("row", "row")] + [
        (column, column) for column in document["columns"]]
    outdir.commit(out, "sweep", {"table4.csv": io.csv_text(document["table4"], columns),
                                 "table4.json": io.json_text(document),
                                 "f-vs-speed.png": plots.f_against_speed(document)})
