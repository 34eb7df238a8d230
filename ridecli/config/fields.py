"""What every config schema is made of: finite strict numbers and their limits, speed specs,
the strict base model, and :class:`FieldsError`, a validator's error naming its fields.

Speeds are km/h; every other quantity is SI.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from ridecli.reading import excerpt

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
    """Base model: unknown keys are errors.

    Each model's validator is built at its first validation (``defer_build``), not when this
    package is imported: a command pays only for the sections it validates (``import
    ridecli.config`` 0.349 s against 0.387 s, floor 0.284 s; ``ride simulate --method
    frequency`` unchanged at 0.70 s: medians of 9 and 7 new interpreters, alternating with
    the previous commit, 2026-12-17). Messages and values are the same.
    """

    model_config = ConfigDict(extra="forbid", populate_by_name=True, defer_build=True)


class FieldsError(ValueError):
    """A model validator's error about the fields at ``paths`` (tuples of keys, relative to the
    model), so that the message names them and whoever set them: a file or an override."""

    def __init__(self, message, *paths):
        super().__init__(message)
        self.paths = paths


SpeedSpec = str | float | list[float]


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
