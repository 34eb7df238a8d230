"""`ride optimise` from the shell (issue 4): the issue's examples at small budgets, the output
files, resumption after Ctrl-C equal to an uninterrupted run, and clear errors."""

import csv
import json

import pytest
from conftest import CONFIGS, SHORT, comparable_table3, interrupt_when, ride

import ridecli

SMALL = ["--budget", "120", "--final-realisations", "2", *SHORT]


@pytest.mark.parametrize("arguments", [
    ["--algo", "pso"],
    ["--algo", "ga", "--config", str(CONFIGS / "optimise.yaml"), "--speeds", "40,60,80",
     "--objective", "raw"],
    ["--algo", "cs", "--method", "time", "--realisations", "2", "--budget", "60"],
    ["--algo", "de"],
])
def test_issue_examples_run(arguments):
    result = ride("optimise", *SMALL, *arguments, "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert [row["design"] for row in document["rows"]][0] == "Original"
    for outcome in document["results"]:
        name = outcome["algorithm"]
        assert outcome["nfev"] <= int(arguments[arguments.index("--budget") + 1]) \
            if "--budget" in arguments else outcome["nfev"] <= 120, name


@pytest.mark.slow
def test_all_writes_every_output_and_best_designs_simulate(tmp_path):
    out = tmp_path / "optimise"
    result = ride("optimise", "--algo", "all", "--seed", "1", "--out", str(out), *SMALL)
    assert result.returncode == 0, result.stderr
    with open(out / "table3.csv") as handle:
        table = list(csv.DictReader(handle))
    assert [row["design"] for row in table] == ["Original", "CS", "DIRECT", "GA", "PSO"]
    assert list(table[0])[:10] == ["design", "kfs [N/m]", "krs [N/m]", "cf1 [N/(mm/s)^c3]",
                                   "cf2 [-]", "cf3 [-]", "cr1 [N/(mm/s)^c3]", "cr2 [-]",
                                   "cr3 [-]", "objective [-]"]
    assert float(table[0]["objective [-]"]) == pytest.approx(5.0)
    document = json.loads((out / "table3.json").read_text())
    assert document["seed"] == 1 and set(document["config"]) == {"vehicle", "road", "run",
                                                                   "optimise"}
    with open(out / "convergence.csv") as handle:
        convergence = list(csv.DictReader(handle))
    assert {row["algorithm"] for row in convergence} == {"CS", "DIRECT", "GA", "PSO"}
    assert list(convergence[0]) == ["algorithm", "iteration", "nfev", "best objective",
                                    "best feasible objective"]
    assert (out / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with open(out / "constraints.csv") as handle:
        constraints = list(csv.DictReader(handle))
    assert {row["design"] for row in constraints} == {"Original", "CS", "DIRECT", "GA", "PSO"}
    assert {row["evaluation"] for row in constraints} == {"statlin", "time"}
    assert not (out / "checkpoints").exists()  # a finished run leaves no checkpoint behind
    pso = next(row for row in table if row["design"] == "PSO")
    simulated = ride("simulate", "--vehicle", str(out / "best-pso.yaml"), "--method", "statlin",
                     "--json")
    assert simulated.returncode == 0, simulated.stderr
    row = json.loads(simulated.stdout)["rows"][0]
    # the same design through `simulate`: its own quadrature panels, within 3e-4 (see
    # tests/validation/test_problem.py)
    assert row["aw_seat"] == pytest.approx(float(pso["f1 aw_seat [m/s^2]"]), rel=3e-4)


def test_same_seed_same_result():
    first = json.loads(ride("optimise", "--algo", "ga", *SMALL, "--json").stdout)
    second = json.loads(ride("optimise", "--algo", "ga", *SMALL, "--json").stdout)
    assert comparable_table3(first) == comparable_table3(second)


@pytest.mark.slow
@pytest.mark.parametrize("when", ["ga.npz", "direct.npz"])
def test_interrupt_and_resume_equals_an_uninterrupted_run(tmp_path, when):
    """Ctrl-C while the GA runs (in a spawned lane: 300 evaluations would stay in this process
    without optimise.lanes=2), or later during DIRECT; --resume must give the same table."""
    out = tmp_path / "run"
    arguments = ["optimise", "--algo", "ga,direct", "--budget", "300", "--final-realisations",
                 "2", "--set", "optimise.lanes=2", *SHORT]
    code, stderr = interrupt_when([*arguments, "--out", out], out / "checkpoints" / when)
    assert code == 130, stderr
    assert f"ride optimise --resume {out}" in stderr and "Traceback" not in stderr
    resumed = ride("optimise", "--resume", str(out), "--json")
    assert resumed.returncode == 0, resumed.stderr
    reference = ride(*arguments, "--json")
    assert (comparable_table3(json.loads(resumed.stdout))
            == comparable_table3(json.loads(reference.stdout)))
    assert (out / "table3.csv").exists() and not (out / "checkpoints").exists()


def test_damaged_or_foreign_checkpoints_are_refused(tmp_path):
    out = tmp_path / "run"
    (out / "checkpoints").mkdir(parents=True)
    (out / "checkpoints" / "pso.npz").write_bytes(b"not a checkpoint")
    result = ride("optimise", "--algo", "pso", "--out", str(out), *SMALL)
    assert result.returncode == 1 and "holds checkpoints of an unfinished run" in result.stderr
    result = ride("optimise", "--resume", str(out))
    assert result.returncode == 1 and "nothing to resume" in result.stderr
    (out / "run.json").write_text(json.dumps({"command": "optimise",
                                              "ride_version": ridecli.__version__,
                                              "config": json.loads(
        ride("optimise", "--algo", "pso", *SMALL, "--json").stdout)["config"],
        "algorithms": ["pso"]}))
    result = ride("optimise", "--resume", str(out))
    assert result.returncode == 1 and "damaged checkpoint" in result.stderr
    assert "Traceback" not in result.stderr


BAD = [
    (["--set", "optimise.variables.kfs.lower=500000"], "[variables -> kfs]"),
    (["--set", "optimise.variables.kfs.path=suspension.middle.stiffness"],
     "[variables -> kfs -> path] suspension.middle.stiffness is not a number"),
    (["--set", "optimise.variables.kfs.path=suspension.front.stiffnes"],
     "--set optimise.variables.kfs.path=suspension.front.stiffnes: [variables -> kfs] give "
     "the unit"),
    (["--set", "optimise.workers=0"], "[workers]"),
    (["--set", "optimise.objective.mode=best"], "[objective -> mode]"),
    (["--set", "optimise.algorithms.cs.discovery=1.5"], "[algorithms -> cs -> discovery]"),
    (["--set", "optimise.variables.cf2.lower=0.9"], "[suspension -> front -> damper -> c2]"),
    (["--speeds", "0"], "[objective -> speeds]"),
]


@pytest.mark.parametrize(("arguments", "expected"), BAD)
def test_bad_configs_exit_1_with_the_field_path(arguments, expected):
    result = ride("optimise", "--algo", "pso", *arguments, *SMALL)
    assert result.returncode == 1, result.stderr
    assert expected in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("arguments", [["--algo", "newton"], ["--budget", "many"],
                                       ["--resume", "x", "--budget", "10"],
                                       ["--resume", "x", "--seed", "0"]])
def test_bad_usage_exits_2(arguments):
    result = ride("optimise", *arguments)
    assert result.returncode == 2 and "Traceback" not in result.stderr


@pytest.mark.slow
def test_active_bounds_name_the_bounds_the_best_designs_press_against(tmp_path):
    """active-bounds.csv (issue 11): a variable is 'lower'/'upper' exactly when the best
    design's value in table3.json sits on that bound of the config (checked here from the two
    files, not by the code that wrote them), and each design has a row per variable and term."""
    out = tmp_path / "run"
    # 600 evaluations: PSO is at Table 2's corner by ~400 (README), so bounds are active
    assert ride("optimise", "--algo", "pso,ga", "--budget", "600", "--final-realisations", "2",
                *SHORT, "--out", out).returncode == 0
    document = json.loads((out / "table3.json").read_text())
    with open(out / "active-bounds.csv") as handle:
        records = list(csv.DictReader(handle))
    bounds = {v["name"]: (v["lower"], v["upper"]) for v in document["variables"]}
    for row in document["rows"][1:]:
        mine = [r for r in records if r["design"] == row["design"]]
        assert len(mine) == len(bounds) * (len(document["terms"]) + 1)  # the terms, eq. (22)
        for name, (lower, upper) in bounds.items():
            span = upper - lower
            # 1e-6 of the range: the tolerance the code states (active_bounds.AT_BOUND)
            expected = ("lower" if row[name] - lower <= 1e-6 * span else
                        "upper" if upper - row[name] <= 1e-6 * span else "no")
            assert {r["active"] for r in mine if r["variable"] == name} == {expected}, name
    assert any(r["active"] != "no" for r in records)  # the check above met an active bound
