"""``ride optimise`` as library functions: the problem from the configs, every algorithm at an
equal budget with checkpoints, the time-domain re-evaluation of the results, Table 3.

Output files (``write_outputs``): ``table3.csv``/``.json``, ``convergence.csv``/``.png``,
``constraints.csv`` and ``best-<algo>.yaml``, all written atomically; ``run.json`` (the resolved
settings) and ``checkpoints/<algo>.npz`` (evaluation journals) while a run is unfinished.
"""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np

from ridecli import config as configuration
from ridecli import io
from ridecli.errors import ConfigError
from ridecli.optimise import ALGORITHMS
from ridecli.optimise.base import Journal, minimize
from ridecli.optimise.executors import ProcessExecutor, SerialExecutor
from ridecli.problem import SuspensionProblem
from ridecli.responses import unit_of

#: How tables name the algorithms (the paper's abbreviations).
LABELS = {"cs": "CS", "direct": "DIRECT", "ga": "GA", "pso": "PSO", "de": "DE"}

#: Algorithm seeds: child ``[seed, index]``, so an algorithm's run does not depend on which
#: others run with it.
SEED_INDEX = {name: index for index, name in enumerate(ALGORITHMS)}

MANIFEST = "run.json"
CHECKPOINTS = "checkpoints"


def build_problem(setup, method=None, realisations=None):
    """The suspension problem of a setup (its optimise config), optionally with another
    method or number of realisations (the final time-domain re-evaluation)."""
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
    lower = [variable.lower for variable in optimise.variables.values()]
    upper = [variable.upper for variable in optimise.variables.values()]
    for name, value, low, high in zip(optimise.variables, builder.original, lower, upper,
                                      strict=True):
        if not low <= value <= high:
            raise ConfigError(f"{source('variables', name)}: [variables -> {name}] the original "
                              f"value {value:g} lies outside the bounds [{low:g}, {high:g}]")
    for values in (lower, upper):
        builder.config(values, source="optimise config: a corner of the bounds")
    fields = [("objective", "terms"), *(("objective", "terms", name) for name in objective.terms),
              *(("objective", "weights", name) for name in objective.weights)]
    labels = {(): source("objective"), **{path: source(*path) for path in fields}}
    return SuspensionProblem(builder, lower, upper, builder.original,
                             configuration.to_road(setup.road), settings,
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
    document = io.provenance("optimise", setup.documents, setup.run.seed)
    document["algorithms"] = list(algorithms)
    return document


def _checkpoint_stamp(record, name):
    return io.fingerprint({**record, "algorithm": name})


def optimise(setup, algorithms, directory=None, resume=False, progress=None):
    """Run the algorithms on the setup's problem, each with the same budget.

    Parameters
    ----------
    setup : Setup
        With an optimise config.
    algorithms : sequence of str
        Names in :data:`ridecli.optimise.ALGORITHMS`.
    directory : Path, optional
        Where ``run.json`` and the checkpoints go; without it nothing can be resumed.
    resume : bool
        Continue from the checkpoints in ``directory``.
    progress : callable, optional
        ``progress(name, nfev, budget, best, best_feasible)`` after every iteration.

    Returns
    -------
    dict
        The Table 3 document (see :func:`table3`).
    """
    record = manifest(setup, algorithms)
    folder = Path(directory) / CHECKPOINTS if directory is not None else None
    if folder is not None and not resume:
        if folder.exists() and any(folder.iterdir()):
            raise ConfigError(f"{directory}: holds checkpoints of an unfinished run; continue "
                              f"it with --resume {directory}, or choose another --out")
        io.atomic_write(Path(directory) / MANIFEST, io.json_text(record))
    problem = build_problem(setup)
    workers = setup.optimise.workers
    executor = ProcessExecutor(problem, workers) if workers > 1 else SerialExecutor()
    budget = setup.optimise.budget
    results = {}
    try:
        for name in algorithms:
            stamp = _checkpoint_stamp(record, name)
            path = folder / f"{name}.npz" if folder is not None else None
            replay = None
            if resume and path is not None and path.exists():
                replay = Journal.from_arrays(io.read_checkpoint(path, stamp))

            def iteration(evaluator, name=name, path=path, stamp=stamp):
                if path is not None:
                    io.write_checkpoint(path, evaluator.journal.arrays(), stamp)
                if progress is not None:
                    progress(name, evaluator.nfev, evaluator.budget, evaluator.best[1],
                             evaluator.best_feasible)

            seed = np.random.SeedSequence([setup.run.seed, SEED_INDEX[name]])
            results[name] = minimize(problem, make_algorithm(name, setup.optimise.algorithms),
                                     budget, seed, executor, replay, iteration)
    finally:
        executor.close()
    return table3(setup, problem, results)


def _term_columns(problem, prefix=""):
    """(term index, speed index, header, factor to the response unit) of each f column."""
    columns = []
    several = len(problem.speeds_kmh) > 1
    for i, (term, (key, factor)) in enumerate(problem.terms.items()):
        for s, speed in enumerate(problem.speeds_kmh):
            where = f" @{speed:g}km/h" if several else ""
            columns.append((i, s, f"{prefix}{term} {key}{where} [{unit_of(key)}]", 1 / factor))
    return columns


def _constraint_rows(design, method, constraints):
    return [{"design": design, "evaluation": method, "constraint": c.name,
             "equation": c.equation, **c.as_dict()} for c in constraints]


def table3(setup, problem, results):
    """The Table 3 document: original and each algorithm's best design, by the optimiser's
    method and re-evaluated in the time domain over ``final_realisations`` roads."""
    optimise = setup.optimise
    names = list(results)
    designs = np.vstack([problem.original] + [results[name].x for name in names])
    labels = ["Original"] + [LABELS[name] for name in names]
    found = problem.details(designs)
    final = build_problem(setup, method="time", realisations=optimise.final_realisations)
    checked = final.details(designs)
    units = problem.build.units(optimise.variables)
    objective_unit = "-" if optimise.objective.mode == "normalised" else "SI sum"
    per_realisation = final.objective(np.stack(  # the objective on each road, (n, R)
        [np.moveaxis(checked["evaluation"].samples[key], 2, 1) * factor
         for key, factor in final.terms.values()], axis=-1))
    rows, constraint_rows = [], []
    for d, label in enumerate(labels):
        row = {"design": label}
        for name, unit, value in zip(optimise.variables, units, designs[d], strict=True):
            row[f"{name} [{unit}]"] = float(value)
        row[f"objective [{objective_unit}]"] = float(found["objective"][d])
        for i, s, header, factor in _term_columns(problem):
            row[header] = float(found["terms"][d, s, i] * factor)
        row["feasible"] = all(c.satisfied for c in found["constraints"][d])
        result = results[names[d - 1]] if d else None
        row["nfev"] = result.nfev if result else None
        row["wall time [s]"] = result.wall_time if result else None
        row[f"time objective [{objective_unit}]"] = float(checked["objective"][d])
        row[f"time objective_se [{objective_unit}]"] = float(
            np.std(per_realisation[d], ddof=1) / np.sqrt(per_realisation.shape[1])
            if per_realisation.shape[1] > 1 else np.nan)
        for i, s, header, factor in _term_columns(final, prefix="time "):
            row[header] = float(checked["terms"][d, s, i] * factor)
        row["time feasible"] = all(c.satisfied for c in checked["constraints"][d])
        rows.append(row)
        constraint_rows += _constraint_rows(label, problem.settings.method,
                                            found["constraints"][d])
        constraint_rows += _constraint_rows(label, "time", checked["constraints"][d])
    convergence = [{"algorithm": LABELS[name], **entry}
                   for name in names for entry in results[name].history]
    document = io.provenance("optimise", setup.documents, setup.run.seed)
    document.update(
        algorithms=names,
        budget=optimise.budget,
        objective={"mode": optimise.objective.mode, "method": optimise.objective.method,
                   "speeds [km/h]": problem.speeds_kmh,
                   "weights": {term: float(w) for term, w in zip(problem.terms,
                                                                 problem.weights, strict=True)},
                   "final_realisations": optimise.final_realisations},
        variables=[{"name": name, "path": v.path, "unit": unit, "lower": v.lower,
                    "upper": v.upper, "original": float(original)}
                   for (name, v), unit, original in zip(optimise.variables.items(), units,
                                                        problem.original, strict=True)],
        rows=rows,
        results={name: {"x": results[name].x.tolist(), "fun": results[name].fun,
                        "violation": results[name].violation, "nfev": results[name].nfev,
                        "nit": results[name].nit, "success": results[name].success,
                        "message": results[name].message,
                        "wall_time [s]": results[name].wall_time} for name in names},
        convergence=convergence,
        constraints=constraint_rows,
        best_designs={name: problem.build.document_of(results[name].x) for name in names},
    )
    asked = max(optimise.final_realisations, optimise.objective.realisations
                if optimise.objective.method == "time" else 1)
    if setup.road.method == "file" and asked > 1:
        document["notes"] = ["road.method file: a measured road is one realisation; the "
                             "time-domain evaluations drove it once, not up to "
                             f"{asked} times, so they have no standard errors"]
    return document


CONVERGENCE_COLUMNS = [("algorithm", "algorithm"), ("iteration", "iteration"),
                       ("nfev", "nfev"), ("best", "best objective"),
                       ("best_feasible", "best feasible objective")]

CONSTRAINT_COLUMNS = [(key, key) for key in ("design", "evaluation", "constraint", "equation",
                                             "value", "lower", "upper", "unit", "margin",
                                             "satisfied", "standard_error", "verdict")]


def write_outputs(document, directory, convergence_png):
    """Write Table 3, convergence, constraints and the best designs atomically, then remove
    the run's checkpoints (only once everything they protect is on disk)."""
    directory = Path(directory)
    table = [(key, key) for key in document["rows"][0]]
    io.atomic_write(directory / "table3.csv", io.csv_text(document["rows"], table))
    shown = {key: value for key, value in document.items() if key != "best_designs"}
    io.atomic_write(directory / "table3.json", io.json_text(shown))
    io.atomic_write(directory / "convergence.csv",
                    io.csv_text(document["convergence"], CONVERGENCE_COLUMNS))
    io.atomic_write(directory / "convergence.png", convergence_png)
    io.atomic_write(directory / "constraints.csv",
                    io.csv_text(document["constraints"], CONSTRAINT_COLUMNS))
    for name, vehicle in document["best_designs"].items():
        result = document["results"][name]
        header = (f"Best design of {LABELS[name]} from ride optimise (ride "
                  f"{document['ride_version']}, seed {document['seed']}): objective "
                  f"{result['fun']:.6g} by {document['objective']['method']}, "
                  f"{'feasible' if result['success'] else 'INFEASIBLE'}.\n"
                  f"Use it with: ride simulate --vehicle best-{name}.yaml")
        io.atomic_write(directory / f"best-{name}.yaml", configuration.yaml_text(vehicle, header))
    shutil.rmtree(directory / CHECKPOINTS, ignore_errors=True)
    (directory / MANIFEST).unlink(missing_ok=True)


def read_manifest(directory):
    """The settings of an unfinished run in ``directory``: (documents, algorithms)."""
    record = io.read_record(directory, MANIFEST, "optimise", "; a finished run removes it")
    return record["config"], record.get("algorithms", [])
