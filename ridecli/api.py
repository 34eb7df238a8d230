"""The Python API: the commands as functions with the CLI's defaults, returning typed results.

Every argument defaults to the built-in paper setup, as the command line does. A config is a
path to a YAML file, a mapping (a config document) or a config :func:`load_vehicle` /
:func:`load_road` returned; ``overrides`` are ``--set`` texts (``"road.class=B"``). Bad input
raises :class:`ridecli.errors.ConfigError` with the command line's one-line message.
"""

from __future__ import annotations

import copy
import os

import numpy as np

from ridecli import config as configuration
from ridecli import studies
from ridecli.errors import ConfigError


def _document(section, value):
    """(document, source) of a config given as None, a path, a mapping or a loaded config."""
    if value is None:
        return configuration.default_document(section), f"built-in {section} config"
    if isinstance(value, str | os.PathLike):
        return configuration.read_yaml(value), str(value)
    if isinstance(value, dict):
        return copy.deepcopy(value), f"{section} argument"
    if isinstance(value, configuration.MODELS[section]):
        return (value.model_dump(mode="json", by_alias=True, exclude_none=True),
                f"{section} argument")
    raise ConfigError(f"{section} argument: expected a path, a mapping or a loaded {section} "
                      f"config, got {type(value).__name__}")


def _load(section, value, overrides):
    """(validated config, resolved document) of a section with its overrides applied."""
    document, source = _document(section, value)
    mine = [override for override in overrides if override.section == section]
    for override in mine:
        configuration.apply_override(document, override)
    config = configuration.validate(section, document, source, mine)
    return config, config.model_dump(mode="json", by_alias=True, exclude_none=True)


def _setup(configs, run_options=(), options=(), overrides=(), run_defaults=None):
    """A :class:`ridecli.studies.Setup` as the commands build it.

    Parameters
    ----------
    configs : dict
        Section -> config (None, path, mapping or loaded config); its keys are the sections
        read.
    run_options : dict or sequence
        Run fields from keyword arguments, labelled as the command-line options.
    options : sequence of (label, section, path, value)
        Further fields of any section.
    overrides : sequence of str
        ``dotted.path=value``.
    run_defaults : dict, optional
        The command's defaults of the built-in run config.
    """
    parsed = []
    if configs.get("run") is None:
        parsed += [configuration.Override(f"default {key}", "run", (key,), value)
                   for key, value in (run_defaults or {}).items()]
    if isinstance(overrides, str):
        overrides = [overrides]
    parsed += [configuration.parse_override(text) for text in overrides]
    parsed += [configuration.Override(configuration.option_label(key, value), "run", (key,),
                                      value)
               for key, value in dict(run_options).items() if value is not None]
    parsed += [configuration.Override(label, section, tuple(path), value)
               for label, section, path, value in options if value is not None]
    for override in parsed:
        if override.section not in configs:
            raise ConfigError(f"{override.label}: this command reads no {override.section} "
                              f"config (it reads {', '.join(configs)})")
    loaded = {section: _load(section, value, parsed) for section, value in configs.items()}
    sources = {section: str(value) if isinstance(value, str | os.PathLike)
               else f"built-in {section} config" if value is None else f"{section} argument"
               for section, value in configs.items()}
    return studies.Setup(vehicle=loaded["vehicle"][0], road=loaded["road"][0],
                       run=loaded["run"][0],
                       documents={section: document for section, (_, document) in
                                  loaded.items()},
                       optimise=loaded["optimise"][0] if "optimise" in loaded else None,
                       sources=sources, overrides=tuple(parsed))


def _speeds(speeds):
    """Speeds as the run config takes them: ``60``, ``"30:100:10"``, ``[40, 80]`` [km/h]."""
    if isinstance(speeds, list | tuple | np.ndarray):
        return ",".join(f"{float(speed):g}" for speed in speeds)
    return speeds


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
    return _setup({"vehicle": source, "road": None, "run": None},
                  overrides=overrides).vehicle


def load_road(source=None, overrides=()):
    """A validated road config (source as :func:`load_vehicle`'s; None: ISO 8608 class C).

    Returns
    -------
    RoadConfig
    """
    return _setup({"vehicle": None, "road": source, "run": None},
                  overrides=[f"road.{text}" if not text.startswith("road.") else text
                             for text in ([overrides] if isinstance(overrides, str)
                                          else overrides)]).road


def simulate(vehicle=None, road=None, speeds=None, method=None, damping=None,
             realisations=None, seed=None, duration=None, transient=None, time_step=None,
             run=None, overrides=()):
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

    Returns
    -------
    SimulationResult
    """
    setup = _setup({"vehicle": vehicle, "road": road, "run": run},
                   dict(speeds=_speeds(speeds), duration=duration, transient=transient,
                        time_step=time_step, seed=seed, realisations=realisations,
                        method=method, damping=damping), overrides=overrides)
    return studies.simulate(setup)


def compare_damping(vehicle=None, road=None, speeds=None, realisations=None, seed=None,
                    duration=None, transient=None, time_step=None, equivalent_at=None,
                    reference=None, run=None, overrides=()):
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

    Returns
    -------
    ComparisonResult
    """
    setup = _setup({"vehicle": vehicle, "road": road, "run": run},
                   dict(speeds=_speeds(speeds), duration=duration, transient=transient,
                        time_step=time_step, seed=seed, realisations=realisations),
                   overrides=overrides, run_defaults=studies.SWEEP_DEFAULTS)
    stroke = equivalent_at
    if isinstance(stroke, dict):
        stroke = ",".join(f"{key}={value}" for key, value in stroke.items())
    if stroke is not None:
        stroke = configuration.parse_stroke(stroke, "equivalent_at")
    return studies.compare_damping(setup, stroke, reference)


def sweep(vehicle=None, road=None, design=None, speeds=None, method=None, damping=None,
          realisations=None, seed=None, duration=None, transient=None, time_step=None,
          psd_speed=None, run=None, overrides=()):
    """``ride sweep``: the original design, and ``design`` (a vehicle YAML) if given, at every
    speed over the same roads (Table 4).

    Parameters
    ----------
    design : path, optional
        The compared design, e.g. a ``best-pso.yaml`` of ``ride optimise``.
    psd_speed : float, optional
        Speed of the seat PSD [km/h].

    Returns
    -------
    SweepResult
    """
    setup = _setup({"vehicle": vehicle, "road": road, "run": run},
                   dict(speeds=_speeds(speeds), duration=duration, transient=transient,
                        time_step=time_step, seed=seed, realisations=realisations,
                        method=method, damping=damping),
                   overrides=overrides, run_defaults=studies.SWEEP_DEFAULTS)
    return studies.sweep(setup, design, psd_speed)


def _optimise_setup(config, vehicle, road, run, speeds=None, method=None, objective=None,
                    realisations=None, budget=None, final_realisations=None, workers=None,
                    seed=None, overrides=()):
    """The setup of ``ride optimise`` with its options as the command line labels them."""
    options = [
        (f"--speeds {speeds}", "optimise", ("objective", "speeds"), _speeds(speeds)),
        (f"--objective {objective}", "optimise", ("objective", "mode"), objective),
        (f"--method {method}", "optimise", ("objective", "method"), method),
        (f"--realisations {realisations}", "optimise", ("objective", "realisations"),
         realisations),
        (f"--budget {budget}", "optimise", ("budget",), budget),
        (f"--final-realisations {final_realisations}", "optimise", ("final_realisations",),
         final_realisations),
        (f"--workers {workers}", "optimise", ("workers",), workers),
        (f"--seed {seed}", "run", ("seed",), seed),
    ]
    return _setup({"vehicle": vehicle, "road": road, "run": run, "optimise": config},
                  options=options, overrides=overrides)


def optimise(algo="pso", budget=None, seed=None, config=None, vehicle=None, road=None,
             run=None, speeds=None, method=None, objective=None, realisations=None,
             final_realisations=None, workers=None, overrides=()):
    """``ride optimise``: eq. (22) over the optimise config's variables, each algorithm at the
    same budget, then the time-domain check of every best design.

    Parameters
    ----------
    algo : str or sequence of str
        ``pso``, ``cs``, ``direct``, ``ga``, ``de``, a comma list or ``all`` (the paper's four).
    budget : int, optional
        Model evaluations per algorithm; default 2000.
    config : path, mapping or None
        The optimise config; None: Table 2's bounds (``configs/optimise.yaml``).
    method, objective, realisations, final_realisations, workers, speeds : optional
        As ``ride optimise``'s ``--method`` (statlin or time), ``--objective`` (normalised or
        raw), ...

    Returns
    -------
    OptimiseResult
    """
    from ridecli.algorithms import ALGORITHMS, PAPER_ALGORITHMS
    from ridecli.studies import optimisation

    names = algo.split(",") if isinstance(algo, str) else list(algo)
    names = list(PAPER_ALGORITHMS) if names == ["all"] else list(dict.fromkeys(
        name.strip() for name in names))
    unknown = [name for name in names if name not in ALGORITHMS]
    if unknown or not names:
        raise ConfigError(f"algo {algo!r}: unknown algorithm {', '.join(unknown) or repr(algo)}; "
                          f"choose from {', '.join(ALGORITHMS)} or all")
    setup = _optimise_setup(config, vehicle, road, run, speeds, method, objective,
                            realisations, budget, final_realisations, workers, seed, overrides)
    return optimisation.optimise(setup, names)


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
        objective, constraints = self.problem.evaluate(np.atleast_2d(np.asarray(X, float)))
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
