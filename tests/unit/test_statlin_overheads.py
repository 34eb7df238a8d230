"""What issue 13's cuts of statlin's per-call overhead replaced, against the plain versions
written here: the prepared power laws against the Gaussian expectation integrated by quadrature,
the tail without ``np.nan_to_num`` against the formula with it, the variances of all responses
in one integration against each alone, the remembered weightings and memory reading, the
one-realisation mean and the one-shot finiteness test."""

import numpy as np
import pytest
from scipy import integrate

from ridecli import budget
from ridecli.comfort import paper_weighting, wk_weighting
from ridecli.dampers import PowerLawDamper, PowerLaws
from ridecli.errors import SimulationError
from ridecli.responses import Evaluation, _check_finite
from ridecli.solvers import frequency
from ridecli.solvers.batch import build_batch

#: Laws of every branch: bleed band, none (c3 >= 1, so p' is bounded at 0), a narrow band.
LAWS = [PowerLawDamper(3000.0, 1.5, 0.6), PowerLawDamper(5000.0, 1.2, 1.3, v_bleed=0.0),
        PowerLawDamper(800.0, 2.0, 0.4, v_bleed=0.01)]


def _expectations(law, sigma):
    """``E[dF/dv]`` and ``E[F]`` for ``v ~ N(0, sigma^2)`` by quadrature of eq. (5)'s law."""
    vb, c3 = law.v_bleed, law.c3

    def profile(speed):  # p(|v|), linear inside the bleed band
        return vb ** (c3 - 1.0) * speed if speed < vb else speed**c3

    def slope(speed):  # p'(|v|)
        return vb ** (c3 - 1.0) if speed < vb else c3 * speed ** (c3 - 1.0)

    def density(v):
        return np.exp(-0.5 * (v / sigma) ** 2) / (sigma * np.sqrt(2.0 * np.pi))

    def expect(function):  # both half-lines, split at the band's edge
        pieces = [(0.0, vb), (vb, np.inf)] if vb > 0 else [(0.0, np.inf)]
        return sum(integrate.quad(lambda s: function(s) * density(s), low, high,
                                  epsabs=0.0, epsrel=1e-13, limit=200)[0]
                   for low, high in pieces)

    # dF/dv = c1 (c2 + sgn v) p'(|v|): the sgn part cancels over the symmetric density, and
    # F = c1 (1 + c2 sgn v) p(|v|): the c2 part cancels
    return (2.0 * law.c1 * law.c2 * expect(slope), 2.0 * law.c1 * expect(profile))


def _prepared(laws):
    return PowerLaws(*(np.array([getattr(law, name) for law in laws])
                       for name in ("c1", "c2", "c3", "v_bleed")))


@pytest.mark.parametrize("chosen", [[0, 1, 2], [0, 2], [1]])  # mixed, all bleed, none
def test_prepared_power_laws_equal_the_gaussian_expectation(chosen):
    laws = [LAWS[index] for index in chosen]
    prepared = _prepared(laws)
    for sigma in (2e-3, 0.05, 0.4):
        slope, mean = prepared.linearise(np.full(len(laws), sigma))
        for column, law in enumerate(laws):
            expected = _expectations(law, sigma)
            # quadrature at epsrel 1e-13 against the closed form's incomplete gamma functions
            # (1e-14): 1e-9 leaves room for the band edge's kink only
            assert slope[column] == pytest.approx(expected[0], rel=1e-9)
            assert mean[column] == pytest.approx(expected[1], rel=1e-9)


def test_prepared_power_laws_at_rest_take_the_limits():
    slope, mean = _prepared(LAWS).linearise(np.array([0.0, 0.0, 1e-200]))
    # no motion: inside the bleed band the law is linear, E[dF/dv] = c1 c2 v_bleed^(c3-1), no
    # mean force; without a band (c3 > 1) the slope at rest is 0, which the clamp of sigma at
    # 1e-150 m/s leaves as c1 c2 c3 (2e-300)^0.15 Gamma(0.65) / sqrt(pi) = 7e-42 N s/m (atol)
    np.testing.assert_allclose(slope, [3000.0 * 1.5 * 1e-3 ** -0.4, 0.0,
                                       800.0 * 2.0 * 0.01 ** -0.6], rtol=1e-14, atol=1e-30)
    np.testing.assert_allclose(mean, [0.0, 0.0, 0.0], rtol=0, atol=1e-30)


def _tail_with_nan_to_num(density, nodes, weights, f_high):
    """The tail as integrate_spectrum wrote it before issue 13 (with np.nan_to_num)."""
    total = np.sum(density * weights, axis=-1)
    last, before = density[..., -1], density[..., -2]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        slope = np.log(last / before) / np.log(nodes[-1] / nodes[-2])
        at_edge = last * (f_high / nodes[-1]) ** slope
        tail = np.where((slope < -1) & (last > 0), at_edge * f_high / (-slope - 1), 0.0)
        return total + np.nan_to_num(tail)


def test_spectrum_tail_equals_the_nan_to_num_formula():
    # small weights at the last nodes: the infinite tail's row keeps a finite sum beside it
    nodes, weights = np.array([1.0, 2.0, 4.0]), np.array([1.0, 1.5e-30, 2e-30])
    rows = np.abs(np.random.default_rng(3).normal(size=(40, 3)))
    edges = [[1.0, 1.0, np.inf], [1.0, np.inf, np.inf], [1.0, np.nan, 1.0], [1.0, 0.0, 0.0],
             [1e-300, 1e300, 1e-300], [0.0, 1e-10, 5e-11], [1.0, 1e300, 1e300 / 2.0000001],
             [1.0, 2e300 * (1 + 1e-15), 1e300]]  # slope just below -1: an infinite tail
    density = np.concatenate((rows, np.array(edges)))
    with np.errstate(over="ignore"):  # the overflowing tails of the last rows
        found = frequency.integrate_spectrum(density, nodes, weights, 4.0)
    np.testing.assert_array_equal(found, _tail_with_nan_to_num(density, nodes, weights, 4.0))


def test_all_variances_at_once_equal_each_alone(truck, class_c_road):
    batch = build_batch([truck], [10.0, 25.0], "equivalent")
    solution = frequency.solve(batch, class_c_road)
    found = frequency.responses(batch, solution, 55.0)
    acceleration = solution.occupant_acceleration
    f = solution.frequency
    assert np.array_equal(found["aw_seat"],
                          np.sqrt(solution.variance(acceleration * paper_weighting(f))))
    assert np.array_equal(found["aw_seat_wk"],
                          np.sqrt(solution.variance(acceleration * wk_weighting(f))))
    assert np.array_equal(found["seat_rms"], np.sqrt(solution.variance(acceleration)))
    for name, link in batch.suspension.items():
        sigma = np.sqrt(solution.variance(solution.deflection[:, :, link]))
        assert np.array_equal(found[f"sws_{name}"], 1e3 * np.sqrt(sigma**2))
    ratios = {}
    for column, (link, axle) in enumerate(batch.tyres):
        force = batch.stiffness[:, link, None] * solution.deflection[:, :, link]
        ratios.setdefault(axle, []).append(np.sqrt(solution.variance(force))
                                           / batch.wheel_load[:, column])
    for axle, values in ratios.items():
        assert np.array_equal(found[f"dtl_{axle}"], np.max(values, axis=0))


def test_weightings_are_those_of_their_own_nodes():
    node_sets = [np.linspace(0.1 * k, 90.0, 50 + k) for k in range(1, 2 * frequency._CACHED)]
    for nodes in node_sets + node_sets[::-1]:  # more sets than are kept, and back again
        paper, wk = frequency.weightings(nodes)
        assert np.array_equal(paper, paper_weighting(nodes))
        assert np.array_equal(wk, wk_weighting(nodes))
        with pytest.raises(ValueError):  # shared: nobody may change them
            paper[0] = 1.0


def test_memory_is_read_again_once_its_reading_is_old(monkeypatch):
    readings, now = [], [100.0]
    monkeypatch.setattr(budget, "_read_available", lambda: readings.append(now[0]) or 2**30)
    monkeypatch.setattr(budget.time, "monotonic", lambda: now[0])
    monkeypatch.setattr(budget, "_last_reading", [-float("inf"), None])
    assert budget.available_memory() == 2**30
    now[0] += 0.5 * budget.READING_LIFETIME
    assert budget.available_memory() == 2**30
    assert readings == [100.0]  # reused while fresh
    now[0] += budget.READING_LIFETIME
    budget.available_memory()
    assert readings == [100.0, now[0]]


@pytest.mark.parametrize("realisations", [1, 3])
def test_mean_over_realisations_is_numpys(realisations):
    values = np.random.default_rng(realisations).normal(size=(4, 2, realisations))
    values[0, 0, 0] = np.nan
    found = Evaluation(np.array([10.0, 20.0]), {"aw_seat": values}).mean("aw_seat")
    np.testing.assert_array_equal(found, np.mean(values, axis=2))


def test_one_non_finite_response_is_still_named(truck):
    batch = build_batch([truck], [10.0, 20.0], "equivalent")
    values = {"aw_seat": np.array([1.0, 2.0]), "crest_factor": np.array([np.nan, np.nan]),
              "sws_front": np.array([3.0, 4.0])}
    _check_finite(values, batch, "statlin")  # an undefined crest factor is allowed
    values["sws_front"] = np.array([3.0, np.nan])
    with pytest.raises(SimulationError, match=r"non-finite sws_front \(nan\) for design 0 at 72"):
        _check_finite(values, batch, "statlin")
    values["sws_front"] = np.array([3.0, 4.0])
    values["crest_factor"] = np.array([np.nan, np.inf])
    with pytest.raises(SimulationError, match="non-finite crest_factor"):
        _check_finite(values, batch, "statlin")


def test_only_small_arrays_are_remembered(monkeypatch):
    monkeypatch.setattr(frequency, "_REMEMBERED", {})
    made = []

    def make(size):
        made.append(size)
        return (np.zeros(size), "kept beside")

    small = frequency.remembered(("test", 1), lambda: make(10))
    assert frequency.remembered(("test", 1), lambda: make(10)) is small and made == [10]
    assert not small[0].flags.writeable
    count = frequency._REMEMBERED_BYTES // 8 + 1  # one float over the limit
    large = frequency.remembered(("test", 2), lambda: make(count))
    frequency.remembered(("test", 2), lambda: make(count))
    assert made == [10, count, count] and large[0].flags.writeable  # made each time, private
