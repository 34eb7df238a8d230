"""The statistical linearisation's low-rank update of the modally solved start model
(``ridecli/solvers/low_rank.py``) against the plain linear algebra it replaces.

Sources:
- a direct solve ``(K - w^2 M + i w C) Z = (K_r + i w C_r) e`` written here, per frequency,
  with numpy's LU (``np.linalg.solve``): the definition of the transfer functions;
- the same fixed point iterated with that direct solve (``low_rank.DirectSolver``, the
  implementation before issue 13) for the converged coefficients;
- the converged fixed point on a fine grid at a tight tolerance, for the accuracy stated in
  issue 13 (1e-4).
"""

import numpy as np
import pytest

from ridecli import config
from ridecli.solvers import frequency, low_rank, statlin
from ridecli.solvers.batch import build_batch

VEHICLES = ("vehicle", "ridecli/configs/quarter-car.yaml", "ridecli/configs/tandem.yaml")


def _vehicle(name):
    document = config.load("vehicle", name)[0] if name.endswith(".yaml") else config.load(name)[0]
    return config.to_vehicle(document)


@pytest.fixture(scope="module")
def road():
    return config.to_road(config.load("road")[0])


def _batch(name):
    return build_batch([_vehicle(name)], [30 / 3.6, 90 / 3.6], "nonlinear")


def _direct(batch, damping, frequencies):
    """Coordinates Z (B, nf, n) by an LU solve at every frequency."""
    stiffness, damping_matrix, road_stiffness, road_damping = batch.matrices(damping)
    omega = 2 * np.pi * frequencies
    found = np.empty((batch.size, frequencies.size, batch.mass.shape[1]), dtype=complex)
    for b in range(batch.size):
        for f, w in enumerate(omega):
            phase = np.exp(-1j * w * batch.delays[b])
            dynamic = stiffness[b] - w**2 * np.diag(batch.mass[b]) + 1j * w * damping_matrix[b]
            forcing = (road_stiffness[b] + 1j * w * road_damping[b]) @ phase
            found[b, f] = np.linalg.solve(dynamic, forcing)
    return found


@pytest.mark.parametrize("name", VEHICLES)
@pytest.mark.parametrize("scale", [0.3, 1.0, 3.0])
def test_update_equals_the_direct_solve(road, name, scale):
    batch = _batch(name)
    start = statlin.start_coefficients(batch)
    nodes = frequency.batch_quadrature(batch, start)
    solver = low_rank.LowRankSolver(batch, road, start, nodes, 2000.0)
    links = list(batch.nonlinear)
    changed = start.copy()
    changed[:, links] *= scale  # the iteration moves c_eq by tens of per cent
    exact = _direct(batch, changed, nodes[0])
    found = solver.solution(changed[:, links]).coordinates
    # relative to each coordinate's largest transfer: rounding of a 2n-pole sum with an
    # eigenvector condition below 500 (the shipped vehicles), measured 1.1e-13
    peak = np.abs(exact).max(axis=1, keepdims=True)
    assert np.max(np.abs(found - exact) / peak) < 1e-11


@pytest.mark.parametrize("name", VEHICLES)
def test_fixed_point_equals_the_direct_iteration(road, name):
    batch = _batch(name)
    solution, info = statlin.solve(batch, road)
    direct, direct_info = statlin.solve(batch, road, statlin.StatlinSettings(direct=True))
    # the same iterates to rounding (1e-13 seen): the committed results' 1e-9 holds
    assert info["iterations"] == direct_info["iterations"]
    np.testing.assert_allclose(info["c_eq"], direct_info["c_eq"], rtol=1e-11)
    ours = frequency.responses(batch, solution, 55.0, info["mean_deflection"])
    theirs = frequency.responses(batch, direct, 55.0, direct_info["mean_deflection"])
    for key in set(theirs) - {"crest_factor"}:  # NaN by the frequency methods
        np.testing.assert_allclose(ours[key], theirs[key], rtol=1e-10, err_msg=key)


def test_a_batch_split_between_the_solvers_equals_either(road, monkeypatch):
    vehicle = _vehicle("vehicle")
    batch = build_batch([vehicle, vehicle], [40 / 3.6, 80 / 3.6], "nonlinear")
    start = statlin.start_coefficients(batch)
    condition = low_rank.modes(batch, start)[3]
    assert np.all(condition < low_rank.MAX_CONDITION)  # the truck: 393
    together = statlin.solve(batch, road)
    # a threshold between the speeds' conditions is impossible (one vehicle: one condition),
    # so mark systems 1 and 3 as ill conditioned
    monkeypatch.setattr(low_rank, "well_conditioned",
                        lambda values: np.array([True, False, True, False]))
    split_solution, split_info = statlin.solve(batch, road)
    assert isinstance(low_rank.solver(batch, road, start, frequency.batch_quadrature(batch, start),
                                      2000.0), low_rank.SplitSolver)
    np.testing.assert_allclose(split_info["c_eq"], together[1]["c_eq"], rtol=1e-11)
    # 1e-11 relative to the largest transfer: the pole sum against the LU solve, as above
    peak = np.abs(together[0].deflection).max(axis=1, keepdims=True)
    assert np.max(np.abs(split_solution.deflection - together[0].deflection) / peak) < 1e-11


def test_statlin_within_1e4_of_the_converged_fixed_point(road):
    vehicle = _vehicle("vehicle")
    batch = build_batch([vehicle], [60 / 3.6], "nonlinear")
    fast, info = statlin.solve(batch, road)
    tight = statlin.StatlinSettings(tolerance=1e-10, grid=frequency.FINE_GRID)
    exact, exact_info = statlin.solve(batch, road, tight)
    ours = frequency.responses(batch, fast, 55.0, info["mean_deflection"])
    reference = frequency.responses(batch, exact, 55.0, exact_info["mean_deflection"])
    for key in ("aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear"):
        # issue 13's accuracy target: the default grid and tolerance against the converged
        # fixed point on the fine grid (FINE_GRID: 1e-9 of the exact covariance)
        assert ours[key][0] == pytest.approx(reference[key][0], rel=1e-4)


def test_a_nonlinear_damper_on_the_road_equals_the_direct_solve(road):
    # the update's road term b = E_nl e(w): none of the shipped vehicles has a nonlinear
    # damper meeting the road, so give the quarter car's tyre one (a 300 N s/m-ish law)
    from dataclasses import replace

    from ridecli.dampers import PowerLawDamper

    vehicle = _vehicle("ridecli/configs/quarter-car.yaml")
    links = tuple(replace(link, damper=PowerLawDamper(300.0, 1.5, 0.8))
                  if link.role == "tyre" else link for link in vehicle.links)
    batch = build_batch([replace(vehicle, links=links)], [50 / 3.6], "nonlinear")
    assert np.any(batch.road_selection[:, list(batch.nonlinear), :])
    start = statlin.start_coefficients(batch)
    nodes = frequency.batch_quadrature(batch, start)
    solver = low_rank.LowRankSolver(batch, road, start, nodes, 2000.0)
    changed = start.copy()
    changed[:, list(batch.nonlinear)] *= np.array([0.5, 2.0])
    exact = _direct(batch, changed, nodes[0])
    found = solver.solution(changed[:, list(batch.nonlinear)]).coordinates
    peak = np.abs(exact).max(axis=1, keepdims=True)
    assert np.max(np.abs(found - exact) / peak) < 1e-11  # as above
    direct = frequency.solve(batch, road, changed, nodes=nodes)
    np.testing.assert_allclose(
        solver.velocity_std(changed[:, list(batch.nonlinear)]),
        frequency.damper_velocity_std(direct, batch.nonlinear), rtol=1e-11)
