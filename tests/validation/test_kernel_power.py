"""The kernel's ``x ** y`` (ridecli/solvers/power.py) against an independent reference.

Source: ``exp(y log x)`` evaluated by numpy in extended precision (x87 long double, 64-bit
significand: its own error is below ``|y ln x| * 2^-63``, 2000 times below the bound tested),
and the stated bound of the module, ``(1.5 |y ln x| + 4) * 2^-52`` relative.
"""

import numba
import numpy as np

from ridecli.dampers import PowerLawDamper
from ridecli.solvers.power import power


@numba.njit(error_model="numpy")
def _powers(x, y):
    out = np.empty(x.size)
    for i in range(x.size):
        out[i] = power(x[i], y[i])
    return out


def _reference(x, y):
    """``x ** y`` in extended precision."""
    return np.exp(y.astype(np.longdouble) * np.log(x.astype(np.longdouble)))


def test_power_is_within_its_stated_bound_over_the_dampers_range():
    rng = np.random.default_rng(0)
    # relative velocities 1 um/s .. 100 m/s (bleed velocities down to 1e-6 m/s, the largest
    # strokes far below 100 m/s), exponents up to the configuration's limit of 4
    x = 10.0 ** rng.uniform(-6.0, 2.0, 200_000)
    y = rng.uniform(0.01, 4.0, x.size)
    exact = _reference(x, y)
    error = np.abs(_powers(x, y) / exact - 1.0).astype(float)
    bound = (1.5 * np.abs(y * np.log(x)) + 4.0) * 2.0**-52
    assert np.all(error <= bound)
    assert error.max() < 3e-14  # |y ln x| <= 4 ln(1e6) = 55: the bound is 8.9e-16 .. 1.9e-14


def test_power_at_the_extremes_of_the_float_range():
    # the smallest normal and huge arguments: still within the bound while |y ln x| <= 708
    x = np.array([2.2250738585072014e-308, 1e-300, 1e-20, 1.0, 1.5, 1e20, 1e300])
    y = np.array([0.5, 1.0, 4.0, 3.0, 0.5, 4.0, 1.0])
    error = np.abs(_powers(x, y) / _reference(x, y) - 1.0).astype(float)
    assert np.all(error <= (1.5 * np.abs(y * np.log(x)) + 4.0) * 2.0**-52)
    assert _powers(np.array([1.0]), np.array([2.7]))[0] == 1.0  # log 1 = 0 exactly


def test_kernel_force_matches_the_damper_law_within_the_bound():
    from ridecli.solvers.forces import power_force

    @numba.njit(error_model="numpy")
    def forces(rates, c1, c2, c3, bleed):
        out = np.empty(rates.size)
        for i in range(rates.size):
            out[i] = power_force(rates[i], c1 * (1.0 + c2), c1 * (1.0 - c2), c3, bleed,
                                 1.0 / bleed)
        return out

    law = PowerLawDamper.from_paper(36.54, 1.487, 0.5996, 1.0)  # the default front damper
    rates = np.concatenate((np.linspace(-2.0, 2.0, 4001), [0.0, 1e-4, -1e-4, 1e-3, -1e-3]))
    ours = forces(rates, law.c1, law.c2, law.c3, law.v_bleed)
    expected = law.force(rates)
    # |c3 ln v| <= 0.6 ln(1e3) = 4.1 outside the bleed band: bound (1.5 x 4.1 + 4) 2^-52 =
    # 2.3e-15,
    # plus one rounding each of the bleed band's speed / bleed and of the gain: 3e-15
    assert np.allclose(ours, expected, rtol=3e-15, atol=0.0)
    assert ours[rates == 0.0].tolist() == [0.0, 0.0]


def test_the_bound_counts_the_rounding_of_y_ln_x():
    """The module first stated (|y ln x| + 4) 2^-52, which left out the rounding of
    t = y ln x (up to |t| 2^-53 relative in the result): a random search of the review
    (1e6 points, |t| in 50..708) found 1.07 times it at this point. The corrected bound
    counts it."""
    x, y = np.array([2.786997913026943]), np.array([-532.7581739492247])
    error = float(np.abs(_powers(x, y)[0] / _reference(x, y)[0] - 1.0))
    t = abs(y[0] * np.log(x[0]))
    assert error > (t + 4.0) * 2.0**-52  # the first bound fails here
    assert error <= (1.5 * t + 4.0) * 2.0**-52
