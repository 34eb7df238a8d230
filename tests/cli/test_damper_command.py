"""`ride damper fit` and `ride damper plot` from the shell (issue 12): the README examples, the
files of --out, every shipped vehicle drawn, and each kind of bad bench data refused in one
line naming the file and what is wrong, exit 1, no traceback."""

import csv
import json

import pytest
import yaml
from conftest import CONFIGS, check_document, ride

BENCH = CONFIGS / "damper-bench.csv"
PNG = b"\x89PNG\r\n\x1a\n"


def test_fit_prints_the_parameters_and_the_fragment():
    result = ride("damper", "fit", str(BENCH), "--law", "power")
    assert result.returncode == 0, result.stderr
    assert "c1" in result.stdout and "N/(mm/s)^c3" in result.stdout
    fragment = yaml.safe_load(result.stdout[result.stdout.index("# ride damper fit"):])
    assert fragment["damper"]["law"] == "power" and fragment["damper"]["c2"] > 1


def test_fit_out_writes_the_table_the_json_the_figure_and_the_fragment(tmp_path):
    result = ride("damper", "fit", str(BENCH), "--law", "textbook", "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    with open(tmp_path / "fit.csv") as handle:
        table = list(csv.DictReader(handle))
    assert [row["parameter"] for row in table] == ["c", "eta", "n"]
    assert all(float(row["lower"]) < float(row["value"]) < float(row["upper"]) for row in table)
    document = json.loads((tmp_path / "fit.json").read_text())
    check_document(document)
    assert document["command"] == "damper-fit" and document["fit"]["points"] == 26
    assert (tmp_path / "fit.png").read_bytes()[:8] == PNG
    assert yaml.safe_load((tmp_path / "damper.yaml").read_text())["damper"] == document["damper"]


@pytest.mark.parametrize("vehicle", ["vehicle", "tandem", "quarter-car"])
def test_plot_draws_every_shipped_vehicles_damper_laws(vehicle, tmp_path):
    result = ride("damper", "plot", "--vehicle", str(CONFIGS / f"{vehicle}.yaml"), "--json",
                  "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    check_document(json.loads((tmp_path / "dampers.json").read_text()))
    assert document == json.loads((tmp_path / "dampers.json").read_text())
    links = [damper["link"] for damper in document["dampers"]]
    assert links == ["suspension.front", "suspension.rear"][:len(links)] and links
    forces = {row["velocity"]: row["force"] for row in document["rows"]
              if row["link"] == "suspension.front"}
    assert forces[1.0] > 0 > forces[-1.0]  # both sides, eq. (5)'s sign convention
    assert min(abs(v) for v in forces if v) < 1e-3  # the bleed region is in the table
    assert (tmp_path / "dampers.png").read_bytes()[:8] == PNG
    assert (tmp_path / "dampers.csv").read_text().startswith("link,velocity [m/s],force [N]")


def _bench(tmp_path, text):
    path = tmp_path / "bench.csv"
    path.write_text(text)
    return path


REBOUND = "".join(f"{v},{10 * v}\n" for v in (10, 20, 50, 100, 200, 400))
COMPRESSION = "".join(f"-{v},-{2 * v}\n" for v in (10, 20, 50, 100, 200, 400))


@pytest.mark.parametrize(("text", "expected"), [
    ("velocity [mm/s],force [N]\n10,100\n-10,-20\n20,200\n-20,-40\n",
     "needs at least 6 points, got 4"),
    ("velocity [mm/s],force [N]\n" + REBOUND, "column velocity: no compression (velocity < 0)"),
    ("velocity [mm/s],force [N]\n" + COMPRESSION, "column velocity: no rebound (velocity > 0)"),
    ("velocity [mm/s],force [N]\n" + REBOUND + "-10,nan\n" + COMPRESSION,
     "row 8: column force: expected a finite number, got 'nan'"),
    ("velocity [mm/s],force [N]\n" + REBOUND + "-10,\n", "row 8: column force: expected a"),
    ("velocity [km/h],force [N]\n" + REBOUND, "column 'velocity [km/h]': expected the unit in "
     "brackets, one of m/s, mm/s, cm/s, in/s"),
    ("velocity,force [N]\n" + REBOUND, "got none"),
    ("speed [m/s],force [N]\n" + REBOUND, "missing velocity"),
    ("velocity [mm/s],force [N]\n" + REBOUND.replace(",", ",-") + COMPRESSION.replace(",-", ","),
     "column force: most forces have the opposite sign"),
    ("# only a comment\n", "empty"),
    ("velocity [mm/s],force [N]\n", "no data rows"),
])
def test_bad_bench_data_exit_1_naming_the_file_and_what_is_wrong(tmp_path, text, expected):
    path = _bench(tmp_path, text)
    result = ride("damper", "fit", str(path))
    assert result.returncode == 1, result.stdout
    assert "Traceback" not in result.stderr
    line, = result.stderr.strip().splitlines()
    assert line.startswith(f"error: {path}: ") and expected in line, line


def test_bad_options_exit_1_or_2():
    bleed = ride("damper", "fit", str(BENCH), "--v-bleed", "-1")
    assert bleed.returncode == 1 and "--v-bleed -1" in bleed.stderr
    assert ride("damper", "fit", str(BENCH), "--law", "cubic").returncode == 2
    velocity = ride("damper", "plot", "--max-velocity", "0")
    assert velocity.returncode == 1 and "--max-velocity 0" in velocity.stderr
    missing = ride("damper", "fit", "no-such.csv")
    assert missing.returncode == 1 and "no-such.csv: cannot read" in missing.stderr
    for outcome in (bleed, velocity, missing):
        assert "Traceback" not in outcome.stderr


def test_a_symmetric_damper_is_refused_by_eq_5_and_fitted_by_the_textbook_law(tmp_path):
    """Eq. (5) cannot be symmetric (c2 -> infinity); the textbook form reaches eta = 0, its
    bound, and says that the interval does not hold."""
    speeds = (50, 100, 200, 400, 800, 1200)
    path = _bench(tmp_path, "velocity [mm/s],force [N]\n" + "".join(
        f"{sign}{v},{sign}{10 * v}\n" for v in speeds for sign in ("", "-")))
    power = ride("damper", "fit", str(path))
    assert power.returncode == 1 and "has no finite c2" in power.stderr
    textbook = ride("damper", "fit", str(path), "--law", "textbook")
    assert textbook.returncode == 0, textbook.stderr
    assert "eta ended on a bound" in textbook.stderr


def test_a_bleed_velocity_above_the_data_is_refused_naming_the_option():
    """Review of issue 12: --v-bleed above every bench velocity was blamed on a symmetric
    curve."""
    done = ride("damper", "fit", "configs/damper-bench.csv", "--v-bleed", "2000")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [
        "error: --v-bleed 2000 mm/s: expected a bleed velocity below "
        "configs/damper-bench.csv's data (the law is linear inside it), got 0 rebound and 0 "
        "compression points above it; at least 2 each"]
