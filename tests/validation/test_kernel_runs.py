"""The kernel's sparse products as runs of four terms (ridecli/solvers/lanes.py) against the
dense sums they replace, bit for bit.

Source: each output's dense sum written out in the test, in Python floats: +0.0 plus every
source's coefficient times its value, in the order of the sources, zeros included (the
kernel's arithmetic before the runs, whose bits the committed results hold). Skipping a
zero coefficient or adding a zero padding term changes no sum of finite values, so the
results must be equal, not merely close. The runs' functions run here as Python (numba's
``py_func``: the same IEEE double arithmetic, without a compile in the default test run);
the compiled kernel's bits are test_kernel_lanes.py's and the committed results' tests'.
"""

import numpy as np

from ridecli.solvers import lanes
from ridecli.solvers.lanes import TERMS


def term_runs(coefficients, zero):
    return lanes.term_runs.py_func(coefficients, zero)


def _evaluate(out, offset, source, runs):
    lanes.products.py_func(out, offset, source, runs, out.shape[1])


def _dense(coefficients, source):
    """Each target's sum in the old order: +0.0, then every source in turn."""
    targets, sources, width = coefficients.shape
    out = np.empty((targets, width))
    for t in range(targets):
        for lane in range(width):
            total = 0.0
            for s in range(sources):
                total += float(coefficients[t, s, lane]) * float(source[s, lane])
            out[t, lane] = total
    return out


def _case(rng, targets=6, sources=13, width=11):
    """Coefficients with rows of 0, 1, 4, 5 and more terms, a source used by one lane only,
    negative zeros among the values and coefficients; the last source row is the zeros."""
    coefficients = rng.normal(size=(targets, sources, width))
    coefficients[:, rng.random(sources) < 0.4, :] = 0.0  # sources no lane uses
    coefficients[0] = 0.0  # a target without a term
    coefficients[1, 1:] = 0.0  # one term
    coefficients[2, 4:] = 0.0  # exactly one run
    coefficients[3, 5:] = 0.0  # a run and one more term
    coefficients[4, 2, 1:] = 0.0  # a source only the first lane uses
    coefficients[:, -1] = 0.0
    coefficients[5, 3, 2] = -0.0
    source = rng.normal(size=(sources, width)) * 10.0 ** rng.integers(-8, 8, (sources, width))
    source[2, 3] = -0.0
    source[-1] = 0.0
    return coefficients, source


def test_runs_give_the_dense_sums_bit_for_bit():
    rng = np.random.default_rng(13)
    for _ in range(5):
        coefficients, source = _case(rng)
        out = np.full((coefficients.shape[0] + 2, coefficients.shape[2]), np.nan)
        _evaluate(out, 2, source, term_runs(coefficients, source.shape[0] - 1))
        expected = _dense(coefficients, source)
        assert np.array_equal(out[2:], expected)
        assert not np.signbit(out[2:][out[2:] == 0.0]).any()  # +0.0, as the dense sum gives
        assert np.isnan(out[:2]).all()  # rows before the offset untouched


def test_runs_skip_unused_sources_and_cover_every_target():
    coefficients, source = _case(np.random.default_rng(2))
    target, fresh, sources, values = term_runs(coefficients, source.shape[0] - 1)
    used = (coefficients != 0.0).any(axis=2)
    for t in range(coefficients.shape[0]):
        mine = np.flatnonzero(target == t)
        assert mine.size == max(1, -(-used[t].sum() // TERMS))
        assert fresh[mine].tolist() == [True] + [False] * (mine.size - 1)
        terms = sources[mine].ravel()
        real = terms[values[mine].any(axis=2).ravel()]
        assert real.tolist() == np.flatnonzero(used[t]).tolist()  # in order, each once
        assert set(terms.tolist()) - set(real.tolist()) <= {source.shape[0] - 1}  # padding


def test_runs_accumulate_onto_an_output_that_is_not_fresh():
    """An output's later runs add to its sum: a target of 9 terms is three runs, and the
    sum so far of one run is the next one's start (nothing is reset between them)."""
    rng = np.random.default_rng(4)
    coefficients = rng.normal(size=(1, 10, 8))
    coefficients[0, -1] = 0.0
    source = rng.normal(size=(10, 8))
    source[-1] = 0.0
    runs = term_runs(coefficients, 9)
    assert runs[0].size == 3
    out = np.empty((1, 8))
    _evaluate(out, 0, source, runs)
    assert np.array_equal(out, _dense(coefficients, source))
