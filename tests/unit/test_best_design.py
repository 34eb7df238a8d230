"""best-<algo>.yaml describes the design it names (issue 9): its name says which algorithm and
run produced it, and each damped link's equivalent coefficient follows its optimised law."""

import json

import pytest
import yaml
from conftest import SHORT, ride

from ridecli import studies
from ridecli.studies import designs, optimisation


@pytest.fixture(scope="module")
def builder():
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    return optimisation.build_problem(setup).build


def test_the_original_design_maps_to_itself_exactly(builder):
    document = designs.best_design(builder, builder.original, "best of PSO")
    assert document.pop("name") == f"{builder.document['name']}, best of PSO"
    original = dict(builder.document)
    original.pop("name")
    assert document == original  # every field, damping included, bit for bit


def test_damping_scales_with_c1_as_eq_8_does(builder):
    values = list(builder.original)
    names = builder.names
    values[names.index("cf1")] *= 1.05  # inside Table 2's bounds (+-10 %)
    values[names.index("cr1")] *= 0.95
    document = designs.best_design(builder, values, "best of X")
    # eq. (8) is linear in c1 (the force is); 1e-12: the rounding of its quadrature sum
    assert document["suspension"]["front"]["damping"] == pytest.approx(12000 * 1.05, rel=1e-12)
    assert document["suspension"]["rear"]["damping"] == pytest.approx(15000 * 0.95, rel=1e-12)
    assert document["suspension"]["front"]["damper"]["c1"] == values[names.index("cf1")]
    assert document["seat"]["damping"] == 800  # no damper law: unchanged


def test_best_files_are_named_and_reported_and_simulate_their_own_dampers(tmp_path):
    out = tmp_path / "optimise"
    result = ride("optimise", "--algo", "pso,cs", "--budget", "30", "--final-realisations", "2",
                  "--seed", "1", *SHORT, "--out", out)
    assert result.returncode == 0, result.stderr
    message = " ".join(result.stderr.split())  # "wrote ..." is on stderr, the table on stdout
    assert "best-pso.yaml" in message and "best-cs.yaml" in message
    assert "<algo>" not in message
    best = yaml.safe_load((out / "best-pso.yaml").read_text())
    assert best["name"].endswith(", best of PSO, ride optimise seed 1")
    front = best["suspension"]["front"]
    assert front["damping"] != 12000  # the optimised law has another equivalent coefficient
    linear = ["simulate", "--method", "frequency", "--damping", "equivalent", "--json"]
    own = ride(*linear, "--vehicle", out / "best-pso.yaml")
    # the best file through the original vehicle with its springs and coefficients set
    overrides = [item for side in ("front", "rear") for key in ("stiffness", "damping")
                 for item in ("--set", f"suspension.{side}.{key}="
                              f"{best['suspension'][side][key]!r}")]
    expected = ride(*linear, *overrides)
    assert own.returncode == 0 and expected.returncode == 0, own.stderr + expected.stderr
    original = ride(*linear)
    aw = [json.loads(r.stdout)["rows"][0]["aw_seat"]
          for r in (own, expected, original)]
    assert aw[0] == aw[1] and aw[0] != aw[2]
