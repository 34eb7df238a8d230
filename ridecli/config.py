"""YAML configuration of vehicle, road and run, validated by pydantic (the unit boundary).

Configs use SI units except speeds (km/h) and the power-law dampers' velocity unit (mm/s by
default, as in the paper); :func:`to_vehicle`, :func:`to_road` and :func:`to_run` convert them
once into the numeric objects the solvers use.

Every error becomes a :class:`ConfigError` with one line ``source: [a -> b] message``, naming the
file (or the ``--set`` override), the field path, what was expected and what was given.
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass
from importlib import resources
from types import UnionType
from typing import Annotated, Literal, Union, get_args, get_origin

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from ridecli import dampers, reading, road
from ridecli.errors import ConfigError, ModelError
from ridecli.reading import EXCERPT_LIMIT, excerpt
from ridecli.responses import RunSettings
from ridecli.vehicle import Body, Link, Point, Vehicle

ROAD_BODY = "road"
SECTIONS = ("vehicle", "road", "run", "optimise")

# The number types of every config field: a finite number (an int is accepted, a bool or a
# string is not), and integers that are not bools or floats.
Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]
PositiveFinite = Annotated[Finite, Field(gt=0)]
NonNegativeFinite = Annotated[Finite, Field(ge=0)]
StrictInt = Annotated[int, Field(strict=True)]
PositiveInt = Annotated[StrictInt, Field(gt=0)]
StrictBool = Annotated[bool, Field(strict=True)]

#: Largest |x| of a position along the vehicle [m]: ten times the longest road train.
POSITION_LIMIT = 1000.0
Position = Annotated[Finite, Field(ge=-POSITION_LIMIT, le=POSITION_LIMIT)]

#: Largest stiffness of a link [N/m]: thousands of times a truck tyre's (3.6e6 N/m).
STIFFNESS_LIMIT = 1e10
#: Largest damping coefficient [N s/m] (or power-law coefficient): 1e5 times a truck damper's.
DAMPING_LIMIT = 1e9
#: Largest velocity exponent of a power-law damper [-]: measured ones lie below 2; the
#: conversion of c1 between velocity units (1000^c3) overflows from c3 = 103 on.
EXPONENT_LIMIT = 4.0

#: Highest speed of a run [km/h]: above any road vehicle's.
SPEED_LIMIT = 400.0
#: Most road realisations of an evaluation: standard errors a thirtieth of one road's.
REALISATION_LIMIT = 1000
#: Most speeds one spec may expand to.
SPEED_COUNT_LIMIT = 1000


class Strict(BaseModel):
    """Base model: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class BodyConfig(Strict):
    """A rigid body."""

    mass: PositiveFinite = Field(description="[kg]")
    x: Position = Field(0.0, description="longitudinal position of the centre [m]")
    relative_to: str | None = Field(None, description="x is measured from this body's centre")
    pitch_inertia: PositiveFinite | None = Field(None, description="[kg m^2]; omit: no pitch DOF")


class PointConfig(Strict):
    """An attachment point: on a body (global x, or an offset from its centre) or the road.

    Without x or offset, an upper point is at its body's centre and a lower point directly
    under the upper one (links act vertically).
    """

    body: str = Field(description="body name, or 'road' for a road contact")
    x: Position | None = Field(None, description="global longitudinal position [m]")
    offset: Position | None = Field(None, description="signed position from the body centre [m]")

    @model_validator(mode="after")
    def _one_position(self):
        if self.x is not None and self.offset is not None:
            raise FieldsError("give x or offset, not both", ("x",), ("offset",))
        return self


class _Law(Strict):
    """A damper law: one that the damper model refuses is refused here, with the config's path
    and source."""

    @model_validator(mode="after")
    def _buildable(self):
        try:
            _damper(self)
        except ModelError as error:
            raise ValueError(str(error)) from None
        return self


class LinearLaw(_Law):
    """Viscous damper F = c v."""

    law: Literal["linear"]
    c: NonNegativeFinite = Field(le=DAMPING_LIMIT, description="[N s/m]")


class PowerLaw(_Law):
    """Eq. (5): F = c1 [1 + c2 sgn(v)] |v|^c3, v in velocity_unit."""

    law: Literal["power"]
    c1: PositiveFinite = Field(le=DAMPING_LIMIT, description="[N/(velocity_unit)^c3]")
    c2: Finite = Field(description="asymmetry, must exceed 1")
    c3: PositiveFinite = Field(le=EXPONENT_LIMIT, description="velocity exponent [-]")
    v_bleed: NonNegativeFinite = Field(1.0, description="bleed velocity, in velocity_unit")
    velocity_unit: Literal["mm/s", "m/s"] = "mm/s"

    @field_validator("c2")
    @classmethod
    def _c2_above_one(cls, value):
        if not value > 1.0:
            raise ValueError(
                "c2 must be greater than 1, otherwise the law does not oppose the motion in "
                "compression (eq. 5)"
            )
        return value


class TextbookLaw(_Law):
    """The textbook form F = c [1 + eta sgn(v)] sgn(v) |v|^n (c = c1 c2, eta = 1/c2)."""

    law: Literal["textbook"]
    c: PositiveFinite = Field(le=DAMPING_LIMIT, description="[N/(velocity_unit)^n]")
    eta: Finite = Field(gt=0.0, lt=1.0)
    n: PositiveFinite = Field(le=EXPONENT_LIMIT, description="velocity exponent [-]")
    v_bleed: NonNegativeFinite = 1.0
    velocity_unit: Literal["mm/s", "m/s"] = "mm/s"


class TableLaw(_Law):
    """Measured force-velocity points, piecewise-linear."""

    law: Literal["table"]
    velocity: list[Finite] = Field(min_length=2, description="increasing, in velocity_unit")
    force: list[Finite] = Field(min_length=2, description="[N]")
    velocity_unit: Literal["mm/s", "m/s"] = "m/s"


DamperLaw = Annotated[LinearLaw | PowerLaw | TextbookLaw | TableLaw, Field(discriminator="law")]

_VELOCITY_SCALE = {"mm/s": 1e3, "m/s": 1.0}


class LinkConfig(Strict):
    """A spring and damper between two points."""

    upper: PointConfig
    lower: PointConfig
    stiffness: PositiveFinite = Field(le=STIFFNESS_LIMIT, description="[N/m]")
    damping: NonNegativeFinite = Field(0.0, le=DAMPING_LIMIT,
                                       description="equivalent linear coefficient [N s/m]")
    damper: DamperLaw | None = Field(None, description="nonlinear law; omit for linear")
    axle: str | None = Field(None, description="tyres: axle group (default: the tyre's key)")


class ConstraintConfig(Strict):
    """Limits of the paper's constraints, eqs. (24)-(26)."""

    static_deflection_min: PositiveFinite = Field(0.05, description="eq. 24 [m]")
    static_deflection_max: PositiveFinite = Field(0.11, description="eq. 24 [m]")
    springs_per_axle: PositiveInt = Field(
        2, description="Interpretation: one-side stiffness K = k / springs_per_axle (eq. 24)"
    )
    stiffness_ratio_min: PositiveFinite = Field(0.6, description="eq. 24, times m_f/m_r [-]")
    stiffness_ratio_max: PositiveFinite = Field(0.8, description="eq. 24, times m_f/m_r [-]")
    front_frequency: tuple[PositiveFinite, PositiveFinite] = Field((1.5, 2.0),
                                                                   description="[Hz]")
    rear_frequency: tuple[PositiveFinite, PositiveFinite] = Field((1.7, 2.2), description="[Hz]")
    dtl_max: PositiveFinite = Field(1.0 / 3.0, description="eq. 26 [-]")


class VehicleConfig(Strict):
    """Bodies, links and the data the responses need."""

    name: str = ""
    gravity: PositiveFinite = Field(9.81, le=100.0, description="[m/s^2]; at most 100, ten "
                                    "times the Earth's")
    bodies: dict[str, BodyConfig]
    occupant: PointConfig
    static_load: dict[str, PositiveFinite] = Field(
        default_factory=dict, description="sprung mass carried by each axle group [kg]"
    )
    seat: LinkConfig | None = None
    cab_mount: dict[str, LinkConfig] = Field(default_factory=dict)
    suspension: dict[str, LinkConfig]
    tyre: dict[str, LinkConfig]
    constraints: ConstraintConfig = Field(default_factory=ConstraintConfig)

    @model_validator(mode="after")
    def _references(self):
        if ROAD_BODY in self.bodies:
            raise FieldsError(f"'{ROAD_BODY}' is reserved for road contacts, not a body name",
                              ("bodies", ROAD_BODY))
        for name, body in self.bodies.items():
            reference = self.bodies.get(body.relative_to) if body.relative_to else None
            where = ("bodies", name, "relative_to")
            if body.relative_to and reference is None:
                raise FieldsError(f"no body named {excerpt(body.relative_to)}", where)
            if reference is not None and reference.relative_to:
                raise FieldsError(f"{body.relative_to!r} is itself positioned relative to "
                                  "another body", where)
        for group, name, link in self.named_links():
            key = () if group == "seat" else (name,)  # the seat is one link, not a mapping
            for end in ("upper", "lower"):
                body = getattr(link, end).body
                if body != ROAD_BODY and body not in self.bodies:
                    raise FieldsError(f"no body named {excerpt(body)} (bodies: "
                                      f"{', '.join(self.bodies)})", (group, *key, end, "body"))
            if link.upper.body == ROAD_BODY:
                raise FieldsError("the upper point cannot be the road",
                                  (group, *key, "upper", "body"))
            if (link.lower.body == ROAD_BODY) != (group == "tyre"):
                raise FieldsError("only tyres stand on the road", (group, *key, "lower", "body"))
        for name, tyre in self.tyre.items():
            axle = tyre.axle or name
            if axle not in self.static_load:
                raise FieldsError(f"static_load has no entry for axle {excerpt(axle)}",
                                  ("static_load",), ("tyre", name))
        if self.occupant.body not in self.bodies:
            raise FieldsError(f"no body named {excerpt(self.occupant.body)}",
                              ("occupant", "body"))
        return self

    def named_links(self):
        """Yield ``(group, name, link)`` for every link, in assembly order."""
        if self.seat is not None:
            yield "seat", "driver", self.seat
        for group in ("cab_mount", "suspension", "tyre"):
            for name, link in getattr(self, group).items():
                yield group, name, link


class RoadConfig(Strict):
    """ISO 8608 road and how its profile is made."""

    road_class: Literal["A", "B", "C", "D", "E", "F", "G", "H"] | None = Field(
        "C", alias="class", description="ISO 8608 class"
    )
    gq_n0: PositiveFinite | None = Field(None, description="Gq(n0), overrides class [m^3]")
    n0: PositiveFinite = Field(0.1, description="[cycles/m]")
    nq: PositiveFinite = Field(0.011, description="cut-off of eq. 3 [cycles/m]")
    waviness: PositiveFinite = Field(2.0, description="[-]")
    method: Literal["ou", "spectral", "file"] = "ou"
    file: str | None = Field(None, description="CSV distance [m], elevation [m] (method file)")
    dx: PositiveFinite = Field(0.01, ge=1e-4, description="profile sample spacing [m]; at "
                               "least 0.1 mm, a thousandth of a tyre's contact length, below "
                               "which a profile only costs memory (10 million samples per km)")
    length: PositiveFinite | None = Field(None, description="profile length; default: as needed")
    n_min: PositiveFinite = Field(0.011, description="spectral: lowest harmonic [cycles/m]")
    n_max: PositiveFinite = Field(10.0, description="spectral: highest harmonic [cycles/m]")

    @model_validator(mode="after")
    def _consistent(self):
        if self.road_class is None and self.gq_n0 is None and self.method != "file":
            raise FieldsError("give a class (A-H) or gq_n0", ("class",), ("gq_n0",))
        if self.method == "file" and not self.file:
            raise FieldsError("method 'file' needs file: path to a CSV profile", ("method",),
                              ("file",))
        if self.method == "ou" and self.waviness != 2.0:
            raise FieldsError("method 'ou' (eq. 3) has waviness 2; use 'spectral' for another "
                              "w", ("method",), ("waviness",))
        if self.n_min >= self.n_max:
            raise FieldsError("n_min must be below n_max", ("n_min",), ("n_max",))
        return self


SpeedSpec = str | float | list[float]


class StrokeConfig(Strict):
    """The harmonic stroke at which eq. (8) turns a nonlinear damper into a linear one."""

    amplitude: PositiveFinite = Field(description="stroke amplitude X [m], 1e-6 to 1")
    frequency: PositiveFinite = Field(description="stroke frequency [Hz], 1e-3 to 1000")

    @field_validator("amplitude", "frequency")
    @classmethod
    def _within_range(cls, value, info):
        """eq. (8) divides by omega X^2, which underflows to 0 for tiny strokes."""
        lower, upper, unit = {"amplitude": (1e-6, 1.0, "m"),
                              "frequency": (1e-3, 1000.0, "Hz")}[info.field_name]
        if not lower <= value <= upper:
            raise ValueError(f"expected {lower:g} to {upper:g} {unit}")
        return value


#: The stroke at which ``compare-damping`` derives eq. (8) coefficients unless told otherwise:
#: a few millimetres near the frame's bounce and pitch modes (1.3-2.0 Hz), where the spec
#: (section 3) places the curves' agreement with Table 1. It gives about 12.6 and 17.1 kN s/m
#: for the paper's front and rear dampers.
DEFAULT_STROKE = {"amplitude": 0.005, "frequency": 1.5}


def parse_stroke(text, label="--equivalent-at"):
    """Parse ``amplitude=0.01,frequency=1.5`` ([m], [Hz]) into a validated StrokeConfig."""
    document = {}
    label = f"{label} {excerpt(text, quote=False)}"
    for item in text.split(","):
        key, equals, value = item.partition("=")
        if not equals or not key.strip():
            raise ConfigError(f"{label}: expected amplitude=<m>,frequency=<Hz>, "
                              f"got {excerpt(item)}")
        document[key.strip()] = _float_or_text(value.strip())
    try:
        return StrokeConfig.model_validate(document)
    except ValidationError as failure:
        first = failure.errors()[0]
        path = _path_text(_location(first["loc"])) or "stroke"
        message = _format_error(first, StrokeConfig)
        raise ConfigError(f"{label}: [{path}] {message}") from None


def _float_or_text(text):
    """The number a command-line value spells, else the text (for the error to quote)."""
    try:
        return float(text)
    except ValueError:
        return text


class RunConfig(Strict):
    """What to run."""

    speeds: SpeedSpec = Field([60.0], description="[km/h]: 60, '30,60,90' or '30:100:10'")
    duration: PositiveFinite = Field(60.0, le=3600.0, description="[s], transient included; "
                                     "at most an hour, sixty times the paper's runs")
    transient: NonNegativeFinite = Field(5.0, description="[s] discarded")
    time_step: PositiveFinite = Field(1e-3, ge=1e-6, description="[s]; at least 1 us, a "
                                      "thousandth of the step the convergence study needs")
    seed: StrictInt = Field(0, ge=0)
    realisations: PositiveInt = Field(1, le=REALISATION_LIMIT)
    method: Literal["time", "frequency", "statlin"] = "time"
    damping: Literal["nonlinear", "equivalent"] | None = Field(
        None, description="default: equivalent for method frequency, nonlinear otherwise"
    )
    equivalent_at: StrokeConfig | None = Field(
        None, description="equivalent damping from eq. (8) at this stroke instead of the "
        "links' damping coefficients"
    )

    @field_validator("speeds", mode="before")
    @classmethod
    def _parse_speeds(cls, value):
        return parse_speeds(value)

    @model_validator(mode="after")
    def _transient(self):
        if self.transient >= self.duration:
            raise FieldsError(
                f"transient ({self.transient} s) must be shorter than duration ({self.duration} s)",
                ("transient",), ("duration",))
        if self.time_step > 0.05:
            raise FieldsError(f"time_step must be at most 0.05 s, got {self.time_step}",
                              ("time_step",))
        if self.damping is None:
            self.damping = "equivalent" if self.method == "frequency" else "nonlinear"
        elif self.method == "frequency" and self.damping == "nonlinear":
            raise FieldsError(
                "method 'frequency' solves the linear model: use damping 'equivalent', or "
                "method 'statlin' or 'time' for the nonlinear dampers", ("method",), ("damping",))
        if self.equivalent_at is not None and self.damping != "equivalent":
            raise FieldsError("equivalent_at applies to damping 'equivalent' only",
                              ("equivalent_at",), ("damping",))
        return self


def parse_speeds(value):
    """Parse a speed spec: ``60``, ``30,60,90``, ``30:100:10`` (inclusive end) [km/h]."""
    if isinstance(value, bool):
        raise ValueError(f"expected speeds in km/h, got {value!r}")
    if isinstance(value, int | float):
        values = [_number(value)]
    elif isinstance(value, list):
        values = [_number(item) for item in value]
    elif isinstance(value, str):
        text = value.strip()
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError(f"expected a range start:stop:step, got {excerpt(value)}")
            start, stop, step = (_number(p) for p in parts)
            if step <= 0:
                raise ValueError(f"the step of {excerpt(value)} must be positive")
            if stop < start:
                raise ValueError(f"the range {excerpt(value)} is empty: stop is below start")
            values = _range(start, stop, step, value)
        else:
            values = [_number(p) for p in text.split(",") if p.strip()]
    else:
        raise ValueError(f"expected speeds in km/h, got {excerpt(value)}")
    if not values:
        raise ValueError(f"no speeds in {excerpt(value)}")
    if len(values) > SPEED_COUNT_LIMIT:
        raise ValueError(f"{len(values)} speeds; at most {SPEED_COUNT_LIMIT}")
    if any(not 0 < v <= SPEED_LIMIT for v in values):
        raise ValueError(f"speeds must be positive and at most {SPEED_LIMIT:g} km/h, "
                         f"got {excerpt(value)}")
    labels = [f"{v:g}" for v in values]  # how tables name a speed's column
    twice = next((label for i, label in enumerate(labels) if label in labels[:i]), None)
    if twice is not None:
        raise ValueError(f"expected distinct speeds ({twice} km/h more than once)")
    return [round(v, 9) for v in values]


def _range(start, stop, step, spec):
    """The speeds ``start, start + step, ...`` up to ``stop`` inclusive, refused before they
    are made when there would be more than :data:`SPEED_COUNT_LIMIT` [km/h]."""
    span = (stop - start) / step + 1e-9
    if not span < SPEED_COUNT_LIMIT:
        count = (f"{math.floor(span) + 1}" if span < 1e9 else f"{span:.3g}"
                 if math.isfinite(span) else "more than 1e308")  # not 300 digits
        raise ValueError(f"the range {excerpt(spec)} has {count} speeds; at most "
                         f"{SPEED_COUNT_LIMIT}")
    return [start + i * step for i in range(math.floor(span) + 1)]


def _number(text):
    """A float from a string or number (not a bool), with the error text speed specs need."""
    try:
        number = float(text) if not isinstance(text, bool) else None
    except (TypeError, ValueError, OverflowError):
        number = None
    if number is None:
        raise ValueError(f"expected a number, got {excerpt(text)}")
    if not math.isfinite(number):
        raise ValueError(f"expected a finite number, got {excerpt(text)}")
    return number


#: Units of design variables inferred from the last part of their config path.
VARIABLE_UNITS = {"stiffness": "N/m", "damping": "N s/m", "c2": "-", "c3": "-", "eta": "-",
                  "n": "-", "mass": "kg", "pitch_inertia": "kg m^2", "x": "m", "offset": "m"}


class VariableConfig(Strict):
    """One design variable: a vehicle config field and its bounds (in the config's units)."""

    path: str = Field(description="dotted vehicle config path, e.g. suspension.front.stiffness")
    lower: Finite
    upper: Finite
    unit: str | None = Field(None, description="default: inferred from the path")

    @model_validator(mode="after")
    def _ordered(self):
        if not self.lower < self.upper:
            raise ValueError(f"lower ({self.lower}) must be below upper ({self.upper})")
        last = self.path.rsplit(".", 1)[-1]
        if self.unit is None and last != "c1" and last not in VARIABLE_UNITS:
            raise ValueError(f"give the unit of {excerpt(self.path)} (none is known for "
                             f"{excerpt(last)})")
        return self


class ObjectiveConfig(Strict):
    """Eq. (22) and how it is evaluated."""

    mode: Literal["normalised", "raw"] = Field(
        "normalised", description="normalised: each fi over its value at the original design; "
        "raw: the plain sum of the SI values (m/s^2, m, m, -, -)")
    terms: dict[str, str] = Field(
        default_factory=lambda: {"f1": "aw_seat", "f2": "sws_front", "f3": "sws_rear",
                                 "f4": "dtl_front", "f5": "dtl_rear"},
        description="eq. (22)'s terms: name -> response key (SI: mm become m); default the "
        "paper's f1..f5; checked against the vehicle's responses")
    weights: dict[str, NonNegativeFinite] = Field(
        default_factory=dict, description="weight of each term, default 1")
    speeds: SpeedSpec = Field([60.0], description="[km/h]; the objective is the mean over them")
    method: Literal["statlin", "time"] = "statlin"
    realisations: PositiveInt = Field(1, le=REALISATION_LIMIT,
                                      description="frozen roads of the time method")

    @field_validator("speeds", mode="before")
    @classmethod
    def _parse_speeds(cls, value):
        return parse_speeds(value)

    @field_validator("terms")
    @classmethod
    def _some_terms(cls, value):
        if not value:
            raise ValueError("expected at least one term (name: response key, e.g. f1: "
                             "aw_seat), got none")
        return value

    @field_validator("weights")
    @classmethod
    def _weights_of_terms(cls, value, info):
        terms = info.data.get("terms")
        unknown = [name for name in value if terms is not None and name not in terms]
        if unknown:
            raise ValueError(f"expected weights of the terms ({', '.join(terms)}), got "
                             f"{', '.join(unknown)}")
        if terms and all(value.get(name, 1.0) == 0 for name in terms):
            raise ValueError("expected a positive weight of at least one term (with every "
                             "weight 0 the objective is 0 for every design), got all 0")
        return value


class SwarmConfig(Strict):
    """PSO parameters (``ridecli/optimise/swarm.py``)."""

    population: StrictInt = Field(40, ge=2)
    inertia: Finite = Field(0.7298, ge=0, lt=1)
    cognitive: NonNegativeFinite = 1.49618
    social: NonNegativeFinite = 1.49618
    velocity_clamp: Finite = Field(0.2, gt=0, le=1)


class CuckooConfig(Strict):
    """Cuckoo-search parameters (``ridecli/optimise/cuckoo.py``)."""

    nests: StrictInt = Field(25, ge=3)
    discovery: Finite = Field(0.25, gt=0, lt=1)
    step_scale: PositiveFinite = 1.0
    levy_exponent: Finite = Field(1.5, gt=0, le=2)


class GeneticConfig(Strict):
    """GA parameters (``ridecli/optimise/genetic.py``)."""

    population: StrictInt = Field(40, ge=4)
    crossover: Finite = Field(0.9, ge=0, le=1)
    eta_c: PositiveFinite = 15.0
    eta_m: PositiveFinite = 20.0
    mutation: Finite | None = Field(None, ge=0, le=1, description="default 1/n_var")
    elites: StrictInt = Field(2, ge=0)


class DirectConfig(Strict):
    """DIRECT parameters (``ridecli/optimise/direct.py``)."""

    penalty: PositiveFinite = 1000.0
    locally_biased: StrictBool = True
    eps: PositiveFinite = 1e-4


class DifferentialConfig(Strict):
    """Differential-evolution parameters (``ridecli/optimise/differential.py``)."""

    population: StrictInt = Field(40, ge=4)
    mutation: tuple[NonNegativeFinite, NonNegativeFinite] = (0.5, 1.0)
    recombination: Finite = Field(0.7, ge=0, le=1)
    penalty: PositiveFinite = 1000.0


class AlgorithmsConfig(Strict):
    """Parameters of every algorithm."""

    pso: SwarmConfig = Field(default_factory=SwarmConfig)
    cs: CuckooConfig = Field(default_factory=CuckooConfig)
    ga: GeneticConfig = Field(default_factory=GeneticConfig)
    direct: DirectConfig = Field(default_factory=DirectConfig)
    de: DifferentialConfig = Field(default_factory=DifferentialConfig)


class OptimiseConfig(Strict):
    """The optimisation problem and its algorithms (spec section 6)."""

    variables: dict[str, VariableConfig]
    objective: ObjectiveConfig = Field(default_factory=ObjectiveConfig)
    budget: PositiveInt = Field(2000, description="model evaluations per algorithm")
    final_realisations: PositiveInt = Field(
        8, le=REALISATION_LIMIT, description="time-domain realisations of the final "
        "re-evaluation")
    workers: PositiveInt = Field(1, le=256, description="local processes evaluating each "
                                 "batch; at most 256, more than any host has cores")
    algorithms: AlgorithmsConfig = Field(default_factory=AlgorithmsConfig)

    @model_validator(mode="after")
    def _variables(self):
        if not self.variables:
            raise FieldsError("give at least one design variable", ("variables",))
        return self


MODELS = {"vehicle": VehicleConfig, "road": RoadConfig, "run": RunConfig,
          "optimise": OptimiseConfig}


class Refused(yaml.MarkedYAMLError):
    """YAML that is well formed but refused: too deep, too many aliases, too large once its
    aliases are expanded, or a mapping with a key given twice."""


class _Loader(yaml.SafeLoader):
    """``yaml.safe_load`` without YAML 1.1's base-60 numbers (``30:40:10`` is a speed range, not
    the integer 110410), and with limits that a config never reaches but a hostile file does:
    a few hundred bytes of nested aliases ("billion laughs") expand to billions of values."""

    #: Most alias references (``*name``) in one document.
    MAX_ALIASES = 100
    #: Most values in a document with every alias expanded.
    MAX_VALUES = 100_000
    #: Deepest nesting of lists and mappings (Python's recursion ends near 1000).
    MAX_DEPTH = 64

    def __init__(self, stream):
        super().__init__(stream)
        self._aliases = 0
        self._depth = 0

    def compose_node(self, parent, index):
        """Compose a node, counting aliases and depth, weighing each node by its expanded size."""
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            self._aliases += 1
            if self._aliases > self.MAX_ALIASES:
                raise Refused(problem=f"more than {self.MAX_ALIASES} aliases", problem_mark=mark)
            node = super().compose_node(parent, index)
            if not hasattr(node, "weight"):  # its anchor's node is still being composed
                raise Refused(problem="an alias inside the value it refers to (a recursive "
                              "alias)", problem_mark=mark)
            return node
        mark = self.peek_event().start_mark
        self._depth += 1
        if self._depth > self.MAX_DEPTH:
            raise Refused(problem=f"nested deeper than {self.MAX_DEPTH} levels",
                          problem_mark=mark)
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        node.weight = 1 + sum(child.weight for child in _children(node))
        if node.weight > self.MAX_VALUES:
            raise Refused(problem=f"more than {self.MAX_VALUES} values once its aliases are "
                          "expanded", problem_mark=mark)
        return node

    def construct_mapping(self, node, deep=False):
        """A mapping whose keys are each given once (a repeated key is not silently dropped)."""
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                if not isinstance(key_node, yaml.ScalarNode) or key_node.tag == _MERGE:
                    continue
                key = self.construct_object(key_node)
                if key in seen:
                    raise Refused(problem=f"key {excerpt(key)} given twice (first at line "
                                  f"{seen[key] + 1})", problem_mark=key_node.start_mark)
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


_MERGE = "tag:yaml.org,2002:merge"


def _children(node):
    """The child nodes of a YAML node (keys and values of a mapping)."""
    if isinstance(node, yaml.SequenceNode):
        return node.value
    if isinstance(node, yaml.MappingNode):
        return [child for pair in node.value for child in pair]
    return ()


_COLON_NUMBERS = re.compile(r"^[-+]?[0-9][0-9_.]*(?::[0-9_.]*)+$")
#: Floats with an exponent that YAML 1.1 reads as strings (``1e-3``, ``4.1e5``) but YAML 1.2
#: and every user read as numbers: strict number fields would refuse the strings.
_NUMBER_STARTS = tuple("+-.0123456789")
_EXPONENT_FLOATS = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")
_Loader.yaml_implicit_resolvers = {
    first: [("tag:yaml.org,2002:str", _COLON_NUMBERS),
            *([("tag:yaml.org,2002:float", _EXPONENT_FLOATS)] if first in _NUMBER_STARTS else []),
            *resolvers]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}


def _safe_load(text):
    """Parse YAML text with :class:`_Loader`.

    Raises
    ------
    yaml.YAMLError
        Malformed or refused YAML; also for an integer beyond Python's 4300 digits.
    """
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except ValueError as error:  # an integer of too many digits, a date such as 2001-13-45
        raise Refused(problem=excerpt(str(error).split(";")[0], 100, quote=False)) from None


# ----------------------------------------------------------------------------- loading


def default_document(section):
    """The built-in default YAML of a section, as a dict."""
    text = resources.files("ridecli").joinpath("defaults", f"{section}.yaml").read_text()
    return _safe_load(text)


def yaml_text(document, header=""):
    """YAML text of a document (block style, keys in order), after ``header`` comment lines."""
    comments = "".join(f"# {line}\n" for line in header.splitlines())
    return comments + yaml.safe_dump(document, sort_keys=False, default_flow_style=None,
                                     width=100)


def read_yaml(path):
    """Read a YAML mapping from ``path`` (see :func:`ridecli.reading.read_text`); errors name
    the file."""
    text = reading.read_text(path)
    try:
        data = _safe_load(text)
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: {_yaml_problem(error)}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of fields, got {type(data).__name__}")
    return data


def _yaml_problem(error):
    """What is wrong with a YAML text, and where."""
    mark = getattr(error, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
    problem = getattr(error, "problem", None) or "invalid YAML"
    kind = "refused" if isinstance(error, Refused) else "malformed"
    return f"{kind} YAML{where}: {problem}"


def option_label(key, value):
    """How errors name a command-line option of a run field: ``--time-step 0.002``,
    ``--duration 2`` (an integral float without ``.0``, as it was most likely typed)."""
    text = repr(value) if isinstance(value, float) else str(value)
    return f"--{key.replace('_', '-')} {text.removesuffix('.0')}"


@dataclass
class Override:
    """One override of a config field, from ``--set section.path=value`` or an option.

    Attributes
    ----------
    label : str
        How errors name it, e.g. ``--set road.class=B`` or ``--speeds 100:30:10``.
    """

    label: str
    section: str
    path: tuple
    value: object


def parse_override(text):
    """Parse ``dotted.path=value``; the value is read as YAML (numbers, lists, strings).

    Paths starting with ``road.`` or ``run.`` address those configs; any other path (optionally
    starting with ``vehicle.``) addresses the vehicle.
    """
    key, equals, raw = text.partition("=")
    label = f"--set {excerpt(key, quote=False)}{equals}{excerpt(raw, quote=False)}"
    if not equals:
        raise ConfigError(f"{label}: expected dotted.path=value")
    parts = tuple(p for p in key.strip().split("."))
    if not parts or any(not p for p in parts):
        raise ConfigError(f"{label}: malformed path {excerpt(key)}")
    section = parts[0] if parts[0] in SECTIONS else "vehicle"
    path = parts[1:] if parts[0] in SECTIONS else parts
    if not path:
        raise ConfigError(f"{label}: give a field inside {section!r}")
    try:
        value = _safe_load(raw) if raw.strip() else ""
    except Refused as error:
        raise ConfigError(f"{label}: {_yaml_problem(error)}") from None
    except yaml.YAMLError:
        value = raw
    return Override(label=label, section=section, path=path, value=value)


def _apply(document, override):
    """Set one override in a document (a nested dict)."""
    node = document
    for depth, key in enumerate(override.path[:-1]):
        child = node.get(key) if isinstance(node, dict) else None
        if child is None:
            child = {}
            node[key] = child
        if not isinstance(child, dict):
            where = ".".join(override.path[: depth + 1])
            raise ConfigError(f"{override.label}: {where} is not a mapping")
        node = child
    node[override.path[-1]] = override.value


#: Damper law models by their ``law`` tag, the discriminator of :data:`DamperLaw`.
_LAW_MODELS = {get_args(model.model_fields["law"].annotation)[0]: model
               for model in get_args(get_args(DamperLaw)[0])}


def _location(loc):
    """Field path of a pydantic error location, without union-member tags."""
    parts = []
    for item in loc:
        if isinstance(item, str) and ("[" in item or "-" in item):
            continue  # a union member's type name, e.g. 'list[float]', 'function-after'
        if parts and parts[-1] == "damper" and item in _LAW_MODELS:
            continue  # the discriminator value of the damper law
        parts.append(str(item))
    return parts


def _model_at(model, loc):
    """The config model a pydantic error location points into, or None."""
    current = model
    for item in loc:
        current = _unwrap(current)
        if isinstance(current, type) and issubclass(current, BaseModel):
            field = current.model_fields.get(item)
            if field is None:
                field = next((f for f in current.model_fields.values() if f.alias == item), None)
            if field is None:
                return None
            current = field.annotation
        elif get_origin(current) is dict:
            current = get_args(current)[1]
        elif get_origin(current) in (Union, UnionType) and item in _LAW_MODELS:
            current = _LAW_MODELS[item]  # the damper law union, entered by its tag
        else:
            return None
    current = _unwrap(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unwrap(annotation):
    """Strip ``Annotated[X, ...]`` and ``X | None`` down to ``X``."""
    while True:
        arguments = get_args(annotation)
        if get_origin(annotation) is Annotated:
            annotation = arguments[0]
        elif (get_origin(annotation) in (Union, UnionType) and len(arguments) == 2
              and type(None) in arguments):
            annotation = next(a for a in arguments if a is not type(None))
        else:
            return annotation


def _format_error(error, model, unknown=None):
    """The message of one pydantic error: what was expected and what was given.

    ``unknown`` names the unknown field when the path shown goes on beyond it (an override's).
    """
    kind = error["type"]
    given = error.get("input")
    if kind == "extra_forbidden":
        parent = _model_at(model, error["loc"][:-1])
        field = f" {excerpt(unknown)}" if unknown is not None else ""
        if parent is None:
            return f"unknown field{field} (not part of this config)"
        names = [f.alias or name for name, f in parent.model_fields.items()]
        return f"unknown field{field}; expected one of: {', '.join(names)}"
    if kind == "missing":
        return "required field is missing"
    message = error["msg"]
    if message.startswith("Value error, "):
        message = message[len("Value error, "):]
    if isinstance(given, dict) or f"got {excerpt(given)}" in message:
        return message  # a mapping is not quoted, and a quoted value not twice
    return f"{message}, got {excerpt(given)}"


class FieldsError(ValueError):
    """A model validator's error about the fields at ``paths`` (tuples of keys, relative to the
    model), so that the message names them and whoever set them: a file or an override."""

    def __init__(self, message, *paths):
        super().__init__(message)
        self.paths = paths


def _shared(parts, path):
    """Number of leading keys two field paths share."""
    count = 0
    for mine, theirs in zip(parts, path, strict=False):
        if mine != theirs:
            break
        count += 1
    return count


def _owner(parts, overrides, kind):
    """The last override that set the field at ``parts`` (the field itself, one inside it, or
    the unknown field it created); failing that, for one field's error, the last override of
    a sibling or a child of the field, which it may have left incomplete."""
    exact = nearby = None
    for override in overrides:
        shared = _shared(parts, override.path)
        if shared == len(override.path) or (kind == "extra_forbidden" and shared == len(parts)):
            exact = override
        elif kind != "fields" and parts and shared >= len(parts) - 1 >= 1:
            nearby = override
    return exact or nearby


def _label(override):
    """How an error names an override: its label, an option's long value cut to an excerpt."""
    return excerpt(override.label, 2 * EXCERPT_LIMIT, quote=False)


def _path_text(parts):
    """``a -> b -> c``, each key cut to an excerpt."""
    return " -> ".join(excerpt(part, quote=False) for part in parts)


def _describe(error, model, section, source, overrides):
    """``origin: [path] message`` of one pydantic error."""
    parts = _location(error["loc"])
    fields = getattr(error.get("ctx", {}).get("error"), "paths", ())
    if fields:
        paths = [(*parts, *field) for field in fields]
        owners = [_owner(path, overrides, "fields") for path in paths]
        origins = [_label(o) for o in owners if o is not None]
        origins += [source] if None in owners else []
        origin = " and ".join(dict.fromkeys(origins))
        return f"{origin}: [{', '.join(map(_path_text, paths))}] {_format_error(error, model)}"
    owner = _owner(parts, overrides, error["type"])
    origin = _label(owner) if owner is not None else source
    unknown = None
    if error["type"] == "extra_forbidden" and owner is not None and owner.path[len(parts):]:
        parts, unknown = owner.path, parts[-1]  # the whole path given, failing at ``unknown``
    path = _path_text(parts) if parts else section
    message = _format_error(error, model, unknown)
    if (error["type"] == "extra_forbidden" and owner is not None and section == "vehicle"
            and len(error["loc"]) == 1):  # a path without a section is the vehicle's
        message += " (or a section: road, run, optimise)"
    return f"{origin}: [{path}] {message}"


def validate(section, document, source, overrides=()):
    """Validate a section's document; raise ConfigError naming the source and field path."""
    model = MODELS[section]
    try:
        return model.model_validate(document)
    except ValidationError as failure:
        errors = failure.errors()
        more = len(errors) - 1
        suffix = f" (and {more} more error{'s' if more > 1 else ''})" if more else ""
        message = _describe(errors[0], model, section, source, overrides)
        raise ConfigError(f"{message}{suffix}") from None


def load(section, path=None, overrides=()):
    """Load a section from a YAML file (or the built-in default) with overrides applied.

    Returns
    -------
    (pydantic model, dict)
        The validated config and its fully resolved document.
    """
    if path is None:
        document, source = default_document(section), f"built-in {section} config"
    else:
        document, source = read_yaml(path), str(path)
    document = copy.deepcopy(document)
    mine = [o for o in overrides if o.section == section]
    for override in mine:
        _apply(document, override)
    config = validate(section, document, source, mine)
    return config, config.model_dump(mode="json", by_alias=True, exclude_none=True)


# ----------------------------------------------------------------------------- conversion


def _missing(document, path):
    """`` (the vehicle has no a.b; its a: x, y)`` for a path the document lacks, else ''."""
    node = document
    for depth, key in enumerate(path):
        if not isinstance(node, dict):
            return ""
        if key not in node:
            where = ".".join(path[:depth])
            return (f" (the vehicle has no {'.'.join(path[:depth + 1])}; its "
                    f"{where or 'config'} has: {', '.join(map(str, node)) or 'nothing'})")
        node = node[key]
    return ""


class VehicleBuilder:
    """Vehicles from design values at config paths: the bridge from a design vector to the
    model, validated like any vehicle file (picklable, for worker processes).

    Parameters
    ----------
    document : dict
        A resolved vehicle document.
    variables : dict
        Name -> :class:`VariableConfig`.
    source : str
        How errors name the variables, e.g. the optimise config's file.
    """

    def __init__(self, document, variables, source="optimise config"):
        self.document = copy.deepcopy(document)
        self.names = list(variables)
        self.paths = [tuple(v.path.split(".")) for v in variables.values()]
        self.original = []
        for name, path in zip(self.names, self.paths, strict=True):
            node = self.document
            for key in path:
                node = node.get(key) if isinstance(node, dict) else None
            if isinstance(node, bool) or not isinstance(node, int | float):
                raise ConfigError(f"{source}: [variables -> {name} -> path] "
                                  f"{'.'.join(path)} is not a number in the vehicle config"
                                  f"{_missing(self.document, path)}")
            self.original.append(float(node))

    def units(self, variables):
        """Unit of each variable: given, or inferred from its path and the vehicle config."""
        found = []
        for variable, path in zip(variables.values(), self.paths, strict=True):
            if variable.unit is not None:
                found.append(variable.unit)
            elif path[-1] == "c1":
                node = self.document
                for key in path[:-1]:
                    node = node[key]
                found.append(f"N/({node.get('velocity_unit', 'mm/s')})^c3")
            else:
                found.append(VARIABLE_UNITS[path[-1]])
        return found

    def document_of(self, values):
        """The vehicle document with the design's values set."""
        document = copy.deepcopy(self.document)
        for path, value in zip(self.paths, values, strict=True):
            node = document
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = float(value)
        return document

    def config(self, values, source="design"):
        """Validated vehicle config of a design."""
        return validate("vehicle", self.document_of(values), source)

    def __call__(self, values):
        """Numeric vehicle of a design."""
        return to_vehicle(self.config(values))



def _damper(law):
    """Numeric damper law (SI) from its config: the velocity unit is converted here."""
    if law is None:
        return None
    if isinstance(law, LinearLaw):
        return dampers.LinearDamper(law.c)
    scale = _VELOCITY_SCALE[law.velocity_unit]
    if isinstance(law, PowerLaw):
        return dampers.PowerLawDamper.from_paper(law.c1, law.c2, law.c3, law.v_bleed, scale)
    if isinstance(law, TextbookLaw):
        return dampers.PowerLawDamper.from_textbook(law.c, law.eta, law.n, law.v_bleed, scale)
    return dampers.TableDamper(tuple(v / scale for v in law.velocity), tuple(law.force))


def _point(point, bodies, below=None):
    """Numeric point: global x from x, from an offset, under ``below`` [m], or the centre."""
    body = None if point.body == ROAD_BODY else point.body
    if point.x is not None:
        return Point(body, float(point.x))
    if point.offset is not None and body is not None:
        return Point(body, float(bodies[body].x + point.offset))
    if below is not None:
        return Point(body, float(below))
    return Point(body, float(bodies[body].x))


def to_vehicle(config):
    """Convert a validated :class:`VehicleConfig` into a numeric :class:`Vehicle`."""
    bodies = {}
    for name, body in config.bodies.items():
        x = body.x + (config.bodies[body.relative_to].x if body.relative_to else 0.0)
        bodies[name] = Body(name, body.mass, x, body.pitch_inertia)
    links = []
    for group, name, link in config.named_links():
        upper = _point(link.upper, bodies)
        lower = _point(link.lower, bodies, below=upper.x)
        links.append(
            Link(
                name=f"{group}.{name}",
                role=group,
                upper=upper,
                lower=lower,
                stiffness=link.stiffness,
                damping=link.damping,
                damper=_damper(link.damper),  # a law the model refuses failed validation
                axle=(link.axle or name) if group == "tyre" else None,
            )
        )
    return Vehicle(
        bodies=tuple(bodies.values()),
        links=tuple(links),
        occupant=_point(config.occupant, bodies),
        static_load=dict(config.static_load),
        gravity=config.gravity,
    )


def to_road(config):
    """Convert a validated :class:`RoadConfig` into a road model."""
    if config.method == "file":
        return road.read_profile_csv(config.file)
    gq = config.gq_n0 if config.gq_n0 is not None else road.ISO_8608_CLASSES[config.road_class]
    spectrum = road.RoadSpectrum(gq, config.n0, config.nq, config.waviness)
    if config.method == "ou":
        return road.OrnsteinUhlenbeckRoad(spectrum)
    return road.SpectralRoad(spectrum, config.n_min, config.n_max)


def to_run(config):
    """Convert a validated :class:`RunConfig` into :class:`RunSettings` (km/h -> m/s)."""
    return RunSettings(
        speeds=np.asarray(config.speeds, dtype=float) / 3.6,
        duration=config.duration,
        transient=config.transient,
        time_step=config.time_step,
        seed=config.seed,
        realisations=config.realisations,
        method=config.method,
        damping=config.damping,
    )
