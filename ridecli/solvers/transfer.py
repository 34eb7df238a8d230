"""Transfer functions of the linear(ised) model from the road to the ride responses.

The road input is the elevation ``q0`` under the leading (front) contact; every other contact
sees it delayed by its distance behind the front axle over the speed, ``e_i = exp(-i w
tau_i)`` (spec sections 4-5). So each transfer function is per unit road elevation at the
front wheel, the rear wheels' delay included, and a response's one-sided PSD is
``|H(f)|^2 G(f)`` with ``G`` the temporal road PSD of :func:`ridecli.road.temporal_psd`.
"""

from __future__ import annotations

import numpy as np

from ridecli import stability
from ridecli.comfort import wk_response
from ridecli.errors import SimulationError
from ridecli.solvers import frequency, statlin


def response_transfers(batch, solution):
    """Each ride response's transfer function from a linear solution.

    Parameters
    ----------
    batch : SystemBatch
    solution : frequency.LinearSolution

    Returns
    -------
    dict
        Response name -> complex ndarray (B, nf): ``seat_acceleration`` [(m/s^2)/m],
        ``seat_acceleration_wk`` (through the ISO 2631-1:1997 Annex A.2 Wk filter, its phase
        included) [(m/s^2)/m], ``sws_<suspension>`` (link extension, eqs. 20-21) [m/m] and
        ``tyre_load_<tyre>`` (``k_t`` times the tyre's deflection, eq. 18's dynamic load)
        [N/m].
    """
    seat = solution.occupant_acceleration
    transfers = {"seat_acceleration": seat,
                 "seat_acceleration_wk": seat * wk_response(solution.frequency)[None, :]}
    for name, link in batch.suspension.items():
        transfers[f"sws_{name}"] = solution.deflection[:, :, link]
    names = batch.link_names
    for link, _ in batch.tyres:
        name = names[link].split(".", 1)[-1] if names else str(link)
        transfers[f"tyre_load_{name}"] = (batch.stiffness[:, link, None]
                                          * solution.deflection[:, :, link])
    return transfers


def frequency_responses(batch, road, grid_frequency):
    """Transfer functions of one system on a frequency grid, and each response's RMS.

    A nonlinear damper is replaced by its statistical linearisation at the system's speed
    and road (:func:`ridecli.solvers.statlin.solve`), so ``H`` is that of the linearised
    model; a linear model (the equivalent dampers) is solved as it is.

    Parameters
    ----------
    batch : SystemBatch
        One system (a design at one speed).
    road : road model with ``psd(n)``
    grid_frequency : ndarray (nf,)
        [Hz]

    Returns
    -------
    transfers : dict
        Response name -> complex ndarray (nf,) on the grid (units as
        :func:`response_transfers`).
    road_psd : ndarray (nf,)
        Temporal PSD of the front wheel's road elevation on the grid [m^2/Hz].
    rms : dict
        Response name -> its RMS over all frequencies, the integral of ``|H|^2 G`` by the
        frequency method's quadrature and tail (the dynamic part: without statlin's mean
        offset) [unit of H times m].
    band_rms : dict
        Response name -> the part of that RMS within the grid's band (the quadrature's nodes
        from its first to its last frequency), never above ``rms`` [unit of H times m].
    linearisation : dict or None
        Statlin's ``c_eq`` [N s/m] and ``sigma_v`` [m/s] per nonlinear link (m,), None
        without nonlinear links.
    """
    if batch.size != 1:
        raise ValueError(f"frequency_responses takes one system, got {batch.size}")
    damping = statlin.start_coefficients(batch)  # as evaluate starts them
    stability.check_damped(batch, damping, batch.link_names)
    linearisation = None
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if batch.nonlinear:
            solution, details = statlin.solve(batch, road)
            damping[:, list(batch.nonlinear)] = details["c_eq"]
            linearisation = {"c_eq": details["c_eq"][0], "sigma_v": details["sigma_v"][0]}
        else:
            solution = frequency.solve(batch, road)
        # the grid's weights are unused: only the quadrature solution is integrated
        grid = frequency.solve(batch, road, damping,
                               nodes=(grid_frequency, np.zeros_like(grid_frequency)))
        at_nodes = response_transfers(batch, solution)
        rms = {name: float(np.sqrt(solution.variance(transfer))[0])
               for name, transfer in at_nodes.items()}
        # the quadrature's nodes within the grid's band: what the band holds of each variance
        band = (solution.frequency >= grid_frequency[0]) & (solution.frequency
                                                             <= grid_frequency[-1])
        band_rms = {name: float(np.sqrt(np.sum((solution.weights * np.abs(transfer[0]) ** 2
                                                * solution.road_psd[0])[band])))
                    for name, transfer in at_nodes.items()}
        transfers = {name: transfer[0]
                     for name, transfer in response_transfers(batch, grid).items()}
    values = [*rms.values(), *band_rms.values(), *(np.abs(t) for t in transfers.values())]
    if not all(np.all(np.isfinite(value)) for value in values):
        raise SimulationError(
            f"the frequency response at {batch.speed[0] * 3.6:g} km/h is not finite: the "
            "linear model is ill-conditioned (stiffness, mass or damping values many decades "
            "apart); no result was written")
    return transfers, grid.road_psd[0], rms, band_rms, linearisation
