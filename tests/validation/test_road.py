"""Generated road profiles against ISO 8608 (issue 2, test 6)."""

import numpy as np
import pytest
from scipy import signal

from ridecli.responses import road_profiles
from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum, SpectralRoad

SPECTRUM = RoadSpectrum(256e-6)  # class C
DX = 0.02
LENGTH = 40_000.0  # [m] per realisation
REALISATIONS = 6


def third_octave_bands(low=0.05, high=3.0):
    """Centres and edges of the one-third-octave bands from ``low`` to ``high`` [cycles/m]."""
    count = int(np.floor(np.log2(high / low) * 3)) + 1
    centres = low * 2.0 ** (np.arange(count) / 3)
    return centres, centres * 2 ** (-1 / 6), centres * 2 ** (1 / 6)


def band_averages(frequency, density, lower, upper):
    return np.array([density[(frequency >= lo) & (frequency < hi)].mean()
                     for lo, hi in zip(lower, upper, strict=True)])


@pytest.mark.parametrize("road", [OrnsteinUhlenbeckRoad(SPECTRUM), SpectralRoad(SPECTRUM)],
                         ids=["ou", "spectral"])
@pytest.mark.slow
def test_profile_psd_follows_the_iso_8608_line(road):
    """Welch PSD of the generated profiles, averaged over one-third-octave bands 0.05-3
    cycles/m, within 10 % of the ISO line Gq(n0) (n/n0)^-2. The OU spectrum falls below the line
    by n^2/(n^2 + nq^2), 4.6 % at 0.05 cycles/m (the eq. 3 cut-off), inside the 10 %; the
    estimate's own scatter is about 2 % per band with 6 x 40 km of road."""
    profiles = road_profiles(road, LENGTH, DX, seed=5, realisations=REALISATIONS)
    frequency, density = signal.welch(profiles, fs=1 / DX, nperseg=2**15, axis=1)
    density = density.mean(axis=0)
    centres, lower, upper = third_octave_bands()
    measured = band_averages(frequency, density, lower, upper)
    iso = band_averages(frequency, SPECTRUM.iso(np.maximum(frequency, 1e-9)), lower, upper)
    np.testing.assert_allclose(measured, iso, rtol=0.10)


def test_ou_profile_variance_is_the_analytic_ou_variance():
    """Sample variance against pi n0^2 Gq(n0) / (2 nq): 6 x 40 km hold about 16 000 correlation
    lengths 1/(2 pi nq), so the estimate's relative standard error is about 1.3 %; 5 % is four
    of them."""
    road = OrnsteinUhlenbeckRoad(SPECTRUM)
    profiles = road_profiles(road, LENGTH, DX, seed=9, realisations=REALISATIONS)
    analytic = np.pi * SPECTRUM.n0**2 * SPECTRUM.gq_n0 / (2 * SPECTRUM.nq)
    assert road.variance == pytest.approx(analytic, rel=1e-12)
    assert np.mean(np.var(profiles, axis=1)) == pytest.approx(analytic, rel=0.05)


@pytest.mark.slow
def test_spectral_profile_variance_is_the_band_integral():
    """A random-phase sum over a full period has variance sum A_k^2/2 exactly, a Riemann sum of
    integral Gq(n) dn over [n_min, n_max] with dn = 1/L = 2.5e-5 cycles/m: within 0.5 %."""
    road = SpectralRoad(SPECTRUM, n_min=0.011, n_max=10.0)
    profile = road_profiles(road, LENGTH, DX, seed=2, realisations=1)[0]
    analytic = SPECTRUM.gq_n0 * SPECTRUM.n0**2 * (1 / 0.011 - 1 / 10.0)
    assert road.variance == pytest.approx(analytic, rel=1e-6)
    assert np.var(profile) == pytest.approx(analytic, rel=0.005)


def test_ou_discretisation_is_exact_for_any_step():
    """Lag-one autocorrelation of the discrete OU sequence is exp(-2 pi nq dx) for a coarse
    step too (1 m): the exact discretisation, not Euler's 1 - 2 pi nq dx."""
    road = OrnsteinUhlenbeckRoad(SPECTRUM)
    profile = road_profiles(road, 2_000_000.0, 1.0, seed=4, realisations=1)[0]
    lag_one = np.corrcoef(profile[:-1], profile[1:])[0, 1]
    # 2e6 samples: the estimate's standard error is about (1 - rho^2)/sqrt(N) = 1e-4
    assert lag_one == pytest.approx(np.exp(-2 * np.pi * SPECTRUM.nq * 1.0), abs=1e-3)


def test_a_realisation_does_not_depend_on_the_count_or_length_drawn():
    road = OrnsteinUhlenbeckRoad(SPECTRUM)
    few = road_profiles(road, 500.0, DX, seed=3, realisations=2)
    many = road_profiles(road, 800.0, DX, seed=3, realisations=5)
    np.testing.assert_array_equal(few, many[:2, : few.shape[1]])


def test_measured_profile_psd_drives_the_frequency_method(truck):
    """A measured profile's smoothed Welch PSD stands in for the road spectrum in the frequency
    methods: for 30 km of an OU road the responses come within 3 % of those of the exact OU
    spectrum (measured up to 1.6 % over three roads; the profile's own sampling scatter, which
    falls with its length, is most of it)."""
    from ridecli.road import MeasuredRoad
    from ridecli.solvers import frequency
    from ridecli.solvers.batch import build_batch

    road = OrnsteinUhlenbeckRoad(SPECTRUM)
    profile = road_profiles(road, 30_000.0, 0.01, seed=12, realisations=1)[0]
    measured = MeasuredRoad(np.arange(profile.size) * 0.01, profile)
    batch = build_batch([truck], [40 / 3.6, 80 / 3.6], "equivalent")
    exact = frequency.responses(batch, frequency.solve(batch, road), 55.0)
    estimated = frequency.responses(batch, frequency.solve(batch, measured), 55.0)
    for key in ("aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear"):
        np.testing.assert_allclose(estimated[key], exact[key], rtol=0.03, err_msg=key)


def test_a_long_ou_road_drawn_in_pieces_is_the_single_draw_to_the_bit(monkeypatch):
    # Reference: the exact OU discretisation written here as one draw of every normal and
    # one lfilter over the whole row (what generate did before it drew in pieces); pieces
    # of 1000 samples, so that 2.5 pieces and the lfilter path (above the Python limit, here
    # lowered to 1500) are both crossed.
    from scipy import signal

    from ridecli import road as road_module

    road = road_module.OrnsteinUhlenbeckRoad(road_module.RoadSpectrum(256e-6))
    monkeypatch.setattr(road_module, "GENERATION_PIECE", 1000)
    for limit, length in ((10**9, 25.0), (1500, 25.0), (1500, 9.99)):
        monkeypatch.setattr(road_module, "PYTHON_RECURSION_LIMIT", limit)
        drawn = road.generate(length, 0.01, np.random.default_rng(3), 2)
        samples = int(np.ceil(length / 0.01)) + 1
        rho = np.exp(-2.0 * np.pi * road.spectrum.nq * 0.01)
        innovations = np.random.default_rng(3).standard_normal((2, samples))
        innovations[:, 1:] *= np.sqrt(road.variance * (1.0 - rho**2))
        innovations[:, 0] *= np.sqrt(road.variance)
        expected = signal.lfilter([1.0], [1.0, -rho], innovations, axis=-1)
        assert np.array_equal(drawn, expected), (limit, length)
