"""The paper's design constraints, eqs. (24)-(26), with values, margins and verdicts.

A constraint on a value sampled over random roads (eq. 26 by the time method) carries the
standard error of its mean over the road realisations; its verdict is ``uncertain`` when the
value lies within :data:`UNCERTAIN_WITHIN` standard errors of its limit, and says when no error
can be given (one road). Deterministic values (eqs. 24-25, and eq. 26 by statlin or frequency)
have no error: their verdict is yes or no.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: A sampled value this many standard errors or fewer from its limit is ``uncertain``.
UNCERTAIN_WITHIN = 2.0

#: What a verdict says of a sampled value without an error (one road realisation).
NO_ERROR = "1 road, no SE"


@dataclass(frozen=True)
class Constraint:
    """One constraint ``lower <= value <= upper``.

    Attributes
    ----------
    name : str
    equation : str
    value, lower, upper : float
        In ``unit``.
    unit : str
    standard_error : float or None
        Of a value sampled over road realisations (its mean's), in ``unit``; None or NaN when
        there is none (deterministic, or one road).
    roads : int or None
        Road realisations the value is the mean of; None for a deterministic value.
    """

    name: str
    equation: str
    value: float
    lower: float
    upper: float
    unit: str
    standard_error: float | None = None
    roads: int | None = None

    @property
    def margin(self):
        """Distance to the nearer limit, positive when satisfied, in ``unit``."""
        return float(min(self.value - self.lower, self.upper - self.value))

    @property
    def normalised(self):
        """``g <= 0`` form for optimisers: the violation over the limits' scale (their
        distance for a two-sided constraint, the limit's magnitude for a one-sided one) [-]."""
        if np.isfinite(self.lower) and np.isfinite(self.upper):
            scale = self.upper - self.lower
        else:
            scale = abs(self.upper if np.isfinite(self.upper) else self.lower)
        return -self.margin / scale

    @property
    def satisfied(self):
        """Whether the value lies within its limits (the point estimate; see ``verdict``)."""
        return bool(self.margin >= 0)

    @property
    def error(self):
        """The standard error when there is one (finite), else None."""
        error = self.standard_error
        return float(error) if error is not None and np.isfinite(error) else None

    @property
    def certain(self):
        """False when a sampled value lies within ``UNCERTAIN_WITHIN`` SE of its limit."""
        error = self.error
        return not (error is not None and error > 0
                    and abs(self.margin) <= UNCERTAIN_WITHIN * error)

    @property
    def verdict(self):
        """``yes`` or ``no``; ``uncertain`` within 2 SE of the limit; ``yes (1 road, no SE)``
        or ``no (1 road, no SE)`` for a sampled value without an error."""
        if not self.certain:
            return "uncertain"
        answer = "yes" if self.satisfied else "no"
        if self.roads is not None and self.error is None:
            return f"{answer} ({NO_ERROR})"
        return answer

    def as_dict(self):
        """Plain dict for output (without the name, which keys it); ``satisfied`` is the
        verdict when it is certain, None when it is uncertain."""
        return {
            "equation": self.equation,
            "value": self.value,
            "standard_error": self.error,
            "lower": self.lower if np.isfinite(self.lower) else None,
            "upper": self.upper if np.isfinite(self.upper) else None,
            "unit": self.unit,
            "margin": self.margin,
            "satisfied": self.satisfied if self.certain else None,
            "verdict": self.verdict,
        }


def static_constraints(front_stiffness, rear_stiffness, front_load, rear_load, gravity, limits):
    """Eqs. (24)-(25) for suspension stiffnesses and sprung axle loads.

    Parameters
    ----------
    front_stiffness, rear_stiffness : float or None
        kfs, krs [N/m]; None for an axle the vehicle does not have.
    front_load, rear_load : float or None
        Sprung mass carried by each axle, m_f, m_r [kg]; None likewise.
    gravity : float
        [m/s^2]
    limits : object
        With the fields of ``ridecli.config.ConstraintConfig`` (static_deflection_min/max,
        springs_per_axle, stiffness_ratio_min/max, front_frequency, rear_frequency).

    Returns
    -------
    list of Constraint
        Each axle's static deflection (24) and natural frequency (25) where the vehicle has
        that axle; the stiffness ratio (24) only with both.
    """
    springs = limits.springs_per_axle
    low, high = limits.static_deflection_min, limits.static_deflection_max
    axles = {"front": (front_stiffness, front_load, limits.front_frequency),
             "rear": (rear_stiffness, rear_load, limits.rear_frequency)}
    present = {axle: values for axle, values in axles.items()
               if values[0] is not None and values[1] is not None}
    found = []
    for axle, (stiffness, load, _) in present.items():
        one_side = stiffness / springs  # Interpretation: K_f = kfs / 2
        found.append(Constraint(f"static_deflection_{axle}", "24",
                                load * gravity / (2 * one_side), low, high, "m"))
    if len(present) == 2:
        mass_ratio = front_load / rear_load
        found.append(Constraint("stiffness_ratio", "24", front_stiffness / rear_stiffness,
                                limits.stiffness_ratio_min * mass_ratio,
                                limits.stiffness_ratio_max * mass_ratio, "-"))
    for axle, (stiffness, load, band) in present.items():
        found.append(Constraint(f"frequency_{axle}", "25",
                                float(np.sqrt(stiffness / load) / (2 * np.pi)), *band, "Hz"))
    return found


def base_name(name):
    """A constraint's name without the speed of eq. (26)'s (``dtl_rear@40km/h`` ->
    ``dtl_rear``); the others' names unchanged."""
    head, at, speed = name.rpartition("@")
    return head if at and speed.endswith("km/h") else name


def tyre_load_constraints(dtl_by_axle, speeds_kmh, limit, errors_by_axle=None, roads=None):
    """Eq. (26): RMS dynamic tyre load of each axle at most ``limit`` at every speed.

    Parameters
    ----------
    dtl_by_axle : dict
        Axle -> ndarray (S,) of DTL [-].
    speeds_kmh : sequence of float
        [km/h]
    limit : float
        [-]
    errors_by_axle : dict, optional
        Axle -> ndarray (S,) of the DTL's standard errors over road realisations [-] (NaN
        with one road); omit for deterministic values.
    roads : int, optional
        Road realisations the values are means of; None for deterministic values.
    """
    return [
        Constraint(f"dtl_{axle}@{speed:g}km/h", "26", float(values[i]), -np.inf, limit, "-",
                   None if errors_by_axle is None else float(errors_by_axle[axle][i]), roads)
        for axle, values in dtl_by_axle.items()
        for i, speed in enumerate(speeds_kmh)
    ]


def design_constraints(vehicle, limits, dtl_by_axle, speeds_kmh, dtl_errors=None, roads=None):
    """Eqs. (24)-(26) of one design.

    Parameters
    ----------
    vehicle : Vehicle
        Eqs. (24)-(25) of an axle need its link ``suspension.<axle>`` and its static load
        ``<axle>`` (axles ``front`` and ``rear``); the stiffness ratio needs both axles. A
        vehicle without either (e.g. the quarter car has no rear) has the others only.
    limits : object
        See :func:`static_constraints`, plus ``dtl_max``.
    dtl_by_axle : dict
        Axle -> ndarray (S,) of DTL [-].
    speeds_kmh : sequence of float
        [km/h]
    dtl_errors, roads : optional
        The DTL's standard errors by axle and the number of road realisations, for values
        sampled over roads (see :func:`tyre_load_constraints`).

    Returns
    -------
    list of Constraint
    """
    links = {link.name: link for link in vehicle.links}

    def axle(name):
        link = links.get(f"suspension.{name}")
        load = vehicle.static_load.get(name)
        return (link.stiffness, load) if link is not None and load is not None else (None, None)

    (front_stiffness, front_load), (rear_stiffness, rear_load) = axle("front"), axle("rear")
    found = static_constraints(front_stiffness, rear_stiffness, front_load, rear_load,
                               vehicle.gravity, limits)
    return found + tyre_load_constraints(dtl_by_axle, speeds_kmh, limits.dtl_max, dtl_errors,
                                         roads)
