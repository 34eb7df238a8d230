"""The result types of the commands: the library's currency; JSON and CSV are exports.

Every result has ``rows`` (a list of flat records with snake_case keys) and ``units`` (the unit
of every key of the rows, ``None`` for labels), further sections of the same kind, and three
views: :meth:`Result.to_dict` (the JSON document of ``docs/json.md``, schema
``docs/schema/ride-output.schema.json``), :meth:`Result.to_frame` (pandas, the optional extra
``ridecli[pandas]``) and :meth:`Result.plot` (a matplotlib figure, imported on use).

This module imports neither numpy-heavy modules nor the config layer at import time.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, fields
from typing import ClassVar

#: Version of the JSON layout every document carries (``schema_version``).
SCHEMA_VERSION = 1


def snake(text):
    """A snake_case key of a name such as a link's ``suspension.front`` (``suspension_front``)."""
    return re.sub(r"[^0-9a-z]+", "_", str(text).lower()).strip("_")


def csv_columns(units, labels=None):
    """CSV columns (key, header) from a units map: ``name [unit]``, a label column by its name.

    Parameters
    ----------
    units : dict
        Key -> unit (``None`` for a label or a count without unit).
    labels : dict, optional
        Key -> the name its header shows (``speed_kmh`` shows as ``speed``).
    """
    labels = {"speed_kmh": "speed", **(labels or {})}
    return [(key, labels.get(key, key) if unit is None else f"{labels.get(key, key)} [{unit}]")
            for key, unit in units.items()]


def pandas_module():
    """The pandas module, or one clear line saying how to get it."""
    try:
        import pandas
    except ImportError:
        raise ImportError("to_frame() needs pandas: pip install 'ridecli[pandas]'") from None
    return pandas


@dataclass
class Result:
    """What every command's result has: provenance, the rows and their units, notes.

    Attributes
    ----------
    config : dict
        The fully resolved configs by section (``vehicle``, ``road``, ``run``, ...).
    seed : int
        The seed of every random draw.
    units : dict
        Unit of every key of ``rows`` (``None``: a label or a dimensionless count).
    rows : list of dict
        Flat records.
    notes : list of str
        What the user should know about the values (one line each).
    """

    command: ClassVar[str] = ""

    config: dict
    seed: int
    units: dict
    rows: list
    notes: list = field(default_factory=list)

    def header(self):
        """The command's settings that precede its rows in the document (flat)."""
        return {}

    def sections(self):
        """Further sections after the rows: name -> (value, units or None)."""
        return {}

    def to_dict(self):
        """The JSON document (see ``docs/json.md``): provenance, settings, ``units``, ``rows``,
        the sections, ``section_units`` and ``notes``."""
        from ridecli import __version__

        document = {"schema_version": SCHEMA_VERSION, "ride_version": __version__,
                    "command": self.command, "config": self.config, "seed": self.seed,
                    **self.header(), "units": self.units, "rows": self.rows}
        section_units = {}
        for name, (value, units) in self.sections().items():
            if value is None:
                continue
            document[name] = value
            if units:
                section_units[name] = units
        document["section_units"] = section_units
        if self.notes:
            document["notes"] = list(self.notes)
        from ridecli.output.storage import clean

        return clean(document)  # strict JSON: an undefined value (NaN) is null, as in the files

    @classmethod
    def from_dict(cls, document):
        """The result of a document :meth:`to_dict` wrote (e.g. read back from a JSON file)."""
        names = {entry.name for entry in fields(cls)}
        return cls(**{key: value for key, value in document.items() if key in names})

    def to_frame(self, section="rows"):
        """A pandas DataFrame of ``rows`` (or of another list section, e.g. ``constraints``)."""
        pandas = pandas_module()
        tables = {"rows": self.rows, **{name: value for name, (value, _) in
                                        self.sections().items() if isinstance(value, list)}}
        if section not in tables:
            raise ValueError(f"to_frame: no list section {section!r}; choose from "
                             f"{', '.join(tables)}")
        return pandas.DataFrame.from_records(tables[section])

    def plot(self):
        """A matplotlib figure of the result."""
        raise NotImplementedError(f"{type(self).__name__} has no figure")


@dataclass
class SimulationResult(Result):
    """``ride simulate``: the responses at each speed and the constraints of eqs. (24)-(26).

    Attributes
    ----------
    method, damping : str
    realisations : int
    descriptions : dict
        Response key -> what it is.
    constraints : list of dict
        One record per constraint (``constraint``, ``equation``, ``value``,
        ``standard_error``, ``lower``, ``upper``, ``unit``, ``margin``, ``satisfied``,
        ``verdict``); ``unit`` is that of value, error and limits.
    equivalent_damping : list of dict or None
        ``link``, ``damping`` [N s/m]: eq. (8) coefficients used (``run.equivalent_at``).
    statlin : list of dict or None
        ``speed_kmh``, ``link``, ``c_eq`` [N s/m], ``sigma_v`` [m/s]: statlin's fixed point.
    statlin_iterations : int or None
    shocks : list of dict or None
        With time histories (an event road, or asked for): per speed and realisation the
        ISO 2631-1 clause 6.3 measures, peaks and lift-off (``ridecli.studies.events``).
    histories : HistorySet or None
        The time histories, when asked for (:class:`ridecli.histories.HistorySet`; in the
        document only their description, in ``--out`` the file ``histories.npz``).
    """

    command: ClassVar[str] = "simulate"

    method: str = "time"
    damping: str = "nonlinear"
    realisations: int = 1
    descriptions: dict = field(default_factory=dict)
    constraints: list = field(default_factory=list)
    equivalent_damping: list | None = None
    statlin: list | None = None
    statlin_iterations: int | None = None
    shocks: list | None = None
    histories: object = None

    def header(self):
        head = {"method": self.method, "damping": self.damping,
                "realisations": self.realisations, "descriptions": self.descriptions}
        if self.statlin_iterations is not None:
            head["statlin_iterations"] = self.statlin_iterations
        return head

    def sections(self):
        return {"constraints": (self.constraints, None),
                "equivalent_damping": (self.equivalent_damping, {"damping": "N s/m"}),
                "statlin": (self.statlin, STATLIN_UNITS),
                "shocks": (self.shocks, shock_units(self.shocks)),
                "history_series": (None if self.histories is None else
                                   self.histories.descriptions(), None)}

    def plot(self):
        from ridecli.output import plots

        return plots.responses_figure(self)


#: Units of a ``shocks`` record of ``ride simulate``; ``peak_travel_<suspension>`` is mm.
SHOCK_UNITS = {
    "speed_kmh": "km/h", "realisation": None, "duration": "s", "aw_seat_wk": "m/s^2",
    "mtvv": "m/s^2", "vdv": "m/s^1.75", "mtvv_ratio": "-", "mtvv_ratio_exceeded": None,
    "vdv_ratio": "-", "vdv_ratio_exceeded": None, "peak_seat_acceleration": "m/s^2",
    "peak_seat_acceleration_wk": "m/s^2", "lift_off": None, "lift_off_time": "s",
}


def shock_units(records):
    """The unit of every key of ``shocks`` records (None for none)."""
    if not records:
        return None
    return {key: "mm" if key.startswith("peak_travel_") else SHOCK_UNITS[key]
            for key in records[0]}


#: Units of the records of statistical linearisation's fixed point.
STATLIN_UNITS = {"speed_kmh": "km/h", "link": None, "c_eq": "N s/m", "sigma_v": "m/s"}


@dataclass
class ComparisonResult(Result):
    """``ride compare-damping``: one row per speed and damper model (key ``model``).

    Attributes
    ----------
    realisations : int
    stroke : dict
        ``amplitude`` [m] and ``frequency`` [Hz] of the eq. (8) coefficients.
    models : list of dict
        ``model``, ``description``.
    dampers : list of dict
        Per damped link: ``link``, ``column`` (its ``c_eq_*`` key in the rows),
        ``equivalent`` (Table 1) and ``equivalent_eq8`` [N s/m].
    statlin : list of dict
        ``speed_kmh``, ``link``, ``c_eq`` [N s/m], ``sigma_v`` [m/s].
    reference_file : str or None
        Measured seat aw (its rows are the rows of model ``reference``).
    reference_deviation : list of dict or None
        ``model``, ``rms_deviation`` [m/s^2] from the reference.
    """

    command: ClassVar[str] = "compare-damping"

    realisations: int = 1
    stroke: dict = field(default_factory=dict)
    models: list = field(default_factory=list)
    descriptions: dict = field(default_factory=dict)
    dampers: list = field(default_factory=list)
    statlin: list = field(default_factory=list)
    reference_file: str | None = None
    reference_deviation: list | None = None

    def header(self):
        head = {"realisations": self.realisations, "descriptions": self.descriptions}
        if self.reference_file is not None:
            head["reference_file"] = self.reference_file
        return head

    def sections(self):
        return {"stroke": (self.stroke, {"amplitude": "m", "frequency": "Hz"}),
                "models": (self.models, None),
                "dampers": (self.dampers, {"equivalent": "N s/m", "equivalent_eq8": "N s/m"}),
                "statlin": (self.statlin, STATLIN_UNITS),
                "reference_deviation": (self.reference_deviation,
                                        {"rms_deviation": "m/s^2"})}

    def plot(self):
        from ridecli.output import plots

        return plots.aw_against_speed_figure(self)


@dataclass
class SweepResult(Result):
    """``ride sweep``: each design at every speed (rows, key ``design``) and Table 4.

    Attributes
    ----------
    method, damping : str
    realisations : int
    table4 : list of dict
        ``term`` (f1..f5), ``response``, ``design`` (the design the record is of),
        ``row`` (``Original``, the compared design's label (``Optimized`` when there is one),
        ``Fall ratio (%)``), ``speed_kmh``, ``value``, ``standard_error`` and ``unit`` (the
        response's, ``%`` for a fall ratio).
    table4_average : list of dict
        Per term and compared design: ``term``, ``response``, ``design``, ``average`` and
        ``standard_error`` of the fall ratio over the speeds [%].
    psd_speed_kmh : float
        Speed of the seat-acceleration PSD [km/h].
    psd : list of dict
        ``frequency`` [Hz] and, per design (key ``original``, ``optimized``, or each design's
        label in snake_case), the seat PSD [(m/s^2)^2/Hz].
    design_file, design_algorithm : str or None
        The one compared design's vehicle file and the algorithm that produced it
        (reproduce).
    compared_designs : list of dict or None
        Each compared design: ``design`` (its label), ``file`` (None for a document).
    """

    command: ClassVar[str] = "sweep"

    method: str = "time"
    damping: str = "nonlinear"
    realisations: int = 1
    descriptions: dict = field(default_factory=dict)
    table4: list = field(default_factory=list)
    table4_average: list = field(default_factory=list)
    psd_speed_kmh: float = 60.0
    psd: list = field(default_factory=list)
    design_file: str | None = None
    design_algorithm: str | None = None
    compared_designs: list | None = None

    def header(self):
        head = {"method": self.method, "damping": self.damping,
                "realisations": self.realisations, "descriptions": self.descriptions}
        if self.design_file is not None:
            head["design_file"] = self.design_file
        if self.design_algorithm is not None:
            head["design_algorithm"] = self.design_algorithm
        head["psd_speed_kmh"] = self.psd_speed_kmh
        return head

    def sections(self):
        psd_units = {"frequency": "Hz", **{key: "(m/s^2)^2/Hz" for key in self.designs_keys()}}
        return {"table4": (self.table4, {"speed_kmh": "km/h"}),
                "table4_average": (self.table4_average, {"average": "%",
                                                         "standard_error": "%"}),
                "psd": (self.psd, psd_units),
                "compared_designs": (self.compared_designs, None)}

    @property
    def designs(self):
        """The design labels, ``Original`` first."""
        return list(dict.fromkeys(row["design"] for row in self.rows))

    def designs_keys(self):
        """The PSD record key of each design (``original``, ``optimized``, ...)."""
        return [snake(label) for label in self.designs]

    @property
    def speeds_kmh(self):
        """The swept speeds [km/h]."""
        return list(dict.fromkeys(row["speed_kmh"] for row in self.rows))

    def table4_wide(self):
        """The paper's layout of Table 4: (columns, rows, errors), a row per term and row label
        with a column ``<speed> km/h`` per speed and ``Average (%)``; rows and errors are
        records ``quantity`` (``f1 aw_seat [m/s^2]``), ``row`` and the columns. With several
        compared designs a fall-ratio row names its design: ``Fall ratio (%) of best-pso``."""
        columns = [f"{speed:g} km/h" for speed in self.speeds_kmh] + ["Average (%)"]
        several = len(self.designs) > 2
        averages = {(row["term"], row.get("design", "Optimized")): row
                    for row in self.table4_average}
        rows, errors = {}, {}
        for record in self.table4:
            fall = record["row"] == FALL_RATIO
            unit = record["unit"] if not fall else self._unit(record)
            label = f"{FALL_RATIO} of {record['design']}" if fall and several else record["row"]
            key = (f"{record['term']} {record['response']} [{unit}]", label)
            for table, name in ((rows, "value"), (errors, "standard_error")):
                entry = table.setdefault(key, {"quantity": key[0], "row": key[1],
                                               "Average (%)": None})
                entry[f"{record['speed_kmh']:g} km/h"] = record[name]
                if fall:
                    entry["Average (%)"] = averages[(record["term"], record.get(
                        "design", "Optimized"))]["average" if name == "value"
                                                 else "standard_error"]
        keys = ["quantity", "row", *columns]
        return columns, *([{key: entry[key] for key in keys} for entry in table.values()]
                          for table in (rows, errors))

    def _unit(self, record):
        """The response unit of a fall-ratio record's term (from its Original record)."""
        return next(r["unit"] for r in self.table4
                    if r["term"] == record["term"] and r["row"] == "Original")

    def plot(self):
        from ridecli.output import plots

        return plots.f_against_speed_figure(self)


#: Table 4's label of the fall-ratio rows.
FALL_RATIO = "Fall ratio (%)"
