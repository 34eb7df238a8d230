"""``ride sensitivity`` against known indices (issue 11).

The indices come from :func:`ridecli.algorithms.sensitivity.indices` (SALib's Saltelli sampling
and estimators, Morris screening), the same function ``ride sensitivity`` calls. References:
the Ishigami function's analytic Sobol indices; the exact elementary effects of a linear
function; and, on the quarter car with linear dampers, the indices of its closed-form
frequency solution (quarter_car_exact.py) integrated by Gauss-Legendre quadrature over the
design box, in this test.

Tolerances: each estimate must lie within two half-widths of its own 95 % bootstrap interval
of the reference (about four bootstrap standard deviations: the seeds are fixed, so this is a
bound on the sampling error of the sample size used, not a flaky test), and the half-widths
are required to be small enough for the comparison to mean something.
"""

import numpy as np
import pytest
import yaml
from conftest import CONFIGS
from quarter_car_exact import exact_objectives

from ridecli import config, studies
from ridecli.algorithms import sensitivity
from ridecli.solvers import frequency
from ridecli.solvers.batch import build_batch
from ridecli.studies.sensitivity import load_study
from ridecli.studies.sensitivity import sensitivity as study

#: Ishigami's parameters and its analytic indices (Ishigami & Homma 1990; e.g. Saltelli et al.,
#: Global Sensitivity Analysis: The Primer, 2008, sec. 4.7).
A, B = 7.0, 0.1
ISHIGAMI_S1 = [0.3139, 0.4424, 0.0]
ISHIGAMI_ST = [0.5576, 0.4424, 0.2437]


def ishigami(x):
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def within_intervals(estimate, half_width, reference, largest):
    """Every estimate within two of its 95 % half-widths of the reference, every half-width
    below ``largest``."""
    estimate, half_width = np.ravel(estimate), np.ravel(half_width)
    assert np.all(half_width < largest), half_width
    np.testing.assert_array_less(np.abs(estimate - np.ravel(reference)), 2 * half_width)


def test_ishigami_sobol_indices_against_their_analytic_values():
    """N = 4096 (20 480 evaluations): the bootstrap half-widths are about 0.03 for S1 and
    0.01-0.04 for ST, well below the indices' spread."""
    found = sensitivity.indices(ishigami, [-np.pi] * 3, [np.pi] * 3, "sobol", 4096, seed=3)
    assert found.evaluations == 4096 * 5
    # the analytic values are given to 4 decimals: 5e-5 of rounding on top of the sampling
    within_intervals(found.values["s1"], found.values["s1_conf"] + 5e-5, ISHIGAMI_S1, 0.05)
    within_intervals(found.values["st"], found.values["st_conf"] + 5e-5, ISHIGAMI_ST, 0.05)


def test_the_same_seed_gives_the_same_indices_and_another_seed_others():
    first, again, other = (sensitivity.indices(ishigami, [-np.pi] * 3, [np.pi] * 3, "sobol",
                                               256, seed=seed) for seed in (0, 0, 1))
    for key in first.values:
        np.testing.assert_array_equal(first.values[key], again.values[key])
    assert not np.array_equal(first.values["s1"], other.values["s1"])


def test_morris_elementary_effects_of_a_linear_function_are_exact():
    """f = sum a_i x_i: every elementary effect per normalised range is a_i (u_i - l_i), so
    mu = that, mu* = its absolute value and sigma = 0, up to rounding (1e-9 relative)."""
    slopes = np.array([2.0, -0.5, 0.0, 10.0])
    lower, upper = np.array([0.0, -1.0, 5.0, 1.0]), np.array([1.0, 3.0, 6.0, 1.5])
    found = sensitivity.indices(lambda x: x @ slopes, lower, upper, "morris", 20, seed=2)
    assert found.evaluations == 20 * 5
    effect = slopes * (upper - lower)
    np.testing.assert_allclose(found.values["mu"][:, 0], effect, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(found.values["mu_star"][:, 0], np.abs(effect), rtol=1e-9,
                               atol=1e-9)
    np.testing.assert_allclose(found.values["sigma"][:, 0], 0.0, atol=1e-9)


#: The quarter car with a linear front damper (no power law): stiffness and damping vary over
#: a box wide enough to interact.
BOX = {"kfs": ("suspension.front.stiffness", 150000.0, 260000.0),        # [N/m]
       "cfs": ("suspension.front.damping", 3000.0, 9000.0)}              # [N s/m]
TERMS = {"f1": "aw_seat", "f2": "sws_front", "f4": "dtl_front"}


def _quarter_car_document():
    document = yaml.safe_load((CONFIGS / "quarter-car.yaml").read_text())
    del document["suspension"]["front"]["damper"]  # linear: the equivalent damping
    return document


def _grid_responses(document, road, nodes):
    """The exact frequency-domain responses (T, n, n) at every grid design (k_i, c_j)."""
    vehicles = []
    for stiffness in nodes[0]:
        for damping in nodes[1]:
            varied = yaml.safe_load(yaml.safe_dump(document))
            varied["suspension"]["front"].update(stiffness=float(stiffness),
                                                 damping=float(damping))
            vehicles.append(config.to_vehicle(config.validate("vehicle", varied, "test")))
    batch = build_batch(vehicles, [60 / 3.6], "equivalent")
    result = frequency.responses(batch, frequency.solve(batch, road, grid=frequency.FINE_GRID),
                                 duration=55.0)
    return np.stack([result[key].reshape(len(nodes[0]), len(nodes[1]))
                     for key in TERMS.values()])


def _quadrature_indices(values, weights):
    """First- and total-order indices of f(x1, x2) on a tensor grid with weights summing to 1
    along each axis: S1_i = Var(E[f | x_i]) / Var f, ST_i = E[Var(f | x_~i)] / Var f."""
    w1, w2 = weights
    mean = w1 @ values @ w2
    variance = w1 @ (values - mean) ** 2 @ w2
    given_1, given_2 = values @ w2, w1 @ values  # E[f | x1], E[f | x2]
    s1 = [w1 @ (given_1 - mean) ** 2 / variance, w2 @ (given_2 - mean) ** 2 / variance]
    st = [w1 @ (values - given_2[None, :]) ** 2 @ w2 / variance,  # E_x2[Var_x1(f | x2)]
          w1 @ (values - given_1[:, None]) ** 2 @ w2 / variance]  # E_x1[Var_x2(f | x1)]
    return np.array(s1), np.array(st)


def _quarter_car_setup():
    """The quarter car with a linear damper and the setup over :data:`BOX` and :data:`TERMS`:
    (its vehicle document, the setup)."""
    document = _quarter_car_document()
    optimise = {"variables": {name: {"path": path, "lower": low, "upper": high}
                              for name, (path, low, high) in BOX.items()},
                "objective": {"terms": TERMS}}
    return document, studies.load_setup(document, optimise=optimise,
                                        sections=("vehicle", "road", "run", "optimise"))


@pytest.mark.slow
def test_quarter_car_indices_against_a_quadrature_of_the_closed_form_solution():
    """``ride sensitivity --config configs/pareto-quarter-car.yaml`` (a pareto config: its
    objectives aw_seat and dtl_front are the responses) against the Sobol indices of the
    quarter car's closed-form frequency solution (quarter_car_exact.py, none of ride's code)
    integrated over a 24 x 24 Gauss-Legendre grid of the config's box (smooth responses: the
    quadrature error, 16 against 24 nodes, is below 1e-4).

    Tolerance: 0.025 absolute on every index at N = 1024. The largest error over seeds 0, 1, 2
    measured 0.11, 0.036, 0.020 and 0.013 at N = 128, 256, 512 and 1024 (scrambled Sobol'
    points: about 1/N), so 0.025 is twice the worst at this N; a wrong variable, estimator or
    normalisation moves an index by 0.02-0.5. The bootstrap intervals must cover the reference
    too (they are wider: 0.02-0.10)."""
    setup = load_study(CONFIGS / "quarter-car.yaml", None, None,
                       CONFIGS / "pareto-quarter-car.yaml")
    result = study(setup, "sobol", 1024)
    x, w = np.polynomial.legendre.leggauss(24)
    box = {"kfs": (1e5, 4e5), "cf": (1e3, 12e3)}  # configs/pareto-quarter-car.yaml [N/m], [N s/m]
    stiffness, damping = (low + (high - low) * (x + 1) / 2 for low, high in box.values())
    grid = np.meshgrid(stiffness, damping, indexing="ij")
    exact = exact_objectives(grid[0].ravel(), grid[1].ravel(), 60 / 3.6)
    assert [variable["name"] for variable in result.variables] == list(box)
    for values, response in zip(exact, ("aw_seat", "dtl_front"), strict=True):
        s1, st = _quadrature_indices(values.reshape(24, 24), [w / 2, w / 2])
        rows = {row["variable"]: row for row in result.rows if row["response"] == response}
        for key, reference in (("s1", s1), ("st", st)):
            found = np.array([rows[name][key] for name in box])
            np.testing.assert_allclose(found, reference, rtol=0, atol=0.025)
            within_intervals(found, [rows[name][key + "_conf"] for name in box], reference,
                             0.15)


def test_active_bounds_and_elasticities_against_the_exact_solution():
    """The quarter car with a linear damper at k on its lower bound, c inside the box: the
    bound found active, and each elasticity (x / f) df/dx against the exact frequency solution
    differentiated here with a step of 1e-4 of the value. The code's steps are 2 % of the range
    (one-sided at the bound, central inside), so its error is bounded by Taylor's remainder:
    h |f''| / 2 one-sided and h^2 |f'''| / 6 central; the test allows h |f''| (twice the
    one-sided bound, f'' from the same exact solution), 1e-4 of f' (the reference's own step)
    and the production frequency grid's error: 1e-5 of f (tests/validation/test_covariance.py)
    in each of the two values differenced, 2e-5 x / h in the elasticity."""
    document, setup = _quarter_car_setup()
    at = {"kfs": 150000.0, "cfs": 6500.0}
    design = yaml.safe_load(yaml.safe_dump(document))
    design["suspension"]["front"].update(stiffness=at["kfs"], damping=at["cfs"])
    result = study(setup, "morris", 2, design=design)
    records = {(row["variable"], row["term"]): row for row in result.active_bounds}
    assert {name: records[(name, "f1")]["active"] for name in BOX} == {"kfs": "lower",
                                                                       "cfs": "no"}
    road = config.to_road(setup.road)
    for v, name in enumerate(BOX):
        x = at[name]
        step = 1e-4 * x
        nodes = [[at["kfs"]], [at["cfs"]]]
        nodes[v] = [x - step, x, x + step]
        values = _grid_responses(document, road, nodes).reshape(len(TERMS), 3)
        slope = (values[:, 2] - values[:, 0]) / (2 * step)
        curvature = np.abs(values[:, 2] - 2 * values[:, 1] + values[:, 0]) / step**2
        span = BOX[name][2] - BOX[name][1]
        h = 0.02 * span
        for k, term in enumerate(TERMS):
            row = records[(name, term)]
            exact = x / values[k, 1] * slope[k]
            bound = (x / values[k, 1] * (h * curvature[k] + 1e-4 * abs(slope[k]))
                     + 2e-5 * x / h)
            assert row["elasticity"] == pytest.approx(exact, abs=bound), (name, term)
            if row["active"] == "lower":  # moving the lower bound down by 1 % of the range
                gain = 100 * slope[k] * 0.01 * span / values[k, 1]
                assert row["gain_per_percent_range"] == pytest.approx(
                    gain, abs=100 * 0.01 * span * bound / x)
            else:
                assert row["gain_per_percent_range"] is None
