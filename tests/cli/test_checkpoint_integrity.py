"""A checkpoint is tamper-evident (issue 9): a digest over the whole journal, bound to the
run's fingerprint, and a bit-for-bit re-evaluation of recorded designs on resume."""

import json
import shutil

import numpy as np
import pytest
from conftest import SHORT, interrupt_when, ride

from ridecli.output import storage


def _edit(path, recompute_digest):
    """Set the last recorded objective to -100, as a hostile or careless edit would."""
    with np.load(path, allow_pickle=False) as data:
        arrays = {key: data[key] for key in data.files}
    arrays["objectives"] = arrays["objectives"].copy()
    arrays["objectives"][-1] = -100.0
    stamp = str(arrays.pop("fingerprint"))
    digest = arrays.pop("digest", None)
    if recompute_digest:  # knows the scheme: ridecli.output.storage.checkpoint_digest
        digest = np.array(storage.checkpoint_digest(arrays, stamp))
    extra = {} if digest is None else {"digest": digest}
    np.savez(path, fingerprint=np.array(stamp), **extra, **arrays)


@pytest.mark.slow
def test_an_edited_checkpoint_is_refused(tmp_path):
    run = tmp_path / "run"
    checkpoint = run / "checkpoints" / "pso.npz"
    arguments = ["optimise", "--algo", "pso", "--budget", "400", "--final-realisations", "2",
                 *SHORT, "--out", run]
    code, stderr = interrupt_when(arguments, checkpoint)
    assert code == 130, stderr
    for name, recompute in (("kept-digest", False), ("new-digest", True)):
        copy = tmp_path / name
        shutil.copytree(run, copy)
        _edit(copy / "checkpoints" / "pso.npz", recompute)
        result = ride("optimise", "--resume", copy, "--json")
        assert result.returncode == 1, (name, result.stdout[:300])
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1, result.stderr
        expected = ("checkpoint does not match its digest" if not recompute else
                    "checkpoint values do not match a re-evaluation")
        assert expected in lines[0] and str(copy / "checkpoints" / "pso.npz") in lines[0], lines
    resumed = ride("optimise", "--resume", run, "--json")  # the untouched checkpoint resumes
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads(resumed.stdout)["results"][0]["fun"] > 0


@pytest.mark.slow
def test_a_checkpoint_that_is_not_a_regular_file_is_refused_at_once(tmp_path):
    """A FIFO in place of a checkpoint blocked np.load forever; now it is refused like any
    user file that is not a regular file (in a process of its own: before the fix it hung)."""
    import os
    import subprocess
    import sys

    from conftest import ROOT

    run = tmp_path / "run"
    checkpoint = run / "checkpoints" / "pso.npz"
    arguments = ["optimise", "--algo", "pso", "--budget", "400", "--final-realisations", "2",
                 *SHORT, "--out", run]
    code, stderr = interrupt_when(arguments, checkpoint)
    assert code == 130, stderr
    checkpoint.unlink()
    os.mkfifo(checkpoint)
    result = subprocess.run([sys.executable, "-m", "ridecli", "optimise", "--resume", str(run)],
                            capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr.strip().splitlines() == [
        f"error: {checkpoint}: cannot read checkpoint (a named pipe, expected a regular file)"]


@pytest.mark.slow
def test_an_edit_of_an_earlier_batch_that_changes_the_run_is_refused(tmp_path):
    """An edit with a recomputed digest in the first batch: either the algorithm then asks for
    other designs than the journal recorded, or the batch is re-evaluated (the last or the
    best one); both refuse the checkpoint."""
    run = tmp_path / "run"
    checkpoint = run / "checkpoints" / "pso.npz"
    code, stderr = interrupt_when(["optimise", "--algo", "pso", "--budget", "400",
                                   "--final-realisations", "2", *SHORT, "--out", run], checkpoint)
    assert code == 130, stderr
    with np.load(checkpoint, allow_pickle=False) as data:
        arrays = {key: data[key] for key in data.files}
    stamp = str(arrays.pop("fingerprint"))
    arrays.pop("digest")
    arrays["objectives"] = arrays["objectives"].copy()
    arrays["objectives"][0] = -100.0  # the first design of the first batch: now the best
    np.savez(checkpoint, fingerprint=np.array(stamp),
             digest=np.array(storage.checkpoint_digest(arrays, stamp)), **arrays)
    result = ride("optimise", "--resume", run, "--json")
    assert result.returncode == 1, result.stdout[:300]
    assert ("checkpoint values do not match a re-evaluation" in result.stderr
            or "does not match this run" in result.stderr), result.stderr
