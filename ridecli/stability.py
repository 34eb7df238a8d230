"""Numerical safety of a batch before it is solved: RK4 step stability and undamped modes.

Both checks look at the modes of the linear state matrix

    A = [[0, I], [-M^-1 K, -M^-1 C]]

of each system (spec section 2). The time method integrates the nonlinear model with a fixed
RK4 step, so its ``C`` holds every nonlinear damper at its largest slope (for the power law:
the bleed region, where ``dF/dv`` is largest when ``c3 <= 1``); the frequency methods need the
linear (equivalent) model to have a stationary response, i.e. no mode without damping.

This module is numeric: it imports no config or CLI code.
"""

from __future__ import annotations

import functools

import numpy as np

from ridecli.dampers import LinearDamper, PowerLawDamper, TableDamper
from ridecli.errors import SimulationError

#: Fraction of RK4's stability boundary a time step may use. The check is of the frozen,
#: linear(ised) system at the dampers' largest slope; the nonlinear model's slope changes along
#: the run (bleed band in and out), for which a frozen-coefficient bound is no guarantee, and
#: close to the boundary RK4 no longer resolves the fastest mode (|R(z)| -> 1: a numerically
#: undamped fast oscillation). Half the boundary keeps |R(z)| <= 0.96 on the imaginary axis and
#: the real-axis decay within 15 % of exp(z), while the shipped vehicles keep a wide margin at
#: the default 1 ms step: their limits are 10.4 ms (truck, tandem) and 9.3 ms (quarter car),
#: set by the axle hop with the dampers' bleed slope (21-24 Hz, |lambda| 134-150 1/s).
RK4_SAFETY = 0.5

#: A complex mode whose damping ratio is below this has, for the frequency methods, no
#: stationary response worth the name: the variance of a resonance scales as 1/zeta, so results
#: are then set by the missing damping, not by the vehicle. Physical links (rubber mounts,
#: tyres, dampers) give zeta >= 0.02; the shipped vehicles' least damped mode has 0.045
#: (truck), 0.11 (quarter car), 0.020 (tandem) with the equivalent dampers, 0.031, 0.068 and
#: 0.020 with the statlin start. 1e-3 is 20 times below the least of them.
UNDAMPED_RATIO = 1e-3

#: Velocity up to which a power law's slope is taken when it grows with velocity (c3 > 1) [m/s]:
#: the truck's suspension velocities are 0.3-0.7 m/s RMS on class C (docs/model.md), 2 m/s is
#: about three of their RMS. Faster strokes are left to the kernel's divergence detection.
STIFFENING_VELOCITY = 2.0

#: Velocity at which a power law without bleed band (v_bleed = 0, c3 < 1, slope unbounded at
#: v = 0) is taken [m/s]: the paper's bleed velocity, 1 mm/s.
UNREGULARISED_VELOCITY = 1e-3


def _rk4_growth(z):
    """RK4's amplification factor R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24."""
    return 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))


#: Points of the boundary grid (0 to 3.5 in steps of 1e-3) that the table searches: 2.5 to 3.1.
#: RK4's stability radius lies between 2.616 (about 120 degrees) and 2.961 (about 98 degrees)
#: in the left half plane, so the first crossing is always in there (a sixth of the work: 0.1 s
#: less per process; the same table bit for bit, ``tests/unit/test_imports.py``).
_SEARCHED = slice(2500, 3101)


def _boundary(angle, searched=slice(None)):
    """``rk4_stability_radius`` computed directly (first crossing on a grid, then bisection);
    only the ``searched`` points of the grid, whose first is inside the region and whose
    crossing lies among them."""
    direction = np.exp(1j * np.asarray(angle, dtype=float))[..., None]
    grid = np.linspace(0.0, 3.5, 3501)[searched]
    outside = np.abs(_rk4_growth(grid * direction)) > 1.0 + 1e-12
    outside[..., 0] = False
    first = np.argmax(outside, axis=-1)
    low, high = grid[first - 1], grid[first]
    direction = direction[..., 0]
    for _ in range(48):  # bisection of the 1e-3 bracket to machine precision
        middle = 0.5 * (low + high)
        beyond = np.abs(_rk4_growth(middle * direction)) > 1.0 + 1e-12
        low, high = np.where(beyond, low, middle), np.where(beyond, middle, high)
    return low


@functools.cache
def _boundary_table():
    """RK4's stability radius at 2049 directions from pi/2 to pi."""
    angles = np.linspace(0.5 * np.pi, np.pi, 2049)
    return angles, _boundary(angles, _SEARCHED)


def rk4_stability_radius(angle):
    """Distance from 0 to the boundary of RK4's stability region along a direction.

    Parameters
    ----------
    angle : ndarray
        Direction in the left half plane, ``pi/2 <= angle <= pi`` [rad].

    Returns
    -------
    ndarray
        ``r`` where ``|R(r e^{i angle})| = 1`` is first crossed: 2.828 (= 2 sqrt 2) on the
        imaginary axis, 2.785 on the real axis, 2.62 at its narrowest (about 120 degrees) [-].
        Interpolated in a table of 2049 directions (error below 2e-6, well inside the margin).
    """
    angles, radii = _boundary_table()
    return np.interp(np.clip(angle, angles[0], angles[-1]), angles, radii)


def largest_slope(law):
    """Largest slope ``dF/dv`` of a damper law that the time method can meet [N s/m].

    Power law: the bleed band's ``c1 (1 + c2) v_bleed^(c3-1)`` (rebound side), or, growing with
    velocity (c3 > 1), the slope at :data:`STIFFENING_VELOCITY`; without a bleed band and
    c3 < 1 (unbounded slope at 0) the slope at :data:`UNREGULARISED_VELOCITY`. Table: its
    steepest segment. Linear: c.
    """
    if isinstance(law, LinearDamper):
        return float(law.c)
    if isinstance(law, TableDamper):
        v, f = np.asarray(law.velocities), np.asarray(law.forces)
        return float(np.max(np.diff(f) / np.diff(v)))
    if isinstance(law, PowerLawDamper):
        scale = law.c1 * (1.0 + law.c2)
        candidates = [scale * law.c3 * max(law.v_bleed, STIFFENING_VELOCITY) ** (law.c3 - 1.0)]
        if law.v_bleed > 0:
            candidates.append(scale * law.v_bleed ** (law.c3 - 1.0))
        elif law.c3 < 1.0:
            candidates.append(scale * law.c3 * UNREGULARISED_VELOCITY ** (law.c3 - 1.0))
        return float(max(candidates))
    raise TypeError(f"unknown damper law {law!r}")


def state_matrices(mass, stiffness, damping):
    """State matrices ``A`` (B, 2n, 2n) of systems with diagonal mass (B, n), K and C (B, n, n)."""
    count, n = mass.shape
    state = np.zeros((count, 2 * n, 2 * n))
    state[:, :n, n:] = np.eye(n)
    state[:, n:, :n] = -stiffness / mass[:, :, None]
    state[:, n:, n:] = -damping / mass[:, :, None]
    return state


def _modes(batch, link_damping):
    """Eigenvalues (B, 2n) and displacement parts of the eigenvectors (B, n, 2n)."""
    stiffness, damping = batch.matrices(link_damping)[:2]
    with np.errstate(all="ignore"):
        values, vectors = np.linalg.eig(state_matrices(batch.mass, stiffness, damping))
    return values, vectors[:, : batch.mass.shape[1], :]


def _dominant_dof(batch, b, shape):
    """Name of the coordinate holding most of a mode's kinetic energy (m_i |phi_i|^2)."""
    energy = batch.mass[b] * np.abs(shape) ** 2
    index = int(np.argmax(energy))
    names = getattr(batch, "dof_names", ())
    return names[index] if index < len(names) else f"coordinate {index}"


def _where(batch, b):
    """'design d at v km/h' of system b."""
    return f"design {int(batch.design[b])} at {batch.speed[b] * 3.6:g} km/h"


def time_step_limits(batch):
    """Largest stable RK4 step of each system, with the limiting mode.

    Returns
    -------
    limit : ndarray (B,)
        ``RK4_SAFETY`` times the largest step inside RK4's stability region for every mode of
        the system with its nonlinear dampers at their largest slope [s].
    mode : list of (float, float, str)
        Per system: ``|lambda|`` [1/s], its frequency ``|lambda| / 2 pi`` [Hz] and the
        dominant coordinate of the limiting mode.
    """
    link_damping = batch.damping.copy()
    for b, laws in enumerate(batch.laws):
        for j, law in zip(batch.nonlinear, laws, strict=True):
            link_damping[b, j] = largest_slope(law)
    values, shapes = _modes(batch, link_damping)
    magnitude = np.abs(values)
    # a passive system's modes lie in the closed left half plane; rounding may put an undamped
    # one a hair to the right, where RK4's region hugs the axis: take its left-half direction
    angle = np.arctan2(np.abs(values.imag), np.minimum(values.real, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        steps = np.where(magnitude > 0, rk4_stability_radius(angle) / magnitude, np.inf)
    steps = np.where(np.isfinite(values), steps, 0.0)  # a non-finite model has no stable step
    worst = np.argmin(steps, axis=1)
    limit = RK4_SAFETY * steps[np.arange(batch.size), worst]
    mode = []
    for b, index in enumerate(worst):
        rate = float(magnitude[b, index])
        mode.append((rate, rate / (2 * np.pi), _dominant_dof(batch, b, shapes[b, :, index])))
    return limit, mode


def _down(value):
    """A positive value rounded down to three significant digits, as text."""
    if not (np.isfinite(value) and value > 0):
        return f"{value:g}"
    scale = 10.0 ** (np.floor(np.log10(value)) - 2)
    return f"{np.floor(value / scale * (1 + 1e-12)) * scale:.3g}"


def check_time_step(batch, time_step, raise_error=True):
    """Refuse (or report) systems whose RK4 step ``time_step`` [s] is not stable.

    Returns
    -------
    list of str or None
        Per system the reason it cannot be integrated, None where the step is stable
        (only with ``raise_error=False``; otherwise the first reason is raised).
    """
    limits, modes = time_step_limits(batch)
    reasons = []
    for b in range(batch.size):
        if time_step <= limits[b]:
            reasons.append(None)
            continue
        rate, hertz, dof = modes[b]
        reason = (
            f"run.time_step {time_step:g} s is too large for RK4 for {_where(batch, b)}: its "
            f"fastest mode ({hertz:.4g} Hz, |lambda| = {rate:.4g} 1/s, mostly {dof}; nonlinear "
            f"dampers at their largest slope) needs run.time_step <= {_down(limits[b])} s "
            f"(half RK4's stability limit); lower the time step or soften that link"
        )
        if raise_error:
            raise SimulationError(reason)
        reasons.append(reason)
    return reasons


def check_damped(batch, link_damping, link_names=(), modes=None):
    """Refuse a linear(ised) model with a mode whose damping ratio is below UNDAMPED_RATIO.

    Parameters
    ----------
    batch : SystemBatch
    link_damping : ndarray (B, L)
        Linear damping of every link in the model to be solved [N s/m].
    link_names : sequence of str
        Names of the links, in assembly order.
    modes : (ndarray, ndarray), optional
        The model's eigenvalues (B, 2n) and displacement parts of its eigenvectors
        (B, n, 2n), when already computed (``ridecli.solvers.low_rank.modes``).
    """
    values, shapes = _modes(batch, link_damping) if modes is None else modes
    oscillating = values.imag > 0
    magnitude = np.abs(values)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(oscillating & (magnitude > 0), -values.real / magnitude, np.inf)
    ratio = np.where(np.isfinite(ratio), ratio, np.inf)  # overflowed: left to the solve's check
    # the systems with an undamped mode, found at once (a loop over every system cost 0.1 ms
    # a 40-design statlin batch)
    for b in np.flatnonzero(ratio.min(axis=1) < UNDAMPED_RATIO):
        index = int(np.argmin(ratio[b]))
        zeta = ratio[b, index]
        shape = shapes[b, :, index]
        deflection = np.abs(batch.geometry[b] @ shape)
        moving = np.flatnonzero(deflection >= 0.1 * deflection.max())
        moving = moving[np.argsort(-deflection[moving])]
        names = [link_names[j] if j < len(link_names) else f"link {j}" for j in moving]
        listed = ", ".join(f"{name} ({link_damping[b, j]:.3g} N s/m)"
                           for name, j in zip(names, moving, strict=True))
        hertz = magnitude[b, index] / (2 * np.pi)
        raise SimulationError(
            f"the linear model of {_where(batch, b)} has an undamped mode at {hertz:.4g} Hz "
            f"(mostly {_dominant_dof(batch, b, shape)}, damping ratio {max(zeta, 0.0):.2g} "
            f"< {UNDAMPED_RATIO:g}), which has no stationary response: the links deforming in "
            f"it have too little damping: {listed}; give one of them damping (or use method "
            f"time)"
        )
