"""The summary table of ``python -m ridecli.bench`` and its helpers, on synthetic numbers
whose verdicts are known by hand (no timing here)."""

import numpy as np
import pytest

from ridecli import bench_summary
from ridecli.bench_memory import growth_rate
from ridecli.bench_scaling import LINEAR_WITHIN, LinearFit, linear_fit


def test_a_straight_line_is_recovered_with_its_offset():
    durations = np.array([15.0, 30.0, 60.0, 120.0])
    fit = linear_fit(durations, 0.0074 + 0.00776 * durations)
    # least squares through exact points: rounding only (1e-15 relative)
    assert fit.offset == pytest.approx(0.0074, rel=1e-9)
    assert fit.slope == pytest.approx(0.00776, rel=1e-12)
    assert fit.worst < 1e-12 and fit.linear


def test_a_quadratic_cost_is_not_linear():
    durations = np.array([15.0, 30.0, 60.0, 120.0])
    fit = linear_fit(durations, 1e-4 * durations**2)
    # by hand: the line through (15, 0.0225), ..., (120, 1.44) misses the 15 s point by far
    assert fit.worst > LINEAR_WITHIN and not fit.linear


def test_growth_rate_between_the_two_longest_drives():
    # 25 MB at 600 s, 361 MB at 3600 s: 336 MB over 3000 s = 112 kB/s
    assert growth_rate((60.0, 600.0, 3600.0), (8e6, 25e6, 361e6)) == pytest.approx(112e3)


def figures():
    """A run's figures with B = 60 s, each verdict chosen: see the test."""
    return {"baseline": 60.0, "single": 0.05, "batch_per_design": 0.01,
            "kernel_throughput": 5.2e6, "statlin_batch": 0.39e-3,
            "statlin_batch_direct": 2.0e-3, "statlin_error": 1.1e-6, "reproduce": 10.0,
            "optimise": 6.0, "suite": 50.0, "suite_passed": False,
            "by_duration": LinearFit(0.0074, 0.00776, 0.045),
            "by_long_duration": LinearFit(0.02, 0.0085, 0.03),
            "by_designs": LinearFit(0.0258, 0.00515, 0.2),
            "one_design_alone": 0.024, "per_call": 0.0024,
            "by_model": {"quarter car (2 DOF)": 16.8e6, "truck (7 DOF)": 5.2e6},
            "peak_bytes": {60.0: 8e6, 600.0: 25e6, 3600.0: 361e6},
            "peak_road_bytes": {60.0: 1e6, 600.0: 20e6, 3600.0: 140e6},
            "peak_simulation_bytes": {60.0: 3e6, 600.0: 0.0, 3600.0: 18e6},
            "peak_growth_rate": 112e3}


def test_every_verdict_of_a_synthetic_run():
    rows = {row.figure: row for row in bench_summary.rows(figures())}
    assert len(rows) == len(bench_summary.ROWS)
    verdicts = {figure: row.verdict for figure, row in rows.items()}
    assert verdicts == {
        "solve_ivp baseline B, per 60 s of driving": "-",
        "one 60 s nonlinear run": "met",  # 60 / 0.05 = 1200x >= 1000x
        "40-design batch, per design, both cores": "NOT MET",  # 6000x < 8000x
        "time kernel, 40-design batch, one core": "met",  # 5.2 M >= 5 M
        "statlin, 20-design batch, per design and speed": "NOT MET",  # 0.39 ms but 5.1x < 8x
        "statlin error against the converged fixed point": "met",
        "ride reproduce, warm": "met",  # 10 s = 0.17 B <= B/5
        "ride optimise --algo all": "NOT MET",  # 6 s = 0.10 B > B/12
        "test suite (--suite)": "NOT MET",  # 0.83 B, but it failed
        "cost against duration, 40 designs with responses, one core": "met",  # 4.5 % < 10 %
        "cost against designs (30 s), one core": "NOT MET",  # 20 % off the line
        "throughput against model size, one core": "stated",
        "peak memory, one design, no histories": "NOT MET",  # 112 kB/s >= 1 kB/s
    }
    assert rows["ride reproduce, warm"].now == "10.0 s = 0.17 B"
    assert rows["test suite (--suite)"].now == "50.0 s = 0.83 B, FAILED"
    assert rows["one 60 s nonlinear run"].now == "50.0 ms, 1200x"
    assert rows["ride reproduce, warm"].issue == "38-58 s, 0.44 B"
    assert rows["cost against duration, 40 designs with responses, one core"].now == (
        "7.76 ms per simulated s, +7.4 ms per call (worst 4.5% off); long drives, streamed, "
        "120-480 s: 8.50 ms per s, worst 3.0% off")
    assert rows["peak memory, one design, no histories"].now == (
        "60 s 8 MB, 600 s 25 MB, 3600 s 361 MB; 112.0 kB per simulated s (apart: drawing the "
        "whole road 1/20/140 MB, then simulating over it streamed 3/0/18 MB)")


def test_figures_not_measured_are_said_so_in_the_markdown_table():
    partial = {key: value for key, value in figures().items()
               if key not in ("reproduce", "suite")}
    table = bench_summary.table(bench_summary.rows(partial))
    lines = table.splitlines()
    assert lines[0] == "| figure | issue 13's baseline | now | goal | verdict |"
    assert all(line.count("|") == 6 for line in lines)  # no cell breaks the Markdown row
    assert "| ride reproduce, warm | 38-58 s, 0.44 B | not measured | <= B/5 | - |" in lines
    assert "| test suite (--suite) | 214-243 s, 1.3-2.7 B | not measured | <= B | - |" in lines
