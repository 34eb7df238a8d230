"""``ride sweep``: the original (and compared designs) at every speed, the paper's Table 4 and
Figure 10."""

from __future__ import annotations

import numpy as np

from ridecli import config as configuration
from ridecli.errors import ConfigError
from ridecli.responses import (
    standard_error,
    unit_of,
)
from ridecli.studies import speed_tasks
from ridecli.studies.comparison import paired_ratio
from ridecli.studies.designs import at_stroke
from ridecli.studies.events import stationary_road
from ridecli.studies.problem import TERMS
from ridecli.studies.records import (
    descriptions_of_keys,
    one_measured_road,
    statistics_rows,
    swept,
    units_of_keys,
)
from ridecli.studies.results import (
    FALL_RATIO,
    SweepResult,
    snake,
)
from ridecli.studies.sweep_designs import compared_designs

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
        match = swept(speeds_kmh, chosen)
        if match is None:
            raise ConfigError(f"--psd-speed {chosen:g}: not among the swept speeds "
                              f"({', '.join(f'{s:g}' for s in speeds_kmh)})")
        return match
    return 60.0 if 60.0 in speeds_kmh else speeds_kmh[len(speeds_kmh) // 2]

def sweep(setup, design=None, psd_speed=None, executor=None):
    """``ride sweep``: the original design, and optionally compared ones, at every speed over
    the same roads; the paper's Table 4.

    Parameters
    ----------
    setup : Setup
    design : path, mapping, config or a list of them, optional
        Vehicle YAMLs of the compared designs, e.g. ``best-pso.yaml``; each must have the
        original's bodies and links. One design is labelled ``Optimized`` (Table 4's row),
        several by their file stems (``best-pso``; ``Design k`` when the stems do not give
        distinct keys).
    psd_speed : float, optional
        Speed of the seat-acceleration PSD [km/h].
    executor : object, optional
        Spreads the time method's speeds instead of the run config's executor
        (:func:`ridecli.studies.speed_tasks.evaluate_all`); the values do not change.

    Returns
    -------
    SweepResult
        Per-design response ``rows`` (as ``simulate``'s, key ``design``), Table 4 with each
        compared design's fall ratios and their paired errors against the original, and the
        PSD of each design at ``psd_speed``.
    """
    original = configuration.to_vehicle(setup.vehicle)
    compared = compared_designs(original, design, setup.run.damping)
    vehicles = at_stroke([original, *(entry.vehicle for entry in compared)],
                         setup.run.equivalent_at)
    labels = ["Original", *(entry.label for entry in compared)]
    road = stationary_road(setup)
    settings = configuration.to_run(setup.run)
    notes = []
    if settings.method == "time":
        settings = one_measured_road(setup, settings, notes)
    (evaluation,) = speed_tasks.evaluate_all(setup, [(vehicles, settings, {
        "dx": setup.road.dx, "length": setup.road.length, "spectra": True})], road, executor)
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
            table += [{**quantity, "design": label, "row": label, "speed_kmh": speed,
                       "value": float(value),
                       "standard_error": float(error) if realisations > 1 else None,
                       "unit": unit_of(key)}
                      for speed, value, error in zip(speeds_kmh, means, errors, strict=True)]
            if d == 0:
                continue
            # each compared design against the original over the same roads (paired)
            fall = fall_ratio(samples[0], samples[d])
            table += [{**quantity, "design": label, "row": FALL_RATIO, "speed_kmh": speed,
                       "value": float(value), "standard_error": float(error), "unit": "%"}
                      for speed, value, error in zip(speeds_kmh, fall["ratio"], fall["ratio_se"],
                                                     strict=True)]
            averages.append({**quantity, "design": label, "average": fall["average"],
                             "standard_error": fall["average_se"]})
    s = speeds_kmh.index(chosen)
    shown = evaluation.info["psd_frequency"] <= PSD_LIMIT
    frequency = evaluation.info["psd_frequency"][shown]
    seat = {snake(label): evaluation.info["seat_psd"][d, s][:, shown].mean(axis=0)
            for d, label in enumerate(labels)}
    config = dict(setup.documents)
    if len(compared) == 1:
        config["design"] = compared[0].document
    elif compared:
        config["designs"] = {entry.label: entry.document for entry in compared}
    suffixes = ("", "_se") if realisations > 1 else ("",)
    return SweepResult(
        config=config, seed=setup.run.seed, notes=notes,
        units={"design": None, "speed_kmh": "km/h", **units_of_keys(evaluation.keys, suffixes)},
        rows=[row for d, label in enumerate(labels)
              for row in statistics_rows(evaluation, d, label)],
        method=setup.run.method, damping=setup.run.damping, realisations=realisations,
        descriptions=descriptions_of_keys(evaluation.keys), table4=table, table4_average=averages,
        psd_speed_kmh=chosen,
        psd=[{"frequency": float(f), **{key: float(values[i]) for key, values in seat.items()}}
             for i, f in enumerate(frequency)],
        design_file=compared[0].file if len(compared) == 1 else None,
        compared_designs=[{"design": entry.label, "file": entry.file}
                          for entry in compared] or None,
    )
