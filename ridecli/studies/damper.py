"""``ride damper fit`` and ``ride damper plot``: a damper law fitted to bench data, and the
laws of a vehicle drawn."""

from __future__ import annotations

import math

import numpy as np

from ridecli import config as configuration
from ridecli.damper_data import read_force_velocity
from ridecli.damper_fitting import LAWS, confidence_band, fit_law
from ridecli.errors import ConfigError
from ridecli.studies.damper_results import FIT_UNITS, DamperFitResult, DamperPlotResult

#: Velocity units of the fitted power laws, as the vehicle config names them: units in 1 m/s.
VELOCITY_SCALES = {"mm/s": 1e3, "m/s": 1.0}

#: Default bleed velocity [m/s]: the vehicle config's default, 1 mm/s (spec section 3).
DEFAULT_BLEED = 1e-3

#: Velocities of the fitted curve and its confidence band (``curve``), over the data's range.
CURVE_POINTS = 201

#: Stroke of the equivalent coefficient reported with a fit (docs/model.md): 5 mm at 1.5 Hz.
STROKE = configuration.DEFAULT_STROKE


def _fragment(fit, velocity_unit, bleed_in_unit):
    """The fitted law as a vehicle config's ``damper`` entry."""
    entry = {"law": fit.law.name, **{name: float(value) for name, value in zip(
        fit.law.parameters, fit.values, strict=True)}}
    if fit.law.name != "linear":
        entry.update(v_bleed=bleed_in_unit, velocity_unit=velocity_unit)
    return entry


def _accepted(entry, source):
    """The numeric law of a ``damper`` entry, validated as the vehicle config validates it
    (substituted into the built-in truck's front suspension), so that what is printed is what
    a vehicle file accepts."""
    document = configuration.default_document("vehicle")
    document["suspension"]["front"]["damper"] = entry
    try:
        vehicle, _ = configuration.load("vehicle", document)
    except ConfigError as error:
        raise ConfigError(f"{source}: the fitted law is not a valid damper law ({error})"
                          ) from None
    return configuration.to_damper(vehicle.suspension["front"].damper)


def damper_fit(bench, law="power", velocity_unit="mm/s", v_bleed=None, confidence=0.95):
    """``ride damper fit``: eq. (5) (or another law) fitted to force-velocity bench data by
    least squares, with confidence intervals.

    Parameters
    ----------
    bench : path
        CSV with columns ``velocity [<unit>]`` and ``force [<unit>]`` (eq. 5's sign
        convention: velocity and force positive in extension), see
        :func:`ridecli.damper_data.read_force_velocity`.
    law : str
        ``power`` (eq. 5: c1, c2, c3), ``textbook`` (c, eta, n) or ``linear`` (c).
    velocity_unit : str
        ``mm/s`` (the paper's) or ``m/s``: the unit the power laws' parameters are for.
    v_bleed : float, optional
        Bleed velocity of the power laws, in ``velocity_unit``. Default: 1 mm/s.
    confidence : float
        Level of the confidence intervals [-].

    Returns
    -------
    DamperFitResult
    """
    if law not in LAWS:
        raise ConfigError(f"--law {law}: expected one of {', '.join(LAWS)}")
    if velocity_unit not in VELOCITY_SCALES:
        raise ConfigError(f"--velocity-unit {velocity_unit}: expected one of "
                          f"{', '.join(VELOCITY_SCALES)}")
    scale = VELOCITY_SCALES[velocity_unit]
    bleed_in_unit = DEFAULT_BLEED * scale if v_bleed is None else v_bleed
    if isinstance(bleed_in_unit, bool) or not (
            isinstance(bleed_in_unit, int | float) and math.isfinite(bleed_in_unit)
            and bleed_in_unit >= 0):
        raise ConfigError(f"--v-bleed {v_bleed}: expected a non-negative number of "
                          f"{velocity_unit}")
    if not 0 < confidence < 1:
        raise ConfigError(f"confidence {confidence}: expected a level between 0 and 1")
    velocity, force = read_force_velocity(bench)
    if law != "linear":  # the power laws are fitted to the points outside the bleed region
        outside = [int(np.sum(velocity * sign > bleed_in_unit / scale)) for sign in (1, -1)]
        sides = [int(np.sum(velocity * sign > 0)) for sign in (1, -1)]
        if min(outside) < 2 and min(sides) > 0:  # a missing side is fit_law's to name
            raise ConfigError(f"--v-bleed {bleed_in_unit:g} {velocity_unit}: expected a bleed "
                              f"velocity below {bench}'s data (the law is linear inside it), "
                              f"got {outside[0]} rebound and {outside[1]} compression points "
                              "above it; at least 2 each")
    fit = fit_law(velocity, force, law, scale, bleed_in_unit / scale, confidence,
                  source=str(bench))
    entry = _fragment(fit, velocity_unit, float(bleed_in_unit))
    damper = _accepted(entry, bench)
    from ridecli.dampers import equivalent_coefficient

    summary = {"law": law, "velocity_unit": velocity_unit if law != "linear" else "m/s",
               "v_bleed": float(bleed_in_unit) if law != "linear" else 0.0,
               "points": int(velocity.size), "degrees_of_freedom": fit.degrees_of_freedom,
               "confidence": confidence, "t_quantile": fit.t_quantile,
               "residual_sd": fit.residual_sd, "r_squared": fit.r_squared,
               "equivalent_eq8": equivalent_coefficient(damper, STROKE["amplitude"],
                                                        STROKE["frequency"]),
               "eq8_amplitude": STROKE["amplitude"], "eq8_frequency": STROKE["frequency"]}
    if law != "linear":
        summary["rebound_compression_ratio"] = float(damper.rebound_compression_ratio())
    notes = [f"{name} ended on a bound of the law's validity (spec section 3): its interval "
             "does not hold; the data may not follow this law" for name in fit.at_bound]
    units = fit.law.units(velocity_unit)
    parameters = [{"parameter": name, "value": float(value), "standard_error": float(error),
                   "lower": float(low), "upper": float(high), "unit": unit,
                   "description": text}
                  for name, value, error, low, high, unit, text in zip(
                      fit.law.parameters, fit.values, fit.standard_errors, fit.lower,
                      fit.upper, units, fit.law.descriptions, strict=True)]
    rows = [{"velocity": float(v), "force": float(f), "fitted": float(g),
             "residual": float(r)}
            for v, f, g, r in zip(velocity, force, fit.fitted, fit.residuals, strict=True)]
    reach = float(np.max(np.abs(velocity)))
    grid = np.linspace(-reach, reach, CURVE_POINTS)
    curve = [{"velocity": float(v), "force": float(f), "force_lower": float(low),
              "force_upper": float(high)}
             for v, f, low, high in zip(grid, *confidence_band(fit, grid, scale,
                                                              bleed_in_unit / scale),
                                        strict=True)]
    return DamperFitResult(config={}, seed=0, units=dict(FIT_UNITS), rows=rows, notes=notes,
                           bench_file=str(bench), parameters=parameters, fit=summary,
                           damper=entry, curve=curve)


def damper_yaml(result):
    """``damper.yaml``: the fitted law as a vehicle-config fragment to paste under a link."""
    fit = result.fit
    header = (f"ride damper fit {result.bench_file} --law {fit['law']}\n"
              f"{fit['points']} points, residual SD {fit['residual_sd']:.4g} N\n"
              "paste under a link of a vehicle config (e.g. suspension.front), in place of\n"
              "its damper; the link's equivalent linear coefficient by eq. (8) at "
              f"{fit['eq8_amplitude'] * 1e3:g} mm,\n"
              f"{fit['eq8_frequency']:g} Hz is {fit['equivalent_eq8']:.0f} N s/m (its "
              "damping, for --damping equivalent)")
    return configuration.yaml_text({"damper": result.damper}, header)


#: Half-width of the velocity axis of ``ride damper plot`` by default [m/s]: a bench test's
#: range, above the 0.3-0.7 m/s RMS of class C roads.
PLOT_VELOCITY = 1.0

#: Velocities of the force table: on the whole range, and near zero per bleed region.
_RANGE_POINTS, _BLEED_POINTS, _BLEED_SPAN = 101, 41, 5.0


def _law_name(link):
    """The ``law`` of a link's config: its damper's, ``linear`` for its damping alone."""
    return link.damper.law if link.damper is not None else "linear"


def damper_plot(setup, max_velocity=None):
    """``ride damper plot``: the force-velocity law of every link with a damper law (both
    sides, the bleed region), or, for a vehicle without one, of every damped link.

    Parameters
    ----------
    setup : Setup
        Its vehicle.
    max_velocity : float, optional
        Half-width of the velocity range [m/s]. Default: :data:`PLOT_VELOCITY`.

    Returns
    -------
    DamperPlotResult
        ``rows``: one per link and velocity (``link``, ``velocity`` [m/s], ``force`` [N]).
    """
    from ridecli.dampers import LinearDamper

    limit = PLOT_VELOCITY if max_velocity is None else max_velocity
    if isinstance(limit, bool) or not (isinstance(limit, int | float) and math.isfinite(limit)
                                       and 0 < limit <= 100):
        raise ConfigError(f"--max-velocity {max_velocity}: expected a velocity in (0, 100] m/s")
    vehicle = configuration.to_vehicle(setup.vehicle)
    named = list(setup.vehicle.named_links())
    chosen = [(link, config) for link, (_, _, config) in zip(vehicle.links, named, strict=True)
              if config.damper is not None]
    notes = []
    if not chosen:
        chosen = [(link, config) for link, (_, _, config) in zip(vehicle.links, named,
                                                                 strict=True)
                  if config.damping > 0]
        notes.append("the vehicle has no damper law: drawn are its linear dampers")
    if not chosen:
        raise ConfigError(f"{setup.sources.get('vehicle', 'vehicle config')}: no link has a "
                          "damper (a damper law or damping > 0) to draw")
    rows, dampers = [], []
    for link, config in chosen:
        law = link.damper if link.damper is not None else LinearDamper(link.damping)
        bleed = float(getattr(law, "v_bleed", 0.0))
        velocity = np.linspace(-limit, limit, _RANGE_POINTS)
        if 0 < bleed < limit:
            velocity = np.union1d(velocity, np.linspace(-_BLEED_SPAN * bleed,
                                                        _BLEED_SPAN * bleed, _BLEED_POINTS))
        rows += [{"link": link.name, "velocity": float(v), "force": float(f)}
                 for v, f in zip(velocity, law.force(velocity), strict=True)]
        ratio = getattr(law, "rebound_compression_ratio", None)
        dampers.append({"link": link.name, "law": _law_name(config),
                        "damping": float(link.damping), "v_bleed": bleed if bleed > 0 else None,
                        "rebound_compression_ratio": float(ratio()) if ratio else None})
    return DamperPlotResult(config={"vehicle": setup.documents["vehicle"]}, seed=setup.run.seed,
                            units={"link": None, "velocity": "m/s", "force": "N"}, rows=rows,
                            notes=notes, dampers=dampers)


def write_fit(result, out):
    """``fit.csv`` (a row per parameter: value, standard error, interval, unit), ``fit.json``,
    ``fit.png`` (data against the fit, the residuals) and ``damper.yaml`` of a fit."""
    from ridecli.output import damper_plots, directories, storage
    from ridecli.studies.damper_results import PARAMETER_COLUMNS

    directories.commit(out, "damper-fit", {
        "fit.csv": storage.csv_text(result.parameters, PARAMETER_COLUMNS),
        "fit.json": storage.json_text(result.to_dict()),
        "fit.png": damper_plots.fit_png(result),
        "damper.yaml": damper_yaml(result)})


def write_plot(result, out):
    """``dampers.csv`` (the force table, ``link,velocity [m/s],force [N]``), ``dampers.json``
    and ``dampers.png`` of a :class:`DamperPlotResult`."""
    from ridecli.output import damper_plots, directories, storage
    from ridecli.studies.results import csv_columns

    directories.commit(out, "damper-plot", {
        "dampers.csv": storage.csv_text(result.rows, csv_columns(result.units)),
        "dampers.json": storage.json_text(result.to_dict()),
        "dampers.png": damper_plots.laws_png(result)})
