"""The ``ride`` commands: parse the options, call one study function, render its result.

Heavy modules (numpy, scipy, numba, pydantic) are imported inside the commands so that
``ride --help`` answers at once. Results go to stdout; notes, progress and "wrote" lines to
stderr (:mod:`ridecli.cli.progress`).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from ridecli.cli import options
from ridecli.cli.running import claim, interrupt_code, reports_errors
from ridecli.studies import execution, settings

app = typer.Typer(
    name="ride",
    help=options.help_text(
        "Ride comfort simulation and suspension optimisation of a commercial vehicle "
        "(He et al., Shock and Vibration 2019). Configs are YAML; speeds are km/h, all other "
        "quantities SI. Results go to stdout, notes and progress to stderr. Exit codes: 0 "
        "success, 1 bad input or failed run, 2 bad usage, 130 Ctrl-C, 143 SIGTERM."),
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
    context_settings={"help_option_names": ["-h", "--help"]},
)

#: ``--quiet`` and ``--verbose`` of this invocation (options of ``ride`` itself, before the
#: command, so that every command has them alike).
_OUTPUT = {"quiet": False, "verbose": False}


def _version(value):
    """``--version``: print it and stop."""
    if value:
        from ridecli import __version__

        typer.echo(f"ride {__version__}")
        raise typer.Exit()


@app.callback()
def _ride(
    version: Annotated[bool, typer.Option(
        "--version", callback=_version, is_eager=True, help="Print ride's version and exit.",
        metavar="")] = False,
    quiet: options.QuietOption = False,
    verbose: options.VerboseOption = False,
):
    """Options of every command, given before it."""
    _OUTPUT.update(quiet=quiet, verbose=verbose and not quiet)


def _reporter(stages=0):
    """The stderr side of this command (notes, progress, timings)."""
    from ridecli.cli.progress import Reporter

    return Reporter(_OUTPUT["quiet"], _OUTPUT["verbose"], stages)


def _console():
    """The console of the results: stdout at its real width (``COLUMNS``, the terminal's, or
    80 when there is none)."""
    from rich.console import Console

    return Console()


def _refuse_with_resume(command, record, arguments):
    """With ``--resume`` every setting comes from the run's record: refuse any other given."""
    given = settings.given_settings(command, arguments)
    if given:
        raise typer.BadParameter(f"--resume takes every setting from {record}; drop "
                                 f"{', '.join(given)}")


def _json(document):
    from ridecli.output import storage

    sys.stdout.write(storage.json_text(document))


@app.command()
@reports_errors
def simulate(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ConfigOption = None,
    speeds: options.SpeedsOption = None,
    duration: options.DurationOption = None,
    transient: options.TransientOption = None,
    time_step: options.StepOption = None,
    seed: options.SeedOption = None,
    realisations: options.SimulateRealisationsOption = None,
    method: options.MethodOption = None,
    damping: options.DampingOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.SimulateOutOption = None,
    save_histories: options.SaveHistoriesOption = False,
):
    """Simulate the vehicle on a random road: seat comfort, working space, tyre load per speed."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import render

    if save_histories and out is None:
        raise typer.BadParameter("--save-histories writes DIR/histories.npz: give --out DIR")
    with _reporter() as report:
        setup = studies.load_setup(vehicle, road, config, set_ or (),
                                 options=settings.overrides("simulate", arguments))
        if out is not None:
            claim(out)
        with report.timed("simulate"):
            result = studies.simulate(setup, histories=save_histories)
        if out is not None:
            from ridecli.studies import writers  # only when writing: it loads the plots

            writers.write_simulate(result, out)
            report.say(f"wrote {out / 'simulate.csv'} and {out / 'simulate.json'}" + (
                f" and {out / 'histories.npz'}" if save_histories else ""))
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        console = _console()
        render.show(console, f"ride simulate: {setup.vehicle.name or 'vehicle'}, method "
                    f"{result.method}, damping {result.damping}, "
                    f"{result.realisations} realisation(s)",
                    render.simulate_columns(result), result.rows)
        if result.constraints:
            sampled = any(c.get("standard_error") is not None for c in result.constraints)
            console.print()
            render.show(console, "constraints (eqs. 24-26" + (
                "; value ± 1 SE over the roads, uncertain within 2 SE)" if sampled else ")"),
                render.constraint_columns(), result.constraints)
        if result.shocks:
            from ridecli.cli.events import shock_columns

            console.print()
            render.show(console, "shocks (ISO 2631-1 6.3: MTVV, the largest 1 s running "
                        "RMS, and VDV; * beyond MTVV/aw 1.5 or VDV/(aw T^1/4) 1.75, where aw "
                        "underestimates the shocks)",
                        shock_columns(result), result.shocks, index=2)


@app.command("compare-damping")
@reports_errors
def compare_damping(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ConfigOption = None,
    speeds: options.SweepSpeedsOption = None,
    duration: options.DurationOption = None,
    transient: options.TransientOption = None,
    time_step: options.StepOption = None,
    seed: options.SeedOption = None,
    realisations: options.CompareRealisationsOption = None,
    equivalent_at: options.CompareEquivalentAtOption = None,
    reference: options.CompareReferenceOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.CompareOutOption = None,
):
    """Nonlinear dampers against their linear equivalents per speed (the paper's Figure 7)."""
    arguments = dict(locals())
    from ridecli import config as configuration
    from ridecli import studies
    from ridecli.cli import render

    with _reporter() as report:
        stroke = (configuration.parse_stroke(equivalent_at) if equivalent_at is not None
                  else None)
        setup = studies.load_setup(vehicle, road, config, set_ or (),
                                 run_defaults=studies.SWEEP_DEFAULTS,
                                 options=settings.overrides("compare-damping", arguments))
        if out is not None:
            claim(out)
        with report.timed("compare-damping"):
            result = studies.compare_damping(setup, stroke, reference)
        if out is not None:
            from ridecli.studies import writers  # only when writing: it loads the plots

            writers.write_compare_damping(setup, result, out)
            report.say(f"wrote {out}/compare-damping.csv, .json and the plots")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        console = _console()
        stroke_used = result.stroke
        render.show(console, f"ride compare-damping: {setup.vehicle.name or 'vehicle'}, "
                    f"{result.realisations} realisation(s) shared by the time-domain "
                    f"models (±1 SE; ratios paired); eq. (8) at "
                    f"{stroke_used['amplitude'] * 1e3:g} mm, "
                    f"{stroke_used['frequency']:g} Hz",
                    render.comparison_columns(result), result.rows, index=2,
                    section=lambda row: row["speed_kmh"])
        if result.reference_deviation is not None:
            console.print("RMS deviation of aw_seat from the reference [m/s^2]: " + ", ".join(
                f"{d['model']} {d['rms_deviation']:.3g}" for d in result.reference_deviation),
                markup=False, highlight=False)


@app.command("optimise")
@reports_errors
def optimise_command(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.OptimiseConfigOption = None,
    run: options.OptimiseRunOption = None,
    algo: options.AlgoOption = None,
    speeds: options.OptimiseSpeedsOption = None,
    objective: options.ObjectiveOption = None,
    method: options.OptimiseMethodOption = None,
    realisations: options.OptimiseRealisationsOption = None,
    budget: options.BudgetOption = None,
    final_realisations: options.OptimiseFinalRealisationsOption = None,
    workers: options.WorkersOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    seed: options.SeedOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.OptimiseOutOption = None,
    resume: options.OptimiseResumeOption = None,
):
    """Optimise springs and dampers (eqs. 22-26) by PSO, CS, DIRECT, GA, DE at equal budgets."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.algorithms import ALGORITHMS, algorithm_names
    from ridecli.cli import render
    from ridecli.output import plots
    from ridecli.studies import optimisation

    if resume is not None:
        _refuse_with_resume("optimise", resume / "run.json", arguments)
        studies.check_record(resume, optimisation.MANIFEST, "optimise",
                           "; a finished run removes it", (("algorithms", list),))
        documents, names = optimisation.read_manifest(resume)
        if not names or any(name not in ALGORITHMS for name in names):
            from ridecli.errors import ConfigError

            raise ConfigError(f"{resume / optimisation.MANIFEST}: [algorithms] expected names "
                              f"among {', '.join(ALGORITHMS)}, got {names!r:.60}")
        setup = studies.load_resolved(documents, str(resume / optimisation.MANIFEST),
                                    ("vehicle", "road", "run", "optimise"))
        setup = execution.resumed(setup, settings.execution_overrides("optimise", arguments))
        out = resume
    else:
        try:
            names = algorithm_names(algo or "all")
        except ValueError as error:
            raise typer.BadParameter(str(error), param_hint="--algo") from None
        setup = studies.load_setup(vehicle, road, run, set_ or (), optimise=config,
                                 options=settings.overrides("optimise", arguments),
                                 sections=("vehicle", "road", "run", "optimise"),
                                 study="optimise")
    if out is not None:
        claim(out)
        studies.check_checkpoint_folder(out)
    with _reporter() as report:
        try:
            with report.timed("optimise"):
                run_result = optimisation.optimise(setup, names, out, resume is not None,
                                                   report.optimiser)
        except KeyboardInterrupt as error:
            report.close()
            where = (f"the checkpoints in {out} keep every finished iteration; continue with: "
                     f"ride optimise --resume {out}") if out is not None else (
                     "nothing was saved (no --out)")
            typer.echo(f"interrupted: {where}", err=True)
            raise typer.Exit(interrupt_code(error)) from None
        report.close()
        if out is not None:
            from ridecli.studies import optimisation_outputs

            optimisation_outputs.write_outputs(run_result, out, plots.convergence(run_result))
            best = ", ".join(f"best-{name}.yaml" for name in run_result.best_designs)
            extra = "".join(f"{name}, " for name, present in (
                ("active-bounds.csv", run_result.active_bounds),
                ("conditions.csv", run_result.conditions)) if present)
            report.say(f"wrote {out}/table3.csv, table3.json, convergence.csv, "
                       f"convergence.png, constraints.csv, {extra}{best}")
        if json_output:  # its notes and each algorithm's message are in it
            return _json(run_result.to_dict())
        for note in run_result.notes:
            report.note(note)
        for name, result in run_result.results.items():
            if not result.success:
                report.note(f"{name}: {result.message}")
            if result.failed_evaluations:
                report.note(f"{name}: {result.failed_evaluations} of {result.nfev} "
                            "candidates had no result and count as infeasible; the first: "
                            f"{result.first_failure}")
        render.show(_console(), render.table3_title(run_result),
                    render.table3_columns(run_result), render.table3_lines(run_result))


@app.command()
@reports_errors
def sweep(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ConfigOption = None,
    design: options.SweepDesignOption = None,
    speeds: options.SweepSpeedsOption = None,
    duration: options.DurationOption = None,
    transient: options.TransientOption = None,
    time_step: options.StepOption = None,
    seed: options.SeedOption = None,
    realisations: options.SweepRealisationsOption = None,
    method: options.MethodOption = None,
    damping: options.DampingOption = None,
    psd_speed: options.SweepPsdSpeedOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.SweepOutOption = None,
):
    """The original (and compared designs) at every speed: the paper's Table 4 and Figure 10."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import render

    with _reporter() as report:
        setup = studies.load_setup(vehicle, road, config, set_ or (),
                                 run_defaults=studies.SWEEP_DEFAULTS,
                                 options=settings.overrides("sweep", arguments))
        if out is not None:
            claim(out)
        with report.timed("sweep"):
            result = studies.sweep(setup, design or None, psd_speed)
        if out is not None:
            from ridecli.studies import writers  # only when writing: it loads the plots

            writers.write_sweep(result, out)
            report.say(f"wrote {out}/table4.csv, table4.json and f-vs-speed.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render.show(_console(), render.table4_title(result), render.table4_columns(result),
                    render.table4_rows(result), index=2,
                    section=lambda row: row["quantity"])


@app.command()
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


@app.command()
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


@app.command("pareto")
@reports_errors
def pareto_command(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ParetoConfigOption = None,
    run: options.OptimiseRunOption = None,
    objectives: options.ParetoObjectivesOption = None,
    speeds: options.ParetoSpeedsOption = None,
    method: options.ParetoMethodOption = None,
    damping: options.ParetoDampingOption = None,
    realisations: options.ParetoRealisationsOption = None,
    budget: options.ParetoBudgetOption = None,
    population: options.ParetoPopulationOption = None,
    algorithm: options.ParetoAlgorithmOption = None,
    workers: options.WorkersOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    seed: options.SeedOption = None,
    compare: options.ParetoCompareOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.ParetoOutOption = None,
    resume: options.ParetoResumeOption = None,
):
    """Multi-objective fronts (NSGA-II, NSGA-III for 3+ objectives): what comfort costs in
    working space and tyre load."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import render
    from ridecli.studies import pareto as study

    sections = ("vehicle", "road", "run", "pareto")
    if resume is not None:
        _refuse_with_resume("pareto", resume / study.MANIFEST, arguments)
        record = studies.check_record(resume, study.MANIFEST, "pareto",
                                      "; a finished run removes it")
        setup = studies.load_resolved(record["config"], str(resume / study.MANIFEST), sections)
        setup = execution.resumed(setup, settings.execution_overrides("pareto", arguments))
        out = resume
    else:
        setup = studies.load_setup(vehicle, road, run, set_ or (), pareto=config,
                                   options=settings.overrides("pareto", arguments),
                                   sections=sections, study="pareto")
    if out is not None:
        claim(out)
    with _reporter() as report:
        shown = [0]

        def progress(name, nfev, budget, front, _):  # a line per tenth of the budget
            if nfev * 10 // budget > shown[0]:
                shown[0] = nfev * 10 // budget
                report.say(f"pareto: {100 * nfev // budget}% ({nfev}/{budget} evaluations), "
                           f"{front} nondominated feasible designs")

        try:
            with report.timed("pareto"):
                result = study.pareto(setup, out, resume is not None, progress, compare or ())
        except KeyboardInterrupt as error:
            report.close()
            where = (f"the checkpoint in {out} keeps every finished generation; continue "
                     f"with: ride pareto --resume {out}") if out is not None else (
                     "nothing was saved (no --out)")
            typer.echo(f"interrupted: {where}", err=True)
            raise typer.Exit(interrupt_code(error)) from None
        report.close()
        if out is not None:
            study.write_outputs(result, out)
            designs = ", ".join(f"design-{name}.yaml" for name in result.designs)
            conditions = ", conditions.csv" if result.conditions else ""
            report.say(f"wrote {out}/pareto.csv, pareto.json, evaluations.csv, pareto.png, "
                       f"convergence.csv, convergence.png{conditions}"
                       f"{', ' + designs if designs else ''}")
        if json_output:
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        chosen = [{"design": "original", **result.original}] + [
            {"design": name, **result.evaluations[i]} for name, i in result.chosen.items()] + [
            {**row, "design": Path(row["design"]).name} for row in result.compared]
        columns = [render.Column("design", lambda row: row["design"], text=True)] + [
            render.Column(f"{key}\n[{unit}]", lambda row, key=key: render.value_text(
                row.get(key)))
            for key, unit in result.units.items() if key != "evaluation"]
        render.show(_console(), f"ride pareto: {result.algorithm.upper()}, {result.nfev} "
                    f"evaluations, {len(result.rows)} nondominated feasible designs; the "
                    "original, the knee, each objective's extreme and the compared designs",
                    columns, chosen)


@app.command()
@reports_errors
def frf(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    design: options.FrfDesignOption = None,
    speed: options.FrfSpeedOption = None,
    damping: options.FrfDampingOption = None,
    frequencies: options.FrfFrequenciesOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.FrfOutOption = None,
):
    """Transfer functions and response PSDs from the road to seat, working space and tyre
    load, designs overlaid: which frequencies a design improves."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import frequency_response as shown
    from ridecli.cli import render
    from ridecli.studies import frequency_response as study

    with _reporter() as report:
        grid = study.parse_frequencies(frequencies) if frequencies is not None else None
        setup = studies.load_setup(vehicle, road, None, set_ or (),
                                   run_defaults=study.FRF_DEFAULTS,
                                   options=settings.overrides("frf", arguments), study="frf")
        if out is not None:
            claim(out)
        with report.timed("frf"):
            result = study.frequency_response(setup, design or (), grid)
        if out is not None:
            study.write_outputs(result, out)
            report.say(f"wrote {out}/frf.csv, frf.json and frf.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render.show(_console(), shown.title(result, setup.vehicle.name),
                    shown.summary_columns(), result.summary, index=2,
                    section=lambda row: row["design"])


@app.command()
@reports_errors
def modes(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    damping: options.ModesDampingOption = None,
    speed: options.ModesSpeedOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.ModesOutOption = None,
):
    """Natural modes: undamped and damped frequencies, damping ratios, shapes, energy shares."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import modes as render_modes
    from ridecli.studies import modes as study

    with _reporter() as report:
        setup = studies.load_setup(vehicle, road, None, set_ or (),
                                   run_defaults=study.RUN_DEFAULTS,
                                   options=settings.overrides("modes", arguments),
                                   study="modes")
        if out is not None:
            claim(out)
        with report.timed("modes"):
            result = study.modes(setup)
        if out is not None:
            study.write_outputs(result, out)
            report.say(f"wrote {out}/modes.csv, damped-modes.csv, mode-shapes.csv, modes.json "
                       "and modes.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render_modes.show(_console(), result, setup.vehicle.name or "vehicle")


@app.command()
@reports_errors
def warmup():
    """Compile the simulation kernel now (once per install; later runs load it from the cache)."""
    from ridecli.solvers import time as time_solver

    with _reporter() as report:
        seconds = time_solver.warmup()
        report.say(f"simulation kernel ready in {seconds:.1f} s")


@app.command()
@reports_errors
def road(
    road_file: options.RoadOption = None,
    set_: options.SetOption = None,
    road_class: options.RoadClassOption = None,
    length: options.RoadLengthOption = None,
    dx: options.RoadDxOption = None,
    method: options.RoadMethodOption = None,
    seed: options.SeedOption = None,
    out: options.RoadOutOption = None,
):
    """Export the road profile the simulator drives over (CSV distance, elevation)."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.output import directories, storage

    with _reporter() as report:
        setup = studies.load_setup(None, road_file, None, set_ or (),
                                 options=settings.overrides("road", arguments), study="road")
        if out is not None:
            claim(out)
        distance, elevation = studies.road_profile(setup)
        rows = [{"d": float(d), "e": float(e)} for d, e in zip(distance, elevation, strict=True)]
        text = storage.csv_text(rows, [("d", "distance [m]"), ("e", "elevation [m]")])
        if out is None:
            sys.stdout.write(text)
            return
        directories.commit(out, "road", {"road.csv": text})
        report.say(f"wrote {out / 'road.csv'} ({distance.size} points, "
                   f"dx = {setup.road.dx} m)")


@app.command()
@reports_errors
def init(
    directory: Annotated[str, typer.Argument(
        help="Directory for the templates (created if missing).", show_default=False,
        metavar="DIR")],
    force: options.ForceOption = False,
):
    """Write the shipped configs (vehicles, roads, run settings, optimise) as templates to edit."""
    from ridecli.cli import templates

    with _reporter() as report:
        for path, use in templates.write(directory, force):
            report.say(f"wrote {path}  ({use})")


from ridecli.cli.damper import damper_app  # noqa: E402  (it uses this module's helpers)

app.add_typer(damper_app, name="damper")


#: The options of ``ride`` itself, also accepted after the command (``ride simulate -q``).
_GLOBAL_FLAGS = ("-q", "--quiet", "-v", "--verbose")

#: Narrowest table width: below it a number cell could not be printed whole.
MIN_COLUMNS = 20


def _arguments(argv):
    """The command line with the global flags moved before the command (what they are, in any
    place; an argument after ``--`` is left alone)."""
    end = argv.index("--") if "--" in argv else len(argv)
    flags = [a for a in argv[:end] if a in _GLOBAL_FLAGS]
    return flags + [a for a in argv[:end] if a not in _GLOBAL_FLAGS] + argv[end:]


def _columns():
    """A ``COLUMNS`` that is not a width of at least :data:`MIN_COLUMNS` (``0``, ``abc``) is
    dropped (the terminal's width, or 80, is used); a narrower one is widened to it, so that
    tables and help never come out empty or with a number cut."""
    import os

    text = os.environ.get("COLUMNS")
    if text is None:
        return
    try:
        width = int(text)
    except ValueError:
        width = 0
    if width <= 0:
        del os.environ["COLUMNS"]
    elif width < MIN_COLUMNS:
        os.environ["COLUMNS"] = str(MIN_COLUMNS)


def main():
    """Console-script entry point."""
    _columns()
    app(args=_arguments(sys.argv[1:]))
