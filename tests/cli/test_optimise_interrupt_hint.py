"""``ride optimise`` interrupted: the ``--resume`` hint only when a checkpoint was made.

Ctrl-C in the first second of a run (the spawned lane starting, the time-domain problem
being built) comes before the first checkpoint: the run leaves no ``run.json`` (the empty
``--out`` is removed), and ``--resume`` would answer "nothing to resume". Found by
interrupting ``ride optimise --algo all --seed 1 --out DIR`` 1 s after its start (review of
issue 13's session)."""

from conftest import ride

from ridecli.studies import optimisation


def _interrupted_after(monkeypatch, checkpointed):
    def interrupt(setup, names, directory, *arguments):
        if checkpointed:  # what the first checkpoint writes beside its file
            (directory / optimisation.MANIFEST).write_text("{}")
        raise KeyboardInterrupt

    monkeypatch.setattr(optimisation, "optimise", interrupt)


def _one_line(completed):
    assert completed.returncode == 130 and "Traceback" not in completed.stderr
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1, completed.stderr
    return lines[0]


def test_no_resume_hint_before_the_first_checkpoint(tmp_path, monkeypatch):
    _interrupted_after(monkeypatch, checkpointed=False)
    line = _one_line(ride("optimise", "--algo", "pso", "--out", tmp_path / "run"))
    assert "--resume" not in line and "nothing was saved" in line, line


def test_the_resume_hint_once_a_checkpoint_was_made(tmp_path, monkeypatch):
    _interrupted_after(monkeypatch, checkpointed=True)
    line = _one_line(ride("optimise", "--algo", "pso", "--out", tmp_path / "run"))
    assert f"ride optimise --resume {tmp_path / 'run'}" in line, line
