"""Issue 13's trims of a statlin evaluation's numpy calls, against the plain versions they
replaced, written here: the secant step with ``np.nan_to_num`` and ``np.clip``, the batch
stacked by ``np.stack``, the low-rank solver's last-coefficient check by ``np.array_equal``.
Each must give the same bits. And the undamped-mode check, which now loops over the flagged
systems only, still names the right one."""

from dataclasses import replace

import numpy as np
import pytest

from ridecli import stability
from ridecli.errors import SimulationError
from ridecli.solvers import low_rank, statlin
from ridecli.solvers.batch import build_batch
from ridecli.vehicle import assemble, static_wheel_loads


def _secant_with_clip(previous, current):
    """statlin's secant step as written before issue 13's trims."""
    x, g = current
    if previous is None:
        return g
    x_old, g_old = previous
    step = x - x_old
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.where(np.abs(step) > 1e-14, (g - g_old) / step, 0.0)
    slope = np.clip(np.nan_to_num(slope, nan=0.0), -0.9, 0.9)
    return x + (g - x) / (1.0 - slope)


def test_secant_step_equals_the_clip_formula():
    rng = np.random.default_rng(5)
    x_old, g_old, x, g = rng.normal(size=(4, 30, 2))
    # edge rows: no step (slope 0), an infinite and a NaN slope, slopes past both clips
    x[0], x_old[0] = 1.0, 1.0
    x[1], x_old[1], g[1], g_old[1] = 1.0 + 1e-13, 1.0, np.inf, 0.0
    g[2], g_old[2] = np.inf, np.inf
    g[3], g_old[3], x[3], x_old[3] = 5.0, 0.0, 1.0, 0.0
    g[4], g_old[4], x[4], x_old[4] = -5.0, 0.0, 1.0, 0.0
    with np.errstate(invalid="ignore"):  # inf - inf of row 2, in both
        found = statlin._secant_step((x_old, g_old), (x, g))
        expected = _secant_with_clip((x_old, g_old), (x, g))
    np.testing.assert_array_equal(found, expected)
    assert statlin._secant_step(None, (x, g)) is g


def test_batch_arrays_equal_np_stack(truck):
    designs = [truck, truck]
    batch = build_batch(designs, [10.0, 20.0], "nonlinear")
    assemblies = [assemble(vehicle, "nonlinear") for vehicle in designs]
    for name in ("mass", "geometry", "road_selection", "stiffness", "damping", "occupant_row"):
        stacked = np.repeat(np.stack([getattr(a, name) for a in assemblies]), 2, axis=0)
        assert getattr(batch, name).dtype == stacked.dtype
        np.testing.assert_array_equal(getattr(batch, name), stacked)
    np.testing.assert_array_equal(batch.wheel_load, np.repeat(
        np.stack([static_wheel_loads(v) for v in designs]), 2, axis=0))


def test_last_coefficients_reused_only_when_equal(truck, class_c_road):
    batch = build_batch([truck], [15.0], "nonlinear")
    start = statlin.starting_point(batch)
    nodes = low_rank.frequency.batch_quadrature(batch, start.damping)
    solver = low_rank.solver(batch, class_c_road, start.damping, nodes, 2000.0)
    first = solver.link_deflection(start.c_eq)[0]
    # equal values: the same result
    assert solver.link_deflection(start.c_eq.copy())[0] is first
    moved = start.c_eq.copy()
    moved[0, 0] = np.nextafter(moved[0, 0], np.inf)  # one ulp: a new solution
    assert solver.link_deflection(moved)[0] is not first
    assert solver.link_deflection(start.c_eq)[0] is not first


def test_undamped_mode_of_a_later_design_is_named(quarter_car):
    undamped = replace(quarter_car, links=tuple(replace(link, damping=0.0)
                                                for link in quarter_car.links))
    batch = build_batch([quarter_car, quarter_car, undamped], [20.0], "equivalent")
    stability.check_damped(batch.subset([0, 1]), batch.damping[:2])  # damped: passes
    with pytest.raises(SimulationError, match="design 2 at 72 km/h has an undamped mode"):
        stability.check_damped(batch, batch.damping, batch.link_names)
