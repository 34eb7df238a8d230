"""Discrete events and time histories in ``ride simulate``: the checks of an event run, the
size of its histories, and the shock measures of ISO 2631-1:1997 clause 6.3."""

from __future__ import annotations

from ridecli import budget
from ridecli.comfort import MTVV_RATIO_LIMIT, VDV_RATIO_LIMIT
from ridecli.errors import ConfigError
from ridecli.events import EventRoad
from ridecli.histories import (
    HISTORY_LIMIT,
    HistorySet,
    series_count,
    shock_measures,
)
from ridecli.solvers.batch import build_batch


def check_event_run(setup, road, vehicle, settings):
    """Refuse what an event road cannot be simulated with: a frequency method, several
    realisations of a deterministic road, an event outside the recorded time at a speed."""
    if not isinstance(road, EventRoad):
        return
    if setup.run.method != "time":
        raise ConfigError(f"{setup.source_of('run', 'method')}: [method] a discrete road "
                          f"event (road.method event) is simulated by the time method only "
                          f"(frequency and statlin need a stationary random road), got "
                          f"{setup.run.method}")
    if road.deterministic and setup.run.realisations > 1:
        raise ConfigError(f"{setup.source_of('run', 'realisations')}: [realisations] an event "
                          f"road without a random base is one road: expected 1, got "
                          f"{setup.run.realisations} (add road.base for random roads)")
    lead = road.placed(vehicle).lead
    source = setup.source_of("road", "event", "start")
    for speed in settings.speeds:
        meets = road.start / speed
        leaves = (road.end() + lead) / speed
        if meets < settings.transient:
            raise ConfigError(
                f"{source}: [event -> start] at {speed * 3.6:g} km/h the front wheel meets "
                f"the event at {meets:.3g} s, inside the discarded transient "
                f"(run.transient {settings.transient:g} s): expected a start of at least "
                f"{settings.transient * speed:.4g} m or a shorter run.transient, got "
                f"{road.start:g} m")
        if leaves > settings.duration:
            raise ConfigError(
                f"{source}: [event -> start] at {speed * 3.6:g} km/h the last wheel leaves "
                f"the event at {leaves:.3g} s, after the run ends (run.duration "
                f"{settings.duration:g} s): expected a start of at most "
                f"{settings.duration * speed - road.length - lead:.4g} m or a longer "
                f"run.duration, got {road.start:g} m")


#: Peak memory of a run that keeps its histories, in units of the histories' size: the
#: kernel's record, the named series, the columns and the archive; 2.2 measured with
#: tracemalloc (the truck at 8 speeds, 63 MB of histories), rounded up.
HISTORY_COPIES = 4


def check_history_size(vehicle, settings, why):
    """Refuse histories (as float64 columns) beyond :data:`ridecli.histories.HISTORY_LIMIT`
    or the memory budget, before the run; ``why`` names what asked for them."""
    batch = build_batch([vehicle], settings.speeds[:1], settings.damping)
    samples = settings.time_settings.steps - settings.time_settings.skipped
    runs = settings.speeds.size * settings.realisations
    size = 8.0 * series_count(batch) * samples * runs
    if size > HISTORY_LIMIT:
        raise ConfigError(
            f"{why}: the time histories would take {size / 2**20:.0f} MiB ({runs} runs x "
            f"{samples} samples x {series_count(batch)} series x 8 bytes), more than the "
            f"{HISTORY_LIMIT / 2**20:.0f} MiB limit: shorten run.duration, raise "
            f"run.time_step, or use fewer speeds or run.realisations")
    budget.check_memory(
        "the time histories", HISTORY_COPIES * size,
        f"{budget.size_text(size)} of series x {HISTORY_COPIES} while made and written",
        "shorten run.duration, raise run.time_step, or use fewer speeds or run.realisations")


def history_set(evaluation, settings):
    """The :class:`~ridecli.histories.HistorySet` of a time evaluation of one design."""
    series = {key: value[0] for key, value in evaluation.info["histories"].items()}
    info = evaluation.info
    return HistorySet(series, info["history_units"], evaluation.speeds_kmh, settings.transient,
                      1.0 / settings.time_step, info["history_static"])


def shock_records(evaluation, histories):
    """One record per speed and realisation: ISO 2631-1:1997 clause 6.3's measures, peaks
    and the tyres' lift-off.

    Returns
    -------
    list of dict
        Keys and units :func:`ridecli.studies.results.shock_units`.
    """
    measures = shock_measures(histories.series, histories.sample_rate)
    duration = histories.shape[2] / histories.sample_rate  # T of VDV / (aw T^(1/4)), clause 6.3.3
    samples = evaluation.samples
    records = []
    for s, speed in enumerate(evaluation.speeds_kmh):
        for r in range(histories.shape[1]):
            aw = float(samples["aw_seat_wk"][0, s, r])
            vdv = float(samples["vdv"][0, s, r])
            mtvv = float(measures["mtvv"][s, r])
            # the ratios of clause 6.3.3; undefined (null) without motion, aw = 0
            mtvv_ratio = mtvv / aw if aw > 0 else None
            vdv_ratio = vdv / (aw * duration**0.25) if aw > 0 else None
            lifted = float(samples["lift_off"][0, s, r])
            record = {
                "speed_kmh": speed, "realisation": r, "duration": duration,
                "aw_seat_wk": aw, "mtvv": mtvv, "vdv": vdv, "mtvv_ratio": mtvv_ratio,
                "mtvv_ratio_exceeded": None if mtvv_ratio is None
                else mtvv_ratio > MTVV_RATIO_LIMIT,
                "vdv_ratio": vdv_ratio,
                "vdv_ratio_exceeded": None if vdv_ratio is None else vdv_ratio > VDV_RATIO_LIMIT,
                "peak_seat_acceleration": float(measures["peak_seat_acceleration"][s, r]),
                "peak_seat_acceleration_wk": float(measures["peak_seat_acceleration_wk"][s, r]),
            }
            for key, value in measures.items():
                if key.startswith("peak_travel_"):
                    record[key] = float(value[s, r])
            record["lift_off"] = lifted > 0.0
            record["lift_off_time"] = lifted * duration
            records.append(record)
    return records
