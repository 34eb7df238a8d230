"""``ride simulate`` and ``ride road``: responses and constraints per speed; the road profile a run
drives over."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ridecli import config as configuration
from ridecli import constraints as constraint_rules
from ridecli.budget import check_memory
from ridecli.errors import ConfigError
from ridecli.events import EventRoad
from ridecli.responses import (
    evaluate,
    road_profiles,
    time_profiles,
)
from ridecli.studies import events
from ridecli.studies.records import (
    descriptions_of_keys,
    design_constraints,
    one_measured_road,
    statistics_rows,
    statlin_records,
    units_of_keys,
)
from ridecli.studies.results import (
    SimulationResult,
)
from ridecli.vehicle import with_equivalent_damping


def simulate(setup, histories=False):
    """``ride simulate``: responses of one vehicle at the run's speeds.

    Parameters
    ----------
    setup : Setup
    histories : bool
        Keep the time histories (time method), ``result.histories``; an event road
        (``road.method: event``) records them anyway for its shock measures.

    Returns
    -------
    SimulationResult
        ``rows`` one per speed, ``constraints``; with method statlin also the converged damper
        coefficients; with histories ``shocks`` (ISO 2631-1 clause 6.3) per speed and road.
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
    if histories and setup.run.method != "time":
        raise ConfigError(f"--save-histories: time histories are the time method's, got "
                          f"method {setup.run.method} from {setup.source_of('run', 'method')}")
    events.check_event_run(setup, road, vehicle, settings)
    event = isinstance(road, EventRoad)
    record = histories or event
    if record:
        events.check_history_size(vehicle, settings, "--save-histories" if histories else
                                  f"{setup.source_of('road', 'method')}: road.method event")
    derived = None
    if setup.run.equivalent_at is not None:
        stroke = setup.run.equivalent_at
        vehicle, derived = with_equivalent_damping(vehicle, stroke.amplitude, stroke.frequency)
    evaluation = evaluate([vehicle], road, settings, dx=setup.road.dx, length=setup.road.length,
                          histories=record)
    rows = statistics_rows(evaluation)
    realisations = evaluation.info.get("realisations", 1)
    units = {"speed_kmh": "km/h",
             **units_of_keys(evaluation.keys, ("", "_se") if realisations > 1 else ("",))}
    speeds_kmh = [row["speed_kmh"] for row in rows]
    dtl_keys = [key for key in evaluation.keys if key.startswith("dtl_")]
    dtl = {key[4:]: evaluation.mean(key)[0] for key in dtl_keys}
    errors = roads = None
    if setup.run.method == "time":  # eq. (26) sampled over the roads: with its errors
        roads = evaluation.info["realisations"]
        errors = {key[4:]: evaluation.standard_error(key)[0] for key in dtl_keys}
        deterministic = setup.road.method == "file" or (event and road.deterministic)
        if roads == 1 and not deterministic:  # a measured road: noted above
            notes.append("one road realisation: the time-domain constraints (eq. 26) have no "
                         "standard error, their verdicts say so; use --realisations 8 or more")
    constraints = design_constraints(setup.vehicle, vehicle, dtl, speeds_kmh, errors, roads)
    if any(c["verdict"] == "uncertain" for c in constraints):
        notes.append(f"uncertain: within {constraint_rules.UNCERTAIN_WITHIN:g} standard errors "
                     "of the limit over these roads; more realisations narrow the error")
    statlin = "c_eq" in evaluation.info
    kept = events.history_set(evaluation, settings) if record else None
    shocks = events.shock_records(evaluation, kept) if record else None
    lifted = events.lift_off_note(shocks, kept) if record else None
    if lifted is not None:
        notes.append(lifted)
    return SimulationResult(
        config=setup.documents, seed=setup.run.seed, units=units, rows=rows, notes=notes,
        method=setup.run.method, damping=setup.run.damping, realisations=realisations,
        descriptions=descriptions_of_keys(evaluation.keys), constraints=constraints,
        equivalent_damping=None if derived is None else [
            {"link": link, "damping": value} for link, value in derived.items()],
        statlin=statlin_records(evaluation, speeds_kmh) if statlin else None,
        statlin_iterations=evaluation.info["iterations"] if statlin else None,
        shocks=shocks, histories=kept if histories else None,
    )

#: Memory one exported road point costs ``ride road`` (a row dict and its CSV text): 358 bytes
#: measured with tracemalloc, rounded up.
ROAD_EXPORT_BYTES = 512

def road_profile(setup):
    """``ride road``: the profile the simulator drives over, as (distance [m], elevation [m]).

    Without ``road.length`` the profile is as long as the run's fastest speed and duration
    need: then, with the same seed, it is the profile realisation 0 of ``ride simulate`` uses.
    """
    road = configuration.to_road(setup.road)
    settings = configuration.to_run(setup.run)
    dx = setup.road.dx
    if isinstance(road, EventRoad):  # where ride simulate's front wheel meets it
        road = road.placed(configuration.to_vehicle(setup.vehicle))
    if setup.road.length is None:
        vehicle = configuration.to_vehicle(setup.vehicle)
        elevation = time_profiles([vehicle], road, replace(settings, realisations=1), dx)[0]
    else:
        elevation = road_profiles(road, setup.road.length, dx, setup.run.seed, 1)[0]
    events.check_event_export(setup, road, (elevation.size - 1) * dx)  # the whole event
    check_memory("the road's CSV export", float(elevation.size) * ROAD_EXPORT_BYTES,
                 f"{elevation.size:.3g} points x {ROAD_EXPORT_BYTES} bytes of rows and text",
                 "export a shorter road (--length) or a coarser one (--dx)")
    distance = np.arange(elevation.size) * dx
    return distance, elevation
