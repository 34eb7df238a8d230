"""The paper's design constraints, eqs. (24)-(26), with values and margins."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
    """

    name: str
    equation: str
    value: float
    lower: float
    upper: float
    unit: str

    @property
    def margin(self):
        """Distance to the nearer limit, positive when satisfied, in ``unit``."""
        return min(self.value - self.lower, self.upper - self.value)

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
        """Whether the value lies within its limits."""
        return bool(self.margin >= 0)

    def as_dict(self):
        """Plain dict for output (without the name, which keys it)."""
        return {
            "equation": self.equation,
            "value": self.value,
            "lower": self.lower if np.isfinite(self.lower) else None,
            "upper": self.upper if np.isfinite(self.upper) else None,
            "unit": self.unit,
            "margin": self.margin,
            "satisfied": self.satisfied,
        }


def static_constraints(front_stiffness, rear_stiffness, front_load, rear_load, gravity, limits):
    """Eqs. (24)-(25) for suspension stiffnesses and sprung axle loads.

    Parameters
    ----------
    front_stiffness, rear_stiffness : float
        kfs, krs [N/m].
    front_load, rear_load : float
        Sprung mass carried by each axle, m_f, m_r [kg].
    gravity : float
        [m/s^2]
    limits : object
        With the fields of ``ridecli.config.ConstraintConfig`` (static_deflection_min/max,
        springs_per_axle, stiffness_ratio_min/max, front_frequency, rear_frequency).

    Returns
    -------
    list of Constraint
    """
    springs = limits.springs_per_axle
    one_side_front = front_stiffness / springs  # Interpretation: K_f = kfs / 2
    one_side_rear = rear_stiffness / springs
    mass_ratio = front_load / rear_load
    low, high = limits.static_deflection_min, limits.static_deflection_max
    return [
        Constraint("static_deflection_front", "24", front_load * gravity / (2 * one_side_front),
                   low, high, "m"),
        Constraint("static_deflection_rear", "24", rear_load * gravity / (2 * one_side_rear),
                   low, high, "m"),
        Constraint("stiffness_ratio", "24", front_stiffness / rear_stiffness,
                   limits.stiffness_ratio_min * mass_ratio,
                   limits.stiffness_ratio_max * mass_ratio, "-"),
        Constraint("frequency_front", "25", np.sqrt(front_stiffness / front_load) / (2 * np.pi),
                   *limits.front_frequency, "Hz"),
        Constraint("frequency_rear", "25", np.sqrt(rear_stiffness / rear_load) / (2 * np.pi),
                   *limits.rear_frequency, "Hz"),
    ]


def tyre_load_constraints(dtl_by_axle, speeds_kmh, limit):
    """Eq. (26): RMS dynamic tyre load of each axle at most ``limit`` at every speed.

    Parameters
    ----------
    dtl_by_axle : dict
        Axle -> ndarray (S,) of DTL [-].
    speeds_kmh : sequence of float
        [km/h]
    limit : float
        [-]
    """
    return [
        Constraint(f"dtl_{axle}@{speed:g}km/h", "26", float(values[i]), -np.inf, limit, "-")
        for axle, values in dtl_by_axle.items()
        for i, speed in enumerate(speeds_kmh)
    ]


def design_constraints(vehicle, limits, dtl_by_axle, speeds_kmh):
    """Eqs. (24)-(26) of one design.

    Parameters
    ----------
    vehicle : Vehicle
        Eqs. (24)-(25) need links ``suspension.front`` and ``suspension.rear`` and static loads
        ``front`` and ``rear``; without them only eq. (26) applies.
    limits : object
        See :func:`static_constraints`, plus ``dtl_max``.
    dtl_by_axle : dict
        Axle -> ndarray (S,) of DTL [-].
    speeds_kmh : sequence of float
        [km/h]

    Returns
    -------
    list of Constraint
    """
    links = {link.name: link for link in vehicle.links}
    found = []
    if ({"suspension.front", "suspension.rear"} <= set(links)
            and {"front", "rear"} <= set(vehicle.static_load)):
        found += static_constraints(
            links["suspension.front"].stiffness, links["suspension.rear"].stiffness,
            vehicle.static_load["front"], vehicle.static_load["rear"], vehicle.gravity, limits)
    return found + tyre_load_constraints(dtl_by_axle, speeds_kmh, limits.dtl_max)
