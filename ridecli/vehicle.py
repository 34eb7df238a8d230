"""The vehicle as data: bodies and spring/damper links, assembled into matrices.

Coordinates (spec section 1): each body has a heave coordinate ``z`` at its centre [m], up
positive, and, when it has a pitch inertia, a pitch coordinate ``theta`` [rad], nose-up positive,
so that a point at global longitudinal position ``x`` of a body centred at ``x_b`` moves by
``z + (x - x_b) theta``. All coordinates are measured from static equilibrium.

A link acts along z between an upper and a lower point; its deflection is
``d = G z - E q`` (extension positive), where ``q`` are the road elevations under the road
contacts. With the link force ``T = k d + F_damper(d')`` (tension positive) the generalised
forces are ``-G^T T`` (Newton's second law for each body), so that for linear dampers

    M z'' + C z' + K z = K_r q + C_r q',  K = G^T k G,  C = G^T c G,  K_r = G^T k E,
    C_r = G^T c E.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ridecli.dampers import LinearDamper, equivalent_coefficient
from ridecli.errors import ModelError


@dataclass(frozen=True)
class Body:
    """A rigid body.

    Parameters
    ----------
    name : str
    mass : float
        [kg]
    x : float
        Longitudinal position of its centre, forward positive, from the frame centre [m].
    pitch_inertia : float or None
        Pitch moment of inertia about its centre [kg m^2]; ``None`` for a body without a pitch
        degree of freedom.
    """

    name: str
    mass: float
    x: float
    pitch_inertia: float | None = None


@dataclass(frozen=True)
class Point:
    """A point a link attaches to: on a body, or on the road.

    Parameters
    ----------
    body : str or None
        Body name; ``None`` for a road contact.
    x : float
        Global longitudinal position [m].
    """

    body: str | None
    x: float

    @property
    def on_road(self):
        """Whether the point is a road contact."""
        return self.body is None


@dataclass(frozen=True)
class Link:
    """A spring and a damper in parallel, acting along z between two points.

    Parameters
    ----------
    name : str
        Dotted name, e.g. ``"suspension.front"``.
    role : str
        ``seat``, ``cab_mount``, ``suspension`` or ``tyre``.
    upper, lower : Point
    stiffness : float
        [N/m]
    damping : float
        Equivalent linear damping coefficient, used by the equivalent model [N s/m].
    damper : damper law or None
        Nonlinear law used by the nonlinear model; ``None`` means ``damping`` in both models.
    axle : str or None
        Axle group of a tyre (``front``/``rear``), for the dynamic tyre load.
    """

    name: str
    role: str
    upper: Point
    lower: Point
    stiffness: float
    damping: float
    damper: object | None = None
    axle: str | None = None


@dataclass(frozen=True)
class Vehicle:
    """A vehicle: bodies, links and the data the responses need.

    Parameters
    ----------
    bodies : tuple of Body
    links : tuple of Link
    occupant : Point
        Point whose vertical acceleration is frequency-weighted (f1).
    static_load : dict
        Sprung mass carried by each axle group (m_f, m_r of eqs. 18, 24-25) [kg].
    gravity : float
        [m/s^2]
    """

    bodies: tuple
    links: tuple
    occupant: Point
    static_load: dict = field(default_factory=dict)
    gravity: float = 9.81

    def body(self, name):
        """The body called ``name``."""
        for candidate in self.bodies:
            if candidate.name == name:
                return candidate
        raise ModelError(f"no body named {name!r}; bodies are {[b.name for b in self.bodies]}")

    def links_with_role(self, role):
        """The links of one role, in order."""
        return tuple(link for link in self.links if link.role == role)

    @property
    def topology(self):
        """What two designs of one vehicle share: each body's name and whether it pitches, and
        the links' names, in order."""
        return ([(body.name, body.pitch_inertia is None) for body in self.bodies],
                [link.name for link in self.links])


@dataclass(frozen=True)
class Assembly:
    """Matrices of a vehicle (spec section 2).

    Attributes
    ----------
    dof_names : tuple of str
        ``body.z`` or ``body.theta`` for each coordinate.
    mass : ndarray (n,)
        Diagonal of the mass matrix [kg] or [kg m^2].
    geometry : ndarray (n_links, n)
        G: link deflection per unit coordinate [-] or [m/rad].
    road_selection : ndarray (n_links, n_road)
        E: link deflection per unit road elevation [-].
    road_x : ndarray (n_road,)
        Positions of the road contacts [m], leading contact first.
    stiffness : ndarray (n_links,)
        [N/m]
    damping : ndarray (n_links,)
        Linear damping per link used in C [N s/m]; zero for links handled as nonlinear.
    nonlinear : tuple of int
        Indices of links whose damper is nonlinear in this assembly.
    occupant_row : ndarray (n,)
        Occupant point displacement per unit coordinate [-] or [m/rad].
    """

    dof_names: tuple
    mass: np.ndarray
    geometry: np.ndarray
    road_selection: np.ndarray
    road_x: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    nonlinear: tuple
    occupant_row: np.ndarray

    @property
    def stiffness_matrix(self):
        """K = G^T diag(k) G [N/m]."""
        return self.geometry.T @ (self.stiffness[:, None] * self.geometry)

    @property
    def damping_matrix(self):
        """C = G^T diag(c) G of the linear dampers [N s/m]."""
        return self.geometry.T @ (self.damping[:, None] * self.geometry)

    @property
    def road_stiffness(self):
        """K_r = G^T diag(k) E [N/m]."""
        return self.geometry.T @ (self.stiffness[:, None] * self.road_selection)

    @property
    def road_damping(self):
        """C_r = G^T diag(c) E [N s/m]."""
        return self.geometry.T @ (self.damping[:, None] * self.road_selection)

    def delays(self, speed):
        """Time each road contact meets the road after the leading one, at ``speed`` [m/s]: [s]."""
        return (self.road_x[0] - self.road_x) / speed


def _point_row(point, dof_index, bodies):
    """Displacement of a body point per unit coordinate, as a row over the coordinates."""
    row = np.zeros(len(dof_index))
    body = bodies[point.body]
    row[dof_index[(body.name, "z")]] = 1.0
    pitch = dof_index.get((body.name, "theta"))
    if pitch is not None:
        row[pitch] = point.x - body.x
    return row


def assemble(vehicle, damping="nonlinear"):
    """Assemble mass, stiffness, damping and road-input matrices of a vehicle.

    Parameters
    ----------
    vehicle : Vehicle
    damping : {"nonlinear", "equivalent"}
        ``nonlinear``: links with a nonlinear damper law are left out of C and listed in
        ``nonlinear``; ``equivalent``: every link uses its linear ``damping`` coefficient.

    Returns
    -------
    Assembly
    """
    if damping not in ("nonlinear", "equivalent"):
        raise ModelError(f"damping must be 'nonlinear' or 'equivalent', got {damping!r}")
    bodies = {body.name: body for body in vehicle.bodies}
    if len(bodies) != len(vehicle.bodies):
        raise ModelError("body names must be unique")
    dof_index = {}
    masses = []
    for body in vehicle.bodies:
        if not body.mass > 0:
            raise ModelError(f"body {body.name!r}: mass must be positive, got {body.mass}")
        dof_index[(body.name, "z")] = len(masses)
        masses.append(body.mass)
        if body.pitch_inertia is not None:
            if not body.pitch_inertia > 0:
                raise ModelError(f"body {body.name!r}: pitch inertia must be positive")
            dof_index[(body.name, "theta")] = len(masses)
            masses.append(body.pitch_inertia)

    for link in vehicle.links:
        for point in (link.upper, link.lower):
            if not point.on_road and point.body not in bodies:
                raise ModelError(f"link {link.name!r}: no body named {point.body!r}")
        if link.upper.on_road:
            raise ModelError(f"link {link.name!r}: the upper point cannot be on the road")
    road_positions = sorted({link.lower.x for link in vehicle.links if link.lower.on_road},
                            reverse=True)
    road_index = {x: i for i, x in enumerate(road_positions)}

    n_links = len(vehicle.links)
    geometry = np.zeros((n_links, len(masses)))
    road_selection = np.zeros((n_links, len(road_positions)))
    for j, link in enumerate(vehicle.links):
        geometry[j] = _point_row(link.upper, dof_index, bodies)
        if link.lower.on_road:
            road_selection[j, road_index[link.lower.x]] = 1.0
        else:
            geometry[j] -= _point_row(link.lower, dof_index, bodies)
    stiffness, linear_damping, nonlinear = _link_values(vehicle.links, damping)

    names = tuple(f"{body}.{kind}" for (body, kind) in dof_index)
    assembly = Assembly(
        dof_names=names,
        mass=np.asarray(masses, dtype=float),
        geometry=geometry,
        road_selection=road_selection,
        road_x=np.asarray(road_positions, dtype=float),
        stiffness=stiffness,
        damping=linear_damping,
        nonlinear=tuple(nonlinear),
        occupant_row=_point_row(vehicle.occupant, dof_index, bodies),
    )
    _check_grounded(assembly)
    return assembly


def _link_values(links, damping):
    """Stiffness [N/m] and linear damping [N s/m] of each link, and the nonlinear links."""
    stiffness = np.zeros(len(links))
    linear_damping = np.zeros(len(links))
    nonlinear = []
    for j, link in enumerate(links):
        stiffness[j] = link.stiffness
        if damping == "nonlinear" and isinstance(link.damper, LinearDamper):
            linear_damping[j] = link.damper.c  # a linear law belongs in C, in every method
        elif damping == "nonlinear" and link.damper is not None:
            nonlinear.append(j)
        else:
            linear_damping[j] = link.damping
    return stiffness, linear_damping, tuple(nonlinear)


def reassemble(assembly, vehicle, damping="nonlinear"):
    """:func:`assemble` of ``vehicle`` from the assembly of a vehicle that differs from it in
    its links' stiffnesses and dampers only (same bodies, points and damper kinds): the link
    values replaced, the geometry kept.

    Parameters
    ----------
    assembly : Assembly
        Of the other vehicle, with the same ``damping``.
    vehicle : Vehicle
    damping : {"nonlinear", "equivalent"}

    Returns
    -------
    Assembly
    """
    stiffness, linear_damping, nonlinear = _link_values(vehicle.links, damping)
    if nonlinear != assembly.nonlinear:
        raise ModelError("reassemble: the vehicles' nonlinear links differ")
    return replace(assembly, stiffness=stiffness, damping=linear_damping)


def _check_grounded(assembly):
    """Reject a vehicle whose stiffness matrix is singular (a body floats free).

    ``K = G^T diag(k) G`` is singular exactly when the rows of ``G`` of the links with a
    positive stiffness leave a motion that deflects none of them, so the rank of those rows
    (entries 1 and lever arms [m]) decides, whatever the ratio of the stiffnesses: an eigenvalue
    test of ``K`` relative to its largest eigenvalue calls a stiff suspension (1e15 N/m) next to
    a soft seat singular.
    """
    springs = assembly.geometry[assembly.stiffness > 0]
    if springs.shape[1] == 0 or np.linalg.matrix_rank(springs) < springs.shape[1]:
        raise ModelError(
            "the vehicle's stiffness matrix is singular: some body or pitch motion is not "
            "restrained by any spring to the road"
        )


def static_wheel_loads(vehicle):
    """Static load of each tyre, in link order of the tyres [N].

    Per axle group: ``(m_sprung_share + m_unsprung) g``, eq. (18), where the unsprung mass is that
    of the distinct bodies the group's tyres carry, shared equally between the group's tyres.
    """
    tyres = vehicle.links_with_role("tyre")
    loads = []
    for tyre in tyres:
        group = [t for t in tyres if t.axle == tyre.axle]
        unsprung = sum(vehicle.body(name).mass for name in {t.upper.body for t in group})
        if tyre.axle not in vehicle.static_load:
            raise ModelError(f"tyre {tyre.name!r}: no static load given for axle {tyre.axle!r}")
        total = (vehicle.static_load[tyre.axle] + unsprung) * vehicle.gravity
        loads.append(total / len(group))
    return np.asarray(loads)


def with_equivalent_damping(vehicle, amplitude, frequency):
    """The vehicle with each nonlinear damper's linear coefficient derived by eq. (8).

    Parameters
    ----------
    vehicle : Vehicle
    amplitude : float
        Stroke amplitude X of the harmonic stroke [m].
    frequency : float
        Stroke frequency [Hz].

    Returns
    -------
    vehicle : Vehicle
        Links with a nonlinear ``damper`` get ``damping = c_e``.
    coefficients : dict
        Link name -> c_e [N s/m].
    """
    links, coefficients = [], {}
    for link in vehicle.links:
        if link.damper is not None:
            c_e = equivalent_coefficient(link.damper, amplitude, frequency)
            coefficients[link.name] = c_e
            link = replace(link, damping=c_e)
        links.append(link)
    return replace(vehicle, links=tuple(links)), coefficients


def natural_frequencies(assembly):
    """Undamped natural frequencies of the assembled model [Hz], ascending."""
    inverse_sqrt_mass = 1.0 / np.sqrt(assembly.mass)
    scaled = inverse_sqrt_mass[:, None] * assembly.stiffness_matrix * inverse_sqrt_mass[None, :]
    return np.sqrt(np.clip(np.linalg.eigvalsh(scaled), 0.0, None)) / (2 * np.pi)
