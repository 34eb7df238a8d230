"""ride damper fit (issue 12): eq. (5) fitted to bench data recovers the law that made the
data, exactly without noise and within its 95 % intervals as often as a 95 % interval should
with noise; the intervals against two independent methods (the closed-form regression
interval of a linear law, a residual bootstrap of the power law); the fragment it prints is a
damper law the vehicle config accepts, with the fitted curve.

Sources: the laws that generated the data (ridecli.dampers, eq. 5), the textbook
least-squares formulas written in the tests, the bootstrap, and the vehicle schema.
"""

import numpy as np
import pytest
import yaml
from conftest import CONFIGS
from damper_bench import FILE, FRONT, NOISE, SPEEDS, bench_text
from scipy import stats

from ridecli import config
from ridecli.damper_fitting import fit_law
from ridecli.dampers import PowerLawDamper
from ridecli.studies.damper import damper_fit, damper_yaml

#: Bench velocities of the shipped file, rebound and compression [m/s].
VELOCITY = np.array([-s for s in reversed(SPEEDS)] + list(SPEEDS), dtype=float) / 1e3
TRUE = np.array([FRONT["c1"], FRONT["c2"], FRONT["c3"]])
LAW = PowerLawDamper.from_paper(*TRUE, FRONT["v_bleed"])


def test_the_shipped_bench_file_is_what_its_documented_script_writes():
    assert FILE.read_text() == bench_text()


@pytest.mark.parametrize(("law", "expected"), [
    ("power", TRUE),
    ("textbook", [TRUE[0] * TRUE[1], 1 / TRUE[1], TRUE[2]]),  # c = c1 c2, eta = 1/c2
])
def test_noiseless_data_give_the_law_back_exactly(law, expected):
    fit = fit_law(VELOCITY, LAW.force(VELOCITY), law)
    # a zero-residual problem: least squares ends at the law to the solver's tolerance
    assert fit.values == pytest.approx(expected, rel=1e-9)
    assert fit.residual_sd < 1e-9 * np.abs(LAW.force(VELOCITY)).max()


def test_noiseless_linear_data_give_the_coefficient_back_exactly():
    fit = fit_law(VELOCITY, 12000.0 * VELOCITY, "linear")
    assert fit.values[0] == pytest.approx(12000.0, rel=1e-12)


@pytest.mark.slow
def test_noisy_data_fall_within_the_intervals_as_often_as_95_percent_says():
    """400 seeded data sets of the paper's front damper with 30 N noise: each parameter's
    interval holds the true value in about 95 % of them."""
    seeds = range(400)
    covered = np.zeros(3)
    for seed in seeds:
        noise = np.random.default_rng(seed).normal(0.0, NOISE, VELOCITY.size)
        fit = fit_law(VELOCITY, LAW.force(VELOCITY) + noise, "power")
        covered += (fit.lower <= TRUE) & (TRUE <= fit.upper)
    share = covered / len(seeds)
    # binomial SD of a share of 400 at 0.95: 1.1 %; the linearised intervals of a mildly
    # nonlinear model are approximate: 0.95 +- 3 SD (0.917-0.983) covers both
    assert np.all(np.abs(share - 0.95) < 0.033), share


def test_a_linear_law_has_the_closed_form_regression_interval():
    """Least squares through the origin: c = sum(v F) / sum(v^2), s^2 = RSS / (n - 1),
    SE = s / sqrt(sum v^2), half-width t_{0.975, n-1} SE (any regression text)."""
    force = 9000.0 * VELOCITY + np.random.default_rng(3).normal(0.0, 200.0, VELOCITY.size)
    fit = fit_law(VELOCITY, force, "linear")
    c = np.dot(VELOCITY, force) / np.dot(VELOCITY, VELOCITY)
    residual = force - c * VELOCITY
    n = VELOCITY.size
    error = np.sqrt(np.dot(residual, residual) / (n - 1) / np.dot(VELOCITY, VELOCITY))
    half = stats.t.ppf(0.975, n - 1) * error
    # the same formulas: rounding only
    assert fit.values[0] == pytest.approx(c, rel=1e-10)
    assert fit.standard_errors[0] == pytest.approx(error, rel=1e-8)
    assert (fit.lower[0], fit.upper[0]) == pytest.approx((c - half, c + half), rel=1e-9)


def test_power_law_errors_agree_with_a_residual_bootstrap():
    force = LAW.force(VELOCITY) + np.random.default_rng(11).normal(0.0, NOISE, VELOCITY.size)
    fit = fit_law(VELOCITY, force, "power")
    rng = np.random.default_rng(0)
    centred = fit.residuals - fit.residuals.mean()
    inflate = np.sqrt(VELOCITY.size / fit.degrees_of_freedom)  # residuals' lost dof
    draws = [fit_law(VELOCITY, fit.fitted + inflate * rng.choice(centred, VELOCITY.size),
                     "power").values for _ in range(300)]
    spread = np.std(draws, axis=0, ddof=1)
    # 300 replicates fix a standard deviation to about 4 % (1/sqrt(2 x 300)); the Jacobian's
    # linearisation adds a few per cent here: 15 % is 3.5 of those sampling SDs
    assert fit.standard_errors == pytest.approx(spread, rel=0.15)


def test_the_shipped_bench_data_recover_the_papers_front_damper():
    result = damper_fit(FILE)
    for record, true in zip(result.parameters, TRUE, strict=True):
        assert record["lower"] <= true <= record["upper"], record


@pytest.mark.parametrize("law", ["power", "textbook", "linear"])
def test_the_fragment_is_a_damper_the_vehicle_accepts_with_the_fitted_curve(law, tmp_path):
    result = damper_fit(FILE, law)
    fragment = yaml.safe_load(damper_yaml(result))
    document = yaml.safe_load((CONFIGS / "vehicle.yaml").read_text())
    document["suspension"]["front"].update(fragment)  # as pasted under suspension.front
    path = tmp_path / "fitted.yaml"
    path.write_text(yaml.safe_dump(document, sort_keys=False))
    vehicle = config.to_vehicle(config.load("vehicle", path)[0])
    damper = next(link.damper for link in vehicle.links if link.name == "suspension.front")
    velocity = np.array([row["velocity"] for row in result.rows])
    fitted = np.array([row["fitted"] for row in result.rows])
    # the vehicle's law (converted from the fragment's units) is the fitted curve: rounding
    assert damper.force(velocity) == pytest.approx(fitted, rel=1e-9, abs=1e-9)


def test_velocity_unit_m_s_gives_the_same_curve_in_other_units():
    in_mm = damper_fit(FILE)
    in_m = damper_fit(FILE, velocity_unit="m/s")
    assert in_m.damper["v_bleed"] == pytest.approx(1e-3)  # 1 mm/s, whatever the unit
    # c1 converts by 1000^c3 (docs/model.md, power-law units)
    assert in_m.damper["c1"] == pytest.approx(in_mm.damper["c1"] * 1000 ** in_mm.damper["c3"],
                                              rel=1e-6)
    assert [row["fitted"] for row in in_m.rows] == pytest.approx(
        [row["fitted"] for row in in_mm.rows], rel=1e-7, abs=1e-6)
