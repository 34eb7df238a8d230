"""The vehicle config's schema: bodies, attachment points, links and their damper laws, and
the limits of the paper's constraints."""

from __future__ import annotations

from typing import Annotated, Literal, get_args

from pydantic import Field, field_validator, model_validator

from ridecli.config.fields import (
    DAMPING_LIMIT,
    EXPONENT_LIMIT,
    STIFFNESS_LIMIT,
    FieldsError,
    Finite,
    NonNegativeFinite,
    Position,
    PositiveFinite,
    PositiveInt,
    Strict,
)
from ridecli.errors import ModelError
from ridecli.reading import excerpt

#: The body name of a road contact.
ROAD_BODY = "road"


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


#: Factor from a config's velocity unit to m/s, by the unit's name.
_VELOCITY_SCALE = {"mm/s": 1e3, "m/s": 1.0}


class _Law(Strict):
    """A damper law, which each subclass converts to the numeric model with ``to_damper()``:
    one that the damper model refuses is refused here, with the config's path and source."""

    @model_validator(mode="after")
    def _buildable(self):
        try:
            self.to_damper()
        except ModelError as error:
            raise ValueError(str(error)) from None
        return self


class LinearLaw(_Law):
    """Viscous damper F = c v."""

    law: Literal["linear"]
    c: NonNegativeFinite = Field(le=DAMPING_LIMIT, description="[N s/m]")

    def to_damper(self):
        """The numeric damper law (SI)."""
        from ridecli import dampers

        return dampers.LinearDamper(self.c)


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

    def to_damper(self):
        """The numeric damper law (SI): the velocity unit is converted here."""
        from ridecli import dampers

        return dampers.PowerLawDamper.from_paper(self.c1, self.c2, self.c3, self.v_bleed,
                                                 _VELOCITY_SCALE[self.velocity_unit])


class TextbookLaw(_Law):
    """The textbook form F = c [1 + eta sgn(v)] sgn(v) |v|^n (c = c1 c2, eta = 1/c2)."""

    law: Literal["textbook"]
    c: PositiveFinite = Field(le=DAMPING_LIMIT, description="[N/(velocity_unit)^n]")
    eta: Finite = Field(gt=0.0, lt=1.0)
    n: PositiveFinite = Field(le=EXPONENT_LIMIT, description="velocity exponent [-]")
    v_bleed: NonNegativeFinite = 1.0
    velocity_unit: Literal["mm/s", "m/s"] = "mm/s"

    def to_damper(self):
        """The numeric damper law (SI): the velocity unit is converted here."""
        from ridecli import dampers

        return dampers.PowerLawDamper.from_textbook(self.c, self.eta, self.n, self.v_bleed,
                                                    _VELOCITY_SCALE[self.velocity_unit])


class TableLaw(_Law):
    """Measured force-velocity points, piecewise-linear."""

    law: Literal["table"]
    velocity: list[Finite] = Field(min_length=2, description="increasing, in velocity_unit")
    force: list[Finite] = Field(min_length=2, description="[N]")
    velocity_unit: Literal["mm/s", "m/s"] = "m/s"

    def to_damper(self):
        """The numeric damper law (SI): the velocity unit is converted here."""
        from ridecli import dampers

        scale = _VELOCITY_SCALE[self.velocity_unit]
        return dampers.TableDamper(tuple(v / scale for v in self.velocity), tuple(self.force))


DamperLaw = Annotated[LinearLaw | PowerLaw | TextbookLaw | TableLaw, Field(discriminator="law")]

#: Damper law models by their ``law`` tag, the discriminator of :data:`DamperLaw`.
LAW_MODELS = {get_args(model.model_fields["law"].annotation)[0]: model
              for model in get_args(get_args(DamperLaw)[0])}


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
        joined = {getattr(link, end).body for _, _, link in self.named_links()
                  for end in ("upper", "lower")}
        for name in self.bodies:
            if name not in joined:  # it would float free: a singular stiffness matrix
                raise FieldsError("expected every body joined to another or to the road by a "
                                  f"link (seat, cab_mount, suspension, tyre), got none at "
                                  f"{excerpt(name)}", ("bodies", name))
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
