"""The optimiser section of the benchmark (``python -m ridecli.bench --only optimisers``).

Source of the known answer: CEC 2006 g06's optimum -6961.81387558 (Liang et al. 2006), which
pymoo's problem must state and CMA-ES reaches within 0.1 % in every seed (it does by 530-1200
evaluations in ten seeds, see README's optimiser table), so the table's shares are 1.
"""

import json

import pytest

from ridecli.bench_optimisers import benchmark


@pytest.mark.slow
def test_the_table_of_a_problem_with_a_known_optimum():
    result = benchmark(problems=("g06",), algorithms=("cmaes", "direct"), seeds=2)
    cmaes, direct = result.rows
    assert cmaes["best_known"] == pytest.approx(-6961.81387558, rel=1e-9)  # 12 digits given
    assert cmaes["algorithm"] == "CMA-ES" and cmaes["seeds"] == 2 and cmaes["budget"] == 5000
    assert cmaes["feasible_share"] == cmaes["within_share"] == 1.0
    assert 0 < cmaes["median_evaluations"] <= 5000
    assert cmaes["median_best"] == pytest.approx(-6961.81387558, rel=1e-3)  # the 0.1 % asked
    # DIRECT is deterministic and its static penalty leaves it 1.3 % short (-6873): not within
    assert direct["within_share"] == 0.0 and direct["median_evaluations"] != direct[
        "median_evaluations"]  # NaN: no seed got there
    document = json.loads(json.dumps(result.to_dict(), allow_nan=False))  # strict JSON
    assert document["rows"][1]["median_evaluations"] is None
    assert "CMA-ES" in result.table() and document["schema_version"] == 1
