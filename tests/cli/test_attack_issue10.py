"""Regressions found by attacking issue 10 (start-up, terminals, the Python API).

Each test states the behaviour issue 10, the README or docs/api.md / docs/json.md promise; each
failed on the code as first merged (8c01709) and passes since its fix.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import ride

import ridecli

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"


def _ride(*args, columns="80", cwd=None):
    """``python -m ridecli ARGS`` from this work tree with ``COLUMNS=columns``."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), COLUMNS=columns)
    return subprocess.run([sys.executable, "-m", "ridecli", *args], capture_output=True,
                          text=True, env=env, cwd=cwd)


@pytest.mark.slow
def test_columns_zero_still_prints_the_table():
    done = _ride("simulate", "--method", "frequency", "--speeds", "60", columns="0")
    assert done.returncode == 0
    assert "aw_seat" in done.stdout


@pytest.mark.slow
def test_frequency_simulate_loads_neither_numba_nor_matplotlib():
    code = ("import sys\n"
            "sys.argv = ['ride', 'simulate', '--method', 'frequency', '--speeds', '60']\n"
            "from ridecli.cli.app import app\n"
            "try:\n    app()\nexcept SystemExit:\n    pass\n"
            "print(sorted({'numba', 'matplotlib'} & set(sys.modules)), file=sys.stderr)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)), check=True)
    assert done.stderr.strip().splitlines()[-1] == "[]"


def test_to_dict_is_strict_json():
    result = ridecli.simulate(method="frequency", speeds=[40, 80])
    json.dumps(result.to_dict(), allow_nan=False)


def test_numpy_integer_speed_and_seed():
    result = ridecli.simulate(method="frequency", speeds=np.int64(60), seed=np.int64(3))
    assert [row["speed_kmh"] for row in result.rows] == [60.0]


@pytest.mark.parametrize("speeds", [[None], ["40", "fast"], np.array([[40, 80]])])
def test_bad_speeds_list_is_a_config_error(speeds):
    with pytest.raises(ridecli.ConfigError, match="speeds"):
        ridecli.simulate(method="frequency", speeds=speeds)


def test_problem_evaluate_names_the_expected_shape():
    problem = ridecli.suspension_problem()
    with pytest.raises(ridecli.ConfigError, match=str(problem.n_var)):
        problem.evaluate(np.ones((2, 3)))


def test_problem_evaluate_empty_batch():
    problem = ridecli.suspension_problem()
    objective, constraints = problem.evaluate(np.zeros((0, problem.n_var)))
    assert objective.shape == (0, 1)
    assert constraints.shape == (0, problem.n_constr)


def test_sweep_design_as_a_mapping():
    document = yaml.safe_load((CONFIGS / "vehicle.yaml").read_text())
    try:
        swept = ridecli.sweep(method="statlin", speeds=60, design=document)
    except ridecli.ConfigError:  # refusing it with the project's one-line error is fine too
        return
    assert swept.designs == ["Original", "Optimized"]


def test_reproduce_refuses_a_mismatched_optimise_config_before_any_stage(tmp_path):
    done = ride("reproduce", "--quick", "--vehicle", CONFIGS / "quarter-car.yaml",
                "--out", tmp_path / "paper")  # in this process: the CLI's check, no interpreter's
    assert done.returncode == 1
    assert "suspension.rear" in done.stderr
    assert "[1/5]" not in done.stderr
