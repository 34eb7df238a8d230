"""Gaussian statistical linearisation of the nonlinear dampers, iterating ``frequency``.

Each nonlinear damper is replaced by the coefficient ``c_eq = E[dF/dv]`` over its Gaussian
relative velocity ``v ~ N(0, sigma_v^2)`` (stationarity: the mean velocity is zero), and
``sigma_v`` comes from the linear solution with those coefficients: a fixed point, found by
iterating in ``log c`` (a contraction: ``c_eq ~ sigma_v^(c3 - 1)`` and ``sigma_v`` falls with
``c``). The mean force ``E[F]`` of an asymmetric damper acts as a static load and shifts the
equilibrium, ``K z_bar = -G^T F_bar``; that offset is part of the working-space RMS.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.allocator import keep_freed_memory
from ridecli.dampers import PowerLawDamper, PowerLaws
from ridecli.errors import SimulationError
from ridecli.solvers import frequency, low_rank

#: RMS damper velocity at which the iteration starts (a typical suspension velocity) [m/s].
START_VELOCITY = 0.1

_largest = np.maximum.reduce  # np.max's reduction, without its Python wrapper


@dataclass(frozen=True)
class StatlinSettings:
    """Fixed-point settings.

    Parameters
    ----------
    tolerance : float
        Largest relative change of any c_eq at convergence [-].
    max_iterations : int
    grid : frequency.FrequencyGrid
    direct : bool
        Solve every iteration's linear model directly (``frequency.solve``, as before issue
        13) instead of updating the start model's solution; the same results to 1e-11, for
        comparison (``python -m ridecli.bench``).
    """

    tolerance: float = 1e-5
    max_iterations: int = 60
    grid: frequency.FrequencyGrid = frequency.FrequencyGrid()
    direct: bool = False


def _power_laws(batch):
    """The batch's nonlinear dampers as one :class:`~ridecli.dampers.PowerLaws` of (B, m)
    parameters when they are all power laws, else None."""
    if not all(isinstance(law, PowerLawDamper) for laws in batch.laws for law in laws):
        return None
    values = np.array([[(law.c1, law.c2, law.c3, law.v_bleed) for law in laws]
                       for laws in batch.laws], dtype=float).reshape(batch.size, -1, 4)
    return PowerLaws(*values.transpose(2, 0, 1))  # (np.moveaxis's view, without its wrapper)


def _linearise(batch, sigma, power_laws=None):
    """``c_eq`` and mean force of every nonlinear damper, (B, m) each: [N s/m], [N].

    ``power_laws``: :func:`_power_laws` of the batch, to evaluate every law at once (the
    same arithmetic as each law's own, elementwise).
    """
    if power_laws is not None:
        return power_laws.linearise(sigma)
    c_eq = np.empty(sigma.shape)
    mean = np.empty(sigma.shape)
    for b, laws in enumerate(batch.laws):
        for j, law in enumerate(laws):
            c_eq[b, j], mean[b, j] = law.gaussian_linearisation(sigma[b, j])
    return c_eq, mean


@dataclass(frozen=True)
class Start:
    """Where the iteration of a batch starts (:func:`starting_point`).

    Attributes
    ----------
    damping : ndarray (B, L)
        Link damping, each nonlinear damper at its ``c_eq`` for :data:`START_VELOCITY`
        [N s/m].
    c_eq, mean_force : ndarray (B, m)
        The nonlinear dampers' coefficients and mean forces there [N s/m], [N].
    power_laws : PowerLaws or None
        The batch's laws when all are power laws (:func:`_power_laws`).
    """

    damping: np.ndarray
    c_eq: np.ndarray
    mean_force: np.ndarray
    power_laws: object


def starting_point(batch):
    """The :class:`Start` of a batch's iteration."""
    damping = batch.damping.copy()
    links = list(batch.nonlinear)
    power_laws = _power_laws(batch)
    c_eq, mean_force = _linearise(batch, np.full((batch.size, len(links)), START_VELOCITY),
                                  power_laws)
    damping[:, links] = c_eq
    return Start(damping, c_eq, mean_force, power_laws)


def start_coefficients(batch):
    """The link damping of the iteration's start, (B, L) [N s/m]: the batch's linear damping,
    each nonlinear damper at its ``c_eq`` for an RMS velocity of :data:`START_VELOCITY`."""
    return starting_point(batch).damping


def _secant_step(previous, current):
    """Next iterate of ``x = g(x)`` (in log c), per damper: a secant step on ``g(x) - x``.

    ``g``'s slope is estimated from the last two iterates and clipped to ``[-0.9, 0.9]``
    (the map is a contraction, slope about 0.2 for the paper's dampers); without history this is
    the plain fixed-point step.
    """
    x, g = current
    if previous is None:
        return g
    x_old, g_old = previous
    step = x - x_old
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.where(np.abs(step) > 1e-14, (g - g_old) / step, 0.0)
    # np.nan_to_num's NaN -> 0 (an infinite slope is clipped alike), and np.clip's values,
    # without their Python overhead
    slope = np.minimum(np.maximum(np.where(slope != slope, 0.0, slope), -0.9), 0.9)
    return x + (g - x) / (1.0 - slope)


def solve(batch, road, settings=StatlinSettings(), nodes=None, start_modes=None, start=None):
    """Statistically linearised stationary solution of every system of a batch.

    Each system iterates until its own coefficients have converged and is then frozen, so a
    system's result does not depend on the other systems of its batch (given ``nodes``). The
    linear solutions of the iterations are low-rank updates of the start model's
    (:mod:`ridecli.solvers.low_rank`).

    Parameters
    ----------
    batch : SystemBatch
        Assembled with ``damping="nonlinear"``.
    road : road model with ``psd(n)``
    settings : StatlinSettings
    nodes : (ndarray, ndarray), optional
        Quadrature nodes [Hz] and weights; default suited to the batch's first system.
    start_modes : tuple, optional
        ``low_rank.modes`` of the batch with :func:`start_coefficients`, when already
        computed.
    start : Start, optional
        :func:`starting_point` of the batch, when already made.

    Returns
    -------
    solution : frequency.LinearSolution
    info : dict
        ``c_eq`` (B, m) [N s/m], ``mean_force`` (B, m) [N], ``sigma_v`` (B, m) [m/s],
        ``mean_deflection`` (B, L) [m], ``iterations`` (the most any system needed).
    """
    keep_freed_memory()  # each step's megabyte arrays reused, not mapped afresh (allocator)
    links = list(batch.nonlinear)
    # initial guess: the coefficients at a typical suspension velocity of 0.1 m/s RMS
    start = starting_point(batch) if start is None else start
    damping, c_eq, mean_force, power_laws = (start.damping, start.c_eq, start.mean_force,
                                             start.power_laws)
    if nodes is None:
        nodes = frequency.batch_quadrature(batch, damping, settings.grid)
    if not links:
        solution = frequency.solve(batch, road, damping, settings.grid, nodes=nodes)
        info = {"c_eq": c_eq, "mean_force": mean_force, "sigma_v": np.zeros((batch.size, 0)),
                "mean_deflection": static_offset(batch, mean_force), "iterations": 1}
        return solution, info
    if settings.direct:
        solver = low_rank.DirectSolver(batch, road, damping, nodes, settings.grid.f_high)
    else:
        solver = low_rank.solver(batch, road, damping, nodes, settings.grid.f_high, start_modes)
    previous = None
    active = np.ones(batch.size, dtype=bool)
    iterations = 0
    while iterations < settings.max_iterations:
        iterations += 1
        sigma = solver.velocity_std(c_eq)
        target, mean_force = _linearise(batch, sigma, power_laws)
        converged = _largest(np.abs(np.log(target / c_eq)), axis=1) < settings.tolerance
        active &= ~converged  # a converged system keeps its coefficients from now on
        if not active.any():
            break
        current = (np.log(c_eq), np.log(target))
        step = np.exp(_secant_step(previous, current))
        c_eq = np.where(active[:, None], step, c_eq)
        previous = current
    else:
        b = int(np.flatnonzero(active)[0])
        raise SimulationError(
            f"statistical linearisation did not converge in {settings.max_iterations} "
            f"iterations for design {int(batch.design[b])} at {batch.speed[b] * 3.6:g} km/h "
            f"(a damper law far from linear over the velocities it meets, or a non-finite "
            f"solution): check the damper parameters (c1, c3) or use method time"
        )
    info = {
        "c_eq": c_eq,
        "mean_force": mean_force,
        "sigma_v": sigma,
        "mean_deflection": static_offset(batch, mean_force),
        "iterations": iterations,
    }
    return solver.solution(c_eq), info


def static_offset(batch, mean_force):
    """Link deflections from the nonlinear dampers' mean forces as static loads, (B, L) [m].

    ``K z_bar = -G_nl^T F_bar`` (the damper force pulls the upper point down in extension).
    """
    links = list(batch.nonlinear)
    stiffness = batch.stiffness_matrix()
    load = -np.einsum("bjn,bj->bn", batch.geometry[:, links, :], mean_force)
    offset = np.linalg.solve(stiffness, load[..., None])[..., 0]
    return np.einsum("bln,bn->bl", batch.geometry, offset)
