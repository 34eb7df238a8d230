"""``ride sensitivity`` checkpoints after each tenth of its sample and resumes to the bit: after
Ctrl-C, against an uninterrupted run's files; a tampered checkpoint and ``--resume`` with
another option are refused (issue 11)."""

import io
import json

import numpy as np
import pytest
from conftest import CONFIGS, interrupt_when, ride

import ridecli
from ridecli import studies
from ridecli.output import storage
from ridecli.studies import execution
from ridecli.studies import sensitivity as study


def _setup(*overrides):
    """The quarter car's optimise problem: Morris with 4 trajectories is 4 x (4 + 1) designs,
    in 10 chunks of 2."""
    return studies.load_setup(CONFIGS / "quarter-car.yaml",
                              sections=("vehicle", "road", "run", "optimise"),
                              optimise=CONFIGS / "optimise-quarter-car.yaml",
                              overrides=list(overrides))


def test_the_library_resumes_an_interrupted_run_to_the_bit(tmp_path):
    design = CONFIGS / "quarter-car.yaml"  # the original design: active bounds there too
    whole = study.sensitivity(_setup(), "morris", 4, design)
    seen = []

    def interrupt(done, total):
        seen.append(done)
        if done >= 6:  # three of the ten chunks done and checkpointed
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.sensitivity(_setup(), "morris", 4, design, interrupt, tmp_path)
    assert seen == [2, 4, 6]  # chunks of a tenth of the 20 designs
    record = json.loads((tmp_path / study.MANIFEST).read_text())
    assert record["design"] == str(design) and record["samples"] == 4
    # stamped with the record less what only says where the work runs (executor, lanes)
    saved = storage.read_checkpoint(tmp_path / study.CHECKPOINT,
                                    storage.fingerprint(execution.settled(record)))
    assert saved["responses"].shape == (6, 3)  # f1, f2, f4 of the first three chunks
    with pytest.raises(ridecli.ConfigError, match="--resume"):  # not started over silently
        study.sensitivity(_setup(), "morris", 4, design, directory=tmp_path)
    with pytest.raises(ridecli.ConfigError, match="other settings"):  # another seed's sample
        study.sensitivity(_setup("run.seed=1"), "morris", 4, design, directory=tmp_path,
                          resume=True)
    resumed = study.sensitivity(_setup(), "morris", 4, design, directory=tmp_path, resume=True)
    assert resumed.active_bounds is not None
    assert resumed.to_dict() == whole.to_dict()  # every float equal: bit for bit


@pytest.mark.slow
def test_ctrl_c_then_resume_gives_the_uninterrupted_files(tmp_path):
    # the truck, 16 trajectories: 144 designs in chunks of 15 (about 0.2 s each), so Ctrl-C
    # pressed on the first checkpoint lands while later chunks are being evaluated
    arguments = ["sensitivity", "--method", "morris", "--samples", "16"]
    out, whole = tmp_path / "run", tmp_path / "whole"
    code, stderr = interrupt_when([*arguments, "--out", out], out / study.CHECKPOINT)
    assert code == 130, stderr
    assert f"continue with: ride sensitivity --resume {out}" in stderr
    assert (out / study.MANIFEST).exists() and not (out / "sensitivity.csv").exists()
    refused = ride("sensitivity", "--resume", str(out), "--samples", "8")
    assert refused.returncode == 2 and "drop --samples" in refused.stderr
    resumed = ride("sensitivity", "--resume", str(out))
    assert resumed.returncode == 0, resumed.stderr
    completed = ride(*arguments, "--out", str(whole))
    assert completed.returncode == 0, completed.stderr
    for name in ("sensitivity.csv", "sensitivity.json", "sensitivity.png"):
        assert (out / name).read_bytes() == (whole / name).read_bytes(), name
    assert not (out / study.CHECKPOINT).exists() and not (out / study.MANIFEST).exists()


def _interrupted(tmp_path):
    """An interrupted small run's directory (stopped after 3 of its 10 chunks)."""
    def interrupt(done, total):
        if done >= 6:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.sensitivity(_setup(), "morris", 4, progress=interrupt, directory=tmp_path)
    path = tmp_path / study.CHECKPOINT
    with np.load(io.BytesIO(path.read_bytes())) as data:
        return path, str(data["fingerprint"]), data["responses"].copy()


def _one_line_error(completed):
    assert completed.returncode == 1 and "Traceback" not in completed.stderr
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1, completed.stderr
    return lines[0]


def test_a_tampered_checkpoint_is_refused_in_one_line(tmp_path):
    path, stamp, responses = _interrupted(tmp_path)
    changed = responses.copy()
    changed[-1, 0] *= 1 + 1e-15  # one value of the last chunk, by about one ulp
    # edited without its digest: refused by the SHA-256 digest
    with np.load(io.BytesIO(path.read_bytes())) as data:
        arrays = {key: data[key] for key in data.files}
    arrays["responses"] = changed
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    path.write_bytes(buffer.getvalue())
    line = _one_line_error(ride("sensitivity", "--resume", str(tmp_path)))
    assert line.startswith(f"error: {path}") and "does not match its digest" in line
    # edited with a recomputed digest: refused by the replay of the last chunk
    storage.write_checkpoint(path, {"responses": changed}, stamp)
    line = _one_line_error(ride("sensitivity", "--resume", str(tmp_path)))
    assert line.startswith(f"error: {path}") and "do not match a re-evaluation (chunk 3)" in line
    # a length that is no whole number of chunks
    storage.write_checkpoint(path, {"responses": responses[:5]}, stamp)
    line = _one_line_error(ride("sensitivity", "--resume", str(tmp_path)))
    assert line.startswith(f"error: {path}") and "does not fit 20 designs" in line


def test_resume_without_a_run_and_with_an_edited_record(tmp_path):
    line = _one_line_error(ride("sensitivity", "--resume", str(tmp_path)))
    assert line.startswith(f"error: {tmp_path}") and "nothing to resume" in line
    (tmp_path / study.MANIFEST).write_text(json.dumps({
        **storage.provenance("sensitivity", {}, 0), "method": "morris", "samples": "4"}))
    line = _one_line_error(ride("sensitivity", "--resume", str(tmp_path)))
    assert "[samples] expected int" in line


def test_resume_refuses_every_other_option(tmp_path):
    for option in (["--method", "sobol"], ["--seed", "2"], *[[flag, "x.yaml"] for flag in (
            "--vehicle", "--config", "--design")], ["--out", str(tmp_path)]):
        completed = ride("sensitivity", "--resume", str(tmp_path), *option)
        assert completed.returncode == 2 and f"drop {option[0]}" in completed.stderr, option


def test_a_pareto_config_run_resumes_from_the_command_line(tmp_path):
    """The record of a pareto-config run holds a pareto section, and ``--resume`` reads it as
    one: the resumed files equal an uninterrupted run's, byte for byte."""
    def setup():
        return study.load_study(CONFIGS / "quarter-car.yaml", None, None,
                                CONFIGS / "pareto-quarter-car.yaml")

    def interrupt(done, total):
        if done >= 6:
            raise KeyboardInterrupt

    out, whole = tmp_path / "run", tmp_path / "whole"
    with pytest.raises(KeyboardInterrupt):
        study.sensitivity(setup(), "morris", 4, progress=interrupt, directory=out)
    assert "pareto" in json.loads((out / study.MANIFEST).read_text())["config"]
    resumed = ride("sensitivity", "--resume", str(out))
    assert resumed.returncode == 0, resumed.stderr
    completed = ride("sensitivity", "--vehicle", str(CONFIGS / "quarter-car.yaml"), "--config",
                     str(CONFIGS / "pareto-quarter-car.yaml"), "--method", "morris",
                     "--samples", "4", "--out", str(whole))
    assert completed.returncode == 0, completed.stderr
    for name in ("sensitivity.csv", "sensitivity.json"):
        assert (out / name).read_bytes() == (whole / name).read_bytes(), name


@pytest.mark.slow
def test_the_api_writes_out_and_resumes_an_interrupted_run(tmp_path):
    """``ridecli.sensitivity(out=..., resume=...)`` as ``--out`` and ``--resume``."""
    _interrupted(tmp_path / "run")
    with pytest.raises(ridecli.ConfigError, match="drop samples"):
        ridecli.sensitivity(resume=tmp_path / "run", samples=8)
    resumed = ridecli.sensitivity(resume=tmp_path / "run")
    whole = ridecli.sensitivity("morris", 4, vehicle=CONFIGS / "quarter-car.yaml",
                                config=CONFIGS / "optimise-quarter-car.yaml",
                                out=tmp_path / "whole")
    assert resumed.to_dict() == whole.to_dict()
    for name in ("sensitivity.csv", "sensitivity.json", "sensitivity.png"):
        assert (tmp_path / "run" / name).read_bytes() == (tmp_path / "whole" / name
                                                          ).read_bytes(), name
    assert not (tmp_path / "run" / study.CHECKPOINT).exists()
