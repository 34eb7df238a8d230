"""What each command writes into ``--out``: file names, CSV columns and figures, each
command's files as one unit (:func:`ridecli.output.directories.commit`).

CSV columns are ``name [unit]`` from a result's units map
(:func:`ridecli.studies.results.csv_columns`);
the JSON is the result's :meth:`~ridecli.studies.results.Result.to_dict`. ``ride optimise`` writes
through :func:`ridecli.studies.optimisation_outputs.write_outputs`.
"""

from __future__ import annotations

from ridecli import studies
from ridecli.output import directories, plots, storage
from ridecli.studies.results import csv_columns


def write_simulate(result, out):
    """``simulate.csv`` and ``simulate.json`` of a
    :class:`~ridecli.studies.results.SimulationResult`, with its time histories
    ``histories.npz``."""
    files = {"simulate.csv": storage.csv_text(result.rows, csv_columns(result.units)),
             "simulate.json": storage.json_text(result.to_dict())}
    if result.histories is not None:
        files["histories.npz"] = result.histories.npz_bytes()
    directories.commit(out, "simulate", files)


def write_compare_damping(setup, result, out):
    """``compare-damping.csv``, ``.json`` and the three figures of a
    :class:`~ridecli.studies.results.ComparisonResult`."""
    files = {"compare-damping.csv": storage.csv_text(result.rows, csv_columns(result.units)),
             "compare-damping.json": storage.json_text(result.to_dict()),
             **studies.compare_damping_figures(setup, result)}
    directories.commit(out, "compare-damping", files)


def write_sweep(result, out):
    """``table4.csv`` (the paper's layout: ``quantity,row,<speed> km/h...,Average (%)``),
    ``table4.json`` and ``f-vs-speed.png`` of a :class:`~ridecli.studies.results.SweepResult`."""
    columns, rows, _ = result.table4_wide()
    header = [("quantity", "quantity"), ("row", "row")] + [(column, column)
                                                           for column in columns]
    directories.commit(out, "sweep", {"table4.csv": storage.csv_text(rows, header),
                                 "table4.json": storage.json_text(result.to_dict()),
                                 "f-vs-speed.png": plots.f_against_speed(result)})
