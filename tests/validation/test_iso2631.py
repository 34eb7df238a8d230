"""ISO 2631-1:1997 Wk weighting and the paper's asymptotic weighting (issue 2, test 5)."""

import numpy as np
import pytest

from ridecli.comfort import (
    band_mean_square,
    comfort_band,
    paper_weighting,
    weighted_history,
    wk_weighting,
)

# ISO 2631-1:1997 Table 3: Wk at the nominal one-third-octave band centres 0.5-80 Hz (x 1000).
NOMINAL_FREQUENCIES = [0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0,
                       12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0]
WK_TABLE = [418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988, 902, 768,
            636, 513, 405, 314, 246, 186, 132]


def test_wk_matches_the_published_factors():
    # 0.002 absolute: the table is rounded to 0.001, and the standard computes it at the exact
    # band centres 10^(k/10), which differ from the nominal ones by up to 1.3 %.
    computed = wk_weighting(np.array(NOMINAL_FREQUENCIES))
    np.testing.assert_allclose(computed, np.array(WK_TABLE) / 1000, atol=0.002, rtol=0)


def test_paper_weighting_is_the_asymptote_of_eq_17():
    f = np.array([0.4, 0.5, 1.0, 2.0, 3.0, 4.0, 8.0, 12.5, 40.0, 80.0, 81.0])
    expected = [0, 0.5, 0.5, 0.5, 0.75, 1.0, 1.0, 1.0, 12.5 / 40, 12.5 / 80, 0]
    np.testing.assert_allclose(paper_weighting(f), expected)


def test_exact_frequency_domain_weighting_has_no_bilinear_warping():
    """A 31.5 Hz sine sampled at 100 Hz (630 whole periods in 20 s), weighted by FFT, keeps the
    Wk gain at 31.5 Hz to rounding (a bilinear-discretised filter errs by about -37 % there,
    spec section 5)."""
    rate, n = 100.0, 2000
    signal = np.sin(2 * np.pi * 31.5 * np.arange(n) / rate)
    weighted = weighted_history(signal, rate, "wk")
    gain = np.sqrt(np.mean(weighted**2) / np.mean(signal**2))
    assert gain == pytest.approx(wk_weighting(31.5), rel=1e-9)


def test_band_mean_square_is_parseval():
    rng = np.random.default_rng(0)
    signal = rng.standard_normal((3, 1001))
    signal -= signal.mean(axis=1, keepdims=True)
    total = band_mean_square(signal, 100.0, lambda f: np.ones_like(f))
    np.testing.assert_allclose(total, np.mean(signal**2, axis=1), rtol=1e-12)  # FFT rounding


@pytest.mark.parametrize(("aw", "label"), [
    (0.2, "not uncomfortable"),
    (0.4, "a little uncomfortable"),
    (0.55, "a little uncomfortable / fairly uncomfortable"),
    (0.7, "fairly uncomfortable"),
    (1.2, "uncomfortable"),
    (3.0, "extremely uncomfortable"),
])
def test_comfort_bands_of_annex_c(aw, label):
    assert comfort_band(aw) == label
