"""The start-up section of ``python -m ridecli.bench`` (``--only startup``; issue 10).

Each command runs in a new interpreter, once to warm the disk caches (and the compiled
kernel's), then five times; the median is held against its target, in seconds and, since
hosts differ up to 5x in speed, against a floor: the bare import of the libraries the command
cannot do without, measured in the same run.
"""

from __future__ import annotations

from ridecli.bench_common import child_environment, median_wall

#: Floors of the start-up section: the imports a command cannot avoid.
FLOORS = {
    "cli": "import typer, rich",
    "numeric": "import numpy, scipy.linalg, yaml, pydantic, typer, rich",
    "config": "import numpy, yaml; from pydantic import BaseModel, ConfigDict, Field, "
              "ValidationError, field_validator, model_validator",
}

#: Start-up cases: label, arguments after the interpreter, target [s], floor and its factor
#: (issue 10; ``import ridecli.config`` has no target there: its floor's 1.5x is ours).
STARTUP_CASES = (
    ("ride --help", ["-m", "ridecli", "--help"], 0.3, "cli", 1.5),
    ("ride simulate --method frequency --damping equivalent --speeds 60",
     ["-m", "ridecli", "simulate", "--method", "frequency", "--damping", "equivalent",
      "--speeds", "60"], 0.8, "numeric", 1.5),
    ("ride simulate (time, one 60 s road)", ["-m", "ridecli", "simulate"], 1.5, None, None),
    ("import ridecli", ["-c", "import ridecli"], 0.3, None, None),
    ("import ridecli.config", ["-c", "import ridecli.config"], None, "config", 1.5),
)


def run(repeats=5):
    """Measure and print the start-up section; returns ``{label: seconds}`` (floors as
    ``floor: <imports>``)."""
    environment = child_environment()  # the children import this very copy of ridecli
    floors = {key: median_wall(["-c", code], repeats, environment)
              for key, code in FLOORS.items()}
    figures = {f"floor: {FLOORS[key]}": seconds for key, seconds in floors.items()}
    print(f"start-up, warm, medians of {repeats} (new interpreter each):")
    for key, seconds in floors.items():
        print(f"  floor python -c \"{FLOORS[key]}\": {seconds:.3f} s")
    print(f"  {'case':66s} {'wall [s]':>8s}  target")
    for label, arguments, target, floor, factor in STARTUP_CASES:
        seconds = median_wall(arguments, repeats, environment)
        figures[label] = seconds
        limits = [] if target is None else [f"<= {target:g} s"]
        passed = target is not None and seconds <= target
        if floor is not None:
            limits.append(f"<= {factor:g}x floor ({factor * floors[floor]:.3f} s)")
            passed = passed or seconds <= factor * floors[floor]
        verdict = "ok" if passed else "ABOVE"
        print(f"  {label:66s} {seconds:8.3f}  {' or '.join(limits)} {verdict}")
    return figures
