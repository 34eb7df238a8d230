"""The road profiles a time-method run drives over: independent realisations from one seed,
shared by every design and speed of the run (common random numbers)."""

from __future__ import annotations

import numpy as np

from ridecli import budget
from ridecli.events import EventRoad
from ridecli.road_stream import ProfileStream, streamable
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch


def road_profiles(road, length, dx, seed, realisations, recursion=None):
    """Independent road profiles, realisation ``r`` from child ``r`` of ``SeedSequence(seed)``.

    A realisation does not depend on how many others are drawn. ``recursion``: an OU road's
    (:meth:`ridecli.road.OrnsteinUhlenbeckRoad.pieces`; the same bits whichever computes them).

    Returns
    -------
    ndarray (R, n_samples)
        Elevations [m] at spacing ``dx``.
    """
    samples = float(np.ceil(length / dx)) + 1.0  # as the generators count them
    budget.check_memory(
        "the road profiles", 8.0 * samples * (2 * realisations + 2),
        f"{realisations} realisation(s) x {samples:.3g} samples of {length:.4g} m at dx = "
        f"{dx:g} m x 8 bytes x {2 * realisations + 2} copies while drawn", "shorten the road "
        "(road.length, run.duration or the speeds), raise road.dx or draw fewer run.realisations")
    children = np.random.SeedSequence(seed).spawn(realisations)
    options = {} if recursion is None else {"recursion": recursion}
    if realisations == 1:  # the drawn array itself: no copy
        return road.generate(length, dx, np.random.default_rng(children[0]), 1, **options)
    profiles = None
    for row, child in enumerate(children):
        profile = road.generate(length, dx, np.random.default_rng(child), 1, **options)[0]
        if profiles is None:
            profiles = np.empty((realisations, profile.size))
        profiles[row] = profile
    return profiles


def time_profiles(vehicles, road, settings, dx=0.01, length=None, compiled=False):
    """The road profiles a time-method evaluation of these designs drives over.

    Pass them to :func:`evaluate` (``profiles=``) to run other designs or damper models over the
    same roads (common random numbers): equal to what :func:`evaluate` draws itself.

    Parameters
    ----------
    compiled : bool
        Draw an OU road's recursion by numba's compiled function (the same bits), for callers
        that run the time kernel and so load numba anyway: the Python recursion costs 0.2 s
        per million samples (``ride optimise``'s time check draws 0.8 M); without it, numba's
        import (0.4 s) is left to those that need it (``ride road``).

    Returns
    -------
    ndarray (R, n_samples)
        Elevations [m] at spacing ``dx``.
    """
    if isinstance(road, EventRoad):  # the leading contact starts ahead of the trailing one
        road = road.placed(vehicles[0])
    recursion = None
    if compiled and streamable(road):
        from ridecli.solvers.recursion import first_order_recursion as recursion
    return road_profiles(road, _profile_length(vehicles, settings, length), dx, settings.seed,
                         settings.realisations, recursion)


def frozen_profiles(vehicles, road, settings, dx=0.01, length=None):
    """The road profiles of :func:`time_profiles`, to pass to :func:`evaluate` calls that must
    meet the same roads: for a run integrated block by block over an OU road
    (:func:`ridecli.solvers.time.in_blocks`) the same values as a
    :class:`ridecli.road_stream.ProfileStream`, drawn window by window in each call (memory
    that does not grow with the duration, issue 13); otherwise drawn whole.

    Returns
    -------
    ndarray (R, n_samples) or ProfileStream
        Elevations [m] at spacing ``dx``.
    """
    if streamable(road) and time_solver.in_blocks(settings.time_settings):
        return ProfileStream(road, _profile_length(vehicles, settings, length), dx,
                             settings.seed, settings.realisations)
    return time_profiles(vehicles, road, settings, dx, length,
                         compiled=settings.method == "time")


def _profile_length(vehicles, settings, length):
    """Length of the profiles of :func:`time_profiles` [m]: ``length``, or what the run needs."""
    batch = build_batch(list(vehicles), settings.speeds, settings.damping)
    return max(time_solver.required_length(batch, settings.time_settings), length or 0.0)
