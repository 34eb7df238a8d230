"""``ride optimise`` as library functions: the problem from the configs, every algorithm at an
equal budget with checkpoints, the time-domain re-evaluation of the results, Table 3.

While a run is unfinished its directory holds ``run.json`` (the resolved settings) and
``checkpoints/<algo>.npz`` (evaluation journals); its output files are
:mod:`ridecli.studies.optimisation_outputs`'s.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ridecli import config as configuration
from ridecli.algorithms import ALGORITHMS, concurrent
from ridecli.algorithms.base import Journal
from ridecli.errors import ConfigError, SimulationError
from ridecli.output import storage
from ridecli.responses import unit_of
from ridecli.studies import active_bounds as bounds
from ridecli.studies import conditions, execution
from ridecli.studies.designs import best_design
from ridecli.studies.events import stationary_road
from ridecli.studies.optimisation_checks import TimeChecks
from ridecli.studies.optimisation_results import OptimisationResult, OptimiseResult
from ridecli.studies.problem import SuspensionProblem, distinct_details
from ridecli.studies.results import snake

MANIFEST = "run.json"
CHECKPOINTS = "checkpoints"


def build_problem(setup, method=None, realisations=None):
    """The suspension problem of a setup (its optimise config), optionally with another
    method or number of realisations (the final time-domain re-evaluation); with
    ``conditions`` in the optimise config the :class:`~ridecli.studies.conditions.RobustProblem`
    over them."""
    if setup.optimise.conditions is not None:
        return conditions.robust_problem(
            setup, lambda single: build_problem(single, method, realisations))
    optimise = setup.optimise

    def source(*path):  # the optimise file, or the override that set the field
        return setup.source_of("optimise", *path)

    builder = configuration.VehicleBuilder(setup.documents["vehicle"], optimise.variables,
                                           source("variables"))
    objective = optimise.objective
    settings = replace(configuration.to_run(setup.run),
                       speeds=np.asarray(objective.speeds, dtype=float) / 3.6,
                       method=method or objective.method,
                       realisations=realisations or objective.realisations,
                       damping="nonlinear")
    if setup.road.method == "file":  # a measured road repeated is still one realisation
        settings = replace(settings, realisations=1)
    lower, upper = builder.bounds(optimise.variables, source, "optimise")
    fields = [("objective", "terms"), *(("objective", "terms", name) for name in objective.terms),
              *(("objective", "weights", name) for name in objective.weights)]
    labels = {(): source("objective"), **{path: source(*path) for path in fields}}
    return SuspensionProblem(builder, lower, upper, builder.original,
                             stationary_road(setup), settings,
                             setup.vehicle.constraints, objective.mode, objective.weights,
                             dx=setup.road.dx, terms=objective.terms, source=labels)


def make_algorithm(name, parameters):
    """An algorithm object with the config's parameters."""
    values = getattr(parameters, name).model_dump()
    if name == "de":
        values["mutation"] = tuple(values["mutation"])
    return ALGORITHMS[name](**values)


def manifest(setup, algorithms):
    """What ``run.json`` records: enough to resume the run exactly."""
    document = storage.provenance("optimise", setup.documents, setup.run.seed)
    document["algorithms"] = list(algorithms)
    return document


def _checkpoint_stamp(record, name):
    return storage.fingerprint({**execution.settled(record), "algorithm": name})


@dataclass
class Checkpoint:
    """An algorithm's iteration callback (picklable: it runs in the process running the
    algorithm): ``run.json`` before its first checkpoint (``manifest``: None when resuming),
    then its checkpoint (``path``: None without a directory)."""

    path: Path | None
    stamp: str
    manifest: Path | None
    record: dict

    def __call__(self, evaluator):
        """Write the checkpoint of ``evaluator``'s journal."""
        if self.manifest is not None:  # with the first checkpoint: a run refused before has none
            storage.atomic_write(self.manifest, storage.json_text(self.record))
            self.manifest = None
        if self.path is not None:
            storage.write_checkpoint(self.path, evaluator.journal.arrays(), self.stamp)


#: CPU of one design's evaluation in a batch (one core): by statlin per objective speed, and
#: by the time method per second of driving, speed and road [s]. Measured with
#: ``problem.evaluate`` of the paper's problem on batches of 40 random designs (PSO's and GA's
#: population), medians of 5: statlin 0.55 ms at one speed, 1.22 ms at three; time 12.0 ms
#: per 60 s road, 1.77 ms per 8 s. The host's speed scales this and :data:`LANE_START` alike.
EVALUATION_SECONDS = {"statlin": 0.5e-3, "time": 0.2e-3}

#: CPU of a spawned lane's start [s]: its interpreter, imports and problem, and for the time
#: method the kernel's load. Measured as the CPU of ``concurrent.run`` of pso and ga at a
#: budget of 30 in two lanes against one (new interpreters, 3 and 2 pairs): statlin
#: 0.85-0.95 s, time 1.5-1.7 s, the lane's few evaluations included.
LANE_START = {"statlin": 0.9, "time": 1.6}


def evaluation_seconds(problem):
    """Estimated CPU of one design's evaluation in a batch, every condition's [s]."""
    problems = getattr(problem, "problems", [problem])  # a robust problem's conditions
    total = 0.0
    for single in problems:
        settings = single.settings
        per_speed = EVALUATION_SECONDS[settings.method]
        if settings.method == "time":
            per_speed *= settings.duration * settings.realisations
        total += per_speed * len(settings.speeds)
    return total


def lanes(setup, algorithms, jobs=None, problem=None):
    """Processes running ``algorithms`` side by side (:mod:`ridecli.algorithms.concurrent`).

    One, the algorithms in turn, if an executor, a scheduler or ``workers`` > 1 was chosen
    (each batch spread over the executor's workers; ``executor: serial`` keeps the whole run
    in this process). Otherwise ``optimise.lanes``: a number, at most one per algorithm; or
    ``auto``, one per core up to one per algorithm, fewer where the runs a spawned lane would
    take (``jobs`` on ``problem``, by :func:`concurrent.paying_lanes`) are estimated at less
    CPU than its start costs (:data:`LANE_START`): a small budget stays in this process.
    Without ``jobs`` (``ride reproduce``'s stages, the paper's studies) ``auto`` is a lane
    per core.
    """
    run, chosen = setup.run, setup.optimise.lanes
    if run.executor is not None or run.scheduler is not None or setup.optimise.workers > 1:
        return 1
    if chosen != "auto":
        return max(1, min(chosen, len(algorithms)))
    most = max(1, min(os.cpu_count() or 1, len(algorithms)))
    if jobs is None:
        return most
    return concurrent.paying_lanes(jobs, most, evaluation_seconds(problem),
                                   LANE_START[problem.settings.method])


def optimise(setup, algorithms, directory=None, resume=False, progress=None, prepare=None):
    """Run the algorithms on the setup's problem, each with the same budget.

    Parameters
    ----------
    setup : Setup
        With an optimise config.
    algorithms : sequence of str
        Names in :data:`ridecli.algorithms.ALGORITHMS`.
    directory : Path, optional
        Where ``run.json`` and the checkpoints go; without it nothing can be resumed.
    resume : bool
        Continue from the checkpoints in ``directory``.
    progress : callable, optional
        ``progress(name, nfev, budget, best, best_feasible)`` after every iteration.
    prepare : callable, optional
        Called once, with spawned lanes, when this process first waits for them, before it
        checks the designs found so far (``ride optimise`` imports matplotlib for its
        convergence plot); without them not at all.

    Returns
    -------
    OptimiseResult
        Table 3 and every algorithm's result (see :func:`table3`).
    """
    record = manifest(setup, algorithms)
    folder = Path(directory) / CHECKPOINTS if directory is not None else None
    if folder is not None and not resume:
        if folder.exists() and any(folder.iterdir()):
            raise ConfigError(f"{directory}: holds checkpoints of an unfinished run; continue "
                              f"it with --resume {directory}, or choose another --out")
    manifest_path = Path(directory) / MANIFEST if folder is not None and not resume else None
    problem = build_problem(setup)
    budget = setup.optimise.budget
    jobs = []
    for name in algorithms:
        stamp = _checkpoint_stamp(record, name)
        path = folder / f"{name}.npz" if folder is not None else None
        replay = None
        if resume and path is not None and path.exists():
            replay = Journal.from_arrays(storage.read_checkpoint(path, stamp))
        jobs.append(concurrent.Job(
            name, make_algorithm(name, setup.optimise.algorithms), budget,
            np.random.SeedSequence([setup.run.seed, ALGORITHMS[name].seed_index]), replay,
            Checkpoint(path, stamp, manifest_path, record), None if path is None else str(path)))
    count = lanes(setup, algorithms, jobs, problem)
    # the time-domain problem before the optimisers of this process (a term it cannot form
    # is refused now); with spawned lanes while they start and run
    checked = [] if count > 1 else [final_problem(setup)]
    refused = []  # with spawned lanes: the time-domain problem raised

    def before():
        try:
            checked.append(final_problem(setup))
        except Exception:
            refused.append(True)
            raise

    # with spawned lanes, the best designs found so far are checked while this process waits
    checks = TimeChecks(lambda: checked[0], prepare) if count > 1 else None
    executor = execution.executor(setup, problem, setup.optimise.workers, "optimise")
    try:
        results = concurrent.run(problem, jobs, count, executor, progress, verify_replay=True,
                                 before=None if checked else before, meanwhile=checks)
    except BaseException:
        executor.close(abort=True)  # Ctrl-C, SIGTERM or an error: no worker outlives it
        # a new run refused: the spawned lanes' checkpoints would only ask for a --resume
        # that the same refusal stops
        if refused and manifest_path is not None:
            remove_checkpoints(directory)
        raise
    executor.close()
    return table3(setup, problem, results, checked[0], checks)


def remove_checkpoints(directory):
    """Remove a run's checkpoints and ``run.json`` from ``directory``."""
    shutil.rmtree(Path(directory) / CHECKPOINTS, ignore_errors=True)
    (Path(directory) / MANIFEST).unlink(missing_ok=True)


def final_problem(setup):
    """The problem of the time-domain re-evaluation over ``final_realisations`` roads, or the
    :class:`SimulationError` that stops it (the original cannot be simulated: Table 3 then
    notes it); a :class:`ConfigError` (an objective term it cannot form) is raised."""
    try:
        return build_problem(setup, method="time",
                             realisations=setup.optimise.final_realisations)
    except SimulationError as error:
        return error


def _term_columns(problem, prefix=""):
    """(term index, speed index, key, factor to the response unit) of each f column: key the
    term's name, with the speed (``f1_40kmh``) when the objective has several."""
    columns = []
    several = len(problem.speeds_kmh) > 1
    for i, (term, (_, factor)) in enumerate(problem.terms.items()):
        for s, speed in enumerate(problem.speeds_kmh):
            where = "_" + snake(f"{speed:g}kmh") if several else ""
            columns.append((i, s, f"{prefix}{term}{where}", 1 / factor))
    return columns


def _term_units(problem):
    """Unit and description of each term column (by the optimiser's method and by time)."""
    units, descriptions = {}, {}
    keys = list(problem.terms)
    for i, s, key, _ in _term_columns(problem):
        response = problem.terms[keys[i]][0]
        at = f" at {problem.speeds_kmh[s]:g} km/h"
        units[key] = units[f"time_{key}"] = unit_of(response)
        descriptions[key] = f"{keys[i]}: {response}{at}"
        descriptions[f"time_{key}"] = f"{keys[i]}: {response}{at}, time-domain check"
    return units, descriptions


def _term_records(problem, units):
    """The ``terms`` section: a record per term of eq. (22) and objective speed."""
    names = list(problem.terms)
    return [{"term": names[i], "response": problem.terms[names[i]][0],
             "speed_kmh": problem.speeds_kmh[s], "column": column, "unit": units[column],
             "weight": float(problem.weights[i])}
            for i, s, column, _ in _term_columns(problem)]


def _constraint_rows(design, method, constraints):
    return [{"design": design, "evaluation": method, "constraint": c.name,
             **c.as_dict()} for c in constraints]


def _failures(problem, failed):
    """How many candidates had no result and why the first had none (evaluated again here:
    with worker processes the reason stayed in the worker)."""
    if not len(failed):
        return 0, None
    design = failed[0]
    problem.evaluate(design[None])
    return len(failed), problem.failures.get(tuple(float(x) for x in design), "unknown")


def _active_bounds(problem, results, names):
    """Which bounds each algorithm's best design presses against, and how much each term and
    eq. (22) would gain per 1 % more range there (``active-bounds.csv``)."""
    columns = bounds.response_columns(problem)
    return [{"design": ALGORITHMS[name].label, **record} for name, result in results.items()
            for record in bounds.active_bounds(problem, np.asarray(result.x, float), names,
                                               columns)]


def table3(setup, problem, results, final, checks=None):
    """The result of an optimisation run
    (:class:`ridecli.studies.optimisation_results.OptimiseResult`): Table 3, the original and
    each algorithm's best design by the optimiser's method and re-evaluated
    in the time domain over ``final_realisations`` roads by ``final`` (:func:`final_problem`),
    the designs ``checks`` (a :class:`~ridecli.studies.optimisation_checks.TimeChecks`) checked
    already taken from it."""
    optimise = setup.optimise
    names = list(results)
    designs = np.vstack([problem.original] + [results[name].x for name in names])
    labels = ["Original"] + [ALGORITHMS[name].label for name in names]
    found = problem.details(designs)
    try:  # the original's check normalises every other: without it, none has a result
        if isinstance(final, SimulationError):
            raise final
        # a design RK4 cannot run: a note; each distinct design simulated once
        checked = (distinct_details if checks is None else checks.details)(final, designs)
        reasons = checked["reasons"]
        per_realisation = checked["per_realisation"]  # on each road, (n, R)
    except SimulationError as error:
        checked, reasons = None, [str(error)] * len(designs)
    units = problem.build.units(optimise.variables)
    objective_unit = "-" if optimise.objective.mode == "normalised" else "SI sum"
    term_units, term_descriptions = _term_units(problem)
    table_units = {"design": None, **dict(zip(optimise.variables, units, strict=True)),
                   "objective": objective_unit, **{k: term_units[k] for _, _, k, _ in
                                                   _term_columns(problem)},
                   "feasible": None, "nfev": None, "wall_time": "s",
                   "time_objective": objective_unit, "time_objective_se": objective_unit,
                   **{k: term_units[k] for _, _, k, _ in _term_columns(problem, "time_")},
                   "time_feasible": None}
    rows, constraint_rows, failures = [], [], []
    for d, label in enumerate(labels):
        row = {"design": label}
        for name, value in zip(optimise.variables, designs[d], strict=True):
            row[name] = float(value)
        row["objective"] = float(found["objective"][d])
        for i, s, key, factor in _term_columns(problem):
            row[key] = float(found["terms"][d, s, i] * factor)
        row["feasible"] = all(c.satisfied for c in found["constraints"][d])
        result = results[names[d - 1]] if d else None
        row["nfev"] = result.nfev if result else None
        row["wall_time"] = result.wall_time if result else None
        failure = reasons[d]
        row["time_objective"] = None if failure else float(checked["objective"][d])
        row["time_objective_se"] = float(
            np.nan if failure or per_realisation.shape[1] < 2 else
            np.std(per_realisation[d], ddof=1) / np.sqrt(per_realisation.shape[1]))
        for i, s, key, factor in _term_columns(problem, prefix="time_"):
            row[key] = None if failure else float(checked["terms"][d, s, i] * factor)
        row["time_feasible"] = not failure and all(c.satisfied for c in checked["constraints"][d])
        rows.append(row)
        constraint_rows += _constraint_rows(label, problem.settings.method,
                                            found["constraints"][d])
        if failure:
            failures.append(f"the time-domain check of {label} has no result: {failure}")
        else:
            constraint_rows += _constraint_rows(label, "time", checked["constraints"][d])
    outcomes = {}
    for name in names:
        result = results[name]
        count, reason = _failures(problem, result.failed)
        outcomes[name] = OptimisationResult(
            algorithm=name, label=ALGORITHMS[name].label, variables=list(optimise.variables),
            x=result.x, fun=result.fun, violation=result.violation, nfev=result.nfev,
            nit=result.nit, success=result.success, message=result.message,
            wall_time=result.wall_time, history=result.history, failed_evaluations=count,
            first_failure=reason)
    asked = max(optimise.final_realisations, optimise.objective.realisations
                if optimise.objective.method == "time" else 1)
    notes = list(failures)
    if setup.road.method == "file" and asked > 1:
        notes.append("road.method file: a measured road is one realisation; the time-domain "
                     f"evaluations drove it once, not up to {asked} times, so they have no "
                     "standard errors")
    summary = {"mode": optimise.objective.mode, "method": optimise.objective.method,
               "speeds_kmh": problem.speeds_kmh, "unit": objective_unit,
               "final_realisations": optimise.final_realisations}
    condition_rows = condition_units = None
    if isinstance(problem, conditions.RobustProblem):
        summary.update(aggregate=problem.how, k=problem.k, conditions=len(problem.conditions))
        condition_rows, condition_units = conditions.condition_records(problem, labels, found)
        notes.append(f"objective: the {problem.how} of eq. (22) over {len(problem.conditions)} "
                     "conditions, feasible only at every one; each term at each condition is "
                     "in the conditions section (conditions.csv with --out)")
    return OptimiseResult(
        config=setup.documents, seed=setup.run.seed, units=table_units, rows=rows, notes=notes,
        budget=optimise.budget, objective=summary,
        conditions=condition_rows, condition_units=condition_units,
        active_bounds=_active_bounds(problem, results, list(optimise.variables)),
        terms=_term_records(problem, term_units),
        variables=[{"name": name, "path": v.path, "unit": unit, "lower": v.lower,
                    "upper": v.upper, "original": float(original)}
                   for (name, v), unit, original in zip(optimise.variables.items(), units,
                                                        problem.original, strict=True)],
        results=outcomes,
        descriptions={"objective": "eq. (22) by the optimiser's method",
                      "time_objective": "eq. (22) in the time domain over final_realisations "
                                        "roads", **term_descriptions},
        convergence=[{"algorithm": ALGORITHMS[name].label, **entry}
                     for name in names for entry in results[name].history],
        constraints=constraint_rows,
        best_designs={name: best_design(problem.build, results[name].x,
                                        f"best of {ALGORITHMS[name].label}, ride optimise seed "
                                        f"{setup.run.seed}") for name in names},
    )


def read_manifest(directory):
    """The settings of an unfinished run in ``directory``: (documents, algorithms)."""
    record = storage.read_record(directory, MANIFEST, "optimise", "; a finished run removes it")
    return record["config"], record.get("algorithms", [])
