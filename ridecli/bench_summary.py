"""The summary table that ends ``python -m ridecli.bench``: every figure of issue 13 with the
issue's baseline (its "today" at filing, on its host), this run's measurement and the goal,
and a verdict. Wall-time goals are stated against B, solve_ivp's seconds per 60 s of driving
measured in the same run (hosts differ up to 5x in speed). The table is Markdown, for README.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Issue 13's goals: the 40-design batch per design against solve_ivp; the kernel's
#: system-steps per second on one core; statlin per design and speed [s] and its speed-up
#: over the direct solve; statlin's error against the converged fixed point; the commands'
#: wall time as a share of B.
GOAL_BATCH_RATIO = 8000
GOAL_THROUGHPUT = 5e6
GOAL_STATLIN = 0.4e-3
GOAL_STATLIN_SPEEDUP = 8
GOAL_STATLIN_ERROR = 1e-4
GOAL_SHARE_OF_B = {"reproduce": 1 / 5, "optimise": 1 / 12, "suite": 1.0}

#: README's goal for one 60 s nonlinear run against solve_ivp (issue 13 sets none).
GOAL_SINGLE_RATIO = 1000


@dataclass(frozen=True)
class Row:
    """One line of the summary: the figure, the issue's baseline, this run's value, the goal
    and the verdict (``met``, ``NOT MET``, ``stated`` or ``-`` when not measured)."""

    figure: str
    issue: str
    now: str
    goal: str
    verdict: str


def _ratio(seconds, baseline):
    return f"{seconds * 1e3:.1f} ms, {baseline / seconds:.0f}x"


def _single(f):
    return _ratio(f["single"], f["baseline"]), f["baseline"] / f["single"] >= GOAL_SINGLE_RATIO


def _batch(f):
    seconds = f["batch_per_design"]
    return _ratio(seconds, f["baseline"]), f["baseline"] / seconds >= GOAL_BATCH_RATIO


def _kernel(f):
    return (f"{f['kernel_throughput'] / 1e6:.2f} M system-steps/s",
            f["kernel_throughput"] >= GOAL_THROUGHPUT)


def _statlin(f):
    speedup = f["statlin_batch_direct"] / f["statlin_batch"]
    return (f"{f['statlin_batch'] * 1e3:.3f} ms; {speedup:.1f}x the direct solve in this run "
            f"({f['statlin_batch_direct'] * 1e3:.2f} ms)",
            f["statlin_batch"] <= GOAL_STATLIN and speedup >= GOAL_STATLIN_SPEEDUP)


def _statlin_error(f):
    return f"{f['statlin_error']:.1e}", f["statlin_error"] <= GOAL_STATLIN_ERROR


def _share(key):
    def now(f):
        seconds, share = f[key], f[key] / f["baseline"]
        passed = f.get(f"{key}_passed", True)
        return (f"{seconds:.1f} s = {share:.2f} B" + ("" if passed else ", FAILED"),
                passed and share <= GOAL_SHARE_OF_B[key])
    return now


def _duration(f):
    fit, long = f["by_duration"], f.get("by_long_duration")
    streamed = ("" if long is None else
                f"; long drives, streamed, 120-480 s: {long.slope * 1e3:.2f} ms per s, worst "
                f"{long.worst:.1%} off")
    return (f"{fit.slope * 1e3:.2f} ms per simulated s, {fit.offset * 1e3:+.1f} ms per call "
            f"(worst {fit.worst:.1%} off){streamed}", fit.linear)


def _designs(f):
    fit = f["by_designs"]
    return (f"{fit.slope * 1e3:.2f} ms per design, {fit.offset * 1e3:+.1f} ms per batch "
            f"(worst {fit.worst:.1%} off; {f['per_call'] * 1e3:.1f} ms per call measured); 1 "
            f"design alone {f['one_design_alone'] * 1e3:.1f} ms", fit.linear)


def _model(f):
    return ", ".join(f"{label} {rate / 1e6:.2f} M" for label, rate in f["by_model"].items()) \
        + " system-steps/s", "stated"


def _memory(f):
    from ridecli.bench_memory import BOUNDED_BELOW

    peaks = ", ".join(f"{d:g} s {p / 1e6:.0f} MB" for d, p in f["peak_bytes"].items())
    road, simulation = ("/".join(f"{p / 1e6:.0f}" for p in f[key].values())
                        for key in ("peak_road_bytes", "peak_simulation_bytes"))
    rate = f["peak_growth_rate"]
    return (f"{peaks}; {rate / 1e3:.1f} kB per simulated s (apart: drawing the whole road "
            f"{road} MB, then simulating over it streamed {simulation} MB)",
            rate < BOUNDED_BELOW)


#: The rows: figure, issue 13's baseline, goal, the figures each needs, and how its value and
#: verdict are made from them (the verdict a bool, met or not, or its text).
ROWS = (
    ("solve_ivp baseline B, per 60 s of driving", "56 s (187 s, 310 s on other hosts)", "-",
     ("baseline",), lambda f: (f"{f['baseline']:.1f} s", "-")),
    ("one 60 s nonlinear run", "31 ms, 1780x", f">= {GOAL_SINGLE_RATIO}x (README)",
     ("baseline", "single"), _single),
    ("40-design batch, per design, both cores", "16 ms, 3400x", f">= {GOAL_BATCH_RATIO}x",
     ("baseline", "batch_per_design"), _batch),
    ("time kernel, 40-design batch, one core", "1.9 M system-steps/s",
     f">= {GOAL_THROUGHPUT / 1e6:g} M", ("kernel_throughput",), _kernel),
    ("statlin, 20-design batch, per design and speed", "3.4 ms",
     f"<= {GOAL_STATLIN * 1e3:g} ms, >= {GOAL_STATLIN_SPEEDUP}x",
     ("statlin_batch", "statlin_batch_direct"), _statlin),
    ("statlin error against the converged fixed point", "-", f"<= {GOAL_STATLIN_ERROR:g}",
     ("statlin_error",), _statlin_error),
    ("ride reproduce, warm", "38-58 s, 0.44 B", "<= B/5", ("baseline", "reproduce"),
     _share("reproduce")),
    ("ride optimise --algo all", "0.30 B", "<= B/12", ("baseline", "optimise"),
     _share("optimise")),
    ("test suite (--suite)", "214-243 s, 1.3-2.7 B", "<= B", ("baseline", "suite"),
     _share("suite")),
    ("cost against duration, 40 designs with responses, one core", "-", "linear",
     ("by_duration",), _duration),
    ("cost against designs (30 s), one core", "-", "linear, overhead stated",
     ("by_designs", "one_design_alone", "per_call"), _designs),
    ("throughput against model size, one core", "-", "stated", ("by_model",), _model),
    ("peak memory, one design, no histories", "-", "bounded",
     ("peak_bytes", "peak_growth_rate", "peak_road_bytes", "peak_simulation_bytes"), _memory),
)


def rows(figures):
    """The summary's rows from a run's figures (a figure not measured in it reads ``not
    measured``)."""
    made = []
    for figure, issue, goal, needed, value in ROWS:
        if all(key in figures for key in needed):
            now, verdict = value(figures)
            if not isinstance(verdict, str):
                verdict = "met" if verdict else "NOT MET"
        else:
            now, verdict = "not measured", "-"
        made.append(Row(figure, issue, now, goal, verdict))
    return made


def table(made):
    """The rows as a Markdown table."""
    lines = ["| figure | issue 13's baseline | now | goal | verdict |", "|---|---|---|---|---|"]
    lines += [f"| {r.figure} | {r.issue} | {r.now} | {r.goal} | {r.verdict} |" for r in made]
    return "\n".join(lines)
