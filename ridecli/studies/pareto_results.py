"""The result of ``ride pareto``: the front (one row per nondominated feasible design), every
evaluation, the hypervolume convergence, the knee and the extremes."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from ridecli.studies.results import Result, csv_columns, snake


def objective_column(objective):
    """The key of an objective in the rows (``sws_front+sws_rear``: ``sws_front_plus_sws_rear``;
    ``aw_seat@80``: ``aw_seat_at_80kmh``)."""
    return "_plus_".join(snake(part.replace("@", "_at_") + ("kmh" if "@" in part else ""))
                         for part in objective.split("+"))


#: Units of the convergence records.
CONVERGENCE_UNITS = {"nfev": None, "front_size": None, "hypervolume": "-"}


@dataclass
class ParetoResult(Result):
    """``ride pareto``: the rows are the nondominated feasible designs (``evaluation``, the
    design variables, the objectives), ordered by the first objective.

    Attributes
    ----------
    algorithm : str
        ``nsga2`` or ``nsga3``.
    budget, nfev : int
        Evaluations asked for and made (equal).
    settings : dict
        How designs were evaluated: ``method``, ``damping``, ``speeds_kmh`` (the objective
        speeds [km/h]; each objective is the mean over them), ``realisations``.
    objectives : list of dict
        ``column`` (its key in the rows), ``objective`` (response keys, ``+`` for a sum),
        ``unit``.
    constraints : list of dict
        ``constraint``: the constraints a feasible design satisfies (eqs. 24-26 kept).
    original : dict
        The original design's record (variables and objectives).
    chosen : dict
        ``knee`` and ``min_<column>`` -> the evaluation index of that design.
    evaluations : list of dict
        Every evaluated design: the row's keys, ``violation`` (sum of the normalised
        constraints' positive parts) and ``feasible``.
    convergence : list of dict
        After each generation: ``nfev``, ``front_size``, ``hypervolume`` of the feasible front
        so far with the objectives scaled to [0, 1] over the final front, reference 1.1.
    compared : list of dict
        Vehicle files marked on the front: ``design`` (the file), each variable's value in it,
        the objectives, ``feasible``.
    designs : dict
        Chosen name -> vehicle document (``ride simulate --vehicle``; written as
        ``design-<name>.yaml``, not part of the JSON).
    conditions : list of dict or None
        With an operating-condition set, every objective of each chosen design at every
        condition (:func:`ridecli.studies.pareto_conditions.condition_records`); else None.
    condition_units : dict or None
        Units of the condition records.
    """

    command: ClassVar[str] = "pareto"

    algorithm: str = "nsga2"
    budget: int = 0
    nfev: int = 0
    settings: dict = field(default_factory=dict)
    objectives: list = field(default_factory=list)
    constraints: list = field(default_factory=list)
    original: dict = field(default_factory=dict)
    chosen: dict = field(default_factory=dict)
    evaluations: list = field(default_factory=list)
    convergence: list = field(default_factory=list)
    compared: list = field(default_factory=list)
    designs: dict = field(default_factory=dict)
    conditions: list | None = None
    condition_units: dict | None = None

    def header(self):
        return {"algorithm": self.algorithm, "budget": self.budget, "nfev": self.nfev,
                "settings": self.settings, "objectives": self.objectives,
                "constraints": self.constraints, "chosen": self.chosen}

    def sections(self):
        return {"original": ([self.original], self.units),
                "evaluations": (self.evaluations, self.evaluation_units),
                "convergence": (self.convergence, CONVERGENCE_UNITS),
                "compared": (self.compared, self._compared_units()),
                "conditions": (self.conditions, self.condition_units)}

    def _compared_units(self):
        """The units of the ``compared`` records: the rows' units of the keys they have (a
        marked design has no evaluation number)."""
        units = {"design": None, **self.units, "feasible": None}
        keys = set().union(*map(set, self.compared)) if self.compared else set(units)
        return {key: unit for key, unit in units.items() if key in keys}

    @classmethod
    def from_dict(cls, document):
        """The result of a ``pareto.json`` document (its ``original`` section is a list of the
        one record), the condition records' units included."""
        units = document.get("section_units", {}).get("conditions")
        original = document.get("original", [{}])
        return super().from_dict({**document, "condition_units": units,
                                  "original": original[0] if original else {}})

    @property
    def evaluation_units(self):
        """Units of the evaluation records."""
        return {**self.units, "violation": "-", "feasible": None}

    def plot(self):
        from ridecli.output import pareto_plots

        return pareto_plots.front_figure(self)


def csv_files(result):
    """``pareto.csv``, ``evaluations.csv``, ``convergence.csv`` and, with conditions,
    ``conditions.csv`` of a result (text)."""
    from ridecli.output import storage

    files = {} if result.conditions is None else {
        "conditions.csv": storage.csv_text(result.conditions, csv_columns(result.condition_units))}
    return {**files, "pareto.csv": storage.csv_text(result.rows, csv_columns(result.units)),
            "evaluations.csv": storage.csv_text(result.evaluations,
                                                csv_columns(result.evaluation_units)),
            "convergence.csv": storage.csv_text(result.convergence,
                                                csv_columns(CONVERGENCE_UNITS))}
