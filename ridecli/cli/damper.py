"""``ride damper``: ``fit`` a damper law to bench data, ``plot`` a vehicle's damper laws.

A sub-app of ``ride`` (:data:`damper_app`); like every command, each parses its options,
calls one study function (:mod:`ridecli.studies.damper`) and renders its result.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from ridecli.cli import options
from ridecli.cli.invocation import _console, _json, _reporter
from ridecli.cli.running import claim, reports_errors

damper_app = typer.Typer(
    name="damper", no_args_is_help=True, rich_markup_mode="rich",
    help=options.help_text("Damper laws: fit eq. (5) to force-velocity bench data, draw a "
                           "vehicle's laws."),
    context_settings={"help_option_names": ["-h", "--help"]})


@damper_app.command("fit")
@reports_errors
def fit(
    bench: Annotated[Path, typer.Argument(
        help=options.help_text("CSV of bench data with columns 'velocity [<unit>]' (m/s, mm/s, "
                               "cm/s, in/s) and 'force [<unit>]' (N, kN, daN, lbf), velocity "
                               "and force positive in extension (eq. 5)."),
        show_default=False, metavar="BENCH.CSV")],
    law: options.DamperLawOption = None,
    velocity_unit: options.DamperVelocityUnitOption = None,
    v_bleed: options.DamperBleedOption = None,
    json_output: options.JsonOption = False,
    out: options.DamperFitOutOption = None,
):
    """Fit eq. (5)'s c1, c2, c3 (or another law) to bench data, with 95 % intervals."""
    from ridecli.cli import render
    from ridecli.studies import damper as study

    with _reporter() as report:
        if out is not None:
            claim(out)
        result = study.damper_fit(bench, (law or options.DamperLaw.power).value,
                                  (velocity_unit or options.DamperVelocityUnit.mm_s).value,
                                  v_bleed)
        if out is not None:
            study.write_fit(result, out)
            report.say(f"wrote {out}/fit.csv, fit.json, fit.png and damper.yaml")
        if json_output:
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        summary = result.fit
        columns = [render.Column("parameter", lambda row: row["parameter"], text=True),
                   render.Column("value", lambda row: f"{row['value']:.6g}"),
                   render.Column("standard\nerror", lambda row: f"{row['standard_error']:.2g}"),
                   render.Column(f"{summary['confidence'] * 100:g} % interval",
                                 lambda row: f"{row['lower']:.5g} .. {row['upper']:.5g}"),
                   render.Column("unit", lambda row: row["unit"], text=True)]
        console = _console()
        render.show(console, f"ride damper fit: {bench}, {summary['law']} law, "
                    f"{summary['points']} points, residual SD {summary['residual_sd']:.3g} N, "
                    f"R^2 {summary['r_squared']:.5f}", columns, result.parameters)
        console.print()
        sys.stdout.flush()
        sys.stdout.write(study.damper_yaml(result))  # as written: unwrapped, to paste


@damper_app.command("plot")
@reports_errors
def plot(
    vehicle: options.VehicleOption = None,
    set_: options.SetOption = None,
    max_velocity: options.DamperMaxVelocityOption = None,
    json_output: options.JsonOption = False,
    out: options.DamperPlotOutOption = None,
):
    """Draw every damper link's law of a vehicle, both sides, with its bleed region."""
    from ridecli import studies
    from ridecli.cli import render
    from ridecli.studies import damper as study

    with _reporter() as report:
        setup = studies.load_setup(vehicle, None, None, set_ or (), study="damper plot")
        if out is not None:
            claim(out)
        result = study.damper_plot(setup, max_velocity)
        if out is not None:
            study.write_plot(result, out)
            report.say(f"wrote {out}/dampers.png, dampers.csv and dampers.json")
        if json_output:
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        columns = [render.Column("link", lambda row: row["link"], text=True),
                   render.Column("law", lambda row: row["law"], text=True),
                   render.Column("damping\n[N s/m]", lambda row: f"{row['damping']:g}"),
                   render.Column("v_bleed\n[mm/s]", lambda row: "-" if row["v_bleed"] is None
                                 else f"{row['v_bleed'] * 1e3:g}"),
                   render.Column("rebound /\ncompression", lambda row: "-" if row[
                       "rebound_compression_ratio"] is None
                       else f"{row['rebound_compression_ratio']:.3f}")]
        render.show(_console(), f"ride damper plot: {setup.vehicle.name or 'vehicle'}",
                    columns, result.dampers)
