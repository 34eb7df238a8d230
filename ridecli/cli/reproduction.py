"""``ride reproduce``: the paper end to end (registered on the app by
:mod:`ridecli.cli.app`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ridecli.cli import options
from ridecli.cli.invocation import _refuse_with_resume, _reporter
from ridecli.cli.running import claim, interrupt_code, reports_errors
from ridecli.studies import execution, settings


@reports_errors
def reproduce(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ReproduceConfigOption = None,
    budget: options.BudgetOption = None,
    realisations: options.ReproduceRealisationsOption = None,
    seed: options.SeedOption = None,
    workers: options.WorkersOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    quick: options.QuickOption = False,
    resume: options.ReproduceResumeOption = False,
    set_: options.SetOption = None,
    out: Annotated[Path, typer.Option(
        "--out", help="Directory of the whole study: compare-damping/, optimise/, sweep/, "
        "road/, report.md.", rich_help_panel="Output", metavar="DIR")] = Path("results/paper"),
):
    """The paper end to end: damper models, optimisation, speed sweep, road, report.md."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.studies import reproduction as pipeline

    if resume:
        _refuse_with_resume("reproduce", out / pipeline.MANIFEST, arguments)
        record = pipeline.read_manifest(out)
        setup = studies.load_resolved(record["config"], str(out / pipeline.MANIFEST),
                                    ("vehicle", "road", "run", "optimise"))
        setup = execution.resumed(setup, settings.execution_overrides("reproduce", arguments))
    else:
        setup = pipeline.load(vehicle, road, config, set_ or (),
                              settings.overrides("reproduce", arguments), quick)
    claim(out)
    with _reporter(len(pipeline.STAGES)) as report:
        try:
            record = pipeline.reproduce(setup, out, resume, report.stage, report.optimiser)
        except KeyboardInterrupt as error:
            report.close()
            typer.echo(f"interrupted: continue with: ride reproduce --out {out} --resume",
                       err=True)
            raise typer.Exit(interrupt_code(error)) from None
        total = sum(row["seconds"] for row in record["rows"])
        report.say(f"wrote {out}/report.md and every stage's files"
                   + (f" in {total:.1f} s" if report.verbose else ""))
