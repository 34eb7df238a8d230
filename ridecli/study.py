"""The commands as library functions: each takes validated configs and returns a typed result
(:mod:`ridecli.results`)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ridecli import config as configuration
from ridecli import constraints as constraint_rules
from ridecli.budget import check_memory
from ridecli.comfort import comfort_band
from ridecli.errors import ConfigError
from ridecli.io import read_reference
from ridecli.problem import TERMS
from ridecli.responses import (
    description_of,
    evaluate,
    road_profiles,
    standard_error,
    time_profiles,
    unit_of,
)
from ridecli.results import (
    FALL_RATIO,
    ComparisonResult,
    SimulationResult,
    SweepResult,
    snake,
)
from ridecli.vehicle import with_equivalent_damping

#: The built-in run config of the commands that sweep speeds (compare-damping, sweep,
#: reproduce): the paper's speeds, and enough realisations for standard errors.
SWEEP_DEFAULTS = {"speeds": "30:100:10", "realisations": 8}


@dataclass
class Setup:
    """Validated configs of one run and their fully resolved documents."""

    vehicle: configuration.VehicleConfig
    road: configuration.RoadConfig
    run: configuration.RunConfig
    documents: dict
    optimise: configuration.OptimiseConfig | None = None
    #: How errors found after validation name each config: section -> file path or
    #: ``built-in <section> config``, and the overrides applied (``--set`` and options).
    sources: dict = field(default_factory=dict)
    overrides: tuple = ()

    def source_of(self, section, *path):
        """The label of the last override that set ``path`` of ``section`` (or a field inside
        it, or a mapping that holds it), else the section's file."""
        mine = [override for override in self.overrides if override.section == section]
        owner = configuration.setter(mine, tuple(path), inside=True)
        return owner.label if owner is not None else self.sources.get(section, f"{section} config")


def load_setup(vehicle=None, road=None, run=None, overrides=(), run_options=None,
               run_defaults=None, optimise=None, options=(), sections=("vehicle", "road", "run")):
    """Load the configs (files or built-in defaults) with ``--set`` overrides.

    Parameters
    ----------
    vehicle, road, run, optimise : path or None
    overrides : sequence of str
        ``dotted.path=value``.
    run_options : dict, optional
        Command-line run options (``speeds``, ``seed``, ...), applied as overrides of the run
        config; ``None`` values are left out.
    run_defaults : dict, optional
        A command's own defaults for the built-in run config (e.g. ``compare-damping`` runs
        30:100:10 km/h); not applied over a run file, and overridden by ``--set`` and options.
    options : sequence of (label, section, path, value)
        Further command-line options as overrides of any section (``None`` values left out).
    sections : tuple of str
        The sections to load (add ``"optimise"`` for ``ride optimise``).
    """
    parsed = []
    if run is None:
        for key, value in (run_defaults or {}).items():
            parsed.append(configuration.Override(f"default {key}", "run", (key,), value))
    parsed += [configuration.parse_override(text) for text in overrides]
    for key, value in (run_options or {}).items():
        if value is not None:
            label = configuration.option_label(key, value)
            parsed.append(configuration.Override(label, "run", (key,), value))
    for label, section, path, value in options:
        if value is not None:
            parsed.append(configuration.Override(label, section, tuple(path), value))
    for override in parsed:
        if override.section not in sections:  # it would be silently ignored
            raise ConfigError(f"{override.label}: this command reads no {override.section} "
                              f"config (it reads {', '.join(sections)})")
    files = {"vehicle": vehicle, "road": road, "run": run, "optimise": optimise}
    loaded = {section: configuration.load(section, files[section], parsed)
              for section in sections}
    return Setup(
        vehicle=loaded["vehicle"][0],
        road=loaded["road"][0],
        run=loaded["run"][0],
        documents={section: document for section, (_, document) in loaded.items()},
        optimise=loaded["optimise"][0] if "optimise" in loaded else None,
        sources={section: str(files[section]) if files[section] is not None
                 else f"built-in {section} config" for section in sections},
        overrides=tuple(parsed),
    )


def check_record(directory, name, command, hint="", fields=()):
    """Refuse the record ``name`` of ``directory`` unless it has the shape a ``ride command``
    run writes (a mapping with its command, a ``config`` mapping and each of ``fields``, name
    -> type, of its type) and this ride's version wrote it: resuming another version's run
    would mix two versions' results (a checkpoint carries the version too).

    Raises
    ------
    ConfigError
        Nothing readable, the wrong shape or another version; one line naming the file.
    """
    from pathlib import Path

    from ridecli import __version__
    from ridecli.io import read_json

    path = Path(directory) / name
    try:
        record = read_json(path)
    except ConfigError:
        raise ConfigError(f"{directory}: nothing to resume (no readable {name}{hint})") from None
    if (not isinstance(record, dict) or record.get("command") != command
            or not isinstance(record.get("config"), dict)):
        raise ConfigError(f"{path}: not the record of a ride {command} run")
    for field_name, kind in fields:
        if not isinstance(record.get(field_name), kind):
            raise ConfigError(f"{path}: [{field_name}] expected {kind.__name__}, got "
                              f"{record.get(field_name)!r:.60}")
    if record.get("ride_version") != __version__:
        raise ConfigError(f"{path}: [ride_version] expected {__version__} (this ride), got "
                          f"{record.get('ride_version')!r:.40}; start a new run")
    return record


def check_checkpoint_folder(directory):
    """Before an optimisation into ``directory``: its checkpoint folder, if there is one, must
    be a directory (a file of that name ended the run in a NotADirectoryError traceback)."""
    from pathlib import Path

    from ridecli.optimisation import CHECKPOINTS

    folder = Path(directory) / CHECKPOINTS
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"--out {directory}: {folder} is not a directory (the run keeps its "
                          "checkpoints there); move it away or choose another --out")


def load_resolved(documents, source, sections=("vehicle", "road", "run")):
    """A Setup from the resolved documents an earlier run recorded (``run.json``)."""
    if not isinstance(documents, dict):
        raise ConfigError(f"{source}: [config] expected a mapping of the configs, got "
                          f"{type(documents).__name__}")
    missing = [section for section in sections if section not in documents]
    if missing:
        raise ConfigError(f"{source}: [config -> {missing[0]}] expected the resolved "
                          f"{missing[0]} config, got nothing")
    models = {section: configuration.validate(section, document, f"{source}: {section}")
              for section, document in documents.items()}
    return Setup(vehicle=models["vehicle"], road=models["road"], run=models["run"],
                 documents=documents, optimise=models.get("optimise"),
                 sources={section: f"{source}: {section}" for section in documents})


def _statistics_rows(evaluation, design=0, label=None):
    """One row per speed: mean of each response and, with realisations, its standard error
    (and the design's ``label`` first, when given)."""
    rows = []
    several = evaluation.info.get("realisations", 1) > 1
    for s, speed in enumerate(evaluation.speeds_kmh):
        row = {} if label is None else {"design": label}
        row["speed_kmh"] = speed
        for key in evaluation.keys:
            row[key] = float(evaluation.mean(key)[design, s])
            if several:
                row[f"{key}_se"] = float(evaluation.standard_error(key)[design, s])
            if key == "aw_seat_wk":
                row["comfort"] = comfort_band(row[key])
        rows.append(row)
    return rows


def _units(keys, suffixes=("",)):
    """Unit of each response key and of its variants (``_se``, ...), each in that order, with
    the comfort band (a label) after the Wk-weighted value."""
    units = {}
    for key in keys:
        for suffix in suffixes:
            units[f"{key}{suffix}"] = "-" if suffix.startswith("_ratio") else unit_of(key)
        if key == "aw_seat_wk":
            units["comfort"] = None
    return units


def _descriptions(keys):
    """What each response key is, with the comfort band."""
    found = {key: description_of(key) for key in keys}
    if "aw_seat_wk" in found:
        found["comfort"] = "ISO 2631-1 Annex C comfort band of aw_seat_wk"
    return found


def _statlin_records(evaluation, speeds_kmh):
    """Statistical linearisation's fixed point per speed and nonlinear link."""
    return [{"speed_kmh": speed, "link": name,
             "c_eq": float(evaluation.info["c_eq"][0, s, j]),
             "sigma_v": float(evaluation.info["sigma_v"][0, s, j])}
            for s, speed in enumerate(speeds_kmh)
            for j, name in enumerate(evaluation.info["nonlinear_links"])]


def _swept(speeds_kmh, speed):
    """The run's speed equal to ``speed`` (to rounding), or None [km/h]."""
    return next((s for s in speeds_kmh if abs(s - speed) <= 1e-6 * max(1.0, speed)), None)


def design_constraints(vehicle_config, vehicle, dtl_by_axle, speeds_kmh, dtl_errors=None,
                       roads=None):
    """Eqs. (24)-(26) for one design as output: records of the name (``constraint``), value,
    standard error, limits, margin and verdict (see :mod:`ridecli.constraints`)."""
    found = constraint_rules.design_constraints(vehicle, vehicle_config.constraints,
                                                dtl_by_axle, speeds_kmh, dtl_errors, roads)
    return [{"constraint": c.name, **c.as_dict()} for c in found]


def one_measured_road(setup, settings, notes):
    """The run settings with one realisation when the road is measured (``road.method``
    file): repeating one profile N times is one realisation, not N, and gives no standard
    error. Appends a note saying so when more were asked for."""
    if setup.road.method == "file" and settings.realisations > 1:
        notes.append(f"road.method file: a measured road is one realisation; the "
                     f"{settings.realisations} realisations asked for would repeat the same "
                     "profile, so the values are of that one road, without standard errors")
        return replace(settings, realisations=1)
    return settings


def simulate(setup):
    """``ride simulate``: responses of one vehicle at the run's speeds.

    Returns
    -------
    SimulationResult
        ``rows`` one per speed, ``constraints``; with method statlin also the converged damper
        coefficients.
    """
    vehicle = configuration.to_vehicle(setup.vehicle)
    road = configuration.to_road(setup.road)
    notes = []
    if setup.run.realisations > 1 and setup.run.method != "time":
        notes.append(f"method {setup.run.method} is deterministic: realisations "
                     f"({setup.run.realisations}) apply to the time method only")
    settings = configuration.to_run(setup.run)
    if setup.run.method == "time":
        settings = one_measured_road(setup, settings, notes)
    derived = None
    if setup.run.equivalent_at is not None:
        stroke = setup.run.equivalent_at
        vehicle, derived = with_equivalent_damping(vehicle, stroke.amplitude, stroke.frequency)
    evaluation = evaluate([vehicle], road, settings, dx=setup.road.dx, length=setup.road.length)
    rows = _statistics_rows(evaluation)
    realisations = evaluation.info.get("realisations", 1)
    units = {"speed_kmh": "km/h",
             **_units(evaluation.keys, ("", "_se") if realisations > 1 else ("",))}
    speeds_kmh = [row["speed_kmh"] for row in rows]
    dtl_keys = [key for key in evaluation.keys if key.startswith("dtl_")]
    dtl = {key[4:]: evaluation.mean(key)[0] for key in dtl_keys}
    errors = roads = None
    if setup.run.method == "time":  # eq. (26) sampled over the roads: with its errors
        roads = evaluation.info["realisations"]
        errors = {key[4:]: evaluation.standard_error(key)[0] for key in dtl_keys}
        if roads == 1 and setup.road.method != "file":  # a measured road: noted above
            notes.append("one road realisation: the time-domain constraints (eq. 26) have no "
                         "standard error, their verdicts say so; use --realisations 8 or more")
    constraints = design_constraints(setup.vehicle, vehicle, dtl, speeds_kmh, errors, roads)
    if any(c["verdict"] == "uncertain" for c in constraints):
        notes.append(f"uncertain: within {constraint_rules.UNCERTAIN_WITHIN:g} standard errors "
                     "of the limit over these roads; more realisations narrow the error")
    statlin = "c_eq" in evaluation.info
    return SimulationResult(
        config=setup.documents, seed=setup.run.seed, units=units, rows=rows, notes=notes,
        method=setup.run.method, damping=setup.run.damping, realisations=realisations,
        descriptions=_descriptions(evaluation.keys), constraints=constraints,
        equivalent_damping=None if derived is None else [
            {"link": link, "damping": value} for link, value in derived.items()],
        statlin=_statlin_records(evaluation, speeds_kmh) if statlin else None,
        statlin_iterations=evaluation.info["iterations"] if statlin else None,
    )


def road_profile(setup):
    """``ride road``: the profile the simulator drives over, as (distance [m], elevation [m]).

    Without ``road.length`` the profile is as long as the run's fastest speed and duration
    need: then, with the same seed, it is the profile realisation 0 of ``ride simulate`` uses.
    """
    road = configuration.to_road(setup.road)
    settings = configuration.to_run(setup.run)
    dx = setup.road.dx
    if setup.road.length is None:
        vehicle = configuration.to_vehicle(setup.vehicle)
        elevation = time_profiles([vehicle], road, replace(settings, realisations=1), dx)[0]
    else:
        elevation = road_profiles(road, setup.road.length, dx, setup.run.seed, 1)[0]
    check_memory("the road's CSV export", float(elevation.size) * ROAD_EXPORT_BYTES,
                 f"{elevation.size:.3g} points x {ROAD_EXPORT_BYTES} bytes of rows and text",
                 "export a shorter road (--length) or a coarser one (--dx)")
    distance = np.arange(elevation.size) * dx
    return distance, elevation


#: Memory one exported road point costs ``ride road`` (a row dict and its CSV text): 358 bytes
#: measured with tracemalloc, rounded up.
ROAD_EXPORT_BYTES = 512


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
        match = _swept(speeds_kmh, speed)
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
        Measured seat aw against speed (see :func:`ridecli.io.read_reference`).

    Returns
    -------
    ComparisonResult
        ``rows`` one per speed x model (key ``model``), the damping coefficients of every
        linear model and, with a reference, its rows (model ``reference``) and each model's
        RMS deviation.
    """
    vehicle = configuration.to_vehicle(setup.vehicle)
    road = configuration.to_road(setup.road)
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
    profiles = time_profiles([vehicle], road, settings, setup.road.dx, setup.road.length)
    linear = evaluate([vehicle, eq8_vehicle], road, replace(settings, damping="equivalent"),
                      profiles=profiles)
    statlin = evaluate([vehicle], road, replace(settings, method="statlin"))
    exact = evaluate([vehicle], road, replace(settings, method="frequency",
                                              damping="equivalent"))
    nonlinear = evaluate([vehicle], road, settings, profiles=profiles)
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
             **_units(keys, ("", "_se", "_ratio", "_ratio_se"))}
    descriptions = _descriptions(keys)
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
    from ridecli import plots
    from ridecli.dampers import equivalent_coefficient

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


#: Highest frequency of the seat PSD a sweep reports: the paper weighting's upper band edge.
PSD_LIMIT = 80.0  # [Hz]

#: Table 4's quantities: f1..f5 by response key (spec section 7), eq. (22)'s terms; a sweep
#: shows those the vehicle has (the quarter car has no rear axle: f1, f2, f4).
TABLE4_TERMS = {term: key for term, (key, _) in TERMS.items()}


def fall_ratio(original, optimised):
    """Fall ratio ``(original - optimised) / original * 100`` per speed and its average over
    the speeds, with paired standard errors.

    Realisation ``i`` of both designs drives the same road at every speed, so the errors come
    from the paired residuals (delta method, as :func:`paired_ratio`); the average's error
    averages each realisation's residuals over the speeds first, which keeps the correlation
    between speeds that share a road.

    Parameters
    ----------
    original, optimised : ndarray (S, R) or (S, 1)

    Returns
    -------
    dict
        ``ratio`` (S,), ``ratio_se`` (S,), ``average``, ``average_se`` [%]; errors NaN for R = 1.
    """
    ratio, error = paired_ratio(optimised, original)
    residual = (optimised - ratio[:, None] * original) / np.mean(original, axis=1)[:, None]
    average_error = standard_error(np.mean(residual, axis=0))
    return {"ratio": 100 * (1 - ratio), "ratio_se": 100 * error,
            "average": float(np.mean(100 * (1 - ratio))), "average_se": float(100 * average_error)}


def _psd_speed(speeds_kmh, chosen):
    """The speed of the PSD panel: the chosen one (must be swept), else 60 km/h if swept,
    else the middle one."""
    if chosen is not None:
        match = _swept(speeds_kmh, chosen)
        if match is None:
            raise ConfigError(f"--psd-speed {chosen:g}: not among the swept speeds "
                              f"({', '.join(f'{s:g}' for s in speeds_kmh)})")
        return match
    return 60.0 if 60.0 in speeds_kmh else speeds_kmh[len(speeds_kmh) // 2]


def sweep(setup, design=None, psd_speed=None):
    """``ride sweep``: the original design, and optionally a compared one, at every speed over
    the same roads; the paper's Table 4.

    Parameters
    ----------
    setup : Setup
    design : path, optional
        A vehicle YAML of the compared ("Optimized") design, e.g. ``best-pso.yaml``; it must
        have the original's bodies and links.
    psd_speed : float, optional
        Speed of the seat-acceleration PSD [km/h].

    Returns
    -------
    SweepResult
        Per-design response ``rows`` (as ``simulate``'s, key ``design``), Table 4 and the PSD
        of each design at ``psd_speed``.
    """
    vehicles = [configuration.to_vehicle(setup.vehicle)]
    labels = ["Original"]
    if design is not None:
        compared, compared_document = configuration.load("vehicle", design)
        vehicles.append(configuration.to_vehicle(compared))
        labels.append("Optimized")
        def topology(vehicle):
            return ([(body.name, body.pitch_inertia is None) for body in vehicle.bodies],
                    [link.name for link in vehicle.links])

        if topology(vehicles[0]) != topology(vehicles[1]):
            raise ConfigError(f"{design}: the design's bodies and links differ from the "
                              "original's; Table 4 compares two designs of one vehicle")
    road = configuration.to_road(setup.road)
    settings = configuration.to_run(setup.run)
    notes = []
    if settings.method == "time":
        settings = one_measured_road(setup, settings, notes)
    evaluation = evaluate(vehicles, road, settings, dx=setup.road.dx, length=setup.road.length,
                          spectra=True)
    speeds_kmh = evaluation.speeds_kmh
    chosen = _psd_speed(speeds_kmh, psd_speed)
    realisations = evaluation.info.get("realisations", 1)
    shown_terms = {term: key for term, key in TABLE4_TERMS.items() if key in evaluation.keys}
    left_out = [f"{term} {key}" for term, key in TABLE4_TERMS.items() if term not in shown_terms]
    if left_out:
        notes.append(f"Table 4 leaves out {', '.join(left_out)}: the vehicle has no such "
                     "response")
    table, averages = [], []
    for term, key in shown_terms.items():
        samples = evaluation.samples[key]
        quantity = {"term": term, "response": key}
        for d, label in enumerate(labels):
            means, errors = samples[d].mean(axis=1), standard_error(samples[d])
            table += [{**quantity, "row": label, "speed_kmh": speed, "value": float(value),
                       "standard_error": float(error) if realisations > 1 else None,
                       "unit": unit_of(key)}
                      for speed, value, error in zip(speeds_kmh, means, errors, strict=True)]
        if design is not None:
            fall = fall_ratio(samples[0], samples[1])
            table += [{**quantity, "row": FALL_RATIO, "speed_kmh": speed, "value": float(value),
                       "standard_error": float(error), "unit": "%"}
                      for speed, value, error in zip(speeds_kmh, fall["ratio"], fall["ratio_se"],
                                                     strict=True)]
            averages.append({**quantity, "average": fall["average"],
                             "standard_error": fall["average_se"]})
    s = speeds_kmh.index(chosen)
    shown = evaluation.info["psd_frequency"] <= PSD_LIMIT
    frequency = evaluation.info["psd_frequency"][shown]
    seat = {snake(label): evaluation.info["seat_psd"][d, s][:, shown].mean(axis=0)
            for d, label in enumerate(labels)}
    config = dict(setup.documents)
    if design is not None:
        config["design"] = compared_document
    suffixes = ("", "_se") if realisations > 1 else ("",)
    return SweepResult(
        config=config, seed=setup.run.seed, notes=notes,
        units={"design": None, "speed_kmh": "km/h", **_units(evaluation.keys, suffixes)},
        rows=[row for d, label in enumerate(labels)
              for row in _statistics_rows(evaluation, d, label)],
        method=setup.run.method, damping=setup.run.damping, realisations=realisations,
        descriptions=_descriptions(evaluation.keys), table4=table, table4_average=averages,
        psd_speed_kmh=chosen,
        psd=[{"frequency": float(f), **{key: float(values[i]) for key, values in seat.items()}}
             for i, f in enumerate(frequency)],
        design_file=None if design is None else str(design),
    )
