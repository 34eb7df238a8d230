"""The results of ``ride optimise``: one algorithm's run (:class:`OptimisationResult`) and the
whole run, Table 3 (:class:`OptimiseResult`), with the views of every
:class:`~ridecli.studies.results.Result`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from ridecli.studies import active_bounds as bounds
from ridecli.studies.results import Result, pandas_module


@dataclass
class OptimisationResult:
    """One algorithm's run of ``ride optimise``.

    Attributes
    ----------
    algorithm, label : str
        E.g. ``pso``, ``PSO``.
    variables : list of str
        The design variables' names, in the order of ``x``.
    x : ndarray (n_var,)
        The best design by Deb's rules over every evaluation.
    fun : float
        Its objective (eq. 22).
    violation : float
        Its total constraint violation (0: feasible).
    nfev, nit : int
    success : bool
        Whether a feasible design was found.
    message : str
    wall_time : float
        [s]
    history : list of dict
        Per iteration: ``iteration``, ``nfev``, ``best``, ``best_feasible``, ``violation``.
    failed_evaluations : int
        Candidates without a result (counted infeasible).
    first_failure : str or None
        Why the first of them had none.
    """

    algorithm: str
    label: str
    variables: list
    x: object
    fun: float
    violation: float
    nfev: int
    nit: int
    success: bool
    message: str
    wall_time: float
    history: list
    failed_evaluations: int = 0
    first_failure: str | None = None

    @property
    def feasible(self):
        """Whether the best design satisfies every constraint."""
        return self.violation <= 0

    @property
    def design(self):
        """Variable name -> value of the best design."""
        return {name: float(value) for name, value in zip(self.variables, self.x, strict=True)}

    def to_frame(self):
        """A pandas DataFrame of the convergence history, one row per iteration."""
        return pandas_module().DataFrame.from_records(self.history)

    def plot(self):
        """A matplotlib figure of the convergence history."""
        from ridecli.output import plots

        return plots.history_figure(self)

    def to_dict(self):
        """A flat record: the algorithm, its outcome and the best design by variable name."""
        return {"algorithm": self.algorithm, "label": self.label, "fun": self.fun,
                "violation": self.violation, "feasible": self.feasible, "nfev": self.nfev,
                "nit": self.nit, "success": self.success, "message": self.message,
                "wall_time": self.wall_time, "failed_evaluations": self.failed_evaluations,
                "first_failure": self.first_failure, **self.design}


@dataclass
class OptimiseResult(Result):
    """``ride optimise``: Table 3 (rows: ``Original`` then each algorithm's best design), the
    algorithms' results, convergence and constraints.

    Attributes
    ----------
    budget : int
        Model evaluations per algorithm.
    objective : dict
        ``mode``, ``method``, ``speeds_kmh``, ``final_realisations``, ``unit``.
    terms : list of dict
        Per term of eq. (22) and objective speed: ``term``, ``response``, ``speed_kmh``,
        ``column`` (its key in the rows; ``time_<column>`` by the time-domain check),
        ``unit`` and ``weight``.
    variables : list of dict
        ``name``, ``path``, ``unit``, ``lower``, ``upper``, ``original``.
    results : dict
        Algorithm name -> :class:`OptimisationResult`.
    descriptions : dict
        Row key -> what it is.
    convergence : list of dict
        ``algorithm`` (label), ``iteration``, ``nfev``, ``best``, ``best_feasible``,
        ``violation``.
    constraints : list of dict
        Per design, evaluation method and constraint (``unit`` that of value and limits).
    best_designs : dict
        Algorithm name -> vehicle document of its best design (written as YAML, not JSON).
    conditions : list of dict or None
        With an operating-condition set: per design of Table 3 and condition, ``design``,
        ``condition``, ``load``, ``road``, ``speed_kmh``, ``weight``, the condition's
        ``objective``, each term (in its response's unit) and ``feasible`` (every constraint
        at that condition); None without one.
    condition_units : dict or None
        The units of the ``conditions`` records.
    active_bounds : list of dict or None
        Per algorithm's best design (``design``, its label), variable and response: which
        bound is active and the local elasticity there
        (:func:`ridecli.studies.active_bounds.active_bounds`); None in files written before.
    """

    command: ClassVar[str] = "optimise"

    budget: int = 0
    objective: dict = field(default_factory=dict)
    terms: list = field(default_factory=list)
    variables: list = field(default_factory=list)
    results: dict = field(default_factory=dict)
    descriptions: dict = field(default_factory=dict)
    convergence: list = field(default_factory=list)
    constraints: list = field(default_factory=list)
    best_designs: dict = field(default_factory=dict)
    conditions: list | None = None
    condition_units: dict | None = None
    active_bounds: list | None = None

    def header(self):
        return {"algorithms": list(self.results), "budget": self.budget,
                "descriptions": self.descriptions}

    def sections(self):
        unit = self.objective.get("unit")
        result_units = {"fun": unit, "wall_time": "s",
                        **{v["name"]: v["unit"] for v in self.variables}}
        return {"objective": (self.objective, {"speeds_kmh": "km/h"}),
                "terms": (self.terms, None), "variables": (self.variables, None),
                "results": ([result.to_dict() for result in self.results.values()],
                            result_units),
                "convergence": (self.convergence, {"best": unit, "best_feasible": unit}),
                "constraints": (self.constraints, None),
                "conditions": (self.conditions, self.condition_units),
                "active_bounds": (self.active_bounds,
                                  {"design": None, **bounds.UNITS} if self.active_bounds else None)}

    @classmethod
    def from_dict(cls, document):
        """The result of a document :meth:`to_dict` wrote; the best designs are not in it."""
        names = [variable["name"] for variable in document["variables"]]
        results = {}
        for record in document["results"]:
            values = {key: record[key] for key in (
                "algorithm", "label", "fun", "violation", "nfev", "nit", "success", "message",
                "wall_time", "failed_evaluations", "first_failure")}
            history = [{key: value for key, value in entry.items() if key != "algorithm"}
                       for entry in document["convergence"]
                       if entry["algorithm"] == record["label"]]
            results[record["algorithm"]] = OptimisationResult(
                variables=names, x=[record[name] for name in names], history=history, **values)
        units = document.get("section_units", {}).get("conditions")
        return super().from_dict({**document, "results": results, "condition_units": units})

    @property
    def original(self):
        """The Table 3 row of the original design."""
        return self.rows[0]

    def plot(self):
        from ridecli.output import plots

        return plots.convergence_figure(self)
