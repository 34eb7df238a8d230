"""What each command writes into ``--out``: file names, CSV columns and figures, atomically.

``ride optimise`` writes through :func:`ridecli.optimisation.write_outputs`.
"""

from __future__ import annotations

from pathlib import Path

from ridecli import io, plots, study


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
    out = Path(out)
    io.atomic_write(out / "simulate.csv", io.csv_text(document["rows"],
                                                     simulate_columns(document)))
    io.atomic_write(out / "simulate.json", io.json_text(document))


def write_compare_damping(setup, document, out):
    """``compare-damping.csv``, ``.json`` and the three figures."""
    out = Path(out)
    io.atomic_write(out / "compare-damping.csv",
                    io.csv_text(document["rows"], comparison_columns(document)))
    io.atomic_write(out / "compare-damping.json", io.json_text(document))
    for name, data in study.compare_damping_figures(setup, document).items():
        io.atomic_write(out / name, data)


def write_sweep(document, out):
    """``table4.csv`` (header ``quantity,row,<speed> km/h...,Average (%)``), ``table4.json``
    and ``f-vs-speed.png``."""
    out = Path(out)
    columns = [("quantity", "quantity"), ("row", "row")] + [
        (column, column) for column in document["columns"]]
    io.atomic_write(out / "table4.csv", io.csv_text(document["table4"], columns))
    io.atomic_write(out / "table4.json", io.json_text(document))
    io.atomic_write(out / "f-vs-speed.png", plots.f_against_speed(document))
