"""What each command writes into ``--out``: file names, CSV columns and figures, each
command's files as one unit (:func:`ridecli.outdir.commit`).

CSV columns are ``name [unit]`` from a result's units map (:func:`ridecli.results.csv_columns`);
the JSON is the result's :meth:`~ridecli.results.Result.to_dict`. ``ride optimise`` writes
through :func:`ridecli.optimisation.write_outputs`.
"""

from __future__ import annotations

from ridecli import io, outdir, plots, study
from ridecli.results import csv_columns


def write_simulate(result, out):
    """``simulate.csv`` and ``simulate.json`` of a :class:`~ridecli.results.SimulationResult`."""
    outdir.commit(out, "simulate", {
        "simulate.csv": io.csv_text(result.rows, csv_columns(result.units)),
        "simulate.json": io.json_text(result.to_dict())})


def write_compare_damping(setup, result, out):
    """``compare-damping.csv``, ``.json`` and the three figures of a
    :class:`~ridecli.results.ComparisonResult`."""
    files = {"compare-damping.csv": io.csv_text(result.rows, csv_columns(result.units)),
             "compare-damping.json": io.json_text(result.to_dict()),
             **study.compare_damping_figures(setup, result)}
    outdir.commit(out, "compare-damping", files)


def write_sweep(result, out):
    """``table4.csv`` (the paper's layout: ``quantity,row,<speed> km/h...,Average (%)``),
    ``table4.json`` and ``f-vs-speed.png`` of a :class:`~ridecli.results.SweepResult`."""
    columns, rows, _ = result.table4_wide()
    header = [("quantity", "quantity"), ("row", "row")] + [(column, column)
                                                           for column in columns]
    outdir.commit(out, "sweep", {"table4.csv": io.csv_text(rows, header),
                                 "table4.json": io.json_text(result.to_dict()),
                                 "f-vs-speed.png": plots.f_against_speed(result)})
