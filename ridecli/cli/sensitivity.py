"""``ride sensitivity``: which variables matter, with its terminal tables (registered on the
app by :mod:`ridecli.cli.app`)."""

from __future__ import annotations

import typer

from ridecli.cli import options
from ridecli.cli.invocation import _console, _json, _refuse_with_resume, _reporter
from ridecli.cli.running import claim, interrupt_code, reports_errors
from ridecli.studies import execution, settings


def _sensitivity_columns(result):
    """Terminal columns of ``ride sensitivity``: variable, term, then each index with its
    interval."""
    from ridecli.cli import render

    keys = [key for key in result.units if key not in ("variable", "term", "response",
                                                       "speed_kmh")]
    shown = [key for key in keys if not key.endswith("_conf")]
    several = len({record["speed_kmh"] for record in result.responses}) > 1
    columns = [render.Column("variable", lambda row: row["variable"], text=True),
               render.Column("term", lambda row: f"{row['term']} {row['response']}" + (
                   f" @{row['speed_kmh']:g}km/h" if several else ""), text=True)]
    for key in shown:
        columns.append(render.Column(f"{key}\n[{result.units[key]}]", lambda row, key=key:
                                     render.value_text(row[key], row.get(f"{key}_conf"),
                                                       digits=3)))
    return columns


def _active_bound_columns():
    """Terminal columns of the active-bounds table of ``ride sensitivity --design``."""
    from ridecli.cli import render

    return [render.Column("variable", lambda row: row["variable"], text=True),
            render.Column("active", lambda row: row["active"], text=True),
            render.Column("term", lambda row: f"{row['term']} {row['response']}", text=True),
            render.Column("elasticity\n[-]", lambda row: render.value_text(row["elasticity"],
                                                                          digits=3)),
            render.Column("gain per 1 %\nmore range [%]", lambda row: render.value_text(
                row["gain_per_percent_range"], digits=3))]


@reports_errors
def sensitivity(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.SensitivityConfigOption = None,
    run: options.OptimiseRunOption = None,
    method: options.SensitivityMethodOption = None,
    samples: options.SensitivitySamplesOption = None,
    design: options.SensitivityDesignOption = None,
    seed: options.SeedOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.SensitivityOutOption = None,
    resume: options.SensitivityResumeOption = None,
):
    """Which variables matter: Sobol indices (or Morris screening) of f1..f5 over the bounds."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import render
    from ridecli.studies import sensitivity as study

    if resume is not None:
        _refuse_with_resume("sensitivity", resume / study.MANIFEST, arguments)
        record = studies.check_record(resume, study.MANIFEST, "sensitivity",
                                      "; a finished run removes it",
                                      (("method", str), ("samples", int)))
        section = ("pareto" if isinstance(record["config"], dict)
                   and "pareto" in record["config"] else "optimise")
        setup = studies.load_resolved(record["config"], str(resume / study.MANIFEST),
                                      ("vehicle", "road", "run", section))
        setup = execution.resumed(setup, settings.execution_overrides("sensitivity", arguments))
        method_name, samples, design = record["method"], record["samples"], record.get("design")
        if design is not None and not isinstance(design, str):
            from ridecli.errors import ConfigError

            raise ConfigError(f"{resume / study.MANIFEST}: [design] expected a path or null, "
                              f"got {design!r:.40}")
        out = resume
    else:
        setup = study.load_study(vehicle, road, run, config, set_ or (),
                                 settings.overrides("sensitivity", arguments))
        method_name = (method or options.SensitivityMethod.sobol).value
    if out is not None:
        claim(out)
    with _reporter() as report:
        reported = [0]

        def progress(done, total):  # a plain line per tenth of the evaluations
            tenth = 10 * done // total
            if tenth > reported[0]:
                reported[0] = tenth
                report.say(f"sensitivity: {10 * tenth}% ({done}/{total} evaluations)")

        try:
            with report.timed("sensitivity"):
                result = study.sensitivity(setup, method_name, samples, design, progress, out,
                                           resume is not None)
        except KeyboardInterrupt as error:
            report.close()
            where = (f"the checkpoint in {out} keeps every finished chunk; continue with: "
                     f"ride sensitivity --resume {out}") if out is not None else (
                     "nothing was saved (no --out)")
            typer.echo(f"interrupted: {where}", err=True)
            raise typer.Exit(interrupt_code(error)) from None
        report.close()
        if out is not None:
            study.write_outputs(result, out)
            extra = ", active-bounds.csv" if result.active_bounds is not None else ""
            report.say(f"wrote {out}/sensitivity.csv, sensitivity.json{extra} and "
                       "sensitivity.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render.show(_console(), f"ride sensitivity: {result.method}, {result.evaluations} "
                    f"evaluations by {result.evaluation_method} (value±95 % half-width)",
                    _sensitivity_columns(result), result.rows, index=2,
                    section=lambda row: (row["term"], row["speed_kmh"]))
        if result.active_bounds is not None:
            _console().print()
            render.show(_console(), f"at {result.design_file or 'the design'}: active bounds, "
                        "local elasticity (x/f) df/dx, gain in % per 1 % more range",
                        _active_bound_columns(), result.active_bounds, index=2,
                        section=lambda row: row["variable"])
