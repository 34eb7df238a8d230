"""Named time histories of a time-domain run: the seat, the bodies, the suspensions, the tyres
and the road under them, from the kernel's record (:func:`ridecli.solvers.time.simulate` with
``histories=True``).

Every series is SI: seat accelerations [m/s^2], heave [m], pitch [rad], suspension deflection
about static equilibrium [m] (extension positive, as the working space), the tyre's contact
force [N] (compression positive: the static wheel load minus the linear tyre's dynamic force;
below zero the tyre would pull the road, it has lifted off) and the road elevation [m].
"""

from __future__ import annotations

import numpy as np

from ridecli.comfort import weighted_history

#: Largest histories a run keeps, as float64 columns [bytes]: 60 s at 1 kHz of the truck is
#: 9 MB per speed and realisation, so 8 speeds x 8 realisations fit (compressed, much less).
HISTORY_LIMIT = 1 << 30


def _name(text):
    """A key part of a coordinate or link name: ``cab.z`` -> ``cab_z``."""
    return text.replace(".", "_")


def named_histories(batch, result):
    """The named series of each system of a batch.

    Parameters
    ----------
    batch : SystemBatch
    result : dict
        :func:`ridecli.solvers.time.simulate`'s result with ``histories=True``.

    Returns
    -------
    (dict, dict, dict)
        Key -> ndarray (B, n_recorded); key -> unit; key -> its value at static equilibrium
        for the tyre forces, the first system's static wheel loads [N] (every other series
        is 0 there).
    """
    acceleration = result["acceleration"]
    history = result["history"]
    series = {"seat_acceleration": acceleration,
              "seat_acceleration_wk": weighted_history(acceleration, result["sample_rate"])}
    units = {"seat_acceleration": "m/s^2", "seat_acceleration_wk": "m/s^2"}
    static = {}
    coordinates = len(batch.dof_names)
    for c, name in enumerate(batch.dof_names):
        key = _name(name)
        series[key] = history[:, c]
        units[key] = "rad" if name.endswith(".theta") else "m"
    monitors = result["monitors"]
    contacts = history[:, coordinates + len(monitors):]
    for m, (kind, name) in enumerate(monitors):
        deflection = history[:, coordinates + m]
        if kind == "sws":
            series[f"suspension_deflection_{name}"] = deflection
            units[f"suspension_deflection_{name}"] = "m"
            continue
        link = batch.tyres[int(name)][0]
        tyre = _name(batch.link_names[link].split(".", 1)[-1])
        load = batch.wheel_load[:, int(name)][:, None]
        series[f"tyre_force_{tyre}"] = load - batch.stiffness[:, link][:, None] * deflection
        units[f"tyre_force_{tyre}"] = "N"
        static[f"tyre_force_{tyre}"] = float(batch.wheel_load[0, int(name)])
        series[f"road_{tyre}"] = np.einsum("bi,bit->bt", batch.road_selection[:, link],
                                           contacts)
        units[f"road_{tyre}"] = "m"
    return series, units, static


#: What each kind of series is, by key prefix, for output documents.
DESCRIPTIONS = {
    "speed_kmh": "speed of the run [km/h]",
    "realisation": "road realisation of the run",
    "time": "time from the start of the run, transient included [s]",
    "seat_acceleration": "seat acceleration, unweighted [m/s^2]",
    "seat_acceleration_wk": "seat acceleration, ISO 2631-1 Wk-weighted [m/s^2]",
    "suspension_deflection": "suspension deflection about static equilibrium, extension "
                             "positive [m]",
    "tyre_force": "tyre contact force, compression positive; below 0 the tyre has lifted off "
                  "[N]",
    "road": "road elevation under the tyre [m]",
}


def describe(key, unit):
    """What a series of the histories is, e.g. ``cab_theta`` -> ``cab pitch [rad]``."""
    if key in DESCRIPTIONS:
        return DESCRIPTIONS[key]
    for prefix in ("suspension_deflection", "tyre_force", "road"):
        if key.startswith(prefix + "_"):
            return f"{DESCRIPTIONS[prefix]}, {key[len(prefix) + 1:]}"
    body, _, kind = key.rpartition("_")
    return f"{body} {'pitch' if kind == 'theta' else 'heave'} [{unit}]"


class HistorySet:
    """The time histories of a run: every series at each speed and realisation.

    Parameters
    ----------
    series : dict
        Key -> ndarray (S, R, n) over the recorded samples.
    units : dict
        Key -> unit of each series.
    speeds_kmh : list of float
        [km/h]
    start_time : float
        Time of the first recorded sample, the transient [s].
    sample_rate : float
        [Hz]
    static : dict, optional
        Key -> the series' value at static equilibrium (the tyres' static loads [N]); 0 for
        every key not in it.
    """

    def __init__(self, series, units, speeds_kmh, start_time, sample_rate, static=None):
        self.series = series
        self.units = units
        self.static = dict(static or {})
        self.speeds_kmh = list(speeds_kmh)
        self.start_time = float(start_time)
        self.sample_rate = float(sample_rate)

    @property
    def shape(self):
        """(speeds, realisations, samples)."""
        return next(iter(self.series.values())).shape

    def columns(self):
        """The histories as equal-length columns, one row per speed, realisation and sample
        (speed slowest, then realisation): ``speed_kmh``, ``realisation``, ``time`` [s] and
        every series; ``pandas.DataFrame(columns())`` is the table.

        Returns
        -------
        (dict, dict)
            Key -> 1-D ndarray, and key -> unit (``None`` for the realisation index).
        """
        speeds, realisations, samples = self.shape
        time = self.start_time + np.arange(samples) / self.sample_rate
        columns = {
            "speed_kmh": np.repeat(np.asarray(self.speeds_kmh, dtype=float),
                                   realisations * samples),
            "realisation": np.tile(np.repeat(np.arange(realisations), samples), speeds),
            "time": np.tile(time, speeds * realisations),
            **{key: value.reshape(-1) for key, value in self.series.items()},
        }
        return columns, self.column_units

    def descriptions(self):
        """One record per column of :meth:`columns`: ``key``, ``unit``, ``description`` and,
        for a series, ``static_value`` (its value at static equilibrium, in its unit)."""
        return [{"key": key, "unit": unit, "description": describe(key, unit),
                 "static_value": self.static.get(key, 0.0) if key in self.series else None}
                for key, unit in self.column_units.items()]

    @property
    def column_units(self):
        """The unit of each column of :meth:`columns`, without making the columns."""
        return {"speed_kmh": "km/h", "realisation": None, "time": "s", **self.units}

    def to_frame(self):
        """A pandas DataFrame of :meth:`columns`."""
        from ridecli.studies.results import pandas_module

        return pandas_module().DataFrame(self.columns()[0])

    def npz_bytes(self):
        """The compressed ``.npz`` archive of :meth:`columns` (``numpy.load`` reads it)."""
        import io

        buffer = io.BytesIO()
        np.savez_compressed(buffer, **self.columns()[0])
        return buffer.getvalue()


def series_count(batch):
    """Number of series :func:`named_histories` makes for a batch's vehicle, and of the
    columns of :meth:`HistorySet.columns` (speed, realisation, time besides them)."""
    return 2 + len(batch.dof_names) + len(batch.suspension) + 2 * len(batch.tyres) + 3


def shock_measures(histories, sample_rate):
    """ISO 2631-1:1997 clause 6.3 measures of each run of a history set.

    Parameters
    ----------
    histories : dict
        Key -> ndarray (..., n), with ``seat_acceleration``, ``seat_acceleration_wk`` and
        the ``suspension_deflection_*`` series.
    sample_rate : float
        [Hz]

    Returns
    -------
    dict
        ``mtvv`` (clause 6.3.1, 1 s running RMS) [m/s^2], ``peak_seat_acceleration`` and
        ``peak_seat_acceleration_wk`` [m/s^2], ``peak_travel_<suspension>`` [mm]; each
        ndarray (...).
    """
    from ridecli.comfort import maximum_transient_vibration_value

    weighted = histories["seat_acceleration_wk"]
    found = {"mtvv": maximum_transient_vibration_value(weighted, sample_rate),
             "peak_seat_acceleration": np.max(np.abs(histories["seat_acceleration"]), axis=-1),
             "peak_seat_acceleration_wk": np.max(np.abs(weighted), axis=-1)}
    prefix = "suspension_deflection_"
    for key, value in histories.items():
        if key.startswith(prefix):
            found[f"peak_travel_{key[len(prefix):]}"] = 1e3 * np.max(np.abs(value), axis=-1)
    return found
