"""The road config's schema: the ISO 8608 road and how its profile is made."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ridecli.config.fields import (
    FieldsError,
    Finite,
    NonNegativeFinite,
    PositiveFinite,
    Strict,
)

#: Largest height (or depth) of a road event [m]: a kerb is 0.15 m, a speed hump 0.1 m.
EVENT_HEIGHT_LIMIT = 1.0
#: Largest length and start of a road event [m].
EVENT_DISTANCE_LIMIT = 1e5
#: Fewest profile samples of ``dx`` over an event's length: the quarter car over a half-sine
#: bump (5 and 20 cm, 120 km/h) against solve_ivp, peak travel and peak seat acceleration
#: 22 % low at 2 samples, 3.4 % at 5, 0.85 % at 10, 0.21 % at 20 (the linear interpolant
#: cuts the sine's crest).
EVENT_SAMPLES = 10
#: Distance the front wheel drives before it meets an event by default [m]: after the default
#: 5 s transient up to 144 km/h, and inside the default 60 s run down to 20 km/h.
EVENT_START = 200.0


class EventConfig(Strict):
    """A discrete road event (``road.method: event``), see :mod:`ridecli.events`."""

    shape: Literal["bump", "pothole", "step", "cosine"] = Field(
        description="bump: half sine; cosine: (1 - cos)/2; pothole: flat-bottomed hole; "
        "step: a ramp over the length, then level")
    height: Finite = Field(ge=-EVENT_HEIGHT_LIMIT, le=EVENT_HEIGHT_LIMIT,
                           description="height of a bump, cosine or step (a step may be "
                           "negative: down), depth of a pothole [m]")
    length: PositiveFinite = Field(le=EVENT_DISTANCE_LIMIT,
                                   description="along the road (a step's ramp) [m]")
    start: NonNegativeFinite = Field(EVENT_START, le=EVENT_DISTANCE_LIMIT,
                                     description="distance the front wheel drives before "
                                     "it meets the event [m]")

    @model_validator(mode="after")
    def _height(self):
        if self.height == 0.0:
            raise FieldsError("expected a nonzero height", ("height",))
        if self.height < 0.0 and self.shape != "step":
            raise FieldsError(f"expected a positive height for a {self.shape} (a pothole's "
                              f"is its depth; only a step may go down), got {self.height:g}",
                              ("height",))
        return self


#: Fields of a random road that an event road takes in its ``base`` instead.
_BASE_FIELDS = (("road_class", "class"), ("gq_n0", "gq_n0"), ("file", "file"))


class RoadConfig(Strict):
    """ISO 8608 road and how its profile is made."""

    road_class: Literal["A", "B", "C", "D", "E", "F", "G", "H"] | None = Field(
        "C", alias="class", description="ISO 8608 class"
    )
    gq_n0: PositiveFinite | None = Field(None, description="Gq(n0), overrides class [m^3]")
    n0: PositiveFinite = Field(0.1, description="[cycles/m]")
    nq: PositiveFinite = Field(0.011, description="cut-off of eq. 3 [cycles/m]")
    waviness: PositiveFinite = Field(2.0, description="[-]")
    method: Literal["ou", "spectral", "file", "event"] = "ou"
    file: str | None = Field(None, description="CSV distance [m], elevation [m] (method file)")
    dx: PositiveFinite = Field(0.01, ge=1e-4, description="profile sample spacing [m]; at "
                               "least 0.1 mm, a thousandth of a tyre's contact length, below "
                               "which a profile only costs memory (10 million samples per km)")
    length: PositiveFinite | None = Field(None, description="profile length; default: as needed")
    n_min: PositiveFinite = Field(0.011, description="spectral: lowest harmonic [cycles/m]")
    n_max: PositiveFinite = Field(10.0, description="spectral: highest harmonic [cycles/m]")
    event: EventConfig | None = Field(None, description="method event: the event")
    base: RoadConfig | None = Field(None, description="method event: the random road under "
                                    "the event (default: a flat road)")

    @model_validator(mode="after")
    def _consistent(self):
        if self.method == "event":
            return self._event_road()
        for name in ("event", "base"):
            if getattr(self, name) is not None:
                raise FieldsError(f"{name} belongs to method 'event', got method "
                                  f"{self.method!r}", ("method",), (name,))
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

    def _event_road(self):
        """Checks of ``method: event``; its own class (a default) is dropped."""
        if self.event is None:
            raise FieldsError("method 'event' needs event: {shape, height, length, start}",
                              ("method",), ("event",))
        for name, key in _BASE_FIELDS:
            if name in self.model_fields_set and getattr(self, name) is not None:
                raise FieldsError(f"method 'event': the random road under the event goes in "
                                  f"base (e.g. base: {{{key}: ...}}), not {key}", (key,))
        self.road_class = None
        if self.event.length < EVENT_SAMPLES * self.dx:
            raise FieldsError(f"the event's length ({self.event.length:g} m) must span at "
                              f"least {EVENT_SAMPLES} profile samples (docs/model.md): "
                              f"expected a dx of at most {self.event.length / EVENT_SAMPLES:g} "
                              f"m, got dx = {self.dx:g} m", ("event", "length"), ("dx",))
        base = self.base
        if base is not None:
            if base.method == "event":
                raise FieldsError("the base of an event road must be a random or measured "
                                  "road (ou, spectral or file), got method 'event'",
                                  ("base", "method"))
            for name in ("dx", "length"):
                if name not in base.model_fields_set:
                    setattr(base, name, getattr(self, name))
                elif getattr(base, name) != getattr(self, name):
                    raise FieldsError(f"an event road's profile has the road's {name}: "
                                      f"give {name} once, at the road's level",
                                      ("base", name), (name,))
        return self
