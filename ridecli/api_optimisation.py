"""The Python API of the optimisation studies: ``optimise``, ``pareto``, ``Problem`` and
``suspension_problem``, ``sensitivity`` (re-exported by :mod:`ridecli.api`)."""

from __future__ import annotations

import numpy as np

from ridecli import config as configuration
from ridecli import studies
from ridecli.api_setup import (
    _integer,
    _overrides,
    _resumed,
    _setup,
    _with_execution,
    _written,
)
from ridecli.errors import ConfigError


def _optimise_setup(config, vehicle, road, run, speeds=None, method=None, objective=None,
                    realisations=None, budget=None, final_realisations=None, workers=None,
                    seed=None, overrides=(), executor=None, scheduler=None):
    """The setup of ``ride optimise`` with its options as the command line labels them."""
    return _setup("optimise", {"vehicle": vehicle, "road": road, "run": run, "optimise": config},
                  dict(speeds=speeds, objective=objective, method=method,
                       realisations=realisations, budget=budget,
                       final_realisations=final_realisations, workers=workers, seed=seed,
                       executor=executor, scheduler=scheduler),
                  overrides)


def optimise(algo="all", budget=None, seed=None, config=None, vehicle=None, road=None,
             run=None, speeds=None, method=None, objective=None, realisations=None,
             final_realisations=None, workers=None, overrides=(), executor=None,
             scheduler=None):
    """``ride optimise``: eq. (22) over the optimise config's variables, each algorithm at the
    same budget, then the time-domain check of every best design.

    Parameters
    ----------
    algo : str or sequence of str
        ``pso``, ``cs``, ``direct``, ``ga``, ``de``, a comma list or ``all`` (the paper's four,
        the default, as ``ride optimise``).
    budget : int, optional
        Model evaluations per algorithm; default 2000.
    config : path, mapping or None
        The optimise config; None: Table 2's bounds (``configs/optimise.yaml``).
    method, objective, realisations, final_realisations, workers, speeds : optional
        As ``ride optimise``'s ``--method`` (statlin or time), ``--objective`` (normalised or
        raw), ...
    executor, scheduler : str, optional
        Where batches are evaluated (``--executor serial|processes|dask``, ``--scheduler
        ADDRESS``); the results do not depend on it.

    Returns
    -------
    OptimiseResult
    """
    from ridecli.algorithms import algorithm_names
    from ridecli.studies import optimisation

    try:
        names = algorithm_names(algo)
    except ValueError as error:
        raise ConfigError(f"algo {algo!r:.40}: {error}") from None
    setup = _optimise_setup(config, vehicle, road, run, speeds, method, objective,
                            realisations, budget, final_realisations, workers, seed, overrides,
                            executor, scheduler)
    return optimisation.optimise(setup, names)


def pareto(config=None, objectives=None, budget=None, seed=None, vehicle=None, road=None,
           run=None, speeds=None, method=None, damping=None, realisations=None,
           population=None, algorithm=None, workers=None, compare=(), overrides=(),
           out=None, resume=None, executor=None, scheduler=None):
    """``ride pareto``: the front of nondominated feasible designs by NSGA-II (NSGA-III for
    three or more objectives), with every evaluation, the knee and the extremes.

    Parameters
    ----------
    config : path, mapping or None
        The pareto config; None: the wide box (``configs/pareto-wide.yaml``).
    objectives : str or sequence of str, optional
        Response keys, ``+`` for a sum (``["aw_seat", "dtl_rear"]`` or ``"aw_seat,dtl_rear"``);
        default the config's.
    budget : int, optional
        Model evaluations, exactly; default 2000.
    speeds, method, damping, realisations, population, algorithm, workers : optional
        As ``ride pareto``'s options.
    compare : sequence of path
        Vehicle files to mark on the front (``--compare``), e.g. a ``best-pso.yaml``.
    out : path, optional
        Directory of ``ride pareto --out``'s files (written as one unit), checkpointed after
        every generation while the run lasts.
    resume : path, optional
        The directory of an interrupted run: continue it there (``--resume``); every setting
        comes from its record, so no other argument but ``compare`` (and ``executor``,
        ``scheduler``) may be given.
    executor, scheduler : str, optional
        Where batches are evaluated (``--executor serial|processes|dask``, ``--scheduler
        ADDRESS``); the results do not depend on it.

    Returns
    -------
    ParetoResult
    """
    from ridecli.studies import pareto as study

    if objectives is not None and not isinstance(objectives, str):
        objectives = ",".join(objectives)
    values = dict(objectives=objectives, budget=budget, seed=seed, speeds=speeds,
                  method=method, damping=damping, realisations=realisations,
                  population=population, algorithm=algorithm, workers=workers)
    sections = {"vehicle": vehicle, "road": road, "run": run}
    if resume is not None:
        record = _resumed("pareto", resume, study.MANIFEST, {
            **values, **sections, "config": config, "overrides": tuple(_overrides(overrides)),
            "out": out})
        setup = studies.load_resolved(record["config"], f"{resume}/{study.MANIFEST}",
                                      (*sections, "pareto"))
        setup = _with_execution("pareto", setup, executor, scheduler)
        out = resume
    else:
        setup = _setup("pareto", {**sections, "pareto": config},
                       {**values, "executor": executor, "scheduler": scheduler}, overrides)
    return _written(out, lambda directory: study.pareto(setup, directory, resume is not None,
                                                        compare=compare), study.write_outputs)


class Problem:
    """The suspension optimisation as a pymoo-style problem any optimiser can drive.

    Attributes
    ----------
    n_var, n_obj, n_constr : int
        Design variables, objectives (1: eq. 22) and constraints (eqs. 24-26).
    xl, xu : ndarray (n_var,)
        Bounds, in the units of :attr:`units`.
    x0 : ndarray (n_var,)
        The original design.
    names, units : list of str
        Each variable's name and unit.
    """

    def __init__(self, problem, names, units):
        self.problem = problem
        self.names = list(names)
        self.units = list(units)
        self.n_var = len(self.names)
        self.n_obj = 1
        self.n_constr = len(problem.reference_constraints)
        self.xl = problem.lower.copy()
        self.xu = problem.upper.copy()
        self.x0 = problem.original.copy()

    def evaluate(self, X):
        """Objective and constraints of designs.

        Parameters
        ----------
        X : array_like (n, n_var) or (n_var,)

        Returns
        -------
        F : ndarray (n, 1)
            Eq. (22) of each design.
        G : ndarray (n, n_constr)
            Constraints normalised by their limits, ``G <= 0`` feasible.
        """
        try:
            designs = np.asarray(X, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError(f"X: expected numbers, an array of shape (n, {self.n_var}) "
                              f"({', '.join(self.names)})") from None
        if designs.ndim == 1 and designs.size == self.n_var:
            designs = designs[None]
        if designs.ndim != 2 or designs.shape[1] != self.n_var:
            raise ConfigError(f"X: expected an array of shape (n, {self.n_var}) "
                              f"({', '.join(self.names)}), got shape {designs.shape}")
        if designs.shape[0] == 0:  # an empty batch: nothing to evaluate
            return np.empty((0, self.n_obj)), np.empty((0, self.n_constr))
        objective, constraints = self.problem.evaluate(designs)
        return objective[:, None], constraints


def suspension_problem(config=None, vehicle=None, road=None, run=None, method=None,
                       speeds=None, objective=None, realisations=None, seed=None,
                       overrides=()):
    """The problem ``ride optimise`` solves, for an external optimiser.

    Parameters
    ----------
    config, vehicle, road, run : path, mapping, loaded config or None
        As :func:`optimise`'s.

    Returns
    -------
    Problem
        ``n_var``, ``n_obj``, ``n_constr``, ``xl``, ``xu``, ``evaluate(X) -> (F, G)``.
    """
    from ridecli.studies import optimisation

    setup = _optimise_setup(config, vehicle, road, run, speeds, method, objective,
                            realisations, seed=seed, overrides=overrides)
    problem = optimisation.build_problem(setup)
    return Problem(problem, setup.optimise.variables,
                   problem.build.units(setup.optimise.variables))


def sensitivity(method="sobol", samples=None, seed=None, config=None, vehicle=None, road=None,
                run=None, design=None, overrides=(), out=None, resume=None, executor=None,
                scheduler=None):
    """``ride sensitivity``: global sensitivity of the eq. (22) terms to the optimise config's
    variables over their bounds.

    Parameters
    ----------
    method : {"sobol", "morris"}
        Sobol first- and total-order indices by Saltelli sampling with bootstrap intervals, or
        Morris elementary-effects screening.
    samples : int, optional
        Sobol's base sample N (N (d + 2) evaluations), default 512; Morris trajectories
        (N (d + 1)), default 64.
    seed : int, optional
        Seed of the sample and of the bootstrap; default the run config's (0).
    config, vehicle, road, run : path, mapping, loaded config or None
        As :func:`optimise`'s; the optimise config's variables, terms, speeds and method, or
        a pareto config's (one naming ``objectives``): its variables, and as responses the
        response keys its objectives use at its speeds.
    design : path or mapping, optional
        A vehicle (e.g. ``best-pso.yaml`` of ``ride optimise``): adds its active bounds and
        the local elasticities there (``active_bounds``).
    out : path, optional
        Directory of ``ride sensitivity --out``'s files (written as one unit), checkpointed
        after every tenth of the sample while the run lasts.
    resume : path, optional
        The directory of an interrupted run: continue it there (``--resume``); every setting
        comes from its record, so no other argument (but ``executor``, ``scheduler``) may be
        given.
    executor, scheduler : str, optional
        Where batches are evaluated (``--executor serial|processes|dask``, ``--scheduler
        ADDRESS``); the results do not depend on it.

    Returns
    -------
    SensitivityResult
    """
    from ridecli.studies import sensitivity as study

    sections = {"vehicle": vehicle, "road": road, "run": run}
    if resume is not None:
        record = _resumed("sensitivity", resume, study.MANIFEST, {
            **sections, "config": config, "seed": seed, "design": design, "out": out,
            "samples": samples, "method": None if method == "sobol" else method,
            "overrides": tuple(_overrides(overrides))}, (("method", str), ("samples", int)))
        section = ("pareto" if isinstance(record["config"], dict)
                   and "pareto" in record["config"] else "optimise")
        setup = studies.load_resolved(record["config"], f"{resume}/{study.MANIFEST}",
                                      (*sections, section))
        setup = _with_execution("sensitivity", setup, executor, scheduler)
        method, samples, design, out = (record["method"], record["samples"],
                                        record.get("design"), resume)
    else:
        setup = _setup("sensitivity", {**sections, configuration.study_section(config): config},
                       dict(seed=seed, executor=executor, scheduler=scheduler), overrides)
    return _written(out, lambda directory: study.sensitivity(
        setup, method, _integer(samples), design, directory=directory,
        resume=resume is not None), study.write_outputs)
