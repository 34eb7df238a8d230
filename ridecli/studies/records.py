"""How evaluations become a result's records: response rows with standard errors, units and
descriptions, the constraints of a design, the measured road's notes."""

from __future__ import annotations

from dataclasses import replace

from ridecli import constraints as constraint_rules
from ridecli.comfort import comfort_band
from ridecli.responses import (
    description_of,
    unit_of,
)


def statistics_rows(evaluation, design=0, label=None):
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

def units_of_keys(keys, suffixes=("",)):
    """Unit of each response key and of its variants (``_se``, ...), each in that order, with
    the comfort band (a label) after the Wk-weighted value."""
    units = {}
    for key in keys:
        for suffix in suffixes:
            units[f"{key}{suffix}"] = "-" if suffix.startswith("_ratio") else unit_of(key)
        if key == "aw_seat_wk":
            units["comfort"] = None
    return units

def descriptions_of_keys(keys):
    """What each response key is, with the comfort band."""
    found = {key: description_of(key) for key in keys}
    if "aw_seat_wk" in found:
        found["comfort"] = "ISO 2631-1 Annex C comfort band of aw_seat_wk"
    return found

def statlin_records(evaluation, speeds_kmh):
    """Statistical linearisation's fixed point per speed and nonlinear link."""
    return [{"speed_kmh": speed, "link": name,
             "c_eq": float(evaluation.info["c_eq"][0, s, j]),
             "sigma_v": float(evaluation.info["sigma_v"][0, s, j])}
            for s, speed in enumerate(speeds_kmh)
            for j, name in enumerate(evaluation.info["nonlinear_links"])]

def swept(speeds_kmh, speed):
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
