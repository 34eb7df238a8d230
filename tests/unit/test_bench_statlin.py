"""The statlin batch figure of ``python -m ridecli.bench``: the low-rank update and the
direct solve of every iteration give the same responses, and both are timed."""

import numpy as np

from ridecli import config
from ridecli.bench_common import designs
from ridecli.bench_solvers import statlin_batch_figures


def test_statlin_batch_figures_compare_equal_results():
    vehicle = config.to_vehicle(config.load("vehicle")[0])
    road = config.to_road(config.load("road")[0])
    batch_designs = designs(vehicle, 3, np.random.default_rng(0))
    seconds, direct_seconds, agreement = statlin_batch_figures(batch_designs, 60 / 3.6, road, 1)
    assert seconds > 0 and direct_seconds > 0
    # the two methods' f1..f5 within rounding of the pole sum (1e-13 measured)
    assert agreement < 1e-10
