"""Huge requests are estimated before anything is allocated (issue 9).

On main each of these either raised numpy's MemoryError as a traceback (road length, dx) or
started allocating tens of gigabytes. Here each is refused at once with one line carrying the
estimate; and the time method's chunks adapt to the memory budget without changing a value.
"""

import numpy as np
import pytest
from conftest import ride

from ridecli import budget, responses
from ridecli.responses import RunSettings, evaluate


def _refused(*arguments):
    result = ride(*arguments)
    assert result.returncode == 1, result.stdout[-300:]
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr[-2000:]
    return lines[0]


@pytest.mark.parametrize("arguments, estimate", [
    (("road", "--length", "1e12"), "3.2e+03 TB"),  # 1e14 samples x 8 bytes x 4 copies
    (("road", "--dx", "1e-4", "--length", "1e9"), "TB"),  # the finest dx the config allows
])
def test_huge_road_is_refused_with_its_estimate(arguments, estimate):
    line = _refused(*arguments)
    assert "the road profiles would need" in line and estimate in line
    assert "memory budget" in line and "road.dx" in line


def test_huge_time_requests_are_refused_with_their_estimates():
    # within the config's ranges (time_step >= 1 us, duration <= 1 h, realisations <= 1000):
    # one system's record: 3.6e9 samples x 96 bytes = 345 GB (sweep keeps the whole record
    # for its PSD; simulate's records stream in blocks, issue 13)
    line = _refused("sweep", "--method", "time", "--time-step", "1e-6", "--duration", "3600")
    assert "one system's record of 3595000000 samples" in line and "run.time_step" in line
    # 8 speeds x 1000 realisations x 3.6e8 steps = 2.9e12 system-steps
    line = _refused("simulate", "--speeds", "30:100:10", "--realisations", "1000",
                    "--duration", "3600", "--time-step", "1e-5")
    assert "2.88e+12 system-steps (8000 systems x 3.6e+08 steps)" in line
    # 1000 realisations of a 60 km spectral road (one inverse FFT, drawn whole; the OU road
    # streams, issue 13): 6e9 samples, 48 GB of profiles
    line = _refused("simulate", "--realisations", "1000", "--duration", "3600", "--road",
                    "configs/road-spectral.yaml")
    assert "would need" in line and "GB" in line


def test_chunks_adapt_to_the_memory_budget_without_changing_a_value(truck, class_c_road,
                                                                    monkeypatch):
    settings = RunSettings(np.array([40.0, 80.0]) / 3.6, 3.0, 1.0, 1e-3, 0, 2, "time",
                           "nonlinear")
    default = evaluate([truck], class_c_road, settings)
    # a budget for the profiles and one record only: 2000 samples x 96 bytes = 192 kB each
    calls = []
    original = responses.time_solver.simulate

    def counting(batch, *args, **kwargs):
        calls.append(batch.size)
        return original(batch, *args, **kwargs)

    monkeypatch.setattr(responses.time_solver, "simulate", counting)
    monkeypatch.setattr(budget, "memory_budget", lambda: 600_000)
    tight = evaluate([truck], class_c_road, settings)
    assert calls == [1, 1, 1, 1]  # 4 systems, one per call
    for key in default.keys:
        assert np.array_equal(default.samples[key], tight.samples[key], equal_nan=True), key


def test_huge_frequency_requests_are_refused(monkeypatch):
    # 998 speeds (the config allows 1000) need 8.7 GB: on main numpy's MemoryError as a
    # traceback. The budget is set to 1 GB here, so that the test does not hang on the
    # host's free memory or on the 1 % by which 8.7 GB exceeds the 8 GiB cap.
    monkeypatch.setattr(budget, "memory_budget", lambda: 1e9)
    line = _refused("simulate", "--method", "frequency", "--speeds", "1:400:0.4")
    assert "the frequency solution would need" in line and "998 systems" in line
    # 1e-6 km/h: the front-rear delay of 1.8e7 s asked for 7e8 interference panels (main:
    # MemoryError traceback while placing them)
    line = _refused("simulate", "--method", "frequency", "--speeds", "1e-6")
    assert "7.34e+08 panels" in line and "higher speed" in line


def test_a_measured_profile_is_parsed_only_within_the_memory_budget(tmp_path, monkeypatch):
    """Parsing a CSV profile takes ~10x its size (measured 8.3x); on main it was never checked."""
    from ridecli import road

    path = tmp_path / "road.csv"
    path.write_text("".join(f"{i * 0.01:.2f},0.001\n" for i in range(20000)))  # ~220 kB
    monkeypatch.setattr(budget, "memory_budget", lambda: 1_000_000)
    with pytest.raises(budget.SimulationError, match="parsing the road profile would need"):
        road.read_profile_csv(path)
    monkeypatch.setattr(budget, "memory_budget", lambda: 10_000_000)
    assert road.read_profile_csv(path).distance.size == 20000
