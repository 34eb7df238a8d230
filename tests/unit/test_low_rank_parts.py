"""Parts of the fast statistical linearisation against their plain equivalents: the small
stacked solves against numpy's LU, and the power-law linearisation over a batch against each
law's own (scalar) evaluation."""

import numpy as np
import pytest

from ridecli.dampers import PowerLawDamper, power_law_linearisation
from ridecli.solvers.small_solves import solve_components


@pytest.mark.parametrize("size", [1, 2, 3])
def test_small_solves_equal_lu(size):
    rng = np.random.default_rng(size)
    matrix = rng.normal(size=(6, 5, size, size)) + 1j * rng.normal(size=(6, 5, size, size))
    rhs = rng.normal(size=(6, 5, size)) + 1j * rng.normal(size=(6, 5, size))
    expected = np.linalg.solve(matrix, rhs[..., None])[..., 0]
    found = solve_components(np.moveaxis(matrix, (2, 3), (0, 1)), np.moveaxis(rhs, 2, 0))
    # random complex systems (condition up to ~1e3 among these 30): rounding only
    np.testing.assert_allclose(np.moveaxis(found, 0, 2), expected, rtol=1e-10, atol=1e-12)


def test_batch_linearisation_is_each_laws_own():
    laws = [PowerLawDamper(3000.0, 1.5, 0.6), PowerLawDamper(5000.0, 1.2, 1.3, v_bleed=0.0),
            PowerLawDamper(800.0, 2.0, 0.4, v_bleed=0.01)]
    sigma = np.array([[0.0, 1e-200, 1e-3, 0.05, 0.4, 3.0]] * 3).T  # (6, 3): still to fast
    parameters = [np.array([getattr(law, name) for law in laws])[None, :]
                  for name in ("c1", "c2", "c3", "v_bleed")]
    slope, mean = power_law_linearisation(*parameters, sigma)
    for row in range(sigma.shape[0]):
        for column, law in enumerate(laws):
            expected = law.gaussian_linearisation(sigma[row, column])
            # the same arithmetic elementwise; numpy's vectorised power and exp loops (SIMD)
            # may round 1 ulp apart from its scalar ones (seen: 2e-16)
            assert slope[row, column] == pytest.approx(expected[0], rel=1e-15, abs=0)
            assert mean[row, column] == pytest.approx(expected[1], rel=1e-15, abs=0)
    assert np.all(np.isfinite(slope)) and np.all(np.isfinite(mean))


def test_a_singular_eigenvector_matrix_gets_an_infinite_condition():
    from ridecli.solvers.low_rank import inverse_or_nan, well_conditioned

    regular = np.array([[2.0, 1.0], [1.0, 1.0]], dtype=complex)
    singular = np.array([[1.0, 1.0], [1.0, 1.0]], dtype=complex)  # a defective mode pair
    found = inverse_or_nan(np.stack([regular, singular, regular]))
    np.testing.assert_allclose(found[0], np.linalg.inv(regular), rtol=1e-15)
    np.testing.assert_array_equal(found[0], found[2])
    assert np.all(np.isnan(found[1]))
    condition = np.linalg.norm(found, axis=(1, 2))  # NaN -> refused by well_conditioned
    assert list(well_conditioned(np.where(np.isfinite(condition), condition, np.inf))) == [
        True, False, True]
