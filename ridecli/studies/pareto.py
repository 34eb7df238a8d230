"""``ride pareto`` as library functions: the multi-objective problem from the configs (design
variables, objectives that are response keys or sums of them, the constraints kept), the
NSGA-II/III run with its checkpoint, and the front with its knee and extremes.

Output files (:func:`write_outputs`): ``pareto.csv``/``.json``, ``evaluations.csv``,
``convergence.csv``/``.png``, ``pareto.png`` and ``design-<k>.yaml`` (the knee and the
extreme of each objective), written as one unit; ``pareto-run.json`` (the resolved settings)
and ``pareto-checkpoint.npz`` (the evaluation journal) while a run is unfinished.
"""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import numpy as np

from ridecli import config as configuration
from ridecli.algorithms import pareto as moo
from ridecli.constraints import base_name
from ridecli.errors import ConfigError, SimulationError
from ridecli.output import storage
from ridecli.responses import unit_of
from ridecli.studies import execution
from ridecli.studies.designs import best_design
from ridecli.studies.events import stationary_road
from ridecli.studies.pareto_results import ParetoResult, objective_column
from ridecli.studies.problem import SuspensionProblem

MANIFEST = "pareto-run.json"
CHECKPOINT = "pareto-checkpoint.npz"
#: Reference point of the hypervolume in objectives scaled to [0, 1] over the final front.
REFERENCE = 1.1


class ParetoProblem:
    """Design vectors -> objectives (n, M) in their response units and the kept constraints
    (n, m) normalised, ``<= 0`` feasible (picklable, for worker processes).

    Parameters
    ----------
    suspension : SuspensionProblem
        With a term per response key the objectives use (mode ``raw``).
    objectives : list of str
        Response keys (``aw_seat``, the mean over the speeds; ``aw_seat@80`` at one) or sums of
        them (``sws_front+sws_rear``).
    kept : list of int
        Indices of the constraints kept among the suspension problem's.
    """

    def __init__(self, suspension, objectives, kept):
        self.suspension = suspension
        self.objectives = list(objectives)
        self.kept = list(kept)
        self.lower, self.upper = suspension.lower, suspension.upper
        keys, speeds = list(suspension.terms), list(suspension.speeds_kmh)
        # F[n, m] = sum over speeds s and terms t of terms[n, s, t] sums[s, t, m]: each term
        # back to its response's unit, averaged over the speeds or taken at one
        self.sums = np.zeros((len(speeds), len(keys), len(objectives)))
        for j, objective in enumerate(objectives):
            for key, speed in configuration.pareto_parts(objective):
                back = 1 / suspension.terms[key][1]
                if speed is None:
                    self.sums[:, keys.index(key), j] += back / len(speeds)
                else:
                    self.sums[speeds.index(speed), keys.index(key), j] += back

    @property
    def constraint_names(self):
        """Names of the kept constraints."""
        return [self.suspension.reference_constraints[i].name for i in self.kept]

    @property
    def build(self):
        """Design values -> the vehicle (the suspension problem's builder)."""
        return self.suspension.build

    @property
    def original(self):
        """The original design's values."""
        return self.suspension.original

    def whole(self, model, document, label):
        """Objectives (1, M) and kept constraints (1, m) of a whole vehicle (its validated
        ``model``; ``document`` and ``label`` are for a condition set's overrides)."""
        vehicle = configuration.to_vehicle(model)
        suspension = copy.copy(self.suspension)
        suspension.build = lambda _design, vehicle=vehicle: vehicle
        suspension.patcher = None  # it would patch the design into the original's vehicle
        other = copy.copy(self)
        other.suspension = suspension
        return other.evaluate(suspension.original[None])

    def evaluate(self, designs):
        """Objectives (n, M) and kept constraint values (n, m) of a batch; a design without a
        result has ``+inf`` in both (with statlin a failed batch is evaluated again one design
        at a time, to find the designs without a result)."""
        designs = np.atleast_2d(designs)
        try:
            found = self.suspension.details(designs, failures="report")
        except SimulationError:
            if self.suspension.settings.method == "time" or len(designs) == 1:
                if len(designs) > 1:
                    raise
                return (np.full((1, len(self.objectives)), np.inf),
                        np.full((1, len(self.kept)), np.inf))
            parts = [self.evaluate(design[None]) for design in designs]
            return (np.concatenate([F for F, _ in parts]),
                    np.concatenate([G for _, G in parts]))
        F = np.einsum("nst,stm->nm", found["terms"], self.sums)
        G = np.full((len(designs), len(self.kept)), np.inf)
        for d, (row, reason) in enumerate(zip(found["constraints"], found["reasons"],
                                              strict=True)):
            if reason is not None:
                F[d] = np.inf
            else:
                G[d] = [row[i].normalised for i in self.kept]
        return F, G


def load_config(setup):
    """The validated pareto config of a setup (loaded with the ``pareto`` section)."""
    return configuration.validate("pareto", setup.documents["pareto"],
                                  setup.sources.get("pareto", "pareto config"))


def build_problem(setup, config):
    """The :class:`ParetoProblem` of a setup and its pareto config; ConfigError naming the
    field when a variable, objective or constraint does not fit the vehicle."""
    def source(*path):
        return setup.source_of("pareto", *path)

    builder = configuration.VehicleBuilder(setup.documents["vehicle"], config.variables,
                                           source("variables"))
    lower, upper = map(np.array, builder.bounds(config.variables, source, "pareto"))
    for i, objective in enumerate(config.objectives):
        units = set()
        for key in configuration.pareto_keys(objective):
            try:
                units.add(unit_of(key))
            except KeyError:
                units.add(None)  # not a response: refused against the vehicle's below
        if len(units) > 1:
            raise ConfigError(f"{source('objectives')}: [objectives -> {i}] expected a sum of "
                              f"responses of one unit, got {objective} ("
                              f"{', '.join(sorted(str(u) for u in units))})")
    keys = list(dict.fromkeys(key for objective in config.objectives
                              for key in configuration.pareto_keys(objective)))
    settings = replace(configuration.to_run(setup.run),
                       speeds=np.asarray(config.speeds, dtype=float) / 3.6,
                       method=config.method, realisations=config.realisations,
                       damping=config.damping)
    if setup.road.method == "file":  # a measured road repeated is still one realisation
        settings = replace(settings, realisations=1)
    labels = {(): source("objectives"),
              **{("objective", "terms", key): source("objectives") for key in keys}}
    try:
        suspension = SuspensionProblem(builder, lower, upper, builder.original,
                                       stationary_road(setup), settings,
                                       setup.vehicle.constraints, "raw", dx=setup.road.dx,
                                       terms={key: key for key in keys}, source=labels,
                                       damping=config.damping)
    except ConfigError as error:  # its terms are this config's objectives
        text = str(error)
        for key in keys:
            text = text.replace(f"[objective -> terms -> {key}]", "[objectives]")
        raise ConfigError(text) from None
    names = [c.name for c in suspension.reference_constraints]
    kept = list(range(len(names)))
    if config.constraints is not None:  # each by its name, or eq. (26)'s at every speed by
        kept = []                       # its name without the speed (dtl_rear)
        for i, name in enumerate(config.constraints):
            found = [j for j, known in enumerate(names) if name in (known, base_name(known))]
            if not found:
                known = ", ".join(dict.fromkeys(names + [base_name(n) for n in names]))
                raise ConfigError(f"{source('constraints')}: [constraints -> {i}] expected a "
                                  f"constraint of the vehicle ({known or 'none'}), got "
                                  f"{name!r:.40}")
            kept += [j for j in found if j not in kept]
    return ParetoProblem(suspension, config.objectives, kept)


def problem_of(setup, config):
    """The problem of a setup: :func:`build_problem`'s, or over the config's ``conditions`` a
    :class:`~ridecli.studies.pareto_conditions.RobustParetoProblem` of them."""
    if config.conditions is None:
        return build_problem(setup, config)
    from ridecli.studies import pareto_conditions

    return pareto_conditions.robust_problem(
        setup, config, lambda single: build_problem(single, load_config(single)))


def _stamp(setup):
    return storage.fingerprint(execution.settled(
        storage.provenance("pareto", setup.documents, setup.run.seed)))


def compared(config, problem, vehicles):
    """Records of whole vehicles to mark on the front (e.g. ``ride optimise``'s best design),
    evaluated as the front's designs are: ``design`` (the file), each variable's value in it,
    the objectives and ``feasible``.

    Parameters
    ----------
    config : ParetoConfig
    problem : ParetoProblem or RobustParetoProblem
    vehicles : list of (path, (VehicleConfig, dict))
        Each file and what :func:`ridecli.config.load` read from it.
    """
    found = []
    for path, (model, document) in vehicles:
        F, G = problem.whole(model, document, str(path))
        values = {}
        for name, variable in config.variables.items():
            node = document
            for key in variable.path.split("."):
                node = node.get(key) if isinstance(node, dict) else None
            values[name] = node if isinstance(node, int | float) else None
        found.append({"design": str(path), **values,
                      **{objective_column(o): float(f) for o, f in zip(config.objectives, F[0],
                                                                       strict=True)},
                      "feasible": bool(np.all(G <= 0) and np.all(np.isfinite(F)))})
    return found


def pareto(setup, directory=None, resume=False, progress=None, compare=()):
    """Run NSGA-II/III on the setup's pareto problem.

    Parameters
    ----------
    setup : Setup
        Loaded with the ``pareto`` section.
    directory : Path, optional
        Where ``pareto-run.json`` and the checkpoint go; without it nothing can be resumed.
    resume : bool
        Continue from the checkpoint in ``directory``.
    progress : callable, optional
        ``progress(name, nfev, budget, front, front)`` after every generation (``front``: the
        number of feasible nondominated designs so far).
    compare : sequence of path
        Vehicle files to mark on the front (:func:`compared`).

    Returns
    -------
    ParetoResult
    """
    config = load_config(setup)
    problem = problem_of(setup, config)
    marked = [(path, configuration.load("vehicle", path)) for path in compare]  # before the run
    topology = configuration.to_vehicle(setup.vehicle).topology
    for path, (model, _) in marked:
        if configuration.to_vehicle(model).topology != topology:
            raise ConfigError(f"{path}: [bodies, links] expected a design of the study's "
                              "vehicle (its bodies and links), got another vehicle's")
    stamp = _stamp(setup)
    checkpoint = Path(directory) / CHECKPOINT if directory is not None else None
    replay = None
    if checkpoint is not None and resume and checkpoint.exists():
        arrays = storage.read_checkpoint(checkpoint, stamp)
        replay = moo.ParetoRun(arrays["X"], arrays["F"], arrays["G"])
    elif checkpoint is not None and checkpoint.exists():
        raise ConfigError(f"{directory}: holds the checkpoint of an unfinished ride pareto run; "
                          f"continue it with --resume {directory}, or choose another --out")
    record = storage.provenance("pareto", setup.documents, setup.run.seed)

    def generation(run):
        if checkpoint is not None:
            if len(run.generations) == 1 and not resume:
                storage.atomic_write(Path(directory) / MANIFEST, storage.json_text(record))
            storage.write_checkpoint(checkpoint, {"X": run.X, "F": run.F, "G": run.G}, stamp)
        if progress is not None:
            front = len(moo.nondominated(run.F[run.feasible]))
            progress("pareto", len(run.X), config.budget, front, front)

    executor = execution.executor(setup, problem, config.workers, "pareto")
    try:
        run = moo.search(problem, len(config.objectives), len(problem.kept), config.budget,
                         setup.run.seed, config.algorithm, config.population, executor, replay,
                         generation)
    except BaseException:
        executor.close(abort=True)
        raise
    executor.close()
    result = assemble(setup, config, problem, run)
    result.compared = compared(config, problem, marked)
    return result


def _convergence(run, ideal, span):
    """Hypervolume of the feasible front after each generation, objectives scaled to [0, 1]
    over the final front, reference :data:`REFERENCE` in each."""
    reference = np.full(len(ideal), REFERENCE)
    rows = []
    for nfev in run.generations:
        F = run.F[:nfev][run.feasible[:nfev]]
        front = F[moo.nondominated(F)] if len(F) else F
        rows.append({"nfev": int(nfev), "front_size": len(front),
                     "hypervolume": moo.hypervolume((front - ideal) / span, reference)})
    return rows


def assemble(setup, config, problem, run):
    """The :class:`ParetoResult` of a finished run."""
    builder = problem.build
    units = builder.units(config.variables)
    columns = [objective_column(o) for o in config.objectives]
    objective_units = [unit_of(configuration.pareto_keys(o)[0]) for o in config.objectives]
    feasible = np.flatnonzero(run.feasible)
    front = feasible[moo.nondominated(run.F[feasible])]
    front = front[np.lexsort(run.F[front].T[::-1])]  # by the first objective, then the next

    def record(i, **extra):
        return {"evaluation": int(i), **{n: float(x) for n, x in zip(config.variables,
                                                                     run.X[i], strict=True)},
                **{c: float(f) for c, f in zip(columns, run.F[i], strict=True)}, **extra}

    F = run.F[front]
    ideal, nadir = (F.min(axis=0), F.max(axis=0)) if len(front) else (None, None)
    chosen = {}
    if len(front):
        chosen["knee"] = int(front[moo.knee(F)])
        for j, column in enumerate(columns):
            best = np.lexsort(np.vstack([F.sum(axis=1), F[:, j]]))[0]
            chosen[f"min_{column}"] = int(front[best])
    violation = np.sum(np.maximum(run.G, 0), axis=1)
    evaluations = [record(i, violation=float(violation[i]), feasible=bool(run.feasible[i]))
                   for i in range(len(run.X))]
    span = np.where(nadir - ideal > 0, nadir - ideal, 1.0) if len(front) else None
    original_F, _ = problem.evaluate(problem.original[None])
    notes = [] if len(front) else ["no feasible design was found: the front is empty"]
    result = ParetoResult(
        config=setup.documents, seed=setup.run.seed,
        units={"evaluation": None, **dict(zip(config.variables, units, strict=True)),
               **dict(zip(columns, objective_units, strict=True))},
        rows=[record(i) for i in front], notes=notes,
        algorithm=run.algorithm, budget=config.budget, nfev=len(run.X),
        settings={"method": config.method, "damping": config.damping,
                  "speeds_kmh": list(config.speeds), "realisations": config.realisations},
        objectives=[{"column": c, "objective": o, "unit": u} for c, o, u in
                    zip(columns, config.objectives, objective_units, strict=True)],
        constraints=[{"constraint": name} for name in problem.constraint_names],
        original={"evaluation": None, **{n: float(x) for n, x in zip(
            config.variables, problem.original, strict=True)},
                  **{c: float(f) for c, f in zip(columns, original_F[0], strict=True)}},
        chosen=chosen, evaluations=evaluations,
        convergence=_convergence(run, ideal, span) if len(front) else [],
        designs={name: best_design(builder, run.X[i], f"{name} of ride pareto seed "
                                   f"{setup.run.seed}") for name, i in chosen.items()})
    if config.conditions is not None:
        from ridecli.studies.pareto_conditions import condition_records

        result.settings.update(aggregate=problem.how, k=problem.k,
                               conditions=len(problem.conditions))
        result.conditions, result.condition_units = condition_records(
            problem, chosen, run.X, columns, objective_units)
        result.notes.append(f"objectives: each the {problem.how} over "
                            f"{len(problem.conditions)} conditions, feasible only at every one; "
                            "the chosen designs at each condition are in the conditions section "
                            "(conditions.csv with --out)")
    return result


def write_outputs(result, directory):
    """Write the front, every evaluation, convergence, figures and the chosen designs as one
    unit (:func:`ridecli.output.directories.commit`), then remove the run's checkpoint."""
    from ridecli.output import directories, pareto_plots
    from ridecli.studies.pareto_results import csv_files

    directory = Path(directory)
    files = {**csv_files(result), "pareto.json": storage.json_text(result.to_dict()),
             "pareto.png": pareto_plots.png(pareto_plots.front_figure(result)),
             "convergence.png": pareto_plots.png(pareto_plots.convergence_figure(result))}
    for name, vehicle in result.designs.items():
        i = result.chosen[name]
        header = (f"{name} design of ride pareto (seed {result.seed}, evaluation {i}).\n"
                  f"Use it with: ride simulate --vehicle design-{name}.yaml")
        files[f"design-{name}.yaml"] = configuration.yaml_text(vehicle, header)
    directories.commit(directory, "pareto", files)
    (directory / CHECKPOINT).unlink(missing_ok=True)
    (directory / MANIFEST).unlink(missing_ok=True)
