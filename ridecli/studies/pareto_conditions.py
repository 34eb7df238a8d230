"""``ride pareto`` over an operating-condition set: each objective the aggregate over the
conditions (weighted mean, mean + k SD or worst, per objective) and every kept constraint
required at every condition, as :class:`ridecli.studies.conditions.RobustProblem` does for
``ride optimise``. The conditions and their single-condition setups are
:mod:`ridecli.studies.conditions`'s; each condition's problem is the plain
:class:`~ridecli.studies.pareto.ParetoProblem` of its setup.
"""

from __future__ import annotations

import copy

import numpy as np

from ridecli import config as configuration
from ridecli.constraints import base_name
from ridecli.errors import ConfigError
from ridecli.studies import conditions as robust


class RobustParetoProblem:
    """Design vectors -> aggregated objectives (n, M) and the worst over the conditions of each
    kept constraint (n, m), ``<= 0`` feasible at every condition (picklable).

    Parameters
    ----------
    conditions : list of Condition
    problems : list of ParetoProblem
        One per condition, the same variables, objectives and kept constraints.
    how : {"mean", "mean_sd", "worst"}
    k : float
        Standard deviations of ``mean_sd`` [-].
    build : VehicleBuilder
        Design values -> the vehicle as configured, without any case's overrides.
    """

    def __init__(self, conditions, problems, how, k, build):
        self.conditions = list(conditions)
        self.problems = list(problems)
        self.how, self.k = how, k
        self.weights = np.array([c.weight for c in self.conditions])
        first = self.problems[0]
        self.build, self.original = build, first.original
        self.objectives, self.kept = first.objectives, first.kept
        self.lower, self.upper = first.lower, first.upper
        names = {tuple(_unspeeded(problem.constraint_names)) for problem in self.problems}
        if len(names) > 1:  # an override made an axle's constraints appear or vanish
            raise ConfigError("conditions: expected the same constraints at every condition, "
                              f"got {' / '.join(', '.join(n) or 'none' for n in sorted(names))}")

    @property
    def constraint_names(self):
        """Names of the kept constraints, each required at every condition (without the speed
        of eq. 26's, which is each condition's)."""
        return _unspeeded(self.problems[0].constraint_names)

    def per_condition(self, designs):
        """Objectives (n, M, C) and kept constraints (n, m, C) at each condition."""
        parts = [problem.evaluate(designs) for problem in self.problems]
        return (np.stack([F for F, _ in parts], axis=-1),
                np.stack([G for _, G in parts], axis=-1))

    def combine(self, F, G):
        """Aggregate objectives (n, M) and worst constraints (n, m) of :meth:`per_condition`'s
        arrays."""
        return robust.aggregate(F, self.weights, self.how, self.k), np.max(G, axis=-1)

    def evaluate(self, designs):
        """Aggregated objectives (n, M) and constraints (n, m) of a batch; ``+inf`` where a
        condition has no result."""
        return self.combine(*self.per_condition(np.atleast_2d(designs)))

    def whole(self, model, document, label):
        """Aggregated objectives and constraints of a whole vehicle file (its ``document``)
        with each condition's vehicle overrides applied."""
        parts = []
        for condition, problem in zip(self.conditions, self.problems, strict=True):
            mine = [o for o in condition.overrides if o.section == "vehicle"]
            vehicle = model if not mine else configuration.validate(
                "vehicle", _overridden(document, mine), label, mine)
            parts.append(problem.whole(vehicle, document, label))
        return self.combine(np.stack([F for F, _ in parts], axis=-1),
                            np.stack([G for _, G in parts], axis=-1))


def _unspeeded(names):
    """Constraint names without their speed (``dtl_rear@40km/h`` -> ``dtl_rear``)."""
    return [base_name(name) for name in names]


def _overridden(document, overrides):
    """A copy of a vehicle document with overrides applied."""
    changed = copy.deepcopy(document)
    for override in overrides:
        configuration.apply_override(changed, override)
    return changed


def robust_problem(setup, config, single):
    """The :class:`RobustParetoProblem` of a setup whose pareto ``config`` has ``conditions``;
    ``single(setup)`` builds a condition's :class:`~ridecli.studies.pareto.ParetoProblem`."""
    found = robust.expand(setup, "pareto")
    problems = [single(robust.condition_setup(setup, c, "pareto")) for c in found]
    builder = configuration.VehicleBuilder(setup.documents["vehicle"], config.variables,
                                           setup.source_of("pareto", "variables"))
    spec = config.conditions
    return RobustParetoProblem(found, problems, spec.aggregate, spec.k, builder)


def condition_records(problem, chosen, X, columns, objective_units):
    """Every objective of each chosen design at every condition (``conditions.csv``).

    Parameters
    ----------
    problem : RobustParetoProblem
    chosen : dict
        Name (``knee``, ``min_<column>``) -> evaluation index.
    X : ndarray (N, D)
        Every evaluated design.
    columns, objective_units : list of str
        The objectives' keys in the rows and their units.

    Returns
    -------
    (list of dict, dict)
        The records (``design``, ``evaluation``, ``condition``, ``load``, ``road``,
        ``speed_kmh``, ``weight``, each objective, ``feasible``: every kept constraint at that
        condition) and their units.
    """
    names = list(chosen)
    F, G = problem.per_condition(X[[chosen[name] for name in names]]) if names else (None, None)
    records = []
    for d, name in enumerate(names):
        for c, condition in enumerate(problem.conditions):
            records.append({
                "design": name, "evaluation": int(chosen[name]), "condition": condition.name,
                "load": condition.load, "road": condition.road,
                "speed_kmh": condition.speed_kmh, "weight": condition.weight,
                **{column: float(F[d, j, c]) for j, column in enumerate(columns)},
                "feasible": bool(np.all(G[d, :, c] <= 0) and np.all(np.isfinite(F[d, :, c])))})
    units = {"design": None, "evaluation": None, "condition": None, "load": None,
             "road": None, "speed_kmh": "km/h", "weight": "-",
             **dict(zip(columns, objective_units, strict=True)), "feasible": None}
    return records, units
