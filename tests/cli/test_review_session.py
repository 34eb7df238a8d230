"""Reproducers of the review of this session's work (``git diff eb5442a``): each asserts the
correct behaviour, so each fails until its defect is fixed."""

import numpy as np
import pytest
import yaml
from conftest import CONFIGS, ROOT, ride

QUARTER = ["--vehicle", CONFIGS / "quarter-car.yaml"]


def test_no_wheel_files_are_committed_in_the_repository_root():
    # commit 7935bf5 ("frf: the designs' topology check is Vehicle.topology") added twelve
    # third-party wheels (dask, pyyaml, lazy_importer, ...: 3.2 MB) next to README.md
    assert sorted(path.name for path in ROOT.glob("*.whl")) == []


def test_sweep_takes_a_design_whose_damper_is_linear(tmp_path):
    # a design of the same bodies and links (Vehicle.topology passes) with the suspension's
    # law replaced by its linear coefficient: ride frf overlays it, ride sweep stops with
    # "error: all designs of a batch must share bodies and links" (build_batch's ModelError:
    # the batch needs the same nonlinear links, which compared_vehicle does not check), a
    # message that is untrue and names no file
    document = yaml.safe_load((CONFIGS / "quarter-car.yaml").read_text())
    del document["suspension"]["front"]["damper"]
    design = tmp_path / "linear.yaml"
    design.write_text(yaml.safe_dump(document))
    assert ride("frf", *QUARTER, "--design", design, "--damping", "nonlinear").returncode == 0
    swept = ride("sweep", *QUARTER, "--method", "statlin", "--speeds", "40,80",
                 "--design", design)
    # refused in one line naming the file and the link (the lead's choice: the sweep drives
    # one model in one batch, so its designs share the damper laws' links)
    assert swept.returncode == 1 and "Traceback" not in swept.stderr, swept.stderr
    assert swept.stderr.strip().splitlines() == [
        f"error: {design}: [suspension -> front -> damper] expected a damper law, as the "
        "original has, for a sweep with nonlinear damping (its designs drive one model in "
        "one batch); compare it with --damping equivalent, or ride frf"]
    # with equivalent damping both are linear models: it runs
    assert ride("sweep", *QUARTER, "--method", "statlin", "--speeds", "40,80", "--damping",
                "equivalent", "--design", design).returncode == 0


def test_an_explicit_serial_executor_is_not_refused_for_the_environments_scheduler():
    # RIDE_SCHEDULER is a default (README: "With --scheduler ADDRESS or RIDE_SCHEDULER");
    # with it exported, README's "--executor serial" (continue here after the scheduler went
    # away) is refused, the message naming a --scheduler that was never given
    result = ride("sweep", *QUARTER, "--method", "statlin", "--speeds", "40,80",
                  "--executor", "serial", env={"RIDE_SCHEDULER": "tcp://127.0.0.1:1"})
    assert result.returncode == 0, result.stderr


@pytest.mark.slow
def test_resume_on_a_scheduler_of_a_run_started_with_workers(tmp_path, monkeypatch):
    # README: "--executor and --scheduler are the only options a --resume may change ...
    # continue on another cluster". A run started with --workers 2 keeps optimise.workers = 2,
    # which --resume cannot change (--workers is refused with --resume), and
    # execution.executor refuses workers > 1 with a scheduler: the run cannot move to a
    # cluster. Expected: the scheduler is tried (here nobody listens: its one line).
    from ridecli.algorithms import dask_executor
    from ridecli.output import storage
    from ridecli.studies import optimisation
    from ridecli.studies.loading import load_setup

    monkeypatch.setattr(dask_executor, "CONNECT_SECONDS", 1)  # nobody listens: no need to wait
    setup = load_setup(CONFIGS / "quarter-car.yaml", None, None, ("optimise.workers=2",),
                       optimise=CONFIGS / "optimise-quarter-car.yaml",
                       sections=("vehicle", "road", "run", "optimise"))
    run = tmp_path / "run"
    (run / optimisation.CHECKPOINTS).mkdir(parents=True)
    storage.atomic_write(run / optimisation.MANIFEST,
                         storage.json_text(optimisation.manifest(setup, ["pso"])))
    resumed = ride("optimise", "--resume", run, "--scheduler", "tcp://127.0.0.1:1")
    assert resumed.returncode == 1
    assert "workers" not in resumed.stderr and "dask scheduler" in resumed.stderr, \
        resumed.stderr


def test_sweep_honours_the_run_configs_equivalent_at(tmp_path):
    # run.equivalent_at (eq. 8 coefficients at a stroke) is honoured by simulate, frf, modes
    # and compare-damping; sweep (and optimise, pareto, sensitivity) use the links' damping
    # instead, silently: sweep's aw_seat is the one without equivalent_at (1.030 m/s^2 on
    # the quarter car at 60 km/h against simulate's 1.203)
    import json

    run = tmp_path / "run.yaml"
    run.write_text("method: frequency\ndamping: equivalent\n"
                   "equivalent_at: {amplitude: 0.02, frequency: 3}\n")
    simulated = ride("simulate", *QUARTER, "--config", run, "--speeds", "60", "--json")
    swept = ride("sweep", *QUARTER, "--config", run, "--speeds", "60,80", "--json")
    assert simulated.returncode == 0 and swept.returncode == 0, swept.stderr
    # the same linear model and quadrature at 60 km/h: equal to rounding (1e-12 relative)
    assert np.isclose(json.loads(swept.stdout)["rows"][0]["aw_seat"],
                      json.loads(simulated.stdout)["rows"][0]["aw_seat"], rtol=1e-12)
