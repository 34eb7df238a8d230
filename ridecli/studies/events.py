"""Discrete events and time histories in ``ride simulate``: the checks of an event run, the
size of its histories, and the shock measures of ISO 2631-1:1997 clause 6.3."""

from __future__ import annotations

import numpy as np

from ridecli import budget
from ridecli import config as configuration
from ridecli.comfort import MTVV_RATIO_LIMIT, RUNNING_RMS_TIME, VDV_RATIO_LIMIT
from ridecli.errors import ConfigError
from ridecli.events import EventRoad
from ridecli.histories import (
    HISTORY_LIMIT,
    HistorySet,
    series_count,
    shock_measures,
)
from ridecli.solvers.batch import build_batch

#: Fewest RK4 steps of ``run.time_step`` in the time a wheel takes to cross an event: the
#: quarter car over a 10 cm half-sine bump at 120 km/h, met at 8 places within one step,
#: against solve_ivp: peak travel and peak seat acceleration within 1.1 % at 6 steps, 0.38 %
#: at 10, 0.05 % at 20; 9.5 % low at 1.5 steps (the shipped bump at 120 km/h has 15 steps).
EVENT_STEPS = 10


def settling_time(vehicle):
    """Time the response needs after the last wheel leaves an event before the run may end:
    the 1 s window of MTVV (ISO 2631-1:1997 clause 6.3.1), or two periods of the vehicle's
    lowest undamped mode if longer [s].

    Measured over the shipped bump at 60 km/h against a 20 s run: with 1 s after the event
    the quarter car's MTVV and VDV agree to 1e-4 but the truck's VDV is 6 % low (its lowest
    mode, 0.84 Hz, still rings); with 2 s it is 0.5 % low, with 2.5 s 0.09 %.
    """
    from ridecli.modal import undamped_modes
    from ridecli.vehicle import assemble

    lowest = min(abs(mode.eigenvalue) for mode in undamped_modes(assemble(vehicle)))
    return max(RUNNING_RMS_TIME, 2.0 * 2.0 * np.pi / lowest)


def stationary_road(setup):
    """The road model of ``setup`` for a command that needs a stationary random or measured
    road (every command but ``ride simulate`` and ``ride road``): an event road refused in one
    line naming where ``road.method`` was set."""
    road = configuration.to_road(setup.road)
    if isinstance(road, EventRoad):
        raise ConfigError(f"{setup.source_of('road', 'method')}: [method] a discrete road "
                          f"event (road.method event) is driven by ride simulate only, whose "
                          f"time method measures its shocks; this command needs a stationary "
                          f"random or measured road (method ou, spectral or file), got method "
                          f"event")
    return road


def check_event_run(setup, road, vehicle, settings):
    """Refuse what an event road cannot be simulated with: a frequency method, several
    realisations of a deterministic road, an event outside the recorded time at a speed or
    crossed in fewer than :data:`EVENT_STEPS` time steps."""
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
    fastest = float(np.max(settings.speeds))
    passage = road.length / fastest  # [s]
    if passage / settings.time_step < EVENT_STEPS * (1.0 - 1e-9):  # rounding of a time step
        raise ConfigError(
            f"{setup.source_of('run', 'time_step')}: [time_step] at {fastest * 3.6:g} km/h "
            f"the event ({road.length:g} m) passes a wheel in {passage:.3g} s, "
            f"{passage / settings.time_step:.3g} steps of {settings.time_step:g} s: expected "
            f"at least {EVENT_STEPS} (docs/model.md), a run.time_step of at most "
            f"{_advised(passage / EVENT_STEPS, np.floor):g} s (or a longer event)")
    _check_event_times(setup, road, vehicle, settings)


def _check_event_times(setup, road, vehicle, settings):
    """The front wheel meets the event after the transient, and the last wheel leaves it
    :func:`settling_time` before the run ends, at every speed."""
    lead = road.placed(vehicle).lead
    settle = settling_time(vehicle)
    source = setup.source_of("road", "event", "start")
    window = settings.duration - settings.transient - settle  # the event's time at most
    for speed in settings.speeds:
        crossing = (road.length + lead) / speed
        if crossing > window:
            raise ConfigError(
                f"{setup.source_of('road', 'event', 'length')}: [event -> length] at "
                f"{speed * 3.6:g} km/h the wheels take {crossing:.3g} s over the event "
                f"({road.length:g} m, {lead:g} m between the first and last wheel) and the "
                f"response {settle:.3g} s to settle, more than the "
                f"{settings.duration - settings.transient:g} s recorded after the transient: "
                f"expected a run.duration of at least "
                f"{_advised(settings.transient + crossing + settle, np.ceil):g} s or a "
                f"shorter event, got {road.length:g} m")
        meets = road.start / speed
        leaves = (road.end() + lead) / speed
        if meets < settings.transient:
            raise ConfigError(
                f"{source}: [event -> start] at {speed * 3.6:g} km/h the front wheel meets "
                f"the event at {meets:.3g} s, inside the discarded transient "
                f"(run.transient {settings.transient:g} s): expected a start of at least "
                f"{_advised(settings.transient * speed, np.ceil):g} m or a shorter "
                f"run.transient, got {road.start:g} m")
        if leaves + settle > settings.duration:
            latest = (settings.duration - settle) * speed - road.length - lead  # [m]
            raise ConfigError(
                f"{source}: [event -> start] at {speed * 3.6:g} km/h the last wheel leaves "
                f"the event at {leaves:.3g} s, and its response needs {settle:.3g} s more "
                f"(the 1 s MTVV window, two periods of the lowest mode) before the run ends "
                f"(run.duration {settings.duration:g} s): expected a start of at most "
                f"{_advised(latest, np.floor):g} m or a run.duration of at least "
                f"{_advised(leaves + settle, np.ceil):g} s, got {road.start:g} m")


def _advised(value, rounding):
    """``value`` to 4 significant digits, rounded by ``rounding`` (numpy.floor or numpy.ceil)
    so that the advice of a message passes the check it comes from."""
    scale = 10.0 ** (np.floor(np.log10(abs(value))) - 3) if value != 0.0 else 1.0
    return float(f"{rounding(value / scale) * scale:.4g}")


def check_event_export(setup, road, length):
    """Refuse a ``ride road`` profile of ``length`` [m] that does not hold the whole event of
    the placed ``road`` (from the trailing contact's origin to the event's end) and one
    sample of level road after it: a rig would be driven without its event or over half of
    it."""
    if not isinstance(road, EventRoad):
        return
    needed = road.lead + road.end() + setup.road.dx
    if length < needed:
        raise ConfigError(
            f"{setup.source_of('road', 'length')}: [length] the event lies "
            f"{road.lead + road.start:.4g}-{road.lead + road.end():.4g} m along the exported "
            f"profile (its start {road.start:g} m plus {road.lead:g} m from the rear to the "
            f"front wheel): expected a length (--length) of at least {needed:.6g} m, got "
            f"{length:.6g} m")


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


def lift_off_note(records, histories):
    """The note of a run whose tyre lifts off (its force below zero, ``records`` of
    :func:`shock_records`), with how long and how far; None if no tyre does."""
    lifted = [record for record in records if record["lift_off"]]
    if not lifted:
        return None
    prefix = "tyre_force_"
    least = {}  # tyre -> (force [N], speed index)
    for key, values in histories.series.items():
        if key.startswith(prefix):
            speed = int(np.argmin(values.min(axis=(1, 2))))
            least[key[len(prefix):]] = (float(values[speed].min()), speed)
    tyre = min(least, key=lambda name: least[name][0])
    force, speed = least[tyre]
    longest = max(lifted, key=lambda record: record["lift_off_time"])
    return (f"a tyre lifts off (its force below zero) in {len(lifted)} of {len(records)} "
            f"runs, for up to {longest['lift_off_time']:.3g} s (at "
            f"{longest['speed_kmh']:g} km/h); the least tyre force is {force:.4g} N (tyre "
            f"{tyre}, {histories.speeds_kmh[speed]:g} km/h): the linear point-contact tyre "
            f"(the spec's model) then pulls the wheel to the road in tension instead of "
            f"leaving it, so the peaks, MTVV and VDV after lift-off are those of a tyre that "
            f"cannot leave the road")
