"""The suspension optimisation problem: design vectors -> eq. (22) objective and eqs. (24)-(26)
constraints, for a whole batch of designs in one call (spec section 6).

The problem knows nothing of algorithms; the algorithms know nothing of vehicles. A design
vector becomes a vehicle through ``build`` (``ridecli.config.VehicleBuilder``: the values set
at their config paths, validated like a vehicle file).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ridecli.constraints import design_constraints
from ridecli.errors import ConfigError, SimulationError
from ridecli.responses import evaluate, frozen_profiles, in_kmh, quadrature_nodes, unit_of

#: Eq. (22)'s terms: name -> (response key, factor from the response's unit to SI); the default
#: of the optimise config's ``objective.terms``.
TERMS = {
    "f1": ("aw_seat", 1.0),      # [m/s^2]
    "f2": ("sws_front", 1e-3),   # [mm] -> [m]
    "f3": ("sws_rear", 1e-3),    # [mm] -> [m]
    "f4": ("dtl_front", 1.0),    # [-]
    "f5": ("dtl_rear", 1.0),     # [-]
}

#: Factor from a response unit to SI (units not listed are SI already).
SI_FACTORS = {"mm": 1e-3}


def objective_terms(keys):
    """Terms of eq. (22) from the config's mapping term name -> response key: name ->
    (response key, factor from the response's unit to SI); the paper's :data:`TERMS` when
    ``keys`` is None."""
    if keys is None:
        return dict(TERMS)
    found = {}
    for name, key in keys.items():
        try:
            unit = unit_of(key)
        except KeyError:
            unit = "-"  # not a response key: reported against the vehicle's responses
        found[name] = (key, SI_FACTORS.get(unit, 1.0))
    return found


def labeller(source):
    """``label(*field_path)`` from a label, or from a dict field path (tuple) -> label whose
    entry ``()`` is the default (a dict, not a closure, so that a problem pickles)."""
    if isinstance(source, dict):
        return lambda *path: source.get(tuple(path), source.get((), "optimise config"))
    return lambda *path: source


def check_terms(terms, available, source="optimise config"):
    """Every term's response among the vehicle's (``available``) and one to minimise (not a
    signed mean offset, ``sws_front_mean``), else a ConfigError naming the config field, the
    response and the responses the vehicle has.

    ``source``: how errors name the config (see :func:`labeller`)."""
    label = labeller(source)
    minimised = [key for key in available if not key.endswith("_mean")]
    for name, (key, _) in terms.items():
        if key in available and key.endswith("_mean"):  # sws_front_mean: a signed offset
            raise ConfigError(
                f"{label('objective', 'terms', name)}: [objective -> terms -> {name}] "
                f"expected a response to minimise, got {key!r}, a signed mean offset "
                f"(extension positive: a smaller one is not a better one); its RMS is "
                f"{key.removesuffix('_mean')}")
        if key not in available:
            raise ConfigError(
                f"{label('objective', 'terms', name)}: [objective -> terms -> {name}] "
                f"expected a response of the vehicle ({', '.join(minimised)}), got {key!r}")


class SuspensionProblem:
    """Minimise eq. (22) subject to eqs. (24)-(26).

    Parameters
    ----------
    build : callable
        Design values (n_var,) -> Vehicle.
    lower, upper, original : ndarray (n_var,)
        Bounds and the original design, in the config's units.
    road : road model
    settings : RunSettings
        Objective speeds [m/s], method (``statlin`` or ``time``), realisations, time step.
    limits : object
        Constraint limits (``ConstraintConfig``).
    mode : {"normalised", "raw"}
        Eq. (22) normalised by the original design's terms at each speed, or the SI sum.
    weights : dict, optional
        Term name -> weight, default 1.
    dx : float
        Road profile spacing of the time method [m].
    terms : dict, optional
        Term name -> response key (the optimise config's ``objective.terms``); default the
        paper's f1..f5 (:data:`TERMS`). Checked against the vehicle's responses here.
    source : str or dict
        How errors name the optimise config: a label, or field path (tuple) -> the label of
        the file or override that set that field, with the default at ``()``.
    damping : {"nonlinear", "equivalent"}
        The damper model: the links' laws, or their linear ``damping`` coefficients (the
        method ``frequency`` needs the latter).
    """

    def __init__(self, build, lower, upper, original, road, settings, limits,
                 mode="normalised", weights=None, dx=0.01, terms=None,
                 source="optimise config", damping="nonlinear"):
        self.build = build
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.original = np.asarray(original, dtype=float)
        self.road = road
        self.settings = replace(settings, damping=damping)
        self.limits = limits
        self.mode = mode
        self.terms = objective_terms(terms)
        label = labeller(source)
        if not self.terms:
            raise ConfigError(f"{label('objective', 'terms')}: [objective -> terms] expected at "
                              "least one term, got none")
        unknown = sorted(set(weights or {}) - set(self.terms))
        if unknown:
            raise ConfigError(f"{label('objective', 'weights', unknown[0])}: "
                              f"[objective -> weights -> {unknown[0]}] expected a "
                              f"term of objective.terms ({', '.join(self.terms)}), got "
                              f"{unknown[0]!r}")
        self.weights = np.array([(weights or {}).get(name, 1.0) for name in self.terms])
        self.source = source
        self.dx = dx
        vehicle = build(self.original)
        # design vectors patched into the original's model where exact (a VehicleBuilder's)
        patcher = getattr(build, "patcher", None)
        self.patcher = None if patcher is None else patcher(self.lower, self.upper)
        if self.settings.method == "time":
            # frozen roads: every design of a run meets the same profiles (common random numbers)
            self.profiles = frozen_profiles([vehicle], road, self.settings, dx)
            self.nodes = None
        else:
            # fixed quadrature: a design's value does not depend on the rest of its batch
            self.profiles = None
            self.nodes = quadrature_nodes(vehicle, self.settings)
        self.reference = None
        self.checked_keys = None  # the response keys check_terms last accepted
        self.failures = {}  # design (tuple) -> why it has no result, from evaluate()
        original = self.details(self.original[None])
        self.original_details = original  # its objective is not normalised yet
        self.reference = original["terms"][0]
        self.reference_constraints = original["constraints"][0]
        for (name, (key, _)), values in zip(self.terms.items(), self.reference.T, strict=True):
            shown = ", ".join(f"{v:g}" for v in values)
            if not np.all(np.isfinite(values)):
                raise ConfigError(
                    f"{label('objective', 'terms', name)}: [objective -> terms -> {name}] "
                    f"expected a response the {self.settings.method} method gives, got {key} = "
                    f"{shown} at the original design")
            if self.mode == "normalised" and not np.all(values > 0):
                raise ConfigError(
                    f"{label('objective', 'terms', name)}: [objective -> terms -> {name}] "
                    "expected a response that is positive at the original design (mode "
                    f"normalised divides by it), got {key} = {shown}; use objective.mode raw")

    @property
    def speeds_kmh(self):
        """Objective speeds [km/h]."""
        return in_kmh(self.settings.speeds)

    def details(self, designs, failures="raise"):
        """Everything about a batch of designs.

        Parameters
        ----------
        designs : ndarray (n, n_var)
        failures : {"raise", "report"}
            ``raise``: a design whose simulation fails stops the call (SimulationError);
            ``report``: it gets objective ``+inf``, NaN terms and no constraints (None), and
            its reason in ``reasons``.

        Returns
        -------
        dict
            ``objective`` (n,), ``terms`` (n, S, T) in SI units (T terms, in the order of
            ``self.terms``), ``constraints`` (a list of Constraint lists), ``evaluation``
            (the responses) and ``reasons`` (n,) (None for a design with a result).
        """
        designs = np.atleast_2d(designs)
        if self.patcher is None:
            vehicles, assemblies = [self.build(design) for design in designs], None
        else:
            vehicles, assemblies = self.patcher.vehicles(designs, self.settings.damping)
        evaluation = evaluate(vehicles, self.road, self.settings, dx=self.dx,
                              profiles=self.profiles, nodes=self.nodes, failures=failures,
                              assemblies=assemblies)
        if evaluation.keys != self.checked_keys:  # the same for every design of the problem
            check_terms(self.terms, evaluation.keys, self.source)
            self.checked_keys = evaluation.keys
        reasons = [None] * len(vehicles)
        if "failed" in evaluation.info:  # time method: the first failed system of each design
            failed = evaluation.info["failed"].reshape(len(vehicles), -1)
            systems = failed.shape[1]
            for d in np.flatnonzero(failed.any(axis=1)):
                reasons[d] = next(r for r in evaluation.info["reasons"][d * systems:
                                                                         (d + 1) * systems] if r)
        terms = np.stack([evaluation.mean(key) * factor for key, factor in self.terms.values()],
                         axis=-1)
        objective = self.objective(terms)
        dtl = [key for key in evaluation.keys if key.startswith("dtl_")]
        axles = {key[4:]: evaluation.mean(key) for key in dtl}
        roads = errors = None
        if self.settings.method == "time":  # sampled over roads: values carry their errors
            roads = evaluation.info["realisations"]
            errors = {key[4:]: evaluation.standard_error(key) for key in dtl}
        speeds_kmh = self.speeds_kmh  # once: a list made afresh at each call
        constraints = [
            None if reasons[d] is not None else
            design_constraints(vehicle, self.limits, {axle: values[d] for axle, values in
                                                      axles.items()}, speeds_kmh,
                               None if errors is None else {
                                   axle: values[d] for axle, values in errors.items()}, roads)
            for d, vehicle in enumerate(vehicles)
        ]
        objective = np.where([r is not None for r in reasons], np.inf, objective)
        return {"objective": objective, "terms": terms, "constraints": constraints,
                "evaluation": evaluation, "reasons": reasons}

    def objective(self, terms):
        """Eq. (22) from the terms: each normalised by the original's at its speed (mode
        ``normalised``, once the original is known), weighted, summed, averaged over speeds.

        Parameters
        ----------
        terms : ndarray (..., S, T)
            The terms (``self.terms``) in SI units at each objective speed.

        Returns
        -------
        ndarray (...)
        """
        normalised = self.mode == "normalised" and self.reference is not None
        scaled = terms / self.reference if normalised else terms
        return np.mean(np.sum(scaled * self.weights, axis=-1), axis=-1)

    def realisation_objectives(self, found):
        """The objective on each road realisation (n, R) from time-domain :meth:`details`."""
        return self.objective(np.stack(
            [np.moveaxis(found["evaluation"].samples[key], 2, 1) * factor
             for key, factor in self.terms.values()], axis=-1))

    def evaluate(self, designs):
        """Objectives (n,) and normalised constraint values (n, m), ``g <= 0`` feasible.

        A design whose simulation fails (time method: a step beyond RK4's limit, a diverging
        state) is infeasible: objective ``+inf`` and every constraint ``+inf`` (violation
        ``+inf``), which Deb's rules rank below every design with a result; its reason is kept
        in :attr:`failures` (of this process: with worker processes, of theirs). With statlin a
        failed batch (no convergence, an undamped or non-finite model) is evaluated again one
        design at a time to find the designs without a result.
        """
        designs = np.atleast_2d(designs)
        count = len(self.reference_constraints)
        try:
            found = self.details(designs, failures="report")
        except SimulationError as error:
            if self.settings.method == "time":  # failures are per system there: a real stop
                raise
            if len(designs) == 1:  # statlin: this design has no result
                self.failures[tuple(float(x) for x in designs[0])] = str(error)
                return np.array([np.inf]), np.full((1, count), np.inf)
            # which design failed: one at a time (only on this path, so a batch's values
            # stay independent of each other otherwise)
            parts = [self.evaluate(design[None]) for design in designs]
            return (np.concatenate([objective for objective, _ in parts]),
                    np.concatenate([values for _, values in parts]))
        values = np.array([[c.normalised for c in row] if row is not None else [np.inf] * count
                           for row in found["constraints"]], dtype=float).reshape(-1, count)
        for design, reason in zip(np.atleast_2d(designs), found["reasons"], strict=True):
            if reason is not None:
                self.failures[tuple(float(x) for x in design)] = reason
        return found["objective"], values


def distinct_details(problem, designs):
    """``problem.details(designs, failures="report")`` and the objective on each road
    realisation, each distinct design evaluated once, the original's values taken from the
    problem's construction when it kept them (``original_details``).

    A design's values do not depend on the rest of its batch (statlin's fixed quadrature, the
    time method's frozen roads and independent systems), so they are those of the whole batch
    evaluated at once, to the bit (tests/unit/test_distinct_details.py).

    Parameters
    ----------
    problem : SuspensionProblem or RobustProblem
    designs : ndarray (n, n_var)

    Returns
    -------
    dict
        ``objective`` (n,), ``terms``, ``constraints``, ``reasons`` as :meth:`details`, and
        ``per_realisation`` (n, R) (:meth:`~SuspensionProblem.realisation_objectives`).
    """
    designs = np.atleast_2d(np.asarray(designs, dtype=float))
    _, first, inverse = np.unique(designs, axis=0, return_index=True, return_inverse=True)
    order = np.sort(first)  # the distinct designs, in the order they first come
    known = getattr(problem, "original_details", None)
    original = (np.all(designs[order] == problem.original, axis=1) if known is not None
                else np.zeros(len(order), dtype=bool))
    parts = []  # (found, per_realisation), the original's first if it is among them
    if original.any():
        parts.append(({**known, "objective": problem.objective(known["terms"])},
                      problem.realisation_objectives(known)))
    if not original.all():
        found = problem.details(designs[order[~original]], failures="report")
        parts.append((found, problem.realisation_objectives(found)))
    # the row of each distinct design in the parts joined
    rows = np.empty(len(order), dtype=int)
    rows[original] = 0
    rows[~original] = np.arange((~original).sum()) + int(original.any())
    pick = rows[np.searchsorted(order, first[np.ravel(inverse)])]
    joined = {key: np.concatenate([found[key] for found, _ in parts])[pick]
              for key in ("objective", "terms")}
    for key in ("constraints", "reasons"):
        values = [value for found, _ in parts for value in found[key]]
        joined[key] = [values[row] for row in pick]
    joined["per_realisation"] = np.concatenate([per for _, per in parts])[pick]
    return joined
