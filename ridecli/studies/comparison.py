"""``ride compare-damping``: nonlinear dampers against their linear equivalents per speed (the
paper's Figure 7)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ridecli import config as configuration
from ridecli.comfort import comfort_band
from ridecli.errors import ConfigError
from ridecli.output.storage import read_reference
from ridecli.responses import (
    evaluate,
    frozen_profiles,
    standard_error,
)
from ridecli.studies import speed_tasks
from ridecli.studies.events import stationary_road
from ridecli.studies.records import (
    descriptions_of_keys,
    one_measured_road,
    swept,
    units_of_keys,
)
from ridecli.studies.results import (
    ComparisonResult,
    snake,
)
from ridecli.vehicle import with_equivalent_damping

#: The damper models ``compare-damping`` evaluates, in output order, and what each one is.
DAMPER_MODELS = {
    "nonlinear": "eq. (5) power-law dampers, time domain (RK4) over the run's road realisations",
    "equivalent": "the links' linear coefficients (Table 1), time domain over the same roads",
    "equivalent-exact": "the links' linear coefficients (Table 1), exact frequency-domain "
                        "solution",
    "equivalent-eq8": "eq. (8) coefficients of the eq. (5) curves at the stated stroke, time "
                      "domain over the same roads",
    "statlin": "statistical linearisation of the eq. (5) dampers (frequency domain)",
}

def paired_ratio(model, baseline):
    """Ratio of means ``mean(model) / mean(baseline)`` and its paired standard error.

    Samples of one realisation index share a road, so the error comes from the paired
    residuals ``d_i = a_i - r b_i`` (delta method): ``SE = std(d) / (sqrt(R) mean(b))``. A
    deterministic model (one sample) is broadcast; its ratio then carries the baseline's
    sampling error only.

    Parameters
    ----------
    model : ndarray (S, R) or (S, 1)
    baseline : ndarray (S, R)

    Returns
    -------
    ratio, standard_error : ndarray (S,)
        NaN where the baseline mean is zero or a value is missing; the error is NaN for R = 1.
    """
    model, baseline = np.broadcast_arrays(model, baseline)
    count = baseline.shape[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.mean(baseline, axis=1)
        ratio = np.mean(model, axis=1) / np.where(scale != 0, scale, np.nan)
        if count < 2:
            return ratio, np.full_like(ratio, np.nan)
        error = standard_error(model - ratio[:, None] * baseline) / np.abs(scale)
    return ratio, error

def _single(evaluation, design):
    """Samples (S, R) of one design of an evaluation, by response key."""
    return {key: values[design] for key, values in evaluation.samples.items()}

def _reference_rows(reference, entries, speeds_kmh, rows):
    """Match reference speeds to the compared ones; rows and each model's RMS deviation."""
    found = []
    for number, speed, value in entries:
        match = swept(speeds_kmh, speed)
        if match is None:
            raise ConfigError(
                f"{reference}: row {number}: speed {speed:g} km/h is not among the compared "
                f"speeds ({', '.join(f'{s:g}' for s in speeds_kmh)}); include it in --speeds")
        found.append({"speed_kmh": match, "model": "reference", "aw_seat": value})
    deviation = {}
    for model in DAMPER_MODELS:
        by_speed = {row["speed_kmh"]: row["aw_seat"] for row in rows if row["model"] == model}
        errors = [by_speed[row["speed_kmh"]] - row["aw_seat"] for row in found]
        deviation[model] = float(np.sqrt(np.mean(np.square(errors))))
    return found, deviation

def compare_damping(setup, stroke=None, reference=None):
    """``ride compare-damping``: nonlinear dampers against their linear equivalents (Figure 7).

    Every time-domain model drives over the same road realisations (common random numbers), so
    each model's ratio to the nonlinear value has a paired standard error.

    Parameters
    ----------
    setup : Setup
        The run config's method and damping are not used: every model runs.
    stroke : StrokeConfig, optional
        Stroke of the eq. (8) coefficients; default ``run.equivalent_at``, else
        :data:`ridecli.config.DEFAULT_STROKE`.
    reference : path, optional
        Measured seat aw against speed (see :func:`ridecli.output.storage.read_reference`).

    Returns
    -------
    ComparisonResult
        ``rows`` one per speed x model (key ``model``), the damping coefficients of every
        linear model and, with a reference, its rows (model ``reference``) and each model's
        RMS deviation.
    """
    vehicle = configuration.to_vehicle(setup.vehicle)
    road = stationary_road(setup)
    settings = replace(configuration.to_run(setup.run), method="time", damping="nonlinear")
    road_notes = []
    settings = one_measured_road(setup, settings, road_notes)
    if stroke is None:
        stroke = setup.run.equivalent_at or configuration.StrokeConfig(
            **configuration.DEFAULT_STROKE)
    entries = read_reference(reference) if reference is not None else None
    eq8_vehicle, eq8_coefficients = with_equivalent_damping(
        vehicle, stroke.amplitude, stroke.frequency)
    dampers = list(eq8_coefficients)
    profiles = frozen_profiles([vehicle], road, settings, setup.road.dx, setup.road.length)
    linear, nonlinear = speed_tasks.evaluate_all(setup, [
        ([vehicle, eq8_vehicle], replace(settings, damping="equivalent"), {"profiles": profiles}),
        ([vehicle], settings, {"profiles": profiles})], road)
    statlin = evaluate([vehicle], road, replace(settings, method="statlin"))
    exact = evaluate([vehicle], road, replace(settings, method="frequency",
                                              damping="equivalent"))
    samples = {
        "nonlinear": _single(nonlinear, 0),
        "equivalent": _single(linear, 0),
        "equivalent-exact": _single(exact, 0),
        "equivalent-eq8": _single(linear, 1),
        "statlin": _single(statlin, 0),
    }
    table1 = {link.name: link.damping for link in vehicle.links if link.name in dampers}
    statlin_c = {}  # link name -> c_eq per speed; a linear law is its own linearisation
    for link in vehicle.links:
        if link.name in dampers:
            constant = float(link.damper.gaussian_linearisation(1.0)[0])
            statlin_c[link.name] = [constant] * settings.speeds.size
    sigma_v = {}  # link name -> RMS damper velocity per speed [m/s], from statlin
    for j, name in enumerate(statlin.info.get("nonlinear_links", [])):
        statlin_c[name] = [float(c) for c in statlin.info["c_eq"][0, :, j]]
        sigma_v[name] = [float(v) for v in statlin.info["sigma_v"][0, :, j]]
    coefficients = {"equivalent": table1, "equivalent-exact": table1,
                    "equivalent-eq8": eq8_coefficients}
    keys = nonlinear.keys
    speeds_kmh = nonlinear.speeds_kmh
    ratios = {model: {key: paired_ratio(values[key], samples["nonlinear"][key])
                      for key in keys} for model, values in samples.items()}
    columns = {name: f"c_eq_{snake(name)}" for name in dampers}
    rows = []
    for s, speed in enumerate(speeds_kmh):
        for model, values in samples.items():
            row = {"speed_kmh": speed, "model": model}
            for key in keys:
                row[key] = float(np.mean(values[key][s]))
                count = values[key].shape[1]
                if count > 1:
                    row[f"{key}_se"] = float(standard_error(values[key][s]))
                row[f"{key}_ratio"] = float(ratios[model][key][0][s])
                row[f"{key}_ratio_se"] = float(ratios[model][key][1][s])
                if key == "aw_seat_wk":
                    row["comfort"] = comfort_band(row[key])
            for name in dampers:
                if model == "statlin":
                    value = statlin_c[name][s]
                else:
                    value = coefficients.get(model, {}).get(name)
                row[columns[name]] = None if value is None else float(value)
            rows.append(row)
    units = {"speed_kmh": "km/h", "model": None,
             **units_of_keys(keys, ("", "_se", "_ratio", "_ratio_se"))}
    descriptions = descriptions_of_keys(keys)
    for name in dampers:
        units[columns[name]] = "N s/m"
        descriptions[columns[name]] = f"damping coefficient of {name} in the linear model"
    notes = list(road_notes)
    if not dampers:
        notes.append("the vehicle has no nonlinear dampers: every model is the linear one")
    if setup.run.method != "time":
        notes.append(f"run.method {setup.run.method} is not used: compare-damping runs every "
                     "model")
    if settings.realisations < 2 and not road_notes:
        notes.append("one realisation: no standard errors" + (
            "" if setup.road.method == "file" else "; use --realisations 8 or more"))
    deviation = None
    if entries is not None:
        found, rms = _reference_rows(reference, entries, speeds_kmh, rows)
        deviation = [{"model": model, "rms_deviation": value} for model, value in rms.items()]
        rows = sorted(rows + found, key=lambda row: row["speed_kmh"])  # stable
    return ComparisonResult(
        config=setup.documents, seed=setup.run.seed, units=units, rows=rows, notes=notes,
        realisations=settings.realisations,
        stroke={"amplitude": stroke.amplitude, "frequency": stroke.frequency},
        models=[{"model": model, "description": text} for model, text in DAMPER_MODELS.items()],
        descriptions=descriptions,
        dampers=[{"link": name, "column": columns[name], "equivalent": table1[name],
                  "equivalent_eq8": eq8_coefficients[name]} for name in dampers],
        statlin=[{"speed_kmh": speed, "link": name, "c_eq": statlin_c[name][s],
                  "sigma_v": sigma_v[name][s] if name in sigma_v else None}
                 for s, speed in enumerate(speeds_kmh) for name in dampers],
        reference_file=None if reference is None else str(reference),
        reference_deviation=deviation,
    )

def compare_damping_figures(setup, result):
    """The figures of a :class:`ComparisonResult`: file name -> PNG bytes."""
    from ridecli.dampers import equivalent_coefficient
    from ridecli.output import plots

    vehicle = configuration.to_vehicle(setup.vehicle)
    amplitude, frequency = result.stroke["amplitude"], result.stroke["frequency"]
    by_link = {damper["link"]: damper for damper in result.dampers}
    sigma = [record["sigma_v"] for record in result.statlin if record["sigma_v"] is not None]
    velocity_limit = max(0.1, 2.5 * max(sigma, default=0.0))
    amplitudes = np.geomspace(min(5e-4, amplitude), max(0.05, amplitude), 48)
    dampers, curves = [], []
    for link in vehicle.links:
        if link.damper is None:
            continue
        dampers.append({"name": link.name, "law": link.damper, "lines": {
            "linear coefficient (Table 1)": by_link[link.name]["equivalent"],
            f"eq. (8) at {amplitude * 1e3:g} mm, {frequency:g} Hz":
                by_link[link.name]["equivalent_eq8"],
            "statlin c_eq (each speed)": [record["c_eq"] for record in result.statlin
                                          if record["link"] == link.name],
        }})
        curves.append({"name": link.name, "amplitude": amplitudes, "table": link.damping,
                       "c_e": np.array([equivalent_coefficient(link.damper, x, frequency)
                                        for x in amplitudes])})
    figures = {"aw-vs-speed.png": plots.aw_against_speed(result)}
    if dampers:
        figures["damper-curves.png"] = plots.damper_curves(dampers, velocity_limit)
        figures["equivalent-coefficient.png"] = plots.equivalent_coefficient(
            curves, amplitude, frequency)
    return figures
