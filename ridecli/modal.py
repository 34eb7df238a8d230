"""Natural modes of an assembled vehicle: undamped and damped, named by body and motion.

Undamped modes solve the generalised eigenproblem ``K phi = omega^2 M phi`` of the assembled
matrices (spec section 2; ``scipy.linalg.eigh``, whose eigenvectors are M-orthonormal).
Damped modes are the eigenvalues ``lambda`` of the first-order state matrix
``A = [[0, I], [-M^-1 K, -M^-1 C]]`` (``scipy.linalg.eig``): an oscillating mode is a complex
pair, of natural frequency ``|lambda| / 2 pi``, damped frequency ``Im(lambda) / 2 pi`` and
damping ratio ``zeta = -Re(lambda) / |lambda|``; an overdamped one is a real eigenvalue, with a
decay rate and no frequency.

A mode is named by the coordinate holding the largest share of its kinetic energy
``m_i |phi_i|^2``, in words from the vehicle's data: a body's heave is ``hop`` when a tyre
carries the body, ``bounce`` when a suspension link does, ``heave`` otherwise; a pitch
coordinate is ``pitch`` (``frame bounce``, ``cab pitch``, ``front axle hop``).

This module is numeric: it imports no config, study or CLI code.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ridecli.stability import state_matrices

#: The motion word of a body's heave by the role of a link whose upper point is on the body,
#: in order of precedence: a wheel "hops" on its tyre, a sprung body "bounces" on its
#: suspension.
HEAVE_WORDS = (("tyre", "hop"), ("suspension", "bounce"))

#: Imaginary part below which an eigenvalue of the state matrix is taken as real (an
#: overdamped mode), relative to its magnitude: eig's rounding leaves ~1e-16 |lambda| on a real
#: eigenvalue; 1e-9 is far above that and far below any damping ratio short of 1 - 1e-18.
REAL_TOLERANCE = 1e-9

#: Real part below which an oscillating mode is undamped (zeta and decay rate 0), relative to
#: |lambda|: eig leaves ~1e-16 |lambda| of rounding there (a negative zeta of -2e-17 would read
#: as an unstable mode); no physical damper gives a damping ratio below 1e-9.
UNDAMPED_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Mode:
    """One mode.

    Attributes
    ----------
    eigenvalue : complex
        ``i omega`` for an undamped mode, ``lambda`` of the state matrix for a damped one
        [1/s].
    shape : ndarray (n,)
        Displacement of each coordinate [m] or [rad]; real for an undamped mode.
    energy : ndarray (n,)
        Share of the mode's kinetic energy in each coordinate, ``m_i |phi_i|^2`` normalised to
        sum 1 [-].
    """

    eigenvalue: complex
    shape: np.ndarray
    energy: np.ndarray

    @property
    def oscillating(self):
        """Whether the mode oscillates (a complex eigenvalue, or an undamped mode)."""
        return abs(self.eigenvalue.imag) > REAL_TOLERANCE * abs(self.eigenvalue)

    @property
    def natural_frequency(self):
        """``|lambda| / 2 pi`` of an oscillating mode, else None [Hz]."""
        return abs(self.eigenvalue) / (2 * np.pi) if self.oscillating else None

    @property
    def damped_frequency(self):
        """``Im(lambda) / 2 pi`` of an oscillating mode, else None [Hz]."""
        return abs(self.eigenvalue.imag) / (2 * np.pi) if self.oscillating else None

    @property
    def damping_ratio(self):
        """``zeta = -Re(lambda) / |lambda|`` of an oscillating mode, else None [-]."""
        if not self.oscillating:
            return None
        return self.decay_rate / abs(self.eigenvalue)

    @property
    def decay_rate(self):
        """``-Re(lambda)``: the rate the mode's amplitude decays at, 0 for an undamped mode
        (:data:`UNDAMPED_TOLERANCE`) [1/s]."""
        if abs(self.eigenvalue.real) <= UNDAMPED_TOLERANCE * abs(self.eigenvalue):
            return 0.0
        return -self.eigenvalue.real

    @property
    def dominant(self):
        """Index of the coordinate with the largest kinetic energy share."""
        return int(np.argmax(self.energy))


def _energy(mass, shape):
    """Kinetic energy share of each coordinate, ``m_i |phi_i|^2 / sum`` [-]."""
    energy = mass * np.abs(shape) ** 2
    return energy / energy.sum()


def undamped_modes(assembly):
    """Undamped natural modes, ascending in frequency.

    ``K phi = omega^2 M phi`` by ``scipy.linalg.eigh(K, M)``; each shape is scaled so that its
    largest component (in magnitude) is positive.

    Parameters
    ----------
    assembly : Assembly

    Returns
    -------
    list of Mode
        ``eigenvalue = i omega`` [1/s].
    """
    from scipy import linalg

    values, vectors = linalg.eigh(assembly.stiffness_matrix, np.diag(assembly.mass))
    modes = []
    for value, vector in zip(values, vectors.T, strict=True):
        vector = vector * np.sign(vector[np.argmax(np.abs(vector))])
        omega = np.sqrt(max(value, 0.0))  # K is positive definite (assemble checks it)
        modes.append(Mode(complex(0.0, omega), vector, _energy(assembly.mass, vector)))
    return modes


def damped_modes(assembly):
    """Damped modes of the linear model ``M z'' + C z' + K z = 0``, by ``|lambda|``.

    One mode per complex-conjugate pair of eigenvalues of the state matrix (the one with
    ``Im(lambda) > 0``) and one per real eigenvalue (overdamped).

    Parameters
    ----------
    assembly : Assembly
        Its ``damping`` are the link coefficients of C [N s/m].

    Returns
    -------
    list of Mode
        Shapes are the displacement part of the state eigenvectors (complex).
    """
    from scipy import linalg

    n = assembly.mass.size
    state = state_matrices(assembly.mass[None], assembly.stiffness_matrix[None],
                           assembly.damping_matrix[None])[0]
    values, vectors = linalg.eig(state)
    modes = []
    for value, vector in zip(values, vectors.T, strict=True):
        real = abs(value.imag) <= REAL_TOLERANCE * abs(value)
        if not real and value.imag < 0:
            continue  # the conjugate of a mode kept
        shape = vector[:n]
        shape = shape / shape[np.argmax(np.abs(shape))]  # largest component 1 (phase 0)
        if real:
            value, shape = complex(value.real, 0.0), shape.real
        modes.append(Mode(complex(value), shape, _energy(assembly.mass, shape)))
    return sorted(modes, key=lambda mode: abs(mode.eigenvalue))


def modal_assurance(mass, undamped, damped):
    """Mass-weighted modal assurance criterion between two sets of shapes [-].

    ``MAC_ij = |phi_i^T M psi_j|^2 / ((phi_i^T M phi_i) (psi_j^H M psi_j))``: 1 for the same
    shape, 0 for M-orthogonal ones.

    Parameters
    ----------
    mass : ndarray (n,)
    undamped, damped : sequence of Mode

    Returns
    -------
    ndarray (len(undamped), len(damped))
    """
    phi = np.array([mode.shape for mode in undamped]).T
    psi = np.array([mode.shape for mode in damped]).T
    if psi.size == 0:
        return np.zeros((phi.shape[1], 0))
    cross = np.abs(phi.T @ (mass[:, None] * psi)) ** 2
    own_phi = np.einsum("in,i,in->n", phi, mass, phi)
    own_psi = np.einsum("in,i,in->n", np.conj(psi), mass, psi).real
    return cross / (own_phi[:, None] * own_psi[None, :])


def pair_modes(mass, undamped, damped):
    """The oscillating damped mode that each undamped mode becomes, by the largest total MAC.

    Returns
    -------
    list of (int or None, float or None)
        Per undamped mode: the index of its damped mode in ``damped`` and their MAC; None
        where no oscillating damped mode is left (damping made one overdamped).
    """
    from scipy.optimize import linear_sum_assignment

    candidates = [j for j, mode in enumerate(damped) if mode.oscillating]
    assurance = modal_assurance(mass, undamped, [damped[j] for j in candidates])
    pairs = [(None, None)] * len(undamped)
    for i, k in zip(*linear_sum_assignment(-assurance), strict=True):
        pairs[i] = (candidates[k], float(assurance[i, k]))
    return pairs


def coordinate_words(vehicle, dof_names):
    """What each coordinate is, in words from the vehicle's data.

    Parameters
    ----------
    vehicle : Vehicle
    dof_names : sequence of str
        ``body.z`` or ``body.theta`` (:attr:`Assembly.dof_names`).

    Returns
    -------
    list of (str, str, str)
        Per coordinate: body name, motion (``heave`` or ``pitch``) and the mode name
        (``front axle hop``, ``frame bounce``, ``cab pitch``, ``seat heave``).
    """
    words = []
    for name in dof_names:
        body, kind = name.rsplit(".", 1)
        motion = "heave" if kind == "z" else "pitch"
        word = motion
        if kind == "z":
            roles = {link.role for link in vehicle.links if link.upper.body == body}
            word = next((word for role, word in HEAVE_WORDS if role in roles), "heave")
        words.append((body, motion, f"{body.replace('_', ' ')} {word}"))
    return words


def body_extents(vehicle):
    """Longitudinal extent of each body: its centre and every link point on it [m].

    Returns
    -------
    dict
        Body name -> (x_min, x_max) [m].
    """
    extents = {}
    for body in vehicle.bodies:
        points = [body.x] + [point.x for link in vehicle.links
                             for point in (link.upper, link.lower) if point.body == body.name]
        extents[body.name] = (min(points), max(points))
    return extents


def scale_to_points(shape, dof_names, vehicle):
    """A shape scaled so that the largest displacement of any body's ends or centre
    (``z + (x - x_b) theta``) is 1, and positive.

    Returns
    -------
    ndarray (n,)
        Heave per unit largest displacement [m/m] and pitch [rad/m].
    """
    index = {name: i for i, name in enumerate(dof_names)}
    extents = body_extents(vehicle)
    displacements = []
    for body in vehicle.bodies:
        low, high = extents[body.name]
        for x in (low, body.x, high):
            value = shape[index[f"{body.name}.z"]]
            pitch = index.get(f"{body.name}.theta")
            if pitch is not None:
                value = value + (x - body.x) * shape[pitch]
            displacements.append(value)
    largest = displacements[int(np.argmax(np.abs(displacements)))]
    return shape / largest


def with_link_damping(vehicle, coefficients):
    """The vehicle with the given links' linear ``damping`` replaced.

    Parameters
    ----------
    vehicle : Vehicle
    coefficients : dict
        Link name -> damping coefficient [N s/m].
    """
    links = tuple(replace(link, damping=float(coefficients[link.name]))
                  if link.name in coefficients else link for link in vehicle.links)
    return replace(vehicle, links=links)


def body_levels(vehicle):
    """Height of each body in a side view, counted in links from the road: a body carried by
    a tyre is at 1, a body carried by it at 2, and so on (the seat on top).

    Returns
    -------
    dict
        Body name -> level (int >= 1).
    """
    below = {body.name: {link.lower.body for link in vehicle.links if link.upper.body == body.name}
             for body in vehicle.bodies}
    levels = {}

    def level(name, seen=()):
        if name is None:
            return 0  # the road
        if name not in levels:
            carriers = [level(other, (*seen, name)) for other in below[name] if other not in seen]
            levels[name] = 1 + max(carriers, default=0)
        return levels[name]

    for body in vehicle.bodies:
        level(body.name)
    return levels
