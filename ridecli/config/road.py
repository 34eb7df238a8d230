"""The road config's schema: the ISO 8608 road and how its profile is made."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ridecli.config.fields import FieldsError, PositiveFinite, Strict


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
