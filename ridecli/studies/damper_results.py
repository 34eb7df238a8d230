"""The result types of ``ride damper fit`` and ``ride damper plot``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from ridecli.studies.results import Result

#: Units of the rows of a fit: each bench point with the fitted force.
FIT_UNITS = {"velocity": "m/s", "force": "N", "fitted": "N", "residual": "N"}

#: Units of the fitted curve's records.
CURVE_UNITS = {"velocity": "m/s", "force": "N", "force_lower": "N", "force_upper": "N"}

#: Columns of ``fit.csv``: one row per parameter, its unit in a column (units differ by row).
PARAMETER_COLUMNS = [(key, key) for key in ("parameter", "value", "standard_error", "lower",
                                            "upper", "unit", "description")]


@dataclass
class DamperFitResult(Result):
    """``ride damper fit``: a damper law fitted to bench data, with confidence intervals.

    Attributes
    ----------
    bench_file : str or None
        The bench data's file (None for arrays given to the Python API).
    parameters : list of dict
        Per parameter: ``parameter`` (as the vehicle config spells it), ``value``,
        ``standard_error``, ``lower`` and ``upper`` (the confidence interval), ``unit``,
        ``description``.
    fit : dict
        ``law``, ``velocity_unit``, ``v_bleed`` (in ``velocity_unit``), ``points``,
        ``degrees_of_freedom``, ``confidence``, ``t_quantile``, ``residual_sd`` [N],
        ``r_squared`` [-], ``equivalent_eq8`` [N s/m] (eq. 8 at ``eq8_amplitude`` [m],
        ``eq8_frequency`` [Hz]), ``rebound_compression_ratio`` [-] (power laws).
    damper : dict
        The fitted law as a vehicle config's ``damper`` entry (what ``damper.yaml`` holds).
    curve : list of dict
        The fitted law over the data's velocity range: ``velocity`` [m/s], ``force`` [N] and
        its pointwise confidence band ``force_lower``, ``force_upper`` [N].
    """

    command: ClassVar[str] = "damper-fit"

    bench_file: str | None = None
    parameters: list = field(default_factory=list)
    fit: dict = field(default_factory=dict)
    damper: dict = field(default_factory=dict)
    curve: list = field(default_factory=list)

    def header(self):
        return {} if self.bench_file is None else {"bench_file": self.bench_file}

    def sections(self):
        unit = self.fit.get("velocity_unit")
        fit_units = {"v_bleed": unit, "confidence": "-", "t_quantile": "-",
                     "residual_sd": "N", "r_squared": "-", "equivalent_eq8": "N s/m",
                     "eq8_amplitude": "m", "eq8_frequency": "Hz"}
        if "rebound_compression_ratio" in self.fit:
            fit_units["rebound_compression_ratio"] = "-"
        damper_units = {record["parameter"]: record["unit"] for record in self.parameters}
        if "v_bleed" in self.damper:
            damper_units["v_bleed"] = unit
        return {"parameters": (self.parameters, None),
                "fit": (self.fit, {key: value for key, value in fit_units.items()
                                   if key in self.fit}),
                "damper": (self.damper, damper_units),
                "curve": (self.curve, CURVE_UNITS)}

    def plot(self):
        from ridecli.output import damper_plots

        return damper_plots.fit_figure(self)


@dataclass
class DamperPlotResult(Result):
    """``ride damper plot``: the force-velocity law of each damper link of a vehicle.

    Attributes
    ----------
    dampers : list of dict
        Per link drawn: ``link``, ``law`` (``power``, ``textbook``, ``table``, ``linear``),
        ``damping`` (its equivalent linear coefficient) [N s/m], ``v_bleed`` [m/s] (null
        without a bleed region), ``rebound_compression_ratio`` [-] (null for a linear law
        or a table).
    """

    command: ClassVar[str] = "damper-plot"

    dampers: list = field(default_factory=list)

    def sections(self):
        return {"dampers": (self.dampers, {"damping": "N s/m", "v_bleed": "m/s",
                                           "rebound_compression_ratio": "-"})}

    def plot(self):
        from ridecli.output import damper_plots

        return damper_plots.laws_figure(self)
