"""One entry point: designs x speeds x realisations -> ride responses, by method.

Methods (spec section 5, issue 2):

- ``time``: the compiled RK4 kernel over independent road realisations; every design and speed
  of a run drives over the same profiles (common random numbers), generated over distance.
- ``frequency``: exact stationary response of the linear model (the equivalent dampers, or the
  nonlinear links' ``damping`` coefficients).
- ``statlin``: statistical linearisation of the nonlinear dampers.

The response keys' units and descriptions are :mod:`ridecli.response_keys`, the road
realisations :mod:`ridecli.road_realisations`; both re-exported here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ridecli import budget, stability
from ridecli.errors import ConfigError, SimulationError
from ridecli.events import EventRoad
from ridecli.response_keys import (  # noqa: F401  (re-exported: imported from here)
    DESCRIPTIONS,
    UNITS,
    description_of,
    unit_of,
)
from ridecli.road_realisations import (  # noqa: F401  (as above)
    frozen_profiles,
    road_profiles,
    time_profiles,
)
from ridecli.road_stream import ProfileStream, streamable
from ridecli.solvers import frequency, low_rank, statlin
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch

#: Systems integrated per call of the time-domain kernel: bounds the memory of the recorded
#: seat accelerations (64 x 60 s at 1 kHz: 31 MB) and lets Ctrl-C act between calls. Fewer when
#: the records of 64 would not fit the memory budget (a long drive: down to one at a time).
TIME_CHUNK = 64


@dataclass(frozen=True)
class RunSettings:
    """Run settings in SI units.

    Attributes
    ----------
    speeds : ndarray
        [m/s]
    duration, transient, time_step : float
        [s]
    seed, realisations : int
    method, damping : str
    """

    speeds: np.ndarray
    duration: float
    transient: float
    time_step: float
    seed: int
    realisations: int
    method: str
    damping: str

    @property
    def time_settings(self):
        """The time-domain solver's settings of this run."""
        return time_solver.TimeSettings(self.duration, self.transient, self.time_step)


@dataclass
class Evaluation:
    """Responses of D designs at S speeds over R realisations.

    Attributes
    ----------
    speeds : ndarray (S,)
        [m/s]
    samples : dict
        Response key -> ndarray (D, S, R).
    info : dict
        Method-specific details (``statlin``: ``c_eq`` (D, S, m) [N s/m]).
    """

    speeds: np.ndarray
    samples: dict
    info: dict = field(default_factory=dict)

    @property
    def keys(self):
        """Response keys, in output order."""
        return list(self.samples)

    def mean(self, key):
        """Mean over realisations, (D, S)."""
        values = self.samples[key]
        if values.shape[2] == 1:  # one realisation (the frequency methods): itself, exactly
            return values[:, :, 0].copy()
        return np.mean(values, axis=2)

    def standard_error(self, key):
        """Standard error of the mean over realisations, (D, S); NaN with one realisation."""
        return standard_error(self.samples[key])

    @property
    def speeds_kmh(self):
        """The speeds as outputs show them [km/h]."""
        return in_kmh(self.speeds)


def standard_error(values):
    """Standard error of the mean over the last axis; NaN with fewer than two values."""
    values = np.asarray(values)
    count = values.shape[-1]
    if count < 2:
        return np.full(values.shape[:-1], np.nan)
    return np.std(values, axis=-1, ddof=1) / np.sqrt(count)


def in_kmh(speeds):
    """Speeds [m/s] as outputs show them, rounded off the m/s round trip: [km/h]."""
    return [float(round(speed * 3.6, 9)) for speed in speeds]


def _reshape(values, designs, speeds, realisations):
    """(D*R*S,) in batch order (design, realisation, speed) -> (D, S, R)."""
    return np.moveaxis(values.reshape(designs, realisations, speeds), 1, 2)


#: Welch segment of the time-domain seat PSD [s]: 0.12 Hz resolution, 6+ segments in 55 s.
PSD_SEGMENT = 8.192


def evaluate(vehicles, road, settings, dx=0.01, length=None, profiles=None, nodes=None,
             spectra=False, failures="raise", histories=False, assemblies=None):
    """Evaluate designs at the run's speeds with its method and damping.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        Designs sharing one topology.
    road : road model
    settings : RunSettings
    dx : float
        Profile spacing for the time method [m].
    length : float, optional
        Profile length [m]; default what the run needs.
    profiles : ndarray (R, n), optional
        Road profiles to use instead of generating them (time method).
    nodes : (ndarray, ndarray), optional
        Frequency quadrature nodes [Hz] and weights (methods frequency and statlin); fixing
        them makes a design's result independent of the other designs of the call.
    spectra : bool
        Also return the one-sided seat acceleration PSD: ``info["seat_psd"]`` (D, S, R, F)
        [(m/s^2)^2/Hz] at ``info["psd_frequency"]`` (F,) [Hz] (Welch for the time method, the
        exact ``|H|^2 G_q`` on the quadrature nodes otherwise). The time method then keeps
        each system's whole record, however long (it streams otherwise: memory grows with
        the duration only with ``spectra`` or ``histories``).
    failures : {"raise", "report"}
        Time method: ``raise`` stops at the first system whose step is unstable or whose
        simulation diverges (SimulationError); ``report`` gives such systems NaN responses and
        lists them in ``info["failed"]`` (D, S, R) and ``info["reasons"]``. Every response
        returned otherwise is finite (SimulationError if not).
    histories : bool
        Time method: also return the time histories, ``info["histories"]`` key -> (D, S, R,
        n_recorded), ``info["history_units"]`` and ``info["history_static"]`` (see
        :func:`ridecli.histories.named_histories`).
    assemblies : sequence of Assembly, optional
        The vehicles' assemblies with ``settings.damping``, when already made (methods
        frequency and statlin; see :func:`ridecli.solvers.batch.build_batch`).

    Returns
    -------
    Evaluation
    """
    designs, speeds = len(vehicles), settings.speeds.size
    duration = settings.duration - settings.transient
    if failures not in ("raise", "report"):
        raise ValueError(f"failures must be 'raise' or 'report', got {failures!r}")
    if isinstance(road, EventRoad) and not (settings.method == "time" and histories):
        # an event is measured from its histories (ride simulate's shock section)
        raise ConfigError("road: [method] a discrete event (method event) is simulated by "
                          "ride simulate's time method only, which reports its shock "
                          "measures; use a random or measured road (ou, spectral, file) here")
    if settings.method == "time":
        realisations = settings.realisations if profiles is None else profiles.shape[0]
        time_settings = settings.time_settings
        systems = designs * realisations * speeds
        if (profiles is None and streamable(road)
                and time_solver.in_blocks(time_settings, histories, records=spectra)):
            profiles = frozen_profiles(vehicles, road, settings, dx, length)
        chunk = time_chunk(systems, time_settings, profiles, road, vehicles, settings, dx,
                           length, histories, records=spectra)
        repeated = [vehicle for vehicle in vehicles for _ in range(realisations)]
        batch = build_batch(repeated, settings.speeds, settings.damping)
        batch.design = batch.design // realisations  # messages name the caller's design
        if profiles is None:
            profiles = time_profiles(vehicles, road, settings, dx, length, compiled=True)
        road_of = np.tile(np.repeat(np.arange(realisations), speeds), designs)
        chunks, psd, failed, reasons, series = [], [], [], [], []
        for start in range(0, batch.size, chunk):
            part = np.arange(start, min(start + chunk, batch.size))
            piece = batch.subset(part)
            result = time_solver.simulate(piece, profiles, dx, road_of[part], time_settings,
                                          failures=failures, histories=histories,
                                          records=spectra)  # the PSD: the whole record
            if histories:
                from ridecli.histories import named_histories

                named, history_units, history_static = named_histories(piece, result)
                series.append(named)
            with np.errstate(over="ignore", invalid="ignore"):  # see _check_finite
                chunks.append(time_solver.responses(piece, result))
            failed.append(result["failed"])
            reasons.extend(result["reasons"])
            if spectra:
                from scipy import signal

                rate = result["sample_rate"]
                frequency_axis, power = signal.welch(
                    result["acceleration"], fs=rate,
                    nperseg=min(int(PSD_SEGMENT * rate), result["acceleration"].shape[1]))
                psd.append(power)
        values = {key: np.concatenate([chunk[key] for chunk in chunks]) for key in chunks[0]}
        failed = np.concatenate(failed)
        for key in values:  # a failed system has no result: never its zeros
            values[key] = np.where(failed, np.nan, values[key])
        _check_finite(values, batch, "time", failed)
        samples = {k: _reshape(v, designs, speeds, realisations) for k, v in values.items()}
        info = {"realisations": realisations}
        if histories:
            info["history_units"] = history_units
            info["history_static"] = history_static
            info["histories"] = {key: np.moveaxis(np.concatenate([part[key] for part in series])
                                                  .reshape(designs, realisations, speeds, -1),
                                                  1, 2) for key in history_units}
        if failures == "report":
            info["failed"] = _reshape(failed, designs, speeds, realisations)
            info["reasons"] = reasons  # in batch order: design, realisation, speed
        if spectra:
            power = np.concatenate(psd)
            info["psd_frequency"] = frequency_axis
            info["seat_psd"] = np.moveaxis(
                power.reshape(designs, realisations, speeds, -1), 1, 2)
        return Evaluation(settings.speeds, samples, info)

    batch = build_batch(vehicles, settings.speeds, settings.damping, assemblies)
    info = {"realisations": 1}
    start = statlin.starting_point(batch)
    linear_damping = start.damping  # nonlinear links as statlin starts
    start_modes = low_rank.modes(batch, linear_damping) if batch.nonlinear else None
    stability.check_damped(batch, linear_damping, batch.link_names,
                           None if start_modes is None else start_modes[:2])
    # overflow of an ill-conditioned model is reported once, by _check_finite, not as warnings
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if not batch.nonlinear:  # the linear model: method frequency, or equivalent damping
            solution = frequency.solve(batch, road, nodes=nodes)
            values = frequency.responses(batch, solution, duration)
        else:
            solution, details = statlin.solve(batch, road, nodes=nodes,
                                              start_modes=start_modes, start=start)
            values = frequency.responses(batch, solution, duration,
                                         details["mean_deflection"])
            info["c_eq"] = details["c_eq"].reshape(designs, speeds, -1)
            info["sigma_v"] = details["sigma_v"].reshape(designs, speeds, -1)
            info["iterations"] = details["iterations"]
            info["nonlinear_links"] = [vehicles[0].links[j].name for j in batch.nonlinear]
    _check_finite(values, batch, settings.method)
    samples = {k: v.reshape(designs, speeds, 1) for k, v in values.items()}
    if spectra:
        power = np.abs(solution.occupant_acceleration) ** 2 * solution.road_psd
        info["psd_frequency"] = solution.frequency
        info["seat_psd"] = power.reshape(designs, speeds, 1, -1)
    return Evaluation(settings.speeds, samples, info)


#: Responses that may be undefined (NaN, written as empty): the crest factor, which the
#: frequency methods do not give and which is 0/0 without motion (a flat road).
MAY_BE_UNDEFINED = ("crest_factor",)


def _check_finite(values, batch, method, failed=None):
    """Refuse a non-finite response of any system (but those listed as ``failed``)."""
    checked = [value for key, value in values.items() if key not in MAY_BE_UNDEFINED]
    undefined = [value for key, value in values.items() if key in MAY_BE_UNDEFINED]
    if (np.isfinite(np.asarray(checked, dtype=float)).all()
            and not np.isinf(np.asarray(undefined, dtype=float)).any()):
        return  # the usual case, in one test; the loop below finds what is wrong
    for key, value in values.items():
        value = np.asarray(value, dtype=float)
        bad = ~np.isfinite(value)
        if key in MAY_BE_UNDEFINED:
            bad = np.isinf(value)
        if failed is not None:
            bad &= ~failed
        if not bad.any():
            continue
        b = int(np.flatnonzero(bad)[0])
        cause = ("the integration overflowed: lower run.time_step" if method == "time" else
                 "the linear model is ill-conditioned: stiffness, mass or damping values many "
                 "decades apart, or an extreme road or speed")
        raise SimulationError(
            f"method {method} gave a non-finite {key} ({value[b]}) for design "
            f"{int(batch.design[b])} at {batch.speed[b] * 3.6:g} km/h: {cause}; "
            f"no result was written")


def time_chunk(systems, time_settings, profiles, road, vehicles, settings, dx, length,
               histories=False, records=False):
    """Systems per kernel call for a time-method run, after its work and memory estimates.

    At most :data:`TIME_CHUNK`, fewer when their records and responses would not fit the
    memory budget beside the road profiles; refuses a run that even one system per call, or
    the road profiles alone, cannot fit, and one of absurd work. A record longer than
    :data:`ridecli.solvers.time.BLOCK` costs one block, unless ``histories`` or ``records``
    (the whole record kept) are asked for (:func:`ridecli.solvers.time.held_samples`).
    """
    steps = time_settings.steps
    advice = ("raise run.time_step, shorten run.duration, or use fewer speeds, designs or "
              "run.realisations")
    budget.check_work(systems, steps, advice)
    batch = build_batch(list(vehicles)[:1], settings.speeds, settings.damping)
    if profiles is None:
        needed = max(time_solver.required_length(batch, time_settings), length or 0.0)
        samples = (float(np.ceil(needed / dx)) + 1.0) * settings.realisations
    elif isinstance(profiles, ProfileStream):  # a window of each profile at a time
        span = time_solver.profile_span(batch, time_settings)
        samples = float(profiles.held_samples(span)) * profiles.shape[0]
    else:
        samples = float(profiles.size)
    profile_bytes = 8.0 * samples * 2  # the profiles and the kernel's contiguous copy
    held = time_solver.held_samples(max(steps - time_settings.skipped, 0),
                                    1.0 / time_settings.time_step, histories, records)
    record = held * float(time_solver.BYTES_PER_SAMPLE)
    room = budget.memory_budget() - profile_bytes
    if record > room:
        budget.check_memory(
            "the time method", profile_bytes + record,
            f"road profiles {budget.size_text(profile_bytes)} and one system's record of "
            f"{held} samples x {time_solver.BYTES_PER_SAMPLE} bytes",
            "shorten run.duration or raise run.time_step" if record > profile_bytes else
            "raise road.dx, shorten run.duration, or lower the speeds or run.realisations")
    return int(max(1, min(TIME_CHUNK, room // max(record, 1.0))))


def quadrature_nodes(vehicle, settings):
    """Frequency quadrature nodes and weights [Hz] suited to one design at the run's speeds,
    for :func:`evaluate` (``nodes=``) of designs near it."""
    batch = build_batch([vehicle], settings.speeds, "equivalent")
    return frequency.batch_quadrature(batch)
