"""The ``ride`` command line: parse options, load configs, call one study function, write.

The only module that imports typer and rich. Heavy modules (numpy, scipy, numba, pydantic) are
imported inside the commands so that ``ride --help`` answers at once.
"""

from __future__ import annotations

import functools
import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

app = typer.Typer(
    name="ride",
    help=(
        "Ride comfort simulation and suspension optimisation of a commercial vehicle "
        "(He et al., Shock and Vibration 2019). Configs are YAML; speeds are km/h, all other "
        "quantities SI. Exit codes: 0 success, 1 bad input or failed run, 2 bad usage, 130 Ctrl-C, "
        "143 SIGTERM."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


class Method(StrEnum):
    """Solution methods."""

    time = "time"
    frequency = "frequency"
    statlin = "statlin"


class Damping(StrEnum):
    """Damper models."""

    nonlinear = "nonlinear"
    equivalent = "equivalent"


class RoadMethod(StrEnum):
    """Road profile generators."""

    ou = "ou"
    spectral = "spectral"
    file = "file"


def _optional(kind, flag, text):
    """An optional command-line option whose help states its unit and default."""
    return Annotated[kind | None, typer.Option(flag, help=text, show_default=False)]


VehicleOption = _optional(
    Path, "--vehicle", "Vehicle YAML (bodies, links, dampers). Default: the paper's 7-DOF truck.")
RoadOption = _optional(
    Path, "--road", "Road YAML (ISO 8608 class, method, dx). Default: class C, method ou.")
RunOption = _optional(
    Path, "--config", "Run-settings YAML (speeds, duration, method, ...). Default: built-in.")
SetOption = _optional(
    list[str], "--set", "Override any config field: dotted.path=value, e.g. "
    "suspension.front.stiffness=380000, road.class=B, run.duration=20. Repeatable.")
SpeedsOption = _optional(
    str, "--speeds", "Speeds [km/h]: 60, 30,60,90 or 30:100:10 (inclusive). Default: 60.")
SweepSpeedsOption = _optional(
    str, "--speeds", "Speeds [km/h]: 60, 30,60,90 or 30:100:10 (inclusive). Default: 30:100:10.")
DurationOption = _optional(
    float, "--duration", "Simulated time per run, transient included [s]. Default: 60.")
TransientOption = _optional(
    float, "--transient", "Start-up time discarded before statistics [s]. Default: 5.")
StepOption = _optional(
    float, "--time-step", "RK4 step of the time method [s]. Default: 0.001 (convergence "
    "study in tests/validation).")
SeedOption = _optional(int, "--seed", "Seed of every random draw. Default: 0.")
RealisationsOption = _optional(
    int, "--realisations", "Independent road realisations (time method); values are means "
    "with standard errors (*_se). Default: 1.")
MethodOption = _optional(
    Method, "--method", "time: compiled RK4 of the nonlinear model; frequency: exact linear "
    "solution; statlin: statistical linearisation. Default: time.")
DampingOption = _optional(
    Damping, "--damping", "nonlinear (eq. 5 power law) or equivalent (Table 1 linear). "
    "Default: nonlinear; equivalent for --method frequency.")
JsonOption = Annotated[bool, typer.Option(
    "--json", help="Print one JSON document on stdout and nothing else.")]
OutOption = _optional(Path, "--out", "Directory for the CSV and JSON results (written "
                      "atomically).")


def _run_options(**values):
    """Run-config overrides from command-line options (enum choices by their value)."""
    return {key: getattr(value, "value", value) for key, value in values.items()}


def _refuse_with_resume(record, options):
    """With ``--resume`` every setting comes from the run's record: refuse any other given
    (a value of 0 counts as given; an unset option is None, False or empty)."""
    given = [flag for flag, value in options
             if value is not None and value is not False and value != []]
    if given:
        raise typer.BadParameter(f"--resume takes every setting from {record}; drop "
                                 f"{', '.join(given)}")


class Terminated(KeyboardInterrupt):
    """SIGTERM (what a batch scheduler sends), handled like Ctrl-C: checkpoints kept, the
    resume command printed, exit 143 (128 + 15)."""


def _terminate(signum, frame):
    raise Terminated()


def _interrupt_code(error):
    """Exit code of an interruption: 143 for SIGTERM, 130 for Ctrl-C."""
    return 143 if isinstance(error, Terminated) else 130


#: Output directories this command holds (``ridecli.outdir.claim``), released at its end.
_CLAIMS = []


def _claim(out):
    """Create, check and lock an output directory before the work starts."""
    from ridecli import outdir

    outdir.claim(out)
    _CLAIMS.append(out)


def _reports_errors(command):
    """Turn the project's errors into one line on stderr and exit code 1; SIGTERM into an
    interruption like Ctrl-C (exit 143)."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        import signal

        from ridecli.errors import RideError

        previous = signal.signal(signal.SIGTERM, _terminate)
        try:
            return command(*args, **kwargs)
        except RideError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(error.exit_code) from None
        except KeyboardInterrupt as error:
            typer.echo("interrupted", err=True)
            raise typer.Exit(_interrupt_code(error)) from None
        finally:
            from ridecli import outdir

            while _CLAIMS:
                outdir.release(_CLAIMS.pop())
            signal.signal(signal.SIGTERM, previous)

    return wrapper


#: Columns of the terminal table; the CSV and JSON carry every response.
TERMINAL_KEYS = ("speed_kmh", "aw_seat", "aw_seat_wk", "sws_front", "sws_rear", "dtl_front",
                 "dtl_rear", "comfort")


def _table(result, title):
    """A rich table of a result's rows, columns ``name [unit]``."""
    from rich.markup import escape
    from rich.table import Table

    units = result.units
    rows = result.rows
    table = Table(title=title, show_lines=False)
    keys = [k for k in TERMINAL_KEYS if k in units]
    for key in keys:
        unit = units[key]
        if key == "comfort":
            table.add_column("comfort\n(ISO 2631-1)", justify="left", min_width=14)
        else:
            name = "speed" if key == "speed_kmh" else key
            table.add_column(escape(f"{name}\n[{unit}]"), justify="right", no_wrap=True)
    for row in rows:
        cells = []
        for key in keys:
            value = row.get(key)
            if isinstance(value, str):
                cells.append(value)
            elif value is None or value != value:
                cells.append("-")
            else:
                error = row.get(f"{key}_se")
                text = f"{value:.4g}"
                if error is not None and error == error:
                    text += f"±{error:.2g}"
                cells.append(text)
        table.add_row(*cells)
    return table


def _constraints_table(result):
    """A rich table of the constraint values (± their standard error when sampled over
    roads), margins and verdicts (yes, NO, uncertain within 2 SE of the limit)."""
    from rich.table import Table

    sampled = any(c.get("standard_error") is not None for c in result.constraints)
    table = Table(title="constraints (eqs. 24-26" + ("; value ± 1 SE over the roads, "
                                                      "uncertain within 2 SE)" if sampled else ")"))
    for header in ("constraint", "eq.", "value", "lower", "upper", "margin", "ok"):
        table.add_column(header)
    for c in result.constraints:
        error = c.get("standard_error")
        value = f"{c['value']:.4g}" + ("" if error is None else f"±{error:.2g}")
        verdict = c.get("verdict", "yes" if c["satisfied"] else "no")
        table.add_row(
            c["constraint"], c["equation"], f"{value} {c['unit']}",
            "-" if c["lower"] is None else f"{c['lower']:.4g}",
            "-" if c["upper"] is None else f"{c['upper']:.4g}",
            f"{c['margin']:.3g}", "NO" + verdict[2:] if verdict.startswith("no") else verdict,
        )
    return table


def _console():
    """A rich console at least 120 columns wide when the output is not a terminal."""
    from rich.console import Console

    console = Console()
    if not console.is_terminal:
        console = Console(width=max(console.width, 120))
    return console


@app.command()
@_reports_errors
def simulate(
    vehicle: VehicleOption = None,
    road: RoadOption = None,
    config: RunOption = None,
    speeds: SpeedsOption = None,
    duration: DurationOption = None,
    transient: TransientOption = None,
    time_step: StepOption = None,
    seed: SeedOption = None,
    realisations: RealisationsOption = None,
    method: MethodOption = None,
    damping: DampingOption = None,
    set_: SetOption = None,
    json_output: JsonOption = False,
    out: OutOption = None,
):
    """Simulate the vehicle on a random road: seat comfort, working space, tyre load per speed."""
    from ridecli import io, outputs, study

    options = _run_options(speeds=speeds, duration=duration, transient=transient,
                           time_step=time_step, seed=seed, realisations=realisations,
                           method=method, damping=damping)
    setup = study.load_setup(vehicle, road, config, set_ or (), options)
    if out is not None:
        _claim(out)
    result = study.simulate(setup)
    if out is not None:
        outputs.write_simulate(result, out)
    if json_output:
        sys.stdout.write(io.json_text(result.to_dict()))
        return
    for note in result.notes:
        typer.echo(f"note: {note}", err=True)
    console = _console()
    title = (f"ride simulate: {setup.vehicle.name or 'vehicle'}, method {result.method}, "
             f"damping {result.damping}, {result.realisations} realisation(s)")
    console.print(_table(result, title))
    if result.constraints:
        console.print(_constraints_table(result))
    if out is not None:
        console.print(f"wrote {out / 'simulate.csv'} and {out / 'simulate.json'}")


def _value_text(row, key, error_key):
    """A cell 'value±error' with four significant digits, '-' when missing."""
    value = row.get(key)
    if value is None or value != value:
        return "-"
    error = row.get(error_key)
    text = f"{value:.4g}"
    if error is not None and error == error and error > 0:
        text += f"±{error:.2g}"
    return text


def _comparison_table(result, title):
    """Rich table of a compare-damping result: one section per speed, a row per model."""
    from rich import box
    from rich.markup import escape
    from rich.table import Table

    units = result.units
    table = Table(title=title, box=box.SIMPLE_HEAD, collapse_padding=True)
    table.add_column("speed\n[km/h]", justify="right", no_wrap=True)
    table.add_column("model", no_wrap=True)
    table.add_column(escape("aw_seat\n[m/s^2]"), justify="right", no_wrap=True)
    table.add_column("aw_seat /\nnonlinear", justify="right", no_wrap=True)
    keys = [key for key in ("sws_front", "sws_rear", "dtl_front", "dtl_rear") if key in units]
    for key in keys:
        table.add_column(escape(f"{key}\n[{units[key]}]"), justify="right", no_wrap=True)
    dampers = [damper["column"] for damper in result.dampers]
    for damper in result.dampers:
        table.add_column(escape(f"c_eq {damper['link'].rsplit('.', 1)[-1]}\n"
                                f"[{units[damper['column']]}]"), justify="right", no_wrap=True)
    previous = None
    for row in result.rows:
        if previous is not None and row["speed_kmh"] != previous:
            table.add_section()
        previous = row["speed_kmh"]
        cells = [f"{row['speed_kmh']:g}", row["model"], _value_text(row, "aw_seat", "aw_seat_se"),
                 _value_text(row, "aw_seat_ratio", "aw_seat_ratio_se")]
        cells += [_value_text(row, key, "") for key in keys]  # errors: in the CSV and JSON
        cells += ["-" if row.get(key) is None else f"{row[key]:.0f}" for key in dampers]
        table.add_row(*cells)
    return table


@app.command("compare-damping")
@_reports_errors
def compare_damping(
    vehicle: VehicleOption = None,
    road: RoadOption = None,
    config: RunOption = None,
    speeds: SweepSpeedsOption = None,
    duration: DurationOption = None,
    transient: TransientOption = None,
    time_step: StepOption = None,
    seed: SeedOption = None,
    realisations: _optional(int, "--realisations", "Road realisations shared by every "
                            "time-domain model (paired errors). Default: 8.") = None,
    equivalent_at: _optional(str, "--equivalent-at", "Stroke of the eq. (8) coefficients: "
                             "amplitude=<m>,frequency=<Hz>. Default: amplitude=0.005,"
                             "frequency=1.5 (or the run config's equivalent_at).") = None,
    reference: _optional(Path, "--reference", "CSV of measured seat aw with columns "
                         "'speed [km/h]' and 'aw_seat [m/s^2]', overlaid and compared.") = None,
    set_: SetOption = None,
    json_output: JsonOption = False,
    out: _optional(Path, "--out", "Directory for compare-damping.csv/.json and the plots "
                   "aw-vs-speed.png, damper-curves.png, equivalent-coefficient.png.") = None,
):
    """Nonlinear dampers against their linear equivalents per speed (the paper's Figure 7)."""
    from rich.markup import escape

    from ridecli import config as configuration
    from ridecli import io, outputs, study

    options = _run_options(speeds=speeds, duration=duration, transient=transient,
                           time_step=time_step, seed=seed, realisations=realisations)
    stroke = configuration.parse_stroke(equivalent_at) if equivalent_at is not None else None
    setup = study.load_setup(vehicle, road, config, set_ or (), options,
                             run_defaults=study.SWEEP_DEFAULTS)
    if out is not None:
        _claim(out)
    result = study.compare_damping(setup, stroke, reference)
    if out is not None:
        outputs.write_compare_damping(setup, result, out)
    if json_output:
        sys.stdout.write(io.json_text(result.to_dict()))
        return
    for note in result.notes:
        typer.echo(f"note: {note}", err=True)
    console = _console()
    stroke_used = result.stroke
    title = (f"ride compare-damping: {setup.vehicle.name or 'vehicle'}, "
             f"{result.realisations} realisation(s) shared by the time-domain models "
             "(±1 SE; ratios paired); "
             f"eq. (8) at {stroke_used['amplitude'] * 1e3:g} mm, "
             f"{stroke_used['frequency']:g} Hz")
    console.print(_comparison_table(result, title))
    if result.reference_deviation is not None:
        console.print(escape("RMS deviation of aw_seat from the reference [m/s^2]: ") + ", ".join(
            f"{d['model']} {d['rms_deviation']:.3g}" for d in result.reference_deviation))
    if out is not None:
        console.print(f"wrote {out}/compare-damping.csv, .json and the plots")


def _table3(run):
    """Rich table of Table 3, one column per design: variables, objective, feasibility."""
    from rich import box
    from rich.markup import escape
    from rich.table import Table

    rows = run.rows
    unit = run.units["objective"]
    speeds = ", ".join(f"{s:g}" for s in run.objective["speeds_kmh"])
    table = Table(title=f"ride optimise: Table 3 ({run.objective['method']} objective "
                  f"at {speeds} km/h; time-domain check over "
                  f"{run.objective['final_realisations']} roads)",
                  box=box.SIMPLE_HEAD)
    table.add_column("", no_wrap=True)
    for row in rows:
        table.add_column(row["design"], justify="right", no_wrap=True)

    def line(label, cell):
        table.add_row(escape(label), *[cell(row) for row in rows])

    for variable in run.variables:
        name = variable["name"]
        line(f"{name} [{variable['unit']}]", lambda row, name=name: f"{row[name]:.6g}")
    table.add_section()
    line(f"objective [{unit}]", lambda row: f"{row['objective']:.5g}")
    line("feasible", lambda row: "yes" if row["feasible"] else "NO")
    line("nfev", lambda row: "-" if row["nfev"] is None else str(row["nfev"]))
    line("wall time [s]", lambda row: "-" if row["wall_time"] is None
         else f"{row['wall_time']:.1f}")
    line(f"time objective [{unit}]",
         lambda row: _value_text(row, "time_objective", "time_objective_se"))
    line("time feasible", lambda row: "yes" if row["time_feasible"] else "NO")
    return table


class _OptimiseProgress:
    """A rich progress bar per algorithm on stderr (only when stderr is a terminal)."""

    def __init__(self):
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

        console = Console(stderr=True)
        self.progress = Progress(TextColumn("{task.description}"), BarColumn(),
                                 MofNCompleteColumn(), TextColumn("{task.fields[best]}"),
                                 console=console, disable=not console.is_terminal)
        self.tasks = {}

    def __call__(self, name, nfev, budget, best, best_feasible):
        if name not in self.tasks:
            self.tasks[name] = self.progress.add_task(name, total=budget, best="")
        text = (f"best feasible {best_feasible:.5g}" if best_feasible == best_feasible
                else f"best (infeasible) {best:.5g}")
        self.progress.update(self.tasks[name], completed=nfev, best=text)

    def __enter__(self):
        self.progress.start()
        return self

    def __exit__(self, *exception):
        self.progress.stop()


class Objective(StrEnum):
    """Eq. (22) forms."""

    normalised = "normalised"
    raw = "raw"


class ObjectiveMethod(StrEnum):
    """Objective evaluation methods."""

    statlin = "statlin"
    time = "time"


@app.command("optimise")
@_reports_errors
def optimise_command(
    algo: Annotated[str, typer.Option(
        "--algo", help="pso, cs, direct, ga, de, a comma list, or all (the paper's CS, DIRECT, "
        "GA and PSO).")] = "all",
    vehicle: VehicleOption = None,
    road: RoadOption = None,
    config: _optional(Path, "--config", "Optimise YAML (variables and bounds, objective, "
                      "budget, algorithm parameters). Default: eq. 23 with Table 2's "
                      "bounds.") = None,
    run: _optional(Path, "--run", "Run-settings YAML (duration, time step, seed) of the time "
                   "evaluations.") = None,
    speeds: _optional(str, "--speeds", "Objective speeds [km/h]; the objective is their mean. "
                      "Default: 60.") = None,
    objective: _optional(Objective, "--objective", "normalised (each fi over its original "
                         "value) or raw (SI sum). Default: normalised.") = None,
    method: _optional(ObjectiveMethod, "--method", "statlin (deterministic, fast) or time "
                      "(nonlinear RK4 on frozen roads). Default: statlin.") = None,
    realisations: _optional(int, "--realisations", "Frozen roads of the time objective. "
                            "Default: 1.") = None,
    budget: _optional(int, "--budget", "Model evaluations per algorithm. Default: "
                      "2000.") = None,
    final_realisations: _optional(int, "--final-realisations", "Roads of the final "
                                  "time-domain re-evaluation. Default: 8.") = None,
    workers: _optional(int, "--workers", "Local processes evaluating each batch. "
                       "Default: 1.") = None,
    seed: SeedOption = None,
    set_: SetOption = None,
    json_output: JsonOption = False,
    out: _optional(Path, "--out", "Directory for table3.csv/.json, convergence.csv/.png, "
                   "constraints.csv, best-<algo>.yaml and the checkpoints.") = None,
    resume: _optional(Path, "--resume", "Continue the interrupted run in this directory "
                      "(its settings come from DIR/run.json).") = None,
):
    """Optimise suspension stiffness and damper parameters (eqs. 22-26) with PSO, CS, DIRECT,
    GA (and DE) at equal budgets."""
    from ridecli import optimisation, plots, study
    from ridecli.algorithms import ALGORITHMS, PAPER_ALGORITHMS

    if resume is not None:
        _refuse_with_resume(resume / "run.json", (
            ("--algo", None if algo == "all" else algo), ("--vehicle", vehicle), ("--road", road),
            ("--config", config), ("--run", run), ("--speeds", speeds),
            ("--objective", objective), ("--method", method), ("--realisations", realisations),
            ("--budget", budget), ("--seed", seed), ("--final-realisations", final_realisations),
            ("--workers", workers), ("--set", set_), ("--out", out)))
        study.check_record(resume, optimisation.MANIFEST, "optimise",
                           "; a finished run removes it", (("algorithms", list),))
        documents, names = optimisation.read_manifest(resume)
        if not names or any(name not in ALGORITHMS for name in names):
            from ridecli.errors import ConfigError

            raise ConfigError(f"{resume / optimisation.MANIFEST}: [algorithms] expected names "
                              f"among {', '.join(ALGORITHMS)}, got {names!r:.60}")
        setup = study.load_resolved(documents, str(resume / optimisation.MANIFEST),
                                    ("vehicle", "road", "run", "optimise"))
        out = resume
    else:
        names = list(PAPER_ALGORITHMS) if algo == "all" else list(dict.fromkeys(
            a.strip() for a in algo.split(",")))  # each once: pso,pso runs PSO once
        unknown = [name for name in names if name not in ALGORITHMS]
        if unknown or not names:
            raise typer.BadParameter(f"unknown algorithm {', '.join(unknown) or algo!r}; choose "
                                     f"from {', '.join(ALGORITHMS)} or all", param_hint="--algo")
        options = [
            (f"--speeds {speeds}", "optimise", ("objective", "speeds"), speeds),
            (f"--objective {objective}", "optimise", ("objective", "mode"),
             objective.value if objective else None),
            (f"--method {method}", "optimise", ("objective", "method"),
             method.value if method else None),
            (f"--realisations {realisations}", "optimise", ("objective", "realisations"),
             realisations),
            (f"--budget {budget}", "optimise", ("budget",), budget),
            (f"--final-realisations {final_realisations}", "optimise",
             ("final_realisations",), final_realisations),
            (f"--workers {workers}", "optimise", ("workers",), workers),
            (f"--seed {seed}", "run", ("seed",), seed),
        ]
        setup = study.load_setup(vehicle, road, run, set_ or (), optimise=config,
                                 options=options,
                                 sections=("vehicle", "road", "run", "optimise"))
    if out is not None:
        _claim(out)
        study.check_checkpoint_folder(out)
    try:
        with _OptimiseProgress() as progress:
            run_result = optimisation.optimise(setup, names, out, resume is not None, progress)
    except KeyboardInterrupt as error:
        where = (f"the checkpoints in {out} keep every finished iteration; continue with: "
                 f"ride optimise --resume {out}") if out is not None else (
                 "nothing was saved (no --out)")
        typer.echo(f"interrupted: {where}", err=True)
        raise typer.Exit(_interrupt_code(error)) from None
    if out is not None:
        optimisation.write_outputs(run_result, out, plots.convergence(run_result))
    if json_output:
        from ridecli import io

        sys.stdout.write(io.json_text(run_result.to_dict()))
        return
    for note in run_result.notes:
        typer.echo(f"note: {note}", err=True)
    console = _console()
    console.print(_table3(run_result))
    for name, result in run_result.results.items():
        if not result.success:
            console.print(f"{name}: {result.message}")
        if result.failed_evaluations:
            console.print(f"{name}: {result.failed_evaluations} of {result.nfev} candidates "
                          f"had no result and count as infeasible; the first: "
                          f"{result.first_failure}")
    if out is not None:
        best = ", ".join(f"best-{name}.yaml" for name in run_result.best_designs)
        console.print(f"wrote {out}/table3.csv, table3.json, convergence.csv, convergence.png, "
                      f"constraints.csv and {best}")


def _table4(result):
    """Rich table of Table 4: f1..f5 rows by speed, fall ratios with their average."""
    from rich import box
    from rich.markup import escape
    from rich.table import Table

    table = Table(title=f"ride sweep: Table 4 ({result.method} method, "
                  f"{result.realisations} realisation(s); average fall ratio ± its "
                  "paired SE; every SE in table4.json)",
                  box=box.SIMPLE_HEAD, collapse_padding=True)
    table.add_column("", no_wrap=True)
    table.add_column(escape("speed [km/h]:"), no_wrap=True)
    columns, rows, error_rows = result.table4_wide()
    for column in columns:
        table.add_column(column.replace(" km/h", "").replace("Average (%)", "Average"),
                         justify="right", no_wrap=True)
    errors = {(row["quantity"], row["row"]): row for row in error_rows}
    previous, line = None, 0
    for row in rows:
        if previous is not None and row["quantity"] != previous:
            table.add_section()
        line = 0 if row["quantity"] != previous else line + 1
        previous = row["quantity"]
        name, unit = row["quantity"].split(" [", 1)
        if result.design_file is None:  # one row per quantity
            name, unit = row["quantity"], ""
        first = escape(name if line == 0 else f"[{unit}" if line == 1 else "")
        fall = row["row"] == "Fall ratio (%)"
        cells = []
        for column in columns:
            value = row[column]
            error = errors[(row["quantity"], row["row"])].get(column)
            if value is None:
                cells.append("")
            elif fall and column == "Average (%)" and error is not None and error == error:
                cells.append(f"{value:.1f}±{error:.1f}")
            elif fall:
                cells.append(f"{value:.1f}")
            else:
                cells.append(f"{value:.4g}")
        table.add_row(first, row["row"], *cells)
    return table


@app.command()
@_reports_errors
def sweep(
    vehicle: VehicleOption = None,
    road: RoadOption = None,
    config: RunOption = None,
    design: _optional(Path, "--design", "Vehicle YAML of the compared (Optimized) design, e.g. "
                      "results/optimise/best-pso.yaml. Default: the original only.") = None,
    speeds: SweepSpeedsOption = None,
    duration: DurationOption = None,
    transient: TransientOption = None,
    time_step: StepOption = None,
    seed: SeedOption = None,
    realisations: _optional(int, "--realisations", "Road realisations shared by both designs "
                            "(paired fall ratios). Default: 8.") = None,
    method: MethodOption = None,
    damping: DampingOption = None,
    psd_speed: _optional(float, "--psd-speed", "Speed of the seat-acceleration PSD panel "
                         "[km/h]. Default: 60, or the middle speed.") = None,
    set_: SetOption = None,
    json_output: JsonOption = False,
    out: _optional(Path, "--out", "Directory for table4.csv, table4.json and "
                   "f-vs-speed.png.") = None,
):
    """The original (and a compared design) at every speed: the paper's Table 4 and Figure 10."""
    from ridecli import io, outputs, study

    options = _run_options(speeds=speeds, duration=duration, transient=transient,
                           time_step=time_step, seed=seed, realisations=realisations,
                           method=method, damping=damping)
    setup = study.load_setup(vehicle, road, config, set_ or (), options,
                             run_defaults=study.SWEEP_DEFAULTS)
    if out is not None:
        _claim(out)
    result = study.sweep(setup, design, psd_speed)
    if out is not None:
        outputs.write_sweep(result, out)
    if json_output:
        sys.stdout.write(io.json_text(result.to_dict()))
        return
    for note in result.notes:
        typer.echo(f"note: {note}", err=True)
    console = _console()
    console.print(_table4(result))
    if out is not None:
        console.print(f"wrote {out}/table4.csv, table4.json and f-vs-speed.png")


@app.command()
@_reports_errors
def reproduce(
    out: Annotated[Path, typer.Option(
        "--out", help="Directory of the whole study: compare-damping/, optimise/, sweep/, "
        "road/, report.md.")] = Path("results/paper"),
    budget: _optional(int, "--budget", "Model evaluations per optimiser. Default: "
                      "2000.") = None,
    realisations: _optional(int, "--realisations", "Road realisations of compare-damping "
                            "and sweep. Default: 8.") = None,
    seed: SeedOption = None,
    quick: Annotated[bool, typer.Option(
        "--quick", help="The same pipeline with small budgets and short runs (for tests).")
    ] = False,
    resume: Annotated[bool, typer.Option(
        "--resume", help="Continue the unfinished run in --out from its last finished stage "
        "and the optimiser's checkpoint.")] = False,
    set_: SetOption = None,
):
    """The paper end to end: damper models, optimisation, speed sweep, road, report.md."""
    from ridecli import reproduce as pipeline
    from ridecli import study

    if resume:
        _refuse_with_resume(out / pipeline.MANIFEST, (
            ("--budget", budget), ("--realisations", realisations), ("--seed", seed),
            ("--quick", quick), ("--set", set_)))
        record = pipeline.read_manifest(out)
        setup = study.load_resolved(record["config"], str(out / pipeline.MANIFEST),
                                    ("vehicle", "road", "run", "optimise"))
    else:
        options = [(f"--budget {budget}", "optimise", ("budget",), budget),
                   (f"--realisations {realisations}", "run", ("realisations",), realisations),
                   (f"--seed {seed}", "run", ("seed",), seed)]
        setup = pipeline.load(set_ or (), options, quick)
    _claim(out)

    def stage(index, name, state, seconds):
        total = len(pipeline.STAGES)
        if state == "start":
            typer.echo(f"[{index}/{total}] {name} ...", err=True)
        elif state == "done":
            typer.echo(f"[{index}/{total}] {name} done in {seconds:.1f} s", err=True)
        else:
            typer.echo(f"[{index}/{total}] {name} already done ({seconds:.1f} s)", err=True)

    try:
        with _OptimiseProgress() as progress:
            record = pipeline.reproduce(setup, out, resume, stage, progress)
    except KeyboardInterrupt as error:
        typer.echo(f"interrupted: continue with: ride reproduce --out {out} --resume", err=True)
        raise typer.Exit(_interrupt_code(error)) from None
    total = sum(row["seconds"] for row in record["rows"])
    typer.echo(f"wrote {out}/report.md and every stage's files in {total:.1f} s")


@app.command()
@_reports_errors
def road(
    road_class: Annotated[str | None, typer.Option(
        "--class", help="ISO 8608 class A-H. Default: C (or the road YAML's).",
        show_default=False)] = None,
    length: Annotated[float | None, typer.Option(
        "--length", help="Profile length [m]. Default: what a 60 s run at the fastest speed "
        "needs.", show_default=False)] = None,
    dx: Annotated[float | None, typer.Option(
        "--dx", help="Sample spacing [m]. Default: 0.01.", show_default=False)] = None,
    method: Annotated[RoadMethod | None, typer.Option(
        "--method", help="ou (eq. 3, exact discretisation) or spectral (random-phase "
        "harmonics). Default: ou.", show_default=False)] = None,
    seed: SeedOption = None,
    road_file: RoadOption = None,
    set_: SetOption = None,
    out: Annotated[Path | None, typer.Option(
        "--out", help="CSV file 'distance [m],elevation [m]'. Default: standard output.",
        show_default=False)] = None,
):
    """Export the road profile the simulator drives over (CSV distance, elevation)."""
    from ridecli import config as configuration
    from ridecli import io, study

    options = [(configuration.option_label(key, value), "road", (key,), value)
               for key, value in (("class", road_class), ("dx", dx), ("length", length),
                                  ("method", method.value if method else None))]
    setup = study.load_setup(None, road_file, None, set_ or (), {"seed": seed}, options=options)
    if out is not None:
        _check_file_out(out)
    distance, elevation = study.road_profile(setup)
    rows = [{"d": float(d), "e": float(e)} for d, e in zip(distance, elevation, strict=True)]
    text = io.csv_text(rows, [("d", "distance [m]"), ("e", "elevation [m]")])
    if out is None:
        sys.stdout.write(text)
    else:
        io.atomic_write(out, text)
        typer.echo(f"wrote {out} ({distance.size} points, dx = {setup.road.dx} m)", err=True)


def _check_file_out(out):
    """Before the work: ``--out FILE`` names a file in a writable directory; the hidden
    temporaries of an earlier, killed write of that file are removed."""
    import os

    from ridecli import io
    from ridecli.errors import RideError

    if out.is_dir():
        raise RideError(f"--out {out}: is a directory; ride road --out takes a CSV file name, "
                        f"e.g. {out / 'road.csv'}")
    parent = next((folder for folder in out.parents if folder.exists()), None)
    if parent is not None and not parent.is_dir():
        raise RideError(f"--out {out}: cannot write there ({parent} is not a directory)")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        if not os.access(out.parent, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
            raise PermissionError(13, "Permission denied")
        io.remove_temporaries(out.parent, out.name)
    except OSError as error:
        raise RideError(f"--out {out}: cannot write there ({error.strerror or error})") from None


def main():
    """Console-script entry point."""
    app()
