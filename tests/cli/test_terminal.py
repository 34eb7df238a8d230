"""Terminal and batch use (issue 10): tables lossless at 80 and 200 columns, progress and notes
on stderr only, --quiet, --verbose, --version, lazy imports, ride init, ride reproduce for
another vehicle."""

import json
import re
import subprocess
import sys

import pytest
from conftest import CONFIGS, ROOT, SHORT, ride

#: Small runs of every command with a table (the time method over 2 short roads where standard
#: errors are shown; statlin where the table's shape does not depend on the method).
COMMANDS = {
    "simulate": ["simulate", "--speeds", "30:100:10", "--realisations", "2", *SHORT],
    "compare-damping": ["compare-damping", "--speeds", "60,90", "--realisations", "2", *SHORT],
    "optimise": ["optimise", "--algo", "all", "--budget", "40", "--final-realisations", "2",
                 *SHORT],
    "sweep": ["sweep", "--speeds", "30:100:10", "--realisations", "2", "--design",
              "results/optimise/best-pso.yaml", *SHORT],
}


def cell(value, error=None, digits=4):
    """A number as the tables print it: 4 significant digits, ``±`` and 2 for a positive
    error (the format README's Output section states)."""
    text = f"{value:.{digits}g}"
    return text + f"±{error:.2g}" if error is not None and error > 0 else text


def expected_cells(command, document):
    """Every number of the ``--json`` document the command's table shows, as printed."""
    if command == "simulate":
        keys = ("aw_seat", "aw_seat_wk", "sws_front", "sws_rear", "dtl_front", "dtl_rear")
        cells = [f"{row['speed_kmh']:g}" for row in document["rows"]]
        cells += [cell(row[key], row.get(f"{key}_se")) for row in document["rows"]
                  for key in keys]
        for c in document["constraints"]:
            cells += [cell(c["value"], c["standard_error"]), f"{c['margin']:.3g}"]
            cells += [f"{c[limit]:.4g}" for limit in ("lower", "upper") if c[limit] is not None]
        return cells
    if command == "compare-damping":
        cells = []
        for row in document["rows"]:
            cells += [cell(row["aw_seat"], row.get("aw_seat_se")),
                      cell(row["aw_seat_ratio"], row.get("aw_seat_ratio_se"))]
            cells += [cell(row[key]) for key in ("sws_front", "sws_rear", "dtl_front",
                                                 "dtl_rear")]
            cells += [f"{row[key]:.0f}" for key in row
                      if key.startswith("c_eq_") and row[key] is not None]
        return cells
    if command == "optimise":
        cells = []
        for row in document["rows"]:
            cells += [f"{row[v['name']]:.6g}" for v in document["variables"]]
            cells.append(f"{row['objective']:.5g}")
            cells.append(cell(row["time_objective"], row["time_objective_se"]))
        return cells
    cells = []
    for record in document["table4"]:
        if record["row"] != "Fall ratio (%)":
            cells.append(f"{record['value']:.4g}")  # a response
        else:
            cells.append(f"{record['value']:.1f}")
    for record in document["table4_average"]:  # the average fall ratio [%] with its paired SE
        error = record["standard_error"]
        cells.append(f"{record['average']:.1f}" + ("" if error is None else f"±{error:.1f}"))
    return cells


@pytest.fixture(scope="module")
def documents():
    """Each command's --json document (computed once; the tables show the same numbers, the
    runs being deterministic for a seed)."""
    found = {}
    for command, arguments in COMMANDS.items():
        result = ride(*arguments, "--json")
        assert result.returncode == 0, result.stderr
        found[command] = json.loads(result.stdout)  # stdout is the document alone
    return found


@pytest.mark.parametrize("width", [80, 200])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_tables_fit_the_width_and_show_every_number(command, width, documents):
    result = ride(*COMMANDS[command], env={"COLUMNS": str(width)})
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert max(len(line) for line in lines) <= width, max(lines, key=len)
    assert "…" not in result.stdout and "..." not in result.stdout
    tokens = set(result.stdout.split())
    missing = [text for text in expected_cells(command, documents[command]) if text not in tokens]
    assert not missing, missing[:10]
    if command == "simulate":  # the comfort band is shown too (wrapped between words)
        for row in documents[command]["rows"]:
            assert set(row["comfort"].split()) <= tokens


def test_progress_goes_to_stderr_in_plain_lines_when_it_is_not_a_terminal():
    # ga in a spawned lane (optimise.lanes=2; 100 evaluations would stay in this process):
    # its progress too reaches this process's stderr
    result = ride("optimise", "--algo", "pso,ga", "--budget", "100", "--final-realisations",
                  "2", "--set", "optimise.lanes=2", *SHORT)
    assert result.returncode == 0, result.stderr
    pattern = r"^optimise (pso|ga): (\d+)% \((\d+)/100 evaluations\), best [0-9.e+-]+"
    lines = [line for line in result.stderr.splitlines() if re.match(pattern, line)]
    for name in ("pso", "ga"):
        percents = [int(re.match(pattern, line).group(2)) for line in lines
                    if line.startswith(f"optimise {name}:")]
        assert 1 <= len(percents) <= 10 and percents[-1] == 100, percents  # one a tenth at most
    assert "optimise pso" not in result.stdout and "Table 3" in result.stdout


@pytest.mark.slow
def test_reproduce_runs_for_another_vehicle_with_its_progress_on_stderr(tmp_path):
    out = tmp_path / "paper"
    result = ride("reproduce", "--quick", "--budget", "20", "--vehicle",
                  CONFIGS / "tandem.yaml", "--workers", "1", "--out", out)
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""  # the study is its files; "wrote ..." is on stderr
    lines = result.stderr.splitlines()
    start, end = lines.index("[2/5] optimise ..."), lines.index("[2/5] optimise done")
    assert any(line.startswith("optimise cs: ") for line in lines[start:end])
    assert lines[-1].startswith(f"wrote {out}/report.md")
    record = json.loads((out / "reproduce.json").read_text())
    assert "tandem" in record["config"]["vehicle"]["name"]
    assert record["config"]["optimise"]["workers"] == 1
    again = ride("reproduce", "--out", out, "--resume", "--vehicle", CONFIGS / "tandem.yaml")
    assert again.returncode == 2 and "drop --vehicle" in again.stderr


@pytest.mark.slow
def test_quiet_leaves_stderr_empty_and_the_result_on_stdout(tmp_path):
    result = ride("-q", "simulate", "--method", "frequency", "--out", tmp_path / "simulate")
    assert result.returncode == 0 and result.stderr == ""
    assert "aw_seat" in result.stdout and (tmp_path / "simulate" / "simulate.csv").exists()
    result = ride("-q", "optimise", "--algo", "pso", "--budget", "40", "--final-realisations",
                  "2", "--json", *SHORT)
    assert result.returncode == 0 and result.stderr == ""
    assert json.loads(result.stdout)["command"] == "optimise"
    result = ride("--quiet", "reproduce", "--quick", "--budget", "20", "--out", tmp_path / "p")
    assert result.returncode == 0 and result.stderr == "" and result.stdout == ""
    bad = ride("-q", "simulate", "--set", "bodies.cab.mass=-1")  # errors are still said
    assert bad.returncode == 1 and "[bodies -> cab -> mass]" in bad.stderr


def test_verbose_adds_timings_and_version_prints_it():
    result = ride("-v", "simulate", "--method", "frequency")
    assert result.returncode == 0, result.stderr
    assert re.search(r"^time: simulate \d+\.\d\d s$", result.stderr, flags=re.M)
    assert re.search(r"^time: total \d+\.\d\d s \(imports included\)$", result.stderr, flags=re.M)
    from ridecli import __version__

    assert ride("--version").stdout == f"ride {__version__}\n"


def test_help_imports_no_numeric_or_config_module():
    # main() ends the process by os._exit: made a SystemExit here, to list the modules after it
    code = ("import os, sys\nfrom ridecli.cli import main\nsys.argv = ['ride', '--help']\n"
            "def end(code):\n    raise SystemExit(code)\nos._exit = end\n"
            "try:\n    main()\nexcept SystemExit:\n    pass\n"
            "print(sorted({'numpy', 'numba', 'matplotlib', 'pydantic', 'scipy'} & "
            "set(sys.modules)))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=ROOT, timeout=60)
    assert result.stdout.splitlines()[-1] == "[]", result.stdout + result.stderr


def test_help_groups_options_and_says_what_to_type():
    text = ride("simulate", "--help", env={"COLUMNS": "200"}).stdout
    for panel in ("Inputs", "Run settings", "Output"):
        assert f"─ {panel} ─" in text
    assert "30:100:10" in text  # not the emoji of ':100:'
    for metavar in ("SPEEDS", "PATH", "SECONDS", "DIR", "N"):
        assert re.search(rf"\s{metavar}\s", text), metavar
    assert "<list" not in text and "TEXT" not in text


@pytest.mark.slow
def test_init_writes_templates_that_every_command_reads(tmp_path):
    result = ride("init", tmp_path)
    assert result.returncode == 0, result.stderr
    written = sorted(path.name for path in tmp_path.iterdir())
    assert written == sorted(path.name for path in CONFIGS.glob("*.yaml"))
    for name in written:
        text = (tmp_path / name).read_text()
        header, body = text.split("\n", 1)
        assert header.startswith("# Written by ride init") and body == (CONFIGS / name).read_text()
    loads = {"vehicle": ("simulate", "--vehicle"), "tandem": ("simulate", "--vehicle"),
             "quarter-car": ("simulate", "--vehicle"), "road-class-d": ("simulate", "--road"),
             "road-spectral": ("simulate", "--road"), "run-sweep": ("simulate", "--config")}
    for stem, (command, flag) in loads.items():
        result = ride(command, flag, tmp_path / f"{stem}.yaml", "--method", "statlin")
        assert result.returncode == 0, (stem, result.stderr)
    small = ["--algo", "pso", "--budget", "30", "--final-realisations", "2", *SHORT]
    result = ride("optimise", "--config", tmp_path / "optimise.yaml", *small)
    assert result.returncode == 0, result.stderr
    result = ride("optimise", "--vehicle", tmp_path / "quarter-car.yaml", "--config",
                  tmp_path / "optimise-quarter-car.yaml", *small)
    assert result.returncode == 0, result.stderr


def test_init_refuses_to_overwrite_unless_forced(tmp_path):
    (tmp_path / "tandem.yaml").write_text("mine\n")
    result = ride("init", tmp_path)
    assert result.returncode == 1
    assert result.stderr.strip().splitlines() == [
        f"error: {tmp_path}: already holds tandem.yaml; add --force to replace them"]
    assert [path.name for path in tmp_path.iterdir()] == ["tandem.yaml"]  # nothing written
    assert (tmp_path / "tandem.yaml").read_text() == "mine\n"
    assert ride("init", tmp_path, "--force").returncode == 0
    assert (tmp_path / "tandem.yaml").read_text() != "mine\n"


def test_on_a_terminal_the_bars_close_when_their_stage_ends():
    """ride reproduce left the optimisers' bars live through the later stages, which then
    overwrote the stage lines: the display now ends with its stage, before the next line."""
    import io

    from rich.console import Console

    from ridecli.cli.progress import Reporter

    report = Reporter(stages=5)
    screen = io.StringIO()
    report.console = Console(file=screen, force_terminal=True, width=80)
    report.stage(2, "optimise", "start", 0.0)
    report.optimiser("pso", 40, 100, 4.5, 4.5)
    report.optimiser("pso", 100, 100, 4.2, 4.2)
    assert report._display is not None and report._display.live.is_started
    display = report._display
    report.stage(2, "optimise", "done", 1.0)
    assert report._display is None and not display.live.is_started
    report.stage(3, "sweep", "start", 0.0)
    text = screen.getvalue()
    assert text.index("100/100") < text.rindex("[2/5] optimise done") < text.rindex("[3/5] sweep")


def test_warmup_loads_the_kernel_and_says_so_unless_quiet():
    """``ride warmup`` compiles (or loads) the kernel and reports it on stderr; with -q
    nothing at all is written. (The compile announcement on a cache miss is tested with a
    read-only install in tests/unit/test_imports.py.)"""
    loud = ride("warmup")
    assert loud.returncode == 0 and loud.stdout == ""
    assert re.fullmatch(r"(compiling the simulation kernel.*\n)?simulation kernel ready in "
                        r"\d+\.\d s\n", loud.stderr), loud.stderr
    quiet = ride("-q", "warmup")
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""
