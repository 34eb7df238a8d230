"""The response keys: the unit and the description of each (``aw_seat``, ``sws_front``, ...),
for output documents and reports."""

from __future__ import annotations

#: Units of every response key; working-space keys follow the suspension names.
UNITS = {
    "aw_seat": "m/s^2",
    "aw_seat_wk": "m/s^2",
    "seat_rms": "m/s^2",
    "vdv": "m/s^1.75",
    "crest_factor": "-",
    "sws": "mm",
    "dtl": "-",
    "lift_off": "-",
}

#: What each response is, for output documents and reports.
DESCRIPTIONS = {
    "aw_seat": "f1: seat acceleration, paper weighting 0.5-80 Hz (eqs. 15-17)",
    "aw_seat_wk": "seat acceleration, ISO 2631-1 Wk weighting",
    "seat_rms": "unweighted seat acceleration RMS",
    "vdv": "vibration dose value of the Wk-weighted seat acceleration (ISO 2631-1 6.3.2)",
    "crest_factor": "peak / RMS of the Wk-weighted seat acceleration (time method only)",
    "sws": "suspension working space RMS about static equilibrium (eqs. 20-21)",
    "sws_mean": "mean suspension deflection from the asymmetric dampers (extension positive)",
    "dtl": "RMS dynamic tyre load / static wheel load (eqs. 18-19)",
    "lift_off": "fraction of time a tyre leaves the road (time) or Gaussian estimate, worst tyre",
}


def unit_of(key):
    """Unit of a response key, e.g. ``sws_front`` -> ``mm``."""
    if key in UNITS:
        return UNITS[key]
    return UNITS[key.split("_", 1)[0]]


def description_of(key):
    """What a response key is, e.g. ``dtl_rear`` -> the dynamic tyre load's description."""
    if key in DESCRIPTIONS:
        return DESCRIPTIONS[key]
    kind, _, where = key.partition("_")
    if where.endswith("_mean"):
        return f"{DESCRIPTIONS[kind + '_mean']}, {where[: -len('_mean')]}"
    return f"{DESCRIPTIONS[kind]}, {where}"
