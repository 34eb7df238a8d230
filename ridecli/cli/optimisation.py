"""``ride optimise`` and ``ride pareto``: the suspension optimised, by one objective or
several (registered on the app by :mod:`ridecli.cli.app`)."""

from __future__ import annotations

from pathlib import Path

import typer

from ridecli.cli import options
from ridecli.cli.invocation import _console, _json, _refuse_with_resume, _reporter
from ridecli.cli.running import claim, interrupt_code, reports_errors
from ridecli.studies import execution, settings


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
                                                   report.optimiser,
                                                   plots.prepare if out is not None else None)
        except KeyboardInterrupt as error:
            report.close()
            where = (f"the checkpoints in {out} keep every finished iteration; continue with: "
                     f"ride optimise --resume {out}") if out is not None and (
                     Path(out) / optimisation.MANIFEST).exists() else (
                     "nothing was saved (no --out)" if out is None else
                     f"nothing was saved in {out} (before the first checkpoint); run it again")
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
