"""compare-damping (issue 3): the damper models against independent references.

- A linear law given as the "nonlinear" damper: every model is one linear model, so they agree
  (exactly where they share roads or equations, within standard errors where time meets the
  exact stationary solution).
- Eq. (8) coefficients of the unregularised power law against their closed form.
- statlin's converged c_eq against a Monte Carlo estimate of E[dF/dv] for a Gaussian velocity of
  the RMS it converged to (Stein's identity, E[dF/dv] = E[v F(v)] / sigma^2, uses only F).
- The paired standard error of a ratio of means against the spread of that ratio over repeated
  independent experiments.
"""

import numpy as np
import pytest

from ridecli import studies
from ridecli.config import StrokeConfig
from ridecli.dampers import PowerLawDamper, power_law_equivalent_closed_form

KEYS = ("aw_seat", "aw_seat_wk", "sws_front", "sws_rear", "dtl_front", "dtl_rear")


def _rows(result, model):
    return [row for row in result.rows if row["model"] == model]


@pytest.fixture(scope="module")
def linear_law_document():
    """The paper truck with linear laws equal to Table 1 in place of eq. (5)."""
    overrides = ["suspension.front.damper={law: linear, c: 12000}",
                 "suspension.rear.damper={law: linear, c: 15000}"]
    setup = studies.load_setup(overrides=overrides, run_options={
        "speeds": "30,60,100", "realisations": 16, "duration": 30.0, "seed": 5})
    return studies.compare_damping(setup)


def test_linear_law_models_that_share_roads_are_identical(linear_law_document):
    nonlinear = _rows(linear_law_document, "nonlinear")
    for model in ("equivalent", "equivalent-eq8"):
        for reference, row in zip(nonlinear, _rows(linear_law_document, model), strict=True):
            for key in KEYS:
                # equivalent: the same C matrix over the same roads, to rounding. eq8: eq. (8)
                # of a linear law is c itself up to the quadrature's 1e-11 relative accuracy,
                # which moves a response by far less than 1e-8 of itself.
                assert row[key] == pytest.approx(reference[key], rel=1e-8), (model, key)
                assert row[f"{key}_ratio"] == pytest.approx(1.0, rel=1e-8)


def test_linear_law_statlin_equals_the_exact_solution(linear_law_document):
    exact = _rows(linear_law_document, "equivalent-exact")
    for reference, row in zip(exact, _rows(linear_law_document, "statlin"), strict=True):
        for key in KEYS:
            assert row[key] == reference[key], key  # the same linear solve: bit-identical
        assert row["c_eq_suspension_front"] == 12000.0


def test_linear_law_time_agrees_with_the_exact_solution(linear_law_document):
    """Time-domain means against the exact stationary values: pooled over speeds and responses,
    within 3 standard errors each (an estimate of 16 realisations x 25 s)."""
    exact = _rows(linear_law_document, "equivalent-exact")
    scores = []
    for reference, row in zip(exact, _rows(linear_law_document, "equivalent"), strict=True):
        for key in KEYS:
            scores.append((row[key] - reference[key]) / row[f"{key}_se"])
    # 18 scores, |z| < 3.5 each: a false alarm about once in 100 runs of an unbiased estimate
    # (fewer: the scores are correlated); a missing factor in either method gives |z| >> 10
    assert np.all(np.abs(scores) < 3.5), scores


def test_eq8_coefficients_match_the_closed_form():
    """Without the bleed band eq. (8) of eq. (5) has a closed form (damper_equivalence.py
    docstring)."""
    overrides = ["suspension.front.damper.v_bleed=0", "suspension.rear.damper.v_bleed=0"]
    setup = studies.load_setup(overrides=overrides, run_options={
        "speeds": "60", "realisations": 2, "duration": 6.0, "transient": 1.0})
    amplitude, frequency = 0.008, 1.7
    stroke = StrokeConfig(amplitude=amplitude, frequency=frequency)
    document = studies.compare_damping(setup, stroke)
    found = {damper["link"]: damper["equivalent_eq8"] for damper in document.dampers}
    for name, c1 in (("suspension.front", 36.54), ("suspension.rear", 49.66)):
        law = PowerLawDamper.from_paper(c1, 1.487, 0.5996, 0.0)
        expected = power_law_equivalent_closed_form(law.c1, law.c2, law.c3, amplitude, frequency)
        assert found[name] == pytest.approx(expected, rel=1e-8)  # adaptive quadrature, 1e-11
        row = _rows(document, "equivalent-eq8")[0]
        assert row[f"c_eq_{name.replace('.', '_')}"] == found[name]


def test_statlin_coefficient_is_the_mean_slope_for_its_velocity():
    setup = studies.load_setup(run_options={"speeds": "30,100", "realisations": 2,
                                          "duration": 6.0, "transient": 1.0})
    document = studies.compare_damping(setup)
    rng = np.random.default_rng(11)
    laws = {"suspension.front": PowerLawDamper.from_paper(36.54, 1.487, 0.5996, 1.0),
            "suspension.rear": PowerLawDamper.from_paper(49.66, 1.487, 0.5996, 1.0)}
    for name, law in laws.items():
        records = [record for record in document.statlin if record["link"] == name]
        assert len(records) == 2  # one per speed
        for c_eq, sigma in ((record["c_eq"], record["sigma_v"]) for record in records):
            velocity = rng.normal(0.0, sigma, 2_000_000)
            slope = velocity * law.force(velocity) / sigma**2  # Stein: E[F'(v)] = E[v F]/s^2
            estimate = slope.mean()
            error = slope.std() / np.sqrt(slope.size)
            # statlin stops at a relative change of 1e-5; the Monte Carlo error is ~0.1 %:
            # 4 standard errors plus the iteration tolerance
            assert abs(c_eq - estimate) < 4 * error + 1e-4 * c_eq, (name, c_eq, estimate)


def test_paired_ratio_error_matches_the_spread_over_repeated_experiments():
    """Correlated pairs (a strongly paired design, as common random numbers give): the
    delta-method error must match the actual scatter of the ratio over 4000 experiments."""
    rng = np.random.default_rng(3)
    realisations, trials = 16, 4000
    shared = rng.normal(1.0, 0.2, (trials, realisations))
    baseline = shared + rng.normal(0.0, 0.03, (trials, realisations))
    model = 0.75 * shared + rng.normal(0.0, 0.03, (trials, realisations))
    ratio, error = studies.paired_ratio(model, baseline)
    # the spread of 4000 ratios is known to about 1.1 %, the mean error estimate to better;
    # the delta method itself is accurate to O(1/R) here: 10 % covers both
    assert np.median(error) == pytest.approx(np.std(ratio), rel=0.10)
    assert np.mean(ratio) == pytest.approx(0.75, abs=0.002)
    exact, none = studies.paired_ratio(2.0 * baseline, baseline)
    assert np.allclose(exact, 2.0) and np.allclose(none, 0.0, atol=1e-12)
