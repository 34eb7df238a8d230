"""The Python API: the commands as functions with the CLI's defaults, returning typed results.

Every argument defaults to the built-in paper setup, as the command line does. A config is a
path to a YAML file, a mapping (a config document) or a config :func:`load_vehicle` /
:func:`load_road` returned; ``overrides`` are ``--set`` texts (``"road.class=B"``). Bad input
raises :class:`ridecli.errors.ConfigError` with the command line's one-line message.
"""

from __future__ import annotations

import numpy as np

from ridecli import config as configuration
from ridecli import studies
from ridecli.errors import ConfigError
from ridecli.studies import settings


def _integer(value):
    """A numpy integer (``np.int64(3)``) as the int the configs take; anything else as given."""
    return int(value) if isinstance(value, np.integer) else value


def _overrides(overrides):
    """``--set`` texts: one text or a sequence of them."""
    overrides = [overrides] if isinstance(overrides, str) else list(overrides)
    for text in overrides:
        if not isinstance(text, str):
            raise ConfigError(f"overrides: expected texts 'dotted.path=value', got "
                              f"{type(text).__name__} {text!r:.40}")
    return overrides


def _setup(command, configs, values, overrides=(), run_defaults=None):
    """A :class:`ridecli.studies.Setup` as ``ride <command>`` builds it.

    Parameters
    ----------
    command : str
        Whose options ``values`` are (:data:`ridecli.studies.settings.SETTINGS`).
    configs : dict
        Section -> config (None, path, mapping or loaded config); its keys are the sections
        read.
    values : dict
        The command's options by parameter name, None when not given.
    overrides : str or sequence of str
        ``dotted.path=value``.
    run_defaults : dict, optional
        The command's defaults of the built-in run config.
    """
    values = {name: _integer(value) for name, value in values.items()}
    if "speeds" in values:
        values["speeds"] = _speeds(values["speeds"])
    return studies.load_setup(
        configs.get("vehicle"), configs.get("road"), configs.get("run"), _overrides(overrides),
        run_defaults=run_defaults, optimise=configs.get("optimise"),
        options=settings.overrides(command, values), sections=tuple(configs),
        pareto=configs.get("pareto"), study=_study(command, configs))


def _study(command, configs):
    """The study whose run fields ``command`` checks (an optimisation's config section)."""
    if command in ("optimise", "pareto", "frf", "modes"):
        return command
    if command == "sensitivity":
        return "pareto" if "pareto" in configs else "optimise"
    return None


def _resumed(command, directory, manifest, values, fields=()):
    """The record of the interrupted run in ``directory`` (its ``manifest``), refusing any
    argument given beside ``resume`` (``values``: name -> value, None or ``()`` when not
    given): every setting comes from the record, as with ``--resume``."""
    from pathlib import Path

    given = [name for name, value in values.items() if value is not None and value != ()]
    if given:
        raise ConfigError(f"resume takes every setting from {Path(directory) / manifest}; "
                          f"drop {', '.join(given)}")
    return studies.check_record(directory, manifest, command, "; a finished run removes it",
                                fields)


def _with_execution(command, setup, executor, scheduler):
    """A resumed run's setup with the executor given beside ``resume`` (which may change it:
    no result depends on it)."""
    from ridecli.studies import execution

    return execution.resumed(setup, settings.execution_overrides(
        command, {"executor": executor, "scheduler": scheduler}))


def _written(directory, run, write):
    """``run(directory)``'s result, written by ``write(result, directory)`` when a directory
    is given, which is claimed (created, locked) for the run, as ``--out``."""
    if directory is None:
        return run(None)
    from ridecli.output import directories

    with directories.claimed(directory, "out") as claimed:
        result = run(claimed)
        write(result, claimed)
    return result


def _number_text(value):
    """A speed as exact text, ``40`` not ``40.0``: the run config's speeds are text."""
    text = repr(float(value))
    return text.removesuffix(".0")


def _speeds(speeds):
    """Speeds as the run config takes them: ``60``, ``"30:100:10"``, ``[40, 80]``, a numpy
    array or scalar [km/h]."""
    if speeds is None or isinstance(speeds, str):
        return speeds
    try:
        values = np.asarray(speeds, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(f"speeds={speeds!r:.60}: expected a number, a text such as "
                          "'30:100:10' or a sequence of numbers [km/h]") from None
    if values.ndim > 1:
        raise ConfigError(f"speeds: expected a number or a flat sequence of numbers [km/h], "
                          f"got an array of shape {values.shape}")
    return ",".join(_number_text(value) for value in values.ravel())


def load_vehicle(source=None, overrides=()):
    """A validated vehicle config.

    Parameters
    ----------
    source : path, mapping or None
        A vehicle YAML, a vehicle document, or None for the paper's truck.
    overrides : sequence of str
        ``dotted.path=value`` of the vehicle (``suspension.front.stiffness=380000``).

    Returns
    -------
    VehicleConfig
    """
    return _setup("simulate", {"vehicle": source, "road": None, "run": None}, {},
                  overrides).vehicle


def load_road(source=None, overrides=()):
    """A validated road config (source as :func:`load_vehicle`'s; None: ISO 8608 class C).

    Returns
    -------
    RoadConfig
    """
    return _setup("simulate", {"vehicle": None, "road": source, "run": None}, {},
                  [f"road.{text}" if not text.startswith("road.") else text
                   for text in _overrides(overrides)]).road


def simulate(vehicle=None, road=None, speeds=None, method=None, damping=None,
             realisations=None, seed=None, duration=None, transient=None, time_step=None,
             run=None, overrides=(), histories=False):
    """``ride simulate``: responses and constraints at each speed.

    Parameters
    ----------
    vehicle, road, run : path, mapping, loaded config or None
        None: the built-in paper truck, class C road and run settings.
    speeds : float, str or sequence, optional
        ``60``, ``"30:100:10"``, ``[40, 80]`` [km/h]; default 60.
    method : {"time", "frequency", "statlin"}, optional
    damping : {"nonlinear", "equivalent"}, optional
    realisations, seed : int, optional
    duration, transient, time_step : float, optional
        [s]
    overrides : sequence of str
        ``dotted.path=value`` of any config read.
    histories : bool
        Keep the time histories (time method): ``result.histories.to_frame()``.

    Returns
    -------
    SimulationResult
    """
    setup = _setup("simulate", {"vehicle": vehicle, "road": road, "run": run},
                   dict(speeds=speeds, duration=duration, transient=transient,
                        time_step=time_step, seed=seed, realisations=realisations,
                        method=method, damping=damping), overrides)
    return studies.simulate(setup, histories=histories)


def compare_damping(vehicle=None, road=None, speeds=None, realisations=None, seed=None,
                    duration=None, transient=None, time_step=None, equivalent_at=None,
                    reference=None, run=None, overrides=(), executor=None, scheduler=None):
    """``ride compare-damping``: nonlinear dampers against their linear equivalents.

    Parameters
    ----------
    speeds : optional
        As :func:`simulate`'s; default 30:100:10 km/h (8 realisations), as the command.
    equivalent_at : str or mapping, optional
        Stroke of the eq. (8) coefficients: ``"amplitude=0.01,frequency=1.5"`` or
        ``{"amplitude": 0.01, "frequency": 1.5}`` [m], [Hz].
    reference : path, optional
        CSV of measured seat aw (``speed [km/h]``, ``aw_seat [m/s^2]``).
    executor, scheduler : str, optional
        Where batches are evaluated (``--executor serial|processes|dask``, ``--scheduler
        ADDRESS``); the results do not depend on it.

    Returns
    -------
    ComparisonResult
    """
    setup = _setup("compare-damping", {"vehicle": vehicle, "road": road, "run": run},
                   dict(speeds=speeds, duration=duration, transient=transient,
                        time_step=time_step, seed=seed, realisations=realisations,
                        executor=executor, scheduler=scheduler),
                   overrides, run_defaults=studies.SWEEP_DEFAULTS)
    stroke = equivalent_at
    if isinstance(stroke, dict):
        stroke = ",".join(f"{key}={value}" for key, value in stroke.items())
    if stroke is not None:
        stroke = configuration.parse_stroke(stroke, "equivalent_at")
    return studies.compare_damping(setup, stroke, reference)


def sweep(vehicle=None, road=None, design=None, speeds=None, method=None, damping=None,
          realisations=None, seed=None, duration=None, transient=None, time_step=None,
          psd_speed=None, run=None, overrides=(), executor=None, scheduler=None):
    """``ride sweep``: the original design, and ``design`` (a vehicle YAML) if given, at every
    speed over the same roads (Table 4).

    Parameters
    ----------
    design : path, mapping, loaded config or a list of them, optional
        The compared design, e.g. a ``best-pso.yaml`` of ``ride optimise`` (``Optimized``), or
        several, each against the original (labelled by their file stems).
    psd_speed : float, optional
        Speed of the seat PSD [km/h].
    executor, scheduler : str, optional
        Where batches are evaluated (``--executor serial|processes|dask``, ``--scheduler
        ADDRESS``); the results do not depend on it.

    Returns
    -------
    SweepResult
    """
    setup = _setup("sweep", {"vehicle": vehicle, "road": road, "run": run},
                   dict(speeds=speeds, duration=duration, transient=transient,
                        time_step=time_step, seed=seed, realisations=realisations,
                        method=method, damping=damping, executor=executor,
                        scheduler=scheduler),
                   overrides, run_defaults=studies.SWEEP_DEFAULTS)
    return studies.sweep(setup, design, psd_speed)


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


def frf(vehicle=None, road=None, design=(), speed=None, damping=None, frequencies=None,
        overrides=()):
    """``ride frf``: transfer functions from the road (per metre of elevation under the front
    wheel, the rear delayed) to the seat acceleration (unweighted and Wk-weighted), each
    suspension's working space and each tyre's dynamic load, with the response PSDs at
    ``speed`` on ``road``, for the original and each compared design.

    Parameters
    ----------
    vehicle, road : path, mapping, loaded config or None
        As :func:`simulate`'s.
    design : path, mapping or sequence of them
        Compared designs (``--design``), e.g. a ``best-pso.yaml``; a file is labelled by its
        stem.
    speed : float, optional
        [km/h]; default 60.
    damping : {"equivalent", "nonlinear"}, optional
        The links' linear coefficients (default) or the nonlinear dampers linearised by
        statlin at ``speed`` on ``road``.
    frequencies : str or (float, float, int), optional
        ``"LOW:HIGH:POINTS"`` or ``(low, high, points)``: the log-spaced grid [Hz]; default
        0.1-80 Hz, 200 points.

    Returns
    -------
    FrequencyResponseResult
    """
    from pathlib import Path

    from ridecli.studies import frequency_response as study

    designs = [design] if isinstance(design, str | Path | dict) else list(design)
    if frequencies is not None:
        text = frequencies if isinstance(frequencies, str) else ":".join(map(str, frequencies))
        frequencies = study.parse_frequencies(text, "frequencies")
    setup = _setup("frf", {"vehicle": vehicle, "road": road, "run": None},
                   dict(speed=speed, damping=damping), overrides,
                   run_defaults=study.FRF_DEFAULTS)
    return study.frequency_response(setup, designs, frequencies)


def modes(vehicle=None, road=None, damping=None, speed=None, overrides=()):
    """``ride modes``: the undamped and damped natural modes of a vehicle.

    Parameters
    ----------
    vehicle, road : path, mapping, loaded config or None
        None: the built-in paper truck and class C road (the road matters to ``nonlinear``).
    damping : {"equivalent", "nonlinear"}, optional
        The links' damping coefficients (default), or statistical linearisation's at
        ``speed`` on the road.
    speed : float, optional
        Speed of the linearisation [km/h]; default 60.
    overrides : sequence of str
        ``dotted.path=value`` of the vehicle, road or run config.

    Returns
    -------
    ModesResult
    """
    from ridecli.studies import modes as study

    setup = _setup("modes", {"vehicle": vehicle, "road": road, "run": None},
                   dict(damping=damping, speed=speed), overrides,
                   run_defaults=study.RUN_DEFAULTS)
    return study.modes(setup)


def damper_fit(bench, law="power", velocity_unit="mm/s", v_bleed=None):
    """``ride damper fit``: a damper law fitted to force-velocity bench data by least squares,
    with 95 % confidence intervals from the Jacobian.

    Parameters
    ----------
    bench : path
        CSV with columns ``velocity [<unit>]`` and ``force [<unit>]``, velocity and force
        positive in extension (eq. 5's convention).
    law : {"power", "textbook", "linear"}
        Eq. (5) (c1, c2, c3), its textbook form (c, eta, n) or ``F = c v``.
    velocity_unit : {"mm/s", "m/s"}
        The unit the power laws' parameters are for.
    v_bleed : float, optional
        Bleed velocity in ``velocity_unit``; default 1 mm/s.

    Returns
    -------
    DamperFitResult
        ``parameters`` (value, standard error, interval), ``damper`` (the vehicle config's
        ``damper`` entry), ``rows`` (each point with its fitted force).
    """
    from ridecli.studies import damper as study

    return study.damper_fit(bench, law, velocity_unit, v_bleed)


def damper_plot(vehicle=None, max_velocity=None, overrides=()):
    """``ride damper plot``: every damper link's force-velocity law of a vehicle.

    Parameters
    ----------
    vehicle : path, mapping, loaded config or None
    max_velocity : float, optional
        Half-width of the velocity range [m/s]; default 1.

    Returns
    -------
    DamperPlotResult
        ``rows`` the force table (``link``, ``velocity`` [m/s], ``force`` [N]), ``dampers``
        each link's law, linear coefficient, bleed velocity and rebound/compression ratio.
    """
    from ridecli.studies import damper as study

    setup = studies.load_setup(vehicle, None, None, _overrides(overrides), study="damper plot")
    return study.damper_plot(setup, max_velocity)
