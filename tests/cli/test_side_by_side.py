"""`ride optimise --algo all` with its algorithms side by side, one process per core (issue 13):
Table 3 and the convergence equal those of `--executor serial` (every algorithm in this process,
in turn) to the bit, and SIGTERM stops every process and leaves a run that resumes to the same
result. Real processes for the signal; children are found in /proc."""

import json
import signal

import pytest
from conftest import SHORT, ride
from test_signals import _start_until_checkpoint, _survivors

# optimise.lanes=2: these budgets are too small for the automatic rule to spawn a lane
OPTIMISE = ["optimise", "--algo", "all", "--final-realisations", "2", "--set", "optimise.lanes=2",
            *SHORT]


def _comparable(document):
    """Table 3 without its wall times (the only values a schedule changes) and the history."""
    rows = [{k: v for k, v in row.items() if k != "wall_time"} for row in document["rows"]]
    return rows, document["convergence"]


@pytest.mark.slow
def test_side_by_side_equals_the_serial_run():
    side = ride(*OPTIMISE, "--budget", "100", "--json")
    serial = ride(*OPTIMISE, "--budget", "100", "--executor", "serial", "--json")
    assert side.returncode == 0 and serial.returncode == 0, side.stderr + serial.stderr
    assert _comparable(json.loads(side.stdout)) == _comparable(json.loads(serial.stdout))


@pytest.mark.slow
def test_sigterm_stops_every_lane_and_the_run_resumes(tmp_path):
    out = tmp_path / "run"
    # after CS's first checkpoint its lane has ~1100 evaluations left (~0.6 s unloaded):
    # the signal lands while both lanes run
    budget = ["--budget", "400"]
    with open(tmp_path / "stderr", "w") as log:
        # CS runs in the spawned lane (DIRECT, the longest, here): its first checkpoint means
        # both lanes run
        process, children = _start_until_checkpoint([*OPTIMISE, *budget], out, "cs", log, 1)
        try:
            process.send_signal(signal.SIGTERM)
            process.wait(timeout=60)  # the lane is killed, not waited for: 60 s is ample
        finally:
            if process.poll() is None:
                process.kill()
    stderr = (tmp_path / "stderr").read_text()
    assert _survivors(children) == []
    assert process.returncode == 143, stderr
    assert "Traceback" not in stderr
    resumed = ride("optimise", "--resume", out, "--json")
    assert resumed.returncode == 0, resumed.stderr
    uninterrupted = ride(*OPTIMISE, *budget, "--json")
    assert _comparable(json.loads(resumed.stdout)) == _comparable(json.loads(uninterrupted.stdout))
