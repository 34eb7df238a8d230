"""The optimise config's schema: design variables, eq. (22)'s objective, the budget and every
algorithm's parameters (spec section 6)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from ridecli.algorithms import (
    CovarianceMatrixAdaptation,
    CuckooSearch,
    DifferentialEvolution,
    Direct,
    GeneticAlgorithm,
    ParticleSwarm,
)
from ridecli.config.fields import (
    REALISATION_LIMIT,
    FieldsError,
    Finite,
    NonNegativeFinite,
    PositiveFinite,
    PositiveInt,
    SpeedSpec,
    Strict,
    StrictBool,
    StrictInt,
    parse_speeds,
)
from ridecli.reading import excerpt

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
    """PSO parameters (``ridecli/algorithms/swarm.py``)."""

    population: StrictInt = Field(ParticleSwarm.population, ge=2)
    inertia: Finite = Field(ParticleSwarm.inertia, ge=0, lt=1)
    cognitive: NonNegativeFinite = ParticleSwarm.cognitive
    social: NonNegativeFinite = ParticleSwarm.social
    velocity_clamp: Finite = Field(ParticleSwarm.velocity_clamp, gt=0, le=1)


class CuckooConfig(Strict):
    """Cuckoo-search parameters (``ridecli/algorithms/cuckoo.py``)."""

    nests: StrictInt = Field(CuckooSearch.nests, ge=3)
    discovery: Finite = Field(CuckooSearch.discovery, gt=0, lt=1)
    step_scale: PositiveFinite = CuckooSearch.step_scale
    levy_exponent: Finite = Field(CuckooSearch.levy_exponent, gt=0, le=2)


class GeneticConfig(Strict):
    """GA parameters (``ridecli/algorithms/genetic.py``)."""

    population: StrictInt = Field(GeneticAlgorithm.population, ge=4)
    crossover: Finite = Field(GeneticAlgorithm.crossover, ge=0, le=1)
    eta_c: PositiveFinite = GeneticAlgorithm.eta_c
    eta_m: PositiveFinite = GeneticAlgorithm.eta_m
    mutation: Finite | None = Field(GeneticAlgorithm.mutation, ge=0, le=1,
                                    description="default 1/n_var")
    elites: StrictInt = Field(GeneticAlgorithm.elites, ge=0)


class DirectConfig(Strict):
    """DIRECT parameters (``ridecli/algorithms/direct.py``)."""

    penalty: PositiveFinite = Direct.penalty
    locally_biased: StrictBool = Direct.locally_biased
    eps: PositiveFinite = Direct.eps


class DifferentialConfig(Strict):
    """Differential-evolution parameters (``ridecli/algorithms/differential.py``)."""

    population: StrictInt = Field(DifferentialEvolution.population, ge=4)
    mutation: tuple[NonNegativeFinite, NonNegativeFinite] = DifferentialEvolution.mutation
    recombination: Finite = Field(DifferentialEvolution.recombination, ge=0, le=1)
    constraints: Literal["deb", "penalty"] = Field(
        DifferentialEvolution.constraints, description="deb: Deb's feasibility rules; "
        "penalty: objective + penalty x violation")
    penalty: PositiveFinite = Field(DifferentialEvolution.penalty,
                                    description="with constraints: penalty only")


class CmaesConfig(Strict):
    """CMA-ES parameters (``ridecli/algorithms/cmaes.py``)."""

    population: StrictInt | None = Field(CovarianceMatrixAdaptation.population, ge=2,
                                         description="default cma's 4 + 3 ln n_var")
    sigma: Finite = Field(CovarianceMatrixAdaptation.sigma, gt=0, le=1,
                          description="initial step, fraction of each variable's range")
    restart_growth: Finite = Field(CovarianceMatrixAdaptation.restart_growth, ge=1,
                                   description="population factor at each restart (IPOP)")


class AlgorithmsConfig(Strict):
    """Parameters of every algorithm; each default is the algorithm's own (its dataclass
    field), the validity ranges are the config's."""

    pso: SwarmConfig = Field(default_factory=SwarmConfig)
    cs: CuckooConfig = Field(default_factory=CuckooConfig)
    ga: GeneticConfig = Field(default_factory=GeneticConfig)
    direct: DirectConfig = Field(default_factory=DirectConfig)
    de: DifferentialConfig = Field(default_factory=DifferentialConfig)
    cmaes: CmaesConfig = Field(default_factory=CmaesConfig)


#: ISO 8608 classes: a road case named by one sets ``road.class`` to it.
ROAD_CLASSES = tuple("ABCDEFGH")


class CaseConfig(Strict):
    """One load case or road of an operating-condition set: config overrides and a weight."""

    weight: NonNegativeFinite = Field(1.0, description="weight of the case [-]")
    overrides: dict[str, Any] = Field(
        default_factory=dict, alias="set", description="dotted config path -> value, as "
        "--set: paths starting with road. address the road config, any other the vehicle")

    @field_validator("overrides")
    @classmethod
    def _paths(cls, value):
        for path in value:
            parts = path.split(".")
            if not path or any(not part for part in parts):
                raise FieldsError(f"expected a dotted config path, got {excerpt(path)}",
                                  (path,))
            if parts[0] in ("run", "optimise") or (parts[0] in ("road", "vehicle")
                                                   and len(parts) == 1):
                raise FieldsError(f"expected a vehicle or road.* path, got {excerpt(path)}",
                                  (path,))
        return value


class ConditionsConfig(Strict):
    """An operating-condition set: every combination of a load case, a road and an objective
    speed is a condition, weighted by the product of their weights; the objective is an
    aggregate over the conditions and every constraint must hold at every condition."""

    aggregate: Literal["mean", "mean_sd", "worst"] = Field(
        "mean", description="mean: the weighted mean of the conditions' objectives; mean_sd: "
        "that plus k weighted standard deviations; worst: their maximum")
    k: NonNegativeFinite = Field(1.0, description="standard deviations of mean_sd [-]")
    loads: dict[str, CaseConfig] = Field(
        default_factory=lambda: {"nominal": CaseConfig()},
        description="load cases: name -> weight and vehicle overrides")
    roads: dict[str, CaseConfig] = Field(
        default_factory=lambda: {"nominal": CaseConfig()},
        description="roads: name -> weight and overrides; a name A-H sets road.class")
    speed_weights: list[NonNegativeFinite] | None = Field(
        None, description="weight of each objective speed, default 1")

    @field_validator("loads", "roads")
    @classmethod
    def _cases(cls, value):
        if not value:
            raise ValueError("expected at least one case (name: {weight: w, set: {...}}), got "
                             "none")
        if all(case.weight == 0 for case in value.values()):
            raise ValueError("expected a positive weight of at least one case, got all 0")
        return value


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
    lanes: Literal["auto"] | PositiveInt = Field(
        "auto", description="processes running the algorithms side by side: auto (a process "
        "beside this one only where its runs' estimated work outweighs its start) or at most "
        "this many; 1 keeps every run in this process")
    conditions: ConditionsConfig | None = Field(
        None, description="operating-condition set; absent: the one condition of the "
        "vehicle and road configs at the objective speeds")

    @field_validator("lanes", mode="before")
    @classmethod
    def _lanes(cls, value):
        if value == "auto" or (type(value) is int and value > 0):
            return value
        raise ValueError("expected auto or a whole number of processes, at least 1")

    @model_validator(mode="after")
    def _variables(self):
        if not self.variables:
            raise FieldsError("give at least one design variable", ("variables",))
        weights = self.conditions.speed_weights if self.conditions is not None else None
        if weights is not None:
            speeds = self.objective.speeds
            if len(weights) != len(speeds):
                raise FieldsError(f"expected a weight per objective speed ({len(speeds)}), got "
                                  f"{len(weights)}", ("conditions", "speed_weights"))
            if not any(weights):
                raise FieldsError("expected a positive weight of at least one speed, got all "
                                  "0", ("conditions", "speed_weights"))
        return self

