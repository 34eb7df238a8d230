"""SIGTERM and a dying main process with --workers 2 (issue 9): SIGTERM is handled like
Ctrl-C (checkpoint, the resume command, exit 143), and no worker or resource-tracker process
outlives the run, however it ends. Real processes; children are found in /proc."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT, SHORT, ride


def _children(pid):
    """Pids of the live processes whose parent is ``pid`` (from /proc/<pid>/stat)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid and fields[0] != "Z":
            found.append(int(entry.name))
    return found


def _alive(pid):
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _start(out, budget, stderr):
    """``ride optimise --algo pso --workers 2`` into ``out``, once its first checkpoint and its
    two workers exist: (process, its children)."""
    return _start_until_checkpoint(
        ["optimise", "--algo", "pso", "--workers", "2", "--budget", str(budget),
         "--final-realisations", "2", *SHORT], out, "pso", stderr, 2)


def _start_until_checkpoint(arguments, out, algorithm, stderr, children):
    """``ride ARGUMENTS --out OUT``, once ``algorithm``'s first checkpoint and at least
    ``children`` child processes exist: (process, its children); killed if it never gets
    there. Its stderr goes to the file ``stderr`` (a pipe would stay open as long as an
    orphaned worker holds it)."""
    process = subprocess.Popen([sys.executable, "-m", "ridecli", *arguments, "--out", str(out)],
                               cwd=ROOT, stdout=subprocess.DEVNULL, stderr=stderr)
    try:
        # spawning the workers or lanes (numpy, scipy, numba imports) and one iteration:
        # seconds; 120 s bounds a loaded machine
        deadline = time.monotonic() + 120
        checkpoint = out / "checkpoints" / f"{algorithm}.npz"
        while not checkpoint.exists() and time.monotonic() < deadline:
            assert process.poll() is None, f"the run ended before {algorithm}'s first checkpoint"
            time.sleep(0.02)
        found = _children(process.pid)
        assert len(found) >= children, found  # the workers or lanes (and the resource tracker)
    except BaseException:
        process.kill()
        raise
    return process, found


def _survivors(pids, timeout=15):
    """The pids still alive after ``timeout`` s (killed workers end at once; 15 s allows a
    loaded machine), killed then so that a failing test leaves nothing behind."""
    deadline = time.monotonic() + timeout
    while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    survivors = [pid for pid in pids if _alive(pid)]
    for pid in survivors:
        os.kill(pid, signal.SIGKILL)
    return survivors


@pytest.mark.slow
def test_sigterm_checkpoints_exits_143_leaves_no_process_and_resumes(tmp_path):
    out = tmp_path / "run"
    with open(tmp_path / "stderr", "w") as log:
        process, children = _start(out, 400, log)
        try:
            process.send_signal(signal.SIGTERM)
            process.wait(timeout=60)  # the workers are killed, not waited for: 60 s is ample
        finally:
            if process.poll() is None:
                process.kill()
    stderr = (tmp_path / "stderr").read_text()
    assert _survivors(children) == []
    assert process.returncode == 143, stderr
    assert stderr.strip().splitlines()[-1] == (
        f"interrupted: the checkpoints in {out} keep every finished iteration; continue "
        f"with: ride optimise --resume {out}"), stderr
    assert "Traceback" not in stderr
    resumed = ride("optimise", "--resume", out, "--json")
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads(resumed.stdout)["results"][0]["nfev"] == 400


@pytest.mark.slow
def test_workers_end_when_the_main_process_is_killed(tmp_path):
    out = tmp_path / "run"
    with open(tmp_path / "stderr", "w") as log:
        process, children = _start(out, 4000, log)
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=60)
    assert _survivors(children) == []
