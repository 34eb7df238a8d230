"""Robust design over operating conditions: the optimise config's ``conditions`` (load cases,
roads, objective speeds, each weighted) expanded into single-condition problems, and the problem
whose objective is an aggregate over them (weighted mean, mean + k SD or worst case) and whose
constraints must hold at every condition.

Each condition is the single-condition problem of the configs with the condition's overrides
applied and its one speed (:func:`condition_setup`), so a condition's value is exactly what
``ride optimise`` gives for that condition alone. The pieces are the problem interface of
:class:`ridecli.studies.problem.SuspensionProblem` (``evaluate``, ``details``), so any study
that drives a problem (``ride optimise``, a Pareto front) can drive a condition set.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace

import numpy as np

from ridecli import config as configuration
from ridecli.config.optimise import ROAD_CLASSES
from ridecli.errors import ConfigError
from ridecli.studies.loading import Setup
from ridecli.studies.results import snake


@dataclass(frozen=True)
class Condition:
    """One operating condition: a load case, a road and an objective speed.

    Attributes
    ----------
    name : str
        ``<load>_<road>_<speed>kmh`` in snake case, e.g. ``laden_b_40kmh``.
    load, road : str
        The case names in the config.
    speed_kmh : float
        [km/h]
    weight : float
        The product of the load's, the road's and the speed's weights [-].
    overrides : tuple of Override
        The load's and the road's overrides of the vehicle and road configs.
    """

    name: str
    load: str
    road: str
    speed_kmh: float
    weight: float
    overrides: tuple


def _case_overrides(kind, name, case, label):
    """The overrides of one case; a road named by an ISO 8608 class sets ``road.class``."""
    found = []
    label = f"{label}: conditions.{kind}.{name}"  # the field path inside follows in errors
    if kind == "roads" and name in ROAD_CLASSES and "road.class" not in case.overrides:
        found.append(configuration.Override(label, "road", ("class",), name))
    for path, value in case.overrides.items():
        parts = tuple(path.split("."))
        section = "road" if parts[0] == "road" else "vehicle"
        keys = parts[1:] if parts[0] in ("road", "vehicle") else parts
        found.append(configuration.Override(label, section, keys, value))
    return found


def _study(setup, section):
    """The validated config of a setup's study section (``optimise`` or ``pareto``) and its
    objective speeds [km/h]."""
    if section == "optimise":
        return setup.optimise, [float(v) for v in setup.optimise.objective.speeds]
    study = configuration.validate(section, setup.documents[section],
                                   setup.sources.get(section, f"{section} config"))
    return study, [float(v) for v in study.speeds]


def expand(setup, section="optimise"):
    """The conditions of a setup's optimise (or pareto) config (its ``conditions``), in the
    order load, road, speed.

    Raises
    ------
    ConfigError
        A case sets a design variable (the design would overwrite it).
    """
    study, speeds = _study(setup, section)
    conditions = study.conditions
    label = setup.source_of(section, "conditions")
    variables = {tuple(v.path.removeprefix("vehicle.").split(".")): name
                 for name, v in study.variables.items()}
    speed_weights = conditions.speed_weights or [1.0] * len(speeds)
    found = []
    cases = {kind: {name: _case_overrides(kind, name, case, label)
                    for name, case in getattr(conditions, kind).items()}
             for kind in ("loads", "roads")}
    for kind, named in cases.items():
        for name, overrides in named.items():
            for override in overrides:
                if override.section == "vehicle" and override.path in variables:
                    path = ".".join(override.path)
                    raise ConfigError(
                        f"{label}: [conditions -> {kind} -> {name} -> set -> {path}] expected "
                        f"a field that is no design variable, got that of "
                        f"{variables[override.path]!r}")
    for load, load_case in conditions.loads.items():
        for road, road_case in conditions.roads.items():
            for speed, speed_weight in zip(speeds, speed_weights, strict=True):
                found.append(Condition(
                    name=snake(f"{load}_{road}_{speed:g}kmh"), load=load, road=road,
                    speed_kmh=speed, weight=load_case.weight * road_case.weight * speed_weight,
                    overrides=tuple(cases["loads"][load] + cases["roads"][road])))
    names = [condition.name for condition in found]
    twice = next((name for name in names if names.count(name) > 1), None)
    if twice is not None:
        raise ConfigError(f"{label}: [conditions] expected case names that make distinct "
                          f"condition names, got {twice!r} twice; rename a load or road case")
    return found


def condition_setup(setup, condition, section="optimise"):
    """The single-condition setup of a condition: the vehicle and road configs with the
    condition's overrides, the optimise (or pareto) config with its one speed and no
    ``conditions``."""
    documents = copy.deepcopy(setup.documents)
    models = {}
    for part in ("vehicle", "road"):
        mine = [o for o in condition.overrides if o.section == part]
        for override in mine:
            configuration.apply_override(documents[part], override)
        models[part] = configuration.validate(part, documents[part],
                                              setup.sources.get(part, part), mine)
        documents[part] = models[part].model_dump(mode="json", by_alias=True,
                                                  exclude_none=True)
    study = documents[section]
    study.pop("conditions", None)
    if section == "optimise":
        study["objective"]["speeds"] = [condition.speed_kmh]
        models["optimise"] = configuration.validate("optimise", study,
                                                    setup.sources.get("optimise", "optimise"))
    else:  # the pareto config is validated where it is read (ridecli.studies.pareto)
        study["speeds"] = [condition.speed_kmh]
        models["optimise"] = setup.optimise
    return Setup(vehicle=models["vehicle"], road=models["road"], run=setup.run,
                 documents=documents, optimise=models["optimise"], sources=setup.sources,
                 overrides=setup.overrides + condition.overrides)


def aggregate(values, weights, how="mean", k=1.0):
    """The aggregate over conditions of per-condition objectives.

    Parameters
    ----------
    values : ndarray (..., C)
        Each condition's objective.
    weights : ndarray (C,)
        Non-negative, not all 0.
    how : {"mean", "mean_sd", "worst"}
        The weighted mean; it plus ``k`` weighted (population) standard deviations,
        ``sqrt(sum w (f - mean)^2 / sum w)``; the maximum over the conditions of positive
        weight.
    k : float

    Returns
    -------
    ndarray (...)
        ``+inf`` where a condition's value is not finite (a design without a result).
    """
    values = np.asarray(values, dtype=float)
    weights = np.asarray(weights, dtype=float)
    finite = np.all(np.isfinite(values), axis=-1)
    safe = np.where(np.isfinite(values), values, 0.0)
    mean = np.sum(safe * weights, axis=-1) / np.sum(weights)
    if how == "mean":
        result = mean
    elif how == "mean_sd":
        spread = np.sum(weights * (safe - mean[..., None]) ** 2, axis=-1) / np.sum(weights)
        result = mean + k * np.sqrt(spread)
    else:
        result = np.max(np.where(weights > 0, safe, -np.inf), axis=-1)
    return np.where(finite, result, np.inf)


class RobustProblem:
    """Minimise an aggregate of eq. (22) over conditions, every constraint at every condition.

    Parameters
    ----------
    conditions : list of Condition
    problems : list of SuspensionProblem
        One per condition (its single-condition problem), the same design variables.
    how : {"mean", "mean_sd", "worst"}
    k : float
        Standard deviations of ``mean_sd``.
    build : VehicleBuilder, optional
        Design values -> the vehicle as configured, without any case's overrides (the best
        designs' files); default the first condition's.

    Attributes
    ----------
    terms : dict
        Empty: Table 3 reports the aggregate; each term at each condition is in
        :func:`condition_records`.
    reference_constraints : list of Constraint
        The original design's constraints at the first condition (every condition has as
        many, in the same order).
    """

    def __init__(self, conditions, problems, how="mean", k=1.0, build=None):
        self.conditions = list(conditions)
        self.problems = list(problems)
        self.how = how
        self.k = k
        self.condition_weights = np.array([c.weight for c in self.conditions])
        first = self.problems[0]
        self.build = build if build is not None else first.build
        self.lower, self.upper = first.lower, first.upper
        self.original = first.original
        self.settings = first.settings
        self.terms = {}
        self.weights = np.zeros(0)
        self.failures = {}
        self.reference_constraints = first.reference_constraints
        counts = {len(problem.reference_constraints) for problem in self.problems}
        if len(counts) > 1:  # an override made an axle's constraints appear or vanish
            raise ConfigError(f"conditions: expected the same constraints at every condition, "
                              f"got {', '.join(map(str, sorted(counts)))} of them")

    @property
    def speeds_kmh(self):
        """The distinct condition speeds [km/h]."""
        return sorted({c.speed_kmh for c in self.conditions})

    def objective(self, per_condition):
        """The aggregate (..., ) of per-condition objectives (..., C)."""
        return aggregate(per_condition, self.condition_weights, self.how, self.k)

    def evaluate(self, designs):
        """Aggregate objectives (n,) and constraints (n, m): each the worst over the
        conditions, so ``g <= 0`` holds at every condition."""
        parts = [problem.evaluate(designs) for problem in self.problems]
        for problem in self.problems:
            self.failures.update(problem.failures)
        objectives = np.stack([objective for objective, _ in parts], axis=-1)
        constraints = np.max(np.stack([values for _, values in parts], axis=0), axis=0)
        return self.objective(objectives), constraints

    def details(self, designs, failures="raise"):
        """Everything about a batch of designs: ``objective`` (n,) the aggregate,
        ``per_condition`` (n, C), ``terms`` (n, C, T) in SI units, ``constraints`` (per design
        every condition's constraints, named ``<condition>: <constraint>``), ``reasons``
        (the first condition's reason a design has no result) and ``conditions`` (each
        condition's own details)."""
        found = [problem.details(designs, failures) for problem in self.problems]
        per_condition = np.stack([f["objective"] for f in found], axis=-1)
        constraints, reasons = [], []
        for d in range(len(per_condition)):
            reason = next((f["reasons"][d] for f in found if f["reasons"][d] is not None), None)
            reasons.append(reason)
            constraints.append(None if reason is not None else [
                replace(c, name=f"{condition.name}: {c.name}")
                for condition, f in zip(self.conditions, found, strict=True)
                for c in f["constraints"][d]])
        return {"objective": self.objective(per_condition), "per_condition": per_condition,
                "terms": np.concatenate([f["terms"] for f in found], axis=1),
                "constraints": constraints, "reasons": reasons, "conditions": found}

    def realisation_objectives(self, found):
        """The aggregate on each road realisation (n, R) from time-domain :meth:`details`
        (every condition drives the same number of realisations)."""
        per = [problem.realisation_objectives(f)
               for problem, f in zip(self.problems, found["conditions"], strict=True)]
        return self.objective(np.stack(per, axis=-1))


def robust_problem(setup, single):
    """The :class:`RobustProblem` of a setup with ``conditions``; ``single(setup)`` builds a
    condition's single-condition problem (e.g. ``ride optimise``'s ``build_problem``)."""
    conditions = expand(setup)
    problems = [single(condition_setup(setup, condition)) for condition in conditions]
    spec = setup.optimise.conditions
    builder = configuration.VehicleBuilder(setup.documents["vehicle"], setup.optimise.variables,
                                           setup.source_of("optimise", "variables"))
    return RobustProblem(conditions, problems, spec.aggregate, spec.k, builder)


def condition_records(problem, labels, found):
    """Every objective term at every condition for each design (``conditions.csv``).

    Parameters
    ----------
    problem : RobustProblem
    labels : list of str
        The designs' labels (``Original``, ``PSO``, ...).
    found : dict
        ``problem.details`` of those designs.

    Returns
    -------
    (list of dict, dict)
        The records (``design``, ``condition``, ``load``, ``road``, ``speed_kmh``, ``weight``,
        ``objective``, each term in its response's unit, ``feasible``) and their units.
    """
    from ridecli.responses import unit_of

    first = problem.problems[0]
    records = []
    for d, label in enumerate(labels):
        for c, condition in enumerate(problem.conditions):
            own = found["conditions"][c]
            record = {"design": label, "condition": condition.name, "load": condition.load,
                      "road": condition.road, "speed_kmh": condition.speed_kmh,
                      "weight": condition.weight,
                      "objective": float(found["per_condition"][d, c])}
            for t, (name, (_, factor)) in enumerate(first.terms.items()):
                record[name] = float(own["terms"][d, 0, t] / factor)
            rows = own["constraints"][d]
            record["feasible"] = rows is not None and all(x.satisfied for x in rows)
            records.append(record)
    unit = "-" if first.mode == "normalised" else "SI sum"
    units = {"design": None, "condition": None, "load": None, "road": None,
             "speed_kmh": "km/h", "weight": "-", "objective": unit,
             **{name: unit_of(key) for name, (key, _) in first.terms.items()},
             "feasible": None}
    return records, units


def conditions_csv(run):
    """``conditions.csv`` of an :class:`~ridecli.studies.optimisation_results.OptimiseResult`
    with conditions: a column ``name [unit]`` per key, the terms named with their response
    (``f1 aw_seat [m/s^2]``)."""
    from ridecli.output import storage
    from ridecli.studies.results import csv_columns

    responses = run.config["optimise"]["objective"]["terms"]
    labels = {name: f"{name} {response}" for name, response in responses.items()}
    return storage.csv_text(run.conditions, csv_columns(run.condition_units, labels))
