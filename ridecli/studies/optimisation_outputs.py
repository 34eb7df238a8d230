"""What ``ride optimise`` writes into ``--out``: ``table3.csv``/``.json``,
``convergence.csv``/``.png``, ``constraints.csv``, ``best-<algo>.yaml`` and, with an
operating-condition set, ``conditions.csv``, with a design ``active-bounds.csv``, as one unit
(:func:`ridecli.output.directories.commit`); then the run's checkpoints are removed."""

from __future__ import annotations

from pathlib import Path

from ridecli import config as configuration
from ridecli.output import storage
from ridecli.studies import active_bounds as bounds
from ridecli.studies import conditions
from ridecli.studies.optimisation import remove_checkpoints
from ridecli.studies.results import csv_columns

CONVERGENCE_COLUMNS = [("algorithm", "algorithm"), ("iteration", "iteration"),
                       ("nfev", "nfev"), ("best", "best objective"),
                       ("best_feasible", "best feasible objective")]

CONSTRAINT_COLUMNS = [(key, key) for key in ("design", "evaluation", "constraint", "equation",
                                             "value", "lower", "upper", "unit", "margin",
                                             "satisfied", "standard_error", "verdict")]


def table3_csv(run):
    """``table3.csv``: a column ``name [unit]`` per key of Table 3, the terms named with their
    response (``f1 aw_seat [m/s^2]``, ``time_f1 aw_seat [m/s^2]``)."""
    several = len(run.objective["speeds_kmh"]) > 1
    labels = {}
    for term in run.terms:
        where = f" @{term['speed_kmh']:g}km/h" if several else ""
        label = f"{term['term']} {term['response']}{where}"
        labels[term["column"]], labels[f"time_{term['column']}"] = label, f"time_{label}"
    return storage.csv_text(run.rows, csv_columns(run.units, labels))


def write_outputs(run, directory, convergence_png):
    """Write Table 3, convergence, constraints and the best designs of an
    :class:`~ridecli.studies.optimisation_results.OptimiseResult` as one unit
    (:func:`ridecli.output.directories.commit`), then
    remove the run's checkpoints (only once everything they protect is on disk)."""
    from ridecli.output import directories

    directory = Path(directory)
    document = run.to_dict()
    files = {"table3.csv": table3_csv(run),
             "table3.json": storage.json_text(document),
             "convergence.csv": storage.csv_text(run.convergence, CONVERGENCE_COLUMNS),
             "convergence.png": convergence_png,
             "constraints.csv": storage.csv_text(run.constraints, CONSTRAINT_COLUMNS)}
    stroke = configuration.DEFAULT_STROKE
    for name, vehicle in run.best_designs.items():
        result = run.results[name]
        header = (f"Best design of {result.label} from ride optimise (ride "
                  f"{document['ride_version']}, seed {run.seed}): objective "
                  f"{result.fun:.6g} by {run.objective['method']}, "
                  f"{'feasible' if result.success else 'INFEASIBLE'}.\n"
                  "Each damped link's 'damping' (the equivalent linear coefficient used by "
                  "--damping equivalent) is the original's\n"
                  f"times c_e(optimised law) / c_e(original law), eq. (8) at a "
                  f"{stroke['amplitude'] * 1e3:g} mm, {stroke['frequency']:g} Hz stroke "
                  "(docs/model.md).\n"
                  f"Use it with: ride simulate --vehicle best-{name}.yaml")
        files[f"best-{name}.yaml"] = configuration.yaml_text(vehicle, header)
    if run.conditions is not None:
        files["conditions.csv"] = conditions.conditions_csv(run)
    if run.active_bounds:
        files["active-bounds.csv"] = storage.csv_text(
            run.active_bounds, csv_columns({"design": None, **bounds.UNITS}))
    directories.commit(directory, "optimise", files)
    remove_checkpoints(directory)
