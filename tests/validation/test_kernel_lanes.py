"""The time kernel's lanes (ridecli/solvers/kernel.py): a system's results do not depend on the
systems that share its group, bit for bit.

Source: the same system integrated alone, which takes the kernel's scalar path (one lane,
known to the compiler); in a batch it is one lane of a vector group, padded or not, beside
designs of other values or another damper law. No operation mixes lanes and every lane does
exactly the operations of the scalar path, so the results must be equal, not merely close.
"""

from dataclasses import replace

import numpy as np

from ridecli.dampers import TableDamper
from ridecli.responses import road_profiles
from ridecli.solvers import kernel
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch

KEYS = ("acceleration", "monitor_mean", "monitor_rms", "lift_off")
SETTINGS = time_solver.TimeSettings(2.0, 1.0, 1e-3)


def _designs(vehicle, count):
    """``count`` designs: each suspension link's stiffness and damper c1, c3 scaled within
    +-10 %."""
    rng = np.random.default_rng(5)
    designs = []
    for _ in range(count):
        links = []
        for link in vehicle.links:
            if link.role == "suspension":
                scale = rng.uniform(0.9, 1.1, 3)
                law = replace(link.damper, c1=link.damper.c1 * scale[1],
                              c3=link.damper.c3 * scale[2])
                link = replace(link, stiffness=link.stiffness * scale[0], damper=law)
            links.append(link)
        designs.append(replace(vehicle, links=tuple(links)))
    return designs


def _run(designs, road, histories=False):
    batch = build_batch(designs, [60 / 3.6], "nonlinear")
    profiles = road_profiles(road, time_solver.required_length(batch, SETTINGS), 0.01, 3, 1)
    return time_solver.simulate(batch, profiles, 0.01, np.zeros(batch.size, int), SETTINGS,
                                histories=histories)


def _assert_alone_equal(designs, road, keys=KEYS, histories=False):
    together = _run(designs, road, histories)
    for index, design in enumerate(designs):
        alone = _run([design], road, histories)
        for key in keys:
            assert np.array_equal(together[key][index], alone[key][0]), (index, key)


def _lanes_count():
    """Enough designs for two vector groups on this host's threads: one of exactly
    VECTOR_LANES systems and one padded beyond it."""
    threads = kernel.numba.get_num_threads()
    return max(3 * threads + 1, 2 * kernel.VECTOR_LANES + 1)


def test_a_system_in_a_vector_group_equals_it_alone(truck, class_c_road):
    designs = _designs(truck, _lanes_count())
    assert kernel.group_count(len(designs)) < len(designs)  # vector groups, not single lanes
    _assert_alone_equal(designs, class_c_road)


def test_histories_of_a_vector_group_equal_each_system_alone(truck, class_c_road):
    designs = _designs(truck, _lanes_count())
    _assert_alone_equal(designs, class_c_road, KEYS + ("history",), histories=True)


def test_a_few_systems_each_alone_cover_the_batch(truck, class_c_road):
    """Up to 3 systems per thread run one per group (the scalar path): each exactly once,
    up to the largest such batch (a wrong group size left systems out or failed there)."""
    most = 3 * kernel.numba.get_num_threads()
    for count in sorted({2, 3, most - 1, most}):
        assert kernel.group_count(count) == count
        designs = _designs(truck, count)
        _assert_alone_equal(designs, class_c_road)


def test_a_tabulated_damper_beside_power_laws_changes_no_lane(truck, class_c_road):
    designs = _designs(truck, _lanes_count())
    front = next(i for i, link in enumerate(truck.links) if link.role == "suspension")
    law = designs[3].links[front].damper
    velocities = np.linspace(-1.0, 1.0, 21)
    table = TableDamper(tuple(velocities), tuple(law.force(velocities)))
    links = list(designs[3].links)
    links[front] = replace(links[front], damper=table)
    designs[3] = replace(designs[3], links=tuple(links))
    _assert_alone_equal(designs, class_c_road)
