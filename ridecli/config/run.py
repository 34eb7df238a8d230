"""The run config's schema: speeds, duration, method, damping, and the stroke of eq. (8)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from ridecli.config.fields import (
    REALISATION_LIMIT,
    FieldsError,
    NonNegativeFinite,
    PositiveFinite,
    PositiveInt,
    SpeedSpec,
    Strict,
    StrictInt,
    parse_speeds,
)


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
    executor: Literal["serial", "processes", "dask"] | None = Field(
        None, description="where batches of designs are evaluated: this process, local "
        "processes (workers), or a Dask cluster; default processes with workers > 1, dask "
        "with a scheduler, else serial with optimise's algorithms and reproduce's "
        "independent stages side by side, one process per core (serial given: in turn). "
        "Results do not depend on it")
    scheduler: str | None = Field(
        None, description="a Dask scheduler's address, "
        "e.g. tcp://head-node:8786 (default with executor dask: a cluster on this machine)")

    @field_validator("scheduler")
    @classmethod
    def _address(cls, value):
        if value is not None and (not value or any(c.isspace() for c in value)):
            raise ValueError("expected an address such as tcp://head-node:8786")
        return value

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
        if self.scheduler is not None and self.executor in ("serial", "processes"):
            raise FieldsError(f"a scheduler needs executor 'dask', not {self.executor!r}",
                              ("scheduler",), ("executor",))
        if self.equivalent_at is not None and self.damping != "equivalent":
            raise FieldsError("equivalent_at applies to damping 'equivalent' only",
                              ("equivalent_at",), ("damping",))
        return self
