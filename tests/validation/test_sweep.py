"""ride sweep (issue 5): Table 4 against its own definition, the paired errors against a
bootstrap over realisations, and a one-speed sweep against `simulate`."""

from dataclasses import replace

import numpy as np
import pytest
from conftest import ROOT

from ridecli import config, studies
from ridecli.responses import evaluate

DESIGN = ROOT / "results" / "optimise" / "best-pso.yaml"  # a committed optimum


@pytest.fixture(scope="module")
def document():
    setup = studies.load_setup(run_options={"speeds": "40,70,100", "realisations": 4,
                                          "duration": 10.0, "transient": 2.0, "seed": 2})
    return studies.sweep(setup, DESIGN)


def test_fall_ratios_follow_from_the_original_and_optimized_rows(document):
    cells = {(row["term"], row["row"], row["speed_kmh"]): row["value"]
             for row in document.table4}
    averages = {row["term"]: row["average"] for row in document.table4_average}
    for term in studies.TABLE4_TERMS:
        falls = []
        for speed in document.speeds_kmh:
            original, optimised = cells[(term, "Original", speed)], cells[(term, "Optimized",
                                                                           speed)]
            expected = (original - optimised) / original * 100
            falls.append(cells[(term, "Fall ratio (%)", speed)])
            assert falls[-1] == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert averages[term] == pytest.approx(np.mean(falls), rel=1e-12)


@pytest.mark.slow
def test_paired_errors_match_a_bootstrap_over_realisations():
    setup = studies.load_setup(run_options={"speeds": "40,80", "realisations": 24,
                                          "duration": 8.0, "transient": 2.0, "seed": 9})
    vehicles = [config.to_vehicle(setup.vehicle),
                config.to_vehicle(config.load("vehicle", DESIGN)[0])]
    evaluation = evaluate(vehicles, config.to_road(setup.road), config.to_run(setup.run))
    rng = np.random.default_rng(0)
    for key in ("aw_seat", "dtl_rear"):
        samples = evaluation.samples[key]
        found = studies.fall_ratio(samples[0], samples[1])
        draws = rng.integers(0, 24, (4000, 24))  # resample realisations, pairs kept together
        boot = [studies.fall_ratio(samples[0][:, d], samples[1][:, d]) for d in draws]
        ratio_spread = np.std([b["ratio"] for b in boot], axis=0)
        average_spread = np.std([b["average"] for b in boot])
        # the bootstrap's spread of a mean over R samples is sqrt((R-1)/R) = 0.98 of the
        # analytic error on the same data; 4000 draws fix it to about 1 %; the delta method's
        # neglected second-order terms are below 1 % at these SEs: 12 % is generous
        assert ratio_spread == pytest.approx(found["ratio_se"], rel=0.12), key
        assert average_spread == pytest.approx(found["average_se"], rel=0.12), key


def test_one_speed_sweep_equals_simulate():
    options = {"speeds": "60", "realisations": 2, "duration": 8.0, "transient": 2.0, "seed": 3}
    swept = studies.sweep(studies.load_setup(run_options=options), DESIGN)
    simulated = studies.simulate(studies.load_setup(run_options=options)).rows[0]
    rows = {(row["response"], row["row"]): row for row in swept.table4}
    for key in studies.TABLE4_TERMS.values():
        assert rows[(key, "Original")]["value"] == simulated[key]  # the same roads: exact
    assert swept.rows[0] == {"design": "Original", **simulated}


def test_time_domain_seat_psd_matches_the_exact_spectrum_of_the_linear_model():
    """The PSD panel of Figure 10: Welch of the simulated seat acceleration (linear dampers,
    24 roads) against |H(f)|^2 G_q(f) of the same model, in bands around the body modes."""
    setup = studies.load_setup(run_options={"speeds": "60", "realisations": 24, "seed": 5,
                                          "duration": 30.0, "transient": 3.0,
                                          "damping": "equivalent"})
    vehicle = config.to_vehicle(setup.vehicle)
    road = config.to_road(setup.road)
    settings = config.to_run(setup.run)
    timed = evaluate([vehicle], road, settings, spectra=True)
    exact = evaluate([vehicle], road, replace(settings, method="frequency"), spectra=True)
    welch_f, welch = timed.info["psd_frequency"], timed.info["seat_psd"][0, 0].mean(axis=0)
    exact_f, exact_psd = exact.info["psd_frequency"], exact.info["seat_psd"][0, 0, 0]
    for low, high in ((0.7, 1.5), (1.5, 3.0), (3.0, 8.0), (8.0, 15.0)):
        band = (welch_f >= low) & (welch_f < high)
        simulated = np.trapezoid(welch[band], welch_f[band])
        fine = np.linspace(low, high, 4000)  # the exact PSD between its quadrature nodes
        expected = np.trapezoid(np.interp(fine, exact_f, exact_psd), fine)
        # the 24-road mean square of the seat acceleration is itself known to 4.2 % (its
        # measured standard error); a band's power, a part of it, to roughly 5-8 %: 15 % is
        # 2-3 of those (seen: -9 % to -1 %, with the whole sample 2.7 % below the exact value)
        assert simulated == pytest.approx(expected, rel=0.15), (low, high)
