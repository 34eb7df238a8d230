"""The committed results in results/ are still what the code computes.

Source: the files in results/ (each written by the command results/README.md names, by an
earlier version of the code). Hardening the tool (issue #9) must not move any number of a valid
run; these tests re-run the cheap parts of those commands through the command line and compare
every response they share with the committed files.

Tolerance: 1e-9 relative. The committed files were written on other hosts; the same code on
another CPU may round differently in the last bit (vector widths, fused multiply-add in the
compiled kernel and in BLAS), and over the 55,000 RK4 steps of a run such differences stay
below 1e-12 relative. A change of the model, a solver or a default moves these responses by
1e-6 or more, so 1e-9 separates the two with room to spare.
"""

import json

import pytest
from conftest import ROOT, ride

RESULTS = ROOT / "results"
RELATIVE = 1e-9  # see the module docstring


def _close(actual, expected):
    return actual == pytest.approx(expected, rel=RELATIVE, abs=0.0)


def _run_json(*arguments):
    result = ride(*arguments, "--json")
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def _committed(path):
    return json.loads((RESULTS / path).read_text())


def test_simulate_60_time_domain_is_unchanged():
    committed = _committed("simulate-60/simulate.json")
    document = _run_json("simulate", "--realisations", "16", "--seed", "7")
    (row,), (expected,) = document["rows"], committed["rows"]
    numbers = {key: value for key, value in expected.items() if isinstance(value, float)}
    assert len(numbers) > 20  # every response and its standard error
    for key, value in numbers.items():
        assert _close(row[key], value), key
    constraints = {c["constraint"]: c for c in document["constraints"]}
    for constraint in committed["constraints"]:
        name = constraint["constraint"]
        assert _close(constraints[name]["value"], constraint["value"]), name


@pytest.mark.parametrize(("model", "method"), [("statlin", "statlin"),
                                               ("equivalent-exact", "frequency")])
def test_compare_damping_deterministic_models_are_unchanged(model, method):
    committed = _committed("compare-damping/compare-damping.json")
    expected = [row for row in committed["rows"] if row["model"] == model]
    document = _run_json("simulate", "--method", method, "--speeds", "30:100:10")
    assert [row["speed_kmh"] for row in document["rows"]] == [r["speed_kmh"] for r in expected]
    for row, reference in zip(document["rows"], expected, strict=True):
        for key in ("aw_seat", "aw_seat_wk", "sws_front", "sws_rear", "dtl_front", "dtl_rear"):
            assert _close(row[key], reference[key]), (row["speed_kmh"], key)


def test_table3_designs_are_unchanged():
    """Table 3's objective and f1..f5 of the original and every best design, evaluated again
    by the optimisation problem of the committed run's resolved configs."""
    import numpy as np

    from ridecli import studies
    from ridecli.studies import optimisation

    table = _committed("optimise/table3.json")
    setup = studies.load_resolved(table["config"], "results/optimise/table3.json")
    problem = optimisation.build_problem(setup)
    names = [variable["name"] for variable in table["variables"]]
    designs = np.array([[row[name] for name in names] for row in table["rows"]])
    found = problem.details(designs)
    terms = [term["column"] for term in table["terms"]]
    assert terms == ["f1", "f2", "f3", "f4", "f5"]
    for d, row in enumerate(table["rows"]):
        assert _close(float(found["objective"][d]), row["objective"]), row["design"]
        for i, key in enumerate(terms):
            factor = 1e3 if table["units"][key] == "mm" else 1.0  # the problem's terms are SI
            assert _close(float(found["terms"][d, 0, i]) * factor, row[key]), (row["design"], key)
