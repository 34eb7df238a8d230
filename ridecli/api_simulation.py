"""The Python API of the simulations: the configs loaded, ``simulate``, ``compare_damping``,
``sweep`` (re-exported by :mod:`ridecli.api`)."""

from __future__ import annotations

from ridecli import config as configuration
from ridecli import studies
from ridecli.api_setup import (
    _overrides,
    _setup,
)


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
