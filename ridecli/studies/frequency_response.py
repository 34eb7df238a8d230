"""``ride frf``: transfer functions from the road to the ride responses, and the response PSDs
the RMS values integrate, for the original design and any compared designs.

The input is the road elevation under the front wheel; the rear wheels meet it delayed by
their distance behind the front axle over the speed (spec section 4), so every gain is per
metre of road elevation at the front wheel with the rear delayed. A response's PSD is
``|H(f)|^2 G(f)`` with ``G`` the temporal road PSD at the speed (ISO 8608, ``G_q(f/u)/u``);
its integral over all frequencies is the mean square that ``ride simulate --method
frequency`` (equivalent dampers) or ``--method statlin`` (nonlinear dampers, linearised at the
speed and road) reports.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from ridecli import config as configuration
from ridecli.errors import ConfigError
from ridecli.studies.designs import at_stroke, compared_vehicle, design_labels
from ridecli.studies.events import stationary_road
from ridecli.studies.results import STATLIN_UNITS, Result

#: The built-in run config of ``ride frf``: the equivalent linear dampers (Table 1).
FRF_DEFAULTS = {"damping": "equivalent"}

#: Default grid: 0.1-80 Hz (the upper edge of the paper's weighting and of ISO 2631-1's
#: comfort range, clause 6.4.1 / Annex A), 200 log-spaced points.
DEFAULT_FREQUENCIES = (0.1, 80.0, 200)

#: Most grid points: 20 000 x 8 systems' complex solutions stay below 100 MB.
MAX_POINTS = 20000

#: Unit of each response's gain and of its PSD, by the response name's start.
_UNITS = {"seat_acceleration": ("(m/s^2)/m", "(m/s^2)^2/Hz", "m/s^2"),
          "sws": ("m/m", "m^2/Hz", "m"), "tyre_load": ("N/m", "N^2/Hz", "N")}

#: Label of the original design.
ORIGINAL = "Original"

#: Per unit of what every gain is.
PER_UNIT = ("per metre of road elevation under the front wheel, the rear wheels meeting it "
            "delayed by the wheelbase over the speed")


def units_of(response):
    """(gain, PSD, RMS) units of a response name, e.g. ``sws_front`` -> ``m/m``, ...."""
    for start, units in _UNITS.items():
        if response.startswith(start):
            return units
    raise KeyError(response)


def describe(response):
    """What a response's gain is."""
    if response == "seat_acceleration":
        return f"seat (occupant point) vertical acceleration {PER_UNIT}"
    if response == "seat_acceleration_wk":
        return ("the seat acceleration through the ISO 2631-1:1997 Wk weighting (Annex A.2, "
                "its phase included); its PSD integrates to aw_seat_wk squared")
    kind, where = ("sws", response[4:]) if response.startswith("sws_") else (
        "tyre", response[len("tyre_load_"):])
    if kind == "sws":
        return f"suspension working space (link extension, eqs. 20-21), {where}, {PER_UNIT}"
    return f"dynamic tyre load k_t (z_axle - q) (eq. 18), tyre {where}, {PER_UNIT}"


def parse_frequencies(text, label="--frequencies"):
    """``LOW:HIGH:POINTS`` -> (low [Hz], high [Hz], points), a log-spaced grid.

    Raises
    ------
    ConfigError
        One line naming the option, what was expected and what was given.
    """
    expected = (f"{label} {text}: expected LOW:HIGH:POINTS with 0 < LOW < HIGH [Hz] and "
                f"2 <= POINTS <= {MAX_POINTS}")
    parts = str(text).split(":")
    try:
        low, high, points = float(parts[0]), float(parts[1]), int(parts[2])
    except (ValueError, IndexError):
        raise ConfigError(f"{expected}, got {text!r:.40}") from None
    if len(parts) != 3 or not (np.isfinite(low) and np.isfinite(high)):
        raise ConfigError(f"{expected}, got {text!r:.40}")
    if not 0 < low < high or not 2 <= points <= MAX_POINTS:
        raise ConfigError(f"{expected}, got LOW {low:g}, HIGH {high:g}, POINTS {points}")
    return low, high, points


@dataclass
class FrequencyResponseResult(Result):
    """``ride frf``: a row per design and frequency with each response's gain, phase and PSD.

    Attributes
    ----------
    method : str
        ``frequency`` (linear model) or ``statlin`` (nonlinear dampers linearised).
    damping : str
    speed_kmh : float
        [km/h]
    designs : list of str
        ``Original``, then each compared design's label.
    design_files : list of str
        The compared designs' files.
    descriptions : dict
        Key -> what it is.
    summary : list of dict
        Per design and response: ``design``, ``response``, ``rms`` (over all frequencies, the
        method's integral) and ``rms_in_grid`` (the part within the grid's band, by the same
        quadrature) in ``unit``, ``peak_gain`` in ``gain_unit`` and ``peak_frequency`` [Hz].
    statlin : list of dict or None
        ``design``, ``link``, ``c_eq`` [N s/m], ``sigma_v`` [m/s] (damping nonlinear).
    """

    command: ClassVar[str] = "frf"

    method: str = "frequency"
    damping: str = "equivalent"
    speed_kmh: float = 60.0
    designs: list = field(default_factory=list)
    design_files: list = field(default_factory=list)
    descriptions: dict = field(default_factory=dict)
    summary: list = field(default_factory=list)
    statlin: list | None = None

    def header(self):
        return {"method": self.method, "damping": self.damping, "speed_kmh": self.speed_kmh,
                "designs": self.designs, "design_files": self.design_files,
                "descriptions": self.descriptions}

    def sections(self):
        return {"summary": (self.summary, {"peak_frequency": "Hz"}),
                "statlin": (self.statlin, {key: unit for key, unit in STATLIN_UNITS.items()
                                           if key != "speed_kmh"})}

    @property
    def responses(self):
        """The response names, in row order (``seat_acceleration``, ..., ``tyre_load_*``)."""
        return [key[: -len("_gain")] for key in self.units if key.endswith("_gain")]

    def plot(self):
        from ridecli.output import frequency_response_plot

        return frequency_response_plot.frequency_response_figure(self)


def _vehicles(setup, designs):
    """The original and each compared design as numeric vehicles, with their documents."""
    original = configuration.to_vehicle(setup.vehicle)
    vehicles, documents = [original], {}
    for label, design in zip(design_labels(designs, (ORIGINAL.lower(),)), designs, strict=True):
        vehicle, document = compared_vehicle(original, design,
                                             "ride frf overlays designs of one vehicle")
        vehicles.append(vehicle)
        documents[label] = document
    return at_stroke(vehicles, setup.run.equivalent_at), documents


def frequency_response(setup, designs=(), frequencies=None):
    """``ride frf``: transfer functions and response PSDs of the original and ``designs``.

    Parameters
    ----------
    setup : Setup
        Its run config gives the one speed (``run.speeds``) and the damping: ``equivalent``
        (the links' linear coefficients, the frequency method) or ``nonlinear`` (statlin at
        that speed and road).
    designs : sequence of path or mapping
        Vehicle configs of compared designs (e.g. ``best-pso.yaml``), each labelled by its
        file's stem.
    frequencies : (float, float, int), optional
        Lowest and highest frequency [Hz] and the number of log-spaced points; default
        :data:`DEFAULT_FREQUENCIES`.

    Returns
    -------
    FrequencyResponseResult
    """
    from ridecli.solvers.batch import build_batch
    from ridecli.solvers.transfer import frequency_responses

    if len(setup.run.speeds) != 1:
        raise ConfigError(f"{setup.source_of('run', 'speeds')}: [speeds] expected one speed "
                          f"(ride frf is at one speed), got {len(setup.run.speeds)}")
    low, high, points = frequencies or DEFAULT_FREQUENCIES
    grid = np.geomspace(low, high, points)
    labels = [ORIGINAL, *design_labels(designs, (ORIGINAL.lower(),))]
    vehicles, documents = _vehicles(setup, list(designs))
    road = stationary_road(setup)
    speed_kmh = float(setup.run.speeds[0])
    rows, summary, linearised = [], [], []
    units = {"design": None, "frequency": "Hz", "road_psd": "m^2/Hz"}
    descriptions = {"road_psd": "temporal PSD of the road elevation under the front wheel at "
                                "the speed, ISO 8608 G_q(f/u)/u"}
    omega = 2 * np.pi * grid
    for label, vehicle in zip(labels, vehicles, strict=True):
        batch = build_batch([vehicle], [speed_kmh / 3.6], setup.run.damping)
        transfers, road_psd, rms, band_rms, linearisation = frequency_responses(batch, road,
                                                                               grid)
        columns = {"road_psd": road_psd}
        for name, transfer in transfers.items():
            gain_unit, psd_unit, rms_unit = units_of(name)
            gain = np.abs(transfer)
            psd = gain**2 * road_psd
            columns[f"{name}_gain"] = gain
            columns[f"{name}_phase"] = np.degrees(np.angle(transfer))
            columns[f"{name}_psd"] = psd
            units.update({f"{name}_gain": gain_unit, f"{name}_phase": "deg",
                          f"{name}_psd": psd_unit})
            descriptions[name] = describe(name)
            if name == "seat_acceleration":  # over the road's acceleration (omega^2 q)
                columns["transmissibility"] = gain / omega**2
                units["transmissibility"] = "-"
                descriptions["transmissibility"] = (
                    "seat acceleration over the front wheel's road acceleration (equal to "
                    "seat over road displacement)")
            peak = int(np.argmax(gain))
            summary.append({"design": label, "response": name, "unit": rms_unit,
                            "rms": rms[name], "rms_in_grid": band_rms[name],
                            "gain_unit": gain_unit, "peak_gain": float(gain[peak]),
                            "peak_frequency": float(grid[peak])})
        rows += [{"design": label, "frequency": float(f),
                  **{key: float(values[i]) for key, values in columns.items()}}
                 for i, f in enumerate(grid)]
        if linearisation is not None:
            linearised += [{"design": label, "link": vehicle.links[j].name,
                            "c_eq": float(c), "sigma_v": float(s)}
                           for j, c, s in zip(batch.nonlinear, linearisation["c_eq"],
                                              linearisation["sigma_v"], strict=True)]
    config = dict(setup.documents)
    if documents:
        config["designs"] = documents
    notes = [f"gains are {PER_UNIT}"]
    if linearised:
        notes.append("nonlinear dampers: the transfer functions of their statistical "
                     f"linearisation at {speed_kmh:g} km/h on this road; working-space RMS "
                     "without the mean offset (ride simulate's sws_*_mean)")
    return FrequencyResponseResult(
        config=config, seed=setup.run.seed, units=units, rows=rows, notes=notes,
        method="statlin" if linearised else "frequency", damping=setup.run.damping,
        speed_kmh=speed_kmh, designs=labels,
        design_files=[str(d) for d in designs if isinstance(d, str | Path)],
        descriptions=descriptions, summary=summary, statlin=linearised or None)


def write_outputs(result, out):
    """``frf.csv`` (the rows), ``frf.json`` and ``frf.png`` of a
    :class:`FrequencyResponseResult`, as one unit."""
    from ridecli.output import directories, frequency_response_plot, plots, storage
    from ridecli.studies.results import csv_columns

    directories.commit(out, "frf", {
        "frf.csv": storage.csv_text(result.rows, csv_columns(result.units)),
        "frf.json": storage.json_text(result.to_dict()),
        "frf.png": plots.png(frequency_response_plot.frequency_response_figure(result))})
