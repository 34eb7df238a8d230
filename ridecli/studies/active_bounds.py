"""At a design (an optimum of ``ride optimise``): which bounds of the optimise config are
active, and the local elasticity of every term of eq. (22), and of the objective itself, to
every variable; for an active bound, how much each would gain per 1 % more range.

Derivatives are finite differences of the problem's own evaluation (statlin by default) with a
step of :data:`STEP` of each variable's range: central inside the box, one-sided into the box at
a bound (the slope an extension of that bound would meet first). All ``2 d + 1`` designs are one
batch of :meth:`ridecli.studies.problem.SuspensionProblem.details`.
"""

from __future__ import annotations

import numpy as np

#: Finite-difference step as a fraction of each variable's range: 2 % of a +-10 % box is
#: 0.4 % of the value, large against statlin's fixed-point tolerance (1e-5 in log c_eq, a
#: relative error of the derivative below 1 %) and small enough for the curvature (the
#: responses change by a few per cent over the whole box).
STEP = 0.02

#: A variable within this fraction of its range from a bound is at that bound.
AT_BOUND = 1e-6

#: Units of the ``active_bounds`` records.
UNITS = {"variable": None, "active": None, "position": "-", "term": None, "response": None,
         "elasticity": "-", "gain_per_percent_range": "%"}


def design_values(variables, design):
    """A study's variables read from a vehicle document at their paths.

    Parameters
    ----------
    variables : dict
        Name -> variable config (path, lower, upper) of the optimise or pareto config.
    design : path or mapping
        A vehicle YAML (e.g. ``best-pso.yaml`` of ``ride optimise``) or its document.

    Returns
    -------
    ndarray (d,)
    """
    from ridecli import config as configuration
    from ridecli.errors import ConfigError

    _, document = configuration.load("vehicle", design, [])
    label = str(design) if not isinstance(design, dict) else "design"
    values = np.array(configuration.VehicleBuilder(document, variables,
                                                   label).original)
    for (name, variable), value in zip(variables.items(), values, strict=True):
        if not variable.lower <= value <= variable.upper:
            raise ConfigError(f"{label}: [{variable.path.replace('.', ' -> ')}] expected a "
                              f"value within the bounds of {name} [{variable.lower:g}, "
                              f"{variable.upper:g}], got {value:g}")
    return values


def _points(values, lower, upper):
    """The designs of the differences: the design, then (minus, plus) per variable, and each
    variable's step [its unit]."""
    steps = STEP * (upper - lower)
    designs = [values]
    for j, step in enumerate(steps):
        minus, plus = values.copy(), values.copy()
        minus[j] = max(values[j] - step, lower[j])
        plus[j] = min(values[j] + step, upper[j])
        designs += [minus, plus]
    return np.array(designs)


def response_columns(problem):
    """(term index, speed index, term name, response key) of each term of a problem at each
    of its objective speeds: the responses :func:`active_bounds` reports."""
    names = list(problem.terms)
    return [(i, s, name, problem.terms[name][0]) for i, name in enumerate(names)
            for s in range(len(problem.speeds_kmh))]


def active_bounds(problem, values, names, columns, weighted=True):
    """The ``active_bounds`` records at a design.

    Parameters
    ----------
    problem : SuspensionProblem
    values : ndarray (d,)
        The design, in the variables' units.
    names : list of str
        The variables' names.
    columns : list of (term index, speed index, term, response)
        The responses (as :func:`ridecli.studies.sensitivity.sensitivity` forms them).
    weighted : bool
        Whether the problem's objective is eq. (22)'s weighted sum (an optimise config's), so
        that it is reported too; a pareto config's responses have no such sum.

    Returns
    -------
    list of dict
        Per variable and response (each term at each speed, then, if ``weighted``,
        ``objective``, eq. 22):
        ``variable``, ``active`` (``lower``, ``upper`` or ``no``), ``position`` (0 at the lower
        bound, 1 at the upper), ``term``, ``response``, ``elasticity`` ((x / f) df/dx) and, at
        an active bound, ``gain_per_percent_range``: the decrease of the response, in % of its
        value, if that bound were moved outward by 1 % of the range (negative: a loss).
    """
    lower, upper = problem.lower, problem.upper
    designs = _points(values, lower, upper)
    found = problem.details(designs)
    responses = np.column_stack([found["terms"][:, s, i] for i, s, _, _ in columns]
                                + ([found["objective"]] if weighted else []))
    labels = [(term, response) for _, _, term, response in columns] + (
        [("objective", "eq. (22)")] if weighted else [])
    centre = responses[0]
    records = []
    for j, name in enumerate(names):
        minus, plus = designs[1 + 2 * j, j], designs[2 + 2 * j, j]
        slope = (responses[2 + 2 * j] - responses[1 + 2 * j]) / (plus - minus)
        span = upper[j] - lower[j]
        tolerance = AT_BOUND * span
        active = ("lower" if values[j] - lower[j] <= tolerance else
                  "upper" if upper[j] - values[j] <= tolerance else "no")
        outward = {"lower": -1.0, "upper": 1.0}.get(active)
        for k, (term, response) in enumerate(labels):
            record = {"variable": name, "active": active,
                      "position": float((values[j] - lower[j]) / span), "term": term,
                      "response": response,
                      "elasticity": float(values[j] / centre[k] * slope[k]),
                      "gain_per_percent_range": None}
            if outward is not None:
                record["gain_per_percent_range"] = float(
                    -100 * slope[k] * outward * 0.01 * span / centre[k])
            records.append(record)
    return records
