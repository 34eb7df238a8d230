"""`ride optimise --algo de,cmaes` (issue 11): the two algorithms beyond the paper through the
command line, their outputs, and Ctrl-C then --resume equal to an uninterrupted run."""

import json

import pytest
from conftest import SHORT, comparable_table3, interrupt_when, ride

ARGUMENTS = ["optimise", "--algo", "de,cmaes", "--budget", "300", "--final-realisations", "2",
             *SHORT]


@pytest.mark.slow
def test_writes_their_best_designs(tmp_path):
    out = tmp_path / "run"
    result = ride(*ARGUMENTS, "--out", str(out), "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert [row["design"] for row in document["rows"]] == ["Original", "DE", "CMA-ES"]
    nfev = {outcome["algorithm"]: outcome["nfev"] for outcome in document["results"]}
    assert nfev == {"de": 288, "cmaes": 300}  # DE: whole generations of 16, 17 + 1 = 18
    for name in ("de", "cmaes"):
        simulated = ride("simulate", "--vehicle", str(out / f"best-{name}.yaml"), "--method",
                         "statlin")
        assert simulated.returncode == 0, simulated.stderr


@pytest.mark.slow
def test_interrupt_and_resume_equals_an_uninterrupted_run(tmp_path):
    """Ctrl-C once CMA-ES has checkpointed (DE finished before it); resuming from DE's journal
    is tested in tests/unit/test_constrained_optimisers.py."""
    out = tmp_path / "run"
    code, stderr = interrupt_when([*ARGUMENTS, "--out", out], out / "checkpoints" / "cmaes.npz")
    assert code == 130, stderr
    resumed = ride("optimise", "--resume", str(out), "--json")
    assert resumed.returncode == 0, resumed.stderr
    reference = ride(*ARGUMENTS, "--json")
    assert (comparable_table3(json.loads(resumed.stdout))
            == comparable_table3(json.loads(reference.stdout)))
