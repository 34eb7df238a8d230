"""The pareto config's schema: design variables, the objectives (response keys, each
minimised), the constraints kept, how designs are evaluated and the multi-objective
algorithm's budget (``ride pareto``)."""

from __future__ import annotations

import re
from typing import Literal

from pydantic import Field, field_validator, model_validator

from ridecli.config.fields import (
    REALISATION_LIMIT,
    FieldsError,
    PositiveInt,
    SpeedSpec,
    Strict,
    StrictInt,
    parse_speeds,
)
from ridecli.config.optimise import ConditionsConfig, VariableConfig

#: The issue's default: f1 vs (f2 + f3) vs (f4 + f5).
DEFAULT_OBJECTIVES = ["aw_seat", "sws_front+sws_rear", "dtl_front+dtl_rear"]

_PART = re.compile(r"([a-z][a-z0-9_]*)(?:@([0-9]+(?:\.[0-9]*)?))?")


def objective_parts(objective):
    """What an objective sums: (response key, speed [km/h] or None for the mean over the
    objective speeds) per ``+`` part (``aw_seat@80+aw_seat@40``, ``sws_front+sws_rear``)."""
    parts = []
    for text in objective.split("+"):
        match = _PART.fullmatch(text.strip())
        parts.append((text.strip(), None) if match is None else
                     (match[1], None if match[2] is None else float(match[2])))
    return parts


def objective_keys(objective):
    """The response keys an objective sums (``sws_front+sws_rear`` -> both)."""
    return [key for key, _ in objective_parts(objective)]


class ParetoConfig(Strict):
    """A multi-objective design study (NSGA-II, or NSGA-III for three or more objectives)."""

    variables: dict[str, VariableConfig]
    objectives: list[str] = Field(
        default_factory=lambda: list(DEFAULT_OBJECTIVES),
        description="each minimised: a response key (aw_seat, sws_front, dtl_rear, ...), the "
        "mean over the speeds, or key@speed at one of them (aw_seat@80); + sums parts of one "
        "unit (sws_front+sws_rear)")
    constraints: list[str] | None = Field(
        None, description="the constraints of eqs. (24)-(26) kept (names as ride simulate "
        "reports them, or eq. (26)'s without @speed: at every speed); default all the vehicle "
        "has; [] none")
    speeds: SpeedSpec = Field([60.0], description="[km/h]; each objective is its mean over them")
    method: Literal["statlin", "time", "frequency"] = "statlin"
    damping: Literal["nonlinear", "equivalent"] = "nonlinear"
    realisations: PositiveInt = Field(1, le=REALISATION_LIMIT,
                                      description="frozen roads of the time method")
    algorithm: Literal["auto", "nsga2", "nsga3"] = Field(
        "auto", description="auto: NSGA-II for two objectives, NSGA-III for more")
    population: StrictInt = Field(40, ge=4, le=10000, description="designs per generation")
    budget: PositiveInt = Field(2000, description="model evaluations, exactly")
    workers: PositiveInt = Field(1, le=256, description="local processes evaluating each batch")
    conditions: ConditionsConfig | None = Field(
        None, description="operating-condition set (as ride optimise's): each objective the "
        "aggregate over the conditions, every kept constraint at every condition; absent: the "
        "one condition of the vehicle and road configs at the speeds")

    @field_validator("speeds", mode="before")
    @classmethod
    def _parse_speeds(cls, value):
        return parse_speeds(value)

    @field_validator("objectives", mode="before")
    @classmethod
    def _split(cls, value):
        if isinstance(value, str):  # --objectives aw_seat,dtl_rear
            value = [part for part in value.split(",")]
        return value

    @field_validator("objectives")
    @classmethod
    def _objectives(cls, value):
        if len(value) < 2:
            raise ValueError("expected at least two objectives (a front needs a trade-off)")
        for objective in value:
            for part in objective.split("+"):
                if not _PART.fullmatch(part.strip()):
                    raise ValueError("expected response keys such as aw_seat, aw_seat@80 (at "
                                     "one objective speed [km/h]), or sums of them such as "
                                     "sws_front+sws_rear")
        if len(set(value)) < len(value):
            raise ValueError("expected each objective once")
        return [objective.replace(" ", "") for objective in value]

    @model_validator(mode="after")
    def _consistent(self):
        if not self.variables:
            raise FieldsError("give at least one design variable", ("variables",))
        seen = {}
        for i, objective in enumerate(self.objectives):
            for _, speed in objective_parts(objective):
                if speed is not None and speed not in self.speeds:
                    known = ", ".join(f"{v:g}" for v in self.speeds)
                    raise FieldsError(f"objective {objective}: expected a speed among the "
                                      f"objective speeds ({known} km/h), got {speed:g}",
                                      ("objectives", i))
            same = seen.setdefault(self._meaning(objective, i), objective)
            if same != objective:
                raise FieldsError(f"expected each objective once, got {objective}, the same as "
                                  f"{same} at these speeds", ("objectives", i))
        if self.conditions is not None:
            self._conditions()
        if self.method == "frequency" and self.damping == "nonlinear":
            raise FieldsError("method 'frequency' solves the linear model: use damping "
                              "'equivalent', or method 'statlin' or 'time' for the nonlinear "
                              "dampers", ("method",), ("damping",))
        if (self.algorithm == "nsga3" or self.algorithm == "auto" and len(self.objectives) > 2) \
                and self.population < len(self.objectives):
            raise FieldsError(f"NSGA-III needs a population of at least one design per "
                              f"objective ({len(self.objectives)}), got {self.population}",
                              ("population",))
        return self

    def _meaning(self, objective, index):
        """What an objective sums, independent of how it is written: its (key, speed) parts as
        a set, where with one objective speed ``key`` (the mean over the speeds) is
        ``key@speed``; a part given twice is refused."""
        parts = [(key, self.speeds[0] if speed is None and len(self.speeds) == 1 else speed)
                 for key, speed in objective_parts(objective)]
        if len(set(parts)) < len(parts):
            raise FieldsError(f"objective {objective}: expected each part once",
                              ("objectives", index))
        return frozenset(parts)

    def _conditions(self):
        """Each condition has one speed: no ``@speed`` objectives; a weight per speed."""
        for i, objective in enumerate(self.objectives):
            if any(speed is not None for _, speed in objective_parts(objective)):
                raise FieldsError(f"objective {objective}: expected no @speed with conditions "
                                  f"(each condition is one speed), got one", ("objectives", i))
        for i, name in enumerate(self.constraints or ()):
            if re.search(r"@[^@]*km/h$", name):
                raise FieldsError(f"constraint {name}: expected no @speed with conditions (each "
                                  "condition is one speed; the name without it keeps the "
                                  "constraint at every condition), got one",
                                  ("constraints", i))
        weights = self.conditions.speed_weights
        if weights is not None:
            if len(weights) != len(self.speeds):
                raise FieldsError(f"expected a weight per speed ({len(self.speeds)}), got "
                                  f"{len(weights)}", ("conditions", "speed_weights"))
            if not any(weights):
                raise FieldsError("expected a positive weight of at least one speed, got all "
                                  "0", ("conditions", "speed_weights"))
