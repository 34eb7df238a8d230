"""--out directories (issue 9): a command's files are one unit (a second run replaces the
first run's set, a failed or killed write leaves the previous set), --out is checked before
the work, and two runs cannot write the same directory at once."""

import errno
import os
import subprocess
import sys
import time

import pytest
from conftest import ROOT, SHORT, ride

SMALL = ["--budget", "30", "--final-realisations", "2", *SHORT]


def _files(directory):
    """Visible files of a directory and their bytes."""
    return {path.name: path.read_bytes() for path in directory.iterdir()
            if path.is_file() and not path.name.startswith(".")}


def test_a_second_run_replaces_the_first_runs_files(tmp_path):
    out = tmp_path / "optimise"
    first = ride("optimise", "--algo", "cs,pso", *SMALL, "--out", out)
    assert first.returncode == 0, first.stderr
    assert (out / "best-cs.yaml").exists()
    second = ride("optimise", "--algo", "pso", *SMALL, "--out", out)
    assert second.returncode == 0, second.stderr
    assert sorted(_files(out)) == ["active-bounds.csv", "best-pso.yaml", "constraints.csv",
                                   "convergence.csv", "convergence.png", "table3.csv",
                                   "table3.json"]


def test_a_full_disk_leaves_the_previous_set_unchanged(tmp_path, monkeypatch):
    out = tmp_path / "simulate"
    assert ride("simulate", *SHORT, "--seed", "1", "--out", out).returncode == 0
    before = _files(out)
    real, calls = os.fsync, []

    def full(descriptor):  # the disk fills up while the second file is written
        calls.append(descriptor)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(descriptor)

    monkeypatch.setattr(os, "fsync", full)
    result = ride("simulate", *SHORT, "--seed", "2", "--out", out)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "No space left on device" in lines[0], result.stderr
    assert _files(out) == before  # both files of the first run, none of the second
    assert [path.name for path in out.iterdir() if path.name.startswith(".ride-staging")] == []


@pytest.mark.parametrize("crash_after", [0, 1, 2, 3])
def test_a_run_killed_while_moving_its_files_is_completed_by_the_next(tmp_path, monkeypatch,
                                                                      crash_after):
    """A SIGKILL at any point of the commit (simulated: the process stops after
    ``crash_after`` of its renames: the commit record, the two files, the manifest): the next
    run on the directory finds a complete set, the previous one or the new one."""
    from ridecli.output import directories  # new in issue 9

    out = tmp_path / "simulate"
    assert ride("simulate", *SHORT, "--seed", "1", "--out", out).returncode == 0
    first = _files(out)
    real, moves = os.replace, []

    class Killed(BaseException):
        pass

    def replace(source, target):
        if len(moves) == crash_after:
            raise Killed()
        moves.append(target)
        return real(source, target)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(Killed):
        directories.commit(out, "simulate", {"simulate.csv": "new csv\n",
                                             "simulate.json": "{\"new\": 1}\n"})
    monkeypatch.setattr(os, "replace", real)
    directories.release(out)  # the killed process's lock went with it
    directories._HELD.clear()
    with directories.claimed(out):  # what the next ride run on the directory does first
        pass
    after = _files(out)
    assert after in (first, {"simulate.csv": b"new csv\n", "simulate.json": b"{\"new\": 1}\n"})
    assert sorted(path.name for path in out.iterdir()) == [".ride-files.json", ".ride-lock",
                                                          "simulate.csv", "simulate.json"]


def test_temporaries_of_a_killed_run_are_removed_by_the_next(tmp_path):
    out = tmp_path / "simulate"
    out.mkdir()
    (out / ".simulate.csv.k2j4xa.tmp").write_text("half a file")  # what SIGKILL left
    (out / "checkpoints").mkdir()
    (out / "checkpoints" / ".pso.npz.a8f3sd.tmp").write_bytes(b"half")
    assert ride("simulate", *SHORT, "--out", out).returncode == 0
    assert not (out / ".simulate.csv.k2j4xa.tmp").exists()
    assert not (out / "checkpoints" / ".pso.npz.a8f3sd.tmp").exists()


@pytest.mark.parametrize("where", ["file", "under-a-file", "proc"])
def test_an_unwritable_out_is_refused_before_the_work(tmp_path, where, monkeypatch):
    from ridecli.studies import optimisation

    (tmp_path / "file").write_text("not a directory")
    out = {"file": tmp_path / "file", "under-a-file": tmp_path / "file" / "results",
           "proc": "/proc/ride-results"}[where]
    started = []  # before the work: the optimisation must never start
    monkeypatch.setattr(optimisation, "optimise", lambda *a, **k: started.append(1))
    result = ride("optimise", "--algo", "pso", "--budget", "400", *SHORT, "--out", out)
    assert result.returncode == 1 and not started
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: --out {out}: "), result.stderr


@pytest.mark.slow
def test_two_runs_cannot_write_the_same_out_at_once(tmp_path):
    out = tmp_path / "busy"
    process = subprocess.Popen(
        [sys.executable, "-m", "ridecli", "optimise", "--algo", "pso", "--budget", "2000",
         *SHORT, "--out", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120  # imports and the first batch: a few seconds
        while not (out / "run.json").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert process.poll() is None, "the first run ended before the second started"
        result = ride("simulate", *SHORT, "--out", out)
        assert result.returncode == 1
        assert result.stderr.strip() == (f"error: --out {out}: in use by another ride run "
                                         f"(pid {process.pid})")
        assert not (out / "simulate.csv").exists()
    finally:
        process.kill()
        process.wait()


@pytest.mark.parametrize("where", ["file", "under-a-file"])
def test_road_out_must_be_a_directory(tmp_path, where):
    """ride road --out takes a directory like every other command (DIR/road.csv)."""
    (tmp_path / "file").write_text("not a directory")
    out = {"file": tmp_path / "file", "under-a-file": tmp_path / "file" / "road"}[where]
    result = ride("road", "--length", "50", "--out", out)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: --out {out}: "), result.stderr
    assert [path.name for path in tmp_path.iterdir()] == ["file"]  # nothing else was left


@pytest.mark.slow
def test_an_edited_manifest_or_commit_record_cannot_touch_files_outside(tmp_path):
    """The records ride keeps in --out name the files it may replace or remove; an edited one
    (a path outside, a hidden file, the wrong shape, a FIFO) must not make a run delete or
    move anything but its own files, nor fail."""
    import json

    out, victim, absolute = tmp_path / "out", tmp_path / "victim.txt", tmp_path / "absolute.txt"
    out.mkdir()
    victim.write_text("keep me")
    absolute.write_text("keep me")
    (out / ".keep").write_text("keep me too")
    (out / ".ride-files.json").write_text(json.dumps(
        {"simulate": {"ride_version": "0", "files": ["../victim.txt", ".keep", str(absolute)]}}))
    (out / ".ride-commit.json").write_text(json.dumps(
        {"staging": "../", "files": ["../victim.txt"], "remove": ["../victim.txt"],
         "manifest": {}}))
    result = ride("simulate", "--method", "frequency", "--out", out)
    assert result.returncode == 0, result.stderr
    assert victim.read_text() == "keep me" and absolute.read_text() == "keep me"
    assert (out / ".keep").read_text() == "keep me too"
    assert (out / "simulate.csv").exists()
    for record in ("[1, 2]", "{\"simulate\": 3}", "[" * 5000 + "]" * 5000):
        (out / ".ride-files.json").write_text(record)
        again = ride("simulate", "--method", "frequency", "--out", out)
        assert again.returncode == 0 and "Traceback" not in again.stderr, again.stderr
    (out / ".ride-files.json").unlink()
    os.mkfifo(out / ".ride-files.json")
    fifo = subprocess.run([sys.executable, "-m", "ridecli", "simulate", "--method", "frequency",
                           "--out", str(out)], capture_output=True, text=True, cwd=ROOT,
                          timeout=60)
    assert fifo.returncode == 0, fifo.stderr


def test_a_signal_to_another_thread_waits_until_the_files_are_moved():
    """numba's worker threads do not block signals, so a SIGTERM to the process may land on one
    of them; Python then runs the handler in the main thread at once. A per-thread signal mask
    (what main had) did not hold it back while the files moved."""
    import signal
    import threading

    from ridecli.output import directories

    seen = []
    previous = signal.signal(signal.SIGTERM, lambda number, frame: seen.append("handled"))
    release = threading.Event()
    worker = threading.Thread(target=release.wait)  # started before: it does not block SIGTERM
    worker.start()
    try:
        with directories._signals_deferred():
            signal.pthread_kill(worker.ident, signal.SIGTERM)
            time.sleep(0.2)  # the handler would run here, between two moves
            seen.append("moved")
        assert seen == ["moved", "handled"]
    finally:
        release.set()
        worker.join()
        signal.signal(signal.SIGTERM, previous)
