"""Damper laws: dissipation, asymmetry, regularisation, eq. (8) and Gaussian linearisation
(issue 2, test 7)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ridecli.dampers import (
    PowerLawDamper,
    TableDamper,
    equivalent_coefficient,
    power_law_equivalent_closed_form,
)
from ridecli.errors import ModelError

FRONT = PowerLawDamper.from_paper(36.54, 1.487, 0.5996, 1.0)  # the paper's front damper
velocities = st.floats(-20.0, 20.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(c1=st.floats(0.01, 1e4), c2=st.floats(1.0001, 20.0), c3=st.floats(0.05, 2.5),
       bleed=st.floats(0.0, 50.0), v=velocities)
def test_power_law_opposes_motion(c1, c2, c3, bleed, v):
    law = PowerLawDamper.from_paper(c1, c2, c3, bleed)
    assert law.force(v) * v >= 0.0


@settings(max_examples=200, deadline=None)
@given(c=st.floats(0.01, 1e4), eta=st.floats(0.001, 0.999), n=st.floats(0.05, 2.5),
       v=velocities)
def test_textbook_form_is_the_same_curve(c, eta, n, v):
    """F = c [1 + eta sgn v] sgn v |v|^n equals eq. (5) with c1 = c eta, c2 = 1/eta."""
    law = PowerLawDamper.from_textbook(c, eta, n, 0.0)
    speed = abs(v) * 1e3  # mm/s, the unit of the parameters
    direct = c * (1 + eta * np.sign(v)) * np.sign(v) * speed**n
    # the two forms differ by a few roundings of c1 = c eta, c2 = 1/eta and the unit scaling
    assert law.force(v) == pytest.approx(direct, rel=1e-9, abs=1e-300)
    assert law.force(v) * v >= 0.0


@settings(max_examples=200, deadline=None)
@given(points=st.lists(st.floats(0.01, 5.0), min_size=1, max_size=6, unique=True),
       slopes=st.lists(st.floats(0.0, 1e4), min_size=12, max_size=12), v=velocities)
def test_table_law_opposes_motion(points, slopes, v):
    speeds = np.sort(points)
    velocity = np.concatenate((-speeds[::-1], speeds))
    force = np.concatenate((-np.cumsum(slopes[: speeds.size])[::-1],
                            np.cumsum(slopes[6: 6 + speeds.size])))
    law = TableDamper(tuple(velocity), tuple(force))
    assert law.force(v) * v >= 0.0


def test_rebound_compression_ratio():
    for v in (0.01, 0.3, 2.0):  # above the 1 mm/s bleed velocity
        ratio = FRONT.force(v) / -FRONT.force(-v)
        assert ratio == pytest.approx((1 + 1.487) / (1.487 - 1), rel=1e-12)  # rounding only
    assert FRONT.rebound_compression_ratio() == pytest.approx(2.487 / 0.487)


def test_continuous_at_the_bleed_velocity_and_linear_inside():
    bleed = FRONT.v_bleed
    for side in (1.0, -1.0):
        inside = FRONT.force(side * bleed * (1 - 1e-12))
        outside = FRONT.force(side * bleed * (1 + 1e-12))
        # 1e-12 apart in v, the power law's slope c3 F/v moves F by about 1e-12 relative
        assert inside == pytest.approx(outside, rel=1e-9)
        half = FRONT.force(side * bleed / 2)
        assert half == pytest.approx(FRONT.force(side * bleed) / 2, rel=1e-12)  # linear
    assert FRONT.force(0.0) == 0.0


def test_c2_not_above_one_is_refused():
    with pytest.raises(ModelError, match="c2 must be greater than 1"):
        PowerLawDamper.from_paper(36.54, 1.0, 0.6, 1.0)


@pytest.mark.parametrize(("amplitude", "frequency"), [(0.002, 1.5), (0.01, 1.5), (0.05, 8.0)])
def test_eq8_numeric_equals_gamma_closed_form(amplitude, frequency):
    """W_d integrated numerically from the curve against
    2 c1 c2 (X w)^(c3 - 1) Gamma(c3/2 + 1) / (sqrt(pi) Gamma(c3/2 + 3/2)), no bleed."""
    law = PowerLawDamper.from_paper(36.54, 1.487, 0.5996, 0.0)
    numeric = equivalent_coefficient(law, amplitude, frequency)
    exact = power_law_equivalent_closed_form(law.c1, law.c2, law.c3, amplitude, frequency)
    assert numeric == pytest.approx(exact, rel=1e-8)  # quad is run at epsrel 1e-11


def test_eq8_of_a_linear_law_is_its_coefficient():
    law = PowerLawDamper.from_paper(12.0, 2.0, 1.0, 0.0, velocity_scale=1.0)
    # c3 = 1: the odd part is 24 v, the even part dissipates nothing; quad at epsrel 1e-11
    assert equivalent_coefficient(law, 0.01, 2.0) == pytest.approx(24.0, rel=1e-10)


def test_eq8_magnitude_quoted_in_the_spec():
    """About 12 kN s/m at a few millimetres of stroke near the body frequency (spec sec. 3)."""
    c_e = equivalent_coefficient(FRONT, 0.004, 1.6)
    assert 9e3 < c_e < 16e3


@pytest.mark.parametrize("sigma", [0.0004, 0.02, 0.4])
@pytest.mark.parametrize("law", [
    FRONT,
    TableDamper((-1.0, -0.1, 0.1, 1.0), (-2000.0, -500.0, 1500.0, 6000.0)),
], ids=["power", "table"])
@pytest.mark.slow
def test_gaussian_linearisation_against_monte_carlo(law, sigma):
    """Closed-form E[dF/dv] and E[F] against a Monte Carlo average over 4e6 Gaussian
    velocities (derivative by central difference). Sampling error: the slope average has a
    relative standard error below 0.1 % here, the mean force (an average of a quantity whose
    spread exceeds its mean) up to 0.3 %; the tolerances are about four of them."""
    rng = np.random.default_rng(1)
    v = rng.normal(0.0, sigma, 4_000_000)
    h = 1e-3 * sigma
    slope = np.mean((law.force(v + h) - law.force(v - h)) / (2 * h))
    mean = np.mean(law.force(v))
    c_eq, mean_force = law.gaussian_linearisation(sigma)
    assert c_eq == pytest.approx(slope, rel=5e-3)
    assert mean_force == pytest.approx(mean, rel=1e-2)
