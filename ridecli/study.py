"""The commands as library functions: each takes validated configs and returns a document."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli import config as configuration
from ridecli import constraints as constraint_rules
from ridecli.comfort import comfort_band
from ridecli.io import provenance
from ridecli.responses import description_of, evaluate, road_profiles, unit_of
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch
from ridecli.vehicle import with_equivalent_damping


@dataclass
class Setup:
    """Validated configs of one run and their fully resolved documents."""

    vehicle: configuration.VehicleConfig
    road: configuration.RoadConfig
    run: configuration.RunConfig
    documents: dict


def load_setup(vehicle=None, road=None, run=None, overrides=(), run_options=None):
    """Load the three configs (files or built-in defaults) with ``--set`` overrides.

    Parameters
    ----------
    vehicle, road, run : path or None
    overrides : sequence of str
        ``dotted.path=value``.
    run_options : dict, optional
        Command-line run options (``speeds``, ``seed``, ...), applied as overrides of the run
        config; ``None`` values are left out.
    """
    parsed = [configuration.parse_override(text) for text in overrides]
    for key, value in (run_options or {}).items():
        if value is not None:
            label = f"--{key.replace('_', '-')} {value}"
            parsed.append(configuration.Override(label, "run", (key,), value))
    loaded = {}
    for section, path in (("vehicle", vehicle), ("road", road), ("run", run)):
        loaded[section] = configuration.load(section, path, parsed)
    return Setup(
        vehicle=loaded["vehicle"][0],
        road=loaded["road"][0],
        run=loaded["run"][0],
        documents={section: document for section, (_, document) in loaded.items()},
    )


def _statistics_rows(evaluation, design=0):
    """One row per speed: mean of each response and, with realisations, its standard error."""
    speeds_kmh = evaluation.speeds * 3.6
    rows = []
    for s, speed in enumerate(speeds_kmh):
        row = {"speed_kmh": float(round(speed, 9))}
        for key in evaluation.keys:
            row[key] = float(evaluation.mean(key)[design, s])
            if key == "aw_seat_wk":
                row["comfort"] = comfort_band(row[key])
        if evaluation.info.get("realisations", 1) > 1:
            for key in evaluation.keys:
                row[f"{key}_se"] = float(evaluation.standard_error(key)[design, s])
        rows.append(row)
    return rows


def design_constraints(vehicle_config, dtl_by_axle, speeds_kmh):
    """Eqs. (24)-(26) for one design: name -> value, limits, margin (empty where the vehicle
    lacks a front and rear suspension)."""
    limits = vehicle_config.constraints
    suspension, loads = vehicle_config.suspension, vehicle_config.static_load
    found = []
    if {"front", "rear"} <= set(suspension) and {"front", "rear"} <= set(loads):
        found += constraint_rules.static_constraints(
            suspension["front"].stiffness, suspension["rear"].stiffness,
            loads["front"], loads["rear"], vehicle_config.gravity, limits)
    found += constraint_rules.tyre_load_constraints(dtl_by_axle, speeds_kmh, limits.dtl_max)
    return {c.name: c.as_dict() for c in found}


def simulate(setup):
    """``ride simulate``: responses of one vehicle at the run's speeds.

    Returns
    -------
    dict
        The output document: provenance, ``units``, ``rows`` (one per speed) and
        ``constraints``; with method statlin also the converged damper coefficients.
    """
    vehicle = configuration.to_vehicle(setup.vehicle)
    road = configuration.to_road(setup.road)
    settings = configuration.to_run(setup.run)
    derived = None
    if setup.run.equivalent_at is not None:
        stroke = setup.run.equivalent_at
        vehicle, derived = with_equivalent_damping(vehicle, stroke.amplitude, stroke.frequency)
    evaluation = evaluate([vehicle], road, settings, dx=setup.road.dx, length=setup.road.length)
    rows = _statistics_rows(evaluation)
    units = {"speed_kmh": "km/h"}
    for key in evaluation.keys:
        units[key] = unit_of(key)
        if key == "aw_seat_wk":
            units["comfort"] = "ISO 2631-1 band"
    speeds_kmh = [row["speed_kmh"] for row in rows]
    dtl = {key[4:]: evaluation.mean(key)[0] for key in evaluation.keys if key.startswith("dtl_")}
    document = provenance("simulate", setup.documents, setup.run.seed)
    document.update(
        method=setup.run.method,
        damping=setup.run.damping,
        realisations=evaluation.info.get("realisations", 1),
        units=units,
        descriptions={key: description_of(key) for key in evaluation.keys},
        rows=rows,
        constraints=design_constraints(setup.vehicle, dtl, speeds_kmh),
    )
    if setup.run.realisations > 1 and setup.run.method != "time":
        document["notes"] = [f"method {setup.run.method} is deterministic: realisations "
                             f"({setup.run.realisations}) apply to the time method only"]
    if derived is not None:
        document["equivalent_damping [N s/m]"] = derived
    if "c_eq" in evaluation.info:
        document["statlin"] = {
            "iterations": evaluation.info["iterations"],
            "links": evaluation.info["nonlinear_links"],
            "c_eq [N s/m]": evaluation.info["c_eq"][0].tolist(),
            "sigma_v [m/s]": evaluation.info["sigma_v"][0].tolist(),
        }
    return document


def road_profile(setup):
    """``ride road``: the profile the simulator drives over, as (distance [m], elevation [m]).

    Without ``road.length`` the profile is as long as the run's fastest speed and duration
    need: then, with the same seed, it is the profile realisation 0 of ``ride simulate`` uses.
    """
    road = configuration.to_road(setup.road)
    settings = configuration.to_run(setup.run)
    length = setup.road.length
    if length is None:
        vehicle = configuration.to_vehicle(setup.vehicle)
        batch = build_batch([vehicle], settings.speeds, settings.damping)
        length = time_solver.required_length(
            batch, time_solver.TimeSettings(settings.duration, settings.transient,
                                            settings.time_step))
    dx = setup.road.dx
    elevation = road_profiles(road, length, dx, setup.run.seed, 1)[0]
    distance = np.arange(elevation.size) * dx
    return distance, elevation
