"""A ``--set`` of a run field an optimisation study does not read is refused (it changed
nothing: ``ride optimise --set run.damping=equivalent`` optimised the nonlinear dampers)."""

import pytest
from conftest import CONFIGS, ride

import ridecli
from ridecli.errors import ConfigError

CASES = [
    (["optimise", "--algo", "pso", "--budget", "20"], "optimise",
     {"speeds": "optimise.objective.speeds", "method": "optimise.objective.method",
      "realisations": "optimise.objective.realisations", "damping": "nonlinear dampers"}),
    (["pareto", "--budget", "8"], "pareto",
     {"speeds": "pareto.speeds", "method": "pareto.method",
      "realisations": "pareto.realisations", "damping": "pareto.damping"}),
    (["sensitivity", "--samples", "8"], "optimise",
     {"speeds": "optimise.objective.speeds", "damping": "nonlinear dampers"}),
    (["sensitivity", "--samples", "8", "--config", str(CONFIGS / "pareto-wide.yaml")],
     "pareto", {"speeds": "pareto.speeds", "method": "pareto.method"}),
]

VALUES = {"speeds": "30", "method": "time", "realisations": "4", "damping": "equivalent"}


@pytest.mark.parametrize(("command", "section", "fields"), CASES)
def test_an_unread_run_field_is_refused_in_one_line_naming_what_is_read(command, section,
                                                                         fields):
    for field, instead in fields.items():
        done = ride(*command, "--set", f"run.{field}={VALUES[field]}")
        assert done.returncode == 1, (field, done.stdout[-300:])
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
        assert f"--set run.{field}={VALUES[field]}: [run -> {field}]" in lines[0], lines[0]
        assert f"with its {section} config" in lines[0] and instead in lines[0], lines[0]


def test_the_api_refuses_it_too():
    with pytest.raises(ConfigError, match=r"\[run -> speeds\] .*optimise.objective.speeds"):
        ridecli.optimise(algo="pso", budget=20, overrides=["run.speeds=40"])
    with pytest.raises(ConfigError, match=r"\[run -> method\] ride frf does not read it"):
        ridecli.frf(overrides=["run.method=time"])
