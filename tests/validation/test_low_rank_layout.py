"""The low-rank update's arrangement of its arithmetic (issue 13: statlin's batched path)
against plain versions written here.

Sources:
- the update formula of ``ridecli/solvers/low_rank.py``'s docstring evaluated plainly, one
  system and frequency at a time: the start model's modes by ``np.linalg.eig`` and
  ``np.linalg.inv``, ``D_0^-1`` as their pole sum, the Woodbury system solved by LU, and
  ``z = z_0 - D_0^-1 U W (X - b)``: the path before the pole sums took the road inputs' columns
  and the solution's amplitudes became one product;
- :func:`frequency.linear_solution` (complex products) for its real-product twin
  :func:`frequency.linear_solution_of_rows`;
- the same batch solved one system at a time, for the chunks over the systems.
"""

import numpy as np
import pytest
from conftest import load_vehicle

from ridecli import config
from ridecli.bench_common import designs
from ridecli.solvers import frequency, low_rank, statlin
from ridecli.solvers.batch import build_batch

VEHICLES = ("vehicle", "quarter-car", "tandem")  # configs/<name>.yaml (vehicle: the defaults)


@pytest.fixture(scope="module")
def road():
    return config.to_road(config.load("road")[0])


def _plain_update(batch, start, changed, nodes):
    """Coordinates Z (B, nf, n) of the links at ``changed`` (B, L) [N s/m] by the update of the
    start model ``start`` (B, L) [N s/m], one system and frequency at a time."""
    stiffness, damping, road_stiffness, road_damping = batch.matrices(start)
    links = list(batch.nonlinear)
    n = batch.mass.shape[1]
    found = np.empty((batch.size, nodes.size, n), dtype=complex)
    for b in range(batch.size):
        mass_inverse = np.diag(1.0 / batch.mass[b])
        state = np.block([[np.zeros((n, n)), np.eye(n)],
                          [-mass_inverse @ stiffness[b], -mass_inverse @ damping[b]]])
        poles, vectors = np.linalg.eig(state)
        inverse = np.linalg.inv(vectors)
        links_geometry = batch.geometry[b, links, :].T  # U, (n, m)
        change = changed[b, links] - start[b, links]
        for f, omega in enumerate(2 * np.pi * nodes):
            start_inverse = (vectors[:n] / (1j * omega - poles)) @ inverse[:, n:] @ mass_inverse
            phase = np.exp(-1j * omega * batch.delays[b])
            forcing = (road_stiffness[b] + 1j * omega * road_damping[b]) @ phase  # r_0
            update = np.diag(1j * omega * change)  # W
            link_road = batch.road_selection[b, links, :] @ phase  # b
            compliance = links_geometry.T @ start_inverse @ links_geometry  # S
            deflection = np.linalg.solve(
                np.eye(len(links)) + compliance @ update,
                links_geometry.T @ start_inverse @ forcing + compliance @ update @ link_road)
            found[b, f] = start_inverse @ (forcing
                                           - links_geometry @ update @ (deflection - link_road))
    return found


def _damped_tyres(vehicle):
    """The vehicle with 500 N s/m of linear damping in every tyre: the road inputs' rates then
    force the model (``C_r`` non-zero)."""
    from dataclasses import replace

    return replace(vehicle, links=tuple(replace(link, damping=500.0) if link.role == "tyre"
                                        else link for link in vehicle.links))


@pytest.mark.parametrize("name", VEHICLES)
@pytest.mark.parametrize("tyre_damping", [False, True])
def test_the_update_equals_its_formula_evaluated_plainly(road, name, tyre_damping):
    vehicle = _damped_tyres(load_vehicle(name)) if tyre_damping else load_vehicle(name)
    batch = build_batch([vehicle], [40 / 3.6, 90 / 3.6], "nonlinear")
    # C_r: none for the shipped truck and quarter car (the rates' columns dropped), the
    # tandem's rear contacts and every damped tyre have some (the columns kept)
    assert batch.road_matrices(batch.damping)[1].any() == (tyre_damping or "tandem" in name)
    start = statlin.start_coefficients(batch)
    nodes = frequency.batch_quadrature(batch, start)
    links = list(batch.nonlinear)
    changed = start.copy()
    changed[:, links] *= 1.7  # the iteration moves c_eq by tens of per cent
    plain = _plain_update(batch, start, changed, nodes[0])
    found = low_rank.LowRankSolver(batch, road, start, nodes, 2000.0).solution(changed[:, links])
    # the same modes and the same sums in another association: measured within 1e-15 of each
    # coordinate's largest transfer (the truck, 20 designs: 6e-16); 1e-12 is the bound that
    # issue 13 allows a rearrangement
    peak = np.abs(plain).max(axis=1, keepdims=True)
    assert np.max(np.abs(found.coordinates - plain) / peak) < 1e-12
    occupant = -(2 * np.pi * nodes[0]) ** 2 * (plain @ batch.occupant_row[0])
    # the seat's acceleration, -w^2 Z, weights the top of the band, where the 2n poles' terms
    # cancel to the displacement's w^-2 roll-off: there the pole sum (before and after the
    # rearrangement alike) is up to 9e-13 of the peak from an LU solve (the tandem), and
    # 8.5e-13 from this plain sum; test_low_rank's 1e-11 bound of the pole sum
    assert (np.max(np.abs(found.occupant_acceleration - occupant))
            < 1e-11 * np.abs(occupant).max())


@pytest.mark.parametrize("name", VEHICLES)
def test_statlin_responses_equal_the_direct_iteration_to_1e12(road, name):
    batch = build_batch([load_vehicle(name)], [30 / 3.6, 90 / 3.6], "nonlinear")
    solution, info = statlin.solve(batch, road)
    direct, direct_info = statlin.solve(batch, road, statlin.StatlinSettings(direct=True))
    assert info["iterations"] == direct_info["iterations"]
    ours = frequency.responses(batch, solution, 55.0, info["mean_deflection"])
    theirs = frequency.responses(batch, direct, 55.0, direct_info["mean_deflection"])
    # issue 13's bound for a rearranged sum, 1e-12: the update before and after the
    # rearrangement are both 6.9e-14 (the truck), 1.8e-14 and 3.6e-14 from the LU iteration
    for key in set(theirs) - {"crest_factor"}:  # NaN by the frequency methods
        np.testing.assert_allclose(ours[key], theirs[key], rtol=1e-12, err_msg=key)


def test_the_real_products_equal_the_complex_ones():
    batch = build_batch([load_vehicle("tandem")], [50 / 3.6, 70 / 3.6],
                        "nonlinear")
    rng = np.random.default_rng(7)
    nodes = np.linspace(0.1, 80.0, 37)
    n, r = batch.mass.shape[1], batch.delays.shape[1]
    rows = rng.normal(size=(batch.size, n, nodes.size)) + 1j * rng.normal(
        size=(batch.size, n, nodes.size))
    phase = frequency.delay_phase(2 * np.pi * nodes, batch.delays)  # (B, nf, r)
    psd = rng.uniform(size=(batch.size, nodes.size))
    plain = frequency.linear_solution(batch, nodes, nodes, rows.transpose(0, 2, 1), phase, psd,
                                      80.0)
    found = frequency.linear_solution_of_rows(
        batch, nodes, nodes, rows, np.ascontiguousarray(phase.transpose(0, 2, 1)), psd, 80.0)
    assert phase.shape[2] == r and found.deflection.shape == plain.deflection.shape
    np.testing.assert_array_equal(found.coordinates, plain.coordinates)
    # the same products of real numbers, summed by BLAS's real kernel instead of its complex
    # one: equal bits on this host (a zero imaginary part adds exact zeros); 4 ulp allowed for
    # a kernel that orders its fused multiply-adds differently (7 terms a sum)
    for name in ("deflection", "occupant_acceleration"):
        np.testing.assert_allclose(getattr(found, name), getattr(plain, name), rtol=1e-15,
                                   atol=1e-15 * np.abs(getattr(plain, name)).max(), err_msg=name)


def test_a_systems_values_do_not_depend_on_the_chunks(road, monkeypatch):
    vehicle = load_vehicle("vehicle")
    batch = build_batch(designs(vehicle, 5, np.random.default_rng(3)), [60 / 3.6], "nonlinear")
    start = statlin.start_coefficients(batch)
    nodes = frequency.batch_quadrature(batch, start)
    coefficients = start[:, list(batch.nonlinear)] * 0.8

    def solved(chunk_bytes):
        monkeypatch.setattr(low_rank, "CHUNK_BYTES", chunk_bytes)
        solver = low_rank.LowRankSolver(batch, road, start, nodes, 2000.0)
        return solver.velocity_std(coefficients), solver.solution(coefficients)

    one = solved(1)  # a system a chunk
    assert len(low_rank.system_chunks(batch.size, 14, nodes[0].size)) == batch.size
    whole = solved(2**40)  # the batch in one chunk
    assert len(low_rank.system_chunks(batch.size, 14, nodes[0].size)) == 1
    # every step is a system's own (a matrix product per system, elementwise steps): the
    # same bits however the systems are grouped
    np.testing.assert_array_equal(one[0], whole[0])
    for name in ("coordinates", "deflection", "occupant_acceleration"):
        np.testing.assert_array_equal(getattr(one[1], name), getattr(whole[1], name))


@pytest.mark.parametrize("size", [1, 3, 7])
def test_the_chunks_cover_the_systems_once(size):
    chunks = low_rank.system_chunks(size, 14, 352)
    covered = np.concatenate([np.arange(size)[chunk] for chunk in chunks])
    np.testing.assert_array_equal(covered, np.arange(size))
    step = max(1, low_rank.CHUNK_BYTES // (16 * 14 * 352))  # systems of 2n x nf complex values
    assert all(chunk.stop - chunk.start <= step for chunk in chunks)


@pytest.mark.parametrize("name", VEHICLES)
def test_responses_rows_equal_their_plain_stack(road, name):
    batch = build_batch([load_vehicle(name)], [30 / 3.6, 90 / 3.6], "nonlinear")
    solution, info = statlin.solve(batch, road)
    found = frequency.responses(batch, solution, 55.0, info["mean_deflection"])
    # the transfers stacked plainly, each variance integrated alone
    acceleration = solution.occupant_acceleration
    paper, wk = frequency.weightings(solution.frequency)
    suspension = list(batch.suspension.items())
    rows = [acceleration * paper, acceleration * wk, acceleration]
    rows += [solution.deflection[:, :, link] for _, link in suspension]
    rows += [batch.stiffness[:, link, None] * solution.deflection[:, :, link]
             for link, _ in batch.tyres]
    sigma = [np.sqrt(frequency.integrate_spectrum(np.abs(row) ** 2 * solution.road_psd,
                                                  solution.frequency, solution.weights,
                                                  solution.f_high)) for row in rows]
    # the same products and sums, each row reduced alone: equal bits
    np.testing.assert_array_equal(found["aw_seat"], sigma[0])
    np.testing.assert_array_equal(found["seat_rms"], sigma[2])
    for row, (axle, link) in enumerate(suspension, start=3):
        offset = info["mean_deflection"][:, link]
        np.testing.assert_array_equal(found[f"sws_{axle}"],
                                      1e3 * np.sqrt(sigma[row] ** 2 + offset**2))
    first_tyre = 3 + len(suspension)
    ratios = {}
    for column, (_, axle) in enumerate(batch.tyres):
        ratios.setdefault(axle, []).append(sigma[first_tyre + column]
                                           / batch.wheel_load[:, column])
    for axle, values in ratios.items():  # the axle's worst tyre
        np.testing.assert_array_equal(found[f"dtl_{axle}"], np.max(values, axis=0))
